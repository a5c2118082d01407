"""Plans of rigid bodies and of payloads on a passive chain: the arrays checked by finite
differences, by Newton-Euler on the body rebuilt from the robot file, by the chain's forward
kinematics and energy balance recomputed in numpy, and against the CLI's own outputs."""

import json

import numpy as np
import pytest

import taut
from conftest import body_cables, central, chain_fk, cross, gravity_vector, perp, read_csv, rot, scenario_path

BODIES = ["kntu_vertical_line", "kntu_vertical_rotation", "kntu_horizontal_turning_line",
          "suspended_3cable_waypoints"]
CHAINS = ["hybrid_line", "hybrid_rotation", "hybrid_line_smooth"]


@pytest.fixture(scope="module", params=BODIES)
def body(request):
    sc = taut.Scenario.load(scenario_path(request.param))
    return sc, taut.plan(sc, rate_hz=2000.0)


@pytest.fixture(scope="module", params=CHAINS)
def chain(request):
    sc = taut.Scenario.load(scenario_path(request.param))
    return sc, taut.plan(sc, rate_hz=2000.0)


def test_a_body_plan_has_the_body_s_arrays(body):
    sc, p = body
    n, m = len(p.time_s), sc.cable_count
    assert p.kind == "body" and p.verified and p.envelope is None and p.joints_rad is None
    for name in ["pose", "pose_velocity", "pose_acceleration"]:
        assert getattr(p, name).shape == (n, 3), name
    assert p.tension_n.shape == (n, m) and p.cable_length_m.shape == (n, m)
    assert np.array_equal(p.position_m, p.pose[:, :2])
    assert np.array_equal(p.velocity_mps, p.pose_velocity[:, :2])
    assert p.time_s[0] == 0.0 and p.time_s[-1] == p.tf_s
    assert np.allclose(np.diff(p.time_s)[:-1], 1.0 / 2000.0)


def test_the_body_s_rates_are_the_derivatives_of_its_pose(body):
    _, p = body
    t, q, qd, qdd = p.time_s, p.pose, p.pose_velocity, p.pose_acceleration
    inner = slice(0, -1)  # central differences on the uniform steps
    v_err = np.abs(central(t, q) - qd[1:-1])[inner]
    a_err = np.abs(central(t, qd) - qdd[1:-1])[inner]
    for k in range(3):
        scale_v, scale_a = np.max(np.abs(qd[:, k])), np.max(np.abs(qdd[:, k]))
        if scale_v == 0.0:
            assert np.max(np.abs(q[:, k] - q[0, k])) < 1e-12  # a coordinate that does not move
            continue
        assert np.max(v_err[:, k]) < 5e-4 * scale_v, k
        assert np.max(a_err[:, k]) < 1e-2 * scale_a, k
    assert np.max(np.abs(central(t, p.l) - p.ld[1:-1])[inner]) < 2e-3 * np.max(p.ld)


def test_the_body_s_tensions_give_its_motion_by_newton_euler(body):
    """sum T_i u_i + M g = M a_G and sum T_i (r_i - c) x u_i = I_G phidd, about the centre of mass,
    with the cables rebuilt from the robot file's exits and attachments."""
    sc, p = body
    robot = sc.robot.to_dict()
    exits, attach = body_cables(robot)
    pay = robot["payload"]
    mass, inertia, com_b = pay["mass_kg"], pay["inertia_kgm2"], np.array(pay["com_body_m"], float)
    g = gravity_vector(robot)
    x, phi = p.pose[:, :2], p.pose[:, 2]
    xdd, phid, phidd = p.pose_acceleration[:, :2], p.pose_velocity[:, 2], p.pose_acceleration[:, 2]
    R = rot(phi)
    r = np.einsum("nij,mj->nmi", R, attach)  # attachments from the origin, world axes
    d = exits[None] - (x[:, None] + r)
    length = np.linalg.norm(d, axis=2)
    u = d / length[..., None]
    assert np.max(np.abs(length - p.cable_length_m)) < 1e-12
    c = np.einsum("nij,j->ni", R, com_b)
    a_com = xdd + perp(c) * phidd[:, None] - c * (phid**2)[:, None]
    force = np.einsum("nm,nmk->nk", p.tension_n, u)
    moment = np.einsum("nm,nm->n", p.tension_n, cross(r - c[:, None], u))
    scale = mass * (np.linalg.norm(g) + np.max(np.linalg.norm(xdd, axis=1)))
    assert np.max(np.linalg.norm(force + mass * g - mass * a_com, axis=1)) < 1e-9 * scale
    assert np.max(np.abs(moment - inertia * phidd)) < 1e-9 * scale * np.max(np.linalg.norm(attach, axis=1))
    lo, hi = sc.robot.tension_bounds_n
    assert np.min(p.tension_n) >= lo - 1e-6 and np.max(p.tension_n) <= hi + 1e-6


def test_a_chain_plan_has_the_chain_s_arrays(chain):
    sc, p = chain
    n, m = len(p.time_s), sc.cable_count
    robot = sc.robot.to_dict()
    f = len(robot["chain"]["links"]) + (0 if robot["chain"].get("payload_joint") == "welded" else 1)
    assert p.kind == "chain" and p.verified and p.envelope is None
    for name in ["joints_rad", "joint_velocity_radps", "joint_acceleration_radps2"]:
        assert getattr(p, name).shape == (n, f), name
    assert p.pose.shape == (n, 3)  # the welded platform's pose
    assert p.tension_n.shape == (n, m) and p.cable_length_m.shape == (n, m)


def test_the_chain_s_payload_is_the_forward_kinematics_of_its_joints(chain):
    sc, p = chain
    robot = sc.robot.to_dict()
    joints, phi = chain_fk(robot, p.joints_rad)
    assert np.max(np.abs(joints[:, -1] - p.position_m)) < 1e-12
    assert np.max(np.abs(phi - p.pose[:, 2])) < 1e-12
    # the cables from the exits to the platform's attachments
    exits, attach = body_cables(robot)
    at = p.position_m[:, None] + np.einsum("nij,mj->nmi", rot(phi), attach)
    assert np.max(np.abs(np.linalg.norm(exits[None] - at, axis=2) - p.cable_length_m)) < 1e-12
    # and the sampled rates are the derivatives of the sampled joints and pose
    t, inner = p.time_s, slice(0, -1)
    for y, yd in [(p.joints_rad, p.joint_velocity_radps), (p.pose, p.pose_velocity),
                  (p.joint_velocity_radps, p.joint_acceleration_radps2),
                  (p.pose_velocity, p.pose_acceleration)]:
        err = np.abs(central(t, y) - yd[1:-1])[inner]
        scale = np.max(np.abs(yd), axis=0)
        moving = scale > 1e-9  # a constant orientation's rate is rounding noise
        assert np.all(np.max(err, axis=0)[moving] < 2e-2 * scale[moving])


def test_the_chain_s_cables_supply_its_mechanical_energy(chain):
    """The change of the links' and the platform's kinetic + potential energy is the work of the
    cables' tensions, -sum T_i dl_i, everything recomputed in numpy from the robot file."""
    sc, p = chain
    robot = sc.robot.to_dict()
    ch, pay = robot["chain"], robot["payload"]
    q, qd = p.joints_rad, p.joint_velocity_radps
    n = len(ch["links"])
    g = gravity_vector(robot)
    joints, phi = chain_fk(robot, q)
    kinetic = np.zeros(len(q))
    potential = np.zeros(len(q))
    # each link: its centre of mass in its frame, its absolute angle q_k
    joint_v = np.zeros((len(q), 2))
    for k, lk in enumerate(ch["links"]):
        c = np.einsum("nij,j->ni", rot(q[:, k]), np.array(lk["com_m"], float))
        v = joint_v + perp(c) * qd[:, k, None]
        kinetic += 0.5 * lk["mass_kg"] * np.sum(v**2, axis=1) + 0.5 * lk["inertia_kgm2"] * qd[:, k] ** 2
        potential -= lk["mass_kg"] * (joints[:, k] + c) @ g
        step = lk["length_m"] * np.stack([np.cos(q[:, k]), np.sin(q[:, k])], -1)
        joint_v = joint_v + perp(step) * qd[:, k, None]
    omega = qd[:, n - 1]  # the welded platform turns with the last link
    c = np.einsum("nij,j->ni", rot(phi), np.array(pay["com_body_m"], float))
    v = joint_v + perp(c) * omega[:, None]
    kinetic += 0.5 * pay["mass_kg"] * np.sum(v**2, axis=1) + 0.5 * pay["inertia_kgm2"] * omega**2
    potential -= pay["mass_kg"] * (joints[:, -1] + c) @ g
    assert np.max(np.abs(joint_v - p.velocity_mps)) < 1e-9 * np.max(np.abs(joint_v)) + 1e-15
    # the work of the tensions over each step (trapezoid) against the energy's change, summed
    # from the start: a profile's acceleration may jump (the smooth timing's), the energy does not
    tension = 0.5 * (p.tension_n[1:] + p.tension_n[:-1])
    work = -np.sum(tension * np.diff(p.cable_length_m, axis=0), axis=1)
    energy = kinetic + potential
    drift = np.cumsum(np.diff(energy) - work)
    scale = np.max(np.abs(energy - energy[0]))
    assert scale > 0
    assert np.max(np.abs(drift)) < 1e-5 * scale, (np.max(np.abs(drift)), scale)


@pytest.mark.parametrize(
    "name, timing",
    [("kntu_vertical_line", None), ("kntu_vertical_line", "time_optimal"),
     ("suspended_3cable_waypoints", None), ("hybrid_line", None), ("hybrid_line", "time_optimal")],
)
def test_body_and_chain_plans_are_the_cli_s(cli, tmp_path, name, timing):
    path = scenario_path(name)
    extra = ["--timing", timing.replace("_", "-")] if timing else []
    want = json.loads(cli("plan", path, "--json", "--csv", tmp_path / "p.csv", *extra))
    p = taut.plan(taut.Scenario.load(path), timing=timing)
    assert p.tf_s == want["tf_s"]
    assert p.summary == want
    timed = read_csv(tmp_path / "p.timed.csv")
    assert np.array_equal(timed["time_s"], p.time_s)
    assert np.allclose(timed["x_m"], p.position_m[:, 0], rtol=0, atol=1e-12)
    assert np.allclose(timed["orientation_rad"], p.pose[:, 2], rtol=0, atol=1e-12)
    for i in range(p.tension_n.shape[1]):
        assert np.allclose(timed[f"tension{i + 1}_n"], p.tension_n[:, i], rtol=1e-12, atol=1e-9)
    if p.kind == "chain":
        for k in range(p.joints_rad.shape[1]):
            assert np.allclose(timed[f"q{k + 1}_rad"], p.joints_rad[:, k], rtol=0, atol=1e-12)


def test_a_point_plan_has_no_pose_and_its_cable_lengths():
    sc = taut.Scenario.load(scenario_path("point_mass_3cable_line"))
    p = taut.plan(sc, rate_hz=200.0)
    assert p.kind == "point" and p.pose is None and p.joints_rad is None
    exits = np.array([c["exit_point_m"] for c in sc.robot.to_dict()["cables"]], float)
    length = np.linalg.norm(exits[None] - p.position_m[:, None], axis=2)
    assert np.max(np.abs(length - p.cable_length_m)) < 1e-12


@pytest.mark.parametrize("name", ["kntu_vertical_line", "hybrid_line"])
def test_a_planner_key_that_means_nothing_for_the_kind_names_itself(name):
    sc = taut.Scenario.load(scenario_path(name))
    with pytest.raises(taut.ScenarioError) as e:
        sc.set("planner.time_scale", 2.0)
    assert e.value.key == "planner.time_scale" and e.value.value == "2"
    assert "does not apply to a " + ("rigid body" if name.startswith("kntu") else "chain") in e.value.reason
    assert sc.get("planner.time_scale") is None  # the scenario is unchanged
    assert taut.plan(sc, rate_hz=10.0).verified
