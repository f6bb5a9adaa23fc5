"""One genome's part of a compiled population, and a cache of them for unchanged genomes.

:func:`plan_genome` finds a genome's slots (``neat.graphs.feed_forward_layers``'s layers, each
sorted), and lists its node values and enabled, required connections; ``compile_population``
(``replication.nets.neat_compile``) stacks the plans into arrays. :func:`layers` gives the
same sets as ``feed_forward_layers`` in time linear in the connections, which neat-python
rescans per layer and per candidate node (at 500 inputs most of the former compile time).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence


def layers(inputs: set, outputs: list, connections: list) -> tuple[list[set], set]:
    """``neat.graphs.feed_forward_layers(inputs, outputs, connections)``, the same sets.

    neat-python rescans every connection per step (and per candidate node); here the same
    steps run on successor/predecessor lists. ``required_for_output``: the step's new nodes
    ``t`` are the predecessors of the previous step's new nodes outside ``s`` (the older nodes'
    predecessors are in ``s`` already), stopping where neat-python stops. The layers: the
    candidates ``c`` (heads of connections leaving the ready set) are kept up to date as layers
    are added; a candidate joins the next layer when it is required and all of its required
    predecessors are ready, as there.
    """
    pred: dict = {}
    succ: dict = {}
    for a, b in connections:
        pred.setdefault(b, []).append(a)
        succ.setdefault(a, []).append(b)
    required, s, new = set(outputs), set(outputs), set(outputs)
    while True:
        t = {a for b in new for a in pred.get(b, ()) if a not in s}
        if not t:
            break
        layer_nodes = {x for x in t if x not in inputs}
        if not layer_nodes:
            break
        required |= layer_nodes
        s |= t
        new = t
    bias_neurons = required - pred.keys()
    layers = [bias_neurons.copy()] if bias_neurons else []
    ready = inputs | bias_neurons
    cand = {b for a, bs in succ.items() if a in ready for b in bs if b not in ready}
    while True:
        next_layer = {n for n in cand if n in required
                      and all(a in ready for a in pred[n] if a in required)}
        if not next_layer:
            break
        layers.append(next_layer)
        ready |= next_layer
        cand = (cand - next_layer) | {b for a in next_layer for b in succ.get(a, ()) if b not in ready}
    return layers, required


@dataclass(frozen=True)
class GenomePlan:
    """One genome's part of a compiled population (the genome held: cached by identity)."""

    genome: object
    order: list  # node keys in slot order
    bias: list
    response: list
    act: list
    depth: list
    in_slot: list  # per enabled, required input connection: slot, input index, weight
    in_pin: list
    in_w: list
    node_slot: list  # per enabled connection between required nodes: slot, source slot, weight
    node_src: list
    node_w: list
    out_slot: list
    n_hidden: int
    n_connections: int


def plan_genome(genome, input_set: set, in_index: dict, output_keys: list,
                act_index: dict[str, int]) -> GenomePlan:
    """The slots, layers and weights of one genome, as ``compile_population`` lays them out.

    The same steps as the loop of the former ``compile_population`` (which called
    ``feed_forward_layers`` itself); ``act_index`` maps the supported activation names to
    their index.
    """
    connections = [cg.key for cg in genome.connections.values() if cg.enabled]
    steps, required = layers(input_set, output_keys, connections)
    order = [n for layer in steps for n in sorted(layer)]
    depth = {n: d for d, layer in enumerate(steps) for n in layer}
    slot = {n: m for m, n in enumerate(order)}
    bias, response, act = [], [], []
    for n in order:
        ng = genome.nodes[n]
        if ng.aggregation != "sum":
            raise ValueError(f"aggregation {ng.aggregation!r} is not supported (only 'sum')")
        if ng.activation not in act_index:
            raise ValueError(f"activation {ng.activation!r} is not supported")
        bias.append(ng.bias)
        response.append(ng.response)
        act.append(act_index[ng.activation])
    in_slot, in_pin, in_w, node_slot, node_src, node_w = [], [], [], [], [], []
    n_conn = 0
    for cg in genome.connections.values():
        if not cg.enabled:
            continue
        n_conn += 1
        i, o = cg.key
        m = slot.get(o)
        if m is None:
            continue
        k = in_index.get(i)
        if k is not None:
            in_slot.append(m)
            in_pin.append(k)
            in_w.append(cg.weight)
        elif i in required:
            node_slot.append(m)
            node_src.append(slot[i])
            node_w.append(cg.weight)
    return GenomePlan(genome, order, bias, response, act, [depth[n] for n in order], in_slot,
                       in_pin, in_w, node_slot, node_src, node_w, [slot[k] for k in output_keys],
                       len(genome.nodes) - len(output_keys), n_conn)


class CompileCache:
    """Genome plans kept between compilations, for genomes that have not changed.

    A plan is reused for the same genome object; the owner promises that genomes are not
    changed after they are first compiled (neat-python never changes a genome once
    reproduction has made it; elites are carried over as the same objects). ``keep`` drops
    the plans of genomes not compiled in the last call.
    """

    def __init__(self) -> None:
        self.plans: dict[int, GenomePlan] = {}

    def get(self, genome, make: Callable[[object], GenomePlan]) -> GenomePlan:
        plan = self.plans.get(id(genome))
        if plan is None or plan.genome is not genome:
            plan = self.plans[id(genome)] = make(genome)
        return plan

    def keep(self, genomes: Sequence) -> None:
        ids = {id(g) for g in genomes}
        self.plans = {k: v for k, v in self.plans.items() if k in ids}
