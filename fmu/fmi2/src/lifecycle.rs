//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4 §4.2.4): which call is allowed in which
//! state. Every exported function asks [`Call::allowed_in`] before it does anything.

/// The state of one instance. `StepInProgress` and `StepCanceled` never occur: fmi2DoStep is
/// synchronous here (canRunAsynchronuously = false).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LifeState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl LifeState {
    pub const ALL: [LifeState; 7] = [
        LifeState::Instantiated,
        LifeState::InitializationMode,
        LifeState::StepComplete,
        LifeState::StepFailed,
        LifeState::Terminated,
        LifeState::Error,
        LifeState::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            LifeState::Instantiated => "Instantiated",
            LifeState::InitializationMode => "InitializationMode",
            LifeState::StepComplete => "StepComplete",
            LifeState::StepFailed => "StepFailed",
            LifeState::Terminated => "Terminated",
            LifeState::Error => "Error",
            LifeState::Fatal => "Fatal",
        }
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// Every FMI 2.0 function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues,
    SetValues,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

const INSTANTIATED: u16 = 1 << LifeState::Instantiated as u16;
const INIT: u16 = 1 << LifeState::InitializationMode as u16;
const STEP_COMPLETE: u16 = 1 << LifeState::StepComplete as u16;
const STEP_FAILED: u16 = 1 << LifeState::StepFailed as u16;
const TERMINATED: u16 = 1 << LifeState::Terminated as u16;
const ERROR: u16 = 1 << LifeState::Error as u16;
const FATAL: u16 = 1 << LifeState::Fatal as u16;

impl Call {
    /// The states in which the standard allows the call (the "x" of the table in §4.2.4).
    fn mask(self) -> u16 {
        let after_init = STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
        match self {
            Call::SetDebugLogging => INSTANTIATED | INIT | after_init,
            // Freeing is always honoured, also after fmi2Fatal: the memory is ours to give back.
            Call::FreeInstance => INSTANTIATED | INIT | after_init | FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => STEP_COMPLETE | STEP_FAILED,
            Call::Reset => INSTANTIATED | INIT | after_init,
            Call::GetValues => INIT | after_init,
            Call::SetValues | Call::SetRealInputDerivatives => INSTANTIATED | INIT | STEP_COMPLETE,
            Call::FmuState => INSTANTIATED | INIT | after_init,
            Call::GetDirectionalDerivative => INIT | after_init,
            Call::GetRealOutputDerivatives => after_init,
            Call::DoStep => STEP_COMPLETE,
            // Only meaningful while an asynchronous step is pending, which never happens here.
            Call::CancelStep => 0,
            Call::GetStatus => STEP_COMPLETE | STEP_FAILED | TERMINATED,
        }
    }

    pub fn allowed_in(self, state: LifeState) -> bool {
        self.mask() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_after_initialization() {
        for s in LifeState::ALL {
            assert_eq!(Call::DoStep.allowed_in(s), s == LifeState::StepComplete, "{s:?}");
        }
    }

    #[test]
    fn nothing_but_free_after_fatal() {
        let calls = [
            Call::SetDebugLogging,
            Call::SetupExperiment,
            Call::EnterInitializationMode,
            Call::ExitInitializationMode,
            Call::Terminate,
            Call::Reset,
            Call::GetValues,
            Call::SetValues,
            Call::FmuState,
            Call::DoStep,
            Call::GetStatus,
        ];
        for c in calls {
            assert!(!c.allowed_in(LifeState::Fatal), "{c:?}");
        }
        assert!(Call::FreeInstance.allowed_in(LifeState::Fatal));
    }

    #[test]
    fn values_are_read_from_initialization_on() {
        assert!(!Call::GetValues.allowed_in(LifeState::Instantiated));
        assert!(Call::GetValues.allowed_in(LifeState::InitializationMode));
        assert!(Call::SetValues.allowed_in(LifeState::Instantiated));
        assert!(!Call::SetValues.allowed_in(LifeState::Terminated));
    }
}
