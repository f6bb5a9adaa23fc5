"""One declaration per method parameter (``replication/algorithms/params.py``): the schema, the
checks and the defaults all come from the method's frozen parameter dataclass."""

from __future__ import annotations

import dataclasses

import jsonschema
import pytest

from replication.algorithms import METHODS, get_method
from replication.algorithms.cmaes import CmaEs
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.eant2.mutation import OPERATORS, MutationWeights
from replication.algorithms.ga import Ga
from replication.algorithms.params import DeclaredParams, check, defaults, resolve, schema
from replication.algorithms.pso import Pso
from replication.algorithms.sane import DEFAULTS, Sane

DECLARED = [get_method(m) for m in METHODS if issubclass(get_method(m), DeclaredParams)]


def test_the_methods_declare_their_parameters():
    assert {Ga, Pso, Sane, CmaEs, Eant2} <= set(DECLARED)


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
    (CmaEs, "init", "ones"), (CmaEs, "popsize", 1), (Ga, "colour", 1),
    (Eant2, "cma_min_std", 0.0), (Eant2, "cma_engine", "pycma"), (Eant2, "mutation_weights", 2.0),
    (Eant2, "mutation_weights", {"add_neuron": -1.0}), (Eant2, "mutation_weights", {"swap": 1.0})])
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


def test_a_group_of_parameters_is_declared_once_and_named_by_its_path():
    """EANT2's ``mutation_weights``: a nested dataclass; its fields are the operators, an error
    names ``mutation_weights.<operator>``, a partial mapping keeps the other defaults."""
    assert OPERATORS == tuple(f.name for f in dataclasses.fields(MutationWeights))
    with pytest.raises(ValueError, match=r"^mutation_weights\.add_neuron: need a number"):
        Eant2.check({"mutation_weights": {"add_neuron": -1}})
    with pytest.raises(ValueError, match=r"^mutation_weights\.swap: unknown parameter"):
        Eant2.check({"mutation_weights": {"swap": 1}})
    with pytest.raises(ValueError, match="mutation_weights: all 0"):
        Eant2.check({"mutation_weights": dict.fromkeys(OPERATORS, 0.0)})
    p = Eant2.resolved({"mutation_weights": {"add_bias": 3}})
    assert p.mutation_weights == MutationWeights(add_bias=3.0)
    assert isinstance(p.mutation_weights.add_bias, float) and p.population == 30
