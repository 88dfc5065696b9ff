//! `bearing report RESULTS.parquet --out DIR`: a sweep's table as
//! `report.md`, CSV tables and PNG/SVG figures (`docs/report.md`).
//!
//! The report itself is `bearing_report::write_report`; this file reads the
//! options and finds the cases that `--series` asks to draw: a case of the
//! sweep is planned again from the spec stored in the table's metadata and
//! simulated, a `--series-case` file is simulated as it is. `--beside`
//! tables are read and checked before any case is simulated.

use crate::output::outln;
use anyhow::{Context, bail};
use bearing_case::{ResolvedCase, load_case};
use bearing_report::series::simulate_series;
use bearing_report::{BesideTable, ReportOptions, SeedStudy, Table, check_options, write_report};
use bearing_sweep::Plan;
use bearing_table::CASE_ID;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The results table of `bearing sweep` (or `bearing merge`).
    results: PathBuf,
    /// The report folder; created if needed, files in it are overwritten.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Group the summary by these columns [default: the swept axes, the
    /// defect kind and size first].
    #[arg(long, value_delimiter = ',', value_name = "COLUMN,...")]
    by: Vec<String>,
    /// The two axes of the heat map [default: the first two swept axes].
    #[arg(long, value_name = "A,B", value_parser = parse_pair)]
    heatmap: Option<(String, String)>,
    /// The statistic of the heat map [default:
    /// pedestal_y_acceleration_peak_m_per_s2].
    #[arg(long, value_name = "COLUMN")]
    heatmap_stat: Option<String>,
    /// Cases of the sweep to draw as time series and envelope spectra: a
    /// case_id, or `COLUMN=VALUE` conditions joined by `&`
    /// (`defect_kind=ball&size_mm=1.2`) for every case that meets them.
    /// They are simulated again from the spec stored in the table.
    #[arg(long, value_delimiter = ',', value_name = "CASE,...")]
    series: Vec<String>,
    /// A case file to simulate and draw as well (repeatable).
    #[arg(long, value_name = "FILE.toml")]
    series_case: Vec<PathBuf>,
    /// Compare with a published study: `paper-6307` (the seed paper).
    #[arg(long, value_name = "STUDY", value_parser = parse_study)]
    compare: Option<SeedStudy>,
    /// The results table of the same study run another way (another
    /// model), to report beside this one: with --compare its seed
    /// comparison next to this table's, each headed by its model, and a
    /// group-by-group table of both (repeatable).
    #[arg(long, value_name = "OTHER.parquet")]
    beside: Vec<PathBuf>,
    /// Copy the results table (and the --beside tables) into DIR too, so
    /// the report travels with its data.
    #[arg(long)]
    copy_table: bool,
    /// The report's heading [default: the spec's name].
    #[arg(long)]
    title: Option<String>,
}

fn parse_pair(text: &str) -> Result<(String, String), String> {
    match text.split_once(',') {
        Some((a, b)) if !a.is_empty() && !b.is_empty() && !b.contains(',') => {
            Ok((a.to_string(), b.to_string()))
        }
        _ => Err(format!("expected two column names, `A,B`, got `{text}`")),
    }
}

fn parse_study(text: &str) -> Result<SeedStudy, String> {
    SeedStudy::from_name(text).ok_or_else(|| {
        format!(
            "unknown study `{text}`; known: {}",
            SeedStudy::NAMES.join(", ")
        )
    })
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let table = Table::read_parquet(&args.results)?;
    let beside = args
        .beside
        .iter()
        .map(|path| BesideTable::read(path).context("--beside"))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let source = file_name(&args.results);
    let copies = table_copies(&args, &source)?;
    let mut options = ReportOptions {
        title: args.title.clone(),
        source: source.clone(),
        by: (!args.by.is_empty()).then(|| args.by.clone()),
        heatmap: args.heatmap.clone(),
        heatmap_stat: args.heatmap_stat.clone(),
        series: Vec::new(),
        seed: args.compare,
        beside,
    };
    // Refuse bad options before the slow part, simulating the series.
    check_options(&table, &options)?;
    let ids = series_ids(&table, &args.series)?;
    if !ids.is_empty() {
        let plan = Plan::of_table(&args.results, &table.metadata).context("--series: the cases are planned again from the spec in the table; use --series-case FILE.toml to draw a case file instead")?;
        for id in ids {
            let case = planned_case(&plan, &id)?;
            eprintln!("simulating {id} for its figures");
            options.series.push(simulate_series(&id, &case)?);
        }
    }
    for path in &args.series_case {
        let case = load_case(path)?;
        let label = path
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .to_string();
        eprintln!("simulating {} for its figures", path.display());
        options.series.push(simulate_series(&label, &case)?);
    }
    let output = write_report(&table, &options, &args.out)?;
    for (from, name) in copies {
        let copy = args.out.join(&name);
        if !same_file(&from, &copy) {
            std::fs::copy(&from, &copy)
                .with_context(|| format!("copying the table to {}", copy.display()))?;
        }
    }
    outln!(
        "wrote {} ({} files)",
        args.out.join("report.md").display(),
        output.files.len()
    );
    Ok(ExitCode::SUCCESS)
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .unwrap_or_default()
        .to_string_lossy()
        .to_string()
}

/// The tables `--copy-table` copies into DIR and their names there; two
/// tables of one name are refused, as one copy would overwrite the other.
fn table_copies(args: &Args, source: &str) -> anyhow::Result<Vec<(PathBuf, String)>> {
    if !args.copy_table {
        return Ok(Vec::new());
    }
    let mut copies = vec![(args.results.clone(), source.to_string())];
    for path in &args.beside {
        let name = file_name(path);
        if copies.iter().any(|(from, _)| same_file(from, path)) {
            continue;
        }
        if let Some((first, _)) = copies.iter().find(|(_, n)| *n == name) {
            bail!(
                "--copy-table: {} and {} are both named `{name}`, and one copy in {} would overwrite the other; rename one",
                first.display(),
                path.display(),
                args.out.display()
            );
        }
        copies.push((path.clone(), name));
    }
    Ok(copies)
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// The case ids that `--series` names, in order, each once.
fn series_ids(table: &Table, selectors: &[String]) -> anyhow::Result<Vec<String>> {
    let mut ids: Vec<String> = Vec::new();
    for selector in selectors {
        let rows: Vec<usize> = if selector.contains('=') {
            let conditions = selector
                .split('&')
                .map(|c| {
                    c.split_once('=')
                        .with_context(|| format!("--series: `{c}` is not COLUMN=VALUE"))
                })
                .collect::<anyhow::Result<Vec<_>>>()?;
            for (column, _) in &conditions {
                if table.index(column).is_none() {
                    bail!("--series: the table has no column `{column}`");
                }
            }
            (0..table.rows())
                .filter(|&r| conditions.iter().all(|(c, v)| cell_is(table, c, r, v)))
                .collect()
        } else {
            (0..table.rows())
                .filter(|&r| table.text(CASE_ID, r).as_deref() == Some(selector.as_str()))
                .collect()
        };
        if rows.is_empty() {
            bail!("--series: no case of the table matches `{selector}`");
        }
        for row in rows {
            let id = table
                .text(CASE_ID, row)
                .with_context(|| format!("--series: the table has no {CASE_ID} column"))?;
            if !ids.contains(&id) {
                ids.push(id);
            }
        }
    }
    Ok(ids)
}

fn cell_is(table: &Table, column: &str, row: usize, wanted: &str) -> bool {
    match table.value(column, row) {
        bearing_report::Value::Text(s) => s == wanted,
        bearing_report::Value::Num(x) => wanted
            .parse::<f64>()
            .is_ok_and(|w| (w - x).abs() <= 1e-9 * w.abs().max(1.0)),
        bearing_report::Value::Null => wanted.is_empty(),
    }
}

fn planned_case(plan: &Plan, id: &str) -> anyhow::Result<ResolvedCase> {
    let case = plan
        .cases()
        .iter()
        .find(|c| c.id.to_string() == id)
        .with_context(|| {
            format!("--series: case {id} is not in the plan of the spec stored in the table")
        })?;
    match plan.prepare(case).resolved {
        Ok(resolved) => Ok(resolved),
        Err(message) => bail!("--series: case {id} does not resolve: {message}"),
    }
}
