//! Loop analysis (margins, closed-loop poles, step metrics) and the thesis's gain procedure
//! (5.3.4, 6.3.4).

use actccs_model::controller::{transfer_function, Gains};
use serde::Serialize;

use super::lti::{tf_eval, Ss, C64};
use super::plant::Plant;

/// Lowest and highest frequency of the analysis grid (rad/s).
pub const W_MIN: f64 = 1e-2;
pub const W_MAX: f64 = 1e4;
const PER_DECADE: usize = 400;

/// C(s) of §6.1 as numerator/denominator (from the physics crate's `transfer_function`).
pub fn controller_tf(g: &Gains) -> (Vec<f64>, Vec<f64>) {
    transfer_function(g)
}

/// The measurement filter 1/(τ·s + 1) (τ ≤ 0: none).
pub fn filter_tf(tau: f64) -> (Vec<f64>, Vec<f64>) {
    if tau > 0.0 {
        (vec![1.0], vec![tau, 1.0])
    } else {
        (vec![1.0], vec![1.0])
    }
}

/// The loop: plant, controller gains and the feedback-path filter.
#[derive(Debug, Clone)]
pub struct Loop<'a> {
    pub plant: &'a Plant,
    pub gains: Gains,
    pub tau: f64,
}

impl Loop<'_> {
    /// L(jω) = C(jω)·G(jω)·H(jω).
    pub fn open(&self, w: f64) -> C64 {
        self.open_at(C64::new(0.0, w))
    }

    /// L(s) at any complex s.
    pub fn open_at(&self, s: C64) -> C64 {
        let (cn, cd) = controller_tf(&self.gains);
        let (hn, hd) = filter_tf(self.tau);
        tf_eval(&cn, &cd, s) * self.plant.ss.eval(s) * tf_eval(&hn, &hd, s)
    }

    /// The closed loop reference → plant output (F_contact or z_head).
    pub fn closed(&self) -> Result<Ss, String> {
        let (cn, cd) = controller_tf(&self.gains);
        let c = Ss::from_tf(&cn, &cd)?;
        let (hn, hd) = filter_tf(self.tau);
        let h = Ss::from_tf(&hn, &hd)?;
        Ss::feedback(&Ss::series(&c, &self.plant.ss), &h)
    }
}

/// One crossing of the open-loop locus.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    pub w: f64,
    /// Phase margin (deg) at a gain crossover, gain margin (dB) at a phase crossover.
    pub margin: f64,
}

/// Classical margins. Of several gain crossovers the headline is the highest one, the loop's
/// bandwidth crossover (the lightly damped boom mode adds crossings at a few rad/s where L is
/// near the *positive* real axis, |PM| ≈ 140–180°); of several phase crossovers, the GM nearest
/// 0 dB (smallest |GM|, as MATLAB's `margin`). A negative GM is a gain-reduction margin (the
/// loop goes unstable if the gain is lowered that much). PM is wrapped to (−180°, 180°].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margins {
    /// None: no phase crossover (infinite gain margin).
    pub gain_margin_db: Option<f64>,
    pub phase_crossover_rad_s: Option<f64>,
    /// None: |L| never crosses 1.
    pub phase_margin_deg: Option<f64>,
    pub crossover_rad_s: Option<f64>,
    pub gain_crossovers: Vec<Crossing>,
    pub phase_crossovers: Vec<Crossing>,
}

/// The analysis grid (log-spaced) plus points packed around each lightly damped plant mode.
pub fn grid(plant: &Plant) -> Vec<f64> {
    let decades = (W_MAX / W_MIN).log10();
    let n = (decades * PER_DECADE as f64) as usize;
    let mut w: Vec<f64> =
        (0..=n).map(|i| W_MIN * 10f64.powf(decades * i as f64 / n as f64)).collect();
    for p in plant.ss.poles() {
        if p.im > 0.0 {
            let width = p.re.abs().max(1e-6 * p.im);
            w.extend(
                (-60..=60)
                    .map(|k| p.im + 0.1 * k as f64 * width)
                    .filter(|&x| x > W_MIN && x < W_MAX),
            );
        }
    }
    w.sort_by(f64::total_cmp);
    w.dedup();
    w
}

fn wrap_deg(x: f64) -> f64 {
    let mut y = (x + 180.0).rem_euclid(360.0) - 180.0;
    if y <= -180.0 {
        y += 360.0;
    }
    y
}

/// Bisection in log ω for a sign change of `f` between `a` and `b`.
fn refine(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa0 = f(a);
    for _ in 0..80 {
        let m = (a * b).sqrt();
        if (f(m) > 0.0) == (fa0 > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    (a * b).sqrt()
}

/// Gain and phase margins of the loop over [`grid`].
pub fn margins(lp: &Loop) -> Margins {
    let w = grid(lp.plant);
    let l: Vec<C64> = w.iter().map(|&w| lp.open(w)).collect();
    let mag = |w: f64| lp.open(w).norm().ln();
    let imag = |w: f64| lp.open(w).im;
    let mut gain_crossovers = Vec::new();
    let mut phase_crossovers = Vec::new();
    for i in 1..w.len() {
        let (l0, l1) = (l[i - 1], l[i]);
        if (l0.norm() - 1.0).signum() != (l1.norm() - 1.0).signum() {
            let wc = refine(&mag, w[i - 1], w[i]);
            let pm = wrap_deg(180.0 + lp.open(wc).arg().to_degrees());
            gain_crossovers.push(Crossing { w: wc, margin: pm });
        }
        // The negative real axis: Im changes sign while Re < 0.
        if l0.im.signum() != l1.im.signum() && (l0.re < 0.0 || l1.re < 0.0) {
            let wp = refine(&imag, w[i - 1], w[i]);
            let lw = lp.open(wp);
            if lw.re < 0.0 {
                phase_crossovers.push(Crossing { w: wp, margin: -20.0 * lw.norm().log10() });
            }
        }
    }
    let pm = gain_crossovers.last().copied();
    let gm =
        phase_crossovers.iter().copied().min_by(|a, b| a.margin.abs().total_cmp(&b.margin.abs()));
    Margins {
        gain_margin_db: gm.map(|c| c.margin),
        phase_crossover_rad_s: gm.map(|c| c.w),
        phase_margin_deg: pm.map(|c| c.margin),
        crossover_rad_s: pm.map(|c| c.w),
        gain_crossovers,
        phase_crossovers,
    }
}

/// Step-response figures of the closed loop (unit step in the reference).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepMetrics {
    /// 10–90 % of the final value (s).
    pub rise_time_s: Option<f64>,
    /// Last exit from the ±2 % band around the final value (s).
    pub settling_time_s: Option<f64>,
    /// (peak − final)/final (%), ≥ 0.
    pub overshoot_pct: Option<f64>,
    /// (1 − final) (%) for a unit reference.
    pub steady_state_error_pct: Option<f64>,
    /// The closed loop's DC gain (final value of the unit step).
    pub final_value: Option<f64>,
    /// Length of the simulated response (s).
    pub t_end_s: f64,
}

/// A simulated step response and its metrics.
#[derive(Debug, Clone)]
pub struct Step {
    pub t: Vec<f64>,
    pub y: Vec<f64>,
    pub metrics: StepMetrics,
}

/// The simulation length for a closed loop: 10 time constants of its slowest pole, 2–60 s.
fn horizon(poles: &[C64]) -> f64 {
    let slowest = poles.iter().map(|p| p.re.abs()).fold(f64::INFINITY, f64::min);
    if slowest.is_finite() && slowest > 0.0 {
        (10.0 / slowest).clamp(2.0, 60.0)
    } else {
        10.0
    }
}

/// Simulates the closed loop (exact zero-order hold, 20 000 intervals) and measures it.
pub fn step(cl: &Ss, stable: bool) -> Step {
    let poles = cl.poles();
    let t_end = horizon(&poles);
    let (t, y) = cl.step(t_end, 20_000);
    let none = StepMetrics {
        rise_time_s: None,
        settling_time_s: None,
        overshoot_pct: None,
        steady_state_error_pct: None,
        final_value: None,
        t_end_s: t_end,
    };
    if !stable {
        return Step { t, y, metrics: none };
    }
    let Some(fv) = cl.dc_gain() else {
        return Step { t, y, metrics: none };
    };
    // Interpolated first time y/fv reaches `level`.
    let first = |level: f64| -> Option<f64> {
        (1..y.len()).find_map(|i| {
            let (a, b) = (y[i - 1] / fv, y[i] / fv);
            (a < level && b >= level).then(|| t[i - 1] + (level - a) / (b - a) * (t[i] - t[i - 1]))
        })
    };
    let rise = match (first(0.1), first(0.9)) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let band = 0.02 * fv.abs();
    let settling = match (0..y.len()).rev().find(|&i| (y[i] - fv).abs() > band) {
        None => Some(0.0),
        Some(i) if i + 1 < y.len() => {
            let (a, b) = ((y[i] - fv).abs() - band, (y[i + 1] - fv).abs() - band);
            Some(t[i] + a / (a - b) * (t[i + 1] - t[i]))
        }
        Some(_) => None, // still outside the band at the end
    };
    let peak = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let metrics = StepMetrics {
        rise_time_s: rise,
        settling_time_s: settling,
        overshoot_pct: Some((100.0 * (peak - fv) / fv).max(0.0)),
        steady_state_error_pct: Some(100.0 * (1.0 - fv)),
        final_value: Some(fv),
        t_end_s: t_end,
    };
    Step { t, y, metrics }
}

/// The result of analysing one controller on one plant.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub gains: Gains,
    /// The loop as configured (with the measurement filter where it applies).
    pub margins: Margins,
    /// The loop without the measurement filter.
    pub margins_unfiltered: Margins,
    pub stable: bool,
    pub stable_unfiltered: bool,
    pub poles: Vec<C64>,
    pub step: Step,
}

/// Margins, closed-loop poles and step response of `gains` on `plant`, with the filter `tau`
/// (0 = none) in the configured loop.
pub fn analyse(plant: &Plant, gains: Gains, tau: f64) -> Result<Analysis, String> {
    let with = Loop { plant, gains, tau };
    let without = Loop { plant, gains, tau: 0.0 };
    let cl = with.closed()?;
    let poles = cl.poles();
    let stable = poles.iter().all(|p| p.re < 0.0);
    let stable_unfiltered = without.closed()?.is_stable();
    Ok(Analysis {
        gains,
        margins: margins(&with),
        margins_unfiltered: margins(&without),
        stable,
        stable_unfiltered,
        poles,
        step: step(&cl, stable),
    })
}

/// The thesis's practical procedure (5.3.4): the lead of ratio `kr` centred on the target
/// crossover `wc` (Tl = 1/(ωc·√Kr), where it gives its maximum phase asin((Kr − 1)/(Kr + 1))
/// and the centre gain √Kr), K such that |C·G(jωc)| = 1 for the PA (filter `tau` in the loop
/// if > 0; the thesis and E8 leave it out), and Ti = 1/(ωc·tan δ) so that the integrator costs
/// δ of phase at ωc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Procedure {
    pub wc: f64,
    pub kr: f64,
    pub delta_deg: f64,
    pub tau: f64,
    /// |G(jωc)| in dB and its phase (deg) — the "uncompensated" point the thesis reads from its
    /// Nichols chart.
    pub plant_gain_db: f64,
    pub plant_phase_deg: f64,
    /// asin((Kr − 1)/(Kr + 1)) (deg) and 20·log10 √Kr (dB).
    pub max_lead_deg: f64,
    pub centre_gain_db: f64,
    pub pa: Gains,
    pub pai: Gains,
}

pub fn procedure(
    plant: &Plant,
    wc: f64,
    kr: f64,
    delta_deg: f64,
    tau: f64,
) -> Result<Procedure, String> {
    if !(wc > 0.0 && wc.is_finite()) {
        return Err(format!("wc = {wc}: must be finite and > 0"));
    }
    if !(kr > 1.0 && kr.is_finite()) {
        return Err(format!("Kr_design = {kr}: must be finite and > 1"));
    }
    if !(delta_deg > 0.0 && delta_deg < 90.0) {
        return Err(format!("delta = {delta_deg}: must be in (0, 90) degrees"));
    }
    let tl = 1.0 / (wc * kr.sqrt());
    let unit = Gains { k: 1.0, kr, tl, ti: 0.0 };
    let l1 = Loop { plant, gains: unit, tau }.open(wc);
    let k = 1.0 / l1.norm();
    let g = plant.ss.freq(wc);
    let ti = 1.0 / (wc * delta_deg.to_radians().tan());
    Ok(Procedure {
        wc,
        kr,
        delta_deg,
        tau,
        plant_gain_db: 20.0 * g.norm().log10(),
        // In (−360°, 0]: a lagging plant.
        plant_phase_deg: {
            let ph = g.arg().to_degrees();
            if ph > 0.0 {
                ph - 360.0
            } else {
                ph
            }
        },
        max_lead_deg: ((kr - 1.0) / (kr + 1.0)).asin().to_degrees(),
        centre_gain_db: 20.0 * kr.sqrt().log10(),
        pa: Gains { k, kr, tl, ti: 0.0 },
        pai: Gains { k, kr, tl, ti },
    })
}

/// Unwrapped phase (deg) of a sampled response, starting on the principal branch.
pub fn unwrap_deg(l: &[C64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(l.len());
    let mut prev = 0.0;
    for (i, v) in l.iter().enumerate() {
        let p = v.arg().to_degrees();
        let q = if i == 0 { p } else { prev + wrap_deg(p - prev) };
        out.push(q);
        prev = q;
    }
    out
}
