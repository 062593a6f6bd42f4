//! Writing result files so that a symbolic link (or anything else) already at the path is
//! replaced, never followed: the bytes go to a new file beside it, which is then renamed over
//! the path (rename replaces the link itself). A reader never sees a half-written file either.

use std::io::Write as _;
use std::path::Path;

/// Writes `bytes` to `path`, replacing whatever is there.
pub fn replace(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let written = (|| {
        let mut f = std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        f.write_all(bytes)?;
        f.flush()?;
        std::fs::rename(&tmp, path)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// A folder name from a scenario's (or SSP system's) name: path separators, `..`, a leading
/// dot and anything but letters, digits, `-`, `_` and `.` become `_`, so that the default
/// output folder `actccs-out/<name>` stays inside `actccs-out/`.
pub fn folder_name(name: &str) -> String {
    let clean: String = name
        .chars()
        .map(|c| if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') { c } else { '_' })
        .collect();
    let clean = clean.replace("..", "__");
    match clean.strip_prefix('.') {
        Some(rest) => format!("_{rest}"),
        None if clean.is_empty() => "_".to_string(),
        None => clean,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_symlink_is_replaced_not_followed() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("elsewhere.txt");
        std::fs::write(&target, "keep me").unwrap();
        let link = tmp.path().join("summary.json");
        #[cfg(unix)]
        std::os::unix::fs::symlink(&target, &link).unwrap();
        replace(&link, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
        assert_eq!(std::fs::read_to_string(&link).unwrap(), "new");
        assert!(!std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 2, "no temporary left");
    }

    #[test]
    fn folder_names_stay_inside() {
        for (name, want) in [
            ("passive_v20", "passive_v20"),
            ("../../x", "______x"),
            ("/abs/path", "_abs_path"),
            ("..", "__"),
            (".hidden", "_hidden"),
            ("a\\b:c", "a_b_c"),
            ("", "_"),
        ] {
            let got = folder_name(name);
            assert_eq!(got, want, "{name}");
            assert_eq!(Path::new(&got).components().count(), 1);
        }
    }
}
