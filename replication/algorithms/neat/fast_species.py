"""neat-python 2.0's speciation with genome distances computed over arrays, bit for bit.

``DefaultSpeciesSet.speciate`` computes ``DefaultGenome.distance`` for every (representative,
genome) pair it needs, through ``GenomeDistanceCache``; each distance loops in Python over
the genes of the first genome (``self``) and sums ``DefaultConnectionGene.distance`` /
``DefaultNodeGene.distance`` terms. At 500 inputs that is 500 gene distances per pair.

:class:`FastSpeciesSet` runs the same ``speciate`` (same order, same cache semantics: a pair is
computed once with the genome asked first as ``self`` and stored both ways) but computes the
distances of one ``self`` genome to every genome of the population at once: the population's
genes are laid out in dense (genome x gene) arrays, the terms are the same IEEE operations as
neat-python's (``abs`` of the difference, ``+ 1.0`` where flags differ, times the weight
coefficient), and they are summed sequentially in ``self``'s gene order with ``np.cumsum``
(strictly sequential, unlike ``np.sum``'s pairwise summation); absent genes add ``+0.0``, which
changes no sum (a trailing ``+ 0.0`` turns a ``-0.0`` into Python's ``0.0``). The results are
the Python floats neat-python computes; ``tests/test_neat_fast.py`` compares whole runs.

Small genomes (CartPole's ~8 connection genes, where the array set-up costs more than it
saves) get the same ``speciate`` with ``fast_distance.genome_distance``: neat-python's
distance written out, the same float operations in the same order. The mean and standard
deviation of the distances, which neat-python computes only for a ``reporters.info`` message,
are skipped when no reporter is attached.
"""

from __future__ import annotations

from typing import Any

import neat
import numpy as np
from neat.math_util import mean, stdev
from neat.species import Species

from replication.algorithms.neat.fast import supports
from replication.algorithms.neat.fast_distance import genome_distance, genome_distances

_MIN_GENES = 40  # mean connection genes per genome below which neat-python's loop is faster
_NONE = np.iinfo(np.int64).min  # no gene id: ids are counters (connections) or node keys >= 0


class _Genes:
    """One genome's genes as arrays, in its dicts' order (connections, then nodes)."""

    __slots__ = ("genome", "c_id", "c_w", "c_en", "n_id", "n_val", "n_str")

    def __init__(self, genome: Any, ids: dict, strings: dict) -> None:
        self.genome = genome  # held so that id(genome) stays this genome's while cached
        conns = genome.connections.values()
        self.c_id = np.array([ids.setdefault(c.key, len(ids)) for c in conns], dtype=np.int64)
        self.c_w = np.array([c.weight for c in conns], dtype=np.float64)
        self.c_en = np.array([bool(c.enabled) for c in conns], dtype=bool)
        nodes = genome.nodes.values()
        self.n_id = np.array([n.key for n in nodes], dtype=np.int64)
        self.n_val = np.array([(n.bias, n.response, n.time_constant) for n in nodes],
                              dtype=np.float64).reshape(-1, 3)
        self.n_str = np.array([(strings.setdefault(n.activation, len(strings)),
                                strings.setdefault(n.aggregation, len(strings))) for n in nodes],
                              dtype=np.int64).reshape(-1, 2)


def _dense(ids: list[np.ndarray], values: list[np.ndarray]):
    """Rows = genomes, columns = the sorted distinct ids; presence mask and the values."""
    lens = np.array([len(i) for i in ids])
    flat = np.concatenate(ids)
    cols = np.unique(np.append(flat, _NONE))  # a column no gene has: never empty
    rows = np.repeat(np.arange(len(ids)), lens)
    where = np.searchsorted(cols, flat)
    present = np.zeros((len(ids), len(cols)), dtype=bool)
    present[rows, where] = True
    dense = []
    for v in values:
        flat_v = np.concatenate(v)
        arr = np.zeros((len(ids), len(cols)) + flat_v.shape[1:], dtype=flat_v.dtype)
        arr[rows, where] = flat_v
        dense.append(arr)
    return cols, lens, present, dense


def _columns(cols: np.ndarray, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Column of each id (any column where absent from every genome) and whether it exists."""
    pos = np.minimum(np.searchsorted(cols, ids), len(cols) - 1)
    return pos, cols[pos] == ids


def _part(terms: np.ndarray, match: np.ndarray, n_self: int, n_other: np.ndarray,
          disjoint_coef: float) -> np.ndarray:
    """``(sum of homologous terms + c_disjoint * disjoint) / max(len)`` as neat-python, per row."""
    terms = np.where(match, terms, 0.0)
    total = (np.cumsum(terms, axis=1)[:, -1] + 0.0 if terms.shape[1]
             else np.zeros(len(n_other)))
    matches = match.sum(axis=1)
    disjoint = (n_other - matches) + (n_self - matches)
    biggest = np.maximum(n_self, n_other)
    out = np.zeros(len(n_other))
    some = biggest > 0
    out[some] = (total[some] + disjoint_coef * disjoint[some]) / biggest[some]
    return out


class _Population:
    """A population's genes in dense arrays: distances of any genome to all of its members."""

    def __init__(self, genes: list[_Genes], config: Any) -> None:
        self.config = config
        self.c_cols, self.c_len, self.c_has, (self.c_w, self.c_en) = _dense(
            [g.c_id for g in genes], [[g.c_w for g in genes], [g.c_en for g in genes]])
        self.n_cols, self.n_len, self.n_has, (self.n_val, self.n_str) = _dense(
            [g.n_id for g in genes], [[g.n_val for g in genes], [g.n_str for g in genes]])

    def distances(self, g: _Genes) -> list[float]:
        """``g.genome.distance(member, config)`` for every member, as Python floats."""
        cfg = self.config
        wc, dc = cfg.compatibility_weight_coefficient, cfg.compatibility_disjoint_coefficient
        pos, exists = _columns(self.n_cols, g.n_id)
        match = self.n_has[:, pos] & exists
        v = np.abs(g.n_val[None, :, :] - self.n_val[:, pos, :])
        d = (v[..., 0] + v[..., 1]) + v[..., 2]
        strings = self.n_str[:, pos, :]
        d = d + (g.n_str[None, :, 0] != strings[..., 0])
        d = d + (g.n_str[None, :, 1] != strings[..., 1])
        node = _part(d * wc, match, len(g.n_id), self.n_len, dc)
        pos, exists = _columns(self.c_cols, g.c_id)
        match = self.c_has[:, pos] & exists
        d = np.abs(g.c_w[None, :] - self.c_w[:, pos]) + (g.c_en[None, :] != self.c_en[:, pos])
        conn = _part(d * wc, match, len(g.c_id), self.c_len, dc)
        return (node + conn).tolist()


class FastSpeciesSet(neat.DefaultSpeciesSet):
    """``DefaultSpeciesSet`` whose ``speciate`` gets its distances from :class:`_Population`.

    Gene arrays are cached per genome object between generations (elites and representatives
    recur); neat-python never changes a genome once reproduction has made it. Genome classes
    other than neat-python's own (see ``fast.supports``) get neat-python's ``speciate``;
    populations of small genomes (fewer than ``_MIN_GENES`` connection genes on average) the
    written-out distance. The same result in every case.
    """

    def __init__(self, config, reporters) -> None:
        super().__init__(config, reporters)
        self._ids: dict = {}
        self._strings: dict = {}
        self._cache: dict[int, _Genes] = {}

    def _genes(self, genome: Any) -> _Genes:
        entry = self._cache.get(id(genome))
        if entry is None or entry.genome is not genome:
            entry = self._cache[id(genome)] = _Genes(genome, self._ids, self._strings)
        return entry

    def speciate(self, config, population, generation):
        """``DefaultSpeciesSet.speciate`` of neat-python 2.0 with faster, identical distances."""
        if not supports(config.genome_type, config.genome_config):
            return super().speciate(config, population, generation)
        assert isinstance(population, dict)
        gc = config.genome_config
        distances: dict[tuple, float] = {}
        if sum(len(g.connections) for g in population.values()) < _MIN_GENES * len(population):
            wc = gc.compatibility_weight_coefficient
            dc = gc.compatibility_disjoint_coefficient

            ahead: dict[tuple, float] = {}  # computed by prefetch, not yet asked for

            def distance(genome0, genome1) -> float:  # GenomeDistanceCache.__call__
                g0, g1 = genome0.key, genome1.key
                d = distances.get((g0, g1))
                if d is None:
                    d = ahead.pop((g0, g1), None)
                    if d is None:
                        d = genome_distance(genome0, genome1, wc, dc)
                    distances[g0, g1] = d
                    distances[g1, g0] = d
                return d

            def prefetch(genome0, genomes) -> None:  # distance(genome0, g) will be asked for each
                g0 = genome0.key
                todo = [g for g in genomes if (g0, g.key) not in distances]
                for g, d in zip(todo, genome_distances(genome0, todo, wc, dc)):
                    ahead[g0, g.key] = d

            def distances_from(genome0, genomes) -> list[float]:  # distance(genome0, g) for each
                g0 = genome0.key  # genomes are distinct: the misses, computed in their order
                todo = [g for g in genomes if (g0, g.key) not in distances]
                for g, d in zip(todo, genome_distances(genome0, todo, wc, dc)):
                    distances[g0, g.key] = d
                    distances[g.key, g0] = d
                return [distances[g0, g.key] for g in genomes]
        else:
            order = {gid: n for n, gid in enumerate(sorted(population))}
            pop = _Population([self._genes(population[gid]) for gid in sorted(population)], gc)
            rows: dict[int, list[float]] = {}

            def distance(genome0, genome1) -> float:  # GenomeDistanceCache.__call__
                g0, g1 = genome0.key, genome1.key
                d = distances.get((g0, g1))
                if d is None:
                    row = rows.get(id(genome0))
                    if row is None:
                        row = rows[id(genome0)] = pop.distances(self._genes(genome0))
                    d = row[order[g1]]
                    distances[g0, g1] = d
                    distances[g1, g0] = d
                return d

            def distances_from(genome0, genomes) -> list[float]:  # distance(genome0, g) for each
                return [distance(genome0, g) for g in genomes]

            def prefetch(genome0, genomes) -> None:  # rows are computed per genome0 anyway
                pass

        compatibility_threshold = self.species_set_config.compatibility_threshold
        unspeciated = list(sorted(population.keys()))
        new_representatives = {}
        new_members = {}
        # min(candidates, key=distance) written out: the first of the smallest, as ``min``
        for sid in sorted(self.species.keys()):
            rep = self.species[sid].representative
            genomes = [population[gid] for gid in unspeciated]
            new_rep = None
            for d, g in zip(distances_from(rep, genomes), genomes):
                if new_rep is None or d < best:  # noqa: F821  (bound with new_rep)
                    best, new_rep = d, g
            if new_rep is None:
                raise ValueError("min() arg is an empty sequence")  # as neat-python's min
            new_rid = new_rep.key
            new_representatives[sid] = new_rid
            new_members[sid] = [new_rid]
            unspeciated.remove(new_rid)
        # Phase 2 asks distance(rep, g) for every representative at g's turn: a representative's
        # distances to the genomes after it are computed ahead in one batch (the same pairs,
        # ``rep`` as ``self``; the cache still fills in neat-python's order).
        for rid in new_representatives.values():
            prefetch(population[rid], [population[gid] for gid in unspeciated])
        for n, gid in enumerate(unspeciated):  # neat-python pops them from the front: same order
            g = population[gid]
            best_sid = None
            for sid, rid in new_representatives.items():
                d = distance(population[rid], g)
                if d < compatibility_threshold and (best_sid is None or d < best):
                    best, best_sid = d, sid
            if best_sid is not None:
                new_members[best_sid].append(gid)
            else:
                sid = next(self.indexer)
                new_representatives[sid] = gid
                new_members[sid] = [gid]
                prefetch(g, [population[k] for k in unspeciated[n + 1:]])

        self.genome_to_species = {}
        for sid in sorted(new_representatives.keys()):
            rid = new_representatives[sid]
            s = self.species.get(sid)
            if s is None:
                s = Species(sid, generation)
                self.species[sid] = s
            members = new_members[sid]
            for gid in members:
                self.genome_to_species[gid] = sid
            member_dict = {gid: population[gid] for gid in members}
            s.update(population[rid], member_dict)

        if self._cache:
            keep = {id(g) for g in population.values()}
            self._cache = {k: v for k, v in self._cache.items() if k in keep}
        if len(population) > 1 and self.reporters.reporters:  # a message nobody would receive
            gdmean = mean(distances.values())
            gdstdev = stdev(distances.values())
            self.reporters.info(
                f'Mean genetic distance {gdmean:.3f}, standard deviation {gdstdev:.3f}')
