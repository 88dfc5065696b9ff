//! The ways from one sample time to the next: the adaptive
//! Dormand-Prince stepper, which ends a step on every defect edge and
//! restarts from its far side, the linearly implicit stepper that does
//! the same for a model with stiff blocks, and the fixed-step RK4
//! reference; all stop a run whose bodies leave the bearing's scale.

use super::dopri5::{Dopri5, OdeError, OdeStats, StepLimits, Tolerances};
use super::dynamics::{Dynamics, FastPath, Stretch};
use super::ode::{OdeSystem, StateVector};
use super::rk4::rk4_step;
use super::rosenbrock::{BlockStats, RosenbrockW, StiffBlocks};
use crate::case::SolverOptions;
use crate::defect::EVENT_RESOLUTION;
use crate::record::Channel;

/// Why a run stopped short of its record.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    #[error("integration failed: {0}")]
    Solver(#[from] OdeError),
    #[error(
        "diverged at t = {time:.6e} s: {coordinate} moved {displacement:.3e} m from equilibrium"
    )]
    Diverged {
        time: f64,
        coordinate: &'static str,
        displacement: f64,
    },
}

/// Advances a model's state from sample time to sample time.
pub(super) trait Stepper<D: FastPath> {
    /// Integrates up to `t` and writes the state at `t` into `y`; `AVX2`
    /// as in [`FastPath::rhs_in`].
    fn advance_to<const AVX2: bool>(
        &mut self,
        dynamics: &D,
        t: f64,
        y: &mut D::State,
    ) -> Result<(), IntegrationError>;
    fn stats(&self) -> OdeStats;
    /// The context for sampling at `t`, the time just advanced to.
    fn sampling_context(&self, dynamics: &D, t: f64) -> D::Step;
}

/// An integrator with dense output that [`EventStepper`] drives: the
/// explicit [`Dopri5`] and the linearly implicit [`RosenbrockW`].
pub(super) trait EventIntegrator<D: FastPath> {
    fn time(&self) -> f64;
    fn state(&self) -> &D::State;
    /// Starts again at `t_after` from the state there, the derivative
    /// taken on that side of an edge.
    fn restart_after(&mut self, dynamics: &D, t_after: f64);
    /// One accepted step of `system`, never past `t_end`.
    fn step_in<const AVX2: bool>(
        &mut self,
        system: &InStep<'_, D, AVX2>,
        t_end: f64,
    ) -> Result<(), OdeError>;
    fn interpolate(&self, t: f64, y: &mut D::State);
    fn stats(&self) -> OdeStats;
}

impl<D: FastPath> EventIntegrator<D> for Dopri5<D::State> {
    #[inline(always)]
    fn time(&self) -> f64 {
        Dopri5::time(self)
    }
    #[inline(always)]
    fn state(&self) -> &D::State {
        Dopri5::state(self)
    }
    #[inline(always)]
    fn restart_after(&mut self, dynamics: &D, t_after: f64) {
        Dopri5::restart_after(self, dynamics, t_after);
    }
    #[inline(always)]
    fn step_in<const AVX2: bool>(
        &mut self,
        system: &InStep<'_, D, AVX2>,
        t_end: f64,
    ) -> Result<(), OdeError> {
        self.step(system, t_end)
    }
    #[inline(always)]
    fn interpolate(&self, t: f64, y: &mut D::State) {
        Dopri5::interpolate(self, t, y);
    }
    fn stats(&self) -> OdeStats {
        Dopri5::stats(self)
    }
}

impl<D: FastPath + StiffBlocks> EventIntegrator<D> for RosenbrockW<D::State> {
    fn time(&self) -> f64 {
        RosenbrockW::time(self)
    }
    fn state(&self) -> &D::State {
        RosenbrockW::state(self)
    }
    fn restart_after(&mut self, dynamics: &D, t_after: f64) {
        RosenbrockW::restart_after(self, dynamics, t_after);
    }
    fn step_in<const AVX2: bool>(
        &mut self,
        system: &InStep<'_, D, AVX2>,
        t_end: f64,
    ) -> Result<(), OdeError> {
        self.step(system, t_end)
    }
    fn interpolate(&self, t: f64, y: &mut D::State) {
        RosenbrockW::interpolate(self, t, y);
    }
    fn stats(&self) -> OdeStats {
        RosenbrockW::stats(self)
    }
}

/// An integrator `I` with the model's events: a step ends on every defect
/// edge and the next starts from its far side.
pub(super) struct EventStepper<D: FastPath, I> {
    integrator: I,
    t_last: f64,
    /// The next defect-edge event, where a step must end.
    next_event: f64,
    /// What lies between the last event and the next.
    stretch: Stretch,
    /// The context of the last step taken, which holds the sample times
    /// advanced to.
    last_step: D::Step,
}

/// The adaptive Dormand-Prince stepper.
pub(super) type AdaptiveStepper<D> = EventStepper<D, Dopri5<<D as Dynamics>::State>>;
/// The linearly implicit stepper ([`RosenbrockW`]).
pub(super) type LinearlyImplicitStepper<D> = EventStepper<D, RosenbrockW<<D as Dynamics>::State>>;

/// The error control of `solver` for `dynamics`, the largest step `max_step`
/// or the solver's if smaller, and at most 1 ms.
fn error_control<D: FastPath>(
    dynamics: &D,
    solver: &SolverOptions,
    max_step: f64,
) -> (Tolerances<D::State>, StepLimits) {
    let automatic = max_step.min(1e-3);
    let max_step = solver.max_step.map_or(automatic, |h| h.min(automatic));
    (
        Tolerances {
            relative: solver.relative_tolerance,
            absolute: dynamics.absolute_tolerances(solver),
        },
        StepLimits {
            max_step,
            max_steps: solver.max_steps,
        },
    )
}

impl<D: FastPath, I: EventIntegrator<D>> EventStepper<D, I> {
    /// `integrator`, started at 0, up to `t_last`.
    fn around(integrator: I, dynamics: &D, t_last: f64) -> Self {
        let next_event = dynamics.next_event(0.0);
        let stretch = dynamics.stretch(0.0, next_event);
        Self {
            integrator,
            t_last,
            next_event,
            stretch,
            last_step: dynamics.step_context(stretch, 0.0),
        }
    }
}

impl<D: FastPath> AdaptiveStepper<D> {
    /// A stepper from the equilibrium at `t = 0` (zero deviation) up to
    /// `t_last` with `solver`'s error control. The largest step is the
    /// model's own limit, the solver's if smaller, and at most 1 ms.
    pub(super) fn new(dynamics: &D, solver: &SolverOptions, t_last: f64) -> Self {
        let (tolerances, limits) = error_control(dynamics, solver, dynamics.max_step());
        let dopri5 = Dopri5::new(dynamics, 0.0, dynamics.initial_state(), tolerances, limits);
        Self::around(dopri5, dynamics, t_last)
    }
}

impl<D: FastPath + StiffBlocks> LinearlyImplicitStepper<D> {
    /// As [`AdaptiveStepper::new`], with `max_step` the largest step
    /// before the solver's own.
    pub(super) fn new(dynamics: &D, solver: &SolverOptions, t_last: f64, max_step: f64) -> Self {
        let (tolerances, limits) = error_control(dynamics, solver, max_step);
        let rosenbrock =
            RosenbrockW::new(dynamics, 0.0, dynamics.initial_state(), tolerances, limits);
        Self::around(rosenbrock, dynamics, t_last)
    }

    pub(super) fn block_stats(&self) -> BlockStats {
        self.integrator.block_stats()
    }
}

impl<D: FastPath, I: EventIntegrator<D>> Stepper<D> for EventStepper<D, I> {
    #[inline(always)]
    fn advance_to<const AVX2: bool>(
        &mut self,
        dynamics: &D,
        t: f64,
        y: &mut D::State,
    ) -> Result<(), IntegrationError> {
        while self.integrator.time() < t {
            let now = self.integrator.time();
            if now >= self.next_event - EVENT_RESOLUTION {
                // On a defect edge: take the derivative from the far side of
                // it (a rectangular pit's force jumps here).
                self.integrator
                    .restart_after(dynamics, now + EVENT_RESOLUTION);
                self.next_event = dynamics.next_event(now);
                self.stretch = dynamics.stretch(now, self.next_event);
            }
            let system = InStep::<D, AVX2> {
                dynamics,
                step: dynamics.step_context(self.stretch, now),
            };
            self.integrator
                .step_in(&system, self.t_last.min(self.next_event))?;
            self.last_step = system.step;
            check_divergence(self.integrator.time(), self.integrator.state().as_slice())?;
        }
        self.integrator.interpolate(t, y);
        Ok(())
    }

    fn stats(&self) -> OdeStats {
        self.integrator.stats()
    }

    fn sampling_context(&self, _dynamics: &D, _t: f64) -> D::Step {
        self.last_step
    }
}

pub(super) struct FixedStepper<V> {
    t: f64,
    y: V,
    nominal_step: f64,
    steps: usize,
}

impl<V: StateVector> FixedStepper<V> {
    /// Starts from `y` at `t = 0`, with steps of about `nominal_step`.
    pub(super) fn new(y: V, nominal_step: f64) -> Self {
        Self {
            t: 0.0,
            y,
            nominal_step,
            steps: 0,
        }
    }
}

impl<D: FastPath> Stepper<D> for FixedStepper<D::State> {
    fn advance_to<const AVX2: bool>(
        &mut self,
        dynamics: &D,
        t: f64,
        y: &mut D::State,
    ) -> Result<(), IntegrationError> {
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

/// A model seen inside one integrator step, as the integrator's system;
/// `AVX2` as in [`FastPath::rhs_in`].
pub(super) struct InStep<'d, D: FastPath, const AVX2: bool> {
    dynamics: &'d D,
    step: D::Step,
}

impl<D: FastPath + StiffBlocks, const AVX2: bool> StiffBlocks for InStep<'_, D, AVX2> {
    fn block_count(&self) -> usize {
        self.dynamics.block_count()
    }
    fn block_position(&self, block: usize) -> usize {
        self.dynamics.block_position(block)
    }
    fn stiff_blocks(&self, t: f64, y: &[f64], blocks: &mut [super::rosenbrock::StiffBlock]) {
        self.dynamics.stiff_blocks(t, y, blocks);
    }
}

impl<D: FastPath, const AVX2: bool> OdeSystem<D::State> for InStep<'_, D, AVX2> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &D::State, dydt: &mut D::State) {
        self.dynamics.rhs_in::<AVX2>(&self.step, t, y, dydt);
    }
}

/// A deviation beyond this (m) means the case diverged: bearing clearances
/// and deflections are micrometres.
const DIVERGENCE_DISPLACEMENT: f64 = 1e-2;

#[inline(always)]
fn check_divergence(time: f64, y: &[f64]) -> Result<(), IntegrationError> {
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
            return Err(IntegrationError::Diverged {
                time,
                coordinate: channel.name(),
                displacement: y[c],
            });
        }
    }
    Ok(())
}
