//! The results table of a sweep, as every crate that writes or reads one
//! knows it: the names, units and roles of its columns, the statistics, its
//! metadata keys, and the one reader of its Parquet files.
//!
//! `bearing-sweep` writes tables from these declarations; `bearing-report`
//! and the `bearing` command read them back with [`read_table`] and find
//! what each column is with [`role`] and [`Statistic::parse`], so a column
//! is named in one place. The parameter columns (case fields, user units)
//! are declared in `bearing_case::fields`; units come from
//! `bearing_case::units`.
//!
//! ```
//! use bearing_dynamics::{Channel, Quantity};
//! use bearing_table::{Role, Stat, Statistic, role};
//!
//! let rms = Statistic::new(Channel::PedestalY, Quantity::Acceleration, Stat::Rms);
//! assert_eq!(rms.unit().symbol, "m/s^2");
//! assert_eq!(Statistic::parse(&rms.column()), Some(rms));
//! assert_eq!(role(&rms.column()), Role::Statistic);
//! assert_eq!(role("speed_rpm"), Role::Parameter);
//! assert_eq!(Stat::from_name("kurtosys"), None);
//! ```

mod columns;
mod error;
pub mod keys;
mod read;
mod stat;

pub use columns::{
    CASE_ID, CASE_INDEX, DEFECT_KIND, ERROR, LEADING, ResultColumn, ResultValue, Role, SERIES_FILE,
    SIZE_MM, STATUS, STATUS_FAILED, STATUS_OK, WALL_S, band_column_stem, parse_band_column,
    result_column_names, result_columns, result_columns_with_bands, role,
};
pub use error::TableError;
pub use read::{Metadata, TableFile, read_table, read_table_columns, string_column};
pub use stat::{Stat, Statistic, quantity_unit};
