//! Standard output that a closed pipe does not break: `actccs run … | head` must end with the
//! run's own status, not a panic of `println!` on EPIPE. Lines that cannot be written (the
//! reader has gone) are dropped; the results are in files anyway.

use std::io::Write as _;

/// Writes `text` and a newline to stdout, ignoring a reader that has gone away.
pub fn line(text: impl std::fmt::Display) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{text}");
}

/// Writes `text` to stdout as it is, ignoring a reader that has gone away.
pub fn text(text: impl std::fmt::Display) {
    let mut out = std::io::stdout().lock();
    let _ = write!(out, "{text}");
}

/// `println!` that a closed stdout does not turn into a panic.
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => { $crate::console::line(format_args!($($arg)*)) };
}

/// `print!` that a closed stdout does not turn into a panic.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => { $crate::console::text(format_args!($($arg)*)) };
}
