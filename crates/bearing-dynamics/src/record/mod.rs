//! What a simulation records and reports, as plain data: the recorded
//! series and the sink they are pushed to, the report of one simulation,
//! and how two reports are compared (docs/model.md section 6). Everything that
//! produces these (the models, the integrator, the noise pass) depends on
//! this module; it depends on none of them.

mod channels;
mod compare;
mod report;
mod tachometer;

pub(crate) use channels::series_index;
pub use channels::{Channel, NoSink, Quantity, SERIES_COUNT, Sample, SampleSink};
pub use compare::{PedestalStatistics, comparison_floor, pedestal_deviation};
pub use report::{
    AppliedNoise, BAND_SERIES, ChannelTable, ENVELOPE_SERIES, SimulationReport, SolverStats,
    StaticSolution,
};
pub use tachometer::Tachometer;
