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
* ``BaseGene.crossover`` / ``copy`` and ``BaseGene.mutate`` per gene, connection and node:
  generic ``getattr``/``setattr`` over the attribute list and config lookups per gene. Here the
  same operations, in the same order, with the config values read once per generation
  (``neat_fast_mutate``). At CartPole's size (~8 connection and ~3 node genes) these dominate.
* ``configure_crossover`` rebuilds each parent's ``{innovation: gene}`` dict and key set for
  every child; here once per parent and generation, with whether its keys are acyclic (then
  no cycle check can fail and none runs; see :func:`configure_crossover`).

Every draw is still a draw of Python's global ``random`` (``random.random``, ``random.gauss``,
``random.choice``, the functions neat-python binds), in neat-python's order; structural
mutations still run neat-python's own methods. The genomes are plain ``neat.DefaultGenome``
objects whose gene objects carry the same attributes in the same order. The shortcuts apply
only to ``DefaultGenome`` with neat-python's default gene classes and attribute lists (see
:func:`supports`); anything else falls back to neat-python's methods.
``tests/test_neat_fast.py`` runs both side by side and compares the populations gene by gene.
"""

from __future__ import annotations

import math
import random
import warnings
from typing import Any

import neat
from neat.genes import DefaultConnectionGene, DefaultNodeGene
from neat.math_util import mean

from replication.algorithms.neat.fast_mutate import gene_mutator, nodes_supported
from replication.algorithms.neat.spawn_fix import SpawnFixReproduction

_new = object.__new__


def supports(genome_type: type, genome_config: Any) -> bool:
    """The shortcuts reproduce neat-python exactly for its own genome and gene classes only."""
    return (genome_type is neat.DefaultGenome
            and genome_config.connection_gene_type is DefaultConnectionGene
            and genome_config.node_gene_type is DefaultNodeGene
            and [a.name for a in DefaultConnectionGene._gene_attributes] == ["weight", "enabled"]
            and type(DefaultConnectionGene._gene_attributes[0]) is neat.attributes.FloatAttribute
            and type(DefaultConnectionGene._gene_attributes[1]) is neat.attributes.BoolAttribute
            and nodes_supported())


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


def _acyclic(conns: Any) -> bool:
    """Whether the directed graph of the connection keys ``conns`` has no cycle (Kahn)."""
    succ: dict = {}
    indeg: dict = {}
    for a, b in conns:
        if a == b:
            return False
        succ.setdefault(a, []).append(b)
        indeg[b] = indeg.get(b, 0) + 1
    todo = [n for n in succ if n not in indeg]
    while todo:
        for b in succ.get(todo.pop(), ()):
            indeg[b] -= 1
            if not indeg[b]:
                todo.append(b)
    return not any(indeg.values())


class _Parent:
    """A parent's ``{innovation: gene}`` dict and key ``set``, built as neat-python builds them,
    and (once asked) whether its connection keys are acyclic."""

    __slots__ = ("genome", "inn", "keys", "dag")

    def __init__(self, genome: neat.DefaultGenome) -> None:
        self.genome = genome  # held: its id stays its own while cached
        self.inn = {cg.innovation: cg for cg in genome.connections.values()}
        self.keys = set(self.inn.keys())
        self.dag: bool | None = None


def _parent(genome: neat.DefaultGenome, cache: dict | None) -> _Parent:
    """The :class:`_Parent` of ``genome``, from ``cache`` (by ``id``, one ``reproduce`` call).

    A parent is drawn for many children of one generation and never changes. A set built from
    the same keys in the same order has the same table, so ``set1 | set2`` iterates as
    neat-python's does.
    """
    if cache is None:
        return _Parent(genome)
    entry = cache.get(id(genome))
    if entry is None or entry.genome is not genome:
        entry = cache[id(genome)] = _Parent(genome)
    return entry


def configure_crossover(child: neat.DefaultGenome, genome1: neat.DefaultGenome,
                        genome2: neat.DefaultGenome, config: Any, cache: dict | None = None) -> None:
    """``DefaultGenome.configure_crossover`` of neat-python 2.0 with an incremental cycle check.

    Same gene order (the iteration order of the same set of innovation numbers, built the same
    way), the same draws (two per matching gene for weight and enabled, a third for the 75 %
    disable rule when a parent's gene is disabled), genes rejected by the cycle check after
    their draws, as there. ``creates_cycle(list(conns), (i, o))`` is ``i == o`` or ``i``
    reachable from ``o``; an ``i`` that no gene so far enters (every input pin) is not. Every
    inherited key is parent1's, so when parent1's keys are acyclic (as every genome neat-python
    builds feed-forward is) no check can fail and none is run. Node
    genes are ``BaseGene.copy`` / ``crossover`` written out: one draw per attribute, in
    ``DefaultNodeGene._gene_attributes`` order (bias, response, activation, aggregation,
    time_constant), set on a bare object in that order.
    """
    if genome1.fitness > genome2.fitness:
        parent1, parent2 = genome1, genome2
    else:
        parent1, parent2 = genome2, genome1
    if cache is None:
        p1, p2 = _parent(parent1, None), _parent(parent2, None)
    else:  # _parent(parent, cache), written out
        p1, p2 = cache.get(id(parent1)), cache.get(id(parent2))
        if p1 is None or p1.genome is not parent1:
            p1 = _parent(parent1, cache)
        if p2 is None or p2.genome is not parent2:
            p2 = _parent(parent2, cache)
    set1, set2 = p1.keys, p2.keys
    if set2 is set1:  # ``s | s`` skips the merge whose up-front resize neat-python's two sets get
        set2 = set(p2.inn.keys())
    all_innovations = set1 | set2
    rnd, cls = random.random, config.connection_gene_type
    get1, get2 = p1.inn.get, p2.inn.get
    conns, check = child.connections, config.feed_forward
    if check:
        if p1.dag is None:
            p1.dag = _acyclic(parent1.connections)
        check = not p1.dag  # the child's keys are parent1's: no subset of a DAG has a cycle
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
                    f"{cg1.key} and {cg2.key}. Treating as disjoint genes.", RuntimeWarning, stacklevel=2)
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
            heads_add(o)
        conns[key] = new
    nodes, nodes2, ncls = child.nodes, parent2.nodes, config.node_gene_type
    for key, ng1 in parent1.nodes.items():
        ng2 = nodes2.get(key)
        new = _new(ncls)
        new.key = key
        if ng2 is None:
            new.bias = ng1.bias
            new.response = ng1.response
            new.activation = ng1.activation
            new.aggregation = ng1.aggregation
            new.time_constant = ng1.time_constant
        else:
            new.bias = ng1.bias if rnd() > 0.5 else ng2.bias
            new.response = ng1.response if rnd() > 0.5 else ng2.response
            new.activation = ng1.activation if rnd() > 0.5 else ng2.activation
            new.aggregation = ng1.aggregation if rnd() > 0.5 else ng2.aggregation
            new.time_constant = ng1.time_constant if rnd() > 0.5 else ng2.time_constant
        nodes[key] = new


def _structure(config: Any) -> tuple:
    """The thresholds ``DefaultGenome.mutate`` compares its structural draws with, computed by
    the same expressions (once per generation instead of once per child)."""
    na, nd, ca, cd = (config.node_add_prob, config.node_delete_prob, config.conn_add_prob,
                      config.conn_delete_prob)
    if config.single_structural_mutation:
        div = max(1, (na + nd + ca + cd))
        return True, na / div, (na + nd) / div, (na + nd + ca) / div, (na + nd + ca + cd) / div
    return False, na, nd, ca, cd


def _mutate_structure(child: neat.DefaultGenome, config: Any, thresholds: tuple) -> None:
    """The structural part of ``DefaultGenome.mutate`` (neat-python's own operators)."""
    single, t1, t2, t3, t4 = thresholds
    rnd = random.random
    if single:
        r = rnd()
        if r < t1:
            child.mutate_add_node(config)
        elif r < t2:
            child.mutate_delete_node(config)
        elif r < t3:
            child.mutate_add_connection(config)
        elif r < t4:
            child.mutate_delete_connection()
    else:
        if rnd() < t1:
            child.mutate_add_node(config)
        if rnd() < t2:
            child.mutate_delete_node(config)
        if rnd() < t3:
            child.mutate_add_connection(config)
        if rnd() < t4:
            child.mutate_delete_connection()


def mutate(child: neat.DefaultGenome, config: Any) -> None:
    """``DefaultGenome.mutate``: structure (neat-python's operators), then every gene written out
    (:func:`~replication.algorithms.neat.fast_mutate.gene_mutator`)."""
    _mutate_structure(child, config, _structure(config))
    gene_mutator(config)(child)


def _inline_choice_matches() -> bool:
    """Whether ``random.choice(seq)`` is ``seq[r]`` with ``r`` drawn by ``getrandbits`` as
    :meth:`FastReproduction.reproduce` writes it out (checked on seeded generators at import)."""
    if getattr(random.choice, "__self__", None) is not getattr(random.getrandbits, "__self__", 0):
        return False
    ref, own = random.Random(20261212), random.Random(20261212)
    for n in (1, 2, 3, 5, 8, 13, 30, 100, 1000):
        seq = list(range(n))
        for _ in range(5):
            expected = ref.choice(seq)
            k = n.bit_length()
            r = own.getrandbits(k)
            while r >= n:
                r = own.getrandbits(k)
            if seq[r] != expected or own.getstate() != ref.getstate():
                return False
    return True


_INLINE_CHOICE = _inline_choice_matches()


class FastReproduction(SpawnFixReproduction):
    """:class:`SpawnFixReproduction` whose children are made by the exact shortcuts above.

    ``reproduce`` is neat-python 2.0's ``DefaultReproduction.reproduce`` line for line, except
    that ``child.configure_crossover`` and ``child.mutate`` become :func:`configure_crossover`
    and :func:`mutate` when :func:`supports` holds, and ``random.choice`` of the parents is
    written out (``seq[getrandbits]`` with rejection, as Python's ``choice``; checked at import).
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
        if self.reporters.reporters:  # a message nobody would receive otherwise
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
        if fast:
            mutate_genes, thresholds, parents = gene_mutator(gc), _structure(gc), {}
        new_population = {}
        species.species = {}
        getrandbits, genome_type = random.getrandbits, config.genome_type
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
            n = len(old_members)
            k = n.bit_length()
            inline = _INLINE_CHOICE and n > 0
            while spawn > 0:
                spawn -= 1
                if inline:  # random.choice(old_members), twice
                    r = getrandbits(k)
                    while r >= n:
                        r = getrandbits(k)
                    parent1_id, parent1 = old_members[r]
                    r = getrandbits(k)
                    while r >= n:
                        r = getrandbits(k)
                    parent2_id, parent2 = old_members[r]
                else:
                    parent1_id, parent1 = random.choice(old_members)
                    parent2_id, parent2 = random.choice(old_members)
                gid = next(self.genome_indexer)
                if fast:  # DefaultGenome.__init__ written out: key, connections, nodes, fitness
                    child = _new(genome_type)
                    child.key, child.connections, child.nodes, child.fitness = gid, {}, {}, None
                    configure_crossover(child, parent1, parent2, gc, parents)
                    _mutate_structure(child, gc, thresholds)
                    mutate_genes(child)
                else:
                    child = config.genome_type(gid)
                    child.configure_crossover(parent1, parent2, gc)
                    child.mutate(gc)
                new_population[gid] = child
                self.ancestors[gid] = (parent1_id, parent2_id)
        return new_population
