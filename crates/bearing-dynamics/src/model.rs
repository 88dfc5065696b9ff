//! The rigid-ring 6-DOF equations of motion, MODEL.md sections 3 and 5.
//!
//! Balls are massless springs between two rigid rings: each one's load
//! follows from the rings' relative displacement, its orbital angle and any
//! defect clearance it meets, so the whole bearing reduces to three contact
//! force components on the inner ring. The shaft, the pedestal (outer ring)
//! and a resonator on the pedestal carry the dynamics.
//!
//! Everything a right-hand-side evaluation needs is resolved once in
//! [`RigidRingModel::new`]; the evaluation itself allocates nothing and
//! takes one sine and cosine, of the cage angle. [`RigidRingModel::contact_forces`]
//! is the hot path and is written for the vectoriser: the relative
//! displacement is turned into ball 0's frame once, every ball then needs
//! only its fixed offset angle's cosine and sine (a table), and a ball out of
//! contact contributes `max(delta, 0) = 0` instead of taking a branch. The
//! plain per-ball walk of section 3 ([`RigidRingModel::ball_loads`], the
//! static Jacobian) is kept beside it and the tests hold the two together.

use crate::case::{Case, Support};
use crate::contact::ContactStiffness;
use crate::defect::ResolvedDefect;
use crate::kinematics::{FaultFrequencies, Orbit, cage_speed};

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

/// Balls evaluated together by the contact kernel; ball tables are padded
/// to a multiple of it with weightless balls. Four: one AVX2 register
/// (two SSE2 ones in the baseline build). Against two, paper-6307-ball's
/// eight balls run 12 % faster in the AVX2 loop; cwru-6205-outer's nine
/// take three padding balls instead of one, and run as fast.
const LANES: usize = 4;

/// [`LANES`] balls' offsets from ball 0 in the cage, `cos(2 pi j / Z)` and
/// `sin(2 pi j / Z)`, with weight 1 for a real ball and 0 for padding: one
/// block is one pass of the contact kernel, with no slice bounds to check.
#[derive(Debug, Clone, PartialEq)]
struct BallBlock {
    offset_cos: [f64; LANES],
    offset_sin: [f64; LANES],
    weight: [f64; LANES],
}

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
    orbit: Orbit,
    /// `A0`, the curvature-centre distance at first contact.
    a0: f64,
    /// `A0 - P_d / 2`, the radial curvature-centre distance of a centred ring.
    radial_offset: f64,
    /// `K_n` (N/m^1.5).
    stiffness: f64,
    /// The balls' offsets from ball 0, [`LANES`] balls a block, padded with
    /// weightless balls.
    ball_blocks: Vec<BallBlock>,
    defects: Vec<ResolvedDefect>,
    support: Support,
    /// `1 / m_s`, `1 / m_p`, `1 / m_r`: the equations of motion multiply.
    inverse_masses: [f64; 3],
    radial_load: f64,
    axial_load: f64,
}

/// What the evaluations of one integrator step share, worked out once at
/// the step's start: whether a defect can hold a ball during the step, and
/// the cage angle's sine and cosine at its start. An evaluation later in
/// the step turns that sine and cosine by the small angle the cage has
/// moved since, instead of taking a sine and cosine of its own (a fifth of
/// an evaluation's work).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepContext {
    /// False where every defect is known to be empty.
    with_defects: bool,
    /// The step's start (s) and ball 0's angle's sine and cosine there.
    time: f64,
    sin_cage: f64,
    cos_cage: f64,
}

/// The relative displacement in ball 0's frame: `p` along ball 0's
/// direction, `q` across it, `dz` axial (m).
struct BallFrame {
    p: f64,
    q: f64,
    dz: f64,
}

/// Sums over balls of `Q cos(alpha) cos(phi_j)`, `Q cos(alpha) sin(phi_j)`
/// and `Q / A` (ball `j` at `phi_j` from ball 0).
#[derive(Debug, Clone, Copy, Default)]
struct ForceSums {
    along: f64,
    across: f64,
    axial: f64,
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
        let real = |j: usize| j < geometry.ball_count;
        let offset = |j: usize| ball_spacing * j as f64;
        let block = |first: usize| BallBlock {
            offset_cos: std::array::from_fn(|lane| {
                let j = first + lane;
                if real(j) { offset(j).cos() } else { 0.0 }
            }),
            offset_sin: std::array::from_fn(|lane| {
                let j = first + lane;
                if real(j) { offset(j).sin() } else { 0.0 }
            }),
            weight: std::array::from_fn(|lane| if real(first + lane) { 1.0 } else { 0.0 }),
        };
        Self {
            ball_count: geometry.ball_count,
            orbit: Orbit {
                first_ball_angle: case.cage_angle,
                cage_speed: cage_speed(geometry, shaft_speed),
                ball_spacing,
                shaft_speed,
            },
            a0,
            radial_offset: a0 - geometry.diametral_clearance / 2.0,
            stiffness: ContactStiffness::new(geometry).combined,
            ball_blocks: (0..geometry.ball_count.div_ceil(LANES))
                .map(|b| block(b * LANES))
                .collect(),
            defects: case
                .defects
                .iter()
                .map(|d| ResolvedDefect::new(*d, geometry, spin_rate))
                .collect(),
            support: case.support,
            inverse_masses: [
                1.0 / case.support.shaft_mass,
                1.0 / case.support.pedestal_mass,
                1.0 / case.support.resonator_mass,
            ],
            radial_load: case.operating.radial_load,
            axial_load: case.operating.axial_load,
        }
    }

    /// The same model with `K_n` multiplied by `factor`: for stability
    /// estimates of a stiffer contact.
    pub fn with_contact_stiffness_scaled(&self, factor: f64) -> Self {
        Self {
            stiffness: self.stiffness * factor,
            ..self.clone()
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
        self.orbit.shaft_speed
    }

    pub fn cage_speed(&self) -> f64 {
        self.orbit.cage_speed
    }

    /// `2 pi / Z` (rad).
    pub fn ball_spacing(&self) -> f64 {
        self.orbit.ball_spacing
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
        self.orbit.ball_angle(ball, t)
    }

    /// How its balls and inner ring turn, for the defect event times.
    pub fn orbit(&self) -> Orbit {
        self.orbit
    }

    /// The [`StepContext`] of a step starting at `t`; `with_defects` false
    /// for a step throughout which every defect is empty.
    pub fn step_context(&self, t: f64, with_defects: bool) -> StepContext {
        let (sin_cage, cos_cage) = crate::fastmath::sin_cos(self.ball_angle(0, t));
        StepContext {
            with_defects,
            time: t,
            sin_cage,
            cos_cage,
        }
    }

    /// Ball 0's angle's sine and cosine at time `t`, turned from the ones at
    /// the start of `step` (MODEL.md's `theta_j` is linear in `t`, so the
    /// turn is `omega_c (t - t_start)`); a full sine and cosine if the turn
    /// is too large for the short series.
    #[inline(always)]
    fn cage_sin_cos(&self, step: &StepContext, t: f64) -> (f64, f64) {
        let turn = self.orbit.cage_speed * (t - step.time);
        if turn.abs() > crate::fastmath::SMALL_ANGLE || turn.is_nan() {
            return crate::fastmath::sin_cos(self.ball_angle(0, t));
        }
        let (sin_turn, cos_turn) = crate::fastmath::small_angle_sin_cos(turn);
        (
            step.sin_cage * cos_turn + step.cos_cage * sin_turn,
            step.cos_cage * cos_turn - step.sin_cage * sin_turn,
        )
    }

    /// The balls that sit in a defect at time `t` with ball 0 at
    /// `theta_first`, and their clearances; at most one ball per defect.
    #[inline]
    fn touched_balls(&self, theta_first: f64, t: f64) -> ([(usize, f64); MAX_DEFECTS], usize) {
        let mut touched = [(usize::MAX, 0.0); MAX_DEFECTS];
        let mut count = 0;
        for defect in &self.defects {
            if let Some(contact) = self.touching(defect, theta_first, t) {
                touched[count] = contact;
                count += 1;
            }
        }
        (touched, count)
    }

    /// Whether any ball is in any defect at time `t`.
    pub fn any_ball_in_a_defect(&self, t: f64) -> bool {
        self.touched_balls(self.ball_angle(0, t), t).1 > 0
    }

    /// Visits every ball's contact geometry at time `t` for the relative
    /// displacement `(dx, dy, dz)`; with `with_defects` false the defect
    /// clearances are left out (the healthy bearing of the static start).
    /// The plain reading of section 3, one ball after the other.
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
        let (touched, touched_count) = if with_defects {
            self.touched_balls(theta_first, t)
        } else {
            ([(usize::MAX, 0.0); MAX_DEFECTS], 0)
        };
        let touched = &touched[..touched_count];
        for ball in 0..self.ball_count {
            let theta = self.ball_angle(ball, t);
            let (sin_theta, cos_theta) = theta.sin_cos();
            let radial = self.radial_offset + dx * cos_theta + dy * sin_theta;
            let distance = (radial * radial + dz * dz).sqrt();
            let clearance: f64 = touched
                .iter()
                .filter(|(touched_ball, _)| *touched_ball == ball)
                .map(|(_, lambda)| lambda)
                .sum();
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
        }
    }

    /// Contact forces on the inner ring, MODEL.md section 3.
    ///
    /// With ball 0 at angle `theta_0` and ball `j` at `theta_0 + phi_j`, the
    /// radial distance is `A_r = A0 - P_d/2 + p cos(phi_j) + q sin(phi_j)`
    /// with `p = dx cos(theta_0) + dy sin(theta_0)` and
    /// `q = dy cos(theta_0) - dx sin(theta_0)`, and the force sums turn back
    /// by `theta_0` at the end: one sine and cosine per evaluation, and a
    /// loop over balls with nothing but arithmetic in it. The loop sees the
    /// healthy bearing; a ball in a defect then has its healthy contribution
    /// swapped for the one with its clearance, which most evaluations never
    /// need. `t` lies in the integrator step `step` (its start or later).
    #[inline(always)]
    pub fn contact_forces(&self, step: &StepContext, t: f64, relative: [f64; 3]) -> ContactForces {
        self.contact_forces_with::<false>(step, t, relative)
    }

    /// [`Self::contact_forces`]; `AVX2` true runs the kernel as written out
    /// for AVX2 ([`Self::healthy_sums_avx2`], with the same results), and
    /// must be true only where the processor has AVX2 and FMA.
    #[inline(always)]
    pub fn contact_forces_with<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        relative: [f64; 3],
    ) -> ContactForces {
        let [dx, dy, dz] = relative;
        let (sin_first, cos_first) = self.cage_sin_cos(step, t);
        let frame = BallFrame {
            p: dx * cos_first + dy * sin_first,
            q: dy * cos_first - dx * sin_first,
            dz,
        };
        let mut sums = self.healthy_sums_with::<AVX2>(&frame);
        if step.with_defects {
            let theta_first = self.ball_angle(0, t);
            for (index, defect) in self.defects.iter().enumerate() {
                let Some((ball, lambda)) = self.touching(defect, theta_first, t) else {
                    continue;
                };
                // Clearance that earlier defects already gave this ball, so
                // two defects on one ball add up exactly.
                let earlier: f64 = self.defects[..index]
                    .iter()
                    .filter_map(|d| self.touching(d, theta_first, t))
                    .filter(|(b, _)| *b == ball)
                    .map(|(_, l)| l)
                    .sum();
                let before = self.ball_sums(ball, &frame, earlier);
                let after = self.ball_sums(ball, &frame, earlier + lambda);
                sums.along += after.along - before.along;
                sums.across += after.across - before.across;
                sums.axial += after.axial - before.axial;
            }
        }
        ContactForces {
            fx: -(sums.along * cos_first - sums.across * sin_first),
            fy: -(sums.along * sin_first + sums.across * cos_first),
            fz: -sums.axial * dz,
        }
    }

    #[inline(always)]
    fn touching(&self, defect: &ResolvedDefect, theta_first: f64, t: f64) -> Option<(usize, f64)> {
        defect.touching_ball(
            theta_first,
            self.orbit.ball_spacing,
            self.ball_count,
            t,
            self.orbit.shaft_speed,
        )
    }

    /// One ball's share of [`ForceSums`] with clearance `clearance`.
    #[inline]
    fn ball_sums(&self, ball: usize, frame: &BallFrame, clearance: f64) -> ForceSums {
        let block = &self.ball_blocks[ball / LANES];
        let (offset_cos, offset_sin) = (
            block.offset_cos[ball % LANES],
            block.offset_sin[ball % LANES],
        );
        let radial = self.radial_offset + frame.p * offset_cos + frame.q * offset_sin;
        let distance = (radial * radial + frame.dz * frame.dz).sqrt();
        let deflection = (distance - self.a0 - clearance).max(0.0);
        let per_distance = self.stiffness * deflection * deflection.sqrt() / distance;
        ForceSums {
            along: per_distance * radial * offset_cos,
            across: per_distance * radial * offset_sin,
            axial: per_distance,
        }
    }

    /// The force sums of the healthy bearing, every ball at once.
    #[inline(always)]
    fn healthy_sums(&self, frame: &BallFrame) -> ForceSums {
        let (mut along, mut across, mut axial) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for BallBlock {
            offset_cos,
            offset_sin,
            weight,
        } in &self.ball_blocks
        {
            for lane in 0..LANES {
                let radial =
                    self.radial_offset + frame.p * offset_cos[lane] + frame.q * offset_sin[lane];
                // Plain sqrt, not hypot: A_r and dz are millimetres, far
                // from overflow, and hypot costs several times as much.
                let distance = (radial * radial + frame.dz * frame.dz).sqrt();
                let deflection = (distance - self.a0).max(0.0);
                let load = weight[lane] * self.stiffness * deflection * deflection.sqrt();
                // Q cos(alpha) = Q A_r / A, Q sin(alpha) = Q A_a / A.
                let per_distance = load / distance;
                let radial_load = per_distance * radial;
                along[lane] += radial_load * offset_cos[lane];
                across[lane] += radial_load * offset_sin[lane];
                axial[lane] += per_distance;
            }
        }
        ForceSums {
            along: along.iter().sum(),
            across: across.iter().sum(),
            axial: axial.iter().sum(),
        }
    }

    /// [`Self::healthy_sums`] with the grooves aligned (`dz = 0`, no axial
    /// load): `A = A_r > 0`, `alpha = 0`, one square root per ball and no
    /// division.
    #[inline(always)]
    fn healthy_sums_aligned(&self, frame: &BallFrame) -> ForceSums {
        let (mut along, mut across) = ([0.0; LANES], [0.0; LANES]);
        for BallBlock {
            offset_cos,
            offset_sin,
            weight,
        } in &self.ball_blocks
        {
            for lane in 0..LANES {
                let radial =
                    self.radial_offset + frame.p * offset_cos[lane] + frame.q * offset_sin[lane];
                let deflection = (radial - self.a0).max(0.0);
                let load = weight[lane] * self.stiffness * deflection * deflection.sqrt();
                along[lane] += load * offset_cos[lane];
                across[lane] += load * offset_sin[lane];
            }
        }
        ForceSums {
            along: along.iter().sum(),
            across: across.iter().sum(),
            axial: 0.0,
        }
    }

    /// [`Self::healthy_sums`], or [`Self::healthy_sums_aligned`] with the
    /// grooves aligned; `AVX2` as in [`Self::contact_forces_with`].
    #[inline(always)]
    fn healthy_sums_with<const AVX2: bool>(&self, frame: &BallFrame) -> ForceSums {
        #[cfg(target_arch = "x86_64")]
        if AVX2 {
            // The frame goes in as numbers, not by reference: by reference
            // it went through the stack, and the kernel's loads of it
            // waited on stores they could not be forwarded from (6 % of
            // paper-6307-ball's time).
            // SAFETY: `AVX2` is true only on a processor with AVX2 and FMA
            // (the contract of `contact_forces_with`).
            return unsafe {
                if frame.dz == 0.0 {
                    self.healthy_sums_aligned_avx2(frame.p, frame.q)
                } else {
                    self.healthy_sums_avx2(frame.p, frame.q, frame.dz)
                }
            };
        }
        if frame.dz == 0.0 {
            self.healthy_sums_aligned(frame)
        } else {
            self.healthy_sums(frame)
        }
    }

    /// [`Self::healthy_sums`] in AVX2 registers, one block of balls a
    /// register. Operation for operation the portable kernel (each lane's
    /// sums over the blocks, then the lanes added in order; nothing fused),
    /// so the results are the same bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn healthy_sums_avx2(&self, p: f64, q: f64, dz: f64) -> ForceSums {
        use std::arch::x86_64::*;
        let kernel = Avx2Kernel::new(self, p, q);
        let dz_squared = _mm256_set1_pd(dz * dz);
        let zero = _mm256_setzero_pd();
        let (mut along, mut across, mut axial) = (zero, zero, zero);
        for block in &self.ball_blocks {
            let balls = Avx2Block::load(block, kernel.stiffness);
            let radial = kernel.radial(&balls);
            let distance = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(radial, radial), dz_squared));
            let load = kernel.load(distance, &balls);
            let per_distance = _mm256_div_pd(load, distance);
            let radial_load = _mm256_mul_pd(per_distance, radial);
            along = _mm256_add_pd(along, _mm256_mul_pd(radial_load, balls.offset_cos));
            across = _mm256_add_pd(across, _mm256_mul_pd(radial_load, balls.offset_sin));
            axial = _mm256_add_pd(axial, per_distance);
        }
        ForceSums {
            along: lanes_in_order(along),
            across: lanes_in_order(across),
            axial: lanes_in_order(axial),
        }
    }

    /// [`Self::healthy_sums_aligned`] in AVX2 registers, as
    /// [`Self::healthy_sums_avx2`]. Written out because the vectoriser left
    /// this kernel scalar in the integration loop, a square root and a
    /// dozen scalar operations per ball (perf annotate of the loop), while
    /// it vectorised [`Self::healthy_sums`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn healthy_sums_aligned_avx2(&self, p: f64, q: f64) -> ForceSums {
        use std::arch::x86_64::*;
        let kernel = Avx2Kernel::new(self, p, q);
        let zero = _mm256_setzero_pd();
        let (mut along, mut across) = (zero, zero);
        for block in &self.ball_blocks {
            let balls = Avx2Block::load(block, kernel.stiffness);
            let load = kernel.load(kernel.radial(&balls), &balls);
            along = _mm256_add_pd(along, _mm256_mul_pd(load, balls.offset_cos));
            across = _mm256_add_pd(across, _mm256_mul_pd(load, balls.offset_sin));
        }
        ForceSums {
            along: lanes_in_order(along),
            across: lanes_in_order(across),
            axial: 0.0,
        }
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
    /// velocities `v` (absolute, not deviations) at time `t` in the
    /// integrator step `step`.
    #[inline(always)]
    pub fn accelerations(
        &self,
        step: &StepContext,
        t: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
    ) -> [f64; DOF] {
        self.accelerations_with::<false>(step, t, q, v)
    }

    /// [`Self::accelerations`]; `AVX2` as in [`Self::contact_forces_with`].
    #[inline(always)]
    pub fn accelerations_with<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
    ) -> [f64; DOF] {
        let relative = [
            q[SHAFT_X] - q[PEDESTAL_X],
            q[SHAFT_Y] - q[PEDESTAL_Y],
            q[SHAFT_Z],
        ];
        let f = self.contact_forces_with::<AVX2>(step, t, relative);
        let s = &self.support;
        let [shaft, pedestal, resonator] = self.inverse_masses;
        let resonator_spring = s.resonator_damping * (v[PEDESTAL_Y] - v[RESONATOR_Y])
            + s.resonator_stiffness * (q[PEDESTAL_Y] - q[RESONATOR_Y]);
        [
            (f.fx - s.shaft_damping * v[SHAFT_X] - s.shaft_stiffness * q[SHAFT_X]) * shaft,
            (f.fy
                - self.radial_load
                - s.shaft_damping * v[SHAFT_Y]
                - s.shaft_stiffness * q[SHAFT_Y])
                * shaft,
            (f.fz + self.axial_load
                - s.shaft_damping * v[SHAFT_Z]
                - s.shaft_stiffness * q[SHAFT_Z])
                * shaft,
            (-f.fx - s.pedestal_damping * v[PEDESTAL_X] - s.pedestal_stiffness * q[PEDESTAL_X])
                * pedestal,
            (-f.fy
                - s.pedestal_damping * v[PEDESTAL_Y]
                - s.pedestal_stiffness * q[PEDESTAL_Y]
                - resonator_spring)
                * pedestal,
            resonator_spring * resonator,
        ]
    }
}

/// What the AVX2 kernels share: the model's constants and the frame's `p`
/// and `q`, broadcast to the four lanes.
#[cfg(target_arch = "x86_64")]
struct Avx2Kernel {
    radial_offset: std::arch::x86_64::__m256d,
    a0: std::arch::x86_64::__m256d,
    stiffness: std::arch::x86_64::__m256d,
    p: std::arch::x86_64::__m256d,
    q: std::arch::x86_64::__m256d,
}

/// One [`BallBlock`] in AVX2 registers, with `weight K_n`.
#[cfg(target_arch = "x86_64")]
struct Avx2Block {
    offset_cos: std::arch::x86_64::__m256d,
    offset_sin: std::arch::x86_64::__m256d,
    weighted_stiffness: std::arch::x86_64::__m256d,
}

#[cfg(target_arch = "x86_64")]
impl Avx2Kernel {
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn new(model: &RigidRingModel, p: f64, q: f64) -> Self {
        use std::arch::x86_64::*;
        Self {
            radial_offset: _mm256_set1_pd(model.radial_offset),
            a0: _mm256_set1_pd(model.a0),
            stiffness: _mm256_set1_pd(model.stiffness),
            p: _mm256_set1_pd(p),
            q: _mm256_set1_pd(q),
        }
    }

    /// `A_r = A0 - P_d/2 + p cos(phi_j) + q sin(phi_j)`.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn radial(&self, balls: &Avx2Block) -> std::arch::x86_64::__m256d {
        use std::arch::x86_64::*;
        _mm256_add_pd(
            _mm256_add_pd(self.radial_offset, _mm256_mul_pd(self.p, balls.offset_cos)),
            _mm256_mul_pd(self.q, balls.offset_sin),
        )
    }

    /// `weight K_n max(A - A0, 0)^1.5` for the distances `A`.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn load(
        &self,
        distance: std::arch::x86_64::__m256d,
        balls: &Avx2Block,
    ) -> std::arch::x86_64::__m256d {
        use std::arch::x86_64::*;
        let deflection = _mm256_max_pd(_mm256_sub_pd(distance, self.a0), _mm256_setzero_pd());
        _mm256_mul_pd(
            _mm256_mul_pd(balls.weighted_stiffness, deflection),
            _mm256_sqrt_pd(deflection),
        )
    }
}

#[cfg(target_arch = "x86_64")]
impl Avx2Block {
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn load(block: &BallBlock, stiffness: std::arch::x86_64::__m256d) -> Self {
        use std::arch::x86_64::*;
        const { assert!(LANES == 4, "one block of balls is one AVX2 register") };
        // SAFETY: each array holds `LANES` = 4 doubles.
        unsafe {
            Self {
                offset_cos: _mm256_loadu_pd(block.offset_cos.as_ptr()),
                offset_sin: _mm256_loadu_pd(block.offset_sin.as_ptr()),
                weighted_stiffness: _mm256_mul_pd(
                    _mm256_loadu_pd(block.weight.as_ptr()),
                    stiffness,
                ),
            }
        }
    }
}

/// The four lanes of `v` added in order, as the portable kernel adds them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn lanes_in_order(v: std::arch::x86_64::__m256d) -> f64 {
    let mut lanes = [0.0; LANES];
    // SAFETY: four doubles into four.
    unsafe { std::arch::x86_64::_mm256_storeu_pd(lanes.as_mut_ptr(), v) };
    lanes.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The forces of section 3 summed ball by ball, for checking the kernel.
    fn reference_forces(
        model: &RigidRingModel,
        t: f64,
        relative: [f64; 3],
        with_defects: bool,
    ) -> ContactForces {
        let mut forces = ContactForces::default();
        model.for_each_ball(t, relative, with_defects, |_, c| {
            if c.deflection > 0.0 {
                let load = model.stiffness * c.deflection.powf(1.5);
                let cos_alpha = c.radial / c.distance;
                let sin_alpha = relative[2] / c.distance;
                forces.fx -= load * cos_alpha * c.cos_theta;
                forces.fy -= load * cos_alpha * c.sin_theta;
                forces.fz -= load * sin_alpha;
            }
        });
        forces
    }

    #[test]
    fn contact_kernel_matches_the_ball_by_ball_sum() {
        for case in [Case::cwru_6205_outer(), Case::paper_6307_ball()] {
            let model = RigidRingModel::new(&case);
            let statics = crate::statics::solve_static(&model).expect("static start");
            let [xs, ys, zs, xp, yp, _] = statics.positions;
            let mut in_defect = 0;
            for k in 0..20_000 {
                let t = k as f64 * 2.7e-5;
                // Wander around the equilibrium by up to a micron.
                let wobble = 1e-6 * (0.37 * k as f64).sin();
                let relative = [xs - xp + wobble, ys - yp - 0.5 * wobble, zs + 0.3 * wobble];
                let (_, touched) = model.touched_balls(model.ball_angle(0, t), t);
                in_defect += touched;
                let reference = reference_forces(&model, t, relative, true);
                let scale = reference.fx.abs() + reference.fy.abs() + reference.fz.abs();
                // From a step starting at `t` itself, and from one that
                // started 80 us earlier (the cage angle turned, not taken).
                for start in [t, t - 8e-5] {
                    let kernel =
                        model.contact_forces(&model.step_context(start, true), t, relative);
                    for (got, want) in [
                        (kernel.fx, reference.fx),
                        (kernel.fy, reference.fy),
                        (kernel.fz, reference.fz),
                    ] {
                        assert!(
                            (got - want).abs() <= 1e-12 * scale,
                            "t = {t}, step from {start}: {kernel:?} vs {reference:?}"
                        );
                    }
                }
            }
            assert!(
                in_defect > 100,
                "the scan must pass the defect: {in_defect}"
            );
        }
    }
}
