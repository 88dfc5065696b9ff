//! The sweep orchestrator: everything that owns threads, files and
//! progress, around the pure dynamics core.
//!
//! A sweep spec (`docs/sweep-spec.md`) is a base case plus axes over its
//! fields. [`SweepSpec::parse`] checks it; [`Plan::build`] turns its design
//! (factorial, zip, Latin hypercube, random) into an ordered list of cases,
//! each named by a stable [`CaseId`]; [`run_sweep`] runs the plan, or one
//! [`Shard`] of it, on a rayon pool and writes one row per case to a Parquet
//! table, in batches that survive a `kill -9`; [`merge`] combines the
//! tables of the shards. A case that fails is a `failed` row, never an
//! error of the sweep.
//!
//! ```
//! use bearing_sweep::{Plan, SpecSource};
//!
//! let spec = SpecSource::toml(
//!     r#"
//!     [base.bearing]
//!     name = "6205"
//!     [base.operating]
//!     speed_rpm = 1797
//!     radial_load_n = 500
//!     [[base.defects]]
//!     kind = "outer"
//!     width_mm = 0.5
//!     depth_mm = 0.1
//!
//!     [[axes]]
//!     path = "defects[0].kind"
//!     values = ["none", "outer", "inner"]
//!
//!     [[axes]]
//!     path = "defects[0].width_mm"
//!     linspace = { start = 0.2, stop = 0.6, num = 3 }
//!     "#,
//! );
//! let plan = Plan::build(&spec).unwrap();
//! // 3 x 3 combinations; the healthy bearing is one case, not three.
//! assert_eq!((plan.combinations(), plan.len()), (9, 7));
//! let second = plan.describe(&plan.cases()[1]);
//! assert_eq!(second[0], ("defects[0].kind".to_string(), "\"outer\"".to_string()));
//! assert_eq!(second[1], ("defects[0].width_mm".to_string(), "0.2".to_string()));
//! ```

mod axis;
mod case_id;
mod checks;
mod checksum;
mod columns;
mod combine;
mod compose;
mod design;
mod error;
mod execute;
mod lock;
mod merge;
pub mod one_case;
mod owned;
mod path;
mod plan;
pub mod progress;
mod resume;
pub mod series;
pub mod series_name;
mod shard;
mod source;
mod spans;
mod spec;
pub mod store;
mod table;
mod worker;

pub use axis::{AxisValues, Number, round12};
pub use case_id::CaseId;
pub use columns::{ParamColumn, ParamKind};
pub use design::{latin_hypercube, random_points};
pub use error::SweepError;
pub use execute::{
    Cancel, CoreSimulator, MAX_THREADS, RunOptions, Simulator, SweepSummary, run_sweep,
    run_sweep_with,
};
pub use merge::{MergeReport, merge};
pub use path::{FieldPath, Step};
pub use plan::{Plan, PlannedCase, PreparedCase, combination_count};
pub use shard::Shard;
pub use source::{BaseSource, Format, SpecSource};
pub use spec::{
    Axis, DEFAULT_BATCH_CASES, DEFAULT_BATCH_SECONDS, DEFAULT_MAX_CASES, Design, DesignKind,
    OutputOptions, SeriesOptions, SweepSpec,
};
pub use table::{CaseRow, Outcome, TableLayout};
pub use worker::panic_message;
