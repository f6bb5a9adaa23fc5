"""Lockstep trials: each seed's files are byte-identical to the trial run alone (an early
solver, a resumed trial, a SIGKILLed chunk), and the stacked evaluation is exact per population."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT

from replication.algorithms.neat.algorithm import NeatPopulation, load_config
from replication.config import condition
from replication.lockstep import lockstep_capable, run_trials, run_trials_lockstep
from replication.nets.concat import concat_controllers
from replication.nets.neat_compile import compile_population
from replication.tasks.classic_control import cartpole
from replication.trial import KILL_ENV, TrialPaths, run_trial

OUTPUTS = ("log", "champion", "genome")
SEEDS = [0, 1, 2, 3]


class _Kill(Exception):
    pass


def _bytes(out: Path, seed: int) -> dict[str, bytes]:
    p = TrialPaths(out, seed)
    return {k: getattr(p, k).read_bytes() for k in OUTPUTS}


@pytest.fixture(scope="module")
def alone(tmp_path_factory) -> Path:
    """The smoke cartpole_discount trials of SEEDS, each run alone."""
    out = tmp_path_factory.mktemp("alone")
    cond = condition("neat_a1", "cartpole_discount", "smoke")
    for seed in SEEDS:
        run_trial(cond, seed, out, log=lambda m: None)
    return out


def test_lockstep_trials_match_trials_alone_including_a_resumed_one(alone, tmp_path):
    cond = condition("neat_a1", "cartpole_discount", "smoke")
    gens = [json.loads(TrialPaths(alone, s).champion.read_text())["generations"] for s in SEEDS]
    assert len(set(gens)) > 1 and max(gens) < cond.max_generations, "some trial must solve early"
    seen = []

    def die_after_three(msg: str) -> None:  # seed 1 is left with a checkpoint at generation 3
        seen.append(msg)
        if len(seen) == 3:
            raise _Kill

    with pytest.raises(_Kill):
        run_trial(cond, 1, tmp_path, log=die_after_three)
    msgs: list[str] = []
    summaries = run_trials_lockstep(cond, SEEDS, tmp_path, log=msgs.append)
    assert any(m.endswith("seed 1] resuming at generation 3") for m in msgs)
    assert [s["seed"] for s in summaries] == SEEDS
    for seed in SEEDS:
        assert _bytes(tmp_path, seed) == _bytes(alone, seed), f"seed {seed}"
        assert not TrialPaths(tmp_path, seed).checkpoint.exists()
    assert run_trials_lockstep(cond, SEEDS, tmp_path, log=msgs.append) == summaries  # reused


def test_sigkilled_chunk_resumes_to_the_bytes_of_trials_alone(alone, tmp_path):
    cmd = [sys.executable, "-m", "replication", "chunk", "neat_a1", "cartpole_discount",
           "--scale", "smoke", "--chunk", "0", "--out", str(tmp_path)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    killed = subprocess.run(cmd, env={**env, KILL_ENV: "5"}, capture_output=True, text=True)
    assert killed.returncode == -9, killed.stderr[-2000:]
    assert not (tmp_path / "chunk_0.json").exists()
    assert all(TrialPaths(tmp_path, s).checkpoint.exists() for s in SEEDS)
    assert not list(tmp_path.glob(".*.tmp")), "no half-written file may survive"
    resumed = subprocess.run(cmd, env=env, capture_output=True, text=True)
    assert resumed.returncode == 0 and "resuming at generation" in resumed.stderr
    for seed in SEEDS:
        assert _bytes(tmp_path, seed) == _bytes(alone, seed), f"seed {seed}"
    chunk = json.loads((tmp_path / "chunk_0.json").read_text())
    assert [s["seed"] for s in chunk] == SEEDS


def test_stacked_evaluation_is_exact_per_population(cartpole_ini, monkeypatch):
    """Populations of different shapes (slots, depths), several episodes, the discount term and
    the compaction of finished rows: each gets the bits ``evaluate`` gives it alone."""
    config = load_config(cartpole_ini)
    rng = np.random.default_rng(0)
    algos = [NeatPopulation(config, seed) for seed in range(3)]
    for gens, algo in zip((0, 3, 6), algos):  # mutation grows hidden nodes whatever the fitness
        for _ in range(gens):
            algo.tell(rng.uniform(0, 100, len(algo.ask())))
    pops = [compile_population(a.ask(), config.genome_config) for a in algos]
    assert len({p.bias.shape[1] for p in pops}) > 1
    stacked = concat_controllers(pops)
    taken = []
    take = type(stacked).take
    monkeypatch.setattr(type(stacked), "take", lambda self, rows: taken.append(1) or take(self, rows))
    evs = cartpole.evaluate_many(stacked, [p.n_individuals for p in pops],
                                 [np.random.default_rng(10 + i) for i in range(3)],
                                 n_episodes=2, alpha=0.1)
    for i, (pop, ev) in enumerate(zip(pops, evs)):
        ref = cartpole.evaluate(pop, np.random.default_rng(10 + i), n_episodes=2, alpha=0.1)
        assert ev.steps == ref.steps
        for a, b in [(ev.fitness, ref.fitness), (ev.returns, ref.returns),
                     *((ev.terms[k], ref.terms[k]) for k in ref.terms)]:
            assert a.tobytes() == b.tobytes()
    assert taken, "the finished rows should have been dropped at least once"


def test_only_row_separable_conditions_run_in_lockstep():
    assert lockstep_capable(condition("neat_a1", "cartpole_plain", "smoke"))
    assert not lockstep_capable(condition("neat_a1", "a1_radical", "smoke"))
    esn = condition("neat_esn_scaling", "plain_4_unc", "smoke")
    assert esn.inputs and not lockstep_capable(esn)
    assert concat_controllers([object(), object()]) is None  # unknown types: one at a time


def test_lockstep_of_unstackable_controllers_matches_alone(tmp_path):
    """CMA-ES's fixed networks are not stacked: the lockstep evaluates them one at a time."""
    cond = condition("neat_a1", "cartpole_cmaes", "smoke")
    a = [run_trial(cond, s, tmp_path / "a", log=lambda m: None) for s in (0, 1)]
    b = run_trials(cond, [0, 1], tmp_path / "b", log=lambda m: None)
    assert a == b
    for s in (0, 1):
        for key in ("log", "champion"):
            assert (getattr(TrialPaths(tmp_path / "a", s), key).read_bytes()
                    == getattr(TrialPaths(tmp_path / "b", s), key).read_bytes())

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("lockstep")]
