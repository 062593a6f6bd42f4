//! The Catenary FMU with `wire_model` = 1 (docs/model.md §3.6), through the importer and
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
    // RMS within 3 %, range within 20 %; with the damping of issue 12's check (b3 150,
    // c_w 120), the thesis-literal comparison. NOT MET with E24's defaults (b3 432000, c_w 0):
    // mean 88.84 / 88.99 N and RMS agree, but the range is 7.47 against 9.996 N (−25 %),
    // docs/model.md E24; checked below as measured.
    let tmp = tempfile::tempdir().unwrap();
    let sets = ["stop_time=60", "pantograph.b3=150", "catenary.c_w=120"];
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
    // On the defaults the mean and RMS still agree, and the range is NOT MET as measured
    // (docs/model.md E24): the dynamic wire's 25 % narrower.
    let sets = ["stop_time=60"];
    let quasi = passive(0, &sets, &tmp.path().join("0d")).summary;
    let dynamic = passive(1, &sets, &tmp.path().join("1d")).summary;
    let ratio = range(&dynamic) / range(&quasi) - 1.0;
    eprintln!("defaults: range {} / {} ({:+.1} %)", range(&dynamic), range(&quasi), 100.0 * ratio);
    assert!(rel(dynamic.F_contact_mean, quasi.F_contact_mean) < 0.02);
    assert!(rel(dynamic.F_contact_rms, quasi.F_contact_rms) < 0.03);
    assert!((-0.28..-0.22).contains(&ratio), "the range on the defaults: {ratio}");
}

/// An example with the dynamic wire and `sets`, run by the co-simulation into `dir`.
fn run_example(file: &str, sets: &[&str], dir: &Path, record_all: bool) -> RunOutcome {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(file);
    let mut overrides: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    overrides.push("catenary.wire_model=1".to_string());
    let loaded = scenario::load(&example, &overrides).unwrap();
    let options = RunOptions {
        out_dir: dir.to_path_buf(),
        quiet: true,
        plots: false,
        fmus: None,
        record_all,
    };
    run(&loaded, &options).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn the_coupling_error_with_the_dynamic_wire_is_within_1_percent() {
    // Issue 12: the co-simulation (Gauss–Seidel, 1 ms) against the monolithic reference with
    // the same wire (the physics crate's DynamicWire, advanced at every fine step). The fine
    // step is 1e-4 s here (the run takes 2 s instead of 75 s): measured on passive_v20 over
    // 30 s it differs from 1e-5 s by 0.02 % on mean and σ. 15 s keep the test short (30 s
    // measured: passive mean +0.16 %, σ −0.17 %; active mean −0.003 %, σ −0.57 %).
    use actccs::monolithic::simulate;
    let tmp = tempfile::tempdir().unwrap();
    for file in ["passive_v20.toml", "active_v20.toml"] {
        let sets = ["stop_time=15", "catenary.wire_model=1"];
        let cosim = run_example(file, &sets, &tmp.path().join(file), false).summary;
        let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(file);
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let mono = simulate(&scenario::load(&example, &sets).unwrap(), 1e-4).unwrap();
        assert_eq!(cosim.samples, mono.samples);
        let rel = |a: Option<f64>, b: Option<f64>| (a.unwrap() / b.unwrap() - 1.0).abs();
        let (mean, std) = (
            rel(cosim.F_contact_mean, mono.F_contact_mean),
            rel(cosim.F_contact_std, mono.F_contact_std),
        );
        eprintln!(
            "{file}: mean {:?} / {:?} ({:.3} %), σ {:?} / {:?} ({:.3} %)",
            cosim.F_contact_mean,
            mono.F_contact_mean,
            100.0 * mean,
            cosim.F_contact_std,
            mono.F_contact_std,
            100.0 * std
        );
        assert!(mean < 0.01 && std < 0.01, "{file}: beyond 1 %");
        // The reference is not the quasi-static wire: at 20 m/s the string moves the force.
        assert!(mono.F_contact_std.unwrap() > 20.0, "{file}: {mono:?}");
    }
}

#[test]
fn a_head_arriving_above_the_dynamic_wire_is_dewired_in_the_run() {
    // docs/model.md §3.4 with wire_model = 1: passive at 14 m/s over a 30 m wire-free gap, the
    // free head flies to its end stop and arrives metres above the wire where it begins
    // (x = 90 m). It is de-wired there, the summary says so, and no force acts on it after.
    let tmp = tempfile::tempdir().unwrap();
    let sets =
        [r#"catenary.line=[{"spans":2},{"gap":30},{"spans":4}]"#, "stop_time=8", "stats_from=0"];
    let out = run_example("passive_v14.toml", &sets, tmp.path(), false);
    let events = &out.summary.dewirements;
    assert_eq!(events.len(), 1, "{events:?}");
    let e = &events[0];
    assert!((e.x - 90.0).abs() < 0.1 && e.height > 1.0, "{e:?}");
    let r = &out.recorded;
    let (t, f, dewired, risk) = (
        &r.time,
        r.column("catenary.F_contact").unwrap(),
        r.column("catenary.dewired").unwrap(),
        r.column("catenary.risk").unwrap(),
    );
    let after: Vec<usize> = (0..t.len()).filter(|&i| t[i] > e.t).collect();
    assert!(!after.is_empty());
    for &i in &after {
        assert!(
            dewired[i] == 1.0 && risk[i] == 5.0 && f[i] == 0.0,
            "t = {}: pushed from above",
            t[i]
        );
    }
}

#[test]
fn the_mean_contact_force_is_the_mean_uplift_at_20_m_s() {
    // Issue 12: over a run at 20 m/s the wire carries on average what the pantograph pushes
    // with, contact and flight together (the dynamic wire separates at 20 m/s: its string moves
    // away from the head). Averaged over the window the head's acceleration vanishes, so by
    // E3.2.9 (model.md §4.3) the mean contact force is the mean uplift on the head, F_static −
    // k4·(z4 − z3) (its damper's mean is b4·Δ(z4 − z3)/T ≈ 0; the head never reaches its stop
    // here). This checks that the exchange loses or creates no force on average: what the
    // catenary reports is what the pantograph was pushed with.
    use actccs_model::pantograph::PantographParams;
    let tmp = tempfile::tempdir().unwrap();
    let columns = r#"outputs=["catenary.F_contact","pantograph.F_static","pantograph.z_boom","pantograph.z_head","pantograph.h_head"]"#;
    let out = run_example("passive_v20.toml", &["stop_time=15", columns], tmp.path(), true);
    let r = &out.recorded;
    let col = |n: &str| r.column(n).unwrap_or_else(|| panic!("{n} not recorded"));
    let (t, f, fs, z3, z4, h) = (
        &r.time,
        col("catenary.F_contact"),
        col("pantograph.F_static"),
        col("pantograph.z_boom"),
        col("pantograph.z_head"),
        col("pantograph.h_head"),
    );
    let p = PantographParams::default();
    let h_od = p.derived().h_od;
    let window: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= 5.0).collect();
    assert!(window.iter().all(|&i| h[i] < h_od), "the head reached its end stop");
    let mean =
        |g: &dyn Fn(usize) -> f64| window.iter().map(|&i| g(i)).sum::<f64>() / window.len() as f64;
    let force = mean(&|i| f[i]);
    let uplift = mean(&|i| fs[i] - p.k4 * (z4[i] - z3[i]));
    let contact = window.iter().filter(|&&i| f[i] > 0.0).count() as f64 / window.len() as f64;
    eprintln!(
        "mean F_contact {force} N, mean uplift {uplift} N (F_static {} N), in contact {:.1} %",
        mean(&|i| fs[i]),
        100.0 * contact
    );
    assert!((force / uplift - 1.0).abs() < 0.005, "{force} vs {uplift}");
    assert!(contact < 0.9, "the run separates (the balance covers flight)");
}

#[test]
fn wire_shape_snapshots_are_written_and_peak_at_the_wires_own_displacement() {
    // Issue 12 / issue 15 item 7: wire_shape_<k>.png at the default times (near mid-span and
    // at the next support once the statistics begin), for both wires.
    use actccs::wire_shape;
    let tmp = tempfile::tempdir().unwrap();
    for model in [1, 0] {
        let dir = tmp.path().join(format!("m{model}"));
        let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/passive_v20.toml");
        let sets = vec!["stop_time=8".to_string(), format!("catenary.wire_model={model}")];
        let loaded = wire_shape::with_columns(&scenario::load(&example, &sets).unwrap());
        let options = RunOptions {
            out_dir: dir.clone(),
            quiet: true,
            plots: false,
            fmus: None,
            record_all: true,
        };
        let out = run(&loaded, &options).unwrap();
        let shapes = wire_shape::write(&loaded, &out.recorded, None, &dir).unwrap();
        assert_eq!(shapes.len(), 2, "model {model}: mid-span and support");
        let r = &out.recorded;
        let col = |n: &str| r.column(n).unwrap();
        for (k, (s, file)) in shapes.iter().enumerate() {
            let bytes = std::fs::read(file).unwrap();
            assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000, "{}", file.display());
            assert!(file.ends_with(format!("wire_shape_{}.png", k + 1)));
            let i = r.time.iter().position(|t| *t == s.t).unwrap();
            let phase = (s.x / 30.0).fract();
            assert!(if k == 0 { (phase - 0.5).abs() < 0.01 } else { phase < 0.01 }, "{s:?}");
            // The drawn point under the head is the wire's own displacement output there.
            let head = s.points.iter().find(|p| p.0 == s.x).unwrap().1;
            let expected = if model == 1 {
                col("catenary.w_head")[i]
            } else {
                col("catenary.F_contact")[i] / col("catenary.K_wire")[i]
            };
            assert_eq!(head, expected, "model {model}, t = {}", s.t);
            // The head is drawn where it is: pantograph.h_head relative to H_cw = 5.5 m.
            assert_eq!(s.head, col("pantograph.h_head")[i] - 5.5);
            let peak = s.points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
            if model == 0 {
                // The static string under a point force peaks under it.
                assert_eq!(peak, expected, "model 0, t = {}", s.t);
            } else {
                // The moving wire need not peak under the head; the FMU's own sample at the
                // head (w_shape16) lacks only the string inside the head's element.
                let sample = col("catenary.w_shape16")[i];
                assert!((sample - head).abs() < 1e-3, "w_shape16 {sample} vs w_head {head}");
                assert!(peak >= head && peak < head + 0.05, "peak {peak}, head {head}");
            }
        }
    }
}

#[test]
fn the_pa_i_loop_measured_by_sine_injection_gives_the_designed_margins_and_those_of_the_dynamic_wire(
) {
    // Issue 12: the PA-I controller's margins on the dynamic wire, where there is no
    // linearized plant. The measurement (src/validate/loop_gain.rs) is first checked where
    // there is one: on the quasi-static wire it must give the design study's margins (the
    // pantograph linearized at mid-span, src/design), which it does not compute the same way.
    use actccs::design::{study, DesignOptions, Mode};
    use actccs::validate::loop_gain::{margins, measure, Excitation};
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join("active_v20.toml");
    let mut options = DesignOptions::new(Mode::Force);
    options.plant = actccs::design::plant::PlantSpec::e8(Mode::Force);
    let st = study(&options).unwrap();
    let design = &st.cases.iter().find(|c| c.name == "PA-I").unwrap().analysis.margins;
    // Around the gain crossovers of both wires and the phase crossover only (8 runs, not 16).
    let ex = Excitation {
        multiples: vec![1.125, 1.25, 1.375, 2.25, 2.75, 10.75, 11.25, 11.75],
        ..Excitation::pa_i()
    };
    // The design's plant has no actuator, so the measured loop has the actuator's lag off; and
    // it is E8's (b3 150, c_w 120: src/design/plant.rs), so the runs have that damping too (the
    // defaults' own margins, b3 432000 and c_w 0, are validate's E23 and tests/validate.rs).
    let load = |m: &str| {
        let sets = [
            format!("catenary.wire_model={m}"),
            "pantograph.b3=150".to_string(),
            "catenary.c_w=120".to_string(),
        ];
        let l = scenario::load(&example, &sets).unwrap();
        actccs::validate::loop_gain::without_actuator_lag(&l)
    };
    let qs = margins(&measure(&load("0"), &ex).unwrap());
    eprintln!("quasi-static: {qs:?}\ndesign: {design:?}");
    let near = |a: Option<f64>, b: Option<f64>, tol: f64| (a.unwrap() - b.unwrap()).abs() < tol;
    // Measured over the spans (K_wire 967…3000 N/m) against mid-span's 2000 N/m: PM 85.9 against
    // 81.7°, ωc 11.2 against 11.1 rad/s, GM 10.16 against 10.26 dB at 47.8 against 48.1 rad/s.
    assert!(near(qs.phase_margin_deg, design.phase_margin_deg, 6.0), "PM");
    assert!(near(qs.crossover_rad_s, design.crossover_rad_s, 0.5), "ωc");
    assert!(near(qs.gain_margin_db, design.gain_margin_db, 0.5), "GM");
    assert!(near(qs.phase_crossover_rad_s, design.phase_crossover_rad_s, 1.0), "ω at −180°");
    // The dynamic wire (validate's 15 frequencies: PM 40.3° at 5.66 rad/s, GM 9.13 dB at
    // 46.9 rad/s): the boom mode on the string (+10.9 dB, −144° at 4.7 rad/s) takes the
    // crossover down to 5.7 rad/s with 40° of phase margin, below the thesis's 60°.
    let dy = margins(&measure(&load("1"), &ex).unwrap());
    eprintln!("dynamic: {dy:?}");
    assert!(near(dy.crossover_rad_s, Some(5.66), 0.3), "ωc");
    assert!(near(dy.phase_margin_deg, Some(40.3), 5.0), "PM");
    assert!(near(dy.gain_margin_db, Some(9.13), 0.5), "GM");
}
