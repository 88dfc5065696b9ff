//! The shaft's speed over time, docs/model.md section 10: constant, or
//! piecewise linear through a table of `(time, speed)` points (a ramp over
//! the record is a table of two). The shaft angle is the integral of the
//! speed, in closed form on every segment; the kinematics of every ball,
//! the cage and an inner-race defect follow from that angle alone, so the
//! models evaluate them at the kinematic time `tau = phi_s(t) / omega_ref`,
//! the time at which a shaft turning steadily at the reference speed would
//! have turned as far ([`ShaftMotion::kinematic_time`]).

use serde::{Deserialize, Serialize};

/// A shaft speed that varies: linear between points `[time (s), speed
/// (rad/s)]`, held at the first point's speed before it and at the last
/// one's after it. Times increase; speeds are zero or positive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfile {
    pub points: Vec<[f64; 2]>,
}

/// What is wrong with a profile: the point's index and the message.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileError {
    pub point: usize,
    pub message: String,
}

impl SpeedProfile {
    /// The most points a profile may have.
    pub const MAX_POINTS: usize = 10_000;

    /// A linear ramp from `start` to `end` (rad/s) over `[start_time,
    /// start_time + duration]` (s).
    pub fn ramp(start_time: f64, duration: f64, start: f64, end: f64) -> Self {
        Self {
            points: vec![[start_time, start], [start_time + duration, end]],
        }
    }

    /// At least one point, at most [`Self::MAX_POINTS`]; times finite, zero
    /// or positive and increasing; speeds finite, zero or positive.
    pub fn validate(&self) -> Result<(), ProfileError> {
        let fail = |point, message: String| Err(ProfileError { point, message });
        if self.points.is_empty() {
            return fail(0, "a speed profile needs at least one point".into());
        }
        if self.points.len() > Self::MAX_POINTS {
            return fail(
                Self::MAX_POINTS,
                format!(
                    "at most {} points, got {}",
                    Self::MAX_POINTS,
                    self.points.len()
                ),
            );
        }
        let mut previous = f64::NEG_INFINITY;
        for (k, &[time, speed]) in self.points.iter().enumerate() {
            if !(time.is_finite() && time >= 0.0) {
                return fail(k, format!("a time must be zero or positive, got {time} s"));
            }
            if time <= previous {
                return fail(
                    k,
                    format!("times must increase, got {time} s after {previous} s"),
                );
            }
            if !(speed.is_finite() && speed >= 0.0) {
                return fail(
                    k,
                    format!("a speed must be zero or positive, got {speed} rad/s"),
                );
            }
            previous = time;
        }
        Ok(())
    }
}

/// The shaft's motion as the models evaluate it.
#[derive(Debug, Clone, PartialEq)]
pub enum ShaftMotion {
    /// `phi_s = omega_s t`: the constant-speed model of sections 1-9, its
    /// arithmetic untouched (`tau = t`).
    Constant { speed: f64 },
    /// Piecewise linear: knots from `t = 0`, each with its speed, the
    /// angle turned by then and the acceleration on to the next knot (0
    /// after the last); `reference` is `omega_ref` (rad/s), `per_reference`
    /// its inverse. The accelerations and the inverse are kept so that the
    /// kinematic time, on every evaluation's path, takes no division.
    Profile {
        times: Vec<f64>,
        speeds: Vec<f64>,
        angles: Vec<f64>,
        slopes: Vec<f64>,
        reference: f64,
        per_reference: f64,
    },
}

impl ShaftMotion {
    /// A constant speed, or `profile` with `reference` as `omega_ref`
    /// (positive).
    pub fn new(constant: f64, profile: Option<&SpeedProfile>, reference: f64) -> Self {
        let Some(profile) = profile else {
            return ShaftMotion::Constant { speed: constant };
        };
        let mut times = Vec::with_capacity(profile.points.len() + 1);
        let mut speeds = Vec::with_capacity(profile.points.len() + 1);
        let first = profile.points[0];
        if first[0] > 0.0 {
            times.push(0.0);
            speeds.push(first[1]);
        }
        for &[time, speed] in &profile.points {
            times.push(time);
            speeds.push(speed);
        }
        let mut angles = vec![0.0; times.len()];
        for k in 1..times.len() {
            // The trapezoid is exact for a linear speed.
            angles[k] =
                angles[k - 1] + 0.5 * (speeds[k - 1] + speeds[k]) * (times[k] - times[k - 1]);
        }
        let slopes = (0..times.len())
            .map(|k| {
                if k + 1 < times.len() {
                    (speeds[k + 1] - speeds[k]) / (times[k + 1] - times[k])
                } else {
                    0.0
                }
            })
            .collect();
        ShaftMotion::Profile {
            times,
            speeds,
            angles,
            slopes,
            reference,
            per_reference: 1.0 / reference,
        }
    }

    pub fn is_constant(&self) -> bool {
        matches!(self, ShaftMotion::Constant { .. })
    }

    /// `omega_ref` (rad/s): the constant speed, or the profile's reference.
    pub fn reference_speed(&self) -> f64 {
        match self {
            ShaftMotion::Constant { speed } => *speed,
            ShaftMotion::Profile { reference, .. } => *reference,
        }
    }

    /// The knot segment holding `t`: the last `k` with `times[k] <= t`
    /// (0 before the first). A ramp has two or three knots: a count of the
    /// knots passed, with no branch to mispredict, up to eight, a binary
    /// search beyond.
    #[inline(always)]
    fn segment(times: &[f64], t: f64) -> usize {
        if times.len() <= 8 {
            let passed = times
                .iter()
                .map(|&knot| usize::from(knot <= t))
                .sum::<usize>();
            return passed.saturating_sub(1);
        }
        times.partition_point(|&knot| knot <= t).saturating_sub(1)
    }

    /// `omega_s(t)` (rad/s).
    #[inline]
    pub fn speed(&self, t: f64) -> f64 {
        match self {
            ShaftMotion::Constant { speed } => *speed,
            ShaftMotion::Profile {
                times,
                speeds,
                slopes,
                ..
            } => {
                let k = Self::segment(times, t);
                if k + 1 == times.len() || t < times[0] {
                    return speeds[k];
                }
                speeds[k] + slopes[k] * (t - times[k])
            }
        }
    }

    /// `phi_s(t) = integral of omega_s from 0 to t` (rad): `omega_s t` at
    /// constant speed, `phi_k + omega_k dt + a_k dt^2 / 2` on segment `k`.
    #[inline(always)]
    pub fn angle(&self, t: f64) -> f64 {
        match self {
            ShaftMotion::Constant { speed } => speed * t,
            ShaftMotion::Profile {
                times,
                speeds,
                angles,
                slopes,
                ..
            } => {
                if t < times[0] {
                    return speeds[0] * t;
                }
                let k = Self::segment(times, t);
                let dt = t - times[k];
                if k + 1 == times.len() {
                    return angles[k] + speeds[k] * dt;
                }
                angles[k] + speeds[k] * dt + 0.5 * slopes[k] * dt * dt
            }
        }
    }

    /// `tau = phi_s(t) / omega_ref` (s); `t` itself at constant speed.
    #[inline(always)]
    pub fn kinematic_time(&self, t: f64) -> f64 {
        match self {
            ShaftMotion::Constant { .. } => t,
            ShaftMotion::Profile { per_reference, .. } => self.angle(t) * per_reference,
        }
    }

    /// The clock of the segment holding `t`, for the evaluations of one
    /// integrator step: [`KinematicClock::kinematic_time`] gives
    /// [`Self::kinematic_time`] bit for bit, without the search for the
    /// segment, while a step stays on it.
    #[inline(always)]
    pub fn clock_at(&self, t: f64) -> KinematicClock {
        match self {
            ShaftMotion::Constant { .. } => KinematicClock::Identity,
            ShaftMotion::Profile {
                times,
                speeds,
                angles,
                slopes,
                per_reference,
                ..
            } => {
                // Before the first knot (negative times) no segment: every
                // time falls back on the motion.
                if t < times[0] {
                    return KinematicClock::Segment {
                        origin: f64::INFINITY,
                        end: f64::INFINITY,
                        angle: 0.0,
                        speed: 0.0,
                        half_slope: 0.0,
                        per_reference: *per_reference,
                    };
                }
                let k = Self::segment(times, t);
                let last = k + 1 == times.len();
                KinematicClock::Segment {
                    origin: times[k],
                    end: if last { f64::INFINITY } else { times[k + 1] },
                    angle: angles[k],
                    speed: speeds[k],
                    half_slope: if last { 0.0 } else { 0.5 * slopes[k] },
                    per_reference: *per_reference,
                }
            }
        }
    }

    /// The first time `t` at which `phi_s(t) = omega_ref tau`, the inverse
    /// of [`Self::kinematic_time`]: per segment the root of `omega_k dt +
    /// a_k dt^2 / 2 = d phi`, written `2 d phi / (omega_k + sqrt(omega_k^2 + 2
    /// a_k d phi))` so that no difference cancels. `INFINITY` if the shaft
    /// stops for good before it gets there.
    pub fn time_at_kinematic(&self, tau: f64) -> f64 {
        match self {
            ShaftMotion::Constant { .. } => tau,
            ShaftMotion::Profile { reference, .. } => self.time_at_angle(tau * reference),
        }
    }

    /// The first time at which the shaft has turned `angle` (rad) since
    /// `t = 0` (see [`Self::time_at_kinematic`]).
    pub fn time_at_angle(&self, angle: f64) -> f64 {
        match self {
            ShaftMotion::Constant { speed } => angle / speed,
            ShaftMotion::Profile {
                times,
                speeds,
                angles,
                slopes,
                ..
            } => {
                if !angle.is_finite() {
                    return angle;
                }
                if angle < 0.0 {
                    return angle / speeds[0];
                }
                // The first segment whose end lies beyond the angle.
                let k = angles.partition_point(|&a| a <= angle).saturating_sub(1);
                let turn = angle - angles[k];
                if k + 1 == times.len() {
                    return if speeds[k] > 0.0 {
                        times[k] + turn / speeds[k]
                    } else {
                        f64::INFINITY
                    };
                }
                let root = (speeds[k] * speeds[k] + 2.0 * slopes[k] * turn)
                    .max(0.0)
                    .sqrt();
                let denominator = speeds[k] + root;
                if denominator > 0.0 {
                    times[k] + 2.0 * turn / denominator
                } else {
                    times[k]
                }
            }
        }
    }

    /// The highest speed reached at or after `t = 0` (rad/s).
    pub fn max_speed(&self) -> f64 {
        match self {
            ShaftMotion::Constant { speed } => *speed,
            ShaftMotion::Profile { speeds, .. } => speeds.iter().copied().fold(0.0, f64::max),
        }
    }

    /// The mean speed over `[start, end]` (rad/s), `(phi(end) - phi(start))
    /// / (end - start)`.
    pub fn mean_speed(&self, start: f64, end: f64) -> f64 {
        match self {
            ShaftMotion::Constant { speed } => *speed,
            ShaftMotion::Profile { .. } => (self.angle(end) - self.angle(start)) / (end - start),
        }
    }
}

/// [`ShaftMotion::kinematic_time`] on one knot segment
/// ([`ShaftMotion::clock_at`]): the segment's quadratic, and the full
/// motion for a time off the segment (a step's stage past a knot). The
/// rigid-ring model evaluates the kinematic time on every right-hand side;
/// the search for the segment and the motion's tables behind two
/// references cost more than the quadratic itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KinematicClock {
    /// A constant speed: `tau = t`.
    Identity,
    /// `tau = (angle + speed dt + half_slope dt^2) per_reference` with
    /// `dt = t - origin`, for `origin <= t < end`.
    Segment {
        origin: f64,
        end: f64,
        angle: f64,
        speed: f64,
        half_slope: f64,
        per_reference: f64,
    },
}

impl KinematicClock {
    /// `tau(t)` (s), [`ShaftMotion::kinematic_time`] of `motion` (the
    /// motion this clock was taken from) bit for bit.
    #[inline(always)]
    pub fn kinematic_time(&self, motion: &ShaftMotion, t: f64) -> f64 {
        match *self {
            KinematicClock::Identity => t,
            KinematicClock::Segment {
                origin,
                end,
                angle,
                speed,
                half_slope,
                per_reference,
            } => {
                if origin <= t && t < end {
                    let dt = t - origin;
                    (angle + speed * dt + half_slope * dt * dt) * per_reference
                } else {
                    motion.kinematic_time(t)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> ShaftMotion {
        let profile = SpeedProfile {
            points: vec![[0.1, 100.0], [0.3, 200.0], [0.4, 200.0], [0.5, 0.0]],
        };
        profile.validate().expect("valid");
        ShaftMotion::new(0.0, Some(&profile), 150.0)
    }

    #[test]
    fn the_angle_is_the_integral_of_the_speed() {
        let motion = table();
        // Midpoint rule on a fine grid, against the closed form.
        let (mut angle, dt) = (0.0, 1e-6);
        for k in 0..700_000 {
            let t = k as f64 * dt;
            if k % 50_000 == 0 {
                let closed = motion.angle(t);
                assert!(
                    (closed - angle).abs() < 1e-7,
                    "t = {t}: {closed} vs {angle}"
                );
            }
            angle += motion.speed(t + 0.5 * dt) * dt;
        }
        // Held before the first point and after the last.
        assert_eq!(motion.speed(0.05), 100.0);
        assert_eq!(motion.speed(0.6), 0.0);
        assert_eq!(motion.speed(0.35), 200.0);
        assert!((motion.speed(0.2) - 150.0).abs() < 1e-12);
    }

    #[test]
    fn the_inverse_finds_the_time_of_an_angle() {
        let motion = table();
        for k in 0..500 {
            let t = k as f64 * 1e-3;
            let back = motion.time_at_kinematic(motion.kinematic_time(t));
            assert!((back - t).abs() < 1e-12, "t = {t}: back {back}");
        }
        // The shaft stops at 0.5 s for good: later angles are never reached.
        let end = motion.kinematic_time(0.5);
        assert_eq!(motion.time_at_kinematic(end * 1.01), f64::INFINITY);
    }

    #[test]
    fn a_constant_speed_is_the_plain_product() {
        let motion = ShaftMotion::new(157.0, None, 157.0);
        for t in [0.0, 0.013, 0.5] {
            assert_eq!(motion.angle(t), 157.0 * t);
            assert_eq!(motion.kinematic_time(t), t);
            assert_eq!(motion.time_at_kinematic(t), t);
        }
    }

    #[test]
    fn a_step_clock_is_the_kinematic_time_bit_for_bit() {
        // Clocks taken before, on and after every knot, read on their own
        // segment and off it (a stage past a knot).
        let motion = table();
        let times: Vec<f64> = (0..=700).map(|i| -0.05 + 1e-3 * f64::from(i)).collect();
        for &from in &times {
            let clock = motion.clock_at(from);
            for &t in &times {
                assert_eq!(
                    clock.kinematic_time(&motion, t).to_bits(),
                    motion.kinematic_time(t).to_bits(),
                    "clock at {from}, time {t}"
                );
            }
        }
        let constant = ShaftMotion::new(157.0, None, 157.0);
        assert_eq!(constant.clock_at(0.2).kinematic_time(&constant, 0.3), 0.3);
    }

    #[test]
    fn a_profile_is_checked_point_by_point() {
        let bad = |points: Vec<[f64; 2]>| SpeedProfile { points }.validate().unwrap_err();
        assert_eq!(bad(vec![]).point, 0);
        let e = bad(vec![[0.0, 1.0], [0.2, 1.0], [0.2, 2.0]]);
        assert_eq!(
            (e.point, e.message.as_str()),
            (2, "times must increase, got 0.2 s after 0.2 s")
        );
        let e = bad(vec![[0.0, 1.0], [0.1, -3.0]]);
        assert_eq!(
            (e.point, e.message.as_str()),
            (1, "a speed must be zero or positive, got -3 rad/s")
        );
        assert_eq!(bad(vec![[-1.0, 1.0]]).point, 0);
    }
}
