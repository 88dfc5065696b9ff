//! The rigid-ring model as the integrator takes it: a first-order system
//! in the deviation from the static equilibrium, with the fast path's
//! hooks (the per-step context, the stretches between defect passages, the
//! AVX2 kernel) and the model's own step limit.

use super::equations::RigidRingModel;
use super::kernel::StepContext;
use crate::case::SolverOptions;
use crate::integrate::{
    Dynamics, FastPath, OdeSystem, Stretch, dopri5_stable_step, linearised_eigenvalues,
};
use crate::record::Sample;
use crate::speed::ShaftMotion;
use crate::supports::{
    DOF, PEDESTAL_X, PEDESTAL_Y, RingForces, SHAFT_X, SHAFT_Y, SHAFT_Z, STATE_LEN,
};

/// The rigid-ring model as a first-order system in the deviation from
/// equilibrium.
pub struct RigidRingSystem<'a> {
    pub model: &'a RigidRingModel,
    pub equilibrium: [f64; DOF],
}

impl RigidRingSystem<'_> {
    /// Absolute positions, velocities and accelerations of a deviation state
    /// at a time `t` inside the integrator step `step`; `AVX2` as in
    /// [`FastPath::rhs_in`].
    #[inline(always)]
    pub fn evaluate<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        y: &[f64; STATE_LEN],
    ) -> ([f64; DOF], [f64; DOF], [f64; DOF]) {
        let q: [f64; DOF] = std::array::from_fn(|i| self.equilibrium[i] + y[i]);
        let v: [f64; DOF] = std::array::from_fn(|i| y[DOF + i]);
        let relative = [
            q[SHAFT_X] - q[PEDESTAL_X],
            q[SHAFT_Y] - q[PEDESTAL_Y],
            q[SHAFT_Z],
        ];
        // The contact sees the kinematics, which depend on time only
        // through the shaft angle (section 10).
        let tau = step.kinematic_time(self.model.motion(), t);
        // Balls off their even spacing (section 11) the kernel does not
        // take: each ball's own angle, as section 3 writes it.
        let f = if !self.model.kernel_takes_the_balls() {
            self.model
                .ball_by_ball_forces(tau, relative, step.with_defects())
        } else {
            self.model.contact_forces_with::<AVX2>(step, tau, relative)
        };
        // The balls are massless: the outer ring gets the inner ring's
        // force back.
        let mut contact = RingForces {
            shaft: [f.fx, f.fy, f.fz],
            pedestal: [-f.fx, -f.fy],
        };
        // The unbalance pulls on the shaft alone (section 9).
        if let Some([ux, uy]) = self.model.unbalance_force(t) {
            contact.shaft[0] += ux;
            contact.shaft[1] += uy;
        }
        let a = self.model.supports().accelerations(&contact, &q, &v);
        (q, v, a)
    }
}

impl RigidRingSystem<'_> {
    /// The largest stable step, from the eigenvalues of the model linearised
    /// at its static equilibrium with the contact stiffened by
    /// `CONTACT_STIFFENING`: Hertz stiffness rises as `Q^(1/3)`, so a ball
    /// carrying several times its static load at a defect's exit stiffens
    /// its mode. The supports and the resonator are linear and need no such
    /// allowance; on the docs/model.md rigs the resonator's mode sets the limit.
    pub fn stable_step(&self) -> f64 {
        let stiffened = self.model.with_contact_stiffness_scaled(CONTACT_STIFFENING);
        let system = RigidRingSystem {
            model: &stiffened,
            equilibrium: self.equilibrium,
        };
        RIGID_STABILITY_MARGIN * dopri5_stable_step(&linearised_eigenvalues(&system))
    }
}

/// Contact stiffening allowed for in [`RigidRingSystem::stable_step`]: 1.5,
/// the stiffness of a ball under 3.4 times its load.
const CONTACT_STIFFENING: f64 = 1.5;

/// Fraction of the stiffened linearised limit a rigid-ring step may use.
const RIGID_STABILITY_MARGIN: f64 = 0.95;

impl OdeSystem<[f64; STATE_LEN]> for RigidRingSystem<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; STATE_LEN], dydt: &mut [f64; STATE_LEN]) {
        let step = self.step_context(Stretch::MayTouchDefects, t);
        self.rhs_in::<false>(&step, t, y, dydt);
    }
}

impl Dynamics for RigidRingSystem<'_> {
    type State = [f64; STATE_LEN];

    fn initial_state(&self) -> Self::State {
        [0.0; STATE_LEN]
    }

    fn absolute_tolerances(&self, solver: &SolverOptions) -> Self::State {
        let mut absolute = [solver.displacement_tolerance; STATE_LEN];
        absolute[DOF..].fill(solver.velocity_tolerance);
        absolute
    }

    fn max_step(&self) -> f64 {
        let model = self.model;
        let passage = model
            .defects()
            .iter()
            .map(|d| d.passage_time(model.shaft_speed(), model.cage_speed()))
            .fold(f64::INFINITY, f64::min);
        // At the profile's top speed a passage is shorter in proportion.
        let passage = match model.motion() {
            ShaftMotion::Constant { .. } => passage,
            motion => passage * motion.reference_speed() / motion.max_speed(),
        };
        // A fluctuating cage can pass a defect faster.
        let passage = match &model.orbit().slip {
            None => passage,
            Some(_) => passage / model.orbit().fastest_rate(),
        };
        // Steps end on every defect edge (`next_event`), so no step can
        // jump a defect; half a passage only keeps a few steps inside it.
        (passage / 2.0).min(self.stable_step())
    }

    /// The kinks fall at kinematic times; the event is the time the shaft
    /// gets there.
    fn next_event(&self, t: f64) -> f64 {
        let model = self.model;
        let motion = model.motion();
        let tau = crate::defect::next_kink_time_of(
            model.defects(),
            motion.kinematic_time(t),
            model.orbit(),
        );
        motion.time_at_kinematic(tau)
    }

    #[inline]
    fn sample(&self, t: f64, y: &Self::State, sample: &mut Sample) {
        let step = self.step_context(Stretch::MayTouchDefects, t);
        self.sample_in::<false>(&step, t, y, sample);
    }
}

impl FastPath for RigidRingSystem<'_> {
    type Step = StepContext;

    fn step_context(&self, stretch: Stretch, t: f64) -> StepContext {
        let motion = self.model.motion();
        let clock = motion.clock_at(t);
        self.model.step_context(
            clock.kinematic_time(motion, t),
            stretch == Stretch::MayTouchDefects,
            clock,
        )
    }

    /// Between two events the defects are all empty or not throughout
    /// (every edge is an event), so one look at the middle tells.
    fn stretch(&self, t0: f64, t1: f64) -> Stretch {
        let model = self.model;
        if model.defects().is_empty() {
            return Stretch::Healthy;
        }
        // The kernel's look assumes evenly spaced balls.
        if !t1.is_finite() || model.orbit().has_jitter() {
            return Stretch::MayTouchDefects;
        }
        let middle = 0.5 * (t0 + t1);
        if model.any_ball_in_a_defect(model.kinematic_time(middle)) {
            Stretch::MayTouchDefects
        } else {
            Stretch::Healthy
        }
    }

    #[inline(always)]
    fn rhs_in<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        y: &Self::State,
        dydt: &mut Self::State,
    ) {
        let (_, v, a) = self.evaluate::<AVX2>(step, t, y);
        write_derivative::<AVX2>(dydt, &v, &a);
    }

    #[inline(always)]
    fn sample_in<const AVX2: bool>(
        &self,
        step: &StepContext,
        t: f64,
        y: &Self::State,
        sample: &mut Sample,
    ) {
        let (_, v, a) = self.evaluate::<AVX2>(step, t, y);
        for c in 0..DOF {
            sample.values[3 * c] = y[c];
            sample.values[3 * c + 1] = v[c];
            sample.values[3 * c + 2] = a[c];
        }
    }
}

/// `dydt = [v, a]`; `AVX2` as in [`FastPath::rhs_in`].
///
/// The integrator reads a derivative back four components a register; one
/// written a number at a time cannot be forwarded to those loads, which
/// then wait for the stores to land, once a stage. The AVX2 copy writes it
/// in registers of four.
#[inline(always)]
fn write_derivative<const AVX2: bool>(dydt: &mut [f64; STATE_LEN], v: &[f64; DOF], a: &[f64; DOF]) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is true only on a processor with AVX2 and FMA.
        return unsafe { write_derivative_avx2(dydt, v, a) };
    }
    dydt[..DOF].copy_from_slice(v);
    dydt[DOF..].copy_from_slice(a);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn write_derivative_avx2(dydt: &mut [f64; STATE_LEN], v: &[f64; DOF], a: &[f64; DOF]) {
    use std::arch::x86_64::*;
    const { assert!(STATE_LEN == 12 && DOF == 6) };
    let out = dydt.as_mut_ptr();
    // SAFETY: three stores of four into twelve.
    unsafe {
        _mm256_storeu_pd(out, _mm256_set_pd(v[3], v[2], v[1], v[0]));
        _mm256_storeu_pd(out.add(4), _mm256_set_pd(a[1], a[0], v[5], v[4]));
        _mm256_storeu_pd(out.add(8), _mm256_set_pd(a[5], a[4], a[3], a[2]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::defect::DefectLocation;
    use std::f64::consts::PI;

    /// Issue 27: on a 1000 to 2000 rpm ramp, every time a ball enters the
    /// outer pit (from the model's event times) is the time the integral of
    /// the speed puts it there, within 1e-9 s.
    #[test]
    fn ramp_defect_entries_fall_where_the_integral_of_the_speed_puts_them() {
        let case = Case::cwru_6205_outer_ramp();
        case.validate().expect("valid");
        let model = RigidRingModel::new(&case);
        let system = RigidRingSystem {
            model: &model,
            equilibrium: [0.0; DOF],
        };
        let mut events = Vec::new();
        let mut t = 0.0;
        let end = case.recording.settle_time + case.recording.record_time + 0.05;
        while t < end {
            t = system.next_event(t);
            events.push(t);
        }
        // The same entries from the speed written out: 1000 rpm until the
        // record starts, then a constant acceleration to 2000 rpm, held.
        let rpm = 2.0 * PI / 60.0;
        let (w0, w1) = (1000.0 * rpm, 2000.0 * rpm);
        let (t0, t1) = (
            case.recording.settle_time,
            case.recording.settle_time + case.recording.record_time,
        );
        let a = (w1 - w0) / (t1 - t0);
        let shaft_angle_at_t1 = w0 * t1 + 0.5 * a * (t1 - t0) * (t1 - t0);
        let time_of_shaft_angle = |phi: f64| {
            if phi <= w0 * t0 {
                phi / w0
            } else if phi <= shaft_angle_at_t1 {
                // a s^2 / 2 + w0 s = phi - w0 t0
                t0 + (-w0 + (w0 * w0 + 2.0 * a * (phi - w0 * t0)).sqrt()) / a
            } else {
                t1 + (phi - shaft_angle_at_t1) / w1
            }
        };
        let g = &case.geometry;
        let cage_ratio = (1.0 - g.gamma()) / 2.0;
        let DefectLocation::Outer { angle } = case.defects[0].location else {
            panic!("an outer pit")
        };
        // A ball's contact enters where its angle reaches the pit's leading
        // edge, `phi_d - w / (2 r_o)`, modulo the ball spacing.
        let edge = angle - case.defects[0].width / (2.0 * g.outer_race_radius());
        let spacing = 2.0 * PI / g.ball_count as f64;
        let mut entries = 0;
        for n in 0.. {
            let cage_angle = (edge - case.cage_angle).rem_euclid(spacing) + n as f64 * spacing;
            let entry = time_of_shaft_angle(cage_angle / cage_ratio);
            if entry > end - 0.05 {
                break;
            }
            let nearest = events
                .iter()
                .map(|e| (e - entry).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= 1e-9,
                "entry {n} at {entry} s: nearest event {nearest:e} s away"
            );
            entries += 1;
        }
        // BPFO is 60 to 120 Hz on the ramp: about 48 entries in 0.55 s.
        assert!(entries > 40, "{entries} entries");
    }

    /// The first event of every passage of a ball over `case`'s outer
    /// defect, from the model's event times, up to `end` (s): events closer
    /// than a tenth of the ball pass period are one passage.
    fn outer_impacts(case: &Case, end: f64) -> Vec<f64> {
        let model = RigidRingModel::new(case);
        let system = RigidRingSystem {
            model: &model,
            equilibrium: [0.0; DOF],
        };
        let gap = 0.1 / case.frequencies().bpfo;
        let (mut impacts, mut t, mut last) = (Vec::new(), 0.0, f64::NEG_INFINITY);
        while t < end {
            t = system.next_event(t);
            if t - last > gap {
                impacts.push(t);
            }
            last = t;
        }
        impacts
    }

    /// Relative standard deviation of the intervals between `times`.
    fn interval_spread(times: &[f64]) -> f64 {
        let intervals: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let n = intervals.len() as f64;
        let mean = intervals.iter().sum::<f64>() / n;
        let var = intervals.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n;
        var.sqrt() / mean
    }

    fn slipping(mean: f64, cage_std: f64, ball_jitter: f64, seed: u64) -> Case {
        Case {
            slip: Some(crate::slip::Slip {
                mean,
                cage_std,
                correlation_time: 0.05,
                ball_jitter,
                seed,
            }),
            ..Case::cwru_6205_outer()
        }
    }

    /// Issue 27: with a slip of 1 % (mean and fluctuation), the relative
    /// standard deviation of the intervals between 2000 outer-race impacts
    /// (the model's event times) is within 10 % of the 1 % set, their mean
    /// rate is the slipped BPFO, and balls jittering by `J` of their spacing
    /// alone spread them by `sqrt(2) J` (consecutive impacts are two
    /// balls). The fluctuation's correlation time, 50 ms, is long against
    /// the 9 ms between impacts, so an interval sees the speed of its time.
    #[test]
    fn slip_spreads_the_impacts_by_the_fluctuation_set() {
        for seed in [1, 2, 3] {
            let case = slipping(0.01, 0.01, 0.0, seed);
            case.validate().expect("valid");
            let impacts = outer_impacts(&case, 2000.0 / case.frequencies().bpfo);
            assert!(impacts.len() >= 1990, "{} impacts", impacts.len());
            let spread = interval_spread(&impacts);
            assert!(
                (spread / 0.01 - 1.0).abs() < 0.1,
                "seed {seed}: spread {spread}"
            );
            let rate = (impacts.len() - 1) as f64 / (impacts[impacts.len() - 1] - impacts[0]);
            let bpfo = case.frequencies().bpfo;
            assert!(
                (rate / bpfo - 1.0).abs() < 2e-3,
                "rate {rate} Hz, BPFO {bpfo} Hz"
            );
            assert!((bpfo / Case::cwru_6205_outer().frequencies().bpfo - 0.99).abs() < 1e-12);
        }
        let jitter = 0.005;
        let case = slipping(0.0, 0.0, jitter, 4);
        let impacts = outer_impacts(&case, 1000.0 / case.frequencies().bpfo);
        let spread = interval_spread(&impacts);
        let expected = std::f64::consts::SQRT_2 * jitter;
        assert!(
            (spread / expected - 1.0).abs() < 0.1,
            "jitter: spread {spread}, expected {expected}"
        );
        // Without slip every interval is the kinematic one.
        let impacts = outer_impacts(&Case::cwru_6205_outer(), 0.5);
        assert!(interval_spread(&impacts) < 1e-9);
    }

    /// The slipping events land where a ball's contact meets a kink, for
    /// balls that jitter too: on a rectangular pit, every event has a
    /// contact on an edge.
    #[test]
    fn slipping_events_land_on_the_kinks() {
        let mut case = slipping(0.02, 0.01, 0.005, 9);
        case.defects[0].profile = crate::defect::DefectProfile::Rectangular;
        let model = RigidRingModel::new(&case);
        let system = RigidRingSystem {
            model: &model,
            equilibrium: [0.0; DOF],
        };
        let DefectLocation::Outer { angle } = case.defects[0].location else {
            panic!("an outer pit")
        };
        let radius = case.geometry.outer_race_radius();
        let half_width = 0.5 * case.defects[0].width;
        let mut t = 0.0;
        for _ in 0..300 {
            t = system.next_event(t);
            let nearest = (0..model.ball_count())
                .map(|j| {
                    let u =
                        radius * crate::defect::profile::wrap_angle(model.ball_angle(j, t) - angle);
                    (u.abs() - half_width).abs()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 1e-9,
                "an event at {t} s with no contact on an edge (nearest {nearest:e} m)"
            );
        }
        assert!(t > 25.0 / case.frequencies().bpfo, "300 events by {t} s");
    }
}
