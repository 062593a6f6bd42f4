//! Issue 21's modelling choices, each shown beside the thesis with its thesis-literal option:
//! the runs of the other sections again with the option set as the thesis writes it
//! (docs/model.md E19–E21), and a table per choice.
//!
//! * the moving pivot (`pantograph.base_model`, E19): S3's runs with 0 (E3.4.1);
//! * the restitution model's contact time (`catenary.bounce_oscillator`, E20): the bounce-cycle
//!   runs and S5's restitution grid with 0 (E4.2.4's keq + Kc);
//! * the stiffness phase (`catenary.stiffness_phase`, E21): S1, the 22 m/s run and S5's grid
//!   with 1 (E3.2.2 as printed), and a force-against-position figure near the supports.

use std::path::{Path, PathBuf};

use actccs_model::bounce::{BounceParams, Oscillator};

use super::bounce_cycle;
use super::measure::{self, col};
use super::runs::{self, Done, Spec};
use super::s5::{self, RiskMap};
use super::shared::{pct, req, Ctx, Res};
use super::tables::{fmt_num, Table};
use crate::observer::signals::Var;
use crate::observer::standard::{catenary, trolleybus};
use crate::plot::stack::{self, Line, Panel, Stack};

/// The thesis-literal settings, and the suffix of the runs that carry them.
const BASE_THESIS: (&str, &str) = ("pantograph.base_model=0", "base0");
const OSCILLATOR_THESIS: (&str, &str) = ("catenary.bounce_oscillator=0", "osc0");
const PHASE_PRINTED: (&str, &str) = ("catenary.stiffness_phase=1", "phase1");

/// S3's runs (with the vehicle) and the catenary–pantograph run each is compared with.
const S3_CASES: [(&str, &str, &str); 5] = [
    (runs::S3_SMOOTH_V14, runs::S1_V14, "14 m/s smooth"),
    (runs::S3_STEP_V14, runs::S1_V14, "14 m/s step 0.05 m"),
    (runs::S3_BUMPS_V14, runs::S1_V14, "14 m/s bumps"),
    (runs::S3_RANDOM_V14, runs::S1_V14, "14 m/s random"),
    (runs::S3_RANDOM_V20, runs::S1_V20, "20 m/s random"),
];

/// The runs the stiffness phase is shown on: S1's three speeds and 22 m/s (where the default
/// wire loses contact), with Table 3.2.3's RMS/max/min where the thesis has them.
const PHASE_CASES: [(&str, &str, Option<[f64; 3]>); 4] = [
    (runs::S1_V1, "1 m/s", Some([89.0, 98.0, 79.0])),
    (runs::S1_V14, "14 m/s", Some([105.0, 216.0, 20.0])),
    (runs::S1_V20, "20 m/s", Some([108.0, 152.0, 0.0])),
    (runs::S4_V22, "22 m/s", None),
];

/// The key of run `key` with the setting whose suffix is `suffix`.
fn key_with(key: &str, suffix: &str) -> String {
    format!("{key}_{suffix}")
}

fn s5_printed_key(v: f64, l: f64) -> String {
    key_with(&runs::s5_key(v, l), PHASE_PRINTED.1)
}

fn s5r_thesis_key(v: f64, l: f64) -> String {
    key_with(&runs::s5r_key(v, l), OSCILLATOR_THESIS.1)
}

/// The runs: each mirrored run's spec with the thesis-literal setting added.
pub fn specs(all: &[Spec]) -> Vec<Spec> {
    let mut out = Vec::new();
    let mut mirror = |key: &str, (set, suffix): (&str, &str)| {
        if let Some(mut s) = all.iter().find(|s| s.key == key).cloned() {
            s.key = key_with(key, suffix);
            s.purpose = format!("{}, with {set} (issue 21)", s.purpose);
            s.sets.push(set.into());
            out.push(s);
        }
    };
    for (with, _, _) in S3_CASES {
        mirror(with, BASE_THESIS);
    }
    for key in [runs::BOUNCE_V20, runs::BOUNCE_HW15_V22] {
        mirror(key, OSCILLATOR_THESIS);
    }
    for (key, _, _) in PHASE_CASES {
        mirror(key, PHASE_PRINTED);
    }
    for v in runs::S5_SPEEDS {
        for l in runs::S5_HARDWARE {
            mirror(&runs::s5_key(v, l), PHASE_PRINTED);
            mirror(&runs::s5r_key(v, l), OSCILLATOR_THESIS);
        }
    }
    out
}

/// The section's tables and the two S5 grids of the thesis-literal options.
pub struct Section {
    pub tables: Vec<Table>,
    pub s5_printed: RiskMap,
    pub s5r_thesis: RiskMap,
}

pub fn section(ctx: &Ctx) -> Res<Section> {
    let s5_printed =
        s5::s5_with(ctx, s5_printed_key, "e21.s5", "stiffness_phase = 1, E3.2.2 as printed")?;
    let s5r_thesis = s5::s5_restitution_with(
        ctx,
        s5r_thesis_key,
        "e20.s5r",
        "bounce_oscillator = 0, E4.2.4's keq + Kc",
    )?;
    let s5_default = s5::s5(ctx)?;
    Ok(Section {
        tables: vec![pivot(ctx)?, oscillator(ctx)?, phase(ctx, &s5_default, &s5_printed)?],
        s5_printed,
        s5r_thesis,
    })
}

/// The largest |a − b| of two runs' column `name` sample by sample from t = `from` on (the runs
/// share their communication points).
fn largest_difference(a: &Done, b: &Done, name: Var, from: f64) -> Res<f64> {
    let (ya, yb) = (col(&a.outcome.recorded, name)?, col(&b.outcome.recorded, name)?);
    let t = &a.outcome.recorded.time;
    Ok(ya
        .iter()
        .zip(yb)
        .zip(t)
        .filter(|(_, t)| **t >= from - 1e-9)
        .map(|((x, y), _)| (x - y).abs())
        .fold(0.0, f64::max))
}

fn pivot(ctx: &Ctx) -> Res<Table> {
    let mut t = Table::new(
        "E19 — the moving pivot (pantograph.base_model): S3 with the thesis's E3.4.1 and with the pivot on the roof",
        "Thesis: 3.4.2 — \"no significant difference\" with and without the vehicle (Fig. 3.4.10 for the step). \
         base_model 0 is the thesis's E3.4.1 (the roof's heave moves only the boom spring's anchor, k3eq = 20 N/m); \
         1 (our default) puts the pivot on the roof: heave and pitch at the base, the boom in the pivot's frame with \
         the pivot's acceleration on its inertia (docs/model.md §4.3). Each S3 run s3_* is made with both (the \
         thesis-literal runs end in _base0) and compared with the catenary–pantograph run at the same speed.",
    );
    let p = crate::instance_params::pantograph(&ctx.run(runs::S1_V14)?.loaded)?;
    let sin = (p.h_cw - p.h_pt) / p.l_pb;
    let c2 = 1.0 - sin * sin;
    for (with, without, label) in S3_CASES {
        let thesis_run = key_with(with, BASE_THESIS.1);
        let so = ctx.summary(without)?;
        let (mo, ro) = (req(so.F_contact_max, "max")?, req(so.F_contact_rms, "rms")?);
        let from = ctx.stats_from(with)?;
        for (key, name) in
            [(thesis_run.as_str(), "base_model 0 (E3.4.1)"), (with, "base_model 1 (default)")]
        {
            let s = ctx.summary(key)?;
            let (mw, rw) = (req(s.F_contact_max, "max")?, req(s.F_contact_rms, "rms")?);
            let sample =
                largest_difference(ctx.run(key)?, ctx.run(without)?, catenary::F_CONTACT, from)?;
            let k = |q: &str| format!("e19.{key}.{q}");
            t.text(&k("max_change"), &format!("{label}, {name}: max with − without vehicle (N)"), "no significant difference (< 5 N)", Some(mw - mo), if (mw - mo).abs() < 5.0 { "agrees (< 5 N)" } else { "differs: see the largest change sample by sample and the pivot's acceleration below" })
                .text(&k("rms_change"), &format!("{label}, {name}: RMS with − without vehicle (%)"), "≤ 4 %", Some(pct(rw, ro)), "")
                .text(&k("largest_change"), &format!("{label}, {name}: largest |F_with − F_without| at one instant (N)"), "", Some(sample), "");
        }
        let a = col(&ctx.run(with)?.outcome.recorded, trolleybus::A_BASE)?;
        let a_max = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // The force a head holding the boom's tip still takes from a pivot accelerating at a
        // (§4.3: a uniform rod, I = m3·L²/3): m3·a·(1/2 − 1/(3cos²θ)).
        let held = p.m3 * a_max * (0.5 - 1.0 / (3.0 * c2));
        t.text(
            &format!("e19.{with}.a_base_max"),
            &format!("{label}: largest roof acceleration at the pivot (m/s²)"),
            "",
            Some(a_max),
            &format!(
                "why the moving pivot reaches the contact force: a boom held at its tip by the head needs m3·a·(1/2 − 1/(3cos²θ)) = {} N at this acceleration (m3 = {} kg, θ at H_cw); E3.4.1 passes the same roof motion only through the boom's spring and damper at the pivot, k3eq = {} N/m and b3eq = {} N·s/m at the tip (E24's pivot damper: its share is the base_model 0 rows')",
                fmt_num(held),
                fmt_num(p.m3),
                fmt_num(p.derived().k3eq),
                fmt_num(p.derived().b3eq)
            ),
        );
    }
    Ok(t)
}

/// Mean duration of the automaton's contact phases (2) and flights (1) over the statistics
/// window, and their count.
fn phase_durations(d: &Done, phase: f64) -> Res<(f64, usize)> {
    let rec = &d.outcome.recorded;
    let p = col(rec, catenary::BOUNCE_PHASE)?;
    let idx = measure::window(rec, d.loaded.scenario.stats_from);
    let (mut total, mut n, mut start) = (0.0, 0, None);
    for w in idx.windows(2) {
        let (i, j) = (w[0], w[1]);
        if p[i] != phase && p[j] == phase {
            start = Some(rec.time[i]);
        } else if p[i] == phase && p[j] != phase {
            if let Some(s) = start.take() {
                total += rec.time[i] - s;
                n += 1;
            }
        }
    }
    Ok((if n > 0 { total / n as f64 } else { 0.0 }, n))
}

fn oscillator(ctx: &Ctx) -> Res<Table> {
    let mut t = Table::new(
        "E20 — the restitution model's contact time (catenary.bounce_oscillator): E4.2.4's keq + Kc and the head's own oscillator",
        "Thesis: 4.3.3's reading of Fig. 4.3.3 — contacts of 0.01 s between bounces of 0.10 and 0.075 s. \
         bounce_oscillator 0 is E4.2.4 as printed (the 4 kg head on the whole pantograph's series stiffness \
         keq ≈ 20 N/m plus Kc, damping b3eq in series with b4); 1 (our default) is the head's own oscillator, m4 on \
         k4 + Kc with b4: over a contact of 0.06 s the 45 kg boom behind k4 is effectively inertial. Runs \
         bounce_restitution_* with both (the thesis-literal runs end in _osc0); the contact and flight times are \
         the automaton's recorded phases over the statistics window.",
    );
    let span = crate::instance_params::span(&ctx.run(runs::BOUNCE_HW15_V22)?.loaded)?;
    let head = BounceParams::default();
    let thesis = BounceParams { oscillator: Oscillator::Thesis, ..head };
    for (kc, at) in [(span.k_max, "a support"), (span.effective_k_min(), "mid-span (L_rh 15 m)")] {
        for (p, name, key) in
            [(&thesis, "keq + Kc (E4.2.4)", "thesis"), (&head, "k4 + Kc (head)", "head")]
        {
            let i = p.impact(kc, 1.0);
            t.num(
                &format!("e20.dt.{key}.{}", fmt_num(kc)),
                &format!("{name}, Kc = {} N/m ({at}): ΔT = π/ω_d (s)", fmt_num(kc)),
                0.01,
                i.map(|i| i.duration),
                (0.5, 0.0),
                "no physical head mass gives 0.01 s on this wire (E16)",
            )
            .text(
                &format!("e20.e.{key}.{}", fmt_num(kc)),
                &format!("{name}, Kc = {} N/m: restitution e", fmt_num(kc)),
                "",
                i.map(|i| i.restitution),
                "",
            );
        }
    }
    for run in [runs::BOUNCE_HW15_V22, runs::BOUNCE_V20] {
        for (key, name) in [
            (key_with(run, OSCILLATOR_THESIS.1), "bounce_oscillator 0"),
            (run.to_string(), "bounce_oscillator 1 (default)"),
        ] {
            let d = ctx.run(&key)?;
            let (contact, n_contact) = phase_durations(d, 2.0)?;
            let (flight, n_flight) = phase_durations(d, 1.0)?;
            let s = &d.outcome.summary;
            let k = |q: &str| format!("e20.{key}.{q}");
            t.text(
                &k("contact"),
                &format!("{run}, {name}: mean contact time (s)"),
                "0.01",
                Some(contact),
                &format!("{n_contact} contacts"),
            )
            .text(
                &k("flight"),
                &format!("{run}, {name}: mean flight time (s)"),
                "0.10, 0.075",
                Some(flight),
                &format!("{n_flight} flights"),
            )
            .text(
                &k("cycles"),
                &format!("{run}, {name}: bounce cycles per span"),
                "one per support",
                Some(bounce_cycle::cycles_per_span(d)?),
                "",
            )
            .text(
                &k("loss"),
                &format!("{run}, {name}: contact loss (%)"),
                "",
                s.contact_loss_pct,
                "",
            );
        }
    }
    Ok(t)
}

/// The positions of the separations (contact → no contact) in a run's statistics window, as
/// the distance from the nearest support (m).
fn separation_distances(d: &Done, span: f64) -> Res<Vec<f64>> {
    let s =
        measure::contact_changes(&d.outcome.recorded, d.loaded.scenario.stats_from, span, false)?;
    Ok(s.into_iter().map(|s| s.min(span - s)).collect())
}

fn phase(ctx: &Ctx, e1: &RiskMap, printed: &RiskMap) -> Res<Table> {
    let mut t = Table::new(
        "E21 — the stiffness phase (catenary.stiffness_phase): E1's k_max at the supports and E3.2.2 as printed",
        "Thesis: Table 3.2.3 (S1), Figs 3.2.10 and 4.3.3 (the first loss of contact near the supports at 20 m/s), \
         4.4.4 (no loss below 17 m/s). stiffness_phase 0 (our default) is E1: Kc = k_max at the supports, as the \
         thesis's text says; 1 is E3.2.2 exactly as printed (k_min at the supports). S1, 22 m/s and S5's grid with \
         both (the printed runs end in _phase1).",
    );
    let span = crate::instance_params::span(&ctx.run(runs::S1_V20)?.loaded)?.span_length;
    for (run, label, thesis) in PHASE_CASES {
        for (key, name) in [
            (run.to_string(), "phase 0 (E1, default)"),
            (key_with(run, PHASE_PRINTED.1), "phase 1 (printed)"),
        ] {
            let s = ctx.summary(&key)?;
            let k = |q: &str| format!("e21.{key}.{q}");
            let stats = [
                ("rms", "RMS", s.F_contact_rms),
                ("max", "max", s.F_contact_max),
                ("min", "min", s.F_contact_min),
            ];
            for (i, (q, what, v)) in stats.into_iter().enumerate() {
                let quantity = format!("{label}, {name}: F_ic {what} (N)");
                match thesis {
                    Some(th) => t.num(&k(q), &quantity, th[i], v, (0.05, 2.0), ""),
                    None => t.text(&k(q), &quantity, "", v, ""),
                };
            }
            let d = separation_distances(ctx.run(&key)?, span)?;
            t.text(
                &k("loss"),
                &format!("{label}, {name}: contact loss (%)"),
                if label == "20 m/s" { "> 0 (near the supports)" } else { "" },
                s.contact_loss_pct,
                "",
            );
            // Where the head leaves the wire, for the runs where it does.
            if !d.is_empty() {
                t.text(
                    &k("sep_distance"),
                    &format!("{label}, {name}: mean distance of the separations from the nearest support (m)"),
                    "≈ 0 (at the supports)",
                    Some(d.iter().sum::<f64>() / d.len() as f64),
                    &format!("{} separations; mid-span is {} m", d.len(), fmt_num(span / 2.0)),
                );
            }
        }
    }
    for (map, name, key) in
        [(e1, "phase 0 (E1, default)", "e1"), (printed, "phase 1 (printed)", "printed")]
    {
        t.num(
            &format!("e21.s5.{key}.first_loss_l0"),
            &format!("S5 plain spans, {name}: lowest speed with contact loss (m/s; 0: none)"),
            17.0,
            Some(map.first_loss_plain.unwrap_or(0.0)),
            (0.0, 0.5),
            "",
        );
    }
    Ok(t)
}

/// F_contact against the position from a support, the last two spans of the 20 and 22 m/s runs
/// with both phases, the supports' ±3 m shaded.
pub fn figures(ctx: &Ctx, out: &Path) -> Res<Vec<PathBuf>> {
    let span = crate::instance_params::span(&ctx.run(runs::S1_V20)?.loaded)?.span_length;
    let mut panels = Vec::new();
    for (run, label) in [(runs::S1_V20, "20 m/s"), (runs::S4_V22, "22 m/s")] {
        let mut lines = Vec::new();
        for (key, name) in [
            (run.to_string(), "phase 0 (E1: k_max at the supports)"),
            (key_with(run, PHASE_PRINTED.1), "phase 1 (E3.2.2 as printed)"),
        ] {
            let (x, f) = super::along(ctx.run(&key)?, catenary::F_CONTACT)?;
            let (a, b) = super::last_spans(x, span, 2.0);
            lines.push(Line::cropped(name, x, f, a, b, a));
        }
        panels.push(Panel { y_label: format!("F_contact [N], {label}"), lines });
    }
    let path = out.join("e21_stiffness_phase.png");
    stack::stack(
        &path,
        &Stack {
            title: "E21: contact force against position, both stiffness phases (last two spans; supports dashed, ±3 m shaded)",
            x_label: "position from a support [m]",
            panels,
            markers: vec![0.0, span, 2.0 * span],
            shaded: vec![(0.0, 3.0), (span - 3.0, span + 3.0), (2.0 * span - 3.0, 2.0 * span)],
        },
    )
    .map_err(|e| e.to_string())?;
    Ok(vec![path])
}
