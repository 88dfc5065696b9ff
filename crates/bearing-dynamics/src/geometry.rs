//! Bearing geometry (docs/model.md section 1).
//!
//! Geometry is kept as the handful of numbers a maker's sheet or a data set's
//! documentation gives, and everything else is derived on demand, so there is
//! one source of truth for a case and a reader can check each formula against
//! docs/model.md.

use serde::{Deserialize, Serialize};

/// A deep-groove (or angular-contact) ball bearing, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingGeometry {
    /// Number of balls `Z`.
    pub ball_count: usize,
    /// Ball diameter `D` (m).
    pub ball_diameter: f64,
    /// Pitch diameter `d_m` (m).
    pub pitch_diameter: f64,
    /// Inner groove radius ratio `f_i = r_groove_i / D`.
    pub inner_groove_ratio: f64,
    /// Outer groove radius ratio `f_o = r_groove_o / D`.
    pub outer_groove_ratio: f64,
    /// Diametral clearance `P_d` (m); negative is a preload (interference).
    pub diametral_clearance: f64,
    /// Nominal contact angle `alpha_0` (rad); 0 for a deep-groove bearing.
    pub contact_angle: f64,
    /// Elastic modulus `E` of balls and rings (Pa).
    pub elastic_modulus: f64,
    /// Poisson ratio `nu` of balls and rings.
    pub poisson_ratio: f64,
}

/// What is wrong with a geometry. `field` is the geometry field's name, so a
/// caller that knows how the user spelled it can say where the error is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct GeometryError {
    pub field: &'static str,
    pub message: String,
}

fn geometry_error(field: &'static str, message: impl Into<String>) -> GeometryError {
    GeometryError {
        field,
        message: message.into(),
    }
}

impl BearingGeometry {
    /// `gamma = D cos(alpha_0) / d_m`.
    pub fn gamma(&self) -> f64 {
        self.ball_diameter * self.contact_angle.cos() / self.pitch_diameter
    }

    /// `R_i = (d_m - D) / 2`, the inner raceway radius in the rolling direction.
    pub fn inner_race_radius(&self) -> f64 {
        (self.pitch_diameter - self.ball_diameter) / 2.0
    }

    /// `R_o = (d_m + D) / 2`, the outer raceway radius in the rolling direction.
    pub fn outer_race_radius(&self) -> f64 {
        (self.pitch_diameter + self.ball_diameter) / 2.0
    }

    /// `A0 = (f_i + f_o - 1) D`, the curvature-centre distance at first contact.
    pub fn curvature_centre_distance(&self) -> f64 {
        (self.inner_groove_ratio + self.outer_groove_ratio - 1.0) * self.ball_diameter
    }

    /// `E' = E / (1 - nu^2)`.
    pub fn reduced_modulus(&self) -> f64 {
        self.elastic_modulus / (1.0 - self.poisson_ratio * self.poisson_ratio)
    }

    /// Arc between two neighbouring ball contacts on a raceway of radius
    /// `race_radius`: the widest defect that holds one ball at a time.
    pub fn ball_pitch_arc(&self, race_radius: f64) -> f64 {
        2.0 * std::f64::consts::PI * race_radius / self.ball_count as f64
    }

    /// Checks that the geometry describes a ball bearing whose balls can
    /// touch both raceways.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let finite = [
            ("ball_diameter", self.ball_diameter),
            ("pitch_diameter", self.pitch_diameter),
            ("inner_groove_ratio", self.inner_groove_ratio),
            ("outer_groove_ratio", self.outer_groove_ratio),
            ("diametral_clearance", self.diametral_clearance),
            ("contact_angle", self.contact_angle),
            ("elastic_modulus", self.elastic_modulus),
            ("poisson_ratio", self.poisson_ratio),
        ];
        for (field, value) in finite {
            if !value.is_finite() {
                return Err(geometry_error(
                    field,
                    format!("must be a finite number, got {value}"),
                ));
            }
        }
        if self.ball_count < 3 {
            return Err(geometry_error(
                "ball_count",
                format!("a bearing needs at least 3 balls, got {}", self.ball_count),
            ));
        }
        if self.ball_diameter <= 0.0 {
            return Err(geometry_error("ball_diameter", "must be positive"));
        }
        if self.pitch_diameter <= self.ball_diameter {
            return Err(geometry_error(
                "pitch_diameter",
                format!(
                    "must exceed the ball diameter ({} m), got {} m",
                    self.ball_diameter, self.pitch_diameter
                ),
            ));
        }
        // Balls must fit around the pitch circle: the chord between two ball
        // centres is at least one ball diameter.
        let chord = self.pitch_diameter * (std::f64::consts::PI / self.ball_count as f64).sin();
        if chord < self.ball_diameter {
            return Err(geometry_error(
                "ball_count",
                format!(
                    "{} balls of {} m do not fit on a {} m pitch circle",
                    self.ball_count, self.ball_diameter, self.pitch_diameter
                ),
            ));
        }
        for (field, ratio) in [
            ("inner_groove_ratio", self.inner_groove_ratio),
            ("outer_groove_ratio", self.outer_groove_ratio),
        ] {
            if ratio <= 0.5 {
                return Err(geometry_error(
                    field,
                    format!("a groove radius ratio must exceed 0.5 (the ball's own), got {ratio}"),
                ));
            }
        }
        if !(0.0..std::f64::consts::FRAC_PI_2).contains(&self.contact_angle) {
            return Err(geometry_error(
                "contact_angle",
                format!("must be in [0, 90) degrees, got {} rad", self.contact_angle),
            ));
        }
        if self.elastic_modulus <= 0.0 {
            return Err(geometry_error("elastic_modulus", "must be positive"));
        }
        if !(0.0..0.5).contains(&self.poisson_ratio) {
            return Err(geometry_error(
                "poisson_ratio",
                format!("must be in [0, 0.5), got {}", self.poisson_ratio),
            ));
        }
        // A_r = A0 - P_d/2 must stay positive, or the curvature centres pass
        // each other and no ball can ever press on both raceways.
        let a0 = self.curvature_centre_distance();
        if self.diametral_clearance / 2.0 >= a0 {
            return Err(geometry_error(
                "diametral_clearance",
                format!(
                    "{} m makes contact impossible: half of it must stay below the curvature-centre distance A0 = (f_i + f_o - 1) D = {} m",
                    self.diametral_clearance, a0
                ),
            ));
        }
        if -self.diametral_clearance / 2.0 >= a0 {
            return Err(geometry_error(
                "diametral_clearance",
                format!(
                    "a preload of {} m exceeds the curvature-centre distance A0 = {} m",
                    -self.diametral_clearance, a0
                ),
            ));
        }
        Ok(())
    }
}
