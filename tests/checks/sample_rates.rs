//! Rates from samples: the second-order scheme of `differentiate` against
//! sinusoids with exact derivatives, its stated error terms, its order, and
//! the torques it gives against exact-rate torques.

use m16ib_checks::{mass_matrix, Rng};
use m16ib_core::jobs::dynamics::{dynamics, SampleRates};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::timing::differentiate::central_difference_rates;
use m16ib_core::{io::trj, Robot, Trajectory};
use nalgebra::{Matrix6, Vector6};

/// θ(t) = a + b∘sin(w t + φ) and its derivatives of order 0 … 6, exactly.
struct Sinusoid {
    a: Vector6<f64>,
    b: Vector6<f64>,
    w: Vector6<f64>,
    phi: Vector6<f64>,
}

impl Sinusoid {
    fn new(robot: &Robot, seed: u64) -> Self {
        let mut rng = Rng(seed);
        let a = rng.joints(robot, 0.5);
        let b = rng.vector6(0.5).map(|x| x.abs() + 0.1);
        let w = rng.vector6(3.0).map(|x| x.abs() + 0.5);
        let phi = rng.vector6(3.0);
        Sinusoid { a, b, w, phi }
    }

    /// d^n θ / dt^n at t.
    fn d(&self, n: u32, t: f64) -> Vector6<f64> {
        let x = Vector6::from_fn(|i, _| {
            let arg = self.w[i] * t + self.phi[i] + n as f64 * std::f64::consts::FRAC_PI_2;
            self.b[i] * self.w[i].powi(n as i32) * arg.sin()
        });
        if n == 0 {
            x + self.a
        } else {
            x
        }
    }

    /// max |d^n θ_i / dt^n| = b_i w_i^n.
    fn max_d(&self, n: i32) -> Vector6<f64> {
        self.b.component_mul(&self.w.map(|w| w.powi(n)))
    }

    fn samples(&self, h: f64, n: usize) -> Vec<Vector6<f64>> {
        (0..n).map(|k| self.d(0, k as f64 * h)).collect()
    }
}

/// The error bounds of the module header, per sample and joint, with the next Taylor
/// term and rounding: interior h²/6·θ⁽³⁾ + h⁴/120·θ⁽⁵⁾ and h²/12·θ⁽⁴⁾ + h⁴/360·θ⁽⁶⁾;
/// ends h²/3·θ⁽³⁾ + h³/4·θ⁽⁴⁾ and 11h²/12·θ⁽⁴⁾ + h³·θ⁽⁵⁾ (maxima of |θ⁽ⁿ⁾|).
fn bounds(s: &Sinusoid, h: f64, end: bool) -> (Vector6<f64>, Vector6<f64>) {
    let round = |w: f64| (s.a.abs() + s.b) * (w * f64::EPSILON);
    let (h2, h3, h4) = (h * h, h * h * h, h * h * h * h);
    if end {
        (
            s.max_d(3) * (h2 / 3.0) + s.max_d(4) * (h3 / 4.0) + round(8.0 / (2.0 * h)),
            s.max_d(4) * (11.0 * h2 / 12.0) + s.max_d(5) * h3 + round(12.0 / h2),
        )
    } else {
        (
            s.max_d(3) * (h2 / 6.0) + s.max_d(5) * (h4 / 120.0) + round(2.0 / (2.0 * h)),
            s.max_d(4) * (h2 / 12.0) + s.max_d(6) * (h4 / 360.0) + round(4.0 / h2),
        )
    }
}

fn max_errors(s: &Sinusoid, h: f64, n: usize) -> (f64, f64) {
    let (qd, qdd) = central_difference_rates(&s.samples(h, n), h).unwrap();
    (0..n).fold((0.0, 0.0), |(a, b), k| {
        let t = k as f64 * h;
        (a.max((qd[k] - s.d(1, t)).amax()), b.max((qdd[k] - s.d(2, t)).amax()))
    })
}

#[test]
fn rates_of_sinusoids_are_within_the_stated_error_terms() {
    let robot = Robot::m16ib(2.0);
    for seed in 1..6 {
        let s = Sinusoid::new(&robot, seed);
        for (h, n) in [(0.04, 51), (0.01, 201), (0.002, 1001)] {
            let (qd, qdd) = central_difference_rates(&s.samples(h, n), h).unwrap();
            for k in 0..n {
                let t = k as f64 * h;
                let (bd, bdd) = bounds(&s, h, k == 0 || k == n - 1);
                let (ed, edd) = ((qd[k] - s.d(1, t)).abs(), (qdd[k] - s.d(2, t)).abs());
                for i in 0..6 {
                    assert!(ed[i] <= bd[i], "seed {seed} h {h} k {k} joint {i}: θ̇ error {} > {}", ed[i], bd[i]);
                    assert!(edd[i] <= bdd[i], "seed {seed} h {h} k {k} joint {i}: θ̈ error {} > {}", edd[i], bdd[i]);
                }
            }
        }
    }
}

#[test]
fn the_leading_error_terms_are_the_documented_ones() {
    // Inside: θ̇ error = h²/6·θ⁽³⁾(t_k) to O(h⁴), θ̈ error = h²/12·θ⁽⁴⁾(t_k) to O(h⁴);
    // at t_0: θ̇ error = −h²/3·θ⁽³⁾, θ̈ error = −11h²/12·θ⁽⁴⁾ to O(h³).
    let s = Sinusoid::new(&Robot::m16ib(2.0), 7);
    let (h, n) = (0.01, 101);
    let (qd, qdd) = central_difference_rates(&s.samples(h, n), h).unwrap();
    let h2 = h * h;
    let tol_in = (s.max_d(5) / 120.0 + s.max_d(6) / 360.0) * h2 * h2 * 1.01 + Vector6::repeat(1e-10);
    for k in 1..n - 1 {
        let t = k as f64 * h;
        let lead_d = s.d(3, t) * (h2 / 6.0);
        let lead_dd = s.d(4, t) * (h2 / 12.0);
        assert!(((qd[k] - s.d(1, t)) - lead_d).abs() <= tol_in, "k {k}");
        assert!(((qdd[k] - s.d(2, t)) - lead_dd).abs() <= tol_in.map(|x| x * 10.0), "k {k}");
    }
    let tol_end = (s.max_d(4) + s.max_d(5)) * h2 * h * 1.01;
    assert!(((qd[0] - s.d(1, 0.0)) + s.d(3, 0.0) * (h2 / 3.0)).abs() <= tol_end);
    assert!(((qdd[0] - s.d(2, 0.0)) + s.d(4, 0.0) * (11.0 * h2 / 12.0)).abs() <= tol_end);
}

#[test]
fn halving_dt_quarters_the_error() {
    for seed in 1..4 {
        let s = Sinusoid::new(&Robot::m16ib(2.0), seed);
        let (e1d, e1dd) = max_errors(&s, 0.02, 101);
        let (e2d, e2dd) = max_errors(&s, 0.01, 201);
        let (e3d, e3dd) = max_errors(&s, 0.005, 401);
        for (a, b, what) in [(e1d, e2d, "θ̇"), (e2d, e3d, "θ̇"), (e1dd, e2dd, "θ̈"), (e2dd, e3dd, "θ̈")] {
            let order = (a / b).log2();
            assert!((1.9..2.1).contains(&order), "seed {seed} {what}: order {order} ({a:e} → {b:e})");
        }
    }
}

#[test]
fn polynomials_up_to_the_schemes_degree_are_differentiated_exactly() {
    // Quadratics exactly; cubics: θ̈ exactly everywhere, θ̇ inside off by h²/6·θ⁽³⁾ = h² (θ = t³).
    let h = 0.1;
    let q: Vec<_> = (0..8).map(|k| Vector6::repeat((k as f64 * h).powi(3))).collect();
    let (qd, qdd) = central_difference_rates(&q, h).unwrap();
    for k in 0..8 {
        let t = k as f64 * h;
        assert!((qdd[k][0] - 6.0 * t).abs() < 1e-11, "k {k}: {}", qdd[k][0]);
        let expected_err = if k == 0 || k == 7 { -h * h * 2.0 } else { h * h };
        assert!((qd[k][0] - 3.0 * t * t - expected_err).abs() < 1e-12, "k {k}: {}", qd[k][0]);
    }
}

#[test]
fn fewer_than_four_samples_are_refused() {
    let q = vec![Vector6::zeros(); 3];
    let e = central_difference_rates(&q, 0.04).unwrap_err();
    assert!(e.to_string().contains("at least 4 samples"), "{e}");
    assert!(central_difference_rates(&[Vector6::zeros(); 4], 0.0).is_err());
}

/// ∂τ/∂θ̇ at (q, qd, qdd), by central differences (exact for τ quadratic in θ̇).
fn d_tau_d_qd(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Matrix6<f64> {
    let e = 1e-4;
    Matrix6::from_fn(|r, c| {
        let mut d = Vector6::zeros();
        d[c] = e;
        (robot.rnea(q, &(qd + d), qdd)[r] - robot.rnea(q, &(qd - d), qdd)[r]) / (2.0 * e)
    })
}

#[test]
fn torques_from_sampled_sinusoids_match_exact_rate_torques() {
    // τ(θ, θ̇ + δθ̇, θ̈ + δθ̈) − τ(θ, θ̇, θ̈) = M δθ̈ + (∂τ/∂θ̇) δθ̇ + O(δθ̇²), so with the rate
    // bounds e, e' above: |δτ| ≤ |M| e' + |∂τ/∂θ̇| e (elementwise absolute values), +1 %.
    let robot = Robot::m16ib(2.0);
    let s = Sinusoid::new(&robot, 11);
    let (h, n) = (0.01, 201);
    let input =
        Trajectory { dt: h, t: (0..n).map(|k| k as f64 * h).collect(), q: s.samples(h, n), ..Default::default() };
    let traj = dynamics(&robot, &input, SampleRates::Central).unwrap();
    let (mut inside, mut ends, mut peak): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let t = traj.t[k];
        let (q, qd, qdd) = (s.d(0, t), s.d(1, t), s.d(2, t));
        let exact = robot.rnea(&q, &qd, &qdd);
        let (bd, bdd) = bounds(&s, h, k == 0 || k == n - 1);
        let bound = (mass_matrix(&robot, &q).abs() * bdd + d_tau_d_qd(&robot, &q, &qd, &qdd).abs() * bd) * 1.01;
        let err = (traj.tau[k] - exact).abs();
        for i in 0..6 {
            assert!(err[i] <= bound[i], "k {k} joint {}: |δτ| = {} N·m > {} N·m", i + 1, err[i], bound[i]);
        }
        if k == 0 || k == n - 1 {
            ends = ends.max(err.amax());
        } else {
            inside = inside.max(err.amax());
        }
        peak = peak.max(exact.amax());
    }
    // The accuracy for this motion (|θ̈| up to 4.5 rad/s², |τ| up to 660 N·m, h = 0.01 s):
    // 0.04 N·m inside, 0.25 N·m at the two end samples (11/12 against 1/12 of h²·θ⁽⁴⁾).
    assert!(inside < 0.04 && ends < 0.25, "inside {inside} N·m, ends {ends} N·m");
    assert!(ends < 4e-4 * peak, "ends {ends} N·m against a peak of {peak} N·m");
}

#[test]
fn the_report_lift_read_back_from_its_trj_gives_the_exact_rate_torques() {
    // The .trj keeps 9 decimals; the lift's θ⁽³⁾, θ⁽⁴⁾ are small: the central scheme
    // reproduces the exact-rate torques to 1e-4 N·m at the report's dt = 0.04 s,
    // where the report's backward differences are off by 2.5e-2 N·m.
    let robot = Robot::m16ib(2.0);
    let exact = lift(&robot, &LiftSpec::default()).unwrap();
    let input = trj::parse_trj(&trj::to_trj_string(&exact)).unwrap().to_trajectory();
    let err = |r| {
        let d = dynamics(&robot, &input, r).unwrap();
        (0..d.len()).map(|k| (d.tau[k] - exact.tau[k]).amax()).fold(0.0, f64::max)
    };
    let (central, backward) = (err(SampleRates::Central), err(SampleRates::Backward));
    assert!(central < 1e-4, "central: {central} N·m");
    assert!(backward > 100.0 * central, "backward {backward} vs central {central}");
}

#[test]
fn given_rates_reproduce_the_lift_bit_for_bit() {
    let robot = Robot::m16ib(2.0);
    let exact = lift(&robot, &LiftSpec::default()).unwrap();
    let input = m16ib_core::io::csv::parse_csv(&m16ib_core::io::csv::to_csv_string(&exact)).unwrap();
    let d = dynamics(&robot, &input, SampleRates::Given).unwrap();
    assert_eq!(d.tau, exact.tau);
    let no_rates = trj::parse_trj(&trj::to_trj_string(&exact)).unwrap().to_trajectory();
    assert!(dynamics(&robot, &no_rates, SampleRates::Given).unwrap_err().to_string().contains("no qd and qdd"));
}

/// Uneven samples (a recorded stream): the stencils' weights are the uniform formulas' on a
/// uniform grid, the rates are exact for a quadratic motion (θ̈ for a cubic too), second
/// order (halving every step quarters the error) and `dynamics` uses them by itself.
#[test]
fn uneven_samples_give_second_order_rates_exact_for_quadratics() {
    use m16ib_core::timing::differentiate::{derivative_weights, rates_on_times};
    let h = 0.1;
    let w = derivative_weights(0.0, &[-h, 0.0, h], 1);
    assert!((w[0] + 0.5 / h).abs() < 1e-12 && w[1].abs() < 1e-12 && (w[2] - 0.5 / h).abs() < 1e-12, "{w:?}");
    let w = derivative_weights(0.0, &[-h, 0.0, h], 2);
    assert!((w[0] - 1.0 / (h * h)).abs() < 1e-9 && (w[1] + 2.0 / (h * h)).abs() < 1e-9, "{w:?}");
    let w = derivative_weights(0.0, &[0.0, h, 2.0 * h, 3.0 * h], 2);
    let uniform_end = [2.0, -5.0, 4.0, -1.0].map(|c| c / (h * h));
    assert!(w.iter().zip(uniform_end).all(|(a, b)| (a - b).abs() < 1e-9), "{w:?}");

    // Jittered times: steps between 0.5 h and 1.5 h.
    let times = |n: usize, h: f64| -> Vec<f64> {
        let mut t = vec![0.0];
        for k in 1..n {
            t.push(t[k - 1] + h * (1.0 + 0.5 * ((k * 7919) % 13) as f64 / 6.0 - 0.5));
        }
        t
    };
    let t = times(40, 0.05);
    let poly = |c: [f64; 4]| -> Vec<Vector6<f64>> {
        t.iter()
            .map(|&s| Vector6::from_fn(|i, _| c[0] + c[1] * s + c[2] * s * s + c[3] * s * s * s * i as f64))
            .collect()
    };
    let q = poly([0.3, -1.2, 2.5, 0.7]);
    let (qd, qdd) = rates_on_times(&q, &t).unwrap();
    for (k, &s) in t.iter().enumerate() {
        // Joint 0 is quadratic: both exact; joints 1…5 add a cubic term: θ̈ exact.
        assert!((qd[k][0] - (-1.2 + 5.0 * s)).abs() < 1e-10, "{k}: {}", qd[k][0]);
        for (i, got) in qdd[k].iter().enumerate() {
            let exact = 5.0 + 6.0 * 0.7 * s * i as f64;
            assert!((got - exact).abs() < 1e-8, "{k}, {i}: {got} vs {exact}");
        }
    }
    // Second order: sin sampled at t = u + 0.2·sin(3u) (steps varying by ±60 %) for uniform
    // u, with half the steps in u.
    let error = |h: f64| {
        let t: Vec<f64> =
            (0..=(2.0 / h).round() as usize).map(|k| k as f64 * h).map(|u| u + 0.2 * (3.0 * u).sin()).collect();
        let q: Vec<_> = t.iter().map(|&s| Vector6::repeat((3.0 * s).sin())).collect();
        let (qd, qdd) = rates_on_times(&q, &t).unwrap();
        let e1 = t.iter().zip(&qd).map(|(&s, v)| (v[0] - 3.0 * (3.0 * s).cos()).abs()).fold(0.0, f64::max);
        let e2 = t.iter().zip(&qdd).map(|(&s, v)| (v[0] + 9.0 * (3.0 * s).sin()).abs()).fold(0.0, f64::max);
        (e1, e2)
    };
    let (a, b) = (error(0.02), error(0.01));
    assert!((a.0 / b.0) > 3.0 && (a.1 / b.1) > 3.0, "{a:?} {b:?}");
    // dynamics on uneven samples: the torques of the exact rates, to the stencils' error.
    let robot = Robot::m16ib(2.0);
    let input = Trajectory { dt: (t[39] - t[0]) / 39.0, t: t.clone(), q: q.clone(), ..Default::default() };
    let out = dynamics(&robot, &input, SampleRates::Central).unwrap();
    assert_eq!((out.qd.clone(), out.qdd.clone()), (qd, qdd));
    let e = dynamics(&robot, &input, SampleRates::Backward).unwrap_err().to_string();
    assert!(e.contains("uneven"), "{e}");
    let e = rates_on_times(&q[..4], &[0.0, 0.1, 0.1, 0.2]).unwrap_err().to_string();
    assert!(e.contains("sample 2") && e.contains("increase"), "{e}");
}

/// Uneven samples onto a uniform grid: a linear motion and the linear extras exactly, a
/// smooth one to the spline's O(h⁴) away from the natural ends; bad periods refused by name.
#[test]
fn uneven_samples_resample_onto_a_uniform_grid() {
    use m16ib_core::timing::resample::resample;
    let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.01 + 0.003 * ((k * 37 % 11) as f64 / 10.0)).collect();
    let q: Vec<_> = t
        .iter()
        .map(|&s| Vector6::from_fn(|i, _| 0.3 * i as f64 - 1.1 * s + (2.0 * s).sin() * (i == 5) as u8 as f64))
        .collect();
    let extra: Vec<_> = t.iter().map(|&s| Vector6::repeat(4.0 - 2.0 * s)).collect();
    let traj = Trajectory { t: t.clone(), q, ..Default::default() };
    let (out, ex) = resample(&traj, &extra, 0.005).unwrap();
    assert_eq!(out.len(), ((t[199] - t[0]) / 0.005 + 1e-9).floor() as usize + 1);
    for (k, (&s, q)) in out.t.iter().zip(&out.q).enumerate() {
        assert!((s - (t[0] + k as f64 * 0.005)).abs() < 1e-12);
        for i in 0..5 {
            assert!((q[i] - (0.3 * i as f64 - 1.1 * s)).abs() < 1e-12, "{k}, {i}");
        }
        if s > 0.2 && s < t[199] - 0.2 {
            assert!((q[5] - (1.5 - 1.1 * s + (2.0 * s).sin())).abs() < 1e-8, "{k}: {}", q[5]);
        }
        assert!((ex[k][0] - (4.0 - 2.0 * s)).abs() < 1e-12);
    }
    for dt in [0.0, -1.0, f64::NAN, 1e-9, 10.0] {
        assert!(resample(&traj, &extra, dt).unwrap_err().to_string().contains("resample"), "{dt}");
    }
}
