//! Dynamic behaviour of the reference model: static start, Stribeck's load
//! distribution, convergence of the integrator, and the envelope spectrum's
//! defect lines.

use bearing_dynamics::integrate::{Dopri5, Dynamics, StepLimits, Tolerances};
use bearing_dynamics::rigid_ring::{RigidRingModel, RigidRingSystem, solve_static};
use bearing_dynamics::supports::STATE_LEN;
use bearing_dynamics::{
    Case, Channel, DefectLocation, DefectProfile, NoSink, Quantity, SimulationOptions,
    SimulationReport, Workspace, simulate,
};
use bearing_tests::pedestal_change;

fn run(case: &Case) -> SimulationReport {
    simulate(
        case,
        SimulationOptions::default(),
        &mut Workspace::new(),
        &mut NoSink,
    )
    .unwrap()
}

fn zero_clearance_radial_case() -> Case {
    let mut case = Case::cwru_6205_outer();
    case.defects.clear();
    case.geometry.diametral_clearance = 0.0;
    case.cage_angle = -std::f64::consts::FRAC_PI_2;
    case
}

#[test]
fn stribeck_max_ball_load_under_pure_radial_load() {
    let case = zero_clearance_radial_case();
    let solution = solve_static(&RigidRingModel::new(&case)).unwrap();
    let stribeck = 4.37 * case.operating.radial_load / case.geometry.ball_count as f64;
    let ratio = solution.max_ball_load / stribeck;
    assert!(
        (ratio - 1.0).abs() < 0.03,
        "max ball load {} N is {ratio:.4} of Stribeck's {stribeck} N",
        solution.max_ball_load
    );
    // The ball at the bottom carries it.
    let bottom = solution.ball_loads[0];
    assert_eq!(bottom, solution.max_ball_load);
}

/// Loads that deflect the most loaded ball past the contact law's range
/// are refused, naming the loads; the static load rating is far inside it.
#[test]
fn loads_beyond_the_contact_law_are_refused() {
    let mut case = zero_clearance_radial_case();
    // About the 6205's static load rating (C_0 = 7.8 kN): 0.7 % of D.
    case.operating.radial_load = 7800.0;
    let rated = solve_static(&RigidRingModel::new(&case)).unwrap();
    let model = RigidRingModel::new(&case);
    let deflection = (rated.max_ball_load / model.stiffness()).powf(2.0 / 3.0);
    let share = deflection / case.geometry.ball_diameter;
    assert!((0.004..0.01).contains(&share), "{share}");
    case.operating.axial_load = 1e7;
    let e = solve_static(&RigidRingModel::new(&case)).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("axial 10000000 N") && message.contains("beyond the contact law's range"),
        "{message}"
    );
}

#[test]
fn dynamic_run_settles_onto_the_static_solution() {
    // Released from the unloaded position at rest, with the shaft not
    // turning, the damped system must come to rest at the static solution.
    let mut case = zero_clearance_radial_case();
    case.operating.shaft_speed = 0.0;
    let model = RigidRingModel::new(&case);
    let statics = solve_static(&model).unwrap();
    let system = RigidRingSystem {
        model: &model,
        equilibrium: statics.positions,
    };
    let mut y0 = [0.0; STATE_LEN];
    for (deviation, position) in y0.iter_mut().zip(statics.positions) {
        *deviation = -position;
    }
    let mut stepper = Dopri5::new(
        &system,
        0.0,
        y0,
        Tolerances {
            relative: case.solver.relative_tolerance,
            absolute: system.absolute_tolerances(&case.solver),
        },
        StepLimits {
            // The production path's limit: beyond the stability step a
            // resting bearing is integrated into noise at the tolerance.
            max_step: system.max_step().min(1e-3),
            max_steps: 10_000_000,
        },
    );
    while stepper.time() < 0.3 {
        stepper.step(&system, 0.3).unwrap();
    }
    let y = stepper.state();
    let static_scale = statics
        .positions
        .iter()
        .map(|p| p.abs())
        .fold(0.0, f64::max);
    for i in 0..6 {
        assert!(
            y[i].abs() < 1e-6 * static_scale,
            "coordinate {i} is {:.3e} m from the static solution",
            y[i]
        );
        // Released at about 0.5 m/s of impact speed; the velocity tolerance
        // is 5e-8 m/s per step.
        assert!(
            y[6 + i].abs() < 1e-7,
            "velocity {i} is {:.3e} m/s",
            y[6 + i]
        );
    }
    // And started at the static solution, a full run stays there.
    let report = run(&case);
    for channel in Channel::ALL {
        let d = report.channels.get(channel, Quantity::Displacement);
        assert!(d.peak < 1e-12, "{} moved {:.3e} m", channel.name(), d.peak);
    }
}

fn assert_converged(case: &Case, label: &str) {
    let base = run(case);
    let mut tight = case.clone();
    tight.solver = case.solver.tightened(10.0);
    let tight = run(&tight);
    let (change, what) = pedestal_change(&base, &tight);
    assert!(
        change <= 0.005,
        "{label}: tightening the tolerance tenfold changed {what} by {:.3} %",
        100.0 * change
    );
}

#[test]
fn cwru_6205_outer_is_converged_by_the_half_percent_rule() {
    assert_converged(&Case::cwru_6205_outer(), "cwru-6205-outer");
}

#[test]
fn paper_6307_ball_is_converged_by_the_half_percent_rule() {
    assert_converged(&Case::paper_6307_ball(), "paper-6307-ball");
}

#[test]
fn every_profile_and_defect_kind_is_converged() {
    for profile in [
        DefectProfile::Rectangular,
        DefectProfile::HalfSine,
        DefectProfile::Pivot,
    ] {
        for location in [
            DefectLocation::Outer {
                angle: -std::f64::consts::FRAC_PI_2,
            },
            DefectLocation::Inner { angle: 0.3 },
            DefectLocation::Ball {
                ball: 0,
                spin_phase: std::f64::consts::FRAC_PI_2,
            },
        ] {
            let mut case = Case::cwru_6205_outer();
            case.recording.record_time = 0.2;
            case.defects[0].profile = profile;
            case.defects[0].location = location;
            assert_converged(
                &case,
                &format!("{} {}", location.kind_name(), profile.name()),
            );
        }
    }
}

/// The harmonic order of `peak` over `frequency`, when `peak` is within one
/// bin of a harmonic.
fn harmonic_order(peak: f64, frequency: f64, bin_width: f64) -> Option<usize> {
    (1..=10).find(|&n| (peak - n as f64 * frequency).abs() <= bin_width * 1.01)
}

/// The 6205 of `cwru-6205-outer` at 1797 rpm with one defect, recorded for
/// 1 s: 1 Hz bins separate the cage-rate (12 Hz) sidebands of a defect line.
fn envelope_run(location: DefectLocation) -> (SimulationReport, Vec<f64>, f64) {
    let mut case = Case::cwru_6205_outer();
    case.defects[0].location = location;
    case.recording.record_time = 1.0;
    let mut workspace = Workspace::new();
    let report = simulate(
        &case,
        SimulationOptions::default(),
        &mut workspace,
        &mut NoSink,
    )
    .unwrap();
    let (spectrum, bin_width) = workspace.envelope_spectrum();
    (report, spectrum.to_vec(), bin_width)
}

#[test]
fn envelope_of_an_outer_defect_shows_bpfo() {
    let (report, _, bin) = envelope_run(DefectLocation::Outer {
        angle: -std::f64::consts::FRAC_PI_2,
    });
    let e = report.envelope;
    assert!(
        harmonic_order(e.peak_frequency_hz, report.frequencies.bpfo, bin).is_some(),
        "largest line at {} Hz is not a harmonic of BPFO {} Hz",
        e.peak_frequency_hz,
        report.frequencies.bpfo
    );
    assert!(
        e.bpfo >= 10.0 * e.median,
        "BPFO line {} vs median {}",
        e.bpfo,
        e.median
    );
}

#[test]
fn envelope_of_a_ball_defect_shows_twice_bsf() {
    let (report, _, bin) = envelope_run(DefectLocation::Ball {
        ball: 0,
        spin_phase: std::f64::consts::FRAC_PI_2,
    });
    let e = report.envelope;
    assert!(
        harmonic_order(e.peak_frequency_hz, 2.0 * report.frequencies.bsf, bin).is_some(),
        "largest line at {} Hz is not a harmonic of 2xBSF {} Hz ({e:?})",
        e.peak_frequency_hz,
        2.0 * report.frequencies.bsf
    );
    assert!(
        e.bsf2 >= 10.0 * e.median,
        "2xBSF line {} vs median {}",
        e.bsf2,
        e.median
    );
}

#[test]
fn envelope_of_an_inner_defect_shows_bpfi_with_shaft_sidebands() {
    let (report, spectrum, bin) = envelope_run(DefectLocation::Inner { angle: 0.0 });
    let e = report.envelope;
    let f = report.frequencies;
    assert!(
        e.bpfi >= 10.0 * e.median,
        "BPFI line {} vs median {} ({e:?})",
        e.bpfi,
        e.median
    );
    for sideband in [f.bpfi - f.shaft, f.bpfi + f.shaft] {
        let line = bearing_dynamics::signal::amplitude_at(&spectrum, bin, sideband);
        assert!(
            line >= 5.0 * e.median,
            "sideband at {sideband:.2} Hz is {line} vs median {}",
            e.median
        );
    }
}
