//! The single-boom trolleybus pantograph (docs/model.md §4, thesis 3.2.2–3.2.3).
//!
//! Two degrees of freedom in perturbation form about the static equilibrium under the preload:
//! the boom tip z3 (E3.2.13, with the base motion of E3.4.1 per E5 and the actuator of E5.2.1)
//! and the head z4 (E3.2.9 with E4). The lift angle θ that scales the boom equation is recomputed
//! from the absolute head height at every evaluation (§4.2); two stiff one-sided stops keep the
//! head between the roof rest H_lst and the end stop H_od (§4.2), and the same stop law on the
//! boom's tip keeps the boom there too (a trolley pole's stop limits the boom angle; the head
//! alone stopped, the heavy boom would compress the head spring and swing past vertical). A step
//! that would leave the boom's range of angles anyway is refused, never clamped.
//!
//! The preload is calibrated (§4.2, E12): the pantograph pushes up with `F_uplift` when the head
//! is at the supports' wire height H_cw, and with F_uplift − k_head·(h_head − H_cw) elsewhere,
//! k_head being the static stiffness the dynamics themselves give at the head (the boom spring
//! k3eq/3 referred to the tip in series with k4). One spring law thus gives the static uplift
//! and the dynamics.

use serde::{Deserialize, Serialize};

use crate::error::{require_finite, ModelError, Num};
use crate::integrator::integrate;
use crate::param_table::Param;
use crate::G;

crate::parameters! {
    /// Pantograph parameters (docs/model.md §4.1; Tables 3.2.2 and 5.2.1). Lengths in m, angles
    /// derived.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct PantographParams {
        /// Boom mass (kg).
        pub m3: f64 = Param::real("m3", 120.0).unit("kg").positive().describe("Boom mass"),
        /// Boom spring stiffness (N/m), acting at d_kp from the pivot.
        pub k3: f64 = Param::real("k3", 24000.0).unit("N/m").positive().describe("Boom spring stiffness"),
        /// Boom damper (N·s/m), acting at d_bp from the pivot. Default 432000: the rotary damper at
        /// the pivot (b3·d_bp² = 4320 N·m·s/rad, ζ ≈ 0.29 on the 0.67 Hz boom mode) that damps the
        /// boom where it is fitted; the thesis's 150 (Table 3.2.2) leaves the mode undamped
        /// (docs/model.md E24).
        pub b3: f64 = Param::real("b3", 432000.0).unit("N.s/m").non_negative().describe("Boom damper at d_bp from the pivot: 432000 = a 4320 N.m.s/rad rotary damper damping the boom mode (docs/model.md E24; thesis Table 3.2.2: 150)"),
        /// Head mass (kg).
        pub m4: f64 = Param::real("m4", 4.0).unit("kg").positive().describe("Head mass"),
        /// Head spring (N/m).
        pub k4: f64 = Param::real("k4", 7000.0).unit("N/m").positive().describe("Head spring stiffness"),
        /// Head damper (N·s/m).
        pub b4: f64 = Param::real("b4", 30.0).unit("N.s/m").non_negative().describe("Head damper"),
        /// L_pb, boom length (m).
        pub l_pb: f64 = Param::real("L_pb", 6.0).unit("m").positive().describe("Boom length"),
        /// Spring fitting point to pivot (m).
        pub d_kp: f64 = Param::real("d_kp", 0.1).unit("m").positive().describe("Spring fitting point to pivot"),
        /// Damper fitting point to pivot (m).
        pub d_bp: f64 = Param::real("d_bp", 0.1).unit("m").positive().describe("Damper fitting point to pivot"),
        /// Actuator fitting point to pivot (m, Table 5.2.1).
        pub d_ap: f64 = Param::real("d_ap", 0.5).unit("m").positive().describe("Actuator fitting point to pivot (Table 5.2.1)"),
        /// H_pt, pivot height above ground (m).
        pub h_pt: f64 = Param::real("H_pt", 3.5).unit("m").positive().describe("Pivot height above the road"),
        /// L_prl, horizontal size of the physical restriction (m, E3.2.3).
        pub l_prl: f64 = Param::real("L_prl", 0.125).unit("m").positive().describe("Horizontal size of the physical restriction (E3.2.3)"),
        /// L_prv, vertical size of the physical restriction (m, E3.2.3).
        pub l_prv: f64 = Param::real("L_prv", 0.40).unit("m").positive().describe("Vertical size of the physical restriction (E3.2.3)"),
        /// H_cw, wire height at the supports (m); only checked against H_lst and H_od here.
        pub h_cw: f64 = Param::real("H_cw", 5.5).unit("m").positive().describe("Wire height at the supports"),
        /// H_lst, lowest preferred head height (m).
        pub h_lst: f64 = Param::real("H_lst", 4.7).unit("m").positive().describe("Roof rest: the lower stop of the head (a warning on it)"),
        /// Stop stiffness (N/m), the end stop at H_od and the roof rest at H_lst alike, on the
        /// head and on the boom's tip.
        pub k_stop: f64 = Param::real("k_stop", 1e5).unit("N/m").positive().describe("Stop stiffness: end stop at H_od, roof rest at H_lst"),
        /// Stop damping (N·s/m).
        pub b_stop: f64 = Param::real("b_stop", 1e3).unit("N.s/m").non_negative().describe("Stop damping (end stop and roof rest)"),
        /// F_uplift, the static uplift with the head at the supports' wire height H_cw (N): the
        /// thesis's own results show 89 N (Table 3.2.3 at 1 m/s), E3.2.18 gives 74 N (E12).
        pub f_uplift: f64 = Param::real("F_uplift", 89.0).unit("N").positive().describe("Static uplift with the head at H_cw (docs/model.md E12; thesis results: 89 N)"),
        /// How the roof moves the boom (docs/model.md §4.3, E19): 0 the thesis's E3.4.1, the
        /// roof's heave at the base moves only the boom spring's anchor; 1 the pivot rides the
        /// roof (heave and pitch at its position on the body) and the boom equation is written
        /// in the pivot's moving frame, its acceleration included.
        pub base_model: i32 = Param::integer("base_model", 1).min(0.0).max(1.0).describe("Pivot (docs/model.md 4.3, E19): 0 thesis E3.4.1, the roof's heave moves only the boom spring's anchor; 1 the pivot moves with the roof's heave and pitch, the boom in the pivot's moving frame with its acceleration"),
    }
}

/// Quantities derived once from [`PantographParams`] (§4.2). Angles in radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Derived {
    /// Boom spring referred to the tip, 3·k3·d_kp²/L_pb² (E3.2.14).
    pub k3eq: f64,
    /// Boom damper referred to the tip, 3·b3·d_bp²/L_pb² (E3.2.14).
    pub b3eq: f64,
    /// k3eq in series with k4 (E3.2.15), the preload stiffness of E3.2.18 as printed; only for
    /// the comparison with the thesis ([`thesis_static_uplift`]).
    pub keq: f64,
    /// The static stiffness at the head that the dynamics of §4.3 give: k3eq/3 (E3.2.13 with
    /// I_end = m3·L_pb²/3 refers the boom spring to the tip as k3eq/3) in series with k4 (N/m).
    pub k_head: f64,
    /// F_uplift, the preload at h_head = H_cw (N).
    pub f_uplift: f64,
    /// Initial lift angle of E3.2.7.
    pub theta_i: f64,
    /// Highest lift angle 90° − atan(L_prl/L_prv) (E3.2.3, computed per E2).
    pub theta_max: f64,
    /// min(θi, θmax), the angle of the unloaded pantograph at its stop.
    pub theta0: f64,
    /// asin((H_lst − H_pt)/L_pb), the lowest preferred angle (thesis 3.2.2).
    pub theta_min: f64,
    /// H_od = H_pt + L_pb·sin θ0, the unloaded head height (m).
    pub h_od: f64,
}

impl PantographParams {
    /// Every value finite; masses, stiffnesses and lengths > 0; dampings ≥ 0; the fitting points
    /// on the boom (d_kp, d_bp, d_ap ≤ L_pb); and the heights in order
    /// H_pt < H_lst < H_cw < H_od (a wire above H_od would get no preload, E3.2.18).
    pub fn validate(&self) -> Result<(), ModelError> {
        self.check_bounds()?;
        for (name, value) in [("d_kp", self.d_kp), ("d_bp", self.d_bp), ("d_ap", self.d_ap)] {
            if value > self.l_pb {
                return Err(ModelError::new(format!(
                    "{name} = {}: must be <= L_pb = {} (a fitting point on the boom)",
                    Num(value),
                    Num(self.l_pb)
                )));
            }
        }
        if self.h_lst <= self.h_pt {
            return Err(ModelError::new(format!(
                "H_lst = {}: must be > H_pt = {} (the lowest head position is above the pivot)",
                Num(self.h_lst),
                Num(self.h_pt)
            )));
        }
        if self.h_cw <= self.h_lst {
            return Err(ModelError::new(format!(
                "H_cw = {}: must be > H_lst = {} (the wire above the lowest head position)",
                Num(self.h_cw),
                Num(self.h_lst)
            )));
        }
        let h_od = self.derived().h_od;
        if self.h_cw >= h_od {
            return Err(ModelError::new(format!(
                "H_cw = {}: must be < H_od = {} (H_pt + L_pb·sin θ0), else there is no preload",
                Num(self.h_cw),
                Num(h_od)
            )));
        }
        Ok(())
    }

    /// The derived quantities of §4.2 (meaningful once [`PantographParams::validate`] passed).
    pub fn derived(&self) -> Derived {
        let lever = |d: f64| 3.0 * d * d / (self.l_pb * self.l_pb);
        let k3eq = self.k3 * lever(self.d_kp);
        let b3eq = self.b3 * lever(self.d_bp);
        let keq = k3eq * self.k4 / (k3eq + self.k4);
        let k3_tip = k3eq / 3.0;
        let k_head = k3_tip * self.k4 / (k3_tip + self.k4);
        // E3.2.7 as printed (see the report: it is not the root of E3.2.5–E3.2.6, which would
        // weight the masses m4 + m3/2; with the defaults θ0 = θmax either way).
        let b = 3.0 * self.k3 * self.d_kp * self.d_kp;
        let w = (self.m4 + self.m3) * G * self.l_pb;
        let sin_theta_i = (-b + (b * b + 16.0 * w * w).sqrt()) / (4.0 * w);
        let theta_i = sin_theta_i.clamp(-1.0, 1.0).asin();
        // E3.2.3: the restriction's diagonal sets the highest angle (E2: computed, 72.6°).
        let theta_max = std::f64::consts::FRAC_PI_2 - (self.l_prl / self.l_prv).atan();
        let theta0 = theta_i.min(theta_max);
        let theta_min = ((self.h_lst - self.h_pt) / self.l_pb).clamp(-1.0, 1.0).asin();
        Derived {
            k3eq,
            b3eq,
            keq,
            k_head,
            f_uplift: self.f_uplift,
            theta_i,
            theta_max,
            theta0,
            theta_min,
            h_od: self.h_pt + self.l_pb * theta0.sin(),
        }
    }
}

/// The preload F_static of §4.2 (E12) at a wire point of stiffness `k_wire`: the head pushes
/// with F_uplift − k_head·(h_head − H_cw); on the wire it rests lifted by Zsg = F_static/K_wire
/// above the support level, so F_static = F_uplift/(1 + k_head/K_wire). The sag needs no term
/// here: the §4.3 springs, at rest at z = 0, already add k_head·(−Zc) where z4 ≈ Zc. With no
/// wire (K_wire ≤ 0) Zsg = 0 and F_static = F_uplift.
#[inline]
pub fn f_static(d: &Derived, k_wire: f64) -> f64 {
    if k_wire > 0.0 {
        d.f_uplift / (1.0 + d.k_head / k_wire)
    } else {
        d.f_uplift
    }
}

/// E3.2.18 as the thesis prints it (sign of E3): keq·(H_od − h_wire)/(1 + keq/K_wire), 73.8 N at
/// a support with the defaults. Not used by the dynamics (E12); kept to show the difference.
pub fn thesis_static_uplift(d: &Derived, h_wire: f64, k_wire: f64) -> f64 {
    let preload = d.keq * (d.h_od - h_wire);
    if k_wire > 0.0 {
        preload / (1.0 + d.keq / k_wire)
    } else {
        preload
    }
}

/// The pantograph's upward force on a head held at absolute height `h_head` with the boom at
/// rest (no wire, no actuator): F_uplift − k_head·(h_head − H_cw) (N). Zero at
/// H_cw + F_uplift/k_head, far above H_od: a free head flies to its end stop and rests there
/// with this force at H_od.
pub fn free_uplift(p: &PantographParams, d: &Derived, h_head: f64) -> f64 {
    d.f_uplift - d.k_head * (h_head - p.h_cw)
}

/// Inputs of the pantograph FMU (§4.1), held over a step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PantographInputs {
    /// Roof displacement and velocity at the base (m, m/s).
    pub z_base: f64,
    pub v_base: f64,
    /// Roof acceleration at the base (m/s²), the body's pitch (rad, front up) and pitch rate
    /// (rad/s): what the moving pivot of `base_model` = 1 needs (§4.3); unused with 0.
    pub a_base: f64,
    pub beta_base: f64,
    pub w_base: f64,
    /// Force of the wire on the head (N, §3.3).
    pub f_applied: f64,
    /// Free wire height H_cw + Zc (m).
    pub h_wire: f64,
    /// Zc (m).
    pub z_wire: f64,
    /// Kc (N/m; 0 where there is no wire).
    pub k_wire: f64,
    /// v·Zc' (m/s).
    pub v_wire: f64,
    /// Actuator force (N).
    pub f_act: f64,
}

impl Default for PantographInputs {
    /// §4.1: all 0 except h_wire = H_cw = 5.5 m.
    fn default() -> Self {
        PantographInputs {
            z_base: 0.0,
            v_base: 0.0,
            a_base: 0.0,
            beta_base: 0.0,
            w_base: 0.0,
            f_applied: 0.0,
            h_wire: 5.5,
            z_wire: 0.0,
            k_wire: 0.0,
            v_wire: 0.0,
            f_act: 0.0,
        }
    }
}

/// The four states of §4.3.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PantographState {
    /// Boom tip displacement and velocity (m, m/s).
    pub z3: f64,
    pub v3: f64,
    /// Head displacement and velocity (m, m/s).
    pub z4: f64,
    pub v4: f64,
}

impl PantographState {
    fn to_array(self) -> [f64; 4] {
        [self.z3, self.v3, self.z4, self.v4]
    }

    fn from_array(y: &[f64; 4]) -> Self {
        PantographState { z3: y[0], v3: y[1], z4: y[2], v4: y[3] }
    }
}

crate::parameters! {
    /// How the pantograph starts (§4.4): in static equilibrium under the wire, or from given
    /// states (§4.1: init_static true, all start states 0).
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct PantographStart {
        /// `init_static`: the §4.4 equilibrium for the inputs at the end of initialization.
        pub init_static: bool = Param::boolean("init_static", true).describe("Start in static equilibrium under the wire (docs/model.md 4.4)"),
        /// The start when `init_static` is false ([`PantographStart::given`]): z3 (m).
        pub z3: f64 = Param::real("z3_0", 0.0).unit("m").describe("Initial boom displacement (init_static = false)"),
        /// v3 (m/s).
        pub v3: f64 = Param::real("v3_0", 0.0).unit("m/s").describe("Initial boom velocity (init_static = false)"),
        /// z4 (m).
        pub z4: f64 = Param::real("z4_0", 0.0).unit("m").describe("Initial head displacement (init_static = false)"),
        /// v4 (m/s).
        pub v4: f64 = Param::real("v4_0", 0.0).unit("m/s").describe("Initial head velocity (init_static = false)"),
    }
}

impl PantographStart {
    /// The start states `z3_0`, `v3_0`, `z4_0`, `v4_0` (used when `init_static` is false).
    pub fn given(&self) -> PantographState {
        PantographState { z3: self.z3, v3: self.v3, z4: self.z4, v4: self.v4 }
    }

    /// The initial state for the inputs `u`: [`static_equilibrium`] or the given states.
    pub fn state(
        &self,
        p: &PantographParams,
        d: &Derived,
        u: &PantographInputs,
    ) -> Result<PantographState, ModelError> {
        if self.init_static {
            static_equilibrium(p, d, u)
        } else {
            Ok(self.given())
        }
    }
}

/// The algebraic quantities of §4.2 at one state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Kinematics {
    /// E3.2.18 at the current wire point (N).
    pub f_static: f64,
    /// Zsg = F_static/K_wire, the static uplift of the wire (m; 0 without wire).
    pub zsg: f64,
    /// Absolute head height h_wire − Z_wire + z_head + Zsg (m).
    pub h_head: f64,
    /// (h_head − H_pt)/L_pb, not clamped (so it shows the stop penetration).
    pub sin_theta: f64,
    /// asin of sin θ clamped to [−1, 1] (rad).
    pub theta: f64,
    /// cos θ ≥ 0 from the clamped sin θ.
    pub cos_theta: f64,
    /// Force of the two stops on the head (N): ≤ 0 at the end stop, ≥ 0 at the roof rest.
    pub f_stop: f64,
    /// Absolute height of the boom's tip h_head + (z3 − z4) (m).
    pub h_tip: f64,
    /// Force of the same two stops on the boom's tip, on z3 (N).
    pub f_stop_boom: f64,
}

/// Everything of [`Kinematics`] but θ itself, which the right-hand side does not need.
#[derive(Clone, Copy)]
struct Geometry {
    f_static: f64,
    zsg: f64,
    h_head: f64,
    sin_theta: f64,
    cos_theta: f64,
    f_stop: f64,
    h_tip: f64,
    f_stop_boom: f64,
}

/// The terms of the right-hand side that depend on the parameters and the inputs only, which
/// a communication step holds: [`step`] computes them once per step instead of at every RK4
/// stage (four of the stage's seven divisions). Each is the same operation on the same operands
/// as where it is used, at the head of its expression's left-to-right evaluation, so every
/// result is the same to the bit.
#[derive(Clone, Copy)]
struct Held {
    f_static: f64,
    zsg: f64,
    /// h_wire − Z_wire = H_cw, the first term of h_head.
    wire_offset: f64,
    /// 3·F_act·(d_ap/L_pb), the actuator's term of m3·z̈3 before its factor cos θ.
    actuator: f64,
    /// F_applied − F_static, what the head's preload leaves of the contact force.
    applied_excess: f64,
}

impl Held {
    #[inline]
    fn new(p: &PantographParams, d: &Derived, u: &PantographInputs) -> Held {
        let f_static = f_static(d, u.k_wire);
        Held {
            f_static,
            zsg: if u.k_wire > 0.0 { f_static / u.k_wire } else { 0.0 },
            wire_offset: u.h_wire - u.z_wire,
            actuator: 3.0 * u.f_act * (p.d_ap / p.l_pb),
            applied_excess: u.f_applied - f_static,
        }
    }
}

#[inline]
fn geometry(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &PantographState,
) -> Geometry {
    geometry_held(p, d, &Held::new(p, d, u), s)
}

/// [`geometry`] with the held terms computed.
#[inline]
fn geometry_held(p: &PantographParams, d: &Derived, held: &Held, s: &PantographState) -> Geometry {
    let Held { f_static, zsg, .. } = *held;
    // §4.2: z4 = Zc is the static contact point, where the head sits on the wire lifted by Zsg;
    // h_wire − Z_wire = H_cw, so h_head = H_cw + Zsg + z4.
    let h_head = held.wire_offset + s.z4 + zsg;
    // E3.2.21 in absolute form. The stops keep |sin θ| < 1 ([`step`] refuses a state outside
    // the boom's range); the clamp only keeps an RK4 stage of such a step finite.
    let sin_theta = (h_head - p.h_pt) / p.l_pb;
    let sc = sin_theta.clamp(-1.0, 1.0);
    let cos_theta = (1.0 - sc * sc).sqrt();
    // The boom's tip sits z3 − z4 from the head (the head spring's stretch).
    let h_tip = h_head + s.z3 - s.z4;
    Geometry {
        f_static,
        zsg,
        h_head,
        sin_theta,
        cos_theta,
        f_stop: stop_force(p, d, h_head, s.v4),
        h_tip,
        f_stop_boom: stop_force(p, d, h_tip, s.v3),
    }
}

/// The §4.2 stops, one-sided like the contact of §3.3: the end stop at H_od pushes down while
/// it is penetrated, the roof rest at H_lst pushes up; neither pulls (the damper part is clipped
/// so that the stop never holds back what leaves it). The same law acts on the head (height
/// h_head, speed ż4) and on the boom's tip (h_tip, ż3).
#[inline]
fn stop_force(p: &PantographParams, d: &Derived, height: f64, speed: f64) -> f64 {
    let above = height - d.h_od;
    let below = p.h_lst - height;
    if above > 0.0 {
        (-p.k_stop * above - p.b_stop * speed).min(0.0)
    } else if below > 0.0 {
        (p.k_stop * below - p.b_stop * speed).max(0.0)
    } else {
        0.0
    }
}

/// The event indicators of the stops (Model Exchange, docs/model.md §4.5): each changes sign
/// where [`stop_force`] switches law, so that an importer's solver stops there instead of
/// stepping over the kink: [H_od − h_head, h_head − H_lst, H_od − h_tip, h_tip − H_lst], all
/// positive while head and tip are between the stops. The clip of the damper inside a stop
/// (the `min`/`max` of [`stop_force`]) is continuous in the state and has no indicator.
pub fn stop_indicators(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &PantographState,
) -> [f64; 4] {
    let g = geometry(p, d, u, s);
    [d.h_od - g.h_head, g.h_head - p.h_lst, d.h_od - g.h_tip, g.h_tip - p.h_lst]
}

/// How the roof drives the boom (§4.3): the boom tip relative to where the body holds the
/// spring's anchor, its rate, and the pivot's inertial force on the boom (in the tip units of
/// m3·z̈3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoomBase {
    /// The boom spring's stretch referred to the tip (m): z3 − z_base with `base_model` 0
    /// (E3.4.1); z3 − (z_base − L_pb·cos θ·β) with 1, the tip's height over where a boom fixed
    /// to the pitched body would hold it (the boom trails the pivot: a front-up pitch β lowers
    /// its tip by L_pb·cos θ·β).
    pub stretch: f64,
    /// Its rate (m/s): ż3 − v_base, or ż3 − (v_base − L_pb·cos θ·β̇).
    pub rate: f64,
    /// The pivot's acceleration a_base seen by the boom in the pivot's frame (N): 0 with
    /// `base_model` 0; m3·a_base·(1 − 1.5·cos²θ) with 1 (a uniform rod about a pivot moving
    /// with a_base: I·θ̈ = τ − m3·(L_pb/2)·cos θ·a_base, z̈3 = a_base + L_pb·cos θ·θ̈,
    /// I = m3·L_pb²/3).
    pub inertial: f64,
}

/// The [`BoomBase`] at state `s` under inputs `u` with cos θ = `cos_theta`.
#[inline]
pub fn boom_base(
    p: &PantographParams,
    u: &PantographInputs,
    s: &PantographState,
    cos_theta: f64,
) -> BoomBase {
    if p.base_model == 0 {
        return BoomBase { stretch: s.z3 - u.z_base, rate: s.v3 - u.v_base, inertial: 0.0 };
    }
    // Written against the anchor (z_base − arm·β) so that with the body level the numbers are
    // model 0's bit for bit (signed zeros included).
    let arm = p.l_pb * cos_theta;
    BoomBase {
        stretch: s.z3 - (u.z_base - arm * u.beta_base),
        rate: s.v3 - (u.v_base - arm * u.w_base),
        inertial: p.m3 * u.a_base * (1.0 - 1.5 * cos_theta * cos_theta),
    }
}

/// The actuator's stroke speed v_act at state `s` under inputs `u` with cos θ = `cos_theta`
/// (§4.3): F_act·v_act is the power of the actuator term 3·F_act·(d_ap/L_pb)·c in m3·z̈3
/// divided by 3 (the tip-mass reduction), i.e. the actuator's own power. The actuator sits
/// between roof and boom, so it strokes with the boom's motion relative to the roof
/// ([`BoomBase::rate`]: ż3 alone with `base_model` 0, as the thesis).
#[inline]
pub fn actuator_speed(
    p: &PantographParams,
    u: &PantographInputs,
    s: &PantographState,
    cos_theta: f64,
) -> f64 {
    let rate = if p.base_model == 0 { s.v3 } else { boom_base(p, u, s, cos_theta).rate };
    rate * (p.d_ap / p.l_pb) * cos_theta
}

/// The §4.2 quantities at state `s` under inputs `u`.
pub fn kinematics(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &PantographState,
) -> Kinematics {
    let g = geometry(p, d, u, s);
    Kinematics {
        f_static: g.f_static,
        zsg: g.zsg,
        h_head: g.h_head,
        sin_theta: g.sin_theta,
        theta: g.sin_theta.clamp(-1.0, 1.0).asin(),
        cos_theta: g.cos_theta,
        f_stop: g.f_stop,
        h_tip: g.h_tip,
        f_stop_boom: g.f_stop_boom,
    }
}

/// (z̈3, z̈4) of §4.3.
#[inline]
fn accelerations(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    held: &Held,
    s: &PantographState,
    g: &Geometry,
) -> (f64, f64) {
    let c = g.cos_theta;
    let head_spring = p.b4 * (s.v4 - s.v3) + p.k4 * (s.z4 - s.z3);
    // E3.2.13 (from E3.2.8A with I_end = m3·L_pb²/3: the factor 3 on the head terms), the base
    // motion as relative motion (E3.4.1, E5), the actuator torque F_act·d_ap (E5.2.1); the
    // boom's stop on z3 as the head's on z4 (§4.2; 0 unless the tip is past a stop).
    // With `base_model` 1 the spring's anchor is where the pitched body holds it and the
    // pivot's acceleration acts on the boom's inertia ([`boom_base`]); model 0 adds nothing, so
    // its numbers are the thesis form's bit for bit.
    let base = boom_base(p, u, s, c);
    let boom = -d.b3eq * base.rate - d.k3eq * base.stretch + 3.0 * head_spring;
    let tip = if p.base_model == 0 { c * c * boom } else { c * c * boom + base.inertial };
    let a3 = (tip + held.actuator * c + g.f_stop_boom) / p.m3;
    // E3.2.9 with E4: the preload carries F_static, the head sees F_applied − F_static.
    let a4 = (-head_spring - held.applied_excess + g.f_stop) / p.m4;
    (a3, a4)
}

/// [ż3, z̈3, ż4, z̈4] of §4.3 (cos θ from the state via h_head, end stop, actuator).
#[inline]
pub fn derivatives(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &PantographState,
) -> [f64; 4] {
    derivatives_held(p, d, u, &Held::new(p, d, u), s)
}

/// [`derivatives`] with the held terms computed.
#[inline]
fn derivatives_held(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    held: &Held,
    s: &PantographState,
) -> [f64; 4] {
    let g = geometry_held(p, d, held, s);
    let (a3, a4) = accelerations(p, d, u, held, s, &g);
    [s.v3, a3, s.v4, a4]
}

/// Advances `s` over a communication step `h` with the inputs held, by RK4 in solver steps of
/// `solver_step` ([`crate::integrator::integrate`]). h ≤ 0 or not finite leaves `s` unchanged
/// (an FMI event step); an unusable `solver_step` (≤ 0 or not finite) takes `h` in one step.
/// A step beyond [`crate::integrator::MAX_SUBSTEPS`] is refused with `s` unchanged.
pub fn step(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &mut PantographState,
    h: f64,
    solver_step: f64,
) -> Result<(), ModelError> {
    if !(h > 0.0 && h.is_finite()) {
        return Ok(());
    }
    let solver_step = if solver_step > 0.0 && solver_step.is_finite() { solver_step } else { h };
    let mut y = s.to_array();
    let held = Held::new(p, d, u);
    integrate(&mut y, h, solver_step, |y| {
        derivatives_held(p, d, u, &held, &PantographState::from_array(y))
    })?;
    let next = PantographState::from_array(&y);
    check_range(p, d, u, &next)?;
    *s = next;
    Ok(())
}

/// The boom's physical range: the lift angle between 0 and 90° (h_head strictly between H_pt and
/// H_pt + L_pb). The stops keep a sane run far inside it (reaching the pivot through the roof
/// rest takes ≈ 120 kN); a state outside it is an error, not a clamp. A state that is not
/// finite passes here: the FMU layer refuses it naming the output it reaches.
pub fn check_range(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &PantographState,
) -> Result<(), ModelError> {
    let g = geometry(p, d, u, s);
    let finite = [s.z3, s.v3, s.z4, s.v4].iter().all(|v| v.is_finite());
    let in_range = |h: f64| h > p.h_pt && h < p.h_pt + p.l_pb;
    if !finite || (in_range(g.h_head) && in_range(g.h_tip)) {
        return Ok(());
    }
    Err(ModelError::new(format!(
        "the boom left its range of angles (0 to 90 deg): h_head = {} m, boom tip at {} m with H_pt = {} m, L_pb = {} m (z3 = {}, z4 = {}, F_applied = {}, F_act = {})",
        Num(g.h_head),
        Num(g.h_tip),
        Num(p.h_pt),
        Num(p.l_pb),
        Num(s.z3),
        Num(s.z4),
        Num(u.f_applied),
        Num(u.f_act)
    )))
}

/// The §4.4 equilibrium for the inputs `u` (F_act, z_base, Z_wire, K_wire, h_wire), taking
/// F_applied as the spring law F_static + K_wire·(z4 − Z_wire) where there is wire and 0 where
/// there is none:
///
/// * boom: −k3eq·(z3 − z_base) + 3·k4·(z4 − z3) = −3·F_act·(d_ap/L_pb)/cos θ (E3.2.13 at rest,
///   divided by cos²θ),
/// * head: −k4·(z4 − z3) − (F_applied − F_static) + F_stop = 0 (E3.2.9 with E4),
///
/// linear in (z3, z4) for a given θ and stop; θ depends on z4 (through h_head), so the pair is
/// iterated to a fixed point (|Δz| ≤ 1e-12 m, at most 100 rounds; it contracts by far more than
/// 10 per round with any sane parameters). ż3 = ż4 = v_wire. With v_wire = 0 (and v_base =
/// w_base = a_base = 0) every derivative vanishes. The equilibrium does not read a_base: it is a
/// rest state, and with `base_model` 1 the roof's a_base answers F_base, which this state sets
/// (an initialization loop otherwise, docs/model.md E19). With no wire (K_wire ≤ 0) the free head comes to rest on its end
/// stop, pushed by F_uplift − k_head·(H_od − H_cw) (the caller warns: [`rests_on_end_stop`]).
pub fn static_equilibrium(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
) -> Result<PantographState, ModelError> {
    for (name, value) in [
        ("z_base", u.z_base),
        ("h_wire", u.h_wire),
        ("Z_wire", u.z_wire),
        ("K_wire", u.k_wire),
        ("v_wire", u.v_wire),
        ("F_act", u.f_act),
    ] {
        require_finite(name, value)?;
    }
    let has_wire = u.k_wire > 0.0;
    let k = if has_wire { u.k_wire } else { 0.0 };
    let fs = f_static(d, k);
    // h_head = base + z4 (see `geometry`).
    let base = u.h_wire - u.z_wire + if has_wire { fs / k } else { 0.0 };
    // Without wire nothing balances the preload: F_applied − F_static = −F_static.
    let (k_wire_term, r_wire) = if has_wire { (k, -k * u.z_wire) } else { (0.0, -fs) };
    let lever = 3.0 * u.f_act * p.d_ap / p.l_pb;
    // The stop engaged at a height (H_od or H_lst), None for none, as (stiffness, right-hand
    // side) of its row; `scale` is 1 on the head and 1/cos²θ on the boom (its stop acts
    // outside the c² of E3.2.13, which the boom row is divided by).
    let stop_terms = |stop: Option<f64>, scale: f64| {
        stop.map_or((0.0, 0.0), |h| (p.k_stop * scale, p.k_stop * scale * (base - h)))
    };
    // `head`, `boom`: the stops engaged on the head (h_head = base + z4) and on the boom's tip
    // (h_tip = base + z3).
    let solve = |cos_theta: f64, head: Option<f64>, boom: Option<f64>| -> (f64, f64) {
        let (k_head_stop, r_head_stop) = stop_terms(head, 1.0);
        let (k_boom_stop, r_boom_stop) = stop_terms(boom, 1.0 / (cos_theta * cos_theta));
        let (a11, a12) = (-(d.k3eq + 3.0 * p.k4 + k_boom_stop), 3.0 * p.k4);
        let (a21, a22) = (p.k4, -(p.k4 + k_wire_term + k_head_stop));
        // The spring's anchor at this θ on the (pitched) body: [`boom_base`] with z3 = v3 = 0.
        // Its inertial force is left out: a rest state has no pivot acceleration, and the
        // roof's a_base is the vehicle's response to F_base, which this state sets, so taking
        // it here would close an algebraic loop in initialization that importers converge
        // differently (docs/model.md E19; `actccs monolithic` starts the same way).
        let anchor = -boom_base(p, u, &PantographState::default(), cos_theta).stretch;
        let r1 = -d.k3eq * anchor - lever / cos_theta + r_boom_stop;
        let r2 = r_wire + r_head_stop;
        // (k3eq + 3k4 + k_b)(k4 + K + k_h) − 3k4² > 0
        let det = a11 * a22 - a12 * a21;
        ((r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det)
    };
    let stop_at = |h: f64| {
        if h > d.h_od {
            Some(d.h_od)
        } else if h < p.h_lst {
            Some(p.h_lst)
        } else {
            None
        }
    };
    let cos_at = |z4: f64| {
        let s = ((base + z4 - p.h_pt) / p.l_pb).clamp(-1.0, 1.0);
        (1.0 - s * s).sqrt()
    };
    let (mut z3, mut z4) = (u.z_base, if has_wire { u.z_wire } else { d.h_od - base });
    for _ in 0..100 {
        let c = cos_at(z4);
        if u.f_act != 0.0 && c < 1e-9 {
            return Err(ModelError::new(format!(
                "init_static: the boom is vertical (h_head = {}), the actuator cannot hold it",
                Num(base + z4)
            )));
        }
        let (mut n3, mut n4) = solve(c, None, None);
        // A stop acts only while penetrated (then its force pushes the right way): engage the
        // stops the solution penetrates, release those it does not, re-solve until the set
        // holds (the head's stop pulls the boom back through k4, so the boom's may release).
        // Starting from none, the head alone engaged settles in one re-solve as before.
        let (mut head, mut boom) = (None, None);
        for _ in 0..4 {
            let (h, b) = (stop_at(base + n4), stop_at(base + n3));
            if (h, b) == (head, boom) {
                break;
            }
            (head, boom) = (h, b);
            (n3, n4) = solve(c, head, boom);
        }
        let converged = (n3 - z3).abs() <= 1e-12 && (n4 - z4).abs() <= 1e-12;
        (z3, z4) = (n3, n4);
        if converged {
            let s = PantographState { z3, v3: u.v_wire, z4, v4: u.v_wire };
            check_range(p, d, u, &s)?;
            return Ok(s);
        }
    }
    Err(ModelError::new(format!(
        "init_static: the equilibrium iteration on θ did not converge (F_act = {}, z3 = {}, z4 = {})",
        Num(u.f_act),
        Num(z3),
        Num(z4)
    )))
}

/// Whether [`static_equilibrium`] has no wire to rest on (K_wire ≤ 0, or NaN): the head then
/// starts on its end stop, which the FMU reports as a warning (a standalone pantograph, or a
/// run starting in a wire-free stretch).
pub fn rests_on_end_stop(u: &PantographInputs) -> bool {
    u.k_wire.is_nan() || u.k_wire <= 0.0
}

/// Outputs of the pantograph FMU (§4.3).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PantographOutputs {
    pub z_head: f64,
    pub v_head: f64,
    pub a_head: f64,
    pub z_boom: f64,
    pub v_boom: f64,
    /// Boom tip acceleration z̈3 (m/s²): the derivative of v_boom (Model Exchange).
    pub a_boom: f64,
    /// Absolute head height (m).
    pub h_head: f64,
    /// Lift angle (rad).
    pub theta: f64,
    pub f_static: f64,
    /// Boom spring and damper force on the roof (N, up positive).
    pub f_base: f64,
    /// Actuator stroke speed (m/s).
    pub v_act: f64,
    /// h_head < H_lst.
    pub below_lowest: bool,
}

/// F_base of §4.3 (E3.4.1): the boom spring and damper at the base,
/// (1/3)·[k3eq·stretch + b3eq·rate] ([`boom_base`]: relative to the pitched body with
/// `base_model` 1); the actuator's reaction and the pivot's inertia are neglected as in the
/// thesis (E19).
#[inline]
pub fn base_force(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &PantographState,
) -> f64 {
    let base = boom_base(p, u, s, geometry(p, d, u, s).cos_theta);
    (d.k3eq * base.stretch + d.b3eq * base.rate) / 3.0
}

/// The §4.3 outputs at state `s` under inputs `u`.
pub fn outputs(
    p: &PantographParams,
    d: &Derived,
    u: &PantographInputs,
    s: &PantographState,
) -> PantographOutputs {
    let held = Held::new(p, d, u);
    let g = geometry_held(p, d, &held, s);
    let (a3, a4) = accelerations(p, d, u, &held, s, &g);
    PantographOutputs {
        z_head: s.z4,
        v_head: s.v4,
        a_head: a4,
        z_boom: s.z3,
        v_boom: s.v3,
        a_boom: a3,
        h_head: g.h_head,
        theta: g.sin_theta.clamp(-1.0, 1.0).asin(),
        f_static: g.f_static,
        f_base: base_force(p, d, u, s),
        v_act: actuator_speed(p, u, s, g.cos_theta),
        below_lowest: g.h_head < p.h_lst,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    fn defaults() -> (PantographParams, Derived) {
        let p = PantographParams::default();
        p.validate().unwrap();
        (p, p.derived())
    }

    /// The wire of the default catenary (docs/model.md §3.5) at mid-span and at a support.
    const SAG_MID: f64 = -0.1047375;
    fn wire_inputs(at_support: bool, f_act: f64) -> PantographInputs {
        let (zc, kc) = if at_support { (0.0, 3000.0) } else { (SAG_MID, 1000.0) };
        PantographInputs {
            h_wire: 5.5 + zc,
            z_wire: zc,
            k_wire: kc,
            f_act,
            ..PantographInputs::default()
        }
    }

    #[test]
    fn derived_geometry_matches_the_thesis() {
        let (p, d) = defaults();
        // b3eq = 3·b3·d_bp²/L_pb²: 360 with E24's b3 = 432000 (Table 3.2.2's 150 gives 0.125).
        assert!(close(d.k3eq, 20.0, 1e-12) && close(d.b3eq, 360.0, 1e-9));
        assert!(close(PantographParams { b3: 150.0, ..p }.derived().b3eq, 0.125, 1e-12));
        assert!(close(d.keq, 20.0 * 7000.0 / 7020.0, 1e-12));
        assert!(close(d.theta_i.to_degrees(), 77.3, 0.05), "θi = {}", d.theta_i.to_degrees());
        // 90° − atan(0.125/0.4) = 72.646°; the thesis prints 72.6 (text) and 72.3 (table), E2.
        assert!(close(d.theta_max.to_degrees(), 72.646, 0.001), "{}", d.theta_max.to_degrees());
        assert_eq!(d.theta0, d.theta_max);
        assert!(close(d.h_od, 9.23, 0.01), "H_od = {}", d.h_od);
        // sin θmax = cos γ = 1/√(1 + 0.3125²): H_od = 3.5 + 6/√1.09765625 = 9.226882 m.
        assert!(close(d.h_od, 3.5 + 6.0 / 1.09765625_f64.sqrt(), 1e-12));
        assert!(close(d.theta_min.to_degrees(), 11.537, 0.001), "{}", d.theta_min.to_degrees());
        assert!(p.h_lst > p.h_pt + p.l_pb * d.theta_min.sin() - 1e-12);
    }

    #[test]
    fn static_uplift_is_calibrated_and_consistent_with_the_dynamics() {
        let (p, d) = defaults();
        // k_head = (k3eq/3) in series with k4 = (20/3)·7000/(20/3 + 7000) = 6.6603 N/m.
        let k_head = (20.0 / 3.0) * 7000.0 / (20.0 / 3.0 + 7000.0);
        assert!(close(d.k_head, k_head, 1e-12), "{}", d.k_head);
        let support = f_static(&d, 3000.0);
        assert!(close(support, 89.0 / (1.0 + k_head / 3000.0), 1e-12));
        assert!(close(support, 88.80, 0.01), "support {support}");
        assert_eq!(f_static(&d, 0.0), 89.0, "no wire: the whole F_uplift");
        assert_eq!(f_static(&d, -1.0), 89.0);
        // E3.2.18 as printed gives 73.83 N at a support, 74.92 N at mid-span (E12: 15 N less
        // than the thesis's own 1 m/s results show).
        assert!(close(thesis_static_uplift(&d, 5.5, 3000.0), 73.83, 0.01));
        assert!(close(thesis_static_uplift(&d, 5.5 + SAG_MID, 1000.0), 74.92, 0.01));
        // One spring law: in the static equilibrium on any wire point the wire carries exactly
        // the free pantograph's force at that head height, F_uplift − k_head·(h_head − H_cw).
        for at_support in [true, false] {
            let u = wire_inputs(at_support, 0.0);
            let s = static_equilibrium(&p, &d, &u).unwrap();
            let on_wire = f_static(&d, u.k_wire) + u.k_wire * (s.z4 - u.z_wire);
            let h_head = kinematics(&p, &d, &u, &s).h_head;
            assert!(
                close(on_wire, free_uplift(&p, &d, h_head), 1e-9),
                "support {at_support}: {on_wire} vs {}",
                free_uplift(&p, &d, h_head)
            );
            // And the head sits on the wire lifted by on_wire/K above the free wire.
            assert!(close(h_head - u.h_wire, on_wire / u.k_wire, 1e-12));
        }
        // Scaling F_uplift scales the static uplift and nothing else of the dynamics.
        let p2 = PantographParams { f_uplift: 74.0, ..p };
        let d2 = p2.derived();
        assert_eq!((d2.k_head, d2.k3eq, d2.h_od), (d.k_head, d.k3eq, d.h_od));
        assert!(close(f_static(&d2, 3000.0), 74.0 / (1.0 + k_head / 3000.0), 1e-12));
    }

    #[test]
    fn validate_names_the_variable() {
        let msg = |p: PantographParams| p.validate().unwrap_err().message;
        let p0 = PantographParams::default();
        assert_eq!(msg(PantographParams { m4: 0.0, ..p0 }), "m4 = 0: must be finite and > 0");
        assert_eq!(msg(PantographParams { b3: -1.0, ..p0 }), "b3 = -1: must be finite and >= 0");
        assert_eq!(
            msg(PantographParams { k_stop: f64::INFINITY, ..p0 }),
            "k_stop = inf: must be finite and > 0"
        );
        assert!(
            msg(PantographParams { d_ap: 7.0, ..p0 }).starts_with("d_ap = 7: must be <= L_pb = 6")
        );
        assert!(msg(PantographParams { h_lst: 3.0, ..p0 })
            .starts_with("H_lst = 3: must be > H_pt = 3.5"));
        assert!(msg(PantographParams { h_cw: 4.5, ..p0 })
            .starts_with("H_cw = 4.5: must be > H_lst = 4.7"));
        assert!(msg(PantographParams { h_cw: 9.5, ..p0 })
            .starts_with("H_cw = 9.5: must be < H_od = 9.22"));
        assert_eq!(
            msg(PantographParams { f_uplift: 0.0, ..p0 }),
            "F_uplift = 0: must be finite and > 0"
        );
        assert!(PantographParams { b3: 0.0, b4: 0.0, b_stop: 0.0, ..p0 }.validate().is_ok());
    }

    /// Equilibrium, zero derivatives, and 1 s of coupled stepping that stays put.
    fn check_equilibrium(at_support: bool, f_act: f64) {
        let (p, d) = defaults();
        let mut u = wire_inputs(at_support, f_act);
        let s0 = static_equilibrium(&p, &d, &u).unwrap();
        let spring = |u: &PantographInputs, s: &PantographState| {
            f_static(&d, u.k_wire) + u.k_wire * (s.z4 - u.z_wire)
        };
        u.f_applied = spring(&u, &s0);
        let der = derivatives(&p, &d, &u, &s0);
        assert!(der.iter().all(|x| x.abs() < 1e-9), "support {at_support}, F_act {f_act}: {der:?}");
        let mut s = s0;
        for _ in 0..1000 {
            u.f_applied = spring(&u, &s);
            step(&p, &d, &u, &mut s, 1e-3, 1e-4).unwrap();
        }
        assert!(close(s.z3, s0.z3, 1e-9) && close(s.z4, s0.z4, 1e-9), "drifted: {s0:?} → {s:?}");
        assert!(s.v3.abs() < 1e-9 && s.v4.abs() < 1e-9);
        // The wire is loaded by exactly F_static plus the spring part, and the head is below the
        // stop and above the lowest position.
        u.f_applied = spring(&u, &s0);
        let o = outputs(&p, &d, &u, &s0);
        assert!(!o.below_lowest && o.h_head < d.h_od);
        assert_eq!(o.a_head, der[3]);
    }

    #[test]
    fn equilibrium_mid_span_passive() {
        check_equilibrium(false, 0.0);
    }

    #[test]
    fn equilibrium_support_passive() {
        check_equilibrium(true, 0.0);
    }

    #[test]
    fn equilibrium_mid_span_with_actuator() {
        check_equilibrium(false, 200.0);
    }

    #[test]
    fn equilibrium_support_with_actuator() {
        check_equilibrium(true, 200.0);
    }

    #[test]
    fn passive_equilibrium_by_hand() {
        // Passive, z_base = 0: the perturbation springs are at rest at z = 0 (the support
        // level), so at mid-span they push the head a little above the free-wire sag:
        // z4 = K·Zc/(K + k'), k' = k4·(1 − r) = k_head, r = 3k4/(k3eq + 3k4); the wire then
        // carries F_static + K·(z4 − Zc) = F_static + 0.69 N: the k_head·(−Zc) by which the lower
        // wire compresses the spring law more (E12; it was a double count beside E3.2.18's sag).
        let (p, d) = defaults();
        let u = wire_inputs(false, 0.0);
        let s = static_equilibrium(&p, &d, &u).unwrap();
        // Head: k4(z3 − z4) = K(z4 − Zc); boom: z3 = 3k4·z4/(k3eq + 3k4).
        let r = 3.0 * p.k4 / (d.k3eq + 3.0 * p.k4);
        let z4 = 1000.0 * SAG_MID / (1000.0 + p.k4 * (1.0 - r));
        assert!(close(s.z4, z4, 1e-12) && close(s.z3, r * z4, 1e-12), "{s:?}");
        assert!(close(1000.0 * (s.z4 - SAG_MID), 0.693, 1e-3), "{}", 1000.0 * (s.z4 - SAG_MID));
        // The actuator lifts the head: F_act·d_ap/(L_pb·cos θ) more on the wire.
        let lifted = static_equilibrium(&p, &d, &wire_inputs(false, 200.0)).unwrap();
        let k = kinematics(&p, &d, &wire_inputs(false, 200.0), &lifted);
        let extra = 1000.0 * (lifted.z4 - SAG_MID) - 1000.0 * (s.z4 - SAG_MID);
        let expected = 200.0 * 0.5 / (6.0 * k.cos_theta) * (3.0 * p.k4 / (d.k3eq + 3.0 * p.k4));
        assert!(
            extra > 0.0 && close(extra, expected, 0.5),
            "extra {extra} N, lever estimate {expected} N"
        );
        // v_wire is the start velocity of both masses.
        let moving = static_equilibrium(&p, &d, &PantographInputs { v_wire: -0.28, ..u }).unwrap();
        assert_eq!((moving.v3, moving.v4), (-0.28, -0.28));
    }

    #[test]
    fn init_static_without_wire_rests_on_the_end_stop() {
        let (p, d) = defaults();
        let u = PantographInputs::default();
        assert!(rests_on_end_stop(&u) && !rests_on_end_stop(&wire_inputs(true, 0.0)));
        let s = static_equilibrium(&p, &d, &u).unwrap();
        let k = kinematics(&p, &d, &u, &s);
        // The stop carries what the spring law has left at H_od: 89 − 6.66·3.727 = 64.2 N.
        let on_stop = free_uplift(&p, &d, k.h_head);
        assert!(close(-k.f_stop, on_stop, 1e-9) && close(on_stop, 64.17, 0.01), "{on_stop}");
        assert!(close(k.h_head, d.h_od + on_stop / p.k_stop, 1e-9), "{}", k.h_head);
        // The boom's stop, penetrated by the solution without stops, is released: the head's
        // stop holds the boom's tip k3eq·z3/(3k4) = 3.5 mm below the head, 2.9 mm below H_od.
        let below_head = d.k3eq * s.z3 / (3.0 * p.k4);
        assert!(close(k.h_head - k.h_tip, below_head, 1e-12) && close(below_head, 3.55e-3, 1e-4));
        assert!(k.f_stop_boom == 0.0 && close(d.h_od - k.h_tip, 2.9e-3, 1e-4), "{k:?}");
        assert!(derivatives(&p, &d, &u, &s).iter().all(|x| x.abs() < 1e-9));
        let bad = PantographInputs { z_base: f64::NAN, ..wire_inputs(true, 0.0) };
        assert_eq!(
            static_equilibrium(&p, &d, &bad).unwrap_err().message,
            "z_base = NaN: must be finite"
        );
    }

    #[test]
    fn the_roof_rest_stops_a_head_pushed_down() {
        // 800 N pushing the head down from the support equilibrium (a de-wired head under a
        // wire pushing from above, before the catenary stopped doing that): the roof rest at
        // H_lst catches it, and the boom stays inside its range.
        let (p, d) = defaults();
        let mut s = static_equilibrium(&p, &d, &wire_inputs(true, 0.0)).unwrap();
        let u = PantographInputs { f_applied: 800.0, ..wire_inputs(true, 0.0) };
        let mut lowest = f64::MAX;
        for _ in 0..20_000 {
            step(&p, &d, &u, &mut s, 1e-3, 1e-4).unwrap();
            let k = kinematics(&p, &d, &u, &s);
            assert!(k.f_stop >= 0.0, "only the roof rest acts down here");
            lowest = lowest.min(k.h_head);
        }
        assert!(lowest < p.h_lst && lowest > p.h_lst - 0.05, "lowest h_head {lowest}");
        let k = kinematics(&p, &d, &u, &s);
        assert!(k.sin_theta > d.theta_min.sin() - 0.05 / p.l_pb);
        // At rest on it: the stop balances 800 N − F_static − what the springs push up.
        assert!(s.v4.abs() < 0.05 && k.f_stop > 600.0, "{s:?} {k:?}");
    }

    #[test]
    fn a_state_outside_the_booms_range_is_refused_not_clamped() {
        let (p, d) = defaults();
        let s0 = static_equilibrium(&p, &d, &wire_inputs(true, 0.0)).unwrap();
        // 1 MN on the head drives it through the roof rest and below the pivot in one step.
        let u = PantographInputs { f_applied: 1.0e6, ..wire_inputs(true, 0.0) };
        let mut s = s0;
        let e = step(&p, &d, &u, &mut s, 0.1, 1e-4).unwrap_err();
        assert!(e.message.starts_with("the boom left its range of angles"), "{}", e.message);
        assert!(e.message.contains("F_applied = 1000000"), "{}", e.message);
        assert_eq!(s, s0, "the refused step leaves the state unchanged");
    }

    #[test]
    fn kinematics_and_outputs() {
        let (p, d) = defaults();
        let u = PantographInputs { z_base: 0.01, v_base: 0.2, ..wire_inputs(false, 0.0) };
        let s = PantographState { z3: 0.02, v3: 0.3, z4: -0.1, v4: 0.5 };
        let k = kinematics(&p, &d, &u, &s);
        let fs = f_static(&d, 1000.0);
        assert!(close(k.f_static, fs, 1e-12) && close(k.zsg, fs / 1000.0, 1e-15));
        assert!(close(k.h_head, 5.5 - 0.1 + fs / 1000.0, 1e-12));
        assert!(close(k.sin_theta, (k.h_head - 3.5) / 6.0, 1e-15));
        assert!(
            close(k.theta, k.sin_theta.asin(), 1e-15) && close(k.cos_theta, k.theta.cos(), 1e-12)
        );
        assert_eq!(k.f_stop, 0.0);
        let o = outputs(&p, &d, &u, &s);
        assert!(close(o.f_base, (20.0 * 0.01 + 360.0 * 0.1) / 3.0, 1e-12));
        // The actuator strokes with the boom relative to the roof (base_model 1, the default);
        // the thesis's form (0) with ż3 alone.
        assert!(close(o.v_act, (0.3 - 0.2) * 0.5 / 6.0 * k.cos_theta, 1e-15));
        let thesis = PantographParams { base_model: 0, ..p };
        assert!(close(outputs(&thesis, &d, &u, &s).v_act, 0.3 * 0.5 / 6.0 * k.cos_theta, 1e-15));
        assert_eq!((o.z_head, o.v_head, o.z_boom, o.v_boom), (s.z4, s.v4, s.z3, s.v3));
        assert!(close(o.a_head, derivatives(&p, &d, &u, &s)[3], 0.0));
        // Hand evaluation of §4.3 at this state.
        let c2 = k.cos_theta * k.cos_theta;
        let a3 =
            c2 * (-360.0 * 0.1 - 20.0 * 0.01 + 3.0 * 30.0 * 0.2 + 3.0 * 7000.0 * -0.12) / 120.0;
        let a4 = (-30.0 * 0.2 - 7000.0 * -0.12 - (0.0 - fs)) / 4.0;
        let der = derivatives(&p, &d, &u, &s);
        assert!(close(der[1], a3, 1e-9) && close(der[3], a4, 1e-9), "{der:?}");
        assert_eq!((der[0], der[2]), (0.3, 0.5));
        let low = outputs(&p, &d, &u, &PantographState { z4: -1.0, ..s });
        assert!(low.below_lowest && low.h_head < 4.7);
    }

    /// `base_model` 1 against a rigid rod written out here: a uniform boom of mass m3 and
    /// length L on a pivot accelerating upward at a, pitched by β (front up: the trailing boom's
    /// tip goes down), at absolute elevation θ, with a vertical force F at its tip: about the
    /// pivot I·θ̈ = F·L·cos θ − m3·(L/2)·cos θ·a − (spring torque), I = m3·L²/3, and the tip's
    /// vertical acceleration is a + L·cos θ·θ̈. The spring k3eq acts on the tip's height over a
    /// boom fixed to the pitched body. With the thesis's model (0) the pivot's acceleration and
    /// pitch do nothing.
    #[test]
    fn the_moving_pivot_is_a_rigid_rod_on_an_accelerating_pitched_base() {
        let (p, d) = defaults();
        let (a, beta, w) = (3.0, 0.01, 0.05);
        let u = PantographInputs {
            z_base: 0.02,
            v_base: 0.1,
            a_base: a,
            beta_base: beta,
            w_base: w,
            ..wire_inputs(false, 0.0)
        };
        let s = PantographState { z3: 0.03, v3: 0.2, z4: 0.03 + 0.005, v4: 0.25 };
        let k = kinematics(&p, &d, &u, &s);
        let (l, m, c) = (p.l_pb, p.m3, k.cos_theta);
        // Head spring's pull on the tip, and the spring/damper's force referred to the tip as
        // the thesis refers them (E3.2.13: c²·k3eq on the relative tip height).
        let f_tip = p.k4 * (s.z4 - s.z3) + p.b4 * (s.v4 - s.v3);
        let rel = s.z3 - (u.z_base - l * c * beta);
        let rel_rate = s.v3 - (u.v_base - l * c * w);
        let spring = -d.k3eq * rel - d.b3eq * rel_rate;
        // I·θ̈ = torques; the head force enters E3.2.13 with its factor 3 (the tip mass m3/3).
        let inertia = m * l * l / 3.0;
        let torque = (f_tip + spring / 3.0) * l * c - m * (l / 2.0) * c * a;
        let theta_dd = torque / inertia;
        let tip = a + l * c * theta_dd;
        let der = derivatives(&p, &d, &u, &s);
        assert!(close(der[1], tip, 1e-9), "z̈3 = {} against the rod's {tip}", der[1]);
        // Held at the tip (θ̈ follows the pivot: the tip stays), the rod needs
        // m3·a·(1/2 − 1/(3c²)) from the head: the inertial force the roof's heave puts on it.
        let held = m * a * (0.5 - 1.0 / (3.0 * c * c));
        let free = PantographState { v3: s.v3, ..s };
        let needed = -(derivatives(&p, &d, &u, &free)[1]
            - derivatives(&p, &d, &PantographInputs { a_base: 0.0, ..u }, &free)[1])
            * m
            / (3.0 * c * c);
        assert!(close(needed, held, 1e-9), "{needed} vs {held}");
        // The head's equation does not see the base: it hangs on k4 from the tip.
        let thesis = PantographParams { base_model: 0, ..p };
        assert_eq!(der[3], derivatives(&thesis, &d, &u, &s)[3]);
        // base_model 0 (E3.4.1): only the heave, through the spring's anchor.
        let thesis_rates = derivatives(&thesis, &d, &u, &s);
        let calm = PantographInputs { a_base: 0.0, beta_base: 0.0, w_base: 0.0, ..u };
        assert_eq!(thesis_rates, derivatives(&thesis, &d, &calm, &s));
        assert_eq!(
            thesis_rates,
            derivatives(&p, &d, &calm, &s),
            "without pitch or acceleration both models agree"
        );
        // The static equilibrium on a pitched body: the boom stays where the body holds its
        // spring, so the rates vanish there.
        let still = PantographInputs { a_base: 0.0, w_base: 0.0, v_base: 0.0, ..u };
        let eq = static_equilibrium(&p, &d, &still).unwrap();
        // F_applied as the spring law the equilibrium takes (§4.4).
        let law = f_static(&d, still.k_wire) + still.k_wire * (eq.z4 - still.z_wire);
        let r = derivatives(&p, &d, &PantographInputs { f_applied: law, ..still }, &eq);
        assert!(r.iter().all(|x| x.abs() < 1e-9), "{r:?}");
        // A rest state: the roof's acceleration, which answers F_base of this very state,
        // does not enter it (no initialization loop through the trolleybus, E19).
        let shaken = static_equilibrium(&p, &d, &PantographInputs { a_base: a, ..still }).unwrap();
        assert_eq!(shaken, eq, "init_static does not read a_base");
        let eq0 = static_equilibrium(&thesis, &d, &still).unwrap();
        assert!(
            eq.z3 < eq0.z3,
            "the pitched body lowers the boom's anchor: {} vs {}",
            eq.z3,
            eq0.z3
        );
    }

    /// Starts in equilibrium under the wire at a support, then loses the wire (a gap): the
    /// passive head, pushed by the full preload, rises to the stop. Returns (the history of
    /// h_head at 1 ms, the largest stop penetration, the largest sin θ).
    fn lose_the_wire(p: &PantographParams, seconds: usize) -> (Vec<f64>, f64, f64) {
        let d = p.derived();
        let mut s = static_equilibrium(p, &d, &wire_inputs(true, 0.0)).unwrap();
        let u = PantographInputs::default(); // no wire: K_wire = 0, h_wire = H_cw, F_applied = 0
        let (mut history, mut pen_max, mut sin_max) = (Vec::new(), 0.0_f64, f64::MIN);
        for _ in 0..seconds * 1000 {
            step(p, &d, &u, &mut s, 1e-3, 1e-4).unwrap();
            let k = kinematics(p, &d, &u, &s);
            assert!(k.f_stop <= 0.0, "the stop only pushes down");
            pen_max = pen_max.max(k.h_head - d.h_od);
            sin_max = sin_max.max(k.sin_theta);
            history.push(k.h_head);
        }
        (history, pen_max, sin_max)
    }

    #[test]
    fn end_stop_catches_the_unloaded_head() {
        // Table 3.2.2's b3 = 150, the least damped boom: the fastest arrival at the stops.
        let (p, _) = defaults();
        let p = PantographParams { b3: 150.0, ..p };
        let d = p.derived();
        let (h, pen_max, sin_max) = lose_the_wire(&p, 20);
        assert!(close(h[0], 5.5, 1e-3), "starts at the wire: {}", h[0]);
        assert!(h[999] > 6.0, "1 s after losing the wire the head is {} m high", h[999]);
        let first = h.iter().position(|&x| x > d.h_od).expect("reaches the stop");
        assert!(first < 3000, "reaches the stop after {first} ms");
        // The boom arrives at ≈ 2.6 m/s and is caught by its own stop, the head by its own:
        // peak penetration of the head 7.7 mm (it was ≈ 50 mm while the head alone had a stop
        // and caught the boom through k4); without the stops the spring law would carry the
        // head to H_cw + F_uplift/k_head ≈ 18.9 m (E12).
        assert!(pen_max > 0.005 && pen_max < 0.01, "peak penetration {pen_max}");
        assert!(h.iter().all(|&x| x <= d.h_od + pen_max));
        // sin θ exceeds sin θ0 by the penetration only.
        assert!(sin_max <= d.theta0.sin() + pen_max / p.l_pb + 1e-15);
        assert!(close(sin_max, d.theta0.sin() + pen_max / p.l_pb, 1e-12));
    }

    #[test]
    fn the_booms_own_stop_holds_a_free_boom_driven_up_at_theta0() {
        // The finding of tests/invariants.rs: the thesis's 575 N actuator drives the freed boom
        // up; with the stop on the head alone the boom compressed k4 and its tip passed
        // H_pt + L_pb. Here the boom's stop must hold its tip at H_od within the penetration a
        // spring stop allows: v·sqrt(m3/k_stop) for the speed v it arrives with, plus 2·F/k_stop
        // for the largest other force F on z3 while it is in (a constant force on a spring
        // from speed v reaches F/k + sqrt((F/k)² + m·v²/k); the damper only takes energy out).
        // Table 3.2.2's b3 = 150, the least damped boom: the fastest arrival at the stop.
        let (p, _) = defaults();
        let p = PantographParams { b3: 150.0, ..p };
        let d = p.derived();
        let mut s = static_equilibrium(&p, &d, &wire_inputs(true, 0.0)).unwrap();
        let u = PantographInputs { f_act: 575.0, ..PantographInputs::default() };
        let (mut v_in, mut f_other, mut tip_max) = (None, 0.0_f64, f64::MIN);
        for _ in 0..10_000 {
            step(&p, &d, &u, &mut s, 1e-3, 1e-4).unwrap();
            let k = kinematics(&p, &d, &u, &s);
            assert!(k.f_stop_boom <= 0.0, "only the end stop acts, and only pushes down");
            if k.h_tip > d.h_od {
                v_in = v_in.or(Some(s.v3));
                f_other =
                    f_other.max((p.m3 * derivatives(&p, &d, &u, &s)[1] - k.f_stop_boom).abs());
            }
            tip_max = tip_max.max(k.h_tip);
        }
        let v_in = v_in.expect("the tip reaches the end stop");
        let bound = v_in * (p.m3 / p.k_stop).sqrt() + 2.0 * f_other / p.k_stop;
        let pen = tip_max - d.h_od;
        // Measured: in at 3.70 m/s with F ≤ 141 N, 0.104 m deep (bound 0.131 m), tip at 9.33 m.
        assert!(v_in > 3.0, "arrives moving: {v_in} m/s");
        assert!(pen > 0.0 && pen <= bound, "tip {pen} m past H_od, bound {bound} m");
        assert!(d.h_od + bound < p.h_pt + p.l_pb, "the bound keeps the boom short of vertical");
    }

    #[test]
    fn end_stop_settles_the_head_at_h_od() {
        // With the defaults the boom is almost undamped (b3eq = 0.125 N·s/m, and cos²θ ≈ 0.09
        // near θ0 scales all boom damping down): it rebounds from the stop for minutes. A
        // well-damped head suspension (b4 = 2000 N·s/m) lets it settle within ~27 s (measured
        // 26.4 s to within 1 nm; the boom rebounds from its own stop on the way).
        let p = PantographParams { b4: 2000.0, ..PantographParams::default() };
        let d = p.derived();
        let (h, pen_max, sin_max) = lose_the_wire(&p, 35);
        // At rest on the stop: boom k3eq·z3 = 3k4·(z4 − z3), so z4 − z3 = r·z3 with
        // r = k3eq/(3k4); head: F_uplift = k4·(z4 − z3) + k_stop·pen with z4 = H_od − H_cw + pen,
        // i.e. the spring law F_uplift − k_head·(h_head − H_cw) rests on the stop (E12).
        let preload = f_static(&d, 0.0);
        let k_head = d.k3eq / 3.0 / (1.0 + d.k3eq / (3.0 * p.k4));
        assert!(close(k_head, d.k_head, 1e-12));
        let pen_static = (preload - k_head * (d.h_od - 5.5)) / (p.k_stop + k_head);
        assert!(close(pen_static, 6.417e-4, 1e-6), "{pen_static}");
        let late = &h[30_000..];
        assert!(late.iter().all(|&x| close(x - d.h_od, pen_static, 1e-9)), "{:?}", late.last());
        assert!(pen_max < 0.06 && sin_max <= d.theta0.sin() + pen_max / p.l_pb + 1e-15);
    }

    #[test]
    fn steps_are_split_consistently() {
        let (p, d) = defaults();
        let u = PantographInputs { f_applied: 80.0, ..wire_inputs(false, 50.0) };
        let s0 = PantographState { z3: 0.01, v3: 0.0, z4: -0.05, v4: 0.1 };
        let (mut a, mut b) = (s0, s0);
        step(&p, &d, &u, &mut a, 1e-2, 1e-4).unwrap();
        for _ in 0..10 {
            step(&p, &d, &u, &mut b, 1e-3, 1e-4).unwrap();
        }
        assert_eq!(a, b, "bit-identical for multiples of the solver step");
        let mut c = s0;
        step(&p, &d, &u, &mut c, 0.0, 1e-4).unwrap();
        step(&p, &d, &u, &mut c, f64::NAN, 1e-4).unwrap();
        assert_eq!(c, s0);
    }
}
