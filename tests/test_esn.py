"""Echo state network (replication.nets.esn): weights, spectral radius, echo state property."""

from __future__ import annotations

import numpy as np
import pytest

from replication.nets.esn import EchoStateNetwork, spectral_radius_of


@pytest.mark.parametrize(
    "n_res,conn,rho", [(10, 0.1, 0.9), (2, 0.1, 0.9), (70, 0.1, 0.5), (20, 1.0, 0.99)]
)
def test_spectral_radius_equals_set_value(n_res: int, conn: float, rho: float) -> None:
    for seed in range(5):
        esn = EchoStateNetwork(4, n_res, 3, spectral_radius=rho, connectivity=conn,
                               rng=np.random.default_rng(seed))
        assert abs(spectral_radius_of(esn.w_res) - rho) < 1e-9
        assert (esn.w_res != 0).any(axis=1).all()  # every row driven
        assert np.all(np.abs(esn.w_in) <= 1.0) and np.all(np.abs(esn.w_out) <= 1.0)


def test_tiny_sparse_reservoirs_are_never_nilpotent() -> None:
    for seed in range(200):
        esn = EchoStateNetwork(1, 3, 1, connectivity=0.05, rng=np.random.default_rng(seed))
        assert abs(spectral_radius_of(esn.w_res) - 0.9) < 1e-9


def test_sparsity_follows_connectivity() -> None:
    esn = EchoStateNetwork(4, 200, 2, connectivity=0.1, rng=np.random.default_rng(0))
    density = np.count_nonzero(esn.w_res) / esn.w_res.size
    assert 0.08 < density < 0.12


def test_same_seed_same_weights() -> None:
    a = EchoStateNetwork(4, 10, 5, rng=np.random.default_rng(3))
    b = EchoStateNetwork(4, 10, 5, rng=np.random.default_rng(3))
    c = EchoStateNetwork(4, 10, 5, rng=np.random.default_rng(4))
    for name in ("w_in", "w_res", "w_out"):
        assert np.array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(a.w_in, c.w_in)


def test_echo_state_property() -> None:
    rng = np.random.default_rng(1)
    esn = EchoStateNetwork(3, 50, 4, rng=rng)
    starts = np.stack([rng.uniform(-1, 1, 50), rng.uniform(-1, 1, 50)])
    esn.reset((2,), initial_state=starts)
    first = np.linalg.norm(esn.state[0] - esn.state[1])
    for _ in range(300):
        u = rng.uniform(-1, 1, 3)
        esn.step(np.stack([u, u]))  # the same input drives both copies
    assert first > 1.0
    assert np.linalg.norm(esn.state[0] - esn.state[1]) < 1e-6


def test_batched_step_equals_per_sample_loop() -> None:
    rng = np.random.default_rng(2)
    esn = EchoStateNetwork(4, 10, 6, rng=rng)
    single = EchoStateNetwork(4, 10, 6, rng=np.random.default_rng(2))
    u = rng.uniform(-2, 2, size=(15, 3, 2, 4))  # (T, P, E, D)
    esn.reset((3, 2))
    batched = np.stack([esn.step(u[t]) for t in range(15)])
    assert batched.shape == (15, 3, 2, 6)
    for p in range(3):
        for e in range(2):
            single.reset()
            x = np.zeros(10)
            for t in range(15):
                y = single.step(u[t, p, e])
                x = np.tanh(single.w_in @ u[t, p, e] + single.w_res @ x)  # Eq. x(t)
                np.testing.assert_allclose(y, single.w_out @ x, rtol=0, atol=1e-12)
                np.testing.assert_allclose(batched[t, p, e], y, rtol=0, atol=1e-12)


def test_reset_zeroes_state_and_checks_batch_shape() -> None:
    esn = EchoStateNetwork(2, 5, 1, rng=np.random.default_rng(0))
    esn.reset((4, 3))
    assert esn.state.shape == (4, 3, 5) and not esn.state.any()
    esn.step(np.ones((4, 3, 2)))
    assert esn.state.any()
    with pytest.raises(ValueError, match="batch shape"):
        esn.step(np.ones((2, 3, 2)))
    with pytest.raises(ValueError, match="n_inputs"):
        esn.step(np.ones((4, 3, 5)))


@pytest.mark.parametrize(
    "kwargs,name",
    [
        ({"spectral_radius": 0.0}, "spectral_radius"),
        ({"spectral_radius": -0.5}, "spectral_radius"),
        ({"connectivity": 0.0}, "connectivity"),
        ({"connectivity": 1.5}, "connectivity"),
        ({"n_inputs": 0}, "n_inputs"),
        ({"n_reservoir": -3}, "n_reservoir"),
        ({"n_outputs": 0}, "n_outputs"),
        ({"n_reservoir": 2.5}, "n_reservoir"),
        ({"input_scaling": 0.0}, "input_scaling"),
    ],
)
def test_bad_parameters_raise(kwargs: dict, name: str) -> None:
    args = {"n_inputs": 4, "n_reservoir": 10, "n_outputs": 2, **kwargs}
    with pytest.raises(ValueError, match=name):
        EchoStateNetwork(**args, rng=np.random.default_rng(0))
