"""The batched numpy simulator against the pymunk reference, from the same snapshots."""

import numpy as np
import pytest
from scipy import stats

from replication.nets import ctrnn
from replication.references import robot_ball_pymunk as ref
from replication.tasks.robot_ball import physics as ph
from replication.tasks.robot_ball import task as rb

W = ph.World(ir_noise=0.0)  # noise off: both simulators see the same inputs
LAY = ctrnn.layout("ctrnn", 5, 2, 2)


def _genome(seed):
    return ctrnn.random_genomes(LAY, 1, np.random.default_rng(seed))


def _batched_trace(genome, snap, steps):
    ctrl = ctrnn.controller(genome, LAY)
    ctrl.reset(1)
    one = {k: np.asarray(v)[None] for k, v in snap.items()}
    r, b = ph.robot_from(one), ph.balls_from(one)
    out = []
    for _ in range(steps):
        obs = np.stack([ph.ir_reading(r, b["x"], b["y"], W, None), ph.pu_reading(r, W)], -1)
        s = np.clip(ctrl(obs[None]).reshape(2), -1, 1)
        ph.robot_step(r, s[:1], s[1:], W)
        ph.balls_step(b, W)
        out.append((r["x"][0], r["y"][0], r["phi"][0], np.stack([b["x"][0], b["y"][0]], -1)))
    return out


def test_same_trajectories_until_first_contact():
    snaps = ph.draw_snapshots(np.random.default_rng(11), 6, W)
    compared = 0
    for i in range(6):
        snap = {k: v[i] for k, v in snaps.items()}
        g = _genome(i)
        _, tr = ref.run_row(ctrnn.controller(g, LAY), [snap], W, 400, trace=True)
        mine = _batched_trace(g, snap, len(tr))
        v0 = np.stack([snap["bvx"], snap["bvy"]], -1)
        for t, ((_, x, y, phi, balls), (x2, y2, phi2, balls2)) in enumerate(zip(tr, mine)):
            straight = np.stack([snap["bx"], snap["by"]], -1) + (t + 1) * ph.DT * v0
            if not np.allclose(balls, straight, atol=1e-9):
                break  # the first contact (a bounce) in the reference
            # 1e-5: pymunk's wall is a 720-gon (up to 2e-5 m inside the circle), seen by the IR
            np.testing.assert_allclose([x, y, phi], [x2, y2, phi2], rtol=0, atol=1e-5)
            np.testing.assert_allclose(balls, balls2, atol=1e-9)
            compared += 1
    assert compared > 300


def test_same_fitness_distribution_over_many_snapshots():
    n, m, steps = 40, 2, 400
    c = rb.draw_matrix(np.random.default_rng(5), n, m, W)
    g = _genome(99)
    mine = rb.rollout(ctrnn.controller(np.repeat(g, 1, 0), LAY), c, np.random.default_rng(0), W,
                      max_steps=steps).returns[0]
    theirs = np.array([ref.run_row(ctrnn.controller(g, LAY),
                                   [{k: v[i, j] for k, v in c.items()} for j in range(m)], W, steps)[0]
                       for i in range(n)])
    assert stats.ks_2samp(mine, theirs).pvalue > 0.05
    assert abs(mine.mean() - theirs.mean()) < 0.1
    assert np.mean(np.abs(mine - theirs) < 1e-3) >= 0.5  # most rows end exactly alike


def test_the_reference_ir_reading_is_its_own_and_agrees():
    """The reference's scalar Eqs. A.1-A.2 (not production's ``ir_from_distances``) on random
    ray distances, contact and out-of-range ones included."""
    w = ph.World()
    rng = np.random.default_rng(0)
    for _ in range(2_000):
        d = rng.uniform(-0.01, 1.2 * w.ir_range, len(w.ray_angles()))
        d[rng.random(d.size) < 0.2] = np.inf
        assert ref.ir_reading(list(d), w) == pytest.approx(float(ph.ir_from_distances(d, w)), abs=1e-12)
