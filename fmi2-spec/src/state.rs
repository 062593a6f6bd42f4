//! The FMI 2.0 Co-Simulation state machine as the standard writes it (FMI 2.0.4 §4.2.4, the
//! table "calling sequence of Co-Simulation C functions"), independent of any FMU's own code.
//! The exporter asks it before every call (`actccs-fmi2`'s lifecycle), the checker uses it to
//! know which calls an FMU must refuse in which state.

/// The states of a Co-Simulation instance (FMI 2.0 §4.2.4), all of them: an FMU with a
/// synchronous fmi2DoStep never enters `StepInProgress`/`StepCanceled`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    pub fn from_name(name: &str) -> Option<State> {
        State::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Its column in the table.
    fn column(self) -> usize {
        self as usize
    }
}

/// The 31 FMI 2.0 Co-Simulation functions that take an instance (fmi2GetTypesPlatform,
/// fmi2GetVersion and fmi2Instantiate take none and are allowed in every state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Function {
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
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

/// (function, allowed in: Instantiated, InitializationMode, StepComplete, StepInProgress,
/// StepFailed, StepCanceled, Terminated, Error, Fatal). 'x': allowed, '.': not. Transcribed
/// from the FMI 2.0.4 §4.2.4 table (its footnotes only restrict *which variables* may be set or
/// read, which the checker does not treat as a state question).
const TABLE: [(Function, &str); 31] = [
    //                                    I Ini SC SIP SF SCa T E F
    (Function::SetDebugLogging, /*        */ "xxxxxxxx."),
    (Function::FreeInstance, /*           */ "xxx.xxxx."),
    (Function::SetupExperiment, /*        */ "x........"),
    (Function::EnterInitializationMode, /**/ "x........"),
    (Function::ExitInitializationMode, /* */ ".x......."),
    (Function::Terminate, /*              */ "..x.x...."),
    (Function::Reset, /*                  */ "xxx.xxxx."),
    (Function::GetReal, /*                */ ".xx.xxxx."),
    (Function::GetInteger, /*             */ ".xx.xxxx."),
    (Function::GetBoolean, /*             */ ".xx.xxxx."),
    (Function::GetString, /*              */ ".xx.xxxx."),
    (Function::SetReal, /*                */ "xxx......"),
    (Function::SetInteger, /*             */ "xxx......"),
    (Function::SetBoolean, /*             */ "xxx......"),
    (Function::SetString, /*              */ "xxx......"),
    (Function::GetFMUstate, /*            */ "xxx.xxxx."),
    (Function::SetFMUstate, /*            */ "xxx.xxxx."),
    (Function::FreeFMUstate, /*           */ "xxx.xxxx."),
    (Function::SerializedFMUstateSize, /* */ "xxx.xxxx."),
    (Function::SerializeFMUstate, /*      */ "xxx.xxxx."),
    (Function::DeSerializeFMUstate, /*    */ "xxx.xxxx."),
    (Function::GetDirectionalDerivative, /**/ ".xx.xxxx."),
    (Function::SetRealInputDerivatives, /**/ "xxx......"),
    (Function::GetRealOutputDerivatives, /**/ "..x.xxxx."),
    (Function::DoStep, /*                 */ "..x......"),
    (Function::CancelStep, /*             */ "...x....."),
    (Function::GetStatus, /*              */ "..xxx.x.."),
    (Function::GetRealStatus, /*          */ "..xxx.x.."),
    (Function::GetIntegerStatus, /*       */ "..xxx.x.."),
    (Function::GetBooleanStatus, /*       */ "..xxx.x.."),
    (Function::GetStringStatus, /*        */ "..xxx.x.."),
];

impl Function {
    pub const ALL: [Function; 31] = {
        let mut all = [Function::SetDebugLogging; 31];
        let mut i = 0;
        while i < 31 {
            all[i] = TABLE[i].0;
            i += 1;
        }
        all
    };

    pub fn name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::FreeInstance => "fmi2FreeInstance",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFMUstate => "fmi2GetFMUstate",
            Function::SetFMUstate => "fmi2SetFMUstate",
            Function::FreeFMUstate => "fmi2FreeFMUstate",
            Function::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFMUstate => "fmi2SerializeFMUstate",
            Function::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// Whether FMI 2.0 §4.2.4 allows the call in `state`. Inlined into the FMUs' entry points,
    /// where the function is a constant and the row is found at compile time.
    #[inline]
    pub fn allowed_in(self, state: State) -> bool {
        // TABLE is in enum order (a test checks it): the row is at the function's index, found
        // without a search (every FMI call of our FMUs asks this).
        let row = TABLE
            .get(self as usize)
            .filter(|(f, _)| *f == self)
            .map(|(_, r)| r.as_bytes())
            .unwrap_or(b".........");
        row[state.column()] == b'x'
    }

    /// The functions FMI 2.0 forbids in `state`.
    pub fn illegal_in(state: State) -> impl Iterator<Item = Function> {
        Function::ALL.into_iter().filter(move |f| !f.allowed_in(state))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_lists_every_function_once_in_enum_order() {
        for (i, (f, row)) in TABLE.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?}");
            assert_eq!(row.len(), State::ALL.len(), "{f:?}");
        }
        assert!(Function::DoStep.allowed_in(State::StepComplete));
        assert!(!Function::DoStep.allowed_in(State::Instantiated));
        assert!(Function::GetReal.allowed_in(State::Error));
        assert!(!Function::SetReal.allowed_in(State::Terminated));
        assert!(Function::ALL.iter().all(|f| !f.allowed_in(State::Fatal)));
    }
}
