"""Speed of the gathering task: team episodes per second, the cost split, paper-scale core-hours,
and the speed of the production world against the pymunk reference it replaced.

``python -m replication bench neat_sane_gathering``. One population of SANE networks (100
blueprints, as a generation of either method) plays one episode each, all teams stepped
together; the time of each step is split between physics (the compiled engine's step plus the
drive, grip and collection code around it), sensors and networks. ``source_world_*`` plays the same teams on
the same layouts of a world of the source's size (40 m arena, 20 robots, environment 2: the
source's 15 objects) in the production world and in the reference
(``replication/references/gathering``), one after the other in this run, and gives both costs
per world-step and their ratio; ``quick_world_*`` does the same for the conditions' world (8 m,
4 robots, environment 1). The paper-scale estimate multiplies the source-size cost by the
world-steps of the paper's budget (Jang 2015: 6 tests x 20 runs x 250 generations x 100 teams x
5 episodes x 10000 steps = 1.5e11). The same population is then played with 1 and 2 worker
processes (``REPLICATION_WORKERS``, the teams split in blocks).
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from replication.algorithms.base import Setup
from replication.algorithms.sane import Sane
from replication.nets.layered import LayeredPopulation
from replication.references.gathering import ReferenceWorlds
from replication.tasks.gathering import env as gathering_env
from replication.tasks.gathering import task as gathering
from replication.tasks.gathering.world import Worlds
from replication.workers import ENV_VAR

PAPER_WORLD_STEPS = 6 * 20 * 250 * 100 * 5 * 10_000
REPEATS = 3  # alternating plays of the production and the reference world


@contextmanager
def _timed(clock: dict[str, float]) -> Iterator[None]:
    """Wrap the rollout's sensor and step functions with timers (restored afterwards)."""
    observe, advance = gathering_env.observe, gathering_env.advance

    def t_observe(ws):
        t = time.perf_counter()
        out = observe(ws)
        clock["sensors"] += time.perf_counter() - t
        return out

    def t_advance(ws, outputs):
        t = time.perf_counter()
        advance(ws, outputs)
        clock["physics"] += time.perf_counter() - t

    gathering_env.observe, gathering_env.advance = t_observe, t_advance
    try:
        yield
    finally:
        gathering_env.observe, gathering_env.advance = observe, advance


class _TimedNets:
    """A batched controller that adds its own time to the clock."""

    def __init__(self, inner, clock: dict[str, float]) -> None:
        self.inner, self.clock, self.n_individuals = inner, clock, inner.n_individuals

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        self.inner.reset(n_episodes, rng)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        t = time.perf_counter()
        out = self.inner(obs)
        self.clock["networks"] += time.perf_counter() - t
        return out


@contextmanager
def _workers(n: int) -> Iterator[None]:
    """``REPLICATION_WORKERS`` set to ``n`` for the block (the previous value restored)."""
    old = os.environ.get(ENV_VAR)
    os.environ[ENV_VAR] = str(n)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(ENV_VAR)
        else:
            os.environ[ENV_VAR] = old


def _population(n_teams: int) -> LayeredPopulation:
    """The first ``n_teams`` networks of a Table 4 SANE population (100 blueprints)."""
    setup = Setup({}, gathering.N_OBS, gathering.N_OUT, Path("."))
    full = Sane.create(setup, np.random.default_rng(0)).ask()
    return LayeredPopulation(full.w_in[:n_teams], full.w_out[:n_teams])


def episodes_per_s(n_teams: int, max_steps: int, workers: int, **task_params) -> float:
    """Team-episodes per second of one evaluation with ``workers`` processes."""
    nets = _population(n_teams)
    with _workers(workers):
        t0 = time.perf_counter()
        gathering.evaluate(nets, np.random.default_rng(1), 1, max_steps=max_steps, **task_params)
    return n_teams / (time.perf_counter() - t0)


def measure(n_teams: int, max_steps: int, **task_params) -> dict[str, float]:
    """One generation-like evaluation; seconds per part and world-steps."""
    nets = _population(n_teams)
    clock = {"sensors": 0.0, "physics": 0.0, "networks": 0.0}
    t0 = time.perf_counter()
    with _timed(clock), _workers(1):  # the split is timed in this process
        ev = gathering.evaluate(_TimedNets(nets, clock), np.random.default_rng(1), 1,
                                max_steps=max_steps, **task_params)
    clock["total"] = time.perf_counter() - t0
    clock["world_steps"] = float(ev.steps)
    return clock


def world_vs_reference(n_teams: int, max_steps: int, **task_params) -> dict[str, float]:
    """Microseconds per world-step of the production world and of the reference on the same
    teams and layouts (one layout, every team on it): each played ``REPEATS`` times, the two
    alternating, the fastest time of each kept (the machine is shared: the minimum is the
    least disturbed measurement)."""
    p = gathering.check_params(task_params)
    arena = gathering.arena_of(p)
    layout = gathering.random_layout(np.random.default_rng(1), arena, int(p["n_robots"]), gathering.counts_of(p))
    nets = _population(n_teams)
    nets.reset(int(p["n_robots"]), np.random.default_rng(1))
    out = {"fast": np.inf, "reference": np.inf}
    gathering.play_block(nets, [layout], arena, int(p["wait_steps"]), 2)  # compile / load numba
    for _ in range(REPEATS):
        for name, worlds in (("fast", Worlds), ("reference", ReferenceWorlds)):
            t0 = time.perf_counter()
            res = gathering.play_block(nets, [layout], arena, int(p["wait_steps"]), max_steps, worlds)
            out[name] = min(out[name], 1e6 * (time.perf_counter() - t0) / int(res["steps"]))
    return out


def rates(quick: bool = False) -> dict[str, float]:
    """The rate of the study's work unit (``experiments/<study>/units.csv``): world-steps per core-second of the
    first generation of a paper-scale ``neat_env1`` trial (100 teams x 5 episodes of up to
    10 000 steps: 5e6 world-steps, about two minutes), so a generation's fixed costs weigh as
    they do at the paper scale."""
    from replication.costs import trial_rate

    return {"world_steps_per_s": trial_rate("neat_sane_gathering", "neat_env1", 1, scale="paper")["steps_per_s"]}


def run(quick: bool = False) -> dict[str, float]:
    """Measure the figures (``quick``: fewer teams and steps); ``run_benchmark`` prints them."""
    teams, steps = (20, 50) if quick else (100, 150)
    out: dict[str, float] = {}
    measure(2, 2, environment=1)  # load the compiled sensors before anything is timed
    for env in (1, 3):
        m = measure(teams, steps, environment=env)
        out[f"env{env}_team_episodes_per_s"] = teams / m["total"]
        out[f"env{env}_us_per_world_step"] = 1e6 * m["total"] / m["world_steps"]
        for part in ("physics", "sensors", "networks"):
            out[f"env{env}_share_{part}"] = m[part] / m["total"]
    out["team_episodes_per_s"] = out["env1_team_episodes_per_s"]
    out["quick_episode_steps"] = float(steps)
    source = {"environment": 2, "n_robots": 20, "arena_size": 40.0}
    p = measure(20 if quick else 100, 20 if quick else 40, **source)
    per_step = p["total"] / p["world_steps"]
    for part in ("physics", "sensors", "networks"):
        out[f"source_world_share_{part}"] = p[part] / p["total"]
    out["paper_world_us_per_step"] = 1e6 * per_step
    out["paper_scale_core_hours"] = PAPER_WORLD_STEPS * per_step / 3600.0
    for name, teams, n_steps, params in (("source", 8 if quick else 100, 20 if quick else 30, source),
                                         ("quick", 20 if quick else 100, 30 if quick else 100,
                                          {"environment": 1, "n_robots": 4, "arena_size": 8.0})):
        cmp = world_vs_reference(teams, n_steps, **params)
        out[f"{name}_world_us_per_step"] = cmp["fast"]
        out[f"{name}_reference_us_per_step" if name == "quick" else "reference_us_per_step"] = cmp["reference"]
        out[f"{name}_world_speedup"] = cmp["reference"] / cmp["fast"]
    rate = {w: episodes_per_s(teams, steps, w, environment=1) for w in (1, 2)}
    for w, r in rate.items():
        out[f"env1_team_episodes_per_s_{w}_workers"] = r
    out["speedup_2_workers"] = rate[2] / rate[1]
    out.update(rates(quick))
    return out
