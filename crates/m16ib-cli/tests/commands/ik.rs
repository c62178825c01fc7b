//! `m16ib ik` and `m16ib lift --config` as a user runs them.

use std::path::Path;
use std::process::Output;

use crate::support::m16ib;
use m16ib_core::{Pose, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// FANUC's W, P, R (rad) by hand: Rz(R) Ry(P) Rx(W) about the fixed base axes.
fn wpr(w: f64, p: f64, r: f64) -> Matrix3<f64> {
    let (sw, cw, sp, cp, sr, cr) = (w.sin(), w.cos(), p.sin(), p.cos(), r.sin(), r.cos());
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cw, -sw, 0.0, sw, cw);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cr, -sr, 0.0, sr, cr, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// The solution lines: (configuration, six angles, limits, singular).
fn solutions(out: &str) -> Vec<(String, Vector6<f64>, String, String)> {
    out.lines()
        .skip(2)
        .map(|l| {
            let (config, rest) = l.split_at(16);
            let f: Vec<&str> = rest.split_whitespace().collect();
            let q = Vector6::from_fn(|i, _| f[i].parse::<f64>().unwrap());
            (config.trim().to_string(), q, f[6..f.len() - 1].join(" "), f[f.len() - 1].to_string())
        })
        .collect()
}

fn gap(a: &Pose, r: &Matrix3<f64>, p: &Vector3<f64>) -> f64 {
    (a.rotation.matrix() - r).amax().max((a.translation.vector - p).amax())
}

#[test]
fn ik_prints_every_solution_with_its_configuration() {
    let out = stdout(&m16ib(&["ik", "--pose", "1200,100,900,170,-20,30"]));
    let lines = solutions(&out);
    assert!(out.starts_with("m16ib ik: robot 'm16ib', pose 1200, 100, 900, 170, -20, 30 (mm, deg): 8 solutions\n"));
    assert!(out.lines().nth(1).unwrap().starts_with("config "), "{out}");
    assert_eq!(lines.len(), 8);
    let robot = Robot::m16ib(0.0);
    let r = wpr(170f64.to_radians(), (-20f64).to_radians(), 30f64.to_radians());
    let p = Vector3::new(1.2, 0.1, 0.9);
    let mut configs: Vec<&str> = vec![];
    for (config, deg, limits, singular) in &lines {
        // Printed to 1e-4°: FK within a few 1e-6 of the pose.
        assert!(gap(&robot.fk(&deg.map(f64::to_radians)), &r, &p) < 5e-6, "{config} {deg}");
        assert!(config.ends_with(", 0, 0, 0") || config.contains(", 1") || config.contains(", -1"), "{config}");
        let q = deg.map(f64::to_radians);
        let inside = robot.check_range(&q);
        assert_eq!(limits == "within", inside.is_ok(), "{config}: {limits}");
        if let Err(m16ib_core::Error::JointOutOfRange { joint, .. }) = inside {
            assert_eq!(limits, &format!("J{joint} out"));
        }
        assert_eq!(singular, "no");
        configs.push(&config[..5]);
    }
    configs.sort();
    configs.dedup();
    assert_eq!(configs.len(), 8, "{out}");
    // The same in m and rad.
    let (w, pp, rr) = (170f64.to_radians(), (-20f64).to_radians(), 30f64.to_radians());
    let arg = format!("1.2,0.1,0.9,{w},{pp},{rr}");
    let rad = solutions(&stdout(&m16ib(&["ik", "--units", "m-rad", "--pose", &arg])));
    for (a, b) in lines.iter().zip(&rad) {
        assert_eq!(a.0, b.0);
        assert!((a.1.map(f64::to_radians) - b.1).amax() < 3e-6);
    }
}

#[test]
fn ik_of_the_report_start_pose_holds_the_lift_branch() {
    let dir = scratch!("report-start");
    stdout(&m16ib(&["lift", "--no-mcap", "--no-plots", "--out", dir.to_str().unwrap()]));
    let trj = std::fs::read_to_string(dir.join("lift.trj")).unwrap();
    let first: Vec<f64> = trj.lines().nth(1).unwrap().split_whitespace().take(6).map(|x| x.parse().unwrap()).collect();
    // The report's start: flange at (-0.2, 0.6, 0.38) m, x_7 = -z, y_7 = -x, z_7 = y: W -90°, P 90°, R 0.
    let out = stdout(&m16ib(&["ik", "--pose=-200,600,380,-90,90,0"]));
    let lift = solutions(&out)
        .into_iter()
        .find(|s| (s.1.map(f64::to_radians) - Vector6::from_column_slice(&first)).amax() < 1e-5)
        .unwrap_or_else(|| panic!("{first:?} not in\n{out}"));
    assert_eq!(lift.0, "F U T, 0, 0, 0");
}

#[test]
fn lift_config_picks_the_start_branch() {
    let dir = scratch!("config");
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec!["lift", "--no-mcap", "--no-plots", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        (m16ib(&args), out)
    };
    let (o, default) = run("default", &[]);
    stdout(&o);
    // The default branch by name gives the default lift, byte for byte.
    let (o, named) = run("named", &["--config", "F U T"]);
    stdout(&o);
    let trj = |d: &Path| std::fs::read_to_string(d.join("lift.trj")).unwrap();
    assert_eq!(trj(&default), trj(&named));
    // Another branch: the lift starts at that solution of `m16ib ik`.
    let (o, other) = run("other", &["--config", "N D B, 0, 0, 0"]);
    stdout(&o);
    let ik = solutions(&stdout(&m16ib(&["ik", "--pose=-200,600,380,-90,90,0"])));
    let want = ik.iter().find(|s| s.0 == "N D B, 0, 0, 0").unwrap().1.map(f64::to_radians);
    let text = trj(&other);
    let first: Vec<f64> = text.lines().nth(1).unwrap().split_whitespace().take(6).map(|x| x.parse().unwrap()).collect();
    assert!((Vector6::from_column_slice(&first) - want).amax() < 1e-5, "{first:?} vs {want}");
    // A branch outside the limits or turn numbers the pose has not: exit 1, the ones it has listed.
    let (o, _) = run("missing", &["--config", "N U B"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no solution has the configuration N U B") && err.contains("F U T, 0, 0, 0"), "{err}");
    // Bad spellings and --q0 beside --config: exit 2.
    for bad in [
        &["--config", "N U"][..],
        &["--config", "N X T"],
        &["--config", "N U T, 0, 0"],
        &["--config", "F U T", "--q0", "0,0,0,0,0,0"],
    ] {
        let (o, _) = run("bad", bad);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn ik_exit_codes() {
    // Out of reach: exit 1, with the distance.
    let o = m16ib(&["ik", "--pose", "5000,0,1000,180,0,0"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("out of reach") && err.contains("beyond the arm's reach"), "{err}");
    assert!(o.stdout.is_empty());
    // Bad arguments: exit 2.
    for bad in [
        &["ik"][..],
        &["ik", "--pose", "1,2,3,4,5"],
        &["ik", "--pose", "1,2,3,4,5,NaN"],
        &["ik", "--pose", "1,2,3,4,5,6", "--units", "in-deg"],
    ] {
        let o = m16ib(bad);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
    // A huge position or angle: refused by name as typed, not an out-of-reach pose of 300 digits.
    for huge in ["1e300,0,0,0,0,0", "0,0,0,0,0,-1e6"] {
        let o = m16ib(&["ik", "--pose", huge]);
        assert_eq!(o.status.code(), Some(2), "{huge}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("invalid --pose") && err.len() < 200, "{err}");
    }
    // An arm of another family: exit 2, naming the condition.
    use m16ib_core::model::dh::DhRow;
    use m16ib_core::{Inertial, JointLimits, Payload};
    let row = |a: f64, b: f64, alpha: f64| DhRow { a, b, alpha };
    let h = std::f64::consts::FRAC_PI_2;
    let ur5 = Robot::from_dh(
        [
            row(0.0, 0.089, h),
            row(-0.425, 0.0, 0.0),
            row(-0.392, 0.0, 0.0),
            row(0.0, 0.109, h),
            row(0.0, 0.095, -h),
            row(0.0, 0.082, 0.0),
        ],
        JointLimits { q_min: [-6.0; 6], q_max: [6.0; 6], qd_max: [3.0; 6] },
        [Inertial { mass: 1.0, rho: Vector3::zeros(), inertia: Matrix3::identity() }; 6],
        Payload::point(0.0).unwrap(),
        Vector3::new(0.0, 0.0, -9.81),
    )
    .unwrap();
    let file = scratch!("ur5").join("ur5.urdf");
    std::fs::write(&file, m16ib_core::io::urdf_export::to_urdf_string(&ur5)).unwrap();
    let o = m16ib(&["ik", "--pose", "400,100,300,180,0,0", "--robot", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("spherical wrist"), "{err}");
}

#[test]
fn ik_solves_the_ros_industrial_urdf_without_inertia() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/testdata/fanuc_m16ib20.urdf");
    if !file.exists() {
        eprintln!("skipped: ../shared/testdata/fanuc_m16ib20.urdf is absent");
        return;
    }
    let out = stdout(&m16ib(&["ik", "--pose", "1200,100,900,170,-20,30", "--robot", file.to_str().unwrap()]));
    assert!(out.starts_with("m16ib ik: robot 'fanuc_m16ib20'"), "{out}");
    let lines = solutions(&out);
    assert_eq!(lines.len(), 8);
    for (config, deg, _, _) in &lines {
        // N / F is the sign of the file's joint_5 (FANUC's J5).
        assert_eq!(config.starts_with('F'), deg[4] < 0.0, "{config} {deg}");
    }
}
