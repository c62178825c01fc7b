//! All-or-nothing file output, for a whole set of files at once.
//!
//! A [`Staged`] batch writes every file under a temporary name beside its
//! target and, on [`Staged::commit`], renames them all into place. A failure
//! at any point (an error, a full disk, a file-size limit, a kill) leaves the
//! previous outputs exactly as they were:
//!
//! 1. **Temporaries** are named `.m16ib-PID-RANDOM.tmp` (at most 38 bytes, so
//!    any target name the file system allows also works; RANDOM is 64 bits from
//!    a secret-keyed hash), created exclusively (`O_CREAT | O_EXCL`: an
//!    existing name, a symbolic link included, is never opened or followed), with
//!    the permissions of the file they replace. Each is written, flushed and
//!    `fsync`ed; a batch dropped before its commit removes them.
//! 2. **Targets** are checked before anything is written and again before the
//!    first rename: each must be absent or a regular file. A folder, symbolic
//!    link, FIFO, device or socket in a target's place is refused by name
//!    ([`Error::NotRegularFile`]), so no rename can fail on it halfway.
//! 3. **Commit**: a journal `.m16ib-PID-RANDOM.jnl` in the first target's folder
//!    lists every (target, temporary, backup); it is written and `fsync`ed with
//!    its folder before any target changes. Then each existing target gets a
//!    backup (a hard link `.m16ib-PID-RANDOM.bak`, or the file itself renamed
//!    there where the file system has no hard links), every temporary is
//!    renamed onto its target, and the folders are `fsync`ed. Removing the
//!    journal is the commit point; the backups go after it.
//! 4. **Roll back**: a rename that fails restores every backup onto its target
//!    and removes the targets that did not exist before, then the journal.
//!    A run killed with its journal on disk is rolled back the same way by the
//!    next batch that writes into that folder (or its subfolder), which also
//!    removes the temporaries and backups of runs whose process is gone
//!    ([`clean_stale`]; a process counts as gone when `/proc/PID` is absent on
//!    Linux; elsewhere nothing is removed).
//!
//! The journal's lines are `m16ib-journal 1 started=T` (T the writer's start
//! time, field 22 of `/proc/PID/stat`, so that a later process with the same
//! id is not taken for the writer; ` started=T` is left out where unknown), then
//! one line per file: target, temporary and backup (`-` for none), hex-encoded
//! bytes of paths relative to the journal's folder (absolute when outside it),
//! separated by spaces.
//!
//! Not covered: two live runs writing the same files at once (each set is
//! committed whole, but the two may interleave); the owner of a replaced file
//! (only its permissions are kept).

use std::fs::{self, File, OpenOptions};
use std::hash::{BuildHasher, Hasher};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use crate::math::error::{Error, Result};

/// The start of every temporary, backup and journal name.
const PREFIX: &str = ".m16ib-";
/// The journal's first line.
const JOURNAL_HEADER: &str = "m16ib-journal 1";

/// One file of a batch.
#[derive(Debug)]
struct Entry {
    target: PathBuf,
    tmp: PathBuf,
    /// Where the replaced file is kept during the commit (chosen at commit).
    backup: Option<PathBuf>,
}

/// Files written under temporary names, waiting to be renamed into place.
#[derive(Debug, Default)]
pub struct Staged {
    entries: Vec<Entry>,
    /// Folders already cleaned of dead runs' leftovers.
    swept: Vec<PathBuf>,
    /// What that cleaning found.
    cleaned: Cleaned,
}

/// The file a [`Staged::add_with`] or [`Staged::add_owned`] writer writes
/// into: buffered, seekable, and keeping the first I/O error so that it is
/// reported with the target's name (also when the writer drops the sink).
#[derive(Debug)]
pub struct Sink {
    file: BufWriter<File>,
    /// The first I/O error, shared with the batch that made the sink.
    error: Arc<Mutex<Option<io::Error>>>,
}

impl Sink {
    /// Records `e` (the first error only) and returns a copy for the caller.
    fn fail(&mut self, e: io::Error) -> io::Error {
        let copy = match e.raw_os_error() {
            Some(code) => io::Error::from_raw_os_error(code),
            None => io::Error::new(e.kind(), e.to_string()),
        };
        self.error.lock().unwrap_or_else(PoisonError::into_inner).get_or_insert(e);
        copy
    }

    /// Refuses every operation after a failure (a later one would not be reported).
    fn check(&self) -> io::Result<()> {
        match &*self.error.lock().unwrap_or_else(PoisonError::into_inner) {
            Some(e) => Err(io::Error::new(e.kind(), "an earlier write to this file failed")),
            None => Ok(()),
        }
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.check()?;
        self.file.write(buf).map_err(|e| self.fail(e))
    }

    fn flush(&mut self) -> io::Result<()> {
        self.check()?;
        self.file.flush().map_err(|e| self.fail(e))
    }
}

impl Seek for Sink {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.check()?;
        self.file.seek(pos).map_err(|e| self.fail(e))
    }
}

impl Staged {
    /// An empty batch.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes `bytes` to a temporary file beside `target`.
    pub fn add(&mut self, target: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
        // The sink keeps the I/O error, which `add_with` reports under the target's name.
        self.add_with(target, |w| {
            w.write_all(bytes).map_err(|e| Error::Encode { format: "file", reason: e.to_string() })
        })
    }

    /// Writes a temporary file beside `target` with `write`, which streams into
    /// the [`Sink`]. An I/O error (a full disk, `EFBIG` under a file-size limit)
    /// is reported as [`Error::Io`] on `target`, whatever `write` returns.
    pub fn add_with(&mut self, target: impl AsRef<Path>, write: impl FnOnce(&mut Sink) -> Result<()>) -> Result<()> {
        self.add_owned(target, |mut sink| write(&mut sink).map(|()| sink))
    }

    /// [`Staged::add_with`] for a writer that takes the [`Sink`] by value (one
    /// that must own what it writes into, as a `'static` writer thread does) and
    /// hands it back when done. An I/O error is reported as [`Error::Io`] on
    /// `target` also when `write` fails without handing the sink back.
    pub fn add_owned(&mut self, target: impl AsRef<Path>, write: impl FnOnce(Sink) -> Result<Sink>) -> Result<()> {
        let target = target.as_ref().to_path_buf();
        let io = |source| Error::Io { action: "write", path: target.clone(), source };
        let dir = folder(&target).to_path_buf();
        if !self.swept.contains(&dir) {
            self.cleaned.extend(clean_stale(&dir)?);
            self.swept.push(dir.clone());
        }
        let existing = check_target(&target)?;
        if let Some(i) = self.entries.iter().position(|e| e.target == target) {
            let _ = fs::remove_file(&self.entries.remove(i).tmp);
        }
        let (tmp, file) =
            create_exclusive(std::iter::repeat_with(|| dir.join(name("tmp"))), existing.as_ref()).map_err(io)?;
        self.entries.push(Entry { target: target.clone(), tmp, backup: None });
        let error = Arc::new(Mutex::new(None));
        let sink = Sink { file: BufWriter::with_capacity(1 << 16, file), error: Arc::clone(&error) };
        // The sink (and its file) is closed here, whichever way `write` ended.
        let result = write(sink).and_then(|mut sink| {
            sink.flush().and_then(|()| sink.file.get_ref().sync_all()).map_err(|e| sink.fail(e)).map_err(io)
        });
        let result = match (result, error.lock().unwrap_or_else(PoisonError::into_inner).take()) {
            (_, Some(source)) => Err(io(source)),
            (result, None) => result,
        };
        if result.is_err() {
            // Nothing half-written stays staged, even if the caller commits anyway.
            if let Some(e) = self.entries.pop() {
                let _ = fs::remove_file(e.tmp);
            }
        }
        result
    }

    /// What the batch cleaned from its folders before writing into them (the
    /// leftovers of runs that were killed), for the caller to report.
    pub fn cleaned(&self) -> &Cleaned {
        &self.cleaned
    }

    /// Renames every temporary file onto its target, all or none (see the module doc).
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        for e in &self.entries {
            check_target(&e.target)?;
        }
        let Some(first) = self.entries.first() else { return Ok(Vec::new()) };
        let jdir = folder(&first.target).to_path_buf();
        for e in &mut self.entries {
            if fs::symlink_metadata(&e.target).is_ok() {
                e.backup = Some(folder(&e.target).join(name("bak")));
            }
        }
        let mut dirs: Vec<PathBuf> = Vec::new();
        for e in &self.entries {
            let d = folder(&e.target).to_path_buf();
            if !dirs.contains(&d) {
                dirs.push(d);
            }
        }
        let journal = write_journal(&jdir, &self.entries)?;
        let entries = std::mem::take(&mut self.entries);
        let replace = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { action: "replace", path, source }
        };
        let sync_dirs = || dirs.iter().try_for_each(|d| sync_dir(d).map_err(replace(d)));
        let steps = || -> Result<()> {
            sync_dir(&jdir).map_err(replace(&journal))?;
            for e in &entries {
                if let Some(backup) = &e.backup {
                    // Without hard links (or where they are not allowed) the file itself moves
                    // there, once more checked to be a regular file.
                    if let Err(err) = fs::hard_link(&e.target, backup) {
                        check_target(&e.target)?.ok_or(err).map_err(replace(&e.target))?;
                        fs::rename(&e.target, backup).map_err(replace(&e.target))?;
                    }
                }
            }
            sync_dirs()?;
            for e in &entries {
                fs::rename(&e.tmp, &e.target).map_err(replace(&e.target))?;
            }
            sync_dirs()?;
            // The commit point.
            fs::remove_file(&journal).map_err(replace(&journal))
        };
        if let Err(e) = steps() {
            roll_back(&entries);
            let _ = fs::remove_file(&journal);
            let _ = dirs.iter().try_for_each(|d| sync_dir(d));
            return Err(e);
        }
        let _ = sync_dir(&jdir);
        for b in entries.iter().filter_map(|e| e.backup.as_ref()) {
            let _ = fs::remove_file(b);
        }
        Ok(entries.into_iter().map(|e| e.target).collect())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        for e in &self.entries {
            let _ = fs::remove_file(&e.tmp);
        }
    }
}

/// Writes one file atomically.
pub fn write_atomic(target: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
    let mut s = Staged::new();
    s.add(target, bytes)?;
    s.commit().map(|_| ())
}

/// What [`clean_stale`] did: the journals of commits cut short it rolled back
/// (each restoring the files its commit had replaced), and the temporaries and
/// backups it removed.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct Cleaned {
    /// The journals rolled back and removed.
    pub rolled_back: Vec<PathBuf>,
    /// The temporaries and backups removed.
    pub removed: Vec<PathBuf>,
}

impl Cleaned {
    /// Nothing was left behind.
    pub fn is_empty(&self) -> bool {
        self.rolled_back.is_empty() && self.removed.is_empty()
    }

    /// Adds what another folder's cleaning did.
    pub fn extend(&mut self, other: Cleaned) {
        self.rolled_back.extend(other.rolled_back);
        self.removed.extend(other.removed);
    }
}

/// Cleans `dir` of what runs that are gone left behind: rolls back their
/// commits cut short (journals in `dir` and in its parent folder), then removes
/// their temporaries and backups, and says what it did. [`Staged`] does this for
/// every folder it writes into; a file that does not belong to m16ib is never touched.
pub fn clean_stale(dir: &Path) -> Result<Cleaned> {
    let parent = dir.parent().map(|p| if p.as_os_str().is_empty() { Path::new(".") } else { p });
    clean_folders(parent, dir)
}

/// [`clean_stale`] of `dir` alone: its journals, temporaries and backups, not its parent's
/// (what `m16ib clean DIR` does, DIR and each folder in it in turn). Fails when `dir`
/// cannot be read.
pub fn clean_stale_in(dir: &Path) -> Result<Cleaned> {
    fs::read_dir(dir).map_err(|source| Error::Io { action: "read the folder", path: dir.to_path_buf(), source })?;
    clean_folders(None, dir)
}

/// Rolls back the journals of `parent` (if any) and `dir`, then removes `dir`'s leftovers.
fn clean_folders(parent: Option<&Path>, dir: &Path) -> Result<Cleaned> {
    let mut cleaned = Cleaned::default();
    for d in parent.into_iter().chain([dir]) {
        for (path, kind) in stale(d) {
            if kind == "jnl" {
                recover(d, &path).map_err(|source| Error::Io { action: "roll back", path: path.clone(), source })?;
                cleaned.rolled_back.push(path);
            }
        }
    }
    for (path, kind) in stale(dir) {
        if kind != "jnl" && fs::remove_file(&path).is_ok() {
            cleaned.removed.push(path);
        }
    }
    Ok(cleaned)
}

/// The folder a path's file lives in (`.` for a bare name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A fresh name `.m16ib-PID-RANDOM.kind`.
fn name(kind: &str) -> String {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    // RandomState's keys are random per process (from the OS); the hash of a counter
    // and the clock under them cannot be predicted by another process.
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(COUNTER.fetch_add(1, Ordering::Relaxed));
    if let Ok(d) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
        h.write_u128(d.as_nanos());
    }
    format!("{PREFIX}{}-{:016x}.{kind}", std::process::id(), h.finish())
}

/// Creates the first of `paths` that does not exist yet, exclusively (never
/// opening or following anything already there), with the permissions of
/// `like` (the file it will replace) when given.
fn create_exclusive(
    paths: impl IntoIterator<Item = PathBuf>,
    like: Option<&fs::Metadata>,
) -> io::Result<(PathBuf, File)> {
    for path in paths.into_iter().take(100) {
        let mut o = OpenOptions::new();
        o.write(true).create_new(true);
        #[cfg(unix)]
        if let Some(m) = like {
            use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
            o.mode(m.permissions().mode() & 0o777);
        }
        match o.open(&path) {
            Ok(f) => {
                if let Some(m) = like {
                    // The umask may have narrowed the mode: set it exactly.
                    if let Err(e) = f.set_permissions(m.permissions()) {
                        let _ = fs::remove_file(&path);
                        return Err(e);
                    }
                }
                return Ok((path, f));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::new(io::ErrorKind::AlreadyExists, "no free temporary name"))
}

/// `Some(metadata)` of a regular file at `target`, `None` when nothing is
/// there; anything else in its place is refused.
fn check_target(target: &Path) -> Result<Option<fs::Metadata>> {
    match fs::symlink_metadata(target) {
        Ok(m) if m.file_type().is_file() => Ok(Some(m)),
        Ok(m) => Err(Error::NotRegularFile { path: target.to_path_buf(), kind: file_kind(&m.file_type()) }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(Error::Io { action: "write", path: target.to_path_buf(), source }),
    }
}

/// What a file that is not a regular file is, in words.
pub fn file_kind(t: &fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "character device";
        }
        if t.is_block_device() {
            return "block device";
        }
        if t.is_socket() {
            return "socket";
        }
    }
    if t.is_dir() {
        "folder"
    } else if t.is_symlink() {
        "symbolic link"
    } else if t.is_file() {
        "regular file"
    } else {
        "special file"
    }
}

/// `fsync` of a folder, so that the names in it are durable (a no-op off Unix;
/// file systems that cannot sync a folder are not an error).
pub fn sync_dir(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    match File::open(dir).and_then(|d| d.sync_all()) {
        Err(e) if e.kind() != io::ErrorKind::InvalidInput => return Err(e),
        _ => {}
    }
    let _ = dir;
    Ok(())
}

fn hex(p: &Path) -> String {
    p.as_os_str().as_encoded_bytes().iter().map(|b| format!("{b:02x}")).collect()
}

fn unhex(s: &str) -> Option<PathBuf> {
    let b: Vec<u8> = (0..s.len())
        .step_by(2)
        .map(|i| s.get(i..i + 2).and_then(|h| u8::from_str_radix(h, 16).ok()))
        .collect::<Option<_>>()?;
    #[cfg(unix)]
    return Some(PathBuf::from(<std::ffi::OsString as std::os::unix::ffi::OsStringExt>::from_vec(b)));
    #[cfg(not(unix))]
    return String::from_utf8(b).ok().map(PathBuf::from);
}

/// `path` as the journal in `jdir` records it.
fn relative(jdir: &Path, path: &Path) -> PathBuf {
    let jdir = if jdir == Path::new(".") { Path::new("") } else { jdir };
    match path.strip_prefix(jdir) {
        Ok(rel) => rel.to_path_buf(),
        Err(_) => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
    }
}

/// Writes and syncs the journal of `entries` in `jdir`; returns its path.
fn write_journal(jdir: &Path, entries: &[Entry]) -> Result<PathBuf> {
    let started = start_time(std::process::id()).map_or(String::new(), |t| format!(" started={t}"));
    let mut text = format!("{JOURNAL_HEADER}{started}\n");
    // What a roll-back will act on (`recover`): the targets in the journal's folder and the
    // folders directly in it, nothing else, so that no journal can reach beyond them.
    if let Some(e) = entries.iter().find(|e| !journal_path(&relative(jdir, &e.target))) {
        return Err(Error::invalid(
            "outputs",
            e.target.display(),
            format!(
                "lies outside {} and the folders in it: a set of outputs is written into one folder",
                jdir.display()
            ),
        ));
    }
    for e in entries {
        let backup = e.backup.as_ref().map_or("-".to_string(), |b| hex(&relative(jdir, b)));
        text += &format!("{} {} {backup}\n", hex(&relative(jdir, &e.target)), hex(&relative(jdir, &e.tmp)));
    }
    // Written whole under a temporary's name, then linked to a journal's: a run killed while
    // writing it leaves a temporary (removed as any), never a torn journal.
    let (tmp, mut f) = create_exclusive(std::iter::repeat_with(|| jdir.join(name("tmp"))), None)
        .map_err(|source| Error::Io { action: "write", path: jdir.to_path_buf(), source })?;
    let fail = |source, at: &Path| {
        let _ = fs::remove_file(&tmp);
        Error::Io { action: "write", path: at.to_path_buf(), source }
    };
    f.write_all(text.as_bytes()).and_then(|()| f.sync_all()).map_err(|e| fail(e, &tmp))?;
    drop(f);
    for _ in 0..100 {
        let path = jdir.join(name("jnl"));
        match fs::hard_link(&tmp, &path) {
            Ok(()) => {
                let _ = fs::remove_file(&tmp);
                return Ok(path);
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            // A file system without hard links: the rename (the name is random and fresh).
            Err(_) => return fs::rename(&tmp, &path).map(|()| path.clone()).map_err(|e| fail(e, &path)),
        }
    }
    Err(fail(io::Error::new(io::ErrorKind::AlreadyExists, "no free journal name"), jdir))
}

/// Undoes a commit: every backup back onto its target, every target that had
/// none (and was replaced) removed, every temporary removed. Safe to repeat.
fn roll_back(entries: &[Entry]) {
    for e in entries.iter().rev() {
        match &e.backup {
            // The rename is a no-op when the target is still the same file (a hard link to it).
            Some(b) if fs::symlink_metadata(b).is_ok() => {
                let _ = fs::rename(b, &e.target);
                let _ = fs::remove_file(b);
            }
            Some(_) => {}
            // The temporary is gone only once it has been renamed onto the target.
            None if fs::symlink_metadata(&e.tmp).is_err() => {
                let _ = fs::remove_file(&e.target);
            }
            None => {}
        }
        let _ = fs::remove_file(&e.tmp);
    }
}

/// Rolls back the commit of the journal `path` in `jdir` and removes it.
fn recover(jdir: &Path, path: &Path) -> io::Result<()> {
    let text = fs::read_to_string(path)?;
    let mut lines = text.lines();
    if lines.next().and_then(|l| l.strip_prefix(JOURNAL_HEADER)).is_none() {
        return Err(io::Error::new(io::ErrorKind::InvalidData, "not an m16ib journal"));
    }
    let bad = || io::Error::new(io::ErrorKind::InvalidData, "malformed journal line");
    let mut entries = Vec::new();
    let foreign = || {
        io::Error::new(
            io::ErrorKind::InvalidData,
            "names a file outside its folder, or a temporary or backup m16ib does not make: not m16ib's; left alone",
        )
    };
    for line in lines {
        let f: Vec<&str> = line.split(' ').collect();
        let [target, tmp, backup] = f[..] else { return Err(bad()) };
        let rel = |s: &str| unhex(s).ok_or_else(bad);
        let (target, tmp) = (rel(target)?, rel(tmp)?);
        let backup = if backup == "-" { None } else { Some(rel(backup)?) };
        // Only what a commit of m16ib records: its targets in the journal's folder (or one
        // folder down), each temporary and backup an m16ib name beside its target.
        let plain = |p: &Path| -> PathBuf { p.components().filter(|c| *c != std::path::Component::CurDir).collect() };
        let beside = |p: &Path| {
            journal_path(p)
                && plain(p).parent() == plain(&target).parent()
                && p.file_name().and_then(|n| n.to_str()).and_then(own_name).is_some()
        };
        if !journal_path(&target) || !beside(&tmp) || !backup.as_deref().is_none_or(beside) {
            return Err(foreign());
        }
        entries.push(Entry { target: jdir.join(target), tmp: jdir.join(tmp), backup: backup.map(|b| jdir.join(b)) });
    }
    roll_back(&entries);
    for e in &entries {
        let _ = sync_dir(folder(&e.target));
    }
    fs::remove_file(path)?;
    sync_dir(jdir)
}

/// A process id as m16ib writes it: decimal digits, no sign, no leading zero.
fn plain_pid(s: &str) -> Option<u32> {
    let plain = !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()) && (s == "0" || !s.starts_with('0'));
    plain.then(|| s.parse().ok()).flatten()
}

/// (kind, pid) of a name exactly as [`name`] makes them, `.m16ib-PID-RANDOM.kind` with
/// RANDOM 16 lowercase hex digits and kind `tmp`, `bak` or `jnl`; `None` for any other name.
fn own_name(n: &str) -> Option<(&'static str, u32)> {
    let (id, kind) = n.strip_prefix(PREFIX)?.rsplit_once('.')?;
    let kind = ["tmp", "bak", "jnl"].into_iter().find(|k| *k == kind)?;
    let (pid, random) = id.split_once('-')?;
    let hex = random.len() == 16 && random.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'));
    hex.then_some(())?;
    Some((kind, plain_pid(pid)?))
}

/// A journal's path as recorded: relative to the journal's folder, a file there or in a
/// folder directly in it (`plots/fig05.png`), with no `..`, root or prefix. Anything else
/// is not a journal m16ib wrote, and is never acted on.
fn journal_path(rel: &Path) -> bool {
    use std::path::Component;
    let parts: Vec<_> = rel.components().filter(|c| *c != Component::CurDir).collect();
    !parts.is_empty() && parts.len() <= 2 && parts.iter().all(|c| matches!(c, Component::Normal(_)))
}

/// The leftovers in `dir` of processes that are gone: (path, kind) with kind
/// `tmp`, `bak` or `jnl`, and `tmp` for the older `.NAME.PID.tmp` temporaries
/// of a file NAME that is there.
fn stale(dir: &Path) -> Vec<(PathBuf, &'static str)> {
    let Ok(read) = fs::read_dir(dir) else { return Vec::new() };
    let mut out = Vec::new();
    for entry in read.flatten() {
        let file_name = entry.file_name();
        let Some(n) = file_name.to_str() else { continue };
        let found = if n.starts_with(PREFIX) {
            own_name(n)
        } else {
            // `.lift.csv.1234.tmp`, as m16ib wrote them before these names.
            n.strip_prefix('.')
                .and_then(|r| r.strip_suffix(".tmp"))
                .and_then(|r| r.rsplit_once('.'))
                .filter(|(target, _)| dir.join(target).is_file())
                .and_then(|(_, pid)| plain_pid(pid))
                .map(|pid| ("tmp", pid))
        };
        if let Some((kind, pid)) = found {
            // A journal records its process's start time: a later process under the same id is not its writer.
            let reused = || {
                let text = fs::read_to_string(entry.path()).unwrap_or_default();
                let recorded = text.lines().next().and_then(|l| l.split_once(" started=")).map(|(_, t)| t.parse().ok());
                recorded.is_some_and(|t: Option<u64>| t != start_time(pid))
            };
            if !alive(pid) || (kind == "jnl" && reused()) {
                out.push((entry.path(), kind));
            }
        }
    }
    out
}

/// When process `pid` started (clock ticks since boot: field 22 of
/// `/proc/PID/stat`), where that can be told.
#[cfg(target_os = "linux")]
fn start_time(pid: u32) -> Option<u64> {
    let stat = fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The fields after the command name, which ends at the last ')', start with field 3.
    stat.rsplit_once(')')?.1.split_whitespace().nth(22 - 3)?.parse().ok()
}

/// Not known off Linux.
#[cfg(not(target_os = "linux"))]
fn start_time(_pid: u32) -> Option<u64> {
    None
}

/// Whether process `pid` may still be running (true when it cannot be told).
fn alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    #[cfg(target_os = "linux")]
    if Path::new("/proc/self").exists() {
        return Path::new("/proc").join(pid.to_string()).exists();
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("m16ib-output-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn names_are_short_fresh_and_recognised() {
        let (a, b) = (name("tmp"), name("tmp"));
        assert_ne!(a, b);
        assert!(a.len() <= 38, "{a}");
        let d = scratch("names");
        fs::write(d.join(&a), "x").unwrap();
        // Our own process is alive: nothing of it is stale.
        assert!(stale(&d).is_empty());
        fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn an_existing_name_is_skipped_not_followed() {
        let d = scratch("exclusive");
        let outside = d.join("outside.txt");
        fs::write(&outside, "precious").unwrap();
        let trap = d.join(".trap");
        std::os::unix::fs::symlink(&outside, &trap).unwrap();
        let dangling = d.join(".dangling");
        std::os::unix::fs::symlink(d.join("nowhere"), &dangling).unwrap();
        let fresh = d.join(".fresh");
        let (p, mut f) = create_exclusive([trap.clone(), dangling.clone(), fresh.clone()], None).unwrap();
        assert_eq!(p, fresh);
        f.write_all(b"new").unwrap();
        assert_eq!(fs::read_to_string(&outside).unwrap(), "precious");
        assert!(!d.join("nowhere").exists(), "the dangling link was followed");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn journal_paths_round_trip() {
        for p in ["lift.csv", "plots/fig5.png", "a b\nc", "é"] {
            assert_eq!(unhex(&hex(Path::new(p))).unwrap(), Path::new(p));
        }
        assert_eq!(relative(Path::new("."), Path::new("lift.csv")), Path::new("lift.csv"));
        assert_eq!(relative(Path::new("out"), Path::new("out/plots/f.png")), Path::new("plots/f.png"));
        assert!(relative(Path::new("out"), Path::new("elsewhere/f.png")).is_absolute());
    }
}
