//! Where a defect's clearance is not smooth: its edges (every profile; the
//! rectangular one jumps there, the others kink), the centre of a pivot
//! pit, and where a pivot path meets the depth cap. An integrator that ends
//! a step on each of these never straddles a discontinuity, so its error
//! estimate is not spent on locating it.

use super::definition::{Defect, DefectLocation, DefectProfile};
use super::resolved::ResolvedDefect;
use crate::kinematics::Orbit;
use crate::slip::{SlipProcess, increasing_root};
use std::f64::consts::PI;

/// Kinks closer together in time than this (s) are one event.
pub const EVENT_RESOLUTION: f64 = 1e-11;

/// The first time after `t` at which any of `defects` is not smooth
/// ([`ResolvedDefect::next_kink_time`]): the event times of every model
/// whose balls orbit with the cage. `INFINITY` for none.
pub fn next_kink_time_of<'a>(
    defects: impl IntoIterator<Item = &'a ResolvedDefect>,
    t: f64,
    orbit: &Orbit,
) -> f64 {
    defects
        .into_iter()
        .map(|d| d.next_kink_time(t, orbit))
        .fold(f64::INFINITY, f64::min)
}

impl ResolvedDefect {
    /// The first time after `t` (s) at which some ball's contact reaches a
    /// point where this defect's clearance is not smooth: an edge (every
    /// profile; the rectangular one jumps there, the others kink), the
    /// centre of a pivot pit, or where a pivot path meets the depth cap.
    /// `INFINITY` if no contact ever moves relative to the defect.
    ///
    /// An integrator that ends a step on each of these never straddles a
    /// discontinuity, so its error estimate is not spent on locating it.
    pub fn next_kink_time(&self, t: f64, orbit: &Orbit) -> f64 {
        let (cage_angle, cage_speed, spacing, shaft_speed) = (
            orbit.first_ball_angle,
            orbit.cage_speed,
            orbit.ball_spacing,
            orbit.shaft_speed,
        );
        let location = self.defect.location;
        // Each contact's position relative to the defect is a phase
        // `start + rate t` (rad), repeating every `period`; kinks sit at
        // arc lengths `u` from the centre, i.e. phases `u / radius`.
        let (start, rate, period, tracks): (f64, f64, f64, &[(f64, f64, f64)]) = match location {
            DefectLocation::Outer { angle } => (
                cage_angle - angle,
                cage_speed,
                spacing,
                &[(0.0, self.outer_radius, self.outer_rho)],
            ),
            DefectLocation::Inner { angle } => (
                cage_angle - angle,
                cage_speed - shaft_speed,
                spacing,
                &[(0.0, self.inner_radius, self.inner_rho)],
            ),
            DefectLocation::Ball { spin_phase, .. } => (
                spin_phase,
                self.spin_rate,
                2.0 * PI,
                // The outer contact at phase 0, the inner one at pi.
                &[
                    (0.0, self.ball_radius, self.outer_rho),
                    (PI, self.ball_radius, self.inner_rho),
                ],
            ),
        };
        if rate == 0.0 {
            return f64::INFINITY;
        }
        // A slipping cage moves a raceway contact's phase nonlinearly; a
        // ball's spin keeps its kinematic rate.
        if let (Some(slip), DefectLocation::Outer { angle } | DefectLocation::Inner { angle }) =
            (&orbit.slip, location)
        {
            let (_, radius, rho) = tracks[0];
            return self.next_slipping_kink(t, orbit, slip, angle, radius, rho);
        }
        let phase_now = start + rate * t;
        let mut next = f64::INFINITY;
        for &(track, radius, rho) in tracks {
            for u in self.kink_offsets(rho).into_iter().filter(|u| !u.is_nan()) {
                for kink in [track + u / radius, track - u / radius] {
                    // Phase still to travel to the kink, forwards in the
                    // direction of motion, within one period.
                    let ahead = ((kink - phase_now) * rate.signum()).rem_euclid(period);
                    let mut wait = ahead / rate.abs();
                    // A kink reached (to round-off) is behind us.
                    if wait < EVENT_RESOLUTION {
                        wait += period / rate.abs();
                    }
                    next = next.min(t + wait);
                }
            }
        }
        next
    }

    /// The arc lengths `u` (m) from the centre at which the clearance kinks,
    /// on a track of relative curvature `rho`: the edges, and for a pivot
    /// pit its centre and where the pivot path meets the depth cap (`NaN`
    /// where there is none).
    fn kink_offsets(&self, rho: f64) -> [f64; 3] {
        let Defect {
            width,
            depth,
            profile,
            ..
        } = self.defect;
        let half_width = 0.5 * width;
        let mut kinks = [half_width, f64::NAN, f64::NAN];
        if profile == DefectProfile::Pivot {
            kinks[1] = 0.0;
            // 0.5 rho (w/2 - |u|)^2 = H inside the pit.
            let capped = half_width - (2.0 * depth / rho).sqrt();
            if capped > 0.0 {
                kinks[2] = capped;
            }
        }
        kinks
    }

    /// [`Self::next_kink_time`] of a raceway defect at `angle` (rad, an
    /// inner one turning with the shaft) under a slipping cage: each
    /// ball's phase `theta_j(tau) - angle (- omega_s tau)` is monotone
    /// (the slip's ranges are validated so), and the next kink is the root
    /// of that phase reaching the nearest kink ahead, ball by ball (every
    /// ball for balls that jitter, else ball 0 modulo the spacing).
    fn next_slipping_kink(
        &self,
        t: f64,
        orbit: &Orbit,
        slip: &SlipProcess,
        angle: f64,
        radius: f64,
        rho: f64,
    ) -> f64 {
        let inner = matches!(self.defect.location, DefectLocation::Inner { .. });
        let (sign, shaft) = if inner {
            (-1.0, orbit.shaft_speed)
        } else {
            (1.0, 0.0)
        };
        // g(tau) = sign * phase, increasing, between these rates (rad/s).
        let jitter = slip.jitter_rate_bound();
        let (nominal, least) = if inner {
            (
                shaft - orbit.cage_speed * slip.mean_rate(),
                shaft
                    - orbit.cage_speed * (2.0 * slip.mean_rate() - slip.slowest_rate_bound())
                    - jitter,
            )
        } else {
            (
                orbit.cage_speed * slip.mean_rate(),
                orbit.cage_speed * slip.slowest_rate_bound() - jitter,
            )
        };
        if least.is_nan() || least <= 0.0 {
            return f64::INFINITY;
        }
        let (balls, period) = if slip.has_jitter() {
            ((2.0 * PI / orbit.ball_spacing).round() as usize, 2.0 * PI)
        } else {
            (1, orbit.ball_spacing)
        };
        let kinks = self.kink_offsets(rho);
        let mut next = f64::INFINITY;
        for ball in 0..balls {
            let g = |tau: f64| sign * (orbit.ball_angle(ball, tau) - angle - shaft * tau);
            let dg = |tau: f64| sign * (orbit.ball_rate(ball, tau) - shaft);
            let now = g(t);
            let mut ahead = f64::INFINITY;
            for u in kinks.into_iter().filter(|u| !u.is_nan()) {
                for kink in [u / radius, -u / radius] {
                    let mut to_go = (sign * kink - now).rem_euclid(period);
                    if to_go / nominal < EVENT_RESOLUTION {
                        to_go += period;
                    }
                    ahead = ahead.min(to_go);
                }
            }
            let level = now + ahead;
            let upper = t + ahead / least * (1.0 + 1e-9) + EVENT_RESOLUTION;
            let guess = t + ahead / nominal;
            next = next.min(increasing_root(g, dg, level, t, guess, upper));
        }
        next
    }
}

#[cfg(test)]
mod tests {
    use super::super::definition::testing::EVERY_LOCATION;
    use super::super::profile::wrap_angle;
    use super::*;

    #[test]
    fn kink_times_land_on_the_edges_and_centre_and_miss_none() {
        let geometry = crate::catalogue::lookup("6205")
            .expect("catalogued")
            .geometry();
        let (shaft_speed, cage_speed, spin_rate, cage_angle) = (188.0, 75.3, 443.0, 0.1);
        let spacing = 2.0 * PI / geometry.ball_count as f64;
        let orbit = Orbit {
            first_ball_angle: cage_angle,
            cage_speed,
            ball_spacing: spacing,
            shaft_speed,
            slip: None,
        };
        for location in EVERY_LOCATION {
            for (profile, depth, per_track) in [
                // Kinks a contact passes per crossing of the defect.
                (DefectProfile::Rectangular, 1e-4, 2),
                (DefectProfile::HalfSine, 1e-4, 2),
                (DefectProfile::Pivot, 1e-4, 3),
                // So shallow that the pivot path meets the depth cap: two
                // more kinks where it does.
                (DefectProfile::Pivot, 1e-7, 5),
            ] {
                let width = 1e-3;
                let defect = ResolvedDefect::new(
                    Defect {
                        location,
                        width,
                        depth,
                        profile,
                    },
                    &geometry,
                    spin_rate,
                );
                // The contact's offset from the defect centre (m), signed,
                // for the track it is nearest to, and that track's rho_rel.
                let offset = |t: f64| -> (f64, f64) {
                    match location {
                        DefectLocation::Outer { angle } => {
                            let x = (angle - cage_angle - cage_speed * t) / spacing;
                            (
                                defect.outer_radius * spacing * (x.round() - x),
                                defect.outer_rho,
                            )
                        }
                        DefectLocation::Inner { angle } => {
                            let x =
                                (angle + shaft_speed * t - cage_angle - cage_speed * t) / spacing;
                            (
                                defect.inner_radius * spacing * (x.round() - x),
                                defect.inner_rho,
                            )
                        }
                        DefectLocation::Ball { spin_phase, .. } => {
                            let phase = wrap_angle(spin_phase + spin_rate * t);
                            let to_inner = wrap_angle(phase - PI);
                            if phase.abs() < to_inner.abs() {
                                (defect.ball_radius * phase, defect.outer_rho)
                            } else {
                                (defect.ball_radius * to_inner, defect.inner_rho)
                            }
                        }
                    }
                };
                let (period, tracks) = match location {
                    DefectLocation::Outer { .. } => (spacing / cage_speed, 1),
                    DefectLocation::Inner { .. } => (spacing / (shaft_speed - cage_speed), 1),
                    DefectLocation::Ball { .. } => (2.0 * PI / spin_rate, 2),
                };
                let mut t = 0.0;
                let mut events: usize = 0;
                while t < 10.0 * period {
                    let next = defect.next_kink_time(t, &orbit);
                    assert!(next > t, "{location:?} {profile:?}: {next} after {t}");
                    // Every event is on a kink; the count below says none
                    // was skipped.
                    let (u, rho) = offset(next);
                    let u = u.abs();
                    let capped = 0.5 * width - (2.0 * depth / rho).sqrt();
                    let on_kink = (u - 0.5 * width).abs() < 1e-9
                        || (profile == DefectProfile::Pivot && u < 1e-9)
                        || (profile == DefectProfile::Pivot && (u - capped).abs() < 1e-9);
                    assert!(on_kink, "{location:?} {profile:?}: |u| = {u:e} at an event");
                    t = next;
                    events += 1;
                }
                let expected: usize = 10 * per_track * tracks;
                assert!(
                    events.abs_diff(expected) <= tracks * per_track,
                    "{location:?} {profile:?}: {events} events in 10 periods, expected about {expected}"
                );
            }
        }
    }
}
