//! What an FMU implements to be served by this layer: its description, its variables, and two
//! functions of the physics. It never sees a C pointer.

use serde::{de::DeserializeOwned, Serialize};

use crate::logger::Logger;
use crate::values::Values;
use crate::variables::{ModelInfo, Variable};

/// One FMU's model: the part of an instance that is not FMI bookkeeping.
///
/// `Default` is the state right after instantiation; `Clone` and serde give FMU states.
pub trait Model: Default + Clone + Serialize + DeserializeOwned + 'static {
    const INFO: ModelInfo;
    const VARIABLES: &'static [Variable];

    /// Computes the initial state and the outputs from the current parameters and inputs.
    ///
    /// Called in initialization mode whenever a value is read after one was set (`last` false:
    /// the importer may still be propagating values, so a missing input is not yet an error),
    /// and once more at fmi2ExitInitializationMode (`last` true: the state is final).
    fn initialize(&mut self, ctx: &mut Context<'_>, last: bool) -> Result<(), String>;

    /// Advances from `time` by `h` (> 0) with the inputs in `ctx` held, and writes the outputs.
    fn do_step(&mut self, ctx: &mut Context<'_>, time: f64, h: f64) -> Result<(), StepError>;

    /// Checks a model decoded by fmi2DeSerializeFMUstate before an instance may use it. The
    /// bytes may not be ones this FMU wrote (the checksum guards against corruption, not
    /// forgery), so whatever `initialize` validated must be validated again here, and anything
    /// derived from it must match what it derives.
    fn check_restored(&self) -> Result<(), String>;
}

/// Why fmi2DoStep did not complete, with the message logged.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step cannot be taken as asked (e.g. it would need more solver steps than allowed)
    /// and nothing changed: fmi2Discard, fmi2LastSuccessfulTime is the step's start, and the
    /// importer may retry with a shorter step.
    Refused(String),
    /// The model failed part-way: fmi2Error, the instance moves to the Error state (FMI 2.0
    /// §4.2.4).
    Failed(String),
}

impl From<String> for StepError {
    fn from(message: String) -> Self {
        StepError::Failed(message)
    }
}

impl From<&str> for StepError {
    fn from(message: &str) -> Self {
        StepError::Failed(message.to_string())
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
