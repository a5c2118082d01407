"""Runs: the simulated plant checked by the impulse-momentum balance on its payload, and the
arrays against the CLI's CSV."""

import json
import threading
import time

import numpy as np
import pytest

import taut
from conftest import exit_points, gravity_vector, read_csv, scenario_path, unit_vectors


@pytest.fixture(scope="module")
def pm3():
    sc = taut.Scenario.load(scenario_path("point_mass_3cable_line"))
    return sc, taut.run(sc)


def test_arrays_are_sized_by_the_robot(pm3):
    sc, r = pm3
    n = len(r.time_s)
    for name in ["tension_n", "tension_mean_n", "commanded_tension_n", "planned_tension_n",
                 "motor_torque_nm", "drive_torque_nm", "pulley_angle_rad", "slack",
                 "friction_torque_nm", "wrap_angle_rad"]:
        assert getattr(r, name).shape == (n, sc.cable_count), name
    assert r.slack.dtype == np.bool_
    assert r.true_position_m.shape == (n, 2)
    assert r.arm_rad is None
    arm = taut.run(taut.Scenario.load(scenario_path("paper_t1_line")), every=50)
    assert arm.arm_rad.shape == (len(arm.time_s), 2)


def test_payload_obeys_the_impulse_momentum_balance(pm3):
    """m (v_k - v_{k-1}) = T (sum_i mean(t_i) u_i + m g) over each control period T."""
    sc, r = pm3
    plant = sc.plant.to_dict()
    m_kg, g = plant["payload"]["mass_kg"], gravity_vector(plant)
    t, v = r.time_s, r.true_velocity_mps
    period = np.diff(t)
    mid = 0.5 * (r.true_position_m[1:] + r.true_position_m[:-1])
    u = unit_vectors(exit_points(plant), mid)
    force = np.einsum("nm,nmk->nk", r.tension_mean_n[1:], u) + m_kg * g
    momentum = m_kg * np.diff(v, axis=0)
    err = np.linalg.norm(momentum - force * period[:, None], axis=1) / period
    # the mean force over the period balances the momentum change to a small fraction of m g
    assert np.max(err) < 0.02 * m_kg * np.linalg.norm(g), np.max(err)


def test_tracking_error_and_slack_agree_with_the_summary(pm3):
    _, r = pm3
    assert np.max(r.tracking_error_m) == pytest.approx(r.summary["tracking_error_max_m"], rel=1e-12)
    # the summary's extremes are over every physics step, the arrays hold the control ticks
    tick_min, step_min = np.min(r.tension_n, axis=0), np.array(r.summary["tension_min_n"])
    assert np.all(tick_min >= step_min) and np.allclose(tick_min, step_min, rtol=1e-3)
    # a cable is slack exactly where it carries no tension
    assert np.array_equal(r.slack, r.tension_n <= 0.0)
    by_name = {c["name"]: c for c in r.checks}
    assert by_name["tracking_error_max_m"]["value"] == pytest.approx(r.summary["tracking_error_max_m"])
    assert r.passed == all(c["passed"] for c in r.checks)


@pytest.mark.parametrize("name", ["point_mass_3cable_line", "paper_t1_line"])
def test_arrays_equal_the_cli_csv(cli, tmp_path, name):
    path = scenario_path(name)
    summary = json.loads(cli("run", path, "--json", "--csv", tmp_path / "run.csv"))
    r = taut.run(taut.Scenario.load(path))
    csv = read_csv(tmp_path / "run.csv")
    assert np.array_equal(csv["time_s"], r.time_s)
    assert r.summary["tf_s"] == summary["tf_s"]
    assert r.summary["tracking_error_max_m"] == summary["tracking_error_max_m"]
    for i in range(r.tension_n.shape[1]):
        assert np.array_equal(csv[f"tension{i + 1}_n"], r.tension_n[:, i])
        assert np.array_equal(csv[f"motor_torque{i + 1}_nm"], r.motor_torque_nm[:, i])
        assert np.array_equal(csv[f"slack{i + 1}"] == 1.0, r.slack[:, i])
    assert np.array_equal(csv["true_x_m"], r.true_position_m[:, 0])


def test_runs_are_deterministic_and_every_thins_the_ticks(pm3):
    sc, r = pm3
    again = taut.run(sc)
    assert np.array_equal(r.tension_n, again.tension_n)
    thin = taut.run(sc, every=10)
    assert np.array_equal(thin.tension_n, r.tension_n[::10])


def test_the_gil_is_released_while_simulating():
    """A Python thread keeps running while another simulates."""
    sc = taut.Scenario.load(scenario_path("paper_t1_line"))
    done = threading.Event()
    result = {}

    def work():
        start = time.perf_counter()
        result["run"] = taut.run(sc, every=100)
        result["s"] = time.perf_counter() - start
        done.set()

    stamps = []
    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
        time.sleep(0.002)
    th.join()
    gaps = np.diff(stamps)
    assert result["s"] > 0.01
    assert len(stamps) > 5 and np.max(gaps) < 0.5 * result["s"], (np.max(gaps), result["s"])


def test_a_rerun_recording_is_written(tmp_path):
    f = tmp_path / "t1.rrd"
    taut.run(taut.Scenario.load(scenario_path("point_mass_2cable_line")), every=100, rrd=f)
    assert f.stat().st_size > 1000
