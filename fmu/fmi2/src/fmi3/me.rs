//! The FMI 3.0 Model Exchange functions (FMI 3.0 §3.2), generic over the model: the same model
//! code ([`crate::Model::me_evaluate`], [`crate::Model::me_event_update`]) and the same bodies
//! as FMI 2.0's ([`crate::me`]), under FMI 3.0's signatures and its Model Exchange state table
//! (`actccs-fmi2-spec`'s `fmi3_me_state`). Every function catches panics, checks the state, its
//! pointers and lengths, and logs why it refuses a call.
//!
//! A Co-Simulation instance (and every instance of a Co-Simulation-only FMU) refuses these
//! functions as a capability it does not have, in every state but Fatal, as it did before
//! Model Exchange existed.

use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

use actccs_fmi2_spec::{Function3, MeFunction3};
use actccs_fmi_sys::fmi3::*;

use crate::api::{enter, refuse, string_arg, Call, Instantiation};
use crate::ffi::{fmi2OK, fmi2Status};
use crate::instance::{Instance, Interface, Standard};
use crate::lifecycle::LifeState;
use crate::logger::Callback;
use crate::me;
use crate::model::Model;

use super::api::{resource_folder, status};

/// Why a Co-Simulation instance of `M` refuses a Model Exchange function.
fn co_simulation_refusal<M: Model>() -> &'static str {
    if M::MODEL_EXCHANGE.is_none() {
        "not supported: Model Exchange is not declared (the FMU is Co-Simulation only)"
    } else {
        "not supported: a Model Exchange function, and this instance is a Co-Simulation one \
         (fmi3InstantiateCoSimulation)"
    }
}

/// Runs `body` for an FMI 3.0 Model Exchange function of the instance behind `instance`.
///
/// # Safety
/// `instance` as for `crate::api::enter`.
unsafe fn with_me3<M: Model>(
    instance: fmi3Instance,
    function: MeFunction3,
    body: impl FnOnce(&mut Instance<M>, &'static str) -> fmi2Status,
) -> fmi3Status {
    let name = function.name();
    // SAFETY: this function's contract.
    status(unsafe {
        enter::<M>(instance, name, Call::Me3(function), |instance| {
            if instance.interface == Interface::CoSimulation {
                return refuse(instance, name, co_simulation_refusal::<M>());
            }
            body(instance, name)
        })
    })
}

/// Writes `value` through `out`, or refuses a NULL pointer (`what` names the argument).
///
/// # Safety
/// `out` must be NULL or writable.
unsafe fn write_out<M: Model, T>(
    instance: &Instance<M>,
    function: &str,
    what: &str,
    out: *mut T,
    value: T,
) -> fmi2Status {
    if out.is_null() {
        return refuse(instance, function, &format!("{what} must not be NULL"));
    }
    // SAFETY: not NULL, writable by this function's contract.
    unsafe { out.write_unaligned(value) };
    fmi2OK
}

/// fmi3InstantiateModelExchange: NULL with the reason logged for a Co-Simulation-only FMU.
///
/// # Safety
/// Pointer arguments must be NULL or valid as FMI 3.0 defines them.
pub unsafe fn instantiate_model_exchange<M: Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateModelExchange";
    if M::MODEL_EXCHANGE.is_none() {
        // SAFETY: this function's contract.
        return unsafe {
            super::api::instantiate_other::<M>(F, instance_name, instance_environment, log_message)
        };
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let callback = Callback::Fmi3(log_message, instance_environment);
        // SAFETY: the string arguments are NULL or NUL-terminated (contract).
        let name = unsafe { string_arg(instance_name) }.map(CStr::to_owned).unwrap_or_default();
        // SAFETY: the string arguments are NULL or NUL-terminated (contract).
        let args = unsafe {
            Instantiation {
                function: F,
                name_is_null: instance_name.is_null(),
                interface_error: None,
                token_name: "instantiationToken",
                token: string_arg(instantiation_token),
                resource_location: string_arg(resource_path)
                    .map(|s| s.to_string_lossy().into_owned()),
            }
        };
        match args.new_instance::<M>(
            Standard::Fmi3,
            Interface::ModelExchange,
            callback,
            name,
            logging_on,
            resource_folder,
        ) {
            Ok(instance) => Box::into_raw(instance) as fmi3Instance,
            Err(()) => std::ptr::null_mut(),
        }
    }));
    outcome.unwrap_or(std::ptr::null_mut())
}

/// fmi3EnterEventMode: a Model Exchange instance moves from Continuous-Time Mode into Event
/// Mode; a Co-Simulation instance refuses it (hasEventMode = false).
///
/// # Safety
/// `instance` as for `crate::api::enter`.
pub unsafe fn enter_event_mode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterEventMode";
    // SAFETY: this function's contract.
    status(unsafe {
        enter::<M>(instance, F, Call::Fmi3(Function3::EnterEventMode), |instance| {
            if instance.interface == Interface::CoSimulation {
                return refuse(
                    instance,
                    F,
                    "not supported: the FMU has no Event Mode (hasEventMode = false)",
                );
            }
            instance.state = LifeState::EventMode;
            fmi2OK
        })
    })
}

/// fmi3UpdateDiscreteStates: the model's event update (`me::event_update`). Our models
/// never end a run themselves and their nominals are constants.
///
/// # Safety
/// `instance` as for `crate::api::enter`; the six outputs NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Model>(
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::UpdateDiscreteStates, |instance, function| {
            let flags = [
                discrete_states_need_update,
                terminate_simulation,
                nominals_changed,
                values_changed,
                next_event_time_defined,
            ];
            if flags.iter().any(|p| p.is_null()) || next_event_time.is_null() {
                return refuse(
                    instance,
                    function,
                    "discreteStatesNeedUpdate, terminateSimulation, \
                     nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, \
                     nextEventTimeDefined and nextEventTime must not be NULL",
                );
            }
            let update = match me::event_update(instance, function) {
                Ok(update) => update,
                Err(status) => return status,
            };
            discrete_states_need_update.write(update.again);
            terminate_simulation.write(false);
            nominals_changed.write(false);
            values_changed.write(update.states_changed);
            next_event_time_defined.write(update.next_time.is_some());
            next_event_time.write(update.next_time.unwrap_or(0.0));
            fmi2OK
        })
    }
}

/// fmi3EnterContinuousTimeMode
///
/// # Safety
/// `instance` as for `crate::api::enter`.
pub unsafe fn enter_continuous_time_mode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::EnterContinuousTimeMode, |instance, _| {
            instance.state = LifeState::ContinuousTimeMode;
            fmi2OK
        })
    }
}

/// fmi3CompletedIntegratorStep: never asks for Event Mode (`me::completed_step` says why).
///
/// # Safety
/// `instance` as for `crate::api::enter`; the flags NULL or writable.
pub unsafe fn completed_integrator_step<M: Model>(
    instance: fmi3Instance,
    _no_set_fmu_state_prior: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::CompletedIntegratorStep, |instance, function| {
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return refuse(
                    instance,
                    function,
                    "enterEventMode and terminateSimulation must not be NULL",
                );
            }
            let (event, stop) = me::completed_step(instance);
            enter_event_mode.write(event);
            terminate_simulation.write(stop);
            fmi2OK
        })
    }
}

/// fmi3SetTime
///
/// # Safety
/// `instance` as for `crate::api::enter`.
pub unsafe fn set_time<M: Model>(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::SetTime, |instance, function| {
            me::set_time_of(instance, function, time)
        })
    }
}

/// fmi3SetContinuousStates: all or nothing, every value finite.
///
/// # Safety
/// `instance` as for `crate::api::enter`; `x` NULL or `nx` readable values.
pub unsafe fn set_continuous_states<M: Model>(
    instance: fmi3Instance,
    x: *const fmi3Float64,
    nx: usize,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::SetContinuousStates, |instance, function| {
            me::set_states(instance, function, "nContinuousStates", x, nx)
        })
    }
}

/// The getters of one value per state: `value` reads state `i`'s.
///
/// # Safety
/// `instance` as for `crate::api::enter`; `out` NULL or `nx` writable values.
pub unsafe fn get_per_state<M: Model>(
    instance: fmi3Instance,
    function: MeFunction3,
    out: *mut fmi3Float64,
    nx: usize,
    value: fn(&Instance<M>, usize) -> f64,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, function, |instance, name| {
            me::write_per_state(instance, name, "nContinuousStates", out, nx, value)
        })
    }
}

/// fmi3GetContinuousStates
///
/// # Safety
/// As for [`get_per_state`].
pub unsafe fn get_continuous_states<M: Model>(
    instance: fmi3Instance,
    x: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    let f = MeFunction3::GetContinuousStates;
    // SAFETY: this function's contract.
    unsafe { get_per_state::<M>(instance, f, x, nx, me::state_value) }
}

/// fmi3GetContinuousStateDerivatives
///
/// # Safety
/// As for [`get_per_state`].
pub unsafe fn get_derivatives<M: Model>(
    instance: fmi3Instance,
    dx: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    let f = MeFunction3::GetContinuousStateDerivatives;
    // SAFETY: this function's contract.
    unsafe { get_per_state::<M>(instance, f, dx, nx, me::derivative_value) }
}

/// fmi3GetNominalsOfContinuousStates
///
/// # Safety
/// As for [`get_per_state`].
pub unsafe fn get_nominals<M: Model>(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    let f = MeFunction3::GetNominalsOfContinuousStates;
    // SAFETY: this function's contract.
    unsafe { get_per_state::<M>(instance, f, nominals, nx, me::nominal_value) }
}

/// fmi3GetEventIndicators
///
/// # Safety
/// `instance` as for `crate::api::enter`; `z` NULL or `ni` writable values.
pub unsafe fn get_event_indicators<M: Model>(
    instance: fmi3Instance,
    z: *mut fmi3Float64,
    ni: usize,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::GetEventIndicators, |instance, function| {
            me::write_indicators(instance, function, "nEventIndicators", z, ni)
        })
    }
}

/// fmi3GetNumberOfEventIndicators: fixed, since no structural parameter changes it.
///
/// # Safety
/// `instance` as for `crate::api::enter`; `n` NULL or writable.
pub unsafe fn get_number_of_event_indicators<M: Model>(
    instance: fmi3Instance,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::GetNumberOfEventIndicators, |instance, function| {
            let count = instance.indicators.len();
            write_out(instance, function, "nEventIndicators", n, count)
        })
    }
}

/// fmi3GetNumberOfContinuousStates: fixed, since no structural parameter changes it.
///
/// # Safety
/// `instance` as for `crate::api::enter`; `n` NULL or writable.
pub unsafe fn get_number_of_continuous_states<M: Model>(
    instance: fmi3Instance,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me3::<M>(instance, MeFunction3::GetNumberOfContinuousStates, |instance, function| {
            write_out(instance, function, "nContinuousStates", n, me::n_states::<M>())
        })
    }
}
