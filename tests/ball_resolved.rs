//! The ball-resolved Lagrangian model (`docs/ball-resolved-model.md`):
//! its limit of massless balls is the rigid-ring model, its balls carry
//! their centrifugal force on the outer raceway, it conserves energy when
//! nothing dissipates, and it meets docs/model.md's convergence rule.

use bearing_dynamics::ball_resolved::{
    BallResolvedModel, BallResolvedOptions, BallResolvedSystem, STEEL_DENSITY,
};
use bearing_dynamics::integrate::{
    Dopri5, Dynamics, OdeSystem, StepLimits, Tolerances, stable_step,
};
use bearing_dynamics::kinematics::cage_speed;
use bearing_dynamics::rigid_ring::{RigidRingModel, solve_static};
use bearing_dynamics::{
    Case, Channel, DefectLocation, ModelKind, NoSink, Quantity, SimulationOptions,
    SimulationReport, Workspace, simulate,
};
use bearing_tests::pedestal_change;
use std::f64::consts::PI;

fn rpm(value: f64) -> f64 {
    value * 2.0 * PI / 60.0
}

fn healthy(mut case: Case) -> Case {
    case.defects.clear();
    case
}

/// `m omega_c^2 d_m / 2` from the case alone, steel balls.
fn centrifugal_force(case: &Case) -> f64 {
    let g = &case.geometry;
    let mass = STEEL_DENSITY * PI * g.ball_diameter.powi(3) / 6.0;
    let omega = cage_speed(g, case.operating.shaft_speed);
    mass * omega * omega * g.pitch_diameter / 2.0
}

#[test]
fn model_is_selectable_by_name() {
    assert_eq!(
        ModelKind::from_name("ball-resolved"),
        Some(ModelKind::BallResolved)
    );
    assert_eq!(ModelKind::BallResolved.name(), "ball-resolved");
    assert!(ModelKind::NAMES.contains(&"ball-resolved"));
    assert!(ModelKind::NAMES.contains(&"rigid-ring-6dof"));
}

/// At 1 rpm with balls a thousandth of steel's density, every ball's two
/// contact loads and the rings' static displacements are the rigid-ring
/// model's within 1 %.
#[test]
fn low_speed_light_balls_reproduce_the_rigid_ring_statics() {
    let light = BallResolvedOptions {
        ball_density: STEEL_DENSITY * 1e-3,
        ..BallResolvedOptions::default()
    };
    for mut case in [
        healthy(Case::cwru_6205_outer()),
        healthy(Case::paper_6307_ball()),
    ] {
        case.operating.shaft_speed = rpm(1.0);
        let rigid = solve_static(&RigidRingModel::new(&case)).unwrap();
        let statics = BallResolvedModel::new(&case, light).solve_static().unwrap();
        let max_load = rigid.max_ball_load;
        let mut worst: f64 = 0.0;
        for (j, &want) in rigid.ball_loads.iter().enumerate() {
            for (contact, got) in [
                ("inner", statics.inner_loads[j]),
                ("outer", statics.outer_loads[j]),
            ] {
                // Unloaded balls (zero in both models) are compared with
                // the largest load as the scale.
                let scale = if want > 1e-3 * max_load {
                    want
                } else {
                    max_load
                };
                let error = (got - want).abs() / scale;
                worst = worst.max(error);
                assert!(
                    error <= 0.01,
                    "ball {j} {contact} load {got:.6} N vs rigid {want:.6} N"
                );
            }
        }
        let size = rigid.relative.iter().map(|d| d.abs()).fold(0.0, f64::max);
        let displacements = statics
            .solution
            .relative
            .iter()
            .zip(&rigid.relative)
            .map(|(got, want)| ("relative", got, want))
            .chain(
                statics
                    .solution
                    .positions
                    .iter()
                    .zip(&rigid.positions)
                    .map(|(got, want)| ("position", got, want)),
            );
        for (k, (what, got, want)) in displacements.enumerate() {
            // dx of the 6205 is 3 % of its dy: a thousandth of the largest
            // component is the scale of a zero.
            let error = (got - want).abs() / want.abs().max(1e-3 * size);
            worst = worst.max(error);
            assert!(
                error <= 0.01,
                "{what} displacement {k}: {got:.6e} m vs rigid {want:.6e} m"
            );
        }
        eprintln!("low speed: worst relative difference {worst:.3e}");
        // The issue asks for 1 %; the model gives 1.3e-10 (the restraint's
        // pull on loaded balls), so a regression shows long before.
        assert!(worst < 1e-6, "worst relative difference {worst:.3e}");
    }
}

/// At 20,000 rpm each ball's outer contact carries its inner contact's
/// load plus the centrifugal force of its orbit. Under combined load the
/// two contact angles differ, so the radial components are compared:
/// `Q_o cos(alpha_o) - Q_i cos(alpha_i) = m omega_c^2 d_m / 2`. Under a
/// purely radial load the contacts are radial and the loads themselves
/// differ by it, balls resting on the outer raceway alone included.
#[test]
fn high_speed_outer_contact_carries_the_centrifugal_force() {
    let options = BallResolvedOptions::default();
    for (label, axial) in [("combined", 3000.0), ("radial", 0.0)] {
        let mut case = healthy(Case::paper_6307_ball());
        case.operating.shaft_speed = rpm(20_000.0);
        case.operating.axial_load = axial;
        let model = BallResolvedModel::new(&case, options);
        let statics = model.solve_static().unwrap();
        let force = centrifugal_force(&case);
        assert!((model.centrifugal_force() / force - 1.0).abs() < 1e-12);
        // 6307 at 20,000 rpm: about 186 N, a tenth of the largest load.
        assert!(force > 150.0, "{force} N");
        for j in 0..model.ball_count() {
            let (qi, qo) = (statics.inner_loads[j], statics.outer_loads[j]);
            let (ai, ao) = (statics.inner_angles[j], statics.outer_angles[j]);
            let excess = if axial > 0.0 {
                qo * ao.cos() - qi * ai.cos()
            } else {
                qo - qi
            };
            eprintln!(
                "{label} ball {j}: Q_i {qi:.3} Q_o {qo:.3} excess / m omega_c^2 d_m/2 = {:.6}",
                excess / force
            );
            assert!(
                (excess / force - 1.0).abs() <= 0.01,
                "{label}: ball {j}: Q_o {qo:.3} N, Q_i {qi:.3} N, excess {excess:.3} N vs m omega_c^2 d_m/2 = {force:.3} N"
            );
            if axial > 0.0 {
                // Centrifugal force turns the outer contact towards radial.
                assert!(ao < ai, "ball {j}: alpha_o {ao} vs alpha_i {ai}");
            }
        }
    }
}

/// The right-hand side at the static equilibrium is zero: the statics
/// (forces as gradients of the potential) and the equations of motion
/// (written out per contact) are two codings of the same forces.
#[test]
fn static_equilibrium_is_a_rest_point_of_the_equations_of_motion() {
    for speed in [0.0, 3000.0, 20_000.0] {
        let mut case = healthy(Case::paper_6307_ball());
        case.operating.shaft_speed = rpm(speed);
        let model = BallResolvedModel::new(&case, BallResolvedOptions::default().undamped());
        let statics = model.solve_static().unwrap();
        let system = BallResolvedSystem::new(&model, &statics);
        let y = system.initial_state();
        let mut dydt = y.clone();
        system.rhs(0.0, &y, &mut dydt);
        let n = system.position_count();
        let ring = dydt[n..n + 6].iter().map(|a| a.abs()).fold(0.0, f64::max);
        let balls = dydt[n + 6..].iter().map(|a| a.abs()).fold(0.0, f64::max);
        eprintln!("rest point {speed} rpm: ring {ring:.3e}, balls {balls:.3e} m/s^2");
        // Forces of thousands of newtons balanced to 1e-7 N and below.
        assert!(
            ring * case.support.shaft_mass < 1e-7,
            "{speed} rpm: ring {ring:.3e} m/s^2"
        );
        assert!(
            balls * model.ball_mass() < 1e-7,
            "{speed} rpm: balls {balls:.3e} m/s^2"
        );
    }
}

/// With every damper off, no defect and the shaft at rest (a turning shaft
/// does work on the balls through their imposed orbit), a start perturbed
/// from equilibrium conserves `T + V` to 2e-7 of the perturbation's energy
/// over 0.05 s (measured: 4.7e-8, at a relative tolerance of 1e-10).
#[test]
fn undamped_energy_is_conserved() {
    let mut case = healthy(Case::paper_6307_ball());
    case.operating.shaft_speed = 0.0;
    let s = &mut case.support;
    s.shaft_damping = 0.0;
    s.pedestal_damping = 0.0;
    s.resonator_damping = 0.0;
    let model = BallResolvedModel::new(&case, BallResolvedOptions::default().undamped());
    let statics = model.solve_static().unwrap();
    let system = BallResolvedSystem::new(&model, &statics);
    let n = system.position_count();
    let rest = system.initial_state();
    let e_rest = system.energy(0.0, &rest);
    let mut y0 = rest.clone();
    // Shaft and pedestal knocked, ball 0 thrown outwards and ball 3 along
    // the axis: about 1e-4 J.
    y0[n] = 0.005;
    y0[n + 1] = -0.01;
    y0[n + 2] = 0.004;
    y0[n + 4] = 0.002;
    y0[n + 6] = 0.05;
    y0[n + 6 + 2 * 3 + 1] = 0.03;
    let e0 = system.energy(0.0, &y0);
    let perturbation = e0 - e_rest;
    assert!(perturbation > 5e-5, "{perturbation} J");
    let absolute: Vec<f64> = (0..2 * n)
        .map(|k| if k < n { 1e-17 } else { 1e-13 })
        .collect();
    let mut stepper = Dopri5::new(
        &system,
        0.0,
        y0,
        Tolerances {
            relative: 1e-10,
            absolute,
        },
        StepLimits {
            max_step: stable_step(&system),
            max_steps: 10_000_000,
        },
    );
    let mut worst: f64 = 0.0;
    let mut ball_travel: f64 = 0.0;
    while stepper.time() < 0.05 {
        stepper.step(&system, 0.05).unwrap();
        let y = stepper.state();
        worst = worst.max((system.energy(stepper.time(), y) - e0).abs() / perturbation);
        ball_travel = ball_travel.max(y[6].abs());
    }
    eprintln!(
        "energy: worst drift {worst:.3e} of {perturbation:.3e} J, {} steps",
        stepper.stats().accepted_steps
    );
    // The perturbation really moved the ball against its contacts.
    assert!(ball_travel > 1e-7, "ball 0 moved {ball_travel:.3e} m");
    assert!(
        worst <= 2e-7,
        "energy drifted by {worst:.3e} of the perturbation's {perturbation:.3e} J"
    );
}

/// A ball defect meets each raceway through its own contact: at
/// `t = 1 / (4 BSF)` the pit on ball 0 faces the inner raceway, so, for
/// the same positions, only ball 0's inner contact loses load.
#[test]
fn ball_defect_opens_only_the_contact_it_faces() {
    let case = Case::paper_6307_ball();
    let options = BallResolvedOptions::default().undamped();
    let model = BallResolvedModel::new(&case, options);
    let healthy_model = BallResolvedModel::new(&healthy(case.clone()), options);
    let statics = model.solve_static().unwrap();
    let system = BallResolvedSystem::new(&model, &statics);
    let healthy_system = BallResolvedSystem::new(&healthy_model, &statics);
    let bsf =
        bearing_dynamics::FaultFrequencies::new(&case.geometry, case.operating.shaft_speed).bsf;
    let DefectLocation::Ball { ball, .. } = case.defects[0].location else {
        panic!("paper-6307-ball has a ball defect");
    };
    let y = system.initial_state();
    for (t, opened_inner) in [(0.25 / bsf, true), (0.75 / bsf, false)] {
        let with = system.contact_loads(t, &y);
        let without = healthy_system.contact_loads(t, &y);
        for j in 0..model.ball_count() {
            let (inner_drop, outer_drop) = (
                without.inner[j] - with.inner[j],
                without.outer[j] - with.outer[j],
            );
            if j == ball {
                let (opened, closed) = if opened_inner {
                    (inner_drop, outer_drop)
                } else {
                    (outer_drop, inner_drop)
                };
                assert!(opened > 100.0, "t {t}: the facing contact lost {opened} N");
                assert_eq!(closed, 0.0, "t {t}: the other contact changed");
            } else {
                assert_eq!((inner_drop, outer_drop), (0.0, 0.0), "ball {j}");
            }
        }
    }
}

fn run(case: &Case) -> SimulationReport {
    simulate(
        case,
        SimulationOptions::default(),
        &mut Workspace::new(),
        &mut NoSink,
    )
    .unwrap()
}

#[test]
fn paper_6307_ball_is_converged_by_the_half_percent_rule() {
    let mut case = Case::paper_6307_ball();
    case.model = ModelKind::BallResolved;
    let base = run(&case);
    assert_eq!(base.model, ModelKind::BallResolved);
    let mut tight = case.clone();
    tight.solver = case.solver.tightened(10.0);
    let tight = run(&tight);
    let (change, what) = pedestal_change(&base, &tight);
    eprintln!("convergence: {:.4} % ({what})", 100.0 * change);
    assert!(
        change <= 0.005,
        "tightening the tolerance tenfold changed {what} by {:.3} %",
        100.0 * change
    );
    // The defect's impacts are there: the pedestal rings at tens of m/s^2.
    let peak = base
        .channels
        .get(Channel::PedestalY, Quantity::Acceleration)
        .peak;
    assert!(peak > 10.0, "pedestal y acceleration peak {peak} m/s^2");
}

/// Steps end on the defect's edges and kinks (its balls orbit with the cage,
/// as the rigid-ring model's do): a change of the tolerances by a part in a
/// million, which moves only the last bits of the step sizes, must not move
/// the statistics. With steps straddling the edges it moved them by
/// 0.04-0.14 %, as much as a tenfold tighter tolerance.
#[test]
fn a_last_bit_change_of_the_steps_does_not_move_the_statistics() {
    for case in [Case::cwru_6205_outer(), Case::paper_6307_ball()] {
        let mut case = Case {
            model: ModelKind::BallResolved,
            ..case
        };
        case.recording.record_time = 0.1;
        let base = run(&case);
        let mut nudged = case.clone();
        nudged.solver = case.solver.tightened(1.0 + 1e-6);
        let nudged = run(&nudged);
        let (change, what) = pedestal_change(&base, &nudged);
        eprintln!("part-in-a-million change: {:.5} % ({what})", 100.0 * change);
        assert!(
            change <= 1e-5,
            "a part-in-a-million tolerance change moved {what} by {:.4} %",
            100.0 * change
        );
    }
}

/// The massless limit in the dynamics: with balls a hundredth of steel's
/// density, `paper-6307-ball`'s pedestal peaks and rms are the rigid-ring
/// model's within 2 %.
#[test]
fn light_balls_reproduce_the_rigid_ring_dynamics() {
    let mut case = Case::paper_6307_ball();
    case.recording.record_time = 0.1;
    let rigid = run(&case);
    case.model = ModelKind::BallResolved;
    let light = BallResolvedOptions {
        ball_density: STEEL_DENSITY / 100.0,
        ..BallResolvedOptions::default()
    };
    let resolved = simulate(
        &case,
        SimulationOptions {
            ball_resolved: light,
            ..SimulationOptions::default()
        },
        &mut Workspace::new(),
        &mut NoSink,
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    for channel in [Channel::PedestalX, Channel::PedestalY] {
        for quantity in Quantity::ALL {
            let (a, b) = (
                resolved.channels.get(channel, quantity),
                rigid.channels.get(channel, quantity),
            );
            for (stat, va, vb) in [("peak", a.peak, b.peak), ("rms", a.rms, b.rms)] {
                let change = (va / vb - 1.0).abs();
                worst = worst.max(change);
                assert!(
                    change < 0.02,
                    "{} {} {stat}: light balls {va:.4e} vs rigid {vb:.4e}",
                    channel.name(),
                    quantity.name()
                );
            }
        }
    }
    eprintln!(
        "light balls: worst pedestal difference {:.3} %",
        100.0 * worst
    );
}

/// The ball-resolved and rigid-ring models see the same bearing: on
/// `paper-6307-ball` their pedestal responses agree to the balls' inertia
/// and contact damping (within 15 %), and the envelope shows the same line.
#[test]
fn paper_6307_ball_resembles_the_rigid_ring_response() {
    let mut case = Case::paper_6307_ball();
    case.recording.record_time = 0.2;
    let rigid = run(&case);
    case.model = ModelKind::BallResolved;
    let resolved = run(&case);
    for channel in [Channel::PedestalX, Channel::PedestalY] {
        for quantity in Quantity::ALL {
            let (a, b) = (
                resolved.channels.get(channel, quantity),
                rigid.channels.get(channel, quantity),
            );
            for (stat, va, vb) in [("peak", a.peak, b.peak), ("rms", a.rms, b.rms)] {
                eprintln!(
                    "{} {} {stat}: ball-resolved {va:.4e} rigid {vb:.4e} ({:+.2} %)",
                    channel.name(),
                    quantity.name(),
                    100.0 * (va / vb - 1.0)
                );
                assert!(
                    (va / vb - 1.0).abs() < 0.15,
                    "{} {} {stat}: ball-resolved {va:.4e} vs rigid {vb:.4e}",
                    channel.name(),
                    quantity.name()
                );
            }
        }
    }
    assert_eq!(
        resolved.envelope.peak_frequency_hz,
        rigid.envelope.peak_frequency_hz
    );
}
