//! `cargo run --release -p bearing-dynamics --example tolerance_scan -- 1 3 10`:
//! steps and the deviation of every pedestal statistic from the fixed-step
//! reference (RK4 at 1/32 of the sample interval) for each defect kind and
//! profile, with every tolerance loosened by each factor given; how the
//! default tolerances were chosen (docs/performance.md).
use bearing_dynamics::{
    Case, Defect, DefectLocation, DefectProfile, Integrator, NoSink, PedestalStatistics, Workspace,
    pedestal_deviation, simulate_using,
};
use std::f64::consts::FRAC_PI_2;

fn main() {
    let mut ws = Workspace::new();
    let loosen: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    for (kind, location) in [
        ("outer", DefectLocation::Outer { angle: -FRAC_PI_2 }),
        ("inner", DefectLocation::Inner { angle: 0.0 }),
        (
            "ball",
            DefectLocation::Ball {
                ball: 0,
                spin_phase: FRAC_PI_2,
            },
        ),
    ] {
        for profile in [
            DefectProfile::Rectangular,
            DefectProfile::HalfSine,
            DefectProfile::Pivot,
        ] {
            let mut case = Case::cwru_6205_outer();
            case.recording.record_time = 0.2;
            case.defects = vec![Defect {
                location,
                width: 0.5e-3,
                depth: 0.1e-3,
                profile,
            }];
            let r8 = simulate_using(
                &case,
                Integrator::FixedRk4 {
                    steps_per_sample: 8,
                },
                &mut ws,
                &mut NoSink,
            )
            .unwrap();
            let r32 = simulate_using(
                &case,
                Integrator::FixedRk4 {
                    steps_per_sample: 32,
                },
                &mut ws,
                &mut NoSink,
            )
            .unwrap();
            let (d_ref, _) = pedestal_deviation(&r8, &r32, PedestalStatistics::All);
            print!(
                "{kind:<6}{:<12} ref8 vs ref32 {:.4}% |",
                profile.name(),
                100.0 * d_ref
            );
            for &l in &loosen {
                let mut c = case.clone();
                c.solver = case.solver.tightened(1.0 / l);
                let a = simulate_using(&c, Integrator::Adaptive, &mut ws, &mut NoSink).unwrap();
                let (d, _) = pedestal_deviation(&a, &r32, PedestalStatistics::All);
                print!(" x{l}: {:>5} st {:.3}%", a.solver.steps, 100.0 * d);
            }
            println!();
        }
    }
}
