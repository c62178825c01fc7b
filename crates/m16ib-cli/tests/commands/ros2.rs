//! ROS 2 bags on the command line: `--ros2` writes them, `--bag` reads them on `dynamics`,
//! `retime`, `simulate` and `identify` to the same numbers as the files they came from.
//! (Bags of other writers, rosbags' and the MCAP project's readers: tests/python/test_ros2.py.)

use crate::support::{json, m16ib, numbers, ok, s, PAYLOAD_7KG};

#[test]
fn a_bag_m16ib_wrote_gives_every_command_the_same_motion() {
    let dir = scratch!("round_trip");
    let plan = dir.join("plan");
    ok(&m16ib(&["lift", "--ros2", "--no-plots", "--no-mcap", "--out", s(&plan)]));
    let bag = plan.join("lift.ros2.mcap");
    assert!(bag.is_file());
    // dynamics: the plan's own rates from the bag, the same torques as from lift.csv.
    let (a, b) = (dir.join("a"), dir.join("b"));
    let o = m16ib(&[
        "dynamics",
        "--bag",
        s(&bag),
        "--topic",
        "/joint_trajectory",
        "--no-plots",
        "--no-mcap",
        "--out",
        s(&a),
    ]);
    ok(&o);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("plan 0 of 1, 251 points"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    ok(&m16ib(&[
        "dynamics",
        "--trj",
        s(&plan.join("lift.csv")),
        "--rates",
        "file",
        "--no-plots",
        "--no-mcap",
        "--out",
        s(&b),
    ]));
    let from_bag = numbers(&std::fs::read_to_string(a.join("lift.ros2.csv")).unwrap());
    let from_csv = numbers(&std::fs::read_to_string(b.join("lift.csv")).unwrap());
    assert_eq!(from_bag.len(), from_csv.len());
    for (x, y) in from_bag.iter().zip(&from_csv) {
        for (u, v) in x.iter().zip(y) {
            assert!((u - v).abs() <= 1e-12 * v.abs().max(1.0), "{u} vs {v}");
        }
    }
    // The joint states carry the torques as effort: measured = computed, residual 0.
    let c = dir.join("c");
    ok(&m16ib(&[
        "dynamics",
        "--bag",
        s(&bag),
        "--topic",
        "/joint_states",
        "--rates",
        "central",
        "--no-mcap",
        "--out",
        s(&c),
    ]));
    let j = json(&c.join("lift.ros2.summary.json"));
    let residual = j["measured_torque"]["joints"][1]["rms_residual_nm"].as_f64().unwrap();
    assert!(residual < 1e-3, "{residual}");
    assert!(c.join("plots/fig17_measured_torques.png").is_file());
    // retime and simulate take the bag as they take the file.
    let (r1, r2) = (dir.join("r1"), dir.join("r2"));
    let limits = dir.join("limits.json");
    std::fs::write(&limits, r#"{ "acceleration_deg_s2": [100, 100, 100, 200, 200, 200] }"#).unwrap();
    for (out, input) in
        [(&r1, vec!["--bag", s(&bag), "--topic", "/joint_trajectory"]), (&r2, vec!["--trj", s(&plan.join("lift.csv"))])]
    {
        let mut args = vec!["retime", "--limits", s(&limits), "--no-plots", "--no-mcap", "--out", s(out)];
        args.extend(input);
        ok(&m16ib(&args));
    }
    let (d1, d2) = (json(&r1.join("lift.ros2.retimed.summary.json")), json(&r2.join("lift.retimed.summary.json")));
    assert!(
        (d1["duration_s"].as_f64().unwrap() - d2["duration_s"].as_f64().unwrap()).abs() < 1e-9,
        "{} {}",
        d1["duration_s"],
        d2["duration_s"]
    );
    let sim = dir.join("sim");
    ok(&m16ib(&[
        "simulate",
        "--bag",
        s(&bag),
        "--topic",
        "/joint_trajectory",
        "--no-plots",
        "--no-mcap",
        "--out",
        s(&sim),
    ]));
    assert!(sim.join("lift.ros2.sim.csv").is_file());
    // An output in the bag's place (the Foxglove log STEM.mcap of the stem `lift.ros2`) is
    // refused before anything is written; the bag stays as it was.
    let before = std::fs::read(&bag).unwrap();
    let o = m16ib(&["dynamics", "--bag", s(&bag), "--topic", "/joint_trajectory", "--no-plots", "--out", s(&plan)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("would overwrite the input"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(std::fs::read(&bag).unwrap(), before);
    assert!(!plan.join("lift.ros2.csv").exists());
    // --index picks a plan: a stream of joint states has none.
    let never = dir.join("never");
    let o = m16ib(&["dynamics", "--bag", s(&bag), "--topic", "/joint_states", "--index", "0", "--out", s(&never)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("stream of joint states"));
    assert!(!never.exists());
}

#[test]
fn the_payload_is_identified_from_the_joint_states_of_a_bag() {
    let dir = scratch!("identify_bag");
    let run = dir.join("run");
    ok(&m16ib(&[&["excite"][..], &PAYLOAD_7KG, &["--ros2", "--no-plots", "--no-mcap", "--out", s(&run)]].concat()));
    let out = dir.join("out");
    let o =
        m16ib(&["identify", "--bag", s(&run.join("excite.ros2.mcap")), "--topic", "/joint_states", "--out", s(&out)]);
    ok(&o);
    let j = json(&out.join("excite.ros2.payload.json"));
    assert!((j["mass_kg"].as_f64().unwrap() - 7.0).abs() < 0.01 * 7.0, "{}", j["mass_kg"]);
    // A plan has no measured torques.
    let o = m16ib(&[
        "identify",
        "--bag",
        s(&run.join("excite.ros2.mcap")),
        "--topic",
        "/joint_trajectory",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no effort"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bag_flags_are_checked_before_anything_is_read() {
    let dir = scratch!("bag_flags");
    let out = dir.join("out");
    let not_a_bag = dir.join("x.mcap");
    std::fs::write(&not_a_bag, "hello").unwrap();
    let empty = dir.join("empty_bag");
    std::fs::create_dir_all(&empty).unwrap();
    for (args, code, mention) in [
        (vec!["dynamics", "--out", s(&out)], 2, "--trj"),
        (vec!["dynamics", "--trj", "a.csv", "--bag", "b.mcap", "--out", s(&out)], 2, "cannot be used with"),
        (vec!["dynamics", "--trj", "a.csv", "--topic", "/x", "--out", s(&out)], 2, "--bag"),
        (vec!["dynamics", "--bag", s(&not_a_bag), "--out", s(&out)], 2, "not an MCAP file"),
        (vec!["dynamics", "--bag", s(&dir.join("missing.mcap")), "--out", s(&out)], 1, "missing.mcap"),
        (vec!["dynamics", "--bag", s(&empty), "--out", s(&out)], 2, "without a .mcap file"),
        (vec!["dynamics", "--bag", s(&dir), "--out", s(&out)], 2, "x.mcap: is not an MCAP file"),
        (vec!["simulate", "--bag", s(&not_a_bag), "--resample", "-1", "--out", s(&out)], 2, "not an MCAP file"),
    ] {
        let o = m16ib(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(mention), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}
