//! Defect clearances split by raceway: MODEL.md section 4's `lambda`, but
//! kept apart for the inner and the outer contact, because in this model
//! each ball meets each raceway through its own contact.
//!
//! A raceway defect opens only the contact on its raceway. A ball defect
//! opens the outer contact where its spin phase faces the outer raceway
//! (`phi_b = 0`) and the inner contact where it faces the inner one
//! (`phi_b = pi`); MODEL.md adds the two because a massless ball has one
//! deflection, here each goes to its own contact. Their sum is exactly
//! [`ResolvedDefect::clearance`], which a test holds.

use crate::defect::{
    Defect, DefectLocation, ResolvedDefect, inner_relative_curvature, outer_relative_curvature,
    profile_clearance, wrap_angle,
};
use crate::geometry::BearingGeometry;
use std::f64::consts::PI;

/// One defect with what the split clearance needs resolved once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitDefect {
    /// The same defect as the rigid-ring model resolves it: candidate ball,
    /// passage time.
    pub resolved: ResolvedDefect,
    outer_rho: f64,
    inner_rho: f64,
    outer_radius: f64,
    inner_radius: f64,
    ball_radius: f64,
    /// `2 pi BSF` (rad/s).
    spin_rate: f64,
}

/// The clearances a defect adds to one ball's two contacts (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Clearances {
    pub inner: f64,
    pub outer: f64,
}

impl SplitDefect {
    /// `spin_rate` is `2 pi BSF` in rad/s.
    pub fn new(defect: Defect, geometry: &BearingGeometry, spin_rate: f64) -> Self {
        Self {
            resolved: ResolvedDefect::new(defect, geometry, spin_rate),
            outer_rho: outer_relative_curvature(geometry),
            inner_rho: inner_relative_curvature(geometry),
            outer_radius: geometry.outer_race_radius(),
            inner_radius: geometry.inner_race_radius(),
            ball_radius: geometry.ball_diameter / 2.0,
            spin_rate,
        }
    }

    /// The clearances of ball `ball` at orbital angle `theta` (rad) and time
    /// `t` (s), shaft at `shaft_speed` (rad/s).
    #[inline]
    pub fn clearances(&self, ball: usize, theta: f64, t: f64, shaft_speed: f64) -> Clearances {
        let Defect {
            width,
            depth,
            profile,
            location,
        } = self.resolved.defect;
        match location {
            DefectLocation::Outer { angle } => {
                let u = self.outer_radius * wrap_angle(theta - angle);
                Clearances {
                    inner: 0.0,
                    outer: profile_clearance(profile, width, depth, self.outer_rho, u),
                }
            }
            DefectLocation::Inner { angle } => {
                let u = self.inner_radius * wrap_angle(theta - angle - shaft_speed * t);
                Clearances {
                    inner: profile_clearance(profile, width, depth, self.inner_rho, u),
                    outer: 0.0,
                }
            }
            DefectLocation::Ball {
                ball: defect_ball,
                spin_phase,
            } => {
                if ball != defect_ball {
                    return Clearances::default();
                }
                let phase = spin_phase + self.spin_rate * t;
                let u_outer = self.ball_radius * wrap_angle(phase);
                let u_inner = self.ball_radius * wrap_angle(phase - PI);
                Clearances {
                    inner: profile_clearance(profile, width, depth, self.inner_rho, u_inner),
                    outer: profile_clearance(profile, width, depth, self.outer_rho, u_outer),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::defect::DefectProfile;
    use crate::kinematics::FaultFrequencies;

    #[test]
    fn split_clearances_add_up_to_the_rigid_models() {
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
                let split = SplitDefect::new(defect, g, spin);
                let mut touched = 0;
                for k in 0..20_000 {
                    let t = k as f64 * 1e-5;
                    let theta = -1.2 + 3.0 * t;
                    let c = split.clearances(2, theta, t, speed);
                    let rigid = split.resolved.clearance(2, theta, t, speed);
                    assert_eq!(c.inner + c.outer, rigid, "{location:?} {profile:?} t {t}");
                    assert!(c.inner == 0.0 || c.outer == 0.0);
                    touched += usize::from(rigid > 0.0);
                }
                assert!(touched > 0, "{location:?}: the defect was never met");
            }
        }
    }
}
