//! The Catenary's Model Exchange side (docs/model.md §3.8): the quasi-static wire
//! (`wire_model` = 0) with the contact laws 0 and 1. The contact law is algebraic in the
//! inputs, so the only continuous states are the monitors' times t_loss and t_arcing; every
//! switch of the law or the monitors is an event indicator ([`me_indicators`]) or the time
//! event at monitor_from, and the discrete state changes in Event Mode only.

use actccs_fmi2::{Context, EventUpdate, ModelError};
use actccs_model::catenary::{
    loss_rates, me_indicators, ContactModel, ContactState, Line, Monitors,
};
use actccs_model::wire::setup::WireModel;
use serde::{Deserialize, Serialize};

use crate::{inputs, Var};

/// What Model Exchange freezes between events beside the contact's memory and the counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Modes {
    /// The stretch of smooth wire under the head ([`Line::smooth_stretch`]).
    stretch: (f64, f64),
    /// Whether the monitors count (t ≥ monitor_from and wire present).
    counting: bool,
    /// d t_loss/dt and d t_arcing/dt, 1 or 0 ([`loss_rates`]).
    rates: [f64; 2],
}

/// Refuses what the Model Exchange side does not have, naming the parameter and its value.
pub fn check_supported(wire_model: WireModel, contact: ContactModel) -> Result<(), ModelError> {
    if wire_model == WireModel::Dynamic {
        return Err(ModelError::new(
            "wire_model = 1: the Catenary's Model Exchange side has the quasi-static wire only \
             (wire_model = 0; the dynamic wire's node count depends on wire_element and \
             wire_spans_*, while FMI 2.0 fixes numberOfContinuousStates; docs/model.md 3.8): \
             use it as Co-Simulation",
        ));
    }
    if contact == ContactModel::Restitution {
        return Err(ModelError::new(
            "contact_model = 2: the restitution automaton has no Model Exchange side yet \
             (docs/model.md 3.8): use contact_model 0 or 1, or the FMU as Co-Simulation",
        ));
    }
    Ok(())
}

impl Modes {
    /// The derivatives of t_loss and t_arcing between events.
    pub fn rates(&self) -> [f64; 2] {
        self.rates
    }
}

/// The event update at `time` (fmi2NewDiscreteStates): the contact's memory, the counts and the
/// modes from the outputs at the event. Returns the next time event (monitor_from, if ahead).
pub fn update(
    ctx: &Context<'_>,
    time: f64,
    line: &Line,
    monitor_from: f64,
    out: &actccs_model::catenary::ContactOutputs,
    state: &mut ContactState,
    monitors: &mut Monitors,
    modes: &mut Modes,
) -> EventUpdate {
    let now = inputs(ctx);
    if out.dewired && !state.dewired {
        ctx.warning(&format!(
            "de-wired at t = {time} s, x = {} m: the head arrived {:.3} m above the wire",
            now.x, out.gap
        ));
    }
    *state = ContactState::after(out);
    let counting = monitors.count(time >= monitor_from, out);
    *modes = Modes {
        stretch: line.smooth_stretch(now.x, now.v),
        counting,
        rates: loss_rates(counting, out),
    };
    EventUpdate {
        next_time: (time < monitor_from).then_some(monitor_from),
        ..EventUpdate::default()
    }
}

/// The monitors as the outputs show them between events: the times are the continuous states
/// (as the importer set them), gap_max includes the gap now while counting.
pub fn monitors_now(ctx: &Context<'_>, monitors: &Monitors, modes: &Modes, gap: f64) -> Monitors {
    let mut now = monitors.clone();
    now.t_loss = ctx.values.real(Var::TLoss);
    now.t_arcing = ctx.values.real(Var::TArcing);
    if modes.counting {
        now.gap_max = now.gap_max.max(gap);
    }
    now
}

/// The indicators at the inputs now (see [`me_indicators`]).
pub fn indicators(
    ctx: &Context<'_>,
    line: &Line,
    modes: &Modes,
    out: &actccs_model::catenary::ContactOutputs,
    z: &mut [f64],
) {
    z.copy_from_slice(&me_indicators(line, modes.stretch, &inputs(ctx), out));
}
