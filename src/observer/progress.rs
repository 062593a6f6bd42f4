//! The progress bar as an observer: drawn on stderr once a run has taken more than a second
//! (short runs stay silent), updated every 256 steps.

use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::error::RunError;
use crate::run_loop::{Grid, Observer, RunEnd};
use crate::system::{Bus, System};

pub struct Progress {
    bar: ProgressBar,
    quiet: bool,
    shown: bool,
    started: Instant,
}

impl Progress {
    /// A bar labelled `prefix`; `quiet`: never drawn.
    pub fn new(prefix: &str, quiet: bool) -> Progress {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
            bar.set_style(
                ProgressStyle::with_template(
                    "{prefix} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar
        };
        bar.set_prefix(prefix.to_string());
        Progress { bar, quiet, shown: false, started: Instant::now() }
    }
}

impl Observer for Progress {
    fn on_start(&mut self, grid: &Grid, _system: &System) -> Result<(), RunError> {
        self.bar.set_length(grid.n_steps);
        self.started = Instant::now();
        Ok(())
    }

    fn on_step(&mut self, k: u64, _t: f64, _bus: &Bus) -> Result<(), RunError> {
        if k.is_multiple_of(256) {
            if !self.shown && !self.quiet && self.started.elapsed() > Duration::from_secs(1) {
                self.bar.set_draw_target(ProgressDrawTarget::stderr());
                self.shown = true;
            }
            self.bar.set_position(k);
        }
        Ok(())
    }

    fn on_end(&mut self, _end: &RunEnd, _bus: &Bus) -> Result<(), RunError> {
        self.bar.finish_and_clear();
        Ok(())
    }
}
