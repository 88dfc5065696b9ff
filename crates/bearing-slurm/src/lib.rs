//! Sweeps on a Slurm cluster, as job arrays, with no scheduler of our own.
//!
//! A sweep is cut into N interleaved shards (`bearing sweep --shard K/N`:
//! case i goes to shard i mod N, so long and short cases spread over every
//! shard). An [`ArrayJob`] renders three bash scripts as text
//! ([`ArrayJob::render`], pure and tested line by line):
//!
//! - `array.sh`: `#SBATCH --array=0-(N-1)`; task K runs
//!   `bearing sweep SPEC --shard K/N --threads $SLURM_CPUS_PER_TASK
//!   --resume --out DIR/part-K.parquet`. Because of `--resume`, a task that
//!   was preempted, cancelled or failed is submitted again as it is and
//!   computes only the cases its part lacks.
//! - `merge.sh`: `bearing merge` of the N parts into `DIR/results.parquet`,
//!   submitted with `--dependency=afterok:ARRAY_ID`.
//! - `submit.sh`: both submissions, for who reviews the scripts first.
//!
//! [`write_scripts`] puts them on disk and [`submit`] hands them to sbatch;
//! nothing else here does I/O. Submitting again (after a preemption, a
//! cancelled or failed task) is safe while earlier tasks still run: a task
//! whose shard another task is computing exits at once (a lock in
//! `DIR/logs`), and the new merge job also waits for the earlier tasks
//! still in the queue.
//!
//! ```
//! use bearing_slurm::{ArrayJob, Resources};
//!
//! let job = ArrayJob {
//!     bearing: "/opt/bearing/bin/bearing".into(),
//!     spec: "/projects/bearings/sweeps/big.toml".into(),
//!     dir: "/scratch/bearings/big".into(),
//!     shards: 8,
//!     resources: Resources { cpus_per_task: 4, time: Some("1:00:00".into()), ..Resources::default() },
//!     command: None,
//! };
//! let scripts = job.render().unwrap();
//! assert!(scripts.array.contains("#SBATCH --array=0-7\n"));
//! assert!(scripts.array.contains("#SBATCH --cpus-per-task=4\n"));
//! assert!(scripts.array.contains(
//!     "sweep /projects/bearings/sweeps/big.toml --shard \"$shard/8\" --threads \"$threads\" --resume"
//! ));
//! assert!(scripts.merge.contains("--out \"$dir/results.parquet\""));
//!
//! // Values that cannot go into an #SBATCH line are refused by flag.
//! let bad = ArrayJob { shards: 0, ..job };
//! assert_eq!(bad.render().unwrap_err().to_string(), "--shards `0`: at least 1 shard");
//! ```

mod error;
mod job;
mod script;
mod submit;

pub use error::SlurmError;
pub use job::{ArrayJob, Resources};
pub use script::{ARRAY_SCRIPT, MERGE_SCRIPT, SUBMIT_SCRIPT, Scripts, quote};
pub use submit::{
    Programs, ScriptPaths, Submitted, array_command, earlier_tasks, merge_command, parse_job_id,
    queue_command, submit, write_scripts,
};
