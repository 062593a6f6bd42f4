//! The plant of the practical design (thesis 5.3.4, 6.3.4): the pantograph of `actccs-model`
//! linearized numerically about its mid-span operating point.
//!
//! * Force mode (head in contact): F_applied is the catenary's contact law
//!   ([`catenary::contact_forces`], bilateral for the linearization: in contact the unilateral law
//!   is the same) with the wire at mid-span, Z_wire = Zc(L/2), stiffness K_wire (default k_mean)
//!   and damping c_w; output F_contact.
//! * Position mode (head out of contact, thesis 6.3): no wire force; the wire is still reported
//!   present (a planned de-wirement under the wire), so F_static and Zsg are the mid-span ones;
//!   output z_head.
//!
//! States [z3, ż3, z4, ż4] (§4.3), input F_act; A, B and C by central differences of
//! [`pantograph::derivatives`] and of the output.

use actccs_model::catenary::{
    self, ContactModel, ContactParams, FreeWire, Line, SpanParams, WirePoint,
};
use actccs_model::pantograph::{
    self, Derived, PantographInputs, PantographParams, PantographState,
};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::lti::Ss;

/// Which loop: contact force (§6.2 mode 1) or head position (modes 2, 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    Force,
    Position,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Force => "force",
            Mode::Position => "position",
        }
    }
}

/// Everything the operating point and the linearization depend on.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantSpec {
    pub mode: Mode,
    pub pantograph: PantographParams,
    pub span: SpanParams,
    /// H_cw of the contact (keep equal to the pantograph's).
    pub h_cw: f64,
    /// Wire stiffness at the operating point (N/m); default k_mean = (k_min + k_max)/2.
    pub k_wire: f64,
    /// Contact damping (N·s/m, E7); force mode only.
    pub c_w: f64,
    /// Force mode: the actuator force at the operating point (N); 0 = the passive static point.
    pub f_act0: f64,
    /// Position mode: the held head position z_head (m, §4.3 coordinate); None = the mid-span
    /// static contact point (the head just released from the wire).
    pub z_head0: Option<f64>,
}

impl PlantSpec {
    /// The defaults' plant: docs/model.md's pantograph §4.1 (b3 = 432000 N·s/m, E24) and the
    /// Catenary's c_w (0, E24), span §3.5, K_wire = k_mean, passive. `--set b3=`, `--set c_w=`
    /// move them; [`PlantSpec::e8`] is the plant §6.3's gains were first derived on.
    pub fn new(mode: Mode) -> PlantSpec {
        let span = SpanParams::default();
        PlantSpec {
            mode,
            pantograph: PantographParams::default(),
            span,
            h_cw: ContactParams::default().h_cw,
            k_wire: k_mean(&span),
            c_w: ContactParams::default().c_w,
            f_act0: 0.0,
            z_head0: None,
        }
    }

    /// E8's plant, the defaults before E24: Table 3.2.2's b3 and E7's c_w (docs/model.md E8's
    /// margins and its tests; `actccs design --set b3=150 --set c_w=120`).
    pub fn e8(mode: Mode) -> PlantSpec {
        let mut spec = PlantSpec::new(mode);
        spec.pantograph.b3 = E8_B3;
        spec.c_w = E8_C_W;
        spec
    }
}

/// E8's boom damper, Table 3.2.2's b3 (N·s/m): the Pantograph's default before E24.
pub const E8_B3: f64 = 150.0;
/// E8's contact damping, E7's c_w (N·s/m): the Catenary's default before E24.
pub const E8_C_W: f64 = 120.0;

/// (k_min + k_max)/2 of a span, k_min as rigid hardware makes it (§3.1).
pub fn k_mean(span: &SpanParams) -> f64 {
    0.5 * (span.effective_k_min() + span.k_max)
}

/// The operating point of the linearization.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OperatingPoint {
    pub z3: f64,
    pub z4: f64,
    pub f_act: f64,
    pub f_static: f64,
    /// Contact force at the point (0 in position mode).
    pub f_contact: f64,
    pub z_wire: f64,
    pub k_wire: f64,
    pub c_w: f64,
    pub h_head: f64,
    pub theta_deg: f64,
}

/// The linearized plant F_act → F_contact (force) or F_act → z_head (position).
#[derive(Debug, Clone)]
pub struct Plant {
    pub spec: PlantSpec,
    pub op: OperatingPoint,
    pub ss: Ss,
}

/// The nonlinear model at the operating inputs: f(x, u) and y(x).
struct Model {
    p: PantographParams,
    d: Derived,
    base: PantographInputs,
    wire: FreeWire,
    f_static: f64,
    mode: Mode,
}

impl Model {
    fn f_applied(&self, x: &[f64; 4]) -> f64 {
        match self.mode {
            Mode::Force => {
                catenary::contact_forces(
                    ContactModel::Normal,
                    &self.wire,
                    self.f_static,
                    x[2],
                    x[3],
                )
                .f_applied
            }
            Mode::Position => 0.0,
        }
    }

    fn rhs(&self, x: &[f64; 4], f_act: f64) -> [f64; 4] {
        let u = PantographInputs { f_applied: self.f_applied(x), f_act, ..self.base };
        let s = PantographState { z3: x[0], v3: x[1], z4: x[2], v4: x[3] };
        pantograph::derivatives(&self.p, &self.d, &u, &s)
    }

    fn output(&self, x: &[f64; 4]) -> f64 {
        match self.mode {
            Mode::Force => {
                catenary::contact_forces(
                    ContactModel::Hybrid,
                    &self.wire,
                    self.f_static,
                    x[2],
                    x[3],
                )
                .f_contact
            }
            Mode::Position => x[2],
        }
    }
}

fn model(spec: &PlantSpec) -> Result<(Model, WirePoint), String> {
    spec.pantograph.validate().map_err(|e| e.message)?;
    let line = Line::uniform(spec.span).map_err(|e| e.message)?;
    let mid = line.wire_at(0.5 * spec.span.span_length);
    if !(spec.k_wire > 0.0 && spec.k_wire.is_finite()) {
        return Err(format!("K_wire = {}: must be finite and > 0", spec.k_wire));
    }
    if !(spec.c_w >= 0.0 && spec.c_w.is_finite()) {
        return Err(format!("c_w = {}: must be finite and >= 0", spec.c_w));
    }
    let point = WirePoint { kc: spec.k_wire, slope: 0.0, ..mid };
    let contact = ContactParams {
        c_w: spec.c_w,
        h_cw: spec.h_cw,
        model: ContactModel::Hybrid,
        ..ContactParams::default()
    };
    let wire = catenary::free_wire(&point, &contact, 0.0);
    let d = spec.pantograph.derived();
    let base = PantographInputs {
        f_applied: 0.0,
        h_wire: wire.h_wire,
        z_wire: wire.z_wire,
        k_wire: wire.k_wire,
        v_wire: 0.0,
        f_act: spec.f_act0,
        ..PantographInputs::default()
    };
    let f_static = pantograph::f_static(&d, wire.k_wire);
    Ok((Model { p: spec.pantograph, d, base, wire, f_static, mode: spec.mode }, point))
}

/// Position mode: (z3, F_act) with ż = 0 at the given z4 (Newton on the two accelerations).
fn held_equilibrium(m: &Model, z4: f64) -> Result<(f64, f64), String> {
    let (mut z3, mut f) = (z4, 0.0);
    let res = |z3: f64, f: f64| {
        let r = m.rhs(&[z3, 0.0, z4, 0.0], f);
        [r[1], r[3]]
    };
    for _ in 0..50 {
        let r = res(z3, f);
        let (hz, hf) = (1e-6, 1e-3);
        let rz = res(z3 + hz, f);
        let rzm = res(z3 - hz, f);
        let rf = res(z3, f + hf);
        let rfm = res(z3, f - hf);
        let j = [
            [(rz[0] - rzm[0]) / (2.0 * hz), (rf[0] - rfm[0]) / (2.0 * hf)],
            [(rz[1] - rzm[1]) / (2.0 * hz), (rf[1] - rfm[1]) / (2.0 * hf)],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det.abs() < 1e-300 {
            break;
        }
        let dz = (r[0] * j[1][1] - j[0][1] * r[1]) / det;
        let df = (j[0][0] * r[1] - j[1][0] * r[0]) / det;
        z3 -= dz;
        f -= df;
        if dz.abs() < 1e-13 && df.abs() < 1e-9 {
            return Ok((z3, f));
        }
    }
    Err(format!("position mode: no equilibrium found with the head held at z_head = {z4} m"))
}

/// The operating point and the numerical linearization of `spec`.
pub fn linearize(spec: &PlantSpec) -> Result<Plant, String> {
    let (mut m, _) = model(spec)?;
    // The mid-span static point (§4.4): passive, or with F_act0 in force mode.
    let st = pantograph::static_equilibrium(&m.p, &m.d, &m.base).map_err(|e| e.message)?;
    let (x0, f0) = match spec.mode {
        Mode::Force => ([st.z3, 0.0, st.z4, 0.0], spec.f_act0),
        Mode::Position => {
            let z4 = spec.z_head0.unwrap_or(st.z4);
            if !z4.is_finite() {
                return Err(format!("z_head0 = {z4}: must be finite"));
            }
            let (z3, f) = held_equilibrium(&m, z4)?;
            ([z3, 0.0, z4, 0.0], f)
        }
    };
    m.base.f_act = f0;
    let n = 4;
    let mut a = DMatrix::zeros(n, n);
    let mut c = DVector::zeros(n);
    for j in 0..n {
        let h = if j % 2 == 0 { 1e-6 } else { 1e-5 };
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (m.rhs(&xp, f0), m.rhs(&xm, f0));
        for i in 0..n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
        c[j] = (m.output(&xp) - m.output(&xm)) / (2.0 * h);
    }
    let hu = 1e-3 * f0.abs().max(1.0);
    let (fp, fm) = (m.rhs(&x0, f0 + hu), m.rhs(&x0, f0 - hu));
    let b = DVector::from_iterator(n, (0..n).map(|i| (fp[i] - fm[i]) / (2.0 * hu)));
    let s = PantographState { z3: x0[0], v3: 0.0, z4: x0[2], v4: 0.0 };
    let u = PantographInputs { f_applied: m.f_applied(&x0), f_act: f0, ..m.base };
    let k = pantograph::kinematics(&m.p, &m.d, &u, &s);
    let residual = m.rhs(&x0, f0);
    if residual.iter().any(|r| r.abs() > 1e-6) {
        return Err(format!("the operating point is not an equilibrium: ẋ = {residual:?}"));
    }
    let op = OperatingPoint {
        z3: x0[0],
        z4: x0[2],
        f_act: f0,
        f_static: m.f_static,
        f_contact: match spec.mode {
            Mode::Force => m.output(&x0),
            Mode::Position => 0.0,
        },
        z_wire: m.wire.z_wire,
        k_wire: m.wire.k_wire,
        c_w: if spec.mode == Mode::Force { spec.c_w } else { 0.0 },
        h_head: k.h_head,
        theta_deg: k.theta.to_degrees(),
    };
    Ok(Plant { spec: spec.clone(), op, ss: Ss { a, b, c, d: 0.0 } })
}

/// The same plant written out by hand from docs/model.md §4.3 (for the tests): the state matrix with
/// cos θ at the operating point, plus the θ-dependence of the boom equation, which at rest is
/// ∂z̈3/∂z4 += 3·F_act·(d_ap/L_pb)·sin θ/(cos θ·L_pb·m3) (zero at the passive point, F_act = 0).
pub fn analytic(spec: &PlantSpec, op: &OperatingPoint) -> Ss {
    let p = &spec.pantograph;
    let d = p.derived();
    let th = op.theta_deg.to_radians();
    let (c, s) = (th.cos(), th.sin());
    let c2 = c * c;
    let r = p.d_ap / p.l_pb;
    let (kw, cw) = match spec.mode {
        Mode::Force => (spec.k_wire, spec.c_w),
        Mode::Position => (0.0, 0.0),
    };
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0,
            1.0,
            0.0,
            0.0,
            -c2 * (d.k3eq + 3.0 * p.k4) / p.m3,
            -c2 * (d.b3eq + 3.0 * p.b4) / p.m3,
            c2 * 3.0 * p.k4 / p.m3 + 3.0 * op.f_act * r * s / (c * p.l_pb * p.m3),
            c2 * 3.0 * p.b4 / p.m3,
            0.0,
            0.0,
            0.0,
            1.0,
            p.k4 / p.m4,
            p.b4 / p.m4,
            -(p.k4 + kw) / p.m4,
            -(p.b4 + cw) / p.m4,
        ],
    );
    let b = DVector::from_vec(vec![0.0, 3.0 * r * c / p.m3, 0.0, 0.0]);
    let cvec = match spec.mode {
        Mode::Force => DVector::from_vec(vec![0.0, 0.0, kw, cw]),
        Mode::Position => DVector::from_vec(vec![0.0, 0.0, 1.0, 0.0]),
    };
    Ss { a, b, c: cvec, d: 0.0 }
}
