//! Initialization and stepping of a [`System`]: Gauss–Seidel or Jacobi at a fixed
//! communication step, time kept as integer nanoseconds so communication points never drift.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::RunError;
use crate::system::System;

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
