//! `actccs simulate` of a Model Exchange FMU: the stepping part of [`crate::simulate`] once the
//! instance is initialized (its initial event iteration done, its first row recorded).
//!
//! The rows are FMPy's (`simulate_fmu(..., fmi_type='ModelExchange')`, record_events on): one
//! at every output time, and at every event two rows at the event's time, the values before
//! and after its event iteration. Inputs from a CSV are sampled at the output times and held
//! in between (each change is an event: the solver restarts), where FMPy interpolates
//! continuous inputs inside the step.

use crate::algorithm::Termination;
use crate::error::RunError;
use crate::import::{AnySlave, FmiError};
use crate::simulate::Ending;
use crate::system::{Bus, OutputReader, OutputSource, Signal, System};

use super::integrator::{is_close, Outputs, Reached};
use super::unit::ModelExchangeHost;

/// Sets the FMU's inputs at a time (from the `--input` table).
pub type SetInputs<'a> = &'a mut dyn FnMut(&mut System, f64) -> Result<(), RunError>;

/// Records rows at the output times from inside an integration.
struct Recorder<'a> {
    times: &'a [f64],
    reader: OutputReader<'a>,
    bus: &'a mut Bus,
    signals: &'a [Signal],
    rows: &'a mut Vec<(f64, Vec<String>)>,
}

impl<F: OutputSource> Outputs<F> for Recorder<'_> {
    fn next_after(&self, t: f64) -> Option<f64> {
        let i = self.times.partition_point(|&o| o <= t || is_close(o, t));
        self.times.get(i).copied()
    }

    fn record(&mut self, slave: &mut F, t: f64) -> Result<(), FmiError> {
        self.reader.read(slave, self.bus)?;
        self.rows.push((t, crate::simulate::fields(self.bus, self.signals)));
        Ok(())
    }
}

/// Integrates instance 0 of `system` (a Model Exchange instance, initialized) from its time to
/// the last of `times` (the output times after the start, increasing), recording `signals`
/// into `rows`. `set_inputs(system, t)` sets the inputs at `t` (None: the FMU has none set from
/// a table).
pub fn run(
    system: &mut System,
    times: &[f64],
    signals: &[Signal],
    rows: &mut Vec<(f64, Vec<String>)>,
    mut set_inputs: Option<SetInputs<'_>>,
) -> Result<Ending, RunError> {
    let Some(&stop) = times.last() else { return Ok(Ending::Completed) };
    loop {
        let t = system.instances[0].slave.integrator().map_or(stop, |i| i.t);
        if t >= stop || is_close(t, stop) {
            return Ok(Ending::Completed);
        }
        // With inputs, each output interval is integrated on its own (inputs held over it).
        let t_end = match set_inputs {
            Some(_) => {
                let i = times.partition_point(|&o| o <= t || is_close(o, t));
                times.get(i).copied().unwrap_or(stop)
            }
            None => stop,
        };
        let inst = &mut system.instances[0];
        let name = inst.name.clone();
        let (any, reader) = inst.slave_and_outputs();
        let mut recorder =
            Recorder { times, reader, bus: &mut system.bus, signals, rows: &mut *rows };
        let (t, goes_on) = match any {
            AnySlave::Fmi2(slave) => integrate(slave, t, t_end, &mut recorder),
            AnySlave::Fmi3(slave) => integrate(slave, t, t_end, &mut recorder),
        }?;
        if !goes_on {
            return Ok(terminated(name, t));
        }
        if let Some(set) = set_inputs.as_mut() {
            set(system, t)?;
        }
    }
}

/// One integration of `slave` from `t` towards `t_end`, recording on the way, and the event it
/// stopped at handled (rows before and after its event iteration): the time reached, and
/// whether the simulation goes on.
fn integrate<S: ModelExchangeHost + OutputSource>(
    slave: &mut S,
    t: f64,
    t_end: f64,
    recorder: &mut Recorder<'_>,
) -> Result<(f64, bool), RunError> {
    let fmi = |t: f64| move |error: FmiError| RunError::Fmi { time: Some(t), error };
    let reached = slave.integrate(t_end, recorder).map_err(fmi(t))?;
    let t = slave.integrator().map_or(t_end, |i| i.t);
    match reached {
        Reached::End => Ok((t, true)),
        Reached::Event => {
            recorder.record(slave, t).map_err(fmi(t))?;
            if !slave.handle_event().map_err(fmi(t))? {
                return Ok((t, false));
            }
            recorder.record(slave, t).map_err(fmi(t))?;
            Ok((t, true))
        }
        Reached::Terminated => {
            recorder.record(slave, t).map_err(fmi(t))?;
            Ok((t, false))
        }
    }
}

fn terminated(instance: String, time: f64) -> Ending {
    Ending::Terminated(Termination {
        instance,
        cause: "terminateSimulation".into(),
        time,
        message: "the Model Exchange FMU asked to end the simulation (terminateSimulation)".into(),
    })
}
