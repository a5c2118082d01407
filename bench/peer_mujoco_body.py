#!/usr/bin/env python3
"""Peer benchmark of a rigid platform: the vertical KNTU platform in MuJoCo against taut's body world.

Builds a MuJoCo model FROM THE ROBOT FILE (`assets/robots/kntu_planar_4cable_vertical.toml`):

* the vertical plane X-Y of the robot file is MuJoCo's x-z plane (z up), gravity `-g z`;
* a free planar body: slide x, slide z (taut's Y), hinge about -y (so a positive angle turns +x
  towards +z like taut's `phi`), mass `M`, inertia `I_G` about the centre of mass `com_body_m`;
* four spatial tendons from the fixed exit sites `A_i` to the body sites `b_i`, each a one-sided
  elastic cable: stiffness `k_i = E A_i / L_free,i`, rest length `L_free,i - l_route,i` (the route
  is part of the cable's free length, as in taut), zero force while shorter
  (`springlength = [0, L_free - l_route]`); no damping (taut's cable damping is switched off too);
* Euler integrator at taut's dt (0.1 ms), contacts disabled.

taut's side is `sim/benches/body_peer.rs`, run in the same invocation
(`cargo test --release --workspace --bench body_peer`): the static pose `q0`, the tensions and free
lengths taut starts it with (MuJoCo takes those: the four-cable distribution is not unique), a free
oscillation from `q0 + dq` with the drives locked, taut's time per world step (drives holding the
pose; its world also steps the four drive pulleys, which the MuJoCo model holds fixed) and per
closed-loop step (the smooth plan of a turning line, the controller at 1 kHz).

Physical check before timing: the tensions at `q0`, the static residual, and the free oscillation's
pose history and the first period of its x coordinate (between the first and the third crossing of
`x0`) against taut's (both are semi-implicit Euler on the same equations at the same step, so
they agree to round-off; the period is the closed form's to 5e-3 by `sim/tests/body_world.rs`).
Then MuJoCo's time per step (`mj_step(model, data, nstep=N)`: wall and thread CPU, best of the
repeats).

Usage: python3 bench/peer_mujoco_body.py [--steps N] [--repeats R] [--seconds S] [--taut-json FILE]
(`--taut-json`: read taut's output from FILE instead of running cargo; CARGO_TARGET_DIR is honoured).
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import subprocess
import sys
import time
import tomllib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from peer_mujoco import import_mujoco, machine  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
ROBOT = REPO / "assets/robots/kntu_planar_4cable_vertical.toml"
# agreement required before the timing is reported
TRAJECTORY_TOLERANCE = 0.02  # of the oscillation's amplitude, per coordinate
PERIOD_TOLERANCE = 0.01  # relative
TENSION_TOLERANCE = 1e-6  # relative


def f(v: float) -> str:
    return f"{v:.17g}"


def mjcf(t: dict, taut: dict) -> str:
    """The MuJoCo model of the robot file `t` with taut's free lengths."""
    p = t["payload"]
    g = float(t["gravity_mps2"])
    cx, cy = p.get("com_body_m", [0.0, 0.0])
    inertia = float(p["inertia_kgm2"])
    sites_world, sites_body, tendons = [], [], []
    for i, c in enumerate(t["cables"]):
        ax, ay = c["exit_point_m"]
        bx, by = c["attachment_body_m"]
        ea = c["youngs_modulus_pa"] * math.pi * c["diameter_m"] ** 2 / 4.0
        free = taut["free_length_m"][i]
        k = ea / free
        rest = free - c.get("route_length_m", 0.0)
        sites_world.append(f'<site name="a{i}" pos="{f(ax)} 0 {f(ay)}" size="0.01"/>')
        sites_body.append(f'<site name="b{i}" pos="{f(bx)} 0 {f(by)}" size="0.01"/>')
        tendons.append(
            f'<spatial name="c{i}" stiffness="{f(k)}" springlength="0 {f(rest)}" damping="0">'
            f'<site site="a{i}"/><site site="b{i}"/></spatial>'
        )
    nl = "\n      "
    return f"""<mujoco model="taut_body_peer">
  <option timestep="{f(taut['dt_s'])}" integrator="Euler" gravity="0 0 {f(-g)}">
    <flag contact="disable"/>
  </option>
  <worldbody>
      {nl.join(sites_world)}
    <body name="platform" pos="0 0 0">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 0 1"/>
      <joint name="phi" type="hinge" axis="0 -1 0"/>
      <inertial pos="{f(cx)} 0 {f(cy)}" mass="{f(p['mass_kg'])}" diaginertia="{f(inertia)} {f(inertia)} {f(inertia)}"/>
      {nl.join(sites_body)}
    </body>
  </worldbody>
  <tendon>
      {nl.join(tendons)}
  </tendon>
</mujoco>
"""


def run_taut(seconds: float, json_file: str | None) -> dict:
    if json_file:
        text = Path(json_file).read_text()
    else:
        cmd = ["cargo", "test", "--release", "--workspace", "--bench", "body_peer", "--", str(seconds)]
        r = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"error: {' '.join(cmd)} failed (exit {r.returncode}):\n{r.stderr[-2000:]}")
        text = r.stdout
    for line in text.splitlines():
        if line.startswith("{"):
            return json.loads(line)
    sys.exit("error: taut's body_peer printed no JSON line")


def crossings(xs: list[float], x0: float, dt: float) -> list[float]:
    out = []
    for k in range(1, len(xs)):
        a, b = xs[k - 1] - x0, xs[k] - x0
        if a != 0.0 and (a > 0) != (b > 0):
            out.append(dt * (k - 1 + a / (a - b)))
    return out


def check(mj, model, taut: dict) -> list[str]:
    """The physical agreement; exits if it fails."""
    data = mj.MjData(model)
    q0, dq, dt = taut["q0"], taut["dq"], taut["dt_s"]
    data.qpos[:] = q0
    mj.mj_forward(model, data)
    lines, fail = [], []
    worst = 0.0
    for i, t_taut in enumerate(taut["tension_n"]):
        k = model.tendon_stiffness[i]
        rest = model.tendon_lengthspring[i][1]
        t_mj = k * (data.ten_length[i] - rest)
        worst = max(worst, abs(t_mj - t_taut) / t_taut)
    lines.append(f"tensions at q0: taut {['%.4f' % v for v in taut['tension_n']]} N, MuJoCo within {worst:.1e} (relative)")
    if worst > TENSION_TOLERANCE:
        fail.append("tensions")
    residual = max(abs(a) for a in data.qacc)
    lines.append(f"static residual at q0: |qacc| max {residual:.2e} (m/s^2, rad/s^2)")
    # the free oscillation
    data = mj.MjData(model)
    data.qpos[:] = [q0[j] + dq[j] for j in range(3)]
    poses = taut["poses"]
    mj_poses = []
    for _ in poses:
        mj.mj_step(model, data)
        mj_poses.append(list(data.qpos))
    for j, name in enumerate(["x", "y", "phi"]):
        amp = max(abs(p[j] - q0[j]) for p in poses)
        diff = max(abs(a[j] - b[j]) for a, b in zip(poses, mj_poses))
        lines.append(f"free oscillation {name}: amplitude {amp:.3e}, largest difference {diff:.3e} ({diff / amp:.2%} of it)")
        if diff > TRAJECTORY_TOLERANCE * amp:
            fail.append(f"{name} history")
    ct = crossings([p[0] for p in poses], q0[0], dt)
    cm = crossings([p[0] for p in mj_poses], q0[0], dt)
    if len(ct) < 3 or len(cm) < 3:
        sys.exit("error: the oscillation is too short for a period: raise --seconds")
    pt, pm = ct[2] - ct[0], cm[2] - cm[0]
    lines.append(f"first period of x: taut {pt * 1e3:.4f} ms, MuJoCo {pm * 1e3:.4f} ms ({abs(pm - pt) / pt:.2e} relative)")
    if abs(pm - pt) > PERIOD_TOLERANCE * pt:
        fail.append("period")
    for line in lines:
        print(line)
    if fail:
        sys.exit(f"error: MuJoCo and taut disagree ({', '.join(fail)}): no timing reported")
    return lines


def time_mujoco(mj, model, q0, steps: int, repeats: int) -> tuple[float, float]:
    best_wall, best_cpu = math.inf, math.inf
    for _ in range(repeats):
        data = mj.MjData(model)
        data.qpos[:] = q0
        # the steps in one call (MuJoCo's own loop in C): no Python call per step
        w0, c0 = time.perf_counter(), time.thread_time()
        mj.mj_step(model, data, nstep=steps)
        w1, c1 = time.perf_counter(), time.thread_time()
        best_wall = min(best_wall, (w1 - w0) * 1e6 / steps)
        best_cpu = min(best_cpu, (c1 - c0) * 1e6 / steps)
    return best_wall, best_cpu


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=200_000, help="MuJoCo steps per repeat")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--seconds", type=float, default=0.2, help="length of the free oscillation, s")
    ap.add_argument("--taut-json", help="taut's body_peer output (else run cargo)")
    a = ap.parse_args()
    if a.steps < 1 or a.repeats < 1 or not (a.seconds > 0):
        sys.exit("error: --steps and --repeats must be at least 1, --seconds above 0")
    mj = import_mujoco()
    with open(ROBOT, "rb") as fh:
        t = tomllib.load(fh)
    taut = run_taut(a.seconds, a.taut_json)
    model = mj.MjModel.from_xml_string(mjcf(t, taut))
    print(f"robot {ROBOT.relative_to(REPO)}, dt {taut['dt_s']} s, mujoco {mj.__version__}")
    check(mj, model, taut)
    wall, cpu = time_mujoco(mj, model, taut["q0"], a.steps, a.repeats)
    print(f"MuJoCo mj_step: {wall:.3f} us/step wall, {cpu:.3f} us/step CPU (best of {a.repeats} x {a.steps} steps)")
    print(
        f"taut body world step: {taut['world_us_per_step']:.3f} us/step wall (best of 7 x {taut['world_steps']}); "
        f"taut closed loop: {taut['loop_us_per_step']:.3f} us/step ({taut['loop_steps']} steps, "
        f"{taut['loop_plan_s']:.3f} s smooth plan)"
    )
    print(f"ratio taut world / MuJoCo (wall): {taut['world_us_per_step'] / wall:.2f}")
    print(f"machine: {machine()}; {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC")
    return 0


if __name__ == "__main__":
    sys.exit(main())
