//! `cargo run --release -p bearing-dynamics --example profile_case -- CASE N`:
//! runs one benchmark case N times, for `perf record`. CASE is
//! `cwru-6205-outer` or `paper-6307-ball`, either with `-ball-resolved`
//! appended for the ball-resolved model, and any of them with `-noisy`
//! appended for measurement noise at 10 dB (what `[noise]` costs).
use bearing_dynamics::{
    Case, MeasurementNoise, NoSink, NoiseLevel, SimulationOptions, Workspace, simulate,
};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "cwru-6205-outer".into());
    let repeats: usize = args.next().map_or(50, |n| n.parse().expect("repeat count"));
    let (base, noisy) = match name.strip_suffix("-noisy") {
        Some(base) => (base, true),
        None => (name.as_str(), false),
    };
    let mut case = match base {
        "cwru-6205-outer" => Case::cwru_6205_outer(),
        "paper-6307-ball" => Case::paper_6307_ball(),
        "cwru-6205-outer-ball-resolved" => Case {
            model: bearing_dynamics::ModelKind::BallResolved,
            ..Case::cwru_6205_outer()
        },
        "paper-6307-ball-ball-resolved" => Case {
            model: bearing_dynamics::ModelKind::BallResolved,
            ..Case::paper_6307_ball()
        },
        other => panic!("unknown case {other}"),
    };
    if noisy {
        case.noise = Some(MeasurementNoise {
            level: NoiseLevel::SignalToNoise { snr_db: 10.0 },
            seed: 0,
        });
    }
    let mut workspace = Workspace::new();
    let mut steps = 0;
    let mut walls = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let start = std::time::Instant::now();
        let report = simulate(
            &case,
            SimulationOptions::default(),
            &mut workspace,
            &mut NoSink,
        )
        .expect("case runs");
        walls.push(start.elapsed().as_secs_f64() * 1e3);
        steps = report.solver.steps;
    }
    walls.sort_by(f64::total_cmp);
    println!(
        "{name}: min {:.2} ms, median {:.2} ms per case, {steps} steps",
        walls[0],
        walls[repeats / 2]
    );
}
