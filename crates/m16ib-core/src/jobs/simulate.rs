//! Closed-loop simulation: the torques m16ib computes, applied to the arm,
//! must reproduce the planned motion. Starting from the plan's q(0), q̇(0),
//! the state x = (q, q̇) follows
//!
//! q̈ = FD(q, q̇, τ),   τ = τ_ff(t) + K_p (q_ref(t) − q) + K_d (q̇_ref(t) − q̇),
//!
//! with FD forward dynamics as M(θ)⁻¹ (τ − h(θ, θ̇)) by the LTDL
//! factorisation ([`crate::dynamics::fd_cholesky`]; it equals the articulated-body
//! algorithm of [`crate::dynamics::aba`] to rounding and is the faster of the two for six
//! joints) and K_p, K_d diagonal ([`Gains`]; zero for an open-loop run),
//! integrated by the classic fourth-order Runge–Kutta method with `substeps`
//! fixed steps per sample interval.
//!
//! Between two samples t_k, t_{k+1} = t_k + h of the plan:
//! - τ_ff is interpolated linearly between τ_k and τ_{k+1} (error at most
//!   h²/8 · max|τ̈|, second order in h);
//! - q_ref and q̇_ref come from the cubic Hermite interpolant of
//!   (q_k, q̇_k, q_{k+1}, q̇_{k+1}) and its derivative (errors O(h⁴) and O(h³)).
//!
//! Each interval is integrated on its own smooth inputs, so RK4 keeps its
//! fourth order in the step h/substeps. The result holds, at every sample
//! time, the simulated q, q̇, q̈ (the FD there), the applied τ, and the
//! tracking error e = q_ref − q.

use nalgebra::Vector6;

use crate::io::csv::{table, TIME_TOLERANCE};
use crate::math::consts::{JOB_BYTES_PER_SAMPLE, MAX_JOB_BYTES, NJ};
use crate::math::error::{Error, Result};
use crate::model::drives::Drives;
use crate::model::robot::Robot;
use crate::timing::trajectory::Trajectory;

/// The default closed-loop bandwidth of each joint (Hz) of [`Gains::critically_damped`].
pub const DEFAULT_BANDWIDTH_HZ: f64 = 10.0;

/// The default number of RK4 steps per sample interval.
pub const DEFAULT_SUBSTEPS: usize = 10;

/// Most RK4 steps one simulation may take (samples × substeps).
pub const MAX_STEPS: usize = 100_000_000;

/// Diagonal PD gains, joint side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// K_p (N·m/rad), joints 1…6.
    pub kp: [f64; NJ],
    /// K_d (N·m·s/rad), joints 1…6.
    pub kd: [f64; NJ],
}

impl Gains {
    /// No feedback: the feed-forward torques alone (open loop).
    pub fn zero() -> Gains {
        Gains { kp: [0.0; NJ], kd: [0.0; NJ] }
    }

    /// Each joint critically damped at the natural frequency ω_n = 2π·`bandwidth_hz`
    /// as if it moved alone: K_p,i = m_i ω_n², K_d,i = 2 m_i ω_n with m_i = M_ii(q),
    /// the joint's own inertia at `q` (payload included). A stiff but realistic
    /// servo: industrial position loops close at 5–20 Hz.
    pub fn critically_damped(robot: &Robot, q: &Vector6<f64>, bandwidth_hz: f64) -> Gains {
        let m = robot.mass_matrix(q);
        let w = std::f64::consts::TAU * bandwidth_hz;
        Gains { kp: std::array::from_fn(|i| m[(i, i)] * w * w), kd: std::array::from_fn(|i| 2.0 * m[(i, i)] * w) }
    }

    /// Checks that every gain is finite and ≥ 0; the error names `kp` or `kd` and the joint.
    pub fn validate(&self) -> Result<()> {
        for (name, g) in [("kp", &self.kp), ("kd", &self.kd)] {
            if let Some(i) = g.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(Error::invalid(name, format!("joint {}: {}", i + 1, g[i]), "must be finite and ≥ 0"));
            }
        }
        Ok(())
    }
}

/// What [`simulate`] needs besides the robot and the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimOptions {
    /// The PD gains.
    pub gains: Gains,
    /// RK4 steps per sample interval (≥ 1).
    pub substeps: usize,
}

/// A simulated run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Simulation {
    /// At each sample time of the plan: q, q̇ and q̈ simulated, τ applied.
    pub traj: Trajectory,
    /// e = q_ref − q at each sample (rad).
    pub err: Vec<Vector6<f64>>,
}

impl Simulation {
    /// Per joint the largest |e| and the time it occurs (rad, s).
    pub fn peak_errors(&self) -> [(f64, f64); NJ] {
        std::array::from_fn(|i| {
            self.err.iter().zip(&self.traj.t).fold(
                (0.0, 0.0),
                |best, (e, &t)| {
                    if e[i].abs() > best.0 {
                        (e[i].abs(), t)
                    } else {
                        best
                    }
                },
            )
        })
    }
}

/// The plan's reference inside interval k at τ_s = (t − t_k)/h ∈ [0, 1].
struct Interval<'a> {
    plan: &'a Trajectory,
    k: usize,
    h: f64,
}

impl Interval<'_> {
    /// (q_ref, q̇_ref, τ_ff) at fraction `s` of the interval.
    #[inline]
    fn at(&self, s: f64) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
        let p = self.plan;
        let (k, h) = (self.k, self.h);
        let (q0, q1, v0, v1) = (&p.q[k], &p.q[k + 1], &p.qd[k], &p.qd[k + 1]);
        // Cubic Hermite basis and its derivative (per unit s).
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) = (2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2);
        let (d00, d10, d01, d11) =
            (6.0 * s2 - 6.0 * s, 3.0 * s2 - 4.0 * s + 1.0, -6.0 * s2 + 6.0 * s, 3.0 * s2 - 2.0 * s);
        let q = q0 * h00 + v0 * (h * h10) + q1 * h01 + v1 * (h * h11);
        let qd = (q0 * d00 + q1 * d01) / h + v0 * d10 + v1 * d11;
        let tau = p.tau[k] * (1.0 - s) + p.tau[k + 1] * s;
        (q, qd, tau)
    }
}

/// Checks that `plan` can drive a simulation: ≥ 2 samples, uniformly spaced
/// in time (as the CSV reader checks), with finite q, q̇ and τ at every one.
fn check_plan(plan: &Trajectory) -> Result<()> {
    let n = plan.q.len();
    if n < 2 || plan.t.len() != n {
        return Err(Error::invalid("trajectory", format!("{n} samples"), "a simulation needs at least 2 samples"));
    }
    if plan.qd.len() != n || plan.tau.len() != n {
        return Err(Error::invalid(
            "trajectory",
            format!("{n} samples, {} with qd, {} with tau", plan.qd.len(), plan.tau.len()),
            "a simulation needs q, qd and tau at every sample (the CSV `m16ib lift` or `m16ib dynamics` writes)",
        ));
    }
    if !(plan.dt.is_finite() && plan.dt > 0.0) {
        return Err(Error::invalid("dt", plan.dt, "must be a finite sample period > 0 s"));
    }
    for k in 0..n {
        let on_grid = (plan.t[k] - (plan.t[0] + k as f64 * plan.dt)).abs() <= TIME_TOLERANCE * plan.dt;
        if !on_grid || !plan.t[k].is_finite() {
            return Err(Error::invalid(
                "trajectory",
                format!("t = {} s at sample {k}", plan.t[k]),
                format!("samples must be uniform in time (t_k = t_0 + k·{} s)", plan.dt),
            ));
        }
    }
    if let Some(o) = plan.first_out_of_bounds() {
        return Err(Error::invalid("trajectory", format!("sample {}", o.sample), o.to_string()));
    }
    Ok(())
}

/// Simulates `robot` following `plan` (t, q, q̇ and τ at every sample; see the
/// module doc). Fails, naming the input, for a plan it cannot use, negative
/// or non-finite gains, zero substeps, or a state that stops being finite
/// (the run diverged: lower the gains or raise the substeps).
///
/// ```
/// use m16ib_core::{jobs::lift::{lift, LiftSpec}, jobs::simulate::{simulate, Gains, SimOptions}, Robot};
/// let robot = Robot::m16ib(2.0);
/// let plan = lift(&robot, &LiftSpec::default()).unwrap();
/// let gains = Gains::critically_damped(&robot, &plan.q[0], 10.0);
/// let sim = simulate(&robot, &plan, &SimOptions { gains, substeps: 10 }).unwrap();
/// assert!(sim.peak_errors().iter().all(|&(e, _)| e < 1e-5));
/// ```
pub fn simulate(robot: &Robot, plan: &Trajectory, opts: &SimOptions) -> Result<Simulation> {
    robot.check_dynamics()?;
    opts.gains.validate()?;
    if opts.substeps == 0 {
        return Err(Error::invalid("substeps", 0, "must be at least 1"));
    }
    check_plan(plan)?;
    let n = plan.len();
    if n as u64 * JOB_BYTES_PER_SAMPLE > MAX_JOB_BYTES {
        return Err(Error::invalid(
            "trajectory",
            format!("{n} samples"),
            format!("more than the {} samples a job may hold", MAX_JOB_BYTES / JOB_BYTES_PER_SAMPLE),
        ));
    }
    if (n - 1).saturating_mul(opts.substeps) > MAX_STEPS {
        return Err(Error::invalid(
            "substeps",
            opts.substeps,
            format!("gives {} RK4 steps for {n} samples; at most {MAX_STEPS} are allowed", (n - 1) * opts.substeps),
        ));
    }
    let (kp, kd) = (Vector6::from(opts.gains.kp), Vector6::from(opts.gains.kd));
    let h = plan.dt;
    let step = 1.0 / opts.substeps as f64; // in units of the interval
    let dt = h * step;

    // q̈ of the closed loop given the reference (q_ref, q̇_ref, τ_ff) at that time.
    type Reference = (Vector6<f64>, Vector6<f64>, Vector6<f64>);
    let accel = |r: &Reference, q: &Vector6<f64>, qd: &Vector6<f64>| -> (Vector6<f64>, Vector6<f64>) {
        let (q_ref, qd_ref, tau_ff) = r;
        let tau = tau_ff + kp.component_mul(&(q_ref - q)) + kd.component_mul(&(qd_ref - qd));
        (robot.forward_dynamics_cholesky(q, qd, &tau), tau)
    };

    let mut sim = Simulation::default();
    sim.traj.dt = h;
    let (mut q, mut qd) = (plan.q[0], plan.qd[0]);
    for k in 0..n {
        // The sample: state, applied torque and q̈ at t_k (from the interval that starts here,
        // or, at the last sample, the one that ends here).
        let (iv, s) = if k + 1 < n { (Interval { plan, k, h }, 0.0) } else { (Interval { plan, k: k - 1, h }, 1.0) };
        let mut r0 = iv.at(s);
        let (qdd, tau) = accel(&r0, &q, &qd);
        if !(qdd.iter().chain(q.iter()).chain(qd.iter()).all(|x| x.is_finite())) {
            return Err(Error::invalid(
                "substeps",
                opts.substeps,
                format!(
                    "the state stops being finite at t = {} s (the run diverged): lower the gains (kp, kd) or raise the substeps",
                    plan.t[k]
                ),
            ));
        }
        sim.err.push(plan.q[k] - q);
        sim.traj.t.push(plan.t[k]);
        sim.traj.q.push(q);
        sim.traj.qd.push(qd);
        sim.traj.qdd.push(qdd);
        sim.traj.tau.push(tau);
        if k + 1 == n {
            break;
        }
        // RK4 over the interval, `substeps` steps of dt = h/substeps; the reference at
        // each step's start, middle and end interpolated once (the end is the next start).
        for j in 0..opts.substeps {
            let s0 = j as f64 * step;
            let (r_mid, r1) = (iv.at(s0 + 0.5 * step), iv.at((j + 1) as f64 * step));
            // The first step starts from the sample's own state and reference: its q̈ is known.
            let a1 = if j == 0 { qdd } else { accel(&r0, &q, &qd).0 };
            let (q2, v2) = (q + qd * (0.5 * dt), qd + a1 * (0.5 * dt));
            let (a2, _) = accel(&r_mid, &q2, &v2);
            let (q3, v3) = (q + v2 * (0.5 * dt), qd + a2 * (0.5 * dt));
            let (a3, _) = accel(&r_mid, &q3, &v3);
            let (q4, v4) = (q + v3 * dt, qd + a3 * dt);
            let (a4, _) = accel(&r1, &q4, &v4);
            q += (qd + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0);
            qd += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
            r0 = r1;
        }
    }
    sim.traj.check_bounds("the simulation", || {
        format!("the run diverged with {} substeps: lower the gains (kp, kd) or raise the substeps", opts.substeps)
    })?;
    Ok(sim)
}

/// The arm behind `drives` and the plan it is to follow: `robot` with each
/// rotor's inertia N²·J_m ([`Robot::with_armature`]), and `plan` with the
/// torque that inertia takes added to its link-side τ (the recursion's, as
/// `lift.csv` holds it): τ_k + N²·J_m·θ̈_k. Friction and the gearbox's losses
/// are the motor's to overcome ([`crate::dynamics::motor`]) and do not act on the
/// joint; the plan needs its θ̈ column.
pub fn geared(robot: &Robot, plan: &Trajectory, drives: &Drives) -> Result<(Robot, Trajectory)> {
    drives.validate()?;
    if plan.qdd.len() != plan.len() || plan.tau.len() != plan.len() {
        return Err(Error::invalid(
            "drives",
            "the plan",
            "a simulation with drives needs the plan's qdd and tau columns (the CSV `m16ib lift` writes)",
        ));
    }
    let armature = drives.armature();
    let geared = robot.with_armature(armature)?;
    let a = Vector6::from(armature);
    let mut plan = plan.clone();
    for (tau, qdd) in plan.tau.iter_mut().zip(&plan.qdd) {
        *tau += a.component_mul(qdd);
    }
    Ok((geared, plan))
}

/// The CSV of a simulation: `t,q1..q6,qd1..qd6,tau1..tau6,err1..err6` (SI
/// units, shortest round-trip decimals, [`crate::io::csv::table`]).
pub fn to_csv_string(sim: &Simulation) -> String {
    let tr = &sim.traj;
    table(&["q", "qd", "tau", "err"], &tr.t, &[&tr.q, &tr.qd, &tr.tau, &sim.err])
}
