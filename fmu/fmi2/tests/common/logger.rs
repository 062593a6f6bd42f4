//! The recording logger of the export-layer tests: what componentEnvironment points to, and
//! a logger that records every message. Shared by `common` and by test binaries that export a
//! model of their own (`#[path = "common/logger.rs"] mod logger;`).

#![allow(dead_code)]

use std::ffi::{c_void, CStr};
use std::os::raw::{c_char, c_int};
use std::sync::Mutex;

use actccs_fmi2::ffi::*;

#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub env: usize,
    pub instance: String,
    pub status: c_int,
    pub category: String,
    pub format: String,
    pub message: String,
}

impl Record {
    pub fn is(&self, status: fmi2Status) -> bool {
        self.status == status.0
    }
}

/// What componentEnvironment points to: the logger reaches the records only through it.
#[derive(Debug, Default)]
pub struct Recorder {
    pub records: Mutex<Vec<Record>>,
}

impl Recorder {
    pub fn take(&self) -> Vec<Record> {
        std::mem::take(&mut *self.records.lock().unwrap_or_else(|e| e.into_inner()))
    }

    pub fn snapshot(&self) -> Vec<Record> {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

fn lossy(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".to_string()
    } else {
        // SAFETY: the layer passes NUL-terminated strings that outlive the call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The logger, declared without the C `...`.
///
/// fmi2CallbackLogger is variadic (printf-like), and stable Rust cannot define a C-variadic
/// function. The layer always calls it as `logger(env, name, status, category, "%s", message)`:
/// five named arguments and exactly one variadic `const char*`. On x86_64 (SysV and Win64) and
/// on AArch64 outside Apple (AAPCS64), a variadic pointer argument is passed in the same
/// register as a named sixth pointer argument would be (the SysV %al vector-register count is
/// simply ignored by a non-variadic callee), so this six-parameter function receives exactly
/// those arguments and transmuting it to the variadic type is ABI-compatible there.
extern "C" fn record_log(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        // The tests always pass a Recorder; a lost environment must fail loudly without
        // unwinding into the layer.
        eprintln!("logger called with a NULL componentEnvironment: {}", lossy(message));
        std::process::abort();
    }
    // SAFETY: componentEnvironment is the Box<Recorder> of the instance (passed back unchanged,
    // which is what this test relies on and checks through the instance name).
    let recorder = unsafe { &*(env as *const Recorder) };
    let record = Record {
        env: env as usize,
        instance: lossy(instance),
        status,
        category: lossy(category),
        format: lossy(format),
        message: lossy(message),
    };
    recorder.records.lock().unwrap_or_else(|e| e.into_inner()).push(record);
}

#[cfg(not(any(
    target_arch = "x86_64",
    all(target_arch = "aarch64", not(target_vendor = "apple"))
)))]
compile_error!("the non-variadic logger trick of these tests is only ABI-compatible on x86_64 and non-Apple AArch64");

type FixedLogger =
    extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);
type VariadicLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

pub fn recording_logger() -> fmi2CallbackLogger {
    // SAFETY: see `record_log`: same size (function pointers), ABI-compatible for the calls the
    // layer makes on the targets allowed above.
    Some(unsafe { std::mem::transmute::<FixedLogger, VariadicLogger>(record_log as FixedLogger) })
}

/// Callbacks with the recording logger and `recorder` as componentEnvironment.
pub fn callbacks(recorder: &Recorder) -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: recording_logger(),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: recorder as *const Recorder as *mut c_void,
    })
}
