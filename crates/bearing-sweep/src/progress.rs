//! Progress of a running sweep: an indicatif bar on a terminal, plain
//! periodic lines otherwise (a log file, CI, a cluster job's output, where
//! indicatif would hide itself), or nothing.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// Told about a sweep as it runs; called from the writer thread only.
pub trait Progress {
    /// `total` cases in this run's share of the plan, `done` of them (and
    /// `failed` of those) already on disk from an earlier run.
    fn start(&mut self, total: u64, done: u64, failed: u64);
    /// One more case finished.
    fn case_done(&mut self, failed: bool);
    fn finish(&mut self);
}

/// Reports nothing.
pub struct Quiet;

impl Progress for Quiet {
    fn start(&mut self, _: u64, _: u64, _: u64) {}
    fn case_done(&mut self, _: bool) {}
    fn finish(&mut self) {}
}

/// The reporter for stderr: nothing when `quiet`, a bar on a terminal,
/// lines otherwise.
pub fn for_stderr(quiet: bool) -> Box<dyn Progress> {
    if quiet {
        Box::new(Quiet)
    } else if std::io::stderr().is_terminal() {
        Box::new(Bar::new())
    } else {
        Box::new(Lines::new(std::io::stderr(), Duration::from_secs(5)))
    }
}

/// An indicatif bar: done/total, rate, ETA and failures.
pub struct Bar {
    bar: ProgressBar,
    failed: u64,
}

impl Bar {
    pub fn new() -> Self {
        let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:32}] {pos}/{len} cases  {rate}  ETA {eta}  {msg}",
            )
            .expect("a valid template")
            .with_key(
                "rate",
                |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.1} cases/s", state.per_sec());
                },
            )
            .progress_chars("=> "),
        );
        Self { bar, failed: 0 }
    }

    fn show_failed(&self) {
        self.bar.set_message(format!("{} failed", self.failed));
    }
}

impl Default for Bar {
    fn default() -> Self {
        Self::new()
    }
}

impl Progress for Bar {
    fn start(&mut self, total: u64, done: u64, failed: u64) {
        self.failed = failed;
        self.bar.set_length(total);
        self.bar.set_position(done);
        // The rate and ETA are for this run, not for what was on disk.
        self.bar.reset_eta();
        self.show_failed();
        self.bar.enable_steady_tick(Duration::from_millis(500));
    }

    fn case_done(&mut self, failed: bool) {
        if failed {
            self.failed += 1;
            self.show_failed();
        }
        self.bar.inc(1);
    }

    fn finish(&mut self) {
        self.bar.finish();
    }
}

/// Plain lines, one every `interval` and one at each tenth of the way.
pub struct Lines<W: Write> {
    out: W,
    interval: Duration,
    total: u64,
    done: u64,
    failed: u64,
    /// Cases done by this run, for the rate.
    run_done: u64,
    started: Instant,
    last_line: Instant,
    last_tenth: u64,
    /// `done` at the last line written.
    printed: Option<u64>,
}

impl<W: Write> Lines<W> {
    pub fn new(out: W, interval: Duration) -> Self {
        let now = Instant::now();
        Self {
            out,
            interval,
            total: 0,
            done: 0,
            failed: 0,
            run_done: 0,
            started: now,
            last_line: now,
            last_tenth: 0,
            printed: None,
        }
    }

    fn tenth(&self) -> u64 {
        (self.done * 10).checked_div(self.total).unwrap_or(10)
    }

    fn line(&mut self) {
        let elapsed = self.started.elapsed().as_secs_f64();
        let rate = if elapsed > 0.0 {
            self.run_done as f64 / elapsed
        } else {
            0.0
        };
        let left = self.total.saturating_sub(self.done);
        let eta = if rate > 0.0 {
            format_duration(left as f64 / rate)
        } else {
            "-".to_string()
        };
        let percent = if self.total > 0 {
            100.0 * self.done as f64 / self.total as f64
        } else {
            100.0
        };
        let _ = writeln!(
            self.out,
            "sweep: {}/{} cases ({percent:.1} %), {rate:.1} cases/s, ETA {eta}, {} failed",
            self.done, self.total, self.failed
        );
        self.last_line = Instant::now();
        self.last_tenth = self.tenth();
        self.printed = Some(self.done);
    }
}

impl<W: Write> Progress for Lines<W> {
    fn start(&mut self, total: u64, done: u64, failed: u64) {
        self.total = total;
        self.done = done;
        self.failed = failed;
        self.started = Instant::now();
        self.last_tenth = self.tenth();
        let _ = writeln!(
            self.out,
            "sweep: {total} cases, {done} already done ({failed} failed)"
        );
    }

    fn case_done(&mut self, failed: bool) {
        self.done += 1;
        self.run_done += 1;
        self.failed += u64::from(failed);
        if self.last_line.elapsed() >= self.interval || self.tenth() > self.last_tenth {
            self.line();
        }
    }

    fn finish(&mut self) {
        if self.printed != Some(self.done) {
            self.line();
        }
    }
}

/// `75` seconds as `1m15s`, `4.42` as `4.4s`.
pub fn format_duration(seconds: f64) -> String {
    if seconds < 9.95 {
        return format!("{seconds:.1}s");
    }
    let s = seconds.round() as u64;
    match s {
        0..=59 => format!("{s}s"),
        60..=3599 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_at_each_tenth() {
        let mut out = Vec::new();
        {
            let mut lines = Lines::new(&mut out, Duration::from_secs(3600));
            lines.start(20, 0, 0);
            for i in 0..20 {
                lines.case_done(i == 3);
            }
            lines.finish();
        }
        let text = String::from_utf8(out).unwrap();
        assert!(
            text.starts_with("sweep: 20 cases, 0 already done (0 failed)\n"),
            "{text}"
        );
        assert_eq!(text.matches("cases/s").count(), 10, "{text}");
        assert!(text.contains("sweep: 20/20 cases (100.0 %)"), "{text}");
        assert!(text.contains("1 failed"), "{text}");
    }

    #[test]
    fn durations() {
        assert_eq!(format_duration(4.42), "4.4s");
        assert_eq!(format_duration(42.4), "42s");
        assert_eq!(format_duration(75.0), "1m15s");
        assert_eq!(format_duration(7300.0), "2h01m");
    }
}
