//! Sweep throughput: a fixed sweep of 40 short cases on 1 and 2 threads,
//! Parquet output on, best of 3 runs each; prints cases per second, the
//! cores kept busy (process CPU time over wall time, from /proc on Linux)
//! and the speed-up. Other processes competing for the cores (the load
//! average is printed) lower the speed-up, not the cores-busy figure.
//!
//!     cargo bench -p bearing-sweep --bench throughput

use bearing_sweep::progress::Quiet;
use bearing_sweep::{Plan, RunOptions, Shard, SpecSource, run_sweep};
use std::time::Instant;

const SPEC: &str = r#"
[base.bearing]
name = "6205"
[base.operating]
speed_rpm = 1797
radial_load_n = 500
[[base.defects]]
kind = "outer"
width_mm = 0.5
depth_mm = 0.1
[base.simulation]
settle_s = 0.05
record_s = 0.25

[[axes]]
path = "defects[0].kind"
values = ["outer", "inner"]

[[axes]]
path = "defects[0].width_mm"
values = [0.3, 0.6]

[[axes]]
path = "operating.speed_rpm"
linspace = { start = 600, stop = 3000, num = 10 }
"#;

const REPEATS: usize = 3;

fn main() {
    let plan = Plan::build(&SpecSource::toml(SPEC)).expect("the bench spec is valid");
    let dir = tempfile::tempdir().expect("a temporary folder");
    println!(
        "sweep throughput: {} cases (6205, record 0.25 s at 50 kHz), Parquet output on, best of {REPEATS}",
        plan.len()
    );
    if let Some(load) = load_average() {
        println!(
            "  load average before the runs: {load} (on {} cores)",
            cores()
        );
    }
    let mut rates = Vec::new();
    for threads in [1, 2] {
        let mut best = f64::INFINITY;
        let mut busy = None;
        for repeat in 0..REPEATS {
            let options = RunOptions {
                out: dir.path().join(format!("t{threads}-{repeat}.parquet")),
                threads,
                shard: Shard::ALL,
                resume: false,
                force: true,
            };
            let cpu = cpu_seconds();
            let start = Instant::now();
            let summary = run_sweep(&plan, &options, &mut Quiet).expect("the sweep runs");
            let seconds = start.elapsed().as_secs_f64();
            assert_eq!((summary.rows, summary.failed), (plan.len() as u64, 0));
            if seconds < best {
                best = seconds;
                busy = cpu.zip(cpu_seconds()).map(|(a, b)| (b - a) / seconds);
            }
        }
        let rate = plan.len() as f64 / best;
        let busy = busy.map_or(String::new(), |b| format!(", {b:.2} cores busy"));
        println!(
            "  {threads} thread{}: {:>3} cases in {best:.3} s = {rate:.1} cases/s{busy}",
            if threads == 1 { " " } else { "s" },
            plan.len()
        );
        rates.push(rate);
    }
    println!("  speed-up, 2 threads over 1: {:.2}x", rates[1] / rates[0]);
}

/// User and system CPU time of this process (s), from /proc/self/stat.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name, which is in parentheses.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    // USER_HZ is 100 on every Linux this runs on.
    Some(ticks / 100.0)
}

fn load_average() -> Option<String> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    Some(
        text.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" "),
    )
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
