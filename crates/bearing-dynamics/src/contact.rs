//! Hertz point-contact stiffness by the Hamrock-Brewe approximations
//! (docs/model.md section 2), so that a ball's load is `Q = K delta^1.5`.
//!
//! The approximations replace the complete elliptic integrals and the
//! ellipticity by closed forms; the test suite holds them against the exact
//! Hertz solution.

use crate::geometry::BearingGeometry;
use serde::{Deserialize, Serialize};

/// Load-deflection constants (N/m^1.5) of one ball's contacts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactStiffness {
    /// Ball against the inner raceway, `K_i`.
    pub inner: f64,
    /// Ball against the outer raceway, `K_o`.
    pub outer: f64,
    /// Both contacts in series, `K_n`.
    pub combined: f64,
}

/// Principal curvature sums of one contact: `1/R_x` (rolling direction) and
/// `1/R_y` (across the groove), in 1/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactCurvature {
    pub inv_rx: f64,
    pub inv_ry: f64,
}

impl ContactCurvature {
    /// The ball against the inner raceway.
    pub fn inner(geometry: &BearingGeometry) -> Self {
        let d = geometry.ball_diameter;
        Self {
            inv_rx: (2.0 / d) / (1.0 - geometry.gamma()),
            inv_ry: 2.0 / d - 1.0 / (geometry.inner_groove_ratio * d),
        }
    }

    /// The ball against the outer raceway.
    pub fn outer(geometry: &BearingGeometry) -> Self {
        let d = geometry.ball_diameter;
        Self {
            inv_rx: (2.0 / d) / (1.0 + geometry.gamma()),
            inv_ry: 2.0 / d - 1.0 / (geometry.outer_groove_ratio * d),
        }
    }
}

/// `K = pi k E' sqrt(R Ee / (4.5 Ff^3))` for one contact.
pub fn hamrock_brewe_stiffness(curvature: ContactCurvature, reduced_modulus: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let r = 1.0 / (curvature.inv_rx + curvature.inv_ry);
    let a_r = (1.0 / curvature.inv_ry) / (1.0 / curvature.inv_rx);
    let k = a_r.powf(2.0 / PI);
    let ee = 1.0 + (FRAC_PI_2 - 1.0) / a_r;
    let ff = FRAC_PI_2 + (FRAC_PI_2 - 1.0) * a_r.ln();
    PI * k * reduced_modulus * (r * ee / (4.5 * ff.powi(3))).sqrt()
}

/// The Hertz load of one contact, `Q = K delta^1.5` (N) for a deflection
/// `delta` (m) and a load-deflection constant `K` (N/m^1.5); no load for a
/// gap (`delta <= 0`). Every scalar path that loads a contact takes it
/// from here; the AVX2 contact kernel is its vector copy. Written as
/// `K d sqrt(d)` with `d = max(delta, 0)`: a square root rather than a
/// power, and no branch, so a loop over balls vectorises.
#[inline(always)]
pub fn hertz_load(stiffness: f64, deflection: f64) -> f64 {
    let deflection = deflection.max(0.0);
    stiffness * deflection * deflection.sqrt()
}

/// `K_n = (K_i^(-2/3) + K_o^(-2/3))^(-3/2)`.
pub fn series_stiffness(inner: f64, outer: f64) -> f64 {
    (inner.powf(-2.0 / 3.0) + outer.powf(-2.0 / 3.0)).powf(-1.5)
}

impl ContactStiffness {
    pub fn new(geometry: &BearingGeometry) -> Self {
        let e_reduced = geometry.reduced_modulus();
        let inner = hamrock_brewe_stiffness(ContactCurvature::inner(geometry), e_reduced);
        let outer = hamrock_brewe_stiffness(ContactCurvature::outer(geometry), e_reduced);
        Self {
            inner,
            outer,
            combined: series_stiffness(inner, outer),
        }
    }
}

/// The Hertz contact's semi-axis `b` along the rolling direction (m) at
/// load `Q` (N), by the same approximations as the stiffness (Hamrock and
/// Brewe): `b = (6 Ee Q R / (pi k E'))^(1/3)`, the minor semi-axis (the
/// ellipse's long axis lies across the groove). Zero without load.
pub fn contact_half_width(curvature: ContactCurvature, reduced_modulus: f64, load: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let r = 1.0 / (curvature.inv_rx + curvature.inv_ry);
    let a_r = (1.0 / curvature.inv_ry) / (1.0 / curvature.inv_rx);
    let k = a_r.powf(2.0 / PI);
    let ee = 1.0 + (FRAC_PI_2 - 1.0) / a_r;
    (6.0 * ee * load.max(0.0) * r / (PI * k * reduced_modulus)).cbrt()
}
