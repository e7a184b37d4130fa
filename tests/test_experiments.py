"""Section 4 experiments: grids, seeds, physics of the outcomes, figures, the compare CLI."""

import csv
import json

import numpy as np
import pytest

import elastolab as el
from elastolab.evaluation import analysis, comparison
from elastolab.evaluation import experiments as ex
from elastolab.presentation import experiment_figures as figures
from elastolab.presentation.tables import comparison_table
from elastolab.cli import main
from elastolab.evaluation.testbed import VIRTUAL_TESTBED

METHODS = ("fbc_damping", "fbc", "solid")


@pytest.fixture(scope="module")
def time_runs():
    return ex.run_experiment("time", runs=4, methods=METHODS, seed=5)


@pytest.fixture(scope="module")
def mass_runs():
    return ex.run_experiment("mass", runs=4, methods=METHODS, seed=5)


@pytest.fixture(scope="module")
def ideal_time():
    return ex.run_experiment("time", runs=2, ideal=True, methods=METHODS)


@pytest.fixture(scope="module")
def ideal_mass():
    return ex.run_experiment("mass", runs=2, ideal=True, methods=METHODS)


def test_grid_and_records(time_runs, mass_runs):
    assert time_runs.grid == el.PAPER.motion_times and mass_runs.grid == el.PAPER.plant_masses
    assert len(time_runs.records) == 3 * 5 * 4 and len(mass_runs.records) == 3 * 6 * 4
    assert {r["design_mass"] for r in mass_runs.records} == {0.281}
    assert {r["duration"] for r in mass_runs.records} == {0.4}
    assert time_runs.residuals("fbc").shape == (5, 4)
    assert np.all(time_runs.residuals("solid") > 0)


def test_seeded_experiments_are_reproducible(time_runs):
    again = ex.run_experiment("time", runs=4, methods=METHODS, seed=5)
    np.testing.assert_array_equal(again.residuals("fbc"), time_runs.residuals("fbc"))
    other = ex.run_experiment("time", runs=4, methods=METHODS, seed=6)
    assert not np.array_equal(other.residuals("fbc"), time_runs.residuals("fbc"))
    # runs of one case differ from each other (scatter and noise)
    assert np.unique(time_runs.residuals("fbc")[0]).size == 4


def test_ideal_plant_equals_the_exact_residual(ideal_time, ideal_mass):
    for T in el.PAPER.motion_times:
        u = el.design("fbc", el.rest_to_rest(0.55, T), el.TESTBED)
        assert ideal_time.at("fbc", T) == pytest.approx(el.residual_acceleration(u, el.TESTBED))
        assert np.all(ideal_time.at("fbc_damping", T) < 1e-6)  # exact design: nothing left
    plant = el.TESTBED.with_mass(0.098)
    u = el.design("fbc_damping", el.rest_to_rest(0.55, 0.4), el.TESTBED)  # designed for 281 g
    assert ideal_mass.at("fbc_damping", 0.098)[0] == pytest.approx(el.residual_acceleration(u, plant))


def test_testbed_costs_reduction_but_keeps_most(time_runs, ideal_time):
    solid = np.median(time_runs.at("solid", 0.4))
    for method in ("fbc", "fbc_damping"):
        testbed = el.reduction(np.median(time_runs.at(method, 0.4)), solid)
        ideal = el.reduction(ideal_time.at(method, 0.4)[0], ideal_time.at("solid", 0.4)[0])
        assert 0.8 < testbed < ideal <= 1.0


def test_light_mass_defeats_the_model_based_designs(mass_runs, ideal_mass):
    for results in (mass_runs, ideal_mass):
        light = {m: np.median(results.at(m, 0.098)) for m in METHODS}
        assert light["solid"] < light["fbc"] and light["solid"] < light["fbc_damping"]
        nominal = {m: np.median(results.at(m, 0.281)) for m in METHODS}
        assert nominal["fbc_damping"] < 0.1 * nominal["solid"]


def test_comparison_numbers(time_runs, mass_runs, ideal_time, ideal_mass):
    numbers = comparison.comparison(time_runs, mass_runs, ideal_time, ideal_mass)
    assert numbers["winner_98g"] == numbers["winner_98g_ideal"] == "solid"
    assert numbers["reduction_ideal"]["fbc_damping"] == pytest.approx(1.0, abs=1e-6)
    assert numbers["reduction"]["fbc_damping"] < numbers["reduction_ideal"]["fbc_damping"]
    assert set(numbers["reduction"]) == {"fbc", "fbc_damping"}
    # the paper: a reduction at every mass but 98 g, as the ideal plant shows for both FBC designs
    assert all(numbers["masses_reduced_ideal"][m] == [0.15, 0.2, 0.281, 0.35, 0.45] for m in METHODS[:2])
    assert set(numbers["masses_reduced"]) == {"fbc", "fbc_damping"}
    table = comparison_table(numbers).markdown()
    assert table.count("\n") == 8 and "| solid | solid | solid |" in table
    assert "| every mass but 98 g | " in table and "Markov" not in table
    assert "n/a (not available)" in table  # no Double DQN in these results


def test_comparison_puts_both_agents_against_the_paper():
    """With the Markov agent the table gains its reduction row and its masses row, marked as the course's."""
    methods = ("fbc_damping", "fbc", "dqn", "solid", "dqn_markov")
    runs = {(name, ideal): ex.run_experiment(name, runs=1, ideal=ideal, methods=methods)
            for name in ex.EXPERIMENTS for ideal in (False, True)}
    numbers = comparison.comparison(runs["time", False], runs["mass", False], runs["time", True],
                                    runs["mass", True])
    solid = runs["mass", True].median("solid")
    for method in ("dqn", "dqn_markov"):   # the masses listed are exactly those where it beats solid
        beats = [x for x, r, s in zip(runs["mass", True].grid, runs["mass", True].median(method), solid) if r < s]
        assert numbers["masses_reduced_ideal"][method] == beats and 0.098 not in beats
    rows = comparison_table(numbers).rows
    markov = [row for row in rows if "Markov" in row[0]]
    assert len(markov) == 2 and all(row[1].startswith("not in the paper") for row in markov)
    assert [r for r in rows if r[0].startswith("... Double DQN, Markov")][0][3] == (
        f"{100 * numbers['reduction_ideal']['dqn_markov']:.1f} %")


def test_failing_default_method_is_left_out_with_its_reason(monkeypatch):
    def untrained(reference, load):
        raise el.MethodUnavailable("checkpoint file 'agent.pt' does not exist")

    monkeypatch.setitem(el.METHODS, "dqn", untrained)
    results = ex.run_experiment("mass", runs=1)
    assert results.methods == ("fbc_damping", "fbc", "solid")
    assert "agent.pt" in results.unavailable["dqn"]
    assert "dqn" not in ex.signals()
    with pytest.raises(ValueError, match="agent.pt"):  # asked for by name: an error
        ex.run_experiment("mass", runs=1, methods=("dqn", "solid"))


def test_every_design_is_computed_once_per_motion_time(monkeypatch):
    calls = []

    def counting(reference, load):
        calls.append(reference.duration)
        return el.solid(reference, load)

    monkeypatch.setitem(el.METHODS, "dqn", counting)
    assert ex.available_methods() == ("fbc_damping", "fbc", "dqn", "solid")
    ex.run_experiment("time", runs=3, methods=("dqn",))
    assert sorted(calls) == list(el.PAPER.motion_times)
    calls.clear()
    ex.run_experiment("mass", runs=3, methods=("dqn",))
    assert calls == [0.4]


def test_figures_are_marked_simulated(time_runs):
    figure = figures.figure_boxes(time_runs)
    visible = [ax for ax in figure.axes if ax.get_visible()]
    assert [ax.get_title() for ax in visible] == ["(a) FBC damping", "(b) FBC", "(d) solid"]
    texts = [t.get_text() for t in figure.texts]
    assert any("simulated" in t and "virtual testbed" in t for t in texts)
    recordings = ex.signals(methods=METHODS)
    figure = figures.figure_signals(recordings)
    assert len(figure.axes) == 2 and any("simulated" in t.get_text() for t in figure.texts)


@pytest.mark.parametrize(
    "kwargs, match",
    [({"experiment": "speed"}, "experiment"), ({"experiment": "time", "runs": 0}, "runs"),
     ({"experiment": "time", "runs": 2.5}, "runs"), ({"experiment": "mass", "seed": -1}, "seed"),
     ({"experiment": "mass", "methods": ("magic",)}, "method")],
)
def test_bad_experiment_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ex.run_experiment(**kwargs)


def test_compare_cli_writes_figures_and_runs(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["compare", "--experiment", "mass", "--runs", "2", "--out", str(out)]) == 0
    assert "virtual testbed" in capsys.readouterr().out
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no temporary folder left behind
    for name in ("fig5_mass.png", "fig5_mass.svg", "runs_mass.csv", "runs_mass.json"):
        assert (out / name).stat().st_size > 0
    assert (out / "fig5_mass.png").read_bytes().startswith(b"\x89PNG")
    assert "simulated" in (out / "fig5_mass.svg").read_text()
    with open(out / "runs_mass.csv") as handle:
        rows = list(csv.DictReader(handle))
    methods = {row["method"] for row in rows}
    assert {"solid", "fbc", "fbc_damping"} <= methods
    assert len(rows) == len(methods) * 6 * 2
    saved = json.loads((out / "runs_mass.json").read_text())
    assert saved["records"][0]["residual"] == pytest.approx(float(rows[0]["residual"]))


def test_compare_cli_ideal_time(tmp_path, capsys):
    assert main(["compare", "--experiment", "time", "--runs", "1", "--ideal", "--out",
                 str(tmp_path / "out"), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["ideal"] and (tmp_path / "out" / "fig4_motion_time_ideal.svg").exists()
    assert (tmp_path / "out" / "fig3_signals_ideal.png").exists()


def test_compare_cli_refuses_an_existing_output_before_any_work(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(ex, "run_experiment", lambda *a, **k: pytest.fail("work started"))
    (tmp_path / "old").mkdir()
    assert main(["compare", "--out", str(tmp_path / "old")]) == 2
    assert "--out must not exist yet (pass --force" in capsys.readouterr().err
    assert main(["compare", "--out", ""]) == 2
    assert "--out must name a folder" in capsys.readouterr().err
    assert main(["compare", "--out", str(tmp_path / "missing" / "out")]) == 2
    assert "--out must be inside an existing folder" in capsys.readouterr().err
    assert main(["compare", "--seed", "-1", "--out", str(tmp_path / "new")]) == 2
    assert not (tmp_path / "new").exists()


def test_compare_cli_force_replaces_the_output_when_complete(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "stale.txt").write_text("old")
    assert main(["compare", "--experiment", "time", "--runs", "1", "--ideal", "--methods",
                 "solid,fbc", "--out", str(out), "--force"]) == 0
    assert not (out / "stale.txt").exists() and (out / "runs_time_ideal.csv").exists()


@pytest.mark.parametrize(
    "argv, match",
    [(["--runs", "0"], "--runs must be an integer >= 1"),
     (["--seed", "-3"], "--seed must be an integer >= 0"),
     (["--methods", "solid,warp"], "--methods must be one of"),
     (["--experiment", "speed"], "invalid choice"),
     (["--runs", "nan"], "invalid int value")],
)
def test_compare_cli_bad_input_one_line_exit_2(argv, match, capsys, tmp_path):
    try:
        code = main(["compare", "--out", str(tmp_path / "out"), *argv])
    except SystemExit as stop:  # argparse's own errors
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1


@pytest.mark.parametrize("mass", [0.098, 0.15, 0.2, 0.35, 0.45])
@pytest.mark.parametrize("stiffness_factor", [1.0, 0.9, 1.3])
def test_fbc_residual_is_the_mismatch_factor_times_solid_without_damping(mass, stiffness_factor):
    """Independent oracle: for an undamped load the FBC residual is |1 - w_p^2/w_d^2| x solid's."""
    believed = el.ElasticLoad(0.281, 702.0, 0.0)
    plant = el.ElasticLoad(mass, 702.0 * stiffness_factor, 0.0)
    reference = el.rest_to_rest(0.55, 0.4)
    fbc = el.residual_acceleration(el.design("fbc", reference, believed), plant)
    solid = el.residual_acceleration(reference, plant)
    assert fbc == pytest.approx(analysis.mismatch_factor(plant, believed) * solid, rel=1e-6, abs=1e-9)


def test_light_mass_break_even_is_half_the_design_mass():
    sweep = analysis.mass_sweep([0.135, 0.146], methods=("solid", "fbc"))
    assert sweep["fbc"][0] > sweep["solid"][0] and sweep["fbc"][1] < sweep["solid"][1]


@pytest.mark.parametrize("target", [0.85, 0.9, 0.99])
def test_stiffness_error_for_reduction_is_one_minus_target(target):
    low, high = analysis.stiffness_error_for_reduction(target)
    assert high == pytest.approx(1 - target, rel=0.02) and low == pytest.approx(target - 1, rel=0.02)


@pytest.mark.parametrize("target", [0.0, 1.0, float("nan")])
def test_stiffness_error_rejects_bad_targets(target):
    with pytest.raises(ValueError, match="target"):
        analysis.stiffness_error_for_reduction(target)


def test_effect_breakdown_orders_the_effects():
    parts = ex.effect_breakdown("fbc_damping", runs=3)
    assert list(parts) == ["none", *ex.EFFECT_GROUPS, "all"]
    assert parts["none"] < 1e-8 and parts["start jitter"] < 1e-3
    assert parts["sensor noise"] > 2 * VIRTUAL_TESTBED.noise_object
    assert parts["all"] >= max(v for k, v in parts.items() if k != "all") * 0.8


def test_chapter_4_exercises_are_registered_and_computed():
    from elastolab.course import check

    assert check("4.2", 0.1)
    assert not check("4.2", 10.0)  # percent instead of fraction
    solid = el.residual_acceleration(el.rest_to_rest(0.55, 0.4), el.TESTBED.with_mass(0.15))
    assert check("4.1", analysis.mismatch_factor(el.TESTBED.with_mass(0.15)) * solid)
