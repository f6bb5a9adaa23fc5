"""A population of neat-python feed-forward genomes compiled to padded arrays.

neat-python evaluates one genome at a time through ``FeedForwardNetwork.activate`` (a Python
loop over nodes and links). Here a whole population becomes a handful of arrays and one batched
forward pass per call: node ``m`` of genome ``p`` is a slot, its inputs are the rows
``w_in[p, m]`` (from the input pins) and ``w_node[p, m]`` (from other slots), and slots are
evaluated in topological depth steps (the layers of ``neat.graphs.feed_forward_layers``), so a
pass costs ``depth`` batched matrix products instead of ``nodes x links`` Python operations.
The pass runs on a flat plan of the population (``replication.nets.neat_forward``); the
genomes' slots and links come from ``replication.nets.neat_plan``, whose topology part is
cached by enabled connection keys (most genomes of a population share theirs).

The semantics are neat-python 2.0's, checked against ``FeedForwardNetwork.activate`` in
``tests/test_neat_compile.py``: only enabled connections, only nodes required for an output,
node value ``act(bias + response * sum(w * x))`` with neat-python's own activation functions
(its ``tanh`` is ``tanh(2.5 z)`` and its ``sigmoid`` is ``1/(1+exp(-5 z))``, both clamped).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import chain

import numpy as np

from replication.nets.neat_forward import FlatPlan, forward_shared
from replication.nets.neat_plan import CompileCache, GenomePlan, plan_genome, shapes_for


def _tanh(z: np.ndarray) -> np.ndarray:
    return np.tanh(2.5 * z)  # neat-python clamps 2.5 z to [-60, 60]: tanh is +-1.0 there anyway


def _sigmoid(z: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-np.clip(5.0 * z, -60.0, 60.0)))


def _clamped(z: np.ndarray) -> np.ndarray:
    return np.clip(z, -1.0, 1.0)


def _relu(z: np.ndarray) -> np.ndarray:
    return np.where(z > 0.0, z, 0.0)


def _identity(z: np.ndarray) -> np.ndarray:
    return z


def _sin(z: np.ndarray) -> np.ndarray:
    return np.sin(np.clip(5.0 * z, -60.0, 60.0))


def _gauss(z: np.ndarray) -> np.ndarray:
    return np.exp(-5.0 * np.clip(z, -3.4, 3.4) ** 2)


#: neat-python 2.0's activation functions (``neat/activations.py``), vectorised.
ACTIVATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "tanh": _tanh,
    "sigmoid": _sigmoid,
    "clamped": _clamped,
    "relu": _relu,
    "identity": _identity,
    "sin": _sin,
    "gauss": _gauss,
}
_ACT_NAMES = list(ACTIVATIONS)


@dataclass(frozen=True)
class CompiledPopulation:
    """Arrays of a compiled population; ``forward`` evaluates every genome at once."""

    n_inputs: int
    n_outputs: int
    w_in: np.ndarray  # (P, M, n_inputs) weights from input pins to slots
    w_node: np.ndarray  # (P, M, M) weights from slot k (column) to slot m (row)
    bias: np.ndarray  # (P, M)
    response: np.ndarray  # (P, M)
    act: np.ndarray  # (P, M) index into ACTIVATIONS
    depth: np.ndarray  # (P, M) layer index of a slot, -1 for padding
    out_slot: np.ndarray  # (P, n_outputs) slot of each output node
    n_hidden: np.ndarray  # (P,) hidden nodes in the genome (neat-python's nodes minus outputs)
    n_connections: np.ndarray  # (P,) enabled connections in the genome
    input_used: np.ndarray  # (P, n_inputs) bool: an enabled, required connection leaves input i

    @property
    def n_individuals(self) -> int:
        """Number of genomes P."""
        return self.w_in.shape[0]

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        """Feed-forward networks keep no state between steps (``BatchController`` protocol)."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """``BatchController`` protocol: the raw outputs for the observations."""
        return self.forward(obs)

    def forward(self, x: np.ndarray) -> np.ndarray:
        """Outputs ``(P, E, n_outputs)`` of every genome for inputs ``x`` of shape (P, E, n_in).

        The population is one flat graph (``replication.nets.neat_forward``): a gather, a
        multiply and a ``bincount`` sum the incoming links of every node at once; depth steps
        then fill the nodes layer by layer. The cost grows with the number of links, not with
        P x slots x slots. ``x`` may be a transposed view of an (n_in, P, E) array (what the
        CartPole simulator passes): it is read in place. Inputs broadcast over the genomes (one
        task set seen by all, as the servoing task passes them) take ``forward_shared``: the
        same bits without the per-(genome, episode) layout.
        """
        x = np.asarray(x, dtype=np.float64)
        if x.ndim != 3 or x.shape[0] != self.n_individuals or x.shape[2] != self.n_inputs:
            raise ValueError(
                f"inputs must have shape (P={self.n_individuals}, E, {self.n_inputs}), got {x.shape}"
            )
        if x.strides[0] == 0 and self.n_individuals > 1:
            return forward_shared(self, x[0], ACTIVATIONS, _ACT_NAMES)
        return self._plan(x.shape[1]).forward(x)

    def forward_flat(self, x: np.ndarray) -> np.ndarray:
        """The flat-graph pass for any inputs (the reference of the shared-input path)."""
        return self._plan(np.shape(x)[1]).forward(np.asarray(x, dtype=np.float64))

    def _plan(self, n_episodes: int) -> FlatPlan:
        """The flat graph for ``n_episodes`` episodes (built once, cached)."""
        cache = self.__dict__.setdefault("_plans", {})
        plan = cache.get(n_episodes)
        if plan is None:
            plan = cache[n_episodes] = FlatPlan(self, n_episodes, ACTIVATIONS, _ACT_NAMES)
        return plan


def _edges(genome_rows: np.ndarray, first: np.ndarray, sel: list, slot: list,
           src: list) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One kind of edge (input or node edges) of every genome's plan, flat: the genome row, the
    target slot, the source, and the edge's index in the population's weight vector (``first``:
    each genome's first weight)."""
    lens = [len(s) for s in sel]

    def flat(lists: list) -> np.ndarray:
        return np.fromiter(chain.from_iterable(lists), np.int64)

    return (np.repeat(genome_rows, lens), flat(slot), flat(src),
            flat(sel) + np.repeat(first, lens))


def compile_population(genomes: Sequence, genome_config,
                       cache: CompileCache | None = None) -> CompiledPopulation:
    """Compile neat-python feed-forward genomes (``DefaultGenome``) into one CompiledPopulation.

    ``cache`` reuses the plans of genomes compiled before (see :class:`CompileCache`); the
    arrays are the same either way.
    """
    if not genome_config.feed_forward:
        raise ValueError("compile_population supports feed_forward = True genomes only")
    input_keys = list(genome_config.input_keys)
    output_keys = list(genome_config.output_keys)
    in_index = {k: i for i, k in enumerate(input_keys)}
    input_set = set(input_keys)

    act_index = {name: k for k, name in enumerate(_ACT_NAMES)}
    shapes = shapes_for(input_keys, output_keys)  # genomes sharing a topology share these

    def make(genome) -> GenomePlan:
        return plan_genome(genome, input_set, in_index, output_keys, shapes)

    plans = [make(g) if cache is None else cache.get(g, make) for g in genomes]
    if cache is not None:
        cache.keep(genomes)
    n_pop, n_in, n_out = len(plans), len(input_keys), len(output_keys)
    n_nodes = [len(pl.nodes) for pl in plans]
    n_slots = max(n_nodes + [n_out])
    w_in = np.zeros((n_pop, n_slots, n_in))
    w_node = np.zeros((n_pop, n_slots, n_slots))
    bias = np.zeros((n_pop, n_slots))
    response = np.ones((n_pop, n_slots))
    act = np.zeros((n_pop, n_slots), dtype=np.int64)
    depth_arr = np.full((n_pop, n_slots), -1, dtype=np.int64)
    input_used = np.zeros((n_pop, n_in), dtype=bool)
    genome_rows = np.arange(n_pop)

    def flat(lists, dtype) -> np.ndarray:
        """The lists one after another, as one array."""
        return np.fromiter(chain.from_iterable(lists), dtype)

    # node values, every genome's slots in order (the genes' values, read once per population)
    ngs = list(chain.from_iterable([pl.nodes for pl in plans]))
    names = {ng.activation for ng in ngs}
    if {ng.aggregation for ng in ngs} - {"sum"} or names - act_index.keys():
        for ng in ngs:  # the first offending node, as a genome-by-genome check finds it
            if ng.aggregation != "sum":
                raise ValueError(f"aggregation {ng.aggregation!r} is not supported (only 'sum')")
            if ng.activation not in act_index:
                raise ValueError(f"activation {ng.activation!r} is not supported")
    counts = np.array(n_nodes, dtype=np.int64)
    ends = np.cumsum(counts)
    at = np.repeat(genome_rows * n_slots - (ends - counts), counts) + np.arange(len(ngs))
    bias.reshape(-1)[at] = [ng.bias for ng in ngs]
    response.reshape(-1)[at] = [ng.response for ng in ngs]
    act.reshape(-1)[at] = (act_index[next(iter(names))] if len(names) == 1 else
                           [act_index[ng.activation] for ng in ngs])
    depth_arr.reshape(-1)[at] = flat([pl.shape.depth for pl in plans], np.int64)
    # connections: every enabled connection's weight in genome order, then picked per shape
    weights = np.array([cg.weight for pl in plans for cg in pl.genome.connections.values()
                        if cg.enabled], dtype=np.float64)
    n_conn = np.array([pl.n_connections for pl in plans], dtype=np.int64)
    first = np.cumsum(n_conn) - n_conn
    plan_shapes = [pl.shape for pl in plans]
    p, m, i, sel = _edges(genome_rows, first, [s.in_sel for s in plan_shapes], [s.in_slot for s in plan_shapes],
                          [s.in_pin for s in plan_shapes])
    w_in.reshape(-1)[(p * n_slots + m) * n_in + i] = weights[sel] + 0.0
    input_used.reshape(-1)[p * n_in + i] = True
    p, m, k, sel = _edges(genome_rows, first, [s.node_sel for s in plan_shapes],
                          [s.node_slot for s in plan_shapes], [s.node_src for s in plan_shapes])
    # keys are unique, so (p, m, k) are: 0.0 + w, as np.add.at onto zeros did (-0.0 -> 0.0)
    w_node.reshape(-1)[(p * n_slots + m) * n_slots + k] = weights[sel] + 0.0
    out_slot = flat([pl.shape.out_slot for pl in plans], np.int64).reshape(n_pop, n_out)
    n_hidden = np.array([pl.n_hidden for pl in plans], dtype=np.int64)
    return CompiledPopulation(
        n_inputs=n_in, n_outputs=n_out, w_in=w_in, w_node=w_node,
        bias=bias, response=response, act=act, depth=depth_arr, out_slot=out_slot,
        n_hidden=n_hidden, n_connections=n_conn, input_used=input_used,
    )
