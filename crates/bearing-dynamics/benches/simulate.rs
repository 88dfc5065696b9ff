//! `cargo bench -p bearing-dynamics --bench simulate`: the cost of one
//! converged case of MODEL.md section 7, on one thread.
//!
//! A bench binary rather than criterion: the figures that matter are wall
//! seconds and right-hand-side evaluations per simulated second, next to
//! the convergence check that makes them meaningful, printed in one table.
//! Each case runs several times and the median wall time is reported; the
//! machines are shared, so compare ratios from one run, not absolute times
//! across runs.

use bearing_dynamics::{Case, Channel, NoSink, Quantity, SimulationReport, Workspace, simulate};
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
        "{:<18} {:>9} {:>14} {:>14} {:>9} {:>9} {:>12}",
        "case", "wall_ms", "wall_s/sim_s", "rhs/sim_s", "steps", "rejected", "tol10_change"
    );
    let mut workspace = Workspace::new();
    for (name, case) in [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
    ] {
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
        println!(
            "{:<18} {:>9.2} {:>14.4} {:>14.3e} {:>9} {:>9} {:>11.4}%",
            name,
            wall * 1e3,
            wall / simulated,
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
