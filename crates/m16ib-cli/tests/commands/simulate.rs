//! `m16ib simulate` as a user runs it: the plan of `m16ib lift` replayed
//! through forward dynamics, its files, and bad input.

use crate::support::{m16ib, s};
use std::path::{Path, PathBuf};

/// The report's plan, as `lift.csv` in `dir`.
fn plan(dir: &Path) -> PathBuf {
    let o = m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(dir)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir.join("lift.csv")
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    v.sort();
    v
}

#[test]
fn the_lift_replayed_stays_on_its_plan() {
    let dir = scratch!("lift");
    let csv = plan(&dir);
    let out = dir.join("sim");
    let o = m16ib(&["simulate", "--csv", s(&csv), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("PD loop") && stdout.contains("kp = ["), "{stdout}");
    assert_eq!(files(&out), ["lift.sim.csv", "lift.sim.layout.json", "lift.sim.mcap", "plots"]);
    assert!(files(&out.join("plots")).contains(&"lift.sim_tracking_error.png".to_string()));
    let text = std::fs::read_to_string(out.join("lift.sim.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 25);
    assert_eq!(
        (header[0], header[1], header[7], header[13], header[19], header[24]),
        ("t", "q1", "qd1", "tau1", "err1", "err6")
    );
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 251);
    let worst = rows.iter().flat_map(|r| r[19..25].iter().map(|e| e.abs())).fold(0.0, f64::max);
    assert!(worst < 1e-5, "tracking error {worst} rad");
    // The MCAP carries the plan beside the simulation.
    let log = std::fs::read(out.join("lift.sim.mcap")).unwrap();
    let summary = mcap::Summary::read(&log).unwrap().unwrap();
    let topics: Vec<&str> = summary.channels.values().map(|c| c.topic.as_str()).collect();
    for t in ["/tf", "/plan/tf", "/plan/scene", "/plan/joint_states", "/joint_states"] {
        assert!(topics.contains(&t), "{t} missing from {topics:?}");
    }
}

#[test]
fn open_loop_and_given_gains_are_reported() {
    let dir = scratch!("gains");
    let csv = plan(&dir);
    let out = dir.join("o");
    let o = m16ib(&["simulate", "--csv", s(&csv), "--open-loop", "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("open loop"));
    let g = "1e5,1e5,4e4,5e3,4e3,4e2";
    let o = m16ib(&["simulate", "--csv", s(&csv), "--kp", g, "--no-mcap", "--no-plots", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("kp = [1.0000e5, 1.0000e5, 4.0000e4"));
}

/// Refused with exit `code`, a message mentioning `needle`, and no output folder.
fn refused(dir: &Path, args: &[&str], code: i32, needle: &str) {
    let out = dir.join("never");
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", s(&out)]);
    let o = m16ib(&all);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(stderr.contains(needle), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "{args:?} left {}", out.display());
}

#[test]
fn bad_input_is_refused_by_name_and_writes_nothing() {
    let dir = scratch!("bad");
    let csv = plan(&dir);
    let c = s(&csv);
    refused(&dir, &["--csv", c, "--kp", "1,2,-3,4,5,6"], 2, "--kp");
    refused(&dir, &["--csv", c, "--kd", "1,2,3,4,NaN,6"], 2, "--kd");
    refused(&dir, &["--csv", c, "--substeps", "0"], 2, "--substeps");
    refused(&dir, &["--csv", c, "--open-loop", "--kp", "1,1,1,1,1,1"], 2, "--open-loop");
    // Without the tau columns (a CSV of angles only).
    let text = std::fs::read_to_string(&csv).unwrap();
    let short: String =
        text.lines().map(|l| l.split(',').take(7).collect::<Vec<_>>().join(",") + "\n").collect::<String>();
    let angles = dir.join("angles.csv");
    std::fs::write(&angles, short).unwrap();
    refused(&dir, &["--csv", s(&angles)], 2, "tau");
    // A time column that is not uniform.
    let mut rows: Vec<String> = text.lines().map(String::from).collect();
    rows[10] = rows[10].replacen("0.36", "0.37", 1);
    let uneven = dir.join("uneven.csv");
    std::fs::write(&uneven, rows.join("\n") + "\n").unwrap();
    refused(&dir, &["--csv", s(&uneven)], 1, "uneven.csv:11");
    refused(&dir, &["--csv", s(&dir.join("nowhere.csv"))], 1, "nowhere.csv");
}
