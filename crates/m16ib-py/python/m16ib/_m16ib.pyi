"""Type stubs of the extension module m16ib._m16ib (see the docstrings for details).

Units: m, kg, rad, s, N·m. Joint arrays: (6,) for one state or (N, 6) for N
states. Inputs may be any array-like of real numbers (converted to float64);
bad shapes, NaN/inf values and non-numeric data raise ValueError naming the argument.
"""

import os
from collections.abc import Sequence
from typing import Literal, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
F64Array = npt.NDArray[np.float64]
Task = Literal["none", "along-tool-axis", "normal-to-tool-axis", "full"] | Literal[0, 1, 2, 3]
Rates = Literal["exact", "finite-difference", "finite-difference-filtered"]
SampleRates = Literal["central", "backward", "backward-filtered", "file"]
PathLike = Union[str, "os.PathLike[str]"]

__version__: str
REPORT_Q0: tuple[float, float, float, float, float, float]
"""The Annex's IK start guess t0 (rad); it leads to the report's joint branch."""
REPORT_ORIENTATION: tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]
"""The report's constant orientation Q_f of F7 (eq. 1), rows."""
PARALLEL_THRESHOLD: int
"""Batches of at least this many states are split across cores."""
BUILD_PROFILE: str
"""The Cargo profile the extension was built in: "wheel" for the published wheel (the
build the speed figures are of), "ci" for the test suite's quicker build."""

class IkError(ValueError):
    """The IK cannot reach a pose (no convergence, or a solution outside a joint range)."""

class Payload:
    """A rigid body fixed to the flange F7: mass (kg), com (3,) from O7 in F7 (m), inertia (3, 3) about the
    centre of mass in F7's axes (kg·m², symmetric PSD). ValueError names a bad argument."""

    def __init__(self, mass: float, com: ArrayLike | None = None, inertia: ArrayLike | None = None) -> None: ...
    @property
    def mass(self) -> float: ...
    @property
    def com(self) -> F64Array: ...
    @property
    def inertia(self) -> F64Array: ...

class Robot:
    """The FANUC M-16iB of the report with a payload at the flange F7."""

    def __init__(
        self,
        payload: float = 2.0,
        payload_com: ArrayLike | None = None,
        payload_inertia: ArrayLike | None = None,
    ) -> None: ...
    @staticmethod
    def from_urdf(
        path: str | os.PathLike[str],
        base_link: str | None = None,
        tip_link: str | None = None,
        payload: float = 0.0,
        strict: bool = False,
    ) -> Robot:
        """Any six-joint serial arm from a URDF (chain base_link → tip_link); payload: point mass (kg) added at the tip."""
    @staticmethod
    def from_dh(
        rows: ArrayLike,
        convention: str = "standard",
        inertias: Sequence[tuple[float, ArrayLike, ArrayLike]] | None = None,
        q_min: ArrayLike | None = None,
        q_max: ArrayLike | None = None,
        qd_max: ArrayLike | None = None,
        gravity: ArrayLike | None = None,
        payload: float = 0.0,
        strict: bool = False,
    ) -> Robot:
        """A six-joint arm from its DH table: rows (6, 3|4) a, d, alpha[, offset]; convention "standard" or "modified"; inertias six (mass, com, I) in link frames."""
    @staticmethod
    def from_file(path: str | os.PathLike[str], payload: float = 0.0, strict: bool = False) -> Robot:
        """A robot from a DH robot file (JSON), as `m16ib --robot FILE.json` reads it."""
    def inertia_warnings(self) -> list[str]:
        """Every body whose inertia no real body has: body, inequality, numbers."""
    @staticmethod
    def m16ib(
        payload: float = 2.0,
        payload_com: ArrayLike | None = None,
        payload_inertia: ArrayLike | None = None,
    ) -> Robot:
        """payload: mass (kg) ≥ 0; payload_com: (3,) from O7 in F7 (m); payload_inertia: (3, 3) about the CoM in F7 (kg·m²)."""
    @property
    def payload(self) -> float:
        """Payload mass (kg)."""
    @property
    def payload_com(self) -> F64Array:
        """(3,) payload centre of mass from O7, in F7 (m)."""
    @property
    def payload_inertia(self) -> F64Array:
        """(3, 3) payload inertia about its centre of mass, in F7 axes (kg·m²)."""
    @property
    def total_mass(self) -> float:
        """Robot plus payload (kg)."""
    def with_payload(self, payload: Payload) -> Robot:
        """The same robot carrying payload instead of its own."""
    def with_armature(self, armature: ArrayLike) -> Robot:
        """The same robot with (6,) rotor inertias N²·J_m (kg·m²) on the joints, as Pinocchio's model.armature."""
    @property
    def armature(self) -> list[float]:
        """(6,) rotor inertias N²·J_m (kg·m²) in the model; zeros unless set by with_armature."""
    @property
    def q_min(self) -> F64Array:
        """(6,) lower joint limits (rad)."""
    @property
    def q_max(self) -> F64Array:
        """(6,) upper joint limits (rad)."""
    @property
    def qd_max(self) -> F64Array:
        """(6,) joint speed limits (rad/s)."""
    @property
    def gravity(self) -> F64Array:
        """(3,) gravity in the base frame (m/s²)."""
    @property
    def dh(self) -> F64Array:
        """(6, 3) DH table: a (m), b (m), α (rad) per member."""
    def q_mid(self) -> F64Array:
        """(6,) mid-range of every joint (rad)."""
    def fk(self, q: ArrayLike) -> F64Array:
        """q (6,) or (N, 6) rad -> (4, 4) or (N, 4, 4) pose of F7 in the base frame (m)."""
    def jacobian(self, q: ArrayLike) -> F64Array:
        """q (6,) or (N, 6) rad -> (6, 6) or (N, 6, 6) geometric Jacobian of O7, rows ω then v (base frame)."""
    def ik(
        self,
        pose: ArrayLike,
        q0: ArrayLike,
        *,
        orientation_task: Task = "full",
        position_task: Task = "full",
        step: float = 1.0,
        null_space_gain: float = 4.0,
        max_iterations: int = 100,
        position_tolerance: float = 1e-12,
        orientation_tolerance: float = 1e-12,
    ) -> F64Array:
        """pose (4, 4), q0 (6,) rad -> (6,) rad. Raises IkError when the pose cannot be reached."""
    def ik_all(self, pose: ArrayLike) -> list[IkSolution]:
        """pose (4, 4) -> every closed-form solution (up to 8). Raises IkError when out of reach."""
    def ik_nearest(self, pose: ArrayLike, q_ref: ArrayLike) -> IkSolution:
        """pose (4, 4), q_ref (6,) rad -> the solution inside the limits nearest to q_ref."""
    def ik_all_batch(self, poses: ArrayLike) -> tuple[F64Array, npt.NDArray[np.bool_]]:
        """poses (N, 4, 4) -> q (N, 8, 6) rad (NaN for missing branches), valid (N, 8)."""
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> F64Array:
        """q, qd, qdd (6,) or (N, 6) in rad, rad/s, rad/s² -> τ (6,) or (N, 6) in N·m."""
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Dynamics:
        """As rnea, with every member's state."""
    def mass_matrix(self, q: ArrayLike) -> F64Array:
        """q (6,) or (N, 6) rad -> M(θ) (6, 6) or (N, 6, 6) in kg·m² (joint side), exactly symmetric."""
    def nonlinear_effects(self, q: ArrayLike, qd: ArrayLike) -> F64Array:
        """q, qd (6,) or (N, 6) in rad, rad/s -> h(θ, θ̇) = C θ̇ + g (6,) or (N, 6) in N·m (rnea at θ̈ = 0)."""
    def gravity_torques(self, q: ArrayLike) -> F64Array:
        """q (6,) or (N, 6) rad -> g(θ) (6,) or (N, 6) in N·m (rnea at θ̇ = θ̈ = 0)."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> F64Array:
        """q, qd, tau (6,) or (N, 6) in rad, rad/s, N·m -> θ̈ (6,) or (N, 6) in rad/s² (ABA; the inverse of rnea)."""

class IkSolution:
    """One closed-form IK solution."""
    @property
    def q(self) -> F64Array:
        """(6,) joint angles (rad)."""
    @property
    def config(self) -> str:
        """FANUC's configuration, e.g. "N U T, 0, 0, 0"."""
    @property
    def within_limits(self) -> bool: ...
    @property
    def singular(self) -> str | None:
        """"wrist", "shoulder", "elbow" or None."""

class Dynamics:
    """Result of Robot.inverse_dynamics; member arrays are (7, 3) or (N, 7, 3) (six links, then the payload)."""

    @property
    def tau(self) -> F64Array:
        """(6,) or (N, 6) motor torques (N·m)."""
    @property
    def omega(self) -> F64Array:
        """ω_i (rad/s) in F_{i+1}."""
    @property
    def omega_dot(self) -> F64Array:
        """ω̇_i (rad/s²) in F_{i+1}."""
    @property
    def c(self) -> F64Array:
        """Centre of mass c_i from the base origin (m), in F_{i+1} axes."""
    @property
    def c_dot(self) -> F64Array:
        """ċ_i (m/s) in F_{i+1}."""
    @property
    def c_ddot(self) -> F64Array:
        """c̈_i with gravity folded in (m/s²), in F_{i+1}."""
    @property
    def f(self) -> F64Array:
        """Force F_i on member i from member i−1 (N), in F_i."""
    @property
    def sigma(self) -> F64Array:
        """Moment σ_i about O_i on member i from member i−1 (N·m), in F_i."""

Limit6 = ArrayLike | list[float | None]

class Drives:
    """Six drive trains, motor side, SI: gear_ratio N > 0, efficiency η in (0, 1], rotor_inertia_kgm2 J_m,
    viscous_nms_per_rad B, coulomb_nm T_c ≥ 0, and the motor limits rated_torque_nm, peak_torque_nm (N·m),
    max_speed_rpm (rpm), each entry > 0 or None (no limit). ValueError names the key and the joint."""

    def __init__(
        self,
        gear_ratio: ArrayLike,
        efficiency: ArrayLike | None = None,
        rotor_inertia_kgm2: ArrayLike | None = None,
        viscous_nms_per_rad: ArrayLike | None = None,
        coulomb_nm: ArrayLike | None = None,
        rated_torque_nm: Limit6 | None = None,
        peak_torque_nm: Limit6 | None = None,
        max_speed_rpm: Limit6 | None = None,
    ) -> None: ...
    @staticmethod
    def from_json(path: PathLike) -> Drives:
        """Reads a drives file (JSON). ValueError (FILE:LINE, key, joint) if malformed, OSError if unreadable."""
    @property
    def gear_ratio(self) -> list[float]: ...
    @property
    def efficiency(self) -> list[float]: ...
    @property
    def rotor_inertia_kgm2(self) -> list[float]: ...
    @property
    def viscous_nms_per_rad(self) -> list[float]: ...
    @property
    def coulomb_nm(self) -> list[float]: ...
    @property
    def rated_torque_nm(self) -> list[float | None]: ...
    @property
    def peak_torque_nm(self) -> list[float | None]: ...
    @property
    def max_speed_rpm(self) -> list[float | None]: ...
    @property
    def armature(self) -> list[float]:
        """N²·J_m (kg·m²) per joint: Pinocchio's model.armature."""

class Trajectory:
    """A sampled joint trajectory with its torques (read-only arrays). From
    read_trj: angles only (qd, qdd, tau and ik_iterations are None). From
    simulate: err is the tracking error q_ref − q."""

    def __init__(
        self,
        q: ArrayLike,
        dt: float,
        qd: ArrayLike | None = None,
        qdd: ArrayLike | None = None,
        tau: ArrayLike | None = None,
        *,
        robot: Robot | None = None,
    ) -> None:
        """q, qd, qdd, tau (N, 6) in rad, rad/s, rad/s², N·m at t_k = k·dt (s); robot default Robot.m16ib(2.0)."""
    @property
    def robot(self) -> Robot | None:
        """The model (None when read from a .trj file)."""
    @property
    def dt(self) -> float:
        """Sample period (s)."""
    @property
    def duration(self) -> float:
        """t_last − t_0 (s)."""
    @property
    def t(self) -> F64Array:
        """(N,) time (s)."""
    @property
    def q(self) -> F64Array:
        """(N, 6) joint angles (rad)."""
    @property
    def qd(self) -> F64Array | None:
        """(N, 6) joint rates (rad/s)."""
    @property
    def qdd(self) -> F64Array | None:
        """(N, 6) joint accelerations (rad/s²)."""
    @property
    def tau(self) -> F64Array | None:
        """(N, 6) motor torques (N·m)."""
    @property
    def ik_iterations(self) -> npt.NDArray[np.uint64] | None:
        """(N,) IK iterations per sample."""
    @property
    def err(self) -> F64Array | None:
        """(N, 6) tracking error q_ref − q (rad) of a simulation; None otherwise."""
    @property
    def tau_motor(self) -> F64Array | None:
        """(N, 6) motor torques τ_m (N·m, motor side) with drives; None otherwise."""
    @property
    def speed_motor(self) -> F64Array | None:
        """(N, 6) motor speeds ω_m = N·q̇ (rad/s) with drives; None otherwise."""
    @property
    def drives(self) -> Drives | None:
        """The drives of tau_motor and speed_motor, or None."""
    def __len__(self) -> int: ...
    def to_trj_string(self) -> str:
        """The report's .trj text."""
    def to_csv_string(self) -> str:
        """The lift.csv text (shortest round-trip decimals). ValueError without rates."""
    def write_trj(self, path: PathLike) -> None:
        """Writes the .trj file atomically. Raises OSError."""
    def write_csv(self, path: PathLike) -> None:
        """Writes lift.csv atomically (the CLI's bytes). Raises OSError; ValueError without rates."""
    def write_mcap(self, path: PathLike) -> None:
        """Writes the Foxglove MCAP log atomically (the CLI's bytes). Raises OSError; ValueError without rates."""
    def write_plots(self, dir: PathLike) -> list[str]:
        """Writes the report's figures as PNG files into dir; returns their paths."""
    def summary(self, dwell: float = 0.0) -> str:
        """Per-joint peak torque, speed against its limit, and range margin; with drives the motor sizing
        (peak and RMS torque over the motion and the duty cycle with dwell s at the final pose, speed)."""
    def summary_dict(self, dwell: float = 0.0) -> dict:
        """The summary with the keys of the CLI's STEM.summary.json (SI units; None: no limit)."""
    def within_limits(self) -> bool:
        """True when no joint or motor limit is exceeded."""

def read_trj(path: PathLike) -> Trajectory:
    """Reads a .trj file strictly: t (N,) s and q (N, 6) rad. ValueError (FILE:LINE) if malformed, OSError if unreadable."""

def lift(
    mass: float = 2.0,
    height: float = 0.2,
    time: float | Literal["min"] = 10.0,
    dt: float = 0.04,
    *,
    start: ArrayLike = (-0.2, 0.6, 0.38),
    direction: ArrayLike = (0.0, 0.0, 1.0),
    orientation: ArrayLike | None = None,
    q0: ArrayLike | None = None,
    rates: Rates = "exact",
    robot: Robot | None = None,
    drives: Drives | None = None,
    limits: dict | PathLike | None = None,
    orientation_task: Task = "full",
    position_task: Task = "full",
    step: float = 1.0,
    null_space_gain: float = 4.0,
    max_iterations: int = 100,
    position_tolerance: float = 1e-12,
    orientation_tolerance: float = 1e-12,
) -> Trajectory:
    """Plans the report's lift (mass kg, height m, time s, dt s; direction normalised) and computes its torques."""

def simulate(
    traj: Trajectory,
    kp: ArrayLike | None = None,
    kd: ArrayLike | None = None,
    open_loop: bool = False,
    substeps: int = 10,
    drives: Drives | None = None,
) -> Trajectory:
    """Applies traj.tau to traj.robot under a PD loop (kp N·m/rad, kd N·m·s/rad; default critically damped at
    10 Hz), ABA + RK4 with substeps steps per sample; returns the simulated run with err (N, 6) = q_ref − q (rad)."""

def dynamics(
    traj_or_path: Trajectory | PathLike,
    robot: Robot | None = None,
    rates: SampleRates = "central",
    drives: Drives | None = None,
) -> Trajectory:
    """The torques (N·m) of a Trajectory or a .trj/.csv file, rates from the samples (or 'file': the input's own).
    robot default: the trajectory's own, else Robot.m16ib(2.0)."""

def retime(
    traj: Trajectory,
    limits: dict | PathLike | None = None,
    drives: Drives | None = None,
    grid: int | None = None,
    dt: float | None = None,
    robot: Robot | None = None,
) -> Trajectory:
    """The fastest motion along traj's path (TOPP-RA; natural cubic spline at chord-length knots), rest to rest,
    under the speed, acceleration and torque limits (limits: a dict of the limits file's keys or a path) and the
    motors' speed and peak torque; sampled uniformly at dt (default traj.dt) or less. ValueError names what fails."""

Spec = str | float | Sequence[float] | F64Array

def sweep(
    mass: Spec,
    height: Spec,
    time: Spec | Literal["min"],
    *,
    dt: float | None = None,
    start: ArrayLike | None = None,
    direction: ArrayLike | None = None,
    orientation: ArrayLike | None = None,
    q0: ArrayLike | None = None,
    rates: Rates | None = None,
    robot: Robot | None = None,
    drives: Drives | None = None,
    limits: dict | PathLike | None = None,
    dwell: float = 0.0,
    jobs: int | None = None,
    rows: tuple[int, int] | None = None,
    **options: float | int | Task,
) -> dict:
    """`lift` at every point of mass × height × time (time fastest), as `m16ib sweep`, with the GIL released:
    a dict of the CSV's columns (float arrays, `feasible` bool, `binding` and `reason` lists of str). The
    package's `m16ib.sweep` returns them as a `SweepResult` of numpy arrays."""

def sweep_grid(mass: Spec, height: Spec, time: Spec | Literal["min"]) -> tuple[F64Array, F64Array, F64Array | str]:
    """The grid's axes as `sweep` reads them (`time` the string "min" for the shortest duration)."""
