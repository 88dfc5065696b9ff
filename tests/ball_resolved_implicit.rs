//! The ball-resolved model's linearly implicit path (ROS34PW2 with each
//! ball's contacts as a block, docs/ball-resolved-model.md section 8) held
//! to the explicit one: every pedestal statistic within 0.5 % and every
//! resonator statistic within 1 %, on both benchmark cases and on an
//! inner-ring, a ball and a rectangular outer-ring defect.

use bearing_dynamics::ball_resolved::{BallResolvedIntegrator, BallResolvedOptions};
use bearing_dynamics::record::comparison_floor;
use bearing_dynamics::{
    Case, Channel, ModelKind, NoSink, PedestalStatistics, Quantity, SimulationOptions,
    SimulationReport, Workspace, pedestal_deviation, simulate,
};

fn run(case: &Case, integrator: BallResolvedIntegrator) -> SimulationReport {
    let options = SimulationOptions {
        ball_resolved: BallResolvedOptions {
            integrator,
            ..BallResolvedOptions::default()
        },
        ..SimulationOptions::default()
    };
    simulate(case, options, &mut Workspace::new(), &mut NoSink).unwrap()
}

/// The largest relative difference of a resonator statistic of `a` from
/// `b`, with docs/model.md's floors, and which.
fn resonator_deviation(a: &SimulationReport, b: &SimulationReport) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for quantity in Quantity::ALL {
        let floor = comparison_floor(quantity);
        let (sa, sb) = (
            a.channels.get(Channel::ResonatorY, quantity),
            b.channels.get(Channel::ResonatorY, quantity),
        );
        if sa.rms < floor && sb.rms < floor {
            continue;
        }
        for (name, va, vb) in [
            ("peak", sa.peak, sb.peak),
            ("rms", sa.rms, sb.rms),
            ("p2p", sa.p2p, sb.p2p),
            ("crest", sa.crest, sb.crest),
            ("kurtosis", sa.kurtosis, sb.kurtosis),
        ] {
            let change = (va - vb).abs() / vb.abs();
            if change > worst.0 || change.is_nan() {
                worst = (change, format!("{} {name}", quantity.name()));
            }
        }
    }
    worst
}

#[test]
fn linearly_implicit_path_holds_the_explicit_statistics() {
    let every = Case::cwru_6205_every_kind_and_profile();
    let pick = |label: &str| {
        every
            .iter()
            .find(|(l, _)| l == label)
            .unwrap_or_else(|| panic!("no case {label}"))
            .1
            .clone()
    };
    let cases = [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
        ("inner pivot", pick("inner pivot")),
        ("ball pivot", pick("ball pivot")),
        ("outer rectangular", pick("outer rectangular")),
    ];
    let mut failures = Vec::new();
    for (name, case) in cases {
        let case = Case {
            model: ModelKind::BallResolved,
            ..case
        };
        let explicit = run(&case, BallResolvedIntegrator::Explicit);
        let implicit = run(&case, BallResolvedIntegrator::LinearlyImplicit);
        let (pedestal, what) = pedestal_deviation(&implicit, &explicit, PedestalStatistics::All);
        let (resonator, which) = resonator_deviation(&implicit, &explicit);
        eprintln!(
            "{name}: pedestal {:.3} % ({what}), resonator {:.3} % ({which}); steps {} against {}",
            100.0 * pedestal,
            100.0 * resonator,
            implicit.solver.steps,
            explicit.solver.steps
        );
        if !(pedestal <= 0.005 && resonator <= 0.01) {
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "beyond the bounds: {failures:?}");
}
