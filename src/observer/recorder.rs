//! The recorded series (time and columns at the CSV's output points) as an observer, kept in
//! memory for the measurements of validate and the figures.

use crate::error::RunError;
use crate::run_loop::{Grid, Observer, RunEnd};
use crate::system::{Bus, Signal, System};

/// The recorded series the figures are drawn from (at the CSV's output interval).
#[derive(Debug, Clone, Default)]
pub struct Recorded {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
}

impl Recorded {
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.columns[i].as_slice())
    }
}

/// The output points of a run: the start, every `every`-th step and the last (the CSV's rows
/// and the recorded series share them).
#[derive(Debug, Clone, Copy)]
pub struct OutputPoints {
    pub every: u64,
    pub n_steps: u64,
}

impl OutputPoints {
    pub fn new(every: u64) -> OutputPoints {
        OutputPoints { every: every.max(1), n_steps: 0 }
    }

    /// Whether the point after step `k` is an output point.
    pub fn at(&self, k: u64) -> bool {
        k.is_multiple_of(self.every) || k == self.n_steps
    }

    /// How many output points a whole run has.
    pub fn count(&self) -> usize {
        1 + (self.n_steps / self.every + 1) as usize
    }
}

/// Records the columns at the output points.
pub struct Recorder {
    points: OutputPoints,
    signals: Vec<Signal>,
    last_row: u64,
    pub recorded: Recorded,
}

impl Recorder {
    pub fn new(columns: &[String], every: u64) -> Recorder {
        Recorder {
            points: OutputPoints::new(every),
            signals: Vec::new(),
            last_row: 0,
            recorded: Recorded {
                names: columns.to_vec(),
                time: Vec::new(),
                columns: vec![Vec::new(); columns.len()],
            },
        }
    }

    fn push(&mut self, k: u64, t: f64, bus: &Bus) {
        self.recorded.time.push(t);
        for (column, s) in self.recorded.columns.iter_mut().zip(&self.signals) {
            column.push(bus.value(*s));
        }
        self.last_row = k;
    }
}

impl Observer for Recorder {
    fn on_start(&mut self, grid: &Grid, system: &System) -> Result<(), RunError> {
        self.points.n_steps = grid.n_steps;
        self.signals =
            self.recorded.names.iter().filter_map(|c| system.signals.get(c)).copied().collect();
        // Every row the run records (t = start, every `every`-th step, the last), reserved up
        // front so that recording does not reallocate during the run.
        let rows = self.points.count();
        self.recorded.time.reserve(rows);
        for c in &mut self.recorded.columns {
            c.reserve(rows);
        }
        self.push(0, grid.time(0), &system.bus);
        Ok(())
    }

    fn on_step(&mut self, k: u64, t: f64, bus: &Bus) -> Result<(), RunError> {
        if self.points.at(k) {
            self.push(k, t, bus);
        }
        Ok(())
    }

    fn on_end(&mut self, end: &RunEnd, bus: &Bus) -> Result<(), RunError> {
        if end.status.bus_is_consistent() && self.last_row < end.steps {
            self.push(end.steps, end.t_end, bus);
        }
        Ok(())
    }
}
