"""The tasks' gymnasium envs: registered the gymnasium way, by id, and conforming to gymnasium's
env checker.

gymnasium 1.x loads no ``gymnasium.envs`` plugin entry points (its ``envs/registration.py``
has no plugin loader), so the package registers its envs when it is imported: the
``"module:id"`` form of ``gymnasium.make`` imports ``replication`` first, in a fresh interpreter.
"""

from __future__ import annotations

import subprocess
import sys

import gymnasium
import pytest
from conftest import GATHERING_WORLD
from gymnasium.utils.env_checker import check_env

import replication  # noqa: F401  (registers the envs)
from replication.tasks import ENVS, TASKS, get_task

#: the envs' names, from their one declaration (``replication.tasks.ENVS``)
NAMES = tuple(i.removeprefix("replication/").removesuffix("-v0") for i in ENVS)
#: the names as test parameters, Gathering on the compiled world's worker (conftest.GATHERING_WORLD)
PARAMS = [pytest.param(n, marks=GATHERING_WORLD) if n == "Gathering" else n for n in NAMES]


def test_every_declared_env_is_registered_by_its_entry_point():
    assert NAMES and all(f"replication/{n}-v0" in ENVS for n in NAMES)
    for env_id, entry_point in ENVS.items():
        assert gymnasium.spec(env_id).entry_point == entry_point


@pytest.mark.parametrize("name", PARAMS)
def test_module_prefixed_id_works_in_a_fresh_interpreter(name):
    """Before the import nothing of ours is registered (no plugin loading); ``"replication:<id>"``
    imports the package, which registers every env."""
    code = ("import gymnasium\n"
            f"assert 'replication/{name}-v0' not in gymnasium.registry\n"
            f"env = gymnasium.make('replication:replication/{name}-v0')\n"
            "obs, info = env.reset(seed=0)\n"
            "assert env.observation_space.contains(obs), obs\n"
            "print(env.spec.id, env.spec.entry_point)\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.split() == [f"replication/{name}-v0", ENVS[f"replication/{name}-v0"]]


@pytest.mark.parametrize("name", PARAMS)
def test_env_passes_gymnasium_env_checker(name):
    env = gymnasium.make(f"replication/{name}-v0")
    try:
        check_env(env.unwrapped)  # raises on a failed check (spaces, dtypes, seeding, step API)
        a, _ = env.reset(seed=7)
        b, _ = env.reset(seed=7)
        assert (a == b).all() and a.dtype == env.observation_space.dtype
    finally:
        env.close()


def test_task_env_ids_and_envs_agree():
    """Every registered task's ``replication/`` env id is in ENVS, and every ENVS id is a task's."""
    ids = {get_task(t).env_id for t in TASKS}
    ours = {i for i in ids if i and i.startswith("replication/")}
    assert ours == set(ENVS), (ours ^ set(ENVS))
    assert "CartPole-v1" in ids  # gymnasium's own ids stay gymnasium's
