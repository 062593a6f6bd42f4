//! Shared by the "FMI without physics through the C ABI" tests: a trivial test model exported
//! with `export_fmu!` (so each test binary has its own `fmi2...` symbols), a recording logger,
//! and a thin safe harness around the exported functions.
//!
//! Each test binary does `mod common;` exactly once, which invokes `export_fmu!` once.

#![allow(dead_code, clippy::missing_safety_doc)]

use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

pub use actccs_fmi2::ffi::*;
use actccs_fmi2::{declare_variables, Context, Model, ModelError, ModelInfo, StepError, Variable};
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------------------------------------
// The test model: a damped oscillator (mass 1) integrated with semi-implicit Euler in do_step.

declare_variables! {
    pub enum Var in VARIABLES {
        K = Variable::parameter("k", 4.0).positive().unit("N/m").describe("stiffness"),
        D = Variable::parameter("d", 0.2).tunable().non_negative().unit("N.s/m").describe("damping, tunable"),
        Y0 = Variable::parameter("y0", 1.0).unit("m").describe("initial position"),
        U = Variable::input("u", 0.0).unit("N").describe("force"),
        Flip = Variable::boolean_input("flip", false).describe("negates u"),
        Y = Variable::output("y").unit("m"),
        Dy = Variable::output("dy").unit("m/s"),
        Substeps = Variable::integer_parameter("substeps", 4).min(1.0).max(100.0),
        Label = Variable::string_parameter("label", "oscillator"),
        Steps = Variable::integer_output("steps").describe("number of doSteps"),
        ExplodeAt = Variable::parameter("explode_at", 1e9).unit("s").describe("y becomes NaN after this time"),
        PanicMode = Variable::integer_parameter("panic_mode", 0).min(0.0).max(1.0).describe("1: do_step panics"),
        Omega = Variable::calculated_parameter("omega").unit("rad/s"),
        Positive = Variable::boolean_output("positive").describe("y > 0"),
    }
}

pub fn vr(v: impl actccs_fmi2::VarId) -> fmi2ValueReference {
    v.index() as fmi2ValueReference
}

#[derive(Debug, Default, Clone, Serialize, Deserialize)]
pub struct TestModel {
    x: f64,
    v: f64,
    steps: i32,
}

impl TestModel {
    fn write(&self, values: &mut actccs_fmi2::Values) {
        values.set_real(Var::Y, self.x);
        values.set_real(Var::Dy, self.v);
        values.set_integer(Var::Steps, self.steps);
        values.set_boolean(Var::Positive, self.x > 0.0);
    }
}

impl Model for TestModel {
    const INFO: ModelInfo = ModelInfo {
        identifier: "TestOscillator",
        description: "trivial model of the export-layer tests",
        version: "0.0.1",
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.01,
    };
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(&mut self, ctx: &mut Context<'_>, _last: bool) -> Result<(), ModelError> {
        let values = &mut *ctx.values;
        self.x = values.real(Var::Y0);
        self.v = 0.0;
        self.steps = 0;
        values.set_real(Var::Omega, values.real(Var::K).sqrt());
        self.write(values);
        ctx.event(&format!("TestOscillator initialized: y0 = {}", self.x));
        Ok(())
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        if !(self.x.is_finite() && self.v.is_finite() && self.steps >= 0) {
            return Err(ModelError::new(format!(
                "x = {}, v = {}, steps = {}: must be finite, steps >= 0",
                self.x, self.v, self.steps
            )));
        }
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context<'_>, time: f64, h: f64) -> Result<(), StepError> {
        let values = &mut *ctx.values;
        if values.integer(Var::PanicMode) == 1 {
            panic!("panic_mode = 1: deliberate panic in do_step at t = {time}");
        }
        let (k, d) = (values.real(Var::K), values.real(Var::D));
        let u = if values.boolean(Var::Flip) { -values.real(Var::U) } else { values.real(Var::U) };
        if u.abs() > 100.0 {
            ctx.warning(&format!("u = {u} is large"));
        }
        // Like the ACTCCS models' sub-step bound: refused before anything changes.
        if h > MAX_STEP {
            return Err(StepError::refused(ModelError::new(format!(
                "h = {h}: more than the {MAX_STEP} s this model steps at once"
            ))));
        }
        let values = &mut *ctx.values;
        let n = values.integer(Var::Substeps);
        let dt = h / f64::from(n);
        for _ in 0..n {
            let a = u - k * self.x - d * self.v;
            self.v += a * dt;
            self.x += self.v * dt;
        }
        self.steps += 1;
        self.write(values);
        if time + h > values.real(Var::ExplodeAt) {
            values.set_real(Var::Y, f64::NAN);
        }
        Ok(())
    }
}

/// The longest step the test model takes ([`StepError::Refused`] beyond).
pub const MAX_STEP: f64 = 10.0;

actccs_fmi2::export_fmu!(TestModel);
pub use fmi2_exports::*;

/// The FMI 3.0 entry points the same `export_fmu!` exported (tests/fmi3_state_machine.rs; the
/// other test binaries of this crate do not call them).
pub mod fmi3 {
    #[allow(unused_imports)]
    pub use super::fmi3_exports::*;
}

pub fn guid() -> CString {
    CString::new(actccs_fmi2::guid_of::<TestModel>()).unwrap()
}

// ---------------------------------------------------------------------------------------------
// The recording logger (its own file, so that a test binary with another model can use it).

#[path = "logger.rs"]
mod logger;
pub use logger::*;

// ---------------------------------------------------------------------------------------------
// The harness.

/// One instance with its recorder; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub name: String,
    pub rec: Box<Recorder>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: an instance is used by one thread at a time (FMI 2.0 allows distinct instances on
// distinct threads); the recorder is a Mutex.
unsafe impl Send for Fmu {}

impl Fmu {
    /// A Co-Simulation instance with logging off (errors and warnings are logged anyway).
    pub fn new(name: &str) -> Fmu {
        Fmu::with_options(name, None, false)
    }

    pub fn with_options(name: &str, resources: Option<&str>, logging_on: bool) -> Fmu {
        let rec = Box::<Recorder>::default();
        let callbacks = callbacks(&rec);
        let cname = CString::new(name).unwrap();
        let res = resources.map(|r| CString::new(r).unwrap());
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        let c = unsafe {
            fmi2Instantiate(
                cname.as_ptr(),
                fmi2CoSimulation,
                guid().as_ptr(),
                res.as_ref().map_or(null(), |r| r.as_ptr()),
                &*callbacks,
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed: {:#?}", rec.snapshot());
        Fmu { c, name: name.to_string(), rec, _callbacks: callbacks }
    }

    // --- log inspection -----------------------------------------------------------------------

    /// All records so far; checks that each came back with this instance's name and
    /// environment and went through "%s".
    pub fn logs(&self) -> Vec<Record> {
        let logs = self.rec.snapshot();
        let env = &*self.rec as *const Recorder as usize;
        for r in &logs {
            assert_eq!(r.env, env, "componentEnvironment changed: {r:?}");
            assert_eq!(r.instance, self.name, "wrong instance name: {r:?}");
            assert_eq!(r.format, "%s", "format is not \"%s\": {r:?}");
        }
        logs
    }

    pub fn clear_logs(&self) {
        self.rec.take();
    }

    /// Asserts that a message of `status` contains every needle.
    pub fn assert_logged(&self, status: fmi2Status, needles: &[&str]) {
        let logs = self.logs();
        let category = match status {
            s if s == fmi2OK => None,
            s if s == fmi2Warning => Some("logStatusWarning"),
            s if s == fmi2Fatal => Some("logStatusFatal"),
            _ => Some("logStatusError"),
        };
        assert!(
            logs.iter().any(|r| r.is(status)
                && category.is_none_or(|c| r.category == c)
                && needles.iter().all(|n| r.message.contains(n))),
            "no {} message containing {needles:?}; log: {logs:#?}",
            status.name().unwrap_or("(not an fmi2Status)")
        );
    }

    /// Asserts `got == fmi2Error` and an error message with the needles; clears the log.
    #[track_caller]
    pub fn expect_error(&self, got: fmi2Status, needles: &[&str]) {
        assert_eq!(got, fmi2Error, "expected fmi2Error for {needles:?}; log: {:#?}", self.logs());
        self.assert_logged(fmi2Error, needles);
        self.clear_logs();
    }

    /// Asserts `got == fmi2OK` and that nothing was logged with a status other than OK.
    #[track_caller]
    pub fn expect_ok(&self, got: fmi2Status) {
        let logs = self.logs();
        assert_eq!(got, fmi2OK, "log: {logs:#?}");
        assert!(logs.iter().all(|r| r.is(fmi2OK)), "unexpected messages: {logs:#?}");
    }

    pub fn errors(&self) -> Vec<Record> {
        self.logs().into_iter().filter(|r| !r.is(fmi2OK)).collect()
    }

    // --- lifecycle ----------------------------------------------------------------------------

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance.
        unsafe {
            fmi2SetupExperiment(
                self.c,
                fmi2False,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&self) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance.
        unsafe { fmi2Terminate(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance.
        unsafe { fmi2Reset(self.c) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    /// setupExperiment(0, no stop), enter and exit initialization, all fmi2OK.
    #[track_caller]
    pub fn init(&self) {
        self.expect_ok(self.setup(0.0, None));
        self.expect_ok(self.enter_init());
        self.expect_ok(self.exit_init());
    }

    /// `n` steps of `h` from `t0`; returns the bits of (y, dy) after each and the steps count.
    #[track_caller]
    pub fn run(&self, t0: f64, h: f64, n: usize) -> Vec<(u64, u64)> {
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let t = t0 + i as f64 * h;
            assert_eq!(self.do_step(t, h), fmi2OK, "step {i} at t = {t}: {:#?}", self.logs());
            let [y, dy] = self.reals([Var::Y, Var::Dy]);
            out.push((y.to_bits(), dy.to_bits()));
        }
        out
    }

    pub fn time(&self) -> f64 {
        let mut t = f64::NAN;
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        assert_eq!(unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) }, fmi2OK);
        t
    }

    // --- values -------------------------------------------------------------------------------

    pub fn set_real(&self, vars: &[impl actccs_fmi2::VarId], values: &[f64]) -> fmi2Status {
        assert_eq!(vars.len(), values.len());
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_integer(&self, vars: &[impl actccs_fmi2::VarId], values: &[i32]) -> fmi2Status {
        assert_eq!(vars.len(), values.len());
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_boolean(&self, vars: &[impl actccs_fmi2::VarId], values: &[bool]) -> fmi2Status {
        assert_eq!(vars.len(), values.len());
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        let values: Vec<fmi2Boolean> = values.iter().map(|b| *b as fmi2Boolean).collect();
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_string(&self, vars: &[impl actccs_fmi2::VarId], values: &[&str]) -> fmi2Status {
        assert_eq!(vars.len(), values.len());
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        let owned: Vec<CString> = values.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2SetString(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
    }

    pub fn get_real(&self, vars: &[impl actccs_fmi2::VarId]) -> (fmi2Status, Vec<f64>) {
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0000); vrs.len()];
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn get_integer(&self, vars: &[impl actccs_fmi2::VarId]) -> (fmi2Status, Vec<i32>) {
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        let mut out = vec![i32::MIN; vrs.len()];
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        let s = unsafe { fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn get_boolean(&self, vars: &[impl actccs_fmi2::VarId]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        let mut out = vec![-7; vrs.len()];
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        let s = unsafe { fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// The raw pointers fmi2GetString handed out.
    pub fn get_string_ptrs(
        &self,
        vars: &[impl actccs_fmi2::VarId],
    ) -> (fmi2Status, Vec<fmi2String>) {
        let vrs: Vec<_> = vars.iter().map(|v| vr(*v)).collect();
        let mut out = vec![null(); vrs.len()];
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        let s = unsafe { fmi2GetString(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    #[track_caller]
    pub fn reals<const N: usize>(&self, vars: [impl actccs_fmi2::VarId; N]) -> [f64; N] {
        let (s, v) = self.get_real(&vars);
        assert_eq!(s, fmi2OK, "fmi2GetReal {vars:?}: {:#?}", self.logs());
        v.try_into().unwrap()
    }
    #[track_caller]
    pub fn real(&self, var: impl actccs_fmi2::VarId) -> f64 {
        self.reals([var])[0]
    }
    #[track_caller]
    pub fn integer(&self, var: impl actccs_fmi2::VarId) -> i32 {
        let (s, v) = self.get_integer(&[var]);
        assert_eq!(s, fmi2OK, "fmi2GetInteger {var:?}: {:#?}", self.logs());
        v[0]
    }
    #[track_caller]
    pub fn boolean(&self, var: impl actccs_fmi2::VarId) -> fmi2Boolean {
        let (s, v) = self.get_boolean(&[var]);
        assert_eq!(s, fmi2OK, "fmi2GetBoolean {var:?}: {:#?}", self.logs());
        v[0]
    }
    #[track_caller]
    pub fn string(&self, var: impl actccs_fmi2::VarId) -> String {
        let (s, v) = self.get_string_ptrs(&[var]);
        assert_eq!(s, fmi2OK, "fmi2GetString {var:?}: {:#?}", self.logs());
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { CStr::from_ptr(v[0]) }.to_str().unwrap().to_string()
    }

    // --- FMU state ----------------------------------------------------------------------------

    pub fn get_state_into(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2GetFMUstate(self.c, state) }
    }
    #[track_caller]
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s = null_mut();
        assert_eq!(self.get_state_into(&mut s), fmi2OK, "{:#?}", self.logs());
        assert!(!s.is_null());
        s
    }
    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance; `state` is checked by the FMU.
        unsafe { fmi2SetFMUstate(self.c, state) }
    }
    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2FreeFMUstate(self.c, state) }
    }
    #[track_caller]
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut size = usize::MAX;
        assert_eq!(
            // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
            // holding the count passed.
            unsafe { fmi2SerializedFMUstateSize(self.c, state, &mut size) },
            fmi2OK,
            "{:#?}",
            self.logs()
        );
        let mut bytes = vec![0u8; size];
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        let s = unsafe {
            fmi2SerializeFMUstate(self.c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size)
        };
        assert_eq!(s, fmi2OK, "{:#?}", self.logs());
        bytes
    }
    pub fn deserialize_into(&self, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe {
            fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), state)
        }
    }
}

impl Fmu {
    /// fmi2FreeInstance now (instead of on drop); returns what was logged until then.
    pub fn free(mut self) -> Vec<Record> {
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2FreeInstance(self.c) };
        self.c = null_mut();
        self.rec.take()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `self.c` is this Fmu's live instance; the other pointers are NULL or locals
        // holding the count passed.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// Runs a fresh instance alone: parameters, `n` steps of `h`; the bits of (y, dy) per step.
pub fn solo_run(name: &str, k: f64, d: f64, u: f64, n: usize, h: f64) -> Vec<(u64, u64)> {
    let fmu = Fmu::new(name);
    fmu.expect_ok(fmu.set_real(&[Var::K, Var::D, Var::U], &[k, d, u]));
    fmu.init();
    fmu.run(0.0, h, n)
}
