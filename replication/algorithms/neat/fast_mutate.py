"""Gene mutation of neat-python 2.0's ``DefaultGenome.mutate`` written out: the same draws.

neat-python mutates a gene through ``BaseGene.mutate``: for every attribute of the gene class's
``_gene_attributes`` a ``getattr``, the attribute's ``mutate_value`` (which reads its rates from
the config by name) and a ``setattr``. Here the same operations run in the same order on the
genes' attributes directly, with the config values read once per generation
(:func:`gene_mutator`):

* ``FloatAttribute.mutate_value``: one ``random()`` always (even at a zero rate); below the
  mutate rate ``value + gauss(0.0, power)`` clamped as ``max(min(v, hi), lo)``, below
  replace + mutate rate the attribute's own ``init_value``;
* ``BoolAttribute.mutate_value``: a ``random()`` only when the (state-dependent) rate is > 0,
  and a second one for the new value;
* ``StringAttribute.mutate_value``: a ``random()`` only when the rate is > 0, then ``choice``.

For connection weights (many genes, often a high mutate rate) ``random.gauss`` is inlined:
Python's Box-Muller with its cached second value in ``gauss_next``, checked against
``random.gauss`` at import (otherwise neat-python's methods run). Node genes (a handful per
genome) call ``random.gauss`` itself on their rare mutations.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from typing import Any

import neat
from neat.genes import DefaultConnectionGene, DefaultNodeGene

_TWOPI = 2.0 * math.pi
_F, _S = neat.attributes.FloatAttribute, neat.attributes.StringAttribute
NODE_ATTRIBUTES = ("bias", "response", "activation", "aggregation", "time_constant")


def nodes_supported() -> bool:
    """Whether ``DefaultNodeGene``'s attributes are the ones :func:`mutate` writes out."""
    attrs = DefaultNodeGene._gene_attributes
    return (tuple(a.name for a in attrs) == NODE_ATTRIBUTES
            and [type(a) for a in attrs] == [_F, _F, _S, _S, _F])


def _inline_gauss_matches() -> bool:
    """Whether this Python's ``random.gauss`` is the Box-Muller pair that :func:`mutate` inlines."""
    ref, own = random.Random(20261212), random.Random(20261212)
    for k in range(7):
        expected = ref.gauss(0.1 * k, 0.5)
        z = own.gauss_next
        if z is None:
            x2pi = own.random() * _TWOPI
            g2rad = math.sqrt(-2.0 * math.log(1.0 - own.random()))
            z, own.gauss_next = math.cos(x2pi) * g2rad, math.sin(x2pi) * g2rad
        else:
            own.gauss_next = None
        if 0.1 * k + z * 0.5 != expected or own.getstate() != ref.getstate():
            return False
    return True


_INLINE_GAUSS = _inline_gauss_matches()


def _float(config: Any, attr: Any) -> tuple:
    """A ``FloatAttribute``'s mutate rate, replace + mutate rate, power, min, max, init_value."""
    mr = getattr(config, attr.mutate_rate_name)
    return (mr, getattr(config, attr.replace_rate_name) + mr,
            getattr(config, attr.mutate_power_name), getattr(config, attr.min_value_name),
            getattr(config, attr.max_value_name), attr.init_value)


def _string(config: Any, attr: Any) -> tuple:
    """A ``StringAttribute``'s mutate rate and options."""
    return getattr(config, attr.mutate_rate_name), getattr(config, attr.options_name)


def gene_mutator(config: Any) -> Callable[[Any], None]:
    """The gene part of ``DefaultGenome.mutate`` for one generation: ``mutate(child)`` mutates
    every connection gene, then every node gene, with the config values read here once (closed
    over, so a call unpacks nothing)."""
    if not _INLINE_GAUSS:
        def mutate_plain(child: Any) -> None:
            for cg in child.connections.values():
                cg.mutate(config)
            for ng in child.nodes.values():
                ng.mutate(config)
        return mutate_plain
    w, e = DefaultConnectionGene._gene_attributes
    mr, replace_below, mp, lo, hi, weight_init = _float(config, w)
    emr = getattr(config, e.mutate_rate_name)
    rate_if_true = emr + getattr(config, e.rate_to_false_add_name)
    rate_if_false = emr + getattr(config, e.rate_to_true_add_name)
    b, r_, a, g, t = DefaultNodeGene._gene_attributes
    b_mr, b_rm, b_mp, b_lo, b_hi, b_init = _float(config, b)
    r_mr, r_rm, r_mp, r_lo, r_hi, r_init = _float(config, r_)
    a_mr, a_opts = _string(config, a)
    g_mr, g_opts = _string(config, g)
    t_mr, t_rm, t_mp, t_lo, t_hi, t_init = _float(config, t)
    rnd, gauss, choice = random.random, random.gauss, random.choice
    state = rnd.__self__  # the instance behind the module functions neat-python calls
    sqrt, log, cos, sin = math.sqrt, math.log, math.cos, math.sin

    def creep(v: float, r: float, mr: float, rm: float, mp: float, lo: float, hi: float,
              init: Any) -> float:
        """A node's float attribute after ``FloatAttribute.mutate_value`` with draw ``r``:
        Gaussian creep clamped to [lo, hi], a fresh value, or unchanged."""
        if r < mr:
            v = v + gauss(0.0, mp)
            if hi < v:  # max(min(v, hi), lo), as FloatAttribute.clamp
                v = hi
            if lo > v:
                v = lo
            return v
        if r < rm:
            return init(config)
        return v

    def mutate(child: Any) -> None:
        gnext = state.gauss_next
        for cg in child.connections.values():
            r = rnd()
            if r < mr:
                z = gnext
                if z is None:
                    x2pi = rnd() * _TWOPI
                    g2rad = sqrt(-2.0 * log(1.0 - rnd()))
                    z = cos(x2pi) * g2rad
                    gnext = sin(x2pi) * g2rad
                else:
                    gnext = None
                v = cg.weight + (0.0 + z * mp)
                if hi < v:  # max(min(v, hi), lo), as FloatAttribute.clamp
                    v = hi
                if lo > v:
                    v = lo
                cg.weight = v
            elif r < replace_below:
                state.gauss_next = gnext
                cg.weight = weight_init(config)
                gnext = state.gauss_next
            rate = rate_if_true if cg.enabled else rate_if_false
            if rate > 0:
                if rnd() < rate:
                    cg.enabled = rnd() < 0.5
        state.gauss_next = gnext
        for ng in child.nodes.values():
            ng.bias = creep(ng.bias, rnd(), b_mr, b_rm, b_mp, b_lo, b_hi, b_init)
            ng.response = creep(ng.response, rnd(), r_mr, r_rm, r_mp, r_lo, r_hi, r_init)
            if a_mr > 0:
                if rnd() < a_mr:
                    ng.activation = choice(a_opts)
            if g_mr > 0:
                if rnd() < g_mr:
                    ng.aggregation = choice(g_opts)
            ng.time_constant = creep(ng.time_constant, rnd(), t_mr, t_rm, t_mp, t_lo, t_hi, t_init)

    return mutate
