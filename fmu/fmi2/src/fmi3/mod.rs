//! The FMI 3.0 Co-Simulation interface of the same FMUs, beside FMI 2.0's: [`crate::export_fmu!`]
//! exports the fmi3 functions of [`api`] too, so one binary serves both archives (the names
//! differ, and an importer resolves only its standard's). The instance, the values, the model,
//! the logging and the FMU states are those of FMI 2.0 ([`crate::instance`]); what is FMI 3.0's
//! own is the state machine's table (`actccs-fmi2-spec`'s `fmi3_state`), the value references of
//! array variables ([`layout`]) and the C signatures.

#[doc(hidden)]
pub mod api;
pub mod export;
pub mod layout;
/// The FMI 3.0 Model Exchange functions (hidden like `api`).
#[doc(hidden)]
pub mod me;

pub use export::EXPORTED_FUNCTIONS3;
pub use layout::{variables3, Variable3};
