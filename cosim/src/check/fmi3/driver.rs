//! Drives any FMI 3.0 Co-Simulation FMU for the check groups, as [`crate::check::driver`]
//! does FMI 2.0's: instances in a chosen state of the §4.2 state machine (Instantiated,
//! Initialization Mode, Step Mode, Terminated, Error), and every function of the state table
//! called with valid arguments derived from the modelDescription.

use std::cell::Cell;

use actccs_fmi2_spec::{Function3, State3};

use super::instance::{Instance3, Library3, ModeCall};
use crate::check::drive::{Driven, Driver, FmuState, Run};
use crate::check::driver::{choose, messages, succeeded, trace, unchoose};
use crate::check::xml::{Md, FMI3_KINDS};
use crate::import::raw::RawStatus;

/// The states the checker drives an FMI 3.0 FMU into (Configuration, Event and Intermediate
/// Update Mode need structural parameters, eventModeUsed or early return, which the checker
/// does not use; fmi3Fatal cannot be provoked safely).
pub const TESTED: [State3; 5] = [
    State3::Instantiated,
    State3::InitializationMode,
    State3::StepMode,
    State3::Terminated,
    State3::Error,
];

/// A variable as the driver needs it: its FMI 3.0 type and how many values it has (an
/// array's elements).
#[derive(Debug, Clone)]
pub struct Var3 {
    pub name: String,
    pub vr: u32,
    pub kind: String,
    pub causality: String,
    pub variability: String,
    /// Every element's start value, as written.
    pub start: Option<Vec<String>>,
    pub values: usize,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// One FMI 3.0 FMU to drive.
pub struct Target3<'a> {
    library: &'a Library3,
    token: String,
    resource_path: String,
    pub vars: Vec<Var3>,
    start: f64,
    stop: Option<f64>,
    step: f64,
    can_get_set: bool,
    can_serialize: bool,
    only_once: bool,
    provides_directional: bool,
    provides_adjoint: bool,
    /// maxOutputDerivativeOrder >= 1.
    output_derivatives: bool,
    /// NAME=VALUE start values set after every instantiation (an array's elements separated
    /// by spaces).
    pub start_values: Vec<String>,
    counter: Cell<u32>,
}

/// The name of a raw fmi3Status.
pub fn status_name(s: RawStatus) -> String {
    match s {
        0 => "fmi3OK".into(),
        1 => "fmi3Warning".into(),
        2 => "fmi3Discard".into(),
        3 => "fmi3Error".into(),
        4 => "fmi3Fatal".into(),
        other => format!("{other} (not an fmi3Status)"),
    }
}

impl<'a> Target3<'a> {
    pub fn new(library: &'a Library3, md: &Md, resource_path: String) -> Target3<'a> {
        fn declared<'m>(
            md: &'m Md,
            v: &'m crate::check::xml::Variable,
            a: &str,
        ) -> Option<&'m str> {
            v.type_attr(a).or_else(|| {
                let t = v.type_attr("declaredType")?;
                md.types.iter().find(|s| s.element.get("name") == Some(t))?.element.get(a)
            })
        }
        let starts = |v: &crate::check::xml::Variable| -> Option<Vec<String>> {
            match v.type_attr("start") {
                Some(s) => Some(s.split_whitespace().map(str::to_string).collect()),
                None if !v.start_elements.is_empty() => Some(
                    v.start_elements
                        .iter()
                        .map(|e| e.get("value").unwrap_or("").to_string())
                        .collect(),
                ),
                None => None,
            }
        };
        // An array's size: its fixed Dimensions, or the start of the structural parameter.
        let size_of = |vr: u32| {
            md.variables
                .iter()
                .find(|w| w.value_reference() == Some(vr))
                .and_then(|w| w.start())
                .and_then(|s| s.trim().parse::<usize>().ok())
        };
        let vars = md
            .variables
            .iter()
            .filter(|v| FMI3_KINDS.contains(&v.kind()) && v.kind() != "Clock")
            .filter_map(|v| {
                let values = v.dimensions.iter().try_fold(1usize, |n, d| {
                    let k = match (d.get("start"), d.get("valueReference")) {
                        (Some(s), _) => s.trim().parse::<usize>().ok(),
                        (None, Some(r)) => r.trim().parse::<u32>().ok().and_then(size_of),
                        _ => None,
                    }?;
                    n.checked_mul(k)
                })?;
                let num = |a: &str| declared(md, v, a).and_then(|s| s.trim().parse::<f64>().ok());
                Some(Var3 {
                    name: v.name().to_string(),
                    vr: v.value_reference()?,
                    kind: v.kind().to_string(),
                    causality: v.causality().to_string(),
                    variability: v.variability().to_string(),
                    start: starts(v),
                    values,
                    min: num("min"),
                    max: num("max"),
                })
            })
            .collect();
        let (start, stop, step) = crate::check::driver::experiment(md);
        Target3 {
            library,
            token: md.guid().unwrap_or("").to_string(),
            resource_path,
            vars,
            start,
            stop,
            step,
            can_get_set: md.flag("canGetAndSetFMUState"),
            can_serialize: md.flag("canSerializeFMUState"),
            only_once: md.flag("canBeInstantiatedOnlyOncePerProcess"),
            provides_directional: md.flag("providesDirectionalDerivatives"),
            provides_adjoint: md.flag("providesAdjointDerivatives"),
            output_derivatives: md
                .co_simulation
                .as_ref()
                .and_then(|c| c.get("maxOutputDerivativeOrder"))
                .and_then(|o| o.trim().parse::<u32>().ok())
                .is_some_and(|o| o >= 1),
            start_values: Vec::new(),
            counter: Cell::new(0),
        }
    }

    /// Calls `f` and fails with its messages unless it succeeded.
    fn ok(
        &self,
        inst: &Instance3<'_>,
        what: &str,
        f: impl FnOnce(&Instance3<'_>) -> RawStatus,
    ) -> Result<(), String> {
        trace(what);
        let mark = inst.log().mark();
        let s = f(inst);
        if succeeded(s) {
            return Ok(());
        }
        let logged = messages(&inst.log().take_since(mark));
        Err(format!("{what} returned {}: {logged}", status_name(s)))
    }

    fn set_one(&self, inst: &Instance3<'_>, v: &Var3, values: &[String]) -> Result<(), String> {
        let what = format!("fmi3Set{} {}", v.kind, v.name);
        trace(&what);
        let mark = inst.log().mark();
        match inst.set(&v.kind, &[v.vr], values) {
            None => Err(format!("{what}: {values:?} is not a valid {}", v.kind)),
            Some(s) if succeeded(s) => Ok(()),
            Some(s) => Err(format!(
                "{what} returned {}: {}",
                status_name(s),
                messages(&inst.log().take_since(mark))
            )),
        }
    }

    fn of_kind<'s>(&'s self, kind: &'s str) -> impl Iterator<Item = &'s Var3> + 's {
        self.vars.iter().filter(move |v| v.kind == kind)
    }

    /// Variables that may be set in `state` (FMI 3.0 §2.3 / §4.2): before and in
    /// initialization inputs and parameters with a start, later inputs and tunable parameters.
    fn settable(&self, state: State3) -> Vec<&Var3> {
        self.vars
            .iter()
            .filter(|v| v.start.as_ref().is_some_and(|s| s.len() == v.values))
            .filter(|v| match state {
                State3::Instantiated | State3::InitializationMode => {
                    v.causality == "input" || v.causality == "parameter"
                }
                _ => {
                    v.causality == "input"
                        || (v.causality == "parameter" && v.variability == "tunable")
                }
            })
            .collect()
    }

    /// Moves a new instance along the normal path to `state` (not Error).
    fn advance(&self, inst: &Instance3<'_>, state: State3) -> Result<f64, String> {
        let mut time = self.start;
        if state == State3::Instantiated {
            return Ok(time);
        }
        self.ok(inst, "fmi3EnterInitializationMode", |i| {
            i.enter_initialization_mode(self.start, self.stop)
        })?;
        if state == State3::InitializationMode {
            return Ok(time);
        }
        self.ok(inst, "fmi3ExitInitializationMode", |i| i.exit_initialization_mode())?;
        if state == State3::StepMode {
            return Ok(time);
        }
        self.ok(inst, "fmi3DoStep", |i| i.do_step(time, self.step).0)?;
        time += self.step;
        if state == State3::Terminated {
            self.ok(inst, "fmi3Terminate", |i| i.terminate())?;
            return Ok(time);
        }
        Err(format!("the driver cannot reach state {}", state.name()))
    }

    /// The Error state, by legal means only: a malformed String parameter at
    /// fmi3ExitInitializationMode; the float inputs at their declared max (then min), then a
    /// step; the float parameters at their declared bounds, then
    /// fmi3ExitInitializationMode. `Err` (a skip with the reason) when none works.
    fn provoke_error(&self) -> Result<Driven<Instance3<'a>>, String> {
        let mut tried = Vec::new();
        // A malformed String parameter, refused at fmi3ExitInitializationMode.
        for v in self.vars.iter().filter(|v| v.kind == "String" && v.causality == "parameter") {
            let inst = Driver::instantiate(self)?;
            choose(&format!("{} = a malformed string", v.name));
            let malformed = vec!["\u{1}{[ malformed: ;;".to_string(); v.values];
            if self.set_one(&inst, v, &malformed).is_ok() {
                self.advance(&inst, State3::InitializationMode)?;
                trace("fmi3ExitInitializationMode");
                if inst.exit_initialization_mode() == 3 {
                    let how = format!("malformed {} at fmi3ExitInitializationMode", v.name);
                    return Ok(Driven { instance: inst, time: self.start, how });
                }
            }
            trace("fmi3FreeInstance");
            drop(inst);
            unchoose();
            tried.push(format!("malformed {}", v.name));
        }
        for (causality, sign) in
            [("input", 1.0), ("input", -1.0), ("parameter", 1.0), ("parameter", -1.0)]
        {
            let bound = if sign > 0.0 { "max" } else { "min" };
            let chosen: Vec<(&Var3, f64)> = self
                .vars
                .iter()
                .filter(|v| matches!(v.kind.as_str(), "Float64" | "Float32"))
                .filter(|v| v.causality == causality && (causality == "input" || v.start.is_some()))
                .filter_map(|v| {
                    Some((v, if sign > 0.0 { v.max } else { v.min }.filter(|b| b.is_finite())?))
                })
                .collect();
            if chosen.is_empty() {
                tried.push(format!("no float {causality} declares a {bound}"));
                continue;
            }
            let inst = Driver::instantiate(self)?;
            let said: Vec<String> =
                chosen.iter().map(|(v, b)| format!("{} = {b:e}", v.name)).collect();
            let said = said.join(", ");
            let stepping = causality == "input";
            let mut time = self
                .advance(&inst, if stepping { State3::StepMode } else { State3::Instantiated })?;
            choose(&said);
            let set = chosen
                .iter()
                .all(|(v, b)| self.set_one(&inst, v, &vec![b.to_string(); v.values]).is_ok());
            let refused = set
                && if stepping {
                    trace("fmi3DoStep");
                    inst.do_step(time, self.step).0 == 3
                } else {
                    time = self.start;
                    self.ok(&inst, "fmi3EnterInitializationMode", |i| {
                        i.enter_initialization_mode(self.start, self.stop)
                    })
                    .is_ok()
                        && {
                            trace("fmi3ExitInitializationMode");
                            inst.exit_initialization_mode() == 3
                        }
                };
            if refused {
                let then = if stepping { "fmi3DoStep" } else { "fmi3ExitInitializationMode" };
                let how = format!(
                    "the float {causality}s at their declared {bound}: {said}, then {then}"
                );
                return Ok(Driven { instance: inst, time, how });
            }
            trace("fmi3FreeInstance");
            drop(inst);
            unchoose();
            tried.push(format!("{causality}s at their {bound} ({said})"));
        }
        Err(format!(
            "no legal way to provoke fmi3Error found (values inside the declared ranges only; \
             tried: {})",
            tried.join(", ")
        ))
    }

    /// The outputs, one fmi3Get call per type (floats as bits).
    fn read_outputs(&self, inst: &Instance3<'_>) -> Result<Vec<String>, String> {
        let mut out = Vec::new();
        for kind in FMI3_KINDS {
            let vars: Vec<&Var3> = self.of_kind(kind).filter(|v| v.causality == "output").collect();
            if vars.is_empty() {
                continue;
            }
            let vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
            let n = vars.iter().map(|v| v.values).sum();
            let what = format!("fmi3Get{kind}");
            trace(&what);
            let mark = inst.log().mark();
            let (s, values) = inst.get(kind, &vrs, n);
            if !succeeded(s) {
                let logged = messages(&inst.log().take_since(mark));
                return Err(format!("{what} returned {}: {logged}", status_name(s)));
            }
            out.extend(values);
        }
        Ok(out)
    }
}

impl Target3<'_> {
    /// Whether FMI 3.0 allows `f` in `state` for this FMU as the checker instantiates it: the
    /// state table (`Function3::allowed_in`) and the two rules about more than the state
    /// (actccs-fmi2-spec's fmi3_state.rs), quoted in sections.rs ("illegal").
    fn allowed(&self, f: Function3, state: State3) -> bool {
        let structural = |tunable: bool| {
            self.vars.iter().any(|v| {
                v.causality == "structuralParameter" && (!tunable || v.variability == "tunable")
            })
        };
        f.allowed_in(state)
            && match f {
                // The checker instantiates with eventModeUsed = fmi3False.
                Function3::EnterEventMode => false,
                // Configuration Mode from Instantiated is for changing structural parameters;
                // Reconfiguration Mode (from Step or Event Mode) needs tunable ones.
                Function3::EnterConfigurationMode => structural(state != State3::Instantiated),
                _ => true,
            }
    }
}

impl<'a> Driver for Target3<'a> {
    type Instance = Instance3<'a>;
    type State = State3;
    type Function = Function3;

    const STEPPING: State3 = State3::StepMode;
    const ERROR: State3 = State3::Error;
    const FREED_IN: &'static [State3] =
        &[State3::Instantiated, State3::InitializationMode, State3::StepMode, State3::Terminated];
    const TESTED: &'static [State3] = &TESTED;
    const PREFIX: &'static str = "fmi3";
    const NOT_CALLED: &'static str = "no variable to pass (nvr = 0) or a capability the FMU \
         does not declare (providesDirectionalDerivatives, providesAdjointDerivatives, \
         maxOutputDerivativeOrder)";

    fn state_name(state: State3) -> &'static str {
        state.name()
    }

    fn function_name(f: Function3) -> &'static str {
        match f {
            Function3::SetDebugLogging => "fmi3SetDebugLogging",
            Function3::FreeInstance => "fmi3FreeInstance",
            Function3::EnterInitializationMode => "fmi3EnterInitializationMode",
            Function3::ExitInitializationMode => "fmi3ExitInitializationMode",
            Function3::EnterEventMode => "fmi3EnterEventMode",
            Function3::Terminate => "fmi3Terminate",
            Function3::Reset => "fmi3Reset",
            Function3::Get => "fmi3Get{VariableType}",
            Function3::Set => "fmi3Set{VariableType}",
            Function3::GetFMUState => "fmi3GetFMUState",
            Function3::SetFMUState => "fmi3SetFMUState",
            Function3::FreeFMUState => "fmi3FreeFMUState",
            Function3::SerializedFMUStateSize => "fmi3SerializedFMUStateSize",
            Function3::SerializeFMUState => "fmi3SerializeFMUState",
            Function3::DeserializeFMUState => "fmi3DeserializeFMUState",
            Function3::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Function3::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            Function3::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            Function3::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Function3::EnterStepMode => "fmi3EnterStepMode",
            Function3::GetOutputDerivatives => "fmi3GetOutputDerivatives",
            Function3::DoStep => "fmi3DoStep",
        }
    }

    fn status_name(s: RawStatus) -> String {
        status_name(s)
    }

    fn guid(&self) -> &str {
        &self.token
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

    fn instantiate(&self) -> Result<Instance3<'a>, String> {
        let n = self.counter.get() + 1;
        self.counter.set(n);
        trace("fmi3InstantiateCoSimulation");
        let inst = self
            .library
            .instantiate(&format!("check{n}"), &self.token, &self.resource_path)
            .map_err(|log| {
                format!("fmi3InstantiateCoSimulation returned NULL: {}", messages(&log))
            })?;
        Driver::apply_start_values(self, &inst)?;
        Ok(inst)
    }

    fn instance_in(&self, state: State3) -> Result<Driven<Instance3<'a>>, String> {
        if state == State3::Error {
            return self.provoke_error();
        }
        let instance = Driver::instantiate(self)?;
        let time = self.advance(&instance, state)?;
        Ok(Driven { instance, time, how: String::new() })
    }

    fn apply_start_values(&self, inst: &Instance3<'a>) -> Result<(), String> {
        for sv in &self.start_values {
            let (name, value) = sv
                .split_once('=')
                .ok_or_else(|| format!("start value \"{sv}\": expected NAME=VALUE"))?;
            let v = self
                .vars
                .iter()
                .find(|v| v.name == name.trim())
                .ok_or_else(|| format!("start value {sv}: no variable named {name}"))?;
            let values: Vec<String> = if v.kind == "String" {
                vec![value.trim().to_string()]
            } else {
                value.split_whitespace().map(str::to_string).collect()
            };
            self.set_one(inst, v, &values)?;
        }
        Ok(())
    }

    fn full_run(&self, inst: &mut Instance3<'a>, n: usize) -> Result<Run, String> {
        let mut time = self.advance(inst, State3::InitializationMode)?;
        let init = self.read_outputs(inst)?;
        self.ok(inst, "fmi3ExitInitializationMode", |i| i.exit_initialization_mode())?;
        let steps = Driver::steps(self, inst, &mut time, n)?;
        self.ok(inst, "fmi3Terminate", |i| i.terminate())?;
        Ok(Run { init, steps })
    }

    /// Ends early, legally, when fmi3DoStep sets terminateSimulation (FMI 3.0 §4.2.1).
    fn steps(
        &self,
        inst: &mut Instance3<'a>,
        time: &mut f64,
        n: usize,
    ) -> Result<Vec<Vec<String>>, String> {
        let stepper = crate::check::drive::Stepper {
            function: "fmi3DoStep",
            status_name,
            log: &|i: &Instance3<'a>| i.log(),
            step: &|i: &mut Instance3<'a>, t| {
                trace("fmi3DoStep");
                let (s, terminate) = i.do_step(t, self.step);
                (s, terminate && s <= 2)
            },
            read_outputs: &|i: &mut Instance3<'a>| self.read_outputs(i),
        };
        crate::check::drive::steps(&stepper, inst, time, self.step, n)
    }

    fn reset(&self, inst: &Instance3<'a>) -> RawStatus {
        trace("fmi3Reset");
        inst.reset()
    }

    fn run_length(&self, cap: usize) -> usize {
        match self.stop {
            Some(stop) => (((stop - self.start) / self.step).floor() as usize).clamp(1, cap),
            None => cap,
        }
    }

    fn output_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for kind in FMI3_KINDS {
            for v in self.of_kind(kind).filter(|v| v.causality == "output") {
                if v.values == 1 {
                    names.push(v.name.clone());
                } else {
                    names.extend((0..v.values).map(|i| format!("{}[{i}]", v.name)));
                }
            }
        }
        names
    }

    fn illegal_in(&self, state: State3) -> Vec<Function3> {
        Function3::ALL
            .into_iter()
            .filter(|f| *f != Function3::FreeInstance && !self.allowed(*f, state))
            .collect()
    }

    fn has_arguments(&self, f: Function3, state: State3) -> bool {
        let any = |kind: &str, causality: &str| {
            self.of_kind(kind).any(|v| v.causality == causality && v.values == 1)
        };
        match f {
            Function3::Get => !self.vars.is_empty(),
            Function3::Set => !self.settable(state).is_empty(),
            // A function the FMU does not provide tests its capability, not the state machine.
            Function3::GetDirectionalDerivative => {
                self.provides_directional && any("Float64", "output") && any("Float64", "input")
            }
            Function3::GetAdjointDerivative => {
                self.provides_adjoint && any("Float64", "output") && any("Float64", "input")
            }
            Function3::GetOutputDerivatives => self.output_derivatives && any("Float64", "output"),
            _ => true,
        }
    }

    fn invoke(
        &self,
        slot: &mut Option<Instance3<'a>>,
        f: Function3,
        state: State3,
        time: f64,
    ) -> RawStatus {
        if f == Function3::FreeInstance {
            trace("fmi3FreeInstance");
            drop(slot.take());
            return 0;
        }
        let Some(inst) = slot.as_ref() else { return 3 };
        let first = |causality: &str| {
            self.of_kind("Float64")
                .find(|v| v.causality == causality && v.values == 1)
                .map(|v| v.vr)
        };
        trace(Self::function_name(f));
        match f {
            Function3::FreeInstance => unreachable!("handled above"),
            Function3::SetDebugLogging => inst.set_debug_logging(false),
            Function3::EnterInitializationMode => {
                inst.enter_initialization_mode(self.start, self.stop)
            }
            Function3::ExitInitializationMode => inst.exit_initialization_mode(),
            Function3::Terminate => inst.terminate(),
            Function3::Reset => inst.reset(),
            Function3::DoStep => inst.do_step(time, self.step).0,
            Function3::EnterEventMode => inst.mode_call(ModeCall::EnterEventMode),
            Function3::EnterStepMode => inst.mode_call(ModeCall::EnterStepMode),
            Function3::EnterConfigurationMode => inst.mode_call(ModeCall::EnterConfigurationMode),
            Function3::ExitConfigurationMode => inst.mode_call(ModeCall::ExitConfigurationMode),
            Function3::Get => {
                let kind = self.vars[0].kind.as_str();
                let vars: Vec<&Var3> = self.of_kind(kind).collect();
                let vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
                inst.get(kind, &vrs, vars.iter().map(|v| v.values).sum()).0
            }
            Function3::Set => {
                let vars = self.settable(state);
                let kind = vars[0].kind.as_str();
                let of_kind: Vec<&&Var3> = vars.iter().filter(|v| v.kind == kind).collect();
                let vrs: Vec<u32> = of_kind.iter().map(|v| v.vr).collect();
                let values: Vec<String> =
                    of_kind.iter().flat_map(|v| v.start.clone().unwrap_or_default()).collect();
                inst.set(kind, &vrs, &values).unwrap_or(3)
            }
            Function3::GetDirectionalDerivative | Function3::GetAdjointDerivative => {
                let (Some(unknown), Some(known)) = (first("output"), first("input")) else {
                    return 3;
                };
                inst.derivative(unknown, known, f == Function3::GetAdjointDerivative)
            }
            Function3::GetOutputDerivatives => {
                first("output").map_or(3, |vr| inst.output_derivative(vr))
            }
            Function3::GetFMUState
            | Function3::SetFMUState
            | Function3::FreeFMUState
            | Function3::SerializedFMUStateSize
            | Function3::SerializeFMUState
            | Function3::DeserializeFMUState => state_function(inst, f),
        }
    }

    crate::check::drive::forward_to_instance!(Instance3<'a>);
}

/// An FMU-state function called on a state the instance just made (freed afterwards): its
/// status, or fmi3GetFMUState's when that fails.
fn state_function(inst: &Instance3<'_>, f: Function3) -> RawStatus {
    let mut state: FmuState = std::ptr::null_mut();
    // SAFETY: only NULL or the state this instance just returned is passed, freed once.
    unsafe {
        let got = inst.get_fmu_state(&mut state);
        let status = match f {
            _ if !succeeded(got) || f == Function3::GetFMUState => got,
            Function3::SetFMUState => inst.set_fmu_state(state),
            Function3::FreeFMUState => {
                let s = inst.free_fmu_state(&mut state);
                state = std::ptr::null_mut();
                s
            }
            Function3::DeserializeFMUState => {
                let (s, bytes) = inst.serialize_fmu_state(state);
                let mut other: FmuState = std::ptr::null_mut();
                let d =
                    if succeeded(s) { inst.deserialize_fmu_state(&bytes, &mut other) } else { s };
                if !other.is_null() {
                    inst.free_fmu_state(&mut other);
                }
                d
            }
            _ => inst.serialize_fmu_state(state).0,
        };
        if !state.is_null() {
            inst.free_fmu_state(&mut state);
        }
        status
    }
}
