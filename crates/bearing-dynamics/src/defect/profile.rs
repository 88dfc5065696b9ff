//! The clearance `lambda` a ball meets across a defect (docs/model.md section
//! 4), for each profile, as a function of the arc length `u` from the
//! defect's centre along the surface the ball rolls on.

use super::definition::DefectProfile;
use crate::geometry::BearingGeometry;
use std::f64::consts::{FRAC_1_PI, FRAC_PI_2, PI};

/// Relative curvature of the ball's path against the outer raceway,
/// `rho_rel = 2/D - 1/R_o`.
pub fn outer_relative_curvature(geometry: &BearingGeometry) -> f64 {
    2.0 / geometry.ball_diameter - 1.0 / geometry.outer_race_radius()
}

/// Relative curvature against the inner raceway, `rho_rel = 2/D + 1/R_i`.
pub fn inner_relative_curvature(geometry: &BearingGeometry) -> f64 {
    2.0 / geometry.ball_diameter + 1.0 / geometry.inner_race_radius()
}

/// Rounds to the nearest integer (ties to even) by adding and removing
/// 1.5 * 2^52, in the FPU's own rounding: `round` is a library call on
/// baseline x86-64 and sat at 5 % of a simulation's profile, and a
/// conversion to an integer and back costs twice the two additions.
/// Exact for `|x| < 2^51`, every angle count here; larger values go to
/// the library.
#[inline]
pub(super) fn round_to_integer(x: f64) -> f64 {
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
pub(super) fn clearance_if_inside(
    profile: DefectProfile,
    width: f64,
    depth: f64,
    rho_rel: f64,
    u: f64,
) -> Option<f64> {
    (u.abs() <= 0.5 * width).then(|| profile_clearance(profile, width, depth, rho_rel, u))
}

/// `wrap` of docs/model.md: an angle mapped to `(-pi, pi]`.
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

#[cfg(test)]
mod tests {
    use super::*;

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
