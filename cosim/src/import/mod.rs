//! The import layer of the master: FMI 2.0 and FMI 3.0 Co-Simulation FMUs from a .fmu file
//! (FMI 3.0 in [`fmi3`]; both behind [`AnyFmu`] and [`AnySlave`]), and FMI 2.0 Model Exchange
//! FMUs, which `crate::model_exchange` integrates behind the same [`Slave`].
//!
//! [`Fmu::open`] unzips the archive into a private temporary folder, parses
//! modelDescription.xml ([`ModelDescription`]) and loads the shared library with all 34 FMI 2.0
//! Co-Simulation functions. [`Fmu::instantiate`] creates a [`Slave`], a safe handle on one
//! instance: every FMI call returns `Result<_, FmiError>`, with the messages the FMU logged
//! during the failing call; other messages are kept until [`Slave::take_log`].
//!
//! Lifetimes: each Slave holds the library (and the unzipped folder) alive, so a Slave may
//! outlive its Fmu; the folder is removed once the Fmu and all its Slaves are dropped.

pub mod any;
pub mod call_args;
pub mod error;
pub mod fmi3;
pub mod fmu;
pub mod fmu_state;
pub mod libpython;
pub mod logger;
pub mod model_description;
/// Raw FMI calls in any order: the one layer of FFI calls, under `Slave` and the conformance
/// tools (`actccs check`, tests); no rules of its own.
pub mod raw;
pub mod scratch;

pub use actccs_fmi2_spec::{Initial, VarType, Variability};
pub use any::{connection_type, read_description, AnyFmu, AnySlave};
pub use call_args::CallArgs;
pub use error::{FmiError, ImportError, Status};
pub use fmu::{CallLogger, CallRecord, Fmu, FmuState, Slave};
pub use logger::LogRecord;
pub use model_description::{
    Causality, CoSimulation, DefaultExperiment, EnumerationItem, EnumerationType, FmiType,
    ModelDescription, ModelExchange, ScalarVariable, Unknown,
};
