//! Closed-form IK (crates/m16ib-core/src/kinematics/ik_closed.rs): round trips, the count of
//! solutions against the reach loop from many starts, singular poses, other conventions.

use m16ib_checks::Rng;
use m16ib_core::kinematics::ik_closed::ClosedSolution;
use m16ib_core::{Pose, Robot};
use nalgebra::Vector6;

/// max |ΔQ|, |Δp| of two poses.
fn pose_gap(a: &Pose, b: &Pose) -> f64 {
    (a.rotation.matrix() - b.rotation.matrix()).amax().max((a.translation.vector - b.translation.vector).amax())
}

/// The largest per-joint difference modulo whole turns.
fn angle_gap(a: &Vector6<f64>, b: &Vector6<f64>) -> f64 {
    (a - b).iter().map(|d| m16ib_core::kinematics::configuration::wrap(*d).abs()).fold(0.0, f64::max)
}

fn check_all(robot: &Robot, target: &Pose, sols: &[ClosedSolution]) {
    for s in sols {
        assert!(s.q.iter().all(|x| x.is_finite()), "{s:?}");
        let gap = pose_gap(&robot.fk(&s.q), target);
        assert!(gap < 1e-10, "FK of {} ({}) is {gap:.2e} off", s.q, s.configuration);
    }
}

#[test]
fn round_trip_on_100000_random_joint_vectors() {
    let robot = Robot::m16ib(0.0);
    let mut rng = Rng(1);
    let mut worst = 0.0f64;
    for _ in 0..100_000 {
        let q = rng.joints(&robot, 1.0);
        let target = robot.fk(&q);
        let sols = robot.ik_all(&target).unwrap();
        check_all(&robot, &target, &sols);
        let gap = sols.iter().map(|s| angle_gap(&s.q, &q)).fold(f64::INFINITY, f64::min);
        worst = worst.max(gap);
        assert!(gap < 1e-7, "{q} is not among the {} solutions (nearest {gap:.2e})", sols.len());
    }
    eprintln!("worst round-trip gap {worst:.2e} rad");
}

/// The distinct members of `sols` (modulo whole turns, to 1e-6 rad).
fn distinct(sols: &[Vector6<f64>]) -> Vec<Vector6<f64>> {
    let mut out: Vec<Vector6<f64>> = vec![];
    for q in sols {
        if !out.iter().any(|p| angle_gap(p, q) < 1e-6) {
            out.push(*q);
        }
    }
    out
}

#[test]
fn as_many_solutions_as_the_reach_loop_finds_from_many_starts() {
    let robot = Robot::m16ib(0.0);
    let opts = m16ib_core::kinematics::ik::IkOptions::default();
    let mut rng = Rng(2);
    let (mut poses, mut total) = (0, 0);
    for _ in 0..300 {
        let target = robot.fk(&rng.joints(&robot, 1.0));
        let closed: Vec<Vector6<f64>> =
            robot.ik_all(&target).unwrap().iter().filter(|s| s.within_limits()).map(|s| s.q).collect();
        // Random starts until the reach loop has found as many distinct solutions (at most 2000):
        // a solution the closed form invents is never found, one it misses is found and refused below.
        let mut reach: Vec<Vector6<f64>> = vec![];
        for _ in 0..2000 {
            if let Ok(s) = robot.ik(&target, &rng.joints(&robot, 1.0), &opts) {
                reach = distinct(&[reach, vec![s.q]].concat());
            }
            if reach.len() > closed.len() || (reach.len() == closed.len() && !reach.is_empty()) {
                break;
            }
        }
        assert_eq!(distinct(&closed).len(), closed.len(), "the closed form repeats a solution");
        for q in &reach {
            assert!(closed.iter().any(|c| angle_gap(c, q) < 1e-6), "the reach loop found {q}, the closed form not");
        }
        assert_eq!(reach.len(), closed.len(), "pose {}: reach loop {reach:?}, closed form {closed:?}", poses);
        poses += 1;
        total += closed.len();
    }
    eprintln!("{poses} poses, {total} solutions inside the limits");
}

/// z_4 × z_6 from the frames: zero where the wrist is singular.
fn wrist_alignment(robot: &Robot, q: &Vector6<f64>) -> f64 {
    let f = m16ib_core::kinematics::fk::frames(robot, q);
    f[3].rotation.matrix().column(2).cross(&f[5].rotation.matrix().column(2)).norm()
}

#[test]
fn near_wrist_singular_poses_stay_finite_and_correct() {
    let robot = Robot::m16ib(0.0);
    let straight = robot.opw().unwrap().q5_straight;
    let mut rng = Rng(3);
    for eps in [0.0, 1e-13, -1e-12, 1e-11, 1e-10, -1e-9, 1e-9] {
        for _ in 0..200 {
            let mut q = rng.joints(&robot, 1.0);
            q[4] = straight + eps;
            // The frames say axes 4 and 6 are (almost) in line: this is the wrist singularity.
            assert!(wrist_alignment(&robot, &q) <= eps.abs() + 1e-15);
            let target = robot.fk(&q);
            let sols = m16ib_core::kinematics::ik_closed::ik_all_from(&robot, &target, &q).unwrap();
            check_all(&robot, &target, &sols);
            // θ_1, θ_2, θ_3, θ_5 and θ_4 + θ_6 (axes 4 and 6 turn the same way here) come back.
            let back = sols.iter().any(|s| {
                let sum = |v: &Vector6<f64>| v[3] + v[5];
                (0..3).chain([4]).all(|i| m16ib_core::kinematics::configuration::wrap(s.q[i] - q[i]).abs() < 1e-9)
                    && m16ib_core::kinematics::configuration::wrap(sum(&s.q) - sum(&q)).abs() < 1e-9
            });
            assert!(back, "{q} ({eps:e}) not among {sols:?}");
            if eps.abs() < 1e-12 {
                // Exactly singular: one wrist for q's arm, J4 kept at the reference, J6 completing it.
                let same_arm = |s: &&ClosedSolution| {
                    (0..3).all(|i| m16ib_core::kinematics::configuration::wrap(s.q[i] - q[i]).abs() < 1e-9)
                };
                let mine: Vec<_> = sols.iter().filter(same_arm).collect();
                assert_eq!(mine.len(), 1, "{sols:?}");
                assert_eq!(mine[0].singular, Some(m16ib_core::kinematics::ik_closed::Singularity::Wrist));
                assert!(angle_gap(&mine[0].q, &q) < 1e-9, "{q} gave {}", mine[0].q);
                assert!(!mine[0].configuration.flip, "J5 = 0 is N");
                // Without a reference J4 is 0.
                let bare = robot.ik_all(&target).unwrap();
                check_all(&robot, &target, &bare);
                let bare_mine: Vec<_> = bare.iter().filter(same_arm).collect();
                assert!(bare_mine.len() == 1 && bare_mine[0].q[3] == 0.0, "{bare:?}");
            }
        }
    }
}

/// (C − O_1)·x_A: how far the wrist centre (O_5 of the DH frames) is in front of the J1 axis.
fn wrist_forward(robot: &Robot, q: &Vector6<f64>) -> f64 {
    let f = m16ib_core::kinematics::fk::frames(robot, q);
    let (o1, o2, c) = (f[0].translation.vector, f[1].translation.vector, f[4].translation.vector);
    let mut x = o2 - o1;
    x.z = 0.0;
    (c - o1).dot(&x.normalize())
}

#[test]
fn near_shoulder_singular_poses_stay_finite_and_correct() {
    let robot = Robot::m16ib(0.0);
    let mut rng = Rng(4);
    let mut tried = 0;
    for _ in 0..200 {
        let q0 = rng.joints(&robot, 1.0);
        let mut q = q0;
        // Bisect θ_2 (from the FK alone) to put the wrist centre on the J1 axis.
        let (mut lo, mut hi) = (-1.5, 1.5);
        let f = |t: f64| wrist_forward(&robot, &Vector6::new(q0[0], t, q0[2], q0[3], q0[4], q0[5]));
        if f(lo).signum() == f(hi).signum() {
            continue;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid).signum() == f(lo).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        tried += 1;
        for dq in [0.0, 1e-12, 1e-10, 1e-9] {
            q[1] = lo + dq;
            let off = f(q[1]).abs();
            assert!(off < 2e-9, "{off}");
            let target = robot.fk(&q);
            let sols = m16ib_core::kinematics::ik_closed::ik_all_from(&robot, &target, &q).unwrap();
            check_all(&robot, &target, &sols);
            if off <= 1e-12 {
                assert!(sols.iter().all(|s| s.singular.is_some() && (s.q[0] - q[0]).abs() < 1e-12), "{sols:?}");
                assert!(sols.iter().any(|s| angle_gap(&s.q, &q) < 1e-8), "{q} not among {sols:?}");
                check_all(&robot, &target, &robot.ik_all(&target).unwrap());
            }
        }
    }
    assert!(tried > 50, "{tried}");
}

#[test]
fn a_pose_beyond_reach_names_the_distance() {
    let robot = Robot::m16ib(0.0);
    // The arm stretched: the wrist centre as far from the J2 axis as it gets; then 5 cm further out.
    let f = |q: &Vector6<f64>| m16ib_core::kinematics::fk::frames(&robot, q);
    let mut best = (0.0, Vector6::zeros());
    for i in 0..63_000 {
        let q = Vector6::new(0.3, -0.2, -std::f64::consts::PI + 1e-4 * i as f64, 0.4, 0.5, 0.6);
        let fr = f(&q);
        let reach = (fr[4].translation.vector - fr[1].translation.vector).norm();
        if reach > best.0 {
            best = (reach, q);
        }
    }
    let fr = f(&best.1);
    let out = (fr[4].translation.vector - fr[1].translation.vector).normalize() * 0.05;
    let mut target = robot.fk(&best.1);
    target.translation.vector += out;
    match robot.ik_all(&target) {
        Err(m16ib_core::Error::OutOfReach { distance, .. }) => assert!((distance - 0.05).abs() < 1e-6, "{distance}"),
        other => panic!("expected OutOfReach, got {other:?}"),
    }
    let message = robot.ik_all(&target).unwrap_err().to_string();
    assert!(message.contains("out of reach") && message.contains("0.05"), "{message}");
}

#[test]
fn arms_of_other_families_name_the_condition_they_fail() {
    use m16ib_core::model::dh::DhRow;
    use m16ib_core::{Inertial, JointLimits, Payload};
    use std::f64::consts::FRAC_PI_2;
    let build = |dh: [DhRow; 6]| {
        let limits = JointLimits { q_min: [-3.0; 6], q_max: [3.0; 6], qd_max: [1.0; 6] };
        let link = Inertial { mass: 1.0, rho: Default::default(), inertia: nalgebra::Matrix3::identity() };
        Robot::from_dh(dh, limits, [link; 6], Payload::point(0.0).unwrap(), nalgebra::Vector3::new(0.0, 0.0, -9.81))
            .unwrap()
    };
    let row = |a: f64, b: f64, alpha: f64| DhRow { a, b, alpha };
    // Universal Robots' UR5 (DH from its data sheet): wrist axes offset by d5 and d6.
    let ur5 = build([
        row(0.0, 0.089159, FRAC_PI_2),
        row(-0.425, 0.0, 0.0),
        row(-0.39225, 0.0, 0.0),
        row(0.0, 0.10915, FRAC_PI_2),
        row(0.0, 0.09465, -FRAC_PI_2),
        row(0.0, 0.0823, 0.0),
    ]);
    // An ortho-parallel arm whose wrist axes 4 and 5 are 3 cm apart; one with axis 2 tilted.
    let offset_wrist = build([
        row(0.2, 0.5, -FRAC_PI_2),
        row(0.7, 0.0, 0.0),
        row(0.1, 0.0, FRAC_PI_2),
        row(0.03, 0.7, -FRAC_PI_2),
        row(0.0, 0.0, FRAC_PI_2),
        row(0.0, 0.1, 0.0),
    ]);
    let tilted = build([
        row(0.2, 0.5, -1.2),
        row(0.7, 0.0, 0.0),
        row(0.1, 0.0, FRAC_PI_2),
        row(0.0, 0.7, -FRAC_PI_2),
        row(0.0, 0.0, FRAC_PI_2),
        row(0.0, 0.1, 0.0),
    ]);
    for (robot, condition, deviation) in [
        (&ur5, "axis 6 must pass through the wrist centre, where axes 4 and 5 meet (spherical wrist)", 0.09465),
        (&offset_wrist, "axes 4 and 5 must meet (spherical wrist)", 0.03),
        (&tilted, "axis 2 must be perpendicular to axis 1", (1.2f64).cos()),
    ] {
        match robot.ik_all(&robot.fk(&Vector6::repeat(0.1))) {
            Err(m16ib_core::Error::NotOpw { condition: c, deviation: d }) => {
                assert_eq!(c, condition);
                assert!((d - deviation).abs() < 1e-12, "{c}: {d}");
            }
            other => panic!("expected NotOpw, got {other:?}"),
        }
    }
    let message = ur5.ik_all(&Pose::identity()).unwrap_err().to_string();
    assert!(message.contains("spherical wrist") && message.contains("9.465e-2"), "{message}");
}

#[test]
fn ik_nearest_picks_the_nearest_solution_and_turn() {
    let robot = Robot::m16ib(0.0);
    let mut rng = Rng(5);
    for _ in 0..2000 {
        let q = rng.joints(&robot, 1.0);
        let target = robot.fk(&q);
        let s = robot.ik_nearest(&target, &q).unwrap();
        assert!((s.q - q).amax() < 1e-7, "{q} gave {}", s.q);
        assert_eq!(s.configuration.turns, [q[0], q[3], q[5]].map(m16ib_core::kinematics::configuration::turn));
        // Near another solution's turn variant: that one comes back, turn and all.
        let all = robot.ik_all(&target).unwrap();
        for other in all.iter().filter(|o| o.within_limits()) {
            let mut r = other.q;
            if r[5] + std::f64::consts::TAU <= robot.q_max()[5] {
                r[5] += std::f64::consts::TAU;
            }
            let near = robot.ik_nearest(&target, &(r + Vector6::repeat(1e-9))).unwrap();
            assert!((near.q - r).amax() < 1e-7, "{r} gave {}", near.q);
            assert_eq!(
                (near.configuration.flip, near.configuration.up, near.configuration.top),
                (other.configuration.flip, other.configuration.up, other.configuration.top)
            );
        }
    }
}
