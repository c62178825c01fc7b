//! The built-in robots: the registry, the M-16iB preset through the
//! validating constructor, its documented panics, and the shared glue of
//! the CLI and Python (direction, added point mass).

use m16ib_core::model::presets::{self, m16ib};
use m16ib_core::timing::path::LinePath;
use m16ib_core::{Inertial, JointLimits, Payload, Robot, NJ};
use nalgebra::{Matrix3, Vector3, Vector6};

#[test]
fn the_registry_finds_the_m16ib_and_makes_it_the_default() {
    let p = presets::find("m16ib").expect("m16ib is registered");
    assert_eq!(presets::default_preset().name, "m16ib");
    assert!(presets::find("ur5").is_none());
    let payload = Payload::point(2.0).unwrap();
    assert_eq!((p.robot)(payload), Robot::m16ib(2.0));
    assert_eq!(Robot::m16ib(2.0).names().robot, "m16ib");
    assert_eq!(presets::title(&Robot::m16ib(2.0)), p.title);
}

#[test]
fn the_preset_passes_the_checks_of_from_dh() {
    let deg = |d: f64| d.to_radians();
    let limits = JointLimits {
        q_min: m16ib::RANGE_DEG.map(|d| -deg(d)),
        q_max: m16ib::RANGE_DEG.map(deg),
        qd_max: m16ib::SPEED_DEG_S.map(deg),
    };
    let links = m16ib::LINKS.map(|(mass, rho, i)| Inertial {
        mass,
        rho: Vector3::from(rho),
        inertia: Matrix3::from_diagonal(&Vector3::from(i)),
    });
    let checked =
        Robot::from_dh(m16ib::DH, limits, links, Payload::point(2.0).unwrap(), Vector3::new(0.0, 0.0, -9.81)).unwrap();
    let preset = Robot::m16ib(2.0);
    assert_eq!(checked.kinematics(), preset.kinematics());
    assert_eq!(checked.members(), preset.members());
    assert_eq!(checked.limits(), preset.limits());
    assert_eq!(m16ib_core::kernels::bodies(&checked), m16ib_core::kernels::bodies(&preset));
    assert!(preset.rnea_is_specialised());
    assert_eq!(preset.total_mass(), 111.0);
}

#[test]
#[should_panic(expected = "payload_kg = -1")]
fn a_negative_payload_panics_naming_the_argument() {
    let _ = Robot::m16ib(-1.0);
}

#[test]
#[should_panic(expected = "payload_kg = NaN")]
fn a_nan_payload_panics_naming_the_argument() {
    let _ = Robot::m16ib(f64::NAN);
}

#[test]
fn the_annex_start_guess_is_off_the_path() {
    // docs/annex-defects.md §7: FK(t0) = [−0.1876, 0.5691, 0.3924] m, computed from the Annex's DH table.
    let p = Robot::m16ib(2.0).fk(&Vector6::from(m16ib::REPORT_Q0)).translation.vector;
    assert!((p - Vector3::new(-0.1876, 0.5691, 0.3924)).amax() < 1e-4, "{p}");
    assert!((p - m16ib::report_start()).norm() > 0.03);
}

#[test]
fn an_added_point_mass_is_the_preset_with_that_payload() {
    assert_eq!(Robot::m16ib(0.0).with_point_mass(2.0).unwrap(), Robot::m16ib(2.0));
    let offset = Payload::new(1.0, Vector3::new(0.0, 0.0, 0.1), Matrix3::from_diagonal_element(0.01)).unwrap();
    let r = Robot::m16ib_with_payload(offset).with_point_mass(1.0).unwrap();
    let p = r.payload();
    assert_eq!(p.mass, 2.0);
    assert!((p.com - Vector3::new(0.0, 0.0, 0.05)).norm() < 1e-15);
    // Parallel axis about the common centre: 0.01 + 2 · 1 kg · (0.05 m)² about x and y.
    assert!((p.inertia[(0, 0)] - 0.015).abs() < 1e-15 && (p.inertia[(2, 2)] - 0.01).abs() < 1e-15);
    assert!(Robot::m16ib(0.0).with_point_mass(-1.0).is_err());
    assert!(Robot::m16ib(0.0).with_point_mass(f64::INFINITY).is_err());
}

#[test]
fn directions_are_normalised_without_overflow() {
    let d = LinePath::unit_direction([1e200, 1e200, 0.0]).unwrap();
    assert!((d - Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt()).amax() < 1e-15);
    let tiny = LinePath::unit_direction([0.0, 0.0, 1e-300]).unwrap();
    assert_eq!(tiny, Vector3::z());
    for bad in [[0.0; 3], [f64::NAN, 0.0, 1.0], [f64::INFINITY, 0.0, 0.0]] {
        let e = LinePath::unit_direction(bad).unwrap_err().to_string();
        assert!(e.contains("direction"), "{e}");
    }
    assert_eq!(NJ, 6);
}
