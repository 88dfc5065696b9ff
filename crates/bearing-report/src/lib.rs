//! Reports of bearing-sweep result tables.
//!
//! [`write_report`] turns a sweep's Parquet table into `report.md` with CSV
//! copies of its tables and PNG and SVG figures: the swept axes (found from
//! the data), a summary grouped by chosen axes with peak and RMS pedestal
//! velocity and acceleration and their ratios to the matching healthy case,
//! main-effect plots, a heat map, the failed cases, and optionally
//! time-series figures and envelope spectra of re-simulated cases and a
//! comparison with the seed paper ([`seed`]), and tables of the same
//! study in other models beside the report's own ([`beside`]). The
//! `bearing report` command is a thin wrapper around it.
//!
//! The crate computes from the table only, so a report is reproducible from
//! the file; the one exception is [`series::simulate_series`], which re-runs
//! a case for its figures.
//!
//! ```
//! use bearing_report::{Column, Table, summary::summarize, columns::summary_stats};
//! let mut table = Table::new();
//! let kinds = ["none", "outer", "outer"].map(|k| Some(k.to_string()));
//! table
//!     .push("status", Column::Text(vec![Some("ok".into()); 3]))
//!     .push("defect_kind", Column::Text(kinds.to_vec()))
//!     .push("size_mm", Column::Num(vec![Some(0.0), Some(0.4), Some(0.8)]))
//!     .push("pedestal_y_acceleration_peak_m_per_s2", Column::Num(vec![Some(0.5), Some(2.0), Some(4.0)]));
//! let axes = bearing_report::axes::swept_axes(&table);
//! assert_eq!(axes, ["defect_kind", "size_mm"]);
//! let summary = summarize(&table, &axes, &summary_stats(&table));
//! assert_eq!(summary.groups[2].ratios[0].value(), Some(8.0));
//! ```

pub mod axes;
pub mod beside;
pub mod columns;
pub mod effects;
mod error;
pub mod format;
pub mod plot;
mod report;
pub mod seed;
pub mod series;
pub mod summary;
pub mod table;

pub use beside::BesideTable;
pub use error::ReportError;
pub use report::{DEFAULT_HEATMAP_STAT, ReportOptions, ReportOutput, check_options, write_report};
pub use seed::SeedStudy;
pub use table::{Column, Table, Value};
