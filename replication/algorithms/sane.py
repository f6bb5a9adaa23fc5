"""Hierarchical SANE: a neuron population and a blueprint population evolved together.

Moriarty, D. E. & Miikkulainen, R. (1996), "Efficient reinforcement learning through symbiotic
evolution", Machine Learning 22; Moriarty, D. E. & Miikkulainen, R. (1997), "Forming neural
networks through efficient and adaptive coevolution", Evolutionary Computation 5(4) (the
blueprint level). Settings and operators as Jang (2015) sec. 2.2 / 3.5.2.2 and Table 4 state
them, with the study's code where the text is silent (study README):

* A neuron is L (label, weight) genes (``nets/layered.py``); a blueprint is H neuron pointers;
  a network is the hidden layer its pointers name. Init: labels unique per neuron, weights
  U(-1, 1); pointers distinct within a blueprint.
* One generation = every blueprint's network evaluated once (one ask/tell round).
* Neuron fitness = mean score of the networks it took part in (Fig. 7; with repeats; a
  neuron in no network ranks last).
* Neurons: the top ``elite`` fraction stays; the rest is replaced by children of pairs from
  the top ``breed`` fraction, two per pair: a 1-point crossover child (prefix of one parent,
  then the other parent's genes in order, skipping labels already present) and a copy of one
  parent. Children mutate per gene with rate ``neuron_mutation``: a new unused label and the
  weight times U(-2, 2), clamped to [-1, 1].
* Blueprints: the same elitism and selection, two complementary 1-point crossover children
  per pair; per pointer, tier-1 (rate ``tier1``) points to a random neuron, tier-2 (rate
  ``tier2``) moves a pointer at a neuron that bred this generation to one of its children.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from replication.algorithms.base import GenerationStats, Setup, check_fitness
from replication.algorithms.params import DeclaredParams, defaults, param
from replication.nets.layered import LayeredPopulation, decode


@dataclass(frozen=True)
class SaneParams:
    """SANE's parameters (Jang 2015, Table 4): type, default and bounds, declared once."""

    n_neurons: int = param(800, 2, 100000)
    n_blueprints: int = param(100, 2, 100000)
    hidden: int = param(8, 1, 10000)
    genes: int = param(9, 1, 10000)
    breed: float = param(0.25, 0.0, 1.0, open_lo=True)
    elite: float = param(0.5, 0.0, 1.0, open_hi=True)
    neuron_mutation: float = param(0.1, 0.0, 1.0)
    tier1: float = param(0.1, 0.0, 1.0)
    tier2: float = param(0.5, 0.0, 1.0)


#: the defaults by name (derived from :class:`SaneParams`; the study's settings table shows them)
DEFAULTS: Mapping[str, Any] = defaults(SaneParams)


def _sizes(n: int, p: SaneParams, what: str) -> tuple[int, int, int]:
    """(elites, breeders, pairs) of a population of ``n``; ``ValueError`` if impossible."""
    n_elite, n_breed = int(round(n * p.elite)), int(round(n * p.breed))
    if n_breed < 2:
        raise ValueError(f"breed: top {p.breed} of {n} {what} is fewer than 2 parents")
    if (n - n_elite) % 2:
        raise ValueError(f"elite: {n - n_elite} {what} to replace is odd (two children per pair)")
    return n_elite, n_breed, (n - n_elite) // 2


class Sane(DeclaredParams):
    """Hierarchical SANE with its own numpy Generator (see the module docstring)."""

    name = "sane"
    population_param = "n_blueprints"  # individuals a generation evaluates
    Params = SaneParams
    extra_columns = ("neuron_best", "distinct_neurons")

    def __init__(self, setup: Setup, state: dict) -> None:
        self.setup = setup
        self.p = self.params(setup.params, setup.n_inputs + setup.n_outputs)
        self.rng: np.random.Generator = state["rng"]
        self.labels: np.ndarray = state["labels"]
        self.weights: np.ndarray = state["weights"]
        self.blueprints: np.ndarray = state["blueprints"]
        self.generation: int = state["generation"]
        self.best: dict | None = state["best"]
        self._asked = False

    @classmethod
    def params(cls, params: Mapping[str, Any], n_io: int | None = None) -> SaneParams:
        """Parameters with defaults; ``ValueError`` naming a bad or unknown key (the declared
        bounds, then the combinations)."""
        p = cls.resolved(params)
        if p.breed > p.elite:
            raise ValueError(f"breed: {p.breed} exceeds the elite fraction {p.elite} (parents must survive)")
        if n_io is not None and p.genes >= n_io:
            raise ValueError(f"genes: {p.genes} unique labels need more than {n_io} input+output nodes")
        if p.hidden > p.n_neurons:
            raise ValueError(f"hidden: {p.hidden} pointers exceed n_neurons {p.n_neurons}")
        _sizes(p.n_neurons, p, "neurons")
        _sizes(p.n_blueprints, p, "blueprints")
        return p

    @classmethod
    def check(cls, params: Mapping[str, Any], base_dir: Path) -> None:
        cls.params(params)

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> Sane:
        """Random neurons (unique labels, weights U(-1, 1)) and blueprints (distinct pointers)."""
        p = cls.params(setup.params, setup.n_inputs + setup.n_outputs)
        n_io = setup.n_inputs + setup.n_outputs
        labels = np.argsort(rng.random((p.n_neurons, n_io)), axis=1)[:, :p.genes]
        weights = rng.uniform(-1.0, 1.0, (p.n_neurons, p.genes))
        bps = np.argsort(rng.random((p.n_blueprints, p.n_neurons)), axis=1)[:, :p.hidden]
        return cls(setup, {"rng": rng, "labels": labels, "weights": weights, "blueprints": bps,
                           "generation": 0, "best": None})

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> Sane:
        return cls(setup, {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in state.items()})

    def state_dict(self) -> dict:
        """Arrays, the Generator (picklable), the generation and the champion."""
        return {"rng": self.rng, "labels": self.labels.copy(), "weights": self.weights.copy(),
                "blueprints": self.blueprints.copy(), "generation": self.generation,
                "best": None if self.best is None else dict(self.best)}

    def _networks(self, labels: np.ndarray, weights: np.ndarray, bps: np.ndarray) -> LayeredPopulation:
        return LayeredPopulation(*decode(labels, weights, bps, self.setup.n_inputs, self.setup.n_outputs))

    def ask(self) -> LayeredPopulation:
        """Every blueprint's network, one batch."""
        self._asked = True
        return self._networks(self.labels, self.weights, self.blueprints)

    def tell(self, fitness: np.ndarray) -> GenerationStats:
        """Neuron fitness from the networks' scores, then breed neurons, then blueprints."""
        if not self._asked:
            raise RuntimeError("tell() without ask()")
        fit = check_fitness(fitness, len(self.blueprints))
        self._asked = False
        b = int(np.argmax(fit))
        if self.best is None or fit[b] > self.best["fitness"]:
            ids = self.blueprints[b]
            self.best = {"fitness": float(fit[b]), "labels": self.labels[ids].copy(),
                         "weights": self.weights[ids].copy(), "generation": self.generation}
        n_f = self.neuron_fitness(fit)
        offspring = self._breed_neurons(n_f)
        self._breed_blueprints(fit, offspring)
        self.generation += 1
        return GenerationStats(
            best=float(fit[b]), mean=float(fit.mean()), std=float(fit.std()),
            best_nodes=self.p.hidden + self.setup.n_outputs,
            best_connections=self.p.hidden * self.p.genes,
            extra={"neuron_best": float(np.nanmax(n_f)) if np.isfinite(n_f).any() else None,
                   "distinct_neurons": int(np.unique(self.blueprints).size)})

    def neuron_fitness(self, fit: np.ndarray) -> np.ndarray:
        """Mean fitness of the networks each neuron took part in (Fig. 7); NaN if none."""
        n = self.p.n_neurons
        ptr = self.blueprints.ravel()
        total = np.bincount(ptr, weights=np.repeat(fit, self.p.hidden), minlength=n)
        count = np.bincount(ptr, minlength=n)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(count > 0, total / np.maximum(count, 1), np.nan)

    @staticmethod
    def _rank(values: np.ndarray) -> np.ndarray:
        """Indices best first (stable; NaN last)."""
        return np.argsort(-np.where(np.isnan(values), -np.inf, values), kind="stable")

    def _pairs(self, breeders: np.ndarray, n_pairs: int) -> tuple[np.ndarray, np.ndarray]:
        """First parents: the breeders in rank order (cycled); mates: another breeder at random."""
        first = breeders[np.arange(n_pairs) % len(breeders)]
        shift = self.rng.integers(1, len(breeders), n_pairs)
        pos = (np.arange(n_pairs) % len(breeders) + shift) % len(breeders)
        return first, breeders[pos]

    def _breed_neurons(self, n_f: np.ndarray) -> dict[int, list[int]]:
        """Replace the bottom neurons by children; returns parent slot -> child slots."""
        p, L, n_io = self.p, self.p.genes, self.setup.n_inputs + self.setup.n_outputs
        n_elite, n_breed, n_pairs = _sizes(p.n_neurons, p, "neurons")
        order = self._rank(n_f)
        slots = order[n_elite:]
        first, mate = self._pairs(order[:n_breed], n_pairs)
        lab, wt = self.labels.copy(), self.weights.copy()
        offspring: dict[int, list[int]] = {}
        for i in range(n_pairs):
            a, b = int(first[i]), int(mate[i])
            cut = int(self.rng.integers(1, L)) if L > 1 else 1
            child_l, child_w = list(lab[a, :cut]), list(wt[a, :cut])
            for j in list(range(cut, L)) + list(range(cut)):  # the rest of b, then b's start
                if len(child_l) == L:
                    break
                if lab[b, j] not in child_l:
                    child_l.append(lab[b, j])
                    child_w.append(wt[b, j])
            src = a if self.rng.random() < 0.5 else b
            for slot, (cl, cw) in zip(slots[2 * i:2 * i + 2],
                                      ((child_l, child_w), (list(lab[src]), list(wt[src])))):
                self.labels[slot], self.weights[slot] = self._mutate(np.array(cl), np.array(cw), n_io)
            offspring.setdefault(a, []).append(int(slots[2 * i]))
            offspring.setdefault(b, []).append(int(slots[2 * i]))
            offspring.setdefault(src, []).append(int(slots[2 * i + 1]))
        return offspring

    def _mutate(self, labels: np.ndarray, weights: np.ndarray, n_io: int) -> tuple[np.ndarray, np.ndarray]:
        """Per gene with rate ``neuron_mutation``: an unused label, weight x U(-2, 2) clamped to +-1."""
        hits = np.flatnonzero(self.rng.random(len(labels)) < self.p.neuron_mutation)
        for j in hits:
            free = np.setdiff1d(np.arange(n_io), labels)
            labels[j] = free[self.rng.integers(len(free))]
            weights[j] = np.clip(weights[j] * self.rng.uniform(-2.0, 2.0), -1.0, 1.0)
        return labels, weights

    def _breed_blueprints(self, fit: np.ndarray, offspring: dict[int, list[int]]) -> None:
        """Replace the bottom blueprints by mutated 1-point crossover children of the top ones."""
        p, H = self.p, self.p.hidden
        n_elite, n_breed, n_pairs = _sizes(p.n_blueprints, p, "blueprints")
        order = self._rank(fit)
        slots = order[n_elite:]
        first, mate = self._pairs(order[:n_breed], n_pairs)
        old = self.blueprints.copy()
        for i in range(n_pairs):
            cut = int(self.rng.integers(1, H)) if H > 1 else 1
            a, b = old[first[i]], old[mate[i]]
            for slot, child in zip(slots[2 * i:2 * i + 2], (np.r_[a[:cut], b[cut:]], np.r_[b[:cut], a[cut:]])):
                self.blueprints[slot] = self._mutate_blueprint(child, offspring)

    def _mutate_blueprint(self, child: np.ndarray, offspring: dict[int, list[int]]) -> np.ndarray:
        """Tier-1: a random neuron; tier-2 (other pointers): a child of the neuron pointed at."""
        child = child.copy()
        t1 = self.rng.random(len(child)) < self.p.tier1
        child[t1] = self.rng.integers(0, self.p.n_neurons, int(t1.sum()))
        t2 = (self.rng.random(len(child)) < self.p.tier2) & ~t1
        for j in np.flatnonzero(t2):
            kids = offspring.get(int(child[j]))
            if kids:
                child[j] = kids[int(self.rng.integers(len(kids)))]
        return child

    def champion(self) -> dict:
        """The best network seen: its fitness, size and neuron genes."""
        if self.best is None:
            raise RuntimeError("no generation told yet")
        return {"fitness": self.best["fitness"], "nodes": self.p.hidden + self.setup.n_outputs,
                "connections": self.p.hidden * self.p.genes, "generation": self.best["generation"],
                "labels": self.best["labels"].tolist(), "weights": self.best["weights"].tolist()}

    def champion_controller(self) -> LayeredPopulation:
        """The champion as a one-network batch."""
        c = self.champion()
        return self._networks(np.array(c["labels"]), np.array(c["weights"]),
                              np.arange(self.p.hidden)[None, :])

    def summary(self) -> dict:
        return {"best_generation": None if self.best is None else self.best["generation"],
                "distinct_neurons": int(np.unique(self.blueprints).size)}
