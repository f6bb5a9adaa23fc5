"""Teams over processes: the gathering evaluator gives the same bytes with 1 and 2 workers
(``REPLICATION_WORKERS``), for SANE's and NEAT's controllers and for an unsliceable one, and a
whole short trial writes the same files."""

from __future__ import annotations

import dataclasses
import json
import multiprocessing
import os
from pathlib import Path

import numpy as np
import pytest
from conftest import EXPERIMENTS, GATHERING_WORLD

from replication.algorithms.base import Setup
from replication.algorithms.neat.algorithm import Neat
from replication.algorithms.sane import Sane
from replication.config import condition
from replication.nets.layered import LayeredPopulation
from replication.tasks.base import LinearController
from replication.tasks.gathering import task as gathering
from replication.trial import TrialPaths, run_trial
from replication.workers import PaddedSlice, blocks, map_blocks, take_individuals, workers_from_env

STUDY = EXPERIMENTS / "neat_sane_gathering"
TASK = {"environment": 1, "arena_size": 8.0, "n_robots": 4}


def _sane(n: int) -> LayeredPopulation:
    """The first ``n`` (<= 12) networks of a small SANE population (odd sizes give uneven blocks)."""
    setup = Setup({"n_neurons": 80, "n_blueprints": 12, "hidden": 8, "genes": 9}, 11, 2, Path("."))
    full = Sane.create(setup, np.random.default_rng(2015)).ask()
    return LayeredPopulation(full.w_in[:n], full.w_out[:n])


def _neat():
    setup = Setup({"ini": "neat-gathering.ini"}, 11, 2, STUDY)
    return Neat.create(setup, np.random.default_rng(3)).ask()


def _linear(n: int) -> LinearController:
    """Random linear controllers; with n = 8, individuals 0 and 5 bring a box home (seen once)."""
    return LinearController(np.random.default_rng(2).normal(0, 2, (n, 2, 11)),
                            np.random.default_rng(52).normal(0, 1, (n, 2)))


def _evaluate(monkeypatch, workers: int, controller, n_episodes: int = 2, max_steps: int = 120):
    monkeypatch.setenv("REPLICATION_WORKERS", str(workers))
    return gathering.evaluate(controller, np.random.default_rng(11), n_episodes, max_steps=max_steps, **TASK)


@pytest.mark.exhaustive
@pytest.mark.parametrize("make", [lambda: _sane(7), _neat, lambda: _linear(8)], ids=["sane", "neat", "linear"])
def test_evaluate_is_byte_identical_for_1_and_2_workers(monkeypatch, make):
    one, two = _evaluate(monkeypatch, 1, make()), _evaluate(monkeypatch, 2, make())
    assert one.steps == two.steps
    assert one.fitness.tobytes() == two.fitness.tobytes()
    assert one.returns.tobytes() == two.returns.tobytes()
    assert sorted(one.terms) == sorted(two.terms)
    for k in one.terms:
        assert one.terms[k].tobytes() == two.terms[k].tobytes(), k


def test_the_comparison_sees_something_happen(monkeypatch):
    """The identity above is not vacuous: both workers' blocks bring boxes home."""
    ev = _evaluate(monkeypatch, 2, _linear(8))
    assert ev.returns[:4].max() > 0 and ev.returns[4:].max() > 0, ev.returns
    assert ev.terms["resources_home"].sum() > 0 and ev.steps == 8 * 2 * 120


@pytest.mark.exhaustive
def test_short_trial_writes_the_same_files_with_1_and_2_workers(monkeypatch, tmp_path):
    # smoke's 20-step episodes score nothing; at 150 steps seed 1 brings a box home (seen once)
    cond = dataclasses.replace(condition("neat_sane_gathering", "neat_env1", "smoke"), max_steps=150)
    digests = {}
    for workers in (1, 2):
        monkeypatch.setenv("REPLICATION_WORKERS", str(workers))
        out = tmp_path / f"w{workers}"
        run_trial(cond, 1, out, log=lambda m: None)
        paths = TrialPaths(out, 1)
        digests[workers] = {k: getattr(paths, k).read_bytes() for k in ("log", "champion", "genome")}
    assert digests[1] == digests[2]
    assert json.loads(digests[1]["champion"])["fitness"] > 0  # something was brought home


def test_blocks_are_contiguous_and_cover_everyone():
    assert blocks(7, 2) == [(0, 4), (4, 7)]
    assert blocks(3, 8) == [(0, 1), (1, 2), (2, 3)]
    assert blocks(5, 1) == [(0, 5)]


def test_take_individuals_slices_dataclass_controllers_and_pads_others():
    sane = _sane(6)
    part = take_individuals(sane, 2, 5)
    assert part.n_individuals == 3 and np.array_equal(part.w_in, sane.w_in[2:5])
    assert take_individuals(sane, 0, 6) is sane
    neat = _neat()
    assert type(take_individuals(neat, 0, 10)) is type(neat)
    lin = take_individuals(_linear(4), 1, 3)
    assert isinstance(lin, PaddedSlice) and lin.n_individuals == 2
    obs = np.random.default_rng(0).uniform(0, 1, (2, 3, 11))
    assert np.array_equal(lin(obs), _linear(4)(np.concatenate([np.zeros((1, 3, 11)), obs, np.zeros((1, 3, 11))]))[1:3])


@pytest.mark.parametrize("raw", ["0", "-1", "two", "1.5"])
def test_bad_worker_count_fails_loudly(monkeypatch, raw):
    monkeypatch.setenv("REPLICATION_WORKERS", raw)
    with pytest.raises(ValueError, match="REPLICATION_WORKERS"):
        workers_from_env()


def test_worker_count_defaults_to_one(monkeypatch):
    monkeypatch.delenv("REPLICATION_WORKERS", raising=False)
    assert workers_from_env() == 1


def _square_or_fail(x: int) -> int:
    if x == 3:
        raise ValueError("three is bad")
    if x == 4:
        os._exit(7)  # a worker that dies without a word
    return x * x


def test_map_blocks_returns_in_order_and_leaves_no_process():
    assert map_blocks(_square_or_fail, [(1,), (2,), (5,)]) == [1, 4, 25]
    assert multiprocessing.active_children() == []


@pytest.mark.parametrize("bad,message", [(3, "failed: ValueError: three is bad"), (4, "died")])
def test_a_failing_worker_raises_in_the_parent(bad, message):
    with pytest.raises(RuntimeError, match=message):
        map_blocks(_square_or_fail, [(1,), (bad,)])
    assert multiprocessing.active_children() == []

# the compiled world: see conftest.GATHERING_WORLD
pytestmark = [GATHERING_WORLD]
