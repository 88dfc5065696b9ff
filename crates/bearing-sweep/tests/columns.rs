//! The parameter columns of a table against the case-field declaration:
//! each is a declared column, with the declared type and unit metadata.

use crate::support::plan;
use arrow_schema::DataType;
use bearing_case::fields::{self, Kind};
use bearing_sweep::TableLayout;

/// Every kind of defect, a second defect, noise floors and the automatic
/// options set: every field a case can have.
const EVERY_FIELD: &str = r#"
[[axes]]
path = "defects[0].kind"
values = ["outer", "ball", "none"]

[[axes]]
path = "defects[1]"
values = [{ kind = "inner", radius_mm = 0.2, depth_mm = 0.1 }]

[[axes]]
path = "noise"
values = [{ acceleration_rms_m_per_s2 = 0.5, seed = 3 }, { snr_db = 20.0 }]

[[axes]]
path = "solver.max_step_s"
values = [1e-5]

[[axes]]
path = "envelope"
values = [{ band_low_hz = 2000.0, band_high_hz = 8000.0 }]
"#;

#[test]
fn parameter_columns_have_the_declared_type_and_unit() {
    let plan = plan("", EVERY_FIELD);
    let schema = TableLayout::new(&plan).schema();
    let mut checked = 0;
    for p in plan.columns() {
        let declared = fields::column(&p.name)
            .unwrap_or_else(|| panic!("`{}` is not a declared column", p.name));
        let field = schema.field_with_name(&p.name).unwrap();
        let data_type = match declared.kind {
            Kind::Float => DataType::Float64,
            Kind::Int => DataType::Int64,
            Kind::Text => DataType::Utf8,
        };
        assert_eq!(field.data_type(), &data_type, "{}", p.name);
        let unit = field.metadata().get("unit").map(String::as_str);
        let expected = declared.unit.is_some().then_some(declared.unit.symbol);
        assert_eq!(unit, expected, "unit metadata of {}", p.name);
        checked += 1;
    }
    // Every column a case of the plan fills is in the table.
    for case in plan.cases() {
        for (name, _) in &plan.prepare(case).params {
            assert!(schema.field_with_name(name).is_ok(), "{name}");
        }
    }
    for name in [
        "acceleration_rms_m_per_s2",
        "snr_db",
        "noise_seed",
        "defect0_spin_phase_deg",
        "defect1_angle_deg",
        "max_step_s",
        "band_high_hz",
    ] {
        assert!(plan.columns().iter().any(|c| c.name == name), "{name}");
    }
    assert!(checked > 50, "only {checked} columns");
}

/// A plan takes the columns of a case only when their signature is new
/// when its chunk of combinations begins: a column that first appears
/// after the first chunk (4,096 combinations) is still in the table.
#[test]
fn a_column_first_met_late_in_a_large_plan_is_in_the_table() {
    let plan = plan(
        "",
        r#"
[[axes]]
path = "noise"
values = [{ snr_db = 10.0 }, { snr_db = 20.0 }, { snr_db = 30.0 }, { acceleration_rms_m_per_s2 = 0.5 }]

[[axes]]
path = "operating.speed_rpm"
linspace = { start = 600, stop = 3000, num = 1500 }
"#,
    );
    assert_eq!(plan.len(), 6000);
    let first = plan
        .cases()
        .iter()
        .position(|case| {
            plan.prepare(case)
                .params
                .iter()
                .any(|(name, _)| name == "acceleration_rms_m_per_s2")
        })
        .unwrap();
    assert_eq!(first, 4500);
    let names: Vec<&str> = plan.columns().iter().map(|c| c.name.as_str()).collect();
    assert!(names.contains(&"acceleration_rms_m_per_s2"), "{names:?}");
    assert!(names.contains(&"snr_db"), "{names:?}");
}
