//! `cargo run --release -p bearing-dynamics --example tolerance_scan -- 1 3 10`:
//! steps and the deviation of every pedestal statistic from the fixed-step
//! reference (RK4 at 1/32 of the sample interval) for each defect kind and
//! profile on the cwru-6205-outer rig and for paper-6307-ball, 0.2 s
//! records, with every default tolerance loosened by each factor given; how
//! the default tolerances were chosen (docs/performance.md). The first
//! column is the reference at 1/8 of the sample interval against 1/32: the
//! reference's own error.
use bearing_dynamics::{
    Case, Defect, DefectLocation, DefectProfile, Integrator, NoSink, PedestalStatistics,
    SimulationOptions, Workspace, pedestal_deviation, simulate,
};
use std::f64::consts::FRAC_PI_2;

fn cases() -> Vec<(String, Case)> {
    let mut cases: Vec<(String, Case)> = Case::cwru_6205_every_kind_and_profile()
        .into_iter()
        .map(|(label, case)| (format!("6205 {label}"), case))
        .collect();
    // Corners of sweeps/doe-6205.toml: the widest pits at the highest
    // speed and load, the narrowest at the lowest.
    for (kind, location, profile, width, speed_rpm, load) in [
        (
            "inner",
            DefectLocation::Inner { angle: 0.0 },
            DefectProfile::Rectangular,
            1.0e-3,
            3300.0,
            1500.0,
        ),
        (
            "ball",
            DefectLocation::Ball {
                ball: 0,
                spin_phase: FRAC_PI_2,
            },
            DefectProfile::Rectangular,
            1.0e-3,
            3300.0,
            1500.0,
        ),
        (
            "outer",
            DefectLocation::Outer { angle: -FRAC_PI_2 },
            DefectProfile::Pivot,
            1.0e-3,
            3300.0,
            1500.0,
        ),
        (
            "outer",
            DefectLocation::Outer { angle: -FRAC_PI_2 },
            DefectProfile::Pivot,
            0.1e-3,
            600.0,
            200.0,
        ),
    ] {
        let mut case = Case::cwru_6205_outer();
        case.defects = vec![Defect {
            location,
            width,
            depth: 0.1e-3,
            profile,
        }];
        case.operating.shaft_speed = speed_rpm * std::f64::consts::PI / 30.0;
        case.operating.radial_load = load;
        cases.push((
            format!(
                "6205 {kind} {} {}mm {speed_rpm}rpm {load}N",
                profile.name(),
                width * 1e3
            ),
            case,
        ));
    }
    let paper = Case::paper_6307_ball();
    let mut rectangular = paper.clone();
    rectangular.defects[0].profile = DefectProfile::Rectangular;
    cases.push(("paper-6307-ball".into(), paper));
    cases.push(("paper-6307-ball rectangular".into(), rectangular));
    cases
}

fn main() {
    let mut ws = Workspace::new();
    let factors: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a tolerance factor"))
        .collect();
    let mut run = |case: &Case, integrator| {
        simulate(
            case,
            SimulationOptions {
                integrator,
                ..SimulationOptions::default()
            },
            &mut ws,
            &mut NoSink,
        )
        .expect("the case runs")
    };
    for (label, mut case) in cases() {
        case.recording.record_time = 0.2;
        let coarse = run(
            &case,
            Integrator::FixedRk4 {
                steps_per_sample: 8,
            },
        );
        let reference = run(
            &case,
            Integrator::FixedRk4 {
                steps_per_sample: 32,
            },
        );
        let (own_error, _) = pedestal_deviation(&coarse, &reference, PedestalStatistics::All);
        print!("{label:<30} ref {:.3}% |", 100.0 * own_error);
        for &factor in &factors {
            let mut loose = case.clone();
            loose.solver = case.solver.tightened(1.0 / factor);
            let fast = run(&loose, Integrator::Adaptive);
            let (deviation, _) = pedestal_deviation(&fast, &reference, PedestalStatistics::All);
            print!(
                " x{factor}: {:>5} steps {:.3}%",
                fast.solver.steps,
                100.0 * deviation
            );
        }
        println!();
    }
}
