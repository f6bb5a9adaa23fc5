"""SANE's network: one hidden layer built from neuron genes, a whole population per call.

A neuron gene is L (label, weight) pairs (Moriarty & Miikkulainen 1996): label < n_in is a
link from input ``label`` into the neuron, otherwise a link from the neuron to output
``label - n_in``. A network is the hidden layer named by a blueprint's neuron pointers; the
study's network (an Encog BasicNetwork) has no bias and the logistic sigmoid f(z) = 1/(1+e^-z)
(Eq. (2) of the study) on hidden and output nodes. Links a neuron does not name are absent.
Repeated labels within a neuron are not allowed (the operators keep them unique).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def sigmoid(z: np.ndarray) -> np.ndarray:
    """Logistic sigmoid, Eq. (2) (overflow-safe)."""
    return 0.5 * (1.0 + np.tanh(0.5 * z))


def decode(labels: np.ndarray, weights: np.ndarray, blueprints: np.ndarray, n_in: int, n_out: int
           ) -> tuple[np.ndarray, np.ndarray]:
    """Dense weights of every blueprint's network.

    labels, weights: (N, L) neuron genes; blueprints: (P, H) neuron indices. Returns
    ``w_in`` (P, H, n_in) and ``w_out`` (P, n_out, H).
    """
    n_pop, n_hidden = blueprints.shape
    lab = labels[blueprints]  # (P, H, L)
    wt = weights[blueprints]
    dense = np.zeros((n_pop, n_hidden, n_in + n_out))
    p_idx, h_idx, _ = np.indices(lab.shape)
    dense[p_idx, h_idx, lab] = wt
    return dense[..., :n_in], np.swapaxes(dense[..., n_in:], 1, 2)


@dataclass
class LayeredPopulation:
    """A batched controller (tasks/base.BatchController) of P one-hidden-layer networks."""

    w_in: np.ndarray  # (P, H, n_in)
    w_out: np.ndarray  # (P, n_out, H)

    @property
    def n_individuals(self) -> int:
        return self.w_in.shape[0]

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        """Feed-forward and stateless: nothing to reset."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """obs (P, E, n_in) -> outputs (P, E, n_out) in (0, 1)."""
        hidden = sigmoid(np.matmul(obs, np.swapaxes(self.w_in, 1, 2)))
        return sigmoid(np.matmul(hidden, np.swapaxes(self.w_out, 1, 2)))

    def activate_one(self, p: int, x: np.ndarray) -> np.ndarray:
        """Reference forward pass of network ``p`` on one input vector, link by link."""
        n_hidden, n_in = self.w_in.shape[1:]
        h = [sigmoid(sum(self.w_in[p, j, i] * x[i] for i in range(n_in))) for j in range(n_hidden)]
        return np.array([sigmoid(sum(self.w_out[p, k, j] * h[j] for j in range(n_hidden)))
                         for k in range(self.w_out.shape[1])])
