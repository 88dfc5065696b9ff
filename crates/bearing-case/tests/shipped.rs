//! The two docs/model.md section 7 cases shipped in `sweeps/cases`.

use crate::util::{assert_close, shipped_case};
use bearing_case::{load_case, parse_case_toml, resolve_case_value};
use bearing_dynamics::Case;

#[test]
fn cwru_6205_outer_file_is_the_core_benchmark() {
    let resolved = load_case(&shipped_case("cwru-6205-outer.toml")).unwrap();
    assert_close(&resolved.case, &Case::cwru_6205_outer(), 1e-12);
    assert_eq!(resolved.labels.defect_kind, "outer");
    assert_eq!(resolved.labels.size_mm, 0.5);
    assert_eq!(resolved.labels.speed_rpm, 1797.0);
    assert_eq!(resolved.labels.radial_load_n, 500.0);
    assert_eq!(resolved.labels.axial_load_n, 0.0);
    assert_eq!(resolved.labels.bearing, "6205");
}

#[test]
fn paper_6307_ball_file_is_the_core_benchmark() {
    let resolved = load_case(&shipped_case("paper-6307-ball.toml")).unwrap();
    assert_close(&resolved.case, &Case::paper_6307_ball(), 1e-12);
    assert_eq!(resolved.labels.defect_kind, "ball");
    assert!((resolved.labels.size_mm - 0.8).abs() < 1e-15);
    assert_eq!(resolved.labels.bearing, "6307");
    // The round pit is given as a radius; the resolved file says width.
    let defect = &resolved.user.defects[0];
    assert_eq!(defect.radius_mm, None);
    assert!((defect.width_mm.unwrap() - 0.8).abs() < 1e-15);
}

#[test]
fn a_resolved_user_file_resolves_to_the_same_case() {
    for name in ["cwru-6205-outer.toml", "paper-6307-ball.toml"] {
        let first = load_case(&shipped_case(name)).unwrap();
        let text = toml::to_string(&first.user).unwrap();
        let again = parse_case_toml(&text).unwrap();
        assert_eq!(again.case, first.case, "{name} via TOML text");
        assert_eq!(again.user, first.user, "{name} via TOML text");
        let value = toml::Value::try_from(&first.user).unwrap();
        let again = resolve_case_value(&value).unwrap();
        assert_eq!(again.case, first.case, "{name} via toml::Value");
    }
}

#[test]
fn defaults_are_the_model_section_7_rig() {
    let resolved = parse_case_toml(
        r#"
        [bearing]
        ball_count = 9
        ball_diameter_mm = 7.94
        pitch_diameter_mm = 39.04
        [operating]
        speed_rpm = 1797
        radial_load_n = 500
        [[defects]]
        kind = "outer"
        width_mm = 0.5
        depth_mm = 0.1
        "#,
    )
    .unwrap();
    assert_close(&resolved.case, &Case::cwru_6205_outer(), 1e-12);
    assert_eq!(resolved.labels.bearing, "custom");
}

#[test]
fn a_none_defect_is_a_healthy_bearing_whatever_else_it_says() {
    let text = std::fs::read_to_string(shipped_case("cwru-6205-outer.toml"))
        .unwrap()
        .replace("kind = \"outer\"", "kind = \"none\"");
    let resolved = parse_case_toml(&text).unwrap();
    assert!(resolved.case.defects.is_empty());
    assert_eq!(resolved.labels.defect_kind, "none");
    assert_eq!(resolved.labels.size_mm, 0.0);
    assert_eq!(resolved.user.defects.len(), 1);
    assert_eq!(resolved.user.defects[0].width_mm, None);
}

#[test]
fn several_defects_are_labelled_multiple() {
    let text = std::fs::read_to_string(shipped_case("cwru-6205-outer.toml")).unwrap()
        + "\n[[defects]]\nkind = \"inner\"\nradius_mm = 0.2\ndepth_mm = 0.05\nprofile = \"half_sine\"\nangle_deg = 30\n";
    let resolved = parse_case_toml(&text).unwrap();
    assert_eq!(resolved.case.defects.len(), 2);
    assert_eq!(resolved.labels.defect_kind, "multiple");
    assert_eq!(resolved.labels.size_mm, 0.5);
    let inner = resolved.case.defects[1];
    assert_eq!(
        inner.location,
        bearing_dynamics::DefectLocation::Inner {
            angle: 30f64.to_radians()
        }
    );
    assert_eq!(inner.profile, bearing_dynamics::DefectProfile::HalfSine);
    assert!((inner.width - 0.4e-3).abs() < 1e-18);
}
