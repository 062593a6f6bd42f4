//! The FMI 2.0 Model Exchange state machine as the standard writes it (FMI 2.0.4 §3.2.3, the
//! table "calling sequence of Model Exchange C functions"), independent of any FMU's own code:
//! which function taking an instance is allowed in which state of a Model Exchange instance.
//!
//! The common functions keep their [`Function`] names (their rows differ from the
//! Co-Simulation table: fmi2Terminate, for one, is allowed in Event and Continuous-Time Mode);
//! the Co-Simulation-only ones (fmi2DoStep, the status getters, the input and output
//! derivatives) are allowed in no state of a Model Exchange instance. The ten functions of
//! Model Exchange only are [`MeFunction`].

use crate::state::Function;

/// The states of a Model Exchange instance (FMI 2.0 §3.2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeState {
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
    Fatal,
}

impl MeState {
    pub const ALL: [MeState; 7] = [
        MeState::Instantiated,
        MeState::InitializationMode,
        MeState::EventMode,
        MeState::ContinuousTimeMode,
        MeState::Terminated,
        MeState::Error,
        MeState::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MeState::Instantiated => "Instantiated",
            MeState::InitializationMode => "InitializationMode",
            MeState::EventMode => "EventMode",
            MeState::ContinuousTimeMode => "ContinuousTimeMode",
            MeState::Terminated => "Terminated",
            MeState::Error => "Error",
            MeState::Fatal => "Fatal",
        }
    }

    pub fn from_name(name: &str) -> Option<MeState> {
        MeState::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// The ten functions of FMI 2.0 Model Exchange only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeFunction {
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
}

/// (function, allowed in: Instantiated, InitializationMode, EventMode, ContinuousTimeMode,
/// Terminated, Error, Fatal). 'x': allowed, '.': not. Transcribed from the FMI 2.0.4 §3.2.3
/// table; its footnotes restrict only *which variables* may be set (e.g. fmi2SetReal in
/// Continuous-Time Mode only for continuous inputs), which is the setter's question, not the
/// state's.
const COMMON: [(Function, &str); 24] = [
    //                                     I Ini EM CTM T E F
    (Function::SetDebugLogging, /*         */ "xxxxxx."),
    (Function::FreeInstance, /*            */ "xxxxxx."),
    (Function::SetupExperiment, /*         */ "x......"),
    (Function::EnterInitializationMode, /* */ "x......"),
    (Function::ExitInitializationMode, /*  */ ".x....."),
    (Function::Terminate, /*               */ "..xx..."),
    (Function::Reset, /*                   */ "xxxxxx."),
    (Function::GetReal, /*                 */ ".xxxxx."),
    (Function::GetInteger, /*              */ ".xxxxx."),
    (Function::GetBoolean, /*              */ ".xxxxx."),
    (Function::GetString, /*               */ ".xxxxx."),
    (Function::SetReal, /*                 */ "xxxx..."),
    (Function::SetInteger, /*              */ "xxx...."),
    (Function::SetBoolean, /*              */ "xxx...."),
    (Function::SetString, /*               */ "xxx...."),
    (Function::GetFMUstate, /*             */ "xxxxxx."),
    (Function::SetFMUstate, /*             */ "xxxxxx."),
    (Function::FreeFMUstate, /*            */ "xxxxxx."),
    (Function::SerializedFMUstateSize, /*  */ "xxxxxx."),
    (Function::SerializeFMUstate, /*       */ "xxxxxx."),
    (Function::DeSerializeFMUstate, /*     */ "xxxxxx."),
    (Function::GetDirectionalDerivative, /**/ ".xxxxx."),
    // The Co-Simulation functions: no Model Exchange state allows them.
    (Function::DoStep, /*                  */ "......."),
    (Function::GetStatus, /*               */ "......."),
];

/// The rows of [`MeFunction`], in its order (a test checks it).
const ME_ONLY: [(MeFunction, &str); 10] = [
    //                                           I Ini EM CTM T E F
    (MeFunction::EnterEventMode, /*              */ "..xx..."),
    (MeFunction::NewDiscreteStates, /*           */ "..x...."),
    (MeFunction::EnterContinuousTimeMode, /*     */ "..x...."),
    (MeFunction::CompletedIntegratorStep, /*     */ "...x..."),
    (MeFunction::SetTime, /*                     */ "..xx..."),
    (MeFunction::SetContinuousStates, /*         */ "...x..."),
    (MeFunction::GetEventIndicators, /*          */ ".xxxxx."),
    (MeFunction::GetContinuousStates, /*         */ ".xxxxx."),
    (MeFunction::GetDerivatives, /*              */ "..xxxx."),
    (MeFunction::GetNominalsOfContinuousStates, /**/ "x.xxxx."),
];

fn cell(row: &str, state: MeState) -> bool {
    row.as_bytes()[state as usize] == b'x'
}

impl Function {
    /// Whether FMI 2.0 §3.2.3 allows this common (or Co-Simulation) function in `state` of a
    /// Model Exchange instance. The Co-Simulation functions are allowed in none.
    pub fn allowed_in_me(self, state: MeState) -> bool {
        COMMON.iter().find(|(f, _)| *f == self).is_some_and(|(_, row)| cell(row, state))
    }
}

impl MeFunction {
    pub const ALL: [MeFunction; 10] = {
        let mut all = [MeFunction::EnterEventMode; 10];
        let mut i = 0;
        while i < 10 {
            all[i] = ME_ONLY[i].0;
            i += 1;
        }
        all
    };

    pub fn name(self) -> &'static str {
        match self {
            MeFunction::EnterEventMode => "fmi2EnterEventMode",
            MeFunction::NewDiscreteStates => "fmi2NewDiscreteStates",
            MeFunction::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            MeFunction::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            MeFunction::SetTime => "fmi2SetTime",
            MeFunction::SetContinuousStates => "fmi2SetContinuousStates",
            MeFunction::GetEventIndicators => "fmi2GetEventIndicators",
            MeFunction::GetContinuousStates => "fmi2GetContinuousStates",
            MeFunction::GetDerivatives => "fmi2GetDerivatives",
            MeFunction::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// Whether FMI 2.0 §3.2.3 allows the call in `state`.
    pub fn allowed_in(self, state: MeState) -> bool {
        cell(ME_ONLY[self as usize].1, state)
    }
}

/// Any function a Model Exchange instance may be called with: a common one (its row of the
/// Model Exchange table) or one of Model Exchange only. What a checker walks through to try
/// every call in every state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeCall {
    Common(Function),
    Me(MeFunction),
}

impl MeCall {
    /// The 22 common functions with a Model Exchange row (not the Co-Simulation ones, which
    /// no state allows) and the 10 of Model Exchange only, in the table's order.
    pub fn all() -> impl Iterator<Item = MeCall> {
        let common =
            COMMON.iter().filter(|(_, row)| row.contains('x')).map(|(f, _)| MeCall::Common(*f));
        common.chain(MeFunction::ALL.into_iter().map(MeCall::Me))
    }

    pub fn name(self) -> &'static str {
        match self {
            MeCall::Common(f) => f.name(),
            MeCall::Me(f) => f.name(),
        }
    }

    /// Whether FMI 2.0 §3.2.3 allows the call in `state`.
    pub fn allowed_in(self, state: MeState) -> bool {
        match self {
            MeCall::Common(f) => f.allowed_in_me(state),
            MeCall::Me(f) => f.allowed_in(state),
        }
    }

    /// The calls FMI 2.0 §3.2.3 forbids in `state`.
    pub fn illegal_in(state: MeState) -> impl Iterator<Item = MeCall> {
        MeCall::all().filter(move |f| !f.allowed_in(state))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_list_every_function_once_in_order() {
        for (i, (f, row)) in ME_ONLY.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?}");
            assert_eq!(row.len(), MeState::ALL.len(), "{f:?}");
        }
        for (f, row) in COMMON {
            assert_eq!(row.len(), MeState::ALL.len(), "{f:?}");
            assert_eq!(COMMON.iter().filter(|(g, _)| *g == f).count(), 1, "{f:?}");
        }
        for s in MeState::ALL {
            assert_eq!(MeState::from_name(s.name()), Some(s));
        }
    }

    #[test]
    fn the_co_simulation_functions_are_never_allowed() {
        use Function as F;
        let cs_only = [
            F::SetRealInputDerivatives,
            F::GetRealOutputDerivatives,
            F::DoStep,
            F::CancelStep,
            F::GetStatus,
            F::GetRealStatus,
            F::GetIntegerStatus,
            F::GetBooleanStatus,
            F::GetStringStatus,
        ];
        for f in cs_only {
            assert!(MeState::ALL.iter().all(|s| !f.allowed_in_me(*s)), "{f:?}");
        }
        // Every common function has a row, and none is allowed after fmi2Fatal.
        for f in Function::ALL.into_iter().filter(|f| !cs_only.contains(f)) {
            assert!(COMMON.iter().any(|(g, _)| *g == f), "{f:?} has no row");
            assert!(!f.allowed_in_me(MeState::Fatal), "{f:?}");
        }
        assert!(MeFunction::ALL.iter().all(|f| !f.allowed_in(MeState::Fatal)));
    }

    #[test]
    fn every_call_of_a_model_exchange_instance_is_listed_once() {
        let all: Vec<MeCall> = MeCall::all().collect();
        assert_eq!(all.len(), 32);
        for call in &all {
            assert_eq!(all.iter().filter(|c| c.name() == call.name()).count(), 1, "{call:?}");
        }
        assert!(!all.contains(&MeCall::Common(Function::DoStep)));
        assert!(MeCall::illegal_in(MeState::Fatal).count() == 32);
        let in_event_mode: Vec<&str> =
            MeCall::illegal_in(MeState::EventMode).map(MeCall::name).collect();
        assert!(in_event_mode.contains(&"fmi2SetContinuousStates"), "{in_event_mode:?}");
        assert!(!in_event_mode.contains(&"fmi2NewDiscreteStates"), "{in_event_mode:?}");
    }

    #[test]
    fn the_mode_changes_of_the_standard() {
        use MeFunction as M;
        use MeState as S;
        assert!(M::EnterContinuousTimeMode.allowed_in(S::EventMode));
        assert!(!M::EnterContinuousTimeMode.allowed_in(S::ContinuousTimeMode));
        assert!(M::CompletedIntegratorStep.allowed_in(S::ContinuousTimeMode));
        assert!(!M::SetContinuousStates.allowed_in(S::EventMode));
        assert!(Function::Terminate.allowed_in_me(S::ContinuousTimeMode));
        assert!(!Function::Terminate.allowed_in_me(S::InitializationMode));
        // Discrete inputs only in Event Mode; continuous ones also between events.
        assert!(Function::SetReal.allowed_in_me(S::ContinuousTimeMode));
        assert!(!Function::SetInteger.allowed_in_me(S::ContinuousTimeMode));
    }
}
