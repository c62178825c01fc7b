//! The bytes of every output of the manual's examples, kept as hashes in
//! `golden.txt` beside this file: a refactoring that changes any byte of any
//! file (or of the standard output of `ik` and `urdf`) fails here, naming the
//! example and the file. This is a guard against unintended change, not a proof
//! of correctness (the other modules and `tests/checks` are that).
//!
//! The torques' last bits depend on whether the processor fuses multiply–adds
//! (docs/benchmarks.md, "Why it is fast"), so the hashes are those of an x86-64
//! processor with AVX2 and FMA; elsewhere the test says so and checks nothing.
//! After an intended change of outputs: `M16IB_BLESS_GOLDEN=1 cargo test
//! --workspace --profile ci --test commands golden::` rewrites `golden.txt`
//! (review its diff).

use crate::support::{ok, s};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// FNV-1a, 64 bits: enough to tell two files apart, no dependency.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// Every file under `dir`, by its path relative to `dir` ('/'-separated), hashed.
fn hash_tree(dir: &Path, prefix: &str, out: &mut BTreeMap<String, u64>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for path in entries {
        let name = format!("{prefix}{}", path.file_name().unwrap().to_str().unwrap());
        if path.is_dir() {
            hash_tree(&path, &format!("{name}/"), out);
        } else {
            out.insert(name, fnv1a(&std::fs::read(&path).unwrap()));
        }
    }
}

/// Runs `m16ib args` in `dir` (relative paths, so that no output holds the
/// scratch folder's name) and returns its standard output.
fn run_in(dir: &Path, args: &[&str]) -> Vec<u8> {
    let o = Command::new(env!("CARGO_BIN_EXE_m16ib")).current_dir(dir).args(args).output().expect("run m16ib");
    ok(&o);
    o.stdout
}

const LIMITS: &str =
    r#"{"acceleration_deg_s2": [200, 200, 200, 400, 400, 600], "torque_nm": [100, 300, 80, 20, 20, 10]}"#;
const SWEEP_LIMITS: &str = r#"{"torque_nm": [1000, 300, 200, 100, 100, 100]}"#;

/// The examples of the manual, each in its own folder: (name, arguments, whether
/// its standard output is an output).
const EXAMPLES: &[(&str, &[&str], bool)] = &[
    ("lift", &["lift", "--mass", "2", "--height", "0.2", "--time", "10", "--out", "out"], false),
    ("lift-min", &["lift", "--time", "min", "--limits", "limits.json", "--out", "out"], false),
    ("lift-drives", &["lift", "--drives", "drives.json", "--dwell", "5", "--out", "out"], false),
    (
        "lift-payload",
        &[
            "lift",
            "--mass",
            "2",
            "--payload-com",
            "0,0,0.05",
            "--payload-inertia",
            "0.003333,0.003333,0.003333",
            "--out",
            "out",
        ],
        false,
    ),
    ("dynamics", &["dynamics", "--trj", "lift.trj", "--out", "out"], false),
    ("retime", &["retime", "--trj", "lift.csv", "--limits", "limits.json", "--out", "out"], false),
    ("simulate", &["simulate", "--csv", "lift.csv", "--out", "out"], false),
    (
        "sweep",
        &[
            "sweep",
            "--mass",
            "0:20:5",
            "--height",
            "0.2,0.6,1.5",
            "--time",
            "0.4,1,2,5,10",
            "--limits",
            "sweep-limits.json",
            "--jobs",
            "2",
            "--out",
            "out",
        ],
        false,
    ),
    ("ik", &["ik", "--pose=-200,600,380,-90,90,0"], true),
    ("urdf", &["urdf", "--mass", "2"], true),
];

/// The hashes of every example's outputs, one line each: `example/file hash`.
fn hashes(root: &Path) -> String {
    let mut all = BTreeMap::new();
    let base = root.join("base");
    std::fs::create_dir_all(&base).unwrap();
    run_in(&base, &["lift", "--no-mcap", "--no-plots", "--out", "."]);
    for (name, args, stdout) in EXAMPLES {
        let dir = root.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("limits.json"), LIMITS).unwrap();
        std::fs::write(dir.join("sweep-limits.json"), SWEEP_LIMITS).unwrap();
        let drives = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/drives-m16ib-illustrative.json");
        std::fs::copy(drives, dir.join("drives.json")).unwrap();
        for f in ["lift.trj", "lift.csv"] {
            std::fs::copy(base.join(f), dir.join(f)).unwrap();
        }
        let printed = run_in(&dir, args);
        let mut files = BTreeMap::new();
        if *stdout {
            files.insert("stdout".to_string(), fnv1a(&printed));
        } else {
            hash_tree(&dir.join("out"), "", &mut files);
        }
        for (file, h) in files {
            all.insert(format!("{name}/{file}"), h);
        }
    }
    all.iter().map(|(k, h)| format!("{k} {h:016x}\n")).collect()
}

#[test]
fn the_manuals_examples_write_the_recorded_bytes() {
    #[cfg(target_arch = "x86_64")]
    let fused = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
    #[cfg(not(target_arch = "x86_64"))]
    let fused = false;
    if !fused {
        eprintln!("golden: skipped, the recorded hashes are of an x86-64 processor with AVX2 and FMA");
        return;
    }
    let root = scratch!("examples");
    let got = hashes(&root);
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/commands/golden.txt");
    if std::env::var_os("M16IB_BLESS_GOLDEN").is_some() {
        std::fs::write(&file, &got).unwrap();
        eprintln!("golden: wrote {}", s(&file));
        return;
    }
    let want = std::fs::read_to_string(&file).expect("golden.txt (M16IB_BLESS_GOLDEN=1 writes it)");
    let want: BTreeMap<_, _> = want.lines().filter_map(|l| l.split_once(' ')).collect();
    let got_map: BTreeMap<_, _> = got.lines().filter_map(|l| l.split_once(' ')).collect();
    let differ: Vec<String> = want
        .keys()
        .chain(got_map.keys())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .filter(|k| want.get(*k) != got_map.get(*k))
        .map(|k| format!("{k}: recorded {:?}, written {:?}", want.get(k), got_map.get(k)))
        .collect();
    assert!(differ.is_empty(), "outputs that changed:\n{}", differ.join("\n"));
}
