//! The "me:events" group: what only Model Exchange asks of an FMU. me.events.initial: the
//! event iteration after fmi2ExitInitializationMode reaches its fixed point (within
//! [`MAX_EVENT_ITERATIONS`] fmi2NewDiscreteStates calls). me.events.integration: the
//! DefaultExperiment integrated by the checker (explicit Euler at the step size, at most
//! [`STEPS`] steps) with fmi2CompletedIntegratorStep after each step and the state, time and
//! step events the FMU raises handled by event iterations that converge.

use actccs_fmi2_spec::MeState;

use super::driver::{MeTarget, MAX_EVENT_ITERATIONS};
use crate::check::drive::Driver;
use crate::check::groups::Sink;
use crate::check::Finding;

/// The most steps of the integration checked.
pub const STEPS: usize = 1000;

pub const IDS: [&str; 2] = ["events.initial", "events.integration"];

pub fn run(t: &MeTarget<'_>, sink: &mut Sink<'_>) {
    sink.begin(IDS[0]);
    let mut d = match t.instance_in(MeState::EventMode) {
        Ok(d) => d,
        Err(e) => {
            sink.skip_rest(&IDS, &format!("cannot bring the FMU into EventMode: {e}"));
            return;
        }
    };
    let time = d.time;
    let iteration = match t.event_iteration(&mut d.instance, time) {
        Ok(i) => i,
        Err(e) => {
            sink.fail_rest(&IDS, &e);
            return;
        }
    };
    let next = match iteration.next_time_event {
        Some(te) => format!(", next time event at t = {te}"),
        None => String::new(),
    };
    sink.put(Finding::pass(
        IDS[0],
        format!(
            "fixed point after {} fmi2NewDiscreteStates call(s) at t = {time} (at most \
             {MAX_EVENT_ITERATIONS} allowed){next}{}",
            iteration.calls,
            if iteration.terminate { "; the FMU asked to terminate" } else { "" }
        ),
    ));
    if iteration.terminate {
        sink.skip_rest(&IDS[1..], "the FMU asked to terminate in its initial event iteration");
        return;
    }
    sink.begin(IDS[1]);
    let n = t.run_length(STEPS);
    let result = t.continuous_time_mode(&mut d.instance).and_then(|()| {
        let mut at = time;
        t.steps(&mut d.instance, &mut at, n)
    });
    match result {
        Err(e) => sink.put(Finding::fail(IDS[1], e)),
        Ok(steps) => {
            let c = d.instance.counts;
            let completed = if t.completed_step_needed {
                format!("{} fmi2CompletedIntegratorStep calls", c.completed_steps)
            } else {
                "no fmi2CompletedIntegratorStep (completedIntegratorStepNotNeeded)".into()
            };
            let ended = if steps.len() < n {
                format!(" (the FMU ended the simulation after {} steps, a legal end)", steps.len())
            } else {
                String::new()
            };
            sink.put(Finding::pass(
                IDS[1],
                format!(
                    "{} Euler steps of {} s, {completed}, {} continuous states, {} event \
                     indicators: {} state, {} time and {} step events, every event iteration at \
                     its fixed point within {} fmi2NewDiscreteStates calls{ended}",
                    steps.len(),
                    t.step_size(),
                    t.nx,
                    t.nz,
                    c.state,
                    c.time,
                    c.step,
                    c.longest
                ),
            ));
        }
    }
}
