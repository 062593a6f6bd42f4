//! What an FMU implements to be served by this layer: its description, its variables, and two
//! functions of the physics. It never sees a C pointer.

use std::fmt;

use serde::{de::DeserializeOwned, Serialize};

use crate::logger::Logger;
use crate::values::Values;
use crate::variables::{Array, ModelInfo, Variable};

/// One FMU's model: the part of an instance that is not FMI bookkeeping.
///
/// `Default` is the state right after instantiation; `Clone` and serde give FMU states.
pub trait Model: Default + Clone + Serialize + DeserializeOwned + 'static {
    const INFO: ModelInfo;
    const VARIABLES: &'static [Variable];
    /// The runs of [`Model::VARIABLES`] that FMI 3.0 shows as one array variable each (FMI 2.0,
    /// which has no arrays, shows their rows one by one). None by default.
    const ARRAYS: &'static [Array] = &[];

    /// Computes the initial state and the outputs from the current parameters and inputs.
    ///
    /// Called in initialization mode whenever a value is read after one was set (`last` false:
    /// the importer may still be propagating values, so a missing input is not yet an error),
    /// and once more at fmi2ExitInitializationMode (`last` true: the state is final).
    fn initialize(&mut self, ctx: &mut Context<'_>, last: bool) -> Result<(), ModelError>;

    /// Advances from `time` by `h` (> 0) with the inputs in `ctx` held, and writes the outputs.
    fn do_step(&mut self, ctx: &mut Context<'_>, time: f64, h: f64) -> Result<(), StepError>;

    /// Checks a model decoded by fmi2DeSerializeFMUstate before an instance may use it. The
    /// bytes may not be ones this FMU wrote (the checksum guards against corruption, not
    /// forgery), so whatever `initialize` validated must be validated again here, and anything
    /// derived from it must match what it derives.
    fn check_restored(&self) -> Result<(), ModelError>;

    /// The FMU's Model Exchange side, or `None` (the default) for a Co-Simulation-only FMU:
    /// its modelDescription.xml then has no `<ModelExchange>` and fmi2Instantiate refuses
    /// fmi2ModelExchange. With `Some`, the model implements [`Model::me_evaluate`] (and
    /// [`Model::me_event_update`] if it has discrete states or time events); `do_step` and its
    /// fixed-step integrator stay what the Co-Simulation side runs.
    const MODEL_EXCHANGE: Option<MeInfo> = None;

    /// Model Exchange: the model at `time` with the continuous states as the variables of
    /// [`MeInfo::states`] hold them and the inputs in `ctx`. Writes every output and every
    /// derivative variable of [`MeInfo::states`] into `ctx`, and the event indicators into
    /// `indicators` ([`MeInfo::event_indicators`] of them). It may not change the model's
    /// discrete state: between events that is frozen (FMI 2.0 §3.1); it changes only in
    /// [`Model::me_event_update`].
    fn me_evaluate(
        &mut self,
        _ctx: &mut Context<'_>,
        _time: f64,
        _indicators: &mut [f64],
    ) -> Result<(), ModelError> {
        Err(ModelError::new(format!("{} has no Model Exchange side", Self::INFO.identifier)))
    }

    /// Model Exchange, in Event Mode (fmi2NewDiscreteStates) after [`Model::me_evaluate`] at
    /// the event: updates the discrete state (e.g. which side of a switch the model is on) and
    /// says when the next time event is. The default: no discrete state, no time event.
    fn me_event_update(
        &mut self,
        _ctx: &mut Context<'_>,
        _time: f64,
    ) -> Result<EventUpdate, ModelError> {
        Ok(EventUpdate::default())
    }
}

/// What a Model Exchange FMU declares beside its variables.
#[derive(Debug, Clone, Copy)]
pub struct MeInfo {
    /// The continuous states, in the order of the state vector: (state variable, its
    /// derivative variable), by name in [`Model::VARIABLES`]; both Real and continuous, and
    /// the derivatives in table order (`<Derivatives>` lists them by ascending index; the
    /// modelDescription writer refuses another order).
    pub states: &'static [(&'static str, &'static str)],
    /// The number of event indicators [`Model::me_evaluate`] writes.
    pub event_indicators: usize,
    /// The nominal value of each state, in the same order (fmi2GetNominalsOfContinuousStates):
    /// its magnitude, for the importer's absolute tolerance.
    pub nominals: &'static [f64],
}

/// The outcome of [`Model::me_event_update`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventUpdate {
    /// The model changed a continuous state at the event (valuesOfContinuousStatesChanged).
    pub states_changed: bool,
    /// Another round of fmi2NewDiscreteStates is needed at the same time instant.
    pub again: bool,
    /// The next time event, if any.
    pub next_time: Option<f64>,
}

/// Why a model cannot initialize, step or take a restored state: a message that names the
/// variable as declared and its value (the export layer logs it with the function's name).
///
/// Any `std::error::Error` converts with `?` (the physics crate's errors among them), so the
/// FMU crates need no `.map_err(|e| e.to_string())`. It is deliberately not an `Error` itself:
/// that blanket conversion would otherwise overlap with `From<T> for T`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    message: String,
}

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        ModelError { message: message.into() }
    }

    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl<E: std::error::Error> From<E> for ModelError {
    fn from(error: E) -> Self {
        ModelError::new(error.to_string())
    }
}

/// Why fmi2DoStep did not complete, with the message logged.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step cannot be taken as asked (e.g. it would need more solver steps than allowed)
    /// and nothing changed: fmi2Discard, fmi2LastSuccessfulTime is the step's start, and the
    /// importer may retry with a shorter step.
    Refused(ModelError),
    /// The model failed part-way: fmi2Error, the instance moves to the Error state (FMI 2.0
    /// §4.2.4).
    Failed(ModelError),
}

impl StepError {
    /// A refusal (fmi2Discard) for any error: `.map_err(StepError::refused)`.
    pub fn refused(error: impl Into<ModelError>) -> Self {
        StepError::Refused(error.into())
    }
}

impl From<ModelError> for StepError {
    fn from(error: ModelError) -> Self {
        StepError::Failed(error)
    }
}

impl<E: std::error::Error> From<E> for StepError {
    fn from(error: E) -> Self {
        StepError::Failed(error.into())
    }
}

/// The model's view of its instance: the values and the logger.
pub struct Context<'a> {
    pub values: &'a mut Values,
    pub(crate) logger: &'a Logger,
}

impl Context<'_> {
    /// A message in category logEvents (mode changes, initialization results).
    pub fn event(&self, message: &str) {
        self.logger.event(message);
    }

    /// A warning (fmi2Warning, category logStatusWarning); the call still returns fmi2OK.
    pub fn warning(&self, message: &str) {
        self.logger.warning(message);
    }
}
