//! The ball-resolved model as a first-order system for the integrator: state
//! `(positions, velocities)` with positions the deviation from the static
//! equilibrium of rings and balls. The first [`DOF`] positions are the
//! rigid-ring model's bodies in [`crate::Channel`] order, so the recorded
//! channels and reports compare like with like.

use super::equations::BallResolvedModel;
use super::observables::ContactLoads;
use super::statics::BallResolvedStatics;
use crate::case::SolverOptions;
use crate::integrate::{Dynamics, OdeSystem, StiffBlock, StiffBlocks, stable_step};
use crate::record::Sample;
use crate::supports::DOF;

/// The model with the equilibrium its state is measured from.
pub struct BallResolvedSystem {
    /// The model, its cage turning about the outer ring's static centre.
    pub model: BallResolvedModel,
    /// Every generalised coordinate at the static equilibrium (m).
    pub equilibrium: Vec<f64>,
}

impl BallResolvedSystem {
    pub fn new(model: &BallResolvedModel, statics: &BallResolvedStatics) -> Self {
        Self {
            model: model.clone().with_orbit_centre(statics.orbit_centre),
            equilibrium: statics.positions.clone(),
        }
    }

    /// Number of generalised coordinates; the state is twice as long.
    pub fn position_count(&self) -> usize {
        self.equilibrium.len()
    }

    /// The ring and resonator accelerations of deviation state `y` (the
    /// balls' into `ball_accelerations` when given).
    #[inline]
    pub fn accelerations(
        &self,
        t: f64,
        y: &[f64],
        ball_accelerations: Option<&mut [f64]>,
    ) -> [f64; DOF] {
        let n = self.equilibrium.len();
        let (positions, velocities) = y.split_at(n);
        let equilibrium = &self.equilibrium;
        self.model.accelerations(
            t,
            |k| equilibrium[k] + positions[k],
            |k| velocities[k],
            ball_accelerations,
        )
    }

    /// A quarter of the shortest defect passage (s): the step limit of the
    /// defects alone, without the explicit method's stability limit.
    pub fn passage_step(&self) -> f64 {
        let model = &self.model;
        let passage = model
            .defects()
            .iter()
            .map(|d| d.passage_time(model.shaft_speed(), model.cage_speed()))
            .fold(f64::INFINITY, f64::min);
        let motion = model.motion();
        let passage = if motion.is_constant() {
            passage
        } else {
            passage * motion.reference_speed() / motion.max_speed()
        };
        // A fluctuating cage can pass a defect faster.
        let passage = match &model.orbit().slip {
            None => passage,
            Some(_) => passage / model.orbit().fastest_rate(),
        };
        passage / 4.0
    }

    /// [`BallResolvedModel::energy`] of deviation state `y`.
    pub fn energy(&self, t: f64, y: &[f64]) -> f64 {
        let n = self.equilibrium.len();
        let (positions, velocities) = y.split_at(n);
        let equilibrium = &self.equilibrium;
        self.model
            .energy(t, |k| equilibrium[k] + positions[k], |k| velocities[k])
    }

    /// [`BallResolvedModel::contact_loads`] of deviation state `y`.
    pub fn contact_loads(&self, t: f64, y: &[f64]) -> ContactLoads {
        let n = self.equilibrium.len();
        let (positions, velocities) = y.split_at(n);
        let equilibrium = &self.equilibrium;
        self.model
            .contact_loads(t, |k| equilibrium[k] + positions[k], |k| velocities[k])
    }
}

impl OdeSystem<Vec<f64>> for BallResolvedSystem {
    #[inline]
    fn rhs(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let n = self.equilibrium.len();
        let (d_positions, d_velocities) = dydt.split_at_mut(n);
        d_positions.copy_from_slice(&y[n..]);
        let (rings, balls) = d_velocities.split_at_mut(DOF);
        let a = self.accelerations(t, y, Some(balls));
        rings.copy_from_slice(&a);
    }
}

impl Dynamics for BallResolvedSystem {
    type State = Vec<f64>;

    fn initial_state(&self) -> Vec<f64> {
        vec![0.0; 2 * self.equilibrium.len()]
    }

    fn absolute_tolerances(&self, solver: &SolverOptions) -> Vec<f64> {
        let n = self.equilibrium.len();
        let mut absolute = vec![solver.displacement_tolerance; 2 * n];
        absolute[n..].fill(solver.velocity_tolerance);
        absolute
    }

    fn max_step(&self) -> f64 {
        self.passage_step().min(stable_step(self))
    }

    /// The balls orbit with the cage as in the rigid-ring model, so a
    /// defect's edges and kinks fall at the same times: a step ends on
    /// each, instead of straddling it (where an edge fell inside a step
    /// set that step's error, and a last-bit change of the step sizes
    /// moved the statistics by as much as a tenfold tighter tolerance).
    fn next_event(&self, t: f64) -> f64 {
        let model = &self.model;
        let motion = model.motion();
        let tau = crate::defect::next_kink_time_of(
            model.defects(),
            motion.kinematic_time(t),
            model.orbit(),
        );
        motion.time_at_kinematic(tau)
    }

    #[inline]
    fn sample(&self, t: f64, y: &Vec<f64>, sample: &mut Sample) {
        let n = self.equilibrium.len();
        let a = self.accelerations(t, y, None);
        for c in 0..DOF {
            sample.values[3 * c] = y[c];
            sample.values[3 * c + 1] = y[n + c];
            sample.values[3 * c + 2] = a[c];
        }
    }
}

/// Each ball is one stiff block: its `w_j` (radial, axial) and their rates.
impl StiffBlocks for BallResolvedSystem {
    fn block_count(&self) -> usize {
        self.model.ball_count()
    }

    fn block_position(&self, block: usize) -> usize {
        super::equations::ball_index(block)
    }

    fn stiff_blocks(&self, t: f64, y: &[f64], blocks: &mut [StiffBlock]) {
        let n = self.equilibrium.len();
        let (positions, velocities) = y.split_at(n);
        let equilibrium = &self.equilibrium;
        self.model.ball_blocks(
            t,
            |k| equilibrium[k] + positions[k],
            |k| velocities[k],
            blocks,
        );
    }
}
