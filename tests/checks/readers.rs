//! The strict `.trj` and CSV readers: what the writers produce reads back,
//! every kind of malformed file is refused with its line number.

use m16ib_core::io::trj::{parse_trj, read_trj, MAX_POINTS};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::{io::csv, io::trj, Error, Robot, Trajectory};
use nalgebra::Vector6;

const ROW: &str = "1.951302704 -0.883049799 -2.258167628 -2.761086164 1.571145357 -3.141452841 1.000000000";

fn report_lift() -> Trajectory {
    lift(&Robot::m16ib(2.0), &LiftSpec::default()).unwrap()
}

/// The line and message of a refused text.
fn refusal(r: m16ib_core::Result<impl std::fmt::Debug>) -> (usize, String) {
    match r {
        Err(Error::Parse { path: None, line, reason }) => (line, reason),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[track_caller]
fn trj_refused(text: &str, line: usize, mention: &str) {
    let (l, reason) = refusal(parse_trj(text));
    assert_eq!(l, line, "{text:?}: {reason}");
    assert!(reason.contains(mention), "{text:?}: {reason:?} does not mention {mention:?}");
}

#[test]
fn the_writers_trj_reads_back_to_its_nine_decimals() {
    let traj = report_lift();
    let f = parse_trj(&trj::to_trj_string(&traj)).unwrap();
    assert_eq!(f.dt, 0.04);
    assert_eq!(f.len(), 251);
    assert!(f.tool.iter().all(|&c| c == 1.0));
    for k in 0..f.len() {
        assert!((f.q[k] - traj.q[k]).amax() <= 5e-10 + 1e-15, "point {k}");
    }
    let t = f.to_trajectory();
    assert_eq!(t.t.len(), 251);
    assert!((t.t[250] - 10.0).abs() < 1e-12);
}

#[test]
fn trailing_whitespace_crlf_tabs_and_final_newlines_are_accepted() {
    let base = format!("         2    0.04000 \n{ROW}\n{ROW}\n");
    for text in [
        base.clone(),
        base.trim_end().to_string(),           // no final newline
        format!("{base}\n\n  \n"),             // blank lines at the end
        base.replace('\n', "\r\n"),            // CRLF
        base.replace(" 1.000000000", "\t1  "), // tabs, runs of spaces, short numbers
        base.replace("\n1.951", "   \n1.951"), // trailing spaces
    ] {
        let f = parse_trj(&text).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!((f.len(), f.dt, f.q[1][0], f.tool[1]), (2, 0.04, 1.951302704, 1.0), "{text:?}");
    }
}

#[test]
fn every_malformed_trj_names_its_line() {
    let six = ROW.rsplit_once(' ').unwrap().0;
    let rows = |n: usize| (0..n).map(|_| format!("{ROW}\n")).collect::<String>();
    trj_refused("", 1, "empty file");
    trj_refused(" \n\n", 1, "empty file");
    trj_refused(&format!("2\n{}", rows(2)), 1, "2 numbers");
    trj_refused(&format!("2 0.04 7\n{}", rows(2)), 1, "2 numbers");
    // Header count against the rows.
    trj_refused(&format!("3 0.04\n{}", rows(2)), 4, "ends after 2 points; the header (line 1) announces 3");
    trj_refused(&format!("1 0.04\n{}", rows(2)), 3, "point 2 is one more than the 1");
    trj_refused(&format!("0 0.04\n{}", rows(2)), 1, "0 points");
    trj_refused(&format!("-2 0.04\n{}", rows(2)), 1, "whole number");
    trj_refused(&format!("2.5 0.04\n{}", rows(2)), 1, "whole number");
    trj_refused(&format!("two 0.04\n{}", rows(2)), 1, "point count `two` is not a number");
    trj_refused(&format!("999999999999 0.04\n{}", rows(2)), 1, "at most 10000000");
    trj_refused(&format!("{MAX_POINTS} 0.04\n{}", rows(2)), 4, "ends after 2 points");
    // dT.
    trj_refused(&format!("2 0\n{}", rows(2)), 1, "dT = 0 s must be > 0");
    trj_refused(&format!("2 0.00000\n{}", rows(2)), 1, "must be > 0");
    trj_refused(&format!("2 -0.04\n{}", rows(2)), 1, "must be > 0");
    trj_refused(&format!("2 NaN\n{}", rows(2)), 1, "dT is NaN");
    trj_refused(&format!("2 inf\n{}", rows(2)), 1, "dT is inf");
    trj_refused(&format!("2 0.04s\n{}", rows(2)), 1, "dT `0.04s` is not a number");
    // Rows.
    trj_refused(&format!("2 0.04\n{ROW}\n{six}\n"), 3, "found 6 numbers");
    trj_refused(&format!("2 0.04\n{ROW} 1.0\n{ROW}\n"), 2, "found 8 numbers");
    trj_refused(&format!("3 0.04\n{ROW}\n\n{ROW}\n{ROW}\n"), 3, "found a blank line");
    trj_refused(&format!("2 0.04\n{ROW}\n{}\n", ROW.replace("-2.258167628", "NaN")), 3, "field 3 is NaN");
    trj_refused(&format!("2 0.04\n{}\n{ROW}\n", ROW.replace("1.571145357", "-inf")), 2, "field 5 is -inf");
    trj_refused(&format!("2 0.04\n{}\n{ROW}\n", ROW.replace("1.951302704", "abc")), 2, "field 1 `abc` is not a number");
    trj_refused(&format!("2 0.04\n{}\n{ROW}\n", ROW.replace(' ', ",")), 2, "field 1 `1.951302704,-0.883049799,");
    trj_refused(&format!("2 0.04\n{ROW}\n7\n"), 3, "found 1 number");
}

#[test]
fn file_errors_carry_the_path() {
    let dir = std::env::temp_dir().join(format!("m16ib-readers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.trj");
    std::fs::write(&p, format!("2 0.04\n{ROW}\n")).unwrap();
    let e = read_trj(&p).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}:3: the file ends after 1 points; the header (line 1) announces 2", p.display())
    );

    // Not UTF-8: the line of the first bad byte.
    let mut bytes = format!("2 0.04\n{ROW}\n").into_bytes();
    bytes.extend_from_slice(b"1.0 \xff\n");
    std::fs::write(&p, &bytes).unwrap();
    let e = read_trj(&p).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}:3: not UTF-8", p.display())), "{e}");

    // Over 1 GiB (a sparse file): refused before reading.
    let big = dir.join("big.trj");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(m16ib_core::io::input::MAX_FILE_BYTES + 1).unwrap();
    let e = read_trj(&big).unwrap_err().to_string();
    assert!(e.contains("larger than the 1 GiB accepted"), "{e}");

    let e = read_trj(&dir.join("missing.trj")).unwrap_err();
    assert!(matches!(e, Error::Io { action: "read", .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_lift_csv_reads_back_exactly() {
    let traj = report_lift();
    let back = csv::parse_csv(&csv::to_csv_string(&traj)).unwrap();
    assert_eq!((back.t.clone(), back.q.clone(), back.qd.clone()), (traj.t.clone(), traj.q.clone(), traj.qd.clone()));
    assert_eq!((back.qdd.clone(), back.tau.clone()), (traj.qdd.clone(), traj.tau.clone()));
    assert!((back.dt - 0.04).abs() < 1e-15, "{}", back.dt);
}

#[test]
fn a_csv_header_prefix_gives_a_trajectory_without_the_later_columns() {
    let traj = report_lift();
    let text = csv::to_csv_string(&traj);
    for (width, has_qd, has_qdd) in [(7, false, false), (13, true, false), (19, true, true)] {
        let cut: String = text.lines().map(|l| l.split(',').take(width).collect::<Vec<_>>().join(",") + "\n").collect();
        let back = csv::parse_csv(&cut).unwrap();
        assert_eq!(back.q, traj.q);
        assert_eq!((back.qd.len() == 251, back.qdd.len() == 251, back.tau.is_empty()), (has_qd, has_qdd, true));
    }
}

/// A log's columns are found by name: any order, any of the optional blocks (here the
/// measured torques without rates) reads to the same trajectory as lift.csv's order.
#[test]
fn csv_columns_in_any_order_read_to_the_same_trajectory() {
    let traj = Trajectory {
        dt: 0.5,
        t: vec![0.0, 0.5, 1.0],
        q: (0..3).map(|k| Vector6::from_fn(|i, _| 0.1 * (i + k) as f64)).collect(),
        tau: (0..3).map(|k| Vector6::from_fn(|i, _| -3.0 * (i * k) as f64 + 0.25)).collect(),
        ..Default::default()
    };
    // lift.csv's t, q and tau columns, shuffled by a fixed permutation and re-joined.
    let names: Vec<String> = std::iter::once("t".to_string())
        .chain((1..=6).map(|i| format!("q{i}")))
        .chain((1..=6).map(|i| format!("tau{i}")))
        .collect();
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|k| {
            std::iter::once(traj.t[k]).chain(traj.q[k].iter().copied()).chain(traj.tau[k].iter().copied()).collect()
        })
        .collect();
    let order: Vec<usize> = (0..13).map(|c| (c * 5 + 3) % 13).collect();
    let csv_text = |nan_at: Option<(usize, usize)>| {
        let mut text = order.iter().map(|&c| names[c].as_str()).collect::<Vec<_>>().join(", ") + "\n";
        for (k, r) in rows.iter().enumerate() {
            let field = |(f, &c): (usize, &usize)| {
                if nan_at == Some((k, f)) {
                    "NaN".to_string()
                } else {
                    r[c].to_string()
                }
            };
            text += &(order.iter().enumerate().map(field).collect::<Vec<_>>().join(",") + "\n");
        }
        text
    };
    let back = csv::parse_csv(&csv_text(None)).unwrap();
    assert_eq!((back.t, back.q, back.tau, back.dt), (traj.t, traj.q, traj.tau, traj.dt));
    assert!(back.qd.is_empty() && back.qdd.is_empty());
    // A value's error names the file's own column, not lift.csv's.
    let (line, reason) = refusal(csv::parse_csv(&csv_text(Some((1, 2)))));
    assert_eq!(line, 3);
    assert!(reason.contains(&format!("column 3 ({}) is NaN", names[order[2]])), "{reason}");
}

#[track_caller]
fn csv_refused(text: &str, line: usize, mention: &str) {
    let (l, reason) = refusal(csv::parse_csv(text));
    assert_eq!(l, line, "{text:?}: {reason}");
    assert!(reason.contains(mention), "{text:?}: {reason:?} does not mention {mention:?}");
}

#[test]
fn every_malformed_csv_names_its_line() {
    let h = "t,q1,q2,q3,q4,q5,q6";
    let row = |t: f64| format!("{t},0.1,0.2,0.3,0.4,0.5,0.6\n");
    let ok = format!("{h}\n{}{}{}", row(0.0), row(0.5), row(1.0));
    assert_eq!(csv::parse_csv(&ok).unwrap().dt, 0.5);
    csv_refused("", 1, "empty file");
    csv_refused(&ok.replace("q3", "theta3"), 1, "column 4 is `theta3`, not a column m16ib knows");
    csv_refused(&ok.replace(h, "t,q1,q2,q3,q4,q5,q6,qd1"), 1, "no column `qd2`: a header with any of them");
    csv_refused(&ok.replace("q3", "q2"), 1, "column 4 `q2` repeats column 3");
    csv_refused(&ok.replace("q3", "tau3"), 1, "no column `q3`: a trajectory needs all six");
    csv_refused(&ok.replace("t,", "time,"), 1, "column 1 is `time`");
    csv_refused(&ok.replace(h, "q1,q2,q3,q4,q5,q6"), 1, "no column `t`");
    csv_refused(&ok.replace(h, "t;q1;q2;q3;q4;q5;q6"), 1, "column 1");
    csv_refused(&format!("{h}\n"), 2, "no rows");
    csv_refused(&format!("{h}\n{}", row(0.0)), 2, "single row");
    csv_refused(&format!("{h}\n{}0.5,0.1\n{}", row(0.0), row(1.0)), 3, "expected 7 comma-separated numbers");
    csv_refused(&ok.replace("0.5,0.1,0.2,0.3", "0.5,0.1,NaN,0.3"), 3, "column 3 (q2) is NaN");
    csv_refused(&ok.replace("1,0.1,0.2", "1,0.1,x"), 4, "column 3 (q2) `x` is not a number");
    csv_refused(&format!("{h}\n{}{}{}", row(0.0), row(0.4), row(1.0)), 3, "off the uniform grid");
    csv_refused(&format!("{h}\n{}{}{}", row(1.0), row(0.5), row(0.0)), 4, "t must increase");
    csv_refused(&format!("{h}\n{}\n{}{}", row(0.0), row(0.5), row(1.0)), 3, "found 1");
}
