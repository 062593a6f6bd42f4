//! design_<mode>.md, the thesis's reference numbers and E8's robustness sweep.

use std::fmt::Write as _;

use actccs_model::controller::Gains;
use serde::Serialize;

use super::analysis::{analyse, procedure, Analysis};
use super::plant::{linearize, Mode, PlantSpec, E8_B3};
use super::{DesignOptions, Study, THESIS_FORCE, THESIS_FORCE_WC, THESIS_POSITION_WC};

/// What the thesis prints for one controller (None where it gives nothing).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThesisValues {
    pub phase_margin_deg: Option<f64>,
    pub gain_margin_db: Option<f64>,
    pub crossover_rad_s: Option<f64>,
    pub rise_time_s: Option<f64>,
    pub settling_time_s: Option<f64>,
    pub overshoot_pct: Option<f64>,
    pub steady_state_error_pct: Option<f64>,
    /// Where the numbers are and what is only said in words.
    pub note: &'static str,
}

/// Table 5.3.2/5.3.3 (force) and 6.3.4/Table 6.3.1 (position), for the thesis's gains.
pub fn thesis_values(mode: Mode, name: &str) -> Option<ThesisValues> {
    let v = |pm, gm, wc, rise, settle, os, sse, note| ThesisValues {
        phase_margin_deg: pm,
        gain_margin_db: gm,
        crossover_rad_s: wc,
        rise_time_s: rise,
        settling_time_s: settle,
        overshoot_pct: os,
        steady_state_error_pct: sse,
        note,
    };
    match (mode, name) {
        (Mode::Force, "thesis P") => Some(v(
            Some(3.98),
            Some(3.53),
            None,
            None,
            None,
            None,
            Some(12.0),
            "Table 5.3.2; 5.3.4 text: \"a big overshoot\", steady-state error 12 %",
        )),
        (Mode::Force, "thesis PA") => Some(v(
            Some(61.1),
            Some(16.3),
            None,
            Some(3.11),
            Some(4.67),
            Some(0.0),
            None,
            "Tables 5.3.2, 5.3.3 (steady-state error \"neglectable\"); from the nonlinear Simulink model",
        )),
        (Mode::Force, "thesis PA-I") => Some(v(
            Some(53.3),
            Some(29.8),
            None,
            Some(1.79),
            Some(3.95),
            None,
            Some(0.0),
            "Tables 5.3.2, 5.3.3 (overshoot \"neglectable\"); no Ti given",
        )),
        (Mode::Position, "thesis PA") => Some(v(
            Some(60.0),
            Some(4.84),
            Some(THESIS_POSITION_WC),
            Some(0.129),
            Some(0.43),
            None,
            Some(0.05),
            "6.3.4 text and Table 6.3.1 (overshoot < 20 %); the same text also says the GM is infinite",
        )),
        (Mode::Position, "thesis PA-I") => Some(v(
            Some(56.0),
            Some(4.87),
            Some(THESIS_POSITION_WC),
            Some(0.129),
            Some(0.50),
            None,
            Some(0.0),
            "6.3.4 text and Table 6.3.1; no Ti given",
        )),
        _ => None,
    }
}

/// One line of E8's robustness sweep (force mode, margins of the unfiltered and filtered loop).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    pub c_w: f64,
    pub k_wire: f64,
    /// The procedure's K at the options' ωc on this plant.
    pub k_designed: f64,
    pub defaults: SweepCell,
    pub defaults_filtered: SweepCell,
    pub thesis_pa: SweepCell,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepCell {
    pub phase_margin_deg: Option<f64>,
    pub gain_margin_db: Option<f64>,
    pub crossover_rad_s: Option<f64>,
    pub stable: bool,
}

fn cell(a: &Analysis, filtered: bool) -> SweepCell {
    let (m, stable) = if filtered {
        (&a.margins, a.stable)
    } else {
        (&a.margins_unfiltered, a.stable_unfiltered)
    };
    SweepCell {
        phase_margin_deg: m.phase_margin_deg,
        gain_margin_db: m.gain_margin_db,
        crossover_rad_s: m.crossover_rad_s,
        stable,
    }
}

/// The wire stiffnesses of E8's sweep (N/m).
pub const SWEEP_K_WIRE: [f64; 5] = [1000.0, 1500.0, 2000.0, 2500.0, 3000.0];
pub const SWEEP_C_W: [f64; 2] = [0.0, 120.0];

/// E8's sweep with the options' gains and filter (the filtered cell uses tau_meas, 0.01 s by
/// default).
pub fn sweep(options: &DesignOptions) -> Result<Vec<SweepRow>, String> {
    let tau = options.controller.tau_meas.max(0.0);
    let g = options.controller.force_gains();
    let mut rows = Vec::new();
    for &c_w in &SWEEP_C_W {
        for &k_wire in &SWEEP_K_WIRE {
            let mut spec = options.plant.clone();
            spec.mode = Mode::Force;
            spec.c_w = c_w;
            spec.k_wire = k_wire;
            let plant = linearize(&spec)?;
            let d = analyse(&plant, g, tau)?;
            let t = analyse(&plant, THESIS_FORCE, tau)?;
            let pr = procedure(&plant, options.wc, options.kr(), options.delta_deg, 0.0)?;
            rows.push(SweepRow {
                c_w,
                k_wire,
                k_designed: pr.pa.k,
                defaults: cell(&d, false),
                defaults_filtered: cell(&d, true),
                thesis_pa: cell(&t, false),
            });
        }
    }
    Ok(rows)
}

fn f(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.digits$}"),
        Some(_) => "∞".into(),
        None => "—".into(),
    }
}

fn gm(v: Option<f64>) -> String {
    v.map_or_else(|| "∞".into(), |x| format!("{x:.2}"))
}

fn gains_cell(g: &Gains) -> (String, String, String, String) {
    let ti = if g.ti > 0.0 { format!("{:.3}", g.ti) } else { "—".into() };
    let tl = if g.tl > 0.0 { format!("{:.4}", g.tl) } else { "—".into() };
    (format!("{:.4}", g.k), format!("{}", g.kr), tl, ti)
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "**no**"
    }
}

/// The "why" of a controller's row: why our numbers differ from the thesis's.
fn why(st: &Study, name: &str) -> String {
    let (thesis_g_db, thesis_phase) = match st.options.mode() {
        Mode::Force => (-46.0, -176.0),
        Mode::Position => (-76.5, -171.0),
    };
    let p = &st.procedure_at_thesis_wc;
    let diff = p.plant_gain_db - thesis_g_db;
    match (st.options.mode(), name) {
        (_, n) if n.starts_with("thesis") => format!(
            "the thesis read G(jωlc) = {thesis_g_db} dB, {thesis_phase}° at ωlc = {} rad/s; this plant has {:.1} dB, {:.0}° there \
             ({:.1} dB {}), so the thesis's K puts the crossover at {} rad/s instead of ωlc",
            p.wc,
            p.plant_gain_db,
            p.plant_phase_deg,
            diff.abs(),
            if diff > 0.0 { "higher" } else { "lower" },
            st.cases.iter().find(|c| c.name == name).and_then(|c| c.analysis.margins_unfiltered.crossover_rad_s).map_or("—".into(), |w| format!("{w:.1}")),
        ),
        (_, "P") => "reference: the §6.3 K alone (Kr = 1, no Ti)".into(),
        (_, n) if n.starts_with("designed") => "same procedure as the thesis, applied to this plant".into(),
        _ => "§6.3 default, re-derived per E8 (the thesis has no such row)".into(),
    }
}

/// The "why" of a step-table row.
fn step_why(st: &Study, c: &super::Case) -> String {
    let a = &c.analysis;
    if !a.stable {
        return "unstable closed loop: no metrics".into();
    }
    let g0 = st.plant.ss.dc_gain().unwrap_or(f64::NAN);
    let slowest = a.poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    let mut parts = Vec::new();
    if a.gains.ti <= 0.0 {
        parts.push(format!(
            "no integrator: error 1/(1 + K·G(0)) with G(0) = {:.1} dB, K·G(0) = {:.2}",
            20.0 * g0.abs().log10(),
            a.gains.k * g0
        ));
        if a.gains.kr > 1.0 {
            parts.push(format!(
                "the lead's high-frequency gain K·Kr = {:.1} kicks the output first",
                a.gains.k * a.gains.kr
            ));
        }
    } else {
        parts.push(format!(
            "slowest closed-loop pole {slowest:.3} 1/s (the integrator's) sets the settling"
        ));
    }
    if a.step.metrics.settling_time_s.is_none() {
        parts.push(format!(
            "not settled within {:.0} s (lightly damped mode)",
            a.step.metrics.t_end_s
        ));
    }
    if let Some(t) = &c.thesis {
        parts.push(format!("thesis: {}", t.note));
    }
    parts.join("; ")
}

/// design_<mode>.md.
pub fn markdown(st: &Study) -> String {
    let mode = st.options.mode();
    let op = &st.plant.op;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Practical design, {} loop (thesis {})\n",
        mode.name(),
        if mode == Mode::Force { "5.3.4" } else { "6.3.4" }
    );
    let _ = writeln!(s, "Generated by `actccs design --mode {}`. Plant: `actccs-model`'s pantograph linearized numerically (central differences of `pantograph::derivatives`) at mid-span.\n", mode.name());
    // Operating point
    let _ = writeln!(s, "## Plant and operating point\n");
    let _ = writeln!(s, "| quantity | value |\n| --- | --- |");
    let rows: Vec<(&str, String)> = vec![
        (
            "mode",
            match mode {
                Mode::Force => {
                    "force: head in contact, F_applied = F_static + K_wire·(z4 − Z_wire) + c_w·ż4; output F_contact"
                        .into()
                }
                Mode::Position => {
                    "position: head out of contact (no wire force), wire present above it; output z_head".into()
                }
            },
        ),
        ("Z_wire = Zc(L/2) (m)", format!("{:.5}", op.z_wire)),
        ("K_wire (N/m)", format!("{}", op.k_wire)),
        ("c_w (N·s/m)", format!("{}", op.c_w)),
        ("F_static (N)", format!("{:.3}", op.f_static)),
        ("z3, z4 (m)", format!("{:.5}, {:.5}", op.z3, op.z4)),
        ("F_act at the point (N)", format!("{:.2}", op.f_act)),
        ("F_contact at the point (N)", format!("{:.3}", op.f_contact)),
        ("h_head (m), θ (deg)", format!("{:.4}, {:.2}", op.h_head, op.theta_deg)),
        (
            "measurement filter in the loop",
            if st.options.tau() > 0.0 {
                format!("tau_meas = {} s", st.options.tau())
            } else {
                "none".into()
            },
        ),
    ];
    for (k, v) in rows {
        let _ = writeln!(s, "| {k} | {v} |");
    }
    let ss = &st.plant.ss;
    let _ = writeln!(s, "\nStates [z3, ż3, z4, ż4], input F_act:\n\n```text");
    for i in 0..4 {
        let row: Vec<String> = (0..4).map(|j| format!("{:>12.5e}", ss.a[(i, j)])).collect();
        let _ = writeln!(s, "A[{i}] = {}    B[{i}] = {:>11.4e}", row.join(" "), ss.b[i]);
    }
    let c: Vec<String> = ss.c.iter().map(|v| format!("{v:.5e}")).collect();
    let _ = writeln!(s, "C    = [{}]\n```\n", c.join(", "));
    let _ = writeln!(s, "Open-loop poles:\n");
    let _ = writeln!(s, "| pole | ω_n (rad/s) | ζ |\n| --- | --- | --- |");
    for p in ss.poles().iter().filter(|p| p.im >= 0.0) {
        let wn = p.norm();
        let _ = writeln!(s, "| {:.4} {:+.4}j | {:.3} | {:.4} |", p.re, p.im, wn, -p.re / wn);
    }
    let _ = writeln!(
        s,
        "\nDC gain G(0) = {:.5e} ({:.1} dB).\n",
        ss.dc_gain().unwrap_or(f64::NAN),
        20.0 * ss.dc_gain().unwrap_or(f64::NAN).abs().log10()
    );

    // Procedure
    let pr = &st.procedure;
    let _ = writeln!(s, "## The thesis's procedure (5.3.4) on this plant\n");
    let _ = writeln!(s, "Kr = {}, maximum lead asin((Kr − 1)/(Kr + 1)) = {:.1}°, centre gain 20·log10 √Kr = {:.2} dB; the lead is centred on the target crossover ωc: Tl = 1/(ωc·√Kr); K makes |C·G(jωc)| = 1 for the PA{}; Ti = 1/(ωc·tan δ), δ = {}°.\n",
        pr.kr, pr.max_lead_deg, pr.centre_gain_db, if pr.tau > 0.0 { " (with the filter)" } else { " (no filter, as the thesis and E8)" }, pr.delta_deg);
    let _ = writeln!(s, "| ωc (rad/s) | G(jωc) (dB) | ∠G(jωc) (deg) | K | Tl (s) | Ti (s) | PA phase at ωc (deg) |\n| --- | --- | --- | --- | --- | --- | --- |");
    let both = [&st.procedure, &st.procedure_at_thesis_wc];
    for p in if st.procedure.wc == st.procedure_at_thesis_wc.wc { &both[..1] } else { &both[..] } {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.1} | {:.4} | {:.4} | {:.3} | {:.1} |",
            p.wc,
            p.plant_gain_db,
            p.plant_phase_deg,
            p.pa.k,
            p.pa.tl,
            p.pai.ti,
            p.plant_phase_deg + p.max_lead_deg
        );
    }
    let (thesis_db, thesis_phase, thesis_k) = match mode {
        Mode::Force => (-46.0, -176.0, 59.6),
        Mode::Position => (-76.5, -171.0, 2371.0),
    };
    let _ = writeln!(s, "\nThe thesis read {thesis_db} dB, {thesis_phase}° at ωlc = {} rad/s on its Nichols chart (Fig. {}) and got K = {thesis_k}{}.\n",
        if mode == Mode::Force { THESIS_FORCE_WC } else { THESIS_POSITION_WC }, if mode == Mode::Force { "5.3.4" } else { "6.3.6" },
        if st.procedure.wc == st.procedure_at_thesis_wc.wc { "" } else { "; the second row is the same procedure at that ωlc on this plant" });

    // Margins
    let filt = st.options.tau() > 0.0;
    let _ = writeln!(s, "## Margins\n");
    let _ = writeln!(s, "Configured loop{}. GM: of several −180° crossings the one nearest 0 dB (negative: the loop goes unstable if the gain is *lowered* that much); ∞: no crossing. PM: at the highest gain crossover (the loop's bandwidth; the lightly damped boom mode adds low-frequency crossings near the positive real axis, listed in the JSON).\n",
        if filt { format!(" = with the measurement filter (tau_meas = {} s); \"unfiltered\" = without it", st.options.tau()) } else { " (no measurement filter in this loop)".into() });
    let _ = writeln!(s, "| controller | K | Kr | Tl (s) | Ti (s) | PM (deg) | GM (dB) | ωc (rad/s) | ω180 (rad/s) | stable | PM unfilt. | GM unfilt. | ωc unfilt. | stable unfilt. | thesis PM | thesis GM | why |");
    let _ = writeln!(
        s,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for c in &st.cases {
        let a = &c.analysis;
        let (k, kr, tl, ti) = gains_cell(&a.gains);
        let (m, u) = (&a.margins, &a.margins_unfiltered);
        let t = c.thesis.as_ref();
        let _ = writeln!(
            s,
            "| {} | {k} | {kr} | {tl} | {ti} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.name,
            f(m.phase_margin_deg, 1),
            gm(m.gain_margin_db),
            f(m.crossover_rad_s, 2),
            f(m.phase_crossover_rad_s, 2),
            yes(a.stable),
            f(u.phase_margin_deg, 1),
            gm(u.gain_margin_db),
            f(u.crossover_rad_s, 2),
            yes(a.stable_unfiltered),
            f(t.and_then(|t| t.phase_margin_deg), 2),
            f(t.and_then(|t| t.gain_margin_db), 2),
            why(st, &c.name)
        );
    }
    // Poles
    let _ = writeln!(s, "\n## Closed-loop poles (configured loop)\n");
    let _ = writeln!(
        s,
        "| controller | poles (upper half-plane and real) | slowest |\n| --- | --- | --- |"
    );
    for c in &st.cases {
        let ps: Vec<String> = c
            .analysis
            .poles
            .iter()
            .filter(|p| p.im >= 0.0)
            .map(|p| {
                if p.im > 0.0 {
                    format!("{:.3}±{:.3}j", p.re, p.im)
                } else {
                    format!("{:.3}", p.re)
                }
            })
            .collect();
        let slowest = c.analysis.poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
        let _ = writeln!(s, "| {} | {} | {:.4} |", c.name, ps.join(", "), slowest);
    }
    // Step
    let _ = writeln!(
        s,
        "\n## Closed-loop step response (reference → {}, linear, configured loop)\n",
        if mode == Mode::Force { "F_contact" } else { "z_head" }
    );
    let _ = writeln!(s, "| controller | rise 10–90 % (s) | settling 2 % (s) | overshoot (%) | steady-state error (%) | thesis rise | thesis settling | thesis overshoot | thesis error | why |");
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for c in &st.cases {
        let m = &c.analysis.step.metrics;
        let t = c.thesis.as_ref();
        let why = step_why(st, c);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.name,
            f(m.rise_time_s, 3),
            f(m.settling_time_s, 3),
            f(m.overshoot_pct, 1),
            f(m.steady_state_error_pct, 2),
            f(t.and_then(|t| t.rise_time_s), 3),
            f(t.and_then(|t| t.settling_time_s), 2),
            f(t.and_then(|t| t.overshoot_pct), 0),
            f(t.and_then(|t| t.steady_state_error_pct), 2),
            why
        );
    }
    let _ = writeln!(s, "\nThe thesis's step figures come from its nonlinear Simulink model at 20 m/s (5.3.3), ours from the linear loop at the mid-span point, so only their order is comparable.\n");

    if !st.sweep.is_empty() {
        let _ = writeln!(s, "## E8's sweep: wire stiffness and contact damping\n");
        let _ = writeln!(s, "§6.3 force gains (PA-I, K_f = {}, Tl_f = {}, Ti_f = {}) without and with the filter (tau_meas = {} s), the thesis's PA (K 59.6, Kr 12, Tl 0.0126) without it, and the K the procedure gives at ωc = {} rad/s on each plant.\n",
            st.options.controller.k_f, st.options.controller.tl_f, st.options.controller.ti_f, st.options.controller.tau_meas, st.options.wc);
        let _ = writeln!(s, "| c_w | K_wire | PA-I PM | PA-I GM | PA-I ωc | PA-I stable | filtered PM | filtered GM | filtered stable | thesis PA PM | thesis PA GM | thesis PA ωc | thesis PA stable | K designed |");
        let _ = writeln!(
            s,
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        for r in &st.sweep {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} |",
                r.c_w,
                r.k_wire,
                f(r.defaults.phase_margin_deg, 1),
                gm(r.defaults.gain_margin_db),
                f(r.defaults.crossover_rad_s, 2),
                yes(r.defaults.stable),
                f(r.defaults_filtered.phase_margin_deg, 1),
                gm(r.defaults_filtered.gain_margin_db),
                yes(r.defaults_filtered.stable),
                f(r.thesis_pa.phase_margin_deg, 1),
                gm(r.thesis_pa.gain_margin_db),
                f(r.thesis_pa.crossover_rad_s, 1),
                yes(r.thesis_pa.stable),
                r.k_designed
            );
        }
        s.push('\n');
    }
    s.push_str(&e8_section(st));
    s
}

/// E8's claims beside ours.
fn e8_section(st: &Study) -> String {
    let mut s = String::new();
    let rows = match e8_comparison(st) {
        Ok(r) => r,
        Err(e) => return format!("## docs/model.md E8 against this tool\n\nnot computed: {e}\n"),
    };
    let _ = writeln!(s, "## docs/model.md E8 against this tool\n");
    let _ = writeln!(s, "Computed with E8's settings (b3 = {E8_B3} N·s/m, Table 3.2.2's boom damper, the default before E24; c_w, K_wire, tau_meas as the claim says) and every other parameter as given to this run.\n");
    let _ =
        writeln!(s, "| claim (E8) | E8 | ours | agrees | why |\n| --- | --- | --- | --- | --- |");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            r.claim,
            r.e8,
            r.ours,
            if r.agrees { "yes" } else { "**no**" },
            r.why
        );
    }
    s.push('\n');
    s
}

/// One of E8's statements and what this tool finds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct E8Row {
    pub claim: String,
    pub e8: String,
    pub ours: String,
    pub agrees: bool,
    pub why: String,
}

/// E8 measured the margins without the filter except where it says tau_meas = 0.01 s.
pub const E8_TAU: f64 = 0.01;

fn range_of(v: impl Iterator<Item = Option<f64>>) -> (f64, f64) {
    v.flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)))
}

fn within(x: Option<f64>, target: f64, tol: f64) -> bool {
    x.is_some_and(|x| (x - target).abs() <= tol)
}

/// `spec` with E8's boom damper (Table 3.2.2's b3, the default before E24), on which E8's
/// claims were measured.
fn with_e8_b3(mut spec: PlantSpec) -> PlantSpec {
    spec.pantograph.b3 = E8_B3;
    spec
}

/// (claim, E8's value, ours, agrees, why) for the mode at hand, each computed on a plant with
/// E8's b3, c_w and K_wire and everything else as in `st.options`.
pub fn e8_comparison(st: &Study) -> Result<Vec<E8Row>, String> {
    let o = &st.options;
    let plant_at = |c_w: f64, k_wire: f64| {
        let mut spec = with_e8_b3(o.plant.clone());
        spec.c_w = c_w;
        spec.k_wire = k_wire;
        linearize(&spec)
    };
    let mut rows = Vec::new();
    let row = |claim: &str, e8: &str, ours: String, agrees: bool, why: &str| E8Row {
        claim: claim.into(),
        e8: e8.into(),
        ours,
        agrees,
        why: why.into(),
    };
    match o.mode() {
        Mode::Force => {
            let g = o.controller.force_gains();
            let mut cells = Vec::new();
            for &c_w in &SWEEP_C_W {
                for &k in &SWEEP_K_WIRE {
                    let p = plant_at(c_w, k)?;
                    cells.push((c_w, k, analyse(&p, g, 0.0)?, analyse(&p, THESIS_FORCE, 0.0)?));
                }
            }
            let at = |c_w: f64, k: f64| {
                cells.iter().find(|c| c.0 == c_w && c.1 == k).expect("in the sweep")
            };
            let d0 = &at(0.0, 2000.0).2;
            let m = &d0.margins_unfiltered;
            rows.push(row(
                "§6.3 gains, c_w = 0, K_wire = 2000, no filter",
                "PM ≈ 51°, GM ≈ 7.6 dB",
                format!(
                    "PM {}°, GM {} dB, ωc {} rad/s",
                    f(m.phase_margin_deg, 1),
                    gm(m.gain_margin_db),
                    f(m.crossover_rad_s, 2)
                ),
                within(m.phase_margin_deg, 51.0, 2.0) && within(m.gain_margin_db, 7.6, 0.5),
                "same plant, same gains",
            ));
            for (c_w, e8, lo_pm, hi_pm, lo_gm, hi_gm) in [
                (0.0, "PM 45–52°, GM 5.2–12.3 dB", 45.0, 52.0, 5.2, 12.3),
                (120.0, "PM 78–104°, GM 12–14.5 dB", 78.0, 104.0, 12.0, 14.5),
            ] {
                let sel: Vec<_> = cells.iter().filter(|c| c.0 == c_w).collect();
                let pm = range_of(sel.iter().map(|c| c.2.margins_unfiltered.phase_margin_deg));
                let gmr = range_of(sel.iter().map(|c| c.2.margins_unfiltered.gain_margin_db));
                rows.push(row(
                    &format!("§6.3 gains, c_w = {c_w}, K_wire 1000…3000, no filter"),
                    e8,
                    format!("PM {:.1}–{:.1}°, GM {:.2}–{:.2} dB", pm.0, pm.1, gmr.0, gmr.1),
                    (pm.0 - lo_pm).abs() <= 2.0
                        && (pm.1 - hi_pm).abs() <= 2.0
                        && (gmr.0 - lo_gm).abs() <= 0.5
                        && (gmr.1 - hi_gm).abs() <= 0.5,
                    "same plant, same gains",
                ));
            }
            for (c_w, e8, pm_t, gm_t) in [
                (0.0, "PM ≈ 45°, GM ≈ 10.7 dB", 45.0, 10.7),
                (120.0, "PM ≈ 82°, GM ≈ 10.3 dB", 82.0, 10.3),
            ] {
                let a = analyse(&plant_at(c_w, 2000.0)?, g, E8_TAU)?;
                let m = &a.margins;
                rows.push(row(
                    &format!(
                        "§6.3 gains, c_w = {c_w}, K_wire = 2000, tau_meas = 0.01 s in the loop"
                    ),
                    e8,
                    format!(
                        "PM {}°, GM {} dB, stable {}",
                        f(m.phase_margin_deg, 1),
                        gm(m.gain_margin_db),
                        a.stable
                    ),
                    a.stable
                        && within(m.phase_margin_deg, pm_t, 2.0)
                        && within(m.gain_margin_db, gm_t, 0.5),
                    "same plant, same gains, first-order filter in the feedback path",
                ));
            }
            let t0: Vec<_> = cells.iter().filter(|c| c.0 == 0.0).collect();
            let wc = range_of(t0.iter().map(|c| c.3.margins_unfiltered.crossover_rad_s));
            let any_stable = t0.iter().any(|c| c.3.stable_unfiltered);
            rows.push(row(
                "thesis gains (59.6, 12, 0.0126), c_w = 0, K_wire 1000…3000",
                "unstable at every K_wire, crossover 50–61 rad/s",
                format!("{}, crossover {:.1}–{:.1} rad/s", if any_stable { "stable somewhere" } else { "unstable at every K_wire" }, wc.0, wc.1),
                !any_stable && (wc.0 - 50.0).abs() <= 1.0 && (wc.1 - 61.0).abs() <= 1.0,
                "the highest gain crossover (beyond the head mode at ≈ 48 rad/s); at 1000 N/m there are two more below it",
            ));
            let t1: Vec<_> = cells.iter().filter(|c| c.0 == 120.0).collect();
            let all_stable = t1.iter().all(|c| c.3.stable_unfiltered);
            let pm = range_of(t1.iter().map(|c| c.3.margins_unfiltered.phase_margin_deg));
            let gmr = range_of(t1.iter().map(|c| c.3.margins_unfiltered.gain_margin_db));
            let with_filter = analyse(&plant_at(120.0, 2000.0)?, THESIS_FORCE, E8_TAU)?;
            rows.push(row(
                "thesis gains, c_w = 120, K_wire 1000…3000, no filter",
                "stable, GM 0.3–4.6 dB, PM 1–14°",
                format!("{}, GM {:.2}–{:.2} dB, PM {:.1}–{:.1}°", if all_stable { "stable" } else { "unstable somewhere" }, gmr.0, gmr.1, pm.0, pm.1),
                all_stable && (gmr.0 - 0.3).abs() <= 0.5 && (gmr.1 - 4.6).abs() <= 0.5 && (pm.0 - 1.0).abs() <= 2.0 && (pm.1 - 14.0).abs() <= 2.0,
                &format!(
                    "upper ends agree; at 3000 N/m ours is 0.35 dB and ≈ 1° above E8's lower ends (a higher lift angle, see the K row, would raise them further; not the filter: with tau_meas = 0.01 s the thesis gains are {} at 2000 N/m, PM {}°)",
                    if with_filter.stable { "stable" } else { "unstable" },
                    f(with_filter.margins.phase_margin_deg, 1)
                ),
            ));
            let pr = procedure(&plant_at(0.0, 2000.0)?, 10.0, 12.0, DELTA_E8_FORCE, 0.0)?;
            let th = lift_angle(o, 0.0)?;
            rows.push(row(
                "procedure at ωc = 10 rad/s, Kr 12, δ 7.8°, c_w = 0, K_wire = 2000",
                "K_f ≈ 6.5, Tl_f ≈ 0.029, Ti_f ≈ 0.73",
                format!("K {:.3}, Tl {:.4} s, Ti {:.3} s", pr.pa.k, pr.pa.tl, pr.pai.ti),
                (pr.pa.k - 6.5).abs() <= 0.2 && (pr.pa.tl - 0.029).abs() <= 0.0005 && (pr.pai.ti - 0.73).abs() <= 0.005,
                &format!(
                    "Tl and Ti match; K is {:.1} % below 6.5. K = 1/(√Kr·|G(jωc)|) and |G| falls with cos θ: this operating point has θ = {th:.1}°; E8's K_f 6.5 and K_p 10200 both follow if θ ≈ 20.8° (h_head ≈ 5.64 m = H_cw + |Zc| + Zsg, the +Zc reading of E3), e.g. `--set H_pt=3.3` (θ 20.8°) gives K_f 6.50 and K_p 10208. The default 6.5 crosses at ≈ 10.2 rad/s here, margins as in the first row",
                    100.0 * (1.0 - pr.pa.k / 6.5)
                ),
            ));
        }
        Mode::Position => {
            let p = &linearize(&with_e8_b3(st.plant.spec.clone()))?;
            let plant_gain_db = 20.0 * p.ss.freq(THESIS_POSITION_WC).norm().log10();
            let a = analyse(p, super::THESIS_POSITION, 0.0)?;
            let m = &a.margins;
            rows.push(row(
                "thesis K = 2371 N/m (Kr 8, Tl 0.048, PA), position plant",
                "crosses at ≈ 2.4 rad/s, PM ≈ 36°",
                format!("crosses at {} rad/s, PM {}°", f(m.crossover_rad_s, 2), f(m.phase_margin_deg, 1)),
                within(m.crossover_rad_s, 2.4, 0.15) && within(m.phase_margin_deg, 36.0, 2.0),
                &format!(
                    "the thesis read −76.5 dB at 7.31 rad/s; this plant has {:.1} dB there ({:.1} dB lower), so 2371 N/m gives |L(j7.31)| = {:.1} dB and crosses lower",
                    plant_gain_db,
                    -76.5 - plant_gain_db,
                    20.0 * super::analysis::Loop { plant: p, gains: super::THESIS_POSITION, tau: 0.0 }.open(THESIS_POSITION_WC).norm().log10()
                ),
            ));
            let pr = procedure(p, THESIS_POSITION_WC, 8.0, DELTA_E8_POSITION, 0.0)?;
            let d = analyse(p, pr.pai, 0.0)?;
            let th = p.op.theta_deg;
            rows.push(row(
                "procedure at ωc = 7.31 rad/s, Kr 8, δ 4°",
                "K_p ≈ 10200, Tl_p 0.048, Ti_p 1.96; PM ≈ 47°, GM ≈ 10 dB",
                format!(
                    "K {:.0}, Tl {:.4} s, Ti {:.3} s; PA-I PM {}°, GM {} dB",
                    pr.pa.k,
                    pr.pa.tl,
                    pr.pai.ti,
                    f(d.margins.phase_margin_deg, 1),
                    gm(d.margins.gain_margin_db)
                ),
                (pr.pa.k - 10200.0).abs() <= 200.0 && within(d.margins.phase_margin_deg, 47.0, 2.0) && within(d.margins.gain_margin_db, 10.0, 0.5),
                &format!(
                    "K {:.1} % below 10200 for the same reason as K_f (lift angle: θ = {th:.1}° here, ≈ 20.8° reproduces 10200); margins agree",
                    100.0 * (1.0 - pr.pa.k / 10200.0)
                ),
            ));
        }
    }
    Ok(rows)
}

/// δ of E8's force and position designs.
pub const DELTA_E8_FORCE: f64 = 7.8;
pub const DELTA_E8_POSITION: f64 = 4.0;

/// θ (deg) of the force-mode operating point with contact damping `c_w` and K_wire = 2000.
fn lift_angle(o: &DesignOptions, c_w: f64) -> Result<f64, String> {
    let mut spec = with_e8_b3(o.plant.clone());
    spec.mode = Mode::Force;
    spec.c_w = c_w;
    spec.k_wire = 2000.0;
    Ok(linearize(&spec)?.op.theta_deg)
}

/// Under the terminal's table: what a negative gain margin beside "stable true" means, naming
/// the loops it concerns (nothing when there are none).
fn negative_margin_note(st: &Study) -> String {
    let names: Vec<&str> = st
        .cases
        .iter()
        .filter(|c| c.analysis.stable && c.analysis.margins.gain_margin_db.is_some_and(|g| g < 0.0))
        .map(|c| c.name.as_str())
        .collect();
    if names.is_empty() {
        return String::new();
    }
    format!(
        "negative GM with stable true ({}): the closed loop is stable at this gain, and the \
         margin is a gain-reduction margin: lowering the controller gain by |GM| dB (at the \
         phase crossover nearest 0 dB) makes it unstable: the loop is conditionally stable.\n",
        names.join(", ")
    )
}

/// A few lines for the terminal.
pub fn summary(st: &Study) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} loop at mid-span, K_wire = {} N/m, c_w = {} N·s/m, b3 = {} N·s/m, tau_meas = {} s",
        st.options.mode().name(),
        st.plant.op.k_wire,
        st.plant.op.c_w,
        st.plant.spec.pantograph.b3,
        st.options.tau()
    );
    let _ = writeln!(
        s,
        "{:<14} {:>11} {:>4} {:>7} {:>6} {:>8} {:>8} {:>10} {:>7}",
        "controller", "K", "Kr", "Tl (s)", "Ti (s)", "PM (deg)", "GM (dB)", "ωc (rad/s)", "stable"
    );
    for c in &st.cases {
        let a = &c.analysis;
        let _ = writeln!(
            s,
            "{:<14} {:>11.4} {:>4} {:>7.4} {:>6.3} {:>8} {:>8} {:>10} {:>7}",
            c.name,
            a.gains.k,
            a.gains.kr,
            a.gains.tl,
            a.gains.ti,
            f(a.margins.phase_margin_deg, 1),
            gm(a.margins.gain_margin_db),
            f(a.margins.crossover_rad_s, 2),
            a.stable
        );
    }
    let _ = write!(s, "{}", negative_margin_note(st));
    let p = &st.procedure;
    let _ = writeln!(
        s,
        "procedure at wc = {} rad/s: K = {:.4}, Kr = {}, Tl = {:.4} s, Ti = {:.3} s (delta = {} deg)",
        p.wc, p.pa.k, p.kr, p.pa.tl, p.pai.ti, p.delta_deg
    );
    s
}
