"""The batched forward pass of a compiled NEAT population, as one flat graph.

:class:`FlatPlan` lays out every (genome, slot, episode) of a ``CompiledPopulation`` as one row
of a value vector: first the constant nodes (no incoming connection: their value
``act(bias + response * 0.0)`` is computed once), then the other nodes depth by depth, each
depth a contiguous range, so a depth step reads and writes slices instead of gathers and
scatters. Per node the sums are formed as they always were (``tests/test_neat_exact.py``
checks the bits against a frozen copy of the former pass): the input pins' terms summed
sequentially in ascending pin order (``bincount`` over the nonzero weights in (genome, slot,
pin) order), then ``from_inputs + (the source slots' terms in ascending slot order)``, then
``bias + response * s``, then the activation. No BLAS, no pairwise sums.
"""

from __future__ import annotations

from collections.abc import Callable

import numba
import numpy as np

ROWS_PER_BLOCK = 32  # nodes of one depth summed together by forward_shared: temporaries stay in cache


class FlatPlan:
    """Index arrays of the flat graph of a compiled population for ``n_episodes`` episodes."""

    def __init__(self, net, n_episodes: int, activations: dict[str, Callable],
                 act_names: list[str]) -> None:
        n_pop, n_slots = net.bias.shape
        n_ep = n_episodes
        ep = np.arange(n_ep)
        self.n_pop, self.n_ep, self.n_inputs = n_pop, n_ep, net.n_inputs
        self.activations, self.act_names = activations, act_names
        p, m, i = np.nonzero(net.w_in)
        pn, mn, kn = np.nonzero(net.w_node)
        fed = np.zeros((n_pop, n_slots), dtype=bool)
        fed[p, m] = True
        fed[pn, mn] = True
        used = net.depth >= 0
        const = used & ~fed
        pos = np.zeros((n_pop, n_slots), dtype=np.int64)  # row of (genome, slot), episode 0
        n_const = int(const.sum())
        cp, cm = np.nonzero(const)
        row_p = [np.repeat(cp, n_ep)]
        pos[cp, cm] = np.arange(n_const) * n_ep
        start = self.n_const = n_const * n_ep
        self.values = np.zeros((n_const + int(fed.sum())) * n_ep)
        if n_const:  # once: act(bias + response * 0.0), as a node with nothing to sum gets
            z = np.repeat(net.bias[cp, cm] + net.response[cp, cm] * 0.0, n_ep)
            self._activate(z, np.repeat(net.act[cp, cm], n_ep), 0)
        self.depths = []
        for d in range(int(net.depth.max()) + 1 if net.depth.size else 0):
            dp, dm = np.nonzero((net.depth == d) & fed)
            if not len(dp):
                continue
            pos[dp, dm] = start + np.arange(len(dp)) * n_ep
            row_p.append(np.repeat(dp, n_ep))
            into = net.depth[pn, mn] == d
            w = dst = src = None
            if into.any():
                w = np.repeat(net.w_node[pn[into], mn[into], kn[into]], n_ep)
                dst = ((pos[pn[into], mn[into]] - start)[:, None] + ep).reshape(-1)
                src = (pos[pn[into], kn[into]][:, None] + ep).reshape(-1)
            resp = np.repeat(net.response[dp, dm], n_ep)
            acts = np.repeat(net.act[dp, dm], n_ep)
            b = start + len(dp) * n_ep
            self.depths.append((start, b, src, dst, w, np.repeat(net.bias[dp, dm], n_ep),
                                None if (resp == 1.0).all() else resp, acts,
                                act_names[acts[0]] if (acts == acts[0]).all() else None))
            start = b
        self.n_fed = start - self.n_const
        self.row_p = np.concatenate(row_p)  # genome of each row
        self.in_w = np.repeat(net.w_in[p, m, i], n_ep)
        self.in_dst = ((pos[p, m] - self.n_const)[:, None] + ep).reshape(-1)
        self._in_pi = (p, i)
        self._in_src: dict[bool, np.ndarray] = {}
        po = np.repeat(np.arange(n_pop), net.n_outputs)
        self.out = (pos[po, net.out_slot.reshape(-1)][:, None] + ep).reshape(
            n_pop, net.n_outputs, n_ep).transpose(0, 2, 1)

    def in_src(self, pins_first: bool) -> np.ndarray:
        """Where each input term's pin value is in the flat inputs: (P, E, n_in) order, or
        (n_in, P, E) order (the simulator's observation layout, no transposing copy)."""
        src = self._in_src.get(pins_first)
        if src is None:
            (p, i), ep = self._in_pi, np.arange(self.n_ep)
            if pins_first:
                src = ((i * self.n_pop + p)[:, None] * self.n_ep + ep).reshape(-1)
            else:
                src = ((p[:, None] * self.n_ep + ep) * self.n_inputs + i[:, None]).reshape(-1)
            src = self._in_src[pins_first] = src
        return src

    def take(self, rows: np.ndarray) -> FlatPlan:
        """The plan of genomes ``rows`` only (ascending, unique), derived from this one: every
        kept row keeps its terms in the same order, so its outputs are the same bits."""
        keep_g = np.zeros(self.n_pop, dtype=bool)
        keep_g[rows] = True
        new_g = np.cumsum(keep_g) - 1
        kr = keep_g[self.row_p]
        newpos = np.cumsum(kr) - 1
        new = object.__new__(FlatPlan)
        new.n_pop, new.n_ep, new.n_inputs = len(rows), self.n_ep, self.n_inputs
        new.activations, new.act_names = self.activations, self.act_names
        new.values, new.row_p = self.values[kr], new_g[self.row_p[kr]]
        new.n_const = start = int(kr[:self.n_const].sum())
        new.depths = []
        for a, b, src, dst, w, bias, resp, acts, act in self.depths:
            km = kr[a:b]
            n = int(km.sum())
            if not n:
                continue
            if w is not None:
                ke = km[dst]
                w, dst, src = ((w[ke], newpos[a + dst[ke]] - start, newpos[src[ke]])
                               if ke.any() else (None, None, None))
            acts = acts[km]
            if act is None and (acts == acts[0]).all():
                act = self.act_names[acts[0]]
            new.depths.append((start, start + n, src, dst, w, bias[km],
                               None if resp is None else resp[km], acts, act))
            start += n
        new.n_fed = start - new.n_const
        p, i = self._in_pi
        kc = keep_g[p]
        ke = np.repeat(kc, self.n_ep)
        new.in_w = self.in_w[ke]
        new.in_dst = newpos[self.in_dst[ke] + self.n_const] - new.n_const
        new._in_pi, new._in_src = (new_g[p[kc]], i[kc]), {}
        new.out = newpos[self.out[rows]]
        return new

    def forward(self, x: np.ndarray) -> np.ndarray:
        """Outputs (P, E, n_outputs) for inputs ``x`` (P, E, n_in): read in place if ``x`` is a
        transposed view of an (n_in, P, E) array (the CartPole simulator's layout)."""
        x = np.asarray(x, dtype=np.float64)
        if x.shape != (self.n_pop, self.n_ep, self.n_inputs):
            raise ValueError(f"inputs must have shape (P={self.n_pop}, E={self.n_ep}, "
                             f"{self.n_inputs}), got {x.shape}")
        xt = x.transpose(2, 0, 1)
        if xt.flags.c_contiguous and not x.flags.c_contiguous:
            return self.run(xt.reshape(-1), True)
        return self.run(np.ascontiguousarray(x).reshape(-1), False)

    def _activate(self, z: np.ndarray, acts: np.ndarray, a: int) -> None:
        """``values[a:a+len(z)] = act(z)`` per row's activation (each on a contiguous array)."""
        out = self.values[a:a + len(z)]
        for k in np.unique(acts):
            sel = np.flatnonzero(acts == k)
            out[sel] = self.activations[self.act_names[k]](z[sel])

    def run(self, xf: np.ndarray, pins_first: bool) -> np.ndarray:
        """Outputs (P, E, n_outputs) for the flat inputs ``xf`` (layout: see ``in_src``)."""
        values = self.values
        from_inputs = np.bincount(self.in_dst, weights=self.in_w * xf[self.in_src(pins_first)],
                                  minlength=self.n_fed)
        off = self.n_const
        for a, b, src, dst, w, bias, resp, acts, act in self.depths:
            s = from_inputs[a - off:b - off]
            if w is not None:
                t = np.bincount(dst, weights=w * values[src], minlength=b - a)
                t += s  # from_inputs + node terms (+ commutes bit for bit)
                s = t
            if resp is None:  # response 1.0 everywhere: 1.0 * s is s, bit for bit
                z = s + bias if w is None else np.add(s, bias, out=s)
            else:
                z = resp * s
                z += bias
            if act == "tanh":  # the common case: neat-python's tanh(2.5 z), written in place
                z *= 2.5
                np.tanh(z, out=values[a:b])
            elif act is not None:
                values[a:b] = self.activations[act](z)
            else:
                self._activate(z, acts, a)
        return values[self.out]


def forward_shared(net, x: np.ndarray, activations: dict[str, Callable],
                   act_names: list[str]) -> np.ndarray:
    """Outputs (P, E, n_outputs) when every genome sees the same inputs ``x`` (E, n_in).

    The bits of :func:`forward_shared_reference` (``tests/test_neat_shared_inputs.py``), with
    the nodes laid out depth by depth as rows of one (nodes, E) array, so each depth is a
    contiguous block: one compiled pass (:func:`_depth_sums`) forms every node's
    ``bias + response * s`` with each sum in the reference's order (input pins ascending from
    0.0, source nodes in ascending slot order from 0.0, then ``node terms + from_inputs``),
    skipping zero weights, whose terms ``0.0 * v`` add nothing to a sum that starts at +0.0;
    the activation is then the same numpy call on the block, in place. Non-finite inputs or
    values: the flat reference pass (:class:`FlatPlan`). The result is a (P, E, n_outputs) view
    of a contiguous (P, n_outputs, E) array, the layout a task that scores per output reads.
    """
    n_pop, n_slots = net.bias.shape
    n_ep = x.shape[0]
    xt = np.ascontiguousarray(x.T, dtype=np.float64)  # (n_in, E): one row per input pin
    if not np.isfinite(xt).all():
        return _flat(net, x, activations, act_names)
    depth = net.depth.reshape(-1)
    order = np.argsort(depth, kind="stable")  # (genome, slot) pairs by depth, then genome, slot
    order = order[depth[order] >= 0]
    row_of = np.full(n_pop * n_slots, -1, dtype=np.int64)  # (genome, slot) -> row of `values`
    row_of[order] = np.arange(len(order))
    bounds = np.searchsorted(depth[order], np.arange(int(depth.max(initial=-1)) + 2))
    dp, dm = np.divmod(order, n_slots)
    values = np.empty((len(order), n_ep))  # the node values, depth after depth
    acts = net.act.reshape(-1)[order]
    for d in range(len(bounds) - 1):
        lo, hi = int(bounds[d]), int(bounds[d + 1])
        if lo == hi:
            continue
        z = values[lo:hi]  # pre-activations bias + response * s, then the values
        _depth_sums(xt, values, row_of.reshape(n_pop, n_slots), dp[lo:hi], dm[lo:hi],
                    net.w_in, net.w_node, net.response, net.bias, z)
        block = acts[lo:hi]
        if (block == block[0]).all() and act_names[block[0]] == "tanh":
            z *= 2.5  # neat-python's tanh(2.5 z), in place (the bits of ``_tanh``)
            np.tanh(z, out=z)
        elif (block == block[0]).all():
            z[...] = activations[act_names[block[0]]](z)
        else:
            for a in np.unique(block):
                sel = block == a
                z[sel] = activations[act_names[a]](np.ascontiguousarray(z[sel]))
    if not np.isfinite(values).all():
        return _flat(net, x, activations, act_names)
    out = values[row_of[np.arange(n_pop)[:, None] * n_slots + net.out_slot]]  # (P, n_out, E)
    return out.transpose(0, 2, 1)


@numba.njit(cache=True)
def _depth_sums(xt: np.ndarray, values: np.ndarray, row_of: np.ndarray, dp: np.ndarray,
                dm: np.ndarray, w_in: np.ndarray, w_node: np.ndarray, response: np.ndarray,
                bias: np.ndarray, z: np.ndarray) -> None:
    """``z[r] = bias + response * (Σ_k w_k v_k + Σ_i w_i x_i)`` for the nodes ``(dp[r], dm[r])``
    of one depth, over every episode (``v_k``: row ``row_of[p, k]`` of ``values``); each sum from
    0.0 in ascending pin / slot order, as the reference forms it (no fastmath: the compiler
    keeps the order and fuses nothing)."""
    n_in, n_ep = xt.shape
    n_slots = row_of.shape[1]
    s = np.empty(n_ep)  # Σ_i w_i x_i of one node, per episode
    for r in range(len(dp)):
        p, m = dp[r], dm[r]
        s[:] = 0.0
        for i in range(n_in):
            w = w_in[p, m, i]
            if w != 0.0:
                for e in range(n_ep):
                    s[e] += w * xt[i, e]
        t = z[r]  # Σ_k w_k v_k, then + s
        t[:] = 0.0
        for k in range(n_slots):
            w = w_node[p, m, k]
            if w != 0.0:
                v = values[row_of[p, k]]
                for e in range(n_ep):
                    t[e] += w * v[e]
        resp, b = response[p, m], bias[p, m]
        for e in range(n_ep):
            t[e] = resp * (t[e] + s[e]) + b


def forward_shared_reference(net, x: np.ndarray, activations: dict[str, Callable],
                   act_names: list[str]) -> np.ndarray:
    """Outputs (P, E, n_outputs) when every genome sees the same inputs ``x`` (E, n_in), in
    numpy blocks (the reference of :func:`forward_shared`, which computes its bits compiled).

    What :class:`FlatPlan` computes, without laying out a row per (genome, slot, episode): the
    nodes of one depth are rows of an (R, E) array, and each node's sum is formed in the same
    order (input pins ascending from 0.0, then the source slots ascending from 0.0, then
    ``from_inputs + node terms``, ``bias + response * s`` and the activation), so the bits are
    the same. A missing link is a zero weight here: its term ``0.0 * v`` (v finite: an input or
    an activation's value) adds nothing to a sum that starts at +0.0. Constant nodes (nothing
    feeds them) get ``act(bias + response * 0.0)``, as there. If an input or a node value is
    not finite (0.0 * inf would be NaN), the population is evaluated by :class:`FlatPlan`.
    """
    n_pop, n_slots = net.bias.shape
    n_ep = x.shape[0]
    xt = np.ascontiguousarray(x.T)  # (n_in, E): one row per input pin
    if not np.isfinite(xt).all():
        return _flat(net, x, activations, act_names)
    values = np.zeros((n_pop, n_slots, n_ep))
    tmp = np.empty((ROWS_PER_BLOCK, n_ep))
    for d in range(int(net.depth.max()) + 1 if net.depth.size else 0):
        dp_all, dm_all = np.nonzero(net.depth == d)
        if not len(dp_all):
            continue
        for dp, dm in _blocks(dp_all, dm_all, net.w_in[dp_all, dm_all] != 0,
                              net.w_node[dp_all, dm_all] != 0):
            w_in, w_node = net.w_in[dp, dm], net.w_node[dp, dm]  # (R, n_in), (R, M)
            tm = tmp[:len(dp)]
            s = np.zeros((len(dp), n_ep))
            for i in np.flatnonzero((w_in != 0).any(axis=0)):  # Σ_i w_i x_i, pins ascending
                s += np.multiply(w_in[:, i, None], xt[i], out=tm)
            t = np.zeros((len(dp), n_ep))
            for k in np.flatnonzero((w_node != 0).any(axis=0)):  # Σ_k w_k v_k, slots ascending
                t += np.multiply(w_node[:, k, None], values[dp, k], out=tm)
            t += s
            z = np.multiply(net.response[dp, dm][:, None], t, out=t)  # 1.0 * t is t, bit for bit
            z += net.bias[dp, dm][:, None]
            acts = net.act[dp, dm]
            for a in np.unique(acts):
                sel = acts == a
                if sel.all():
                    values[dp, dm] = activations[act_names[a]](z)
                else:
                    values[dp[sel], dm[sel]] = activations[act_names[a]](np.ascontiguousarray(z[sel]))
    if not np.isfinite(values).all():
        return _flat(net, x, activations, act_names)
    po = np.repeat(np.arange(n_pop), net.n_outputs)
    out = values[po, net.out_slot.reshape(-1)].reshape(n_pop, net.n_outputs, n_ep)
    return np.ascontiguousarray(out.transpose(0, 2, 1))


def _blocks(dp: np.ndarray, dm: np.ndarray, in_used: np.ndarray, node_used: np.ndarray):
    """The nodes (genome ``dp``, slot ``dm``) of one depth in blocks of at most ROWS_PER_BLOCK
    that share which pins and slots feed them (a population shares most topologies), so a
    block loops over its own sources only. Rows are independent: the grouping keeps the bits."""
    used = np.packbits(np.concatenate([in_used, node_used], axis=1), axis=1)
    _, group = np.unique(used, axis=0, return_inverse=True)
    order = np.argsort(group.reshape(-1), kind="stable")
    bounds = np.flatnonzero(np.diff(group.reshape(-1)[order])) + 1
    for rows in np.split(order, bounds):
        for r in range(0, len(rows), ROWS_PER_BLOCK):
            k = rows[r:r + ROWS_PER_BLOCK]
            yield dp[k], dm[k]


def _flat(net, x: np.ndarray, activations: dict[str, Callable], act_names: list[str]) -> np.ndarray:
    """The reference pass of ``forward_shared``'s inputs (every genome sees ``x``)."""
    n_pop = net.bias.shape[0]
    xb = np.broadcast_to(x, (n_pop, *x.shape))
    return FlatPlan(net, x.shape[0], activations, act_names).forward(xb)
