//! A payload with a centre-of-mass offset and an inertia (docs/robots.md's 0.1 m
//! cube of 2 kg hanging 0.05 m below the flange) against formulas written
//! here from forward kinematics alone: its static torques are those of a
//! point mass at its centre of mass, τ_j = (z_j × (c − O_j)) · m g_up, and its
//! inertia only adds J_ωᵀ R I Rᵀ J_ω θ̈; and the whole against the Lagrangian
//! reference. Then the physical-consistency check of inertias.

use m16ib_checks::{lagrange_torque, Rng};
use m16ib_core::model::inertia::{physical_violations, Inertial};
use m16ib_core::{kinematics::fk, Payload, Robot, NJ};
use nalgebra::{Matrix3, Matrix3x6, Rotation3, Vector3, Vector6};

/// The cube of docs/robots.md: side 0.1 m, 2 kg, centre 0.05 m along z of F_7, I = m a²/6 · 1.
fn cube() -> Payload {
    let i = 2.0 * 0.1 * 0.1 / 6.0;
    Payload::new(2.0, Vector3::new(0.0, 0.0, 0.05), Matrix3::from_diagonal_element(i)).unwrap()
}

fn close(a: &Vector6<f64>, b: &Vector6<f64>, rel: f64) -> bool {
    (a - b).amax() <= rel * (1.0 + b.amax())
}

#[test]
fn static_torques_of_the_cube_are_a_point_mass_at_its_centre() {
    let (bare, loaded) = (Robot::m16ib(0.0), Robot::m16ib_with_payload(cube()));
    let mut rng = Rng(17);
    for _ in 0..50 {
        let q = rng.joints(&bare, 0.9);
        let f = fk::frames(&bare, &q);
        let c = f[NJ].translation.vector + f[NJ].rotation * cube().com;
        let weight = Vector3::new(0.0, 0.0, 2.0 * 9.81); // m g, upwards: what the motors hold
        let by_formula = Vector6::from_fn(|j, _| {
            let (z, o) = (f[j].rotation * Vector3::z(), f[j].translation.vector);
            z.cross(&(c - o)).dot(&weight)
        });
        let z6 = Vector6::zeros();
        let delta = loaded.rnea(&q, &z6, &z6) - bare.rnea(&q, &z6, &z6);
        assert!(close(&delta, &by_formula, 1e-12), "{delta} vs {by_formula}");
        assert!(close(&(loaded.gravity_torques(&q) - bare.gravity_torques(&q)), &by_formula, 1e-12));
    }
}

#[test]
fn the_cube_inertia_acts_only_through_the_acceleration() {
    let point = Payload::new(2.0, cube().com, Matrix3::zeros()).unwrap();
    let (at_com, loaded) = (Robot::m16ib_with_payload(point), Robot::m16ib_with_payload(cube()));
    let mut rng = Rng(18);
    for _ in 0..50 {
        let (q, qdd) = (rng.joints(&at_com, 0.9), rng.vector6(5.0));
        let f = fk::frames(&at_com, &q);
        let jw = Matrix3x6::from_fn(|r, j| (f[j].rotation * Vector3::z())[r]);
        let r7 = f[NJ].rotation.matrix();
        let expected = jw.transpose() * (r7 * cube().inertia * r7.transpose()) * jw * qdd;
        let z6 = Vector6::zeros();
        let delta = loaded.rnea(&q, &z6, &qdd) - at_com.rnea(&q, &z6, &qdd);
        assert!(close(&delta, &expected, 1e-12), "{delta} vs {expected}");
        assert!(close(&loaded.gravity_torques(&q), &at_com.gravity_torques(&q), 1e-12));
    }
}

#[test]
fn the_cube_in_motion_matches_the_lagrangian_reference() {
    let robot = Robot::m16ib_with_payload(cube());
    let mut rng = Rng(19);
    for _ in 0..20 {
        let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        let (tau, reference) = (robot.rnea(&q, &qd, &qdd), lagrange_torque(&robot, &q, &qd, &qdd));
        assert!(close(&tau, &reference, 1e-7), "{tau} vs {reference}");
    }
}

fn body(diag: [f64; 3]) -> Inertial {
    Inertial { mass: 1.0, rho: Vector3::zeros(), inertia: Matrix3::from_diagonal(&Vector3::from(diag)) }
}

fn rules(b: &Inertial) -> Vec<String> {
    physical_violations("b", b).into_iter().map(|v| v.rule).collect::<Vec<_>>()
}

#[test]
fn physical_bodies_pass_the_inertia_checks() {
    assert!(Robot::m16ib(2.0).inertia_violations().is_empty());
    assert!(Robot::m16ib_with_payload(cube()).inertia_violations().is_empty());
    // A point mass, a thin rod and a flat plate sit on the boundary; rounded to 6 digits they still pass.
    for d in [[0.0; 3], [0.1, 0.1, 0.0], [1.0 / 3.0, 2.0 / 3.0, 1.0], [0.333333, 0.666667, 1.0]] {
        assert!(rules(&body(d)).is_empty(), "{d:?}");
    }
    // Any rotation of a valid tensor is valid.
    let r = Rotation3::from_euler_angles(0.3, -1.2, 2.1).into_inner();
    let b = body([0.2, 0.5, 0.6]);
    assert!(rules(&Inertial { inertia: r * b.inertia * r.transpose(), ..b }).is_empty());
}

#[test]
fn non_physical_inertias_are_named_with_the_inequality_and_the_numbers() {
    // Ixx + Iyy < Izz by 0.2 kg·m²: far beyond the tolerance 1e-6·tr I + 1e-12 m²·m (m = 1 kg).
    let v = physical_violations("link 'link_2'", &body([0.1, 0.2, 0.5]));
    assert_eq!(v.len(), 1);
    let text = v[0].to_string();
    assert!(text.starts_with("link 'link_2': inertia violates I_xx + I_yy ≥ I_zz: "), "{text}");
    assert!(text.contains("0.1 + 0.2 = 0.3 < 0.5 kg·m² (tolerance 0.000000800001)"), "{text}");
    // Another permutation.
    assert_eq!(rules(&body([0.7, 0.2, 0.3])), ["I_yy + I_zz ≥ I_xx"]);
    // Just outside the tolerance (1e-6 · tr I = 1.3e-6) fails, just inside passes.
    assert_eq!(rules(&body([0.3, 0.35, 0.65 + 2e-6])), ["I_xx + I_yy ≥ I_zz"]);
    assert!(rules(&body([0.3, 0.35, 0.65 + 1e-6])).is_empty());
    // In these axes every diagonal passes, but the principal moments (0.1, 0.2, 0.5) do not:
    // diag(0.1, 0.2, 0.5) turned 45° about x has the diagonal 0.1, 0.35, 0.35.
    let r = Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_4).into_inner();
    let turned = Inertial { inertia: r * body([0.1, 0.2, 0.5]).inertia * r.transpose(), ..body([0.0; 3]) };
    assert_eq!(rules(&turned), ["I_1 + I_2 ≥ I_3"]);
    // A negative eigenvalue with a passing diagonal: not positive semidefinite.
    let mut indefinite = body([1.0, 1.0, 1.0]);
    indefinite.inertia[(0, 1)] = 1.5;
    indefinite.inertia[(1, 0)] = 1.5;
    assert!(rules(&indefinite).contains(&"positive semidefinite".to_string()));
    // A negative mass and an asymmetric tensor.
    assert_eq!(rules(&Inertial { mass: -1.0, ..body([0.1, 0.1, 0.1]) }), ["mass ≥ 0"]);
    let mut skew = body([0.1, 0.1, 0.1]);
    skew.inertia[(0, 2)] = 0.01;
    assert_eq!(rules(&skew), ["symmetric"]);
}

#[test]
fn a_robot_names_the_member_that_is_not_physical() {
    // The payload's tensor is checked like a link's (a link's names come from the robot).
    let bad = Payload::new(1.0, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.5))).unwrap();
    let v = Robot::m16ib_with_payload(bad).inertia_violations();
    assert_eq!(v.len(), 1);
    assert_eq!((v[0].body.as_str(), v[0].rule.as_str()), ("payload", "I_xx + I_yy ≥ I_zz"));
}
