//! `bearing analyze RECORD`: a measured or simulated record read as a
//! diagnostician reads it (issue 28): statistics, the kurtogram's band,
//! the squared envelope spectrum and each fault line where slip has moved
//! it, in the form of `simulate --json` (`bearing_dynamics::signal::diagnosis`).

use crate::output::outln;
use anyhow::{Context, bail};
use bearing_dataset::analysis::{AnalyzeOptions, AnalyzedRecord, analyze_file};
use bearing_dynamics::signal::diagnosis::Analysis;
use bearing_report::plot::render;
use bearing_report::plot::{Line, Marker, Panel, PanelFigure};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The record: a Parquet file (a series file of ours, or any table of
    /// float columns) or a CSV file with a header row.
    record: PathBuf,
    /// The bearing: a catalogue name (`bearing catalogue` lists them), or a
    /// case file (`.toml`, `.json`) whose bearing it is.
    #[arg(long)]
    bearing: String,
    /// The shaft speed during the record (rpm); a record with a
    /// `shaft_speed_rad_per_s` column (a tachometer) gives its own mean.
    #[arg(long)]
    speed_rpm: Option<f64>,
    /// The sample rate (Hz), for a file without a `t_s` column.
    #[arg(long)]
    fs: Option<f64>,
    /// The column to analyse; the only signal, or `pedestal_y_acceleration`,
    /// by default.
    #[arg(long)]
    channel: Option<String>,
    /// The envelope band `LOW-HIGH` in Hz; the kurtogram's most impulsive
    /// band by default.
    #[arg(long, value_name = "LOW-HIGH")]
    band_hz: Option<String>,
    /// Print exactly one JSON object on stdout, SI units.
    #[arg(long)]
    json: bool,
    /// Write the squared envelope spectrum with the found lines marked as
    /// `envelope.png` and `envelope.svg` in this folder.
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let band = args.band_hz.as_deref().map(parse_band).transpose()?;
    let options = AnalyzeOptions {
        bearing: &args.bearing,
        speed_rpm: args.speed_rpm,
        fs: args.fs,
        channel: args.channel.as_deref(),
        band_hz: band,
    };
    let AnalyzedRecord {
        record,
        analysis,
        speed_rpm,
        json: object,
    } = analyze_file(&args.record, &options)?;
    let entry_name = object["bearing"].as_str().unwrap_or_default().to_string();
    let s = &analysis.stats;
    if let Some(dir) = &args.figures {
        std::fs::create_dir_all(dir).with_context(|| format!("--figures {}", dir.display()))?;
        let title = format!("{}: {}", args.record.display(), record.channel);
        render(&envelope_figure(&analysis, &title), dir, "envelope")?;
    }
    if args.json {
        outln!("{}", serde_json::to_string(&object)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{}: `{}`, {} samples at {} Hz; {} at {} rpm",
        args.record.display(),
        record.channel,
        record.values.len(),
        record.sample_rate,
        entry_name,
        speed_rpm
    );
    outln!(
        "stats       peak {:.4e}  rms {:.4e}  crest {:.3}  kurtosis {:.3}",
        s.peak,
        s.rms,
        s.crest,
        s.kurtosis
    );
    outln!(
        "envelope    band {:.0}-{:.0} Hz ({}); largest line in 20-500 Hz at {:.2} Hz",
        analysis.band_hz.0,
        analysis.band_hz.1,
        analysis
            .band_kurtosis
            .map_or("given".to_string(), |k| format!(
                "kurtogram, kurtosis {k:.2}"
            )),
        analysis.envelope.peak_frequency_hz
    );
    for (name, line, ratio) in &analysis.lines {
        outln!(
            "{:<11} kinematic {:>8.3} Hz, found {:>8.3} Hz, {:>8.1}x the median",
            name,
            line.kinematic_hz,
            line.found_hz,
            ratio
        );
    }
    outln!(
        "slip        {:.4} (from the {} line)",
        analysis.slip,
        analysis.slip_from
    );
    if let Some(o) = &analysis.orders {
        outln!(
            "orders      from the tachometer: largest line at order {:.3}; BPFO {:.4e}, BPFI {:.4e}, 2xBSF {:.4e}, median {:.4e}",
            o.peak_order,
            o.bpfo,
            o.bpfi,
            o.bsf2,
            o.median
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The squared envelope spectrum of an analysis, each line marked where
/// it was found, up to past the highest (2 x BSF or BPFI) line's second
/// harmonic.
fn envelope_figure(analysis: &Analysis, title: &str) -> PanelFigure {
    let top = analysis
        .lines
        .iter()
        .map(|(_, line, _)| line.found_hz)
        .fold(0.0, f64::max);
    let x_max = 2.2 * top;
    let points: Vec<(f64, f64)> = analysis
        .spectrum
        .iter()
        .enumerate()
        .map(|(k, &a)| (k as f64 * analysis.bin_width_hz, a))
        .skip(1)
        .take_while(|p| p.0 <= x_max)
        .collect();
    let mut panel = Panel::new(
        format!(
            "band {:.0}-{:.0} Hz{}; slip {:.4} from {}",
            analysis.band_hz.0,
            analysis.band_hz.1,
            analysis
                .band_kurtosis
                .map_or(String::new(), |k| format!(" (kurtogram, kurtosis {k:.1})")),
            analysis.slip,
            analysis.slip_from
        ),
        "frequency (Hz)",
        "squared envelope",
    );
    panel.x_range = Some((0.0, x_max));
    panel.lines.push(Line {
        label: String::new(),
        points,
        color: 7,
        secondary: false,
        width: 1,
    });
    panel.markers = analysis
        .lines
        .iter()
        .enumerate()
        .map(|(color, (name, line, ratio))| Marker {
            x: line.found_hz,
            label: format!(
                "{} {:.1} Hz ({ratio:.0}x)",
                if name == "bsf2" {
                    "2xBSF".to_string()
                } else {
                    name.to_uppercase()
                },
                line.found_hz
            ),
            color,
            dashed: false,
        })
        .collect();
    PanelFigure {
        title: format!("{title}: squared envelope spectrum"),
        grid: (1, 1),
        size: (900, 500),
        panels: vec![panel],
    }
}

/// `LOW-HIGH` in Hz, `0 <= LOW < HIGH`.
pub(crate) fn parse_band(text: &str) -> anyhow::Result<(f64, f64)> {
    let (low, high) = text
        .split_once('-')
        .context("--band-hz: write the band as LOW-HIGH in Hz, e.g. 2000-6000")?;
    let (low, high): (f64, f64) = (
        low.trim()
            .parse()
            .context("--band-hz: LOW is not a number")?,
        high.trim()
            .parse()
            .context("--band-hz: HIGH is not a number")?,
    );
    if !(low.is_finite() && high.is_finite() && 0.0 <= low && low < high) {
        bail!("--band-hz: need 0 <= LOW < HIGH, got {low}-{high}");
    }
    Ok((low, high))
}
