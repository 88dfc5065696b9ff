//! The dynamics core of bearing-sweep: rolling-bearing models with
//! localized defects (the rigid-ring 6-DOF model of `docs/model.md`, and the
//! ball-resolved model beside it), their static equilibrium, an adaptive
//! Runge-Kutta integrator with dense output, and the streaming statistics
//! and envelope spectrum of the recorded vibration.
//!
//! The crate is plain data and pure functions: no files, no threads, no
//! clocks. A caller (the sweep orchestrator, the `bearing` binary) builds a
//! [`Case`], calls [`simulate()`], and decides where the numbers go; recorded
//! samples are pushed into a [`SampleSink`] the caller implements, so a sweep
//! never holds a whole time series it does not want.
//!
//! ```
//! use bearing_dynamics::{Case, FaultFrequencies};
//! let case = Case::cwru_6205_outer();
//! let f = FaultFrequencies::new(&case.geometry, case.operating.shaft_speed);
//! assert!((f.bpfo / f.shaft - 3.5848).abs() < 2e-3);
//! ```
//!
//! # Layout
//!
//! The modules follow `docs/model.md`'s sections, in layers; each uses only the
//! layers above it, and no module imports one that imports it back:
//!
//! 1. the bearing and its inputs: [`geometry`], [`catalogue`] and
//!    [`kinematics`] (section 1), [`contact`] (section 2: the Hamrock-Brewe
//!    stiffness and the one Hertz law), [`defect`] (section 4), [`case`]
//!    (one simulation's inputs, SI units, with the benchmark cases of
//!    section 7), [`fastmath`], the inlined elementary functions of the
//!    hot paths, and [`tabulate`], the interpolated tables that stand in
//!    for the surface profiles and the slip process there;
//! 2. [`supports`]: the bodies' coordinates, which begin every model's
//!    state, and the shaft, pedestal and resonator equations of section 5,
//!    which both models share;
//! 3. [`signal`] (the statistics and the envelope spectrum) and [`record`]
//!    (the recorded series, the sink, the report and the comparisons of
//!    section 6);
//! 4. [`integrate`]: the Dormand-Prince stepper and the RK4 reference, the
//!    linearly implicit Rosenbrock-W stepper for models with stiff blocks
//!    (the ball-resolved model's balls), the
//!    stability limits, the steppers that end on defect edges, the sampling
//!    loop and its AVX2 copy. It sees a model only through its traits,
//!    [`integrate::Dynamics`] and the optional [`integrate::FastPath`];
//! 5. the models: [`rigid_ring`] (section 3: the equations ball by ball,
//!    the fast contact kernel and its AVX2 copy held to them, the statics,
//!    the integrable system) and [`ball_resolved`], which starts from the
//!    rigid ring's static solution;
//! 6. [`noise`], measurement noise added to a finished record;
//! 7. [`mod@simulate`], the one entry point, [`simulate()`], which
//!    assembles the rest.
//!
//! A new model is a folder beside `rigid_ring/` whose system implements
//! [`integrate::Dynamics`]; a new defect shape is a profile in `defect/`;
//! anything that changes how balls and rings turn is [`kinematics::Orbit`],
//! which the ball angles and the defect events of both models read, and
//! [`speed::ShaftMotion`], the shaft angle whose kinematic time they read
//! them at (a varying speed, docs/model.md section 10); [`slip`] is the
//! cage's and the balls' deviation from those kinematics (section 11),
//! which `Orbit` carries.
//!
//! The hot path is one function per instruction set: the sampling loop,
//! the stepper, the model's right-hand side and the contact kernel are
//! `#[inline(always)]` down the chain, so the loop's
//! `#[target_feature(enable = "avx2,fma")]` copy holds all of it (a
//! function left out of line is compiled once, for the baseline).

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
pub mod slip;
pub mod speed;
pub mod supports;
pub mod surface;
pub mod tabulate;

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
    SimulationReport, SolverStats, StaticSolution, Tachometer, pedestal_deviation,
};
pub use signal::{Acquisition, ChannelStats, EnvelopeSummary, Mounting};
pub use simulate::{SimulationError, SimulationOptions, Workspace, simulate};
pub use slip::Slip;
pub use speed::{ShaftMotion, SpeedProfile};
pub use surface::{Raceway, Roughness, SurfaceTerms, Unbalance, Waviness, WavySurface};
