"""EANT2's structural operators on the linear genome (Siebel & Sommer 2007, Sec. 3.3.1, 3.3.4).

Initial networks are minimal: one linear neuron per output, each connected to about 50 % of
the inputs (every input with probability 1/2, at least one). Structural exploration applies one
of: add a connection (an input, a forward jumper or a recurrent jumper, chosen uniformly, as in
the Rust reference implementation ``pengowen123/eant2``), remove a connection, add a
sub-network (a new tanh neuron fed by about 50 % of the inputs, placed under a random neuron)
and add a bias. Every operator chooses uniformly among all of its valid placements and keeps
the genome valid (``tests/test_eant2.py`` checks it over many seeds). New genes start at weight
0, so a mutation does not change the network's function (the new neuron's input weights are
drawn in U(-1, 1) so that CMA-ES does not start on a saddle); their age is 0.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from replication.algorithms.params import param
from replication.nets.linear_genome import BIAS, INPUT, JF, JR, NEURON, Genome, parents


@dataclass(frozen=True)
class MutationWeights:
    """The structural operators' relative weights (the Rust reference implementation's example)."""

    add_connection: float = param(2.0, 0.0)
    remove_connection: float = param(2.0, 0.0)
    add_neuron: float = param(1.0, 0.0)
    add_bias: float = param(1.0, 0.0)


OPERATORS = tuple(f.name for f in dataclasses.fields(MutationWeights))


def _some_inputs(rng: np.random.Generator, n_inputs: int) -> list[int]:
    chosen = np.flatnonzero(rng.random(n_inputs) < 0.5)
    if len(chosen) == 0:
        chosen = np.array([rng.integers(n_inputs)])
    return [int(i) for i in chosen]


def minimal_genome(n_inputs: int, n_outputs: int, rng: np.random.Generator) -> Genome:
    """A random minimal network (Sec. 3.3.1), all weights 0: it does not move the robot."""
    g = Genome([], [], [], [], [], next_id=n_outputs)
    for o in range(n_outputs):
        ins = _some_inputs(rng, n_inputs)
        g.kind += [NEURON] + [INPUT] * len(ins)
        g.ref += [o] + ins
        g.arity += [len(ins)] + [0] * len(ins)
        g.weight += [1.0] + [0.0] * len(ins)
        g.age += [0] * (len(ins) + 1)
    return g


def _children(g: Genome, par: list[int], p: int) -> list[int]:
    return [i for i, q in enumerate(par) if q == p]


def _insert(g: Genome, parent_pos: int, genes: list[tuple[int, int, int, float]]) -> None:
    """Insert genes (kind, ref, arity, weight) right after the neuron at ``parent_pos``."""
    at = parent_pos + 1
    for off, (k, r, a, w) in enumerate(genes):
        g.kind.insert(at + off, k)
        g.ref.insert(at + off, r)
        g.arity.insert(at + off, a)
        g.weight.insert(at + off, w)
        g.age.insert(at + off, 0)
    g.arity[parent_pos] += 1


def _choose(rng: np.random.Generator, options: list) -> object | None:
    return options[int(rng.integers(len(options)))] if options else None


def _place(g: Genome, rng: np.random.Generator, kind: int, opts: list[tuple[int, int]]) -> bool:
    """Add one gene of ``kind`` at a placement (parent position, ref) drawn uniformly from ``opts``."""
    pick = _choose(rng, opts)
    if pick is None:
        return False
    _insert(g, pick[0], [(kind, pick[1], 0, 0.0)])
    return True


def add_input(g: Genome, rng: np.random.Generator, n_inputs: int) -> bool:
    par = parents(g)
    opts = []
    for p in (i for i, k in enumerate(g.kind) if k == NEURON):
        have = {g.ref[c] for c in _children(g, par, p) if g.kind[c] == INPUT}
        opts += [(p, i) for i in range(n_inputs) if i not in have]
    return _place(g, rng, INPUT, opts)


def _jumper_options(g: Genome, linked: tuple[int, ...], forward: bool) -> list[tuple[int, int]]:
    """(neuron position, target neuron id) pairs a new jumper could join: targets the neuron
    has no child of a kind in ``linked`` to yet, and with ``forward`` only those after it."""
    par = parents(g)
    neurons = [i for i, k in enumerate(g.kind) if k == NEURON]
    opts = []
    for p in neurons:
        have = {g.ref[c] for c in _children(g, par, p) if g.kind[c] in linked}
        opts += [(p, g.ref[q]) for q in neurons if (q > p or not forward) and g.ref[q] not in have]
    return opts


def add_forward_jumper(g: Genome, rng: np.random.Generator, n_inputs: int) -> bool:
    return _place(g, rng, JF, _jumper_options(g, (JF, NEURON), forward=True))


def add_recurrent_jumper(g: Genome, rng: np.random.Generator, n_inputs: int) -> bool:
    opts = _jumper_options(g, (JR,), forward=False)
    return _place(g, rng, JR, opts)


def add_bias(g: Genome, rng: np.random.Generator, n_inputs: int) -> bool:
    par = parents(g)
    opts = [(p, -1) for p, k in enumerate(g.kind) if k == NEURON
            and not any(g.kind[c] == BIAS for c in _children(g, par, p))]
    return _place(g, rng, BIAS, opts)


def add_neuron(g: Genome, rng: np.random.Generator, n_inputs: int) -> bool:
    """Add a sub-network: a new tanh neuron under a random neuron, fed by ~50 % of the inputs."""
    parent = _choose(rng, [i for i, k in enumerate(g.kind) if k == NEURON])
    ins = _some_inputs(rng, n_inputs)
    nid = g.next_id
    g.next_id += 1
    _insert(g, parent, [(NEURON, nid, len(ins), 0.0)])
    w = rng.uniform(-1.0, 1.0, len(ins))
    for off, (i, wi) in enumerate(zip(ins, w)):
        at = parent + 2 + off
        g.kind.insert(at, INPUT)
        g.ref.insert(at, i)
        g.arity.insert(at, 0)
        g.weight.insert(at, float(wi))
        g.age.insert(at, 0)
    return True


def remove_connection(g: Genome, rng: np.random.Generator, n_inputs: int) -> bool:
    """Remove a non-neuron gene whose neuron keeps at least one input (neurons are never removed)."""
    par = parents(g)
    opts = [i for i, k in enumerate(g.kind) if k != NEURON and g.arity[par[i]] >= 2]
    pick = _choose(rng, opts)
    if pick is None:
        return False
    g.arity[par[pick]] -= 1
    for lst in (g.kind, g.ref, g.arity, g.weight, g.age):
        del lst[pick]
    return True


_CONNECTIONS = (add_input, add_forward_jumper, add_recurrent_jumper)
_OPS = {"remove_connection": remove_connection, "add_neuron": add_neuron, "add_bias": add_bias}


def mutate(g: Genome, rng: np.random.Generator, n_inputs: int, weights: dict[str, float],
           tries: int = 10) -> str | None:
    """Apply one operator chosen with probability proportional to ``weights`` (in place).

    An operator without a valid placement is redrawn (up to ``tries`` times); returns the name
    of the operator applied, or ``None`` if none applied.
    """
    names = [n for n in OPERATORS if weights.get(n, 0.0) > 0]
    if not names:
        return None
    p = np.array([weights[n] for n in names], dtype=float)
    p /= p.sum()
    for _ in range(tries):
        name = names[int(rng.choice(len(names), p=p))]
        if name == "add_connection":
            op = _CONNECTIONS[int(rng.integers(3))]
            if op(g, rng, n_inputs):
                return op.__name__
        elif _OPS[name](g, rng, n_inputs):
            return name
    return None
