"""Many independent CMA-ES runs of one dimension, updated as arrays (ask/tell over a run axis).

Hansen, N. (2016), "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772 (the equations
below); Hansen & Ostermeier (2001), Evol. Comput. 9(2). The update is that of Hansen's own
minimal reference implementation, ``cma.more_algorithms.purecma`` (shipped with pycma): the
(mu/mu_w, lambda)-CMA-ES with positive recombination weights, cumulative step-size adaptation
(the squared-norm form), rank-one and rank-mu covariance updates, the hsig stall of the rank-one
path, and the lazy eigendecomposition every ``lazy_gap_evals`` evaluations. What this module
adds is a leading run axis: ``K`` runs of dimension ``N`` are ``(K, ...)`` arrays, so one
``ask`` / ``tell`` costs a few numpy calls whatever ``K`` is (pycma's object costs about 1 ms
of Python per run and iteration). ``tests/test_batch_cmaes.py`` checks every state variable
against purecma's ``CMAES.tell`` on the same samples.

Two additions for EANT2 (Siebel & Sommer 2007, Sec. 3.3.2):

* per-coordinate initial steps ``scales`` (pycma's ``CMA_stds``): the ES runs in the scaled
  coordinates ``y = x / scales``, so a coordinate's standard deviation is
  ``sigma * scales_i * sqrt(C_ii)``;
* ``stop`` per run: the largest standard deviation below ``min_std``, ``max_iterations``
  iterations, or a condition number of C above 1e14 (purecma's ``condition``), or a C that is
  no longer positive definite (purecma raises); purecma's flat fitness stop (``tolfun``) is
  left out, as in the pycma path (the budget decides).

Randomness: ``ask(rng)`` draws the ``(K, lambda, N)`` standard normals in one call from the
Generator it is given; the state is plain arrays, so it pickles and resumes bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MAX_CONDITION = 1e14  # purecma's stop 'condition'


@dataclass(frozen=True)
class Parameters:
    """purecma's ``CMAESParameters`` for dimension ``N`` (default population 4 + int(3 ln N))."""

    N: int
    lam: int
    mu: int
    weights: np.ndarray  # (mu,) positive, summing to 1
    mueff: float
    cc: float
    cs: float
    c1: float
    cmu: float
    damps: float
    lazy_gap_evals: float

    @classmethod
    def of(cls, N: int, popsize: int | None = None) -> Parameters:
        if N < 1:
            raise ValueError(f"CMA-ES needs dimension >= 1, got {N}")
        lam = popsize if popsize is not None else 4 + int(3 * math.log(N))
        mu = lam // 2
        raw = [math.log(lam / 2 + 0.5) - math.log(i + 1) for i in range(mu)]
        w = np.array([r / sum(raw) for r in raw])
        mueff = sum(w) ** 2 / sum(w ** 2)
        cc = (4 + mueff / N) / (N + 4 + 2 * mueff / N)
        cs = (mueff + 2) / (N + mueff + 5)
        c1 = 2 / ((N + 1.3) ** 2 + mueff)
        cmu = min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((N + 2) ** 2 + mueff))
        damps = 2 * mueff / lam + 0.3 + cs
        lazy = 0.5 * N * lam * (c1 + cmu) ** -1 / N ** 2
        return cls(N, lam, mu, w, float(mueff), cc, cs, c1, cmu, damps, lazy)


class BatchCmaes:
    """``K`` CMA-ES runs of dimension ``N``: explicit array state, ask/tell (minimising)."""

    def __init__(self, x0: np.ndarray, sigma0: float, scales: np.ndarray | None = None,
                 popsize: int | None = None, min_std: float = 0.0,
                 max_iterations: int | None = None) -> None:
        x0 = np.atleast_2d(np.asarray(x0, dtype=float))
        K, N = x0.shape
        self.params = Parameters.of(N, popsize)
        self.scales = np.ones((K, N)) if scales is None else np.array(scales, dtype=float)
        if self.scales.shape != (K, N) or not (self.scales > 0).all():
            raise ValueError(f"scales must be positive with shape {(K, N)}")
        self.min_std, self.max_iterations = float(min_std), max_iterations
        self.mean = x0 / self.scales  # in the scaled coordinates y = x / scales
        self.sigma = np.full(K, float(sigma0))
        self.pc = np.zeros((K, N))
        self.ps = np.zeros((K, N))
        self.C = np.broadcast_to(np.eye(N), (K, N, N)).copy()
        self.eigenbasis = self.C.copy()  # B: C = B diag(eigenvalues) B^T
        self.eigenvalues = np.ones((K, N))
        self.invsqrt = self.C.copy()  # C^(-1/2)
        self.updated_eval = np.zeros(K)
        self.counteval = np.zeros(K)
        self.iterations = np.zeros(K, dtype=int)
        self.degenerate = np.zeros(K, dtype=bool)  # C had an eigenvalue <= 0
        self._asked: np.ndarray | None = None  # the last samples, scaled coordinates

    @property
    def n_runs(self) -> int:
        return len(self.sigma)

    def take(self, rows: np.ndarray) -> BatchCmaes:
        """The runs ``rows`` (indices or a mask) as a new batch (finished runs are dropped)."""
        new = object.__new__(BatchCmaes)
        new.params, new.min_std, new.max_iterations = self.params, self.min_std, self.max_iterations
        for name in ("scales", "mean", "sigma", "pc", "ps", "C", "eigenbasis", "eigenvalues",
                     "invsqrt", "updated_eval", "counteval", "iterations", "degenerate"):
            setattr(new, name, getattr(self, name)[rows].copy())
        new._asked = None if self._asked is None else self._asked[rows].copy()
        return new

    def _update_eigensystem(self) -> None:
        """Decompose C of the runs past their lazy gap (purecma's ``update_eigensystem``)."""
        due = self.counteval > self.updated_eval + self.params.lazy_gap_evals
        if not due.any():
            return
        C = self.C[due]
        C = (C + np.swapaxes(C, 1, 2)) / 2  # purecma's _enforce_symmetry
        self.C[due] = C
        vals, vecs = np.linalg.eigh(C)
        self.degenerate[due] |= (vals <= 0).any(axis=1)  # purecma raises; here the run stops
        vals = np.where(vals > 0, vals, np.finfo(float).tiny)  # and samples stay finite until then
        self.eigenvalues[due], self.eigenbasis[due] = vals, vecs
        self.invsqrt[due] = (vecs / np.sqrt(vals)[:, None, :]) @ np.swapaxes(vecs, 1, 2)
        self.updated_eval[due] = self.counteval[due]

    def ask(self, rng: np.random.Generator) -> np.ndarray:
        """``(K, lambda, N)`` candidates m + sigma B D z, z ~ N(0, I), in the original coordinates."""
        self._update_eigensystem()
        z = rng.standard_normal((self.n_runs, self.params.lam, self.params.N))
        d = self.sigma[:, None] * np.sqrt(self.eigenvalues)  # sigma D
        y = (z * d[:, None, :]) @ np.swapaxes(self.eigenbasis, 1, 2)  # B (sigma D z), row-wise
        self._asked = self.mean[:, None, :] + y
        return self._asked * self.scales[:, None, :]

    def tell(self, f: np.ndarray) -> None:
        """Update every run from the function values ``f`` (K, lambda) of the last ``ask`` (minimised)."""
        if self._asked is None:
            raise RuntimeError("tell() without ask()")
        p, N = self.params, self.params.N
        f = np.asarray(f, dtype=float)
        if f.shape != self._asked.shape[:2]:
            raise ValueError(f"f must have shape {self._asked.shape[:2]}, got {f.shape}")
        self.counteval += p.lam
        self.iterations += 1
        order = np.argsort(f, axis=1, kind="stable")
        arx = np.take_along_axis(self._asked, order[:, :, None], axis=1)  # sorted, best first
        xold = self.mean
        self.mean = np.einsum("m,kmn->kn", p.weights, arx[:, :p.mu])  # Eq. (41)
        y = self.mean - xold
        z = np.einsum("kij,kj->ki", self.invsqrt, y)  # C^(-1/2) (m' - m)
        csn = math.sqrt(p.cs * (2 - p.cs) * p.mueff) / self.sigma
        self.ps = (1 - p.cs) * self.ps + csn[:, None] * z  # Eq. (43)
        ccn = math.sqrt(p.cc * (2 - p.cc) * p.mueff) / self.sigma
        hsig = ((self.ps ** 2).sum(axis=1) / N / (1 - (1 - p.cs) ** (2 * self.counteval / p.lam))
                < 2 + 4.0 / (N + 1))  # the rank-one stall while ps is long
        self.pc = (1 - p.cc) * self.pc + (ccn * hsig)[:, None] * y  # Eq. (45)
        c1a = p.c1 * (1 - (1 - hsig ** 2) * p.cc * (2 - p.cc))
        self.C *= (1 - c1a - p.cmu * p.weights.sum())[:, None, None]  # Eq. (47)
        self.C += p.c1 * self.pc[:, :, None] * self.pc[:, None, :]  # rank-one
        dx = arx[:, :p.mu] - xold[:, None, :]
        wdx = dx * (p.weights * p.cmu)[None, :, None] / (self.sigma ** 2)[:, None, None]
        self.C += np.swapaxes(wdx, 1, 2) @ dx  # rank-mu: sum_k w_k cmu dx_k dx_k^T / sigma^2
        cn = p.cs / p.damps
        self.sigma = self.sigma * np.exp(np.minimum(1, cn * ((self.ps ** 2).sum(axis=1) / N - 1) / 2))  # Eq. (44), squared form
        self._asked = None

    @property
    def stds(self) -> np.ndarray:
        """(K, N) standard deviations per coordinate, original coordinates."""
        return self.sigma[:, None] * self.scales * np.sqrt(np.einsum("kii->ki", self.C))

    def stop(self) -> np.ndarray:
        """(K,) bool: a run is done (module docstring)."""
        cond = self.eigenvalues.max(axis=1) / self.eigenvalues.min(axis=1)
        done = (self.stds.max(axis=1) < self.min_std) | (cond > MAX_CONDITION) | self.degenerate
        if self.max_iterations is not None:
            done |= self.iterations >= self.max_iterations
        return done
