//! `cargo run --release -p bearing-dynamics --example kernel_latency`:
//! nanoseconds per right-hand-side evaluation of the two docs/model.md cases,
//! once as a chain (each evaluation's input depends on the previous
//! output, as the stages of a Runge-Kutta step do) and once with inputs
//! known in advance. Equal figures mean an evaluation is bound by how much
//! work it is, not by the latency of its dependency chain, so interleaving
//! two cases in one thread would not hide any of it (docs/performance.md).
//! The same again for the evaluation inside a step between defect passages
//! in the AVX2 copy of the integration loop, where the processor has it.
use bearing_dynamics::Case;
use bearing_dynamics::integrate::{FastPath, OdeSystem, Stretch};
use bearing_dynamics::rigid_ring::{RigidRingModel, RigidRingSystem, solve_static};
use bearing_dynamics::supports::STATE_LEN;
use std::hint::black_box;

const EVALUATIONS: usize = 2_000_000;

fn main() {
    for (name, case) in [
        ("cwru-6205-outer", Case::cwru_6205_outer()),
        ("paper-6307-ball", Case::paper_6307_ball()),
    ] {
        let model = RigidRingModel::new(&case);
        let statics = solve_static(&model).expect("the docs/model.md cases have a static solution");
        let system = RigidRingSystem {
            model: &model,
            equilibrium: statics.positions,
        };
        let aligned = case.operating.axial_load == 0.0;
        // Deviations of a few nanometres and nanometres per second; with
        // no axial load the grooves stay aligned (z = 0), as in a run.
        let states: Vec<[f64; STATE_LEN]> = (0..1024)
            .map(|k| {
                let mut y: [f64; STATE_LEN] =
                    std::array::from_fn(|i| 1e-8 * ((k * 7 + i * 13) % 17) as f64 / 17.0);
                if aligned {
                    y[2] = 0.0;
                    y[8] = 0.0;
                }
                y
            })
            .collect();
        let time = |k: usize| 0.01 + k as f64 * 1e-7;
        for _ in 0..3 {
            let (chained, independent) =
                chained_and_independent(&states, time, |t, y, dydt| system.rhs(t, y, dydt));
            println!(
                "{name}: chained {chained:.1} ns, independent {independent:.1} ns per evaluation"
            );
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            for _ in 0..3 {
                // SAFETY: AVX2 and FMA were detected just above.
                let (chained, independent) = unsafe { in_step_avx2(&system, &states) };
                // SAFETY: as above.
                let pair = unsafe { two_chains_avx2(&system, &states) };
                println!(
                    "{name}, in a step between passages, AVX2+FMA: chained {chained:.1} ns, \
                     independent {independent:.1} ns, two chains side by side {pair:.1} ns \
                     per evaluation"
                );
            }
        }
    }
}

/// Nanoseconds per evaluation of `rhs`, as a chain (each input depends on
/// the previous output) and with the inputs known in advance. Inlined into
/// its caller, so that it runs with the caller's instruction set.
#[inline(always)]
fn chained_and_independent(
    states: &[[f64; STATE_LEN]],
    time: impl Fn(usize) -> f64,
    rhs: impl Fn(f64, &[f64; STATE_LEN], &mut [f64; STATE_LEN]),
) -> (f64, f64) {
    let mut y = states[0];
    let mut dydt = [0.0; STATE_LEN];
    let start = std::time::Instant::now();
    for k in 0..EVALUATIONS {
        rhs(time(k), &y, &mut dydt);
        // A dependency on the output that leaves the state as it is.
        for i in 0..STATE_LEN {
            y[i] = states[k & 1023][i] + 1e-30 * dydt[i];
        }
    }
    let chained = start.elapsed().as_secs_f64() / EVALUATIONS as f64 * 1e9;
    black_box(y);
    let mut sum = 0.0;
    let start = std::time::Instant::now();
    for k in 0..EVALUATIONS {
        rhs(time(k), &states[k & 1023], &mut dydt);
        // Every component, so that no part of the evaluation is dead code
        // (the resonator's row alone needs no contact force).
        sum += dydt.iter().sum::<f64>();
    }
    let independent = start.elapsed().as_secs_f64() / EVALUATIONS as f64 * 1e9;
    black_box(sum);
    (chained, independent)
}

/// The evaluation as the integration loop runs it between defect passages:
/// inside one step (its context taken once), the healthy bearing, compiled
/// for AVX2 and FMA as the integration loop's fast copy is.
#[target_feature(enable = "avx2,fma")]
fn in_step_avx2(system: &RigidRingSystem, states: &[[f64; STATE_LEN]]) -> (f64, f64) {
    let start_time = 0.01;
    let step = system.step_context(Stretch::Healthy, start_time);
    // Times inside a step of 40 us, as DOPRI5's stages are.
    chained_and_independent(
        states,
        |k| start_time + (k % 8) as f64 * 5e-6,
        |t, y, dydt| system.rhs_in::<true>(&step, t, y, dydt),
    )
}

/// [`in_step_avx2`]'s chained evaluation as two independent chains side by
/// side in one loop: were an evaluation bound by its chain's latency, the
/// two would overlap and each would take less (what running two cases
/// interleaved in one thread would gain).
#[target_feature(enable = "avx2,fma")]
fn two_chains_avx2(system: &RigidRingSystem, states: &[[f64; STATE_LEN]]) -> f64 {
    let start_time = 0.01;
    let step = system.step_context(Stretch::Healthy, start_time);
    let time = |k: usize| start_time + (k % 8) as f64 * 5e-6;
    let mut a = states[0];
    let mut b = states[1];
    let mut da = [0.0; STATE_LEN];
    let mut db = [0.0; STATE_LEN];
    let start = std::time::Instant::now();
    for k in 0..EVALUATIONS / 2 {
        system.rhs_in::<true>(&step, time(k), &a, &mut da);
        system.rhs_in::<true>(&step, time(k + 3), &b, &mut db);
        for i in 0..STATE_LEN {
            a[i] = states[k & 1023][i] + 1e-30 * da[i];
            b[i] = states[(k + 7) & 1023][i] + 1e-30 * db[i];
        }
    }
    let ns = start.elapsed().as_secs_f64() / EVALUATIONS as f64 * 1e9;
    black_box((a, b));
    ns
}
