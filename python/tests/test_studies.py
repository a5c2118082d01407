"""Studies: robust, sweep and sew against their definitions, the closed forms and the CLI."""

import json
import tomllib

import numpy as np
import pytest

import taut
from conftest import ROBOTS, exit_points, gravity_vector, read_csv, scenario_path


def test_robust_samples_stay_in_their_distributions_and_are_reproducible(cli):
    path = scenario_path("t1_uncertain_plant")
    sc = taut.Scenario.load(path)
    a = taut.robust(sc, samples=6, seed=3)
    b = taut.robust(sc, samples=6, seed=3)
    for k in a.table:
        if k != "error":
            assert np.array_equal(a.table[k], b.table[k]), k
    mass, friction = a.table["payload_mass_kg"], a.table["drive_coulomb_friction_nm"]
    assert np.all((1.9 <= mass) & (mass <= 2.06))
    assert np.all((0.0 <= friction) & (friction <= 0.02))
    c = taut.robust(sc, samples=6, seed=4)
    assert not np.array_equal(a.table["payload_mass_kg"], c.table["payload_mass_kg"])
    slack_any = np.any([a.table[f"slack{i + 1}"] for i in range(sc.cable_count)], axis=0)
    assert a.summary["slack_probability"] == pytest.approx(np.mean(slack_any))
    cli_summary = json.loads(cli("robust", path, "--samples", 6, "--seed", 3, "--json"))
    for key in ["slack_probability", "slack_probability_ci95", "per_cable", "tracking_error_max_m", "worst"]:
        assert a.summary[key] == cli_summary[key], key


def test_robust_without_uncertainty_names_the_table():
    with pytest.raises(taut.ScenarioError, match="uncertainty"):
        taut.robust(taut.Scenario.load(scenario_path("paper_t1_line")), samples=2)


def test_sweep_of_the_speed_limit_follows_the_quintic_closed_form(cli, tmp_path):
    path = scenario_path("point_mass_2cable_line")
    sc = taut.Scenario.load(path)
    spec = sc.to_dict()
    length = np.linalg.norm(np.subtract(spec["path"]["end_m"], spec["path"]["start_m"]))
    s = taut.sweep(sc, {"limits.speed_limit_mps": (0.5, 1.5, 3)})
    v = s.table["limits.speed_limit_mps"]
    assert list(v) == pytest.approx([0.5, 1.0, 1.5])
    # each run binds the speed limit: tf = 15/8 L / v
    assert s.table["tf_s"] == pytest.approx(15.0 / 8.0 * length / v, rel=1e-9)
    assert s.summary["runs"] == 3 and s.passed
    cli(
        "sweep", path, "--vary", "limits.speed_limit_mps=0.5..1.5:3", "--csv", tmp_path / "s.csv"
    )
    csv = read_csv(tmp_path / "s.csv")
    assert np.array_equal(csv["tf_s"], s.table["tf_s"])
    assert np.array_equal(csv["tension_min2_n"], s.table["tension_min2_n"])


def test_sweep_names_a_bad_key():
    sc = taut.Scenario.load(scenario_path("point_mass_2cable_line"))
    with pytest.raises(taut.ScenarioError) as e:
        taut.sweep(sc, {"limits.speed_limit_mpss": (0.5, 1.5, 3)})
    assert "speed_limit_mpss" in str(e.value)


def test_sew_tensions_are_the_static_equilibrium(cli):
    path = ROBOTS / "point_mass_2cable.toml"
    with open(path, "rb") as f:
        robot = tomllib.load(f)
    w = taut.sew(path, nx=12, ny=15)
    t = w.table
    x = np.column_stack([t["x_m"], t["y_m"]])
    exits = exit_points(robot)
    weight = robot["payload"]["mass_kg"] * gravity_vector(robot)
    feasible = t["class"] == "feasible"
    slack = t["class"] == "slack"
    assert feasible.sum() + slack.sum() > 0 and len(x) == 12 * 15
    for k in range(len(x)):
        d = exits - x[k]
        u = (d / np.linalg.norm(d, axis=1, keepdims=True)).T  # columns: unit vectors
        tension = np.linalg.solve(u, -weight)
        if feasible[k]:
            assert [t["tension1_n"][k], t["tension2_n"][k]] == pytest.approx(tension, rel=1e-9)
        if slack[k]:
            assert np.min(tension) < 0.0
    cli_summary = json.loads(cli("sew", path, "--json", "--nx", 12, "--ny", 15))
    assert w.summary == cli_summary
