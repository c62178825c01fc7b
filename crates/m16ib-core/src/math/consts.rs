//! The numbers every module shares: the size of the chain and standard gravity.

/// Number of joints.
pub const NJ: usize = 6;

/// Number of members in the dynamics: six links and the payload (member 7).
pub const NM: usize = NJ + 1;

/// Standard gravity (m/s²), the report's 9.81.
pub const G: f64 = 9.81;

/// The range given to a joint without one of its own (URDF `continuous`):
/// two turns either way, wide enough never to bind, finite so that the IK's
/// mid-range θ̄ and weights 1/(θ_max − θ_min)² stay defined.
pub const CONTINUOUS_RANGE: f64 = 4.0 * std::f64::consts::PI;

/// Most samples a trajectory may have: a path's T/dt + 1, and the rows of a
/// `.trj` or CSV file.
pub const MAX_POINTS: usize = 10_000_000;

/// Most memory (bytes) a job (`lift`, `dynamics`) may need, estimated before
/// anything is allocated ([`JOB_BYTES_PER_SAMPLE`] per sample): 4 GiB, about
/// 4 million samples (`lift --dt 1e-6` over 10 s, 10⁷ samples, is refused).
pub const MAX_JOB_BYTES: u64 = 4 << 30;

/// Memory one sample of a job takes: the sample itself (t, θ, θ̇, θ̈, τ:
/// 200 bytes, and the IK's iteration count) and what is made of it at once
/// (its CSV row of 25 numbers of up to 24 characters, its `.trj` line, or
/// the numpy arrays of the Python result, and the log): 1 KiB.
pub const JOB_BYTES_PER_SAMPLE: u64 = 1024;

/// Longest duration T (s) of a planned motion: about 11.6 days.
pub const MAX_DURATION: f64 = 1e6;

/// Highest peak speed (m/s) of a planned path (the report's profile peaks at
/// 2H/T): ten times a rifle bullet's, beyond any arm.
pub const MAX_PATH_SPEED: f64 = 1e4;

/// Largest mass (kg) of a payload or a URDF link: 1000 t, beyond any arm's.
/// With the other bounds here every torque stays far below f64's range.
pub const MAX_MASS: f64 = 1e6;

/// Largest length (m) of a URDF offset (a joint origin, a centre of mass): 1 km.
pub const MAX_LENGTH: f64 = 1e3;

/// Largest |entry| (kg·m²) of a URDF inertia tensor: [`MAX_MASS`]·[`MAX_LENGTH`]².
pub const MAX_INERTIA: f64 = MAX_MASS * MAX_LENGTH * MAX_LENGTH;

/// Largest |θ| (rad) of a trajectory sample: about 1600 turns (sin and cos
/// still exact to 1e-12 there; a real joint turns at most a few times).
pub const MAX_ANGLE: f64 = 1e4;

/// Largest |θ̇| (rad/s) of a trajectory sample, given or derived: ten times
/// a 100 000 rpm spindle.
pub const MAX_SPEED: f64 = 1e6;

/// Largest |θ̈| (rad/s²) of a trajectory sample, given or derived.
pub const MAX_ACCELERATION: f64 = 1e12;

/// Largest |τ| (N·m) of a trajectory sample, given or computed.
pub const MAX_TORQUE: f64 = 1e15;
