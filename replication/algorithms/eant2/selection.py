"""EANT2's diversity-keeping selection (Siebel & Sommer 2007, Sec. 3.3.3).

Rank-based and greedy: the fittest first, but among individuals within ``tolerance`` of the
best remaining fitness the smallest network is ranked first. At most ``max_copies`` (1) of
structurally identical individuals (same genes, weights ignored) and at most ``max_similar``
(2) "similar" ones (same neurons, connections may differ) are kept; the constants are those of
the Rust reference implementation ``pengowen123/eant2`` (``select.rs``: MAX_COPIES 1,
MAX_SIMILAR 2), which reads the text the same way. Ties break on the individual's index, so
the result is deterministic.
"""

from __future__ import annotations

from collections.abc import Sequence


def select(fitness: Sequence[float], sizes: Sequence[int], structure_keys: Sequence[tuple],
           neuron_keys: Sequence[tuple], n_keep: int, tolerance: float,
           max_copies: int = 1, max_similar: int = 2) -> list[int]:
    """Indices of the individuals kept, in rank order (best first)."""
    remaining = list(range(len(fitness)))
    kept: list[int] = []
    copies: dict[tuple, int] = {}
    similar: dict[tuple, int] = {}
    while remaining and len(kept) < n_keep:
        best_f = max(fitness[i] for i in remaining)
        near = [i for i in remaining if fitness[i] >= best_f - tolerance]
        pick = min(near, key=lambda i: (sizes[i], -fitness[i], i))
        remaining.remove(pick)
        s, n = structure_keys[pick], neuron_keys[pick]
        if copies.get(s, 0) >= max_copies or similar.get(n, 0) >= max_similar:
            continue
        copies[s] = copies.get(s, 0) + 1
        similar[n] = similar.get(n, 0) + 1
        kept.append(pick)
    return kept
