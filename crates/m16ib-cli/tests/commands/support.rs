//! What every module here needs: the binary under test, scratch folders that no
//! other module shares, and the readers of what it writes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `m16ib` binary that this test build made, with `args`.
pub fn m16ib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_m16ib")).args(args).output().expect("run m16ib")
}

/// `CARGO_TARGET_TMPDIR/<module>/<name>`, emptied: created when `create`, else
/// only its parent (for a test that needs the path free).
pub fn scratch_in(module: &str, name: &str, create: bool) -> PathBuf {
    let module = module.rsplit("::").next().unwrap_or(module);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(module).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(if create { &dir } else { dir.parent().unwrap() }).unwrap();
    dir
}

/// A fresh, empty scratch folder of the calling module.
macro_rules! scratch {
    ($name:expr) => {
        $crate::support::scratch_in(module_path!(), &$name, true)
    };
}

/// A scratch path of the calling module that does not exist (its parent does).
macro_rules! scratch_path {
    ($name:expr) => {
        $crate::support::scratch_in(module_path!(), &$name, false)
    };
}

/// The path as the `&str` an argument list takes.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Asserts that the run succeeded, showing its stderr if not.
pub fn ok(o: &Output) {
    assert!(o.status.success(), "{:?}: {}", o.status, String::from_utf8_lossy(&o.stderr));
}

/// A JSON file read back.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The numbers of a CSV text below its header row.
pub fn numbers(csv: &str) -> Vec<Vec<f64>> {
    csv.lines().skip(1).map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect()
}

/// The payload of the identification tests, as flags: 7 kg at (50, −20, 120) mm with a full inertia.
pub const PAYLOAD_7KG: [&str; 6] =
    ["--mass", "7", "--payload-com", "0.05,-0.02,0.12", "--payload-inertia", "0.08,0.06,0.05,0.01,-0.005,0.004"];
