//! S5: the arcing and de-wirement risk map over speed and rigid-hardware length (thesis 4.4.4).

use std::fmt::Write as _;

use super::runs;
use super::shared::{Ctx, Res};
use super::tables::{fmt_num, Table};

pub struct RiskMap {
    pub table: Table,
    pub grid_md: String,
    /// gap_max (mm) [i_l][i_v] and risk rank.
    pub gap: Vec<Vec<f64>>,
    /// The lowest speed of the grid with contact loss on plain spans (L_rh 0); None: none.
    pub first_loss_plain: Option<f64>,
}

pub fn s5(ctx: &Ctx) -> Res<RiskMap> {
    s5_with(ctx, runs::s5_key, "s5", "")
}

/// S5's map from the cells `key(v, L_rh)`; `prefix` starts the rows' keys, `variant` (empty for
/// the default runs) is added to the heading.
pub fn s5_with(
    ctx: &Ctx,
    key: fn(f64, f64) -> String,
    prefix: &str,
    variant: &str,
) -> Res<RiskMap> {
    let c = cells(ctx, key)?;
    let (gap, risk, loss) = (&c.gap, &c.risk, &c.loss);
    let first_loss = |il: usize| {
        runs::S5_SPEEDS.iter().enumerate().find(|(iv, _)| loss[il][*iv] > 0.0).map(|(_, v)| *v)
    };
    let last = runs::S5_HARDWARE.len() - 1;
    let iv22 = runs::S5_SPEEDS.len() - 1;
    let iv20 = runs::S5_SPEEDS.iter().position(|v| *v == 20.0).unwrap_or(iv22);
    let mut t = Table::new(
        format!("S5 (thesis 4.4.4, Figs 4.4.10–4.4.11) — arcing and de-wirement risk map{}", heading_variant(variant)),
        "Thesis: 4.4.4's observations on Figs 4.4.10/4.4.11. Ours: 54 passive runs (v = 14…22 m/s × L_rh ∈ {0, 1.5, \
         6.5, 10, 12.5, 15} m, k_min from Table 4.4.3), largest gap and worst risk rank (Table 4.4.1) over each \
         run's statistics window. A speed of 0 below means no contact loss at any speed of the grid.",
    );
    // The explanations are the default runs'; a variant's cells are shown without them.
    let why = |text: &'static str| if variant.is_empty() { text } else { "" };
    let e7 = "E7: with c_w = 120 N·s/m contact is kept up to 20 m/s on plain spans; the threshold moves with c_w and θ (docs/model.md §8)";
    t.num(&format!("{prefix}.first_loss_l0"), "plain spans (L_rh 0): lowest speed with contact loss (m/s)", 17.0, Some(first_loss(0).unwrap_or(0.0)), (0.0, 0.5), why(e7))
        .text(&format!("{prefix}.first_loss_l15"), "L_rh 15 m: lowest speed with contact loss (m/s)", "lower than on plain spans", Some(first_loss(last).unwrap_or(0.0)), why("stiffer mid-spans (k_min 2000 N/m) lift the head off earlier, as the thesis found"))
        .text(&format!("{prefix}.risk_l15_v20"), "L_rh 15 m, 20 m/s: worst risk rank", "", Some(risk[last][iv20]), why("rank 3 is \"possible de-wirement\" (gap > 7.5 mm), Table 4.4.1"))
        .text(
            &format!("{prefix}.risk_l15_max"),
            "L_rh 15 m: worst risk rank over 14–22 m/s",
            "de-wirement risk with L_rh ≥ 15 m",
            Some(risk[last].iter().copied().fold(0.0, f64::max)),
            why("agrees: long hardware brings possible (3) to extreme (5) de-wirement risk; not monotonic in v here (the head's low mode meets the span frequency v/L at 14–15 m/s)"),
        )
        .text(&format!("{prefix}.gap_l15_v22"), "L_rh 15 m, 22 m/s: largest gap (mm)", "largest at high speed and long hardware", Some(gap[last][iv22]), why("agrees: the largest gaps are at 21–22 m/s with the longest hardware"))
        .text(&format!("{prefix}.risk_l0_v22"), "L_rh 0, 22 m/s: worst risk rank", "arcing from 17–19 m/s", Some(risk[0][iv22]), why("above its loss threshold (21 m/s here) the head flies far (rank 5): the threshold moves with c_w (E7)"));
    Ok(RiskMap {
        table: t,
        grid_md: grid_markdown(&c),
        first_loss_plain: first_loss(0),
        gap: c.gap,
    })
}

/// " (variant)" for a heading, nothing for the default runs.
fn heading_variant(variant: &str) -> String {
    if variant.is_empty() {
        String::new()
    } else {
        format!(" ({variant})")
    }
}

/// The per-cell results of one risk map, [i_l][i_v].
struct Cells {
    gap: Vec<Vec<f64>>,
    risk: Vec<Vec<f64>>,
    loss: Vec<Vec<f64>>,
    t_arcing: Vec<Vec<f64>>,
    separations: Vec<Vec<f64>>,
}

fn cells(ctx: &Ctx, key: fn(f64, f64) -> String) -> Res<Cells> {
    let zero = vec![vec![0.0; runs::S5_SPEEDS.len()]; runs::S5_HARDWARE.len()];
    let mut c = Cells {
        gap: zero.clone(),
        risk: zero.clone(),
        loss: zero.clone(),
        t_arcing: zero.clone(),
        separations: zero,
    };
    for (il, &l) in runs::S5_HARDWARE.iter().enumerate() {
        for (iv, &v) in runs::S5_SPEEDS.iter().enumerate() {
            let s = ctx.summary(&key(v, l))?;
            c.gap[il][iv] = s.gap_max_mm.unwrap_or(0.0);
            c.risk[il][iv] = s.risk_max as f64;
            c.loss[il][iv] = s.contact_loss_pct.unwrap_or(0.0);
            c.t_arcing[il][iv] = s.t_arcing;
            c.separations[il][iv] = s.n_separations as f64;
        }
    }
    Ok(c)
}

/// "Largest gap (mm) / worst risk rank per cell" as a markdown grid.
fn grid_markdown(c: &Cells) -> String {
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
            let _ = write!(md, " {} / {} |", fmt_num(c.gap[il][iv]), c.risk[il][iv]);
        }
        md.push('\n');
    }
    md
}

/// The cell of a risk map's largest gap ([i_l][i_v] as [`Cells`]; the first of equal ones).
#[derive(Debug, Clone, Copy, PartialEq)]
struct LargestGap {
    il: usize,
    iv: usize,
    gap: f64,
}

impl LargestGap {
    fn of(gap: &[Vec<f64>]) -> LargestGap {
        let mut best = LargestGap { il: 0, iv: 0, gap: f64::NEG_INFINITY };
        for (il, row) in gap.iter().enumerate() {
            for (iv, &g) in row.iter().enumerate() {
                if g > best.gap {
                    best = LargestGap { il, iv, gap: g };
                }
            }
        }
        best
    }

    fn l_rh(&self) -> f64 {
        runs::S5_HARDWARE[self.il]
    }

    /// Where it is, from the cell: hardware length (plain spans for 0), speed (the grid's top
    /// speed or not) and the gap.
    fn where_it_is(&self) -> String {
        let plain = if self.l_rh() == 0.0 { " (plain spans)" } else { "" };
        let top = if self.iv + 1 == runs::S5_SPEEDS.len() { ", the grid's top speed" } else { "" };
        format!(
            "the largest gap, {} mm, is at L_rh {} m{plain} and {} m/s{top}",
            fmt_num(self.gap),
            fmt_num(self.l_rh()),
            fmt_num(runs::S5_SPEEDS[self.iv])
        )
    }
}

/// S5 with the restitution model (`contact_model` = 2, docs/model.md §3.7), each of 4.4.4's
/// findings checked on the 54 cells: 1 where the finding holds here, 0 where it does not.
pub fn s5_restitution(ctx: &Ctx) -> Res<RiskMap> {
    s5_restitution_with(ctx, runs::s5r_key, "s5r", "")
}

/// [`s5_restitution`] from the cells `key(v, L_rh)`, rows keyed from `prefix`, `variant` added
/// to the heading.
pub fn s5_restitution_with(
    ctx: &Ctx,
    key: fn(f64, f64) -> String,
    prefix: &str,
    variant: &str,
) -> Res<RiskMap> {
    let c = cells(ctx, key)?;
    let speeds = &runs::S5_SPEEDS;
    let (nl, nv) = (runs::S5_HARDWARE.len(), speeds.len());
    let all = || (0..nl).flat_map(move |il| (0..nv).map(move |iv| (il, iv)));
    // Lowest speed with any separation, and with any arcing time, over all hardware.
    let lowest = |m: &Vec<Vec<f64>>| {
        all().filter(|&(il, iv)| m[il][iv] > 0.0).map(|(_, iv)| speeds[iv]).fold(f64::NAN, f64::min)
    };
    let (first_sep, first_arc) = (lowest(&c.separations), lowest(&c.t_arcing));
    // NaN (no separation anywhere) keeps the finding.
    let none_below_17 = first_sep.is_nan() || first_sep >= 17.0;
    let holds = |b: bool| Some(if b { 1.0 } else { 0.0 });
    // Arcing longer on softer hardware: total arcing time on the softest hardware (L_rh 0)
    // against the stiffest (L_rh 15 m), over the speeds where either arcs.
    let total = |il: usize| c.t_arcing[il].iter().sum::<f64>();
    let (soft, stiff) = (total(0), total(nl - 1));
    let largest = LargestGap::of(&c.gap);
    let (il_max, iv_max, l_max) = (largest.il, largest.iv, largest.l_rh());
    let verdict = |b: bool, yes: &str, no: &str| if b { yes.to_string() } else { no.to_string() };
    let mut t = Table::new(
        format!(
            "S5 with the restitution model (thesis 4.4.4, Figs 4.4.10–4.4.11) — 4.4.4's findings checked{}",
            heading_variant(variant)
        ),
        "Thesis: 4.4.4's observations, made with its hybrid (restitution) model. Ours: the same 54 cells as \
         above with contact_model = 2 (docs/model.md §3.7); each finding is 1 where it holds in our cells, \
         0 where it does not (computed below from the runs' separations, arcing time and largest gap).",
    );
    t.num(
        &format!("{prefix}.no_sep_below_17"),
        "no separation below 17 m/s (1 = holds)",
        1.0,
        holds(none_below_17),
        (0.0, 0.0),
        &verdict(
            none_below_17,
            "",
            &format!("the head leaves the wire from {} m/s here: the sliding law is §3.3's, so the restitution model separates where contact_model 1 does", fmt_num(first_sep)),
        ),
    )
    .text(
        &format!("{prefix}.first_sep"),
        "lowest speed with a separation, any L_rh (m/s; 0: none)",
        "17",
        Some(if first_sep.is_finite() { first_sep } else { 0.0 }),
        "the sliding law is §3.3's (E7: c_w keeps contact; the 89 N uplift of E12): the restitution model only engages where the head leaves the wire, and that threshold is the Kelvin–Voigt model's",
    )
    .num(
        &format!("{prefix}.arcing_17_19"),
        "arcing first appears between 17 and 19 m/s (1 = holds)",
        1.0,
        holds((17.0..=19.0).contains(&first_arc)),
        (0.0, 0.0),
        &verdict((17.0..=19.0).contains(&first_arc), "", "arcing (a gap ≤ 0.035 mm without contact) starts where separations start here"),
    )
    .text(
        &format!("{prefix}.first_arc"),
        "lowest speed with arcing time, any L_rh (m/s; 0: none)",
        "17–19",
        Some(if first_arc.is_finite() { first_arc } else { 0.0 }),
        "",
    )
    .num(
        &format!("{prefix}.arcing_softer"),
        "arcing lasts longer on softer hardware (1 = holds)",
        1.0,
        holds(soft > stiff),
        (0.0, 0.0),
        &verdict(soft > stiff, "", "the head leaves soft plain spans only at the grid's top speed and then flies far (rank 5, no time in the arcing band); the stiff hardware spans separate earlier and closer"),
    )
    .text(&format!("{prefix}.t_arc_l0"), "total arcing time over 14–22 m/s, L_rh 0 (s)", "", Some(soft), "")
    .text(&format!("{prefix}.t_arc_l15"), "total arcing time over 14–22 m/s, L_rh 15 m (s)", "", Some(stiff), "")
    .num(
        &format!("{prefix}.largest_gap_l15"),
        "the largest gap is at L_rh ≥ 15 m (1 = holds)",
        1.0,
        holds(l_max >= 15.0),
        (0.0, 0.0),
        &verdict(l_max >= 15.0, "", &largest.where_it_is()),
    )
    .text(&format!("{prefix}.gap_max"), &format!("largest gap (mm), at L_rh {} m, {} m/s", fmt_num(l_max), fmt_num(speeds[iv_max])), "tens of mm", Some(c.gap[il_max][iv_max]), "");
    let first_loss_plain = speeds.iter().zip(&c.loss[0]).find(|(_, l)| **l > 0.0).map(|(v, _)| *v);
    Ok(RiskMap { table: t, grid_md: grid_markdown(&c), gap: c.gap, first_loss_plain })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The finding's reason names the cell the grid's largest gap is in, whichever it is.
    #[test]
    fn the_largest_gap_is_named_where_the_runs_put_it() {
        let mut gap = vec![vec![1.0; runs::S5_SPEEDS.len()]; runs::S5_HARDWARE.len()];
        let il = runs::S5_HARDWARE.iter().position(|l| *l == 10.0).unwrap();
        gap[il][runs::S5_SPEEDS.len() - 1] = 170.5;
        let at = LargestGap::of(&gap);
        assert_eq!((at.il, at.l_rh(), at.gap), (il, 10.0, 170.5));
        assert_eq!(
            at.where_it_is(),
            "the largest gap, 170.5 mm, is at L_rh 10.00 m and 22.00 m/s, the grid's top speed"
        );
        gap[0][2] = 200.0;
        assert_eq!(
            LargestGap::of(&gap).where_it_is(),
            "the largest gap, 200.0 mm, is at L_rh 0 m (plain spans) and 16.00 m/s"
        );
    }
}
