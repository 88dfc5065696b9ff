//! The dynamics core of bearing-sweep: the rigid-ring 6-DOF model of
//! `MODEL.md`, its static equilibrium, an adaptive Runge-Kutta integrator
//! with dense output, and the streaming statistics and envelope spectrum of
//! the recorded vibration.
//!
//! The crate is plain data and pure functions: no files, no threads, no
//! clocks. A caller (the sweep orchestrator, the `bearing` binary) builds a
//! [`Case`], calls [`simulate`], and decides where the numbers go; recorded
//! samples are pushed into a [`SampleSink`] the caller implements, so a sweep
//! never holds a whole time series it does not want.
//!
//! ```
//! use bearing_dynamics::{Case, FaultFrequencies};
//! let case = Case::cwru_6205_outer();
//! let f = FaultFrequencies::new(&case.geometry, case.operating.shaft_speed);
//! assert!((f.bpfo / f.shaft - 3.5848).abs() < 2e-3);
//! ```

pub mod ball_resolved;
mod benchmark_cases;
pub mod case;
pub mod catalogue;
pub mod contact;
pub mod defect;
pub mod fastmath;
pub mod geometry;
pub mod integrate;
pub mod kinematics;
pub mod noise;
pub mod record;
pub mod rigid_ring;
pub mod signal;
pub mod simulate;
pub mod supports;

pub use case::{
    Case, CaseError, EnvelopeOptions, MeasurementNoise, ModelKind, NoiseLevel, Operating,
    Recording, SolverOptions, Support,
};
pub use contact::ContactStiffness;
pub use defect::{Defect, DefectLocation, DefectProfile};
pub use geometry::BearingGeometry;
pub use integrate::{InstructionSet, Integrator};
pub use kinematics::FaultFrequencies;
pub use record::{
    AppliedNoise, Channel, ChannelTable, NoSink, PedestalStatistics, Quantity, Sample, SampleSink,
    SimulationReport, SolverStats, StaticSolution, pedestal_deviation,
};
pub use signal::{ChannelStats, EnvelopeSummary};
pub use simulate::{SimulationError, SimulationOptions, Workspace, simulate};
