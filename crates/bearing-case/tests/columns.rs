//! The flattened table columns of a resolved case.

use crate::util::shipped_case;
use bearing_case::{ColumnValue, flatten_user_columns, load_case};

#[test]
fn cwru_columns_have_a_pinned_order_and_values() {
    let resolved = load_case(&shipped_case("cwru-6205-outer.toml")).unwrap();
    let columns = flatten_user_columns(&resolved.user);
    let names: Vec<&str> = columns.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "model",
            "bearing_name",
            "ball_count",
            "ball_diameter_mm",
            "pitch_diameter_mm",
            "inner_groove_ratio",
            "outer_groove_ratio",
            "contact_angle_deg",
            "clearance_um",
            "elastic_modulus_gpa",
            "poisson_ratio",
            "speed_rpm",
            "radial_load_n",
            "axial_load_n",
            "shaft_mass_kg",
            "shaft_stiffness_n_per_m",
            "shaft_damping_ns_per_m",
            "pedestal_mass_kg",
            "pedestal_stiffness_n_per_m",
            "pedestal_damping_ns_per_m",
            "resonator_mass_kg",
            "resonator_stiffness_n_per_m",
            "resonator_damping_ns_per_m",
            "defect0_kind",
            "defect0_width_mm",
            "defect0_depth_mm",
            "defect0_profile",
            "defect0_angle_deg",
            "settle_s",
            "record_s",
            "sample_rate_hz",
            "cage_angle_deg",
            "relative_tolerance",
            "displacement_tolerance_m",
            "velocity_tolerance_m_per_s",
            "max_steps",
        ]
    );
    let get = |name: &str| columns.iter().find(|(n, _)| n == name).unwrap().1.clone();
    assert_eq!(get("model"), ColumnValue::Str("rigid-ring-6dof".into()));
    assert_eq!(get("bearing_name"), ColumnValue::Str("6205".into()));
    assert_eq!(get("ball_count"), ColumnValue::I64(9));
    assert_eq!(get("speed_rpm"), ColumnValue::F64(1797.0));
    assert_eq!(get("clearance_um"), ColumnValue::F64(10.0));
    assert_eq!(get("defect0_kind"), ColumnValue::Str("outer".into()));
    assert_eq!(get("defect0_width_mm"), ColumnValue::F64(0.5));
    assert_eq!(get("defect0_profile"), ColumnValue::Str("pivot".into()));
    assert_eq!(get("defect0_angle_deg"), ColumnValue::F64(-90.0));
    assert_eq!(get("max_steps"), ColumnValue::I64(5_000_000));
}

#[test]
fn ball_defect_columns_and_unique_names() {
    let resolved = load_case(&shipped_case("paper-6307-ball.toml")).unwrap();
    let columns = flatten_user_columns(&resolved.user);
    let names: Vec<&str> = columns.iter().map(|(n, _)| n.as_str()).collect();
    let defect: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| n.starts_with("defect0_"))
        .collect();
    assert_eq!(
        defect,
        [
            "defect0_kind",
            "defect0_width_mm",
            "defect0_depth_mm",
            "defect0_profile",
            "defect0_ball",
            "defect0_spin_phase_deg",
        ]
    );
    let mut unique = names.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), names.len(), "duplicate column names");
}

#[test]
fn noise_columns_come_last_and_only_with_a_noise_table() {
    let path = shipped_case("cwru-6205-outer.toml");
    let clean = load_case(&path).unwrap();
    let names = |columns: &[(String, ColumnValue)]| -> Vec<String> {
        columns.iter().map(|(n, _)| n.clone()).collect()
    };
    let clean_names = names(&flatten_user_columns(&clean.user));
    assert!(
        !clean_names
            .iter()
            .any(|n| n.contains("rms") || n.contains("noise"))
    );

    let text = std::fs::read_to_string(&path).unwrap();
    let floor = bearing_case::parse_case_toml(&format!(
        "{text}\n[noise]\nacceleration_rms_m_per_s2 = 0.5\n"
    ))
    .unwrap();
    let columns = flatten_user_columns(&floor.user);
    let tail: Vec<(String, ColumnValue)> = columns[clean_names.len()..].to_vec();
    assert_eq!(
        tail,
        [
            ("displacement_rms_m".to_string(), ColumnValue::F64(0.0)),
            ("velocity_rms_m_per_s".to_string(), ColumnValue::F64(0.0)),
            (
                "acceleration_rms_m_per_s2".to_string(),
                ColumnValue::F64(0.5)
            ),
            ("noise_seed".to_string(), ColumnValue::I64(0)),
        ]
    );
    let snr = bearing_case::parse_case_toml(&format!("{text}\n[noise]\nsnr_db = -3\nseed = 9\n"))
        .unwrap();
    let columns = flatten_user_columns(&snr.user);
    assert_eq!(
        columns[clean_names.len()..].to_vec(),
        [
            ("snr_db".to_string(), ColumnValue::F64(-3.0)),
            ("noise_seed".to_string(), ColumnValue::I64(9)),
        ]
    );
    // The filled-in file resolves to the same case, noise included.
    let again =
        bearing_case::resolve_case_value(&toml::Value::try_from(&snr.user).unwrap()).unwrap();
    assert_eq!(again.case, snr.case);
    assert!(snr.case.noise.is_some());
    assert!(clean.case.noise.is_none());
}
