//! Localized defects (MODEL.md section 4): the extra clearance `lambda` a
//! ball meets when its contact crosses a pit.
//!
//! A ball cannot reach the bottom of a pit narrower than itself, so every
//! profile is capped by the relative sag of the ball's path; the `pivot`
//! profile follows the ball centre rocking over the pit's edges.

use crate::geometry::BearingGeometry;
use crate::kinematics::Orbit;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_1_PI, FRAC_PI_2, PI};

/// Most defects one bearing may carry (the right-hand side keeps them on
/// the stack).
pub const MAX_DEFECTS: usize = 8;

/// Where a defect sits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum DefectLocation {
    /// On the fixed outer raceway, centred at `angle` (rad).
    Outer { angle: f64 },
    /// On the turning inner raceway, centred at `angle` (rad) at `t = 0`.
    Inner { angle: f64 },
    /// On ball `ball`, at spin phase `spin_phase` (rad) at `t = 0`; phase 0
    /// faces the outer raceway, `pi` the inner one.
    Ball { ball: usize, spin_phase: f64 },
}

impl DefectLocation {
    pub fn kind_name(&self) -> &'static str {
        match self {
            DefectLocation::Outer { .. } => "outer",
            DefectLocation::Inner { .. } => "inner",
            DefectLocation::Ball { .. } => "ball",
        }
    }
}

/// The shape of the clearance across the defect.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DefectProfile {
    /// Constant depth: the force jumps at the edges.
    Rectangular,
    /// A half sine wave across the width.
    HalfSine,
    /// The ball centre's path rocking over the edges (default).
    #[default]
    Pivot,
}

impl DefectProfile {
    pub fn name(&self) -> &'static str {
        match self {
            DefectProfile::Rectangular => "rectangular",
            DefectProfile::HalfSine => "half_sine",
            DefectProfile::Pivot => "pivot",
        }
    }
}

/// One localized defect, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Defect {
    pub location: DefectLocation,
    /// Width `w` along the rolling direction (m); a round pit of radius `a`
    /// has `w = 2a`.
    pub width: f64,
    /// Depth `H` (m).
    pub depth: f64,
    pub profile: DefectProfile,
}

/// What is wrong with a defect; `field` names the defect's field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct DefectError {
    pub field: &'static str,
    pub message: String,
}

/// Relative curvature of the ball's path against the outer raceway,
/// `rho_rel = 2/D - 1/R_o`.
pub fn outer_relative_curvature(geometry: &BearingGeometry) -> f64 {
    2.0 / geometry.ball_diameter - 1.0 / geometry.outer_race_radius()
}

/// Relative curvature against the inner raceway, `rho_rel = 2/D + 1/R_i`.
pub fn inner_relative_curvature(geometry: &BearingGeometry) -> f64 {
    2.0 / geometry.ball_diameter + 1.0 / geometry.inner_race_radius()
}

/// Kinks closer together in time than this (s) are one event.
pub const EVENT_RESOLUTION: f64 = 1e-11;

/// Rounds to the nearest integer (ties to even) by adding and removing
/// 1.5 * 2^52, in the FPU's own rounding: `round` is a library call on
/// baseline x86-64 and sat at 5 % of a simulation's profile, and a
/// conversion to an integer and back costs twice the two additions.
/// Exact for `|x| < 2^51`, every angle count here; larger values go to
/// the library.
#[inline]
fn round_to_integer(x: f64) -> f64 {
    const SHIFT: f64 = 1.5 * (1u64 << 52) as f64;
    if x.abs() < (1u64 << 51) as f64 {
        (x + SHIFT) - SHIFT
    } else {
        x.round_ties_even()
    }
}

/// `profile_clearance` for a ball that may be outside the defect: the
/// common case, answered by one comparison.
#[inline]
fn clearance_if_inside(
    profile: DefectProfile,
    width: f64,
    depth: f64,
    rho_rel: f64,
    u: f64,
) -> Option<f64> {
    (u.abs() <= 0.5 * width).then(|| profile_clearance(profile, width, depth, rho_rel, u))
}

/// `wrap` of MODEL.md: an angle mapped to `(-pi, pi]`.
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    // A multiplication by 1/(2 pi) rather than a division: the quotient
    // only picks the whole turns to remove, and a last-bit difference there
    // moves the result between -pi and pi, which the test below settles.
    let wrapped = angle - 2.0 * PI * round_to_integer(angle * (0.5 * FRAC_1_PI));
    // `round` leaves [-pi, pi]; move -pi to +pi so the interval is half-open.
    if wrapped <= -PI {
        wrapped + 2.0 * PI
    } else {
        wrapped
    }
}

/// The clearance of one profile at arc length `u` from the defect centre,
/// with relative curvature `rho_rel` of the surface the ball rolls on.
#[inline]
pub fn profile_clearance(
    profile: DefectProfile,
    width: f64,
    depth: f64,
    rho_rel: f64,
    u: f64,
) -> f64 {
    let half_width = 0.5 * width;
    let xi = u / half_width;
    if xi.abs() > 1.0 {
        return 0.0;
    }
    match profile {
        DefectProfile::Rectangular => depth.min(width * width / 8.0 * rho_rel),
        DefectProfile::HalfSine => {
            depth.min(width * width / 8.0 * rho_rel) * (FRAC_PI_2 * xi).cos()
        }
        DefectProfile::Pivot => {
            let from_edge = half_width * (1.0 - xi.abs());
            depth.min(0.5 * rho_rel * from_edge * from_edge)
        }
    }
}

/// A defect with its geometry-dependent constants resolved once, so the
/// right-hand side only evaluates the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedDefect {
    pub defect: Defect,
    /// `rho_rel` against the outer raceway.
    outer_rho: f64,
    /// `rho_rel` against the inner raceway.
    inner_rho: f64,
    outer_radius: f64,
    inner_radius: f64,
    ball_radius: f64,
    /// `2 pi BSF` (rad/s), the spin rate of a ball relative to the cage.
    spin_rate: f64,
}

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
    /// `spin_rate` is `2 pi BSF` in rad/s.
    pub fn new(defect: Defect, geometry: &BearingGeometry, spin_rate: f64) -> Self {
        Self {
            defect,
            outer_rho: outer_relative_curvature(geometry),
            inner_rho: inner_relative_curvature(geometry),
            outer_radius: geometry.outer_race_radius(),
            inner_radius: geometry.inner_race_radius(),
            ball_radius: geometry.ball_diameter / 2.0,
            spin_rate,
        }
    }

    /// The deepest clearance the ball's path can reach (`min(H, h_max)` on
    /// the raceway it meets), used to bound step sizes and for reports.
    pub fn effective_depth(&self) -> f64 {
        let rho = match self.defect.location {
            DefectLocation::Outer { .. } => self.outer_rho,
            DefectLocation::Inner { .. } => self.inner_rho,
            DefectLocation::Ball { .. } => self.outer_rho.max(self.inner_rho),
        };
        self.defect
            .depth
            .min(self.defect.width * self.defect.width / 8.0 * rho)
    }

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

    /// Time a contact takes to cross the defect, for a shaft turning at
    /// `shaft_speed` with the cage at `cage_speed` (rad/s).
    pub fn passage_time(&self, shaft_speed: f64, cage_speed: f64) -> f64 {
        let w = self.defect.width;
        let relative_speed = match self.defect.location {
            DefectLocation::Outer { .. } => self.outer_radius * cage_speed.abs(),
            DefectLocation::Inner { .. } => self.inner_radius * (shaft_speed - cage_speed).abs(),
            DefectLocation::Ball { .. } => self.ball_radius * self.spin_rate.abs(),
        };
        if relative_speed > 0.0 {
            w / relative_speed
        } else {
            f64::INFINITY
        }
    }

    /// The one ball that can be in this defect at time `t`, and its orbital
    /// angle, for balls at `theta_first + j spacing`. A raceway defect is
    /// narrower than the ball pitch (validated), so only the ball nearest to
    /// its centre can touch it; evaluating that ball alone keeps the cost of
    /// a defect independent of the ball count.
    #[inline]
    pub fn candidate_ball(
        &self,
        theta_first: f64,
        spacing: f64,
        ball_count: usize,
        t: f64,
        shaft_speed: f64,
    ) -> (usize, f64) {
        let centre = match self.defect.location {
            DefectLocation::Outer { angle } => angle,
            DefectLocation::Inner { angle } => angle + shaft_speed * t,
            DefectLocation::Ball { ball, .. } => {
                return (ball, theta_first + spacing * ball as f64);
            }
        };
        let steps = round_to_integer((centre - theta_first) / spacing);
        let ball = (steps as i64).rem_euclid(ball_count as i64) as usize;
        (ball, theta_first + spacing * ball as f64)
    }

    /// The ball in this defect at time `t` and its clearance, or `None` when
    /// no ball is in it: [`candidate_ball`](Self::candidate_ball) and
    /// [`clearance`](Self::clearance) in one, for the right-hand side.
    ///
    /// Most evaluations find the defect empty, so this is arranged to say so
    /// early and cheaply: the nearest ball's offset from a raceway defect's
    /// centre, `spacing (n - x)` with `x` the centre in ball spacings from
    /// ball 0 and `n = round(x)`, is already wrapped, so the emptiness test
    /// needs one rounding and no division; the ball index (a remainder) is
    /// only formed for a ball that is inside.
    #[inline]
    pub fn touching_ball(
        &self,
        theta_first: f64,
        spacing: f64,
        ball_count: usize,
        t: f64,
        shaft_speed: f64,
    ) -> Option<(usize, f64)> {
        let Defect {
            width,
            depth,
            profile,
            location,
        } = self.defect;
        let (centre, radius, rho) = match location {
            DefectLocation::Outer { angle } => (angle, self.outer_radius, self.outer_rho),
            DefectLocation::Inner { angle } => {
                (angle + shaft_speed * t, self.inner_radius, self.inner_rho)
            }
            DefectLocation::Ball { ball, spin_phase } => {
                // The defect faces the outer raceway at phi = 0 and the inner
                // at phi = pi (mod 2 pi): one rounding by half turns finds
                // the nearer and the offset from it, `wrap(phi)` or
                // `wrap(phi - pi)`, whichever is under pi/2.
                let phase = spin_phase + self.spin_rate * t;
                let half_turns = round_to_integer(phase * FRAC_1_PI);
                let u = self.ball_radius * (phase - PI * half_turns);
                if u.abs() > 0.5 * width {
                    return None;
                }
                let rho = if (half_turns as i64) & 1 == 0 {
                    self.outer_rho
                } else {
                    self.inner_rho
                };
                return Some((ball, profile_clearance(profile, width, depth, rho, u)));
            }
        };
        let spacings = (centre - theta_first) * spacing.recip();
        let nearest = round_to_integer(spacings);
        let u = radius * spacing * (nearest - spacings);
        let lambda = clearance_if_inside(profile, width, depth, rho, u)?;
        let ball = (nearest as i64).rem_euclid(ball_count as i64) as usize;
        Some((ball, lambda))
    }

    /// Clearance `lambda` added to ball `ball` at orbital angle `theta` (rad)
    /// and time `t` (s), with the shaft at speed `shaft_speed` (rad/s).
    #[inline]
    pub fn clearance(&self, ball: usize, theta: f64, t: f64, shaft_speed: f64) -> f64 {
        let Defect {
            width,
            depth,
            profile,
            location,
        } = self.defect;
        match location {
            DefectLocation::Outer { angle } => {
                let u = self.outer_radius * wrap_angle(theta - angle);
                profile_clearance(profile, width, depth, self.outer_rho, u)
            }
            DefectLocation::Inner { angle } => {
                let u = self.inner_radius * wrap_angle(theta - angle - shaft_speed * t);
                profile_clearance(profile, width, depth, self.inner_rho, u)
            }
            DefectLocation::Ball {
                ball: defect_ball,
                spin_phase,
            } => {
                if ball != defect_ball {
                    return 0.0;
                }
                let phase = spin_phase + self.spin_rate * t;
                let u_outer = self.ball_radius * wrap_angle(phase);
                let u_inner = self.ball_radius * wrap_angle(phase - PI);
                profile_clearance(profile, width, depth, self.outer_rho, u_outer)
                    + profile_clearance(profile, width, depth, self.inner_rho, u_inner)
            }
        }
    }
}

impl Defect {
    /// Checks a defect against the bearing it sits in.
    pub fn validate(&self, geometry: &BearingGeometry) -> Result<(), DefectError> {
        let err = |field: &'static str, message: String| DefectError { field, message };
        if !(self.width.is_finite() && self.width > 0.0) {
            return Err(err(
                "width",
                format!("must be positive, got {} m", self.width),
            ));
        }
        if !(self.depth.is_finite() && self.depth > 0.0) {
            return Err(err(
                "depth",
                format!("must be positive, got {} m", self.depth),
            ));
        }
        match self.location {
            DefectLocation::Outer { angle } | DefectLocation::Inner { angle } => {
                if !angle.is_finite() {
                    return Err(err("angle", "must be finite".into()));
                }
                let (raceway, radius) = match self.location {
                    DefectLocation::Outer { .. } => ("outer", geometry.outer_race_radius()),
                    _ => ("inner", geometry.inner_race_radius()),
                };
                let pitch = geometry.ball_pitch_arc(radius);
                if self.width >= pitch {
                    return Err(err(
                        "width",
                        format!(
                            "{} m is wider than the gap between two balls on the {raceway} raceway ({} m = 2 pi R / Z): more than one ball would sit in the defect",
                            self.width, pitch
                        ),
                    ));
                }
            }
            DefectLocation::Ball { ball, spin_phase } => {
                if ball >= geometry.ball_count {
                    return Err(err(
                        "ball",
                        format!(
                            "ball index {ball} does not exist: the bearing has balls 0 to {}",
                            geometry.ball_count - 1
                        ),
                    ));
                }
                if !spin_phase.is_finite() {
                    return Err(err("spin_phase", "must be finite".into()));
                }
                // The outer and inner contact zones sit half a turn apart on
                // the ball; a wider defect would be in both at once.
                let limit = PI * geometry.ball_diameter / 2.0;
                if self.width >= limit {
                    return Err(err(
                        "width",
                        format!(
                            "{} m is too wide for a ball defect: it must stay below a quarter of the ball's circumference ({} m)",
                            self.width, limit
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One defect of each kind, placed as the tests below need them.
    const EVERY_LOCATION: [DefectLocation; 3] = [
        DefectLocation::Outer { angle: -FRAC_PI_2 },
        DefectLocation::Inner { angle: 0.3 },
        DefectLocation::Ball {
            ball: 4,
            spin_phase: FRAC_PI_2,
        },
    ];

    #[test]
    fn wrap_maps_into_the_half_open_interval() {
        for (angle, want) in [
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (2.5 * PI, 0.5 * PI),
            (-2.5 * PI, -0.5 * PI),
            (1000.25 * 2.0 * PI, 0.5 * PI),
        ] {
            let got = wrap_angle(angle);
            assert!(
                (got - want).abs() < 1e-9,
                "wrap({angle}) = {got}, want {want}"
            );
            assert!(got > -PI && got <= PI);
        }
    }

    #[test]
    fn touching_ball_agrees_with_the_reference_path() {
        let geometry = crate::catalogue::lookup("6205")
            .expect("catalogued")
            .geometry();
        let (shaft_speed, spin_rate) = (188.0, 443.0);
        let cage_speed = 75.3;
        let spacing = 2.0 * PI / geometry.ball_count as f64;
        let mut touched = 0;
        for location in EVERY_LOCATION {
            for profile in [
                DefectProfile::Rectangular,
                DefectProfile::HalfSine,
                DefectProfile::Pivot,
            ] {
                let defect = ResolvedDefect::new(
                    Defect {
                        location,
                        width: 1e-3,
                        depth: 1e-4,
                        profile,
                    },
                    &geometry,
                    spin_rate,
                );
                for k in 0..200_000 {
                    let t = k as f64 * 2.5e-6;
                    let theta_first = 0.1 + cage_speed * t;
                    let (ball, theta) = defect.candidate_ball(
                        theta_first,
                        spacing,
                        geometry.ball_count,
                        t,
                        shaft_speed,
                    );
                    let reference = defect.clearance(ball, theta, t, shaft_speed);
                    let fast = defect.touching_ball(
                        theta_first,
                        spacing,
                        geometry.ball_count,
                        t,
                        shaft_speed,
                    );
                    match fast {
                        Some((fast_ball, lambda)) => {
                            touched += 1;
                            assert_eq!(fast_ball, ball, "{location:?} {profile:?} t={t}");
                            assert!(
                                (lambda - reference).abs() <= 1e-12 * defect.effective_depth(),
                                "{location:?} {profile:?} t={t}: {lambda} vs {reference}"
                            );
                        }
                        None => assert!(
                            reference <= 1e-12 * defect.effective_depth(),
                            "{location:?} {profile:?} t={t}: missed {reference}"
                        ),
                    }
                }
            }
        }
        assert!(touched > 1000, "the scan must cross the defects: {touched}");
    }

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

    #[test]
    fn fast_rounding_agrees_with_the_library() {
        // Ties go to even: every caller rounds a position to the nearest
        // ball or turn, where a tie is half a spacing from any defect.
        for x in [
            0.0,
            0.49,
            0.5,
            1.5,
            -0.5,
            -1.5,
            2.4999,
            -7.51,
            123456.5,
            -2.0f64.powi(51) - 0.5,
            2.0f64.powi(51) + 1.0,
            1e300,
        ] {
            assert_eq!(round_to_integer(x), x.round_ties_even(), "{x}");
        }
    }
}
