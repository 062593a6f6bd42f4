//! [`export_me_functions!`]: the 10 FMI 2.0 Model Exchange entry points for one model type,
//! which [`crate::export_fmu!`] exports beside the 34 of Co-Simulation.

/// Exports the FMI 2.0 Model Exchange C functions for `$model` ([`crate::me`]). Called by
/// [`crate::export_fmu!`]; not meant to be used on its own.
///
/// Every symbol is an `unsafe extern "C" fn` with the contract of the C function it implements
/// (an instance from fmi2Instantiate not yet freed, arrays of the length passed).
#[macro_export]
macro_rules! export_me_functions {
    ($model:ty) => {
        mod fmi2_me_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::ffi::*;
            use $crate::me;

            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's arguments, unchanged: FMI 2.0 obliges it to what `me`
                // requires of them.
                unsafe { me::enter_event_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: fmi2Component,
                info: *mut fmi2EventInfo,
            ) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::new_discrete_states::<M>(c, info) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::enter_continuous_time_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                no_set_prior: fmi2Boolean,
                enter_event_mode: *mut fmi2Boolean,
                terminate: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: as above.
                unsafe {
                    me::completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate)
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::set_time::<M>(c, time) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                x: *const fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::set_continuous_states::<M>(c, x, nx) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: fmi2Component,
                dx: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::get_derivatives::<M>(c, dx, nx) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                z: *mut fmi2Real,
                ni: usize,
            ) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::get_event_indicators::<M>(c, z, ni) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::get_continuous_states::<M>(c, x, nx) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: as above.
                unsafe { me::get_nominals::<M>(c, x, nx) }
            }

            // Every entry point has its type of fmi2FunctionTypes.h (actccs-fmi-sys).
            const _: fmi2EnterEventModeTYPE = fmi2EnterEventMode;
            const _: fmi2NewDiscreteStatesTYPE = fmi2NewDiscreteStates;
            const _: fmi2EnterContinuousTimeModeTYPE = fmi2EnterContinuousTimeMode;
            const _: fmi2CompletedIntegratorStepTYPE = fmi2CompletedIntegratorStep;
            const _: fmi2SetTimeTYPE = fmi2SetTime;
            const _: fmi2SetContinuousStatesTYPE = fmi2SetContinuousStates;
            const _: fmi2GetDerivativesTYPE = fmi2GetDerivatives;
            const _: fmi2GetEventIndicatorsTYPE = fmi2GetEventIndicators;
            const _: fmi2GetContinuousStatesTYPE = fmi2GetContinuousStates;
            const _: fmi2GetNominalsOfContinuousStatesTYPE = fmi2GetNominalsOfContinuousStates;
        }
    };
}

/// The names of the functions [`export_me_functions!`] exports, for tests that check a
/// binary's symbols.
pub const EXPORTED_ME_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];
