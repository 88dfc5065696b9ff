//! `bearing fit RECORD --spec SPEC`: the model fitted to a record (issue
//! 28, docs/fit.md). The fit itself is `bearing_fit`'s; this reads the
//! options, sets the threads and says the result.

use crate::output::outln;
use bearing_fit::{
    DEFAULT_REFINE_POINTS, DEFAULT_REFINE_ROUNDS, DEFAULT_REFINE_STARTS, DEFAULT_TOLERANCE,
    FitOptions, fit,
};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The record, as `bearing analyze` reads it (Parquet, CSV, MAT).
    record: PathBuf,
    /// The sweep spec whose axes are the parameters to fit
    /// (docs/sweep-spec.md); its cases record the record's channel.
    #[arg(long)]
    spec: PathBuf,
    /// The column to fit; `pedestal_y_acceleration` by default.
    #[arg(long)]
    channel: Option<String>,
    /// The sample rate (Hz), for a file without a `t_s` column.
    #[arg(long)]
    fs: Option<f64>,
    /// The envelope band `LOW-HIGH` in Hz; the record's kurtogram's by
    /// default.
    #[arg(long, value_name = "LOW-HIGH")]
    band_hz: Option<String>,
    /// Cases within this of the best score make the uncertainty.
    #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
    tolerance: f64,
    /// Values of each swept axis in a refining sweep (0: none).
    #[arg(long, default_value_t = DEFAULT_REFINE_POINTS)]
    refine_points: usize,
    /// Refining sweeps at most from each start.
    #[arg(long, default_value_t = DEFAULT_REFINE_ROUNDS)]
    refine_rounds: u32,
    /// The best cases of the spec's sweep each refined on their own.
    #[arg(long, default_value_t = DEFAULT_REFINE_STARTS)]
    refine_starts: usize,
    /// Write the scored table here (a new Parquet file).
    #[arg(long, value_name = "FILE.parquet")]
    out: Option<PathBuf>,
    /// Worker threads [default: every core].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=bearing_sweep::MAX_THREADS as u64))]
    threads: Option<u64>,
    /// Print exactly one JSON object on stdout, SI units.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let options = FitOptions {
        channel: args.channel.clone(),
        fs: args.fs,
        band_hz: args
            .band_hz
            .as_deref()
            .map(super::analyze::parse_band)
            .transpose()?,
        tolerance: args.tolerance,
        refine_points: args.refine_points,
        refine_rounds: args.refine_rounds,
        refine_starts: args.refine_starts,
        table: args.out.clone(),
    };
    let threads = args.threads.map_or(0, |n| n as usize);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let result = pool.install(|| fit(&args.record, &args.spec, &options))?;
    let json = &result.json;
    if args.json {
        outln!("{}", serde_json::to_string(json)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{}: `{}` fitted with {} ({} cases in {} rounds, {} failed); band {:.0}-{:.0} Hz",
        args.record.display(),
        json["channel"].as_str().unwrap_or_default(),
        args.spec.display(),
        json["cases"],
        json["rounds"],
        json["failed"],
        result.band_hz.0,
        result.band_hz.1
    );
    let best = &json["best"];
    outln!(
        "best        case {} (round {}), score {:.3}",
        best["case_id"].as_str().unwrap_or_default(),
        best["round"],
        best["score"].as_f64().unwrap_or(f64::NAN)
    );
    let spread = &json["uncertainty"]["parameters"];
    for (path, value) in best["parameters"].as_object().into_iter().flatten() {
        match spread.get(path) {
            Some(s) => outln!(
                "{path:<40} {value}  (within {} of the best: {} to {}, std {:.3e})",
                json["uncertainty"]["tolerance"],
                s["min"],
                s["max"],
                s["std"].as_f64().unwrap_or(f64::NAN)
            ),
            None => outln!("{path:<40} {value}"),
        }
    }
    if let Some(table) = json["table"].as_str() {
        outln!("table       {table}");
    }
    Ok(ExitCode::SUCCESS)
}
