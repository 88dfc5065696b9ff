//! Main effects (the mean of a statistic at each value of one axis, over
//! every other axis) and two-axis heat maps, from the cases that ran.

use crate::axes::{self, group_rows};
use crate::columns::{self, StatColumn};
use crate::format::{Cell, Header, TextTable};
use crate::plot::{HeatCell, HeatMap, Line, Panel, PanelFigure, XAxis};
use crate::summary::mean;
use crate::table::{Table, Value};
use bearing_dynamics::{Channel, Quantity};
use bearing_table::Stat;

/// The mean of each statistic at each level of one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct MainEffect {
    pub axis: String,
    pub levels: Vec<Value>,
    pub stats: Vec<StatColumn>,
    /// `means[stat][level]`, SI.
    pub means: Vec<Vec<Option<f64>>>,
}

pub fn main_effect(table: &Table, axis: &str, stats: &[StatColumn]) -> MainEffect {
    let groups = group_rows(table, &[axis.to_string()]);
    let ok = |rows: &[usize]| -> Vec<usize> {
        rows.iter()
            .copied()
            .filter(|&r| columns::row_ok(table, r))
            .collect()
    };
    let means = stats
        .iter()
        .map(|s| {
            groups
                .iter()
                .map(|g| mean(table, &s.name, ok(&g.rows).into_iter()))
                .collect()
        })
        .collect();
    MainEffect {
        axis: axis.to_string(),
        levels: groups.into_iter().map(|g| g.values[0].clone()).collect(),
        stats: stats.to_vec(),
        means,
    }
}

impl MainEffect {
    /// The axis is drawn to scale when every level is a number.
    fn x_positions(&self) -> (XAxis, Vec<f64>) {
        let numbers: Option<Vec<f64>> = self.levels.iter().map(Value::as_f64).collect();
        match numbers {
            Some(xs) => (XAxis::Numeric, xs),
            None => (
                XAxis::Categories(self.levels.iter().map(|v| v.to_string()).collect()),
                (0..self.levels.len()).map(|i| i as f64).collect(),
            ),
        }
    }

    /// One panel per quantity, a line per channel; peak thick, RMS thin.
    pub fn figure(&self) -> PanelFigure {
        let (x_axis, xs) = self.x_positions();
        let mut panels = Vec::new();
        for quantity in [Quantity::Velocity, Quantity::Acceleration] {
            let (scale, unit) = columns::display_unit(quantity);
            let floor = columns::floor(quantity);
            let name = quantity.name();
            let mut panel = Panel::new(
                format!("pedestal {name}"),
                self.axis.clone(),
                format!("{name} ({unit})"),
            );
            panel.x = x_axis.clone();
            let mut values = Vec::new();
            for (stat, means) in self.stats.iter().zip(&self.means) {
                if stat.quantity != quantity {
                    continue;
                }
                let points: Vec<(f64, f64)> = xs
                    .iter()
                    .zip(means)
                    .filter_map(|(&x, m)| m.map(|m| (x, m * scale)))
                    .collect();
                values.extend(points.iter().map(|p| p.1));
                let color = if stat.channel == Channel::PedestalY {
                    1
                } else {
                    0
                };
                panel.lines.push(Line {
                    label: stat.title(),
                    points,
                    color,
                    secondary: stat.stat != Stat::Peak,
                    width: 2,
                });
            }
            panel.log_floor = log_floor(&values, floor * scale);
            panels.push(panel);
        }
        PanelFigure {
            title: format!("Main effect of {} (mean over the other axes)", self.axis),
            grid: (1, 2),
            size: (900, 450),
            panels,
        }
    }

    pub fn table(&self) -> TextTable {
        let mut headers = vec![Header::same(self.axis.clone())];
        for s in &self.stats {
            let (_, unit) = s.display();
            headers.push(Header::new(
                format!("{} ({unit})", s.title()),
                s.name.clone(),
            ));
        }
        let mut t = TextTable::new(headers);
        for (i, level) in self.levels.iter().enumerate() {
            let mut row = vec![value_cell(level)];
            for (s, means) in self.stats.iter().zip(&self.means) {
                row.push(Cell::num(means[i], s.display().0));
            }
            t.push(row);
        }
        t
    }
}

/// A logarithmic axis when the values span more than two decades (a
/// linear one reads better below that), or when some are under the floor.
pub fn log_floor(values: &[f64], floor: f64) -> Option<f64> {
    let clamped = values.iter().map(|v| v.abs().max(floor));
    let lo = clamped.clone().fold(f64::INFINITY, f64::min);
    let hi = clamped.fold(0.0, f64::max);
    let under = values.iter().any(|v| v.abs() < floor);
    (lo > 0.0 && (hi / lo > 100.0 || (under && hi > floor))).then_some(floor)
}

pub fn value_cell(value: &Value) -> Cell {
    match value {
        Value::Null => Cell::Empty,
        other => Cell::text(other.to_string()),
    }
}

/// The mean of a statistic at each pair of levels of two axes.
pub fn heat_map(table: &Table, x: &str, y: &str, stat: &StatColumn) -> HeatMap {
    let x_levels = axes::levels(table, x);
    let y_levels = axes::levels(table, y);
    let by = [x.to_string(), y.to_string()];
    let groups = group_rows(table, &by);
    let cells = y_levels
        .iter()
        .map(|yv| {
            x_levels
                .iter()
                .map(|xv| {
                    let Some(group) = groups
                        .iter()
                        .find(|g| g.values[0].key() == xv.key() && g.values[1].key() == yv.key())
                    else {
                        return HeatCell::Empty;
                    };
                    let rows = group
                        .rows
                        .iter()
                        .copied()
                        .filter(|&r| columns::row_ok(table, r));
                    mean(table, &stat.name, rows).map_or(HeatCell::Failed, HeatCell::Value)
                })
                .collect()
        })
        .collect();
    let (scale, unit) = stat.display();
    HeatMap {
        title: format!("{} ({unit}), mean per cell", stat.title()),
        x_label: x.to_string(),
        y_label: y.to_string(),
        x_levels: x_levels.iter().map(|v| v.to_string()).collect(),
        y_levels: y_levels.iter().map(|v| v.to_string()).collect(),
        cells,
        scale,
        floor: stat.floor(),
        unit: unit.to_string(),
    }
}

impl HeatMap {
    /// The cells as a table: one row per y level, one column per x level.
    pub fn table(&self, stat: &StatColumn) -> TextTable {
        let mut headers = vec![Header::same(format!(
            "{} \\ {}",
            self.y_label, self.x_label
        ))];
        headers.extend(self.x_levels.iter().map(|l| Header::same(l.clone())));
        let mut t = TextTable::new(headers);
        for (level, row) in self.y_levels.iter().zip(&self.cells) {
            let mut cells = vec![Cell::text(level.clone())];
            cells.extend(row.iter().map(|c| match c {
                HeatCell::Value(v) => Cell::num(Some(*v), stat.display().0),
                HeatCell::Failed => Cell::text("all failed"),
                HeatCell::Empty => Cell::Empty,
            }));
            t.push(cells);
        }
        t
    }
}
