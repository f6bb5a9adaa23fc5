"""A frozen copy of the NEAT compile, forward pass and CartPole rollout as of 4753945.

The optimised code in ``replication.nets`` and ``replication.tasks.classic_control.cartpole`` must give the
same bits as this (``tests/test_neat_exact.py``): the project's committed results were made
with it. Layers come from ``neat.graphs.feed_forward_layers`` itself (what
``replication.nets.neat_plan.layers`` reproduces, ``tests/test_neat_fast.py``). Do not
optimise this file.
"""

from __future__ import annotations

import neat
import numpy as np

from replication.nets.neat_compile import ACTIVATIONS

ACT_NAMES = list(ACTIVATIONS)
FIELDS = ("w_in", "w_node", "bias", "response", "act", "depth", "out_slot", "n_hidden",
          "n_connections", "input_used")


def compile_ref(genomes, gc) -> dict:
    """The arrays of the former ``compile_population`` (genome by genome, dense)."""
    input_keys, output_keys = list(gc.input_keys), list(gc.output_keys)
    in_index = {k: i for i, k in enumerate(input_keys)}
    plans = []
    for g in genomes:
        conns = [cg.key for cg in g.connections.values() if cg.enabled]
        steps, required = neat.graphs.feed_forward_layers(input_keys, output_keys, conns)
        order = [n for layer in steps for n in sorted(layer)]
        depth = {n: d for d, layer in enumerate(steps) for n in layer}
        slot = {n: m for m, n in enumerate(order)}
        ins, nodes = [], []
        for cg in g.connections.values():
            if cg.enabled and cg.key[1] in slot:
                i, o = cg.key
                if i in in_index:
                    ins.append((slot[o], in_index[i], cg.weight))
                elif i in required:
                    nodes.append((slot[o], slot[i], cg.weight))
        plans.append((g, order, depth, slot, ins, nodes))
    n_pop, n_in = len(genomes), len(input_keys)
    n_slots = max([len(pl[1]) for pl in plans] + [len(output_keys)])
    a = {"w_in": np.zeros((n_pop, n_slots, n_in)), "w_node": np.zeros((n_pop, n_slots, n_slots)),
         "bias": np.zeros((n_pop, n_slots)), "response": np.ones((n_pop, n_slots)),
         "act": np.zeros((n_pop, n_slots), dtype=np.int64),
         "depth": np.full((n_pop, n_slots), -1, dtype=np.int64),
         "input_used": np.zeros((n_pop, n_in), dtype=bool),
         "out_slot": np.zeros((n_pop, len(output_keys)), dtype=np.int64),
         "n_hidden": np.zeros(n_pop, dtype=np.int64), "n_connections": np.zeros(n_pop, dtype=np.int64)}
    for p, (g, order, depth, slot, ins, nodes) in enumerate(plans):
        for m, n in enumerate(order):
            ng = g.nodes[n]
            a["bias"][p, m], a["response"][p, m] = ng.bias, ng.response
            a["act"][p, m], a["depth"][p, m] = ACT_NAMES.index(ng.activation), depth[n]
        for m, i, w in ins:
            a["w_in"][p, m, i] = w + 0.0
            a["input_used"][p, i] = True
        for m, k, w in nodes:
            a["w_node"][p, m, k] += w
        a["out_slot"][p] = [slot[k] for k in output_keys]
        a["n_hidden"][p] = len(g.nodes) - len(output_keys)
        a["n_connections"][p] = sum(cg.enabled for cg in g.connections.values())
    return a


def concat_ref(arrays: list[dict]) -> dict:
    """Stacked compiled arrays, the slot axes padded (zero weights, response 1, depth -1)."""
    n_slots = max(a["bias"].shape[1] for a in arrays)
    fill = {"response": 1.0, "depth": -1}
    out = {}
    for name in FIELDS:
        slot_axes = {"w_in": 1, "w_node": 2, "bias": 1, "response": 1, "act": 1, "depth": 1}.get(name, 0)
        parts = []
        for a in arrays:
            x = a[name]
            pad = [(0, 0)] + [(0, n_slots - x.shape[1 + j]) for j in range(slot_axes)] + \
                  [(0, 0)] * (x.ndim - 1 - slot_axes)
            parts.append(np.pad(x, pad, constant_values=fill.get(name, 0)))
        out[name] = np.concatenate(parts)
    return out


def forward_ref(a: dict, x: np.ndarray) -> np.ndarray:
    """The former ``CompiledPopulation.forward``: per node, the input pins summed in ascending
    pin order (``bincount``), plus the sources' values in ascending slot order, then
    ``act(bias + response * s)``, depth step by depth step."""
    n_pop, n_ep, n_in = x.shape
    n_slots = a["bias"].shape[1]
    ep = np.arange(n_ep)

    def flat(p, m, width):
        return (((p[:, None] * n_ep + ep) * width) + m[:, None]).reshape(-1)

    xf = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
    size = n_pop * n_ep * n_slots
    p, m, i = np.nonzero(a["w_in"])
    from_inputs = np.bincount(flat(p, m, n_slots), minlength=size,
                              weights=np.repeat(a["w_in"][p, m, i], n_ep) * xf[flat(p, i, n_in)])
    values = np.zeros(size)
    pn, mn, kn = np.nonzero(a["w_node"])
    depth = a["depth"]
    for d in range(int(depth.max()) + 1):
        dp, dm = np.nonzero(depth == d)
        rows = flat(dp, dm, n_slots)
        order = np.argsort(rows)
        rows = rows[order]
        into = depth[pn, mn] == d
        dst = np.searchsorted(rows, flat(pn[into], mn[into], n_slots))
        w = np.repeat(a["w_node"][pn[into], mn[into], kn[into]], n_ep)
        s = from_inputs[rows]
        if len(w):
            s = s + np.bincount(dst, weights=w * values[flat(pn[into], kn[into], n_slots)],
                                minlength=len(rows))
        z = np.repeat(a["bias"][dp, dm], n_ep)[order] + np.repeat(a["response"][dp, dm], n_ep)[order] * s
        acts = np.repeat(a["act"][dp, dm], n_ep)[order]
        for k in np.unique(acts):
            sel = acts == k
            values[rows[sel]] = ACTIVATIONS[ACT_NAMES[k]](z[sel])
    po = np.repeat(np.arange(n_pop), a["out_slot"].shape[1])
    return values[flat(po, a["out_slot"].reshape(-1), n_slots)].reshape(
        n_pop, a["out_slot"].shape[1], n_ep).transpose(0, 2, 1)


def simulate_ref(a: dict, states: np.ndarray, alpha: float, max_steps: int = 500):
    """The former CartPole ``_simulate`` (no compaction: rows are independent), on arrays ``a``."""
    from replication.tasks.classic_control.cartpole import (
        FORCE_MAG,
        GRAVITY,
        LENGTH,
        MASSPOLE,
        POLEMASS_LENGTH,
        TAU,
        THETA_THRESHOLD,
        TOTAL_MASS,
        X_THRESHOLD,
    )
    s = np.moveaxis(states.astype(np.float64), -1, 0).copy()
    alive = np.ones(states.shape[:2], dtype=bool)
    balance, position = np.zeros(alive.shape), np.zeros(alive.shape)
    for _ in range(max_steps):
        obs = np.moveaxis(s.astype(np.float32), 0, -1).astype(np.float64)
        force = np.where(forward_ref(a, obs)[..., 0] > 0.0, FORCE_MAG, -FORCE_MAG)
        x, x_dot, theta, theta_dot = s
        costheta, sintheta = np.cos(theta), np.sin(theta)
        temp = (force + POLEMASS_LENGTH * np.square(theta_dot) * sintheta) / TOTAL_MASS
        thetaacc = (GRAVITY * sintheta - costheta * temp) / (
            LENGTH * (4.0 / 3.0 - MASSPOLE * np.square(costheta) / TOTAL_MASS))
        xacc = temp - POLEMASS_LENGTH * thetaacc * costheta / TOTAL_MASS
        x += TAU * x_dot
        x_dot += TAU * xacc
        theta += TAU * theta_dot
        theta_dot += TAU * thetaacc
        balance += alive
        if alpha:
            position -= alive * (alpha * np.abs(s[0].astype(np.float32).astype(np.float64)))
        alive &= ~((np.abs(s[0]) > X_THRESHOLD) | (np.abs(s[2]) > THETA_THRESHOLD))
        if not alive.any():
            break
    return balance, position
