//! The FMI 2.0 Co-Simulation functions, generic over the model. [`crate::export_fmu!`] exports
//! them under their C names. Every function catches panics (a panic must never unwind into the
//! importer), checks the state machine, checks its pointers, and logs why it refuses a call.

use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::ffi::*;
use crate::fmu_state::Snapshot;
use crate::instance::{guid_of, Instance, Interface, Standard};
use crate::lifecycle::{
    allowed, allowed3, allowed3_me, allowed_me, allowed_me3_only, allowed_me_only, LifeState,
};
use crate::logger::{log_to, Callback, Logger};
use crate::model::{Model, StepError};
use crate::uri::resource_path;
use crate::values::Value;
use crate::variables::{LogCategory, SetPhase, VarType, Variable};
use actccs_fmi2_spec::{Function, Function3, MeFunction, MeFunction3};

/// "2.0", for fmi2GetVersion.
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// "default", for fmi2GetTypesPlatform.
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// A call's row of its standard's state table: what [`enter`] checks before the call runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Call {
    Fmi2(Function),
    /// An FMI 2.0 Model Exchange function (crate::me).
    Me(MeFunction),
    Fmi3(Function3),
    /// An FMI 3.0 Model Exchange function (crate::fmi3::me): its row of the Model Exchange
    /// table on a Model Exchange instance; on a Co-Simulation one allowed by state in every
    /// state but Fatal, and refused by capability (as before Model Exchange existed).
    Me3(MeFunction3),
    /// An FMI 3.0 function without a row (clocks, Model Exchange): allowed by state in every
    /// state but Fatal, and refused by capability.
    Fmi3Unlisted,
}

impl Call {
    fn standard(self) -> Standard {
        match self {
            Call::Fmi2(_) | Call::Me(_) => Standard::Fmi2,
            Call::Fmi3(_) | Call::Me3(_) | Call::Fmi3Unlisted => Standard::Fmi3,
        }
    }

    #[inline]
    fn allowed_in(self, state: LifeState, interface: Interface) -> bool {
        match (self, interface) {
            (Call::Fmi2(f), Interface::CoSimulation) => allowed(f, state),
            (Call::Fmi2(f), Interface::ModelExchange) => allowed_me(f, state),
            (Call::Me(f), Interface::ModelExchange) => allowed_me_only(f, state),
            (Call::Me(_), Interface::CoSimulation) => false,
            (Call::Fmi3(f), Interface::CoSimulation) => allowed3(f, state),
            (Call::Fmi3(f), Interface::ModelExchange) => allowed3_me(f, state),
            (Call::Me3(f), Interface::ModelExchange) => allowed_me3_only(f, state),
            (Call::Me3(_), Interface::CoSimulation) | (Call::Fmi3Unlisted, _) => {
                state != LifeState::Fatal
            }
        }
    }
}

/// The name of `state` in the standard of `call`: FMI 3.0's StepMode is FMI 2.0's StepComplete.
fn state_name(call: Call, state: LifeState) -> &'static str {
    match call {
        Call::Fmi2(_) | Call::Me(_) => state.name(),
        Call::Fmi3(_) | Call::Me3(_) | Call::Fmi3Unlisted => state.name3(),
    }
}

/// Why `call` is refused whatever the state, if it is: a Model Exchange function on a
/// Co-Simulation instance or the reverse.
fn interface_mismatch(call: Call, interface: Interface) -> Option<&'static str> {
    match (call, interface) {
        (Call::Me(_), Interface::CoSimulation) => {
            Some("a Model Exchange function, and this instance is a Co-Simulation one")
        }
        (Call::Fmi2(f), Interface::ModelExchange)
            if f == Function::DoStep
                || f == Function::CancelStep
                || f == Function::SetRealInputDerivatives
                || f == Function::GetRealOutputDerivatives
                || f == Function::GetStatus
                || f == Function::GetRealStatus
                || f == Function::GetIntegerStatus
                || f == Function::GetBooleanStatus
                || f == Function::GetStringStatus =>
        {
            Some("a Co-Simulation function, and this instance is a Model Exchange one")
        }
        (Call::Fmi3(f), Interface::ModelExchange)
            if f == Function3::DoStep
                || f == Function3::EnterStepMode
                || f == Function3::GetOutputDerivatives =>
        {
            Some("a Co-Simulation function, and this instance is a Model Exchange one")
        }
        _ => None,
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `body` on the instance behind `c` if `call` is allowed in its state; turns a panic into
/// fmi2Fatal (and the instance into the Fatal state).
///
/// # Safety
/// `c` must be NULL or a pointer that an fmi2Instantiate (of this or any other FMU) returned and
/// that no fmi2FreeInstance has freed yet, and no other call may use the same instance at the
/// same time (FMI 2.0 §2.1.5: an instance is used by one thread at a time). A foreign or freed
/// instance whose first word happens not to be our magic number is refused; anything else (a
/// dangling pointer into unmapped memory) is undefined behaviour, as for any C function.
#[inline(always)]
unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    function: &'static str,
    call: Function,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe { enter(c, function, Call::Fmi2(call), body) }
}

/// [`with_instance`] for a call of either standard: the instance must have been made by that
/// standard's functions, and the call must be allowed in its state by that standard's table.
/// The status is FMI 2.0's; an fmi3 function converts it (the values are the same).
///
/// # Safety
/// As for [`with_instance`], with fmi3InstantiateCoSimulation for an FMI 3.0 call.
///
/// Inlined into each entry point, so that `call` is a constant there: the state check becomes
/// one load of the state table's row, and the magic number of the standard a constant.
#[inline(always)]
pub(crate) unsafe fn enter<M: Model>(
    c: *mut std::ffi::c_void,
    function: &'static str,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    let standard = call.standard();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is what the importer got from our instantiation function (or NULL /
        // foreign, which from_ptr refuses).
        let Some(instance) = (unsafe { Instance::<M>::from_ptr(c, standard) }) else {
            return fmi2Error;
        };
        if !call.allowed_in(instance.state, instance.interface) {
            if let Some(message) = interface_mismatch(call, instance.interface) {
                instance.logger.error(&format!("{function}: {message}"));
                return fmi2Error;
            }
            instance.logger.error(&format!(
                "{function}: illegal call in state {}",
                state_name(call, instance.state)
            ));
            return fmi2Error;
        }
        if instance.logger.is_enabled(LogCategory::Calls) {
            instance.logger.call(&format!("{function} at t = {}", instance.time));
        }
        body(instance)
    }));
    outcome.unwrap_or_else(|payload| {
        let message = panic_message(payload.as_ref());
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: as above; the panic left the instance memory-safe (Rust unwinding), only
            // its contents may be inconsistent, which the Fatal state makes unusable.
            if let Some(instance) = unsafe { Instance::<M>::from_ptr(c, standard) } {
                instance.state = LifeState::Fatal;
                instance.logger.fatal(&format!("{function}: internal error: {message}"));
            }
        }));
        fmi2Fatal
    })
}

/// The model failed: log, move to the Error state (FMI 2.0: after fmi2Error only reset, free
/// and getters are allowed), and return fmi2Error.
pub(crate) fn fail<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    message: &str,
) -> fmi2Status {
    instance.logger.error(&format!("{function}: {message}"));
    instance.state = LifeState::Error;
    fmi2Error
}

/// The step cannot be taken as asked but nothing changed (FMI 2.0 §4.2.3 fmi2Discard):
/// fmi2LastSuccessfulTime is the step's start. FMI 2.0 §4.2.4 would have the instance in
/// stepFailed, where only a restored FMU state lets it step again; since a refused step changed
/// nothing, the FMU is still exactly at a completed communication point, so it stays in
/// stepComplete: a master that retries a shorter step at once and one that restores an FMU state
/// first both go on (and the status getters are allowed in either state).
pub(crate) fn discard<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    message: &str,
) -> fmi2Status {
    instance.logger.discard(&format!(
        "{function}: {message}; nothing changed, the FMU is still at t = {} (a shorter step may \
         succeed)",
        instance.time
    ));
    fmi2Discard
}

/// The arguments are wrong: log and refuse, the instance stays as it was.
pub(crate) fn refuse<M: Model>(
    instance: &Instance<M>,
    function: &str,
    message: &str,
) -> fmi2Status {
    instance.logger.error(&format!("{function}: {message}"));
    fmi2Error
}

/// # Safety
/// `ptr` must be NULL or point to `n` readable elements.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: not NULL, and the caller guarantees `n` readable elements.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// `ptr` must be NULL or point to `n` writable elements.
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: not NULL, and the caller guarantees `n` writable elements.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// `ptr` must be NULL or a NUL-terminated string.
pub(crate) unsafe fn string_arg<'a>(ptr: fmi2String) -> Option<&'a CStr> {
    // SAFETY: not NULL, and the caller guarantees a NUL-terminated string.
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) })
}

// ----------------------------------------------------------------------------------------------
// Creation and destruction

/// fmi2Instantiate
///
/// # Safety
/// Pointer arguments must be NULL or valid as FMI 2.0 defines them.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    const F: &str = "fmi2Instantiate";
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // Without the callback structure there is no way to tell anyone why: refuse silently.
        // SAFETY: `functions` is NULL or points to the importer's callback structure (contract).
        let Some(functions) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut();
        };
        let callback = Callback::Fmi2(functions.logger, functions.component_environment);
        // SAFETY: the string arguments are NULL or NUL-terminated (contract).
        let name = unsafe { string_arg(instance_name) }.map(CStr::to_owned).unwrap_or_default();
        let (interface, interface_error) = crate::me::interface_of::<M>(fmu_type);
        // SAFETY: the string arguments are NULL or NUL-terminated (contract).
        let args = unsafe {
            Instantiation {
                function: F,
                name_is_null: instance_name.is_null(),
                interface_error,
                token_name: "fmuGUID",
                token: string_arg(fmu_guid),
                resource_location: string_arg(resource_location)
                    .map(|s| s.to_string_lossy().into_owned()),
            }
        };
        let resources = |uri: &str| resource_path(uri);
        match args.new_instance::<M>(
            Standard::Fmi2,
            interface,
            callback,
            name,
            logging_on != fmi2False,
            resources,
        ) {
            Ok(instance) => Box::into_raw(instance) as fmi2Component,
            Err(()) => std::ptr::null_mut(),
        }
    }));
    outcome.unwrap_or(std::ptr::null_mut())
}

/// What both standards' instantiation functions check before an instance exists.
pub(crate) struct Instantiation<'a> {
    pub function: &'static str,
    pub name_is_null: bool,
    /// Why the instance cannot be of the interface asked for, if it cannot.
    pub interface_error: Option<String>,
    /// The argument that must be this binary's GUID: "fmuGUID", "instantiationToken".
    pub token_name: &'static str,
    pub token: Option<&'a CStr>,
    /// The resource location as given: a `file:` URI (FMI 2.0) or a path (FMI 3.0).
    pub resource_location: Option<String>,
}

impl Instantiation<'_> {
    /// The new instance, or `Err` after logging why not. `resources` turns the resource location
    /// into a folder (the standards spell it differently).
    pub(crate) fn new_instance<M: Model>(
        &self,
        standard: Standard,
        interface: Interface,
        callback: Callback,
        name: CString,
        logging_on: bool,
        resources: impl Fn(&str) -> Result<std::path::PathBuf, String>,
    ) -> Result<Box<Instance<M>>, ()> {
        let function = self.function;
        let early_error = |message: &str| {
            log_to(
                callback,
                &name,
                fmi2Error,
                LogCategory::Error,
                &format!("{function}: {message}"),
            );
            Err(())
        };
        if self.name_is_null || name.as_bytes().is_empty() {
            return early_error("instanceName must be a non-empty string");
        }
        if let Some(message) = &self.interface_error {
            return early_error(message);
        }
        let expected = guid_of::<M>();
        match self.token {
            None => return early_error(&format!("{} must not be NULL", self.token_name)),
            Some(g) if g.to_bytes() != expected.as_bytes() => {
                return early_error(&format!(
                    "{} = \"{}\" does not match this binary's {expected} (modelDescription.xml of another build?)",
                    self.token_name,
                    g.to_string_lossy()
                ))
            }
            Some(_) => {}
        }
        let logger = Logger::new(callback, name, logging_on);
        // The physics needs no resource files, so a location we cannot read is worth a warning,
        // not a refusal.
        let resource_dir = match &self.resource_location {
            None => None,
            Some(location) => match resources(location) {
                Ok(path) => Some(path),
                Err(message) => {
                    logger.warning(&format!("{function}: {message}; continuing without resources"));
                    None
                }
            },
        };
        let instance = Box::new(Instance::<M>::new(standard, interface, logger, resource_dir));
        instance.logger.event(&format!("{function}: {} instance created", M::INFO.identifier));
        Ok(instance)
    }
}

/// fmi2FreeInstance
///
/// # Safety
/// `c` as for [`with_instance`]; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: this function's contract.
    unsafe { free::<M>(c, Standard::Fmi2, "fmi2FreeInstance") }
}

/// fmi2FreeInstance or fmi3FreeInstance of an instance made by `standard`'s functions.
///
/// # Safety
/// `c` as for [`enter`]; it is invalid afterwards.
pub(crate) unsafe fn free<M: Model>(c: *mut std::ffi::c_void, standard: Standard, function: &str) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is NULL, foreign or a live instance (contract); from_ptr tells them apart.
        if let Some(instance) = unsafe { Instance::<M>::from_ptr(c, standard) } {
            if instance.logger.is_enabled(LogCategory::Calls) {
                instance.logger.call(&format!("{function} at t = {}", instance.time));
            }
            instance.retire();
            // SAFETY: a live instance is a Box our fmi2Instantiate leaked, freed only here (the
            // magic is cleared first, so a second fmi2FreeInstance of it is refused).
            drop(unsafe { Box::from_raw(instance as *mut Instance<M>) });
        }
    }));
}

/// fmi2SetDebugLogging
///
/// # Safety
/// `c` as for [`with_instance`]; `categories` must be NULL or point to `n` NUL-terminated
/// strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let (function, call) = ("fmi2SetDebugLogging", Call::Fmi2(Function::SetDebugLogging));
    // SAFETY: this function's contract.
    unsafe { set_debug_logging_as::<M>(function, call, c, logging_on != fmi2False, n, categories) }
}

/// [`set_debug_logging`] for either standard.
///
/// # Safety
/// As for [`set_debug_logging`].
pub(crate) unsafe fn set_debug_logging_as<M: Model>(
    function: &'static str,
    call: Call,
    c: *mut std::ffi::c_void,
    on: bool,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        enter::<M>(c, function, call, |instance| {
            if n > 0 && categories.is_null() {
                return refuse(
                    instance,
                    function,
                    "categories must not be NULL when nCategories > 0",
                );
            }
            if n == 0 {
                instance.logger.set_all(on);
                return fmi2OK;
            }
            // All names checked before any is applied, element by element and into the list of
            // distinct categories (at most five), so a wrong nCategories costs nothing before the
            // first bad name.
            let mut parsed = Vec::<LogCategory>::new();
            for i in 0..n {
                let Some(name) = string_arg(categories.add(i).read_unaligned()) else {
                    return refuse(instance, function, "a category name is NULL");
                };
                let name = name.to_string_lossy();
                match LogCategory::from_name(&name) {
                    Some(category) if !parsed.contains(&category) => parsed.push(category),
                    Some(_) => {}
                    None => {
                        let known: Vec<_> = LogCategory::ALL.iter().map(|c| c.name()).collect();
                        return refuse(
                            instance,
                            function,
                            &format!(
                                "unknown log category \"{}\" (declared: {})",
                                crate::logger::abbreviate(&name),
                                known.join(", ")
                            ),
                        );
                    }
                }
            }
            for category in parsed {
                instance.logger.set(category, on);
            }
            fmi2OK
        })
    }
}

// ----------------------------------------------------------------------------------------------
// Initialization, termination, reset

/// fmi2SetupExperiment
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::SetupExperiment, |instance| {
            set_experiment(instance, F, start_time, stop_time_defined != fmi2False, stop_time)
        })
    }
}

/// The experiment's start and stop time (fmi2SetupExperiment, fmi3EnterInitializationMode).
pub(crate) fn set_experiment<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> fmi2Status {
    if !start_time.is_finite() {
        return refuse(instance, function, &format!("startTime = {start_time}: must be finite"));
    }
    let stop = if stop_time_defined {
        if !(stop_time.is_finite() && stop_time >= start_time) {
            return refuse(
                instance,
                function,
                &format!("stopTime = {stop_time}: must be finite and >= startTime = {start_time}"),
            );
        }
        Some(stop_time)
    } else {
        None
    };
    instance.time = start_time;
    instance.stop_time = stop;
    fmi2OK
}

/// fmi2EnterInitializationMode
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2EnterInitializationMode",
            Function::EnterInitializationMode,
            |instance| {
                instance.state = LifeState::InitializationMode;
                instance.init_dirty = true;
                fmi2OK
            },
        )
    }
}

/// fmi2ExitInitializationMode
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::ExitInitializationMode, |instance| {
            finish_initialization(instance, F)
        })
    }
}

/// The final initialization: into stepComplete (FMI 2.0) or Step Mode (FMI 3.0), or Error.
pub(crate) fn finish_initialization<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
) -> fmi2Status {
    match instance.initialize(true) {
        Ok(()) => {
            instance.state = match instance.interface {
                Interface::CoSimulation => LifeState::StepComplete,
                Interface::ModelExchange => LifeState::EventMode,
            };
            fmi2OK
        }
        Err(message) => fail(instance, function, &message),
    }
}

/// fmi2Terminate
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, "fmi2Terminate", Function::Terminate, |instance| {
            instance.state = LifeState::Terminated;
            fmi2OK
        })
    }
}

/// fmi2Reset
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, "fmi2Reset", Function::Reset, |instance| {
            instance.reset();
            fmi2OK
        })
    }
}

// ----------------------------------------------------------------------------------------------
// Getting and setting values

/// Resolves a value reference to an index of the expected type, or the message why not.
pub(crate) fn lookup<M: Model>(
    vr: fmi2ValueReference,
    expected: VarType,
) -> Result<(usize, &'static Variable), String> {
    let index = vr as usize;
    match M::VARIABLES.get(index) {
        Some(var) if var.var_type() == expected => Ok((index, var)),
        Some(var) => Err(format!(
            "value reference {vr} is {} ({}), not {}",
            var.name,
            var.var_type().name(),
            expected.name()
        )),
        None => Err(format!(
            "value reference {vr} does not exist in {} (0..{})",
            M::INFO.identifier,
            M::VARIABLES.len()
        )),
    }
}

/// The value references of a get or set call, read one at a time from the importer's array.
///
/// Never made into a slice: `nvr` is the importer's word for the length, and a wrong one (2^36)
/// must cost nothing before the first bad reference is found (issue 11), so the elements are
/// read up to that one and no memory is reserved in proportion to `nvr`.
struct References {
    vr: *const fmi2ValueReference,
    nvr: usize,
}

impl References {
    /// # Safety
    /// `vr` must be NULL or point to `nvr` readable value references.
    unsafe fn new(vr: *const fmi2ValueReference, nvr: usize) -> Option<References> {
        (nvr == 0 || !vr.is_null()).then_some(References { vr, nvr })
    }

    fn get(&self, i: usize) -> fmi2ValueReference {
        debug_assert!(i < self.nvr);
        // SAFETY: `i < nvr` and `new`'s contract: `vr` points to `nvr` elements.
        unsafe { self.vr.add(i).read_unaligned() }
    }
}

/// The table rows a get or set call names, in the order of its values: FMI 2.0's value
/// references (one row each) or FMI 3.0's (an array spans several).
pub(crate) trait RowList {
    /// Checks every reference (existence and type) before the call does anything else; the
    /// first wrong one is the message. Otherwise the number of values they stand for.
    fn check<M: Model>(&self, expected: VarType) -> Result<usize, String>;

    /// The rows, in the order of the values (after a successful [`RowList::check`]).
    fn rows(&self) -> impl Iterator<Item = usize> + '_;
}

impl RowList for References {
    fn check<M: Model>(&self, expected: VarType) -> Result<usize, String> {
        (0..self.nvr).try_for_each(|i| lookup::<M>(self.get(i), expected).map(|_| ()))?;
        Ok(self.nvr)
    }

    fn rows(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.nvr).map(|i| self.get(i) as usize)
    }
}

/// Computes the initial values first when the importer reads in initialization mode after a set.
/// Inlined into the getters: while stepping it is one comparison.
#[inline]
pub(crate) fn refresh_initial_values<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
) -> Option<fmi2Status> {
    if instance.state == LifeState::InitializationMode && instance.init_dirty {
        if let Some(refused) = compute_initial_values(instance, function) {
            return Some(refused);
        }
    }
    crate::me::refresh(instance, function)
}

/// The initialization that [`refresh_initial_values`] runs, out of the getters' line.
#[inline(never)]
fn compute_initial_values<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
) -> Option<fmi2Status> {
    match instance.initialize(false) {
        Ok(()) => None,
        Err(message) => Some(refuse(
            instance,
            function,
            &format!("cannot compute the initial values: {message}"),
        )),
    }
}

/// Reads values: `read` turns the stored value into the C value. Nothing is written to `value`
/// unless every reference is right.
///
/// # Safety
/// `c` as for [`with_instance`]; `vr` and `value` must be NULL or point to `nvr` elements.
unsafe fn get_values<M: Model, T>(
    c: fmi2Component,
    function: &'static str,
    var_type: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    read: impl Fn(&Value) -> T,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        // The four getters share one row of the state table (lifecycle's tests check it).
        with_instance::<M>(c, function, Function::GetReal, |instance| {
            let Some(refs) = References::new(vr, nvr).filter(|_| nvr == 0 || !value.is_null())
            else {
                return refuse(instance, function, "vr and value must not be NULL when nvr > 0");
            };
            read_values(instance, function, var_type, &refs, nvr, value, read)
        })
    }
}

/// The body of a getter of either standard: checks the references and that they stand for
/// `n_values` values, computes the initial values if needed, then writes the values.
///
/// # Safety
/// `value` must point to `n_values` writable elements (or be anything when `n_values` is 0).
pub(crate) unsafe fn read_values<M: Model, T>(
    instance: &mut Instance<M>,
    function: &str,
    var_type: VarType,
    refs: &impl RowList,
    n_values: usize,
    value: *mut T,
    read: impl Fn(&Value) -> T,
) -> fmi2Status {
    match refs.check::<M>(var_type) {
        Err(message) => return refuse(instance, function, &message),
        Ok(n) if n != n_values => return refuse(instance, function, &value_count(n, n_values)),
        Ok(_) => {}
    }
    if let Some(status) = refresh_initial_values(instance, function) {
        return status;
    }
    // The rows past the table that a check can let through are FMI 3.0's independent
    // variable, the time (crate::fmi3::layout::TIME), and after it a Model Exchange
    // instance's event indicators.
    let time = Value::Real(instance.time);
    for (i, index) in refs.rows().enumerate() {
        let beyond;
        let stored = match instance.values.get(index) {
            Some(stored) => stored,
            None => {
                let k = index - M::VARIABLES.len();
                beyond =
                    if k == 0 { time.clone() } else { Value::Real(instance.indicators[k - 1]) };
                &beyond
            }
        };
        // SAFETY: `i < n_values` (checked above) and the contract.
        unsafe { value.add(i).write_unaligned(read(stored)) };
    }
    fmi2OK
}

/// The message for an FMI 3.0 call whose nValues is not what its references stand for.
fn value_count(needed: usize, given: usize) -> String {
    format!("nValues = {given}, but the value references stand for {needed} values")
}

/// Writes values after checking all of them (all or nothing): existence, type, whether the
/// variable may be set now, and the value itself (`convert`).
///
/// # Safety
/// `c` as for [`with_instance`]; `vr` and `value` must be NULL or point to `nvr` elements.
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi2Component,
    row: Function,
    var_type: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: impl Fn(&Variable, T) -> Result<Value, String>,
) -> fmi2Status {
    let function = row.name();
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        // Each setter asks its own row: the four share one in Co-Simulation (lifecycle's tests
        // check it), but not in Model Exchange, where only Reals may be set between events.
        with_instance::<M>(c, function, row, |instance| {
            let Some(refs) = References::new(vr, nvr).filter(|_| nvr == 0 || !value.is_null())
            else {
                return refuse(instance, function, "vr and value must not be NULL when nvr > 0");
            };
            write_values(instance, function, var_type, &refs, nvr, value, convert)
        })
    }
}

/// The body of a setter of either standard: all or nothing, after checking the references,
/// that they stand for `n_values` values, whether each variable may be set now, and each value.
///
/// # Safety
/// `value` must point to `n_values` readable elements (or be anything when `n_values` is 0).
pub(crate) unsafe fn write_values<M: Model, T: Copy>(
    instance: &mut Instance<M>,
    function: &str,
    var_type: VarType,
    refs: &impl RowList,
    n_values: usize,
    value: *const T,
    convert: impl Fn(&Variable, T) -> Result<Value, String>,
) -> fmi2Status {
    match refs.check::<M>(var_type) {
        Err(message) => return refuse(instance, function, &message),
        Ok(n) if n != n_values => return refuse(instance, function, &value_count(n, n_values)),
        Ok(_) => {}
    }
    let phase = match instance.state {
        LifeState::Instantiated => SetPhase::Instantiated,
        LifeState::InitializationMode => SetPhase::Initialization,
        LifeState::ContinuousTimeMode => SetPhase::ContinuousTime,
        _ => SetPhase::Stepping,
    };
    // All or nothing without a buffer (this runs several times per communication step and must
    // not allocate): check every value first, then convert and write them again — `convert` is
    // a pure function of the variable and the value, so the second pass cannot fail. A
    // Value::String is built twice; Strings are set only before stepping.
    for (i, index) in refs.rows().enumerate() {
        let var = &M::VARIABLES[index];
        if !var.settable_in(phase) {
            return refuse(
                instance,
                function,
                &format!(
                    "{} ({}, {}) cannot be set in state {}",
                    var.name,
                    var.causality.name(),
                    var.variability.name(),
                    instance.state.name()
                ),
            );
        }
        // SAFETY: `i < n_values` (checked above) and the contract.
        if let Err(message) = convert(var, unsafe { value.add(i).read_unaligned() }) {
            return refuse(instance, function, &message);
        }
    }
    for (i, index) in refs.rows().enumerate() {
        // SAFETY: as above.
        let new = convert(&M::VARIABLES[index], unsafe { value.add(i).read_unaligned() })
            .expect("checked above");
        *instance.values.get_mut(index).expect("index checked above") = new;
    }
    if matches!(phase, SetPhase::Instantiated | SetPhase::Initialization) {
        instance.init_dirty = true;
    }
    instance.me_dirty = true;
    fmi2OK
}

/// fmi2GetReal
///
/// # Safety
/// See [`get_values`].
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        get_values::<M, fmi2Real>(c, "fmi2GetReal", VarType::Real, vr, nvr, value, |v| match v {
            Value::Real(x) => *x,
            _ => f64::NAN,
        })
    }
}

/// fmi2GetInteger
///
/// # Safety
/// See [`get_values`].
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        get_values::<M, fmi2Integer>(c, "fmi2GetInteger", VarType::Integer, vr, nvr, value, |v| {
            match v {
                Value::Integer(x) => *x,
                _ => 0,
            }
        })
    }
}

/// fmi2GetBoolean
///
/// # Safety
/// See [`get_values`].
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        get_values::<M, fmi2Boolean>(c, "fmi2GetBoolean", VarType::Boolean, vr, nvr, value, |v| {
            match v {
                Value::Boolean(true) => fmi2True,
                _ => fmi2False,
            }
        })
    }
}

/// fmi2GetString: the strings stay valid until the next fmi2GetString on this instance.
///
/// The C strings live in one buffer per variable (not per element of `vr`), so what this
/// reserves is bounded by the table, whatever `nvr` says; a buffer is rebuilt only when its
/// variable's value changed, so one named twice in a call hands out the same valid pointer.
///
/// # Safety
/// See [`get_values`].
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetString, |instance| {
            let Some(refs) = References::new(vr, nvr).filter(|_| nvr == 0 || !value.is_null())
            else {
                return refuse(instance, F, "vr and value must not be NULL when nvr > 0");
            };
            read_strings(instance, F, &refs, nvr, value)
        })
    }
}

/// The body of fmi2GetString and fmi3GetString (see [`get_string`]).
///
/// # Safety
/// `value` must point to `n_values` writable elements (or be anything when `n_values` is 0).
pub(crate) unsafe fn read_strings<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    refs: &impl RowList,
    n_values: usize,
    value: *mut *const c_char,
) -> fmi2Status {
    match refs.check::<M>(VarType::String) {
        Err(message) => return refuse(instance, function, &message),
        Ok(n) if n != n_values => return refuse(instance, function, &value_count(n, n_values)),
        Ok(_) => {}
    }
    if let Some(status) = refresh_initial_values(instance, function) {
        return status;
    }
    if instance.string_buffers.len() != M::VARIABLES.len() {
        instance.string_buffers = vec![CString::default(); M::VARIABLES.len()];
    }
    for (i, index) in refs.rows().enumerate() {
        let text = match instance.values.get(index) {
            Some(Value::String(s)) => s.as_str(),
            _ => "",
        };
        // Interior NULs cannot be passed in C; they are dropped.
        let buffer = &mut instance.string_buffers[index];
        if !buffer.as_bytes().iter().copied().eq(text.bytes().filter(|b| *b != 0)) {
            *buffer = CString::new(text.replace('\0', "")).unwrap_or_default();
        }
        // SAFETY: `i < n_values` (checked above) and the contract.
        unsafe { value.add(i).write_unaligned(buffer.as_ptr()) };
    }
    fmi2OK
}

/// fmi2SetReal: NaN, infinities and values outside the declared bounds are refused.
///
/// # Safety
/// See [`set_values`].
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        set_values::<M, fmi2Real>(c, Function::SetReal, VarType::Real, vr, nvr, value, |var, v| {
            match var.check_real(v) {
                None => Ok(Value::Real(v)),
                Some(message) => Err(message),
            }
        })
    }
}

/// fmi2SetInteger
///
/// # Safety
/// See [`set_values`].
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        set_values::<M, fmi2Integer>(
            c,
            Function::SetInteger,
            VarType::Integer,
            vr,
            nvr,
            value,
            |var, v| match var.check_integer(v) {
                None => Ok(Value::Integer(v)),
                Some(message) => Err(message),
            },
        )
    }
}

/// fmi2SetBoolean: any non-zero value is true (C convention).
///
/// # Safety
/// See [`set_values`].
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        set_values::<M, fmi2Boolean>(
            c,
            Function::SetBoolean,
            VarType::Boolean,
            vr,
            nvr,
            value,
            |_, v| Ok(Value::Boolean(v != fmi2False)),
        )
    }
}

/// fmi2SetString: the strings are copied; NULL and invalid UTF-8 are refused.
///
/// # Safety
/// See [`set_values`]; each string must be NULL or NUL-terminated.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `c`, `vr` and `value` are valid as this function's contract requires.
    unsafe {
        set_values::<M, fmi2String>(
            c,
            Function::SetString,
            VarType::String,
            vr,
            nvr,
            value,
            |var, v| string_value(var, v),
        )
    }
}

/// A string the importer sets, copied: NULL and invalid UTF-8 are refused.
///
/// # Safety
/// `v` must be NULL or NUL-terminated.
pub unsafe fn string_value(var: &Variable, v: *const c_char) -> Result<Value, String> {
    // SAFETY: this function's contract.
    let s = unsafe { string_arg(v) }
        .ok_or_else(|| format!("{}: the string pointer is NULL", var.name))?;
    s.to_str()
        .map(|s| Value::String(s.to_string()))
        .map_err(|_| format!("{}: the string is not valid UTF-8", var.name))
}

// ----------------------------------------------------------------------------------------------
// FMU state

/// Looks `state` up among this instance's live FMU states.
fn own_snapshot<M: Model>(instance: &Instance<M>, state: fmi2FMUstate) -> Option<&Snapshot<M>> {
    let ptr = state as *mut Snapshot<M>;
    instance.snapshots.contains(&ptr).then(|| {
        // SAFETY: only pointers we created with Box::into_raw and have not freed are in the list.
        unsafe { &*ptr }
    })
}

/// fmi2GetFMUstate: a new state, or the given one of ours overwritten.
///
/// # Safety
/// `c` as for [`with_instance`]; `state` must be NULL or point to an fmi2FMUstate.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe { get_fmu_state_as::<M>("fmi2GetFMUstate", Call::Fmi2(Function::GetFMUstate), c, state) }
}

/// [`get_fmu_state`] for either standard: `function` names the call in messages.
///
/// # Safety
/// As for [`get_fmu_state`].
pub(crate) unsafe fn get_fmu_state_as<M: Model>(
    function: &'static str,
    call: Call,
    c: *mut std::ffi::c_void,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        enter::<M>(c, function, call, |instance| {
            let Some(slot) = state.as_mut() else {
                return refuse(instance, function, "FMUstate must not be NULL");
            };
            let snapshot = Snapshot::of(instance);
            let existing = *slot as *mut Snapshot<M>;
            if !existing.is_null() {
                if !instance.snapshots.contains(&existing) {
                    return refuse(
                        instance,
                        function,
                        "*FMUstate is neither NULL nor a state of this instance",
                    );
                }
                *existing = snapshot;
            } else {
                let ptr = Box::into_raw(Box::new(snapshot));
                instance.snapshots.push(ptr);
                *slot = ptr as fmi2FMUstate;
            }
            fmi2OK
        })
    }
}

/// fmi2SetFMUstate
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe { set_fmu_state_as::<M>("fmi2SetFMUstate", Call::Fmi2(Function::SetFMUstate), c, state) }
}

/// [`set_fmu_state`] for either standard: `function` names the call in messages.
///
/// # Safety
/// As for [`set_fmu_state`].
pub(crate) unsafe fn set_fmu_state_as<M: Model>(
    function: &'static str,
    call: Call,
    c: *mut std::ffi::c_void,
    state: fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        enter::<M>(c, function, call, |instance| {
            let Some(snapshot) = own_snapshot(instance, state).cloned() else {
                return refuse(instance, function, "FMUstate is not a live state of this instance");
            };
            if let Some(message) = snapshot.misfit(instance.interface) {
                return refuse(instance, function, &message);
            }
            snapshot.restore(instance);
            fmi2OK
        })
    }
}

/// fmi2FreeFMUstate: `*state` becomes NULL; freeing NULL is allowed.
///
/// # Safety
/// `c` as for [`with_instance`]; `state` must be NULL or point to an fmi2FMUstate.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        free_fmu_state_as::<M>("fmi2FreeFMUstate", Call::Fmi2(Function::FreeFMUstate), c, state)
    }
}

/// [`free_fmu_state`] for either standard: `function` names the call in messages.
///
/// # Safety
/// As for [`free_fmu_state`].
pub(crate) unsafe fn free_fmu_state_as<M: Model>(
    function: &'static str,
    call: Call,
    c: *mut std::ffi::c_void,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        enter::<M>(c, function, call, |instance| {
            let Some(slot) = state.as_mut() else {
                return refuse(instance, function, "FMUstate must not be NULL");
            };
            if slot.is_null() {
                return fmi2OK;
            }
            let ptr = *slot as *mut Snapshot<M>;
            match instance.snapshots.iter().position(|p| *p == ptr) {
                Some(i) => {
                    instance.snapshots.swap_remove(i);
                    drop(Box::from_raw(ptr));
                    *slot = std::ptr::null_mut();
                    fmi2OK
                }
                None => refuse(instance, function, "FMUstate is not a live state of this instance"),
            }
        })
    }
}

/// fmi2SerializedFMUstateSize
///
/// # Safety
/// `c` as for [`with_instance`]; `size` must be NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        serialized_fmu_state_size_as::<M>(
            "fmi2SerializedFMUstateSize",
            Call::Fmi2(Function::SerializedFMUstateSize),
            c,
            state,
            size,
        )
    }
}

/// [`serialized_fmu_state_size`] for either standard: `function` names the call in messages.
///
/// # Safety
/// As for [`serialized_fmu_state_size`].
pub(crate) unsafe fn serialized_fmu_state_size_as<M: Model>(
    function: &'static str,
    call: Call,
    c: *mut std::ffi::c_void,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        enter::<M>(c, function, call, |instance| {
            let Some(size) = size.as_mut() else {
                return refuse(instance, function, "size must not be NULL");
            };
            let Some(snapshot) = own_snapshot(instance, state) else {
                return refuse(instance, function, "FMUstate is not a live state of this instance");
            };
            match snapshot.to_bytes() {
                Ok(bytes) => {
                    *size = bytes.len();
                    fmi2OK
                }
                Err(message) => refuse(instance, function, &message),
            }
        })
    }
}

/// fmi2SerializeFMUstate
///
/// # Safety
/// `c` as for [`with_instance`]; `bytes` must be NULL or point to `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        serialize_fmu_state_as::<M>(
            "fmi2SerializeFMUstate",
            Call::Fmi2(Function::SerializeFMUstate),
            c,
            state,
            bytes,
            size,
        )
    }
}

/// [`serialize_fmu_state`] for either standard: `function` names the call in messages.
///
/// # Safety
/// As for [`serialize_fmu_state`].
pub(crate) unsafe fn serialize_fmu_state_as<M: Model>(
    function: &'static str,
    call: Call,
    c: *mut std::ffi::c_void,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        enter::<M>(c, function, call, |instance| {
            let Some(snapshot) = own_snapshot(instance, state) else {
                return refuse(instance, function, "FMUstate is not a live state of this instance");
            };
            let data = match snapshot.to_bytes() {
                Ok(data) => data,
                Err(message) => return refuse(instance, function, &message),
            };
            if data.len() != size {
                return refuse(
                    instance,
                    function,
                    &format!(
                        "size = {size}, but the state needs {} bytes (the serialized size)",
                        data.len()
                    ),
                );
            }
            let Some(out) = slice_mut(bytes as *mut u8, size) else {
                return refuse(instance, function, "serializedState must not be NULL");
            };
            out.copy_from_slice(&data);
            fmi2OK
        })
    }
}

/// fmi2DeSerializeFMUstate: a new state of this instance, or the given one overwritten.
///
/// # Safety
/// `c` as for [`with_instance`]; `bytes` must be NULL or point to `size` readable bytes;
/// `state` NULL or writable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: this function's contract.
    unsafe {
        deserialize_fmu_state_as::<M>(
            "fmi2DeSerializeFMUstate",
            Call::Fmi2(Function::DeSerializeFMUstate),
            c,
            bytes,
            size,
            state,
        )
    }
}

/// [`deserialize_fmu_state`] for either standard: `function` names the call in messages.
///
/// # Safety
/// As for [`deserialize_fmu_state`].
pub(crate) unsafe fn deserialize_fmu_state_as<M: Model>(
    function: &'static str,
    call: Call,
    c: *mut std::ffi::c_void,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        enter::<M>(c, function, call, |instance| {
            let Some(slot) = state.as_mut() else {
                return refuse(instance, function, "FMUstate must not be NULL");
            };
            let Some(data) = slice(bytes as *const u8, size) else {
                return refuse(instance, function, "serializedState must not be NULL");
            };
            let snapshot = match Snapshot::<M>::from_bytes(data) {
                Ok(s) => s,
                Err(message) => return refuse(instance, function, &message),
            };
            let existing = *slot as *mut Snapshot<M>;
            if !existing.is_null() && instance.snapshots.contains(&existing) {
                *existing = snapshot;
            } else {
                let ptr = Box::into_raw(Box::new(snapshot));
                instance.snapshots.push(ptr);
                *slot = ptr as fmi2FMUstate;
            }
            fmi2OK
        })
    }
}

// ----------------------------------------------------------------------------------------------
// Capabilities this FMU declares as absent

/// fmi2GetDirectionalDerivative (providesDirectionalDerivative = false)
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetDirectionalDerivative, |instance| {
            refuse(instance, F, "not provided (providesDirectionalDerivative = false)")
        })
    }
}

/// fmi2SetRealInputDerivatives (canInterpolateInputs = false)
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::SetRealInputDerivatives, |instance| {
            refuse(
                instance,
                F,
                "not supported (canInterpolateInputs = false): inputs are held over a step",
            )
        })
    }
}

/// fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder = 0)
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetRealOutputDerivatives, |instance| {
            refuse(instance, F, "not supported (maxOutputDerivativeOrder = 0)")
        })
    }
}

/// fmi2CancelStep: there is never an asynchronous step to cancel.
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe { with_instance::<M>(c, "fmi2CancelStep", Function::CancelStep, |_| fmi2Error) }
}

// ----------------------------------------------------------------------------------------------
// Stepping

/// The tolerance for "the communication point matches the FMU's time": half a tick of the
/// integer-nanosecond grid our master (and libcosim) count time on, plus the spacing of f64
/// near `t` (an importer that adds steps in floating point lands within rounding of the grid).
/// Absolute, so it does not grow with time: at t = 1e7 s it is 4.2 ns, and a step 5 ms off is
/// refused, where a relative 1e-9 accepted 10 ms.
pub(crate) fn time_tolerance(t: f64) -> f64 {
    const HALF_TICK: f64 = 0.5e-9;
    let ulp = f64::from_bits(t.abs().to_bits() + 1) - t.abs();
    // The FMU's time is the importer's previous point plus h, rounded once; the importer's
    // next point is within half a spacing of the grid: 1.5 spacings at most, 2 to be safe.
    HALF_TICK + 2.0 * ulp
}

/// fmi2DoStep
///
/// # Safety
/// `c` as for [`with_instance`].
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe { with_instance::<M>(c, F, Function::DoStep, |instance| step(instance, F, current, h)) }
}

/// One communication step from `current` by `h`, of either standard: the arguments checked,
/// the model advanced, the time moved on; a refusal of the model is a discard (time unchanged).
pub(crate) fn step<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    current: f64,
    h: f64,
) -> fmi2Status {
    if !(h.is_finite() && h > 0.0) {
        return refuse(
            instance,
            function,
            &format!("communicationStepSize = {h}: must be finite and > 0"),
        );
    }
    if !current.is_finite() || (current - instance.time).abs() > time_tolerance(instance.time) {
        return refuse(
            instance,
            function,
            &format!(
                "currentCommunicationPoint = {current} does not match the FMU's time {}",
                instance.time
            ),
        );
    }
    if let Some(stop) = instance.stop_time {
        if current + h > stop + time_tolerance(stop) {
            return refuse(
                instance,
                function,
                &format!("a step from {current} by {h} passes the stop time {stop}"),
            );
        }
    }
    let status = match instance.step(current, h) {
        Ok(()) => {
            instance.time = current + h;
            fmi2OK
        }
        Err(StepError::Refused(error)) => discard(instance, function, error.message()),
        Err(StepError::Failed(error)) => fail(instance, function, error.message()),
    };
    instance.last_step_status = status;
    status
}

/// fmi2GetStatus: only fmi2DoStepStatus has a meaning here (never pending).
///
/// # Safety
/// `c` as for [`with_instance`]; `value` must be NULL or writable.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetStatus, |instance| {
            let Some(value) = value.as_mut() else {
                return refuse(instance, F, "value must not be NULL");
            };
            if kind == fmi2DoStepStatus {
                // The status of the last fmi2DoStep (never pending: steps are synchronous).
                *value = instance.last_step_status;
                fmi2OK
            } else {
                instance.logger.error(&format!("{F}: status kind {kind} is not a fmi2Status kind"));
                fmi2Discard
            }
        })
    }
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime is the current time.
///
/// # Safety
/// `c` as for [`with_instance`]; `value` must be NULL or writable.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetRealStatus, |instance| {
            let Some(value) = value.as_mut() else {
                return refuse(instance, F, "value must not be NULL");
            };
            if kind == fmi2LastSuccessfulTime {
                *value = instance.time;
                fmi2OK
            } else {
                instance
                    .logger
                    .error(&format!("{F}: status kind {kind} is not a Real status kind"));
                fmi2Discard
            }
        })
    }
}

/// fmi2GetIntegerStatus: no Integer status kind exists in FMI 2.0.
///
/// # Safety
/// `c` as for [`with_instance`]; `value` must be NULL or writable.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetIntegerStatus, |instance| {
            instance
                .logger
                .error(&format!("{F}: status kind {kind}: FMI 2.0 defines no Integer status"));
            fmi2Discard
        })
    }
}

/// fmi2GetBooleanStatus: fmi2Terminated is always false (the FMU never ends a run itself).
///
/// # Safety
/// `c` as for [`with_instance`]; `value` must be NULL or writable.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetBooleanStatus, |instance| {
            let Some(value) = value.as_mut() else {
                return refuse(instance, F, "value must not be NULL");
            };
            if kind == fmi2Terminated {
                *value = fmi2False;
                fmi2OK
            } else {
                instance
                    .logger
                    .error(&format!("{F}: status kind {kind} is not a Boolean status kind"));
                fmi2Discard
            }
        })
    }
}

/// fmi2GetStringStatus: fmi2PendingStatus has no meaning without asynchronous steps.
///
/// # Safety
/// `c` as for [`with_instance`]; `value` must be NULL or writable.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    // SAFETY: `c` and the pointer arguments are valid as this function's contract requires.
    unsafe {
        with_instance::<M>(c, F, Function::GetStringStatus, |instance| {
            instance
                .logger
                .error(&format!("{F}: status kind {kind}: no asynchronous step is pending"));
            fmi2Discard
        })
    }
}
