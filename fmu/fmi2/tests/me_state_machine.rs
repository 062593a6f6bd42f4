//! The FMI 2.0 Model Exchange side of the export layer through its C ABI (FMI 2.0.4 §3.2):
//! every function in every Model Exchange state returns what the standard's table
//! (`actccs-fmi2-spec`'s `me_state`) says, the Co-Simulation functions are refused on a Model
//! Exchange instance and the reverse, and a small hybrid model (an oscillator whose position
//! is an event indicator, with periodic time events) runs through event iterations with the
//! right derivatives, discrete updates and FMU states.

#[path = "common/logger.rs"]
mod logger;

use std::ffi::CString;
use std::ptr::{null, null_mut};

use actccs_fmi2::ffi::*;
use actccs_fmi2_spec::{Function, MeFunction, MeState};
use logger::{callbacks, Recorder};

#[path = "common/me_oscillator.rs"]
mod me_oscillator;

use me_oscillator::fmi2::*;
use me_oscillator::{MeOscillator, Var};

fn vr(v: impl actccs_fmi2::VarId) -> fmi2ValueReference {
    v.index() as fmi2ValueReference
}

/// One instance with its recorder; freed on drop.
struct Fmu {
    c: fmi2Component,
    /// The state [`Fmu::in_state`] put the instance in.
    state: MeState,
    rec: Box<Recorder>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `c` is this Fmu's instance (or freed already, which the layer refuses).
        unsafe { fmi2FreeInstance(self.c) };
    }
}

impl Fmu {
    fn new(fmu_type: fmi2Type) -> Fmu {
        let rec = Box::<Recorder>::default();
        let cb = callbacks(&rec);
        let guid = CString::new(actccs_fmi2::guid_of::<MeOscillator>()).unwrap();
        // SAFETY: NUL-terminated strings and a live callback structure.
        let c = unsafe {
            fmi2Instantiate(
                c"me".as_ptr(),
                fmu_type,
                guid.as_ptr(),
                null(),
                &*cb,
                fmi2False,
                fmi2False,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed: {:#?}", rec.snapshot());
        Fmu { c, state: MeState::Instantiated, rec, _callbacks: cb }
    }

    fn ok(&self, status: fmi2Status, what: &str) {
        assert_eq!(status, fmi2OK, "{what}: {:#?}", self.rec.snapshot());
    }

    fn set_bool(&self, var: impl actccs_fmi2::VarId, value: bool) {
        let v = [if value { fmi2True } else { fmi2False }];
        // SAFETY: live instance, arrays of one.
        self.ok(unsafe { fmi2SetBoolean(self.c, &vr(var), 1, v.as_ptr()) }, "fmi2SetBoolean");
    }

    fn states(&self) -> [f64; 2] {
        let mut x = [0.0; 2];
        // SAFETY: live instance, an array of nx = 2.
        self.ok(unsafe { fmi2GetContinuousStates(self.c, x.as_mut_ptr(), 2) }, "states");
        x
    }

    fn derivatives(&self) -> [f64; 2] {
        let mut dx = [0.0; 2];
        // SAFETY: live instance, an array of nx = 2.
        self.ok(unsafe { fmi2GetDerivatives(self.c, dx.as_mut_ptr(), 2) }, "derivatives");
        dx
    }

    fn indicator(&self) -> f64 {
        let mut z = [0.0];
        // SAFETY: live instance, an array of ni = 1.
        self.ok(unsafe { fmi2GetEventIndicators(self.c, z.as_mut_ptr(), 1) }, "indicators");
        z[0]
    }

    fn integer(&self, var: impl actccs_fmi2::VarId) -> i32 {
        let mut v = [0];
        // SAFETY: live instance, arrays of one.
        self.ok(unsafe { fmi2GetInteger(self.c, &vr(var), 1, v.as_mut_ptr()) }, "fmi2GetInteger");
        v[0]
    }

    /// Event iteration to a fixed point; the next time event.
    fn event_iteration(&self) -> Option<f64> {
        loop {
            let mut info = fmi2EventInfo::default();
            // SAFETY: live instance, a live fmi2EventInfo.
            self.ok(unsafe { fmi2NewDiscreteStates(self.c, &mut info) }, "fmi2NewDiscreteStates");
            if info.newDiscreteStatesNeeded == fmi2False {
                return (info.nextEventTimeDefined != fmi2False).then_some(info.nextEventTime);
            }
        }
    }

    /// Instantiated -> Event Mode.
    fn initialize(&self) {
        // SAFETY: live instance.
        unsafe {
            self.ok(fmi2SetupExperiment(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "setup");
            self.ok(fmi2EnterInitializationMode(self.c), "enter init");
            self.ok(fmi2ExitInitializationMode(self.c), "exit init");
        }
    }

    /// An instance in `state` (Error and Fatal through a failing or panicking event update).
    fn in_state(state: MeState) -> Fmu {
        let mut fmu = Fmu::new(fmi2ModelExchange);
        fmu.state = state;
        let mut info = fmi2EventInfo::default();
        // SAFETY: live instance and a live fmi2EventInfo.
        unsafe {
            match state {
                MeState::Instantiated => {}
                MeState::InitializationMode => {
                    fmu.ok(fmi2EnterInitializationMode(fmu.c), "enter init");
                }
                MeState::EventMode => fmu.initialize(),
                MeState::ContinuousTimeMode | MeState::Terminated => {
                    fmu.initialize();
                    fmu.event_iteration();
                    fmu.ok(fmi2EnterContinuousTimeMode(fmu.c), "enter CT");
                    if state == MeState::Terminated {
                        fmu.ok(fmi2Terminate(fmu.c), "terminate");
                    }
                }
                MeState::Error => {
                    fmu.set_bool(Var::FailEvent, true);
                    fmu.initialize();
                    assert_eq!(fmi2NewDiscreteStates(fmu.c, &mut info), fmi2Error);
                }
                MeState::Fatal => {
                    fmu.set_bool(Var::PanicEvent, true);
                    fmu.initialize();
                    assert_eq!(fmi2NewDiscreteStates(fmu.c, &mut info), fmi2Fatal);
                }
            }
        }
        fmu.rec.take();
        fmu
    }
}

#[derive(Debug, Clone, Copy)]
enum Call {
    Common(Function),
    Me(MeFunction),
}

/// Calls `call` with arguments that are right whenever the call is allowed (an FMU state of
/// the instance where one is needed, arrays of the declared lengths, no values).
fn invoke(fmu: &Fmu, call: Call) -> fmi2Status {
    let c = fmu.c;
    let (mut r, mut i, mut b, mut s) = ([0.0; 2], [0; 1], [0; 1], [null::<i8>(); 1]);
    let mut state: fmi2FMUstate = null_mut();
    let mut size = 0usize;
    let mut status = fmi2OK;
    let mut flags = (fmi2False, fmi2False);
    let mut info = fmi2EventInfo::default();
    // An FMU state and its bytes, for the calls that take one (where GetFMUstate is allowed:
    // the FMU-state rows are all the same).
    let state_allowed = Function::GetFMUstate.allowed_in_me(fmu.state);
    let mut bytes = Vec::new();
    // SAFETY: a live instance; every pointer is NULL or a local of the length passed.
    unsafe {
        if state_allowed {
            fmu.ok(fmi2GetFMUstate(c, &mut state), "fmi2GetFMUstate (setup)");
            fmu.ok(fmi2SerializedFMUstateSize(c, state, &mut size), "size (setup)");
            bytes = vec![0; size];
            fmu.ok(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size), "serialize (setup)");
            fmu.rec.take();
        }
        match call {
            Call::Common(f) => match f {
                Function::SetDebugLogging => fmi2SetDebugLogging(c, fmi2False, 0, null()),
                Function::FreeInstance => unreachable!("not called: the Fmu frees on drop"),
                Function::SetupExperiment => {
                    fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
                }
                Function::EnterInitializationMode => fmi2EnterInitializationMode(c),
                Function::ExitInitializationMode => fmi2ExitInitializationMode(c),
                Function::Terminate => fmi2Terminate(c),
                Function::Reset => fmi2Reset(c),
                Function::GetReal => fmi2GetReal(c, null(), 0, r.as_mut_ptr()),
                Function::GetInteger => fmi2GetInteger(c, null(), 0, i.as_mut_ptr()),
                Function::GetBoolean => fmi2GetBoolean(c, null(), 0, b.as_mut_ptr()),
                Function::GetString => fmi2GetString(c, null(), 0, s.as_mut_ptr()),
                Function::SetReal => fmi2SetReal(c, null(), 0, r.as_ptr()),
                Function::SetInteger => fmi2SetInteger(c, null(), 0, i.as_ptr()),
                Function::SetBoolean => fmi2SetBoolean(c, null(), 0, b.as_ptr()),
                Function::SetString => fmi2SetString(c, null(), 0, s.as_ptr()),
                Function::GetFMUstate => {
                    let mut fresh: fmi2FMUstate = null_mut();
                    fmi2GetFMUstate(c, &mut fresh)
                }
                Function::SetFMUstate => fmi2SetFMUstate(c, state),
                Function::FreeFMUstate => fmi2FreeFMUstate(c, &mut state),
                Function::SerializedFMUstateSize => fmi2SerializedFMUstateSize(c, state, &mut size),
                Function::SerializeFMUstate => {
                    fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), bytes.len())
                }
                Function::DeSerializeFMUstate => {
                    let mut restored: fmi2FMUstate = null_mut();
                    fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut restored)
                }
                Function::GetDirectionalDerivative => {
                    fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), r.as_mut_ptr())
                }
                Function::SetRealInputDerivatives => {
                    fmi2SetRealInputDerivatives(c, null(), 0, i.as_ptr(), r.as_ptr())
                }
                Function::GetRealOutputDerivatives => {
                    fmi2GetRealOutputDerivatives(c, null(), 0, i.as_ptr(), r.as_mut_ptr())
                }
                Function::DoStep => fmi2DoStep(c, 0.0, 0.1, fmi2True),
                Function::CancelStep => fmi2CancelStep(c),
                Function::GetStatus => fmi2GetStatus(c, fmi2DoStepStatus, &mut status),
                Function::GetRealStatus => {
                    fmi2GetRealStatus(c, fmi2LastSuccessfulTime, r.as_mut_ptr())
                }
                Function::GetIntegerStatus => {
                    fmi2GetIntegerStatus(c, fmi2DoStepStatus, i.as_mut_ptr())
                }
                Function::GetBooleanStatus => {
                    fmi2GetBooleanStatus(c, fmi2Terminated, b.as_mut_ptr())
                }
                Function::GetStringStatus => {
                    fmi2GetStringStatus(c, fmi2PendingStatus, s.as_mut_ptr())
                }
            },
            Call::Me(f) => match f {
                MeFunction::EnterEventMode => fmi2EnterEventMode(c),
                MeFunction::NewDiscreteStates => fmi2NewDiscreteStates(c, &mut info),
                MeFunction::EnterContinuousTimeMode => fmi2EnterContinuousTimeMode(c),
                MeFunction::CompletedIntegratorStep => {
                    fmi2CompletedIntegratorStep(c, fmi2True, &mut flags.0, &mut flags.1)
                }
                MeFunction::SetTime => fmi2SetTime(c, 0.0),
                MeFunction::SetContinuousStates => fmi2SetContinuousStates(c, r.as_ptr(), 2),
                MeFunction::GetEventIndicators => fmi2GetEventIndicators(c, r.as_mut_ptr(), 1),
                MeFunction::GetContinuousStates => fmi2GetContinuousStates(c, r.as_mut_ptr(), 2),
                MeFunction::GetDerivatives => fmi2GetDerivatives(c, r.as_mut_ptr(), 2),
                MeFunction::GetNominalsOfContinuousStates => {
                    fmi2GetNominalsOfContinuousStates(c, r.as_mut_ptr(), 2)
                }
            },
        }
    }
}

#[test]
fn every_call_in_every_state_returns_what_the_table_says() {
    let calls: Vec<Call> = Function::ALL
        .into_iter()
        .filter(|f| *f != Function::FreeInstance)
        .map(Call::Common)
        .chain(MeFunction::ALL.into_iter().map(Call::Me))
        .collect();
    let mut checked = 0;
    for state in MeState::ALL {
        for call in &calls {
            let fmu = Fmu::in_state(state);
            let (allowed, name) = match *call {
                Call::Common(f) => (f.allowed_in_me(state), f.name()),
                Call::Me(f) => (f.allowed_in(state), f.name()),
            };
            let got = invoke(&fmu, *call);
            let logs = fmu.rec.take();
            if allowed {
                // The one allowed call that is an error whatever the state: the FMU does not
                // provide directional derivatives (providesDirectionalDerivative = false).
                if matches!(call, Call::Common(Function::GetDirectionalDerivative)) {
                    assert_eq!(got, fmi2Error, "{name} in {state:?}");
                    assert!(logs.iter().any(|r| r.message.contains("not provided")), "{logs:#?}");
                } else {
                    assert_eq!(got, fmi2OK, "{name} in {state:?}: {logs:#?}");
                }
            } else {
                assert_eq!(got, fmi2Error, "{name} in {state:?} must be refused: {logs:#?}");
                let illegal = format!("{name}: illegal call in state {}", state.name());
                let other = format!("{name}: a Co-Simulation function");
                assert!(
                    logs.iter().any(|r| r.message.contains(&illegal) || r.message.contains(&other)),
                    "{name} in {state:?}: {logs:#?}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, MeState::ALL.len() * (Function::ALL.len() - 1 + MeFunction::ALL.len()));
}

#[test]
fn the_interfaces_keep_to_their_own_functions() {
    // A Model Exchange function on a Co-Simulation instance of the same FMU.
    let cs = Fmu::new(fmi2CoSimulation);
    let mut x = [0.0; 2];
    // SAFETY: live instance, an array of nx = 2.
    assert_eq!(unsafe { fmi2GetContinuousStates(cs.c, x.as_mut_ptr(), 2) }, fmi2Error);
    let logs = cs.rec.take();
    assert!(
        logs.iter()
            .any(|r| r.message.contains("fmi2GetContinuousStates: a Model Exchange function")),
        "{logs:#?}"
    );
    // A Model Exchange FMU state cannot be set into the Co-Simulation instance.
    let me = Fmu::new(fmi2ModelExchange);
    me.initialize();
    let mut state: fmi2FMUstate = null_mut();
    let mut size = 0;
    // SAFETY: live instances; locals of the lengths passed.
    unsafe {
        me.ok(fmi2GetFMUstate(me.c, &mut state), "get");
        me.ok(fmi2SerializedFMUstateSize(me.c, state, &mut size), "size");
        let mut bytes = vec![0; size];
        me.ok(fmi2SerializeFMUstate(me.c, state, bytes.as_mut_ptr(), size), "serialize");
        let mut foreign: fmi2FMUstate = null_mut();
        cs.ok(fmi2DeSerializeFMUstate(cs.c, bytes.as_ptr(), size, &mut foreign), "deserialize");
        assert_eq!(fmi2SetFMUstate(cs.c, foreign), fmi2Error);
    }
    let logs = cs.rec.take();
    assert!(logs.iter().any(|r| r.message.contains("EventMode")), "{logs:#?}");
}

#[test]
fn lengths_and_values_are_checked() {
    let fmu = Fmu::in_state(MeState::ContinuousTimeMode);
    let (mut x, bad) = ([0.0; 3], [f64::NAN, 0.0]);
    // SAFETY: live instance; arrays at least as long as the lengths passed.
    unsafe {
        assert_eq!(fmi2GetDerivatives(fmu.c, x.as_mut_ptr(), 3), fmi2Error);
        assert_eq!(fmi2GetEventIndicators(fmu.c, x.as_mut_ptr(), 2), fmi2Error);
        assert_eq!(fmi2SetContinuousStates(fmu.c, bad.as_ptr(), 2), fmi2Error);
        assert_eq!(fmi2SetTime(fmu.c, f64::INFINITY), fmi2Error);
        assert_eq!(fmi2GetContinuousStates(fmu.c, null_mut(), 2), fmi2Error);
    }
    let logs: Vec<String> = fmu.rec.take().into_iter().map(|r| r.message).collect();
    for needle in [
        "nx = 3, but MeOscillator declares 2",
        "ni = 2, but MeOscillator declares 1",
        "x[0] (y) = NaN: must be finite",
        "time = inf",
        "must not be NULL",
    ] {
        assert!(logs.iter().any(|m| m.contains(needle)), "{needle}: {logs:#?}");
    }
    // Nothing changed: the states are the initial ones.
    assert_eq!(fmu.states(), [1.0, 0.0]);
}

#[test]
fn a_hybrid_run_with_state_and_time_events() {
    let fmu = Fmu::new(fmi2ModelExchange);
    fmu.initialize();
    let mut next = fmu.event_iteration();
    assert_eq!(next, Some(0.5));
    // SAFETY: live instance; arrays of the lengths passed.
    unsafe { fmu.ok(fmi2EnterContinuousTimeMode(fmu.c), "enter CT") };
    // nominals as declared; derivatives as the model's equations at a state set by the solver.
    let mut n = [0.0; 2];
    // SAFETY: as above.
    unsafe { fmu.ok(fmi2GetNominalsOfContinuousStates(fmu.c, n.as_mut_ptr(), 2), "nominals") };
    assert_eq!(n, [1.0, 2.0]);
    // Explicit Euler to t = 2 with dt = 1e-4: y = cos(2t) crosses 0 at π/4 (and 3π/4 > 2);
    // time events at 0.5, 1.0, 1.5, 2.0.
    let (dt, mut t, mut x) = (1e-4, 0.0_f64, fmu.states());
    let mut z = fmu.indicator();
    let mut state_events = Vec::new();
    while t < 2.0 {
        let dx = fmu.derivatives();
        assert_eq!(dx, [x[1], -4.0 * x[0]], "the oscillator's equations at t = {t}");
        let t_next = next.map_or(t + dt, |te| (t + dt).min(te));
        x = [x[0] + (t_next - t) * dx[0], x[1] + (t_next - t) * dx[1]];
        t = t_next;
        // SAFETY: as above.
        unsafe {
            fmu.ok(fmi2SetTime(fmu.c, t), "set time");
            fmu.ok(fmi2SetContinuousStates(fmu.c, x.as_ptr(), 2), "set states");
            let mut flags = (fmi2True, fmi2True);
            fmu.ok(fmi2CompletedIntegratorStep(fmu.c, fmi2True, &mut flags.0, &mut flags.1), "cis");
            assert_eq!(flags, (fmi2False, fmi2False), "no step events, no termination");
        }
        let z_new = fmu.indicator();
        let time_event = next.is_some_and(|te| t >= te);
        if time_event || (z > 0.0) != (z_new > 0.0) {
            if (z > 0.0) != (z_new > 0.0) {
                state_events.push(t);
            }
            // SAFETY: as above.
            unsafe { fmu.ok(fmi2EnterEventMode(fmu.c), "enter event mode") };
            next = fmu.event_iteration();
            // SAFETY: as above.
            unsafe { fmu.ok(fmi2EnterContinuousTimeMode(fmu.c), "enter CT") };
        }
        z = z_new;
    }
    assert_eq!(state_events.len(), 1, "{state_events:?}");
    assert!((state_events[0] - std::f64::consts::FRAC_PI_4).abs() < 2e-3, "{state_events:?}");
    assert_eq!(fmu.integer(Var::Crossings), 1);
    assert_eq!(fmu.integer(Var::Ticks), 4, "time events at 0.5, 1, 1.5 and 2");
    assert_eq!(next, Some(2.5));
    // An FMU state restores the continuous states too.
    let mut s: fmi2FMUstate = null_mut();
    let before = fmu.states();
    // SAFETY: as above.
    unsafe {
        fmu.ok(fmi2GetFMUstate(fmu.c, &mut s), "get state");
        fmu.ok(fmi2SetContinuousStates(fmu.c, [9.0, 9.0].as_ptr(), 2), "set states");
        assert_eq!(fmu.derivatives(), [9.0, -36.0]);
        fmu.ok(fmi2SetFMUstate(fmu.c, s), "set state");
    }
    assert_eq!(fmu.states(), before);
    assert_eq!(fmu.derivatives(), [before[1], -4.0 * before[0]]);
}

#[test]
fn between_events_only_continuous_inputs_may_be_set() {
    // FMI 2.0 §3.2.3: in Continuous-Time Mode fmi2SetReal only for continuous inputs; a tunable
    // parameter changes at an event, in Event Mode.
    let (k, u) = ([vr(Var::K)], [vr(Var::U)]);
    let fmu = Fmu::in_state(MeState::ContinuousTimeMode);
    // SAFETY: live instance; arrays of one.
    unsafe {
        fmu.ok(fmi2SetReal(fmu.c, u.as_ptr(), 1, [1.0].as_ptr()), "u in CT mode");
        assert_eq!(fmi2SetReal(fmu.c, k.as_ptr(), 1, [9.0].as_ptr()), fmi2Error);
    }
    let logs: Vec<String> = fmu.rec.take().into_iter().map(|r| r.message).collect();
    let needle = "fmi2SetReal: k (parameter, tunable) cannot be set in state ContinuousTimeMode";
    assert!(logs.iter().any(|m| m.contains(needle)), "{logs:#?}");
    // Refused means unchanged: the derivative is still u - 4·y.
    let x = fmu.states();
    assert_eq!(fmu.derivatives(), [x[1], 1.0 - 4.0 * x[0]]);
    // In Event Mode it is taken, and the derivatives follow it.
    // SAFETY: as above.
    unsafe {
        fmu.ok(fmi2EnterEventMode(fmu.c), "enter event mode");
        fmu.ok(fmi2SetReal(fmu.c, k.as_ptr(), 1, [9.0].as_ptr()), "k in Event Mode");
    }
    assert_eq!(fmu.derivatives(), [x[1], 1.0 - 9.0 * x[0]]);
}
