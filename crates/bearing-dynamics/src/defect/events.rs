//! Where a defect's clearance is not smooth: its edges (every profile; the
//! rectangular one jumps there, the others kink), the centre of a pivot
//! pit, and where a pivot path meets the depth cap. An integrator that ends
//! a step on each of these never straddles a discontinuity, so its error
//! estimate is not spent on locating it.

use super::definition::{Defect, DefectLocation, DefectProfile};
use super::resolved::ResolvedDefect;
use crate::kinematics::Orbit;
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
        let Orbit {
            first_ball_angle: cage_angle,
            cage_speed,
            ball_spacing: spacing,
            shaft_speed,
        } = *orbit;
        let Defect {
            width,
            depth,
            profile,
            location,
        } = self.defect;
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
        let half_width = 0.5 * width;
        let phase_now = start + rate * t;
        let mut next = f64::INFINITY;
        for &(track, radius, rho) in tracks {
            let mut kinks = [half_width, f64::NAN, f64::NAN];
            if profile == DefectProfile::Pivot {
                kinks[1] = 0.0;
                // 0.5 rho (w/2 - |u|)^2 = H inside the pit.
                let capped = half_width - (2.0 * depth / rho).sqrt();
                if capped > 0.0 {
                    kinks[2] = capped;
                }
            }
            for u in kinks.into_iter().filter(|u| !u.is_nan()) {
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
