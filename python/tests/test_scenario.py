"""Scenarios and robots: loading, `set`, and the errors that name the key at fault."""

import copy
import tomllib

import pytest

import taut
from conftest import ROBOTS, scenario_path


def flat(d, prefix=""):
    """A nested dict as {dotted key: value}."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flat(v, key + "."))
        else:
            out[key] = v
    return out


def test_load_reads_the_files_robot():
    sc = taut.Scenario.load(scenario_path("point_mass_3cable_line"))
    with open(ROBOTS / "point_mass_3cable.toml", "rb") as f:
        robot_file = tomllib.load(f)
    assert sc.name == "point_mass_3cable_line"
    assert sc.cable_count == len(robot_file["cables"]) == 3
    assert sc.robot.name == robot_file["name"]
    assert not sc.robot.has_arm
    assert taut.Scenario.load(scenario_path("paper_t1_line")).robot.has_arm


def test_set_changes_exactly_that_key():
    sc = taut.Scenario.load(scenario_path("paper_t1_line"))
    before = flat(sc.to_dict())
    sc.set("plant.payload_mass_kg", 2.1)
    after = flat(sc.to_dict())
    changed = {k for k in before.keys() | after.keys() if before.get(k) != after.get(k)}
    assert changed == {"plant.payload_mass_kg"}
    assert sc.get("plant.payload_mass_kg") == pytest.approx(2.1)
    # the plant changed, the planner's robot did not (the model and the machine are apart)
    assert sc.plant.to_dict()["payload"]["mass_kg"] == pytest.approx(2.1)
    nominal = taut.Scenario.load(scenario_path("paper_t1_line"))
    assert sc.robot.to_dict() == nominal.robot.to_dict()


def test_set_of_a_whole_number_and_a_cable_key():
    sc = taut.Scenario.load(scenario_path("point_mass_3cable_line"))
    sc.set("planner.grid_points", 500)
    assert sc.get("planner.grid_points") == 500
    sc.set("plant.cables.2.youngs_modulus_pa", 50e9)
    cables = sc.plant.to_dict()["cables"]
    assert [c["youngs_modulus_pa"] for c in cables] == pytest.approx([100e9, 100e9, 50e9])


@pytest.mark.parametrize(
    "key, value",
    [
        ("plant.payload_mas_kg", 2.0),  # a misspelt plant key
        ("controler.kp_per_s2", 900.0),  # a misspelt table
        ("plant.payload_mass_kg", -1.0),  # out of range
        ("plant.cables.7.youngs_modulus_pa", 1e9),  # the robot has 3 cables
    ],
)
def test_a_bad_set_raises_with_the_key_and_leaves_the_scenario(key, value):
    sc = taut.Scenario.load(scenario_path("point_mass_3cable_line"))
    before = sc.to_toml()
    with pytest.raises(taut.ScenarioError) as e:
        sc.set(key, value)
    assert e.value.key is not None and key.split(".")[-1] in e.value.key
    assert e.value.reason
    assert key.split(".")[-1] in str(e.value)
    assert sc.to_toml() == before


def test_dict_and_toml_round_trip_to_the_same_plan():
    path = scenario_path("point_mass_2cable_line")
    with open(path, "rb") as f:
        d = tomllib.load(f)
    a = taut.Scenario.load(path)
    b = taut.Scenario.from_dict(d, base_dir=path.parent)
    c = taut.Scenario.from_toml(path.read_text(), base_dir=str(path.parent))
    tfs = {taut.plan(s).tf_s for s in (a, b, c)}
    assert len(tfs) == 1


def test_a_bad_key_in_a_dict_names_it():
    path = scenario_path("point_mass_2cable_line")
    with open(path, "rb") as f:
        d = tomllib.load(f)
    d = copy.deepcopy(d)
    d["limits"]["speed_limit_mps"] = -2.0
    with pytest.raises(taut.ScenarioError) as e:
        taut.Scenario.from_dict(d, base_dir=path.parent)
    assert e.value.key == "limits.speed_limit_mps"
    assert e.value.value is not None and "-2" in e.value.value
    assert "<dict>" in e.value.file


def test_a_bad_robot_dict_names_the_key():
    with open(ROBOTS / "point_mass_2cable.toml", "rb") as f:
        d = tomllib.load(f)
    assert taut.Robot.from_dict(d).cable_count == 2
    d["payload"]["mass_kg"] = -1.0
    with pytest.raises(taut.ScenarioError) as e:
        taut.Robot.from_dict(d)
    assert e.value.key == "payload.mass_kg"
    assert e.value.reason


def test_a_missing_file_names_it(tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(taut.ScenarioError) as e:
        taut.Scenario.load(missing)
    assert "nope.toml" in str(e.value)


def test_a_copy_is_independent():
    sc = taut.Scenario.load(scenario_path("paper_t1_line"))
    other = copy.deepcopy(sc)
    other.set("plant.payload_mass_kg", 2.5)
    assert sc.get("plant.payload_mass_kg") is None
    assert other.get("plant.payload_mass_kg") == pytest.approx(2.5)
