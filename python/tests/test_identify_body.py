"""Identification of a rigid platform and of a chain's payload from Python: the fit of the
excitation's rig log (written by the CLI) is the CLI's, returns the body's mass, centre of mass and
inertia, and its fitted robot file carries them."""

import json

import pytest

import taut
from conftest import ROBOTS, scenario_path

SCENARIO = scenario_path("identification_kntu_vertical")
ROBOT = ROBOTS / "kntu_planar_4cable_vertical.toml"


@pytest.fixture(scope="module")
def log(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("identify_body")
    path = d / "kntu.csv"
    cli("run", SCENARIO, "--rig-log", path)
    return path


def test_the_body_s_values_are_the_cli_s_and_near_the_file_s(log, cli):
    fit = taut.identify(log, ROBOT)
    want = json.loads(cli("identify", log, "--robot", ROBOT, "--json"))
    assert fit.summary == want
    keys = [e["key"] for e in want["estimates"]]
    for k in ["payload.first_moment_body_kgm[0]", "payload.inertia_origin_kgm2",
              "payload.com_body_m[1]", "payload.inertia_kgm2"]:
        assert k in keys
    p = fit.payload
    assert p["mass_kg"] == fit.value("payload.mass_kg")
    assert p["com_body_m"] == [fit.value("payload.com_body_m[0]"), fit.value("payload.com_body_m[1]")]
    assert p["inertia_kgm2"] == fit.value("payload.inertia_kgm2")
    # the file's own values (the plant): 5 kg, 0.1 kg m^2, centre of mass at the origin, within
    # the noisy-encoder tolerances of tests/identify_bodies.rs
    assert abs(p["mass_kg"] - 5.0) < 0.1
    assert abs(p["inertia_kgm2"] - 0.1) < 0.008
    assert max(abs(c) for c in p["com_body_m"]) < 2e-3
    assert "payload.inertia_kgm2" in fit.report()


def test_the_fitted_body_file_is_the_cli_s(log, cli, tmp_path):
    fit = taut.identify(log, ROBOT)
    out = tmp_path / "fitted.toml"
    fit.save(out)
    cli_out = tmp_path / "cli.toml"
    cli("identify", log, "--robot", ROBOT, "--out", cli_out)
    assert out.read_text() == cli_out.read_text()
    back = taut.Robot.load(out).to_dict()["payload"]
    assert back["mass_kg"] == fit.payload["mass_kg"]
    assert back["inertia_kgm2"] == fit.payload["inertia_kgm2"]
    assert back["com_body_m"] == fit.payload["com_body_m"]



def test_a_chain_s_payload_is_the_cli_s_and_near_the_plant_s(tmp_path, cli):
    """A platform welded to a passive three-link chain, its plant 15 % heavier than the file: the
    fit (from the joint encoders) is the CLI's, and the mass is the plant's within 4 standard
    errors plus 1 %."""
    log = tmp_path / "hybrid.csv"
    cli("run", scenario_path("identification_hybrid"), "--rig-log", log)
    robot = ROBOTS / "hybrid_3link_welded_3cable.toml"
    fit = taut.identify(log, robot)
    assert fit.summary == json.loads(cli("identify", log, "--robot", robot, "--json"))
    truth = 0.5589  # scenarios/identification_hybrid.toml's [plant]
    mass, se = fit.value("payload.mass_kg"), fit.standard_error("payload.mass_kg")
    assert abs(mass - truth) <= 4 * se + 0.01 * truth, (mass, se)
    assert abs(mass - 0.486) > 0.05  # not the file's own value
    assert fit.identified("payload.inertia_kgm2")
