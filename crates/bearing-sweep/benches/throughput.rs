//! Sweep figures for the "Speed" issue, in one run: does a sweep scale to
//! both cores, how fast is a plan built, and does its memory stay flat
//! however many cases it has?
//!
//! Throughput is measured on the shipped designs (`sweeps/lhs-6205.toml`,
//! `sweeps/doe-6205.toml`) the way `bearing sweep` runs them, with the
//! indicatif bar and the Parquet writer on, so their cost is in the figure
//! rather than assumed away. The machine's 2 cores are shared with other
//! jobs, so 1 and 2 threads take turns in pairs and every run is printed
//! beside the best and the median of the paired ratios, with the load
//! average, the cores this process kept busy (CPU time over wall time), its
//! CPU time a case and its peak resident set: few cores busy means other
//! jobs took them, more CPU a case on 2 threads means each core got slower.
//! Each run's time is split into the cases (the progress reporter's start
//! to finish) and the serial rest (setup, combining the parts into the
//! table), which cannot scale. Between them, the same cases run on 1 and 2
//! bare threads (a loop of `simulate` each, nothing else): what the machine
//! itself gives two workers, so the sweep's speed-up can be read against
//! that ceiling rather than against an ideal 2x that a shared host may not
//! offer.
//!
//! Memory must not grow with the number of cases: a plan keeps a few words
//! per case, and a worker reuses one workspace for the whole sweep. Building
//! a 1,000,000-case plan (on 1 and 2 threads) shows the first and how fast
//! planning is; a 3,000-case sweep, its memory sampled every 300 cases,
//! checks the second and fails the bench when the growth after warm-up
//! passes a bound per worker. The resident set (from /proc, Linux; "n/a"
//! elsewhere) is what a cluster's memory limit sees, but it also moves with
//! memory the allocator keeps free, so a small leak can hide in it; the
//! bytes allocated and not freed, counted by this binary's allocator,
//! cannot hide one. Both are printed and bounded.
//!
//!     cargo bench --workspace --bench throughput            # all of it
//!     cargo bench --workspace --bench throughput -- plan    # or sweep, flatness

use bearing_dynamics::{Case, NoSink, SimulationOptions, Workspace, simulate};
use bearing_sweep::progress::{Bar, Progress};
use bearing_sweep::{Cancel, Plan, RunOptions, Shard, SpecSource, run_sweep};
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The 6205 with an outer-race pit, shared by both specs.
macro_rules! base_case {
    () => {
        r#"
[base.bearing]
name = "6205"
[base.operating]
speed_rpm = 1797
radial_load_n = 500
[[base.defects]]
kind = "outer"
width_mm = 0.5
depth_mm = 0.1
"#
    };
}

/// The shipped designs whose cases per second the bench prints, with the
/// pairs of 1- and 2-thread runs each gets: the 600-case Latin hypercube
/// (about 2 s on one idle core) and the 3,000-case factorial (about 8 s).
const THROUGHPUT_SPECS: [(&str, usize); 2] =
    [("sweeps/lhs-6205.toml", 9), ("sweeps/doe-6205.toml", 3)];

/// 10 x 10 x 100 x 100 = 1,000,000 cases, planned and never run.
const LARGE_PLAN_SPEC: &str = concat!(
    base_case!(),
    r#"
[[axes]]
path = "defects[0].width_mm"
linspace = { start = 0.1, stop = 1.0, num = 10 }

[[axes]]
path = "defects[0].depth_mm"
linspace = { start = 0.01, stop = 0.1, num = 10 }

[[axes]]
path = "operating.speed_rpm"
linspace = { start = 600, stop = 3300, num = 100 }

[[axes]]
path = "operating.radial_load_n"
linspace = { start = 100, stop = 2000, num = 100 }
"#
);

/// What planning a million cases may take on 2 threads (issue 29): printed
/// beside the time, not asserted (the host is shared).
const LARGE_PLAN_TARGET_S: f64 = 2.0;

/// The shipped 3,000-case design, relative to the workspace root.
const FLATNESS_SPEC: &str = "sweeps/doe-6205.toml";

/// The speed-up 2 threads must give over 1 (issue 29), printed beside the
/// median of the paired runs (the host moves single runs by 20-40 %).
const TARGET_SPEED_UP: f64 = 1.85;
const FLATNESS_THREADS: usize = 2;
const SAMPLE_EVERY: u64 = 300;

/// Resident set growth allowed per worker from the first sample (after 300
/// cases, once the workspaces, thread stacks and allocator arenas exist) to
/// the highest later sample. Measured: 0.0 to 0.2 MiB in all over those
/// 2,700 cases. The resident set also moves with memory the allocator
/// keeps and the kernel takes back, by a few MiB, so this bound is for
/// gross growth:
/// keeping one channel of a 0.2 s record (10,000 f64, 78 KiB) per case
/// would pass it 13 times.
const RSS_BOUND_MIB_PER_WORKER: f64 = 8.0;

/// Growth of the bytes allocated and not freed (counted by [`Counting`]),
/// over the same cases. Measured: 0.1 MiB in all (the writer's unwritten
/// rows come and go). Unlike the resident set the count is exact, so this
/// bound is tight: 1 MiB per worker over 2,700 cases is 780 bytes a case.
const HEAP_BOUND_MIB_PER_WORKER: f64 = 1.0;

/// Counts the bytes allocated and not yet freed, for the flatness check. A
/// leak of 4 KiB a case left the resident set of the 3,000-case sweep flat
/// (it filled memory freed by the 100,000-case plan that the allocator had
/// kept, then the resident set fell by 5 MiB) while the count rose 9.7 MiB.
/// Costs a relaxed atomic add per allocation and per free, nothing against
/// a case's arithmetic (its hot loops allocate nothing).
struct Counting;

static ALLOCATED: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is passed to `System` unchanged; only a counter is
// kept beside it.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's guarantees for `layout` are System's.
        let ptr = unsafe { System.alloc(layout) };
        if !ptr.is_null() {
            ALLOCATED.fetch_add(layout.size(), Ordering::Relaxed);
        }
        ptr
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        let ptr = unsafe { System.alloc_zeroed(layout) };
        if !ptr.is_null() {
            ALLOCATED.fetch_add(layout.size(), Ordering::Relaxed);
        }
        ptr
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from System with this `layout`.
        unsafe { System.dealloc(ptr, layout) };
        ALLOCATED.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` came from System with this `layout`.
        let new = unsafe { System.realloc(ptr, layout, new_size) };
        if !new.is_null() {
            ALLOCATED.fetch_add(new_size, Ordering::Relaxed);
            ALLOCATED.fetch_sub(layout.size(), Ordering::Relaxed);
        }
        new
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Bytes allocated and not freed, MiB.
fn heap_mib() -> f64 {
    ALLOCATED.load(Ordering::Relaxed) as f64 / (1024.0 * 1024.0)
}

fn main() {
    let workspace_root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().expect("a temporary folder");
    println!("bearing-sweep figures ({} cores)", cores());
    println!("  memory at start: {}", memory_line());
    // `-- plan` (or `-- sweep`, `-- flatness`) runs that part alone.
    let only: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let runs = |part: &str| only.as_deref().is_none_or(|o| o == part);
    if runs("sweep") {
        for (spec, repeats) in THROUGHPUT_SPECS {
            throughput(&workspace_root.join(spec), spec, repeats, dir.path());
        }
    }
    if runs("plan") {
        large_plan();
    }
    if runs("flatness") {
        flatness(&workspace_root.join(FLATNESS_SPEC), dir.path());
    }
}

/// Part 1: cases per second of a shipped spec on 1 and 2 threads, bar and
/// Parquet on, in `repeats` pairs, with each run's peak resident set.
fn throughput(spec: &Path, name: &str, repeats: usize, dir: &Path) {
    let source = SpecSource::load(spec).expect("the shipped spec loads");
    let plan = Plan::build(&source).expect("the shipped spec is valid");
    let cases = plan.len();
    println!();
    println!(
        "1. sweep throughput of {name}: {cases} cases (6205, 0.2 s records at 50 kHz), progress bar and Parquet output on, {repeats} pairs"
    );
    println!("  load average before: {}", load_average());
    reset_peak();
    let bare_cases: Vec<Case> = plan
        .cases()
        .iter()
        .map(|case| {
            plan.prepare(case)
                .resolved
                .expect("the bench cases resolve")
                .case
        })
        .collect();
    const THREADS: [usize; 2] = [1, 2];
    let mut best: [Option<Run>; 2] = [None, None];
    // The fastest bare 1-thread run, against which the sweep's own
    // overhead is read.
    let mut best_bare_one: Option<f64> = None;
    // Each 2-thread run over the 1-thread run just before it: the host's
    // speed drifts by tens of percent over a minute, so a ratio of two
    // bests taken minutes apart can say more about the host than the code.
    let mut paired = Vec::new();
    let mut paired_bare = Vec::new();
    // 1 and 2 threads take turns, so that other jobs coming and going
    // weigh on both alike; so do the bare runs that measure the machine.
    // The highest peak resident set of a run, per thread count.
    let mut peaks: [Option<f64>; 2] = [None, None];
    for repeat in 0..repeats {
        let mut bare_seconds = [0.0; 2];
        let mut sweep_seconds = [0.0; 2];
        for (slot, threads) in THREADS.into_iter().enumerate() {
            let seconds = time_bare(&bare_cases, threads);
            println!(
                "    run {}, {}, bare: {seconds:.3} s = {:>5.1} cases/s",
                repeat + 1,
                threads_label(threads),
                cases as f64 / seconds,
            );
            if threads == 1 && best_bare_one.is_none_or(|b| seconds < b) {
                best_bare_one = Some(seconds);
            }
            bare_seconds[slot] = seconds;
        }
        paired_bare.push(bare_seconds[0] / bare_seconds[1]);
        for (slot, threads) in THREADS.into_iter().enumerate() {
            reset_peak();
            let run = time_sweep(&plan, dir, threads, repeat);
            let peak = vm_hwm();
            println!(
                "    run {}, {}: {:.3} s = {:>5.1} cases/s, {} cores busy, {} CPU ms a case; cases {:.3} s, serial rest {:.3} s; peak {}",
                repeat + 1,
                threads_label(threads),
                run.seconds,
                cases as f64 / run.seconds,
                or_na(run.busy, 2),
                or_na(run.cpu_ms_per_case(cases), 1),
                run.cases_seconds,
                run.seconds - run.cases_seconds,
                mib(peak),
            );
            peaks[slot] = match (peaks[slot], peak) {
                (Some(a), Some(b)) => Some(a.max(b)),
                (a, b) => a.or(b),
            };
            sweep_seconds[slot] = run.seconds;
            if best[slot].as_ref().is_none_or(|b| run.seconds < b.seconds) {
                best[slot] = Some(run);
            }
        }
        paired.push(sweep_seconds[0] / sweep_seconds[1]);
        println!(
            "    run {}: 2 threads over 1, sweep {:.2}x, bare {:.2}x",
            repeat + 1,
            paired[repeat],
            paired_bare[repeat]
        );
    }
    let [Some(one), Some(two)] = best else {
        unreachable!("a spec runs at least one pair")
    };
    for ((threads, run), peak) in THREADS.into_iter().zip([&one, &two]).zip(peaks) {
        println!(
            "  best, {}: {cases} cases in {:.3} s = {:.1} cases/s, {} cores busy; peak resident set {} (VmHWM, highest of the runs)",
            threads_label(threads),
            run.seconds,
            cases as f64 / run.seconds,
            or_na(run.busy, 2),
            mib(peak),
        );
    }
    println!(
        "  speed-up, 2 threads over 1: best over best {:.2}x, median of the paired runs {:.2}x (target {TARGET_SPEED_UP}x)",
        one.seconds / two.seconds,
        median(&paired),
    );
    let Some(bare_one) = best_bare_one else {
        unreachable!("a spec runs at least one pair")
    };
    println!(
        "  what the machine gives: the same cases on 2 bare threads (each simulating every other case: no bar, no table, no sweep) ran a median {:.2}x 1 bare thread in the same pairs, so the sweep keeps {:.0} % of the machine's own speed-up; on 1 thread the sweep takes {:+.1} % over bare (best over best)",
        median(&paired_bare),
        100.0 * median(&paired) / median(&paired_bare),
        100.0 * (one.seconds / bare_one - 1.0),
    );
    // Amdahl: the cases can at best halve, the serial rest not at all. And
    // two busy cores are worth less than twice one if each case then costs
    // more CPU (other jobs on the host, a shared cache, a lower clock).
    println!(
        "  of which the cases alone: {:.2}x; with the cases halved exactly, the serial rest would hold it to {:.2}x; CPU time a case, 2 threads over 1: {}",
        one.cases_seconds / two.cases_seconds,
        one.seconds / (one.cases_seconds / 2.0 + (two.seconds - two.cases_seconds)),
        or_na(
            two.cpu_ms_per_case(cases)
                .zip(one.cpu_ms_per_case(cases))
                .map(|(t, o)| t / o),
            2
        ),
    );
    println!("  load average after: {}", load_average());
    println!("  memory after the phase: {}", memory_line());
}

/// One run of the throughput sweep, which must not fail a case.
fn time_sweep(plan: &Plan, dir: &Path, threads: usize, repeat: usize) -> Run {
    let options = RunOptions {
        out: dir.join(format!("t{threads}-{repeat}-{}.parquet", plan.len())),
        threads,
        shard: Shard::ALL,
        resume: false,
        force: true,
        cancel: Cancel::default(),
    };
    let mut watch = Watch::new(Bar::new(), 0);
    let cpu = cpu_seconds();
    let start = Instant::now();
    let summary = run_sweep(plan, &options, &mut watch).expect("the sweep runs");
    let seconds = start.elapsed().as_secs_f64();
    let cpu = cpu.zip(cpu_seconds()).map(|(a, b)| b - a);
    assert_eq!(summary.rows, plan.len() as u64, "a row per case");
    assert!(
        summary.failed == 0,
        "{} of the {} bench cases failed, so the rate is not a simulation rate; the first: {:?}",
        summary.failed,
        plan.len(),
        summary.failures.first()
    );
    Run {
        seconds,
        cases_seconds: watch.cases_seconds(),
        busy: cpu.map(|c| c / seconds),
        cpu_seconds: cpu,
    }
}

fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[sorted.len() / 2]
}

/// The bench's cases simulated by `threads` plain threads, each taking
/// every `threads`-th case with its own workspace: the machine's own
/// parallel throughput, without the sweep around it.
fn time_bare(cases: &[Case], threads: usize) -> f64 {
    let start = Instant::now();
    std::thread::scope(|scope| {
        for first in 0..threads {
            scope.spawn(move || {
                let mut workspace = Workspace::new();
                for case in cases.iter().skip(first).step_by(threads) {
                    simulate(
                        case,
                        SimulationOptions::default(),
                        &mut workspace,
                        &mut NoSink,
                    )
                    .expect("the bench cases run");
                }
            });
        }
    });
    start.elapsed().as_secs_f64()
}

/// `1 thread ` or `2 threads`, the same width.
fn threads_label(threads: usize) -> String {
    let label = format!("{threads} thread{}", if threads == 1 { "" } else { "s" });
    format!("{label:<9}")
}

/// Part 2a: a large plan is built (what `bearing sweep --dry-run` does),
/// never run, on 1 and 2 threads.
fn large_plan() {
    println!();
    println!("2. memory flatness");
    let source = SpecSource::toml(LARGE_PLAN_SPEC);
    for threads in [1, 2] {
        reset_peak();
        let (rss_before, heap_before) = (vm_rss(), heap_mib());
        let cpu = cpu_seconds();
        let start = Instant::now();
        let plan = Plan::build_with_threads(&source, threads).expect("the large spec is valid");
        let seconds = start.elapsed().as_secs_f64();
        let cpu = cpu.zip(cpu_seconds()).map(|(a, b)| b - a);
        let (rss_after, heap_after) = (vm_rss(), heap_mib());
        println!(
            "  a. plan of {} cases ({} combinations, 10x10x100x100), built on {} as --dry-run does, no simulation: {seconds:.2} s = {:.2} us a case, {} cores busy, {} CPU us a case{}",
            plan.len(),
            plan.combinations(),
            threads_label(threads).trim_end(),
            1e6 * seconds / plan.len() as f64,
            or_na(cpu.map(|c| c / seconds), 2),
            or_na(cpu.map(|c| 1e6 * c / plan.len() as f64), 2),
            if threads == 2 {
                format!(" (target {LARGE_PLAN_TARGET_S} s)")
            } else {
                String::new()
            },
        );
        println!(
            "     resident set before {}, after {} ({}); heap in use before {heap_before:.1} MiB, after {heap_after:.1} MiB (+{:.1} MiB = {:.0} bytes a case, held by the plan)",
            mib(rss_before),
            mib(rss_after),
            rss_after
                .zip(rss_before)
                .map_or("n/a".into(), |(a, b)| format!("{:+.1} MiB", a - b)),
            heap_after - heap_before,
            (heap_after - heap_before) * 1024.0 * 1024.0 / plan.len() as f64,
        );
        println!("     memory after the phase: {}", memory_line());
        drop(plan);
    }
}

/// Part 2b: a 3,000-case sweep with the memory sampled as it runs.
fn flatness(spec: &Path, dir: &Path) {
    let source = SpecSource::load(spec).expect("the shipped spec loads");
    let plan = Plan::build(&source).expect("the shipped spec is valid");
    let threads = FLATNESS_THREADS;
    println!(
        "  b. sweep of {} cases on {threads} threads, progress bar and Parquet output on: the shipped {FLATNESS_SPEC} as is (0.2 s records)",
        plan.len()
    );
    let options = RunOptions {
        out: dir.join("doe-6205.parquet"),
        threads,
        shard: Shard::ALL,
        resume: false,
        force: true,
        cancel: Cancel::default(),
    };
    reset_peak();
    let (rss_before, heap_before) = (vm_rss(), heap_mib());
    let mut watch = Watch::new(Bar::new(), SAMPLE_EVERY);
    let start = Instant::now();
    let summary = run_sweep(&plan, &options, &mut watch).expect("the sweep runs");
    let seconds = start.elapsed().as_secs_f64();
    let peak = vm_hwm();
    println!(
        "     {} rows ({} failed) in {seconds:.1} s = {:.1} cases/s",
        summary.rows,
        summary.failed,
        summary.rows as f64 / seconds
    );
    println!(
        "     before the sweep:   resident set {}, heap in use {heap_before:.1} MiB",
        mib(rss_before)
    );
    for sample in &watch.samples {
        println!(
            "     after {:>5} cases: resident set {}, heap in use {:.1} MiB",
            sample.done,
            mib(sample.rss),
            sample.heap
        );
    }
    let per_worker = |x: f64| x / threads as f64;
    // From the first sample after warm-up; the check takes the highest
    // sample after it, not the last, which may come after the workers have
    // stopped and freed their workspaces.
    let run: Vec<&Sample> = watch.samples.iter().filter(|s| s.done > 0).collect();
    let (Some(first), Some(last)) = (run.first(), run.last()) else {
        panic!("the sweep of {} cases took no samples", plan.len());
    };
    let span = format!("{} to {} cases", first.done, last.done);
    let rss = Growth::of(run.iter().map(|s| s.rss).collect());
    let heap = Growth::of(run.iter().map(|s| Some(s.heap)).collect());
    for (name, growth, bound) in [
        ("resident set", &rss, RSS_BOUND_MIB_PER_WORKER),
        ("heap in use", &heap, HEAP_BOUND_MIB_PER_WORKER),
    ] {
        println!(
            "     {name} growth over the run ({span}): {} to the last sample, {} to the highest = {} per worker (bound: {bound} MiB per worker{})",
            signed_mib(growth.to_last),
            signed_mib(growth.to_highest),
            signed_mib(growth.to_highest.map(per_worker)),
            if growth.to_highest.is_some() {
                ""
            } else {
                ", not checked"
            },
        );
    }
    let sampled_peak = run.iter().filter_map(|s| s.rss).reduce(f64::max);
    let above = peak.zip(rss_before).map(|(p, b)| p - b);
    println!(
        "     peak: resident set {} sampled, {} VmHWM over the whole sweep (the table combine after the cases included) = {} above the start, {} per worker",
        mib(sampled_peak),
        mib(peak),
        signed_mib(above),
        signed_mib(above.map(per_worker)),
    );
    println!("     memory after the phase: {}", memory_line());
    for (name, growth, bound) in [
        ("resident set", &rss, RSS_BOUND_MIB_PER_WORKER),
        ("heap in use", &heap, HEAP_BOUND_MIB_PER_WORKER),
    ] {
        if let Some(grown) = growth.to_highest {
            assert!(
                per_worker(grown) <= bound,
                "memory is not flat: the {name} grew {grown:.2} MiB ({:.2} MiB per worker) over {span} of a {}-case sweep on {threads} threads; the bound is {bound} MiB per worker",
                per_worker(grown),
                plan.len()
            );
        }
    }
}

/// How much a series of samples (MiB) rose from its first value.
struct Growth {
    to_last: Option<f64>,
    to_highest: Option<f64>,
}

impl Growth {
    /// `None` throughout when any sample is missing (no /proc).
    fn of(samples: Vec<Option<f64>>) -> Self {
        let values: Option<Vec<f64>> = samples.into_iter().collect();
        let first = values.as_ref().and_then(|v| v.first().copied());
        let growth = |value: Option<f64>| value.zip(first).map(|(v, f)| v - f);
        Self {
            to_last: growth(values.as_ref().and_then(|v| v.last().copied())),
            to_highest: growth(
                values
                    .as_ref()
                    .and_then(|v| v.iter().copied().reduce(f64::max)),
            ),
        }
    }
}

/// One timed sweep.
struct Run {
    seconds: f64,
    /// From the reporter's start to its finish: the cases, not the setup
    /// before nor the combining after.
    cases_seconds: f64,
    /// Process CPU time over wall time.
    busy: Option<f64>,
    cpu_seconds: Option<f64>,
}

impl Run {
    fn cpu_ms_per_case(&self, cases: usize) -> Option<f64> {
        self.cpu_seconds.map(|c| 1e3 * c / cases as f64)
    }
}

/// The memory after `done` cases.
struct Sample {
    done: u64,
    /// VmRSS, MiB.
    rss: Option<f64>,
    /// Allocated and not freed, MiB.
    heap: f64,
}

impl Sample {
    fn now(done: u64) -> Self {
        Self {
            done,
            rss: vm_rss(),
            heap: heap_mib(),
        }
    }
}

/// Passes everything on to `inner` (the bar), timing the cases and
/// sampling the memory every `every` cases (never when 0).
struct Watch<P: Progress> {
    inner: P,
    every: u64,
    done: u64,
    started: Option<Instant>,
    finished: Option<Instant>,
    /// The first at the start.
    samples: Vec<Sample>,
}

impl<P: Progress> Watch<P> {
    fn new(inner: P, every: u64) -> Self {
        Self {
            inner,
            every,
            done: 0,
            started: None,
            finished: None,
            // Room for every sample, so that taking one allocates nothing
            // the heap count would see.
            samples: Vec::with_capacity(64),
        }
    }

    fn cases_seconds(&self) -> f64 {
        self.started
            .zip(self.finished)
            .map_or(Duration::ZERO, |(s, f)| f - s)
            .as_secs_f64()
    }
}

impl<P: Progress> Progress for Watch<P> {
    fn start(&mut self, total: u64, done: u64, failed: u64) {
        self.inner.start(total, done, failed);
        if self.every > 0 {
            self.samples.push(Sample::now(0));
        }
        self.started = Some(Instant::now());
    }

    fn case_done(&mut self, failed: bool) {
        self.inner.case_done(failed);
        self.done += 1;
        if self.every > 0 && self.done.is_multiple_of(self.every) {
            self.samples.push(Sample::now(self.done));
        }
    }

    fn finish(&mut self) {
        self.finished = Some(Instant::now());
        if self.every > 0 && !self.done.is_multiple_of(self.every) {
            self.samples.push(Sample::now(self.done));
        }
        self.inner.finish();
    }
}

/// A field of /proc/self/status in kB, as MiB.
fn status_mib(field: &str) -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kb: f64 = line[field.len()..]
        .trim_start_matches(':')
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    Some(kb / 1024.0)
}

fn vm_rss() -> Option<f64> {
    status_mib("VmRSS")
}

/// Peak resident set since the last [`reset_peak`], or since the start.
fn vm_hwm() -> Option<f64> {
    status_mib("VmHWM")
}

/// Resets VmHWM to the current resident set (Linux 4.0 and later), so each
/// phase's peak is its own; where that fails the peak is the process's.
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn memory_line() -> String {
    format!(
        "peak {} (VmHWM, this phase), now {} (VmRSS), heap in use {:.1} MiB",
        mib(vm_hwm()),
        mib(vm_rss()),
        heap_mib()
    )
}

fn mib(value: Option<f64>) -> String {
    or_na(value, 1) + if value.is_some() { " MiB" } else { "" }
}

fn signed_mib(value: Option<f64>) -> String {
    value.map_or("n/a".into(), |v| format!("{v:+.1} MiB"))
}

fn or_na(value: Option<f64>, decimals: usize) -> String {
    value.map_or("n/a".into(), |v| format!("{v:.decimals$}"))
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

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg").map_or("n/a".into(), |text| {
        text.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    })
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
