//! `actccs validate`: reproduces the thesis's studies S1–S7 (docs/model.md §8) and writes
//! DIR/report.md — one table per thesis table, thesis | ours | difference | why — with its
//! figures beside it, DIR/report.json (every "ours" number by key, and the checks) and each
//! run's results in DIR/runs/<key>/.
//!
//! Every number in "ours" is computed by the runs (and the design study) of this invocation;
//! the thesis's numbers are typed in from the tables the sections cite ([`s1`] … [`s7`]). The
//! runs are ordinary scenario runs ([`runs`]) in parallel over the machine's cores. The command
//! exits non-zero if a physical check of the planned de-wirement fails (the head touching a
//! wire-free stretch, or not re-engaging after it).

pub mod bounce_cycle;
pub mod choices;
pub mod damping;
pub mod design_compare;
pub mod designs;
pub mod dynamic_wire;
pub mod loop_gain;
pub mod measure;
pub mod runs;
pub mod s1;
pub mod s2;
pub mod s3;
pub mod s4;
pub mod s5;
pub mod s6;
pub mod s7;
pub mod shared;
pub mod tables;
pub mod wire_speeds;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use serde_json::json;

use crate::design::Mode;
use crate::error::RunError;
use crate::observer::signals::Var;
use crate::observer::standard::{catenary, controller, pantograph, trolleybus};
use crate::observer::weighting::WkFilter;
use crate::plot::risk_map::risk_map;
use crate::plot::stack::{self, Line, Panel, Stack};
use crate::plot::HeatMap;
use runs::Done;
use shared::{Ctx, Res};
use tables::{checks_markdown, fmt_num, Check, Table};

/// `actccs validate [--out DIR] [--set K=V]... [--quick]`.
#[derive(Debug, Clone, clap::Args)]
pub struct ValidateArgs {
    /// Output folder (default ./actccs-out/validate).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override for every run where it applies: instance.parameter=value (only runs with that
    /// instance) or a scenario key; the design study takes the parameter names it knows.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Every run at stop_time = 10 s (the de-wirement moved three spans earlier).
    #[arg(long)]
    pub quick: bool,
    /// Skip the PNG figures.
    #[arg(long)]
    pub no_plots: bool,
    /// No progress lines on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// What `validate` produced.
#[derive(Debug, Clone)]
pub struct Validation {
    pub report: PathBuf,
    /// Every "ours" number by key (as in report.json).
    pub values: BTreeMap<String, f64>,
    pub checks: Vec<Check>,
    pub figures: Vec<PathBuf>,
}

impl Validation {
    /// Every physical check met, or not met for the reason the report gives.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(Check::acceptable)
    }
}

fn err(message: impl Into<String>) -> RunError {
    RunError::Scenario { file: "actccs validate".into(), message: message.into() }
}

/// The command: runs, report, exit code (non-zero on an error or a failed physical check).
pub fn main(args: ValidateArgs) -> ExitCode {
    match validate(&args) {
        Ok(v) => {
            for c in &v.checks {
                match (&c.not_met_reason, c.pass) {
                    (Some(why), false) => crate::outln!("NOT MET: {} ({why})", c.name),
                    _ => crate::outln!("{}: {}", c.result(), c.name),
                }
            }
            crate::outln!("report: {}", v.report.display());
            if v.passed() {
                ExitCode::SUCCESS
            } else {
                eprintln!(
                    "error: a physical check of the planned de-wirement failed (see the report)"
                );
                ExitCode::FAILURE
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The folder validate writes (its lock is taken before anything runs).
pub fn out_dir(args: &ValidateArgs) -> PathBuf {
    args.out.clone().unwrap_or_else(|| PathBuf::from("actccs-out").join("validate"))
}

/// Runs S1–S7 and writes the report.
pub fn validate(args: &ValidateArgs) -> Result<Validation, RunError> {
    let out = out_dir(args);
    std::fs::create_dir_all(&out).map_err(|e| RunError::io(&out, e))?;
    let started = Instant::now();
    let mut specs = runs::specs(args.quick);
    let mirrored = [
        dynamic_wire::specs(&specs),
        choices::specs(&specs),
        damping::specs(&specs),
        wire_speeds::specs(&specs),
    ];
    specs.extend(mirrored.into_iter().flatten());
    let n_runs = specs.len();
    let done = runs::run_all(specs, &out, &args.set, args.quiet)?;
    let run_time = started.elapsed().as_secs_f64();
    let force = s6::design_study(Mode::Force, &args.set).map_err(err)?;
    let position = s6::design_study(Mode::Position, &args.set).map_err(err)?;
    let ctx = Ctx { runs: &done, force: &force, position: &position };
    let mut built = build(&ctx).map_err(err)?;
    built.choices.tables.push(designs::section(&ctx, &out).map_err(err)?);
    built.choices.tables.push(damping::section(&ctx).map_err(err)?);
    built.choices.tables.push(wire_speeds::section(&ctx).map_err(err)?);
    let mut figures = Vec::new();
    if !args.no_plots {
        figures =
            figures_of(&ctx, &out, &built.risk_gap, &built.risk_gap_restitution).map_err(err)?;
        figures.extend(dynamic_wire::figures(&ctx, &out).map_err(err)?);
        figures.extend(choices::figures(&ctx, &out).map_err(err)?);
    }
    let mut values = BTreeMap::new();
    for t in built.tables() {
        t.values(&mut values);
    }
    values.extend(built.wires.values.clone());
    let report = out.join("report.md");
    let md = markdown(args, &built, &done, &figures, &out, n_runs, run_time);
    std::fs::write(&report, md).map_err(|e| RunError::io(&report, e))?;
    let json_path = out.join("report.json");
    let checks: Vec<_> = built
        .checks
        .iter()
        .map(|c| {
            json!({"name": c.name, "required": c.required, "ours": c.ours, "pass": c.pass,
                   "result": c.result(), "not_met_reason": if c.pass { None } else { c.not_met_reason.clone() }})
        })
        .collect();
    let text = serde_json::to_string_pretty(
        &json!({"quick": args.quick, "set": args.set, "values": values, "checks": checks}),
    )
    .map_err(|e| err(e.to_string()))?;
    std::fs::write(&json_path, text + "\n").map_err(|e| RunError::io(&json_path, e))?;
    Ok(Validation { report, values, checks: built.checks, figures })
}

struct Built {
    s1: Table,
    s2: Vec<Table>,
    s3: Table,
    s4: Table,
    bounces: Table,
    bounce_cycle: Table,
    s5: Table,
    s5_grid: String,
    risk_gap: Vec<Vec<f64>>,
    s5r: Table,
    s5r_grid: String,
    risk_gap_restitution: Vec<Vec<f64>>,
    s6: Vec<Table>,
    s7: Vec<Table>,
    checks: Vec<Check>,
    duty_md: String,
    sizing: Table,
    /// S1, S4, S5 and S6 with both wires.
    wires: dynamic_wire::Section,
    /// Issue 21's choices beside their thesis-literal options.
    choices: choices::Section,
}

impl Built {
    fn tables(&self) -> Vec<&Table> {
        let mut v = vec![&self.s1];
        v.extend(self.s2.iter());
        v.extend([&self.s3, &self.s4, &self.bounces, &self.bounce_cycle, &self.s5, &self.s5r]);
        v.extend(self.s6.iter());
        v.extend(self.s7.iter());
        v.push(&self.sizing);
        v.extend(self.choices.tables.iter());
        v.extend([&self.choices.s5_printed.table, &self.choices.s5r_thesis.table]);
        v
    }
}

fn build(ctx: &Ctx) -> Res<Built> {
    let s5 = s5::s5(ctx)?;
    let s5r = s5::s5_restitution(ctx)?;
    let s7 = s7::s7(ctx)?;
    let (duty_md, sizing) = s7::sizing(ctx, &s7.timeline)?;
    Ok(Built {
        s1: s1::s1(ctx)?,
        s2: s2::s2(ctx)?,
        s3: s3::s3(ctx)?,
        s4: s4::s4(ctx)?,
        bounces: s4::bounces(ctx)?,
        bounce_cycle: bounce_cycle::bounce_cycle(ctx)?,
        s5: s5.table,
        s5_grid: s5.grid_md,
        risk_gap: s5.gap,
        s5r: s5r.table,
        s5r_grid: s5r.grid_md,
        risk_gap_restitution: s5r.gap,
        s6: s6::s6(ctx)?,
        s7: s7.tables,
        checks: s7.checks,
        duty_md,
        sizing,
        wires: dynamic_wire::section(ctx)?,
        choices: choices::section(ctx)?,
    })
}

/// PASS when every check is met; "PASS, with N requirement(s) NOT MET (see above)" when the
/// rest are not met for the reasons given; FAIL otherwise.
fn overall(checks: &[Check]) -> String {
    let not_met = checks.iter().filter(|c| !c.pass).count();
    if checks.iter().any(|c| !c.acceptable()) {
        "FAIL".into()
    } else if not_met == 0 {
        "PASS".into()
    } else {
        format!(
            "PASS for the physical checks; {not_met} requirement(s) NOT MET, for the reasons given"
        )
    }
}

/// The runs' simulated times as the report states them: the distinct stop times, from the runs.
fn stop_times(done: &BTreeMap<String, Done>, quick: bool) -> String {
    let mut t: Vec<f64> = done.values().map(|d| d.loaded.scenario.stop_time).collect();
    t.sort_by(f64::total_cmp);
    t.dedup();
    let list: Vec<String> = t.iter().map(|v| format!("{} s", fmt_num(*v))).collect();
    format!(
        "{}{}",
        list.join(" or "),
        if quick { " (--quick)" } else { " (the scenarios' own stop times)" }
    )
}

fn markdown(
    args: &ValidateArgs,
    b: &Built,
    done: &BTreeMap<String, Done>,
    figures: &[PathBuf],
    out: &Path,
    n_runs: usize,
    run_time: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# ACTCCS: the thesis's studies S1–S7 reproduced\n");
    let _ = writeln!(
        s,
        "Written by `actccs validate{}{}` ({} runs, {} of simulated time each, {:.1} s wall time for the runs). Every number \
         in the \"ours\" columns was computed by those runs or by the design module in that invocation; the \"thesis\" \
         columns are typed in from the thesis table each heading cites. \"difference\" is ours − thesis (and relative to the \
         thesis); \"why\" says \"agrees\" within the row's tolerance, or gives the reason: docs/model.md's errata E1–E11 \
         (docs/model.md §9) and the findings of docs/model-notes.md. Each run's results.csv and summary.json are in \
         runs/<key>/; every number is also in report.json.\n",
        if args.quick { " --quick" } else { "" },
        args.set.iter().map(|x| format!(" --set {x}")).collect::<String>(),
        n_runs,
        stop_times(done, args.quick),
        run_time
    );
    let _ = writeln!(
        s,
        "## Physical checks (S7, planned de-/re-wiring)\n\n{}",
        checks_markdown(&b.checks)
    );
    let _ = writeln!(s, "Overall: {}\n", overall(&b.checks));
    let fig = |name: &str| -> String {
        figures
            .iter()
            .find(|f| f.file_name().is_some_and(|n| n == name))
            .map_or(String::new(), |_| format!("![{name}]({name})\n\n"))
    };
    let _ = writeln!(
        s,
        "## S1 — catenary and passive pantograph (thesis 3.2)\n\n{}{}",
        b.s1.markdown(),
        fig("s1_contact_force.png")
    );
    let _ = writeln!(s, "## S2 — half trolleybus alone (thesis 3.3)\n");
    for (i, t) in b.s2.iter().enumerate() {
        s.push_str(&t.markdown());
        match i {
            0 => s.push_str(&fig("s2_step_v14.png")),
            2 => s.push_str(&fig("s2_body_acceleration_bumps.png")),
            _ => {}
        }
    }
    let _ = writeln!(
        s,
        "## S3 — vehicle, pantograph and catenary combined (thesis 3.4)\n\n{}",
        b.s3.markdown()
    );
    let _ = writeln!(
        s,
        "## S4 — hybrid (bouncing) contact (thesis 4.2–4.3)\n\n{}{}{}{}",
        b.s4.markdown(),
        fig("s4_hybrid_vs_normal.png"),
        b.bounces.markdown(),
        fig("s4_bounce.png")
    );
    let _ = writeln!(
        s,
        "## The bounce cycle with the restitution model (thesis 4.2, Fig. 4.3.3)\n\n{}{}",
        b.bounce_cycle.markdown(),
        fig("bounce_cycle.png")
    );
    let _ = writeln!(
        s,
        "## S5 — risk map (thesis 4.4)\n\n{}{}\n{}",
        b.s5.markdown(),
        b.s5_grid,
        fig("s5_risk_map.png")
    );
    let _ = writeln!(
        s,
        "### S5 with the restitution model (contact_model = 2)\n\n{}{}\n{}",
        b.s5r.markdown(),
        b.s5r_grid,
        fig("s5_risk_map_restitution.png")
    );
    let _ = writeln!(s, "## S6 — active control at 20 m/s (thesis 5.3)\n");
    for t in &b.s6 {
        s.push_str(&t.markdown());
    }
    s.push_str(&fig("s6_passive_vs_pai_v20.png"));
    let _ = writeln!(s, "## S7 — planned de-/re-wiring at 14 m/s (thesis 6.2–6.4)\n");
    for t in &b.s7 {
        s.push_str(&t.markdown());
    }
    s.push_str(&fig("s7_dewire.png"));
    let _ =
        writeln!(s, "## Actuator sizing (thesis 6.4)\n\n{}\n{}", b.duty_md, b.sizing.markdown());
    let _ = writeln!(s, "## S1, S4, S5, S6 with both wires (issue 12)\n\n{}", b.wires.markdown);
    let _ = writeln!(
        s,
        "## The modelling choices beside the thesis (issue 21, docs/model.md E19–E21)\n"
    );
    let c = &b.choices;
    for (i, t) in c.tables.iter().enumerate() {
        s.push_str(&t.markdown());
        if i == 2 {
            s.push_str(&fig("e21_stiffness_phase.png"));
        }
    }
    for map in [&c.s5_printed, &c.s5r_thesis] {
        let _ = writeln!(s, "{}{}\n", map.table.markdown(), map.grid_md);
    }
    for k in 1..=2 {
        for m in 0..=1 {
            s.push_str(&fig(&format!("wire_shape_s1_v20_m{m}_{k}.png")));
        }
    }
    let _ = writeln!(
        s,
        "## Runs\n\n| key | purpose | scenario | overrides |\n| --- | --- | --- | --- |"
    );
    for d in done.values() {
        let sets: Vec<String> = d
            .spec
            .sets
            .iter()
            .filter(|x| !x.starts_with("outputs="))
            .map(|x| format!("`{x}`"))
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            d.spec.key,
            d.spec.purpose,
            d.spec.file,
            sets.join(" ")
        );
    }
    let _ = writeln!(s, "\n(The `outputs` override of each run, the columns its results.csv records, is not shown.) Output folder: {}", out.display());
    s
}

// ---------------------------------------------------------------------------------------------
// Figures

/// The x window of the last `n` complete spans recorded (from x ≥ 0) and its start.
pub(super) fn last_spans(x: &[f64], span: f64, n: f64) -> (f64, f64) {
    let end = x.last().copied().unwrap_or(0.0);
    let top = (end / span).floor() * span;
    let start = (top - n * span).max(x.first().copied().unwrap_or(0.0).max(0.0));
    (start, if top > start { top } else { end })
}

pub(super) fn along(d: &Done, y: Var) -> Res<(&[f64], &[f64])> {
    Ok((measure::col(&d.outcome.recorded, trolleybus::X)?, measure::col(&d.outcome.recorded, y)?))
}

fn figures_of(
    ctx: &Ctx,
    out: &Path,
    risk_gap: &[Vec<f64>],
    risk_gap_restitution: &[Vec<f64>],
) -> Res<Vec<PathBuf>> {
    let mut files = Vec::new();
    let draw = |name: &str, fig: &Stack| -> Res<PathBuf> {
        let path = out.join(name);
        stack::stack(&path, fig).map_err(|e| e.to_string())?;
        Ok(path)
    };
    let span = crate::instance_params::span(&ctx.run(runs::S1_V20)?.loaded)?.span_length;

    // S1: passive contact force along the last two spans of each run.
    let mut lines = Vec::new();
    for (key, label) in [(runs::S1_V1, "1 m/s"), (runs::S1_V14, "14 m/s"), (runs::S1_V20, "20 m/s")]
    {
        let (x, f) = along(ctx.run(key)?, catenary::F_CONTACT)?;
        let (a, b) = last_spans(x, span, 2.0);
        lines.push(Line::cropped(label, x, f, a, b, a));
    }
    files.push(draw(
        "s1_contact_force.png",
        &Stack {
            title: "S1: passive contact force along the line (last two spans of each run; supports dashed)",
            x_label: "position from a support [m]",
            panels: vec![Panel { y_label: "F_contact [N]".into(), lines }],
            markers: vec![0.0, span, 2.0 * span],
            shaded: vec![],
        },
    )?);

    // S2: the step at 14 m/s.
    let d = ctx.run(runs::S2_STEP_V14)?;
    let rec = &d.outcome.recorded;
    let z0f = measure::col(rec, trolleybus::Z0F)?;
    let t0 = rec.time.iter().zip(z0f).find(|(_, z)| z.abs() > 1e-12).map_or(0.0, |(t, _)| *t) - 0.3;
    let t1 = t0 + 5.0;
    let t = &rec.time;
    let mut disp = Vec::new();
    for (c, l) in [
        (trolleybus::Z0F, "z0f road, front"),
        (trolleybus::Z1F, "z1f"),
        (trolleybus::Z1R, "z1r"),
        (trolleybus::Z2, "z2 body"),
    ] {
        disp.push(Line::cropped(l, t, measure::col(rec, c)?, t0, t1, 0.0));
    }
    files.push(draw(
        "s2_step_v14.png",
        &Stack {
            title: "S2: half trolleybus over the 0.05 m step at 14 m/s (Table 3.3.2)",
            x_label: "t [s]",
            panels: vec![
                Panel { y_label: "displacement [m]".into(), lines: disp },
                Panel {
                    y_label: "a2 body [m/s²]".into(),
                    lines: vec![Line::cropped(
                        "a2",
                        t,
                        measure::col(rec, trolleybus::A2)?,
                        t0,
                        t1,
                        0.0,
                    )],
                },
            ],
            markers: vec![],
            shaded: vec![],
        },
    )?);

    // S2: body acceleration over bumps.
    let mut panels = Vec::new();
    for (key, v) in runs::S2_BUMPS {
        let d = ctx.run(key)?;
        let rec = &d.outcome.recorded;
        let a2 = measure::col(rec, trolleybus::A2)?;
        let h = if rec.time.len() > 1 { rec.time[1] - rec.time[0] } else { 1e-3 };
        let mut wk = WkFilter::new(h);
        let weighted: Vec<f64> = a2.iter().map(|&a| wk.filter(a)).collect();
        let from = d.loaded.scenario.stats_from;
        let end = rec.time.last().copied().unwrap_or(from);
        panels.push(Panel {
            y_label: format!("{v} m/s: a2 [m/s²]"),
            lines: vec![
                Line::cropped("a2", &rec.time, a2, from, end, 0.0),
                Line::cropped("a2, Wk-weighted", &rec.time, &weighted, from, end, 0.0),
            ],
        });
    }
    files.push(draw(
        "s2_body_acceleration_bumps.png",
        &Stack {
            title: "S2: body vertical acceleration over bumps (Table 3.3.4), statistics window",
            x_label: "t [s]",
            panels,
            markers: vec![],
            shaded: vec![],
        },
    )?);

    // S4: normal vs hybrid, with defaults and with 15 m of rigid hardware.
    let mut panels = Vec::new();
    for (pair, label) in [
        ((runs::S4_NORMAL_V20, runs::S1_V20), "20 m/s"),
        ((runs::S4_HW15_NORMAL, runs::S4_HW15), "20 m/s, L_rh 15 m"),
    ] {
        let mut lines = Vec::new();
        for (key, l) in [(pair.0, "normal (bilateral)"), (pair.1, "hybrid (unilateral)")] {
            let (x, f) = along(ctx.run(key)?, catenary::F_CONTACT)?;
            let (a, b) = last_spans(x, span, 2.0);
            lines.push(Line::cropped(l, x, f, a, b, a));
        }
        // The normal model's curve, wide underneath, shows where the hybrid one covers it.
        lines[0] = std::mem::replace(&mut lines[0], Line::new("", vec![])).wide();
        panels.push(Panel { y_label: format!("{label}: F_contact [N]"), lines });
    }
    files.push(draw(
        "s4_hybrid_vs_normal.png",
        &Stack {
            title: "S4: normal vs hybrid contact (Table 4.3.1), last two spans",
            x_label: "position from a support [m]",
            panels,
            markers: vec![0.0, span, 2.0 * span],
            shaded: vec![],
        },
    )?);

    // S4: one bouncing span with 15 m of hardware.
    let d = ctx.run(runs::S4_HW15)?;
    let (x, zh) = along(d, pantograph::Z_HEAD)?;
    let (a, b) = last_spans(x, span, 1.0);
    let rec = &d.outcome.recorded;
    files.push(draw(
        "s4_bounce.png",
        &Stack {
            title: "S4: a flight of the head, 20 m/s, L_rh 15 m (last span)",
            x_label: "position from a support [m]",
            panels: vec![
                Panel {
                    y_label: "displacement [m]".into(),
                    lines: vec![
                        Line::cropped("z_head", x, zh, a, b, a),
                        Line::cropped(
                            "z_touch (contact begins)",
                            x,
                            measure::col(rec, catenary::Z_TOUCH)?,
                            a,
                            b,
                            a,
                        ),
                        Line::cropped(
                            "Z_wire (free wire)",
                            x,
                            measure::col(rec, catenary::Z_WIRE)?,
                            a,
                            b,
                            a,
                        ),
                    ],
                },
                Panel {
                    y_label: "F_contact [N]".into(),
                    lines: vec![Line::cropped(
                        "F_contact",
                        x,
                        measure::col(rec, catenary::F_CONTACT)?,
                        a,
                        b,
                        a,
                    )],
                },
            ],
            markers: vec![0.0, span],
            shaded: vec![],
        },
    )?);

    // S5: the risk map.
    let path = out.join("s5_risk_map.png");
    let map = HeatMap {
        title: "S5: largest gap (mm) between head and wire, passive",
        x_label: "v [m/s]",
        y_label: "rigid hardware L_rh [m]",
        x: &runs::S5_SPEEDS,
        y: &runs::S5_HARDWARE,
        z: risk_gap,
        contour_levels: &[],
        colorbar_label: "risk rank (Table 4.4.1)",
    };
    risk_map(&path, &map).map_err(|e| e.to_string())?;
    files.push(path);
    let path = out.join("s5_risk_map_restitution.png");
    let map = HeatMap {
        title: "S5: largest gap (mm) between head and wire, restitution model (contact_model 2)",
        z: risk_gap_restitution,
        ..map
    };
    risk_map(&path, &map).map_err(|e| e.to_string())?;
    files.push(path);
    files.push(bounce_cycle::figure(ctx, &|name, fig| draw(name, fig))?);

    // S6: passive vs PA-I at 20 m/s.
    let mut lines = Vec::new();
    for (key, l) in [(runs::S1_V20, "passive"), (runs::S6_ACTIVE_V20, "PA-I, F_ref 110 N")] {
        let (x, f) = along(ctx.run(key)?, catenary::F_CONTACT)?;
        let (a, b) = last_spans(x, span, 2.0);
        lines.push(Line::cropped(l, x, f, a, b, a));
    }
    let d = ctx.run(runs::S6_ACTIVE_V20)?;
    let (x, fa) = along(d, controller::F_ACT)?;
    let (a, b) = last_spans(x, span, 2.0);
    files.push(draw(
        "s6_passive_vs_pai_v20.png",
        &Stack {
            title: "S6: passive vs PA-I at 20 m/s (Table 5.3.4), last two spans",
            x_label: "position from a support [m]",
            panels: vec![
                Panel { y_label: "F_contact [N]".into(), lines },
                Panel {
                    y_label: "F_act [N]".into(),
                    lines: vec![Line::cropped("F_act (PA-I)", x, fa, a, b, a)],
                },
            ],
            markers: vec![0.0, span, 2.0 * span],
            shaded: vec![],
        },
    )?);

    // S7: the de-wiring run along x.
    let d = ctx.run(runs::S7_DEWIRE_V14)?;
    let rec = &d.outcome.recorded;
    let x = measure::col(rec, trolleybus::X)?;
    let c = crate::instance_params::controller(&d.loaded)?;
    let wire = measure::col(rec, catenary::WIRE_PRESENT)?;
    let gap_start = x.iter().zip(wire).find(|(_, w)| **w == 0.0).map(|(x, _)| *x);
    let gap_end = gap_start
        .and_then(|g| x.iter().zip(wire).find(|(x, w)| **x > g && **w != 0.0).map(|(x, _)| *x));
    let (a, b) = (c.x_dewire - 15.0, c.x_rewire + 30.0);
    let cr = |name: Var, label: &str| -> Res<Line> {
        Ok(Line::cropped(label, x, measure::col(rec, name)?, a, b, 0.0))
    };
    let shaded = match (gap_start, gap_end) {
        (Some(g0), Some(g1)) => vec![(g0, g1)],
        (Some(g0), None) => vec![(g0, b)],
        _ => vec![],
    };
    files.push(draw(
        "s7_dewire.png",
        &Stack {
            title: "S7: planned de-/re-wiring at 14 m/s (shaded: wire-free; dashed: lowering and raising triggers)",
            x_label: "x [m]",
            panels: vec![
                Panel {
                    y_label: "displacement [m]".into(),
                    lines: vec![cr(pantograph::Z_HEAD, "z_head")?, cr(controller::Z_DEMAND, "z_demand")?, cr(catenary::Z_WIRE, "Z_wire (free wire)")?, cr(catenary::Z_TOUCH, "z_touch (contact begins)")?],
                },
                Panel { y_label: "F_act [N]".into(), lines: vec![cr(controller::F_ACT, "F_act")?, cr(catenary::F_CONTACT, "F_contact")?.on_right_axis("F_contact [N]")] },
                Panel { y_label: "mode".into(), lines: vec![cr(controller::MODE, "mode (1 force, 2 lowering, 3 raising)")?] },
            ],
            markers: vec![c.x_dewire, c.x_rewire],
            shaded,
        },
    )?);
    Ok(files)
}
