//! `[bearing]`: catalogue lookup, overrides, and the geometry rules of
//! `BearingGeometry::validate` in mm, um, degrees and GPa: each field's
//! own (declared in `fields`), then those between fields.

use super::checks::{check, err, short};
use crate::error::FieldError;
use crate::fields::{BEARING, check_fields};
use crate::schema::BearingSpec;
use crate::units::{DEG, GPA, MM, UM};
use bearing_dynamics::BearingGeometry;
use bearing_dynamics::catalogue::{self, CatalogueEntry};
use std::f64::consts::PI;

pub(super) fn resolve_bearing(
    spec: &BearingSpec,
) -> Result<(BearingSpec, BearingGeometry), FieldError> {
    let entry: Option<&CatalogueEntry> = match &spec.name {
        Some(name) => Some(catalogue::lookup(name).ok_or_else(|| {
            err(
                "bearing.name",
                format!(
                    "unknown bearing `{name}`; known bearings: {} (or leave out the name and give ball_count, ball_diameter_mm and pitch_diameter_mm)",
                    catalogue::names().join(", ")
                ),
            )
        })?),
        None => None,
    };
    let missing = |field: &str| {
        err(
            format!("bearing.{field}"),
            format!(
                "missing: give ball_count, ball_diameter_mm and pitch_diameter_mm, or a catalogue bearing as bearing.name ({})",
                catalogue::names().join(", ")
            ),
        )
    };
    let base = entry.map(|e| e.geometry());
    let ball_count = match (spec.ball_count, &base) {
        (Some(z), _) => z,
        (None, Some(g)) => g.ball_count,
        (None, None) => return Err(missing("ball_count")),
    };
    let ball_diameter_mm = match (spec.ball_diameter_mm, &base) {
        (Some(d), _) => d,
        (None, Some(g)) => MM.from_si(g.ball_diameter),
        (None, None) => return Err(missing("ball_diameter_mm")),
    };
    let pitch_diameter_mm = match (spec.pitch_diameter_mm, &base) {
        (Some(d), _) => d,
        (None, Some(g)) => MM.from_si(g.pitch_diameter),
        (None, None) => return Err(missing("pitch_diameter_mm")),
    };
    // Properties no data set publishes default to the catalogue's
    // assumptions, which are the docs/model.md section 7 values.
    let filled = BearingSpec {
        name: entry.map(|e| e.name.to_string()),
        ball_count: Some(ball_count),
        ball_diameter_mm: Some(ball_diameter_mm),
        pitch_diameter_mm: Some(pitch_diameter_mm),
        inner_groove_ratio: Some(
            spec.inner_groove_ratio
                .unwrap_or(catalogue::ASSUMED_GROOVE_RATIO),
        ),
        outer_groove_ratio: Some(
            spec.outer_groove_ratio
                .unwrap_or(catalogue::ASSUMED_GROOVE_RATIO),
        ),
        contact_angle_deg: Some(
            spec.contact_angle_deg
                .unwrap_or_else(|| entry.map_or(0.0, |e| DEG.from_si(e.contact_angle))),
        ),
        clearance_um: Some(
            spec.clearance_um
                .unwrap_or(UM.from_si(catalogue::ASSUMED_DIAMETRAL_CLEARANCE)),
        ),
        elastic_modulus_gpa: Some(
            spec.elastic_modulus_gpa
                .unwrap_or(GPA.from_si(catalogue::ASSUMED_ELASTIC_MODULUS)),
        ),
        poisson_ratio: Some(
            spec.poisson_ratio
                .unwrap_or(catalogue::ASSUMED_POISSON_RATIO),
        ),
    };
    check_bearing(&filled)?;
    let geometry = BearingGeometry {
        ball_count,
        ball_diameter: MM.to_si(ball_diameter_mm),
        pitch_diameter: MM.to_si(pitch_diameter_mm),
        inner_groove_ratio: filled.inner_groove_ratio.unwrap_or_default(),
        outer_groove_ratio: filled.outer_groove_ratio.unwrap_or_default(),
        diametral_clearance: UM.to_si(filled.clearance_um.unwrap_or_default()),
        contact_angle: DEG.to_si(filled.contact_angle_deg.unwrap_or_default()),
        elastic_modulus: GPA.to_si(filled.elastic_modulus_gpa.unwrap_or_default()),
        poisson_ratio: filled.poisson_ratio.unwrap_or_default(),
    };
    Ok((filled, geometry))
}

/// `BearingGeometry::validate`'s rules, in mm, um, degrees and GPa.
fn check_bearing(b: &BearingSpec) -> Result<(), FieldError> {
    let z = b.ball_count.unwrap_or_default();
    let d = b.ball_diameter_mm.unwrap_or_default();
    let dm = b.pitch_diameter_mm.unwrap_or_default();
    let fi = b.inner_groove_ratio.unwrap_or_default();
    let fo = b.outer_groove_ratio.unwrap_or_default();
    let pd = b.clearance_um.unwrap_or_default();
    if z < 3 {
        return Err(err(
            "bearing.ball_count",
            format!("a bearing needs at least 3 balls, got {z}"),
        ));
    }
    check_fields("bearing.", BEARING, b)?;
    check(
        "bearing.pitch_diameter_mm",
        dm,
        dm > d,
        &format!("must exceed the ball diameter ({d} mm)"),
        "mm",
    )?;
    // The chord between neighbouring ball centres must hold one ball.
    let chord = dm * (PI / z as f64).sin();
    if chord < d {
        return Err(err(
            "bearing.ball_count",
            format!("{z} balls of {d} mm do not fit on a {dm} mm pitch circle"),
        ));
    }
    // A_r = A0 - P_d/2 must stay positive, or no ball can press on both
    // raceways at once.
    let a0_um = (fi + fo - 1.0) * d * 1e3;
    if pd / 2.0 >= a0_um {
        return Err(err(
            "bearing.clearance_um",
            format!(
                "{pd} um makes contact impossible: half of it must stay below the curvature-centre distance A0 = (f_i + f_o - 1) D = {} um",
                short(a0_um)
            ),
        ));
    }
    if -pd / 2.0 >= a0_um {
        return Err(err(
            "bearing.clearance_um",
            format!(
                "a preload of {} um is too large: half of it must stay below the curvature-centre distance A0 = (f_i + f_o - 1) D = {} um",
                -pd,
                short(a0_um)
            ),
        ));
    }
    Ok(())
}
