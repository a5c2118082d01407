"""The type stub names what the objects have: every attribute of a plan and a run of each kind
of robot is in `_taut.pyi`, and every name the stub gives them exists."""

import ast
import pathlib

import pytest

import taut
from conftest import scenario_path

STUB = pathlib.Path(taut.__file__).with_name("_taut.pyi")
if not STUB.exists():  # an editable or source checkout
    STUB = pathlib.Path(__file__).resolve().parents[1] / "taut" / "_taut.pyi"


def stub_names(cls):
    tree = ast.parse(STUB.read_text())
    node = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls)
    names = {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
    names |= {n.name for n in node.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")}
    return names


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


@pytest.mark.parametrize("name", ["point_mass_3cable_line", "kntu_vertical_line", "hybrid_line"])
def test_the_stub_names_every_attribute_of_plans_and_runs(name):
    sc = taut.Scenario.load(scenario_path(name))
    p = taut.plan(sc, rate_hz=50.0)
    assert public(p) == stub_names("Plan")
    r = taut.run(sc, every=1000, rate_hz=50.0)
    assert public(r) == stub_names("Run")
