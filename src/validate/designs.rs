//! E23: the force loop's designs side by side (issue 21.5) — today's gains, the gains sized to
//! Table 6.4.2's actuator, and a design on the dynamic wire's measured response — each with its
//! margins measured on both wires (src/validate/loop_gain.rs) and its run at 20 m/s.
//! [`compare`] computes them once; validate's table ([`section`]) and `actccs design --compare`
//! ([`side_by_side`], src/validate/design_compare.rs) both print that [`Comparison`].

use std::path::Path;

use actccs_model::controller::Gains;

use super::loop_gain::{self, Excitation, MeasuredMargins};
use super::runs;
use super::shared::{Ctx, Res};
use super::tables::{fmt_num, Table};
use crate::design::lti::C64;
use crate::design::within_actuator::{self, candidates_around, design_on_response};
use crate::observer::standard::controller;
use crate::run::{run, RunOptions};
use crate::scenario::Loaded;
use crate::studies::embedded;

/// The thesis's margin requirement (5.3: PM ≥ 60°, GM ≥ 6 dB).
const PM_MIN: f64 = 60.0;
const GM_MIN: f64 = 6.0;
/// The share of the window the sized actuator may saturate in (%).
const SATURATION_LIMIT: f64 = 1.0;

/// `loaded` with the controller's force gains `g` and its `actuator` preset.
fn with_gains(loaded: &Loaded, g: &Gains, actuator: i64) -> Loaded {
    let mut l = loaded.clone();
    if let Some(c) = l.scenario.instances.get_mut("controller") {
        for (name, v) in [("K_f", g.k), ("Kr_f", g.kr), ("Tl_f", g.tl), ("Ti_f", g.ti)] {
            c.parameters.insert(name.into(), toml::Value::Float(v));
        }
        c.parameters.insert("actuator".into(), toml::Value::Integer(actuator));
    }
    l
}

/// The margins' requirement on a loop: every gain crossover with PM ≥ 60° and GM ≥ 6 dB.
pub fn meets(m: &MeasuredMargins) -> bool {
    !m.gain_crossovers.is_empty()
        && m.gain_crossovers.iter().all(|(_, pm)| *pm >= PM_MIN)
        && m.gain_margin_db.is_none_or(|gm| gm >= GM_MIN)
}

/// The test frequencies: the PA-I measurement's with two below it (0.375 and 0.625 ω_s), where
/// a lower gain crosses over.
pub fn excitation() -> Excitation {
    let mut ex = Excitation::pa_i();
    ex.multiples.splice(0..0, [0.375, 0.625]);
    ex
}

/// A design's 20 m/s run on one wire.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Share of the statistics window with the actuator saturated (%).
    pub saturated_pct: f64,
    /// F_act's range (N).
    pub f_act: (Option<f64>, Option<f64>),
    /// F_contact's standard deviation (N) and the contact loss (%).
    pub std: Option<f64>,
    pub loss: Option<f64>,
}

/// The 20 m/s run of `loaded` into `dir`: saturation share, F_act range, F_contact σ, loss.
fn outcome(loaded: &Loaded, dir: &Path) -> Res<Outcome> {
    let mut loaded = loaded.clone();
    loaded.scenario.outputs.push(controller::SATURATED.path());
    let loaded = &loaded;
    let options = RunOptions {
        out_dir: dir.to_path_buf(),
        quiet: true,
        plots: false,
        fmus: None,
        record_all: true,
    };
    let o = run(loaded, &options).map_err(|e| e.to_string())?;
    let flag = super::measure::col(&o.recorded, controller::SATURATED)?;
    let idx = super::measure::window(&o.recorded, loaded.scenario.stats_from);
    let sat = idx.iter().filter(|&&i| flag[i] != 0.0).count() as f64;
    Ok(Outcome {
        saturated_pct: 100.0 * sat / idx.len().max(1) as f64,
        f_act: (o.summary.F_act_min, o.summary.F_act_max),
        std: o.summary.F_contact_std,
        loss: o.summary.contact_loss_pct,
    })
}

/// One design on one wire: the margins measured on its loop and its run.
#[derive(Debug, Clone, PartialEq)]
pub struct OnWire {
    /// "qs" or "dyn" (the report keys), and its label.
    pub key: &'static str,
    pub label: &'static str,
    pub margins: MeasuredMargins,
    pub outcome: Outcome,
}

impl OnWire {
    /// Whether its loop meets PM ≥ 60°, GM ≥ 6 dB.
    pub fn meets(&self) -> bool {
        meets(&self.margins)
    }
}

/// One design: its report key, name, gains, the actuator preset of its runs (0 the sized
/// 3000 N, 1 Table 6.4.2's 575 N) and its results on the quasi-static and dynamic wires.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub key: &'static str,
    pub name: &'static str,
    pub gains: Gains,
    pub actuator: i64,
    pub wires: Vec<OnWire>,
}

impl Design {
    /// The actuator's name as the report writes it.
    pub fn actuator_name(&self) -> &'static str {
        if self.actuator == 1 {
            "Table 6.4.2's 575 N actuator"
        } else {
            "the sized actuator (3000 N)"
        }
    }
}

/// The designs side by side, and how they were found.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Today's, the one sized to 575 N, and (if the search found one) the dynamic wire's.
    pub designs: Vec<Design>,
    /// The sizing's bisection (its trials; K_f is the sized design's).
    pub sizing: within_actuator::SizedGain,
    /// Candidates searched on the dynamic wire's measured loop, and the test frequencies.
    pub candidates: usize,
    pub frequencies: usize,
}

impl Comparison {
    /// Whether the search found a design meeting PM ≥ 60°, GM ≥ 6 dB on the dynamic wire.
    pub fn dynamic_found(&self) -> bool {
        self.designs.iter().any(|d| d.key == "dynamic")
    }
}

/// The designs for S6's run `qs` (quasi-static wire) and its dynamic-wire mirror `dy`: K_f
/// sized over the runs `load` gives (S6 with `controller.actuator=1` and the sizing's
/// overrides), the search on `dy`'s loop measured at `ex`, each design measured and run on
/// both wires; runs go under `out/runs/`.
pub fn compare(
    qs: &Loaded,
    dy: &Loaded,
    load: within_actuator::Load<'_>,
    ex: &Excitation,
    out: &Path,
) -> Res<Comparison> {
    let c = crate::instance_params::controller(qs)?;
    let today = Gains { k: c.k_f, kr: c.kr_f, tl: c.tl_f, ti: c.ti_f };
    let dir = out.join("runs").join("e23_gain_sizing");
    let sizing = within_actuator::size_gain(load, &[], today.k, SATURATION_LIMIT, &dir)
        .map_err(|e| e.to_string())?;
    let sized = Gains { k: sizing.k_f, ..today };
    let measure = |l: &Loaded, g: &Gains| -> Res<Vec<(f64, C64)>> {
        loop_gain::measure(&loop_gain::without_actuator_lag(&with_gains(l, g, 0)), ex)
    };
    // The design on the dynamic wire's measured response, from today's loop measured there.
    let today_dy = measure(dy, &today)?;
    let candidates = candidates_around(&today);
    let candidate_count = candidates.len();
    let chosen = design_on_response(
        &today_dy,
        &today,
        candidates,
        |l| meets(&loop_gain::margins(l)),
        |l| loop_gain::margins(l).crossover_rad_s,
    );
    let mut plan =
        vec![("today", "today's gains", today, 0), ("sized", "sized to 575 N", sized, 1)];
    if let Some(d) = &chosen {
        plan.push(("dynamic", "designed on the dynamic wire", d.gains, 0));
    }
    let mut designs = Vec::new();
    for (key, name, g, actuator) in plan {
        let mut wires = Vec::new();
        for (wire, label, l) in [("qs", "quasi-static", qs), ("dyn", "dynamic", dy)] {
            let points =
                if key == "today" && wire == "dyn" { today_dy.clone() } else { measure(l, &g)? };
            let outcome = outcome(
                &with_gains(l, &g, actuator),
                &out.join("runs").join(format!("e23_{key}_{wire}")),
            )?;
            wires.push(OnWire { key: wire, label, margins: loop_gain::margins(&points), outcome });
        }
        designs.push(Design { key, name, gains: g, actuator, wires });
    }
    Ok(Comparison { designs, sizing, candidates: candidate_count, frequencies: ex.multiples.len() })
}

/// Validate's table "E23" from S6's runs as validate made them (its overrides and the user's):
/// the quasi-static one, its dynamic-wire mirror, the sizing over S6 with Table 6.4.2's actuator.
pub fn section(ctx: &Ctx, out: &Path) -> Res<Table> {
    let qs = &ctx.run(runs::S6_ACTIVE_V20)?.loaded;
    let dy = &ctx.run("dw_s6_active_v20")?.loaded;
    let spec = &ctx.run(runs::S6_ACTIVE_V20)?.spec;
    let load = sizing_loader(spec);
    let cmp = compare(qs, dy, &load, &excitation(), out)?;
    Ok(table(&cmp))
}

/// The sizing's runs: `spec` (S6) with `controller.actuator=1`, then the trial's overrides.
pub fn sizing_loader(
    spec: &runs::Spec,
) -> impl Fn(&[String]) -> Result<Loaded, crate::error::RunError> + '_ {
    move |sets: &[String]| {
        let mut all = spec.sets.clone();
        all.push("controller.actuator=1".into());
        all.extend(sets.iter().cloned());
        embedded(spec.text, spec.file, &all)
    }
}

/// Validate's table "E23" of `cmp`.
pub fn table(cmp: &Comparison) -> Table {
    let today = cmp.designs[0].gains;
    let mut t = Table::new(
        "E23 — the force loop's designs side by side (PA-I at 20 m/s; margins measured on both wires)",
        format!(
            "Thesis: 5.3 requires PM ≥ 60° and GM ≥ 6 dB; Table 5.3.4 reports F_a −200…600 N with Table 6.4.2's \
             575 N actuator. Designs: today's gains (§6.3, K_f {}); K_f sized by bisection over S6's run with \
             `controller.actuator=1` until the actuator saturates in ≤ {} % of the window (src/design/within_actuator.rs; \
             {} trial runs), the other gains today's; and the gains chosen on the dynamic wire's measured open loop \
             (today's loop measured by sine injection, the plant taken as L/C, {} candidates around today's; the \
             highest crossover with every PM ≥ 60° and GM ≥ 6 dB), then measured again. Margins: the loop measured \
             in the monolithic reference at {} frequencies, actuator lag off, as in the section with both wires; the \
             runs: S6's 20 m/s run with each design, quasi-static (0) and dynamic (1) wire.",
            fmt_num(today.k),
            fmt_num(SATURATION_LIMIT),
            cmp.sizing.trials.len(),
            cmp.candidates,
            cmp.frequencies
        ),
    );
    let found = cmp.dynamic_found();
    if !found {
        t.note("No candidate around today's gains meets PM ≥ 60° and GM ≥ 6 dB on the dynamic wire's measured loop: the design requirement is NOT MET.");
    }
    t.text(
        "e23.dynamic_design_found",
        "a design meeting PM ≥ 60°, GM ≥ 6 dB on the measured dynamic-wire loop (1 = found)",
        "required (5.3)",
        Some(if found { 1.0 } else { 0.0 }),
        if found { "" } else { "NOT MET: none of the candidates" },
    );
    for d in &cmp.designs {
        let (key, name, g) = (d.key, d.name, d.gains);
        let k = |q: &str| format!("e23.{key}.{q}");
        t.text(
            &k("gains"),
            &format!(
                "{name}: K_f (Kr_f {}, Tl_f {} s, Ti_f {} s)",
                fmt_num(g.kr),
                fmt_num(g.tl),
                fmt_num(g.ti)
            ),
            "59.6 (5.3.4)",
            Some(g.k),
            "",
        );
        for w in &d.wires {
            let (wire, label, m, o) = (w.key, w.label, &w.margins, &w.outcome);
            let verdict = if w.meets() {
                "meets PM ≥ 60°, GM ≥ 6 dB"
            } else {
                "NOT MET: PM ≥ 60°, GM ≥ 6 dB"
            };
            // A margin the measured points do not show is a note, not a row without a number.
            if let (Some(pm), Some(wc)) = (m.phase_margin_deg, m.crossover_rad_s) {
                t.num(
                    &k(&format!("{wire}.pm")),
                    &format!("{name}, {label} wire: PM (°, measured)"),
                    PM_MIN,
                    Some(pm),
                    (0.0, 0.0),
                    verdict,
                )
                .text(
                    &k(&format!("{wire}.wc")),
                    &format!("{name}, {label} wire: gain crossover (rad/s)"),
                    "",
                    Some(wc),
                    "",
                );
            } else {
                t.note(format!("{name}, {label} wire: no gain crossover on the measured points (NOT MET: PM not measured)."));
            }
            if let Some(gm) = m.gain_margin_db {
                t.num(
                    &k(&format!("{wire}.gm")),
                    &format!("{name}, {label} wire: GM (dB, measured)"),
                    GM_MIN,
                    Some(gm),
                    (0.0, 0.0),
                    verdict,
                );
            } else {
                t.note(format!("{name}, {label} wire: no phase crossover above the gain crossover on the measured points."));
            }
            let act = d.actuator_name();
            t.text(
                &k(&format!("{wire}.f_act_min")),
                &format!("{name}, {label} wire, {act}: F_act min (N)"),
                "−200",
                o.f_act.0,
                "",
            )
            .text(
                &k(&format!("{wire}.f_act_max")),
                &format!("{name}, {label} wire, {act}: F_act max (N)"),
                "600",
                o.f_act.1,
                "",
            )
            .text(
                &k(&format!("{wire}.saturated")),
                &format!("{name}, {label} wire, {act}: share of the window saturated (%)"),
                "≤ 1 (sized)",
                Some(o.saturated_pct),
                "",
            )
            .text(
                &k(&format!("{wire}.std")),
                &format!("{name}, {label} wire: F_contact σ (N)"),
                "",
                o.std,
                "",
            )
            .text(
                &k(&format!("{wire}.loss")),
                &format!("{name}, {label} wire: contact loss (%)"),
                "0",
                o.loss,
                "",
            );
        }
    }
    t
}

/// One row of [`side_by_side`]: its label and each design's value.
pub type Row = (String, Vec<Option<f64>>);

/// The rows `actccs design --compare` prints, each with every design's value (None: not
/// measured, e.g. no gain crossover on the measured points).
pub fn rows(cmp: &Comparison) -> Vec<Row> {
    let each = |f: &dyn Fn(&Design) -> Option<f64>| cmp.designs.iter().map(f).collect();
    let mut out: Vec<Row> = vec![
        ("K_f".into(), each(&|d| Some(d.gains.k))),
        ("Kr_f".into(), each(&|d| Some(d.gains.kr))),
        ("Tl_f (s)".into(), each(&|d| Some(d.gains.tl))),
        ("Ti_f (s)".into(), each(&|d| Some(d.gains.ti))),
    ];
    for (i, wire) in ["quasi-static", "dynamic"].iter().enumerate() {
        let at = |f: fn(&OnWire) -> Option<f64>| -> Vec<Option<f64>> {
            cmp.designs.iter().map(|d| d.wires.get(i).and_then(f)).collect()
        };
        out.extend([
            (
                format!("{wire} wire: PM (°, measured; required ≥ {PM_MIN})"),
                at(|w| w.margins.phase_margin_deg),
            ),
            (
                format!("{wire} wire: GM (dB, measured; required ≥ {GM_MIN})"),
                at(|w| w.margins.gain_margin_db),
            ),
            (format!("{wire} wire: gain crossover (rad/s)"), at(|w| w.margins.crossover_rad_s)),
            (format!("{wire} wire: F_act min (N)"), at(|w| w.outcome.f_act.0)),
            (format!("{wire} wire: F_act max (N)"), at(|w| w.outcome.f_act.1)),
            (format!("{wire} wire: window saturated (%)"), at(|w| Some(w.outcome.saturated_pct))),
            (format!("{wire} wire: F_contact σ (N)"), at(|w| w.outcome.std)),
            (format!("{wire} wire: contact loss (%)"), at(|w| w.outcome.loss)),
        ]);
    }
    out
}

/// `cmp` as the Markdown table `actccs design --compare` prints: one column per design (its
/// name and the actuator of its runs), the [`rows`] formatted by [`fmt_num`] ("–" where not
/// measured), then the verdicts.
pub fn side_by_side(cmp: &Comparison) -> String {
    let mut s = String::from("| quantity |");
    for d in &cmp.designs {
        s.push_str(&format!(" {}, {} |", d.name, d.actuator_name()));
    }
    s.push_str("\n|---|");
    s.push_str(&"---:|".repeat(cmp.designs.len()));
    s.push('\n');
    for (label, values) in rows(cmp) {
        s.push_str(&format!("| {label} |"));
        for v in values {
            s.push_str(&format!(" {} |", v.map_or_else(|| "–".to_string(), fmt_num)));
        }
        s.push('\n');
    }
    s.push('\n');
    for d in &cmp.designs {
        for w in &d.wires {
            let verdict = if w.meets() { "meets" } else { "NOT MET:" };
            s.push_str(&format!(
                "{}, {} wire: {verdict} PM ≥ {PM_MIN}°, GM ≥ {GM_MIN} dB\n",
                d.name, w.label
            ));
        }
    }
    s.push_str(&format!(
        "K_f sized in {} trial runs to ≤ {} % saturation with Table 6.4.2's actuator; the dynamic \
         wire's search over {} candidates at {} measured frequencies: {}\n",
        cmp.sizing.trials.len(),
        fmt_num(SATURATION_LIMIT),
        cmp.candidates,
        cmp.frequencies,
        if cmp.dynamic_found() {
            "found a design meeting PM ≥ 60°, GM ≥ 6 dB"
        } else {
            "NOT MET (none meets PM ≥ 60°, GM ≥ 6 dB)"
        }
    ));
    s
}
