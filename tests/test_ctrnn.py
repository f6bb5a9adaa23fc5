"""The batched CTRNN and feed-forward nets against a direct per-neuron loop."""

import math

import numpy as np
import pytest

from replication.nets import ctrnn


def _loop_step(p, h, o, inp):
    """Eq. 2.3 for one network, neuron by neuron (synchronous Euler, shared tau and c)."""
    hidden, n_out = len(h), len(o)
    tau, c = p["tau"], p["c"]
    h2, o2 = list(h), list(o)
    for i in range(hidden):
        a = sum(p["W_hh"][i][j] * h[j] for j in range(hidden)) + sum(
            p["W_ih"][i][k] * inp[k] for k in range(len(inp))) + p["b_h"][0][i]
        h2[i] = h[i] + 0.01 / tau * (-h[i] + math.tanh(c * a))
    for i in range(n_out):
        a = sum(p["W_ho"][i][j] * h[j] for j in range(hidden)) + p["b_o"][0][i]
        o2[i] = o[i] + 0.01 / tau * (-o[i] + math.tanh(c * a))
    return h2, o2


def test_ctrnn_step_matches_direct_loop():
    lay = ctrnn.layout("ctrnn", 4, 2, 2)
    g = ctrnn.random_genomes(lay, 3, np.random.default_rng(0))
    net = ctrnn.controller(g, lay)
    net.reset(2)
    dec = lay.decode(g)
    rng = np.random.default_rng(1)
    states = [[([0.0] * 4, [0.0] * 2) for _ in range(2)] for _ in range(3)]
    for _ in range(30):
        obs = rng.uniform(-1, 1, (3, 2, 2))
        out = net(obs)
        for p in range(3):
            par = {k: (v[p].tolist() if v.ndim > 1 else float(v[p])) for k, v in dec.items()}
            for e in range(2):
                states[p][e] = _loop_step(par, *states[p][e], obs[p, e].tolist())
                np.testing.assert_allclose(out[p, e], states[p][e][1], rtol=1e-12, atol=1e-14)
    assert np.abs(out).max() <= 1.0 and np.abs(out).max() > 0


def test_reset_where_zeroes_only_masked_episodes():
    lay = ctrnn.layout("ctrnn", 3, 2, 2)
    net = ctrnn.controller(ctrnn.random_genomes(lay, 2, np.random.default_rng(0)), lay)
    net.reset(2)
    for _ in range(5):
        net(np.ones((2, 2, 2)))
    mask = np.array([[True, False], [False, False]])
    net.reset_where(mask)
    assert not net.h[0, 0].any() and not net.o[0, 0].any() and net.h[0, 1].any() and net.h[1, 0].any()


def test_layout_sizes_and_bounds():
    for hidden, conns in [(2, 12), (5, 45), (10, 140), (20, 480), (30, 1020)]:
        lay = ctrnn.layout("ctrnn", hidden, 2, 2)
        assert lay.connections == conns  # H^2 + 4H, the thesis's size bands
        assert lay.size == conns + hidden + 2 + 2
    lay = ctrnn.layout("ctrnn", 5, 2, 2)
    g = ctrnn.random_genomes(lay, 200, np.random.default_rng(0))
    assert (g >= lay.lower).all() and (g <= lay.upper).all()
    d = lay.decode(g)
    assert d["tau"].min() >= 0.01 and d["c"].max() <= 10 and np.abs(d["W_hh"]).max() <= 0.6
    ff = ctrnn.layout("feedforward", 3, 2, 1)
    assert ff.connections == 9 and ff.size == 9 + 3 + 1 + 1
    with pytest.raises(ValueError, match="network"):
        ctrnn.layout("lstm", 3, 2, 1)


def test_feedforward_matches_formula():
    lay = ctrnn.layout("feedforward", 3, 2, 1)
    g = ctrnn.random_genomes(lay, 2, np.random.default_rng(4))
    x = np.random.default_rng(5).uniform(-1, 1, (2, 4, 2))
    out = ctrnn.controller(g, lay)(x)
    d = lay.decode(g)
    for p in range(2):
        h = np.tanh(d["c"][p] * (x[p] @ d["W_ih"][p].T + d["b_h"][p]))
        np.testing.assert_allclose(out[p], np.tanh(d["c"][p] * (h @ d["W_ho"][p].T + d["b_o"][p])))
