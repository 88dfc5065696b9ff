//! JSON case files: the TOML schema, as JSON.

use crate::util::{assert_close, shipped_case};
use bearing_case::{load_case, parse_case_json};

const CWRU_JSON: &str = r#"{
  "model": "rigid-ring-6dof",
  "bearing": {
    "name": "6205",
    "ball_count": 9,
    "ball_diameter_mm": 7.94,
    "pitch_diameter_mm": 39.04,
    "inner_groove_ratio": 0.52,
    "outer_groove_ratio": 0.52,
    "contact_angle_deg": 0,
    "clearance_um": 10,
    "elastic_modulus_gpa": 200,
    "poisson_ratio": 0.3
  },
  "operating": { "speed_rpm": 1797, "radial_load_n": 500, "axial_load_n": 0 },
  "support": {
    "shaft_mass_kg": 1, "shaft_stiffness_n_per_m": 0, "shaft_damping_ns_per_m": 1400,
    "pedestal_mass_kg": 6, "pedestal_stiffness_n_per_m": 1.5e7, "pedestal_damping_ns_per_m": 2200,
    "resonator_mass_kg": 1, "resonator_stiffness_n_per_m": 8.9e8, "resonator_damping_ns_per_m": 9400
  },
  "defects": [
    { "kind": "outer", "width_mm": 0.5, "depth_mm": 0.1, "profile": "pivot", "angle_deg": -90 }
  ],
  "simulation": { "settle_s": 0.05, "record_s": 0.5, "sample_rate_hz": 50000, "cage_angle_deg": 0 },
  "envelope": { "band_low_hz": null }
}"#;

#[test]
fn json_parses_the_same_as_toml() {
    let from_json = parse_case_json(CWRU_JSON).unwrap();
    let from_toml = load_case(&shipped_case("cwru-6205-outer.toml")).unwrap();
    assert_close(&from_json.case, &from_toml.case, 1e-12);
    assert_eq!(from_json.user, from_toml.user);
    assert_eq!(from_json.labels, from_toml.labels);
}

#[test]
fn load_case_reads_json_by_extension() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cwru.json");
    std::fs::write(&path, CWRU_JSON).unwrap();
    let resolved = load_case(&path).unwrap();
    assert_close(
        &resolved.case,
        &bearing_dynamics::Case::cwru_6205_outer(),
        1e-12,
    );
}

#[test]
fn json_errors_name_the_field_and_find_a_unique_key_line() {
    let bad = CWRU_JSON.replace("\"radial_load_n\": 500", "\"radial_load_n\": -500");
    let e = parse_case_json(&bad).unwrap_err();
    assert_eq!(e.field, "operating.radial_load_n");
    assert_eq!(e.line, Some(15));
    assert!(e.message.contains("-500 N"), "{e}");

    let bad = CWRU_JSON.replace("\"ball_count\": 9", "\"ball_count\": \"nine\"");
    let e = parse_case_json(&bad).unwrap_err();
    assert_eq!(e.field, "bearing.ball_count");
    assert_eq!(e.line, Some(5));

    let e = parse_case_json("{\"operating\": {\n\"speed_rpm\": 1797,\n}}").unwrap_err();
    assert_eq!(e.line, Some(3));
    assert!(e.message.starts_with("not valid JSON"), "{e}");
}
