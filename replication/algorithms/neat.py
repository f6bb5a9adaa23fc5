"""NEAT (Stanley & Miikkulainen 2002, Evol. Comput. 10(2)) as neat-python 2.0, one generation a step.

neat-python's ``Population.run`` owns the loop and evaluates through a callback; here an
ask/tell object drives neat-python's own reproduction, speciation and stagnation one generation
at a time, so the trial runner can evaluate the whole population in one batched call, write a
checkpoint each generation and stop on a budget. The INI file is the real configuration.

Three things neat-python 2.0 does that this driver works around (see the study READMEs):

* It draws from Python's global ``random``. The driver keeps its own ``random`` state and swaps
  it in around every neat-python call, so the object owns its RNG and a checkpoint restores it.
* ``DefaultGenomeConfig.__getstate__`` advances the node indexer, so pickling the config
  changes the run. The config is never pickled: a checkpoint stores the indexers' next values
  and is restored onto a config rebuilt from the INI.
* ``DefaultReproduction._adjust_spawn_exact`` stops after one pass over the species and then
  raises ``RuntimeError: Internal error adjusting spawn counts`` although further passes would
  succeed. :class:`SpawnFixReproduction` keeps passing until a pass removes nothing and counts
  how often the fix changed the outcome (``spawn_fixes``).
"""

from __future__ import annotations

import configparser
import contextlib
import os
import random
import tempfile
import re
from dataclasses import dataclass, field
from itertools import count
from pathlib import Path
from typing import Any, Iterator, Mapping, Sequence

import neat
import numpy as np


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
    if problems:
        raise ConfigError(f"{path}: " + "; ".join(problems))


def load_config(path: str | Path, overrides: Mapping[str, Mapping[str, Any]] | None = None) -> neat.Config:
    """Validate and load a neat-python config; its reproduction is :class:`SpawnFixReproduction`.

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
    config.reproduction_type = SpawnFixReproduction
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


def _peek(counter: count) -> int:
    """Next value of an ``itertools.count`` without advancing it."""
    return int(re.fullmatch(r"count\((-?\d+)\)", repr(counter)).group(1))


@dataclass
class GenerationStats:
    """What one generation looked like (higher fitness is better)."""

    best: float
    mean: float
    std: float
    n_species: int
    solved: bool


@dataclass
class Neat:
    """neat-python driven one generation at a time: ``ask`` the genomes, ``tell`` their fitness."""

    config: neat.Config
    seed: int
    population: dict = field(init=False)
    generation: int = field(init=False, default=0)
    best_genome: Any = field(init=False, default=None)
    extinctions: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        self._rstate = random.Random(self.seed).getstate()
        self.reporters = neat.reporting.ReporterSet()
        self.stagnation = self.config.stagnation_type(self.config.stagnation_config, self.reporters)
        self.reproduction = self.config.reproduction_type(self.config.reproduction_config,
                                                          self.reporters, self.stagnation)
        self.species = self.config.species_set_type(self.config.species_set_config, self.reporters)
        with self._rng():
            self.population = self.reproduction.create_new(self.config.genome_type,
                                                           self.config.genome_config,
                                                           self.config.pop_size)
            self.species.speciate(self.config, self.population, self.generation)

    @contextlib.contextmanager
    def _rng(self) -> Iterator[None]:
        """Swap the driver's ``random`` state in for a neat-python call, and back out."""
        outer = random.getstate()
        random.setstate(self._rstate)
        try:
            yield
        finally:
            self._rstate = random.getstate()
            random.setstate(outer)

    def ask(self) -> list:
        """The current genomes, in ascending key order (the evaluation order)."""
        return [self.population[k] for k in sorted(self.population)]

    def tell(self, fitness: Sequence[float]) -> GenerationStats:
        """Assign fitness to the genomes of ``ask``; reproduce unless the threshold is reached."""
        genomes = self.ask()
        fit = np.asarray(fitness, dtype=np.float64)
        if fit.shape != (len(genomes),) or not np.all(np.isfinite(fit)):
            raise ValueError(f"need {len(genomes)} finite fitness values, got shape {fit.shape}")
        for g, f in zip(genomes, fit):
            g.fitness = float(f)
        best = max(genomes, key=lambda g: g.fitness)  # first of the maxima, as neat-python
        if self.best_genome is None or best.fitness > self.best_genome.fitness:
            self.best_genome = best
        solved = (not self.config.no_fitness_termination
                  and best.fitness >= self.config.fitness_threshold)
        stats = GenerationStats(best=best.fitness, mean=float(fit.mean()), std=float(fit.std()),
                                n_species=len(self.species.species),
                                solved=solved)
        if not solved:
            self._reproduce()
        return stats

    def _reproduce(self) -> None:
        cfg = self.config
        with self._rng():
            self.population = self.reproduction.reproduce(cfg, self.species, cfg.pop_size,
                                                          self.generation)
            if not self.species.species:
                self.extinctions += 1
                if not cfg.reset_on_extinction:
                    raise neat.population.CompleteExtinctionException()
                self.population = self.reproduction.create_new(cfg.genome_type, cfg.genome_config,
                                                               cfg.pop_size)
            self.species.speciate(cfg, self.population, self.generation)
        self.generation += 1

    # -- checkpoints: everything but the config, which is rebuilt from the INI -----------------
    def state_dict(self) -> dict:
        """Picklable state; restoring it onto a fresh config continues the run bit for bit."""
        gc = self.config.genome_config
        return {
            "seed": self.seed, "generation": self.generation, "population": self.population,
            "species": self.species.species, "genome_to_species": self.species.genome_to_species,
            "species_next": _peek(self.species.indexer),
            "genome_next": _peek(self.reproduction.genome_indexer),
            "node_next": None if gc.node_indexer is None else _peek(gc.node_indexer),
            "innovation": self.reproduction.innovation_tracker,
            "spawn_fixes": self.reproduction.spawn_fixes,
            "random_state": self._rstate, "best_genome": self.best_genome,
            "extinctions": self.extinctions,
        }

    @classmethod
    def from_state(cls, config: neat.Config, state: dict) -> "Neat":
        """Rebuild a driver from :meth:`state_dict` on a config freshly loaded from the INI."""
        obj = cls.__new__(cls)
        obj.config, obj.seed = config, state["seed"]
        obj.reporters = neat.reporting.ReporterSet()
        obj.stagnation = config.stagnation_type(config.stagnation_config, obj.reporters)
        obj.reproduction = config.reproduction_type(config.reproduction_config, obj.reporters,
                                                    obj.stagnation)
        obj.reproduction.genome_indexer = count(state["genome_next"])
        obj.reproduction.innovation_tracker = state["innovation"]
        obj.reproduction.spawn_fixes = state["spawn_fixes"]
        config.genome_config.innovation_tracker = state["innovation"]
        config.genome_config.node_indexer = (None if state["node_next"] is None
                                             else count(state["node_next"]))
        obj.species = config.species_set_type(config.species_set_config, obj.reporters)
        obj.species.species = state["species"]
        obj.species.genome_to_species = state["genome_to_species"]
        obj.species.indexer = count(state["species_next"])
        obj.population, obj.generation = state["population"], state["generation"]
        obj.best_genome, obj._rstate = state["best_genome"], state["random_state"]
        obj.extinctions = state["extinctions"]
        return obj
