"""neat-python 2.0's ``DefaultGenome.distance`` written out for small genomes: the same floats.

``DefaultGenome.distance`` calls ``DefaultNodeGene.distance`` / ``DefaultConnectionGene.distance``
once per homologous gene, each a method call that also looks up
``config.compatibility_weight_coefficient``. :func:`genome_distance` performs the same float
operations in the same order on the genes' attributes directly: per homologous gene
``abs(Δbias) + abs(Δresponse)``, ``+= abs(Δtime_constant)``, ``+= 1.0`` per differing
activation / aggregation (connections: ``abs(Δweight)``, ``+= 1.0`` if enabled differs), times
the weight coefficient, summed from ``0.0`` in ``self``'s gene order; then
``(sum + disjoint_coefficient * disjoint) / max(len)``, node part plus connection part. The
disjoint count is neat-python's (genes of either genome missing from the other), counted as
``(len(other) - matches) + (len(self) - matches)``: the same integer.
"""

from __future__ import annotations

from typing import Any


def genome_distance(self: Any, other: Any, wc: float, dc: float) -> float:
    """``self.distance(other, config)`` for ``DefaultGenome``s of neat-python's default genes.

    ``wc`` / ``dc`` are the config's compatibility weight / disjoint coefficients.
    """
    node_distance = 0.0
    sn, on = self.nodes, other.nodes
    if sn or on:
        total, matches = 0.0, 0
        get = on.get
        for k, n1 in sn.items():
            n2 = get(k)
            if n2 is not None:
                matches += 1
                d = abs(n1.bias - n2.bias) + abs(n1.response - n2.response)
                d += abs(n1.time_constant - n2.time_constant)
                if n1.activation != n2.activation:
                    d += 1.0
                if n1.aggregation != n2.aggregation:
                    d += 1.0
                total += d * wc
        ls, lo = len(sn), len(on)
        node_distance = (total + (dc * ((lo - matches) + (ls - matches)))) / max(ls, lo)
    connection_distance = 0.0
    sc, oc = self.connections, other.connections
    if sc or oc:
        total, matches = 0.0, 0
        get = oc.get
        for k, c1 in sc.items():
            c2 = get(k)
            if c2 is not None:
                matches += 1
                d = abs(c1.weight - c2.weight)
                if c1.enabled != c2.enabled:
                    d += 1.0
                total += d * wc
        ls, lo = len(sc), len(oc)
        connection_distance = (total + (dc * ((lo - matches) + (ls - matches)))) / max(ls, lo)
    return node_distance + connection_distance
