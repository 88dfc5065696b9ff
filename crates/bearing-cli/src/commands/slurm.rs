//! `bearing slurm SPEC --shards N --out DIR`: write the Slurm array, merge
//! and submit scripts of a sharded sweep, and with `--submit` submit them.
//! The spec is checked (its plan built) here, before anything reaches the
//! cluster. Exit code 0, or 2 for a bad spec, bad options, an I/O error or
//! a refused submission.

use crate::output::outln;
use anyhow::{Context, bail};
use bearing_slurm::{ArrayJob, Programs, Resources, ScriptPaths, quote, submit, write_scripts};
use bearing_sweep::{Plan, Shard, SpecSource};
use bearing_table::{keys, read_table};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The sweep spec (docs/sweep-spec.md).
    spec: PathBuf,
    /// Number of shards, one array task each (case i goes to shard i mod N).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    shards: u64,
    /// The output folder: the scripts, logs/, part-K.parquet of each shard
    /// and the merged results.parquet.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// sbatch --partition [default: the cluster's].
    #[arg(long, value_name = "NAME")]
    partition: Option<String>,
    /// sbatch --time of each task (`90`, `1:30:00`, `2-00:00:00`).
    #[arg(long, value_name = "TIME")]
    time: Option<String>,
    /// sbatch --cpus-per-task of each task, and its sweep's --threads.
    #[arg(long, value_name = "N", default_value_t = 1,
          value_parser = clap::value_parser!(u32).range(1..))]
    cpus_per_task: u32,
    /// sbatch --mem of each task (`4G`).
    #[arg(long, value_name = "SIZE")]
    mem: Option<String>,
    /// Another sbatch option for both jobs, one word, repeatable:
    /// `--sbatch-arg=--account=NAME`.
    #[arg(long = "sbatch-arg", value_name = "ARG", allow_hyphen_values = true)]
    sbatch_args: Vec<String>,
    /// sbatch --job-name [default: bearing-<spec name>]; the merge job is
    /// NAME-merge.
    #[arg(long, value_name = "NAME")]
    job_name: Option<String>,
    /// The bearing executable the tasks run [default: this one].
    #[arg(long, value_name = "PATH")]
    bearing: Option<PathBuf>,
    /// Submit the array and the merge job (afterok) with sbatch and print
    /// their job ids; without it the scripts are only written, for review.
    /// Submitting again reruns every shard, and each computes only the
    /// cases its part lacks.
    #[arg(long)]
    submit: bool,
}

/// Plans up to this size get a per-shard cost estimate.
const ESTIMATED_CASES: usize = 50_000;

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let spec = std::fs::canonicalize(&args.spec)
        .with_context(|| format!("spec {}", args.spec.display()))?;
    let source = SpecSource::load(&spec)?;
    let plan = Plan::build(&source)?;
    if args.shards > plan.len() as u64 {
        bail!(
            "--shards {}: the plan of {} has {} cases, so some shards would be empty; use at most --shards {}",
            args.shards,
            args.spec.display(),
            plan.len(),
            plan.len()
        );
    }
    let bearing = match &args.bearing {
        Some(path) => {
            std::fs::canonicalize(path).with_context(|| format!("--bearing {}", path.display()))?
        }
        None => std::env::current_exe().context("the path of this bearing executable")?,
    };
    let name = plan.spec().name.clone().unwrap_or_else(|| {
        args.spec
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned()
    });
    let mut job = ArrayJob {
        bearing,
        spec,
        dir: std::path::absolute(&args.out)
            .with_context(|| format!("--out {}", args.out.display()))?,
        shards: args.shards,
        resources: Resources {
            job_name: args.job_name.clone().unwrap_or_else(|| job_name(&name)),
            partition: args.partition.clone(),
            time: args.time.clone(),
            cpus_per_task: args.cpus_per_task,
            mem: args.mem.clone(),
            extra: args.sbatch_args.clone(),
        },
        command: Some(command_line()),
    };
    // Check every option before the folder is made, then name the folder
    // without `..` or symbolic links.
    job.validate()?;
    std::fs::create_dir_all(&job.dir).with_context(|| format!("--out {}", job.dir.display()))?;
    job.dir = std::fs::canonicalize(&job.dir)?;
    check_parts(&job, &plan)?;
    let paths = write_scripts(&job.render()?)?;
    print_written(&job, &plan, &paths)?;
    if args.submit {
        let submitted = submit(&paths, &Programs::default(), &[])?;
        outln!(
            "array job {}: {} tasks, logs in {}",
            submitted.array,
            job.shards,
            job.logs().display()
        );
        let earlier = if submitted.earlier.is_empty() {
            String::new()
        } else {
            format!(
                " and the earlier tasks still queued ({})",
                submitted.earlier.join(", ")
            )
        };
        outln!(
            "merge job {}: after every task of {}{earlier} succeeded, writes {}",
            submitted.merge,
            submitted.array,
            job.results().display()
        );
    } else {
        outln!(
            "review them, then submit with: bash {}   (or run this command with --submit)",
            quote(&paths.submit)
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `bearing-<name>` with anything but letters, digits, `.`, `_` and `-`
/// replaced, so that it is one word in an #SBATCH line.
fn job_name(spec_name: &str) -> String {
    let clean: String = spec_name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    format!("bearing-{clean}")
}

/// This command as typed, and where, for the scripts' header.
fn command_line() -> String {
    let words: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| quote(Path::new(&a)))
        .collect();
    let cwd = std::env::current_dir()
        .map(|d| format!(" (in {})", d.display()))
        .unwrap_or_default();
    format!("bearing {}{cwd}", words.join(" "))
}

/// A part already in the folder must be a shard of this plan and layout,
/// or every task would fail to resume it on the cluster: say so now.
fn check_parts(job: &ArrayJob, plan: &Plan) -> anyhow::Result<()> {
    for k in 0..job.shards {
        let part = job.part(k);
        if !part.exists() {
            continue;
        }
        let table = read_table(&part)?;
        let fix = "use another --out, or delete the folder's part-*.parquet to start over";
        if table.get(keys::SPEC_SHA256) != Some(plan.spec_sha256()) {
            bail!(
                "{} was written by another spec ({}), or by an earlier version of this one: {fix}",
                part.display(),
                table.get(keys::SPEC_NAME).unwrap_or("unknown")
            );
        }
        let expected = Shard {
            index: k,
            count: job.shards,
        }
        .to_string();
        let theirs = table.get(keys::SHARD).unwrap_or("unknown");
        if theirs != expected {
            bail!(
                "{} holds shard {theirs}, not {expected}: it was written with another --shards; run with that --shards, or {fix}",
                part.display()
            );
        }
    }
    Ok(())
}

fn print_written(
    job: &ArrayJob,
    plan: &Plan,
    paths: &ScriptPaths,
) -> Result<(), crate::output::StdoutError> {
    let n = job.shards as usize;
    let mut cases = vec![0u64; n];
    for case in plan.cases() {
        cases[(case.index % job.shards) as usize] += 1;
    }
    let (fewest, most) = min_max(&cases);
    let sizes = if fewest == most {
        format!("{most}")
    } else {
        format!("{fewest} or {most}")
    };
    outln!(
        "plan: {} cases in {n} shards of {sizes} (case i in shard i mod {n})",
        plan.len()
    );
    if plan.len() <= ESTIMATED_CASES {
        // Integrated (settle + record) seconds, the main driver of a
        // case's cost; a case that does not resolve costs nothing.
        let mut seconds = vec![0.0f64; n];
        for case in plan.cases() {
            if let Ok(resolved) = plan.prepare(case).resolved {
                let r = &resolved.case.recording;
                seconds[(case.index % job.shards) as usize] += r.settle_time + r.record_time;
            }
        }
        let (low, high) = min_max(&seconds);
        outln!("cost: {low:.2} to {high:.2} simulated seconds per shard");
        // Beyond what the case counts explain (14 cases in 4 shards are
        // 4, 4, 3, 3 whatever their cost).
        let counts = most as f64 / fewest.max(1) as f64;
        if low > 0.0 && high > 1.25 * low && high / low > 1.1 * counts {
            outln!(
                "note: the most expensive shard simulates {:.0}% more than the cheapest: an axis that sets the record length probably repeats with a period that shares a factor with {n}; another --shards spreads it",
                100.0 * (high / low - 1.0)
            );
        }
    }
    outln!(
        "wrote {}: {n} array tasks with --cpus-per-task={}, task K runs `bearing sweep --shard K/{n} --resume` into {}",
        paths.array.display(),
        job.resources.cpus_per_task,
        job.dir.join("part-K.parquet").display()
    );
    outln!(
        "wrote {}: merges the parts into {}",
        paths.merge.display(),
        job.results().display()
    );
    outln!(
        "wrote {}: submits the array, then the merge job after it",
        paths.submit.display()
    );
    Ok(())
}

fn min_max<T: PartialOrd + Copy>(values: &[T]) -> (T, T) {
    let mut low = values[0];
    let mut high = values[0];
    for &v in values {
        if v < low {
            low = v;
        }
        if v > high {
            high = v;
        }
    }
    (low, high)
}
