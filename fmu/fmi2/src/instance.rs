//! One instance of an FMU: the model plus the FMI bookkeeping the standard asks for.

use std::ffi::CString;
use std::path::PathBuf;

use crate::ffi::{fmi2OK, fmi2Status};
use crate::fmu_state::Snapshot;
use crate::guid::{fnv1a, guid};
use crate::lifecycle::LifeState;
use crate::logger::Logger;
use crate::model::{Context, Model, ModelError, StepError};
use crate::values::{Value, Values};
use crate::variables::{Causality, VarType};

/// Which standard's functions made an instance, and so may use it: an instance of
/// fmi2Instantiate handed to fmi3DoStep (the same binary exports both) is refused as foreign.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// Which of FMI 2.0's two interfaces an instance was made for (fmi2Instantiate's fmuType):
/// it picks the state table its calls are checked against, and what fmi2ExitInitializationMode
/// leads to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

/// `repr(C)` so that `magic` is the first word: [`Instance::from_ptr`] reads only that word of a
/// pointer before trusting it (Rust's default layout may move the field anywhere).
#[repr(C)]
pub struct Instance<M: Model> {
    /// Identifies a live instance of this model, so a pointer of another FMU, or one that was
    /// already freed and reused, is refused instead of being used as ours. Must stay first.
    magic: u64,
    pub(crate) logger: Logger,
    pub(crate) state: LifeState,
    pub(crate) values: Values,
    pub(crate) model: M,
    /// The current communication point.
    pub(crate) time: f64,
    pub(crate) stop_time: Option<f64>,
    /// What the last fmi2DoStep returned, for fmi2GetStatus(fmi2DoStepStatus).
    pub(crate) last_step_status: fmi2Status,
    /// A value was set in initialization mode since the model last computed its outputs.
    pub(crate) init_dirty: bool,
    /// What fmi2GetString handed out; valid until the next fmi2GetString call (FMI 2.0 §2.1.7).
    pub(crate) string_buffers: Vec<CString>,
    /// FMU states created by or deserialized into this instance and not yet freed.
    pub(crate) snapshots: Vec<*mut Snapshot<M>>,
    pub(crate) resource_dir: Option<PathBuf>,
    /// Indices of the Real variables that must stay finite (all but inputs and parameters), in
    /// table order: what [`Instance::check_outputs`] looks at after every step.
    checked_outputs: Vec<usize>,
    /// FMI 3.0 only (empty for FMI 2.0): by value reference, how many rows of the table the
    /// FMI 3.0 variable of that reference spans (1, an array's length, or 0 for a row inside an
    /// array, which is no FMI 3.0 variable): `crate::fmi3::layout`.
    pub(crate) extents: Vec<u32>,
    pub(crate) interface: Interface,
    /// Model Exchange: a state, an input or the time changed since [`Model::me_evaluate`] last
    /// ran, so outputs, derivatives and indicators must be computed again before one is read.
    pub(crate) me_dirty: bool,
    /// Model Exchange: the event indicators of the last [`Model::me_evaluate`].
    pub(crate) indicators: Vec<f64>,
    /// Model Exchange: the table rows of each (state, derivative) of [`crate::MeInfo::states`].
    pub(crate) me_rows: Vec<(usize, usize)>,
}

/// The magic number of instances of `M` made by `standard`'s functions.
pub(crate) fn magic_of<M: Model>(standard: Standard) -> u64 {
    let seed = match standard {
        Standard::Fmi2 => 0x5eed,
        Standard::Fmi3 => 0x5eed_0003,
    };
    fnv1a(M::INFO.identifier.as_bytes(), seed)
}

/// The GUID the binary of `M` answers to (also written into its modelDescription.xml).
pub fn guid_of<M: Model>() -> String {
    guid(&M::INFO, M::VARIABLES)
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(
        standard: Standard,
        interface: Interface,
        logger: Logger,
        resource_dir: Option<PathBuf>,
    ) -> Instance<M> {
        Instance {
            magic: magic_of::<M>(standard),
            logger,
            state: LifeState::Instantiated,
            values: Values::from_table(M::VARIABLES),
            model: M::default(),
            time: 0.0,
            stop_time: None,
            last_step_status: fmi2OK,
            init_dirty: true,
            string_buffers: Vec::new(),
            snapshots: Vec::new(),
            resource_dir,
            checked_outputs: M::VARIABLES
                .iter()
                .enumerate()
                .filter(|(_, v)| {
                    v.var_type() == VarType::Real
                        && v.causality != Causality::Input
                        && v.causality != Causality::Parameter
                })
                .map(|(i, _)| i)
                .collect(),
            extents: match standard {
                Standard::Fmi2 => Vec::new(),
                Standard::Fmi3 => crate::fmi3::layout::instance_extents::<M>(
                    interface == Interface::ModelExchange,
                ),
            },
            interface,
            me_dirty: true,
            indicators: vec![0.0; M::MODEL_EXCHANGE.map_or(0, |me| me.event_indicators)],
            me_rows: crate::me::state_rows::<M>(),
        }
    }

    /// Resolves an fmi2Component (or fmi3Instance) to our instance made by `standard`'s
    /// functions, or `None` for NULL or a foreign pointer.
    ///
    /// # Safety
    /// `c` must be NULL or a pointer returned by fmi2Instantiate or an fmi3Instantiate* of some
    /// FMU that has not been freed; reading its first word is then defined, and the magic number
    /// tells ours apart.
    pub(crate) unsafe fn from_ptr<'a>(
        c: *mut std::ffi::c_void,
        standard: Standard,
    ) -> Option<&'a mut Instance<M>> {
        if c.is_null() {
            return None;
        }
        // Read only the first word (the magic, by repr(C)) before making a reference: a foreign
        // object may be smaller than an Instance and is certainly not one. Unaligned read, as a
        // foreign pointer need not be 8-aligned.
        // SAFETY: `c` points to a live object of some FMU (contract), at least one word long.
        let magic = unsafe { std::ptr::read_unaligned(c as *const u64) };
        if magic != magic_of::<M>(standard) {
            return None;
        }
        // SAFETY: the magic says this is a live Instance<M> (retire() clears it before the free).
        Some(unsafe { &mut *(c as *mut Instance<M>) })
    }

    pub(crate) fn retire(&mut self) {
        self.magic = 0;
    }

    pub fn resource_dir(&self) -> Option<&PathBuf> {
        self.resource_dir.as_ref()
    }

    /// Runs the model's initialization and checks what it produced.
    pub(crate) fn initialize(&mut self, last: bool) -> Result<(), String> {
        let mut ctx = Context { values: &mut self.values, logger: &self.logger };
        self.model.initialize(&mut ctx, last).map_err(|e| e.to_string())?;
        self.init_dirty = false;
        self.me_dirty = true;
        self.check_outputs(|| "initialization".to_string())
    }

    /// Advances the model by one communication step.
    pub(crate) fn step(&mut self, time: f64, h: f64) -> Result<(), StepError> {
        let mut ctx = Context { values: &mut self.values, logger: &self.logger };
        self.model.do_step(&mut ctx, time, h)?;
        self.check_outputs(|| format!("the step from t = {time} by {h}"))
            .map_err(|message| StepError::Failed(ModelError::new(message)))
    }

    /// Model Exchange: computes outputs, derivatives and event indicators at the current time,
    /// states and inputs ([`Model::me_evaluate`]) and checks what it produced.
    pub(crate) fn evaluate_me(&mut self) -> Result<(), String> {
        let mut ctx = Context { values: &mut self.values, logger: &self.logger };
        self.model
            .me_evaluate(&mut ctx, self.time, &mut self.indicators)
            .map_err(|e| e.to_string())?;
        let time = self.time;
        self.check_outputs(|| format!("the evaluation at t = {time}"))?;
        if let Some(z) = self.indicators.iter().find(|z| !z.is_finite()) {
            return Err(format!("an event indicator is {z} at t = {time}"));
        }
        self.me_dirty = false;
        Ok(())
    }

    /// Model Exchange: the event update at the current time ([`Model::me_event_update`]).
    pub(crate) fn update_events(&mut self) -> Result<crate::model::EventUpdate, String> {
        let mut ctx = Context { values: &mut self.values, logger: &self.logger };
        self.model.me_event_update(&mut ctx, self.time).map_err(|e| e.to_string())
    }

    /// A non-finite output is an error, never a silent NaN handed to the importer. `when` is
    /// only formatted on failure: this runs after every step, which must not allocate.
    /// The same as `Values::first_non_finite_output` (the values always have the table's types),
    /// looking only at the variables that can be non-finite.
    fn check_outputs(&self, when: impl FnOnce() -> String) -> Result<(), String> {
        // The common case in one pass without a branch per value; only on failure is the first
        // non-finite value looked for, to name it.
        if all_finite(self.checked_outputs.iter().map(|&i| match self.values.get(i) {
            Some(Value::Real(v)) => *v,
            _ => 0.0,
        })) {
            return Ok(());
        }
        let first = self.checked_outputs.iter().find_map(|&i| match self.values.get(i) {
            Some(Value::Real(v)) if !v.is_finite() => Some((&M::VARIABLES[i], *v)),
            _ => None,
        });
        match first {
            None => Ok(()),
            Some((var, value)) => Err(format!(
                "{} = {value} after {}: the model diverged or got inconsistent inputs",
                var.name,
                when()
            )),
        }
    }

    /// Back to the state right after fmi2Instantiate (fmi2Reset). FMU states stay valid.
    pub(crate) fn reset(&mut self) {
        self.state = LifeState::Instantiated;
        self.values = Values::from_table(M::VARIABLES);
        self.model = M::default();
        self.time = 0.0;
        self.stop_time = None;
        self.last_step_status = fmi2OK;
        self.init_dirty = true;
        self.me_dirty = true;
    }
}

impl<M: Model> Drop for Instance<M> {
    fn drop(&mut self) {
        for snapshot in self.snapshots.drain(..) {
            // SAFETY: every pointer in `snapshots` came from Box::into_raw and is removed from
            // the list when freed, so each is dropped exactly once.
            drop(unsafe { Box::from_raw(snapshot) });
        }
    }
}

/// Whether every value is finite, without a branch per value: x − x is +0 for a finite x and
/// NaN for ±∞ and NaN, so the sum is NaN exactly when one of them is not finite.
#[inline]
#[allow(clippy::eq_op)] // v − v is the point: 0 or NaN
fn all_finite(values: impl Iterator<Item = f64>) -> bool {
    !values.map(|v| v - v).sum::<f64>().is_nan()
}

#[cfg(test)]
mod all_finite_tests {
    use super::all_finite;

    #[test]
    fn every_non_finite_value_is_caught_and_no_finite_one() {
        let finite = [0.0, -0.0, 1.0, -3.5, f64::MAX, f64::MIN, f64::MIN_POSITIVE, 5e-324];
        assert!(all_finite(finite.into_iter()));
        assert!(all_finite(std::iter::empty()));
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN] {
            for at in 0..=finite.len() {
                let mut v = finite.to_vec();
                v.insert(at, bad);
                assert!(!all_finite(v.into_iter()), "{bad} at {at}");
            }
        }
        // Two infinities of the same sign, whose plain sum would stay +inf (not NaN): x − x is
        // what catches them.
        assert!(!all_finite([f64::INFINITY, f64::INFINITY, 1.0].into_iter()));
    }
}
