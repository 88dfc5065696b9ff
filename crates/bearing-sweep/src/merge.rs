//! Combining the tables of a sharded sweep.
//!
//! Every input must come from the same spec (the same spec hash). The plan
//! is rebuilt from the spec and base texts in the inputs' metadata, so the
//! merge knows every case id of the sweep: it reports the ones no input has
//! and the ones more than one input has (the first is kept), and writes one
//! table sorted by `case_index`, the same table an unsharded run writes.

use crate::checksum;
use crate::combine::CombinePlan;
use crate::error::SweepError;
use crate::owned;
use crate::plan::Plan;
use crate::shard::Shard;
use crate::store::{list_parts, table_metadata};
use crate::table::TableLayout;
use bearing_table::{TableFile, keys, read_table_columns};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// What a merge found.
#[derive(Debug, Clone)]
pub struct MergeReport {
    pub out: PathBuf,
    /// Rows written.
    pub rows: u64,
    /// Cases in the whole plan.
    pub plan_cases: u64,
    /// `(case_index, case_id)` of the cases no input has, in plan order.
    pub missing: Vec<(u64, String)>,
    /// Case ids found in more than one row.
    pub duplicates: Vec<String>,
    /// Case ids of the inputs that the plan does not have (a table written
    /// by a version with other defaults); they are left out.
    pub unknown: Vec<String>,
    pub failed: u64,
    /// Each input and its number of rows.
    pub inputs: Vec<(PathBuf, u64)>,
}

impl MergeReport {
    /// Whether every case is there exactly once.
    pub fn is_complete(&self) -> bool {
        self.missing.is_empty() && self.duplicates.is_empty() && self.unknown.is_empty()
    }
}

/// The tables of an input, their metadata only: a table file, or a parts
/// folder (`OUT.parts`) of a run that did not finish.
fn read_input(path: &Path) -> Result<Vec<TableFile>, SweepError> {
    if path.is_dir() {
        list_parts(path)?
            .iter()
            .map(|(_, p)| Ok(read_table_columns(p, &[])?))
            .collect()
    } else {
        Ok(vec![read_table_columns(path, &[])?])
    }
}

/// Merges the tables (or parts folders) `inputs` into `out`. An existing
/// `out` is replaced only with `force`, and only if it is a table of this
/// tool; `out` is never one of the inputs or inside an input folder.
/// Nothing is removed from the inputs.
pub fn merge(inputs: &[PathBuf], out: &Path, force: bool) -> Result<MergeReport, SweepError> {
    if inputs.is_empty() {
        return Err(SweepError::Usage("merge needs at least one input".into()));
    }
    check_out(inputs, out, force)?;
    let mut tables = Vec::new();
    // Each input's first table and how many tables it has.
    let mut input_tables = Vec::new();
    for input in inputs {
        let found = read_input(input)?;
        input_tables.push((input.clone(), tables.len(), found.len()));
        tables.extend(found);
    }
    let Some(first) = tables.first() else {
        return Err(SweepError::Refused(
            "the inputs hold no table (empty parts folders)".into(),
        ));
    };
    let hash = first.get(keys::SPEC_SHA256).unwrap_or("").to_string();
    for table in &tables {
        let theirs = table.get(keys::SPEC_SHA256).unwrap_or("");
        if theirs != hash {
            return Err(SweepError::Refused(format!(
                "{} and {} come from different specs (spec sha256 {} and {}); only shards of one sweep can be merged",
                first.path.display(),
                table.path.display(),
                &hash[..hash.len().min(12)],
                &theirs[..theirs.len().min(12)]
            )));
        }
    }
    let plan = Plan::of_table(&first.path, &first.metadata)?;
    let layout = TableLayout::new(&plan);
    let schema = layout.schema();
    let places: HashMap<String, u64> = plan
        .cases()
        .iter()
        .map(|c| (c.id.to_string(), c.index))
        .collect();
    let paths: Vec<PathBuf> = tables.iter().map(|t| t.path.clone()).collect();
    // A corrupt input stops the merge: its rows would go in unnoticed.
    for path in &paths {
        checksum::verify(path, &|id| places.get(id).copied())?;
    }
    let planned: HashSet<&str> = places.keys().map(String::as_str).collect();
    let order = CombinePlan::new(&schema, &paths, &|id| planned.contains(id))?;
    let counts: Vec<(PathBuf, u64)> = input_tables
        .iter()
        .map(|(input, first, count)| {
            let rows = order.source_rows()[*first..first + count].iter().sum();
            (input.clone(), rows)
        })
        .collect();
    let kept = order.kept_ids();
    let missing: Vec<(u64, String)> = plan
        .cases()
        .iter()
        .filter(|c| !kept.contains(c.id.to_string().as_str()))
        .map(|c| (c.index, c.id.to_string()))
        .collect();
    let mut metadata = table_metadata(&plan, Shard::ALL);
    if !missing.is_empty() {
        for (key, value) in metadata.iter_mut() {
            if key == keys::SHARD {
                *value = "partial".to_string();
            }
        }
    }
    let combined = order.write(Some(out), &metadata, 0)?;
    Ok(MergeReport {
        out: out.to_path_buf(),
        rows: combined.rows,
        plan_cases: plan.len() as u64,
        missing,
        duplicates: order.duplicates.clone(),
        unknown: order.refused.clone(),
        failed: combined.failed,
        inputs: counts,
    })
}

/// `out` may be written: not an input, not in an input folder, and not an
/// existing file unless `force` and a table of this tool.
fn check_out(inputs: &[PathBuf], out: &Path, force: bool) -> Result<(), SweepError> {
    let canonical = |p: &Path| std::fs::canonicalize(p).ok();
    // The folder `out` goes in, as the inputs are compared in.
    let out_dir = out
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            }
        })
        .and_then(canonical);
    let out_path = out_dir
        .as_ref()
        .zip(out.file_name())
        .map(|(dir, name)| dir.join(name));
    for input in inputs {
        let Some(input_path) = canonical(input) else {
            continue;
        };
        let is_input = out_path.as_ref() == Some(&input_path);
        let in_input =
            input.is_dir() && out_dir.as_ref().is_some_and(|d| d.starts_with(&input_path));
        if is_input || in_input {
            return Err(SweepError::Refused(format!(
                "--out {} is {} {}: write the merged table elsewhere",
                out.display(),
                if is_input {
                    "the input"
                } else {
                    "inside the input folder"
                },
                input.display()
            )));
        }
    }
    if owned::exists(out) {
        if !force {
            return Err(SweepError::Refused(format!(
                "--out {} already exists: --force replaces it (an earlier table of bearing only)",
                out.display()
            )));
        }
        owned::table_of_ours(out, "--force")?;
    }
    Ok(())
}
