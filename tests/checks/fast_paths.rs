//! The fast paths equal the plain implementations (the test oracles) to 1e-12 relative.

use m16ib_checks::{skewed_dh_parts, Rng};
use m16ib_core::dynamics::rnea::rnea;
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
    let (dh, links) = skewed_dh_parts();
    let skew = Robot::from_dh(dh, base.limits(), links, base.payload(), base.gravity()).unwrap();
    let offset = Robot::from_dh(*base.dh().unwrap(), base.limits(), links, payload, base.gravity()).unwrap();
    assert!(Robot::m16ib(2.0).with_payload(payload).rnea_is_specialised());
    assert!(!skew.rnea_is_specialised() && !offset.rnea_is_specialised());
    // Rotor inertias (N²·J_m) on the specialised and on the general code: every public
    // RNEA includes them, as the report form does.
    let armature = [1.0, 2.0, 0.5, 0.1, 0.1, 0.05];
    let (base_rotors, skew_rotors) = (base.with_armature(armature).unwrap(), skew.with_armature(armature).unwrap());
    vec![base.clone(), Robot::m16ib(0.0), base.with_payload(payload), skew, offset, base_rotors, skew_rotors]
}

#[test]
fn fast_rnea_equals_the_report_recursion() {
    let mut rng = Rng(21);
    for robot in robots() {
        for _ in 0..2000 {
            let (q, qd, qdd) = (rng.vector6(7.0), rng.vector6(3.0), rng.vector6(10.0));
            let reference = rnea(&robot, &q, &qd, &qdd);
            let tau = robot.rnea(&q, &qd, &qdd);
            assert!(rel(&tau, &reference) < 1e-12, "{tau} vs {reference}");
        }
    }
}

#[test]
fn fk_frames_equal_the_product_of_dh_transforms() {
    use m16ib_core::kinematics::fk::frames;
    use m16ib_core::math::pose::{pose, Pose};
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(22);
    for _ in 0..500 {
        let q = rng.vector6(7.0);
        let mut f = Pose::identity();
        let fast = frames(&robot, &q);
        for i in 0..6 {
            let (qi, ai) = robot.dh().unwrap()[i].transform(q[i]);
            f *= pose(qi, ai);
            let d = fast[i + 1].to_homogeneous() - f.to_homogeneous();
            assert!(d.amax() < 1e-14, "frame {}: {}", i + 2, d.amax());
        }
    }
}

#[test]
fn batch_rnea_equals_one_state_at_a_time() {
    use m16ib_core::dynamics::batch::{rnea_batch, PARALLEL_THRESHOLD};
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(23);
    for n in [0, 1, 7, PARALLEL_THRESHOLD + 13] {
        let mut draw = |a: f64| (0..6 * n).map(|_| rng.range(-a, a)).collect::<Vec<f64>>();
        let (mut q, qd, qdd) = (draw(3.0), draw(2.0), draw(5.0));
        if n > 7 {
            // Angles beyond the sin/cos kernel's range in one lane of a SIMD block.
            q[6 * 5 + 2] = 2.5e5;
        }
        for threads in [1, 2, 0] {
            let mut tau = vec![f64::NAN; 6 * n];
            rnea_batch(&robot, &q, &qd, &qdd, &mut tau, threads).unwrap();
            for k in 0..n {
                let row = |x: &[f64]| Vector6::from_column_slice(&x[6 * k..6 * k + 6]);
                assert_eq!(row(&tau), robot.rnea(&row(&q), &row(&qd), &row(&qdd)), "state {k} of {n}");
            }
        }
    }
}

#[test]
fn batch_rnea_names_a_mismatched_argument() {
    use m16ib_core::{dynamics::batch::rnea_batch, Error};
    let robot = Robot::m16ib(2.0);
    let (q, short) = (vec![0.0; 12], vec![0.0; 6]);
    let mut tau = vec![0.0; 12];
    let name = |r: Result<(), Error>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(rnea_batch(&robot, &q[..7], &q[..7], &q[..7], &mut tau[..7], 1)), "q");
    assert_eq!(name(rnea_batch(&robot, &q, &short, &q, &mut tau, 1)), "qd");
    assert_eq!(name(rnea_batch(&robot, &q, &q, &short, &mut tau, 1)), "qdd");
    assert_eq!(name(rnea_batch(&robot, &q, &q, &q, &mut tau[..6], 1)), "tau");
}

/// Every lane width of the SIMD recursion gives each state the bits of the
/// one-state recursion, on the plain (unfused) arithmetic that any processor runs.
#[test]
fn simd_lanes_equal_the_one_state_recursion() {
    use m16ib_core::kernels::{bodies, rnea_generic, Lanes, Real};
    fn check<const N: usize>(robot: &Robot, rng: &mut Rng)
    where
        Lanes<N>: Real,
    {
        let mut draw =
            |a: f64| -> [Lanes<N>; 6] { std::array::from_fn(|_| Lanes(std::array::from_fn(|_| rng.range(-a, a)))) };
        let (mut q, qd, qdd) = (draw(7.0), draw(3.0), draw(10.0));
        q[4].0[N - 1] = -3e5; // beyond the sin/cos kernel's range in the last lane
        let t = rnea_generic(bodies(robot), &q, &qd, &qdd);
        for l in 0..N {
            let lane = |x: &[Lanes<N>; 6]| -> [f64; 6] { std::array::from_fn(|j| x[j].0[l]) };
            let one = rnea_generic(bodies(robot), &lane(&q), &lane(&qd), &lane(&qdd));
            assert_eq!(std::array::from_fn::<f64, 6, _>(|j| t[j].0[l]), one, "lane {l} of {N}");
        }
    }
    let mut rng = Rng(24);
    for robot in robots() {
        for _ in 0..50 {
            check::<2>(&robot, &mut rng);
            check::<4>(&robot, &mut rng);
            check::<8>(&robot, &mut rng);
        }
    }
}
