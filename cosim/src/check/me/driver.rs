//! Drives any FMI 2.0 Model Exchange FMU for the check groups, as [`crate::check::driver`]
//! drives a Co-Simulation one: instances in a chosen state of the §3.2.3 state machine, every
//! function of its table called with valid arguments, and "steps" of the DefaultExperiment's
//! step size that the checker integrates itself.
//!
//! The integration is explicit Euler at the step size, with the event handling the standard
//! asks of an importer (FMI 2.0 §3.2.3): fmi2CompletedIntegratorStep after every step (unless
//! completedIntegratorStepNotNeeded), the event indicators read after it, a time event never
//! stepped over, and at any event fmi2EnterEventMode, the event iteration (bounded:
//! [`MAX_EVENT_ITERATIONS`]) and fmi2EnterContinuousTimeMode. A state event is handled at the
//! end of the step in which an indicator changed sign, not located: the checker asks whether
//! the FMU answers the calls of an integration, not how accurate one is.
//!
//! The variables, start values, outputs and the common functions (fmi2Get*, fmi2Set*, the FMU
//! states) are the Co-Simulation driver's ([`Target`]): only the interface's own calls are here.

use std::cell::Cell;

use actccs_fmi2_spec::{Function, MeCall, MeFunction, MeState, State};
use actccs_fmi_sys::fmi2::{fmi2EventInfo, fmi2ModelExchange};

use crate::check::drive::{Driven, Driver, Run};
use crate::check::driver::{messages, status_name, trace, Target};
use crate::check::xml::Md;
use crate::import::raw::{RawFmu, RawInstance, RawStatus};
use crate::model_exchange::functions::EventInfo;
use crate::model_exchange::integrator::crossed;

/// An event iteration that has not reached its fixed point after this many
/// fmi2NewDiscreteStates calls is reported as not converging.
pub const MAX_EVENT_ITERATIONS: usize = 100;

/// Events in one step of the check's integration beyond this many (time events at the same
/// instant again and again) end it with an error instead of looping.
const MAX_EVENTS_PER_STEP: usize = 1000;

/// What the integration met on the way, for the findings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EventCounts {
    pub state: usize,
    pub time: usize,
    pub step: usize,
    /// fmi2NewDiscreteStates calls, over all event iterations.
    pub iterations: usize,
    /// The most any one event iteration took.
    pub longest: usize,
    /// fmi2CompletedIntegratorStep calls.
    pub completed_steps: usize,
}

/// A Model Exchange instance and what the check's integration keeps between steps.
pub struct MeInstance<'a> {
    pub raw: RawInstance<'a>,
    /// The event indicators at the instance's time.
    z: Vec<f64>,
    next_time_event: Option<f64>,
    pub counts: EventCounts,
}

/// Where an event iteration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iteration {
    /// fmi2NewDiscreteStates calls until newDiscreteStatesNeeded was false (or the FMU asked
    /// to terminate).
    pub calls: usize,
    pub terminate: bool,
    pub next_time_event: Option<f64>,
}

/// One Model Exchange FMU to drive.
pub struct MeTarget<'a> {
    pub base: Target<'a>,
    /// Continuous states (ModelStructure/Derivatives) and event indicators.
    pub nx: usize,
    pub nz: usize,
    pub completed_step_needed: bool,
    /// The states' start values (0 where none), what fmi2SetContinuousStates is called with
    /// by the illegal calls.
    x_start: Vec<f64>,
    counter: Cell<u32>,
}

/// A ModelExchange capability flag (xs:boolean, default false).
pub fn me_flag(md: &Md, name: &str) -> bool {
    matches!(
        md.model_exchange.as_ref().and_then(|c| c.get(name)).map(str::trim),
        Some("true" | "1")
    )
}

/// The common function (the Co-Simulation driver calls it), or None for one of Model Exchange.
fn common(f: MeCall) -> Option<Function> {
    match f {
        MeCall::Common(c) => Some(c),
        MeCall::Me(_) => None,
    }
}

/// The Co-Simulation state with the same rules for setting variables (FMI 2.0 §3.2.3 and
/// §4.2.4 footnotes): before and in initialization parameters and inputs, later inputs and
/// tunable parameters.
fn settable_as(state: MeState) -> State {
    match state {
        MeState::Instantiated => State::Instantiated,
        MeState::InitializationMode => State::InitializationMode,
        _ => State::StepComplete,
    }
}

impl<'a> MeTarget<'a> {
    pub fn new(raw: &'a RawFmu, md: &Md, resource_uri: String) -> MeTarget<'a> {
        let mut base = Target::new(raw, md, resource_uri);
        base.can_get_set = me_flag(md, "canGetAndSetFMUstate");
        base.can_serialize = me_flag(md, "canSerializeFMUstate");
        base.only_once = me_flag(md, "canBeInstantiatedOnlyOncePerProcess");
        let nz =
            md.root.get("numberOfEventIndicators").and_then(|n| n.trim().parse().ok()).unwrap_or(0);
        // The states, in the order of Derivatives (FMI 2.0 §3.2.1: the order of x).
        let x_start = md
            .derivatives
            .iter()
            .map(|e| {
                e.get("index")
                    .and_then(|i| i.trim().parse::<usize>().ok())
                    .and_then(|i| md.variables.get(i.wrapping_sub(1)))
                    .and_then(|d| d.type_attr("derivative"))
                    .and_then(|s| s.trim().parse::<usize>().ok())
                    .and_then(|s| md.variables.get(s.wrapping_sub(1)))
                    .and_then(|s| s.start())
                    .and_then(|v| v.trim().parse().ok())
                    .unwrap_or(0.0)
            })
            .collect::<Vec<f64>>();
        MeTarget {
            base,
            nx: x_start.len(),
            nz,
            completed_step_needed: !me_flag(md, "completedIntegratorStepNotNeeded"),
            x_start,
            counter: Cell::new(0),
        }
    }

    /// Calls `f` and fails with its messages unless it succeeded (the Co-Simulation driver's).
    fn ok(
        &self,
        inst: &RawInstance<'_>,
        what: &str,
        f: impl FnOnce(&RawInstance<'_>) -> RawStatus,
    ) -> Result<(), String> {
        self.base.ok(inst, what, f)
    }

    /// A new instance (named me-check1, …) as Model Exchange, with the `--set` start values.
    pub fn instantiate(&self) -> Result<MeInstance<'a>, String> {
        let n = self.counter.get() + 1;
        self.counter.set(n);
        trace("fmi2Instantiate");
        let b = &self.base;
        let raw = b
            .raw
            .instantiate_as(
                &format!("me-check{n}"),
                fmi2ModelExchange,
                &b.guid,
                &b.resource_uri,
                true,
            )
            .map_err(|log| {
                format!(
                    "fmi2Instantiate(fmi2ModelExchange) returned NULL: {}",
                    messages(&log.take_all())
                )
            })?;
        b.apply_start_values(&raw)?;
        Ok(MeInstance { raw, z: vec![0.0; self.nz], next_time_event: None, counts: <_>::default() })
    }

    /// fmi2NewDiscreteStates until newDiscreteStatesNeeded is false or the FMU asks to
    /// terminate, at most [`MAX_EVENT_ITERATIONS`] times (the instance is in Event Mode).
    pub fn event_iteration(&self, inst: &mut MeInstance<'_>, t: f64) -> Result<Iteration, String> {
        for calls in 1..=MAX_EVENT_ITERATIONS {
            let mut info = fmi2EventInfo::default();
            self.ok(&inst.raw, "fmi2NewDiscreteStates", |i| i.new_discrete_states(&mut info))?;
            let info = EventInfo::from(info);
            inst.counts.iterations += 1;
            inst.counts.longest = inst.counts.longest.max(calls);
            if info.terminate_simulation || !info.new_discrete_states_needed {
                inst.next_time_event = info.next_event_time;
                return Ok(Iteration {
                    calls,
                    terminate: info.terminate_simulation,
                    next_time_event: info.next_event_time,
                });
            }
        }
        Err(format!(
            "the event iteration at t = {t} has no fixed point: fmi2NewDiscreteStates still \
             returned newDiscreteStatesNeeded = fmi2True after {MAX_EVENT_ITERATIONS} calls"
        ))
    }

    /// From Event Mode: fmi2EnterContinuousTimeMode and the event indicators read there.
    pub fn continuous_time_mode(&self, inst: &mut MeInstance<'_>) -> Result<(), String> {
        self.ok(&inst.raw, "fmi2EnterContinuousTimeMode", |i| i.enter_continuous_time_mode())?;
        self.indicators(inst)
    }

    fn indicators(&self, inst: &mut MeInstance<'_>) -> Result<(), String> {
        if self.nz > 0 {
            let z = &mut inst.z;
            self.ok(&inst.raw, "fmi2GetEventIndicators", |i| i.get_event_indicators(z))?;
        }
        Ok(())
    }

    /// Moves a new instance along the normal path to `state` (not Error): setup,
    /// initialization, the initial event iteration, continuous-time mode, termination.
    pub fn advance(&self, inst: &mut MeInstance<'_>, state: MeState) -> Result<f64, String> {
        let b = &self.base;
        let time = b.start;
        if state == MeState::Instantiated {
            return Ok(time);
        }
        self.ok(&inst.raw, "fmi2SetupExperiment", |i| i.setup_experiment(None, b.start, b.stop))?;
        self.ok(&inst.raw, "fmi2EnterInitializationMode", |i| i.enter_initialization_mode())?;
        if state == MeState::InitializationMode {
            return Ok(time);
        }
        self.ok(&inst.raw, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode())?;
        if state == MeState::EventMode {
            return Ok(time);
        }
        if self.event_iteration(inst, time)?.terminate {
            return Err(format!(
                "the FMU asked to terminate in its initial event iteration (t = {time}): no \
                 Continuous-Time Mode to reach"
            ));
        }
        self.continuous_time_mode(inst)?;
        if state == MeState::ContinuousTimeMode {
            return Ok(time);
        }
        if state == MeState::Terminated {
            self.ok(&inst.raw, "fmi2Terminate", |i| i.terminate())?;
            return Ok(time);
        }
        Err(format!("the driver cannot reach state {}", state.name()))
    }

    /// One step of the check's integration from `t` to `t_end` (events inside it handled);
    /// `Ok(true)` when the FMU ended the simulation on the way (a legal end).
    fn integrate(&self, inst: &mut MeInstance<'_>, t: f64, t_end: f64) -> Result<bool, String> {
        let mut t = t;
        let close = |a: f64, b: f64| crate::model_exchange::integrator::is_close(a, b);
        for _ in 0..MAX_EVENTS_PER_STEP {
            if t >= t_end || close(t, t_end) {
                return Ok(false);
            }
            let target = match inst.next_time_event {
                Some(te) if te > t && te < t_end && !close(te, t_end) => te,
                _ => t_end,
            };
            let raw = &inst.raw;
            if self.nx > 0 {
                let (mut x, mut dx) = (vec![0.0; self.nx], vec![0.0; self.nx]);
                self.ok(raw, "fmi2GetContinuousStates", |i| i.get_continuous_states(&mut x))?;
                self.ok(raw, "fmi2GetDerivatives", |i| i.get_derivatives(&mut dx))?;
                for (x, dx) in x.iter_mut().zip(&dx) {
                    *x += (target - t) * dx;
                }
                self.ok(raw, "fmi2SetTime", |i| i.set_time(target))?;
                self.ok(raw, "fmi2SetContinuousStates", |i| i.set_continuous_states(&x))?;
            } else {
                self.ok(raw, "fmi2SetTime", |i| i.set_time(target))?;
            }
            t = target;
            let mut step_event = false;
            if self.completed_step_needed {
                let mut out = (false, false);
                self.ok(raw, "fmi2CompletedIntegratorStep", |i| {
                    let (s, enter, terminate) = i.completed_integrator_step(true);
                    out = (enter, terminate);
                    s
                })?;
                inst.counts.completed_steps += 1;
                if out.1 {
                    return Ok(true);
                }
                step_event = out.0;
            }
            let before = inst.z.clone();
            self.indicators(inst)?;
            let state_event = crossed(&before, &inst.z);
            let time_event = inst.next_time_event.is_some_and(|te| te <= t || close(te, t));
            if !(state_event || time_event || step_event) {
                continue;
            }
            inst.counts.state += usize::from(state_event);
            inst.counts.time += usize::from(time_event);
            inst.counts.step += usize::from(step_event);
            self.ok(&inst.raw, "fmi2EnterEventMode", |i| i.enter_event_mode())?;
            if self.event_iteration(inst, t)?.terminate {
                return Ok(true);
            }
            self.continuous_time_mode(inst)?;
        }
        Err(format!(
            "more than {MAX_EVENTS_PER_STEP} events between t = {t} and t = {t_end}: the FMU \
             keeps asking for events at the same time"
        ))
    }

    /// `n` steps of the step size from `time` (in Continuous-Time Mode), the outputs after
    /// each; fewer when the FMU ends the simulation.
    pub fn steps(
        &self,
        inst: &mut MeInstance<'_>,
        time: &mut f64,
        n: usize,
    ) -> Result<Vec<Vec<String>>, String> {
        let h = self.base.step;
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let t = *time;
            match self.integrate(inst, t, t + h) {
                Ok(true) => break,
                Ok(false) => {}
                Err(e) => return Err(format!("step {} from t = {t}: {e}", k + 1)),
            }
            *time = t + h;
            out.push(self.base.read_outputs(&mut inst.raw)?);
        }
        Ok(out)
    }

    /// Setup, initialization (outputs read in it), the initial event iteration, `n` steps,
    /// termination.
    pub fn full_run(&self, inst: &mut MeInstance<'_>, n: usize) -> Result<Run, String> {
        let mut time = self.advance(inst, MeState::InitializationMode)?;
        let init = self.base.read_outputs(&mut inst.raw)?;
        self.ok(&inst.raw, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode())?;
        let iteration = self.event_iteration(inst, time)?;
        let steps = if iteration.terminate {
            Vec::new()
        } else {
            self.continuous_time_mode(inst)?;
            self.steps(inst, &mut time, n)?
        };
        self.ok(&inst.raw, "fmi2Terminate", |i| i.terminate())?;
        Ok(Run { init, steps })
    }

    /// Calls `f` on the instance in `slot` with valid arguments: the common functions as the
    /// Co-Simulation driver calls them, the Model Exchange ones with the FMU's nx and nz.
    fn invoke(
        &self,
        slot: &mut Option<MeInstance<'a>>,
        f: MeCall,
        state: MeState,
        time: f64,
    ) -> RawStatus {
        let f = match f {
            MeCall::Common(c) => {
                let Some(MeInstance { raw, z, next_time_event, counts }) = slot.take() else {
                    return 3;
                };
                let mut raw_slot = Some(raw);
                let s = self.base.invoke(&mut raw_slot, c, settable_as(state), time);
                *slot = raw_slot.map(|raw| MeInstance { raw, z, next_time_event, counts });
                return s;
            }
            MeCall::Me(f) => f,
        };
        let Some(inst) = slot.as_mut() else { return 3 };
        let raw = &inst.raw;
        trace(f.name());
        let (mut x, mut z) = (vec![0.0; self.nx], vec![0.0; self.nz]);
        match f {
            MeFunction::EnterEventMode => raw.enter_event_mode(),
            MeFunction::NewDiscreteStates => raw.new_discrete_states(&mut fmi2EventInfo::default()),
            MeFunction::EnterContinuousTimeMode => raw.enter_continuous_time_mode(),
            MeFunction::CompletedIntegratorStep => raw.completed_integrator_step(true).0,
            MeFunction::SetTime => raw.set_time(time),
            MeFunction::SetContinuousStates => raw.set_continuous_states(&self.x_start),
            MeFunction::GetEventIndicators => raw.get_event_indicators(&mut z),
            MeFunction::GetContinuousStates => raw.get_continuous_states(&mut x),
            MeFunction::GetDerivatives => raw.get_derivatives(&mut x),
            MeFunction::GetNominalsOfContinuousStates => {
                raw.get_nominals_of_continuous_states(&mut x)
            }
        }
    }
}

/// The states the illegal calls are tried in: every state but Fatal (which cannot be
/// provoked safely).
pub const TESTED: &[MeState] = MeState::ALL.split_at(6).0;

impl<'a> Driver for MeTarget<'a> {
    type Instance = MeInstance<'a>;
    type State = MeState;
    type Function = MeCall;

    const STEPPING: MeState = MeState::ContinuousTimeMode;
    const ERROR: MeState = MeState::Error;
    /// Instantiated to Terminated: the states a legal path reaches.
    const FREED_IN: &'static [MeState] = MeState::ALL.split_at(5).0;
    const TESTED: &'static [MeState] = TESTED;
    const PREFIX: &'static str = "fmi2";
    const INTERFACE: &'static str = "Model Exchange";
    const NOT_CALLED: &'static str =
        "no variable to pass (nvr = 0), or no continuous state or event indicator (nx = 0, nz = 0)";

    fn state_name(state: MeState) -> &'static str {
        state.name()
    }

    fn function_name(f: MeCall) -> &'static str {
        f.name()
    }

    fn status_name(s: RawStatus) -> String {
        status_name(s)
    }

    fn guid(&self) -> &str {
        &self.base.guid
    }

    fn step_size(&self) -> f64 {
        self.base.step
    }

    fn only_once(&self) -> bool {
        self.base.only_once
    }

    fn can_get_set(&self) -> bool {
        self.base.can_get_set
    }

    fn can_serialize(&self) -> bool {
        self.base.can_serialize
    }

    fn instantiate(&self) -> Result<MeInstance<'a>, String> {
        MeTarget::instantiate(self)
    }

    fn instance_in(&self, state: MeState) -> Result<Driven<MeInstance<'a>>, String> {
        if state == MeState::Error {
            return super::error_state::provoke(self);
        }
        let mut instance = self.instantiate()?;
        let time = self.advance(&mut instance, state)?;
        Ok(Driven { instance, time, how: String::new() })
    }

    fn apply_start_values(&self, inst: &MeInstance<'a>) -> Result<(), String> {
        self.base.apply_start_values(&inst.raw)
    }

    fn full_run(&self, inst: &mut MeInstance<'a>, n: usize) -> Result<Run, String> {
        MeTarget::full_run(self, inst, n)
    }

    fn steps(
        &self,
        inst: &mut MeInstance<'a>,
        time: &mut f64,
        n: usize,
    ) -> Result<Vec<Vec<String>>, String> {
        MeTarget::steps(self, inst, time, n)
    }

    fn reset(&self, inst: &MeInstance<'a>) -> RawStatus {
        trace("fmi2Reset");
        inst.raw.reset()
    }

    fn run_length(&self, cap: usize) -> usize {
        self.base.run_length(cap)
    }

    fn output_names(&self) -> Vec<String> {
        self.base.output_names()
    }

    fn illegal_in(&self, state: MeState) -> Vec<MeCall> {
        MeCall::illegal_in(state).filter(|f| *f != MeCall::Common(Function::FreeInstance)).collect()
    }

    fn has_arguments(&self, f: MeCall, state: MeState) -> bool {
        match f {
            MeCall::Me(
                MeFunction::SetContinuousStates
                | MeFunction::GetContinuousStates
                | MeFunction::GetDerivatives
                | MeFunction::GetNominalsOfContinuousStates,
            ) => self.nx > 0,
            MeCall::Me(MeFunction::GetEventIndicators) => self.nz > 0,
            _ => common(f).is_none_or(|c| self.base.has_arguments(c, settable_as(state))),
        }
    }

    fn invoke(
        &self,
        slot: &mut Option<MeInstance<'a>>,
        f: MeCall,
        state: MeState,
        time: f64,
    ) -> RawStatus {
        MeTarget::invoke(self, slot, f, state, time)
    }

    crate::check::drive::forward_to_instance!(MeInstance<'a>, raw);
}
