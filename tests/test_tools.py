"""The scripts in tools/ run as CI runs them (an import that moved fails here, not in CI's last step)."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _tree(root: Path, value: str, timing: str) -> None:
    (root / "paper" / "eant2_servoing").mkdir(parents=True)
    (root / "paper" / "eant2_servoing" / "claims.csv").write_text(value)
    (root / "trials" / "eant2").mkdir(parents=True)
    (root / "trials" / "eant2" / "seed_0.timing.csv").write_text(timing)


def _same_outputs(a: Path, b: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "tools" / "same-outputs"), str(a), str(b),
                           "eant2_servoing"], capture_output=True, text=True, cwd=ROOT)


def test_same_outputs_passes_equal_trees_and_ignores_wall_clock(tmp_path):
    _tree(tmp_path / "a", "x,1\n", "wall,1.0\n")
    _tree(tmp_path / "b", "x,1\n", "wall,2.0\n")
    r = _same_outputs(tmp_path / "a", tmp_path / "b")
    assert r.returncode == 0, r.stderr


def test_same_outputs_fails_on_a_changed_value(tmp_path):
    _tree(tmp_path / "a", "x,1\n", "wall,1.0\n")
    _tree(tmp_path / "b", "x,2\n", "wall,1.0\n")
    r = _same_outputs(tmp_path / "a", tmp_path / "b")
    assert r.returncode == 1
    assert "claims.csv" in r.stdout + r.stderr


def test_local_slurm_script_parses():
    assert subprocess.run(["bash", "-n", str(ROOT / "tools" / "local-slurm")]).returncode == 0
