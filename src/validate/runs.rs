//! The runs behind the report: S1–S7 as ordinary scenario runs (the example scenarios, compiled
//! in, with `--set` overrides), executed in parallel over the machine's cores.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use actccs_model::catenary::SpanParams;
use actccs_model::pantograph::{thesis_static_uplift, PantographParams};
use rayon::prelude::*;

use crate::error::RunError;
use crate::observer::signals::Var;
use crate::observer::standard::{catenary, controller, pantograph, trolleybus};
use crate::run::{run, RunOptions, RunOutcome};
use crate::scenario::{parse, Loaded};
use crate::studies::embedded;

pub const PASSIVE_V1: &str = include_str!("../../examples/passive_v1.toml");
pub const PASSIVE_V14: &str = include_str!("../../examples/passive_v14.toml");
pub const PASSIVE_V20: &str = include_str!("../../examples/passive_v20.toml");
pub const NORMAL_V20: &str = include_str!("../../examples/normal_v20.toml");
pub const HARDWARE15_V20: &str = include_str!("../../examples/hardware15_v20.toml");
pub const ACTIVE_V20: &str = include_str!("../../examples/active_v20.toml");
pub const DEWIRE_V14: &str = include_str!("../../examples/dewire_v14.toml");
pub const VEHICLE_BUMPS_V14: &str = include_str!("../../examples/vehicle_bumps_v14.toml");
pub const VEHICLE_STEP_V14: &str = include_str!("../../examples/vehicle_step_v14.toml");
pub const VEHICLE_RANDOM_V20: &str = include_str!("../../examples/vehicle_random_v20.toml");
pub const TROLLEYBUS_STEP_V14: &str = include_str!("../../examples/s2/trolleybus_step_v14.toml");
pub const TROLLEYBUS_BUMPS_V14: &str = include_str!("../../examples/s2/trolleybus_bumps_v14.toml");
pub const TROLLEYBUS_RANDOM_V20: &str =
    include_str!("../../examples/s2/trolleybus_random_v20.toml");

/// Stop time of every run with `--quick` (s).
pub const QUICK_STOP_TIME: f64 = 10.0;

// Run keys.
pub const S1_V1: &str = "s1_passive_v1";
pub const S1_V14: &str = "s1_passive_v14";
pub const S1_V20: &str = "s1_passive_v20";
/// S1's explanations, each backed by a run: the wire without its contact damper (c_w = 0) at 14
/// and 20 m/s, and 1 m/s with the static uplift E3.2.18 gives with Table 3.2.2's values.
pub const S1_V14_CW0: &str = "s1_passive_v14_cw0";
pub const S1_V20_CW0: &str = "s1_passive_v20_cw0";
pub const S1_V1_PRINTED: &str = "s1_passive_v1_printed_uplift";
pub const S2_STEP_V14: &str = "s2_step_v14";
/// The same step with the body held still (m2 = 1e9 kg): what an axle's peaks are without the
/// path through the body, for S2's explanations.
pub const S2_STEP_V14_BODY_HELD: &str = "s2_step_v14_body_held";
/// The body mass of [`S2_STEP_V14_BODY_HELD`] (kg): 1e5 times Table 3.3.1's, so the body moves
/// 1e5 times less under the same suspension forces.
pub const HELD_BODY_MASS: f64 = 1.15e9;
pub const S2_BUMPS: [(&str, f64); 3] =
    [("s2_bumps_v1", 1.0), ("s2_bumps_v14", 14.0), ("s2_bumps_v20", 20.0)];
pub const S2_RANDOM: [(&str, f64); 2] = [("s2_random_v14", 14.0), ("s2_random_v20", 20.0)];
pub const S3_SMOOTH_V14: &str = "s3_vehicle_smooth_v14";
pub const S3_STEP_V14: &str = "s3_vehicle_step_v14";
pub const S3_BUMPS_V14: &str = "s3_vehicle_bumps_v14";
pub const S3_RANDOM_V14: &str = "s3_vehicle_random_v14";
pub const S3_RANDOM_V20: &str = "s3_vehicle_random_v20";
pub const S4_NORMAL_V20: &str = "s4_normal_v20";
/// Normal contact without the contact damper, beside s1_passive_v20_cw0 (hybrid): Table 4.3.1's
/// pair where the head does separate.
pub const S4_NORMAL_V20_CW0: &str = "s4_normal_v20_cw0";
pub const S4_HW15: &str = "s4_hybrid_hw15_v20";
pub const S4_HW15_NORMAL: &str = "s4_normal_hw15_v20";
pub const S4_V22: &str = "s4_hybrid_v22";
pub const S6_ACTIVE_V20: &str = "s6_active_v20";
pub const S7_DEWIRE_V14: &str = "s7_dewire_v14";
/// S7 with the thesis's actuator (Table 6.4.2, controller.actuator = 1).
pub const S7_DEWIRE_V14_THESIS: &str = "s7_dewire_v14_thesis_actuator";

/// S5 risk map (thesis 4.4.4, Table 4.4.3/4.4.4): speeds and rigid-hardware lengths.
pub const S5_SPEEDS: [f64; 9] = [14.0, 15.0, 16.0, 17.0, 18.0, 19.0, 20.0, 21.0, 22.0];
pub const S5_HARDWARE: [f64; 6] = [0.0, 1.5, 6.5, 10.0, 12.5, 15.0];

pub fn s5_key(v: f64, l_rh: f64) -> String {
    format!("s5_v{v}_lrh{l_rh}")
}

/// The S5 cell with the restitution model (`contact_model` = 2, docs/model.md §3.7).
pub fn s5r_key(v: f64, l_rh: f64) -> String {
    format!("s5r_v{v}_lrh{l_rh}")
}

/// Fig. 4.3.3's bounce cycle with the restitution model: at 20 m/s as the thesis ran it, and
/// at 22 m/s with 15 m of hardware, where the head does leave the wire.
pub const BOUNCE_V20: &str = "bounce_restitution_v20";
pub const BOUNCE_HW15_V22: &str = "bounce_restitution_hw15_v22";

/// The restitution automaton's own outputs, recorded by the bounce-cycle runs.
const BOUNCE_COLUMNS: &[Var] = &[
    catenary::BOUNCE_PHASE,
    catenary::N_IMPACTS,
    catenary::U_IMPACT,
    catenary::BOUNCE_DURATION,
    catenary::D_C,
];

/// The columns recorded by catenary–pantograph runs (and the controller's, vehicle's where
/// present): what the measurements and figures read.
const CP_COLUMNS: &[Var] = &[
    trolleybus::X,
    catenary::F_CONTACT,
    catenary::CONTACT,
    catenary::GAP,
    catenary::K_WIRE,
    catenary::Z_WIRE,
    catenary::Z_TOUCH,
    catenary::V_WIRE,
    catenary::WIRE_PRESENT,
    catenary::H_WIRE,
    pantograph::Z_HEAD,
    pantograph::V_HEAD,
    pantograph::H_HEAD,
    pantograph::Z_BOOM,
    pantograph::V_ACT,
    pantograph::F_STATIC,
];
const CONTROLLER_COLUMNS: &[Var] = &[controller::F_ACT, controller::MODE, controller::Z_DEMAND];
const VEHICLE_COLUMNS: &[Var] = &[
    trolleybus::Z2,
    trolleybus::A2,
    trolleybus::Z_BASE,
    trolleybus::A_BASE,
    trolleybus::Z0F,
    trolleybus::Z0R,
];

/// One run to make.
#[derive(Debug, Clone)]
pub struct Spec {
    pub key: String,
    /// What the run is for (shown in the report's run list).
    pub purpose: String,
    pub text: &'static str,
    /// The example it comes from (relative to the repository).
    pub file: &'static str,
    /// Overrides: the run's own, then (quick) the stop time, then the user's.
    pub sets: Vec<String>,
}

/// A completed run.
#[derive(Debug, Clone)]
pub struct Done {
    pub spec: Spec,
    pub loaded: Loaded,
    pub outcome: RunOutcome,
}

fn outputs(groups: &[&[Var]]) -> String {
    let cols: Vec<String> =
        groups.iter().flat_map(|g| g.iter()).map(|c| format!("\"{c}\"")).collect();
    format!("outputs=[{}]", cols.join(","))
}

fn spec(key: &str, purpose: &str, text: &'static str, file: &'static str, sets: &[String]) -> Spec {
    Spec { key: key.into(), purpose: purpose.into(), text, file, sets: sets.to_vec() }
}

/// The F_uplift whose static force at a support (F_uplift/(1 + k_head/k_max), E12) is what
/// E3.2.18 as printed gives there with Table 3.2.2's values (73.8 N): the thesis's own
/// parameters, for the run that shows what they would give.
pub fn printed_f_uplift() -> f64 {
    let p = PantographParams::default();
    let d = p.derived();
    let k_max = SpanParams::default().k_max;
    thesis_static_uplift(&d, p.h_cw, k_max) * (1.0 + d.k_head / k_max)
}

/// Every run of S1–S7. With `quick`, the planned de-wirement is moved three spans earlier
/// (lowering at 35 m, the gap at 60–90 m, raising at 92 m: the same positions within their
/// spans) so that it completes within the quick runs' 10 s.
pub fn specs(quick: bool) -> Vec<Spec> {
    let cp = outputs(&[CP_COLUMNS]);
    let cpc = outputs(&[CP_COLUMNS, CONTROLLER_COLUMNS]);
    let cpv = outputs(&[CP_COLUMNS, VEHICLE_COLUMNS]);
    let s = |v: &str| v.to_string();
    let mut out = vec![
        spec(
            S1_V1,
            "S1 Table 3.2.3, passive, 1 m/s",
            PASSIVE_V1,
            "examples/passive_v1.toml",
            std::slice::from_ref(&cp),
        ),
        spec(
            S1_V14,
            "S1 Table 3.2.3, passive, 14 m/s",
            PASSIVE_V14,
            "examples/passive_v14.toml",
            std::slice::from_ref(&cp),
        ),
        spec(
            S1_V20,
            "S1 Table 3.2.3 / S4 hybrid / S6 passive, 20 m/s",
            PASSIVE_V20,
            "examples/passive_v20.toml",
            std::slice::from_ref(&cp),
        ),
        spec(
            S1_V14_CW0,
            "S1: 14 m/s without the contact damper (c_w = 0), for the explanation of Table 3.2.3",
            PASSIVE_V14,
            "examples/passive_v14.toml",
            &[cp.clone(), s("catenary.c_w=0.0")],
        ),
        spec(
            S1_V20_CW0,
            "S1: 20 m/s without the contact damper (c_w = 0), for the explanation of Table 3.2.3",
            PASSIVE_V20,
            "examples/passive_v20.toml",
            &[cp.clone(), s("catenary.c_w=0.0")],
        ),
        spec(
            S1_V1_PRINTED,
            "S1: 1 m/s with the static uplift of E3.2.18 as printed (Table 3.2.2's values)",
            PASSIVE_V1,
            "examples/passive_v1.toml",
            &[cp.clone(), format!("pantograph.F_uplift={}", printed_f_uplift())],
        ),
        spec(
            S2_STEP_V14,
            "S2 Table 3.3.2, trolleybus alone, 0.05 m step, 14 m/s",
            TROLLEYBUS_STEP_V14,
            "examples/s2/trolleybus_step_v14.toml",
            &[],
        ),
        spec(
            S2_STEP_V14_BODY_HELD,
            "S2 Table 3.3.2's step with the body held still (m2 = 1.15e9 kg): the axles without the body's path",
            TROLLEYBUS_STEP_V14,
            "examples/s2/trolleybus_step_v14.toml",
            &[format!("trolleybus.m2={HELD_BODY_MASS:e}")],
        ),
    ];
    for (key, v) in S2_BUMPS {
        out.push(spec(
            key,
            &format!("S2 Tables 3.3.3/3.3.4, trolleybus alone, bumps, {v} m/s"),
            TROLLEYBUS_BUMPS_V14,
            "examples/s2/trolleybus_bumps_v14.toml",
            &[format!("trolleybus.v={v:.1}")],
        ));
    }
    for (key, v) in S2_RANDOM {
        out.push(spec(
            key,
            &format!("S2 3.3.3 text, trolleybus alone, ISO 8608 class A road, {v} m/s"),
            TROLLEYBUS_RANDOM_V20,
            "examples/s2/trolleybus_random_v20.toml",
            &[format!("trolleybus.v={v:.1}")],
        ));
    }
    out.extend([
        spec(
            S3_SMOOTH_V14,
            "S3, vehicle on a smooth road, 14 m/s",
            VEHICLE_BUMPS_V14,
            "examples/vehicle_bumps_v14.toml",
            &[cpv.clone(), s("trolleybus.road=0")],
        ),
        spec(
            S3_STEP_V14,
            "S3, vehicle over a 0.05 m step, 14 m/s",
            VEHICLE_STEP_V14,
            "examples/vehicle_step_v14.toml",
            std::slice::from_ref(&cpv),
        ),
        spec(
            S3_BUMPS_V14,
            "S3, vehicle over bumps, 14 m/s",
            VEHICLE_BUMPS_V14,
            "examples/vehicle_bumps_v14.toml",
            std::slice::from_ref(&cpv),
        ),
        spec(
            S3_RANDOM_V14,
            "S3, vehicle on a random road, 14 m/s",
            VEHICLE_RANDOM_V20,
            "examples/vehicle_random_v20.toml",
            &[cpv.clone(), s("trolleybus.v=14.0")],
        ),
        spec(
            S3_RANDOM_V20,
            "S3, vehicle on a random road, 20 m/s",
            VEHICLE_RANDOM_V20,
            "examples/vehicle_random_v20.toml",
            std::slice::from_ref(&cpv),
        ),
        spec(
            S4_NORMAL_V20,
            "S4 Table 4.3.1, normal (bilateral) contact, 20 m/s",
            NORMAL_V20,
            "examples/normal_v20.toml",
            std::slice::from_ref(&cp),
        ),
        spec(
            S4_NORMAL_V20_CW0,
            "S4 Table 4.3.1, normal contact without the contact damper (c_w = 0), 20 m/s",
            NORMAL_V20,
            "examples/normal_v20.toml",
            &[cp.clone(), s("catenary.c_w=0.0")],
        ),
        spec(
            S4_HW15,
            "S4 bounces: hybrid contact, L_rh = 15 m, 20 m/s",
            HARDWARE15_V20,
            "examples/hardware15_v20.toml",
            std::slice::from_ref(&cp),
        ),
        spec(
            S4_HW15_NORMAL,
            "S4: normal contact, L_rh = 15 m, 20 m/s",
            HARDWARE15_V20,
            "examples/hardware15_v20.toml",
            &[cp.clone(), s("catenary.contact_model=0")],
        ),
        spec(
            S4_V22,
            "S4 bounces: hybrid contact, 22 m/s (with the 89 N uplift of E12 nothing separates at 20-21 m/s)",
            PASSIVE_V20,
            "examples/passive_v20.toml",
            &[cp.clone(), s("trolleybus.v=22.0")],
        ),
        spec(
            S6_ACTIVE_V20,
            "S6 Tables 5.3.4/6.4.1, PA-I force control, 20 m/s",
            ACTIVE_V20,
            "examples/active_v20.toml",
            std::slice::from_ref(&cpc),
        ),
    ]);
    let mut dewire = vec![cpc];
    if quick {
        dewire.extend([
            s("catenary.line=[{spans=2},{gap=30.0}]"),
            s("controller.x_dewire=35.0"),
            s("controller.x_rewire=92.0"),
        ]);
    }
    out.push(spec(
        S7_DEWIRE_V14,
        "S7 Tables 6.2.1/6.4.1, planned de-/re-wiring, 14 m/s",
        DEWIRE_V14,
        "examples/dewire_v14.toml",
        &dewire,
    ));
    let thesis_actuator: Vec<String> =
        dewire.iter().cloned().chain([s("controller.actuator=1")]).collect();
    out.push(spec(
        S7_DEWIRE_V14_THESIS,
        "S7 thesis 6.2 requirements with Table 6.4.2's actuator (575 N, 0.5 m/s, 0.8 m)",
        DEWIRE_V14,
        "examples/dewire_v14.toml",
        &thesis_actuator,
    ));
    let bounce = outputs(&[CP_COLUMNS, BOUNCE_COLUMNS]);
    out.extend([
        spec(
            BOUNCE_V20,
            "Fig. 4.3.3 bounce cycle, restitution model (contact_model = 2), 20 m/s",
            PASSIVE_V20,
            "examples/passive_v20.toml",
            &[bounce.clone(), s("catenary.contact_model=2")],
        ),
        spec(
            BOUNCE_HW15_V22,
            "Fig. 4.3.3 bounce cycle, restitution model, L_rh = 15 m, 22 m/s, with the damping before \
             E24 (b3 150, c_w 120: where it bounces; with the defaults' boom damper it does not, E24)",
            PASSIVE_V20,
            "examples/passive_v20.toml",
            &[
                bounce,
                s("catenary.contact_model=2"),
                s("trolleybus.v=22.0"),
                s("catenary.hardware_length=15.0"),
                s("pantograph.b3=150"),
                s("catenary.c_w=120"),
            ],
        ),
    ]);
    for (model, key) in [(1, s5_key as fn(f64, f64) -> String), (2, s5r_key)] {
        for v in S5_SPEEDS {
            for l in S5_HARDWARE {
                let name = if model == 1 { "" } else { ", restitution model" };
                out.push(spec(
                    &key(v, l),
                    &format!("S5 risk map cell v = {v} m/s, L_rh = {l} m{name}"),
                    PASSIVE_V20,
                    "examples/passive_v20.toml",
                    &[
                        format!("trolleybus.v={v:.1}"),
                        format!("catenary.hardware_length={l:.1}"),
                        format!("catenary.contact_model={model}"),
                        s("outputs=[\"catenary.gap\"]"),
                        s("output_interval=0.1"),
                    ],
                ));
            }
        }
    }
    if quick {
        for sp in &mut out {
            sp.sets.push(format!("stop_time={QUICK_STOP_TIME:.1}"));
        }
    }
    out
}

/// The user's `--set`s that apply to a scenario: scenario keys always, `instance.parameter`
/// only where the instance exists.
pub fn applicable(text: &str, file: &str, user: &[String]) -> Result<Vec<String>, RunError> {
    let base = parse(text, file, &[])?;
    Ok(user
        .iter()
        .filter(|o| {
            let key = o.split_once('=').map_or(o.as_str(), |(k, _)| k.trim());
            key.split_once('.').is_none_or(|(inst, _)| base.instances.contains_key(inst))
        })
        .cloned()
        .collect())
}

/// Runs every spec into `out/runs/<key>/` in parallel (the global rayon pool: one thread per
/// core), returns them by key. The first failure is returned as the error.
pub fn run_all(
    specs: Vec<Spec>,
    out: &Path,
    user: &[String],
    quiet: bool,
) -> Result<BTreeMap<String, Done>, RunError> {
    let total = specs.len();
    let finished = AtomicUsize::new(0);
    let results: Vec<Result<Done, RunError>> = specs
        .into_par_iter()
        .map(|mut sp| {
            sp.sets.extend(applicable(sp.text, sp.file, user)?);
            let loaded = embedded(sp.text, sp.file, &sp.sets)?;
            let opts = RunOptions {
                out_dir: out.join("runs").join(&sp.key),
                quiet: true,
                plots: false,
                fmus: None,
                record_all: true,
            };
            let outcome =
                run(&loaded, &opts).and_then(|o| o.with_statistics(&loaded.file)).map_err(|e| {
                    RunError::Scenario { file: format!("run {}", sp.key), message: e.to_string() }
                })?;
            let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
            if !quiet {
                eprintln!("[{n:>3}/{total}] {}", sp.key);
            }
            Ok(Done { spec: sp, loaded, outcome })
        })
        .collect();
    let mut map = BTreeMap::new();
    for r in results {
        let d = r?;
        map.insert(d.spec.key.clone(), d);
    }
    Ok(map)
}
