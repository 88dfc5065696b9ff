//! The ball-resolved Lagrangian model (`ball-resolved`): the seed paper's
//! formulation with ball inertia. Each ball is a body with a radial and an
//! axial degree of freedom in its own orbital plane, between the two rings,
//! with its own Hertz contact against each raceway (`K_i`, `K_o` of
//! docs/model.md section 2, not the series `K_n`), its mass, and the centrifugal
//! force of its orbit. Orbit and spin are imposed by cage kinematics, as in
//! docs/model.md section 1. The derivation, with every assumption, is
//! `docs/ball-resolved-model.md`.
//!
//! It sits beside the rigid-ring model of [`crate::rigid_ring`] and shares its
//! ring equations (docs/model.md section 5), its recorded channels and its
//! defect profiles; with massless balls it reduces to that model exactly,
//! and the test suite holds the two together at low speed and small ball
//! mass.
//!
//! ```
//! use bearing_dynamics::ball_resolved::{BallResolvedModel, BallResolvedOptions};
//! use bearing_dynamics::Case;
//! let mut case = Case::paper_6307_ball();
//! case.defects.clear();
//! let model = BallResolvedModel::new(&case, BallResolvedOptions::default());
//! let statics = model.solve_static().unwrap();
//! // At 3000 rpm each ball's outer contact carries its inner contact's
//! // load plus the centrifugal force of its orbit (about 4.2 N).
//! let j = 0;
//! let radial_excess = statics.outer_loads[j] * statics.outer_angles[j].cos()
//!     - statics.inner_loads[j] * statics.inner_angles[j].cos();
//! assert!((radial_excess / model.centrifugal_force() - 1.0).abs() < 1e-2);
//! ```

mod equations;
mod observables;
mod options;
mod statics;
mod system;

pub use equations::BallResolvedModel;
pub use observables::ContactLoads;
pub use options::{BallResolvedIntegrator, BallResolvedOptions, STEEL_DENSITY};
pub use statics::BallResolvedStatics;
pub use system::BallResolvedSystem;
