//! Payload identification on torques made by a second formulation (the report's
//! recursion as printed, `dynamics::rnea::rnea`, with the true payload), along
//! m16ib's own excitation of all six joints: exact data give the truth; noisy data give
//! estimates within the stated tolerances whose standard deviations cover the
//! errors; a motion that cannot identify the payload is refused by name.

use m16ib_checks::Rng;
use m16ib_core::dynamics::rnea::rnea;
use m16ib_core::jobs::excite::{excite, ExciteSpec};
use m16ib_core::jobs::identify::{identify_payload, IdentifySpec};
use m16ib_core::jobs::limits::Limits;
use m16ib_core::{Payload, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};

/// The joints FANUC's procedure and `m16ib excite` move by default.
const WRIST: [bool; 6] = [false, false, false, true, true, true];

fn truth() -> Payload {
    let inertia = Matrix3::new(0.08, 0.01, -0.005, 0.01, 0.06, 0.004, -0.005, 0.004, 0.05);
    Payload::new(7.0, Vector3::new(0.05, -0.02, 0.12), inertia).unwrap()
}

/// m16ib's own excitation ([`excite`]) of the `joints` over 10 s in `n` samples, θ, θ̇, θ̈
/// exact; within the joint ranges, speeds and moderate accelerations.
fn excitation(robot: &Robot, n: usize, joints: [bool; 6]) -> [Vec<Vector6<f64>>; 3] {
    let limits = Limits {
        qdd_max: [Some(3.0), Some(3.0), Some(4.0), Some(8.0), Some(8.0), Some(10.0)],
        ..Limits::from_robot(robot)
    };
    let spec = ExciteSpec {
        joints,
        q0: Vector6::new(0.2, -0.1, 0.3, 0.0, 0.4, 0.0),
        dt: 10.0 / (n - 1) as f64,
        evaluations: 200,
        ..Default::default()
    };
    let e = excite(robot, &spec, &limits).unwrap().traj;
    assert_eq!(e.len(), n);
    [e.q, e.qd, e.qdd]
}

/// sign(θ̇), 0 at standstill (|θ̇| ≤ 1e-9 rad/s: a joint at rest does not slide; the motion
/// starts and ends at rest).
fn coulomb_sign(qd: f64) -> f64 {
    if qd.abs() > 1e-9 {
        qd.signum()
    } else {
        0.0
    }
}

/// Standard normal draws (Box–Muller).
fn gauss(rng: &mut Rng) -> f64 {
    let (u, v) = (rng.uniform().max(1e-300), rng.uniform());
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

#[test]
fn exact_torques_give_the_true_payload() {
    let bare = Robot::m16ib(0.0);
    let loaded = bare.with_payload(truth());
    let [q, qd, qdd] = excitation(&bare, 501, [true; 6]);
    let tau: Vec<_> = (0..q.len()).map(|k| rnea(&loaded, &q[k], &qd[k], &qdd[k])).collect();
    for known_mass in [None, Some(7.0)] {
        let e =
            identify_payload(&bare, &q, &qd, &qdd, &tau, &IdentifySpec { known_mass, ..Default::default() }).unwrap();
        let t = truth();
        assert!((e.mass - t.mass).abs() < 1e-8 * t.mass, "{}", e.mass);
        assert!((e.com - t.com).amax() < 1e-8 * t.com.amax(), "{}", e.com);
        assert!((e.inertia - t.inertia).amax() < 1e-8 * t.inertia.amax(), "{}", e.inertia);
        assert!(e.physical && e.violations.is_empty());
        assert!(e.residual_rms.iter().all(|r| *r < 1e-6), "{:?}", e.residual_rms);
        assert!(e.condition_number.is_finite() && e.condition_number > 1.0);
        assert_eq!(e.mass_std == 0.0, known_mass.is_some());
    }
}

#[test]
fn friction_is_identified_beside_the_payload() {
    let bare = Robot::m16ib(0.0);
    let loaded = bare.with_payload(truth());
    let [q, qd, qdd] = excitation(&bare, 501, [true; 6]);
    let (b, tc) = ([12.0, 15.0, 8.0, 2.0, 1.5, 1.0], [20.0, 25.0, 10.0, 3.0, 2.0, 1.5]);
    let tau: Vec<_> = (0..q.len())
        .map(|k| {
            rnea(&loaded, &q[k], &qd[k], &qdd[k])
                + Vector6::from_fn(|i, _| b[i] * qd[k][i] + tc[i] * coulomb_sign(qd[k][i]))
        })
        .collect();
    let e = identify_payload(&bare, &q, &qd, &qdd, &tau, &IdentifySpec { friction: true, known_mass: None }).unwrap();
    let f = e.friction.unwrap();
    for i in 0..6 {
        assert!(
            (f[i][0] - b[i]).abs() < 1e-6 * b[i] && (f[i][1] - tc[i]).abs() < 1e-6 * tc[i],
            "joint {}: {:?}",
            i + 1,
            f[i]
        );
    }
    assert!((e.mass - 7.0).abs() < 1e-8 * 7.0, "{}", e.mass);
}

#[test]
fn noisy_torques_give_estimates_whose_error_bars_cover_the_errors() {
    // 0.5 N·m of Gaussian noise on every torque, the encoders quantised to 1e-5 rad.
    let bare = Robot::m16ib(0.0);
    let t = truth();
    let loaded = bare.with_payload(t);
    let [q, qd, qdd] = excitation(&bare, 4001, WRIST);
    let clean: Vec<_> = (0..q.len()).map(|k| rnea(&loaded, &q[k], &qd[k], &qdd[k])).collect();
    let quantised: Vec<_> = q.iter().map(|v| v.map(|x| (x / 1e-5).round() * 1e-5)).collect();
    let truth_of = |e: &m16ib_core::jobs::identify::PayloadEstimate| {
        let i = t.inertia;
        [
            (e.mass, t.mass, e.mass_std),
            (e.com.x, t.com.x, e.com_std.x),
            (e.com.y, t.com.y, e.com_std.y),
            (e.com.z, t.com.z, e.com_std.z),
            (e.inertia[(0, 0)], i[(0, 0)], e.inertia_std[0]),
            (e.inertia[(1, 1)], i[(1, 1)], e.inertia_std[1]),
            (e.inertia[(2, 2)], i[(2, 2)], e.inertia_std[2]),
            (e.inertia[(0, 1)], i[(0, 1)], e.inertia_std[3]),
            (e.inertia[(0, 2)], i[(0, 2)], e.inertia_std[4]),
            (e.inertia[(1, 2)], i[(1, 2)], e.inertia_std[5]),
        ]
    };
    let (mut covered, mut total) = (0, 0);
    for seed in 0..40 {
        let mut rng = Rng(1000 + seed);
        let tau: Vec<_> = clean.iter().map(|v| v + Vector6::from_fn(|_, _| 0.5 * gauss(&mut rng))).collect();
        let e = identify_payload(&bare, &quantised, &qd, &qdd, &tau, &IdentifySpec::default()).unwrap();
        assert!((e.mass - t.mass).abs() < 0.01 * t.mass, "seed {seed}: mass {}", e.mass);
        assert!((e.com - t.com).amax() < 2e-3, "seed {seed}: com {}", e.com);
        assert!((e.inertia - t.inertia).amax() < 0.1 * t.inertia.amax(), "seed {seed}: inertia {}", e.inertia);
        assert!(e.residual_rms.iter().all(|r| (0.4..0.6).contains(r)), "seed {seed}: {:?}", e.residual_rms);
        for (est, truth, sd) in truth_of(&e) {
            total += 1;
            covered += usize::from((est - truth).abs() <= 3.0 * sd);
        }
    }
    assert!(covered as f64 >= 0.97 * total as f64, "the truth within 3σ in {covered} of {total}");
}

#[test]
fn a_motion_that_cannot_identify_the_payload_is_refused_by_name() {
    let bare = Robot::m16ib(0.0);
    let loaded = bare.with_payload(truth());
    // At rest: gravity alone shows the mass and part of the centre of mass, no inertia.
    let q = vec![Vector6::new(0.1, -0.3, 0.2, 0.4, -0.5, 0.3); 200];
    let z = vec![Vector6::zeros(); 200];
    let tau: Vec<_> = q.iter().map(|q| rnea(&loaded, q, &z[0], &z[0])).collect();
    let e = identify_payload(&bare, &q, &z, &z, &tau, &IdentifySpec::default()).unwrap_err().to_string();
    assert!(e.contains("does not excite") && e.contains("I_xx") && e.contains("I_zz"), "{e}");
    // Too few samples, mismatched columns, a bad known mass: named.
    let e = identify_payload(&bare, &q[..2], &z[..2], &z[..2], &tau[..2], &IdentifySpec::default()).unwrap_err();
    assert!(e.to_string().contains("too few"), "{e}");
    let e = identify_payload(&bare, &q, &z[..3], &z, &tau, &IdentifySpec::default()).unwrap_err();
    assert!(e.to_string().contains("one row each"), "{e}");
    let spec = IdentifySpec { known_mass: Some(-1.0), ..Default::default() };
    assert!(identify_payload(&bare, &q, &z, &z, &tau, &spec).unwrap_err().to_string().contains("known-mass"));
}

#[test]
fn torques_of_the_wrong_sign_give_a_result_reported_as_no_real_body() {
    let bare = Robot::m16ib(0.0);
    let loaded = bare.with_payload(truth());
    let [q, qd, qdd] = excitation(&bare, 301, WRIST);
    // The payload's part with its sign flipped: a negative mass.
    let tau: Vec<_> =
        (0..q.len()).map(|k| 2.0 * bare.rnea(&q[k], &qd[k], &qdd[k]) - rnea(&loaded, &q[k], &qd[k], &qdd[k])).collect();
    let e = identify_payload(&bare, &q, &qd, &qdd, &tau, &IdentifySpec::default()).unwrap();
    assert!(!e.physical && e.violations.iter().any(|v| v.starts_with("m > 0")), "{:?}", e.violations);
    assert!((e.mass + 7.0).abs() < 1e-6, "{}", e.mass);
}

/// The payload file `identify` writes reads back as the estimate's payload, bit for bit.
#[test]
fn the_payload_file_reads_back_as_the_estimate() {
    let bare = Robot::m16ib(0.0);
    let loaded = bare.with_payload(truth());
    let [q, qd, qdd] = excitation(&bare, 301, WRIST);
    let tau: Vec<_> = (0..q.len()).map(|k| rnea(&loaded, &q[k], &qd[k], &qdd[k])).collect();
    let e = identify_payload(&bare, &q, &qd, &qdd, &tau, &IdentifySpec::default()).unwrap();
    let text = m16ib_core::jobs::identify::to_json_string(&e, &bare).unwrap();
    let p = m16ib_core::io::payload_file::parse_payload_file(&text).unwrap();
    assert_eq!((p.mass, p.com, p.inertia), (e.mass, e.com, e.inertia));
    // A point mass identified: its inertia's rounding (±1e-16) is not a violation.
    let point = bare.with_payload(Payload::point(2.0).unwrap());
    let tau: Vec<_> = (0..q.len()).map(|k| rnea(&point, &q[k], &qd[k], &qdd[k])).collect();
    let e = identify_payload(&bare, &q, &qd, &qdd, &tau, &IdentifySpec::default()).unwrap();
    assert!(e.physical, "{:?}", e.violations);
    assert!(e.inertia.amax() < 1e-12, "{}", e.inertia);
    let text = m16ib_core::jobs::identify::to_json_string(&e, &bare).unwrap();
    assert!(m16ib_core::io::payload_file::parse_payload_file(&text).is_ok());
}
