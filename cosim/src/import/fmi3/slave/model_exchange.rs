//! The FMI 3.0 Model Exchange calls of a [`Slave3`] made as Model Exchange
//! (fmi3InstantiateModelExchange, `super::Fmu3::instantiate`), as the integrator asks for them
//! ([`ModelExchangeInstance`], the trait the FMI 2.0 Slave implements too: one integrator for
//! both editions). What differs from FMI 2.0 is here: fmi3EnterEventMode takes no arguments,
//! fmi3UpdateDiscreteStates returns the event iteration's flags as out-parameters
//! (discreteStatesNeedUpdate in FMI 2.0's newDiscreteStatesNeeded's place), and the arrays are
//! fmi3Float64 with their length.

use actccs_fmi_sys::fmi3::{fmi3Boolean, fmi3Instance, fmi3Status};

use super::Slave3;
use crate::import::error::FmiError;
use crate::import::fmi3::raw::ModelExchangeFunctions3;
use crate::model_exchange::functions::{EventInfo, StepCompletion};
use crate::model_exchange::integrator::ModelExchangeInstance;

/// An fmi3Boolean out-parameter read as the byte the FMU wrote (any value is defined).
fn out_flag(byte: &mut u8) -> *mut fmi3Boolean {
    byte as *mut u8 as *mut fmi3Boolean
}

impl Slave3 {
    /// One Model Exchange call: `f` with the library's functions and the instance; an instance
    /// not made as Model Exchange refuses (its library's Model Exchange functions are not
    /// loaded).
    fn me_call(
        &self,
        function: &'static str,
        f: impl FnOnce(&ModelExchangeFunctions3, fmi3Instance) -> fmi3Status,
    ) -> Result<(), FmiError> {
        let Some(functions) = self.binary.loaded.model_exchange() else {
            return Err(self.refuse(
                function,
                format!("instance '{}' is not a Model Exchange instance", self.name()),
            ));
        };
        self.call(function, |i| f(functions, i))
    }
}

impl ModelExchangeInstance for Slave3 {
    fn enter_event_mode(&mut self) -> Result<(), FmiError> {
        // SAFETY: a live instance.
        self.me_call("fmi3EnterEventMode", |f, i| unsafe { (f.enter_event_mode)(i) })
    }

    fn new_discrete_states(&mut self) -> Result<EventInfo, FmiError> {
        let (mut update, mut terminate, mut nominals, mut values, mut defined) =
            (0u8, 0u8, 0u8, 0u8, 0u8);
        let mut next = 0.0;
        // SAFETY: a live instance; each out-parameter is a writable local of C bool's size (one
        // byte, read as a byte) or a double.
        self.me_call("fmi3UpdateDiscreteStates", |f, i| unsafe {
            (f.update_discrete_states)(
                i,
                out_flag(&mut update),
                out_flag(&mut terminate),
                out_flag(&mut nominals),
                out_flag(&mut values),
                out_flag(&mut defined),
                &mut next,
            )
        })?;
        Ok(EventInfo {
            new_discrete_states_needed: update != 0,
            terminate_simulation: terminate != 0,
            nominals_of_continuous_states_changed: nominals != 0,
            values_of_continuous_states_changed: values != 0,
            next_event_time: (defined != 0).then_some(next),
        })
    }

    fn enter_continuous_time_mode(&mut self) -> Result<(), FmiError> {
        // SAFETY: a live instance.
        self.me_call("fmi3EnterContinuousTimeMode", |f, i| unsafe {
            (f.enter_continuous_time_mode)(i)
        })
    }

    /// fmi3CompletedIntegratorStep with noSetFMUStatePriorToCurrentPoint = true (this importer
    /// never rolls an FMU back).
    fn completed_integrator_step(&mut self) -> Result<StepCompletion, FmiError> {
        let (mut enter, mut terminate) = (0u8, 0u8);
        // SAFETY: a live instance; both out-parameters are writable bytes.
        self.me_call("fmi3CompletedIntegratorStep", |f, i| unsafe {
            (f.completed_integrator_step)(i, true, out_flag(&mut enter), out_flag(&mut terminate))
        })?;
        Ok(StepCompletion { enter_event_mode: enter != 0, terminate_simulation: terminate != 0 })
    }

    /// fmi3SetTime; what the FMU logs from now on is at `t`.
    fn set_time(&mut self, t: f64) -> Result<(), FmiError> {
        self.log().set_time(t);
        // SAFETY: a live instance; a scalar.
        self.me_call("fmi3SetTime", |f, i| unsafe { (f.set_time)(i, t) })
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), FmiError> {
        // SAFETY: a live instance; `x` holds `x.len()` values.
        self.me_call("fmi3SetContinuousStates", |f, i| unsafe {
            (f.set_continuous_states)(i, x.as_ptr(), x.len())
        })
    }

    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), FmiError> {
        // SAFETY: a live instance; `x` holds `x.len()` writable values.
        self.me_call("fmi3GetContinuousStates", |f, i| unsafe {
            (f.get_continuous_states)(i, x.as_mut_ptr(), x.len())
        })
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmiError> {
        // SAFETY: a live instance; `dx` holds `dx.len()` writable values.
        self.me_call("fmi3GetContinuousStateDerivatives", |f, i| unsafe {
            (f.get_continuous_state_derivatives)(i, dx.as_mut_ptr(), dx.len())
        })
    }

    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), FmiError> {
        // SAFETY: a live instance; `z` holds `z.len()` writable values.
        self.me_call("fmi3GetEventIndicators", |f, i| unsafe {
            (f.get_event_indicators)(i, z.as_mut_ptr(), z.len())
        })
    }

    fn get_nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> Result<(), FmiError> {
        // SAFETY: a live instance; `nominals` holds `nominals.len()` writable values.
        self.me_call("fmi3GetNominalsOfContinuousStates", |f, i| unsafe {
            (f.get_nominals_of_continuous_states)(i, nominals.as_mut_ptr(), nominals.len())
        })
    }

    fn log_time(&self) -> Option<f64> {
        self.log().time()
    }

    fn refusal(&self, function: &'static str, message: String) -> FmiError {
        self.refuse(function, message)
    }

    fn do_step_name(&self) -> &'static str {
        "fmi3DoStep"
    }
}
