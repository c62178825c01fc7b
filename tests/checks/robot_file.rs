//! DH robot files and tables: the shipped `examples/robots/m16ib.json`
//! against the built-in preset, the two conventions against each other (one
//! arm written both ways, converted here by hand, opposite to the code's
//! direction), joint offsets against shifted joint angles, and the modified
//! convention's FK against the product of its matrices.

use std::path::Path;

use m16ib_checks::{lagrange_torque, Rng};
use m16ib_core::io::robot_file::read_robot_file;
use m16ib_core::model::dh_table::{DhConvention, DhJoint};
use m16ib_core::{Inertial, Names, Payload, Robot, NJ};
use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3, Vector6};

fn close(a: &Vector6<f64>, b: &Vector6<f64>, rel: f64) -> bool {
    (a - b).amax() <= rel * (1.0 + b.amax())
}

fn example() -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/robots/m16ib.json");
    read_robot_file(&path).unwrap().robot(Payload::point(2.0).unwrap()).unwrap()
}

#[test]
fn the_shipped_m16ib_file_is_the_built_in_robot() {
    let (file, preset) = (example(), Robot::m16ib(2.0));
    assert_eq!(file.limits(), preset.limits());
    assert_eq!(file.names(), preset.names());
    assert_eq!(file.dh(), preset.dh(), "the same DH rows, twists exactly ±90°");
    assert!(file.rnea_is_specialised(), "the file's robot takes the M-16iB's fast path");
    let mut rng = Rng(31);
    for _ in 0..50 {
        let (q, qd, qdd) = (rng.joints(&preset, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        let (a, b) = (file.rnea(&q, &qd, &qdd), preset.rnea(&q, &qd, &qdd));
        assert!(close(&a, &b, 1e-12), "{a} vs {b}");
        assert!((file.mass_matrix(&q) - preset.mass_matrix(&q)).amax() < 1e-12);
    }
}

/// A DH arm without special structure: the M-16iB's lengths, other twists,
/// centres of mass off the axes, full inertia tensors (standard convention, link-frame CoM).
fn skewed_standard() -> [DhJoint; NJ] {
    let m = Robot::m16ib(0.0);
    let rows = m.dh().unwrap();
    let twist = [0.3, -1.1, 2.0, 0.4, 0.7, 0.0];
    let mut rng = Rng(7);
    std::array::from_fn(|i| {
        let i_c = Matrix3::from_diagonal(&Vector3::new(0.3, 0.4, 0.5));
        let r = Rotation3::from_euler_angles(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        DhJoint {
            a: rows[i].a,
            d: rows[i].b + 0.01 * i as f64,
            alpha: twist[i],
            offset: 0.0,
            q_min: m.q_min()[i],
            q_max: m.q_max()[i],
            qd_max: m.qd_max()[i],
            link: Inertial {
                mass: 1.0 + i as f64,
                rho: Vector3::new(rng.range(-0.1, 0.1), rng.range(-0.1, 0.1), rng.range(-0.1, 0.1)),
                inertia: r * i_c * r.transpose(),
            },
        }
    })
}

/// The same arm in Craig's convention: row i holds (a_{i−1}, α_{i−1}, d_i); link i's
/// frame {i}_mod = {i}_std Tx(−a_i) Rx(−α_i), so c_mod = Rx(α_i) c_std + (a_i, 0, 0), I_mod = Rx I Rxᵀ.
/// (The flange agrees when a_6 = α_6 = 0.)
fn as_modified(std: &[DhJoint; NJ]) -> [DhJoint; NJ] {
    std::array::from_fn(|i| {
        let (a_prev, alpha_prev) = if i == 0 { (0.0, 0.0) } else { (std[i - 1].a, std[i - 1].alpha) };
        let rx = *Rotation3::from_axis_angle(&Vector3::x_axis(), std[i].alpha).matrix();
        let l = std[i].link;
        DhJoint {
            a: a_prev,
            alpha: alpha_prev,
            link: Inertial {
                rho: rx * l.rho + Vector3::new(std[i].a, 0.0, 0.0),
                inertia: rx * l.inertia * rx.transpose(),
                ..l
            },
            ..std[i]
        }
    })
}

fn robot(c: DhConvention, j: &[DhJoint; NJ]) -> Robot {
    Robot::from_dh_table(c, j, Payload::point(1.5).unwrap(), Vector3::new(0.0, 0.0, -9.81), Names::default()).unwrap()
}

#[test]
fn one_arm_in_both_conventions_has_the_same_kinematics_and_torques() {
    let mut std = skewed_standard();
    std[5].a = 0.0;
    let (a, b) = (robot(DhConvention::Standard, &std), robot(DhConvention::Modified, &as_modified(&std)));
    let mut rng = Rng(32);
    for _ in 0..50 {
        let (q, qd, qdd) = (rng.joints(&a, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        assert!((a.fk(&q).to_homogeneous() - b.fk(&q).to_homogeneous()).amax() < 1e-12);
        let (ta, tb) = (a.rnea(&q, &qd, &qdd), b.rnea(&q, &qd, &qdd));
        assert!(close(&ta, &tb, 1e-11), "{ta} vs {tb}");
        assert!(close(&tb, &lagrange_torque(&b, &q, &qd, &qdd), 1e-7));
    }
}

#[test]
fn the_modified_fk_is_the_product_of_craigs_matrices() {
    let mut j = as_modified(&skewed_standard());
    for (k, x) in j.iter_mut().enumerate() {
        x.offset = 0.1 * k as f64 - 0.2;
    }
    let r = robot(DhConvention::Modified, &j);
    let h = |rot: Matrix3<f64>, t: Vector3<f64>| {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
        m
    };
    let rot =
        |axis: Vector3<f64>, t: f64| *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), t).matrix();
    let mut rng = Rng(33);
    for _ in 0..20 {
        let q = rng.joints(&r, 0.9);
        let mut t = Matrix4::identity();
        for i in 0..NJ {
            t = t
                * h(rot(Vector3::x(), j[i].alpha), Vector3::zeros())
                * h(Matrix3::identity(), Vector3::new(j[i].a, 0.0, 0.0))
                * h(rot(Vector3::z(), q[i] + j[i].offset), Vector3::zeros())
                * h(Matrix3::identity(), Vector3::new(0.0, 0.0, j[i].d));
        }
        assert!((r.fk(&q).to_homogeneous() - t).amax() < 1e-12);
    }
}

#[test]
fn a_joint_offset_is_a_shift_of_the_joint_angle() {
    let plain = skewed_standard();
    let off = [0.3, -0.5, 1.0, 0.0, 0.2, -1.3];
    let shifted: [DhJoint; NJ] = std::array::from_fn(|i| DhJoint { offset: off[i], ..plain[i] });
    for c in [DhConvention::Standard, DhConvention::Modified] {
        let (a, b) = (robot(c, &plain), robot(c, &shifted));
        let mut rng = Rng(34);
        for _ in 0..20 {
            let (q, qd, qdd) = (rng.joints(&a, 0.5), rng.vector6(2.0), rng.vector6(5.0));
            let q_off = q + Vector6::from(off);
            assert!((a.fk(&q_off).to_homogeneous() - b.fk(&q).to_homogeneous()).amax() < 1e-12);
            assert!(close(&a.rnea(&q_off, &qd, &qdd), &b.rnea(&q, &qd, &qdd), 1e-11));
        }
    }
}
