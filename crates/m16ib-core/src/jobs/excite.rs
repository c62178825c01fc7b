//! The motion to run on the robot for payload identification: per joint a finite
//! Fourier series whose coefficients minimise the condition number of the stacked
//! payload regressor (Swevers, Ganseman, Tükel, de Schutter and Van Brussel,
//! "Optimal robot excitation and identification", IEEE T-RA 13(5), 1997, eq. 10).
//!
//! Joint i, with ω_f = 2π/T_f the fundamental and N harmonics:
//!
//! ```text
//! θ_i(t) = θ_i,0 + Σ_{l=1..N} [ a_il/(ω_f·l)·sin(ω_f·l·t) − b_il/(ω_f·l)·cos(ω_f·l·t) ]
//! θ̇_i(t) = Σ_l [ a_il·cos(ω_f·l·t) + b_il·sin(ω_f·l·t) ]
//! θ̈_i(t) = Σ_l ω_f·l·[ −a_il·sin(ω_f·l·t) + b_il·cos(ω_f·l·t) ]
//! ```
//!
//! The motion starts and ends at rest at `q0` (θ(0) = θ(T_f) = q0, θ̇ = θ̈ = 0 there):
//! θ_i,0 = q0_i + Σ_l b_il/(ω_f·l), Σ_l a_il = 0 and Σ_l l·b_il = 0, so a_i1 and b_i1
//! follow from the other 2(N − 1) coefficients of the joint, which are free.
//!
//! Any choice of the free coefficients gives a direction δ(t) = θ(t) − q0; the motion
//! is q0 + s·δ(t) with the largest s that keeps every sample within the joint ranges,
//! speeds and accelerations of the limits, less a margin of [`MARGIN`]. The objective is
//! the condition number √(λ_max/λ_min) of ΣYₖᵀYₖ over the samples, Yₖ the payload
//! regressor ([`crate::dynamics::regressor`]): the figure `identify` reports of a log.
//! It is minimised by a (1+1) evolution strategy with the one-fifth success rule
//! (Rechenberg), seeded and deterministic, from the first of [`RANDOM_DRAWS`] random
//! coefficient sets, all of which are reported as the naive motion's figures: the same
//! Fourier basis, random coefficients, scaled to the same limits.

use nalgebra::{SMatrix, Vector6};

use crate::dynamics::regressor::NP;
use crate::jobs::limits::{Limits, Quantity};
use crate::math::consts::{MAX_POINTS, NJ};
use crate::math::error::{Error, Number, Result};
use crate::model::robot::Robot;
use crate::timing::trajectory::Trajectory;

/// The share of the limits kept free: the motion reaches 99 % of the binding one.
pub const MARGIN: f64 = 0.01;

/// The largest condition number of an excitation (identify refuses a log whose normal matrix
/// has a null direction below 1e-12 of its largest eigenvalue: a condition number of 1e6).
pub const MAX_CONDITION: f64 = 1e6;

/// Random coefficient sets drawn for the naive motion's figures (the optimiser starts from the first).
pub const RANDOM_DRAWS: usize = 31;

/// Most sample intervals over which a random coefficient set's condition number is taken (a longer
/// motion's figures come from this many evenly spaced intervals of its period).
pub const RANDOM_SAMPLES: usize = 4096;

/// Samples per period on which the optimiser evaluates the condition number and the limits.
const OPTIMISER_SAMPLES: usize = 128;

/// What to excite, and how.
#[derive(Clone, Debug, PartialEq)]
pub struct ExciteSpec {
    /// T_f, the period (s).
    pub period: f64,
    /// N, the harmonics per joint (2 … 20: one harmonic cannot start and end at rest).
    pub harmonics: usize,
    /// The rest pose the motion starts and ends at (rad).
    pub q0: Vector6<f64>,
    /// Which joints move (the others stay at q0).
    pub joints: [bool; NJ],
    /// Sample period of the output (s): T_f is divided into a whole number of steps of at most dt.
    pub dt: f64,
    /// Seed of the random coefficients and of the optimiser.
    pub seed: u64,
    /// Evaluations of the condition number the optimiser may spend.
    pub evaluations: usize,
}

impl Default for ExciteSpec {
    /// 10 s, 5 harmonics, the wrist (joints 4–6) about the zero pose, at 100 Hz, seed 1.
    fn default() -> Self {
        ExciteSpec {
            period: 10.0,
            harmonics: 5,
            q0: Vector6::zeros(),
            joints: [false, false, false, true, true, true],
            dt: 0.01,
            seed: 1,
            evaluations: 1500,
        }
    }
}

/// The excitation, its coefficients and its figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// t, dt, θ, θ̇, θ̈ over one period, both ends included (no torques).
    pub traj: Trajectory,
    /// a_il (rad/s), harmonic l = 1 … N at index l − 1, per joint.
    pub a: Vec<Vector6<f64>>,
    /// b_il (rad/s).
    pub b: Vec<Vector6<f64>>,
    /// θ_i,0 (rad).
    pub offset: Vector6<f64>,
    /// The condition number of the stacked payload regressor over the output samples.
    pub condition_number: f64,
    /// The same of each random coefficient set scaled to the same limits, ascending (over the
    /// output samples, or [`RANDOM_SAMPLES`] evenly spaced intervals of a longer motion).
    pub random_condition_numbers: Vec<f64>,
    /// The limit the motion's scale reached: joint (0-based) and quantity.
    pub binding: (usize, Quantity),
    /// Condition-number evaluations the optimiser spent.
    pub evaluations: usize,
}

impl Excitation {
    /// The median of [`Excitation::random_condition_numbers`].
    pub fn random_median(&self) -> f64 {
        let r = &self.random_condition_numbers;
        if r.is_empty() {
            f64::NAN
        } else {
            r[r.len() / 2]
        }
    }
}

/// A small deterministic generator (SplitMix64, Steele, Lea and Flood 2014): uniform and
/// normal draws for the coefficients and the optimiser's steps.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let u = 1.0 - self.uniform();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * self.uniform()).cos()
    }
}

/// The Fourier basis on a grid of sample times: sin(ω_f·l·t_k) and cos(ω_f·l·t_k).
struct Basis {
    omega: f64,
    harmonics: usize,
    sin: Vec<f64>,
    cos: Vec<f64>,
    t: Vec<f64>,
}

impl Basis {
    fn new(period: f64, harmonics: usize, steps: usize) -> Basis {
        let omega = std::f64::consts::TAU / period;
        let t: Vec<f64> = (0..=steps).map(|k| period * k as f64 / steps as f64).collect();
        let (mut sin, mut cos) = (Vec::new(), Vec::new());
        for &tk in &t {
            for l in 1..=harmonics {
                let (s, c) = (omega * l as f64 * tk).sin_cos();
                sin.push(s);
                cos.push(c);
            }
        }
        Basis { omega, harmonics, sin, cos, t }
    }

    /// δ, δ̇, δ̈ of joint coefficients `a`, `b` (N each) at sample k.
    fn at(&self, a: &[f64], b: &[f64], k: usize) -> (f64, f64, f64) {
        let (mut d, mut dd, mut ddd) = (0.0, 0.0, 0.0);
        for l in 0..self.harmonics {
            let (s, c) = (self.sin[k * self.harmonics + l], self.cos[k * self.harmonics + l]);
            let wl = self.omega * (l + 1) as f64;
            d += (a[l] * s - b[l] * (c - 1.0)) / wl;
            dd += a[l] * c + b[l] * s;
            ddd += wl * (b[l] * c - a[l] * s);
        }
        (d, dd, ddd)
    }
}

/// The full coefficients (a, b per joint, N each) of the free ones: per moving joint
/// a_i2…a_iN, b_i2…b_iN, with a_i1 = −Σ a_il and b_i1 = −Σ l·b_il.
fn coefficients(free: &[f64], joints: &[bool; NJ], n: usize) -> [[Vec<f64>; 2]; NJ] {
    let mut out: [[Vec<f64>; 2]; NJ] = std::array::from_fn(|_| [vec![0.0; n], vec![0.0; n]]);
    let mut x = free.iter();
    for (i, _) in joints.iter().enumerate().filter(|(_, m)| **m) {
        for (w, ab) in out[i].iter_mut().enumerate() {
            for v in &mut ab[1..] {
                *v = *x.next().unwrap_or(&0.0);
            }
            ab[0] = -(1..n).map(|l| if w == 0 { ab[l] } else { (l + 1) as f64 * ab[l] }).sum::<f64>();
        }
    }
    out
}

/// The largest scale s of direction `c` on `basis` within the limits (with the margin),
/// and which limit sets it; `None` for a direction that does not move.
fn scale(
    basis: &Basis,
    c: &[[Vec<f64>; 2]; NJ],
    q0: &Vector6<f64>,
    limits: &Limits,
    joints: &[bool; NJ],
) -> Option<(f64, (usize, Quantity))> {
    let mut best: Option<(f64, (usize, Quantity))> = None;
    let mut bound = |s: f64, which: (usize, Quantity)| {
        if s.is_finite() && best.is_none_or(|(b, _)| s < b) {
            best = Some((s, which));
        }
    };
    for i in (0..NJ).filter(|&i| joints[i]) {
        for k in 0..basis.t.len() {
            let (d, dd, ddd) = basis.at(&c[i][0], &c[i][1], k);
            if d > 0.0 {
                if let Some(hi) = limits.q_max[i] {
                    bound((hi - q0[i]) / d, (i, Quantity::Angle));
                }
            } else if d < 0.0 {
                if let Some(lo) = limits.q_min[i] {
                    bound((lo - q0[i]) / d, (i, Quantity::Angle));
                }
            }
            if let Some(v) = limits.qd_max[i] {
                bound(v / dd.abs(), (i, Quantity::Speed));
            }
            if let Some(v) = limits.qdd_max[i] {
                bound(v / ddd.abs(), (i, Quantity::Acceleration));
            }
        }
    }
    best.map(|(s, w)| (s * (1.0 - MARGIN), w))
}

/// θ, θ̇, θ̈ at sample k of coefficients `c` scaled by `s` about `q0`.
fn state(basis: &Basis, c: &[[Vec<f64>; 2]; NJ], s: f64, q0: &Vector6<f64>, k: usize) -> [Vector6<f64>; 3] {
    let mut x = [*q0, Vector6::zeros(), Vector6::zeros()];
    for i in 0..NJ {
        let (d, dd, ddd) = basis.at(&c[i][0], &c[i][1], k);
        x[0][i] += s * d;
        x[1][i] = s * dd;
        x[2][i] = s * ddd;
    }
    x
}

/// √(λ_max/λ_min) of ΣYₖᵀYₖ, Yₖ the payload regressor at the samples of `basis`
/// (∞ when the matrix is singular or a value is not finite).
fn condition(robot: &Robot, basis: &Basis, c: &[[Vec<f64>; 2]; NJ], s: f64, q0: &Vector6<f64>) -> f64 {
    let mut normal = SMatrix::<f64, NP, NP>::zeros();
    for k in 0..basis.t.len() {
        let [q, qd, qdd] = state(basis, c, s, q0, k);
        let y = robot.payload_regressor(&q, &qd, &qdd);
        normal += y.transpose() * y;
    }
    condition_of(&normal)
}

/// √(λ_max/λ_min) of a symmetric positive semi-definite matrix (∞ when singular).
pub fn condition_of(normal: &SMatrix<f64, NP, NP>) -> f64 {
    let e = normal.symmetric_eigenvalues();
    let (max, min) = (e.max(), e.min());
    if max.is_finite() && min > 0.0 {
        (max / min).sqrt()
    } else {
        f64::INFINITY
    }
}

/// The condition number of direction `free`, scaled to the limits on `basis`.
fn objective(robot: &Robot, basis: &Basis, spec: &ExciteSpec, limits: &Limits, free: &[f64]) -> f64 {
    let c = coefficients(free, &spec.joints, spec.harmonics);
    match scale(basis, &c, &spec.q0, limits, &spec.joints) {
        Some((s, _)) => condition(robot, basis, &c, s, &spec.q0),
        None => f64::INFINITY,
    }
}

fn check(spec: &ExciteSpec, limits: &Limits) -> Result<usize> {
    if !(spec.period.is_finite() && spec.period > 0.0 && spec.period <= 3600.0) {
        return Err(Error::invalid("period", Number(spec.period), "must be a period in (0, 3600] s"));
    }
    if !(2..=20).contains(&spec.harmonics) {
        return Err(Error::invalid(
            "harmonics",
            spec.harmonics,
            "must be 2 … 20 (one harmonic cannot start and end at rest)",
        ));
    }
    if !(spec.dt.is_finite() && spec.dt > 0.0 && spec.dt <= spec.period / (8 * spec.harmonics) as f64) {
        return Err(Error::invalid(
            "dt",
            Number(spec.dt),
            format!(
                "must be in (0, {}] s: at least 8 samples per period of the highest harmonic",
                Number(spec.period / (8 * spec.harmonics) as f64)
            ),
        ));
    }
    let steps = (spec.period / spec.dt * (1.0 - 1e-12)).ceil() as usize;
    if steps >= MAX_POINTS {
        return Err(Error::invalid("dt", Number(spec.dt), format!("gives more than {MAX_POINTS} samples")));
    }
    if !spec.joints.iter().any(|&m| m) {
        return Err(Error::invalid("joints", "none", "at least one joint must move"));
    }
    for i in 0..NJ {
        let (lo, hi) = (limits.q_min[i].unwrap_or(f64::NEG_INFINITY), limits.q_max[i].unwrap_or(f64::INFINITY));
        let q = spec.q0[i];
        if !(q.is_finite() && lo < q && q < hi) {
            return Err(Error::invalid(
                "q0",
                format!("joint {} = {}°", i + 1, Number(q.to_degrees())),
                format!(
                    "must lie strictly within the joint's range [{}°, {}°]",
                    Number(lo.to_degrees()),
                    Number(hi.to_degrees())
                ),
            ));
        }
        if spec.joints[i] && limits.qd_max[i].is_none() && (limits.q_min[i].is_none() || limits.q_max[i].is_none()) {
            return Err(Error::invalid(
                "limits",
                format!("joint {}", i + 1),
                "has neither a speed limit nor a range to bound the excitation",
            ));
        }
    }
    Ok(steps)
}

/// The excitation of `spec` for `robot` within `limits` (see the module doc).
pub fn excite(robot: &Robot, spec: &ExciteSpec, limits: &Limits) -> Result<Excitation> {
    let steps = check(spec, limits)?;
    let moving = spec.joints.iter().filter(|&&m| m).count();
    let dim = 2 * (spec.harmonics - 1) * moving;
    let coarse = Basis::new(spec.period, spec.harmonics, OPTIMISER_SAMPLES);
    let fine = Basis::new(spec.period, spec.harmonics, steps);
    let mut rng = SplitMix(spec.seed);

    // The random coefficient sets, uniform in [−1, 1], and their figures on the output samples
    // (on at most RANDOM_SAMPLES of them, evenly spaced, for a long motion).
    let draws: Vec<Vec<f64>> =
        (0..RANDOM_DRAWS).map(|_| (0..dim).map(|_| 2.0 * rng.uniform() - 1.0).collect()).collect();
    let sparse;
    let figures = if steps <= RANDOM_SAMPLES {
        &fine
    } else {
        sparse = Basis::new(spec.period, spec.harmonics, RANDOM_SAMPLES);
        &sparse
    };
    let mut random_condition_numbers: Vec<f64> =
        draws.iter().map(|x| objective(robot, figures, spec, limits, x)).collect();
    random_condition_numbers.sort_by(f64::total_cmp);

    // (1+1)-ES from the first draw, step σ relative to the coefficients' largest magnitude.
    let mut x = draws[0].clone();
    let mut fx = objective(robot, &coarse, spec, limits, &x).ln();
    let mut sigma = 0.3;
    let mut evaluations = 1;
    while evaluations < spec.evaluations {
        let norm = x.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
        let y: Vec<f64> = x.iter().map(|v| v / norm + sigma * rng.normal()).collect();
        let fy = objective(robot, &coarse, spec, limits, &y).ln();
        evaluations += 1;
        if fy < fx {
            (x, fx) = (y, fy);
            sigma *= (0.8_f64 / (dim as f64).sqrt()).exp();
        } else {
            sigma *= (-0.2_f64 / (dim as f64).sqrt()).exp();
        }
        if sigma < 1e-4 {
            sigma = 0.3;
        }
    }

    let c = coefficients(&x, &spec.joints, spec.harmonics);
    let (s, binding) = scale(&fine, &c, &spec.q0, limits, &spec.joints)
        .ok_or_else(|| Error::invalid("excitation", "the optimised motion", "does not move"))?;
    let condition_number = condition(robot, &fine, &c, s, &spec.q0);
    if condition_number.is_nan() || condition_number >= MAX_CONDITION {
        let moving: Vec<String> = (0..NJ).filter(|&i| spec.joints[i]).map(|i| (i + 1).to_string()).collect();
        return Err(Error::invalid(
            "joints",
            moving.join(","),
            format!(
                "cannot identify the payload within these limits: the best motion's regressor has a condition \
                 number of {condition_number:.3e} (identify refuses logs above {MAX_CONDITION:e}); move more joints, \
                 or widen the limit that binds (joint {} {})",
                binding.0 + 1,
                binding.1.name()
            ),
        ));
    }
    let mut traj = Trajectory { dt: spec.period / steps as f64, t: fine.t.clone(), ..Default::default() };
    for k in 0..fine.t.len() {
        let [q, qd, qdd] = state(&fine, &c, s, &spec.q0, k);
        traj.q.push(q);
        traj.qd.push(qd);
        traj.qdd.push(qdd);
    }
    let a = (0..spec.harmonics).map(|l| Vector6::from_fn(|i, _| s * c[i][0][l])).collect();
    let b: Vec<Vector6<f64>> = (0..spec.harmonics).map(|l| Vector6::from_fn(|i, _| s * c[i][1][l])).collect();
    let offset =
        spec.q0 + b.iter().enumerate().fold(Vector6::zeros(), |acc, (l, bl)| acc + bl / (fine.omega * (l + 1) as f64));
    Ok(Excitation { traj, a, b, offset, condition_number, random_condition_numbers, binding, evaluations })
}

/// `excite.fourier.json`: the series (so that a controller program can regenerate it), its
/// condition number and the random coefficients'.
pub fn to_json_string(e: &Excitation, spec: &ExciteSpec) -> Result<String> {
    let per_joint =
        |v: &[Vector6<f64>]| -> Vec<Vec<f64>> { (0..6).map(|i| v.iter().map(|x| x[i]).collect()).collect() };
    let doc = serde_json::json!({
        "format": "m16ib-excitation",
        "version": 1,
        "series": "q_i(t) = offset_i + sum_l a_il/(w l) sin(w l t) - b_il/(w l) cos(w l t), w = 2 pi / period_s",
        "period_s": spec.period,
        "harmonics": spec.harmonics,
        "joints": (0..6).filter(|&i| spec.joints[i]).map(|i| i + 1).collect::<Vec<_>>(),
        "q0_rad": spec.q0.as_slice(),
        "offset_rad": e.offset.as_slice(),
        "a_rad_s": per_joint(&e.a),
        "b_rad_s": per_joint(&e.b),
        "seed": spec.seed,
        "condition_number": e.condition_number,
        "random_condition_numbers": e.random_condition_numbers,
        "random_condition_number_median": e.random_median(),
        "binding": { "joint": e.binding.0 + 1, "quantity": e.binding.1.name() },
        "margin": MARGIN,
        "evaluations": e.evaluations,
    });
    if !e.condition_number.is_finite() {
        return Err(Error::invalid(
            "excitation",
            "the optimised motion",
            "does not identify the payload (singular regressor)",
        ));
    }
    let mut text = serde_json::to_string_pretty(&doc)
        .map_err(|err| Error::invalid("excitation", "JSON", format!("could not be encoded: {err}")))?;
    text.push('\n');
    Ok(text)
}
