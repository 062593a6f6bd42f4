//! SIGINT and SIGTERM as a stop request: the handler only sets a flag (signal-hook), which the
//! run loop reads before every step, so a run stops at a step boundary with its CSV and summary
//! complete. A second SIGINT or SIGTERM while the first is being honoured exits at once (the
//! user's way out of a stuck FMU call). The exit status of an interrupted command is
//! 128 + the signal number (130 for SIGINT, 143 for SIGTERM), as shells report it.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock};

use signal_hook::consts::{SIGINT, SIGTERM};

static STOP: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| Arc::new(AtomicBool::new(false)));
static SIGNAL: LazyLock<Arc<AtomicUsize>> = LazyLock::new(|| Arc::new(AtomicUsize::new(0)));

/// Installs the handlers (once per process; the CLI calls it at start).
pub fn install() -> std::io::Result<()> {
    for sig in [SIGINT, SIGTERM] {
        // Order matters: the conditional exit sees the flag as it was before this signal.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&STOP))?;
        signal_hook::flag::register_usize(sig, Arc::clone(&SIGNAL), sig as usize)?;
        signal_hook::flag::register(sig, Arc::clone(&STOP))?;
    }
    Ok(())
}

/// The flag the run loop reads: set once a stop was requested.
pub fn flag() -> &'static AtomicBool {
    &STOP
}

/// Whether a stop was requested.
pub fn requested() -> bool {
    STOP.load(Ordering::Relaxed)
}

/// The exit status for the signal received (130 SIGINT, 143 SIGTERM), None when none was.
pub fn exit_status() -> Option<u8> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        sig => u8::try_from(128 + sig).ok(),
    }
}
