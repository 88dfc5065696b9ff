//! What the integrator needs of a model, in two traits: [`Dynamics`], the
//! model as a first-order system with its state, tolerances, step limit,
//! events and recorded sample, which every model implements; and
//! [`FastPath`], the hooks that let a model share work between the
//! evaluations of one step and take code written for AVX2, which only a
//! model with a hand-tuned right-hand side needs.
//!
//! The integrator runs on [`FastPath`]. A model without one is wrapped in
//! [`Plain`], which gives it the trait's defaults and an empty per-step
//! context. (A default for the associated type `Step` would spare the
//! wrapper, but associated-type defaults are not stable Rust.)

use super::ode::{OdeSystem, StateVector};
use crate::case::SolverOptions;
use crate::record::Sample;

/// A model ready to integrate. The state is positions (deviations from the
/// static equilibrium) then velocities, and its first six positions and
/// velocities are the recorded bodies in [`crate::Channel`] order.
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

/// The integration loop's hooks into a model; every default is the plain
/// [`Dynamics`] path.
pub trait FastPath: Dynamics {
    /// What the evaluations of one integrator step share, worked out once
    /// at its start.
    type Step: Copy;
    /// The [`Self::Step`] of a step that starts at `t` inside a stretch of
    /// kind `stretch`.
    fn step_context(&self, stretch: Stretch, t: f64) -> Self::Step;
    /// What the right-hand side has to look at between `t0` and `t1`, two
    /// successive events ([`Dynamics::next_event`]): a model that can tell
    /// that no ball is in any defect there answers [`Stretch::Healthy`].
    fn stretch(&self, _t0: f64, _t1: f64) -> Stretch {
        Stretch::MayTouchDefects
    }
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
    /// [`Dynamics::sample`] at a time `t` inside the step `step`; `AVX2` as
    /// in [`Self::rhs_in`].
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

/// A model without fast-path hooks, as the integrator takes it: the
/// [`FastPath`] defaults and no per-step context.
pub struct Plain<'a, D>(pub &'a D);

impl<D: Dynamics> OdeSystem<D::State> for Plain<'_, D> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &D::State, dydt: &mut D::State) {
        self.0.rhs(t, y, dydt);
    }
}

impl<D: Dynamics> Dynamics for Plain<'_, D> {
    type State = D::State;

    fn initial_state(&self) -> D::State {
        self.0.initial_state()
    }

    fn absolute_tolerances(&self, solver: &SolverOptions) -> D::State {
        self.0.absolute_tolerances(solver)
    }

    fn max_step(&self) -> f64 {
        self.0.max_step()
    }

    fn next_event(&self, t: f64) -> f64 {
        self.0.next_event(t)
    }

    #[inline(always)]
    fn sample(&self, t: f64, y: &D::State, sample: &mut Sample) {
        self.0.sample(t, y, sample);
    }
}

impl<D: Dynamics> FastPath for Plain<'_, D> {
    type Step = ();

    fn step_context(&self, _stretch: Stretch, _t: f64) {}
}
