//! The FMI 3.0 Co-Simulation functions, generic over the model: the common functions and those
//! of Co-Simulation, all that FMI 3.0 requires a Co-Simulation FMU to export. They run on the
//! same instance, values and model code as FMI 2.0's ([`crate::api`], whose bodies they share)
//! and differ in their signatures, the state table (`Function3`), the value references of
//! arrays ([`super::layout`]) and what fmi3DoStep reports. Every function catches panics, checks
//! the state, its pointers, and logs why it refuses a call.
//!
//! What our FMUs declare they do not have (Event Mode, clocks, structural parameters,
//! intermediate update, directional and adjoint derivatives, output derivatives, the variable
//! types Float32, the 8-, 16- and 64-bit integers and Binary) is refused with fmi3Error and a
//! message that says so; Scheduled Execution cannot be instantiated, and its function (exported
//! because FMPy resolves it) refuses every call. Model Exchange, for an FMU that has it, is
//! [`super::me`].

use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use actccs_fmi2_spec::Function3;
use actccs_fmi_sys::fmi3::*;

use crate::api::{self, enter, refuse, string_arg, Call, Instantiation};
use crate::ffi::{fmi2Error, fmi2OK, fmi2Status};
use crate::instance::{Instance, Standard};
use crate::lifecycle::LifeState;
use crate::logger::{log_to, Callback};
use crate::model::Model;
use crate::uri::resource_path;
use crate::values::Value;
use crate::variables::{LogCategory, VarType};

use super::layout::References3;

/// The export layer's status as FMI 3.0's: the values are the same (fmi2Pending, which has
/// none, is never returned).
pub(crate) fn status(s: fmi2Status) -> fmi3Status {
    fmi3Status(s.0)
}

/// "3.0", for fmi3GetVersion.
pub fn version() -> *const c_char {
    c"3.0".as_ptr()
}

// ----------------------------------------------------------------------------------------------
// Creation and destruction

/// FMI 3.0's resourcePath is a folder's absolute path; a `file:` URI (FMI 2.0's form, which
/// some importers still pass) is accepted too.
pub(crate) fn resource_folder(location: &str) -> Result<PathBuf, String> {
    if location.starts_with("file:") {
        resource_path(location)
    } else if location.starts_with('/') || PathBuf::from(location).is_absolute() {
        Ok(PathBuf::from(location))
    } else {
        Err(format!("resourcePath \"{location}\": not an absolute path"))
    }
}

/// fmi3InstantiateCoSimulation: Event Mode and intermediate variables are refused, since the
/// modelDescription declares neither (hasEventMode = false, providesIntermediateUpdate =
/// false); early return is allowed by the importer but never used.
///
/// # Safety
/// Pointer arguments must be NULL or valid as FMI 3.0 defines them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let callback = Callback::Fmi3(log_message, instance_environment);
        // SAFETY: the string arguments are NULL or NUL-terminated (contract).
        let name = unsafe { string_arg(instance_name) }.map(CStr::to_owned).unwrap_or_default();
        let interface_error = if event_mode_used {
            Some(format!(
                "eventModeUsed = true: {} has no Event Mode (hasEventMode = false)",
                M::INFO.identifier
            ))
        } else if n_required_intermediate_variables > 0 {
            Some(format!(
                "nRequiredIntermediateVariables = {n_required_intermediate_variables}: {} \
                 provides no intermediate update (providesIntermediateUpdate = false)",
                M::INFO.identifier
            ))
        } else {
            None
        };
        // SAFETY: the string arguments are NULL or NUL-terminated (contract).
        let args = unsafe {
            Instantiation {
                function: F,
                name_is_null: instance_name.is_null(),
                interface_error,
                token_name: "instantiationToken",
                token: string_arg(instantiation_token),
                resource_location: string_arg(resource_path)
                    .map(|s| s.to_string_lossy().into_owned()),
            }
        };
        match args.new_instance::<M>(
            Standard::Fmi3,
            crate::instance::Interface::CoSimulation,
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

/// fmi3InstantiateScheduledExecution, and fmi3InstantiateModelExchange of an FMU without a
/// Model Exchange side: NULL, with the reason logged (the FMU is Co-Simulation only).
///
/// # Safety
/// `instance_name` must be NULL or NUL-terminated; `log_message` and `instance_environment`
/// the importer's pair.
pub unsafe fn instantiate_other<M: Model>(
    function: &'static str,
    instance_name: fmi3String,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or NUL-terminated (contract).
        let name = unsafe { string_arg(instance_name) }.map(CStr::to_owned).unwrap_or_default();
        log_to(
            Callback::Fmi3(log_message, instance_environment),
            &name,
            fmi2Error,
            LogCategory::Error,
            &format!(
                "{function}: {} is a Co-Simulation FMU only (the modelDescription declares no \
                 other interface)",
                M::INFO.identifier
            ),
        );
    }));
    std::ptr::null_mut()
}

/// fmi3FreeInstance
///
/// # Safety
/// `instance` as for [`crate::api::enter`]; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(instance: fmi3Instance) {
    // SAFETY: this function's contract.
    unsafe { api::free::<M>(instance, Standard::Fmi3, "fmi3FreeInstance") }
}

/// fmi3SetDebugLogging
///
/// # Safety
/// As for [`crate::api::set_debug_logging`].
pub unsafe fn set_debug_logging<M: Model>(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    let call = Call::Fmi3(Function3::SetDebugLogging);
    // SAFETY: this function's contract.
    status(unsafe {
        api::set_debug_logging_as::<M>(
            "fmi3SetDebugLogging",
            call,
            instance,
            logging_on,
            n,
            categories,
        )
    })
}

/// Runs `body` for an FMI 3.0 call of `function` (the table row `call`).
///
/// # Safety
/// `instance` as for [`crate::api::enter`].
unsafe fn with3<M: Model>(
    instance: fmi3Instance,
    function: &'static str,
    call: Function3,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi3Status {
    // SAFETY: this function's contract.
    status(unsafe { enter::<M>(instance, function, Call::Fmi3(call), body) })
}

/// A function whose capability the FMU declares absent: fmi3Error with `why` (after the state
/// check of `call`, or, for a function without a row, in every state but Fatal).
///
/// # Safety
/// `instance` as for [`crate::api::enter`].
pub unsafe fn unsupported<M: Model>(
    instance: fmi3Instance,
    function: &'static str,
    call: Option<Function3>,
    why: &'static str,
) -> fmi3Status {
    let call = call.map_or(Call::Fmi3Unlisted, Call::Fmi3);
    // SAFETY: this function's contract.
    status(unsafe {
        enter::<M>(instance, function, call, |instance| {
            refuse(instance, function, &format!("not supported: {why}"))
        })
    })
}

// ----------------------------------------------------------------------------------------------
// Initialization, termination, reset

/// fmi3EnterInitializationMode: the experiment's times (FMI 2.0's fmi2SetupExperiment) and the
/// move into Initialization Mode.
///
/// # Safety
/// `instance` as for [`crate::api::enter`].
pub unsafe fn enter_initialization_mode<M: Model>(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, F, Function3::EnterInitializationMode, |instance| {
            let s = api::set_experiment(instance, F, start_time, stop_time_defined, stop_time);
            if s == fmi2OK {
                instance.state = LifeState::InitializationMode;
                instance.init_dirty = true;
            }
            s
        })
    }
}

/// fmi3ExitInitializationMode: into Step Mode (a Co-Simulation instance: eventModeUsed is always
/// false here) or Event Mode (a Model Exchange instance, FMI 3.0 §3.2).
///
/// # Safety
/// `instance` as for [`crate::api::enter`].
pub unsafe fn exit_initialization_mode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, F, Function3::ExitInitializationMode, |instance| {
            api::finish_initialization(instance, F)
        })
    }
}

/// fmi3Terminate
///
/// # Safety
/// `instance` as for [`crate::api::enter`].
pub unsafe fn terminate<M: Model>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, "fmi3Terminate", Function3::Terminate, |instance| {
            instance.state = LifeState::Terminated;
            fmi2OK
        })
    }
}

/// fmi3Reset
///
/// # Safety
/// `instance` as for [`crate::api::enter`].
pub unsafe fn reset<M: Model>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, "fmi3Reset", Function3::Reset, |instance| {
            instance.reset();
            fmi2OK
        })
    }
}

// ----------------------------------------------------------------------------------------------
// Getting and setting values

/// A getter of one of our types: `read` turns the stored value into the C value.
///
/// # Safety
/// `instance` as for [`crate::api::enter`]; `vr` NULL or `nvr` readable references, `values`
/// NULL or `n_values` writable elements.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get<M: Model, T>(
    instance: fmi3Instance,
    function: &'static str,
    var_type: VarType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    read: impl Fn(&Value) -> T,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, function, Function3::Get, |instance| {
            let missing = n_values > 0 && values.is_null();
            with_references(instance, function, vr, nvr, missing, false, |instance, refs| {
                api::read_values(instance, function, var_type, refs, n_values, values, read)
            })
        })
    }
}

/// A setter of one of our types: `convert` checks and converts a C value.
///
/// # Safety
/// As for [`get`], with `values` readable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn set<M: Model, T: Copy>(
    instance: fmi3Instance,
    function: &'static str,
    var_type: VarType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    convert: impl Fn(&crate::Variable, T) -> Result<Value, String>,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, function, Function3::Set, |instance| {
            let missing = n_values > 0 && values.is_null();
            with_references(instance, function, vr, nvr, missing, true, |instance, refs| {
                api::write_values(instance, function, var_type, refs, n_values, values, convert)
            })
        })
    }
}

const NULL_ARRAYS: &str =
    "valueReferences and values must not be NULL when nValueReferences and nValues > 0";

/// Runs `body` on the references of a get or set call, read against the instance's FMI 3.0
/// layout (for a setter, `setting`: time is refused); refuses NULL arrays (`values_missing`:
/// the values' pointer is NULL though values are due).
///
/// # Safety
/// `vr` must be NULL or point to `nvr` readable references.
unsafe fn with_references<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values_missing: bool,
    setting: bool,
    body: impl FnOnce(&mut Instance<M>, &References3<'_>) -> fmi2Status,
) -> fmi2Status {
    // Out of the instance for the call, so that the body may change the instance (the layout
    // never changes: it is the table's).
    let extents = std::mem::take(&mut instance.extents);
    // SAFETY: this function's contract.
    let s = match unsafe { References3::new(vr, nvr, &extents, setting) } {
        Some(refs) if !values_missing => body(instance, &refs),
        _ => refuse(instance, function, NULL_ARRAYS),
    };
    instance.extents = extents;
    s
}

/// fmi3GetString: valid until the next fmi3GetString on this instance.
///
/// # Safety
/// As for [`get`].
pub unsafe fn get_string<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetString";
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, F, Function3::Get, |instance| {
            let missing = n_values > 0 && values.is_null();
            with_references(instance, F, vr, nvr, missing, false, |instance, refs| {
                api::read_strings(instance, F, refs, n_values, values)
            })
        })
    }
}

/// A getter or setter of a type none of our variables has (Float32, Int8 ... UInt64, Binary,
/// Clock): fmi3OK for no references, else fmi3Error naming the first.
///
/// # Safety
/// `instance` as for [`crate::api::enter`]; `vr` NULL or `nvr` readable references.
pub unsafe fn absent_type<M: Model>(
    instance: fmi3Instance,
    function: &'static str,
    call: Function3,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, function, call, |instance| {
            with_references(instance, function, vr, nvr, false, false, |instance, refs| match refs
                .check_absent::<M>(type_name)
            {
                Ok(()) => fmi2OK,
                Err(message) => refuse(instance, function, &message),
            })
        })
    }
}

// ----------------------------------------------------------------------------------------------
// FMU state

/// The six FMU-state functions: FMI 2.0's (`crate::api::*_as`) under their FMI 3.0 names.
pub mod fmu_state {
    use super::*;

    /// fmi3GetFMUState
    ///
    /// # Safety
    /// As for [`crate::api::get_fmu_state`].
    pub unsafe fn get<M: Model>(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
        let call = Call::Fmi3(Function3::GetFMUState);
        // SAFETY: this function's contract.
        status(unsafe { api::get_fmu_state_as::<M>("fmi3GetFMUState", call, instance, state) })
    }

    /// fmi3SetFMUState
    ///
    /// # Safety
    /// As for [`crate::api::set_fmu_state`].
    pub unsafe fn set<M: Model>(instance: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
        let call = Call::Fmi3(Function3::SetFMUState);
        // SAFETY: this function's contract.
        status(unsafe { api::set_fmu_state_as::<M>("fmi3SetFMUState", call, instance, state) })
    }

    /// fmi3FreeFMUState
    ///
    /// # Safety
    /// As for [`crate::api::free_fmu_state`].
    pub unsafe fn free<M: Model>(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
        let call = Call::Fmi3(Function3::FreeFMUState);
        // SAFETY: this function's contract.
        status(unsafe { api::free_fmu_state_as::<M>("fmi3FreeFMUState", call, instance, state) })
    }

    /// fmi3SerializedFMUStateSize
    ///
    /// # Safety
    /// As for [`crate::api::serialized_fmu_state_size`].
    pub unsafe fn serialized_size<M: Model>(
        instance: fmi3Instance,
        state: fmi3FMUState,
        size: *mut usize,
    ) -> fmi3Status {
        let call = Call::Fmi3(Function3::SerializedFMUStateSize);
        let f = "fmi3SerializedFMUStateSize";
        // SAFETY: this function's contract.
        status(unsafe { api::serialized_fmu_state_size_as::<M>(f, call, instance, state, size) })
    }

    /// fmi3SerializeFMUState
    ///
    /// # Safety
    /// As for [`crate::api::serialize_fmu_state`].
    pub unsafe fn serialize<M: Model>(
        instance: fmi3Instance,
        state: fmi3FMUState,
        bytes: *mut fmi3Byte,
        size: usize,
    ) -> fmi3Status {
        let call = Call::Fmi3(Function3::SerializeFMUState);
        let f = "fmi3SerializeFMUState";
        // SAFETY: this function's contract; a byte is a byte whatever its sign.
        status(unsafe {
            api::serialize_fmu_state_as::<M>(f, call, instance, state, bytes.cast(), size)
        })
    }

    /// fmi3DeserializeFMUState
    ///
    /// # Safety
    /// As for [`crate::api::deserialize_fmu_state`].
    pub unsafe fn deserialize<M: Model>(
        instance: fmi3Instance,
        bytes: *const fmi3Byte,
        size: usize,
        state: *mut fmi3FMUState,
    ) -> fmi3Status {
        let call = Call::Fmi3(Function3::DeserializeFMUState);
        let f = "fmi3DeserializeFMUState";
        // SAFETY: this function's contract; a byte is a byte whatever its sign.
        status(unsafe {
            api::deserialize_fmu_state_as::<M>(f, call, instance, bytes.cast(), size, state)
        })
    }
}

// ----------------------------------------------------------------------------------------------
// Stepping

/// fmi3DoStep: FMI 2.0's step, and what FMI 3.0 reports besides the status:
/// `lastSuccessfulTime` is the FMU's time after the call (the step's end, or its start when the
/// step was discarded or refused); `eventHandlingNeeded`, `terminateSimulation` and
/// `earlyReturn` are false, since our FMUs have no events, never end a run themselves and never
/// return early.
///
/// # Safety
/// `instance` as for [`crate::api::enter`]; the four output pointers NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    instance: fmi3Instance,
    current: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    // SAFETY: this function's contract.
    unsafe {
        with3::<M>(instance, F, Function3::DoStep, |instance| {
            if event_handling_needed.is_null()
                || terminate_simulation.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return refuse(
                    instance,
                    F,
                    "eventHandlingNeeded, terminateSimulation, earlyReturn and \
                     lastSuccessfulTime must not be NULL",
                );
            }
            let s = api::step(instance, F, current, h);
            event_handling_needed.write(false);
            terminate_simulation.write(false);
            early_return.write(false);
            last_successful_time.write(instance.time);
            s
        })
    }
}
