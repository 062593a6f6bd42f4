//! Why the two wires disagree near 20 m/s (issue 21.2, docs/model.md E25): S1's passive run on
//! both wires over a speed sweep (16–24 m/s in 0.5 m/s steps, the defaults otherwise), where
//! within the span the head leaves and meets the wire, and the stiffness each wire puts under
//! the head (E3.2.2's cosine against the string's closed-form compliance in series with the
//! contact spring, §3.6.2 and §3.6.4), read from the runs' K_wire.

use super::measure::{self, col};
use super::runs::{self, Done, Spec};
use super::shared::{Ctx, Res};
use super::tables::{fmt_num, Table};
use crate::observer::standard::{catenary, trolleybus};
use actccs_model::catenary::SpanParams;
use actccs_model::wire::support;
use actccs_model::wire::window::WireParams;

/// The sweep's speeds (m/s): 16 to 24 in 0.5 m/s steps.
fn speeds() -> Vec<f64> {
    (0..=16).map(|i| 16.0 + 0.5 * f64::from(i)).collect()
}

/// The dynamic wire's quasi-static stiffness under the head, 1/(C(ξ) + 1/k_c), at a support
/// (ξ = 0) and at mid-span (ξ = ½) of the default line (§3.6.2, §3.6.4; N/m).
fn string_head_stiffness() -> (f64, f64) {
    let span = SpanParams::default();
    let flexibility = span.span_length / span.tension;
    let k_s = support::support_spring(flexibility, span.k_max);
    let k_c = WireParams::default().k_contact;
    let at = |xi: f64| 1.0 / (support::compliance(flexibility, k_s, xi) + 1.0 / k_c);
    (at(0.0), at(0.5))
}

/// The wires: run-key infix, label, overrides beside S1's 20 m/s run. The third is the
/// quasi-static wire (massless, E3.2.2's cosine) with the string's stiffness under the head at
/// the supports and at mid-span: what the stiffness alone changes, without the wire's mass.
fn wires() -> Vec<(&'static str, String, Vec<String>)> {
    let (k_sup, k_mid) = string_head_stiffness();
    vec![
        ("qs", "quasi-static wire".into(), Vec::new()),
        ("dw", "dynamic wire".into(), vec!["catenary.wire_model=1".into()]),
        (
            "qk",
            format!(
                "quasi-static wire with the string's K (k_max {}, k_min {} N/m)",
                fmt_num(k_sup),
                fmt_num(k_mid)
            ),
            vec![format!("catenary.k_max={k_sup}"), format!("catenary.k_min={k_mid}")],
        ),
    ]
}

fn key(wire: &str, v: f64) -> String {
    format!("speeds_{wire}_v{v:.1}")
}

/// The runs: S1's 20 m/s run at each speed on each wire.
pub fn specs(all: &[Spec]) -> Vec<Spec> {
    let Some(base) = all.iter().find(|s| s.key == runs::S1_V20) else { return Vec::new() };
    let mut out = Vec::new();
    for v in speeds() {
        for (wire, label, sets) in wires() {
            let mut s = base.clone();
            s.key = key(wire, v);
            s.purpose = format!("S1 passive at {v} m/s, {label} (E25 speed sweep)");
            s.sets.push(format!("trolleybus.v={v:.1}"));
            s.sets.extend(sets);
            out.push(s);
        }
    }
    out
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The mean position within the span of positions `s` ∈ [0, span) taken on the circle (a
/// support is both 0 and `span`: 29.9 and 0.1 m average to 0, not to mid-span).
fn mean_position(s: &[f64], span: f64) -> Option<f64> {
    let w = std::f64::consts::TAU / span;
    let (sin, cos) = s.iter().fold((0.0, 0.0), |(a, b), &x| (a + (w * x).sin(), b + (w * x).cos()));
    (!s.is_empty()).then(|| (sin.atan2(cos) / w).rem_euclid(span))
}

/// Bins of the span the stiffness is averaged over, so that the mean is over positions, not
/// over time in a window of a fractional number of spans.
const BINS: usize = 60;

/// The head's wire stiffness K_wire (N/m) in a run's window: its mean within 0.05 m of the
/// positions `at` (fractions of the span; 0 is a support), and its harmonic mean over the span
/// (the stiffness of the compliance averaged over [`BINS`] positions, which sets the boom mode's
/// mean frequency; None unless the window covers every bin).
fn stiffness(d: &Done, span: f64, at: &[f64]) -> Res<(Vec<Option<f64>>, Option<f64>)> {
    let rec = &d.outcome.recorded;
    let (x, k) = (col(rec, trolleybus::X)?, col(rec, catenary::K_WIRE)?);
    let idx: Vec<usize> = measure::window(rec, d.loaded.scenario.stats_from)
        .into_iter()
        .filter(|&i| k[i] > 0.0)
        .collect();
    let near = |f: f64| -> Option<f64> {
        let c = f * span;
        let v: Vec<f64> = idx
            .iter()
            .filter(|&&i| {
                let s = x[i].rem_euclid(span);
                (s - c).abs().min(span - (s - c).abs()) < 0.05
            })
            .map(|&i| k[i])
            .collect();
        mean(&v)
    };
    let mut bins = vec![(0.0, 0usize); BINS];
    for &i in &idx {
        let b = ((x[i].rem_euclid(span) / span * BINS as f64) as usize).min(BINS - 1);
        bins[b].0 += 1.0 / k[i];
        bins[b].1 += 1;
    }
    let compliance: Vec<f64> = bins.iter().filter(|b| b.1 > 0).map(|b| b.0 / b.1 as f64).collect();
    let harmonic = (compliance.len() == BINS).then(|| 1.0 / mean(&compliance).unwrap_or(f64::NAN));
    Ok((at.iter().map(|&f| near(f)).collect(), harmonic))
}

/// The dynamic wire's own motion at the head, Z_wire − Zc (m): the wire's displacement that
/// is not its quasi-static response to the force now (§3.6.4; 0 on the quasi-static wire), away
/// from the support fillet (E13), where Zc is the bare parabola: its largest value in the window
/// and its mean at the separations.
fn own_motion(d: &Done, span: &SpanParams) -> Res<(Option<f64>, Option<f64>)> {
    let rec = &d.outcome.recorded;
    let l = span.span_length;
    let (x, z) = (col(rec, trolleybus::X)?, col(rec, catenary::Z_WIRE)?);
    let free = |i: usize| {
        let s = x[i].rem_euclid(l);
        (s.min(l - s) > 0.5 * span.support_width).then(|| z[i] - span.parabola_at(s).0)
    };
    let idx = measure::window(rec, d.loaded.scenario.stats_from);
    let largest = idx.iter().filter_map(|&i| free(i)).reduce(f64::max);
    let contact = col(rec, catenary::CONTACT)?;
    let at_sep: Vec<f64> = idx
        .windows(2)
        .filter(|w| contact[w[0]] != 0.0 && contact[w[1]] == 0.0)
        .filter_map(|w| free(w[0]))
        .collect();
    Ok((largest, mean(&at_sep)))
}

/// The lowest speed of the sweep with any contact loss on a wire.
fn onset(ctx: &Ctx, wire: &str) -> Res<Option<f64>> {
    for v in speeds() {
        if ctx.summary(&key(wire, v))?.contact_loss_pct.is_some_and(|l| l > 0.0) {
            return Ok(Some(v));
        }
    }
    Ok(None)
}

pub fn section(ctx: &Ctx) -> Res<Table> {
    let mut t = Table::new(
        "E25 — the two wires near 20 m/s: a speed sweep, where the head separates, the stiffness under it",
        "Thesis: Table 3.2.3 (S1, contact lost at 20 m/s near the supports, Figs 3.2.10, 4.3.3). Ours: S1's passive \
         run at each speed with the defaults, on the quasi-static wire (E3.2.2's K(x)), on the dynamic wire \
         (wire_model 1), and on the quasi-static wire given the dynamic wire's stiffness under the head at the \
         supports and at mid-span (1/(C + 1/k_c) of §3.6.4 as k_max and k_min). Loss over the statistics window (%); s is the position within the span (m) from the \
         support behind the head, the mean (on the circle: a support is 0 and L) over the window's separations \
         and re-contacts.",
    );
    let span_params = crate::instance_params::span(&ctx.run(runs::S1_V20)?.loaded)?;
    let span = span_params.span_length;
    for v in speeds() {
        for (wire, label, _) in wires() {
            let k = key(wire, v);
            let d = ctx.run(&k)?;
            let rec = &d.outcome.recorded;
            let from = d.loaded.scenario.stats_from;
            let sep = measure::contact_changes(rec, from, span, false)?;
            let back = measure::contact_changes(rec, from, span, true)?;
            let why = match (mean_position(&sep, span), mean_position(&back, span)) {
                (Some(a), Some(b)) => format!(
                    "{} separations at s = {} m, re-contacts at s = {} m",
                    sep.len(),
                    fmt_num(a),
                    fmt_num(b)
                ),
                _ => String::new(),
            };
            t.text(
                &format!("e25.{k}.loss"),
                &format!("{v} m/s, {label}: contact loss (%)"),
                "",
                ctx.summary(&k)?.contact_loss_pct,
                &why,
            );
        }
    }
    let mut onsets = Vec::new();
    for (wire, label, _) in wires() {
        let o = onset(ctx, wire)?;
        onsets.push(o);
        t.text(
            &format!("e25.{wire}.onset"),
            &format!("{label}: the lowest speed of the sweep with contact loss (m/s)"),
            "",
            o,
            "",
        );
    }
    let at = [0.0, 0.25, 0.5];
    let mut k_means = Vec::new();
    for (wire, label, _) in wires() {
        let (ks, harmonic) = stiffness(ctx.run(&key(wire, 20.0))?, span, &at)?;
        for (f, k) in at.iter().zip(ks) {
            t.text(
                &format!("e25.{wire}.k_at_{f}"),
                &format!("{label}: the head's wire stiffness at s = {} m (N/m)", fmt_num(f * span)),
                "",
                k,
                "K_wire at 20 m/s",
            );
        }
        k_means.push(harmonic);
        t.text(
            &format!("e25.{wire}.k_harmonic"),
            &format!("{label}: the head's wire stiffness, harmonic mean over the span (N/m)"),
            "",
            harmonic,
            "1/mean(1/K_wire) over 60 bins of the span, 20 m/s",
        );
    }
    let (largest, at_sep) = own_motion(ctx.run(&key("dw", 20.0))?, &span_params)?;
    let mm = |v: Option<f64>| v.map(|m| 1000.0 * m);
    t.text(
        "e25.dw.own_motion_max",
        "dynamic wire, 20 m/s: the wire's own motion at the head, Z_wire − Zc, largest (mm)",
        "0 (massless wire)",
        mm(largest),
        "the wire's displacement beyond its quasi-static response to the force (§3.6.4)",
    )
    .text(
        "e25.dw.own_motion_at_separation",
        "dynamic wire, 20 m/s: Z_wire − Zc at the separations, mean (mm)",
        "0 (massless wire)",
        mm(at_sep),
        "",
    );
    let show = |v: Option<f64>| v.map_or("–".to_string(), fmt_num);
    t.note(format!(
        "Why the wires differ (the runs above): the loss begins at {dw} m/s on the dynamic wire against {qs} \
         m/s on the quasi-static wire. Two things differ. (1) The stiffness under the head: E3.2.2's cosine \
         (harmonic mean over the span {kq} N/m) against the string's closed-form compliance in series with the \
         contact spring ({kd} N/m); the massless wire given the string's stiffness at the supports and at \
         mid-span (harmonic mean {kk} N/m) first loses contact at {qk} m/s, so the stiffness accounts for \
         {a} m/s of the {all} m/s. (2) The wire's own motion, which a massless wire has not: at 20 m/s the \
         string under the head is up to {mx} mm away from its quasi-static place under the force, and {sep} mm \
         above it where the head leaves; it accounts for the rest. On the dynamic wire the head leaves on \
         the rise to the support and meets the wire again just past it; on the quasi-static wire about 9 m \
         before the support (the rows' s). The thesis's wire is massless with E3.2.2's cosine, so the \
         quasi-static wire is the thesis's model and stays as it is; the dynamic wire adds the wire's mass \
         (docs/model.md E25).",
        dw = show(onsets[1]),
        qs = show(onsets[0]),
        kq = show(k_means[0]),
        kd = show(k_means[1]),
        kk = show(k_means[2]),
        qk = show(onsets[2]),
        a = show(onsets[0].zip(onsets[2]).map(|(a, b)| a - b)),
        all = show(onsets[0].zip(onsets[1]).map(|(a, b)| a - b)),
        mx = show(mm(largest)),
        sep = show(mm(at_sep)),
    ));
    Ok(t)
}
