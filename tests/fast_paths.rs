//! The fast paths equal the plain implementations (the test oracles) to 1e-12 relative.

use m16ib_checks::Rng;
use m16ib_core::rnea::rnea;
use m16ib_core::rnea_fast::DhDynamics;
use m16ib_core::{Payload, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};

fn rel(a: &Vector6<f64>, b: &Vector6<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1e-300)
}

fn robots() -> Vec<Robot> {
    let payload = Payload::new(
        4.0,
        Vector3::new(0.03, -0.02, 0.08),
        Matrix3::new(0.05, 0.002, -0.001, 0.002, 0.04, 0.003, -0.001, 0.003, 0.02),
    )
    .unwrap();
    // Other twists and a link 5 with mass off its axis exercise the general code.
    let base = Robot::m16ib(2.0);
    let mut dh = *base.dh();
    for (row, alpha) in dh.iter_mut().zip([0.3, -1.1, 2.0, 0.0, 0.7, -0.2]) {
        row.alpha = alpha;
    }
    let mut links: [m16ib_core::Inertial; 6] = std::array::from_fn(|i| base.members()[i]);
    links[4].rho = Vector3::new(0.01, 0.02, -0.03);
    let skew = Robot::from_dh(dh, base.limits(), links, base.payload(), base.gravity()).unwrap();
    let offset = Robot::from_dh(*base.dh(), base.limits(), links, payload, base.gravity()).unwrap();
    assert!(Robot::m16ib(2.0).with_payload(payload).rnea_is_specialised());
    assert!(!skew.rnea_is_specialised() && !offset.rnea_is_specialised());
    vec![base.clone(), Robot::m16ib(0.0), base.with_payload(payload), skew, offset]
}

#[test]
fn fast_rnea_equals_the_report_recursion() {
    let mut rng = Rng(21);
    for robot in robots() {
        let fast = DhDynamics::new(&robot);
        for _ in 0..2000 {
            let (q, qd, qdd) = (rng.vector6(7.0), rng.vector6(3.0), rng.vector6(10.0));
            let reference = rnea(&robot, &q, &qd, &qdd);
            for tau in [fast.rnea(&q, &qd, &qdd), robot.rnea(&q, &qd, &qdd)] {
                assert!(rel(&tau, &reference) < 1e-12, "{tau} vs {reference}");
            }
        }
    }
}
