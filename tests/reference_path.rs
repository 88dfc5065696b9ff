//! The adaptive integrator against the slow, obviously correct path:
//! classical RK4 at a fixed step of 1/32 of the sample interval
//! (0.625 us; the rectangular profile's jumps make RK4 first order, and at
//! 1/8 the reference itself is 0.25 % off), landing on every sample. Every
//! pedestal statistic (peak, rms,
//! peak-to-peak, crest factor, kurtosis of x_p and y_p displacement,
//! velocity and acceleration) must agree within 0.5 % for every defect
//! kind and profile, at the default tolerances.

use bearing_dynamics::{
    Case, Integrator, NoSink, PedestalStatistics, SimulationOptions, SimulationReport, Workspace,
    pedestal_deviation, simulate,
};
use std::collections::HashSet;

const REFERENCE: Integrator = Integrator::FixedRk4 {
    steps_per_sample: 32,
};

fn run(case: &Case, integrator: Integrator) -> SimulationReport {
    simulate(
        case,
        SimulationOptions {
            integrator,
            ..SimulationOptions::default()
        },
        &mut Workspace::new(),
        &mut NoSink,
    )
    .expect("case runs")
}

fn check(label: &str, case: &Case) -> f64 {
    let fast = run(case, Integrator::Adaptive);
    let reference = run(case, REFERENCE);
    let (deviation, what) = pedestal_deviation(&fast, &reference, PedestalStatistics::All);
    println!(
        "{label:<32} {:>6} steps vs {:>7}: {:.4} % ({what})",
        fast.solver.steps,
        reference.solver.steps,
        100.0 * deviation
    );
    assert!(
        deviation <= 5e-3,
        "{label}: the adaptive path is {:.3} % from the reference ({what})",
        100.0 * deviation
    );
    deviation
}

#[test]
fn adaptive_path_matches_the_fixed_step_reference_for_every_kind_and_profile() {
    let cases = Case::cwru_6205_every_kind_and_profile();
    let kinds_and_profiles: HashSet<(&str, &str)> = cases
        .iter()
        .map(|(_, c)| {
            (
                c.defects[0].location.kind_name(),
                c.defects[0].profile.name(),
            )
        })
        .collect();
    assert_eq!(kinds_and_profiles.len(), 9, "3 kinds x 3 profiles");
    for (label, mut case) in cases {
        case.recording.record_time = 0.2;
        check(&label, &case);
    }
}

#[test]
fn adaptive_path_matches_the_reference_on_the_benchmark_cases() {
    let mut paper = Case::paper_6307_ball();
    paper.recording.record_time = 0.2;
    check("paper-6307-ball", &paper);
    let mut healthy = Case::paper_6307_ball();
    healthy.recording.record_time = 0.2;
    healthy.defects.clear();
    // The healthy bearing's pedestal sits under the floors: nothing to
    // compare, and the comparison must say so rather than divide by zero.
    assert_eq!(check("paper-6307 healthy", &healthy), 0.0);
}
