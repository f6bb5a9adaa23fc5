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

    ``wc`` / ``dc`` are the config's compatibility weight / disjoint coefficients. Without
    connection genes neat-python adds its ``connection_distance = 0.0``: so does this.
    """
    sn = self.nodes
    on = other.nodes
    if sn or on:
        total = 0.0
        matches = 0
        for k, n1 in sn.items():
            if k in on:
                n2 = on[k]
                matches += 1
                d = abs(n1.bias - n2.bias) + abs(n1.response - n2.response)
                d += abs(n1.time_constant - n2.time_constant)
                if n1.activation != n2.activation:
                    d += 1.0
                if n1.aggregation != n2.aggregation:
                    d += 1.0
                total += d * wc
        ls = len(sn)
        lo = len(on)
        node_distance = ((total + (dc * ((lo - matches) + (ls - matches))))
                         / (lo if lo > ls else ls))
    else:
        node_distance = 0.0
    sc = self.connections
    oc = other.connections
    if sc or oc:
        total = 0.0
        matches = 0
        for k, c1 in sc.items():
            c2 = oc.get(k)
            if c2 is not None:
                matches += 1
                d = abs(c1.weight - c2.weight)
                if c1.enabled != c2.enabled:
                    d += 1.0
                total += d * wc
        ls = len(sc)
        lo = len(oc)
        return node_distance + ((total + (dc * ((lo - matches) + (ls - matches))))
                                / (lo if lo > ls else ls))
    return node_distance + 0.0


def genome_distances(self: Any, others: list, wc: float, dc: float) -> list[float]:
    """:func:`genome_distance` of ``self`` to each of ``others``, ``self``'s genes read once.

    The same operations as :func:`genome_distance`, ``self``'s attributes taken from tuples
    made once instead of from its gene objects for every pair.
    """
    sn = [(k, n.bias, n.response, n.time_constant, n.activation, n.aggregation)
          for k, n in self.nodes.items()]
    sc = [(k, c.weight, c.enabled) for k, c in self.connections.items()]
    lsn, lsc = len(sn), len(sc)
    out = []
    for other in others:
        on = other.nodes
        lo = len(on)
        if lsn or lo:
            total = 0.0
            matches = 0
            for k, b, r, t, a, g in sn:
                n2 = on.get(k)
                if n2 is not None:
                    matches += 1
                    d = abs(b - n2.bias) + abs(r - n2.response)
                    d += abs(t - n2.time_constant)
                    if a != n2.activation:
                        d += 1.0
                    if g != n2.aggregation:
                        d += 1.0
                    total += d * wc
            node_distance = ((total + (dc * ((lo - matches) + (lsn - matches))))
                             / (lo if lo > lsn else lsn))
        else:
            node_distance = 0.0
        oc = other.connections
        lo = len(oc)
        if lsc or lo:
            total = 0.0
            matches = 0
            for k, w, e in sc:
                c2 = oc.get(k)
                if c2 is not None:
                    matches += 1
                    d = abs(w - c2.weight)
                    if e != c2.enabled:
                        d += 1.0
                    total += d * wc
            out.append(node_distance + (total + (dc * ((lo - matches) + (lsc - matches))))
                       / (lo if lo > lsc else lsc))
        else:
            out.append(node_distance + 0.0)
    return out
