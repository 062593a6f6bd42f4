//! Measurements from a run's recorded series (at the communication step): the peaks of the
//! thesis's vehicle tables, the bounces of the hybrid contact, the de-/re-wiring timeline and
//! the actuator's duty. (The parameters a scenario gives its instances: src/instance_params.rs.)

use actccs_model::trolleybus::TrolleybusParams;

use crate::observer::signals::Var;
use crate::observer::standard::{catenary, controller, pantograph, trolleybus};
use crate::observer::statistics::{Sample, Statistics, StatsConfig, Summary};
use crate::run::Recorded;

/// A recorded column, or an error naming it.
pub fn col(rec: &Recorded, var: Var) -> Result<&[f64], String> {
    rec.signal(var).ok_or_else(|| format!("the run did not record {var}"))
}

/// Central differences (one-sided at the ends) of `y` sampled every `h`.
pub fn derivative(y: &[f64], h: f64) -> Vec<f64> {
    let n = y.len();
    (0..n)
        .map(|i| match (i, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (y[1] - y[0]) / h,
            (i, n) if i == n - 1 => (y[i] - y[i - 1]) / h,
            (i, _) => (y[i + 1] - y[i - 1]) / (2.0 * h),
        })
        .collect()
}

fn step_of(rec: &Recorded) -> f64 {
    if rec.time.len() > 1 {
        rec.time[1] - rec.time[0]
    } else {
        1e-3
    }
}

/// (max, min) of `y` over the index range.
fn extremes(y: &[f64], r: std::ops::Range<usize>) -> (f64, f64) {
    y[r].iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &v| (a.max(v), b.min(v)))
}

/// (max, min) of displacement, velocity and acceleration over one phase.
#[derive(Debug, Clone, Copy, Default)]
pub struct PhasePeaks {
    pub disp: (f64, f64),
    pub vel: (f64, f64),
    pub acc: (f64, f64),
    /// The lowest displacement after the phase's highest one (the trough after the peak).
    pub trough: f64,
}

/// One mass of Table 3.3.2/3.3.3.
#[derive(Debug, Clone, Copy, Default)]
pub struct MassPeaks {
    /// From the front tyre's hit to the rear tyre's.
    pub before: PhasePeaks,
    /// From the rear tyre's hit to the end (step) or to the front tyre's next hit (bumps).
    pub after: PhasePeaks,
    /// Time after the rear tyre's hit until the displacement stays within the band around its
    /// final value (s); `settled` false: it never did before the phase ended (a lower bound).
    pub settle: f64,
    pub settled: bool,
}

/// The vehicle's response to a road event (Tables 3.3.2, 3.3.3).
#[derive(Debug, Clone, Copy, Default)]
pub struct VehiclePeaks {
    pub t_front: f64,
    pub t_rear: f64,
    pub t_end: f64,
    pub m1f: MassPeaks,
    pub m1r: MassPeaks,
    pub m2: MassPeaks,
}

/// Peaks of the axles and the body over the first road event of a trolleybus run. Axle
/// velocities are central differences of the recorded displacements; axle accelerations come
/// from the force balance of docs/model.md §5.2 with those (so the tyre's jump at a step is exact);
/// the body's acceleration is the recorded a2. `road_rate_zero`: the road has no rate (a step,
/// §5.3), else the road rate is the difference of z0. `final_value`: where the displacements
/// settle (the step height, or 0 after a bump); `band` the settling band (m).
pub fn vehicle_peaks(
    rec: &Recorded,
    p: &TrolleybusParams,
    road_rate_zero: bool,
    final_value: f64,
    band: f64,
) -> Result<VehiclePeaks, String> {
    let h = step_of(rec);
    let t = &rec.time;
    let (z0f, z0r) = (col(rec, trolleybus::Z0F)?, col(rec, trolleybus::Z0R)?);
    let (z1f, z1r, z2, beta, a2) = (
        col(rec, trolleybus::Z1F)?,
        col(rec, trolleybus::Z1R)?,
        col(rec, trolleybus::Z2)?,
        col(rec, trolleybus::BETA2)?,
        col(rec, trolleybus::A2)?,
    );
    let n = t.len();
    let off = |y: f64| y.abs() > 1e-12;
    let i_front = (0..n).find(|&i| off(z0f[i])).ok_or("the front tyre never met the road event")?;
    let i_rear = (0..n).find(|&i| off(z0r[i])).ok_or("the rear tyre never met the road event")?;
    // A next event under the front tyre (bumps): z0f back to 0, then off again.
    let back = (i_front..n).find(|&i| !off(z0f[i]));
    let i_next = back.and_then(|b| (b..n).find(|&i| off(z0f[i]))).unwrap_or(n);
    if i_rear >= i_next {
        return Err(
            "the next bump reaches the front tyre before the first reaches the rear one".into()
        );
    }
    let v1f = derivative(z1f, h);
    let v1r = derivative(z1r, h);
    let v2 = derivative(z2, h);
    let vb = derivative(beta, h);
    let (v0f, v0r) = if road_rate_zero {
        (vec![0.0; n], vec![0.0; n])
    } else {
        (derivative(z0f, h), derivative(z0r, h))
    };
    let a1f: Vec<f64> = (0..n)
        .map(|i| {
            let (z2f, v2f) = (z2[i] + p.lf * beta[i], v2[i] + p.lf * vb[i]);
            let ff = p.b2f * (v2f - v1f[i]) + p.k2f * (z2f - z1f[i]);
            (ff - p.b1f * (v1f[i] - v0f[i]) - p.k1f * (z1f[i] - z0f[i])) / p.m1f
        })
        .collect();
    let a1r: Vec<f64> = (0..n)
        .map(|i| {
            let (z2r, v2r) = (z2[i] - p.lr * beta[i], v2[i] - p.lr * vb[i]);
            let fr = p.b2r * (v2r - v1r[i]) + p.k2r * (z2r - z1r[i]);
            (fr - p.b1r * (v1r[i] - v0r[i]) - p.k1r * (z1r[i] - z0r[i])) / p.m1r
        })
        .collect();
    let mass = |z: &[f64], v: &[f64], a: &[f64]| {
        let phase = |r: std::ops::Range<usize>| {
            let peak = r.clone().fold(r.start, |best, i| if z[i] > z[best] { i } else { best });
            PhasePeaks {
                disp: extremes(z, r.clone()),
                vel: extremes(v, r.clone()),
                acc: extremes(a, r.clone()),
                trough: extremes(z, peak..r.end).1,
            }
        };
        let last_out = (i_rear..i_next).rev().find(|&i| (z[i] - final_value).abs() > band);
        let (settle, settled) = match last_out {
            None => (0.0, true),
            Some(i) if i + 1 < i_next => (t[i + 1] - t[i_rear], true),
            Some(_) => (t[i_next - 1] - t[i_rear], false),
        };
        MassPeaks { before: phase(i_front..i_rear), after: phase(i_rear..i_next), settle, settled }
    };
    Ok(VehiclePeaks {
        t_front: t[i_front],
        t_rear: t[i_rear],
        t_end: t[i_next - 1],
        m1f: mass(z1f, &v1f, &a1f),
        m1r: mass(z1r, &v1r, &a1r),
        m2: mass(z2, &v2, a2),
    })
}

/// The run summary's body-acceleration statistics (docs/model.md §7: a2 RMS, Wk-weighted RMS, MTVV)
/// for a run without catenary: the recorded a2 fed to the same [`Statistics`] a system run uses,
/// with the wire taken as present everywhere.
pub fn a2_summary(rec: &Recorded, stats_from: f64) -> Result<Summary, String> {
    let a2 = col(rec, trolleybus::A2)?;
    let mut st = Statistics::new(StatsConfig { stats_from, step: step_of(rec) });
    for (i, &t) in rec.time.iter().enumerate() {
        st.push(&Sample {
            t,
            wire_present: true,
            contact: true,
            a2: Some(a2[i]),
            ..Default::default()
        });
    }
    Ok(st.summary())
}

/// Indices of the statistics window: t ≥ stats_from, wire present (when recorded) and, when the
/// controller's mode is recorded, not a planned de-wirement (mode 2 or 3), as in §7.
pub fn window(rec: &Recorded, stats_from: f64) -> Vec<usize> {
    let wire = rec.signal(catenary::WIRE_PRESENT);
    let mode = rec.signal(controller::MODE);
    (0..rec.time.len())
        .filter(|&i| rec.time[i] >= stats_from - 1e-9)
        .filter(|&i| wire.is_none_or(|w| w[i] != 0.0))
        .filter(|&i| mode.is_none_or(|m| !(m[i] == 2.0 || m[i] == 3.0)))
        .collect()
}

/// (max, min) of a column over the given indices.
pub fn range_over(rec: &Recorded, name: Var, idx: &[usize]) -> Result<(f64, f64), String> {
    let y = col(rec, name)?;
    if idx.is_empty() {
        return Err(format!("no samples for {name}"));
    }
    Ok(idx.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &i| (a.max(y[i]), b.min(y[i]))))
}

/// One free flight of the head (contact → no contact → contact), with the wire present.
#[derive(Debug, Clone, Copy)]
pub struct Flight {
    pub t_sep: f64,
    /// Position within its span (m).
    pub s_sep: f64,
    /// v_head − v_wire at the first sample without contact (m/s; < 0: the head falls away).
    pub v_rel_sep: f64,
    /// First sample in contact again.
    pub t_imp: f64,
    pub s_imp: f64,
    /// v_head − v_wire at the last sample of the flight (m/s; > 0: closing).
    pub v_rel_imp: f64,
    /// Wire stiffness and vertical speed v·Zc' of the wire point at the impact.
    pub k_imp: f64,
    pub v_wire_imp: f64,
    pub flight: f64,
    /// Contact after the impact until the next separation (None: to the end of the run).
    pub contact: Option<f64>,
    /// Largest contact force over the first `rebound_window` s after the impact (N).
    pub impact_force: f64,
    /// −min(v_head − v_wire) over the first `rebound_window` s of contact divided by the impact
    /// speed: the rebound the contact gives (0: the head never moves back from the wire).
    pub rebound: f64,
}

/// The flights that start at t ≥ `t_from` and end (re-impact) in the run. `span`: span length
/// for the position within the span; `rebound_window`: s after impact for rebound and force.
pub fn flights(
    rec: &Recorded,
    t_from: f64,
    span: f64,
    rebound_window: f64,
) -> Result<Vec<Flight>, String> {
    let t = &rec.time;
    let (x, c, f) =
        (col(rec, trolleybus::X)?, col(rec, catenary::CONTACT)?, col(rec, catenary::F_CONTACT)?);
    let (vh, vw, k) =
        (col(rec, pantograph::V_HEAD)?, col(rec, catenary::V_WIRE)?, col(rec, catenary::K_WIRE)?);
    let wire = col(rec, catenary::WIRE_PRESENT)?;
    let n = t.len();
    let in_contact = |i: usize| c[i] != 0.0;
    let mut out: Vec<Flight> = Vec::new();
    let mut i = 1;
    while i < n {
        if t[i] >= t_from && in_contact(i - 1) && !in_contact(i) && wire[i] != 0.0 {
            let sep = i;
            let Some(imp) = (sep..n).find(|&j| in_contact(j)) else { break };
            if (sep..imp).any(|j| wire[j] == 0.0) {
                i = imp;
                continue;
            }
            let next_sep = (imp + 1..n).find(|&j| !in_contact(j));
            let end = (imp..n)
                .take_while(|&j| t[j] <= t[imp] + rebound_window + 1e-9)
                .last()
                .unwrap_or(imp);
            let v_imp = vh[imp - 1] - vw[imp - 1];
            let min_rel = (imp..=end).map(|j| vh[j] - vw[j]).fold(f64::INFINITY, f64::min);
            out.push(Flight {
                t_sep: t[sep],
                s_sep: x[sep].rem_euclid(span),
                v_rel_sep: vh[sep] - vw[sep],
                t_imp: t[imp],
                s_imp: x[imp].rem_euclid(span),
                v_rel_imp: v_imp,
                k_imp: k[imp],
                v_wire_imp: vw[imp],
                flight: t[imp] - t[sep],
                contact: next_sep.map(|j| t[j] - t[imp]),
                impact_force: (imp..=end).map(|j| f[j]).fold(0.0, f64::max),
                rebound: if v_imp > 0.0 { (-min_rel).max(0.0) / v_imp } else { 0.0 },
            });
            i = imp + 1;
        } else {
            i += 1;
        }
    }
    Ok(out)
}

/// The planned de-/re-wiring as it happened (docs/model.md §6.2, thesis Fig. 6.2.2): times from the
/// recorded controller mode, demand, head and wire.
#[derive(Debug, Clone, Copy, Default)]
pub struct DewireTimeline {
    /// First sample in mode 2 (the trigger).
    pub t_start: f64,
    /// z_head at the trigger (m).
    pub z_start: f64,
    /// First sample where z_demand ≤ −D_de (the ramp done).
    pub t_demand_at_dde: Option<f64>,
    /// First sample where the head has covered 90 % of its way from z_start to −D_de.
    pub t_head_90: Option<f64>,
    /// Lowest z_head of the event (m) and the lowest head height below the support level.
    pub z_min: f64,
    pub depth_below_support: f64,
    /// The wire-free stretch (first sample without wire, first sample with wire again).
    pub t_gap_start: Option<f64>,
    pub t_gap_end: Option<f64>,
    /// H_cw − h_head when the wire ends, and its smallest value over the wire-free stretch (m).
    pub clearance_at_gap_start: Option<f64>,
    pub clearance_min_in_gap: Option<f64>,
    /// First sample in mode 3 (raising), first sample back in mode 1.
    pub t_raise: Option<f64>,
    pub t_mode1: Option<f64>,
    /// Mean F_act while the wire is absent (the holding force, N).
    pub f_hold: Option<f64>,
    /// Largest head speeds down (< 0) and up (> 0) while lowering/raising (mode 2 or 3), m/s.
    pub v_head_down: f64,
    pub v_head_up: f64,
    /// Largest |dF_act/dt| over mode 2/3 samples (N/s).
    pub df_dt_max: f64,
}

/// Reads the timeline of the first planned de-wirement in the run.
pub fn dewire_timeline(rec: &Recorded, d_de: f64, h_cw: f64) -> Result<DewireTimeline, String> {
    let t = &rec.time;
    let h = step_of(rec);
    let (mode, zd, zh) = (
        col(rec, controller::MODE)?,
        col(rec, controller::Z_DEMAND)?,
        col(rec, pantograph::Z_HEAD)?,
    );
    let (wire, hh, fa, vh) = (
        col(rec, catenary::WIRE_PRESENT)?,
        col(rec, pantograph::H_HEAD)?,
        col(rec, controller::F_ACT)?,
        col(rec, pantograph::V_HEAD)?,
    );
    let n = t.len();
    let i0 =
        (0..n).find(|&i| mode[i] == 2.0).ok_or("no planned de-wirement (mode 2) in the run")?;
    let i_end = (i0..n).find(|&i| mode[i] != 2.0 && mode[i] != 3.0).unwrap_or(n);
    let z_start = zh[i0];
    let target = z_start + 0.9 * (-d_de - z_start);
    let gap_start = (i0..n).find(|&i| wire[i] == 0.0);
    let gap_end = gap_start.and_then(|g| (g..n).find(|&i| wire[i] != 0.0));
    let gap_range = gap_start.map(|g| g..gap_end.unwrap_or(n));
    let z_min = zh[i0..i_end].iter().copied().fold(f64::INFINITY, f64::min);
    let h_min = hh[i0..i_end].iter().copied().fold(f64::INFINITY, f64::min);
    let mut df_dt_max: f64 = 0.0;
    for i in (i0 + 1)..i_end {
        df_dt_max = df_dt_max.max(((fa[i] - fa[i - 1]) / h).abs());
    }
    let active = i0..i_end;
    Ok(DewireTimeline {
        t_start: t[i0],
        z_start,
        t_demand_at_dde: (i0..i_end).find(|&i| zd[i] <= -d_de + 1e-9).map(|i| t[i]),
        t_head_90: (i0..i_end).find(|&i| zh[i] <= target).map(|i| t[i]),
        z_min,
        depth_below_support: h_cw - h_min,
        t_gap_start: gap_start.map(|i| t[i]),
        t_gap_end: gap_end.map(|i| t[i]),
        clearance_at_gap_start: gap_start.map(|i| h_cw - hh[i]),
        clearance_min_in_gap: gap_range
            .clone()
            .map(|r| r.map(|i| h_cw - hh[i]).fold(f64::INFINITY, f64::min)),
        t_raise: (i0..n).find(|&i| mode[i] == 3.0).map(|i| t[i]),
        t_mode1: (i0..n).find(|&i| mode[i] == 1.0).map(|i| t[i]),
        f_hold: gap_range.filter(|r| !r.is_empty()).map(|r| {
            let len = r.len() as f64;
            r.map(|i| fa[i]).sum::<f64>() / len
        }),
        v_head_down: vh[active.clone()].iter().copied().fold(0.0, f64::min),
        v_head_up: vh[active].iter().copied().fold(0.0, f64::max),
        df_dt_max,
    })
}

/// The actuator's duty over a set of samples (thesis 6.4, Tables 6.4.1–6.4.2).
#[derive(Debug, Clone, Copy, Default)]
pub struct Duty {
    pub f_max: f64,
    pub f_min: f64,
    pub f_rms: f64,
    /// max |ΔF_act/Δt| between consecutive samples of the set (N/s).
    pub df_dt_max: f64,
    pub v_head_max: f64,
    pub v_act_max: f64,
    /// Range of the actuator point's displacement z_boom·d_ap/L_pb (m).
    pub stroke_boom: f64,
    /// Range of ∫ v_act dt over the set (m).
    pub stroke_integral: f64,
    /// max |F_act·v_act| (W).
    pub power_max: f64,
    /// Range of z_head over the set (m): the head's travel.
    pub head_travel: f64,
}

/// The duty over the samples `idx` (increasing indices).
pub fn duty(rec: &Recorded, idx: &[usize], d_ap: f64, l_pb: f64) -> Result<Duty, String> {
    if idx.is_empty() {
        return Err("no samples for the actuator duty".into());
    }
    let (fa, va, vh, zb) = (
        col(rec, controller::F_ACT)?,
        col(rec, pantograph::V_ACT)?,
        col(rec, pantograph::V_HEAD)?,
        col(rec, pantograph::Z_BOOM)?,
    );
    let zh = col(rec, pantograph::Z_HEAD)?;
    let (zh_lo, zh_hi) = idx
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &i| (a.min(zh[i]), b.max(zh[i])));
    let t = &rec.time;
    let h = step_of(rec);
    let mut d = Duty { f_max: f64::NEG_INFINITY, f_min: f64::INFINITY, ..Default::default() };
    let (mut sq, mut s, mut s_lo, mut s_hi) = (0.0, 0.0, 0.0_f64, 0.0_f64);
    let (mut zb_lo, mut zb_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, &i) in idx.iter().enumerate() {
        d.f_max = d.f_max.max(fa[i]);
        d.f_min = d.f_min.min(fa[i]);
        sq += fa[i] * fa[i];
        d.v_head_max = d.v_head_max.max(vh[i].abs());
        d.v_act_max = d.v_act_max.max(va[i].abs());
        d.power_max = d.power_max.max((fa[i] * va[i]).abs());
        zb_lo = zb_lo.min(zb[i]);
        zb_hi = zb_hi.max(zb[i]);
        if k > 0 && idx[k - 1] + 1 == i {
            let dt = t[i] - t[i - 1];
            if dt > 0.0 {
                d.df_dt_max = d.df_dt_max.max(((fa[i] - fa[i - 1]) / dt).abs());
            }
            s += 0.5 * (va[i] + va[i - 1]) * dt;
        } else if k > 0 {
            s += va[i] * h;
        }
        s_lo = s_lo.min(s);
        s_hi = s_hi.max(s);
    }
    d.f_rms = (sq / idx.len() as f64).sqrt();
    d.stroke_boom = (zb_hi - zb_lo) * d_ap / l_pb;
    d.stroke_integral = s_hi - s_lo;
    d.head_travel = zh_hi - zh_lo;
    Ok(d)
}

/// Where within its span (s = x mod span, m, from the support behind the head) the contact
/// changes in a run's statistics window: the separations (contact → no contact, `onto` false)
/// or the re-contacts (`onto` true), at the first sample of the new state.
pub fn contact_changes(
    rec: &Recorded,
    stats_from: f64,
    span: f64,
    onto: bool,
) -> Result<Vec<f64>, String> {
    let (x, contact) = (col(rec, trolleybus::X)?, col(rec, catenary::CONTACT)?);
    let idx = window(rec, stats_from);
    Ok(idx
        .windows(2)
        .filter(|w| (contact[w[0]] != 0.0) != onto && (contact[w[1]] != 0.0) == onto)
        .map(|w| x[w[1]].rem_euclid(span))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(names: &[Var], t: Vec<f64>, cols: Vec<Vec<f64>>) -> Recorded {
        Recorded { names: names.iter().map(|s| s.to_string()).collect(), time: t, columns: cols }
    }

    #[test]
    fn derivative_of_a_parabola() {
        let h = 0.01;
        let y: Vec<f64> = (0..100).map(|i| (i as f64 * h).powi(2)).collect();
        let d = derivative(&y, h);
        for (i, v) in d.iter().enumerate().skip(1).take(97) {
            assert!((v - 2.0 * i as f64 * h).abs() < 1e-9);
        }
    }

    #[test]
    fn flights_are_found_with_their_speeds() {
        // 10 samples at 1 ms: contact, contact, flight (3 samples), contact ...
        let t: Vec<f64> = (0..10).map(|i| i as f64 * 1e-3).collect();
        let contact = vec![1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0];
        let vh = vec![0.0, 0.0, -0.2, 0.0, 0.3, 0.1, -0.05, 0.0, 0.0, 0.0];
        let r = rec(
            &[
                trolleybus::X,
                catenary::CONTACT,
                catenary::F_CONTACT,
                pantograph::V_HEAD,
                catenary::V_WIRE,
                catenary::K_WIRE,
                catenary::WIRE_PRESENT,
            ],
            t.clone(),
            vec![
                t.iter().map(|x| 20.0 * x).collect(),
                contact,
                vec![50.0; 10],
                vh,
                vec![0.0; 10],
                vec![3000.0; 10],
                vec![1.0; 10],
            ],
        );
        let f = flights(&r, 0.0, 30.0, 0.002).unwrap();
        assert_eq!(f.len(), 1);
        let f = f[0];
        assert!((f.t_sep - 0.002).abs() < 1e-12 && (f.t_imp - 0.005).abs() < 1e-12);
        assert!((f.flight - 0.003).abs() < 1e-12);
        assert!((f.v_rel_sep + 0.2).abs() < 1e-12 && (f.v_rel_imp - 0.3).abs() < 1e-12);
        assert!((f.contact.unwrap() - 0.003).abs() < 1e-12);
        assert!((f.rebound - 0.05 / 0.3).abs() < 1e-12);
    }

    #[test]
    fn duty_of_a_ramp() {
        let t: Vec<f64> = (0..5).map(|i| i as f64 * 0.1).collect();
        let r = rec(
            &[
                controller::F_ACT,
                pantograph::V_ACT,
                pantograph::V_HEAD,
                pantograph::Z_BOOM,
                pantograph::Z_HEAD,
            ],
            t,
            vec![
                vec![0.0, 10.0, 20.0, 10.0, -10.0],
                vec![1.0; 5],
                vec![0.5; 5],
                vec![0.0, 0.6, 1.2, 1.8, 2.4],
                vec![0.0, -0.1, 0.2, 0.0, 0.0],
            ],
        );
        let d = duty(&r, &[0, 1, 2, 3, 4], 0.5, 6.0).unwrap();
        assert_eq!((d.f_max, d.f_min), (20.0, -10.0));
        assert!((d.df_dt_max - 200.0).abs() < 1e-9);
        assert!((d.stroke_integral - 0.4).abs() < 1e-12);
        assert!((d.stroke_boom - 0.2).abs() < 1e-12);
        assert!((d.power_max - 20.0).abs() < 1e-12);
        assert!((d.head_travel - 0.3).abs() < 1e-12);
    }
}
