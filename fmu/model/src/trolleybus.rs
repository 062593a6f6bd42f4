//! Half trolleybus: travel along the line and the pitch-plane suspension of docs/model.md §5
//! (thesis 3.3, E3.3.1–E3.3.4 with erratum E6).
//!
//! Coordinates are perturbations from static equilibrium (gravity is balanced, §5.2), upward
//! positive. The state vector, in the order of [`TrolleybusState`]'s fields, is
//!
//! | index | 0 | 1   | 2    | 3   | 4    | 5  | 6  | 7  | 8  |
//! |-------|---|-----|------|-----|------|----|----|----|----|
//! | state | x | z1f | ż1f  | z1r | ż1r  | z2 | ż2 | β2 | β̇2 |
//!
//! x is the pantograph head's position along the line; the tyres meet the road at
//! x + d_head_front (front) and x + d_head_front − (Lf + Lr) (rear), which is the axle delay
//! (Lf + Lr)/v of thesis 3.3.3.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::integrator::{rk4_step, substeps};
use crate::param_table::Param;
use crate::road::{Road, Shift, ShiftCache};

/// The start of the HalfTrolleybus's input `v`, the travel speed (m/s): the thesis's 20 m/s
/// runs. An input, not a parameter, so no table row; validate reads it when a scenario leaves
/// `v` unset.
pub const DEFAULT_SPEED: f64 = 20.0;

crate::parameters! {
    /// Parameters of §5.1 (Tables 3.3.1 and 3.4.1), SI units.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct TrolleybusParams {
        /// Front un-sprung (axle) mass, kg.
        pub m1f: f64 = Param::real("m1f", 760.0).unit("kg").positive().describe("Front axle (unsprung) mass"),
        /// Front tyre stiffness, N/m.
        pub k1f: f64 = Param::real("k1f", 2e6).unit("N/m").positive().describe("Front tyre stiffness"),
        /// Front tyre damping, N·s/m.
        pub b1f: f64 = Param::real("b1f", 1800.0).unit("N.s/m").non_negative().describe("Front tyre damping"),
        /// Rear un-sprung (axle) mass, kg.
        pub m1r: f64 = Param::real("m1r", 1480.0).unit("kg").positive().describe("Rear axle (unsprung) mass"),
        /// Rear tyre stiffness, N/m.
        pub k1r: f64 = Param::real("k1r", 2e6).unit("N/m").positive().describe("Rear tyre stiffness"),
        /// Rear tyre damping, N·s/m.
        pub b1r: f64 = Param::real("b1r", 1800.0).unit("N.s/m").non_negative().describe("Rear tyre damping"),
        /// Body (sprung) mass, kg.
        pub m2: f64 = Param::real("m2", 1.15e4).unit("kg").positive().describe("Body (sprung) mass"),
        /// Front suspension stiffness, N/m.
        pub k2f: f64 = Param::real("k2f", 2.4e5).unit("N/m").positive().describe("Front suspension stiffness"),
        /// Front suspension damping, N·s/m.
        pub b2f: f64 = Param::real("b2f", 2e4).unit("N.s/m").non_negative().describe("Front suspension damping"),
        /// Rear suspension stiffness, N/m.
        pub k2r: f64 = Param::real("k2r", 2.4e5).unit("N/m").positive().describe("Rear suspension stiffness"),
        /// Rear suspension damping, N·s/m.
        pub b2r: f64 = Param::real("b2r", 2e4).unit("N.s/m").non_negative().describe("Rear suspension damping"),
        /// Front axle ahead of the centre of gravity, m.
        pub lf: f64 = Param::real("Lf", 3.8).unit("m").positive().describe("Front axle ahead of the centre of gravity"),
        /// Rear axle behind the centre of gravity, m.
        pub lr: f64 = Param::real("Lr", 2.2).unit("m").positive().describe("Rear axle behind the centre of gravity"),
        /// Pantograph base ahead of the centre of gravity, m.
        pub lcc: f64 = Param::real("Lcc", 0.027).unit("m").describe("Pantograph base ahead of the centre of gravity"),
        /// Front axle ahead of the pantograph head, m.
        pub d_head_front: f64 = Param::real("d_head_front", 9.4).unit("m").describe("Front axle ahead of the pantograph head"),
        /// Head position at t = 0, m.
        pub x0: f64 = Param::real("x0", 0.0).unit("m").describe("Head position along the line at the start"),
        /// false: travel only, body and axles held at 0 (the catenary–pantograph study of 3.2).
        pub suspension: bool = Param::boolean("suspension", true).describe("false: the vehicle only travels, body and axles stay at 0"),
    }
}

impl TrolleybusParams {
    /// Masses, stiffnesses and axle distances must be > 0 (a zero one leaves a free or singular
    /// mode), dampings >= 0; the offsets `lcc`, `d_head_front` and `x0` only finite.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.check_bounds()
    }

    /// Body pitch inertia I2 = m2·(Lf³ + Lr³)/(3·(Lf + Lr)) (§5.2, thesis after E3.3.4): the body
    /// as a uniform beam from the rear to the front axle, about the centre of gravity.
    pub fn body_inertia(&self) -> f64 {
        self.m2 * (self.lf.powi(3) + self.lr.powi(3)) / (3.0 * (self.lf + self.lr))
    }

    /// Wheelbase Lf + Lr: how far the rear tyre trails the front one.
    fn wheelbase(&self) -> f64 {
        self.lf + self.lr
    }
}

/// Everything the vehicle keeps between steps (m, m/s, rad, rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TrolleybusState {
    /// Head position along the line, m.
    pub x: f64,
    pub z1f: f64,
    pub v1f: f64,
    pub z1r: f64,
    pub v1r: f64,
    pub z2: f64,
    pub v2: f64,
    pub beta2: f64,
    /// Pitch rate β̇2, rad/s.
    pub w2: f64,
    /// Rounding carry of `x` (compensated summation): x + x_carry is the travelled distance to
    /// well below one ulp of x, however long the run. 0 at the start.
    #[serde(default)]
    pub x_carry: f64,
}

impl TrolleybusState {
    /// §5.2: at rest in static equilibrium, the head at x0.
    pub fn initial(p: &TrolleybusParams) -> TrolleybusState {
        TrolleybusState { x: p.x0, ..TrolleybusState::default() }
    }

    fn to_array(self) -> [f64; 9] {
        [self.x, self.z1f, self.v1f, self.z1r, self.v1r, self.z2, self.v2, self.beta2, self.w2]
    }

    fn set_dynamics(&mut self, y: &[f64; 9]) {
        self.z1f = y[1];
        self.v1f = y[2];
        self.z1r = y[3];
        self.v1r = y[4];
        self.z2 = y[5];
        self.v2 = y[6];
        self.beta2 = y[7];
        self.w2 = y[8];
    }
}

/// The outputs of §5.3.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TrolleybusOutputs {
    pub x: f64,
    pub v_travel: f64,
    /// Roof at the pantograph base, z2 + Lcc·β2, m.
    pub z_base: f64,
    pub v_base: f64,
    /// z̈2 + Lcc·β̈2, m/s².
    pub a_base: f64,
    pub z2: f64,
    /// Body acceleration z̈2, m/s².
    pub a2: f64,
    pub beta2: f64,
    /// Body pitch rate β̇2, rad/s (with beta2 and a_base, what the pantograph's moving pivot
    /// needs, docs/model.md §4.3).
    pub w2: f64,
    pub z1f: f64,
    pub z1r: f64,
    /// Road under the front tyre, m.
    pub z0f: f64,
    /// Road under the rear tyre, m.
    pub z0r: f64,
    /// The remaining states' rates and accelerations (ż1f, ż1r, ż2; z̈1f, z̈1r, β̈2): the
    /// derivatives a Model Exchange importer integrates (docs/model.md §5.4).
    pub v1f: f64,
    pub v1r: f64,
    pub v2: f64,
    pub a1f: f64,
    pub a1r: f64,
    pub alpha2: f64,
}

/// The road seen by both tyres: heights and their time rates v·road'(x) (§5.3).
#[derive(Debug, Clone, Copy, PartialEq)]
struct RoadInput {
    z0f: f64,
    dz0f: f64,
    z0r: f64,
    dz0r: f64,
}

fn road_input(p: &TrolleybusParams, road: &Road, x: f64, v: f64) -> RoadInput {
    let front = x + p.d_head_front;
    let (z0f, slope_f) = road.height_and_slope(front);
    let (z0r, slope_r) = road.height_and_slope(front - p.wheelbase());
    RoadInput { z0f, dz0f: v * slope_f, z0r, dz0r: v * slope_r }
}

/// Rates of the state vector (layout in the module doc) for a given road input.
fn rates(p: &TrolleybusParams, y: &[f64; 9], v: f64, f_pan: f64, r: &RoadInput) -> [f64; 9] {
    let [_, z1f, v1f, z1r, v1r, z2, v2, beta2, w2] = *y;
    // Body points above the axles (thesis after E3.3.4).
    let z2f = z2 + p.lf * beta2;
    let v2f = v2 + p.lf * w2;
    let z2r = z2 - p.lr * beta2;
    let v2r = v2 - p.lr * w2;
    // Suspension forces on the body (§5.2); the rear uses k2r, not the printed k2f (E6).
    let ff = p.b2f * (v2f - v1f) + p.k2f * (z2f - z1f);
    let fr = p.b2r * (v2r - v1r) + p.k2r * (z2r - z1r);
    // E3.3.1, E3.3.2: axles between suspension and tyre.
    let a1f = (ff - p.b1f * (v1f - r.dz0f) - p.k1f * (z1f - r.z0f)) / p.m1f;
    let a1r = (fr - p.b1r * (v1r - r.dz0r) - p.k1r * (z1r - r.z0r)) / p.m1r;
    // E3.3.3, E3.3.4 (E6), with the pantograph force at Lcc ahead of the centre of gravity.
    let a2 = (-ff - fr + f_pan) / p.m2;
    let alpha2 = (-p.lf * ff + p.lr * fr + p.lcc * f_pan) / p.body_inertia();
    [v, v1f, a1f, v1r, a1r, v2, a2, w2, alpha2]
}

/// Time derivative of the state vector (layout in the module doc): dx/dt = v, then
/// E3.3.1–E3.3.4 with E6, the tyres fed at x + d_head_front and x + d_head_front − (Lf + Lr)
/// with rates v·road'. With `suspension = false` only x moves.
pub fn derivatives(
    p: &TrolleybusParams,
    road: &Road,
    s: &TrolleybusState,
    v: f64,
    f_pantograph: f64,
) -> [f64; 9] {
    if !p.suspension {
        let mut d = [0.0; 9];
        d[0] = v;
        return d;
    }
    rates(p, &s.to_array(), v, f_pantograph, &road_input(p, road, s.x, v))
}

/// Advances `s` over `h` with v and F_pantograph held, in RK4 steps of `solver_step`
/// ([`substeps`]). x is then advanced by v·Δt per sub-step with compensated summation, so it
/// is x0 + ∫v dt to rounding of the products alone. `h <= 0` (or not finite) does nothing; a
/// `solver_step` that is not finite and > 0 means one step of `h`. A step beyond
/// [`crate::integrator::MAX_SUBSTEPS`] is refused with `s` unchanged. `shifts` keeps the road
/// rotations between steps (they depend only on v·Δt and the wheelbase).
#[allow(clippy::too_many_arguments)]
pub fn step(
    p: &TrolleybusParams,
    road: &Road,
    shifts: &mut ShiftCache,
    s: &mut TrolleybusState,
    v: f64,
    f_pantograph: f64,
    h: f64,
    solver_step: f64,
) -> Result<(), ModelError> {
    if !(h.is_finite() && h > 0.0) {
        return Ok(());
    }
    let solver_step = if solver_step.is_finite() && solver_step > 0.0 { solver_step } else { h };
    let steps = substeps(h, solver_step)?;
    let dt = steps.size;
    // An RK4 step evaluates its stages at x, x + d (twice: dx/dt = v is constant over a step)
    // and x + 2d, d = v·dt/2, exactly as `rk4_step` forms them. The road is evaluated once for
    // the three positions of both tyres (one sin_cos per cosine of a random road, not eight).
    let d = dt / 2.0 * v;
    // Without suspension the road is not felt: no shift at all.
    let shift = p.suspension.then(|| shifts.get(road, d, p.wheelbase()));
    for _ in 0..steps.count {
        if let Some(shift) = shift {
            let x0 = s.x;
            let inputs = road_inputs3(p, road, x0, v, shift);
            let stage_x = [x0, x0 + d, x0 + dt * v];
            let mut y = s.to_array();
            rk4_step(&mut y, dt, |y| {
                let r = match stage_x.iter().position(|&x| x == y[0]) {
                    Some(i) => inputs[i],
                    None => road_input(p, road, y[0], v), // not reached with rk4_step as it is
                };
                rates(p, y, v, f_pantograph, &r)
            });
            s.set_dynamics(&y);
        }
        advance_x(s, v * dt);
    }
    Ok(())
}

/// [`road_input`] at x, x + d and x + 2d (d of `shift`).
fn road_inputs3(
    p: &TrolleybusParams,
    road: &Road,
    x: f64,
    v: f64,
    shift: &Shift,
) -> [RoadInput; 3] {
    let [front, rear] = road.height_and_slope6(x + p.d_head_front, shift);
    std::array::from_fn(|i| RoadInput {
        z0f: front[i].0,
        dz0f: v * front[i].1,
        z0r: rear[i].0,
        dz0r: v * rear[i].1,
    })
}

/// x += dx by Neumaier's compensated summation: the rounding error of each addition is kept
/// in `x_carry` and folded back, so that 10⁶ sub-steps do not accumulate 10⁶ roundings.
fn advance_x(s: &mut TrolleybusState, dx: f64) {
    let increment = dx + s.x_carry;
    let sum = s.x + increment;
    let lost = if s.x.abs() >= increment.abs() {
        (s.x - sum) + increment
    } else {
        (increment - sum) + s.x
    };
    s.x = sum;
    s.x_carry = lost;
}

/// The roof's motion at the pantograph base from the state alone (§5.3): what the pantograph's
/// pivot rides on (docs/model.md §4.3). Its acceleration comes from the rates
/// ([`base_acceleration`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseMotion {
    /// Heave z2 + Lcc·β2 (m) and its rate ż2 + Lcc·β̇2 (m/s).
    pub z: f64,
    pub v: f64,
    /// Pitch β2 (rad, front up) and its rate β̇2 (rad/s): the body is rigid, so the base
    /// pitches with it.
    pub beta: f64,
    pub w: f64,
}

/// The roof at the pantograph base ([`BaseMotion`]); all 0 with `suspension = false`.
#[inline]
pub fn base_motion(p: &TrolleybusParams, s: &TrolleybusState) -> BaseMotion {
    if p.suspension {
        BaseMotion { z: s.z2 + p.lcc * s.beta2, v: s.v2 + p.lcc * s.w2, beta: s.beta2, w: s.w2 }
    } else {
        BaseMotion::default()
    }
}

/// The roof's acceleration at the pantograph base, z̈2 + Lcc·β̈2, from the rates `d` of
/// [`derivatives`] (0 with `suspension = false`, whose rates leave the body at rest).
#[inline]
pub fn base_acceleration(p: &TrolleybusParams, d: &[f64; 9]) -> f64 {
    d[6] + p.lcc * d[8]
}

/// Outputs of §5.3 for the state `s` and the held inputs. With `suspension = false` the vehicle
/// displacements are all 0; z0f and z0r still report the road under the tyres.
pub fn outputs(
    p: &TrolleybusParams,
    road: &Road,
    s: &TrolleybusState,
    v: f64,
    f_pantograph: f64,
) -> TrolleybusOutputs {
    let r = road_input(p, road, s.x, v);
    let mut out = TrolleybusOutputs {
        x: s.x,
        v_travel: v,
        z0f: r.z0f,
        z0r: r.z0r,
        ..TrolleybusOutputs::default()
    };
    if p.suspension {
        let d = rates(p, &s.to_array(), v, f_pantograph, &r);
        let base = base_motion(p, s);
        (out.z_base, out.v_base) = (base.z, base.v);
        out.a_base = base_acceleration(p, &d);
        out.z2 = s.z2;
        out.a2 = d[6];
        out.beta2 = s.beta2;
        out.w2 = s.w2;
        out.z1f = s.z1f;
        out.z1r = s.z1r;
        (out.v1f, out.v1r, out.v2) = (s.v1f, s.v1r, s.v2);
        (out.a1f, out.a1r, out.alpha2) = (d[2], d[4], d[8]);
    }
    out
}

/// Where the front and the rear tyre meet the road with the head at `x` (module doc).
pub fn tyre_positions(p: &TrolleybusParams, x: f64) -> [f64; 2] {
    let front = x + p.d_head_front;
    [front, front - p.wheelbase()]
}

/// The road's smooth stretch under each tyre (front, rear): the corners before and after it
/// ([`Road::corners_around`]), the discrete state of the Model Exchange side. At a corner
/// the tyre is counted on the side it moves to (travel speed `v`), so that right after the
/// event that crossed it the indicators of [`road_indicators`] are back inside.
pub fn road_stretches(p: &TrolleybusParams, road: &Road, x: f64, v: f64) -> [(f64, f64); 2] {
    tyre_positions(p, x).map(|at| {
        let (before, after) = road.corners_around(at);
        if v < 0.0 && at == before {
            (road.corners_around(before - before.abs().max(1.0) * f64::EPSILON).0, before)
        } else {
            (before, after)
        }
    })
}

/// The four event indicators of the road (docs/model.md §5.4): for each tyre (front, rear),
/// its position less the corner ahead (< 0 on the stretch) and less the corner behind (> 0 on
/// it); where there is no corner, a constant of the inside sign. A sign change is a tyre
/// crossing a corner of the profile, where the tyre force stops being smooth. With
/// `suspension = false` the road is not felt: no events.
pub fn road_indicators(p: &TrolleybusParams, stretches: &[(f64, f64); 2], x: f64) -> [f64; 4] {
    let at = tyre_positions(p, x);
    let gap = |corner: f64, at: f64, outside: f64| {
        if p.suspension && corner.is_finite() {
            at - corner
        } else {
            -outside
        }
    };
    [
        gap(stretches[0].1, at[0], 1.0),
        gap(stretches[0].0, at[0], -1.0),
        gap(stretches[1].1, at[1], 1.0),
        gap(stretches[1].0, at[1], -1.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{RoadKind, RoadParams};

    fn smooth() -> Road {
        Road::new(&RoadParams::default()).unwrap()
    }

    fn run(p: &TrolleybusParams, road: &Road, s: &mut TrolleybusState, v: f64, f: f64, t: f64) {
        let n = (t / 1e-3).round() as usize;
        let mut shifts = ShiftCache::default();
        for _ in 0..n {
            step(p, road, &mut shifts, s, v, f, 1e-3, 1e-4).unwrap();
        }
    }

    #[test]
    fn settles_on_a_step_without_drift() {
        let p = TrolleybusParams::default();
        let road =
            Road::new(&RoadParams { kind: RoadKind::Step, ..RoadParams::default() }).unwrap();
        for v in [14.0, 20.0] {
            let mut s = TrolleybusState::initial(&p);
            // The front tyre meets the step at x = 10 − 9.4 = 0.6 m, the rear at 6.6 m.
            run(&p, &road, &mut s, v, 0.0, 10.0);
            for (name, z) in [("z2", s.z2), ("z1f", s.z1f), ("z1r", s.z1r)] {
                assert!((z - 0.05).abs() < 1e-4, "v = {v}: {name} = {z} after 10 s");
            }
            assert!(s.beta2.abs() < 1e-5);
            let o = outputs(&p, &road, &s, v, 0.0);
            assert_eq!((o.z0f, o.z0r), (0.05, 0.05));
            assert!((o.z_base - 0.05).abs() < 1e-4);
            // No drift: 20 s more change nothing, and everything is at rest.
            run(&p, &road, &mut s, v, 0.0, 20.0);
            for (name, z) in [("z2", s.z2), ("z1f", s.z1f), ("z1r", s.z1r)] {
                assert!((z - 0.05).abs() < 1e-9, "v = {v}: {name} = {z} after 30 s");
            }
            for rate in [s.v1f, s.v1r, s.v2, s.w2] {
                assert!(rate.abs() < 1e-9);
            }
        }
    }

    #[test]
    fn zero_road_and_force_stay_at_zero() {
        let p = TrolleybusParams::default();
        let road = smooth();
        let mut s = TrolleybusState::initial(&p);
        run(&p, &road, &mut s, 20.0, 0.0, 5.0);
        assert_eq!(s.to_array()[1..], [0.0; 8]);
        let o = outputs(&p, &road, &s, 20.0, 0.0);
        assert_eq!((o.z_base, o.v_base, o.a_base, o.a2), (0.0, 0.0, 0.0, 0.0));
    }

    /// Static deflection under F = 1000 N at Lcc = 0.027 m, by hand: the body balance
    /// Ff + Fr = F and Lf·Ff − Lr·Fr = Lcc·F give Ff = F·(Lr + Lcc)/L = 371.1667 N and
    /// Fr = F·(Lf − Lcc)/L = 628.8333 N (L = 6 m). Tyres: z1f = Ff/k1f = 0.18558 mm,
    /// z1r = Fr/k1r = 0.31442 mm; springs: z2f = z1f + Ff/k2f = 1.73211 mm,
    /// z2r = z1r + Fr/k2r = 2.93456 mm; so β2 = (z2f − z2r)/L = −0.200407 mrad and
    /// z2 = (Lr·z2f + Lf·z2r)/L = 2.493659 mm, z_base = z2 + Lcc·β2 = 2.488248 mm.
    #[test]
    fn constant_force_gives_the_static_deflection() {
        let p = TrolleybusParams::default();
        let road = smooth();
        let f = 1000.0;
        let want = [
            ("z1f", 1.855_833_333_333e-4),
            ("z1r", 3.144_166_666_667e-4),
            ("z2", 2.493_659_259_259e-3),
            ("beta2", -2.004_074_074_074e-4),
        ];
        let mut s = TrolleybusState::initial(&p);
        run(&p, &road, &mut s, 20.0, f, 40.0);
        for ((name, want), got) in want.iter().zip([s.z1f, s.z1r, s.z2, s.beta2]) {
            assert!((got / want - 1.0).abs() < 1e-7, "{name}: {got} vs {want}");
        }
        let o = outputs(&p, &road, &s, 20.0, f);
        assert!((o.z_base / 2.488_248_259_259e-3 - 1.0).abs() < 1e-7, "{}", o.z_base);
        // And the hand-computed state is an equilibrium: every rate but dx/dt vanishes.
        let eq = TrolleybusState {
            z1f: want[0].1,
            z1r: want[1].1,
            z2: want[2].1,
            beta2: want[3].1,
            ..TrolleybusState::default()
        };
        let d = derivatives(&p, &road, &eq, 20.0, f);
        assert_eq!(d[0], 20.0);
        for (i, r) in d.iter().enumerate().skip(1) {
            assert!(r.abs() < 1e-9, "rate {i} = {r}");
        }
    }

    #[test]
    fn without_suspension_only_x_moves() {
        let p = TrolleybusParams { suspension: false, x0: 3.25, ..TrolleybusParams::default() };
        let road =
            Road::new(&RoadParams { kind: RoadKind::Step, ..RoadParams::default() }).unwrap();
        let mut s = TrolleybusState::initial(&p);
        let (v, h) = (20.0, 1e-3);
        for n in 1..=10_000 {
            step(&p, &road, &mut ShiftCache::default(), &mut s, v, 500.0, h, 1e-4).unwrap();
            // x0 + v·t exactly, to the rounding of x itself.
            let want = 3.25 + v * (n as f64 * h);
            assert!((s.x - want).abs() <= 2.0 * f64::EPSILON * want, "{n}: {} vs {want}", s.x);
        }
        assert_eq!(s.to_array()[1..], [0.0; 8]);
        let o = outputs(&p, &road, &s, v, 500.0);
        assert_eq!(
            (o.z_base, o.v_base, o.a_base, o.a2, o.z2, o.z1f, o.z1r),
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        );
        assert_eq!(o.z0f, 0.05, "the road itself is still reported");
        assert_eq!(
            derivatives(&p, &road, &s, v, 500.0),
            [v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        );
    }

    #[test]
    fn x_is_exact_with_suspension_and_any_multiple_step_is_bit_identical() {
        let p = TrolleybusParams::default();
        let road =
            Road::new(&RoadParams { kind: RoadKind::Random, ..RoadParams::default() }).unwrap();
        let (mut a, mut b) = (TrolleybusState::initial(&p), TrolleybusState::initial(&p));
        // b's cache is reused across its steps, and across a speed change and back; a's is new
        // every step: the shift is a pure function of (d, lag).
        let mut shifts = ShiftCache::default();
        for k in 0..200 {
            step(&p, &road, &mut ShiftCache::default(), &mut a, 14.0, 300.0, 1e-2, 1e-4).unwrap();
            for _ in 0..10 {
                step(&p, &road, &mut shifts, &mut b, 14.0, 300.0, 1e-3, 1e-4).unwrap();
            }
            if k == 100 {
                let mut c = b;
                step(&p, &road, &mut shifts, &mut c, 9.0, 300.0, 1e-3, 1e-4).unwrap();
            }
        }
        assert_eq!(a, b);
        assert!((a.x - 28.0).abs() <= 28.0 * f64::EPSILON, "{}", a.x);
        assert!(a.z2.abs() > 1e-5, "the random road moved the body");
    }

    #[test]
    fn road_inputs_are_at_the_axles_with_rates_v_times_slope() {
        let p = TrolleybusParams::default();
        let road =
            Road::new(&RoadParams { kind: RoadKind::Bumps, ..RoadParams::default() }).unwrap();
        // Head at 1.1 m: front tyre at 10.5 m (middle of the first up-ramp), rear at 4.5 m.
        let s = TrolleybusState { x: 1.1, ..TrolleybusState::default() };
        let o = outputs(&p, &road, &s, 10.0, 0.0);
        assert!((o.z0f - 0.025).abs() < 1e-12 && o.z0r == 0.0);
        // The front tyre alone is driven: ż0f = v·0.05 = 0.5 m/s through b1f.
        let d = derivatives(&p, &road, &s, 10.0, 0.0);
        assert!((d[2] - (1800.0 * 0.5 + 2e6 * 0.025) / 760.0).abs() < 1e-9);
        assert_eq!(d[4], 0.0);
        // 6 m later the rear tyre sits where the front one was.
        let s = TrolleybusState { x: 7.1, ..s };
        assert!((outputs(&p, &road, &s, 10.0, 0.0).z0r - 0.025).abs() < 1e-12);
    }

    #[test]
    fn road_indicators_change_sign_at_the_corners_under_each_tyre() {
        let p = TrolleybusParams::default();
        let road =
            Road::new(&RoadParams { kind: RoadKind::Bumps, ..RoadParams::default() }).unwrap();
        let inf = f64::INFINITY;
        // Head at 0: front tyre at 9.4 m before the first bump (10 m), rear at 3.4 m.
        let st = road_stretches(&p, &road, 0.0, 20.0);
        assert_eq!(st, [(-inf, 10.0), (-inf, 10.0)]);
        let before = road_indicators(&p, &st, 0.0);
        assert!((before[0] + 0.6).abs() < 1e-12 && (before[2] + 6.6).abs() < 1e-12);
        assert_eq!((before[1], before[3]), (1.0, 1.0), "no corner behind: a positive constant");
        // Past 10 m the front tyre's indicator ahead is positive: the event; after the update
        // the tyre is on [10, 11) and all four are back on their inside sides.
        let after = road_indicators(&p, &st, 0.6 + 1e-9);
        assert!(after[0] > 0.0 && after[2] < 0.0);
        // At the corner itself, moving forward: the stretch ahead; moving back: the one behind.
        let st = road_stretches(&p, &road, 0.6, 20.0);
        assert_eq!(st[0], (10.0, 11.0));
        assert_eq!(road_stretches(&p, &road, 0.6, -20.0)[0], (-inf, 10.0));
        assert_eq!(road_stretches(&p, &road, 1.6, -20.0)[0], (10.0, 11.0));
        let z = road_indicators(&p, &st, 0.6 + 0.5);
        assert!(z[0] < 0.0 && z[1] > 0.0 && z[2] < 0.0 && z[3] > 0.0, "{z:?}");
        // Without suspension the road is not felt: constants, no events.
        let off = TrolleybusParams { suspension: false, ..p };
        assert_eq!(road_indicators(&off, &st, 0.6 + 0.5), [-1.0, 1.0, -1.0, 1.0]);
    }

    #[test]
    fn validation_names_the_variable() {
        let bad = |p: TrolleybusParams| p.validate().unwrap_err().message;
        let d = TrolleybusParams::default();
        assert_eq!(
            bad(TrolleybusParams { m2: 0.0, ..d.clone() }),
            "m2 = 0: must be finite and > 0"
        );
        assert_eq!(
            bad(TrolleybusParams { b2r: -1.0, ..d.clone() }),
            "b2r = -1: must be finite and >= 0"
        );
        assert_eq!(
            bad(TrolleybusParams { x0: f64::INFINITY, ..d.clone() }),
            "x0 = inf: must be finite"
        );
        assert!(d.validate().is_ok());
        assert!(
            (d.body_inertia() - 1.15e4 * (3.8f64.powi(3) + 2.2f64.powi(3)) / 18.0).abs() < 1e-9
        );
    }
}
