"""Gathering world: the 1/2/3-pusher rule, the score on scripted episodes, faults scoring the
worst, batched = one world at a time, the gymnasium env, and bad parameters."""

from __future__ import annotations

import math

import gymnasium
import numpy as np
import pytest
from conftest import GATHERING_WORLD
from gymnasium.utils.env_checker import check_env

from replication.tasks.base import LinearController
from replication.tasks.gathering import task as gathering
from replication.tasks.gathering.env import ENV_ID, GatheringEnv, advance, rollout
from replication.tasks.gathering.world import BOX_SIZE, ROBOT_RADIUS, Arena, Layout, Worlds

ARENA = Arena(10.0, 5.0, 2.0)


def _pushers(kind: int, n: int, box_xy=(5.0, 6.0)) -> Layout:
    """A box of ``kind`` and ``n`` robots in a row on its north side, facing it (south)."""
    half = BOX_SIZE[kind] / 2
    xs = box_xy[0] + (np.arange(n) - (n - 1) / 2) * 0.32
    robots = np.array([[x, box_xy[1] + half + ROBOT_RADIUS + 0.02, -math.pi / 2] for x in xs])
    far = np.array([[1.0, 9.0, 0.0]])  # one far small resource, so the episode does not end
    boxes = np.vstack([[box_xy[0], box_xy[1], 0.0], far])
    return Layout(robots=robots, boxes=boxes, kinds=np.array([kind, 0]), trash=np.array([False, False]))


def _hold(ws: Worlds) -> np.ndarray:
    return np.full((ws.shape[0], ws.shape[1], 2), 0.5)  # network output 0.5 = wheels at rest


def _box_travel(kind: int, n: int, steps: int = 60) -> float:
    ws = Worlds([_pushers(kind, n)], ARENA, wait_steps=10_000)
    start = ws.bpos[0, 0].copy()
    for _ in range(steps):
        advance(ws, _hold(ws))
    assert (ws.attached[0] == 0).sum() == min(n, kind + 1)  # the robots gripped the box
    return float(np.hypot(*(ws.bpos[0, 0] - start)))


@pytest.mark.parametrize("kind, n, moves", [(0, 1, True), (1, 1, False), (1, 2, True),
                                            (2, 1, False), (2, 2, False), (2, 3, True)])
def test_pusher_rule(kind, n, moves):
    travel = _box_travel(kind, n)
    assert (travel > 0.3) if moves else (travel < 0.01), travel


def test_unattached_robot_cannot_shove_a_medium_box():
    lay = _pushers(1, 1)
    ws = Worlds([lay], ARENA, wait_steps=10_000)
    ws.cooldown[:] = 10_000  # never grips
    start = ws.bpos[0, 0].copy()
    for _ in range(50):
        advance(ws, np.ones((1, 1, 2)))  # full speed ahead into the box
    assert np.hypot(*(ws.bpos[0, 0] - start)) < 0.01


def test_waiting_robot_lets_go_after_wait_steps():
    ws = Worlds([_pushers(1, 1)], ARENA, wait_steps=5)
    for _ in range(3):
        advance(ws, _hold(ws))
    assert ws.attached[0, 0] == 0
    for _ in range(5):
        advance(ws, _hold(ws))
    assert ws.attached[0, 0] == -1 and ws.cooldown[0, 0] > 0


def _constant(value: float):
    return lambda obs: np.full(obs.shape[:-1] + (2,), value)


def test_score_of_a_scripted_collection():
    """One robot brings the only resource home: score = 100 + 20 (1 - t_end / T), Eq. (S)."""
    lay = _pushers(0, 1, box_xy=(5.0, 3.0))
    lay = Layout(lay.robots, lay.boxes[:1], lay.kinds[:1], lay.trash[:1])
    T = 200
    res = rollout(_constant(0.5), [lay], ARENA, 30, T)
    assert res["resources_home"][0] == 1
    t_end = res["steps"]
    assert t_end < T
    assert res["score"][0] == pytest.approx(100.0 + 20.0 * (1 - t_end / T))
    assert res["efficiency"][0] == pytest.approx(100.0)


def test_trash_brought_home_costs_its_value():
    lay = _pushers(0, 1, box_xy=(5.0, 3.0))
    lay = Layout(lay.robots, lay.boxes, lay.kinds, np.array([True, False]))  # the pushed box is trash
    res = rollout(_constant(0.5), [lay], ARENA, 30, 150)
    assert res["trash_home"][0] == 1 and res["resources_home"][0] == 0
    assert res["score"][0] == pytest.approx(-100.0)  # -1 / V_res (= 1) x 100, no time bonus


def test_escape_and_nan_score_the_worst():
    lay = _pushers(0, 1)
    out = Layout(lay.robots, np.array([[5.0, 6.0, 0.0], [-3.0, 5.0, 0.0]]), lay.kinds,
                 np.array([False, True]))
    nan = Layout(lay.robots.copy(), lay.boxes.copy(), lay.kinds, np.array([False, True]))
    nan.robots[0, 0] = np.nan
    res = rollout(_constant(0.5), [out, nan], ARENA, 30, 20)
    assert res["escaped"].tolist() == [1.0, 0.0] and res["nonfinite"].tolist() == [0.0, 1.0]
    assert res["score"].tolist() == [-100.0, -100.0]  # worst: the trash home, no resource


def test_batched_equals_one_world_at_a_time():
    rng = np.random.default_rng(7)
    layouts = [gathering.random_layout(rng, ARENA, 4, ((8, 2), (4, 1), (0, 0))) for _ in range(3)]
    w = rng.normal(size=(3, 2, 11)) * 3

    def policy_for(idx):
        return lambda obs: 1 / (1 + np.exp(-np.einsum("wrj,wkj->wrk", obs, w[idx])))

    together = rollout(policy_for(slice(None)), layouts, ARENA, 30, 120)
    for i, lay in enumerate(layouts):
        alone = rollout(policy_for(slice(i, i + 1)), [lay], ARENA, 30, 120)
        for key in ("score", "resources_home", "trash_home"):
            assert alone[key][0] == together[key][i]


def test_evaluate_shapes_terms_and_determinism():
    w = np.random.default_rng(0).normal(size=(3, 2, 11))
    ctrl = LinearController(w)
    a = gathering.evaluate(ctrl, np.random.default_rng(1), 2, max_steps=40, environment=2)
    b = gathering.evaluate(ctrl, np.random.default_rng(1), 2, max_steps=40, environment=2)
    assert a.fitness.shape == (3,) and a.returns.shape == (3, 2)
    assert np.array_equal(a.returns, b.returns) and a.steps == b.steps == 3 * 2 * 40
    assert {"efficiency", "time_bonus", "escaped", "nonfinite", "resources_home"} <= set(a.terms)


def test_gym_env_passes_check_env_and_returns_the_score():
    env = gymnasium.make(ENV_ID, max_steps=30)
    check_env(env.unwrapped)
    env = GatheringEnv(max_steps=200)
    obs, _ = env.reset(seed=3)
    lay = _pushers(0, 1, box_xy=(5.0, 3.0))
    env.ws = Worlds([Layout(lay.robots, lay.boxes[:1], lay.kinds[:1], lay.trash[:1])], env.arena, 30)
    total, done = 0.0, False
    while not done:
        _, r, term, trunc, info = env.step(np.full((1, 2), 0.5))
        total += r
        done = term or trunc
    assert term and total == pytest.approx(info["score"]) and total > 100.0


@pytest.mark.parametrize("params, key", [({"objects": [1, -1, 0, 0, 0, 0]}, "objects"),
                                         ({"n_robots": 0}, "n_robots"), ({"colour": 1}, "colour"),
                                         ({"environment": 4}, "environment")])
def test_bad_parameters_name_the_key(params, key):
    with pytest.raises(ValueError, match=key):
        gathering.evaluate(LinearController(np.zeros((1, 2, 11))), np.random.default_rng(0), 1,
                           max_steps=5, **params)


def test_numpy_drive_matches_pymunk_point_forces():
    """Batched wheel forces, torque and lateral grip vs pymunk's own point-force and impulse
    calls, robot by robot (the reference loop), over 30 steps: in the pymunk reference world,
    whose drive code the production world shares (``tests/test_gathering_fast.py``)."""
    from replication.references.gathering import world as gw
    from replication.references.gathering.world import Worlds

    rng = np.random.default_rng(4)
    lay = gathering.random_layout(rng, ARENA, 5, ((2, 0), (0, 0), (0, 0)))
    fast, ref = Worlds([lay], ARENA, 30), Worlds([lay], ARENA, 30)
    for _ in range(30):
        wheels = rng.uniform(-1, 1, (1, 5, 2))
        fast.drive(wheels)
        for r, body in enumerate(ref.worlds[0].robots):
            head = np.array([math.cos(body.angle), math.sin(body.angle)])
            left = np.array([-head[1], head[0]])
            v = float(np.dot(body.velocity, head))
            f = [float(wheels[0, r, k] * gw.WHEEL_FMAX * gw.drive_ramp(np.array(v), wheels[0, r, k])) for k in (0, 1)]
            v_lat = float(np.dot(body.velocity, left))
            imp = gw.LATERAL_GAIN * float(np.clip(-gw.ROBOT_MASS * v_lat, -gw.LATERAL_CAP, gw.LATERAL_CAP))
            body.apply_impulse_at_world_point(tuple(imp * left), body.position)
            body.angular_velocity = body.angular_velocity * (1 - gw.ANGULAR_GAIN)
            body.apply_force_at_local_point((f[0], 0.0), (0.0, gw.WHEEL_OFFSET))
            body.apply_force_at_local_point((f[1], 0.0), (0.0, -gw.WHEEL_OFFSET))
        for ws in (fast, ref):
            ws.step()
            ws.read()
    assert np.allclose(fast.rpos, ref.rpos, atol=1e-9) and np.allclose(fast.rang, ref.rang, atol=1e-9)
    assert np.allclose(fast.rvel, ref.rvel, atol=1e-9)


def test_batch_read_and_write_reach_the_right_body_fields():
    """``Worlds.read`` and ``Worlds.drive`` go through ``pymunk.batch`` records: each column is
    the body field it is meant to be (pymunk 7.4 changed the record layout: ``batch_columns``);
    the pymunk reference world."""
    from replication.references.gathering import ReferenceWorlds as Worlds
    from replication.references.gathering import world as gw

    rng = np.random.default_rng(5)
    lay = gathering.random_layout(rng, ARENA, 3, ((2, 0), (1, 0), (0, 0)))
    ws = Worlds([lay], ARENA, 30)
    for _ in range(5):
        advance(ws, rng.uniform(0, 1, (1, 3, 2)))
    world = ws.worlds[0]
    for pos, ang, vel, om, bodies in ((ws.rpos, ws.rang, ws.rvel, ws.rom, world.robots),
                                      (ws.bpos, ws.bang, ws.bvel, ws.bom, world.boxes)):
        for i, body in enumerate(bodies):
            assert tuple(pos[0, i]) == tuple(body.position) and ang[0, i] == body.angle
            assert tuple(vel[0, i]) == tuple(body.velocity) and om[0, i] == body.angular_velocity
    ws.rvel[:], ws.rom[0] = 0.0, [0.1, 0.2, 0.3]  # at rest: full wheel force, no lateral impulse
    ws.bvel[0], ws.bom[0] = [[0.4, 0.5], [0.6, 0.7], [0.8, 0.9]], [1.1, 1.2, 1.3]
    wheels = np.array([[[0.5, -0.25], [1.0, 1.0], [-1.0, 0.75]]])
    ws.drive(wheels)
    f = wheels[0] * gw.WHEEL_FMAX
    for r, body in enumerate(world.robots):
        head = np.array([math.cos(ws.rang[0, r]), math.sin(ws.rang[0, r])])
        assert tuple(body.velocity) == (0.0, 0.0)
        assert math.isclose(body.angular_velocity, ws.rom[0, r] * (1 - gw.ANGULAR_GAIN))
        assert np.allclose(tuple(body.force), (f[r, 0] + f[r, 1]) * head, rtol=0, atol=1e-12)
        assert math.isclose(body.torque, gw.WHEEL_OFFSET * (f[r, 1] - f[r, 0]))
    for b, body in enumerate(world.boxes):
        assert tuple(body.velocity) == tuple(ws.bvel[0, b]) and body.angular_velocity == ws.bom[0, b]
        assert tuple(body.force) == (0.0, 0.0) and body.torque == 0.0

# the compiled world: see conftest.GATHERING_WORLD
pytestmark = [GATHERING_WORLD]


def test_the_reference_formulas_are_its_own_and_agree():
    """The reference writes the torque ramp, the homing rule, the rays and the sensor readings
    itself (it imports production's constants and data classes only): on random inputs, bit for
    bit the same as production's."""
    from replication.references.gathering import sensors as ref_sensors
    from replication.references.gathering import world as ref
    from replication.tasks.gathering import sensors as prod_sensors
    from replication.tasks.gathering import world as prod

    assert ref.drive_ramp is not prod.drive_ramp and ref.wheels_for_angle is not prod.wheels_for_angle
    rng = np.random.default_rng(0)
    theta = np.concatenate([rng.uniform(-np.pi, np.pi, 10_000), [0.0, -0.0, np.pi / 2, -np.pi / 2, np.pi]])
    assert np.array_equal(ref.wheels_for_angle(theta), prod.wheels_for_angle(theta))
    v = rng.uniform(-1, 1, (10_000, 1))
    u = np.concatenate([rng.uniform(-1, 1, (9_990, 2)), np.zeros((10, 2))])
    assert np.array_equal(ref.drive_ramp(v, u), prod.drive_ramp(v, u))
    d = np.concatenate([rng.uniform(-0.1, 5.0, 10_000), [0.0, 0.2, 4.0, np.inf]])
    for name in ("ir_reading", "us_reading"):
        assert getattr(ref_sensors, name) is not getattr(prod_sensors, name)
        assert np.array_equal(getattr(ref_sensors, name)(d), getattr(prod_sensors, name)(d)), name
    points, home = rng.uniform(-1, 11, (1_000, 2)), Arena().home
    assert np.array_equal(ref_sensors.floor_reading(points, home), prod_sensors.floor_reading(points, home))
    robots, needed = rng.integers(0, 6, 1_000).astype(float), rng.integers(0, 8, 1_000).astype(float)
    assert np.array_equal(ref_sensors.camera_reading(robots, needed), prod_sensors.camera_reading(robots, needed))
    rpos, rang = rng.uniform(0, 10, (3, 4, 2)), rng.uniform(-7, 7, (3, 4))
    fan = (prod_sensors.RAY_BEARING, prod_sensors.RAY_ANGLE)
    for a, b in zip(ref_sensors.rays(rpos, rang, *fan), prod_sensors.rays(rpos, rang, *fan)):
        assert np.array_equal(a, b)
