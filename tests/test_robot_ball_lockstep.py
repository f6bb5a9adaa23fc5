"""The robot-ball rollout of several populations in one loop, finished individuals dropped,
against the plain loop it replaced (``references/robot_ball_rollout.py``): the same bits for
every population; and a job's GA/PSO trials in lockstep write the bytes of trials run alone."""

from __future__ import annotations

import numpy as np
import pytest

from replication.config import condition
from replication.lockstep import lockstep_capable, run_trials
from replication.nets import ctrnn
from replication.nets.concat import concat_controllers
from replication.references import robot_ball_rollout as ref
from replication.tasks.robot_ball import physics as ph
from replication.tasks.robot_ball import task as rb
from replication.trial import TrialPaths, run_trial

STUDY = "ga_pso_robot_ball"


def _same(ev: rb.Evaluation, expected: rb.Evaluation) -> None:
    assert ev.steps == expected.steps
    assert ev.terms.keys() == expected.terms.keys()
    for a, b in [(ev.fitness, expected.fitness), (ev.returns, expected.returns),
                 *((ev.terms[k], expected.terms[k]) for k in expected.terms)]:
        assert a.tobytes() == b.tobytes()


def _populations(lay: ctrnn.Layout, sizes: list[int], seed: int) -> list[ctrnn.CTRNN]:
    rng = np.random.default_rng(seed)
    genomes = [ctrnn.random_genomes(lay, n, rng) for n in sizes]
    genomes[1][0, 0] = np.nan  # an individual whose outputs are NaN: its rows end at once, scored 0
    return [ctrnn.controller(g, lay) for g in genomes]


@pytest.mark.parametrize("hidden, sizes, rows, snapshots, max_steps, noise",
                         [(9, [20, 20, 20], 4, 10, 400, 0.02), (2, [5, 3, 8], 2, 3, 150, 0.0),
                          (15, [10, 14], 3, 2, 250, 0.05)])
def test_many_populations_get_the_bits_of_the_plain_loop(monkeypatch, hidden, sizes, rows, snapshots,
                                                         max_steps, noise):
    """Different population sizes, a NaN individual, touches (robots may start next to the
    target, so rows are beamed to their next snapshots), collisions and timeouts; the
    compaction must have dropped individuals at least once."""
    w = ph.World(ir_noise=noise, start_min_radius=0.0)
    lay = ctrnn.layout("ctrnn", hidden, 2, 2)
    pops = _populations(lay, sizes, hidden)
    snaps = [rb.draw_matrix(np.random.default_rng(100 + i), rows, snapshots, w) for i in range(len(pops))]
    expected = [ref.rollout(pop, c, np.random.default_rng(200 + i), w, max_steps)
                for i, (pop, c) in enumerate(zip(pops, snaps))]
    ended = {k: sum(e.terms[k].sum() for e in expected) for k in ("touches", "collisions", "timeouts")}
    assert sum(e.terms["nonfinite"].sum() for e in expected) == rows  # the NaN individual's rows
    assert min(ended.values()) > 0, f"every way a row ends should occur: {ended}"
    dropped = []
    take = ctrnn.CTRNN.take
    monkeypatch.setattr(ctrnn.CTRNN, "take", lambda self, keep: dropped.append(len(keep)) or take(self, keep))
    many = rb.rollout_many(concat_controllers(pops), snaps,
                           [np.random.default_rng(200 + i) for i in range(len(pops))], sizes, w, max_steps)
    assert dropped, "finished individuals should have been dropped at least once"
    for ev, exp in zip(many, expected):
        _same(ev, exp)
    for i, (pop, c, exp) in enumerate(zip(pops, snaps, expected)):  # one population alone
        _same(rb.rollout(pop, c, np.random.default_rng(200 + i), w, max_steps), exp)


def test_evaluate_many_is_evaluate_per_population():
    """The task's entry points: snapshot matrices and noise from each population's own stream."""
    lay = ctrnn.layout("ctrnn", 3, 2, 2)
    pops = _populations(lay, [6, 4, 5], 7)
    kw = {"n_episodes": 2, "snapshots": 3, "max_steps": 300, "n_balls": 3, "ir_noise": 0.05}
    many = rb.evaluate_many(concat_controllers(pops), [6, 4, 5],
                            [np.random.default_rng(300 + i) for i in range(3)], **kw)
    for i, (pop, ev) in enumerate(zip(pops, many)):
        _same(ev, rb.evaluate(pop, np.random.default_rng(300 + i), **kw))
    with pytest.raises(ValueError, match="snapshots"):
        rb.evaluate_many(concat_controllers(pops), [6, 4, 5], [None] * 3, snapshots=0)


def test_taken_and_stacked_individuals_keep_their_state_and_outputs():
    """``take`` mid-episode and ``stacked``: every kept individual's outputs stay the bits the
    whole population gives it, step after step."""
    lay = ctrnn.layout("ctrnn", 4, 2, 2)
    genomes = ctrnn.random_genomes(lay, 6, np.random.default_rng(0))
    whole, part = ctrnn.controller(genomes, lay), ctrnn.controller(genomes, lay)
    whole.reset(3)
    part.reset(3)
    rng = np.random.default_rng(1)
    for _ in range(3):
        obs = rng.uniform(-1, 1, (6, 3, 2))
        assert whole(obs).tobytes() == part(obs).tobytes()
    keep = np.array([1, 4, 5])
    part = part.take(keep)
    assert part.n_individuals == 3 and isinstance(part, rb.RowSelectable)
    for _ in range(5):
        obs = rng.uniform(-1, 1, (6, 3, 2))
        assert np.ascontiguousarray(whole(obs)[keep]).tobytes() == part(obs[keep]).tobytes()
    halves = [ctrnn.controller(genomes[:2], lay), ctrnn.controller(genomes[2:], lay)]
    stacked = ctrnn.CTRNN.stacked(halves)
    whole.reset(3)
    stacked.reset(3)
    for _ in range(3):
        obs = rng.uniform(-1, 1, (6, 3, 2))
        assert whole(obs).tobytes() == stacked(obs).tobytes()
    with pytest.raises(ValueError, match="same layout"):
        ctrnn.CTRNN.stacked([whole, ctrnn.controller(ctrnn.random_genomes(
            ctrnn.layout("ctrnn", 5, 2, 2), 2, rng), ctrnn.layout("ctrnn", 5, 2, 2))])


def test_ga_and_pso_jobs_run_in_lockstep_with_the_bytes_of_trials_alone(tmp_path):
    for name in ("cmp_ga_h5", "cmp_pso_h5"):
        cond = condition(STUDY, name, "smoke")
        assert lockstep_capable(cond) and len(cond.chunks[0]) > 1
        seeds = list(cond.chunks[0])
        alone = [run_trial(cond, s, tmp_path / name / "alone", log=lambda m: None) for s in seeds]
        assert run_trials(cond, seeds, tmp_path / name / "lockstep", log=lambda m: None) == alone
        for s in seeds:
            for key in ("log", "champion"):
                a = getattr(TrialPaths(tmp_path / name / "alone", s), key).read_bytes()
                assert getattr(TrialPaths(tmp_path / name / "lockstep", s), key).read_bytes() == a
    assert not lockstep_capable(condition(STUDY, "xor_ga", "smoke"))  # XOR has no evaluate_many
