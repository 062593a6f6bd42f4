//! The FMI 2.0 Model Exchange functions (FMI 2.0.4 §3.2), generic over the model, and the
//! parts of instantiation and value access that differ for a Model Exchange instance.
//! [`crate::export_me_functions!`] exports them under their C names; like [`crate::api`], every
//! function catches panics, checks the state machine (§3.2.3, `actccs-fmi2-spec`'s
//! `me_state`), checks its pointers and lengths, and logs why it refuses a call.
//!
//! The model's continuous states live in its variables ([`crate::MeInfo::states`] names them),
//! so fmi2SetContinuousStates is a write into the values and fmi2GetDerivatives a read, after
//! [`Model::me_evaluate`] has run for whatever changed since (time, states, inputs).

use crate::api::{enter, refuse, slice, slice_mut, Call};
use crate::ffi::*;
use crate::instance::{Instance, Interface};
use crate::lifecycle::LifeState;
use crate::model::{EventUpdate, Model};
use crate::values::Value;
use actccs_fmi2_spec::MeFunction;

/// The interface fmi2Instantiate's `fmuType` asks for, and why `M` cannot be one, if it cannot.
pub(crate) fn interface_of<M: Model>(fmu_type: fmi2Type) -> (Interface, Option<String>) {
    if fmu_type == fmi2CoSimulation {
        (Interface::CoSimulation, None)
    } else if fmu_type == fmi2ModelExchange {
        let error = M::MODEL_EXCHANGE.is_none().then(|| {
            format!(
                "fmuType = {fmu_type} (fmi2ModelExchange): {} is a Co-Simulation FMU only (its \
                 modelDescription.xml has no <ModelExchange>; fmi2CoSimulation = 1)",
                M::INFO.identifier
            )
        });
        (Interface::ModelExchange, error)
    } else {
        let kinds = if M::MODEL_EXCHANGE.is_some() {
            "fmi2ModelExchange = 0 or fmi2CoSimulation = 1"
        } else {
            "a Co-Simulation FMU only: fmi2CoSimulation = 1"
        };
        (
            Interface::CoSimulation,
            Some(format!("fmuType = {fmu_type}: {} is {kinds}", M::INFO.identifier)),
        )
    }
}

/// The table rows of the (state, derivative) pairs of `M`'s [`crate::MeInfo`] (none for a
/// Co-Simulation-only FMU). The names are checked when the modelDescription is written
/// (model-description's `me_structure`), so a name not found cannot reach a built FMU.
pub(crate) fn state_rows<M: Model>() -> Vec<(usize, usize)> {
    let row = |name: &str| M::VARIABLES.iter().position(|v| v.name == name);
    M::MODEL_EXCHANGE
        .map(|me| me.states)
        .unwrap_or_default()
        .iter()
        .filter_map(|(state, derivative)| Some((row(state)?, row(derivative)?)))
        .collect()
}

/// Before a value of a Model Exchange instance is read: computes outputs, derivatives and
/// indicators again if time, states or inputs changed. `Some(status)` when that failed:
/// fmi2Discard, nothing changed (FMI 2.0 §3.2.2 lets the getters of Model Exchange discard, so
/// that the solver retries with a smaller step).
#[inline]
pub(crate) fn refresh<M: Model>(instance: &mut Instance<M>, function: &str) -> Option<fmi2Status> {
    let evaluates = matches!(
        instance.state,
        LifeState::InitializationMode | LifeState::EventMode | LifeState::ContinuousTimeMode
    );
    if instance.interface != Interface::ModelExchange || !instance.me_dirty || !evaluates {
        return None;
    }
    match instance.evaluate_me() {
        Ok(()) => None,
        Err(message) => {
            instance.logger.discard(&format!(
                "{function}: {message}; nothing changed (a smaller step may succeed)"
            ));
            Some(fmi2Discard)
        }
    }
}

/// The number of continuous states of `M`.
pub(crate) fn n_states<M: Model>() -> usize {
    M::MODEL_EXCHANGE.map_or(0, |me| me.states.len())
}

/// Refuses an array length that is not the declared one.
fn check_length<M: Model>(
    instance: &Instance<M>,
    function: &str,
    argument: &str,
    given: usize,
    declared: usize,
) -> Option<fmi2Status> {
    (given != declared).then(|| {
        refuse(
            instance,
            function,
            &format!("{argument} = {given}, but {} declares {declared}", M::INFO.identifier),
        )
    })
}

fn real_at<M: Model>(instance: &Instance<M>, row: usize) -> f64 {
    match instance.values.get(row) {
        Some(Value::Real(x)) => *x,
        _ => f64::NAN,
    }
}

/// Runs `body` for a Model Exchange function of the instance behind `c`.
///
/// # Safety
/// As for `crate::api::enter`.
unsafe fn with_me<M: Model>(
    c: fmi2Component,
    function: MeFunction,
    body: impl FnOnce(&mut Instance<M>, &'static str) -> fmi2Status,
) -> fmi2Status {
    let name = function.name();
    // SAFETY: this function's contract.
    unsafe { enter::<M>(c, name, Call::Me(function), |instance| body(instance, name)) }
}

/// fmi2EnterEventMode
///
/// # Safety
/// `c` as for `crate::api::enter`.
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, MeFunction::EnterEventMode, |instance, _| {
            instance.state = LifeState::EventMode;
            fmi2OK
        })
    }
}

/// fmi2NewDiscreteStates: the model's event update at the current time, after the model was
/// evaluated there (the indicators' signs it switches on are those at the event).
///
/// # Safety
/// `c` as for `crate::api::enter`; `info` must be NULL or point to an fmi2EventInfo.
pub unsafe fn new_discrete_states<M: Model>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, MeFunction::NewDiscreteStates, |instance, function| {
            let Some(info) = info.as_mut() else {
                return refuse(instance, function, "fmi2eventInfo must not be NULL");
            };
            let update = match event_update(instance, function) {
                Ok(update) => update,
                Err(status) => return status,
            };
            let flag = |b: bool| if b { fmi2True } else { fmi2False };
            *info = fmi2EventInfo {
                newDiscreteStatesNeeded: flag(update.again),
                terminateSimulation: fmi2False,
                nominalsOfContinuousStatesChanged: fmi2False,
                valuesOfContinuousStatesChanged: flag(update.states_changed),
                nextEventTimeDefined: flag(update.next_time.is_some()),
                nextEventTime: update.next_time.unwrap_or(0.0),
            };
            fmi2OK
        })
    }
}

/// The body of fmi2NewDiscreteStates and fmi3UpdateDiscreteStates: the model's event update
/// at the current time after the model was evaluated there, or the status the call returns.
pub(crate) fn event_update<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
) -> Result<EventUpdate, fmi2Status> {
    if let Some(status) = refresh(instance, function) {
        return Err(status);
    }
    let update = instance
        .update_events()
        .map_err(|message| crate::api::fail(instance, function, &message))?;
    // The discrete state may have changed what the outputs and derivatives are.
    instance.me_dirty = true;
    Ok(update)
}

/// What fmi2CompletedIntegratorStep and fmi3CompletedIntegratorStep answer: (enterEventMode,
/// terminateSimulation), always (false, false). A step event is for what the importer's
/// indicators and time events cannot see, such as a dynamic state selection that has become
/// numerically poor (FMI 3.0 §3.2.1); our models have none: their states are fixed ones
/// ([`crate::MeInfo::states`]), every switch is an event indicator (the end stops, the road's
/// corners) or a time event ([`crate::EventUpdate::next_time`]), and none ends a run itself
/// (docs/fmi.md, Model Exchange).
pub(crate) fn completed_step<M: Model>(_instance: &Instance<M>) -> (bool, bool) {
    (false, false)
}

/// fmi2EnterContinuousTimeMode
///
/// # Safety
/// `c` as for `crate::api::enter`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, MeFunction::EnterContinuousTimeMode, |instance, _| {
            instance.state = LifeState::ContinuousTimeMode;
            fmi2OK
        })
    }
}

/// fmi2CompletedIntegratorStep: never asks for Event Mode (`completed_step` says why).
///
/// # Safety
/// `c` as for `crate::api::enter`; the flags must be NULL or point to an fmi2Boolean each.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_set_fmu_state_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, MeFunction::CompletedIntegratorStep, |instance, function| {
            let (Some(enter), Some(terminate)) =
                (enter_event_mode.as_mut(), terminate_simulation.as_mut())
            else {
                return refuse(
                    instance,
                    function,
                    "enterEventMode and terminateSimulation must not be NULL",
                );
            };
            let flag = |b: bool| if b { fmi2True } else { fmi2False };
            let (event, stop) = completed_step(instance);
            *enter = flag(event);
            *terminate = flag(stop);
            fmi2OK
        })
    }
}

/// fmi2SetTime
///
/// # Safety
/// `c` as for `crate::api::enter`.
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, MeFunction::SetTime, |instance, function| {
            set_time_of(instance, function, time)
        })
    }
}

/// The body of fmi2SetTime and fmi3SetTime.
pub(crate) fn set_time_of<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    time: f64,
) -> fmi2Status {
    if !time.is_finite() {
        return refuse(instance, function, &format!("time = {time}: must be finite"));
    }
    instance.time = time;
    instance.me_dirty = true;
    fmi2OK
}

/// fmi2SetContinuousStates: all or nothing, every value finite.
///
/// # Safety
/// `c` as for `crate::api::enter`; `x` must be NULL or point to `nx` values.
pub unsafe fn set_continuous_states<M: Model>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, MeFunction::SetContinuousStates, |instance, function| {
            set_states(instance, function, "nx", x, nx)
        })
    }
}

/// The body of fmi2SetContinuousStates and fmi3SetContinuousStates (`argument`: the length's
/// name in the standard's signature).
///
/// # Safety
/// `x` must be NULL or point to `nx` values.
pub(crate) unsafe fn set_states<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    argument: &str,
    x: *const f64,
    nx: usize,
) -> fmi2Status {
    if let Some(status) = check_length(instance, function, argument, nx, n_states::<M>()) {
        return status;
    }
    // SAFETY: this function's contract.
    let Some(x) = (unsafe { slice(x, nx) }) else {
        return refuse(instance, function, "the states' array must not be NULL");
    };
    if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let name = M::VARIABLES[instance.me_rows[i].0].name;
        return refuse(instance, function, &format!("x[{i}] ({name}) = {v}: must be finite"));
    }
    for (i, v) in x.iter().enumerate() {
        let row = instance.me_rows[i].0;
        if let Some(slot) = instance.values.get_mut(row) {
            *slot = Value::Real(*v);
        }
    }
    instance.me_dirty = true;
    fmi2OK
}

/// Writes `nx` values, one per state, read from the instance by `value` after a refresh.
///
/// # Safety
/// `c` as for `crate::api::enter`; `out` must be NULL or point to `nx` writable values.
unsafe fn read_per_state<M: Model>(
    c: fmi2Component,
    function: MeFunction,
    out: *mut fmi2Real,
    nx: usize,
    value: impl Fn(&Instance<M>, usize) -> f64,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, function, |instance, name| {
            write_per_state(instance, name, "nx", out, nx, value)
        })
    }
}

/// The body of the getters of one value per state, of both standards (`argument`: the
/// length's name in the standard's signature).
///
/// # Safety
/// `out` must be NULL or point to `nx` writable values.
pub(crate) unsafe fn write_per_state<M: Model>(
    instance: &mut Instance<M>,
    name: &str,
    argument: &str,
    out: *mut f64,
    nx: usize,
    value: impl Fn(&Instance<M>, usize) -> f64,
) -> fmi2Status {
    if let Some(status) = check_length(instance, name, argument, nx, n_states::<M>()) {
        return status;
    }
    // SAFETY: this function's contract.
    let Some(out) = (unsafe { slice_mut(out, nx) }) else {
        return refuse(instance, name, "the output array must not be NULL");
    };
    if let Some(status) = crate::api::refresh_initial_values(instance, name) {
        return status;
    }
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = value(instance, i);
    }
    fmi2OK
}

/// The value of state `i` (fmi2GetContinuousStates, fmi3GetContinuousStates).
pub(crate) fn state_value<M: Model>(instance: &Instance<M>, i: usize) -> f64 {
    real_at(instance, instance.me_rows[i].0)
}

/// The derivative of state `i` (fmi2GetDerivatives, fmi3GetContinuousStateDerivatives).
pub(crate) fn derivative_value<M: Model>(instance: &Instance<M>, i: usize) -> f64 {
    real_at(instance, instance.me_rows[i].1)
}

/// The nominal of state `i` (fmi2/fmi3GetNominalsOfContinuousStates).
pub(crate) fn nominal_value<M: Model>(_instance: &Instance<M>, i: usize) -> f64 {
    M::MODEL_EXCHANGE.and_then(|me| me.nominals.get(i).copied()).unwrap_or(1.0)
}

/// fmi2GetContinuousStates
///
/// # Safety
/// `c` as for `crate::api::enter`; `x` must be NULL or point to `nx` writable values.
pub unsafe fn get_continuous_states<M: Model>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe { read_per_state::<M>(c, MeFunction::GetContinuousStates, x, nx, state_value) }
}

/// fmi2GetDerivatives
///
/// # Safety
/// `c` as for `crate::api::enter`; `dx` must be NULL or point to `nx` writable values.
pub unsafe fn get_derivatives<M: Model>(
    c: fmi2Component,
    dx: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe { read_per_state::<M>(c, MeFunction::GetDerivatives, dx, nx, derivative_value) }
}

/// fmi2GetNominalsOfContinuousStates
///
/// # Safety
/// `c` as for `crate::api::enter`; `x` must be NULL or point to `nx` writable values.
pub unsafe fn get_nominals<M: Model>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        read_per_state::<M>(c, MeFunction::GetNominalsOfContinuousStates, x, nx, nominal_value)
    }
}

/// fmi2GetEventIndicators
///
/// # Safety
/// `c` as for `crate::api::enter`; `z` must be NULL or point to `ni` writable values.
pub unsafe fn get_event_indicators<M: Model>(
    c: fmi2Component,
    z: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        with_me::<M>(c, MeFunction::GetEventIndicators, |instance, function| {
            write_indicators(instance, function, "ni", z, ni)
        })
    }
}

/// The body of fmi2GetEventIndicators and fmi3GetEventIndicators (`argument`: the length's
/// name in the standard's signature).
///
/// # Safety
/// `z` must be NULL or point to `ni` writable values.
pub(crate) unsafe fn write_indicators<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    argument: &str,
    z: *mut f64,
    ni: usize,
) -> fmi2Status {
    let declared = instance.indicators.len();
    if let Some(status) = check_length(instance, function, argument, ni, declared) {
        return status;
    }
    // SAFETY: this function's contract.
    let Some(z) = (unsafe { slice_mut(z, ni) }) else {
        return refuse(instance, function, "eventIndicators must not be NULL");
    };
    if let Some(status) = crate::api::refresh_initial_values(instance, function) {
        return status;
    }
    z.copy_from_slice(&instance.indicators);
    fmi2OK
}
