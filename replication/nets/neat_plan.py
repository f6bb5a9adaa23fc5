"""One genome's part of a compiled population, and a cache of them for unchanged genomes.

:func:`plan_genome` finds a genome's slots (``neat.graphs.feed_forward_layers``'s layers, each
sorted), and lists its node values and enabled, required connections; ``compile_population``
(``replication.nets.neat_compile``) stacks the plans into arrays. :func:`layers` gives the
same sets as ``feed_forward_layers`` in time linear in the connections, which neat-python
rescans per layer and per candidate node (at 500 inputs most of the former compile time).
Everything that depends on the enabled connection keys alone (layers, slot order, where each
connection goes: a :class:`Shape`) is computed once per distinct key tuple and shared by all
compilations (:func:`shapes_for`): a population's genomes mostly share a topology, so a
genome's plan is usually a cache lookup plus reading its node and connection values.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import islice
from typing import NamedTuple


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
class Shape:
    """What a genome's plan takes from its enabled connection keys alone (in genome order).

    Genomes of a population mostly share a topology and differ in weights, so this part of
    :func:`plan_genome` (the layers, the slots, where each connection goes) is computed once
    per distinct key tuple. ``in_sel`` / ``node_sel`` pick, from the enabled connections in
    genome order, those from an input pin / from a required node into a slot.
    """

    order: list  # node keys in slot order
    depth: list
    out_slot: list
    in_sel: list
    in_slot: list
    in_pin: list
    node_sel: list
    node_slot: list
    node_src: list


def make_shape(keys: tuple, input_set: set, in_index: dict, output_keys: list) -> Shape:
    """The :class:`Shape` of enabled connection keys ``keys`` (the former ``plan_genome`` steps)."""
    steps, required = layers(input_set, output_keys, list(keys))
    order = [n for layer in steps for n in sorted(layer)]
    depth = {n: d for d, layer in enumerate(steps) for n in layer}
    slot = {n: m for m, n in enumerate(order)}
    in_sel, in_slot, in_pin, node_sel, node_slot, node_src = [], [], [], [], [], []
    for j, (i, o) in enumerate(keys):
        m = slot.get(o)
        if m is None:
            continue
        k = in_index.get(i)
        if k is not None:
            in_sel.append(j)
            in_slot.append(m)
            in_pin.append(k)
        elif i in required:
            node_sel.append(j)
            node_slot.append(m)
            node_src.append(slot[i])
    return Shape(order, [depth[n] for n in order], [slot[k] for k in output_keys],
                 in_sel, in_slot, in_pin, node_sel, node_slot, node_src)


class GenomePlan(NamedTuple):
    """One genome's part of a compiled population (the genome held: cached by identity).

    Its shape and its node genes in slot order; the values (bias, response, activation,
    weights) are read from the genes by ``compile_population`` for the whole population at
    once. A named tuple, not a frozen dataclass: one is made per genome per generation, and a
    frozen dataclass's ``__init__`` costs more than the rest of a tiny genome's plan."""

    genome: object
    shape: Shape
    nodes: list  # node genes in slot order
    n_hidden: int
    n_connections: int  # enabled connections (``shape.in_sel`` / ``node_sel`` index them)


class ShapeCache(dict):
    """Enabled connection keys -> :class:`Shape`, with the number of keys its shapes hold
    (``n_keys``: a 500-input genome's shape holds ~10^3 entries, a CartPole one's ~10)."""

    n_keys: int = 0

    def add(self, keys: tuple, shape: Shape) -> None:
        """Cache ``shape`` under ``keys``."""
        self[keys] = shape
        self.n_keys += len(keys) + 1


#: (input keys, output keys) -> ShapeCache, shared by every compilation (a Shape is a pure
#: function of its keys); each bounded to ``SHAPES_MAX_KEYS`` keys (some tens of MB)
_SHAPES: dict[tuple, ShapeCache] = {}
SHAPES_MAX_KEYS = 500_000


def shapes_for(input_keys: Sequence, output_keys: Sequence) -> ShapeCache:
    """The shared shape cache of genomes with these input and output keys (its older half
    dropped once it holds ``SHAPES_MAX_KEYS`` keys)."""
    shapes = _SHAPES.setdefault((tuple(input_keys), tuple(output_keys)), ShapeCache())
    if shapes.n_keys >= SHAPES_MAX_KEYS:
        for key in list(islice(shapes, len(shapes) // 2 + 1)):
            del shapes[key]
        shapes.n_keys = sum(len(key) + 1 for key in shapes)
    return shapes


def plan_genome(genome, input_set: set, in_index: dict, output_keys: list,
                shapes: ShapeCache | None = None) -> GenomePlan:
    """The slots, layers and connections of one genome, as ``compile_population`` lays them out.

    The same steps as the loop of the former ``compile_population`` (which called
    ``feed_forward_layers`` itself); ``shapes`` (enabled connection keys -> :class:`Shape`)
    is filled and reused.
    """
    keys = tuple([k for k, cg in genome.connections.items() if cg.enabled])
    shape = None if shapes is None else shapes.get(keys)
    if shape is None:
        shape = make_shape(keys, input_set, in_index, output_keys)
        if shapes is not None:
            shapes.add(keys, shape)
    nodes = genome.nodes
    return GenomePlan(genome, shape, [nodes[n] for n in shape.order],
                      len(nodes) - len(output_keys), len(keys))


class CompileCache:
    """Genome plans kept between compilations, for genomes that have not changed.

    A plan is reused for the same genome object; the owner promises that genomes are not
    changed after they are first compiled (neat-python never changes a genome once
    reproduction has made it; elites are carried over as the same objects). ``keep``
    drops the plans of genomes not compiled in the last call. (Shapes are shared by all
    compilations, see :func:`shapes_for`.)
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
