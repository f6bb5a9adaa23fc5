"""BatchCmaes against Hansen's reference implementation (pycma's ``purecma``) on the same samples."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from cma.more_algorithms import purecma

from replication.algorithms.batch_cmaes import BatchCmaes, Parameters


def _ellipsoid(x: np.ndarray) -> np.ndarray:
    n = x.shape[-1]
    return (10.0 ** (3 * np.arange(n) / max(n - 1, 1)) * x ** 2).sum(axis=-1)


@pytest.mark.parametrize("N", [1, 3, 15, 41])
def test_parameters_are_purecmas(N):
    ref = purecma.CMAESParameters(N)
    p = Parameters.of(N)
    assert (p.lam, p.mu) == (ref.lam, ref.mu)
    np.testing.assert_allclose(p.weights, ref.weights[:ref.mu], rtol=1e-15)
    for name in ("mueff", "cc", "cs", "c1", "cmu", "damps", "lazy_gap_evals"):
        assert getattr(p, name) == pytest.approx(getattr(ref, name), rel=1e-14), name


@pytest.mark.parametrize("N", [2, 6, 15])
def test_every_state_variable_follows_purecma_on_the_same_samples(N):
    """Three runs in one batch, each told what purecma is told; mean, sigma, paths and C agree
    after every iteration (purecma decomposes C in ``ask``, called here before its ``tell``)."""
    rng = np.random.default_rng(N)
    x0 = rng.normal(size=(3, N))
    batch = BatchCmaes(x0, 0.7)
    refs = [purecma.CMAES(list(x), 0.7) for x in x0]
    for _ in range(120):
        X = batch.ask(rng)
        f = _ellipsoid(X)
        batch.tell(f)
        for k, es in enumerate(refs):
            es.C.update_eigensystem(es.counteval, es.params.lazy_gap_evals)
            es.tell([list(x) for x in X[k]], list(f[k]))
            np.testing.assert_allclose(batch.mean[k], es.xmean, rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(batch.sigma[k], es.sigma, rtol=1e-9)
            np.testing.assert_allclose(batch.ps[k], es.ps, rtol=1e-8, atol=1e-10)
            np.testing.assert_allclose(batch.pc[k], es.pc, rtol=1e-8, atol=1e-12)
            np.testing.assert_allclose(batch.C[k], np.array(es.C), rtol=1e-8, atol=1e-12)
    assert (_ellipsoid(batch.mean) < 1e-3 * _ellipsoid(x0)).all()  # it optimises


def test_scales_are_a_fixed_coordinate_transform():
    """With ``scales`` s, the run is the unscaled run in y = x / s (pycma's CMA_stds)."""
    rng = np.random.default_rng(1)
    x0, s = rng.normal(size=(2, 5)), rng.uniform(0.1, 2.0, size=(2, 5))
    scaled, plain = BatchCmaes(x0, 0.5, scales=s), BatchCmaes(x0 / s, 0.5)
    r1, r2 = np.random.default_rng(2), np.random.default_rng(2)
    for _ in range(30):
        X, Y = scaled.ask(r1), plain.ask(r2)
        assert np.array_equal(X, Y * s[:, None, :])
        scaled.tell(_ellipsoid(X))
        plain.tell(_ellipsoid(Y * s[:, None, :]))
    np.testing.assert_allclose(scaled.stds, plain.stds * s, rtol=1e-15)


def test_take_keeps_the_rows_state_mid_iteration():
    rng = np.random.default_rng(3)
    full = BatchCmaes(rng.normal(size=(4, 6)), 0.5)
    for _ in range(7):
        full.tell(_ellipsoid(full.ask(rng)))
    X = full.ask(rng)
    part = full.take(np.array([True, False, True, False]))
    full.tell(_ellipsoid(X))
    part.tell(_ellipsoid(X[[0, 2]]))
    for name in ("mean", "sigma", "ps", "pc", "C", "counteval"):
        assert np.array_equal(getattr(part, name), getattr(full, name)[[0, 2]]), name


def test_stop_rules_and_pickled_resume():
    rng = np.random.default_rng(4)
    es = BatchCmaes(rng.normal(size=(2, 3)), 0.5, min_std=1e-3, max_iterations=400)
    for _ in range(20):
        es.tell(_ellipsoid(es.ask(rng)))
    assert not es.stop().any()
    copy, rng_copy = pickle.loads(pickle.dumps((es, rng)))
    while not es.stop().all():
        es.tell(_ellipsoid(es.ask(rng)))
    assert (es.stds.max(axis=1) < 1e-3).all() and (es.iterations < 400).all()
    while not copy.stop().all():
        copy.tell(_ellipsoid(copy.ask(rng_copy)))
    assert np.array_equal(copy.mean, es.mean) and np.array_equal(copy.C, es.C)
    capped = BatchCmaes(np.zeros((1, 2)), 0.5, max_iterations=3)
    for _ in range(3):
        assert not capped.stop()[0]
        capped.tell(_ellipsoid(capped.ask(rng)))
    assert capped.stop()[0]


def test_a_covariance_that_is_no_longer_positive_definite_stops_its_run():
    """purecma raises; here the run with a non-positive eigenvalue is stopped (condition inf)."""
    rng = np.random.default_rng(5)
    es = BatchCmaes(rng.normal(size=(2, 3)), 0.5)
    es.tell(_ellipsoid(es.ask(rng)))
    es.C[1] = -np.eye(3)
    es.counteval[:] = es.updated_eval + es.params.lazy_gap_evals + 1  # decompose at the next ask
    es.ask(rng)
    assert es.stop().tolist() == [False, True]


def test_bad_inputs_are_refused():
    with pytest.raises(ValueError, match="dimension"):
        BatchCmaes(np.zeros((2, 0)), 0.5)
    with pytest.raises(ValueError, match="scales"):
        BatchCmaes(np.zeros((2, 3)), 0.5, scales=np.zeros((2, 3)))
    es = BatchCmaes(np.zeros((2, 3)), 0.5)
    with pytest.raises(RuntimeError):
        es.tell(np.zeros((2, es.params.lam)))
    es.ask(np.random.default_rng(0))
    with pytest.raises(ValueError, match="shape"):
        es.tell(np.zeros((2, 1)))
