//! criterion benchmarks of identification and ROS 2 bags: `cargo bench --bench identification`.
//! Each figure beside a reference of the same run: the identification against the regressor
//! calls it makes, the bag reader and writer against the CSV writer of the same motion.

use criterion::{criterion_group, criterion_main, Criterion};
use m16ib_core::jobs::dynamics::{dynamics, SampleRates};
use m16ib_core::jobs::excite::{excite, ExciteSpec};
use m16ib_core::jobs::identify::{identify_payload, IdentifySpec};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::limits::Limits;
use m16ib_core::{io::csv, io::urdf_export::to_urdf_string, Payload, Robot};
use m16ib_ros2::{parse_bag, to_ros2_mcap, BagSpec};
use nalgebra::{Matrix3, Vector3};
use std::hint::black_box;

fn identification(c: &mut Criterion) {
    let bare = Robot::m16ib(0.0);
    let limits = Limits::from_robot(&bare);
    let spec = ExciteSpec::default();
    let e = excite(&bare, &spec, &limits).unwrap();
    let inertia = Matrix3::new(0.08, 0.01, -0.005, 0.01, 0.06, 0.004, -0.005, 0.004, 0.05);
    let loaded = bare.with_payload(Payload::new(7.0, Vector3::new(0.05, -0.02, 0.12), inertia).unwrap());
    let t = dynamics(&loaded, &e.traj, SampleRates::Given).unwrap();
    let n = t.len();
    // The reference: the 1001 payload regressors and model torques the identification needs.
    c.bench_function("payload_regressor + rnea, 1001 samples (the reference)", |b| {
        b.iter(|| {
            (0..n)
                .map(|k| {
                    bare.payload_regressor(&t.q[k], &t.qd[k], &t.qdd[k])[(1, 0)]
                        + bare.rnea(&t.q[k], &t.qd[k], &t.qdd[k])[1]
                })
                .sum::<f64>()
        })
    });
    c.bench_function("identify_payload, 1001 samples", |b| {
        b.iter(|| identify_payload(&bare, &t.q, &t.qd, &t.qdd, black_box(&t.tau), &IdentifySpec::default()).unwrap())
    });
    c.bench_function("excite (default: wrist, 5 harmonics, 1500 evaluations)", |b| {
        b.iter(|| excite(&bare, black_box(&spec), &limits).unwrap())
    });
}

fn bags(c: &mut Criterion) {
    let robot = Robot::m16ib(2.0);
    let traj = lift(&robot, &LiftSpec::default()).unwrap();
    let joints = robot.names().joints.clone();
    let urdf = to_urdf_string(&robot);
    let bag = to_ros2_mcap(&traj, &joints, &urdf, "lift.ros2.mcap").unwrap();
    c.bench_function("to_csv_string (the lift, the reference)", |b| b.iter(|| csv::to_csv_string(black_box(&traj))));
    c.bench_function("to_ros2_mcap (the lift)", |b| {
        b.iter(|| to_ros2_mcap(black_box(&traj), &joints, &urdf, "x").unwrap())
    });
    let spec = BagSpec { topic: Some("/joint_states"), index: None };
    c.bench_function("parse_bag (the lift's joint states)", |b| {
        b.iter(|| parse_bag(black_box(&bag), &joints, &spec).unwrap())
    });
}

criterion_group!(identification_benches, identification, bags);
criterion_main!(identification_benches);
