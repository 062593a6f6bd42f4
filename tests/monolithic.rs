//! The co-simulation (Gauss–Seidel, 1 ms, zero-order-hold exchange) against the monolithic
//! reference (physics crate only, one RK4 over the whole system at 1e-5 s) on the 30 s
//! passive and PA-I runs at 20 m/s: F_contact mean within 0.5 %, std within 2 %, max within
//! 3 %, contact loss within 1 percentage point. Needs target/fmu/*.fmu: `cargo build --release`
//! first.

use std::path::{Path, PathBuf};

use actccs::monolithic::{simulate, DEFAULT_FINE_STEP};
use actccs::observer::statistics::Summary;
use actccs::run::{run, RunOptions};
use actccs::scenario::{self, Algorithm, Loaded};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)
}

fn relative(cosim: Option<f64>, mono: Option<f64>, what: &str) -> f64 {
    let (c, m) = (
        cosim.unwrap_or_else(|| panic!("co-sim {what} missing")),
        mono.unwrap_or_else(|| panic!("monolithic {what} missing")),
    );
    assert!(m.abs() > 1e-9, "{what}: monolithic {m}");
    (c - m).abs() / m.abs()
}

/// The co-simulation's and the monolithic reference's summaries of `loaded`.
fn both(loaded: &Loaded, what: &str) -> (Summary, Summary) {
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out_dir: dir.path().to_path_buf(),
        quiet: true,
        plots: false,
        fmus: None,
        record_all: false,
    };
    let cosim =
        run(loaded, &options).unwrap_or_else(|e| panic!("{what}: co-simulation: {e}")).summary;
    let mono =
        simulate(loaded, DEFAULT_FINE_STEP).unwrap_or_else(|e| panic!("{what}: monolithic: {e}"));
    (cosim, mono)
}

fn compare(file: &str) -> (Summary, Summary) {
    let loaded: Loaded = scenario::load(&example(file), &[]).unwrap();
    let s = &loaded.scenario;
    // The requirement is about the default co-simulation: Gauss–Seidel at 1 ms, 30 s.
    assert_eq!((s.algorithm, s.step, s.stop_time), (Algorithm::GaussSeidel, 1e-3, 30.0), "{file}");
    let (cosim, mono) = both(&loaded, file);
    assert_eq!(cosim.samples, mono.samples, "{file}: the same statistics window");
    let mean = relative(cosim.F_contact_mean, mono.F_contact_mean, "mean");
    let std = relative(cosim.F_contact_std, mono.F_contact_std, "std");
    let max = relative(cosim.F_contact_max, mono.F_contact_max, "max");
    let loss = (cosim.contact_loss_pct.unwrap() - mono.contact_loss_pct.unwrap()).abs();
    let report = format!(
        "{file}: co-sim {cosim:?}\nmonolithic {mono:?}\nrelative differences: mean {:.3} %, std {:.3} %, max {:.3} %, contact loss {loss:.3} points",
        100.0 * mean,
        100.0 * std,
        100.0 * max
    );
    eprintln!("{report}");
    assert!(mean <= 0.005, "F_contact mean beyond 0.5 %: {report}");
    assert!(std <= 0.02, "F_contact std beyond 2 %: {report}");
    assert!(max <= 0.03, "F_contact max beyond 3 %: {report}");
    assert!(loss <= 1.0, "contact_loss_pct beyond 1 point: {report}");
    (cosim, mono)
}

#[test]
fn passive_at_20_m_s_agrees_with_the_monolithic_reference() {
    let (_, mono) = compare("passive_v20.toml");
    // docs/model.md §8: passive at 20 m/s, the force dips to ≈ 14 N at the supports (with the
    // calibrated 89 N uplift of E12; the thesis reaches 0 there).
    let min = mono.F_contact_min.unwrap();
    assert!(mono.F_act_max.is_none() && min > 5.0 && min < 25.0, "{mono:?}");
}

#[test]
fn active_at_20_m_s_agrees_with_the_monolithic_reference() {
    let (_, mono) = compare("active_v20.toml");
    // docs/model.md §8: PA-I at 20 m/s, no contact loss, mean within a few N of F_ref = 110 N.
    assert_eq!(mono.contact_loss_pct, Some(0.0));
    assert!((mono.F_contact_mean.unwrap() - 110.0).abs() < 3.0, "{mono:?}");
}

#[test]
fn only_the_standard_system_is_simulated() {
    let text = std::fs::read_to_string(example("passive_v20.toml")).unwrap();
    let extra = format!("{text}\n[instances.other]\nfmu = \"Catenary\"\n");
    let scenario = scenario::parse(&extra, "extra.toml", &[]).unwrap();
    let loaded = Loaded { scenario, file: "extra.toml".into(), base_dir: example("") };
    let e = simulate(&loaded, DEFAULT_FINE_STEP).unwrap_err().to_string();
    assert!(e.contains("instance 'other'"), "{e}");
    let scenario =
        scenario::parse(&text, "p.toml", &["standard_connections=false".into()]).unwrap();
    let loaded = Loaded { scenario, file: "p.toml".into(), base_dir: example("") };
    assert!(simulate(&loaded, DEFAULT_FINE_STEP)
        .unwrap_err()
        .to_string()
        .contains("standard_connections"));
}

#[test]
fn parameters_come_from_the_fmu_instances() {
    // A parameter set in the scenario reaches the monolithic model through fmi2Get: the
    // calibrated uplift sets the mean contact force (docs/model.md E12), and the contact
    // damping the spread (E7).
    // 5–8 s: two whole spans at 20 m/s (passive_v20 counts from 6 s for its 30 s, E12).
    let short = ["stop_time=8".to_string(), "stats_from=5".to_string()];
    let run = |extra: &[&str]| {
        let mut set = short.to_vec();
        set.extend(extra.iter().map(|s| s.to_string()));
        simulate(&scenario::load(&example("passive_v20.toml"), &set).unwrap(), DEFAULT_FINE_STEP)
            .unwrap()
    };
    let default = run(&[]);
    let lower = run(&["pantograph.F_uplift=60"]);
    // E7's contact damper (default 0 since E24) takes out spread.
    let damped = run(&["catenary.c_w=120"]);
    let shift = default.F_contact_mean.unwrap() - lower.F_contact_mean.unwrap();
    // 29 N less preload; a little more is lost where the lighter head leaves the wire.
    assert!(shift > 28.0 && shift < 40.0, "F_uplift 89 → 60 N moves the mean by {shift} N");
    assert!(
        damped.F_contact_std.unwrap() < default.F_contact_std.unwrap() - 1.0,
        "{damped:?} vs {default:?}"
    );
}

#[test]
fn the_restitution_model_agrees_with_the_monolithic_reference() {
    // contact_model 2 (docs/model.md §3.7) where the head bounces, the first two bouncing spans
    // (window 6-9 s). The monolithic model steps the same automaton between its fine steps.
    // With E24's defaults the head bounces at 22 m/s on plain spans (14.2 % loss, one bounce per
    // span; on 15 m of hardware it keeps contact there); with the damping before E24 (Table
    // 3.2.2's b3, E7's c_w) at 22 m/s on 15 m of hardware (E20, Fig. 4.3.3).
    let cases: [&[&str]; 2] =
        [&[], &["catenary.hardware_length=15", "pantograph.b3=150", "catenary.c_w=120"]];
    for extra in cases {
        let set: Vec<String> = ["catenary.contact_model=2", "trolleybus.v=22", "stop_time=9"]
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect();
        let loaded = scenario::load(&example("passive_v20.toml"), &set).unwrap();
        let (cosim, mono) = both(&loaded, "restitution");
        let report = format!("{extra:?}: co-sim {cosim:?}\nmonolithic {mono:?}");
        assert!(cosim.n_separations >= 2, "the head bounces: {report}");
        assert!(
            cosim.n_separations.abs_diff(mono.n_separations) <= 1,
            "the same bounces: {report}"
        );
        let rms = relative(cosim.F_contact_rms, mono.F_contact_rms, "rms");
        assert!(rms <= 0.01, "F_contact RMS beyond 1 %: {report}");
        let loss = (cosim.contact_loss_pct.unwrap() - mono.contact_loss_pct.unwrap()).abs();
        assert!(loss <= 1.0, "contact loss beyond 1 point: {report}");
    }
}

#[test]
fn the_moving_pivot_agrees_with_the_monolithic_reference_and_reaches_the_contact_force() {
    // pantograph.base_model (docs/model.md §4.3, E19) over S3's 0.05 m step at 14 m/s (the
    // front tyre reaches it at 6.5 s; window 5-12 s at a fine step of 1e-4 s): both models
    // agree with the co-simulation, and the pivot on the roof (1) moves the contact force's
    // maximum by more than 5 N where the thesis's E3.4.1 (0) moves it by under 1 N: E19's
    // finding, made with the damping before E24 (b3 150, c_w 120), set here. With the defaults'
    // damper at the pivot it does not hold: measured 1.2 N (1) against 8.0 N (0), E24.
    let old = ["pantograph.b3=150".to_string(), "catenary.c_w=120".to_string()];
    let mut max = Vec::new();
    for model in [0, 1] {
        let mut set = vec![format!("pantograph.base_model={model}"), "stop_time=12".to_string()];
        set.extend(old.iter().cloned());
        let loaded = scenario::load(&example("vehicle_step_v14.toml"), &set).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let options = RunOptions {
            out_dir: dir.path().to_path_buf(),
            quiet: true,
            plots: false,
            fmus: None,
            record_all: false,
        };
        let cosim = run(&loaded, &options).unwrap().summary;
        let mono = simulate(&loaded, 1e-4).unwrap();
        let report = format!("base_model {model}: co-sim {cosim:?}\nmonolithic {mono:?}");
        assert!(relative(cosim.F_contact_rms, mono.F_contact_rms, "rms") <= 0.005, "{report}");
        assert!(relative(cosim.F_contact_max, mono.F_contact_max, "max") <= 0.01, "{report}");
        max.push(mono.F_contact_max.unwrap());
    }
    let mut flat_set = vec!["stop_time=12".to_string()];
    flat_set.extend(old.iter().cloned());
    let flat = scenario::load(&example("passive_v14.toml"), &flat_set).unwrap();
    let without = simulate(&flat, 1e-4).unwrap().F_contact_max.unwrap();
    assert!((max[0] - without).abs() < 1.0, "E3.4.1: {} vs {without}", max[0]);
    assert!(max[1] - without > 5.0, "the moving pivot: {} vs {without}", max[1]);
}

#[test]
fn on_the_defaults_the_step_reaches_the_contact_force_through_the_moving_pivot() {
    // E19 restated on E24's defaults (b3 432000 at the pivot, c_w 0): S3's 0.05 m step at
    // 14 m/s (window from 5 s, the front tyre reaches the step at 6.5 s) against the
    // catenary–pantograph run without the vehicle, sample by sample. With the pivot on the roof
    // (base_model 1) the contact force departs from the flat run by ≈ 46 N at one instant, three
    // times what the thesis's E3.4.1 (0) gives (≈ 15.5 N: the pivot damper passes some of the
    // roof's motion to the boom there too), validate's E19 table "largest |F_with − F_without|".
    use actccs::observer::standard::catenary::F_CONTACT;
    let dir = tempfile::tempdir().unwrap();
    let force = |file: &str, sets: &[String], name: &str| -> (Vec<f64>, Vec<f64>) {
        let loaded = scenario::load(&example(file), sets).unwrap();
        let options = RunOptions {
            out_dir: dir.path().join(name),
            quiet: true,
            plots: false,
            fmus: None,
            record_all: false,
        };
        let rec = run(&loaded, &options).unwrap().recorded;
        (rec.time.clone(), rec.signal(F_CONTACT).expect("F_contact recorded").to_vec())
    };
    let stop = "stop_time=12".to_string();
    let (t, flat) = force("passive_v14.toml", std::slice::from_ref(&stop), "flat");
    let mut largest = Vec::new();
    for model in [0, 1] {
        let sets = [format!("pantograph.base_model={model}"), stop.clone()];
        let (tv, f) = force("vehicle_step_v14.toml", &sets, &format!("step{model}"));
        assert_eq!(tv, t, "the same time grid");
        let d = t
            .iter()
            .zip(f.iter().zip(&flat))
            .filter(|(t, _)| **t >= 5.0)
            .map(|(_, (a, b))| (a - b).abs())
            .fold(0.0, f64::max);
        largest.push(d);
    }
    eprintln!("largest |F_with - F_without|: base_model 0 {} N, 1 {} N", largest[0], largest[1]);
    assert!(largest[1] > 30.0, "the moving pivot: {} N", largest[1]);
    assert!(largest[1] > 2.0 * largest[0], "against E3.4.1: {largest:?}");
}
