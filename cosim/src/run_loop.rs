//! The one run loop: a [`System`] stepped by an [`Algorithm`] over an integer-nanosecond
//! [`Grid`], with [`Observer`]s that see the start, every completed communication point and the
//! end — as libcosim separates algorithm and observers. Recording results, statistics, progress
//! and timing are observers; none of them steps the system itself.
//!
//! A run ends in one [`Status`]: every step done, an FMU ending the simulation early, a stop
//! request honoured at a step boundary (the flag is read before every step, so a signal handler
//! that sets it stops the run within one step), or a failure of an FMU call or an observer.
//! Every observer sees that end in [`Observer::on_end`], also after a failure, so that what was
//! recorded up to then is flushed.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::algorithm::{self, seconds, Algorithm, StepOutcome};
use crate::error::RunError;
use crate::system::{Bus, System};

/// The communication points: `start_ns + k·step_ns` for k = 0..=n_steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    pub start_ns: i64,
    pub step_ns: i64,
    pub n_steps: u64,
}

impl Grid {
    /// Communication point `k` (integer nanoseconds).
    pub fn time_ns(&self, k: u64) -> i64 {
        self.start_ns + k as i64 * self.step_ns
    }

    /// Communication point `k` in seconds.
    pub fn time(&self, k: u64) -> f64 {
        seconds(self.time_ns(k))
    }

    /// The step from communication point `k` to `k + 1`: (t_ns, h_ns).
    pub fn step(&self, k: u64) -> (i64, i64) {
        (self.time_ns(k), self.step_ns)
    }
}

/// How a run ended.
#[derive(Debug)]
pub enum Status {
    /// Every step of the grid done.
    Completed,
    /// An FMU ended the simulation early (its reason); the bus holds the outputs of the last
    /// completed step.
    Terminated { reason: String },
    /// Stopped at a step boundary because the stop flag was set.
    Interrupted,
    /// An FMU call or an observer failed; the bus may be half-updated by the failed step.
    Failed(RunError),
}

impl Status {
    /// The word summary files use: "ok", "terminated", "interrupted" or "failed".
    pub fn word(&self) -> &'static str {
        match self {
            Status::Completed => "ok",
            Status::Terminated { .. } => "terminated",
            Status::Interrupted => "interrupted",
            Status::Failed(_) => "failed",
        }
    }

    /// Whether the bus holds a consistent communication point (every instance stepped to
    /// [`RunEnd::t_end`]), so that observers may record it.
    pub fn bus_is_consistent(&self) -> bool {
        !matches!(self, Status::Failed(_))
    }
}

/// The end of a run.
#[derive(Debug)]
pub struct RunEnd {
    pub status: Status,
    /// Steps completed.
    pub steps: u64,
    /// Communication point reached by the last completed step (the start when none was).
    pub t_end: f64,
}

/// Watches a run. Every method may fail; a failure ends the run as [`Status::Failed`].
pub trait Observer {
    /// Before the first step, after initialization: the bus holds the start point.
    fn on_start(&mut self, _grid: &Grid, _system: &System) -> Result<(), RunError> {
        Ok(())
    }

    /// After step `k` (1-based count of completed steps), at communication point `t`.
    fn on_step(&mut self, k: u64, t: f64, bus: &Bus) -> Result<(), RunError>;

    /// Once, however the run ended.
    fn on_end(&mut self, _end: &RunEnd, _bus: &Bus) -> Result<(), RunError> {
        Ok(())
    }
}

/// Steps an initialized `system` over `grid`, calling the observers. The stop flag, when
/// given, is read before every step. Returns how the run ended; `Err` only when an observer's
/// `on_end` failed (each observer's `on_end` is still called; the first error is returned).
pub fn run(
    system: &mut System,
    algorithm: Algorithm,
    order: &[usize],
    grid: &Grid,
    observers: &mut [&mut dyn Observer],
    stop: Option<&AtomicBool>,
) -> Result<RunEnd, RunError> {
    let status = 'run: {
        for o in observers.iter_mut() {
            if let Err(e) = o.on_start(grid, system) {
                break 'run (0, Status::Failed(e));
            }
        }
        for k in 0..grid.n_steps {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                break 'run (k, Status::Interrupted);
            }
            let (t_ns, h_ns) = grid.step(k);
            let outcome = match algorithm::step(system, algorithm, order, t_ns, h_ns) {
                Ok(outcome) => outcome,
                Err(e) => break 'run (k, Status::Failed(e)),
            };
            // The step completed (also one after which an FMU asks to end): its point is
            // observed before the run ends.
            let t = grid.time(k + 1);
            for o in observers.iter_mut() {
                if let Err(e) = o.on_step(k + 1, t, &system.bus) {
                    break 'run (k + 1, Status::Failed(e));
                }
            }
            if let StepOutcome::Terminate { reason } = outcome {
                break 'run (k + 1, Status::Terminated { reason });
            }
        }
        (grid.n_steps, Status::Completed)
    };
    let (steps, status) = status;
    let end = RunEnd { status, steps, t_end: grid.time(steps) };
    let mut first_error = None;
    for o in observers.iter_mut() {
        if let Err(e) = o.on_end(&end, &system.bus) {
            first_error.get_or_insert(e);
        }
    }
    first_error.map_or(Ok(end), Err)
}
