//! `cargo bench -p bearing-dynamics --bench simulate`: the cost of one
//! converged case of MODEL.md section 7, on one thread, in each model
//! (`x_rigid`: wall time per simulated second over the rigid-ring model's
//! on the same case).
//!
//! A bench binary rather than criterion: the figures that matter are wall
//! seconds and right-hand-side evaluations per simulated second, next to
//! the convergence check that makes them meaningful, printed in one table.
//! Each case runs several times and the median wall time is reported; the
//! machines are shared, so compare ratios from one run, not absolute times
//! across runs.

use bearing_dynamics::{
    Case, Channel, ModelKind, NoSink, Quantity, SimulationReport, Workspace, simulate,
};
use std::time::Instant;

const REPEATS: usize = 9;

fn pedestal_change(a: &SimulationReport, b: &SimulationReport) -> f64 {
    let mut worst: f64 = 0.0;
    for channel in [Channel::PedestalX, Channel::PedestalY] {
        for quantity in Quantity::ALL {
            let (x, y) = (
                a.channels.get(channel, quantity),
                b.channels.get(channel, quantity),
            );
            for (u, v) in [(x.peak, y.peak), (x.rms, y.rms)] {
                if v.abs() > 0.0 {
                    worst = worst.max((u - v).abs() / v.abs());
                }
            }
        }
    }
    worst
}

fn main() {
    println!(
        "{:<18} {:<16} {:>9} {:>14} {:>8} {:>14} {:>9} {:>9} {:>12}",
        "case",
        "model",
        "wall_ms",
        "wall_s/sim_s",
        "x_rigid",
        "rhs/sim_s",
        "steps",
        "rejected",
        "tol10_change"
    );
    let mut workspace = Workspace::new();
    let mut rigid_cost = f64::NAN;
    let cases = [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
    ];
    for ((name, base), model) in cases
        .iter()
        .flat_map(|c| [ModelKind::RigidRing6Dof, ModelKind::BallResolved].map(|model| (c, model)))
    {
        let case = Case {
            model,
            ..base.clone()
        };
        let simulated = case.recording.settle_time + case.recording.record_time;
        let mut walls = Vec::with_capacity(REPEATS);
        let mut report = None;
        for _ in 0..REPEATS {
            let start = Instant::now();
            let r = simulate(&case, &mut workspace, &mut NoSink).expect("benchmark case runs");
            walls.push(start.elapsed().as_secs_f64());
            report = Some(r);
        }
        let report = report.expect("at least one run");
        walls.sort_by(f64::total_cmp);
        let wall = walls[REPEATS / 2];
        let mut tight = case.clone();
        tight.solver = case.solver.tightened(10.0);
        let tight_report = simulate(&tight, &mut workspace, &mut NoSink).expect("tight run");
        let cost = wall / simulated;
        // The rigid-ring row of each case comes first.
        if model == ModelKind::RigidRing6Dof {
            rigid_cost = cost;
        }
        println!(
            "{:<18} {:<16} {:>9.2} {:>14.4} {:>8.2} {:>14.3e} {:>9} {:>9} {:>11.4}%",
            name,
            model.name(),
            wall * 1e3,
            cost,
            cost / rigid_cost,
            report.solver.rhs_evals as f64 / simulated,
            report.solver.steps,
            report.solver.rejected_steps,
            100.0 * pedestal_change(&report, &tight_report),
        );
    }
    println!(
        "\nwall_ms: median of {REPEATS} runs, one thread; tol10_change: largest change of a pedestal peak or rms when every tolerance is divided by 10 (MODEL.md's rule: at most 0.5 %)."
    );
}
