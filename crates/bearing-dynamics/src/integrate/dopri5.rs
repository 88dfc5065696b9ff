//! An adaptive explicit Runge-Kutta integrator with error control and dense
//! output: Dormand-Prince 5(4) (Dormand & Prince 1980; step control and
//! continuous extension as in Hairer, Norsett & Wanner, "Solving Ordinary
//! Differential Equations I", 2nd ed., section II.5 and II.6, code DOPRI5).
//!
//! Why this method: defect impacts are short events between long smooth
//! stretches, so a fixed step wastes most of its work; an embedded error
//! estimate shrinks the step at an impact and grows it between, and the
//! continuous extension delivers the state at every sample time without
//! tying the step to the sample rate. The stage buffers are allocated once,
//! so a step allocates nothing.
//!
//! One algorithm, one file: the tableau, the stepper with its step-size
//! controller and continuous extension, and their tests against an
//! oscillator with a known solution.

// The stage formulas combine several arrays component by component; index
// loops read like the tableau they implement.
#![allow(clippy::needless_range_loop)]

use super::ode::{OdeSystem, StateVector};
use crate::fastmath::{exp_moderate, ln_positive};

/// Error control: a step is accepted when the RMS over components of
/// `err_i / (absolute_i + relative max(|y_old_i|, |y_new_i|))` is at most 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances<V> {
    pub relative: f64,
    pub absolute: V,
}

/// Step limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimits {
    /// Largest step (s).
    pub max_step: f64,
    /// Accepted plus rejected steps after which integration gives up.
    pub max_steps: usize,
}

impl StepLimits {
    /// The size of the next try from `t` with the proposed step `h`, never
    /// past `t_end`, and whether it is the last; an error once `stats`
    /// count `max_steps` tries, or when the step has shrunk to round-off.
    #[inline(always)]
    pub fn next_step(
        &self,
        t: f64,
        h: f64,
        t_end: f64,
        stats: &OdeStats,
    ) -> Result<(f64, bool), OdeError> {
        let steps = stats.accepted_steps + stats.rejected_steps;
        if steps >= self.max_steps {
            return Err(OdeError::TooManySteps { time: t, steps });
        }
        let mut h = h.min(self.max_step);
        let last = t + h >= t_end;
        if last {
            h = t_end - t;
        }
        if h <= 1e-14 * t.abs().max(1e-3) {
            return Err(OdeError::StepSizeTooSmall { time: t, step: h });
        }
        Ok((h, last))
    }
}

/// Work done, for reports and benchmarks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct OdeStats {
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub rhs_evals: usize,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    #[error(
        "step size too small at time = {time:.6e} s (step {step:.3e} s): the solution is not smooth enough to integrate"
    )]
    StepSizeTooSmall { time: f64, step: f64 },
    #[error("the solution became non-finite (NaN or infinite) at time = {time:.6e} s")]
    NonFinite { time: f64 },
    #[error("gave up after {steps} steps at time = {time:.6e} s")]
    TooManySteps { time: f64, steps: usize },
}

/// The Dormand-Prince 5(4) coefficients.
mod tableau {
    pub const C2: f64 = 1.0 / 5.0;
    pub const C3: f64 = 3.0 / 10.0;
    pub const C4: f64 = 4.0 / 5.0;
    pub const C5: f64 = 8.0 / 9.0;
    pub const A21: f64 = 1.0 / 5.0;
    pub const A31: f64 = 3.0 / 40.0;
    pub const A32: f64 = 9.0 / 40.0;
    pub const A41: f64 = 44.0 / 45.0;
    pub const A42: f64 = -56.0 / 15.0;
    pub const A43: f64 = 32.0 / 9.0;
    pub const A51: f64 = 19372.0 / 6561.0;
    pub const A52: f64 = -25360.0 / 2187.0;
    pub const A53: f64 = 64448.0 / 6561.0;
    pub const A54: f64 = -212.0 / 729.0;
    pub const A61: f64 = 9017.0 / 3168.0;
    pub const A62: f64 = -355.0 / 33.0;
    pub const A63: f64 = 46732.0 / 5247.0;
    pub const A64: f64 = 49.0 / 176.0;
    pub const A65: f64 = -5103.0 / 18656.0;
    pub const A71: f64 = 35.0 / 384.0;
    pub const A73: f64 = 500.0 / 1113.0;
    pub const A74: f64 = 125.0 / 192.0;
    pub const A75: f64 = -2187.0 / 6784.0;
    pub const A76: f64 = 11.0 / 84.0;
    pub const E1: f64 = 71.0 / 57600.0;
    pub const E3: f64 = -71.0 / 16695.0;
    pub const E4: f64 = 71.0 / 1920.0;
    pub const E5: f64 = -17253.0 / 339200.0;
    pub const E6: f64 = 22.0 / 525.0;
    pub const E7: f64 = -1.0 / 40.0;
    pub const D1: f64 = -12715105075.0 / 11282082432.0;
    pub const D3: f64 = 87487479700.0 / 32700410799.0;
    pub const D4: f64 = -10690763975.0 / 1880347072.0;
    pub const D5: f64 = 701980252875.0 / 199316789632.0;
    pub const D6: f64 = -1453857185.0 / 822651844.0;
    pub const D7: f64 = 69997945.0 / 29380423.0;
    /// Step-size controller (Hairer's DOPRI5 defaults; the safety factor
    /// 0.9 is used as its logarithm, [`LN_SAFETY`]).
    pub const BETA: f64 = 0.04;
    pub const EXPONENT: f64 = 0.2 - BETA * 0.75;
    pub const MAX_GROWTH: f64 = 10.0;
    pub const MAX_SHRINK: f64 = 0.2;
    /// `ln 1e-4`: the previous error in the PI term is kept at least 1e-4.
    pub const MIN_LN_ERROR: f64 = -9.210_340_371_976_182;
    /// `ln 0.9`, the controller's safety factor.
    pub const LN_SAFETY: f64 = -0.105_360_515_657_826_28;
    /// An error norm under which the PI factor is at most 1 for any
    /// previous error (kept at least 1e-4): `err^EXPONENT <= SAFETY
    /// 1e-4^BETA` gives 0.0616.
    pub const CAPPED_ERROR: f64 = 0.06;
}

/// `sum v_i^2` in four running sums: a single one is a chain of dependent
/// additions, four latencies each.
#[inline]
fn sum_of_squares(v: &[f64]) -> f64 {
    let chunks = v.chunks_exact(4);
    let rest = chunks.remainder();
    let mut lanes = [0.0; 4];
    for chunk in chunks {
        for (lane, x) in lanes.iter_mut().zip(chunk) {
            *lane += x * x;
        }
    }
    rest.iter()
        .fold((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]), |sum, x| {
            sum + x * x
        })
}

/// Dormand-Prince 5(4) with its fourth-order continuous extension.
#[derive(Debug, Clone)]
pub struct Dopri5<V: StateVector> {
    t: f64,
    y: V,
    /// `f(t, y)`, kept from the last stage of the previous step (FSAL).
    dydt: V,
    h: f64,
    tolerances: Tolerances<V>,
    limits: StepLimits,
    /// `ln max(err, 1e-4)` of the last accepted step, for the PI term.
    previous_ln_error: f64,
    rejected_last: bool,
    /// Start and length of the last accepted step.
    t_old: f64,
    h_old: f64,
    /// Dense-output coefficients of the last accepted step.
    dense: [V; 5],
    has_dense: bool,
    /// Stage buffers, reused by every step.
    stages: [V; 6],
    stage: V,
    y_new: V,
    error: V,
    stats: OdeStats,
}

impl<V: StateVector> Dopri5<V> {
    /// Starts at `(t0, y0)`; the first step size is chosen by Hairer's
    /// starting-step heuristic.
    pub fn new<S: OdeSystem<V>>(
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
        let mut stepper = Self {
            t: t0,
            y: y0,
            dydt,
            h: 0.0,
            tolerances,
            limits,
            previous_ln_error: tableau::MIN_LN_ERROR,
            rejected_last: false,
            t_old: t0,
            h_old: 0.0,
            dense: std::array::from_fn(|_| zeros.clone()),
            has_dense: false,
            stages: std::array::from_fn(|_| zeros.clone()),
            stage: zeros.clone(),
            y_new: zeros.clone(),
            error: zeros,
            stats: OdeStats {
                rhs_evals: 1,
                ..OdeStats::default()
            },
        };
        stepper.h = stepper.initial_step(system);
        stepper
    }

    fn scale(&self, i: usize, y_old: f64, y_new: f64) -> f64 {
        self.tolerances.absolute.as_slice()[i]
            + self.tolerances.relative * y_old.abs().max(y_new.abs())
    }

    fn scaled_norm(&self, v: &[f64]) -> f64 {
        let y = self.y.as_slice();
        let sum: f64 = (0..v.len())
            .map(|i| (v[i] / self.scale(i, y[i], y[i])).powi(2))
            .sum();
        (sum / v.len() as f64).sqrt()
    }

    /// Hairer's `hinit`: a step whose Euler error is about the tolerance.
    fn initial_step<S: OdeSystem<V>>(&mut self, system: &S) -> f64 {
        let d0 = self.scaled_norm(self.y.as_slice());
        let d1 = self.scaled_norm(self.dydt.as_slice());
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(self.limits.max_step);
        let mut y1 = self.y.clone();
        for (y, f) in y1.as_mut_slice().iter_mut().zip(self.dydt.as_slice()) {
            *y += h0 * f;
        }
        let mut f1 = self.y.zeros_like();
        system.rhs(self.t + h0, &y1, &mut f1);
        self.stats.rhs_evals += 1;
        for (f, f0) in f1.as_mut_slice().iter_mut().zip(self.dydt.as_slice()) {
            *f -= f0;
        }
        let d2 = self.scaled_norm(f1.as_slice()) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(0.2)
        };
        (100.0 * h0).min(h1).min(self.limits.max_step)
    }

    /// Re-evaluates the derivative at the current state as seen just after
    /// time `t_after` (a moment past the current time): after a step that
    /// ended on a discontinuity of the right-hand side, the derivative the
    /// step ended with (first-same-as-last) is the one from before it.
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

    /// Takes one accepted step, never past `t_end`. Afterwards
    /// [`Self::interpolate`] covers the step just taken.
    #[inline(always)]
    pub fn step<S: OdeSystem<V>>(&mut self, system: &S, t_end: f64) -> Result<(), OdeError> {
        use tableau::*;
        loop {
            let (h, last) = self.limits.next_step(self.t, self.h, t_end, &self.stats)?;
            let t = self.t;
            let t_new = if last { t_end } else { t + h };
            let [k2, k3, k4, k5, k6, k7] = &mut self.stages;
            let (y, k1) = (self.y.as_slice(), self.dydt.as_slice());
            let n = y.len();
            {
                let stage = self.stage.as_mut_slice();
                for i in 0..n {
                    stage[i] = y[i] + h * A21 * k1[i];
                }
            }
            system.rhs(t + C2 * h, &self.stage, k2);
            {
                let (stage, k2) = (self.stage.as_mut_slice(), k2.as_slice());
                for i in 0..n {
                    stage[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
                }
            }
            system.rhs(t + C3 * h, &self.stage, k3);
            {
                let (stage, k2, k3) = (self.stage.as_mut_slice(), k2.as_slice(), k3.as_slice());
                for i in 0..n {
                    stage[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
                }
            }
            system.rhs(t + C4 * h, &self.stage, k4);
            {
                let (stage, k2, k3, k4) = (
                    self.stage.as_mut_slice(),
                    k2.as_slice(),
                    k3.as_slice(),
                    k4.as_slice(),
                );
                for i in 0..n {
                    stage[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
                }
            }
            system.rhs(t + C5 * h, &self.stage, k5);
            {
                let (stage, k2, k3, k4, k5) = (
                    self.stage.as_mut_slice(),
                    k2.as_slice(),
                    k3.as_slice(),
                    k4.as_slice(),
                    k5.as_slice(),
                );
                for i in 0..n {
                    stage[i] = y[i]
                        + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
                }
            }
            system.rhs(t_new, &self.stage, k6);
            {
                let (y_new, k3, k4, k5, k6) = (
                    self.y_new.as_mut_slice(),
                    k3.as_slice(),
                    k4.as_slice(),
                    k5.as_slice(),
                    k6.as_slice(),
                );
                for i in 0..n {
                    y_new[i] = y[i]
                        + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
                }
            }
            system.rhs(t_new, &self.y_new, k7);
            self.stats.rhs_evals += 6;
            {
                let (error, y_new) = (self.error.as_mut_slice(), self.y_new.as_slice());
                let (k3, k4, k5, k6, k7) = (
                    k3.as_slice(),
                    k4.as_slice(),
                    k5.as_slice(),
                    k6.as_slice(),
                    k7.as_slice(),
                );
                let absolute = self.tolerances.absolute.as_slice();
                for i in 0..n {
                    error[i] = h
                        * (E1 * k1[i]
                            + E3 * k3[i]
                            + E4 * k4[i]
                            + E5 * k5[i]
                            + E6 * k6[i]
                            + E7 * k7[i]);
                    let scale =
                        absolute[i] + self.tolerances.relative * y[i].abs().max(y_new[i].abs());
                    // The scaled error, squared and summed below: a loop
                    // with no running sum vectorises, divisions included.
                    error[i] /= scale;
                }
            }
            // The error norm `err` is the root of this mean square; the
            // controller takes its logarithm, so the root is never formed
            // (a square root and a division fewer between this step's error
            // and the next step's size).
            let mean_square = sum_of_squares(self.error.as_slice()) * (1.0 / n as f64);
            if !mean_square.is_finite() {
                if self.y_new.as_slice().iter().any(|v| !v.is_finite()) && h < 1e-12 {
                    return Err(OdeError::NonFinite { time: t });
                }
                // Treat as a failed step far outside the tolerance.
                self.stats.rejected_steps += 1;
                self.h = h * MAX_SHRINK;
                self.rejected_last = true;
                continue;
            }
            let ln_error = 0.5 * ln_positive(mean_square);
            if mean_square <= 1.0 {
                let h_next =
                    if h >= self.limits.max_step && mean_square <= CAPPED_ERROR * CAPPED_ERROR {
                        // The controller would grow this step past the cap
                        // whatever the previous error: skip its powers.
                        self.limits.max_step
                    } else {
                        // Accepted: PI control of the next step,
                        // `h SAFETY err^-EXPONENT previous^BETA` within the
                        // growth limits, as one exponential of logarithms:
                        // nothing but multiplications and additions between
                        // this step's error and the next step's size.
                        let growth = exp_moderate(
                            LN_SAFETY - EXPONENT * ln_error + BETA * self.previous_ln_error,
                        )
                        .clamp(MAX_SHRINK, MAX_GROWTH);
                        let h_next = h * growth;
                        if self.rejected_last {
                            h_next.min(h)
                        } else {
                            h_next
                        }
                    };
                self.previous_ln_error = ln_error.max(MIN_LN_ERROR);
                self.rejected_last = false;
                {
                    let y_new = self.y_new.as_slice();
                    let (k3, k4, k5, k6, k7) = (
                        k3.as_slice(),
                        k4.as_slice(),
                        k5.as_slice(),
                        k6.as_slice(),
                        k7.as_slice(),
                    );
                    let [d0, d1, d2, d3, d4] = &mut self.dense;
                    let (d0, d1, d2, d3, d4) = (
                        d0.as_mut_slice(),
                        d1.as_mut_slice(),
                        d2.as_mut_slice(),
                        d3.as_mut_slice(),
                        d4.as_mut_slice(),
                    );
                    for i in 0..n {
                        let difference = y_new[i] - y[i];
                        let bspl = h * k1[i] - difference;
                        d0[i] = y[i];
                        d1[i] = difference;
                        d2[i] = bspl;
                        d3[i] = difference - h * k7[i] - bspl;
                        d4[i] = h
                            * (D1 * k1[i]
                                + D3 * k3[i]
                                + D4 * k4[i]
                                + D5 * k5[i]
                                + D6 * k6[i]
                                + D7 * k7[i]);
                    }
                }
                self.has_dense = true;
                self.t_old = t;
                self.h_old = h;
                self.t = t_new;
                std::mem::swap(&mut self.y, &mut self.y_new);
                std::mem::swap(&mut self.dydt, k7);
                self.h = h_next;
                self.stats.accepted_steps += 1;
                return Ok(());
            }
            // Rejected: shrink and retry from the same point.
            self.stats.rejected_steps += 1;
            self.h = h * exp_moderate(LN_SAFETY - EXPONENT * ln_error).max(MAX_SHRINK);
            self.rejected_last = true;
        }
    }

    /// The state at `t` inside the last accepted step (fourth-order
    /// continuous extension); before any step, the current state.
    #[inline(always)]
    pub fn interpolate(&self, t: f64, out: &mut V) {
        if !self.has_dense {
            out.clone_from(&self.y);
            return;
        }
        let theta = (t - self.t_old) / self.h_old;
        let theta1 = 1.0 - theta;
        let [d0, d1, d2, d3, d4] = &self.dense;
        let (d0, d1, d2, d3, d4) = (
            d0.as_slice(),
            d1.as_slice(),
            d2.as_slice(),
            d3.as_slice(),
            d4.as_slice(),
        );
        for (i, o) in out.as_mut_slice().iter_mut().enumerate() {
            *o = d0[i] + theta * (d1[i] + theta1 * (d2[i] + theta * (d3[i] + theta1 * d4[i])));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::ode::Oscillator;

    #[test]
    fn controller_logarithms_are_the_constants_they_stand_for() {
        use tableau::*;
        assert!((MIN_LN_ERROR - 1e-4f64.ln()).abs() <= 2.0 * f64::EPSILON * 9.3);
        assert!((LN_SAFETY - 0.9f64.ln()).abs() <= 2.0 * f64::EPSILON * 0.11);
    }

    fn run(tol: f64) -> (f64, OdeStats) {
        let system = Oscillator {
            omega: 2.0 * std::f64::consts::PI * 50.0,
            zeta: 0.02,
        };
        let mut stepper = Dopri5::new(
            &system,
            0.0,
            [1.0, 0.0],
            Tolerances {
                relative: tol,
                absolute: [tol, tol * system.omega],
            },
            StepLimits {
                max_step: 1.0,
                max_steps: 1_000_000,
            },
        );
        // Compare the dense output on a grid that does not follow the steps.
        let mut worst: f64 = 0.0;
        let mut out = [0.0; 2];
        for k in 1..=2000 {
            let t = k as f64 * 1.0e-4 * 1.37;
            while stepper.time() < t {
                stepper.step(&system, 0.274).unwrap();
            }
            stepper.interpolate(t, &mut out);
            worst = worst.max((out[0] - system.exact(t)).abs());
        }
        (worst, stepper.stats())
    }

    #[test]
    fn dopri5_matches_the_damped_oscillator_and_converges_at_fifth_order() {
        let (coarse, coarse_stats) = run(1e-6);
        let (fine, fine_stats) = run(1e-9);
        assert!(coarse < 2e-5, "coarse error {coarse}");
        assert!(fine < 2e-8, "fine error {fine}");
        // A thousandfold tighter tolerance costs about 1000^(1/5) ~ 4 times
        // the steps for a fifth-order method.
        let ratio = fine_stats.accepted_steps as f64 / coarse_stats.accepted_steps as f64;
        assert!((2.5..6.5).contains(&ratio), "step ratio {ratio}");
    }

    #[test]
    fn dopri5_stops_exactly_at_the_end_time() {
        let system = Oscillator {
            omega: 1.0,
            zeta: 0.0,
        };
        let mut stepper = Dopri5::new(
            &system,
            0.0,
            [1.0, 0.0],
            Tolerances {
                relative: 1e-8,
                absolute: [1e-10; 2],
            },
            StepLimits {
                max_step: 0.5,
                max_steps: 10_000,
            },
        );
        while stepper.time() < 3.0 {
            stepper.step(&system, 3.0).unwrap();
        }
        assert_eq!(stepper.time(), 3.0);
        assert!((stepper.state()[0] - 3.0f64.cos()).abs() < 1e-7);
    }
}
