"""ga_pso_robot_ball benchmark: robot steps per second, batched numpy vs the pymunk reference.

Printed figures, never a timed test (``python -m replication bench ga_pso_robot_ball``). A
"robot step" is one world advanced by dt with one CTRNN decision (H = 5): sensors, network,
motors, balls, contact tests. The batched simulator steps ``batch`` worlds per call; the
reference steps one pymunk world in Python. Each rate is the best of a few repeats (the machine
may be shared). The paper-scale estimate multiplies the step
budget of the study's paper scale (upper bound: every row runs its 2000-step limit once) by
the batched rate at batch 100 (a generation is 20 individuals x 4 rows = 80 worlds).
``lockstep_speedup``: one paper-scale generation of a job's 10 populations, the plain loop one
population at a time against ``evaluate_many`` (the same bits, checked), CPU time in one run.
"""

from __future__ import annotations

import time

import numpy as np

from replication.nets import ctrnn
from replication.references import robot_ball_pymunk as ref
from replication.tasks.robot_ball import physics as ph

# paper scale: (Table 7.1 24 cells + Table 7.2 36 cells) x 10 runs + Fig 7.3 10 conditions x 50 runs
PAPER_RUNS = (24 + 36) * 10 + 10 * 50
PAPER_STEPS = PAPER_RUNS * 300 * 20 * 4 * 2000  # runs x generations x pop x rows x step limit


def batched_rate(batch: int, steps: int) -> float:
    """Robot steps per second of the batched simulator with ``batch`` worlds."""
    w = ph.World()
    lay = ctrnn.layout("ctrnn", 5, 2, 2)
    net = ctrnn.controller(ctrnn.random_genomes(lay, batch, np.random.default_rng(0)), lay)
    net.reset(1)
    snap = ph.draw_snapshots(np.random.default_rng(1), batch, w)
    r, b = ph.robot_from(snap), ph.balls_from(snap)
    rng = np.random.default_rng(2)
    t0 = time.perf_counter()
    for _ in range(steps):
        obs, trig = ph.sense(r, b["x"], b["y"], w, rng.standard_normal(batch))
        s = np.clip(net(obs[:, None, :]).reshape(batch, 2), -1, 1)
        ph.robot_step(r, s[:, 0], s[:, 1], w, trig)
        ph.balls_step(b, w)
        ph.contacts(r, b, w)
    return batch * steps / (time.perf_counter() - t0)


def reference_rate(steps: int) -> float:
    """Robot steps per second of the one-world pymunk reference."""
    w = ph.World(ir_noise=0.0)
    lay = ctrnn.layout("ctrnn", 5, 2, 2)
    net = ctrnn.controller(ctrnn.random_genomes(lay, 1, np.random.default_rng(0)), lay)
    net.reset(1)
    snap = {k: v[0] for k, v in ph.draw_snapshots(np.random.default_rng(1), 1, w).items()}
    world = ref.RefWorld(w, snap)
    t0 = time.perf_counter()
    for _ in range(steps):
        s = np.clip(net(np.array([[[world.ir(), world.pu()]]])).reshape(2), -1, 1)
        world.step(float(s[0]), float(s[1]))
    return steps / (time.perf_counter() - t0)


def lockstep_generation(quick: bool = False) -> dict[str, float]:
    """One paper-scale generation of a job's 10 populations (H = 9, 20 individuals x 4 rows of
    10 snapshots, 2000-step cap, seeded random CTRNNs), CPU seconds: the plain loop
    (``references/robot_ball_rollout.py``) one population after another against
    ``evaluate_many`` (one loop, finished individuals dropped), measured in this run; the
    bits are compared too (``ValueError`` if they differ). ``quick``: 3 populations, 400 steps."""
    from replication.nets.concat import concat_controllers
    from replication.references import robot_ball_rollout as plain
    from replication.tasks.robot_ball import task as rb

    n_pops, max_steps = (3, 400) if quick else (10, 2000)
    w = ph.World()
    lay = ctrnn.layout("ctrnn", 9, 2, 2)
    rng = np.random.default_rng(0)
    pops = [ctrnn.controller(ctrnn.random_genomes(lay, 20, rng), lay) for _ in range(n_pops)]
    t0 = time.process_time()
    alone = []
    for i, pop in enumerate(pops):
        stream = np.random.default_rng(10 + i)
        alone.append(plain.rollout(pop, rb.draw_matrix(stream, 4, 10, w), stream, w, max_steps))
    t1 = time.process_time()
    many = rb.evaluate_many(concat_controllers(pops), [20] * n_pops,
                            [np.random.default_rng(10 + i) for i in range(n_pops)],
                            n_episodes=4, snapshots=10, max_steps=max_steps)
    t2 = time.process_time()
    if any(a.returns.tobytes() != b.returns.tobytes() or a.steps != b.steps for a, b in zip(alone, many)):
        raise ValueError("ga_pso_robot_ball bench: evaluate_many differs from the plain loop")
    return {"plain_loop_generation_cpu_s": t1 - t0, "lockstep_generation_cpu_s": t2 - t1,
            "lockstep_speedup": (t1 - t0) / (t2 - t1)}


def rates(quick: bool = False) -> dict[str, float]:
    """The rates of the study's work units (``experiments/<study>/units.csv``), from real jobs: the first
    generation of a paper-scale ``ga_pc07_pm001_n9`` job (its 10 seeds in lockstep, each a
    batch of 20 x 4 rows with the 2000-step cap; a few seconds), the first 50 of a quick-scale
    ``xor_ga`` trial."""
    from replication.costs import trial_rate

    study = "ga_pso_robot_ball"
    return {"robot_steps_per_s": trial_rate(study, "ga_pc07_pm001_n9", 1 if quick else 2,
                                                   scale="paper")["steps_per_s"],
            "xor_generations_per_s": trial_rate(study, "xor_ga", 50)["generations_per_s"]}


def run(quick: bool = False) -> dict[str, float]:
    """Measure the figures (``run_benchmark`` prints them)."""
    steps, reps = (200, 2) if quick else (1000, 3)
    res: dict[str, float] = {}
    for batch in (1, 100, 1000):  # best of ``reps``: the machine may be shared
        res[f"robot_steps_per_s_batch{batch}"] = max(batched_rate(batch, steps if batch < 1000 else steps // 4)
                                                     for _ in range(reps))
    res["robot_steps_per_s_pymunk"] = max(reference_rate(steps) for _ in range(reps))
    res["speedup_1000"] = res["robot_steps_per_s_batch1000"] / res["robot_steps_per_s_pymunk"]
    res["paper_robot_steps_upper_bound"] = float(PAPER_STEPS)
    res["paper_core_hours_estimate"] = PAPER_STEPS / res["robot_steps_per_s_batch100"] / 3600.0
    res["thesis_decisions_per_configuration"] = 50 * 300 * 80 * 4 * 2000.0  # Fig. 7.2: 9.6e9
    res.update(lockstep_generation(quick))
    res.update(rates(quick))
    return res  # printed by replication.studies.run_benchmark
