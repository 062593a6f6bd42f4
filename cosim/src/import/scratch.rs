//! Temporary folders that do not outlive their process. Each is named `<prefix><pid>-<random>`
//! and removed when its [`TempDir`] drops (every ordinary exit path, including a run stopped by
//! a signal, drops it). A process that was killed (SIGKILL, a crashing FMU) cannot remove its
//! folders, so the first folder a process makes with a given prefix also removes the folders
//! with that prefix whose process no longer exists.

use std::collections::HashSet;
use std::io;
use std::path::Path;
use std::sync::Mutex;

use tempfile::TempDir;

/// The prefixes this process has cleaned already.
static CLEANED: Mutex<Option<HashSet<String>>> = Mutex::new(None);

/// A new temporary folder `<prefix><pid>-<random>` in the system's temporary folder.
pub fn temp_dir(prefix: &str) -> io::Result<TempDir> {
    let first = CLEANED
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .get_or_insert_with(HashSet::new)
        .insert(prefix.to_string());
    if first {
        remove_stale(&std::env::temp_dir(), prefix);
    }
    tempfile::Builder::new().prefix(&format!("{prefix}{}-", std::process::id())).tempdir()
}

/// Removes `<prefix><pid>-*` folders in `dir` whose process is gone. Best effort: a folder
/// that cannot be read or removed is left (it may belong to another user).
pub fn remove_stale(dir: &Path, prefix: &str) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(|n| owner_pid(n, prefix)) else { continue };
        if process_exists(pid) || !entry.file_type().is_ok_and(|t| t.is_dir()) {
            continue;
        }
        if std::fs::remove_dir_all(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// The pid in a folder name `<prefix><pid>-<random>`.
fn owner_pid(name: &str, prefix: &str) -> Option<u32> {
    let (pid, random) = name.strip_prefix(prefix)?.split_once('-')?;
    (!random.is_empty()).then_some(())?;
    pid.parse().ok()
}

/// Whether process `pid` exists; where that cannot be known (no /proc), it is assumed to, so
/// nothing is removed.
fn process_exists(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    Path::new("/proc").join(pid.to_string()).exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_of_dead_processes_go_and_the_others_stay() {
        let tmp = tempfile::tempdir().unwrap();
        let prefix = "actccs-test-";
        // A pid above the kernel's maximum (4194304) cannot be running.
        let dead = tmp.path().join(format!("{prefix}4999999-abc"));
        let alive = tmp.path().join(format!("{prefix}{}-abc", std::process::id()));
        let other = tmp.path().join("actccs-test-notapid-abc");
        for d in [&dead, &alive, &other] {
            std::fs::create_dir_all(d.join("binaries")).unwrap();
        }
        assert_eq!(remove_stale(tmp.path(), prefix), 1);
        assert!(!dead.exists() && alive.exists() && other.exists());
        assert_eq!(owner_pid("actccs-fmu-12-x", "actccs-fmu-"), Some(12));
        assert_eq!(owner_pid("actccs-fmu-12-", "actccs-fmu-"), None);
        assert_eq!(owner_pid("actccs-fmuX12-x", "actccs-fmu-"), None);
    }

    #[test]
    fn a_new_folder_carries_the_pid() {
        let d = temp_dir("actccs-scratch-test-").unwrap();
        let name = d.path().file_name().unwrap().to_str().unwrap().to_string();
        assert_eq!(owner_pid(&name, "actccs-scratch-test-"), Some(std::process::id()));
    }
}
