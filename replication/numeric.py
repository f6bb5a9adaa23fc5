"""One numeric level for every process that computes a result (README, Guarantees).

numpy (its SIMD dispatch), OpenBLAS (its kernel) and numba (its target CPU) choose code by the
CPU they run on, and another choice can round a last bit differently, which evolution amplifies
into other results. The pin fixes all three at one x86-64 level (``PIN``) through environment
variables that these libraries read when they load: ``apply()`` sets them (in this process and
so in every process it starts) and must run before numpy, OpenBLAS or numba are imported;
``replication/__init__.py``, the root ``Snakefile`` and ``tests/conftest.py`` call it first.
``check()`` verifies afterwards what the libraries really chose and gives one line otherwise.

``REPLICATION_NUMERIC=native`` leaves every library its own choice (the machine's best speed;
``PROVENANCE.json`` and ``COMPARISON.md`` then say so). A CPU below the pin's level (or another
architecture) runs without the pin and gets one line saying that its bytes may differ.
glibc's libm picks FMA variants of exp, log and pow on a CPU with FMA and AVX2, which no
variable fixes; every CPU that reaches X86_V3 has them, so at the pin they agree.
"""

from __future__ import annotations

import ctypes
import os
import platform
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

#: the user's switch: unset or ``pinned`` for the pin, ``native`` for the machine's own choice
VARIABLE = "REPLICATION_NUMERIC"
MODES = ("pinned", "native")


@dataclass(frozen=True)
class Level:
    """An x86-64 micro-architecture level and what each library is told to use at it."""

    name: str  #: numpy's name of the level (its ``NPY_ENABLE_CPU_FEATURES`` value)
    cpu_flags: tuple[str, ...]  #: Linux /proc/cpuinfo flags a CPU needs to run the level
    numpy_dispatch: tuple[str, ...]  #: numpy's dispatch targets active under the pin
    openblas: str  #: ``OPENBLAS_CORETYPE``
    numba_cpu: str  #: ``NUMBA_CPU_NAME`` (LLVM's name; its features are the CPU name's own)

    def environment(self) -> dict[str, str]:
        """The variables that fix the three libraries at this level."""
        return {"NPY_ENABLE_CPU_FEATURES": self.name, "OPENBLAS_CORETYPE": self.openblas,
                "NUMBA_CPU_NAME": self.numba_cpu, "NUMBA_CPU_FEATURES": ""}


_V2_FLAGS = ("cx16", "lahf_lm", "popcnt", "sse4_1", "sse4_2", "ssse3")
LEVELS = {
    "X86_V2": Level("X86_V2", _V2_FLAGS, (), "Nehalem", "x86-64-v2"),
    "X86_V3": Level("X86_V3", (*_V2_FLAGS, "avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "abm",
                               "movbe", "xsave"),
                    ("X86_V3",), "Haswell", "x86-64-v3"),
}
#: the level of every result (README, Guarantees): the committed paper/'s. X86_V2 costs no more
#: time (measured), but at it tests/test_batch_cmaes.py's optimisation bound [15] fails and the
#: committed bytes change
PIN = LEVELS["X86_V3"]
#: variables that a user may have set to steer the same choices; the pin replaces them
OVERRIDDEN = ("NPY_DISABLE_CPU_FEATURES",)
#: the machines whose CPU flags the pin can read (elsewhere it cannot tell and does not pin)
ARCHITECTURES = ("x86_64", "AMD64")
CPUINFO = Path("/proc/cpuinfo")


def mode() -> str:
    """``pinned`` or ``native`` from ``REPLICATION_NUMERIC``; another value is one error line."""
    value = os.environ.get(VARIABLE, "pinned") or "pinned"
    if value not in MODES:
        print(f"error: {VARIABLE}={value!r}: must be one of {', '.join(MODES)}", file=sys.stderr)
        raise SystemExit(2)
    return value


@cache
def cpu_flags(cpuinfo: Path = CPUINFO) -> set[str] | None:
    """The CPU's feature flags from /proc/cpuinfo; None where they cannot be read."""
    try:
        for line in cpuinfo.read_text().splitlines():
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    except OSError:
        return None
    return None


def missing(level: Level = PIN, flags: set[str] | None = None,
            machine: str | None = None) -> str | None:
    """Why this CPU cannot run ``level`` (one phrase), or None when it can."""
    machine = machine or platform.machine()
    if machine not in ARCHITECTURES:
        return f"a {machine} CPU, not x86-64"
    flags = cpu_flags() if flags is None else flags
    if flags is None:
        return f"its CPU features are unreadable ({CPUINFO})"
    lacking = [f for f in level.cpu_flags if f not in flags]
    return f"the CPU lacks {' '.join(lacking)}" if lacking else None


def apply(level: Level = PIN) -> str | None:
    """Set the pin's variables in ``os.environ`` (replacing the user's, so that every process
    computes at one level) unless ``REPLICATION_NUMERIC=native`` or the CPU cannot run the level.
    Returns why the pin is not in force (one phrase), or None when it is set."""
    if mode() == "native":
        return f"{VARIABLE}=native"
    if (why := missing(level)) is not None:
        return why
    for var in OVERRIDDEN:
        os.environ.pop(var, None)
    os.environ.update(level.environment())
    return None


def numpy_dispatch() -> list[str]:
    """numpy's dispatch targets active in this process (imports numpy)."""
    from numpy._core import _multiarray_umath as umath

    return [f for f in umath.__cpu_dispatch__ if umath.__cpu_features__.get(f)]


def openblas_core() -> str:
    """The kernel numpy's bundled OpenBLAS chose in this process, or 'unknown' (another BLAS)."""
    import numpy

    libs = sorted((Path(numpy.__file__).parent.parent / "numpy.libs").glob("libscipy_openblas64_*"))
    if not libs:
        return "unknown"
    try:
        corename = ctypes.CDLL(str(libs[0])).scipy_openblas_get_corename64_
    except AttributeError:  # a build without the symbol
        return "unknown"
    corename.restype = ctypes.c_char_p
    return corename().decode()


def numba_cpu() -> str:
    """LLVM's target CPU that numba compiles for in this process (imports numba)."""
    import llvmlite.binding as ll
    from numba.core import config

    return config.CPU_NAME or ll.get_host_cpu_name()


def state() -> dict[str, object]:
    """What this process computes with, for PROVENANCE.json: the mode, the pin's level (None if
    not in force, with the reason), and what numpy, OpenBLAS and numba really chose."""
    why = "REPLICATION_NUMERIC=native" if mode() == "native" else missing()
    return {"mode": mode(), "level": PIN.name if why is None else None, "not_pinned": why,
            "numpy_dispatch": numpy_dispatch(), "openblas": openblas_core(), "numba_cpu": numba_cpu()}


def check(level: Level = PIN) -> str | None:
    """After numpy is loaded: one line if the process does not compute at ``level`` although it
    should (numpy or OpenBLAS loaded before the pin was set, a library that ignored it), else None.
    numba is checked only once it is loaded (it reads its variables at import)."""
    if mode() == "native" or missing(level) is not None:
        return None
    found = {"numpy dispatch": " ".join(numpy_dispatch()) or "baseline",
             "OpenBLAS": openblas_core()}
    wanted = {"numpy dispatch": " ".join(level.numpy_dispatch) or "baseline",
              "OpenBLAS": level.openblas}
    if "numba" in sys.modules:
        found["numba"], wanted["numba"] = numba_cpu(), level.numba_cpu
    wrong = [f"{k} {found[k]} (pin: {wanted[k]})" for k in wanted
             if found[k] != wanted[k] and not (k == "OpenBLAS" and found[k] == "unknown")]
    if not wrong:
        return None
    return (f"warning: this process does not compute at the numeric pin {level.name}: "
            f"{', '.join(wrong)}; were numpy or numba imported before replication? Results may "
            "differ from the committed paper/ in the last bits and beyond")


def startup_line(level: Level = PIN) -> str | None:
    """The one line ``snakemake`` prints when it starts where the pin is not in force."""
    if mode() == "native":
        return (f"Note: {VARIABLE}=native: numpy, OpenBLAS and numba choose their kernels by "
                f"this CPU, not the pin {level.name}; bytes may differ from the committed paper/ "
                "(PROVENANCE.json and COMPARISON.md say so)")
    if (why := missing(level)) is not None:
        return (f"Note: this machine cannot run the numeric pin {level.name} ({why}): numpy, "
                "OpenBLAS and numba use its own kernels, so bytes may differ from the committed "
                "paper/ (floating point rounds by CPU and evolution amplifies it); not a failure")
    return None
