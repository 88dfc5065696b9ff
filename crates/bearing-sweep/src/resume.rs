//! What a run finds on disk: an earlier table and part files to continue
//! from (`--resume`), or outputs it must not overwrite (without `--force`).

use crate::checksum;
use crate::error::SweepError;
use crate::execute::RunOptions;
use crate::owned::{self, PreviousRun};
use crate::plan::Plan;
use crate::shard::Shard;
use crate::store::{list_parts, with_suffix};
use bearing_table::{CASE_ID, SERIES_FILE, STATUS, TableFile, keys, read_table_columns};
use std::collections::HashMap;
use std::path::Path;

/// What a run finds on disk to continue from.
#[derive(Default)]
pub(crate) struct Existing {
    /// The earlier table and the good part files, ids and statuses only.
    pub tables: Vec<TableFile>,
    /// The part files whose rows changed since they were written, set
    /// aside (renamed `*.corrupt`): their cases are computed again.
    pub corrupt: Vec<SweepError>,
}

/// The tables a run continues from, checked against this run; or, when not
/// resuming, a refusal to overwrite them unless forced.
pub(crate) fn existing_tables(
    plan: &Plan,
    options: &RunOptions,
    parts: &Path,
) -> Result<Existing, SweepError> {
    let out = &options.out;
    // A write of this table cut short; only a regular file is ours.
    let leftover = with_suffix(out, ".tmp");
    if std::fs::symlink_metadata(&leftover).is_ok_and(|m| m.is_file()) {
        std::fs::remove_file(&leftover).map_err(SweepError::io(&leftover))?;
    }
    if !options.resume {
        if options.force {
            let series_dir = plan.series_dir(out);
            PreviousRun::find(out, parts, series_dir.as_deref())?.remove()?;
        } else if owned::exists(out) || owned::exists(parts) {
            let what = if parts.exists() {
                format!("{} holds an interrupted sweep", parts.display())
            } else {
                format!("{} already exists", out.display())
            };
            return Err(SweepError::Refused(format!(
                "{what}: --resume continues it, --force starts over"
            )));
        }
        return Ok(Existing::default());
    }
    let places: HashMap<String, u64> = plan
        .cases()
        .iter()
        .map(|c| (c.id.to_string(), c.index))
        .collect();
    let plan_index = |id: &str| places.get(id).copied();
    // The ids and statuses only: the rows stay on disk until the combine.
    let columns = [CASE_ID, STATUS];
    let mut found = Existing::default();
    if owned::exists(out) {
        // Not opened unless a regular file: opening a FIFO waits forever.
        owned::table_of_ours(out, "--resume")?;
        checksum::verify(out, &plan_index).map_err(|e| match e {
            SweepError::Corrupt { .. } => SweepError::Refused(format!(
                "cannot resume: {e}. Its cases cannot be told good from bad: start over with --force, or write to another --out"
            )),
            other => other,
        })?;
        found.tables.push(read_table_columns(out, &columns)?);
    }
    for (_, path) in list_parts(parts)? {
        match checksum::verify(&path, &plan_index) {
            Ok(()) => found.tables.push(read_table_columns(&path, &columns)?),
            Err(e @ SweepError::Corrupt { .. }) => {
                let aside = with_suffix(&path, ".corrupt");
                std::fs::rename(&path, &aside).map_err(SweepError::io(&path))?;
                found.corrupt.push(e);
            }
            Err(e) => return Err(e),
        }
    }
    for table in &found.tables {
        check_resumable(plan, options.shard, table)?;
    }
    Ok(found)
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
    // An older table named its series files by case id alone and kept no
    // path to them; the rows of this run would find theirs by another name.
    if plan.spec().series.is_some() && table.schema.field_with_name(SERIES_FILE).is_err() {
        return Err(SweepError::Refused(format!(
            "cannot resume {path}: it has no {SERIES_FILE} column (written by bearing {}, whose series files were named <case_id>.parquet); start over with --force, or write to another --out",
            table.get(keys::VERSION).unwrap_or("an older version")
        )));
    }
    Ok(())
}

fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}
