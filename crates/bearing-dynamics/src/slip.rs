//! Slip of the rolling elements against the cage kinematics, docs/model.md
//! section 11: a mean slip (the cage turning a fraction `s` slower than
//! its kinematic speed), a random fluctuation of the cage speed, and an
//! independent jitter of each ball in its pocket.
//!
//! Measured records are not strictly periodic: the balls slip 1-2 %
//! against the cage kinematics, so the defect impacts jitter and the
//! envelope's harmonics smear (Antoni and Randall's cyclostationary model
//! of bearing signals). A random deviation drawn per integrator step would
//! make the right-hand side discontinuous, which the adaptive integrator
//! pays for in rejected steps and the event times could not follow. Here
//! both random processes are sums of sinusoids with random frequencies and
//! phases, fixed once per case by a seed ([`SlipProcess::new`]) and
//! evaluated in closed form: the cage angle and every ball's offset are
//! smooth (every derivative exists) functions of the kinematic time, the
//! event times are roots of those functions, and the same case and seed
//! give the same record bit for bit.
//!
//! With `K` terms of amplitude `sqrt(2 / K)` and frequencies `omega_k =
//! |N(0, 1)| / T_c` (truncated at `4 / T_c`), the process has unit mean
//! square, over a long record exactly (the cross terms average out), and
//! the Gaussian autocorrelation `exp(-tau^2 / (2 T_c^2))`: `T_c` is its
//! correlation time. The frequencies are drawn from the seed alone, so a
//! sweep over a standard deviation scales one realisation.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal, Uniform};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The slip of one case, as the case file gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Slip {
    /// Mean slip `s`: the cage turns at `(1 - s) omega_c`.
    pub mean: f64,
    /// Relative standard deviation `sigma_c` of the cage speed about its
    /// mean.
    pub cage_std: f64,
    /// Correlation time `T_c` of the cage fluctuation and the ball jitter
    /// (s, kinematic time).
    pub correlation_time: f64,
    /// Standard deviation of each ball's angular offset in its pocket, as a
    /// fraction of the ball spacing `2 pi / Z`.
    pub ball_jitter: f64,
    /// Selects the random frequencies and phases.
    pub seed: u64,
}

/// The largest mean slip a case may have.
pub const MAX_MEAN_SLIP: f64 = 0.1;
/// The largest relative standard deviation of the cage speed.
pub const MAX_CAGE_STD: f64 = 0.05;
/// The largest ball jitter, a fraction of the ball spacing.
pub const MAX_BALL_JITTER: f64 = 0.05;
/// Terms of the cage fluctuation.
pub const CAGE_TERMS: usize = 32;
/// Terms of each ball's jitter.
pub const JITTER_TERMS: usize = 8;
/// Frequencies are drawn up to this many times `1 / T_c`.
const FREQUENCY_CUTOFF: f64 = 4.0;

impl Slip {
    /// Every field within its range: `(field, message)` of the first that
    /// is not. `cage_speed` (rad/s) is the kinematic `omega_c` of
    /// `ball_count` balls, against which the jitter's speed is bounded.
    pub fn validate(
        &self,
        cage_speed: f64,
        ball_count: usize,
    ) -> Result<(), (&'static str, String)> {
        let range = |field, value: f64, high: f64| {
            if value.is_finite() && (0.0..high).contains(&value) {
                Ok(())
            } else {
                Err((field, format!("must be in [0, {high}), got {value}")))
            }
        };
        range("mean", self.mean, MAX_MEAN_SLIP)?;
        range("cage_std", self.cage_std, MAX_CAGE_STD)?;
        range("ball_jitter", self.ball_jitter, MAX_BALL_JITTER)?;
        let t_c = self.correlation_time;
        if !(t_c.is_finite() && t_c > 0.0) {
            return Err(("correlation_time", format!("must be positive, got {t_c}")));
        }
        // The balls must keep moving forwards: the cage's slowest rate
        // less the jitter's fastest stays above half the slowest rate.
        let slowest = self.slowest_cage_rate();
        let fastest_jitter = self.jitter_rate_bound(ball_count);
        if fastest_jitter > 0.5 * slowest * cage_speed {
            return Err((
                "correlation_time",
                format!(
                    "{t_c} s is too short for a ball jitter of {}: a ball could move against its cage's turning; \
                     at least {:.3e} s",
                    self.ball_jitter,
                    t_c * fastest_jitter / (0.5 * slowest * cage_speed)
                ),
            ));
        }
        Ok(())
    }

    /// Whether the cage and balls follow the kinematics exactly.
    pub fn is_none(&self) -> bool {
        self.mean == 0.0 && self.cage_std == 0.0 && self.ball_jitter == 0.0
    }

    /// The lowest the cage's rate over its kinematic rate can be: `1 - s -
    /// sigma_c sqrt(2 K)`, the terms all in phase.
    pub fn slowest_cage_rate(&self) -> f64 {
        1.0 - self.mean - self.cage_std * (2.0 * CAGE_TERMS as f64).sqrt()
    }

    /// The most a ball's jitter can move it against the cage (rad/s):
    /// every term at the cut-off frequency and in phase.
    fn jitter_rate_bound(&self, ball_count: usize) -> f64 {
        let spacing = 2.0 * PI / ball_count as f64;
        let amplitude = self.ball_jitter * spacing * (2.0 / JITTER_TERMS as f64).sqrt();
        amplitude * JITTER_TERMS as f64 * FREQUENCY_CUTOFF / self.correlation_time
    }
}

/// One sinusoid `amplitude cos(rate tau + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    amplitude: f64,
    /// rad/s of kinematic time.
    rate: f64,
    phase: f64,
}

/// A case's slip as the models evaluate it: the cage's angle and rate and
/// every ball's offset as closed-form functions of the kinematic time.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipProcess {
    /// `1 - s`.
    mean_rate: f64,
    /// The cage speed's relative fluctuation `x(tau) = sum a_k cos(omega_k
    /// tau + phi_k)`, `a_k = sigma_c sqrt(2 / K)`.
    cage: Vec<Term>,
    /// Each ball's offset `epsilon_j(tau)` (rad), `JITTER_TERMS` terms a
    /// ball; empty without jitter.
    jitter: Vec<Term>,
    /// `sum a_k sin(phi_k) / omega_k`, so that `c(0) = 0`.
    origin: f64,
    /// The highest cage term frequency (rad/s), 0 without terms.
    fastest: f64,
}

/// How far the cage's Taylor series ([`SlipProcess::cage_series`]) is
/// used: `omega_max h` at most this, where its first neglected term is
/// under `3e-9 a_k / omega_k` per term.
pub const SERIES_REACH: f64 = 0.05;

impl SlipProcess {
    /// The process of `slip` for `ball_count` balls. Cage terms are drawn
    /// first, then each ball's, all from one ChaCha8 stream of the seed.
    pub fn new(slip: &Slip, ball_count: usize) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(slip.seed);
        let phase = Uniform::new(0.0, 2.0 * PI).expect("a finite range");
        let t_c = slip.correlation_time;
        let mut draw = |amplitude: f64| {
            let normal: f64 = loop {
                let n: f64 = StandardNormal.sample(&mut rng);
                if n.abs() <= FREQUENCY_CUTOFF && n != 0.0 {
                    break n.abs();
                }
            };
            Term {
                amplitude,
                rate: normal / t_c,
                phase: phase.sample(&mut rng),
            }
        };
        let cage_amplitude = slip.cage_std * (2.0 / CAGE_TERMS as f64).sqrt();
        let cage = (0..CAGE_TERMS).map(|_| draw(cage_amplitude)).collect();
        let spacing = 2.0 * PI / ball_count as f64;
        let jitter_amplitude = slip.ball_jitter * spacing * (2.0 / JITTER_TERMS as f64).sqrt();
        let jitter = if slip.ball_jitter > 0.0 {
            (0..ball_count * JITTER_TERMS)
                .map(|_| draw(jitter_amplitude))
                .collect()
        } else {
            Vec::new()
        };
        let cage: Vec<Term> = if slip.cage_std > 0.0 {
            cage
        } else {
            Vec::new()
        };
        Self {
            mean_rate: 1.0 - slip.mean,
            origin: cage
                .iter()
                .map(|t| t.amplitude / t.rate * crate::fastmath::sin_cos(t.phase).0)
                .sum(),
            fastest: cage.iter().map(|t| t.rate).fold(0.0, f64::max),
            cage,
            jitter,
        }
    }

    /// Whether the balls move in their pockets (else they keep the cage's
    /// even spacing).
    pub fn has_jitter(&self) -> bool {
        !self.jitter.is_empty()
    }

    /// `1 - s`.
    pub fn mean_rate(&self) -> f64 {
        self.mean_rate
    }

    /// The least [`Self::cage_rate`] can be: `1 - s - sum |a_k|`.
    pub fn slowest_rate_bound(&self) -> f64 {
        self.mean_rate - self.cage.iter().map(|t| t.amplitude.abs()).sum::<f64>()
    }

    /// The most any ball's offset can change per second of kinematic
    /// time (rad/s): `sum |b omega|` of the fastest ball.
    pub fn jitter_rate_bound(&self) -> f64 {
        self.jitter
            .chunks(JITTER_TERMS)
            .map(|c| c.iter().map(|t| (t.amplitude * t.rate).abs()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// The cage's turn since `tau = 0` over its kinematic speed, the
    /// "cage time" `(1 - s) tau + sum a_k (sin(omega_k tau + phi_k) - sin
    /// phi_k) / omega_k` (s): the cage angle is `theta_0 + omega_c` times
    /// it.
    #[inline]
    pub fn cage_time(&self, tau: f64) -> f64 {
        let mut sum = 0.0;
        for term in &self.cage {
            sum += term.amplitude / term.rate
                * crate::fastmath::sin_cos(term.rate * tau + term.phase).0;
        }
        self.mean_rate * tau + (sum - self.origin)
    }

    /// `c(tau)` and its Taylor coefficients there, `[c, c', c''/2,
    /// c'''/6, c''''/24]`: one sine and cosine a term for a whole
    /// integrator step, whose evaluations then take `c(tau + h)` as the
    /// polynomial in `h` while `omega_max |h| <= SERIES_REACH`
    /// ([`Self::series_reach`]).
    pub fn cage_series(&self, tau: f64) -> [f64; 5] {
        let (mut c0, mut c1, mut c2, mut c3, mut c4) = (0.0, self.mean_rate, 0.0, 0.0, 0.0);
        for t in &self.cage {
            let (sin, cos) = crate::fastmath::sin_cos(t.rate * tau + t.phase);
            let w = t.rate;
            c0 += t.amplitude / w * sin;
            c1 += t.amplitude * cos;
            c2 -= t.amplitude * w * sin / 2.0;
            c3 -= t.amplitude * w * w * cos / 6.0;
            c4 += t.amplitude * w * w * w * sin / 24.0;
        }
        [self.mean_rate * tau + (c0 - self.origin), c1, c2, c3, c4]
    }

    /// The largest `|h|` (s) for which [`Self::cage_series`] is used.
    pub fn series_reach(&self) -> f64 {
        if self.fastest > 0.0 {
            SERIES_REACH / self.fastest
        } else {
            f64::INFINITY
        }
    }

    /// `d cage_time / d tau = 1 - s + x(tau)`: the cage's rate over its
    /// kinematic rate.
    #[inline]
    pub fn cage_rate(&self, tau: f64) -> f64 {
        let mut sum = self.mean_rate;
        for term in &self.cage {
            sum += term.amplitude * crate::fastmath::sin_cos(term.rate * tau + term.phase).1;
        }
        sum
    }

    /// Ball `ball`'s offset from its even place in the cage, `epsilon_j(tau)
    /// = sum b cos(omega tau + phi)` (rad).
    #[inline]
    pub fn ball_offset(&self, ball: usize, tau: f64) -> f64 {
        self.ball_terms(ball)
            .iter()
            .map(|t| t.amplitude * crate::fastmath::sin_cos(t.rate * tau + t.phase).1)
            .sum()
    }

    /// `d epsilon_j / d tau` (rad/s).
    #[inline]
    pub fn ball_offset_rate(&self, ball: usize, tau: f64) -> f64 {
        self.ball_terms(ball)
            .iter()
            .map(|t| -t.amplitude * t.rate * crate::fastmath::sin_cos(t.rate * tau + t.phase).0)
            .sum()
    }

    fn ball_terms(&self, ball: usize) -> &[Term] {
        if self.jitter.is_empty() {
            &[]
        } else {
            &self.jitter[ball * JITTER_TERMS..(ball + 1) * JITTER_TERMS]
        }
    }
}

/// The first `tau > start` at which the increasing function `g` (with
/// derivative `dg`) reaches `level`, `g(start) < level`: Newton's method
/// from `guess`, kept in a bracket and bisected where a step leaves it.
/// `upper` is a time by which `g` is known to have got there.
pub fn increasing_root(
    g: impl Fn(f64) -> f64,
    dg: impl Fn(f64) -> f64,
    level: f64,
    start: f64,
    guess: f64,
    upper: f64,
) -> f64 {
    let (mut low, mut high) = (start, upper);
    let mut tau = guess.clamp(low, high);
    for _ in 0..100 {
        let value = g(tau) - level;
        if value < 0.0 {
            low = tau;
        } else {
            high = tau;
        }
        let slope = dg(tau);
        let mut next = tau - value / slope;
        if !(next > low && next < high && slope.is_finite() && slope > 0.0) {
            next = 0.5 * (low + high);
        }
        if (next - tau).abs() <= 4.0 * f64::EPSILON * tau.abs().max(1e-3) || high - low <= 0.0 {
            return next;
        }
        tau = next;
    }
    tau
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slip(seed: u64) -> Slip {
        Slip {
            mean: 0.01,
            cage_std: 0.02,
            correlation_time: 0.01,
            ball_jitter: 0.01,
            seed,
        }
    }

    /// The cage time is the integral of the cage rate; the offsets' rates
    /// are their derivatives.
    #[test]
    fn the_closed_forms_are_integrals_and_derivatives() {
        let process = SlipProcess::new(&slip(7), 9);
        let h = 1e-6;
        for k in 0..200 {
            let tau = 0.0037 * k as f64;
            let numeric = (process.cage_time(tau + h) - process.cage_time(tau - h)) / (2.0 * h);
            assert!(
                (numeric - process.cage_rate(tau)).abs() < 1e-7,
                "tau = {tau}"
            );
            let numeric =
                (process.ball_offset(4, tau + h) - process.ball_offset(4, tau - h)) / (2.0 * h);
            assert!(
                (numeric - process.ball_offset_rate(4, tau)).abs() < 1e-7,
                "tau = {tau}"
            );
        }
        assert_eq!(process.cage_time(0.0), 0.0);
    }

    /// Over a long record the cage rate's fluctuation has the standard
    /// deviation set, and its mean is `1 - s`.
    #[test]
    fn the_fluctuation_has_the_standard_deviation_set() {
        for seed in 0..4 {
            let process = SlipProcess::new(&slip(seed), 9);
            let (n, dt) = (200_000, 1e-4);
            let rates: Vec<f64> = (0..n).map(|k| process.cage_rate(k as f64 * dt)).collect();
            let mean = rates.iter().sum::<f64>() / n as f64;
            let std = (rates.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
            assert!((mean - 0.99).abs() < 2e-3, "seed {seed}: mean {mean}");
            assert!((std / 0.02 - 1.0).abs() < 0.1, "seed {seed}: std {std}");
        }
    }

    #[test]
    fn seeds_give_different_reproducible_processes() {
        let (a, b) = (SlipProcess::new(&slip(1), 9), SlipProcess::new(&slip(2), 9));
        assert_eq!(a, SlipProcess::new(&slip(1), 9));
        assert_ne!(a.cage_time(0.3), b.cage_time(0.3));
    }

    #[test]
    fn the_root_is_found_to_round_off() {
        let process = SlipProcess::new(&slip(3), 9);
        let level = 0.25;
        let tau = increasing_root(
            |t| process.cage_time(t),
            |t| process.cage_rate(t),
            level,
            0.0,
            level,
            level / process.slowest_rate_bound(),
        );
        assert!((process.cage_time(tau) - level).abs() < 1e-14);
    }

    #[test]
    fn ranges_are_checked() {
        let bad = |s: Slip| s.validate(75.0, 9).unwrap_err().0;
        assert_eq!(
            bad(Slip {
                mean: 0.2,
                ..slip(0)
            }),
            "mean"
        );
        assert_eq!(
            bad(Slip {
                cage_std: -0.01,
                ..slip(0)
            }),
            "cage_std"
        );
        assert_eq!(
            bad(Slip {
                correlation_time: f64::NAN,
                ..slip(0)
            }),
            "correlation_time"
        );
        // A jitter this fast would run a ball backwards.
        assert_eq!(
            bad(Slip {
                correlation_time: 1e-5,
                ..slip(0)
            }),
            "correlation_time"
        );
        assert!(slip(0).validate(75.0, 9).is_ok());
    }
}
