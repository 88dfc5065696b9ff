//! How a case is built from the base case and the axes' values, with the
//! companion rules of docs/sweep-spec.md ("How a case is built"): a swept
//! width removes a radius (and the other way round), a swept defect kind
//! removes the placement keys it does not use, a swept bearing name takes
//! the geometry from the catalogue.

use crate::path::FieldPath;
use crate::spec::SweepSpec;

/// The base case with the axes' values set, and the companion rules applied
/// (docs/sweep-spec.md, "How a case is built").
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
    let swept = |path: &str| spec.axes.iter().any(|a| a.path.to_string() == path);
    for axis in &spec.axes {
        if let Some((i, Some(key))) = axis.path.defect_field() {
            let drop = |case: &mut toml::Value, key: &str| {
                let path = format!("defects[{i}].{key}");
                if !swept(&path) {
                    FieldPath::parse(&path).expect("a valid path").remove(case);
                }
            };
            match key {
                // Two spellings of one size: the swept one wins.
                "width_mm" => drop(&mut case, "radius_mm"),
                "radius_mm" => drop(&mut case, "width_mm"),
                // A kind takes only its own placement keys.
                "kind" => {
                    let kind = FieldPath::parse(&format!("defects[{i}].kind"))
                        .ok()
                        .and_then(|p| p.get(&case).and_then(|v| v.as_str()).map(str::to_string));
                    let unused: &[&str] = match kind.as_deref() {
                        Some("ball") => &["angle_deg"],
                        Some("outer") | Some("inner") => &["ball", "spin_phase_deg"],
                        _ => &[],
                    };
                    for key in unused {
                        let path = format!("defects[{i}].{key}");
                        FieldPath::parse(&path)
                            .expect("a valid path")
                            .remove(&mut case);
                    }
                }
                _ => {}
            }
        }
        if axis.path.to_string() == "bearing.name" {
            // A swept name takes its geometry from the catalogue.
            for key in [
                "ball_count",
                "ball_diameter_mm",
                "pitch_diameter_mm",
                "contact_angle_deg",
            ] {
                let path = format!("bearing.{key}");
                if !swept(&path) {
                    FieldPath::parse(&path)
                        .expect("a valid path")
                        .remove(&mut case);
                }
            }
        }
    }
    Ok(case)
}
