"""EANT's linear genome (Kassahun & Sommer 2005; Siebel & Sommer 2007, Sec. 3.2) and its compiler.

A genome is a sequence of genes, each carrying one weight: a neuron ``N`` (id, number of
inputs), an input ``I`` (index), a forward jumper ``JF`` (reads the current output of a neuron
placed later in the genome), a recurrent jumper ``JR`` (reads a neuron's output of the previous
call) or a bias ``B`` (constant 1). Read back to front as a postfix program: a non-neuron gene
pushes a value, a neuron pops its ``arity`` inputs and pushes ``act(sum_k w_k x_k)`` (a child's
weight is the weight of its connection into the parent). Integer values 1 - arity (neurons) and
1 (others) sum to the number of outputs (rule 1 of Sec. 3.2); the top-level sub-genomes are the
output neurons 0..n_out-1 in order. Choices where the text is silent: hidden neurons are tanh,
output neurons linear (the task needs unbounded moves); an output neuron's own gene has no
parent connection, so its weight is fixed at 1 and not optimised. Network size = number of
optimised weights (genes minus output genes).

:func:`compile_genome` turns a structure into a :class:`Program` (neurons in evaluation order
with their source slots), so many weight vectors of one structure are evaluated on all tasks in
one array operation per neuron (:class:`GenomeBatch`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

NEURON, INPUT, JF, JR, BIAS = 0, 1, 2, 3, 4
KIND_NAMES = {NEURON: "N", INPUT: "I", JF: "JF", JR: "JR", BIAS: "B"}


@dataclass
class Genome:
    """Genes as parallel lists: ``kind``, ``ref`` (neuron id / input index / jumper source),
    ``arity`` (neurons only), ``weight`` and ``age`` (generations the gene has existed)."""

    kind: list[int]
    ref: list[int]
    arity: list[int]
    weight: list[float]
    age: list[int]
    next_id: int = 0

    def __len__(self) -> int:
        return len(self.kind)

    def copy(self) -> Genome:
        return Genome(list(self.kind), list(self.ref), list(self.arity), list(self.weight),
                      list(self.age), self.next_id)

    def to_dict(self) -> dict:
        return {"kind": list(self.kind), "ref": list(self.ref), "arity": list(self.arity),
                "weight": [float(w) for w in self.weight], "age": list(self.age),
                "next_id": self.next_id}

    @classmethod
    def from_dict(cls, d: dict) -> Genome:
        return cls(list(d["kind"]), list(d["ref"]), list(d["arity"]),
                   [float(w) for w in d["weight"]], list(d["age"]), int(d["next_id"]))


def parents(g: Genome) -> list[int]:
    """Position of each gene's parent neuron (-1 for the output neurons)."""
    out = [-1] * len(g)
    stack: list[int] = []  # positions of the open neurons
    open_left: list[int] = []  # children each open neuron still expects
    for i, k in enumerate(g.kind):
        if stack:
            out[i] = stack[-1]
            open_left[-1] -= 1
        if k == NEURON:
            stack.append(i)
            open_left.append(g.arity[i])
        while open_left and open_left[-1] == 0:
            stack.pop()
            open_left.pop()
    return out


def validate(g: Genome, n_inputs: int, n_outputs: int) -> None:
    """``ValueError("malformed genome: ...")`` unless ``g`` encodes a valid network."""
    n = len(g)
    if not (len(g.ref) == len(g.arity) == len(g.weight) == len(g.age) == n):
        raise ValueError("malformed genome: gene lists of different lengths")
    neuron_pos: dict[int, int] = {}
    for i, (k, r, a) in enumerate(zip(g.kind, g.ref, g.arity)):
        if k not in KIND_NAMES:
            raise ValueError(f"malformed genome: gene {i} has unknown kind {k}")
        if k == NEURON:
            if a < 1:
                raise ValueError(f"malformed genome: neuron {r} at gene {i} has {a} inputs")
            if r in neuron_pos or r < 0 or r >= g.next_id:
                raise ValueError(f"malformed genome: neuron id {r} at gene {i} repeated or out of range")
            neuron_pos[r] = i
        elif k == INPUT and not 0 <= r < n_inputs:
            raise ValueError(f"malformed genome: input index {r} at gene {i} out of range")
    if not all(np.isfinite(g.weight)):
        raise ValueError("malformed genome: non-finite weight")
    depth = 0  # stack evaluation, back to front (Sec. 3.2)
    for i in range(n - 1, -1, -1):
        if g.kind[i] == NEURON:
            if depth < g.arity[i]:
                raise ValueError(f"malformed genome: neuron at gene {i} lacks inputs")
            depth -= g.arity[i] - 1
        else:
            depth += 1
    if depth != n_outputs:
        raise ValueError(f"malformed genome: integer values sum to {depth}, need {n_outputs}")
    par = parents(g)
    roots = [i for i in range(n) if par[i] == -1]
    if [g.kind[i] for i in roots] != [NEURON] * n_outputs or [g.ref[i] for i in roots] != list(range(n_outputs)):
        raise ValueError("malformed genome: top level must be output neurons 0..n_out-1 in order")
    for i, (k, r) in enumerate(zip(g.kind, g.ref)):
        if k in (JF, JR) and r not in neuron_pos:
            raise ValueError(f"malformed genome: jumper at gene {i} reads missing neuron {r}")
        if k == JF and neuron_pos[r] <= i:
            raise ValueError(f"malformed genome: forward jumper at gene {i} reads neuron {r} "
                             "that is not evaluated before it")


def free_mask(g: Genome) -> np.ndarray:
    """Genes whose weight is optimised (all but the output neurons' own genes)."""
    par = parents(g)
    return np.array([p != -1 for p in par], dtype=bool)


def size(g: Genome) -> int:
    """Network size: the number of optimised weights (connections)."""
    return int(free_mask(g).sum())


def n_neurons(g: Genome) -> int:
    return sum(1 for k in g.kind if k == NEURON)


def structure_key(g: Genome) -> tuple:
    """The structure without weights: sorted (parent neuron id, kind, ref) of every gene."""
    par = parents(g)
    return tuple(sorted((g.ref[p] if p >= 0 else -1, k, r) for p, k, r in zip(par, g.kind, g.ref)))


def neuron_key(g: Genome) -> tuple:
    """The neuron structure only (which neuron hangs under which): equal keys = "similar"."""
    par = parents(g)
    return tuple(sorted((g.ref[p] if p >= 0 else -1, r)
                        for p, k, r in zip(par, g.kind, g.ref) if k == NEURON))


@dataclass(frozen=True)
class Program:
    """A structure compiled to slots: inputs 0..n_in-1, bias n_in, recurrent values next, then
    neurons. ``steps`` = (neuron slot, source slots, weight positions, is_output) in evaluation
    order; ``rec`` = (slot of the previous-value copy, neuron slot) per recurrent source."""

    n_inputs: int
    n_slots: int
    steps: tuple
    rec: tuple
    outputs: tuple  # neuron slots of outputs 0..n_out-1
    n_genes: int


def compile_genome(g: Genome, n_inputs: int) -> Program:
    """Compile the structure of ``g`` (weights are passed at evaluation)."""
    par = parents(g)
    neuron_ids = [g.ref[i] for i in range(len(g)) if g.kind[i] == NEURON]
    rec_ids = sorted({g.ref[i] for i in range(len(g)) if g.kind[i] == JR})
    rec_slot = {nid: n_inputs + 1 + j for j, nid in enumerate(rec_ids)}
    base = n_inputs + 1 + len(rec_ids)
    slot = {nid: base + j for j, nid in enumerate(neuron_ids)}
    children: dict[int, list[int]] = {i: [] for i in range(len(g)) if g.kind[i] == NEURON}
    for i, p in enumerate(par):
        if p >= 0:
            children[p].append(i)

    def src(i: int) -> int:
        k, r = g.kind[i], g.ref[i]
        if k in (NEURON, JF):
            return slot[r]
        if k == JR:
            return rec_slot[r]
        return r if k == INPUT else n_inputs  # bias: the constant-1 slot

    steps = tuple((slot[g.ref[i]], tuple(src(c) for c in children[i]), tuple(children[i]),
                   par[i] == -1)
                  for i in range(len(g) - 1, -1, -1) if g.kind[i] == NEURON)
    outputs = tuple(slot[o] for o in range(sum(1 for p in par if p == -1)))
    return Program(n_inputs, base + len(neuron_ids), steps,
                   tuple((rec_slot[r], slot[r]) for r in rec_ids), outputs, len(g))


@dataclass
class GenomeBatch:
    """Many weight vectors per structure as one batched controller ``(P, E, n_in) -> (P, E, n_out)``.

    ``groups`` = [(Program, weights (L, n_genes))]; individuals are the groups' rows in order.
    Recurrent jumpers read the previous call's neuron values (0 after ``reset``).
    """

    groups: list[tuple[Program, np.ndarray]]
    n_individuals: int = field(init=False)
    _prev: list = field(init=False, default_factory=list)

    def __post_init__(self) -> None:
        self.n_individuals = int(sum(w.shape[0] for _, w in self.groups))

    def reset(self, n_episodes: int, rng: np.random.Generator | None) -> None:
        self._prev = [None] * len(self.groups)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if len(self._prev) != len(self.groups):
            self.reset(obs.shape[1], None)
        n_out = len(self.groups[0][0].outputs) if self.groups else 0
        out = np.empty((obs.shape[0], obs.shape[1], n_out))
        # one task set seen by all (a broadcast batch): its inputs, slot-major, once for all groups
        shared = np.ascontiguousarray(np.moveaxis(obs[0], -1, 0)) if obs.strides[0] == 0 else None
        row = 0
        for gi, (prog, w) in enumerate(self.groups):
            n = w.shape[0]
            self._run(gi, prog, w, obs[row:row + n], shared, out[row:row + n])
            row += n
        return out

    def _run(self, gi: int, prog: Program, w: np.ndarray, obs: np.ndarray,
             shared: np.ndarray | None, out: np.ndarray) -> None:
        """Evaluate one group into ``out`` (L, E, n_out). A neuron's input sum is accumulated
        source by source from 0, in source order (the bits of ``einsum("sle,ls->le")``)."""
        L, E = obs.shape[:2]
        v: list = [None] * prog.n_slots
        inputs = np.moveaxis(obs, -1, 0) if shared is None else shared[:, None, :]
        for s in range(prog.n_inputs):
            v[s] = inputs[s]
        v[prog.n_inputs] = np.ones((1, E))
        prev = self._prev[gi]
        for rs, _ in prog.rec:
            v[rs] = np.zeros((L, E))
        if prev is not None:
            for (rs, _), val in zip(prog.rec, prev):
                v[rs] = val
        tmp = np.empty((L, E))
        for nslot, srcs, wpos, is_out in prog.steps:
            z = np.zeros((L, E))
            for s, p in zip(srcs, wpos):
                z += np.multiply(v[s], w[:, p, None], out=tmp)
            v[nslot] = z if is_out else np.tanh(z, out=z)
        self._prev[gi] = [np.array(np.broadcast_to(v[ns], (L, E))) for _, ns in prog.rec]
        for k, ns in enumerate(prog.outputs):
            out[:, :, k] = v[ns]


def evaluate_plain(g: Genome, x: np.ndarray, prev: dict[int, float] | None = None) -> np.ndarray:
    """Reference: one network on one input vector by the stack rule of Sec. 3.2 (tests)."""
    prev = prev or {}
    values: dict[int, float] = {}
    stack: list[float] = []
    for i in range(len(g) - 1, -1, -1):
        k, r, w = g.kind[i], g.ref[i], g.weight[i]
        if k == NEURON:
            z = sum(stack.pop() for _ in range(g.arity[i]))
            out = z if r < sum(1 for p in parents(g) if p == -1) else float(np.tanh(z))
            values[r] = out
            stack.append(w * out)
        elif k == INPUT:
            stack.append(w * x[r])
        elif k == JF:
            stack.append(w * values[r])
        elif k == JR:
            stack.append(w * prev.get(r, 0.0))
        else:
            stack.append(w)
    return np.array([values[o] for o in range(len(stack))])
