//! A linearly implicit integrator for models whose stiffness sits in small
//! second-order blocks: the Rosenbrock-W method ROS34PW2 of Rang &
//! Angermann ("New Rosenbrock W-methods of order 3 for partial
//! differential algebraic equations of index 1", BIT Numerical Mathematics
//! 45 (2005) 761-787), with its embedded second-order solution for error
//! control and a cubic Hermite interpolant for dense output.
//!
//! Why this method: the ball-resolved model's stiffness is each ball's
//! contact modes (26-45 kHz), and each ball couples only to the two rings,
//! so the stiff part of its Jacobian is one 4x4 block per ball (two
//! positions, two velocities) of a known second-order form. A W-method
//! keeps its order for any matrix in place of the Jacobian, so the matrix
//! may be just those blocks (the rings' rows left explicit, the ring-ball
//! coupling left out) and need not be exact; a linearly implicit method
//! evaluates the right-hand side once a stage, with no Newton iteration,
//! where the model's cost lies (an additive Runge-Kutta IMEX method would
//! iterate the contact evaluations at every implicit stage). ROS34PW2 is
//! stiffly accurate and L-stable, so the ball modes that a step does not
//! resolve are damped, not amplified; its four stages give third order.
//!
//! The method in Hairer & Wanner's transformed variables ("Solving
//! Ordinary Differential Equations II", 2nd ed., section IV.7): with
//! `W = I - h gamma J`,
//! `W u_i = h gamma f(t + alpha_i h, y + sum_j a_ij u_j) + gamma sum_j
//! c_ij u_j`, `y_1 = y + sum_i m_i u_i`, the published coefficients
//! (`alpha_ij`, `gamma_ij`, `b_i`) transformed once at construction. The
//! time derivative of `f` is left out: a W-method may treat time as a
//! state with a zero column in its matrix.
//!
//! Dense output: the cubic Hermite interpolant of the step's two ends and
//! their derivatives, the end's derivative being the next step's first
//! stage (evaluated once, at acceptance). It is third-order, as the
//! method.
//!
//! What then holds the step: accuracy. The explicit rows (the rings) have
//! the stability region of the explicit method the tableau leaves when
//! `J = 0`, far beyond the rings' modes at the steps taken, and no cap is
//! set for it (the error control would find it); in the ball-resolved
//! model the third-order error of the balls' own velocities sets most
//! steps (docs/ball-resolved-model.md section 8).

// The stage formulas combine several arrays component by component; index
// loops read like the tableau they implement.
#![allow(clippy::needless_range_loop)]

use super::dopri5::{OdeError, OdeStats, StepLimits, Tolerances};
use super::dynamics::{Dynamics, Plain};
use super::ode::{OdeSystem, StateVector};

/// The linearisation of one stiff second-order block of a model: two
/// positions `q` (at [`StiffBlocks::block_position`] and the next), their
/// velocities `v` half a state further, and their accelerations
/// `a ~ stiffness q + damping v` about the current state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StiffBlock {
    /// `da/dq` (1/s^2), row per acceleration.
    pub stiffness: [[f64; 2]; 2],
    /// `da/dv` (1/s).
    pub damping: [[f64; 2]; 2],
}

/// A model whose stiff part is a set of [`StiffBlock`]s; every other
/// component is integrated explicitly.
pub trait StiffBlocks {
    fn block_count(&self) -> usize;
    /// Index of block `block`'s first position in the state.
    fn block_position(&self, block: usize) -> usize;
    /// Every block's linearisation at `(t, y)`, into `blocks`.
    fn stiff_blocks(&self, t: f64, y: &[f64], blocks: &mut [StiffBlock]);
}

impl<D: Dynamics + StiffBlocks> StiffBlocks for Plain<'_, D> {
    fn block_count(&self) -> usize {
        self.0.block_count()
    }
    fn block_position(&self, block: usize) -> usize {
        self.0.block_position(block)
    }
    fn stiff_blocks(&self, t: f64, y: &[f64], blocks: &mut [StiffBlock]) {
        self.0.stiff_blocks(t, y, blocks);
    }
}

/// The ROS34PW2 coefficients as published (classical form): `alpha_ij`,
/// `gamma_ij` below the diagonal, `gamma` on it, weights `b` and the
/// embedded `b_hat`, with the digits as published.
#[allow(clippy::excessive_precision)]
pub mod tableau {
    pub const STAGES: usize = 4;
    pub const GAMMA: f64 = 4.358_665_215_084_590e-1;
    pub const ALPHA: [[f64; 4]; 4] = [
        [0.0; 4],
        [8.717_330_430_169_180e-1, 0.0, 0.0, 0.0],
        [
            8.445_706_001_536_942e-1,
            -1.129_906_423_648_418_5e-1,
            0.0,
            0.0,
        ],
        [0.0, 0.0, 1.0, 0.0],
    ];
    pub const GAMMA_BELOW: [[f64; 4]; 4] = [
        [0.0; 4],
        [-8.717_330_430_169_180e-1, 0.0, 0.0, 0.0],
        [
            -9.033_805_701_304_408e-1,
            5.418_067_238_809_533e-2,
            0.0,
            0.0,
        ],
        [
            2.421_238_070_609_534_6e-1,
            -1.223_250_583_904_514_7,
            5.452_602_553_351_021e-1,
            0.0,
        ],
    ];
    pub const B: [f64; 4] = [
        2.421_238_070_609_534_6e-1,
        -1.223_250_583_904_514_7,
        1.545_260_255_335_102,
        4.358_665_215_084_590e-1,
    ];
    pub const B_HAT: [f64; 4] = [
        3.781_090_314_581_937e-1,
        -9.604_229_221_242_318e-2,
        0.5,
        2.179_332_607_542_295e-1,
    ];
    /// Step-size control: the error of the embedded pair is `O(h^3)`.
    pub const EXPONENT: f64 = 1.0 / 3.0;
    pub const SAFETY: f64 = 0.9;
    pub const MAX_GROWTH: f64 = 5.0;
    pub const MAX_SHRINK: f64 = 0.2;
}

/// The coefficients in transformed variables: `a = A Gamma^-1`,
/// `c = diag(1/gamma) - Gamma^-1` (below the diagonal), `m = b Gamma^-1`,
/// `e = (b - b_hat) Gamma^-1`, and the stage times `alpha_i`.
#[derive(Debug, Clone, Copy)]
struct Transformed {
    a: [[f64; 4]; 4],
    c: [[f64; 4]; 4],
    m: [f64; 4],
    e: [f64; 4],
    alpha: [f64; 4],
}

impl Transformed {
    fn new() -> Self {
        use tableau::*;
        // Gamma, lower triangular, and its inverse by forward substitution.
        let mut gamma = GAMMA_BELOW;
        for (i, row) in gamma.iter_mut().enumerate() {
            row[i] = GAMMA;
        }
        let mut inverse = [[0.0; 4]; 4];
        for column in 0..STAGES {
            for i in column..STAGES {
                let mut sum = if i == column { 1.0 } else { 0.0 };
                for k in column..i {
                    sum -= gamma[i][k] * inverse[k][column];
                }
                inverse[i][column] = sum / gamma[i][i];
            }
        }
        let mut a = [[0.0; 4]; 4];
        let mut c = [[0.0; 4]; 4];
        for i in 0..STAGES {
            for j in 0..i {
                a[i][j] = (0..STAGES).map(|k| ALPHA[i][k] * inverse[k][j]).sum();
                c[i][j] = -inverse[i][j];
            }
        }
        let weights = |b: &[f64; 4]| -> [f64; 4] {
            std::array::from_fn(|j| (0..STAGES).map(|i| b[i] * inverse[i][j]).sum())
        };
        let m = weights(&B);
        let m_hat = weights(&B_HAT);
        Self {
            a,
            c,
            m,
            e: std::array::from_fn(|j| m[j] - m_hat[j]),
            alpha: std::array::from_fn(|i| ALPHA[i].iter().sum()),
        }
    }
}

/// Accepted steps a linearisation of the blocks serves: a W-method keeps
/// its order with a matrix from an earlier step, and over four steps
/// (20-40 us) a ball's contacts change little (the steps of the
/// ball-resolved benchmark cases moved by under 0.5 %, a fresh matrix every
/// step against every fourth).
pub const RELINEARISE_EVERY: usize = 4;

/// Work done beyond [`OdeStats`]: block linearisations and block solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BlockStats {
    /// Times every block was linearised ([`StiffBlocks::stiff_blocks`]):
    /// at the start and every [`RELINEARISE_EVERY`] accepted steps.
    pub linearisations: usize,
    /// 2x2 solves, one per block per stage and one for the error estimate.
    pub block_solves: usize,
}

/// `W^-1` of the current step size: per block, `S = (I - g C - g^2
/// K)^-1` and `g K`, `g = h gamma`.
#[derive(Debug, Clone, Copy, Default)]
struct BlockFactor {
    s: [[f64; 2]; 2],
    gk: [[f64; 2]; 2],
}

/// `x <- W^-1 x` with the blocks' `factors` at `positions`, `g = h
/// gamma`: identity outside the blocks; in a block, `x_v = S (r_v + g K
/// r_q)` and `x_q = r_q + g x_v`.
#[inline]
fn solve(factors: &[BlockFactor], positions: &[usize], x: &mut [f64], g: f64) {
    let half = x.len() / 2;
    for (factor, &p) in factors.iter().zip(positions) {
        let rq = [x[p], x[p + 1]];
        let rhs = [
            x[half + p] + factor.gk[0][0] * rq[0] + factor.gk[0][1] * rq[1],
            x[half + p + 1] + factor.gk[1][0] * rq[0] + factor.gk[1][1] * rq[1],
        ];
        let xv = [
            factor.s[0][0] * rhs[0] + factor.s[0][1] * rhs[1],
            factor.s[1][0] * rhs[0] + factor.s[1][1] * rhs[1],
        ];
        x[half + p] = xv[0];
        x[half + p + 1] = xv[1];
        x[p] = rq[0] + g * xv[0];
        x[p + 1] = rq[1] + g * xv[1];
    }
}

/// ROS34PW2 with block matrices and a cubic Hermite dense output.
#[derive(Debug, Clone)]
pub struct RosenbrockW<V: StateVector> {
    t: f64,
    y: V,
    /// `f(t, y)`, evaluated at the acceptance of the previous step.
    dydt: V,
    h: f64,
    tolerances: Tolerances<V>,
    limits: StepLimits,
    rejected_last: bool,
    coefficients: Transformed,
    /// The blocks' positions and their linearisation at `(t, y)`.
    positions: Vec<usize>,
    blocks: Vec<StiffBlock>,
    factors: Vec<BlockFactor>,
    /// The `h gamma` the factors are for.
    factored_for: f64,
    /// Start and length of the last accepted step and its Hermite
    /// coefficients.
    t_old: f64,
    h_old: f64,
    dense: [V; 4],
    has_dense: bool,
    stages: [V; 4],
    stage: V,
    y_new: V,
    stats: OdeStats,
    block_stats: BlockStats,
}

impl<V: StateVector> RosenbrockW<V> {
    /// Starts at `(t0, y0)` with a first step of a hundredth of the
    /// largest.
    pub fn new<S: OdeSystem<V> + StiffBlocks>(
        system: &S,
        t0: f64,
        y0: V,
        tolerances: Tolerances<V>,
        limits: StepLimits,
    ) -> Self {
        assert_eq!(
            y0.as_slice().len(),
            tolerances.absolute.as_slice().len(),
            "one absolute tolerance per state component"
        );
        let zeros = y0.zeros_like();
        let mut dydt = zeros.clone();
        system.rhs(t0, &y0, &mut dydt);
        let count = system.block_count();
        let mut stepper = Self {
            t: t0,
            y: y0,
            dydt,
            h: 1e-2 * limits.max_step.min(1e-3),
            tolerances,
            limits,
            rejected_last: false,
            coefficients: Transformed::new(),
            positions: (0..count).map(|b| system.block_position(b)).collect(),
            blocks: vec![StiffBlock::default(); count],
            factors: vec![BlockFactor::default(); count],
            factored_for: f64::NAN,
            t_old: t0,
            h_old: 0.0,
            dense: std::array::from_fn(|_| zeros.clone()),
            has_dense: false,
            stages: std::array::from_fn(|_| zeros.clone()),
            stage: zeros.clone(),
            y_new: zeros,
            stats: OdeStats {
                rhs_evals: 1,
                ..OdeStats::default()
            },
            block_stats: BlockStats::default(),
        };
        stepper.linearise(system);
        stepper
    }

    fn linearise<S: StiffBlocks>(&mut self, system: &S) {
        system.stiff_blocks(self.t, self.y.as_slice(), &mut self.blocks);
        self.factored_for = f64::NAN;
        self.block_stats.linearisations += 1;
    }

    /// Re-evaluates the derivative at the current state as seen just after
    /// `t_after`: a step that ended on a discontinuity of the right-hand
    /// side ended with the derivative from before it.
    pub fn restart_after<S: OdeSystem<V>>(&mut self, system: &S, t_after: f64) {
        system.rhs(t_after, &self.y, &mut self.dydt);
        self.stats.rhs_evals += 1;
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn state(&self) -> &V {
        &self.y
    }

    pub fn stats(&self) -> OdeStats {
        self.stats
    }

    pub fn block_stats(&self) -> BlockStats {
        self.block_stats
    }

    /// The factors of `W = I - g J` for `g = h gamma`.
    fn factor(&mut self, g: f64) {
        if g == self.factored_for {
            return;
        }
        for (factor, block) in self.factors.iter_mut().zip(&self.blocks) {
            let (k, c) = (&block.stiffness, &block.damping);
            let m = |i: usize, j: usize| {
                let identity = if i == j { 1.0 } else { 0.0 };
                identity - g * c[i][j] - g * g * k[i][j]
            };
            let det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
            let inverse = 1.0 / det;
            factor.s = [
                [m(1, 1) * inverse, -m(0, 1) * inverse],
                [-m(1, 0) * inverse, m(0, 0) * inverse],
            ];
            factor.gk = [[g * k[0][0], g * k[0][1]], [g * k[1][0], g * k[1][1]]];
        }
        self.factored_for = g;
    }

    /// Takes one accepted step, never past `t_end`; afterwards
    /// [`Self::interpolate`] covers it.
    pub fn step<S: OdeSystem<V> + StiffBlocks>(
        &mut self,
        system: &S,
        t_end: f64,
    ) -> Result<(), OdeError> {
        use tableau::*;
        let co = self.coefficients;
        loop {
            let (h, last) = self.limits.next_step(self.t, self.h, t_end, &self.stats)?;
            let t = self.t;
            let t_new = if last { t_end } else { t + h };
            let g = h * GAMMA;
            self.factor(g);
            let n = self.y.as_slice().len();
            for i in 0..STAGES {
                // The stage's derivative, then its `u_i`, into `stages[i]`.
                let (done, rest) = self.stages.split_at_mut(i);
                let x = rest[0].as_mut_slice();
                if i == 0 {
                    x.copy_from_slice(self.dydt.as_slice());
                } else {
                    {
                        let (y, stage) = (self.y.as_slice(), self.stage.as_mut_slice());
                        stage.copy_from_slice(y);
                        for (j, u) in done.iter().enumerate() {
                            let (a, u) = (co.a[i][j], u.as_slice());
                            for k in 0..n {
                                stage[k] += a * u[k];
                            }
                        }
                    }
                    system.rhs(t + co.alpha[i] * h, &self.stage, &mut rest[0]);
                    self.stats.rhs_evals += 1;
                }
                let x = rest[0].as_mut_slice();
                for k in 0..n {
                    x[k] *= g;
                }
                for (j, u) in done.iter().enumerate() {
                    let (c, u) = (GAMMA * co.c[i][j], u.as_slice());
                    for k in 0..n {
                        x[k] += c * u[k];
                    }
                }
                solve(&self.factors, &self.positions, x, g);
                self.block_stats.block_solves += self.factors.len();
            }
            // The solution, and the error of the embedded one.
            {
                let (y, y_new) = (self.y.as_slice(), self.y_new.as_mut_slice());
                let error = self.stage.as_mut_slice();
                let [u0, u1, u2, u3] = &self.stages;
                let (u0, u1, u2, u3) = (u0.as_slice(), u1.as_slice(), u2.as_slice(), u3.as_slice());
                for k in 0..n {
                    y_new[k] = y[k]
                        + co.m[0] * u0[k]
                        + co.m[1] * u1[k]
                        + co.m[2] * u2[k]
                        + co.m[3] * u3[k];
                    error[k] =
                        co.e[0] * u0[k] + co.e[1] * u1[k] + co.e[2] * u2[k] + co.e[3] * u3[k];
                }
            }
            // The estimate filtered through `W^-1` (Shampine 1982; Hairer &
            // Wanner IV.8): a ball mode the step does not resolve is damped
            // by the L-stable solution, and the raw estimate would call the
            // damping an error; for small `h gamma` the filter is the identity.
            solve(&self.factors, &self.positions, self.stage.as_mut_slice(), g);
            self.block_stats.block_solves += self.factors.len();
            let mut sum = 0.0;
            {
                let (y, y_new) = (self.y.as_slice(), self.y_new.as_slice());
                let (error, absolute) =
                    (self.stage.as_slice(), self.tolerances.absolute.as_slice());
                for k in 0..n {
                    let scale =
                        absolute[k] + self.tolerances.relative * y[k].abs().max(y_new[k].abs());
                    sum += (error[k] / scale) * (error[k] / scale);
                }
            }
            let err = (sum / n as f64).sqrt();
            if !err.is_finite() {
                if h < 1e-12 {
                    return Err(OdeError::NonFinite { time: t });
                }
                self.stats.rejected_steps += 1;
                self.h = h * MAX_SHRINK;
                self.rejected_last = true;
                continue;
            }
            let growth = (SAFETY * err.max(1e-10).powf(-EXPONENT)).clamp(MAX_SHRINK, MAX_GROWTH);
            if err <= 1.0 {
                let h_next = if self.rejected_last {
                    (h * growth).min(h)
                } else {
                    h * growth
                };
                self.rejected_last = false;
                // The end's derivative: the Hermite interpolant's, and the
                // next step's first stage.
                system.rhs(t_new, &self.y_new, &mut self.stage);
                self.stats.rhs_evals += 1;
                {
                    let (y, y_new) = (self.y.as_slice(), self.y_new.as_slice());
                    let (f0, f1) = (self.dydt.as_slice(), self.stage.as_slice());
                    let [d0, d1, d2, d3] = &mut self.dense;
                    let (d0, d1, d2, d3) = (
                        d0.as_mut_slice(),
                        d1.as_mut_slice(),
                        d2.as_mut_slice(),
                        d3.as_mut_slice(),
                    );
                    for k in 0..n {
                        let difference = y_new[k] - y[k];
                        let start = h * f0[k] - difference;
                        d0[k] = y[k];
                        d1[k] = difference;
                        d2[k] = start;
                        d3[k] = difference - h * f1[k] - start;
                    }
                }
                self.has_dense = true;
                self.t_old = t;
                self.h_old = h;
                self.t = t_new;
                std::mem::swap(&mut self.y, &mut self.y_new);
                std::mem::swap(&mut self.dydt, &mut self.stage);
                self.h = h_next;
                self.stats.accepted_steps += 1;
                if self.stats.accepted_steps.is_multiple_of(RELINEARISE_EVERY) {
                    self.linearise(system);
                }
                return Ok(());
            }
            self.stats.rejected_steps += 1;
            self.h = h * growth.min(1.0);
            self.rejected_last = true;
        }
    }

    /// The state at `t` inside the last accepted step (cubic Hermite);
    /// before any step, the current state.
    pub fn interpolate(&self, t: f64, out: &mut V) {
        if !self.has_dense {
            out.clone_from(&self.y);
            return;
        }
        let theta = (t - self.t_old) / self.h_old;
        let theta1 = 1.0 - theta;
        let [d0, d1, d2, d3] = &self.dense;
        let (d0, d1, d2, d3) = (d0.as_slice(), d1.as_slice(), d2.as_slice(), d3.as_slice());
        for (k, o) in out.as_mut_slice().iter_mut().enumerate() {
            *o = d0[k] + theta * (d1[k] + theta1 * (d2[k] + theta * d3[k]));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::tableau::*;
    use super::*;

    fn close(value: f64, expected: f64) -> bool {
        (value - expected).abs() < 1e-12
    }

    /// The published coefficients meet the order conditions of a
    /// Rosenbrock-W method (any matrix in place of the Jacobian) up to
    /// order three, the embedded ones up to order two. For the linear
    /// problem `y' = L y` with the matrix `A`, `k_i = h L (y + sum_j
    /// alpha_ij k_j) + h A sum_{j<=i} G_ij k_j` (`G` = `Gamma` with its
    /// diagonal): matching `exp(h L)` term by term with `L` and `A` not
    /// commuting gives the conditions on `b`, `alpha_i`, `g_i = sum_{j<=i}
    /// G_ij`; `sum b_i alpha_i^2 = 1/3` is the nonlinear one.
    #[test]
    fn ros34pw2_meets_the_w_method_order_conditions() {
        let mut big_gamma = GAMMA_BELOW;
        for (i, row) in big_gamma.iter_mut().enumerate() {
            row[i] = GAMMA;
        }
        let alpha: [f64; 4] = std::array::from_fn(|i| ALPHA[i].iter().sum());
        let g: [f64; 4] = std::array::from_fn(|i| big_gamma[i].iter().sum());
        let sum = |f: &dyn Fn(usize) -> f64| (0..STAGES).map(f).sum::<f64>();
        let double = |b: &[f64; 4], m: &[[f64; 4]; 4], v: &[f64; 4]| {
            sum(&|i| b[i] * sum(&|j| m[i][j] * v[j]))
        };
        for b in [&B, &B_HAT] {
            assert!(close(sum(&|i| b[i]), 1.0));
            assert!(close(sum(&|i| b[i] * alpha[i]), 0.5));
            assert!(close(sum(&|i| b[i] * g[i]), 0.0));
        }
        let b = &B;
        assert!(close(sum(&|i| b[i] * alpha[i] * alpha[i]), 1.0 / 3.0));
        assert!(close(double(b, &ALPHA, &alpha), 1.0 / 6.0));
        assert!(close(double(b, &ALPHA, &g), 0.0));
        assert!(close(double(b, &big_gamma, &alpha), 0.0));
        assert!(close(double(b, &big_gamma, &g), 0.0));
        // The classical form of the last two (exact Jacobian):
        // `sum b_i beta'_i = 1/2 - gamma`.
        let beta: [f64; 4] = std::array::from_fn(|i| alpha[i] + g[i] - GAMMA);
        assert!(close(sum(&|i| b[i] * beta[i]), 0.5 - GAMMA));
        // Stiffly accurate: the last stage's row is the solution's.
        for j in 0..STAGES {
            let row = ALPHA[3][j] + big_gamma[3][j];
            assert!(close(row, B[j]), "b_{j} = {} against {row}", B[j]);
        }
    }

    /// A stiff oscillator pair: a slow, lightly damped mode (the ring) and
    /// a fast, stiff one (the ball) it drives, as a block. `exact` says
    /// whether the block holds the fast row's true Jacobian or only half
    /// its damping, as the ball-resolved model's blocks leave out part of
    /// the dashpots' derivatives.
    struct Pair {
        exact: bool,
    }

    const SLOW: f64 = 2.0 * std::f64::consts::PI * 50.0;
    const FAST: f64 = 2.0 * std::f64::consts::PI * 20000.0;

    impl OdeSystem<[f64; 4]> for Pair {
        // State: slow position, fast position, slow velocity, fast velocity;
        // the fast one follows the slow one's position.
        fn rhs(&self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
            dydt[0] = y[2];
            dydt[1] = y[3];
            dydt[2] = -SLOW * SLOW * y[0] - 0.02 * SLOW * y[2];
            dydt[3] = -FAST * FAST * (y[1] - y[0]) - 0.1 * FAST * y[3];
        }
    }

    impl StiffBlocks for Pair {
        fn block_count(&self) -> usize {
            1
        }
        fn block_position(&self, _block: usize) -> usize {
            0
        }
        fn stiff_blocks(&self, _t: f64, _y: &[f64], blocks: &mut [StiffBlock]) {
            let damping = if self.exact { 1.0 } else { 0.5 };
            // Positions 0 and 1 with velocities 2 and 3: the slow rows are
            // in the block too, left at zero (explicit).
            blocks[0] = StiffBlock {
                stiffness: [[0.0, 0.0], [FAST * FAST, -FAST * FAST]],
                damping: [[0.0, 0.0], [0.0, -damping * 0.1 * FAST]],
            };
        }
    }

    /// The error at `t = 0.05` of fixed steps `h` (an error control that
    /// accepts everything) against a run at a fifth of the step.
    fn fixed_step_error(system: &Pair, h: f64) -> f64 {
        let run = |h: f64| {
            let mut stepper = RosenbrockW::new(
                system,
                0.0,
                [1.0, 1.0, 0.0, 0.0],
                Tolerances {
                    relative: 1e30,
                    absolute: [1e30; 4],
                },
                StepLimits {
                    max_step: h,
                    max_steps: 10_000_000,
                },
            );
            stepper.h = h;
            let count = (0.05 / h).round() as usize;
            for k in 1..=count {
                stepper.step(system, k as f64 * h).unwrap();
            }
            *stepper.state()
        };
        let (coarse, fine) = (run(h), run(h / 5.0));
        (coarse[0] - fine[0]).abs() + (coarse[1] - fine[1]).abs()
    }

    #[test]
    fn ros34pw2_converges_at_third_order_with_an_inexact_block() {
        // Steps far beyond the fast mode's explicit limit (2/FAST = 6e-5 s).
        for exact in [true, false] {
            let system = Pair { exact };
            let coarse = fixed_step_error(&system, 4e-4);
            let fine = fixed_step_error(&system, 2e-4);
            let order = (coarse / fine).log2();
            assert!(
                (2.6..3.6).contains(&order),
                "exact {exact}: order {order} ({coarse:e}, {fine:e})"
            );
        }
    }

    #[test]
    fn rosenbrock_dense_output_follows_the_oscillator_under_error_control() {
        let system = Pair { exact: true };
        let mut stepper = RosenbrockW::new(
            &system,
            0.0,
            [1.0, 1.0, 0.0, 0.0],
            Tolerances {
                relative: 1e-5,
                absolute: [1e-7; 4],
            },
            StepLimits {
                max_step: 1e-3,
                max_steps: 1_000_000,
            },
        );
        let wd = SLOW * (1.0 - 1e-4f64).sqrt();
        let exact = |t: f64| {
            let decay = (-0.01 * SLOW * t).exp();
            decay * ((wd * t).cos() + 0.01 * SLOW / wd * (wd * t).sin())
        };
        let mut out = [0.0; 4];
        let mut worst: f64 = 0.0;
        for k in 1..=500 {
            let t = k as f64 * 1.37e-4;
            while stepper.time() < t {
                stepper.step(&system, 0.0685).unwrap();
            }
            stepper.interpolate(t, &mut out);
            worst = worst.max((out[0] - exact(t)).abs());
        }
        assert!(worst < 1e-4, "worst {worst}");
        // The fast mode would hold an explicit method under 3.4 / FAST.
        let mean_step = 0.0685 / stepper.stats().accepted_steps as f64;
        assert!(mean_step > 3.4 / FAST, "mean step {mean_step}");
        // The counts the benchmark derives from the steps.
        let (stats, blocks) = (stepper.stats(), stepper.block_stats());
        assert_eq!(
            blocks.linearisations,
            stats.accepted_steps / RELINEARISE_EVERY + 1
        );
        assert_eq!(
            blocks.block_solves,
            5 * (stats.accepted_steps + stats.rejected_steps)
        );
    }
}
