//! The controller as a Model Exchange model (docs/model.md §6.5): its continuous states and
//! their rates, its event indicators, and the event update that holds every piecewise law on
//! one piece between events.
//!
//! The Co-Simulation side ([`Controller::step`]) decides the mode at the start of each step and
//! lets RK4 meet the actuator's corners wherever they fall. Here the importer's solver
//! integrates, so nothing it sees may have a corner: the mode, the ramp's phase, the speed
//! limit's bands, the force limit's side, the anti-windup freeze and the end stop's piece are
//! discrete states ([`Pieces`]), changed only in Event Mode, and each switch between pieces has
//! an event indicator that crosses zero there.

use serde::{Deserialize, Serialize};

use super::{Controller, ControllerInputs, ControllerOutputs, Mode, Trigger};
use crate::actuator::{Actuator, Band, Bands, Clamp, Stop};

/// The continuous states: ℓ, ι, F_m, F_a, s, v_ff, z_d.
pub const ME_STATES: usize = 7;
/// The event indicators of [`Controller::me_indicators`].
pub const ME_INDICATORS: usize = 13;

/// How far past a switch each indicator crosses zero, in its unit: m (stroke, ramp, x), N
/// (demand, u1, end stop reaction), 1 (speed ratio). The importer's root finder stops within
/// its time tolerance of the crossing, on either side (CVode's is ~1e-13 s, so ~1e-8 N at the
/// demand's 1e5 N/s and far below a nanometre at 10 m/s); crossing this far past the switch
/// instead of at it leaves no doubt at the event which side the model is on, and the piece
/// held a little beyond its end is continuous with the next one there (docs/model.md §6.5).
const TOL_LENGTH: f64 = 1e-8;
const TOL_FORCE: f64 = 1e-4;
const TOL_RATIO: f64 = 1e-8;

/// An indicator for the switch where `g` changes sign, on the side `positive` (g > 0) held:
/// it crosses zero `tol` past the switch.
fn past(g: f64, positive: bool, tol: f64) -> f64 {
    if positive {
        g + tol
    } else {
        g - tol
    }
}

/// Model Exchange's discrete state: the piece of each piecewise law that applies until the
/// next event.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pieces {
    bands: Bands,
    clamp: Clamp,
    stop: Stop,
    frozen: bool,
    /// dz_d/dt: −v_a or +v_a while the ramp moves, 0 once it holds (and outside modes 2, 3).
    ramp_slope: f64,
}

/// What an event update changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeEvent {
    /// A continuous state was set (a reset at a mode switch, the ramp reaching its end).
    pub states_changed: bool,
    /// The mode changed: another round of the event iteration may switch again.
    pub mode_changed: bool,
}

impl Controller {
    /// The continuous states in the order of [`ME_STATES`].
    pub fn me_states(&self) -> [f64; ME_STATES] {
        [
            self.lead,
            self.integral,
            self.filtered,
            self.force,
            self.stroke,
            self.ramp_velocity,
            self.z_demand,
        ]
    }

    /// Sets the continuous states (the importer's solver's values).
    pub fn set_me_states(&mut self, x: [f64; ME_STATES]) {
        [
            self.lead,
            self.integral,
            self.filtered,
            self.force,
            self.stroke,
            self.ramp_velocity,
            self.z_demand,
        ] = x;
    }

    /// The states' time derivatives with the inputs `u`, on the pieces held: the same laws as
    /// [`Controller::step`]'s RK4 rates, the filter and the ramp as ODEs.
    pub fn me_rates(&self, u: &ControllerInputs) -> [f64; ME_STATES] {
        if self.mode == Mode::Off {
            return [0.0; ME_STATES];
        }
        let rm = (self.reference(), self.measurement(u));
        let states = (self.lead, self.integral, self.force);
        let [lead_rate, integral_rate, force_rate] =
            self.loop_rates(&self.gains(), rm, states, self.feed_forward(), |demand, _| {
                (self.held_target(demand, u).0, self.pieces.frozen)
            });
        let filter_rate = if self.params.tau_meas > 0.0 {
            (u.f_contact - self.filtered) / self.params.tau_meas
        } else {
            0.0
        };
        [
            lead_rate,
            integral_rate,
            filter_rate,
            force_rate,
            u.v_act,
            self.velocity_rate(self.pieces.ramp_slope, self.ramp_velocity),
            self.pieces.ramp_slope,
        ]
    }

    /// The outputs on the pieces held.
    pub fn me_outputs(&self, u: &ControllerInputs) -> ControllerOutputs {
        self.outputs_on(
            u,
            |demand| self.held_target(demand, u),
            self.actuator.end_force_on(self.stroke, u.v_act, self.pieces.stop),
        )
    }

    /// The event indicators; each crosses zero just past where a piece ends (1 where none
    /// can):
    /// 0–3 the speed limit's corners extending and retracting (share of F_max 1 and 0),
    /// 4–5 the demand at the force range's ends, 6 u1's sign while the demand is clipped
    /// (anti-windup), 7–8 the stroke ends, 9 the end stop's reaction (one-sided clip),
    /// 10 the ramp's end, 11 x at the next window's x_dewire, 12 x at the lowering window's
    /// x_rewire.
    pub fn me_indicators(&self, u: &ControllerInputs) -> [f64; ME_INDICATORS] {
        if self.mode == Mode::Off {
            return [1.0; ME_INDICATORS];
        }
        let a = &self.actuator;
        let v = u.v_act;
        let (demand, u1) = self.law(&self.gains(), self.reference(), self.measurement(u));
        let Pieces { bands, clamp, stop, frozen, .. } = self.pieces;
        let (lo, hi) = a.available_on(v, bands);
        let half = 0.5 * a.stroke;
        let ratio = |v_dir: f64, band: Band| {
            [
                past(a.speed_ratio(v_dir) - 1.0, band == Band::Full, TOL_RATIO),
                past(a.speed_ratio(v_dir), band != Band::Zero, TOL_RATIO),
            ]
        };
        let [up_full, up_zero] = ratio(v, bands.up);
        let [down_full, down_zero] = ratio(-v, bands.down);
        let upper = matches!(stop, Stop::Upper | Stop::UpperClipped);
        let lower = matches!(stop, Stop::Lower | Stop::LowerClipped);
        let clip = match stop {
            Stop::Inside => 1.0,
            // Upper pushes with a negative reaction, Lower with a positive one.
            _ => past(
                a.end_reaction(self.stroke, v),
                matches!(stop, Stop::UpperClipped | Stop::Lower),
                TOL_FORCE,
            ),
        };
        [
            up_full,
            up_zero,
            down_full,
            down_zero,
            past(demand - hi, clamp == Clamp::High, TOL_FORCE),
            past(demand - lo, clamp != Clamp::Low, TOL_FORCE),
            match clamp {
                Clamp::Free => 1.0,
                // Frozen while u1 pushes further out: u1 > 0 above the range, < 0 below.
                _ => past(u1, (clamp == Clamp::High) == frozen, TOL_FORCE),
            },
            past(self.stroke - half, upper, TOL_LENGTH),
            past(self.stroke + half, !lower, TOL_LENGTH),
            clip,
            self.ramp_indicator(u),
            self.dewire_indicator(u),
            self.rewire_indicator(u),
        ]
    }

    /// Event Mode (fmi2NewDiscreteStates): the ramp stops at its end, the mode switches of
    /// §6.2 for the inputs now (with the resets of §6.1), and the pieces that apply now.
    pub fn me_event(&mut self, u: &ControllerInputs) -> MeEvent {
        let (states, mode) = (self.me_states(), self.mode);
        self.end_ramp(u);
        self.update_mode(u);
        self.settle_pieces(u);
        MeEvent { states_changed: self.me_states() != states, mode_changed: self.mode != mode }
    }

    /// The pieces that apply for the present states and inputs `u` (at initialization and at
    /// every event).
    pub fn settle_pieces(&mut self, u: &ControllerInputs) {
        let v = u.v_act;
        let bands = self.actuator.bands(v);
        let (lo, hi) = self.actuator.available_on(v, bands);
        let (demand, u1) = self.law(&self.gains(), self.reference(), self.measurement(u));
        let clamp = Clamp::of(demand, lo, hi);
        let (_, excess) = Actuator::target_on(demand, (lo, hi), clamp);
        self.pieces = Pieces {
            bands,
            clamp,
            stop: self.actuator.stop(self.stroke, v),
            frozen: self.frozen(u1, excess),
            ramp_slope: self.ramp_slope(u),
        };
    }

    /// (target, excess) for `demand` on the held bands and side of the force limit.
    fn held_target(&self, demand: f64, u: &ControllerInputs) -> (f64, f64) {
        let range = self.actuator.available_on(u.v_act, self.pieces.bands);
        Actuator::target_on(demand, range, self.pieces.clamp)
    }

    /// The ramp's slope from here (§6.2, as [`Controller::step`]'s ramp moves): towards
    /// −D_de lowering (from either side), up to z_touch − G_ia raising (never down); 0 at its
    /// end.
    fn ramp_slope(&self, u: &ControllerInputs) -> f64 {
        let gap = self.ramp_target(u) - self.z_demand;
        match self.mode {
            Mode::Lowering if gap < 0.0 => -self.params.v_a,
            Mode::Lowering | Mode::Raising if gap > 0.0 => self.params.v_a,
            _ => 0.0,
        }
    }

    /// A lowering ramp that passed its end (its indicator crosses zero just past it, and an
    /// importer without root finding steps further) stops there exactly, as the Co-Simulation
    /// side's ramp does. Raising never pulls z_d down: it holds where it is, at most
    /// [`TOL_LENGTH`] above where the Co-Simulation side's would (or where z_touch dropped
    /// below it).
    fn end_ramp(&mut self, u: &ControllerInputs) {
        let slope = self.pieces.ramp_slope;
        if self.mode == Mode::Lowering && slope != 0.0 {
            let target = self.ramp_target(u);
            if (target - self.z_demand) * slope <= 0.0 {
                self.z_demand = target;
            }
        }
    }

    /// While the ramp moves: crosses zero just past its end. While raising holds (no wire):
    /// where the end moves above z_d again.
    fn ramp_indicator(&self, u: &ControllerInputs) -> f64 {
        let target = self.ramp_target(u);
        match self.mode {
            Mode::Lowering | Mode::Raising if self.pieces.ramp_slope != 0.0 => {
                past(self.z_demand - target, self.pieces.ramp_slope < 0.0, TOL_LENGTH)
            }
            Mode::Raising => target - self.z_demand - TOL_LENGTH,
            _ => 1.0,
        }
    }

    /// x past the next window's x_dewire in modes 1 and 3 (where a window lowers the head).
    fn dewire_indicator(&self, u: &ControllerInputs) -> f64 {
        match (self.mode, self.windows.get(self.next_window)) {
            (Mode::Force | Mode::Raising, Some(w)) => past(u.x - w.x_dewire, false, TOL_LENGTH),
            _ => 1.0,
        }
    }

    /// x past the x_rewire of the window that lowered the head, in mode 2.
    fn rewire_indicator(&self, u: &ControllerInputs) -> f64 {
        match (self.mode, self.trigger) {
            (Mode::Lowering, Some(Trigger::Window(i))) => {
                self.windows.get(i).map_or(1.0, |w| past(u.x - w.x_rewire, false, TOL_LENGTH))
            }
            _ => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::ControllerParams;

    fn inputs() -> ControllerInputs {
        ControllerInputs {
            f_contact: 90.0,
            z_head: 0.0,
            z_touch: 0.0,
            wire_present: true,
            x: 0.0,
            dewire_request: false,
            v_act: 0.0,
        }
    }

    /// Where the pieces held are the ones that apply, the Model Exchange rates are the
    /// derivatives the Co-Simulation side integrates: a forward difference of `step` over
    /// 1e-7 s agrees to 1e-4 of the rate (its truncation error is ½·ẍ·h, at most 1e-5 of the
    /// rate with the actuator's 5 ms lag). In force mode and while lowering on the speed
    /// limit's line (v_act = 0.47 m/s: 60 % of F_max available upwards).
    #[test]
    fn the_rates_are_the_co_simulation_sides_derivatives() {
        for (u, label) in [
            (ControllerInputs { f_contact: 120.0, v_act: 0.1, ..inputs() }, "force mode"),
            (ControllerInputs { dewire_request: true, v_act: 0.47, ..inputs() }, "lowering"),
        ] {
            let mut c = Controller::new(ControllerParams::default()).unwrap();
            c.start(&inputs());
            // Into the mode and away from its switch, then the pieces for the state reached.
            c.step(&u, 0.01, 1e-4).unwrap();
            c.settle_pieces(&u);
            let rates = c.me_rates(&u);
            assert!(rates.iter().filter(|r| r.abs() > 1e-3).count() >= 4, "{label}: {rates:?}");
            let h = 1e-7;
            let mut ahead = c.clone();
            ahead.step(&u, h, h).unwrap();
            for (k, (a, b)) in ahead.me_states().iter().zip(c.me_states()).enumerate() {
                let fd = (a - b) / h;
                let scale = rates[k].abs().max(1e-3);
                assert!(
                    (fd - rates[k]).abs() <= 1e-4 * scale,
                    "{label}, state {k}: {fd} vs {}",
                    rates[k]
                );
            }
        }
    }

    /// x crossing a window's x_dewire (its indicator crosses zero just past it): the event
    /// switches 1 -> 2 with the resets of §6.1 and asks for another round; the lowering ramp's
    /// indicator then crosses just past −D_de, where the event sets z_d to −D_de exactly and
    /// the ramp stops.
    #[test]
    fn events_switch_reset_and_end_the_ramp() {
        let params = ControllerParams { x_dewire: 5.0, x_rewire: 15.0, ..Default::default() };
        let mut c = Controller::new(params).unwrap();
        let mut u = ControllerInputs { x: 4.0, z_head: 0.01, ..inputs() };
        c.start(&u);
        c.settle_pieces(&u);
        assert!(c.me_indicators(&u)[11] < 0.0);
        assert_eq!(c.me_event(&u), MeEvent { states_changed: false, mode_changed: false });
        u.x = 5.0 + 0.5 * TOL_LENGTH;
        assert!(c.me_indicators(&u)[11] < 0.0, "not yet past the switch by its tolerance");
        u.x = 5.0 + 2.0 * TOL_LENGTH;
        assert!(c.me_indicators(&u)[11] > 0.0);
        assert_eq!(c.me_event(&u), MeEvent { states_changed: true, mode_changed: true });
        assert_eq!(c.mode(), Mode::Lowering);
        let [lead, integral, _, _, _, v_ff, z_d] = c.me_states();
        assert_eq!((lead, integral, v_ff, z_d), (0.01, 0.0, 0.0, 0.01));
        let indicators = c.me_indicators(&u);
        assert_eq!(indicators[11], 1.0);
        assert!(indicators[12] < 0.0 && indicators[10] > 0.0, "{indicators:?}");
        assert_eq!(c.me_rates(&u)[6], -c.params.v_a);
        // The second round of the iteration changes nothing.
        assert_eq!(c.me_event(&u), MeEvent { states_changed: false, mode_changed: false });

        let mut x = c.me_states();
        x[6] = -c.params.d_de - 2.0 * TOL_LENGTH;
        c.set_me_states(x);
        assert!(c.me_indicators(&u)[10] < 0.0);
        assert_eq!(c.me_event(&u), MeEvent { states_changed: true, mode_changed: false });
        assert_eq!(c.me_states()[6], -c.params.d_de);
        assert_eq!(c.me_rates(&u)[6], 0.0);
        assert_eq!(c.me_indicators(&u)[10], 1.0);
    }
}
