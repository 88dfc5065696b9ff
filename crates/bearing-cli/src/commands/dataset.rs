//! `bearing dataset ...`: a sweep's series as a data set (docs/datasets.md).
//! `export` writes the bearing-datasets layout, optionally in windows and
//! with a grouped seeded split; `manifest` lists the series files; `csv`
//! and `mat` write each series as CSV or as a CWRU-style MAT file.

use anyhow::Context;
use bearing_dataset::replace::{Ours, check_files};
use bearing_dataset::split::SplitOptions;
use bearing_dataset::{ExportOptions, export, read_sweep};
use bearing_sweep::store::with_suffix;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Write a sweep's series as ROOT/NAME/ in the bearing-datasets layout
    /// (manifest.json, metadata.parquet, signals/part-float64.parquet).
    Export(ExportArgs),
    /// Write the manifest of a sweep's series files, one row per file,
    /// as Parquet and CSV.
    Manifest(ManifestArgs),
    /// Write each series of a sweep as a CSV file.
    Csv(FilesArgs),
    /// Write each series of a sweep as a CWRU-style MAT file (level 5):
    /// X###_DE_time, X###_<series>_time, X###RPM.
    Mat(FilesArgs),
}

#[derive(clap::Args)]
struct Source {
    /// The sweep's results table.
    #[arg(value_name = "RESULTS.parquet")]
    results: PathBuf,
    /// The series folder; by default the one the table's spec names.
    #[arg(long, value_name = "DIR")]
    series_dir: Option<PathBuf>,
}

#[derive(clap::Args)]
struct ExportArgs {
    #[command(flatten)]
    source: Source,
    /// The data sets' root folder; the export is ROOT/NAME.
    #[arg(long, value_name = "ROOT")]
    out: PathBuf,
    /// The data set's name; by default the spec's name.
    #[arg(long)]
    name: Option<String>,
    /// Cut each record into non-overlapping windows of this many samples,
    /// each window a recording (the rest after the last whole one is left out).
    #[arg(long, value_name = "SAMPLES")]
    window: Option<usize>,
    /// Assign train / validation / test by whole groups: condition,
    /// replicate, bearing, operating, recording, or a metadata column.
    #[arg(long, value_name = "GROUPING")]
    split_by: Option<String>,
    /// Train, validation and test fractions of the groups.
    #[arg(long, value_delimiter = ',', default_values_t = [0.7, 0.15, 0.15], requires = "split_by")]
    fractions: Vec<f64>,
    /// The split's seed.
    #[arg(long, default_value_t = 0, requires = "split_by")]
    seed: u64,
}

#[derive(clap::Args)]
struct ManifestArgs {
    #[command(flatten)]
    source: Source,
    /// The Parquet manifest; the CSV goes beside it. By default
    /// `<series folder>.manifest.parquet` beside the series folder.
    #[arg(long, value_name = "FILE.parquet")]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
struct FilesArgs {
    #[command(flatten)]
    source: Source,
    /// The folder of the files, one per series file, named by label,
    /// speed, replicate and case id.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

fn read(source: &Source) -> anyhow::Result<bearing_dataset::Sweep> {
    let sweep = read_sweep(&source.results, source.series_dir.as_deref())?;
    if sweep.without_series > 0 || sweep.failed > 0 {
        eprintln!(
            "note: {} case(s) without a series file and {} failed case(s) are left out",
            sweep.without_series, sweep.failed
        );
    }
    Ok(sweep)
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match args.command {
        Command::Export(args) => {
            let sweep = read(&args.source)?;
            let name = match args.name.or_else(|| sweep.name.clone()) {
                Some(name) => name,
                None => anyhow::bail!("--name: the spec has no name; name the data set"),
            };
            let split = match &args.split_by {
                Some(by) => {
                    let [train, validation, test] = args.fractions[..] else {
                        anyhow::bail!(
                            "--fractions: give three, train,validation,test, such as 0.7,0.15,0.15"
                        );
                    };
                    let fractions = [train, validation, test];
                    Some((by.clone(), SplitOptions::new(fractions, args.seed)?))
                }
                None => None,
            };
            let options = ExportOptions {
                name,
                window: args.window,
                split,
            };
            let exported = export(&sweep, &args.out, &options)?;
            eprintln!(
                "exported: {} recordings, {} signals into {}",
                exported.n_recordings,
                exported.n_signals,
                exported.dir.display()
            );
        }
        Command::Manifest(args) => {
            let sweep = read(&args.source)?;
            let out = args
                .out
                .unwrap_or_else(|| with_suffix(&sweep.series_dir, ".manifest.parquet"));
            refuse_extension(&out, "parquet")?;
            let csv = out.with_extension("csv");
            // Only an earlier manifest is replaced.
            check_files([out.as_path()], Ours::ManifestParquet)?;
            check_files([csv.as_path()], Ours::ManifestCsv)?;
            let frame = bearing_dataset::manifest::series_manifest(&sweep);
            frame.write_parquet(&out)?;
            std::fs::write(&csv, frame.to_csv())
                .with_context(|| format!("writing {}", csv.display()))?;
            eprintln!(
                "manifest: {} series files in {} and {}",
                frame.num_rows(),
                out.display(),
                csv.display()
            );
        }
        Command::Csv(args) => {
            let sweep = read(&args.source)?;
            let names = readable_names(&sweep);
            let paths =
                bearing_dataset::csv::write_csvs(&sweep, &args.out, |i, _| names[i].clone())?;
            eprintln!("csv: {} files in {}", paths.len(), args.out.display());
        }
        Command::Mat(args) => {
            let sweep = read(&args.source)?;
            let names = readable_names(&sweep);
            let paths =
                bearing_dataset::mat::write_mats(&sweep, &args.out, |i, _| names[i].clone())?;
            eprintln!("mat: {} files in {}", paths.len(), args.out.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Each recording's file name: label, size, speed, replicate, start of
/// the case id (`bearing_dataset::labels::readable_name`).
fn readable_names(sweep: &bearing_dataset::Sweep) -> Vec<String> {
    let rows: Vec<_> = sweep.recordings.iter().map(|r| &r.row).collect();
    let repetitions = bearing_dataset::labels::repetitions(&rows);
    sweep
        .recordings
        .iter()
        .zip(repetitions)
        .map(|(r, n)| bearing_dataset::labels::readable_name(&r.row, &r.case_id, n))
        .collect()
}

/// An error unless `path` ends with `.extension`: a file is written in the
/// format its name says, or not at all.
pub fn refuse_extension(path: &Path, extension: &str) -> anyhow::Result<()> {
    if path.extension().and_then(|e| e.to_str()) != Some(extension) {
        anyhow::bail!("{}: writes .{extension} files only", path.display());
    }
    Ok(())
}
