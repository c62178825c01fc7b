//! The fastest motion (TOPP-RA, `retime`): against the closed-form
//! time-optimal trapezoid on a straight joint-space path, the limits at every
//! output sample (torques recomputed from the output), the lift's path under
//! torque limits, a limit or the controllable set's edge active on every grid
//! interval, and bad paths and limits. (toppra itself, the reference
//! implementation, is compared in tests/python/test_retime.py.)

use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::limits::{Limit, Limits, MotorQuantity, Quantity};
use m16ib_core::jobs::retime::{retime, RetimeSpec};
use m16ib_core::model::drives::Drives;
use m16ib_core::timing::spline::JointSpline;
use m16ib_core::{Robot, Trajectory, NJ};
use nalgebra::Vector6;

fn straight(n: usize, from: Vector6<f64>, to: Vector6<f64>) -> Trajectory {
    let q = (0..n).map(|k| from + (to - from) * (k as f64 / (n - 1) as f64)).collect();
    Trajectory { dt: 0.01, t: (0..n).map(|k| k as f64 * 0.01).collect(), q, ..Default::default() }
}

#[test]
fn a_straight_path_under_speed_and_acceleration_limits_is_the_closed_form_trapezoid() {
    let robot = Robot::m16ib(2.0);
    let from = Vector6::new(0.2, -0.3, 0.1, 0.5, -0.4, 0.3);
    let d = Vector6::new(0.6, 0.4, -0.5, 1.0, 0.8, -1.2);
    let input = straight(21, from, from + d);
    let mut limits = Limits::from_robot(&robot);
    limits.qd_max = [Some(1.0), Some(1.0), Some(1.0), Some(2.0), Some(2.0), Some(3.0)];
    limits.qdd_max = [Some(4.0), Some(4.0), Some(4.0), Some(8.0), Some(8.0), Some(10.0)];
    // In s (chord-length: s = |θ − θ_0| / |d|): ṡ ≤ V, |s̈| ≤ A with
    let len = d.norm();
    let v = (0..NJ).map(|j| limits.qd_max[j].unwrap() / (d[j].abs() / len)).fold(f64::INFINITY, f64::min) / len;
    let a = (0..NJ).map(|j| limits.qdd_max[j].unwrap() / (d[j].abs() / len)).fold(f64::INFINITY, f64::min) / len;
    let exact = if v * v / a <= 1.0 { 1.0 / v + v / a } else { 2.0 / a.sqrt() };
    let r = retime(&robot, &input, &limits, None, &RetimeSpec { grid: Some(2000), dt: 0.001 }).unwrap();
    let t = r.profile.duration();
    assert!((t - exact).abs() < 2e-3 * exact, "TOPP-RA {t} s, closed form {exact} s");
    // The output: at rest at both ends, within every limit at every sample.
    let tr = &r.traj;
    assert_eq!(tr.qd[0], Vector6::zeros());
    assert_eq!(*tr.qd.last().unwrap(), Vector6::zeros());
    assert!((tr.t.last().unwrap() - t).abs() < 1e-12 && tr.dt <= 0.001);
    for k in 0..tr.len() {
        for j in 0..NJ {
            assert!(tr.qd[k][j].abs() <= limits.qd_max[j].unwrap() * (1.0 + 1e-6), "speed, joint {}", j + 1);
            assert!(tr.qdd[k][j].abs() <= limits.qdd_max[j].unwrap() * (1.0 + 1e-6), "acceleration, joint {}", j + 1);
        }
    }
}

#[test]
fn the_lift_s_path_under_torque_limits_meets_them_at_every_sample() {
    let robot = Robot::m16ib(2.0);
    let plan = lift(&robot, &LiftSpec::default()).unwrap();
    let mut limits = Limits::from_robot(&robot);
    // Torque limits a little above the static torques the path needs: they bind.
    let z = Vector6::zeros();
    let g_max: Vec<f64> =
        (0..NJ).map(|j| plan.q.iter().map(|q| robot.rnea(q, &z, &z)[j].abs()).fold(0.0, f64::max)).collect();
    limits.tau_max = std::array::from_fn(|j| Some(g_max[j] + [5.0, 8.0, 4.0, 1.0, 1.0, 0.5][j]));
    limits.qdd_max = [Some(5.0); NJ];
    let r = retime(&robot, &plan, &limits, None, &RetimeSpec { grid: Some(1000), dt: 0.004 }).unwrap();
    let tr = &r.traj;
    // Torques recomputed from the output's own q, q̇, q̈ (not the solver's rows).
    let margin = 5e-3; // the discretisation margin of a 1000-point grid (module doc), relative
    for k in 0..tr.len() {
        let tau = robot.rnea(&tr.q[k], &tr.qd[k], &tr.qdd[k]);
        for j in 0..NJ {
            let l = limits.tau_max[j].unwrap();
            assert!(tau[j].abs() <= l * (1.0 + margin), "joint {} torque {} > {l} at t = {}", j + 1, tau[j], tr.t[k]);
        }
    }
    // The path is the lift's: the output's angles lie on the spline through the plan.
    let spline = JointSpline::new(&plan.q).unwrap();
    let (q_mid, _, _) = spline.eval(0.5);
    let nearest = tr.q.iter().map(|q| (q - q_mid).norm()).fold(f64::INFINITY, f64::min);
    let step = tr.q.windows(2).map(|w| (w[1] - w[0]).norm()).fold(0.0, f64::max);
    assert!(nearest <= 0.5 * step + 1e-9, "{nearest} rad from the path's midpoint, samples {step} rad apart");
    assert_eq!((tr.q[0], *tr.q.last().unwrap()), (plan.q[0], *plan.q.last().unwrap()));
    // Some torque limit binds somewhere, and the result is faster than the report's 10 s.
    assert!(r.binding.iter().any(|b| matches!(b.limit, Limit::Joint(_, Quantity::Torque))), "{:?}", r.binding);
    assert!(r.profile.duration() < 10.0);
}

#[test]
fn drives_bound_the_motion_by_motor_speed_and_peak_torque() {
    let robot = Robot::m16ib(2.0);
    let plan = lift(&robot, &LiftSpec::default()).unwrap();
    let mut d = Drives::ideal([100.0; NJ]);
    d.max_speed = [Some(100.0); NJ]; // rad/s at the motor: 1 rad/s at the joint
    let mut limits = Limits::from_robot(&robot);
    limits.qdd_max = [Some(3.0); NJ];
    let r = retime(&robot, &plan, &limits, Some(&d), &RetimeSpec { grid: Some(800), dt: 0.005 }).unwrap();
    for qd in &r.traj.qd {
        assert!(qd.amax() <= 1.0 * (1.0 + 1e-6), "joint speed {} above the motor's 100 rad/s / N", qd.amax());
    }
    assert!(r.binding.iter().any(|b| matches!(b.limit, Limit::Motor(_, MotorQuantity::Speed))));
}

#[test]
fn bad_paths_and_limits_are_refused_by_name() {
    let robot = Robot::m16ib(2.0);
    let from = Vector6::new(0.2, -0.3, 0.1, 0.5, -0.4, 0.3);
    let mut input = straight(5, from, from + Vector6::repeat(0.5));
    let spec = RetimeSpec { grid: Some(100), dt: 0.01 };
    let limits = Limits::from_robot(&robot);
    input.q[2] = input.q[1];
    let e = retime(&robot, &input, &limits, None, &spec).unwrap_err().to_string();
    assert!(e.contains("samples 1 and 2") && e.contains("same point"), "{e}");
    // Out and back: a cusp.
    let back = Trajectory {
        q: vec![from, from + Vector6::repeat(0.5), from],
        t: vec![0.0, 1.0, 2.0],
        dt: 1.0,
        ..Default::default()
    };
    let e = retime(&robot, &back, &limits, None, &spec).unwrap_err().to_string();
    assert!(e.contains("cusp"), "{e}");
    // A torque limit below the static torque: infeasible, naming the joint.
    let mut tight = limits;
    tight.tau_max[1] = Some(1.0);
    let ok = straight(5, from, from + Vector6::repeat(0.5));
    let e = retime(&robot, &ok, &tight, None, &spec).unwrap_err().to_string();
    assert!(e.contains("joint 2") && e.contains("static torque"), "{e}");
    // The limit as the user gave it, not as shrunk by SAFETY inside.
    assert!(e.contains("torque 1 N·m"), "{e}");
    // A limit equal to the static torque at the start: refused by name too (the rows impose
    // it less SAFETY, so no motion from rest meets it).
    let g1 = robot.rnea(&ok.q[0], &Vector6::zeros(), &Vector6::zeros())[1].abs();
    tight.tau_max[1] = Some(g1);
    let e = retime(&robot, &ok, &tight, None, &spec).unwrap_err().to_string();
    assert!(e.contains("joint 2") && e.contains("static torque"), "{e}");
    // No limit at all: no fastest motion.
    let e = retime(&robot, &ok, &Limits::default(), None, &spec).unwrap_err().to_string();
    assert!(e.contains("no speed, acceleration or torque limit"), "{e}");
    let e = retime(&robot, &ok, &limits, None, &RetimeSpec { grid: Some(1), dt: 0.01 }).unwrap_err().to_string();
    assert!(e.contains("grid"), "{e}");
}

#[test]
fn the_shortest_cycloid_is_feasible_just_there_and_never_faster_than_topp_ra() {
    use m16ib_core::jobs::limits::check_limits;
    use m16ib_core::jobs::min_time::shortest_lift;
    let robot = Robot::m16ib(2.0);
    let mut limits = Limits::from_robot(&robot);
    limits.qdd_max = [Some(200f64.to_radians()); NJ];
    limits.tau_max = [Some(100.0), Some(300.0), Some(80.0), Some(20.0), Some(20.0), Some(10.0)];
    let spec = LiftSpec::default();
    let found = shortest_lift(&robot, &spec, &limits, None, 0.0, 250).unwrap();
    let t = found.duration;
    assert_eq!(found.binding.limit.joint(), 2, "{:?}", found.binding);
    // Independently of the search: the lift at T holds every limit, 1e-5 shorter it does not.
    let at = |t: f64| {
        let mut s = spec;
        s.path.duration = t;
        s.path.dt = t / 250.0;
        check_limits(&limits, &lift(&robot, &s).unwrap())
    };
    assert!(at(t).is_empty(), "{:?}", at(t));
    assert!(!at(t * (1.0 - 1e-5)).is_empty());
    // TOPP-RA along the same line (the lift's joint path) is at least as fast.
    let plan = lift(&robot, &spec).unwrap();
    let r = retime(&robot, &plan, &limits, None, &RetimeSpec { grid: Some(1000), dt: 0.01 }).unwrap();
    assert!(r.profile.duration() <= t, "TOPP-RA {} s, cycloid {t} s", r.profile.duration());
}

#[test]
fn the_optimal_profile_on_the_exact_line_stays_on_it_and_matches_the_spline_s_time() {
    use m16ib_core::jobs::retime::retime_line;
    let robot = Robot::m16ib(2.0);
    let mut limits = Limits::from_robot(&robot);
    limits.qdd_max = [200f64, 200.0, 200.0, 400.0, 400.0, 600.0].map(|a| Some(a.to_radians()));
    limits.tau_max = [Some(100.0), Some(300.0), Some(80.0), Some(20.0), Some(20.0), Some(10.0)];
    let spec = LiftSpec::default();
    let rspec = RetimeSpec { grid: Some(800), dt: 0.005 };
    let exact = retime_line(&robot, &spec, &limits, None, &rspec).unwrap();
    // Every output sample's flange on the line, at the line's orientation (FK, not the solver).
    let line = &spec.path;
    for q in &exact.traj.q {
        let p = robot.fk(q);
        let off = p.translation.vector - line.start;
        let along = off.dot(&line.direction);
        assert!(
            (off - line.direction * along).norm() < 1e-9,
            "{} m off the line",
            (off - line.direction * along).norm()
        );
        assert!((-1e-9..=line.height + 1e-9).contains(&along));
        assert!((p.rotation.matrix() - line.orientation).amax() < 1e-9);
    }
    // The spline through the lift's samples approximates the same path: the same time within 0.1 %.
    let plan = lift(&robot, &spec).unwrap();
    let spline = retime(&robot, &plan, &limits, None, &rspec).unwrap();
    let (a, b) = (exact.profile.duration(), spline.profile.duration());
    assert!((a - b).abs() < 1e-3 * a, "exact line {a} s, spline {b} s");
}

#[test]
fn on_every_grid_interval_some_constraint_is_active() {
    // The bang-bang structure of a time-optimal profile: on each interval
    // [s_i, s_{i+1}] the chosen (u_i, x_i) either meets a limit at s_i — joint speed,
    // acceleration or torque, recomputed here from the spline and `Robot::rnea`, not from
    // the solver's rows (so the rows are checked against the dynamics too) — or ends on
    // the edge of the controllable set, x_{i+1} = k̄_{i+1}. No limit passed at any s_i.
    let robot = Robot::m16ib(2.0);
    let plan = lift(&robot, &LiftSpec::default()).unwrap();
    let mut limits = Limits::from_robot(&robot);
    limits.qdd_max = [200f64, 200.0, 200.0, 400.0, 400.0, 600.0].map(|a| Some(a.to_radians()));
    limits.tau_max = [Some(100.0), Some(300.0), Some(80.0), Some(20.0), Some(20.0), Some(10.0)];
    let r = retime(&robot, &plan, &limits, None, &RetimeSpec { grid: Some(1000), dt: 0.01 }).unwrap();
    let p = &r.profile;
    let spline = JointSpline::new(&plan.q).unwrap();
    let tol = 1e-6; // relative
    let (mut on_limit, mut on_edge) = (0, 0);
    for i in 0..p.u.len() {
        let (u, x) = (p.u[i], p.x[i]);
        let (q, d1, d2) = spline.eval(p.s[i]);
        let (qd, qdd) = (d1 * x.sqrt(), d2 * x + d1 * u);
        let tau = robot.rnea(&q, &qd, &qdd);
        // The least slack, relative to each limit.
        let slack = (0..NJ)
            .flat_map(|j| {
                [
                    1.0 - qd[j].abs() / limits.qd_max[j].unwrap(),
                    1.0 - qdd[j].abs() / limits.qdd_max[j].unwrap(),
                    1.0 - tau[j].abs() / limits.tau_max[j].unwrap(),
                ]
            })
            .fold(f64::INFINITY, f64::min);
        assert!(slack > -tol, "interval {i}: a limit passed by {}", -slack);
        // x_{i+1} = x_i + 2Δu_i as the profile holds it, and the end of the interval on k̄_{i+1}.
        let (x_next, edge) = (p.x[i + 1], p.controllable[i + 1].1);
        let step = x + 2.0 * (p.s[i + 1] - p.s[i]) * u;
        assert!(
            (x_next - step).abs() <= 1e-9 * x.max(x_next).max(1e-9),
            "interval {i}: x_next {x_next}, x + 2Δu {step}"
        );
        if slack < tol {
            on_limit += 1;
        } else if (edge - x_next).abs() <= tol * edge.max(x) {
            on_edge += 1;
        } else {
            panic!(
                "interval {i} (s = {}): no constraint active (least slack {slack}, x_next {x_next}, k̄ {edge})",
                p.s[i]
            );
        }
    }
    // On braking arcs too a limit at s_i is active (u at the least it allows): only a few
    // intervals, at the switches between arcs, end on the edge alone.
    assert!(on_edge <= 5, "{on_limit} intervals on a limit, {on_edge} on the edge alone");
}
