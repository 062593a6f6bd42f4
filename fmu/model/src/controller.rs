//! PA-I controller of the active pantograph with planned de-/re-wirement, docs/model.md §6
//! (thesis E5.3.1–E5.3.3, 5.3.4, 6.2–6.3; defaults re-derived per E8, E9).
//!
//! Control law (§6.1): u = K·(1 + 1/(Ti·s))·(r − L(s)·y) + F_ff with the lead
//! L(s) = (1 + Kr·Tl·s)/(1 + Tl·s) on the measurement y (not on the error: a step or a corner of
//! the reference r gives no kick; from y to u it is C(s) = K·L(s)·(1 + 1/(Ti·s)) as before):
//!
//! - lead state ℓ:   Tl·ℓ̇ = y − ℓ,            u1 = K·(r − Kr·y − (1 − Kr)·ℓ)
//! - integrator ι:   ι̇ = u1/Ti  (ι̇ = 0 for Ti ≤ 0: PA, or P with Kr = 1)
//! - demand:         u = u1 + ι + F_ff, F_ff = F_hold in the position modes (the force that
//!   holds the lowered head against the preload), 0 in force mode;
//! - the actuator ([`crate::actuator`], §6.4) turns u into F_act: force and speed limits, lag
//!   and stroke ends; anti-windup freezes ι while u is beyond what the actuator can give and u1
//!   has the sign of the excess.
//!
//! The measured force passes a first-order filter τ·Ḟm = F_contact − Fm (τ = tau_meas, 0 = none).
//!
//! Modes (§6.2): 0 off, 1 force (r = F_ref, y = Fm), 2 lowering (the position demand z_d ramps
//! from z_head at v_a to −D_de and holds), 3 raising (z_d ramps up at v_a), where position modes
//! use r = z_d, y = z_head and the position gains. Transitions are evaluated once, at the start
//! of each step, with the inputs held over it. At 1 → 2 the integrator restarts at 0 (F_hold
//! carries the head; a bumpless switch would leave ι the force mode's +F and make the position
//! loop unwind it), 2 → 3 continues the same loop, 3 → 1 is bumpless (ℓ := y,
//! ι := u − K·(r − y)): the head, G_ia below the wire, approaches it softly.
//!
//! Integration: inputs are held over a step, so the filter (an exponential towards the held
//! F_contact) and the ramp (piecewise linear) are exact functions of the time σ into a
//! sub-step; RK4 integrates [ℓ, ι, σ, F_a, s] with them (F_a the actuator's lagged force, s its
//! stroke, driven by the held stroke speed v_act), and the limits and anti-windup act inside
//! every RK4 stage. Each sub-step is self-contained, so any communication step that is a
//! multiple of the solver step gives bit-identical results.

use serde::{Deserialize, Serialize};

use crate::actuator::{Actuator, Preset};
use crate::error::{require_finite, ModelError, Num};
use crate::integrator::{check_work, rk4_step, substeps};
use crate::param_table::Param;

mod me;
pub use me::{MeEvent, ME_INDICATORS, ME_STATES};

/// The actuator force that holds the lowered head at z_head = −D_de = −0.35 m where there is no
/// wire (N, §6.4): the static balance of §4.3 there with the default pantograph (a test below
/// recomputes it from the pantograph's equations: −1054.6 N).
pub const F_HOLD: f64 = -1055.0;

crate::parameters! {
    /// Parameters of §6.3 (defaults per E8, E9).
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct ControllerParams {
        /// false: mode 0, F_act = 0 (passive pantograph).
        pub enable: bool = Param::boolean("enable", true).describe("false: F_act = 0, the pantograph is passive (mode 0)"),
        /// Contact force reference, N (tunable).
        pub f_ref: f64 = Param::real("F_ref", 110.0).tunable().unit("N").positive().describe("Contact force reference"),
        /// Force-mode gain, unit 1 (N of actuator per N of error).
        pub k_f: f64 = Param::real("K_f", 6.5).unit("1").positive().describe("Force-mode gain K"),
        /// Force-mode phase-advance ratio Kr.
        pub kr_f: f64 = Param::real("Kr_f", 12.0).unit("1").positive().describe("Force-mode phase-advance ratio Kr"),
        /// Force-mode lead time constant Tl, s.
        pub tl_f: f64 = Param::real("Tl_f", 0.029).unit("s").positive().describe("Force-mode lead time constant Tl"),
        /// Force-mode integral time Ti, s; <= 0 drops the integrator.
        pub ti_f: f64 = Param::real("Ti_f", 0.73).unit("s").describe("Force-mode integral time Ti (<= 0: no integrator)"),
        /// Position-mode gain, N/m.
        pub k_p: f64 = Param::real("K_p", 10200.0).unit("N/m").positive().describe("Position-mode gain K"),
        pub kr_p: f64 = Param::real("Kr_p", 8.0).unit("1").positive().describe("Position-mode phase-advance ratio Kr"),
        pub tl_p: f64 = Param::real("Tl_p", 0.048).unit("s").positive().describe("Position-mode lead time constant Tl"),
        pub ti_p: f64 = Param::real("Ti_p", 1.96).unit("s").describe("Position-mode integral time Ti (<= 0: no integrator)"),
        /// Time constant of the force measurement filter, s; 0 = unfiltered.
        pub tau_meas: f64 = Param::real("tau_meas", 0.01).unit("s").non_negative().describe("Force measurement filter time constant (0: none)"),
        /// The actuator (§6.4): 0 sized (the four parameters below), 1 thesis Table 6.4.2.
        pub actuator: i32 = Param::integer("actuator", Preset::Sized as i32).min(0.0).max(1.0).describe("Actuator (docs/model.md 6.4): 0 sized (F_act_max, v_act_max, stroke), 1 thesis Table 6.4.2 (575 N, 0.5 m/s, 0.8 m)"),
        /// Actuator force limit, N.
        pub f_act_max: f64 = Param::real("F_act_max", 3000.0).unit("N").positive().describe("Actuator force limit (actuator = 0)"),
        /// Actuator stroke-speed limit, m/s.
        pub v_act_max: f64 = Param::real("v_act_max", 0.5).unit("m/s").positive().describe("Actuator stroke-speed limit (actuator = 0)"),
        /// Actuator stroke range, m (centred on the start position).
        pub stroke: f64 = Param::real("stroke", 0.8).unit("m").positive().describe("Actuator stroke range, centred on the start position (actuator = 0)"),
        /// Actuator force lag time constant, s (0: none).
        pub tau_act: f64 = Param::real("tau_act", 0.005).unit("s").non_negative().describe("Actuator force lag time constant (0: none)"),
        /// Feed-forward in the position modes: the actuator force holding the lowered head, N.
        pub f_hold: f64 = Param::real("F_hold", F_HOLD).unit("N").describe("Feed-forward in the position modes: the force holding the lowered head"),
        /// Smoothing time of the ramp's velocity feed-forward, s (0: none).
        pub t_ff: f64 = Param::real("T_ff", 0.1).unit("s").non_negative().describe("Smoothing time of the ramp's velocity feed-forward K_p (Kr_p - 1) Tl_p dz_d/dt (0: none)"),
        /// Position where lowering starts, m; < 0 disables this single window.
        pub x_dewire: f64 = Param::real("x_dewire", -1.0).unit("m").describe("Position where lowering starts (< 0: no position schedule)"),
        /// Position where raising starts, m; > x_dewire when x_dewire >= 0.
        pub x_rewire: f64 = Param::real("x_rewire", -1.0).unit("m").describe("Position where raising starts (> x_dewire)"),
        /// More windows: "x_dewire:x_rewire;…", increasing along the line.
        pub schedule: String = Param::string("schedule", "").describe("More de-wirements: \"x_dewire:x_rewire;...\", increasing"),
        /// Lowered head position below the support level, m (z_d = −D_de).
        pub d_de: f64 = Param::real("D_de", 0.35).unit("m").positive().describe("Lowered head position below the support level"),
        /// Vertical speed of the demand ramp, m/s.
        pub v_a: f64 = Param::real("v_a", 0.5).unit("m/s").positive().describe("Speed of the position demand ramp"),
        /// Gap below the contact point at which raising hands over to force control, m.
        pub g_ia: f64 = Param::real("G_ia", 0.05).unit("m").non_negative().describe("Gap below the contact point at which raising hands over to force control"),
    }
}

/// The gains of one mode: C(s) = K·(1 + Kr·Tl·s)/(1 + Tl·s)·(1 + 1/(Ti·s)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    pub k: f64,
    pub kr: f64,
    pub tl: f64,
    /// <= 0: no integrator.
    pub ti: f64,
}

/// One planned de-wirement: lower at `x_dewire`, raise at `x_rewire` (m along the line).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Window {
    pub x_dewire: f64,
    pub x_rewire: f64,
}

impl ControllerParams {
    pub fn force_gains(&self) -> Gains {
        Gains { k: self.k_f, kr: self.kr_f, tl: self.tl_f, ti: self.ti_f }
    }

    pub fn position_gains(&self) -> Gains {
        Gains { k: self.k_p, kr: self.kr_p, tl: self.tl_p, ti: self.ti_p }
    }

    /// Checks every parameter and the de-wirement windows.
    pub fn validate(&self) -> Result<(), ModelError> {
        // Messages name the parameters as the FMU declares them (the table above).
        self.check_bounds()?;
        self.actuator()?;
        self.windows().map(|_| ())
    }

    /// The actuator of §6.4 (limits checked by [`Actuator::new`]).
    pub fn actuator(&self) -> Result<Actuator, ModelError> {
        let preset = Preset::from_index(self.actuator)?;
        Actuator::new(preset, self.f_act_max, self.v_act_max, self.stroke, self.tau_act)
    }

    /// The de-wirement windows in order along the line: the single window (x_dewire, x_rewire)
    /// unless x_dewire < 0, and those of `schedule`. Each needs x_rewire > x_dewire, and each
    /// must start after the previous one ends; errors name the entry.
    pub fn windows(&self) -> Result<Vec<Window>, ModelError> {
        // (label for messages, window)
        let mut all: Vec<(String, Window)> = Vec::new();
        require_finite("x_dewire", self.x_dewire)?;
        if self.x_dewire >= 0.0 {
            require_finite("x_rewire", self.x_rewire)?;
            if self.x_rewire <= self.x_dewire {
                return Err(ModelError::new(format!(
                    "x_rewire = {}: must be > x_dewire = {}",
                    Num(self.x_rewire),
                    Num(self.x_dewire)
                )));
            }
            let w = Window { x_dewire: self.x_dewire, x_rewire: self.x_rewire };
            all.push((format!("x_dewire/x_rewire ({}:{})", Num(w.x_dewire), Num(w.x_rewire)), w));
        }
        // Empty entries (a trailing ';', blanks) are skipped; numbering counts the others.
        let entries = self.schedule.split(';').map(str::trim).filter(|e| !e.is_empty());
        for (i, entry) in entries.enumerate() {
            let label = format!("schedule entry {} ('{entry}')", i + 1);
            let w =
                parse_window(entry).map_err(|why| ModelError::new(format!("{label}: {why}")))?;
            all.push((label, w));
        }
        // The single window joins the schedule where it belongs along the line.
        all.sort_by(|a, b| a.1.x_dewire.total_cmp(&b.1.x_dewire));
        for pair in all.windows(2) {
            let ((prev_label, prev), (label, w)) = (&pair[0], &pair[1]);
            if w.x_dewire <= prev.x_rewire {
                return Err(ModelError::new(format!(
                    "{label}: x_dewire must be > the x_rewire of {prev_label} (windows must \
                     increase along the line without overlapping)"
                )));
            }
        }
        Ok(all.into_iter().map(|(_, w)| w).collect())
    }
}

fn parse_window(entry: &str) -> Result<Window, String> {
    let (a, b) = entry.split_once(':').ok_or_else(|| "expected 'x_dewire:x_rewire'".to_string())?;
    let number = |s: &str, name: &str| -> Result<f64, String> {
        match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("{name} '{}' is not a finite number", s.trim())),
        }
    };
    let w = Window { x_dewire: number(a, "x_dewire")?, x_rewire: number(b, "x_rewire")? };
    if w.x_rewire <= w.x_dewire {
        return Err("x_rewire must be > x_dewire".to_string());
    }
    Ok(w)
}

/// The controller's inputs, held over a step (§6.3).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControllerInputs {
    /// Contact force, N (≥ 0).
    pub f_contact: f64,
    /// Head displacement, m.
    pub z_head: f64,
    /// Head position at which contact begins here, m.
    pub z_touch: f64,
    pub wire_present: bool,
    /// Head position along the line, m.
    pub x: f64,
    /// The driver's manual de-wirement trigger (thesis 6.3.3): rising lowers, falling raises.
    pub dewire_request: bool,
    /// The actuator's stroke speed (pantograph.v_act), m/s.
    pub v_act: f64,
}

/// The Integer output `mode` (§6.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    Off = 0,
    Force = 1,
    Lowering = 2,
    Raising = 3,
}

/// The outputs of §6.3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControllerOutputs {
    /// Actuator force on the boom, N: the lagged drive force plus the stroke end's reaction.
    pub f_act: f64,
    /// The control law's force demand u, N (before the actuator).
    pub f_demand: f64,
    /// The actuator's stroke from its start position, m.
    pub s_act: f64,
    pub mode: i32,
    /// Position demand z_d in modes 2 and 3; z_head in modes 0 and 1 (no position demand), so
    /// the plotted demand is continuous where lowering starts.
    pub z_demand: f64,
    /// Control error of the current mode: N in mode 1, m in 2 and 3, 0 in mode 0.
    pub error: f64,
    /// The demand is beyond what the actuator can give (force or speed limit).
    pub saturated: bool,
}

/// What lowered the head: a window of the schedule (its index) or the driver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
enum Trigger {
    Window(usize),
    Manual,
}

/// A communication step cut into `total` RK4 steps of `dt` (see `Controller::plan`).
#[derive(Debug, Clone, Copy)]
struct Plan {
    dt: f64,
    total: u64,
}

/// A fixed step's cut in both modes (see [`Controller::fixed_step`]); `None`: nothing to
/// integrate.
#[derive(Debug, Clone, Copy)]
pub struct FixedStep {
    force: Option<(Plan, Decays)>,
    position: Option<(Plan, Decays)>,
}

/// The PA-I controller with its state (all serde: it is part of the FMU state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    params: ControllerParams,
    windows: Vec<Window>,
    /// First window not yet used (windows are consumed in order along the line).
    next_window: usize,
    /// Why the head is down, in modes 2 and 3.
    trigger: Option<Trigger>,
    mode: Mode,
    /// Filtered force Fm, N.
    filtered: f64,
    /// Lead state ℓ (unit of e).
    lead: f64,
    /// Integrator ι, N.
    integral: f64,
    /// The actuator's limits, and its lagged drive force F_a (N) and stroke s (m).
    actuator: Actuator,
    force: f64,
    stroke: f64,
    /// The ramp's velocity smoothed over T_ff, m/s (the velocity feed-forward's input).
    ramp_velocity: f64,
    /// Position demand z_d, m (meaningful in modes 2 and 3).
    z_demand: f64,
    previous_request: bool,
    /// Always true outside tests, which switch it off to show the windup it prevents.
    anti_windup: bool,
    /// Model Exchange's discrete state: the pieces of the piecewise laws, held between events.
    #[serde(default)]
    pieces: me::Pieces,
}

/// Everything a rate evaluation needs that is fixed over a sub-step.
struct SubStep {
    mode: Mode,
    gains: Gains,
    /// Filtered force at the start of the sub-step and the held input it tends to.
    filtered: f64,
    f_contact: f64,
    /// Position demand at the start of the sub-step.
    z_demand: f64,
    z_head: f64,
    v_act: f64,
    /// The drive's force range at the held v_act ([`Actuator::available`]), once per step
    /// instead of at every stage.
    available: (f64, f64),
    /// Where the ramp stops (−D_de lowering, z_touch − G_ia raising).
    ramp_target: f64,
    /// e^(−σ/τ) at the σ the RK4 stages and the step's end use.
    decays: Decays,
}

/// e^(−σ/τ) of the measurement filter at σ = Δt/2 and Δt (RK4's stage times besides 0, formed
/// exactly so by `rk4_step`), computed once per communication step instead of five times per
/// sub-step; any other σ is computed (bit-identical either way: the same expression).
#[derive(Debug, Clone, Copy)]
struct Decays {
    tau: f64,
    half: (f64, f64),
    full: (f64, f64),
}

impl Decays {
    fn new(tau: f64, dt: f64) -> Decays {
        let at = |sigma: f64| (sigma, (-sigma / tau).exp());
        Decays { tau, half: at(dt / 2.0), full: at(dt) }
    }

    fn at(&self, sigma: f64) -> f64 {
        match sigma {
            0.0 => 1.0,
            s if s == self.half.0 => self.half.1,
            s if s == self.full.0 => self.full.1,
            s => (-s / self.tau).exp(),
        }
    }
}

impl Controller {
    /// Validates `p` and parses its windows; mode 1 (or 0 when disabled), states at 0 until
    /// [`Controller::start`].
    pub fn new(p: ControllerParams) -> Result<Controller, ModelError> {
        p.validate()?;
        let windows = p.windows()?;
        let actuator = p.actuator()?;
        let mode = if p.enable { Mode::Force } else { Mode::Off };
        Ok(Controller {
            actuator,
            force: 0.0,
            stroke: 0.0,
            ramp_velocity: 0.0,
            params: p,
            windows,
            next_window: 0,
            trigger: None,
            mode,
            filtered: 0.0,
            lead: 0.0,
            integral: 0.0,
            z_demand: 0.0,
            previous_request: false,
            anti_windup: true,
            pieces: me::Pieces::default(),
        })
    }

    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Checks a controller decoded from bytes it may not have written (an FMU state): its
    /// parameters as [`Controller::new`] validates them, its windows the ones they give.
    pub fn check_restored(&self) -> Result<(), ModelError> {
        self.params.validate()?;
        if self.actuator != self.params.actuator()? {
            return Err(ModelError::new("its actuator does not follow from its parameters"));
        }
        if self.windows != self.params.windows()? {
            return Err(ModelError::new(
                "its de-wirement windows do not follow from x_dewire, x_rewire and schedule",
            ));
        }
        Ok(())
    }

    /// The parsed de-wirement windows, in order along the line.
    pub fn windows(&self) -> &[Window] {
        &self.windows
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// F_ref is tunable (§6.3); the force error follows it from the next evaluation on.
    pub fn set_f_ref(&mut self, f_ref: f64) -> Result<(), ModelError> {
        require_finite("F_ref", f_ref)?;
        self.params.f_ref = f_ref;
        Ok(())
    }

    /// Initial conditions at exit of initialization (§6.1 "Start"): force mode, the filter at
    /// its input, ℓ(0) = y(0) and ι(0) = −K·e(0), so that the demand is 0; the actuator at rest
    /// with no force at mid-stroke. A `dewire_request` already true then counts as a rising
    /// edge at the first step.
    pub fn start(&mut self, u: &ControllerInputs) {
        self.next_window = 0;
        self.trigger = None;
        self.z_demand = u.z_head;
        self.force = 0.0;
        self.stroke = 0.0;
        self.ramp_velocity = 0.0;
        if !self.params.enable {
            self.mode = Mode::Off;
            return;
        }
        self.mode = Mode::Force;
        self.filtered = u.f_contact;
        let e = self.params.f_ref - self.filtered;
        self.lead = self.filtered;
        self.integral = -self.params.k_f * e;
    }

    /// Advances over `h` with the inputs `u` held: first the mode transitions of §6.2 for these
    /// inputs (bumpless, §6.1), then RK4 in sub-steps of `solver_step`. `h <= 0` (or not
    /// finite) does nothing; a `solver_step` that is not finite and > 0 means one step of `h`.
    /// A step beyond [`crate::integrator::MAX_SUBSTEPS`] RK4 steps is refused before anything
    /// changes.
    pub fn step(
        &mut self,
        u: &ControllerInputs,
        h: f64,
        solver_step: f64,
    ) -> Result<(), ModelError> {
        // The mode, and with it Tl, may change below: refuse before anything changes if the
        // step is too long with the shorter Tl (more parts), then cut it with the new mode's.
        self.plan(h, solver_step, self.params.tl_f.min(self.params.tl_p))?;
        self.update_mode(u);
        if let Some(plan) = self.plan(h, solver_step, self.gains().tl)? {
            self.integrate(u, plan);
        }
        Ok(())
    }

    /// The cut of a step of `dt` (solver step `dt`) for [`Controller::step_fixed`], in both
    /// modes, with the filter's decays: computed once by a caller that steps at one fixed `dt`
    /// (the monolithic model's lock-step), where [`Controller::step`] computes it every call.
    /// Refused as `step(u, dt, dt)` would be.
    pub fn fixed_step(&self, dt: f64) -> Result<FixedStep, ModelError> {
        self.plan(dt, dt, self.params.tl_f.min(self.params.tl_p))?;
        let cut = |tl: f64| -> Result<Option<(Plan, Decays)>, ModelError> {
            Ok(self.plan(dt, dt, tl)?.map(|p| (p, Decays::new(self.params.tau_meas, p.dt))))
        };
        Ok(FixedStep {
            force: cut(self.params.force_gains().tl)?,
            position: cut(self.params.position_gains().tl)?,
        })
    }

    /// `step(u, dt, dt)` bit for bit, with the cut `fixed` from [`Controller::fixed_step`]`(dt)`
    /// of this controller (its parameters other than F_ref unchanged since).
    pub fn step_fixed(&mut self, u: &ControllerInputs, fixed: &FixedStep) {
        self.update_mode(u);
        let cut = if self.position_mode() { fixed.position } else { fixed.force };
        if let Some((plan, decays)) = cut {
            self.integrate_with(u, plan, decays);
        }
    }

    pub fn outputs(&self, u: &ControllerInputs) -> ControllerOutputs {
        self.outputs_on(
            u,
            |demand| self.actuator.target(demand, u.v_act),
            self.actuator.end_force(self.stroke, u.v_act),
        )
    }

    /// The outputs with the actuator's (target, excess) for a demand from `limit` and the end
    /// stop's reaction `end` (in mode 0 neither is used).
    fn outputs_on(
        &self,
        u: &ControllerInputs,
        limit: impl Fn(f64) -> (f64, f64),
        end: f64,
    ) -> ControllerOutputs {
        if self.mode == Mode::Off {
            return ControllerOutputs {
                f_act: 0.0,
                f_demand: 0.0,
                s_act: self.stroke,
                mode: Mode::Off as i32,
                z_demand: u.z_head,
                error: 0.0,
                saturated: false,
            };
        }
        let (demand, _) = self.law(&self.gains(), self.reference(), self.measurement(u));
        let (target, excess) = limit(demand);
        let f_act = self.actuator.lagged(self.force, target) + end;
        ControllerOutputs {
            f_act,
            f_demand: demand,
            s_act: self.stroke,
            mode: self.mode as i32,
            z_demand: if self.position_mode() { self.z_demand } else { u.z_head },
            error: self.error(u),
            saturated: excess != 0.0,
        }
    }

    fn position_mode(&self) -> bool {
        matches!(self.mode, Mode::Lowering | Mode::Raising)
    }

    fn gains(&self) -> Gains {
        if self.position_mode() {
            self.params.position_gains()
        } else {
            self.params.force_gains()
        }
    }

    /// Filtered force for the current state: with tau_meas = 0 the input itself.
    fn measured(&self, u: &ControllerInputs) -> f64 {
        if self.params.tau_meas > 0.0 {
            self.filtered
        } else {
            u.f_contact
        }
    }

    /// e = r − y of the current mode now: F_ref − Fm in force mode, z_d − z_head in position
    /// modes, 0 when off.
    fn error(&self, u: &ControllerInputs) -> f64 {
        match self.mode {
            Mode::Off => 0.0,
            _ => self.reference() - self.measurement(u),
        }
    }

    /// r of the current mode now: F_ref, or z_d in the position modes.
    fn reference(&self) -> f64 {
        if self.position_mode() {
            self.z_demand
        } else {
            self.params.f_ref
        }
    }

    /// y of the current mode now: Fm, or z_head in the position modes.
    fn measurement(&self, u: &ControllerInputs) -> f64 {
        if self.position_mode() {
            u.z_head
        } else {
            self.measured(u)
        }
    }

    /// The feed-forward of the current mode: F_hold plus the velocity feed-forward in the
    /// position modes, else 0.
    fn feed_forward(&self) -> f64 {
        self.feed_forward_with(self.ramp_velocity)
    }

    /// The feed-forward with the smoothed ramp velocity `v`: in the position modes
    /// F_hold + K·(Kr − 1)·Tl·v, what the measurement's lead takes away while the head follows
    /// the ramp at v (0 with T_ff = 0).
    fn feed_forward_with(&self, v: f64) -> f64 {
        if !self.position_mode() {
            return 0.0;
        }
        let g = self.params.position_gains();
        let velocity = if self.params.t_ff > 0.0 { g.k * (g.kr - 1.0) * g.tl * v } else { 0.0 };
        self.params.f_hold + velocity
    }

    /// The demand for reference `r` and measurement `y` with the present ℓ and ι.
    fn law(&self, g: &Gains, r: f64, y: f64) -> (f64, f64) {
        law(g, r, y, self.lead, self.integral, self.feed_forward())
    }

    /// §6.2 transitions for the held inputs, at most one per step. Lowering (scheduled or
    /// manual) applies in force and raising modes alike, and wins over re-contact.
    fn update_mode(&mut self, u: &ControllerInputs) {
        let rising = u.dewire_request && !self.previous_request;
        let falling = !u.dewire_request && self.previous_request;
        self.previous_request = u.dewire_request;
        match self.mode {
            Mode::Off => {}
            Mode::Force | Mode::Raising => {
                // Windows passed entirely (shorter than a step, or behind the start) are spent.
                while self.next_window < self.windows.len()
                    && u.x >= self.windows[self.next_window].x_rewire
                {
                    self.next_window += 1;
                }
                let scheduled = self.next_window < self.windows.len()
                    && u.x >= self.windows[self.next_window].x_dewire;
                if scheduled {
                    self.trigger = Some(Trigger::Window(self.next_window));
                    self.next_window += 1;
                    self.switch(Mode::Lowering, u);
                } else if rising {
                    self.trigger = Some(Trigger::Manual);
                    self.switch(Mode::Lowering, u);
                } else if self.mode == Mode::Raising
                    && u.wire_present
                    && self.z_demand >= u.z_touch - self.params.g_ia
                {
                    // Thesis 6.2.2, Fig. 6.2.4: hand over to force control G_ia below the wire.
                    self.trigger = None;
                    self.switch(Mode::Force, u);
                }
            }
            Mode::Lowering => {
                let scheduled = match self.trigger {
                    Some(Trigger::Window(i)) => {
                        self.windows.get(i).is_some_and(|w| u.x >= w.x_rewire)
                    }
                    _ => false,
                };
                if scheduled || falling {
                    self.switch(Mode::Raising, u);
                }
            }
        }
    }

    /// The mode switch of §6.1: the actuator's force is a state and stays continuous; the
    /// law's states are set as the module documentation says.
    fn switch(&mut self, to: Mode, u: &ControllerInputs) {
        let demand = self.outputs(u).f_demand;
        let from = self.mode;
        if to == Mode::Lowering {
            // The ramp starts at the head (§6.2); raising starts from the held z_d.
            self.z_demand = u.z_head;
        }
        self.mode = to;
        let y = self.measurement(u);
        match (from, to) {
            (Mode::Force, Mode::Lowering) => {
                // Reset: F_hold takes over from the force loop, ι learns only what F_hold misses.
                self.lead = y;
                self.integral = 0.0;
                self.ramp_velocity = 0.0;
            }
            (Mode::Raising, Mode::Force) => {
                // Bumpless: the demand of the position loop is where the force loop starts.
                self.lead = y;
                self.integral = demand - self.gains().k * (self.reference() - y);
                self.ramp_velocity = 0.0;
            }
            // Position to position (2 → 3, or lowering again while raising): the same loop.
            _ => {}
        }
    }

    /// How a step of `h` is cut with the lead time constant `tl` (None: nothing to integrate).
    fn plan(&self, h: f64, solver_step: f64, tl: f64) -> Result<Option<Plan>, ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Ok(None);
        }
        let solver_step =
            if solver_step.is_finite() && solver_step > 0.0 { solver_step } else { h };
        // RK4 on the lead is stable for Δt/Tl < 2.78 and accurate well below: cut each solver
        // step into equal parts of at most Tl/2 (1 part with the defaults). An integer number of
        // parts keeps every multiple of the solver step bit-identical.
        // Capped at 1000 parts so that an absurd Tl costs time, not a hang.
        // The actuator's lag (when it has one) is cut the same way.
        let fastest = [self.actuator.tau, self.params.t_ff]
            .into_iter()
            .filter(|&t| t > 0.0)
            .fold(tl, f64::min);
        let parts = (solver_step / (0.5 * fastest)).ceil().clamp(1.0, 1000.0);
        let steps = substeps(h, solver_step)?;
        check_work(steps.count as f64, parts as u64, h, solver_step)?;
        Ok(Some(Plan { dt: steps.size / parts, total: steps.count * parts as u64 }))
    }

    fn integrate(&mut self, u: &ControllerInputs, plan: Plan) {
        self.integrate_with(u, plan, Decays::new(self.params.tau_meas, plan.dt));
    }

    /// [`Controller::integrate`] with the decays at the plan's `dt` given.
    fn integrate_with(&mut self, u: &ControllerInputs, plan: Plan, decays: Decays) {
        if self.mode == Mode::Off {
            return;
        }
        let Plan { dt, total } = plan;
        let gains = self.gains();
        let ramp_target = self.ramp_target(u);
        let available = self.actuator.available(u.v_act);
        for _ in 0..total {
            let sub = SubStep {
                mode: self.mode,
                gains,
                filtered: self.filtered,
                f_contact: u.f_contact,
                z_demand: self.z_demand,
                z_head: u.z_head,
                v_act: u.v_act,
                available,
                ramp_target,
                decays,
            };
            let mut y =
                [self.lead, self.integral, 0.0, self.force, self.stroke, self.ramp_velocity];
            rk4_step(&mut y, dt, |y| self.rates(&sub, y));
            self.lead = y[0];
            self.integral = y[1];
            self.stroke = y[4];
            self.ramp_velocity = y[5];
            self.filtered = self.filter_at(&sub, dt);
            self.z_demand = self.ramp_at(&sub, dt);
            // Without lag the drive's force is the target at the sub-step's end.
            self.force = if self.actuator.tau > 0.0 {
                y[3]
            } else {
                let (r, m) = self.reference_and_measurement_at(&sub, dt);
                let ff = self.feed_forward();
                let (demand, _) = law(&gains, r, m, self.lead, self.integral, ff);
                Actuator::target_within(demand, available).0
            };
        }
    }

    /// Fm at σ into the sub-step: the exact solution F_contact + (Fm0 − F_contact)·e^(−σ/τ).
    fn filter_at(&self, sub: &SubStep, sigma: f64) -> f64 {
        if self.params.tau_meas > 0.0 {
            sub.f_contact + (sub.filtered - sub.f_contact) * sub.decays.at(sigma)
        } else {
            sub.f_contact
        }
    }

    /// z_d at σ into the sub-step (§6.2): lowering moves at v_a towards −D_de and holds there;
    /// raising moves up at v_a and holds at z_touch − G_ia, where the hand-over to force
    /// control happens (without wire, z_touch = 0: the head waits G_ia below the wire height
    /// instead of climbing to its end stop). Raising never pulls z_d down.
    fn ramp_at(&self, sub: &SubStep, sigma: f64) -> f64 {
        let travel = self.params.v_a * sigma;
        match sub.mode {
            Mode::Lowering if sub.z_demand > sub.ramp_target => {
                (sub.z_demand - travel).max(sub.ramp_target)
            }
            Mode::Lowering => (sub.z_demand + travel).min(sub.ramp_target),
            Mode::Raising => (sub.z_demand + travel).min(sub.ramp_target.max(sub.z_demand)),
            Mode::Off | Mode::Force => sub.z_demand,
        }
    }

    /// Where the ramp of the current position mode stops (§6.2): −D_de lowering, z_touch − G_ia
    /// raising.
    fn ramp_target(&self, u: &ControllerInputs) -> f64 {
        match self.mode {
            Mode::Lowering => -self.params.d_de,
            _ => u.z_touch - self.params.g_ia,
        }
    }

    /// (r, y) at σ into the sub-step.
    fn reference_and_measurement_at(&self, sub: &SubStep, sigma: f64) -> (f64, f64) {
        match sub.mode {
            Mode::Force => (self.params.f_ref, self.filter_at(sub, sigma)),
            _ => (self.ramp_at(sub, sigma), sub.z_head),
        }
    }

    /// The ramp's slope at σ into the sub-step (the derivative of [`Controller::ramp_at`]).
    fn ramp_slope_at(&self, sub: &SubStep, sigma: f64) -> f64 {
        let travel = self.params.v_a * sigma;
        match sub.mode {
            Mode::Lowering if sub.z_demand - travel > sub.ramp_target => -self.params.v_a,
            Mode::Lowering if sub.z_demand + travel < sub.ramp_target => self.params.v_a,
            Mode::Raising if sub.z_demand + travel < sub.ramp_target => self.params.v_a,
            _ => 0.0,
        }
    }

    /// Rates of [ℓ, ι, σ, F_a, s, v_ff]: Tl·ℓ̇ = y − ℓ, ι̇ = u1/Ti unless frozen by
    /// anti-windup, σ̇ = 1, the actuator's lag towards the demand it can give, ṡ = v_act, and
    /// T_ff·v̇_ff = ż_d − v_ff.
    fn rates(&self, sub: &SubStep, y: &[f64; 6]) -> [f64; 6] {
        let [lead, integral, sigma, force, _, ramp_velocity] = *y;
        let (r, m) = self.reference_and_measurement_at(sub, sigma);
        let ff = self.feed_forward_with(ramp_velocity);
        let [lead_rate, integral_rate, force_rate] =
            self.loop_rates(&sub.gains, (r, m), (lead, integral, force), ff, |demand, u1| {
                let (target, excess) = Actuator::target_within(demand, sub.available);
                (target, self.frozen(u1, excess))
            });
        [
            lead_rate,
            integral_rate,
            1.0,
            force_rate,
            sub.v_act,
            self.velocity_rate(self.ramp_slope_at(sub, sigma), ramp_velocity),
        ]
    }

    /// Rates of ℓ, ι and F_a for the reference and measurement (r, y) and the states (ℓ, ι, F_a), with the
    /// actuator's target and the anti-windup freeze that `limit` gives for (demand, u1).
    fn loop_rates(
        &self,
        g: &Gains,
        (r, m): (f64, f64),
        (lead, integral, force): (f64, f64, f64),
        feed_forward: f64,
        limit: impl Fn(f64, f64) -> (f64, bool),
    ) -> [f64; 3] {
        let (demand, u1) = law(g, r, m, lead, integral, feed_forward);
        let (target, frozen) = limit(demand, u1);
        let integral_rate = if g.ti > 0.0 && !frozen { u1 / g.ti } else { 0.0 };
        [(m - lead) / g.tl, integral_rate, self.actuator.force_rate(force, target)]
    }

    /// Anti-windup: ι is frozen while the demand is beyond what the actuator gives (`excess`)
    /// and u1 pushes further that way.
    fn frozen(&self, u1: f64, excess: f64) -> bool {
        self.anti_windup && excess != 0.0 && u1 * excess > 0.0
    }

    /// v̇_ff = (ż_d − v_ff)/T_ff in the position modes with the ramp's slope `slope`, else 0.
    fn velocity_rate(&self, slope: f64, ramp_velocity: f64) -> f64 {
        if self.params.t_ff > 0.0 && self.position_mode() {
            (slope - ramp_velocity) / self.params.t_ff
        } else {
            0.0
        }
    }
}

/// The law of §6.1 with the lead on the measurement: u1 = K·(r − Kr·y − (1 − Kr)·ℓ) and the
/// demand u1 + ι + F_ff; returns (demand, u1).
fn law(g: &Gains, r: f64, y: f64, lead: f64, integral: f64, feed_forward: f64) -> (f64, f64) {
    let u1 = g.k * (r - g.kr * y - (1.0 - g.kr) * lead);
    (u1 + integral + feed_forward, u1)
}

/// Numerator and denominator of C(s) = K·(1 + Kr·Tl·s)/(1 + Tl·s)·(1 + 1/(Ti·s)) (E5.3.2,
/// E5.3.3), coefficients of s, highest power first, leading zeros dropped. Ti <= 0: the PA
/// K·(Kr·Tl·s + 1)/(Tl·s + 1); otherwise K·(Kr·Tl·s + 1)(Ti·s + 1) / ((Tl·s + 1)·Ti·s).
pub fn transfer_function(g: &Gains) -> (Vec<f64>, Vec<f64>) {
    let (num, den) = if g.ti > 0.0 {
        (
            vec![g.k * g.kr * g.tl * g.ti, g.k * (g.kr * g.tl + g.ti), g.k],
            vec![g.tl * g.ti, g.ti, 0.0],
        )
    } else {
        (vec![g.k * g.kr * g.tl, g.k], vec![g.tl, 1.0])
    };
    (strip_leading_zeros(num), strip_leading_zeros(den))
}

fn strip_leading_zeros(mut c: Vec<f64>) -> Vec<f64> {
    let first = c.iter().position(|&a| a != 0.0).unwrap_or(c.len().saturating_sub(1));
    c.drain(..first);
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::{B_END, K_END};

    /// `step_fixed` with the cut of `fixed_step(dt)` is `step(u, dt, dt)` to the bit, through
    /// force control, a manual lowering and the raising back (both modes' cuts).
    #[test]
    fn a_fixed_step_is_step_bit_for_bit() {
        let dt = 1e-4;
        let mut a = Controller::new(ControllerParams::default()).unwrap();
        let start = ControllerInputs {
            f_contact: 100.0,
            z_head: 0.0,
            z_touch: 0.0,
            wire_present: true,
            x: 0.0,
            dewire_request: false,
            v_act: 0.0,
        };
        a.start(&start);
        let mut b = a.clone();
        let fixed = b.fixed_step(dt).unwrap();
        let mut modes = Vec::new();
        for k in 0..30_000 {
            let t = k as f64 * dt;
            let u = ControllerInputs {
                f_contact: 100.0 + 30.0 * (40.0 * t).sin(),
                z_head: 0.01 * (3.0 * t).sin(),
                x: 20.0 * t,
                dewire_request: (0.5..1.5).contains(&t),
                ..start
            };
            a.step(&u, dt, dt).unwrap();
            b.step_fixed(&u, &fixed);
            assert_eq!(a, b, "at step {k}");
            modes.push(a.mode());
        }
        for m in [Mode::Force, Mode::Lowering, Mode::Raising] {
            assert!(modes.contains(&m), "{m:?} was not reached");
        }
    }

    /// Force mode, no filter, no saturation: the loop is open and e is whatever we feed.
    fn open_loop(g: Gains) -> Controller {
        Controller::new(ControllerParams {
            k_f: g.k,
            kr_f: g.kr,
            tl_f: g.tl,
            ti_f: g.ti,
            tau_meas: 0.0,
            f_act_max: 1e12,
            tau_act: 0.0,
            ..ControllerParams::default()
        })
        .unwrap()
    }

    fn force_input(f_contact: f64) -> ControllerInputs {
        ControllerInputs { f_contact, wire_present: true, ..ControllerInputs::default() }
    }

    /// Unit error step from rest (e = 0 at start, so ℓ(0) = ι(0) = 0). Inverse Laplace of
    /// C(s)/s: PA u(t) = K·[1 + (Kr − 1)·e^(−t/Tl)] (P: Kr = 1, u = K), and PA-I adds
    /// ι(t) = ∫u/Ti = (K/Ti)·[t + (Kr − 1)·Tl·(1 − e^(−t/Tl))].
    fn analytic(g: &Gains, t: f64) -> f64 {
        let decay = (-t / g.tl).exp();
        let pa = g.k * (1.0 + (g.kr - 1.0) * decay);
        let i =
            if g.ti > 0.0 { g.k / g.ti * (t + (g.kr - 1.0) * g.tl * (1.0 - decay)) } else { 0.0 };
        pa + i
    }

    #[test]
    fn step_responses_match_the_transfer_functions() {
        let f_ref = ControllerParams::default().f_ref;
        for g in [
            Gains { k: 6.5, kr: 1.0, tl: 0.029, ti: 0.0 },     // P
            Gains { k: 6.5, kr: 12.0, tl: 0.029, ti: 0.0 },    // PA
            Gains { k: 6.5, kr: 12.0, tl: 0.029, ti: 0.73 },   // PA-I
            Gains { k: 59.6, kr: 12.0, tl: 0.0126, ti: -1.0 }, // the thesis's PA
        ] {
            let mut c = open_loop(g);
            c.start(&force_input(f_ref));
            assert_eq!(c.outputs(&force_input(f_ref)).f_act, 0.0);
            let u = force_input(f_ref - 1.0); // e = +1 N from t = 0
            assert!((c.outputs(&u).f_act - analytic(&g, 0.0)).abs() < 1e-12, "t = 0: K·Kr");
            let mut worst: f64 = 0.0;
            for n in 1..=2000 {
                c.step(&u, 1e-3, 1e-4).unwrap();
                let want = analytic(&g, n as f64 * 1e-3);
                worst = worst.max((c.outputs(&u).f_act / want - 1.0).abs());
            }
            assert!(worst < 1e-6, "{g:?}: worst relative error {worst}");
        }
    }

    #[test]
    fn transfer_function_coefficients() {
        let g = Gains { k: 2.0, kr: 3.0, tl: 0.5, ti: 4.0 };
        // 2·(1.5s + 1)(4s + 1) / ((0.5s + 1)·4s) = (12s² + 11s + 2) / (2s² + 4s)
        assert_eq!(transfer_function(&g), (vec![12.0, 11.0, 2.0], vec![2.0, 4.0, 0.0]));
        let pa = Gains { ti: 0.0, ..g };
        assert_eq!(transfer_function(&pa), (vec![3.0, 2.0], vec![0.5, 1.0]));
        let p = Gains { kr: 1.0, tl: 0.0, ti: -1.0, ..g };
        assert_eq!(transfer_function(&p), (vec![2.0], vec![1.0]));
    }

    #[test]
    fn start_gives_zero_force_and_the_filter_starts_at_its_input() {
        let mut c = Controller::new(ControllerParams::default()).unwrap();
        let u = force_input(50.0);
        c.start(&u);
        let o = c.outputs(&u);
        assert_eq!(o.f_act, 0.0);
        assert_eq!((o.mode, o.error, o.saturated), (1, 60.0, false));
        // Held input = filter state: the filter does not move, the output stays continuous.
        c.step(&u, 1e-3, 1e-4).unwrap();
        assert_eq!(c.filtered, 50.0);
        assert!(c.outputs(&u).f_act > 0.0 && c.outputs(&u).f_act < 1.0);
    }

    #[test]
    fn measurement_filter_is_first_order() {
        let mut c =
            Controller::new(ControllerParams { ti_f: 0.0, ..ControllerParams::default() }).unwrap();
        c.start(&force_input(110.0));
        let u = force_input(100.0);
        for _ in 0..10 {
            c.step(&u, 1e-3, 1e-4).unwrap();
        }
        // 10 ms = one tau_meas: Fm = 100 + 10·e^(−1).
        assert!((c.filtered - (100.0 + 10.0 * (-1f64).exp())).abs() < 1e-12);
        assert!((c.outputs(&u).error - (110.0 - c.filtered)).abs() < 1e-15);
    }

    #[test]
    fn disabled_is_off_with_no_force() {
        let mut c =
            Controller::new(ControllerParams { enable: false, ..ControllerParams::default() })
                .unwrap();
        let u = ControllerInputs { dewire_request: true, x: 100.0, ..force_input(0.0) };
        c.start(&u);
        c.step(&u, 1e-3, 1e-4).unwrap();
        let o = c.outputs(&u);
        assert_eq!((o.f_act, o.mode, o.error, o.saturated), (0.0, 0, 0.0, false));
        assert_eq!(c.mode(), Mode::Off);
    }

    /// PA-I driven into saturation by a large error for 1 s, then the error reverses.
    fn windup_run(anti_windup: bool) -> (Controller, f64, f64) {
        let mut c = Controller::new(ControllerParams {
            tau_meas: 0.0,
            f_act_max: 500.0,
            tau_act: 0.0,
            ..ControllerParams::default()
        })
        .unwrap();
        c.anti_windup = anti_windup;
        c.start(&force_input(110.0));
        let push = force_input(0.0); // e = +110 N: u1 ≥ K·e = 715 N > 500 N all along
        for _ in 0..1000 {
            c.step(&push, 1e-3, 1e-4).unwrap();
            let o = c.outputs(&push);
            assert_eq!(o.f_act, 500.0, "clamped at F_act_max");
            assert!(o.saturated);
        }
        let integral_after_push = c.integral;
        let back = force_input(120.0); // e = −10 N
        let mut time_saturated = 0.0;
        for _ in 0..3000 {
            c.step(&back, 1e-3, 1e-4).unwrap();
            if c.outputs(&back).saturated {
                time_saturated += 1e-3;
            }
        }
        (c, integral_after_push, time_saturated)
    }

    #[test]
    fn saturation_clamps_and_anti_windup_freezes_the_integrator() {
        let (c, frozen, sat_time) = windup_run(true);
        assert_eq!(frozen, 0.0, "ι stays at its start value −K·e(0) = 0 while saturated");
        // After the reversal only the lead's kick saturates (now downwards), while
        // |u1| = K·|−10 − 1320·e^(−t/Tl)| > 500 N, i.e. for t < Tl·ln(1320/66.92) = 0.0865 s.
        assert!((sat_time - 0.0865f64).abs() < 1.5e-3, "saturated {sat_time} s after the reversal");
        assert!(!c.outputs(&force_input(120.0)).saturated);
        // Without anti-windup ι integrates u1/Ti: (K·e/Ti)·[t + (Kr − 1)·Tl·(1 − e^(−t/Tl))].
        let (_, wound, sat_time) = windup_run(false);
        let (k, kr, tl, ti) = (6.5, 12.0, 0.029, 0.73);
        let want = k * 110.0 / ti * (1.0 + (kr - 1.0) * tl * (1.0 - (-1.0f64 / tl).exp()));
        assert!((wound / want - 1.0).abs() < 1e-6, "{wound} vs {want}");
        assert!(wound > 1000.0, "windup of {wound} N");
        // ι then unwinds at u1/Ti ≈ −89 N/s: saturated (at +500 N) for the whole 3 s.
        assert!(sat_time > 2.9, "the wound-up integrator holds saturation for {sat_time} s");
    }

    #[test]
    fn a_step_is_cut_with_the_gains_of_the_mode_it_switches_to() {
        // Tl_p short enough that position control cuts each 0.1 ms solver step into 20 parts
        // (at most Tl/2 each); Tl_f (29 ms) needs 1. The step at x = 10 switches force control
        // to lowering.
        let p = ControllerParams { tl_p: 1e-5, ..scheduled("10:30") };
        let mut u = ControllerInputs { x: 5.0, ..force_input(110.0) };
        let mut a = Controller::new(p.clone()).unwrap();
        a.start(&u);
        u.x = 10.0;
        let (mut b, mut c) = (a.clone(), a.clone());
        a.step(&u, 1e-3, 1e-4).unwrap();
        assert_eq!(a.mode(), Mode::Lowering);
        // As specified: the transition first, then RK4 cut for the new mode's Tl...
        b.update_mode(&u);
        let plan = b.plan(1e-3, 1e-4, p.tl_p).unwrap().unwrap();
        assert_eq!(plan.total, 200);
        b.integrate(&u, plan);
        assert_eq!(a, b);
        // ...not for the old one's (which would be a different, and for Tl_p unstable, cut).
        c.update_mode(&u);
        let old = c.plan(1e-3, 1e-4, p.tl_f).unwrap().unwrap();
        assert_eq!(old.total, 10);
        c.integrate(&u, old);
        assert_ne!(a, c);
    }

    fn scheduled(schedule: &str) -> ControllerParams {
        ControllerParams { schedule: schedule.to_string(), ..ControllerParams::default() }
    }

    /// Drives the controller along x = 14·t with a head that follows the demand perfectly
    /// (z_head := z_demand of the last step) and a steady 110 N while in contact.
    struct Script {
        c: Controller,
        u: ControllerInputs,
        t: f64,
        /// The head follows the demand (else it stays where it is).
        follow: bool,
    }

    impl Script {
        fn new(p: ControllerParams) -> Script {
            let u = ControllerInputs {
                f_contact: 110.0,
                z_head: -0.1,
                z_touch: -0.1,
                wire_present: true,
                x: 0.0,
                dewire_request: false,
                v_act: 0.0,
            };
            let mut c = Controller::new(p).unwrap();
            c.start(&u);
            Script { c, u, t: 0.0, follow: true }
        }

        /// One 1 ms step; returns (F_act before the step's switch, F_act right after it).
        fn step(&mut self) -> (f64, f64) {
            let switched = self.step_switch();
            self.finish_step();
            switched
        }

        /// The switch of a step: (F_act before, F_act right after).
        fn step_switch(&mut self) -> (f64, f64) {
            let before = self.c.outputs(&self.u).f_act;
            self.c.update_mode(&self.u);
            (before, self.c.outputs(&self.u).f_act)
        }

        /// The integration of a step after its switch.
        fn finish_step(&mut self) {
            let plan = self
                .c
                .plan(1e-3, 1e-4, self.c.gains().tl)
                .unwrap()
                .expect("a 1 ms step integrates");
            self.c.integrate(&self.u, plan);
            self.t += 1e-3;
            self.u.x = 14.0 * self.t;
            let o = self.c.outputs(&self.u);
            if o.mode >= 2 && self.follow {
                self.u.z_head = o.z_demand;
            }
        }
    }

    #[test]
    fn schedule_drives_modes_1_2_3_1_along_x() {
        let mut s = Script::new(scheduled("10:30"));
        let mut log: Vec<(i32, f64)> = vec![(1, 0.0)];
        let mut z_min: f64 = 0.0;
        while s.t < 3.0 {
            let x = s.u.x; // the position the step's transitions saw
            s.step();
            let o = s.c.outputs(&s.u);
            z_min = z_min.min(o.z_demand);
            if o.mode != log.last().unwrap().0 {
                log.push((o.mode, x));
            }
        }
        let modes: Vec<i32> = log.iter().map(|m| m.0).collect();
        assert_eq!(modes, [1, 2, 3, 1]);
        // Switches within one step (14 mm) of the scheduled positions.
        assert!(log[1].1 >= 10.0 && log[1].1 < 10.0 + 0.015, "lowering at {}", log[1].1);
        assert!(log[2].1 >= 30.0 && log[2].1 < 30.0 + 0.015, "raising at {}", log[2].1);
        // Lowered to −D_de exactly; raised at v_a from −0.35 to z_touch − G_ia = −0.15:
        // 0.4 s = 5.6 m after x_rewire.
        assert!((z_min + 0.35).abs() < 1e-15);
        assert!((log[3].1 - 35.6).abs() < 0.03, "force mode again at {}", log[3].1);
        assert_eq!(s.c.next_window, 1);
    }

    #[test]
    fn ramp_runs_at_v_a() {
        let mut s = Script::new(scheduled("10:30"));
        while s.c.mode() != Mode::Lowering {
            s.step();
        }
        // The switching step started the ramp at z_head = −0.1 and ran it for 1 ms.
        assert!((s.c.outputs(&s.u).z_demand - (-0.1 - 0.5e-3)).abs() < 1e-15);
        for _ in 0..200 {
            s.step();
        }
        assert!((s.c.outputs(&s.u).z_demand - (-0.1 - 0.5 * 0.201)).abs() < 1e-12);
    }

    #[test]
    fn switches_reset_at_lowering_continue_when_raising_and_are_bumpless_back_to_force() {
        let mut s = Script::new(scheduled("10:30"));
        // Make the force loop work before the switch: a force below F_ref.
        s.u.f_contact = 80.0;
        let mut switches = Vec::new();
        while s.t < 3.0 {
            let mode = s.c.mode();
            let demand_before = s.c.outputs(&s.u).f_demand;
            let integral_before = s.c.integral;
            let (before, after) = s.step_switch();
            if s.c.mode() != mode {
                switches.push((mode, s.c.mode()));
                // The actuator's force is a state: continuous at every switch.
                assert_eq!(before, after, "{mode:?} → {:?}", s.c.mode());
                let demand = s.c.outputs(&s.u).f_demand;
                match (mode, s.c.mode()) {
                    (Mode::Force, Mode::Lowering) => {
                        assert!(demand_before > 100.0, "the force loop pushed: {demand_before}");
                        // Reset: ι = 0, ℓ = z_head, so the demand is the feed-forward F_hold.
                        assert_eq!(s.c.integral, 0.0);
                        assert_eq!(demand, F_HOLD);
                    }
                    (Mode::Lowering, Mode::Raising) => {
                        assert_eq!(s.c.integral, integral_before, "the same loop goes on");
                    }
                    _ => {
                        assert!((demand - demand_before).abs() < 1e-9 * demand_before.abs());
                    }
                }
            }
            s.finish_step();
            if s.c.mode() == Mode::Raising {
                s.u.f_contact = 0.0; // out of contact while raising
            }
        }
        use Mode::*;
        assert_eq!(switches, [(Force, Lowering), (Lowering, Raising), (Raising, Force)]);
    }

    #[test]
    fn the_lead_acts_on_the_measurement_so_the_ramp_corner_gives_no_kick() {
        // The head held still (it does not follow): at the lowering corner the error's slope
        // jumps by v_a. A lead on the error would add K·(Kr − 1)·v_a·Tl·(1 − e^(−t/Tl)) within
        // Tl; on the measurement the demand moves only by the P and I parts (and the smoothed
        // velocity feed-forward, off here).
        let p = ControllerParams { t_ff: 0.0, tau_act: 0.0, ..scheduled("10:30") };
        let mut s = Script::new(p);
        s.follow = false;
        while s.c.mode() != Mode::Lowering {
            s.step();
        }
        let g = s.c.params.position_gains();
        let start = s.c.outputs(&s.u).f_demand;
        for _ in 0..48 {
            s.step();
        }
        // From 1 ms into the ramp (the switching step ran it) to 49 ms: the P and I parts of
        // the ramp error e(t) = −v_a·t, K·e + K/Ti·∫e.
        let (t0, t) = (0.001, 0.049);
        let want = g.k * (-0.5 * (t - t0)) + g.k / g.ti * (-0.5 * 0.5 * (t * t - t0 * t0));
        let moved = s.c.outputs(&s.u).f_demand - start;
        assert!((moved - want).abs() < 0.02 * want.abs(), "{moved} vs {want}");
        let kick = g.k * (g.kr - 1.0) * 0.5 * g.tl * (1.0 - (-t / g.tl).exp());
        assert!(kick > 3.0 * want.abs(), "a lead on the error would add {kick} N");
    }

    #[test]
    fn manual_request_lowers_and_raises() {
        let mut s = Script::new(ControllerParams::default());
        for _ in 0..100 {
            s.step();
        }
        assert_eq!(s.c.mode(), Mode::Force, "no schedule: stays in force mode");
        s.u.dewire_request = true;
        s.step();
        assert_eq!(s.c.mode(), Mode::Lowering, "rising edge");
        for _ in 0..2000 {
            s.step();
        }
        assert_eq!(s.c.mode(), Mode::Lowering, "held while the request stays");
        assert!((s.c.outputs(&s.u).z_demand + 0.35).abs() < 1e-15);
        s.u.dewire_request = false;
        s.step();
        assert_eq!(s.c.mode(), Mode::Raising, "falling edge");
        for _ in 0..450 {
            s.step();
        }
        assert_eq!(s.c.mode(), Mode::Force, "0.2 m at 0.5 m/s: back in contact mode");
    }

    #[test]
    fn raising_waits_for_the_wire() {
        let mut s = Script::new(ControllerParams::default());
        s.u.dewire_request = true;
        s.step();
        s.u.dewire_request = false;
        s.step();
        assert_eq!(s.c.mode(), Mode::Raising);
        s.u.wire_present = false;
        s.u.z_touch = 0.0; // the catenary's value where there is no wire
        for _ in 0..2000 {
            s.step();
        }
        assert_eq!(s.c.mode(), Mode::Raising);
        assert!((s.c.outputs(&s.u).z_demand + 0.05).abs() < 1e-15, "held G_ia below the wire");
        s.u.wire_present = true;
        s.u.z_touch = -0.1;
        s.step();
        assert_eq!(s.c.mode(), Mode::Force);
    }

    #[test]
    fn windows_combine_and_parse_errors_name_the_entry() {
        let p = ControllerParams {
            x_dewire: 100.0,
            x_rewire: 130.0,
            schedule: " 10:20; 300:330 ;".into(),
            ..ControllerParams::default()
        };
        let w = Controller::new(p).unwrap().windows().to_vec();
        let pairs: Vec<(f64, f64)> = w.iter().map(|w| (w.x_dewire, w.x_rewire)).collect();
        assert_eq!(pairs, [(10.0, 20.0), (100.0, 130.0), (300.0, 330.0)]);
        assert!(Controller::new(ControllerParams::default()).unwrap().windows().is_empty());

        let err = |p: ControllerParams| Controller::new(p).unwrap_err().message;
        assert_eq!(
            err(scheduled("10:20;30:20")),
            "schedule entry 2 ('30:20'): x_rewire must be > x_dewire"
        );
        assert_eq!(
            err(scheduled("10:20;abc:40")),
            "schedule entry 2 ('abc:40'): x_dewire 'abc' is not a finite number"
        );
        assert_eq!(
            err(scheduled("10-20")),
            "schedule entry 1 ('10-20'): expected 'x_dewire:x_rewire'"
        );
        assert_eq!(
            err(scheduled("10:inf")),
            "schedule entry 1 ('10:inf'): x_rewire 'inf' is not a finite number"
        );
        assert_eq!(
            err(scheduled("10:40;30:50")),
            "schedule entry 2 ('30:50'): x_dewire must be > the x_rewire of schedule entry 1 ('10:40') \
             (windows must increase along the line without overlapping)"
        );
        assert_eq!(
            err(ControllerParams { x_dewire: 50.0, x_rewire: 40.0, ..ControllerParams::default() }),
            "x_rewire = 40: must be > x_dewire = 50"
        );
        assert!(err(ControllerParams { x_dewire: 15.0, x_rewire: 25.0, ..scheduled("10:20") })
            .starts_with(
                "x_dewire/x_rewire (15:25): x_dewire must be > the x_rewire of schedule entry 1"
            ));
        assert_eq!(
            err(ControllerParams { tl_f: 0.0, ..ControllerParams::default() }),
            "Tl_f = 0: must be finite and > 0"
        );
        assert_eq!(
            err(ControllerParams { tau_meas: -0.1, ..ControllerParams::default() }),
            "tau_meas = -0.1: must be finite and >= 0"
        );
    }

    #[test]
    fn any_multiple_of_the_solver_step_is_bit_identical() {
        let mut a = Script::new(scheduled("1:3"));
        let mut b = a.c.clone();
        let mut u = a.u;
        u.f_contact = 90.0;
        a.u = u;
        for n in 0..50 {
            u.x = n as f64 * 0.14;
            a.c.step(&u, 1e-2, 1e-4).unwrap();
            for _ in 0..10 {
                b.step(&u, 1e-3, 1e-4).unwrap();
            }
        }
        assert_eq!(a.c, b);
    }

    #[test]
    fn tiny_lead_time_constants_stay_stable() {
        let g = Gains { k: 1.0, kr: 4.0, tl: 1e-5, ti: 0.0 };
        let mut c = open_loop(g);
        c.start(&force_input(110.0));
        let u = force_input(109.0);
        c.step(&u, 1e-3, 1e-4).unwrap();
        assert!((c.outputs(&u).f_act - analytic(&g, 1e-3)).abs() < 1e-9);
    }

    /// Force mode, open loop, no filter, a huge force error: the demand far beyond F_act_max.
    fn actuator_run(p: ControllerParams, v_act: f64, steps: usize) -> (Controller, Vec<f64>) {
        let mut c = Controller::new(ControllerParams { tau_meas: 0.0, ..p }).unwrap();
        let mut u = force_input(110.0);
        c.start(&u);
        u.f_contact = 0.0;
        u.v_act = v_act;
        let mut f = Vec::new();
        for _ in 0..steps {
            c.step(&u, 1e-3, 1e-4).unwrap();
            f.push(c.outputs(&u).f_act);
        }
        (c, f)
    }

    #[test]
    fn actuator_lag_is_first_order_towards_the_clipped_demand() {
        // e = 110 N: u1 ≥ K·e = 715 N > F_act_max = 400 N from t = 0, so the drive's target is
        // 400 N throughout and F_a = 400·(1 − e^(−t/τ)).
        let p = ControllerParams { f_act_max: 400.0, tau_act: 0.02, ..ControllerParams::default() };
        let (c, f) = actuator_run(p, 0.0, 100);
        let mut worst: f64 = 0.0;
        for (n, f) in f.iter().enumerate() {
            let t = (n + 1) as f64 * 1e-3;
            worst = worst.max((f - 400.0 * (1.0 - (-t / 0.02).exp())).abs());
        }
        assert!(worst < 1e-6, "worst error {worst} N against the closed form");
        assert!(c.outputs(&force_input(0.0)).saturated);
    }

    #[test]
    fn actuator_force_and_speed_clip() {
        // Force clip: no lag, the output is F_act_max.
        let p = ControllerParams { f_act_max: 400.0, tau_act: 0.0, ..ControllerParams::default() };
        let (_, f) = actuator_run(p.clone(), 0.0, 10);
        assert!(f.iter().all(|&f| f == 400.0), "{f:?}");
        // Stroke speed at v_max upwards: no force upwards at all, still −400 N downwards.
        let (_, f) = actuator_run(ControllerParams { v_act_max: 0.3, ..p.clone() }, 0.3, 10);
        assert!(f.iter().all(|&f| f == 0.0), "{f:?}");
        // At 95 % of v_max half the force is left.
        let (_, f) = actuator_run(ControllerParams { v_act_max: 0.3, ..p }, 0.285, 10);
        assert!(f.iter().all(|&f| (f - 200.0).abs() < 1e-9), "{f:?}");
    }

    #[test]
    fn actuator_stroke_is_integrated_and_its_end_pushes_back() {
        // 0.1 m/s up for 0.6 s: the stroke reaches 0.06 m, 0.01 m past the end of a 0.1 m
        // stroke; the end stop then pushes back with K_END·penetration + B_END·v on top of the
        // drive (which still pushes, at its force limit).
        let p = ControllerParams {
            f_act_max: 400.0,
            tau_act: 0.0,
            stroke: 0.1,
            ..ControllerParams::default()
        };
        let (c, f) = actuator_run(p, 0.1, 600);
        let u = ControllerInputs { v_act: 0.1, ..force_input(0.0) };
        assert!((c.outputs(&u).s_act - 0.06).abs() < 1e-12);
        let want = 400.0 - K_END * 0.01 - B_END * 0.1;
        assert!((f[599] - want).abs() < 1e-6, "{} vs {want}", f[599]);
        assert_eq!(f[489], 400.0, "0.049 m: inside the stroke");
    }

    #[test]
    fn f_hold_holds_the_default_pantograph_at_d_de_without_wire() {
        use crate::pantograph::{self, PantographInputs, PantographParams, PantographState};
        let p = PantographParams::default();
        let d = p.derived();
        let u = PantographInputs {
            h_wire: p.h_cw,
            k_wire: 0.0,
            f_applied: 0.0,
            ..PantographInputs::default()
        };
        // The head spring carries the preload F_uplift (no wire): z3 = z4 − F_uplift/k4. The
        // boom's acceleration is linear in F_act: solve for the F_act that zeroes it.
        let z4 = -ControllerParams::default().d_de;
        let s = PantographState { z3: z4 - p.f_uplift / p.k4, v3: 0.0, z4, v4: 0.0 };
        let a3 =
            |f_act: f64| pantograph::derivatives(&p, &d, &PantographInputs { f_act, ..u }, &s)[1];
        let hold = -a3(0.0) / (a3(1.0) - a3(0.0));
        assert!(pantograph::derivatives(&p, &d, &PantographInputs { f_act: hold, ..u }, &s)
            .iter()
            .all(|r| r.abs() < 1e-9));
        assert!((hold - F_HOLD).abs() < 0.5, "holding force {hold} N");
    }
}
