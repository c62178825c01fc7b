//! The loop closed: the torques m16ib computes, applied to the arm through
//! forward dynamics, reproduce the planned motion; wrong torques do not;
//! a free swing keeps its energy to the integrator's order.

use m16ib_checks::{kinetic_energy, potential_energy};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::simulate::{simulate, Gains, SimOptions, DEFAULT_BANDWIDTH_HZ, DEFAULT_SUBSTEPS};
use m16ib_core::{Robot, Trajectory};
use nalgebra::Vector6;

fn report() -> (Robot, Trajectory) {
    let robot = Robot::m16ib(2.0);
    let plan = lift(&robot, &LiftSpec::default()).unwrap();
    (robot, plan)
}

fn default_options(robot: &Robot, plan: &Trajectory) -> SimOptions {
    SimOptions { gains: Gains::critically_damped(robot, &plan.q[0], DEFAULT_BANDWIDTH_HZ), substeps: DEFAULT_SUBSTEPS }
}

fn peak(sim: &m16ib_core::jobs::simulate::Simulation) -> f64 {
    sim.peak_errors().iter().map(|p| p.0).fold(0.0, f64::max)
}

#[test]
fn the_report_lift_is_tracked_within_1e_5_rad() {
    let (robot, plan) = report();
    let sim = simulate(&robot, &plan, &default_options(&robot, &plan)).unwrap();
    assert_eq!(sim.traj.len(), plan.len());
    assert!(peak(&sim) < 1e-5, "{:?}", sim.peak_errors());
    // The applied torque stays the planned one to within what the PD adds.
    for k in 0..plan.len() {
        assert!((sim.traj.tau[k] - plan.tau[k]).amax() < 0.05, "sample {k}");
    }
    // Open loop the feed-forward alone holds the plan at first; the arm is unstable about
    // it (holding a load against gravity), so the small errors of interpolation grow.
    let open = simulate(&robot, &plan, &SimOptions { gains: Gains::zero(), substeps: DEFAULT_SUBSTEPS }).unwrap();
    let early = (0..=25).map(|k| open.err[k].amax()).fold(0.0, f64::max); // the first second
    assert!(early < 1e-4, "open loop, first second: {early}");
}

#[test]
fn the_annex_torques_miss_the_plan() {
    // The Annex's gravity sign flips g(θ) in every torque: τ_Annex = τ − 2 g(θ).
    let (robot, mut plan) = report();
    for k in 0..plan.len() {
        let g = robot.rnea(&plan.q[k], &Vector6::zeros(), &Vector6::zeros());
        plan.tau[k] -= 2.0 * g;
    }
    let closed = simulate(&robot, &plan, &default_options(&robot, &plan)).unwrap();
    assert!(peak(&closed) > 1e-3, "{:?}", closed.peak_errors());
    // Open loop the arm falls at once: off by more than 1 rad within the first second.
    let open = simulate(&robot, &plan, &SimOptions { gains: Gains::zero(), substeps: DEFAULT_SUBSTEPS }).unwrap();
    let early = (0..=25).map(|k| open.err[k].amax()).fold(0.0, f64::max);
    assert!(early > 1.0, "open loop, first second: {early}");
}

/// A 1 s free swing from rest (τ = 0, no feedback) sampled at 0.01 s, with `substeps` RK4 steps per sample:
/// the largest |E(t) − E(0)| of E = KE + PE.
fn energy_drift(robot: &Robot, substeps: usize) -> f64 {
    let n = 101;
    let q0 = Vector6::new(0.3, -0.4, 0.5, 0.2, -0.7, 0.1);
    let plan = Trajectory {
        dt: 0.01,
        t: (0..n).map(|k| k as f64 * 0.01).collect(),
        q: vec![q0; n],
        qd: vec![Vector6::zeros(); n],
        qdd: vec![Vector6::zeros(); n],
        tau: vec![Vector6::zeros(); n],
        ..Default::default()
    };
    let sim = simulate(robot, &plan, &SimOptions { gains: Gains::zero(), substeps }).unwrap();
    let energy =
        |k: usize| kinetic_energy(robot, &sim.traj.q[k], &sim.traj.qd[k]) + potential_energy(robot, &sim.traj.q[k]);
    let e0 = energy(0);
    assert!((sim.traj.q[n - 1] - q0).amax() > 0.1, "the arm must really swing");
    (0..n).map(|k| (energy(k) - e0).abs()).fold(0.0, f64::max)
}

#[test]
fn a_free_swing_keeps_its_energy_to_fourth_order() {
    let robot = Robot::m16ib(2.0);
    let (coarse, fine) = (energy_drift(&robot, 2), energy_drift(&robot, 4));
    // KE + PE is of order 1e3 J here; RK4's error falls as h⁴ (16× for half the step).
    assert!(fine < 1e-4, "drift {fine} J");
    let ratio = coarse / fine;
    assert!((10.0..24.0).contains(&ratio), "drift {coarse} J → {fine} J: ratio {ratio}, expected ≈ 16");
}

#[test]
fn bad_inputs_are_refused_by_name() {
    let (robot, plan) = report();
    let ok = default_options(&robot, &plan);
    let message = |plan: &Trajectory, opts: &SimOptions| simulate(&robot, plan, opts).unwrap_err().to_string();
    assert!(message(&plan, &SimOptions { substeps: 0, ..ok }).contains("substeps"));
    let mut g = ok;
    g.gains.kp[2] = -1.0;
    assert!(message(&plan, &g).contains("kp"));
    g = ok;
    g.gains.kd[4] = f64::NAN;
    assert!(message(&plan, &g).contains("kd = joint 5"));
    let mut no_tau = plan.clone();
    no_tau.tau.clear();
    assert!(message(&no_tau, &ok).contains("tau"));
    let mut uneven = plan.clone();
    uneven.t[7] += 0.01;
    assert!(message(&uneven, &ok).contains("uniform"));
    let mut nan = plan.clone();
    nan.qd[3][1] = f64::NAN;
    assert!(message(&nan, &ok).contains("sample 3"));
    // Gains far too stiff for the step make the state blow up: a clean error, not NaN.
    let stiff = SimOptions { gains: Gains { kp: [1e12; 6], kd: [0.0; 6] }, substeps: 1 };
    assert!(message(&plan, &stiff).contains("diverged"));
}
