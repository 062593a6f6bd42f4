//! What the contact means for arcing and de-wirement (docs/model.md §3.4): the risk rank of a
//! gap (Table 4.4.1) and the running monitors.

use serde::{Deserialize, Serialize};

use super::contact::ContactOutputs;
use crate::param_table::Param;

/// Gap below which an arc is struck (thesis 4.4.2: 35 µm at trolleybus voltages), m.
pub const ARCING_GAP: f64 = 0.035e-3;

/// Table 4.4.1 as §3.4 ranks it: 0 in contact or where there is no wire; otherwise by the gap
/// (m): 1 for ≤ 0.035 mm (arcing), 2 for ≤ 7.5 mm, 3 for ≤ 12.5 mm (possible de-wirement),
/// 4 for ≤ 17.5 mm (critical), 5 above (extreme; also a NaN gap).
pub fn risk_rank(gap: f64, contact: bool, wire_present: bool) -> i32 {
    if contact || !wire_present {
        return 0;
    }
    // The first band whose upper gap holds it; a NaN gap is in none.
    RISK_GAPS.iter().position(|&band| gap <= band).map_or(5, |i| i as i32 + 1)
}

/// The upper gaps (m) of Table 4.4.1's ranks 1 to 4 ([`risk_rank`]); Model Exchange's event
/// indicators switch at each (docs/model.md §3.8).
pub const RISK_GAPS: [f64; 4] = [ARCING_GAP, 7.5e-3, 12.5e-3, 17.5e-3];

/// The rates of t_loss and t_arcing (1/s: 1 or 0) for outputs `out` while the monitors count
/// (`counting`): what [`Monitors::sample`] adds per second of a step, and Model Exchange's
/// derivatives of its two continuous states (docs/model.md §3.8).
pub fn loss_rates(counting: bool, out: &ContactOutputs) -> [f64; 2] {
    let lost = counting && !out.contact;
    let arcing = lost && out.gap <= ARCING_GAP;
    [f64::from(u8::from(lost)), f64::from(u8::from(arcing))]
}

// ---------------------------------------------------------------------------------------------
// Running monitors
// ---------------------------------------------------------------------------------------------

crate::parameters! {
    /// When the running monitors start counting.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct MonitorParams {
        /// Samples ending before it (s) do not count ([`Monitors::sample`]).
        pub monitor_from: f64 = Param::real("monitor_from", 0.0).unit("s").describe("Time from which the monitors count"),
    }
}

/// The running monitors of §3.4, sampled once per communication step.
///
/// Only samples with `t_end >= monitor_from` and wire present count. A wire-free stretch breaks
/// the chain of samples: entering a gap in contact is not a separation and touching down after
/// it is not a re-contact (there is no wire to separate from; the head meets the wire again at a
/// support, and the pantograph's own transient there is not an arc of the kind Table 4.4.1
/// counts). Likewise the first sample of the window only sets the reference state.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Monitors {
    /// Transitions contact → no contact.
    pub n_separations: i32,
    /// Every change of contact (each separation and each re-contact crosses the arcing band).
    pub n_arcs: i32,
    /// Time without contact (s).
    pub t_loss: f64,
    /// Time without contact with gap ≤ [`ARCING_GAP`] (s).
    pub t_arcing: f64,
    /// Largest gap (m).
    pub gap_max: f64,
    /// Contact flag of the previous counted sample; None before the window or after a gap.
    previous_contact: Option<bool>,
}

impl Monitors {
    /// Takes the outputs `out` at the end `t_end` of a communication step of length `h`. The
    /// times are sample-and-hold: the state at `t_end` stands for the whole step.
    pub fn sample(&mut self, t_end: f64, h: f64, monitor_from: f64, out: &ContactOutputs) {
        let counting = self.count(t_end >= monitor_from, out);
        if counting {
            let [loss, arcing] = loss_rates(counting, out);
            // h·1 is h and x + h·0 is x: the sums of sample-and-hold, bit for bit.
            self.t_loss += h * loss;
            self.t_arcing += h * arcing;
        }
    }

    /// The counts at one evaluation `out` (a communication point, or a Model Exchange event):
    /// a change of contact since the previous counted one is an arc (and a separation if the
    /// contact was lost), and the gap enters gap_max. Counts only inside the window
    /// (`window_open`: the time is ≥ monitor_from) and where there is wire; returns whether it
    /// counted.
    pub fn count(&mut self, window_open: bool, out: &ContactOutputs) -> bool {
        if !(window_open && out.wire_present) {
            self.previous_contact = None;
            return false;
        }
        if let Some(previous) = self.previous_contact {
            if previous != out.contact {
                self.n_arcs += 1;
                if previous {
                    self.n_separations += 1;
                }
            }
        }
        self.gap_max = self.gap_max.max(out.gap);
        self.previous_contact = Some(out.contact);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use crate::catenary::*;

    #[test]
    fn risk_bands_at_each_threshold() {
        assert_eq!(risk_rank(0.0, true, true), 0);
        assert_eq!(risk_rank(1.0, true, true), 0, "in contact");
        assert_eq!(risk_rank(1.0, false, false), 0, "no wire");
        for (gap, rank) in [
            (0.0, 1),
            (0.035e-3, 1),
            (0.0351e-3, 2),
            (7.5e-3, 2),
            (7.5001e-3, 3),
            (12.5e-3, 3),
            (12.5001e-3, 4),
            (17.5e-3, 4),
            (17.5001e-3, 5),
            (0.3, 5),
        ] {
            assert_eq!(risk_rank(gap, false, true), rank, "gap {gap} m");
        }
        assert_eq!(risk_rank(ARCING_GAP, false, true), 1);
        // The band reaches the contact output: 10 mm below z_touch at mid-span.
        let w = mid_span();
        let o = contact(&w, &ContactParams::default(), &inputs(w.zc - 0.075 - 0.010, 0.0));
        assert!(close(o.gap, 0.010, 1e-12) && o.risk == 3, "{o:?}");
    }
    // --- monitors --------------------------------------------------------------------------

    #[test]
    fn monitors_count_a_scripted_sequence() {
        let h = 1e-3;
        // (contact, gap): C C S(arc band) S S C C S C
        let script = [
            (true, 0.0),
            (true, 0.0),
            (false, 0.0),
            (false, 0.004),
            (false, 0.013),
            (true, 0.0),
            (true, 0.0),
            (false, 2e-5),
            (true, 0.0),
        ];
        let mut m = Monitors::default();
        for (i, &(c, g)) in script.iter().enumerate() {
            m.sample((i + 1) as f64 * h, h, 0.0, &out(c, g, true));
        }
        assert_eq!(m.n_separations, 2);
        assert_eq!(m.n_arcs, 4);
        assert!(close(m.t_loss, 4.0 * h, 1e-15), "{}", m.t_loss);
        assert!(close(m.t_arcing, 2.0 * h, 1e-15), "{}", m.t_arcing);
        assert_eq!(m.gap_max, 0.013);
    }

    #[test]
    fn monitors_ignore_before_monitor_from_and_gaps() {
        let h = 1e-3;
        let mut m = Monitors::default();
        // Before monitor_from = 0.005: separations and huge gaps do not count.
        for (i, c) in [true, false, true, false].into_iter().enumerate() {
            m.sample((i + 1) as f64 * h, h, 0.005, &out(c, if c { 0.0 } else { 0.5 }, true));
        }
        assert_eq!(m, Monitors::default());
        // From t = 5 ms: the first sample (no contact) only sets the reference, but its step is
        // time without contact.
        m.sample(0.005, h, 0.005, &out(false, 0.001, true));
        assert_eq!((m.n_separations, m.n_arcs), (0, 0));
        assert!(close(m.t_loss, h, 1e-15));
        m.sample(0.006, h, 0.005, &out(true, 0.0, true)); // re-contact: an arc
        assert_eq!((m.n_separations, m.n_arcs), (0, 1));
        // In contact into a gap, out of contact on the wire after it: neither a separation nor
        // an arc, and the wire-free time is not contact loss.
        m.sample(0.007, h, 0.005, &out(false, 0.0, false));
        m.sample(0.008, h, 0.005, &out(false, 0.0, false));
        m.sample(0.009, h, 0.005, &out(false, 0.002, true));
        assert_eq!((m.n_separations, m.n_arcs), (0, 1));
        assert!(close(m.t_loss, 2.0 * h, 1e-15) && m.t_arcing == 0.0);
        m.sample(0.010, h, 0.005, &out(true, 0.0, true)); // a real re-contact after the gap
        m.sample(0.011, h, 0.005, &out(true, 0.0, false)); // gap again, contact flag ignored
        m.sample(0.012, h, 0.005, &out(true, 0.0, true)); // wire again, in contact: nothing
        assert_eq!((m.n_separations, m.n_arcs), (0, 2));
        assert_eq!(m.gap_max, 0.002);
    }

    #[test]
    fn state_survives_serialization() {
        let mut m = Monitors::default();
        m.sample(1.0, 1e-3, 0.0, &out(true, 0.0, true));
        let json = serde_json::to_string(&m).unwrap();
        let mut back: Monitors = serde_json::from_str(&json).unwrap();
        back.sample(1.001, 1e-3, 0.0, &out(false, 0.001, true));
        assert_eq!(back.n_separations, 1, "the previous contact flag is part of the state");
        let l = line(r#"[{"spans": 1}, {"gap": 3}]"#);
        // serde_json may round the last bit of a float (postcard, used for FMU states, does not).
        let back: Line = serde_json::from_str(&serde_json::to_string(&l).unwrap()).unwrap();
        for x in [-7.0, 0.0, 12.0, 31.0, 40.0, 1e4] {
            let (a, b) = (back.wire_at(x), l.wire_at(x));
            assert!(
                a.present == b.present && close(a.zc, b.zc, 1e-15) && close(a.kc, b.kc, 1e-9),
                "x = {x}"
            );
        }
        assert_eq!(back.supports_in(-30.0, 100.0), l.supports_in(-30.0, 100.0));
    }
}
