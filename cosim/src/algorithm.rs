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

/// What a completed communication step means for the run.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    /// Go on to the next step.
    Continue,
    /// An FMU asks to end the simulation after this step (its reason).
    Terminate { reason: String },
    /// An FMU ended the simulation within this step (fmi2Discard with fmi2Terminated): the
    /// step is not complete; the run ends at its start.
    Terminated(Termination),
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
                if let Err(e) = inst.slave.do_step(t, h) {
                    return termination(inst, t, e).map(StepOutcome::Terminated);
                }
                inst.read_outputs(&mut system.bus).map_err(fail)?;
            }
        }
        Algorithm::Jacobi => {
            for &i in order {
                system.instances[i].write_inputs(&system.bus).map_err(fail)?;
            }
            for &i in order {
                let inst = &mut system.instances[i];
                if let Err(e) = inst.slave.do_step(t, h) {
                    return termination(inst, t, e).map(StepOutcome::Terminated);
                }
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

impl Termination {
    /// A sentence for summaries and the terminal.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "instance '{}' ended the simulation (fmi2Discard with fmi2Terminated) at t = {} s",
            self.instance, self.time
        );
        if !self.message.is_empty() {
            s.push_str(": ");
            s.push_str(&self.message);
        }
        s
    }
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
