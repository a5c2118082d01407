"""Identification from Python: the rig log written by a run is the CLI's, the fit is the CLI's,
the fitted robot file carries the fitted values and recovers the simulated plant, and bad logs
are refused with the column or key named."""

import json
import math

import pytest

import taut
from conftest import ROBOTS, scenario_path

SCENARIO = scenario_path("identification_point_mass_3cable")
ROBOT = ROBOTS / "point_mass_3cable.toml"


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    """The excitation's rig log written by `taut.run(rig_log=...)`, and the path's folder."""
    d = tmp_path_factory.mktemp("identify")
    log = d / "pm3.csv"
    run = taut.run(taut.Scenario.load(SCENARIO), every=100, rig_log=log)
    assert run.passed
    return d, log


@pytest.fixture(scope="module")
def fit(logs):
    return taut.identify(logs[1], ROBOT)


def test_the_rig_log_is_the_one_the_cli_writes(logs, cli):
    d, log = logs
    cli_log = d / "cli.csv"
    cli("run", SCENARIO, "--rig-log", cli_log)
    assert log.read_bytes() == cli_log.read_bytes()


def same(a, b):
    """Equal numbers, both absent (the JSON's null is the fit's NaN), or equal otherwise."""
    if a is None or b is None:
        return (a is None or (isinstance(a, float) and math.isnan(a))) and (
            b is None or (isinstance(b, float) and math.isnan(b))
        )
    return a == b


def test_the_estimates_are_the_cli_s(logs, fit, cli):
    d, log = logs
    want = json.loads(cli("identify", log, "--robot", ROBOT, "--json"))
    assert fit.summary == want
    assert list(fit.estimates) == [e["key"] for e in want["estimates"]]
    for e in want["estimates"]:
        got = fit.estimates[e["key"]]
        for k in ["value", "standard_error", "given", "identified", "why"]:
            assert same(got[k], e[k]), (e["key"], k, got[k], e[k])
        assert same(fit.value(e["key"]), e["value"])
        assert same(fit.standard_error(e["key"]), e["standard_error"])
        assert fit.identified(e["key"]) == e["identified"]
    assert fit.residual_rms_n == want["residual_rms_n"]
    coulomb = [v["value"] for k, v in fit.estimates.items()
               if v["identified"] and k.endswith(".drive_coulomb_friction_nm")]
    assert fit.friction_feedforward_nm == min(coulomb)
    assert "controller.friction_compensation_nm" in fit.report()
    with pytest.raises(KeyError, match="payload.mass_kg"):
        fit.value("payload.mass")


def test_the_fitted_file_is_the_cli_s_and_recovers_the_plant(logs, fit, cli):
    d, log = logs
    out = d / "fitted.toml"
    fit.save(out)
    cli_out = d / "cli_fitted.toml"
    cli("identify", log, "--robot", ROBOT, "--out", cli_out)
    assert out.read_text() == cli_out.read_text() == fit.to_toml()
    back = taut.Robot.load(out).to_dict()
    mass = fit.estimates["payload.mass_kg"]
    assert back["payload"]["mass_kg"] == mass["value"]
    # the simulated plant's mass (point_mass_3cable_realistic: 2 kg), within three standard errors
    plant = taut.Scenario.load(SCENARIO).plant.to_dict()
    assert abs(mass["value"] - plant["payload"]["mass_kg"]) <= 3 * mass["standard_error"]
    for i, c in enumerate(back["cables"]):
        e = fit.estimates[f"cables[{i}].pulley_inertia_kgm2"]
        if e["identified"]:
            assert c["pulley_inertia_kgm2"] == e["value"]


def test_save_never_overwrites_an_input(logs, fit):
    d, log = logs
    before = log.read_bytes()
    with pytest.raises(ValueError, match="reads"):
        fit.save(log)
    assert log.read_bytes() == before
    assert sorted(p.name for p in d.iterdir() if p.name.startswith(".")) == []


def bad(tmp_path, text, name):
    p = tmp_path / f"{name}.csv"
    p.write_text(text)
    with pytest.raises(taut.ScenarioError) as e:
        taut.identify(p, ROBOT)
    assert e.value.file == str(p)
    assert str(p) in str(e.value)
    return e.value


def test_a_bad_log_raises_with_the_column_or_key_named(logs, tmp_path):
    text = logs[1].read_text()
    e = bad(tmp_path, text.replace("motor_torque2_nm", "torque2"), "renamed")
    assert e.key == "motor_torque2_nm" and "missing column" in e.reason
    header = next(i for i, l in enumerate(text.splitlines()) if not l.startswith("#"))
    lines = text.splitlines()
    row = lines[header + 3].split(",")
    row[2] = "x"
    lines[header + 3] = ",".join(row)
    e = bad(tmp_path, "\n".join(lines) + "\n", "nan")
    assert (e.key, e.value) == ("motor_torque2_nm", "x")
    assert f"line {header + 4}" in e.reason
    e = bad(tmp_path, text.replace("# motor_encoder_counts_per_rev", "# counts"), "key")
    assert e.key == "motor_encoder_counts_per_rev"
    short = "\n".join(text.splitlines()[: header + 20]) + "\n"
    e = bad(tmp_path, short, "short")
    assert e.key is None and "too short" in e.reason
    with pytest.raises(taut.ScenarioError) as e:
        taut.identify(logs[1], ROBOTS / "no_such_robot.toml")
    assert "cannot read" in str(e.value)


def test_bad_arguments(logs, tmp_path):
    with pytest.raises(ValueError, match="half_window_s"):
        taut.identify(logs[1], ROBOT, half_window_s=0.0)
    sc = taut.Scenario.load(scenario_path("point_mass_3cable_line"))
    with pytest.raises(ValueError, match="rig_log"):
        taut.run(sc, every=100, rig_log=tmp_path / "no_such_folder" / "log.csv")
