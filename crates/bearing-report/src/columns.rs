//! What each column of a sweep table is, found from its name.
//!
//! The agreed schema names statistics `{channel}_{quantity}_{stat}`
//! (`pedestal_y_acceleration_peak`); everything that is neither an id, a
//! statistic, a derived output nor solver bookkeeping is a case parameter.
//! Recognizing columns by pattern keeps the report working when the sweep
//! adds a channel or a parameter.

use crate::table::{Table, Value};

/// The columns that identify a row rather than describe the case.
pub const ID_COLUMNS: [&str; 4] = ["case_index", "case_id", "status", "error"];

/// The label column of the defect kind (`none`, `outer`, `inner`, `ball`,
/// `multiple`) and of the first defect's width.
pub const KIND: &str = "defect_kind";
pub const SIZE: &str = "size_mm";

/// Outputs of a simulation that are not `{channel}_{quantity}_{stat}`,
/// `envelope_*` or `static_*` (the static equilibrium).
const OUTPUT_COLUMNS: [&str; 7] = [
    "shaft_hz",
    "ftf_hz",
    "bpfo_hz",
    "bpfi_hz",
    "bsf_hz",
    "contact_stiffness_n_per_m1_5",
    "sample_count",
];

pub const QUANTITIES: [&str; 3] = ["displacement", "velocity", "acceleration"];
pub const STATS: [&str; 5] = ["peak", "rms", "p2p", "crest", "kurtosis"];

/// Under these a value counts as zero (MODEL.md section 6): a healthy
/// bearing with every ball loaded vibrates at round-off level.
pub fn floor(quantity: &str) -> f64 {
    bearing_dynamics::Quantity::from_name(quantity)
        .map_or(0.0, bearing_dynamics::record::comparison_floor)
}

/// How a quantity is shown in tables and figures: the factor from SI and
/// the unit. Millimetres, as the seed paper prints them.
pub fn display_unit(quantity: &str) -> (f64, &'static str) {
    match quantity {
        "displacement" => (1e6, "µm"),
        "velocity" => (1e3, "mm/s"),
        "acceleration" => (1e3, "mm/s²"),
        _ => (1.0, ""),
    }
}

/// A statistic column split into its parts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StatColumn {
    pub name: String,
    pub channel: String,
    pub quantity: String,
    pub stat: String,
}

impl StatColumn {
    /// `pedestal_y_acceleration_peak` into its parts; `None` for any other
    /// name.
    pub fn parse(name: &str) -> Option<StatColumn> {
        let (rest, stat) = name.rsplit_once('_')?;
        let (channel, quantity) = rest.rsplit_once('_')?;
        (STATS.contains(&stat) && QUANTITIES.contains(&quantity) && !channel.is_empty()).then(
            || StatColumn {
                name: name.to_string(),
                channel: channel.to_string(),
                quantity: quantity.to_string(),
                stat: stat.to_string(),
            },
        )
    }

    pub fn new(channel: &str, quantity: &str, stat: &str) -> StatColumn {
        StatColumn {
            name: format!("{channel}_{quantity}_{stat}"),
            channel: channel.to_string(),
            quantity: quantity.to_string(),
            stat: stat.to_string(),
        }
    }

    /// Peak and RMS carry the quantity's unit; crest and kurtosis are ratios.
    pub fn has_unit(&self) -> bool {
        matches!(self.stat.as_str(), "peak" | "rms" | "p2p")
    }

    pub fn floor(&self) -> f64 {
        if self.has_unit() {
            floor(&self.quantity)
        } else {
            0.0
        }
    }

    /// Factor from SI and unit for display.
    pub fn display(&self) -> (f64, &'static str) {
        if self.has_unit() {
            display_unit(&self.quantity)
        } else {
            (1.0, "")
        }
    }

    /// `peak velocity x` for a pedestal channel, else the column name in
    /// words.
    pub fn title(&self) -> String {
        let channel = match self.channel.strip_prefix("pedestal_") {
            Some(axis) => axis.to_string(),
            None => self.channel.replace('_', " "),
        };
        format!("{} {} {}", self.stat, self.quantity, channel)
    }
}

/// What a column is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Id,
    Stat,
    Output,
    Solver,
    /// A case parameter or label: the columns that can be swept.
    Parameter,
}

pub fn role(name: &str) -> Role {
    if ID_COLUMNS.contains(&name) {
        Role::Id
    } else if StatColumn::parse(name).is_some() {
        Role::Stat
    } else if name.starts_with("envelope_")
        || name.starts_with("static_")
        || OUTPUT_COLUMNS.contains(&name)
    {
        Role::Output
    } else if name.starts_with("solver_") || name == "wall_s" {
        Role::Solver
    } else {
        Role::Parameter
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
    for quantity in ["velocity", "acceleration"] {
        for stat in ["peak", "rms"] {
            for channel in ["pedestal_x", "pedestal_y"] {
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
    match table.value("status", row) {
        Value::Text(s) => s == "ok",
        _ => {
            table.text("error", row).is_none()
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
        let c = StatColumn::parse("pedestal_y_acceleration_peak").unwrap();
        assert_eq!(
            (c.channel.as_str(), c.quantity.as_str(), c.stat.as_str()),
            ("pedestal_y", "acceleration", "peak")
        );
        assert!(StatColumn::parse("envelope_bpfo").is_none());
        assert!(StatColumn::parse("velocity_peak").is_none());
        assert_eq!(role("solver_steps"), Role::Solver);
        assert_eq!(role("bpfo_hz"), Role::Output);
        assert_eq!(role("static_dz_m"), Role::Output);
        assert_eq!(role("sample_count"), Role::Output);
        assert_eq!(role("speed_rpm"), Role::Parameter);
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
