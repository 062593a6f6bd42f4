//! Initialization and stepping of a [`System`]: Gauss–Seidel or Jacobi at a fixed
//! communication step, time kept as integer nanoseconds so communication points never drift.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::RunError;
use crate::import::{FmiError, Status};
use crate::system::{Instance, System};

/// The co-simulation algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Sequential: each FMU steps with the outputs its predecessors produced this step.
    #[default]
    GaussSeidel,
    /// Parallel: every FMU steps with the outputs of the previous communication point.
    Jacobi,
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Algorithm::GaussSeidel => "gauss-seidel",
            Algorithm::Jacobi => "jacobi",
        })
    }
}

/// Initialization mode for every instance, then pass outputs to inputs until nothing changes
/// (at most `max_passes`), so that, e.g., the pantograph's static initialization sees the wire
/// at its start position, then fmi2ExitInitializationMode in Gauss–Seidel order.
pub fn initialize(system: &mut System, order: &[usize], max_passes: u32) -> Result<u32, RunError> {
    let fmi = |e| RunError::Fmi { time: None, error: e };
    for inst in &mut system.instances {
        inst.slave.enter_initialization_mode().map_err(fmi)?;
    }
    let mut passes = 0;
    loop {
        let before = system.bus.clone();
        for &i in order {
            let inst = &mut system.instances[i];
            inst.write_inputs(&system.bus).map_err(fmi)?;
            inst.read_outputs(&mut system.bus).map_err(fmi)?;
        }
        passes += 1;
        if system.bus == before || passes >= max_passes.max(1) {
            break;
        }
    }
    for &i in order {
        let inst = &mut system.instances[i];
        inst.write_inputs(&system.bus).map_err(fmi)?;
        inst.slave.exit_initialization_mode().map_err(fmi)?;
        inst.read_outputs(&mut system.bus).map_err(fmi)?;
    }
    Ok(passes)
}

/// Seconds of an integer nanosecond time: the double nearest `ns` × 1 ns (a division, so that
/// e.g. 999_000_000 ns is 0.999, not 0.9990000000000001 as `ns * 1e-9` would give; the CSV's
/// times then print as the communication points they are).
pub fn seconds(ns: i64) -> f64 {
    ns as f64 / 1e9
}

/// The largest |time| (s) the integer-nanosecond clock holds, with margin: i64::MAX ns is
/// 9.22e9 s (292 years).
pub const MAX_CLOCK_SECONDS: f64 = 9.2e9;

/// The communication points of a run on the integer-nanosecond clock: `n_full` steps of
/// `step_ns` from `start_ns`, then one shorter step of `last_ns` when the run is not a whole
/// number of steps (so the master never steps past the stop time it gave
/// fmi2SetupExperiment, as FMPy does).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CommunicationGrid {
    pub start_ns: i64,
    pub step_ns: i64,
    pub n_full: u64,
    /// The last, shorter step; 0 when the run is a whole number of steps.
    pub last_ns: i64,
}

impl CommunicationGrid {
    /// The grid from `start` to `stop` by `step` (s). A remainder shorter than the step needs
    /// FMUs that can vary their step (`can_vary`: all of them declare
    /// canHandleVariableCommunicationStepSize); otherwise it is refused with the reason.
    pub fn new(start: f64, stop: f64, step: f64, can_vary: bool) -> Result<Self, String> {
        for (name, t) in [("start time", start), ("stop time", stop)] {
            if !(t.is_finite() && t.abs() <= MAX_CLOCK_SECONDS) {
                return Err(format!(
                    "{name} {t} s is outside the master's clock (integer nanoseconds, |t| <= {MAX_CLOCK_SECONDS:e} s)"
                ));
            }
        }
        let (start_ns, stop_ns) = ((start * 1e9).round() as i64, (stop * 1e9).round() as i64);
        let step_ns = (step * 1e9).round() as i64;
        if !(step.is_finite() && step_ns >= 1) {
            return Err(format!("step {step} s: must be at least 1 ns"));
        }
        if stop_ns <= start_ns {
            return Err(format!("stop time {stop} s must be after start time {start} s"));
        }
        let span = stop_ns - start_ns;
        let (n_full, last_ns) = ((span / step_ns) as u64, span % step_ns);
        if last_ns != 0 && !can_vary {
            return Err(format!(
                "the run from {start} s to {stop} s is not a whole number of steps of {step} s, \
                 and not every FMU declares canHandleVariableCommunicationStepSize=\"true\": \
                 the last step cannot be shortened (choose a stop time on the step grid)"
            ));
        }
        Ok(CommunicationGrid { start_ns, step_ns, n_full, last_ns })
    }

    /// Steps in all, the shortened last one included.
    pub fn n_steps(&self) -> u64 {
        self.n_full + u64::from(self.last_ns != 0)
    }

    /// Communication point `k` (ns), k = 0..=n_steps.
    pub fn time_ns(&self, k: u64) -> i64 {
        if k <= self.n_full {
            self.start_ns + k as i64 * self.step_ns
        } else {
            self.start_ns + self.n_full as i64 * self.step_ns + self.last_ns
        }
    }

    /// The step from point `k`: (t_ns, h_ns).
    pub fn step(&self, k: u64) -> (i64, i64) {
        let t = self.time_ns(k);
        (t, self.time_ns(k + 1) - t)
    }
}

/// What a completed communication step means for the run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StepOutcome {
    /// Go on to the next step.
    Continue,
    /// An FMU asks to end the simulation after this step (its reason).
    Terminate { reason: String },
}

/// One communication step from `t_ns` by `h_ns`.
pub fn step(
    system: &mut System,
    algorithm: Algorithm,
    order: &[usize],
    t_ns: i64,
    h_ns: i64,
) -> Result<StepOutcome, RunError> {
    let t = seconds(t_ns);
    let h = seconds(h_ns);
    let fail = |e| RunError::Fmi { time: Some(t), error: e };
    match algorithm {
        Algorithm::GaussSeidel => {
            for &i in order {
                let inst = &mut system.instances[i];
                inst.write_inputs(&system.bus).map_err(fail)?;
                inst.slave.do_step(t, h).map_err(fail)?;
                inst.read_outputs(&mut system.bus).map_err(fail)?;
            }
        }
        Algorithm::Jacobi => {
            for &i in order {
                system.instances[i].write_inputs(&system.bus).map_err(fail)?;
            }
            for &i in order {
                system.instances[i].slave.do_step(t, h).map_err(fail)?;
            }
            for &i in order {
                system.instances[i].read_outputs(&mut system.bus).map_err(fail)?;
            }
        }
    }
    Ok(StepOutcome::Continue)
}

/// An FMU that ended the simulation by fmi2Discard with fmi2Terminated = true (FMI 2.0 §4.2.3).
#[derive(Debug, Clone, PartialEq)]
pub struct Termination {
    pub instance: String,
    /// fmi2LastSuccessfulTime: the FMU's outputs are valid at this time.
    pub time: f64,
    /// What the FMU logged during the step.
    pub message: String,
}

/// What an fmi2Discard from `inst`'s fmi2DoStep at `t` means: `Ok` when the FMU asks to end
/// the simulation (fmi2GetBooleanStatus(fmi2Terminated)); then its last successful time
/// (fmi2GetRealStatus(fmi2LastSuccessfulTime), the step's start `t` when the FMU cannot say).
/// A discard without termination (or any other failure) is the error to report: this master
/// does not retry a step with a smaller one.
pub fn termination(inst: &mut Instance, t: f64, error: FmiError) -> Result<Termination, RunError> {
    if error.status != Status::Discard {
        return Err(RunError::Fmi { time: Some(t), error });
    }
    match inst.slave.terminated() {
        Ok(true) => {
            let time =
                inst.slave.last_successful_time().ok().filter(|x| x.is_finite()).unwrap_or(t);
            let message =
                error.messages.iter().map(|m| m.message.as_str()).collect::<Vec<_>>().join("; ");
            Ok(Termination { instance: inst.name.clone(), time, message })
        }
        _ => Err(RunError::Fmi { time: Some(t), error }),
    }
}

/// fmi2Terminate for every instance (errors are reported, the others still terminate).
pub fn terminate(system: &mut System) -> Result<(), RunError> {
    let mut first = None;
    for inst in &mut system.instances {
        if let Err(e) = inst.slave.terminate() {
            first.get_or_insert(RunError::Fmi { time: None, error: e });
        }
    }
    first.map_or(Ok(()), Err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_shortens_the_last_step_or_refuses() {
        let g = CommunicationGrid::new(0.0, 1.0, 0.3, true).unwrap();
        assert_eq!((g.n_full, g.last_ns, g.n_steps()), (3, 100_000_000, 4));
        assert_eq!(g.step(3), (900_000_000, 100_000_000));
        assert_eq!(g.time_ns(4), 1_000_000_000);
        let e = CommunicationGrid::new(0.0, 1.0, 0.3, false).unwrap_err();
        assert!(e.contains("canHandleVariableCommunicationStepSize"), "{e}");
        let g = CommunicationGrid::new(0.0, 30.0, 1e-3, false).unwrap();
        assert_eq!((g.n_full, g.last_ns), (30_000, 0));
        let e = CommunicationGrid::new(0.0, 1e10, 1.0, true).unwrap_err();
        assert!(e.contains("outside the master's clock"), "{e}");
        assert!(CommunicationGrid::new(0.0, f64::INFINITY, 1.0, true).is_err());
        assert!(CommunicationGrid::new(1.0, 1.0, 0.1, true).is_err());
    }
}
