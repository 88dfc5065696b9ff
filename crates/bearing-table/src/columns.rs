//! The columns of a results table, in order, and what each is.
//!
//! A table is: the columns that identify a row ([`CASE_INDEX`],
//! [`CASE_ID`], [`STATUS`], [`ERROR`]), the labels ([`DEFECT_KIND`],
//! [`SIZE_MM`]), the parameter columns of the plan (the case fields of
//! `bearing_case::fields`, in user units), the result columns of
//! [`result_columns`] (SI units), [`WALL_S`] and, when the sweep writes
//! series, [`SERIES_FILE`]. The writer
//! (`bearing-sweep`) and every reader take names, units and roles from
//! here.

use crate::stat::Statistic;
use bearing_case::units::{self, Unit};
use bearing_dynamics::SimulationReport;

/// Position in the plan, from 0.
pub const CASE_INDEX: &str = "case_index";
/// 16 hex digits of the resolved case's hash.
pub const CASE_ID: &str = "case_id";
/// [`STATUS_OK`] or [`STATUS_FAILED`].
pub const STATUS: &str = "status";
/// Why a case failed; null when it ran.
pub const ERROR: &str = "error";
/// `none`, `outer`, `inner`, `ball` or `multiple`.
pub const DEFECT_KIND: &str = "defect_kind";
/// The width of the first defect present, 0 for a healthy bearing.
pub const SIZE_MM: &str = "size_mm";
/// Wall time of the case; the only column that differs between runs.
pub const WALL_S: &str = "wall_s";

/// The case's series file, relative to the table's folder; null when none
/// was written. Last, and only in a table whose spec has `[series]`.
pub const SERIES_FILE: &str = "series_file";

/// `status` of a case that ran to the end.
pub const STATUS_OK: &str = "ok";
/// `status` of a case that did not resolve, failed, diverged or panicked.
pub const STATUS_FAILED: &str = "failed";

/// The columns before the parameters, in order.
pub const LEADING: [&str; 6] = [CASE_INDEX, CASE_ID, STATUS, ERROR, DEFECT_KIND, SIZE_MM];

/// What a column is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Identifies the row: index, id, status, error, series file.
    Id,
    /// A label the table derives from the case: defect kind and size.
    Label,
    /// A case field, in user units.
    Parameter,
    /// A statistic of a recorded series.
    Statistic,
    /// Another output of a simulation: envelope, frequencies, statics.
    Output,
    /// How the case ran: solver statistics and wall time.
    Run,
}

impl Role {
    /// Whether the column describes the case (a label or a parameter): the
    /// columns a study can be swept and grouped by.
    pub fn describes_case(self) -> bool {
        matches!(self, Role::Label | Role::Parameter)
    }
}

/// Where a result column's value comes from.
#[derive(Debug, Clone, Copy)]
pub enum ResultValue {
    Statistic(Statistic),
    Float(fn(&SimulationReport) -> f64),
    Count(fn(&SimulationReport) -> u64),
    /// The pedestal's velocity rms in the band `[low, high)` (Hz); NaN
    /// where the case does not report that band or it ends above the
    /// Nyquist frequency.
    Band([f64; 2]),
}

/// A result column: its name, unit, role and where its value comes from.
#[derive(Debug, Clone)]
pub struct ResultColumn {
    pub name: String,
    pub unit: Unit,
    pub role: Role,
    pub value: ResultValue,
}

impl ResultColumn {
    /// The column's number in a report, as a float (a count too).
    pub fn float(&self, report: &SimulationReport) -> f64 {
        match self.value {
            ResultValue::Statistic(s) => s.value(report),
            ResultValue::Float(get) => get(report),
            ResultValue::Count(get) => get(report) as f64,
            ResultValue::Band([low, high]) => report
                .velocity_bands
                .iter()
                .find(|b| b.low_hz == low && b.high_hz == high)
                .map_or(f64::NAN, |b| b.rms),
        }
    }
}

/// The stem of a band's column: `pedestal_y_velocity_rms_<low>_<high>_hz`,
/// a fractional bound written with `p` for its point (`12p5`).
pub fn band_column_stem([low, high]: [f64; 2]) -> String {
    let bound = |f: f64| format!("{f}").replace('.', "p");
    format!("pedestal_y_velocity_rms_{}_{}_hz", bound(low), bound(high))
}

/// The band a column named [`band_column_stem`] plus the unit's suffix is
/// of, if it is one.
pub fn parse_band_column(name: &str) -> Option<[f64; 2]> {
    let rest = name
        .strip_prefix("pedestal_y_velocity_rms_")?
        .strip_suffix(&format!("_hz_{}", units::M_PER_S.suffix))?;
    let (low, high) = rest.split_once('_')?;
    let bound = |s: &str| s.replace('p', ".").parse::<f64>().ok();
    let band = [bound(low)?, bound(high)?];
    (units::M_PER_S.name(&band_column_stem(band)) == name).then_some(band)
}

/// A band's result column.
fn band_column(band: [f64; 2]) -> ResultColumn {
    ResultColumn {
        name: units::M_PER_S.name(&band_column_stem(band)),
        unit: units::M_PER_S,
        role: Role::Output,
        value: ResultValue::Band(band),
    }
}

/// Every fixed result column, in table order: the statistics of every
/// series (channel-major), the envelope, the velocity in the ISO 15242
/// bands, the characteristic frequencies, the contact stiffness, the
/// static solution, then how the case ran.
pub fn result_columns() -> Vec<ResultColumn> {
    result_columns_with_bands(&[])
}

/// [`result_columns`] with a column for each of `bands` (Hz) after the
/// ISO 15242 ones (which `bands` need not repeat): a table's columns for
/// a plan whose cases list bands of their own.
pub fn result_columns_with_bands(bands: &[[f64; 2]]) -> Vec<ResultColumn> {
    let mut columns: Vec<ResultColumn> = Statistic::all()
        .map(|s| ResultColumn {
            name: s.column(),
            unit: s.unit(),
            role: Role::Statistic,
            value: ResultValue::Statistic(s),
        })
        .collect();
    // Each name is its stem with its unit's suffix (`bpfo_hz`,
    // `envelope_bpfo_m2_per_s4`); counts are dimensionless and have none.
    let output = |stem: &str, unit: Unit, get: fn(&SimulationReport) -> f64| ResultColumn {
        name: unit.name(stem),
        unit,
        role: Role::Output,
        value: ResultValue::Float(get),
    };
    let count = |name: &str, role: Role, get: fn(&SimulationReport) -> u64| ResultColumn {
        name: name.to_string(),
        unit: units::ONE,
        role,
        value: ResultValue::Count(get),
    };
    // The squared envelope spectrum of an acceleration in m/s^2.
    let envelope = units::M2_PER_S4;
    columns.extend([
        output("envelope_peak_frequency", units::HZ, |r| {
            r.envelope.peak_frequency_hz
        }),
        output("envelope_median", envelope, |r| r.envelope.median),
        output("envelope_ftf", envelope, |r| r.envelope.ftf),
        output("envelope_bpfo", envelope, |r| r.envelope.bpfo),
        output("envelope_bpfi", envelope, |r| r.envelope.bpfi),
        output("envelope_bsf", envelope, |r| r.envelope.bsf),
        output("envelope_bsf2", envelope, |r| r.envelope.bsf2),
        // The same envelope in shaft orders (docs/model.md section 10).
        output("envelope_peak", units::ORDER, |r| r.orders.peak_order),
        output("envelope_median_order", envelope, |r| r.orders.median),
        output("envelope_ftf_order", envelope, |r| r.orders.ftf),
        output("envelope_bpfo_order", envelope, |r| r.orders.bpfo),
        output("envelope_bpfi_order", envelope, |r| r.orders.bpfi),
        output("envelope_bsf_order", envelope, |r| r.orders.bsf),
        output("envelope_bsf2_order", envelope, |r| r.orders.bsf2),
        output("envelope_band_low", units::HZ, |r| r.envelope_band.0),
        output("envelope_band_high", units::HZ, |r| r.envelope_band.1),
    ]);
    // The pedestal's vertical velocity rms in the bands of ISO 15242
    // (docs/model.md section 9), then in the plan's own.
    let iso = bearing_dynamics::signal::ISO_15242_BANDS_HZ;
    columns.extend(iso.iter().map(|&band| band_column(band)));
    columns.extend(
        bands
            .iter()
            .filter(|band| !iso.contains(band))
            .map(|&band| band_column(band)),
    );
    columns.extend([
        output("shaft", units::HZ, |r| r.frequencies.shaft),
        output("ftf", units::HZ, |r| r.frequencies.ftf),
        output("bpfo", units::HZ, |r| r.frequencies.bpfo),
        output("bpfi", units::HZ, |r| r.frequencies.bpfi),
        output("bsf", units::HZ, |r| r.frequencies.bsf),
        output("ftf", units::ORDER, |r| r.fault_orders.ftf),
        output("bpfo", units::ORDER, |r| r.fault_orders.bpfo),
        output("bpfi", units::ORDER, |r| r.fault_orders.bpfi),
        output("bsf", units::ORDER, |r| r.fault_orders.bsf),
        // 1 where the frequencies and orders above are a slipping cage's
        // (docs/model.md section 11), 0 where they are kinematic.
        count("frequencies_slipped", Role::Output, |r| {
            u64::from(r.slipped)
        }),
        output("contact_stiffness", units::N_PER_M1_5, |r| {
            r.stiffness.combined
        }),
        output("static_max_ball_load", units::N, |r| {
            r.statics.max_ball_load
        }),
        output("static_dx", units::M, |r| r.statics.relative[0]),
        output("static_dy", units::M, |r| r.statics.relative[1]),
        output("static_dz", units::M, |r| r.statics.relative[2]),
        count("sample_count", Role::Output, |r| r.sample_count as u64),
        count("solver_steps", Role::Run, |r| r.solver.steps as u64),
        count("solver_rejected_steps", Role::Run, |r| {
            r.solver.rejected_steps as u64
        }),
        count("solver_rhs_evals", Role::Run, |r| r.solver.rhs_evals as u64),
    ]);
    columns
}

/// The names of the result columns, in table order.
pub fn result_column_names() -> Vec<String> {
    result_columns().into_iter().map(|c| c.name).collect()
}

/// What the column `name` of a results table is: a fixed column's role,
/// else a parameter (a table of another plan may have case fields this
/// version does not know).
pub fn role(name: &str) -> Role {
    match name {
        CASE_INDEX | CASE_ID | STATUS | ERROR | SERIES_FILE => Role::Id,
        DEFECT_KIND | SIZE_MM => Role::Label,
        WALL_S => Role::Run,
        _ if Statistic::parse(name).is_some() => Role::Statistic,
        _ if parse_band_column(name).is_some() => Role::Output,
        _ => result_columns()
            .into_iter()
            .find(|c| c.name == name)
            .map_or(Role::Parameter, |c| c.role),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn result_columns_are_unique_and_have_units() {
        let columns = result_columns();
        // Six channels x three quantities x five statistics, 23 others,
        // the three ISO 15242 band velocities, 11 in shaft orders and
        // whether the frequencies are slipped.
        assert_eq!(columns.len(), 6 * 3 * 5 + 23 + 3 + 11 + 1);
        let mut names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), columns.len());
        for c in &columns {
            assert!(c.unit.is_some(), "{} has no unit", c.name);
            assert!(
                c.unit.suffix.is_empty() || c.name.ends_with(&format!("_{}", c.unit.suffix)),
                "{} does not end with its unit's suffix {}",
                c.name,
                c.unit.suffix
            );
            assert_eq!(role(&c.name), c.role, "{}", c.name);
        }
    }

    #[test]
    fn roles() {
        assert_eq!(role("case_id"), Role::Id);
        assert_eq!(role("series_file"), Role::Id);
        assert_eq!(role("size_mm"), Role::Label);
        assert_eq!(role("solver_steps"), Role::Run);
        assert_eq!(role("wall_s"), Role::Run);
        assert_eq!(role("bpfo_hz"), Role::Output);
        assert_eq!(role("static_dz_m"), Role::Output);
        assert_eq!(role("sample_count"), Role::Output);
        assert_eq!(role("pedestal_y_acceleration_crest"), Role::Statistic);
        assert_eq!(
            role("pedestal_y_acceleration_rms_m_per_s2"),
            Role::Statistic
        );
        assert_eq!(role("envelope_bpfo_m2_per_s4"), Role::Output);
        assert_eq!(role("envelope_bpfo_order_m2_per_s4"), Role::Output);
        assert_eq!(role("bpfo_order"), Role::Output);
        assert_eq!(
            role("pedestal_y_velocity_rms_12p5_400_hz_m_per_s"),
            Role::Output
        );
        assert_eq!(role("speed_rpm"), Role::Parameter);
        assert!(Role::Label.describes_case() && !Role::Output.describes_case());
    }
}
