//! The inverse-dynamics speed figures, each printed as a ratio to its reference
//! measured in the same run: `cargo bench --bench speed` (and the same with
//! `RUSTFLAGS="-C target-cpu=native"`; `scripts/bench-speed.sh` runs both).
//!
//! - One state: `Robot::rnea` against Pinocchio's C++ `rnea` on the same 1000
//!   states (`benches/pinocchio/bench.cpp`'s: `std::mt19937_64`, seed 20240616,
//!   re-drawn here by [`m16ib_checks::Mt64`]), cycled through in the same order
//!   with one torque summed per call, as `bench.cpp` does. Pinocchio's binary
//!   (`target/bench-pinocchio/bench-native` and `target/bench-m16ib.urdf`, which
//!   `scripts/bench-pinocchio.sh` builds and writes; `M16IB_PINOCCHIO_BENCH`
//!   names another binary) runs right before criterion and right after it, 20
//!   passes each; its figure is the best pass of both runs. Without the binary
//!   the Pinocchio ratio is left out, saying so.
//! - Throughput: `rnea_batch` over 10 000 states (those 1000 repeated) on one
//!   thread and on two, against single `Robot::rnea` calls over the same states
//!   into the same output slice.
//!
//! m16ib's figures are criterion's fastest sample (its `sample.json` under
//! `target/criterion-speed/<build>`), the measure of Pinocchio's figure (its
//! fastest pass): on a shared machine the median also counts the time the
//! other jobs took the core; it is printed beside it. The flops per
//! state are counted by running the recursion once on [`Flop`], a number that
//! counts its own operations (a fused multiply–add as 2).

use criterion::{Criterion, Throughput};
use m16ib_checks::pinocchio_bench_states;
use m16ib_core::dynamics::batch::{rnea_batch, simd_lanes};
use m16ib_core::Robot;
use nalgebra::Vector6;
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// The states Pinocchio's bench cycles through.
const STATES: usize = 1000;
/// States of one batch call: the 1000 repeated (1.4 MB of inputs and output, within L2).
const BATCH: usize = 10_000;

fn benches(c: &mut Criterion, robot: &Robot, states: &[[Vector6<f64>; 4]]) {
    let mut g = c.benchmark_group("speed");
    g.throughput(Throughput::Elements(STATES as u64));
    g.bench_function("rnea_1000_states", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for [q, qd, qdd, _] in states {
                acc += robot.rnea(black_box(q), black_box(qd), black_box(qdd))[0];
            }
            acc
        })
    });
    let flat = |k: usize| -> Vec<f64> { (0..BATCH).flat_map(|s| states[s % STATES][k].iter().copied()).collect() };
    let (q, qd, qdd) = (flat(0), flat(1), flat(2));
    let mut tau = vec![0.0; 6 * BATCH];
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("single_calls_10k", |b| {
        b.iter(|| {
            for (k, t) in tau.chunks_exact_mut(6).enumerate() {
                let row = |x: &[f64]| Vector6::from_column_slice(&x[6 * k..6 * k + 6]);
                t.copy_from_slice(robot.rnea(&row(&q), &row(&qd), &row(&qdd)).as_slice());
            }
        })
    });
    for threads in [1, 2] {
        g.bench_function(format!("rnea_batch_10k_{threads}_thread"), |b| {
            b.iter(|| rnea_batch(robot, black_box(&q), &qd, &qdd, &mut tau, threads).unwrap())
        });
    }
    g.finish();
}

thread_local!(static FLOPS: std::cell::Cell<(u64, u64)> = const { std::cell::Cell::new((0, 0)) });

/// An `f64` that counts the floating-point operations done on it (sign flips are free).
#[derive(Clone, Copy)]
struct Flop(f64);

/// Counts `flops` floating-point operations done by `ops` instructions.
fn count(flops: u64, ops: u64) {
    FLOPS.with(|c| c.set((c.get().0 + flops, c.get().1 + ops)));
}

macro_rules! flop_op {
    ($tr:ident, $f:ident, $op:tt, $tra:ident, $fa:ident) => {
        impl std::ops::$tr for Flop {
            type Output = Flop;
            fn $f(self, o: Flop) -> Flop {
                count(1, 1);
                Flop(self.0 $op o.0)
            }
        }
        impl std::ops::$tra for Flop {
            fn $fa(&mut self, o: Flop) {
                *self = *self $op o;
            }
        }
    };
}
flop_op!(Add, add, +, AddAssign, add_assign);
flop_op!(Sub, sub, -, SubAssign, sub_assign);
flop_op!(Mul, mul, *, MulAssign, mul_assign);

impl std::ops::Neg for Flop {
    type Output = Flop;
    fn neg(self) -> Flop {
        Flop(-self.0)
    }
}

/// Floating-point operations of `trig::kernel` on one angle (counted by hand:
/// reduction 8, r⁴ and r⁸ 4, the sine's series 17, the cosine's 18).
const KERNEL_FLOPS: u64 = 47;
/// Its arithmetic instructions with fused multiply–adds (`trig::sin_cos6_fused`,
/// counted by hand: reduction 5, r², r⁴ and r⁸ 4, the sine's series 9, the
/// cosine's 8); the quadrant's bit operations come on top.
const KERNEL_OPS: u64 = 26;

impl m16ib_core::kernels::Real for Flop {
    fn splat(x: f64) -> Flop {
        Flop(x)
    }
    fn sin_cos6(q: &[Flop; 6]) -> ([Flop; 6], [Flop; 6]) {
        count(6 * KERNEL_FLOPS, 6 * KERNEL_OPS);
        let (s, c) = m16ib_core::math::trig::sin_cos6(&q.map(|x| x.0));
        (s.map(Flop), c.map(Flop))
    }
    fn mul_add(a: Flop, b: Flop, c: Flop) -> Flop {
        count(2, 1);
        Flop(a.0 * b.0 + c.0)
    }
}

/// Floating-point operations of one `Robot::rnea` call on the M-16iB (sin/cos
/// included), and the arithmetic instructions that do them with fused multiply–adds.
fn flops_per_state(robot: &Robot) -> (u64, u64) {
    let x = [Flop(0.3); 6];
    FLOPS.with(|c| c.set((0, 0)));
    m16ib_core::kernels::rnea_generic(m16ib_core::kernels::bodies(robot), &x, &x, &x);
    FLOPS.with(|c| c.get())
}

/// Best `pinocchio rnea` figure (ns per call) of one run of Pinocchio's bench, or why there is none.
fn pinocchio_rnea(root: &Path) -> Result<f64, String> {
    let bin = std::env::var_os("M16IB_PINOCCHIO_BENCH")
        .map_or_else(|| root.join("target/bench-pinocchio/bench-native"), PathBuf::from);
    let urdf = root.join("target/bench-m16ib.urdf");
    let out = std::process::Command::new(&bin)
        .arg(&urdf)
        .args(["--runs", "20"])
        .output()
        .map_err(|e| format!("{}: {e} (scripts/bench-pinocchio.sh builds it)", bin.display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    text.lines()
        .find_map(|l| l.strip_prefix("pinocchio rnea ")?.split_whitespace().next()?.parse().ok())
        .ok_or_else(|| format!("{} printed no `pinocchio rnea` line: {text}", bin.display()))
}

/// criterion's fastest sample of `speed/NAME` (ns per iteration), the measure
/// of Pinocchio's bench (its best pass), and its median estimate.
fn best_and_median_ns(out: &Path, name: &str) -> Option<(f64, f64)> {
    let read = |file: &str| -> Option<serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(out.join("speed").join(name).join("new").join(file)).ok()?).ok()
    };
    let (sample, estimates) = (read("sample.json")?, read("estimates.json")?);
    let (iters, times) = (sample["iters"].as_array()?, sample["times"].as_array()?);
    let best =
        iters.iter().zip(times).filter_map(|(i, t)| Some(t.as_f64()? / i.as_f64()?)).fold(f64::INFINITY, f64::min);
    Some((best, estimates["median"]["point_estimate"].as_f64()?))
}

/// The core's measured peak of double-precision arithmetic (GFLOP/s): twelve
/// independent chains of fused multiply–adds on the widest registers it has
/// (8 lanes of AVX-512, else 4 of AVX2), more chains than the FMA units'
/// latency × throughput needs, no loads or stores; the best of five runs of
/// 10⁷ rounds (a fused multiply–add counted as 2 flops, as [`Flop`] counts).
/// `None` without FMA.
fn peak_gflops() -> Option<(f64, usize)> {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        const CHAINS: usize = 12;
        const ROUNDS: usize = 10_000_000;
        // Twelve accumulators named one by one, so that they live in registers.
        macro_rules! chains {
            ($fma:ident, $set:ident, $add:expr) => {{
                let (m, c) = ($set(black_box(0.999_999_9)), $set(black_box(1e-7)));
                let (mut a0, mut a1, mut a2, mut a3, mut a4, mut a5) =
                    ($set(1.0), $set(1.1), $set(1.2), $set(1.3), $set(1.4), $set(1.5));
                let (mut a6, mut a7, mut a8, mut a9, mut a10, mut a11) =
                    ($set(1.6), $set(1.7), $set(1.8), $set(1.9), $set(2.0), $set(2.1));
                for _ in 0..ROUNDS {
                    (a0, a1, a2, a3, a4, a5) = (
                        $fma(a0, m, c),
                        $fma(a1, m, c),
                        $fma(a2, m, c),
                        $fma(a3, m, c),
                        $fma(a4, m, c),
                        $fma(a5, m, c),
                    );
                    (a6, a7, a8, a9, a10, a11) = (
                        $fma(a6, m, c),
                        $fma(a7, m, c),
                        $fma(a8, m, c),
                        $fma(a9, m, c),
                        $fma(a10, m, c),
                        $fma(a11, m, c),
                    );
                }
                [a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11].into_iter().map($add).sum::<f64>()
            }};
        }
        #[target_feature(enable = "avx512f")]
        unsafe fn zmm() -> f64 {
            chains!(_mm512_fmadd_pd, _mm512_set1_pd, |a| _mm512_reduce_add_pd(a))
        }
        #[target_feature(enable = "avx2,fma")]
        unsafe fn ymm() -> f64 {
            chains!(_mm256_fmadd_pd, _mm256_set1_pd, |a| {
                let mut v = [0.0; 4];
                // SAFETY: `v` holds four doubles.
                unsafe { _mm256_storeu_pd(v.as_mut_ptr(), a) };
                v.iter().sum::<f64>()
            })
        }
        let lanes = if is_x86_feature_detected!("avx512f") {
            8
        } else if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            4
        } else {
            return None;
        };
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t0 = std::time::Instant::now();
            // SAFETY: the processor has the features, checked above.
            black_box(unsafe {
                if lanes == 8 {
                    zmm()
                } else {
                    ymm()
                }
            });
            best = best.min(t0.elapsed().as_secs_f64());
        }
        Some(((CHAINS * ROUNDS * lanes * 2) as f64 / best / 1e9, lanes))
    }
    #[cfg(not(target_arch = "x86_64"))]
    None
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let build = if cfg!(target_feature = "avx512f") {
        "native-avx512"
    } else if cfg!(target_feature = "avx2") {
        "native-avx2"
    } else {
        "default"
    };
    let out = root.join("target/criterion-speed").join(build);
    let benchmarking = std::env::args().any(|a| a == "--bench");
    let robot = Robot::m16ib(2.0);
    let states = pinocchio_bench_states(STATES);
    let pin_before = if benchmarking { pinocchio_rnea(root) } else { Err("not benchmarking".into()) };
    let mut c = Criterion::default().output_directory(&out).configure_from_args();
    benches(&mut c, &robot, &states);
    c.final_summary();
    if !benchmarking {
        return;
    }
    let pin_after = pinocchio_rnea(root);
    println!(
        "\nspeed figures, one run ({build} build: compiled for {}; rnea_batch runs {} lanes):",
        if build == "default" { "x86-64" } else { "this CPU" },
        simd_lanes()
    );
    let per = |name: &str, n: usize| {
        let (best, median) = best_and_median_ns(&out, name)?;
        println!("  ({name}: fastest sample {:.2} ns per state, median {:.2})", best / n as f64, median / n as f64);
        Some(best / n as f64)
    };
    let Some(rnea) = per("rnea_1000_states", STATES) else {
        println!("  (criterion left no estimates for speed/rnea_1000_states: run without a filter)");
        return;
    };
    match (pin_before, pin_after) {
        (Ok(a), Ok(b)) => {
            let pin = a.min(b);
            println!(
                "  Robot::rnea {rnea:.1} ns per call; Pinocchio rnea {pin:.1} ns (best of {a:.1} before, {b:.1} after): {:.2}x faster",
                pin / rnea
            );
        }
        (Err(e), _) | (_, Err(e)) => println!("  Robot::rnea {rnea:.1} ns per call; no Pinocchio figure: {e}"),
    }
    let (flops, ops) = flops_per_state(&robot);
    let (flops, ops) = (flops as f64, ops as f64);
    println!(
        "  {flops} flops per state (sin/cos {} of them) in {ops} arithmetic instructions with fused multiply-adds: {:.1} GFLOP/s in one call",
        6 * KERNEL_FLOPS,
        flops / rnea
    );
    let peak = peak_gflops();
    match peak {
        Some((p, lanes)) => println!(
            "  this core's peak, measured (12 chains of {lanes}-lane fused multiply-adds): {p:.1} GFLOP/s; one call runs at {:.0} % of it",
            100.0 * flops / rnea / p
        ),
        None => println!("  no peak figure: this processor has no FMA"),
    }
    if let Some(single) = per("single_calls_10k", BATCH) {
        println!("  single calls over 10k states: {single:.2} ns per state");
        if let Some((p, lanes)) = peak {
            // The peak is two fused multiply-adds per cycle on `lanes` lanes: its clock is p / (4·lanes).
            let floor = ops / (2.0 * lanes as f64) / (p / (4.0 * lanes as f64));
            println!(
                "  6x the single calls' states per second would be {:.1} ns per state, {:.1} GFLOP/s: {:.0} % of the measured peak; \
                 the arithmetic instructions alone, two per cycle on {lanes} lanes at the peak's clock ({:.2} GHz), take {floor:.1} ns per state",
                single / 6.0,
                6.0 * flops / single,
                100.0 * 6.0 * flops / single / p,
                p / (4.0 * lanes as f64)
            );
        }
        for threads in [1, 2] {
            if let Some(t) = per(&format!("rnea_batch_10k_{threads}_thread"), BATCH) {
                println!(
                    "  rnea_batch, {threads} thread(s): {t:.2} ns per state, {:.2}x the states per second of single calls, {:.1} GFLOP/s{}",
                    single / t,
                    flops / t,
                    peak.map_or(String::new(), |(p, _)| format!(" ({:.0} % of one core's peak)", 100.0 * flops / t / p))
                );
            }
        }
    }
}
