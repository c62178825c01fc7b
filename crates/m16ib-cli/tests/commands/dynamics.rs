//! `m16ib dynamics` and the limits verdict (`--limits`, `--strict`) as a user runs them.

use crate::support::{m16ib, s};
use std::path::{Path, PathBuf};
use std::process::Output;

/// `m16ib lift` into `dir` (the report's job), returning dir.
fn lifted(dir: PathBuf) -> PathBuf {
    let o = m16ib(&["lift", "--out", s(&dir)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir
}

/// The rows of a CSV as numbers.
fn rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn torques_of_the_lifts_trj_match_the_lifts_exact_rate_torques() {
    let base = scratch!("trj");
    let lift_dir = lifted(base.join("lift"));
    let out = base.join("dyn");
    let o = m16ib(&["dynamics", "--trj", s(&lift_dir.join("lift.trj")), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    for needle in
        ["m16ib dynamics:", "central rates", "peak |tau|", "range margin", "limits (defaults): none exceeded", "wrote"]
    {
        assert!(text.contains(needle), "output lacks {needle:?}:\n{text}");
    }
    // <stem>.csv, the lift.csv columns, the same t and angles (to the .trj's 9 decimals),
    // torques within 1e-4 N·m of the exact-rate ones (the scheme's error at dt = 0.04 s).
    let names = |dir: &Path| {
        let mut n: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        n.sort();
        n
    };
    assert_eq!(names(&out), ["lift.csv", "lift.layout.json", "lift.mcap", "lift.summary.json", "plots"]);
    assert_eq!(names(&out.join("plots")).len(), 8);
    let bare = base.join("bare");
    let o = m16ib(&["dynamics", "--trj", s(&lift_dir.join("lift.trj")), "--out", s(&bare), "--no-mcap", "--no-plots"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(names(&bare), ["lift.csv", "lift.summary.json"]);
    let header = |p: &Path| std::fs::read_to_string(p).unwrap().lines().next().unwrap().to_string();
    assert_eq!(header(&out.join("lift.csv")), header(&lift_dir.join("lift.csv")));
    let (got, want) = (rows(&out.join("lift.csv")), rows(&lift_dir.join("lift.csv")));
    assert_eq!(got.len(), 251);
    for (g, w) in got.iter().zip(&want) {
        assert!((g[0] - w[0]).abs() < 1e-12);
        for c in 1..7 {
            assert!((g[c] - w[c]).abs() <= 5e-10 + 1e-15, "t = {}: q{c}", w[0]);
        }
        for c in 19..25 {
            assert!((g[c] - w[c]).abs() < 1e-4, "t = {}: tau{} = {} vs {}", w[0], c - 18, g[c], w[c]);
        }
    }
}

#[test]
fn the_lifts_csv_with_its_own_rates_gives_its_torques_exactly() {
    let base = scratch!("csv");
    let lift_dir = lifted(base.join("lift"));
    let out = base.join("dyn");
    let o = m16ib(&["dynamics", "--trj", s(&lift_dir.join("lift.csv")), "--rates", "file", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(out.join("lift.csv")).unwrap(), std::fs::read(lift_dir.join("lift.csv")).unwrap());
}

/// Runs `dynamics` on a file holding `content` and checks the refusal.
fn refused(name: &str, file: &str, content: &str, extra: &[&str], code: i32, mention: &str) {
    let base = scratch!(name);
    let input = base.join(file);
    std::fs::write(&input, content).unwrap();
    let out = base.join("out");
    let mut args = vec!["dynamics", "--trj", s(&input), "--out", s(&out)];
    args.extend_from_slice(extra);
    let o = m16ib(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{name}: {stderr}");
    assert!(!stderr.contains("panicked"), "{name} panicked: {stderr}");
    assert!(stderr.contains(mention), "{name}: {stderr:?} does not mention {mention:?}");
    assert!(!out.exists(), "{name} left {} behind", out.display());
}

const ROW: &str = "1.951302704 -0.883049799 -2.258167628 -2.761086164 1.571145357 -3.141452841 1.000000000\n";

#[test]
fn malformed_trajectory_files_are_refused_with_file_and_line_and_no_output() {
    let rows = |n| ROW.repeat(n);
    let at = |file: &str, line: usize| format!("{file}:{line}: ");
    refused("empty", "e.trj", "", &[], 1, &at("e.trj", 1));
    refused(
        "count-big",
        "a.trj",
        &format!("5 0.04\n{}", rows(4)),
        &[],
        1,
        &(at("a.trj", 6) + "the file ends after 4 points"),
    );
    refused("count-small", "b.trj", &format!("3 0.04\n{}", rows(4)), &[], 1, &(at("b.trj", 5) + "point 4 is one more"));
    refused("count-huge", "c.trj", &format!("999999999999 0.04\n{}", rows(2)), &[], 1, &at("c.trj", 1));
    refused(
        "six",
        "d.trj",
        &format!("4 0.04\n{}1 2 3 4 5 6\n", rows(3)),
        &[],
        1,
        &(at("d.trj", 5) + "expected 7 numbers (six joint angles in rad and the tool command), found 6 numbers"),
    );
    refused("eight", "f.trj", &format!("4 0.04\n{}1 2 3 4 5 6 7 8\n", rows(3)), &[], 1, "found 8 numbers");
    refused(
        "nan",
        "g.trj",
        &format!("4 0.04\n{}1 2 NaN 4 5 6 7\n", rows(3)),
        &[],
        1,
        &(at("g.trj", 5) + "field 3 is NaN"),
    );
    refused(
        "inf",
        "h.trj",
        &format!("4 0.04\ninf 2 3 4 5 6 7\n{}", rows(3)),
        &[],
        1,
        &(at("h.trj", 2) + "field 1 is inf"),
    );
    refused("text", "i.trj", &format!("4 0.04\n{}one 2 3 4 5 6 7\n", rows(3)), &[], 1, "field 1 `one` is not a number");
    refused("dt-zero", "j.trj", &format!("4 0\n{}", rows(4)), &[], 1, &(at("j.trj", 1) + "dT = 0 s must be > 0"));
    refused("dt-neg", "k.trj", &format!("4 -0.04\n{}", rows(4)), &[], 1, "must be > 0");
    refused(
        "csv-header",
        "l.csv",
        "t,q1,q2\n0,1,2\n",
        &[],
        1,
        &(at("l.csv", 1) + "no column `q3`: a trajectory needs all six of q1…q6"),
    );
    refused(
        "csv-grid",
        "m.csv",
        "t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n0.3,0,0,0,0,0,0\n1,0,0,0,0,0,0\n",
        &[],
        1,
        &at("m.csv", 3),
    );
    // Usage errors: exit 2.
    refused("few", "o.trj", &format!("3 0.04\n{}", rows(3)), &[], 2, "--rates central");
    refused("no-rates", "p.trj", &format!("4 0.04\n{}", rows(4)), &["--rates", "file"], 2, "--rates file");
    refused("mass", "q.trj", &format!("4 0.04\n{}", rows(4)), &["--mass", "-1"], 2, "--mass");
    refused("rates-name", "r.trj", &format!("4 0.04\n{}", rows(4)), &["--rates", "magic"], 2, "--rates");
}

#[test]
fn a_missing_file_is_refused_without_output() {
    let base = scratch!("missing");
    let out = base.join("out");
    let missing = base.join("nowhere.trj");
    let o = m16ib(&["dynamics", "--trj", s(&missing), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains(&format!("cannot read {}", missing.display())), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn the_output_never_replaces_its_input() {
    let base = scratch!("same");
    let lift_dir = lifted(base.join("lift"));
    let before = std::fs::read(lift_dir.join("lift.csv")).unwrap();
    let o = m16ib(&["dynamics", "--trj", s(&lift_dir.join("lift.csv")), "--out", s(&lift_dir)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("would overwrite the input"));
    assert_eq!(std::fs::read(lift_dir.join("lift.csv")).unwrap(), before);
}

fn limits_file(dir: &Path, json: &str) -> PathBuf {
    let p = dir.join("limits.json");
    std::fs::write(&p, json).unwrap();
    p
}

#[test]
fn exceeded_limits_are_listed_and_strict_makes_the_exit_code_3() {
    let base = scratch!("limits");
    let lift_dir = lifted(base.join("lift"));
    let trj = lift_dir.join("lift.trj");
    // Joint 2 carries ≈ 245 N·m; joint 2's peak speed is ≈ 5.96 °/s.
    let lim = limits_file(
        &base,
        r#"{"torque_nm": [1000, 200, 1000, 1000, 1000, 1000], "speed_deg_s": [165, 5, 175, 350, 340, 520]}"#,
    );
    for (strict, code) in [(false, 0), (true, 3)] {
        let out = base.join(format!("out-{strict}"));
        let mut args = vec!["dynamics", "--trj", s(&trj), "--out", s(&out), "--limits", s(&lim)];
        if strict {
            args.push("--strict");
        }
        let o = m16ib(&args);
        assert_eq!(o.status.code(), Some(code), "{}", String::from_utf8_lossy(&o.stderr));
        let text = stdout(&o);
        assert!(text.contains("2 exceeded"), "{text}");
        let speed = text.lines().find(|l| l.contains("exceeded: joint 2 speed")).expect(&text);
        assert!(speed.contains("limit -5.0000 °/s") || speed.contains("limit 5.0000 °/s"), "{speed}");
        let torque = text.lines().find(|l| l.contains("exceeded: joint 2 torque")).expect(&text);
        let peak: f64 = torque.split(": ").nth(2).unwrap().split(' ').next().unwrap().parse().unwrap();
        assert!((peak.abs() - 244.9).abs() < 0.5, "{torque}");
        assert!(torque.contains("limit -200.0000 N·m") || torque.contains("limit 200.0000 N·m"), "{torque}");
        // The summary's limit column shows the file's speed limit.
        let row2 = text.lines().find(|l| l.trim_start().starts_with("2 ")).unwrap();
        assert_eq!(row2.split_whitespace().nth(4), Some("5.0"), "{row2}");
        // Outputs are written either way.
        assert!(out.join("lift.csv").exists());
        assert_eq!(String::from_utf8_lossy(&o.stderr).contains("limit(s) exceeded (--strict)"), strict);
    }
    // Within the limits, --strict exits 0.
    let ok = limits_file(&base, r#"{"torque_nm": [1000, 1000, 1000, 1000, 1000, 1000]}"#);
    let o = m16ib(&["dynamics", "--trj", s(&trj), "--out", s(&base.join("ok")), "--limits", s(&ok), "--strict"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains(
        "none exceeded; checked angle (6 joints), speed (6 joints), torque (6 joints); no acceleration limits"
    ));
}

#[test]
fn lift_takes_the_same_limits_and_strict() {
    let base = scratch!("lift-limits");
    let lim = limits_file(&base, r#"{"torque_nm": [null, 200, null, null, null, null]}"#);
    let out = base.join("out");
    let o = m16ib(&["lift", "--out", s(&out), "--limits", s(&lim), "--strict"]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout(&o).contains("exceeded: joint 2 torque"));
    assert!(out.join("lift.trj").exists() && out.join("lift.csv").exists());
    let o = m16ib(&["lift", "--out", s(&out), "--limits", s(&lim)]);
    assert_eq!(o.status.code(), Some(0));
}

#[test]
fn a_bad_limits_file_is_refused_by_key_before_anything_is_written() {
    let base = scratch!("bad-limits");
    let lift_dir = lifted(base.join("lift"));
    for (json, mention) in [
        ("{\n  \"torque\": [1, 2, 3, 4, 5, 6]\n}", "limits.json:2: unknown key `torque`"),
        ("{\n  \"speed_deg_s\": [1, 2, 3, -4, 5, 6]\n}", "limits.json:2: `speed_deg_s`: joint 4"),
        ("{\n  \"torque_nm\": [1, 2, 3]\n}", "`torque_nm`: expected 6 entries"),
        ("{ \"torque_nm\": [1, 2, 3, 4, 5, 6], }", "limits.json:1: not a limits file: trailing comma"),
    ] {
        let lim = limits_file(&base, json);
        for cmd in ["dynamics", "lift"] {
            let out = base.join(format!("out-{cmd}"));
            let trj = lift_dir.join("lift.trj");
            let mut args = vec![cmd, "--out", s(&out), "--limits", s(&lim)];
            if cmd == "dynamics" {
                args.extend_from_slice(&["--trj", s(&trj)]);
            }
            let o = m16ib(&args);
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{cmd} {json}: {stderr}");
            assert!(stderr.contains(mention), "{cmd}: {stderr:?} does not mention {mention:?}");
            assert!(!out.exists(), "{cmd} {json} left output behind");
        }
    }
}
