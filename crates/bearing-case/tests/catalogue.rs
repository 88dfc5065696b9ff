//! Bearings by catalogue name.

use bearing_case::parse_case_toml;

const INCH: f64 = 0.0254;

fn case_with_bearing(bearing: &str) -> String {
    format!("[bearing]\n{bearing}\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn a_catalogue_name_gives_the_catalogue_geometry() {
    let resolved = parse_case_toml(&case_with_bearing("name = \"6205\"")).unwrap();
    let g = &resolved.case.geometry;
    assert_eq!(g.ball_count, 9);
    assert!(close(g.ball_diameter, 0.3126 * INCH), "{}", g.ball_diameter);
    assert!(
        close(g.pitch_diameter, 1.537 * INCH),
        "{}",
        g.pitch_diameter
    );
    assert_eq!(g.inner_groove_ratio, 0.52);
    assert!(close(g.diametral_clearance, 10e-6));
    assert_eq!(g.elastic_modulus, 2.0e11);
    assert_eq!(resolved.labels.bearing, "6205");
    // The resolved file spells the catalogue values out in user units.
    let b = &resolved.user.bearing;
    assert_eq!(b.name.as_deref(), Some("6205"));
    assert!(close(b.ball_diameter_mm.unwrap(), 0.3126 * 25.4));
    assert!(close(b.clearance_um.unwrap(), 10.0));
    assert_eq!(resolved.labels.defect_kind, "none");
}

#[test]
fn a_name_is_looked_up_like_the_catalogue_does() {
    let resolved = parse_case_toml(&case_with_bearing("name = \"CWRU-6205\"")).unwrap();
    assert_eq!(resolved.user.bearing.name.as_deref(), Some("6205"));
}

#[test]
fn one_field_overrides_the_catalogue() {
    let resolved =
        parse_case_toml(&case_with_bearing("name = \"6205\"\nclearance_um = 20")).unwrap();
    let g = &resolved.case.geometry;
    assert!(close(g.diametral_clearance, 20e-6));
    assert_eq!(g.ball_count, 9);
    assert!(close(g.ball_diameter, 0.3126 * INCH));
    let resolved = parse_case_toml(&case_with_bearing("name = \"6205\"\nball_count = 8")).unwrap();
    assert_eq!(resolved.case.geometry.ball_count, 8);
    assert!(close(resolved.case.geometry.pitch_diameter, 1.537 * INCH));
}
