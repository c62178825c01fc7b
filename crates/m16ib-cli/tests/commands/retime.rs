//! `m16ib retime` and `m16ib lift --time min` as a user runs them.

use crate::support::{json, m16ib, s};

const LIMITS: &str =
    r#"{ "acceleration_deg_s2": [200, 200, 200, 400, 400, 600], "torque_nm": [100, 300, 80, 20, 20, 10] }"#;

#[test]
fn retime_writes_the_fastest_motion_along_the_lift_s_path() {
    let dir = scratch!("lift");
    let plan = dir.join("plan");
    assert!(m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(&plan)]).status.success());
    let limits = dir.join("limits.json");
    std::fs::write(&limits, LIMITS).unwrap();
    let out = dir.join("out");
    let o = m16ib(&[
        "retime",
        "--trj",
        s(&plan.join("lift.csv")),
        "--limits",
        s(&limits),
        "--dt",
        "0.002",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("the fastest motion along its path takes") && stdout.contains("joint 2 torque"),
        "{stdout}"
    );
    for f in [
        "lift.retimed.csv",
        "lift.retimed.trj",
        "lift.retimed.summary.json",
        "lift.retimed.mcap",
        "plots/fig14_phase_plane.png",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let summary = json(&out.join("lift.retimed.summary.json"));
    assert_eq!(summary["command"], "retime");
    assert_eq!(summary["within_limits"], true, "{summary}");
    let d = summary["duration_s"].as_f64().unwrap();
    assert!(d > 0.5 && d < 1.5, "{d} s");
    // The CSV's torques within the limits file's (the summary checked them too).
    let text = std::fs::read_to_string(out.join("lift.retimed.csv")).unwrap();
    let limits = [100.0, 300.0, 80.0, 20.0, 20.0, 10.0];
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        for j in 0..6 {
            assert!(v[19 + j].abs() <= limits[j], "joint {} torque {}", j + 1, v[19 + j]);
        }
    }
}

#[test]
fn lift_time_min_finds_the_shortest_cycloid_and_names_what_binds() {
    let dir = scratch!("min");
    let limits = dir.join("limits.json");
    std::fs::write(&limits, LIMITS).unwrap();
    let out = dir.join("out");
    let o = m16ib(&["lift", "--time", "min", "--limits", s(&limits), "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("the shortest duration is") && stdout.contains("joint 2 torque"), "{stdout}");
    let summary = json(&out.join("lift.summary.json"));
    assert_eq!(summary["within_limits"], true);
    assert_eq!(summary["points"], 251);
    // No limit that depends on the duration: nothing to find (exit 2, nothing written).
    let none = dir.join("none.json");
    std::fs::write(&none, r#"{ "speed_deg_s": [null, null, null, null, null, null] }"#).unwrap();
    let out2 = dir.join("out2");
    let o = m16ib(&["lift", "--time", "min", "--limits", s(&none), "--out", s(&out2)]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no limit binds"));
    assert!(!out2.exists());
    let o = m16ib(&["lift", "--time", "fast", "--out", s(&out2)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("min"));
}

#[test]
fn retime_refuses_a_path_that_stands_still_and_impossible_limits() {
    let dir = scratch!("bad");
    let trj = dir.join("still.trj");
    std::fs::write(
        &trj,
        "         3    0.04000 \n0.1 0.2 0.3 0.4 0.5 0.6 1\n0.1 0.2 0.3 0.4 0.5 0.6 1\n0.2 0.3 0.4 0.5 0.6 0.7 1\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = m16ib(&["retime", "--trj", s(&trj), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("samples 0 and 1"));
    assert!(!out.exists());
    let plan = dir.join("plan");
    assert!(m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(&plan)]).status.success());
    let tight = dir.join("tight.json");
    std::fs::write(&tight, r#"{ "torque_nm": [100, 10, 80, 20, 20, 10] }"#).unwrap();
    let o = m16ib(&["retime", "--trj", s(&plan.join("lift.csv")), "--limits", s(&tight), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("joint 2") && err.contains("static torque"), "{err}");
    assert!(!out.exists());
}

#[test]
fn lift_profile_optimal_retimes_the_exact_line() {
    let dir = scratch!("optimal");
    let limits = dir.join("limits.json");
    std::fs::write(&limits, LIMITS).unwrap();
    let out = dir.join("out");
    let o =
        m16ib(&["lift", "--profile", "optimal", "--limits", s(&limits), "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("the fastest motion along the line takes"), "{stdout}");
    let summary = json(&out.join("lift.summary.json"));
    assert_eq!(summary["within_limits"], true);
    assert!(summary["duration_s"].as_f64().unwrap() < 1.0);
    // --profile optimal and an explicit --time contradict each other.
    let o = m16ib(&["lift", "--profile", "optimal", "--time", "5", "--out", s(&dir.join("x"))]);
    assert_eq!(o.status.code(), Some(2));
}
