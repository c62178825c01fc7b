//! `m16ib urdf` and `m16ib lift --robot FILE.urdf` as a user runs them.

use std::path::Path;

use crate::support::{m16ib, numbers, ok};
use m16ib_core::{Payload, Robot};
use nalgebra::Vector6;

#[test]
fn urdf_writes_a_file_that_loads_back_as_the_built_in_model() {
    let dir = scratch!("urdf-export");
    let file = dir.join("m16ib.urdf");
    ok(&m16ib(&["urdf", "--mass", "2", "-o", file.to_str().unwrap()]));
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["m16ib.urdf"], "no temporary file is left");
    // Standard output holds the same text.
    let o = m16ib(&["urdf", "--mass", "2"]);
    ok(&o);
    assert_eq!(o.stdout, std::fs::read(&file).unwrap());
    let loaded = Robot::from_urdf_file(&file, None, None, Payload::point(0.0).unwrap()).unwrap();
    let builtin = Robot::m16ib(2.0);
    for k in 0..20 {
        let state = |a: f64, scale: f64| Vector6::<f64>::from_fn(|i, _| scale * (a * (7 * k + i) as f64).sin());
        let (q, qd, qdd) = (state(0.37, 2.5), state(0.53, 2.0), state(0.71, 5.0));
        assert!((loaded.fk(&q).to_homogeneous() - builtin.fk(&q).to_homogeneous()).amax() < 1e-12);
        let (a, b) = (loaded.rnea(&q, &qd, &qdd), builtin.rnea(&q, &qd, &qdd));
        assert!((a - b).amax() < 1e-12 * (1.0 + b.amax()), "{a} vs {b}");
    }
}

#[test]
fn lift_with_the_exported_urdf_gives_the_built_in_lift() {
    let dir = scratch!("urdf-lift");
    let file = dir.join("bare.urdf");
    ok(&m16ib(&["urdf", "-o", file.to_str().unwrap()]));
    let (a, b) = (dir.join("builtin"), dir.join("urdf"));
    ok(&m16ib(&["lift", "--mass", "2", "--out", a.to_str().unwrap()]));
    let o = m16ib(&["lift", "--mass", "2", "--robot", file.to_str().unwrap(), "--out", b.to_str().unwrap()]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("robot 'm16ib' from"));
    let (ca, cb) =
        (std::fs::read_to_string(a.join("lift.csv")).unwrap(), std::fs::read_to_string(b.join("lift.csv")).unwrap());
    let (na, nb) = (numbers(&ca), numbers(&cb));
    assert_eq!(na.len(), 251);
    assert_eq!(na.len(), nb.len());
    for (ra, rb) in na.iter().zip(&nb) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() < 1e-9 * (1.0 + x.abs()), "{x} vs {y}");
        }
    }
    // An explicit --q0 equal to the default changes nothing.
    let c = dir.join("q0");
    let q0 = "1.951302704,-0.901889446,-2.209582814,-2.760929807,1.598761828,-3.130403303";
    ok(&m16ib(&["lift", "--robot", file.to_str().unwrap(), "--q0", q0, "--out", c.to_str().unwrap()]));
    assert_eq!(std::fs::read(c.join("lift.trj")).unwrap(), std::fs::read(b.join("lift.trj")).unwrap());
}

/// Runs `m16ib args…` and checks that it fails cleanly, mentioning every needle.
fn refused(args: &[&str], needles: &[&str]) {
    let o = m16ib(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} was accepted");
    assert!(o.status.code().is_some() && !stderr.contains("panicked"), "{args:?}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{args:?}: the message does not mention {n:?}: {stderr}");
    }
}

#[test]
fn a_bad_robot_file_is_refused_naming_it() {
    let dir = scratch!("urdf-bad");
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let missing = dir.join("missing.urdf");
    refused(
        &["lift", "--robot", missing.to_str().unwrap(), "--out", out_s],
        &["missing.urdf", "built-in robot (m16ib)"],
    );
    assert_eq!(m16ib(&["lift", "--robot", missing.to_str().unwrap(), "--out", out_s]).status.code(), Some(2));
    let malformed = write("malformed.urdf", "<robot name=\"x\"><link name=\"a\">");
    refused(&["lift", "--robot", &malformed, "--out", out_s], &["malformed.urdf", "malformed XML"]);
    let bare = Robot::m16ib(0.0);
    let five = write(
        "five.urdf",
        &m16ib_core::io::urdf_export::to_urdf_string(&bare).replace(
            r#"type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>"#,
            r#"type="fixed">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>"#,
        ),
    );
    refused(&["lift", "--robot", &five, "--out", out_s], &["five.urdf", "5 revolute"]);
    if let Some(ros) = m16ib_checks_testdata("fanuc_m16ib20.urdf") {
        refused(
            &["lift", "--robot", &ros, "--out", out_s],
            &["--robot", "fanuc_m16ib20.urdf", "'link_1'", "<inertial>"],
        );
    } else {
        eprintln!("skipped the ROS-Industrial case: ../shared/testdata/fanuc_m16ib20.urdf is absent");
    }
    assert!(!out.exists(), "a refused run left {} behind", out.display());
    refused(&["lift", "--q0", "1,2,3", "--out", out_s], &["--q0"]);
    refused(&["lift", "--q0", "1,2,3,4,5,nan", "--out", out_s], &["--q0"]);
    refused(&["urdf", "--mass", "-1"], &["--mass"]);
    refused(&["urdf", "-o", dir.join("no-such-dir/x.urdf").to_str().unwrap()], &["x.urdf"]);
}

/// `../shared/testdata/NAME` beside the workspace, when it exists.
fn m16ib_checks_testdata(name: &str) -> Option<String> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/testdata").join(name);
    p.exists().then(|| p.to_str().unwrap().to_string())
}

#[test]
fn dynamics_with_the_exported_robot_gives_the_built_in_torques() {
    let dir = scratch!("urdf-dynamics");
    let file = dir.join("m16ib.urdf");
    ok(&m16ib(&["urdf", "-o", file.to_str().unwrap()]));
    let lifted = dir.join("lift");
    ok(&m16ib(&["lift", "--out", lifted.to_str().unwrap(), "--no-mcap", "--no-plots"]));
    let trj = lifted.join("lift.trj");
    let (a, b) = (dir.join("a"), dir.join("b"));
    ok(&m16ib(&["dynamics", "--trj", trj.to_str().unwrap(), "--out", a.to_str().unwrap(), "--no-mcap", "--no-plots"]));
    let o = m16ib(&[
        "dynamics",
        "--trj",
        trj.to_str().unwrap(),
        "--robot",
        file.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
        "--no-mcap",
        "--no-plots",
    ]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("robot 'm16ib' from"));
    let rows = |p: &Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let (ra, rb) = (rows(&a.join("lift.csv")), rows(&b.join("lift.csv")));
    assert_eq!(ra.len(), 251);
    for (x, y) in ra.iter().flatten().zip(rb.iter().flatten()) {
        assert!((x - y).abs() < 1e-9 * (1.0 + x.abs()), "{x} vs {y}");
    }
    // A robot without inertial data is refused for dynamics, naming the file.
    if let Some(rosi) = m16ib_checks_testdata("fanuc_m16ib20.urdf") {
        let o = m16ib(&["dynamics", "--trj", trj.to_str().unwrap(), "--robot", &rosi, "--out", b.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(stderr.contains("fanuc_m16ib20.urdf") && stderr.contains("no <inertial>"), "{stderr}");
    } else {
        eprintln!("skipped the ROS-Industrial check: ../shared/testdata is absent");
    }
}

#[test]
fn robot_m16ib_names_the_built_in_preset() {
    let dir = scratch!("urdf-preset");
    let (a, b) = (dir.join("default"), dir.join("named"));
    ok(&m16ib(&["lift", "--no-mcap", "--no-plots", "--out", a.to_str().unwrap()]));
    let o = m16ib(&["lift", "--robot", "m16ib", "--no-mcap", "--no-plots", "--out", b.to_str().unwrap()]);
    ok(&o);
    for f in ["lift.trj", "lift.csv"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f}");
    }
    // Above the preset's rated payload the run warns, naming the robot.
    let o =
        m16ib(&["lift", "--robot", "m16ib", "--mass", "25", "--no-mcap", "--no-plots", "--out", b.to_str().unwrap()]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("above the FANUC M-16iB's rated payload of 20 kg"));
    assert!(!dir.join("m16ib").exists());
}

#[test]
fn base_and_tip_links_pick_the_chain_of_a_file_with_several_tips() {
    let dir = scratch!("urdf-tips");
    // The exported arm with its flange renamed and a camera beside it on link 6:
    // two leaves behind six joints, neither called tool0.
    let xml =
        m16ib_core::io::urdf_export::to_urdf_string(&Robot::m16ib(0.0)).replace("\"tool0\"", "\"flange\"").replace(
            "</robot>",
            r#"  <link name="camera"/>
  <joint name="camera_mount" type="fixed">
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <parent link="link_6"/>
    <child link="camera"/>
  </joint>
</robot>"#,
        );
    let file = dir.join("two-tips.urdf");
    std::fs::write(&file, xml).unwrap();
    let f = file.to_str().unwrap();
    let out = dir.join("out");
    let o = m16ib(&["lift", "--robot", f, "--no-mcap", "--no-plots", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("'flange'") && stderr.contains("'camera'") && stderr.contains("tip link"), "{stderr}");
    assert!(!out.exists());
    let o = m16ib(&[
        "lift",
        "--robot",
        f,
        "--tip-link",
        "flange",
        "--no-mcap",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let builtin = dir.join("builtin");
    ok(&m16ib(&["lift", "--no-mcap", "--no-plots", "--out", builtin.to_str().unwrap()]));
    let (a, b) = (
        numbers(&std::fs::read_to_string(out.join("lift.csv")).unwrap()),
        numbers(&std::fs::read_to_string(builtin.join("lift.csv")).unwrap()),
    );
    assert_eq!(a.len(), b.len());
    for (ra, rb) in a.iter().zip(&b) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() < 1e-6 * (1.0 + y.abs()), "{x} vs {y}");
        }
    }
    // An unknown link is named; --base-link without --robot is a usage error.
    let o = m16ib(&["lift", "--robot", f, "--tip-link", "nowhere", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("tip link 'nowhere'"));
    let o = m16ib(&["lift", "--base-link", "base_link", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
}
