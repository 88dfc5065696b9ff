//! What can be read off a state of the ball-resolved model besides its
//! accelerations: each ball's contact loads and angles, and the total
//! energy that the undamped model conserves (the tests' check on the
//! equations of motion).

use super::equations::BallResolvedModel;
use crate::supports::{DOF, PEDESTAL_X, PEDESTAL_Y, RESONATOR_Y, SHAFT_X, SHAFT_Y, SHAFT_Z};

/// Each ball's contact loads and contact angles at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ContactLoads {
    /// `Q_i` (N), the inner contact's load, damping included.
    pub inner: Vec<f64>,
    /// `Q_o` (N).
    pub outer: Vec<f64>,
    /// Inner contact angle (rad): the direction from the ball centre to the
    /// inner curvature centre, from the radial plane towards +z.
    pub inner_angles: Vec<f64>,
    /// Outer contact angle (rad): from the outer curvature centre to the
    /// ball centre.
    pub outer_angles: Vec<f64>,
}

impl BallResolvedModel {
    /// Each ball's contact loads and angles at time `t`, defects included.
    pub fn contact_loads(
        &self,
        t: f64,
        pos: impl Fn(usize) -> f64,
        vel: impl Fn(usize) -> f64,
    ) -> ContactLoads {
        let z = self.ball_count;
        let mut loads = ContactLoads {
            inner: vec![0.0; z],
            outer: vec![0.0; z],
            inner_angles: vec![0.0; z],
            outer_angles: vec![0.0; z],
        };
        self.for_each_ball(t, pos, vel, true, |ball, b| {
            loads.inner[ball] = b.inner.load;
            loads.outer[ball] = b.outer.load;
            // n_i points from C_i to the ball; the angle is of -n_i.
            loads.inner_angles[ball] = (-b.inner.n[1]).atan2(-b.inner.n[0]);
            loads.outer_angles[ball] = b.outer.n[1].atan2(b.outer.n[0]);
        });
        loads
    }

    /// The total energy `T + V` (J): the kinetic energy of rings, resonator
    /// and balls (their translation; the imposed spin's is a constant and
    /// left out), the contacts' `(2/5) K delta^(5/2)`, the restraint's, the
    /// supports' springs and the loads' potential `F_r y_s - F_a z_s`. It
    /// is conserved only when every dissipation is off, no defect is
    /// present and the shaft is at rest: a turning shaft drives the balls
    /// through their imposed orbit, and the work it does moves energy in
    /// and out as the loaded zone sweeps through them.
    pub fn energy(&self, t: f64, pos: impl Fn(usize) -> f64, vel: impl Fn(usize) -> f64) -> f64 {
        let s = self.supports.support();
        let q: [f64; DOF] = std::array::from_fn(&pos);
        let v: [f64; DOF] = std::array::from_fn(&vel);
        let mut kinetic = 0.5
            * (s.shaft_mass * (v[SHAFT_X].powi(2) + v[SHAFT_Y].powi(2) + v[SHAFT_Z].powi(2))
                + s.pedestal_mass * (v[PEDESTAL_X].powi(2) + v[PEDESTAL_Y].powi(2))
                + s.resonator_mass * v[RESONATOR_Y].powi(2));
        let mut potential = 0.5
            * (s.shaft_stiffness * (q[SHAFT_X].powi(2) + q[SHAFT_Y].powi(2) + q[SHAFT_Z].powi(2))
                + s.pedestal_stiffness * (q[PEDESTAL_X].powi(2) + q[PEDESTAL_Y].powi(2))
                + s.resonator_stiffness * (q[PEDESTAL_Y] - q[RESONATOR_Y]).powi(2))
            + self.supports.radial_load() * q[SHAFT_Y]
            - self.supports.axial_load() * q[SHAFT_Z];
        self.for_each_ball(t, &pos, &vel, true, |_, b| {
            kinetic += 0.5 * self.ball_mass * (b.velocity[0].powi(2) + b.velocity[1].powi(2));
            for (c, stiffness) in [
                (&b.inner, self.inner_stiffness),
                (&b.outer, self.outer_stiffness),
            ] {
                if c.deflection > 0.0 {
                    potential += 0.4 * stiffness * c.deflection.powf(2.5);
                }
            }
            let r = b.restraint_offset;
            potential += 0.5 * self.restraint_stiffness * (r[0] * r[0] + r[1] * r[1]);
        });
        kinetic + potential
    }
}
