"""Input schemes that turn environment observations into what a NEAT network sees.

Source: Villa, "Exploring NEAT: Convergence, Performance Analysis and Input Reduction with Echo
State Networks", section V. The study feeds NEAT with

- ``plain``: the observations only (4 for CartPole, 24 for BipedalWalker);
- ``random``: the observations plus uniform random extras up to 50, 100 or 500 inputs;
- ``esn_combined``: the observations plus the signals of an untrained ESN (spectral radius 0.9,
  connectivity 0.1, reservoir 10) driven by the observations;
- ``esn_only``: only ESN signals (reservoir 10; the text also tries 2 and 20);
- ``esn_reduction``: the 100 ``random`` inputs fed to an ESN with reservoir 70 and 20 outputs.

Choices the text leaves open, made here:

- Random extras are U(-1, 1), drawn fresh at every step for every individual and episode from
  the generator given to ``reset`` (the trial's stream for that batch of episodes).
- The text gives the ESN an "output size" equal to the number of inputs; since the ESN is not
  trained, its output is a fixed random read-out y(t) = W_out x(t) of that size
  (``esn_combined``: n_inputs - n_obs signals; ``esn_only``: n_inputs signals).
- The ESN weights are drawn once per trial from the generator given to ``make_input_scheme``;
  the reservoir states are reset to zero at every episode start (``reset``).
- ``esn_reduction`` reads 100 raw inputs (``raw_inputs``) and gives ``n_inputs`` (20) signals.
"""

from __future__ import annotations

import copy
import numbers
from typing import Any, Protocol, Self

import numpy as np

from replication.nets.esn import EchoStateNetwork
from replication.protocols import RowSelectable

SCHEMES = ("plain", "random", "esn_combined", "esn_only", "esn_reduction")
ESN_KEYS = ("reservoir", "spectral_radius", "connectivity", "input_scaling")
_ESN_DEFAULTS: dict[str, Any] = {
    "reservoir": 10,
    "spectral_radius": 0.9,
    "connectivity": 0.1,
    "input_scaling": 1.0,
}
_REDUCTION_DEFAULTS: dict[str, Any] = {**_ESN_DEFAULTS, "reservoir": 70, "raw_inputs": 100}


def _positive_int(value: object, name: str) -> int:
    """Return ``value`` as an int, or raise ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value <= 0:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


class InputScheme:
    """Maps observations (P, E, n_obs) to network inputs (P, E, n_inputs); stateless default."""

    def __init__(self, n_obs: int, n_inputs: int) -> None:
        self.n_obs = n_obs
        self.n_inputs = n_inputs
        self._rng: np.random.Generator | None = None

    def reset(self, batch_shape: tuple[int, ...], rng: np.random.Generator) -> None:
        """Start a batch of episodes: keep the episode stream, reset any recurrent state."""
        self._rng = rng

    def _check(self, obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs, dtype=float)
        if obs.ndim < 1 or obs.shape[-1] != self.n_obs:
            raise ValueError(f"obs must have last dimension n_obs={self.n_obs}, got {obs.shape}")
        return obs

    def _extras(self, shape: tuple[int, ...], n: int) -> np.ndarray:
        """Fresh U(-1, 1) values of shape (*shape, n) from the episode stream."""
        if self._rng is None:
            raise RuntimeError("call reset(batch_shape, rng) before the first step")
        return self._rng.uniform(-1.0, 1.0, size=(*shape, n))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self._check(obs)

    def take(self, rows: np.ndarray) -> InputScheme:
        """This scheme for the individuals ``rows`` only (a copy; the episode stream shared)."""
        return copy.copy(self)


class PlainInputs(InputScheme):
    """The observations unchanged."""


class RandomInputs(InputScheme):
    """Observations followed by n_inputs - n_obs uniform random extras, new at every step."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = self._check(obs)
        extra = self._extras(obs.shape[:-1], self.n_inputs - self.n_obs)
        return np.concatenate([obs, extra], axis=-1)


class _EsnScheme(InputScheme):
    """A scheme driving an echo state network: its state restarts with each batch of episodes
    and follows the rows kept."""

    def __init__(self, n_obs: int, n_inputs: int, esn: EchoStateNetwork) -> None:
        super().__init__(n_obs, n_inputs)
        self.esn = esn

    def reset(self, batch_shape: tuple[int, ...], rng: np.random.Generator) -> None:
        super().reset(batch_shape, rng)
        self.esn.reset(tuple(batch_shape))  # x(0) = 0 at every episode start

    def take(self, rows: np.ndarray) -> Self:
        new = copy.copy(self)
        new.esn = self.esn.take(rows)
        return new


class EsnInputs(_EsnScheme):
    """ESN signals driven by the observations, optionally after the observations themselves."""

    def __init__(self, n_obs: int, n_inputs: int, esn: EchoStateNetwork, keep_obs: bool) -> None:
        super().__init__(n_obs, n_inputs, esn)
        self.keep_obs = keep_obs

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = self._check(obs)
        y = self.esn.step(obs)  # Eq. x(t) = tanh(W_in u(t) + W_res x(t-1)), y(t) = W_out x(t)
        return np.concatenate([obs, y], axis=-1) if self.keep_obs else y


class EsnReductionInputs(_EsnScheme):
    """``random`` inputs (raw_inputs in total) compressed by an ESN to n_inputs signals."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = self._check(obs)
        extra = self._extras(obs.shape[:-1], self.esn.n_inputs - self.n_obs)
        return self.esn.step(np.concatenate([obs, extra], axis=-1))


def _esn_params(scheme: str, given: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """Merge ``given`` into ``defaults``, failing on keys the scheme does not take."""
    unknown = sorted(set(given) - set(defaults))
    if unknown:
        allowed = ", ".join(sorted(defaults)) or "none"
        raise ValueError(f"unknown parameter(s) {unknown} for scheme {scheme!r} (takes: {allowed})")
    return {**defaults, **given}


def _build_esn(
    n_in: int, n_out: int, p: dict[str, Any], rng: np.random.Generator
) -> EchoStateNetwork:
    return EchoStateNetwork(
        n_in,
        _positive_int(p["reservoir"], "reservoir"),
        n_out,
        spectral_radius=p["spectral_radius"],
        connectivity=p["connectivity"],
        input_scaling=p["input_scaling"],
        rng=rng,
    )


def check_input_scheme(name: str, n_obs: int, n_inputs: int, **esn_params: Any) -> dict[str, Any]:
    """Validate a scheme's sizes and parameters without building it; returns the ESN parameters.

    The config loader calls this when the workflow is parsed, so a bad combination fails there."""
    if name not in SCHEMES:
        raise ValueError(f"scheme must be one of {SCHEMES}, got {name!r}")
    n_obs = _positive_int(n_obs, "n_obs")
    n_inputs = _positive_int(n_inputs, "n_inputs")
    if name in ("plain", "random"):
        _esn_params(name, esn_params, {})
        if name == "plain" and n_inputs != n_obs:
            raise ValueError(f"n_inputs must equal n_obs={n_obs} for scheme 'plain', got {n_inputs}")
        if name == "random" and n_inputs < n_obs:
            raise ValueError(f"n_inputs must be >= n_obs={n_obs} for scheme 'random', got {n_inputs}")
        return {}
    if name == "esn_reduction":
        p = _esn_params(name, esn_params, _REDUCTION_DEFAULTS)
        if _positive_int(p["raw_inputs"], "raw_inputs") < n_obs:
            raise ValueError(f"raw_inputs must be >= n_obs={n_obs}, got {p['raw_inputs']}")
        return p
    p = _esn_params(name, esn_params, _ESN_DEFAULTS)
    if name == "esn_combined" and n_inputs <= n_obs:
        raise ValueError(f"n_inputs must be > n_obs={n_obs} for scheme 'esn_combined', got {n_inputs}")
    return p


def make_input_scheme(
    name: str, n_obs: int, n_inputs: int, rng: np.random.Generator, **esn_params: Any
) -> InputScheme:
    """Build the named scheme; ESN weights come from ``rng`` once (one draw per trial).

    ``esn_params``: ``reservoir``, ``spectral_radius``, ``connectivity``, ``input_scaling`` for
    the ESN schemes, plus ``raw_inputs`` for ``esn_reduction``; ``plain`` and ``random`` take none.
    """
    p = check_input_scheme(name, n_obs, n_inputs, **esn_params)
    if name == "plain":
        return PlainInputs(n_obs, n_inputs)
    if name == "random":
        return RandomInputs(n_obs, n_inputs)
    if name == "esn_combined":
        return EsnInputs(n_obs, n_inputs, _build_esn(n_obs, n_inputs - n_obs, p, rng), True)
    if name == "esn_only":
        return EsnInputs(n_obs, n_inputs, _build_esn(n_obs, n_inputs, p, rng), False)
    return EsnReductionInputs(n_obs, n_inputs, _build_esn(p["raw_inputs"], n_inputs, p, rng))


class Network(Protocol):
    """A compiled population: n_individuals networks evaluated in one call."""

    n_individuals: int

    def forward(self, x: np.ndarray) -> np.ndarray:
        """Map inputs (P, E, n_in) to outputs (P, E, n_out)."""


class InputPipeline:
    """A ``BatchController``: input scheme, then the population's batched forward pass."""

    def __init__(self, scheme: InputScheme, network: Network) -> None:
        self.scheme = scheme
        self.network = network
        self.n_individuals = int(network.n_individuals)

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        """Start ``n_episodes`` episodes per individual: the scheme's batch is (P, n_episodes)."""
        self.scheme.reset((self.n_individuals, n_episodes), rng)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.network.forward(self.scheme(obs))


class RowInputPipeline(InputPipeline):
    """An :class:`InputPipeline` that can drop individuals (``take``) mid-episode, so a task
    stops simulating (and drawing random extras for) individuals whose episodes are over."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.network(self.scheme(obs))

    def take(self, rows: np.ndarray) -> RowInputPipeline:
        """The individuals ``rows`` only: the scheme's state and the networks of those rows
        (a compiled population's rows through its flat plan, ``replication.nets.concat``)."""
        from replication.nets.concat import StackedPopulation

        net = self.network
        net = net.take(rows) if isinstance(net, RowSelectable) else StackedPopulation(net).take(rows)
        return RowInputPipeline(self.scheme.take(rows), net)


def pipeline(scheme: InputScheme, network: Network) -> InputPipeline:
    """The pipeline of ``scheme`` and ``network``; one that can drop rows for a compiled NEAT
    population (or any network with ``take``)."""
    from replication.nets.neat_compile import CompiledPopulation

    if isinstance(network, (RowSelectable, CompiledPopulation)):
        return RowInputPipeline(scheme, network)
    return InputPipeline(scheme, network)
