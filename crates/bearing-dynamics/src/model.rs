//! The rigid-ring 6-DOF equations of motion, MODEL.md sections 3 and 5.
//!
//! Balls are massless springs between two rigid rings: each one's load
//! follows from the rings' relative displacement, its orbital angle and any
//! defect clearance it meets, so the whole bearing reduces to three contact
//! force components on the inner ring. The shaft, the pedestal (outer ring)
//! and a resonator on the pedestal carry the dynamics.
//!
//! Everything a right-hand-side evaluation needs is resolved once in
//! [`RigidRingModel::new`]; the evaluation itself allocates nothing and calls
//! `sin_cos` once per evaluation, advancing the ball angles by a fixed
//! rotation.

use crate::case::{Case, Support};
use crate::contact::ContactStiffness;
use crate::defect::ResolvedDefect;
use crate::kinematics::{FaultFrequencies, cage_speed};

/// Generalised coordinates, in state order.
pub const SHAFT_X: usize = 0;
pub const SHAFT_Y: usize = 1;
pub const SHAFT_Z: usize = 2;
pub const PEDESTAL_X: usize = 3;
pub const PEDESTAL_Y: usize = 4;
pub const RESONATOR_Y: usize = 5;
/// Degrees of freedom.
pub const DOF: usize = 6;
/// First-order state length: positions then velocities.
pub const STATE_LEN: usize = 2 * DOF;

/// Most defects one bearing may carry (the right-hand side keeps them on
/// the stack).
pub const MAX_DEFECTS: usize = 8;

/// Contact force components on the inner ring (N); the outer ring gets
/// `-fx, -fy` and the axial reaction goes to ground.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForces {
    pub fx: f64,
    pub fy: f64,
    pub fz: f64,
}

/// The resolved model of one case.
#[derive(Debug, Clone)]
pub struct RigidRingModel {
    ball_count: usize,
    ball_spacing: f64,
    spacing_cos: f64,
    spacing_sin: f64,
    cage_angle: f64,
    cage_speed: f64,
    shaft_speed: f64,
    /// `A0`, the curvature-centre distance at first contact.
    a0: f64,
    /// `A0 - P_d / 2`, the radial curvature-centre distance of a centred ring.
    radial_offset: f64,
    /// `K_n` (N/m^1.5).
    stiffness: f64,
    defects: Vec<ResolvedDefect>,
    support: Support,
    radial_load: f64,
    axial_load: f64,
}

/// Per-ball geometry of one contact evaluation.
#[derive(Debug, Clone, Copy)]
struct BallContact {
    cos_theta: f64,
    sin_theta: f64,
    /// `A_r`
    radial: f64,
    /// `A`
    distance: f64,
    /// `delta`
    deflection: f64,
}

impl RigidRingModel {
    pub fn new(case: &Case) -> Self {
        assert!(
            case.defects.len() <= MAX_DEFECTS,
            "Case::validate admits at most {MAX_DEFECTS} defects"
        );
        let geometry = &case.geometry;
        let shaft_speed = case.operating.shaft_speed;
        let frequencies = FaultFrequencies::new(geometry, shaft_speed);
        let spin_rate = 2.0 * std::f64::consts::PI * frequencies.bsf;
        let ball_spacing = 2.0 * std::f64::consts::PI / geometry.ball_count as f64;
        let a0 = geometry.curvature_centre_distance();
        Self {
            ball_count: geometry.ball_count,
            ball_spacing,
            spacing_cos: ball_spacing.cos(),
            spacing_sin: ball_spacing.sin(),
            cage_angle: case.cage_angle,
            cage_speed: cage_speed(geometry, shaft_speed),
            shaft_speed,
            a0,
            radial_offset: a0 - geometry.diametral_clearance / 2.0,
            stiffness: ContactStiffness::new(geometry).combined,
            defects: case
                .defects
                .iter()
                .map(|d| ResolvedDefect::new(*d, geometry, spin_rate))
                .collect(),
            support: case.support,
            radial_load: case.operating.radial_load,
            axial_load: case.operating.axial_load,
        }
    }

    pub fn ball_count(&self) -> usize {
        self.ball_count
    }

    pub fn defects(&self) -> &[ResolvedDefect] {
        &self.defects
    }

    pub fn support(&self) -> &Support {
        &self.support
    }

    pub fn radial_load(&self) -> f64 {
        self.radial_load
    }

    pub fn axial_load(&self) -> f64 {
        self.axial_load
    }

    pub fn shaft_speed(&self) -> f64 {
        self.shaft_speed
    }

    pub fn cage_speed(&self) -> f64 {
        self.cage_speed
    }

    /// `A0` (m).
    pub fn a0(&self) -> f64 {
        self.a0
    }

    /// `A0 - P_d / 2` (m).
    pub fn radial_offset(&self) -> f64 {
        self.radial_offset
    }

    /// `K_n` (N/m^1.5).
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// `theta_j(t) = theta_0 + 2 pi j / Z + omega_c t`.
    pub fn ball_angle(&self, ball: usize, t: f64) -> f64 {
        self.cage_angle + self.ball_spacing * ball as f64 + self.cage_speed * t
    }

    /// Visits every ball's contact geometry at time `t` for the relative
    /// displacement `(dx, dy, dz)`; with `with_defects` false the defect
    /// clearances are left out (the healthy bearing of the static start).
    #[inline]
    fn for_each_ball(
        &self,
        t: f64,
        relative: [f64; 3],
        with_defects: bool,
        mut visit: impl FnMut(usize, BallContact),
    ) {
        let [dx, dy, dz] = relative;
        let theta_first = self.ball_angle(0, t);
        let (mut sin_theta, mut cos_theta) = theta_first.sin_cos();
        // Each defect touches at most one ball at a time: find it and its
        // clearance once, then add it in the loop.
        let mut touched = [(usize::MAX, 0.0); MAX_DEFECTS];
        if with_defects {
            for (slot, defect) in touched.iter_mut().zip(&self.defects) {
                let (ball, theta) = defect.candidate_ball(
                    theta_first,
                    self.ball_spacing,
                    self.ball_count,
                    t,
                    self.shaft_speed,
                );
                *slot = (ball, defect.clearance(ball, theta, t, self.shaft_speed));
            }
        }
        let touched = &touched[..if with_defects { self.defects.len() } else { 0 }];
        for ball in 0..self.ball_count {
            let radial = self.radial_offset + dx * cos_theta + dy * sin_theta;
            // Plain sqrt, not hypot: A_r and dz are millimetres, far from
            // overflow, and hypot costs several times as much.
            let distance = (radial * radial + dz * dz).sqrt();
            let mut clearance = 0.0;
            for &(touched_ball, lambda) in touched {
                if touched_ball == ball {
                    clearance += lambda;
                }
            }
            visit(
                ball,
                BallContact {
                    cos_theta,
                    sin_theta,
                    radial,
                    distance,
                    deflection: distance - self.a0 - clearance,
                },
            );
            // Advance to the next ball by a fixed rotation instead of a new
            // sin_cos: Z rotations lose far less than the tolerances need.
            let next_cos = cos_theta * self.spacing_cos - sin_theta * self.spacing_sin;
            sin_theta = sin_theta * self.spacing_cos + cos_theta * self.spacing_sin;
            cos_theta = next_cos;
        }
    }

    /// Contact forces on the inner ring, MODEL.md section 3.
    #[inline]
    pub fn contact_forces(&self, t: f64, relative: [f64; 3], with_defects: bool) -> ContactForces {
        let mut forces = ContactForces::default();
        self.for_each_ball(t, relative, with_defects, |_, c| {
            if c.deflection > 0.0 {
                let load = self.stiffness * c.deflection * c.deflection.sqrt();
                // Q cos(alpha) = Q A_r / A, Q sin(alpha) = Q A_a / A.
                let per_distance = load / c.distance;
                let radial_load = per_distance * c.radial;
                forces.fx -= radial_load * c.cos_theta;
                forces.fy -= radial_load * c.sin_theta;
                forces.fz -= per_distance * relative[2];
            }
        });
        forces
    }

    /// Each ball's load `Q_j` (N) into `loads` (length `Z`).
    pub fn ball_loads(&self, t: f64, relative: [f64; 3], with_defects: bool, loads: &mut [f64]) {
        self.for_each_ball(t, relative, with_defects, |ball, c| {
            loads[ball] = if c.deflection > 0.0 {
                self.stiffness * c.deflection * c.deflection.sqrt()
            } else {
                0.0
            };
        });
    }

    /// Healthy contact forces and their Jacobian `d F / d (dx, dy, dz)` at
    /// time `t`, for Newton's method on the static equations.
    pub fn healthy_forces_and_jacobian(
        &self,
        t: f64,
        relative: [f64; 3],
    ) -> ([f64; 3], [[f64; 3]; 3]) {
        let mut force = [0.0; 3];
        let mut jacobian = [[0.0; 3]; 3];
        self.for_each_ball(t, relative, false, |_, c| {
            if c.deflection <= 0.0 {
                return;
            }
            let root = c.deflection.sqrt();
            let load = self.stiffness * c.deflection * root;
            let load_rate = 1.5 * self.stiffness * root;
            // n = dA/d(dx, dy, dz) = (cos a cos t, cos a sin t, sin a).
            let cos_alpha = c.radial / c.distance;
            let n = [
                cos_alpha * c.cos_theta,
                cos_alpha * c.sin_theta,
                relative[2] / c.distance,
            ];
            // dn/dd = (M - n n^T) / A with M = diag-block of the radial
            // direction (cos t, sin t, 0)(cos t, sin t, 0)^T plus e_z e_z^T.
            let radial_dir = [c.cos_theta, c.sin_theta, 0.0];
            for i in 0..3 {
                force[i] -= load * n[i];
                for j in 0..3 {
                    let m =
                        radial_dir[i] * radial_dir[j] + if i == 2 && j == 2 { 1.0 } else { 0.0 };
                    let dn = (m - n[i] * n[j]) / c.distance;
                    jacobian[i][j] -= load_rate * n[i] * n[j] + load * dn;
                }
            }
        });
        (force, jacobian)
    }

    /// Accelerations `q''` of MODEL.md section 5 for positions `q` and
    /// velocities `v` (absolute, not deviations) at time `t`.
    #[inline]
    pub fn accelerations(&self, t: f64, q: &[f64; DOF], v: &[f64; DOF]) -> [f64; DOF] {
        let relative = [
            q[SHAFT_X] - q[PEDESTAL_X],
            q[SHAFT_Y] - q[PEDESTAL_Y],
            q[SHAFT_Z],
        ];
        let f = self.contact_forces(t, relative, true);
        let s = &self.support;
        let resonator_spring = s.resonator_damping * (v[PEDESTAL_Y] - v[RESONATOR_Y])
            + s.resonator_stiffness * (q[PEDESTAL_Y] - q[RESONATOR_Y]);
        [
            (f.fx - s.shaft_damping * v[SHAFT_X] - s.shaft_stiffness * q[SHAFT_X]) / s.shaft_mass,
            (f.fy
                - self.radial_load
                - s.shaft_damping * v[SHAFT_Y]
                - s.shaft_stiffness * q[SHAFT_Y])
                / s.shaft_mass,
            (f.fz + self.axial_load
                - s.shaft_damping * v[SHAFT_Z]
                - s.shaft_stiffness * q[SHAFT_Z])
                / s.shaft_mass,
            (-f.fx - s.pedestal_damping * v[PEDESTAL_X] - s.pedestal_stiffness * q[PEDESTAL_X])
                / s.pedestal_mass,
            (-f.fy
                - s.pedestal_damping * v[PEDESTAL_Y]
                - s.pedestal_stiffness * q[PEDESTAL_Y]
                - resonator_spring)
                / s.pedestal_mass,
            resonator_spring / s.resonator_mass,
        ]
    }
}
