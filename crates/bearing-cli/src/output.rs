//! Standard output that reports its errors instead of panicking.
//!
//! `println!` panics when stdout fails: a closed pipe (`bearing simulate
//! CASE | true`, `bearing catalogue --json | head`) or a full disk (`>
//! /dev/full`). The commands write through [`outln!`] instead, which
//! returns a [`StdoutError`]; `main` exits quietly on a closed pipe, as
//! Unix tools do, and prints a message for any other error.

use std::fmt;
use std::io::Write as _;

/// Writing to stdout failed.
#[derive(Debug)]
pub struct StdoutError(pub std::io::Error);

impl fmt::Display for StdoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "writing to stdout: {}", self.0)
    }
}

// No `source`: the message already holds the cause, and `{:#}` would
// print it twice.
impl std::error::Error for StdoutError {}

impl StdoutError {
    /// The reader went away: not an error for a command that prints.
    pub fn is_closed_pipe(&self) -> bool {
        self.0.kind() == std::io::ErrorKind::BrokenPipe
    }
}

/// Writes `args` to stdout.
pub fn write(args: fmt::Arguments<'_>) -> Result<(), StdoutError> {
    std::io::stdout()
        .lock()
        .write_fmt(args)
        .map_err(StdoutError)
}

/// Flushes stdout, so a failure of the last buffered line is seen too.
pub fn flush() -> Result<(), StdoutError> {
    std::io::stdout().lock().flush().map_err(StdoutError)
}

/// `println!` that returns early with a [`StdoutError`] (via `?`).
macro_rules! outln {
    () => {
        $crate::output::write(format_args!("\n"))?
    };
    ($($arg:tt)*) => {
        $crate::output::write(format_args!("{}\n", format_args!($($arg)*)))?
    };
}
pub(crate) use outln;
