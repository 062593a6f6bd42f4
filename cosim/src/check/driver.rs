//! Drives any FMI 2.0 Co-Simulation FMU through the raw escape hatch: instances in a chosen
//! state of the §4.2.4 state machine, and every instance function called with valid arguments
//! derived from its modelDescription.xml. Used by the checker's child processes and by the
//! state-machine matrix test.

use std::cell::Cell;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

use actccs_fmi_sys::fmi2::{
    fmi2DoStepStatus, fmi2FMUstate, fmi2LastSuccessfulTime, fmi2PendingStatus, fmi2Terminated,
};

use super::drive::{Driver, Run};
use super::table::{Function, State};
use super::xml::Md;
use crate::import::raw::{RawFmu, RawInstance, RawStatus};
use crate::import::LogRecord;

static TRACE: AtomicBool = AtomicBool::new(false);

/// In a checker child: print `CALL <what>` before every FMI call, so that the parent can name
/// the call during which a crash happened.
pub fn enable_trace() {
    TRACE.store(true, Ordering::Relaxed);
}

pub fn trace(what: &str) {
    if TRACE.load(Ordering::Relaxed) {
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "CALL {what}");
        let _ = out.flush();
    }
}

/// The name of a raw status.
pub fn status_name(s: RawStatus) -> String {
    match actccs_fmi2_spec::status_name(s) {
        Some(name) => name.into(),
        None => format!("{s} (not an fmi2Status)"),
    }
}

pub fn succeeded(s: RawStatus) -> bool {
    s == 0 || s == 1
}

/// A variable as the driver needs it.
#[derive(Debug, Clone)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    /// Real, Integer (also Enumeration), Boolean or String.
    pub kind: &'static str,
    pub causality: String,
    pub variability: String,
    pub start: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// One FMU to drive: its library, description and experiment.
pub struct Target<'a> {
    pub raw: &'a RawFmu,
    pub guid: String,
    pub resource_uri: String,
    pub vars: Vec<Var>,
    pub start: f64,
    pub stop: Option<f64>,
    pub step: f64,
    pub can_get_set: bool,
    pub can_serialize: bool,
    pub only_once: bool,
    /// NAME=VALUE start values set after every fmi2Instantiate.
    pub start_values: Vec<String>,
    counter: Cell<u32>,
}

/// An FMI 2.0 instance and its communication point.
pub type Driven<'a> = super::drive::Driven<RawInstance<'a>>;

/// What the FMU logged, for a finding.
pub fn messages(records: &[LogRecord]) -> String {
    let m: Vec<String> =
        records.iter().map(|r| format!("[{}] {}", r.category, r.message)).collect();
    if m.is_empty() {
        "nothing logged".into()
    } else {
        m.join(" | ")
    }
}

impl<'a> Target<'a> {
    pub fn new(raw: &'a RawFmu, md: &Md, resource_uri: String) -> Target<'a> {
        let vars = md
            .variables
            .iter()
            .filter_map(|v| {
                let kind = match v.kind() {
                    "Real" => "Real",
                    "Integer" | "Enumeration" => "Integer",
                    "Boolean" => "Boolean",
                    "String" => "String",
                    _ => return None,
                };
                let num = |a: &str| v.type_attr(a).and_then(|s| s.trim().parse::<f64>().ok());
                Some(Var {
                    name: v.name().to_string(),
                    vr: v.value_reference()?,
                    kind,
                    causality: v.causality().to_string(),
                    variability: v.variability().to_string(),
                    start: v.start().map(str::to_string),
                    min: num("min"),
                    max: num("max"),
                })
            })
            .collect();
        let (start, stop, step) = experiment(md);
        Target {
            raw,
            guid: md.guid().unwrap_or("").to_string(),
            resource_uri,
            vars,
            start,
            stop,
            step,
            can_get_set: md.flag("canGetAndSetFMUstate"),
            can_serialize: md.flag("canSerializeFMUstate"),
            only_once: md.flag("canBeInstantiatedOnlyOncePerProcess"),
            start_values: Vec::new(),
            counter: Cell::new(0),
        }
    }

    /// A new instance (named check1, check2, …).
    pub fn instantiate(&self) -> Result<RawInstance<'a>, String> {
        let n = self.counter.get() + 1;
        self.counter.set(n);
        trace("fmi2Instantiate");
        let inst = self
            .raw
            // Logging on: a FAIL quotes what the FMU says about it (many FMUs, e.g. pythonfmu's,
            // log nothing with logging off).
            .instantiate(&format!("check{n}"), &self.guid, &self.resource_uri, true)
            .map_err(|log| {
                format!("fmi2Instantiate returned NULL: {}", messages(&log.take_all()))
            })?;
        self.apply_start_values(&inst)?;
        Ok(inst)
    }

    /// Sets the NAME=VALUE start values (after fmi2Instantiate or fmi2Reset).
    pub fn apply_start_values(&self, inst: &RawInstance<'_>) -> Result<(), String> {
        self.start_values.iter().try_for_each(|sv| self.apply_start_value(inst, sv))
    }

    /// Sets one NAME=VALUE start value.
    fn apply_start_value(&self, inst: &RawInstance<'_>, sv: &str) -> Result<(), String> {
        let (name, value) = sv
            .split_once('=')
            .ok_or_else(|| format!("start value \"{sv}\": expected NAME=VALUE"))?;
        let v = self
            .vars
            .iter()
            .find(|v| v.name == name.trim())
            .ok_or_else(|| format!("start value {sv}: no variable named {name}"))?;
        let value = value.trim();
        let bad = || format!("start value {sv}: not a valid {}", v.kind);
        let what = format!("fmi2Set{} {name}", v.kind);
        match v.kind {
            "Real" => {
                let x: f64 = value.parse().map_err(|_| bad())?;
                self.ok(inst, &what, |i| i.set_real(&[v.vr], &[x]))
            }
            "Integer" => {
                let x: i32 = value.parse().map_err(|_| bad())?;
                self.ok(inst, &what, |i| i.set_integer(&[v.vr], &[x]))
            }
            "Boolean" => {
                let x = match value {
                    "true" | "1" => 1,
                    "false" | "0" => 0,
                    _ => return Err(bad()),
                };
                self.ok(inst, &what, |i| i.set_boolean(&[v.vr], &[x]))
            }
            _ => self.ok(inst, &what, |i| i.set_string(&[v.vr], &[value.as_bytes()])),
        }
    }

    pub fn of_kind(&self, kind: &str) -> impl Iterator<Item = &Var> {
        let kind = kind.to_string();
        self.vars.iter().filter(move |v| v.kind == kind)
    }

    pub fn outputs(&self, kind: &str) -> Vec<u32> {
        self.of_kind(kind).filter(|v| v.causality == "output").map(|v| v.vr).collect()
    }

    /// Variables of `kind` that may be set in `state` (FMI 2.0 §4.2.4 footnotes): before and in
    /// initialization inputs and parameters with a start, later inputs and tunable parameters.
    pub fn settable(&self, kind: &str, state: State) -> Vec<&Var> {
        self.of_kind(kind)
            .filter(|v| v.start.is_some())
            .filter(|v| match state {
                State::Instantiated | State::InitializationMode => {
                    v.causality == "input" || v.causality == "parameter"
                }
                _ => {
                    v.causality == "input"
                        || (v.causality == "parameter" && v.variability == "tunable")
                }
            })
            .collect()
    }

    /// Calls `f` and fails with its messages unless it succeeded.
    pub(crate) fn ok(
        &self,
        inst: &RawInstance<'_>,
        what: &str,
        f: impl FnOnce(&RawInstance<'_>) -> RawStatus,
    ) -> Result<(), String> {
        trace(what);
        let mark = inst.log().mark();
        let s = f(inst);
        if succeeded(s) {
            Ok(())
        } else {
            Err(format!(
                "{what} returned {}: {}",
                status_name(s),
                messages(&inst.log().take_since(mark))
            ))
        }
    }

    /// Moves a new instance along the normal path to `state` (not Error).
    pub fn advance(&self, inst: &RawInstance<'_>, state: State) -> Result<f64, String> {
        let mut time = self.start;
        if state == State::Instantiated {
            return Ok(time);
        }
        self.ok(inst, "fmi2SetupExperiment", |i| i.setup_experiment(None, self.start, self.stop))?;
        self.ok(inst, "fmi2EnterInitializationMode", |i| i.enter_initialization_mode())?;
        if state == State::InitializationMode {
            return Ok(time);
        }
        self.ok(inst, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode())?;
        if state == State::StepComplete {
            return Ok(time);
        }
        self.ok(inst, "fmi2DoStep", |i| i.do_step(time, self.step, false))?;
        time += self.step;
        if state == State::Terminated {
            self.ok(inst, "fmi2Terminate", |i| i.terminate())?;
            return Ok(time);
        }
        Err(format!("the driver cannot reach state {}", state.name()))
    }

    /// A new instance in `state`. The Error state is provoked, where it can be, by legal means
    /// only: a malformed String parameter at fmi2ExitInitializationMode, or Real inputs or
    /// parameters at their declared bounds; `Err` (a skip with the reason) when none works.
    pub fn instance_in(&self, state: State) -> Result<Driven<'a>, String> {
        if state != State::Error {
            let instance = self.instantiate()?;
            let time = self.advance(&instance, state)?;
            return Ok(Driven { instance, time, how: String::new() });
        }
        let mut tried = Vec::new();
        // 1. A malformed String parameter, refused at fmi2ExitInitializationMode.
        for v in self.of_kind("String").filter(|v| v.causality == "parameter") {
            let inst = self.instantiate()?;
            choose(&format!("{} = a malformed string", v.name));
            trace("fmi2SetString");
            if succeeded(inst.set_string(&[v.vr], &[b"\x01{[ malformed: ;;"])) {
                self.advance(&inst, State::InitializationMode)?;
                trace("fmi2ExitInitializationMode");
                if inst.exit_initialization_mode() == 3 {
                    return Ok(Driven {
                        instance: inst,
                        time: self.start,
                        how: format!("malformed {} at fmi2ExitInitializationMode", v.name),
                    });
                }
            }
            trace("fmi2FreeInstance");
            drop(inst);
            unchoose();
            tried.push(format!("malformed {}", v.name));
        }
        // 2. Every Real input with a declared bound at that bound, then a step. Only declared
        //    bounds: a value outside the declared range is not a legal input (FMI 2.0 §2.2.7
        //    min/max), and an FMU that loops on it (FMPy hangs there too) breaks no rule.
        for sign in [1.0, -1.0] {
            let inputs: Vec<(&Var, f64)> = self
                .of_kind("Real")
                .filter(|v| v.causality == "input")
                .filter_map(|v| declared_bound(v, sign).map(|b| (v, b)))
                .collect();
            if inputs.is_empty() {
                tried.push(format!("no Real input declares a {}", bound_name(sign)));
                continue;
            }
            let inst = self.instantiate()?;
            let time = self.advance(&inst, State::StepComplete)?;
            let vrs: Vec<u32> = inputs.iter().map(|(v, _)| v.vr).collect();
            let values: Vec<f64> = inputs.iter().map(|(_, b)| *b).collect();
            let chosen = chosen_values(&inputs);
            choose(&chosen);
            trace("fmi2SetReal");
            if succeeded(inst.set_real(&vrs, &values)) {
                trace("fmi2DoStep");
                if inst.do_step(time, self.step, false) == 3 {
                    return Ok(Driven {
                        instance: inst,
                        time,
                        how: format!(
                            "the Real inputs at their declared {}: {chosen}, then fmi2DoStep",
                            bound_name(sign)
                        ),
                    });
                }
            }
            trace("fmi2FreeInstance");
            drop(inst);
            unchoose();
            tried.push(format!("inputs at their {} ({chosen})", bound_name(sign)));
        }
        // 3. Every Real parameter with a declared bound at that bound, then initialization.
        for sign in [1.0, -1.0] {
            let params: Vec<(&Var, f64)> = self
                .of_kind("Real")
                .filter(|v| v.causality == "parameter" && v.start.is_some())
                .filter_map(|v| declared_bound(v, sign).map(|b| (v, b)))
                .collect();
            if params.is_empty() {
                tried.push(format!("no Real parameter declares a {}", bound_name(sign)));
                continue;
            }
            let inst = self.instantiate()?;
            let chosen = chosen_values(&params);
            choose(&chosen);
            for (v, b) in &params {
                trace("fmi2SetReal");
                inst.set_real(&[v.vr], &[*b]);
            }
            if self.advance(&inst, State::InitializationMode).is_ok() {
                trace("fmi2ExitInitializationMode");
                if inst.exit_initialization_mode() == 3 {
                    return Ok(Driven {
                        instance: inst,
                        time: self.start,
                        how: format!(
                            "the Real parameters at their declared {}: {chosen}, then \
                             fmi2ExitInitializationMode",
                            bound_name(sign)
                        ),
                    });
                }
            }
            trace("fmi2FreeInstance");
            drop(inst);
            unchoose();
            tried.push(format!("parameters at their {} ({chosen})", bound_name(sign)));
        }
        Err(format!(
            "no legal way to provoke fmi2Error found (values inside the declared ranges only; \
             tried: {})",
            if tried.is_empty() { "nothing applicable".into() } else { tried.join(", ") }
        ))
    }

    /// Reads every output: Reals as bits, then Integers, Booleans, Strings. A type without
    /// outputs is not read at all: a getter with nvr = 0 asks nothing, and some FMUs answer it
    /// with fmi2Fatal.
    pub fn read_outputs(&self, inst: &mut RawInstance<'_>) -> Result<Vec<String>, String> {
        let mut out = Vec::new();
        let real = self.outputs("Real");
        if !real.is_empty() {
            let mut r = vec![0.0; real.len()];
            self.ok(inst, "fmi2GetReal", |i| i.get_real(&real, &mut r))?;
            out.extend(r.iter().map(|x| format!("{:016x}", x.to_bits())));
        }
        let int = self.outputs("Integer");
        if !int.is_empty() {
            let mut n = vec![0; int.len()];
            self.ok(inst, "fmi2GetInteger", |i| i.get_integer(&int, &mut n))?;
            out.extend(n.iter().map(|x| x.to_string()));
        }
        let boolean = self.outputs("Boolean");
        if !boolean.is_empty() {
            let mut b = vec![0; boolean.len()];
            self.ok(inst, "fmi2GetBoolean", |i| i.get_boolean(&boolean, &mut b))?;
            out.extend(b.iter().map(|x| (*x != 0).to_string()));
        }
        let string = self.outputs("String");
        if !string.is_empty() {
            trace("fmi2GetString");
            let (s, values) = inst.get_string(&string);
            if !succeeded(s) {
                return Err(format!("fmi2GetString returned {}", status_name(s)));
            }
            out.extend(values.into_iter().map(|v| v.unwrap_or_default()));
        }
        Ok(out)
    }

    /// `n` steps from `time`, the outputs after each; fewer when the FMU ends the simulation
    /// (fmi2DoStep returns fmi2Discard and fmi2GetBooleanStatus(fmi2Terminated) is true, FMI
    /// 2.0 §4.2.3: a legal end, not a failure).
    pub fn steps(
        &self,
        inst: &mut RawInstance<'_>,
        time: &mut f64,
        n: usize,
    ) -> Result<Vec<Vec<String>>, String> {
        let stepper = super::drive::Stepper {
            function: "fmi2DoStep",
            status_name,
            log: &|i: &RawInstance<'_>| i.log(),
            step: &|i: &mut RawInstance<'_>, t| {
                trace("fmi2DoStep");
                let s = i.do_step(t, self.step, false);
                let ended = s == 2 && {
                    trace("fmi2GetBooleanStatus");
                    i.boolean_status(fmi2Terminated) == (0, true)
                };
                (s, ended)
            },
            read_outputs: &|i: &mut RawInstance<'_>| self.read_outputs(i),
        };
        super::drive::steps(&stepper, inst, time, self.step, n)
    }

    /// How many steps a run takes: the default experiment, at most `cap`.
    pub fn run_length(&self, cap: usize) -> usize {
        match self.stop {
            Some(stop) => (((stop - self.start) / self.step).floor() as usize).clamp(1, cap),
            None => cap,
        }
    }

    /// Whether `f` can be called in `state` with at least one variable: a getter or setter
    /// with nvr = 0 is never called (it tests nothing, and an FMU may answer it with
    /// fmi2Fatal); functions without a variable list always can.
    pub fn has_arguments(&self, f: Function, state: State) -> bool {
        let any =
            |kind: &str, causality: &str| self.of_kind(kind).any(|v| v.causality == causality);
        match f {
            Function::GetReal => self.of_kind("Real").next().is_some(),
            Function::GetInteger => self.of_kind("Integer").next().is_some(),
            Function::GetBoolean => self.of_kind("Boolean").next().is_some(),
            Function::GetString => self.of_kind("String").next().is_some(),
            Function::SetReal => !self.settable("Real", state).is_empty(),
            Function::SetInteger => !self.settable("Integer", state).is_empty(),
            Function::SetBoolean => !self.settable("Boolean", state).is_empty(),
            Function::SetString => !self.settable("String", state).is_empty(),
            Function::GetDirectionalDerivative => any("Real", "output") && any("Real", "input"),
            Function::SetRealInputDerivatives => any("Real", "input"),
            Function::GetRealOutputDerivatives => any("Real", "output"),
            _ => true,
        }
    }

    /// Calls `f` on the instance in `*slot` with valid arguments for `state` (values from the
    /// modelDescription, a communication point `time`), and returns its status. FMU-state
    /// functions first get a state to work on (and free what they made afterwards);
    /// fmi2FreeInstance empties the slot and counts as fmi2OK.
    pub fn invoke(
        &self,
        slot: &mut Option<RawInstance<'a>>,
        f: Function,
        state: State,
        time: f64,
    ) -> RawStatus {
        if f == Function::FreeInstance {
            trace(f.name());
            drop(slot.take());
            return 0;
        }
        let Some(inst) = slot.as_mut() else { return 3 };
        let first = |kind: &str, causality: &str| {
            self.of_kind(kind).find(|v| v.causality == causality).map(|v| v.vr)
        };
        let set_args = |kind: &str| -> (Vec<u32>, Vec<&Var>) {
            let vars = self.settable(kind, state);
            (vars.iter().map(|v| v.vr).collect(), vars)
        };
        let measured = f.name();
        match f {
            Function::FreeInstance => unreachable!("handled above"),
            Function::SetDebugLogging => {
                trace(measured);
                inst.set_debug_logging(false, &[])
            }
            Function::SetupExperiment => {
                trace(measured);
                inst.setup_experiment(None, self.start, self.stop)
            }
            Function::EnterInitializationMode => {
                trace(measured);
                inst.enter_initialization_mode()
            }
            Function::ExitInitializationMode => {
                trace(measured);
                inst.exit_initialization_mode()
            }
            Function::Terminate => {
                trace(measured);
                inst.terminate()
            }
            Function::Reset => {
                trace(measured);
                inst.reset()
            }
            Function::GetReal => {
                let vrs: Vec<u32> = self.of_kind("Real").map(|v| v.vr).collect();
                let mut out = vec![0.0; vrs.len()];
                trace(measured);
                inst.get_real(&vrs, &mut out)
            }
            Function::GetInteger => {
                let vrs: Vec<u32> = self.of_kind("Integer").map(|v| v.vr).collect();
                let mut out = vec![0; vrs.len()];
                trace(measured);
                inst.get_integer(&vrs, &mut out)
            }
            Function::GetBoolean => {
                let vrs: Vec<u32> = self.of_kind("Boolean").map(|v| v.vr).collect();
                let mut out = vec![0; vrs.len()];
                trace(measured);
                inst.get_boolean(&vrs, &mut out)
            }
            Function::GetString => {
                let vrs: Vec<u32> = self.of_kind("String").map(|v| v.vr).collect();
                trace(measured);
                inst.get_string(&vrs).0
            }
            Function::SetReal => {
                let (vrs, vars) = set_args("Real");
                let values: Vec<f64> = vars
                    .iter()
                    .map(|v| v.start.as_deref().and_then(|s| s.trim().parse().ok()).unwrap_or(0.0))
                    .collect();
                trace(measured);
                inst.set_real(&vrs, &values)
            }
            Function::SetInteger => {
                let (vrs, vars) = set_args("Integer");
                let values: Vec<i32> = vars
                    .iter()
                    .map(|v| v.start.as_deref().and_then(|s| s.trim().parse().ok()).unwrap_or(0))
                    .collect();
                trace(measured);
                inst.set_integer(&vrs, &values)
            }
            Function::SetBoolean => {
                let (vrs, vars) = set_args("Boolean");
                let values: Vec<i32> = vars
                    .iter()
                    .map(|v| {
                        i32::from(matches!(v.start.as_deref().map(str::trim), Some("true" | "1")))
                    })
                    .collect();
                trace(measured);
                inst.set_boolean(&vrs, &values)
            }
            Function::SetString => {
                let (vrs, vars) = set_args("String");
                let values: Vec<&[u8]> =
                    vars.iter().map(|v| v.start.as_deref().unwrap_or("").as_bytes()).collect();
                trace(measured);
                inst.set_string(&vrs, &values)
            }
            Function::GetFMUstate
            | Function::SetFMUstate
            | Function::FreeFMUstate
            | Function::SerializedFMUstateSize
            | Function::SerializeFMUstate
            | Function::DeSerializeFMUstate => self.invoke_state_function(inst, f),
            Function::GetDirectionalDerivative => {
                let unknowns: Vec<u32> = first("Real", "output").into_iter().collect();
                let knowns: Vec<u32> = first("Real", "input").into_iter().collect();
                let seed = vec![1.0; knowns.len()];
                let mut out = vec![0.0; unknowns.len()];
                trace(measured);
                inst.get_directional_derivative(&unknowns, &knowns, &seed, &mut out)
            }
            Function::SetRealInputDerivatives => {
                let vrs: Vec<u32> = first("Real", "input").into_iter().collect();
                trace(measured);
                inst.set_real_input_derivatives(&vrs, &vec![1; vrs.len()], &vec![0.0; vrs.len()])
            }
            Function::GetRealOutputDerivatives => {
                let vrs: Vec<u32> = first("Real", "output").into_iter().collect();
                let mut out = vec![0.0; vrs.len()];
                trace(measured);
                inst.get_real_output_derivatives(&vrs, &vec![1; vrs.len()], &mut out)
            }
            Function::DoStep => {
                trace(measured);
                inst.do_step(time, self.step, false)
            }
            Function::CancelStep => {
                trace(measured);
                inst.cancel_step()
            }
            Function::GetStatus => {
                trace(measured);
                inst.get_any_status(0, fmi2DoStepStatus)
            }
            Function::GetRealStatus => {
                trace(measured);
                inst.get_any_status(1, fmi2LastSuccessfulTime)
            }
            Function::GetIntegerStatus => {
                trace(measured);
                inst.get_any_status(2, fmi2DoStepStatus)
            }
            Function::GetBooleanStatus => {
                trace(measured);
                inst.get_any_status(3, fmi2Terminated)
            }
            Function::GetStringStatus => {
                trace(measured);
                inst.get_any_status(4, fmi2PendingStatus)
            }
        }
    }

    fn invoke_state_function(&self, inst: &RawInstance<'_>, f: Function) -> RawStatus {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let mut made: Vec<fmi2FMUstate> = Vec::new();
        // SAFETY: (all calls below) only NULL or states this instance just returned are passed.
        let status = unsafe {
            trace("fmi2GetFMUstate");
            let got = inst.get_fmu_state(&mut state);
            if f == Function::GetFMUstate || !succeeded(got) {
                got
            } else {
                match f {
                    Function::SetFMUstate => {
                        trace("fmi2SetFMUstate");
                        inst.set_fmu_state(state)
                    }
                    Function::FreeFMUstate => {
                        trace("fmi2FreeFMUstate");
                        let s = inst.free_fmu_state(&mut state);
                        if succeeded(s) {
                            state = std::ptr::null_mut();
                        }
                        s
                    }
                    Function::SerializedFMUstateSize => {
                        trace("fmi2SerializedFMUstateSize");
                        inst.serialized_fmu_state_size(state).0
                    }
                    Function::SerializeFMUstate => {
                        trace("fmi2SerializeFMUstate");
                        inst.serialize_fmu_state(state).0
                    }
                    _ => {
                        trace("fmi2SerializeFMUstate");
                        let (s, bytes) = inst.serialize_fmu_state(state);
                        if !succeeded(s) {
                            return s;
                        }
                        let mut other: fmi2FMUstate = std::ptr::null_mut();
                        trace("fmi2DeSerializeFMUstate");
                        let d = inst.deserialize_fmu_state(&bytes, &mut other);
                        if !other.is_null() && other != state {
                            made.push(other);
                        }
                        d
                    }
                }
            }
        };
        if !state.is_null() {
            made.push(state);
        }
        for mut s in made {
            trace("fmi2FreeFMUstate");
            // SAFETY: states this instance returned, each freed once.
            unsafe { inst.free_fmu_state(&mut s) };
        }
        status
    }
}

/// The start, stop (if after the start) and step of the runs, from the DefaultExperiment: the
/// step is its stepSize, else a hundredth of the run, else 1 ms (FMI 2.0 and FMI 3.0 alike).
pub fn experiment(md: &Md) -> (f64, Option<f64>, f64) {
    let start = md.experiment("startTime").filter(|t| t.is_finite()).unwrap_or(0.0);
    let stop = md.experiment("stopTime").filter(|t| t.is_finite() && *t > start);
    let step = md
        .experiment("stepSize")
        .filter(|h| h.is_finite() && *h > 0.0)
        .or_else(|| stop.map(|s| (s - start) / 100.0))
        .unwrap_or(1e-3);
    (start, stop, step)
}

/// The declared max (`sign` > 0) or min of `v`, if it declares one that is finite.
pub(crate) fn declared_bound(v: &Var, sign: f64) -> Option<f64> {
    if sign > 0.0 { v.max } else { v.min }.filter(|b| b.is_finite())
}

pub(crate) fn bound_name(sign: f64) -> &'static str {
    if sign > 0.0 {
        "max"
    } else {
        "min"
    }
}

/// `name = value, …` of the values the checker chose.
pub(crate) fn chosen_values(vars: &[(&Var, f64)]) -> String {
    vars.iter().map(|(v, b)| format!("{} = {b:e}", v.name)).collect::<Vec<_>>().join(", ")
}

/// Tells the parent that the FMU now runs on values the checker chose (to provoke fmi2Error):
/// a hang from here on is "hung on a value the checker chose", not "hung".
pub fn choose(what: &str) {
    trace(&format!("CHOSE {what}"));
}

/// The instance with the chosen values is gone.
pub fn unchoose() {
    trace("CHOSE-END");
}

impl<'a> Target<'a> {
    /// Output names in the order [`Target::read_outputs`] reads them.
    pub fn output_names(&self) -> Vec<String> {
        ["Real", "Integer", "Boolean", "String"]
            .iter()
            .flat_map(|k| {
                self.of_kind(k).filter(|v| v.causality == "output").map(|v| v.name.clone())
            })
            .collect()
    }

    /// Setup, initialization (outputs read in it), `n` steps, termination.
    pub fn full_run(&self, inst: &mut RawInstance<'_>, n: usize) -> Result<Run, String> {
        let mut time = self.advance(inst, State::InitializationMode)?;
        let init = self.read_outputs(inst)?;
        self.ok(inst, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode())?;
        let steps = self.steps(inst, &mut time, n)?;
        self.ok(inst, "fmi2Terminate", |i| i.terminate())?;
        Ok(Run { init, steps })
    }
}

impl<'a> Driver for Target<'a> {
    type Instance = RawInstance<'a>;
    type State = State;
    type Function = Function;

    const STEPPING: State = State::StepComplete;
    const ERROR: State = State::Error;
    const FREED_IN: &'static [State] =
        &[State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated];
    const TESTED: &'static [State] = &super::table::TESTED;
    const PREFIX: &'static str = "fmi2";

    fn state_name(state: State) -> &'static str {
        state.name()
    }

    fn function_name(f: Function) -> &'static str {
        f.name()
    }

    fn status_name(s: RawStatus) -> String {
        status_name(s)
    }

    fn guid(&self) -> &str {
        &self.guid
    }

    fn step_size(&self) -> f64 {
        self.step
    }

    fn only_once(&self) -> bool {
        self.only_once
    }

    fn can_get_set(&self) -> bool {
        self.can_get_set
    }

    fn can_serialize(&self) -> bool {
        self.can_serialize
    }

    fn instantiate(&self) -> Result<RawInstance<'a>, String> {
        Target::instantiate(self)
    }

    fn instance_in(&self, state: State) -> Result<Driven<'a>, String> {
        Target::instance_in(self, state)
    }

    fn apply_start_values(&self, inst: &RawInstance<'a>) -> Result<(), String> {
        Target::apply_start_values(self, inst)
    }

    fn full_run(&self, inst: &mut RawInstance<'a>, n: usize) -> Result<Run, String> {
        Target::full_run(self, inst, n)
    }

    fn steps(
        &self,
        inst: &mut RawInstance<'a>,
        time: &mut f64,
        n: usize,
    ) -> Result<Vec<Vec<String>>, String> {
        Target::steps(self, inst, time, n)
    }

    fn reset(&self, inst: &RawInstance<'a>) -> RawStatus {
        trace("fmi2Reset");
        inst.reset()
    }

    fn run_length(&self, cap: usize) -> usize {
        Target::run_length(self, cap)
    }

    fn output_names(&self) -> Vec<String> {
        Target::output_names(self)
    }

    fn illegal_in(&self, state: State) -> Vec<Function> {
        Function::illegal_in(state).filter(|f| *f != Function::FreeInstance).collect()
    }

    fn has_arguments(&self, f: Function, state: State) -> bool {
        Target::has_arguments(self, f, state)
    }

    fn invoke(
        &self,
        slot: &mut Option<RawInstance<'a>>,
        f: Function,
        state: State,
        time: f64,
    ) -> RawStatus {
        Target::invoke(self, slot, f, state, time)
    }

    crate::check::drive::forward_to_instance!(RawInstance<'a>);
}
