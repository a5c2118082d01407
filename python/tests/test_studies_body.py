"""Studies of rigid bodies and chains: the body's workspace map by its static equilibrium
rebuilt in numpy, sweeps and Monte Carlo studies against the CLI's, and what is still refused."""

import json

import numpy as np
import pytest

import taut
from conftest import (
    ROBOTS, ROOT, body_cables, chain_fk, cross, gravity_vector, read_csv, rot, scenario_path,
)


def test_the_sew_of_a_body_is_its_static_equilibrium(cli):
    path = ROBOTS / "suspended_3cable_body.toml"
    robot = taut.Robot.load(path).to_dict()
    phi = 0.1
    w = taut.sew(path, nx=8, ny=10, orientation_rad=phi)
    t = w.table
    exits, attach = body_cables(robot)
    pay = robot["payload"]
    weight = pay["mass_kg"] * gravity_vector(robot)
    R = rot(np.array([phi]))[0]
    r, c = attach @ R.T, R @ np.array(pay["com_body_m"], float)
    feasible, slack = t["class"] == "feasible", t["class"] == "slack"
    assert feasible.sum() > 5 and slack.sum() > 0
    lo = robot["limits"]["tension_min_n"]
    for k in range(len(t["x_m"])):
        x = np.array([t["x_m"][k], t["y_m"][k]])
        d = exits - (x + r)
        u = d / np.linalg.norm(d, axis=1, keepdims=True)
        W = np.vstack([u.T, cross(r, u)])  # columns (u_i, r_i x u_i)
        # at rest the cables carry the weight and its moment about the origin
        tension = np.linalg.solve(W, -np.append(weight, cross(c, weight)))
        got = [t[f"tension{i + 1}_n"][k] for i in range(3)]
        if feasible[k]:
            assert got == pytest.approx(tension, rel=1e-9)
        if slack[k]:
            assert np.min(tension) <= lo
    want = json.loads(cli("sew", path, "--json", "--nx", 8, "--ny", 10, "--orientation-rad", phi))
    assert w.summary == want and w.summary["orientation_rad"] == phi


def chain_statics(robot, q):
    """The potential energy (N,) and the cable lengths (N, m) of a chain with a welded body at
    the absolute link angles q (N, links), recomputed in numpy from the robot file."""
    ch, pay = robot["chain"], robot["payload"]
    g = gravity_vector(robot)
    joints, phi = chain_fk(robot, q)
    potential = np.zeros(len(q))
    for k, lk in enumerate(ch["links"]):
        c = np.einsum("nij,j->ni", rot(q[:, k]), np.array(lk["com_m"], float))
        potential -= lk["mass_kg"] * (joints[:, k] + c) @ g
    R = rot(phi)
    c = np.einsum("nij,j->ni", R, np.array(pay["com_body_m"], float))
    potential -= pay["mass_kg"] * (joints[:, -1] + c) @ g
    exits, attach = body_cables(robot)
    ends = joints[:, -1][:, None, :] + np.einsum("nij,mj->nmi", R, attach)
    return potential, np.linalg.norm(exits[None] - ends, axis=2)


def test_the_sew_of_a_chain_is_its_joints_static_balance(cli):
    """At every feasible point of the hybrid's map the joints put the platform there at the asked
    orientation, and the tensions balance gravity by virtual work: dV/dq + (dl/dq)^T T = 0, both
    derivatives by central differences of numpy's energy and lengths (not the structure matrix)."""
    path = ROBOTS / "hybrid_3link_welded_3cable.toml"
    robot = taut.Robot.load(path).to_dict()
    phi = 0.2
    w = taut.sew(path, nx=12, ny=14, orientation_rad=phi)
    t = w.table
    feasible = t["class"] == "feasible"
    assert feasible.sum() > 5 and (t["class"] == "unreachable").sum() > 0
    q = np.stack([t[f"joint{k + 1}_rad"] for k in range(3)], -1)[feasible]
    tension = np.stack([t[f"tension{i + 1}_n"] for i in range(3)], -1)[feasible]
    joints, phis = chain_fk(robot, q)
    xy = np.stack([t["x_m"], t["y_m"]], -1)[feasible]
    assert np.max(np.abs(joints[:, -1] - xy)) < 1e-9
    assert np.max(np.abs(np.angle(np.exp(1j * (phis - phi))))) < 1e-9
    h = 1e-6
    residual, scale = 0.0, 0.0
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = h
        vp, lp = chain_statics(robot, q + dq)
        vm, lm = chain_statics(robot, q - dq)
        dv, dl = (vp - vm) / (2 * h), (lp - lm) / (2 * h)
        cables = np.sum(dl * tension, axis=1)
        residual = max(residual, np.max(np.abs(dv + cables)))
        scale = max(scale, np.max(np.abs(dv)))
    assert scale > 0.1 and residual < 1e-6 * scale, (residual, scale)
    lo, hi = robot["limits"]["tension_min_n"], robot["limits"]["tension_max_n"]
    assert np.all(tension >= lo) and np.all(tension <= hi)
    want = json.loads(cli("sew", path, "--json", "--nx", 12, "--ny", 14, "--orientation-rad", phi))
    assert w.summary == want and w.summary["chain"]["freedom"] == 3


def test_sew_refuses_an_orientation_for_a_point():
    with pytest.raises(ValueError, match="point, which has no orientation"):
        taut.sew(ROBOTS / "point_mass_3cable.toml", nx=4, ny=4, orientation_rad=0.1)


def test_a_sweep_of_a_chain_is_the_cli_s_and_its_plans(cli, tmp_path):
    path = scenario_path("hybrid_line")
    sc = taut.Scenario.load(path)
    s = taut.sweep(sc, {"limits.speed_limit_mps": (0.2, 0.4, 2)})
    cli("sweep", path, "--vary", "limits.speed_limit_mps=0.2..0.4:2", "--csv", tmp_path / "s.csv")
    csv = read_csv(tmp_path / "s.csv")
    for k in ["tf_s", "tracking_error_max_m", "tension_min1_n", "tension_max3_n"]:
        assert np.array_equal(csv[k], s.table[k]), k
    for v, tf in zip(s.table["limits.speed_limit_mps"], s.table["tf_s"]):
        one = sc.copy()
        one.set("limits.speed_limit_mps", v)
        assert tf == taut.plan(one, rate_hz=10.0).tf_s
    # the quintic's closed form where the speed limit binds (0.2 m/s: 15/8 L / v); at 0.4 m/s the
    # tensions bind first and the plan is slower than the closed form
    spec = sc.to_dict()["path"]
    length = np.linalg.norm(np.subtract(spec["end_m"], spec["start_m"]))
    closed = 15.0 / 8.0 * length / s.table["limits.speed_limit_mps"]
    assert s.table["tf_s"][0] == pytest.approx(closed[0], rel=1e-9)
    assert s.table["tf_s"][1] > 1.5 * closed[1]
    assert s.summary["runs"] == 2 and s.passed


def uncertain(tmp_path, name, table):
    """The scenario `name` with an [uncertainty] table, written beside its robot's absolute path."""
    text = scenario_path(name).read_text().replace('robot = "../', f'robot = "{ROOT}/')
    f = tmp_path / f"{name}_uncertain.toml"
    f.write_text(text.replace("[checks]", f"[uncertainty]\n{table}\n\n[checks]", 1))
    return f


@pytest.mark.parametrize(
    "name, table, key, within",
    [("kntu_vertical_line", "payload_mass_kg = { uniform = [4.9, 5.1] }", "payload_mass_kg", (4.9, 5.1)),
     ("hybrid_line", "drive_coulomb_friction_nm = { uniform = [0.0, 0.004] }",
      "drive_coulomb_friction_nm", (0.0, 0.004))],
)
def test_a_robust_study_of_a_body_or_a_chain_is_the_cli_s(cli, tmp_path, name, table, key, within):
    path = uncertain(tmp_path, name, table)
    a = taut.robust(taut.Scenario.load(path), samples=3, seed=5)
    drawn = a.table[key]
    assert np.all((within[0] <= drawn) & (drawn <= within[1])) and len(set(drawn)) == 3
    assert all(e is None for e in a.table["error"])
    want = json.loads(cli("robust", path, "--samples", 3, "--seed", 5, "--json"))
    for k in ["slack_probability", "per_cable", "tracking_error_max_m", "worst"]:
        assert a.summary[k] == want[k], k
