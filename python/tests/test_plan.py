"""Plans: checked by Newton's law on the robot's geometry, finite differences, the quintic's
closed form and the CLI's own outputs."""

import json

import numpy as np
import pytest

import taut
from conftest import exit_points, gravity_vector, read_csv, scenario_path, unit_vectors

POINT_MASS = ["point_mass_2cable_line", "point_mass_3cable_line", "point_mass_4cable_circle"]


@pytest.mark.parametrize("name", POINT_MASS)
def test_plan_tensions_satisfy_newtons_law(name):
    sc = taut.Scenario.load(scenario_path(name))
    robot = sc.robot.to_dict()
    p = taut.plan(sc, rate_hz=500.0)
    m_kg = robot["payload"]["mass_kg"]
    g = gravity_vector(robot)
    u = unit_vectors(exit_points(robot), p.position_m)
    assert p.tension_n.shape == (len(p.time_s), sc.cable_count)
    force = np.einsum("nm,nmk->nk", p.tension_n, u) + m_kg * g
    residual = force - m_kg * p.acceleration_mps2
    assert np.max(np.abs(residual)) < 1e-6 * m_kg * np.linalg.norm(g)
    lo, hi = sc.robot.tension_bounds_n
    assert np.all(p.tension_n >= lo - 1e-6) and np.all(p.tension_n <= hi + 1e-6)


@pytest.mark.parametrize("name", ["point_mass_2cable_line", "paper_t1_line", "t1_time_optimal"])
def test_plan_kinematics_by_finite_differences(name):
    p = taut.plan(taut.Scenario.load(scenario_path(name)), rate_hz=2000.0)
    t, x, v = p.time_s, p.position_m, p.velocity_mps
    # uniform steps but the last, which ends at tf
    assert np.allclose(np.diff(t)[:-1], 1.0 / 2000.0) and t[-1] == p.tf_s
    v_fd = (x[2:] - x[:-2]) / (t[2:] - t[:-2])[:, None]
    a_fd = (v[2:] - v[:-2]) / (t[2:] - t[:-2])[:, None]
    scale_v, scale_a = np.max(np.abs(v)), np.max(np.abs(p.acceleration_mps2))
    inner = slice(0, -1)  # central differences on the uniform steps
    assert np.max(np.abs(v_fd - v[1:-1])[inner]) < 5e-3 * scale_v
    # a time-optimal profile's acceleration jumps at its switches: judge the samples between them
    a_err = np.linalg.norm(a_fd - p.acceleration_mps2[1:-1], axis=1)[inner]
    assert np.percentile(a_err, 95) < 2e-2 * scale_a
    ld_fd = (p.l[2:] - p.l[:-2]) / (t[2:] - t[:-2])
    assert np.max(np.abs(ld_fd - p.ld[1:-1])[inner]) < 5e-3 * np.max(p.ld)


def test_quintic_line_is_the_closed_form():
    sc = taut.Scenario.load(scenario_path("point_mass_2cable_line"))
    spec = sc.to_dict()
    a, b = np.array(spec["path"]["start_m"]), np.array(spec["path"]["end_m"])
    length = np.linalg.norm(b - a)
    v_lim = spec["limits"]["speed_limit_mps"]
    p = taut.plan(sc)
    assert p.summary["binding"] == "velocity"
    # a quintic rest-to-rest profile peaks at 15/8 L / tf
    assert p.tf_s == pytest.approx(15.0 / 8.0 * length / v_lim, rel=1e-9)
    tau = p.time_s / p.tf_s
    s = length * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
    assert np.max(np.abs(p.l - s)) < 1e-9
    x = a + np.outer(s / length, b - a)
    assert np.max(np.abs(p.position_m - x)) < 1e-9
    assert np.max(np.linalg.norm(p.velocity_mps, axis=1)) <= v_lim * (1 + 1e-9)


@pytest.mark.parametrize(
    "name, timing",
    [("paper_t1_line", None), ("paper_t1_line", "time_optimal"), ("point_mass_3cable_line", None)],
)
def test_plan_matches_the_cli(cli, tmp_path, name, timing):
    path = scenario_path(name)
    extra = ["--timing", timing.replace("_", "-")] if timing else []
    summary = json.loads(cli("plan", path, "--json", "--csv", tmp_path / "p.csv", *extra))
    p = taut.plan(taut.Scenario.load(path), timing=timing)
    assert p.tf_s == summary["tf_s"]
    assert p.summary["tension_min_n"] == summary["tension_min_n"]
    timed = read_csv(tmp_path / "p.timed.csv")
    assert np.array_equal(timed["time_s"], p.time_s)
    for i in range(p.tension_n.shape[1]):
        assert np.allclose(timed[f"tension{i + 1}_n"], p.tension_n[:, i], rtol=1e-12, atol=1e-9)


def test_plans_are_deterministic():
    sc = taut.Scenario.load(scenario_path("point_mass_3cable_time_optimal"))
    a, b = taut.plan(sc), taut.plan(sc)
    assert a.tf_s == b.tf_s
    assert np.array_equal(a.tension_n, b.tension_n)
    assert np.array_equal(a.envelope["ldd_sup"], b.envelope["ldd_sup"])


def test_a_bad_timing_is_a_value_error():
    with pytest.raises(ValueError, match="quintic"):
        taut.plan(taut.Scenario.load(scenario_path("paper_t1_line")), timing="fastest")
