"""Input schemes (replication.inputs): shapes, seeding, observation pass-through, errors."""

from __future__ import annotations

import numpy as np
import pytest

from replication.inputs import InputPipeline, make_input_scheme

P, E, N_OBS = 3, 2, 4
COUNTS = (4, 50, 100, 500)


def _obs_sequence(seed: int = 0, steps: int = 5, n_obs: int = N_OBS) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(steps, P, E, n_obs))


def _run(name: str, n_inputs: int, weight_seed: int, episode_seed: int, **kw) -> np.ndarray:
    scheme = make_input_scheme(name, N_OBS, n_inputs, np.random.default_rng(weight_seed), **kw)
    scheme.reset((P, E), np.random.default_rng(episode_seed))
    return np.stack([scheme(o) for o in _obs_sequence()])


def _valid(name: str, n_inputs: int) -> bool:
    return {"plain": n_inputs == N_OBS, "esn_combined": n_inputs > N_OBS}.get(name, True)


@pytest.mark.parametrize("name", ["plain", "random", "esn_combined", "esn_only", "esn_reduction"])
@pytest.mark.parametrize("n_inputs", COUNTS)
def test_shapes(name: str, n_inputs: int) -> None:
    if not _valid(name, n_inputs):
        with pytest.raises(ValueError, match="n_inputs"):
            make_input_scheme(name, N_OBS, n_inputs, np.random.default_rng(0))
        return
    scheme = make_input_scheme(name, N_OBS, n_inputs, np.random.default_rng(0))
    assert scheme.n_inputs == n_inputs
    out = _run(name, n_inputs, 0, 1)
    assert out.shape == (5, P, E, n_inputs)
    assert np.isfinite(out).all()


def test_reduction_sizes_follow_the_text() -> None:
    scheme = make_input_scheme("esn_reduction", N_OBS, 20, np.random.default_rng(0))
    assert (scheme.esn.n_inputs, scheme.esn.n_reservoir, scheme.esn.n_outputs) == (100, 70, 20)
    combined = make_input_scheme("esn_combined", N_OBS, 100, np.random.default_rng(0))
    assert (combined.esn.n_inputs, combined.esn.n_reservoir, combined.esn.n_outputs) == (4, 10, 96)
    assert combined.esn.spectral_radius == 0.9 and combined.esn.connectivity == 0.1
    only = make_input_scheme("esn_only", N_OBS, 50, np.random.default_rng(0), reservoir=2)
    assert (only.esn.n_reservoir, only.esn.n_outputs) == (2, 50)


@pytest.mark.parametrize("name", ["random", "esn_combined", "esn_only", "esn_reduction"])
def test_same_seed_same_inputs_different_seed_different(name: str) -> None:
    n = 20 if name == "esn_reduction" else 50
    a = _run(name, n, weight_seed=7, episode_seed=8)
    b = _run(name, n, weight_seed=7, episode_seed=8)
    assert np.array_equal(a, b)
    c = _run(name, n, weight_seed=9, episode_seed=10)
    first = 0 if name in ("esn_only", "esn_reduction") else N_OBS  # where the derived part starts
    assert not np.array_equal(a[..., first:], c[..., first:])


def test_esn_weights_come_from_the_trial_rng_only() -> None:
    """ESN schemes: the episode stream does not change the ESN; the trial seed does."""
    a = _run("esn_combined", 50, weight_seed=1, episode_seed=2)
    b = _run("esn_combined", 50, weight_seed=1, episode_seed=3)
    c = _run("esn_combined", 50, weight_seed=4, episode_seed=2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    # random extras: the trial seed does not matter, the episode stream does
    r1 = _run("random", 50, weight_seed=1, episode_seed=2)
    r2 = _run("random", 50, weight_seed=5, episode_seed=2)
    r3 = _run("random", 50, weight_seed=1, episode_seed=3)
    assert np.array_equal(r1, r2) and not np.array_equal(r1, r3)


@pytest.mark.parametrize("name", ["random", "esn_combined"])
def test_observations_pass_unchanged(name: str) -> None:
    out = _run(name, 100, 0, 1)
    assert np.array_equal(out[..., :N_OBS], _obs_sequence())


def test_plain_is_identity() -> None:
    assert np.array_equal(_run("plain", N_OBS, 0, 1), _obs_sequence())


def test_random_extras_are_uniform_and_fresh_every_step() -> None:
    extras = _run("random", 500, 0, 1)[..., N_OBS:]
    assert extras.min() >= -1.0 and extras.max() <= 1.0
    assert abs(extras.mean()) < 0.02
    for t in range(1, extras.shape[0]):
        assert not np.any(extras[t] == extras[t - 1])
    assert not np.array_equal(extras[:, 0], extras[:, 1])  # per individual, too


def test_esn_state_resets_each_episode() -> None:
    scheme = make_input_scheme("esn_only", N_OBS, 8, np.random.default_rng(0))
    obs = _obs_sequence()
    scheme.reset((P, E), np.random.default_rng(0))
    first = [scheme(o) for o in obs]
    scheme.reset((P, E), np.random.default_rng(0))
    second = [scheme(o) for o in obs]
    assert np.array_equal(np.stack(first), np.stack(second))
    assert not np.array_equal(first[0], first[1])  # it is recurrent: the state moves


@pytest.mark.parametrize(
    "args,kwargs,key",
    [
        (("bogus", 4, 4), {}, "scheme"),
        (("plain", 4, 5), {}, "n_inputs"),
        (("random", 4, 3), {}, "n_inputs"),
        (("random", 4, 0), {}, "n_inputs"),
        (("random", 4, 10.5), {}, "n_inputs"),
        (("esn_combined", 4, 4), {}, "n_inputs"),
        (("esn_only", 4, -1), {}, "n_inputs"),
        (("random", 0, 10), {}, "n_obs"),
        (("esn_only", 4, 10), {"reservoir": 0}, "reservoir"),
        (("esn_only", 4, 10), {"spectral_radius": -1.0}, "spectral_radius"),
        (("esn_only", 4, 10), {"connectivity": 2.0}, "connectivity"),
        (("esn_only", 4, 10), {"reservior": 10}, "reservior"),
        (("random", 4, 10), {"reservoir": 10}, "reservoir"),
        (("esn_reduction", 4, 20), {"raw_inputs": 3}, "raw_inputs"),
    ],
)
def test_bad_arguments_raise(args: tuple, kwargs: dict, key: str) -> None:
    with pytest.raises(ValueError, match=key):
        make_input_scheme(*args, rng=np.random.default_rng(0), **kwargs)


def test_wrong_observation_width_raises() -> None:
    scheme = make_input_scheme("random", N_OBS, 10, np.random.default_rng(0))
    scheme.reset((P, E), np.random.default_rng(0))
    with pytest.raises(ValueError, match="n_obs"):
        scheme(np.zeros((P, E, N_OBS + 1)))


class _SumNet:
    """Population stand-in: output k of individual p is (p + 1) * sum(x) + k."""

    def __init__(self, n_individuals: int, n_out: int) -> None:
        self.n_individuals = n_individuals
        self.n_out = n_out
        self.seen: list[np.ndarray] = []

    def forward(self, x: np.ndarray) -> np.ndarray:
        self.seen.append(x)
        scale = np.arange(1, self.n_individuals + 1)[:, None, None]
        return scale * x.sum(-1, keepdims=True) + np.arange(self.n_out)


def test_pipeline_is_a_batch_controller() -> None:
    net = _SumNet(P, 2)
    pipe = InputPipeline(make_input_scheme("random", N_OBS, 50, np.random.default_rng(0)), net)
    assert pipe.n_individuals == P
    pipe.reset(E, np.random.default_rng(3))
    obs = _obs_sequence()[0]
    out = pipe(obs)
    assert out.shape == (P, E, 2) and net.seen[-1].shape == (P, E, 50)
    scale = np.arange(1, P + 1)[:, None, None]
    expected = scale * net.seen[-1].sum(-1, keepdims=True) + np.arange(2)
    assert np.array_equal(out, expected)
    # reset hands the episode stream to the scheme: same stream -> same extras
    pipe.reset(E, np.random.default_rng(3))
    pipe(obs)
    assert np.array_equal(net.seen[0], net.seen[1])


def _neat_population(n_inputs: int, start: str, generations: int = 3):
    """Compiled NEAT populations of a few generations (study INI), with random fitness."""
    from conftest import EXPERIMENTS

    from replication.algorithms.neat.algorithm import NeatPopulation, load_config
    from replication.nets.neat_compile import compile_population

    config = load_config(EXPERIMENTS / "neat_esn_scaling" / "neat-cartpole.ini",
                         {"DefaultGenome": {"num_inputs": n_inputs, "initial_connection": start}})
    config.no_fitness_termination = True
    algo, rng = NeatPopulation(config, 7), np.random.default_rng(7)
    for _ in range(generations):
        algo.tell(rng.uniform(0, 100, len(algo.ask())))
    return compile_population(algo.ask(), config.genome_config)


@pytest.mark.parametrize("name,n_inputs,start", [
    ("plain", 4, "full_direct"), ("esn_only", 50, "partial_direct 0.5"),
    ("esn_combined", 500, "full_direct"), ("esn_combined", 100, "partial_direct 0.5")])
def test_dropping_finished_individuals_changes_no_episode_of_a_deterministic_scheme(
        name: str, n_inputs: int, start: str) -> None:
    """CartPole drops individuals whose episodes are over (``take``); a scheme without random
    draws gives every episode the same bits as without dropping."""
    from replication.inputs import RowInputPipeline, pipeline
    from replication.tasks.classic_control import cartpole

    net = _neat_population(n_inputs, start)
    scheme = make_input_scheme(name, N_OBS, n_inputs, np.random.default_rng(1))
    assert isinstance(pipeline(scheme, net), RowInputPipeline)
    kept = cartpole.evaluate(pipeline(scheme, net), np.random.default_rng(2), n_episodes=2)
    full = cartpole.evaluate(InputPipeline(scheme, net), np.random.default_rng(2), n_episodes=2)
    assert np.array_equal(kept.returns, full.returns)
    assert len(np.unique(kept.returns)) > 2, "episodes of different lengths: some rows dropped"


def test_random_extras_are_drawn_for_the_kept_individuals_only() -> None:
    scheme = make_input_scheme("random", N_OBS, 50, np.random.default_rng(0))
    scheme.reset((P, E), np.random.default_rng(3))
    obs = _obs_sequence()[0]
    scheme(obs)
    rows = np.array([0, 2])
    after = scheme.take(rows)(obs[rows])
    ref = np.random.default_rng(3)
    ref.uniform(-1.0, 1.0, size=(P, E, 46))  # the first step: every row
    assert after.shape == (2, E, 50)
    assert np.array_equal(after[..., N_OBS:], ref.uniform(-1.0, 1.0, size=(2, E, 46)))
