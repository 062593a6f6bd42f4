//! What switches in the quasi-static wire's contact, as Model Exchange's event indicators
//! (docs/model.md §3.8): a sign change of one is an event at which the Catenary's discrete
//! state (the contact's memory, the monitors' counts, the stretch of smooth wire under the
//! head) is updated.

use super::contact::{ContactInputs, ContactOutputs};
use super::line::Line;
use super::monitors::RISK_GAPS;

/// The number of indicators [`indicators`] gives.
pub const INDICATORS: usize = 5 + RISK_GAPS.len();

/// The value of the indicators that do not apply (no wire, or the gap closed): constant, of
/// the sign "nothing to switch".
const IDLE: f64 = -1.0;

/// The event indicators at the outputs `out` of the inputs `inputs`, with the smooth stretch
/// `stretch` = (a, b) of the line under the head since the last event
/// ([`Line::smooth_stretch`]):
///
/// - 0: x − b (travelling forward), 1: x − a (backward): the head reaching the stretch's end:
///   the wire's start or end, a support, a fillet's end (E13), where Zc, Zc' or Kc stop being
///   smooth along x;
/// - 2: F_s: separation and re-contact (the unilateral law's switch), and a de-wired head
///   coming back under the wire;
/// - 3: F_raw: the bilateral law's contact (F_contact > 0) and the unilateral law's clip;
/// - 4 to 7: the gap less each of Table 4.4.1's band limits ([`RISK_GAPS`]; the first is the
///   arcing band of t_arcing);
/// - 8: the gap's rate: its sign change from + to − is a local maximum of the gap, where
///   gap_max takes it. F_static's own rate is not known to the FMU (an input): taken as 0.
pub fn indicators(
    line: &Line,
    stretch: (f64, f64),
    inputs: &ContactInputs,
    out: &ContactOutputs,
) -> [f64; INDICATORS] {
    let mut z = [IDLE; INDICATORS];
    // Only the end the head moves to can be crossed: the other is held at its inside sign, so
    // that a head that has just entered a stretch at its start (x = a, an indicator at 0) does
    // not switch again.
    z[0] = if inputs.v > 0.0 { inputs.x - stretch.1 } else { IDLE };
    z[1] = if inputs.v < 0.0 { inputs.x - stretch.0 } else { -IDLE };
    if !out.wire_present {
        return z;
    }
    z[2] = out.f_s;
    z[3] = out.f_raw;
    // The gap as the monitors see it: below the free wire, and above it when de-wired.
    let below = -out.f_s / out.k_wire;
    let gap = if out.dewired { -below } else { below };
    for (slot, band) in z[4..4 + RISK_GAPS.len()].iter_mut().zip(RISK_GAPS) {
        *slot = gap - band;
    }
    if gap > 0.0 {
        // d/dt (Zc − F_static/Kc − z_head) along x = v·t, F_static held.
        let kc = out.k_wire;
        let touch_slope =
            out.dz_wire + inputs.f_static * line.stiffness_slope(inputs.x) / (kc * kc);
        let rate = inputs.v * touch_slope - inputs.v_head;
        z[INDICATORS - 1] = if out.dewired { -rate } else { rate };
    }
    z
}
