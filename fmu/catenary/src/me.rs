//! The Catenary's Model Exchange side (docs/model.md §3.8): the quasi-static wire
//! (`wire_model` = 0) with the contact laws 0, 1 and 2. The contact law is algebraic in the
//! inputs, so the only continuous states are the monitors' times t_loss and t_arcing; every
//! switch of the law, the restitution automaton or the monitors is an event indicator
//! ([`me_indicators`]) or a time event (monitor_from, a bounce contact's end), and the discrete
//! state changes in Event Mode only.

use actccs_fmi2::{Context, EventUpdate, ModelError};
use actccs_model::bounce::{airborne_outputs, v_nv, BounceParams, BounceState, Phase};
use actccs_model::catenary::{
    loss_rates, me_indicators, ContactInputs, ContactOutputs, ContactParams, ContactState, Line,
    Monitors,
};
use actccs_model::wire::setup::WireModel;
use serde::{Deserialize, Serialize};

use crate::{inputs, Setup, Var};

/// What Model Exchange freezes between events beside the contact's memory and the counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Modes {
    /// The stretch of smooth wire under the head ([`Line::smooth_stretch`]).
    stretch: (f64, f64),
    /// Whether the monitors count (t ≥ monitor_from and wire present).
    counting: bool,
    /// d t_loss/dt and d t_arcing/dt, 1 or 0 ([`loss_rates`]).
    rates: [f64; 2],
    /// contact_model 2: when the current impact's contact began and ends (s).
    contact_start: f64,
    contact_end: f64,
}

/// Refuses what the Model Exchange side does not have, naming the parameter and its value.
pub fn check_supported(wire_model: WireModel) -> Result<(), ModelError> {
    if wire_model == WireModel::Dynamic {
        return Err(ModelError::new(
            "wire_model = 1: the Catenary's Model Exchange side has the quasi-static wire only \
             (wire_model = 0; the dynamic wire's node count depends on wire_element and \
             wire_spans_*, while FMI 2.0 fixes numberOfContinuousStates; docs/model.md 3.8): \
             use it as Co-Simulation",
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
    setup: &Setup,
    out: &ContactOutputs,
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
    let (line, monitor_from) = (&setup.line, setup.monitor_from);
    let counting = monitors.count(time >= monitor_from, out);
    modes.stretch = line.smooth_stretch(now.x, now.v);
    modes.counting = counting;
    modes.rates = loss_rates(counting, out);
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
    out: &ContactOutputs,
    z: &mut [f64],
) {
    z.copy_from_slice(&me_indicators(line, modes.stretch, &inputs(ctx), out));
}

/// contact_model 2 (§3.7 in Model Exchange, §3.8): the outputs in the automaton's phase at
/// `time`, the head where the inputs put it; `law` is the sliding law at the inputs.
pub fn bounce_outputs(
    law: ContactOutputs,
    bounce: &BounceState,
    modes: &Modes,
    line: &Line,
    contact: &ContactParams,
    inputs: &ContactInputs,
    time: f64,
) -> ContactOutputs {
    if !law.wire_present || law.dewired {
        return law;
    }
    let phase = match bounce.phase {
        Phase::Sliding => return law,
        Phase::Contact { impact, .. } => {
            Phase::Contact { impact, clock: time - modes.contact_start }
        }
        flight => flight,
    };
    let w = line.wire_at(inputs.x);
    airborne_outputs(phase, &w, contact, inputs, inputs.z_head, inputs.v_head)
}

/// contact_model 2: the automaton's switch at an event at `time` (`law` the sliding law at the
/// inputs): sliding to flight where the head leaves the wire, flight to an impact's contact
/// where the gap closes (or sliding, slower than stick_velocity), the contact's end ΔT after
/// the impact (flight, or sliding if the head still presses the wire). Returns when the
/// current contact ends, the next time event.
pub fn bounce_event(
    law: &ContactOutputs,
    bounce: &mut BounceState,
    modes: &mut Modes,
    params: &BounceParams,
    line: &Line,
    inputs: &ContactInputs,
    time: f64,
) -> Option<f64> {
    if !law.wire_present || law.dewired {
        bounce.phase = Phase::Sliding;
        return None;
    }
    match bounce.phase {
        Phase::Sliding if !law.contact => bounce.phase = Phase::Flight,
        Phase::Flight if law.contact => {
            bounce.impacts += 1;
            let w = line.wire_at(inputs.x);
            // E4.2.9's approach velocity (ż4 + V_nv)₊.
            let u_plus = inputs.v_head + v_nv(inputs.v, w.slope);
            let impact = (u_plus > params.stick_velocity).then(|| params.impact(w.kc, u_plus));
            bounce.phase = match impact.flatten() {
                Some(impact) => {
                    bounce.last_impact = Some(impact);
                    modes.contact_start = time;
                    modes.contact_end = time + impact.duration;
                    Phase::Contact { impact, clock: 0.0 }
                }
                None => Phase::Sliding,
            };
        }
        Phase::Contact { .. } if time >= modes.contact_end => {
            bounce.phase = if law.contact { Phase::Sliding } else { Phase::Flight };
        }
        _ => {}
    }
    matches!(bounce.phase, Phase::Contact { .. }).then_some(modes.contact_end)
}
