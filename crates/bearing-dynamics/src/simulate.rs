//! One simulation, end to end: static start, integration, sampling,
//! statistics and envelope spectrum (MODEL.md section 6).
//!
//! Only the one series that the envelope spectrum needs is kept whole, in
//! a buffer of the reusable [`Workspace`]. A case with measurement noise is
//! the exception: a signal-to-noise ratio is relative to the whole clean
//! record, so that record is kept and measured once it is complete
//! (`simulate_measured`).

use crate::case::{Case, CaseError, MeasurementNoise, ModelKind};
use crate::contact::ContactStiffness;
use crate::integrate::{
    FastPath, InstructionSet, IntegrationError, Integrator, Tolerances, integrate,
};
use crate::kinematics::FaultFrequencies;
use crate::record::{
    AppliedNoise, ChannelTable, ENVELOPE_SERIES, SERIES_COUNT, Sample, SampleSink,
    SimulationReport, StaticSolution, series_index,
};
use crate::rigid_ring::{RigidRingModel, RigidRingSystem, StaticError, solve_static};
use crate::signal::{BlockStats, EnvelopeAnalyzer, EnvelopeSummary, summarize};
use crate::supports::{DOF, STATE_LEN};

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

/// The rigid-ring model's tolerances for a case.
pub fn tolerances(case: &Case) -> Tolerances<[f64; STATE_LEN]> {
    let mut absolute = [case.solver.displacement_tolerance; STATE_LEN];
    absolute[DOF..].fill(case.solver.velocity_tolerance);
    Tolerances {
        relative: case.solver.relative_tolerance,
        absolute,
    }
}

/// Runs one case: validates it, finds the static equilibrium, integrates,
/// and returns the statistics; every sample also goes to `sink`.
pub fn simulate(
    case: &Case,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    simulate_using(case, Integrator::Adaptive, workspace, sink)
}

/// [`simulate`] with a chosen integrator.
pub fn simulate_using(
    case: &Case,
    integrator: Integrator,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    case.validate()?;
    match case.noise {
        None => simulate_clean(case, integrator, workspace, sink),
        Some(noise) => simulate_measured(case, noise, integrator, workspace, sink),
    }
}

/// The record as integrated, streamed to the statistics and the sink.
fn simulate_clean(
    case: &Case,
    integrator: Integrator,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    match case.model {
        ModelKind::RigidRing6Dof => {
            let model = RigidRingModel::new(case);
            let statics = solve_static(&model)?;
            let system = RigidRingSystem {
                model: &model,
                equilibrium: statics.positions,
            };
            integrate_and_report(&system, statics, case, integrator, workspace, sink)
        }
        ModelKind::BallResolved => crate::ball_resolved::simulate_using(
            case,
            crate::ball_resolved::BallResolvedOptions::default(),
            integrator,
            workspace,
            sink,
        ),
    }
}

/// Keeps every sample, for noise that needs the whole clean record.
struct KeepSamples<'a>(&'a mut Vec<Sample>);

impl SampleSink for KeepSamples<'_> {
    fn record(&mut self, _index: usize, _t: f64, sample: &Sample) {
        self.0.push(*sample);
    }
}

/// The record with measurement noise: integrated clean and kept (the level
/// of a signal-to-noise ratio needs each series' whole vibration), then the
/// noise added, and the statistics, the envelope and the sink's samples
/// taken from the noisy record. Costs the record's samples in memory
/// (144 bytes a sample) and a second pass over them.
fn simulate_measured(
    case: &Case,
    noise: MeasurementNoise,
    integrator: Integrator,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    let mut samples = std::mem::take(&mut workspace.noisy_samples);
    samples.clear();
    samples.reserve(case.recording.sample_count());
    let clean = simulate_clean(case, integrator, workspace, &mut KeepSamples(&mut samples));
    let mut report = match clean {
        Ok(report) => report,
        Err(e) => {
            workspace.noisy_samples = samples;
            return Err(e);
        }
    };
    let levels = crate::noise::noise_levels(&noise.level, &samples);
    let stream_key = crate::noise::stream_key(case);
    crate::noise::add_noise(&mut samples, &levels, stream_key);

    let recording = case.recording;
    let envelope_series = series_index(ENVELOPE_SERIES.0, ENVELOPE_SERIES.1);
    let mut stats = BlockStats::<SERIES_COUNT>::new();
    workspace.envelope_signal.clear();
    for (k, sample) in samples.iter().enumerate() {
        stats.push(&sample.values);
        workspace
            .envelope_signal
            .push(sample.values[envelope_series]);
        sink.record(k, recording.sample_time(k), sample);
    }
    report.channels = ChannelTable {
        stats: stats.summaries(),
    };
    report.envelope = envelope_of_signal(case, workspace);
    report.noise = Some(AppliedNoise {
        seed: noise.seed,
        stream_key,
        levels,
    });
    workspace.noisy_samples = samples;
    Ok(report)
}

/// The squared envelope spectrum of the workspace's envelope signal, kept
/// in the workspace, and its summary.
fn envelope_of_signal(case: &Case, workspace: &mut Workspace) -> EnvelopeSummary {
    let recording = case.recording;
    let frequencies = FaultFrequencies::new(&case.geometry, case.operating.shaft_speed);
    let signal = std::mem::take(&mut workspace.envelope_signal);
    let mut kept = std::mem::take(&mut workspace.envelope_spectrum);
    let analyzer = workspace.analyzer(signal.len(), recording.sample_rate);
    let bin_width = analyzer.bin_width_hz();
    let spectrum = analyzer.squared_envelope_spectrum(&signal, case.envelope_band());
    let envelope = summarize(spectrum, bin_width, &frequencies);
    kept.clear();
    kept.extend_from_slice(spectrum);
    workspace.envelope_spectrum = kept;
    workspace.envelope_bin_width = bin_width;
    workspace.envelope_signal = signal;
    envelope
}

/// Integrates a model from its static equilibrium `statics`, samples it,
/// and reduces the samples to statistics and the envelope spectrum.
pub(crate) fn integrate_and_report<D: FastPath>(
    dynamics: &D,
    statics: StaticSolution,
    case: &Case,
    integrator: Integrator,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    let integrated = integrate(
        dynamics,
        case,
        integrator,
        workspace.instruction_set,
        sink,
        &mut workspace.envelope_signal,
    )?;
    let envelope = envelope_of_signal(case, workspace);
    Ok(SimulationReport {
        model: case.model,
        stiffness: ContactStiffness::new(&case.geometry),
        statics,
        channels: integrated.channels,
        envelope,
        envelope_band: case.envelope_band(),
        frequencies: FaultFrequencies::new(&case.geometry, case.operating.shaft_speed),
        sample_count: case.recording.sample_count(),
        solver: integrated.solver,
        noise: None,
    })
}
