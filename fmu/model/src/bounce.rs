//! The thesis's restitution-based bounce model, `contact_model` = 2 of the Catenary (thesis 4.2,
//! docs/model.md §3.7).
//!
//! A hybrid automaton with three phases:
//!
//! * **sliding**: the head presses the wire; the unilateral Kelvin–Voigt law of §3.3 acts (the
//!   thesis's "normal" mode). The head leaving the wire (F_s ≤ 0, E14) starts a flight.
//! * **flight** (E4.2.1A): no force. Within a communication step the head is predicted by
//!   E4.2.1A from its state at the step's start, and the impact (the gap to the free wire
//!   closing) is located by root finding inside the step.
//! * **contact** (E4.2.1B–E4.2.5, E4.2.9–E4.2.12): a clock of fixed duration ΔT = π/ω_d. The wire
//!   under the head is deflected by the impact oscillator δ(τ) = (u₊/ω_d)·e^(−σ·τ)·sin(ω_d·τ),
//!   u₊ = (ż4 + V_nv)₊ the approach velocity, and holds the head (bilaterally, "a common
//!   displacement") through its spring Kc and damper c_w; at τ = ΔT the wire point is back with
//!   relative velocity −e·u₊ (E4.2.9), the contact ends and the head flies again, or slides if
//!   it still presses the wire. An approach slower than `stick_velocity` sticks at once.
//!
//! The head itself is the pantograph's (the Pantograph FMU integrates it; the Catenary sees
//! z_head, v_head at the start of each step): the automaton owns the phase, the contact clock
//! and the impact's closed forms, which are the FMU state.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::catenary::{
    contact, risk_rank, ContactInputs, ContactOutputs, ContactParams, Line, WirePoint,
};
use crate::error::ModelError;
use crate::pantograph::PantographParams;
use crate::param_table::{IntegerChoice, Param};

crate::parameters! {
    /// The pantograph constants the bounce equations use (E4.2.1–E4.2.5), as Catenary
    /// parameters. The defaults are Table 3.2.2's pantograph as [`BounceParams::of_pantograph`]
    /// derives them, written as the exact values the thesis's numbers give (k3eq = 20 N/m,
    /// b3eq = 0.125 N·s/m, cos²θ = 8/9; a test checks the derivation).
    /// b3eq stays Table 3.2.2's (b3 = 150), not the Pantograph's default b3 of docs/model.md E24:
    /// here b3eq damps the 4 kg head's flight directly, with no boom mass or k4 between.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct BounceParams {
        /// The bouncing mass of E4.2.1 and E4.2.4 (kg): the head's m4 by default, where the thesis
        /// prints m3 + m4 (E16: the boom behind the head spring does not take part in an impact,
        /// and with 124 kg the contact lasts 0.64 s and pumps energy into the head).
        pub mass: f64 = Param::real("bounce_mass", 4.0).unit("kg").positive().describe("contact_model 2: the bouncing mass of E4.2.1 and E4.2.4: the head's m4 (docs/model.md E16; the thesis prints m3 + m4 = 124 kg)"),
        /// k3eq = 3·k3·d_kp²/L_pb² (N/m, E3.2.14).
        pub k3eq: f64 = Param::real("bounce_k3eq", 20.0).unit("N/m").positive().describe("contact_model 2: k3eq = 3*k3*d_kp^2/L_pb^2 (E3.2.14, Table 3.2.2)"),
        /// b3eq = 3·b3·d_bp²/L_pb² (N·s/m, E3.2.14).
        pub b3eq: f64 = Param::real("bounce_b3eq", 0.125).unit("N.s/m").non_negative().describe("contact_model 2: b3eq = 3*b3*d_bp^2/L_pb^2 (E3.2.14, Table 3.2.2)"),
        /// k4, the head spring (N/m).
        pub k4: f64 = Param::real("bounce_k4", 7000.0).unit("N/m").positive().describe("contact_model 2: k4, the head spring of E4.2.4 (Table 3.2.2)"),
        /// b4, the head damper (N·s/m).
        pub b4: f64 = Param::real("bounce_b4", 30.0).unit("N.s/m").non_negative().describe("contact_model 2: b4, the head damper of E4.2.3-E4.2.4 (Table 3.2.2)"),
        /// cos²θ of E4.2.2, taken with the head at the supports' wire height (1).
        pub cos2_theta: f64 = Param::real("bounce_cos2_theta", 8.0 / 9.0).unit("1").positive().max(1.0).describe("contact_model 2: cos^2(theta) of E4.2.1A-E4.2.2 with the head at H_cw"),
        /// Approach speed below which an impact sticks instead of bouncing (m/s): the end of the
        /// bounce sequence (the thesis's "eventually ... stick fully again") and the guard against
        /// an infinite sequence of ever shorter bounces.
        pub stick_velocity: f64 = Param::real("stick_velocity", DEFAULT_STICK_VELOCITY).unit("m/s").non_negative().describe("contact_model 2: approach speed below which an impact sticks (ends the bouncing)"),
        /// Which oscillator sets the contact's ω_d, ΔT and e (docs/model.md §3.7, E20).
        pub oscillator: Oscillator = Param::integer("bounce_oscillator", Oscillator::Head as i32).min(0.0).max(1.0).describe("contact_model 2: the impact oscillator (docs/model.md 3.7, E20): 0 thesis E4.2.4 (bounce_mass on keq + Kc, b3eq in series with b4), 1 the head's own (bounce_mass on bounce_k4 + Kc, damping bounce_b4)"),
    }
}

/// The impact oscillator of the restitution model (`bounce_oscillator`, E20).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Oscillator {
    /// 0: E4.2.4 as the thesis writes it: the mass on the whole pantograph's series stiffness
    /// keq = k3eq·k4/(k3eq + k4) plus Kc, damping b3eq·b4/(b3eq + b4).
    Thesis = 0,
    /// 1 (default): the head's own: the mass on k4 + Kc with the head damper b4. Over a contact
    /// of ≈ 0.06 s the boom behind k4 (m3/3 = 40 kg at the tip, on k3eq/3 = 6.7 N/m: a 0.07 Hz
    /// mode) barely moves, so k4 holds the head against an inertial boom and the wire's Kc
    /// pushes it back; the quasi-static wire has no contact stiffness of its own in series.
    Head = 1,
}

impl Oscillator {
    /// The Catenary's Integer parameter `bounce_oscillator`; a value without an oscillator is an
    /// error naming it.
    pub fn from_integer(v: i32) -> Result<Oscillator, ModelError> {
        match v {
            0 => Ok(Oscillator::Thesis),
            1 => Ok(Oscillator::Head),
            _ => Err(ModelError::new(format!(
                "bounce_oscillator = {v}: must be 0 (thesis E4.2.4, keq + Kc) or 1 (the head's own, k4 + Kc)"
            ))),
        }
    }
}

impl IntegerChoice for Oscillator {
    fn from_code(v: i32) -> Result<Oscillator, ModelError> {
        Oscillator::from_integer(v)
    }
}

/// The default [`BounceParams::stick_velocity`] (m/s): 1 cm/s, a bounce from it rises
/// u²·m4/(2·F_static) ≈ 2 µm, far inside the arcing gap of Table 4.4.1 (an assumption).
pub const DEFAULT_STICK_VELOCITY: f64 = 0.01;

impl BounceParams {
    /// The constants of a pantograph: the head's mass (E16), the referred springs and dampers,
    /// cos²θ with the head at H_cw (sin θ = (H_cw − H_pt)/L_pb).
    pub fn of_pantograph(p: &PantographParams) -> BounceParams {
        let d = p.derived();
        let sin_theta = (p.h_cw - p.h_pt) / p.l_pb;
        BounceParams {
            mass: p.m4,
            k3eq: d.k3eq,
            b3eq: d.b3eq,
            k4: p.k4,
            b4: p.b4,
            cos2_theta: 1.0 - sin_theta * sin_theta,
            stick_velocity: DEFAULT_STICK_VELOCITY,
            oscillator: Oscillator::Head,
        }
    }

    /// Every constant within its row's bounds: mass, k3eq, k4 finite and > 0; b3eq, b4,
    /// stick_velocity finite and ≥ 0; cos²θ in (0, 1].
    pub fn validate(&self) -> Result<(), ModelError> {
        self.check_bounds()
    }

    /// k3eq in series with k4, the pantograph's stiffness in E4.2.4 (N/m).
    pub fn k_series(&self) -> f64 {
        self.k3eq * self.k4 / (self.k3eq + self.k4)
    }

    /// b3eq in series with b4, the damping in E4.2.4 (N·s/m; 0 if both are 0).
    pub fn b_series(&self) -> f64 {
        let sum = self.b3eq + self.b4;
        if sum > 0.0 {
            self.b3eq * self.b4 / sum
        } else {
            0.0
        }
    }

    /// The oscillator's stiffness besides Kc and its damping (N/m, N·s/m): (keq, b3eq‖b4) for
    /// [`Oscillator::Thesis`], (k4, b4) for [`Oscillator::Head`].
    pub fn oscillator_constants(&self) -> (f64, f64) {
        match self.oscillator {
            Oscillator::Thesis => (self.k_series(), self.b_series()),
            Oscillator::Head => (self.k4, self.b4),
        }
    }

    /// The closed forms of an impact at a wire point of stiffness `kc` with approach velocity
    /// `u_plus` (E4.2.3–E4.2.5, E4.2.11) for the chosen [`Oscillator`]; `None` where E4.2.4's
    /// radicand is not positive (ω_d > 0 is required by the thesis).
    pub fn impact(&self, kc: f64, u_plus: f64) -> Option<Impact> {
        let m = self.mass;
        let (k, c) = self.oscillator_constants();
        // E4.2.4: ω_d = √(4·(k + Kc)·M − c²)/(2M), k = keq as printed, k4 for the head's own.
        let radicand = 4.0 * (k + kc) * m - c * c;
        if radicand.is_nan() || radicand <= 0.0 {
            return None;
        }
        let omega_d = radicand.sqrt() / (2.0 * m);
        // E4.2.5.
        let duration = PI / omega_d;
        // The decay rate of the same oscillator; e = e^(−σ·ΔT) (E4.2.3 with E16).
        let sigma = c / (2.0 * m);
        Some(Impact {
            omega_d,
            duration,
            sigma,
            restitution: (-sigma * duration).exp(),
            u_plus,
            // E4.2.11 as printed: D_c ≅ (ż4 + V_nv)·ΔT.
            d_c: u_plus * duration,
        })
    }

    /// E4.2.3's coefficient as the thesis prints it, e^(−b3eq·b4/(2·M·ω_d)) (E16: not
    /// dimensionless, no π); reported beside [`Impact::restitution`], not used.
    pub fn restitution_as_printed(&self, omega_d: f64) -> f64 {
        (-self.b3eq * self.b4 / (2.0 * self.mass * omega_d)).exp()
    }

    /// The free flight of E4.2.1A with the preload `f_static` (E16: the sign of this page).
    pub fn flight(&self, f_static: f64) -> FreeFlight {
        FreeFlight {
            mass: self.mass,
            damping: self.b3eq * self.cos2_theta,
            stiffness: self.k3eq * self.cos2_theta,
            force: f_static,
        }
    }
}

/// V_nv of E4.2.6–E4.2.8: the vertical component of the part of the travel speed `v` normal to
/// a wire of slope `slope` = Zc': tan θn = −1/Zc', V_nv = v·tan θn/(1 + tan²θn), written as
/// −v·Zc'/(1 + Zc'²) (the same value, finite where the wire is level).
pub fn v_nv(v: f64, slope: f64) -> f64 {
    -v * slope / (1.0 + slope * slope)
}

/// E4.2.9: the relative velocity (ż4 + V_nv) after a contact, −e·(ż4 + V_nv)₊.
pub fn rebound(u_plus: f64, restitution: f64) -> f64 {
    -restitution * u_plus
}

/// E4.2.1A in the coordinates of docs/model.md (z up, the preload pushing up):
/// M·z̈ = F − B·ż − K·z with B = b3eq·cos²θ, K = k3eq·cos²θ, F the preload.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FreeFlight {
    pub mass: f64,
    pub damping: f64,
    pub stiffness: f64,
    pub force: f64,
}

impl FreeFlight {
    /// z̈ at (z, ż).
    pub fn acceleration(&self, z: f64, v: f64) -> f64 {
        (self.force - self.damping * v - self.stiffness * z) / self.mass
    }

    /// (z, ż) a time `t` after (z0, v0): the exact solution of the linear equation (for the
    /// short flights of a bounce, with K·z ≪ F, the parabola z0 + v0·t + ½·z̈0·t²).
    pub fn at(&self, z0: f64, v0: f64, t: f64) -> (f64, f64) {
        let (m, b, k) = (self.mass, self.damping, self.stiffness);
        if k == 0.0 {
            if b == 0.0 {
                let a = self.force / m;
                return (z0 + v0 * t + 0.5 * a * t * t, v0 + a * t);
            }
            // M·ż' = F − B·ż: ż relaxes to F/B with time constant M/B.
            let (v_inf, tau) = (self.force / b, m / b);
            let decay = (-t / tau).exp();
            let dv = v0 - v_inf;
            return (z0 + v_inf * t + dv * tau * (1.0 - decay), v_inf + dv * decay);
        }
        // About the equilibrium z_eq = F/K: y'' + 2a·y' + w0²·y = 0.
        let y0 = z0 - self.force / k;
        let a = b / (2.0 * m);
        let w0_sq = k / m;
        let disc = w0_sq - a * a;
        let decay = (-a * t).exp();
        let (y, v) = if disc > 0.0 {
            let wd = disc.sqrt();
            let (s, c) = (wd * t).sin_cos();
            let c1 = (v0 + a * y0) / wd;
            (decay * (y0 * c + c1 * s), decay * (v0 * c - (w0_sq * y0 + a * v0) / wd * s))
        } else if disc == 0.0 {
            let c1 = v0 + a * y0;
            (decay * (y0 + c1 * t), decay * (v0 - a * c1 * t))
        } else {
            let r = (-disc).sqrt();
            let (r1, r2) = (-a + r, -a - r);
            let c1 = (v0 - r2 * y0) / (r1 - r2);
            let c2 = y0 - c1;
            let (e1, e2) = ((r1 * t).exp(), (r2 * t).exp());
            (c1 * e1 + c2 * e2, c1 * r1 * e1 + c2 * r2 * e2)
        };
        (y + self.force / k, v)
    }
}

/// The closed forms of one impact (E4.2.3–E4.2.5, E4.2.11).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Impact {
    /// ω_d (rad/s, E4.2.4).
    pub omega_d: f64,
    /// ΔT = π/ω_d (s, E4.2.5).
    pub duration: f64,
    /// σ = c/(2M), the decay rate of the impact oscillator (1/s).
    pub sigma: f64,
    /// e = e^(−σ·ΔT) (E4.2.3, E16).
    pub restitution: f64,
    /// (ż4 + V_nv)₊, the approach velocity (m/s, > 0: the head closing on the wire).
    pub u_plus: f64,
    /// D_c ≅ (ż4 + V_nv)·ΔT (m, E4.2.11).
    pub d_c: f64,
}

impl Impact {
    /// The wire's bounce deflection δ and its rate δ' a time `tau` into the contact: the impact
    /// oscillator δ(τ) = (u₊/ω_d)·e^(−σ·τ)·sin(ω_d·τ), which starts at 0 with the approach
    /// velocity and ends at τ = ΔT at 0 with −e·u₊ (E4.2.9). 0 outside [0, ΔT].
    pub fn deflection(&self, tau: f64) -> (f64, f64) {
        if !(0.0..=self.duration).contains(&tau) {
            return (0.0, 0.0);
        }
        let decay = (-self.sigma * tau).exp();
        let (s, c) = (self.omega_d * tau).sin_cos();
        let amplitude = self.u_plus / self.omega_d;
        (amplitude * decay * s, self.u_plus * decay * (c - self.sigma / self.omega_d * s))
    }
}

/// The phase of the automaton.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Phase {
    /// The head presses the wire: the Kelvin–Voigt law of §3.3.
    Sliding,
    /// No force; the head flies (E4.2.1A).
    Flight,
    /// The impact's contact, `clock` seconds into it (E4.2.1B–E4.2.5).
    Contact { impact: Impact, clock: f64 },
}

impl Phase {
    /// The Integer output `bounce_phase`: 0 sliding, 1 flight, 2 contact.
    pub fn code(&self) -> i32 {
        match self {
            Phase::Sliding => 0,
            Phase::Flight => 1,
            Phase::Contact { .. } => 2,
        }
    }
}

/// What the automaton carries from one step to the next (part of the FMU state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BounceState {
    pub phase: Phase,
    /// The last impact that bounced (for the outputs D_c, ΔT, u₊); None before the first.
    pub last_impact: Option<Impact>,
    /// Impacts so far: every approach that closed the gap, bouncing or sticking.
    pub impacts: u32,
}

impl Default for BounceState {
    /// Sliding: a run starts with the head on the wire.
    fn default() -> Self {
        BounceState { phase: Phase::Sliding, last_impact: None, impacts: 0 }
    }
}

/// Relative tolerance of the impact time (s): bisection to 1e-12 of the step, the root-finder
/// tolerance of the step-size tests.
const ROOT_TOLERANCE: f64 = 1e-12;

/// The longest piece of a step over which a single crossing of the gap is assumed (s): the
/// flight is scanned at multiples of it from the step's start, so that steps aligned on this
/// grid bracket the same root.
const SCAN_PIECE: f64 = 1e-4;

/// At most this many events (impacts, ends of contact) in one step: more means a bouncing
/// sequence shorter than the scan grid, which sticks.
const MAX_EVENTS: usize = 16;

/// One communication step of length `h` from the inputs `inputs` held at its start.
///
/// `law` is the §3.3 law (unilateral) at the inputs, [`crate::catenary::contact_from`]'s
/// answer: where the wire is absent or the head is de-wired it is returned unchanged and the
/// automaton restarts sliding. Returns the outputs at the step's end.
pub fn advance(
    state: &mut BounceState,
    law: ContactOutputs,
    line: &Line,
    contact: &ContactParams,
    params: &BounceParams,
    inputs: &ContactInputs,
    h: f64,
) -> ContactOutputs {
    if !law.wire_present || law.dewired {
        state.phase = Phase::Sliding;
        return law;
    }
    // The head leaves the wire at the step's start (F_s ≤ 0, E14): a flight begins.
    if state.phase == Phase::Sliding && !law.contact {
        state.phase = Phase::Flight;
    }
    if state.phase == Phase::Sliding {
        return law;
    }
    let step = Step { line, contact, params, inputs };
    let mut tau = 0.0;
    let mut settled = false;
    for _ in 0..MAX_EVENTS {
        match state.phase {
            Phase::Sliding => {
                settled = true;
                break;
            }
            Phase::Flight => match step.impact_time(tau, h) {
                None => {
                    settled = true;
                    break;
                }
                Some(t_hit) => {
                    tau = t_hit;
                    state.impacts += 1;
                    state.phase = step.impact_at(tau);
                    if let Phase::Contact { impact, .. } = state.phase {
                        state.last_impact = Some(impact);
                    }
                }
            },
            Phase::Contact { impact, clock } => {
                let t_end = tau + (impact.duration - clock);
                if t_end > h {
                    state.phase = Phase::Contact { impact, clock: clock + (h - tau) };
                    settled = true;
                    break;
                }
                // End of contact (E4.2.5): flight again unless the head still presses the wire.
                tau = t_end;
                state.phase = if step.gap_at(tau) >= 0.0 { Phase::Flight } else { Phase::Sliding };
            }
        }
    }
    if !settled {
        // More events in one step than MAX_EVENTS: a sequence of ever shorter bounces sticks.
        state.phase = Phase::Sliding;
    }
    step.outputs(state, law, h)
}

/// One step's data: the line, parameters and the head's state at the step's start.
struct Step<'a> {
    line: &'a Line,
    contact: &'a ContactParams,
    params: &'a BounceParams,
    inputs: &'a ContactInputs,
}

impl Step<'_> {
    /// The head (z, ż) predicted `tau` into the step by the free flight E4.2.1A.
    fn head(&self, tau: f64) -> (f64, f64) {
        let i = self.inputs;
        self.params.flight(i.f_static).at(i.z_head, i.v_head, tau)
    }

    /// The gap to the free wire `tau` into the step (m): z_touch − z_head, < 0 where the head
    /// would press the wire; +∞ where there is no wire.
    fn gap_at(&self, tau: f64) -> f64 {
        let w = self.line.wire_at(self.inputs.x + self.inputs.v * tau);
        if !w.present || w.kc <= 0.0 {
            return f64::INFINITY;
        }
        let z_touch = w.zc - self.inputs.f_static / w.kc;
        z_touch - self.head(tau).0
    }

    /// The first time in (from, h] where the flying head reaches the wire, located by
    /// bisection to [`ROOT_TOLERANCE`]·h inside the bracket the scan finds.
    fn impact_time(&self, from: f64, h: f64) -> Option<f64> {
        let mut lo = from;
        // Scan on the grid k·SCAN_PIECE from the step's start, then to h.
        let mut k = (from / SCAN_PIECE).floor() + 1.0;
        loop {
            let hi = (k * SCAN_PIECE).min(h);
            if hi > lo && self.gap_at(hi) < 0.0 {
                return Some(self.bisect(lo, hi, h));
            }
            if hi >= h {
                return None;
            }
            lo = hi.max(lo);
            k += 1.0;
        }
    }

    fn bisect(&self, mut lo: f64, mut hi: f64, h: f64) -> f64 {
        while hi - lo > ROOT_TOLERANCE * h.max(SCAN_PIECE) {
            let mid = 0.5 * (lo + hi);
            if self.gap_at(mid) < 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// The phase after an impact `tau` into the step: a contact with the closed forms at the
    /// impact point, or sliding if the approach is slower than `stick_velocity` (or E4.2.4 has
    /// no oscillation).
    fn impact_at(&self, tau: f64) -> Phase {
        let x = self.inputs.x + self.inputs.v * tau;
        let w = self.line.wire_at(x);
        let (_, v_head) = self.head(tau);
        // E4.2.9's relative velocity (ż4 + V_nv)₊.
        let u_plus = v_head + v_nv(self.inputs.v, w.slope);
        if u_plus <= self.params.stick_velocity {
            return Phase::Sliding;
        }
        match self.params.impact(w.kc, u_plus) {
            Some(impact) => Phase::Contact { impact, clock: 0.0 },
            None => Phase::Sliding,
        }
    }

    /// The outputs at the step's end (`h` into it) in the state's phase.
    fn outputs(&self, state: &BounceState, law: ContactOutputs, h: f64) -> ContactOutputs {
        let x = self.inputs.x + self.inputs.v * h;
        let w = self.line.wire_at(x);
        if !w.present || w.kc <= 0.0 {
            return law;
        }
        let (z, v_head) = match state.phase {
            // Stuck inside this step (at its start the head was off the wire): the §3.3 law
            // with the head where the flight brought it.
            Phase::Sliding => {
                let (z, v_head) = self.head(h);
                let at_end = ContactInputs { x, z_head: z, v_head, ..*self.inputs };
                return contact(&w, self.contact, &at_end);
            }
            Phase::Flight => self.head(h),
            // Held by the wire: the head moves with it, its state at the step's start advanced
            // at its velocity.
            Phase::Contact { .. } => {
                (self.inputs.z_head + self.inputs.v_head * h, self.inputs.v_head)
            }
        };
        airborne_outputs(state.phase, &w, self.contact, self.inputs, z, v_head)
    }
}

/// The outputs off the sliding law (docs/model.md §3.7): in flight, or held through the
/// impact's contact `clock` seconds into it, with the head at (`z`, `v_head`) over the wire
/// point `w` (present, Kc > 0) for the inputs' F_static and speed. The Co-Simulation step
/// takes the head from E4.2.1A's prediction, Model Exchange from its inputs (§3.8).
pub fn airborne_outputs(
    phase: Phase,
    w: &WirePoint,
    contact: &ContactParams,
    inputs: &ContactInputs,
    z: f64,
    v_head: f64,
) -> ContactOutputs {
    let f_static = inputs.f_static;
    let v_wire = inputs.v * w.slope;
    let f_s = f_static + w.kc * (z - w.zc);
    let mut out = ContactOutputs {
        f_s,
        z_wire: w.zc,
        dz_wire: w.slope,
        v_wire,
        k_wire: w.kc,
        h_wire: contact.h_cw + w.zc,
        z_touch: w.zc - f_static / w.kc,
        wire_present: true,
        ..ContactOutputs::default()
    };
    match phase {
        Phase::Flight => {
            out.f_raw = f_s + contact.c_w * (v_head - v_wire);
            out.gap = (-f_s / w.kc).max(0.0);
            out.risk = risk_rank(out.gap, false, true);
        }
        Phase::Contact { impact, clock } => {
            // E4.2.10–E4.2.12: the wire point under the head is deflected by δ and holds
            // the head through its spring and damper (bilateral over ΔT).
            let (delta, delta_rate) = impact.deflection(clock);
            let f =
                f_static + w.kc * (z - w.zc - delta) + contact.c_w * (v_head - v_wire - delta_rate);
            out.f_raw = f;
            out.f_applied = f;
            out.f_contact = f.max(0.0);
            out.contact = true;
        }
        Phase::Sliding => unreachable!("the sliding law is the caller's"),
    }
    out
}

#[cfg(test)]
#[path = "bounce_tests.rs"]
mod tests;
