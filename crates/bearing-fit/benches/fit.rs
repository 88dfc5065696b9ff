//! The cost of a fit (issue 28): cases a second and the total time of the
//! synthetic-truth fits of `tests/fit.rs`, on one thread and on every
//! core, in one run.
//!
//!     cargo bench --workspace --locked --bench fit

#[path = "../tests/synthetic/mod.rs"]
mod synthetic;

use std::time::Instant;

fn main() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("A fit of a width and the resonator's stiffness (docs/fit.md), 0.5 s records:");
    println!(
        "{:<6} {:>8} {:>8} {:>6} {:>10} {:>10} {:>10}",
        "pit", "width", "threads", "cases", "total_s", "cases/s", "per_case_ms"
    );
    for (kind, truth, grid) in [
        ("outer", 0.62, [0.3, 0.45, 0.6, 0.75, 0.9]),
        ("inner", 0.33, [0.2, 0.3, 0.4, 0.5, 0.6]),
    ] {
        for threads in [1, cores] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a pool");
            let start = Instant::now();
            let (_, _, json) = pool.install(|| synthetic::fitted(kind, truth, &grid));
            let total = start.elapsed().as_secs_f64();
            let cases = json["cases"].as_u64().unwrap_or(0) as f64;
            println!(
                "{kind:<6} {truth:>8} {threads:>8} {cases:>6} {total:>10.2} {:>10.1} {:>10.2}",
                cases / total,
                1e3 * total / cases
            );
        }
    }
}
