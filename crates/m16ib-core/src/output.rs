//! All-or-nothing file output: each file is written under a temporary name
//! beside its target and renamed into place only when every file of a batch
//! has been written. A batch dropped before [`Staged::commit`] removes its
//! temporary files, so a failure leaves no half-written output behind.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Files written under temporary names, waiting to be renamed into place.
#[derive(Debug, Default)]
pub struct Staged {
    files: Vec<(PathBuf, PathBuf)>,
}

impl Staged {
    /// An empty batch.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes `bytes` to a temporary file beside `target`.
    pub fn add(&mut self, target: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
        let target = target.as_ref().to_path_buf();
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let tmp = target.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let io = |source| Error::Io { action: "write", path: target.clone(), source };
        let mut f = fs::File::create(&tmp).map_err(io)?;
        self.files.push((tmp.clone(), target.clone()));
        f.write_all(bytes).and_then(|_| f.sync_all()).map_err(io)?;
        Ok(())
    }

    /// Renames every temporary file onto its target.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        let files = std::mem::take(&mut self.files);
        let mut done = Vec::with_capacity(files.len());
        for (i, (tmp, target)) in files.iter().enumerate() {
            if let Err(source) = fs::rename(tmp, target) {
                for (t, _) in &files[i..] {
                    let _ = fs::remove_file(t);
                }
                return Err(Error::Io { action: "write", path: target.clone(), source });
            }
            done.push(target.clone());
        }
        Ok(done)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        for (tmp, _) in &self.files {
            let _ = fs::remove_file(tmp);
        }
    }
}

/// Writes one file atomically.
pub fn write_atomic(target: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
    let mut s = Staged::new();
    s.add(target, bytes)?;
    s.commit().map(|_| ())
}
