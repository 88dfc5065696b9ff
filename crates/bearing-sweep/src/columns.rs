//! The parameter columns of a plan: the union of its cases' columns, in the
//! documented order of `bearing_case::flatten_user_columns`.

use bearing_case::{CaseFile, ColumnValue, flatten_user_columns};
use std::collections::{HashMap, HashSet};
use std::hash::{DefaultHasher, Hash, Hasher};

/// The type of a parameter column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    Float,
    Int,
    Text,
}

/// A parameter column of the table: a case-file field in user units.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamColumn {
    pub name: String,
    pub kind: ParamKind,
}

/// The union of the cases' columns, in the documented order of
/// `flatten_user_columns` (a template case with every field set gives it);
/// a column the template lacks goes last, in the order first met.
#[derive(Default)]
pub(crate) struct ColumnUnion {
    order: Vec<ParamColumn>,
    position: HashMap<String, usize>,
    signatures: HashSet<u64>,
}

fn kind_of(value: &ColumnValue) -> ParamKind {
    match value {
        ColumnValue::F64(_) => ParamKind::Float,
        ColumnValue::I64(_) => ParamKind::Int,
        ColumnValue::Str(_) => ParamKind::Text,
    }
}

impl ColumnUnion {
    pub(crate) fn add(&mut self, params: &[(String, ColumnValue)]) {
        let mut hasher = DefaultHasher::new();
        for (name, value) in params {
            name.hash(&mut hasher);
            (kind_of(value) as u8).hash(&mut hasher);
        }
        if !self.signatures.insert(hasher.finish()) {
            return;
        }
        for (name, value) in params {
            let kind = kind_of(value);
            match self.position.get(name) {
                Some(&at) => {
                    let column = &mut self.order[at];
                    column.kind = match (column.kind, kind) {
                        (a, b) if a == b => a,
                        (ParamKind::Text, _) | (_, ParamKind::Text) => ParamKind::Text,
                        _ => ParamKind::Float,
                    };
                }
                None => {
                    self.position.insert(name.clone(), self.order.len());
                    self.order.push(ParamColumn {
                        name: name.clone(),
                        kind,
                    });
                }
            }
        }
    }

    pub(crate) fn finish(self) -> Vec<ParamColumn> {
        let defects = self
            .order
            .iter()
            .filter_map(|c| {
                let rest = c.name.strip_prefix("defect")?;
                let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
                digits.parse::<usize>().ok()
            })
            .max()
            .map_or(0, |i| i + 1);
        let template: HashMap<String, usize> = template_columns(defects)
            .into_iter()
            .enumerate()
            .map(|(i, name)| (name, i))
            .collect();
        let mut order = self.order;
        order.sort_by_key(|c| template.get(&c.name).copied().unwrap_or(usize::MAX));
        order
    }
}

/// Every column of a case with `defects` defects, in the documented order:
/// the columns of a template case file with every field set.
pub(crate) fn template_columns(defects: usize) -> Vec<String> {
    let defect = "[[defects]]\nkind = \"outer\"\nwidth_mm = 1.0\nradius_mm = 1.0\ndepth_mm = 1.0\nprofile = \"pivot\"\nangle_deg = 1.0\nball = 0\nspin_phase_deg = 1.0\n";
    let text = format!("{TEMPLATE}{}{TEMPLATE_TAIL}", defect.repeat(defects));
    toml::from_str::<CaseFile>(&text)
        .map(|file| {
            flatten_user_columns(&file)
                .into_iter()
                .map(|(name, _)| name)
                .collect()
        })
        .unwrap_or_default()
}

const TEMPLATE: &str = "model = \"m\"
[bearing]
name = \"n\"
ball_count = 1
ball_diameter_mm = 1.0
pitch_diameter_mm = 1.0
inner_groove_ratio = 1.0
outer_groove_ratio = 1.0
contact_angle_deg = 1.0
clearance_um = 1.0
elastic_modulus_gpa = 1.0
poisson_ratio = 1.0
[operating]
speed_rpm = 1.0
radial_load_n = 1.0
axial_load_n = 1.0
[support]
shaft_mass_kg = 1.0
shaft_stiffness_n_per_m = 1.0
shaft_damping_ns_per_m = 1.0
pedestal_mass_kg = 1.0
pedestal_stiffness_n_per_m = 1.0
pedestal_damping_ns_per_m = 1.0
resonator_mass_kg = 1.0
resonator_stiffness_n_per_m = 1.0
resonator_damping_ns_per_m = 1.0
";

const TEMPLATE_TAIL: &str = "[simulation]
settle_s = 1.0
record_s = 1.0
sample_rate_hz = 1.0
cage_angle_deg = 1.0
[solver]
relative_tolerance = 1.0
displacement_tolerance_m = 1.0
velocity_tolerance_m_per_s = 1.0
max_step_s = 1.0
max_steps = 1
[envelope]
band_low_hz = 1.0
band_high_hz = 1.0
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_template_knows_every_column_of_a_real_case() {
        let template = template_columns(1);
        assert!(template.len() > 40, "{template:?}");
        let resolved = bearing_case::parse_case_toml(
            "bearing.name = \"6205\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n[[defects]]\nkind = \"ball\"\nwidth_mm = 0.5\ndepth_mm = 0.1\n[solver]\nmax_step_s = 1e-5\n[envelope]\nband_low_hz = 100\n",
        )
        .unwrap();
        for (name, _) in flatten_user_columns(&resolved.user) {
            assert!(template.contains(&name), "{name}");
        }
        assert_eq!(template_columns(2).len(), template.len() + 8);
    }
}
