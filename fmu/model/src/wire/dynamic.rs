//! The Catenary's outputs with the dynamic wire (`wire_model` = 1): the [`Window`] stepped under
//! the head, and its contact reported in the quantities of model.md §3.3–3.4, so that the
//! pantograph, the monitors and the master use them unchanged.
//!
//! What the pantograph is given is the linearized interface of docs/dynamic-wire.md: the wire
//! under the head as a spring K_wire = 1/(C + 1/k_c) about its free position Zc + w_free, with
//! w_free = w − F·C the wire's displacement less its quasi-static response to the contact force
//! F it was last loaded with. Its own in-step contact law F_static + K_wire·(z4 − Z_wire) is then the quasi-static
//! limit of the penalty contact the window integrates.

use serde::{Deserialize, Serialize};

use super::window::{Head, Window, WireContact, WireParams};
use crate::catenary::{risk_rank, ContactInputs, ContactOutputs, ContactParams, Line, SpanParams};
use crate::error::{require_non_negative, ModelError};

/// What the dynamic wire reports beyond [`ContactOutputs`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WireOutputs {
    pub contact: ContactOutputs,
    /// Displacement of the wire under the head from its static sag (m).
    pub w_head: f64,
    /// The support nearest to the head (m) and its uplift (m); 0, 0 without supports in reach.
    pub support_x: f64,
    pub support_uplift: f64,
}

/// The dynamic wire of one Catenary instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicWire {
    window: Window,
    contact: ContactParams,
    /// False until the first step: the wire is then put in its static shape under the first
    /// F_static it is given (at initialization the pantograph's may not have arrived yet).
    started: bool,
}

fn head(inputs: &ContactInputs) -> Head {
    Head {
        x: inputs.x,
        v: inputs.v,
        z: inputs.z_head,
        vz: inputs.v_head,
        f_static: inputs.f_static,
    }
}

impl DynamicWire {
    /// A wire at rest around the head at `inputs.x`, statically loaded by `inputs.f_static`.
    pub fn new(
        line: &Line,
        params: WireParams,
        contact: ContactParams,
        c_contact: f64,
        reference: SpanParams,
        inputs: &ContactInputs,
    ) -> Result<DynamicWire, ModelError> {
        require_non_negative("c_contact", c_contact)?;
        if !inputs.x.is_finite() {
            return Err(ModelError::bad_value("x", inputs.x, "must be finite"));
        }
        let mut window = Window::new(line, params, c_contact, reference, inputs.x)?;
        window.settle(line, &head(inputs))?;
        Ok(DynamicWire { window, contact, started: false })
    }

    /// The outputs at the inputs now, without stepping. Before the first step the wire is
    /// reported as it will start: in its static shape under the F_static given now (during
    /// initialization the master iterates the loop catenary → pantograph → catenary, and a
    /// wire settled under an earlier F_static would report a blow the run never has).
    pub fn outputs(&self, line: &Line, inputs: &ContactInputs) -> WireOutputs {
        let h = head(inputs);
        if !self.started {
            let mut settled = self.window.clone();
            if settled.settle(line, &h).is_ok() {
                let c = settled.contact(line, self.contact.model, &h);
                return report(&settled, &self.contact, &c, inputs);
            }
        }
        let c = self.window.contact(line, self.contact.model, &h);
        report(&self.window, &self.contact, &c, inputs)
    }

    /// Integrates the wire over `h` with the head moving from `inputs` (held speeds).
    pub fn step(
        &mut self,
        line: &Line,
        inputs: &ContactInputs,
        h: f64,
    ) -> Result<WireOutputs, ModelError> {
        for (name, value) in [
            ("x", inputs.x),
            ("v", inputs.v),
            ("z_head", inputs.z_head),
            ("v_head", inputs.v_head),
            ("F_static", inputs.f_static),
        ] {
            if !value.is_finite() {
                return Err(ModelError::bad_value(name, value, "must be finite"));
            }
        }
        if !self.started {
            self.window.settle(line, &head(inputs))?;
            self.started = true;
        }
        let c = self.window.advance(line, self.contact.model, &head(inputs), h)?;
        let end = ContactInputs {
            x: inputs.x + inputs.v * h,
            z_head: inputs.z_head + inputs.v_head * h,
            ..*inputs
        };
        Ok(report(&self.window, &self.contact, &c, &end))
    }

    /// The wire's displacement at `x` (m, 0 outside the window).
    pub fn displacement_at(&self, x: f64) -> f64 {
        self.window.displacement_at(x)
    }

    pub fn window(&self) -> &Window {
        &self.window
    }
}

/// The outputs of `window` with the contact `c`.
fn report(
    window: &Window,
    params: &ContactParams,
    c: &WireContact,
    inputs: &ContactInputs,
) -> WireOutputs {
    let (support_x, support_uplift) = window.support_uplift(inputs.x).unwrap_or((0.0, 0.0));
    WireOutputs {
        contact: contact_outputs(c, window.force(), params, inputs),
        w_head: if c.present { c.w } else { 0.0 },
        support_x,
        support_uplift,
    }
}

/// The §3.3–3.4 outputs of a dynamic contact (see the module comment for Z_wire and K_wire).
///
/// `loaded` is the force the wire's shape answers to (the last sub-step's): w_free = w −
/// loaded·C then does not depend on the head's inputs now, as Z_wire must not (its declared
/// dependencies are x only; with the force now, Z_wire would move by −k_c·C ≈ −17 times any
/// change of z_head and the initialization's fixed-point passes would diverge).
fn contact_outputs(
    c: &WireContact,
    loaded: f64,
    params: &ContactParams,
    inputs: &ContactInputs,
) -> ContactOutputs {
    if !c.present {
        return ContactOutputs { h_wire: params.h_cw, ..ContactOutputs::default() };
    }
    let k_wire = 1.0 / (c.compliance + 1.0 / c.k_contact);
    let w_free = c.w - loaded * c.compliance;
    let z_wire = c.zc + w_free;
    let f_contact = c.f_applied.max(0.0);
    let contact = f_contact > 0.0;
    let gap = (-c.penetration).max(0.0);
    ContactOutputs {
        f_applied: c.f_applied,
        f_contact,
        f_raw: c.f_raw,
        f_s: c.f_s,
        z_wire,
        dz_wire: c.slope,
        v_wire: inputs.v * c.slope + c.w_dot,
        k_wire,
        h_wire: params.h_cw + z_wire,
        z_touch: z_wire - inputs.f_static / k_wire,
        wire_present: true,
        contact,
        gap,
        risk: risk_rank(gap, contact, true),
        // The de-wired state of docs/model.md §3.4 is not yet part of the dynamic wire: a head
        // above this wire meets it from above through the penalty spring (docs/dynamic-wire.md,
        // limitations).
        dewired: false,
    }
}
