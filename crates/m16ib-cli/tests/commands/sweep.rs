//! `m16ib sweep` as a user meets it: every row equals `m16ib lift` run for that point alone
//! (bit for bit, against its summary file and CSV), in grid order whatever `--jobs`, an
//! unreachable point as a row with lift's own error, `--time min` as `lift --time min`,
//! bad SPECs refused before anything is written, and Ctrl-C leaving no file.

use crate::support::{json, m16ib, s};
use std::path::{Path, PathBuf};
use std::process::Command;

const DRIVES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/drives-m16ib-illustrative.json");

fn limits(dir: &Path) -> PathBuf {
    let p = dir.join("limits.json");
    std::fs::write(&p, r#"{ "torque_nm": [1000, 300, 200, 100, 100, 100] }"#).unwrap();
    p
}

/// The CSV as (header, rows of fields); quoted fields (the reason) unquoted.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            let mut fields = Vec::new();
            let (mut cur, mut quoted) = (String::new(), false);
            let mut chars = l.chars().peekable();
            while let Some(c) = chars.next() {
                match c {
                    '"' if quoted && chars.peek() == Some(&'"') => {
                        cur.push('"');
                        chars.next();
                    }
                    '"' => quoted = !quoted,
                    ',' if !quoted => fields.push(std::mem::take(&mut cur)),
                    c => cur.push(c),
                }
            }
            fields.push(cur);
            fields
        })
        .collect();
    (header, rows)
}

fn field<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    &row[header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"))]
}

fn num(header: &[String], row: &[String], name: &str) -> f64 {
    field(header, row, name).parse().unwrap_or_else(|_| panic!("{name}: {:?}", field(header, row, name)))
}

/// √(∫τ_i² dt / T) by the trapezoid rule from lift.csv's t and tau columns, written out here.
fn rms_from_csv(csv: &Path, joint: usize) -> f64 {
    let text = std::fs::read_to_string(csv).unwrap();
    let cols: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let c = cols.iter().position(|h| *h == format!("tau{joint}")).unwrap();
    let rows: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].parse().unwrap(), f[c].parse().unwrap())
        })
        .collect();
    let mut energy = 0.0;
    for k in 1..rows.len() {
        let ((t0, a), (t1, b)) = (rows[k - 1], rows[k]);
        energy += 0.5 * (t1 - t0) * (b * b + a * a);
    }
    (energy / (rows[rows.len() - 1].0 - rows[0].0)).sqrt()
}

#[test]
fn every_row_is_lift_at_that_point_bit_for_bit() {
    let dir = scratch!("rows");
    let lim = limits(&dir);
    let out = dir.join("out");
    let o = m16ib(&[
        "sweep",
        "--mass",
        "0,7.5",
        "--height",
        "0.2,3",
        "--time",
        "1,10",
        "--limits",
        s(&lim),
        "--drives",
        DRIVES,
        "--dwell",
        "2",
        "--jobs",
        "2",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, rows) = table(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 8);
    let grid: Vec<(&str, &str, &str)> =
        rows.iter().map(|r| (field(&h, r, "mass"), field(&h, r, "height"), field(&h, r, "time"))).collect();
    assert_eq!(
        grid,
        [
            ("0", "0.2", "1"),
            ("0", "0.2", "10"),
            ("0", "3", "1"),
            ("0", "3", "10"),
            ("7.5", "0.2", "1"),
            ("7.5", "0.2", "10"),
            ("7.5", "3", "1"),
            ("7.5", "3", "10")
        ]
    );
    for (k, r) in rows.iter().enumerate() {
        let (m, height, t) = grid[k];
        let one = dir.join(format!("lift{k}"));
        let o = m16ib(&[
            "lift",
            "--mass",
            m,
            "--height",
            height,
            "--time",
            t,
            "--limits",
            s(&lim),
            "--drives",
            DRIVES,
            "--dwell",
            "2",
            "--no-mcap",
            "--no-plots",
            "--out",
            s(&one),
        ]);
        if height == "3" {
            // Out of reach: lift fails, and the row carries its message.
            assert_eq!(o.status.code(), Some(1));
            let reason = field(&h, r, "reason");
            assert!(!reason.is_empty() && String::from_utf8_lossy(&o.stderr).contains(reason), "{reason}");
            assert_eq!(field(&h, r, "feasible"), "false");
            assert_eq!(field(&h, r, "peak_tau2"), "");
            continue;
        }
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let j = json(&one.join("lift.summary.json"));
        for i in 0..6 {
            let joint = &j["joints"][i];
            let motor = &j["motors"]["joints"][i];
            let n = i + 1;
            assert_eq!(num(&h, r, &format!("peak_tau{n}")), joint["peak_torque_nm"].as_f64().unwrap());
            assert_eq!(num(&h, r, &format!("speed_use{n}")), joint["speed_use_percent"].as_f64().unwrap());
            assert_eq!(num(&h, r, &format!("rms_tau{n}")), rms_from_csv(&one.join("lift.csv"), n));
            assert_eq!(num(&h, r, &format!("peak_tau_motor{n}")), motor["peak_torque_nm"].as_f64().unwrap());
            assert_eq!(num(&h, r, &format!("rms_tau_motor{n}")), motor["rms_torque_cycle_nm"].as_f64().unwrap());
            assert_eq!(num(&h, r, &format!("peak_speed_motor_rpm{n}")), motor["peak_speed_rpm"].as_f64().unwrap());
        }
        // The shortest reducer life and its joint, as the single run's summary has them.
        let lives: Vec<(f64, usize)> =
            (0..6).filter_map(|i| j["reducers"]["joints"][i]["life_h"].as_f64().map(|l| (l, i + 1))).collect();
        let shortest = lives.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
        assert_eq!(num(&h, r, "min_reducer_life_h"), shortest.0);
        assert_eq!(num(&h, r, "min_reducer_life_joint"), shortest.1 as f64);
        let margin = (0..6).map(|i| j["joints"][i]["range_margin_rad"].as_f64().unwrap()).fold(f64::INFINITY, f64::min);
        assert_eq!(num(&h, r, "range_margin_deg"), margin.to_degrees());
        let within = j["within_limits"].as_bool().unwrap();
        assert_eq!(field(&h, r, "feasible"), within.to_string());
        if let Some(v) = j["exceeded"].as_array().and_then(|e| e.first()) {
            let name = format!("joint {} {}", v["joint"], v["quantity"].as_str().unwrap());
            assert_eq!(field(&h, r, "binding"), name);
            assert!(field(&h, r, "reason").starts_with(&format!("exceeded: {name}: ")));
        } else {
            assert!(within && field(&h, r, "reason").is_empty());
        }
    }
    // 1 s with 300 N·m on joint 2 is too fast, 10 s is not.
    assert_eq!(field(&h, &rows[0], "binding"), "joint 2 torque");
    assert_eq!(field(&h, &rows[1], "feasible"), "true");
    assert!(out.join("plots/sweep_height_0.2m.png").exists() && out.join("plots/sweep_height_3m.png").exists());
    assert!(out.join("plots/sweep_reducer_life_height_0.2m.png").exists());
    // An unreachable point has no life.
    assert_eq!(field(&h, &rows[2], "min_reducer_life_h"), "");
}

#[test]
fn min_time_rows_are_lift_time_min() {
    let dir = scratch!("min");
    let lim = limits(&dir);
    let out = dir.join("out");
    let o =
        m16ib(&["sweep", "--mass", "2", "--height", "0.2,0.4", "--time", "min", "--limits", s(&lim), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, rows) = table(&out.join("sweep.csv"));
    assert_eq!(h.last().map(String::as_str), Some("reason"));
    assert_eq!(h[h.len() - 2], "min_time");
    for (r, height) in rows.iter().zip(["0.2", "0.4"]) {
        let one = dir.join(format!("lift{height}"));
        let o = m16ib(&[
            "lift",
            "--height",
            height,
            "--time",
            "min",
            "--limits",
            s(&lim),
            "--no-mcap",
            "--no-plots",
            "--out",
            s(&one),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8_lossy(&o.stdout);
        let line = stdout.lines().find(|l| l.contains("the shortest duration is")).unwrap();
        assert!(line.contains(&format!("is {:.6} s", num(&h, r, "min_time"))), "{line}");
        assert!(line.contains(&format!("what binds: {} at", field(&h, r, "binding"))), "{line}");
        let j = json(&one.join("lift.summary.json"));
        assert_eq!(num(&h, r, "peak_tau2"), j["joints"][1]["peak_torque_nm"].as_f64().unwrap());
        assert_eq!(num(&h, r, "time"), num(&h, r, "min_time"));
        assert_eq!(field(&h, r, "feasible"), "true");
    }
    assert!(out.join("plots/sweep_min_time.png").exists());
}

#[test]
fn the_rows_do_not_depend_on_the_threads() {
    let dir = scratch!("jobs");
    let run = |jobs: &str| {
        let out = dir.join(format!("j{jobs}"));
        let o = m16ib(&[
            "sweep",
            "--mass",
            "0:20:2.5",
            "--height",
            "0.1:0.5:0.1",
            "--time",
            "0.8,2,10",
            "--jobs",
            jobs,
            "--no-plots",
            "--out",
            s(&out),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(out.join("sweep.csv")).unwrap()
    };
    let one = run("1");
    assert_eq!(one, run("2"));
    assert_eq!(one, run("3"));
    let text = String::from_utf8(one).unwrap();
    assert_eq!(text.lines().count(), 1 + 9 * 5 * 3);
    // The range's values are the decimals they stand for, the stop included.
    let heights: Vec<&str> = text.lines().skip(1).take(15).map(|l| l.split(',').nth(1).unwrap()).step_by(3).collect();
    assert_eq!(heights, ["0.1", "0.2", "0.3", "0.4", "0.5"]);
    assert!(text.starts_with(
        "mass,height,time,feasible,binding,peak_tau1,peak_tau2,peak_tau3,peak_tau4,peak_tau5,peak_tau6,\
         rms_tau1,rms_tau2,rms_tau3,rms_tau4,rms_tau5,rms_tau6,speed_use1,speed_use2,speed_use3,speed_use4,\
         speed_use5,speed_use6,range_margin_deg,reason\n"
    ));
}

#[test]
fn bad_specs_exit_2_and_write_nothing() {
    let dir = scratch!("bad");
    for (args, says) in [
        (["--mass", "1:2:0", "--height", "0.2", "--time", "10"], "invalid --mass 1:2:0"),
        (["--mass", "1:0:1", "--height", "0.2", "--time", "10"], "invalid --mass"),
        (["--mass", "2", "--height", "0.2,x", "--time", "10"], "invalid --height"),
        (["--mass", "-1", "--height", "0.2", "--time", "10"], "mass"),
        (["--mass", "2", "--height", "0.2", "--time", "0.5"], "invalid --dt"),
        (["--mass", "2", "--height", "0.2", "--time", "1:2:3:4"], "invalid --time"),
    ] {
        let out = dir.join("out");
        let mut all = vec!["sweep"];
        all.extend(args);
        all.extend(["--out", s(&out)]);
        let o = m16ib(&all);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn ctrl_c_stops_the_sweep_and_leaves_no_file() {
    let dir = scratch!("interrupt");
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_m16ib"))
        .args(["sweep", "--mass", "0:100:0.005", "--height", "0.2", "--time", "10", "--jobs", "2", "--out", s(&out)])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(600));
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted after"), "{stderr}");
    assert!(!out.exists(), "the interrupted sweep left {}", out.display());
}
