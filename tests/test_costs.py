"""The cost table (replication/costs.py, replication/studies/<study>/costs.py): work units counted
from the budgets against hand counts, the table's last line, bad rates files, and the generated
README block and scales.csv columns equal to the command's output."""

import shutil

import numpy as np
import pytest
from conftest import EXPERIMENTS, ROOT

from replication import costs
from replication.cli import main
from replication.config import SCALES, read_study
from replication.costs import CostRow, RatesError, Unit
from replication.studies import STUDIES, get_study, registry


def _study_copy(tmp_path, study):
    exp = tmp_path / "experiments"
    shutil.copytree(EXPERIMENTS / study, exp / study)
    return exp, exp / study / "config.yaml"


def test_gathering_counts_by_hand(tmp_path):
    """3 runs x 4 generations x 100 teams (NEAT's pop_size; SANE's blueprints, here 20 for one
    condition) x 2 episodes x 7 steps."""
    exp, path = _study_copy(tmp_path, "neat_sane_gathering")
    text = path.read_text()
    smoke = "gathering: {runs: 2, max_generations: 2, episodes: 1, max_steps: 20, seeds_per_job: 2}"
    assert smoke in text
    text = text.replace(smoke, "gathering: {runs: 3, max_generations: 4, episodes: 2, max_steps: 7, "
                               "seeds_per_job: 1}")
    text = text.replace("n_blueprints: 100", "n_blueprints: 20", 1)  # sane_env1
    path.write_text(text)
    work = {w.condition: w for w in costs.work(get_study("neat_sane_gathering"), "smoke", exp)}
    assert {w.unit for w in work.values()} == {"world_steps"}
    assert {n: (w.trials, w.units) for n, w in work.items()} == {
        "neat_env1": (3, 3 * 4 * 100 * 2 * 7), "neat_env2": (3, 16800), "neat_env3": (3, 16800),
        "sane_env1": (3, 3 * 4 * 20 * 2 * 7), "sane_env2": (3, 16800), "sane_env3": (3, 16800)}


def test_evaluation_caps_and_generations_by_hand(tmp_path):
    """eant2_servoing's budgets cap evaluations (runs x max_evaluations); neat_a1's CartPole work
    is counted in generations (runs x max_generations), its A1 work in steps."""
    work = {w.condition: w for w in costs.work(get_study("eant2_servoing"), "paper")}
    assert {n: (w.unit, w.trials, w.units) for n, w in work.items()} == {
        "eant2": ("cma_evaluations", 5, 5 * 15_000_000), "eant2_long": ("cma_evaluations", 1, 100_000_000),
        "eant2_gen5": ("cma_evaluations", 5, 5 * 3_000_000),
        "neat_sparse_30": ("neat_evaluations", 5, 5 * 15_000_000),
        "neat_sparse_150": ("neat_evaluations", 5, 5 * 15_000_000),
        "neat_dense_150": ("neat_evaluations", 5, 5 * 450_000),
        "cmaes_linear": ("cmaes_evaluations", 5, 5 * 15_000_000)}
    a1 = {w.condition: w for w in costs.work(get_study("neat_a1"), "smoke")}
    assert (a1["cartpole_plain"].unit, a1["cartpole_plain"].units) == ("cartpole_generations", 4 * 30)
    from replication.algorithms.neat.config import load_config

    pop = load_config(EXPERIMENTS / "neat_a1" / "neat-a1-radical.ini").pop_size
    assert (a1["a1_radical"].unit, a1["a1_radical"].units) == ("a1_steps", 2 * 2 * pop * 50)
    with pytest.raises(ValueError, match="unknown kind 'seconds'"):
        costs.count(next(iter(costs.conditions("neat_a1", "smoke"))), "seconds")


def test_esn_cartpole_cells_with_500_connected_inputs_are_counted_heavy():
    """The 500-input cells with a full or partial start (the `*_heavy` budgets and the
    reservoir sizes' side cells) are counted in their own unit, every other CartPole cell in the
    light one, BipedalWalker in steps; the paper scale's generations are the text's 100 runs x
    500 per cell."""
    raw = read_study("neat_esn_scaling")
    work = {w.condition: w for w in costs.work(get_study("neat_esn_scaling"), "paper")}
    for name, cond in raw["conditions"].items():
        assert work[name].unit == ("bipedal_steps" if cond["task"] == "bipedal" else
                                   "cartpole_generations_heavy" if "_heavy" in cond["budget"]
                                   or (cond["budget"] == "reservoir_side" and "_500_" in name
                                       and not name.endswith("_unc")) else
                                   "cartpole_generations"), name
    heavy = sorted(n for n, w in work.items() if w.unit == "cartpole_generations_heavy")
    assert heavy == sorted(f"{s}_500_{c}" for s in ("random", "combined", "esnonly_r10", "esnonly_r2",
                                                     "esnonly_r20") for c in ("full", "part"))
    assert all(work[n].units == 100 * 500 for n in heavy)


@pytest.mark.parametrize("study, name, lockstep", [("neat_a1", "cartpole_plain", True),
                                                   ("neat_esn_scaling", "random_50_unc", False)])
def test_trial_rate_runs_a_job_as_the_study_does(monkeypatch, study, name, lockstep):
    """A lockstep-capable condition's rate is its first chunk's seeds together (smoke: 4 seeds x
    at most 2 generations), any other's seed 0 alone; per second of the process's CPU time."""
    clock = iter([0.0, 10.0])
    monkeypatch.setattr(costs.time, "process_time", lambda: next(clock))
    rate = costs.trial_rate(study, name, 2, scale="smoke")
    generations = rate["generations_per_s"] * 10.0
    assert (generations > 2) == lockstep and 1 <= generations <= 8
    assert rate["evaluations_per_s"] > 0 and rate["steps_per_s"] > 0


def test_table_ends_with_the_paper_total():
    rows = [CostRow("a", "quick", "u", 10, 3.6e6, 1000.0), CostRow("a", "paper", "u", 20, 7.2e7, 1000.0),
            CostRow("b", "paper", "v", 5, 1.8e6, 10.0)]
    assert rows[1].core_hours == 20.0 and rows[2].core_hours == 50.0
    table = costs.cost_table(rows)
    assert table.splitlines()[-1] == "paper_core_hours_total 70"
    assert "| `a` | quick | 10 | 3.60e+06 | u | 1e+03 | 1 |" in table


def _rates(tmp_path, text):
    exp = tmp_path / "experiments"
    (exp / "s").mkdir(parents=True, exist_ok=True)
    (exp / "s" / "rates.csv").write_text(text)
    return exp


UNITS = {"world_steps": Unit("world_steps", "steps", "world_steps_per_s", "x"),
         "xor_generations": Unit("xor_generations", "generations", "xor_per_s", "y")}
HEAD = "unit,per_core_second,bench_key,machine,date\n"
GOOD = "world_steps,5000,world_steps_per_s,m,d\nxor_generations,20,xor_per_s,m,d\n"


def test_job_seconds_are_a_jobs_share_of_its_conditions_cost(tmp_path):
    """units / rate / chunks per condition; the long EANT2 run is the study's longest job (the
    trial rule's priority), and a study without rates raises instead of guessing."""
    rates = costs.read_rates("eant2_servoing", costs.read_units("eant2_servoing"))
    seconds = costs.job_seconds(get_study("eant2_servoing"), "quick")
    work = {w.condition: w for w in costs.work(get_study("eant2_servoing"), "quick")}
    chunks = {c.name: len(c.chunks) for c in costs.conditions("eant2_servoing", "quick")}
    for name, w in work.items():
        assert seconds[name] == pytest.approx(w.units / rates[w.unit] / chunks[name])
    assert max(seconds, key=seconds.get) == "eant2_long"
    exp, _ = _study_copy(tmp_path, "eant2_servoing")
    (exp / "eant2_servoing" / "rates.csv").unlink()
    with pytest.raises(RatesError, match="no rates file"):
        costs.job_seconds(get_study("eant2_servoing"), "quick", exp)


@pytest.mark.parametrize("text,message", [
    (HEAD + GOOD.replace("5000", "fast"), "unit 'world_steps': per_core_second 'fast' is not a positive"),
    (HEAD + GOOD.replace("5000", "-3"), "unit 'world_steps': per_core_second '-3' is not a positive"),
    (HEAD + GOOD.replace("5000", "nan"), "unit 'world_steps': per_core_second 'nan'"),
    (HEAD + GOOD.replace("5000", "0"), "per_core_second '0'"),
    (HEAD + GOOD.replace("world_steps,", "world_step,", 1), "unit 'world_step' is not a unit of s"),
    (HEAD + GOOD.replace("xor_per_s", "xor_gen_per_s"), "unit 'xor_generations': bench_key 'xor_gen_per_s'"),
    (HEAD + GOOD.splitlines()[0] + "\n", "no rate for unit 'xor_generations'"),
    (HEAD.replace("per_core_second", "rate") + GOOD, "columns ['unit', 'rate'"),
    (HEAD + "world_steps,5000\n", "2 fields, expected 5"),
])
def test_bad_rates_file_is_named(tmp_path, text, message):
    exp = _rates(tmp_path, text)
    with pytest.raises(RatesError) as exc:
        costs.read_rates("s", UNITS, exp)
    assert message in str(exc.value) and str(exp / "s" / "rates.csv") in str(exc.value)


def test_good_and_missing_rates_file(tmp_path):
    assert costs.read_rates("s", UNITS, _rates(tmp_path, HEAD + GOOD)) == \
        {"world_steps": 5000.0, "xor_generations": 20.0}
    with pytest.raises(RatesError, match="no rates file .*bench t --write-rates"):
        costs.read_rates("t", UNITS, tmp_path / "experiments")


def test_rates_text_takes_the_bench_figures_only():
    text = costs.rates_text(UNITS.values(), {"world_steps_per_s": 5123.456789, "xor_per_s": 20.0,
                                            "other": 1.0}, "m", "d")
    assert text == HEAD + "world_steps,5123.46,world_steps_per_s,m,d\nxor_generations,20,xor_per_s,m,d\n"
    with pytest.raises(KeyError, match="gave no 'xor_per_s'"):
        costs.rates_text(UNITS.values(), {"world_steps_per_s": 1.0}, "m", "d")


@pytest.mark.parametrize("study", STUDIES)
def test_every_study_declares_its_units_and_rates(study):
    spec = get_study(study)
    units = costs.read_units(study)  # experiments/<study>/units.csv
    assert units and all(isinstance(u, Unit) and u.name == k for k, u in units.items())
    assert callable(spec.part("bench").rates) and callable(spec.part("costs").unit_of)
    assert set(costs.read_rates(study, units)) == set(units)  # the committed rates.csv
    for scale in ("smoke", "quick", "paper"):
        work = costs.work(get_study(study), scale)
        assert {w.condition for w in work} == set(read_study(study)["conditions"])
        assert all(w.units > 0 and w.trials > 0 for w in work)


@pytest.fixture(scope="module")
def rows():
    return costs.cost_rows(registry())


def test_readme_block_is_the_commands_output(rows):
    block = costs.readme_cost_block(ROOT / "README.md")
    assert block is not None, "README.md has no cost block"
    assert block == costs.cost_block(rows), \
        "README.md's cost block is stale: run `python -m replication budgets --cost --write`"


@pytest.mark.parametrize("study", STUDIES)
def test_scales_csv_core_hours_are_the_tables(rows, study):
    path = EXPERIMENTS / study / "scales.csv"
    assert path.read_text() == costs.scales_text(study, rows), \
        f"{path} is stale: run `python -m replication budgets --cost --write`"


@pytest.mark.parametrize("study", STUDIES)
def test_run_costs_csv_is_the_cost_tables(study):
    """A claim's testable_at reads each condition's per-run core-hours from run_costs.csv."""
    path = EXPERIMENTS / study / costs.RUN_COSTS
    assert path.read_text() == costs.run_costs_text(get_study(study)), \
        f"{path} is stale: run `python -m replication budgets --cost --write`"


def test_cli_prints_the_table_with_the_total_last(capsys):
    assert main(["budgets", "neat_sane_gathering", "--cost"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[-1].startswith("paper_core_hours_total ")
    assert sum(line.startswith("| `neat_sane_gathering` |") for line in out) == 3

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("costs")]


def test_a_method_declares_the_individuals_its_generations_evaluate():
    """``Algorithm.individuals`` (counted without building the method) is the first ``ask``'s
    population of every condition whose work is counted by individuals, at every scale."""
    from replication.trial import make_setup

    seen = set()
    for study in STUDIES:
        for scale in SCALES:
            for cond in costs.conditions(study, scale):
                setup = make_setup(cond)
                n = cond.method_class.individuals(setup)
                key = (cond.method, repr(cond.method_params), cond.task, repr(cond.task_params))
                if n is None or key in seen:
                    continue
                seen.add(key)
                algo = cond.method_class.create(setup, np.random.default_rng(0))
                assert n == algo.ask().n_individuals, (study, scale, cond.name)
    assert len(seen) > 10
