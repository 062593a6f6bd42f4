//! What the check groups ask of an FMU's driver, whatever its standard: FMI 2.0's
//! ([`super::driver::Target`]) and FMI 3.0's ([`super::fmi3::driver::Target3`]) each answer
//! it with their own calls, so that the lifecycle, the illegal calls and the FMU-state round
//! trips ([`super::groups`]) are written once.

use std::ffi::c_void;

use super::driver::{messages, succeeded};
use crate::import::logger::LogSink;
use crate::import::raw::RawStatus;

/// An instance and its communication point.
pub struct Driven<I> {
    pub instance: I,
    pub time: f64,
    /// How the state was reached (for the Error state: which provocation worked).
    pub how: String,
}

/// The outputs after initialization and after each step of one run.
pub struct Run {
    pub init: Vec<String>,
    pub steps: Vec<Vec<String>>,
}

/// An opaque FMU state of either standard (fmi2FMUstate, fmi3FMUState).
pub type FmuState = *mut c_void;

pub trait Driver {
    type Instance;
    /// The state machine's states (FMI 2.0 §4.2.4, FMI 3.0 §4.2).
    type State: Copy + PartialEq + 'static;
    /// The functions whose legality depends on the state.
    type Function: Copy + PartialEq;

    /// The state between steps (FMI 2.0 StepComplete, FMI 3.0 Step Mode).
    const STEPPING: Self::State;
    /// The state after an error (FMI 2.0 and FMI 3.0 alike: Error).
    const ERROR: Self::State;
    /// The states an instance is freed in by lifecycle.free.
    const FREED_IN: &'static [Self::State];
    /// The states the illegal calls are tried in (their groups are named after them).
    const TESTED: &'static [Self::State];
    /// "fmi2" or "fmi3", the prefix of the standard's function names.
    const PREFIX: &'static str;
    /// The interface the driver drives, for the findings' words.
    const INTERFACE: &'static str = "Co-Simulation";

    fn state_name(state: Self::State) -> &'static str;
    fn function_name(f: Self::Function) -> &'static str;
    /// The name of a raw status of the standard.
    fn status_name(s: RawStatus) -> String;

    fn guid(&self) -> &str;
    fn step_size(&self) -> f64;
    fn only_once(&self) -> bool;
    fn can_get_set(&self) -> bool;
    fn can_serialize(&self) -> bool;

    fn instantiate(&self) -> Result<Self::Instance, String>;
    /// A new instance in `state`, reached by legal means only; `Err` says why it cannot be.
    fn instance_in(&self, state: Self::State) -> Result<Driven<Self::Instance>, String>;
    /// The `--set` start values, again (after fmi2Reset / fmi3Reset).
    fn apply_start_values(&self, inst: &Self::Instance) -> Result<(), String>;
    /// Initialization, up to `n` steps, termination, the outputs read on the way.
    fn full_run(&self, inst: &mut Self::Instance, n: usize) -> Result<Run, String>;
    /// `n` steps from `time`, the outputs after each (fewer when the FMU ends the run).
    fn steps(
        &self,
        inst: &mut Self::Instance,
        time: &mut f64,
        n: usize,
    ) -> Result<Vec<Vec<String>>, String>;
    fn reset(&self, inst: &Self::Instance) -> RawStatus;
    /// How many steps a run takes: the default experiment, at most `cap`.
    fn run_length(&self, cap: usize) -> usize;
    /// The outputs' names, in the order [`Driver::steps`] reads them.
    fn output_names(&self) -> Vec<String>;

    /// The functions not allowed in `state` for this FMU as the checker instantiates it
    /// (fmi*FreeInstance left out: it ends the instance).
    fn illegal_in(&self, state: Self::State) -> Vec<Self::Function>;
    /// Why [`Driver::has_arguments`] leaves a function out (the report's words).
    const NOT_CALLED: &'static str = "no variable to pass (nvr = 0)";
    /// Whether `f` can be called in `state` with at least one variable (never nvr = 0).
    fn has_arguments(&self, f: Self::Function, state: Self::State) -> bool;
    /// Calls `f` on the instance in `slot` with valid arguments; its raw status.
    fn invoke(
        &self,
        slot: &mut Option<Self::Instance>,
        f: Self::Function,
        state: Self::State,
        time: f64,
    ) -> RawStatus;
    /// Whether the instance logged anything since `mark` (a log mark of [`Driver::log_mark`]).
    fn logged_since(inst: &Self::Instance, mark: u64) -> bool;
    fn log_mark(inst: &Self::Instance) -> u64;

    /// # Safety
    /// `state` is NULL or a state of this instance not yet freed (for all five below).
    unsafe fn get_state(inst: &Self::Instance, state: &mut FmuState) -> RawStatus;
    /// # Safety
    /// See [`Driver::get_state`].
    unsafe fn set_state(inst: &Self::Instance, state: FmuState) -> RawStatus;
    /// # Safety
    /// See [`Driver::get_state`].
    unsafe fn free_state(inst: &Self::Instance, state: &mut FmuState) -> RawStatus;
    /// # Safety
    /// See [`Driver::get_state`].
    unsafe fn serialize(inst: &Self::Instance, state: FmuState) -> (RawStatus, Vec<u8>);
    /// # Safety
    /// See [`Driver::get_state`].
    unsafe fn deserialize(inst: &Self::Instance, bytes: &[u8], state: &mut FmuState) -> RawStatus;
}

/// The [`Driver`] methods that only forward to the instance (its log, its FMU-state calls):
/// the FMI 2.0 `RawInstance` and the FMI 3.0 `Instance3` have them under the same names, so
/// both drivers' impls take them from here, written once. A driver whose instance wraps one
/// (Model Exchange's `MeInstance` holds a `RawInstance`) names the field: `(MeInstance<'a>, raw)`.
macro_rules! forward_to_instance {
    ($instance:ty $(, $field:ident)?) => {
        fn logged_since(inst: &$instance, mark: u64) -> bool {
            !inst$(.$field)?.log().take_since(mark).is_empty()
        }

        fn log_mark(inst: &$instance) -> u64 {
            inst$(.$field)?.log().mark()
        }

        unsafe fn get_state(
            inst: &$instance,
            state: &mut $crate::check::drive::FmuState,
        ) -> $crate::import::raw::RawStatus {
            // SAFETY: the caller's contract (NULL or a live state of this instance).
            unsafe { inst$(.$field)?.get_fmu_state(state) }
        }

        unsafe fn set_state(
            inst: &$instance,
            state: $crate::check::drive::FmuState,
        ) -> $crate::import::raw::RawStatus {
            // SAFETY: the caller's contract.
            unsafe { inst$(.$field)?.set_fmu_state(state) }
        }

        unsafe fn free_state(
            inst: &$instance,
            state: &mut $crate::check::drive::FmuState,
        ) -> $crate::import::raw::RawStatus {
            // SAFETY: the caller's contract.
            unsafe { inst$(.$field)?.free_fmu_state(state) }
        }

        unsafe fn serialize(
            inst: &$instance,
            state: $crate::check::drive::FmuState,
        ) -> ($crate::import::raw::RawStatus, Vec<u8>) {
            // SAFETY: the caller's contract.
            unsafe { inst$(.$field)?.serialize_fmu_state(state) }
        }

        unsafe fn deserialize(
            inst: &$instance,
            bytes: &[u8],
            state: &mut $crate::check::drive::FmuState,
        ) -> $crate::import::raw::RawStatus {
            // SAFETY: the caller's contract; `bytes` is a live slice.
            unsafe { inst$(.$field)?.deserialize_fmu_state(bytes, state) }
        }
    };
}
pub(crate) use forward_to_instance;

/// How one standard takes a step for [`steps`].
pub struct Stepper<'f, I> {
    /// "fmi2DoStep" or "fmi3DoStep".
    pub function: &'static str,
    pub status_name: fn(RawStatus) -> String,
    pub log: &'f dyn Fn(&I) -> &LogSink,
    /// The step from `t`: its status, and whether the FMU ended the run there (legally).
    pub step: &'f dyn Fn(&mut I, f64) -> (RawStatus, bool),
    pub read_outputs: &'f dyn Fn(&mut I) -> Result<Vec<String>, String>,
}

/// `n` steps of `h` from `time`, the outputs after each; fewer when the FMU ends the run (a
/// legal end, not a failure).
pub fn steps<I>(
    s: &Stepper<'_, I>,
    inst: &mut I,
    time: &mut f64,
    h: f64,
    n: usize,
) -> Result<Vec<Vec<String>>, String> {
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = *time;
        let mark = (s.log)(inst).mark();
        let (status, ended) = (s.step)(inst, t);
        if ended {
            (s.log)(inst).take_since(mark);
            break;
        }
        if !succeeded(status) {
            return Err(format!(
                "step {} at t = {t}: {} returned {}: {}",
                k + 1,
                s.function,
                (s.status_name)(status),
                messages(&(s.log)(inst).take_since(mark))
            ));
        }
        *time = t + h;
        out.push((s.read_outputs)(inst)?);
    }
    Ok(out)
}
