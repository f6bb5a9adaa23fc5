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
with their source slots), so many weight vectors of one structure are evaluated on all tasks at
once (:class:`GenomeBatch`): on a task set shared by all individuals, every neuron's input and
bias terms of every group come from two matrix products, then each neuron's other terms in
evaluation order; ``GenomeBatch.forward_by_source`` is the term-by-term reference.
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
    # the matrix-product pass (GenomeBatch.__call__): a neuron's input and bias terms are its
    # "drive", (weights @ scatter) @ [inputs; 1] for all individuals at once; the rest
    # (neurons, jumpers) are added in evaluation order
    out_scatter: np.ndarray = field(compare=False)  # (n_genes, n_out * (n_inputs + 1)), 0/1
    hidden_scatter: np.ndarray = field(compare=False)  # (n_genes, n_hidden * (n_inputs + 1))
    plan: tuple = ()  # per step: (is_output, output or hidden index, slot, ((source slot, weight pos), ...))
    n_hidden: int = 0
    # False when the drives are the outputs (no hidden neuron, no neuron or jumper term)
    has_rest: bool = False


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
    out_index = {s: k for k, s in enumerate(outputs)}
    hidden_index = {st[0]: h for h, st in enumerate(s for s in steps if not s[3])}
    n_drive = n_inputs + 1  # inputs and the bias slot
    out_scatter = np.zeros((len(g), len(outputs) * n_drive))
    hidden_scatter = np.zeros((len(g), len(hidden_index) * n_drive))
    plan = []
    for nslot, srcs, wpos, is_out in steps:
        index = out_index[nslot] if is_out else hidden_index[nslot]
        scatter = out_scatter if is_out else hidden_scatter
        rest = []
        for s, p in zip(srcs, wpos):
            if s < n_drive:
                scatter[p, index * n_drive + s] += 1.0
            else:
                rest.append((s, p))
        plan.append((is_out, index, nslot, tuple(rest)))
    return Program(n_inputs, base + len(neuron_ids), steps,
                   tuple((rec_slot[r], slot[r]) for r in rec_ids), outputs, len(g),
                   out_scatter, hidden_scatter, tuple(plan), len(hidden_index),
                   bool(hidden_index) or any(rest for *_, rest in plan))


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
        """Outputs (P, E, n_out). A task set broadcast over the individuals (servoing) goes
        through two matrix products for every group's input and bias terms, then each neuron's
        neuron and jumper terms in evaluation order; other inputs go source by source."""
        if obs.strides[0] != 0 or not self.groups:
            return self.forward_by_source(obs)
        if len(self._prev) != len(self.groups):
            self.reset(obs.shape[1], None)
        E = obs.shape[1]
        n_out = len(self.groups[0][0].outputs)
        drive_inputs = np.empty((obs.shape[2] + 1, E))  # [inputs; 1], slot-major
        drive_inputs[:-1] = obs[0].T
        drive_inputs[-1] = 1.0
        n_drive = drive_inputs.shape[0]
        out_w = np.concatenate([(w @ prog.out_scatter).reshape(-1, n_drive)
                                for prog, w in self.groups])
        out = (out_w @ drive_inputs).reshape(-1, n_out, E)  # (P, n_out, E)
        hidden_w = [(w @ prog.hidden_scatter).reshape(-1, n_drive)
                    for prog, w in self.groups if prog.n_hidden]
        hidden = np.concatenate(hidden_w) @ drive_inputs if hidden_w else None
        row, hrow = 0, 0
        for gi, (prog, w) in enumerate(self.groups):
            L = w.shape[0]
            if prog.has_rest:
                h = None if hidden is None else hidden[hrow:hrow + L * prog.n_hidden]
                self._rest(gi, prog, w, out[row:row + L], h)
                hrow += L * prog.n_hidden
            row += L
        return np.moveaxis(out, 1, 2)

    def _rest(self, gi: int, prog: Program, w: np.ndarray, out: np.ndarray,
              hidden: np.ndarray | None) -> None:
        """Add one group's neuron and jumper terms to its drives ``out`` (L, n_out, E) and
        ``hidden`` (L * n_hidden, E), neurons in evaluation order, tanh on hidden neurons."""
        L, E = out.shape[0], out.shape[2]
        hid = None if hidden is None else hidden.reshape(L, prog.n_hidden, E)
        v: dict[int, np.ndarray] = {}
        prev = self._prev[gi]
        if prev is not None:
            for (rs, _), val in zip(prog.rec, prev):
                v[rs] = val
        for is_out, index, nslot, rest in prog.plan:
            z = out[:, index] if is_out else hid[:, index]
            for s, p in rest:
                if s in v:  # a recurrent source before its first call is 0: no term
                    z += w[:, p, None] * v[s]
            v[nslot] = z if is_out else np.tanh(z, out=z)
        self._prev[gi] = [np.array(np.broadcast_to(v[ns], (L, E))) for _, ns in prog.rec]

    def forward_by_source(self, obs: np.ndarray) -> np.ndarray:
        """The reference pass: every term source by source from 0 (the bits of
        ``einsum("sle,ls->le")``); any inputs."""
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
