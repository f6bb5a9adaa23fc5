"""A batched, untrained echo state network (ESN) used as an input pre-processor for NEAT.

Source: Villa, "Exploring NEAT: Convergence, Performance Analysis and Input Reduction with Echo
State Networks", section II ("ESN") and V ("Results"); the model is Jaeger's echo state network
(H. Jaeger, "The 'echo state' approach to analysing and training recurrent neural networks",
GMD Report 148, 2001). The text's equations are

    x(t) = f(W_in u(t) + W_res x(t-1)),   f = tanh          (state transition)
    y(t) = W_out x(t)                                        (read-out)

with a sparse reservoir W_res (connectivity 0.1) rescaled to spectral radius 0.9. The study does
not train the ESN ("only as a tool to create signals related to the environment output"), so
W_out is a fixed random read-out here: every weight is drawn once from the given generator and
never changes. Weights: W_in ~ U(-1, 1) * input_scaling, nonzero W_res entries ~ U(-1, 1),
W_out ~ U(-1, 1). The text's third equation, W'_res = W_res + W_in W_out, describes output
feedback of a trained ESN; with no training and no feedback it does not apply. The state is
batched: any leading batch shape, e.g. (P, E) for P individuals playing E episodes, each with its
own reservoir state but the same weights.
"""

from __future__ import annotations

import copy
import numbers

import numpy as np

_MAX_REDRAWS = 1000
_MIN_RADIUS = 1e-8


def _positive_int(value: object, name: str) -> int:
    """Return ``value`` as an int, or raise ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value <= 0:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def spectral_radius_of(matrix: np.ndarray) -> float:
    """Largest absolute eigenvalue rho(A) of a square matrix (numpy.linalg.eigvals)."""
    return float(np.max(np.abs(np.linalg.eigvals(matrix))))  # Eq. rho(A) = max_i |lambda_i|


def sparse_reservoir(
    n_reservoir: int, connectivity: float, spectral_radius: float, rng: np.random.Generator
) -> np.ndarray:
    """Draw a sparse reservoir matrix with density ``connectivity`` and the given spectral radius.

    Each entry is nonzero with probability ``connectivity`` (values U(-1, 1)); a row left empty
    gets one nonzero entry in a random column so that every neuron is driven by the reservoir.
    Small sparse reservoirs are often nilpotent (all eigenvalues 0, e.g. a strictly triangular
    pattern): such a draw cannot be rescaled and is redrawn.
    """
    for _ in range(_MAX_REDRAWS):
        mask = rng.random((n_reservoir, n_reservoir)) < connectivity
        empty = np.flatnonzero(~mask.any(axis=1))
        mask[empty, rng.integers(0, n_reservoir, size=empty.size)] = True
        w = np.where(mask, rng.uniform(-1.0, 1.0, size=(n_reservoir, n_reservoir)), 0.0)
        rho = spectral_radius_of(w)
        if rho > _MIN_RADIUS:
            return w * (spectral_radius / rho)  # Eq. W_res <- W_res * rho_target / rho(W_res)
    raise RuntimeError(
        f"could not draw a non-nilpotent reservoir of size {n_reservoir} with connectivity "
        f"{connectivity} in {_MAX_REDRAWS} attempts"
    )


class EchoStateNetwork:
    """Untrained ESN with a fixed random read-out, stepped on a batch of input vectors."""

    def __init__(
        self,
        n_inputs: int,
        n_reservoir: int,
        n_outputs: int,
        spectral_radius: float = 0.9,
        connectivity: float = 0.1,
        input_scaling: float = 1.0,
        *,
        rng: np.random.Generator,
    ) -> None:
        self.n_inputs = _positive_int(n_inputs, "n_inputs")
        self.n_reservoir = _positive_int(n_reservoir, "n_reservoir")
        self.n_outputs = _positive_int(n_outputs, "n_outputs")
        if not np.isfinite(spectral_radius) or spectral_radius <= 0:
            raise ValueError(f"spectral_radius must be > 0, got {spectral_radius!r}")
        if not (0.0 < connectivity <= 1.0):
            raise ValueError(f"connectivity must lie in (0, 1], got {connectivity!r}")
        if not np.isfinite(input_scaling) or input_scaling <= 0:
            raise ValueError(f"input_scaling must be > 0, got {input_scaling!r}")
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        self.spectral_radius = float(spectral_radius)
        self.connectivity = float(connectivity)
        self.input_scaling = float(input_scaling)
        # Draw order is fixed (W_in, W_res, W_out) so a seed always gives the same network.
        self.w_in = rng.uniform(-1.0, 1.0, size=(self.n_reservoir, self.n_inputs)) * input_scaling
        self.w_res = sparse_reservoir(self.n_reservoir, connectivity, spectral_radius, rng)
        self.w_out = rng.uniform(-1.0, 1.0, size=(self.n_outputs, self.n_reservoir))
        # Transposed copies so that a batch (..., D) multiplies on the right in one matmul.
        self._w_in_t = np.ascontiguousarray(self.w_in.T)
        self._w_res_t = np.ascontiguousarray(self.w_res.T)
        self._w_out_t = np.ascontiguousarray(self.w_out.T)
        self.state: np.ndarray | None = None

    def reset(
        self, batch_shape: tuple[int, ...] | int = (), initial_state: np.ndarray | None = None
    ) -> None:
        """Set the reservoir state x(0) to zeros of shape (*batch_shape, n_reservoir).

        ``initial_state`` (broadcastable to that shape) replaces the zeros; the tests use it to
        check the echo state property from different starting points.
        """
        shape = (batch_shape,) if isinstance(batch_shape, numbers.Integral) else tuple(batch_shape)
        full = (*shape, self.n_reservoir)
        if initial_state is None:
            self.state = np.zeros(full)
        else:
            self.state = np.array(np.broadcast_to(np.asarray(initial_state, float), full))

    def take(self, rows: np.ndarray) -> EchoStateNetwork:
        """The same reservoir with the states of batch rows ``rows`` (axis 0) only (a copy)."""
        new = copy.copy(self)
        new.state = None if self.state is None else self.state[rows]
        return new

    def step(self, u: np.ndarray) -> np.ndarray:
        """Advance the state with input u(t) of shape (*batch, n_inputs); return y(t) (*batch, M).

        If ``reset`` was not called, the state starts at zeros of the input's batch shape.
        """
        u = np.asarray(u, dtype=float)
        if u.ndim == 0 or u.shape[-1] != self.n_inputs:
            raise ValueError(f"u must have last dimension n_inputs={self.n_inputs}, got {u.shape}")
        if self.state is None:
            self.reset(u.shape[:-1])
        if self.state.shape[:-1] != u.shape[:-1]:
            raise ValueError(
                f"batch shape of u {u.shape[:-1]} does not match the state's "
                f"{self.state.shape[:-1]}; call reset(batch_shape) first"
            )
        self.state = np.tanh(u @ self._w_in_t + self.state @ self._w_res_t)  # Eq. x(t)
        return self.state @ self._w_out_t  # Eq. y(t) = W_out x(t)
