"""One declaration per method parameter, in the manner of evosax's ``default_params``.

A method's parameters are a frozen dataclass: each field's annotation is its type, its default
is the default, and :func:`param` gives its bounds. A field whose type is itself such a dataclass is a
group of parameters (a mapping in the config, e.g. EANT2's ``mutation_weights``). The JSON
schema of ``method_params`` (:func:`schema`), the range checks (:func:`check`) and the resolved values with defaults
(:func:`resolve`) are all derived from that one declaration, so a parameter's type, default and
bounds stand in one place. Checks that tie parameters together (GA's ``elitism <= pop_size``)
stay in the method's ``check``.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any, ClassVar, TypeVar

import numpy as np

from replication.algorithms.base import Algorithm, Setup
from replication.nets.ctrnn import NETWORKS

P = TypeVar("P")


@dataclass(frozen=True)
class Bounds:
    """A parameter's allowed values: a number in ``lo``..``hi`` (either end open), one of
    ``choices``, or one of the special values ``also`` (e.g. ``"decay"``)."""

    lo: float | None = None
    hi: float | None = None
    open_lo: bool = False
    open_hi: bool = False
    choices: tuple = ()
    also: tuple = ()


def param(default: Any, lo: float | None = None, hi: float | None = None, *, open_lo: bool = False,
          open_hi: bool = False, choices: tuple = (), also: tuple = ()) -> Any:
    """A dataclass field with its default and bounds (see :class:`Bounds`)."""
    return dataclasses.field(default=default, metadata={"bounds": Bounds(lo, hi, open_lo, open_hi,
                                                                         tuple(choices), tuple(also))})


@dataclass(frozen=True)
class _Field:
    name: str
    default: Any
    kind: type | None  # int, float, str or a nested parameter dataclass (None: choices only)
    optional: bool  # None allowed
    bounds: Bounds

    @property
    def nested(self) -> bool:
        """A group of parameters (a mapping in the config), itself a parameter dataclass."""
        return self.kind is not None and dataclasses.is_dataclass(self.kind)


@cache
def _fields(cls: type) -> tuple[_Field, ...]:
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        hint = hints[f.name]
        args = typing.get_args(hint) if isinstance(hint, types.UnionType) else (hint,)
        kinds = [a for a in args if a is not type(None)]
        kind = next((k for k in (int, float) if k in kinds), kinds[0] if kinds else None)
        out.append(_Field(f.name, f.default, kind, type(None) in args,
                          f.metadata.get("bounds", Bounds())))
    return tuple(out)


def schema(cls: type) -> dict:
    """The JSON schema of ``cls``'s parameters (an object schema, unknown keys rejected)."""
    props: dict[str, dict] = {}
    for f in _fields(cls):
        b = f.bounds
        if f.nested:
            props[f.name] = schema(f.kind)
            continue
        if b.choices:
            props[f.name] = {"enum": list(b.choices)}
            continue
        base = {int: "integer", float: "number", str: "string"}[f.kind]
        s: dict[str, Any] = {"type": [base, "null"] if f.optional else base}
        if b.lo is not None:
            s["exclusiveMinimum" if b.open_lo else "minimum"] = b.lo
        if b.hi is not None:
            s["exclusiveMaximum" if b.open_hi else "maximum"] = b.hi
        props[f.name] = {"anyOf": [s, *({"const": a} for a in b.also)]} if b.also else s
    return {"type": "object", "additionalProperties": False, "properties": props}


def _problem(f: _Field, v: Any) -> str | None:
    b = f.bounds
    if v in b.also or (v is None and f.optional):
        return None
    if b.choices:
        return None if v in b.choices else f"unknown {v!r}; known: {', '.join(map(str, b.choices))}"
    integer = f.kind is int
    ok_type = isinstance(v, (int, np.integer)) if integer else isinstance(v, (int, float, np.number))
    lo = -np.inf if b.lo is None else b.lo
    hi = np.inf if b.hi is None else b.hi
    inside = ok_type and (lo < v if b.open_lo else lo <= v) and (v < hi if b.open_hi else v <= hi)
    if isinstance(v, bool) or not inside:
        span = f"{'(' if b.open_lo else '['}{lo}, {hi}{')' if b.open_hi else ']'}"
        return f"need a{'n integer' if integer else ' number'} in {span}, got {v!r}"
    return None


def check(cls: type, params: Mapping[str, Any]) -> None:
    """``ValueError`` naming the key of the first unknown parameter or value out of bounds."""
    known = {f.name: f for f in _fields(cls)}
    unknown = sorted(set(params) - set(known))
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown parameter; known: {', '.join(known)}")
    for name, v in params.items():
        if known[name].nested:
            if not isinstance(v, Mapping):
                raise ValueError(f"{name}: need a mapping of {', '.join(defaults(known[name].kind))}, "
                                 f"got {v!r}")
            try:
                check(known[name].kind, v)
            except ValueError as e:
                raise ValueError(f"{name}.{e}") from None
            continue
        problem = _problem(known[name], v)
        if problem is not None:
            raise ValueError(f"{name}: {problem}")


def defaults(cls: type) -> dict[str, Any]:
    """Each parameter's default, by name, in declaration order (a group's as a mapping)."""
    return {f.name: defaults(f.kind) if f.nested else f.default for f in _fields(cls)}


def resolve(cls: type[P], params: Mapping[str, Any]) -> P:
    """The checked parameters with the defaults filled in, numbers as their declared type."""
    check(cls, params)
    values = {}
    for f in _fields(cls):
        v = params.get(f.name, f.default)
        if f.nested and isinstance(v, Mapping):
            v = resolve(f.kind, v)
        elif v is not None and v not in f.bounds.also and f.kind in (int, float):
            v = f.kind(v)
        values[f.name] = v
    return cls(**values)


@dataclass(frozen=True)
class NetParams:
    """The network and population keys GA and PSO share (``nets.ctrnn`` genomes)."""

    network: str = param("ctrnn", choices=tuple(NETWORKS))
    hidden: int = param(5, 1, 200)
    pop_size: int = param(20, 2, 100000)
    target_fitness: float | None = param(None, -1e300, 1e300)  # stop (solved) once reached


class DeclaredParams(Algorithm):
    """A method whose parameters are one frozen dataclass, ``Params``: its ``params_schema`` and
    its :meth:`check` are derived from it (a method adds only the checks that tie parameters
    together, calling ``super().check`` first)."""

    Params: ClassVar[type]
    #: the field of ``Params`` that is the number of individuals a generation evaluates
    population_param: ClassVar[str]

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "Params" in cls.__dict__:
            cls.params_schema = schema(cls.Params)

    @classmethod
    def check(cls, params: Mapping[str, Any], base_dir: Path | None = None) -> None:
        """The declared types and bounds (``ValueError`` naming the key)."""
        resolve(cls.Params, params)

    @classmethod
    def individuals(cls, setup: Setup) -> int:
        """The ``population_param`` field of the resolved parameters."""
        return int(getattr(cls.resolved(setup.params), cls.population_param))

    @classmethod
    def resolved(cls, params: Mapping[str, Any]) -> Any:
        """The parameters as ``Params``: checked, defaults filled in."""
        return resolve(cls.Params, params)
