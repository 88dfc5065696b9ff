//! One simulation, end to end: static start, integration, sampling,
//! statistics and envelope spectrum (MODEL.md section 6).
//!
//! The integrator works on the deviation from the static equilibrium, not
//! on absolute positions: the vibration is many orders of magnitude smaller
//! than the static deflection, and a relative tolerance on the deviation is
//! a tolerance on the vibration itself. Samples are produced one at a time
//! from the dense output and pushed to the statistics and to the caller's
//! [`SampleSink`]; only the one channel that the envelope spectrum needs is
//! kept, in a buffer of the reusable [`Workspace`]. A case with measurement
//! noise is the exception: a signal-to-noise ratio is relative to the whole
//! clean record, so that record is kept and measured once it is complete
//! (`simulate_measured`).

use crate::case::{Case, CaseError, MeasurementNoise, ModelKind, SolverOptions};
use crate::contact::ContactStiffness;
use crate::defect::EVENT_RESOLUTION;
use crate::kinematics::FaultFrequencies;
use crate::model::{DOF, RigidRingModel, STATE_LEN, StepContext};
use crate::ode::{
    Dopri5, OdeError, OdeStats, OdeSystem, StateVector, StepLimits, Tolerances, dopri5_stable_step,
    rk4_step,
};
use crate::record::{
    AppliedNoise, Channel, ChannelTable, ENVELOPE_SERIES, SERIES_COUNT, Sample, SampleSink,
    SimulationReport, SolverStats, StaticSolution, series_index,
};
use crate::signal::{BlockStats, EnvelopeAnalyzer, EnvelopeSummary, summarize};
use crate::statics::{StaticError, solve_static};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    #[error("invalid case: {0}")]
    InvalidCase(#[from] CaseError),
    #[error(transparent)]
    Static(#[from] StaticError),
    #[error("integration failed: {0}")]
    Integration(#[from] OdeError),
    #[error(
        "diverged at t = {time:.6e} s: {coordinate} moved {displacement:.3e} m from equilibrium"
    )]
    Diverged {
        time: f64,
        coordinate: &'static str,
        displacement: f64,
    },
}

/// The machine code a simulation's integration loop runs as. The loop
/// (stepper, right-hand side, sampling, statistics) is compiled twice, for
/// the x86-64 baseline and for AVX2 with FMA, and the second is taken where
/// the processor has both: four balls to a register in the contact kernel
/// instead of two. The AVX2 copy's contact kernel is written out in AVX2
/// intrinsics (`RigidRingModel::contact_forces_with`): left to the
/// vectoriser, its aligned-grooves kernel came out scalar. The arithmetic
/// is the same operation for operation (nothing is fused or reordered:
/// Rust contracts no `a * b + c` into an FMA by itself, and the
/// intrinsics add the lanes in the portable kernel's order), so both give
/// the same results bit for bit; the tests hold them to that.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstructionSet {
    /// The target's baseline: SSE2 on x86-64, which every x86-64 processor
    /// runs; the only set on other targets.
    Baseline,
    /// AVX2 and FMA (x86-64-v3: Intel since 2013, AMD since 2015).
    Avx2Fma,
}

impl InstructionSet {
    /// The fastest set this processor runs.
    pub fn detected() -> Self {
        if Self::Avx2Fma.is_available() {
            Self::Avx2Fma
        } else {
            Self::Baseline
        }
    }

    /// Whether this processor runs the set.
    pub fn is_available(self) -> bool {
        match self {
            Self::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2Fma => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            Self::Avx2Fma => false,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Avx2Fma => "avx2+fma",
        }
    }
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

/// A model ready to integrate: what [`simulate`] needs of it. The state is
/// positions (deviations from the static equilibrium) then velocities, and
/// its first [`DOF`] positions and velocities are the recorded bodies in
/// [`Channel`] order.
pub trait Dynamics: OdeSystem<Self::State> {
    type State: StateVector;
    /// The state at `t = 0`: the static equilibrium, at rest.
    fn initial_state(&self) -> Self::State;
    /// Absolute tolerances per state component.
    fn absolute_tolerances(&self, solver: &SolverOptions) -> Self::State;
    /// The model's own step limit (defect passages, stability).
    fn max_step(&self) -> f64;
    /// The first time after `t` at which the right-hand side is not smooth
    /// (a ball reaching a defect's edge): the adaptive integrator ends a
    /// step there. `INFINITY` for none.
    fn next_event(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    /// The recorded channels of state `y` at time `t`: every value of
    /// `sample`, which arrives holding an earlier sample's.
    fn sample(&self, t: f64, y: &Self::State, sample: &mut Sample);
    /// What the right-hand side has to look at between `t0` and `t1`, two
    /// successive events ([`Self::next_event`]): a model that can tell that
    /// no ball is in any defect there answers [`Stretch::Healthy`].
    fn stretch(&self, _t0: f64, _t1: f64) -> Stretch {
        Stretch::MayTouchDefects
    }
    /// What the evaluations of one integrator step share, worked out once
    /// at its start.
    type Step: Copy;
    /// The [`Self::Step`] of a step that starts at `t` inside a stretch of
    /// kind `stretch`.
    fn step_context(&self, stretch: Stretch, t: f64) -> Self::Step;
    /// The right-hand side at a time `t` inside the step `step`. `AVX2`
    /// true: the caller runs on a processor with AVX2 and FMA, and the
    /// model may take code written out for them (with the same results).
    #[inline]
    fn rhs_in<const AVX2: bool>(
        &self,
        _step: &Self::Step,
        t: f64,
        y: &Self::State,
        dydt: &mut Self::State,
    ) {
        self.rhs(t, y, dydt);
    }
    /// [`Self::sample`] at a time `t` inside the step `step`; `AVX2` as in
    /// [`Self::rhs_in`].
    #[inline]
    fn sample_in<const AVX2: bool>(
        &self,
        _step: &Self::Step,
        t: f64,
        y: &Self::State,
        sample: &mut Sample,
    ) {
        self.sample(t, y, sample);
    }
}

/// The stretch of time between two events, as the right-hand side sees it.
///
/// Steps end on every defect edge, so a step lies wholly inside a defect
/// passage or wholly between two: between passages no ball is in a defect,
/// and the evaluations there need not ask each defect (most of a run's
/// evaluations are there). The answer is the same: the defect check would
/// find every defect empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stretch {
    /// A ball may be in a defect: every defect is checked.
    MayTouchDefects,
    /// No ball is in any defect: the healthy bearing's contact forces.
    Healthy,
}

/// A model seen inside one integrator step, as the integrator's system;
/// `AVX2` as in [`Dynamics::rhs_in`].
struct InStep<'d, D: Dynamics, const AVX2: bool> {
    dynamics: &'d D,
    step: D::Step,
}

impl<D: Dynamics, const AVX2: bool> OdeSystem<D::State> for InStep<'_, D, AVX2> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &D::State, dydt: &mut D::State) {
        self.dynamics.rhs_in::<AVX2>(&self.step, t, y, dydt);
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
    /// [`Dynamics::rhs_in`].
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

    type Step = StepContext;

    fn step_context(&self, stretch: Stretch, t: f64) -> StepContext {
        self.model
            .step_context(t, stretch == Stretch::MayTouchDefects)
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

    #[inline]
    fn sample(&self, t: f64, y: &Self::State, sample: &mut Sample) {
        let step = self.step_context(Stretch::MayTouchDefects, t);
        self.sample_in::<false>(&step, t, y, sample);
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

/// `dydt = [v, a]`; `AVX2` as in [`Dynamics::rhs_in`].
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

/// A deviation beyond this (m) means the case diverged: bearing clearances
/// and deflections are micrometres.
const DIVERGENCE_DISPLACEMENT: f64 = 1e-2;

/// Eigenvalues `(re, im)` of a model linearised about its static
/// equilibrium at `t = 0`, by central differences of the right-hand side.
pub fn linearised_eigenvalues<D: Dynamics>(dynamics: &D) -> Vec<(f64, f64)> {
    let origin = dynamics.initial_state();
    let n = origin.as_slice().len();
    let mut jacobian = faer::Mat::<f64>::zeros(n, n);
    let mut plus = origin.zeros_like();
    let mut minus = origin.zeros_like();
    for column in 0..n {
        // Displacements vary by nanometres, velocities by micrometres per
        // second: well inside the contact's smooth range, far above round-off.
        let delta = if column < n / 2 { 1e-9 } else { 1e-6 };
        let mut y = origin.clone();
        y.as_mut_slice()[column] += delta;
        dynamics.rhs(0.0, &y, &mut plus);
        y.as_mut_slice()[column] -= 2.0 * delta;
        dynamics.rhs(0.0, &y, &mut minus);
        for row in 0..n {
            jacobian[(row, column)] =
                (plus.as_slice()[row] - minus.as_slice()[row]) / (2.0 * delta);
        }
    }
    jacobian
        .eigenvalues()
        .map(|values| values.iter().map(|z| (z.re, z.im)).collect())
        .unwrap_or_default()
}

/// The largest stable step of a model. A step must stay inside the
/// method's stability region for every mode: beyond it, a quiescent healthy
/// bearing would be integrated into noise at the tolerance level instead of
/// resting at round-off. Contact stiffness rises with load (as `Q^(1/3)`),
/// so the linearised limit gets a margin.
pub fn stable_step<D: Dynamics>(dynamics: &D) -> f64 {
    STABILITY_MARGIN * dopri5_stable_step(&linearised_eigenvalues(dynamics))
}

/// Fraction of the linearised stability limit a step may use.
const STABILITY_MARGIN: f64 = 0.8;

/// The rigid-ring model's tolerances for a case.
pub fn tolerances(case: &Case) -> Tolerances<[f64; STATE_LEN]> {
    let mut absolute = [case.solver.displacement_tolerance; STATE_LEN];
    absolute[DOF..].fill(case.solver.velocity_tolerance);
    Tolerances {
        relative: case.solver.relative_tolerance,
        absolute,
    }
}

/// How the equations of motion are integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Dormand-Prince 5(4) with error control and dense output: the
    /// production path.
    #[default]
    Adaptive,
    /// Classical Runge-Kutta 4 at a fixed step of `1 / (f_sample
    /// steps_per_sample)`, landing on every sample time: the slow,
    /// obviously correct path that the adaptive one is held to in tests and
    /// benchmarks.
    FixedRk4 { steps_per_sample: usize },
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
            integrate(&system, statics, case, integrator, workspace, sink)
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

/// Advances a model's state from sample time to sample time.
trait Stepper<D: Dynamics> {
    /// Integrates up to `t` and writes the state at `t` into `y`; `AVX2`
    /// as in [`Dynamics::rhs_in`].
    fn advance_to<const AVX2: bool>(
        &mut self,
        dynamics: &D,
        t: f64,
        y: &mut D::State,
    ) -> Result<(), SimulationError>;
    fn stats(&self) -> OdeStats;
    /// The context for sampling at `t`, the time just advanced to.
    fn sampling_context(&self, dynamics: &D, t: f64) -> D::Step;
}

struct AdaptiveStepper<D: Dynamics> {
    dopri5: Dopri5<D::State>,
    t_last: f64,
    /// The next defect-edge event, where a step must end.
    next_event: f64,
    /// What lies between the last event and the next.
    stretch: Stretch,
    /// The context of the last step taken, which holds the sample times
    /// advanced to.
    last_step: D::Step,
}

impl<D: Dynamics> Stepper<D> for AdaptiveStepper<D> {
    #[inline(always)]
    fn advance_to<const AVX2: bool>(
        &mut self,
        dynamics: &D,
        t: f64,
        y: &mut D::State,
    ) -> Result<(), SimulationError> {
        while self.dopri5.time() < t {
            let now = self.dopri5.time();
            if now >= self.next_event - EVENT_RESOLUTION {
                // On a defect edge: take the derivative from the far side of
                // it (a rectangular pit's force jumps here).
                self.dopri5.restart_after(dynamics, now + EVENT_RESOLUTION);
                self.next_event = dynamics.next_event(now);
                self.stretch = dynamics.stretch(now, self.next_event);
            }
            let system = InStep::<D, AVX2> {
                dynamics,
                step: dynamics.step_context(self.stretch, now),
            };
            self.dopri5
                .step(&system, self.t_last.min(self.next_event))?;
            self.last_step = system.step;
            check_divergence(self.dopri5.time(), self.dopri5.state().as_slice())?;
        }
        self.dopri5.interpolate(t, y);
        Ok(())
    }

    fn stats(&self) -> OdeStats {
        self.dopri5.stats()
    }

    fn sampling_context(&self, _dynamics: &D, _t: f64) -> D::Step {
        self.last_step
    }
}

struct FixedStepper<V> {
    t: f64,
    y: V,
    nominal_step: f64,
    steps: usize,
}

impl<D: Dynamics> Stepper<D> for FixedStepper<D::State> {
    fn advance_to<const AVX2: bool>(
        &mut self,
        dynamics: &D,
        t: f64,
        y: &mut D::State,
    ) -> Result<(), SimulationError> {
        // Equal steps that land on `t` exactly.
        let span = t - self.t;
        if span > 0.0 {
            let count = ((span / self.nominal_step).round() as usize).max(1);
            let h = span / count as f64;
            for k in 0..count {
                rk4_step(dynamics, self.t + k as f64 * h, &mut self.y, h);
                check_divergence(self.t + (k + 1) as f64 * h, self.y.as_slice())?;
            }
            self.steps += count;
            self.t = t;
        }
        y.as_mut_slice().copy_from_slice(self.y.as_slice());
        Ok(())
    }

    fn stats(&self) -> OdeStats {
        OdeStats {
            accepted_steps: self.steps,
            rejected_steps: 0,
            rhs_evals: 4 * self.steps,
        }
    }

    fn sampling_context(&self, dynamics: &D, t: f64) -> D::Step {
        dynamics.step_context(Stretch::MayTouchDefects, t)
    }
}

/// Integrates a model from its static equilibrium, samples it, and reduces
/// the samples to statistics and the envelope spectrum.
pub fn integrate<D: Dynamics>(
    dynamics: &D,
    statics: StaticSolution,
    case: &Case,
    integrator: Integrator,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    match integrator {
        Integrator::Adaptive => {
            let recording = case.recording;
            let t_last = recording.sample_time(recording.sample_count() - 1);
            let automatic = dynamics.max_step().min(1e-3);
            let max_step = case.solver.max_step.map_or(automatic, |h| h.min(automatic));
            let dopri5 = Dopri5::new(
                dynamics,
                0.0,
                dynamics.initial_state(),
                Tolerances {
                    relative: case.solver.relative_tolerance,
                    absolute: dynamics.absolute_tolerances(&case.solver),
                },
                StepLimits {
                    max_step,
                    max_steps: case.solver.max_steps,
                },
            );
            let next_event = dynamics.next_event(0.0);
            let stretch = dynamics.stretch(0.0, next_event);
            let mut stepper = AdaptiveStepper {
                dopri5,
                t_last,
                next_event,
                stretch,
                last_step: dynamics.step_context(stretch, 0.0),
            };
            record(dynamics, &mut stepper, statics, case, workspace, sink)
        }
        Integrator::FixedRk4 { steps_per_sample } => {
            let mut stepper = FixedStepper {
                t: 0.0,
                y: dynamics.initial_state(),
                nominal_step: 1.0 / (case.recording.sample_rate * steps_per_sample.max(1) as f64),
                steps: 0,
            };
            record(dynamics, &mut stepper, statics, case, workspace, sink)
        }
    }
}

/// The sampling loop shared by every integrator, in the workspace's
/// [`InstructionSet`]. Everything the loop runs per step and per sample is
/// `#[inline(always)]` down to the contact kernel, so that the AVX2 copy
/// holds all of it: a function left out of line is compiled once, for the
/// baseline.
fn record<D: Dynamics>(
    dynamics: &D,
    stepper: &mut impl Stepper<D>,
    statics: StaticSolution,
    case: &Case,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    #[cfg(target_arch = "x86_64")]
    if workspace.instruction_set == InstructionSet::Avx2Fma
        && InstructionSet::Avx2Fma.is_available()
    {
        // SAFETY: the processor has AVX2 and FMA, checked just above.
        return unsafe { record_avx2_fma(dynamics, stepper, statics, case, workspace, sink) };
    }
    record_with::<D, false>(dynamics, stepper, statics, case, workspace, sink)
}

/// [`record_with`] compiled for AVX2 and FMA, with the kernels written out
/// for them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn record_avx2_fma<D: Dynamics>(
    dynamics: &D,
    stepper: &mut impl Stepper<D>,
    statics: StaticSolution,
    case: &Case,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    record_with::<D, true>(dynamics, stepper, statics, case, workspace, sink)
}

/// The sampling loop; `AVX2` true only inside [`record_avx2_fma`].
#[inline(always)]
fn record_with<D: Dynamics, const AVX2: bool>(
    dynamics: &D,
    stepper: &mut impl Stepper<D>,
    statics: StaticSolution,
    case: &Case,
    workspace: &mut Workspace,
    sink: &mut dyn SampleSink,
) -> Result<SimulationReport, SimulationError> {
    let recording = case.recording;
    let sample_count = recording.sample_count();
    let mut stats = BlockStats::<SERIES_COUNT>::new();
    workspace.envelope_signal.clear();
    workspace.envelope_signal.reserve(sample_count);
    let envelope_series = series_index(ENVELOPE_SERIES.0, ENVELOPE_SERIES.1);
    let mut y = dynamics.initial_state();
    for k in 0..sample_count {
        let t = recording.sample_time(k);
        stepper.advance_to::<AVX2>(dynamics, t, &mut y)?;
        let step = stepper.sampling_context(dynamics, t);
        // Written straight into the statistics' block (`next_row`).
        let sample = Sample::in_place(stats.next_row());
        dynamics.sample_in::<AVX2>(&step, t, &y, sample);
        workspace
            .envelope_signal
            .push(sample.values[envelope_series]);
        sink.record(k, t, sample);
        stats.commit_row();
    }
    let ode: OdeStats = stepper.stats();

    let envelope = envelope_of_signal(case, workspace);

    Ok(SimulationReport {
        model: case.model,
        stiffness: ContactStiffness::new(&case.geometry),
        statics,
        channels: ChannelTable {
            stats: stats.summaries(),
        },
        envelope,
        envelope_band: case.envelope_band(),
        frequencies: FaultFrequencies::new(&case.geometry, case.operating.shaft_speed),
        sample_count,
        solver: SolverStats {
            steps: ode.accepted_steps,
            rejected_steps: ode.rejected_steps,
            rhs_evals: ode.rhs_evals + sample_count,
        },
        noise: None,
    })
}

#[inline(always)]
fn check_divergence(time: f64, y: &[f64]) -> Result<(), SimulationError> {
    // One test for all coordinates on the way (no branch per coordinate;
    // `<=` is false for NaN and infinities); the culprit is looked for
    // only once something is wrong.
    let within = y[..Channel::ALL.len()].iter().fold(true, |within, v| {
        within & (v.abs() <= DIVERGENCE_DISPLACEMENT)
    });
    if within {
        return Ok(());
    }
    for (c, channel) in Channel::ALL.iter().enumerate() {
        if !y[c].is_finite() || y[c].abs() > DIVERGENCE_DISPLACEMENT {
            return Err(SimulationError::Diverged {
                time,
                coordinate: channel.name(),
                displacement: y[c],
            });
        }
    }
    Ok(())
}
