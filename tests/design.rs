//! `actccs design` (src/design): the linearized plant, the loop analysis and the thesis's gain
//! procedure against docs/model.md E8 and against hand derivations. Run with `--release`.

use std::process::Command;

use actccs::design::analysis::{analyse, procedure, Loop};
use actccs::design::lti::C64;
use actccs::design::plant::{analytic, linearize, Mode, Plant, PlantSpec};
use actccs::design::{study, DesignOptions, THESIS_FORCE, THESIS_POSITION};
use actccs_model::controller::{ControllerParams, Gains};

/// E8's plant (b3 150, the default before E24) with this c_w and K_wire: E8's claims.
fn force_plant(c_w: f64, k_wire: f64) -> Plant {
    let mut spec = PlantSpec::e8(Mode::Force);
    spec.c_w = c_w;
    spec.k_wire = k_wire;
    linearize(&spec).unwrap()
}

fn position_plant() -> Plant {
    linearize(&PlantSpec::e8(Mode::Position)).unwrap()
}

fn defaults_force() -> Gains {
    ControllerParams::default().force_gains()
}

fn defaults_position() -> Gains {
    ControllerParams::default().position_gains()
}

fn near(x: Option<f64>, target: f64, tol: f64, what: &str) {
    let x = x.unwrap_or_else(|| panic!("{what}: none"));
    assert!((x - target).abs() <= tol, "{what}: {x} vs {target} ± {tol}");
}

const K_WIRES: [f64; 5] = [1000.0, 1500.0, 2000.0, 2500.0, 3000.0];

// ------------------------------------------------------------------------------------------
// The plant
// ------------------------------------------------------------------------------------------

fn assert_matrices_close(p: &Plant, what: &str) {
    let h = analytic(&p.spec, &p.op);
    for i in 0..4 {
        for j in 0..4 {
            let (a, b) = (p.ss.a[(i, j)], h.a[(i, j)]);
            assert!((a - b).abs() <= 1e-6 * b.abs().max(1.0), "{what}: A[{i},{j}] = {a} vs {b}");
        }
        assert!((p.ss.b[i] - h.b[i]).abs() <= 1e-9 * h.b[i].abs().max(1e-3), "{what}: B[{i}]");
        assert!((p.ss.c[i] - h.c[i]).abs() <= 1e-6 * h.c[i].abs().max(1.0), "{what}: C[{i}]");
    }
}

#[test]
fn linearization_matches_the_hand_derivation() {
    // Force mode at the passive point (F_act = 0): the boom bracket vanishes at rest, so the
    // θ-dependence drops out and the plant is §4.3 with cos θ frozen.
    for (c_w, k) in [(0.0, 2000.0), (120.0, 1000.0), (120.0, 3000.0)] {
        let p = force_plant(c_w, k);
        assert_eq!(p.op.f_act, 0.0);
        assert_matrices_close(&p, &format!("force c_w {c_w} K {k}"));
    }
    // With an actuator force at the point the θ-term 3·F_act·(d_ap/L_pb)·sinθ/(cosθ·L_pb·m3)
    // appears in ∂z̈3/∂z4.
    let mut spec = PlantSpec::e8(Mode::Force);
    spec.f_act0 = 300.0;
    let p = linearize(&spec).unwrap();
    let frozen = force_plant(120.0, 2000.0);
    assert!((p.ss.a[(1, 2)] - frozen.ss.a[(1, 2)]).abs() > 1e-3, "the θ-term shows");
    assert_matrices_close(&p, "force, F_act0 = 300 N");
    // Position mode: head held out of contact by the actuator (E9 with the 89 N uplift of E12:
    // ≈ 1016 N down; it was 868 N with E3.2.18's 75 N).
    let p = position_plant();
    assert!((p.op.f_act + 1016.0).abs() < 5.0, "hold-down force {}", p.op.f_act);
    assert_eq!(p.op.f_contact, 0.0);
    assert_matrices_close(&p, "position");
}

#[test]
fn operating_point_is_mid_span_static() {
    let p = force_plant(120.0, 2000.0);
    // Zc(L/2) = −gρL²/(8Tc) = −9.8·0.95·900/8e4.
    assert!((p.op.z_wire + 9.8 * 0.95 * 900.0 / 8.0e4).abs() < 1e-12);
    assert_eq!(p.op.k_wire, 2000.0);
    // F_contact = F_static + K·(z4 − Zc): the §4.3 springs at rest at z = 0 add a little.
    assert!((p.op.f_contact - p.op.f_static - 2000.0 * (p.op.z4 - p.op.z_wire)).abs() < 1e-9);
    assert!(p.op.f_contact > p.op.f_static && p.op.f_contact < p.op.f_static + 1.0);
    assert!((p.op.theta_deg - 18.8).abs() < 0.1, "θ = {}", p.op.theta_deg);
    // Default K_wire is k_mean of the default span.
    assert_eq!(PlantSpec::new(Mode::Force).k_wire, 2000.0);
}

// ------------------------------------------------------------------------------------------
// E8 reproductions
// ------------------------------------------------------------------------------------------

#[test]
fn e8_defaults_without_filter() {
    let g = defaults_force();
    let a = analyse(&force_plant(0.0, 2000.0), g, 0.0).unwrap();
    assert!(a.stable_unfiltered);
    near(a.margins_unfiltered.phase_margin_deg, 51.0, 2.0, "PM c_w 0");
    near(a.margins_unfiltered.gain_margin_db, 7.6, 0.5, "GM c_w 0");
    near(a.margins_unfiltered.crossover_rad_s, 10.2, 0.3, "ωc c_w 0");
    for (c_w, pm, gm) in [(0.0, (45.0, 52.0), (5.2, 12.3)), (120.0, (78.0, 104.0), (12.0, 14.5))] {
        let (mut pms, mut gms) = (Vec::new(), Vec::new());
        for k in K_WIRES {
            let a = analyse(&force_plant(c_w, k), g, 0.0).unwrap();
            assert!(a.stable_unfiltered, "c_w {c_w}, K {k}");
            pms.push(a.margins_unfiltered.phase_margin_deg.unwrap());
            gms.push(a.margins_unfiltered.gain_margin_db.unwrap());
        }
        let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        near(Some(lo(&pms)), pm.0, 2.0, "PM low");
        near(Some(hi(&pms)), pm.1, 2.0, "PM high");
        near(Some(lo(&gms)), gm.0, 0.5, "GM low");
        near(Some(hi(&gms)), gm.1, 0.5, "GM high");
    }
}

#[test]
fn e8_defaults_with_the_measurement_filter() {
    let g = defaults_force();
    for (c_w, pm, gm) in [(0.0, 45.0, 10.7), (120.0, 82.0, 10.3)] {
        let a = analyse(&force_plant(c_w, 2000.0), g, 0.01).unwrap();
        assert!(a.stable && a.stable_unfiltered);
        near(a.margins.phase_margin_deg, pm, 2.0, "PM filtered");
        near(a.margins.gain_margin_db, gm, 0.5, "GM filtered");
        // The filter costs phase and (c_w = 0) moves the −180° crossing down to a higher gain.
        assert!(a.margins.phase_margin_deg < a.margins_unfiltered.phase_margin_deg);
    }
}

#[test]
fn e8_thesis_force_gains() {
    // c_w = 0: unstable at every wire stiffness, crossover 50–61 rad/s beyond the head mode.
    let mut wcs = Vec::new();
    for k in K_WIRES {
        let a = analyse(&force_plant(0.0, k), THESIS_FORCE, 0.0).unwrap();
        assert!(!a.stable_unfiltered, "K_wire {k}: should be unstable");
        assert!(a.poles.iter().any(|p| p.re > 0.0));
        let wc = a.margins_unfiltered.crossover_rad_s.unwrap();
        assert!(wc > 48.0, "K_wire {k}: crossover {wc} beyond the head mode");
        wcs.push(wc);
    }
    near(Some(wcs[0]), 50.0, 1.0, "crossover at 1000 N/m");
    near(Some(wcs[4]), 61.0, 1.0, "crossover at 3000 N/m");
    // c_w = 120: stable but with tiny margins. E8: GM 0.3–4.6 dB, PM 1–14°; ours 0.65–4.62 dB,
    // 2.2–14.0° (the lower ends differ by 0.35 dB / 1.2°, reported in design_force.md).
    for (k, gm, pm) in [(1000.0, 4.62, 14.0), (3000.0, 0.65, 2.2)] {
        let a = analyse(&force_plant(120.0, k), THESIS_FORCE, 0.0).unwrap();
        assert!(a.stable_unfiltered);
        near(a.margins_unfiltered.gain_margin_db, gm, 0.1, "thesis GM c_w 120");
        near(a.margins_unfiltered.phase_margin_deg, pm, 0.5, "thesis PM c_w 120");
    }
    for k in K_WIRES {
        let m = analyse(&force_plant(120.0, k), THESIS_FORCE, 0.0).unwrap().margins_unfiltered;
        let (gm, pm) = (m.gain_margin_db.unwrap(), m.phase_margin_deg.unwrap());
        assert!(
            (0.3 - 0.5..=4.6 + 0.5).contains(&gm) && (1.0 - 2.0..=14.0 + 2.0).contains(&pm),
            "K {k}: {gm} dB {pm}°"
        );
    }
}

#[test]
fn e8_procedure_rederives_the_force_defaults() {
    let pr = procedure(&force_plant(0.0, 2000.0), 10.0, 12.0, 7.8, 0.0).unwrap();
    // E8: K_f ≈ 6.5; ours 6.35 (the operating angle, see below); Tl and Ti as E8.
    assert!((pr.pa.k - 6.5).abs() <= 0.2, "K {}", pr.pa.k);
    assert!((pr.pa.k - 6.352).abs() <= 0.01, "K {}", pr.pa.k);
    assert!((pr.pa.tl - 0.029).abs() <= 0.0005, "Tl {}", pr.pa.tl);
    assert!((pr.pai.ti - 0.73).abs() <= 0.005, "Ti {}", pr.pai.ti);
    assert_eq!(pr.pai.k, pr.pa.k);
    // The explanation: E8's K follows with θ ≈ 20.8° (here produced by lowering the pivot).
    let mut spec = PlantSpec::e8(Mode::Force);
    spec.c_w = 0.0;
    spec.pantograph.h_pt = 3.3;
    let p = linearize(&spec).unwrap();
    assert!((p.op.theta_deg - 20.8).abs() < 0.1, "θ {}", p.op.theta_deg);
    let k = procedure(&p, 10.0, 12.0, 7.8, 0.0).unwrap().pa.k;
    assert!((k - 6.5).abs() < 0.02, "K at θ 20.8°: {k}");
}

#[test]
fn e8_position_mode() {
    let p = position_plant();
    // The thesis's K = 2371 N/m crosses at ≈ 2.4 rad/s with PM ≈ 36°.
    let a = analyse(&p, THESIS_POSITION, 0.0).unwrap();
    assert!(a.stable);
    near(a.margins.crossover_rad_s, 2.4, 0.15, "thesis position crossover");
    near(a.margins.phase_margin_deg, 36.0, 2.0, "thesis position PM");
    // The procedure at ωc = 7.31, Kr 8, δ 4°: K_p ≈ 10200 (ours 10101), Tl 0.048, Ti 1.96.
    let pr = procedure(&p, 7.31, 8.0, 4.0, 0.0).unwrap();
    assert!(
        (pr.pa.k - 10200.0).abs() <= 200.0 && (pr.pa.k - 10101.0).abs() < 5.0,
        "K_p {}",
        pr.pa.k
    );
    assert!((pr.pa.tl - 0.048).abs() <= 0.0005 && (pr.pai.ti - 1.96).abs() <= 0.01);
    for g in [pr.pai, defaults_position()] {
        let a = analyse(&p, g, 0.0).unwrap();
        assert!(a.stable, "{g:?}");
        near(a.margins.phase_margin_deg, 47.0, 2.0, "position PA-I PM");
        near(a.margins.gain_margin_db, 10.0, 0.5, "position PA-I GM");
    }
    // No force filter in the position loop: the configured and unfiltered loops coincide.
    let st = study(&DesignOptions::new(Mode::Position)).unwrap();
    assert_eq!(st.options.tau(), 0.0);
    for c in &st.cases {
        assert_eq!(c.analysis.margins, c.analysis.margins_unfiltered, "{}", c.name);
    }
}

/// `actccs design` linearizes the defaults (b3 432000 at the pivot, c_w 0: E24), and the
/// thesis's procedure on that plant re-derives gains within 5 % of §6.3's, whose margins there
/// meet PM ≥ 60°, GM ≥ 6 dB with the measurement filter (docs/model.md E26).
#[test]
fn the_design_plant_is_the_defaults_and_rederives_gains_near_todays() {
    use actccs_model::catenary::ContactParams;
    use actccs_model::pantograph::PantographParams;
    for mode in [Mode::Force, Mode::Position] {
        let spec = PlantSpec::new(mode);
        assert_eq!(spec.pantograph.b3, PantographParams::default().b3);
        assert_eq!(spec.c_w, ContactParams::default().c_w);
        assert_eq!((spec.pantograph.b3, spec.c_w), (432000.0, 0.0), "E24's defaults");
    }
    let force = linearize(&PlantSpec::new(Mode::Force)).unwrap();
    let pr = procedure(&force, 10.0, 12.0, 7.8, 0.0).unwrap();
    assert!((pr.pa.k - 6.807).abs() < 0.005, "K_f {}", pr.pa.k);
    assert!((pr.pa.tl - 0.0289).abs() < 0.0001 && (pr.pai.ti - 0.730).abs() < 0.001);
    assert!((pr.pa.k / defaults_force().k - 1.0).abs() < 0.05, "within 5 % of today's K_f");
    for (g, pm, gm) in [(defaults_force(), 66.5, 10.38), (pr.pai, 65.6, 9.98)] {
        let a = analyse(&force, g, 0.01).unwrap();
        assert!(a.stable, "{g:?}");
        near(a.margins.phase_margin_deg, pm, 0.2, "force PA-I PM, filtered");
        near(a.margins.gain_margin_db, gm, 0.05, "force PA-I GM, filtered");
    }
    let position = linearize(&PlantSpec::new(Mode::Position)).unwrap();
    let pr = procedure(&position, 7.31, 8.0, 4.0, 0.0).unwrap();
    assert!((pr.pa.k - 10663.0).abs() < 5.0, "K_p {}", pr.pa.k);
    assert!((pr.pa.k / defaults_position().k - 1.0).abs() < 0.05, "within 5 % of today's K_p");
    for (g, pm, gm) in [(defaults_position(), 66.3, 10.0), (pr.pai, 65.6, 9.61)] {
        let a = analyse(&position, g, 0.0).unwrap();
        assert!(a.stable, "{g:?}");
        near(a.margins.phase_margin_deg, pm, 0.2, "position PA-I PM");
        near(a.margins.gain_margin_db, gm, 0.05, "position PA-I GM");
    }
}

// ------------------------------------------------------------------------------------------
// The procedure and the loop algebra
// ------------------------------------------------------------------------------------------

#[test]
fn procedure_round_trip() {
    for (plant, wc, kr, delta) in [
        (force_plant(0.0, 2000.0), 10.0, 12.0, 7.8),
        (force_plant(120.0, 1500.0), 14.0, 6.0, 4.0),
        (position_plant(), 7.31, 8.0, 4.0),
    ] {
        let pr = procedure(&plant, wc, kr, delta, 0.0).unwrap();
        assert!((pr.pa.tl - 1.0 / (wc * kr.sqrt())).abs() < 1e-15);
        let g = plant.ss.freq(wc);
        let lead = ((kr - 1.0) / (kr + 1.0)).asin();
        let l_pa = Loop { plant: &plant, gains: pr.pa, tau: 0.0 }.open(wc);
        assert!((l_pa.norm() - 1.0).abs() < 1e-9, "|L_PA(jωc)| = {}", l_pa.norm());
        let dphi = |a: C64, b: f64| {
            ((a.arg() - b + 3.0 * std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI)
                .abs()
        };
        assert!(dphi(l_pa, g.arg() + lead) < 1e-9, "PA phase = ∠G + max lead");
        let l_pai = Loop { plant: &plant, gains: pr.pai, tau: 0.0 }.open(wc);
        assert!(dphi(l_pai, g.arg() + lead - delta.to_radians()) < 1e-9, "PA-I costs δ");
        assert!((l_pai.norm() - 1.0 / delta.to_radians().cos()).abs() < 1e-9);
        // The designed PA's headline crossover is ωc, its PM 180° + ∠G + lead.
        let a = analyse(&plant, pr.pa, 0.0).unwrap();
        near(a.margins.crossover_rad_s, wc, 1e-6 * wc, "designed crossover");
        let pm = 180.0 + (g.arg() + lead).to_degrees();
        let pm = (pm + 180.0).rem_euclid(360.0) - 180.0;
        near(a.margins.phase_margin_deg, pm, 1e-6, "designed PM");
    }
    // With the filter in the design (design_with_filter), |C·G·H(jωc)| = 1 instead.
    let p = force_plant(120.0, 2000.0);
    let pr = procedure(&p, 10.0, 12.0, 7.8, 0.01).unwrap();
    assert!((Loop { plant: &p, gains: pr.pa, tau: 0.01 }.open(10.0).norm() - 1.0).abs() < 1e-9);
}

#[test]
fn closed_loop_poles_are_roots_of_one_plus_l() {
    let p = force_plant(120.0, 2000.0);
    for (g, tau) in [
        (defaults_force(), 0.01),
        (THESIS_FORCE, 0.0),
        (Gains { kr: 1.0, tl: 0.0, ti: 0.0, ..defaults_force() }, 0.0),
    ] {
        let lp = Loop { plant: &p, gains: g, tau };
        let cl = lp.closed().unwrap();
        let poles = cl.poles();
        // 4 plant states + controller (2 for PA-I, 1 for PA, 0 for P) + filter.
        let n_c = if g.ti > 0.0 {
            2
        } else if g.kr != 1.0 {
            1
        } else {
            0
        };
        assert_eq!(poles.len(), 4 + n_c + usize::from(tau > 0.0));
        for s in poles {
            let l = lp.open_at(s);
            assert!(
                (C64::new(1.0, 0.0) + l).norm() < 1e-6 * (1.0 + l.norm()),
                "1 + L({s}) = {}",
                C64::new(1.0, 0.0) + l
            );
        }
    }
}

#[test]
fn step_metrics_and_stability_flags() {
    let p = force_plant(120.0, 2000.0);
    let g = defaults_force();
    let pai = analyse(&p, g, 0.01).unwrap();
    assert!(pai.stable && pai.poles.iter().all(|s| s.re < 0.0));
    let m = &pai.step.metrics;
    assert!(m.steady_state_error_pct.unwrap().abs() < 1e-6, "integrator: no steady-state error");
    assert!((pai.step.y.last().unwrap() - 1.0).abs() < 0.02, "settled at the end");
    let (rise, settle) = (m.rise_time_s.unwrap(), m.settling_time_s.unwrap());
    assert!(rise > 0.0 && settle > rise && settle < m.t_end_s);
    // PA: error 1/(1 + K·G(0)).
    let pa = analyse(&p, Gains { ti: 0.0, ..g }, 0.01).unwrap();
    let g0 = p.ss.dc_gain().unwrap();
    let expect = 100.0 / (1.0 + g.k * g0);
    near(pa.step.metrics.steady_state_error_pct, expect, 1e-6, "PA steady-state error");
    // Unstable loop: flagged, no metrics.
    let bad = analyse(&force_plant(0.0, 2000.0), THESIS_FORCE, 0.0).unwrap();
    assert!(!bad.stable && bad.step.metrics.rise_time_s.is_none());
    // The thesis gains go unstable with the 10 ms filter even with c_w = 120.
    let t = analyse(&p, THESIS_FORCE, 0.01).unwrap();
    assert!(t.stable_unfiltered && !t.stable);
}

// ------------------------------------------------------------------------------------------
// The command
// ------------------------------------------------------------------------------------------

fn run_design(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_actccs"))
        .arg("design")
        .args(args)
        .output()
        .expect("runs actccs")
}

#[test]
fn cli_json_has_the_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for mode in ["force", "position"] {
        let o =
            run_design(&["--mode", mode, "--json", "--no-plots", "--out", out, "--set", "c_w=120"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
        let arr = v.as_array().expect("an array");
        assert_eq!(arr.len(), 8);
        let names: Vec<&str> = arr.iter().map(|r| r["name"].as_str().unwrap()).collect();
        for n in ["P", "PA", "PA-I", "thesis PA", "designed PA-I"] {
            assert!(names.contains(&n), "{n} in {names:?}");
        }
        for r in arr {
            for key in [
                "name",
                "K",
                "Kr",
                "Tl",
                "Ti",
                "gain_margin_db",
                "phase_margin_deg",
                "crossover_rad_s",
                "stable",
            ] {
                assert!(r.get(key).is_some(), "{mode}: key {key} in {r}");
            }
            assert!(r["K"].is_number() && r["stable"].is_boolean());
            assert!(r["poles"].as_array().is_some_and(|p| !p.is_empty()));
        }
        let pai = arr.iter().find(|r| r["name"] == "PA-I").unwrap();
        assert_eq!(pai["stable"], true);
        assert!(std::path::Path::new(out).join(format!("design_{mode}.md")).exists());
    }
    // The thesis's force gains: on E8's plant (b3 150, c_w 120) stable without the filter and
    // unstable with the default one; on the defaults' (b3 432000, c_w 0: no damper under the
    // head) unstable either way, as E8 found for c_w = 0.
    for (sets, unfiltered) in [(&["b3=150", "c_w=120"][..], true), (&[][..], false)] {
        let mut args = vec!["--json", "--no-plots", "--out", out];
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = run_design(&args);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let t = v.as_array().unwrap().iter().find(|r| r["name"] == "thesis PA").unwrap().clone();
        assert_eq!(
            (t["stable"].as_bool(), t["stable_unfiltered"].as_bool()),
            (Some(false), Some(unfiltered)),
            "{sets:?}"
        );
        assert_eq!(t["tau_meas"], 0.01);
    }
    // Overrides reach the analysis; a bad key is refused.
    let o = run_design(&[
        "--json",
        "--no-plots",
        "--out",
        out,
        "--set",
        "K_f=59.6",
        "--set",
        "Tl_f=0.0126",
        "--set",
        "c_w=0",
        "--set",
        "tau_meas=0",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let pa = v.as_array().unwrap().iter().find(|r| r["name"] == "PA").unwrap().clone();
    assert_eq!((pa["K"].as_f64(), pa["stable"].as_bool()), (Some(59.6), Some(false)));
    let o = run_design(&["--no-plots", "--out", out, "--set", "nonsense=1"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown key 'nonsense'"));
}

#[test]
fn cli_writes_the_report_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_design(&["--mode", "force", "--out", dir.path().to_str().unwrap(), "--delta", "4"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["design_force.md", "bode_force.png", "nichols_force.png", "step_force.png"] {
        let p = dir.path().join(f);
        let len = std::fs::metadata(&p).unwrap_or_else(|_| panic!("{f} written")).len();
        assert!(len > 1000, "{f}: {len} bytes");
    }
    let md = std::fs::read_to_string(dir.path().join("design_force.md")).unwrap();
    for s in [
        "## Margins",
        "## Closed-loop poles",
        "## Closed-loop step response",
        "E8 against this tool",
        "δ = 4°",
        "| thesis PA |",
    ] {
        assert!(md.contains(s), "{s} in the report");
    }
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(summary.contains("procedure at wc = 10 rad/s"), "{summary}");
}

/// The terminal table names its units, and a stable loop with a negative gain margin (the
/// thesis's position PA-I) gets the sentence that says what that margin means.
#[test]
fn the_summary_names_units_and_explains_a_negative_gain_margin() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // On E8's plant (Table 3.2.2's b3 = 150): with the defaults' boom damper the thesis's
    // position PA-I has a positive gain margin (22.7 dB).
    let o = run_design(&["--mode", "position", "--no-plots", "--out", out, "--set", "b3=150"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = String::from_utf8_lossy(&o.stdout);
    let header = summary.lines().nth(1).unwrap_or_default();
    for unit in ["PM (deg)", "GM (dB)", "ωc (rad/s)", "Tl (s)", "Ti (s)"] {
        assert!(header.contains(unit), "{unit} in the header: {header}");
    }
    let row = summary.lines().find(|l| l.starts_with("thesis PA-I")).expect("thesis PA-I row");
    let fields: Vec<&str> = row.split_whitespace().collect();
    let gm: f64 = fields[fields.len() - 3].parse().unwrap();
    assert!(gm < 0.0 && fields.last() == Some(&"true"), "a stable loop with GM < 0: {row}");
    let note = summary.lines().find(|l| l.starts_with("negative GM")).expect("the note");
    assert!(note.contains("thesis PA-I") && note.contains("gain-reduction margin"), "{note}");
    // The force loop's defaults have none: no note.
    let o = run_design(&["--mode", "force", "--no-plots", "--out", out]);
    assert!(!String::from_utf8_lossy(&o.stdout).contains("negative GM"));
}

/// `design --actuator` keeps its trial runs only while it searches: OUT holds the report alone
/// afterwards (no undocumented folder of trial runs).
#[test]
fn actuator_sizing_leaves_only_its_report() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/dewire_v14.toml");
    let o = run_design(&["--actuator", scenario, "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["design_actuator.md"]);
}
