//! The core's modules form layers: every `crate::` reference points to a
//! module below (no cycle), the model (`robot.rs`) depends only on the data
//! layer beneath it, and the M-16iB's numbers live in its preset file.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module name (`presets::m16ib`) → the core modules its code refers to.
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/m16ib-core/src");
    let mut out = BTreeMap::new();
    let mut files = vec![];
    for dir in [src.clone(), src.join("presets")] {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    for p in files {
        let rel = p.strip_prefix(&src).unwrap().with_extension("");
        let name = rel.to_string_lossy().replace("/mod", "").replace('/', "::");
        if name == "lib" {
            continue; // the crate root re-exports and gathers everything
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let mut deps = BTreeSet::new();
        for line in text.lines() {
            let code = line.split("//").next().unwrap(); // doc links are not dependencies
            for (i, _) in code.match_indices("crate::") {
                let rest = &code[i + 7..];
                let m: String =
                    rest.chars().take_while(|c| c.is_ascii_lowercase() || *c == '_' || c.is_ascii_digit()).collect();
                deps.insert(m);
            }
            if name.starts_with("presets::") && code.contains("super::") {
                deps.insert("presets".into());
            }
        }
        let own = name.split("::").next().unwrap().to_string();
        deps.remove(&own);
        out.insert(name, deps);
    }
    out
}

#[test]
fn core_modules_have_no_import_cycle() {
    let g = imports();
    assert!(g.len() > 20, "found only {} modules", g.len());
    // Kahn's algorithm on the module (top-level) graph.
    let top = |m: &str| m.split("::").next().unwrap().to_string();
    let mut deps: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, d) in &g {
        deps.entry(top(m)).or_default().extend(d.iter().cloned());
    }
    for (m, d) in &deps {
        for x in d {
            assert!(deps.contains_key(x), "{m} refers to crate::{x}, which is no module");
        }
    }
    let mut left = deps.clone();
    let mut order = vec![];
    while !left.is_empty() {
        let ready: Vec<String> =
            left.iter().filter(|(_, d)| d.iter().all(|x| !left.contains_key(x))).map(|(m, _)| m.clone()).collect();
        assert!(!ready.is_empty(), "import cycle among {:?}", left.keys().collect::<Vec<_>>());
        for m in ready {
            left.remove(&m);
            order.push(m);
        }
    }
    assert_eq!(order.first().map(String::as_str), Some("consts"));
}

/// The layers of crates/m16ib-core/README.md, bottom first: a module may use
/// modules of its own layer (without a cycle) and of the layers before it.
const LAYERS: [(&str, &[&str]); 8] = [
    ("data", &["consts", "error", "pose", "inertia", "trig"]),
    ("chain", &["dh", "kinematics"]),
    ("bodies", &["bodies", "spatial", "opw"]),
    ("model", &["robot", "dh_table", "drives"]),
    ("presets", &["presets"]),
    (
        "algorithms",
        &[
            "fk",
            "jacobian",
            "ik",
            "ik_closed",
            "configuration",
            "path",
            "rates",
            "differentiate",
            "rnea",
            "rnea_fast",
            "crba",
            "nonlinear_effects",
            "aba",
            "fd_cholesky",
            "batch",
            "motor",
            "spline",
            "topp",
            "trajectory",
        ],
    ),
    (
        "files",
        &[
            "input",
            "output",
            "json_table",
            "trj",
            "csv",
            "limits",
            "drives_file",
            "robot_file",
            "urdf",
            "urdf_export",
            "xml_scan",
        ],
    ),
    ("jobs", &["summary", "summary_json", "lift", "dynamics", "retime", "min_time", "simulate", "sweep"]),
];

#[test]
fn every_import_points_down_the_layers() {
    let layer = |m: &str| {
        let top = m.split("::").next().unwrap();
        LAYERS.iter().position(|(_, ms)| ms.contains(&top)).unwrap_or_else(|| panic!("{m} is in no layer"))
    };
    for (m, deps) in imports() {
        for d in deps {
            assert!(
                layer(&d) <= layer(&m),
                "{m} ({}) imports crate::{d} ({}), a layer above it",
                LAYERS[layer(&m)].0,
                LAYERS[layer(&d)].0
            );
        }
    }
}

#[test]
fn the_model_depends_only_on_the_data_layer() {
    let g = imports();
    let allowed: BTreeSet<&str> =
        ["bodies", "consts", "dh", "error", "inertia", "kinematics", "opw", "pose", "spatial"].into();
    for (m, bottom) in [
        ("robot", &allowed),
        ("bodies", &allowed),
        ("inertia", &["consts", "error"].into()),
        ("pose", &["error"].into()),
    ] {
        for d in &g[m] {
            assert!(bottom.contains(d.as_str()), "{m}.rs imports crate::{d}, above it");
        }
    }
}

#[test]
fn the_m16ib_numbers_live_in_the_preset_file() {
    // Numbers only the M-16iB has: its DH offsets, link masses and inertias, its speeds.
    let needles = ["0.525", "0.77", "0.74", "39.0", "[3.1, 3.0, 3.0]", "165.0", "1.951302704", "0.38", "-0.2,0.6"];
    // `n` as a number of its own, not part of a longer one.
    let holds = |line: &str, n: &str| {
        line.match_indices(n).any(|(i, _)| {
            let before = line[..i].chars().next_back();
            let after = line[i + n.len()..].chars().next();
            let digit = |c: Option<char>| c.is_some_and(|c| c.is_ascii_digit() || c == '.');
            !digit(before) && !digit(after)
        })
    };
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates");
    let mut stack = vec![src];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                if !p.ends_with("tests") && !p.ends_with("python") {
                    stack.push(p);
                }
                continue;
            }
            if p.extension().is_none_or(|x| x != "rs") || p.ends_with("presets/m16ib.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&p).unwrap();
            for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
                for n in needles {
                    assert!(!holds(line, n), "{} holds the M-16iB's {n}: {line}", p.display());
                }
            }
        }
    }
}
