//! One simulation, end to end, through one entry point, [`simulate`]:
//! the case checked, the static start of its model, the integration and
//! sampling, the statistics and the envelope spectrum (docs/model.md section 6).
//! Everything else in the crate is a part this assembles; nothing in it
//! calls back here.
//!
//! Only the one series that the envelope spectrum needs is kept whole, in
//! a buffer of the reusable [`Workspace`]. A case with measurement noise or
//! an acquisition chain is the exception: a signal-to-noise ratio is
//! relative to the whole clean record, and the chain's filters run over
//! whole series, so that record is kept and measured once it is complete
//! (`simulate_measured`).

use crate::ball_resolved::{
    BallResolvedIntegrator, BallResolvedModel, BallResolvedOptions, BallResolvedSystem,
};
use crate::case::{Case, CaseError, ModelKind, Recording};
use crate::contact::ContactStiffness;
use crate::integrate::{
    InstructionSet, Integrated, IntegrationError, Integrator, Plain, integrate,
    integrate_linearly_implicit,
};
use crate::record::{
    AppliedNoise, BAND_SERIES, ChannelTable, ENVELOPE_SERIES, SERIES_COUNT, Sample, SampleSink,
    SimulationReport, SolverStats, StaticSolution, series_index,
};
use crate::rigid_ring::{RigidRingModel, RigidRingSystem, StaticError, solve_static};
use crate::signal::{
    BandAnalyzer, BandRms, BlockStats, EnvelopeAnalyzer, EnvelopeSummary, ISO_15242_BANDS_HZ,
    OrderSummary, fault_orders, orders_of_envelope, summarize, summarize_orders,
};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    #[error("invalid case: {0}")]
    InvalidCase(#[from] CaseError),
    #[error(transparent)]
    Static(#[from] StaticError),
    #[error(transparent)]
    Integration(#[from] IntegrationError),
}

/// Buffers reused from one simulation to the next by a worker, and the
/// instruction set its simulations run on.
pub struct Workspace {
    envelope: Option<EnvelopeAnalyzer>,
    envelope_signal: Vec<f64>,
    envelope_spectrum: Vec<f64>,
    envelope_bin_width: f64,
    /// The samples of a record that gets measurement noise.
    noisy_samples: Vec<Sample>,
    /// The band rms's transform, and the series it is taken of.
    bands: Option<BandAnalyzer>,
    band_signal: Vec<f64>,
    instruction_set: InstructionSet,
}

impl Default for Workspace {
    fn default() -> Self {
        Self {
            envelope: None,
            envelope_signal: Vec::new(),
            envelope_spectrum: Vec::new(),
            envelope_bin_width: 0.0,
            noisy_samples: Vec::new(),
            bands: None,
            band_signal: Vec::new(),
            instruction_set: InstructionSet::detected(),
        }
    }
}

impl Workspace {
    /// Empty buffers, and the fastest instruction set this processor runs.
    pub fn new() -> Self {
        Self::default()
    }

    /// The same workspace running on `instruction_set`, or on the baseline
    /// where this processor lacks it (benchmarks and the tests that compare
    /// the two).
    pub fn with_instruction_set(mut self, instruction_set: InstructionSet) -> Self {
        self.instruction_set = if instruction_set.is_available() {
            instruction_set
        } else {
            InstructionSet::Baseline
        };
        self
    }

    /// The instruction set this workspace's simulations run on.
    pub fn instruction_set(&self) -> InstructionSet {
        self.instruction_set
    }

    /// The squared envelope spectrum of the last simulation (amplitude per
    /// bin, bin `k` at `k * bin_width` Hz) and its bin width (Hz).
    pub fn envelope_spectrum(&self) -> (&[f64], f64) {
        (&self.envelope_spectrum, self.envelope_bin_width)
    }

    fn analyzer(&mut self, len: usize, sample_rate: f64) -> &mut EnvelopeAnalyzer {
        let reusable = self
            .envelope
            .as_ref()
            .is_some_and(|a| a.len() == len && a.bin_width_hz() == sample_rate / len as f64);
        if !reusable {
            self.envelope = Some(EnvelopeAnalyzer::new(len, sample_rate));
        }
        self.envelope.as_mut().expect("analyzer just set")
    }
}

/// Passes every sample on to `inner` and keeps [`BAND_SERIES`].
struct KeepBandSeries<'a> {
    inner: &'a mut dyn SampleSink,
    kept: &'a mut Vec<f64>,
}

impl SampleSink for KeepBandSeries<'_> {
    fn record(&mut self, index: usize, t: f64, sample: &Sample) {
        self.kept
            .push(sample.values[series_index(BAND_SERIES.0, BAND_SERIES.1)]);
        self.inner.record(index, t, sample);
    }
}

/// The rms of the workspace's band series in the case's bands, the ISO
/// 15242 ones unless it lists its own.
fn velocity_bands(case: &Case, workspace: &mut Workspace) -> Vec<BandRms> {
    let len = workspace.band_signal.len();
    let rate = case.recording.sample_rate;
    let reusable = workspace
        .bands
        .as_ref()
        .is_some_and(|a| a.len() == len && a.sample_rate_hz() == rate);
    if !reusable {
        workspace.bands = Some(BandAnalyzer::new(len, rate));
    }
    let analyzer = workspace.bands.as_mut().expect("analyzer just set");
    let bands: &[[f64; 2]] = if case.velocity_bands.is_empty() {
        &ISO_15242_BANDS_HZ
    } else {
        &case.velocity_bands
    };
    analyzer.band_rms(&workspace.band_signal, bands)
}

/// How a case is simulated, beyond what the case itself says.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimulationOptions {
    /// How the equations of motion are integrated: the adaptive
    /// Dormand-Prince path unless a reference run asks for fixed-step RK4.
    pub integrator: Integrator,
    /// The ball-resolved model's parameters that the case format does not
    /// carry; used when the case's model is `ball-resolved`.
    pub ball_resolved: BallResolvedOptions,
}

/// Runs one case: validates it, finds the static equilibrium of its model,
/// integrates, and returns the statistics; every sample also goes to
/// `sink`. `workspace` carries buffers and FFT plans from one call to the
/// next.
pub fn simulate(
    case: &Case,
    options: SimulationOptions,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    case.validate()?;
    let resolved;
    let case = if case.surface.roughness.is_empty() {
        case
    } else {
        resolved = with_roughness_resolved(case)?;
        &resolved
    };
    if case.noise.is_none() && case.acquisition.is_none() {
        simulate_clean(case, options, workspace, sink)
    } else {
        simulate_measured(case, options, workspace, sink)
    }
}

/// The record as integrated, streamed to the statistics and the sink.
fn simulate_clean(
    case: &Case,
    options: SimulationOptions,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    let mut band_signal = std::mem::take(&mut workspace.band_signal);
    band_signal.clear();
    let integrated = integrate_model(
        case,
        case.recording,
        options,
        workspace,
        &mut KeepBandSeries {
            inner: sink,
            kept: &mut band_signal,
        },
    );
    workspace.band_signal = band_signal;
    let (statics, integrated) = integrated?;
    Ok(analysed(
        case,
        statics,
        integrated.channels,
        integrated.solver,
        workspace,
    ))
}

/// Integrates `case`'s model from its static equilibrium, sampled on
/// `recording`: every sample to `sink`, the envelope's series into the
/// workspace.
fn integrate_model(
    case: &Case,
    recording: Recording,
    options: SimulationOptions,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<(StaticSolution, Integrated), SimulationError> {
    let (integrator, instruction_set) = (options.integrator, workspace.instruction_set);
    let signal = &mut workspace.envelope_signal;
    match case.model {
        ModelKind::RigidRing6Dof => {
            let model = RigidRingModel::new(case);
            let statics = solve_static(&model)?;
            let system = RigidRingSystem {
                model: &model,
                equilibrium: statics.positions,
            };
            let integrated = integrate(
                &system,
                case,
                recording,
                integrator,
                instruction_set,
                sink,
                signal,
            )?;
            Ok((statics, integrated))
        }
        ModelKind::BallResolved => {
            let model = BallResolvedModel::new(case, options.ball_resolved);
            let statics = model.solve_static()?;
            let system = BallResolvedSystem::new(&model, &statics);
            let linearly_implicit = integrator == Integrator::Adaptive
                && options.ball_resolved.integrator == BallResolvedIntegrator::LinearlyImplicit;
            let integrated = if linearly_implicit {
                integrate_linearly_implicit(
                    &Plain(&system),
                    case,
                    recording,
                    system.passage_step(),
                    instruction_set,
                    sink,
                    signal,
                )?
                .0
            } else {
                integrate(
                    &Plain(&system),
                    case,
                    recording,
                    integrator,
                    instruction_set,
                    sink,
                    signal,
                )?
            };
            Ok((statics.solution, integrated))
        }
    }
}

/// `case` with its roughness made waviness harmonics (docs/model.md
/// section 9), cut at the contact width of the most loaded ball of the
/// rigid-ring model's static equilibrium (the perfect bearing's, the start
/// of both models).
pub fn with_roughness_resolved(case: &Case) -> Result<Case, StaticError> {
    let statics = solve_static(&RigidRingModel::new(case))?;
    Ok(Case {
        surface: case
            .surface
            .with_roughness_resolved(&case.geometry, statics.max_ball_load),
        ..case.clone()
    })
}

/// Keeps every sample, for a chain or noise that needs the whole record.
struct KeepSamples<'a>(&'a mut Vec<Sample>);

impl SampleSink for KeepSamples<'_> {
    fn record(&mut self, _index: usize, _t: f64, sample: &Sample) {
        self.0.push(*sample);
    }
}

/// The record as a rig measures it: integrated and kept whole, on the
/// acquisition chain's internal record when the case has one, then passed
/// through the chain (`crate::signal::acquisition`), then given the
/// measurement noise (its level relative to a series needs the whole
/// series); the statistics, the envelope and the sink's samples are those
/// of the result. Costs the internal record's samples in memory (144
/// bytes a sample) and a pass over them per filter.
fn simulate_measured(
    case: &Case,
    options: SimulationOptions,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    let recording = case.recording;
    let internal = case
        .acquisition
        .map(|chain| chain.internal_record(&recording));
    let sampled = internal.map_or(recording, |i| i.recording);
    let mut samples = std::mem::take(&mut workspace.noisy_samples);
    samples.clear();
    samples.reserve(sampled.sample_count());
    let integrated = integrate_model(
        case,
        sampled,
        options,
        workspace,
        &mut KeepSamples(&mut samples),
    );
    let (statics, integrated) = match integrated {
        Ok(done) => done,
        Err(e) => {
            workspace.noisy_samples = samples;
            return Err(e);
        }
    };
    if let (Some(chain), Some(internal)) = (case.acquisition, internal) {
        samples = chain.apply(
            &samples,
            internal.first,
            recording.sample_count(),
            internal.recording.sample_rate,
        );
    }
    let noise = case.noise.map(|noise| {
        let levels = crate::noise::noise_levels(&noise.level, &samples);
        let stream_key = crate::noise::stream_key(case);
        crate::noise::add_noise(&mut samples, &levels, stream_key);
        AppliedNoise {
            seed: noise.seed,
            stream_key,
            levels,
        }
    });

    let envelope_series = series_index(ENVELOPE_SERIES.0, ENVELOPE_SERIES.1);
    let band_series = series_index(BAND_SERIES.0, BAND_SERIES.1);
    let mut stats = BlockStats::<SERIES_COUNT>::new();
    workspace.envelope_signal.clear();
    workspace.band_signal.clear();
    for (k, sample) in samples.iter().enumerate() {
        stats.push(&sample.values);
        workspace
            .envelope_signal
            .push(sample.values[envelope_series]);
        workspace.band_signal.push(sample.values[band_series]);
        sink.record(k, recording.sample_time(k), sample);
    }
    let channels = ChannelTable {
        stats: stats.summaries(),
    };
    let mut report = analysed(case, statics, channels, integrated.solver, workspace);
    report.noise = noise;
    workspace.noisy_samples = samples;
    Ok(report)
}

/// The squared envelope spectrum of the workspace's envelope signal, kept
/// in the workspace, and its summary; and the summary of its order
/// spectrum (`crate::signal::orders`).
fn envelope_of_signal(case: &Case, workspace: &mut Workspace) -> (EnvelopeSummary, OrderSummary) {
    let recording = case.recording;
    let frequencies = case.frequencies();
    let signal = std::mem::take(&mut workspace.envelope_signal);
    let mut kept = std::mem::take(&mut workspace.envelope_spectrum);
    let analyzer = workspace.analyzer(signal.len(), recording.sample_rate);
    let bin_width = analyzer.bin_width_hz();
    let band = case.envelope_band();
    let motion = case.shaft_motion();
    let orders_of_faults = case.slipped(fault_orders(&case.geometry));
    let orders = if motion.is_constant() {
        let spectrum = analyzer.squared_envelope_spectrum(&signal, band);
        kept.clear();
        kept.extend_from_slice(spectrum);
        // Angle and time are proportional: the order spectrum is this
        // spectrum on an axis divided by f_s (section 10), not formed again
        // (three more FFTs a case).
        summarize_orders(
            &kept,
            bin_width / frequencies.shaft,
            &orders_of_faults,
            frequencies.shaft,
        )
    } else {
        // The squared envelope is formed once for both spectra: its
        // spectrum in Hz is what `squared_envelope_spectrum` computes, the
        // same operations in the same order.
        let mut squared = Vec::new();
        analyzer.squared_envelope(&signal, band, &mut squared);
        kept = analyzer.spectrum_of_envelope_like(&squared);
        let (orders, order_width) =
            orders_of_envelope(analyzer, &squared, recording.settle_time, &motion);
        summarize_orders(&orders, order_width, &orders_of_faults, frequencies.shaft)
    };
    let envelope = summarize(&kept, bin_width, &frequencies);
    workspace.envelope_spectrum = kept;
    workspace.envelope_bin_width = bin_width;
    workspace.envelope_signal = signal;
    (envelope, orders)
}

/// The report of a record whose statistics are `channels` and whose
/// envelope and band series are in the workspace: the envelope spectrum,
/// the orders and the bands taken of them.
fn analysed(
    case: &Case,
    statics: StaticSolution,
    channels: ChannelTable,
    solver: SolverStats,
    workspace: &mut Workspace,
) -> SimulationReport {
    let (envelope, orders) = envelope_of_signal(case, workspace);
    let velocity_bands = velocity_bands(case, workspace);
    SimulationReport {
        model: case.model,
        stiffness: ContactStiffness::new(&case.geometry),
        statics,
        channels,
        envelope,
        orders,
        envelope_band: case.envelope_band(),
        frequencies: case.frequencies(),
        fault_orders: case.slipped(fault_orders(&case.geometry)),
        constant_speed: case.speed_profile.is_none(),
        slipped: case.is_slipping(),
        sample_count: case.recording.sample_count(),
        velocity_bands,
        solver,
        noise: None,
        acquisition: case.acquisition.map(|chain| chain.applied(&case.recording)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::NoSink;

    fn run(case: &Case) -> SimulationReport {
        simulate(
            case,
            SimulationOptions::default(),
            &mut Workspace::new(),
            &mut NoSink,
        )
        .expect("simulates")
    }

    /// Issue 22: a case's own bands replace the ISO 15242 ones in the
    /// report, and one band over the whole spectrum is the series' rms.
    #[test]
    fn a_case_s_own_velocity_bands_are_reported() {
        let mut case = Case::cwru_6205_outer();
        case.recording.record_time = 0.1;
        let iso = run(&case);
        let bands: Vec<[f64; 2]> = iso
            .velocity_bands
            .iter()
            .map(|b| [b.low_hz, b.high_hz])
            .collect();
        assert_eq!(bands, ISO_15242_BANDS_HZ);
        let nyquist = case.recording.sample_rate / 2.0;
        case.velocity_bands = vec![[300.0, 1800.0], [0.0, nyquist]];
        let own = run(&case);
        assert_eq!(own.velocity_bands.len(), 2);
        assert_eq!(own.velocity_bands[0], iso.velocity_bands[1]);
        let rms = own.channels.get(BAND_SERIES.0, BAND_SERIES.1).rms;
        let whole = own.velocity_bands[1].rms;
        // All but the Nyquist bin, which holds next to nothing.
        assert!((whole / rms - 1.0).abs() < 1e-6, "{whole:e} vs {rms:e}");
    }

    /// Issue 27: on a 1000 to 2000 rpm ramp the order envelope's largest
    /// line is a BPFO harmonic, within one order bin, and stands 10 times
    /// above the median.
    #[test]
    fn a_ramp_outer_pit_shows_bpfo_in_orders() {
        let case = Case::cwru_6205_outer_ramp();
        let report = run(&case);
        let orders = report.orders;
        let bpfo = report.fault_orders.bpfo;
        let harmonic = (orders.peak_order / bpfo).round().max(1.0);
        assert!(
            (orders.peak_order - harmonic * bpfo).abs() <= orders.bin_width_orders,
            "peak at order {}, BPFO {bpfo}",
            orders.peak_order
        );
        assert!(
            orders.bpfo >= 10.0 * orders.median,
            "BPFO line {} against median {}",
            orders.bpfo,
            orders.median
        );
        // The frequencies in Hz are at the record's mean speed, 1500 rpm.
        assert!((report.frequencies.shaft - 25.0).abs() < 1e-9);
        assert!(!report.constant_speed);
    }

    /// At a constant speed, angle and time are proportional: the order
    /// envelope is the Hz envelope with its axis divided by `f_s`.
    #[test]
    fn at_a_constant_speed_orders_and_hz_agree() {
        let case = Case::cwru_6205_outer();
        let report = run(&case);
        let (e, o, f) = (&report.envelope, &report.orders, &report.frequencies);
        let tolerance = 1e-9 * e.bpfo.max(e.median);
        for (hz, order) in [
            (e.median, o.median),
            (e.ftf, o.ftf),
            (e.bpfo, o.bpfo),
            (e.bpfi, o.bpfi),
            (e.bsf, o.bsf),
            (e.bsf2, o.bsf2),
        ] {
            assert!((hz - order).abs() <= tolerance, "{hz} Hz vs {order} orders");
        }
        assert!((o.peak_order * f.shaft - e.peak_frequency_hz).abs() < 1e-6);
        assert!((report.fault_orders.bpfo * f.shaft - f.bpfo).abs() < 1e-9);
    }

    /// Issue 27: with a mean slip of 2 % the envelope's line near BPFO sits
    /// at 0.98 times the kinematic BPFO, within one bin, in both models;
    /// the report says its frequencies are the slipped ones.
    #[test]
    fn a_mean_slip_moves_the_bpfo_line() {
        for model in [ModelKind::RigidRing6Dof, ModelKind::BallResolved] {
            // Two seconds: bins of 0.5 Hz, a 2 % shift of BPFO four of them.
            let mut kinematic = Case {
                model,
                ..Case::cwru_6205_outer()
            };
            kinematic.recording.record_time = 2.0;
            let case = Case {
                slip: Some(crate::slip::Slip {
                    mean: 0.02,
                    cage_std: 0.0,
                    correlation_time: 0.01,
                    ball_jitter: 0.0,
                    seed: 0,
                }),
                ..kinematic.clone()
            };
            let bpfo = kinematic.frequencies().bpfo;
            let mut workspace = Workspace::new();
            let report = simulate(
                &case,
                SimulationOptions::default(),
                &mut workspace,
                &mut NoSink,
            )
            .expect("simulates");
            let (spectrum, width) = (&workspace.envelope_spectrum, workspace.envelope_bin_width);
            // The largest bin within 5 % of the kinematic BPFO.
            let bins = ((0.95 * bpfo / width) as usize)..((1.05 * bpfo / width) as usize);
            let peak = bins
                .max_by(|&a, &b| spectrum[a].total_cmp(&spectrum[b]))
                .expect("bins");
            let line = peak as f64 * width;
            assert!(
                (line - 0.98 * bpfo).abs() <= width,
                "{model:?}: line at {line} Hz, 0.98 BPFO {} Hz, bins of {width} Hz",
                0.98 * bpfo
            );
            // Two bins or more from the kinematic line: the test tells them apart.
            assert!(0.02 * bpfo > 2.0 * width);
            assert!(report.slipped);
            assert!((report.frequencies.bpfo - 0.98 * bpfo).abs() < 1e-9);
            assert!((report.envelope.peak_frequency_hz / report.frequencies.bpfo).round() >= 1.0);
        }
    }

    /// Issue 27: with 1 % slip, a fluctuating cage and jittering balls, the
    /// squared envelope spectrum still peaks in the slipped BPFO's harmonic
    /// family, within a bin per harmonic; two seeds give different records,
    /// each the same when run again.
    #[test]
    fn a_slipping_bearing_keeps_its_bpfo_family_and_its_seed() {
        let case = Case::cwru_6205_outer_slipping(1);
        let report = run(&case);
        let (e, f) = (&report.envelope, &report.frequencies);
        let harmonic = (e.peak_frequency_hz / f.bpfo).round().max(1.0);
        let width = 1.0 / case.recording.record_time;
        assert!(
            (e.peak_frequency_hz - harmonic * f.bpfo).abs() <= harmonic * width,
            "peak at {} Hz, slipped BPFO {} Hz",
            e.peak_frequency_hz,
            f.bpfo
        );
        assert!(
            e.bpfo >= 10.0 * e.median,
            "BPFO {} median {}",
            e.bpfo,
            e.median
        );
        assert_eq!(run(&case).channels, report.channels);
        let other = run(&Case::cwru_6205_outer_slipping(2));
        assert_ne!(other.channels, report.channels);
        let plain = run(&Case::cwru_6205_outer());
        assert_ne!(plain.channels, report.channels);
        assert!(!plain.slipped);
    }
}
