//! The FMI 2.0 standard's own tables, written once for every side of the interface: the
//! exporter that writes modelDescription.xml and answers the C calls (`actccs-fmi2`), and the
//! importer and conformance checker that read and drive anyone's FMU (`actccs-cosim`).
//!
//! * [`names`]: each enumeration's spelling in modelDescription.xml (FMI 2.0 §2.2.7) and back,
//!   and the fmi2Status names.
//! * [`combinations`]: the §2.2.7 table of allowed causality/variability combinations and the
//!   `initial` values each allows.
//! * [`state`]: the Co-Simulation state machine (§4.2.4): which function is allowed in which
//!   state.
//! * [`me_state`]: the Model Exchange state machine (§3.2.3), for the same FMUs' Model
//!   Exchange side.
//! * [`fmi3_state`]: the FMI 3.0 Co-Simulation state machine (§4.2) the same way, for the FMI 3.0
//!   export of the same FMUs.
//! * [`fmi3_me_state`]: the FMI 3.0 Model Exchange state machine (§3.2), for their FMI 3.0 Model
//!   Exchange side.
//!
//! No dependencies and no code of any FMU: it is the standard, not an implementation of it.
#![forbid(unsafe_code)]

pub mod combinations;
pub mod fmi3_me_state;
pub mod fmi3_state;
pub mod me_state;
pub mod names;
pub mod state;

pub use combinations::{combination, Case};
pub use fmi3_me_state::{MeFunction3, MeState3};
pub use fmi3_state::{Function3, State3};
pub use me_state::{MeCall, MeFunction, MeState};
pub use names::{status_name, Causality, FmiName, Initial, VarType, Variability};
pub use state::{Function, State};
