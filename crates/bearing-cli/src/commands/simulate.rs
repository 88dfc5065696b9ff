//! `bearing simulate CASE`: one case, a readable summary or one JSON
//! object, and optionally its time series as Parquet.

use anyhow::Context;
use bearing_case::load_case;
use bearing_dynamics::{
    AppliedNoise, Channel, NoSink, Quantity, SampleSink, SimulationOptions, SimulationReport,
    Workspace, simulate,
};
use bearing_sweep::series::{SeriesRecorder, parse_series};
use bearing_table::{Stat, keys};
use serde_json::{Value, json};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// The case file (TOML or JSON; format in docs/case-format.md).
    case: PathBuf,
    /// Print exactly one JSON object on stdout, SI units.
    #[arg(long)]
    json: bool,
    /// Write the recorded time series to this Parquet file.
    #[arg(long, value_name = "FILE.parquet")]
    series: Option<PathBuf>,
    /// Series to write with --series, comma-separated (`pedestal_y`,
    /// `resonator_y_acceleration`, ...); all 18 by default.
    #[arg(long, value_delimiter = ',', requires = "series")]
    channels: Vec<String>,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let resolved = load_case(&args.case)?;
    let mut selected = Vec::new();
    for name in &args.channels {
        selected.extend(parse_series(name).with_context(|| {
            format!(
                "--channels: unknown series `{name}`; use a channel ({}) optionally followed by _displacement, _velocity or _acceleration",
                Channel::ALL.map(|c| c.name()).join(", ")
            )
        })?);
    }
    let mut recorder = args.series.as_ref().map(|_| SeriesRecorder::new(&selected));
    let sink: &mut dyn SampleSink = match recorder.as_mut() {
        Some(recorder) => recorder,
        None => &mut NoSink,
    };
    let start = Instant::now();
    let report = simulate(
        &resolved.case,
        SimulationOptions::default(),
        &mut Workspace::new(),
        sink,
    )
    .with_context(|| format!("{}: simulation failed", args.case.display()))?;
    let wall_s = start.elapsed().as_secs_f64();
    if let (Some(path), Some(recorder)) = (&args.series, &recorder) {
        let labels = serde_json::to_string(&resolved.labels)?;
        let case_json = serde_json::to_string(&resolved.user)?;
        recorder
            .write_parquet(
                path,
                &[
                    (keys::LABELS.into(), labels),
                    (keys::CASE.into(), case_json),
                    (keys::MODEL.into(), report.model.name().into()),
                    (keys::VERSION.into(), env!("CARGO_PKG_VERSION").into()),
                ],
            )
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&report_json(&report, wall_s))?);
    } else {
        print_summary(&args, &report, wall_s);
    }
    Ok(ExitCode::SUCCESS)
}

fn stats_json(report: &SimulationReport, channel: Channel) -> Value {
    let mut quantities = serde_json::Map::new();
    for quantity in Quantity::ALL {
        let s = report.channels.get(channel, quantity);
        let stats: serde_json::Map<String, Value> = Stat::ALL
            .into_iter()
            .map(|stat| (stat.name().to_string(), json!(stat.of(s))))
            .collect();
        quantities.insert(quantity.name().into(), Value::Object(stats));
    }
    Value::Object(quantities)
}

/// The `--json` object: SI units throughout.
pub fn report_json(report: &SimulationReport, wall_s: f64) -> Value {
    let f = &report.frequencies;
    let statics = &report.statics;
    let p = &statics.positions;
    let mut channels = serde_json::Map::new();
    for channel in [
        Channel::PedestalX,
        Channel::PedestalY,
        Channel::ShaftX,
        Channel::ShaftY,
        Channel::ShaftZ,
        Channel::ResonatorY,
    ] {
        channels.insert(channel.name().into(), stats_json(report, channel));
    }
    let e = &report.envelope;
    let mut object = json!({
        "model": report.model.name(),
        "frequencies_hz": {"shaft": f.shaft, "ftf": f.ftf, "bpfo": f.bpfo, "bpfi": f.bpfi, "bsf": f.bsf},
        "stiffness": {
            "inner": report.stiffness.inner,
            "outer": report.stiffness.outer,
            "combined": report.stiffness.combined,
        },
        "static": {
            "max_ball_load_n": statics.max_ball_load,
            // The inner ring (shaft) relative to the outer ring, docs/model.md's
            // (dx, dy, dz); absolute body positions follow.
            "shaft_displacement_m": statics.relative,
            "shaft_position_m": [p[0], p[1], p[2]],
            "pedestal_position_m": [p[3], p[4]],
            "resonator_position_m": p[5],
            "ball_loads_n": statics.ball_loads,
            "newton_iterations": statics.iterations,
        },
        "channels": channels,
        "envelope": {
            "signal": "resonator_y_acceleration",
            "band_hz": [report.envelope_band.0, report.envelope_band.1],
            "peak_frequency_hz": e.peak_frequency_hz,
            "median": e.median,
            "ftf": e.ftf,
            "bpfo": e.bpfo,
            "bpfi": e.bpfi,
            "bsf": e.bsf,
            "bsf2": e.bsf2,
        },
        "samples": report.sample_count,
        "solver": {
            "steps": report.solver.steps,
            "rejected_steps": report.solver.rejected_steps,
            "rhs_evals": report.solver.rhs_evals,
            "wall_s": wall_s,
        },
    });
    if let Some(noise) = &report.noise {
        object["noise"] = noise_json(noise);
    }
    without_negative_zeros(&mut object);
    object
}

/// Every `-0.0` in `value` written as `0.0`: a pure axial load's pedestal
/// position, `-F_y / k_p` with `F_y = 0`, is no displacement, and a reader
/// that compares text or signs should not see one.
fn without_negative_zeros(value: &mut Value) {
    match value {
        Value::Number(n) if n.as_f64().is_some_and(|x| x == 0.0 && x.is_sign_negative()) => {
            *value = json!(0.0);
        }
        Value::Array(items) => items.iter_mut().for_each(without_negative_zeros),
        Value::Object(fields) => fields.values_mut().for_each(without_negative_zeros),
        _ => {}
    }
}

/// `noise` {`seed`, `stream_key` (16 hex digits), `levels` {channel
/// {quantity: standard deviation, SI}}}: present only for a case with
/// `[noise]`.
fn noise_json(noise: &AppliedNoise) -> Value {
    let mut levels = serde_json::Map::new();
    for channel in Channel::ALL {
        let quantities: serde_json::Map<String, Value> = Quantity::ALL
            .into_iter()
            .map(|q| (q.name().to_string(), json!(noise.level(channel, q))))
            .collect();
        levels.insert(channel.name().into(), Value::Object(quantities));
    }
    json!({
        "seed": noise.seed,
        "stream_key": format!("{:016x}", noise.stream_key),
        "levels": levels,
    })
}

/// `x`, with a negative zero (a pure axial load's `-F_y / k_p`) printed as
/// `0` rather than `-0`.
fn positive_zero(x: f64) -> f64 {
    x + 0.0
}

fn print_summary(args: &Args, report: &SimulationReport, wall_s: f64) {
    let f = &report.frequencies;
    let k = &report.stiffness;
    let s = &report.statics;
    println!("case        {}", args.case.display());
    println!("model       {}", report.model.name());
    println!(
        "kinematics  f_s {:.4} Hz  FTF {:.4}  BPFO {:.4}  BPFI {:.4}  BSF {:.4} Hz",
        f.shaft, f.ftf, f.bpfo, f.bpfi, f.bsf
    );
    println!(
        "contact     K_i {:.5e}  K_o {:.5e}  K_n {:.5e} N/m^1.5",
        k.inner, k.outer, k.combined
    );
    println!(
        "static      max ball load {:.3} N; inner ring vs outer (dx, dy, dz) = ({:.4e}, {:.4e}, {:.4e}) m; pedestal y_p {:.4e} m",
        s.max_ball_load,
        positive_zero(s.relative[0]),
        positive_zero(s.relative[1]),
        positive_zero(s.relative[2]),
        positive_zero(s.positions[4])
    );
    println!(
        "\n{:<12} {:<13} {:>12} {:>12} {:>12} {:>7} {:>8}",
        "channel", "quantity", "peak", "rms", "p2p", "crest", "kurtosis"
    );
    for (channel, quantity, stats) in report.channels.iter() {
        println!(
            "{:<12} {:<13} {:>12.4e} {:>12.4e} {:>12.4e} {:>7.3} {:>8.3}   {}",
            channel.name(),
            quantity.name(),
            stats.peak,
            stats.rms,
            stats.p2p,
            stats.crest,
            stats.kurtosis,
            quantity.unit().replace("_per_", "/")
        );
    }
    if let Some(noise) = &report.noise {
        println!(
            "\nnoise       white Gaussian, seed {} (stream key {:016x}); standard deviation on pedestal_y: {:.3e} m, {:.3e} m/s, {:.3e} m/s^2 (all in the statistics above)",
            noise.seed,
            noise.stream_key,
            noise.level(Channel::PedestalY, Quantity::Displacement),
            noise.level(Channel::PedestalY, Quantity::Velocity),
            noise.level(Channel::PedestalY, Quantity::Acceleration),
        );
    }
    let e = &report.envelope;
    println!(
        "\nenvelope    resonator_y acceleration, band {:.0}-{:.0} Hz: largest line in 20-500 Hz at {:.2} Hz; median {:.4e}",
        report.envelope_band.0, report.envelope_band.1, e.peak_frequency_hz, e.median
    );
    println!(
        "            FTF {:.4e}  BPFO {:.4e}  BPFI {:.4e}  BSF {:.4e}  2xBSF {:.4e}  (m^2/s^4)",
        e.ftf, e.bpfo, e.bpfi, e.bsf, e.bsf2
    );
    println!(
        "solver      {} steps ({} rejected), {} rhs evaluations, {} samples, {:.3} s wall",
        report.solver.steps,
        report.solver.rejected_steps,
        report.solver.rhs_evals,
        report.sample_count,
        wall_s
    );
    if let Some(path) = &args.series {
        println!("series      {}", path.display());
    }
}
