//! `--drives` and `STEM.summary.json` as a user meets them: the example
//! drives file on the report's lift, the motor columns and figures, the
//! duty cycle, limits under `--strict`, and bad drives files.

use crate::support::{json, m16ib, s};
use std::path::Path;

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/drives-m16ib-illustrative.json");

fn columns(csv: &Path, from: usize) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(csv).unwrap();
    text.lines().skip(1).map(|l| l.split(',').skip(from).map(|f| f.parse().unwrap()).collect()).collect()
}

#[test]
fn the_lift_with_the_example_drives_sizes_every_motor() {
    let dir = scratch!("lift");
    let out = dir.join("out");
    let o = m16ib(&["lift", "--drives", EXAMPLE, "--dwell", "5", "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("RMS cycle") && stdout.contains("(dwell 5 s)"), "{stdout}");
    let csv = out.join("lift.csv");
    let header = std::fs::read_to_string(&csv).unwrap().lines().next().unwrap().to_string();
    assert_eq!(header.split(',').count(), 37);
    assert!(header.contains(",tau6,tau_motor1,") && header.ends_with(",speed_motor6"));

    // The motor columns follow the model from the CSV's own joint columns (N from the example file).
    let drives: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(EXAMPLE).unwrap()).unwrap();
    let n: Vec<f64> = (0..6).map(|i| drives["gear_ratio"][i].as_f64().unwrap()).collect();
    let rows = columns(&csv, 0);
    for r in &rows {
        for i in 0..6 {
            assert_eq!(r[31 + i], n[i] * r[7 + i], "speed_motor{} = N·qd", i + 1);
        }
    }
    let summary = json(&out.join("lift.summary.json"));
    assert_eq!(summary["command"], "lift");
    assert_eq!(summary["motors"]["dwell_s"], 5.0);
    for i in 0..6 {
        let m = &summary["motors"]["joints"][i];
        let peak = rows.iter().map(|r| r[25 + i].abs()).fold(0.0, f64::max);
        assert_eq!(m["peak_torque_nm"].as_f64().unwrap(), peak);
        // Holding the final pose a while lowers (or keeps) the RMS of a motion that starts and ends at rest.
        assert!(m["rms_torque_cycle_nm"].as_f64().unwrap() <= m["rms_torque_motion_nm"].as_f64().unwrap() * 1.5);
        assert!(m["rms_use_percent"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn every_run_writes_its_summary_json_with_or_without_drives() {
    let dir = scratch!("plain");
    let out = dir.join("out");
    let o = m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = json(&out.join("lift.summary.json"));
    assert!(summary["motors"].is_null());
    assert_eq!(summary["joints"].as_array().unwrap().len(), 6);
    assert!(summary["ik_iterations_max"].as_u64().unwrap() >= 1);
    // dynamics of that CSV: its own summary, with drives too.
    let dyn_out = dir.join("dyn");
    let o = m16ib(&[
        "dynamics",
        "--trj",
        s(&out.join("lift.csv")),
        "--rates",
        "file",
        "--drives",
        EXAMPLE,
        "--no-mcap",
        "--no-plots",
        "--out",
        s(&dyn_out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = json(&dyn_out.join("lift.summary.json"));
    assert_eq!(d["command"], "dynamics");
    assert!(d["ik_iterations_max"].is_null());
    assert_eq!(d["motors"]["joints"].as_array().unwrap().len(), 6);
    // The same rates and torques as the lift's: the same joint peaks.
    for i in 0..6 {
        assert_eq!(d["joints"][i]["peak_torque_nm"], summary["joints"][i]["peak_torque_nm"]);
    }
}

#[test]
fn motor_limits_exceeded_are_listed_and_strict_exits_3() {
    let dir = scratch!("strict");
    let tight = dir.join("tight.json");
    std::fs::write(
        &tight,
        r#"{ "gear_ratio": [100, 100, 100, 100, 100, 100], "rated_torque_nm": [null, 0.5, null, null, null, null],
             "peak_torque_nm": [null, 1, null, null, null, null], "max_speed_rpm": [null, 10, null, null, null, null] }"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = m16ib(&["lift", "--drives", s(&tight), "--strict", "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    for needle in ["motor 2 peak torque", "motor 2 RMS torque", "motor 2 speed", "3 exceeded"] {
        assert!(stdout.contains(needle), "{needle:?} not in {stdout}");
    }
    let summary = json(&out.join("lift.summary.json"));
    assert_eq!(summary["within_limits"], false);
    let q: Vec<&str> =
        summary["motors"]["exceeded"].as_array().unwrap().iter().map(|e| e["quantity"].as_str().unwrap()).collect();
    assert_eq!(q, ["motor_peak_torque", "motor_rms_torque", "motor_speed"]);
}

#[test]
fn bad_drives_files_are_refused_by_key_joint_and_line_and_nothing_is_written() {
    let dir = scratch!("bad");
    for (i, (text, needles)) in [
        ("{ \"gear_ratio\": [100, 100, 100, 100, 100] }", vec![":1:", "`gear_ratio`", "found 5"]),
        (
            "{ \"gear_ratio\": [100, 100, 100, 100, 100, 100],\n \"efficiency\": [1, 1, 1, 1, 1, 1.5] }",
            vec![":2:", "`efficiency`: joint 6"],
        ),
        (
            "{ \"gear_ratio\": [100, 100, 100, 100, 100, 100],\n \"torque\": [1, 1, 1, 1, 1, 1] }",
            vec![":2:", "unknown key `torque`"],
        ),
        ("{ \"gear_ratio\": [100, 100, 0, 100, 100, 100] }", vec!["`gear_ratio`: joint 3", "> 0"]),
    ]
    .into_iter()
    .enumerate()
    {
        let file = dir.join(format!("bad{i}.json"));
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("out{i}"));
        let o = m16ib(&["lift", "--drives", s(&file), "--out", s(&out)]);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(s(&file)), "{err}");
        for n in needles {
            assert!(err.contains(n), "{n:?} not in {err}");
        }
        assert!(!out.exists(), "nothing is written for a bad drives file");
    }
    // --dwell needs --drives; a negative dwell is refused by name.
    let o = m16ib(&["lift", "--dwell", "3", "--out", s(&dir.join("x"))]);
    assert_eq!(o.status.code(), Some(2));
    let o = m16ib(&["lift", "--drives", EXAMPLE, "--dwell", "-1", "--out", s(&dir.join("y"))]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--dwell"));
    assert!(!dir.join("y").exists());
}

#[test]
fn simulate_with_drives_follows_the_plan_with_the_rotors_on_board() {
    let dir = scratch!("sim");
    let plan_dir = dir.join("plan");
    let o = m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(&plan_dir)]);
    assert!(o.status.success());
    let out = dir.join("sim");
    let csv = plan_dir.join("lift.csv");
    let o = m16ib(&["simulate", "--csv", s(&csv), "--drives", EXAMPLE, "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The feed-forward with the rotors' torque N²J_m q̈ keeps the arm on the plan.
    let rows = columns(&out.join("lift.sim.csv"), 19);
    let worst = rows.iter().flat_map(|r| r.iter().map(|e| e.abs())).fold(0.0, f64::max);
    assert!(worst < 1e-6, "tracking error {worst} rad with drives");
    // The applied torque is the plan's plus N²J_m q̈ (the loop adds next to nothing).
    let plan_rows = columns(&csv, 0);
    let sim_rows = columns(&out.join("lift.sim.csv"), 0);
    let drives: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(EXAMPLE).unwrap()).unwrap();
    let (mut with_rotor, mut without) = (0.0_f64, 0.0_f64);
    for (p, r) in plan_rows.iter().zip(&sim_rows) {
        for i in 0..6 {
            let n = drives["gear_ratio"][i].as_f64().unwrap();
            let jm = drives["rotor_inertia_kgm2"][i].as_f64().unwrap();
            let expected = p[19 + i] + n * n * jm * p[13 + i];
            with_rotor = with_rotor.max((r[13 + i] - expected).abs());
            without = without.max((r[13 + i] - p[19 + i]).abs());
        }
    }
    assert!(with_rotor < 1e-2 && without > 10.0 * with_rotor, "{with_rotor} vs {without} N·m");
}

#[test]
fn with_drives_the_figures_include_the_motors_operating_points() {
    let dir = scratch!("fig");
    let out = dir.join("out");
    let o = m16ib(&["lift", "--drives", EXAMPLE, "--no-mcap", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let png = std::fs::read(out.join("plots/fig13_motor_operating_points.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // With reducer data, Fig. 15 too: 1000 × 640, as the others.
    let png = std::fs::read(out.join("plots/fig15_reducer_life.png")).unwrap();
    assert_eq!((&png[..8], &png[16..24]), (&b"\x89PNG\r\n\x1a\n"[..], &[0, 0, 3, 0xe8, 0, 0, 2, 0x80][..]));
    // Without drives there is no Fig. 13 and no Fig. 15; without reducer data no Fig. 15.
    let plain = dir.join("plain");
    assert!(m16ib(&["lift", "--no-mcap", "--out", s(&plain)]).status.success());
    assert!(!plain.join("plots/fig13_motor_operating_points.png").exists());
    assert!(!plain.join("plots/fig15_reducer_life.png").exists());
    let motors_only = dir.join("motors.json");
    std::fs::write(&motors_only, r#"{"gear_ratio": [100, 100, 100, 50, 50, 50]}"#).unwrap();
    let bare = dir.join("bare");
    assert!(m16ib(&["lift", "--drives", s(&motors_only), "--no-mcap", "--out", s(&bare)]).status.success());
    assert!(bare.join("plots/fig13_motor_operating_points.png").exists());
    assert!(!bare.join("plots/fig15_reducer_life.png").exists());
}

#[test]
fn with_drives_the_mcap_has_a_motors_channel_with_the_csv_s_figures() {
    let dir = scratch!("mcap");
    let out = dir.join("out");
    let o = m16ib(&["lift", "--drives", EXAMPLE, "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let log = std::fs::read(out.join("lift.mcap")).unwrap();
    let rows = columns(&out.join("lift.csv"), 0);
    let drives: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(EXAMPLE).unwrap()).unwrap();
    let mut k = 0;
    for m in mcap::MessageStream::new(&log).unwrap() {
        let m = m.unwrap();
        if m.channel.topic != "/motors" {
            continue;
        }
        assert_eq!(m.channel.schema.as_ref().unwrap().name, "m16ib.MotorStates");
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        for i in 0..6 {
            let motor = &v["motors"][i];
            assert_eq!(motor["torque"].as_f64().unwrap(), rows[k][25 + i]);
            assert_eq!(motor["speed"].as_f64().unwrap(), rows[k][31 + i]);
            let peak = drives["peak_torque_nm"][i].as_f64().unwrap();
            let share = motor["torque_use"].as_f64().unwrap();
            assert!((share - 100.0 * rows[k][25 + i].abs() / peak).abs() < 1e-12);
        }
        k += 1;
    }
    assert_eq!(k, rows.len(), "one /motors message per sample");
    // Without drives there is no /motors.
    let plain = dir.join("plain");
    assert!(m16ib(&["lift", "--no-plots", "--out", s(&plain)]).status.success());
    let log = std::fs::read(plain.join("lift.mcap")).unwrap();
    let summary = mcap::Summary::read(&log).unwrap().unwrap();
    assert!(summary.channels.values().all(|c| c.topic != "/motors"));
}

#[test]
fn the_reducers_lives_are_printed_written_and_judged_against_the_target() {
    let dir = scratch!("reducers");
    let out = dir.join("out");
    let run = |extra: &[&str]| {
        let mut args = vec!["lift", "--drives", EXAMPLE, "--dwell", "5", "--no-mcap", "--no-plots", "--out", s(&out)];
        args.extend(extra);
        m16ib(&args)
    };
    let o = run(&["--service", "16,240"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("years at 16 h/day, 240 days/year") && stdout.contains("(the joint does not move)"),
        "{stdout}"
    );
    let summary = json(&out.join("lift.summary.json"));
    let r = &summary["reducers"];
    assert_eq!((r["dwell_s"].as_f64(), r["life_target_h"].as_f64()), (Some(5.0), Some(20_000.0)));
    let j2 = &r["joints"][1];
    // Years from hours: 16 h a day, 240 days, of which the motion's 10 of 15 s count (RV).
    let (h, y) = (j2["life_h"].as_f64().unwrap(), j2["life_years"].as_f64().unwrap());
    assert!((y - h / (16.0 * 240.0 * (10.0 / 15.0))).abs() < 1e-9 * y, "{h} {y}");
    assert_eq!(r["joints"][0]["life_reason"], "the joint does not move");
    // A target above a life: listed, not a limit (within_limits holds), and --strict exits 3.
    let target = format!("{}", 2.0 * h);
    let o = run(&["--life-target", &target, "--strict"]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("below the life target"));
    let summary = json(&out.join("lift.summary.json"));
    assert_eq!(summary["within_limits"], true);
    assert_eq!(summary["reducers"]["below_target"][0]["joint"], 2);
    // A reducer limit exceeded is a limit: a peak torque of joint 2 below the lift's peak.
    let mut drives: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(EXAMPLE).unwrap()).unwrap();
    drives["reducer_peak_torque_nm"][1] = 100.0.into();
    let tight = dir.join("tight.json");
    std::fs::write(&tight, drives.to_string()).unwrap();
    let o = m16ib(&["lift", "--drives", s(&tight), "--no-mcap", "--no-plots", "--out", s(&out), "--strict"]);
    assert_eq!(o.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&o.stdout).contains("exceeded: reducer 2 peak torque"));
    let summary = json(&out.join("lift.summary.json"));
    assert_eq!(summary["within_limits"], false);
    assert_eq!(summary["reducers"]["exceeded"][0]["quantity"], "reducer_peak_torque");
}

#[test]
fn bad_service_and_life_target_are_refused_by_flag_and_nothing_is_written() {
    let dir = scratch!("reducer_flags");
    let out = dir.join("out");
    for (flag, value, needle) in [
        ("--service", "25,400", "hours per day"),
        ("--service", "16,400", "days per year"),
        ("--service", "16", "HOURS_PER_DAY,DAYS_PER_YEAR"),
        ("--service", "NaN,240", "not a finite number"),
        ("--service", "-1,240", "hours per day"),
        ("--life-target", "0", "life-target"),
        ("--life-target", "-5", "life-target"),
        ("--life-target", "1e400", "not a finite number"),
        ("--life-target", "many", "not a number"),
    ] {
        let o = m16ib(&["lift", "--drives", EXAMPLE, flag, value, "--no-mcap", "--no-plots", "--out", s(&out)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(flag.trim_start_matches('-')) && err.contains(needle), "{flag} {value}: {err}");
        assert!(!out.exists(), "{flag} {value} wrote {}", out.display());
    }
    // Without --drives there are no reducers to judge.
    let o = m16ib(&["lift", "--service", "16,240", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--drives"));
}
