//! `[[defects]]`: width or radius, kind-specific fields and their defaults,
//! and the rules of `Defect::validate` in mm and degrees: each field's own
//! (declared in `fields`), then those against the bearing.

use super::checks::{err, short};
use crate::error::FieldError;
use crate::fields::{DEFECT, check_fields};
use crate::schema::{DefectKind, DefectSpec, ProfileName};
use crate::units::{MM, position_angle_to_si};
use bearing_dynamics::{BearingGeometry, Defect, DefectLocation, DefectProfile};
use std::f64::consts::PI;

const DEFAULT_DEFECT_ANGLE_DEG: f64 = -90.0;
const DEFAULT_SPIN_PHASE_DEG: f64 = 90.0;
const DEFAULT_BALL: usize = 0;

/// Where a core defect came from: its `[[defects]]` index and whether its
/// width was given as `radius_mm`, so a core error can name the user's key.
#[derive(Debug, Clone, Copy)]
pub(super) struct DefectOrigin {
    pub(super) index: usize,
    pub(super) from_radius: bool,
}

pub(super) type ResolvedDefects = (Vec<DefectSpec>, Vec<Defect>, Vec<DefectOrigin>);

pub(super) fn resolve_defects(
    specs: &[DefectSpec],
    geometry: &BearingGeometry,
) -> Result<ResolvedDefects, FieldError> {
    let mut filled = Vec::with_capacity(specs.len());
    let mut defects = Vec::new();
    let mut origins = Vec::new();
    for (index, spec) in specs.iter().enumerate() {
        if spec.kind == DefectKind::None {
            // A switched-off defect: whatever else the entry says is moot,
            // so a sweep can turn one defect off without editing the rest.
            filled.push(DefectSpec {
                kind: DefectKind::None,
                width_mm: None,
                radius_mm: None,
                depth_mm: None,
                profile: None,
                angle_deg: None,
                ball: None,
                spin_phase_deg: None,
            });
            continue;
        }
        let (spec, defect, from_radius) = resolve_defect(index, spec, geometry)?;
        filled.push(spec);
        defects.push(defect);
        origins.push(DefectOrigin { index, from_radius });
    }
    Ok((filled, defects, origins))
}

fn resolve_defect(
    index: usize,
    spec: &DefectSpec,
    geometry: &BearingGeometry,
) -> Result<(DefectSpec, Defect, bool), FieldError> {
    let field = |name: &str| format!("defects[{index}].{name}");
    let kind = spec.kind.name();
    let (width_mm, width_field) = match (spec.width_mm, spec.radius_mm) {
        (Some(w), None) => (w, "width_mm"),
        (None, Some(r)) => (2.0 * r, "radius_mm"),
        (Some(w), Some(r)) => {
            return Err(err(
                field("radius_mm"),
                format!(
                    "give either width_mm or radius_mm (a round pit, width = 2 radius), not both; got width_mm = {w} and radius_mm = {r}"
                ),
            ));
        }
        (None, None) => {
            return Err(err(
                field("width_mm"),
                "missing: give width_mm, or radius_mm for a round pit (width = 2 radius)",
            ));
        }
    };
    if spec.depth_mm.is_none() {
        return Err(err(
            field("depth_mm"),
            "missing: give the defect's depth in mm",
        ));
    }
    let not_for = |name: &str, user: &str| {
        err(
            field(name),
            format!("not used by an {kind} defect (only by {user})"),
        )
    };
    let raceway = matches!(spec.kind, DefectKind::Outer | DefectKind::Inner);
    if raceway && spec.ball.is_some() {
        return Err(not_for("ball", "a ball defect"));
    }
    if raceway && spec.spin_phase_deg.is_some() {
        return Err(not_for("spin_phase_deg", "a ball defect"));
    }
    if !raceway && spec.angle_deg.is_some() {
        return Err(not_for("angle_deg", "outer and inner defects"));
    }
    // The entry as given, with the defaults of its kind.
    let given = DefectSpec {
        profile: Some(spec.profile.unwrap_or(ProfileName::Pivot)),
        angle_deg: raceway.then(|| spec.angle_deg.unwrap_or(DEFAULT_DEFECT_ANGLE_DEG)),
        ball: (!raceway).then(|| spec.ball.unwrap_or(DEFAULT_BALL)),
        spin_phase_deg: (!raceway).then(|| spec.spin_phase_deg.unwrap_or(DEFAULT_SPIN_PHASE_DEG)),
        ..spec.clone()
    };
    check_fields(&format!("defects[{index}]."), DEFECT, &given)?;
    let depth_mm = given.depth_mm.unwrap_or_default();
    let profile = given.profile.unwrap_or(ProfileName::Pivot);
    let d_mm = MM.from_si(geometry.ball_diameter);
    let z = geometry.ball_count;
    let location = match spec.kind {
        DefectKind::Outer | DefectKind::Inner => {
            let angle_deg = given.angle_deg.unwrap_or_default();
            let (raceway, radius_mm) = if spec.kind == DefectKind::Outer {
                ("outer", MM.from_si(geometry.outer_race_radius()))
            } else {
                ("inner", MM.from_si(geometry.inner_race_radius()))
            };
            let gap_mm = 2.0 * PI * radius_mm / z as f64;
            if width_mm >= gap_mm {
                return Err(err(
                    field(width_field),
                    format!(
                        "a width of {width_mm} mm is not below the gap between two balls on the {raceway} raceway ({} mm = 2 pi R / Z): more than one ball would sit in the defect",
                        short(gap_mm)
                    ),
                ));
            }
            let angle = position_angle_to_si(angle_deg);
            if spec.kind == DefectKind::Outer {
                DefectLocation::Outer { angle }
            } else {
                DefectLocation::Inner { angle }
            }
        }
        DefectKind::Ball => {
            let ball = given.ball.unwrap_or_default();
            if ball >= z {
                return Err(err(
                    field("ball"),
                    format!(
                        "ball {ball} does not exist: the bearing has balls 0 to {}",
                        z - 1
                    ),
                ));
            }
            // The outer and inner contacts sit half a turn apart on the
            // ball; a wider defect would touch both at once.
            let limit_mm = PI * d_mm / 2.0;
            if width_mm >= limit_mm {
                return Err(err(
                    field(width_field),
                    format!(
                        "a width of {width_mm} mm is too wide for a ball defect: it must stay below a quarter of the ball's circumference ({} mm = pi D / 2)",
                        short(limit_mm)
                    ),
                ));
            }
            DefectLocation::Ball {
                ball,
                spin_phase: position_angle_to_si(given.spin_phase_deg.unwrap_or_default()),
            }
        }
        DefectKind::None => unreachable!("kind = none is dropped by the caller"),
    };
    // The canonical entry: a width, never a radius.
    let filled = DefectSpec {
        width_mm: Some(width_mm),
        radius_mm: None,
        ..given
    };
    let defect = Defect {
        location,
        width: MM.to_si(width_mm),
        depth: MM.to_si(depth_mm),
        profile: match profile {
            ProfileName::Rectangular => DefectProfile::Rectangular,
            ProfileName::HalfSine => DefectProfile::HalfSine,
            ProfileName::Pivot => DefectProfile::Pivot,
        },
    };
    Ok((filled, defect, width_field == "radius_mm"))
}
