//! The checker's escape hatch to an FMI 3.0 library, as [`crate::import::raw`] is for FMI
//! 2.0: every call as the FMU answers it (the raw status), with any arguments, in any state,
//! and every function of the state table, also the ones the importer never calls (resolved
//! here when the library exports them).

use std::ffi::{c_char, CString};
use std::path::Path;

use actccs_fmi_sys::fmi3::*;
use libloading::Library;

use crate::import::fmi3::raw::{
    environment_ptr, log_message, CoSimulationFunctions3, Environment, Loaded3, COMMON,
    CO_SIMULATION,
};
use crate::import::logger::{LogRecord, LogSink};
use crate::import::raw::{RawLoadError, RawStatus};

/// How many fmi3 functions a Co-Simulation run needs (binary.symbols).
pub const REQUIRED_COUNT: usize = COMMON.len() + CO_SIMULATION.len();

/// The functions of the state table the importer does not load; None where not exported.
struct Extra3 {
    enter_event_mode: Option<fmi3EnterEventModeTYPE>,
    enter_step_mode: Option<fmi3EnterStepModeTYPE>,
    enter_configuration_mode: Option<fmi3EnterConfigurationModeTYPE>,
    exit_configuration_mode: Option<fmi3ExitConfigurationModeTYPE>,
    get_directional_derivative: Option<fmi3GetDirectionalDerivativeTYPE>,
    get_adjoint_derivative: Option<fmi3GetAdjointDerivativeTYPE>,
    get_output_derivatives: Option<fmi3GetOutputDerivativesTYPE>,
}

/// A loaded FMI 3.0 library.
pub struct Library3 {
    pub loaded: Loaded3,
    co_simulation: CoSimulationFunctions3,
    extra: Extra3,
    // Second handle to the same library (dlopen counts): keeps `extra` valid.
    _handle: Library,
}

impl Library3 {
    pub fn load(path: &Path) -> Result<Library3, RawLoadError> {
        let loaded = Loaded3::load(path)?;
        // Loaded3::load resolves the Co-Simulation functions or fails.
        let co_simulation =
            *loaded.co_simulation().ok_or_else(|| RawLoadError::Missing(CO_SIMULATION.to_vec()))?;
        // SAFETY: the library is already loaded (Loaded3 above): this only takes a second
        // reference to it; its initializers ran then.
        let handle =
            unsafe { Library::new(path) }.map_err(|e| RawLoadError::Load(e.to_string()))?;
        macro_rules! optional {
            ($name:literal, $ty:ty) => {
                // SAFETY: the symbol of this name has this type (fmi3FunctionTypes.h); used only
                // while `_handle` keeps the library loaded.
                unsafe { handle.get::<$ty>(concat!($name, "\0").as_bytes()) }.ok().map(|s| *s)
            };
        }
        let extra = Extra3 {
            enter_event_mode: optional!("fmi3EnterEventMode", fmi3EnterEventModeTYPE),
            enter_step_mode: optional!("fmi3EnterStepMode", fmi3EnterStepModeTYPE),
            enter_configuration_mode: optional!(
                "fmi3EnterConfigurationMode",
                fmi3EnterConfigurationModeTYPE
            ),
            exit_configuration_mode: optional!(
                "fmi3ExitConfigurationMode",
                fmi3ExitConfigurationModeTYPE
            ),
            get_directional_derivative: optional!(
                "fmi3GetDirectionalDerivative",
                fmi3GetDirectionalDerivativeTYPE
            ),
            get_adjoint_derivative: optional!(
                "fmi3GetAdjointDerivative",
                fmi3GetAdjointDerivativeTYPE
            ),
            get_output_derivatives: optional!(
                "fmi3GetOutputDerivatives",
                fmi3GetOutputDerivativesTYPE
            ),
        };
        Ok(Library3 { loaded, co_simulation, extra, _handle: handle })
    }

    pub fn version(&self) -> String {
        self.loaded.version()
    }

    /// fmi3InstantiateCoSimulation (visible false, logging on, eventModeUsed and
    /// earlyReturnAllowed false); on NULL what the FMU logged.
    pub fn instantiate(
        &self,
        name: &str,
        token: &str,
        resource_path: &str,
    ) -> Result<Instance3<'_>, Vec<LogRecord>> {
        let refused = |m: &str| {
            vec![LogRecord {
                instance: name.into(),
                status: crate::import::error::Status::Error,
                category: "checker".into(),
                message: m.into(),
                time: None,
            }]
        };
        let (Ok(n), Ok(t), Ok(r)) =
            (CString::new(name), CString::new(token), CString::new(resource_path))
        else {
            return Err(refused("a NUL character in the name, token or resource path"));
        };
        let env = Box::new(Environment { log: LogSink::default(), instance: name.to_string() });
        // SAFETY: NUL-terminated strings that outlive the call; the environment is the boxed
        // Environment log_message expects, kept by the Instance3 until after fmi3FreeInstance.
        let instance = unsafe {
            (self.co_simulation.instantiate)(
                n.as_ptr(),
                t.as_ptr(),
                r.as_ptr(),
                false,
                true,
                false,
                false,
                std::ptr::null(),
                0,
                environment_ptr(&env),
                Some(log_message),
                None,
            )
        };
        if instance.is_null() {
            return Err(env.log.take_all());
        }
        Ok(Instance3 { library: self, instance, env })
    }
}

/// One FMI 3.0 instance, freed on drop.
pub struct Instance3<'a> {
    library: &'a Library3,
    instance: fmi3Instance,
    env: Box<Environment>,
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once; the environment box outlives the call.
        unsafe { (self.library.loaded.functions.free_instance)(self.instance) }
    }
}

/// The status of a call that the library does not export: fmi3Error, as a refusal.
const NOT_EXPORTED: RawStatus = 3;

/// Values of one FMI 3.0 type as the checker passes them: floats by their bits, the others as
/// written in modelDescription.xml.
pub type Values = Vec<String>;

macro_rules! numbers {
    ($get:ident, $set:ident, $t:ty, $show:expr) => {
        (
            |inst: &Instance3<'_>, vrs: &[u32], n: usize| -> (RawStatus, Values) {
                let mut buf = vec![<$t>::default(); n];
                let f = inst.library.loaded.functions.$get;
                // SAFETY: a live instance; `vrs` and `buf` hold what their lengths say.
                let s = unsafe { f(inst.instance, vrs.as_ptr(), vrs.len(), buf.as_mut_ptr(), n) };
                (s.0, buf.iter().map($show).collect())
            },
            |inst: &Instance3<'_>, vrs: &[u32], values: &[String]| -> Option<RawStatus> {
                let buf: Vec<$t> =
                    values.iter().map(|v| v.trim().parse::<$t>().ok()).collect::<Option<_>>()?;
                let f = inst.library.loaded.functions.$set;
                let (inst, n) = (inst.instance, buf.len());
                // SAFETY: a live instance; `vrs` and `buf` hold what their lengths say.
                let s = unsafe { f(inst, vrs.as_ptr(), vrs.len(), buf.as_ptr(), n) };
                Some(s.0)
            },
        )
    };
}

type Getter = fn(&Instance3<'_>, &[u32], usize) -> (RawStatus, Values);
type Setter = fn(&Instance3<'_>, &[u32], &[String]) -> Option<RawStatus>;

/// The getter and setter of a numeric FMI 3.0 type (Enumeration: Int64's, §2.2.6).
fn numeric(kind: &str) -> Option<(Getter, Setter)> {
    Some(match kind {
        "Float64" => {
            numbers!(get_float64, set_float64, f64, |x: &f64| format!("{:016x}", x.to_bits()))
        }
        "Float32" => {
            numbers!(get_float32, set_float32, f32, |x: &f32| format!("{:08x}", x.to_bits()))
        }
        "Int8" => numbers!(get_int8, set_int8, i8, |x: &i8| x.to_string()),
        "UInt8" => numbers!(get_uint8, set_uint8, u8, |x: &u8| x.to_string()),
        "Int16" => numbers!(get_int16, set_int16, i16, |x: &i16| x.to_string()),
        "UInt16" => numbers!(get_uint16, set_uint16, u16, |x: &u16| x.to_string()),
        "Int32" => numbers!(get_int32, set_int32, i32, |x: &i32| x.to_string()),
        "UInt32" => numbers!(get_uint32, set_uint32, u32, |x: &u32| x.to_string()),
        "Int64" | "Enumeration" => numbers!(get_int64, set_int64, i64, |x: &i64| x.to_string()),
        "UInt64" => numbers!(get_uint64, set_uint64, u64, |x: &u64| x.to_string()),
        _ => return None,
    })
}

impl Instance3<'_> {
    pub fn log(&self) -> &LogSink {
        &self.env.log
    }

    pub fn set_debug_logging(&self, on: bool) -> RawStatus {
        // SAFETY: a live instance; no categories (all).
        unsafe {
            (self.library.loaded.functions.set_debug_logging)(
                self.instance,
                on,
                0,
                std::ptr::null(),
            )
        }
        .0
    }

    pub fn enter_initialization_mode(&self, start: f64, stop: Option<f64>) -> RawStatus {
        let f = self.library.loaded.functions.enter_initialization_mode;
        // SAFETY: a live instance; scalars only.
        unsafe { f(self.instance, false, 0.0, start, stop.is_some(), stop.unwrap_or(0.0)) }.0
    }

    pub fn exit_initialization_mode(&self) -> RawStatus {
        // SAFETY: a live instance.
        unsafe { (self.library.loaded.functions.exit_initialization_mode)(self.instance) }.0
    }

    pub fn terminate(&self) -> RawStatus {
        // SAFETY: a live instance.
        unsafe { (self.library.loaded.functions.terminate)(self.instance) }.0
    }

    pub fn reset(&self) -> RawStatus {
        // SAFETY: a live instance.
        unsafe { (self.library.loaded.functions.reset)(self.instance) }.0
    }

    /// fmi3DoStep (noSetFMUStatePriorToCurrentPoint false): the status and terminateSimulation.
    pub fn do_step(&self, t: f64, h: f64) -> (RawStatus, bool) {
        let (mut event, mut terminate, mut early) = (0u8, 0u8, 0u8);
        let mut last = f64::NAN;
        // SAFETY: a live instance; each out-parameter is a writable local of C bool's size (one
        // byte, read as a byte) or a double.
        let s = unsafe {
            (self.library.co_simulation.do_step)(
                self.instance,
                t,
                h,
                false,
                &mut event as *mut u8 as *mut fmi3Boolean,
                &mut terminate as *mut u8 as *mut fmi3Boolean,
                &mut early as *mut u8 as *mut fmi3Boolean,
                &mut last,
            )
        };
        (s.0, terminate != 0)
    }

    /// fmi3Get{kind} of `vrs` holding `n` values in all.
    pub fn get(&self, kind: &str, vrs: &[u32], n: usize) -> (RawStatus, Values) {
        if let Some((get, _)) = numeric(kind) {
            return get(self, vrs, n);
        }
        let fns = &self.library.loaded.functions;
        match kind {
            "Boolean" => {
                let mut buf = vec![0u8; n];
                // SAFETY: a live instance; `buf` holds n C bools (bytes), read as bytes.
                let s = unsafe {
                    (fns.get_boolean)(
                        self.instance,
                        vrs.as_ptr(),
                        vrs.len(),
                        buf.as_mut_ptr() as *mut fmi3Boolean,
                        n,
                    )
                };
                (s.0, buf.iter().map(|b| (*b != 0).to_string()).collect())
            }
            "String" => {
                let mut buf: Vec<fmi3String> = vec![std::ptr::null(); n];
                // SAFETY: a live instance; `buf` holds n pointers the FMU writes.
                let s = unsafe {
                    (fns.get_string)(self.instance, vrs.as_ptr(), vrs.len(), buf.as_mut_ptr(), n)
                };
                // SAFETY: NULL or NUL-terminated strings valid until the next call, copied now.
                let values =
                    buf.iter().map(|p| unsafe { crate::import::fmi3::raw::c_string(*p) }).collect();
                (s.0, values)
            }
            "Binary" => {
                let mut sizes = vec![0usize; n];
                let mut buf: Vec<fmi3Binary> = vec![std::ptr::null(); n];
                // SAFETY: a live instance; `sizes` and `buf` hold n entries the FMU writes.
                let s = unsafe {
                    (fns.get_binary)(
                        self.instance,
                        vrs.as_ptr(),
                        vrs.len(),
                        sizes.as_mut_ptr(),
                        buf.as_mut_ptr(),
                        n,
                    )
                };
                let values = buf
                    .iter()
                    .zip(&sizes)
                    .map(|(p, len)| {
                        if p.is_null() || s.0 > 1 {
                            String::new()
                        } else {
                            // SAFETY: the FMU returned `len` bytes at `p`, valid until the next call.
                            crate::import::fmi3::slave::to_hex(unsafe {
                                std::slice::from_raw_parts(*p, *len)
                            })
                        }
                    })
                    .collect();
                (s.0, values)
            }
            _ => (NOT_EXPORTED, Vec::new()),
        }
    }

    /// fmi3Set{kind} of `vrs` with `values` (all their elements), as written in the
    /// modelDescription; None when a value does not parse as the type.
    pub fn set(&self, kind: &str, vrs: &[u32], values: &[String]) -> Option<RawStatus> {
        if let Some((_, set)) = numeric(kind) {
            return set(self, vrs, values);
        }
        let fns = &self.library.loaded.functions;
        match kind {
            "Boolean" => {
                let buf: Vec<u8> = values
                    .iter()
                    .map(|v| match v.trim() {
                        "true" | "1" => Some(1),
                        "false" | "0" => Some(0),
                        _ => None,
                    })
                    .collect::<Option<_>>()?;
                // SAFETY: a live instance; `buf` holds C bools (bytes 0 or 1).
                Some(
                    unsafe {
                        (fns.set_boolean)(
                            self.instance,
                            vrs.as_ptr(),
                            vrs.len(),
                            buf.as_ptr() as *const fmi3Boolean,
                            buf.len(),
                        )
                    }
                    .0,
                )
            }
            "String" => {
                let owned: Vec<CString> =
                    values.iter().map(|v| CString::new(v.as_str()).ok()).collect::<Option<_>>()?;
                let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
                // SAFETY: a live instance; `ptrs` point into `owned`, alive for the call.
                Some(
                    unsafe {
                        (fns.set_string)(
                            self.instance,
                            vrs.as_ptr(),
                            vrs.len(),
                            ptrs.as_ptr(),
                            ptrs.len(),
                        )
                    }
                    .0,
                )
            }
            "Binary" => {
                let bytes: Vec<Vec<u8>> = values
                    .iter()
                    .map(|v| crate::import::fmi3::slave::from_hex(v))
                    .collect::<Option<_>>()?;
                let sizes: Vec<usize> = bytes.iter().map(Vec::len).collect();
                let ptrs: Vec<fmi3Binary> = bytes.iter().map(|b| b.as_ptr()).collect();
                // SAFETY: a live instance; `ptrs`/`sizes` describe `bytes`, alive for the call.
                Some(
                    unsafe {
                        (fns.set_binary)(
                            self.instance,
                            vrs.as_ptr(),
                            vrs.len(),
                            sizes.as_ptr(),
                            ptrs.as_ptr(),
                            ptrs.len(),
                        )
                    }
                    .0,
                )
            }
            _ => Some(NOT_EXPORTED),
        }
    }

    /// One of the no-argument mode functions the importer does not load (EnterEventMode,
    /// EnterStepMode, Enter/ExitConfigurationMode); fmi3Error when not exported.
    pub fn mode_call(&self, which: ModeCall) -> RawStatus {
        let e = &self.library.extra;
        let f = match which {
            ModeCall::EnterEventMode => e.enter_event_mode,
            ModeCall::EnterStepMode => e.enter_step_mode,
            ModeCall::EnterConfigurationMode => e.enter_configuration_mode,
            ModeCall::ExitConfigurationMode => e.exit_configuration_mode,
        };
        // SAFETY: a live instance; the functions take only it.
        f.map_or(NOT_EXPORTED, |f| unsafe { f(self.instance) }.0)
    }

    /// fmi3GetDirectionalDerivative (`adjoint`: fmi3GetAdjointDerivative) of one unknown with
    /// respect to one known, seed 1.
    pub fn derivative(&self, unknown: u32, known: u32, adjoint: bool) -> RawStatus {
        let e = &self.library.extra;
        let f = if adjoint { e.get_adjoint_derivative } else { e.get_directional_derivative };
        let (seed, mut out) = ([1.0f64], [0.0f64]);
        // SAFETY: a live instance; one value reference, seed and sensitivity each.
        f.map_or(NOT_EXPORTED, |f| unsafe {
            f(self.instance, &unknown, 1, &known, 1, seed.as_ptr(), 1, out.as_mut_ptr(), 1)
        }.0)
    }

    /// fmi3GetOutputDerivatives of one Float64 output, order 1.
    pub fn output_derivative(&self, vr: u32) -> RawStatus {
        let (order, mut out) = ([1i32], [0.0f64]);
        // SAFETY: a live instance; one value reference, order and value.
        self.library.extra.get_output_derivatives.map_or(
            NOT_EXPORTED,
            |f| unsafe { f(self.instance, &vr, 1, order.as_ptr(), out.as_mut_ptr(), 1) }.0,
        )
    }

    /// # Safety
    /// `state` is NULL or a live state of this instance (for the five FMU-state functions).
    pub unsafe fn get_fmu_state(&self, state: &mut fmi3FMUState) -> RawStatus {
        // SAFETY: the caller's contract; fmi3Error when not exported.
        self.library
            .loaded
            .functions
            .get_fmu_state
            .map_or(NOT_EXPORTED, |f| unsafe { f(self.instance, state) }.0)
    }

    /// # Safety
    /// See [`Instance3::get_fmu_state`].
    pub unsafe fn set_fmu_state(&self, state: fmi3FMUState) -> RawStatus {
        // SAFETY: the caller's contract.
        self.library
            .loaded
            .functions
            .set_fmu_state
            .map_or(NOT_EXPORTED, |f| unsafe { f(self.instance, state) }.0)
    }

    /// # Safety
    /// See [`Instance3::get_fmu_state`].
    pub unsafe fn free_fmu_state(&self, state: &mut fmi3FMUState) -> RawStatus {
        // SAFETY: the caller's contract.
        self.library
            .loaded
            .functions
            .free_fmu_state
            .map_or(NOT_EXPORTED, |f| unsafe { f(self.instance, state) }.0)
    }

    /// fmi3SerializedFMUStateSize then fmi3SerializeFMUState.
    ///
    /// # Safety
    /// See [`Instance3::get_fmu_state`].
    pub unsafe fn serialize_fmu_state(&self, state: fmi3FMUState) -> (RawStatus, Vec<u8>) {
        let fns = &self.library.loaded.functions;
        let (Some(size_of), Some(serialize)) =
            (fns.serialized_fmu_state_size, fns.serialize_fmu_state)
        else {
            return (NOT_EXPORTED, Vec::new());
        };
        let mut size = 0usize;
        // SAFETY: the caller's contract; `size` is writable.
        let s = unsafe { size_of(self.instance, state, &mut size) }.0;
        if s > 1 {
            return (s, Vec::new());
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: the caller's contract; `bytes` holds `size` writable bytes.
        let s = unsafe { serialize(self.instance, state, bytes.as_mut_ptr(), size) }.0;
        (s, bytes)
    }

    /// # Safety
    /// See [`Instance3::get_fmu_state`].
    pub unsafe fn deserialize_fmu_state(
        &self,
        bytes: &[u8],
        state: &mut fmi3FMUState,
    ) -> RawStatus {
        // SAFETY: the caller's contract; `bytes` is a live slice.
        self.library.loaded.functions.deserialize_fmu_state.map_or(
            NOT_EXPORTED,
            |f| unsafe { f(self.instance, bytes.as_ptr(), bytes.len(), state) }.0,
        )
    }
}

/// The mode functions of [`Instance3::mode_call`].
#[derive(Debug, Clone, Copy)]
pub enum ModeCall {
    EnterEventMode,
    EnterStepMode,
    EnterConfigurationMode,
    ExitConfigurationMode,
}
