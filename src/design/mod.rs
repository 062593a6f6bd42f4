//! `actccs design`: the practical design tool of thesis 5.3.4 (force loop) and 6.3.4 (position
//! loop) on the pantograph of `actccs-model`, linearized at its mid-span operating point.
//!
//! * [`plant`]: operating point and numerical linearization (F_act → F_contact or z_head).
//! * [`lti`]: state-space algebra, frequency response, poles, exact step response.
//! * [`analysis`]: margins, closed-loop poles and step metrics; the thesis's gain procedure.
//! * [`report`]: design_<mode>.md, the `--json` records and the figures ([`plots`]).
//!
//! Reference values: docs/model.md E8 and the thesis's Tables 5.3.2, 5.3.3, 6.3.1 and 6.3.4's text.

pub mod actuator;
pub mod analysis;
pub mod lti;
pub mod plant;
pub mod plots;
pub mod report;
pub mod within_actuator;

use std::path::{Path, PathBuf};

use actccs_model::controller::{ControllerParams, Gains};
use serde::Serialize;

use crate::error::RunError;
use analysis::{analyse, procedure, Analysis, Procedure};
pub use plant::Mode;
use plant::{linearize, Plant, PlantSpec};

/// The thesis's own force-loop gains (5.3.4): K 59.6, Kr 12, Tl 0.0126 s at ωlc = 22.5 rad/s.
pub const THESIS_FORCE: Gains = Gains { k: 59.6, kr: 12.0, tl: 0.0126, ti: 0.0 };
pub const THESIS_FORCE_WC: f64 = 22.5;
/// The thesis's position-loop gains (6.3.4): K 2371 N/m, Kr 8, Tl 0.048 s at ωlc = 7.31 rad/s.
pub const THESIS_POSITION: Gains = Gains { k: 2371.0, kr: 8.0, tl: 0.048, ti: 0.0 };
pub const THESIS_POSITION_WC: f64 = 7.31;
/// The phase the integrator may cost at the crossover: Table 5.3.2's PA → PA-I drop (61.1° −
/// 53.3°) and 6.3.4's (60° − 56°).
pub const DELTA_TABLE_532: f64 = 7.8;
pub const DELTA_634: f64 = 4.0;

/// Everything `actccs design` takes.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignOptions {
    pub plant: PlantSpec,
    /// Gains of both modes (§6.3 defaults), tau_meas and D_de.
    pub controller: ControllerParams,
    /// Target crossover of the procedure (rad/s): 10 (force), 7.31 (position).
    pub wc: f64,
    /// Phase-advance ratio of the procedure: Kr_f / Kr_p unless set.
    pub kr_design: Option<f64>,
    /// δ (deg): 7.8 (force, Table 5.3.2) or 4 (position, 6.3.4).
    pub delta_deg: f64,
    /// Put the measurement filter into the procedure's |L(jωc)| = 1 (E8 and the thesis do not).
    pub design_with_filter: bool,
}

impl DesignOptions {
    pub fn new(mode: Mode) -> DesignOptions {
        DesignOptions {
            plant: PlantSpec::new(mode),
            controller: ControllerParams::default(),
            wc: match mode {
                Mode::Force => 10.0,
                Mode::Position => THESIS_POSITION_WC,
            },
            kr_design: None,
            delta_deg: match mode {
                Mode::Force => DELTA_TABLE_532,
                Mode::Position => DELTA_634,
            },
            design_with_filter: false,
        }
    }

    pub fn mode(&self) -> Mode {
        self.plant.mode
    }

    /// The gains of this mode (§6.3 or as set).
    pub fn gains(&self) -> Gains {
        match self.mode() {
            Mode::Force => self.controller.force_gains(),
            Mode::Position => self.controller.position_gains(),
        }
    }

    /// The measurement filter in this mode's loop: tau_meas filters the force measurement only
    /// (§6.1), so the position loop has none.
    pub fn tau(&self) -> f64 {
        match self.mode() {
            Mode::Force => self.controller.tau_meas.max(0.0),
            Mode::Position => 0.0,
        }
    }

    pub fn kr(&self) -> f64 {
        self.kr_design.unwrap_or(self.gains().kr)
    }

    /// Applies one `--set KEY=VALUE` (all values are reals; `design_with_filter` takes 0/1 or
    /// true/false).
    pub fn set(&mut self, assignment: &str) -> Result<(), String> {
        let (key, value) = assignment
            .split_once('=')
            .ok_or_else(|| format!("--set {assignment}: expected KEY=VALUE"))?;
        let key = key.trim();
        let value = value.trim();
        if key == "design_with_filter" {
            self.design_with_filter = match value {
                "1" | "true" => true,
                "0" | "false" => false,
                _ => return Err(format!("--set {assignment}: expected true or false")),
            };
            return Ok(());
        }
        let v: f64 =
            value.parse().map_err(|_| format!("--set {assignment}: '{value}' is not a number"))?;
        if !v.is_finite() {
            return Err(format!("--set {assignment}: must be finite"));
        }
        let p = &mut self.plant;
        let pa = &mut p.pantograph;
        let c = &mut self.controller;
        let k_wire_is_mean = p.k_wire == plant::k_mean(&p.span);
        match key {
            "K_wire" => p.k_wire = v,
            "c_w" => p.c_w = v,
            "F_act0" => p.f_act0 = v,
            "z_head0" => p.z_head0 = Some(v),
            "span_length" => p.span.span_length = v,
            "tension" => p.span.tension = v,
            "rho" => p.span.rho = v,
            "k_min" => p.span.k_min = v,
            "k_max" => p.span.k_max = v,
            "hardware_length" => p.span.hardware_length = v,
            "H_cw" => {
                p.h_cw = v;
                pa.h_cw = v;
            }
            "m3" => pa.m3 = v,
            "k3" => pa.k3 = v,
            "b3" => pa.b3 = v,
            "m4" => pa.m4 = v,
            "k4" => pa.k4 = v,
            "b4" => pa.b4 = v,
            "L_pb" => pa.l_pb = v,
            "d_kp" => pa.d_kp = v,
            "d_bp" => pa.d_bp = v,
            "d_ap" => pa.d_ap = v,
            "H_pt" => pa.h_pt = v,
            "L_prl" => pa.l_prl = v,
            "L_prv" => pa.l_prv = v,
            "H_lst" => pa.h_lst = v,
            "k_stop" => pa.k_stop = v,
            "b_stop" => pa.b_stop = v,
            "K_f" => c.k_f = v,
            "Kr_f" => c.kr_f = v,
            "Tl_f" => c.tl_f = v,
            "Ti_f" => c.ti_f = v,
            "K_p" => c.k_p = v,
            "Kr_p" => c.kr_p = v,
            "Tl_p" => c.tl_p = v,
            "Ti_p" => c.ti_p = v,
            "tau_meas" => c.tau_meas = v,
            "wc" => self.wc = v,
            "Kr_design" => self.kr_design = Some(v),
            "delta" => self.delta_deg = v,
            _ => {
                return Err(format!(
                    "--set {assignment}: unknown key '{key}' (plant: K_wire, c_w, F_act0, z_head0, span and \
                     pantograph parameters by their docs/model.md names; controller: K_f, Kr_f, Tl_f, Ti_f, K_p, \
                     Kr_p, Tl_p, Ti_p, tau_meas; procedure: wc, Kr_design, delta, design_with_filter)"
                ))
            }
        }
        // K_wire follows k_min/k_max unless it was set itself.
        if k_wire_is_mean && matches!(key, "k_min" | "k_max" | "hardware_length") {
            p.k_wire = plant::k_mean(&p.span);
        }
        Ok(())
    }
}

/// One analysed controller.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    /// Where the gains come from.
    pub source: String,
    pub analysis: Analysis,
    /// The thesis's numbers for this controller, where it gives them.
    pub thesis: Option<report::ThesisValues>,
}

/// The whole design study of one mode.
#[derive(Debug, Clone)]
pub struct Study {
    pub options: DesignOptions,
    pub plant: Plant,
    pub procedure: Procedure,
    /// The procedure at the thesis's own ωlc (22.5 / 7.31 rad/s) on this plant.
    pub procedure_at_thesis_wc: Procedure,
    pub cases: Vec<Case>,
    /// E8's robustness sweep: c_w ∈ {0, 120} × K_wire ∈ 1000…3000 (force mode).
    pub sweep: Vec<report::SweepRow>,
}

fn p_of(g: Gains) -> Gains {
    Gains { k: g.k, kr: 1.0, tl: 0.0, ti: 0.0 }
}

fn pa_of(g: Gains) -> Gains {
    Gains { ti: 0.0, ..g }
}

/// Runs the study (no files written).
pub fn study(options: &DesignOptions) -> Result<Study, String> {
    let plant = linearize(&options.plant)?;
    let tau = options.tau();
    let g = options.gains();
    let design_tau = if options.design_with_filter { tau } else { 0.0 };
    let proc_ = procedure(&plant, options.wc, options.kr(), options.delta_deg, design_tau)?;
    let (thesis, thesis_wc) = match options.mode() {
        Mode::Force => (THESIS_FORCE, THESIS_FORCE_WC),
        Mode::Position => (THESIS_POSITION, THESIS_POSITION_WC),
    };
    let at_thesis = procedure(&plant, thesis_wc, thesis.kr, options.delta_deg, design_tau)?;
    // The thesis gives no Ti; Ti = 1/(ωlc·tan δ) at its own ωlc.
    let thesis_ti = 1.0 / (thesis_wc * options.delta_deg.to_radians().tan());
    let defaults = match options.mode() {
        Mode::Force => "§6.3 (K_f, Kr_f, Tl_f, Ti_f)",
        Mode::Position => "§6.3 (K_p, Kr_p, Tl_p, Ti_p)",
    };
    let list: Vec<(&str, String, Gains)> = vec![
        ("P", format!("{defaults}, K only"), p_of(g)),
        ("PA", format!("{defaults}, no integrator"), pa_of(g)),
        ("PA-I", defaults.to_string(), g),
        ("thesis P", "thesis K, P only".into(), p_of(thesis)),
        (
            "thesis PA",
            format!("thesis {}", if options.mode() == Mode::Force { "5.3.4" } else { "6.3.4" }),
            thesis,
        ),
        (
            "thesis PA-I",
            format!("thesis PA + Ti = 1/(ωlc·tan δ) = {thesis_ti:.3} s (the thesis gives no Ti)"),
            Gains { ti: thesis_ti, ..thesis },
        ),
        ("designed PA", format!("procedure at ωc = {} rad/s", options.wc), proc_.pa),
        (
            "designed PA-I",
            format!("procedure at ωc = {} rad/s, δ = {}°", options.wc, options.delta_deg),
            proc_.pai,
        ),
    ];
    let mut cases = Vec::new();
    for (name, source, gains) in list {
        let analysis = analyse(&plant, gains, tau)?;
        cases.push(Case {
            name: name.to_string(),
            source,
            analysis,
            thesis: report::thesis_values(options.mode(), name),
        });
    }
    let sweep = match options.mode() {
        Mode::Force => report::sweep(options)?,
        Mode::Position => Vec::new(),
    };
    Ok(Study {
        options: options.clone(),
        plant,
        procedure: proc_,
        procedure_at_thesis_wc: at_thesis,
        cases,
        sweep,
    })
}

/// `--json`: one record per controller.
#[derive(Debug, Clone, Serialize)]
pub struct Record {
    pub name: String,
    pub mode: Mode,
    #[serde(rename = "K")]
    pub k: f64,
    #[serde(rename = "Kr")]
    pub kr: f64,
    #[serde(rename = "Tl")]
    pub tl: f64,
    #[serde(rename = "Ti")]
    pub ti: f64,
    pub source: String,
    /// The configured loop (measurement filter tau_meas in force mode). A margin is null where
    /// there is no crossing (an infinite gain margin, or |L| never 1).
    pub gain_margin_db: Option<f64>,
    pub phase_margin_deg: Option<f64>,
    pub crossover_rad_s: Option<f64>,
    pub phase_crossover_rad_s: Option<f64>,
    pub stable: bool,
    pub tau_meas: f64,
    /// The same loop without the measurement filter.
    pub gain_margin_db_unfiltered: Option<f64>,
    pub phase_margin_deg_unfiltered: Option<f64>,
    pub crossover_rad_s_unfiltered: Option<f64>,
    pub phase_crossover_rad_s_unfiltered: Option<f64>,
    pub stable_unfiltered: bool,
    /// Every crossing of the configured loop: (ω, PM) at |L| = 1 and (ω, GM) at ∠L = −180°.
    pub gain_crossovers: Vec<analysis::Crossing>,
    pub phase_crossovers: Vec<analysis::Crossing>,
    /// Closed-loop poles [re, im] (configured loop).
    pub poles: Vec<[f64; 2]>,
    pub step: analysis::StepMetrics,
    #[serde(rename = "K_wire")]
    pub k_wire: f64,
    pub c_w: f64,
    pub thesis: Option<report::ThesisValues>,
}

impl Study {
    pub fn records(&self) -> Vec<Record> {
        let op = &self.plant.op;
        self.cases
            .iter()
            .map(|c| {
                let a = &c.analysis;
                Record {
                    name: c.name.clone(),
                    mode: self.options.mode(),
                    k: a.gains.k,
                    kr: a.gains.kr,
                    tl: a.gains.tl,
                    ti: a.gains.ti,
                    source: c.source.clone(),
                    gain_margin_db: a.margins.gain_margin_db,
                    phase_margin_deg: a.margins.phase_margin_deg,
                    crossover_rad_s: a.margins.crossover_rad_s,
                    phase_crossover_rad_s: a.margins.phase_crossover_rad_s,
                    stable: a.stable,
                    tau_meas: self.options.tau(),
                    gain_margin_db_unfiltered: a.margins_unfiltered.gain_margin_db,
                    phase_margin_deg_unfiltered: a.margins_unfiltered.phase_margin_deg,
                    crossover_rad_s_unfiltered: a.margins_unfiltered.crossover_rad_s,
                    phase_crossover_rad_s_unfiltered: a.margins_unfiltered.phase_crossover_rad_s,
                    stable_unfiltered: a.stable_unfiltered,
                    gain_crossovers: a.margins.gain_crossovers.clone(),
                    phase_crossovers: a.margins.phase_crossovers.clone(),
                    poles: a.poles.iter().map(|p| [p.re, p.im]).collect(),
                    step: a.step.metrics.clone(),
                    k_wire: op.k_wire,
                    c_w: op.c_w,
                    thesis: c.thesis.clone(),
                }
            })
            .collect()
    }
}

/// What `actccs design` writes: the report, the figures, and the JSON (returned for `--json`).
pub struct Written {
    pub dir: PathBuf,
    pub files: Vec<PathBuf>,
    pub json: String,
    pub summary: String,
}

/// `actccs design`: runs the study and writes DIR/design_<mode>.md, bode_<mode>.png,
/// nichols_<mode>.png and step_<mode>.png (no figures with `plots = false`).
pub fn run(
    mode: Mode,
    out: &Path,
    set: &[String],
    delta: Option<f64>,
    plots: bool,
) -> Result<Written, RunError> {
    let scenario_err =
        |message: String| RunError::Scenario { file: "actccs design".into(), message };
    let mut options = DesignOptions::new(mode);
    if let Some(d) = delta {
        options.delta_deg = d;
    }
    for s in set {
        options.set(s).map_err(scenario_err)?;
    }
    let st = study(&options).map_err(scenario_err)?;
    std::fs::create_dir_all(out).map_err(|e| RunError::io(out, e))?;
    let mut files = Vec::new();
    let md = out.join(format!("design_{}.md", mode.name()));
    std::fs::write(&md, report::markdown(&st)).map_err(|e| RunError::io(&md, e))?;
    files.push(md);
    if plots {
        files.extend(plots::write_all(&st, out).map_err(RunError::application)?);
    }
    let json =
        serde_json::to_string_pretty(&st.records()).map_err(|e| scenario_err(e.to_string()))?;
    Ok(Written { dir: out.to_path_buf(), files, json, summary: report::summary(&st) })
}
