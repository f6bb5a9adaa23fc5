"""neat_a1 benchmark (printed figures, never a timed test) and the serial reference pipeline.

``serial_cartpole_trial`` is the usual way to run neat-python on CartPole: ``Population.run``
with an evaluation function that builds ``FeedForwardNetwork`` per genome and steps
gymnasium's ``CartPole-v1`` in a Python loop. The batched pipeline must reproduce its
distribution of generations to solve (``tests/test_batched_vs_serial.py``) and beat its speed.

``run`` measures, in one process and on the same config (20 generations, ``--quick`` 5, with
fitness termination off so every population keeps evolving):

    speedup           generations per second of the configuration the project runs (the
                      seeds of one quick-scale ``cartpole_plain`` job, ``seeds_per_job``,
                      stepped in lockstep as ``replication.lockstep`` does: per seed x
                      generation, compile + stacked evaluation + neat-python's reproduction)
                      over the serial loop (per generation, serial evaluation + reproduction)
    single_speedup    the same for one batched population alone (``run_trial``'s path)
    speedup_ceiling   serial generation / reproduction: what an evaluation of zero cost
                      would give, since every pipeline shares neat-python's reproduction
    job_speedup       a real job (``_time_job``: the seeds of one quick ``cartpole_plain`` job
                      run to their end by ``run_trials``, trial bookkeeping included), seed x
                      generations per second over the serial loop's generations per second
                      (its populations are younger on average: an indication, not a like for
                      like comparison)
    *_eval_speedup    evaluation only (compilation included) of each batched path vs serial

``lockstep_*_s`` are seconds per seed x generation (``lockstep_compile_s``: compiling and
stacking the populations, a part of ``lockstep_eval_s``).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd

from replication.config import EXPERIMENTS


def _serial_episode(net, env, obs: np.ndarray, alpha: float = 0.0) -> float:
    """One CartPole episode the usual way: ``activate`` on a list, gymnasium's ``step``."""
    total, done = 0.0, False
    while not done:
        action = 1 if net.activate(obs.tolist())[0] > 0.0 else 0
        obs, reward, terminated, truncated, _ = env.step(action)
        total += reward - alpha * abs(float(obs[0]))
        done = terminated or truncated
    return total


def serial_cartpole_trial(ini: Path, seed: int, max_generations: int, alpha: float = 0.0,
                          study: str = "neat_a1", condition: str = "cartpole_plain") -> dict:
    """One trial the usual way: neat-python's ``Population.run`` + ``FeedForwardNetwork`` + gym.

    Common random numbers with ``replication.trial``: neat-python gets the same seed and each
    genome starts its episode from the state the batched trial gives it (generation g's
    stream, genomes in key order), written into gymnasium's env after its ``reset``. So any
    difference in outcome comes from the evaluation pipeline, not from luck.
    """
    import gymnasium as gym
    import neat

    from replication.tasks.classic_control.cartpole import reset_states
    from replication.trial import STREAM_EVAL, STREAM_METHOD, seed_sequence, stream

    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                         neat.DefaultStagnation, str(ini))
    root = seed_sequence(study, condition, seed)
    env = gym.make("CartPole-v1")
    generation = [0]

    def eval_genomes(genomes, config) -> None:
        starts = reset_states(stream(root, STREAM_EVAL, generation[0]), (len(genomes), 1))
        generation[0] += 1
        for j, (_, genome) in enumerate(sorted(genomes, key=lambda kg: kg[0])):
            net = neat.nn.FeedForwardNetwork.create(genome, config)
            env.reset(seed=0)
            env.unwrapped.state = starts[j, 0].copy()
            genome.fitness = _serial_episode(net, env, starts[j, 0].astype(np.float32), alpha)

    pop = neat.Population(config, seed=int(stream(root, STREAM_METHOD).integers(2**63)))
    try:
        winner = pop.run(eval_genomes, max_generations)
    except RuntimeError as exc:  # neat-python's spawn-count bug (see algorithms/neat/spawn_fix.py)
        return {"seed": seed, "error": str(exc)}
    solved = winner.fitness >= config.fitness_threshold
    nodes, conns = winner.size()
    return {"seed": seed, "solved": bool(solved), "generations": pop.generation + 1,
            "nodes": nodes, "connections": conns}


def _time_neat_cartpole(n_generations: int, seed: int = 0) -> dict:
    """Seconds per generation: batched vs serial evaluation of the same genomes, and reproduction."""
    import gymnasium as gym
    import neat

    from replication.algorithms.neat.algorithm import NeatPopulation, load_config
    from replication.nets.neat_compile import compile_population
    from replication.tasks.classic_control import cartpole

    ini = EXPERIMENTS / "neat_a1" / "neat-cartpole.ini"
    config = load_config(ini)
    config.no_fitness_termination = True  # keep evolving: time many generations alike
    algo = NeatPopulation(config, seed)
    env = gym.make("CartPole-v1")
    rng = np.random.default_rng(seed)
    t_batch = t_serial = t_repro = 0.0
    for _ in range(n_generations):
        genomes = algo.ask()
        t0 = time.perf_counter()
        fit = cartpole.evaluate(compile_population(genomes, config.genome_config), rng).fitness
        t1 = time.perf_counter()
        for genome in genomes:
            net = neat.nn.FeedForwardNetwork.create(genome, config)
            _serial_episode(net, env, env.reset(seed=int(rng.integers(2**31)))[0])
        t2 = time.perf_counter()
        algo.tell(fit)
        t3 = time.perf_counter()
        t_batch, t_serial, t_repro = t_batch + t1 - t0, t_serial + t2 - t1, t_repro + t3 - t2
    n = n_generations
    return {"generations": n, "batched_eval_s": t_batch / n, "serial_eval_s": t_serial / n,
            "reproduction_s": t_repro / n,
            "batched_gen_per_s": n / (t_batch + t_repro), "serial_gen_per_s": n / (t_serial + t_repro)}


def _time_lockstep(n_seeds: int, n_generations: int) -> dict:
    """Seconds per (seed x generation) of ``n_seeds`` populations stepped in lockstep, as a
    job's seeds run (``replication.lockstep``): each compiled, stacked, evaluated in one
    ``evaluate_many`` call on episodes from its own stream, then reproduced by neat-python."""
    from replication.algorithms.neat.algorithm import NeatPopulation, load_config
    from replication.nets.concat import concat_controllers
    from replication.nets.neat_compile import compile_population
    from replication.tasks.classic_control import cartpole

    config = load_config(EXPERIMENTS / "neat_a1" / "neat-cartpole.ini")
    config.no_fitness_termination = True  # keep every population evolving: a full lockstep
    algos = [NeatPopulation(config, seed) for seed in range(n_seeds)]
    rngs = [np.random.default_rng(seed) for seed in range(n_seeds)]
    t_compile = t_eval = t_repro = 0.0
    for _ in range(n_generations):
        t0 = time.perf_counter()
        pops = [compile_population(a.ask(), config.genome_config) for a in algos]
        stacked = concat_controllers(pops)
        tc = time.perf_counter()
        evs = cartpole.evaluate_many(stacked, [p.n_individuals for p in pops], rngs)
        t1 = time.perf_counter()
        for a, ev in zip(algos, evs):
            a.tell(ev.fitness)
        t2 = time.perf_counter()
        t_compile, t_eval, t_repro = t_compile + tc - t0, t_eval + t1 - t0, t_repro + t2 - t1
    n = n_seeds * n_generations
    return {"seeds": n_seeds, "eval_s": t_eval / n, "compile_s": t_compile / n,
            "reproduction_s": t_repro / n, "seed_gen_per_s": n / (t_eval + t_repro)}


def _time_job(n_seeds: int) -> dict:
    """A real quick-scale ``cartpole_plain`` job of ``n_seeds`` seeds (``run_trials``, in
    lockstep, with its trials' bookkeeping, logs and checkpoints) in a temporary folder:
    wall seconds per seed x generation, each trial running until it is solved."""
    import tempfile

    from replication.config import condition
    from replication.lockstep import run_trials

    cond = condition("neat_a1", "cartpole_plain", "quick")
    _ = cond.fingerprint  # imports the condition's modules and digests their code: not the job's
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        done = run_trials(cond, list(range(n_seeds)), Path(tmp), log=lambda m: None)
        wall = time.perf_counter() - t0
    n = sum(s["generations"] for s in done)
    return {"seeds": n_seeds, "seed_generations": n, "wall_s": wall, "seed_gen_per_s": n / wall}


def rates(quick: bool = False) -> dict[str, float]:
    """The rates of the study's work units (``experiments/<study>/units.csv``), from real jobs: a whole
    paper-scale ``cartpole_plain`` job (its 25 seeds in lockstep, each stopping when solved)
    and the first generation of a paper-scale ``a1_radical`` trial (1000-step episodes; under
    a minute)."""
    from replication.costs import trial_rate

    return {"cartpole_generations_per_s":
            trial_rate("neat_a1", "cartpole_plain", 2000, scale="paper")["generations_per_s"],
            "a1_steps_per_s": trial_rate("neat_a1", "a1_radical", 1 if quick else 2,
                                          scale="paper")["steps_per_s"]}


def run(quick: bool = False) -> dict:
    """NEAT CartPole generations per second: a job's seeds in lockstep, one batched population,
    neat-python + gymnasium's serial loop (all in this run); A1 env steps per second."""
    from replication.config import condition
    from replication.tasks.locomotion import a1

    n_gen = 5 if quick else 20
    res = _time_neat_cartpole(n_gen)
    # the configuration the project runs: the seeds of one quick-scale cartpole_plain job
    k = condition("neat_a1", "cartpole_plain", "quick").seeds_per_job
    lock = _time_lockstep(k, n_gen)
    res.update({f"lockstep_{key}": v for key, v in lock.items()})
    res["speedup"] = lock["seed_gen_per_s"] / res["serial_gen_per_s"]
    job = _time_job(10 if quick else k)
    res.update({f"job_{key}": v for key, v in job.items()})
    res["job_speedup"] = job["seed_gen_per_s"] / res["serial_gen_per_s"]
    res["single_speedup"] = res["batched_gen_per_s"] / res["serial_gen_per_s"]
    res["eval_speedup"] = res["serial_eval_s"] / res["batched_eval_s"]
    res["lockstep_eval_speedup"] = res["serial_eval_s"] / lock["eval_s"]
    # every pipeline shares neat-python's reproduction: no evaluation can beat this ratio
    res["speedup_ceiling"] = (res["serial_eval_s"] + res["reproduction_s"]) / res["reproduction_s"]
    a1_speed = a1.steps_per_second(n_robots=64 if quick else 256, n_steps=50 if quick else 200)
    res.update({f"a1_{k}": v for k, v in a1_speed.items()})
    res.update(rates(quick))
    return res


def batched_vs_serial(seeds: list[int], max_generations: int = 1000) -> pd.DataFrame:
    """Generations to solve CartPole (plain) per seed: the batched trial and the serial loop."""
    import tempfile

    from replication.config import condition
    from replication.trial import run_trial

    cond = condition("neat_a1", "cartpole_plain", "quick")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in seeds:
            b = run_trial(cond, seed, Path(tmp), log=lambda m: None)
            s = serial_cartpole_trial(cond.base_dir / cond.method_params["ini"], seed, max_generations)
            rows.append({"seed": seed, "pipeline": "batched", "generations": b["generations"],
                         "solved": b["solved"], "nodes": b["nodes"], "connections": b["connections"]})
            rows.append({"seed": seed, "pipeline": "serial", "generations": s.get("generations"),
                         "solved": s.get("solved"), "nodes": s.get("nodes"),
                         "connections": s.get("connections"), "error": s.get("error", "")})
    return pd.DataFrame(rows)


def pipeline_check(seeds: int, out: str) -> None:
    """``python -m replication pipeline-check``: :func:`batched_vs_serial` over seeds 0 to
    ``seeds - 1``, written as CSV to ``out`` (the analysis draws it)."""
    from replication.atomic import atomic_write
    from replication.places import check_writable

    if seeds < 1:
        raise ValueError(f"--seeds must be a positive integer, got {seeds}")
    check_writable(Path(out).parent, "--out")
    df = batched_vs_serial(list(range(seeds)))
    atomic_write(Path(out), df.to_csv(index=False, lineterminator="\n"))
