"""Places a command checks before any work: an output folder writable, an input folder there.

Every command of ``python -m replication``, the studies' own (``Study.commands``) included,
checks its places with these: an unwritable output place or a missing input folder fails with
one line naming the option and the value, and nothing is written. (Not imported by any trial:
its code is no part of a trial's fingerprint.)
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from replication.guard import check_output


def check_writable(folder: Path, what: str = "output folder") -> None:
    """Write and remove a probe file in ``folder`` (made and removed again if it is missing),
    so that an unwritable output place fails before any work; ``OSError`` naming it if not.
    A place of the repository (``replication.guard.check_output``) is refused first: ``ValueError``."""
    folder = Path(folder)
    check_output(folder, what)
    missing, parent = [], folder
    while not parent.exists() and parent != parent.parent:
        missing.append(parent)
        parent = parent.parent
    try:
        for d in reversed(missing):
            d.mkdir()
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".write-probe-")
        try:
            os.write(fd, b"0")
        finally:
            os.close(fd)
            os.unlink(probe)
    except OSError as exc:
        raise OSError(exc.errno, f"output folder {folder} is not writable: {exc.strerror}") from None
    finally:
        for d in missing:
            if d.is_dir():
                d.rmdir()


def existing_dir(folder: str | Path, what: str) -> Path:
    """``folder`` as a Path if it is a folder; ``FileNotFoundError`` naming the option otherwise
    (a missing input is an error, never taken as empty)."""
    path = Path(folder)
    if not path.is_dir():
        reason = "not a folder" if path.exists() else "no such folder"
        raise FileNotFoundError(f"{what} = {str(folder)!r}: {reason}")
    return path
