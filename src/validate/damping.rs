//! E24: the pantograph's own damping (issue 21.2) — S1, S5's cells on plain spans and on 15 m of
//! hardware, and the dynamic wire, each with the boom damper sized for the boom mode
//! (`pantograph.b3` = 432000 N·s/m at d_bp = 0.1 m: 120 N·s/m at the tip, docs/model.md E24)
//! (the default) and with the thesis's b3 = 150, with and without the wire's damper c_w (E7);
//! and today's force-loop gains measured on the dynamic wire with the thesis's b3 (the
//! default's margins are E23's and the section with both wires').

use super::dynamic_wire;
use super::loop_gain;
use super::runs::{self, Spec};
use super::shared::{Ctx, Res};
use super::tables::{fmt_num, Table};

/// The thesis's boom damper (Table 3.2.2), the default before E24.
pub const B3_THESIS: f64 = 150.0;

/// The damping settings beside the defaults (b3 432000, c_w 0: the base runs): their run-key
/// suffix, label and overrides.
const SETTINGS: [(&str, &str, &[&str]); 3] = [
    (
        "old",
        "b3 150, c_w 120 (the defaults before E24)",
        &["pantograph.b3=150", "catenary.c_w=120"],
    ),
    ("cw0", "b3 150, c_w 0 (the thesis's equations)", &["pantograph.b3=150"]),
    ("b3", "b3 432000, c_w 120 (both)", &["catenary.c_w=120"]),
];

/// S5's speeds and hardware lengths shown here (a subset of [`runs::S5_SPEEDS`] ×
/// [`runs::S5_HARDWARE`]).
const S5_SPEEDS: [f64; 4] = [14.0, 17.0, 20.0, 22.0];
const S5_HARDWARE: [f64; 2] = [0.0, 15.0];

/// The runs shown, (key, label): S1 and 22 m/s on both wires, then S5's cells.
fn cases() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = [
        (runs::S1_V14, "S1 14 m/s, quasi-static wire"),
        (runs::S1_V20, "S1 20 m/s, quasi-static wire"),
        (runs::S4_V22, "22 m/s, quasi-static wire"),
        ("dw_s1_v14", "S1 14 m/s, dynamic wire"),
        ("dw_s1_v20", "S1 20 m/s, dynamic wire"),
    ]
    .iter()
    .map(|(k, l)| (k.to_string(), l.to_string()))
    .collect();
    for l in S5_HARDWARE {
        for v in S5_SPEEDS {
            out.push((runs::s5_key(v, l), format!("S5 cell {v} m/s, L_rh {l} m")));
        }
    }
    out
}

fn key_with(key: &str, suffix: &str) -> String {
    format!("{key}_{suffix}")
}

/// The runs: each case's spec (validate's own, or its dynamic-wire mirror) with each setting.
pub fn specs(all: &[Spec]) -> Vec<Spec> {
    let mirrors = dynamic_wire::specs(all);
    let mut out = Vec::new();
    for (key, _) in cases() {
        let Some(base) = all.iter().chain(&mirrors).find(|s| s.key == key) else { continue };
        for (suffix, label, sets) in SETTINGS {
            let mut s = base.clone();
            s.key = key_with(&key, suffix);
            s.purpose = format!("{}, {label} (E24)", s.purpose);
            s.sets.extend(sets.iter().map(|x| x.to_string()));
            out.push(s);
        }
    }
    out
}

pub fn section(ctx: &Ctx) -> Res<Table> {
    let mut t = Table::new(
        "E24 — the pantograph's own damping (boom mode at 0.67 Hz)",
        format!(
            "Thesis: b3 = 150 N·s/m at d_bp = 0.1 m (Table 3.2.2), 0.04 N·s/m at the 6 m tip; c_w is not in the \
             thesis (E7). Ours: each run with the defaults (b3 432000 N·s/m, a rotary damper at the pivot that \
             puts 120 N·s/m at the tip, and c_w 0: E24) and with the settings below. Loss: contact loss over the \
             statistics window (%); gap: largest gap (mm). The dynamic wire (wire_model 1) does not use c_w. \
             Margins: today's gains on the dynamic wire with the thesis's b3 = {} (the defaults' are E23's).",
            fmt_num(B3_THESIS)
        ),
    );
    for (key, label) in cases() {
        let mut row = |suffix: &str, setting: &str, run: &str| -> Res<()> {
            let s = ctx.summary(run)?;
            let k = |q: &str| format!("e24.{key}.{suffix}.{q}");
            t.text(
                &k("loss"),
                &format!("{label}, {setting}: contact loss (%)"),
                "",
                s.contact_loss_pct,
                "",
            )
            .text(
                &k("gap"),
                &format!("{label}, {setting}: largest gap (mm)"),
                "",
                s.gap_max_mm,
                "",
            );
            Ok(())
        };
        row("default", "b3 432000, c_w 0 (the defaults: damper at the pivot only)", &key)?;
        for (suffix, setting, _) in SETTINGS {
            row(suffix, setting, &key_with(&key, suffix))?;
        }
    }
    // Today's force-loop gains on the dynamic wire with the thesis's b3 (E23 measures them with
    // the default b3): what the boom damper buys.
    let dy = &ctx.run("dw_s6_active_v20")?.loaded;
    let mut undamped = loop_gain::without_actuator_lag(dy);
    if let Some(p) = undamped.scenario.instances.get_mut("pantograph") {
        p.parameters.insert("b3".into(), toml::Value::Float(B3_THESIS));
    }
    let m = loop_gain::margins(&loop_gain::measure(&undamped, &super::designs::excitation())?);
    let verdict = if super::designs::meets(&m) {
        "meets PM ≥ 60°, GM ≥ 6 dB"
    } else {
        "NOT MET: PM ≥ 60°, GM ≥ 6 dB"
    };
    t.num(
        "e24.dyn_pm",
        "today's gains, dynamic wire, b3 150: PM (°, measured)",
        60.0,
        m.phase_margin_deg,
        (0.0, 0.0),
        verdict,
    )
    .num(
        "e24.dyn_gm",
        "today's gains, dynamic wire, b3 150: GM (dB, measured)",
        6.0,
        m.gain_margin_db,
        (0.0, 0.0),
        verdict,
    );
    Ok(t)
}
