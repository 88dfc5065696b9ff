//! A resolved case file as flat, named table columns.
//!
//! The naming rule: a column is the field's key without its section
//! (`[operating] speed_rpm` is `speed_rpm`; keys are unique across
//! sections), except `bearing.name`, which is `bearing_name`, and defect
//! fields, which are `defect{i}_{key}` with `i` the `[[defects]]` index
//! (`defect0_width_mm`), and `noise.seed`, which is `noise_seed`. Columns
//! come in the order of `docs/case-format.md`: `model`, bearing, operating,
//! support, defects, simulation, solver, envelope, noise. A field that is absent from the resolved file is left out: the
//! "choose automatically" options (`max_step_s`, the envelope band) when not
//! set, and the fields a defect kind does not use (`angle_deg` on a ball
//! defect, everything but `kind` on a `none` one). A table of many cases
//! takes the union of their columns.

use crate::resolve::CUSTOM_BEARING;
use crate::schema::CaseFile;
use serde::Serialize;

/// One cell of a case's row.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ColumnValue {
    F64(f64),
    I64(i64),
    Str(String),
}

struct Columns(Vec<(String, ColumnValue)>);

impl Columns {
    fn f64(&mut self, name: impl Into<String>, value: Option<f64>) {
        if let Some(v) = value {
            self.0.push((name.into(), ColumnValue::F64(v)));
        }
    }

    fn int(&mut self, name: impl Into<String>, value: Option<u64>) {
        if let Some(v) = value {
            // Ball counts, indices and step limits are far below i64::MAX.
            let v = i64::try_from(v).unwrap_or(i64::MAX);
            self.0.push((name.into(), ColumnValue::I64(v)));
        }
    }

    fn str(&mut self, name: impl Into<String>, value: impl Into<String>) {
        self.0.push((name.into(), ColumnValue::Str(value.into())));
    }
}

/// The columns of one case, in a stable order; see the module docs for
/// the naming rule. Meant for a file from [`crate::ResolvedCase::user`],
/// where every field is filled in; on a partial file the missing fields are
/// simply absent.
pub fn flatten_user_columns(user: &CaseFile) -> Vec<(String, ColumnValue)> {
    let mut c = Columns(Vec::with_capacity(48));
    c.str("model", user.model.clone().unwrap_or_default());

    let b = &user.bearing;
    c.str(
        "bearing_name",
        b.name.clone().unwrap_or_else(|| CUSTOM_BEARING.to_string()),
    );
    c.int("ball_count", b.ball_count.map(|z| z as u64));
    c.f64("ball_diameter_mm", b.ball_diameter_mm);
    c.f64("pitch_diameter_mm", b.pitch_diameter_mm);
    c.f64("inner_groove_ratio", b.inner_groove_ratio);
    c.f64("outer_groove_ratio", b.outer_groove_ratio);
    c.f64("contact_angle_deg", b.contact_angle_deg);
    c.f64("clearance_um", b.clearance_um);
    c.f64("elastic_modulus_gpa", b.elastic_modulus_gpa);
    c.f64("poisson_ratio", b.poisson_ratio);

    let o = &user.operating;
    c.f64("speed_rpm", o.speed_rpm);
    c.f64("radial_load_n", o.radial_load_n);
    c.f64("axial_load_n", o.axial_load_n);

    let s = &user.support;
    c.f64("shaft_mass_kg", s.shaft_mass_kg);
    c.f64("shaft_stiffness_n_per_m", s.shaft_stiffness_n_per_m);
    c.f64("shaft_damping_ns_per_m", s.shaft_damping_ns_per_m);
    c.f64("pedestal_mass_kg", s.pedestal_mass_kg);
    c.f64("pedestal_stiffness_n_per_m", s.pedestal_stiffness_n_per_m);
    c.f64("pedestal_damping_ns_per_m", s.pedestal_damping_ns_per_m);
    c.f64("resonator_mass_kg", s.resonator_mass_kg);
    c.f64("resonator_stiffness_n_per_m", s.resonator_stiffness_n_per_m);
    c.f64("resonator_damping_ns_per_m", s.resonator_damping_ns_per_m);

    for (i, d) in user.defects.iter().enumerate() {
        let p = format!("defect{i}_");
        c.str(format!("{p}kind"), d.kind.name());
        c.f64(format!("{p}width_mm"), d.width_mm);
        c.f64(format!("{p}radius_mm"), d.radius_mm);
        c.f64(format!("{p}depth_mm"), d.depth_mm);
        if let Some(profile) = d.profile {
            c.str(format!("{p}profile"), profile.name());
        }
        c.f64(format!("{p}angle_deg"), d.angle_deg);
        c.int(format!("{p}ball"), d.ball.map(|j| j as u64));
        c.f64(format!("{p}spin_phase_deg"), d.spin_phase_deg);
    }

    let m = &user.simulation;
    c.f64("settle_s", m.settle_s);
    c.f64("record_s", m.record_s);
    c.f64("sample_rate_hz", m.sample_rate_hz);
    c.f64("cage_angle_deg", m.cage_angle_deg);

    let v = &user.solver;
    c.f64("relative_tolerance", v.relative_tolerance);
    c.f64("displacement_tolerance_m", v.displacement_tolerance_m);
    c.f64("velocity_tolerance_m_per_s", v.velocity_tolerance_m_per_s);
    c.f64("max_step_s", v.max_step_s);
    c.int("max_steps", v.max_steps);

    let e = &user.envelope;
    c.f64("band_low_hz", e.band_low_hz);
    c.f64("band_high_hz", e.band_high_hz);

    let n = &user.noise;
    c.f64("snr_db", n.snr_db);
    c.f64("displacement_rms_m", n.displacement_rms_m);
    c.f64("velocity_rms_m_per_s", n.velocity_rms_m_per_s);
    c.f64("acceleration_rms_m_per_s2", n.acceleration_rms_m_per_s2);
    c.int("noise_seed", n.seed);
    c.0
}
