//! Kinematic (fault) frequencies, docs/model.md section 1: outer ring fixed, inner
//! ring turning, pure rolling at the nominal contact angle.

use crate::geometry::BearingGeometry;
use serde::{Deserialize, Serialize};

/// Characteristic frequencies (Hz) of a bearing at one shaft speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FaultFrequencies {
    /// Shaft rotation `f_s`.
    pub shaft: f64,
    /// Fundamental train (cage) frequency.
    pub ftf: f64,
    /// Ball pass frequency, outer race.
    pub bpfo: f64,
    /// Ball pass frequency, inner race.
    pub bpfi: f64,
    /// Ball spin frequency relative to the cage.
    pub bsf: f64,
}

impl FaultFrequencies {
    /// Frequencies at shaft speed `shaft_speed` (rad/s).
    pub fn new(geometry: &BearingGeometry, shaft_speed: f64) -> Self {
        let gamma = geometry.gamma();
        let shaft = shaft_speed / (2.0 * std::f64::consts::PI);
        let z = geometry.ball_count as f64;
        Self {
            shaft,
            ftf: shaft * (1.0 - gamma) / 2.0,
            bpfo: z * shaft * (1.0 - gamma) / 2.0,
            bpfi: z * shaft * (1.0 + gamma) / 2.0,
            bsf: shaft * geometry.pitch_diameter / (2.0 * geometry.ball_diameter)
                * (1.0 - gamma * gamma),
        }
    }
}

/// How the balls and the inner ring turn: what a defect's event times
/// depend on ([`crate::defect::next_kink_time_of`]), the same for every
/// model whose balls orbit with the cage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Ball 0's angle `theta_0` at `t = 0` (rad).
    pub first_ball_angle: f64,
    /// `omega_c` (rad/s).
    pub cage_speed: f64,
    /// `2 pi / Z` (rad).
    pub ball_spacing: f64,
    /// `omega_s` (rad/s).
    pub shaft_speed: f64,
}

impl Orbit {
    /// `theta_j(t) = theta_0 + 2 pi j / Z + omega_c t`.
    #[inline]
    pub fn ball_angle(&self, ball: usize, t: f64) -> f64 {
        self.first_ball_angle + self.ball_spacing * ball as f64 + self.cage_speed * t
    }
}

/// Cage angular speed `omega_c = omega_s (1 - gamma) / 2` (rad/s).
pub fn cage_speed(geometry: &BearingGeometry, shaft_speed: f64) -> f64 {
    shaft_speed * (1.0 - geometry.gamma()) / 2.0
}
