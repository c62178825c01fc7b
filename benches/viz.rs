//! criterion benchmarks of the viewers' outputs: `cargo bench --bench viz`.

use criterion::{criterion_group, criterion_main, Criterion};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::Robot;
use m16ib_viz::{figures, mcap_bytes, McapOptions};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let robot = Robot::m16ib(2.0);
    let traj = lift(&robot, &LiftSpec::default()).unwrap();
    let opts = McapOptions::default();
    let mut g = c.benchmark_group("viz");
    g.sample_size(20);
    g.bench_function("mcap_bytes (251 samples, 7 topics)", |b| {
        b.iter(|| mcap_bytes(&robot, black_box(&traj), &opts).unwrap())
    });
    g.bench_function("figures (8 PNG)", |b| b.iter(|| figures(&robot, black_box(&traj)).unwrap()));
    g.finish();
}

criterion_group!(viz, benches);
criterion_main!(viz);
