//! What a localized defect is (docs/model.md section 4: kind and place, width,
//! depth, profile), as plain data in SI units, and the checks it must pass
//! against the bearing it sits in.

use crate::geometry::BearingGeometry;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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
        // A pit deeper than the ball is a unit slip (mm as um, say): the
        // ball would fall through it; a race's section is not in the model,
        // and the ball is the smaller of the two.
        if self.depth >= geometry.ball_diameter {
            return Err(err(
                "depth",
                format!(
                    "{} m is not shallower than the ball's diameter ({} m)",
                    self.depth, geometry.ball_diameter
                ),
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
pub(super) mod testing {
    use super::DefectLocation;
    use std::f64::consts::FRAC_PI_2;

    /// One defect of each kind, placed as the submodules' tests need them.
    pub const EVERY_LOCATION: [DefectLocation; 3] = [
        DefectLocation::Outer { angle: -FRAC_PI_2 },
        DefectLocation::Inner { angle: 0.3 },
        DefectLocation::Ball {
            ball: 4,
            spin_phase: FRAC_PI_2,
        },
    ];
}
