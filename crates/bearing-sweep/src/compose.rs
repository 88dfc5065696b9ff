//! How a case is built from the base case and the axes' values, with the
//! companion rules of docs/sweep-spec.md ("How a case is built"): a swept
//! width removes a radius (and the other way round), a swept defect kind
//! removes the placement keys it does not use, a swept bearing name takes
//! the geometry from the catalogue.

use crate::path::FieldPath;
use crate::spec::SweepSpec;

/// The base case with the axes' values set, and the companion rules applied
/// (docs/sweep-spec.md, "How a case is built"). Every case of a plan comes
/// through here, so the paths are compared as steps, never printed.
pub(crate) fn build_case(
    spec: &SweepSpec,
    values: &[toml::Value],
) -> Result<toml::Value, (usize, String)> {
    let mut case = spec.base.clone();
    for (i, (axis, value)) in spec.axes.iter().zip(values).enumerate() {
        axis.path
            .set(&mut case, value.clone())
            .map_err(|m| (i, m))?;
    }
    let swept = |path: &FieldPath| spec.axes.iter().any(|a| &a.path == path);
    for axis in &spec.axes {
        if let Some((i, Some(key))) = axis.path.defect_field() {
            let drop = |case: &mut toml::Value, key: &str| {
                let path = FieldPath::defect(i, key);
                if !swept(&path) {
                    path.remove(case);
                }
            };
            match key {
                // Two spellings of one size: the swept one wins.
                "width_mm" => drop(&mut case, "radius_mm"),
                "radius_mm" => drop(&mut case, "width_mm"),
                // A kind takes only its own placement keys.
                "kind" => {
                    let kind = axis.path.get(&case).and_then(|v| v.as_str());
                    let unused: &[&str] = match kind {
                        Some("ball") => &["angle_deg"],
                        Some("outer") | Some("inner") => &["ball", "spin_phase_deg"],
                        _ => &[],
                    };
                    for key in unused {
                        FieldPath::defect(i, key).remove(&mut case);
                    }
                }
                _ => {}
            }
        }
        if axis.path.is_key_of("bearing", "name") {
            // A swept name takes its geometry from the catalogue.
            for key in [
                "ball_count",
                "ball_diameter_mm",
                "pitch_diameter_mm",
                "contact_angle_deg",
            ] {
                let path = FieldPath::key_of("bearing", key);
                if !swept(&path) {
                    path.remove(&mut case);
                }
            }
        }
    }
    Ok(case)
}
