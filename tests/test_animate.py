"""Episode animations: the stored champion on the episode it was scored on, score = recorded fitness."""

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from conftest import GATHERING_WORLD
from PIL import Image, ImageSequence

from replication.animate import (
    FPS,
    MAX_FRAMES,
    TrialNotRun,
    animate,
    champion_episode,
    finished_summary,
    read_animations,
)
from replication.config import condition
from replication.trial import run_trial

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def cartpole_trials(tmp_path_factory) -> Path:
    """Two finished quick-scale CartPole trials of neat_a1 (plain and discounted fitness)."""
    results = tmp_path_factory.mktemp("results")
    for name in ("cartpole_plain", "cartpole_discount"):
        run_trial(condition("neat_a1", name, "quick"), 0, results / name, log=lambda m: None)
    return results


@pytest.mark.parametrize("name", ["cartpole_plain", "cartpole_discount"])
def test_the_episode_scores_the_trials_recorded_fitness(cartpole_trials, name):
    cond = condition("neat_a1", name, "quick")
    summary = finished_summary(cond, 0, cartpole_trials)
    ep = champion_episode(cond, summary, cartpole_trials)
    assert ep.score == summary["fitness"]
    assert len(ep.states) - 1 <= cond.max_steps if cond.max_steps else len(ep.states) - 1 <= 500
    assert 0 <= ep.generation < summary["generations"]


def test_a_genome_that_does_not_give_its_fitness_is_an_error(cartpole_trials):
    cond = condition("neat_a1", "cartpole_plain", "quick")
    summary = json.loads((cartpole_trials / "cartpole_plain" / "seed_0.json").read_text())
    for c in summary["champion"]["genome"]["connections"]:
        c["weight"] = -c["weight"]
    with pytest.raises(ValueError, match="recorded fitness"):
        champion_episode(cond, summary, cartpole_trials)


def test_the_gif_is_small_short_and_the_same_bytes_twice(cartpole_trials, tmp_path):
    cond = condition("neat_a1", "cartpole_discount", "quick")
    a, b = tmp_path / "a.gif", tmp_path / "b.gif"
    meta = animate(cond, 0, cartpole_trials, a)
    animate(cond, 0, cartpole_trials, b)
    assert a.read_bytes() == b.read_bytes()
    assert a.stat().st_size <= 2 * 2**20
    im = Image.open(a)
    assert im.format == "GIF" and 2 <= im.n_frames <= MAX_FRAMES + 1
    seconds = sum(frame.info["duration"] for frame in ImageSequence.Iterator(im)) / 1000
    assert 1 <= seconds <= MAX_FRAMES / FPS + 1
    assert json.loads(a.with_suffix(".json").read_text()) == meta
    assert meta["score"] == meta["fitness"]


def test_an_edited_trial_or_one_of_other_code_is_not_animated(cartpole_trials, tmp_path):
    cond = condition("neat_a1", "cartpole_plain", "quick")
    with pytest.raises(TrialNotRun, match="fingerprint|other code"):
        finished_summary(replace(cond, max_generations=cond.max_generations + 1), 0, cartpole_trials)


def test_show_names_a_trial_that_has_not_run(tmp_path):
    run = subprocess.run([sys.executable, "-m", "replication", "show", "neat_a1", "cartpole_plain",
                          "--seed", "3", "--results", str(tmp_path), "--out", str(tmp_path / "x.gif")],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 2
    assert "neat_a1/cartpole_plain seed 3" in run.stderr and "has not run" in run.stderr
    assert not (tmp_path / "x.gif").exists()


def test_show_writes_the_animation(cartpole_trials, tmp_path):
    out = tmp_path / "show.gif"
    run = subprocess.run([sys.executable, "-m", "replication", "show", "neat_a1", "cartpole_plain",
                          "--seed", "0", "--results", str(cartpole_trials), "--out", str(out)],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert out.is_file() and "score 500.0" in run.stdout


def test_every_listed_animation_names_a_condition_and_seed_of_its_study():
    for folder in sorted((ROOT / "experiments").iterdir()):
        for a in read_animations(folder):
            cond = condition(folder.name, a["condition"], "quick")
            assert a["seed"] in cond.seeds
            assert condition(folder.name, a["condition"], "smoke").runs > a["seed"]


def _champion_of_seed_0(study: str, name: str, scale: str, tmp_path):
    """Run seed 0 of a condition into ``tmp_path``; its condition and champion episode, whose
    score must be the recorded fitness."""
    cond = condition(study, name, scale)
    run_trial(cond, 0, tmp_path / cond.name, log=lambda m: None)
    summary = finished_summary(cond, 0, tmp_path)
    ep = champion_episode(cond, summary, tmp_path)
    assert ep.score == summary["fitness"]
    return cond, ep


def test_a_robot_ball_episode_is_recorded_from_the_tasks_loop_and_scores_the_fitness(tmp_path):
    """cross_study's NEAT on robot-ball (4 balls, 3 snapshots per row): the score is F (the
    mean over its rows) and the recorded row's own return was checked against the loop's."""
    _, ep = _champion_of_seed_0("cross_study", "neat_robot_ball", "quick", tmp_path)
    assert len(ep.states) >= 1 and set(ep.states[0]) == {"x", "y", "phi", "bx", "by"}
    assert len(ep.states[0]["bx"]) == 4


@GATHERING_WORLD
def test_a_gathering_team_is_recorded_from_the_tasks_play_and_scores_the_fitness(tmp_path):
    """neat_sane_gathering at smoke scale (2 generations of 20 steps): the first layout's
    bodies are recorded from the task's own play; the score is the recorded fitness."""
    cond, ep = _champion_of_seed_0("neat_sane_gathering", "neat_env1", "smoke", tmp_path)
    assert 2 <= len(ep.states) <= cond.max_steps + 1
    assert ep.states[0]["rpos"].shape == (4, 2)


def test_an_a1_episode_comes_from_the_tasks_traced_rollout_and_scores_the_fitness(tmp_path):
    """neat_a1's A1 at smoke scale (2 generations of 50 steps): every frame is the bodies'
    positions from the qpos the task's rollout traced; the score is the recorded fitness."""
    cond, ep = _champion_of_seed_0("neat_a1", "a1_conservative", "smoke", tmp_path)
    assert 1 <= len(ep.states) <= cond.max_steps
    assert ep.states[0]["xpos"].shape[1] == 3 and ep.states[0]["xpos"][1, 2] > 0.1  # trunk above ground
