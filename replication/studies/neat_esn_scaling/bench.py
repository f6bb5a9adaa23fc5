"""neat_esn_scaling benchmark: where the time of one NEAT CartPole generation goes, 4 vs 500 inputs.

Printed figures, never a timed test (``python -m replication bench neat_esn_scaling``).
"""

from __future__ import annotations

import time

import numpy as np

from replication.config import EXPERIMENTS
from replication.studies.neat_esn_scaling.cells import IC_LABEL, STUDY


def rates(quick: bool = False) -> dict[str, float]:
    """The rates of the study's work units (``experiments/<study>/units.csv``), each the lowest over the
    conditions counted in it (their costliest), from real trials: the first generations of
    every quick-scale CartPole cell, and the first generation of every paper-scale bipedal
    one (its 1600-step cap)."""
    from replication.config import conditions
    from replication.costs import read_units, trial_rate
    from replication.studies.neat_esn_scaling.costs import unit_of

    out: dict[str, float] = {}
    for cond in conditions(STUDY, "quick"):
        unit = unit_of(cond)
        if unit == "bipedal_steps":
            rate = trial_rate(STUDY, cond.name, 1, scale="paper")["steps_per_s"]
        else:
            rate = trial_rate(STUDY, cond.name, 2 if quick else 3)["generations_per_s"]
        key = read_units(STUDY)[unit].bench_key
        out[key] = min(rate, out.get(key, rate))
    return out


def run(quick: bool = False) -> dict:
    """Per-generation cost split at 4 and 500 inputs (250 genomes, one 500-step episode each).

    Timed directly: ``compile_population``; the input scheme's ``__call__`` (random extras;
    an ESN with reservoir 10); the batched forward pass; ``cartpole.advance``; and one
    ``Neat.tell`` (neat-python's reproduction and speciation, with the exact shortcuts
    ``load_config`` installs). The same ``tell`` with neat-python's own classes
    (``SpawnFixReproduction``, ``DefaultSpeciesSet``) on a twin population from the same seed
    gives ``*_reproduction_neat_python_s`` and ``*_total_random_neat_python_s`` (the twin's
    genomes are checked equal to the fast ones). Per-step costs are timed over ``steps`` steps
    and scaled to 500 (every individual alive all episode: an upper bound). Then real trials
    of the study's 500-input full-start conditions (:func:`trial_generations`): what a
    generation costs as the study runs it.
    """
    import neat

    from replication.algorithms.neat.algorithm import NeatPopulation, load_config
    from replication.algorithms.neat.spawn_fix import SpawnFixReproduction
    from replication.inputs import make_input_scheme
    from replication.nets.neat_compile import compile_population
    from replication.tasks.classic_control import cartpole

    ini = EXPERIMENTS / STUDY / "neat-cartpole.ini"
    steps, reps = (50, 1) if quick else (500, 3)
    res: dict = {"steps_timed": steps, "reproductions_timed": reps}
    for n in (4, 500):
        for ic in ("unconnected", "full_direct"):
            config = load_config(ini, {"DefaultGenome": {"num_inputs": n, "initial_connection": ic}})
            config.no_fitness_termination = True
            algo = NeatPopulation(config, 0)
            plain_config = load_config(ini, {"DefaultGenome": {"num_inputs": n, "initial_connection": ic}})
            plain_config.no_fitness_termination = True
            plain_config.reproduction_type = SpawnFixReproduction
            plain_config.species_set_type = neat.DefaultSpeciesSet
            plain = NeatPopulation(plain_config, 0)
            rng = np.random.default_rng(0)
            t0 = time.perf_counter()
            net = compile_population(algo.ask(), config.genome_config)
            t_compile = time.perf_counter() - t0
            rand = make_input_scheme("random" if n > 4 else "plain", 4, n, rng)
            esn = make_input_scheme("esn_combined" if n > 4 else "esn_only", 4, n, rng)
            for scheme in (rand, esn):
                scheme.reset((net.n_individuals, 1), rng)
            s = np.ascontiguousarray(np.moveaxis(cartpole.reset_states(rng, (net.n_individuals, 1)), -1, 0))
            t = dict.fromkeys(("random_inputs", "esn", "forward", "environment"), 0.0)
            for _ in range(steps):
                obs = np.moveaxis(s, 0, -1)
                a = time.perf_counter()
                x = rand(obs)
                b = time.perf_counter()
                esn(obs)
                c = time.perf_counter()
                out = net.forward(x)
                d = time.perf_counter()
                cartpole.advance(s, np.where(out[..., 0] > 0.0, 10.0, -10.0))
                s[:, np.abs(s[0]) > 2.4] = 0.0  # keep failed carts in range; the cost is the step
                e = time.perf_counter()
                for k, v in zip(t, (b - a, c - b, d - c, e - d)):
                    t[k] += v
            t_tell = t_plain = 0.0
            for _ in range(reps):  # reproduction of random fitness values: the cost, not the search
                fitness = rng.uniform(0, 500, len(algo.ask()))
                a = time.perf_counter()
                algo.tell(fitness)
                b = time.perf_counter()
                plain.tell(fitness)
                t_tell += (b - a) / reps
                t_plain += (time.perf_counter() - b) / reps
                if [(g.key, [(k, c.weight) for k, c in g.connections.items()]) for g in algo.ask()] != \
                        [(g.key, [(k, c.weight) for k, c in g.connections.items()]) for g in plain.ask()]:
                    raise AssertionError("the shortcuts' population differs from neat-python's")
            key = f"{n}in_{IC_LABEL[ic].split()[0]}"
            scaled = {k: v * 500 / steps for k, v in t.items()}
            for k, v in scaled.items():
                res[f"{key}_{k}_s"] = v
            res[f"{key}_compile_s"] = t_compile
            res[f"{key}_reproduction_s"] = t_tell
            res[f"{key}_reproduction_neat_python_s"] = t_plain
            rest = t_compile + scaled["random_inputs"] + scaled["forward"] + scaled["environment"]
            res[f"{key}_total_random_s"] = rest + t_tell
            res[f"{key}_total_random_neat_python_s"] = rest + t_plain
    for ic in ("unconnected", "full"):
        res[f"ratio_500_to_4_{ic}"] = res[f"500in_{ic}_total_random_s"] / res[f"4in_{ic}_total_random_s"]
    for name in TRIAL_CONDITIONS:
        res.update(trial_generations(name, 3 if quick else 10))
    res.update(rates(quick))
    return res


#: the study's 500-input full-start conditions whose real generations ``run`` times
TRIAL_CONDITIONS = ("random_500_full", "combined_500_full")


def trial_generations(name: str, generations: int, seeds: tuple[int, ...] = (0, 1)) -> dict:
    """Wall seconds per generation of real trials of condition ``name`` (quick scale) over their
    first ``generations`` generations: ``run_trial``'s compile, rollout (episodes end when the
    pole falls; finished individuals are dropped) and reproduction, as the study runs them.

    ``<name>_generation_s`` is the mean over the seeds' generations (from ``seed_<s>.timing.csv``);
    ``<name>_steps_per_individual`` the mean episode length simulated.
    """
    import dataclasses
    import tempfile
    from pathlib import Path

    import pandas as pd

    from replication.config import condition
    from replication.trial import run_trial

    cond = dataclasses.replace(condition(STUDY, name, "quick"), max_generations=generations,
                               test_episodes=0)
    secs, steps = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in seeds:
            run_trial(cond, seed, Path(tmp), log=lambda m: None)
            secs += pd.read_csv(Path(tmp) / f"seed_{seed}.timing.csv").wall_seconds.tolist()
            log = pd.read_csv(Path(tmp) / f"seed_{seed}.csv")
            steps += (log.steps.diff().fillna(log.steps) / log.evaluations.diff().fillna(
                log.evaluations)).tolist()
    return {f"{name}_generations_timed": len(secs),
            f"{name}_generation_s": float(np.mean(secs)),
            f"{name}_steps_per_individual": float(np.mean(steps))}
