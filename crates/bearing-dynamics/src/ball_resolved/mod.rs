//! The ball-resolved Lagrangian model (`ball-resolved`): the seed paper's
//! formulation with ball inertia. Each ball is a body with a radial and an
//! axial degree of freedom in its own orbital plane, between the two rings,
//! with its own Hertz contact against each raceway (`K_i`, `K_o` of
//! MODEL.md section 2, not the series `K_n`), its mass, and the centrifugal
//! force of its orbit. Orbit and spin are imposed by cage kinematics, as in
//! MODEL.md section 1. The derivation, with every assumption, is
//! `docs/ball-resolved-model.md`.
//!
//! It sits beside the rigid-ring model of [`crate::rigid_ring`] and shares its
//! ring equations (MODEL.md section 5), its recorded channels and its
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
mod statics;
mod system;

pub use equations::{BallResolvedModel, ContactLoads};
pub use statics::BallResolvedStatics;
pub use system::BallResolvedSystem;

use serde::{Deserialize, Serialize};

/// Parameters of the ball-resolved model that the case format does not
/// carry. Every default is documented in `docs/ball-resolved-model.md`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallResolvedOptions {
    /// Ball density (kg/m^3): the ball mass is `rho pi D^3 / 6`. Lowering
    /// it approaches MODEL.md's massless ball.
    pub ball_density: f64,
    /// Damping ratio `zeta_c` of each contact: a Kelvin-Voigt dashpot
    /// `c = 2 zeta_c sqrt(k m)` beside the contact's tangent stiffness
    /// `k = 1.5 K delta^0.5`, so that a ball ringing against one contact
    /// decays at this ratio whatever its load. Zero turns it off.
    pub contact_damping_ratio: f64,
    /// Natural frequency (Hz) of the weak cage and lubricant restraint that
    /// holds an unloaded ball near the middle of its pocket: a spring
    /// `m (2 pi f)^2` between the ball centre and the midpoint of its two
    /// groove curvature centres. Zero turns it off.
    pub restraint_frequency: f64,
    /// Damping ratio of that restraint.
    pub restraint_damping_ratio: f64,
}

/// Bearing steel (AISI 52100), kg/m^3.
pub const STEEL_DENSITY: f64 = 7850.0;

impl Default for BallResolvedOptions {
    fn default() -> Self {
        Self {
            ball_density: STEEL_DENSITY,
            contact_damping_ratio: 0.05,
            restraint_frequency: 50.0,
            restraint_damping_ratio: 1.0,
        }
    }
}

impl BallResolvedOptions {
    /// Every dissipation off: contact, restraint (the supports' dampers are
    /// the case's).
    pub fn undamped(&self) -> Self {
        Self {
            contact_damping_ratio: 0.0,
            restraint_damping_ratio: 0.0,
            ..*self
        }
    }
}
