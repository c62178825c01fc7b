//! Closed-form inverse kinematics of an arm with an ortho-parallel basis and
//! a spherical wrist (Brandstötter, Angerer and Hofbaur 2014): every solution
//! of a pose at once, up to 8, each named by its FANUC configuration
//! ([`crate::kinematics::configuration`]). The geometry comes from the model
//! ([`crate::model::opw`]); the steps below work in the model's own joint convention.
//!
//! 1. Wrist centre: C = p_7 + Q_7 c_7.
//! 2. θ_1 (front and back): turned back by θ_1, C must have the lateral offset b
//!    along u_2, so with (c_u, c_n) its coordinates along u_2 and n = u_1 × u_2
//!    and ρ² = c_u² + c_n², its forward coordinate is f = ±√(ρ² − b²) and
//!    [cos θ_1, sin θ_1] = [b c_u + f c_n, b c_n − f c_u] / ρ².
//! 3. θ_3 (elbow up and down): in the plane of the arm, with d = |C − o_2|,
//!    v = C_0 − o_3 (length k) and w = o_2 − o_3 (length c_2), the law of cosines
//!    cos γ = (k² + c_2² − d²) / (2 k c_2) gives the turned v as (k / c_2) R(±γ) w;
//!    θ_3 = σ_3 ∠(v, R(θ_3) v) = σ_3 (∠(v, w) ± γ).
//! 4. θ_2: the angle that turns o_3 + R(θ_3) v − o_2 onto C − o_2.
//! 5. Wrist: W = (R_1 R_2 R_3)ᵀ Q_7 Q_7(0)ᵀ = R(u_4, θ_4) R(u_5, θ_5) R(u_6, θ_6).
//!    With w_6 = W u_6, u_4·w_6 = cos(θ_5 − φ), so θ_5 = φ ± δ with
//!    δ = atan2(|u_4 × w_6|, u_4·w_6); θ_4 turns R(u_5, θ_5) u_6 onto w_6 about u_4
//!    (their parts normal to u_4, so that nothing cancels near J5 = 0);
//!    θ_6 turns u_5 onto R(u_5, −θ_5) R(u_4, −θ_4) W u_5 about u_6. The other
//!    wrist is (θ_4 + π, 2φ − θ_5, θ_6 + π).
//!
//! Every angle is wrapped to (−π, π], then shifted by whole turns where that
//! brings it inside its joint range.
//!
//! Singular poses give solutions, never NaN (each within [`SINGULARITY_TOLERANCE`]):
//! - wrist (axes 4 and 6 in line, J5 = 0): only θ_4 + θ_6 (or their
//!   difference) is determined; θ_4 is kept at the reference's (0 without
//!   one) and θ_6 completes the orientation; one wrist solution, not two.
//! - shoulder (the wrist centre on the J1 axis, b = 0): θ_1 is free and is
//!   taken from the reference (0 without one); one θ_1, not two.
//! - elbow (arm stretched or folded): one elbow solution, not two.
//!
//! A wrist centre out of reach gives [`Error::OutOfReach`] with the distance.

use nalgebra::{Vector3, Vector6};
use std::f64::consts::{PI, TAU};

use crate::kinematics::configuration::{turn, wrap, Configuration};
use crate::math::consts::NJ;
use crate::math::error::{Error, Result};
use crate::math::pose::{check_pose, Pose};
use crate::math::trig::atan2_n;
use crate::model::opw::{OpwGeometry, Planar};
use crate::model::robot::Robot;

/// Where a solution counts as singular and its free angles are chosen (m for
/// distances, else the sine of an angle).
pub const SINGULARITY_TOLERANCE: f64 = 1e-12;

/// How far (m) a wrist centre may lie beyond a reach limit and still count as on it.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// A singularity a solution lies at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Singularity {
    /// Axes 4 and 6 in line (J5 = 0 or 180°): θ_4 ± θ_6 alone is determined.
    Wrist,
    /// The wrist centre on the J1 axis: θ_1 is free.
    Shoulder,
    /// The arm stretched or folded (J2, J3 and the wrist centre in line).
    Elbow,
}

impl Singularity {
    /// "wrist", "shoulder" or "elbow".
    pub fn as_str(&self) -> &'static str {
        match self {
            Singularity::Wrist => "wrist",
            Singularity::Shoulder => "shoulder",
            Singularity::Elbow => "elbow",
        }
    }
}

/// One solution of [`ik_all`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedSolution {
    /// θ (rad), in the robot's joint convention.
    pub q: Vector6<f64>,
    /// FANUC's configuration.
    pub configuration: Configuration,
    /// The first joint (1 … 6) outside its range, `None` when all are inside.
    pub out_of_range: Option<usize>,
    /// The singularity the solution lies at, if any.
    pub singular: Option<Singularity>,
}

impl ClosedSolution {
    /// True when every joint lies inside its range.
    pub fn within_limits(&self) -> bool {
        self.out_of_range.is_none()
    }
}

/// Every solution of `target` (F_7 in the base frame), up to 8. Fails with
/// [`Error::NotOpw`] for an arm of another family, [`Error::OutOfReach`] when
/// the wrist centre cannot be reached and [`Error::InvalidParameter`] for a
/// pose that is not finite and proper.
///
/// ```
/// use m16ib_core::Robot;
/// use nalgebra::Vector6;
/// let robot = Robot::m16ib(0.0);
/// let q = Vector6::new(0.3, -0.5, 0.8, 1.2, -0.7, 2.0);
/// let target = robot.fk(&q);
/// let all = robot.ik_all(&target).unwrap();
/// assert!(all.len() <= 8 && all.iter().any(|s| (s.q - q).amax() < 1e-9));
/// for s in &all {
///     assert!((robot.fk(&s.q).to_homogeneous() - target.to_homogeneous()).amax() < 1e-10);
/// }
/// ```
pub fn ik_all(robot: &Robot, target: &Pose) -> Result<Vec<ClosedSolution>> {
    solve(robot, target, None)
}

/// [`ik_all`] with the free angles of singular poses taken from `q_ref` (θ_4 at a
/// wrist singularity, θ_1 at a shoulder singularity).
pub fn ik_all_from(robot: &Robot, target: &Pose, q_ref: &Vector6<f64>) -> Result<Vec<ClosedSolution>> {
    check_reference(q_ref)?;
    solve(robot, target, Some(q_ref))
}

/// The solution inside the joint limits nearest to `q_ref` in the joint metric
/// Σ (θ_i − θ_ref,i)² / (θ_max,i − θ_min,i)², every whole-turn variant of each
/// joint inside its range considered. Fails with
/// [`Error::NoSolutionWithinLimits`] when no solution lies inside the limits.
pub fn ik_nearest(robot: &Robot, target: &Pose, q_ref: &Vector6<f64>) -> Result<ClosedSolution> {
    let all = ik_all_from(robot, target, q_ref)?;
    let (lo, hi) = (robot.q_min(), robot.q_max());
    let mut best: Option<(f64, ClosedSolution)> = None;
    for s in all.iter().filter(|s| s.within_limits()) {
        let mut q = s.q;
        let mut cost = 0.0;
        for i in 0..NJ {
            // The turn of θ_i nearest θ_ref,i, then the nearest one inside the range.
            let x = q[i] + TAU * ((q_ref[i] - q[i]) / TAU).round();
            q[i] = shift_into(x, lo[i], hi[i]).unwrap_or(q[i]);
            cost += ((q[i] - q_ref[i]) / (hi[i] - lo[i])).powi(2);
        }
        if best.as_ref().is_none_or(|(c, _)| cost < *c) {
            let mut chosen = *s;
            chosen.q = q;
            chosen.configuration.turns = [turn(q[0]), turn(q[3]), turn(q[5])];
            best = Some((cost, chosen));
        }
    }
    best.map(|(_, s)| s).ok_or(Error::NoSolutionWithinLimits { solutions: all.len() })
}

/// x shifted by the whole turns that bring it into [lo, hi] (the fewest), or `None` when none does.
fn shift_into(x: f64, lo: f64, hi: f64) -> Option<f64> {
    let turns = if x < lo {
        ((lo - x) / TAU).ceil()
    } else if x > hi {
        -((x - hi) / TAU).ceil()
    } else {
        0.0
    };
    let shifted = x + TAU * turns;
    (lo..=hi).contains(&shifted).then_some(shifted)
}

/// Checks that a reference is finite.
fn check_reference(q_ref: &Vector6<f64>) -> Result<()> {
    if !q_ref.iter().all(|x| x.is_finite()) {
        return Err(Error::invalid("q_ref", format!("{:?}", q_ref.as_slice()), "must be finite"));
    }
    Ok(())
}

/// R(u, θ) v from (cos θ, sin θ).
#[inline]
fn rotate(u: &Vector3<f64>, c: f64, s: f64, v: &Vector3<f64>) -> Vector3<f64> {
    v * c + u.cross(v) * s + u * (u.dot(v) * (1.0 - c))
}

fn cross2(a: Planar, b: Planar) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot2(a: Planar, b: Planar) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn sub2(a: Planar, b: Planar) -> Planar {
    [a[0] - b[0], a[1] - b[1]]
}

/// One arm solution before the wrist, with what the letters need; its angles
/// come from the lanes of [`Angles`].
struct Arm {
    /// The θ_1 branch (0 or 1) and the elbow's sign ±1 (γ or −γ).
    branch: usize,
    elbow: f64,
    /// cos and sin of θ_1 and of θ_2 + σ_3 θ_3.
    r1: (f64, f64),
    r23: (f64, f64),
    top: bool,
    up: bool,
    singular: Option<Singularity>,
}

/// The twenty angles of a pose's solutions as the arguments of atan2, solved
/// side by side at the end ([`crate::math::trig::atan2_n`]): θ_1 and γ of the two
/// shoulder branches, and θ_2, δ, θ_4 and θ_6 of each of the four arms. An
/// unused lane holds atan2(0, 1).
struct Angles {
    y: [f64; LANES],
    x: [f64; LANES],
}

const LANES: usize = 20;
/// The first lane of each angle: θ_1 and γ by branch, the others by arm.
const THETA1: usize = 0;
const GAMMA: usize = 2;
const THETA2: usize = 4;
const DELTA: usize = 8;
const THETA4: usize = 12;
const THETA6: usize = 16;

impl Angles {
    fn set(&mut self, lane: usize, y: f64, x: f64) {
        (self.y[lane], self.x[lane]) = (y, x);
    }
}

fn solve(robot: &Robot, target: &Pose, q_ref: Option<&Vector6<f64>>) -> Result<Vec<ClosedSolution>> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2, checked just above.
            return unsafe { solve_avx2(robot, target, q_ref) };
        }
    }
    solve_with(robot, target, q_ref)
}

// The same code compiled for AVX2: the atan2 lanes four wide, and `floor`/`ceil` one
// instruction each (SSE4.1); the same arithmetic, so the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn solve_avx2(robot: &Robot, target: &Pose, q_ref: Option<&Vector6<f64>>) -> Result<Vec<ClosedSolution>> {
    solve_with(robot, target, q_ref)
}

#[inline(always)]
fn solve_with(robot: &Robot, target: &Pose, q_ref: Option<&Vector6<f64>>) -> Result<Vec<ClosedSolution>> {
    let g = robot.opw()?;
    check_pose(target)?;
    let q7 = target.rotation.matrix();
    let c = target.translation.vector + q7 * g.wrist_in_tool;
    let mut arms: [Option<Arm>; 4] = [None, None, None, None];
    let mut nearest_miss: Option<(f64, &'static str)> = None;
    let mut miss = |d: f64, why: &'static str| {
        if nearest_miss.is_none_or(|(m, _)| d < m) {
            nearest_miss = Some((d, why));
        }
    };

    // Step 2: θ_1.
    let [u1, u2, _, u4, u5, u6] = g.axis;
    let rel = c - g.o1;
    let (cu, cn, h) = (rel.dot(&u2), rel.dot(&g.n), rel.dot(&u1));
    let rho2 = cu * cu + cn * cn;
    let (rho, b) = (rho2.sqrt(), g.b);
    let mut branches: [(f64, f64, f64, bool); 2] = [(0.0, 1.0, 0.0, false); 2];
    let mut n1 = 0;
    if rho <= SINGULARITY_TOLERANCE && b.abs() <= SINGULARITY_TOLERANCE {
        let t = q_ref.map_or(0.0, |q| q[0]);
        let (s, co) = t.sin_cos();
        branches[0] = (co * cn - s * cu, co, s, true);
        n1 = 1;
    } else {
        let f2 = rho2 - b * b;
        if rho < b.abs() - REACH_TOLERANCE {
            miss(b.abs() - rho, "closer to the J1 axis than the arm's lateral offset allows");
        } else {
            let f = f2.max(0.0).sqrt();
            let shoulder = f <= SINGULARITY_TOLERANCE && b.abs() <= SINGULARITY_TOLERANCE;
            for sign in [g.forward, -g.forward] {
                let fc = sign * f;
                branches[n1] = (fc, (b * cu + fc * cn) / rho2, (b * cn - fc * cu) / rho2, shoulder);
                n1 += 1;
                if f <= SINGULARITY_TOLERANCE {
                    break;
                }
            }
        }
    }

    // Steps 3 and 4: θ_3 and θ_2 for each θ_1.
    let mut lanes = Angles { y: [0.0; LANES], x: [1.0; LANES] };
    let v = sub2(g.c0, g.o3);
    let w = sub2(g.o2, g.o3);
    let (k2, c22) = (dot2(v, v), dot2(w, w));
    let (k, c2) = (k2.sqrt(), c22.sqrt());
    let mut na = 0;
    for (branch, &(fc, co1, s1, shoulder)) in branches[..n1].iter().enumerate() {
        let p = [fc - g.o2[0], h - g.o2[1]];
        let d = (p[0] * p[0] + p[1] * p[1]).sqrt();
        if d > k + c2 + REACH_TOLERANCE {
            miss(d - (k + c2), "beyond the arm's reach");
            continue;
        }
        if d < (k - c2).abs() - REACH_TOLERANCE {
            miss((k - c2).abs() - d, "closer to the J2 axis than the folded arm reaches");
            continue;
        }
        let cos_g = ((k2 + c22 - d * d) / (2.0 * k * c2)).clamp(-1.0, 1.0);
        let sin_g = (1.0 - cos_g * cos_g).max(0.0).sqrt();
        let elbow = sin_g <= SINGULARITY_TOLERANCE;
        let top = fc * g.forward >= 0.0;
        lanes.set(THETA1 + branch, s1, co1);
        lanes.set(GAMMA + branch, sin_g, cos_g); // ∠(v, R(θ_3) v) = ∠(v, w) ± γ
        for s in [1.0, -1.0] {
            let sg = s * sin_g;
            let t = [(cos_g * w[0] - sg * w[1]) * (k / c2), (sg * w[0] + cos_g * w[1]) * (k / c2)];
            let (cb, sb) = (dot2(v, t) / k2, cross2(v, t) / k2);
            let a = sub2(t, w);
            let (c2d, s2d) = (dot2(a, p), cross2(a, p));
            let dd = d * d;
            let (co2, s2) = if dd > 0.0 { (c2d / dd, s2d / dd) } else { (1.0, 0.0) };
            lanes.set(THETA2 + na, s2, co2);
            // The elbow (axis 3) relative to axis 2 after θ_2: R(θ_2)(−w).
            let e = [-(co2 * w[0] - s2 * w[1]), -(s2 * w[0] + co2 * w[1])];
            let bend = g.forward * g.up * cross2(p, e) * if top { 1.0 } else { -1.0 };
            let singular = if shoulder {
                Some(Singularity::Shoulder)
            } else if elbow {
                Some(Singularity::Elbow)
            } else {
                None
            };
            arms[na] = Some(Arm {
                branch,
                elbow: s,
                r1: (co1, s1),
                r23: (co2 * cb - s2 * sb, s2 * cb + co2 * sb),
                top,
                up: bend >= 0.0,
                singular,
            });
            na += 1;
            if elbow {
                break;
            }
        }
    }
    if na == 0 {
        let (distance, why) = nearest_miss.unwrap_or((0.0, "out of reach"));
        return Err(Error::OutOfReach { wrist_centre: c.into(), distance, why });
    }

    // Step 5: the wrist.
    // W u_6 and W u_5 alone are needed: Q_7 Q_7(0)ᵀ u once, then turned back by
    // R_123ᵀ = R(u_2, −(θ_2 + σ_3 θ_3)) R(u_1, −θ_1) for each arm (no 3×3 products).
    let t = q7 * g.tool_rotation.transpose();
    let (t6, t5) = (t * u6, t * u5);
    let u56 = u5.cross(&u6);
    let u65 = -u56;
    let (sphi, cphi) = crate::math::trig::sin_cos(g.phi);
    // θ_4 at a wrist singularity (the reference's, else 0), by arm.
    let mut q4_fixed: [Option<f64>; 4] = [None; 4];
    for (a, arm) in arms[..na].iter().flatten().enumerate() {
        let back = |v: &Vector3<f64>| rotate(&u2, arm.r23.0, -arm.r23.1, &rotate(&u1, arm.r1.0, -arm.r1.1, v));
        let (w6, w5) = (back(&t6), back(&t5));
        let (cd, sd) = (u4.dot(&w6), u4.cross(&w6).norm());
        lanes.set(DELTA + a, sd, cd);
        // θ_5 = φ + δ, its cos and sin by the angle sum.
        let (c5, s5) = (cphi * cd - sphi * sd, sphi * cd + cphi * sd);
        let (s4, c4) = if sd <= SINGULARITY_TOLERANCE {
            let q4 = q_ref.map_or(0.0, |q| q[3]);
            q4_fixed[a] = Some(q4);
            crate::math::trig::sin_cos(q4)
        } else {
            // Both vectors' parts normal to u_4 (length sin δ), so that nothing cancels near J5 = 0.
            let v5 = u6 * c5 + u56 * s5;
            let (vp, wp) = (v5 - u4 * u4.dot(&v5), w6 - u4 * cd);
            let (y, x) = (u4.dot(&vp.cross(&wp)), vp.dot(&wp));
            lanes.set(THETA4 + a, y, x);
            let r = (x * x + y * y).sqrt();
            (y / r, x / r)
        };
        let m = rotate(&u5, c5, -s5, &rotate(&u4, c4, -s4, &w5));
        lanes.set(THETA6 + a, u65.dot(&m), u5.dot(&m));
    }

    let angle = atan2_n(&lanes.y, &lanes.x);
    let mut out = Vec::with_capacity(2 * na);
    for (a, arm) in arms[..na].iter().flatten().enumerate() {
        let theta1 = angle[THETA1 + arm.branch];
        let theta3 = g.sigma3 * wrap(g.v_to_w + arm.elbow * angle[GAMMA + arm.branch]);
        let q = [theta1, angle[THETA2 + a], theta3];
        let q5 = g.phi + angle[DELTA + a];
        let q6 = angle[THETA6 + a];
        match q4_fixed[a] {
            Some(q4) => out.push(finish(robot, g, [q[0], q[1], q[2], q4, q5, q6], arm, Some(Singularity::Wrist))),
            None => {
                let q4 = angle[THETA4 + a];
                out.push(finish(robot, g, [q[0], q[1], q[2], q4, q5, q6], arm, arm.singular));
                out.push(finish(robot, g, [q[0], q[1], q[2], q4 + PI, 2.0 * g.phi - q5, q6 + PI], arm, arm.singular));
            }
        }
    }
    Ok(out)
}

/// Wraps and shifts the angles, checks the ranges and names the configuration.
#[inline(always)]
fn finish(robot: &Robot, g: &OpwGeometry, q: [f64; NJ], arm: &Arm, singular: Option<Singularity>) -> ClosedSolution {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    let mut q = q;
    for x in &mut q {
        *x = wrap(*x); // a loop, not `map`: `map` on an array was not inlined here
    }
    let mut out_of_range = None;
    for i in 0..NJ {
        if !(lo[i] <= q[i] && q[i] <= hi[i]) {
            match shift_into(q[i], lo[i], hi[i]) {
                Some(x) => q[i] = x,
                None => out_of_range = out_of_range.or(Some(i + 1)),
            }
        }
    }
    let q = Vector6::from(q);
    // J5 = 0 at a wrist singularity (N), whatever its rounding.
    let j5 = g.j5_sign * wrap(q[4] - g.q5_straight);
    let flip = j5 < 0.0 && singular != Some(Singularity::Wrist);
    let configuration = Configuration { flip, up: arm.up, top: arm.top, turns: [turn(q[0]), turn(q[3]), turn(q[5])] };
    ClosedSolution { q, configuration, out_of_range, singular }
}
