//! The excitation for payload identification: a Fourier series that starts and ends at
//! rest, within the limits on every sample, whose rates are the derivatives of its angles,
//! whose condition number is the stacked regressor's (computed here by an SVD) and lower
//! than that of random coefficients of the same basis, and along which the payload is
//! identified from torques of the second formulation.

use m16ib_core::dynamics::rnea::rnea;
use m16ib_core::jobs::excite::{excite, ExciteSpec, RANDOM_DRAWS};
use m16ib_core::jobs::identify::{identify_payload, IdentifySpec};
use m16ib_core::jobs::limits::{Limits, Quantity};
use m16ib_core::{Payload, Robot};
use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};

fn spec(joints: [bool; 6], evaluations: usize) -> ExciteSpec {
    ExciteSpec { joints, evaluations, q0: Vector6::new(0.2, -0.1, 0.3, 0.0, 0.4, 0.0), ..Default::default() }
}

fn wrist() -> [bool; 6] {
    [false, false, false, true, true, true]
}

fn limits(robot: &Robot) -> Limits {
    Limits { qdd_max: [Some(4.0), Some(4.0), Some(5.0), Some(8.0), Some(8.0), Some(10.0)], ..Limits::from_robot(robot) }
}

#[test]
fn the_excitation_starts_and_ends_at_rest_within_every_limit() {
    let robot = Robot::m16ib(0.0);
    let lim = limits(&robot);
    for joints in [wrist(), [true; 6]] {
        let s = spec(joints, 200);
        let e = excite(&robot, &s, &lim).unwrap();
        let tr = &e.traj;
        assert_eq!(tr.len(), 1001);
        assert!((tr.dt - 0.01).abs() < 1e-15 && (tr.t[1000] - 10.0).abs() < 1e-12);
        for k in [0, tr.len() - 1] {
            assert!((tr.q[k] - s.q0).amax() < 1e-12, "{}", tr.q[k]);
            assert!(tr.qd[k].amax() < 1e-12 && tr.qdd[k].amax() < 1e-12, "{} {}", tr.qd[k], tr.qdd[k]);
        }
        let mut reached = 0.0_f64;
        for k in 0..tr.len() {
            for (i, &moves) in joints.iter().enumerate() {
                if !moves {
                    assert!(tr.q[k][i] == s.q0[i] && tr.qd[k][i] == 0.0 && tr.qdd[k][i] == 0.0);
                }
                assert!(tr.q[k][i] >= robot.q_min()[i] && tr.q[k][i] <= robot.q_max()[i]);
                assert!(tr.qd[k][i].abs() <= robot.qd_max()[i]);
                assert!(tr.qdd[k][i].abs() <= lim.qdd_max[i].unwrap());
            }
            let (i, q) = e.binding;
            let used = match q {
                Quantity::Angle => {
                    (tr.q[k][i] - s.q0[i])
                        / if tr.q[k][i] > s.q0[i] { robot.q_max()[i] - s.q0[i] } else { robot.q_min()[i] - s.q0[i] }
                }
                Quantity::Speed => tr.qd[k][i].abs() / robot.qd_max()[i],
                Quantity::Acceleration => tr.qdd[k][i].abs() / lim.qdd_max[i].unwrap(),
                Quantity::Torque => unreachable!("the excitation is not scaled to torques"),
            };
            reached = reached.max(used);
        }
        // The binding limit is reached to the margin (the largest scale is taken).
        assert!((reached - 0.99).abs() < 1e-9, "{reached}");
        // The offset θ_i,0 and the coefficients give the samples (the series written out here).
        let w = std::f64::consts::TAU / s.period;
        for k in [137, 500, 863] {
            let t = tr.t[k];
            let q = Vector6::from_fn(|i, _| {
                e.offset[i]
                    + (0..s.harmonics)
                        .map(|l| {
                            let wl = w * (l + 1) as f64;
                            e.a[l][i] / wl * (wl * t).sin() - e.b[l][i] / wl * (wl * t).cos()
                        })
                        .sum::<f64>()
            });
            assert!((q - tr.q[k]).amax() < 1e-12, "{q} {}", tr.q[k]);
        }
    }
}

#[test]
fn the_rates_are_the_derivatives_of_the_angles() {
    let robot = Robot::m16ib(0.0);
    let e = excite(&robot, &spec([true; 6], 50), &limits(&robot)).unwrap();
    let tr = &e.traj;
    let h = tr.dt;
    let w = std::f64::consts::TAU / 10.0;
    // Central differences err by at most h²/6 times the third derivative's largest value;
    // bounds of θ⁽³⁾ and θ⁽⁴⁾ from the coefficients: Σ_l (ω_f·l)^p·(|a_l| + |b_l|).
    let bound =
        |p: i32| (0..e.a.len()).map(|l| (w * (l + 1) as f64).powi(p) * (e.a[l].amax() + e.b[l].amax())).sum::<f64>();
    let (d3, d4) = (bound(2), bound(3));
    let mut worst = 0.0_f64;
    for k in 1..tr.len() - 1 {
        let qd = (tr.q[k + 1] - tr.q[k - 1]) / (2.0 * h);
        let qdd = (tr.qd[k + 1] - tr.qd[k - 1]) / (2.0 * h);
        assert!((qd - tr.qd[k]).amax() <= h * h / 6.0 * d3 + 1e-12, "{k}: {}", (qd - tr.qd[k]).amax());
        assert!((qdd - tr.qdd[k]).amax() <= h * h / 6.0 * d4 + 1e-12, "{k}: {}", (qdd - tr.qdd[k]).amax());
        worst = worst.max((qd - tr.qd[k]).amax());
    }
    // … and the bound is tight enough to catch a wrong factor.
    assert!(worst > 0.1 * h * h / 6.0 * d3, "{worst} vs {}", h * h / 6.0 * d3);
}

#[test]
fn the_condition_number_is_the_stacked_regressors_and_beats_random_coefficients() {
    let robot = Robot::m16ib(0.0);
    for joints in [wrist(), [true; 6]] {
        let e = excite(&robot, &spec(joints, 600), &limits(&robot)).unwrap();
        let tr = &e.traj;
        let mut y = DMatrix::zeros(6 * tr.len(), 10);
        for k in 0..tr.len() {
            let yk = robot.payload_regressor(&tr.q[k], &tr.qd[k], &tr.qdd[k]);
            y.view_mut((6 * k, 0), (6, 10)).copy_from(&yk);
        }
        let sv = y.singular_values();
        let svd_condition = sv.max() / sv.min();
        assert!((e.condition_number / svd_condition - 1.0).abs() < 1e-6, "{} vs {svd_condition}", e.condition_number);
        let random = &e.random_condition_numbers;
        assert_eq!(random.len(), RANDOM_DRAWS);
        assert!(random.windows(2).all(|w| w[0] <= w[1]));
        // Better than every random draw of the same basis and limits, and by a margin on the median.
        assert!(e.condition_number < random[0], "{} vs best random {}", e.condition_number, random[0]);
        assert!(e.condition_number < 0.7 * e.random_median(), "{} vs {}", e.condition_number, e.random_median());
        assert_eq!(e.evaluations, 600);
    }
}

#[test]
fn the_seed_makes_the_motion() {
    let robot = Robot::m16ib(0.0);
    let lim = limits(&robot);
    let a = excite(&robot, &spec(wrist(), 100), &lim).unwrap();
    assert_eq!(a, excite(&robot, &spec(wrist(), 100), &lim).unwrap());
    let b = excite(&robot, &ExciteSpec { seed: 2, ..spec(wrist(), 100) }, &lim).unwrap();
    assert_ne!(a.traj.q, b.traj.q);
}

#[test]
fn the_payload_is_identified_along_the_excitation() {
    let bare = Robot::m16ib(0.0);
    let inertia = Matrix3::new(0.08, 0.01, -0.005, 0.01, 0.06, 0.004, -0.005, 0.004, 0.05);
    let truth = Payload::new(7.0, Vector3::new(0.05, -0.02, 0.12), inertia).unwrap();
    let loaded = bare.with_payload(truth);
    let e = excite(&bare, &spec(wrist(), 400), &limits(&bare)).unwrap();
    let tr = &e.traj;
    let tau: Vec<_> = (0..tr.len()).map(|k| rnea(&loaded, &tr.q[k], &tr.qd[k], &tr.qdd[k])).collect();
    let est = identify_payload(&bare, &tr.q, &tr.qd, &tr.qdd, &tau, &IdentifySpec::default()).unwrap();
    assert!((est.mass - 7.0).abs() < 1e-8 * 7.0, "{}", est.mass);
    assert!((est.com - truth.com).amax() < 1e-8 * truth.com.amax(), "{}", est.com);
    assert!((est.inertia - truth.inertia).amax() < 1e-8 * truth.inertia.amax(), "{}", est.inertia);
    // identify reports the same condition number of the same samples.
    assert!((est.condition_number / e.condition_number - 1.0).abs() < 1e-9);
}

#[test]
fn bad_specifications_are_refused_by_name() {
    let robot = Robot::m16ib(0.0);
    let lim = Limits::from_robot(&robot);
    let refused = |s: ExciteSpec, name: &str| {
        let e = excite(&robot, &s, &lim).unwrap_err().to_string();
        assert!(e.contains(name), "{e} does not name {name}");
    };
    let d = ExciteSpec::default;
    refused(ExciteSpec { harmonics: 1, ..d() }, "harmonics");
    refused(ExciteSpec { harmonics: 21, ..d() }, "harmonics");
    refused(ExciteSpec { period: f64::NAN, ..d() }, "period");
    refused(ExciteSpec { period: -1.0, ..d() }, "period");
    refused(ExciteSpec { dt: 0.5, ..d() }, "dt");
    refused(ExciteSpec { dt: 1e-9, ..d() }, "dt");
    refused(ExciteSpec { joints: [false; 6], ..d() }, "joints");
    refused(ExciteSpec { q0: Vector6::new(0.0, 0.0, 0.0, 0.0, 3.0, 0.0), ..d() }, "q0");
    refused(ExciteSpec { q0: Vector6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0), ..d() }, "q0");
    let unbounded = Limits { qd_max: [None; 6], q_max: [None; 6], ..lim };
    let e = excite(&robot, &d(), &unbounded).unwrap_err().to_string();
    assert!(e.contains("limits") && e.contains("joint 4"), "{e}");
}
