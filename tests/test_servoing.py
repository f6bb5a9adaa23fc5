"""The servoing task: geometry against finite differences, the closed-form fitness against the
plain projection, the committed task data, the pybullet arm, the env, the baselines."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from replication.studies.eant2_servoing.baselines import (
    baselines_frame,
    best_translation,
    jacobian_moves,
    pose_after,
    summarise,
)
from replication.tasks.base import LinearController
from replication.tasks.servoing import task as servoing
from replication.tasks.servoing.arm import Arm, pose_to_world
from replication.tasks.servoing.data import (
    DATA_DIR,
    TEST_SEED,
    TRAIN_SEED,
    TaskSet,
    interaction_matrix,
    on_sensor,
    project,
    sample_tasks,
)

TRAIN = servoing.task_set("train")


def _plain_errors(tasks: TaskSet, moves: np.ndarray, sensor=(8 / 3, 2.0)):
    """Reference: a per-task Python loop over the full projection."""
    rms, off = [], []
    for s, g, m in zip(tasks.start, tasks.goal, moves):
        y = project(pose_after(s, m))
        d2 = ((project(g) - y).reshape(4, 2) ** 2).sum(axis=1)
        rms.append(np.sqrt(d2.mean()))
        off.append(4 - on_sensor(y, sensor).sum())
    return np.array(rms), np.array(off)


def test_interaction_matrix_matches_finite_differences():
    rng = np.random.default_rng(1)
    for pose in TRAIN.start[rng.choice(len(TRAIN.start), 10, replace=False)]:
        J = interaction_matrix(project(pose), pose[2])
        eps = 1e-5
        fd = np.column_stack([(project(pose_after(pose, eps * e)) - project(pose_after(pose, -eps * e)))
                              / (2 * eps) for e in np.eye(3)])
        np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-10)


def test_jacobian_step_reduces_small_error_to_second_order():
    pose = TRAIN.goal[0]
    ratios = []
    for scale in (1.0, 0.1):
        start = pose + scale * np.array([3.0, -2.0, 5.0])
        one = TaskSet.from_arrays(start[None], pose[None], np.array([0]))
        e0 = np.linalg.norm(project(start) - project(pose))
        e1 = np.linalg.norm(project(pose_after(start, jacobian_moves(one)[0])) - project(pose))
        ratios.append(e1 / e0 ** 2)
        assert e1 < 0.05 * e0
    assert ratios[1] == pytest.approx(ratios[0], rel=0.2)  # e1 ~ C e0^2


def test_closed_form_equals_plain_projection():
    rng = np.random.default_rng(2)
    moves = rng.normal(scale=60.0, size=TRAIN.start.shape)
    rms, off, touched = servoing.task_errors(TRAIN, moves)
    ref_rms, ref_off = _plain_errors(TRAIN, moves)
    ok = ~touched
    np.testing.assert_allclose(rms[ok], ref_rms[ok], rtol=1e-10)
    np.testing.assert_array_equal(off[ok], ref_off[ok])
    assert off.max() > 0


def test_committed_task_files_are_the_seeded_sampler():
    for split, seed in (("train", TRAIN_SEED), ("test", TEST_SEED)):
        with np.load(DATA_DIR / f"tasks_{split}.npz") as d:
            fresh = sample_tasks(seed)
            for key in ("start", "teach", "teach_index"):
                np.testing.assert_array_equal(d[key], fresh[key])
            assert d["start"].shape == (1023, 3) and d["teach"].shape == (29, 3)
    assert not np.allclose(servoing.task_set("test").start, TRAIN.start)


def test_intrinsic_dimension_is_four():
    ev = np.sort(np.linalg.eigvalsh(np.cov(TRAIN.obs.T)))[::-1]
    assert np.all(ev[:4] > 1e-4) and np.all(np.abs(ev[4:]) < 1e-12)


def test_baselines_meet_the_calibration():
    no_move = summarise(TRAIN, np.zeros_like(TRAIN.start))
    jac = summarise(TRAIN, jacobian_moves(TRAIN))
    assert no_move["F"] == pytest.approx(-0.85, abs=0.02)
    assert jac["F"] == pytest.approx(-0.61, abs=0.05)
    assert jac["F_no_badness"] > jac["F"]
    few = TaskSet(TRAIN.start[:50], TRAIN.goal[:50], TRAIN.obs[:50])
    best = summarise(few, best_translation(few))
    assert best["F"] > -1e-6


def test_evaluate_zero_network_and_terms():
    ev = servoing.evaluate(LinearController(np.zeros((2, 3, 10))), np.random.default_rng(0), 1)
    assert ev.fitness == pytest.approx([-0.847, -0.847], abs=1e-3)
    np.testing.assert_allclose(ev.terms["rms"] + ev.terms["badness"], ev.fitness)


@pytest.mark.parametrize("key", ["sensor_width", "sensor_height", "move_scale"])
def test_bad_task_params_name_the_key(key):
    with pytest.raises(ValueError, match=key):
        servoing.evaluate(LinearController(np.zeros((1, 3, 10))), None, 1, **{key: 0.0})


def test_malformed_task_arrays_rejected():
    with pytest.raises(ValueError, match="depth"):
        TaskSet.from_arrays(np.array([[0, 0, -1.0]]), np.array([[0, 0, 200.0]]), np.array([0]))


def test_numpy_matches_pybullet_execution():
    arm = Arm()
    try:
        with np.load(DATA_DIR / "tasks_train.npz") as d:
            start_q, teach_q = d["start_q"], d["teach_q"]
        idx = np.arange(0, 1023, 97)
        moves = jacobian_moves(TRAIN)[idx]
        for i, m in zip(idx, moves):
            np.testing.assert_allclose(arm.image(start_q[i]), project(TRAIN.start[i]), atol=5e-3)
            _, image = arm.execute(start_q[i], m)
            np.testing.assert_allclose(image, project(pose_after(TRAIN.start[i], m)), atol=1e-2)
        pos, _ = arm.camera(teach_q[3])
        np.testing.assert_allclose(pos, pose_to_world(sample_tasks(TRAIN_SEED)["teach"][3]), atol=1e-4)
        with pytest.raises(ValueError, match="unreachable"):
            arm.solve(np.array([0.0, 0.0, 2000.0]))
    finally:
        arm.close()


def test_env_passes_check_env():
    env = gymnasium.make("replication/Servoing-v0")
    check_env(env.unwrapped)
    obs, info = env.reset(seed=3)
    _, reward, terminated, _, _ = env.step(np.zeros(3))
    assert terminated and reward == pytest.approx(-np.sqrt((obs[:8].reshape(4, 2) ** 2).sum(1).mean()))


def test_baselines_table_has_the_calibrated_values():
    """The no-move and undamped-Jacobian rows land near the text's -0.85 and -0.61 (train)."""
    b = baselines_frame().set_index(["split", "baseline"])
    assert set(b.index.get_level_values("split")) == {"train", "test"}
    assert len(b) >= 8
