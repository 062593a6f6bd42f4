//! The Catenary FMU with `wire_model` = 1 (docs/dynamic-wire.md), through the importer and
//! through the master: statics against the closed form of a string on springs, its FMU state,
//! bad parameters, and the low-speed limit against the thesis's quasi-static wire (issue 12).
//! Needs target/fmu/*.fmu: `cargo build --release` first.

use std::path::Path;

use actccs::import::{Fmu, Slave};
use actccs::run::{run, RunOptions, RunOutcome};
use actccs::scenario;

mod common;
use common::fmu_path;

const T: f64 = 1.0e4;
const L: f64 = 30.0;
const K_MAX: f64 = 3000.0;
/// g·ρ/(2T), the parabolic sag of model.md §3.1.
const SAG: f64 = 9.8 * 0.95 / (2.0 * T);

fn open() -> Fmu {
    let path = fmu_path("Catenary");
    Fmu::open(&path).unwrap_or_else(|e| panic!("opening {}: {e}", path.display()))
}

fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.description().variable(name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

/// A dynamic-wire Catenary, initialized with the head at `x` resting on the static profile.
fn start(fmu: &Fmu, name: &str, x: f64, f_static: f64) -> Slave {
    let mut s = fmu.instantiate(name, false).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.set_integer(&[vr(fmu, "wire_model")], &[1]).unwrap();
    // Point supports (no fillet, docs/model.md E13): the closed forms' string.
    s.set_real(&[vr(fmu, "support_width")], &[0.0]).unwrap();
    let zc = SAG * x.rem_euclid(L) * (x.rem_euclid(L) - L);
    s.set_real(&[vr(fmu, "x"), vr(fmu, "z_head"), vr(fmu, "F_static")], &[x, zc, f_static])
        .unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

fn get(s: &mut Slave, fmu: &Fmu, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(fmu, n)).collect();
    let mut out = vec![0.0; vrs.len()];
    s.get_real(&vrs, &mut out).unwrap();
    out
}

/// The support spring that gives k_max at the supports of a periodic line, and the decay ratio
/// r of r + 1/r = 2 + k_s·L/T, written out here from the derivation (not the crate's code).
fn closed_form() -> (f64, f64, f64) {
    let t = T / L;
    let k_s = -2.0 * t + (4.0 * t * t + K_MAX * K_MAX).sqrt();
    let b = 2.0 + k_s / t;
    let r = (b - (b * b - 4.0).sqrt()) / 2.0;
    (k_s, (k_s * k_s + 4.0 * k_s * t).sqrt(), r)
}

#[test]
fn a_head_at_rest_deflects_the_wire_by_the_closed_form() {
    let fmu = open();
    let f = 100.0;
    let (k_s, k_sup, r) = closed_form();
    for (x, xi) in [(15.0, 0.5), (7.5, 0.25), (30.0, 0.0)] {
        let mut s = start(&fmu, "at_rest", x, f);
        for i in 0..500 {
            s.do_step(i as f64 * 1e-3, 1e-3).unwrap();
        }
        let out = get(&mut s, &fmu, &["w_head", "F_contact", "support_uplift", "K_wire"]);
        // A unit force at ξ: the string on rigid supports plus the supports' own motion.
        let c = L * xi * (1.0 - xi) / T
            + ((1.0 - xi) * (1.0 - xi) + xi * xi + 2.0 * r * xi * (1.0 - xi)) / k_sup;
        assert!((out[0] / (f * c) - 1.0).abs() < 0.01, "x = {x}: w_head {} vs {}", out[0], f * c);
        assert!((out[1] / f - 1.0).abs() < 0.01, "x = {x}: F_contact {}", out[1]);
        assert!((out[3] - 1.0 / (c + 1.0 / 1.0e4)).abs() < 1e-6 * out[3], "K_wire {}", out[3]);
        if xi == 0.5 {
            // Each support of the loaded span: the reactions f/2 into the line, (1 + r)/K_sup.
            let expected = f * 0.5 * (1.0 + r) / k_sup;
            assert!((out[2] / expected - 1.0).abs() < 0.01, "uplift {} vs {expected}", out[2]);
            assert!((1.0 / c - 1.0 / (L / (4.0 * T) + 1.0 / (k_s + k_sup))).abs() < 1e-6);
        }
        if xi == 0.0 {
            assert!((1.0 / c - K_MAX).abs() < 1e-9, "k_max at a support: {}", 1.0 / c);
        }
    }
}

#[test]
fn the_dynamic_wire_round_trips_through_the_fmu_state() {
    let fmu = open();
    let (v, v_in, z_in) = (vr(&fmu, "v"), vr(&fmu, "x"), vr(&fmu, "z_head"));
    let watch = ["F_contact", "w_head", "support_uplift", "w_monitor2"];
    let run = |s: &mut Slave, from: usize, steps: usize| {
        for i in from..from + steps {
            let t = i as f64 * 1e-3;
            let x = 20.0 + 20.0 * t;
            // The head bobs 5 mm about the static profile while travelling at 20 m/s.
            let z = SAG * x.rem_euclid(L) * (x.rem_euclid(L) - L) + 5e-3 * (40.0 * t).sin();
            s.set_real(&[v, v_in, z_in], &[20.0, x, z]).unwrap();
            s.do_step(t, 1e-3).unwrap();
        }
        get(s, &fmu, &watch)
    };
    let mut a = start(&fmu, "a", 20.0, 100.0);
    run(&mut a, 0, 300);
    let saved = a.get_fmu_state().unwrap();
    let after = run(&mut a, 300, 400);
    assert!(after[1] != 0.0 && after[3] != 0.0, "the wire moves: {after:?}");
    a.set_fmu_state(&saved).unwrap();
    assert_eq!(run(&mut a, 300, 400), after, "replayed bit for bit");
    let bytes = a.serialize_fmu_state(&saved).unwrap();
    let mut b = start(&fmu, "b", 20.0, 100.0);
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).unwrap();
    assert_eq!(run(&mut b, 300, 400), after, "continued in another instance bit for bit");
}

#[test]
fn bad_wire_parameters_are_errors_that_name_them() {
    let fmu = open();
    for (name, value, expected) in [
        ("wire_damping", 1.5, "wire_damping = 1.5: must be < 1"),
        ("monitor_x2", f64::NAN, "monitor_x2 = NaN: must be finite"),
    ] {
        let mut s = fmu.instantiate("bad", true).unwrap();
        s.setup_experiment(0.0, None).unwrap();
        s.set_integer(&[vr(&fmu, "wire_model")], &[1]).unwrap();
        let set = s.set_real(&[vr(&fmu, name)], &[value]);
        let outcome = set
            .and_then(|_| s.enter_initialization_mode())
            .and_then(|_| s.exit_initialization_mode());
        let log: Vec<String> = s.take_log().into_iter().map(|r| r.message).collect();
        let Err(error) = outcome else { panic!("{name} = {value} accepted") };
        let text = format!("{error} {log:?}");
        assert!(text.contains(expected), "{name}: {text}");
    }
}

fn passive(wire_model: i32, sets: &[&str], dir: &Path) -> RunOutcome {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/passive_v1.toml");
    let mut overrides: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    overrides.push(format!("catenary.wire_model={wire_model}"));
    // Both wires with point supports: the dynamic string has no fillet of its own.
    overrides.push("catenary.support_width=0".to_string());
    let loaded = scenario::load(&example, &overrides).unwrap();
    run(
        &loaded,
        &RunOptions {
            out_dir: dir.to_path_buf(),
            quiet: true,
            plots: false,
            fmus: None,
            record_all: false,
        },
    )
    .unwrap()
}

#[test]
fn at_1_m_s_the_dynamic_wire_agrees_with_the_quasi_static_one() {
    // Issue 12's low-speed limit: a passive run at 1 m/s (60 s), F_contact mean within 2 %,
    // RMS within 3 %, range within 20 %.
    let tmp = tempfile::tempdir().unwrap();
    let sets = ["stop_time=60"];
    let quasi = passive(0, &sets, &tmp.path().join("0")).summary;
    let dynamic = passive(1, &sets, &tmp.path().join("1")).summary;
    let rel = |a: Option<f64>, b: Option<f64>| (a.unwrap() / b.unwrap() - 1.0).abs();
    let range = |s: &actccs::observer::statistics::Summary| {
        s.F_contact_max.unwrap() - s.F_contact_min.unwrap()
    };
    eprintln!(
        "mean {:?} / {:?}, rms {:?} / {:?}, range {} / {}",
        dynamic.F_contact_mean,
        quasi.F_contact_mean,
        dynamic.F_contact_rms,
        quasi.F_contact_rms,
        range(&dynamic),
        range(&quasi)
    );
    assert!(rel(dynamic.F_contact_mean, quasi.F_contact_mean) < 0.02);
    assert!(rel(dynamic.F_contact_rms, quasi.F_contact_rms) < 0.03);
    assert!((range(&dynamic) / range(&quasi) - 1.0).abs() < 0.20);
}
