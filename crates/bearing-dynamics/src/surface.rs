//! What makes a healthy bearing vibrate (docs/model.md section 9): waviness
//! of the raceways and the balls, entered like a defect as an extra
//! clearance at each contact, and a rotating unbalance force on the shaft.
//!
//! A waviness harmonic of order `n`, amplitude `A` and phase `psi` on a
//! body is the deviation `A cos(n phi + psi)` of its surface from round at
//! the body's own angle `phi`, positive where material is missing, so
//! positive is extra clearance. At the contacts of ball `j`:
//!
//! - outer raceway (fixed): `phi = theta_j`;
//! - inner raceway (turning with the shaft): `phi = theta_j - omega_s t`;
//! - ball `j_w`: `phi = phi_b(t) = 2 pi BSF t` at its outer contact and
//!   `phi_b + pi` at its inner one.
//!
//! [`SurfaceTerms::raceway_clearances`] is the plain form, one cosine a
//! harmonic; [`WavinessTable`] is the form the rigid-ring kernel takes, one
//! sine and cosine a harmonic and evaluation, the balls' fixed offsets
//! tabulated.

use crate::defect::RacewayClearances;
use crate::kinematics::Orbit;
use serde::{Deserialize, Serialize};

/// Most balls a bearing with waviness may have: the kernel keeps every
/// ball's clearance in a buffer on the stack.
pub const MAX_WAVY_BALLS: usize = 64;

/// The body a waviness harmonic is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WavySurface {
    /// The outer raceway, fixed.
    Outer,
    /// The inner raceway, turning with the shaft.
    Inner,
    /// Ball `ball`.
    Ball { ball: usize },
}

/// One harmonic `A cos(n phi + psi)` of a surface's deviation from round.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Waviness {
    pub surface: WavySurface,
    /// Order `n`, waves per circumference (at least 1).
    pub order: u32,
    /// Amplitude `A` (m), positive is missing material at `phi = -psi / n`.
    pub amplitude: f64,
    /// Phase `psi` (rad).
    pub phase: f64,
}

/// A mass `m` at radius `e` turning with the shaft: the force
/// `m e omega_s^2 (cos(omega_s t + psi), sin(omega_s t + psi))` on the
/// shaft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Unbalance {
    /// `m e` (kg m).
    pub mass_radius: f64,
    /// Angle `psi` of the unbalance at `t = 0` (rad).
    pub phase: f64,
}

/// Everything beyond localized defects that a case's surfaces and shaft
/// add; empty by default, and an empty set leaves the model as it was.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SurfaceTerms {
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub waviness: Vec<Waviness>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unbalance: Option<Unbalance>,
}

/// A problem with one surface term; `field` relative to the term.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceError {
    pub field: String,
    pub message: String,
}

fn surface_error(field: String, message: String) -> SurfaceError {
    SurfaceError { field, message }
}

impl SurfaceTerms {
    pub fn is_empty(&self) -> bool {
        self.waviness.is_empty() && self.unbalance.is_none()
    }

    /// Finite values, orders at least 1, amplitudes zero or positive, ball
    /// indices below `ball_count`.
    pub fn validate(&self, ball_count: usize) -> Result<(), SurfaceError> {
        for (k, w) in self.waviness.iter().enumerate() {
            if w.order == 0 {
                return Err(surface_error(
                    format!("waviness[{k}].order"),
                    "an order must be at least 1, got 0".into(),
                ));
            }
            if !(w.amplitude.is_finite() && w.amplitude >= 0.0) {
                return Err(surface_error(
                    format!("waviness[{k}].amplitude"),
                    format!("must be zero or positive, got {}", w.amplitude),
                ));
            }
            if !w.phase.is_finite() {
                return Err(surface_error(
                    format!("waviness[{k}].phase"),
                    format!("must be finite, got {}", w.phase),
                ));
            }
            if let WavySurface::Ball { ball } = w.surface
                && ball >= ball_count
            {
                return Err(surface_error(
                    format!("waviness[{k}].ball"),
                    format!("must be below the ball count {ball_count}, got {ball}"),
                ));
            }
        }
        if let Some(u) = self.unbalance {
            if !(u.mass_radius.is_finite() && u.mass_radius >= 0.0) {
                return Err(surface_error(
                    "unbalance.mass_radius".into(),
                    format!("must be zero or positive, got {}", u.mass_radius),
                ));
            }
            if !u.phase.is_finite() {
                return Err(surface_error(
                    "unbalance.phase".into(),
                    format!("must be finite, got {}", u.phase),
                ));
            }
        }
        Ok(())
    }

    /// The clearances the waviness adds to ball `ball`'s two contacts at
    /// orbital angle `theta` (rad) and time `t` (s), `spin_rate = 2 pi BSF`:
    /// the plain form of the module's formulas, one cosine a harmonic.
    pub fn raceway_clearances(
        &self,
        ball: usize,
        theta: f64,
        t: f64,
        shaft_speed: f64,
        spin_rate: f64,
    ) -> RacewayClearances {
        let mut c = RacewayClearances::default();
        for w in &self.waviness {
            let n = w.order as f64;
            match w.surface {
                WavySurface::Outer => c.outer += w.amplitude * (n * theta + w.phase).cos(),
                WavySurface::Inner => {
                    c.inner += w.amplitude * (n * (theta - shaft_speed * t) + w.phase).cos()
                }
                WavySurface::Ball { ball: wavy } if wavy == ball => {
                    let spin = spin_rate * t;
                    c.outer += w.amplitude * (n * spin + w.phase).cos();
                    c.inner += w.amplitude * (n * (spin + std::f64::consts::PI) + w.phase).cos();
                }
                WavySurface::Ball { .. } => {}
            }
        }
        c
    }

    /// The unbalance force on the shaft at time `t` (N, x and y).
    #[inline]
    pub fn unbalance_force(&self, t: f64, shaft_speed: f64) -> Option<[f64; 2]> {
        let u = self.unbalance?;
        let magnitude = u.mass_radius * shaft_speed * shaft_speed;
        let (sin, cos) = (shaft_speed * t + u.phase).sin_cos();
        Some([magnitude * cos, magnitude * sin])
    }
}

/// One harmonic for the fast kernel: `lambda_j += A cos(n b(t) + c_j)`
/// with `b(t)` the harmonic's base angle and `c_j` ball `j`'s fixed offset,
/// tabulated as `A cos(c_j)` and `A sin(c_j)` so an evaluation takes one
/// sine and cosine, of `n b(t)`, and two products a ball.
#[derive(Debug, Clone, PartialEq)]
struct TabulatedHarmonic {
    order: f64,
    base: Base,
    /// `A cos(c_j)`, `A sin(c_j)` for every ball (zero for a ball the
    /// harmonic is not on).
    amplitude_cos: Vec<f64>,
    amplitude_sin: Vec<f64>,
}

impl TabulatedHarmonic {
    /// `b(t)`, with ball 0 at `cage`.
    #[inline(always)]
    fn base_angle(&self, orbit: &Orbit, spin_rate: f64, cage: f64, t: f64) -> f64 {
        match self.base {
            Base::Cage => cage,
            Base::Inner => cage - orbit.shaft_speed * t,
            Base::Spin => spin_rate * t,
        }
    }
}

/// The angle a harmonic turns with.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Base {
    /// `theta_0(t)`: the outer raceway at ball `j` is `n theta_0 + n 2 pi j / Z`.
    Cage,
    /// `theta_0(t) - omega_s t`, the inner raceway.
    Inner,
    /// `phi_b(t) = 2 pi BSF t`, a ball's spin.
    Spin,
}

/// The waviness of a case as the rigid-ring kernel evaluates it: the sum
/// of both contacts of each ball (the massless ball has one deflection).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WavinessTable {
    harmonics: Vec<TabulatedHarmonic>,
    ball_count: usize,
}

impl WavinessTable {
    pub fn new(terms: &SurfaceTerms, orbit: &Orbit, ball_count: usize) -> Self {
        let harmonics = terms
            .waviness
            .iter()
            .map(|w| {
                let n = w.order as f64;
                let (base, amplitude) = match w.surface {
                    WavySurface::Outer => (Base::Cage, w.amplitude),
                    WavySurface::Inner => (Base::Inner, w.amplitude),
                    // Both contacts: A cos(n phi + psi) + A cos(n phi + n pi
                    // + psi), 2 A cos(n phi + psi) for even n and zero for
                    // odd n.
                    WavySurface::Ball { .. } if w.order % 2 == 0 => (Base::Spin, 2.0 * w.amplitude),
                    WavySurface::Ball { .. } => (Base::Spin, 0.0),
                };
                // c_j: a raceway's harmonic meets ball j at n 2 pi j / Z
                // further on; a ball's turns with its own spin only.
                let offset = |j: usize| match w.surface {
                    WavySurface::Ball { .. } => w.phase,
                    _ => n * orbit.ball_spacing * j as f64 + w.phase,
                };
                let on = |j: usize| match w.surface {
                    WavySurface::Ball { ball } => j == ball,
                    _ => true,
                };
                TabulatedHarmonic {
                    order: n,
                    base,
                    amplitude_cos: (0..ball_count)
                        .map(|j| {
                            if on(j) {
                                amplitude * offset(j).cos()
                            } else {
                                0.0
                            }
                        })
                        .collect(),
                    amplitude_sin: (0..ball_count)
                        .map(|j| {
                            if on(j) {
                                amplitude * offset(j).sin()
                            } else {
                                0.0
                            }
                        })
                        .collect(),
                }
            })
            .collect();
        Self {
            harmonics,
            ball_count,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.harmonics.is_empty()
    }

    /// Ball `ball`'s clearance (m) at time `t`, as [`Self::clearances`]
    /// gives it.
    pub fn clearance_of(&self, ball: usize, orbit: &Orbit, spin_rate: f64, t: f64) -> f64 {
        let cage = orbit.ball_angle(0, t);
        self.harmonics
            .iter()
            .map(|h| {
                let (sin, cos) =
                    crate::fastmath::sin_cos(h.order * h.base_angle(orbit, spin_rate, cage, t));
                h.amplitude_cos[ball] * cos - h.amplitude_sin[ball] * sin
            })
            .fold(0.0, |sum, term| sum + term)
    }

    /// Every ball's clearance (m) at time `t` into `clearances` (at least
    /// `Z` long; the rest is left alone).
    #[inline]
    pub fn clearances(&self, orbit: &Orbit, spin_rate: f64, t: f64, clearances: &mut [f64]) {
        let clearances = &mut clearances[..self.ball_count];
        clearances.fill(0.0);
        let cage = orbit.ball_angle(0, t);
        for h in &self.harmonics {
            let base = h.base_angle(orbit, spin_rate, cage, t);
            let (sin, cos) = crate::fastmath::sin_cos(h.order * base);
            for ((lambda, a_cos), a_sin) in clearances
                .iter_mut()
                .zip(&h.amplitude_cos)
                .zip(&h.amplitude_sin)
            {
                // A cos(n b + c) = A cos(c) cos(n b) - A sin(c) sin(n b).
                *lambda += a_cos * cos - a_sin * sin;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_agrees_with_the_plain_form() {
        let orbit = Orbit {
            first_ball_angle: 0.3,
            cage_speed: 120.0,
            ball_spacing: 2.0 * std::f64::consts::PI / 8.0,
            shaft_speed: 314.0,
        };
        let spin_rate = 632.0;
        let terms = SurfaceTerms {
            waviness: vec![
                Waviness {
                    surface: WavySurface::Outer,
                    order: 9,
                    amplitude: 1e-7,
                    phase: 0.4,
                },
                Waviness {
                    surface: WavySurface::Inner,
                    order: 7,
                    amplitude: 2e-7,
                    phase: -1.0,
                },
                Waviness {
                    surface: WavySurface::Ball { ball: 3 },
                    order: 4,
                    amplitude: 5e-8,
                    phase: 2.0,
                },
                Waviness {
                    surface: WavySurface::Ball { ball: 5 },
                    order: 3,
                    amplitude: 5e-8,
                    phase: 2.0,
                },
            ],
            unbalance: None,
        };
        let table = WavinessTable::new(&terms, &orbit, 8);
        let mut lambda = [0.0; 8];
        for k in 0..1000 {
            let t = k as f64 * 1.3e-4;
            table.clearances(&orbit, spin_rate, t, &mut lambda);
            for (j, got) in lambda.iter().enumerate() {
                let c = terms.raceway_clearances(
                    j,
                    orbit.ball_angle(j, t),
                    t,
                    orbit.shaft_speed,
                    spin_rate,
                );
                let want = c.inner + c.outer;
                assert!(
                    (got - want).abs() < 1e-18,
                    "t {t} ball {j}: {got} vs {want}"
                );
            }
        }
    }
}
