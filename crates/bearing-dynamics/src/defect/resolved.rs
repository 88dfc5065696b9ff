//! A defect resolved against its bearing: the clearance it gives a ball at
//! an instant, for the ball's two contacts apart and summed (docs/model.md
//! section 4), and the fast lookup the rigid-ring kernel takes of the one
//! ball it can hold, tested against the plain clearance.

use super::definition::{Defect, DefectLocation};
use super::profile::{
    clearance_if_inside, inner_relative_curvature, outer_relative_curvature, profile_clearance,
    round_to_integer, wrap_angle,
};
use crate::geometry::BearingGeometry;
use std::f64::consts::{FRAC_1_PI, PI};

/// The clearances a defect adds to one ball's two contacts (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RacewayClearances {
    /// At the ball's contact with the inner raceway.
    pub inner: f64,
    /// At its contact with the outer raceway.
    pub outer: f64,
}

/// A defect with its geometry-dependent constants resolved once, so the
/// right-hand side only evaluates the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedDefect {
    pub defect: Defect,
    /// `rho_rel` against the outer raceway.
    pub(super) outer_rho: f64,
    /// `rho_rel` against the inner raceway.
    pub(super) inner_rho: f64,
    pub(super) outer_radius: f64,
    pub(super) inner_radius: f64,
    pub(super) ball_radius: f64,
    /// `2 pi BSF` (rad/s), the spin rate of a ball relative to the cage.
    pub(super) spin_rate: f64,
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

    /// The clearances this defect adds to ball `ball`'s two contacts at
    /// orbital angle `theta` (rad) and time `t` (s), the shaft at
    /// `shaft_speed` (rad/s). A raceway defect opens only the contact on its
    /// raceway. A ball defect opens the outer contact where its spin phase
    /// faces the outer raceway (`phi_b = 0`, with the outer raceway's
    /// `rho_rel`) and the inner one where it faces the inner raceway (`phi_b
    /// = pi`); never both, being narrower than a quarter of the ball's
    /// circumference (validated).
    #[inline]
    pub fn raceway_clearances(
        &self,
        ball: usize,
        theta: f64,
        t: f64,
        shaft_speed: f64,
    ) -> RacewayClearances {
        let Defect {
            width,
            depth,
            profile,
            location,
        } = self.defect;
        match location {
            DefectLocation::Outer { angle } => {
                let u = self.outer_radius * wrap_angle(theta - angle);
                RacewayClearances {
                    inner: 0.0,
                    outer: profile_clearance(profile, width, depth, self.outer_rho, u),
                }
            }
            DefectLocation::Inner { angle } => {
                let u = self.inner_radius * wrap_angle(theta - angle - shaft_speed * t);
                RacewayClearances {
                    inner: profile_clearance(profile, width, depth, self.inner_rho, u),
                    outer: 0.0,
                }
            }
            DefectLocation::Ball {
                ball: defect_ball,
                spin_phase,
            } => {
                if ball != defect_ball {
                    return RacewayClearances::default();
                }
                let phase = spin_phase + self.spin_rate * t;
                let u_outer = self.ball_radius * wrap_angle(phase);
                let u_inner = self.ball_radius * wrap_angle(phase - PI);
                RacewayClearances {
                    inner: profile_clearance(profile, width, depth, self.inner_rho, u_inner),
                    outer: profile_clearance(profile, width, depth, self.outer_rho, u_outer),
                }
            }
        }
    }

    /// Clearance `lambda` added to ball `ball` at orbital angle `theta` (rad)
    /// and time `t` (s), with the shaft at speed `shaft_speed` (rad/s): the
    /// two contacts' clearances added, as docs/model.md's massless ball, with
    /// one deflection, takes them.
    #[inline]
    pub fn clearance(&self, ball: usize, theta: f64, t: f64, shaft_speed: f64) -> f64 {
        let RacewayClearances { inner, outer } =
            self.raceway_clearances(ball, theta, t, shaft_speed);
        inner + outer
    }
}

#[cfg(test)]
mod tests {
    use super::super::definition::DefectProfile;
    use super::super::definition::testing::EVERY_LOCATION;
    use super::*;
    use crate::case::Case;
    use crate::kinematics::FaultFrequencies;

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
    fn a_defect_opens_the_contact_on_its_raceway_only() {
        let case = Case::cwru_6205_outer();
        let g = &case.geometry;
        let speed = case.operating.shaft_speed;
        let spin = 2.0 * PI * FaultFrequencies::new(g, speed).bsf;
        for location in [
            DefectLocation::Outer { angle: -1.2 },
            DefectLocation::Inner { angle: 0.4 },
            DefectLocation::Ball {
                ball: 2,
                spin_phase: 0.3,
            },
        ] {
            for profile in [
                DefectProfile::Rectangular,
                DefectProfile::HalfSine,
                DefectProfile::Pivot,
            ] {
                let defect = Defect {
                    location,
                    width: 0.5e-3,
                    depth: 0.1e-3,
                    profile,
                };
                let resolved = ResolvedDefect::new(defect, g, spin);
                let (mut inner, mut outer) = (0, 0);
                for k in 0..20_000 {
                    let t = k as f64 * 1e-5;
                    let theta = -1.2 + 3.0 * t;
                    let c = resolved.raceway_clearances(2, theta, t, speed);
                    assert!(
                        c.inner == 0.0 || c.outer == 0.0,
                        "{location:?} {profile:?} t {t}"
                    );
                    inner += usize::from(c.inner > 0.0);
                    outer += usize::from(c.outer > 0.0);
                }
                let (inner_met, outer_met) = match location {
                    DefectLocation::Outer { .. } => (false, true),
                    DefectLocation::Inner { .. } => (true, false),
                    DefectLocation::Ball { .. } => (true, true),
                };
                assert_eq!(
                    (inner > 0, outer > 0),
                    (inner_met, outer_met),
                    "{location:?} {profile:?}: contacts opened {inner} (inner) and {outer} (outer) times"
                );
            }
        }
    }
}
