//! What `--force` may remove: a results table of this tool, its parts
//! folder and its series files, recognised by their Parquet metadata;
//! never a path that is anything else (a spec, a case file, a folder, a
//! device, a FIFO). Everything is checked before anything is removed, so
//! a refusal leaves the disk as it was.

use crate::error::SweepError;
use bearing_table::{CASE_ID, TableFile, keys, read_table_columns};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// The files of an earlier run that `--force` removes.
#[derive(Debug, Default)]
pub(crate) struct PreviousRun {
    files: Vec<PathBuf>,
    parts: Option<PathBuf>,
}

impl PreviousRun {
    /// Finds the earlier run at `out`, its parts folder `parts` and its
    /// series files in `series_dir`; refuses if any of them is not ours.
    pub(crate) fn find(
        out: &Path,
        parts: &Path,
        series_dir: Option<&Path>,
    ) -> Result<Self, SweepError> {
        let mut run = Self::default();
        let mut ids = Vec::new();
        if exists(out) {
            let table = table_of_ours(out, "--force")?;
            ids.extend(table.case_ids()?);
            run.files.push(out.to_path_buf());
        }
        if exists(parts) {
            let is_dir = std::fs::symlink_metadata(parts).is_ok_and(|m| m.is_dir());
            if !is_dir {
                return Err(not_ours(parts, "--force", "it is not a folder"));
            }
            for entry in std::fs::read_dir(parts).map_err(SweepError::io(parts))? {
                let path = entry.map_err(SweepError::io(parts))?.path();
                let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
                if is_part_name(name) {
                    ids.extend(table_of_ours(&path, "--force")?.case_ids()?);
                } else if !(name.starts_with("part-") && name.ends_with(".parquet.tmp")) {
                    return Err(not_ours(
                        parts,
                        "--force",
                        &format!("it holds {name}, which is not a part file"),
                    ));
                }
                if !std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
                    return Err(not_ours(&path, "--force", "it is not a regular file"));
                }
                run.files.push(path);
            }
            run.parts = Some(parts.to_path_buf());
        }
        if let Some(dir) = series_dir.filter(|d| d.is_dir()) {
            // By metadata, not by name: whatever the files are called, a
            // series file of one of the run's cases is ours.
            let ids: HashSet<String> = ids.into_iter().collect();
            for entry in std::fs::read_dir(dir).map_err(SweepError::io(dir))? {
                let path = entry.map_err(SweepError::io(dir))?.path();
                if path.extension().is_some_and(|e| e == "parquet") && is_series_of(&path, &ids) {
                    run.files.push(path);
                }
            }
        }
        Ok(run)
    }

    /// Removes what [`PreviousRun::find`] found.
    pub(crate) fn remove(self) -> Result<(), SweepError> {
        for path in &self.files {
            match std::fs::remove_file(path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(SweepError::io(path)(e));
                }
                _ => {}
            }
        }
        if let Some(parts) = &self.parts {
            std::fs::remove_dir(parts).map_err(SweepError::io(parts))?;
        }
        Ok(())
    }
}

/// Whether anything (a broken link included) is at `path`.
pub(crate) fn exists(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

/// `part-NNNNNN.parquet`.
pub(crate) fn is_part_name(name: &str) -> bool {
    name.strip_prefix("part-")
        .and_then(|rest| rest.strip_suffix(".parquet"))
        .is_some_and(|digits| !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
}

/// The table at `path` (its `case_id` column), if it is a regular file
/// written by this tool; `flag` names the option that would overwrite it.
pub(crate) fn table_of_ours(path: &Path, flag: &str) -> Result<TableFile, SweepError> {
    if !std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        return Err(not_ours(path, flag, "it is not a regular file"));
    }
    let table = read_table_columns(path, &[CASE_ID])
        .map_err(|_| not_ours(path, flag, "it is not a Parquet file"))?;
    if table.get(keys::FORMAT).is_none() || table.get(keys::SPEC_SHA256).is_none() {
        return Err(not_ours(
            path,
            flag,
            "it is a Parquet file without a sweep's metadata",
        ));
    }
    Ok(table)
}

/// A series file of one of the cases `ids`, by its metadata.
fn is_series_of(path: &Path, ids: &HashSet<String>) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file())
        && read_table_columns(path, &[])
            .is_ok_and(|t| t.get(keys::CASE_ID).is_some_and(|id| ids.contains(id)))
}

fn not_ours(path: &Path, flag: &str, why: &str) -> SweepError {
    let action = if flag == "--force" {
        "--force replaces only an earlier table of bearing, its parts and its series"
    } else {
        "it can only continue an earlier table of bearing"
    };
    SweepError::Refused(format!(
        "{flag}: {} is not a results table of bearing ({why}), and {action}: write to another path",
        path.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn part_names() {
        assert!(is_part_name("part-000012.parquet"));
        assert!(!is_part_name("part-.parquet"));
        assert!(!is_part_name("part-00a.parquet"));
        assert!(!is_part_name("spec.toml"));
    }
}
