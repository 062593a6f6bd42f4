//! The FMI Cross-Check repository's layout and its small files (FMI-CROSS-CHECK-RULES.md,
//! version 4.1, and FMPy's `validate_vendor_repo`): test FMUs in
//! `fmus/<FMI version>/<type>/<platform>/<tool>/<tool version>/<Model>/` with `<Model>.fmu`,
//! `<Model>_ref.opt`, `<Model>_ref.csv` and an optional `<Model>_in.csv`; results of an importer
//! in `results/<FMI version>/<type>/<platform>/<importer>/<importer version>/<tool>/<tool
//! version>/<Model>/`.

use std::path::{Path, PathBuf};

/// The FMI 2.0 variant: Co-Simulation on 64-bit Linux (our FMI 3.0 FMUs: [`IMPORTED`]'s second).
pub const FMI_VERSION: &str = "2.0";
pub const FMI_TYPE: &str = "cs";
pub const PLATFORM: &str = "linux64";
/// The variants this master imports: (FMI version, type, platform) — FMI 2.0 and FMI 3.0
/// Co-Simulation on 64-bit Linux (FMI 3.0 names the platform `x86_64-linux`).
pub const IMPORTED: [(&str, &str, &str); 2] =
    [(FMI_VERSION, FMI_TYPE, PLATFORM), ("3.0", "cs", "x86_64-linux")];
/// The marker of a test FMU or result the rules no longer accept (skipped by importers).
pub const NOT_COMPLIANT: &str = "notCompliantWithLatestRules";

/// The simulation settings of a `_ref.opt` (the four required elements).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefOpt {
    pub start_time: f64,
    pub stop_time: f64,
    /// 0: a variable-step solver (the importer picks the step).
    pub step_size: f64,
    pub rel_tol: f64,
}

impl RefOpt {
    /// The file's text: `Name,value` lines, as the rules' example orders them.
    pub fn to_text(&self) -> String {
        format!(
            "StartTime,{}\nStopTime,{}\nStepSize,{}\nRelTol,{}\n",
            self.start_time, self.stop_time, self.step_size, self.rel_tol
        )
    }

    /// Parses a `_ref.opt` as FMPy's `read_ref_opt_file` does: every line of exactly two
    /// comma-separated fields is `name,number`; the four elements are required, StartTime <
    /// StopTime, 0 <= StepSize <= StopTime - StartTime.
    pub fn parse(text: &str) -> Result<RefOpt, String> {
        let mut get = std::collections::BTreeMap::new();
        for (i, line) in text.lines().enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            if let [name, value] = fields[..] {
                let v: f64 = value.trim().parse().map_err(|_| {
                    format!("line {}: {name}: {:?} is not a number", i + 1, value.trim())
                })?;
                get.insert(name.to_string(), v);
            }
        }
        let need = |name: &str| get.get(name).copied().ok_or(format!("Missing element '{name}'"));
        let opt = RefOpt {
            step_size: need("StepSize")?,
            start_time: need("StartTime")?,
            stop_time: need("StopTime")?,
            rel_tol: need("RelTol")?,
        };
        if opt.start_time >= opt.stop_time {
            return Err("StartTime must be < StopTime".into());
        }
        if opt.step_size < 0.0 || opt.step_size > opt.stop_time - opt.start_time {
            return Err("StepSize must be >= 0 and <= (StopTime - StartTime)".into());
        }
        Ok(opt)
    }

    pub fn read(path: &Path) -> Result<RefOpt, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        RefOpt::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// One test FMU's folder in a vendor tree.
#[derive(Debug, Clone, PartialEq)]
pub struct TestFmu {
    /// The tree's FMI version and platform folders (`2.0`/`linux64`, `3.0`/`x86_64-linux`).
    pub fmi_version: String,
    pub platform: String,
    pub tool: String,
    pub tool_version: String,
    pub model: String,
    pub dir: PathBuf,
}

impl TestFmu {
    fn file(&self, suffix: &str) -> PathBuf {
        self.dir.join(format!("{}{suffix}", self.model))
    }
    pub fn fmu(&self) -> PathBuf {
        self.file(".fmu")
    }
    pub fn ref_opt(&self) -> PathBuf {
        self.file("_ref.opt")
    }
    pub fn ref_csv(&self) -> PathBuf {
        self.file("_ref.csv")
    }
    pub fn in_csv(&self) -> PathBuf {
        self.file("_in.csv")
    }
    /// Marked not compliant with the latest rules (importers skip it).
    pub fn not_compliant(&self) -> bool {
        self.dir.join(NOT_COMPLIANT).exists()
    }
}

/// The (FMI version, type, platform) folders of a test FMU of FMI `fmi_version` (2 or 3).
pub fn variant(fmi_version: u8) -> (&'static str, &'static str, &'static str) {
    if fmi_version == 3 {
        IMPORTED[1]
    } else {
        IMPORTED[0]
    }
}

/// The folder of one test FMU of `tool` in a tree rooted at `root`, in the folders of
/// `variant` ([`variant`]).
pub fn fmu_dir(
    root: &Path,
    (fmi_version, fmi_type, platform): (&str, &str, &str),
    tool: &str,
    tool_version: &str,
    model: &str,
) -> PathBuf {
    root.join("fmus")
        .join(fmi_version)
        .join(fmi_type)
        .join(platform)
        .join(tool)
        .join(tool_version)
        .join(model)
}

/// The folder of the result of importing `fmu` with `importer` into a tree rooted at `root`.
pub fn result_dir(root: &Path, importer: &str, importer_version: &str, fmu: &TestFmu) -> PathBuf {
    root.join("results")
        .join(&fmu.fmi_version)
        .join(FMI_TYPE)
        .join(&fmu.platform)
        .join(importer)
        .join(importer_version)
        .join(&fmu.tool)
        .join(&fmu.tool_version)
        .join(&fmu.model)
}

fn subdirs(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    out.sort();
    out
}

fn name_of(p: &Path) -> String {
    p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Every test FMU of the tree at `root` (any tool) of the variants this master imports
/// ([`IMPORTED`]): the model folders `fmus/2.0/cs/linux64/<tool>/<version>/<Model>/` and
/// `fmus/3.0/cs/x86_64-linux/…` that hold `<Model>.fmu`, sorted by path.
pub fn test_fmus(root: &Path) -> Vec<TestFmu> {
    let mut out = Vec::new();
    for (fmi_version, fmi_type, platform) in IMPORTED {
        let folder = root.join("fmus").join(fmi_version).join(fmi_type).join(platform);
        for tool in subdirs(&folder) {
            for version in subdirs(&tool) {
                for model in subdirs(&version) {
                    let fmu = TestFmu {
                        fmi_version: fmi_version.to_string(),
                        platform: platform.to_string(),
                        tool: name_of(&tool),
                        tool_version: name_of(&version),
                        model: name_of(&model),
                        dir: model.clone(),
                    };
                    if fmu.fmu().is_file() {
                        out.push(fmu);
                    }
                }
            }
        }
    }
    out
}

/// The rules' size limits: an `.fmu` at most 10 MB, any other file at most 1 MB. The files of
/// `dir` (recursively) that exceed theirs, with the size.
pub fn oversized(dir: &Path) -> Vec<(PathBuf, u64)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let size = entry.metadata().map_or(0, |m| m.len());
            let limit =
                if p.extension().is_some_and(|e| e == "fmu") { 10_000_000 } else { 1_000_000 };
            if size > limit {
                out.push((p, size));
            }
        }
    }
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ref_opt_round_trips_and_is_checked_as_fmpy_checks_it() {
        let opt = RefOpt { start_time: 0.0, stop_time: 2.0, step_size: 0.001, rel_tol: 1e-4 };
        assert_eq!(RefOpt::parse(&opt.to_text()), Ok(opt));
        // The rules' own order and extra (optional) elements.
        let text = "StepSize,0.001\nStartTime,0.0\nStopTime,2.72\nRelTol,0.0\nAbsTol,2\n";
        assert_eq!(RefOpt::parse(text).unwrap().stop_time, 2.72);
        assert_eq!(
            RefOpt::parse("StartTime,0\nStopTime,1\nStepSize,0\n"),
            Err("Missing element 'RelTol'".into())
        );
        let e = RefOpt::parse("StartTime,1\nStopTime,1\nStepSize,0\nRelTol,0\n").unwrap_err();
        assert!(e.contains("StartTime must be < StopTime"), "{e}");
        let e = RefOpt::parse("StartTime,0\nStopTime,1\nStepSize,2\nRelTol,0\n").unwrap_err();
        assert!(e.contains("StepSize must be"), "{e}");
        let e =
            RefOpt::parse("StartTime, 0.0 // s\nStopTime,1\nStepSize,0\nRelTol,0\n").unwrap_err();
        assert!(e.contains("line 1") && e.contains("not a number"), "{e}");
    }

    #[test]
    fn finds_test_fmus_of_every_tool_and_the_result_folder() {
        let root = tempfile::tempdir().unwrap();
        let a = fmu_dir(root.path(), variant(2), "ToolA", "1.0", "M");
        std::fs::create_dir_all(&a).unwrap();
        std::fs::write(a.join("M.fmu"), b"x").unwrap();
        // A folder without its .fmu is no test FMU; another platform is not ours.
        std::fs::create_dir_all(fmu_dir(root.path(), variant(2), "ToolB", "2", "N")).unwrap();
        let win = root.path().join("fmus/2.0/cs/win64/ToolC/1/W");
        std::fs::create_dir_all(&win).unwrap();
        std::fs::write(win.join("W.fmu"), b"x").unwrap();
        let found = test_fmus(root.path());
        assert_eq!(found.len(), 1);
        let f = &found[0];
        assert_eq!(
            (f.tool.as_str(), f.tool_version.as_str(), f.model.as_str()),
            ("ToolA", "1.0", "M")
        );
        assert_eq!(f.ref_opt(), a.join("M_ref.opt"));
        assert_eq!(
            result_dir(Path::new("/r"), "actccs", "0.1.0", f),
            Path::new("/r/results/2.0/cs/linux64/actccs/0.1.0/ToolA/1.0/M")
        );
        // An FMI 3.0 tree (fmus/3.0/cs/x86_64-linux) is found too, its result beside it.
        let three = root.path().join("fmus/3.0/cs/x86_64-linux/ToolD/3/T");
        std::fs::create_dir_all(&three).unwrap();
        std::fs::write(three.join("T.fmu"), b"x").unwrap();
        let found = test_fmus(root.path());
        assert_eq!(found.len(), 2);
        let t = &found[1];
        assert_eq!(
            (t.fmi_version.as_str(), t.platform.as_str(), t.model.as_str()),
            ("3.0", "x86_64-linux", "T")
        );
        assert_eq!(
            result_dir(Path::new("/r"), "actccs", "0.1.0", t),
            Path::new("/r/results/3.0/cs/x86_64-linux/actccs/0.1.0/ToolD/3/T")
        );
        std::fs::write(a.join("big.csv"), vec![b'0'; 1_000_001]).unwrap();
        assert_eq!(oversized(root.path()), vec![(a.join("big.csv"), 1_000_001)]);
    }
}
