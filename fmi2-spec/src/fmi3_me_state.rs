//! The FMI 3.0 Model Exchange state machine (FMI 3.0 §3.2, "State Machine for Model Exchange",
//! with the common states of §2.3 it shares with Co-Simulation): which function taking an
//! instance is allowed in which state of a Model Exchange instance, independent of any FMU's
//! own code.
//!
//! The common functions keep their [`Function3`] names; their rows here are those of
//! [`crate::fmi3_state`] with Step Mode replaced by Continuous-Time Mode (and no Intermediate
//! Update Mode, which Model Exchange does not have), except where FMI 3.0 writes a Model
//! Exchange rule of its own: fmi3EnterEventMode is called from Continuous-Time Mode (§3.2.1),
//! and the Co-Simulation functions (fmi3EnterStepMode, fmi3DoStep, fmi3GetOutputDerivatives)
//! are allowed in no state. The eleven functions of Model Exchange (and fmi3UpdateDiscreteStates,
//! which FMI 3.0 shares with Co-Simulation's Event Mode) are [`MeFunction3`]. As in the
//! Co-Simulation table, which variables a setter may set in a state (in Continuous-Time Mode
//! only continuous inputs, §3.2.1) is the setter's question, not the state's.

use crate::fmi3_state::Function3;

/// The states of an FMI 3.0 Model Exchange instance, and the two an error leads to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeState3 {
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    ReconfigurationMode,
    Terminated,
    Error,
    Fatal,
}

impl MeState3 {
    pub const ALL: [MeState3; 9] = [
        MeState3::Instantiated,
        MeState3::ConfigurationMode,
        MeState3::InitializationMode,
        MeState3::EventMode,
        MeState3::ContinuousTimeMode,
        MeState3::ReconfigurationMode,
        MeState3::Terminated,
        MeState3::Error,
        MeState3::Fatal,
    ];

    /// The standard's name, e.g. "ContinuousTimeMode".
    pub fn name(self) -> &'static str {
        match self {
            MeState3::Instantiated => "Instantiated",
            MeState3::ConfigurationMode => "ConfigurationMode",
            MeState3::InitializationMode => "InitializationMode",
            MeState3::EventMode => "EventMode",
            MeState3::ContinuousTimeMode => "ContinuousTimeMode",
            MeState3::ReconfigurationMode => "ReconfigurationMode",
            MeState3::Terminated => "Terminated",
            MeState3::Error => "Error",
            MeState3::Fatal => "Fatal",
        }
    }
}

/// The FMI 3.0 functions of Model Exchange (and fmi3UpdateDiscreteStates) that take an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeFunction3 {
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    UpdateDiscreteStates,
}

/// (function, allowed in: Instantiated, ConfigurationMode, InitializationMode, EventMode,
/// ContinuousTimeMode, ReconfigurationMode, Terminated, Error, Fatal). 'x': allowed, '.': not.
/// In [`Function3`]'s order (a test checks it).
const COMMON: [(Function3, &str); 22] = [
    //                                         I CM Ini EM CTM RCM T E F
    (Function3::SetDebugLogging, /*         */ "xxxxxxxx."),
    (Function3::FreeInstance, /*            */ "xxxxxxxx."),
    (Function3::EnterInitializationMode, /* */ "x........"),
    (Function3::ExitInitializationMode, /*  */ "..x......"),
    (Function3::EnterEventMode, /*          */ "....x...."),
    (Function3::Terminate, /*               */ "...xx...."),
    (Function3::Reset, /*                   */ "xxxxxxxx."),
    (Function3::Get, /*                     */ ".xxxxxxx."),
    (Function3::Set, /*                     */ "xxxxxx..."),
    (Function3::GetFMUState, /*             */ "x.xxx.xx."),
    (Function3::SetFMUState, /*             */ "x.xxx.xx."),
    (Function3::FreeFMUState, /*            */ "x.xxx.xx."),
    (Function3::SerializedFMUStateSize, /*  */ "x.xxx.xx."),
    (Function3::SerializeFMUState, /*       */ "x.xxx.xx."),
    (Function3::DeserializeFMUState, /*     */ "x.xxx.xx."),
    (Function3::GetDirectionalDerivative, /**/ "..xxx.xx."),
    (Function3::GetAdjointDerivative, /*    */ "..xxx.xx."),
    (Function3::EnterConfigurationMode, /*  */ "x..x....."),
    (Function3::ExitConfigurationMode, /*   */ ".x...x..."),
    // The Co-Simulation functions: no Model Exchange state allows them.
    (Function3::EnterStepMode, /*           */ "........."),
    (Function3::GetOutputDerivatives, /*    */ "........."),
    (Function3::DoStep, /*                  */ "........."),
];

/// The rows of [`MeFunction3`], in its order (a test checks it).
const ME_ONLY: [(MeFunction3, &str); 11] = [
    //                                                I CM Ini EM CTM RCM T E F
    (MeFunction3::EnterContinuousTimeMode, /*      */ "...x....."),
    (MeFunction3::CompletedIntegratorStep, /*      */ "....x...."),
    (MeFunction3::SetTime, /*                      */ "...xx...."),
    (MeFunction3::SetContinuousStates, /*          */ "....x...."),
    (MeFunction3::GetContinuousStateDerivatives, /**/ "..xxx.xx."),
    (MeFunction3::GetEventIndicators, /*           */ "..xxx.xx."),
    (MeFunction3::GetContinuousStates, /*          */ "..xxx.xx."),
    (MeFunction3::GetNominalsOfContinuousStates, /**/ "x..xx.xx."),
    (MeFunction3::GetNumberOfEventIndicators, /*   */ "xxxxxxxx."),
    (MeFunction3::GetNumberOfContinuousStates, /*  */ "xxxxxxxx."),
    (MeFunction3::UpdateDiscreteStates, /*         */ "...x....."),
];

fn cell(row: &str, state: MeState3) -> bool {
    row.as_bytes()[state as usize] == b'x'
}

impl Function3 {
    /// Whether FMI 3.0 allows this common (or Co-Simulation) function in `state` of a Model
    /// Exchange instance.
    #[inline]
    pub fn allowed_in_me(self, state: MeState3) -> bool {
        cell(COMMON[self as usize].1, state)
    }
}

impl MeFunction3 {
    pub const ALL: [MeFunction3; 11] = {
        let mut all = [MeFunction3::EnterContinuousTimeMode; 11];
        let mut i = 0;
        while i < 11 {
            all[i] = ME_ONLY[i].0;
            i += 1;
        }
        all
    };

    pub fn name(self) -> &'static str {
        match self {
            MeFunction3::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            MeFunction3::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            MeFunction3::SetTime => "fmi3SetTime",
            MeFunction3::SetContinuousStates => "fmi3SetContinuousStates",
            MeFunction3::GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            MeFunction3::GetEventIndicators => "fmi3GetEventIndicators",
            MeFunction3::GetContinuousStates => "fmi3GetContinuousStates",
            MeFunction3::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            MeFunction3::GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            MeFunction3::GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            MeFunction3::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
        }
    }

    /// Whether FMI 3.0 allows the call in `state` of a Model Exchange instance.
    #[inline]
    pub fn allowed_in(self, state: MeState3) -> bool {
        cell(ME_ONLY[self as usize].1, state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_list_every_function_once_in_enum_order() {
        for (i, (f, row)) in COMMON.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?}");
            assert_eq!(row.len(), MeState3::ALL.len(), "{f:?}");
        }
        assert_eq!(COMMON.len(), Function3::ALL.len());
        for (i, (f, row)) in ME_ONLY.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?}");
            assert_eq!(row.len(), MeState3::ALL.len(), "{f:?}");
        }
    }

    #[test]
    fn the_mode_changes_of_the_standard() {
        use MeFunction3 as M;
        use MeState3 as S;
        assert!(M::EnterContinuousTimeMode.allowed_in(S::EventMode));
        assert!(!M::EnterContinuousTimeMode.allowed_in(S::ContinuousTimeMode));
        assert!(Function3::EnterEventMode.allowed_in_me(S::ContinuousTimeMode));
        assert!(!Function3::EnterEventMode.allowed_in_me(S::InitializationMode));
        assert!(M::CompletedIntegratorStep.allowed_in(S::ContinuousTimeMode));
        assert!(!M::SetContinuousStates.allowed_in(S::EventMode));
        assert!(M::UpdateDiscreteStates.allowed_in(S::EventMode));
        assert!(!M::UpdateDiscreteStates.allowed_in(S::ContinuousTimeMode));
        assert!(Function3::Terminate.allowed_in_me(S::ContinuousTimeMode));
        assert!(!Function3::DoStep.allowed_in_me(S::ContinuousTimeMode));
        assert!(MeState3::ALL.iter().all(|s| !Function3::DoStep.allowed_in_me(*s)));
        assert!(Function3::ALL.iter().all(|f| !f.allowed_in_me(S::Fatal)));
        assert!(MeFunction3::ALL.iter().all(|f| !f.allowed_in(S::Fatal)));
    }

    #[test]
    fn the_common_rows_are_the_co_simulation_ones_with_step_mode_as_continuous_time_mode() {
        use crate::fmi3_state::State3 as C;
        use MeState3 as S;
        // The states both interfaces have, and Step Mode against Continuous-Time Mode.
        let pairs = [
            (S::Instantiated, C::Instantiated),
            (S::ConfigurationMode, C::ConfigurationMode),
            (S::InitializationMode, C::InitializationMode),
            (S::EventMode, C::EventMode),
            (S::ContinuousTimeMode, C::StepMode),
            (S::ReconfigurationMode, C::ReconfigurationMode),
            (S::Terminated, C::Terminated),
            (S::Error, C::Error),
        ];
        // Model Exchange's own rules: fmi3EnterEventMode, fmi3EnterConfigurationMode (not from
        // Continuous-Time Mode) and the Co-Simulation functions.
        let own = [
            Function3::EnterEventMode,
            Function3::EnterConfigurationMode,
            Function3::EnterStepMode,
            Function3::GetOutputDerivatives,
            Function3::DoStep,
        ];
        for f in Function3::ALL.into_iter().filter(|f| !own.contains(f)) {
            for (me, cs) in pairs {
                assert_eq!(f.allowed_in_me(me), f.allowed_in(cs), "{f:?} in {me:?}");
            }
        }
    }
}
