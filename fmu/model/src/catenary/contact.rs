//! The pantograph–wire contact law (docs/model.md §3.3) and the de-wired state of §3.4.

use serde::{Deserialize, Serialize};

use super::line::Line;
use super::monitors::risk_rank;
use super::span::WirePoint;
use crate::bounce::{BounceParams, BounceState};
use crate::error::ModelError;
use crate::param_table::{IntegerChoice, Param};

// ---------------------------------------------------------------------------------------------
// Contact law
// ---------------------------------------------------------------------------------------------

/// `contact_model` (§3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactModel {
    /// Bilateral (thesis chapter 3): the head stays glued to the wire.
    Normal = 0,
    /// Unilateral Kelvin–Voigt (thesis chapter 4, E10): separation, flight and re-impact.
    Hybrid = 1,
    /// The thesis's restitution bounce model (4.2, docs/model.md §3.7): the `Hybrid` law while
    /// the head slides, and the automaton of [`crate::bounce`] from separation to sticking.
    Restitution = 2,
}

impl ContactModel {
    /// The FMU's Integer parameter `contact_model`.
    pub fn from_i32(v: i32) -> Result<ContactModel, ModelError> {
        match v {
            0 => Ok(ContactModel::Normal),
            1 => Ok(ContactModel::Hybrid),
            2 => Ok(ContactModel::Restitution),
            _ => Err(ModelError::new(format!(
                "contact_model = {v}: must be 0 (normal), 1 (hybrid) or 2 (restitution)"
            ))),
        }
    }
}

crate::parameters! {
    /// Contact parameters (§3.5). The field order is that of the FMU-state blobs (which a
    /// build with the same GUID must read alike); the Catenary's table splices the rows one by
    /// one in its own order.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct ContactParams {
        /// Contact damping (N·s/m), not in the thesis (E7); 0 is the thesis's undamped wire.
        pub c_w: f64 = Param::real("c_w", 0.0).unit("N.s/m").non_negative().describe("Contact damping to ground under the head, not in the thesis (docs/model.md E7, option; default 0: the pantograph damps itself, E24)"),
        /// H_cw, installation height of the wire at the supports (m).
        pub h_cw: f64 = Param::real("H_cw", 5.5).unit("m").positive().describe("Wire height at the supports above the road"),
        pub model: ContactModel = Param::integer("contact_model", 1).min(0.0).max(2.0).describe("0 normal (bilateral, chapter 3), 1 hybrid (unilateral Kelvin-Voigt, bouncing from the pantograph's dynamics), 2 restitution (thesis 4.2: free flight, contact of duration pi/omega_d, velocity jump E4.2.9, events inside the step; docs/model.md 3.6)"),
        /// How far above its static contact point (z_head − Zc) a head may arrive where the wire
        /// begins and still catch it (m, §3.4): higher, it passes above the wire and is de-wired.
        pub capture_height: f64 = Param::real("capture_height", DEFAULT_CAPTURE_HEIGHT).unit("m").non_negative().describe("Highest a head may arrive above its static contact point where the wire begins and still catch it; above: de-wired"),
    }
}

/// `contact_model` is an FMU Integer; a value without a model is an error naming it.
impl IntegerChoice for ContactModel {
    fn from_code(v: i32) -> Result<ContactModel, ModelError> {
        ContactModel::from_i32(v)
    }
}

/// The default [`ContactParams::capture_height`] (m): the depth of a trolley shoe's groove, a
/// few centimetres (an assumption, §3.4).
pub const DEFAULT_CAPTURE_HEIGHT: f64 = 0.05;

impl ContactParams {
    /// c_w finite and ≥ 0 (0 is the thesis's undamped wire, E7), h_cw finite and > 0,
    /// capture_height finite and ≥ 0.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.check_bounds()
    }
}

/// The catenary FMU's inputs (§3.3).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactInputs {
    /// Position of the head along the line (m).
    pub x: f64,
    /// Travel speed (m/s).
    pub v: f64,
    /// Head displacement z4 (m, perturbation coordinate of §4.3).
    pub z_head: f64,
    /// Head velocity ż4 (m/s).
    pub v_head: f64,
    /// Static uplift of the pantograph at this wire point (N, E3.2.18).
    pub f_static: f64,
}

/// The catenary FMU's outputs (§3.3, §3.4).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactOutputs {
    /// Force of the wire on the head, fed back to the pantograph (N).
    pub f_applied: f64,
    /// Physical contact force, ≥ 0 (N).
    pub f_contact: f64,
    /// Spring + damper force before any clipping (N).
    pub f_raw: f64,
    /// Spring part F_static + Kc·(z_head − Zc) (N); > 0 means penetration.
    pub f_s: f64,
    /// Zc (m).
    pub z_wire: f64,
    /// Zc' (1).
    pub dz_wire: f64,
    /// v·Zc' (m/s), the vertical speed of the wire point under the moving head.
    pub v_wire: f64,
    /// Kc (N/m).
    pub k_wire: f64,
    /// Free wire height H_cw + Zc (m).
    pub h_wire: f64,
    /// Head coordinate at which contact begins here, Zc − F_static/Kc (m).
    pub z_touch: f64,
    pub wire_present: bool,
    /// F_contact > 0.
    pub contact: bool,
    /// Distance from the head to the free wire (m): max(0, −F_s/Kc) below it; F_s/Kc, the
    /// head's height above the free wire, when de-wired.
    pub gap: f64,
    /// Table 4.4.1 rank, see [`risk_rank`]; 5 when de-wired.
    pub risk: i32,
    /// The head is above the wire where there is wire (§3.4): no force, risk 5.
    pub dewired: bool,
}

/// What the contact remembers from one evaluation to the next (§3.4): whether the wire was
/// present (so that the point where it begins is seen) and whether the head is de-wired.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContactState {
    pub wire_before: bool,
    pub dewired: bool,
}

impl ContactState {
    /// On the wire and wired: what a run that starts under the wire starts with (a pantograph
    /// initialized on the wire is at its static contact point).
    pub const WIRED: ContactState = ContactState { wire_before: true, dewired: false };

    /// The state to start from given the first outputs: wired, with the wire as found.
    pub fn start(out: &ContactOutputs) -> ContactState {
        ContactState { wire_before: out.wire_present, dewired: false }
    }

    /// The state after an evaluation that gave `out`.
    pub fn after(out: &ContactOutputs) -> ContactState {
        ContactState { wire_before: out.wire_present, dewired: out.dewired }
    }
}

/// The free wire under the head as the catenary reports it to the pantograph (§3.3): what does
/// not depend on the head. Where the wire is absent: all 0 and h_wire = H_cw.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FreeWire {
    /// Zc (m).
    pub z_wire: f64,
    /// Zc' (1).
    pub dz_wire: f64,
    /// v·Zc' (m/s).
    pub v_wire: f64,
    /// Kc (N/m; 0 without wire).
    pub k_wire: f64,
    /// H_cw + Zc (m).
    pub h_wire: f64,
    /// The contact damping c_w where the wire is present, 0 where it is absent (N·s/m).
    pub c_wire: f64,
}

/// [`FreeWire`] at `wire` for a head travelling at `v`.
#[inline]
pub fn free_wire(wire: &WirePoint, params: &ContactParams, v: f64) -> FreeWire {
    if !wire.present {
        return FreeWire { h_wire: params.h_cw, ..FreeWire::default() };
    }
    FreeWire {
        z_wire: wire.zc,
        dz_wire: wire.slope,
        v_wire: v * wire.slope,
        k_wire: wire.kc,
        h_wire: params.h_cw + wire.zc,
        c_wire: params.c_w,
    }
}

/// The forces of the contact law (§3.3), N.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactForces {
    /// Spring part F_static + Kc·(z_head − Zc); > 0 means penetration.
    pub f_s: f64,
    /// F_s plus the damper c·(v_head − v_wire), before any clipping.
    pub f_raw: f64,
    /// Force of the wire on the head.
    pub f_applied: f64,
    /// Physical contact force, ≥ 0.
    pub f_contact: f64,
}

/// The contact law of §3.3 at a wire point where the wire is present (`wire.k_wire` > 0): the
/// head at `z_head`, `v_head` with static uplift `f_static`; unilateral (`Hybrid`) or bilateral
/// (`Normal`). Only `z_wire`, `k_wire`, `c_wire` and `v_wire` of `wire` are used. [`contact`]
/// and the pantograph's in-step contact coupling both evaluate the law here.
#[inline]
pub fn contact_forces(
    model: ContactModel,
    wire: &FreeWire,
    f_static: f64,
    z_head: f64,
    v_head: f64,
) -> ContactForces {
    // E3.2.20 with E4: the preload plus the wire spring; its sign is that of the penetration.
    let f_s = f_static + wire.k_wire * (z_head - wire.z_wire);
    // The damper acts on the relative normal velocity, wire slope included (E4.2.6–E4.2.9).
    let f_raw = f_s + wire.c_wire * (v_head - wire.v_wire);
    let (f_applied, f_contact) = match model {
        // Unilateral: no force at a distance (F_s ≤ 0), and the damper never pulls (max(0, ·)).
        // The restitution model slides with this law (§3.7).
        ContactModel::Hybrid | ContactModel::Restitution => {
            let f = if f_s > 0.0 { f_raw.max(0.0) } else { 0.0 };
            (f, f)
        }
        // Bilateral: the wire holds the head even under tension; only the push is reported.
        ContactModel::Normal => (f_raw, f_raw.max(0.0)),
    };
    ContactForces { f_s, f_raw, f_applied, f_contact }
}

/// The contact law of docs/model.md §3.3 and the gap/risk of §3.4 at one wire point, for a head
/// that is wired ([`ContactState::WIRED`]).
///
/// `wire` must come from [`Line::wire_at`](super::Line::wire_at) (Kc > 0 where the wire is present).
#[inline]
pub fn contact(wire: &WirePoint, params: &ContactParams, inputs: &ContactInputs) -> ContactOutputs {
    contact_from(wire, params, inputs, &ContactState::WIRED)
}

/// [`contact`] from the state of the previous evaluation (§3.4): where the wire begins, a head
/// more than `capture_height` above its static contact point (z_head − Zc) passes above the
/// wire and is de-wired; a de-wired head stays so while it is above the free wire (F_s > 0) and
/// gets no force from it: the wire never pushes a head from above. Back below the free wire it
/// is under the wire again and may rise into contact.
#[inline]
pub fn contact_from(
    wire: &WirePoint,
    params: &ContactParams,
    inputs: &ContactInputs,
    state: &ContactState,
) -> ContactOutputs {
    if !wire.present {
        // §3.3, "where the wire is absent": every force and wire quantity 0, h_wire = H_cw.
        return ContactOutputs { h_wire: params.h_cw, ..ContactOutputs::default() };
    }
    let free = free_wire(wire, params, inputs.v);
    let (zc, kc, v_wire) = (free.z_wire, free.k_wire, free.v_wire);
    let ContactForces { f_s, f_raw, mut f_applied, mut f_contact } =
        contact_forces(params.model, &free, inputs.f_static, inputs.z_head, inputs.v_head);
    let dewired = if state.wire_before {
        state.dewired && f_s > 0.0
    } else {
        inputs.z_head - zc > params.capture_height
    };
    let (gap, contact) = if dewired {
        (f_applied, f_contact) = (0.0, 0.0);
        (f_s / kc, false)
    } else {
        let contact = match params.model {
            // The head touches the wire while it presses it (F_s > 0, gap 0), even where the
            // damper's pull is clipped: separation is the head leaving the wire (§3.4).
            ContactModel::Hybrid | ContactModel::Restitution => f_s > 0.0,
            ContactModel::Normal => f_contact > 0.0,
        };
        ((-f_s / kc).max(0.0), contact)
    };
    ContactOutputs {
        f_applied,
        f_contact,
        f_raw,
        f_s,
        z_wire: zc,
        dz_wire: free.dz_wire,
        v_wire,
        k_wire: kc,
        h_wire: free.h_wire,
        z_touch: zc - inputs.f_static / kc,
        wire_present: true,
        contact,
        gap,
        risk: if dewired { 5 } else { risk_rank(gap, contact, true) },
        dewired,
    }
}

/// One communication step `h` of the quasi-static wire's contact from the inputs held at its
/// start: the §3.3 law ([`contact_from`]), and with the restitution model (`contact_model` = 2,
/// §3.7) the bounce automaton over the step, which may locate an impact or the end of a contact
/// inside it. `bounce` is left alone by the other models. The Catenary FMU's fmi2DoStep and the
/// monolithic reference both step the contact here.
pub fn contact_step(
    line: &Line,
    params: &ContactParams,
    bounce_params: &BounceParams,
    inputs: &ContactInputs,
    state: &ContactState,
    bounce: &mut BounceState,
    h: f64,
) -> ContactOutputs {
    let law = contact_from(&line.wire_at(inputs.x), params, inputs, state);
    if params.model != ContactModel::Restitution {
        return law;
    }
    crate::bounce::advance(bounce, law, line, params, bounce_params, inputs, h)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use crate::catenary::*;

    // --- contact law -----------------------------------------------------------------------

    #[test]
    fn hybrid_in_contact_is_spring_plus_damper() {
        let w = mid_span();
        // E7's damper (an option: the default is 0, E24).
        let p = ContactParams { c_w: 120.0, ..ContactParams::default() };
        // 1 mm above the free-wire sag, moving up at 0.1 m/s; mid-span slope 0 → v_wire = 0.
        let o = contact(&w, &p, &inputs(w.zc + 1e-3, 0.1));
        assert!(close(o.f_s, 75.0 + 1000.0 * 1e-3, 1e-9));
        assert!(close(o.f_raw, 76.0 + 120.0 * 0.1, 1e-9));
        assert_eq!((o.f_applied, o.f_contact), (o.f_raw, o.f_raw));
        assert!(o.contact && o.wire_present && o.risk == 0 && o.gap == 0.0);
        assert!(close(o.h_wire, 5.5 - 0.1047375, 1e-12));
        assert!(close(o.z_touch, w.zc - 0.075, 1e-12));
        assert_eq!((o.z_wire, o.k_wire), (w.zc, w.kc));
    }

    #[test]
    fn slope_enters_the_relative_velocity() {
        let w = Line::uniform(point()).unwrap().wire_at(0.0);
        let p = ContactParams { c_w: 120.0, ..ContactParams::default() };
        let o = contact(
            &w,
            &p,
            &ContactInputs { x: 0.0, v: 20.0, z_head: 0.0, v_head: 0.0, f_static: 75.0 },
        );
        assert!(close(o.dz_wire, -0.013965, 1e-9));
        assert!(close(o.v_wire, -0.2793, 1e-9));
        // Head at rest while the wire point drops at 0.279 m/s: the damper presses.
        assert!(close(o.f_raw, 75.0 + 120.0 * 0.2793, 1e-9));
    }

    #[test]
    fn hybrid_releases_and_normal_holds() {
        let w = mid_span();
        // With E7's damper c_w = 120 (an option; the default is 0, E24).
        let hybrid = ContactParams { c_w: 120.0, ..ContactParams::default() };
        let normal = ContactParams { model: ContactModel::Normal, ..hybrid };
        // Head 5 cm below z_touch, falling: F_s = 75 − 1000·0.125 = −50 N.
        let i = inputs(w.zc - 0.125, -0.2);
        let h = contact(&w, &hybrid, &i);
        assert!(close(h.f_s, -50.0, 1e-9) && close(h.f_raw, -74.0, 1e-9));
        assert_eq!((h.f_applied, h.f_contact), (0.0, 0.0), "no force at a distance");
        assert!(!h.contact && close(h.gap, 0.05, 1e-12) && h.risk == 5);
        let n = contact(&w, &normal, &i);
        assert!(close(n.f_applied, -74.0, 1e-9), "bilateral: the wire pulls the head");
        assert_eq!(n.f_contact, 0.0);
        assert!(!n.contact && close(n.gap, 0.05, 1e-12));
        // Touching (F_s > 0) but separating fast enough that F_raw < 0: hybrid gives 0, no
        // tension; the head still presses the wire (gap 0), so it is in contact: no separation,
        // no arc, no loss (§3.4, issue 15 item 4).
        let i = inputs(w.zc, -1.0);
        let h = contact(&w, &hybrid, &i);
        assert!(close(h.f_s, 75.0, 1e-9) && close(h.f_raw, -45.0, 1e-9));
        assert_eq!((h.f_applied, h.f_contact, h.gap, h.risk), (0.0, 0.0, 0.0, 0));
        assert!(h.contact);
        let n = contact(&w, &normal, &i);
        assert!(close(n.f_applied, -45.0, 1e-9) && n.f_contact == 0.0 && n.risk == 1);
        // In contact both models agree.
        let i = inputs(w.zc + 0.01, 0.3);
        assert_eq!(contact(&w, &hybrid, &i), contact(&w, &normal, &i));
    }

    #[test]
    fn a_head_arriving_above_the_wire_is_dewired_and_never_pushed_down() {
        // The wire begins at a support after a gap (x = 30): the head arrives 1.8 m above it.
        let l = line(r#"[{"gap": 30}]"#);
        let p = ContactParams::default();
        let w = l.wire_at(30.0);
        let mut state = ContactState { wire_before: false, dewired: false };
        let high = ContactInputs { x: 30.0, v: 14.0, z_head: 1.8, v_head: 0.0, f_static: 88.8 };
        let o = contact_from(&w, &p, &high, &state);
        assert!(o.dewired && !o.contact && o.risk == 5, "{o:?}");
        assert_eq!((o.f_applied, o.f_contact), (0.0, 0.0), "the wire never pushes from above");
        // gap: the head's height above the free wire, F_s/Kc = 1.8 + 88.8/3000.
        assert!(close(o.gap, 1.8 + 88.8 / 3000.0, 1e-12), "{}", o.gap);
        assert!(o.f_raw > 5000.0, "the raw law would have pushed it down with {} N", o.f_raw);
        state = ContactState::after(&o);
        // It stays de-wired while above the free wire, even coming down to touch it...
        let lower = ContactInputs { z_head: 0.0, x: 31.0, ..high };
        let o = contact_from(&l.wire_at(31.0), &p, &lower, &state);
        assert!(o.dewired && o.f_applied == 0.0 && o.risk == 5);
        state = ContactState::after(&o);
        // ...and is under the wire again once below it (F_s ≤ 0): then ordinary contact.
        let under = ContactInputs { z_head: -0.2, x: 32.0, ..high };
        let o = contact_from(&l.wire_at(32.0), &p, &under, &state);
        assert!(!o.dewired && !o.contact && o.gap > 0.1 && o.risk == 5, "{o:?}");
        state = ContactState::after(&o);
        let w33 = l.wire_at(33.0);
        let touching = ContactInputs { z_head: w33.zc + 0.001, x: 33.0, ..high };
        let o = contact_from(&w33, &p, &touching, &state);
        assert!(!o.dewired && o.contact && o.f_applied > 88.0);
        // A head arriving within capture_height of its static contact point catches the wire.
        let fresh = ContactState { wire_before: false, dewired: false };
        let near = ContactInputs { z_head: 0.049, ..high };
        assert!(!contact_from(&w, &p, &near, &fresh).dewired);
        let above = ContactInputs { z_head: 0.051, ..high };
        assert!(contact_from(&w, &p, &above, &fresh).dewired);
        // Without wire nothing is de-wired, and the state says so.
        let gap = contact_from(&l.wire_at(10.0), &p, &high, &ContactState::WIRED);
        assert!(!gap.dewired && ContactState::after(&gap) == fresh);
        // The bilateral model is de-wired the same way (no wire holds a head above it).
        let normal = ContactParams { model: ContactModel::Normal, ..p };
        assert!(contact_from(&w, &normal, &high, &fresh).dewired);
    }

    #[test]
    fn z_touch_is_where_the_spring_force_vanishes() {
        let line = Line::uniform(SpanParams::default()).unwrap();
        let p = ContactParams::default();
        for x in [0.0, 4.0, 15.0, 29.0] {
            let w = line.wire_at(x);
            let i = ContactInputs { x, v: 0.0, z_head: 0.0, v_head: 0.0, f_static: 74.3 };
            let z_touch = contact(&w, &p, &i).z_touch;
            let at = contact(&w, &p, &ContactInputs { z_head: z_touch, ..i });
            assert!(close(at.f_s, 0.0, 1e-12), "x = {x}: {}", at.f_s);
            assert!(at.gap < 1e-15);
            // A micrometre below: no force; a micrometre above: Kc·1e-6 of contact force.
            let below = contact(&w, &p, &ContactInputs { z_head: z_touch - 1e-6, ..i });
            assert!(below.f_applied == 0.0 && !below.contact && close(below.gap, 1e-6, 1e-12));
            let above = contact(&w, &p, &ContactInputs { z_head: z_touch + 1e-6, ..i });
            assert!(above.contact && close(above.f_contact, w.kc * 1e-6, 1e-9));
        }
    }

    #[test]
    fn gap_stretch_outputs_exactly_as_specified() {
        let l = line(r#"[{"spans": 1}, {"gap": 10}]"#);
        let w = l.wire_at(35.0);
        for model in [ContactModel::Hybrid, ContactModel::Normal] {
            let p = ContactParams { model, ..ContactParams::default() };
            let o = contact(
                &w,
                &p,
                &ContactInputs { x: 35.0, v: 20.0, z_head: -0.3, v_head: 2.0, f_static: 74.3 },
            );
            let expected = ContactOutputs {
                f_applied: 0.0,
                f_contact: 0.0,
                f_raw: 0.0,
                f_s: 0.0,
                z_wire: 0.0,
                dz_wire: 0.0,
                v_wire: 0.0,
                k_wire: 0.0,
                h_wire: 5.5,
                z_touch: 0.0,
                wire_present: false,
                contact: false,
                gap: 0.0,
                risk: 0,
                dewired: false,
            };
            assert_eq!(o, expected);
        }
    }
    #[test]
    fn contact_model_from_integer() {
        assert_eq!(ContactModel::from_i32(0).unwrap(), ContactModel::Normal);
        assert_eq!(ContactModel::from_i32(1).unwrap(), ContactModel::Hybrid);
        assert_eq!(ContactModel::from_i32(2).unwrap(), ContactModel::Restitution);
        assert_eq!(
            ContactModel::from_i32(3).unwrap_err().message,
            "contact_model = 3: must be 0 (normal), 1 (hybrid) or 2 (restitution)"
        );
        assert_eq!(ContactModel::Hybrid as i32, 1);
        assert!(ContactParams::default().validate().is_ok());
        assert_eq!(
            ContactParams { c_w: -1.0, ..ContactParams::default() }.validate().unwrap_err().message,
            "c_w = -1: must be finite and >= 0"
        );
    }
}
