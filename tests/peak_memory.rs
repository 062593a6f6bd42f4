//! Peak memory independent of the simulated time: the peak resident set (ru_maxrss of the child,
//! from wait4) of `actccs run` for 1000 s simulated is within 1.5× of a 60 s run's and under
//! 150 MB, figures and the CSV at every 1 ms step included (before the bounded envelope the
//! recorded series alone was 212 MB at 1000 s). A request the machine cannot hold is refused
//! up front with the numbers. Needs target/fmu/*.fmu (`cargo build --release`). Linux only.
#![cfg(target_os = "linux")]

use std::path::Path;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_actccs");

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name).display().to_string()
}

/// Runs `actccs run passive_v20 --set stop_time=…` into `out`; (exit code, peak RSS bytes).
// The child is reaped by wait4 (which also gives its rusage), not by Child::wait.
#[allow(clippy::zombie_processes)]
fn peak_rss(stop_time: &str, out: &Path) -> (i32, u64) {
    let child = Command::new(BIN)
        .args(["run", &example("passive_v20.toml"), "--quiet", "--set"])
        .arg(format!("stop_time={stop_time}"))
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value of the plain C structure.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `pid` is our own child, not yet waited for; both pointers are to live locals.
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid, "wait4: {}", std::io::Error::last_os_error());
    // Linux reports ru_maxrss in kilobytes.
    (libc::WEXITSTATUS(status), usage.ru_maxrss as u64 * 1024)
}

#[test]
fn peak_memory_does_not_grow_with_the_simulated_time() {
    let tmp = tempfile::tempdir().unwrap();
    let (code_60, peak_60) = peak_rss("60", &tmp.path().join("t60"));
    let (code_1000, peak_1000) = peak_rss("1000", &tmp.path().join("t1000"));
    assert_eq!((code_60, code_1000), (0, 0));
    let mb = |b: u64| b as f64 / 1e6;
    eprintln!("peak RSS: 60 s {:.1} MB, 1000 s {:.1} MB", mb(peak_60), mb(peak_1000));
    assert!(peak_1000 < 150_000_000, "1000 s run: {:.1} MB", mb(peak_1000));
    assert!(
        (peak_1000 as f64) < 1.5 * peak_60 as f64,
        "1000 s: {:.1} MB against 60 s: {:.1} MB",
        mb(peak_1000),
        mb(peak_60)
    );
    // The long run's figures still show the whole run (its last row is at 1000 s).
    let csv = std::fs::read_to_string(tmp.path().join("t1000/results.csv")).unwrap();
    assert!(csv.lines().last().unwrap().starts_with("1000,"));
    assert!(tmp.path().join("t1000/contact_force_time.png").is_file());
}

#[test]
fn a_run_the_disk_cannot_hold_is_refused_with_the_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let done = Command::new(BIN)
        .args(["run", &example("passive_v20.toml"), "--quiet", "--set", "stop_time=1e7"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("results.csv would need up to") && stderr.contains("GB"), "{stderr}");
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"failed\""), "{summary}");
    // Nothing was reserved for it: the refusal is immediate and nothing but the summary written.
    assert!(!out.join("results.csv").exists());
}
