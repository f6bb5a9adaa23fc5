"""The method registry: name -> ``module:Class`` of an :class:`~replication.algorithms.base.Algorithm`.

Adding a method: write ``replication/algorithms/<name>.py`` with one ``Algorithm`` subclass and
add one line here; the conformance test (``tests/test_conformance.py``) then runs it.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the registry itself imports no method
    from replication.algorithms.base import Algorithm

METHODS: dict[str, str] = {
    "neat": "replication.algorithms.neat.algorithm:Neat",
    "cmaes": "replication.algorithms.cmaes:CmaEs",
    "eant2": "replication.algorithms.eant2.algorithm:Eant2",
    "ga": "replication.algorithms.ga:Ga",
    "pso": "replication.algorithms.pso:Pso",
    "sane": "replication.algorithms.sane:Sane",
}


def get_method(name: str) -> type[Algorithm]:
    """The registered method class ``name``; ``ValueError`` naming the known ones otherwise."""
    if name not in METHODS:
        raise ValueError(f"unknown method {name!r}; known: {', '.join(sorted(METHODS))}")
    module, cls = METHODS[name].split(":")
    return getattr(importlib.import_module(module), cls)


def method_module(name: str) -> str:
    """The module that implements method ``name`` (for the code fingerprint)."""
    get_method(name)
    return METHODS[name].split(":")[0]
