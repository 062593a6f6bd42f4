//! The trolleybus contact wire and the pantograph–wire contact law (docs/model.md §3).
//!
//! * [`SpanParams`], [`hardware_k_min`]: one span's parameters (§3.1, §3.5, Table 4.4.3).
//! * [`Line`]: the layout along x (§3.2) and the free wire at any x ([`Line::wire_at`]).
//! * [`contact()`]: the spring–damper contact law, hybrid or normal (§3.3), with the gap and the
//!   de-wirement risk rank (§3.4, Table 4.4.1); [`Monitors`]: the running counts of §3.4.
//!
//! Coordinates (docs/model.md §1): x along the line, 0 at a support; vertical displacements positive
//! upward, so the sag Zc is ≤ 0.
//!
//! One job per module: `span` the shape of one span, `line` the layout along x and its
//! serialized form, `contact` the contact law, `events` what switches in it (Model Exchange's
//! event indicators), `monitors` the gap's risk rank and the running
//! counts. Everything is re-exported here, so `catenary::X` is the one public path.

mod contact;
mod events;
mod line;
mod monitors;
mod span;
#[cfg(test)]
mod test_support;

pub use contact::{
    contact, contact_forces, contact_from, contact_step, free_wire, ContactForces, ContactInputs,
    ContactModel, ContactOutputs, ContactParams, ContactState, FreeWire, DEFAULT_CAPTURE_HEIGHT,
};
pub use events::{indicators as me_indicators, INDICATORS as ME_INDICATORS};
pub use line::{Line, LineLayout, LineParams, Piece, SectionLayout};
pub use monitors::{loss_rates, risk_rank, MonitorParams, Monitors, ARCING_GAP, RISK_GAPS};
pub use span::{hardware_k_min, SpanParams, WirePoint, DEFAULT_SUPPORT_WIDTH};
