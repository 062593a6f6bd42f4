//! The FMI 3.0 Co-Simulation state machine (FMI 3.0 §4.2, with the common states of §3.2 it
//! shares): which function taking an instance is allowed in which state, independent of any
//! FMU's own code. The exporter asks it before every fmi3 call (`actccs-fmi2`'s `fmi3` module).
//!
//! FMI 3.0 writes the rules per state ("allowed function calls") instead of one table; this is
//! them as one. Two of its rules are about more than the state, and are the caller's to apply:
//! fmi3EnterEventMode only for an instance with `eventModeUsed`, and the Configuration Mode
//! functions only for an FMU with structural parameters. The functions of clocks, Model
//! Exchange and Scheduled Execution are not rows: a Co-Simulation FMU without clocks refuses
//! them in every state.

/// The states of an FMI 3.0 Co-Simulation instance, and the two an error leads to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum State3 {
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    StepMode,
    IntermediateUpdateMode,
    ReconfigurationMode,
    Terminated,
    /// After fmi3Error: "fmi3SetFMUState, fmi3Reset or fmi3FreeInstance" (and getters, for
    /// diagnostics) — FMI 3.0 §2.2.3.
    Error,
    /// After fmi3Fatal: nothing but fmi3FreeInstance.
    Fatal,
}

impl State3 {
    pub const ALL: [State3; 10] = [
        State3::Instantiated,
        State3::ConfigurationMode,
        State3::InitializationMode,
        State3::EventMode,
        State3::StepMode,
        State3::IntermediateUpdateMode,
        State3::ReconfigurationMode,
        State3::Terminated,
        State3::Error,
        State3::Fatal,
    ];

    /// The standard's name, e.g. "StepMode".
    pub fn name(self) -> &'static str {
        match self {
            State3::Instantiated => "Instantiated",
            State3::ConfigurationMode => "ConfigurationMode",
            State3::InitializationMode => "InitializationMode",
            State3::EventMode => "EventMode",
            State3::StepMode => "StepMode",
            State3::IntermediateUpdateMode => "IntermediateUpdateMode",
            State3::ReconfigurationMode => "ReconfigurationMode",
            State3::Terminated => "Terminated",
            State3::Error => "Error",
            State3::Fatal => "Fatal",
        }
    }
}

/// The FMI 3.0 Co-Simulation functions that take an instance and whose legality is a matter of
/// state. `Get` and `Set` stand for all fmi3Get{VariableType} and fmi3Set{VariableType}.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Function3 {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    Get,
    Set,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
}

/// (function, allowed in: Instantiated, ConfigurationMode, InitializationMode, EventMode,
/// StepMode, IntermediateUpdateMode, ReconfigurationMode, Terminated, Error, Fatal).
/// 'x': allowed, '.': not.
const TABLE: [(Function3, &str); 22] = [
    //                                         I CM Ini EM SM IUM RCM T E F
    (Function3::SetDebugLogging, /*         */ "xxxxxxxxx."),
    (Function3::FreeInstance, /*            */ "xxxxxxxxx."),
    (Function3::EnterInitializationMode, /* */ "x........."),
    (Function3::ExitInitializationMode, /*  */ "..x......."),
    (Function3::EnterEventMode, /*          */ "....x....."),
    (Function3::Terminate, /*               */ "...xx....."),
    (Function3::Reset, /*                   */ "xxxxxxxxx."),
    (Function3::Get, /*                     */ ".xxxxxxxx."),
    (Function3::Set, /*                     */ "xxxxxxx..."),
    (Function3::GetFMUState, /*             */ "x.xxx..xx."),
    (Function3::SetFMUState, /*             */ "x.xxx..xx."),
    (Function3::FreeFMUState, /*            */ "x.xxx..xx."),
    (Function3::SerializedFMUStateSize, /*  */ "x.xxx..xx."),
    (Function3::SerializeFMUState, /*       */ "x.xxx..xx."),
    (Function3::DeserializeFMUState, /*     */ "x.xxx..xx."),
    (Function3::GetDirectionalDerivative, /**/ "..xxx..xx."),
    (Function3::GetAdjointDerivative, /*    */ "..xxx..xx."),
    (Function3::EnterConfigurationMode, /*  */ "x..xx....."),
    (Function3::ExitConfigurationMode, /*   */ ".x....x..."),
    (Function3::EnterStepMode, /*           */ "...x......"),
    (Function3::GetOutputDerivatives, /*    */ "....x..xx."),
    (Function3::DoStep, /*                  */ "....x....."),
];

impl Function3 {
    pub const ALL: [Function3; 22] = {
        let mut all = [Function3::SetDebugLogging; 22];
        let mut i = 0;
        while i < 22 {
            all[i] = TABLE[i].0;
            i += 1;
        }
        all
    };

    /// Whether FMI 3.0 allows the call in `state` (inlined, as FMI 2.0's `Function::allowed_in`).
    #[inline]
    pub fn allowed_in(self, state: State3) -> bool {
        TABLE[self as usize].1.as_bytes()[state as usize] == b'x'
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_lists_every_function_once_in_enum_order() {
        for (i, (f, row)) in TABLE.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?}");
            assert_eq!(row.len(), State3::ALL.len(), "{f:?}");
        }
        assert!(Function3::DoStep.allowed_in(State3::StepMode));
        assert!(!Function3::DoStep.allowed_in(State3::InitializationMode));
        assert!(Function3::Get.allowed_in(State3::Error));
        assert!(!Function3::Get.allowed_in(State3::Instantiated));
        assert!(!Function3::Set.allowed_in(State3::Terminated));
        assert!(Function3::ALL.iter().all(|f| !f.allowed_in(State3::Fatal)));
    }
}
