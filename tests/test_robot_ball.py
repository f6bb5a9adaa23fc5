"""Robot-ball physics against hand-computed cases; evaluation semantics; the gymnasium env."""

import gymnasium
import numpy as np
import pytest

from replication.nets import ctrnn
from replication.tasks.base import LinearController
from replication.tasks.robot_ball import physics as ph
from replication.tasks.robot_ball import task as rb


def test_motor_torque_hand_computed():
    k = 0.0333 / 0.62
    # at rest, |tau| >= f_c: Coulomb friction against the torque's sign, then gear x2
    assert ph.motor_torque(np.array(0.3), np.array(0.0)) == pytest.approx((k * 3.6 - 0.008) * 2)
    # saturates at T = 1
    assert ph.motor_torque(np.array(1.0), np.array(0.0)) == pytest.approx(1.0)
    # moving: back-EMF, Coulomb and viscous friction at omega_s = 2 * 5
    expect = (k * (0.5 * 12 - 0.0333 * 10) - 0.008 - 10 * 0.02) * 2
    assert ph.motor_torque(np.array(0.5), np.array(5.0)) == pytest.approx(expect)
    assert ph.motor_torque(np.array(-0.5), np.array(-5.0)) == pytest.approx(-expect)
    # at rest and below Coulomb friction: no torque
    assert ph.motor_torque(np.array(1e-4), np.array(0.0)) == 0.0


def _robot(x=0.0, y=0.0, phi=0.0):
    z = np.zeros(1)
    return {"x": z + x, "y": z + y, "phi": z + phi, "v": z.copy(), "omega": z.copy(),
            "wl": z.copy(), "wr": z.copy()}


def test_kinematics_straight_and_spin():
    w = ph.World()
    r = _robot(phi=0.3)
    ph.robot_step(r, np.array([0.3]), np.array([0.3]), w)
    force = (0.0333 / 0.62 * 3.6 - 0.008) * 2 / 0.1
    assert r["v"][0] == pytest.approx(0.01 * 2 * force / 3.0)
    assert r["omega"][0] == 0.0 and r["phi"][0] == 0.3
    assert r["x"][0] == pytest.approx(0.01 * r["v"][0] * np.cos(0.3))
    assert r["wl"][0] == r["wr"][0] == pytest.approx(r["v"][0] / 0.1)
    r = _robot()
    for _ in range(50):
        ph.robot_step(r, np.array([-0.4]), np.array([0.4]), w)
    assert r["x"][0] == pytest.approx(0.0, abs=1e-12) and r["y"][0] == pytest.approx(0.0, abs=1e-12)
    assert r["omega"][0] > 0 and r["phi"][0] > 0  # right wheel forward: counter-clockwise


def test_ray_geometry():
    w = ph.World()
    one = lambda v: np.array([v], float)  # noqa: E731
    ball = np.array([[1.0]]), np.array([[0.0]])
    assert ph.ray_distance(one(0), one(0), one(1), one(0), *ball, w)[0] == pytest.approx(0.8)
    assert ph.ray_distance(one(0), one(0), one(0), one(1), *ball, w)[0] == pytest.approx(2.0)  # wall
    assert ph.ray_distance(one(1.5), one(0.5), one(1), one(0), np.zeros((1, 0)), np.zeros((1, 0)), w)[0] \
        == pytest.approx(np.sqrt(4 - 0.25) - 1.5)
    assert ph.ray_distance(one(1.05), one(0), one(1), one(0), *ball, w)[0] == 0.0  # inside the ball
    assert ph.ray_distance(one(2.0), one(0), one(-1), one(0), *ball, w)[0] == pytest.approx(0.8)
    # a ray passing the ball at distance 0.2 + eps misses it
    assert ph.ray_distance(one(0), one(0.2001), one(1), one(0), *ball, w)[0] > 1.5
    # the reading: one central ray, d = 0.5 -> 0.03 / 0.25 + 0.1
    w1 = ph.World(ir_rays=1)
    assert ph.ir_from_distances(np.array([0.5]), w1) == pytest.approx(0.22)
    assert ph.ir_from_distances(np.array([0.05]), w1) == 1.0
    assert ph.ir_from_distances(np.array([1.2]), w1) == 0.0


def test_pu_sign_points_to_target():
    w = ph.World()
    r = _robot(x=1.0, phi=np.pi / 2)  # facing +y at (1, 0): the target is on the left
    assert ph.pu_reading(r, w)[0] > 0
    r = _robot(x=1.0, phi=-np.pi / 2)
    assert ph.pu_reading(r, w)[0] < 0


def _energy_momentum(b):
    return (b["vx"] ** 2 + b["vy"] ** 2).sum(-1), b["vx"].sum(-1), b["vy"].sum(-1)


def test_ball_collisions_conserve_momentum_and_energy():
    w = ph.World(arena_diameter=100.0)
    b = {"x": np.array([[-1.0, 1.0]]), "y": np.array([[0.0, 0.1]]),
         "vx": np.array([[0.5, -0.3]]), "vy": np.array([[0.0, 0.05]])}
    e0, px0, py0 = _energy_momentum(b)
    for _ in range(600):
        ph.balls_step(b, w)
    e1, px1, py1 = _energy_momentum(b)
    assert not np.allclose(b["vx"], [[0.5, -0.3]])  # they did collide
    np.testing.assert_allclose([e1, px1, py1], [e0, px0, py0], rtol=1e-12, atol=1e-12)
    # four balls in the real arena for 20 s: walls change momentum, never energy
    snaps = ph.draw_snapshots(np.random.default_rng(3), 50, ph.World())
    b = ph.balls_from(snaps)
    e0 = _energy_momentum(b)[0]
    for _ in range(2000):
        ph.balls_step(b, ph.World())
    np.testing.assert_allclose(_energy_momentum(b)[0], e0, rtol=1e-10)
    assert (np.hypot(b["x"], b["y"]) < 2.0 + 0.01).all()  # no ball escaped


def test_snapshots_are_valid():
    w = ph.World()
    s = ph.draw_snapshots(np.random.default_rng(0), 500, w)
    d_robot = np.hypot(s["x"], s["y"])
    assert (d_robot >= w.start_min_radius).all() and (d_robot + w.robot_radius < w.wall_radius).all()
    gap = np.hypot(s["bx"] - s["x"][:, None], s["by"] - s["y"][:, None])
    assert (gap > w.robot_radius + w.ball_radius).all()
    speed = np.hypot(s["bvx"], s["bvy"])
    assert ((speed >= 0.1) & (speed <= 0.5)).all()


def test_evaluate_semantics_and_determinism():
    lay = ctrnn.layout("ctrnn", 5, 2, 2)
    g = ctrnn.random_genomes(lay, 8, np.random.default_rng(0))
    a = rb.evaluate(ctrnn.controller(g, lay), np.random.default_rng(1), 3, snapshots=3, max_steps=300)
    b = rb.evaluate(ctrnn.controller(g, lay), np.random.default_rng(1), 3, snapshots=3, max_steps=300)
    np.testing.assert_array_equal(a.fitness, b.fitness)
    assert a.fitness.shape == (8,) and a.returns.shape == (8, 3)
    np.testing.assert_allclose(a.fitness, a.terms["touches"] + a.terms["distance"])
    np.testing.assert_allclose(a.terms["collisions"] + a.terms["timeouts"] + 0, 1 - (a.returns >= 3).mean(1))
    assert (a.fitness > 0).all() and (a.fitness <= 3).all()


def test_driving_straight_to_the_target_scores_touches():
    """A robot facing the centre with both motors forward touches it: f_i counts the touches."""
    w = ph.World(n_balls=0, ir_noise=0.0)
    c = {"x": np.full((2, 3), 1.5), "y": np.zeros((2, 3)), "phi": np.full((2, 3), np.pi),
         "bx": np.zeros((2, 3, 0)), "by": np.zeros((2, 3, 0)), "bvx": np.zeros((2, 3, 0)),
         "bvy": np.zeros((2, 3, 0))}
    fwd = LinearController(np.zeros((1, 2, 2)), np.full((1, 2), 0.5))
    ev = rb.rollout(fwd, c, np.random.default_rng(0), w, max_steps=1000)
    np.testing.assert_array_equal(ev.returns, [[3.0, 3.0]])
    back = LinearController(np.zeros((1, 2, 2)), np.full((1, 2), -0.5))
    ev = rb.rollout(back, c, np.random.default_rng(0), w, max_steps=1000)
    assert ev.terms["collisions"][0] == 1.0 and ev.fitness[0] == pytest.approx(np.exp(-0.5 * 1.8), abs=0.01)


class _NanController(LinearController):
    def __call__(self, obs):
        out = super().__call__(obs)
        out[0] = np.nan
        return out


def test_nan_state_scores_worst_and_is_counted():
    ctrl = _NanController(np.zeros((3, 2, 2)), np.full((3, 2), 0.2))
    ev = rb.evaluate(ctrl, np.random.default_rng(0), 2, snapshots=2, max_steps=50)
    assert ev.fitness[0] == 0.0 and ev.terms["nonfinite"][0] == 2
    assert ev.terms["nonfinite"][1:].sum() == 0 and (ev.fitness[1:] > 0).all()


@pytest.mark.parametrize("key,value", [("n_balls", -1), ("ball_radius", -0.1), ("ir_noise", -1.0),
                                       ("arena_diameter", 0.5), ("colour", 1), ("snapshots", 0)])
def test_bad_parameters_name_the_key(key, value):
    ctrl = LinearController(np.zeros((1, 2, 2)))
    with pytest.raises(ValueError, match=key):
        rb.evaluate(ctrl, np.random.default_rng(0), 1, max_steps=5, **{key: value})


def test_gymnasium_env_passes_check_env():
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(rb.ENV_ID, max_steps=100, snapshots=2)
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=0)
    total = 0.0
    for _ in range(300):
        obs, rew, term, trunc, _ = env.step(np.array([0.2, 0.25], np.float32))
        total += rew
        if term:
            break
    assert term and 0 < total <= 2
