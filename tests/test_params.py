"""One declaration per method parameter (``replication/algorithms/params.py``): the schema, the
checks and the defaults all come from the method's frozen parameter dataclass."""

from __future__ import annotations

import dataclasses

import jsonschema
import pytest

from replication.algorithms import METHODS, get_method
from replication.algorithms.cmaes import CmaEs
from replication.algorithms.ga import Ga
from replication.algorithms.params import DeclaredParams, check, defaults, resolve, schema
from replication.algorithms.pso import Pso
from replication.algorithms.sane import DEFAULTS, Sane

DECLARED = [get_method(m) for m in METHODS if issubclass(get_method(m), DeclaredParams)]


def test_the_four_methods_declare_their_parameters():
    assert {Ga, Pso, Sane, CmaEs} <= set(DECLARED)


@pytest.mark.parametrize("cls", DECLARED, ids=lambda c: c.name)
def test_schema_and_defaults_come_from_the_declaration(cls):
    assert cls.params_schema == schema(cls.Params)
    names = [f.name for f in dataclasses.fields(cls.Params)]
    assert list(cls.params_schema["properties"]) == names
    assert dataclasses.asdict(resolve(cls.Params, {})) == defaults(cls.Params)
    jsonschema.validate(defaults(cls.Params), cls.params_schema)  # the defaults lie in bounds
    assert dataclasses.fields(cls.Params)[0].metadata  # every field carries its bounds
    with pytest.raises(dataclasses.FrozenInstanceError):
        resolve(cls.Params, {}).__setattr__(names[0], None)


@pytest.mark.parametrize("cls,key,value", [
    (Ga, "pc", 1.5), (Ga, "mutation_sigma", 0.0), (Ga, "hidden", 2.5), (Pso, "inertia", "fast"),
    (Pso, "w_generations", 0), (Sane, "elite", 1.0), (Sane, "n_neurons", True),
    (CmaEs, "init", "ones"), (CmaEs, "popsize", 1), (Ga, "colour", 1)])
def test_schema_and_check_reject_the_same_values(cls, key, value):
    with pytest.raises(ValueError, match=key):
        check(cls.Params, {key: value})
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({key: value}, cls.params_schema)


def test_numbers_take_their_declared_type_and_special_values_stay():
    p = resolve(Pso.Params, {"c1": 1, "inertia": "decay", "pop_size": 30})
    assert isinstance(p.c1, float) and p.inertia == "decay" and p.pop_size == 30
    assert resolve(Ga.Params, {"pm": "1/N^2"}).pm == "1/N^2"
    assert DEFAULTS == defaults(Sane.Params)  # the settings table's defaults, derived


def test_a_method_declares_its_individuals_per_generation():
    assert Ga.population_param == Pso.population_param == "pop_size"
    assert Sane.population_param == "n_blueprints"
