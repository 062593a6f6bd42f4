//! S4: normal and hybrid contact (Table 4.3.1), and the hybrid bounce: the closed forms of
//! thesis 4.2 beside the bounces measured at 22 m/s.

use actccs_model::bounce::BounceParams;

use super::measure::{self, col, Flight};
use super::runs::{self, Done};
use super::shared::{pct, req, Ctx, Res};
use super::tables::{fmt_num, Table};
use crate::observer::standard::trolleybus;

pub fn s4(ctx: &Ctx) -> Res<Table> {
    let mut t = Table::new(
        "Table 4.3.1 — S4: normal (bilateral) and hybrid (unilateral) contact at 20 m/s",
        "Thesis: Table 4.3.1. Ours: runs s4_normal_v20 (contact_model = 0) and s1_passive_v20 (hybrid, = 1); \
         the same pair without the contact damper (c_w = 0: s4_normal_v20_cw0, s1_passive_v20_cw0), which backs the \
         explanations; and the pair with 15 m of rigid hardware per span (k_min 2000 N/m; the thesis's Table 4.3.1 \
         has no such rows).",
    );
    let (n, hy) = (ctx.summary(runs::S4_NORMAL_V20)?, ctx.summary(runs::S1_V20)?);
    // The same pair without the contact damper (where the head does separate: row below).
    let (n0, hy0) = (ctx.summary(runs::S4_NORMAL_V20_CW0)?, ctx.summary(runs::S1_V20_CW0)?);
    let change = pct(req(hy.F_contact_rms, "rms")?, req(n.F_contact_rms, "rms")?);
    let change0 = pct(req(hy0.F_contact_rms, "rms")?, req(n0.F_contact_rms, "rms")?);
    let no_sep = format!(
        "measured: the hybrid run separates {} time(s), so it stays on the normal one (RMS change {} %); without \
         the contact damper (c_w = 0, runs s1_passive_v20_cw0 and s4_normal_v20_cw0) it separates {} time(s) and \
         the RMS changes by {} % (rows below)",
        hy.n_separations,
        fmt_num(change),
        hy0.n_separations,
        fmt_num(change0)
    );
    let offset = 89.0 - req(ctx.summary(runs::S1_V1)?.F_contact_rms, "rms")?;
    let preload = format!("the preload offset of Table 3.2.3 (≈ {} N)", fmt_num(offset));
    let normal_max = format!(
        "without the contact damper (run s4_normal_v20_cw0) the maximum is {} N, {} the thesis's 152 N: the damper \
         is not why (see Table 3.2.3, 20 m/s)",
        fmt_num(req(n0.F_contact_max, "max, c_w = 0")?),
        if (req(n0.F_contact_max, "max")? - 152.0).abs()
            < (req(n.F_contact_max, "max")? - 152.0).abs()
        {
            "nearer to"
        } else {
            "further from"
        }
    );
    let cw0_why = "runs s4_normal_v20_cw0 and s1_passive_v20_cw0: the pair without the contact damper (c_w = 0)";
    t.num("t431.normal.rms", "normal: F_ic RMS (N)", 108.0, n.F_contact_rms, (0.05, 0.0), &preload)
        .num(
            "t431.normal.max",
            "normal: F_ic max (N)",
            152.0,
            n.F_contact_max,
            (0.05, 0.0),
            &normal_max,
        )
        .num("t431.normal.min", "normal: F_ic min (N)", 0.0, n.F_contact_min, (0.0, 2.0), "")
        .num(
            "t431.hybrid.rms",
            "hybrid: F_ic RMS (N)",
            94.5,
            hy.F_contact_rms,
            (0.05, 0.0),
            &no_sep,
        )
        .num(
            "t431.hybrid.max",
            "hybrid: F_ic max (N)",
            142.0,
            hy.F_contact_max,
            (0.05, 0.0),
            &no_sep,
        )
        .num("t431.hybrid.min", "hybrid: F_ic min (N)", 0.0, hy.F_contact_min, (0.0, 2.0), "")
        .num(
            "t431.rms_change",
            "hybrid vs normal: RMS change (%)",
            -12.5,
            Some(change),
            (0.0, 2.0),
            &no_sep,
        )
        .num(
            "t431.cw0.normal.rms",
            "c_w = 0, normal: F_ic RMS (N)",
            108.0,
            n0.F_contact_rms,
            (0.05, 0.0),
            cw0_why,
        )
        .num(
            "t431.cw0.hybrid.rms",
            "c_w = 0, hybrid: F_ic RMS (N)",
            94.5,
            hy0.F_contact_rms,
            (0.05, 0.0),
            cw0_why,
        )
        .num(
            "t431.cw0.rms_change",
            "c_w = 0, hybrid vs normal: RMS change (%)",
            -12.5,
            Some(change0),
            (0.0, 2.0),
            cw0_why,
        )
        .text(
            "t431.cw0.hybrid.sep",
            "c_w = 0, hybrid: separations",
            "",
            Some(hy0.n_separations as f64),
            cw0_why,
        );
    let (n15, h15) = (ctx.summary(runs::S4_HW15_NORMAL)?, ctx.summary(runs::S4_HW15)?);
    let flies =
        |s: &crate::observer::statistics::Summary, glued: bool| match (s.n_separations, glued) {
            (0, _) => "measured: the head never leaves the wire (0 separations)".to_string(),
            (k, true) => format!(
                "bilateral: {k} time(s) F_raw < 0, reported as F_contact = 0; the head stays glued"
            ),
            (k, false) => format!("unilateral: the head leaves the wire {k} time(s) and flies"),
        };
    let (note_n15, note_h15) = (flies(n15, true), flies(h15, false));
    for (label, s, key, note) in [
        ("L_rh 15 m, normal", n15, "normal15", note_n15.as_str()),
        ("L_rh 15 m, hybrid", h15, "hybrid15", note_h15.as_str()),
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
        &if h15.n_separations > 0 {
            format!(
                "where the head separates ({} time(s)) the RMS changes by only {} %: the bilateral model's F_contact = \
                 max(0, F_raw) also reads 0 while the glued head is pulled, so the two differ in the flights' timing, \
                 not in the level; the thesis's −12.5 % is not reproduced",
                h15.n_separations,
                fmt_num(change15)
            )
        } else {
            format!(
                "measured: the hybrid run never separates here, so it stays on the normal one ({} %); the thesis's \
                 −12.5 % is not reproduced",
                fmt_num(change15)
            )
        },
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
    /// The bounce model's b3eq (N·s/m) and E10's damping c_w + b4 (N·s/m) these came from.
    pub b3eq: f64,
    pub c_kv: f64,
}

/// E4.2.3–E4.2.5 as printed (m3 + m4 on keq + Kc, the series damper b3eq·b4/(b3eq + b4), the
/// exponent b3eq·b4/(2(m3 + m4)ωd)), and docs/model.md E10's reading: the head m4 on the wire's
/// Kelvin–Voigt contact Kc + k4 with damping c_w + b4 (the boom barely moves during an impact),
/// ωd = √(k/m4 − (c/2m4)²), ΔT = π/ωd, e = exp(−ζπ/√(1 − ζ²)).
pub fn bounce(d: &Done, kc: f64) -> Result<Bounce, String> {
    let p = crate::instance_params::pantograph(&d.loaded)?;
    // E4.2.4 as printed: the bounce model's closed forms with the mass m3 + m4 (E16).
    let printed = BounceParams { mass: p.m3 + p.m4, ..BounceParams::of_pantograph(&p) };
    let wd_printed = printed.impact(kc, 1.0).map_or(0.0, |i| i.omega_d);
    let e_printed = printed.restitution_as_printed(wd_printed);
    let (k, c) = (kc + p.k4, crate::instance_params::contact(&d.loaded)?.c_w + p.b4);
    let zeta = c / (2.0 * (k * p.m4).sqrt());
    let wd_kv = (k / p.m4).sqrt() * (1.0 - zeta * zeta).max(0.0).sqrt();
    Ok(Bounce {
        wd_printed,
        dt_printed: std::f64::consts::PI / wd_printed,
        e_printed,
        wd_kv,
        dt_kv: std::f64::consts::PI / wd_kv,
        e_kv: (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).max(1e-12).sqrt()).exp(),
        b3eq: printed.b3eq,
        c_kv: c,
    })
}

/// The flights of a run over its statistics window, and the spans that window covers.
fn flights_per_span(d: &Done) -> Res<(Vec<Flight>, f64)> {
    let span = crate::instance_params::span(&d.loaded)?;
    let from = d.loaded.scenario.stats_from;
    let fl = measure::flights(
        &d.outcome.recorded,
        from,
        span.span_length,
        bounce(d, span.k_max)?.dt_kv,
    )?;
    let x = col(&d.outcome.recorded, trolleybus::X)?;
    let idx = measure::window(&d.outcome.recorded, from);
    let spans = match (idx.first(), idx.last()) {
        (Some(&a), Some(&b)) => ((x[b] - x[a]) / span.span_length).max(1e-9),
        _ => 1.0,
    };
    Ok((fl, spans))
}

fn mean(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

pub fn bounces(ctx: &Ctx) -> Res<Table> {
    let d = ctx.run(runs::S4_HW15)?;
    let span = crate::instance_params::span(&d.loaded)?;
    let c = bounce(d, span.k_max)?;
    let mut t = Table::new(
        "E4.2.3–E4.2.5 — S4: hybrid-bounce closed forms beside the simulated bounces at 22 m/s",
        "Thesis: 4.2 (E4.2.3 restitution, E4.2.4 ωd, E4.2.5 ΔT = π/ωd, no numbers) and 4.3.3's reading of its \
         Fig. 4.3.3 (a first bounce 14.84–14.94 s, a 0.01 s contact, a second bounce 14.95–15.025 s, a 0.01 s \
         contact, after each support). Ours: the closed forms from the parameters; the bounces measured from \
         the recorded series of run s4_hybrid_v22 (passive, `--set trolleybus.v=22`): with the calibrated 89 N \
         uplift (docs/model.md E12) the Kelvin–Voigt head separates neither at 20 m/s (also not with 15 m of \
         hardware) nor at 21 m/s; the thesis's restitution model (contact_model = 2) is the next section.",
    );
    let kc_note = format!("Kc = k_max = {} N/m", fmt_num(span.k_max));
    t.text("e42.wd_printed", &format!("E4.2.4 as printed, {kc_note}: ωd (rad/s)"), "", Some(c.wd_printed), "m3 + m4 = 124 kg on keq + Kc: the boom's mode, not a head impact")
        .num("e42.dt_printed", &format!("E4.2.5 as printed, {kc_note}: ΔT = π/ωd (s)"), 0.01, Some(c.dt_printed), (0.2, 0.0), "E4.2.4 lumps the boom mass with the head, so π/ωd is half a period of the whole pantograph on the wire, 60× the contacts of the thesis's own Fig. 4.3.3")
        .text("e42.e_printed", "E4.2.3 as printed: restitution e", "", Some(c.e_printed), &format!("b3eq·b4 as printed is not a damping (N²s²/m²); here b3eq = {} N·s/m (Table 3.2.2's b3 150 gives 0.125 and almost no loss)", fmt_num(c.b3eq)))
        .text("e42.wd_kv", &format!("E10 (head m4 on Kc + k4, c_w + b4), {kc_note}: ωd (rad/s)"), "", Some(c.wd_kv), "")
        .num("e42.dt_kv", &format!("E10, {kc_note}: ΔT = π/ωd (s)"), 0.01, Some(c.dt_kv), (0.2, 0.0), "a damped half period of the head on the wire; the thesis's 0.01 s contacts are shorter (its undamped wire, E7)")
        .text("e42.e_kv", &format!("E10, {kc_note}: restitution e = exp(−ζπ/√(1−ζ²))"), "", Some(c.e_kv), &format!("c_w + b4 = {} N·s/m sets the loss (E10)", fmt_num(c.c_kv)));
    // With the 89 N uplift (docs/model.md E12) the head separates neither at 20 m/s with 15 m of
    // hardware nor at 21 m/s: the bounces are measured where it does, at 22 m/s.
    {
        let (key, label) = (runs::S4_V22, "22 m/s");
        let d = ctx.run(key)?;
        let span = crate::instance_params::span(&d.loaded)?;
        let (fl, spans) = flights_per_span(d)?;
        // The same flights without the contact damper (c_w = 0 at 20 m/s), which the
        // explanations below quote.
        let (fl0, spans0) = flights_per_span(ctx.run(runs::S1_V20_CW0)?)?;
        let per_span0 = fl0.len() as f64 / spans0;
        let (s_sep0, flight0) = (
            mean(fl0.iter().map(|f| f.s_sep)).unwrap_or(f64::NAN),
            mean(fl0.iter().map(|f| f.flight)).unwrap_or(f64::NAN),
        );
        let undamped = format!(
            "measured without the contact damper (c_w = 0, run s1_passive_v20_cw0): {} flight(s) per span, \
             leaving the wire {} m into the span and flying {} s",
            fmt_num(per_span0),
            fmt_num(s_sep0),
            fmt_num(flight0)
        );
        let per_span_why = format!(
            "one long flight per span here; {undamped}: the damper {} why there is no second bounce",
            if (per_span0 - 2.0).abs() < (fl.len() as f64 / spans - 2.0).abs() { "is (part of)" } else { "is not" }
        );
        let s_sep_why = format!(
            "the head leaves where the wire falls away under it (before mid-span, v·Zc' < 0) and lands where it rises again; {undamped}"
        );
        let flight_why = format!(
            "one flight lasts until the head's low mode brings it back; {undamped}: {} the thesis's 0.1 s",
            if (flight0 - 0.1).abs() < 0.2 * 0.1 { "as" } else { "not" }
        );
        let k_imp = mean(fl.iter().map(|f| f.k_imp));
        let closed = k_imp.map(|k| bounce(d, k)).transpose()?;
        let v = crate::instance_params::given_real(&d.loaded, "trolleybus", "v")
            .unwrap_or(actccs_model::trolleybus::DEFAULT_SPEED);
        let s_imp = mean(fl.iter().map(|f| f.s_imp));
        // E4.2.7: V_nv = v·tanθn/(1 + tan²θn), tanθn = −1/Zc' → |V_nv| = v·|Zc'|/(1 + Zc'²).
        let vnv = s_imp.map(|s| {
            let zp = span.parabola_at(s).1;
            v * zp.abs() / (1.0 + zp * zp)
        });
        let k = format!("e42.{key}");
        t.num(
            &format!("{k}.per_span"),
            &format!("{label}: flights per span"),
            2.0,
            Some(fl.len() as f64 / spans),
            (0.0, 0.3),
            &per_span_why,
        )
        .text(
            &format!("{k}.s_sep"),
            &format!("{label}: separation, position in span (m)"),
            "just after each support (Fig. 4.3.2)",
            mean(fl.iter().map(|f| f.s_sep)),
            &s_sep_why,
        )
        .num(
            &format!("{k}.flight"),
            &format!("{label}: flight time (s)"),
            0.10,
            mean(fl.iter().map(|f| f.flight)),
            (0.2, 0.0),
            &flight_why,
        )
        .num(
            &format!("{k}.contact"),
            &format!("{label}: contact after re-impact (s)"),
            0.01,
            mean(fl.iter().filter_map(|f| f.contact)),
            (0.5, 0.0),
            "the head stays on the wire until the next span's separation",
        )
        .text(
            &format!("{k}.v_imp"),
            &format!("{label}: re-impact speed (ż4 + Vnv)+ = v_head − v_wire (m/s)"),
            "",
            mean(fl.iter().map(|f| f.v_rel_imp)),
            "measured at the last flight sample",
        )
        .text(
            &format!("{k}.v_sep"),
            &format!("{label}: separation speed v_head − v_wire (m/s)"),
            "",
            mean(fl.iter().map(|f| f.v_rel_sep)),
            "",
        )
        .text(
            &format!("{k}.vnv"),
            &format!("{label}: |Vnv| at the impact point, E4.2.7 (m/s)"),
            "",
            vnv,
            "closed form from v and the wire slope at the measured impact position",
        )
        .text(
            &format!("{k}.v_wire"),
            &format!("{label}: |v_wire| = |v·Zc'| at impact, simulated (m/s)"),
            "",
            mean(fl.iter().map(|f| f.v_wire_imp.abs())),
            "E4.2.7 ≈ v·|Zc'| for the small slopes of a catenary",
        )
        .text(
            &format!("{k}.rebound"),
            &format!("{label}: simulated rebound −min(v_rel)/v_imp over ΔT (E10)"),
            "",
            mean(fl.iter().map(|f| f.rebound)),
            "0: the head never moves back from the wire after impact (the boom keeps pushing)",
        )
        .text(
            &format!("{k}.e_kv"),
            &format!("{label}: E10 restitution at the measured Kc"),
            "",
            closed.as_ref().map(|b| b.e_kv),
            "what an isolated head would rebound with",
        )
        .text(&format!("{k}.k_imp"), &format!("{label}: Kc at impact (N/m)"), "", k_imp, "")
        .text(
            &format!("{k}.impact"),
            &format!("{label}: largest F_contact within ΔT of impact (N)"),
            "much lower than the dynamic peak (4.3.3)",
            mean(fl.iter().map(|f| f.impact_force)),
            "the damper c_w·v_imp takes the first hit",
        );
    }
    Ok(t)
}
