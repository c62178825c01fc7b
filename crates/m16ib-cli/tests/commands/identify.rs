//! `m16ib identify` on a log written here: the torques of the report-form recursion with a
//! known payload along a multi-sine motion, in lift.csv's format; and logs it must refuse.

use crate::support::{json, m16ib, s, PAYLOAD_7KG};
use m16ib_core::dynamics::rnea::rnea;
use m16ib_core::{io::csv::to_csv_string, Payload, Robot, Trajectory};
use nalgebra::{Matrix3, Vector3, Vector6};

fn log(noise: bool) -> String {
    let bare = Robot::m16ib(0.0);
    let inertia = Matrix3::new(0.08, 0.01, -0.005, 0.01, 0.06, 0.004, -0.005, 0.004, 0.05);
    let loaded = bare.with_payload(Payload::new(7.0, Vector3::new(0.05, -0.02, 0.12), inertia).unwrap());
    let (n, dt) = (4001, 0.002);
    let mut traj = Trajectory { dt, ..Default::default() };
    let q0 = Vector6::from_fn(|i, _| 0.5 * (bare.q_min()[i] + bare.q_max()[i]));
    let amp = [0.5, 0.3, 0.3, 1.2, 0.9, 1.4];
    let mut seed = 12345u64;
    for k in 0..n {
        let t = k as f64 * dt;
        let (mut q, mut qd, mut qdd) = (q0, Vector6::zeros(), Vector6::zeros());
        for i in 0..6 {
            for l in 1..=3 {
                let (w, ph, a) =
                    (l as f64 * std::f64::consts::TAU / 4.0, 0.7 * (i * l) as f64, amp[i] / (2.0 * l as f64));
                q[i] += a * (w * t + ph).sin();
                qd[i] += a * w * (w * t + ph).cos();
                qdd[i] -= a * w * w * (w * t + ph).sin();
            }
        }
        let mut tau = rnea(&loaded, &q, &qd, &qdd);
        if noise {
            // Uniform noise of ±0.5 N·m (a small generator of its own).
            tau = tau.map(|x| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                x + ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            });
        }
        traj.t.push(t);
        traj.q.push(q);
        traj.qd.push(qd);
        traj.qdd.push(qdd);
        traj.tau.push(tau);
    }
    to_csv_string(&traj)
}

#[test]
fn identify_writes_the_payload_with_its_error_bars() {
    let dir = scratch!("identify");
    for noise in [false, true] {
        let path = dir.join(if noise { "noisy.csv" } else { "exact.csv" });
        std::fs::write(&path, log(noise)).unwrap();
        let out = dir.join("out");
        let o = m16ib(&["identify", "--log", s(&path), "--out", s(&out)]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains("a physical body: use it with --payload") && stdout.contains("(or as --mass"),
            "{stdout}"
        );
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let j = json(&out.join(format!("{stem}.payload.json")));
        assert_eq!((j["format"].as_str(), j["samples"].as_u64()), (Some("m16ib-payload"), Some(4001)));
        let (tol_m, tol_c, tol_i) = if noise { (0.07, 2e-3, 8e-3) } else { (1e-7, 1e-9, 1e-9) };
        assert!((j["mass_kg"].as_f64().unwrap() - 7.0).abs() < tol_m, "{}", j["mass_kg"]);
        for (k, c) in [0.05, -0.02, 0.12].iter().enumerate() {
            assert!((j["com_m"][k].as_f64().unwrap() - c).abs() < tol_c, "{}", j["com_m"]);
        }
        for (k, v) in [0.08, 0.06, 0.05, 0.01, -0.005, 0.004].iter().enumerate() {
            assert!((j["inertia_kgm2"][k].as_f64().unwrap() - v).abs() < tol_i, "{}", j["inertia_kgm2"]);
        }
        assert_eq!(j["physical"], true);
        assert!(j["std"]["mass_kg"].as_f64().unwrap() > 0.0);
    }
    // A known mass is kept; friction is estimated (none in the log: near zero).
    let path = dir.join("exact.csv");
    let out = dir.join("known");
    let o = m16ib(&["identify", "--log", s(&path), "--known-mass", "7", "--friction", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&out.join("exact.payload.json"));
    assert_eq!((j["mass_kg"].as_f64(), j["std"]["mass_kg"].as_f64()), (Some(7.0), Some(0.0)));
    assert!(j["friction"][5]["viscous_nms_per_rad"].as_f64().unwrap().abs() < 1e-6, "{}", j["friction"]);
}

#[test]
fn logs_that_cannot_identify_a_payload_are_refused_and_nothing_is_written() {
    let dir = scratch!("identify_refused");
    let out = dir.join("out");
    // The report's lift: a straight line, slow: it does not excite the inertia.
    let plan = dir.join("plan");
    assert!(m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(&plan)]).status.success());
    let o = m16ib(&["identify", "--log", s(&plan.join("lift.csv")), "--out", s(&out)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("does not excite") && err.contains("I_"), "{err}");
    // A log without torques, a .trj (angles only), a bad known mass.
    let angles = dir.join("angles.csv");
    std::fs::write(&angles, "t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n0.2,0,0,0,0,0,0\n0.3,0,0,0,0,0,0\n")
        .unwrap();
    let o = m16ib(&["identify", "--log", s(&angles), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("tau1"), "{}", String::from_utf8_lossy(&o.stderr));
    let o = m16ib(&["identify", "--log", s(&plan.join("lift.trj")), "--out", s(&out)]);
    assert_ne!(o.status.code(), Some(0));
    for mass in ["-2", "1e308"] {
        let o = m16ib(&["identify", "--log", s(&plan.join("lift.csv")), "--known-mass", mass, "--out", s(&out)]);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("known-mass"), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = m16ib(&["identify", "--log", s(&dir.join("missing.csv")), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!out.exists(), "a refused log wrote {}", out.display());
}

/// The whole procedure on the command line: `excite` writes the motion with the torques of a
/// known payload, `identify` gives the payload back from them, also from a log holding only
/// t, q and tau in another order (the rates then derived from the angles, with a warning).
#[test]
fn excite_then_identify_gives_the_payload_back() {
    let dir = scratch!("excite_identify");
    let plan = dir.join("plan");
    let o = m16ib(&[&["excite"][..], &PAYLOAD_7KG, &["--no-plots", "--no-mcap", "--out", s(&plan)]].concat());
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("condition number of the payload regressor") && stdout.contains("random"), "{stdout}");
    let f = json(&plan.join("excite.fourier.json"));
    assert_eq!((f["format"].as_str(), f["joints"].to_string().as_str()), (Some("m16ib-excitation"), "[4,5,6]"));
    assert!(f["condition_number"].as_f64().unwrap() < f["random_condition_numbers"][0].as_f64().unwrap());
    for name in ["excite.csv", "excite.trj", "excite.summary.json"] {
        assert!(plan.join(name).is_file(), "{name}");
    }
    let out = dir.join("out");
    let o = m16ib(&["identify", "--log", s(&plan.join("excite.csv")), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&out.join("excite.payload.json"));
    assert!((j["mass_kg"].as_f64().unwrap() - 7.0).abs() < 1e-6, "{}", j["mass_kg"]);
    // identify and excite report the same condition number of the same samples.
    let (ci, ce) = (j["condition_number"].as_f64().unwrap(), f["condition_number"].as_f64().unwrap());
    assert!((ci / ce - 1.0).abs() < 1e-9, "{ci} vs {ce}");

    // t, tau and q only, the columns in another order: the rates come from the angles.
    let text = std::fs::read_to_string(plan.join("excite.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = (19..25).chain([0]).chain(1..7).collect();
    let mut log = keep.iter().map(|&c| head[c]).collect::<Vec<_>>().join(",") + "\n";
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        log += &(keep.iter().map(|&c| f[c]).collect::<Vec<_>>().join(",") + "\n");
    }
    let bare = dir.join("tau_t_q.csv");
    std::fs::write(&bare, log).unwrap();
    let o = m16ib(&["identify", "--log", s(&bare), "--out", s(&out)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("derived from the logged angles (fourth-order central differences)"), "{err}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("central rates"));
    let j = json(&out.join("tau_t_q.payload.json"));
    // Fourth-order stencils: the rates' error leaves 1e-9 of the mass, 1e-7 kg·m² of the inertia.
    assert!((j["mass_kg"].as_f64().unwrap() - 7.0).abs() < 1e-7 * 7.0, "{}", j["mass_kg"]);
    for (k, v) in [0.08, 0.06, 0.05, 0.01, -0.005, 0.004].iter().enumerate() {
        assert!((j["inertia_kgm2"][k].as_f64().unwrap() - v).abs() < 1e-6, "{}", j["inertia_kgm2"]);
    }
    // --rates file on such a log names what is missing.
    let o = m16ib(&["identify", "--log", s(&bare), "--rates", "file", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no qd and qdd"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bad_excitation_arguments_are_refused_by_name_and_nothing_is_written() {
    let dir = scratch!("excite_refused");
    let out = dir.join("out");
    for (args, name) in [
        (&["--harmonics", "1"][..], "harmonics"),
        (&["--harmonics", "x"][..], "--harmonics"),
        (&["--period", "nan"][..], "--period"),
        (&["--period", "-3"][..], "period"),
        (&["--joints", "0-7"][..], "--joints"),
        (&["--joints", "6-4"][..], "--joints"),
        (&["--joints", ""][..], "--joints"),
        (&["--q0", "0,0,0,0,200,0"][..], "q0"),
        (&["--q0", "0,0,0"][..], "--q0"),
        (&["--dt", "0"][..], "dt"),
        (&["--dt", "5"][..], "dt"),
        (&["--seed", "-1"][..], "--seed"),
        (&["--joints", "1"][..], "cannot identify the payload"),
    ] {
        let mut argv = vec!["excite", "--no-plots", "--out", s(&out)];
        argv.extend_from_slice(args);
        let o = m16ib(&argv);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// `--payload FILE` is the identified payload as it is: the same torques as the same numbers
/// given by --mass, --payload-com and --payload-inertia; bad payload files are refused by
/// file and line, nothing written.
#[test]
fn an_identified_payload_is_used_as_it_is() {
    let dir = scratch!("payload_file");
    let log_path = dir.join("exact.csv");
    std::fs::write(&log_path, log(false)).unwrap();
    let id = dir.join("id");
    assert!(m16ib(&["identify", "--log", s(&log_path), "--out", s(&id)]).status.success());
    let file = id.join("exact.payload.json");
    let j = json(&file);
    let list =
        |v: &serde_json::Value| v.as_array().unwrap().iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
    let (mass, com, inertia) = (j["mass_kg"].to_string(), list(&j["com_m"]), list(&j["inertia_kgm2"]));
    let (a, b) = (dir.join("a"), dir.join("b"));
    let base = ["lift", "--no-plots", "--no-mcap"];
    let o = m16ib(&[&base[..], &["--payload", s(&file), "--out", s(&a)]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let args = ["--mass", &mass, "--payload-com", &com, "--payload-inertia", &inertia, "--out", s(&b)];
    let o = m16ib(&[&base[..], &args[..]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(a.join("lift.csv")).unwrap(), std::fs::read(b.join("lift.csv")).unwrap());
    let c = dir.join("c");
    let o = m16ib(&["lift", "--payload", s(&file), "--mass", "3", "--out", s(&c)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot be used with"));

    let good = std::fs::read_to_string(&file).unwrap();
    let line_of = |key: &str| good.lines().position(|l| l.contains(&format!("\"{key}\":"))).unwrap() + 1;
    let (mass_line, format_line) = (line_of("mass_kg"), line_of("format"));
    for (name, text, line, mention) in [
        ("not_json", "mass 7".to_string(), 1, "not a payload file"),
        ("unknown", good.replacen("\"robot\"", "\"robott\"", 1), line_of("robot"), "unknown key `robott`"),
        ("twice", good.replacen("\"samples\"", "\"mass_kg\"", 1), line_of("samples"), "given twice"),
        ("negative", good.replacen(&format!("\"mass_kg\": {mass}"), "\"mass_kg\": -7", 1), mass_line, "mass_kg"),
        ("nan", good.replacen(&format!("\"mass_kg\": {mass}"), "\"mass_kg\": NaN", 1), mass_line, "not a payload file"),
        ("huge", good.replacen("\"com_m\": [", "\"com_m\": [1e400, ", 1), line_of("com_m"), "expected [x, y, z]"),
        ("short", good.replacen("\"com_m\": [", "\"com_m\": [7, ", 1), line_of("com_m"), "expected [x, y, z]"),
        ("unphysical", good.replacen("\"physical\": true", "\"physical\": false", 1), 0, "not a physical body"),
        ("format", good.replacen("m16ib-payload", "m16ib-drives", 1), format_line, "`format`"),
        ("missing", "{ \"mass_kg\": 7, \"com_m\": [0, 0, 0] }".to_string(), 1, "no key `inertia_kgm2`"),
    ] {
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, &text).unwrap();
        let out = dir.join(format!("out_{name}"));
        let o = m16ib(&["lift", "--payload", s(&path), "--out", s(&out)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains(mention), "{name}: {err}");
        if line > 0 {
            assert!(err.contains(&format!("{name}.json:{line}:")), "{name}: {err}");
        }
        assert!(!out.exists(), "{name} wrote {}", out.display());
    }
}

/// Torques of the opposite sign convention give a negative mass: the estimate is printed
/// with what it breaks, the run fails (exit 2) and writes nothing, unless --keep-unphysical.
#[test]
fn torques_of_the_wrong_sign_are_refused_unless_kept() {
    let dir = scratch!("identify_wrong_sign");
    let text = log(false);
    let mut lines = text.lines();
    let head = lines.next().unwrap();
    let mut flipped = format!("{head}\n");
    for l in lines {
        let f: Vec<String> = l
            .split(',')
            .enumerate()
            .map(|(c, x)| if (19..25).contains(&c) { format!("{}", -x.parse::<f64>().unwrap()) } else { x.to_string() })
            .collect();
        flipped += &(f.join(",") + "\n");
    }
    let path = dir.join("flipped.csv");
    std::fs::write(&path, flipped).unwrap();
    let out = dir.join("out");
    let o = m16ib(&["identify", "--log", s(&path), "--out", s(&out)]);
    let (stdout, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(stdout.contains("no real body has these parameters: m > 0"), "{stdout}");
    assert!(err.contains("another sign convention") && err.contains("--keep-unphysical"), "{err}");
    assert!(!out.exists());
    let o = m16ib(&["identify", "--log", s(&path), "--keep-unphysical", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&out.join("flipped.payload.json"));
    assert_eq!(j["physical"], false);
    assert!(j["violations"][0].as_str().unwrap().starts_with("m > 0"), "{}", j["violations"]);
}
