//! The report's sections S1–S7: each builds its tables from the runs (and the design study),
//! with the thesis's numbers typed in from the table it cites.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use actccs_model::pantograph::{f_static, thesis_static_uplift};
use actccs_model::trolleybus::TrolleybusParams;
use actccs_model::G;

use super::measure::{self, col, DewireTimeline, Duty, Flight, VehiclePeaks};
use super::runs::{self, Done};
use super::tables::{fmt_num, Check, Table};
use crate::design::{self, analysis::Analysis, DesignOptions, Mode, Study};
use crate::observer::statistics::Summary;

pub type Res<T> = Result<T, String>;

/// What the sections read.
pub struct Ctx<'a> {
    pub runs: &'a BTreeMap<String, Done>,
    pub force: &'a Study,
    pub position: &'a Study,
}

impl Ctx<'_> {
    pub fn run(&self, key: &str) -> Res<&Done> {
        self.runs.get(key).ok_or_else(|| format!("run {key} is missing"))
    }
    pub fn summary(&self, key: &str) -> Res<&Summary> {
        Ok(&self.run(key)?.outcome.summary)
    }
    pub fn stats_from(&self, key: &str) -> Res<f64> {
        Ok(self.run(key)?.loaded.scenario.stats_from)
    }
}

fn req(v: Option<f64>, what: &str) -> Res<f64> {
    v.ok_or_else(|| format!("{what}: no value"))
}

fn pct(a: f64, b: f64) -> f64 {
    100.0 * (a - b) / b
}

// ---------------------------------------------------------------------------------------------
// S1

/// F_static at a support and at mid-span (docs/model.md §4.2, E12), and E3.2.18 as printed.
pub struct StaticUplift {
    pub support: f64,
    /// F_static at mid-span plus what the springs add there (k_head·(−Zc)): the static force.
    pub mid: f64,
    /// E3.2.18 with Table 3.2.2's values at a support.
    pub thesis_support: f64,
}

pub fn static_uplift(d: &Done) -> StaticUplift {
    let p = measure::pantograph_params(&d.loaded);
    let s = measure::span_params(&d.loaded);
    let dv = p.derived();
    let sag = G * s.rho * s.span_length * s.span_length / (8.0 * s.tension);
    let k_mid = s.effective_k_min();
    // At mid-span the head sits at z4 ≈ Zc: the springs add k_head·(−Zc) in series with Kc.
    let mid = (dv.f_uplift + dv.k_head * sag) / (1.0 + dv.k_head / k_mid);
    StaticUplift {
        support: f_static(&dv, s.k_max),
        mid,
        thesis_support: thesis_static_uplift(&dv, p.h_cw, s.k_max),
    }
}

pub fn s1(ctx: &Ctx) -> Res<Table> {
    let d1 = ctx.run(runs::S1_V1)?;
    let su = static_uplift(d1);
    let span = measure::span_params(&d1.loaded);
    let cw = measure::c_w(&d1.loaded);
    // The slope of the wire at a support, g·ρ·L/(2·Tc): it flips sign there.
    let slope0 = span.sag_coefficient() * span.span_length;
    let mut t = Table::new(
        "Table 3.2.3 — S1: catenary and passive pantograph, F_ic at 1, 14 and 20 m/s",
        "Thesis: Table 3.2.3 (its Simulink model, normal contact). Ours: summary of the runs \
         s1_passive_v1/v14/v20 (hybrid contact; without a separation normal and hybrid coincide, \
         Table 4.3.1 below), statistics window from stats_from on, wire present.",
    );
    // Thesis: speed, RMS, max, min, variation (as printed: 9, 196, 150).
    let thesis = [
        (runs::S1_V1, 1.0, 89.0, 98.0, 79.0, 9.0),
        (runs::S1_V14, 14.0, 105.0, 216.0, 20.0, 196.0),
        (runs::S1_V20, 20.0, 108.0, 152.0, 0.0, 150.0),
    ];
    let rms1 = req(ctx.summary(runs::S1_V1)?.F_contact_rms, "rms")?;
    let offset = 89.0 - rms1;
    let preload = format!(
        "the level is the static uplift (docs/model.md §4.2, E12): {}–{} N here (support–mid-span), from F_uplift; \
         E3.2.18 with Table 3.2.2's values gives {} N at a support, so the thesis's Simulink preload was larger than its \
         printed parameters give; the 1 m/s RMS differs from the thesis's 89 N by {} N",
        fmt_num(su.support),
        fmt_num(su.mid),
        fmt_num(su.thesis_support),
        fmt_num(-offset)
    );
    for (key, v, rms, max, min, variation) in thesis {
        let s = ctx.summary(key)?;
        let k = format!("t323.v{v}");
        let kink = 2.0 * cw * v * slope0;
        let kink_why = format!(
            "E7's contact damper: the wire slope flips at each support, so c_w·v·Zc' jumps there by 2·c_w·v·|Zc'(0)| = {} N at \
             {v} m/s, which the thesis's undamped wire does not have; it adds to the support peak",
            fmt_num(kink)
        );
        let (why_rms, why_max, why_min, why_var) = if v < 2.0 {
            (
                preload.clone(),
                "the preload offset (see the RMS row) plus the thesis's \"slight vibration at the poles\"".to_string(),
                "the preload offset (see the RMS row)".to_string(),
                "at 1 m/s only the stiffness variation k_min→k_max and the c_w·v·Zc' term move the force (a few N); the \
                 thesis's 9 N has a \"slight vibration at the poles\" that this quasi-static run does not have"
                    .to_string(),
            )
        } else if v < 15.0 {
            (
                format!("the preload offset (≈ {} N, see 1 m/s) and a smaller dynamic part: with c_w = 120 N·s/m the low mode is damped (E7); the thesis's undamped 14 m/s run beats", fmt_num(offset)),
                format!(
                    "the thesis's undamped wire beats at 14 m/s (E7) on a ≈ {} N higher preload; c_w = 120 N·s/m damps the beat (our peak includes the {} N damper jump at the supports, 20 m/s row)",
                    fmt_num(offset),
                    fmt_num(kink)
                ),
                format!("the preload offset: the thesis's 20 N less ≈ {} N is ≈ {} N", fmt_num(offset), fmt_num(20.0 - offset)),
                "max − min: see those rows".into(),
            )
        } else {
            (
                format!("the preload offset (≈ {} N, see 1 m/s); the dynamic part is larger here (support peaks, next row)", fmt_num(offset)),
                kink_why.clone(),
                "".into(),
                "max − min: see the max row".into(),
            )
        };
        let (fmax, fmin) = (req(s.F_contact_max, "max")?, req(s.F_contact_min, "min")?);
        t.num(&format!("{k}.rms"), &format!("{v} m/s: F_ic RMS (N)"), rms, s.F_contact_rms, (0.05, 0.0), &why_rms)
            .num(&format!("{k}.max"), &format!("{v} m/s: F_ic max (N)"), max, Some(fmax), (0.05, 0.0), &why_max)
            .num(&format!("{k}.min"), &format!("{v} m/s: F_ic min (N)"), min, Some(fmin), (0.05, 2.0), &why_min)
            .num(&format!("{k}.var"), &format!("{v} m/s: variation max − min (N)"), variation, Some(fmax - fmin), (0.05, 2.0), &why_var)
            .text(&format!("{k}.mean"), &format!("{v} m/s: F_ic mean (N)"), "", s.F_contact_mean, "not in Table 3.2.3")
            .text(&format!("{k}.std"), &format!("{v} m/s: F_ic std (N)"), "", s.F_contact_std, "not in Table 3.2.3")
            .text(
                &format!("{k}.loss"),
                &format!("{v} m/s: contact loss (% of time)"),
                if v < 15.0 { "0 (3.2.5)" } else { "> 0 near the supports (3.2.5)" },
                s.contact_loss_pct,
                if v < 15.0 {
                    "agrees: no loss"
                } else {
                    "E12/E7: with the 89 N uplift and c_w = 120 N·s/m the force dips at the supports (see the minimum) but stays positive at 20 m/s; the thesis loses contact at 20 m/s"
                },
            );
    }
    t.note(format!(
        "Static uplift here: {} N at a support, {} N at mid-span (F_uplift with one spring law, docs/model.md E12); E3.2.18 \
         as printed gives {} N at a support. Wire slope at a support g·ρ·L/(2·Tc) = {}.",
        fmt_num(su.support),
        fmt_num(su.mid),
        fmt_num(su.thesis_support),
        fmt_num(slope0)
    ));
    Ok(t)
}

// ---------------------------------------------------------------------------------------------
// S2

/// (object, phase, [(quantity, thesis max, thesis min)], lasting time) as Table 3.3.2 prints them.
type PeakRef = (&'static str, &'static str, [(f64, f64); 3], Option<f64>);

/// Table 3.3.2 (step, 14 m/s): displacement (m), velocity (m/s), acceleration (m/s²) peaks.
const T332: [PeakRef; 6] = [
    ("m1f", "before", [(0.069, 0.0), (1.75, -0.61), (131.6, -55.57)], None),
    ("m1r", "before", [(0.0, -0.0026), (0.021, -0.046), (4.14, -8.08)], None),
    ("m2", "before", [(0.048, 0.0), (0.41, -0.054), (15.73, -5.89)], None),
    ("m1f", "after", [(0.052, 0.047), (0.042, -0.046), (9.3, -2.7)], Some(1.2)),
    ("m1r", "after", [(0.074, 0.039), (1.35, -0.67), (68.06, -41.8)], Some(1.63)),
    ("m2", "after", [(0.074, 0.038), (0.40, -0.094), (13.07, -0.44)], Some(3.48)),
];

/// Table 3.3.3 (bumps, 14 m/s), as printed (the last m2 line's velocity 14.94 looks shifted).
const T333: [PeakRef; 6] = [
    ("m1f", "before", [(0.045, -0.016), (1.68, -1.55), (103.5, -128.7)], None),
    ("m1r", "before", [(0.0012, -0.0011), (0.046, -0.028), (7.5, -7.5)], None),
    ("m2", "before", [(0.012, 0.003), (0.27, -0.13), (14.3, -13.9)], None),
    ("m1f", "after", [(0.011, -0.013), (0.046, -0.026), (8.3, -5.3)], Some(1.3)),
    ("m1r", "after", [(0.036, -0.018), (1.17, -1.03), (56.11, -60.31)], Some(1.4)),
    ("m2", "after", [(0.014, -0.0019), (14.94, -0.15), (2.15, -2.84)], None),
];

fn peak_table(
    t: &mut Table,
    prefix: &str,
    refs: &[PeakRef],
    vp: &VehiclePeaks,
    p: &TrolleybusParams,
    step: bool,
) {
    let names = ["displacement (m)", "velocity (m/s)", "acceleration (m/s²)"];
    let abs_tol = [0.002, 0.02, 0.5];
    for (obj, phase, q, lasting) in refs {
        let m = match *obj {
            "m1f" => &vp.m1f,
            "m1r" => &vp.m1r,
            _ => &vp.m2,
        };
        let ph = if *phase == "before" { &m.before } else { &m.after };
        // After the rear tyre's hit the phase starts where the previous transient left off; the
        // thesis reads the trough after the peak there.
        let disp = if *phase == "after" { (ph.disp.0, ph.trough) } else { ph.disp };
        let ours = [disp, ph.vel, ph.acc];
        for (k, name) in names.iter().enumerate() {
            for (which, thesis, value) in [("max", q[k].0, ours[k].0), ("min", q[k].1, ours[k].1)] {
                let why = peak_why(obj, phase, k, which, step, thesis, vp, p);
                t.num(
                    &format!("{prefix}.{obj}.{phase}.{}.{which}", ["z", "v", "a"][k]),
                    &format!("{obj} {phase} m1r hits: {name} {which}"),
                    thesis,
                    Some(value),
                    (0.10, abs_tol[k]),
                    &why,
                );
            }
        }
        let settle_q = format!(
            "{obj}: vibration lasting after m1r hits (s, to ±1 % of the {})",
            if step { "step" } else { "bump height around 0" }
        );
        let why = if !m.settled {
            "not settled before the front tyre meets the next bump (a lower bound), as the thesis says for m2".to_string()
        } else if step {
            "read by eye in the thesis (\"measured directly in Matlab figure\"); ours: the last exit from a ±1 % band".to_string()
        } else {
            "E11 (assumed bump shape); read by eye in the thesis".to_string()
        };
        match lasting {
            Some(v) => t.num(
                &format!("{prefix}.{obj}.{phase}.settle"),
                &settle_q,
                *v,
                Some(m.settle),
                (0.15, 0.0),
                &why,
            ),
            None if *phase == "after" => t.text(
                &format!("{prefix}.{obj}.{phase}.settle"),
                &settle_q,
                "still vibrating when m1f hits the next bump",
                Some(m.settle),
                &why,
            ),
            None => t,
        };
    }
}

#[allow(clippy::too_many_arguments)]
fn peak_why(
    obj: &str,
    phase: &str,
    k: usize,
    which: &str,
    step: bool,
    thesis: f64,
    vp: &VehiclePeaks,
    p: &TrolleybusParams,
) -> String {
    if !step {
        if obj == "m2" && phase == "after" && k == 1 && which == "max" {
            return format!("as printed: {thesis} m/s is no body velocity (the line's columns look shifted); E11");
        }
        return "E11: the bump of Fig. 3.3.4 is not in the text; the 0.05 m × 3 m trapezoid is an assumption (see above)".into();
    }
    let hit = (obj == "m1f" && phase == "before") || (obj == "m1r" && phase == "after");
    let v1f = vp.m1f.before.vel.0;
    match (k, which) {
        (2, "max") if hit => "the tyre spring alone takes the jump (§5.3: the step has no rate): k1·h/m1 (note below)".into(),
        _ if obj == "m2" => format!(
            "the suspension can push the body only so hard: b2f·ż1f ≤ {} kN on m2 = {} t gives ≈ {} m/s²; the thesis's 13–16 m/s² \
             body peaks (and the velocities they imply) cannot come from Table 3.3.1's values",
            fmt_num(p.b2f * v1f / 1000.0),
            fmt_num(p.m2 / 1000.0),
            fmt_num(p.b2f * v1f / p.m2)
        ),
        (2, _) => "the other axle feels the hit through the body only; the thesis read these small peaks by eye from a plot scaled for the 131.6 m/s² jump".into(),
        _ => "read by eye in the thesis (\"measured directly in Matlab figure\")".into(),
    }
}

pub fn s2(ctx: &Ctx) -> Res<Vec<Table>> {
    let mut out = Vec::new();
    // Table 3.3.2: step at 14 m/s.
    let d = ctx.run(runs::S2_STEP_V14)?;
    let p = measure::trolleybus_params(&d.loaded);
    let h = measure::param(&d.loaded, "trolleybus", "step_height").unwrap_or(0.05);
    let vp = measure::vehicle_peaks(&d.outcome.recorded, &p, true, h, 0.01 * h)?;
    let mut t = Table::new(
        "Table 3.3.2 — S2: half trolleybus alone over the 0.05 m step at 14 m/s, peaks",
        format!(
            "Thesis: Table 3.3.2 (peaks read from its Fig. 3.3.10). Ours: run s2_step_v14 (trolleybus alone, \
             road = 1); the front tyre meets the step at t = {} s, the rear one at {} s. Before/after: the \
             intervals [front, rear) and [rear, end); after the rear hit the displacement minimum is the trough \
             after the peak (the start of that interval belongs to the front hit's transient). Axle velocities are central differences of the \
             recorded displacements, axle accelerations their force balance (docs/model.md §5.2), the body's \
             the recorded a2.",
            fmt_num(vp.t_front),
            fmt_num(vp.t_rear)
        ),
    );
    peak_table(&mut t, "t332", &T332, &vp, &p, true);
    t.note(format!(
        "Closed forms for the jump: k1f·h/m1f = {} m/s², k1r·h/m1r = {} m/s² (thesis 131.6 and 68.06).",
        fmt_num(p.k1f * h / p.m1f),
        fmt_num(p.k1r * h / p.m1r)
    ));
    out.push(t);

    // Table 3.3.3: bumps at 14 m/s.
    let d = ctx.run("s2_bumps_v14")?;
    let hb = measure::param(&d.loaded, "trolleybus", "bump_height").unwrap_or(0.05);
    let pb = measure::trolleybus_params(&d.loaded);
    let vb = measure::vehicle_peaks(&d.outcome.recorded, &pb, false, 0.0, 0.01 * hb)?;
    let mut t = Table::new(
        "Table 3.3.3 — S2: half trolleybus alone over bumps at 14 m/s, peaks of the first bump",
        format!(
            "Thesis: Table 3.3.3 (as printed). Ours: run s2_bumps_v14 (road = 2: trapezoids 0.05 m × 3 m every \
             20 m, docs/model.md E11: the thesis's Fig. 3.3.4 bump is not described in its text, so every peak here \
             depends on that assumption; the thesis read its peaks by eye); first bump under the front tyre at t = {} s, under the rear at {} s, the next \
             bump under the front at {} s. Peaks as in Table 3.3.2 (\"after\" ends at the next bump).",
            fmt_num(vb.t_front),
            fmt_num(vb.t_rear),
            fmt_num(vb.t_end)
        ),
    );
    peak_table(&mut t, "t333", &T333, &vb, &pb, false);
    out.push(t);

    // Table 3.3.4: body RMS acceleration over bumps.
    let mut t = Table::new(
        "Table 3.3.4 — S2: body vertical acceleration (RMS) over bumps at 1, 14 and 20 m/s",
        "Thesis: Table 3.3.4 (\"Max. acceleration (RMS)\", ≈ values). Ours: runs s2_bumps_v1/v14/v20 \
         (trolleybus alone), the recorded a2 through the run summary's statistics (docs/model.md §7): plain RMS, \
         ISO 2631-1 Wk-weighted RMS, and the MTVV (largest 1 s running RMS of the weighted a2), which is \
         what docs/model.md §7 says the thesis's \"max (RMS)\" appears to be.",
    );
    for ((key, v), thesis) in runs::S2_BUMPS.iter().zip([0.23, 3.1, 2.7]) {
        let d = ctx.run(key)?;
        let s = measure::a2_summary(&d.outcome.recorded, d.loaded.scenario.stats_from)?;
        let a2 = col(&d.outcome.recorded, "trolleybus.a2")?;
        let idx = measure::window(&d.outcome.recorded, d.loaded.scenario.stats_from);
        let peak = idx.iter().map(|&i| a2[i].abs()).fold(0.0, f64::max);
        let why = "E11: the bump shape (0.05 m × 3 m trapezoid) is assumed, and the thesis does not say over \
                   which interval or with which weighting its RMS is taken";
        let k = format!("t334.v{v}");
        t.num(
            &format!("{k}.a2_rms"),
            &format!("{v} m/s: a2 RMS (m/s²)"),
            thesis,
            s.a2_rms,
            (0.10, 0.0),
            why,
        )
        .num(
            &format!("{k}.a2_rms_wk"),
            &format!("{v} m/s: a2 RMS, Wk-weighted (m/s²)"),
            thesis,
            s.a2_rms_wk,
            (0.10, 0.0),
            why,
        )
        .num(
            &format!("{k}.a2_mtvv"),
            &format!("{v} m/s: a2 MTVV, 1 s running RMS (m/s²)"),
            thesis,
            s.a2_mtvv,
            (0.10, 0.0),
            why,
        )
        .text(
            &format!("{k}.a2_peak"),
            &format!("{v} m/s: |a2| peak (m/s²)"),
            "",
            Some(peak),
            "for scale: the largest instantaneous body acceleration",
        );
    }
    out.push(t);

    // Random road (3.3.3 text).
    let mut t = Table::new(
        "S2 random road (thesis 3.3.3 text, Figs 3.3.13–3.3.14) — body displacement and acceleration ranges",
        "Thesis: the text after Fig. 3.3.14 (\"displacement from −0.007 to 0.015 m … acceleration from −3 to 3 \
         m/s²\", both speeds). Ours: runs s2_random_v14/v20 (ISO 8608 class A, seed 1, docs/model.md §5.3), over the \
         statistics window.",
    );
    for (key, v) in runs::S2_RANDOM {
        let d = ctx.run(key)?;
        let rec = &d.outcome.recorded;
        let idx = measure::window(rec, d.loaded.scenario.stats_from);
        let (zmax, zmin) = measure::range_over(rec, "trolleybus.z2", &idx)?;
        let (amax, amin) = measure::range_over(rec, "trolleybus.a2", &idx)?;
        let why = "E11: the thesis's random-road gain 0.45 cannot be read; ISO 8608 class A (the smoothest) replaces it, so the body moves far less than on the thesis's road";
        let k = format!("s2rand.v{v}");
        t.num(
            &format!("{k}.z2_min"),
            &format!("{v} m/s: z2 min (m)"),
            -0.007,
            Some(zmin),
            (0.2, 0.0),
            why,
        )
        .num(
            &format!("{k}.z2_max"),
            &format!("{v} m/s: z2 max (m)"),
            0.015,
            Some(zmax),
            (0.2, 0.0),
            why,
        )
        .num(
            &format!("{k}.a2_min"),
            &format!("{v} m/s: a2 min (m/s²)"),
            -3.0,
            Some(amin),
            (0.2, 0.0),
            why,
        )
        .num(
            &format!("{k}.a2_max"),
            &format!("{v} m/s: a2 max (m/s²)"),
            3.0,
            Some(amax),
            (0.2, 0.0),
            why,
        );
    }
    out.push(t);
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// S3

pub fn s3(ctx: &Ctx) -> Res<Table> {
    let mut t = Table::new(
        "S3 (thesis 3.4 text) — contact force with and without the vehicle",
        "Thesis: 3.4.2 text — \"F_ic (RMS) … around 90 N (1 m/s), 105 (14 m/s) and 110 N (20 m/s)\" with and \
         without the vehicle, and on the random road \"the variation of F_ic … less than 5 N (≤ 4 %)\". Ours: the \
         vehicle runs s3_* against the catenary–pantograph runs s1_* at the same speed.",
    );
    let cases = [
        (
            runs::S3_SMOOTH_V14,
            runs::S1_V14,
            "14 m/s smooth",
            105.0,
            "effectively overlap (Fig. 3.4.7)",
        ),
        (
            runs::S3_STEP_V14,
            runs::S1_V14,
            "14 m/s step 0.05 m",
            105.0,
            "no significant difference (Fig. 3.4.10)",
        ),
        (
            runs::S3_BUMPS_V14,
            runs::S1_V14,
            "14 m/s bumps",
            105.0,
            "effectively overlap (Fig. 3.4.15)",
        ),
        (runs::S3_RANDOM_V14, runs::S1_V14, "14 m/s random", 105.0, "< 5 N (≤ 4 %)"),
        (runs::S3_RANDOM_V20, runs::S1_V20, "20 m/s random", 110.0, "< 5 N (≤ 4 %)"),
    ];
    let offset = 89.0 - req(ctx.summary(runs::S1_V1)?.F_contact_rms, "rms")?;
    for (with, without, label, thesis, change) in cases {
        let (sw, so) = (ctx.summary(with)?, ctx.summary(without)?);
        let (rw, ro) = (req(sw.F_contact_rms, "rms")?, req(so.F_contact_rms, "rms")?);
        let (mw, mo) = (req(sw.F_contact_max, "max")?, req(so.F_contact_max, "max")?);
        t.num(&format!("s3.{with}.rms"), &format!("{label}: F_ic RMS with vehicle (N)"), thesis, Some(rw), (0.05, 0.0), &format!("the preload offset of Table 3.2.3 (≈ {} N)", fmt_num(offset)))
            .text(&format!("s3.{with}.rms_change"), &format!("{label}: RMS with − without vehicle (%)"), change, Some(pct(rw, ro)), "agrees: the vehicle hardly changes the contact force (tyres and suspension are far stiffer than k3eq, thesis 3.4.2)")
            .text(&format!("s3.{with}.max_change"), &format!("{label}: max with − without vehicle (N)"), change, Some(mw - mo), "agrees: the base moves a few centimetres at most, against the pantograph's 3.7 m static compression");
    }
    Ok(t)
}

// ---------------------------------------------------------------------------------------------
// S4

pub fn s4(ctx: &Ctx) -> Res<Table> {
    let mut t = Table::new(
        "Table 4.3.1 — S4: normal (bilateral) and hybrid (unilateral) contact at 20 m/s",
        "Thesis: Table 4.3.1. Ours: runs s4_normal_v20 (contact_model = 0) and s1_passive_v20 (hybrid, = 1); \
         beside them the same pair with 15 m of rigid hardware per span (k_min 2000 N/m), where the head does \
         separate (the thesis's Table 4.3.1 has no such rows).",
    );
    let (n, hy) = (ctx.summary(runs::S4_NORMAL_V20)?, ctx.summary(runs::S1_V20)?);
    let no_sep = "E7: with c_w = 120 N·s/m the head does not separate at 20 m/s, so the hybrid model never leaves the normal one: both give the same force";
    let offset = 89.0 - req(ctx.summary(runs::S1_V1)?.F_contact_rms, "rms")?;
    let preload = format!("the preload offset of Table 3.2.3 (≈ {} N)", fmt_num(offset));
    t.num("t431.normal.rms", "normal: F_ic RMS (N)", 108.0, n.F_contact_rms, (0.05, 0.0), &preload)
        .num(
            "t431.normal.max",
            "normal: F_ic max (N)",
            152.0,
            n.F_contact_max,
            (0.05, 0.0),
            "E7's damper jump at the supports, see Table 3.2.3 (20 m/s max)",
        )
        .num("t431.normal.min", "normal: F_ic min (N)", 0.0, n.F_contact_min, (0.0, 2.0), "")
        .num("t431.hybrid.rms", "hybrid: F_ic RMS (N)", 94.5, hy.F_contact_rms, (0.05, 0.0), no_sep)
        .num(
            "t431.hybrid.max",
            "hybrid: F_ic max (N)",
            142.0,
            hy.F_contact_max,
            (0.05, 0.0),
            no_sep,
        )
        .num("t431.hybrid.min", "hybrid: F_ic min (N)", 0.0, hy.F_contact_min, (0.0, 2.0), "")
        .num(
            "t431.rms_change",
            "hybrid vs normal: RMS change (%)",
            -12.5,
            Some(pct(req(hy.F_contact_rms, "rms")?, req(n.F_contact_rms, "rms")?)),
            (0.0, 2.0),
            no_sep,
        );
    let (n15, h15) = (ctx.summary(runs::S4_HW15_NORMAL)?, ctx.summary(runs::S4_HW15)?);
    for (label, s, key, note) in [
        (
            "L_rh 15 m, normal",
            n15,
            "normal15",
            "bilateral: the head stays glued; F_raw < 0 is reported as F_contact = 0",
        ),
        ("L_rh 15 m, hybrid", h15, "hybrid15", "unilateral: the head leaves the wire and flies"),
    ] {
        t.text(
            &format!("t431.{key}.rms"),
            &format!("{label}: F_ic RMS (N)"),
            "",
            s.F_contact_rms,
            "not in the thesis",
        )
        .text(
            &format!("t431.{key}.max"),
            &format!("{label}: F_ic max (N)"),
            "",
            s.F_contact_max,
            "not in the thesis",
        )
        .text(
            &format!("t431.{key}.loss"),
            &format!("{label}: time with F_contact = 0 (%)"),
            "",
            s.contact_loss_pct,
            note,
        )
        .text(
            &format!("t431.{key}.sep"),
            &format!("{label}: separations"),
            "",
            Some(s.n_separations as f64),
            "",
        );
    }
    let change15 = pct(req(h15.F_contact_rms, "rms")?, req(n15.F_contact_rms, "rms")?);
    t.text(
        "t431.hw15_rms_change",
        "L_rh 15 m: hybrid vs normal RMS change (%)",
        "−12.5 (at 20 m/s, Table 4.3.1)",
        Some(change15),
        &format!(
            "even where the head separates the RMS changes by only {} %: the bilateral model's F_contact = max(0, F_raw) also reads 0 while the glued head is pulled, so the two differ in the flights' timing, not in the level; the thesis's −12.5 % is not reproduced",
            fmt_num(change15)
        ),
    );
    Ok(t)
}

/// Closed forms of thesis 4.2 for one wire stiffness.
pub struct Bounce {
    pub wd_printed: f64,
    pub dt_printed: f64,
    pub e_printed: f64,
    pub wd_kv: f64,
    pub dt_kv: f64,
    pub e_kv: f64,
}

/// E4.2.3–E4.2.5 as printed (m3 + m4 on keq + Kc, the series damper b3eq·b4/(b3eq + b4), the
/// exponent b3eq·b4/(2(m3 + m4)ωd)), and docs/model.md E10's reading: the head m4 on the wire's
/// Kelvin–Voigt contact Kc + k4 with damping c_w + b4 (the boom barely moves during an impact),
/// ωd = √(k/m4 − (c/2m4)²), ΔT = π/ωd, e = exp(−ζπ/√(1 − ζ²)).
pub fn bounce(d: &Done, kc: f64) -> Bounce {
    let p = measure::pantograph_params(&d.loaded);
    let dv = p.derived();
    let m = p.m3 + p.m4;
    let b_ser = dv.b3eq * p.b4 / (dv.b3eq + p.b4);
    let wd_printed = (4.0 * (dv.keq + kc) * m - b_ser * b_ser).max(0.0).sqrt() / (2.0 * m);
    let e_printed = (-dv.b3eq * p.b4 / (2.0 * m * wd_printed)).exp();
    let (k, c) = (kc + p.k4, measure::c_w(&d.loaded) + p.b4);
    let zeta = c / (2.0 * (k * p.m4).sqrt());
    let wd_kv = (k / p.m4).sqrt() * (1.0 - zeta * zeta).max(0.0).sqrt();
    Bounce {
        wd_printed,
        dt_printed: std::f64::consts::PI / wd_printed,
        e_printed,
        wd_kv,
        dt_kv: std::f64::consts::PI / wd_kv,
        e_kv: (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).max(1e-12).sqrt()).exp(),
    }
}

fn mean(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

pub fn bounces(ctx: &Ctx) -> Res<Table> {
    let d = ctx.run(runs::S4_HW15)?;
    let span = measure::span_params(&d.loaded);
    let c = bounce(d, span.k_max);
    let mut t = Table::new(
        "E4.2.3–E4.2.5 — S4: hybrid-bounce closed forms beside the simulated bounces at 22 m/s",
        "Thesis: 4.2 (E4.2.3 restitution, E4.2.4 ωd, E4.2.5 ΔT = π/ωd, no numbers) and 4.3.3's reading of its \
         Fig. 4.3.3 (a first bounce 14.84–14.94 s, a 0.01 s contact, a second bounce 14.95–15.025 s, a 0.01 s \
         contact, after each support). Ours: the closed forms from the parameters; the bounces measured from \
         the recorded series of run s4_hybrid_v22 (passive, `--set trolleybus.v=22`): with the calibrated 89 N \
         uplift (docs/model.md E12) the Kelvin–Voigt head separates neither at 20 m/s (also not with 15 m of \
         hardware) nor at 21 m/s; the thesis's restitution model (contact_model = 2) is not built yet.",
    );
    let kc_note = format!("Kc = k_max = {} N/m", fmt_num(span.k_max));
    t.text("e42.wd_printed", &format!("E4.2.4 as printed, {kc_note}: ωd (rad/s)"), "", Some(c.wd_printed), "m3 + m4 = 124 kg on keq + Kc: the boom's mode, not a head impact")
        .num("e42.dt_printed", &format!("E4.2.5 as printed, {kc_note}: ΔT = π/ωd (s)"), 0.01, Some(c.dt_printed), (0.2, 0.0), "E4.2.4 lumps the boom mass with the head, so π/ωd is half a period of the whole pantograph on the wire, 60× the contacts of the thesis's own Fig. 4.3.3")
        .text("e42.e_printed", "E4.2.3 as printed: restitution e", "", Some(c.e_printed), "b3eq·b4 as printed is not a damping (N²s²/m²); with b3eq = 0.125 N·s/m it gives almost no loss")
        .text("e42.wd_kv", &format!("E10 (head m4 on Kc + k4, c_w + b4), {kc_note}: ωd (rad/s)"), "", Some(c.wd_kv), "")
        .num("e42.dt_kv", &format!("E10, {kc_note}: ΔT = π/ωd (s)"), 0.01, Some(c.dt_kv), (0.2, 0.0), "a damped half period of the head on the wire; the thesis's 0.01 s contacts are shorter (its undamped wire, E7)")
        .text("e42.e_kv", &format!("E10, {kc_note}: restitution e = exp(−ζπ/√(1−ζ²))"), "", Some(c.e_kv), "c_w sets the loss (E10)");
    // With the 89 N uplift (docs/model.md E12) the head separates neither at 20 m/s with 15 m of
    // hardware nor at 21 m/s: the bounces are measured where it does, at 22 m/s.
    {
        let (key, label) = (runs::S4_V22, "22 m/s");
        let d = ctx.run(key)?;
        let span = measure::span_params(&d.loaded);
        let from = d.loaded.scenario.stats_from;
        let fl: Vec<Flight> = measure::flights(
            &d.outcome.recorded,
            from,
            span.span_length,
            bounce(d, span.k_max).dt_kv,
        )?;
        let x = col(&d.outcome.recorded, "trolleybus.x")?;
        let idx = measure::window(&d.outcome.recorded, from);
        let spans = match (idx.first(), idx.last()) {
            (Some(&a), Some(&b)) => ((x[b] - x[a]) / span.span_length).max(1e-9),
            _ => 1.0,
        };
        let k_imp = mean(fl.iter().map(|f| f.k_imp));
        let closed = k_imp.map(|k| bounce(d, k));
        let v = measure::param(&d.loaded, "trolleybus", "v").unwrap_or(20.0);
        let s_imp = mean(fl.iter().map(|f| f.s_imp));
        // E4.2.7: V_nv = v·tanθn/(1 + tan²θn), tanθn = −1/Zc' → |V_nv| = v·|Zc'|/(1 + Zc'²).
        let vnv = s_imp.map(|s| {
            let zp = span.sag_coefficient() * (2.0 * s - span.span_length);
            v * zp.abs() / (1.0 + zp * zp)
        });
        let k = format!("e42.{key}");
        t.num(&format!("{k}.per_span"), &format!("{label}: flights per span"), 2.0, Some(fl.len() as f64 / spans), (0.0, 0.3), "one long flight per span: the damped contact (c_w) takes the impact without a rebound, so there is no second bounce")
            .text(&format!("{k}.s_sep"), &format!("{label}: separation, position in span (m)"), "just after each support (Fig. 4.3.2)", mean(fl.iter().map(|f| f.s_sep)), "the head leaves where the wire falls away under it (before mid-span, v·Zc' < 0) and lands where it rises again; the thesis's separations after the supports come from its undamped wire's response to the slope kink (E7)")
            .num(&format!("{k}.flight"), &format!("{label}: flight time (s)"), 0.10, mean(fl.iter().map(|f| f.flight)), (0.2, 0.0), "the thesis's undamped wire throws the head off and catches it quickly twice; here one flight lasts until the head's low mode brings it back")
            .num(&format!("{k}.contact"), &format!("{label}: contact after re-impact (s)"), 0.01, mean(fl.iter().filter_map(|f| f.contact)), (0.5, 0.0), "the head stays on the wire until the next span's separation")
            .text(&format!("{k}.v_imp"), &format!("{label}: re-impact speed (ż4 + Vnv)+ = v_head − v_wire (m/s)"), "", mean(fl.iter().map(|f| f.v_rel_imp)), "measured at the last flight sample")
            .text(&format!("{k}.v_sep"), &format!("{label}: separation speed v_head − v_wire (m/s)"), "", mean(fl.iter().map(|f| f.v_rel_sep)), "")
            .text(&format!("{k}.vnv"), &format!("{label}: |Vnv| at the impact point, E4.2.7 (m/s)"), "", vnv, "closed form from v and the wire slope at the measured impact position")
            .text(&format!("{k}.v_wire"), &format!("{label}: |v_wire| = |v·Zc'| at impact, simulated (m/s)"), "", mean(fl.iter().map(|f| f.v_wire_imp.abs())), "E4.2.7 ≈ v·|Zc'| for the small slopes of a catenary")
            .text(&format!("{k}.rebound"), &format!("{label}: simulated rebound −min(v_rel)/v_imp over ΔT (E10)"), "", mean(fl.iter().map(|f| f.rebound)), "0: the head never moves back from the wire after impact (the boom keeps pushing)")
            .text(&format!("{k}.e_kv"), &format!("{label}: E10 restitution at the measured Kc"), "", closed.as_ref().map(|b| b.e_kv), "what an isolated head would rebound with")
            .text(&format!("{k}.k_imp"), &format!("{label}: Kc at impact (N/m)"), "", k_imp, "")
            .text(&format!("{k}.impact"), &format!("{label}: largest F_contact within ΔT of impact (N)"), "much lower than the dynamic peak (4.3.3)", mean(fl.iter().map(|f| f.impact_force)), "the damper c_w·v_imp takes the first hit");
    }
    Ok(t)
}

// ---------------------------------------------------------------------------------------------
// S5

pub struct RiskMap {
    pub table: Table,
    pub grid_md: String,
    /// gap_max (mm) [i_l][i_v] and risk rank.
    pub gap: Vec<Vec<f64>>,
}

pub fn s5(ctx: &Ctx) -> Res<RiskMap> {
    let mut gap = vec![vec![0.0; runs::S5_SPEEDS.len()]; runs::S5_HARDWARE.len()];
    let mut risk = gap.clone();
    let mut loss = gap.clone();
    for (il, &l) in runs::S5_HARDWARE.iter().enumerate() {
        for (iv, &v) in runs::S5_SPEEDS.iter().enumerate() {
            let s = ctx.summary(&runs::s5_key(v, l))?;
            gap[il][iv] = s.gap_max_mm.unwrap_or(0.0);
            risk[il][iv] = s.risk_max as f64;
            loss[il][iv] = s.contact_loss_pct.unwrap_or(0.0);
        }
    }
    let first_loss = |il: usize| {
        runs::S5_SPEEDS.iter().enumerate().find(|(iv, _)| loss[il][*iv] > 0.0).map(|(_, v)| *v)
    };
    let last = runs::S5_HARDWARE.len() - 1;
    let iv22 = runs::S5_SPEEDS.len() - 1;
    let iv20 = runs::S5_SPEEDS.iter().position(|v| *v == 20.0).unwrap_or(iv22);
    let mut t = Table::new(
        "S5 (thesis 4.4.4, Figs 4.4.10–4.4.11) — arcing and de-wirement risk map",
        "Thesis: 4.4.4's observations on Figs 4.4.10/4.4.11. Ours: 54 passive runs (v = 14…22 m/s × L_rh ∈ {0, 1.5, \
         6.5, 10, 12.5, 15} m, k_min from Table 4.4.3), largest gap and worst risk rank (Table 4.4.1) over each \
         run's statistics window. A speed of 0 below means no contact loss at any speed of the grid.",
    );
    let e7 = "E7: with c_w = 120 N·s/m contact is kept up to 20 m/s on plain spans; the threshold moves with c_w and θ (docs/model.md §8)";
    t.num("s5.first_loss_l0", "plain spans (L_rh 0): lowest speed with contact loss (m/s)", 17.0, Some(first_loss(0).unwrap_or(0.0)), (0.0, 0.5), e7)
        .text("s5.first_loss_l15", "L_rh 15 m: lowest speed with contact loss (m/s)", "lower than on plain spans", Some(first_loss(last).unwrap_or(0.0)), "stiffer mid-spans (k_min 2000 N/m) lift the head off earlier, as the thesis found")
        .text("s5.risk_l15_v20", "L_rh 15 m, 20 m/s: worst risk rank", "", Some(risk[last][iv20]), "rank 3 is \"possible de-wirement\" (gap > 7.5 mm), Table 4.4.1")
        .text(
            "s5.risk_l15_max",
            "L_rh 15 m: worst risk rank over 14–22 m/s",
            "de-wirement risk with L_rh ≥ 15 m",
            Some(risk[last].iter().copied().fold(0.0, f64::max)),
            "agrees: long hardware brings possible (3) to extreme (5) de-wirement risk; not monotonic in v here (the head's low mode meets the span frequency v/L at 14–15 m/s)",
        )
        .text("s5.gap_l15_v22", "L_rh 15 m, 22 m/s: largest gap (mm)", "largest at high speed and long hardware", Some(gap[last][iv22]), "agrees: the largest gaps are at 21–22 m/s with the longest hardware")
        .text("s5.risk_l0_v22", "L_rh 0, 22 m/s: worst risk rank", "arcing from 17–19 m/s", Some(risk[0][iv22]), "above its loss threshold (21 m/s here) the head flies far (rank 5): the threshold moves with c_w (E7)");
    let mut md =
        String::from("Largest gap (mm) / worst risk rank per cell:\n\n| L_rh (m) \\ v (m/s) |");
    for v in runs::S5_SPEEDS {
        let _ = write!(md, " {v} |");
    }
    md.push_str("\n| --- |");
    md.push_str(&" ---: |".repeat(runs::S5_SPEEDS.len()));
    md.push('\n');
    for (il, l) in runs::S5_HARDWARE.iter().enumerate() {
        let _ = write!(md, "| {l} |");
        for iv in 0..runs::S5_SPEEDS.len() {
            let _ = write!(md, " {} / {} |", fmt_num(gap[il][iv]), risk[il][iv]);
        }
        md.push('\n');
    }
    Ok(RiskMap { table: t, grid_md: md, gap })
}

// ---------------------------------------------------------------------------------------------
// S6

fn case<'a>(st: &'a Study, name: &str) -> Res<&'a Analysis> {
    st.cases
        .iter()
        .find(|c| c.name == name)
        .map(|c| &c.analysis)
        .ok_or_else(|| format!("design case {name} missing"))
}

/// The design study of one mode, with the validate `--set`s that name its parameters.
pub fn design_study(mode: Mode, user: &[String]) -> Res<Study> {
    let mut o = DesignOptions::new(mode);
    for s in user {
        // catenary.c_w=…, pantograph.m4=…, controller.K_f=…: the part after the instance.
        let Some((key, value)) = s.split_once('=') else { continue };
        let name = key.split_once('.').map_or(key, |(_, n)| n).trim();
        let _ = o.set(&format!("{name}={}", value.trim()));
    }
    design::study(&o)
}

pub fn s6(ctx: &Ctx) -> Res<Vec<Table>> {
    let st = ctx.force;
    let op = &st.plant.op;
    let mut t = Table::new(
        "Table 5.3.2 — S6: margins of P, PA and PA-I (force loop)",
        format!(
            "Thesis: Table 5.3.2 (its gains K 59.6, Kr 12, Tl 0.0126 s; 5.3.4) and 5.3.4's crossover 22.5 rad/s. \
             Ours: the design module (src/design) on the pantograph linearized at mid-span (K_wire = {} N/m, \
             c_w = {} N·s/m), with the §6.3 gains (K_f {}, Kr_f {}, Tl_f {} s, Ti_f {} s; P = K_f alone, PA \
             without Ti) and the measurement filter tau_meas in the loop; below them the thesis's own gains on \
             the same plant. A margin is n/a where the locus has no such crossing.",
            fmt_num(op.k_wire),
            fmt_num(op.c_w),
            fmt_num(case(st, "PA-I")?.gains.k),
            fmt_num(case(st, "PA-I")?.gains.kr),
            fmt_num(case(st, "PA-I")?.gains.tl),
            fmt_num(case(st, "PA-I")?.gains.ti)
        ),
    );
    let e8 = "E8: the §6.3 gains are the thesis's procedure re-applied at ωc ≈ 10 rad/s on this plant (with c_w = 120 the margins exceed the thesis's requirement GM ≥ 6 dB, PM ≥ 60°)";
    let e8_thesis = "E8: on this plant the thesis's gains cross over beyond the head mode (≈ 48 rad/s): unstable or with a few degrees of margin";
    for (name, pm, gm, why) in [
        ("P", 3.98, 3.53, e8),
        ("PA", 61.1, 16.3, e8),
        ("PA-I", 53.3, 29.8, e8),
        ("thesis P", 3.98, 3.53, e8_thesis),
        ("thesis PA", 61.1, 16.3, e8_thesis),
        ("thesis PA-I", 53.3, 29.8, e8_thesis),
    ] {
        let a = case(st, name)?;
        let key = name.replace(' ', "_");
        t.num(
            &format!("t532.{key}.pm"),
            &format!("{name}: PM (°)"),
            pm,
            a.margins.phase_margin_deg,
            (0.10, 2.0),
            why,
        )
        .num(
            &format!("t532.{key}.gm"),
            &format!("{name}: GM (dB)"),
            gm,
            a.margins.gain_margin_db,
            (0.10, 1.0),
            why,
        )
        .text(
            &format!("t532.{key}.wc"),
            &format!("{name}: crossover ωc (rad/s)"),
            if name.contains("PA") { "22.5 (5.3.4)" } else { "" },
            a.margins.crossover_rad_s,
            "",
        )
        .text(
            &format!("t532.{key}.stable"),
            &format!("{name}: closed loop stable (1 = yes)"),
            "1",
            Some(if a.stable { 1.0 } else { 0.0 }),
            "",
        );
    }
    let pai = case(st, "PA-I")?;
    t.text(
        "t532.PA-I.pm_unfiltered",
        "PA-I without the measurement filter: PM (°)",
        "53.3",
        pai.margins_unfiltered.phase_margin_deg,
        "E8 quotes margins without and with tau_meas",
    )
    .text(
        "t532.PA-I.gm_unfiltered",
        "PA-I without the measurement filter: GM (dB)",
        "29.8",
        pai.margins_unfiltered.gain_margin_db,
        "",
    );
    let mut out = vec![t];

    let mut t = Table::new(
        "Table 5.3.3 — S6: step responses of P, PA and PA-I (force loop)",
        "Thesis: Table 5.3.3 and 5.3.4's text (P: big overshoot, steady-state error 12 %). Ours: the design \
         module's closed-loop unit step of the linearized plant with the §6.3 gains; and the steady-state error \
         of the nonlinear 20 m/s run (mean contact force against F_ref).",
    );
    let e_step = "E8: different gains on a different plant; the PA without integrator rises in a few hundredths of a second to its low final value";
    let e_step_i = "E8: Ti_f = 0.73 s (from E8's δ = 7.8° rule) sets a slow integral tail on top of the PA's fast rise";
    for (name, rise, settle, os, sse) in [
        ("P", None, None, Some("big"), Some(12.0)),
        ("PA", Some(3.11), Some(4.67), Some("0"), None),
        ("PA-I", Some(1.79), Some(3.95), Some("neglectable"), Some(0.0)),
    ] {
        let m = &case(st, name)?.step.metrics;
        let k = format!("t533.{}", name.replace(' ', "_"));
        match rise {
            Some(r) => t.num(
                &format!("{k}.rise"),
                &format!("{name}: rise time 10–90 % (s)"),
                r,
                m.rise_time_s,
                (0.15, 0.0),
                if name == "PA-I" { e_step_i } else { e_step },
            ),
            None => t.text(
                &format!("{k}.rise"),
                &format!("{name}: rise time 10–90 % (s)"),
                "",
                m.rise_time_s,
                "",
            ),
        };
        match settle {
            Some(s) => t.num(
                &format!("{k}.settle"),
                &format!("{name}: settling time ±2 % (s)"),
                s,
                m.settling_time_s,
                (0.15, 0.0),
                if name == "PA-I" { e_step_i } else { e_step },
            ),
            None => t.text(
                &format!("{k}.settle"),
                &format!("{name}: settling time ±2 % (s)"),
                "",
                m.settling_time_s,
                "",
            ),
        };
        match os {
            Some("0") => t.num(&format!("{k}.overshoot"), &format!("{name}: overshoot (%)"), 0.0, m.overshoot_pct, (0.0, 2.0), "relative to its low final value (steady-state error below): without the integrator the PA settles at K·G(0)/(1 + K·G(0))"),
            Some(s) => t.text(&format!("{k}.overshoot"), &format!("{name}: overshoot (%)"), s, m.overshoot_pct, ""),
            None => t.text(&format!("{k}.overshoot"), &format!("{name}: overshoot (%)"), "", m.overshoot_pct, ""),
        };
        match sse {
            Some(e) => t.num(&format!("{k}.sse"), &format!("{name}: steady-state error (%)"), e, m.steady_state_error_pct, (0.0, 1.0), "the P loop's DC gain K·G(0) is small with K_f = 6.5 (E8); the integrator removes it"),
            None => t.text(&format!("{k}.sse"), &format!("{name}: steady-state error (%)"), "neglectable", m.steady_state_error_pct, "model-notes finding 8: without an integrator the error stays K·G(0)-limited"),
        };
    }
    let a = ctx.summary(runs::S6_ACTIVE_V20)?;
    let f_ref = measure::controller_params(&ctx.run(runs::S6_ACTIVE_V20)?.loaded).f_ref;
    t.num(
        "t533.sim.sse",
        "PA-I, 20 m/s run: (F_ref − mean F_ic)/F_ref (%)",
        0.0,
        Some(100.0 * (f_ref - req(a.F_contact_mean, "mean")?) / f_ref),
        (0.0, 1.0),
        "the support kinks are not symmetric about the mean",
    );
    out.push(t);

    let (p, ac) = (ctx.summary(runs::S1_V20)?, a);
    let var = |s: &Summary| -> Res<f64> {
        Ok(req(s.F_contact_max, "max")? - req(s.F_contact_min, "min")?)
    };
    let disp = |key: &str| -> Res<f64> {
        let d = ctx.run(key)?;
        let idx = measure::window(&d.outcome.recorded, d.loaded.scenario.stats_from);
        let (hi, lo) = measure::range_over(&d.outcome.recorded, "pantograph.z_head", &idx)?;
        Ok(1000.0 * (hi - lo))
    };
    let (dp, da) = (disp(runs::S1_V20)?, disp(runs::S6_ACTIVE_V20)?);
    let uplift = |key: &str| -> Res<f64> {
        let d = ctx.run(key)?;
        let rec = &d.outcome.recorded;
        let idx = measure::window(rec, d.loaded.scenario.stats_from);
        let (zh, zw) = (col(rec, "pantograph.z_head")?, col(rec, "catenary.Z_wire")?);
        let (hi, lo) = idx.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &i| {
            (a.max(zh[i] - zw[i]), b.min(zh[i] - zw[i]))
        });
        Ok(1000.0 * (hi - lo))
    };
    let (up, ua) = (uplift(runs::S1_V20)?, uplift(runs::S6_ACTIVE_V20)?);
    let mut t = Table::new(
        "Table 5.3.4 — S6: passive and PA-I at 20 m/s — contact-force variation, actuator force, displacement",
        "Thesis: Table 5.3.4 (variation = max − min of F_ic; F_a range; z4 range) and its text. Ours: runs \
         s1_passive_v20 and s6_active_v20 over the statistics window.",
    );
    let pv = "the passive force here ranges from ≈ 0 to 209 N (Table 3.2.3, 20 m/s max)";
    t.num("t534.passive.var", "passive: F_ic max variation (N)", 142.0, Some(var(p)?), (0.05, 0.0), pv)
        .num("t534.active.var", "PA-I: F_ic max variation (N)", 135.0, Some(var(ac)?), (0.05, 0.0), "PA-I with the §6.3 gains (E8) holds the force far tighter than the thesis's controller")
        .num("t534.var_change", "PA-I vs passive: variation change (%)", -4.9, Some(pct(var(ac)?, var(p)?)), (0.0, 2.0), "as above")
        .num("t534.f_act_min", "PA-I: F_a min (N)", -200.0, ac.F_act_min, (0.15, 0.0), "E9: the wire-slope kink at each support asks the force loop for ≈ −2.4 kN for a moment")
        .num("t534.f_act_max", "PA-I: F_a max (N)", 600.0, ac.F_act_max, (0.15, 0.0), "E9: through the 0.5 m/6 m lever the actuator needs ≈ 12× the force change it makes at the head; after each kink the loop pushes back")
        .num("t534.passive.disp", "passive: z4 max variation (mm)", 42.0, Some(dp), (0.10, 0.0), "z4 follows the wire's 104 mm sag (E2) plus the dynamic uplift; the thesis's 42 mm cannot include the sag (see the uplift rows)")
        .num("t534.active.disp", "PA-I: z4 max variation (mm)", 46.7, Some(da), (0.10, 0.0), "as above: sag plus uplift")
        .num("t534.disp_change", "PA-I vs passive: displacement variation change (%)", 1.0, Some(pct(da, dp)), (0.0, 2.0), "PA-I holds the force, so the head no longer over-lifts the wire after the supports")
        .num("t534.passive.uplift", "passive: uplift z4 − Zc max variation (mm)", 42.0, Some(up), (0.10, 0.0), "the wire's uplift under the head (F/Kc), a reading of the thesis's \"displacement\" without the sag")
        .num("t534.active.uplift", "PA-I: uplift z4 − Zc max variation (mm)", 46.7, Some(ua), (0.10, 0.0), "as above")
        .text("t534.passive.loss", "passive: contact loss (% of time)", "> 0 (zero force at the supports)", p.contact_loss_pct, "E7: none at 20 m/s here")
        .num("t534.active.loss", "PA-I: contact loss (% of time)", 0.0, ac.contact_loss_pct, (0.0, 0.0), "")
        .text("t534.passive.std", "passive: F_ic std (N)", "", p.F_contact_std, "docs/model.md §8 expects the PA-I std well under half the passive one")
        .text("t534.active.std", "PA-I: F_ic std (N)", "", ac.F_contact_std, "");
    out.push(t);
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// S7

pub struct S7 {
    pub tables: Vec<Table>,
    pub checks: Vec<Check>,
    pub timeline: DewireTimeline,
}

pub fn s7(ctx: &Ctx) -> Res<S7> {
    let d = ctx.run(runs::S7_DEWIRE_V14)?;
    let s = &d.outcome.summary;
    let c = measure::controller_params(&d.loaded);
    let p = measure::pantograph_params(&d.loaded);
    let span = measure::span_params(&d.loaded);
    let tl = measure::dewire_timeline(&d.outcome.recorded, c.d_de, p.h_cw)?;
    let dw = s.dewire.as_ref().ok_or("the de-wiring run has no de-wirement summary")?;
    let ev = dw.events.first().ok_or("no de-wirement event")?;
    let mut checks = vec![
        Check {
            name: "a planned de-wirement took place".into(),
            required: "≥ 1 event".into(),
            ours: format!("{} event(s)", dw.n_dewirements),
            pass: dw.n_dewirements >= 1,
        },
        Check {
            name: "the head never touches a wire-free stretch".into(),
            required: "touched_wire_free = false".into(),
            ours: format!("touched_wire_free = {}", dw.touched_wire_free),
            pass: !dw.touched_wire_free,
        },
        Check {
            name: "the head re-engages after the stretch (mode 1 and contact again)".into(),
            required: "reengaged = true".into(),
            ours: format!("reengaged = {}", dw.reengaged),
            pass: dw.reengaged,
        },
    ];
    let window = match (tl.t_gap_start, tl.t_gap_end) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let t_dwt = tl.t_gap_start.map(|g| g - tl.t_start);
    let st_dw_demand = tl.t_demand_at_dde.map(|t| t - tl.t_start);
    let st_dw_head = tl.t_head_90.map(|t| t - tl.t_start);
    let st_rw = match (tl.t_raise, ev.t_recontact) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let t_sc = match (st_dw_demand, st_rw) {
        (Some(a), Some(b)) => Some(a + b),
        _ => None,
    };
    let x_rw = c.x_rewire;
    let zc_rw = span.sag_coefficient() * {
        let s = x_rw.rem_euclid(span.span_length);
        s * s - s * span.span_length
    };
    let e623 = (c.d_de - zc_rw.abs() - c.g_ia) / c.v_a;
    let meets = |v: Option<f64>, ok: fn(f64) -> bool, req: &str| match v {
        Some(x) if ok(x) => format!("meets {req}"),
        Some(_) => format!("misses {req}"),
        None => "not measured".into(),
    };
    let mut t = Table::new(
        "Table 6.2.1 — S7: requirements of the planned de-/re-wiring at 14 m/s",
        format!(
            "Thesis: Table 6.2.1 (requirements) with 6.2.2's values (ST_dw ≈ D_de/v_a + t_av ≈ 0.7 s; ST_drw = \
             L_ws/v = 1.5 s at 20 m/s) and 6.3.5's re-contact impact (≈ 180 N, over-drop 44 mm). Ours: run \
             s7_dewire_v14 (lowering from x = {} m, a 30 m wire-free stretch, raising from x = {} m; D_de = {} m, \
             v_a = {} m/s, G_ia = {} m), times from its recorded series: trigger t = {} s.",
            fmt_num(c.x_dewire),
            fmt_num(c.x_rewire),
            fmt_num(c.d_de),
            fmt_num(c.v_a),
            fmt_num(c.g_ia),
            fmt_num(tl.t_start)
        ),
    );
    t.text("t621.st_drw", "ST_drw, wireless window: wire-free time under the head (s)", "≥ 1.5", window, &meets(window, |x| x >= 1.5, "≥ 1.5 s (30 m at 14 m/s)"))
        .text("t621.t_dwt", "T_dwt, trigger → end of the wire (s)", "≥ 0", t_dwt, &meets(t_dwt, |x| x >= 0.0, "≥ 0"))
        .num("t621.st_dw_demand", "ST_dw, trigger → demand at −D_de (s)", 0.7, st_dw_demand, (0.10, 0.0), &meets(st_dw_demand, |x| x <= 0.7, "≤ 0.7 s: the ramp from the contact point"))
        .num(
            "t621.st_dw_head",
            "ST_dw, trigger → head 90 % of the way to −D_de (s)",
            0.7,
            st_dw_head,
            (0.10, 0.0),
            &format!(
                "{}: the head stops ≈ {} m short of −D_de and creeps in with the integrator (Ti_p 1.96 s) while the loop carries the ≈ {} N holding force (E9); the design's linear step has no such load",
                meets(st_dw_head, |x| x <= 0.7, "≤ 0.7 s"),
                fmt_num(-c.d_de - tl.z_min).trim_start_matches('-'),
                fmt_num(tl.f_hold.unwrap_or(f64::NAN).abs())
            ),
        )
        .text(
            "t621.st_rw",
            "ST_rw, raising start → re-contact (s)",
            "E6.2.3: (D_de − |Zc| − G_ia)/v_a + t_dv",
            st_rw,
            &format!("E6.2.3 with these parameters: {} s before the force loop closes the last G_ia", fmt_num(e623)),
        )
        .text("t621.t_sc", "T_sc = ST_dw (demand) + ST_rw: the actuator's whole process (s)", "≤ 1.5", t_sc, &meets(t_sc, |x| x <= 1.5, "≤ 1.5 s"))
        .text("t621.t_drw", "T_drw, trigger → re-contact (s)", "", ev.t_recontact.map(|r| r - tl.t_start), "includes holding the head down over the stretch")
        .num("t621.depth", "lowest head below the support level (m)", c.d_de + 0.044, Some(tl.depth_below_support), (0.05, 0.0), "no over-drop below D_de here: the head lags the demand (see ST_dw) instead of overshooting it")
        .text("t621.clear_start", "clearance below the wire level when the wire ends (m)", "≥ 0.2 (d_es)", tl.clearance_at_gap_start, &meets(tl.clearance_at_gap_start, |x| x >= 0.2, "d_es ≥ 0.2 m"))
        .text("t621.clear_min", "smallest clearance over the wire-free stretch (m)", "≥ 0.2 (d_es)", tl.clearance_min_in_gap, &meets(tl.clearance_min_in_gap, |x| x >= 0.2, "d_es ≥ 0.2 m"))
        .num("t621.impact", "impact force at re-contact (N, max over 0.5 s)", 180.0, dw.impact_force_max, (0.10, 0.0), "the damped contact (c_w, E7) and the force loop taking over G_ia below the wire soften the landing")
        .text("t621.contact_lost", "trigger → contact lost (s)", "", ev.t_contact_lost.map(|x| x - tl.t_start), "");
    checks.push(Check {
        name: "Table 6.2.1: T_dwt ≥ 0 (head lowering starts before the wire ends)".into(),
        required: "≥ 0 s".into(),
        ours: t_dwt.map_or("n/a".into(), |x| format!("{} s", fmt_num(x))),
        pass: t_dwt.is_some_and(|x| x >= 0.0),
    });
    let mut tables = vec![t];

    let pst = ctx.position;
    let mut t = Table::new(
        "Table 6.3.1 — S7: step responses of PA and PA-I (position loop)",
        format!(
            "Thesis: Table 6.3.1 and 6.3.4's margins (PA: PM 60°, GM 4.84 dB; PA-I: 56°, 4.87 dB at 7.31 rad/s). Ours: \
             the design module's position loop (head out of contact, F_act → z_head at the mid-span release point) \
             with the §6.3 gains (K_p {} N/m, Kr_p {}, Tl_p {} s, Ti_p {} s) and, below, the thesis's K = 2371 N/m.",
            fmt_num(case(pst, "PA-I")?.gains.k),
            fmt_num(case(pst, "PA-I")?.gains.kr),
            fmt_num(case(pst, "PA-I")?.gains.tl),
            fmt_num(case(pst, "PA-I")?.gains.ti)
        ),
    );
    let e8p = "E8: the thesis's K = 2371 N/m crosses this plant at ≈ 2.4 rad/s; the §6.3 gains are its procedure at its own 7.31 rad/s";
    let e8d = "E8: the thesis's procedure (Kr 8 at 7.31 rad/s) re-applied on this plant gives PM ≈ 47–51°, GM ≈ 10 dB; its Nichols reading of its own plant gave 56–60°, 4.8 dB";
    for (name, rise, settle, sse, pm, gm) in [
        ("PA", 0.129, 0.43, 0.05, 60.0, 4.84),
        ("PA-I", 0.129, 0.50, 0.0, 56.0, 4.87),
        ("thesis PA", 0.129, 0.43, 0.05, 60.0, 4.84),
        ("thesis PA-I", 0.129, 0.50, 0.0, 56.0, 4.87),
    ] {
        let a = case(pst, name)?;
        let m = &a.step.metrics;
        let k = format!("t631.{}", name.replace(' ', "_"));
        let why = if name.starts_with("thesis") { e8p } else { e8d };
        t.num(
            &format!("{k}.rise"),
            &format!("{name}: rise time (s)"),
            rise,
            m.rise_time_s,
            (0.10, 0.0),
            why,
        )
        .num(
            &format!("{k}.settle"),
            &format!("{name}: settling time (s)"),
            settle,
            m.settling_time_s,
            (0.15, 0.0),
            why,
        )
        .num(
            &format!("{k}.sse"),
            &format!("{name}: steady-state error (%)"),
            sse,
            m.steady_state_error_pct,
            (0.0, 0.5),
            why,
        )
        .text(
            &format!("{k}.overshoot"),
            &format!("{name}: overshoot (%)"),
            "< 20",
            m.overshoot_pct,
            why,
        )
        .num(
            &format!("{k}.pm"),
            &format!("{name}: PM (°)"),
            pm,
            a.margins.phase_margin_deg,
            (0.10, 2.0),
            why,
        )
        .num(
            &format!("{k}.gm"),
            &format!("{name}: GM (dB)"),
            gm,
            a.margins.gain_margin_db,
            (0.10, 1.0),
            why,
        );
    }
    tables.push(t);

    let a = ctx.summary(runs::S6_ACTIVE_V20)?;
    let force_peak = req(a.F_act_max, "F_act max")?.abs().max(req(a.F_act_min, "F_act min")?.abs());
    let dw_peak = req(dw.F_act_max, "F_act max")?.abs().max(req(dw.F_act_min, "F_act min")?.abs());
    let mut t = Table::new(
        "Table 6.4.1 — S7: highest actuation force and speed in both control modes",
        "Thesis: Table 6.4.1 and 6.3.5's text (down/up forces both ≈ 380 N; head speeds 440 mm/s down, 484 mm/s \
         up). Ours: force control = s6_active_v20's window (mode 1); de-/re-wiring = s7_dewire_v14's mode 2/3 \
         samples (the run summary's dewire record). v_act is the actuator's stroke speed ż3·(d_ap/L_pb)·cos θ \
         (docs/model.md §4.3); v_head the head's.",
    );
    t.num("t641.force.f", "force control: highest |F_act| (N)", 600.0, Some(force_peak), (0.10, 0.0), "E9: the support kink (≈ −2.4 kN) and the lever d_ap/L_pb = 1/12")
        .num("t641.dewire.f", "de-/re-wiring: highest |F_act| (N)", 380.0, Some(dw_peak), (0.10, 0.0), "E9: the preload stays on the lowered head (E4), so holding it takes ≈ 1020 N; the thesis's E6.2.1 drops it")
        .num("t641.force.v_act", "force control: highest actuator speed |v_act| (mm/s)", 23.0, a.v_act_max.map(|v| 1000.0 * v), (0.15, 0.0), "the thesis's 23 mm/s is an actuator speed (the head moves ≈ 12× faster)")
        .num("t641.dewire.v_head", "de-/re-wiring: highest head speed |v_head| (mm/s)", 445.0, Some(1000.0 * dw.v_head_max), (0.15, 0.0), "the thesis's 445 mm/s is the head's (v_a = 0.5 m/s); ours overshoots the raising ramp (next rows)")
        .text("t641.dewire.v_act", "de-/re-wiring: highest actuator speed |v_act| (mm/s)", "", dw.v_act_max.map(|v| 1000.0 * v), "at the actuator: the head speed × (d_ap/L_pb)·cos θ")
        .text("t641.force.v_head", "force control: highest head speed |v_head| (mm/s)", "", a.v_head_max.map(|v| 1000.0 * v), "")
        .num("t641.dewire.f_down", "de-/re-wiring: F_act min, drawing down (N)", -380.0, dw.F_act_min, (0.10, 0.0), "E9 (holding ≈ 1020 N) and the start of the lowering ramp")
        .num("t641.dewire.f_up", "de-/re-wiring: F_act max, lifting up (N)", 380.0, dw.F_act_max, (0.10, 0.0), "E9: the loop first stops the falling head, then lifts it")
        .num("t641.dewire.v_down", "de-/re-wiring: head speed down (mm/s)", -440.0, Some(1000.0 * tl.v_head_down), (0.10, 0.0), "")
        .num("t641.dewire.v_up", "de-/re-wiring: head speed up (mm/s)", 484.0, Some(1000.0 * tl.v_head_up), (0.10, 0.0), "the raising ramp (v_a = 0.5 m/s) overshoots: the PA-I position loop's step overshoots ≈ 34 % (Table 6.3.1)")
        .text("t641.force.dfdt", "force control: highest |dF_act/dt| (N/s)", "", a.dF_act_dt_max, "at the support kinks")
        .text("t641.dewire.dfdt", "de-/re-wiring: highest |dF_act/dt| (N/s)", "", Some(tl.df_dt_max), "at the mode switches and the ramp's corners");
    tables.push(t);
    Ok(S7 { tables, checks, timeline: tl })
}

// ---------------------------------------------------------------------------------------------
// Actuator sizing

/// Margin applied to the measured peaks for a rating.
pub const RATING_MARGIN: f64 = 1.25;

pub fn sizing(ctx: &Ctx, tl: &DewireTimeline) -> Res<(String, Table)> {
    let a = ctx.run(runs::S6_ACTIVE_V20)?;
    let dw = ctx.run(runs::S7_DEWIRE_V14)?;
    let pp = measure::pantograph_params(&a.loaded);
    let idx_force = measure::window(&a.outcome.recorded, a.loaded.scenario.stats_from);
    let force: Duty = measure::duty(&a.outcome.recorded, &idx_force, pp.d_ap, pp.l_pb)?;
    let mode = col(&dw.outcome.recorded, "controller.mode")?;
    let idx_dw: Vec<usize> =
        (0..mode.len()).filter(|&i| mode[i] == 2.0 || mode[i] == 3.0).collect();
    let pd = measure::pantograph_params(&dw.loaded);
    let dewire: Duty = measure::duty(&dw.outcome.recorded, &idx_dw, pd.d_ap, pd.l_pb)?;
    let idx_dw_force = measure::window(&dw.outcome.recorded, dw.loaded.scenario.stats_from);
    let after: Duty = measure::duty(&dw.outcome.recorded, &idx_dw_force, pd.d_ap, pd.l_pb)?;
    let f_act_max = measure::controller_params(&dw.loaded).f_act_max;
    let mut md = String::from(
        "Duty per mode (from the runs; F_act·v_act is the power the actuator term delivers, docs/model.md §4.3; stroke: the range of \
         the actuator point's displacement z_boom·d_ap/L_pb and of ∫v_act dt):\n\n\
         | mode | F_act max (N) | F_act min (N) | F_act RMS (N) | max dF/dt (N/s) | max v_head (mm/s) | max v_act (mm/s) | stroke z_boom·d_ap/L_pb (mm) | stroke ∫v_act (mm) | head travel (mm) | max F·v (W) |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for (label, d) in [
        ("force control, 20 m/s (s6_active_v20, window)", &force),
        ("de-/re-wiring, 14 m/s (s7_dewire_v14, modes 2/3)", &dewire),
        ("force control after re-contact, 14 m/s (s7_dewire_v14, window)", &after),
    ] {
        let _ = writeln!(
            md,
            "| {label} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            fmt_num(d.f_max),
            fmt_num(d.f_min),
            fmt_num(d.f_rms),
            fmt_num(d.df_dt_max),
            fmt_num(1000.0 * d.v_head_max),
            fmt_num(1000.0 * d.v_act_max),
            fmt_num(1000.0 * d.stroke_boom),
            fmt_num(1000.0 * d.stroke_integral),
            fmt_num(1000.0 * d.head_travel),
            fmt_num(d.power_max)
        );
    }
    let all = [&force, &dewire, &after];
    // The re-contact transient runs into the limit F_act_max: its force says only "at least the
    // limit", so the force rating comes from the two unsaturated duties.
    let peak_f =
        [&force, &dewire].iter().map(|d| d.f_max.abs().max(d.f_min.abs())).fold(0.0, f64::max);
    let peak_v = all.iter().map(|d| d.v_act_max).fold(0.0, f64::max);
    let peak_stroke = all.iter().map(|d| d.stroke_boom.max(d.stroke_integral)).fold(0.0, f64::max);
    let peak_p = all.iter().map(|d| d.power_max).fold(0.0, f64::max);
    let peak_rate = all.iter().map(|d| d.df_dt_max).fold(0.0, f64::max);
    let peak_vh = all.iter().map(|d| d.v_head_max).fold(0.0, f64::max);
    let travel = all.iter().map(|d| d.head_travel).fold(0.0, f64::max);
    let cont = all.iter().map(|d| d.f_rms).fold(0.0, f64::max);
    let mut t = Table::new(
        "Actuator sizing — the rating the runs call for (analogue of Tables 6.4.1–6.4.2)",
        format!(
            "Thesis: Table 6.4.2 (selected actuator: 575 N dynamic load, 500 mm/s, 800 mm stroke). Ours: the largest \
             value over the duties above × {RATING_MARGIN} (a 25 % margin), at the actuator (its point d_ap from \
             the pivot); the force rating from the two unsaturated duties (the re-contact transient saturates at F_act_max)."
        ),
    );
    let e9 = "E9: the held-down head needs ≈ 1020 N and the support kink ≈ −2.4 kN, both above the thesis's 575 N";
    t.num("sizing.force", "peak force rating (N)", 575.0, Some(RATING_MARGIN * peak_f), (0.10, 0.0), e9)
        .text("sizing.force_cont", "continuous force (largest RMS over a mode) (N)", "", Some(cont), "sets the thermal rating; the holding force dominates the de-wired stretch")
        .num("sizing.speed", "speed rating at the actuator (mm/s)", 500.0, Some(1000.0 * RATING_MARGIN * peak_v), (0.10, 0.0), "the thesis rated the actuator for the head's speed (v_a = 0.5 m/s); at d_ap = 0.5 m on a 6 m boom the actuator moves ≈ 12× slower")
        .num("sizing.stroke", "stroke rating (mm)", 800.0, Some(1000.0 * RATING_MARGIN * peak_stroke), (0.10, 0.0), "the thesis's ±400 mm is head travel; at the actuator point the boom's motion is d_ap/L_pb of it")
        .num("sizing.head_speed", "head speed the drive must give (mm/s)", 500.0, Some(1000.0 * RATING_MARGIN * peak_vh), (0.10, 0.0), "the raising overshoot and the re-contact rebound of the head exceed v_a = 0.5 m/s")
        .num("sizing.head_travel", "head travel (mm)", 800.0, Some(1000.0 * RATING_MARGIN * travel), (0.10, 0.0), "the thesis's 800 mm (±400) allows for the mounting plane and static displacement too; the runs move the head over D_de and the sag")
        .text("sizing.power", "peak mechanical power F·v (W)", "575 N × 0.5 m/s = 288 (implied)", Some(RATING_MARGIN * peak_p), "")
        .text("sizing.rate", "force rate dF/dt (N/s)", "", Some(RATING_MARGIN * peak_rate), "a force-controlled (current-controlled) drive must slew this fast at the support kinks")
        .text("sizing.hold", "holding force over the wire-free stretch (N, mean F_act)", "380 (E6.2.1 drops the preload)", tl.f_hold, "E9: ≈ 1020 N, the preload F_static through the 0.5 m/6 m lever")
        .text("sizing.kink", "support-kink force in force control at 20 m/s (N, F_act min)", "−200 (Table 5.3.4)", Some(force.f_min), "E9: ≈ −2.4 kN for a moment at each support")
        .text("sizing.saturated", "force control after re-contact: F_act min (N)", "", Some(after.f_min), &format!("the re-contact transient reaches the limit F_act_max = {} N", fmt_num(f_act_max)));
    t.note(format!(
        "Finding (docs/model.md E9): holding the lowered head takes {} N (pulling down) here (≈ 1020 N expected) and the support kink asks for {} N \
         (≈ −2.4 kN expected) — both above the thesis's 575 N actuator (Table 6.4.2). F_act_max defaults to 3000 N so the default \
         loop does not saturate; with a 575 N actuator the anti-windup keeps the loop stable but the mean force drifts above F_ref.",
        fmt_num(tl.f_hold.unwrap_or(f64::NAN).abs()),
        fmt_num(force.f_min)
    ));
    Ok((md, t))
}
