//! One run at a time per results table.
//!
//! Two runs on one `--out` (a job resubmitted while the first still runs,
//! a resume typed in a second terminal) would number their part files
//! alike and overwrite each other's, and the first to finish would
//! combine the parts and delete the folder under the other: computed cases
//! lost. So a run holds an exclusive lock on `OUT.lock` from before it
//! looks at the outputs until the table is written. The lock is the
//! operating system's (`flock` on Unix), so a run that is killed releases
//! it with its process and never leaves a stale lock behind; the file
//! itself is removed at the end.

use crate::error::SweepError;
use crate::store::with_suffix;
use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

/// The lock of one results table, held until dropped.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
    /// Holds the lock; closed (and so released) on drop.
    _file: File,
}

impl OutputLock {
    /// Locks `out` for this run, or says which run holds it.
    pub fn acquire(out: &Path) -> Result<Self, SweepError> {
        let path = with_suffix(out, ".lock");
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(SweepError::io(parent))?;
        }
        loop {
            let file = OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&path)
                .map_err(SweepError::io(&path))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => {
                    return Err(SweepError::Refused(format!(
                        "another run is writing {} (it holds {}): wait for it to finish, or write to another --out",
                        out.display(),
                        path.display()
                    )));
                }
                Err(TryLockError::Error(source)) => {
                    return Err(SweepError::Io { path, source });
                }
            }
            // A run that finished between our open and our lock removed
            // the file we hold: lock the one at the path now.
            if still_at_path(&file, &path) {
                return Ok(Self { path, _file: file });
            }
        }
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // Removed while still held, so a run waiting on this file retries
        // on a new one (`still_at_path`).
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(unix)]
fn still_at_path(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(held), Ok(there)) => held.dev() == there.dev() && held.ino() == there.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn still_at_path(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_run_on_one_table_is_refused_until_the_first_ends() {
        let dir = std::env::temp_dir().join(format!("bearing-lock-{}", std::process::id()));
        let out = dir.join("nested").join("sweep.parquet");
        let first = OutputLock::acquire(&out).expect("the first run locks");
        let lock_file = with_suffix(&out, ".lock");
        assert!(lock_file.exists());
        let second = OutputLock::acquire(&out).expect_err("the second run is refused");
        let message = second.to_string();
        assert!(
            message.contains("another run is writing") && message.contains("sweep.parquet.lock"),
            "{message}"
        );
        // Another table in the same folder is not affected.
        let other = OutputLock::acquire(&dir.join("nested").join("other.parquet"))
            .expect("another table locks");
        drop(first);
        assert!(!lock_file.exists(), "the lock file is removed at the end");
        let third = OutputLock::acquire(&out).expect("the table is free again");
        drop((third, other));
        std::fs::remove_dir_all(&dir).ok();
    }
}
