"""Runs of a rigid body and of a payload on a passive chain: the arrays against the CLI's
`taut run --json` and its rig log, the simulated body by its momentum balance, the simulated chain
by its forward kinematics recomputed in numpy."""

import json

import numpy as np
import pytest

import taut
from conftest import body_cables, chain_fk, gravity_vector, rot, scenario_path

BODY, CHAIN = "kntu_vertical_line", "hybrid_line"


def run_both(cli, d, name, **kw):
    """The scenario, its Python run (writing a rig log), `taut run --json --rig-log` and the
    folder of both logs."""
    path = scenario_path(name)
    sc = taut.Scenario.load(path)
    r = taut.run(sc, rig_log=d / "py.csv", **kw)
    return sc, r, json.loads(cli("run", path, "--json", "--rig-log", d / "cli.csv")), d


@pytest.fixture(scope="module")
def body_run(cli, tmp_path_factory):
    return run_both(cli, tmp_path_factory.mktemp("body_run"), BODY)


@pytest.fixture(scope="module")
def chain_run(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("chain_run")
    return run_both(cli, d, CHAIN, rrd=d / "run.rrd")


def test_a_body_run_has_the_body_s_arrays(body_run):
    sc, r, _, _ = body_run
    n, m = len(r.time_s), sc.cable_count
    assert r.plan.kind == "body"
    assert r.true_pose.shape == (n, 3) and r.planned_pose.shape == (n, 3)
    assert r.orientation_error_rad.shape == (n,)
    assert r.joints_rad is None and r.arm_rad is None
    assert np.array_equal(r.true_pose[:, :2], r.true_position_m)
    assert np.array_equal(r.orientation_error_rad, r.planned_pose[:, 2] - r.true_pose[:, 2])
    for name in ["tension_n", "tension_mean_n", "motor_torque_nm", "slack"]:
        assert getattr(r, name).shape == (n, m), name


@pytest.mark.parametrize("which", ["body", "chain"])
def test_the_run_s_errors_and_tensions_are_the_cli_s(which, body_run, chain_run):
    sc, r, want, _ = body_run if which == "body" else chain_run
    assert r.summary == {**want, "wall_s": r.summary["wall_s"],
                         "real_time_factor": r.summary["real_time_factor"],
                         "us_per_step": r.summary["us_per_step"]}
    assert r.passed == want["passed"]
    # the largest error over the ticks is the CLI's
    assert np.max(r.tracking_error_m) == pytest.approx(want["tracking_error_max_m"], rel=1e-12)
    if which == "body":
        assert np.max(np.abs(r.orientation_error_rad)) == pytest.approx(
            want["orientation_error_max_rad"], rel=1e-12)
    else:
        assert np.max(np.abs(r.joint_error_rad)) == pytest.approx(want["joint_error_max_rad"], rel=1e-12)
    # no slack interval in the CLI's run: every cable taut at every tick, and slack where no tension
    assert want["slack_events"] == []
    assert not np.any(r.slack) and np.all(r.tension_n > 0.0)
    assert np.min(r.tension_n) >= np.min(want["tension_min_n"])


def test_the_simulated_body_obeys_the_impulse_momentum_balance(body_run):
    """M (v_k - v_{k-1}) = T (sum_i mean(t_i) u_i + M g) over each control period T, at the
    centre of mass (the body origin of this robot), with u_i from the robot file's geometry."""
    sc, r, _, _ = body_run
    plant = sc.plant.to_dict()
    assert plant["payload"]["com_body_m"] == [0.0, 0.0]
    mass, g = plant["payload"]["mass_kg"], gravity_vector(plant)
    exits, attach = body_cables(plant)
    mid = 0.5 * (r.true_pose[1:] + r.true_pose[:-1])
    at = mid[:, None, :2] + np.einsum("nij,mj->nmi", rot(mid[:, 2]), attach)
    d = exits[None] - at
    u = d / np.linalg.norm(d, axis=2, keepdims=True)
    period = np.diff(r.time_s)
    force = np.einsum("nm,nmk->nk", r.tension_mean_n[1:], u) + mass * g
    momentum = mass * np.diff(r.true_velocity_mps, axis=0)
    err = np.linalg.norm(momentum - force * period[:, None], axis=1) / period
    # measured 4.6e-5 M g (the tensions' ripple within a period; the mean is exact for a constant
    # direction)
    assert np.max(err) < 5e-4 * mass * np.linalg.norm(g), np.max(err)


def test_the_simulated_chain_s_payload_is_the_forward_kinematics_of_its_joints(chain_run):
    sc, r, _, _ = chain_run
    assert r.plan.kind == "chain" and r.true_pose.shape == (len(r.time_s), 3)
    assert r.joints_rad.shape == r.planned_joints_rad.shape == (len(r.time_s), 3)
    assert np.array_equal(r.joint_error_rad, r.planned_joints_rad - r.joints_rad)
    joints, phi = chain_fk(sc.plant.to_dict(), r.joints_rad)
    # the plant moves the chain in its joint coordinates: the payload it reports is the forward
    # kinematics of the joints it reports, here recomputed from the link lengths
    assert np.max(np.linalg.norm(joints[:, -1] - r.true_position_m, axis=1)) < 1e-12
    assert np.max(np.abs(phi - r.true_pose[:, 2])) < 1e-12
    # the controller aims at the plan: its reference joints are the plan's, whose forward
    # kinematics is the planned pose
    planned, planned_phi = chain_fk(sc.robot.to_dict(), r.planned_joints_rad)
    assert np.max(np.linalg.norm(planned[:, -1] - r.planned_position_m, axis=1)) < 1e-9
    assert np.max(np.abs(planned_phi - r.planned_pose[:, 2])) < 1e-9


@pytest.mark.parametrize("which", ["body", "chain"])
def test_the_run_s_files_are_the_cli_s(which, body_run, chain_run):
    """The rig log of a body's and a chain's run is the CLI's, byte for byte; a chain's Rerun
    recording is written."""
    _, r, _, d = body_run if which == "body" else chain_run
    py, cli_log = (d / "py.csv").read_text(), (d / "cli.csv").read_text()
    assert py == cli_log and len(py.splitlines()) > len(r.time_s) // 2
    if which == "chain":
        assert (d / "run.rrd").stat().st_size > 1000
