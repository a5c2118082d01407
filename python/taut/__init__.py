"""taut from Python: planar cable-driven parallel robots.

Load a scenario (``Scenario.load``, ``Scenario.from_toml``, ``Scenario.from_dict``), change its
keys (``scenario.set("plant.payload_mass_kg", 2.1)``, the keys of ``taut run --set``), then
``plan`` it, ``run`` it (plan, simulate, check) or study it (``robust``, ``sweep``, ``sew``);
fit a robot to a rig log recorded on the machine (``identify``).
Every call runs the same code as the ``taut`` command line; results carry the CLI's ``--json``
object as ``summary`` and their samples as numpy arrays sized by the robot's cable count.
Errors in a scenario, a robot file or a study raise ``ScenarioError`` with ``file``, ``key``,
``value`` and ``reason``.
"""

from ._taut import (
    Identification,
    Plan,
    Robot,
    Robust,
    Run,
    Scenario,
    ScenarioError,
    Sew,
    Sweep,
    __version__,
    identify,
    plan,
    robust,
    run,
    sew,
    sweep,
)

__all__ = [
    "Identification",
    "Plan",
    "Robot",
    "Robust",
    "Run",
    "Scenario",
    "ScenarioError",
    "Sew",
    "Sweep",
    "__version__",
    "identify",
    "plan",
    "robust",
    "run",
    "sew",
    "sweep",
]
