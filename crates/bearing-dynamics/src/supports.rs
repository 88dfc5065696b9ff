//! The bodies around the bearing and their equations of motion, docs/model.md
//! section 5: the shaft with the inner ring (`x_s, y_s, z_s`), the pedestal
//! with the outer ring (`x_p, y_p`) and the resonator on the pedestal
//! (`y_r`), on their springs and dampers, under the case's loads. A bearing
//! model only supplies the contact forces on the two rings; these equations
//! are the same whichever model computes them.
//!
//! The coordinates' order here is the state order of every model and the
//! order of the recorded channels.

use crate::case::{Case, Support};

/// Generalised coordinates, in state order.
pub const SHAFT_X: usize = 0;
pub const SHAFT_Y: usize = 1;
pub const SHAFT_Z: usize = 2;
pub const PEDESTAL_X: usize = 3;
pub const PEDESTAL_Y: usize = 4;
pub const RESONATOR_Y: usize = 5;
/// Degrees of freedom of the bodies.
pub const DOF: usize = 6;
/// First-order state length of the bodies alone: positions then
/// velocities.
pub const STATE_LEN: usize = 2 * DOF;

/// The contact forces the bearing puts on its rings (N): on the inner ring
/// `(x, y, z)`, on the outer ring `(x, y)` (its axial part goes to ground).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RingForces {
    pub shaft: [f64; 3],
    pub pedestal: [f64; 2],
}

/// The equations of section 5 with one case's masses, springs, dampers and
/// loads.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportEquations {
    support: Support,
    /// `1 / m_s`, `1 / m_p`, `1 / m_r`: the equations multiply.
    inverse_masses: [f64; 3],
    /// `F_r` (N), pointing -y.
    radial_load: f64,
    /// `F_a` (N), pointing +z.
    axial_load: f64,
}

impl SupportEquations {
    pub fn new(case: &Case) -> Self {
        let support = case.support;
        Self {
            support,
            inverse_masses: [
                1.0 / support.shaft_mass,
                1.0 / support.pedestal_mass,
                1.0 / support.resonator_mass,
            ],
            radial_load: case.operating.radial_load,
            axial_load: case.operating.axial_load,
        }
    }

    pub fn support(&self) -> &Support {
        &self.support
    }

    /// `F_r` (N).
    pub fn radial_load(&self) -> f64 {
        self.radial_load
    }

    /// `F_a` (N).
    pub fn axial_load(&self) -> f64 {
        self.axial_load
    }

    /// The accelerations `q''` of the six bodies for positions `q` and
    /// velocities `v` (absolute, not deviations) under the contact forces
    /// `contact`:
    ///
    /// ```text
    /// m_s x_s'' = F_x - c_s x_s' - k_s x_s
    /// m_s y_s'' = F_y - F_r - c_s y_s' - k_s y_s
    /// m_s z_s'' = F_z + F_a - c_s z_s' - k_s z_s
    /// m_p x_p'' = F_px - c_p x_p' - k_p x_p
    /// m_p y_p'' = F_py - c_p y_p' - k_p y_p - (c_r (y_p' - y_r') + k_r (y_p - y_r))
    /// m_r y_r'' = c_r (y_p' - y_r') + k_r (y_p - y_r)
    /// ```
    ///
    /// with `F` the force on the inner ring and `F_p` on the outer one
    /// (`-F_x, -F_y` when the balls are massless).
    #[inline(always)]
    pub fn accelerations(
        &self,
        contact: &RingForces,
        q: &[f64; DOF],
        v: &[f64; DOF],
    ) -> [f64; DOF] {
        let s = &self.support;
        let [shaft, pedestal, resonator] = self.inverse_masses;
        let [fx, fy, fz] = contact.shaft;
        let [fx_p, fy_p] = contact.pedestal;
        let resonator_spring = s.resonator_damping * (v[PEDESTAL_Y] - v[RESONATOR_Y])
            + s.resonator_stiffness * (q[PEDESTAL_Y] - q[RESONATOR_Y]);
        [
            (fx - s.shaft_damping * v[SHAFT_X] - s.shaft_stiffness * q[SHAFT_X]) * shaft,
            (fy - self.radial_load - s.shaft_damping * v[SHAFT_Y] - s.shaft_stiffness * q[SHAFT_Y])
                * shaft,
            (fz + self.axial_load - s.shaft_damping * v[SHAFT_Z] - s.shaft_stiffness * q[SHAFT_Z])
                * shaft,
            (fx_p - s.pedestal_damping * v[PEDESTAL_X] - s.pedestal_stiffness * q[PEDESTAL_X])
                * pedestal,
            (fy_p
                - s.pedestal_damping * v[PEDESTAL_Y]
                - s.pedestal_stiffness * q[PEDESTAL_Y]
                - resonator_spring)
                * pedestal,
            resonator_spring * resonator,
        ]
    }
}
