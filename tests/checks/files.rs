//! The report's `.trj` format byte for byte, the CSV, and all-or-nothing writes.

use m16ib_core::io::output::{write_atomic, Staged};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::{io::csv, io::trj, Robot, Trajectory};
use nalgebra::Vector6;

fn tiny() -> Trajectory {
    let q = vec![
        Vector6::new(1.951302704, -0.901889446, 0.0, -4e-10, 12.3456789016, -std::f64::consts::PI),
        Vector6::new(0.1234567895, -0.0000000005, 1.0, 2.5e-10, -7.8540, 100.0),
    ];
    let z = vec![Vector6::zeros(); 2];
    Trajectory { dt: 0.04, t: vec![0.0, 0.04], q, qd: z.clone(), qdd: z.clone(), tau: z, ..Default::default() }
}

#[test]
fn trj_bytes_follow_the_annex_printf_formats() {
    // `%10.0f ` then `%10.5f \n`, then `%5.9f` ×7 joined by single spaces and '\n',
    // worked by hand and confirmed with C's printf through Python's `%` (which rounds the
    // binary value, 0.12345678949999…, to nearest; −0 keeps its sign).
    let expected = concat!(
        "         2    0.04000 \n",
        "1.951302704 -0.901889446 0.000000000 -0.000000000 12.345678902 -3.141592654 1.000000000\n",
        "0.123456789 -0.000000001 1.000000000 0.000000000 -7.854000000 100.000000000 1.000000000\n",
    );
    assert_eq!(trj::to_trj_string(&tiny()), expected);
}

#[test]
fn trj_of_the_report_lift() {
    let traj = lift(&Robot::m16ib(2.0), &LiftSpec::default()).unwrap();
    let text = trj::to_trj_string(&traj);
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    assert_eq!(lines.len(), 252);
    assert_eq!(lines[0], "       251    0.04000 \n");
    for (k, line) in lines[1..].iter().enumerate() {
        let body = line.strip_suffix('\n').unwrap();
        let fields: Vec<&str> = body.split(' ').collect();
        assert_eq!(fields.len(), 7, "line {}", k + 2);
        for (i, f) in fields.iter().enumerate() {
            let (_, decimals) = f.split_once('.').unwrap();
            assert_eq!(decimals.len(), 9, "line {}: {f}", k + 2);
            let v: f64 = f.parse().unwrap();
            let want = if i < 6 { traj.q[k][i] } else { 1.0 };
            assert!((v - want).abs() <= 5e-10 + 1e-15, "line {}: {f} vs {want}", k + 2);
        }
    }
}

#[test]
fn csv_round_trips_every_value_exactly() {
    let traj = lift(&Robot::m16ib(2.0), &LiftSpec::default()).unwrap();
    let text = csv::to_csv_string(&traj);
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,tau1,tau2,tau3,tau4,tau5,tau6"
    );
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 251);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 25);
        assert_eq!(row[0].to_bits(), traj.t[k].to_bits());
        for i in 0..6 {
            for (block, v) in [&traj.q, &traj.qd, &traj.qdd, &traj.tau].iter().enumerate() {
                assert_eq!(row[1 + 6 * block + i].to_bits(), v[k][i].to_bits(), "row {k} block {block} joint {i}");
            }
        }
    }
}

#[test]
fn csv_numbers_stay_short_at_any_magnitude() {
    let mut s = String::new();
    for x in [1e-300, -2.5e-7, 0.001, 123.456, 3e20, 0.0, -0.0] {
        csv::push_f64(&mut s, x);
        s.push(' ');
    }
    assert_eq!(s, "1e-300 -2.5e-7 0.001 123.456 3e20 0 -0 ");
}

#[test]
fn staged_files_appear_only_on_commit() {
    let dir = std::env::temp_dir().join(format!("m16ib-staged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    {
        let mut s = Staged::new();
        s.add(dir.join("a.txt"), b"a").unwrap();
        s.add(dir.join("b.txt"), b"b").unwrap();
        // Dropped without commit: nothing remains, not even temporaries.
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    let mut s = Staged::new();
    s.add(dir.join("a.txt"), b"a").unwrap();
    assert!(s.add(dir.join("missing/b.txt"), b"b").is_err());
    drop(s);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    write_atomic(dir.join("c.txt"), b"c").unwrap();
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, vec!["c.txt"]);
    assert_eq!(std::fs::read(dir.join("c.txt")).unwrap(), b"c");
    std::fs::remove_dir_all(&dir).unwrap();
}
