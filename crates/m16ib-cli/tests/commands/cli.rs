//! The `m16ib` binary as a user runs it.

use crate::support::m16ib;
use std::path::Path;
use std::process::Command;

#[test]
fn lift_writes_trj_and_csv_and_a_summary() {
    let out = scratch_path!("lift-default");
    let o = m16ib(&["lift", "--mass", "2", "--height", "0.2", "--time", "10", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let trj = std::fs::read_to_string(out.join("lift.trj")).unwrap();
    assert_eq!(trj.lines().count(), 252);
    assert!(trj.starts_with("       251    0.04000 \n1.951302704 -0.883049799 -2.258167628 "), "{}", &trj[..80]);
    let csv = std::fs::read_to_string(out.join("lift.csv")).unwrap();
    assert_eq!(csv.lines().count(), 252);
    assert!(csv.starts_with("t,q1,q2,q3,q4,q5,q6,qd1,"));
    let stdout = String::from_utf8_lossy(&o.stdout);
    for needle in ["peak |tau|", "limit", "range margin", "wrote", "took"] {
        assert!(stdout.contains(needle), "summary lacks {needle:?}:\n{stdout}");
    }
    // Joint 2 carries the largest torque, about 245 N·m.
    let row2 = stdout.lines().find(|l| l.trim_start().starts_with("2 ")).unwrap();
    let peak: f64 = row2.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!((peak - 244.9).abs() < 0.5, "{row2}");
    // Only the outputs, no temporaries.
    assert_eq!(names(&out), ["lift.csv", "lift.layout.json", "lift.mcap", "lift.summary.json", "lift.trj", "plots"]);
    assert_eq!(names(&out.join("plots")).len(), 8);
}

/// The sorted entries of a folder.
fn names(dir: &Path) -> Vec<String> {
    let mut n: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    n.sort();
    n
}

#[test]
fn lift_writes_a_foxglove_log_layout_and_figures_unless_told_not_to() {
    let out = scratch_path!("lift-viz");
    let dir = out.to_str().unwrap();
    let o = m16ib(&["lift", "--time", "1", "--dt", "0.05", "--height", "0.02", "--out", dir]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mcap = std::fs::read(out.join("lift.mcap")).unwrap();
    assert!(mcap.starts_with(b"\x89MCAP0\r\n") && mcap.ends_with(b"\x89MCAP0\r\n"));
    let layout = std::fs::read_to_string(out.join("lift.layout.json")).unwrap();
    assert!(layout.contains("\"configById\"") && layout.contains("/joint_states.joints[1].effort"));
    for f in names(&out.join("plots")) {
        assert!(f.ends_with(".png"), "{f}");
        assert!(std::fs::read(out.join("plots").join(&f)).unwrap().starts_with(b"\x89PNG"));
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("lift.mcap") && stdout.contains("fig12_joint_torques.png"), "{stdout}");

    let bare = scratch_path!("lift-no-viz");
    let o = m16ib(&["lift", "--time", "1", "--dt", "0.05", "--no-mcap", "--no-plots", "--out", bare.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(names(&bare), ["lift.csv", "lift.summary.json", "lift.trj"]);

    let only_plots = scratch_path!("lift-no-mcap");
    let o = m16ib(&["lift", "--time", "1", "--dt", "0.05", "--no-mcap", "--out", only_plots.to_str().unwrap()]);
    assert!(o.status.success());
    assert_eq!(names(&only_plots), ["lift.csv", "lift.summary.json", "lift.trj", "plots"]);

    let only_mcap = scratch_path!("lift-no-plots");
    let o = m16ib(&["lift", "--time", "1", "--dt", "0.05", "--no-plots", "--out", only_mcap.to_str().unwrap()]);
    assert!(o.status.success());
    assert_eq!(names(&only_mcap), ["lift.csv", "lift.layout.json", "lift.mcap", "lift.summary.json", "lift.trj"]);
}

#[test]
fn csv_angles_agree_with_the_trj() {
    let out = scratch_path!("lift-agree");
    let o = m16ib(&["lift", "--time", "2", "--dt", "0.01", "--height", "0.05", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let trj = std::fs::read_to_string(out.join("lift.trj")).unwrap();
    let csv = std::fs::read_to_string(out.join("lift.csv")).unwrap();
    assert!(trj.starts_with("       201    0.01000 \n"));
    for (t, c) in trj.lines().skip(1).zip(csv.lines().skip(1)) {
        let tq: Vec<f64> = t.split(' ').map(|f| f.parse().unwrap()).collect();
        let cq: Vec<f64> = c.split(',').map(|f| f.parse().unwrap()).collect();
        for i in 0..6 {
            assert!((tq[i] - cq[1 + i]).abs() <= 5e-10 + 1e-15);
        }
    }
}

/// Runs `lift` with `args` into a fresh folder and checks the refusal.
fn refused(name: &str, args: &[&str], mention: &str) {
    let out = scratch_path!(name);
    let mut all = vec!["lift"];
    all.extend_from_slice(args);
    let out_s = out.to_str().unwrap().to_string();
    if !args.contains(&"--out") {
        all.extend_from_slice(&["--out", &out_s]);
    }
    let o = m16ib(&all);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} was accepted");
    assert!(o.status.code().is_some(), "{args:?} killed the process (panic or signal)");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    assert!(stderr.contains(mention), "{args:?}: message does not mention {mention:?}: {stderr}");
    assert!(!out.exists(), "{args:?} left {} behind", out.display());
}

#[test]
fn bad_numbers_are_refused_by_name() {
    refused("neg-mass", &["--mass", "-2"], "--mass");
    refused("nan-mass", &["--mass", "NaN"], "--mass");
    refused("inf-mass", &["--mass", "inf"], "--mass");
    refused("text-mass", &["--mass", "two"], "--mass");
    refused("neg-height", &["--height", "-0.2"], "--height");
    refused("text-height", &["--height", "0.2m"], "--height");
    refused("zero-time", &["--time", "0"], "--time");
    refused("neg-time", &["--time", "-10"], "--time");
    refused("zero-dt", &["--dt", "0"], "--dt");
    refused("neg-dt", &["--dt", "-0.04"], "--dt");
    refused("big-dt", &["--dt", "10"], "--dt");
    refused("odd-dt", &["--dt", "0.03"], "--dt");
    refused("tiny-dt", &["--dt", "1e-9"], "--dt");
    refused("short-start", &["--start", "1,2"], "--start");
    refused("zero-direction", &["--direction", "0,0,0"], "--direction");
    refused("bad-rates", &["--rates", "magic"], "--rates");
    refused("minus-inf-mass", &["--mass", "-inf"], "--mass");
}

#[test]
fn values_beginning_with_a_minus_sign_parse() {
    // The README's own default start, and other vectors whose first number is negative.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("minus-values");
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.to_str().unwrap();
    for args in [
        &["--start", "-0.2,0.6,0.38"][..],
        &["--direction", "-0,0,1"][..],
        &["--q0", "1.951302704,-0.901889446,-2.209582814,-2.760929807,1.598761828,-3.130403303"][..],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_m16ib"))
            .args(["lift", "--no-mcap", "--no-plots", "--out", out])
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn an_unreachable_height_names_the_path_point() {
    refused("too-high", &["--height", "5"], "path point");
    refused("too-high-2", &["--height", "5"], "out of reach");
}

#[test]
fn an_unwritable_output_is_refused_without_leftovers() {
    let base = scratch_path!("unwritable");
    std::fs::create_dir_all(&base).unwrap();
    let file = base.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let target = file.join("sub");
    let o = m16ib(&["lift", "--out", target.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("output folder") && stderr.contains("a-file"), "{stderr}");
    let names: Vec<_> = std::fs::read_dir(&base).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["a-file"]);
}

#[test]
fn a_failed_run_keeps_earlier_outputs_intact() {
    let out = scratch_path!("keep-earlier");
    let dir = out.to_str().unwrap();
    assert!(m16ib(&["lift", "--out", dir]).status.success());
    let before = std::fs::read(out.join("lift.trj")).unwrap();
    let o = m16ib(&["lift", "--height", "5", "--out", dir]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read(out.join("lift.trj")).unwrap(), before);
    assert_eq!(names(&out), ["lift.csv", "lift.layout.json", "lift.mcap", "lift.summary.json", "lift.trj", "plots"]);
    assert_eq!(names(&out.join("plots")).len(), 8);
}

#[test]
fn a_closed_stdout_does_not_panic() {
    // `m16ib lift | head -1`: the reader goes away before the summary is written.
    let out = scratch_path!("closed-stdout");
    let mut child = Command::new(env!("CARGO_BIN_EXE_m16ib"))
        .args(["lift", "--out", out.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(o.status.code(), Some(0));
    assert!(out.join("lift.trj").exists());
}
