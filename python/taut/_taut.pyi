"""Type hints of the extension module ``taut._taut`` (re-exported by ``taut``)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.int64]
StrPath = Union[str, "PathLike[str]"]
Timing = str  # "quintic", "time_optimal" (or "time-optimal"), "smooth", "rate_limited"

class ScenarioError(ValueError):
    """A scenario, robot or study that cannot be used; ``str(e)`` is the CLI's message."""

    file: Optional[str]
    """The scenario or robot file it came from (``<toml>``/``<dict>`` for text or a dict)."""
    key: Optional[str]
    """The dotted key at fault, or None when no one key is."""
    value: Optional[str]
    """The key's value as written, or None."""
    reason: str
    """What is wrong and what would be valid."""

class Robot:
    """A planar cable robot: base polygon, cables, payload, optional passive arm, tension limits."""

    @staticmethod
    def load(path: StrPath) -> Robot: ...
    @staticmethod
    def from_toml(text: str) -> Robot: ...
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Robot: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def name(self) -> str: ...
    @property
    def cable_count(self) -> int: ...
    @property
    def has_arm(self) -> bool: ...
    @property
    def tension_bounds_n(self) -> Tuple[float, float]: ...

class Scenario:
    """A loaded, checked scenario; ``set`` changes a numeric key as ``taut run --set`` does."""

    @staticmethod
    def load(path: StrPath) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, base_dir: Optional[StrPath] = None) -> Scenario: ...
    @staticmethod
    def from_dict(d: Mapping[str, Any], base_dir: Optional[StrPath] = None) -> Scenario: ...
    def set(self, key: str, value: float) -> None: ...
    def get(self, key: str) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...
    def copy(self) -> Scenario: ...
    def __copy__(self) -> Scenario: ...
    def __deepcopy__(self, memo: Any) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def cable_count(self) -> int: ...
    @property
    def timing(self) -> str: ...
    @property
    def robot(self) -> Robot:
        """The planner's and controller's robot."""
    @property
    def plant(self) -> Robot:
        """The simulated machine."""

class Plan:
    """A planned trajectory sampled at ``rate_hz``; ``summary`` is ``taut plan --json``. ``kind``
    is the payload's; an array that means nothing for the kind is None."""

    summary: Dict[str, Any]
    kind: str
    """``"point"``, ``"body"`` (a free rigid body) or ``"chain"`` (a payload on a passive chain)"""
    time_s: FloatArray
    """(N,) s"""
    l: FloatArray
    """(N,) path coordinate s: m on a line or spline, rad on a point's arc, m of the pose
    coordinate for a body or a chain"""
    ld: FloatArray
    """(N,) s'"""
    ldd: FloatArray
    """(N,) s''"""
    position_m: FloatArray
    """(N, 2) the payload (a body's origin, a chain's end)"""
    velocity_mps: FloatArray
    """(N, 2)"""
    acceleration_mps2: FloatArray
    """(N, 2)"""
    pose: Optional[FloatArray]
    """(N, 3) ``x_m, y_m, phi_rad`` of a body payload (free or on a chain); None for a point"""
    pose_velocity: Optional[FloatArray]
    """(N, 3) m/s, m/s, rad/s"""
    pose_acceleration: Optional[FloatArray]
    """(N, 3) m/s^2, m/s^2, rad/s^2"""
    joints_rad: Optional[FloatArray]
    """(N, freedom) a chain's coordinates: the links' absolute angles, then a pivoted body's
    orientation; None without a chain"""
    joint_velocity_radps: Optional[FloatArray]
    """(N, freedom)"""
    joint_acceleration_radps2: Optional[FloatArray]
    """(N, freedom)"""
    cable_length_m: FloatArray
    """(N, cables): the model's lengths from each exit point to the payload or attachment"""
    tension_n: FloatArray
    """(N, cables): the model's tensions, NaN where it gives none"""
    envelope: Optional[Dict[str, Any]]
    """a point's ``l`` (K,), ``ld_lim`` float, ``ldd_inf``/``ldd_sup`` (K,), ``u_n``/``s_n`` (K,
    rows); None for a body or a chain"""
    tf_s: float
    verified: bool

class Run:
    """A simulated run; ``summary`` is ``taut run --json``; one array row per kept control tick."""

    summary: Dict[str, Any]
    passed: bool
    checks: List[Dict[str, Any]]
    plan: Plan
    time_s: FloatArray
    planned_position_m: FloatArray
    true_position_m: FloatArray
    encoder_position_m: FloatArray
    planned_velocity_mps: FloatArray
    true_velocity_mps: FloatArray
    estimated_velocity_mps: FloatArray
    tension_n: FloatArray
    """(N, cables) true tensions at the tick"""
    tension_mean_n: FloatArray
    """(N, cables) true tensions averaged over the control period ending at the tick"""
    commanded_tension_n: FloatArray
    planned_tension_n: FloatArray
    motor_torque_nm: FloatArray
    drive_torque_nm: FloatArray
    pulley_angle_rad: FloatArray
    friction_torque_nm: FloatArray
    wrap_angle_rad: FloatArray
    slack: BoolArray
    """(N, cables)"""
    arm_rad: Optional[FloatArray]
    """(N, 2) ``phi1``, ``phi2 - phi1``; None without an arm"""
    planned_pose: Optional[FloatArray]
    """(N, 3) ``x_m, y_m, phi_rad`` of a body payload (free or on a chain); None for a point"""
    true_pose: Optional[FloatArray]
    """(N, 3)"""
    orientation_error_rad: Optional[FloatArray]
    """(N,) planned - true orientation; None for a point"""
    joints_rad: Optional[FloatArray]
    """(N, freedom) a chain's true coordinates; None without a chain"""
    planned_joints_rad: Optional[FloatArray]
    """(N, freedom) the coordinates the controller aims at"""
    joint_error_rad: Optional[FloatArray]
    """(N, freedom) planned - true"""
    @property
    def tracking_error_m(self) -> FloatArray:
        """(N,) ``|planned - true|``, m"""

class Robust:
    """A Monte Carlo study over ``[uncertainty]``; ``table`` has the columns of ``taut robust --csv``."""

    summary: Dict[str, Any]
    passed: bool
    table: Dict[str, Any]

class Sweep:
    """A grid or Monte Carlo design; ``table`` has the columns of ``taut sweep --csv``."""

    summary: Dict[str, Any]
    passed: bool
    table: Dict[str, Any]

class Sew:
    """The static equilibrium workspace; ``table`` has the columns of ``taut sew --csv``."""

    summary: Dict[str, Any]
    table: Dict[str, Any]
    nx: int
    ny: int

class Identification:
    """A fit of a robot to a rig log (``taut identify``); ``summary`` is ``taut identify --json``."""

    summary: Dict[str, Any]
    @property
    def estimates(self) -> Dict[str, Dict[str, Any]]:
        """``{key: {"value", "standard_error", "given", "identified", "why"}}`` (NaN: none)"""
    @property
    def payload(self) -> Dict[str, Any]:
        """``{"mass_kg"}``, and for a rigid body ``"com_body_m": [x, y]`` and ``"inertia_kgm2"``
        (about the centre of mass); None where the log does not determine it"""
    def value(self, key: str) -> float: ...
    def standard_error(self, key: str) -> float: ...
    def identified(self, key: str) -> bool: ...
    @property
    def not_in_model(self) -> List[Tuple[str, str]]:
        """``(key, why)`` of the parameters never fitted"""
    @property
    def residual_rms_n(self) -> float:
        """rms of the force-balance residual, N"""
    @property
    def friction_feedforward_nm(self) -> Optional[float]:
        """``controller.friction_compensation_nm``: the smallest identified Coulomb level, N m"""
    @property
    def samples_used(self) -> int: ...
    def report(self) -> str:
        """the text report of ``taut identify``"""
    def to_toml(self) -> str:
        """the fitted robot file (``taut identify --out``)"""
    def save(self, path: StrPath) -> None: ...

def identify(
    log_path: StrPath, robot: StrPath, half_window_s: Optional[float] = None
) -> Identification:
    """Fit the robot file's payload (a point's mass; a rigid body's mass, centre of mass and
    inertia) and drive parameters to a rig log (``taut identify``); a chain's payload from its joint encoders."""

def plan(scenario: Scenario, timing: Optional[Timing] = None, rate_hz: float = 1000.0) -> Plan:
    """Plan the scenario's path (``taut plan``) with its payload's planner (a point's, a rigid
    body's, a chain's); the GIL is released while planning."""

def run(
    scenario: Scenario,
    timing: Optional[Timing] = None,
    every: int = 1,
    rrd: Optional[StrPath] = None,
    rate_hz: float = 1000.0,
    allow_long_run: bool = False,
    rig_log: Optional[StrPath] = None,
) -> Run:
    """Plan, simulate and check (``taut run``) a point, a body or a chain; the GIL is released;
    Ctrl-C stops the run.
    ``rig_log``: write the rig log there (``taut run --rig-log``), the input of ``identify``."""

def robust(
    scenario: Scenario, samples: int = 100, seed: int = 1, allow_sample_errors: bool = False
) -> Robust:
    """Monte Carlo over ``[uncertainty]`` (``taut robust``), in parallel, without the GIL."""

def sweep(
    scenario: Scenario,
    vary: Union[Mapping[str, Sequence[float]], Sequence[str], str],
    samples: Optional[int] = None,
    seed: int = 1,
) -> Sweep:
    """A grid or Monte Carlo design over numeric keys (``taut sweep``), in parallel."""

def sew(
    robot: Union[Robot, Scenario, StrPath],
    nx: int = 72,
    ny: int = 112,
    orientation_rad: Optional[float] = None,
) -> Sew:
    """The static equilibrium workspace over the robot's base polygon (``taut sew``); a rigid
    body's at ``orientation_rad`` (default 0, ``--orientation-rad``); a payload on a passive chain in
    its joints' static balance (``orientation_rad`` where its pose takes one), with a
    ``joint{k}_rad`` column per coordinate."""
