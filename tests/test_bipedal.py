"""BipedalWalker-v3 evaluator (replication.tasks.locomotion.bipedal): batched loop vs a single-env loop."""

from __future__ import annotations

import numpy as np
import pytest

from replication.inputs import InputPipeline, make_input_scheme
from replication.tasks.base import LinearController
from replication.tasks.locomotion import bipedal

MAX_STEPS = 200


def _controller(p: int, seed: int = 0, scale: float = 0.5) -> LinearController:
    rng = np.random.default_rng(seed)
    return LinearController(rng.uniform(-scale, scale, (p, 4, 24)), rng.uniform(-0.2, 0.2, (p, 4)))


def _reference(ctrl: LinearController, seeds: np.ndarray, max_steps: int) -> tuple[np.ndarray, int]:
    """Per individual and episode, the plain gymnasium loop with the same seed."""
    p_n, e_n = seeds.shape
    returns = np.zeros((p_n, e_n))
    total = 0
    for p in range(p_n):
        single = LinearController(ctrl.weights[p : p + 1], ctrl.bias[p : p + 1])

        def policy(obs: np.ndarray, single: LinearController = single) -> np.ndarray:
            return single(np.asarray(obs, dtype=float)[None, None])[0, 0]

        for e in range(e_n):
            seed = int(seeds[p, e])
            returns[p, e], steps = bipedal.evaluate_env_reference(policy, seed, max_steps)
            total += steps
    return returns, total


def _seeds(seed: int, p: int, e: int) -> np.ndarray:
    """The reset seeds ``evaluate`` draws first from its generator."""
    return np.random.default_rng(seed).integers(0, 2**31 - 1, size=p * e).reshape(p, e)


@pytest.mark.parametrize("max_steps", [MAX_STEPS, 30])
def test_batched_equals_reference_loop(max_steps: int) -> None:
    ctrl = _controller(4, seed=1)
    ev = bipedal.evaluate(ctrl, np.random.default_rng(11), n_episodes=2, max_steps=max_steps)
    ref, ref_steps = _reference(ctrl, _seeds(11, 4, 2), max_steps)
    assert ev.returns.shape == (4, 2) and ev.fitness.shape == (4,)
    assert np.array_equal(ev.returns, ref)  # exactly, step for step
    assert ev.steps == ref_steps
    np.testing.assert_array_equal(ev.fitness, ref.mean(axis=1))


def test_terms_sum_to_fitness_and_falls_are_counted() -> None:
    ctrl = _controller(6, seed=2, scale=2.0)  # strong random gains: most walkers fall early
    ev = bipedal.evaluate(ctrl, np.random.default_rng(5), n_episodes=1, max_steps=MAX_STEPS)
    total = ev.terms["progress"] + ev.terms["torque"] + ev.terms["fall"]
    np.testing.assert_allclose(total, ev.fitness, rtol=0, atol=1e-9)
    assert np.all(ev.terms["torque"] <= 0)
    assert set(np.unique(ev.terms["fall"])) <= {0.0, -100.0}
    assert ev.steps < 6 * MAX_STEPS  # finished envs are not stepped further
    assert (ev.terms["fall"] == -100.0).any()


def test_deterministic_whatever_ran_before() -> None:
    """Same rng seed -> same result, also after other evaluations in the same process."""
    ctrl = _controller(3, seed=3)
    a = bipedal.evaluate(ctrl, np.random.default_rng(21), n_episodes=1, max_steps=MAX_STEPS)
    bipedal.evaluate(_controller(5, seed=4), np.random.default_rng(0), max_steps=50)
    b = bipedal.evaluate(ctrl, np.random.default_rng(21), n_episodes=1, max_steps=MAX_STEPS)
    assert np.array_equal(a.returns, b.returns) and a.steps == b.steps
    ref, ref_steps = _reference(ctrl, _seeds(21, 3, 1), MAX_STEPS)
    assert np.array_equal(a.returns, ref) and a.steps == ref_steps
    d = bipedal.evaluate(ctrl, np.random.default_rng(22), n_episodes=1, max_steps=MAX_STEPS)
    assert not np.array_equal(a.returns, d.returns)


class _LinearNet:
    """A network with ``forward`` for the input pipeline: linear on n_in inputs."""

    def __init__(self, weights: np.ndarray) -> None:
        self.weights = weights
        self.n_individuals = weights.shape[0]

    def forward(self, x: np.ndarray) -> np.ndarray:
        return np.einsum("pej,pkj->pek", x, self.weights)


def test_runs_with_an_input_pipeline() -> None:
    rng = np.random.default_rng(0)
    scheme = make_input_scheme("esn_combined", 24, 50, rng)
    pipe = InputPipeline(scheme, _LinearNet(rng.uniform(-0.3, 0.3, (2, 4, 50))))
    a = bipedal.evaluate(pipe, np.random.default_rng(1), n_episodes=2, max_steps=40)
    b = bipedal.evaluate(pipe, np.random.default_rng(1), n_episodes=2, max_steps=40)
    assert a.returns.shape == (2, 2) and np.array_equal(a.returns, b.returns)


@pytest.mark.parametrize(
    "kwargs,key", [({"n_episodes": 0}, "n_episodes"), ({"max_steps": 0}, "max_steps")]
)
def test_bad_arguments_raise(kwargs: dict, key: str) -> None:
    with pytest.raises(ValueError, match=key):
        bipedal.evaluate(_controller(1), np.random.default_rng(0), **kwargs)


def test_wrong_controller_output_raises() -> None:
    ctrl = LinearController(np.zeros((2, 5, 24)))  # 5 outputs, the walker has 4 joints
    with pytest.raises(ValueError, match="controller must return"):
        bipedal.evaluate(ctrl, np.random.default_rng(0), max_steps=5)
