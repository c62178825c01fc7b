//! Any arm, any payload, as a user runs them: `--payload-com`, `--payload-inertia`, the
//! inertia check on load, `--robot FILE.json` (a DH robot file), `m16ib robot --show` and
//! `m16ib urdf --robot`.

use std::path::Path;

use crate::support::{m16ib, numbers, ok};
use m16ib_core::{Payload, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};

const CUBE: [&str; 6] = [
    "--mass",
    "2",
    "--payload-com",
    "0,0,0.05",
    "--payload-inertia",
    "0.0033333333333333335,0.0033333333333333335,0.0033333333333333335",
];

#[test]
fn the_readme_cube_is_the_payload_of_the_torques() {
    let dir = scratch!("payload-cube");
    let out = dir.to_str().unwrap();
    let mut args = vec!["lift", "--no-mcap", "--no-plots", "--out", out];
    args.extend(CUBE);
    ok(&m16ib(&args));
    let i = 2.0 * 0.1 * 0.1 / 6.0;
    let cube = Payload::new(2.0, Vector3::new(0.0, 0.0, 0.05), Matrix3::from_diagonal_element(i)).unwrap();
    let robot = Robot::m16ib_with_payload(cube);
    let point = Robot::m16ib(2.0);
    let rows = numbers(&std::fs::read_to_string(dir.join("lift.csv")).unwrap());
    let mut differs = 0.0f64;
    for r in &rows {
        let v = |k: usize| Vector6::from_fn(|j, _| r[1 + 6 * k + j]);
        let (q, qd, qdd, tau) = (v(0), v(1), v(2), v(3));
        let expected = robot.rnea(&q, &qd, &qdd);
        assert!((tau - expected).amax() < 1e-9 * (1.0 + expected.amax()), "{tau} vs {expected}");
        differs = differs.max((tau - point.rnea(&q, &qd, &qdd)).amax());
    }
    // 2 kg 5 cm further out: joint 2 holds about 2 · 9.81 · 0.05 N·m more at some pose.
    assert!(differs > 0.5, "the offset changed the torques by only {differs} N·m");
    let summary = std::fs::read_to_string(dir.join("lift.summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert_eq!(json["warnings"], serde_json::json!([]));
}

#[test]
fn three_inertia_numbers_are_the_diagonal_and_six_add_the_products() {
    let (a, b) = (scratch!("payload-three"), scratch!("payload-six"));
    let run = |dir: &Path, inertia: &str| {
        let args = ["lift", "--no-mcap", "--no-plots", "--out", dir.to_str().unwrap(), "--payload-inertia", inertia];
        ok(&m16ib(&args));
        std::fs::read_to_string(dir.join("lift.csv")).unwrap()
    };
    assert_eq!(run(&a, "0.1,0.2,0.25"), run(&b, "0.1,0.2,0.25,0,0,0"));
    let c = scratch!("payload-products");
    assert_ne!(run(&a, "0.1,0.2,0.25"), run(&c, "0.1,0.2,0.25,0.01,-0.02,0.03"));
}

#[test]
fn a_non_physical_payload_is_a_warning_and_under_strict_an_error() {
    let dir = scratch!("payload-bad");
    let out = dir.to_str().unwrap();
    let bad = ["--payload-inertia", "0.1,0.2,0.5", "--no-mcap", "--no-plots", "--out", out];
    let o = m16ib(&[&["lift"][..], &bad].concat());
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("warning: payload: inertia violates I_xx + I_yy ≥ I_zz: 0.1 + 0.2 = 0.3 < 0.5"), "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("lift.summary.json")).unwrap()).unwrap();
    let warnings = json["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].as_str().unwrap().starts_with("payload: inertia violates I_xx + I_yy ≥ I_zz"));

    let strict = scratch!("payload-strict");
    let bad = ["--payload-inertia", "0.1,0.2,0.5", "--strict", "--out", strict.to_str().unwrap()];
    let o = m16ib(&[&["lift"][..], &bad].concat());
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("refused under --strict") && err.contains("payload: inertia violates I_xx + I_yy"), "{err}");
    assert_eq!(std::fs::read_dir(&strict).unwrap().count(), 0, "nothing is written");
}

#[test]
fn bad_payload_arguments_are_refused_by_name() {
    for (args, mention) in [
        (&["--payload-com", "0,0"][..], "--payload-com"),
        (&["--payload-com", "0,nan,0"], "--payload-com"),
        (&["--payload-inertia", "1,2,3,4"], "--payload-inertia"),
        (&["--payload-inertia", "0.1,0.1,0.1,0,inf,0"], "--payload-inertia"),
    ] {
        let o = m16ib(&[&["lift", "--out", "/nonexistent/never"][..], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(mention), "{args:?}: {err}");
    }
}

#[test]
fn a_urdf_link_that_no_body_has_is_named() {
    let dir = scratch!("payload-urdf-bad");
    let good = dir.join("good.urdf");
    ok(&m16ib(&["urdf", "-o", good.to_str().unwrap()]));
    // Link 2: I_zz 3 → 3.5 > I_xx + I_yy = 3.2 (xArm6's links 2 and 3 fail MuJoCo's compiler so).
    let text = std::fs::read_to_string(&good).unwrap();
    let bad_text = text.replacen(r#"iyy="2.9" iyz="0" izz="3""#, r#"iyy="2.9" iyz="0" izz="3.5""#, 1);
    assert_ne!(bad_text, text);
    let bad = dir.join("bad.urdf");
    std::fs::write(&bad, bad_text).unwrap();
    let out = dir.join("out");
    let args = ["lift", "--robot", bad.to_str().unwrap(), "--no-mcap", "--no-plots", "--out", out.to_str().unwrap()];
    let o = m16ib(&args);
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning: link 'link_2': inertia violates I_xx + I_yy ≥ I_zz: 0.3 + 2.9 = 3.2 < 3.5"),
        "{err}"
    );
    let o = m16ib(&[&args[..], &["--strict"]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("link 'link_2'"));
}

fn example() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/robots/m16ib.json").to_str().unwrap().to_string()
}

#[test]
fn lift_with_the_shipped_file_writes_the_built_in_lift() {
    let dir = scratch!("robot-file-lift");
    let (a, b) = (dir.join("builtin"), dir.join("file"));
    let quiet = ["--no-mcap", "--no-plots"];
    ok(&m16ib(&[&["lift", "--out", a.to_str().unwrap()][..], &quiet].concat()));
    ok(&m16ib(&[&["lift", "--robot", &example(), "--out", b.to_str().unwrap()][..], &quiet].concat()));
    assert!(std::fs::read(a.join("lift.trj")).unwrap() == std::fs::read(b.join("lift.trj")).unwrap());
    // The torques agree to rounding (the file's link-frame centres of mass are the preset's ρ less a_i, ±d_i).
    let read = |d: &Path| numbers(&std::fs::read_to_string(d.join("lift.csv")).unwrap());
    let (x, y) = (read(&a), read(&b));
    assert_eq!(x.len(), y.len());
    for (r, s) in x.iter().zip(&y) {
        for (u, v) in r.iter().zip(s) {
            assert!((u - v).abs() < 1e-12 * (1.0 + v.abs()), "{u} vs {v}");
        }
    }
}

#[test]
fn show_prints_the_parsed_model() {
    let o = m16ib(&["robot", "--show", &example()]);
    ok(&o);
    let out = String::from_utf8_lossy(&o.stdout);
    // The file's link-frame centre of mass of link 1, (−0.08, 0.265, 0), as the model's ρ_1 from O_1.
    assert!(out.contains("  1   link_1           39.0000  (0.070000, -0.260000, 0.000000)"), "{out}");
    assert!(out.contains("  1     joint_1         0.150000   0.525000  -90.000"), "{out}");
    assert!(out.contains("inertias: every body physical"), "{out}");
}

#[test]
fn urdf_converts_a_robot_file() {
    let dir = scratch!("robot-file-urdf");
    let file = dir.join("m16ib.urdf");
    ok(&m16ib(&["urdf", "--robot", &example(), "--mass", "2", "-o", file.to_str().unwrap()]));
    let loaded = Robot::from_urdf_file(&file, None, None, Payload::point(0.0).unwrap()).unwrap();
    let builtin = Robot::m16ib(2.0);
    for k in 0..20 {
        let state = |a: f64, scale: f64| Vector6::<f64>::from_fn(|i, _| scale * (a * (7 * k + i) as f64).sin());
        let (q, qd, qdd) = (state(0.37, 2.5), state(0.53, 2.0), state(0.71, 5.0));
        let (a, b) = (loaded.rnea(&q, &qd, &qdd), builtin.rnea(&q, &qd, &qdd));
        assert!((a - b).amax() < 1e-12 * (1.0 + b.amax()), "{a} vs {b}");
    }
}

#[test]
fn bad_robot_files_are_refused_naming_file_key_and_joint() {
    let text = std::fs::read_to_string(example()).unwrap();
    let dir = scratch!("robot-file-bad");
    let cases: [(&str, String, &str); 7] = [
        ("missing", text.replacen("\"mass\": 25, ", "", 1), "joint 3: `mass`: missing"),
        ("count", text.replacen("\"joints\": [", "\"joints\": [{}, ", 1), "`joints`: expected 6 joints"),
        ("nan", text.replacen("\"mass\": 15", "\"mass\": NaN", 1), "`JSON`: not a JSON robot file"),
        ("convention", text.replacen("\"standard\"", "\"craig\"", 1), "`convention`: unknown convention \"craig\""),
        ("negative", text.replacen("\"mass\": 2.5", "\"mass\": -2.5", 1), "joint 5: `mass`: -2.5 kg must be ≥ 0"),
        (
            "unknown",
            text.replacen("\"alpha_deg\": 90, \"range", "\"alpha\": 90, \"range", 1),
            "joint 3: `alpha`: unknown key",
        ),
        (
            "range",
            text.replacen("[-140, 140]", "[140, -140]", 1),
            "joint 5: `range_deg`: [140, -140] must have min < max",
        ),
    ];
    for (name, body, mention) in cases {
        assert_ne!(body, text, "{name}: the case must change the file");
        let file = dir.join(format!("{name}.json"));
        std::fs::write(&file, body).unwrap();
        let out = dir.join(format!("out-{name}"));
        let o = m16ib(&["lift", "--robot", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("robot file {}: ", file.display())) && err.contains(mention), "{name}: {err}");
        assert!(!out.exists(), "{name}: nothing is written");
    }
}

#[test]
fn link_flags_are_for_urdf_files() {
    let o = m16ib(&["lift", "--robot", &example(), "--tip-link", "tool0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--tip-link"));
}
