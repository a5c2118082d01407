#!/usr/bin/env python3
"""Peer benchmark: the same arm and payload in MuJoCo, timed side by side with `taut run` on T1.

Builds a MuJoCo model FROM THE ROBOT FILE (default `assets/robots/padova_2cable.toml`):

* the vertical plane X-Y of the robot file is MuJoCo's x-z plane (z up), gravity `-g z`;
* link 1 on a hinge at O (axis -y, so a positive angle turns +x towards +z like `phi1`), mass `m1`,
  centre of mass at `zG1`, inertia about it `I1_G = I1_O - m1 zG1^2` (parallel-axis theorem);
* the elbow encoder: a point mass `m_enc2` welded to link 1 at E;
* link 2 on a hinge at E (coordinate `phi2r`), mass `m2`, centre of mass at `zG2`, inertia `I2_G2`;
* the payload disk on a third hinge at the TCP P (free spin), mass `M`, inertia `M r^2 / 2`;
* two spatial tendons from the exit points `A_i` to P, either
  - `rigid`: massless inextensible cables whose tension is the motor force (`<motor tendon>`), or
  - `elastic`: the cable runs on from `A_i` over the route `l_route_i` to a drive "pulley" modelled as
    a slider of mass `J_i / r_i^2`, damping `cv_i / r_i^2`, driven by a motor of force `u_i / r_i`
    (slider travel `s_i = r_i beta_i`); the tendon is a one-sided spring, stiffness `k_i = E A / l_free`,
    damping `c_i`, zero force while shorter than its rest length (`springlength = [0, l0]`);
* Euler integrator at dt = 0.1 ms, contacts disabled (nothing can collide, as in taut's world).

It times N MuJoCo steps under a simple computed-torque law at 1 kHz (quintic straight line T1, PD on
the TCP plus the gravity/Coriolis tensions from MuJoCo's own bias forces), and in the same run
`taut run scenarios/paper_t1_line.toml --json` (its `us_per_step`: the whole loop, world, cables,
sensors, controller), and prints both and the ratio taut / MuJoCo, with the machine and the date.
The MuJoCo figure is the time inside `mj_step` only (the Python control law is timed apart), which
is the conservative comparison for taut. Wall times on a shared machine are noisy, so the ratio is
also given by CPU time: MuJoCo's thread CPU time inside `mj_step`; taut's process CPU time minus
that of `taut plan` on the same scenario (start-up and planning), per step.

`--check` verifies the MuJoCo model physically against closed forms from the robot file (no cables):
the static hang, the gravity torques, the small-swing period of the compound pendulum (elbow
locked) and of both normal modes of the double pendulum.

Usage: python3 bench/peer_mujoco.py [--steps N] [--repeats R] [--taut BIN] [--cables both|rigid|elastic] [--check]
"""

from __future__ import annotations

import argparse
import datetime
import importlib
import json
import math
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DEFAULT_ROBOT = REPO / "assets/robots/padova_2cable.toml"
DEFAULT_SCENARIO = REPO / "scenarios/paper_t1_line.toml"
DT_S = 1e-4
CONTROL_RATE_HZ = 1000.0


# ----------------------------------------------------------------------------------------------
# MuJoCo, installed on demand


def import_mujoco():
    """Import `mujoco`, installing it with pip if it is missing; exit with a clear message if that fails."""
    try:
        return importlib.import_module("mujoco")
    except ImportError:
        pass
    print("mujoco is not installed: running `pip install mujoco` ...", file=sys.stderr)
    cmd = [sys.executable, "-m", "pip", "install", "--quiet", "mujoco"]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        sys.exit(f"error: cannot run {' '.join(cmd)}: {e}")
    if r.returncode != 0:
        tail = "\n".join((r.stderr or r.stdout).strip().splitlines()[-15:])
        sys.exit(
            "error: the peer benchmark needs the `mujoco` Python package and `pip install mujoco` failed "
            f"(exit {r.returncode}):\n{tail}\n"
            "Install it by hand (`python3 -m pip install mujoco`, Python >= 3.9 on x86_64/aarch64) and run again."
        )
    importlib.invalidate_caches()
    try:
        return importlib.import_module("mujoco")
    except ImportError as e:
        sys.exit(f"error: `pip install mujoco` reported success but `import mujoco` fails: {e}")


# ----------------------------------------------------------------------------------------------
# The robot file


class Robot:
    """The values of a robot file that the MuJoCo model needs (SI units, as in the file)."""

    def __init__(self, path: Path):
        with open(path, "rb") as f:
            t = tomllib.load(f)
        a, p = t["arm"], t["payload"]
        self.g = float(t["gravity_mps2"])
        self.o = tuple(a["base_joint_m"])
        self.branch = 1.0 if a["elbow_branch"] == "positive" else -1.0
        self.z1, self.z2 = a["link1_length_m"], a["link2_length_m"]
        self.zg1, self.zg2 = a["link1_cog_m"], a["link2_cog_m"]
        self.m1, self.m2 = a["link1_mass_kg"], a["link2_mass_kg"]
        self.m_enc = a["elbow_encoder_mass_kg"]
        self.i1_o = a["link1_inertia_o_kgm2"]
        self.i2_g = a["link2_inertia_g_kgm2"]
        self.mp = p["mass_kg"]
        self.rp = p["disk_radius_m"]
        self.tau_max = t["limits"]["tension_max_n"]
        self.cables = []
        for c in t["cables"]:
            area = math.pi * c["diameter_m"] ** 2 / 4.0
            self.cables.append(
                dict(
                    a=tuple(c["exit_point_m"]),
                    route=c["route_length_m"],
                    ea=c["youngs_modulus_pa"] * area,
                    damping=c["damping_ns_per_m"],
                    r=c["pulley_radius_m"],
                    j=c["pulley_inertia_kgm2"],
                    cv=c["pulley_damping_nms"],
                    u_max=c["motor_torque_max_nm"],
                )
            )

    @property
    def i1_g(self) -> float:
        """Link 1 about its own centre of mass: `I1_G = I1_O - m1 zG1^2` (parallel-axis theorem)."""
        return self.i1_o - self.m1 * self.zg1**2

    def ik(self, x: float, y: float) -> tuple[float, float]:
        """`(phi1, phi2r)` of TCP `(x, y)` on the file's elbow branch (docs/model.md section 1.2)."""
        dx, dy = x - self.o[0], y - self.o[1]
        r2 = dx * dx + dy * dy
        c = max(-1.0, min(1.0, (r2 - self.z1**2 - self.z2**2) / (2 * self.z1 * self.z2)))
        q2r = self.branch * math.acos(c)
        q1 = math.atan2(dy, dx) - math.atan2(self.z2 * math.sin(q2r), self.z1 + self.z2 * math.cos(q2r))
        return q1, q2r

    def fk(self, q1: float, q2r: float) -> tuple[float, float]:
        q2 = q1 + q2r
        return (
            self.o[0] + self.z1 * math.cos(q1) + self.z2 * math.cos(q2),
            self.o[1] + self.z1 * math.sin(q1) + self.z2 * math.sin(q2),
        )


# ----------------------------------------------------------------------------------------------
# The MuJoCo model


def f(v: float) -> str:
    return repr(float(v))


def mjcf(rb: Robot, cables: str, lock_elbow: bool = False, rest_length_m=(None, None)) -> str:
    """MJCF of the arm; `cables` is "none", "rigid" or "elastic"; robot (X, Y) -> MuJoCo (x, z)."""
    tiny = 1e-9  # inertia of point masses about their own axes (MuJoCo wants positive values)
    ox, oz = rb.o
    i_disk = 0.5 * rb.mp * rb.rp**2
    # Planar bodies: only the y-axis inertia matters (every hinge turns about y); the others are
    # chosen to satisfy the triangle inequality.
    def inertial(pos_x, mass, iyy):
        return (
            f'<inertial pos="{f(pos_x)} 0 0" mass="{f(mass)}" '
            f'diaginertia="{f(tiny)} {f(iyy)} {f(iyy)}"/>'
        )

    elbow_joint = "" if lock_elbow else '<joint name="elbow" type="hinge" axis="0 -1 0"/>'
    world_extra, tendons, actuators = [], [], []
    if cables != "none":
        for i, c in enumerate(rb.cables, start=1):
            ax, az = c["a"]
            world_extra.append(f'<site name="A{i}" pos="{f(ax)} 0 {f(az)}"/>')
            if cables == "rigid":
                tendons.append(f'<spatial name="cable{i}"><site site="A{i}"/><site site="P"/></spatial>')
                # A motor on a tendon pushes (lengthens) for positive force: gear -1 makes ctrl the tension.
                actuators.append(f'<motor name="m{i}" tendon="cable{i}" gear="-1"/>')
            else:
                out = -1.0 if ax < 0 else 1.0  # the route runs horizontally outwards from A_i
                l0 = rest_length_m[i - 1]
                k = c["ea"] / l0  # k = E A / l_free at the start (beta = 0); taut updates it with beta
                world_extra.append(
                    f'<body name="pulley{i}" pos="{f(ax + out * c["route"])} 0 {f(az)}">'
                    f'<joint name="s{i}" type="slide" axis="{f(out)} 0 0" damping="{f(c["cv"] / c["r"] ** 2)}"/>'
                    f'<inertial pos="0 0 0" mass="{f(c["j"] / c["r"] ** 2)}" diaginertia="{f(tiny)} {f(tiny)} {f(tiny)}"/>'
                    f'<site name="S{i}"/></body>'
                )
                tendons.append(
                    f'<spatial name="cable{i}" stiffness="{f(k)}" damping="{f(c["damping"])}" '
                    f'springlength="0 {f(l0)}"><site site="S{i}"/><site site="A{i}"/><site site="P"/></spatial>'
                )
                # slider force u_i / r_i, positive away from A_i: winds the cable in
                actuators.append(f'<motor name="m{i}" joint="s{i}" gear="1"/>')
    return f"""<mujoco model="taut_peer">
  <option timestep="{f(DT_S)}" integrator="Euler" gravity="0 0 {f(-rb.g)}">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="link1" pos="{f(ox)} 0 {f(oz)}">
      <joint name="base" type="hinge" axis="0 -1 0"/>
      {inertial(rb.zg1, rb.m1, rb.i1_g)}
      <body name="encoder" pos="{f(rb.z1)} 0 0">
        <inertial pos="0 0 0" mass="{f(rb.m_enc)}" diaginertia="{f(tiny)} {f(tiny)} {f(tiny)}"/>
      </body>
      <body name="link2" pos="{f(rb.z1)} 0 0">
        {elbow_joint}
        {inertial(rb.zg2, rb.m2, rb.i2_g)}
        <body name="payload" pos="{f(rb.z2)} 0 0">
          <joint name="spin" type="hinge" axis="0 -1 0"/>
          <inertial pos="0 0 0" mass="{f(rb.mp)}" diaginertia="{f(i_disk)} {f(i_disk)} {f(2 * i_disk)}"/>
          <site name="P"/>
        </body>
      </body>
    </body>
    {''.join(world_extra)}
  </worldbody>
  <tendon>{''.join(tendons)}</tendon>
  <actuator>{''.join(actuators)}</actuator>
</mujoco>"""


class Arm:
    """A MuJoCo model of the arm plus the control law; q = (phi1, phi2r, spin[, s1, s2])."""

    def __init__(self, mj, rb: Robot, cables: str, start=(0.0, -0.554), end=(0.3, 0.046), tf_s=0.6):
        self.mj, self.rb, self.cables = mj, rb, cables
        self.start, self.end, self.tf = start, end, tf_s
        q0 = rb.ik(*start)
        rest = (None, None)
        self.k = (None, None)
        if cables == "elastic":
            # rest lengths that pre-stretch each cable to its static tension at the start (s_i = 0)
            d = self._static_tensions(q0)
            rest = []
            for i, c in enumerate(rb.cables):
                length = math.dist(c["a"], start) + c["route"]
                rest.append(length / (1.0 + d[i] / c["ea"]))
            self.k = [c["ea"] / l0 for c, l0 in zip(rb.cables, rest)]
        self.rest = rest
        self.model = mj.MjModel.from_xml_string(mjcf(rb, cables, rest_length_m=rest))
        self.data = mj.MjData(self.model)
        self.mass = __import__("numpy").zeros((self.model.nv, self.model.nv))
        self.reset(q0)

    def _static_tensions(self, q):
        """Static tensions at joint angles q, from a cable-free MuJoCo model's gravity forces."""
        mj = self.mj
        m = mj.MjModel.from_xml_string(mjcf(self.rb, "none"))
        d = mj.MjData(m)
        d.qpos[:2] = q
        mj.mj_forward(m, d)
        x, y = self.rb.fk(*q)
        return self._tensions(q[0], q[1], x, y, d.qfrc_bias[0], d.qfrc_bias[1], 0.0, 0.0)

    def reset(self, q):
        d = self.data
        self.mj.mj_resetData(self.model, d)
        d.qpos[:2] = q
        self.mj.mj_forward(self.model, d)

    def _tensions(self, q1, q2r, x, y, b1, b2, fx, fy):
        """Tensions tau with `J^T S tau = b + J^T f`: cable force `S tau = J^-T b + f` at the TCP
        (J the Jacobian of P in (phi1, phi2r), S = [e1 e2], e_i the unit vector P -> A_i)."""
        z1, z2 = self.rb.z1, self.rb.z2
        s1, c1 = math.sin(q1), math.cos(q1)
        s2, c2 = math.sin(q1 + q2r), math.cos(q1 + q2r)
        j11, j12 = -z1 * s1 - z2 * s2, -z2 * s2
        j21, j22 = z1 * c1 + z2 * c2, z2 * c2
        det = j11 * j22 - j12 * j21
        # F = J^-T b: solve [j11 j21; j12 j22] F = b
        gx = (j22 * b1 - j21 * b2) / det + fx
        gy = (-j12 * b1 + j11 * b2) / det + fy
        (a1x, a1y), (a2x, a2y) = self.rb.cables[0]["a"], self.rb.cables[1]["a"]
        e1x, e1y = a1x - x, a1y - y
        n1 = math.hypot(e1x, e1y)
        e2x, e2y = a2x - x, a2y - y
        n2 = math.hypot(e2x, e2y)
        e1x, e1y, e2x, e2y = e1x / n1, e1y / n1, e2x / n2, e2y / n2
        ds = e1x * e2y - e2x * e1y
        return ((e2y * gx - e2x * gy) / ds, (-e1y * gx + e1x * gy) / ds)

    def reference(self, t):
        """Quintic rest-to-rest straight line from start to end over tf, then hold (docs/model.md section 4)."""
        (sx, sy), (ex, ey) = self.start, self.end
        tau = min(max(t / self.tf, 0.0), 1.0)
        s = tau**3 * (10 - 15 * tau + 6 * tau * tau)
        sd = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / self.tf if t < self.tf else 0.0
        sdd = (60 * tau - 180 * tau**2 + 120 * tau**3) / self.tf**2 if t < self.tf else 0.0
        dx, dy = ex - sx, ey - sy
        return sx + s * dx, sy + s * dy, sd * dx, sd * dy, sdd * dx, sdd * dy

    def control(self, t, kp=400.0, kd=40.0):
        """One tick of the computed-torque law (docs/model.md section 5, with MuJoCo's own model):
        `a = xdd_d + K_D (xd_d - xd) + K_P (x_d - x)`, `qdd = J^-1 (a - Jd qd)`,
        generalized force `M qdd + bias` on (phi1, phi2r), produced by the cables: `J^T S tau`.
        Returns the TCP error, m."""
        d = self.data
        q1, q2r = d.qpos[0], d.qpos[1]
        w1, w2 = d.qvel[0], d.qvel[1]
        z1, z2 = self.rb.z1, self.rb.z2
        s1, c1 = math.sin(q1), math.cos(q1)
        s2, c2 = math.sin(q1 + q2r), math.cos(q1 + q2r)
        x = self.rb.o[0] + z1 * c1 + z2 * c2
        y = self.rb.o[1] + z1 * s1 + z2 * s2
        wa = w1 + w2
        vx = -z1 * s1 * w1 - z2 * s2 * wa
        vy = z1 * c1 * w1 + z2 * c2 * wa
        rx, ry, rvx, rvy, rax, ray = self.reference(t)
        ax = rax + kp * (rx - x) + kd * (rvx - vx) + z1 * c1 * w1 * w1 + z2 * c2 * wa * wa
        ay = ray + kp * (ry - y) + kd * (rvy - vy) + z1 * s1 * w1 * w1 + z2 * s2 * wa * wa
        j11, j12 = -z1 * s1 - z2 * s2, -z2 * s2
        j21, j22 = z1 * c1 + z2 * c2, z2 * c2
        det = j11 * j22 - j12 * j21
        qdd1 = (j22 * ax - j12 * ay) / det
        qdd2 = (-j21 * ax + j11 * ay) / det
        mj = self.mj
        mj.mj_fullM(self.model, d, self.mass)
        mm = self.mass
        b1 = mm[0, 0] * qdd1 + mm[0, 1] * qdd2 + d.qfrc_bias[0]
        b2 = mm[1, 0] * qdd1 + mm[1, 1] * qdd2 + d.qfrc_bias[1]
        tau = self._tensions(q1, q2r, x, y, b1, b2, 0.0, 0.0)
        tmax = self.rb.tau_max
        t1 = min(max(tau[0], 0.0), tmax)
        t2 = min(max(tau[1], 0.0), tmax)
        if self.cables == "rigid":
            d.ctrl[0], d.ctrl[1] = t1, t2
        else:
            # drive loop: slider force = tension + PD towards the travel that gives the commanded
            # stretch along the plan, s_d = l0 + tau / k - |A - x_d| - l_route, sd_d = e_d . xd_d
            # (gains: taut's pulley loop, 5 N m/rad and 0.02 N m s/rad, divided by r^2)
            for i, (c, ti) in enumerate(zip(self.rb.cables, (t1, t2))):
                ex, ey = c["a"][0] - rx, c["a"][1] - ry
                n = math.hypot(ex, ey)
                r2 = c["r"] ** 2
                s_d = self.rest[i] + ti / self.k[i] - n - c["route"]
                sd_d = (ex * rvx + ey * rvy) / n
                u = ti + 5.0 / r2 * (s_d - d.qpos[3 + i]) + 0.02 / r2 * (sd_d - d.qvel[3 + i])
                u_max = c["u_max"] / c["r"]
                d.ctrl[i] = min(max(u, -u_max), u_max)
        return math.hypot(rx - x, ry - y)

    def run(self, steps: int):
        """`steps` physics steps with the law at 1 kHz; returns (s in mj_step, s in total, max TCP error m)."""
        mj, m, d = self.mj, self.model, self.data
        per_tick = round(1.0 / (CONTROL_RATE_HZ * DT_S))
        self.reset(self.rb.ik(*self.start))
        if self.cables == "elastic":
            self.control(0.0)
        mj.mj_forward(m, d)
        in_step, cpu_step, err_max, done = 0.0, 0.0, 0.0, 0
        clock, cpu = time.perf_counter, time.thread_time
        t_all = clock()
        while done < steps:
            err_max = max(err_max, self.control(done * DT_S))
            n = min(per_tick, steps - done)
            c0 = cpu()
            t0 = clock()
            mj.mj_step(m, d, n)
            in_step += clock() - t0
            cpu_step += cpu() - c0
            done += n
        total = clock() - t_all
        if not all(math.isfinite(v) for v in d.qpos):
            sys.exit(f"error: the MuJoCo {self.cables} model diverged")
        return in_step, total, err_max, cpu_step


# ----------------------------------------------------------------------------------------------
# Physical checks of the model (no cables)


def period_from_crossings(ts, ys):
    """Mean period from the upward zero crossings (linear interpolation) of a signal."""
    cross = []
    for k in range(1, len(ys)):
        if ys[k - 1] < 0.0 <= ys[k]:
            cross.append(ts[k - 1] + (ts[k] - ts[k - 1]) * (-ys[k - 1]) / (ys[k] - ys[k - 1]))
    if len(cross) < 2:
        return float("nan")
    return (cross[-1] - cross[0]) / (len(cross) - 1)


def check(mj, rb: Robot) -> bool:
    g = rb.g
    ok = True

    def report(name, sim, closed, tol):
        nonlocal ok
        rel = abs(sim - closed) / max(abs(closed), 1e-300)
        good = rel <= tol
        ok &= good
        print(f"  {'pass' if good else 'FAIL'}  {name:<44} MuJoCo {sim:.9g}  closed form {closed:.9g}  (rel {rel:.1e}, tol {tol:.0e})")

    print("physical checks of the MuJoCo model (no cables), closed forms from the robot file:")
    m = mj.MjModel.from_xml_string(mjcf(rb, "none"))
    d = mj.MjData(m)
    # 1. static hang: straight down is an equilibrium, the arm stays there for 1 s
    d.qpos[:2] = (-math.pi / 2, 0.0)
    mj.mj_forward(m, d)
    bias = max(abs(v) for v in d.qfrc_bias[:2])
    mj.mj_step(m, d, 10000)
    drift = max(abs(d.qpos[0] + math.pi / 2), abs(d.qpos[1]))
    good = bias < 1e-9 and drift < 1e-9
    ok &= good
    print(f"  {'pass' if good else 'FAIL'}  static hang (phi1 = -pi/2, phi2r = 0)          gravity torque {bias:.1e} N m, drift after 1 s {drift:.1e} rad")
    # 2. gravity torques, horizontal arm: docs/model.md's g(q) (section 2.1) ((m1 zG1 + (m_enc2 + m2 + M) z1) cos phi1, (m2 zG2 + M z2) cos phi2)
    mj.mj_resetData(m, d)
    mj.mj_forward(m, d)
    g2 = g * (rb.m2 * rb.zg2 + rb.mp * rb.z2)
    g1 = g * (rb.m1 * rb.zg1 + (rb.m_enc + rb.m2 + rb.mp) * rb.z1)
    # MuJoCo's coordinates are phi1 and phi2r: tau_phi1 = G1 + G2, tau_phi2r = G2
    report("gravity torque at O, arm horizontal, N m", d.qfrc_bias[0], g1 + g2, 1e-12)
    report("gravity torque at E, arm horizontal, N m", d.qfrc_bias[1], g2, 1e-12)

    def swing(model, q0, steps, coord):
        data = mj.MjData(model)
        data.qpos[: len(q0)] = q0
        mj.mj_forward(model, data)
        ts, ys = [], []
        for k in range(steps):
            mj.mj_step(model, data)
            ts.append((k + 1) * DT_S)
            ys.append(coord(data))
        return period_from_crossings(ts, ys)

    # 3. compound pendulum: elbow locked straight, payload a point mass on its free hinge:
    # T = 2 pi sqrt(I_O / (g m d)) with I_O, m d the sums over link 1, encoder, link 2, payload.
    mlock = mj.MjModel.from_xml_string(mjcf(rb, "none", lock_elbow=True))
    i_o = rb.i1_o + rb.m_enc * rb.z1**2 + rb.i2_g + rb.m2 * (rb.z1 + rb.zg2) ** 2 + rb.mp * (rb.z1 + rb.z2) ** 2
    md = rb.m1 * rb.zg1 + rb.m_enc * rb.z1 + rb.m2 * (rb.z1 + rb.zg2) + rb.mp * (rb.z1 + rb.z2)
    t_closed = 2 * math.pi * math.sqrt(i_o / (g * md))
    amp = 1e-3
    t_sim = swing(mlock, (-math.pi / 2 + amp,), 40000, lambda dd: dd.qpos[0] + math.pi / 2)
    report("compound pendulum period (elbow locked), s", t_sim, t_closed, 2e-4)
    # 4. double pendulum normal modes about the hang, absolute angles (phi1, phi2):
    # M0 = [[I1_O + (m_enc2 + m2 + M) z1^2, (m2 zG2 + M z2) z1], [., I2_G2 + m2 zG2^2 + M z2^2]],
    # K = diag(g (m1 zG1 + (m_enc2 + m2 + M) z1), g (m2 zG2 + M z2)); omega^2 = eig(M0^-1 K).
    a11 = rb.i1_o + (rb.m_enc + rb.m2 + rb.mp) * rb.z1**2
    a12 = (rb.m2 * rb.zg2 + rb.mp * rb.z2) * rb.z1
    a22 = rb.i2_g + rb.m2 * rb.zg2**2 + rb.mp * rb.z2**2
    k1, k2 = g1, g2
    # det(K - w2 M0) = 0: (a11 a22 - a12^2) w2^2 - (k1 a22 + k2 a11) w2 + k1 k2 = 0
    qa, qb, qc = a11 * a22 - a12**2, -(k1 * a22 + k2 * a11), k1 * k2
    disc = math.sqrt(qb * qb - 4 * qa * qc)
    for name, w2 in (("slow", (-qb - disc) / (2 * qa)), ("fast", (-qb + disc) / (2 * qa))):
        # mode shape (1, r) in absolute angles: (k1 - w2 a11) - w2 a12 r = 0
        r = (k1 - w2 * a11) / (w2 * a12)
        q0 = (-math.pi / 2 + amp, (r - 1.0) * amp)  # phi2r = phi2 - phi1
        t_closed = 2 * math.pi / math.sqrt(w2)
        t_sim = swing(m, q0, 40000, lambda dd: dd.qpos[0] + math.pi / 2)
        report(f"double pendulum {name} mode period, s", t_sim, t_closed, 2e-4)
    return ok


# ----------------------------------------------------------------------------------------------
# taut and the machine


def child_cpu_s() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def plan_cpu_s(binary: Path, scenario: Path) -> float:
    """CPU seconds of `taut plan` (start-up + planning: what `taut run` spends outside its loop)."""
    cmd = [str(binary), "plan", str(scenario), "--json"]
    c0 = child_cpu_s()
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    if r.returncode not in (0, 1):
        sys.exit(f"error: `{' '.join(cmd)}` exited {r.returncode}:\n{r.stderr.strip()}")
    return child_cpu_s() - c0


def run_taut(binary: Path, scenario: Path) -> dict:
    cmd = [str(binary), "run", str(scenario), "--json"]
    c0 = child_cpu_s()
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    wall = time.perf_counter() - t0
    cpu = child_cpu_s() - c0
    if r.returncode not in (0, 1):  # 1: the run worked but a check failed
        sys.exit(f"error: `{' '.join(cmd)}` exited {r.returncode}:\n{r.stderr.strip()}")
    try:
        j = json.loads(r.stdout)
    except json.JSONDecodeError as e:
        sys.exit(f"error: `{' '.join(cmd)}` did not print one JSON object ({e}); stdout starts {r.stdout[:200]!r}")
    for key in ("us_per_step", "steps", "wall_s", "tf_s", "dt_s"):
        if key not in j:
            sys.exit(f"error: the JSON of `{' '.join(cmd)}` has no `{key}` (see src/run.rs RunJson)")
    j["process_wall_s"] = wall
    j["process_cpu_s"] = cpu
    return j


def machine() -> str:
    model = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        nproc = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    except OSError:
        nproc = str(len(os.sched_getaffinity(0)))
    try:
        load = " ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        load = "?"
    return f"{nproc} cores, {model}, {platform.system()} {platform.release()}, load average {load}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=None, help="MuJoCo steps per repeat (default: as many as taut's run)")
    ap.add_argument("--repeats", type=int, default=3, help="repeats of each timing; the median is reported (default 3)")
    ap.add_argument("--taut", type=Path, default=REPO / "target/release/taut", help="taut binary (default target/release/taut)")
    ap.add_argument("--robot", type=Path, default=DEFAULT_ROBOT, help="robot file (default the Padova arm)")
    ap.add_argument("--scenario", type=Path, default=DEFAULT_SCENARIO, help="taut scenario (default T1)")
    ap.add_argument("--cables", choices=("both", "rigid", "elastic"), default="both", help="MuJoCo cable model(s) (default both)")
    ap.add_argument("--check", action="store_true", help="also verify the MuJoCo model against closed forms")
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error(f"--repeats {args.repeats}: must be >= 1")
    if args.steps is not None and args.steps < 1:
        ap.error(f"--steps {args.steps}: must be >= 1")
    mj = import_mujoco()
    rb = Robot(args.robot)
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    print(f"peer benchmark, {stamp}")
    print(f"machine   {machine()}")
    print(f"mujoco    {mj.__version__} (Python {platform.python_version()}), taut {args.taut}")
    if args.check and not check(mj, rb):
        print("error: the MuJoCo model fails a physical check", file=sys.stderr)
        return 1
    if not args.taut.is_file():
        print(f"error: --taut {args.taut}: no such file (build it with `cargo build --release --bin taut`)", file=sys.stderr)
        return 2

    modes = ["rigid", "elastic"] if args.cables == "both" else [args.cables]
    taut_runs = []
    mj_runs = {mode: [] for mode in modes}
    arms = {}
    for rep in range(args.repeats):
        j = run_taut(args.taut, args.scenario)
        j["plan_cpu_s"] = plan_cpu_s(args.taut, args.scenario)
        taut_runs.append(j)
        steps = args.steps or int(j["steps"])
        for mode in modes:
            if mode not in arms:
                arms[mode] = Arm(mj, rb, mode, tf_s=float(j["tf_s"]))
            in_step, total, err, cpu = arms[mode].run(steps)
            mj_runs[mode].append((in_step * 1e6 / steps, total * 1e6 / steps, err, cpu * 1e6 / steps))
        print(
            f"repeat {rep + 1}: taut {j['us_per_step']:.3f} us/step ({j['steps']} steps)"
            + "".join(f", MuJoCo {mode} {mj_runs[mode][-1][0]:.3f} us/step" for mode in modes)
        )

    taut_us = statistics.median(r["us_per_step"] for r in taut_runs)
    taut_min = min(r["us_per_step"] for r in taut_runs)
    plan_cpu = statistics.median(r["plan_cpu_s"] for r in taut_runs)
    taut_cpu = statistics.median((r["process_cpu_s"] - plan_cpu) * 1e6 / r["steps"] for r in taut_runs)
    j = taut_runs[-1]
    print(f"\nmedian of {args.repeats} repeats (best in brackets), dt {DT_S * 1e3} ms, control {CONTROL_RATE_HZ:.0f} Hz")
    print(
        f"taut      {taut_us:8.3f} us/step  [{taut_min:.3f}] whole T1 loop ({j['steps']} steps: rapier world, elastic cables, "
        f"pulleys, sensors, controller; process incl. planning {statistics.median(r['process_wall_s'] for r in taut_runs):.3f} s)"
    )
    steps = args.steps or int(j["steps"])
    for mode in modes:
        step_us = statistics.median(r[0] for r in mj_runs[mode])
        step_min = min(r[0] for r in mj_runs[mode])
        step_cpu = statistics.median(r[3] for r in mj_runs[mode])
        loop_us = statistics.median(r[1] for r in mj_runs[mode])
        err = mj_runs[mode][-1][2]
        what = (
            "3 hinges, 2 rigid tendons + motors"
            if mode == "rigid"
            else "3 hinges + 2 pulley sliders, 2 one-sided elastic tendons + motors"
        )
        print(
            f"MuJoCo    {step_us:8.3f} us/step  [{step_min:.3f}] mj_step, {mode}: {what} ({steps} steps; "
            f"with the Python control law {loop_us:.3f} us/step; TCP error max {err * 1e3:.3f} mm)"
        )
        print(
            f"ratio     {taut_us / step_us:8.3f}          [{taut_min / step_min:.3f}] taut / MuJoCo {mode}; "
            f"by CPU time {taut_cpu / step_cpu:.3f} ({taut_cpu:.3f} / {step_cpu:.3f} us/step)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
