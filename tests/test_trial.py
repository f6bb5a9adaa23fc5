"""Trials: same seed same bytes, a killed trial resumes to the same bytes, 1 core = 2 cores."""

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT

from replication.config import condition
from replication.trial import CHECKPOINT_ENV, TrialPaths, checkpoint_seconds, run_trial, seed_sequence, stream

OUTPUTS = ("log", "champion", "genome")


def _bytes(out: Path, seed: int) -> dict[str, bytes]:
    p = TrialPaths(out, seed)
    return {k: getattr(p, k).read_bytes() for k in OUTPUTS}


class _Kill(Exception):
    pass


def test_same_seed_same_bytes_and_streams_differ(tmp_path):
    cond = condition("neat_a1", "cartpole_discount", "smoke")
    run_trial(cond, 2, tmp_path / "a", log=lambda m: None)
    run_trial(cond, 2, tmp_path / "b", log=lambda m: None)
    assert _bytes(tmp_path / "a", 2) == _bytes(tmp_path / "b", 2)
    assert not TrialPaths(tmp_path / "a", 2).checkpoint.exists()
    root = seed_sequence("neat_a1", "cartpole_discount", 2)
    assert stream(root, 2, 0).random() != stream(root, 2, 1).random()
    assert seed_sequence("neat_a1", "x", 2).entropy != seed_sequence("neat_a1", "y", 2).entropy
    with pytest.raises(ValueError, match="non-negative"):
        seed_sequence("neat_a1", "x", -1)


def test_interrupted_trial_resumes_to_identical_bytes(tmp_path):
    cond = condition("neat_a1", "cartpole_discount", "smoke")
    run_trial(cond, 1, tmp_path / "clean", log=lambda m: None)
    n_gens = len(_bytes(tmp_path / "clean", 1)["log"].splitlines()) - 1
    assert n_gens >= 4, "the trial should be long enough to interrupt"
    seen = []

    def die_after_three(msg: str) -> None:  # runs right after the checkpoint is written
        seen.append(msg)
        if len(seen) == 3:
            raise _Kill

    with pytest.raises(_Kill):
        run_trial(cond, 1, tmp_path / "killed", log=die_after_three)
    assert TrialPaths(tmp_path / "killed", 1).checkpoint.exists()
    assert not TrialPaths(tmp_path / "killed", 1).champion.exists()
    msgs = []
    run_trial(cond, 1, tmp_path / "killed", log=msgs.append)
    assert msgs[0].endswith("resuming at generation 3")
    assert _bytes(tmp_path / "killed", 1) == _bytes(tmp_path / "clean", 1)


def test_checkpoints_every_interval_and_a_kill_between_them_redoes_to_the_same_bytes(
        tmp_path, monkeypatch):
    """With the default interval a trial of a few seconds writes no checkpoint before it ends:
    killed mid-run it starts afresh, and ends with the bytes of a trial never killed."""
    cond = condition("neat_a1", "cartpole_discount", "smoke")
    run_trial(cond, 1, tmp_path / "clean", log=lambda m: None)
    monkeypatch.setenv(CHECKPOINT_ENV, "3600")
    assert checkpoint_seconds() == 3600.0
    seen = []

    def die_after_three(msg: str) -> None:
        seen.append(msg)
        if len(seen) == 3:
            raise _Kill

    with pytest.raises(_Kill):
        run_trial(cond, 1, tmp_path / "killed", log=die_after_three)
    assert not TrialPaths(tmp_path / "killed", 1).checkpoint.exists()
    msgs = []
    run_trial(cond, 1, tmp_path / "killed", log=msgs.append)
    assert not any("resuming" in m for m in msgs)
    assert _bytes(tmp_path / "killed", 1) == _bytes(tmp_path / "clean", 1)
    for bad in ("-1", "soon", "nan"):
        monkeypatch.setenv(CHECKPOINT_ENV, bad)
        with pytest.raises(ValueError, match=CHECKPOINT_ENV):
            checkpoint_seconds()


def test_sigkilled_subprocess_resumes_to_identical_bytes(tmp_path):
    """A real process killed with SIGKILL mid-trial (A1, where new nodes appear) resumes exactly."""
    cmd = [sys.executable, "-m", "replication", "trial", "neat_a1", "a1_radical", "--seed", "0",
           "--scale", "smoke"]
    subprocess.run(cmd + ["--out", str(tmp_path / "clean")], check=True, capture_output=True)
    killed = tmp_path / "killed"
    paths = TrialPaths(killed, 0)
    proc = subprocess.Popen(cmd + ["--out", str(killed)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not paths.checkpoint.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert paths.checkpoint.exists() and not paths.champion.exists(), "kill came too late"
    assert not list(killed.glob(".*.tmp")), "no half-written file may survive"
    subprocess.run(cmd + ["--out", str(killed)], check=True, capture_output=True)
    assert _bytes(killed, 0) == _bytes(tmp_path / "clean", 0)


@pytest.mark.exhaustive
def test_one_core_and_two_cores_give_the_same_bytes(tmp_path):
    targets = [f"results/neat_a1/smoke/{c}/chunk_0.json" for c in ("cartpole_plain", "cartpole_discount")]
    digests = []
    for cores in (1, 2):
        work = tmp_path / f"cores{cores}"
        work.mkdir()
        subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory",
                        str(work), "--cores", str(cores), *targets, "--config", "scale=smoke"],
                       check=True, capture_output=True)
        files = sorted(p for p in (work / "results").rglob("*") if p.is_file()
                       and ".snakemake" not in p.parts and "timing" not in p.name and p.suffix != ".log")
        digests.append({str(p.relative_to(work)): hashlib.sha256(p.read_bytes()).hexdigest() for p in files})
    assert len(digests[0]) >= 10 and digests[0] == digests[1]
