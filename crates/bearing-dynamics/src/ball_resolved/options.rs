//! The ball-resolved model's own parameters, beyond what a case carries:
//! plain data with documented defaults, the way `SimulationOptions` takes
//! them.

use serde::{Deserialize, Serialize};

/// Parameters of the ball-resolved model that the case format does not
/// carry. Every default is documented in `docs/ball-resolved-model.md`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallResolvedOptions {
    /// Ball density (kg/m^3): the ball mass is `rho pi D^3 / 6`. Lowering
    /// it approaches docs/model.md's massless ball.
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
    /// How the adaptive path integrates the model.
    #[serde(default)]
    pub integrator: BallResolvedIntegrator,
}

/// The adaptive integrators of the ball-resolved model
/// (docs/ball-resolved-model.md section 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BallResolvedIntegrator {
    /// Dormand-Prince 5(4), every mode explicit, the step held under the
    /// balls' contact modes' stability limit: the reference.
    #[default]
    Explicit,
    /// The Rosenbrock-W method ROS34PW2 with each ball's contact dynamics
    /// as an implicit block (`crate::integrate::rosenbrock`): the step is
    /// no longer held by the balls' contact modes.
    LinearlyImplicit,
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
            integrator: BallResolvedIntegrator::Explicit,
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
