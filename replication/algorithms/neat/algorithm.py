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

Reproduction and speciation run neat-python's algorithms through exact shortcuts
(``fast.FastReproduction``, ``fast_species.FastSpeciesSet``, installed by
``load_config``): the same genomes, species and ``random`` draws, several times faster at 500
inputs and about 1.6 times at CartPole's size (``tests/test_neat_fast.py`` compares them with
neat-python's own classes).
"""

from __future__ import annotations

import contextlib
import gc
import random
import re
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import count
from pathlib import Path
from typing import Any

import neat
import numpy as np

from replication.algorithms.base import Algorithm, GenerationStats, Setup, check_fitness
from replication.algorithms.neat.config import ConfigError, load_config, validate_ini
from replication.algorithms.neat.spawn_fix import SpawnFixReproduction
from replication.algorithms.neat.threshold import AdjustingThreshold, ThresholdRule, check_fits
from replication.nets.neat_compile import CompileCache, CompiledPopulation, compile_population

__all__ = ["ConfigError", "Neat", "NeatPopulation", "SpawnFixReproduction", "genome_from_dict",
           "genome_to_dict", "load_config", "validate_ini"]


def _peek(counter: count) -> int:
    """Next value of an ``itertools.count`` without advancing it."""
    return int(re.fullmatch(r"count\((-?\d+)\)", repr(counter)).group(1))


@dataclass
class NeatPopulation:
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
        fit = check_fitness(fitness, len(genomes))
        values = fit.tolist()  # the floats float(f) gives, made in one call
        for g, f in zip(genomes, values):
            g.fitness = f
        best = genomes[max(range(len(values)), key=values.__getitem__)]  # first of the maxima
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
        """One neat-python generation with the driver's ``random`` state swapped in (as
        :meth:`_rng`, written out) and the cyclic garbage collector paused: a generation
        allocates ~10^5 gene objects (500 inputs), which would trigger collections that
        traverse every live gene; nothing changes."""
        cfg = self.config
        outer = random.getstate()
        random.setstate(self._rstate)
        was = gc.isenabled()
        gc.disable()
        try:
            self.population = self.reproduction.reproduce(cfg, self.species, cfg.pop_size,
                                                          self.generation)
            if not self.species.species:
                self.extinctions += 1
                if not cfg.reset_on_extinction:
                    raise neat.population.CompleteExtinctionException()
                self.population = self.reproduction.create_new(cfg.genome_type, cfg.genome_config,
                                                               cfg.pop_size)
            self.species.speciate(cfg, self.population, self.generation)
        finally:
            if was:
                gc.enable()
            self._rstate = random.getstate()
            random.setstate(outer)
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
            # Encog's adjusted threshold (None: the INI's, fixed)
            "compatibility_threshold": (self.species.threshold
                                        if isinstance(self.species, AdjustingThreshold) else None),
        }

    @classmethod
    def from_state(cls, config: neat.Config, state: dict) -> NeatPopulation:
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
        if isinstance(obj.species, AdjustingThreshold):
            if state.get("compatibility_threshold") is None:
                raise ValueError("checkpoint of a run without the threshold rule, "
                                 "resumed with it")
            obj.species.threshold = state["compatibility_threshold"]
        obj.population, obj.generation = state["population"], state["generation"]
        obj.best_genome, obj._rstate = state["best_genome"], state["random_state"]
        obj.extinctions = state["extinctions"]
        return obj


def genome_to_dict(genome, genome_config) -> dict:
    """A neat-python genome as plain JSON-able data (every gene attribute, innovations kept)."""
    return {
        "key": genome.key,
        "fitness": genome.fitness,
        "nodes": [{"key": k, **{a.name: getattr(n, a.name) for a in n._gene_attributes}}
                  for k, n in sorted(genome.nodes.items())],
        "connections": [{"in": c.key[0], "out": c.key[1], "innovation": c.innovation,
                         "weight": c.weight, "enabled": bool(c.enabled)}
                        for _, c in sorted(genome.connections.items())],
        "num_inputs": genome_config.num_inputs,
    }


def genome_from_dict(data: dict):
    """The neat-python ``DefaultGenome`` of :func:`genome_to_dict` (fresh objects, canonical pickle)."""
    genome = neat.DefaultGenome(data["key"])
    genome.fitness = data["fitness"]
    for n in data["nodes"]:
        gene = neat.genes.DefaultNodeGene(n["key"])
        for name, value in n.items():
            if name != "key":
                setattr(gene, name, value)
        genome.nodes[n["key"]] = gene
    for c in data["connections"]:
        gene = neat.genes.DefaultConnectionGene((c["in"], c["out"]), innovation=c["innovation"])
        gene.weight, gene.enabled = c["weight"], c["enabled"]
        genome.connections[gene.key] = gene
    return genome


_SCALAR = {"type": ["string", "number", "boolean"]}
_SECTIONS = ("NEAT", "DefaultGenome", "DefaultSpeciesSet", "DefaultStagnation",
             "DefaultReproduction")


class Neat(Algorithm):
    """NEAT as a method of the runner: :class:`NeatPopulation` plus batched compilation.

    ``method_params``: ``ini`` (the neat-python INI, relative to the study folder; the real
    configuration), ``overrides`` ({section: {key: value}} replacing keys the INI has) and
    ``encog_threshold`` ({min_species, max_species, step}: Encog's adjustment of the INI's
    starting ``compatibility_threshold``, :mod:`~replication.algorithms.neat.threshold`;
    without it the threshold is fixed, as in neat-python). One generation is one neat-python
    generation; ``ask`` compiles the population into one
    :class:`~replication.nets.neat_compile.CompiledPopulation`.
    """

    name = "neat"
    params_schema = {
        "type": "object", "additionalProperties": False, "required": ["ini"],
        "properties": {
            # a file of the study folder, never a path out of it
            "ini": {"type": "string", "pattern": r"^[A-Za-z0-9_][A-Za-z0-9_.-]*\.ini$"},
            "overrides": {"type": "object", "additionalProperties": False,
                          "properties": {s: {"type": "object", "additionalProperties": _SCALAR}
                                         for s in _SECTIONS}},
            "encog_threshold": {
                "type": "object", "additionalProperties": False,
                "required": ["min_species", "max_species", "step"],
                "properties": {"min_species": {"type": "integer", "minimum": 1},
                               "max_species": {"type": "integer", "minimum": 1},
                               "step": {"type": "number", "exclusiveMinimum": 0}}},
        },
    }

    def __init__(self, setup: Setup, population: NeatPopulation) -> None:
        self.setup, self.population = setup, population
        self._net: CompiledPopulation | None = None
        self._compiled = CompileCache()  # elites survive as the same, unchanged objects
        self._champion: tuple[Any, CompiledPopulation] | None = None

    # -- configuration ----------------------------------------------------------------------
    @staticmethod
    def threshold_rule(params: Mapping[str, Any]) -> ThresholdRule | None:
        """The ``encog_threshold`` rule of ``params``, or ``None``; ``ValueError`` naming the key."""
        spec = params.get("encog_threshold")
        if spec is None:
            return None
        try:
            return ThresholdRule(**spec)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"encog_threshold: {exc}") from None

    @classmethod
    def _config(cls, params: Mapping[str, Any], base_dir: Path) -> neat.Config:
        return load_config(Path(base_dir) / params["ini"], params.get("overrides"),
                           cls.threshold_rule(params))

    @classmethod
    def check(cls, params: Mapping[str, Any], base_dir: Path) -> None:
        """The INI (with its overrides) is valid and neat-python parses it; the threshold rule's
        values, and its ``max_species + 1`` species fit the population (``check_fits``)."""
        config = cls._config(params, base_dir)
        rule = cls.threshold_rule(params)
        if rule is not None:
            rc = config.reproduction_config
            try:
                check_fits(rule, config.pop_size, max(rc.min_species_size, rc.elitism))
            except ValueError as exc:
                raise ValueError(f"encog_threshold: {exc}") from None

    @classmethod
    def io_sizes(cls, params: Mapping[str, Any], base_dir: Path) -> tuple[int, int]:
        """``num_inputs`` and ``num_outputs`` of the INI (with overrides)."""
        gc = cls._config(params, base_dir).genome_config
        return gc.num_inputs, gc.num_outputs

    @classmethod
    def fingerprint_data(cls, params: Mapping[str, Any], base_dir: Path) -> str:
        """The INI's text: editing the INI reruns the trials that use it."""
        return (Path(base_dir) / params["ini"]).read_text()

    @classmethod
    def _checked_config(cls, setup: Setup) -> neat.Config:
        config = cls._config(setup.params, setup.base_dir)
        gc = config.genome_config
        if (gc.num_inputs, gc.num_outputs) != (setup.n_inputs, setup.n_outputs):
            raise ConfigError(
                f"{setup.params['ini']}: num_inputs/num_outputs = {gc.num_inputs}/{gc.num_outputs}, "
                f"but the task gives {setup.n_inputs} inputs and takes {setup.n_outputs} outputs")
        return config

    @classmethod
    def individuals(cls, setup: Setup) -> int:
        """The INI's ``pop_size``."""
        return int(cls._config(setup.params, setup.base_dir).pop_size)

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> Neat:
        """A new population; neat-python's ``random`` is seeded from ``rng``."""
        config = cls._checked_config(setup)
        return cls(setup, NeatPopulation(config, int(rng.integers(2**63))))

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> Neat:
        """Continue a run on a config rebuilt from the INI (never unpickled, see module doc)."""
        return cls(setup, NeatPopulation.from_state(cls._checked_config(setup), state))

    # -- ask / tell -------------------------------------------------------------------------
    @property
    def generation(self) -> int:  # type: ignore[override]
        """neat-python's generation counter."""
        return self.population.generation

    @property
    def config(self) -> neat.Config:
        """The neat-python config the population runs on."""
        return self.population.config

    def ask(self) -> CompiledPopulation:
        """The population, compiled (genomes in ascending key order)."""
        self._net = compile_population(self.population.ask(), self.config.genome_config,
                                       self._compiled)
        return self._net

    def tell(self, fitness: np.ndarray) -> GenerationStats:
        """neat-python's reproduction and speciation; the best genome's size from the compiled net."""
        net = self._net if self._net is not None else self.ask()
        stats = self.population.tell(fitness)
        b = int(np.argmax(np.asarray(fitness, dtype=np.float64)))
        stats.best_nodes = int(net.n_hidden[b] + net.n_outputs)
        stats.best_connections = int(net.n_connections[b])
        self._net = None
        return stats

    def state_dict(self) -> dict:
        """The population's state (the config is rebuilt, never pickled)."""
        return self.population.state_dict()

    # -- the champion ------------------------------------------------------------------------
    def _champion_parts(self) -> tuple[CompiledPopulation, dict]:
        """The best genome so far, compiled and as a dict: once per champion, though a trial's
        end asks for it in ``champion``, ``summary``, ``artifacts`` and its test episodes."""
        champ = self.population.best_genome
        if self._champion is None or self._champion[0] is not champ:
            self._champion = (champ, compile_population([champ], self.config.genome_config),
                              genome_to_dict(champ, self.config.genome_config))
        return self._champion[1], self._champion[2]

    def champion_controller(self) -> CompiledPopulation:
        """The best genome so far, compiled."""
        return self._champion_parts()[0]

    def champion(self) -> dict:
        """Fitness, size (nodes = hidden + outputs, as neat-python's ``size``) and the genome."""
        net, genome = self._champion_parts()
        return {"fitness": self.population.best_genome.fitness,
                "nodes": int(net.n_hidden[0] + net.n_outputs),
                "connections": int(net.n_connections[0]), "genome": genome}

    def summary(self) -> dict:
        """Hidden nodes and inputs used by the champion; how often neat-python needed fixing;
        with Encog's threshold rule, the last threshold."""
        net = self.champion_controller()
        out = {"hidden": int(net.n_hidden[0]),
               "inputs_used": [int(i) for i in np.flatnonzero(net.input_used[0])],
               "spawn_fixes": self.population.reproduction.spawn_fixes,
               "extinctions": self.population.extinctions}
        species = self.population.species
        if isinstance(species, AdjustingThreshold):  # Encog's rule: the threshold it reached
            out["compatibility_threshold"] = species.threshold
        return out

    def artifacts(self) -> dict[str, bytes]:
        """The champion as a neat-python genome pickle, rebuilt from JSON so its bytes are canonical."""
        import json
        import pickle

        data = json.loads(json.dumps(self._champion_parts()[1]))
        return {".genome.pkl": pickle.dumps(genome_from_dict(data), protocol=5)}
