//! The core's `Case::validate` as a backstop: its SI field paths mapped to
//! the user's keys.

use super::checks::err;
use super::defects::DefectOrigin;
use crate::error::FieldError;
use crate::fields::{defect_key_of_core, user_path_of_core};
use bearing_dynamics::CaseError;

/// The user's name of a core field, and whether the core's numbers are in
/// the user's units (false: the message's numbers are SI, and say so); both
/// from the fields' declarations.
fn user_field(core: &str, origins: &[DefectOrigin]) -> (String, bool) {
    let defect = core
        .strip_prefix("defects[")
        .and_then(|rest| rest.split_once("]."))
        .and_then(|(index, name)| Some((origins.get(index.parse::<usize>().ok()?)?, name)));
    if let Some((origin, name)) = defect {
        let (user, same) = defect_key_of_core(name, origin.from_radius).unwrap_or((name, true));
        return (format!("defects[{}].{user}", origin.index), same);
    }
    // A field the declarations do not know: name the core's path rather
    // than guess.
    // A list's item (`velocity_bands[1]`) is its list's field.
    let list = core.split_once('[').map_or(core, |(list, _)| list);
    user_path_of_core(core)
        .or_else(|| user_path_of_core(list).map(|(path, _)| (path, true)))
        .unwrap_or_else(|| (core.to_string(), false))
}

pub(super) fn map_core_error(e: CaseError, origins: &[DefectOrigin]) -> FieldError {
    let (field, same_units) = user_field(&e.field, origins);
    let message = if same_units {
        e.message
    } else {
        format!(
            "{} (checked by the model as `{}`, in SI units: m, rad, Pa, rad/s)",
            e.message, e.field
        )
    };
    err(field, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_core_field_of_a_case_error_maps_to_a_user_field() {
        for core in [
            "geometry.ball_diameter",
            "geometry.diametral_clearance",
            "operating.radial_load",
            "recording.record_time",
            "envelope.band_high",
            "solver.max_step",
        ] {
            let (user, _) = user_field(core, &[]);
            assert_ne!(user, core, "{core} is not mapped");
        }
        let origins = [DefectOrigin {
            index: 2,
            from_radius: true,
        }];
        assert_eq!(
            user_field("defects[0].width", &origins),
            ("defects[2].radius_mm".to_string(), false)
        );
    }
}
