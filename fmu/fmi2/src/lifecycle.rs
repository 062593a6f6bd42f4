//! The export layer's side of the FMI 2.0 state machines (FMI 2.0.4 §4.2.4 for Co-Simulation,
//! §3.2.3 for Model Exchange): the states an instance of ours can be in. Which call is allowed
//! in which state is the standard's table in `actccs-fmi2-spec`, the same one the checker uses;
//! every exported function asks [`allowed`] (or [`allowed_me`]) before it does anything.

use actccs_fmi2_spec::{
    Function, Function3, MeFunction, MeFunction3, MeState, MeState3, State, State3,
};

/// The state of one instance. `StepInProgress` and `StepCanceled` never occur: fmi2DoStep is
/// synchronous here (canRunAsynchronuously = false). `StepComplete` and `StepFailed` are
/// Co-Simulation states, `EventMode` and `ContinuousTimeMode` Model Exchange ones; the others
/// both interfaces have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LifeState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
    EventMode,
    ContinuousTimeMode,
}

impl LifeState {
    /// The states in a fixed order: an FMU state stores the index (fmu_state.rs), so new
    /// states are appended (a Co-Simulation FMU state's bytes stay what they were).
    pub const ALL: [LifeState; 9] = [
        LifeState::Instantiated,
        LifeState::InitializationMode,
        LifeState::StepComplete,
        LifeState::StepFailed,
        LifeState::Terminated,
        LifeState::Error,
        LifeState::Fatal,
        LifeState::EventMode,
        LifeState::ContinuousTimeMode,
    ];

    /// The standard's Co-Simulation state this is; `None` for a Model Exchange mode.
    pub fn spec(self) -> Option<State> {
        match self {
            LifeState::Instantiated => Some(State::Instantiated),
            LifeState::InitializationMode => Some(State::InitializationMode),
            LifeState::StepComplete => Some(State::StepComplete),
            LifeState::StepFailed => Some(State::StepFailed),
            LifeState::Terminated => Some(State::Terminated),
            LifeState::Error => Some(State::Error),
            LifeState::Fatal => Some(State::Fatal),
            LifeState::EventMode | LifeState::ContinuousTimeMode => None,
        }
    }

    /// The standard's Model Exchange state this is; `None` for a Co-Simulation one.
    pub fn me_spec(self) -> Option<MeState> {
        match self {
            LifeState::Instantiated => Some(MeState::Instantiated),
            LifeState::InitializationMode => Some(MeState::InitializationMode),
            LifeState::EventMode => Some(MeState::EventMode),
            LifeState::ContinuousTimeMode => Some(MeState::ContinuousTimeMode),
            LifeState::Terminated => Some(MeState::Terminated),
            LifeState::Error => Some(MeState::Error),
            LifeState::Fatal => Some(MeState::Fatal),
            LifeState::StepComplete | LifeState::StepFailed => None,
        }
    }

    /// The standard's name, e.g. "StepComplete" or "ContinuousTimeMode".
    pub fn name(self) -> &'static str {
        match (self.spec(), self.me_spec()) {
            (Some(s), _) => s.name(),
            (None, Some(s)) => s.name(),
            (None, None) => unreachable!("every state is of one interface or both"),
        }
    }

    /// The FMI 3.0 state this is, for an instance of fmi3InstantiateCoSimulation: FMI 2.0's
    /// StepComplete is FMI 3.0's Step Mode (StepFailed never occurs, see [`LifeState`]). The
    /// Model Exchange modes are `None`: an FMI 3.0 Model Exchange instance's states are
    /// [`LifeState::me3_spec`]'s.
    pub fn spec3(self) -> Option<State3> {
        match self {
            LifeState::Instantiated => Some(State3::Instantiated),
            LifeState::InitializationMode => Some(State3::InitializationMode),
            LifeState::StepComplete | LifeState::StepFailed => Some(State3::StepMode),
            LifeState::Terminated => Some(State3::Terminated),
            LifeState::Error => Some(State3::Error),
            LifeState::Fatal => Some(State3::Fatal),
            LifeState::EventMode | LifeState::ContinuousTimeMode => None,
        }
    }

    /// The FMI 3.0 Model Exchange state this is, for an instance of
    /// fmi3InstantiateModelExchange; `None` for a Co-Simulation one.
    pub fn me3_spec(self) -> Option<MeState3> {
        match self {
            LifeState::Instantiated => Some(MeState3::Instantiated),
            LifeState::InitializationMode => Some(MeState3::InitializationMode),
            LifeState::EventMode => Some(MeState3::EventMode),
            LifeState::ContinuousTimeMode => Some(MeState3::ContinuousTimeMode),
            LifeState::Terminated => Some(MeState3::Terminated),
            LifeState::Error => Some(MeState3::Error),
            LifeState::Fatal => Some(MeState3::Fatal),
            LifeState::StepComplete | LifeState::StepFailed => None,
        }
    }

    /// The FMI 3.0 name of the state (the FMI 2.0 name where FMI 3.0 has none).
    pub fn name3(self) -> &'static str {
        self.spec3().map_or(self.name(), State3::name)
    }
}

/// Whether `function` is allowed in `state` of a Co-Simulation instance: the standard's table
/// (`actccs-fmi2-spec`, the one the checker tests FMUs against), with one deliberate exception:
/// fmi2FreeInstance is honoured also after fmi2Fatal, because the memory is ours to give back.
#[inline]
pub fn allowed(function: Function, state: LifeState) -> bool {
    function == Function::FreeInstance || state.spec().is_some_and(|s| function.allowed_in(s))
}

/// [`allowed`] for a common function in `state` of a Model Exchange instance (FMI 2.0
/// §3.2.3), with the same exception for fmi2FreeInstance.
#[inline]
pub fn allowed_me(function: Function, state: LifeState) -> bool {
    function == Function::FreeInstance || state.me_spec().is_some_and(|s| function.allowed_in_me(s))
}

/// Whether a Model Exchange function is allowed in `state` of a Model Exchange instance.
#[inline]
pub fn allowed_me_only(function: MeFunction, state: LifeState) -> bool {
    state.me_spec().is_some_and(|s| function.allowed_in(s))
}

/// [`allowed`] for an FMI 3.0 call: the table of `actccs-fmi2-spec`'s `fmi3_state`, with the
/// same exception for fmi3FreeInstance after fmi3Fatal.
#[inline]
pub fn allowed3(function: Function3, state: LifeState) -> bool {
    function == Function3::FreeInstance || state.spec3().is_some_and(|s| function.allowed_in(s))
}

/// [`allowed3`] for a common function in `state` of an FMI 3.0 Model Exchange instance (FMI 3.0
/// §3.2), with the same exception for fmi3FreeInstance.
#[inline]
pub fn allowed3_me(function: Function3, state: LifeState) -> bool {
    function == Function3::FreeInstance
        || state.me3_spec().is_some_and(|s| function.allowed_in_me(s))
}

/// Whether an FMI 3.0 Model Exchange function is allowed in `state` of a Model Exchange
/// instance.
#[inline]
pub fn allowed_me3_only(function: MeFunction3, state: LifeState) -> bool {
    state.me3_spec().is_some_and(|s| function.allowed_in(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_after_initialization() {
        for s in LifeState::ALL {
            assert_eq!(allowed(Function::DoStep, s), s == LifeState::StepComplete, "{s:?}");
        }
    }

    #[test]
    fn nothing_but_free_after_fatal() {
        let calls = [
            Function::SetDebugLogging,
            Function::SetupExperiment,
            Function::EnterInitializationMode,
            Function::ExitInitializationMode,
            Function::Terminate,
            Function::Reset,
            Function::GetReal,
            Function::SetReal,
            Function::SerializeFMUstate,
            Function::DoStep,
            Function::GetStatus,
        ];
        for c in calls {
            assert!(!allowed(c, LifeState::Fatal), "{c:?}");
        }
        assert!(allowed(Function::FreeInstance, LifeState::Fatal));
    }

    #[test]
    fn the_getters_and_the_setters_share_their_rows() {
        // api.rs asks for fmi2GetReal's and fmi2SetReal's rows on behalf of all four types.
        use Function as F;
        for (first, rest) in [
            (F::GetReal, [F::GetInteger, F::GetBoolean, F::GetString]),
            (F::SetReal, [F::SetInteger, F::SetBoolean, F::SetString]),
        ] {
            for f in rest {
                for s in State::ALL {
                    assert_eq!(f.allowed_in(s), first.allowed_in(s), "{f:?} in {s:?}");
                }
            }
        }
    }

    #[test]
    fn the_masks_it_replaced_hold() {
        // The per-call masks this layer had before it used the standard's table, for the
        // states it can reach: (function, allowed in I, Ini, SC, SF, T, E, F).
        let old = [
            (Function::SetDebugLogging, "xxxxxx."),
            (Function::FreeInstance, "xxxxxxx"),
            (Function::SetupExperiment, "x......"),
            (Function::EnterInitializationMode, "x......"),
            (Function::ExitInitializationMode, ".x....."),
            (Function::Terminate, "..xx..."),
            (Function::Reset, "xxxxxx."),
            (Function::GetReal, ".xxxxx."),
            (Function::GetInteger, ".xxxxx."),
            (Function::GetBoolean, ".xxxxx."),
            (Function::GetString, ".xxxxx."),
            (Function::SetReal, "xxx...."),
            (Function::SetInteger, "xxx...."),
            (Function::SetBoolean, "xxx...."),
            (Function::SetString, "xxx...."),
            (Function::SetRealInputDerivatives, "xxx...."),
            (Function::GetFMUstate, "xxxxxx."),
            (Function::SetFMUstate, "xxxxxx."),
            (Function::FreeFMUstate, "xxxxxx."),
            (Function::SerializedFMUstateSize, "xxxxxx."),
            (Function::SerializeFMUstate, "xxxxxx."),
            (Function::DeSerializeFMUstate, "xxxxxx."),
            (Function::GetDirectionalDerivative, ".xxxxx."),
            (Function::GetRealOutputDerivatives, "..xxxx."),
            (Function::DoStep, "..x...."),
            (Function::CancelStep, "......."),
            (Function::GetStatus, "..xxx.."),
            (Function::GetRealStatus, "..xxx.."),
            (Function::GetIntegerStatus, "..xxx.."),
            (Function::GetBooleanStatus, "..xxx.."),
            (Function::GetStringStatus, "..xxx.."),
        ];
        for (c, row) in old {
            for (s, x) in LifeState::ALL.iter().zip(row.bytes()) {
                assert_eq!(allowed(c, *s), x == b'x', "{c:?} in {s:?}");
            }
        }
    }

    #[test]
    fn values_are_read_from_initialization_on() {
        assert!(!allowed(Function::GetReal, LifeState::Instantiated));
        assert!(allowed(Function::GetReal, LifeState::InitializationMode));
        assert!(allowed(Function::SetReal, LifeState::Instantiated));
        assert!(!allowed(Function::SetReal, LifeState::Terminated));
    }
}
