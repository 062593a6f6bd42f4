//! The FMI 3.0 entry points [`crate::export_fmu!`] exports beside FMI 2.0's: every function of
//! fmi3FunctionTypes.h, 75 in all: the 61 common ones and the 3 of Co-Simulation, which a
//! Co-Simulation FMU must export (FMI 3.0 §2.2, even where it only refuses the call), the 10 of
//! Model Exchange ([`crate::fmi3::me`]: an FMU with a Model Exchange side serves them, a
//! Co-Simulation instance refuses them), and the 1 of Scheduled Execution, which FMPy 0.3.32
//! resolves when it loads any FMI 3.0 binary and which refuses every call (no instance of that
//! interface can exist). Each is an `unsafe extern "C" fn` with its type of the header.

/// Exports the FMI 3.0 C API for `$model`; used by [`crate::export_fmu!`].
#[doc(hidden)]
#[macro_export]
macro_rules! export_fmi3_functions {
    ($model:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case, unused_variables, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use std::os::raw::c_char;
            use $crate::ffi3::*;
            use $crate::fmi3::api;
            use $crate::fmi3::me;
            use $crate::{Function3, Value, VarType};

            type M = $model;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                api::version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                loggingOn: fmi3Boolean,
                nCategories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set_debug_logging::<M>(instance, loggingOn, nCategories, categories) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::instantiate_model_exchange::<M>(instanceName, instantiationToken, resourcePath, loggingOn, instanceEnvironment, logMessage) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                eventModeUsed: fmi3Boolean,
                earlyReturnAllowed: fmi3Boolean,
                requiredIntermediateVariables: *const fmi3ValueReference,
                nRequiredIntermediateVariables: usize,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                intermediateUpdate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::instantiate_co_simulation::<M>(instanceName, instantiationToken, resourcePath, visible, loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables, nRequiredIntermediateVariables, instanceEnvironment, logMessage, intermediateUpdate) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                clockUpdate: fmi3ClockUpdateCallback,
                lockPreemption: fmi3LockPreemptionCallback,
                unlockPreemption: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::instantiate_other::<M>("fmi3InstantiateScheduledExecution", instanceName, instanceEnvironment, logMessage) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(
                instance: fmi3Instance,
            ) {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::free_instance::<M>(instance) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                toleranceDefined: fmi3Boolean,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3Boolean,
                stopTime: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::enter_initialization_mode::<M>(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::exit_initialization_mode::<M>(instance) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::enter_event_mode::<M>(instance) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::terminate::<M>(instance) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::reset::<M>(instance) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetFloat32", Function3::Get, "Float32", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get::<M, f64>(instance, "fmi3GetFloat64", VarType::Real, valueReferences, nValueReferences, values, nValues, |v| match v { Value::Real(x) => *x, _ => f64::NAN }) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetInt8", Function3::Get, "Int8", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetUInt8", Function3::Get, "UInt8", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetInt16", Function3::Get, "Int16", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetUInt16", Function3::Get, "UInt16", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get::<M, i32>(instance, "fmi3GetInt32", VarType::Integer, valueReferences, nValueReferences, values, nValues, |v| match v { Value::Integer(x) => *x, _ => 0 }) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetUInt32", Function3::Get, "UInt32", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetInt64", Function3::Get, "Int64", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetUInt64", Function3::Get, "UInt64", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                // Written as bytes 0 and 1, which are what a C bool holds.
                unsafe { api::get::<M, u8>(instance, "fmi3GetBoolean", VarType::Boolean, valueReferences, nValueReferences, values.cast(), nValues, |v| u8::from(matches!(v, Value::Boolean(true)))) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::get_string::<M>(instance, valueReferences, nValueReferences, values, nValues) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *mut usize,
                values: *mut fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3GetBinary", Function3::Get, "Binary", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetClock", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetFloat32", Function3::Set, "Float32", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set::<M, f64>(instance, "fmi3SetFloat64", VarType::Real, valueReferences, nValueReferences, values, nValues, |var, v| var.check_real(v).map_or(Ok(Value::Real(v)), Err)) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetInt8", Function3::Set, "Int8", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetUInt8", Function3::Set, "UInt8", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetInt16", Function3::Set, "Int16", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetUInt16", Function3::Set, "UInt16", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set::<M, i32>(instance, "fmi3SetInt32", VarType::Integer, valueReferences, nValueReferences, values, nValues, |var, v| var.check_integer(v).map_or(Ok(Value::Integer(v)), Err)) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetUInt32", Function3::Set, "UInt32", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetInt64", Function3::Set, "Int64", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetUInt64", Function3::Set, "UInt64", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                // Read as bytes: a C bool that is neither 0 nor 1 is still a value to take (true), not
                // undefined behaviour as a Rust bool would be.
                unsafe { api::set::<M, u8>(instance, "fmi3SetBoolean", VarType::Boolean, valueReferences, nValueReferences, values.cast(), nValues, |_, v| Ok(Value::Boolean(v != 0))) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::set::<M, fmi3String>(instance, "fmi3SetString", VarType::String, valueReferences, nValueReferences, values, nValues, |var, v| $crate::api::string_value(var, v)) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *const usize,
                values: *const fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::absent_type::<M>(instance, "fmi3SetBinary", Function3::Set, "Binary", valueReferences, nValueReferences) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3SetClock", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: fmi3Instance,
                valueReference: fmi3ValueReference,
                nDependencies: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetNumberOfVariableDependencies", None, "providesPerElementDependencies = false: the dependencies are those of the ModelStructure") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: fmi3Instance,
                dependent: fmi3ValueReference,
                elementIndicesOfDependent: *mut usize,
                independents: *mut fmi3ValueReference,
                elementIndicesOfIndependents: *mut usize,
                dependencyKinds: *mut fmi3DependencyKind,
                nDependencies: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetVariableDependencies", None, "providesPerElementDependencies = false: the dependencies are those of the ModelStructure") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::fmu_state::get::<M>(instance, FMUState) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::fmu_state::set::<M>(instance, FMUState) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::fmu_state::free::<M>(instance, FMUState) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::fmu_state::serialized_size::<M>(instance, FMUState, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::fmu_state::serialize::<M>(instance, FMUState, serializedState, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::fmu_state::deserialize::<M>(instance, serializedState, size, FMUState) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                instance: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                nUnknowns: usize,
                knowns: *const fmi3ValueReference,
                nKnowns: usize,
                seed: *const fmi3Float64,
                nSeed: usize,
                sensitivity: *mut fmi3Float64,
                nSensitivity: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetDirectionalDerivative", Some(Function3::GetDirectionalDerivative), "providesDirectionalDerivatives = false") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                instance: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                nUnknowns: usize,
                knowns: *const fmi3ValueReference,
                nKnowns: usize,
                seed: *const fmi3Float64,
                nSeed: usize,
                sensitivity: *mut fmi3Float64,
                nSensitivity: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetAdjointDerivative", Some(Function3::GetAdjointDerivative), "providesAdjointDerivatives = false") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3EnterConfigurationMode", Some(Function3::EnterConfigurationMode), "the FMU has no structural parameters (no Configuration Mode)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3ExitConfigurationMode", Some(Function3::ExitConfigurationMode), "the FMU has no structural parameters (no Configuration Mode)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *mut fmi3Float64,
                qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetIntervalDecimal", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64,
                qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetIntervalFraction", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetShiftDecimal", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetShiftFraction", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *const fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3SetIntervalDecimal", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3SetIntervalFraction", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *const fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3SetShiftDecimal", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3SetShiftFraction", None, "the FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3EvaluateDiscreteStates", None, "the FMU has no Event Mode (hasEventMode = false)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: fmi3Instance,
                discreteStatesNeedUpdate: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                nextEventTimeDefined: *mut fmi3Boolean,
                nextEventTime: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::update_discrete_states::<M>(instance, discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::enter_continuous_time_mode::<M>(instance) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: fmi3Instance,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                enterEventMode: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::completed_integrator_step::<M>(instance, noSetFMUStatePriorToCurrentPoint, enterEventMode, terminateSimulation) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(
                instance: fmi3Instance,
                time: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::set_time::<M>(instance, time) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *const fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::set_continuous_states::<M>(instance, continuousStates, nContinuousStates) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: fmi3Instance,
                derivatives: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::get_derivatives::<M>(instance, derivatives, nContinuousStates) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                instance: fmi3Instance,
                eventIndicators: *mut fmi3Float64,
                nEventIndicators: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::get_event_indicators::<M>(instance, eventIndicators, nEventIndicators) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::get_continuous_states::<M>(instance, continuousStates, nContinuousStates) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: fmi3Instance,
                nominals: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::get_nominals::<M>(instance, nominals, nContinuousStates) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                instance: fmi3Instance,
                nEventIndicators: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::get_number_of_event_indicators::<M>(instance, nEventIndicators) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                instance: fmi3Instance,
                nContinuousStates: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { me::get_number_of_continuous_states::<M>(instance, nContinuousStates) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3EnterStepMode", Some(Function3::EnterStepMode), "the FMU has no Event Mode (hasEventMode = false)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                orders: *const fmi3Int32,
                values: *mut fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3GetOutputDerivatives", Some(Function3::GetOutputDerivatives), "maxOutputDerivativeOrder = 0") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::do_step::<M>(instance, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: fmi3Instance,
                clockReference: fmi3ValueReference,
                activationTime: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, unchanged: FMI 3.0 obliges it to what
                // `api` requires of them.
                unsafe { api::unsupported::<M>(instance, "fmi3ActivateModelPartition", None, "Scheduled Execution is not declared (the FMU is Co-Simulation only)") }
            }

            // Every entry point has its type of fmi3FunctionTypes.h (actccs-fmi-sys, which
            // tests/c_layout.rs there checks against the header): a compile error otherwise.
            const _: fmi3GetVersionTYPE = fmi3GetVersion;
            const _: fmi3SetDebugLoggingTYPE = fmi3SetDebugLogging;
            const _: fmi3InstantiateModelExchangeTYPE = fmi3InstantiateModelExchange;
            const _: fmi3InstantiateCoSimulationTYPE = fmi3InstantiateCoSimulation;
            const _: fmi3InstantiateScheduledExecutionTYPE = fmi3InstantiateScheduledExecution;
            const _: fmi3FreeInstanceTYPE = fmi3FreeInstance;
            const _: fmi3EnterInitializationModeTYPE = fmi3EnterInitializationMode;
            const _: fmi3ExitInitializationModeTYPE = fmi3ExitInitializationMode;
            const _: fmi3EnterEventModeTYPE = fmi3EnterEventMode;
            const _: fmi3TerminateTYPE = fmi3Terminate;
            const _: fmi3ResetTYPE = fmi3Reset;
            const _: fmi3GetFloat32TYPE = fmi3GetFloat32;
            const _: fmi3GetFloat64TYPE = fmi3GetFloat64;
            const _: fmi3GetInt8TYPE = fmi3GetInt8;
            const _: fmi3GetUInt8TYPE = fmi3GetUInt8;
            const _: fmi3GetInt16TYPE = fmi3GetInt16;
            const _: fmi3GetUInt16TYPE = fmi3GetUInt16;
            const _: fmi3GetInt32TYPE = fmi3GetInt32;
            const _: fmi3GetUInt32TYPE = fmi3GetUInt32;
            const _: fmi3GetInt64TYPE = fmi3GetInt64;
            const _: fmi3GetUInt64TYPE = fmi3GetUInt64;
            const _: fmi3GetBooleanTYPE = fmi3GetBoolean;
            const _: fmi3GetStringTYPE = fmi3GetString;
            const _: fmi3GetBinaryTYPE = fmi3GetBinary;
            const _: fmi3GetClockTYPE = fmi3GetClock;
            const _: fmi3SetFloat32TYPE = fmi3SetFloat32;
            const _: fmi3SetFloat64TYPE = fmi3SetFloat64;
            const _: fmi3SetInt8TYPE = fmi3SetInt8;
            const _: fmi3SetUInt8TYPE = fmi3SetUInt8;
            const _: fmi3SetInt16TYPE = fmi3SetInt16;
            const _: fmi3SetUInt16TYPE = fmi3SetUInt16;
            const _: fmi3SetInt32TYPE = fmi3SetInt32;
            const _: fmi3SetUInt32TYPE = fmi3SetUInt32;
            const _: fmi3SetInt64TYPE = fmi3SetInt64;
            const _: fmi3SetUInt64TYPE = fmi3SetUInt64;
            const _: fmi3SetBooleanTYPE = fmi3SetBoolean;
            const _: fmi3SetStringTYPE = fmi3SetString;
            const _: fmi3SetBinaryTYPE = fmi3SetBinary;
            const _: fmi3SetClockTYPE = fmi3SetClock;
            const _: fmi3GetNumberOfVariableDependenciesTYPE = fmi3GetNumberOfVariableDependencies;
            const _: fmi3GetVariableDependenciesTYPE = fmi3GetVariableDependencies;
            const _: fmi3GetFMUStateTYPE = fmi3GetFMUState;
            const _: fmi3SetFMUStateTYPE = fmi3SetFMUState;
            const _: fmi3FreeFMUStateTYPE = fmi3FreeFMUState;
            const _: fmi3SerializedFMUStateSizeTYPE = fmi3SerializedFMUStateSize;
            const _: fmi3SerializeFMUStateTYPE = fmi3SerializeFMUState;
            const _: fmi3DeserializeFMUStateTYPE = fmi3DeserializeFMUState;
            const _: fmi3GetDirectionalDerivativeTYPE = fmi3GetDirectionalDerivative;
            const _: fmi3GetAdjointDerivativeTYPE = fmi3GetAdjointDerivative;
            const _: fmi3EnterConfigurationModeTYPE = fmi3EnterConfigurationMode;
            const _: fmi3ExitConfigurationModeTYPE = fmi3ExitConfigurationMode;
            const _: fmi3GetIntervalDecimalTYPE = fmi3GetIntervalDecimal;
            const _: fmi3GetIntervalFractionTYPE = fmi3GetIntervalFraction;
            const _: fmi3GetShiftDecimalTYPE = fmi3GetShiftDecimal;
            const _: fmi3GetShiftFractionTYPE = fmi3GetShiftFraction;
            const _: fmi3SetIntervalDecimalTYPE = fmi3SetIntervalDecimal;
            const _: fmi3SetIntervalFractionTYPE = fmi3SetIntervalFraction;
            const _: fmi3SetShiftDecimalTYPE = fmi3SetShiftDecimal;
            const _: fmi3SetShiftFractionTYPE = fmi3SetShiftFraction;
            const _: fmi3EvaluateDiscreteStatesTYPE = fmi3EvaluateDiscreteStates;
            const _: fmi3UpdateDiscreteStatesTYPE = fmi3UpdateDiscreteStates;
            const _: fmi3EnterContinuousTimeModeTYPE = fmi3EnterContinuousTimeMode;
            const _: fmi3CompletedIntegratorStepTYPE = fmi3CompletedIntegratorStep;
            const _: fmi3SetTimeTYPE = fmi3SetTime;
            const _: fmi3SetContinuousStatesTYPE = fmi3SetContinuousStates;
            const _: fmi3GetContinuousStateDerivativesTYPE = fmi3GetContinuousStateDerivatives;
            const _: fmi3GetEventIndicatorsTYPE = fmi3GetEventIndicators;
            const _: fmi3GetContinuousStatesTYPE = fmi3GetContinuousStates;
            const _: fmi3GetNominalsOfContinuousStatesTYPE = fmi3GetNominalsOfContinuousStates;
            const _: fmi3GetNumberOfEventIndicatorsTYPE = fmi3GetNumberOfEventIndicators;
            const _: fmi3GetNumberOfContinuousStatesTYPE = fmi3GetNumberOfContinuousStates;
            const _: fmi3EnterStepModeTYPE = fmi3EnterStepMode;
            const _: fmi3GetOutputDerivativesTYPE = fmi3GetOutputDerivatives;
            const _: fmi3DoStepTYPE = fmi3DoStep;
            const _: fmi3ActivateModelPartitionTYPE = fmi3ActivateModelPartition;
        }
    };
}

/// The names of the FMI 3.0 functions [`crate::export_fmu!`] exports, for tests that check a
/// binary's symbols: every function of fmi3FunctionTypes.h, in its order.
pub const EXPORTED_FUNCTIONS3: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
