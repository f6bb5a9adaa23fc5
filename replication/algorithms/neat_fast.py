"""Exact shortcuts in neat-python 2.0's reproduction: the same genomes, the same ``random`` draws.

At 500 inputs a full-start genome has 500 connection genes, and neat-python's reproduction
spends most of its time on three things per child (profiled with cProfile on
``NeatPopulation.tell``):

* ``DefaultGenome.configure_crossover`` calls ``neat.graphs.creates_cycle(list(self.connections),
  key)`` for every inherited gene: a new list and a scan of all genes so far, O(genes^2) per
  child (about 60 % of the generation). ``creates_cycle(conns, (i, o))`` is exactly "i == o, or
  i is reachable from o over conns"; here the child keeps the set of connection heads and a
  successor list as genes arrive, so an ``i`` that no gene enters (every input pin) is answered
  at once and the rest by a depth-first search.
* ``BaseGene.crossover`` / ``copy`` and ``BaseGene.mutate`` with ``FloatAttribute`` /
  ``BoolAttribute.mutate_value`` per connection gene: generic ``getattr``/``setattr`` over the
  attribute list and config lookups per gene. Here the same operations, in the same order, with
  the config values read once per generation.

Every draw is still a draw of Python's global ``random`` (``random.random``, ``random.gauss``,
the functions neat-python binds), in neat-python's order; structural mutations and node genes
(a handful per genome) still run neat-python's own methods. The genomes are plain
``neat.DefaultGenome`` objects whose gene objects carry the same attributes in the same order.
The shortcuts apply only to ``DefaultGenome`` with neat-python's default gene classes and
attribute lists; anything else falls back to neat-python's methods. ``tests/test_neat_fast.py``
runs both side by side and compares the populations gene by gene.
"""

from __future__ import annotations

import math
import random
import warnings
from typing import Any

import neat
from neat.genes import DefaultConnectionGene, DefaultNodeGene
from neat.math_util import mean

from replication.algorithms.neat_config import SpawnFixReproduction

_new = object.__new__


def supports(genome_type: type, genome_config: Any) -> bool:
    """The shortcuts reproduce neat-python exactly for its own genome and gene classes only."""
    return (genome_type is neat.DefaultGenome
            and genome_config.connection_gene_type is DefaultConnectionGene
            and genome_config.node_gene_type is DefaultNodeGene
            and [a.name for a in DefaultConnectionGene._gene_attributes] == ["weight", "enabled"]
            and type(DefaultConnectionGene._gene_attributes[0]) is neat.attributes.FloatAttribute
            and type(DefaultConnectionGene._gene_attributes[1]) is neat.attributes.BoolAttribute)


def _reaches(conns: dict, succ: dict | None, start: Any, target: Any) -> tuple[bool, dict]:
    """Whether ``target`` is reachable from ``start`` over the keys of ``conns`` (depth first).

    ``succ`` is the successor lists of ``conns``, built here on first use and then kept up to
    date by the caller, so genomes whose genes never need a search never pay for the lists.
    """
    if succ is None:
        succ = {}
        for a, b in conns:
            succ.setdefault(a, []).append(b)
    seen, todo = {start}, [start]
    while todo:
        for b in succ.get(todo.pop(), ()):
            if b == target:
                return True, succ
            if b not in seen:
                seen.add(b)
                todo.append(b)
    return False, succ


def configure_crossover(child: neat.DefaultGenome, genome1: neat.DefaultGenome,
                        genome2: neat.DefaultGenome, config: Any) -> None:
    """``DefaultGenome.configure_crossover`` of neat-python 2.0 with an incremental cycle check.

    Same gene order (the iteration order of the same set of innovation numbers, built the same
    way), the same draws (two per matching gene for weight and enabled, a third for the 75 %
    disable rule when a parent's gene is disabled), genes rejected by the cycle check after
    their draws, as there. ``creates_cycle(list(conns), (i, o))`` is ``i == o`` or ``i``
    reachable from ``o``; an ``i`` that no gene so far enters (every input pin) is not.
    """
    if genome1.fitness > genome2.fitness:
        parent1, parent2 = genome1, genome2
    else:
        parent1, parent2 = genome2, genome1
    inn1 = {cg.innovation: cg for cg in parent1.connections.values()}
    inn2 = {cg.innovation: cg for cg in parent2.connections.values()}
    all_innovations = set(inn1.keys()) | set(inn2.keys())
    rnd, cls = random.random, config.connection_gene_type
    get1, get2 = inn1.get, inn2.get
    conns, check = child.connections, config.feed_forward
    heads: set = set()
    heads_add = heads.add
    succ = None
    for innovation_num in all_innovations:
        cg1 = get1(innovation_num)
        if cg1 is None:
            continue  # genes only in parent2 (less fit) are not inherited
        cg2 = get2(innovation_num)
        key = cg1.key
        new = _new(cls)  # attributes set in __init__'s order: key, innovation, weight, enabled
        new.key = key
        new.innovation = cg1.innovation
        if cg2 is not None and cg2.key == key:
            e1, e2 = cg1.enabled, cg2.enabled
            new.weight = cg1.weight if rnd() > 0.5 else cg2.weight
            new.enabled = e1 if rnd() > 0.5 else e2
            if not e1 or not e2:
                if rnd() < 0.75:
                    new.enabled = False
        else:
            if cg2 is not None:
                warnings.warn(
                    f"Innovation number collision: innovation {innovation_num} assigned to both "
                    f"{cg1.key} and {cg2.key}. Treating as disjoint genes.", RuntimeWarning)
            new.weight = cg1.weight
            new.enabled = cg1.enabled
        if check:
            i, o = key
            if i == o:
                continue
            if i in heads:
                found, succ = _reaches(conns, succ, o, i)
                if found:
                    continue
            if succ is not None and key not in conns:
                succ.setdefault(i, []).append(o)
        conns[key] = new
        heads_add(key[1])
    nodes2 = parent2.nodes
    for key, ng1 in parent1.nodes.items():
        ng2 = nodes2.get(key)
        child.nodes[key] = ng1.copy() if ng2 is None else ng1.crossover(ng2)


def _mutate_structure(child: neat.DefaultGenome, config: Any) -> None:
    """The structural part of ``DefaultGenome.mutate`` (neat-python's own operators)."""
    if config.single_structural_mutation:
        div = max(1, (config.node_add_prob + config.node_delete_prob +
                      config.conn_add_prob + config.conn_delete_prob))
        r = random.random()
        if r < (config.node_add_prob / div):
            child.mutate_add_node(config)
        elif r < ((config.node_add_prob + config.node_delete_prob) / div):
            child.mutate_delete_node(config)
        elif r < ((config.node_add_prob + config.node_delete_prob +
                   config.conn_add_prob) / div):
            child.mutate_add_connection(config)
        elif r < ((config.node_add_prob + config.node_delete_prob +
                   config.conn_add_prob + config.conn_delete_prob) / div):
            child.mutate_delete_connection()
    else:
        if random.random() < config.node_add_prob:
            child.mutate_add_node(config)
        if random.random() < config.node_delete_prob:
            child.mutate_delete_node(config)
        if random.random() < config.conn_add_prob:
            child.mutate_add_connection(config)
        if random.random() < config.conn_delete_prob:
            child.mutate_delete_connection()


def _inline_gauss_matches() -> bool:
    """Whether this Python's ``random.gauss`` is the Box-Muller pair that :func:`mutate` inlines."""
    ref, own = random.Random(20261212), random.Random(20261212)
    for k in range(7):
        expected = ref.gauss(0.1 * k, 0.5)
        z = own.gauss_next
        if z is None:
            x2pi = own.random() * _TWOPI
            g2rad = math.sqrt(-2.0 * math.log(1.0 - own.random()))
            z, own.gauss_next = math.cos(x2pi) * g2rad, math.sin(x2pi) * g2rad
        else:
            own.gauss_next = None
        if 0.1 * k + z * 0.5 != expected or own.getstate() != ref.getstate():
            return False
    return True


_TWOPI = 2.0 * math.pi
_INLINE_GAUSS = _inline_gauss_matches()


def mutate(child: neat.DefaultGenome, config: Any) -> None:
    """``DefaultGenome.mutate``: structure, then every connection gene, then every node gene.

    A connection gene's mutation is ``FloatAttribute.mutate_value`` for the weight and
    ``BoolAttribute.mutate_value`` for enabled, written out with the config values read once;
    ``random.gauss(0, power)`` is inlined (Python's Box-Muller with its cached second value in
    ``gauss_next``, checked against ``random.gauss`` at import; otherwise it is called).
    """
    _mutate_structure(child, config)
    if not _INLINE_GAUSS:
        for cg in child.connections.values():
            cg.mutate(config)
        for ng in child.nodes.values():
            ng.mutate(config)
        return
    weight_attr = DefaultConnectionGene._gene_attributes[0]
    mr, rr = config.weight_mutate_rate, config.weight_replace_rate
    mp, lo, hi = config.weight_mutate_power, config.weight_min_value, config.weight_max_value
    replace_below = rr + mr
    emr = config.enabled_mutate_rate
    rate_if_true = emr + config.enabled_rate_to_false_add
    rate_if_false = emr + config.enabled_rate_to_true_add
    rnd = random.random
    state = rnd.__self__  # the instance behind the module functions neat-python calls
    sqrt, log, cos, sin = math.sqrt, math.log, math.cos, math.sin
    gnext = state.gauss_next
    for cg in child.connections.values():
        r = rnd()
        if r < mr:
            z = gnext
            if z is None:
                x2pi = rnd() * _TWOPI
                g2rad = sqrt(-2.0 * log(1.0 - rnd()))
                z = cos(x2pi) * g2rad
                gnext = sin(x2pi) * g2rad
            else:
                gnext = None
            v = cg.weight + (0.0 + z * mp)
            if hi < v:  # max(min(v, hi), lo), as FloatAttribute.clamp
                v = hi
            if lo > v:
                v = lo
            cg.weight = v
        elif r < replace_below:
            state.gauss_next = gnext
            cg.weight = weight_attr.init_value(config)
            gnext = state.gauss_next
        rate = rate_if_true if cg.enabled else rate_if_false
        if rate > 0:
            if rnd() < rate:
                cg.enabled = rnd() < 0.5
    state.gauss_next = gnext
    for ng in child.nodes.values():
        ng.mutate(config)


class FastReproduction(SpawnFixReproduction):
    """:class:`SpawnFixReproduction` whose children are made by the exact shortcuts above.

    ``reproduce`` is neat-python 2.0's ``DefaultReproduction.reproduce`` line for line, except
    that ``child.configure_crossover`` and ``child.mutate`` become :func:`configure_crossover`
    and :func:`mutate` when :func:`supports` holds.
    """

    def reproduce(self, config, species, pop_size, generation):
        config.genome_config.innovation_tracker = self.innovation_tracker
        self.innovation_tracker.reset_generation()
        all_fitnesses = []
        remaining_species = []
        for stag_sid, stag_s, stagnant in self.stagnation.update(species, generation):
            if stagnant:
                self.reporters.species_stagnant(stag_sid, stag_s)
            else:
                all_fitnesses.extend(m.fitness for m in stag_s.members.values())
                remaining_species.append(stag_s)
        if not remaining_species:
            species.species = {}
            return {}
        min_fitness = min(all_fitnesses)
        max_fitness = max(all_fitnesses)
        fitness_range = max(1.0, max_fitness - min_fitness)
        for afs in remaining_species:
            msf = mean([m.fitness for m in afs.members.values()])
            afs.adjusted_fitness = (msf - min_fitness) / fitness_range
        adjusted_fitnesses = [s.adjusted_fitness for s in remaining_species]
        avg_adjusted_fitness = mean(adjusted_fitnesses)
        self.reporters.info(f"Average adjusted fitness: {avg_adjusted_fitness:.3f}")
        previous_sizes = [len(s.members) for s in remaining_species]
        rc = self.reproduction_config
        min_species_size = max(rc.min_species_size, rc.elitism)
        spawn_amounts = self.compute_spawn(adjusted_fitnesses, previous_sizes, pop_size,
                                           min_species_size)
        spawn_amounts = self._adjust_spawn_exact(spawn_amounts, pop_size, min_species_size)

        gc = config.genome_config
        fast = supports(config.genome_type, gc)
        new_population = {}
        species.species = {}
        for spawn, s in zip(spawn_amounts, remaining_species):
            spawn = max(spawn, rc.elitism)
            assert spawn > 0
            old_members = list(s.members.items())
            s.members = {}
            species.species[s.key] = s
            old_members.sort(reverse=True, key=lambda x: (x[1].fitness, x[0]))
            if rc.elitism > 0:
                for i, m in old_members[:rc.elitism]:
                    new_population[i] = m
                    spawn -= 1
            if spawn <= 0:
                continue
            repro_cutoff = int(math.ceil(rc.survival_threshold * len(old_members)))
            repro_cutoff = max(repro_cutoff, 2)
            old_members = old_members[:repro_cutoff]
            while spawn > 0:
                spawn -= 1
                parent1_id, parent1 = random.choice(old_members)
                parent2_id, parent2 = random.choice(old_members)
                gid = next(self.genome_indexer)
                child = config.genome_type(gid)
                if fast:
                    configure_crossover(child, parent1, parent2, gc)
                    mutate(child, gc)
                else:
                    child.configure_crossover(parent1, parent2, gc)
                    child.mutate(gc)
                new_population[gid] = child
                self.ancestors[gid] = (parent1_id, parent2_id)
        return new_population
