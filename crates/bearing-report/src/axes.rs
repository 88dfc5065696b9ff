//! The swept axes of a table, and grouping rows by the values of axes.
//!
//! A sweep table has no list of its axes: a spec's one axis over
//! `defects[0].kind` changes `defect_kind`, `defect0_kind`, and which of
//! `defect0_angle_deg` / `defect0_ball` are present. So the axes are found
//! from the data: the parameter columns whose value varies, keeping a column
//! only if the columns kept before it do not already determine it. The
//! labels `defect_kind` and `size_mm` come first, so a defect study is
//! grouped by those rather than by their `defect0_*` twins.

use crate::columns::{self, KIND, SIZE};
use crate::table::{Table, Value};
use std::collections::HashMap;

/// Parameter columns whose value (null included) varies across rows, in
/// table order, the labels first.
pub fn varying_parameters(table: &Table) -> Vec<String> {
    if table.rows() == 0 {
        return Vec::new();
    }
    let mut names: Vec<String> = table
        .names()
        .iter()
        .filter(|n| columns::role(n).describes_case())
        .filter(|n| {
            let first = table.value(n, 0).key();
            (1..table.rows()).any(|r| table.value(n, r).key() != first)
        })
        .cloned()
        .collect();
    let rank = |n: &String| match n.as_str() {
        KIND => 0,
        SIZE => 1,
        _ => 2,
    };
    names.sort_by_key(rank);
    names
}

/// The swept axes: varying parameters that the earlier ones do not
/// determine.
pub fn swept_axes(table: &Table) -> Vec<String> {
    let mut axes: Vec<String> = Vec::new();
    for name in varying_parameters(table) {
        if !determined_by(table, &axes, &name) {
            axes.push(name);
        }
    }
    axes
}

/// Whether equal values of `by` always come with one value of `column`.
fn determined_by(table: &Table, by: &[String], column: &str) -> bool {
    let mut seen: HashMap<Vec<String>, String> = HashMap::new();
    for row in 0..table.rows() {
        let key = row_key(table, by, row);
        let value = table.value(column, row).key();
        match seen.get(&key) {
            Some(previous) if *previous != value => return false,
            Some(_) => {}
            None => {
                seen.insert(key, value);
            }
        }
    }
    true
}

pub fn row_key(table: &Table, by: &[String], row: usize) -> Vec<String> {
    by.iter().map(|c| table.value(c, row).key()).collect()
}

/// Rows with equal values of some columns.
#[derive(Debug, Clone, PartialEq)]
pub struct RowGroup {
    pub values: Vec<Value>,
    pub rows: Vec<usize>,
}

/// Groups all rows by the values of `by`, in a stable, readable order:
/// defect kinds as `none, outer, inner, ball, multiple`, numbers ascending,
/// other text in order of first appearance, nulls last.
pub fn group_rows(table: &Table, by: &[String]) -> Vec<RowGroup> {
    let mut groups: Vec<RowGroup> = Vec::new();
    let mut index: HashMap<Vec<String>, usize> = HashMap::new();
    for row in 0..table.rows() {
        let key = row_key(table, by, row);
        match index.get(&key) {
            Some(&g) => groups[g].rows.push(row),
            None => {
                index.insert(key, groups.len());
                groups.push(RowGroup {
                    values: by.iter().map(|c| table.value(c, row)).collect(),
                    rows: vec![row],
                });
            }
        }
    }
    let first_seen: Vec<HashMap<String, usize>> = by
        .iter()
        .map(|c| {
            let mut order = HashMap::new();
            for row in 0..table.rows() {
                let n = order.len();
                order.entry(table.value(c, row).key()).or_insert(n);
            }
            order
        })
        .collect();
    groups.sort_by(|a, b| {
        for (i, (x, y)) in a.values.iter().zip(&b.values).enumerate() {
            let ordering = compare(x, y, &first_seen[i]);
            if ordering.is_ne() {
                return ordering;
            }
        }
        std::cmp::Ordering::Equal
    });
    groups
}

fn kind_rank(kind: &str) -> usize {
    ["none", "outer", "inner", "ball", "multiple"]
        .iter()
        .position(|k| *k == kind)
        .unwrap_or(5)
}

fn compare(a: &Value, b: &Value, first_seen: &HashMap<String, usize>) -> std::cmp::Ordering {
    use std::cmp::Ordering;
    match (a, b) {
        (Value::Num(x), Value::Num(y)) => x.total_cmp(y),
        (Value::Text(x), Value::Text(y)) => kind_rank(x)
            .cmp(&kind_rank(y))
            .then_with(|| first_seen.get(&a.key()).cmp(&first_seen.get(&b.key()))),
        (Value::Null, Value::Null) => Ordering::Equal,
        (Value::Null, _) => Ordering::Greater,
        (_, Value::Null) => Ordering::Less,
        (Value::Num(_), Value::Text(_)) => Ordering::Less,
        (Value::Text(_), Value::Num(_)) => Ordering::Greater,
    }
}

/// The distinct values of one column, in group order.
pub fn levels(table: &Table, column: &str) -> Vec<Value> {
    group_rows(table, &[column.to_string()])
        .into_iter()
        .map(|g| g.values.into_iter().next().unwrap_or(Value::Null))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Column;

    fn text(values: &[&str]) -> Column {
        Column::Text(values.iter().map(|s| Some(s.to_string())).collect())
    }

    fn num(values: &[f64]) -> Column {
        Column::Num(values.iter().map(|&x| Some(x)).collect())
    }

    #[test]
    fn twin_columns_are_not_separate_axes() {
        let mut t = Table::new();
        t.push("case_index", num(&[0.0, 1.0, 2.0, 3.0, 4.0]))
            .push(
                "defect0_kind",
                text(&["none", "outer", "outer", "ball", "ball"]),
            )
            .push("defect0_width_mm", num(&[0.0, 0.4, 0.8, 0.4, 0.8]))
            .push("speed_rpm", num(&[3000.0; 5]))
            .push(
                "defect_kind",
                text(&["none", "outer", "outer", "ball", "ball"]),
            )
            .push("size_mm", num(&[0.0, 0.4, 0.8, 0.4, 0.8]));
        assert_eq!(swept_axes(&t), ["defect_kind", "size_mm"]);
        let groups = group_rows(&t, &["defect_kind".into()]);
        let kinds: Vec<_> = groups.iter().map(|g| g.values[0].to_string()).collect();
        assert_eq!(kinds, ["none", "outer", "ball"]);
    }
}
