//! The parameter columns of a plan: the union of its cases' columns, in the
//! declared order of `bearing_case::fields`, each with its field's unit.

use bearing_case::ColumnValue;
use bearing_case::fields;
use bearing_case::units::{self, Unit};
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
#[derive(Debug, Clone, PartialEq)]
pub struct ParamColumn {
    pub name: String,
    pub kind: ParamKind,
    /// The field's unit, for the column's `unit` metadata.
    pub unit: Unit,
}

/// The union of the cases' columns, in the declared order; a column the
/// declaration lacks goes last, in the order first met.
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
                        unit: units::NONE,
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
        let declared: HashMap<String, (usize, Unit)> = fields::columns(defects)
            .into_iter()
            .enumerate()
            .map(|(i, c)| (c.name, (i, c.unit)))
            .collect();
        let mut order = self.order;
        for column in &mut order {
            if let Some(&(_, unit)) = declared.get(&column.name) {
                column.unit = unit;
            }
        }
        order.sort_by_key(|c| declared.get(&c.name).map_or(usize::MAX, |&(i, _)| i));
        order
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_come_in_declared_order_with_their_units() {
        let resolved = bearing_case::parse_case_toml(
            "bearing.name = \"6205\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n[[defects]]\nkind = \"ball\"\nwidth_mm = 0.5\ndepth_mm = 0.1\n[noise]\nacceleration_rms_m_per_s2 = 0.5\n",
        )
        .unwrap();
        let mut cells = bearing_case::flatten_user_columns(&resolved.user);
        let expected: Vec<String> = cells.iter().map(|(n, _)| n.clone()).collect();
        cells.reverse();
        let mut union = ColumnUnion::default();
        union.add(&cells);
        let columns = union.finish();
        let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, expected);
        let unit = |name: &str| columns.iter().find(|c| c.name == name).unwrap().unit.symbol;
        assert_eq!(unit("acceleration_rms_m_per_s2"), "m/s^2");
        assert_eq!(unit("defect0_spin_phase_deg"), "deg");
        assert_eq!(unit("bearing_name"), "");
    }
}
