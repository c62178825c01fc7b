//! The output folder: created on demand (each new level synced into its
//! parent), and removed again (only the levels this run created, only if
//! empty) when writing fails.

use std::fs;
use std::path::{Path, PathBuf};

use m16ib_core::{Error, Result};

/// A folder that exists for the duration of a run.
pub struct OutDir {
    pub path: PathBuf,
    created: Vec<PathBuf>,
}

impl OutDir {
    /// Creates `path` and any missing parents.
    pub fn create(path: &Path) -> Result<OutDir> {
        let mut created = Vec::new();
        let mut p = Some(path);
        while let Some(dir) = p {
            if dir.as_os_str().is_empty() || dir.exists() {
                break;
            }
            created.push(dir.to_path_buf());
            p = dir.parent();
        }
        let io = |source| Error::Io { action: "create the output folder", path: path.to_path_buf(), source };
        fs::create_dir_all(path).map_err(io)?;
        if !path.is_dir() {
            return Err(io(std::io::Error::other("not a directory")));
        }
        let out = OutDir { path: path.to_path_buf(), created };
        for dir in &out.created {
            let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            m16ib_core::io::output::sync_dir(parent).map_err(io).inspect_err(|_| out.remove_created())?;
        }
        Ok(out)
    }

    /// Removes the folders this run created, innermost first, if they are empty.
    pub fn remove_created(&self) {
        for dir in &self.created {
            let _ = fs::remove_dir(dir);
        }
    }
}
