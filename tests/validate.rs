//! `actccs validate --quick`: the report has every table, its "ours" columns are numbers, the
//! planned de-wirement's physical checks pass, and "ours" numbers are the runs' own (they equal
//! the summaries of direct runs of the same scenarios). Run in release: `cargo test --release
//! --test validate` (about 3 min: issue 21's choices and E23's designs add runs and loop measurements).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_actccs")
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)
}

/// Splits a markdown table row into its cells (an escaped `\|` stays inside a cell).
fn cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    inner.replace("\\|", "\u{1}").split('|').map(|c| c.trim().replace('\u{1}', "|")).collect()
}

/// The rows of every thesis | ours table, with the heading they are under.
fn thesis_rows(md: &str) -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    let mut heading = String::new();
    let mut in_table = false;
    for line in md.lines() {
        if let Some(h) = line.strip_prefix("### ") {
            heading = h.to_string();
            in_table = false;
        } else if line.starts_with("| quantity | thesis | ours | difference | why |") {
            in_table = true;
        } else if in_table && line.starts_with("| ---") {
            continue;
        } else if in_table && line.starts_with('|') {
            out.push((heading.clone(), cells(line)));
        } else {
            in_table = false;
        }
    }
    out
}

/// Runs one example directly and returns its summary.json.
fn direct_summary(dir: &Path, name: &str, sets: &[&str]) -> Value {
    let out = dir.join(format!("direct-{name}"));
    let mut cmd = Command::new(bin());
    cmd.args([
        "run",
        example(name).to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--no-plots",
    ]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn quick_validation_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("validate");
    let started = std::time::Instant::now();
    let o = Command::new(bin())
        .args(["validate", "--quick", "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let took = started.elapsed();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "validate failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    eprintln!("validate --quick took {took:?}");

    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // Every thesis table has its section.
    let headings: Vec<&str> = md.lines().filter_map(|l| l.strip_prefix("### ")).collect();
    for want in [
        "Table 3.2.3",
        "Table 3.3.2",
        "Table 3.3.3",
        "Table 3.3.4",
        "S2 random road",
        "S3 (thesis 3.4",
        "Table 4.3.1",
        "E4.2.3–E4.2.5",
        "S5 (thesis 4.4.4",
        "Table 5.3.2",
        "Table 5.3.3",
        "Table 5.3.4",
        "Table 6.2.1",
        "Table 6.3.1",
        "Table 6.4.1",
        "Actuator sizing",
    ] {
        assert!(
            headings.iter().any(|h| h.starts_with(want)),
            "no heading {want:?} in {headings:?}"
        );
    }

    // The "ours" column holds numbers (and the table has five columns).
    let rows = thesis_rows(&md);
    assert!(rows.len() > 200, "only {} rows", rows.len());
    for (heading, c) in &rows {
        assert_eq!(c.len(), 5, "{heading}: {c:?}");
        assert!(
            c[2].parse::<f64>().is_ok_and(f64::is_finite),
            "{heading}: ours {:?} is not a number in {c:?}",
            c[2]
        );
    }

    // The physical checks of the planned de-wirement pass.
    assert!(
        md.contains("Overall: PASS for the physical checks; 1 requirement(s) NOT MET"),
        "checks failed"
    );
    for line in
        ["the head never touches a wire-free stretch", "the head re-engages after the stretch"]
    {
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| {line}")))
            .unwrap_or_else(|| panic!("no check {line:?}"));
        assert!(row.ends_with("| PASS |"), "{row}");
    }
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["quick"], true);
    // Every check is met, or not met with its reason (NOT MET, never PASS: issue 21); the
    // thesis's 575 N actuator cannot hold the head (E9), so its check is NOT MET.
    for c in report["checks"].as_array().unwrap() {
        let met = c["pass"] == true;
        assert_eq!(c["result"], if met { "PASS" } else { "NOT MET" }, "{c}");
        assert!(met || c["not_met_reason"].as_str().is_some_and(|r| !r.is_empty()), "{c}");
    }
    let thesis_actuator = report["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "thesis 6.2 with Table 6.4.2's actuator")
        .expect("the thesis actuator's check");
    assert_eq!(thesis_actuator["result"], "NOT MET", "{thesis_actuator}");
    let row = md
        .lines()
        .find(|l| l.starts_with("| thesis 6.2 with Table 6.4.2's actuator |"))
        .expect("its row");
    assert!(
        row.contains("| NOT MET: 575 N cannot hold the head") && !row.contains("PASS"),
        "{row}"
    );
    let values: BTreeMap<String, f64> = serde_json::from_value(report["values"].clone()).unwrap();

    // The figures are beside the report.
    for f in [
        "s1_contact_force.png",
        "s4_hybrid_vs_normal.png",
        "s6_passive_vs_pai_v20.png",
        "s7_dewire.png",
        "s2_body_acceleration_bumps.png",
        "wire_shape_s1_v20_m0_1.png",
        "wire_shape_s1_v20_m1_2.png",
        "e21_stiffness_phase.png",
    ] {
        let b = std::fs::read(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(b.len() > 1000 && b.starts_with(b"\x89PNG"), "{f}");
        assert!(md.contains(&format!("]({f})")), "{f} not linked");
    }

    // Issue 21's choices beside their thesis-literal options, from their own runs. The moving
    // pivot (E19) reaches the contact force over the step, more than E3.4.1 does. (With Table
    // 3.2.2's b3 E3.4.1 barely did, < 1 N; E24's b3 carries the roof's motion through the pivot's
    // damper in E3.4.1 too: measured 45.9 N against 15.5 N with validate --quick.)
    assert!(md.contains("## The modelling choices beside the thesis (issue 21"));
    let step = |k: &str| values[&format!("e19.s3_vehicle_step_v14{k}.largest_change")];
    assert!(
        step("") > 5.0 && step("") > 2.0 * step("_base0"),
        "{} vs {}",
        step(""),
        step("_base0")
    );
    // The restitution model's contacts last what their oscillator says (E20): the head's own
    // 0.063-0.066 s on this wire (k_max 3000, mid-span 2000 N/m), E4.2.4's 0.114-0.140 s, to
    // the 1 ms of the recorded phases.
    let contact = |k: &str| values[&format!("e20.bounce_restitution_hw15_v22{k}.contact")];
    assert!((0.062..=0.068).contains(&contact("")), "head: {}", contact(""));
    assert!((0.113..=0.141).contains(&contact("_osc0")), "E4.2.4: {}", contact("_osc0"));
    assert_eq!(values["e20.dt.head.3000"], values["e20.dt.head.3000"].clamp(0.0630, 0.0631));
    // The stiffness phase (E21): both S5 maps and the 20 m/s runs under both phases.
    for k in
        ["e21.s5.e1.first_loss_l0", "e21.s5.printed.first_loss_l0", "e21.s1_passive_v20_phase1.rms"]
    {
        assert!(values.contains_key(k), "{k}");
    }
    let printed =
        std::fs::read_to_string(out.join("runs/s1_passive_v20_phase1/summary.json")).unwrap();
    let printed: Value = serde_json::from_str(&printed).unwrap();
    assert_eq!(printed["F_contact_rms"].as_f64().unwrap(), values["e21.s1_passive_v20_phase1.rms"]);

    // E23: the gains sized to Table 6.4.2's actuator keep it within its 575 N on S6's run,
    // saturated in at most 1 % of the window, at a lower K_f than today's; the dynamic-wire
    // design is found and measured, or reported NOT MET.
    assert!(values["e23.sized.qs.saturated"] <= 1.0, "{}", values["e23.sized.qs.saturated"]);
    assert!(values["e23.sized.qs.f_act_min"] >= -575.0 - 1e-6);
    assert!(values["e23.sized.qs.f_act_max"] <= 575.0 + 1e-6);
    assert!(values["e23.sized.gains"] < values["e23.today.gains"]);
    if values["e23.dynamic_design_found"] == 1.0 {
        assert!(values.contains_key("e23.dynamic.dyn.pm"));
    } else {
        assert!(md.contains("the design requirement is NOT MET"));
    }

    // E24: the boom damper at the pivot (the default b3 432000, c_w 0) keeps the quasi-static
    // wire in contact at 20 m/s where the thesis's b3 150 with c_w = 0 loses it, at least halves
    // the dynamic wire's loss there against the old defaults (b3 150, c_w 120), and today's gains
    // meet PM ≥ 60°, GM ≥ 6 dB on the dynamic wire with it (E23's row) and not with the
    // thesis's b3 (E24's, 40.3° in docs/model.md); the run behind a row is its own summary.
    let e24 = |case: &str, setting: &str| values[&format!("e24.{case}.{setting}.loss")];
    assert!(e24("s1_passive_v20", "cw0") > 0.0 && e24("s1_passive_v20", "default") == 0.0);
    let (plain, damped) = (e24("dw_s1_v20", "old"), e24("dw_s1_v20", "default"));
    assert!(damped <= 0.5 * plain, "dynamic wire, 20 m/s: {damped} vs {plain}");
    assert!(values["e23.today.dyn.pm"] >= 60.0 && values["e23.today.dyn.gm"] >= 6.0);
    assert!(values["e24.dyn_pm"] < 60.0, "b3 150: {}", values["e24.dyn_pm"]);
    let run = std::fs::read_to_string(out.join("runs/dw_s1_v20/summary.json")).unwrap();
    let run: Value = serde_json::from_str(&run).unwrap();
    assert_eq!(run["contact_loss_pct"].as_f64().unwrap(), damped);

    // E25: the two wires over 16-24 m/s. The dynamic wire loses contact from a lower speed
    // than the quasi-static wire; the quasi-static wire given the string's stiffness under the
    // head loses it in between (the stiffness's share); the string is softer under the head on
    // average; a row's loss is its own run's summary.
    let onset = |w: &str| values[&format!("e25.{w}.onset")];
    assert!(
        onset("dw") < onset("qk") && onset("qk") < onset("qs"),
        "{onset:?}",
        onset = [onset("dw"), onset("qk"), onset("qs")]
    );
    assert!(values["e25.dw.k_harmonic"] < values["e25.qs.k_harmonic"]);
    assert!(values["e25.dw.own_motion_max"] > 0.0);
    let sweep = std::fs::read_to_string(out.join("runs/speeds_dw_v20.0/summary.json")).unwrap();
    let sweep: Value = serde_json::from_str(&sweep).unwrap();
    assert_eq!(sweep["contact_loss_pct"].as_f64().unwrap(), values["e25.speeds_dw_v20.0.loss"]);
    assert!(md.contains("### E25"));

    // Both wires side by side (issue 12): the dynamic wire's numbers are its own runs', and it
    // is not the quasi-static wire (at 1 m/s the two agree on the mean within 2 %).
    assert!(md.contains("## S1, S4, S5, S6 with both wires"));
    let (q, d) = (values["wires.s1_passive_v1.F_mean"], values["wires.dw_s1_v1.F_mean"]);
    assert!((d / q - 1.0).abs() < 0.02, "1 m/s: {d} vs {q}");
    assert!(values["wires.dw_s1_v20.F_std"] != values["wires.s1_passive_v20.F_std"]);
    let dw = std::fs::read_to_string(out.join("runs/dw_s1_v20/summary.json")).unwrap();
    let dw: Value = serde_json::from_str(&dw).unwrap();
    let std = dw["F_contact_std"].as_f64().unwrap();
    assert_eq!(std, values["wires.dw_s1_v20.F_std"]);
    // The PA-I loop's margins measured on both wires (src/validate/loop_gain.rs): on the
    // quasi-static wire near 8.9 dB (E24's damper; the design's 10.26 dB is E8's plant, b3 150
    // with c_w 120); the dynamic wire's phase margin above 60° (≈ 40° with b3 150).
    assert!(md.contains("The PA-I loop's margins with both wires"));
    assert!((values["wires.loop.qs.gm"] - 8.9).abs() < 0.5, "{}", values["wires.loop.qs.gm"]);
    assert!(values["wires.loop.dyn.pm"] >= 60.0, "{}", values["wires.loop.dyn.pm"]);

    // Spot checks: two "ours" numbers are the summaries of direct runs of the same scenarios
    // (same stop time; the validate runs only add recorded columns).
    let stop = "stop_time=10.0";
    let p14 = direct_summary(tmp.path(), "passive_v14.toml", &[stop]);
    let a20 = direct_summary(tmp.path(), "active_v20.toml", &[stop]);
    for (key, direct, label) in [
        ("t323.v14.rms", p14["F_contact_rms"].as_f64().unwrap(), "14 m/s: F_ic RMS (N)"),
        ("t534.f_act_min", a20["F_act_min"].as_f64().unwrap(), "PA-I: F_a min (N)"),
    ] {
        let ours = values[key];
        assert!(
            (ours - direct).abs() <= 1e-9 * direct.abs().max(1.0),
            "{key}: report {ours} vs direct run {direct}"
        );
        let row =
            rows.iter().find(|(_, c)| c[0] == label).unwrap_or_else(|| panic!("no row {label:?}"));
        assert_eq!(row.1[2], actccs::validate::tables::fmt_num(direct), "{label}");
    }
    // An explanation is backed by a run whose row is in the report: the 20 m/s maximum's "why"
    // quotes the maximum of the run without the contact damper, as that run's own row prints it.
    let cell = |label: &str, i: usize| {
        rows.iter().find(|(_, c)| c[0] == label).unwrap_or_else(|| panic!("no row {label:?}")).1[i]
            .clone()
    };
    let cw0_max = cell("20 m/s, c_w = 0: F_ic max (N)", 2);
    assert!(values.contains_key("t323.v20.cw0.max"));
    let why = cell("20 m/s: F_ic max (N)", 4);
    assert!(
        why.starts_with("agrees") || why.contains(&format!("the maximum is {cw0_max} N")),
        "{why}"
    );
    // And a thesis number is typed in, not computed: Table 3.2.3's 105 N at 14 m/s.
    let row = rows.iter().find(|(_, c)| c[0] == "14 m/s: F_ic RMS (N)").unwrap();
    assert_eq!(row.1[1], "105.0");
}
