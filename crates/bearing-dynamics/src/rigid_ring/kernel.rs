//! The contact sum of section 3 as the integrator evaluates it, a
//! hundred thousand times a case: written for the vectoriser and checked
//! against the ball-by-ball form of `super::equations` by the tests.
//!
//! Everything an evaluation needs is resolved once in
//! [`RigidRingModel::new`]; the evaluation itself allocates nothing and
//! takes one sine and cosine, of the cage angle, at the start of an
//! integrator step ([`StepContext`]), turned by a short series for the
//! evaluations later in the step. The relative displacement is turned into
//! ball 0's frame once, every ball then needs only its fixed offset angle's
//! cosine and sine (a table of `LANES` balls a block), and a ball out of
//! contact contributes `max(delta, 0) = 0` instead of taking a branch. The
//! loop sees the healthy bearing; a ball in a defect then has its healthy
//! contribution swapped for the one with its clearance, which most
//! evaluations never need.

use super::equations::{ContactForces, RigidRingModel};
use super::lanes::{BallBlock, BallFrame, ForceSums, LANES};
use crate::contact::hertz_load;
use crate::defect::{MAX_DEFECTS, ResolvedDefect};
use crate::speed::{KinematicClock, ShaftMotion};
use crate::surface::MAX_WAVY_BALLS;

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
    /// A slipping cage's time `c` at the step's start
    /// (`crate::slip::SlipProcess::cage_time`), 0 without slip.
    cage_time: f64,
    /// The kinematic time on the step's speed segment (real time in,
    /// `tau` out).
    clock: KinematicClock,
}

impl StepContext {
    /// False where every defect is known to be empty.
    pub fn with_defects(&self) -> bool {
        self.with_defects
    }

    /// The kinematic time of time `t` (s) inside the step, on `motion`
    /// (the model's).
    #[inline(always)]
    pub fn kinematic_time(&self, motion: &ShaftMotion, t: f64) -> f64 {
        self.clock.kinematic_time(motion, t)
    }
}

impl RigidRingModel {
    /// The [`StepContext`] of a step starting at kinematic time `t` on
    /// `clock`; `with_defects` false for a step throughout which every
    /// defect is empty.
    #[inline(always)]
    pub fn step_context(&self, t: f64, with_defects: bool, clock: KinematicClock) -> StepContext {
        let (cage_time, cage_angle) = match &self.orbit.slip {
            None => (0.0, self.ball_angle(0, t)),
            Some(slip) => {
                let c = slip.cage_time(t);
                (c, self.orbit.first_ball_angle + self.orbit.cage_speed * c)
            }
        };
        let (sin_cage, cos_cage) = crate::fastmath::sin_cos(cage_angle);
        StepContext {
            with_defects,
            time: t,
            sin_cage,
            cos_cage,
            cage_time,
            clock,
        }
    }

    /// The cage's angle's sine and cosine at time `t`, turned from the ones
    /// at the start of `step` (docs/model.md's `theta_j` is linear in `t`,
    /// so the turn is `omega_c (t - t_start)`, or the slipping cage's turn
    /// from its tabulated time); a full sine and cosine if the turn is too
    /// large for the short series. Without jitter the cage's angle is ball
    /// 0's; balls that jitter in their pockets are turned on from it by
    /// their offsets ([`Self::contact_forces_with`]).
    #[inline(always)]
    fn cage_sin_cos(&self, step: &StepContext, t: f64) -> (f64, f64) {
        let turn = match &self.orbit.slip {
            None => self.orbit.cage_speed * (t - step.time),
            Some(slip) => self.orbit.cage_speed * (slip.cage_time(t) - step.cage_time),
        };
        if turn.abs() > crate::fastmath::SMALL_ANGLE || turn.is_nan() {
            return crate::fastmath::sin_cos(self.orbit.cage_angle(t));
        }
        let (sin_turn, cos_turn) = crate::fastmath::small_angle_sin_cos(turn);
        (
            step.sin_cage * cos_turn + step.cos_cage * sin_turn,
            step.cos_cage * cos_turn - step.sin_cage * sin_turn,
        )
    }

    /// Whether the kernel takes this model's balls: evenly spaced, or
    /// jittering (section 11) with at most [`MAX_WAVY_BALLS`] balls and
    /// any waviness tabulated. Otherwise the system takes the ball-by-ball
    /// form.
    pub fn kernel_takes_the_balls(&self) -> bool {
        !self.orbit.has_jitter()
            || (self.ball_count <= MAX_WAVY_BALLS
                && (self.profiles.is_some() || self.waviness.is_empty()))
    }

    /// The balls that sit in a defect at time `t` with ball 0 at
    /// `theta_first`, and their clearances; at most one ball per defect.
    #[inline]
    fn touched_balls(&self, theta_first: f64, t: f64) -> ([(usize, f64); MAX_DEFECTS], usize) {
        let mut touched = [(usize::MAX, 0.0); MAX_DEFECTS];
        let mut count = 0;
        for defect in &self.defects {
            if let Some(contact) = self.touching(defect, theta_first, &[], t) {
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

    /// Contact forces on the inner ring, docs/model.md section 3.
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
    /// for AVX2 (`kernel_avx2`, with the same results), and
    /// must be true only where the processor has AVX2 and FMA.
    #[inline(always)]
    pub fn contact_forces_with<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        relative: [f64; 3],
    ) -> ContactForces {
        match self.orbit.slip.as_deref().filter(|s| s.has_jitter()) {
            None => self.contact_forces_in::<AVX2>(step, t, relative, &self.ball_blocks, &[]),
            Some(slip) => {
                // Balls jittering in their pockets (section 11): each
                // ball's offset from its even place, its block's angles
                // turned by it.
                let mut offsets = [0.0; MAX_WAVY_BALLS];
                slip.ball_offsets(t, &mut offsets[..self.ball_count]);
                let mut jittered = [BallBlock::EMPTY; MAX_WAVY_BALLS / LANES];
                for ((turned, even), offsets) in jittered
                    .iter_mut()
                    .zip(&self.ball_blocks)
                    .zip(offsets.chunks_exact(LANES))
                {
                    *turned = even.turned(offsets);
                }
                self.contact_forces_in::<AVX2>(
                    step,
                    t,
                    relative,
                    &jittered[..self.ball_blocks.len()],
                    &offsets[..self.ball_count],
                )
            }
        }
    }

    /// [`Self::contact_forces_with`] for balls at `blocks`' angles from the
    /// cage's, off their even places by `offsets` (empty: evenly spaced).
    #[inline(always)]
    fn contact_forces_in<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        relative: [f64; 3],
        blocks: &[BallBlock],
        offsets: &[f64],
    ) -> ContactForces {
        let [dx, dy, dz] = relative;
        let (sin_first, cos_first) = self.cage_sin_cos(step, t);
        let frame = BallFrame {
            p: dx * cos_first + dy * sin_first,
            q: dy * cos_first - dx * sin_first,
            dz,
        };
        let has_waviness = self.profiles.is_some() || !self.waviness.is_empty();
        let theta_first = if has_waviness || step.with_defects {
            self.orbit.cage_angle(t)
        } else {
            0.0
        };
        let mut sums = if !has_waviness {
            self.healthy_sums_with::<AVX2>(blocks, &frame)
        } else {
            // Every ball's waviness clearance (section 9), padded with
            // zeros to whole blocks.
            let mut wavy = [0.0; MAX_WAVY_BALLS + LANES];
            match &self.profiles {
                Some(profiles) => profiles.clearances(
                    theta_first,
                    self.orbit.ball_spacing,
                    offsets,
                    t,
                    self.orbit.shaft_speed,
                    self.spin_rate,
                    &mut wavy,
                ),
                None => self
                    .waviness
                    .clearances(&self.orbit, self.spin_rate, t, &mut wavy),
            }
            self.wavy_sums_with::<AVX2>(blocks, &frame, &wavy)
        };
        if step.with_defects {
            for (index, defect) in self.defects.iter().enumerate() {
                let Some((ball, lambda)) = self.touching(defect, theta_first, offsets, t) else {
                    continue;
                };
                // Clearance that earlier defects already gave this ball, so
                // two defects on one ball add up exactly.
                let earlier: f64 = self.defects[..index]
                    .iter()
                    .filter_map(|d| self.touching(d, theta_first, offsets, t))
                    .filter(|(b, _)| *b == ball)
                    .map(|(_, l)| l)
                    .sum();
                // And the ball's waviness, already in `sums`.
                let earlier = if has_waviness {
                    earlier + self.wavy_clearance_of(ball, theta_first, offsets, t)
                } else {
                    earlier
                };
                let before = self.ball_sums(blocks, ball, &frame, earlier);
                let after = self.ball_sums(blocks, ball, &frame, earlier + lambda);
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

    /// Ball `ball`'s waviness clearance, as the kernel's pass gave it,
    /// with the cage at `theta_first` and the balls off their even places
    /// by `offsets` (empty: none).
    #[inline]
    fn wavy_clearance_of(&self, ball: usize, theta_first: f64, offsets: &[f64], t: f64) -> f64 {
        match &self.profiles {
            Some(profiles) => profiles.clearance(
                ball,
                theta_first
                    + self.orbit.ball_spacing * ball as f64
                    + offsets.get(ball).copied().unwrap_or(0.0),
                t,
                self.orbit.shaft_speed,
                self.spin_rate,
            ),
            None => self
                .waviness
                .clearance_of(ball, &self.orbit, self.spin_rate, t),
        }
    }

    /// The ball in `defect` and its clearance, `None` if none is in it,
    /// with the cage at `theta_first` and the balls off their even places
    /// by `offsets` (empty: none). A jittering ball is the one nearest the
    /// defect's centre as if evenly spaced (its jitter is a small part of
    /// the spacing, as the ball-resolved model takes it), at its own angle.
    #[inline(always)]
    fn touching(
        &self,
        defect: &ResolvedDefect,
        theta_first: f64,
        offsets: &[f64],
        t: f64,
    ) -> Option<(usize, f64)> {
        if offsets.is_empty() {
            return defect.touching_ball(
                theta_first,
                self.orbit.ball_spacing,
                self.ball_count,
                t,
                self.orbit.shaft_speed,
            );
        }
        let (ball, theta) = defect.candidate_ball(
            theta_first,
            self.orbit.ball_spacing,
            self.ball_count,
            t,
            self.orbit.shaft_speed,
        );
        let lambda = defect.clearance(ball, theta + offsets[ball], t, self.orbit.shaft_speed);
        (lambda != 0.0).then_some((ball, lambda))
    }

    /// One ball's share of [`ForceSums`] with clearance `clearance`.
    #[inline]
    fn ball_sums(
        &self,
        blocks: &[BallBlock],
        ball: usize,
        frame: &BallFrame,
        clearance: f64,
    ) -> ForceSums {
        let block = &blocks[ball / LANES];
        let (offset_cos, offset_sin) = (
            block.offset_cos[ball % LANES],
            block.offset_sin[ball % LANES],
        );
        let radial = self.radial_offset + frame.p * offset_cos + frame.q * offset_sin;
        let distance = (radial * radial + frame.dz * frame.dz).sqrt();
        let per_distance = hertz_load(self.stiffness, distance - self.a0 - clearance) / distance;
        ForceSums {
            along: per_distance * radial * offset_cos,
            across: per_distance * radial * offset_sin,
            axial: per_distance,
        }
    }

    /// The force sums of the healthy bearing, every ball at once.
    #[inline(always)]
    pub(super) fn healthy_sums(&self, blocks: &[BallBlock], frame: &BallFrame) -> ForceSums {
        let (mut along, mut across, mut axial) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for BallBlock {
            offset_cos,
            offset_sin,
            weight,
        } in blocks
        {
            for lane in 0..LANES {
                let radial =
                    self.radial_offset + frame.p * offset_cos[lane] + frame.q * offset_sin[lane];
                // Plain sqrt, not hypot: A_r and dz are millimetres, far
                // from overflow, and hypot costs several times as much.
                let distance = (radial * radial + frame.dz * frame.dz).sqrt();
                let load = hertz_load(weight[lane] * self.stiffness, distance - self.a0);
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

    /// [`Self::healthy_sums`] with ball `j`'s waviness clearance
    /// `clearances[j]` (padding balls' entries zero, and weightless).
    #[inline(always)]
    pub(super) fn wavy_sums(
        &self,
        blocks: &[BallBlock],
        frame: &BallFrame,
        clearances: &[f64],
    ) -> ForceSums {
        let (mut along, mut across, mut axial) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for (
            BallBlock {
                offset_cos,
                offset_sin,
                weight,
            },
            lambda,
        ) in blocks.iter().zip(clearances.chunks_exact(LANES))
        {
            for lane in 0..LANES {
                let radial =
                    self.radial_offset + frame.p * offset_cos[lane] + frame.q * offset_sin[lane];
                let distance = (radial * radial + frame.dz * frame.dz).sqrt();
                let load = hertz_load(
                    weight[lane] * self.stiffness,
                    distance - self.a0 - lambda[lane],
                );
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

    /// [`Self::wavy_sums`]; `AVX2` as in [`Self::contact_forces_with`].
    #[inline(always)]
    fn wavy_sums_with<const AVX2: bool>(
        &self,
        blocks: &[BallBlock],
        frame: &BallFrame,
        clearances: &[f64],
    ) -> ForceSums {
        #[cfg(target_arch = "x86_64")]
        if AVX2 {
            // SAFETY: `AVX2` is true only on a processor with AVX2 and FMA.
            return unsafe { self.wavy_sums_avx2(blocks, frame.p, frame.q, frame.dz, clearances) };
        }
        self.wavy_sums(blocks, frame, clearances)
    }

    /// [`Self::healthy_sums`] with the grooves aligned (`dz = 0`, no axial
    /// load): `A = A_r > 0`, `alpha = 0`, one square root per ball and no
    /// division.
    #[inline(always)]
    pub(super) fn healthy_sums_aligned(
        &self,
        blocks: &[BallBlock],
        frame: &BallFrame,
    ) -> ForceSums {
        let (mut along, mut across) = ([0.0; LANES], [0.0; LANES]);
        for BallBlock {
            offset_cos,
            offset_sin,
            weight,
        } in blocks
        {
            for lane in 0..LANES {
                let radial =
                    self.radial_offset + frame.p * offset_cos[lane] + frame.q * offset_sin[lane];
                let load = hertz_load(weight[lane] * self.stiffness, radial - self.a0);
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
    fn healthy_sums_with<const AVX2: bool>(
        &self,
        blocks: &[BallBlock],
        frame: &BallFrame,
    ) -> ForceSums {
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
                    self.healthy_sums_aligned_avx2(blocks, frame.p, frame.q)
                } else {
                    self.healthy_sums_avx2(blocks, frame.p, frame.q, frame.dz)
                }
            };
        }
        if frame.dz == 0.0 {
            self.healthy_sums_aligned(blocks, frame)
        } else {
            self.healthy_sums(blocks, frame)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;

    /// Also for a slipping cage (docs/model.md section 11), whose turn the
    /// kernel takes from its table since the step's start, and for
    /// jittering balls.
    #[test]
    fn contact_kernel_matches_the_ball_by_ball_sum() {
        let mut slipping = Case::cwru_6205_outer_slipping(5);
        if let Some(slip) = slipping.slip.as_mut() {
            slip.ball_jitter = 0.0;
            slip.cage_std = 0.03;
        }
        // And balls jittering in their pockets, turned in the kernel's
        // blocks.
        let jittering = Case::cwru_6205_outer_slipping(6);
        for case in [
            Case::cwru_6205_outer(),
            Case::paper_6307_ball(),
            slipping,
            jittering,
        ] {
            let model = RigidRingModel::new(&case);
            let statics = super::super::statics::solve_static(&model).expect("static start");
            let [xs, ys, zs, xp, yp, _] = statics.positions;
            let mut in_defect = 0;
            for k in 0..20_000 {
                let t = k as f64 * 2.7e-5;
                // Wander around the equilibrium by up to a micron.
                let wobble = 1e-6 * (0.37 * k as f64).sin();
                let relative = [xs - xp + wobble, ys - yp - 0.5 * wobble, zs + 0.3 * wobble];
                let (_, touched) = model.touched_balls(model.orbit.cage_angle(t), t);
                in_defect += touched;
                let reference = model.ball_by_ball_forces(t, relative, true);
                let scale = reference.fx.abs() + reference.fy.abs() + reference.fz.abs();
                // From a step starting at `t` itself, and from one that
                // started 80 us earlier (the cage angle turned, not taken).
                for start in [t, t - 8e-5] {
                    let kernel = model.contact_forces(
                        &model.step_context(start, true, KinematicClock::Identity),
                        t,
                        relative,
                    );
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
