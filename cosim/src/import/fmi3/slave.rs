//! [`Slave3`]: one instance of an FMI 3.0 FMU, with the same methods as the FMI 2.0
//! [`crate::import::Slave`] so that the master drives both alike ([`crate::import::AnySlave`]).
//! An instance made as Model Exchange carries the importer's integrator
//! ([`crate::model_exchange::unit`]), which its fmi3DoStep runs, as for FMI 2.0; its Model
//! Exchange calls are in [`model_exchange`].
//!
//! The value references it takes are those of the version-neutral view (one per array
//! element, [`super::neutral`]); each batch is translated once into FMI 3.0 calls (one per
//! FMI 3.0 type, each array's value reference once with all its values) and the plan is kept
//! for the next call with the same batch. Values are converted to and from the bus types with
//! range checks: a value that does not fit is an error naming the variable, never truncated.

use std::collections::HashMap;
use std::ffi::CString;
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use actccs_fmi_sys::fmi3::*;

mod fmu_state;
pub mod model_exchange;

use super::fmu::{Binary3, Fmu3};
use super::model_description::Fmi3Type;
use super::raw::{environment_ptr, log_message, status, Environment, InterfaceFunctions3};
use crate::import::error::{FmiError, Status};
use crate::import::fmu::{importer_record, CallLogger, CallRecord};
use crate::import::fmu_state::StateBook;
use crate::import::logger::{LogRecord, LogSink};
use crate::import::model_description::FmiType;
use crate::model_exchange::unit::{ModelExchangeHost, Unit as ModelExchangeUnit};

/// The largest integer an f64 holds exactly with all below it: Int64/UInt64 values beyond are
/// refused on the Real bus.
const EXACT_F64: i128 = 1 << 53;

/// One FMI 3.0 call of a batch: the value references of one type, each once.
#[derive(Debug, Clone)]
struct Group {
    var_type: Fmi3Type,
    vrs: Vec<u32>,
    /// Values of all of `vrs` (arrays count all their elements).
    n_values: usize,
    /// (position in the caller's batch, position in the values).
    map: Vec<(usize, usize)>,
    /// Every value of `vrs` is in the batch (else a set first gets the others).
    complete: bool,
}

#[derive(Debug, Clone)]
struct Plan {
    groups: Vec<Group>,
    /// The batch is scalars of this one type only, each once, in the caller's order: the FMI
    /// 3.0 call takes the caller's value references (and, where the types agree, its buffer) as
    /// they are — the master's every-step path, without copies or allocation.
    direct: Option<Fmi3Type>,
}

/// The plans of an instance's batches, by their value references. A master uses a handful of
/// batches per instance and asks for one several times per communication step, in the same
/// order every step, so the plan after the last one found is tried first, then the first few
/// are found by comparing the references (a few words) instead of hashing them; the index takes
/// over beyond, for an importer that asks for many distinct batches.
#[derive(Debug, Default)]
struct Plans {
    list: Vec<(Vec<u32>, Plan)>,
    index: HashMap<Vec<u32>, usize>,
    /// The plan after the one found last: the next one a master cycling through its batches
    /// asks for.
    hint: usize,
}

impl Plans {
    /// Batches looked up by comparison rather than by hash.
    const SCANNED: usize = 8;

    fn find(&mut self, vrs: &[u32]) -> Option<usize> {
        // Element by element: a batch is a few references, shorter than a call to memcmp.
        let same = |key: &[u32]| key.len() == vrs.len() && key.iter().zip(vrs).all(|(a, b)| a == b);
        let found = match self.list.get(self.hint) {
            Some((key, _)) if same(key) => Some(self.hint),
            _ if self.list.len() <= Self::SCANNED => {
                self.list.iter().position(|(key, _)| same(key))
            }
            _ => self.index.get(vrs).copied(),
        };
        if let Some(i) = found {
            self.hint = if i + 1 == self.list.len() { 0 } else { i + 1 };
        }
        found
    }

    fn insert(&mut self, vrs: &[u32], plan: Plan) -> usize {
        self.list.push((vrs.to_vec(), plan));
        self.index.insert(vrs.to_vec(), self.list.len() - 1);
        self.list.len() - 1
    }

    fn get(&self, i: usize) -> &Plan {
        &self.list[i].1
    }
}

/// One FMI 3.0 instance; freed on drop.
pub struct Slave3 {
    instance: fmi3Instance,
    /// Boxed: its address is the instanceEnvironment given to the FMU.
    env: Box<Environment>,
    binary: Arc<Binary3>,
    plans: Plans,
    /// Reused for fmi3GetBoolean's bytes (read as bytes: any value the FMU writes is defined).
    boolean_bytes: Vec<u8>,
    call_logger: Option<CallLogger>,
    start_time: f64,
    stop_time: Option<f64>,
    /// From the last fmi3DoStep: terminateSimulation and lastSuccessfulTime.
    terminate_requested: bool,
    last_successful_time: f64,
    /// The status the last fmi3DoStep returned (what [`Slave3::termination_cause`] names).
    last_step_status: Status,
    /// FMU states made by this instance and not yet freed ([`fmu_state`]).
    states: StateBook,
    /// The integrator of an instance made as Model Exchange (None: Co-Simulation).
    model_exchange: Option<Box<ModelExchangeUnit>>,
}

// SAFETY: FMI 3.0 lets an instance be called from any thread as long as calls are not
// concurrent; every FMI call takes `&mut self` (or `&self` inside one), so they are serialized;
// the log sink is a Mutex. Slave3 is not Sync.
unsafe impl Send for Slave3 {}

impl std::fmt::Debug for Slave3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Slave3").field("name", &self.env.instance).finish()
    }
}

/// Lowercase hexadecimal of `bytes` (how a Binary travels as a String).
pub fn to_hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The bytes of hexadecimal `text` (as FMI 3.0 writes Binary start values), or None.
pub fn from_hex(text: &str) -> Option<Vec<u8>> {
    let text = text.trim();
    if !text.len().is_multiple_of(2) {
        return None;
    }
    (0..text.len()).step_by(2).map(|i| u8::from_str_radix(text.get(i..i + 2)?, 16).ok()).collect()
}

impl Fmu3 {
    /// fmi3InstantiateCoSimulation (not visible, eventModeUsed and earlyReturnAllowed false, no
    /// intermediate update), or fmi3InstantiateModelExchange (not visible) for an FMU opened as
    /// Model Exchange. On failure the error holds what the FMU logged.
    pub fn instantiate(&self, instance_name: &str, logging_on: bool) -> Result<Slave3, FmiError> {
        let binary = &self.binary;
        let function = match binary.interface {
            FmiType::ModelExchange => "fmi3InstantiateModelExchange",
            FmiType::CoSimulation => "fmi3InstantiateCoSimulation",
        };
        let refuse = |message: String| FmiError {
            instance: instance_name.to_string(),
            function,
            status: Status::Error,
            messages: vec![importer_record(instance_name, message, None)],
        };
        let unit = match binary.interface {
            FmiType::ModelExchange => {
                Some(Box::new(ModelExchangeUnit::new(self.description()).map_err(refuse)?))
            }
            FmiType::CoSimulation => None,
        };
        let name = CString::new(instance_name)
            .map_err(|_| refuse("the instance name contains a NUL character".into()))?;
        if binary.only_once && binary.live_instances.load(Ordering::Acquire) > 0 {
            return Err(refuse(format!(
                "{} declares canBeInstantiatedOnlyOncePerProcess and already has a live instance",
                binary.model_name
            )));
        }
        let env =
            Box::new(Environment { log: LogSink::default(), instance: instance_name.to_string() });
        let instance = match &binary.loaded.interface {
            // SAFETY: NUL-terminated strings that outlive the call; the environment is the
            // boxed Environment log_message expects, kept by the Slave3 until after
            // fmi3FreeInstance.
            InterfaceFunctions3::CoSimulation(cs) => unsafe {
                (cs.instantiate)(
                    name.as_ptr(),
                    binary.token.as_ptr(),
                    binary.resource_path.as_ptr(),
                    false,
                    logging_on,
                    false,
                    false,
                    ptr::null(),
                    0,
                    environment_ptr(&env),
                    Some(log_message),
                    None,
                )
            },
            // SAFETY: as above.
            InterfaceFunctions3::ModelExchange(me) => unsafe {
                (me.instantiate)(
                    name.as_ptr(),
                    binary.token.as_ptr(),
                    binary.resource_path.as_ptr(),
                    false,
                    logging_on,
                    environment_ptr(&env),
                    Some(log_message),
                )
            },
        };
        if instance.is_null() {
            let mut messages = env.log.take_all();
            if messages.is_empty() {
                messages.push(importer_record(
                    instance_name,
                    format!("{function} returned NULL without logging a reason"),
                    None,
                ));
            }
            return Err(FmiError {
                instance: instance_name.to_string(),
                function,
                status: Status::Error,
                messages,
            });
        }
        binary.live_instances.fetch_add(1, Ordering::AcqRel);
        Ok(Slave3 {
            instance,
            env,
            binary: Arc::clone(binary),
            plans: Plans::default(),
            boolean_bytes: Vec::new(),
            call_logger: None,
            start_time: 0.0,
            stop_time: None,
            terminate_requested: false,
            last_successful_time: f64::NAN,
            last_step_status: Status::Ok,
            states: StateBook::default(),
            model_exchange: unit,
        })
    }
}

/// The counted live instances of a Binary3 (canBeInstantiatedOnlyOncePerProcess).
fn release(count: &AtomicUsize) {
    count.fetch_sub(1, Ordering::AcqRel);
}

macro_rules! get_numbers {
    ($self:ident, $g:ident, $f:ident, $t:ty) => {{
        let mut buf = vec![<$t>::default(); $g.n_values];
        let f = $self.binary.loaded.functions.$f;
        let inst = $self.instance;
        // SAFETY: a live instance; `vrs` holds `vrs.len()` value references and `buf` the
        // `n_values` values they have (the array sizes of the description), writable.
        let raw = unsafe { f(inst, $g.vrs.as_ptr(), $g.vrs.len(), buf.as_mut_ptr(), buf.len()) };
        // Exact: f32 and integers of at most 32 bits are f64 values.
        (raw, buf.into_iter().map(|v| v as f64).collect::<Vec<f64>>(), Vec::new())
    }};
}

impl Slave3 {
    pub fn name(&self) -> &str {
        &self.env.instance
    }

    fn log(&self) -> &LogSink {
        &self.env.log
    }

    pub(crate) fn model_exchange_unit(&self) -> Option<&ModelExchangeUnit> {
        self.model_exchange.as_deref()
    }

    pub(crate) fn take_model_exchange_unit(&mut self) -> Option<Box<ModelExchangeUnit>> {
        self.model_exchange.take()
    }

    pub(crate) fn put_model_exchange_unit(&mut self, unit: Box<ModelExchangeUnit>) {
        self.model_exchange = Some(unit);
    }

    pub fn set_call_logger(&mut self, logger: Option<CallLogger>) {
        self.call_logger = logger;
    }

    /// Ok for fmi3OK/fmi3Warning, else the error with the messages logged since `mark`; the
    /// call logger hears of every call here.
    fn check(&self, function: &'static str, mark: u64, raw: fmi3Status) -> Result<(), FmiError> {
        let st = status(raw);
        if let Some(CallLogger(logger)) = &self.call_logger {
            logger(&CallRecord {
                instance: self.name(),
                function,
                status: st,
                raw: raw.0,
                time: self.log().time(),
                component: self.instance as usize,
                // The FMI 3.0 calls are logged by name and status; their arguments in FMPy's
                // form are FMI 2.0's only so far (call_args.rs).
                arguments: crate::import::CallArgs::Instance,
            });
        }
        if st.is_success() {
            return Ok(());
        }
        let mut messages = self.log().take_since(mark);
        if !(0..=4).contains(&raw.0) {
            messages.push(importer_record(
                self.name(),
                format!("{function} returned {}, which is not an fmi3Status", raw.0),
                self.log().time(),
            ));
        }
        Err(FmiError { instance: self.name().to_string(), function, status: st, messages })
    }

    fn refuse(&self, function: &'static str, message: String) -> FmiError {
        FmiError {
            instance: self.name().to_string(),
            function,
            status: Status::Error,
            messages: vec![importer_record(self.name(), message, self.log().time())],
        }
    }

    fn call(
        &self,
        function: &'static str,
        f: impl FnOnce(fmi3Instance) -> fmi3Status,
    ) -> Result<(), FmiError> {
        let mark = self.log().mark();
        let raw = f(self.instance);
        self.check(function, mark, raw)
    }

    /// FMI 3.0 has no fmi2SetupExperiment: the times go to fmi3EnterInitializationMode.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmiError> {
        self.log().set_time(start);
        self.start_time = start;
        self.stop_time = stop;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), FmiError> {
        let f = self.binary.loaded.functions.enter_initialization_mode;
        let (start, stop) = (self.start_time, self.stop_time);
        // SAFETY: a live instance; scalars only.
        self.call("fmi3EnterInitializationMode", |i| unsafe {
            f(i, false, 0.0, start, stop.is_some(), stop.unwrap_or(0.0))
        })
    }

    /// fmi3ExitInitializationMode; for a Model Exchange instance also the initial event
    /// iteration and continuous-time mode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        let f = self.binary.loaded.functions.exit_initialization_mode;
        // SAFETY: a live instance.
        self.call("fmi3ExitInitializationMode", |i| unsafe { f(i) })?;
        // A Model Exchange instance: the initial event iteration and continuous-time mode.
        self.model_exchange_initialized()
    }

    pub fn terminate(&mut self) -> Result<(), FmiError> {
        let f = self.binary.loaded.functions.terminate;
        // SAFETY: a live instance.
        self.call("fmi3Terminate", |i| unsafe { f(i) })
    }

    pub fn reset(&mut self) -> Result<(), FmiError> {
        let f = self.binary.loaded.functions.reset;
        // SAFETY: a live instance.
        self.call("fmi3Reset", |i| unsafe { f(i) })
    }

    /// fmi3SetDebugLogging; an empty `categories` switches all categories.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), FmiError> {
        const F: &str = "fmi3SetDebugLogging";
        let names: Vec<CString> = match categories.iter().map(|c| CString::new(*c)).collect() {
            Ok(n) => n,
            Err(_) => return Err(self.refuse(F, "a category name contains a NUL character".into())),
        };
        let ptrs: Vec<fmi3String> = names.iter().map(|c| c.as_ptr()).collect();
        let f = self.binary.loaded.functions.set_debug_logging;
        // SAFETY: a live instance; `ptrs` holds `len` NUL-terminated strings owned by `names`.
        self.call(F, |i| unsafe { f(i, on, ptrs.len(), ptrs.as_ptr()) })
    }

    /// fmi3DoStep, noSetFMUStatePriorToCurrentPoint false. The FMU asking to end
    /// (terminateSimulation, with fmi3OK or fmi3Discard) comes back as an error of status
    /// Discard, as fmi2Discard with fmi2Terminated does for FMI 2.0: [`Slave3::terminated`] and
    /// [`Slave3::last_successful_time`] then say when.
    ///
    /// A Model Exchange instance is integrated over the step by the importer
    /// (`crate::model_exchange::unit`), ending the same way when the FMU asks to.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError> {
        const F: &str = "fmi3DoStep";
        self.log().set_time(t);
        if let Some(result) = self.model_exchange_do_step(t, h) {
            return result;
        }
        let Some(cs) = self.binary.loaded.co_simulation() else {
            return Err(self.refuse(F, "the library is not loaded as Co-Simulation".into()));
        };
        let f = cs.do_step;
        // Bytes, not Rust bools: what the FMU writes is read as a byte.
        let (mut event, mut terminate, mut early) = (0u8, 0u8, 0u8);
        let mut last = f64::NAN;
        let mark = self.log().mark();
        // SAFETY: a live instance; each out-parameter is a writable local of C bool's size
        // (one byte) or a double.
        let raw = unsafe {
            f(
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
        self.terminate_requested = terminate != 0;
        self.last_successful_time = last;
        self.last_step_status = status(raw);
        let result = self.check(F, mark, raw);
        match result {
            Ok(()) if self.terminate_requested => {
                let mut messages = self.log().take_since(mark);
                messages.push(importer_record(
                    self.name(),
                    format!("fmi3DoStep set terminateSimulation (lastSuccessfulTime = {last} s)"),
                    Some(t),
                ));
                Err(FmiError {
                    instance: self.name().to_string(),
                    function: F,
                    status: Status::Discard,
                    messages,
                })
            }
            Ok(()) if early != 0 => Err(self.refuse(
                F,
                "fmi3DoStep returned early although earlyReturnAllowed was false".into(),
            )),
            Ok(()) => {
                self.log().set_time(t + h);
                Ok(())
            }
            Err(e) => Err(e),
        }
    }

    /// How the last fmi3DoStep ended the simulation: its status, in FMI 3.0's name, with
    /// terminateSimulation.
    pub fn termination_cause(&self) -> String {
        if self.model_exchange.is_some() {
            return "fmi3UpdateDiscreteStates or fmi3CompletedIntegratorStep set \
                    terminateSimulation = true"
                .into();
        }
        let status = self.last_step_status.name().replacen("fmi2", "fmi3", 1);
        format!("fmi3DoStep returned {status} with terminateSimulation = true")
    }

    /// terminateSimulation of the last fmi3DoStep.
    pub fn terminated(&mut self) -> Result<bool, FmiError> {
        if let Some((terminated, _)) = self.model_exchange_termination() {
            return Ok(terminated);
        }
        Ok(self.terminate_requested)
    }

    /// lastSuccessfulTime of the last fmi3DoStep.
    pub fn last_successful_time(&mut self) -> Result<f64, FmiError> {
        if let Some((_, t)) = self.model_exchange_termination() {
            return Ok(t);
        }
        Ok(self.last_successful_time)
    }

    pub fn take_log(&mut self) -> Vec<LogRecord> {
        self.log().take_all()
    }

    /// The plan of a batch (made once per distinct batch), as its place in `self.plans`.
    fn plan(&mut self, function: &'static str, vrs: &[u32]) -> Result<usize, FmiError> {
        if let Some(i) = self.plans.find(vrs) {
            return Ok(i);
        }
        let elements = &self.binary.elements;
        let mut groups: Vec<Group> = Vec::new();
        // Per group: the start of each value reference's values.
        let mut starts: Vec<HashMap<u32, usize>> = Vec::new();
        for (k, &vr) in vrs.iter().enumerate() {
            let e = *elements.get(vr as usize).ok_or_else(|| {
                self.refuse(
                    function,
                    format!("value reference {vr} is not a variable of {}", self.binary.model_name),
                )
            })?;
            let gi = match groups.iter().position(|g| g.var_type == e.fmi3_type) {
                Some(i) => i,
                None => {
                    groups.push(Group {
                        var_type: e.fmi3_type,
                        vrs: Vec::new(),
                        n_values: 0,
                        map: Vec::new(),
                        complete: true,
                    });
                    starts.push(HashMap::new());
                    groups.len() - 1
                }
            };
            let g = &mut groups[gi];
            let start = *starts[gi].entry(e.value_reference).or_insert_with(|| {
                g.vrs.push(e.value_reference);
                g.n_values += e.len;
                g.n_values - e.len
            });
            g.map.push((k, start + e.offset));
        }
        for g in &mut groups {
            let mut covered = vec![false; g.n_values];
            g.map.iter().for_each(|&(_, at)| covered[at] = true);
            g.complete = covered.iter().all(|c| *c);
        }
        let direct = match groups.as_slice() {
            [g] if g.n_values == vrs.len()
                && g.vrs.as_slice() == vrs
                && g.map.iter().all(|&(k, at)| k == at) =>
            {
                Some(g.var_type)
            }
            _ => None,
        };
        Ok(self.plans.insert(vrs, Plan { groups, direct }))
    }

    /// The values of a numeric group as f64 (exact: integers beyond 2^53 are an error).
    fn get_numeric(&self, g: &Group) -> Result<Vec<f64>, FmiError> {
        let function = get_name(g.var_type);
        let mark = self.log().mark();
        let (raw, values, wide): (fmi3Status, Vec<f64>, Vec<i128>) = match g.var_type {
            Fmi3Type::Float32 => get_numbers!(self, g, get_float32, f32),
            Fmi3Type::Float64 => get_numbers!(self, g, get_float64, f64),
            Fmi3Type::Int8 => get_numbers!(self, g, get_int8, i8),
            Fmi3Type::UInt8 => get_numbers!(self, g, get_uint8, u8),
            Fmi3Type::Int16 => get_numbers!(self, g, get_int16, i16),
            Fmi3Type::UInt16 => get_numbers!(self, g, get_uint16, u16),
            Fmi3Type::Int32 => get_numbers!(self, g, get_int32, i32),
            Fmi3Type::UInt32 => get_numbers!(self, g, get_uint32, u32),
            Fmi3Type::Int64 | Fmi3Type::Enumeration => {
                let mut buf = vec![0i64; g.n_values];
                let f = self.binary.loaded.functions.get_int64;
                // SAFETY: as in get_numbers!.
                let raw = unsafe {
                    f(self.instance, g.vrs.as_ptr(), g.vrs.len(), buf.as_mut_ptr(), buf.len())
                };
                (raw, Vec::new(), buf.into_iter().map(i128::from).collect())
            }
            Fmi3Type::UInt64 => {
                let mut buf = vec![0u64; g.n_values];
                let f = self.binary.loaded.functions.get_uint64;
                // SAFETY: as in get_numbers!.
                let raw = unsafe {
                    f(self.instance, g.vrs.as_ptr(), g.vrs.len(), buf.as_mut_ptr(), buf.len())
                };
                (raw, Vec::new(), buf.into_iter().map(i128::from).collect())
            }
            other => unreachable!("{other:?} is not numeric"),
        };
        self.check(function, mark, raw)?;
        if wide.is_empty() {
            return Ok(values);
        }
        wide.iter()
            .enumerate()
            .map(|(i, &v)| {
                if v.abs() > EXACT_F64 {
                    Err(self.refuse(function, format!(
                        "{} value {v} (value {i} of value references {:?}) is beyond 2^53: the master's Real cannot hold it exactly",
                        g.var_type.name(), g.vrs
                    )))
                } else {
                    Ok(v as f64)
                }
            })
            .collect()
    }

    /// Sets a numeric group from f64 values, each checked to be exactly a value of the type
    /// (Float32: rounded to nearest, as any f64 → float conversion).
    fn set_numeric(&self, g: &Group, values: &[f64]) -> Result<(), FmiError> {
        let function = set_name(g.var_type);
        let bad = |v: f64| {
            self.refuse(
                function,
                format!(
                    "{v} is not a value of {} (value references {:?})",
                    g.var_type.name(),
                    g.vrs
                ),
            )
        };
        let ints = || -> Result<Vec<i128>, FmiError> {
            let (lo, hi) = g.var_type.integer_range().expect("an integer type");
            values
                .iter()
                .map(|&v| {
                    if v.fract() == 0.0
                        && v >= lo as f64
                        && v <= hi as f64
                        && (v as i128) >= lo
                        && (v as i128) <= hi
                    {
                        Ok(v as i128)
                    } else {
                        Err(bad(v))
                    }
                })
                .collect()
        };
        let fns = &self.binary.loaded.functions;
        let (vrs, nvr, inst) = (g.vrs.as_ptr(), g.vrs.len(), self.instance);
        macro_rules! set_as {
            ($f:ident, $t:ty, $buf:expr) => {{
                let buf: Vec<$t> = $buf;
                // SAFETY: a live instance; `vrs` holds `nvr` value references and `buf` their
                // `n_values` values.
                unsafe { (fns.$f)(inst, vrs, nvr, buf.as_ptr(), buf.len()) }
            }};
        }
        let mark = self.log().mark();
        let raw = match g.var_type {
            Fmi3Type::Float32 => {
                set_as!(set_float32, f32, values.iter().map(|&v| v as f32).collect())
            }
            Fmi3Type::Float64 => set_as!(set_float64, f64, values.to_vec()),
            Fmi3Type::Int8 => set_as!(set_int8, i8, ints()?.into_iter().map(|v| v as i8).collect()),
            Fmi3Type::UInt8 => {
                set_as!(set_uint8, u8, ints()?.into_iter().map(|v| v as u8).collect())
            }
            Fmi3Type::Int16 => {
                set_as!(set_int16, i16, ints()?.into_iter().map(|v| v as i16).collect())
            }
            Fmi3Type::UInt16 => {
                set_as!(set_uint16, u16, ints()?.into_iter().map(|v| v as u16).collect())
            }
            Fmi3Type::Int32 => {
                set_as!(set_int32, i32, ints()?.into_iter().map(|v| v as i32).collect())
            }
            Fmi3Type::UInt32 => {
                set_as!(set_uint32, u32, ints()?.into_iter().map(|v| v as u32).collect())
            }
            Fmi3Type::Int64 | Fmi3Type::Enumeration => {
                set_as!(set_int64, i64, ints()?.into_iter().map(|v| v as i64).collect())
            }
            Fmi3Type::UInt64 => {
                set_as!(set_uint64, u64, ints()?.into_iter().map(|v| v as u64).collect())
            }
            other => unreachable!("{other:?} is not numeric"),
        };
        self.check(function, mark, raw)
    }

    /// A numeric batch as f64, in the batch's order.
    fn get_f64(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        out: &mut [f64],
    ) -> Result<(), FmiError> {
        assert_eq!(
            vrs.len(),
            out.len(),
            "{function}: {} value references but {} values",
            vrs.len(),
            out.len()
        );
        let i = self.plan(function, vrs)?;
        let plan = self.plans.get(i);
        if plan.direct == Some(Fmi3Type::Float64) {
            let mark = self.log().mark();
            let f = self.binary.loaded.functions.get_float64;
            // SAFETY: a live instance; `vrs` are Float64 scalars (the plan checked them against
            // the description) and `out` holds one writable value for each.
            let raw =
                unsafe { f(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
            return self.check("fmi3GetFloat64", mark, raw);
        }
        for g in &plan.groups {
            let values = self.get_numeric(g)?;
            for &(k, at) in &g.map {
                out[k] = values[at];
            }
        }
        Ok(())
    }

    fn set_f64(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        values: &[f64],
    ) -> Result<(), FmiError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "{function}: {} value references but {} values",
            vrs.len(),
            values.len()
        );
        let i = self.plan(function, vrs)?;
        let plan = self.plans.get(i);
        if plan.direct == Some(Fmi3Type::Float64) {
            let mark = self.log().mark();
            let f = self.binary.loaded.functions.set_float64;
            // SAFETY: a live instance; `vrs` are Float64 scalars (the plan checked them against
            // the description) and `values` holds one value for each.
            let raw =
                unsafe { f(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
            return self.check("fmi3SetFloat64", mark, raw);
        }
        for g in &plan.groups {
            // An array set in part keeps its other elements' current values.
            let mut all = if g.complete { vec![0.0; g.n_values] } else { self.get_numeric(g)? };
            for &(k, at) in &g.map {
                all[at] = values[k];
            }
            self.set_numeric(g, &all)?;
        }
        Ok(())
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        self.get_f64("fmi3GetFloat64", vrs, out)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        // A Model Exchange instance in continuous time: Event Mode first (an input jump is an
        // event).
        self.model_exchange_before_set()?;
        self.set_f64("fmi3SetFloat64", vrs, values)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        const F: &str = "fmi3GetInt32";
        let i = self.plan(F, vrs)?;
        let plan = self.plans.get(i);
        if plan.direct == Some(Fmi3Type::Int32) && vrs.len() == out.len() {
            let mark = self.log().mark();
            let f = self.binary.loaded.functions.get_int32;
            // SAFETY: a live instance; `vrs` are Int32 scalars (the plan checked them against the
            // description) and `out` holds one writable fmi3Int32 (i32) for each.
            let raw =
                unsafe { f(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
            return self.check(F, mark, raw);
        }
        let mut wide = vec![0.0; vrs.len()];
        self.get_f64("fmi3GetInt32", vrs, &mut wide)?;
        for (o, (w, vr)) in out.iter_mut().zip(wide.iter().zip(vrs)) {
            *o = if (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(w) {
                *w as i32
            } else {
                return Err(self.refuse(
                    "fmi3GetInt64",
                    format!(
                        "value {w} of value reference {vr} is outside the master's 32-bit Integer"
                    ),
                ));
            };
        }
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError> {
        self.model_exchange_before_set()?;
        const F: &str = "fmi3SetInt32";
        let i = self.plan(F, vrs)?;
        let plan = self.plans.get(i);
        if plan.direct == Some(Fmi3Type::Int32) && vrs.len() == values.len() {
            let mark = self.log().mark();
            let f = self.binary.loaded.functions.set_int32;
            // SAFETY: a live instance; `vrs` are Int32 scalars (the plan checked them against the
            // description) and `values` holds one fmi3Int32 (i32) for each.
            let raw =
                unsafe { f(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
            return self.check(F, mark, raw);
        }
        let wide: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
        self.set_f64("fmi3SetInt32", vrs, &wide)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), FmiError> {
        const F: &str = "fmi3GetBoolean";
        assert_eq!(
            vrs.len(),
            out.len(),
            "{F}: {} value references but {} values",
            vrs.len(),
            out.len()
        );
        let i = self.plan(F, vrs)?;
        let plan = self.plans.get(i);
        if plan.direct == Some(Fmi3Type::Boolean) {
            let mut bytes = std::mem::take(&mut self.boolean_bytes);
            bytes.clear();
            bytes.resize(vrs.len(), 0);
            let f = self.binary.loaded.functions.get_boolean;
            let mark = self.log().mark();
            // SAFETY: a live instance; `vrs` are Boolean scalars (the plan checked them) and
            // `bytes` holds one writable byte, C bool's size, for each; read back as bytes.
            let raw = unsafe {
                f(
                    self.instance,
                    vrs.as_ptr(),
                    vrs.len(),
                    bytes.as_mut_ptr() as *mut fmi3Boolean,
                    bytes.len(),
                )
            };
            let result = self.check(F, mark, raw);
            if result.is_ok() {
                out.iter_mut().zip(&bytes).for_each(|(o, &b)| *o = b != 0);
            }
            self.boolean_bytes = bytes;
            return result;
        }
        for g in &plan.groups {
            let values = self.get_bytes(g)?;
            for &(k, at) in &g.map {
                out[k] = values[at] != 0;
            }
        }
        Ok(())
    }

    fn get_bytes(&self, g: &Group) -> Result<Vec<u8>, FmiError> {
        let mut buf = vec![0u8; g.n_values];
        let f = self.binary.loaded.functions.get_boolean;
        let mark = self.log().mark();
        // SAFETY: a live instance; `buf` holds `n_values` writable bytes, C bool's size; read
        // back as bytes, so any value the FMU writes is defined.
        let raw = unsafe {
            f(
                self.instance,
                g.vrs.as_ptr(),
                g.vrs.len(),
                buf.as_mut_ptr() as *mut fmi3Boolean,
                buf.len(),
            )
        };
        self.check("fmi3GetBoolean", mark, raw)?;
        Ok(buf)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError> {
        self.model_exchange_before_set()?;
        const F: &str = "fmi3SetBoolean";
        assert_eq!(
            vrs.len(),
            values.len(),
            "{F}: {} value references but {} values",
            vrs.len(),
            values.len()
        );
        let i = self.plan(F, vrs)?;
        let plan = self.plans.get(i);
        if plan.direct == Some(Fmi3Type::Boolean) {
            let f = self.binary.loaded.functions.set_boolean;
            let mark = self.log().mark();
            // SAFETY: a live instance; `vrs` are Boolean scalars (the plan checked them) and
            // `values` holds one Rust bool (C bool's size and values) for each.
            let raw =
                unsafe { f(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
            return self.check(F, mark, raw);
        }
        for g in &plan.groups {
            let mut all: Vec<bool> = if g.complete {
                vec![false; g.n_values]
            } else {
                self.get_bytes(g)?.into_iter().map(|b| b != 0).collect()
            };
            for &(k, at) in &g.map {
                all[at] = values[k];
            }
            let f = self.binary.loaded.functions.set_boolean;
            let mark = self.log().mark();
            // SAFETY: a live instance; `all` holds the group's `n_values` values.
            let raw =
                unsafe { f(self.instance, g.vrs.as_ptr(), g.vrs.len(), all.as_ptr(), all.len()) };
            self.check(F, mark, raw)?;
        }
        Ok(())
    }

    /// The values of a String or Binary group as text (Binary in hexadecimal).
    fn get_texts(&self, g: &Group) -> Result<Vec<String>, FmiError> {
        let mark = self.log().mark();
        let fns = &self.binary.loaded.functions;
        let mut ptrs: Vec<*const u8> = vec![ptr::null(); g.n_values];
        if g.var_type == Fmi3Type::Binary {
            let mut sizes = vec![0usize; g.n_values];
            // SAFETY: a live instance; `sizes` and `ptrs` hold `n_values` writable slots.
            let raw = unsafe {
                (fns.get_binary)(
                    self.instance,
                    g.vrs.as_ptr(),
                    g.vrs.len(),
                    sizes.as_mut_ptr(),
                    ptrs.as_mut_ptr(),
                    ptrs.len(),
                )
            };
            self.check("fmi3GetBinary", mark, raw)?;
            return Ok(ptrs
                .iter()
                .zip(&sizes)
                .map(|(&p, &n)| {
                    if p.is_null() || n == 0 {
                        String::new()
                    } else {
                        // SAFETY: on success each pointer holds `n` bytes valid until the next
                        // call on this instance (FMI 3.0 §2.2.6.1); copied now.
                        to_hex(unsafe { std::slice::from_raw_parts(p, n) })
                    }
                })
                .collect());
        }
        let mut strings: Vec<fmi3String> = vec![ptr::null(); g.n_values];
        // SAFETY: a live instance; `strings` holds `n_values` writable slots.
        let raw = unsafe {
            (fns.get_string)(
                self.instance,
                g.vrs.as_ptr(),
                g.vrs.len(),
                strings.as_mut_ptr(),
                strings.len(),
            )
        };
        self.check("fmi3GetString", mark, raw)?;
        // SAFETY: on success each is NULL or a NUL-terminated string valid until the next call
        // on this instance; copied now.
        Ok(strings.iter().map(|&s| unsafe { super::raw::c_string(s) }).collect())
    }

    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, FmiError> {
        let i = self.plan("fmi3GetString", vrs)?;
        let plan = self.plans.get(i);
        let mut out = vec![String::new(); vrs.len()];
        for g in &plan.groups {
            let values = self.get_texts(g)?;
            for &(k, at) in &g.map {
                out[k] = values[at].clone();
            }
        }
        Ok(out)
    }

    /// fmi3SetString (fmi3SetBinary for a Binary, from hexadecimal text). A NUL character or
    /// text that is not hexadecimal for a Binary is refused, nothing set.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), FmiError> {
        self.model_exchange_before_set()?;
        assert_eq!(
            vrs.len(),
            values.len(),
            "set_string: {} value references but {} values",
            vrs.len(),
            values.len()
        );
        let i = self.plan("fmi3SetString", vrs)?;
        let plan = self.plans.get(i);
        for g in &plan.groups {
            let mut all =
                if g.complete { vec![String::new(); g.n_values] } else { self.get_texts(g)? };
            for &(k, at) in &g.map {
                all[at] = values[k].to_string();
            }
            let mark = self.log().mark();
            let fns = &self.binary.loaded.functions;
            let raw = if g.var_type == Fmi3Type::Binary {
                const F: &str = "fmi3SetBinary";
                let bytes = all
                    .iter()
                    .map(|t| {
                        from_hex(t).ok_or_else(|| {
                            self.refuse(
                                F,
                                format!("\"{t}\" is not hexadecimal bytes (a Binary value)"),
                            )
                        })
                    })
                    .collect::<Result<Vec<Vec<u8>>, FmiError>>()?;
                let sizes: Vec<usize> = bytes.iter().map(Vec::len).collect();
                let ptrs: Vec<fmi3Binary> = bytes.iter().map(|b| b.as_ptr()).collect();
                // SAFETY: a live instance; `sizes` and `ptrs` hold `n_values` entries, each
                // pointer `size` readable bytes owned by `bytes`.
                let raw = unsafe {
                    (fns.set_binary)(
                        self.instance,
                        g.vrs.as_ptr(),
                        g.vrs.len(),
                        sizes.as_ptr(),
                        ptrs.as_ptr(),
                        ptrs.len(),
                    )
                };
                self.check(F, mark, raw)?;
                continue;
            } else {
                let texts = all
                    .iter()
                    .map(|t| {
                        CString::new(t.as_str()).map_err(|_| {
                            self.refuse(
                                "fmi3SetString",
                                format!("\"{t}\" contains a NUL character"),
                            )
                        })
                    })
                    .collect::<Result<Vec<CString>, FmiError>>()?;
                let ptrs: Vec<fmi3String> = texts.iter().map(|c| c.as_ptr()).collect();
                // SAFETY: a live instance; `ptrs` holds `n_values` NUL-terminated strings owned
                // by `texts`.
                unsafe {
                    (fns.set_string)(
                        self.instance,
                        g.vrs.as_ptr(),
                        g.vrs.len(),
                        ptrs.as_ptr(),
                        ptrs.len(),
                    )
                }
            };
            self.check("fmi3SetString", mark, raw)?;
        }
        Ok(())
    }
}

fn get_name(t: Fmi3Type) -> &'static str {
    match t {
        Fmi3Type::Float32 => "fmi3GetFloat32",
        Fmi3Type::Float64 => "fmi3GetFloat64",
        Fmi3Type::Int8 => "fmi3GetInt8",
        Fmi3Type::UInt8 => "fmi3GetUInt8",
        Fmi3Type::Int16 => "fmi3GetInt16",
        Fmi3Type::UInt16 => "fmi3GetUInt16",
        Fmi3Type::Int32 => "fmi3GetInt32",
        Fmi3Type::UInt32 => "fmi3GetUInt32",
        Fmi3Type::Int64 | Fmi3Type::Enumeration => "fmi3GetInt64",
        Fmi3Type::UInt64 => "fmi3GetUInt64",
        Fmi3Type::Boolean => "fmi3GetBoolean",
        Fmi3Type::String => "fmi3GetString",
        Fmi3Type::Binary => "fmi3GetBinary",
        Fmi3Type::Clock => "fmi3GetClock",
    }
}

fn set_name(t: Fmi3Type) -> &'static str {
    match t {
        Fmi3Type::Float32 => "fmi3SetFloat32",
        Fmi3Type::Float64 => "fmi3SetFloat64",
        Fmi3Type::Int8 => "fmi3SetInt8",
        Fmi3Type::UInt8 => "fmi3SetUInt8",
        Fmi3Type::Int16 => "fmi3SetInt16",
        Fmi3Type::UInt16 => "fmi3SetUInt16",
        Fmi3Type::Int32 => "fmi3SetInt32",
        Fmi3Type::UInt32 => "fmi3SetUInt32",
        Fmi3Type::Int64 | Fmi3Type::Enumeration => "fmi3SetInt64",
        Fmi3Type::UInt64 => "fmi3SetUInt64",
        Fmi3Type::Boolean => "fmi3SetBoolean",
        Fmi3Type::String => "fmi3SetString",
        Fmi3Type::Binary => "fmi3SetBinary",
        Fmi3Type::Clock => "fmi3SetClock",
    }
}

impl Drop for Slave3 {
    fn drop(&mut self) {
        self.free_live_states();
        // SAFETY: the instance is live and not used after this; the environment it logs to is
        // a field dropped only after this returns.
        unsafe { (self.binary.loaded.functions.free_instance)(self.instance) };
        release(&self.binary.live_instances);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plan whose batch has `vrs` (one Float64 group, told apart by its references).
    fn plan_of(vrs: &[u32]) -> Plan {
        let group = Group {
            var_type: Fmi3Type::Float64,
            vrs: vrs.to_vec(),
            n_values: vrs.len(),
            map: (0..vrs.len()).map(|k| (k, k)).collect(),
            complete: true,
        };
        Plan { groups: vec![group], direct: Some(Fmi3Type::Float64) }
    }

    #[test]
    fn plans_are_found_by_their_references_in_any_order_and_beyond_the_scanned_few() {
        let batches: Vec<Vec<u32>> = (0..20u32).map(|i| vec![i, i + 1, 7]).collect();
        for count in [1, 3, Plans::SCANNED, Plans::SCANNED + 1, batches.len()] {
            let mut plans = Plans::default();
            for b in &batches[..count] {
                assert_eq!(plans.find(b), None);
                plans.insert(b, plan_of(b));
            }
            // Cyclic (the hint's case), reversed, repeated and a prefix of a batch, which is
            // another batch.
            let order = (0..count).chain((0..count).rev()).chain([0, 0, count - 1]);
            for k in order {
                let i = plans.find(&batches[k]).expect("a known batch");
                assert_eq!(plans.get(i).groups[0].vrs, batches[k], "{count} plans, batch {k}");
            }
            assert_eq!(plans.find(&batches[0][..2]), None);
            assert_eq!(plans.find(&[99]), None);
        }
    }

    #[test]
    fn binary_values_travel_as_hexadecimal() {
        assert_eq!(to_hex(&[0, 0xab, 0x10]), "00ab10");
        assert_eq!(from_hex("00AB10"), Some(vec![0, 0xab, 0x10]));
        assert_eq!(from_hex("0"), None);
        assert_eq!(from_hex("zz"), None);
        assert_eq!(from_hex(""), Some(vec![]));
    }
}
