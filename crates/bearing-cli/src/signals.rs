//! SIGINT and SIGTERM as a request to stop a sweep cleanly.
//!
//! The first signal sets a flag (all a signal handler may safely do); a
//! watcher thread sees it and cancels the run through its [`Cancel`]: no
//! case starts, the rows that are done are written to a part file, and the
//! run ends with the count on disk for `--resume`. A second signal ends the
//! process at once, as Ctrl-C did before (the rows already on disk stay).

use bearing_sweep::Cancel;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

static SIGNALLED: AtomicBool = AtomicBool::new(false);

/// How often the watcher looks at the flag.
const POLL: Duration = Duration::from_millis(50);

/// Cancels `cancel` on the first SIGINT or SIGTERM.
pub fn cancel_on_signal(cancel: &Cancel) {
    install();
    let cancel = cancel.clone();
    std::thread::spawn(move || {
        while !SIGNALLED.load(Ordering::SeqCst) {
            std::thread::sleep(POLL);
        }
        cancel.cancel();
        eprintln!(
            "\nstopping: the running cases finish and every finished row is written (signal again to stop at once)"
        );
    });
}

#[cfg(unix)]
fn install() {
    extern "C" fn handle(signal: libc::c_int) {
        if SIGNALLED.swap(true, Ordering::SeqCst) {
            // SAFETY: `_exit` is async-signal-safe.
            unsafe { libc::_exit(128 + signal) };
        }
    }
    let handler = handle as extern "C" fn(libc::c_int) as libc::sighandler_t;
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: the handler only touches an atomic and calls `_exit`.
        unsafe { libc::signal(signal, handler) };
    }
}

#[cfg(not(unix))]
fn install() {}
