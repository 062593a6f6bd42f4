//! The one FMI 2.0 Co-Simulation export layer of the ACTCCS FMUs.
//!
//! An FMU crate declares its variables with [`declare_variables!`], implements [`Model`] (two
//! functions of plain Rust on [`Values`]) and calls [`export_fmu!`]. This crate does the rest:
//! the C ABI, the state machine of FMI 2.0 §4.2.4, value-reference lookup and checking, logging
//! with the declared categories, FMU states and their serialization, and a `catch_unwind` at
//! every entry point so that no panic crosses into the importer. It knows no physics.

/// The generic FMI functions behind [`export_fmu!`]; not an API of its own (hidden from the docs):
/// every function is `unsafe` with the contract of the C function it implements.
#[doc(hidden)]
pub mod api;
pub mod export;
pub mod fmi3;
/// The FMI 2.0 C types, from the crate both the exporter and the importer use.
pub use actccs_fmi_sys::fmi2 as ffi;
pub mod fmu_state;
pub mod guid;
pub mod instance;
pub mod lifecycle;
pub mod logger;
/// The FMI 2.0 Model Exchange functions behind [`export_me_functions!`] (hidden like `api`).
#[doc(hidden)]
pub mod me;
pub mod me_export;
pub mod model;
pub mod names;
pub mod uri;
pub mod values;
pub mod variables;

/// The FMI 3.0 state table's rows, for the FMI 3.0 entry points.
pub use actccs_fmi2_spec::Function3;
/// The FMI 3.0 C types, for the FMI 3.0 entry points and their users.
pub use actccs_fmi_sys::fmi3 as ffi3;
pub use export::EXPORTED_FUNCTIONS;
pub use fmi3::EXPORTED_FUNCTIONS3;
pub use instance::{guid_of, Standard};
pub use me_export::EXPORTED_ME_FUNCTIONS;
pub use model::{Context, EventUpdate, MeInfo, Model, ModelError, StepError};
pub use names::FmiName;
pub use values::{Value, Values};
pub use variables::{
    type_code, validate_arrays, validate_table, Array, BooleanVar, Causality, Handle, Initial,
    IntegerVar, LogCategory, ModelInfo, RealVar, SetPhase, Start, StringVar, UnitDef, VarId,
    VarType, Variability, Variable, POSITIVE_MIN, UNITS,
};
