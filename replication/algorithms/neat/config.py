"""neat-python 2.0 INI files: validation that names the bad key, loading, the spawn-count fix.

neat-python ignores unknown ``[DefaultGenome]`` keys, fills several missing keys with defaults
(some as the truthy string ``'false'``) and reads ``value  # comment`` as part of the value;
:func:`validate_ini` makes each of these an error. ``DefaultReproduction._adjust_spawn_exact``
stops after one pass over the species and then raises ``RuntimeError: Internal error adjusting
spawn counts`` although further passes would succeed: :class:`SpawnFixReproduction` keeps
passing until a pass removes nothing and counts how often the fix changed the outcome.
"""

from __future__ import annotations

import configparser
import os
import re
import tempfile
from pathlib import Path
from typing import Any, Mapping

import neat


class ConfigError(ValueError):
    """A NEAT INI file that neat-python would reject or, worse, silently misread."""


def _expected_keys() -> dict[str, set[str]]:
    """Every key of every section neat-python 2.0 reads (missing ones it may default)."""
    genes = (neat.genes.DefaultNodeGene.get_config_params()
             + neat.genes.DefaultConnectionGene.get_config_params())
    genome_keys = {p.name for p in genes} | {
        "num_inputs", "num_outputs", "num_hidden", "feed_forward",
        "compatibility_disjoint_coefficient", "compatibility_weight_coefficient",
        "conn_add_prob", "conn_delete_prob", "node_add_prob", "node_delete_prob",
        "single_structural_mutation", "structural_mutation_surer", "initial_connection",
    }
    return {
        "NEAT": {"pop_size", "fitness_criterion", "fitness_threshold", "reset_on_extinction",
                 "no_fitness_termination"},
        "DefaultGenome": genome_keys,
        "DefaultSpeciesSet": {"compatibility_threshold"},
        "DefaultStagnation": {"species_fitness_func", "max_stagnation", "species_elitism"},
        "DefaultReproduction": {"elitism", "survival_threshold", "min_species_size"},
    }


def validate_ini(path: str | Path) -> None:
    """Fail with one clear message if the INI is missing, malformed, misspelled or incomplete.

    neat-python ignores unknown ``[DefaultGenome]`` keys, fills several missing keys with
    defaults (some as the truthy string ``'false'``) and reads ``value  # comment`` as part of
    the value; every one of these is an error here.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: NEAT config file not found")
    parser = configparser.ConfigParser(interpolation=None)
    try:
        parser.read(path)
    except configparser.Error as exc:
        raise ConfigError(f"{path}: malformed INI: {exc}".replace("\n", " ")) from exc
    expected = _expected_keys()
    problems = []
    for section, keys in expected.items():
        if not parser.has_section(section):
            problems.append(f"missing section [{section}]")
            continue
        given = set(parser.options(section))
        for key in sorted(given - keys):
            why = (" (seeds come from the trial's SeedSequence, not the INI)"
                   if (section, key) == ("NEAT", "seed") else "")
            problems.append(f"[{section}] unknown key {key!r}{why}")
        for key in sorted(keys - given):
            problems.append(f"[{section}] missing key {key!r} (neat-python would default it silently)")
        for key in sorted(given):
            if re.search(r"\s[#;]", parser.get(section, key)):
                problems.append(f"[{section}] {key}: inline comment in value")
    for section in parser.sections():
        if section not in expected:
            problems.append(f"unknown section [{section}]")
    if parser.has_section("NEAT"):
        problems += _neat_section_types(parser)
    if problems:
        raise ConfigError(f"{path}: " + "; ".join(problems))


_NEAT_TYPES = {"pop_size": int, "fitness_threshold": float, "reset_on_extinction": bool,
               "no_fitness_termination": bool}


def _neat_section_types(parser: configparser.ConfigParser) -> list[str]:
    """neat-python parses ``[NEAT]`` without naming the key of a bad value: check it here."""
    problems = []
    for key, kind in _NEAT_TYPES.items():
        if not parser.has_option("NEAT", key):
            continue
        value = parser.get("NEAT", key)
        try:
            if kind is bool:
                if value.strip().lower() not in ("true", "false", "1", "0", "yes", "no", "on", "off"):
                    raise ValueError
            else:
                kind(value)
        except ValueError:
            problems.append(f"[NEAT] {key} = {value!r}: not a{'n' if kind is int else ''} "
                            f"{kind.__name__}")
    return problems


def load_config(path: str | Path, overrides: Mapping[str, Mapping[str, Any]] | None = None) -> neat.Config:
    """Validate and load a neat-python config with the spawn fix and the exact shortcuts.

    Reproduction is :class:`~replication.algorithms.neat.fast.FastReproduction` (the
    :class:`SpawnFixReproduction` with exact shortcuts) and speciation
    :class:`~replication.algorithms.neat.fast_species.FastSpeciesSet`: neat-python's genomes
    and species, bit for bit (``tests/test_neat_fast.py``), in less time.

    ``overrides`` ({section: {key: value}}) replace values of keys the INI already has (a
    study varies e.g. ``num_inputs`` and ``initial_connection`` over one INI); neat-python still
    parses the result, from a temporary copy of the INI.
    """
    validate_ini(path)
    source = Path(path)
    tmp = None
    if overrides:
        parser = configparser.ConfigParser(interpolation=None)
        parser.read(source)
        for section, values in overrides.items():
            for key, value in values.items():
                if not parser.has_option(section, key):
                    raise ConfigError(f"{path}: override of [{section}] {key!r}: no such key in the INI")
                parser.set(section, key, str(value))
        fd, tmp = tempfile.mkstemp(suffix=".ini", prefix="neat-")
        with os.fdopen(fd, "w") as f:
            parser.write(f)
        source = Path(tmp)
    try:
        config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                             neat.DefaultStagnation, str(source))
    except Exception as exc:  # neat-python raises bare Exception/RuntimeError/NameError
        raise ConfigError(f"{path}: neat-python rejected the config: {exc}") from exc
    finally:
        if tmp:
            os.unlink(tmp)
    from replication.algorithms.neat.fast import FastReproduction
    from replication.algorithms.neat.fast_species import FastSpeciesSet

    config.reproduction_type = FastReproduction  # SpawnFixReproduction, faster, same genomes
    config.species_set_type = FastSpeciesSet
    return config


class SpawnFixReproduction(neat.DefaultReproduction):
    """neat-python's reproduction with the spawn-count adjustment repaired (see module doc)."""

    def __init__(self, config, reporters, stagnation) -> None:
        super().__init__(config, reporters, stagnation)
        self.spawn_fixes = 0

    def _adjust_spawn_exact(self, spawn_amounts, pop_size, min_species_size):
        total = sum(spawn_amounts)
        if total <= pop_size:
            return super()._adjust_spawn_exact(spawn_amounts, pop_size, min_species_size)
        if len(spawn_amounts) * min_species_size > pop_size:
            return super()._adjust_spawn_exact(spawn_amounts, pop_size, min_species_size)
        amounts = list(spawn_amounts)
        order = sorted(range(len(amounts)), key=lambda i: amounts[i], reverse=True)
        remaining, passes = total - pop_size, 0
        while remaining > 0:  # one pass = neat-python's loop; repeat while a pass removes some
            removed = 0
            for idx in order:
                if remaining > 0 and amounts[idx] > min_species_size:
                    amounts[idx] -= 1
                    remaining -= 1
                    removed += 1
            passes += 1
            if removed == 0:
                break
        if passes > 1:
            self.spawn_fixes += 1  # neat-python 2.0 would have raised here
        if sum(amounts) != pop_size:
            raise RuntimeError(f"cannot match pop_size={pop_size} with min_species_size={min_species_size}")
        return amounts
