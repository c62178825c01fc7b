//! Hostile input through the command line: a clean message and
//! the documented exit code, never a crash, never garbage with exit 0, and
//! no output written.

use crate::support::m16ib;
use std::path::Path;

/// Runs `args` with `--out DIR/out` and checks the exit code, that stderr
/// mentions every needle, and that nothing was written.
#[track_caller]
fn refused(dir: &Path, args: &[&str], code: i32, needles: &[&str]) {
    let out = dir.join("out");
    let mut all = args.to_vec();
    all.extend(["--out", out.to_str().unwrap(), "--no-plots", "--no-mcap"]);
    let o = m16ib(&all);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err:?} does not mention {n:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
        "{args:?} wrote into {}",
        out.display()
    );
}

fn exported(dir: &Path) -> String {
    let p = dir.join("m.urdf");
    assert!(m16ib(&["urdf", "-o", p.to_str().unwrap()]).status.success());
    std::fs::read_to_string(p).unwrap()
}

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn hostile_robot_files_exit_2_naming_the_file() {
    let dir = scratch!("robot");
    let n = 20_000;
    let deep = write(&dir, "deep.urdf", format!("<robot name=\"r\">{}{}</robot>", "<a>".repeat(n), "</a>".repeat(n)));
    refused(&dir, &["lift", "--robot", &deep], 2, &["deep.urdf", "nested deeper than 256"]);
    if Path::new("/dev/zero").exists() {
        refused(&dir, &["lift", "--robot", "/dev/zero"], 2, &["/dev/zero", "not a regular file"]);
    } else {
        eprintln!("skipped --robot /dev/zero: no /dev/zero here");
    }
    let good = exported(&dir);
    let junk = write(&dir, "junk.urdf", good.replacen("rpy=\"0 0 0\"", "rpy=\"0 0 0.1 junk\"", 1));
    refused(&dir, &["lift", "--robot", &junk], 2, &["junk.urdf", "line ", "`junk` is not a number"]);
    let tail = write(&dir, "tail.urdf", format!("{good}trailing"));
    refused(&dir, &["lift", "--robot", &tail], 2, &["tail.urdf", "outside the root"]);
    let latin = write(&dir, "latin.urdf", good.replacen("link_1", "link_\u{e9}", 1).replace('\u{e9}', "\u{1}"));
    refused(&dir, &["lift", "--robot", &latin], 2, &["latin.urdf", "U+0001"]);
    let mut bytes = good.into_bytes();
    let i = bytes.windows(6).position(|w| w == b"link_3").unwrap();
    bytes[i] = 0xff;
    let bad = write(&dir, "bad.urdf", bytes);
    refused(&dir, &["lift", "--robot", &bad], 2, &["bad.urdf", "not UTF-8"]);
    // A folder is no readable file.
    let folder = dir.join("folder.urdf");
    std::fs::create_dir_all(&folder).unwrap();
    refused(&dir, &["lift", "--robot", folder.to_str().unwrap()], 2, &["--robot", "folder.urdf", "cannot read"]);
}

#[test]
fn overflowing_arguments_are_refused_by_name() {
    let dir = scratch!("arguments");
    refused(&dir, &["lift", "--mass", "1e308"], 2, &["--mass 1e308", "1000000] kg"]);
    refused(&dir, &["lift", "--time", "1e308"], 2, &["--time 1e308"]);
    refused(&dir, &["lift", "--height", "1e300"], 2, &["--height 1e300"]);
    refused(&dir, &["lift", "--time", "1e-300", "--dt", "1e-301"], 2, &["--time 1e-300", "m/s"]);
    // 10⁷ samples: refused at once, naming dt and the memory, instead of aborting after minutes.
    refused(&dir, &["lift", "--dt", "1e-6"], 2, &["--dt 1e-6", "10000001 samples", "GiB"]);
}

#[test]
fn a_huge_direction_is_normalised_and_a_zero_one_quoted() {
    let dir = scratch!("direction");
    let out = dir.join("ok");
    let o = m16ib(&["lift", "--direction", "1e200,1e200,0", "--out", out.to_str().unwrap(), "--no-plots", "--no-mcap"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("along (0.707, 0.707, 0.000)"));
    refused(&dir, &["lift", "--direction", "0,0,0"], 2, &["--direction [0.0, 0.0, 0.0]"]);
}

#[test]
fn hostile_trajectories_fail_naming_the_input() {
    let dir = scratch!("trajectories");
    let base = dir.join("base");
    let o = m16ib(&["lift", "--out", base.to_str().unwrap(), "--no-plots", "--no-mcap"]);
    assert!(o.status.success());
    let trj = std::fs::read_to_string(base.join("lift.trj")).unwrap();
    let header_end = trj.find('\n').unwrap();
    let tiny = write(&dir, "tiny.trj", format!("       251 1e-300 {}", &trj[header_end..]));
    refused(&dir, &["dynamics", "--trj", &tiny], 1, &["dT = 1e-300 s", "too small"]);
    let lines: Vec<&str> = trj.lines().collect();
    let huge = lines[4].replacen(lines[4].split(' ').next().unwrap(), "1e300", 1);
    let angles = write(&dir, "angles.trj", trj.replacen(lines[4], &huge, 1));
    refused(&dir, &["dynamics", "--trj", &angles], 1, &["angles.trj:5", "1e300"]);
    let nbsp = write(&dir, "nbsp.trj", trj.replacen(lines[3], &lines[3].replacen(' ', "\u{a0}", 1), 1));
    refused(&dir, &["dynamics", "--trj", &nbsp], 1, &["nbsp.trj:4", "U+00A0", "spaces and tabs"]);
    let csv = std::fs::read_to_string(base.join("lift.csv")).unwrap();
    let row = csv.lines().nth(3).unwrap();
    let mut fields: Vec<&str> = row.split(',').collect();
    fields[8] = "1e308";
    let rates = write(&dir, "rates.csv", csv.replacen(row, &fields.join(","), 1));
    refused(&dir, &["dynamics", "--trj", &rates, "--rates", "file"], 1, &["rates.csv:4", "1e308"]);
}

#[test]
fn a_limits_file_with_a_key_twice_is_refused() {
    let dir = scratch!("limits");
    let limits = write(
        &dir,
        "limits.json",
        "{ \"torque_nm\": [1, 2, 3, 4, 5, 6],\n  \"torque_nm\": [1000, 1000, 1000, 1000, 1000, 1000] }",
    );
    refused(&dir, &["lift", "--limits", &limits], 1, &["limits.json:2", "`torque_nm`", "twice"]);
    if Path::new("/dev/zero").exists() {
        refused(&dir, &["lift", "--limits", "/dev/zero"], 1, &["/dev/zero", "not a regular file"]);
    }
}

#[test]
fn a_flag_is_never_taken_for_the_value_of_another() {
    let dir = scratch!("flag_as_value");
    let traj = write(&dir, "t.csv", "t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n0.2,0,0,0,0,0,0\n");
    // Every command's flags that accept a leading '-' (negative numbers, lists), each
    // followed by another flag of its command instead of its value.
    let cases: &[(&[&str], &str, &str)] = &[
        (&["lift", "--time", "--height", "0.2"], "--time", "--height"),
        (&["lift", "--height", "--mass", "2"], "--height", "--mass"),
        (&["lift", "--mass", "--dt", "0.04"], "--mass", "--dt"),
        (&["lift", "--start", "--direction", "0,0,1"], "--start", "--direction"),
        (&["lift", "--q0", "--payload-com", "0,0,0.1"], "--q0", "--payload-com"),
        (&["lift", "--payload-inertia", "-h"], "--payload-inertia", "--help"),
        (&["dynamics", "--trj", &traj, "--mass", "--dwell", "1"], "--mass", "--dwell"),
        (&["simulate", "--csv", &traj, "--kp", "--kd", "1"], "--kp", "--kd"),
        (&["retime", "--trj", &traj, "--dt", "--grid", "100"], "--dt", "--grid"),
        (&["sweep", "--mass", "--height", "0.2"], "--mass", "--height"),
        (&["sweep", "--time", "--jobs", "1"], "--time", "--jobs"),
        (&["urdf", "--mass", "-o", "x.urdf"], "--mass", "--output"),
        (&["ik", "--pose", "--robot", "m16ib"], "--pose", "--robot"),
    ];
    for (args, flag, next) in cases {
        refused(&dir, args, 2, &[&format!("a value is required for '{flag}"), &format!("'{next}' is a flag")]);
    }
    // Negative numbers and hyphen-led lists still reach their own checks.
    refused(&dir, &["lift", "--mass", "-1"], 2, &["--mass", "-1"]);
    refused(&dir, &["lift", "--start", "-0.2,0.6", "--height", "0.2"], 2, &["--start"]);
    refused(&dir, &["lift", "--time", "-inf"], 2, &["--time", "-inf"]);
    // `--name=value` and values after `--` are the user's to give.
    refused(&dir, &["lift", "--mass=--height"], 2, &["--mass"]);
}

#[test]
fn an_input_whose_stem_fills_a_file_name_still_gets_its_outputs() {
    let dir = scratch!("long_stem");
    let plan = dir.join("plan");
    assert!(m16ib(&["lift", "--out", plan.to_str().unwrap(), "--no-plots", "--no-mcap"]).status.success());
    let csv = std::fs::read(plan.join("lift.csv")).unwrap();
    // 251 bytes of stem and `.csv`: the longest name an input can have.
    let (a, b) = ("a".repeat(250) + "1", "a".repeat(250) + "2");
    let (pa, pb) = (write(&dir, &format!("{a}.csv"), &csv), write(&dir, &format!("{b}.csv"), &csv));
    let out = dir.join("out");
    for p in [&pa, &pb] {
        let o = m16ib(&["dynamics", "--trj", p, "--out", out.to_str().unwrap(), "--no-plots"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{err}");
        assert!(err.contains("its stem is 251 bytes"), "{err}");
    }
    for args in [["retime", "--trj", &pa, "--no-plots"], ["simulate", "--csv", &pa, "--no-mcap"]] {
        let o = m16ib(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .chain(std::fs::read_dir(out.join("plots")).unwrap())
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    // Both inputs' outputs, apart (each summary its own), every name within 255 bytes.
    let summaries: Vec<_> = names.iter().filter(|n| n.ends_with(".summary.json") && !n.contains(".retimed")).collect();
    assert_eq!(summaries.len(), 2, "{names:?}");
    assert!(names.iter().any(|n| n.ends_with(".retimed.summary.json")), "{names:?}");
    assert!(names.iter().any(|n| n.ends_with(".sim_fig10_end_effector_acceleration.png")), "{names:?}");
    assert!(names.iter().all(|n| n == "plots" || (n.len() <= 255 && n.starts_with(&"a".repeat(150)))), "{names:?}");
}

/// The peak resident memory (bytes) and exit code of `m16ib args`: the high-water mark
/// `VmHWM` of the process's own memory, read from `/proc/PID/status` while it runs (the
/// kernel's `ru_maxrss` of a child would count this test process's memory too: a spawned
/// child starts as a copy of it). A high-water mark never falls, so the last reading
/// before the exit holds the peak of everything before it.
#[cfg(target_os = "linux")]
fn peak_memory(args: &[&str]) -> (u64, i32) {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_m16ib"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let proc = Path::new("/proc").join(child.id().to_string());
    let mut peak = 0u64;
    loop {
        // Only once it runs m16ib (before the exec the process is still this one).
        let ours = std::fs::read(proc.join("cmdline")).is_ok_and(|c| c.split(|b| *b == 0).any(|a| a == b"--show"));
        if let (true, Ok(status)) = (ours, std::fs::read_to_string(proc.join("status"))) {
            let kb =
                status.lines().find_map(|l| l.strip_prefix("VmHWM:")?.trim().strip_suffix("kB")?.trim().parse().ok());
            peak = peak.max(kb.unwrap_or(0) * 1024);
        }
        if let Some(status) = child.try_wait().unwrap() {
            assert!(peak > 0, "no reading of {args:?}'s memory");
            return (peak, status.code().unwrap_or(-1));
        }
        std::thread::sleep(std::time::Duration::from_micros(100));
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_urdf_costs_a_small_multiple_of_its_size_in_memory() {
    let dir = scratch!("urdf_memory");
    let arm = exported(&dir);
    let show = |path: &str| {
        let o = m16ib(&["robot", "--show", path]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).replace(path, "FILE")
    };
    let small = write(&dir, "arm.urdf", &arm);
    let (base, code) = peak_memory(&["robot", "--show", &small]);
    assert_eq!(code, 0);
    // What m16ib does not read (200 000 empty elements; meshes and materials on every link)
    // costs nothing, and leaves the model as it is; links and joints cost about their text.
    let visual = "<visual><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><geometry><mesh filename=\"package://x/m.stl\"/>\
                  </geometry><material name=\"m\"><color rgba=\"1 1 0 1\"/></material></visual>";
    let dummy = |i| {
        format!(
            "<link name=\"d{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" \
             iyz=\"0\" izz=\"1\"/></inertial></link><joint name=\"dj{i}\" type=\"fixed\"><parent link=\"base_link\"/>\
             <child link=\"d{i}\"/></joint>"
        )
    };
    let cases = [
        ("junk.urdf", arm.replace("</robot>", &("<a/>".repeat(200_000) + "</robot>")), true),
        ("meshes.urdf", arm.replace("</link>", &(visual.repeat(500) + "</link>")), true),
        ("links.urdf", arm.replace("</robot>", &((0..2000).map(dummy).collect::<String>() + "</robot>")), false),
    ];
    for (name, text, same_model) in cases {
        let path = write(&dir, name, &text);
        let (peak, code) = peak_memory(&["robot", "--show", &path]);
        assert_eq!(code, 0, "{name}");
        let (size, extra) = (text.len() as u64, peak.saturating_sub(base));
        eprintln!("{name}: {} kB, {} kB more memory than the arm's {} kB", size / 1000, extra / 1000, base / 1000);
        assert!(extra <= 3 * size + (4 << 20), "{name}: {size} bytes cost {extra} bytes of memory");
        if same_model {
            assert_eq!(show(&path), show(&small), "{name}");
        }
    }
}
