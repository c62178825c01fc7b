//! Hostile input: each class of input that crashed, lied or was
//! silently accepted, with the refusal that replaces it.

use m16ib_core::io::input::MAX_URDF_BYTES;
use m16ib_core::jobs::dynamics::{dynamics, SampleRates};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::limits::{check_limits, parse_limits, Limits, Quantity};
use m16ib_core::kinematics::ik::{ik_interruptible, IkOptions};
use m16ib_core::math::consts::{MAX_JOB_BYTES, MAX_MASS};
use m16ib_core::timing::path::LinePath;
use m16ib_core::{io::csv, io::trj, io::urdf_export, Error, Payload, Pose, Robot, Trajectory};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3, Vector6};

fn exported() -> String {
    urdf_export::to_urdf_string(&Robot::m16ib(0.0))
}

/// The element and problem of a URDF refused.
fn urdf_refusal(xml: &str) -> (String, String) {
    match Robot::from_urdf_str(xml, None, None, Payload::point(0.0).unwrap()) {
        Err(Error::Urdf { element, problem, .. }) => (element, problem),
        other => panic!("expected a URDF error, got {:?}", other.map(|r| r.names().robot.clone())),
    }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("m16ib-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

// Class 1: depth and size.

#[test]
fn deep_xml_is_refused_without_overflowing_the_stack() {
    // 20 000 levels overflowed the stack of urdf-rs's tree builder (SIGABRT).
    let n = 20_000;
    let xml = format!("<robot name=\"r\">{}{}</robot>", "<a>".repeat(n), "</a>".repeat(n));
    let (element, problem) = urdf_refusal(&xml);
    assert_eq!(element, "XML");
    assert!(problem.contains("line 1") && problem.contains("deeper than 256"), "{problem}");
}

#[test]
fn nesting_at_the_bound_is_safe_in_a_small_thread_stack() {
    // 253 nested elements inside a link's <visual> (256 levels: robot, link, visual)
    // load in a 2 MiB thread, the smallest stack a caller (a test, a Python thread)
    // gives; urdf-rs's deserializer walks them and ignores them.
    let xml = exported().replacen("</visual>", &format!("{}{}</visual>", "<a>".repeat(253), "</a>".repeat(253)), 1);
    assert!(xml.contains("<a><a>"));
    let robot = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || Robot::from_urdf_str(&xml, None, None, Payload::point(0.0).unwrap()).map(|r| r.total_mass()))
        .unwrap()
        .join()
        .expect("no stack overflow");
    assert!((robot.unwrap() - Robot::m16ib(0.0).total_mass()).abs() < 1e-9);
    // One more level is refused.
    let deeper = exported().replacen("</visual>", &format!("{}{}</visual>", "<a>".repeat(254), "</a>".repeat(254)), 1);
    assert!(urdf_refusal(&deeper).1.contains("deeper than 256"));
}

#[test]
fn an_endless_or_huge_urdf_file_is_refused_at_the_bound() {
    let zero = std::path::Path::new("/dev/zero");
    if zero.exists() {
        // A device is refused before it is opened (a FIFO would block the open forever).
        match Robot::from_urdf_file(zero, None, None, Payload::point(0.0).unwrap()) {
            Err(e) => {
                assert!(e.to_string().contains("/dev/zero") && e.to_string().contains("not a regular file"), "{e}")
            }
            Ok(_) => panic!("/dev/zero read as a URDF"),
        }
    } else {
        eprintln!("skipped the /dev/zero case: no /dev/zero here");
    }
    let big = scratch("big.urdf");
    std::fs::File::create(&big).unwrap().set_len(MAX_URDF_BYTES + 1).unwrap();
    let e = Robot::from_urdf_file(&big, None, None, Payload::point(0.0).unwrap()).unwrap_err();
    assert!(matches!(e, Error::Urdf { .. }) && e.to_string().contains("4 MiB"), "{e}");
}

// Class 8: strict URDF.

#[test]
fn junk_in_a_urdf_is_refused_naming_the_line() {
    let good = exported();
    let line_of = |needle: &str| 1 + good[..good.find(needle).unwrap()].matches('\n').count();
    let first = r#"<origin xyz="0 0 0" rpy="0 0 0"/>"#;
    let at = line_of(first);
    for (bad, says) in [
        (r#"<origin xyz="0 0 0 junk" rpy="0 0 0"/>"#, "`junk` is not a number"),
        (r#"<origin xyz="1e 0.05 0" rpy="0 0 0"/>"#, "`1e` is not a number"),
        (r#"<origin xyz="0 0" rpy="0 0 0"/>"#, "expected 3 numbers"),
        (r#"<origin xyz="0 0 0" rpy="0 0 0 0"/>"#, "found 4"),
        (r#"<origin xyz="0 0 0" rpy="0,0,0"/>"#, "`0,0,0` is not a number"),
    ] {
        let (element, problem) = urdf_refusal(&good.replacen(first, bad, 1));
        assert_eq!(element, "XML");
        assert!(problem.starts_with(&format!("line {at}:")) && problem.contains(says), "{bad}: {problem}");
    }
    let lines = good.lines().count();
    for (tail, says) in [("garbage", "outside the root"), ("<robot name=\"b\"/>", "after the end of the root")] {
        let (_, problem) = urdf_refusal(&format!("{good}{tail}"));
        assert!(problem.contains(says) && problem.contains(&format!("line {}", lines + 1)), "{tail}: {problem}");
    }
    // Whitespace, comments and processing instructions after the root are fine.
    assert!(Robot::from_urdf_str(&format!("{good}\n<!-- end -->\n"), None, None, Payload::point(0.0).unwrap()).is_ok());
    for c in ['\u{1}', '\u{7f}', '\u{85}', '\0'] {
        let (_, problem) = urdf_refusal(&good.replacen("name=\"link_2\"", &format!("name=\"link{c}_2\""), 1));
        assert!(problem.contains(&format!("U+{:04X}", c as u32)), "{problem}");
    }
}

#[test]
fn a_non_utf8_urdf_is_a_urdf_error_naming_the_line() {
    let p = scratch("latin1.urdf");
    let mut bytes = exported().into_bytes();
    let i = bytes.windows(6).position(|w| w == b"link_3").unwrap();
    bytes[i] = 0xe9;
    std::fs::write(&p, &bytes).unwrap();
    let line = 1 + bytes[..i].iter().filter(|&&b| b == b'\n').count();
    let e = Robot::from_urdf_file(&p, None, None, Payload::point(0.0).unwrap()).unwrap_err();
    assert!(matches!(e, Error::Urdf { .. }), "{e}");
    assert!(e.to_string().contains(&format!("line {line}: not UTF-8")), "{e}");
}

#[test]
fn urdf_numbers_beyond_physics_are_refused() {
    let good = exported();
    let (element, problem) = urdf_refusal(&good.replacen(r#"<mass value="0"/>"#, r#"<mass value="1e308"/>"#, 1));
    assert!(element.starts_with("link") && problem.contains("above 1000000 kg"), "{element}: {problem}");
}

// Class 8: strict text files.

#[test]
fn trj_separators_are_spaces_and_tabs_only() {
    let row = "0.1 0.2 0.3 0.4 0.5 0.6 1";
    assert!(trj::parse_trj(&format!("2 0.04\n{row}\n0.1\t0.2  0.3 0.4 0.5 0.6 1 \r\n")).is_ok());
    for sep in ['\u{a0}', '\u{3000}', '\u{b}', '\u{c}', '\u{2009}'] {
        let bad = row.replacen(' ', &sep.to_string(), 1);
        match trj::parse_trj(&format!("2 0.04\n{row}\n{bad}\n")) {
            Err(Error::Parse { line: 3, reason, .. }) => {
                assert!(
                    reason.contains(&format!("U+{:04X}", sep as u32)) && reason.contains("spaces and tabs"),
                    "{reason}"
                )
            }
            other => panic!("{sep:?}: {other:?}"),
        }
    }
    let csv = "t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n1,0,0,0,0,\u{a0}0,0\n";
    assert!(matches!(csv::parse_csv(csv), Err(Error::Parse { line: 3, .. })));
}

#[test]
fn a_limits_key_given_twice_is_refused() {
    let text = "{\n  \"torque_nm\": [1, 2, 3, 4, 5, 6],\n  \"comment\": null,\n  \"torque_nm\": [1000, 1000, 1000, 1000, 1000, 1000]\n}";
    match parse_limits(text, Limits::default()) {
        Err(Error::Parse { line: 4, reason, .. }) => {
            assert!(reason.contains("`torque_nm`") && reason.contains("line 2"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

// Class 2: nothing non-finite, nothing hidden.

#[test]
fn a_nan_never_hides_an_exceeded_limit() {
    let nan = Vector6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0);
    let traj = Trajectory {
        dt: 1.0,
        t: vec![0.0, 1.0],
        q: vec![Vector6::zeros(); 2],
        qd: vec![Vector6::zeros(); 2],
        qdd: vec![Vector6::zeros(); 2],
        tau: vec![Vector6::zeros(), nan],
        ..Default::default()
    };
    let limits = Limits { tau_max: [Some(100.0); 6], ..Limits::default() };
    let v = check_limits(&limits, &traj);
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!((v[0].joint, v[0].quantity, v[0].samples, v[0].t), (1, Quantity::Torque, 1, 1.0));
}

#[test]
fn an_overflowing_mass_is_refused_by_name() {
    for m in [1e308, MAX_MASS * 1.01, f64::INFINITY, -1.0] {
        match Payload::point(m) {
            Err(Error::InvalidParameter { name: "mass", .. }) => {}
            other => panic!("{m}: {other:?}"),
        }
    }
    // At the bound the lift is finite.
    let traj = lift(&Robot::m16ib(MAX_MASS), &LiftSpec::default()).unwrap();
    assert!(traj.tau.iter().all(|t| t.iter().all(|x| x.is_finite())));
    assert!(traj.first_out_of_bounds().is_none());
}

#[test]
fn dynamics_of_hostile_samples_fails_naming_the_input() {
    let robot = Robot::m16ib(2.0);
    let traj = lift(&robot, &LiftSpec::default()).unwrap();
    // dT = 1e-300: the rates from the samples overflow; the error names dT.
    let mut text = trj::to_trj_string(&traj);
    let header_end = text.find('\n').unwrap();
    text.replace_range(..header_end, "       251 1e-300 ");
    let input = trj::parse_trj(&text).unwrap().to_trajectory();
    match dynamics(&robot, &input, SampleRates::Central) {
        Err(e @ Error::Overflow { .. }) => assert!(e.to_string().contains("dT = 1e-300 s"), "{e}"),
        other => panic!("{:?}", other.map(|t| t.tau[0])),
    }
    // Angles of ±1e300: refused by the reader with the line, and by the job for arrays.
    let line3 = text.lines().nth(2).unwrap().to_string();
    let bad = text.replacen(&line3, &line3.replacen(line3.split(' ').next().unwrap(), "-1e300", 1), 1);
    match trj::parse_trj(&bad) {
        Err(Error::Parse { line: 3, reason, .. }) => assert!(reason.contains("-1e300"), "{reason}"),
        other => panic!("{other:?}"),
    }
    let mut arrays = traj.clone();
    arrays.q[2][0] = 1e300;
    match dynamics(&robot, &arrays, SampleRates::Central) {
        Err(Error::InvalidParameter { name: "trajectory", value, reason }) => {
            assert!(value == "sample 2" && reason.contains("1e300"), "{value}: {reason}")
        }
        other => panic!("{:?}", other.map(|t| t.tau[0])),
    }
    // Given rates of 1e308 (`--rates file`): refused by the CSV reader with the line, and by the job.
    let csv_text = csv::to_csv_string(&traj);
    let row = csv_text.lines().nth(4).unwrap().to_string();
    let mut fields: Vec<&str> = row.split(',').collect();
    fields[7] = "1e308";
    let bad = csv_text.replacen(&row, &fields.join(","), 1);
    match csv::parse_csv(&bad) {
        Err(Error::Parse { line: 5, reason, .. }) => assert!(reason.contains("1e308"), "{reason}"),
        other => panic!("{other:?}"),
    }
    let mut given = traj.clone();
    given.qd[3][0] = 1e308;
    assert!(matches!(dynamics(&robot, &given, SampleRates::Given), Err(Error::InvalidParameter { .. })));
}

// Class 6 and 10: the size of a job, messages quoting what was given.

#[test]
fn a_job_too_big_for_memory_is_refused_before_it_starts() {
    let path = LinePath { dt: 1e-6, ..LinePath::default() };
    match path.validate() {
        Err(Error::InvalidParameter { name: "dt", value, reason }) => {
            assert_eq!(value, "1e-6");
            assert!(reason.contains("10000001 samples") && reason.contains("4 GiB"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // Just within the bound the path is accepted (it is not run here).
    let samples = MAX_JOB_BYTES / m16ib_core::math::consts::JOB_BYTES_PER_SAMPLE;
    assert!(LinePath { dt: 10.0 / (samples - 1) as f64, ..LinePath::default() }.validate().is_ok());
    // An allocation the system refuses is an error, not an abort.
    assert!(matches!(Trajectory::try_with_capacity(0.1, usize::MAX / 8), Err(Error::OutOfMemory { .. })));
}

#[test]
fn a_huge_time_is_blamed_on_time_quoted_as_given() {
    match (LinePath { duration: 1e308, ..LinePath::default() }).validate() {
        Err(Error::InvalidParameter { name: "time", value, .. }) => assert_eq!(value, "1e308"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_direction_is_normalised_without_overflow_and_quoted() {
    let d = LinePath::unit_direction([1e200, 1e200, 0.0]).unwrap();
    assert!((d - Vector3::new(1.0, 1.0, 0.0).normalize()).amax() < 1e-15);
    let e = LinePath::unit_direction([0.0, 0.0, 0.0]).unwrap_err();
    assert!(e.to_string().contains("[0.0, 0.0, 0.0]"), "{e}");
}

// Class 9: the payload's inertia and a long IK.

#[test]
fn a_payload_inertia_that_is_not_positive_semi_definite_is_refused() {
    let z = Vector3::zeros();
    for bad in [-Matrix3::identity(), Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -0.1))] {
        match Payload::new(2.0, z, bad) {
            Err(Error::InvalidParameter { name: "payload inertia", reason, .. }) => {
                assert!(reason.contains("positive semi-definite"), "{reason}")
            }
            other => panic!("{other:?}"),
        }
    }
    assert!(Payload::new(2.0, z, Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.0))).is_ok());
}

#[test]
fn an_unreachable_ik_stops_when_interrupted() {
    let robot = Robot::m16ib(2.0);
    let far = Pose::from_parts(Translation3::new(10.0, 0.0, 0.0), Rotation3::identity());
    let opts = IkOptions { max_iterations: 1_000_000_000, ..IkOptions::default() };
    let mut asked = 0;
    let r = ik_interruptible(&robot, &far, &Vector6::repeat(0.1), &opts, &mut || {
        asked += 1;
        asked == 3
    });
    match r {
        Err(Error::Interrupted { iterations }) => {
            assert_eq!(iterations, 3 * m16ib_core::kinematics::ik::CHECK_EVERY - 1)
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_tiny_dt_is_refused_with_a_readable_sample_count() {
    let path = LinePath { dt: 1e-300, ..LinePath::default() };
    let msg = path.validate().unwrap_err().to_string();
    // 10 s / 1e-300 s: the count in e-notation, not three hundred digits.
    assert!(msg.contains("e300 samples") || msg.contains("e301 samples"), "{msg}");
    assert!(msg.len() < 200, "{msg}");
}
