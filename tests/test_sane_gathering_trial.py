"""Exact regression of one short SANE trial on the gathering task (fixed seeds): the world
state after 80 steps of a SANE population, and three generations of ask/evaluate/tell."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
from conftest import GATHERING_WORLD

from replication.algorithms.base import Setup
from replication.algorithms.sane import Sane
from replication.tasks.gathering import task as gathering
from replication.tasks.gathering.env import advance
from replication.tasks.gathering.sensors import observe
from replication.tasks.gathering.world import Worlds

SETUP = Setup({"n_neurons": 80, "n_blueprints": 12, "hidden": 8, "genes": 9}, 11, 2, Path("."))


def test_world_state_after_80_steps_is_unchanged():
    ctrl = Sane.create(SETUP, np.random.default_rng(2015)).ask()
    p = gathering.check_params({"arena_size": 8.0})
    lay = gathering.random_layout(np.random.default_rng(7), gathering.arena_of(p), 4, gathering.counts_of(p))
    ws = Worlds([lay] * 12, gathering.arena_of(p), 30)
    for _ in range(80):
        advance(ws, ctrl(observe(ws)))
    # the compiled engine's values; the pymunk world gave c8bef403646f5f5b and 343.80344944841954
    # (the contacts differ in the 12th digit: tests/test_gathering_fast.py)
    assert hashlib.sha256(np.round(ws.rpos, 9).tobytes()).hexdigest()[:16] == "8198716026c9e42a"
    assert float(ws.rpos.sum()) == 343.8034494489932
    assert int((ws.attached >= 0).sum()) == 2


def test_three_generations_are_unchanged():
    algo = Sane.create(SETUP, np.random.default_rng(2015))
    ev_rng = np.random.default_rng(7)
    steps = []
    for _ in range(3):
        ev = gathering.evaluate(algo.ask(), ev_rng, 1, max_steps=80, environment=1, arena_size=8.0)
        algo.tell(ev.fitness)
        steps.append(ev.steps)
    digest = hashlib.sha256(algo.labels.tobytes() + algo.weights.tobytes() + algo.blueprints.tobytes()).hexdigest()
    assert steps == [960, 960, 960]
    assert digest == "9f496cd772e72f7ae3bd61e07b6efc26b23ec49a466f563c84f3c52853a3f3a9"

# the compiled world: see conftest.GATHERING_WORLD
pytestmark = [GATHERING_WORLD]
