//! The pantograph's actuator as the controller drives it (docs/model.md §6.4): a force drive
//! with a force limit, a stroke-speed limit, a stroke range with end stops and a first-order
//! force lag, between the PA-I law's force demand and the force F_act on the boom.
//!
//! The actuator acts along the line of §4.3's actuator term: its stroke speed is the
//! pantograph's output v_act (F_act·v_act is the power it delivers) and its stroke s the
//! integral of v_act, 0 at the start (the actuator is fitted at mid-stroke in the operating
//! position, thesis 6.4: "stroke ±400 mm").
//!
//! - Force lag: τ·Ḟ_a = F_target − F_a (τ = `tau_act`, 0: none), F_target the demand limited
//!   to what the drive can give at the present speed.
//! - Force limit: |F_target| ≤ F_max, so |F_a| ≤ F_max (a lag towards a bounded target).
//! - Speed limit (a drive's torque–speed line near no-load speed): in the direction of motion
//!   the available force falls linearly from F_max at (1 − SPEED_BAND)·v_max to 0 at v_max; it
//!   cannot drive the stroke faster than v_max. Against the motion (braking) F_max is always
//!   available.
//! - Stroke ends at ±stroke/2: the end stop (the nut on the screw's end) reacts with
//!   −k_end·(penetration) − b_end·v_act, one-sided (it pushes back, never pulls), added to the
//!   drive's force on the same line, as the pantograph's own stops are (§4.2).

use serde::{Deserialize, Serialize};

use crate::error::{require_non_negative, require_positive, ModelError};

/// Fraction of v_max over which the drive's force in the direction of motion falls to zero.
pub const SPEED_BAND: f64 = 0.1;
/// Stroke end stop stiffness (N/m) and damping (N·s/m): 1 mm into the end for 1 kN. Seen
/// through the 1:12 lever of §4.3 the boom's apparent mass at the actuator is ≈ 6·10⁴ kg, so
/// this stop rings at ≈ 4 rad/s, far below what a 1 ms communication step resolves.
pub const K_END: f64 = 1e6;
pub const B_END: f64 = 2e5;

/// The named actuators of the Integer parameter `actuator`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Preset {
    /// 0: the individual parameters F_act_max, v_act_max, stroke (the default, sized by
    /// `actccs design` to meet thesis 6.2's requirements).
    Sized = 0,
    /// 1: thesis Table 6.4.2 (575 N dynamic load, 500 mm/s, 800 mm stroke).
    Thesis642 = 1,
}

impl Preset {
    pub fn from_index(i: i32) -> Result<Preset, ModelError> {
        match i {
            0 => Ok(Preset::Sized),
            1 => Ok(Preset::Thesis642),
            _ => Err(ModelError::new(format!(
                "actuator = {i}: must be 0 (sized: F_act_max, v_act_max, stroke) or 1 (thesis \
                 Table 6.4.2: 575 N, 0.5 m/s, 0.8 m)"
            ))),
        }
    }
}

/// Table 6.4.2: dynamic load (N), maximum linear speed (m/s), longest stroke (m).
pub const THESIS_642: (f64, f64, f64) = (575.0, 0.5, 0.8);

/// The limits an actuator works within.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Actuator {
    /// Force limit F_max, N.
    pub f_max: f64,
    /// Stroke-speed limit v_max, m/s.
    pub v_max: f64,
    /// Stroke range (the whole travel, centred on the start position), m.
    pub stroke: f64,
    /// Force lag time constant τ, s (0: none).
    pub tau: f64,
}

/// A piece of the speed limit's line in one direction of motion (§6.4): all of F_max, the
/// falling line, or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Band {
    #[default]
    Full,
    Line,
    Zero,
}

/// The pieces of the speed limit's line for extending (`up`) and retracting (`down`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Bands {
    pub up: Band,
    pub down: Band,
}

/// Which side of the force range the demand is on: below it, inside, above.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Clamp {
    Low,
    #[default]
    Free,
    High,
}

impl Clamp {
    /// The side `demand` is on for the range [lo, hi] (as `f64::clamp` decides it).
    pub fn of(demand: f64, lo: f64, hi: f64) -> Clamp {
        if demand < lo {
            Clamp::Low
        } else if demand > hi {
            Clamp::High
        } else {
            Clamp::Free
        }
    }
}

/// The piece of the stroke end stops' law: inside the stroke, or beyond an end with its
/// reaction pushing back or clipped to 0 (it would pull).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Stop {
    #[default]
    Inside,
    Upper,
    UpperClipped,
    Lower,
    LowerClipped,
}

impl Actuator {
    /// The actuator of `preset` (the thesis's limits, or the given ones), with lag `tau`.
    pub fn new(
        preset: Preset,
        f_max: f64,
        v_max: f64,
        stroke: f64,
        tau: f64,
    ) -> Result<Actuator, ModelError> {
        for (name, value) in [("F_act_max", f_max), ("v_act_max", v_max), ("stroke", stroke)] {
            require_positive(name, value)?;
        }
        require_non_negative("tau_act", tau)?;
        let (f_max, v_max, stroke) = match preset {
            Preset::Sized => (f_max, v_max, stroke),
            Preset::Thesis642 => THESIS_642,
        };
        Ok(Actuator { f_max, v_max, stroke, tau })
    }

    /// The force range [lo, hi] the drive can give at stroke speed `v` (speed limit).
    pub fn available(&self, v: f64) -> (f64, f64) {
        self.available_on(v, self.bands(v))
    }

    /// [`Actuator::available`] on the given pieces of the speed limit's line (Model Exchange
    /// holds them between events; [`Actuator::bands`] gives the ones that apply at `v`).
    pub fn available_on(&self, v: f64, bands: Bands) -> (f64, f64) {
        let fraction = |v_dir: f64, band: Band| {
            let share = match band {
                Band::Full => 1.0,
                Band::Line => self.speed_ratio(v_dir),
                Band::Zero => 0.0,
            };
            share * self.f_max
        };
        // Extending (F > 0) is limited while moving up (v > 0), retracting while moving down.
        (-fraction(-v, bands.down), fraction(v, bands.up))
    }

    /// (v_max − v_dir)/(SPEED_BAND·v_max): the share of F_max available in the direction of
    /// motion at speed `v_dir` along it, before it is clipped to [0, 1]. Its crossings of 1 and
    /// 0 are where the speed limit's line has its corners (Model Exchange's indicators).
    pub fn speed_ratio(&self, v_dir: f64) -> f64 {
        (self.v_max - v_dir) / (SPEED_BAND * self.v_max)
    }

    /// The pieces of the speed limit's line that apply at stroke speed `v`, up and down.
    pub fn bands(&self, v: f64) -> Bands {
        let band = |v_dir: f64| {
            let ratio = self.speed_ratio(v_dir);
            if ratio > 1.0 {
                Band::Full
            } else if ratio < 0.0 {
                Band::Zero
            } else {
                Band::Line
            }
        };
        Bands { up: band(v), down: band(-v) }
    }

    /// The demand limited to what the drive gives at `v`; (target, excess = demand − target).
    pub fn target(&self, demand: f64, v: f64) -> (f64, f64) {
        Actuator::target_within(demand, self.available(v))
    }

    /// [`Actuator::target`] with the range of [`Actuator::available`] given: a controller
    /// whose stroke speed is held over a step computes the range (two divisions) once.
    #[inline]
    pub fn target_within(demand: f64, (lo, hi): (f64, f64)) -> (f64, f64) {
        Actuator::target_on(demand, (lo, hi), Clamp::of(demand, lo, hi))
    }

    /// [`Actuator::target`] for the range `(lo, hi)` on the given side of the force limit
    /// (Model Exchange holds it between events); (target, excess).
    #[inline]
    pub fn target_on(demand: f64, (lo, hi): (f64, f64), clamp: Clamp) -> (f64, f64) {
        let target = match clamp {
            Clamp::Low => lo,
            Clamp::Free => demand,
            Clamp::High => hi,
        };
        (target, demand - target)
    }

    /// The end stop's reaction at stroke `s` moving at `v`: 0 inside ±stroke/2.
    pub fn end_force(&self, s: f64, v: f64) -> f64 {
        self.end_force_on(s, v, self.stop(s, v))
    }

    /// The end stop's reaction on the given piece of its law (Model Exchange holds it between
    /// events; [`Actuator::stop`] gives the one that applies).
    pub fn end_force_on(&self, s: f64, v: f64, stop: Stop) -> f64 {
        match stop {
            Stop::Upper | Stop::Lower => self.end_reaction(s, v),
            Stop::Inside | Stop::UpperClipped | Stop::LowerClipped => 0.0,
        }
    }

    /// The piece of the end stop's law at stroke `s` moving at `v`.
    pub fn stop(&self, s: f64, v: f64) -> Stop {
        let half = 0.5 * self.stroke;
        let reaction = self.end_reaction(s, v);
        if s > half {
            // One-sided: the upper end pushes down, never pulls up.
            if reaction < 0.0 {
                Stop::Upper
            } else {
                Stop::UpperClipped
            }
        } else if s < -half {
            if reaction > 0.0 {
                Stop::Lower
            } else {
                Stop::LowerClipped
            }
        } else {
            Stop::Inside
        }
    }

    /// The spring and damper of the end the stroke `s` is nearer to, before the one-sided clip:
    /// −k_end·(penetration) − b_end·v (its sign change is where the clip acts).
    pub fn end_reaction(&self, s: f64, v: f64) -> f64 {
        let half = 0.5 * self.stroke;
        if s >= 0.0 {
            -K_END * (s - half) - B_END * v
        } else {
            K_END * (-half - s) - B_END * v
        }
    }

    /// Ḟ_a towards `target` (with τ = 0 the force is the target itself: rate 0, see
    /// [`Actuator::lagged`]).
    pub fn force_rate(&self, force: f64, target: f64) -> f64 {
        if self.tau > 0.0 {
            (target - force) / self.tau
        } else {
            0.0
        }
    }

    /// The drive's force from its lag state: the state itself, or the target without lag.
    pub fn lagged(&self, state: f64, target: f64) -> f64 {
        if self.tau > 0.0 {
            state
        } else {
            target
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sized() -> Actuator {
        Actuator::new(Preset::Sized, 1000.0, 0.2, 0.1, 0.01).unwrap()
    }

    #[test]
    fn force_clip_at_f_max() {
        let a = sized();
        assert_eq!(a.target(2500.0, 0.0), (1000.0, 1500.0));
        assert_eq!(a.target(-2500.0, 0.0), (-1000.0, -1500.0));
        assert_eq!(a.target(400.0, 0.0), (400.0, 0.0));
    }

    #[test]
    fn speed_clip_removes_the_drive_at_v_max_but_never_the_brake() {
        let a = sized();
        // Full force up to 0.9·v_max, half at 0.95·v_max, none at and beyond v_max.
        assert_eq!(a.available(0.18).1, 1000.0);
        assert!((a.available(0.19).1 - 500.0).abs() < 1e-9);
        assert_eq!(a.available(0.2).1, 0.0);
        assert_eq!(a.available(0.3).1, 0.0);
        // Moving up fast, pulling down (braking) is always possible, and the other way round.
        assert_eq!(a.available(0.3).0, -1000.0);
        assert_eq!(a.available(-0.3), (0.0, 1000.0));
    }

    #[test]
    fn stroke_ends_push_back_and_never_pull() {
        let a = sized();
        assert_eq!(a.end_force(0.049, 0.1), 0.0);
        // 1 mm beyond the upper end, at rest: −K_END·1 mm.
        assert!((a.end_force(0.051, 0.0) + 1000.0).abs() < 1e-6);
        // Leaving the end fast: the damper would pull; it is clipped.
        assert_eq!(a.end_force(0.051, -0.1), 0.0);
        assert!((a.end_force(-0.052, 0.0) - 2000.0).abs() < 1e-6);
    }

    #[test]
    fn presets_and_bad_values() {
        let t = Actuator::new(Preset::Thesis642, 3000.0, 1.0, 1.0, 0.0).unwrap();
        assert_eq!((t.f_max, t.v_max, t.stroke, t.tau), (575.0, 0.5, 0.8, 0.0));
        assert_eq!(
            Actuator::new(Preset::Sized, 1.0, 0.0, 1.0, 0.0).unwrap_err().message,
            "v_act_max = 0: must be finite and > 0"
        );
        assert_eq!(
            Actuator::new(Preset::Sized, 1.0, 1.0, 1.0, -1.0).unwrap_err().message,
            "tau_act = -1: must be finite and >= 0"
        );
        assert!(Preset::from_index(2).unwrap_err().message.starts_with("actuator = 2:"));
    }
}
