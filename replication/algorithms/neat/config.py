"""neat-python 2.0 INI files: validation that names the bad key, loading with the spawn-count fix.

neat-python ignores unknown ``[DefaultGenome]`` keys, fills several missing keys with defaults
(some as the truthy string ``'false'``) and reads ``value  # comment`` as part of the value;
:func:`validate_ini` makes each of these an error. ``DefaultReproduction._adjust_spawn_exact``
stops after one pass over the species and then raises ``RuntimeError: Internal error adjusting
spawn counts`` although further passes would succeed:
:class:`~replication.algorithms.neat.spawn_fix.SpawnFixReproduction` keeps passing until a pass
removes nothing and counts how often the fix changed the outcome.
"""

from __future__ import annotations

import configparser
import math
import os
import re
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import neat

from replication.algorithms.neat.fast import FastReproduction
from replication.algorithms.neat.fast_species import FastSpeciesSet
from replication.algorithms.neat.threshold import ThresholdRule, adjusting


class ConfigError(ValueError):
    """A NEAT INI file that neat-python would reject or, worse, silently misread."""


#: the type of every non-gene key neat-python 2.0 reads (gene keys: the gene classes declare theirs)
_TYPES: dict[str, dict[str, type]] = {
    "NEAT": {"pop_size": int, "fitness_criterion": str, "fitness_threshold": float,
             "reset_on_extinction": bool, "no_fitness_termination": bool},
    "DefaultGenome": {"num_inputs": int, "num_outputs": int, "num_hidden": int, "feed_forward": bool,
                      "compatibility_disjoint_coefficient": float,
                      "compatibility_weight_coefficient": float,
                      "conn_add_prob": float, "conn_delete_prob": float, "node_add_prob": float,
                      "node_delete_prob": float, "single_structural_mutation": bool,
                      "structural_mutation_surer": str, "initial_connection": str},
    "DefaultSpeciesSet": {"compatibility_threshold": float},
    "DefaultStagnation": {"species_fitness_func": str, "max_stagnation": int, "species_elitism": int},
    "DefaultReproduction": {"elitism": int, "survival_threshold": float, "min_species_size": int},
}
#: integer keys and their least value (sizes and counts >= 1, the rest >= 0)
_INT_MINIMUM = {"pop_size": 1, "num_inputs": 1, "num_outputs": 1, "num_hidden": 0,
                "max_stagnation": 1, "species_elitism": 0, "elitism": 0, "min_species_size": 1}
#: integer keys and their greatest value: a population or network beyond these would exhaust
#: memory (a MemoryError mid-run) long before it evolved anything
_INT_MAXIMUM = {"pop_size": 100_000, "num_inputs": 10_000, "num_outputs": 1_000,
                "num_hidden": 10_000, "max_stagnation": 1_000_000, "species_elitism": 100_000,
                "elitism": 100_000, "min_species_size": 100_000}
#: float keys that are probabilities (besides ``*_prob`` and ``*_rate``): in [0, 1]
_PROBABILITIES = ("enabled_rate_to_true_add", "enabled_rate_to_false_add", "survival_threshold")
#: float keys (by ending) that are spreads, powers or distances: >= 0
_NON_NEGATIVE = ("_stdev", "_power", "_coefficient", "compatibility_threshold")
_BOOLS = ("true", "false", "1", "0", "yes", "no", "on", "off")
#: string keys with a fixed set of values neat-python would only check mid-run, or never: the
#: driver stops on the best fitness (``max``); an unknown init type fails at the first genome
_CHOICES = {"fitness_criterion": ("max",), "species_fitness_func": tuple(neat.math_util.stat_functions),
            "_init_type": ("gaussian", "normal", "uniform"),
            "enabled_default": ("true", "false", "1", "0", "yes", "no", "on", "off", "random", "none")}
_ANY_CASE = ("_init_type", "enabled_default")  # neat-python lower-cases these
#: list keys and the function sets their names must come from
_FUNCTION_SETS = {"activation_options": neat.activations.ActivationFunctionSet,
                  "aggregation_options": neat.aggregations.AggregationFunctionSet}


def _key_types() -> dict[str, dict[str, type]]:
    """Every key of every section neat-python 2.0 reads (missing ones it may default), typed."""
    genes = (neat.genes.DefaultNodeGene.get_config_params()
             + neat.genes.DefaultConnectionGene.get_config_params())
    types = {section: dict(keys) for section, keys in _TYPES.items()}
    types["DefaultGenome"].update({p.name: p.value_type for p in genes})
    return types


def _expected_keys() -> dict[str, set[str]]:
    """Every key of every section neat-python 2.0 reads (missing ones it may default)."""
    return {section: set(keys) for section, keys in _key_types().items()}


def _read_ini(path: Path) -> configparser.ConfigParser:
    """The INI parsed as UTF-8 text; ``ConfigError`` naming the file if it is not."""
    if not path.is_file():
        raise ConfigError(f"{path}: NEAT config file not found")
    parser = configparser.ConfigParser(interpolation=None)
    try:
        parser.read(path, encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start}: "
                          f"{exc.object[exc.start:exc.start + 1]!r})") from None
    except configparser.Error as exc:
        raise ConfigError(f"{path}: malformed INI: {exc}".replace("\n", " ")) from exc
    return parser


def validate_ini(path: str | Path,
                 overrides: Mapping[str, Mapping[str, Any]] | None = None) -> configparser.ConfigParser:
    """Fail with one clear message if the INI is missing, malformed, misspelled, incomplete or
    has a bad value; return it parsed, with ``overrides`` ({section: {key: value}}) applied.

    neat-python ignores unknown ``[DefaultGenome]`` keys, fills several missing keys with
    defaults (some as the truthy string ``'false'``), reads ``value  # comment`` as part of
    the value and accepts NaN, negative sizes and probabilities above 1; every one of these
    is an error here. Value rules (after the overrides): every number finite, every
    probability (``*_prob``, ``*_rate``, ...) in [0, 1], sizes and counts >= 1, spreads and
    powers >= 0, ``*_min_value <= *_max_value``.
    """
    path = Path(path)
    parser = _read_ini(path)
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
    overridden = set()
    for section, values in (overrides or {}).items():
        for key, value in values.items():
            if not parser.has_option(section, key):
                raise ConfigError(f"{path}: override of [{section}] {key!r}: no such key in the INI")
            parser.set(section, key, str(value))
            overridden.add((section, key))
    problems = _value_problems(parser, overridden)
    if problems:
        raise ConfigError(f"{path}: " + "; ".join(problems))
    return parser


def _value_problems(parser: configparser.ConfigParser, overridden: set[tuple[str, str]]) -> list[str]:
    """Each value of a wrong type or out of its range, as ``[section] key = 'value': why``
    (neat-python parses without naming the key of a bad value, or accepts it)."""
    problems, numbers = [], {}
    for section, keys in _key_types().items():
        for key, kind in keys.items():
            value = parser.get(section, key)
            where = f"[{section}] {key} = {value!r}" + (
                " (override in the study config)" if (section, key) in overridden else "")
            why = _value_problem(key, kind, value)
            if why:
                problems.append(f"{where}: {why}")
            elif kind is float:
                numbers[key] = (float(value), where)
    for key, (low, where) in numbers.items():
        if key.endswith("_min_value"):
            high, where_high = numbers.get(key.replace("_min_value", "_max_value"), (low, ""))
            if low > high:
                problems.append(f"{where} is above {where_high}")
    return problems


def _value_problem(key: str, kind: type, value: str) -> str | None:
    """Why ``value`` is not a valid ``kind`` for ``key``, or ``None``."""
    if kind is bool:
        return None if value.strip().lower() in _BOOLS else "not a bool (True or False)"
    if kind is int:
        try:
            number = int(value)
        except ValueError:
            return "not an int"
        low, high = _INT_MINIMUM.get(key, 0), _INT_MAXIMUM.get(key)
        if number < low:
            return f"must be an integer >= {low}"
        return None if high is None or number <= high else f"must be an integer <= {high}"
    if kind is str:
        ending = next((k for k in _CHOICES if key.endswith(k)), None)
        if ending is None:
            return None  # other strings: neat-python names the key of a bad one
        given = value.strip().lower() if ending in _ANY_CASE else value.strip()
        return None if given in _CHOICES[ending] else f"must be one of {', '.join(_CHOICES[ending])}"
    if kind is list:
        functions = _FUNCTION_SETS[key]()
        unknown = [name for name in value.split() if not functions.is_valid(name)]
        return f"unknown function {', '.join(map(repr, unknown))}" if unknown else None
    try:
        number = float(value)
    except ValueError:
        return "not a float"
    if not math.isfinite(number):
        return "must be a finite number"
    if key.endswith(("_prob", "_rate")) or key in _PROBABILITIES:
        return None if 0.0 <= number <= 1.0 else "a probability must be in [0, 1]"
    if key.endswith(_NON_NEGATIVE):
        return None if number >= 0.0 else "must be >= 0"
    return None


def load_config(path: str | Path, overrides: Mapping[str, Mapping[str, Any]] | None = None,
                threshold_rule: ThresholdRule | None = None) -> neat.Config:
    """Validate and load a neat-python config with the spawn fix and the exact shortcuts.

    Reproduction is :class:`~replication.algorithms.neat.fast.FastReproduction` (the
    :class:`~replication.algorithms.neat.spawn_fix.SpawnFixReproduction` with exact shortcuts) and speciation
    :class:`~replication.algorithms.neat.fast_species.FastSpeciesSet`: neat-python's genomes
    and species, bit for bit (``tests/test_neat_fast.py``), in less time.

    ``overrides`` ({section: {key: value}}) replace values of keys the INI already has (a
    study varies e.g. ``num_inputs`` and ``initial_connection`` over one INI); neat-python still
    parses the result, from a temporary copy of the INI. ``threshold_rule`` (Encog's
    compatibility-threshold adjustment, :mod:`~replication.algorithms.neat.threshold`) puts
    the rule in front of the fast speciation; without it the threshold stays the INI's.
    """
    parser = validate_ini(path, overrides)
    source = Path(path)
    tmp = None
    if overrides:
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
    config.reproduction_type = FastReproduction  # SpawnFixReproduction, faster, same genomes
    config.species_set_type = (FastSpeciesSet if threshold_rule is None
                               else adjusting(FastSpeciesSet, threshold_rule))
    return config
