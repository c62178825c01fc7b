//! The `m16ib` binary under faults: killed at random points of its writes, a
//! file-size limit, something else where an output goes, a file stem as long
//! as its outputs allow (251 characters). After each, the output folder holds
//! exactly the earlier set of outputs or exactly the new one (temporaries
//! aside, which the next run removes), and a failure is a message and an exit
//! code, never a signal.
//!
//! `M16IB_SOAK=N` kills N runs instead of a few (`M16IB_SOAK=1`: 400).

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::{m16ib, ok, s};

/// The files under `dir` (relative path → bytes) and m16ib's temporaries there.
fn snapshot(dir: &Path) -> (BTreeMap<String, Vec<u8>>, Vec<String>) {
    let (mut files, mut temps) = (BTreeMap::new(), Vec::new());
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                todo.push(p);
            } else if p.file_name().unwrap().to_string_lossy().starts_with(".m16ib-") {
                temps.push(rel);
            } else {
                files.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    (files, temps)
}

fn copy_set(set: &BTreeMap<String, Vec<u8>>, dir: &Path) {
    for (rel, bytes) in set {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
}

/// The outputs before and after a run, and the run.
struct Sets<'a> {
    old: BTreeMap<String, Vec<u8>>,
    new: BTreeMap<String, Vec<u8>>,
    next_run: Vec<&'a str>,
}

/// Checks the folder `dir` of a killed run: every file whole (the old or the new
/// version), none missing; then the cleanup of the next run (`next_run`: the run
/// itself, or else `m16ib clean`) leaves exactly the old set
/// or exactly the new one and no temporaries. Returns what the kill left:
/// `old`, `new` or `mixed`, and `temporaries` when there were some.
fn check_killed(dir: &Path, sets: &Sets, label: &str, next_run: bool) -> String {
    let (old, new) = (&sets.old, &sets.new);
    let (files, temps) = snapshot(dir);
    for (rel, bytes) in &files {
        assert!(old.get(rel) == Some(bytes) || new.get(rel) == Some(bytes), "{label}: {rel} is neither old nor new");
    }
    for rel in old.keys() {
        assert!(files.contains_key(rel), "{label}: {rel} is missing");
    }
    let state = if &files == old {
        "old"
    } else if &files == new {
        "new"
    } else {
        "mixed"
    };
    if next_run {
        ok(&m16ib(&sets.next_run));
        let (files, temps) = snapshot(dir);
        assert!(temps.is_empty(), "{label}: the next run left {temps:?}");
        assert!(&files == new, "{label}: the next run did not write the new set");
    } else {
        // `m16ib clean` names what it rolls back and removes: every journal, and every
        // leftover when there was no journal to roll back (a journal's own temporaries
        // and backups go with its roll-back).
        let o = m16ib(&["clean", s(dir)]);
        ok(&o);
        let said = String::from_utf8_lossy(&o.stdout);
        let journals: Vec<_> = temps.iter().filter(|t| t.ends_with(".jnl")).collect();
        for t in if journals.is_empty() { temps.iter().collect() } else { journals } {
            assert!(
                said.contains(&format!("{}", dir.join(t).display())),
                "{label}: `m16ib clean` did not name {t}: {said}"
            );
        }
        assert_eq!(said.contains("nothing left behind"), temps.is_empty(), "{label}: {said}");
        let (files, temps) = snapshot(dir);
        assert!(temps.is_empty(), "{label}: left {temps:?}");
        assert!(&files == old || &files == new, "{label}: neither the old set nor the new one after the cleanup");
    }
    format!("{state}{}", if temps.is_empty() { "" } else { ", temporaries" })
}

/// A small pseudo-random generator (xorshift), seeded from the clock.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n.max(1)
    }
}

/// When a run is killed.
#[derive(Clone, Copy, Debug)]
enum KillAt {
    /// A random time within a whole run's duration.
    Random,
    /// As soon as a temporary appears.
    FirstTemporary,
    /// Shortly after the commit's journal appears, the delay narrowed down run by run
    /// (bisection between a delay that left the old set and one that left the new) onto
    /// the renames.
    Journal,
}

#[test]
fn a_run_killed_anywhere_leaves_the_old_set_or_the_new_one() {
    let runs: usize = match std::env::var("M16IB_SOAK").ok().and_then(|v| v.parse().ok()) {
        Some(1) => 400,
        Some(n) => n,
        None => 12,
    };
    let seed = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos() as u64;
    eprintln!("seed {seed:#x}");
    let mut rng = Rng(seed | 1);
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    for (variant, visuals) in [("plots", &[][..]), ("no-plots", &["--no-plots"][..])] {
        // The earlier set and the new one, each from a whole run.
        let (old_dir, new_dir) = (scratch_path!(&format!("old-{variant}")), scratch_path!(&format!("new-{variant}")));
        let mut old_args = vec!["lift", "--height", "0.1", "--out", s(&old_dir)];
        old_args.extend(visuals);
        ok(&m16ib(&old_args));
        let dir = scratch_path!(&format!("killed-{variant}"));
        let mut new_args = vec!["lift", "--out", s(&dir)];
        new_args.extend(visuals);
        let mut reference_args = vec!["lift", "--out", s(&new_dir)];
        reference_args.extend(visuals);
        let started = Instant::now();
        ok(&m16ib(&reference_args));
        let whole_run = started.elapsed();
        let sets = Sets { old: snapshot(&old_dir).0, new: snapshot(&new_dir).0, next_run: new_args.clone() };
        assert_ne!(sets.old, sets.new);

        // The delays after the journal that left the old set (lo) and the new one (hi), µs.
        let (mut lo, mut hi) = (0u64, 3000u64);
        for i in 0..runs.div_ceil(2) {
            let _ = std::fs::remove_dir_all(&dir);
            copy_set(&sets.old, &dir);
            let at = [KillAt::Random, KillAt::FirstTemporary, KillAt::Journal][i % 3];
            let mut child = Command::new(env!("CARGO_BIN_EXE_m16ib"))
                .args(&new_args)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap();
            let t0 = Instant::now();
            let delay = Duration::from_micros(rng.below(whole_run.as_micros() as u64 * 11 / 10));
            let after_journal = lo + rng.below(hi.saturating_sub(lo) + 1);
            let mut journal_seen: Option<Instant> = None;
            loop {
                let due = match at {
                    KillAt::Random => t0.elapsed() >= delay,
                    KillAt::FirstTemporary | KillAt::Journal => {
                        let ext = if matches!(at, KillAt::Journal) { ".jnl" } else { ".tmp" };
                        let seen = |d: &Path| {
                            std::fs::read_dir(d).into_iter().flatten().flatten().any(|e| {
                                let n = e.file_name().to_string_lossy().into_owned();
                                // Any temporary (`.lift.csv.PID.tmp` too, as they were named before).
                                n.starts_with('.') && n.ends_with(ext)
                            })
                        };
                        let now = seen(&dir) || seen(&dir.join("plots"));
                        if matches!(at, KillAt::Journal) {
                            if now && journal_seen.is_none() {
                                journal_seen = Some(Instant::now());
                            }
                            journal_seen.is_some_and(|t| t.elapsed() >= Duration::from_micros(after_journal))
                        } else {
                            now
                        }
                    }
                };
                if due || child.try_wait().unwrap().is_some() {
                    break;
                }
                std::thread::yield_now();
            }
            let _ = child.kill(); // SIGKILL
            child.wait().unwrap();

            let state = check_killed(&dir, &sets, &format!("{variant} run {i} ({at:?})"), i % 2 == 1);
            if matches!(at, KillAt::Journal) {
                match state.split(',').next().unwrap() {
                    "old" => lo = after_journal,
                    "new" => hi = after_journal,
                    _ => {}
                }
            }
            *outcomes.entry(format!("{variant} {at:?}: {state}")).or_default() += 1;
        }
    }
    eprintln!("{outcomes:#?}");
}

#[cfg(target_os = "linux")]
#[test]
fn a_run_killed_at_each_step_of_its_commit_leaves_the_old_set_or_the_new_one() {
    // strace kills the run as it enters its k-th call of one system call of the commit
    // (k = 1, 2, … until a run completes): every link, rename, unlink and fsync.
    let traced = Command::new("strace").args(["-f", "-qq", "-o", "/dev/null", "true"]).status();
    if !traced.is_ok_and(|s| s.success()) {
        eprintln!("skipping: no strace (or no ptrace here) to kill the run at a given system call with");
        return;
    }
    let soak = std::env::var_os("M16IB_SOAK").is_some();
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    let variants: &[(&str, &[&str])] =
        if soak { &[("plots", &[]), ("no-plots", &["--no-plots"])] } else { &[("no-plots", &["--no-plots"])] };
    for (variant, visuals) in variants {
        let (old_dir, new_dir) =
            (scratch_path!(&format!("strace-old-{variant}")), scratch_path!(&format!("strace-new-{variant}")));
        ok(&m16ib(&[&["lift", "--height", "0.1", "--out", s(&old_dir)], *visuals].concat()));
        ok(&m16ib(&[&["lift", "--out", s(&new_dir)], *visuals].concat()));
        let dir = scratch_path!(&format!("strace-{variant}"));
        let next_run = [&["lift", "--out", s(&dir)], *visuals].concat();
        let sets = Sets { old: snapshot(&old_dir).0, new: snapshot(&new_dir).0, next_run: next_run.clone() };
        for call in ["linkat", "rename", "unlink", "fsync"] {
            for k in 1.. {
                let _ = std::fs::remove_dir_all(&dir);
                copy_set(&sets.old, &dir);
                let inject = format!("inject={call}:signal=SIGKILL:when={k}");
                let o = Command::new("strace")
                    .args(["-f", "-qq", "-o", "/dev/null", "-e", &format!("trace={call}"), "-e", &inject])
                    .arg(env!("CARGO_BIN_EXE_m16ib"))
                    .args(&next_run)
                    .output()
                    .unwrap();
                let finished = snapshot(&dir).1.is_empty() && snapshot(&dir).0 == sets.new;
                if o.status.success() && finished {
                    break; // fewer than k such calls
                }
                let label = format!("{variant}, killed at {call} #{k}");
                let state = check_killed(&dir, &sets, &label, k % 2 == 0);
                *outcomes.entry(format!("{variant} {call}: {state}")).or_default() += 1;
                assert!(k < 50, "{label}: the run never completes");
            }
        }
    }
    eprintln!("{outcomes:#?}");
    assert!(outcomes.keys().any(|k| k.contains("mixed")), "no kill landed between two renames");
}

#[cfg(unix)]
#[test]
fn a_file_size_limit_is_a_clean_error_with_the_old_set_kept() {
    let dir = scratch_path!("ulimit");
    ok(&m16ib(&["lift", "--height", "0.1", "--out", s(&dir)]));
    let (old, _) = snapshot(&dir);
    let fresh = scratch_path!("ulimit-fresh");
    for out in [&dir, &fresh] {
        // 256 blocks (128 KiB in sh's 512-byte blocks, 256 KiB in bash's): the .trj and the
        // .csv fit, the .mcap (about 300 KiB) does not.
        let o = Command::new("sh")
            .args(["-c", "ulimit -f 256 && exec \"$0\" \"$@\"", env!("CARGO_BIN_EXE_m16ib"), "lift", "--out", s(out)])
            .output();
        let Ok(o) = o else {
            eprintln!("skipping: no sh to set a file-size limit with");
            return;
        };
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{:?} (a signal is SIGXFSZ): {stderr}", o.status);
        assert!(stderr.contains("lift.mcap") && stderr.contains("File too large"), "{stderr}");
    }
    let (files, temps) = snapshot(&dir);
    assert!(temps.is_empty(), "{temps:?}");
    assert!(files == old, "the earlier outputs changed");
    assert!(!fresh.exists(), "the output folder the failed run created is still there");
}

#[test]
fn something_else_in_an_outputs_place_is_refused_before_anything_changes() {
    let dir = scratch_path!("in-the-way");
    ok(&m16ib(&["lift", "--height", "0.1", "--no-mcap", "--out", s(&dir)]));
    let (old, _) = snapshot(&dir);
    // An earlier run left a folder where lift.mcap goes.
    std::fs::create_dir(dir.join("lift.mcap")).unwrap();
    let o = m16ib(&["lift", "--out", s(&dir)]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("lift.mcap") && stderr.contains("folder"), "{stderr}");
    let (files, temps) = snapshot(&dir);
    assert!(files == old && temps.is_empty(), "the earlier outputs changed: {:?} {temps:?}", files.keys());
    #[cfg(unix)]
    {
        std::fs::remove_dir(dir.join("lift.mcap")).unwrap();
        let outside = dir.with_extension("outside");
        std::fs::write(&outside, "precious").unwrap();
        std::fs::remove_file(dir.join("lift.csv")).unwrap();
        std::os::unix::fs::symlink(&outside, dir.join("lift.csv")).unwrap();
        let o = m16ib(&["lift", "--out", s(&dir)]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains("lift.csv") && stderr.contains("symbolic link"), "{stderr}");
        assert_eq!(std::fs::read_to_string(&outside).unwrap(), "precious");
        assert_eq!(std::fs::read(dir.join("lift.trj")).unwrap(), old["lift.trj"]);
    }
}

#[test]
fn the_longest_stems_leave_no_temporaries_and_no_name_too_long() {
    // A stem of 191 bytes (the most that is kept whole: every derived name then fits 255
    // bytes) names its outputs as it is; one of 251 (the longest an input `STEM.trj` can
    // have) is shortened. Either way every output is written, under its final name, and no
    // temporary is left.
    let input = scratch_path!("long-stem-input");
    ok(&m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(&input)]));
    let out = scratch_path!("long-stem");
    for (len, kept) in [(191, true), (251, false)] {
        let stem = "s".repeat(len);
        let trj = input.join(format!("{stem}.trj"));
        std::fs::copy(input.join("lift.trj"), &trj).unwrap();
        let o = m16ib(&["dynamics", "--trj", s(&trj), "--no-mcap", "--no-plots", "--out", s(&out)]);
        ok(&o);
        let (files, temps) = snapshot(&out);
        assert!(temps.is_empty(), "{temps:?}");
        assert_eq!(files.contains_key(&format!("{stem}.summary.json")), kept, "{:?}", files.keys());
        assert_eq!(String::from_utf8_lossy(&o.stderr).contains("its stem is 251 bytes"), !kept);
    }
    let (files, _) = snapshot(&out);
    assert_eq!(files.len(), 4, "{:?}", files.keys());
    assert!(files.keys().all(|n| n.len() <= 255 && n.starts_with(&"s".repeat(182))), "{:?}", files.keys());
}

#[test]
fn clean_removes_only_what_dead_runs_left_and_names_it() {
    let dir = scratch_path!("clean");
    ok(&m16ib(&["lift", "--no-mcap", "--out", s(&dir)]));
    let before = snapshot(&dir).0;
    // A process that is gone, and this one (alive): only the first one's leftovers go.
    let mut child = Command::new("true").spawn().unwrap();
    child.wait().unwrap();
    let dead = child.id();
    let live = std::process::id();
    let left = [
        dir.join(format!(".m16ib-{dead}-0123456789abcdef.tmp")),
        dir.join("plots").join(format!(".m16ib-{dead}-fedcba9876543210.bak")),
    ];
    let kept = [
        dir.join(format!(".m16ib-{live}-0123456789abcdef.tmp")),
        dir.join(".m16ib-notes"),
        dir.join(format!(".m16ib-{dead}-short.tmp")),
    ];
    for p in left.iter().chain(&kept) {
        std::fs::write(p, "x").unwrap();
    }
    let o = m16ib(&["clean", s(&dir)]);
    ok(&o);
    let said = String::from_utf8_lossy(&o.stdout);
    for p in &left {
        assert!(said.contains(&format!("removed {}", p.display())), "{said}");
        assert!(!p.exists(), "{}", p.display());
    }
    assert!(kept.iter().all(|p| p.exists()), "{said}");
    assert_eq!(said.lines().count(), left.len(), "{said}");
    // The outputs themselves are untouched, and a second clean finds nothing.
    for p in &kept {
        std::fs::remove_file(p).unwrap();
    }
    assert_eq!(snapshot(&dir).0, before);
    let o = m16ib(&["clean", s(&dir)]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("nothing left behind"));
    // A run cleans the folders it writes into and says so.
    let stale = dir.join(format!(".m16ib-{dead}-00000000000000ff.tmp"));
    std::fs::write(&stale, "x").unwrap();
    let o = m16ib(&["lift", "--no-mcap", "--no-plots", "--out", s(&dir)]);
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("note: removed {}, left by a killed run", stale.display())), "{err}");
    assert!(!stale.exists());
    // Not a folder, or absent: refused by name.
    let o = m16ib(&["clean", s(&dir.join("lift.csv"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not a folder"));
    let o = m16ib(&["clean", s(&dir.join("absent"))]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("absent"));
}

/// The hex of a path's bytes, as a journal records it.
fn hex_path(p: &str) -> String {
    p.bytes().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn a_journal_that_m16ib_did_not_write_is_never_acted_on() {
    let dir = scratch_path!("foreign-journal");
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("plots")).unwrap();
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    std::fs::write(dir.join("keep.txt"), "mine").unwrap();
    let mut child = Command::new("true").spawn().unwrap();
    child.wait().unwrap();
    let dead = child.id();
    let tmp = format!(".m16ib-{dead}-0123456789abcdef.tmp");
    // Targets outside the folder (absolute, `..`), and a temporary m16ib does not name so.
    for (k, (target, temporary)) in [
        (victim.to_str().unwrap().to_string(), tmp.clone()),
        ("../victim.txt".to_string(), format!("../{tmp}")),
        ("lift.csv".to_string(), "not-ours.tmp".to_string()),
    ]
    .into_iter()
    .enumerate()
    {
        let journal = out.join(format!(".m16ib-{dead}-00000000000000{k:02x}.jnl"));
        std::fs::write(&journal, format!("m16ib-journal 1\n{} {} -\n", hex_path(&target), hex_path(&temporary)))
            .unwrap();
        let o = m16ib(&["clean", s(&out)]);
        assert_eq!(o.status.code(), Some(1), "{target}: {}", String::from_utf8_lossy(&o.stdout));
        assert!(String::from_utf8_lossy(&o.stderr).contains("not m16ib's"), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(journal.exists(), "{target}: the journal is kept for the user to look at");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        std::fs::remove_file(&journal).unwrap();
    }
    // `m16ib clean DIR` leaves DIR's parent alone: a journal there is not DIR's.
    let parents = dir.join(format!(".m16ib-{dead}-00000000000000ff.jnl"));
    std::fs::write(&parents, format!("m16ib-journal 1\n{} {} -\n", hex_path("keep.txt"), hex_path(&tmp))).unwrap();
    ok(&m16ib(&["clean", s(&out)]));
    assert!(parents.exists() && dir.join("keep.txt").exists());
    std::fs::remove_file(&parents).unwrap();
    // Names m16ib never makes stay, whoever's pid they carry.
    let odd = [
        format!(".m16ib-{dead}-zzzzzzzzzzzzzzzz.tmp"),
        format!(".m16ib-{dead}-0123456789ABCDEF.tmp"),
        format!(".m16ib-+{dead}-0123456789abcdef.tmp"),
        format!(".m16ib-0{dead}-0123456789abcdef.tmp"),
    ];
    for n in &odd {
        std::fs::write(out.join(n), "x").unwrap();
        std::fs::write(out.join("plots").join(n), "x").unwrap();
    }
    let o = m16ib(&["clean", s(&out)]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("nothing left behind"));
    assert!(odd.iter().all(|n| out.join(n).exists() && out.join("plots").join(n).exists()));
}
