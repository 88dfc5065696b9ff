//! What a run finds on disk: an earlier table and part files to continue
//! from (`--resume`), or outputs it must not overwrite (without `--force`).

use crate::error::SweepError;
use crate::execute::RunOptions;
use crate::plan::Plan;
use crate::shard::Shard;
use crate::store::{list_parts, with_suffix};
use bearing_table::{CASE_ID, STATUS, TableFile, keys, read_table_columns};
use std::path::Path;

/// The tables a run continues from, checked against this run; or, when not
/// resuming, a refusal to overwrite them unless forced.
pub(crate) fn existing_tables(
    plan: &Plan,
    options: &RunOptions,
    parts: &Path,
) -> Result<Vec<TableFile>, SweepError> {
    let out = &options.out;
    let leftover = with_suffix(out, ".tmp");
    if leftover.exists() {
        std::fs::remove_file(&leftover).map_err(SweepError::io(&leftover))?;
    }
    if !options.resume {
        if options.force {
            if out.exists() {
                std::fs::remove_file(out).map_err(SweepError::io(out))?;
            }
            if parts.exists() {
                std::fs::remove_dir_all(parts).map_err(SweepError::io(parts))?;
            }
        } else if out.exists() || parts.exists() {
            let what = if parts.exists() {
                format!("{} holds an interrupted sweep", parts.display())
            } else {
                format!("{} already exists", out.display())
            };
            return Err(SweepError::Refused(format!(
                "{what}: --resume continues it, --force starts over"
            )));
        }
        return Ok(Vec::new());
    }
    // The ids and statuses only: the rows stay on disk until the combine.
    let columns = [CASE_ID, STATUS];
    let mut tables = Vec::new();
    if out.exists() {
        tables.push(read_table_columns(out, &columns)?);
    }
    for (_, path) in list_parts(parts)? {
        tables.push(read_table_columns(&path, &columns)?);
    }
    for table in &tables {
        check_resumable(plan, options.shard, table)?;
    }
    Ok(tables)
}

/// A table may be resumed by this run if the same spec wrote it for the
/// same shard.
fn check_resumable(plan: &Plan, shard: Shard, table: &TableFile) -> Result<(), SweepError> {
    let path = table.path.display();
    let theirs = table.get(keys::SPEC_SHA256).unwrap_or("");
    if theirs != plan.spec_sha256() {
        let name = table.get(keys::SPEC_NAME).unwrap_or("an unknown spec");
        return Err(SweepError::Refused(format!(
            "cannot resume {path}: it was written by a different spec ({name}, spec sha256 {}), not by {} (spec sha256 {}); any edit of the spec or its base case makes a new sweep: write it to another --out, or start over with --force",
            short(theirs),
            plan.source().name,
            short(plan.spec_sha256())
        )));
    }
    let their_shard = table.get(keys::SHARD).unwrap_or("");
    if their_shard != shard.to_string() {
        return Err(SweepError::Refused(format!(
            "cannot resume {path}: it holds shard {their_shard} of the plan, and this run is shard {shard}"
        )));
    }
    Ok(())
}

fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}
