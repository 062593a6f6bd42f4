//! Issue 25: the standard system with the Pantograph and the HalfTrolleybus imported as Model
//! Exchange (the master integrates them with its BDF, `instances.<name>.fmi_type`) against the
//! all-Co-Simulation run (their own fixed-step RK4 inside fmi2DoStep). The two integrate the
//! same equations by different methods, so they agree within the solvers' error, far inside the
//! co-simulation's coupling error documented in docs/model.md §3.6.8 (1 % on mean and σ).
//! Needs `cargo build --release` first.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// examples/vehicle_bumps_v14.toml (the suspension on, road bumps: every state of the vehicle
/// moves and the road's corners are events), 5 s, with the two FMUs imported as `fmi_type`.
fn scenario(dir: &Path, fmi_type: &str) -> PathBuf {
    let original = std::fs::read_to_string(repo().join("examples/vehicle_bumps_v14.toml")).unwrap();
    let mut text = String::new();
    for line in original.lines() {
        text.push_str(line);
        text.push('\n');
        if line == "fmu = \"Pantograph\"" || line == "fmu = \"HalfTrolleybus\"" {
            text.push_str(&format!("fmi_type = \"{fmi_type}\"\n"));
        }
    }
    assert_eq!(text.matches("fmi_type").count(), 2, "the example's layout changed:\n{text}");
    let path = dir.join(format!("{fmi_type}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn run(dir: &Path, fmi_type: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let out = dir.join(fmi_type);
    let result = Command::new(env!("CARGO_BIN_EXE_actccs"))
        .current_dir(repo())
        .arg("run")
        .arg(scenario(dir, fmi_type))
        .args(["--set", "stop_time=5", "--set", "stats_from=1", "--no-plots", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(result.status.success(), "{fmi_type}: {}", String::from_utf8_lossy(&result.stderr));
    let mut reader = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let header = reader.headers().unwrap().iter().map(str::to_string).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let j = header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no {name}"));
    rows.iter().map(|r| r[j]).collect()
}

fn mean_sigma(x: &[f64]) -> (f64, f64) {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
    (mean, var.sqrt())
}

#[test]
fn the_system_with_model_exchange_units_equals_the_co_simulation_within_the_solvers_error() {
    let tmp = tempfile::tempdir().unwrap();
    let (header, cs) = run(tmp.path(), "co-simulation");
    let (header_me, me) = run(tmp.path(), "model-exchange");
    assert_eq!(header, header_me);
    assert_eq!(cs.len(), me.len());
    assert!(cs.len() > 4000, "{} rows", cs.len());

    // The force the system exists for: mean and σ over the run within 0.1 % (the coupling
    // error of docs/model.md is 1 %), every sample within 0.1 % of the force's scale.
    let (f_cs, f_me) =
        (column(&header, &cs, "catenary.F_contact"), column(&header, &me, "catenary.F_contact"));
    let ((m_cs, s_cs), (m_me, s_me)) = (mean_sigma(&f_cs), mean_sigma(&f_me));
    assert!((m_me - m_cs).abs() <= 1e-3 * m_cs, "mean {m_me} vs {m_cs}");
    assert!((s_me - s_cs).abs() <= 1e-3 * s_cs, "sigma {s_me} vs {s_cs}");
    let scale = f_cs.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let worst = f_cs.iter().zip(&f_me).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst <= 1e-3 * scale, "F_contact differs by {worst} N (scale {scale} N)");

    // The states behind it: the head and the roof, every sample within 1e-3 of their range.
    for name in ["pantograph.z_head", "trolleybus.z_base", "trolleybus.beta2"] {
        let (a, b) = (column(&header, &cs, name), column(&header, &me, name));
        let range =
            a.iter().cloned().fold(f64::MIN, f64::max) - a.iter().cloned().fold(f64::MAX, f64::min);
        assert!(range > 0.0, "{name} does not move: the suspension is off?");
        let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-3 * range, "{name}: {worst} over a range of {range}");
        // Not bit-equal: the master's integrator, not the FMUs' RK4, took these steps.
        assert!(worst > 0.0, "{name} is bit-equal: the Model Exchange side was not used");
    }
}
