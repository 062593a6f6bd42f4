//! [`Fmu3`]: an unzipped FMI 3.0 Co-Simulation FMU with its description, its version-neutral
//! view and its loaded library.

use std::ffi::CString;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicUsize;
use std::sync::Arc;

use tempfile::TempDir;

use super::model_description::Fmi3ModelDescription;
use super::neutral::{Element, NeutralView};
use super::raw::Loaded3;
use crate::import::error::ImportError;
use crate::import::model_description::ModelDescription;
use crate::import::raw::RawLoadError;

/// What an Fmu3 and its instances share; drops in field order: the library is unloaded before
/// the unzipped folder is removed.
pub(crate) struct Binary3 {
    pub loaded: Loaded3,
    pub model_name: String,
    pub token: CString,
    pub resource_path: CString,
    pub only_once: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub live_instances: AtomicUsize,
    /// The view's value references: `elements[vr]`.
    pub elements: Vec<Element>,
    pub _dir: TempDir,
}

/// An opened FMI 3.0 FMU. The unzipped folder is removed when it and all its instances drop.
pub struct Fmu3 {
    archive: PathBuf,
    description: Fmi3ModelDescription,
    view: ModelDescription,
    pub(crate) binary: Arc<Binary3>,
}

impl std::fmt::Debug for Fmu3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu3")
            .field("archive", &self.archive)
            .field("model", &self.description.model_name)
            .finish()
    }
}

/// The FMI 3.0 platform tuple and library suffix of this build (FMI 3.0 §2.5.1.4).
pub fn platform() -> (&'static str, &'static str) {
    if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        ("x86_64-linux", ".so")
    } else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
        ("aarch64-linux", ".so")
    } else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
        ("x86_64-darwin", ".dylib")
    } else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
        ("aarch64-darwin", ".dylib")
    } else if cfg!(all(windows, target_arch = "x86_64")) {
        ("x86_64-windows", ".dll")
    } else {
        ("unsupported-platform", "")
    }
}

impl Fmu3 {
    /// Unzips `path`, reads its FMI 3.0 modelDescription.xml, refuses what the importer does
    /// not support (naming the feature), and loads `binaries/<platform>/<modelIdentifier>`.
    pub fn open(path: &Path) -> Result<Fmu3, ImportError> {
        let dir = crate::import::scratch::temp_dir("actccs-fmu3-")
            .map_err(|source| ImportError::Io { path: std::env::temp_dir(), source })?;
        crate::import::fmu::unzip_into(path, dir.path())?;
        let shown_xml = path.join("modelDescription.xml");
        let bytes = fs::read(dir.path().join("modelDescription.xml")).map_err(|_| {
            ImportError::Invalid {
                path: path.to_path_buf(),
                message: "the archive has no modelDescription.xml: not an FMU".into(),
            }
        })?;
        let xml = String::from_utf8(bytes).map_err(|e| ImportError::Invalid {
            path: shown_xml.clone(),
            message: format!(
                "not UTF-8 (FMI 3.0 requires UTF-8): invalid byte at offset {}",
                e.utf8_error().valid_up_to()
            ),
        })?;
        let description = Fmi3ModelDescription::parse(&xml, &shown_xml)?;
        let invalid = |message: String| ImportError::Invalid { path: shown_xml.clone(), message };
        if let Some(why) = super::support::refusal(&description) {
            return Err(invalid(why));
        }
        let cs =
            description.co_simulation.as_ref().expect("refusal checks the CoSimulation element");
        let view = NeutralView::of(&description, &cs.model_identifier).map_err(invalid)?;

        let (platform, suffix) = platform();
        let relative = format!("binaries/{platform}/{}{suffix}", cs.model_identifier);
        let shown_library = path.join(&relative);
        if !dir.path().join(&relative).is_file() {
            return Err(ImportError::Library {
                path: shown_library,
                message: crate::import::fmu::missing_binary(dir.path(), platform, &relative),
            });
        }
        let loaded =
            Loaded3::load(&dir.path().join(&relative)).map_err(|e| ImportError::Library {
                path: shown_library.clone(),
                message: match e {
                    RawLoadError::Missing(missing) => {
                        format!(
                            "the FMI 3.0 Co-Simulation functions {} are missing",
                            missing.join(", ")
                        )
                    }
                    load => load.to_string(),
                },
            })?;
        let version = loaded.version();
        if !version.starts_with("3.") {
            return Err(ImportError::Library {
                path: shown_library,
                message: format!("fmi3GetVersion returned \"{version}\", not \"3.0\""),
            });
        }
        // FMI 3.0 gives the resources as a native path ending in a separator (§2.3.1).
        let mut resources = dir.path().join("resources").display().to_string();
        resources.push(std::path::MAIN_SEPARATOR);
        let nul = |what: &str| invalid(format!("{what} contains a NUL character"));
        let binary = Arc::new(Binary3 {
            loaded,
            model_name: description.model_name.clone(),
            token: CString::new(description.instantiation_token.clone())
                .map_err(|_| nul("instantiationToken"))?,
            resource_path: CString::new(resources).map_err(|_| nul("the resource path"))?,
            only_once: cs.can_be_instantiated_only_once_per_process,
            can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state,
            can_serialize_fmu_state: cs.can_serialize_fmu_state,
            live_instances: AtomicUsize::new(0),
            elements: view.elements,
            _dir: dir,
        });
        Ok(Fmu3 { archive: path.to_path_buf(), description, view: view.description, binary })
    }

    /// The FMI 3.0 description as written.
    pub fn fmi3_description(&self) -> &Fmi3ModelDescription {
        &self.description
    }

    /// The version-neutral view (array elements as scalars) the master reads.
    pub fn description(&self) -> &ModelDescription {
        &self.view
    }

    pub fn archive_path(&self) -> &Path {
        &self.archive
    }

    /// The folder the FMU was unzipped into.
    pub fn path(&self) -> &Path {
        self.binary._dir.path()
    }
}
