//! `m16ib clean`: removes what killed runs left in output folders (their hidden
//! temporaries and backups) and rolls back their commits cut short, naming each.
//! Every run does the same in the folders it writes into; this is for a folder
//! that no run will write into again.

use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use m16ib_core::io::output::{clean_stale_in, Cleaned};
use m16ib_core::{Error, Result};

/// Levels of subfolders visited below a DIR: m16ib writes into DIR and `DIR/plots/`.
const MAX_DEPTH: usize = 1;

#[derive(Debug, Args)]
pub struct CleanArgs {
    /// Output folders to clean, with their subfolders such as `plots/` (one level; symbolic
    /// links are not followed).
    /// Only m16ib's own leftovers of processes that are gone are touched.
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
}

pub fn run(a: &CleanArgs) -> Result<ExitCode> {
    for dir in &a.dirs {
        let meta = std::fs::metadata(dir).map_err(|source| Error::Io { action: "clean", path: dir.clone(), source })?;
        if !meta.is_dir() {
            return Err(Error::invalid("DIR", dir.display(), "is not a folder"));
        }
    }
    for dir in &a.dirs {
        let mut cleaned = Cleaned::default();
        for d in folders(dir)? {
            cleaned.extend(clean_stale_in(&d)?);
        }
        say_cleaned(dir, &cleaned);
    }
    Ok(ExitCode::SUCCESS)
}

/// `dir` and the folders beneath it, to [`MAX_DEPTH`], without following links; a folder
/// that cannot be read is an error naming it.
fn folders(dir: &Path) -> Result<Vec<PathBuf>> {
    let (mut out, mut level) = (Vec::new(), vec![dir.to_path_buf()]);
    for depth in 0..=MAX_DEPTH {
        let mut next = Vec::new();
        for d in &level {
            let entries = std::fs::read_dir(d).map_err(|source| Error::Io {
                action: "read the folder",
                path: d.clone(),
                source,
            })?;
            if depth < MAX_DEPTH {
                next.extend(entries.flatten().filter(|e| e.file_type().is_ok_and(|t| t.is_dir())).map(|e| e.path()));
            }
        }
        out.append(&mut level);
        level = next;
    }
    Ok(out)
}

/// One line per rolled-back journal and per removed file, or that there was nothing.
pub fn say_cleaned(dir: &Path, cleaned: &Cleaned) {
    if cleaned.is_empty() {
        say!("m16ib clean {}: nothing left behind by a killed run", dir.display());
        return;
    }
    for j in &cleaned.rolled_back {
        say!("rolled back the unfinished commit of a killed run (its journal {})", j.display());
    }
    for f in &cleaned.removed {
        say!("removed {}", f.display());
    }
}
