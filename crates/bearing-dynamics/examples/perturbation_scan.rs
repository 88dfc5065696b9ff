//! `cargo run --release -p bearing-dynamics --example perturbation_scan`:
//! how far the pedestal statistics of the two docs/model.md cases move when the
//! tolerances change by a part in a million, a thousand and ten, for each
//! model. A change of a part in a million alters nothing but the last bits
//! of the step sizes, so what it moves is the noise floor of a statistic:
//! a model whose error shrinks smoothly with the tolerance shows
//! differences far below its tenfold figure (`tol10`); one whose error
//! depends on where its steps fall (steps that straddle a defect's edges,
//! with no event there) shows differences as large as `tol10`, which is
//! then no measure of convergence.
use bearing_dynamics::{
    Case, ModelKind, NoSink, PedestalStatistics, SimulationOptions, Workspace, pedestal_deviation,
    simulate,
};

fn main() {
    let mut workspace = Workspace::new();
    for (name, case) in [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
    ] {
        for model in [ModelKind::RigidRing6Dof, ModelKind::BallResolved] {
            let case = Case {
                model,
                ..case.clone()
            };
            let mut run = |case: &Case| {
                simulate(
                    case,
                    SimulationOptions::default(),
                    &mut workspace,
                    &mut NoSink,
                )
                .expect("the docs/model.md cases run")
            };
            let base = run(&case);
            print!("{name:<16} {:<16}", model.name());
            for factor in [1.0 + 1e-6, 1.0 - 1e-6, 1.001, 1.1, 10.0] {
                let mut perturbed = case.clone();
                perturbed.solver = case.solver.tightened(factor);
                let other = run(&perturbed);
                let (peak_rms, which) =
                    pedestal_deviation(&other, &base, PedestalStatistics::PeakAndRms);
                print!(
                    " | x{factor}: {:.4}% ({which}, {} steps)",
                    100.0 * peak_rms,
                    other.solver.steps as i64 - base.solver.steps as i64
                );
            }
            println!();
        }
    }
}
