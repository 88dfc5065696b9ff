//! Specs and helpers shared by the tests.

use arrow_array::RecordBatch;
use bearing_sweep::store::{read_batch, without_column};
use bearing_sweep::{Plan, SpecSource};
use bearing_table::{TableFile, read_table};
use std::path::Path;

/// The CWRU 6205 benchmark case with every field written out, solver and
/// recording included, so that no default of the case crate moves the
/// pinned ids; short records keep a case at a few milliseconds.
pub const BASE: &str = r#"
[base]
model = "rigid-ring-6dof"

[base.bearing]
name = "6205"
ball_count = 9
ball_diameter_mm = 7.94
pitch_diameter_mm = 39.04
inner_groove_ratio = 0.52
outer_groove_ratio = 0.52
contact_angle_deg = 0.0
clearance_um = 10.0
elastic_modulus_gpa = 200.0
poisson_ratio = 0.3

[base.operating]
speed_rpm = 1797.0
radial_load_n = 500.0
axial_load_n = 0.0

[base.support]
shaft_mass_kg = 1.0
shaft_stiffness_n_per_m = 0.0
shaft_damping_ns_per_m = 1400.0
pedestal_mass_kg = 6.0
pedestal_stiffness_n_per_m = 1.5e7
pedestal_damping_ns_per_m = 2200.0
resonator_mass_kg = 1.0
resonator_stiffness_n_per_m = 8.9e8
resonator_damping_ns_per_m = 9400.0

[[base.defects]]
kind = "outer"
width_mm = 0.5
depth_mm = 0.1
profile = "pivot"
angle_deg = -90.0

[base.simulation]
settle_s = 0.01
record_s = 0.05
sample_rate_hz = 50000.0
cage_angle_deg = 0.0

[base.solver]
relative_tolerance = 1e-6
displacement_tolerance_m = 1e-12
velocity_tolerance_m_per_s = 1e-9
max_steps = 5000000
"#;

/// A spec: top-level keys, the base case, then tables (axes, design...).
pub fn spec_text(top: &str, rest: &str) -> String {
    format!("{top}\n{BASE}\n{rest}")
}

pub fn spec(top: &str, rest: &str) -> SpecSource {
    SpecSource::toml(spec_text(top, rest))
}

pub fn plan(top: &str, rest: &str) -> Plan {
    Plan::build(&spec(top, rest)).unwrap_or_else(|e| panic!("{e}"))
}

/// 1-based line of the first line of `text` containing `needle`.
pub fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("`{needle}` is not in the text"))
        + 1
}

pub fn table(path: &Path) -> TableFile {
    read_table(path).unwrap_or_else(|e| panic!("{e}"))
}

/// A table's rows as one batch without `wall_s`, the only column that may
/// differ between runs.
pub fn comparable(path: &Path) -> RecordBatch {
    without_column(&read_batch(path).unwrap(), "wall_s")
}
