//! The ten FMI 2.0 Model Exchange functions: raw calls on a [`RawComponent`] (the importer's
//! one FFI layer, extended here) and their safe form on a [`Slave`] made as Model Exchange.

use crate::import::CallArgs;
use actccs_fmi_sys::fmi2::{fmi2Boolean, fmi2Error, fmi2EventInfo, fmi2False, fmi2True};

use crate::import::raw::{RawComponent, RawFmu, RawModelExchangeFunctions, RawStatus};
use crate::import::{FmiError, Slave};

use super::integrator::ModelExchangeInstance;

/// What fmi2NewDiscreteStates reports.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    /// nextEventTime when nextEventTimeDefined.
    pub next_event_time: Option<f64>,
}

impl From<fmi2EventInfo> for EventInfo {
    fn from(e: fmi2EventInfo) -> EventInfo {
        let on = |b: fmi2Boolean| b != fmi2False;
        EventInfo {
            new_discrete_states_needed: on(e.newDiscreteStatesNeeded),
            terminate_simulation: on(e.terminateSimulation),
            nominals_of_continuous_states_changed: on(e.nominalsOfContinuousStatesChanged),
            values_of_continuous_states_changed: on(e.valuesOfContinuousStatesChanged),
            next_event_time: on(e.nextEventTimeDefined).then_some(e.nextEventTime),
        }
    }
}

/// What fmi2CompletedIntegratorStep reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepCompletion {
    /// A step event: the FMU asks for event mode now.
    pub enter_event_mode: bool,
    pub terminate_simulation: bool,
}

impl<L: AsRef<RawFmu>> RawComponent<L> {
    /// The library's Model Exchange functions; None if it does not export them (every call
    /// below then returns fmi2Error without calling anything).
    fn model_exchange(&self) -> Option<&RawModelExchangeFunctions> {
        self.fmu().as_ref().model_exchange_functions()
    }

    pub fn enter_event_mode(&self) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component of this library.
        unsafe { (f.enter_event_mode)(self.component()) }.0
    }

    /// fmi2NewDiscreteStates into `info`.
    pub fn new_discrete_states(&self, info: &mut fmi2EventInfo) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component; `info` is a writable fmi2EventInfo.
        unsafe { (f.new_discrete_states)(self.component(), info) }.0
    }

    pub fn enter_continuous_time_mode(&self) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component.
        unsafe { (f.enter_continuous_time_mode)(self.component()) }.0
    }

    /// fmi2CompletedIntegratorStep: the status, enterEventMode and terminateSimulation.
    pub fn completed_integrator_step(&self, no_set_prior: bool) -> (RawStatus, bool, bool) {
        let Some(f) = self.model_exchange() else { return (fmi2Error.0, false, false) };
        let (mut enter, mut terminate) = (fmi2False, fmi2False);
        let no_set_prior = if no_set_prior { fmi2True } else { fmi2False };
        // SAFETY: a live component; both out-parameters are writable fmi2Booleans.
        let status = unsafe {
            (f.completed_integrator_step)(
                self.component(),
                no_set_prior,
                &mut enter,
                &mut terminate,
            )
        };
        (status.0, enter != fmi2False, terminate != fmi2False)
    }

    pub fn set_time(&self, t: f64) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component; a scalar.
        unsafe { (f.set_time)(self.component(), t) }.0
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component; `x` holds `x.len()` values.
        unsafe { (f.set_continuous_states)(self.component(), x.as_ptr(), x.len()) }.0
    }

    pub fn get_continuous_states(&self, x: &mut [f64]) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component; `x` holds `x.len()` writable values.
        unsafe { (f.get_continuous_states)(self.component(), x.as_mut_ptr(), x.len()) }.0
    }

    pub fn get_derivatives(&self, dx: &mut [f64]) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component; `dx` holds `dx.len()` writable values.
        unsafe { (f.get_derivatives)(self.component(), dx.as_mut_ptr(), dx.len()) }.0
    }

    pub fn get_event_indicators(&self, z: &mut [f64]) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component; `z` holds `z.len()` writable values.
        unsafe { (f.get_event_indicators)(self.component(), z.as_mut_ptr(), z.len()) }.0
    }

    pub fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]) -> RawStatus {
        let Some(f) = self.model_exchange() else { return fmi2Error.0 };
        // SAFETY: a live component; `nominals` holds `nominals.len()` writable values.
        unsafe {
            (f.get_nominals_of_continuous_states)(
                self.component(),
                nominals.as_mut_ptr(),
                nominals.len(),
            )
        }
        .0
    }
}

/// The safe Model Exchange calls: each is one FMI call, its status an `Ok` (fmi2OK or
/// fmi2Warning) or an [`FmiError`] with what the FMU logged during it.
impl Slave {
    pub fn enter_event_mode(&mut self) -> Result<(), FmiError> {
        self.call("fmi2EnterEventMode", |r| r.enter_event_mode(), || CallArgs::Instance)
    }

    pub fn new_discrete_states(&mut self) -> Result<EventInfo, FmiError> {
        let mut info = fmi2EventInfo::default();
        self.call(
            "fmi2NewDiscreteStates",
            |r| r.new_discrete_states(&mut info),
            || CallArgs::Instance,
        )?;
        Ok(info.into())
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result<(), FmiError> {
        self.call(
            "fmi2EnterContinuousTimeMode",
            |r| r.enter_continuous_time_mode(),
            || CallArgs::Instance,
        )
    }

    /// fmi2CompletedIntegratorStep with noSetFMUStatePriorToCurrentPoint = fmi2True (this
    /// importer never rolls an FMU back).
    pub fn completed_integrator_step(&mut self) -> Result<StepCompletion, FmiError> {
        let mut out = StepCompletion::default();
        self.call(
            "fmi2CompletedIntegratorStep",
            |r| {
                let (status, enter, terminate) = r.completed_integrator_step(true);
                out = StepCompletion { enter_event_mode: enter, terminate_simulation: terminate };
                status
            },
            || CallArgs::Instance,
        )?;
        Ok(out)
    }

    /// fmi2SetTime; what the FMU logs from now on is at `t`.
    pub fn set_time(&mut self, t: f64) -> Result<(), FmiError> {
        self.log().set_time(t);
        self.call("fmi2SetTime", |r| r.set_time(t), || CallArgs::Instance)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), FmiError> {
        self.call("fmi2SetContinuousStates", |r| r.set_continuous_states(x), || CallArgs::Instance)
    }

    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), FmiError> {
        self.call("fmi2GetContinuousStates", |r| r.get_continuous_states(x), || CallArgs::Instance)
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmiError> {
        self.call("fmi2GetDerivatives", |r| r.get_derivatives(dx), || CallArgs::Instance)
    }

    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), FmiError> {
        self.call("fmi2GetEventIndicators", |r| r.get_event_indicators(z), || CallArgs::Instance)
    }

    pub fn get_nominals_of_continuous_states(
        &mut self,
        nominals: &mut [f64],
    ) -> Result<(), FmiError> {
        self.call(
            "fmi2GetNominalsOfContinuousStates",
            |r| r.get_nominals_of_continuous_states(nominals),
            || CallArgs::Instance,
        )
    }
}

/// The integrator's view of an FMI 2.0 instance: the calls above.
impl ModelExchangeInstance for Slave {
    fn enter_event_mode(&mut self) -> Result<(), FmiError> {
        Slave::enter_event_mode(self)
    }
    fn new_discrete_states(&mut self) -> Result<EventInfo, FmiError> {
        Slave::new_discrete_states(self)
    }
    fn enter_continuous_time_mode(&mut self) -> Result<(), FmiError> {
        Slave::enter_continuous_time_mode(self)
    }
    fn completed_integrator_step(&mut self) -> Result<StepCompletion, FmiError> {
        Slave::completed_integrator_step(self)
    }
    fn set_time(&mut self, t: f64) -> Result<(), FmiError> {
        Slave::set_time(self, t)
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), FmiError> {
        Slave::set_continuous_states(self, x)
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), FmiError> {
        Slave::get_continuous_states(self, x)
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmiError> {
        Slave::get_derivatives(self, dx)
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), FmiError> {
        Slave::get_event_indicators(self, z)
    }
    fn get_nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> Result<(), FmiError> {
        Slave::get_nominals_of_continuous_states(self, nominals)
    }
    fn log_time(&self) -> Option<f64> {
        self.log().time()
    }
    fn refusal(&self, function: &'static str, message: String) -> FmiError {
        self.refuse(function, message)
    }
    fn do_step_name(&self) -> &'static str {
        "fmi2DoStep"
    }
}
