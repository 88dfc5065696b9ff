//! The equations of motion of the ball-resolved model: rings as in docs/model.md
//! section 5, and for each ball `j` a radial offset `u_j` from the pitch
//! circle and an axial position `z_j`, in the plane of its orbital angle
//! `theta_j(t)` (imposed, docs/model.md section 1).
//!
//! In that plane (radial `rho` along `(cos theta_j, sin theta_j)` from the
//! orbit centre `O`, axial `z`, both measured from the pitch circle) the
//! inner groove's curvature centre sits at
//! `C_i = ((f_i - 1/2) D + (x_s - O_x) cos theta_j + (y_s - O_y) sin theta_j,
//! z_s)` and the outer one's at `C_o = (-(f_o - 1/2) D + P_d/2 + (x_p - O_x)
//! cos theta_j + (y_p - O_y) sin theta_j, 0)`. The ball centre `B = (u_j, z_j)` presses on the
//! inner raceway by `delta_i = |B - C_i| - (f_i - 1/2) D - lambda_i`, on the
//! outer one by `delta_o = |B - C_o| - (f_o - 1/2) D - lambda_o`; with `B` on
//! the line between the two centres, `delta_i + delta_o` is exactly
//! docs/model.md's `delta = A - A0 - lambda`. Each contact pushes the ball
//! towards its curvature centre with `Q = K delta^1.5` (plus the contact
//! dashpot) and the ring the other way.
//!
//! The state does not hold `B` itself but its offset `w_j = B - M` from
//! the midpoint `M = (C_i + C_o) / 2` of its curvature centres, an exact
//! change of variables (`w'' = B'' - M''`, with `M''` from the rings'
//! accelerations). A ball follows its rings within a fraction of a
//! micrometre, while `B` itself travels micrometres once per orbit through
//! the load zone: in `w` the integrator's tolerances measure the ball's
//! vibration, not its orbit, and `w' = 0` at the start is the ball riding
//! its steady path, not a ball at rest that the orbit then jerks along.

use super::options::BallResolvedOptions;
use crate::case::Case;
use crate::contact::{ContactStiffness, hertz_load};
use crate::defect::{MAX_DEFECTS, ResolvedDefect};
use crate::integrate::StiffBlock;
use crate::kinematics::{FaultFrequencies, Orbit, cage_speed};
use crate::rigid_ring::RigidRingModel;
use crate::speed::ShaftMotion;
use crate::supports::{
    DOF, PEDESTAL_X, PEDESTAL_Y, RingForces, SHAFT_X, SHAFT_Y, SHAFT_Z, SupportEquations,
};
use crate::surface::{SurfaceProfiles, SurfaceTerms};

/// Position index of ball `j`'s offset `w_j = B_j - M_j` from the midpoint
/// of its curvature centres, radial then axial.
#[inline]
pub const fn ball_index(ball: usize) -> usize {
    DOF + 2 * ball
}

/// The resolved model of one case.
#[derive(Debug, Clone)]
pub struct BallResolvedModel {
    pub(super) ball_count: usize,
    pub(super) orbit: Orbit,
    spacing_cos: f64,
    spacing_sin: f64,
    /// `d_m / 2` (m).
    pub(super) pitch_radius: f64,
    /// `(f_i - 1/2) D`: ball centre to inner curvature centre at first
    /// contact, and that centre's radial offset from the pitch circle.
    pub(super) inner_reach: f64,
    /// `(f_o - 1/2) D`.
    pub(super) outer_reach: f64,
    /// Radial offset of the outer curvature centre of a centred ring from
    /// the pitch circle, `-(f_o - 1/2) D + P_d / 2`.
    pub(super) outer_centre: f64,
    /// `K_i`, `K_o` (N/m^1.5).
    pub(super) inner_stiffness: f64,
    pub(super) outer_stiffness: f64,
    /// `2 zeta_c sqrt(1.5 K m)` per contact: the dashpot is this times
    /// `delta^(1/4)` (N s/m).
    inner_damping: f64,
    outer_damping: f64,
    /// Ball mass `m` (kg).
    pub(super) ball_mass: f64,
    /// `m omega_c^2` (N/m) at `t = 0`: the centrifugal force is this times
    /// the orbit radius.
    pub(super) centrifugal_rate: f64,
    /// Restraint spring (N/m) and dashpot (N s/m).
    pub(super) restraint_stiffness: f64,
    restraint_damping: f64,
    pub(super) defects: Vec<ResolvedDefect>,
    /// Waviness and unbalance (docs/model.md section 9).
    pub(super) surface: SurfaceTerms,
    /// The waviness tabulated, `None` without it or where too fine to
    /// tabulate (then taken harmonic by harmonic).
    profiles: Option<SurfaceProfiles>,
    /// `2 pi BSF` (rad/s).
    spin_rate: f64,
    /// The shaft, pedestal and resonator the rings sit in (docs/model.md
    /// section 5, shared with the rigid-ring model).
    pub(super) supports: SupportEquations,
    pub(super) options: BallResolvedOptions,
    /// The point `(x, y)` of the fixed frame (m) the cage turns about and
    /// the balls' radial offsets `u_j` are measured from: the origin until
    /// the static solution is known, then the outer ring's static centre
    /// (see [`BallResolvedModel::with_orbit_centre`]).
    pub(super) orbit_centre: [f64; 2],
    /// The same case with massless balls: its static solution is where
    /// Newton starts.
    pub(super) rigid: RigidRingModel,
    /// How the shaft turns (docs/model.md section 10): `orbit` turns at the
    /// reference speed, and the kinematics are taken at the kinematic time.
    pub(super) motion: ShaftMotion,
}

/// One contact of one ball.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct ContactEval {
    /// Unit vector from the curvature centre to the ball centre, `(rho, z)`.
    pub n: [f64; 2],
    /// `delta` (m); negative is a gap.
    pub deflection: f64,
    /// `|B - C|` (m), the ball centre's distance from the curvature centre.
    pub distance: f64,
    /// Elastic plus dashpot, never pulling (N).
    pub load: f64,
}

/// Everything about one ball at one instant.
#[derive(Debug, Clone, Copy)]
pub(super) struct BallEval {
    pub cos_theta: f64,
    pub sin_theta: f64,
    pub inner: ContactEval,
    pub outer: ContactEval,
    /// `B - M`, `M` the midpoint of the two curvature centres (m).
    pub restraint_offset: [f64; 2],
    /// `B'`, `(rho, z)` (m/s).
    pub velocity: [f64; 2],
    /// The restraint's pull on `M` (spring plus dashpot), `(rho, z)` (N):
    /// the ball gets minus this, each ring half of it.
    pub restraint_force: [f64; 2],
    /// The ball centre's distance from the orbit centre `O`, `d_m/2 + u`
    /// (m): the radius of its orbit, the cage turning about `O`. The orbit's
    /// kinetic energy `1/2 m (d_m/2 + u)^2 omega_c^2` makes the centrifugal
    /// force `m omega_c^2` times this (docs/ball-resolved-model.md section 4).
    pub orbit_radius: f64,
    /// `m omega_c^2` (N/m) at this instant.
    pub centrifugal_rate: f64,
}

impl BallEval {
    /// The force on the ball, `(rho, z)` (N), the centrifugal force
    /// `m omega_c^2` times the orbit radius included.
    #[inline]
    pub fn ball_force(&self) -> [f64; 2] {
        let (i, o, r) = (&self.inner, &self.outer, &self.restraint_force);
        [
            -i.load * i.n[0] - o.load * o.n[0] - r[0] + self.centrifugal_rate * self.orbit_radius,
            -i.load * i.n[1] - o.load * o.n[1] - r[1],
        ]
    }

    /// The force on the inner ring in the ball's plane, `(rho, z)` (N).
    #[inline]
    pub fn inner_ring_force(&self) -> [f64; 2] {
        let (i, r) = (&self.inner, &self.restraint_force);
        [i.load * i.n[0] + 0.5 * r[0], i.load * i.n[1] + 0.5 * r[1]]
    }

    /// The radial force on the outer ring (N); its axial part goes to ground.
    #[inline]
    pub fn outer_ring_force(&self) -> f64 {
        self.outer.load * self.outer.n[0] + 0.5 * self.restraint_force[0]
    }
}

/// `K delta^1.5`, and with a dashpot `damping delta^(1/4)` acting on the
/// rate of approach `rate` (m/s), clamped so a contact never pulls.
#[inline]
fn contact(
    d: [f64; 2],
    d_rate: [f64; 2],
    reach: f64,
    clearance: f64,
    stiffness: f64,
    damping: f64,
) -> ContactEval {
    // Plain sqrt, not hypot: these are millimetres, far from overflow.
    let distance = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let inverse = 1.0 / distance;
    let n = [d[0] * inverse, d[1] * inverse];
    let deflection = distance - reach - clearance;
    if deflection <= 0.0 {
        return ContactEval {
            n,
            deflection,
            distance,
            load: 0.0,
        };
    }
    let elastic = hertz_load(stiffness, deflection);
    let load = if damping > 0.0 {
        let rate = n[0] * d_rate[0] + n[1] * d_rate[1];
        (elastic + damping * deflection.sqrt().sqrt() * rate).max(0.0)
    } else {
        elastic
    };
    ContactEval {
        n,
        deflection,
        distance,
        load,
    }
}

/// The derivatives of a contact's force on the ball, `-Q n`, by the ball
/// centre's position and velocity, added to `stiffness` and `damping`
/// (N/m, N s/m): `-(dQ/d delta) n n^T - Q (I - n n^T) / |B - C|` and
/// `-c delta^(1/4) n n^T`. The dashpot's dependence on the deflection and
/// on the direction are left out: the integrator's matrix need not be the
/// exact Jacobian (`crate::integrate::rosenbrock`).
#[inline]
fn add_contact_derivatives(
    c: &ContactEval,
    contact_stiffness: f64,
    contact_damping: f64,
    stiffness: &mut [[f64; 2]; 2],
    damping: &mut [[f64; 2]; 2],
) {
    if c.load <= 0.0 {
        return;
    }
    let root = c.deflection.sqrt();
    let rate = 1.5 * contact_stiffness * root;
    let transverse = c.load / c.distance;
    let dashpot = contact_damping * root.sqrt();
    for i in 0..2 {
        for j in 0..2 {
            let nn = c.n[i] * c.n[j];
            let identity = if i == j { 1.0 } else { 0.0 };
            stiffness[i][j] -= rate * nn + transverse * (identity - nn);
            damping[i][j] -= dashpot * nn;
        }
    }
}

impl BallResolvedModel {
    pub fn new(case: &Case, options: BallResolvedOptions) -> Self {
        assert!(
            case.defects.len() <= MAX_DEFECTS,
            "Case::validate admits at most {MAX_DEFECTS} defects"
        );
        let g = &case.geometry;
        let motion = case.shaft_motion();
        let shaft_speed = motion.reference_speed();
        let frequencies = FaultFrequencies::new(g, shaft_speed);
        let spin_rate = 2.0 * std::f64::consts::PI * frequencies.bsf;
        let ball_spacing = 2.0 * std::f64::consts::PI / g.ball_count as f64;
        let stiffness = ContactStiffness::new(g);
        let d = g.ball_diameter;
        let ball_mass = options.ball_density * std::f64::consts::PI * d * d * d / 6.0;
        let orbit = Orbit::of_case(case, shaft_speed);
        let cage = cage_speed(g, shaft_speed);
        let start_cage = if motion.is_constant() {
            cage
        } else {
            cage_speed(g, motion.speed(0.0))
        };
        let start_cage = match &orbit.slip {
            None => start_cage,
            Some(_) => start_cage * orbit.cage_rate(0.0),
        };
        let zeta = options.contact_damping_ratio;
        let restraint_omega = 2.0 * std::f64::consts::PI * options.restraint_frequency;
        Self {
            ball_count: g.ball_count,
            orbit,
            spacing_cos: ball_spacing.cos(),
            spacing_sin: ball_spacing.sin(),
            pitch_radius: g.pitch_diameter / 2.0,
            inner_reach: (g.inner_groove_ratio - 0.5) * d,
            outer_reach: (g.outer_groove_ratio - 0.5) * d,
            outer_centre: -(g.outer_groove_ratio - 0.5) * d + g.diametral_clearance / 2.0,
            inner_stiffness: stiffness.inner,
            outer_stiffness: stiffness.outer,
            inner_damping: 2.0 * zeta * (1.5 * stiffness.inner * ball_mass).sqrt(),
            outer_damping: 2.0 * zeta * (1.5 * stiffness.outer * ball_mass).sqrt(),
            ball_mass,
            // At t = 0, where the statics hold.
            centrifugal_rate: ball_mass * start_cage * start_cage,
            restraint_stiffness: ball_mass * restraint_omega * restraint_omega,
            restraint_damping: 2.0 * options.restraint_damping_ratio * ball_mass * restraint_omega,
            defects: case
                .defects
                .iter()
                .map(|d| ResolvedDefect::new(*d, g, spin_rate))
                .collect(),
            surface: case.surface.clone(),
            profiles: SurfaceProfiles::new(&case.surface, g.ball_count),
            spin_rate,
            supports: SupportEquations::new(case),
            options,
            orbit_centre: [0.0; 2],
            rigid: RigidRingModel::new(case),
            motion,
        }
    }

    pub fn ball_count(&self) -> usize {
        self.ball_count
    }

    /// The same model with the cage turning about `centre` (m). The balls'
    /// radial coordinates `u_j` are then measured from it. Static results
    /// do not depend on it (every static force depends on relative
    /// positions only), but the orbit does: about any other point than the
    /// outer ring's centre, a ball would have to move in and out once per
    /// revolution to follow the rings.
    pub fn with_orbit_centre(self, centre: [f64; 2]) -> Self {
        Self {
            orbit_centre: centre,
            ..self
        }
    }

    /// The point the cage turns about (m).
    pub fn orbit_centre(&self) -> [f64; 2] {
        self.orbit_centre
    }

    /// Coordinates of the state: the six ring and resonator coordinates of
    /// docs/model.md, then `w_j = B_j - M_j` (radial, axial) of every ball.
    pub fn position_count(&self) -> usize {
        DOF + 2 * self.ball_count
    }

    /// Ball mass `m = rho pi D^3 / 6` (kg).
    pub fn ball_mass(&self) -> f64 {
        self.ball_mass
    }

    /// `m omega_c^2 d_m / 2` (N): a ball's centrifugal force on the pitch
    /// circle.
    pub fn centrifugal_force(&self) -> f64 {
        self.centrifugal_rate * self.pitch_radius
    }

    pub fn options(&self) -> &BallResolvedOptions {
        &self.options
    }

    pub fn defects(&self) -> &[ResolvedDefect] {
        &self.defects
    }

    pub fn shaft_speed(&self) -> f64 {
        self.orbit.shaft_speed
    }

    pub fn cage_speed(&self) -> f64 {
        self.orbit.cage_speed
    }

    /// `2 pi / Z` (rad).
    pub fn ball_spacing(&self) -> f64 {
        self.orbit.ball_spacing
    }

    /// `theta_j(t) = theta_0 + 2 pi j / Z + omega_c t`, slipping as
    /// docs/model.md section 11 has it.
    pub fn ball_angle(&self, ball: usize, t: f64) -> f64 {
        self.orbit.ball_angle(ball, t)
    }

    /// How its balls and inner ring turn, for the defect event times.
    pub fn orbit(&self) -> &Orbit {
        &self.orbit
    }

    /// How the shaft turns.
    pub fn motion(&self) -> &ShaftMotion {
        &self.motion
    }

    /// The kinematic time `tau` of time `t` and the cage's speed `omega_c`
    /// then (rad/s), a slipping cage's (section 11) included. The terms of
    /// the cage's angular acceleration are left out (docs/model.md section
    /// 10), and so is a jittering ball's own rate in its pocket.
    #[inline]
    fn kinematics_at(&self, t: f64) -> (f64, f64) {
        let (tau, omega) = match &self.motion {
            ShaftMotion::Constant { .. } => (t, self.orbit.cage_speed),
            motion => (
                motion.kinematic_time(t),
                self.orbit.cage_speed * motion.speed(t) / self.orbit.shaft_speed,
            ),
        };
        match &self.orbit.slip {
            None => (tau, omega),
            Some(slip) => (tau, omega * slip.cage_rate(tau)),
        }
    }

    /// The unbalance force on the shaft at time `t` (N), as the rigid-ring
    /// model's.
    #[inline]
    fn unbalance_force(&self, t: f64) -> Option<[f64; 2]> {
        self.surface
            .unbalance_force_turning(&self.motion, t, self.orbit.shaft_speed)
    }

    /// Visits every ball at time `t` for the state's positions `pos(k)` and
    /// velocities `vel(k)` (index as [`Self::position_count`]: rings
    /// absolute, balls as offsets `w_j` from their midpoints); with
    /// `with_defects` false the defect clearances are left out.
    #[inline]
    pub(super) fn for_each_ball(
        &self,
        t: f64,
        pos: impl Fn(usize) -> f64,
        vel: impl Fn(usize) -> f64,
        with_defects: bool,
        mut visit: impl FnMut(usize, &BallEval),
    ) {
        // Ring positions from the orbit centre: the balls' radial
        // coordinates are measured from it.
        let [o_x, o_y] = self.orbit_centre;
        let (x_s, y_s, z_s) = (pos(SHAFT_X) - o_x, pos(SHAFT_Y) - o_y, pos(SHAFT_Z));
        let (x_p, y_p) = (pos(PEDESTAL_X) - o_x, pos(PEDESTAL_Y) - o_y);
        let (vx_s, vy_s, vz_s) = (vel(SHAFT_X), vel(SHAFT_Y), vel(SHAFT_Z));
        let (vx_p, vy_p) = (vel(PEDESTAL_X), vel(PEDESTAL_Y));
        // The kinematics at the kinematic time, the orbit's rate at `t`.
        let (tau, omega) = self.kinematics_at(t);
        let centrifugal_rate = match self.motion {
            ShaftMotion::Constant { .. } if self.orbit.slip.is_none() => self.centrifugal_rate,
            _ => self.ball_mass * omega * omega,
        };
        let theta_first = self.orbit.cage_angle(tau);
        let mut touched = [(usize::MAX, 0.0, 0.0); MAX_DEFECTS];
        if with_defects {
            for (slot, defect) in touched.iter_mut().zip(&self.defects) {
                let (ball, theta) = defect.candidate_ball(
                    theta_first,
                    self.orbit.ball_spacing,
                    self.ball_count,
                    tau,
                    self.orbit.shaft_speed,
                );
                // A ball off its even place is where its jitter has it.
                let theta = if self.orbit.has_jitter() {
                    self.ball_angle(ball, tau)
                } else {
                    theta
                };
                let c = defect.raceway_clearances(ball, theta, tau, self.orbit.shaft_speed);
                *slot = (ball, c.inner, c.outer);
            }
        }
        let touched = &touched[..if with_defects { self.defects.len() } else { 0 }];
        for (ball, (c, s)) in self.directions(tau).enumerate() {
            // The rings' displacements projected on the ball's radial
            // direction, and their rates: the direction turns with the
            // orbit, hence the omega_c terms.
            let proj_s = x_s * c + y_s * s;
            let proj_p = x_p * c + y_p * s;
            let rate_s = vx_s * c + vy_s * s + omega * (y_s * c - x_s * s);
            let rate_p = vx_p * c + vy_p * s + omega * (y_p * c - x_p * s);
            let inner_rho = self.inner_reach + proj_s;
            let outer_rho = self.outer_centre + proj_p;
            let k = ball_index(ball);
            let offset = [pos(k), pos(k + 1)];
            let offset_rate = [vel(k), vel(k + 1)];
            let u = 0.5 * (inner_rho + outer_rho) + offset[0];
            let z = 0.5 * z_s + offset[1];
            let du = 0.5 * (rate_s + rate_p) + offset_rate[0];
            let dz = 0.5 * vz_s + offset_rate[1];
            let (mut lambda_i, mut lambda_o) = (0.0, 0.0);
            if with_defects && !self.surface.waviness.is_empty() {
                let theta = self.ball_angle(ball, tau);
                let wavy = match &self.profiles {
                    Some(profiles) => profiles.raceway_clearances(
                        ball,
                        theta,
                        tau,
                        self.orbit.shaft_speed,
                        self.spin_rate,
                    ),
                    None => self.surface.raceway_clearances(
                        ball,
                        theta,
                        tau,
                        self.orbit.shaft_speed,
                        self.spin_rate,
                    ),
                };
                lambda_i = wavy.inner;
                lambda_o = wavy.outer;
            }
            for &(touched_ball, inner, outer) in touched {
                if touched_ball == ball {
                    lambda_i += inner;
                    lambda_o += outer;
                }
            }
            let inner = contact(
                [u - inner_rho, z - z_s],
                [du - rate_s, dz - vz_s],
                self.inner_reach,
                lambda_i,
                self.inner_stiffness,
                self.inner_damping,
            );
            let outer = contact(
                [u - outer_rho, z],
                [du - rate_p, dz],
                self.outer_reach,
                lambda_o,
                self.outer_stiffness,
                self.outer_damping,
            );
            let restraint_force = [
                self.restraint_stiffness * offset[0] + self.restraint_damping * offset_rate[0],
                self.restraint_stiffness * offset[1] + self.restraint_damping * offset_rate[1],
            ];
            visit(
                ball,
                &BallEval {
                    cos_theta: c,
                    sin_theta: s,
                    inner,
                    outer,
                    restraint_offset: offset,
                    velocity: [du, dz],
                    restraint_force,
                    orbit_radius: self.pitch_radius + u,
                    centrifugal_rate,
                },
            );
        }
    }

    /// `(cos theta_j, sin theta_j)` of every ball at time `t`: one
    /// `sin_cos`, then a fixed rotation per ball, as the rigid-ring model;
    /// a ball that jitters (section 11) is turned on by its offset.
    #[inline]
    fn directions(&self, t: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (mut sin_theta, mut cos_theta) = self.orbit.cage_angle(t).sin_cos();
        let (spacing_cos, spacing_sin) = (self.spacing_cos, self.spacing_sin);
        let jitter = self.orbit.slip.as_deref().filter(|s| s.has_jitter());
        (0..self.ball_count).map(move |ball| {
            let current = (cos_theta, sin_theta);
            let next_cos = cos_theta * spacing_cos - sin_theta * spacing_sin;
            sin_theta = sin_theta * spacing_cos + cos_theta * spacing_sin;
            cos_theta = next_cos;
            match jitter {
                None => current,
                Some(slip) => {
                    let offset = slip.ball_offset(ball, t);
                    // A jitter is a small angle.
                    let (s, c) = if offset.abs() <= crate::fastmath::SMALL_ANGLE {
                        crate::fastmath::small_angle_sin_cos(offset)
                    } else {
                        crate::fastmath::sin_cos(offset)
                    };
                    let (cos_b, sin_b) = current;
                    (cos_b * c - sin_b * s, sin_b * c + cos_b * s)
                }
            }
        })
    }

    /// Accelerations of every coordinate at time `t`: the six ring and
    /// resonator ones are returned, the balls' `w_j'' = B_j'' - M_j''`
    /// written to `ball_accelerations` when given (length `2 Z`).
    #[inline]
    pub fn accelerations(
        &self,
        t: f64,
        pos: impl Fn(usize) -> f64,
        vel: impl Fn(usize) -> f64,
        mut ball_accelerations: Option<&mut [f64]>,
    ) -> [f64; DOF] {
        let mut shaft = [0.0; 3];
        let mut pedestal = [0.0; 2];
        let inverse_mass = 1.0 / self.ball_mass;
        self.for_each_ball(t, &pos, &vel, true, |ball, b| {
            let inner = b.inner_ring_force();
            shaft[0] += inner[0] * b.cos_theta;
            shaft[1] += inner[0] * b.sin_theta;
            shaft[2] += inner[1];
            let outer = b.outer_ring_force();
            pedestal[0] += outer * b.cos_theta;
            pedestal[1] += outer * b.sin_theta;
            if let Some(a) = ball_accelerations.as_deref_mut() {
                let f = b.ball_force();
                a[2 * ball] = f[0] * inverse_mass;
                a[2 * ball + 1] = f[1] * inverse_mass;
            }
        });
        // The unbalance pulls on the shaft alone (section 9).
        if let Some([ux, uy]) = self.unbalance_force(t) {
            shaft[0] += ux;
            shaft[1] += uy;
        }
        let q: [f64; DOF] = std::array::from_fn(&pos);
        let v: [f64; DOF] = std::array::from_fn(&vel);
        let a = self
            .supports
            .accelerations(&RingForces { shaft, pedestal }, &q, &v);
        if let Some(balls) = ball_accelerations {
            self.subtract_midpoint_accelerations(t, &q, &v, &a, balls);
        }
        a
    }

    /// Each ball's stiff block at time `t`: the derivatives of its
    /// acceleration `w_j''` by its own `w_j` and `w_j'`, rings held (its
    /// contacts, restraint and centrifugal force; the rings' reaction
    /// through `M_j''` is left out), into `blocks` (length `Z`).
    pub fn ball_blocks(
        &self,
        t: f64,
        pos: impl Fn(usize) -> f64,
        vel: impl Fn(usize) -> f64,
        blocks: &mut [StiffBlock],
    ) {
        let inverse_mass = 1.0 / self.ball_mass;
        self.for_each_ball(t, &pos, &vel, true, |ball, b| {
            let r = -self.restraint_stiffness;
            let mut stiffness = [[r + b.centrifugal_rate, 0.0], [0.0, r]];
            let d = -self.restraint_damping;
            let mut damping = [[d, 0.0], [0.0, d]];
            add_contact_derivatives(
                &b.inner,
                self.inner_stiffness,
                self.inner_damping,
                &mut stiffness,
                &mut damping,
            );
            add_contact_derivatives(
                &b.outer,
                self.outer_stiffness,
                self.outer_damping,
                &mut stiffness,
                &mut damping,
            );
            let scale = |m: [[f64; 2]; 2]| m.map(|row| row.map(|v| v * inverse_mass));
            blocks[ball] = StiffBlock {
                stiffness: scale(stiffness),
                damping: scale(damping),
            };
        });
    }

    /// Turns the balls' accelerations `B''` into `w'' = B'' - M''`, with
    /// `M''` the midpoint's acceleration for ring positions `q`, velocities
    /// `v` and accelerations `a`: the second derivative of the projections
    /// `x cos theta + y sin theta` on the turning radial direction.
    #[inline]
    fn subtract_midpoint_accelerations(
        &self,
        t: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
        a: &[f64; DOF],
        balls: &mut [f64],
    ) {
        let [o_x, o_y] = self.orbit_centre;
        let (tau, omega) = self.kinematics_at(t);
        // Sums of the two rings' coordinates: M is their mean.
        let x = q[SHAFT_X] + q[PEDESTAL_X] - 2.0 * o_x;
        let y = q[SHAFT_Y] + q[PEDESTAL_Y] - 2.0 * o_y;
        let (vx, vy) = (v[SHAFT_X] + v[PEDESTAL_X], v[SHAFT_Y] + v[PEDESTAL_Y]);
        let (ax, ay) = (a[SHAFT_X] + a[PEDESTAL_X], a[SHAFT_Y] + a[PEDESTAL_Y]);
        for (ball, (c, s)) in self.directions(tau).enumerate() {
            let radial =
                ax * c + ay * s + 2.0 * omega * (vy * c - vx * s) - omega * omega * (x * c + y * s);
            balls[2 * ball] -= 0.5 * radial;
            balls[2 * ball + 1] -= 0.5 * a[SHAFT_Z];
        }
    }
}
