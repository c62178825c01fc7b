//! All-or-nothing output sets (`m16ib_core::io::output`) against hostile folders:
//! something else in a target's place, links at the names temporaries used to
//! have, special files, permissions, a failure while streaming, very long
//! names, and the leftovers of runs that were killed.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use m16ib_core::io::output::{clean_stale, write_atomic, Staged};
use m16ib_core::Error;

/// A fresh scratch folder under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("staged").join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// The sorted names in a folder.
fn names(dir: &Path) -> Vec<String> {
    let mut n: Vec<String> =
        fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    n.sort();
    n
}

fn read(p: &Path) -> String {
    fs::read_to_string(p).unwrap()
}

/// The id of a process that has exited (and been reaped).
fn dead_pid() -> u32 {
    let mut child = std::process::Command::new(std::env::current_exe().unwrap())
        .arg("--list")
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

#[test]
fn a_folder_in_a_targets_place_leaves_the_old_set_intact() {
    let dir = scratch("folder-in-the-way");
    fs::write(dir.join("a.trj"), "old a").unwrap();
    fs::write(dir.join("b.csv"), "old b").unwrap();
    fs::create_dir(dir.join("c.mcap")).unwrap();
    let mut s = Staged::new();
    s.add(dir.join("a.trj"), b"new a").unwrap();
    s.add(dir.join("b.csv"), b"new b").unwrap();
    match s.add(dir.join("c.mcap"), b"new c") {
        Err(Error::NotRegularFile { path, kind }) => {
            assert_eq!((path, kind), (dir.join("c.mcap"), "folder"));
        }
        other => panic!("accepted: {other:?}"),
    }
    drop(s);
    assert_eq!((read(&dir.join("a.trj")), read(&dir.join("b.csv"))), ("old a".into(), "old b".into()));
    assert_eq!(names(&dir), ["a.trj", "b.csv", "c.mcap"]);

    // The same when the folder appears between staging and the commit.
    fs::remove_dir(dir.join("c.mcap")).unwrap();
    let mut s = Staged::new();
    for (n, text) in [("a.trj", "new a"), ("b.csv", "new b"), ("c.mcap", "new c")] {
        s.add(dir.join(n), text.as_bytes()).unwrap();
    }
    fs::create_dir(dir.join("c.mcap")).unwrap();
    fs::write(dir.join("c.mcap/inside"), "x").unwrap();
    let e = s.commit().unwrap_err();
    assert!(e.to_string().contains("c.mcap") && e.to_string().contains("folder"), "{e}");
    assert_eq!((read(&dir.join("a.trj")), read(&dir.join("b.csv"))), ("old a".into(), "old b".into()));
    assert_eq!(names(&dir), ["a.trj", "b.csv", "c.mcap"]);
}

#[test]
fn a_committed_set_replaces_every_file_and_leaves_nothing_else() {
    let dir = scratch("commit");
    fs::create_dir(dir.join("plots")).unwrap();
    fs::write(dir.join("a.trj"), "old a").unwrap();
    let mut s = Staged::new();
    s.add(dir.join("a.trj"), b"new a").unwrap();
    s.add(dir.join("b.csv"), b"new b").unwrap();
    s.add(dir.join("plots/c.png"), b"new c").unwrap();
    let written = s.commit().unwrap();
    assert_eq!(written, [dir.join("a.trj"), dir.join("b.csv"), dir.join("plots/c.png")]);
    assert_eq!(names(&dir), ["a.trj", "b.csv", "plots"]);
    assert_eq!(names(&dir.join("plots")), ["c.png"]);
    assert_eq!(read(&dir.join("a.trj")), "new a");
}

#[cfg(unix)]
#[test]
fn a_link_at_the_old_predictable_temporary_name_is_not_followed() {
    // Before, `a.txt` was written through `.a.txt.PID.tmp`: a link planted there
    // made m16ib overwrite the file it points to.
    let dir = scratch("symlink-temp");
    let outside = scratch("symlink-temp-outside").join("precious");
    fs::write(&outside, "precious").unwrap();
    let trap = dir.join(format!(".a.txt.{}.tmp", std::process::id()));
    std::os::unix::fs::symlink(&outside, &trap).unwrap();
    write_atomic(dir.join("a.txt"), b"new").unwrap();
    assert_eq!(read(&outside), "precious");
    assert_eq!(read(&dir.join("a.txt")), "new");
    assert!(fs::symlink_metadata(&trap).unwrap().file_type().is_symlink());
}

#[cfg(unix)]
#[test]
fn special_files_and_links_are_refused_by_name_and_left_alone() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("special");
    let outside = dir.join("outside.txt");
    fs::write(&outside, "precious").unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("link.csv")).unwrap();
    let _socket = std::os::unix::net::UnixListener::bind(dir.join("socket.csv")).unwrap();
    let mut cases = vec![("link.csv", "symbolic link"), ("socket.csv", "socket")];
    match std::process::Command::new("mkfifo").arg(dir.join("fifo.csv")).status() {
        Ok(s) if s.success() => cases.push(("fifo.csv", "FIFO (named pipe)")),
        _ => eprintln!("skipping the FIFO case: no mkfifo command"),
    }
    for (name, kind) in cases {
        let target = dir.join(name);
        match write_atomic(&target, b"new") {
            Err(e @ Error::NotRegularFile { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains(&target.display().to_string()) && msg.contains(kind), "{msg}");
            }
            other => panic!("{name} accepted: {other:?}"),
        }
    }
    assert_eq!(read(&outside), "precious");
    let t = |n: &str| fs::symlink_metadata(dir.join(n)).unwrap().file_type();
    assert!(t("link.csv").is_symlink() && t("socket.csv").is_socket());
    if dir.join("fifo.csv").exists() {
        assert!(t("fifo.csv").is_fifo());
    }
    // Devices are named too (read-only check: nothing is written near /dev).
    let null = fs::symlink_metadata("/dev/null").unwrap();
    assert_eq!(m16ib_core::io::output::file_kind(&null.file_type()), "character device");
    assert!(names(&dir).iter().all(|n| !n.starts_with(".m16ib-")), "{:?}", names(&dir));
}

#[cfg(unix)]
#[test]
fn a_replaced_file_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("permissions");
    for mode in [0o600, 0o640, 0o755, 0o666] {
        let target = dir.join(format!("f{mode:o}"));
        fs::write(&target, "old").unwrap();
        fs::set_permissions(&target, fs::Permissions::from_mode(mode)).unwrap();
        write_atomic(&target, b"new").unwrap();
        assert_eq!(fs::metadata(&target).unwrap().permissions().mode() & 0o7777, mode, "{mode:o}");
        assert_eq!(read(&target), "new");
    }
}

#[test]
fn a_failure_while_streaming_removes_the_temporary_and_keeps_the_old_file() {
    let dir = scratch("stream-failure");
    fs::write(dir.join("log.mcap"), "old").unwrap();
    let mut s = Staged::new();
    s.add(dir.join("a.csv"), b"new a").unwrap();
    let full = |w: &mut m16ib_core::io::output::Sink| {
        w.write_all(&[0; 10_000]).unwrap();
        // What a writer returns on a full disk.
        Err(Error::Io { action: "write", path: "log.mcap".into(), source: std::io::Error::from_raw_os_error(28) })
    };
    let e = s.add_with(dir.join("log.mcap"), full).unwrap_err();
    assert!(e.to_string().contains("No space left") || e.to_string().contains("28"), "{e}");
    // The failed file is out of the batch even if the caller commits anyway.
    assert_eq!(s.commit().unwrap(), [dir.join("a.csv")]);
    assert_eq!(names(&dir), ["a.csv", "log.mcap"]);
    assert_eq!(read(&dir.join("log.mcap")), "old");
}

#[test]
fn a_name_as_long_as_the_file_system_allows_is_written() {
    // Before, the temporary `.NAME.PID.tmp` was longer than NAME and failed at 251 characters.
    let dir = scratch("long-name");
    let long = dir.join(format!("{}.csv", "x".repeat(251)));
    write_atomic(&long, b"new").unwrap();
    assert_eq!(read(&long), "new");
    assert_eq!(names(&dir).len(), 1);
}

#[test]
fn the_leftovers_of_dead_runs_are_removed_and_nothing_else() {
    let dir = scratch("stale");
    let (dead, me) = (dead_pid(), std::process::id());
    let keep = [
        format!(".m16ib-{me}-0123456789abcdef.tmp"), // a live run's (this process)
        format!(".notes.{dead}.tmp"),                // not m16ib's: there is no `notes`
        format!(".m16ib-{dead}-short.tmp"),          // not a name m16ib makes
        "a.txt".to_string(),
    ];
    let gone = [
        format!(".m16ib-{dead}-0123456789abcdef.tmp"),
        format!(".m16ib-{dead}-fedcba9876543210.bak"),
        format!(".a.txt.{dead}.tmp"), // the older names
    ];
    for n in keep.iter().chain(&gone) {
        fs::write(dir.join(n), "x").unwrap();
    }
    write_atomic(dir.join("b.txt"), b"b").unwrap();
    let mut want: Vec<String> = keep.to_vec();
    want.push("b.txt".into());
    want.sort();
    assert_eq!(names(&dir), want);
}

/// Hex of a path's bytes, as the journal holds them.
fn hex(p: &str) -> String {
    p.bytes().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn a_commit_cut_short_is_rolled_back_by_the_next_run() {
    // What a run killed halfway through its renames leaves: `a` renamed (its backup kept),
    // `b` not yet (its temporary and its backup, a hard link, still there), `plots/c` new
    // (it had no earlier file) renamed, and the journal (module doc of m16ib_core::io::output).
    let dir = scratch("journal");
    let dead = dead_pid();
    let n = |i: u8, kind: &str| format!(".m16ib-{dead}-{:016x}.{kind}", i);
    fs::create_dir(dir.join("plots")).unwrap();
    fs::write(dir.join("a.trj"), "new a").unwrap();
    fs::write(dir.join(n(1, "bak")), "old a").unwrap();
    fs::write(dir.join("b.csv"), "old b").unwrap();
    fs::hard_link(dir.join("b.csv"), dir.join(n(2, "bak"))).unwrap();
    fs::write(dir.join(n(2, "tmp")), "new b").unwrap();
    fs::write(dir.join("plots/c.png"), "new c").unwrap();
    let journal = format!(
        "m16ib-journal 1\n{} {} {}\n{} {} {}\n{} {} -\n",
        hex("a.trj"),
        hex(&n(1, "tmp")),
        hex(&n(1, "bak")),
        hex("b.csv"),
        hex(&n(2, "tmp")),
        hex(&n(2, "bak")),
        hex("plots/c.png"),
        hex(&format!("plots/{}", n(3, "tmp"))),
    );
    fs::write(dir.join(n(9, "jnl")), journal).unwrap();
    // The next run writing into the subfolder finds the journal in its parent.
    clean_stale(&dir.join("plots")).unwrap();
    assert_eq!(names(&dir), ["a.trj", "b.csv", "plots"]);
    assert!(names(&dir.join("plots")).is_empty());
    assert_eq!((read(&dir.join("a.trj")), read(&dir.join("b.csv"))), ("old a".into(), "old b".into()));
    // A journal of this process's id but another start time is a dead run's (the id was reused).
    fs::write(dir.join("b.csv"), "new b").unwrap();
    let me = std::process::id();
    let (tmp, bak) = (format!(".m16ib-{me}-{:016x}.tmp", 4), format!(".m16ib-{me}-{:016x}.bak", 5));
    let journal = format!("m16ib-journal 1 started=1\n{} {} {}\n", hex("b.csv"), hex(&tmp), hex(&bak));
    fs::write(dir.join(&bak), "old b").unwrap();
    fs::write(dir.join(format!(".m16ib-{me}-{:016x}.jnl", 6)), journal).unwrap();
    clean_stale(&dir).unwrap();
    assert_eq!(read(&dir.join("b.csv")), "old b");
    assert_eq!(names(&dir), ["a.trj", "b.csv", "plots"]);
    // A journal that is not one is reported, not guessed at.
    fs::write(dir.join(n(8, "jnl")), "something else").unwrap();
    assert!(matches!(clean_stale(&dir), Err(Error::Io { action: "roll back", .. })));
}
