"""Networks of one fixed shape whose weights are a flat vector: linear, or one hidden tanh layer.

A population of P such networks is P weight vectors; ``FixedNetworks`` evaluates all of them on
observations ``(P, E, n_in)`` with two batched matrix products. Layout of one vector (row-major):

    hidden = 0:  W (n_out, n_in), b (n_out)                  out = act(W x + b)
    hidden = h:  W1 (h, n_in), b1 (h), W2 (n_out, h), b2 (n_out)
                                                             out = act(W2 tanh(W1 x + b1) + b2)
"""

from __future__ import annotations

import numpy as np

OUTPUT_ACTIVATIONS = ("identity", "tanh")


def n_params(n_in: int, n_hidden: int, n_out: int) -> int:
    """Length of one weight vector."""
    if n_hidden == 0:
        return n_out * (n_in + 1)
    return n_hidden * (n_in + 1) + n_out * (n_hidden + 1)


def n_connections(n_in: int, n_hidden: int, n_out: int) -> int:
    """Weights between neurons (biases not counted), as NEAT counts connections."""
    return n_out * n_in if n_hidden == 0 else n_hidden * n_in + n_out * n_hidden


class FixedNetworks:
    """P fixed-shape networks (``BatchController``): stateless, one forward pass per call."""

    def __init__(self, params: np.ndarray, n_in: int, n_hidden: int, n_out: int,
                 output_activation: str = "identity") -> None:
        params = np.atleast_2d(np.asarray(params, dtype=np.float64))
        if params.shape[1] != n_params(n_in, n_hidden, n_out):
            raise ValueError(f"weight vectors of length {n_params(n_in, n_hidden, n_out)} expected "
                             f"for {n_in}-{n_hidden}-{n_out}, got {params.shape[1]}")
        if output_activation not in OUTPUT_ACTIVATIONS:
            raise ValueError(f"output_activation must be one of {OUTPUT_ACTIVATIONS}, "
                             f"got {output_activation!r}")
        self.n_in, self.n_hidden, self.n_out = n_in, n_hidden, n_out
        self.output_activation = output_activation
        p, k = params.shape[0], 0
        self.layers: list[tuple[np.ndarray, np.ndarray]] = []
        sizes = [n_in, n_out] if n_hidden == 0 else [n_in, n_hidden, n_out]
        for a, b in zip(sizes[:-1], sizes[1:]):
            w = params[:, k:k + a * b].reshape(p, b, a)
            k += a * b
            self.layers.append((w, params[:, k:k + b]))
            k += b

    @property
    def n_individuals(self) -> int:
        """Number of networks P."""
        return self.layers[0][0].shape[0]

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        """Stateless: nothing to reset."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Outputs ``(P, E, n_out)`` for observations ``(P, E, n_in)``."""
        x = np.asarray(obs, dtype=np.float64)
        if x.ndim != 3 or x.shape[0] != self.n_individuals or x.shape[2] != self.n_in:
            raise ValueError(f"inputs must have shape (P={self.n_individuals}, E, {self.n_in}), "
                             f"got {x.shape}")
        for i, (w, b) in enumerate(self.layers):
            x = np.matmul(x, w.transpose(0, 2, 1)) + b[:, None, :]
            if i < len(self.layers) - 1:
                x = np.tanh(x)
        return np.tanh(x) if self.output_activation == "tanh" else x
