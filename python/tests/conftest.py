"""Shared helpers: the checkout's files, the CLI binary, the robots' geometry read independently."""

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
ROBOTS = ROOT / "assets" / "robots"


def scenario_path(name):
    return SCENARIOS / f"{name}.toml"


def cli_binary():
    """The `taut` binary of the same checkout: $TAUT_BIN, or the release build's."""
    candidates = [os.environ.get("TAUT_BIN")]
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        candidates.append(os.path.join(target, "release", "taut"))
    candidates += [str(ROOT / "target" / "release" / "taut"), shutil.which("taut")]
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


@pytest.fixture(scope="session")
def cli():
    """Run the CLI; returns its stdout (a non-zero exit fails the test)."""
    exe = cli_binary()
    if exe is None:
        pytest.skip("no taut binary: build it (cargo build --release) or set TAUT_BIN")

    def call(*args, cwd=None):
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        assert p.returncode in (0, 1), f"taut {' '.join(map(str, args))}: {p.stderr}"
        return p.stdout

    return call


def read_csv(path):
    """A CSV of numbers (true/false as 1/0) as a dict of columns."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    conv = {"true": 1.0, "false": 0.0}
    cols = {}
    for j, name in enumerate(header):
        vals = [r[j] for r in rows]
        try:
            cols[name] = np.array([conv.get(v, None) if v in conv else float(v) for v in vals])
        except ValueError:
            cols[name] = vals
    return cols


def gravity_vector(robot_dict):
    """Gravity of a robot file, m/s^2: a number along -Y, or a vector [gx, gy]."""
    g = robot_dict.get("gravity_mps2", 9.81)
    if isinstance(g, (int, float)):
        return np.array([0.0, -float(g)])
    return np.array(g, dtype=float)


def exit_points(robot_dict):
    """The cables' exit points, m, shape (m, 2), for robots whose cables leave from a point."""
    cables = robot_dict["cables"]
    for c in cables:
        if c.get("guide_pulley_radius_m", 0.0) != 0.0:
            pytest.skip("a cable wraps a guide pulley: its exit point moves")
    return np.array([c["exit_point_m"] for c in cables], dtype=float)


def unit_vectors(exits, x):
    """Unit vectors from the payload at x (N, 2) to each exit point: shape (N, m, 2)."""
    d = exits[None, :, :] - x[:, None, :]
    return d / np.linalg.norm(d, axis=2, keepdims=True)


def rot(phi):
    """R(phi) for each angle: shape (N, 2, 2)."""
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def perp(v):
    return np.stack([-v[..., 1], v[..., 0]], -1)


def body_cables(robot):
    """Exit points (m, 2) and body-frame attachments (m, 2) of the robot file."""
    exits = np.array([c["exit_point_m"] for c in robot["cables"]], dtype=float)
    attach = np.array([c["attachment_body_m"] for c in robot["cables"]], dtype=float)
    return exits, attach


def central(t, y):
    """Central differences of y (N, ...) over the samples 1 .. N-2."""
    dt = (t[2:] - t[:-2]).reshape((-1,) + (1,) * (y.ndim - 1))
    return (y[2:] - y[:-2]) / dt


def chain_fk(robot, q):
    """Every link's proximal joint and the end of a chain (welded or point payload) from its
    absolute angles q (N, links): joints (N, links + 1, 2); the payload orientation (N,) or None."""
    ch = robot["chain"]
    lengths = np.array([lk["length_m"] for lk in ch["links"]], float)
    n = len(lengths)
    steps = lengths[None, :, None] * np.stack([np.cos(q[:, :n]), np.sin(q[:, :n])], -1)
    joints = np.concatenate([np.zeros_like(steps[:, :1]), np.cumsum(steps, axis=1)], axis=1)
    joints += np.array(ch["base_joint_m"], float)
    phi = None
    if ch.get("payload_joint") == "welded":
        phi = q[:, n - 1] + ch.get("welded_angle_rad", 0.0)
    elif q.shape[1] > n:
        phi = q[:, n]
    return joints, phi
