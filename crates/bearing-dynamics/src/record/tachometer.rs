//! The tachometer channels (docs/model.md section 10): what a rig's speed
//! sensor and once-per-revolution pulse (a keyphasor) record, read off the
//! shaft's known motion at each sample time.

use crate::speed::ShaftMotion;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A tachometer channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Tachometer {
    /// The shaft speed `omega_s(t)` (rad/s).
    ShaftSpeed,
    /// 1 at the first sample after the shaft completes a revolution (its
    /// angle passes a multiple of `2 pi`), 0 at every other.
    Keyphasor,
}

impl Tachometer {
    pub const ALL: [Tachometer; 2] = [Tachometer::ShaftSpeed, Tachometer::Keyphasor];

    /// The series' name, with its unit: `shaft_speed_rad_per_s`, `keyphasor`.
    pub fn name(self) -> &'static str {
        match self {
            Tachometer::ShaftSpeed => "shaft_speed_rad_per_s",
            Tachometer::Keyphasor => "keyphasor",
        }
    }

    /// The unit's symbol: `rad/s`, or `1` for the pulse.
    pub fn unit(self) -> &'static str {
        match self {
            Tachometer::ShaftSpeed => "rad/s",
            Tachometer::Keyphasor => "1",
        }
    }

    pub fn from_name(name: &str) -> Option<Tachometer> {
        Tachometer::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The channel's value at time `t` (s), samples `interval` (s) apart.
    pub fn value(self, motion: &ShaftMotion, t: f64, interval: f64) -> f64 {
        match self {
            Tachometer::ShaftSpeed => motion.speed(t),
            Tachometer::Keyphasor => {
                let now = (motion.angle(t) / TAU).floor();
                let before = (motion.angle(t - interval) / TAU).floor();
                if now > before { 1.0 } else { 0.0 }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speed::SpeedProfile;

    #[test]
    fn the_keyphasor_pulses_once_a_revolution() {
        // 10 to 30 rev/s over a second: 20 revolutions, 0.5 s at 10 rev/s
        // before it.
        let profile = SpeedProfile::ramp(0.5, 1.0, 10.0 * TAU, 30.0 * TAU);
        let motion = ShaftMotion::new(10.0 * TAU, Some(&profile), 20.0 * TAU);
        let interval = 1e-4;
        let (mut pulses, mut last) = (0, 0.0);
        for k in 1..=15_010 {
            let t = k as f64 * interval;
            if Tachometer::Keyphasor.value(&motion, t, interval) == 1.0 {
                pulses += 1;
                // A pulse ends the revolution it marks.
                let turned = motion.angle(t) / TAU;
                assert!(turned - turned.floor() < 30.0 * interval, "t = {t}");
                last = t;
            }
        }
        assert_eq!(pulses, 5 + 20);
        assert!(last > 1.45, "{last}");
        assert_eq!(
            Tachometer::ShaftSpeed.value(&motion, 1.0, interval),
            20.0 * TAU
        );
        assert_eq!(
            Tachometer::from_name("keyphasor"),
            Some(Tachometer::Keyphasor)
        );
    }
}
