"""Non-finite network outputs in every task: the individual gets the task's worst fitness, the
counter ``nonfinite`` counts its episodes, the other individuals score as without it, and a
trial with such a controller finishes (its log has the column, its summary the total)."""

from __future__ import annotations

import csv
import dataclasses
import json

import numpy as np
import pytest
from conftest import GATHERING_WORLD

from replication.algorithms.base import Algorithm, GenerationStats, Setup, check_fitness
from replication.config import condition
from replication.tasks import TASKS, get_task
from replication.tasks.base import NONFINITE, LinearController
from replication.trial import TrialPaths, run_trial

P = 7  # rows 0 and 6 stay finite
BAD = {1: np.nan, 2: np.inf, 3: -np.inf, 4: 1e300, 5: -1e300}
#: task -> rows whose huge finite output overflows the score (counted, worst); elsewhere such
#: an output is an action like any finite one (clipped; in servoing, -1e300 moves the camera
#: far back, which scores finite)
OVERFLOWS = {"xor": {4, 5}, "servoing": {4}}
#: task -> (n_episodes, task parameters with max_steps) of the evaluate tests
CASES = {
    "cartpole": (2, {"alpha": 0.1, "max_steps": 100}),
    "xor": (1, {}),
    "servoing": (1, {}),
    "a1": (1, {"max_steps": 15}),
    "bipedal": (1, {"max_steps": 40}),
    "robot_ball": (2, {"snapshots": 2, "max_steps": 40}),
    "gathering": (2, {"max_steps": 15}),
}
#: task -> (study, condition) of a short trial
TRIALS = {
    "cartpole": ("neat_a1", "cartpole_discount"),
    "xor": ("ga_pso_robot_ball", "xor_ga"),
    "servoing": ("eant2_servoing", "eant2"),
    "a1": ("neat_a1", "a1_conservative"),
    "bipedal": ("neat_esn_scaling", "bipedal_plain_24"),
    "robot_ball": ("ga_pso_robot_ball", "cmp_ga_h2"),
    "gathering": ("neat_sane_gathering", "neat_env1"),
}


def _on_its_worker(task: str):
    """The gathering case on the compiled world's worker (conftest.GATHERING_WORLD)."""
    return pytest.param(task, marks=GATHERING_WORLD) if task == "gathering" else task


class _Linear(LinearController):
    """A linear controller that can drop rows (so CartPole compacts it)."""

    def take(self, rows: np.ndarray) -> _Linear:
        return _Linear(self.weights[rows], self.bias[rows])


class Spoiled:
    """``base`` with the outputs of rows ``bad`` (row -> value) replaced by that value."""

    def __init__(self, base: _Linear, bad: dict[int, float]) -> None:
        self.base, self.bad, self.n_individuals = base, bad, base.n_individuals

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        self.base.reset(n_episodes, rng)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        out = np.array(self.base(obs), dtype=float)
        for row, value in self.bad.items():
            out[row] = value
        return out

    def take(self, rows: np.ndarray) -> Spoiled:
        new = {i: self.bad[r] for i, r in enumerate(rows.tolist()) if r in self.bad}
        return Spoiled(self.base.take(rows), new)


def _failing(task: str) -> list[int]:
    """The rows of ``BAD`` that must score the worst in ``task``."""
    return sorted({r for r, v in BAD.items() if not np.isfinite(v)} | OVERFLOWS.get(task, set()))


def _linear(task: str, n: int, seed: int = 0) -> _Linear:
    spec = get_task(task)
    rng = np.random.default_rng(seed)
    return _Linear(rng.normal(0.0, 0.3, (n, spec.n_out, spec.n_obs)), rng.normal(0.0, 0.3, (n, spec.n_out)))


def test_every_task_is_covered_and_declares_the_counter():
    assert set(CASES) == set(TRIALS) == set(TASKS)
    for name in TASKS:
        assert NONFINITE in get_task(name).counters


@pytest.mark.parametrize("task", [_on_its_worker(t) for t in sorted(CASES)])
def test_bad_rows_score_the_worst_and_are_counted(task):
    spec = get_task(task)
    n_ep, params = CASES[task]
    base = _linear(task, P)
    clean = spec.evaluate(base, np.random.default_rng(7), n_episodes=n_ep, **params)
    ev = spec.evaluate(Spoiled(base, BAD), np.random.default_rng(7), n_episodes=n_ep, **params)
    worst = spec.worst_fitness(**params)
    assert np.isfinite(worst) and np.isfinite(ev.fitness).all()
    assert worst <= clean.fitness.min()
    failing = _failing(task)
    good = [r for r in range(P) if r not in failing]
    assert ev.fitness[failing].tolist() == [worst] * len(failing)
    assert ev.terms[NONFINITE][failing].tolist() == [float(n_ep)] * len(failing)
    assert ev.terms[NONFINITE][good].tolist() == [0.0] * len(good)
    assert (ev.returns[failing] == worst).all()
    for r in (0, P - 1):  # rows are independent: the finite ones score as without the others
        assert ev.fitness[r] == clean.fitness[r]
        assert all(ev.terms[k][r] == v[r] for k, v in clean.terms.items())
    assert clean.terms[NONFINITE].sum() == 0


def test_cartpole_stacked_populations_count_their_own_failures():
    spec = get_task("cartpole")
    a, b = _linear("cartpole", 4, 1), _linear("cartpole", 3, 2)
    stacked = Spoiled(_Linear(np.concatenate([a.weights, b.weights]), np.concatenate([a.bias, b.bias])),
                      {1: np.nan, 5: np.inf})
    many = spec.evaluate_many(stacked, [4, 3], [np.random.default_rng(3), np.random.default_rng(4)],
                              n_episodes=2, alpha=0.1)
    one = [spec.evaluate(Spoiled(a, {1: np.nan}), np.random.default_rng(3), 2, alpha=0.1),
           spec.evaluate(Spoiled(b, {1: np.inf}), np.random.default_rng(4), 2, alpha=0.1)]
    for m, o in zip(many, one):
        assert np.array_equal(m.returns, o.returns) and m.steps == o.steps
        assert np.array_equal(m.terms[NONFINITE], o.terms[NONFINITE])
    assert many[0].terms[NONFINITE].tolist() == [0.0, 2.0, 0.0, 0.0]


def test_cartpole_worst_is_below_any_discounted_episode():
    cartpole = get_task("cartpole")
    assert cartpole.worst_fitness(alpha=0.0) == cartpole.worst_fitness(alpha=0.1) == 0.0
    assert cartpole.worst_fitness(alpha=1.0, max_steps=100) == pytest.approx(100 * (1 - 4.8))


class Fixed(Algorithm):
    """A fixed population of linear controllers with the rows of ``BAD`` spoiled."""

    name = "fixed"
    params_schema = {"type": "object"}

    @classmethod
    def individuals(cls, setup: Setup) -> int:
        return P

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> Fixed:
        algo = cls()
        algo.generation, algo.best = 0, (-np.inf, 0)
        algo.weights = rng.normal(0.0, 0.3, (P, setup.n_outputs, setup.n_inputs))
        return algo

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> Fixed:
        algo = cls()
        algo.__dict__.update(state)
        return algo

    def ask(self) -> Spoiled:
        return Spoiled(_Linear(self.weights), BAD)

    def tell(self, fitness: np.ndarray) -> GenerationStats:
        fit = check_fitness(fitness, P)
        i = int(np.argmax(fit))
        self.best = max(self.best, (float(fit[i]), i))
        self.generation += 1
        return GenerationStats(best=float(fit.max()), mean=float(fit.mean()), std=float(fit.std()))

    def state_dict(self) -> dict:
        return dict(self.__dict__)

    def champion(self) -> dict:
        return {"fitness": self.best[0], "nodes": self.weights.shape[1], "connections": self.weights[0].size}

    def champion_controller(self) -> _Linear:
        return _Linear(self.weights[[self.best[1]]])


@pytest.mark.parametrize("task", [_on_its_worker(t) for t in sorted(TRIALS)])
def test_a_trial_with_bad_rows_finishes_and_logs_them(task, tmp_path):
    study, name = TRIALS[task]
    cond = condition(study, name, "smoke")
    assert cond.task == task
    budget = {} if cond.max_steps is None else {"max_steps": min(cond.max_steps, 20)}
    cond = dataclasses.replace(cond, method_class=Fixed, inputs=None, max_generations=2,
                               max_evaluations=None, test_episodes=0, **budget)
    summary = run_trial(cond, 0, tmp_path, log=lambda m: None)
    paths = TrialPaths(tmp_path, 0)
    rows = list(csv.DictReader(paths.log.open()))
    n_bad = len(_failing(task))
    assert len(rows) == 2 and all(int(r[NONFINITE]) == n_bad * cond.episodes for r in rows)
    assert json.loads(paths.champion.read_text())["failures"][NONFINITE] == 2 * n_bad * cond.episodes
    assert summary["generations"] == 2 and np.isfinite(float(rows[-1]["best"]))
