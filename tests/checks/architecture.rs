//! The core's layers, read from its folders: `lib.rs` declares one module per
//! layer, bottom first, and each layer's folder holds its modules. Every
//! `crate::` reference points to a module of its own layer (without a cycle) or
//! of a layer below; the crate documentation's table lists every module under its
//! layer; every layer has a module doc; the model depends only on the layers
//! beneath it; and the M-16iB's numbers live in its preset file.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/m16ib-core/src")
}

/// The layers in the order `lib.rs` declares them.
fn layers() -> Vec<String> {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let layers: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod ").and_then(|r| r.strip_suffix(';')).map(str::to_string))
        .collect();
    assert!(layers.len() >= 5, "lib.rs declares the layers {layers:?}");
    layers
}

/// Every file of the core but `lib.rs`, by its module (`model::presets::m16ib`;
/// a layer's own `mod.rs` is the layer).
fn files() -> BTreeMap<String, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(src()).unwrap().with_extension("");
                let name = rel.to_string_lossy().replace("/mod", "").replace('/', "::");
                if name != "lib" {
                    out.insert(name, p);
                }
            }
        }
    }
    out
}

/// `layer::module` of a module path (a layer's own `mod.rs` is `layer`).
fn unit(module: &str) -> String {
    module.split("::").take(2).collect::<Vec<_>>().join("::")
}

/// Module unit (`model::robot`) → the units its code refers to by `crate::`.
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let mut out: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (name, path) in files() {
        let text = std::fs::read_to_string(&path).unwrap();
        let own = unit(&name);
        let deps = out.entry(own.clone()).or_default();
        for line in text.lines() {
            let code = line.split("//").next().unwrap(); // doc links are not dependencies
            for (i, _) in code.match_indices("crate::") {
                let path: String = code[i + 7..]
                    .chars()
                    .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_' || *c == ':')
                    .collect();
                let segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).take(2).collect();
                let dep = segments.join("::");
                if !dep.is_empty() && dep != own {
                    deps.insert(dep);
                }
            }
        }
        if own != name {
            // A file below a unit (`model::presets::m16ib`) belongs to it.
            deps.remove(&own);
        }
    }
    out
}

#[test]
fn every_layer_is_a_folder_with_a_module_doc() {
    for layer in layers() {
        let m = src().join(&layer).join("mod.rs");
        let text = std::fs::read_to_string(&m).unwrap_or_else(|_| panic!("layer {layer}: no {}", m.display()));
        let doc = text.lines().take_while(|l| l.starts_with("//!")).count();
        assert!(doc >= 2, "{}: a module doc of a few lines, not {doc}", m.display());
    }
    let top: BTreeSet<String> =
        std::fs::read_dir(src()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    let want: BTreeSet<String> = layers().into_iter().chain(["lib.rs".to_string()]).collect();
    assert_eq!(top, want, "crates/m16ib-core/src holds the layers' folders and lib.rs only");
}

#[test]
fn every_import_points_down_the_layers_without_a_cycle() {
    let layers = layers();
    let layer_of = |u: &str| {
        let l = u.split("::").next().unwrap();
        layers.iter().position(|x| x == l).unwrap_or_else(|| panic!("{u} is in no layer"))
    };
    let g = imports();
    assert!(g.len() > 40, "found only {} modules", g.len());
    for (m, deps) in &g {
        for d in deps {
            assert!(g.contains_key(d) || layers.contains(d), "{m} refers to crate::{d}, which is no module");
            assert!(
                layer_of(d) <= layer_of(m),
                "{m} imports crate::{d}, of the layer {} above its own ({})",
                layers[layer_of(d)],
                layers[layer_of(m)]
            );
        }
    }
    // Kahn's algorithm on the units; a layer's mod.rs (its methods on Robot) may use
    // its own modules, which do not use it back.
    let mut left = g.clone();
    while !left.is_empty() {
        let ready: Vec<String> =
            left.iter().filter(|(_, d)| d.iter().all(|x| !left.contains_key(x))).map(|(m, _)| m.clone()).collect();
        assert!(!ready.is_empty(), "import cycle among {:?}", left.keys().collect::<Vec<_>>());
        for m in ready {
            left.remove(&m);
        }
    }
    assert!(g["math::consts"].is_empty(), "math::consts uses {:?}", g["math::consts"]);
}

#[test]
fn the_crate_doc_lists_every_module_under_its_layer() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let mut listed = BTreeSet::new();
    let mut layer = String::new();
    for row in lib.lines().filter_map(|l| l.strip_prefix("//! | ")) {
        let cells: Vec<&str> = row.split(" | ").map(str::trim).collect();
        if cells.len() < 3 || cells[0] == "layer" || cells[0].starts_with("---") {
            continue;
        }
        let name = |cell: &str| cell.trim_start_matches("[`").split('`').find(|s| !s.is_empty()).unwrap().to_string();
        if !cells[0].is_empty() {
            layer = name(cells[0]);
        }
        listed.insert(format!("{layer}::{}", name(cells[1])));
    }
    let units: BTreeSet<String> = files().keys().map(|m| unit(m)).filter(|u| u.contains("::")).collect();
    assert_eq!(listed, units, "the table in lib.rs against the folders");
}

#[test]
fn the_model_depends_only_on_the_layers_beneath_it() {
    let g = imports();
    let model: BTreeSet<&str> = [
        "math::consts",
        "math::error",
        "math::pose",
        "math::trig",
        "model::bodies",
        "model::chain",
        "model::dh",
        "model::inertia",
        "model::opw",
        "model::spatial",
        "model::structure",
    ]
    .into();
    for (m, bottom) in [
        ("model::robot", &model),
        ("model::bodies", &model),
        ("model::inertia", &["math::consts", "math::error"].into()),
        ("math::pose", &["math::error"].into()),
    ] {
        for d in &g[m] {
            assert!(bottom.contains(d.as_str()), "{m} imports crate::{d}, above it");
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
