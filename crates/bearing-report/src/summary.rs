//! The grouped summary: mean statistics per group, and their ratio to the
//! matching healthy case.
//!
//! A case's healthy twin is a row with `defect_kind = "none"` that has the
//! same value as the case in every varying parameter except the defect
//! ones (`defect_kind`, `size_mm`, `defect{i}_*`): same speed, load,
//! bearing, support. A group's ratio is its mean over the mean of the
//! healthy twins of its rows. A healthy value under the round-off floor
//! (docs/model.md section 6) is zero for this purpose, and the ratio is then
//! reported as such instead of as a meaningless huge number.

use crate::axes::{self, RowGroup};
use crate::columns::{self, KIND, StatColumn};
use crate::table::{Table, Value};
use std::collections::{BTreeSet, HashMap};

/// A ratio to the healthy case, or why there is none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ratio {
    Value(f64),
    /// The sweep has no healthy case matching every row of the group.
    NoHealthy,
    /// The healthy value is under the round-off floor: it counts as zero.
    HealthyAtRoundOff,
    /// No case of the group has this statistic (all failed).
    NoData,
}

impl Ratio {
    pub fn value(self) -> Option<f64> {
        match self {
            Ratio::Value(x) => Some(x),
            _ => None,
        }
    }

    /// `value / healthy`, with the floor rule.
    pub fn of(value: f64, healthy: f64, floor: f64) -> Ratio {
        if healthy.abs() < floor || healthy == 0.0 {
            Ratio::HealthyAtRoundOff
        } else {
            Ratio::Value(value / healthy)
        }
    }
}

/// The healthy rows of a table, indexed by the non-defect parameters.
#[derive(Debug, Clone)]
pub struct HealthyIndex {
    /// The varying parameters a healthy twin must share.
    pub key_columns: Vec<String>,
    by_key: HashMap<Vec<String>, Vec<usize>>,
}

impl HealthyIndex {
    pub fn new(table: &Table) -> HealthyIndex {
        let key_columns: Vec<String> = axes::varying_parameters(table)
            .into_iter()
            .filter(|c| !columns::is_defect_column(c))
            .collect();
        let mut by_key: HashMap<Vec<String>, Vec<usize>> = HashMap::new();
        for row in 0..table.rows() {
            if table.text(KIND, row).as_deref() == Some("none") && columns::row_ok(table, row) {
                by_key
                    .entry(axes::row_key(table, &key_columns, row))
                    .or_default()
                    .push(row);
            }
        }
        HealthyIndex {
            key_columns,
            by_key,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.by_key.is_empty()
    }

    /// The ok healthy rows matching `row` (empty when there are none).
    pub fn matches(&self, table: &Table, row: usize) -> &[usize] {
        self.by_key
            .get(&axes::row_key(table, &self.key_columns, row))
            .map_or(&[], Vec::as_slice)
    }

    /// The ratio of the mean of `stat` over `rows` to the mean over their
    /// healthy twins.
    pub fn ratio(&self, table: &Table, rows: &[usize], stat: &StatColumn) -> Ratio {
        let Some(value) = mean(table, &stat.name, rows.iter().copied()) else {
            return Ratio::NoData;
        };
        let mut twins = BTreeSet::new();
        for &row in rows {
            if table.num(&stat.name, row).is_none() {
                continue;
            }
            let matched = self.matches(table, row);
            if matched.is_empty() {
                return Ratio::NoHealthy;
            }
            twins.extend(matched.iter().copied());
        }
        match mean(table, &stat.name, twins.into_iter()) {
            Some(healthy) => Ratio::of(value, healthy, stat.floor()),
            None => Ratio::NoHealthy,
        }
    }
}

/// Mean of a column over rows, skipping nulls; `None` when all are null.
pub fn mean(table: &Table, column: &str, rows: impl Iterator<Item = usize>) -> Option<f64> {
    let (sum, n) = rows
        .filter_map(|r| table.num(column, r))
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// One group of the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupSummary {
    pub values: Vec<Value>,
    pub rows: Vec<usize>,
    /// The rows whose case ran.
    pub ok_rows: Vec<usize>,
    /// Mean of each statistic over `ok_rows`.
    pub means: Vec<Option<f64>>,
    /// Ratio of each mean to the healthy twins' (see the module docs).
    pub ratios: Vec<Ratio>,
}

impl GroupSummary {
    pub fn failed(&self) -> usize {
        self.rows.len() - self.ok_rows.len()
    }
}

/// The summary table.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub by: Vec<String>,
    pub stats: Vec<StatColumn>,
    pub groups: Vec<GroupSummary>,
    /// Whether the table has any healthy case to take ratios to.
    pub has_healthy: bool,
}

pub fn summarize(table: &Table, by: &[String], stats: &[StatColumn]) -> Summary {
    let healthy = HealthyIndex::new(table);
    let groups = axes::group_rows(table, by)
        .into_iter()
        .map(|RowGroup { values, rows }| {
            let ok_rows: Vec<usize> = rows
                .iter()
                .copied()
                .filter(|&r| columns::row_ok(table, r))
                .collect();
            let means = stats
                .iter()
                .map(|s| mean(table, &s.name, ok_rows.iter().copied()))
                .collect();
            let ratios = stats
                .iter()
                .map(|s| match healthy.is_empty() {
                    true => Ratio::NoHealthy,
                    false => healthy.ratio(table, &ok_rows, s),
                })
                .collect();
            GroupSummary {
                values,
                rows,
                ok_rows,
                means,
                ratios,
            }
        })
        .collect();
    Summary {
        by: by.to_vec(),
        stats: stats.to_vec(),
        groups,
        has_healthy: !healthy.is_empty(),
    }
}
