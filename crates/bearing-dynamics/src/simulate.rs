//! One simulation, end to end: static start, integration, sampling,
//! statistics and envelope spectrum (MODEL.md section 6).
//!
//! Only the one series that the envelope spectrum needs is kept whole, in
//! a buffer of the reusable [`Workspace`]. A case with measurement noise is
//! the exception: a signal-to-noise ratio is relative to the whole clean
//! record, so that record is kept and measured once it is complete
//! (`simulate_measured`).

use crate::case::{Case, CaseError, MeasurementNoise, ModelKind, SolverOptions};
use crate::contact::ContactStiffness;
use crate::integrate::{
    Dynamics, FastPath, InstructionSet, IntegrationError, Integrator, OdeSystem, Stretch,
    Tolerances, dopri5_stable_step, integrate, linearised_eigenvalues,
};
use crate::kinematics::FaultFrequencies;
use crate::model::{DOF, RigidRingModel, STATE_LEN, StepContext};
use crate::record::{
    AppliedNoise, ChannelTable, ENVELOPE_SERIES, SERIES_COUNT, Sample, SampleSink,
    SimulationReport, StaticSolution, series_index,
};
use crate::signal::{BlockStats, EnvelopeAnalyzer, EnvelopeSummary, summarize};
use crate::statics::{StaticError, solve_static};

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

/// The rigid-ring model as a first-order system in the deviation from
/// equilibrium.
pub struct DeviationSystem<'a> {
    pub model: &'a RigidRingModel,
    pub equilibrium: [f64; DOF],
}

impl DeviationSystem<'_> {
    /// Absolute positions, velocities and accelerations of a deviation state
    /// at a time `t` inside the integrator step `step`; `AVX2` as in
    /// [`FastPath::rhs_in`].
    #[inline(always)]
    pub fn evaluate<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        y: &[f64; STATE_LEN],
    ) -> ([f64; DOF], [f64; DOF], [f64; DOF]) {
        let q: [f64; DOF] = std::array::from_fn(|i| self.equilibrium[i] + y[i]);
        let v: [f64; DOF] = std::array::from_fn(|i| y[DOF + i]);
        let a = self.model.accelerations_with::<AVX2>(step, t, &q, &v);
        (q, v, a)
    }
}

impl DeviationSystem<'_> {
    /// The largest stable step, from the eigenvalues of the model linearised
    /// at its static equilibrium with the contact stiffened by
    /// [`CONTACT_STIFFENING`]: Hertz stiffness rises as `Q^(1/3)`, so a ball
    /// carrying several times its static load at a defect's exit stiffens
    /// its mode. The supports and the resonator are linear and need no such
    /// allowance; on the MODEL.md rigs the resonator's mode sets the limit.
    pub fn stable_step(&self) -> f64 {
        let stiffened = self.model.with_contact_stiffness_scaled(CONTACT_STIFFENING);
        let system = DeviationSystem {
            model: &stiffened,
            equilibrium: self.equilibrium,
        };
        RIGID_STABILITY_MARGIN * dopri5_stable_step(&linearised_eigenvalues(&system))
    }
}

/// Contact stiffening allowed for in [`DeviationSystem::stable_step`]: 1.5,
/// the stiffness of a ball under 3.4 times its load.
const CONTACT_STIFFENING: f64 = 1.5;

/// Fraction of the stiffened linearised limit a rigid-ring step may use.
const RIGID_STABILITY_MARGIN: f64 = 0.95;

impl OdeSystem<[f64; STATE_LEN]> for DeviationSystem<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; STATE_LEN], dydt: &mut [f64; STATE_LEN]) {
        let step = self.step_context(Stretch::MayTouchDefects, t);
        self.rhs_in::<false>(&step, t, y, dydt);
    }
}

impl Dynamics for DeviationSystem<'_> {
    type State = [f64; STATE_LEN];

    fn initial_state(&self) -> Self::State {
        [0.0; STATE_LEN]
    }

    fn absolute_tolerances(&self, solver: &SolverOptions) -> Self::State {
        let mut absolute = [solver.displacement_tolerance; STATE_LEN];
        absolute[DOF..].fill(solver.velocity_tolerance);
        absolute
    }

    fn max_step(&self) -> f64 {
        let model = self.model;
        let passage = model
            .defects()
            .iter()
            .map(|d| d.passage_time(model.shaft_speed(), model.cage_speed()))
            .fold(f64::INFINITY, f64::min);
        // Steps end on every defect edge (`next_event`), so no step can
        // jump a defect; half a passage only keeps a few steps inside it.
        (passage / 2.0).min(self.stable_step())
    }

    fn next_event(&self, t: f64) -> f64 {
        let model = self.model;
        crate::defect::next_kink_time_of(model.defects(), t, &model.orbit())
    }

    #[inline]
    fn sample(&self, t: f64, y: &Self::State, sample: &mut Sample) {
        let step = self.step_context(Stretch::MayTouchDefects, t);
        self.sample_in::<false>(&step, t, y, sample);
    }
}

impl FastPath for DeviationSystem<'_> {
    type Step = StepContext;

    fn step_context(&self, stretch: Stretch, t: f64) -> StepContext {
        self.model
            .step_context(t, stretch == Stretch::MayTouchDefects)
    }

    /// Between two events the defects are all empty or not throughout
    /// (every edge is an event), so one look at the middle tells.
    fn stretch(&self, t0: f64, t1: f64) -> Stretch {
        let model = self.model;
        if model.defects().is_empty() {
            return Stretch::Healthy;
        }
        if !t1.is_finite() {
            return Stretch::MayTouchDefects;
        }
        let middle = 0.5 * (t0 + t1);
        if model.any_ball_in_a_defect(middle) {
            Stretch::MayTouchDefects
        } else {
            Stretch::Healthy
        }
    }

    #[inline(always)]
    fn rhs_in<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        y: &Self::State,
        dydt: &mut Self::State,
    ) {
        let (_, v, a) = self.evaluate::<AVX2>(step, t, y);
        write_derivative::<AVX2>(dydt, &v, &a);
    }

    #[inline(always)]
    fn sample_in<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        y: &Self::State,
        sample: &mut Sample,
    ) {
        let (_, v, a) = self.evaluate::<AVX2>(step, t, y);
        for c in 0..DOF {
            sample.values[3 * c] = y[c];
            sample.values[3 * c + 1] = v[c];
            sample.values[3 * c + 2] = a[c];
        }
    }
}

/// `dydt = [v, a]`; `AVX2` as in [`FastPath::rhs_in`].
///
/// The integrator reads a derivative back four components a register; one
/// written a number at a time cannot be forwarded to those loads, which
/// then wait for the stores to land, once a stage. The AVX2 copy writes it
/// in registers of four.
#[inline(always)]
fn write_derivative<const AVX2: bool>(dydt: &mut [f64; STATE_LEN], v: &[f64; DOF], a: &[f64; DOF]) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is true only on a processor with AVX2 and FMA.
        return unsafe { write_derivative_avx2(dydt, v, a) };
    }
    dydt[..DOF].copy_from_slice(v);
    dydt[DOF..].copy_from_slice(a);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn write_derivative_avx2(dydt: &mut [f64; STATE_LEN], v: &[f64; DOF], a: &[f64; DOF]) {
    use std::arch::x86_64::*;
    const { assert!(STATE_LEN == 12 && DOF == 6) };
    let out = dydt.as_mut_ptr();
    // SAFETY: three stores of four into twelve.
    unsafe {
        _mm256_storeu_pd(out, _mm256_set_pd(v[3], v[2], v[1], v[0]));
        _mm256_storeu_pd(out.add(4), _mm256_set_pd(a[1], a[0], v[5], v[4]));
        _mm256_storeu_pd(out.add(8), _mm256_set_pd(a[5], a[4], a[3], a[2]));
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
            let system = DeviationSystem {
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
