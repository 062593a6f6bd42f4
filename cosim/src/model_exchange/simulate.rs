//! `actccs simulate` of a Model Exchange FMU: the stepping part of [`crate::simulate`] once the
//! instance is initialized (its initial event iteration done, its first row recorded).
//!
//! The rows are FMPy's (`simulate_fmu(..., fmi_type='ModelExchange')`, record_events on): one
//! at every output time, and at every event two rows at the event's time, the values before
//! and after its event iteration. Inputs from a CSV are set as FMPy's `simulateME` sets them
//! (fmpy/simulation.py; its CVode takes them as they are between communication points,
//! fmpy/sundials): the communication points are the output times and the table's input
//! events (a time given twice, a change of a held input); at each, the interpolated inputs'
//! values there (before an input event's step) are set before its row is recorded, and held
//! over the next integration; an input event is an event (two rows) whose event iteration
//! starts with all inputs at their values after the step.

use crate::algorithm::Termination;
use crate::error::RunError;
use crate::import::{AnySlave, FmiError};
use crate::simulate::Ending;
use crate::system::{Bus, OutputReader, OutputSource, Signal, System};

use super::integrator::{is_close, Outputs, Reached};
use super::unit::ModelExchangeHost;

/// Which values of an input table at a time given twice (a step) to set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The interpolated inputs only, up to the step.
    Before,
    /// Every input, the step taken.
    After,
}

/// Sets the FMU's inputs at a time (from the `--input` table).
pub type SetInputs<'a> = &'a mut dyn FnMut(&mut System, f64, Side) -> Result<(), RunError>;

/// The `--input` table as the integration needs it.
pub struct Inputs<'a> {
    pub set: SetInputs<'a>,
    /// The input events, increasing.
    pub events: Vec<f64>,
}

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
/// into `rows`, with the inputs of a table if any.
pub fn run(
    system: &mut System,
    times: &[f64],
    signals: &[Signal],
    rows: &mut Vec<(f64, Vec<String>)>,
    inputs: Option<Inputs<'_>>,
) -> Result<Ending, RunError> {
    let Some(&stop) = times.last() else { return Ok(Ending::Completed) };
    let mut inputs = inputs;
    loop {
        let t = system.instances[0].slave.integrator().map_or(stop, |i| i.t);
        if t >= stop || is_close(t, stop) {
            return Ok(Ending::Completed);
        }
        let next = |points: &[f64]| {
            let i = points.partition_point(|&o| o <= t || is_close(o, t));
            points.get(i).copied()
        };
        // With inputs, each stretch between communication points is integrated on its own
        // (the inputs held over it), and the rows are recorded here; without, in one
        // integration that records the output times on the way.
        let (t_end, inside) = match &inputs {
            Some(i) => {
                let output = next(times).unwrap_or(stop);
                (next(&i.events).map_or(output, |e| e.min(output)), &[][..])
            }
            None => (stop, times),
        };
        let inst = &mut system.instances[0];
        let name = inst.name.clone();
        let (any, reader) = inst.slave_and_outputs();
        let mut recorder =
            Recorder { times: inside, reader, bus: &mut system.bus, signals, rows: &mut *rows };
        let step = match &inputs {
            None => match any {
                AnySlave::Fmi2(slave) => integrate(slave, t, t_end, &mut recorder),
                AnySlave::Fmi3(slave) => integrate(slave, t, t_end, &mut recorder),
            }?,
            Some(_) => {
                let reached = match any {
                    AnySlave::Fmi2(slave) => slave.integrate(t_end, &mut recorder),
                    AnySlave::Fmi3(slave) => slave.integrate(t_end, &mut recorder),
                }
                .map_err(fmi(t))?;
                let t = system.instances[0].slave.integrator().map_or(t_end, |i| i.t);
                let inputs = inputs.as_mut().expect("this arm has inputs");
                communication_point(system, times, signals, rows, inputs, reached, t)?
            }
        };
        let (t, goes_on) = step;
        if !goes_on {
            return Ok(terminated(name, t));
        }
    }
}

/// Whether the increasing `points` hold one [`is_close`] to `t`.
fn contains(points: &[f64], t: f64) -> bool {
    let i = points.partition_point(|&p| p < t && !is_close(p, t));
    points.get(i).is_some_and(|&p| is_close(p, t))
}

fn fmi(t: f64) -> impl Fn(FmiError) -> RunError {
    move |error: FmiError| RunError::Fmi { time: Some(t), error }
}

/// At a communication point `t` an integration with inputs `reached`: the interpolated inputs
/// there, then the rows (one at an output time; before and after the event iteration at an
/// event, an input event's with all inputs after its step). The time and whether the
/// simulation goes on.
fn communication_point(
    system: &mut System,
    times: &[f64],
    signals: &[Signal],
    rows: &mut Vec<(f64, Vec<String>)>,
    inputs: &mut Inputs<'_>,
    reached: Reached,
    t: f64,
) -> Result<(f64, bool), RunError> {
    let record = |system: &mut System, rows: &mut Vec<(f64, Vec<String>)>| {
        system.instances[0].read_outputs(&mut system.bus).map_err(fmi(t))?;
        rows.push((t, crate::simulate::fields(&system.bus, signals)));
        Ok::<(), RunError>(())
    };
    if reached == Reached::Terminated {
        record(system, rows)?;
        return Ok((t, false));
    }
    (inputs.set)(system, t, Side::Before)?;
    let input_event = contains(&inputs.events, t);
    if reached == Reached::Event || input_event {
        record(system, rows)?;
        if input_event {
            (inputs.set)(system, t, Side::After)?;
        }
        let slave = &mut system.instances[0].slave;
        let goes_on = match slave {
            AnySlave::Fmi2(s) => s.handle_event(),
            AnySlave::Fmi3(s) => s.handle_event(),
        }
        .map_err(fmi(t))?;
        if !goes_on {
            return Ok((t, false));
        }
        record(system, rows)?;
    } else if contains(times, t) {
        record(system, rows)?;
    }
    Ok((t, true))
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
