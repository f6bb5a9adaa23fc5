"""The numeric pin (``replication.numeric``): every process computes at one level, whatever the
CPU offers, and says so in one line where it cannot."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from replication import numeric

ROOT = Path(__file__).resolve().parents[1]
PINNED = numeric.mode() == "pinned" and numeric.missing() is None
needs_pin = pytest.mark.skipif(not PINNED, reason="the CPU cannot run the pin, or REPLICATION_NUMERIC=native")

#: the machine's features taken away from outside, as another CPU or a user's setting would
OUTSIDE = {
    "an older OpenBLAS kernel": {"OPENBLAS_CORETYPE": "Sandybridge"},
    "this machine's own AVX2 kernels": {
        "OPENBLAS_CORETYPE": "Haswell", "NPY_ENABLE_CPU_FEATURES": "X86_V3", "NUMBA_CPU_NAME": "haswell"},
    "numpy without AVX-512, OpenBLAS and numba for Nehalem": {
        "OPENBLAS_CORETYPE": "Nehalem", "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",
        "NUMBA_CPU_NAME": "nehalem"},
}

#: sha256 of results whose last bits depend on numpy's SIMD kernels and OpenBLAS's (FMA or not)
DIGEST = """
from replication import numeric
import hashlib, json, numpy as np
x = np.random.default_rng(7).standard_normal((300, 300))
parts = [np.exp(x), np.sin(x), np.tanh(x), np.log1p(np.abs(x)), x @ x.T, np.linalg.pinv(x[:40, :30])]
print(json.dumps({"digest": hashlib.sha256(b"".join(p.tobytes() for p in parts)).hexdigest(),
                  "numpy": numeric.numpy_dispatch(), "openblas": numeric.openblas_core(),
                  "numba": numeric.numba_cpu()}))
"""


def _run(env: dict[str, str]) -> dict:
    """The digest and the libraries' choices in a fresh ``python`` that imports replication."""
    out = subprocess.run([sys.executable, "-c", DIGEST], env=env, cwd=ROOT, capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout)


@needs_pin
def test_the_pin_holds_in_this_test_process() -> None:
    """conftest imports replication before numpy, in the controller and in every xdist worker:
    numpy's dispatch, OpenBLAS's kernel and the variables are the pin's here."""
    assert numeric.check() is None
    assert numeric.numpy_dispatch() == list(numeric.PIN.numpy_dispatch)
    assert numeric.openblas_core() in (numeric.PIN.openblas, "unknown")
    for var, value in numeric.PIN.environment().items():
        assert os.environ[var] == value, var


@needs_pin
@pytest.mark.parametrize("case", list(OUTSIDE))
def test_the_machines_features_taken_away_from_outside_give_the_pinned_bytes(case: str) -> None:
    """A process started with other kernels forced from outside (an older OpenBLAS, numpy at its
    baseline, numba for another CPU) computes at the pin: the same bytes and the same choices as
    one started plainly. Without the pin (REPLICATION_NUMERIC=native) these bytes differ here."""
    plain = {k: v for k, v in os.environ.items() if k not in numeric.PIN.environment()}
    plain.pop("NPY_DISABLE_CPU_FEATURES", None)
    base = _run(plain)
    forced = _run({**plain, **OUTSIDE[case]})
    assert forced == base
    assert base["numpy"] == list(numeric.PIN.numpy_dispatch)
    assert base["openblas"] in (numeric.PIN.openblas, "unknown")
    assert base["numba"] == numeric.PIN.numba_cpu


def test_native_leaves_the_choice_to_the_machine_and_says_so() -> None:
    """REPLICATION_NUMERIC=native sets nothing; snakemake's start line and the state say so."""
    env = {k: v for k, v in os.environ.items() if k not in numeric.PIN.environment()}
    env.update(REPLICATION_NUMERIC="native", OPENBLAS_CORETYPE="Sandybridge")
    got = _run(env)
    assert got["openblas"] in ("Sandybridge", "unknown")
    out = subprocess.run([sys.executable, "-c", "from replication import numeric; "
                          "print(numeric.startup_line()); print(numeric.state()['mode'])"],
                         env=env, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    assert "REPLICATION_NUMERIC=native" in out.splitlines()[0] and out.splitlines()[1] == "native"


def test_a_bad_mode_is_one_error_line(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(numeric.VARIABLE, "fastest")
    with pytest.raises(SystemExit) as e:
        numeric.mode()
    assert e.value.code == 2


V2, V3 = numeric.LEVELS["X86_V2"], numeric.LEVELS["X86_V3"]


@pytest.mark.parametrize(("level", "flags", "machine", "why"), [
    (V2, set(), "aarch64", "a aarch64 CPU, not x86-64"),
    (V2, set(V2.cpu_flags) - {"sse4_2"}, "x86_64", "the CPU lacks sse4_2"),
    (V3, set(V2.cpu_flags) | {"avx"}, "x86_64", "the CPU lacks avx2 bmi1 bmi2 f16c fma abm movbe xsave"),
    (V2, set(V3.cpu_flags) | {"avx512f"}, "x86_64", None),
    (V3, set(V3.cpu_flags) | {"avx512f"}, "x86_64", None),
])
def test_a_cpu_below_a_level_is_told_why(level: numeric.Level, flags: set[str], machine: str,
                                         why: str | None) -> None:
    assert numeric.missing(level, flags, machine) == why


def test_below_the_pin_nothing_is_forced_and_snakemake_says_so_in_one_line(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Forcing the pin's kernels on a CPU without them would crash; the run goes on unpinned."""
    monkeypatch.setattr(numeric, "missing", lambda level=numeric.PIN: "the CPU lacks sse4_2")
    for var in numeric.PIN.environment():
        monkeypatch.delenv(var, raising=False)
    assert numeric.apply() == "the CPU lacks sse4_2"
    assert not set(numeric.PIN.environment()) & set(os.environ)
    line = numeric.startup_line()
    assert line is not None and "\n" not in line and "may differ" in line and "not a failure" in line
    assert numeric.check() is None


@needs_pin
def test_numpy_loaded_before_the_pin_is_one_warning_line() -> None:
    """A command run after numpy was loaded with other kernels is told in one line."""
    env = {k: v for k, v in os.environ.items() if k not in numeric.PIN.environment()}
    env["OPENBLAS_CORETYPE"] = "Sandybridge"
    err = subprocess.run([sys.executable, "-c", "import numpy; from replication.cli import main; main(['budgets', 'neat_a1'])"], env=env,
                         cwd=ROOT, capture_output=True, text=True, check=True).stderr
    lines = [line for line in err.splitlines() if "numeric pin" in line]
    assert len(lines) == 1 and f"OpenBLAS Sandybridge (pin: {numeric.PIN.openblas})" in lines[0]


def test_provenance_records_the_numeric_state() -> None:
    from replication.analysis.report import provenance

    prov = provenance("smoke", ROOT / "no-results", [])
    assert prov["numeric"] == numeric.state()
    assert json.loads(json.dumps(prov))["numeric"]["mode"] in numeric.MODES

