//! `cargo bench -p bearing-dynamics --bench simulate`: what one converged
//! case costs on one thread, and how far its result is from the slow,
//! obviously correct path.
//!
//! A bench binary rather than criterion: the figures that matter are wall
//! milliseconds, right-hand-side evaluations and steps per case, printed
//! next to the two checks that make them meaningful: docs/model.md's convergence
//! rule (`tol10`: the largest change of a pedestal peak or rms when every
//! tolerance is divided by 10) and the deviation of every pedestal
//! statistic (peak, rms, peak-to-peak, crest, kurtosis) from classical RK4
//! at a fixed step of 1/32 of the sample interval (`vs_ref`), and against
//! them the noise floor (`noise`: the largest change of a pedestal peak or
//! rms when every tolerance changes by a part in a million, which leaves
//! only the last bits of the step sizes different; a model whose error
//! depends on where its steps fall shows that error reshuffled there, and
//! its `tol10` is then no measure of convergence). Each case runs
//! several times and the median wall time is reported with the fastest,
//! from which the derived figures are taken; the machines are shared, so
//! compare ratios from one run, not absolute times across runs.
//!
//! Rows: the two docs/model.md cases in both models (`x_rigid` is the wall time
//! over the rigid-ring model's on the same case), then every defect kind
//! and profile on the cwru-6205-outer rig in the rigid-ring model, all on
//! the fastest instruction set the processor runs; then the two docs/model.md
//! cases on the baseline and the fast set in alternating runs; last, the
//! cost of a healthy bearing's surface terms (docs/model.md section 9):
//! the paper-6307 case with waviness and roughness against the same case
//! without, in alternating runs, and the cost of a varying speed and of
//! slip (sections 10 and 11): the cwru-6205-outer case on a ramp against
//! the same case at its mean speed, and slipping (mean slip, then a
//! fluctuating cage, then jittering balls) against the same case without,
//! both models (target at most 1.3x each). `-- surface` and `-- slip` run
//! one of those comparisons alone, `-- cost` both. `-- imex` runs only the
//! ball-resolved model's integrators against each other and the
//! rigid-ring model (also part of the full run).

use bearing_dynamics::ball_resolved::{BallResolvedIntegrator, BallResolvedOptions};
use bearing_dynamics::integrate::rosenbrock::RELINEARISE_EVERY;
use bearing_dynamics::{
    Case, InstructionSet, Integrator, ModelKind, NoSink, PedestalStatistics, Raceway, Roughness,
    SimulationOptions, SimulationReport, Slip, SurfaceTerms, Waviness, WavySurface, Workspace,
    pedestal_deviation, simulate,
};
use std::time::{Duration, Instant};

const REPEATS: usize = 9;
const REFERENCE: Integrator = Integrator::FixedRk4 {
    steps_per_sample: 32,
};

struct Row {
    median_ms: f64,
    /// Simulated time, settling included (s).
    simulated_s: f64,
    fastest_ms: f64,
    report: SimulationReport,
    tol10: f64,
    noise: f64,
    versus_reference: f64,
}

fn measure(case: &Case, workspace: &mut Workspace, repeats: usize) -> Row {
    // One untimed run first: the workspace's buffers and FFT plans are
    // made on a worker's first case, and the core may still be clocking up.
    simulate(case, SimulationOptions::default(), workspace, &mut NoSink)
        .expect("benchmark case runs");
    let mut walls = Vec::with_capacity(repeats);
    let mut report = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let r = simulate(case, SimulationOptions::default(), workspace, &mut NoSink)
            .expect("benchmark case runs");
        walls.push(start.elapsed().as_secs_f64() * 1e3);
        report = Some(r);
    }
    let report = report.expect("at least one run");
    walls.sort_by(f64::total_cmp);
    let mut tight = case.clone();
    tight.solver = case.solver.tightened(10.0);
    let mut nudged = case.clone();
    nudged.solver = case.solver.tightened(1.0 + 1e-6);
    let nudged_report = simulate(
        &nudged,
        SimulationOptions::default(),
        workspace,
        &mut NoSink,
    )
    .expect("nudged run");
    let tight_report =
        simulate(&tight, SimulationOptions::default(), workspace, &mut NoSink).expect("tight run");
    let reference = simulate(
        case,
        SimulationOptions {
            integrator: REFERENCE,
            ..SimulationOptions::default()
        },
        workspace,
        &mut NoSink,
    )
    .expect("reference run");
    Row {
        median_ms: walls[repeats / 2],
        simulated_s: case.recording.settle_time + case.recording.record_time,
        fastest_ms: walls[0],
        tol10: pedestal_deviation(&report, &tight_report, PedestalStatistics::PeakAndRms).0,
        noise: pedestal_deviation(&report, &nudged_report, PedestalStatistics::PeakAndRms).0,
        versus_reference: pedestal_deviation(&report, &reference, PedestalStatistics::All).0,
        report,
    }
}

fn header() {
    println!(
        "{:<22} {:<16} {:>9} {:>8} {:>11} {:>8} {:>8} {:>7} {:>8} {:>8} {:>8} {:>8}",
        "case",
        "model",
        "median_ms",
        "min_ms",
        "ms/sim_s",
        "x_rigid",
        "rhs",
        "steps",
        "rejected",
        "tol10",
        "noise",
        "vs_ref"
    );
}

fn print_row(name: &str, model: ModelKind, row: &Row, x_rigid: f64) {
    println!(
        "{:<22} {:<16} {:>9.2} {:>8.2} {:>11.1} {:>8.2} {:>8} {:>7} {:>8} {:>7.3}% {:>7.4}% {:>7.3}%",
        name,
        model.name(),
        row.median_ms,
        row.fastest_ms,
        row.fastest_ms / row.simulated_s,
        x_rigid,
        row.report.solver.rhs_evals,
        row.report.solver.steps,
        row.report.solver.rejected_steps,
        100.0 * row.tol10,
        100.0 * row.noise,
        100.0 * row.versus_reference,
    );
}

/// Untimed runs before the first timed one, for this long: one run did
/// not do, the first case timed ran 30 % slower than the same case timed
/// minutes later in the same bench, three runs out of three (the core
/// clocking up after the build, or the host).
const WARM_UP: Duration = Duration::from_millis(500);

fn main() {
    let filters: Vec<String> = std::env::args().skip(1).collect();
    let only = |name: &str| filters.iter().any(|a| a == name);
    if only("imex") {
        compare_integrators();
        return;
    }
    if only("surface") || only("slip") || only("cost") {
        if only("surface") || only("cost") {
            compare_surface_terms();
        }
        if only("slip") || only("cost") {
            compare_speed_and_slip();
        }
        return;
    }
    let mut workspace = Workspace::new();
    let warm_up = Instant::now();
    while warm_up.elapsed() < WARM_UP {
        simulate(
            &Case::cwru_6205_outer(),
            SimulationOptions::default(),
            &mut workspace,
            &mut NoSink,
        )
        .expect("warm-up runs");
    }
    println!(
        "The docs/model.md cases (0.55 s simulated, 50 kHz samples), integration loop on {}:",
        workspace.instruction_set().name()
    );
    header();
    for (name, base) in [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
    ] {
        let mut rigid_ms = f64::NAN;
        for model in [ModelKind::RigidRing6Dof, ModelKind::BallResolved] {
            let case = Case {
                model,
                ..base.clone()
            };
            let repeats = if model == ModelKind::RigidRing6Dof {
                REPEATS
            } else {
                3
            };
            let row = measure(&case, &mut workspace, repeats);
            if model == ModelKind::RigidRing6Dof {
                rigid_ms = row.fastest_ms;
            }
            print_row(name, model, &row, row.fastest_ms / rigid_ms);
        }
    }

    println!(
        "\nEvery defect kind and profile on the cwru-6205-outer rig (w = 0.5 mm, H = 0.1 mm):"
    );
    header();
    for (label, case) in Case::cwru_6205_every_kind_and_profile() {
        let row = measure(&case, &mut workspace, REPEATS);
        print_row(&label, ModelKind::RigidRing6Dof, &row, 1.0);
    }
    compare_integrators();
    compare_instruction_sets();
    compare_surface_terms();
    compare_speed_and_slip();
    println!(
        "\nmedian_ms, min_ms: of {REPEATS} runs (3 for ball-resolved), one thread; ms/sim_s and x_rigid: from the fastest run, the one other jobs disturbed least (ms per simulated second; over the rigid-ring model's); rhs: right-hand-side evaluations, the per-sample accelerations included; tol10: docs/model.md's convergence rule (at most 0.5 %); noise: the same change for tolerances changed by a part in a million, the statistics' noise floor (tol10 is an integration error only where it is far above noise); vs_ref: largest deviation of any pedestal statistic from RK4 at 1/32 of the sample interval (target at most 0.5 %)."
    );
}

/// The two docs/model.md cases in the rigid-ring model and in the
/// ball-resolved one with each integrator (and the explicit one at looser
/// tolerances: whether its step is held by accuracy or by stability), in
/// one run: steps, evaluations, the linearly implicit path's block
/// linearisations and 2x2 block solves, the fastest of `REPEATS` runs
/// (runs of the rows alternating), and how far each ball-resolved row's
/// pedestal statistics are from the explicit path's.
fn compare_integrators() {
    let implicit = SimulationOptions {
        ball_resolved: BallResolvedOptions {
            integrator: BallResolvedIntegrator::LinearlyImplicit,
            ..BallResolvedOptions::default()
        },
        ..SimulationOptions::default()
    };
    println!(
        "\nThe integrators on the docs/model.md cases, one thread, fastest of {REPEATS} alternating runs:"
    );
    println!(
        "{:<16} {:<16} {:<22} {:>7} {:>8} {:>8} {:>6} {:>9} {:>8} {:>8} {:>8}",
        "case",
        "model",
        "integrator",
        "steps",
        "rejected",
        "rhs",
        "lin",
        "solves",
        "min_ms",
        "x_rigid",
        "vs_expl"
    );
    for (name, base) in [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
    ] {
        let ball = Case {
            model: ModelKind::BallResolved,
            ..base.clone()
        };
        let loose = |factor: f64| {
            let mut case = ball.clone();
            case.solver = case.solver.tightened(1.0 / factor);
            case
        };
        let rows: Vec<(&str, Case, SimulationOptions)> = vec![
            ("dopri5", base.clone(), SimulationOptions::default()),
            ("dopri5", ball.clone(), SimulationOptions::default()),
            ("dopri5, tol x10", loose(10.0), SimulationOptions::default()),
            (
                "dopri5, tol x100",
                loose(100.0),
                SimulationOptions::default(),
            ),
            ("ros34pw2", ball.clone(), implicit),
        ];
        let mut workspace = Workspace::new();
        let run = |case: &Case, options: SimulationOptions, workspace: &mut Workspace| {
            let start = Instant::now();
            let report = simulate(case, options, workspace, &mut NoSink).expect("case runs");
            (start.elapsed().as_secs_f64() * 1e3, report)
        };
        let mut fastest = vec![f64::INFINITY; rows.len()];
        let mut reports = Vec::new();
        for (_, case, options) in &rows {
            reports.push(run(case, *options, &mut workspace).1);
        }
        for _ in 0..REPEATS {
            for (k, (_, case, options)) in rows.iter().enumerate() {
                fastest[k] = fastest[k].min(run(case, *options, &mut workspace).0);
            }
        }
        let balls = base.geometry.ball_count;
        for (k, (label, case, options)) in rows.iter().enumerate() {
            let report = &reports[k];
            let s = report.solver;
            let (lin, solves) =
                if options.ball_resolved.integrator == BallResolvedIntegrator::LinearlyImplicit {
                    // One linearisation at the start and every
                    // `RELINEARISE_EVERY` accepted steps; a 2x2 solve per
                    // ball for each of four stages and for the error
                    // estimate, per try.
                    (
                        (s.steps / RELINEARISE_EVERY + 1).to_string(),
                        (5 * balls * (s.steps + s.rejected_steps)).to_string(),
                    )
                } else {
                    ("-".to_string(), "-".to_string())
                };
            let versus = if case.model == ModelKind::BallResolved {
                format!(
                    "{:>7.3}%",
                    100.0 * pedestal_deviation(report, &reports[1], PedestalStatistics::All).0
                )
            } else {
                "-".to_string()
            };
            println!(
                "{name:<16} {:<16} {label:<22} {:>7} {:>8} {:>8} {lin:>6} {solves:>9} {:>8.2} {:>8.2} {versus:>8}",
                case.model.name(),
                s.steps,
                s.rejected_steps,
                s.rhs_evals,
                fastest[k],
                fastest[k] / fastest[0],
            );
        }
    }
    println!(
        "lin: block linearisations; solves: 2x2 block solves; vs_expl: largest deviation of any pedestal statistic from the explicit ball-resolved row (target at most 0.5 %)."
    );
}

/// The two docs/model.md cases on the baseline loop and on the fast one, runs
/// alternating so that both see the same host; the ratio is the median of
/// the paired ratios.
fn compare_instruction_sets() {
    let fast = InstructionSet::detected();
    println!(
        "\nThe integration loop compiled for baseline x86-64 and for {}, {REPEATS} alternating pairs:",
        fast.name()
    );
    println!(
        "{:<22} {:>12} {:>12} {:>12} {:>12} {:>9}",
        "case", "baseline_min", "baseline_med", "fast_min", "fast_med", "speed-up"
    );
    let mut baseline_workspace = Workspace::new().with_instruction_set(InstructionSet::Baseline);
    let mut fast_workspace = Workspace::new().with_instruction_set(fast);
    for (name, case) in [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
    ] {
        let time = |workspace: &mut Workspace| {
            let start = Instant::now();
            simulate(&case, SimulationOptions::default(), workspace, &mut NoSink)
                .expect("benchmark case runs");
            start.elapsed().as_secs_f64() * 1e3
        };
        time(&mut baseline_workspace);
        time(&mut fast_workspace);
        let (mut baseline, mut fast, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..REPEATS {
            let b = time(&mut baseline_workspace);
            let f = time(&mut fast_workspace);
            baseline.push(b);
            fast.push(f);
            ratios.push(b / f);
        }
        for v in [&mut baseline, &mut fast, &mut ratios] {
            v.sort_by(f64::total_cmp);
        }
        println!(
            "{name:<22} {:>12.2} {:>12.2} {:>12.2} {:>12.2} {:>8.2}x",
            baseline[0],
            baseline[REPEATS / 2],
            fast[0],
            fast[REPEATS / 2],
            ratios[REPEATS / 2]
        );
    }
}

/// `case` with a waviness harmonic on each raceway and on one ball, and
/// roughness on both raceways (the case format's default 32 harmonics a
/// raceway).
fn with_surface_terms(case: &Case, harmonics: u32, waviness: bool) -> Case {
    let wavy = |surface, order| Waviness {
        surface,
        order,
        amplitude: 0.1e-6,
        phase: 0.5,
    };
    let rough = |raceway| Roughness {
        raceway,
        rms: 0.05e-6,
        correlation_length: 10e-6,
        seed: 1,
        harmonics,
    };
    Case {
        surface: SurfaceTerms {
            waviness: if waviness {
                vec![
                    wavy(WavySurface::Outer, 9),
                    wavy(WavySurface::Inner, 7),
                    wavy(WavySurface::Ball { ball: 0 }, 4),
                ]
            } else {
                Vec::new()
            },
            unbalance: None,
            roughness: if harmonics > 0 {
                vec![rough(Raceway::Outer), rough(Raceway::Inner)]
            } else {
                Vec::new()
            },
        },
        ..case.clone()
    }
}

/// The paper-6307 case with and without waviness and roughness, runs
/// alternating; the ratio is the median of the paired ratios.
fn compare_surface_terms() {
    let variants = [
        ("waviness, 3 harmonics", 0, true),
        ("roughness, 8 a raceway", 8, false),
        ("both, 32 a raceway", 32, true),
    ];
    let mut rows = Vec::new();
    for model in [ModelKind::RigidRing6Dof, ModelKind::BallResolved] {
        for (terms, harmonics, waviness) in variants {
            if model == ModelKind::BallResolved && harmonics != 32 {
                continue;
            }
            let plain = Case {
                model,
                ..Case::paper_6307_ball()
            };
            let surface = with_surface_terms(&plain, harmonics, waviness);
            rows.push((terms.to_string(), plain, surface));
        }
    }
    compare_pairs(
        "Waviness and roughness (docs/model.md section 9) on paper-6307-ball",
        &rows,
    );
}

/// `case` slipping (docs/model.md section 11): `mean` slip, the cage speed
/// fluctuating by `cage_std` over 20 ms, balls jittering by `ball_jitter`
/// of their spacing; the test suite's slipping case is the last of these.
fn slipping(case: &Case, mean: f64, cage_std: f64, ball_jitter: f64) -> Case {
    Case {
        slip: Some(Slip {
            mean,
            cage_std,
            correlation_time: 0.02,
            ball_jitter,
            seed: 1,
        }),
        ..case.clone()
    }
}

/// A varying speed and slip (docs/model.md sections 10 and 11) on
/// cwru-6205-outer against the same case at a constant speed without
/// slip, runs alternating. The ramp (1000 to 2000 rpm over the record,
/// 1000 rpm while settling) is held against the constant speed of its
/// record's mean, 1500 rpm, which passes as many balls over the defect.
fn compare_speed_and_slip() {
    let rpm = 2.0 * std::f64::consts::PI / 60.0;
    let mut rows = Vec::new();
    for model in [ModelKind::RigidRing6Dof, ModelKind::BallResolved] {
        let ramp = Case {
            model,
            ..Case::cwru_6205_outer_ramp()
        };
        let mut steady = Case {
            speed_profile: None,
            ..ramp.clone()
        };
        steady.operating.shaft_speed = 1500.0 * rpm;
        rows.push(("ramp 1000-2000 rpm".to_string(), steady, ramp));
        let plain = Case {
            model,
            ..Case::cwru_6205_outer()
        };
        for (label, mean, cage_std, jitter) in [
            ("slip 1 %", 0.01, 0.0, 0.0),
            ("+ cage 1 %", 0.01, 0.01, 0.0),
            ("+ ball jitter 0.5 %", 0.01, 0.01, 0.005),
        ] {
            let variant = slipping(&plain, mean, cage_std, jitter);
            rows.push((label.to_string(), plain.clone(), variant));
        }
    }
    compare_pairs(
        "A speed ramp and slip (docs/model.md sections 10 and 11) on cwru-6205-outer",
        &rows,
    );
}

/// Each row's variant against its plain case, runs alternating; the ratio
/// is the median of the paired ratios, `rhs_ratio` the ratio of the
/// right-hand-side evaluations (how much of the cost is more steps rather
/// than dearer ones).
fn compare_pairs(title: &str, rows: &[(String, Case, Case)]) {
    println!("\n{title}, {REPEATS} alternating pairs (3 for ball-resolved; target at most 1.3x):");
    println!(
        "{:<16} {:<22} {:>10} {:>10} {:>12} {:>12} {:>9} {:>9}",
        "model",
        "variant",
        "plain_min",
        "plain_med",
        "variant_min",
        "variant_med",
        "rhs_ratio",
        "ratio"
    );
    let mut workspace = Workspace::new();
    for (label, plain, variant) in rows {
        let model = plain.model;
        let rhs = |case: &Case| {
            simulate(
                case,
                SimulationOptions::default(),
                &mut Workspace::new(),
                &mut NoSink,
            )
            .expect("benchmark case runs")
            .solver
            .rhs_evals as f64
        };
        let rhs_ratio = rhs(variant) / rhs(plain);
        let mut time = |case: &Case| {
            let start = Instant::now();
            simulate(
                case,
                SimulationOptions::default(),
                &mut workspace,
                &mut NoSink,
            )
            .expect("benchmark case runs");
            start.elapsed().as_secs_f64() * 1e3
        };
        time(plain);
        time(variant);
        let pairs = if model == ModelKind::RigidRing6Dof {
            REPEATS
        } else {
            3
        };
        let (mut without, mut with, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..pairs {
            let p = time(plain);
            let s = time(variant);
            without.push(p);
            with.push(s);
            ratios.push(s / p);
        }
        for v in [&mut without, &mut with, &mut ratios] {
            v.sort_by(f64::total_cmp);
        }
        println!(
            "{:<16} {label:<22} {:>10.2} {:>10.2} {:>12.2} {:>12.2} {rhs_ratio:>8.2}x {:>8.2}x",
            model.name(),
            without[0],
            without[pairs / 2],
            with[0],
            with[pairs / 2],
            ratios[pairs / 2]
        );
    }
}
