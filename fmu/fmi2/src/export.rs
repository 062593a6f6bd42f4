//! [`export_fmu!`]: the 34 FMI 2.0 Co-Simulation entry points (the 25 common functions and the
//! 9 of co-simulation, all that an importer such as FMPy resolves) for one model type, and the
//! 75 of FMI 3.0 ([`crate::fmi3::export`]).

/// Exports the FMI 2.0 Co-Simulation C API for `$model` (a type implementing [`crate::Model`]).
/// Use it once, in the cdylib crate of the FMU.
///
/// Every symbol is an `unsafe extern "C" fn`: its pointer arguments must be what FMI 2.0 says
/// (an instance from fmi2Instantiate not yet freed, arrays of the length passed, NUL-terminated
/// strings); the functions of [`crate::api`] document the same contract.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        // The FMI 3.0 functions too: one binary for both archives (crate::fmi3).
        $crate::export_fmi3_functions!($model);
        // And FMI 2.0's Model Exchange functions (crate::me): an FMU without a Model Exchange
        // side refuses fmi2ModelExchange at fmi2Instantiate, so they are never reached there.
        $crate::export_me_functions!($model);

        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::os::raw::c_char;
            use $crate::api;
            use $crate::ffi::*;

            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                api::types_platform()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
                api::version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_debug_logging::<M>(c, on, n, categories) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                fmu_type: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe {
                    api::instantiate::<M>(
                        name, fmu_type, guid, resources, functions, visible, logging_on,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tolerance_defined: fmi2Boolean,
                tolerance: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe {
                    api::setup_experiment::<M>(
                        c,
                        tolerance_defined,
                        tolerance,
                        start,
                        stop_defined,
                        stop,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknown: *const fmi2ValueReference,
                _n_unknown: usize,
                _known: *const fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_directional_derivative::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_real_input_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_real_output_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::do_step::<M>(c, t, h, no_set_prior) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::cancel_step::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_status::<M>(c, kind, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_real_status::<M>(c, kind, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_integer_status::<M>(c, kind, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_boolean_status::<M>(c, kind, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_string_status::<M>(c, kind, v) }
            }

            // Every entry point has its type of fmi2FunctionTypes.h (actccs-fmi-sys, which
            // tests/c_layout.rs there checks against the header): a compile error otherwise.
            const _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
            const _: fmi2GetVersionTYPE = fmi2GetVersion;
            const _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
            const _: fmi2InstantiateTYPE = fmi2Instantiate;
            const _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
            const _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
            const _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
            const _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
            const _: fmi2TerminateTYPE = fmi2Terminate;
            const _: fmi2ResetTYPE = fmi2Reset;
            const _: fmi2GetRealTYPE = fmi2GetReal;
            const _: fmi2GetIntegerTYPE = fmi2GetInteger;
            const _: fmi2GetBooleanTYPE = fmi2GetBoolean;
            const _: fmi2GetStringTYPE = fmi2GetString;
            const _: fmi2SetRealTYPE = fmi2SetReal;
            const _: fmi2SetIntegerTYPE = fmi2SetInteger;
            const _: fmi2SetBooleanTYPE = fmi2SetBoolean;
            const _: fmi2SetStringTYPE = fmi2SetString;
            const _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
            const _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
            const _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
            const _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
            const _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
            const _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
            const _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
            const _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
            const _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
            const _: fmi2DoStepTYPE = fmi2DoStep;
            const _: fmi2CancelStepTYPE = fmi2CancelStep;
            const _: fmi2GetStatusTYPE = fmi2GetStatus;
            const _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
            const _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
            const _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
            const _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
        }
    };
}

/// The names of the functions [`export_fmu!`] exports, for tests that check a binary's symbols.
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
