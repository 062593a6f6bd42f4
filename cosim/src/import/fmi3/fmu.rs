//! [`Fmu3`]: an unzipped FMI 3.0 FMU (Co-Simulation or Model Exchange) with its description,
//! its version-neutral view and its library loaded for the interface it is run as.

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
use crate::import::model_description::{FmiType, ModelDescription};
use crate::import::raw::RawLoadError;

/// What an Fmu3 and its instances share; drops in field order: the library is unloaded before
/// the unzipped folder is removed.
pub(crate) struct Binary3 {
    pub loaded: Loaded3,
    /// The interface the library was loaded for and its instances are made as.
    pub interface: FmiType,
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

/// The interface `md` is run as (`wanted`, or by default Co-Simulation where declared, else
/// Model Exchange: [`ModelDescription::interface`]) and its version-neutral view; what the
/// importer cannot run is an error naming the feature.
pub fn view_as(
    md: &Fmi3ModelDescription,
    wanted: Option<FmiType>,
) -> Result<(FmiType, NeutralView), String> {
    // What no interface runs is refused first, by name (the view would fail on it otherwise).
    if let Some(why) = super::support::feature_refusal(md) {
        return Err(why);
    }
    // The view's model identifier is the Co-Simulation one where declared (as FMI 2.0's).
    let id = md
        .co_simulation
        .as_ref()
        .map(|c| &c.model_identifier)
        .or(md.model_exchange.as_ref().map(|m| &m.model_identifier))
        .cloned()
        .unwrap_or_default();
    let view = NeutralView::of(md, &id)?;
    let interface = view.description.interface(wanted)?;
    match super::support::refusal(md, interface) {
        Some(why) => Err(why),
        None => Ok((interface, view)),
    }
}

impl Fmu3 {
    /// [`Fmu3::open_as`] the default interface.
    pub fn open(path: &Path) -> Result<Fmu3, ImportError> {
        Fmu3::open_as(path, None)
    }

    /// Unzips `path`, reads its FMI 3.0 modelDescription.xml, refuses what the importer does
    /// not support (naming the feature), and loads `binaries/<platform>/<modelIdentifier>` for
    /// `wanted` ([`view_as`]).
    pub fn open_as(path: &Path, wanted: Option<FmiType>) -> Result<Fmu3, ImportError> {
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
        let (interface, view) = view_as(&description, wanted).map_err(invalid)?;
        // What the binary declares for the interface it is loaded as.
        let (model_identifier, only_once, can_get_and_set, can_serialize) =
            match (interface, &description.co_simulation, &description.model_exchange) {
                (FmiType::CoSimulation, Some(cs), _) => (
                    &cs.model_identifier,
                    cs.can_be_instantiated_only_once_per_process,
                    cs.can_get_and_set_fmu_state,
                    cs.can_serialize_fmu_state,
                ),
                (FmiType::ModelExchange, _, Some(me)) => (
                    &me.model_identifier,
                    me.can_be_instantiated_only_once_per_process,
                    me.can_get_and_set_fmu_state,
                    me.can_serialize_fmu_state,
                ),
                _ => {
                    return Err(invalid(format!(
                        "the FMU declares no {} interface",
                        interface.name()
                    )))
                }
            };

        let (platform, suffix) = platform();
        let relative = format!("binaries/{platform}/{model_identifier}{suffix}");
        let shown_library = path.join(&relative);
        if !dir.path().join(&relative).is_file() {
            return Err(ImportError::Library {
                path: shown_library,
                message: crate::import::fmu::missing_binary(dir.path(), platform, &relative),
            });
        }
        let loaded = Loaded3::load_as(&dir.path().join(&relative), interface).map_err(|e| {
            ImportError::Library {
                path: shown_library.clone(),
                message: match e {
                    RawLoadError::Missing(missing) => {
                        format!(
                            "the FMI 3.0 {} functions {} are missing",
                            match interface {
                                FmiType::CoSimulation => "Co-Simulation",
                                FmiType::ModelExchange => "Model Exchange",
                            },
                            missing.join(", ")
                        )
                    }
                    load => load.to_string(),
                },
            }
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
            interface,
            model_name: description.model_name.clone(),
            token: CString::new(description.instantiation_token.clone())
                .map_err(|_| nul("instantiationToken"))?,
            resource_path: CString::new(resources).map_err(|_| nul("the resource path"))?,
            only_once,
            can_get_and_set_fmu_state: can_get_and_set,
            can_serialize_fmu_state: can_serialize,
            live_instances: AtomicUsize::new(0),
            elements: view.elements,
            _dir: dir,
        });
        Ok(Fmu3 { archive: path.to_path_buf(), description, view: view.description, binary })
    }

    /// The interface this FMU was opened for.
    pub fn interface(&self) -> FmiType {
        self.binary.interface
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
