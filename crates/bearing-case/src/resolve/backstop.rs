//! The core's `Case::validate` as a backstop: its SI field paths mapped to
//! the user's keys.

use super::checks::err;
use super::defects::DefectOrigin;
use crate::error::CaseFileError;
use bearing_dynamics::CaseError;

/// The user's name of a core field, and whether the core's numbers are in
/// the user's units (false: the message's numbers are SI, and say so).
fn user_field(core: &str, origins: &[DefectOrigin]) -> (String, bool) {
    let defect = core
        .strip_prefix("defects[")
        .and_then(|rest| rest.split_once("]."))
        .and_then(|(index, name)| Some((origins.get(index.parse::<usize>().ok()?)?, name)));
    if let Some((origin, name)) = defect {
        let (user, same) = match name {
            "width" if origin.from_radius => ("radius_mm", false),
            "width" => ("width_mm", false),
            "depth" => ("depth_mm", false),
            "angle" => ("angle_deg", false),
            "spin_phase" => ("spin_phase_deg", false),
            other => (other, true),
        };
        return (format!("defects[{}].{user}", origin.index), same);
    }
    let (user, same) = match core {
        "geometry.ball_count" => ("bearing.ball_count", true),
        "geometry.ball_diameter" => ("bearing.ball_diameter_mm", false),
        "geometry.pitch_diameter" => ("bearing.pitch_diameter_mm", false),
        "geometry.inner_groove_ratio" => ("bearing.inner_groove_ratio", true),
        "geometry.outer_groove_ratio" => ("bearing.outer_groove_ratio", true),
        "geometry.diametral_clearance" => ("bearing.clearance_um", false),
        "geometry.contact_angle" => ("bearing.contact_angle_deg", false),
        "geometry.elastic_modulus" => ("bearing.elastic_modulus_gpa", false),
        "geometry.poisson_ratio" => ("bearing.poisson_ratio", true),
        "operating.shaft_speed" => ("operating.speed_rpm", false),
        "operating.radial_load" => ("operating.radial_load_n", true),
        "operating.axial_load" => ("operating.axial_load_n", true),
        "support.shaft_mass" => ("support.shaft_mass_kg", true),
        "support.shaft_stiffness" => ("support.shaft_stiffness_n_per_m", true),
        "support.shaft_damping" => ("support.shaft_damping_ns_per_m", true),
        "support.pedestal_mass" => ("support.pedestal_mass_kg", true),
        "support.pedestal_stiffness" => ("support.pedestal_stiffness_n_per_m", true),
        "support.pedestal_damping" => ("support.pedestal_damping_ns_per_m", true),
        "support.resonator_mass" => ("support.resonator_mass_kg", true),
        "support.resonator_stiffness" => ("support.resonator_stiffness_n_per_m", true),
        "support.resonator_damping" => ("support.resonator_damping_ns_per_m", true),
        "recording.settle_time" => ("simulation.settle_s", true),
        "recording.record_time" => ("simulation.record_s", true),
        "recording.sample_rate" => ("simulation.sample_rate_hz", true),
        "cage_angle" => ("simulation.cage_angle_deg", false),
        "solver.relative_tolerance" => ("solver.relative_tolerance", true),
        "solver.displacement_tolerance" => ("solver.displacement_tolerance_m", true),
        "solver.velocity_tolerance" => ("solver.velocity_tolerance_m_per_s", true),
        "solver.max_step" => ("solver.max_step_s", true),
        "solver.max_steps" => ("solver.max_steps", true),
        "envelope.band_low" => ("envelope.band_low_hz", true),
        "envelope.band_high" => ("envelope.band_high_hz", true),
        "noise.snr_db" => ("noise.snr_db", true),
        "noise.displacement" => ("noise.displacement_rms_m", true),
        "noise.velocity" => ("noise.velocity_rms_m_per_s", true),
        "noise.acceleration" => ("noise.acceleration_rms_m_per_s2", true),
        // A field this crate does not know yet: name the core's path
        // rather than guess.
        other => return (other.to_string(), false),
    };
    (user.to_string(), same)
}

pub(super) fn map_core_error(e: CaseError, origins: &[DefectOrigin]) -> CaseFileError {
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
