//! The FMI 2.0 Model Exchange state machine (FMI 2.0.4 §3.2.3, the table "calling sequence of
//! Model Exchange C functions"), as [`crate::state`] writes the Co-Simulation one: which
//! function is allowed in which state, for a checker that must know which calls an FMU may
//! refuse.
//!
//! Where the Reference-FMUs of the FMI project (their `MASK_fmi2*` state masks) allow a call in
//! a state the standard's table leaves empty (fmi2EnterEventMode in Event Mode,
//! fmi2GetNominalsOfContinuousStates in Instantiated), the call counts as allowed: the checker
//! only reports a call succeeding that every reading forbids.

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

/// The 32 FMI 2.0 Model Exchange functions that take an instance: the 22 common ones and the
/// 10 of Model Exchange (fmi2GetTypesPlatform, fmi2GetVersion and fmi2Instantiate take none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeFunction {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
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
/// Terminated, Error, Fatal). 'x': allowed, '.': not. The footnotes of the table restrict which
/// variables may be set (fmi2SetReal in Continuous-Time Mode: continuous inputs only), not the
/// state.
const TABLE: [(MeFunction, &str); 32] = [
    //                                        I Ini E CT T Err F
    (MeFunction::SetDebugLogging, /*           */ "xxxxxx."),
    (MeFunction::FreeInstance, /*              */ "xxxxxx."),
    (MeFunction::SetupExperiment, /*           */ "x......"),
    (MeFunction::EnterInitializationMode, /*   */ "x......"),
    (MeFunction::ExitInitializationMode, /*    */ ".x....."),
    (MeFunction::Terminate, /*                 */ "..xx..."),
    (MeFunction::Reset, /*                     */ "xxxxxx."),
    (MeFunction::GetReal, /*                   */ ".xxxxx."),
    (MeFunction::GetInteger, /*                */ ".xxxxx."),
    (MeFunction::GetBoolean, /*                */ ".xxxxx."),
    (MeFunction::GetString, /*                 */ ".xxxxx."),
    (MeFunction::SetReal, /*                   */ "xxxx..."),
    (MeFunction::SetInteger, /*                */ "xxx...."),
    (MeFunction::SetBoolean, /*                */ "xxx...."),
    (MeFunction::SetString, /*                 */ "xxx...."),
    (MeFunction::GetFMUstate, /*               */ "xxxxxx."),
    (MeFunction::SetFMUstate, /*               */ "xxxxxx."),
    (MeFunction::FreeFMUstate, /*              */ "xxxxxx."),
    (MeFunction::SerializedFMUstateSize, /*    */ "xxxxxx."),
    (MeFunction::SerializeFMUstate, /*         */ "xxxxxx."),
    (MeFunction::DeSerializeFMUstate, /*       */ "xxxxxx."),
    (MeFunction::GetDirectionalDerivative, /*  */ ".xxxxx."),
    (MeFunction::EnterEventMode, /*            */ "..xx..."),
    (MeFunction::NewDiscreteStates, /*         */ "..x...."),
    (MeFunction::EnterContinuousTimeMode, /*   */ "..x...."),
    (MeFunction::CompletedIntegratorStep, /*   */ "...x..."),
    (MeFunction::SetTime, /*                   */ "..xx..."),
    (MeFunction::SetContinuousStates, /*       */ "...x..."),
    (MeFunction::GetEventIndicators, /*        */ ".xxxxx."),
    (MeFunction::GetContinuousStates, /*       */ ".xxxxx."),
    (MeFunction::GetDerivatives, /*            */ "..xxxx."),
    (MeFunction::GetNominalsOfContinuousStates, "x.xxxx."),
];

impl MeFunction {
    pub const ALL: [MeFunction; 32] = {
        let mut all = [MeFunction::SetDebugLogging; 32];
        let mut i = 0;
        while i < 32 {
            all[i] = TABLE[i].0;
            i += 1;
        }
        all
    };

    pub fn name(self) -> &'static str {
        match self {
            MeFunction::SetDebugLogging => "fmi2SetDebugLogging",
            MeFunction::FreeInstance => "fmi2FreeInstance",
            MeFunction::SetupExperiment => "fmi2SetupExperiment",
            MeFunction::EnterInitializationMode => "fmi2EnterInitializationMode",
            MeFunction::ExitInitializationMode => "fmi2ExitInitializationMode",
            MeFunction::Terminate => "fmi2Terminate",
            MeFunction::Reset => "fmi2Reset",
            MeFunction::GetReal => "fmi2GetReal",
            MeFunction::GetInteger => "fmi2GetInteger",
            MeFunction::GetBoolean => "fmi2GetBoolean",
            MeFunction::GetString => "fmi2GetString",
            MeFunction::SetReal => "fmi2SetReal",
            MeFunction::SetInteger => "fmi2SetInteger",
            MeFunction::SetBoolean => "fmi2SetBoolean",
            MeFunction::SetString => "fmi2SetString",
            MeFunction::GetFMUstate => "fmi2GetFMUstate",
            MeFunction::SetFMUstate => "fmi2SetFMUstate",
            MeFunction::FreeFMUstate => "fmi2FreeFMUstate",
            MeFunction::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            MeFunction::SerializeFMUstate => "fmi2SerializeFMUstate",
            MeFunction::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            MeFunction::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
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
        let row = TABLE
            .get(self as usize)
            .filter(|(f, _)| *f == self)
            .map(|(_, r)| r.as_bytes())
            .unwrap_or(b".......");
        row[state as usize] == b'x'
    }

    /// The functions FMI 2.0 §3.2.3 forbids in `state`.
    pub fn illegal_in(state: MeState) -> impl Iterator<Item = MeFunction> {
        MeFunction::ALL.into_iter().filter(move |f| !f.allowed_in(state))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_lists_every_function_once_in_enum_order() {
        for (i, (f, row)) in TABLE.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?}");
            assert_eq!(row.len(), MeState::ALL.len(), "{f:?}");
        }
        assert!(MeFunction::NewDiscreteStates.allowed_in(MeState::EventMode));
        assert!(!MeFunction::NewDiscreteStates.allowed_in(MeState::ContinuousTimeMode));
        assert!(MeFunction::SetContinuousStates.allowed_in(MeState::ContinuousTimeMode));
        assert!(!MeFunction::SetContinuousStates.allowed_in(MeState::EventMode));
        assert!(MeFunction::SetReal.allowed_in(MeState::ContinuousTimeMode));
        assert!(!MeFunction::SetInteger.allowed_in(MeState::ContinuousTimeMode));
        assert!(!MeFunction::GetDerivatives.allowed_in(MeState::InitializationMode));
        assert!(MeFunction::ALL.iter().all(|f| !f.allowed_in(MeState::Fatal)));
        assert_eq!(MeState::from_name("EventMode"), Some(MeState::EventMode));
    }
}
