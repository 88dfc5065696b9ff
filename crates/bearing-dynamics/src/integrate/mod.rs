//! Integration of a model from its static equilibrium to the end of its
//! record, sampled at the record's sample times.
//!
//! Layers, each using only the ones above it:
//! - [`ode`]: the integrator's view of a model, a first-order system on a
//!   state vector;
//! - [`dopri5`] (the production method, with error control and dense
//!   output), [`rosenbrock`] (a linearly implicit method with the same,
//!   for a model whose stiffness is in small blocks: the ball-resolved
//!   model's balls), [`rk4`] (the fixed-step reference) and [`stability`] (the
//!   largest step a method stays stable at, from a model's linearised
//!   eigenvalues);
//! - [`Dynamics`], what a model must give the integrator, and
//!   [`FastPath`], the optional hooks of a hand-tuned model;
//! - the steppers, which end steps on the model's events (defect edges),
//!   and the sampling loop, compiled once per [`InstructionSet`].
//!
//! The integrator works on the deviation from the static equilibrium, not
//! on absolute positions: the vibration is many orders of magnitude smaller
//! than the static deflection, and a relative tolerance on the deviation is
//! a tolerance on the vibration itself. Samples are produced one at a time
//! from the dense output and pushed to the statistics and to the caller's
//! [`SampleSink`]; only the one series that the envelope spectrum needs is
//! kept whole.

pub mod dopri5;
mod dynamics;
mod instruction_set;
pub mod ode;
pub mod rk4;
pub mod rosenbrock;
mod sampling;
pub mod stability;
mod steppers;

pub use dopri5::{Dopri5, OdeError, OdeStats, StepLimits, Tolerances};
pub use dynamics::{Dynamics, FastPath, Plain, Stretch};
pub use instruction_set::InstructionSet;
pub use ode::{OdeSystem, StateVector};
pub use rk4::rk4_step;
pub use rosenbrock::{BlockStats, RosenbrockW, StiffBlock, StiffBlocks};
pub use stability::{dopri5_stable_step, linearised_eigenvalues, stable_step};

pub use sampling::Integrated;
pub use steppers::IntegrationError;

use crate::case::{Case, Recording};
use crate::record::SampleSink;
use steppers::{AdaptiveStepper, FixedStepper, LinearlyImplicitStepper};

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

/// Integrates `dynamics` from its static equilibrium over `recording`
/// (the case's own, or the acquisition chain's internal one) with `case`'s
/// solver options, in `instruction_set` where the processor runs it: every
/// sample goes to `sink`, the envelope's series also into
/// `envelope_signal` (cleared first), and the statistics of every series
/// come back.
pub fn integrate<D: FastPath>(
    dynamics: &D,
    case: &Case,
    recording: Recording,
    integrator: Integrator,
    instruction_set: InstructionSet,
    sink: &mut dyn SampleSink,
    envelope_signal: &mut Vec<f64>,
) -> Result<Integrated, IntegrationError> {
    match integrator {
        Integrator::Adaptive => {
            let t_last = recording.sample_time(recording.sample_count() - 1);
            let mut stepper = AdaptiveStepper::new(dynamics, &case.solver, t_last);
            sampling::record(
                dynamics,
                &mut stepper,
                recording,
                instruction_set,
                sink,
                envelope_signal,
            )
        }
        Integrator::FixedRk4 { steps_per_sample } => {
            let nominal_step = 1.0 / (recording.sample_rate * steps_per_sample.max(1) as f64);
            let mut stepper = FixedStepper::new(dynamics.initial_state(), nominal_step);
            sampling::record(
                dynamics,
                &mut stepper,
                recording,
                instruction_set,
                sink,
                envelope_signal,
            )
        }
    }
}

/// [`integrate`]'s adaptive path with the linearly implicit stepper
/// ([`rosenbrock`]): the model's stiff blocks implicit, the rest
/// explicit, steps at most `max_step` (the model's limit without its
/// stiff blocks) and ending on every event; the block work done comes back
/// beside the record.
pub fn integrate_linearly_implicit<D: FastPath + StiffBlocks>(
    dynamics: &D,
    case: &Case,
    recording: Recording,
    max_step: f64,
    instruction_set: InstructionSet,
    sink: &mut dyn SampleSink,
    envelope_signal: &mut Vec<f64>,
) -> Result<(Integrated, BlockStats), IntegrationError> {
    let t_last = recording.sample_time(recording.sample_count() - 1);
    let mut stepper = LinearlyImplicitStepper::new(dynamics, &case.solver, t_last, max_step);
    let integrated = sampling::record(
        dynamics,
        &mut stepper,
        recording,
        instruction_set,
        sink,
        envelope_signal,
    )?;
    Ok((integrated, stepper.block_stats()))
}
