//! What each column of a sweep table is, as `bearing_table` declares it:
//! statistics `{channel}_{quantity}_{stat}` with their unit
//! ([`StatColumn`]), the identifying columns, the labels, other outputs and
//! solver bookkeeping; a column of none of these is a case parameter.

use crate::table::{Table, Value};
use bearing_dynamics::{Channel, Quantity};
pub use bearing_table::{Role, role};
use bearing_table::{Stat, Statistic};

/// The label column of the defect kind (`none`, `outer`, `inner`, `ball`,
/// `multiple`) and of the first defect's width.
pub const KIND: &str = bearing_table::DEFECT_KIND;
pub const SIZE: &str = bearing_table::SIZE_MM;

/// Under these a value counts as zero (docs/model.md section 6): a healthy
/// bearing with every ball loaded vibrates at round-off level.
pub fn floor(quantity: Quantity) -> f64 {
    bearing_dynamics::record::comparison_floor(quantity)
}

/// How a quantity is shown in tables and figures: the factor from SI and
/// the unit. Millimetres, as the seed paper prints them.
pub fn display_unit(quantity: Quantity) -> (f64, &'static str) {
    match quantity {
        Quantity::Displacement => (1e6, "µm"),
        Quantity::Velocity => (1e3, "mm/s"),
        Quantity::Acceleration => (1e3, "mm/s²"),
    }
}

/// A statistic column of a table: its name and what it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StatColumn {
    pub name: String,
    pub channel: Channel,
    pub quantity: Quantity,
    pub stat: Stat,
}

impl StatColumn {
    /// The statistic whose column is `name`; `None` for any other name.
    pub fn parse(name: &str) -> Option<StatColumn> {
        Statistic::parse(name).map(StatColumn::of)
    }

    pub fn of(statistic: Statistic) -> StatColumn {
        StatColumn {
            name: statistic.column(),
            channel: statistic.channel,
            quantity: statistic.quantity,
            stat: statistic.stat,
        }
    }

    pub fn new(channel: Channel, quantity: Quantity, stat: Stat) -> StatColumn {
        StatColumn::of(Statistic::new(channel, quantity, stat))
    }

    /// The name without its unit, for the names of derived columns (a
    /// ratio has none): `pedestal_y_acceleration_peak`.
    pub fn stem(&self) -> String {
        Statistic::new(self.channel, self.quantity, self.stat).stem()
    }

    pub fn floor(&self) -> f64 {
        if self.stat.has_unit() {
            floor(self.quantity)
        } else {
            0.0
        }
    }

    /// Factor from SI and unit for display.
    pub fn display(&self) -> (f64, &'static str) {
        if self.stat.has_unit() {
            display_unit(self.quantity)
        } else {
            (1.0, "")
        }
    }

    /// `peak velocity x` for a pedestal channel, else the column name in
    /// words.
    pub fn title(&self) -> String {
        let channel = match self.channel.name().strip_prefix("pedestal_") {
            Some(axis) => axis.to_string(),
            None => self.channel.name().replace('_', " "),
        };
        format!("{} {} {}", self.stat.name(), self.quantity.name(), channel)
    }
}

/// Whether a parameter describes the defect: the label columns and
/// `defect{i}_*`. Matching a case with its healthy twin ignores these.
pub fn is_defect_column(name: &str) -> bool {
    name == KIND
        || name == SIZE
        || name
            .strip_prefix("defect")
            .and_then(|rest| rest.split_once('_'))
            .is_some_and(|(index, _)| {
                !index.is_empty() && index.bytes().all(|b| b.is_ascii_digit())
            })
}

/// The statistic columns present in a table, in table order.
pub fn stat_columns(table: &Table) -> Vec<StatColumn> {
    table
        .names()
        .iter()
        .filter_map(|n| StatColumn::parse(n))
        .collect()
}

/// The statistics the summary shows: peak and RMS of the pedestal's
/// velocity and acceleration in x and y (the seed paper's "outer ring"),
/// those of them the table has.
pub fn summary_stats(table: &Table) -> Vec<StatColumn> {
    let mut out = Vec::new();
    for quantity in [Quantity::Velocity, Quantity::Acceleration] {
        for stat in [Stat::Peak, Stat::Rms] {
            for channel in [Channel::PedestalX, Channel::PedestalY] {
                let column = StatColumn::new(channel, quantity, stat);
                if table.index(&column.name).is_some() {
                    out.push(column);
                }
            }
        }
    }
    out
}

/// Whether a row's case ran: `status == "ok"`, or, without a status
/// column, no error and some statistic present.
pub fn row_ok(table: &Table, row: usize) -> bool {
    match table.value(bearing_table::STATUS, row) {
        Value::Text(s) => s == bearing_table::STATUS_OK,
        _ => {
            table.text(bearing_table::ERROR, row).is_none()
                && stat_columns(table)
                    .iter()
                    .any(|c| table.num(&c.name, row).is_some())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_names_split_into_parts() {
        let name = Statistic::new(Channel::PedestalY, Quantity::Acceleration, Stat::Peak).column();
        let c = StatColumn::parse(&name).unwrap();
        assert_eq!(
            (c.channel, c.quantity, c.stat),
            (Channel::PedestalY, Quantity::Acceleration, Stat::Peak)
        );
        assert_eq!(c.title(), "peak acceleration y");
        assert_eq!(c.stem(), "pedestal_y_acceleration_peak");
        assert!(StatColumn::parse("envelope_bpfo").is_none());
        assert!(StatColumn::parse("velocity_peak").is_none());
    }

    #[test]
    fn defect_columns_are_recognized() {
        assert!(is_defect_column("defect0_width_mm"));
        assert!(is_defect_column("defect12_kind"));
        assert!(is_defect_column("size_mm"));
        assert!(!is_defect_column("defects_note"));
        assert!(!is_defect_column("speed_rpm"));
    }
}
