//! The FMI 3.0 Model Exchange side of the export layer through its C ABI (FMI 3.0 §3.2), on the
//! test model FMI 2.0's Model Exchange test uses (common/me_oscillator.rs), the same way as
//! me_state_machine.rs: every function in every state an instance can reach returns what the
//! standard's table says (`actccs-fmi2-spec`'s `fmi3_me_state`: the Co-Simulation table's rows
//! with Step Mode as Continuous-Time Mode where FMI 3.0's rules are the same, its own rows where
//! not), the Co-Simulation functions are refused on a Model Exchange instance and the Model
//! Exchange ones on a Co-Simulation instance, the event indicators are also FMI 3.0 variables,
//! and the oscillator runs through state and time events as it does under FMI 2.0.

#[path = "common/me_oscillator.rs"]
mod me_oscillator;

use std::ffi::{c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use actccs_fmi2::ffi3::*;
use actccs_fmi2::Model;
use actccs_fmi2_spec::{Function3, MeFunction3, MeState3};
use me_oscillator::fmi3::*;
use me_oscillator::{MeOscillator, Var};

/// What the FMU logged: (status, message).
#[derive(Default)]
struct Log(Mutex<Vec<(i32, String)>>);

impl Log {
    fn take(&self) -> Vec<(i32, String)> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }
}

unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: the environment is the test's Box<Log>; the layer passes a NUL-terminated string
    // that outlives the call.
    let (log, message) =
        unsafe { (&*(env as *const Log), CStr::from_ptr(message).to_string_lossy().into_owned()) };
    log.0.lock().unwrap().push((status.0, message));
}

fn vr(v: impl actccs_fmi2::VarId) -> fmi3ValueReference {
    v.index() as fmi3ValueReference
}

/// The value reference of event indicator 0: after the table's rows and time.
fn indicator_vr() -> fmi3ValueReference {
    (MeOscillator::VARIABLES.len() + 1) as fmi3ValueReference
}

/// One FMI 3.0 instance of the oscillator with its log; freed on drop.
struct Fmu3 {
    c: fmi3Instance,
    state: MeState3,
    log: Box<Log>,
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: our live instance, freed once.
        unsafe { fmi3FreeInstance(self.c) }
    }
}

impl Fmu3 {
    fn new(model_exchange: bool) -> Fmu3 {
        let log = Box::<Log>::default();
        let env = &*log as *const Log as *mut c_void;
        let token = CString::new(actccs_fmi2::guid_of::<MeOscillator>()).unwrap();
        // SAFETY: NUL-terminated strings, our Log as the environment.
        let c = unsafe {
            if model_exchange {
                fmi3InstantiateModelExchange(
                    c"me3".as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    false,
                    env,
                    Some(record),
                )
            } else {
                fmi3InstantiateCoSimulation(
                    c"cs3".as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    false,
                    false,
                    false,
                    null(),
                    0,
                    env,
                    Some(record),
                    None,
                )
            }
        };
        assert!(!c.is_null(), "instantiation failed: {:?}", log.take());
        Fmu3 { c, state: MeState3::Instantiated, log }
    }

    fn ok(&self, s: fmi3Status, what: &str) {
        assert_eq!(s, fmi3OK, "{what}: {:?}", self.log.take());
    }

    fn set_bool(&self, var: impl actccs_fmi2::VarId, value: bool) {
        // SAFETY: live instance, arrays of one.
        self.ok(unsafe { fmi3SetBoolean(self.c, &vr(var), 1, &value, 1) }, "fmi3SetBoolean");
    }

    fn states(&self) -> [f64; 2] {
        let mut x = [0.0; 2];
        // SAFETY: live instance, an array of 2.
        self.ok(unsafe { fmi3GetContinuousStates(self.c, x.as_mut_ptr(), 2) }, "states");
        x
    }

    fn derivatives(&self) -> [f64; 2] {
        let mut dx = [0.0; 2];
        // SAFETY: live instance, an array of 2.
        let s = unsafe { fmi3GetContinuousStateDerivatives(self.c, dx.as_mut_ptr(), 2) };
        self.ok(s, "derivatives");
        dx
    }

    fn indicator(&self) -> f64 {
        let mut z = [0.0];
        // SAFETY: live instance, an array of 1.
        self.ok(unsafe { fmi3GetEventIndicators(self.c, z.as_mut_ptr(), 1) }, "indicators");
        z[0]
    }

    fn integer(&self, var: impl actccs_fmi2::VarId) -> i32 {
        let mut v = 0;
        // SAFETY: live instance, arrays of one.
        self.ok(unsafe { fmi3GetInt32(self.c, &vr(var), 1, &mut v, 1) }, "fmi3GetInt32");
        v
    }

    /// Instantiated -> Event Mode.
    fn initialize(&self) {
        // SAFETY: live instance.
        unsafe {
            self.ok(fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0), "enter");
            self.ok(fmi3ExitInitializationMode(self.c), "exit init");
        }
    }

    /// fmi3UpdateDiscreteStates's status and (discreteStatesNeedUpdate, terminateSimulation,
    /// nominalsChanged, valuesChanged, next event time).
    fn update(&self) -> (fmi3Status, [bool; 4], Option<f64>) {
        let (mut f, mut defined, mut next) = ([true; 4], false, f64::NAN);
        let [a, b, c, d] = &mut f;
        // SAFETY: live instance, locals as the outputs.
        let s = unsafe { fmi3UpdateDiscreteStates(self.c, a, b, c, d, &mut defined, &mut next) };
        (s, f, defined.then_some(next))
    }

    /// Event iteration to a fixed point; the next time event.
    fn event_iteration(&self) -> Option<f64> {
        loop {
            let (s, flags, next) = self.update();
            self.ok(s, "fmi3UpdateDiscreteStates");
            assert!(!flags[1] && !flags[2] && !flags[3], "{flags:?}");
            if !flags[0] {
                return next;
            }
        }
    }

    /// An instance in `state` (Error and Fatal through a failing or panicking event update).
    fn in_state(state: MeState3) -> Fmu3 {
        let mut fmu = Fmu3::new(true);
        fmu.state = state;
        // SAFETY: live instance.
        unsafe {
            match state {
                MeState3::Instantiated => {}
                MeState3::InitializationMode => fmu.ok(
                    fmi3EnterInitializationMode(fmu.c, false, 0.0, 0.0, false, 0.0),
                    "enter init",
                ),
                MeState3::EventMode => fmu.initialize(),
                MeState3::ContinuousTimeMode | MeState3::Terminated => {
                    fmu.initialize();
                    fmu.event_iteration();
                    fmu.ok(fmi3EnterContinuousTimeMode(fmu.c), "enter CT");
                    if state == MeState3::Terminated {
                        fmu.ok(fmi3Terminate(fmu.c), "terminate");
                    }
                }
                MeState3::Error | MeState3::Fatal => {
                    let error = state == MeState3::Error;
                    fmu.set_bool(if error { Var::FailEvent } else { Var::PanicEvent }, true);
                    fmu.initialize();
                    let want = if error { fmi3Error } else { fmi3Fatal };
                    assert_eq!(fmu.update().0, want, "{:?}", fmu.log.take());
                }
                other => unreachable!("{other:?}: no structural parameters, never reached"),
            }
        }
        fmu.log.take();
        fmu
    }
}

/// The states an instance of ours can reach (Configuration and Reconfiguration Mode need
/// structural parameters, which the FMU has none of).
const STATES: [MeState3; 7] = [
    MeState3::Instantiated,
    MeState3::InitializationMode,
    MeState3::EventMode,
    MeState3::ContinuousTimeMode,
    MeState3::Terminated,
    MeState3::Error,
    MeState3::Fatal,
];

#[derive(Debug, Clone, Copy)]
enum Call {
    Common(Function3),
    Me(MeFunction3),
}

impl Call {
    fn name(self) -> &'static str {
        match self {
            Call::Me(f) => f.name(),
            Call::Common(f) => match f {
                Function3::SetDebugLogging => "fmi3SetDebugLogging",
                Function3::FreeInstance => "fmi3FreeInstance",
                Function3::EnterInitializationMode => "fmi3EnterInitializationMode",
                Function3::ExitInitializationMode => "fmi3ExitInitializationMode",
                Function3::EnterEventMode => "fmi3EnterEventMode",
                Function3::Terminate => "fmi3Terminate",
                Function3::Reset => "fmi3Reset",
                Function3::Get => "fmi3GetFloat64",
                Function3::Set => "fmi3SetFloat64",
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
            },
        }
    }

    fn allowed_in(self, state: MeState3) -> bool {
        match self {
            Call::Common(f) => f.allowed_in_me(state),
            Call::Me(f) => f.allowed_in(state),
        }
    }

    /// Allowed by the state, but a capability the FMU declares absent (directional and adjoint
    /// derivatives, structural parameters).
    fn unsupported(self) -> bool {
        matches!(
            self,
            Call::Common(
                Function3::GetDirectionalDerivative
                    | Function3::GetAdjointDerivative
                    | Function3::EnterConfigurationMode
                    | Function3::ExitConfigurationMode
            )
        )
    }
}

/// Calls `call` with arguments that are right whenever the call is allowed (an FMU state of
/// the instance where one is needed, arrays of the declared lengths, the continuous input u).
fn invoke(fmu: &Fmu3, call: Call) -> fmi3Status {
    let c = fmu.c;
    let (mut r, mut n, u) = ([0.0; 2], 0usize, vr(Var::U));
    let (mut b, mut d) = ([false; 6], f64::NAN);
    let mut state: fmi3FMUState = null_mut();
    let mut size = 0usize;
    let state_allowed = Function3::GetFMUState.allowed_in_me(fmu.state);
    let mut bytes = Vec::new();
    // SAFETY: a live instance; every pointer is NULL or a local of the length passed.
    unsafe {
        if state_allowed {
            fmu.ok(fmi3GetFMUState(c, &mut state), "fmi3GetFMUState (setup)");
            fmu.ok(fmi3SerializedFMUStateSize(c, state, &mut size), "size (setup)");
            bytes = vec![0; size];
            fmu.ok(fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size), "serialize");
            fmu.log.take();
        }
        match call {
            Call::Common(f) => match f {
                Function3::SetDebugLogging => fmi3SetDebugLogging(c, false, 0, null()),
                Function3::FreeInstance => unreachable!("not called: the Fmu3 frees on drop"),
                Function3::EnterInitializationMode => {
                    fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
                }
                Function3::ExitInitializationMode => fmi3ExitInitializationMode(c),
                Function3::EnterEventMode => fmi3EnterEventMode(c),
                Function3::Terminate => fmi3Terminate(c),
                Function3::Reset => fmi3Reset(c),
                Function3::Get => fmi3GetFloat64(c, &u, 1, r.as_mut_ptr(), 1),
                Function3::Set => fmi3SetFloat64(c, &u, 1, r.as_ptr(), 1),
                Function3::GetFMUState => {
                    let mut fresh: fmi3FMUState = null_mut();
                    fmi3GetFMUState(c, &mut fresh)
                }
                Function3::SetFMUState => fmi3SetFMUState(c, state),
                Function3::FreeFMUState => fmi3FreeFMUState(c, &mut state),
                Function3::SerializedFMUStateSize => fmi3SerializedFMUStateSize(c, state, &mut n),
                Function3::SerializeFMUState => {
                    fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), bytes.len())
                }
                Function3::DeserializeFMUState => {
                    let mut restored: fmi3FMUState = null_mut();
                    fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut restored)
                }
                Function3::GetDirectionalDerivative => {
                    fmi3GetDirectionalDerivative(c, &u, 1, &u, 1, r.as_ptr(), 1, r.as_mut_ptr(), 1)
                }
                Function3::GetAdjointDerivative => {
                    fmi3GetAdjointDerivative(c, &u, 1, &u, 1, r.as_ptr(), 1, r.as_mut_ptr(), 1)
                }
                Function3::EnterConfigurationMode => fmi3EnterConfigurationMode(c),
                Function3::ExitConfigurationMode => fmi3ExitConfigurationMode(c),
                Function3::EnterStepMode => fmi3EnterStepMode(c),
                Function3::GetOutputDerivatives => {
                    fmi3GetOutputDerivatives(c, &u, 1, [1].as_ptr(), r.as_mut_ptr(), 1)
                }
                Function3::DoStep => {
                    let [e, t, x, ..] = &mut b;
                    fmi3DoStep(c, 0.0, 0.1, true, e, t, x, &mut d)
                }
            },
            Call::Me(f) => match f {
                MeFunction3::EnterContinuousTimeMode => fmi3EnterContinuousTimeMode(c),
                MeFunction3::CompletedIntegratorStep => {
                    let [e, t, ..] = &mut b;
                    fmi3CompletedIntegratorStep(c, true, e, t)
                }
                MeFunction3::SetTime => fmi3SetTime(c, 0.0),
                MeFunction3::SetContinuousStates => fmi3SetContinuousStates(c, r.as_ptr(), 2),
                MeFunction3::GetContinuousStateDerivatives => {
                    fmi3GetContinuousStateDerivatives(c, r.as_mut_ptr(), 2)
                }
                MeFunction3::GetEventIndicators => fmi3GetEventIndicators(c, r.as_mut_ptr(), 1),
                MeFunction3::GetContinuousStates => fmi3GetContinuousStates(c, r.as_mut_ptr(), 2),
                MeFunction3::GetNominalsOfContinuousStates => {
                    fmi3GetNominalsOfContinuousStates(c, r.as_mut_ptr(), 2)
                }
                MeFunction3::GetNumberOfEventIndicators => {
                    fmi3GetNumberOfEventIndicators(c, &mut n)
                }
                MeFunction3::GetNumberOfContinuousStates => {
                    fmi3GetNumberOfContinuousStates(c, &mut n)
                }
                MeFunction3::UpdateDiscreteStates => {
                    let [a, e, x, y, z, ..] = &mut b;
                    fmi3UpdateDiscreteStates(c, a, e, x, y, z, &mut d)
                }
            },
        }
    }
}

#[test]
fn every_call_in_every_state_returns_what_the_table_says() {
    let calls: Vec<Call> = Function3::ALL
        .into_iter()
        .filter(|f| *f != Function3::FreeInstance)
        .map(Call::Common)
        .chain(MeFunction3::ALL.into_iter().map(Call::Me))
        .collect();
    assert_eq!(calls.len(), 21 + 11);
    let mut wrong = Vec::new();
    for state in STATES {
        for call in &calls {
            let fmu = Fmu3::in_state(state);
            let name = call.name();
            let got = invoke(&fmu, *call);
            let logs = fmu.log.take();
            let has = |needle: &str| logs.iter().any(|(_, m)| m.contains(needle));
            let fine = if !call.allowed_in(state) {
                got == fmi3Error
                    && (has(&format!("{name}: illegal call in state {}", state.name()))
                        || has(&format!("{name}: a Co-Simulation function")))
            } else if call.unsupported() {
                got == fmi3Error && has(&format!("{name}: not supported"))
            } else {
                got == fmi3OK && logs.iter().all(|(s, _)| *s == 0)
            };
            if !fine {
                wrong.push(format!("{name} in {}: got {got:?}, {logs:?}", state.name()));
            }
        }
    }
    assert!(wrong.is_empty(), "{} calls wrong:\n{}", wrong.len(), wrong.join("\n"));
}

#[test]
fn a_co_simulation_instance_refuses_the_model_exchange_functions() {
    let cs = Fmu3::new(false);
    let mut x = [0.0; 2];
    let mut z = [0.0];
    // SAFETY: live instance; locals of the lengths passed.
    unsafe {
        assert_eq!(fmi3GetContinuousStates(cs.c, x.as_mut_ptr(), 2), fmi3Error);
        assert_eq!(fmi3EnterEventMode(cs.c), fmi3Error);
        cs.ok(fmi3EnterInitializationMode(cs.c, false, 0.0, 0.0, false, 0.0), "enter init");
        // Its event indicators are not computed, so their variables do not resolve.
        assert_eq!(fmi3GetFloat64(cs.c, &indicator_vr(), 1, z.as_mut_ptr(), 1), fmi3Error);
    }
    let logs: Vec<String> = cs.log.take().into_iter().map(|(_, m)| m).collect();
    for needle in [
        "fmi3GetContinuousStates: not supported: a Model Exchange function, and this instance is \
         a Co-Simulation one",
        "fmi3EnterEventMode: illegal call in state Instantiated",
        "eventIndicator_1, an event indicator, which only a Model Exchange instance computes",
    ] {
        assert!(logs.iter().any(|m| m.contains(needle)), "{needle}: {logs:#?}");
    }
}

#[test]
fn lengths_values_and_the_indicator_variables_are_checked() {
    let fmu = Fmu3::in_state(MeState3::ContinuousTimeMode);
    let (mut x, bad) = ([0.0; 3], [f64::NAN, 0.0]);
    let (k, ind) = (vr(Var::K), indicator_vr());
    // SAFETY: live instance; arrays at least as long as the lengths passed.
    unsafe {
        assert_eq!(fmi3GetContinuousStateDerivatives(fmu.c, x.as_mut_ptr(), 3), fmi3Error);
        assert_eq!(fmi3GetEventIndicators(fmu.c, x.as_mut_ptr(), 2), fmi3Error);
        assert_eq!(fmi3SetContinuousStates(fmu.c, bad.as_ptr(), 2), fmi3Error);
        assert_eq!(fmi3SetTime(fmu.c, f64::NAN), fmi3Error);
        assert_eq!(fmi3GetNumberOfContinuousStates(fmu.c, null_mut()), fmi3Error);
        // A tunable parameter only at an event (FMI 3.0 §3.2.1), an indicator never.
        assert_eq!(fmi3SetFloat64(fmu.c, &k, 1, [9.0].as_ptr(), 1), fmi3Error);
        assert_eq!(fmi3SetFloat64(fmu.c, &ind, 1, [9.0].as_ptr(), 1), fmi3Error);
        assert_eq!(fmi3GetInt32(fmu.c, &ind, 1, [0].as_mut_ptr(), 1), fmi3Error);
    }
    let logs: Vec<String> = fmu.log.take().into_iter().map(|(_, m)| m).collect();
    for needle in [
        "nContinuousStates = 3, but MeOscillator declares 2",
        "nEventIndicators = 2, but MeOscillator declares 1",
        "x[0] (y) = NaN: must be finite",
        "time = NaN",
        "nContinuousStates must not be NULL",
        "k (parameter, tunable) cannot be set in state ContinuousTimeMode",
        "eventIndicator_1, an event indicator: computed by the FMU, not set",
        "is eventIndicator_1 (Float64), not Int32",
    ] {
        assert!(logs.iter().any(|m| m.contains(needle)), "{needle}: {logs:#?}");
    }
    // Nothing changed: the states are the initial ones; the counts are the declared ones.
    assert_eq!(fmu.states(), [1.0, 0.0]);
    let (mut nx, mut nz) = (0, 0);
    // SAFETY: as above.
    unsafe {
        fmu.ok(fmi3GetNumberOfContinuousStates(fmu.c, &mut nx), "nx");
        fmu.ok(fmi3GetNumberOfEventIndicators(fmu.c, &mut nz), "nz");
    }
    assert_eq!((nx, nz), (2, 1));
}

#[test]
fn a_hybrid_run_with_state_and_time_events() {
    let fmu = Fmu3::new(true);
    fmu.initialize();
    let mut next = fmu.event_iteration();
    assert_eq!(next, Some(0.5));
    // SAFETY: live instance; arrays of the lengths passed.
    unsafe { fmu.ok(fmi3EnterContinuousTimeMode(fmu.c), "enter CT") };
    let mut n = [0.0; 2];
    // SAFETY: as above.
    unsafe { fmu.ok(fmi3GetNominalsOfContinuousStates(fmu.c, n.as_mut_ptr(), 2), "nominals") };
    assert_eq!(n, [1.0, 2.0]);
    // Explicit Euler to t = 2 with dt = 1e-4, as me_state_machine.rs does under FMI 2.0: y =
    // cos(2t) crosses 0 at π/4; time events at 0.5, 1.0, 1.5, 2.0.
    let (dt, mut t, mut x) = (1e-4, 0.0_f64, fmu.states());
    let mut z = fmu.indicator();
    let mut state_events = Vec::new();
    while t < 2.0 {
        let dx = fmu.derivatives();
        assert_eq!(dx, [x[1], -4.0 * x[0]], "the oscillator's equations at t = {t}");
        let t_next = next.map_or(t + dt, |te| (t + dt).min(te));
        x = [x[0] + (t_next - t) * dx[0], x[1] + (t_next - t) * dx[1]];
        t = t_next;
        let (mut enter, mut terminate) = (true, true);
        // SAFETY: as above.
        unsafe {
            fmu.ok(fmi3SetTime(fmu.c, t), "set time");
            fmu.ok(fmi3SetContinuousStates(fmu.c, x.as_ptr(), 2), "set states");
            let s = fmi3CompletedIntegratorStep(fmu.c, true, &mut enter, &mut terminate);
            fmu.ok(s, "completed integrator step");
        }
        assert_eq!((enter, terminate), (false, false), "no step events, no termination");
        let z_new = fmu.indicator();
        // The indicator is also a Float64 variable, with the same value.
        let mut z_var = f64::NAN;
        // SAFETY: as above.
        unsafe { fmu.ok(fmi3GetFloat64(fmu.c, &indicator_vr(), 1, &mut z_var, 1), "z var") };
        assert_eq!(z_var, z_new);
        let time_event = next.is_some_and(|te| t >= te);
        if time_event || (z > 0.0) != (z_new > 0.0) {
            if (z > 0.0) != (z_new > 0.0) {
                state_events.push(t);
            }
            // SAFETY: as above.
            unsafe { fmu.ok(fmi3EnterEventMode(fmu.c), "enter event mode") };
            next = fmu.event_iteration();
            // SAFETY: as above.
            unsafe { fmu.ok(fmi3EnterContinuousTimeMode(fmu.c), "enter CT") };
        }
        z = z_new;
    }
    assert_eq!(state_events.len(), 1, "{state_events:?}");
    assert!((state_events[0] - std::f64::consts::FRAC_PI_4).abs() < 2e-3, "{state_events:?}");
    assert_eq!(fmu.integer(Var::Crossings), 1);
    assert_eq!(fmu.integer(Var::Ticks), 4, "time events at 0.5, 1, 1.5 and 2");
    assert_eq!(next, Some(2.5));
    // An FMU state restores the continuous states too.
    let mut s: fmi3FMUState = null_mut();
    let before = fmu.states();
    // SAFETY: as above.
    unsafe {
        fmu.ok(fmi3GetFMUState(fmu.c, &mut s), "get state");
        fmu.ok(fmi3SetContinuousStates(fmu.c, [9.0, 9.0].as_ptr(), 2), "set states");
        assert_eq!(fmu.derivatives(), [9.0, -36.0]);
        fmu.ok(fmi3SetFMUState(fmu.c, s), "set state");
        fmu.ok(fmi3FreeFMUState(fmu.c, &mut s), "free state");
    }
    assert_eq!(fmu.states(), before);
}
