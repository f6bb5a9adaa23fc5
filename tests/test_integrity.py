"""Nothing silently wrong: damaged results are rerun or refused by name, a failed analysis or
report leaves the previous one whole, a bad checkpoint restarts the trial, publish refuses an
incomplete report, outputs follow the umask."""

import json
import os
import pickle
import shutil
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import ROOT

from replication import workflow
from replication.analysis.compare import publish
from replication.analysis.files import manifest, read_csv, verify_manifest
from replication.analysis.report import write_report
from replication.atomic import atomic_write
from replication.cli import main
from replication.config import condition
from replication.integrity import IntegrityError, read_json, sha256_file
from replication.studies import STUDIES, registry
from replication.trial import TrialPaths, run_trial

COND = ("neat_a1", "cartpole_discount", "smoke")
SEED = 1
OUTPUTS = ("log", "champion", "genome")


class _Kill(Exception):
    pass


def _bytes(out: Path) -> dict[str, bytes]:
    p = TrialPaths(out, SEED)
    return {k: getattr(p, k).read_bytes() for k in OUTPUTS}


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> Path:
    """A finished trial, never disturbed."""
    out = tmp_path_factory.mktemp("clean")
    run_trial(condition(*COND), SEED, out, log=lambda m: None)
    return out


def _copy(clean: Path, tmp_path: Path) -> Path:
    out = tmp_path / "trial"
    shutil.copytree(clean, out)
    return out


def _truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) * 3 // 4])


def _edit_summary(path: Path) -> None:
    summary = json.loads(path.read_text())
    summary["fitness"] += 1.0
    path.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")


DAMAGE = {
    "log truncated": ("seed_1.csv", _truncate),
    "artifact edited": ("seed_1.genome.pkl", lambda p: p.write_bytes(p.read_bytes()[:-1] + b"\0")),
    "artifact missing": ("seed_1.genome.pkl", Path.unlink),
    "summary truncated": ("seed_1.json", _truncate),
    "summary edited": ("seed_1.json", _edit_summary),
}


def test_summary_records_the_digests_of_the_deterministic_files(clean):
    summary = json.loads(TrialPaths(clean, SEED).champion.read_text())
    assert summary["files"] == {n: sha256_file(clean / n) for n in ("seed_1.csv", "seed_1.genome.pkl")}
    assert len(summary["digest"]) == 64


@pytest.mark.parametrize("case", DAMAGE)
def test_a_damaged_trial_is_rerun_by_name_to_the_same_bytes(clean, tmp_path, case):
    out = _copy(clean, tmp_path)
    name, damage = DAMAGE[case]
    damage(out / name)
    msgs = []
    run_trial(condition(*COND), SEED, out, log=msgs.append)
    assert name in msgs[0] and msgs[0].endswith("rerunning"), msgs[0]
    assert len(msgs) > 1  # generations were run again
    assert _bytes(out) == _bytes(clean)


def test_an_intact_trial_is_reused(clean, tmp_path):
    out = _copy(clean, tmp_path)
    msgs = []
    run_trial(condition(*COND), SEED, out, log=msgs.append)
    assert msgs == [] and _bytes(out) == _bytes(clean)


def _chunk(out: Path) -> Path:
    path = out / "chunk_0.json"
    path.write_text(json.dumps([json.loads(TrialPaths(out, SEED).champion.read_text())]))
    return path


@pytest.mark.parametrize("case", ["log truncated", "artifact edited", "artifact missing"])
def test_the_analysis_refuses_a_damaged_trial_file_by_name(clean, tmp_path, case):
    out = _copy(clean, tmp_path)
    chunk = _chunk(out)
    assert workflow.load_chunk(chunk)[0]["seed"] == SEED
    name, damage = DAMAGE[case]
    damage(out / name)
    with pytest.raises(IntegrityError, match=f"^{chunk}: seed 1: .*{name}"):
        workflow.load_chunk(chunk)


def test_load_condition_names_the_command_that_reruns_a_damaged_job(clean, tmp_path):
    out = tmp_path / COND[1]
    shutil.copytree(clean, out)
    chunk = _chunk(out)
    fingerprint = condition(*COND).fingerprint
    cond = SimpleNamespace(name=COND[1], chunks=[[SEED]], study="neat_a1", scale="smoke",
                           fingerprint=fingerprint)
    trials, logs = workflow.load_condition(tmp_path, cond)
    assert list(trials.seed) == [SEED] and len(logs) == trials.generations[0]
    other = SimpleNamespace(name=COND[1], chunks=[[0, 1]], study="neat_a1", scale="smoke",
                            fingerprint=fingerprint)
    with pytest.raises(IntegrityError, match=rf"holds seeds \[1\], job 0 of {COND[1]} has seeds \[0, 1\]"):
        workflow.load_condition(tmp_path, other)
    # the chunk of another condition (copied over): found by its content, the file named
    (tmp_path / "cartpole_plain").mkdir()
    shutil.copytree(out, tmp_path / "cartpole_plain", dirs_exist_ok=True)
    copied = SimpleNamespace(name="cartpole_plain", chunks=[[SEED]], study="neat_a1", scale="smoke",
                             fingerprint=fingerprint)
    with pytest.raises(IntegrityError, match=r"cartpole_plain/chunk_0.json: seed 1: condition is "
                                             r"'cartpole_discount', not 'cartpole_plain'"):
        workflow.load_condition(tmp_path, copied)
    _truncate(out / "seed_1.csv")
    hint = f"snakemake neat_a1 --forcerun {chunk} --config scale=smoke"
    with pytest.raises(IntegrityError, match=f"seed_1.csv does not match.*{hint}$"):
        workflow.load_condition(tmp_path, cond)


def test_the_analysis_refuses_an_edited_summary_in_a_chunk(clean, tmp_path):
    out = _copy(clean, tmp_path)
    chunk = _chunk(out)
    data = json.loads(chunk.read_text())
    data[0]["generations"] += 1
    chunk.write_text(json.dumps(data))
    with pytest.raises(IntegrityError, match="does not match its own digest"):
        workflow.load_chunk(chunk)


def test_a_truncated_chunk_is_one_error_line_naming_it(tmp_path, capsys):
    results = tmp_path / "results"
    chunk = results / "cartpole_plain" / "chunk_0.json"
    chunk.parent.mkdir(parents=True)
    chunk.write_text('[\n {\n  "seed": 0,\n')
    paper = tmp_path / "paper"
    assert main(["analyse", "neat_a1", "--scale", "smoke", "--results", str(results),
                 "--paper", str(paper)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {chunk}: not valid JSON") and err.count("\n") == 1
    assert not paper.exists()


def test_decode_errors_name_the_file(tmp_path):
    bad = tmp_path / "x.json"
    bad.write_text('{"a": ')
    with pytest.raises(IntegrityError, match=f"^{bad}: not valid JSON"):
        read_json(bad)
    bad.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(IntegrityError, match=f"^{bad}: not valid JSON"):
        read_json(bad)
    empty = tmp_path / "x.csv"
    empty.write_text("")
    with pytest.raises(IntegrityError, match=f"^{empty}: not a readable CSV"):
        read_csv(empty)
    empty.write_text('a,b\n1,"2\n')
    with pytest.raises(IntegrityError, match=f"^{empty}: not a readable CSV"):
        read_csv(empty)


def test_a_manifest_vouches_for_the_files_it_lists(tmp_path):
    files = [tmp_path / f"seed_{s}.test_scores.csv" for s in (0, 1)]
    for f in files:
        f.write_text("a,b\n1,2\n3,4\n")
    done = tmp_path / "test_scores.done"
    done.write_text(manifest(files, tmp_path))
    assert done.read_text().splitlines()[0].endswith("  seed_0.test_scores.csv")
    assert verify_manifest(done) == files
    _truncate(files[1])
    with pytest.raises(IntegrityError, match=f"{files[1]} does not match its sha256 in {done}"):
        verify_manifest(done)
    files[1].unlink()
    with pytest.raises(IntegrityError, match=f"{files[1]} .*is missing"):
        verify_manifest(done)
    done.write_text(f"{files[0]}\n")  # the old format: paths only
    with pytest.raises(IntegrityError, match="is not '<sha256>  <file>'"):
        verify_manifest(done)


# -- checkpoints -------------------------------------------------------------------------------


def _real_checkpoint(tmp_path: Path) -> Path:
    """A trial stopped after its third generation's checkpoint."""
    out = tmp_path / "killed"
    seen = []

    def die_after_three(msg: str) -> None:
        seen.append(msg)
        if len(seen) == 3:
            raise _Kill

    with pytest.raises(_Kill):
        run_trial(condition(*COND), SEED, out, log=die_after_three)
    assert TrialPaths(out, SEED).checkpoint.is_file()
    return out


BAD_CHECKPOINTS = {
    "random bytes": lambda p: p.write_bytes(np.random.default_rng(7).bytes(4096)),
    "truncated": _truncate,
    "a pickle of something else": lambda p: p.write_bytes(pickle.dumps(["not", "a", "checkpoint"])),
    "a dict without the keys": lambda p: p.write_bytes(pickle.dumps({"version": 2})),
    "a class that does not exist": lambda p: p.write_bytes(b"creplication.trial\nNoSuchClass\n."),
}


@pytest.mark.parametrize("case", BAD_CHECKPOINTS)
def test_a_bad_checkpoint_warns_by_name_and_the_trial_starts_afresh(clean, tmp_path, case):
    out = _real_checkpoint(tmp_path)
    path = TrialPaths(out, SEED).checkpoint
    BAD_CHECKPOINTS[case](path)
    msgs = []
    run_trial(condition(*COND), SEED, out, log=msgs.append)
    assert f"warning: {path}" in msgs[0] and msgs[0].endswith("starting afresh"), msgs[0]
    assert " gen 0 " in msgs[1]
    assert _bytes(out) == _bytes(clean) and not path.exists()


# -- all or nothing: analysis, report, publish -------------------------------------------------


class _FakeAnalysis:
    """A study analysis that writes part of its outputs, then fails (or not)."""

    def __init__(self, fail: bool) -> None:
        self.fail = fail

    def analyse(self, results, scale, paper, results_dir) -> None:
        out = Path(paper) / "neat_a1"
        atomic_write(out / "figures" / "new.png", b"new")
        atomic_write(out / "claims.csv", "claim_id\nnew\n")
        if self.fail:
            raise ValueError("the analysis failed half-way")
        atomic_write(out / "claims.md", "new\n")


class _FakeStudy:
    def __init__(self, fail: bool) -> None:
        self.analysis = _FakeAnalysis(fail)

    def part(self, name: str):
        return self.analysis


def _previous_study_folder(paper: Path) -> dict[str, bytes]:
    for rel, data in {"claims.csv": b"claim_id\nold\n", "claims.md": b"old\n",
                      "notes.md": b"old notes\n", "figures/old.png": b"old",
                      "tables/t.csv": b"a\n1\n"}.items():
        atomic_write(paper / "neat_a1" / rel, data)
    return _tree(paper)


def _tree(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("fail", [True, False])
def test_the_analysis_replaces_the_study_folder_all_or_nothing(tmp_path, monkeypatch, fail):
    paper = tmp_path / "paper"
    before = _previous_study_folder(paper)
    monkeypatch.setattr(workflow, "load_study_results", lambda study, scale, results: {})
    monkeypatch.setattr(workflow, "check_analysis_inputs", lambda study, scale, results: None)
    monkeypatch.setattr(workflow, "get_study", lambda study: _FakeStudy(fail))
    if fail:
        with pytest.raises(ValueError, match="half-way"):
            workflow.analyse("neat_a1", "smoke", tmp_path / "results", paper)
        assert _tree(paper) == before  # the previous folder whole, nothing staged left over
    else:
        workflow.analyse("neat_a1", "smoke", tmp_path / "results", paper)
        tree = _tree(paper)
        # every study's per-run table (replication.workflow.trials_table; no trials here)
        trials = tree.pop("neat_a1/tables/trials.csv")
        assert trials.decode().splitlines() == [",".join(["condition", "seed", *workflow.TRIALS_COLUMNS])]
        assert tree.pop("neat_a1/tables/trials.md").startswith(b"| condition | seed |")
        assert tree == {"neat_a1/claims.csv": b"claim_id\nnew\n", "neat_a1/claims.md": b"new\n",
                        "neat_a1/figures/new.png": b"new"}
    assert sorted(p.name for p in paper.iterdir()) == ["neat_a1"]


def _report(tmp_path: Path, name: str = "paper") -> Path:
    folder = tmp_path / name
    shutil.copytree(ROOT / "paper", folder, ignore=shutil.ignore_patterns(".snakemake_timestamp"))
    return folder


def test_a_failed_report_leaves_the_previous_one_whole(tmp_path):
    paper = _report(tmp_path)
    (paper / "neat_sane_gathering" / "claims.csv").unlink()
    before = {n: (paper / n).read_bytes() for n in ("replication.md", "PROVENANCE.json")}
    with pytest.raises(FileNotFoundError, match="neat_sane_gathering/claims.csv"):
        write_report(list(STUDIES), "quick", paper, tmp_path / "results")
    assert {n: (paper / n).read_bytes() for n in before} == before


def _set_provenance(folder: Path, **changes) -> None:
    path = folder / "PROVENANCE.json"
    atomic_write(path, json.dumps({**json.loads(path.read_text()), **changes}, indent=1) + "\n")


REFUSALS = {
    "smoke scale": (lambda f: _set_provenance(f, scale="smoke"), "scale 'smoke'"),
    "one study": (lambda f: _set_provenance(f, studies=["neat_a1"]), "studies ['neat_a1']"),
    "a claims file missing": (lambda f: (f / "eant2_servoing" / "claims.csv").unlink(),
                              "no claims.csv for eant2_servoing"),
    "no provenance": (lambda f: (f / "PROVENANCE.json").unlink(), "PROVENANCE.json is missing"),
    "provenance truncated": (lambda f: _truncate(f / "PROVENANCE.json"), "PROVENANCE.json: not valid JSON"),
}


@pytest.mark.parametrize("case", REFUSALS)
def test_publish_refuses_an_incomplete_report_unless_forced(tmp_path, capsys, case):
    new, committed = _report(tmp_path, "new"), _report(tmp_path, "committed")
    (committed / "marker").write_text("the committed report\n")
    damage, reason = REFUSALS[case]
    damage(new)
    before = _tree(committed)
    assert main(["publish", "--new", str(new), "--committed", str(committed)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: not published: ") and reason in err and err.count("\n") == 1
    assert _tree(committed) == before
    if case != "no provenance":
        assert main(["publish", "--new", str(new), "--committed", str(committed), "--force"]) == 0
        assert not (committed / "marker").exists() and _tree(committed) == _tree(new)


def test_publish_takes_a_complete_report_at_the_default_scale(tmp_path):
    new, committed = _report(tmp_path, "new"), tmp_path / "committed"
    (committed / "stale").mkdir(parents=True)
    (committed / "stale" / "x.csv").write_text("a\n")
    (new / ".neat_a1.staging.x").mkdir()  # a killed analysis's leftover is not published
    (new / ".neat_a1.staging.x" / "y").write_text("y\n")
    files = publish(new, committed, registry())
    assert "replication.md" in files and not (committed / "stale").exists()
    assert not (committed / ".neat_a1.staging.x").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["committed", "new"]


# -- file modes --------------------------------------------------------------------------------


@pytest.mark.parametrize("umask,mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_outputs_follow_the_umask(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        atomic_write(tmp_path / "f.csv", "a\n")
        open(tmp_path / "g.csv", "w").close()
    finally:
        os.umask(old)
    assert (tmp_path / "f.csv").stat().st_mode & 0o777 == mode
    assert (tmp_path / "g.csv").stat().st_mode & 0o777 == mode

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("integrity")]
