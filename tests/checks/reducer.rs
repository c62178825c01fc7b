//! Reducer life and load against the makers' formulas worked by hand here:
//! Nabtesco's RV life (K·(N_0/N_m)·(T_0/T_m)^(10/3), T_m with exponent 10/3),
//! Harmonic Drive's wave-generator life (L_n·(n_N/n_in)·(T_N/T_av)³, the pause in
//! the average speed), on motions whose averages are known in closed form; the
//! drives file's reducer keys, strict; and the summary's figures on the lift.

use m16ib_core::dynamics::reducer::{reducer_load, ReducerQuantity};
use m16ib_core::io::drives_file::{parse_drives, read_drives, RAD_S_PER_RPM};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::limits::Limits;
use m16ib_core::jobs::summary::{Service, Summary};
use m16ib_core::model::drives::{Drives, Reducer, ReducerKind};
use m16ib_core::{jobs::summary_json, Robot, NJ};

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/drives-m16ib-illustrative.json");

/// Drives of ratio `ratio` on every joint, with reducer `r` on joint 1.
fn with_reducer(ratio: f64, r: Reducer) -> Drives {
    let mut d = Drives::ideal([ratio; NJ]);
    d.reducer[0] = r;
    d
}

fn rv(t0: f64, n0_rpm: f64, k: f64) -> Reducer {
    Reducer {
        kind: Some(ReducerKind::Rv),
        rated_torque: Some(t0),
        rated_speed: Some(n0_rpm * RAD_S_PER_RPM),
        rated_life: Some(k),
        ..Reducer::NONE
    }
}

fn harmonic(tn: f64, nn_rpm: f64, ln: f64) -> Reducer {
    Reducer { kind: Some(ReducerKind::Harmonic), ..rv(tn, nn_rpm, ln) }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// Samples of a piecewise-constant cycle: each phase (duration s, speed rad/s, torque
/// N·m) at its start and end, the phases meeting at repeated times so that the
/// trapezoid rule integrates each phase exactly.
fn phases(p: &[(f64, f64, f64)]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut t, mut qd, mut tau, mut now) = (vec![], vec![], vec![], 0.0);
    for &(d, w, x) in p {
        for at in [now, now + d] {
            t.push(at);
            qd.push(w);
            tau.push(x);
        }
        now += d;
    }
    (t, qd, tau)
}

#[test]
fn a_constant_load_at_a_constant_speed_is_its_own_average() {
    // 200 N·m at 10 rpm output for 4 s: T_m = 200, N_m = 10 rpm exactly, and the RV life
    // K·(N_0/N_m)·(T_0/T_m)^(10/3) = 6000 · 1.5 · 5^(10/3).
    let n = 10.0 * RAD_S_PER_RPM;
    let t: Vec<f64> = (0..=40).map(|k| 0.1 * k as f64).collect();
    let (qd, tau) = (vec![n; t.len()], vec![-200.0; t.len()]);
    let d = with_reducer(100.0, rv(1000.0, 15.0, 6000.0));
    let l = reducer_load(&d, 0, &t, &qd, &tau, 0.0);
    assert!(close(l.mean_torque.unwrap(), 200.0, 1e-12), "{:?}", l.mean_torque);
    assert!(close(l.mean_output_speed.unwrap(), n, 1e-12));
    assert!(close(l.mean_input_speed.unwrap(), 100.0 * n, 1e-12));
    assert!(close(l.life_h.unwrap(), 6000.0 * 1.5 * 5f64.powf(10.0 / 3.0), 1e-12), "{:?}", l.life_h);
    assert_eq!((l.peak_torque, l.counted_share), (200.0, 1.0));
    // The same for a strain-wave gear: n_in = 100 · 10 rpm = 1000 rpm, L = L_n·(2000/1000)·(T_N/T)³.
    let d = with_reducer(100.0, harmonic(400.0, 2000.0, 7000.0));
    let l = reducer_load(&d, 0, &t, &qd, &tau, 0.0);
    assert!(close(l.life_h.unwrap(), 7000.0 * 2.0 * 8.0, 1e-12), "{:?}", l.life_h);
}

#[test]
fn a_duty_cycle_averages_as_the_catalogues_write_it() {
    // Accelerate, run, decelerate, then pause: (s, rpm, N·m). Worked by hand:
    //   Σ t·n = 0.3·7 + 3·14 + 0.4·7 = 46.9 rpm·s over the moving 3.7 s;
    //   RV:       T_m = ((0.3·7·400^p + 3·14·320^p + 0.4·7·200^p) / 46.9)^(1/p), p = 10/3;
    //             N_m = 46.9 / 3.7 rpm (the pause left out); of each hour, 3.7/(3.7 + 0.2) counts.
    //   harmonic: T_av with p = 3; n_av = 46.9 / (3.7 + 0.2) rpm (the pause included).
    let rpm = RAD_S_PER_RPM;
    let (t, qd, tau) = phases(&[(0.3, 7.0 * rpm, 400.0), (3.0, 14.0 * rpm, 320.0), (0.4, 7.0 * rpm, -200.0)]);
    let mean = |p: f64| {
        ((0.3 * 7.0 * 400f64.powf(p) + 3.0 * 14.0 * 320f64.powf(p) + 0.4 * 7.0 * 200f64.powf(p)) / 46.9).powf(1.0 / p)
    };
    let dwell = 0.2;
    let d = with_reducer(120.0, rv(1000.0, 15.0, 6000.0));
    let l = reducer_load(&d, 0, &t, &qd, &tau, dwell);
    let (tm, nm) = (mean(10.0 / 3.0), 46.9 / 3.7);
    assert!(close(l.mean_torque.unwrap(), tm, 1e-12), "{:?} vs {tm}", l.mean_torque);
    assert!(close(l.mean_output_speed.unwrap(), nm * rpm, 1e-12));
    assert!(close(l.counted_share, 3.7 / 3.9, 1e-12));
    assert!(close(l.life_h.unwrap(), 6000.0 * (15.0 / nm) * (1000.0 / tm).powf(10.0 / 3.0), 1e-12));
    let d = with_reducer(120.0, harmonic(500.0, 2000.0, 7000.0));
    let l = reducer_load(&d, 0, &t, &qd, &tau, dwell);
    let (tav, nav) = (mean(3.0), 46.9 / 3.9);
    assert!(close(l.mean_torque.unwrap(), tav, 1e-12), "{:?} vs {tav}", l.mean_torque);
    assert!(close(l.mean_output_speed.unwrap(), nav * rpm, 1e-12));
    assert!(close(l.mean_input_speed.unwrap(), 120.0 * nav * rpm, 1e-12));
    assert_eq!(l.counted_share, 1.0);
    assert!(close(l.life_h.unwrap(), 7000.0 * (2000.0 / (120.0 * nav)) * (500.0 / tav).powi(3), 1e-12));
}

#[test]
fn a_phase_at_rest_adds_nothing_to_the_average_load() {
    // Holding 900 N·m at rest between two runs: T_m is the runs' alone, N_m counts the rest
    // as motion time (RV averages the speed over the motion), and a pause after the motion
    // (the dwell) is not.
    let rpm = RAD_S_PER_RPM;
    let runs = [(1.0, 10.0 * rpm, 300.0), (1.0, 10.0 * rpm, 300.0)];
    let with_rest = [runs[0], (2.0, 0.0, 900.0), runs[1]];
    let d = with_reducer(100.0, rv(1000.0, 15.0, 6000.0));
    let (t, qd, tau) = phases(&runs);
    let a = reducer_load(&d, 0, &t, &qd, &tau, 0.0);
    let (t, qd, tau) = phases(&with_rest);
    let b = reducer_load(&d, 0, &t, &qd, &tau, 0.0);
    assert!(close(a.mean_torque.unwrap(), 300.0, 1e-12) && close(b.mean_torque.unwrap(), 300.0, 1e-12));
    assert!(close(b.mean_output_speed.unwrap(), 0.5 * a.mean_output_speed.unwrap(), 1e-12));
    assert_eq!(b.peak_torque, 900.0);
    // Speeds of rounding size count as rest, as for the Coulomb friction.
    let (t, qd, tau) = phases(&[(1.0, 1e-15, 300.0)]);
    let c = reducer_load(&d, 0, &t, &qd, &tau, 0.0);
    assert_eq!((c.mean_torque, c.life_h), (None, None));
    assert_eq!(c.life_reason, Some("the joint does not move"));
    // A load of rounding size is no load: no life of 1e66 h.
    let (t, qd, tau) = phases(&[(1.0, 10.0 * rpm, 1e-18)]);
    let n = reducer_load(&d, 0, &t, &qd, &tau, 0.0);
    assert_eq!((n.life_h, n.life_reason), (None, Some("the joint carries no load while it moves")));
}

#[test]
fn the_checks_compare_each_figure_with_its_own_limit() {
    let rpm = RAD_S_PER_RPM;
    let (t, qd, tau) = phases(&[(1.0, 20.0 * rpm, 500.0), (1.0, 10.0 * rpm, 100.0)]);
    let r = Reducer {
        peak_torque: Some(400.0),
        momentary_torque: Some(1000.0),
        average_torque: Some(300.0),
        max_input_speed: Some(1500.0 * rpm),
        average_input_speed: Some(1200.0 * rpm),
        ..rv(1000.0, 15.0, 6000.0)
    };
    let d = with_reducer(100.0, r);
    let l = reducer_load(&d, 0, &t, &qd, &tau, 0.0);
    let get = |q| l.checks.iter().flatten().find(|c| c.quantity == q).copied().unwrap();
    assert_eq!((get(ReducerQuantity::PeakTorque).value, get(ReducerQuantity::PeakTorque).limit), (500.0, 400.0));
    assert_eq!(get(ReducerQuantity::MomentaryTorque).utilisation(), 0.5);
    let tm = ((20.0 * 500f64.powf(10.0 / 3.0) + 10.0 * 100f64.powf(10.0 / 3.0)) / 30.0).powf(0.3);
    assert!(close(get(ReducerQuantity::AverageTorque).value, tm, 1e-12));
    assert!(close(get(ReducerQuantity::PeakInputSpeed).value, 2000.0 * rpm, 1e-12));
    assert!(close(get(ReducerQuantity::AverageInputSpeed).value, 1500.0 * rpm, 1e-12));
    // A figure without its limit is no check.
    let l = reducer_load(&with_reducer(100.0, rv(1000.0, 15.0, 6000.0)), 0, &t, &qd, &tau, 0.0);
    assert!(l.checks.iter().all(Option::is_none));
}

#[test]
fn the_lift_s_reducers_in_the_summary() {
    let robot = Robot::m16ib(2.0);
    let drives = read_drives(std::path::Path::new(EXAMPLE)).unwrap();
    let traj = lift(&robot, &LiftSpec::default()).unwrap();
    let (traj, summary) = Summary::judge(&robot, &Limits::from_robot(&robot), traj, Some(&drives), 5.0).unwrap();
    let service = Service::new(16.0, 240.0).unwrap();
    let summary = summary.with_reducer_duty(Some(service), 1e11).unwrap();
    let r = summary.reducers.as_ref().unwrap();
    // Joint 1 stands still in the report's lift: no life, the reason said.
    assert_eq!((r.joints[0].life_h, r.joints[0].life_reason), (None, Some("the joint does not move")));
    // Joint 2, by hand from the trajectory's own samples (trapezoid rule).
    let (t, w, x): (Vec<f64>, Vec<f64>, Vec<f64>) =
        (traj.t.clone(), traj.qd.iter().map(|v| v[1].abs()).collect(), traj.tau.iter().map(|v| v[1].abs()).collect());
    let trap =
        |f: &dyn Fn(usize) -> f64| (1..t.len()).map(|k| 0.5 * (t[k] - t[k - 1]) * (f(k) + f(k - 1))).sum::<f64>();
    let travel = trap(&|k| w[k]);
    let tm = (trap(&|k| w[k] * x[k].powf(10.0 / 3.0)) / travel).powf(0.3);
    let nm = travel / 10.0;
    let reducer = drives.reducer[1];
    let life = reducer.rated_life.unwrap()
        * (reducer.rated_speed.unwrap() / nm)
        * (reducer.rated_torque.unwrap() / tm).powf(10.0 / 3.0);
    assert!(close(r.joints[1].mean_torque.unwrap(), tm, 1e-9), "{:?} vs {tm}", r.joints[1].mean_torque);
    assert!(close(r.joints[1].life_h.unwrap(), life, 1e-9));
    // Years: hours over 16·240 h a year of which the motion's 10/15 counts.
    assert!(close(r.life_years(1).unwrap(), life / (16.0 * 240.0 * 10.0 / 15.0), 1e-12));
    // Joints 2, 3 and 5 live less than 1e11 h (joint 1 has no life): reported, but not a limit.
    assert_eq!(r.short_lives().iter().map(|s| s.0).collect::<Vec<_>>(), [2, 3, 5]);
    assert!(summary.within_limits());
    let json: serde_json::Value =
        serde_json::from_str(&summary_json::to_json_string(&summary, &robot, "lift").unwrap()).unwrap();
    let j2 = &json["reducers"]["joints"][1];
    assert_eq!(j2["type"], "rv");
    assert!(close(j2["life_h"].as_f64().unwrap(), life, 1e-9));
    assert!(close(j2["mean_output_speed_rpm"].as_f64().unwrap(), nm / RAD_S_PER_RPM, 1e-9));
    assert_eq!(json["reducers"]["joints"][0]["life_h"], serde_json::Value::Null);
    assert_eq!(json["reducers"]["service"]["days_per_year"], 240.0);
    // Without reducer data: `reducers` is null.
    let plain = Drives::ideal(drives.gear_ratio);
    let (_, s) = Summary::judge(&robot, &Limits::from_robot(&robot), traj, Some(&plain), 0.0).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&summary_json::to_json_string(&s, &robot, "lift").unwrap()).unwrap();
    assert_eq!(json["reducers"], serde_json::Value::Null);
}

#[test]
fn the_drives_file_s_reducer_keys_are_strict() {
    let base = r#""gear_ratio": [100, 100, 100, 50, 50, 50]"#;
    let ok = format!(
        r#"{{ {base}, "reducer_type": ["rv", "rv", null, "harmonic", null, null],
             "reducer_rated_torque_nm": [1000, 1000, null, 60, null, null],
             "reducer_rated_speed_rpm": [15, 15, null, 2000, null, null],
             "reducer_rated_life_h": [6000, 6000, null, 7000, null, null],
             "reducer_peak_torque_nm": [2500, null, 900, null, null, null] }}"#
    );
    let d = parse_drives(&ok).unwrap();
    assert_eq!(d.reducer[0].kind, Some(ReducerKind::Rv));
    assert_eq!(d.reducer[3].kind, Some(ReducerKind::Harmonic));
    assert!(close(d.reducer[3].rated_speed.unwrap(), 2000.0 * RAD_S_PER_RPM, 1e-15));
    assert_eq!((d.reducer[2].peak_torque, d.reducer[2].life_data()), (Some(900.0), None));
    let refused = |text: String, needles: &[&str]| {
        let e = parse_drives(&text).unwrap_err().to_string();
        for n in needles {
            assert!(e.contains(n), "{e:?} lacks {n:?}");
        }
    };
    refused(
        ok.replace(r#"["rv", "rv", null"#, r#"["rv", "cyclo", null"#),
        &["reducer_type", "joint 2", "\"rv\", \"harmonic\""],
    );
    refused(ok.replace(r#"["rv", "rv", null"#, r#"["rv", 1, null"#), &["reducer_type", "joint 2"]);
    refused(
        ok.replace("[6000, 6000, null, 7000", "[6000, null, null, 7000"),
        &["reducer_rated_life_h", "joint 2", "all four"],
    );
    refused(ok.replace("[15, 15, null", "[15, 0, null"), &["reducer_rated_speed_rpm", "joint 2", "[1e-3, 9.5e6] rpm"]);
    refused(ok.replace("[15, 15, null", "[15, 5e-324, null"), &["reducer_rated_speed_rpm", "joint 2"]);
    refused(
        ok.replace("[2500, null, 900", "[2500, null, 1e-300"),
        &["reducer_peak_torque_nm", "joint 3", "[1e-3, 1e15] N·m"],
    );
    refused(ok.replace("[15, 15, null", "[15, -3, null"), &["reducer_rated_speed_rpm", "joint 2"]);
    refused(ok.replace("[15, 15, null", "[15, 1e999, null"), &["reducer_rated_speed_rpm", "joint 2"]);
    refused(
        ok.replace("[1000, 1000, null", "[1000, 1e308, null"),
        &["reducer_rated_torque_nm", "joint 2", "1e15", "1e308 must"],
    );
    refused(ok.replace("[6000, 6000, null", "[6000, 1e300, null"), &["reducer_rated_life_h", "joint 2", "[1, 1e9] h"]);
    refused(ok.replace("[15, 15, null", "[15, \"15\", null"), &["reducer_rated_speed_rpm", "joint 2"]);
    refused(
        ok.replace("[2500, null, 900, null, null, null]", "[2500, null, 900, null, null]"),
        &["reducer_peak_torque_nm", "6 entries"],
    );
    refused(
        ok.replace("\"reducer_peak_torque_nm\"", "\"reducer_peak_torque\""),
        &["unknown key `reducer_peak_torque`"],
    );
    refused(
        ok.replace(" }", r#", "reducer_type": ["rv", "rv", null, "harmonic", null, null] }"#),
        &["reducer_type", "twice"],
    );
    // An average limit needs the maker's formula, so the type.
    refused(
        format!(r#"{{ {base}, "reducer_average_torque_nm": [null, null, 5, null, null, null] }}"#),
        &["reducer_average_torque_nm", "joint 3", "reducer_type"],
    );
    // A type alone asks for a life the file cannot give.
    refused(
        format!(r#"{{ {base}, "reducer_type": ["rv", null, null, null, null, null] }}"#),
        &["reducer_rated_torque_nm", "joint 1"],
    );
    // The example file reads, with reducer data on every joint, marked illustrative.
    let text = std::fs::read_to_string(EXAMPLE).unwrap();
    assert!(text.contains("ILLUSTRATIVE"));
    let d = parse_drives(&text).unwrap();
    assert!(d.reducer.iter().all(|r| r.life_data().is_some()));
}

#[test]
fn service_patterns_outside_a_day_and_a_year_are_refused_by_name() {
    for (h, d) in [(25.0, 240.0), (16.0, 400.0), (0.0, 240.0), (16.0, -1.0), (f64::NAN, 240.0), (1e-300, 1e-300)] {
        let e = Service::new(h, d).unwrap_err().to_string();
        assert!(e.contains("service"), "{e}");
    }
    assert!(Service::new(24.0, 366.0).is_ok());
}
