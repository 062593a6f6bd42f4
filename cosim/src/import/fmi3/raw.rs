//! The fmi3 functions of an FMI 3.0 library, loaded by path for Co-Simulation or Model
//! Exchange, and the log callback: the FFI layer under [`super::slave::Slave3`].
//!
//! What a run of the interface calls is required; the FMU-state functions are resolved when
//! exported and needed only when the description declares canGetAndSetFMUState.

use std::ffi::{c_void, CStr};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use actccs_fmi_sys::fmi3::*;
use libloading::Library;

use crate::import::error::Status;
use crate::import::logger::{LogRecord, LogSink};
use crate::import::model_description::FmiType;
use crate::import::raw::RawLoadError;

macro_rules! fmi3_functions {
    ($(#[$doc:meta])* $name:ident, $names:ident,
     required { $($field:ident = $symbol:literal : $ty:ty;)* }
     optional { $($ofield:ident = $osymbol:literal : $oty:ty;)* }) => {
        $(#[$doc])*
        /// With the types of fmi3FunctionTypes.h (`actccs-fmi-sys`).
        #[derive(Clone, Copy)]
        pub struct $name {
            $(pub $field: $ty,)*
            $(pub $ofield: Option<$oty>,)*
        }

        /// The C names of the struct's required functions.
        pub const $names: &[&str] = &[$($symbol),*];

        impl $name {
            /// # Safety
            /// The library's symbols of these names must have the declared types.
            unsafe fn resolve(library: &Library) -> Result<$name, Vec<&'static str>> {
                let mut missing = Vec::new();
                $(
                    // SAFETY: the caller's contract; used only while the Library is loaded
                    // (Loaded3 owns both).
                    let $field = unsafe { library.get::<$ty>(concat!($symbol, "\0").as_bytes()) }.ok().map(|s| *s);
                    if $field.is_none() {
                        missing.push($symbol);
                    }
                )*
                $(
                    // SAFETY: as above.
                    let $ofield = unsafe { library.get::<$oty>(concat!($osymbol, "\0").as_bytes()) }.ok().map(|s| *s);
                )*
                if !missing.is_empty() {
                    return Err(missing);
                }
                Ok($name { $($field: $field.expect("checked above"),)* $($ofield,)* })
            }
        }
    };
}

fmi3_functions! {
    /// The fmi3 functions of every interface the importer calls.
    Functions3, COMMON,
    required {
        get_version = "fmi3GetVersion": fmi3GetVersionTYPE;
        set_debug_logging = "fmi3SetDebugLogging": fmi3SetDebugLoggingTYPE;
        free_instance = "fmi3FreeInstance": fmi3FreeInstanceTYPE;
        enter_initialization_mode = "fmi3EnterInitializationMode": fmi3EnterInitializationModeTYPE;
        exit_initialization_mode = "fmi3ExitInitializationMode": fmi3ExitInitializationModeTYPE;
        terminate = "fmi3Terminate": fmi3TerminateTYPE;
        reset = "fmi3Reset": fmi3ResetTYPE;
        get_float32 = "fmi3GetFloat32": fmi3GetFloat32TYPE;
        get_float64 = "fmi3GetFloat64": fmi3GetFloat64TYPE;
        get_int8 = "fmi3GetInt8": fmi3GetInt8TYPE;
        get_uint8 = "fmi3GetUInt8": fmi3GetUInt8TYPE;
        get_int16 = "fmi3GetInt16": fmi3GetInt16TYPE;
        get_uint16 = "fmi3GetUInt16": fmi3GetUInt16TYPE;
        get_int32 = "fmi3GetInt32": fmi3GetInt32TYPE;
        get_uint32 = "fmi3GetUInt32": fmi3GetUInt32TYPE;
        get_int64 = "fmi3GetInt64": fmi3GetInt64TYPE;
        get_uint64 = "fmi3GetUInt64": fmi3GetUInt64TYPE;
        get_boolean = "fmi3GetBoolean": fmi3GetBooleanTYPE;
        get_string = "fmi3GetString": fmi3GetStringTYPE;
        get_binary = "fmi3GetBinary": fmi3GetBinaryTYPE;
        set_float32 = "fmi3SetFloat32": fmi3SetFloat32TYPE;
        set_float64 = "fmi3SetFloat64": fmi3SetFloat64TYPE;
        set_int8 = "fmi3SetInt8": fmi3SetInt8TYPE;
        set_uint8 = "fmi3SetUInt8": fmi3SetUInt8TYPE;
        set_int16 = "fmi3SetInt16": fmi3SetInt16TYPE;
        set_uint16 = "fmi3SetUInt16": fmi3SetUInt16TYPE;
        set_int32 = "fmi3SetInt32": fmi3SetInt32TYPE;
        set_uint32 = "fmi3SetUInt32": fmi3SetUInt32TYPE;
        set_int64 = "fmi3SetInt64": fmi3SetInt64TYPE;
        set_uint64 = "fmi3SetUInt64": fmi3SetUInt64TYPE;
        set_boolean = "fmi3SetBoolean": fmi3SetBooleanTYPE;
        set_string = "fmi3SetString": fmi3SetStringTYPE;
        set_binary = "fmi3SetBinary": fmi3SetBinaryTYPE;
    }
    optional {
        get_fmu_state = "fmi3GetFMUState": fmi3GetFMUStateTYPE;
        set_fmu_state = "fmi3SetFMUState": fmi3SetFMUStateTYPE;
        free_fmu_state = "fmi3FreeFMUState": fmi3FreeFMUStateTYPE;
        serialized_fmu_state_size = "fmi3SerializedFMUStateSize": fmi3SerializedFMUStateSizeTYPE;
        serialize_fmu_state = "fmi3SerializeFMUState": fmi3SerializeFMUStateTYPE;
        deserialize_fmu_state = "fmi3DeserializeFMUState": fmi3DeserializeFMUStateTYPE;
    }
}

fmi3_functions! {
    /// The fmi3 functions of Co-Simulation the importer calls.
    CoSimulationFunctions3, CO_SIMULATION,
    required {
        instantiate = "fmi3InstantiateCoSimulation": fmi3InstantiateCoSimulationTYPE;
        do_step = "fmi3DoStep": fmi3DoStepTYPE;
    }
    optional {}
}

fmi3_functions! {
    /// The fmi3 functions of Model Exchange the importer calls
    /// (`crate::model_exchange::functions3`).
    ModelExchangeFunctions3, MODEL_EXCHANGE,
    required {
        instantiate = "fmi3InstantiateModelExchange": fmi3InstantiateModelExchangeTYPE;
        enter_event_mode = "fmi3EnterEventMode": fmi3EnterEventModeTYPE;
        update_discrete_states = "fmi3UpdateDiscreteStates": fmi3UpdateDiscreteStatesTYPE;
        enter_continuous_time_mode = "fmi3EnterContinuousTimeMode": fmi3EnterContinuousTimeModeTYPE;
        completed_integrator_step = "fmi3CompletedIntegratorStep": fmi3CompletedIntegratorStepTYPE;
        set_time = "fmi3SetTime": fmi3SetTimeTYPE;
        set_continuous_states = "fmi3SetContinuousStates": fmi3SetContinuousStatesTYPE;
        get_continuous_states = "fmi3GetContinuousStates": fmi3GetContinuousStatesTYPE;
        get_continuous_state_derivatives = "fmi3GetContinuousStateDerivatives": fmi3GetContinuousStateDerivativesTYPE;
        get_event_indicators = "fmi3GetEventIndicators": fmi3GetEventIndicatorsTYPE;
        get_nominals_of_continuous_states = "fmi3GetNominalsOfContinuousStates": fmi3GetNominalsOfContinuousStatesTYPE;
    }
    optional {}
}

/// The functions of the interface a library is loaded for.
#[derive(Clone, Copy)]
pub enum InterfaceFunctions3 {
    CoSimulation(CoSimulationFunctions3),
    ModelExchange(ModelExchangeFunctions3),
}

/// A loaded FMI 3.0 library: instances share it, so it is unloaded after all are freed.
pub struct Loaded3 {
    pub functions: Functions3,
    pub interface: InterfaceFunctions3,
    _library: Library,
}

impl Loaded3 {
    /// Loads the library at `path` and resolves the functions of Co-Simulation.
    pub fn load(path: &Path) -> Result<Loaded3, RawLoadError> {
        Loaded3::load_as(path, FmiType::CoSimulation)
    }

    /// Loads the library at `path` and resolves the functions of `interface` (all missing
    /// ones named in the error).
    pub fn load_as(path: &Path, interface: FmiType) -> Result<Loaded3, RawLoadError> {
        // SAFETY: loading an FMU's binary runs its code, which is what importing means; as for
        // FMI 2.0 (raw.rs), RTLD_LOCAL, with libpython made global first where needed.
        let library = unsafe { crate::import::libpython::load(path) }.map_err(|e| {
            let e = e.to_string();
            match crate::import::libpython::hint(&e) {
                Some(hint) => RawLoadError::Load(format!("{e}: {hint}")),
                None => RawLoadError::Load(e),
            }
        })?;
        // SAFETY: the types are those of fmi3FunctionTypes.h (actccs-fmi-sys).
        let functions = unsafe { Functions3::resolve(&library) };
        let interface = match interface {
            // SAFETY: as above.
            FmiType::CoSimulation => unsafe { CoSimulationFunctions3::resolve(&library) }
                .map(InterfaceFunctions3::CoSimulation),
            // SAFETY: as above.
            FmiType::ModelExchange => unsafe { ModelExchangeFunctions3::resolve(&library) }
                .map(InterfaceFunctions3::ModelExchange),
        };
        match (functions, interface) {
            (Ok(functions), Ok(interface)) => {
                Ok(Loaded3 { functions, interface, _library: library })
            }
            (functions, interface) => {
                let mut missing = functions.err().unwrap_or_default();
                missing.extend(interface.err().unwrap_or_default());
                Err(RawLoadError::Missing(missing))
            }
        }
    }

    /// The Co-Simulation functions (None for a library loaded as Model Exchange).
    pub fn co_simulation(&self) -> Option<&CoSimulationFunctions3> {
        match &self.interface {
            InterfaceFunctions3::CoSimulation(f) => Some(f),
            InterfaceFunctions3::ModelExchange(_) => None,
        }
    }

    /// The Model Exchange functions (None for a library loaded as Co-Simulation).
    pub fn model_exchange(&self) -> Option<&ModelExchangeFunctions3> {
        match &self.interface {
            InterfaceFunctions3::ModelExchange(f) => Some(f),
            InterfaceFunctions3::CoSimulation(_) => None,
        }
    }

    /// fmi3GetVersion ("" for NULL).
    pub fn version(&self) -> String {
        // SAFETY: no argument; NULL or a string that lives while the library is loaded, copied
        // now.
        unsafe { c_string((self.functions.get_version)()) }
    }
}

/// What the FMU's log callback writes to: the instance's log and its name (FMI 3.0's callback
/// does not pass the name). Boxed by the Slave; its address is the instanceEnvironment.
#[derive(Debug, Default)]
pub struct Environment {
    pub log: LogSink,
    pub instance: String,
}

/// The status of a raw fmi3Status (FMI 3.0 has no Pending: 5 and up are out of range, Fatal).
pub fn status(raw: fmi3Status) -> Status {
    if (0..=4).contains(&raw.0) {
        Status::from_raw(raw.0)
    } else {
        Status::Fatal
    }
}

/// The fmi3LogMessageCallback of every instance. Never panics across the boundary.
///
/// # Safety
/// `env` is null or the `*const Environment` a Slave3 passed as instanceEnvironment, still
/// alive; the strings are null or NUL-terminated and valid for the call.
pub unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    raw: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: a non-null env is the Environment boxed in the Slave3 that passed it to
        // fmi3InstantiateCoSimulation; the box lives until after fmi3FreeInstance returns.
        let env = unsafe { &*(env as *const Environment) };
        env.log.push(LogRecord {
            instance: env.instance.clone(),
            status: status(raw),
            // SAFETY: null or NUL-terminated and valid for the call (this function's contract).
            category: unsafe { c_string(category) },
            // SAFETY: as above.
            message: unsafe { c_string(message) },
            time: None,
        });
    }));
}

/// Lossy copy of a C string; null is "".
///
/// # Safety
/// `s` is null or NUL-terminated and valid for the call.
pub unsafe fn c_string(s: *const c_char) -> String {
    if s.is_null() {
        String::new()
    } else {
        // SAFETY: the caller's contract.
        unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
    }
}

/// The instance environment pointer of a boxed Environment.
pub fn environment_ptr(env: &Environment) -> *mut c_void {
    env as *const Environment as *mut c_void
}
