//! [`Fmu`]: an unzipped FMU with its description and loaded library; [`Slave`]: one instance.

use std::ffi::CString;
use std::fmt;
use std::fs;
use std::io::{self, Read};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use actccs_fmi_sys::fmi2::{
    fmi2Boolean, fmi2CoSimulation, fmi2FMUstate, fmi2False, fmi2LastSuccessfulTime,
    fmi2ModelExchange, fmi2Terminated, fmi2True, fmi2TypesPlatform, fmi2Version,
};
use tempfile::TempDir;

use super::call_args::CallArgs;
use super::error::{FmiError, ImportError, Status};
pub use super::fmu_state::FmuState;
use super::fmu_state::StateBook;
use super::logger::{LogRecord, LogSink};
use super::model_description::{FmiType, ModelDescription};
use crate::model_exchange::unit::{ModelExchangeHost, Unit as ModelExchangeUnit};

/// The unzipped content of one FMU may not exceed this (a zip bomb guard).
pub const MAX_UNPACKED_BYTES: u64 = 2 << 30;
/// Entries one FMU may have (ours have 6; the Reference FMUs about 20).
pub const MAX_ENTRIES: usize = 10_000;

// Every FMI call goes through `raw.rs`: the 34 functions, their C signatures, the
// fmi2Instantiate call with its logger and allocator callbacks. A Slave adds the rules.
use super::raw::{RawComponent, RawFmu, RawLoadError, RawStatus, MAX_SERIALIZED_STATE};

/// What the Fmu and its Slaves share. Fields drop in order: the library is unloaded before the
/// unzipped folder is removed.
pub(crate) struct Binary {
    raw: RawFmu,
    model_name: String,
    guid: CString,
    resource_uri: CString,
    can_get_and_set_fmu_state: bool,
    can_serialize_fmu_state: bool,
    only_once: bool,
    /// The interface the library was loaded for and its instances are made as.
    interface: FmiType,
    live_instances: AtomicUsize,
    _dir: TempDir,
}

impl AsRef<RawFmu> for Arc<Binary> {
    fn as_ref(&self) -> &RawFmu {
        &self.raw
    }
}

/// An opened FMU. The unzipped folder is removed when the Fmu and all its Slaves are dropped.
pub struct Fmu {
    archive: PathBuf,
    dir: PathBuf,
    description: ModelDescription,
    binary: Arc<Binary>,
}

impl fmt::Debug for Fmu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Fmu")
            .field("archive", &self.archive)
            .field("dir", &self.dir)
            .field("model", &self.description.model_name)
            .finish()
    }
}

/// The FMI 2.0 platform folder and library suffix of this build.
pub fn platform() -> (&'static str, &'static str) {
    if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
        ("linux64", ".so")
    } else if cfg!(target_os = "linux") {
        ("linux32", ".so")
    } else if cfg!(target_os = "macos") {
        ("darwin64", ".dylib")
    } else if cfg!(all(windows, target_pointer_width = "64")) {
        ("win64", ".dll")
    } else if cfg!(windows) {
        ("win32", ".dll")
    } else {
        ("unsupported-platform", "")
    }
}

impl Fmu {
    /// Unzips `path` into a new temporary folder, parses modelDescription.xml and loads
    /// `binaries/<platform>/<modelIdentifier><suffix>` with all 34 FMI 2.0 CS functions; an
    /// FMU that declares only Model Exchange is opened as one ([`Fmu::open_as`]).
    pub fn open(path: &Path) -> Result<Fmu, ImportError> {
        Fmu::open_as(path, None)
    }

    /// [`Fmu::open`] for the interface `wanted` (None: Co-Simulation where declared, else
    /// Model Exchange, as FMPy chooses). A Model Exchange FMU's instances are [`Slave`]s too:
    /// the importer integrates them over each fmi2DoStep (`crate::model_exchange`).
    pub fn open_as(path: &Path, wanted: Option<FmiType>) -> Result<Fmu, ImportError> {
        let file = fs::File::open(path)
            .map_err(|source| ImportError::Io { path: path.to_path_buf(), source })?;
        let dir = super::scratch::temp_dir("actccs-fmu-")
            .map_err(|source| ImportError::Io { path: std::env::temp_dir(), source })?;
        unzip(file, path, dir.path(), MAX_UNPACKED_BYTES)?;

        // Errors name files inside the archive as <archive>/<entry>.
        let shown_xml = path.join("modelDescription.xml");
        let xml = match fs::read(dir.path().join("modelDescription.xml")) {
            Ok(bytes) => String::from_utf8(bytes).map_err(|e| ImportError::Invalid {
                path: shown_xml.clone(),
                message: format!(
                    "not UTF-8 (FMI 2.0 requires UTF-8): invalid byte at offset {}",
                    e.utf8_error().valid_up_to()
                ),
            })?,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Err(ImportError::Invalid {
                    path: path.to_path_buf(),
                    message: "the archive has no modelDescription.xml: not an FMU".into(),
                })
            }
            Err(source) => return Err(ImportError::Io { path: shown_xml, source }),
        };
        let description = ModelDescription::parse(&xml, &shown_xml)?;
        let interface = description
            .interface(wanted)
            .map_err(|message| ImportError::Invalid { path: shown_xml.clone(), message })?;
        // (identifier, canGetAndSetFMUstate, canSerializeFMUstate, only once per process)
        let (identifier, can_get_and_set, can_serialize, only_once) =
            match (interface, &description.model_exchange) {
                (FmiType::ModelExchange, Some(me)) => (
                    me.model_identifier.as_str(),
                    me.can_get_and_set_fmu_state,
                    me.can_serialize_fmu_state,
                    me.can_be_instantiated_only_once_per_process,
                ),
                _ => {
                    let cs = &description.co_simulation;
                    (
                        cs.model_identifier.as_str(),
                        cs.can_get_and_set_fmu_state,
                        cs.can_serialize_fmu_state,
                        cs.can_be_instantiated_only_once_per_process,
                    )
                }
            };

        let (platform, suffix) = platform();
        let relative = format!("binaries/{platform}/{identifier}{suffix}");
        let library_path = dir.path().join(&relative);
        let shown_library = path.join(&relative);
        if !library_path.is_file() {
            return Err(ImportError::Library {
                path: shown_library,
                message: missing_binary(dir.path(), platform, &relative),
            });
        }
        let raw = RawFmu::load_as(&library_path, interface).map_err(|e| ImportError::Library {
            path: shown_library.clone(),
            message: match e {
                RawLoadError::Missing(missing) => match missing.split_first() {
                    Some((first, [])) => format!("the FMI 2.0 function {first} is missing"),
                    Some((first, rest)) => format!(
                        "the FMI 2.0 function {first} is missing (also: {})",
                        rest.join(", ")
                    ),
                    None => "an FMI 2.0 function is missing".to_string(),
                },
                load => load.to_string(),
            },
        })?;
        let (version, types_platform) = raw.version_and_platform();
        if version != fmi2Version {
            return Err(ImportError::Library {
                path: shown_library,
                message: format!("fmi2GetVersion returned \"{version}\", not \"2.0\""),
            });
        }
        if types_platform != fmi2TypesPlatform {
            return Err(ImportError::Library {
                path: shown_library,
                message: format!("fmi2GetTypesPlatform returned \"{types_platform}\", not \"default\": its C types differ from the importer's"),
            });
        }

        let resource_uri = file_uri(&dir.path().join("resources"));
        let invalid = |what: &str| ImportError::Invalid {
            path: shown_xml.clone(),
            message: format!("{what} contains a NUL character"),
        };
        let binary = Arc::new(Binary {
            raw,
            model_name: description.model_name.clone(),
            guid: CString::new(description.guid.clone()).map_err(|_| invalid("guid"))?,
            resource_uri: CString::new(resource_uri).map_err(|_| invalid("the resource path"))?,
            can_get_and_set_fmu_state: can_get_and_set,
            can_serialize_fmu_state: can_serialize,
            only_once,
            interface,
            live_instances: AtomicUsize::new(0),
            _dir: dir,
        });
        let dir = binary._dir.path().to_path_buf();
        Ok(Fmu { archive: path.to_path_buf(), dir, description, binary })
    }

    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The interface this FMU was opened for.
    pub fn interface(&self) -> FmiType {
        self.binary.interface
    }

    /// The folder the FMU was unzipped into (removed when the Fmu and its Slaves are dropped).
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The .fmu file this was opened from.
    pub fn archive_path(&self) -> &Path {
        &self.archive
    }

    /// `file:///…/resources` of the unzipped folder (percent-encoded), as given to
    /// fmi2Instantiate. The folder exists only if the FMU ships resources.
    pub fn resource_uri(&self) -> String {
        self.binary.resource_uri.to_string_lossy().into_owned()
    }

    /// fmi2Instantiate (Co-Simulation, or Model Exchange for an FMU opened as one; not
    /// visible). On failure the error holds what the FMU logged. An FMU with canBeInstantiatedOnlyOncePerProcess gets at most one live instance
    /// per Fmu (open the .fmu again for another copy of the library).
    pub fn instantiate(&self, instance_name: &str, logging_on: bool) -> Result<Slave, FmiError> {
        let binary = &self.binary;
        let refuse = |message: String| FmiError {
            instance: instance_name.to_string(),
            function: "fmi2Instantiate",
            status: Status::Error,
            messages: vec![importer_record(instance_name, message, None)],
        };
        let name = CString::new(instance_name)
            .map_err(|_| refuse("the instance name contains a NUL character".into()))?;
        if binary.only_once {
            if binary
                .live_instances
                .compare_exchange(0, 1, Ordering::AcqRel, Ordering::Acquire)
                .is_err()
            {
                return Err(refuse(format!(
                    "{} declares canBeInstantiatedOnlyOncePerProcess and already has a live instance",
                    binary.model_name
                )));
            }
        } else {
            binary.live_instances.fetch_add(1, Ordering::AcqRel);
        }

        // The count is given back when the Slave (its LiveInstance) drops, after the instance
        // is freed; or here, if the FMU refuses.
        let live = LiveInstance(Arc::clone(binary));
        let (fmu_type, model_exchange) = match binary.interface {
            FmiType::CoSimulation => (fmi2CoSimulation, None),
            FmiType::ModelExchange => (
                fmi2ModelExchange,
                Some(Box::new(ModelExchangeUnit::new(&self.description).map_err(refuse)?)),
            ),
        };
        let raw = RawComponent::instantiate(
            Arc::clone(binary),
            &name,
            fmu_type,
            &binary.guid,
            &binary.resource_uri,
            logging_on,
        )
        .map_err(|log| {
            let mut messages = log.take_all();
            if messages.is_empty() {
                messages.push(importer_record(
                    instance_name,
                    "fmi2Instantiate returned NULL without logging a reason".into(),
                    None,
                ));
            }
            FmiError {
                instance: instance_name.to_string(),
                function: "fmi2Instantiate",
                status: Status::Error,
                messages,
            }
        })?;
        Ok(Slave {
            raw,
            _live: live,
            name: instance_name.to_string(),
            int_buffer: Vec::new(),
            states: StateBook::default(),
            call_logger: None,
            model_exchange,
        })
    }
}

/// One of the live instances an Fmu counts (for canBeInstantiatedOnlyOncePerProcess): given
/// back on drop.
struct LiveInstance(Arc<Binary>);

impl Drop for LiveInstance {
    fn drop(&mut self) {
        self.0.live_instances.fetch_sub(1, Ordering::AcqRel);
    }
}

pub(crate) fn importer_record(instance: &str, message: String, time: Option<f64>) -> LogRecord {
    LogRecord {
        instance: instance.to_string(),
        status: Status::Error,
        category: "importer".into(),
        message,
        time,
    }
}

/// Why binaries/<platform>/<id><suffix> is not there, naming what the FMU does have.
pub(crate) fn missing_binary(dir: &Path, platform: &str, relative: &str) -> String {
    let names = |p: &Path| -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(p)
            .map(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        names.sort();
        names
    };
    let binaries = dir.join("binaries");
    if !binaries.is_dir() {
        return format!("not in the FMU: it has no binaries/ folder (a source-only FMU cannot be loaded), so no {platform} binary");
    }
    let platforms = names(&binaries);
    if !platforms.iter().any(|p| p == platform) {
        return if platforms.is_empty() {
            format!("not in the FMU: binaries/ is empty, there is no {platform} binary")
        } else {
            format!(
                "not in the FMU: no {platform} binary; platform folders present: {}",
                platforms.join(", ")
            )
        };
    }
    let files = names(&binaries.join(platform));
    format!(
        "not in the FMU ({relative} expected from modelIdentifier); binaries/{platform} holds: {}",
        if files.is_empty() { "nothing".to_string() } else { files.join(", ") }
    )
}

/// `file://` URI of an absolute path, percent-encoding all but unreserved characters, '/' and ':'.
pub fn file_uri(path: &Path) -> String {
    #[cfg(unix)]
    let bytes = {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let bytes = {
        let s = path.to_string_lossy().replace('\\', "/");
        if s.starts_with('/') { s } else { format!("/{s}") }.into_bytes()
    };
    let mut uri = String::from("file://");
    for b in bytes {
        if b.is_ascii_alphanumeric() || b"-._~/:".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

/// The entry name as a relative path inside the folder, or None if it could leave it.
/// Strict: any `..` component, an absolute path, a drive or other ':' prefix, a NUL.
/// A backslash counts as a separator. Also used for paths inside SSP packages.
pub fn safe_relative_path(name: &str) -> Option<PathBuf> {
    if name.contains('\0') {
        return None;
    }
    let name = name.replace('\\', "/");
    if name.starts_with('/') {
        return None;
    }
    let mut out = PathBuf::new();
    for part in name.split('/') {
        match part {
            "" | "." => {}
            ".." => return None,
            p if p.contains(':') => return None,
            p => out.push(p),
        }
    }
    Some(out)
}

/// Two entry names of `names` that are one path once normalized — `./x`, `x`, `a/../x`, `a\\x`
/// and `a//x` name the same file, and so do names differing only in case on a case-insensitive
/// file system — or None. Unpacked, the later of the two would silently replace the earlier.
pub fn first_alias<'a>(names: impl IntoIterator<Item = &'a str>) -> Option<(String, String)> {
    let mut seen: std::collections::HashMap<String, &str> = std::collections::HashMap::new();
    for name in names {
        let mut parts: Vec<String> = Vec::new();
        for part in name.split(['/', '\\']) {
            match part {
                "" | "." => {}
                ".." => {
                    parts.pop();
                }
                p => parts.push(p.to_lowercase()),
            }
        }
        if let Some(first) = seen.insert(parts.join("/"), name) {
            return Some((first.to_string(), name.to_string()));
        }
    }
    None
}

/// Unzips `archive` into the existing folder `dest` with the checks of [`Fmu::open`]: an entry
/// that would escape the folder or is a symbolic link is [`ImportError::UnsafePath`], and at
/// most [`MAX_UNPACKED_BYTES`] are written.
pub fn unzip_into(archive: &Path, dest: &Path) -> Result<(), ImportError> {
    let file = fs::File::open(archive)
        .map_err(|source| ImportError::Io { path: archive.to_path_buf(), source })?;
    unzip(file, archive, dest, MAX_UNPACKED_BYTES)
}

fn unzip(file: fs::File, archive: &Path, dest: &Path, max_bytes: u64) -> Result<(), ImportError> {
    let zip_error = |message: String| ImportError::Zip { path: archive.to_path_buf(), message };
    let mut zip =
        zip::ZipArchive::new(io::BufReader::new(file)).map_err(|e| zip_error(e.to_string()))?;
    if zip.len() > MAX_ENTRIES {
        return Err(zip_error(format!(
            "{} entries, more than {MAX_ENTRIES}: refused as a possible zip bomb",
            zip.len()
        )));
    }
    // The zip reader keeps one entry per name, so an entry given twice shows as fewer entries
    // than the central directory lists.
    if let Some(listed) = central_directory_entries(archive) {
        if listed != zip.len() as u64 {
            return Err(zip_error(format!(
                "the central directory lists {listed} entries but {} distinct names: an entry \
                 appears twice",
                zip.len()
            )));
        }
    }
    if let Some((a, b)) = first_alias(zip.file_names()) {
        return Err(zip_error(format!(
            "entries \"{a}\" and \"{b}\" are the same path once normalized: the one would \
             replace the other"
        )));
    }
    // Before anything is written: the declared sizes (then, while writing, the actual ones,
    // which a forged header can understate).
    let mut declared: u64 = 0;
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(|e| zip_error(e.to_string()))?;
        declared = declared.saturating_add(entry.size());
        if declared > max_bytes {
            return Err(zip_error(format!(
                "declares more than {max_bytes} bytes (at {}) unpacked: refused as a possible \
                 zip bomb",
                entry.name()
            )));
        }
    }
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| zip_error(e.to_string()))?;
        let name = entry.name().to_string();
        let unsafe_path =
            || ImportError::UnsafePath { path: archive.to_path_buf(), entry: name.clone() };
        let relative = safe_relative_path(&name).ok_or_else(unsafe_path)?;
        if entry.is_symlink() {
            return Err(unsafe_path());
        }
        let target = dest.join(&relative);
        let io_error = |target: &Path| {
            let target = target.to_path_buf();
            move |source| ImportError::Io { path: target, source }
        };
        if entry.is_dir() {
            fs::create_dir_all(&target).map_err(io_error(&target))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(io_error(parent))?;
        }
        let mut out = fs::File::create(&target).map_err(io_error(&target))?;
        // Never trust the declared size: read at most one byte past the budget.
        let budget = max_bytes - total;
        let copied = io::copy(&mut (&mut entry).take(budget + 1), &mut out)
            .map_err(|e| zip_error(format!("extracting {name}: {e}")))?;
        total += copied;
        if total > max_bytes {
            return Err(zip_error(format!("unpacks to more than {max_bytes} bytes (at {name}): refused as a possible zip bomb")));
        }
    }
    Ok(())
}

/// The entry count of the archive's end-of-central-directory record (the last one in the
/// file's final 64 KiB + 22 bytes); None where it cannot be read or is a ZIP64 placeholder.
fn central_directory_entries(archive: &Path) -> Option<u64> {
    use std::io::{Seek, SeekFrom};
    let mut f = fs::File::open(archive).ok()?;
    let len = f.metadata().ok()?.len();
    let tail = len.min(65_535 + 22);
    f.seek(SeekFrom::Start(len - tail)).ok()?;
    let mut buf = vec![0u8; tail as usize];
    f.read_exact(&mut buf).ok()?;
    let at = buf.windows(4).rposition(|w| w == [0x50, 0x4b, 0x05, 0x06])?;
    let record = buf.get(at..at + 22)?;
    let total = u16::from_le_bytes([record[10], record[11]]);
    (total != u16::MAX).then_some(u64::from(total))
}

/// One instance of an FMU. Every FMI function is a method; fmi2OK and fmi2Warning are Ok (the
/// messages stay in the log until [`Slave::take_log`]), fmi2Discard, fmi2Error, fmi2Fatal and
/// fmi2Pending are an [`FmiError`] with the messages logged during that call.
///
/// It is a [`RawComponent`] (which makes every FMI call) with the rules of a safe importer on
/// top: the statuses as errors, the values typed, the FMU states owned and checked.
///
/// The get/set methods allocate nothing in steady state (except get_string, which returns
/// owned strings). They panic if `vrs` and the values differ in length.
pub struct Slave {
    /// Declared first: the instance is freed before the live count is given back.
    raw: RawComponent<Arc<Binary>>,
    _live: LiveInstance,
    name: String,
    int_buffer: Vec<fmi2Boolean>,
    /// States made by this Slave and not yet freed.
    states: StateBook,
    /// Told of every FMI call once set ([`Slave::set_call_logger`]).
    call_logger: Option<CallLogger>,
    /// For a Model Exchange instance: the importer's integrator, which makes fmi2DoStep of it
    /// (taken out while it calls the instance).
    model_exchange: Option<Box<ModelExchangeUnit>>,
}

/// One FMI call as a [`CallLogger`] hears of it: after the call returned.
#[derive(Debug, Clone, Copy)]
pub struct CallRecord<'a> {
    pub instance: &'a str,
    pub function: &'static str,
    pub status: Status,
    /// The status exactly as the FMU returned it (not always an fmi2Status).
    pub raw: RawStatus,
    /// The instance's time as the importer knows it (the communication point of a step).
    pub time: Option<f64>,
    /// The instance's address (FMPy's `c=`).
    pub component: usize,
    /// What the call was given and, for an output argument, gave back. A CallRecord displays
    /// as the line FMPy's `fmiCallLogger` prints ([`call_args`](crate::import::call_args)).
    pub arguments: CallArgs<'a>,
}

/// What FMPy's `--fmi-logging` gives: a function told of every FMI call of an instance, with its
/// status, as it returns (from the thread that made the call).
#[derive(Clone)]
pub struct CallLogger(pub Arc<dyn Fn(&CallRecord<'_>) + Send + Sync>);

impl fmt::Debug for CallLogger {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("CallLogger")
    }
}

// SAFETY: FMI 2.0 lets an instance be called from any thread as long as calls are not
// concurrent; every FMI call here takes `&mut self`, so they are serialized. The log sink is a
// Mutex (the FMU may log from other threads), the callbacks structure is never written after
// instantiation, and the string buffers of the RawComponent are only touched by its calls.
// Slave is deliberately not Sync.
unsafe impl Send for Slave {}

impl fmt::Debug for Slave {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Slave")
            .field("name", &self.name)
            .field("model", &self.binary().model_name)
            .finish()
    }
}

impl Slave {
    pub fn name(&self) -> &str {
        &self.name
    }

    fn binary(&self) -> &Binary {
        self.raw.fmu()
    }

    pub(crate) fn log(&self) -> &LogSink {
        self.raw.log()
    }

    pub(crate) fn model_exchange_unit(&self) -> Option<&ModelExchangeUnit> {
        self.model_exchange.as_deref()
    }

    pub(crate) fn take_model_exchange_unit(&mut self) -> Option<Box<ModelExchangeUnit>> {
        self.model_exchange.take()
    }

    pub(crate) fn put_model_exchange_unit(&mut self, unit: Box<ModelExchangeUnit>) {
        self.model_exchange = Some(unit);
    }

    /// From now on `logger` hears of every FMI call this instance makes (None: no more).
    pub fn set_call_logger(&mut self, logger: Option<CallLogger>) {
        self.call_logger = logger;
    }

    /// Ok for fmi2OK/fmi2Warning, else the error with the messages logged since `mark`. Every
    /// FMI call of a Slave comes through here, so this is where the call logger hears of it.
    /// `arguments` are only asked for when a call logger listens.
    #[inline]
    fn check<'a>(
        &self,
        function: &'static str,
        mark: u64,
        raw: RawStatus,
        arguments: impl FnOnce() -> CallArgs<'a>,
    ) -> Result<(), FmiError> {
        let status = Status::from_raw(raw);
        if let Some(CallLogger(logger)) = &self.call_logger {
            let (time, component) = (self.log().time(), self.raw.component() as usize);
            let arguments = arguments();
            logger(&CallRecord {
                instance: &self.name,
                function,
                status,
                raw,
                time,
                component,
                arguments,
            });
        }
        if status.is_success() {
            Ok(())
        } else {
            Err(self.error(function, status, raw, mark))
        }
    }

    #[cold]
    fn error(&self, function: &'static str, status: Status, raw: RawStatus, mark: u64) -> FmiError {
        let mut messages = self.log().take_since(mark);
        if !(0..=5).contains(&raw) {
            messages.push(importer_record(
                &self.name,
                format!("{function} returned {raw}, which is not an fmi2Status"),
                self.log().time(),
            ));
        }
        FmiError { instance: self.name.clone(), function, status, messages }
    }

    #[cold]
    pub(crate) fn refuse(&self, function: &'static str, message: String) -> FmiError {
        FmiError {
            instance: self.name.clone(),
            function,
            status: Status::Error,
            messages: vec![importer_record(&self.name, message, self.log().time())],
        }
    }

    /// One FMI call through the RawComponent: its status as a Result, with the messages the
    /// FMU logged during it.
    #[inline]
    pub(crate) fn call<'a>(
        &self,
        function: &'static str,
        f: impl FnOnce(&RawComponent<Arc<Binary>>) -> RawStatus,
        arguments: impl FnOnce() -> CallArgs<'a>,
    ) -> Result<(), FmiError> {
        let mark = self.log().mark();
        let raw = f(&self.raw);
        self.check(function, mark, raw, arguments)
    }

    /// fmi2SetupExperiment without a tolerance.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmiError> {
        self.log().set_time(start);
        let args = || CallArgs::SetupExperiment { tolerance: None, start, stop };
        self.call("fmi2SetupExperiment", |r| r.setup_experiment(None, start, stop), args)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), FmiError> {
        self.call("fmi2EnterInitializationMode", |r| r.enter_initialization_mode(), instance)
    }

    /// fmi2ExitInitializationMode; for a Model Exchange instance also the initial event
    /// iteration and continuous-time mode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        self.call("fmi2ExitInitializationMode", |r| r.exit_initialization_mode(), instance)?;
        self.model_exchange_initialized()
    }

    pub fn terminate(&mut self) -> Result<(), FmiError> {
        self.call("fmi2Terminate", |r| r.terminate(), instance)
    }

    pub fn reset(&mut self) -> Result<(), FmiError> {
        self.call("fmi2Reset", |r| r.reset(), instance)
    }

    /// fmi2SetDebugLogging; an empty `categories` switches all categories.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), FmiError> {
        const F: &str = "fmi2SetDebugLogging";
        if categories.iter().any(|c| c.contains('\0')) {
            return Err(self.refuse(F, "a category name contains a NUL character".into()));
        }
        self.call(
            F,
            |r| r.set_debug_logging(on, categories),
            || CallArgs::SetDebugLogging { on, categories },
        )
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        let mark = self.log().mark();
        let raw = self.raw.get_real(vrs, out);
        self.check("fmi2GetReal", mark, raw, || CallArgs::Reals { vrs, values: out })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        self.model_exchange_before_set()?;
        self.call("fmi2SetReal", |r| r.set_real(vrs, values), || CallArgs::Reals { vrs, values })
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        let mark = self.log().mark();
        let raw = self.raw.get_integer(vrs, out);
        self.check("fmi2GetInteger", mark, raw, || CallArgs::Integers { vrs, values: out })
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError> {
        self.model_exchange_before_set()?;
        let args = || CallArgs::Integers { vrs, values };
        self.call("fmi2SetInteger", |r| r.set_integer(vrs, values), args)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), FmiError> {
        assert_eq!(
            vrs.len(),
            out.len(),
            "get_boolean: {} value references but {} values",
            vrs.len(),
            out.len()
        );
        let mut ints = std::mem::take(&mut self.int_buffer);
        ints.clear();
        ints.resize(vrs.len(), fmi2False);
        let mark = self.log().mark();
        let raw = self.raw.get_boolean(vrs, &mut ints);
        let args = || CallArgs::Booleans { vrs, values: &ints };
        let result = self.check("fmi2GetBoolean", mark, raw, args);
        if result.is_ok() {
            for (o, &b) in out.iter_mut().zip(&ints) {
                *o = b != fmi2False;
            }
        }
        self.int_buffer = ints;
        result
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError> {
        self.model_exchange_before_set()?;
        let mut ints = std::mem::take(&mut self.int_buffer);
        ints.clear();
        ints.extend(values.iter().map(|&b| if b { fmi2True } else { fmi2False }));
        let args = || CallArgs::Booleans { vrs, values: &ints };
        let result = self.call("fmi2SetBoolean", |r| r.set_boolean(vrs, &ints), args);
        self.int_buffer = ints;
        result
    }

    /// fmi2GetString, copying the strings (a null string is "").
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, FmiError> {
        let mark = self.log().mark();
        let (raw, strings) = self.raw.get_string(vrs);
        self.check("fmi2GetString", mark, raw, || CallArgs::StringsRead { vrs, values: &strings })?;
        Ok(strings.into_iter().map(Option::unwrap_or_default).collect())
    }

    /// fmi2SetString. A value with a NUL character is refused (FmiError, nothing set).
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), FmiError> {
        const F: &str = "fmi2SetString";
        assert_eq!(
            vrs.len(),
            values.len(),
            "set_string: {} value references but {} values",
            vrs.len(),
            values.len()
        );
        if let Some(bad) = values.iter().position(|v| v.contains('\0')) {
            return Err(self.refuse(
                F,
                format!(
                    "value {} for value reference {} contains a NUL character",
                    bad + 1,
                    vrs[bad]
                ),
            ));
        }
        self.model_exchange_before_set()?;
        self.call(F, |r| r.set_string(vrs, values), || CallArgs::Strings { vrs, values })
    }

    /// fmi2DoStep with noSetFMUStatePriorToCurrentPoint = fmi2False (the master may roll back).
    /// fmi2Discard comes back as an error of status Discard: ask [`Slave::terminated`] and
    /// [`Slave::last_successful_time`] what it means. fmi2Pending (an asynchronous step, which
    /// this master never asks for: it gives no fmi2StepFinished callback) is refused with a
    /// message saying so.
    ///
    /// A Model Exchange instance is integrated over the step by the importer
    /// (`crate::model_exchange::unit`); when it asks to end the simulation, the step returns
    /// fmi2Discard with [`Slave::terminated`] true, as a Co-Simulation FMU would.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError> {
        // What the FMU logs during the step is at its communication point; after it, at its end.
        self.log().set_time(t);
        if let Some(result) = self.model_exchange_do_step(t, h) {
            return result;
        }
        let args = || CallArgs::DoStep { t, h, no_set_prior: false };
        if let Err(mut e) = self.call("fmi2DoStep", |r| r.do_step(t, h, false), args) {
            if e.status == Status::Pending {
                e.messages.push(importer_record(
                    &self.name,
                    "fmi2Pending: an asynchronous fmi2DoStep is not supported (this master \
                     calls fmi2DoStep synchronously and gives no fmi2StepFinished callback)"
                        .into(),
                    self.log().time(),
                ));
            }
            return Err(e);
        }
        self.log().set_time(t + h);
        Ok(())
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): after fmi2Discard from fmi2DoStep, whether the FMU
    /// asks to end the simulation (FMI 2.0 §4.2.3).
    pub fn terminated(&mut self) -> Result<bool, FmiError> {
        if let Some((terminated, _)) = self.model_exchange_termination() {
            return Ok(terminated);
        }
        let mark = self.log().mark();
        let (raw, value) = self.raw.boolean_status(fmi2Terminated);
        let args = || CallArgs::BooleanStatus { kind: fmi2Terminated.0, value };
        self.check("fmi2GetBooleanStatus", mark, raw, args)?;
        Ok(value)
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime): after fmi2Discard, the time up to which the
    /// FMU computed.
    pub fn last_successful_time(&mut self) -> Result<f64, FmiError> {
        if let Some((_, t)) = self.model_exchange_termination() {
            return Ok(t);
        }
        let mark = self.log().mark();
        let (raw, value) = self.raw.real_status(fmi2LastSuccessfulTime);
        let args = || CallArgs::RealStatus { kind: fmi2LastSuccessfulTime.0, value };
        self.check("fmi2GetRealStatus", mark, raw, args)?;
        Ok(value)
    }

    fn require_state_support(
        &self,
        function: &'static str,
        serialize: bool,
    ) -> Result<(), FmiError> {
        let binary = self.binary();
        if !binary.can_get_and_set_fmu_state {
            return Err(self.refuse(
                function,
                format!("{} does not declare canGetAndSetFMUstate", binary.model_name),
            ));
        }
        if serialize && !binary.can_serialize_fmu_state {
            return Err(self.refuse(
                function,
                format!("{} does not declare canSerializeFMUstate", binary.model_name),
            ));
        }
        Ok(())
    }

    fn require_owner(&self, function: &'static str, state: &FmuState) -> Result<(), FmiError> {
        self.states.check(state).map_err(|why| self.refuse(function, why))
    }

    fn new_state(
        &mut self,
        ptr: fmi2FMUstate,
        function: &'static str,
    ) -> Result<FmuState, FmiError> {
        self.states.add(ptr, function).map_err(|why| self.refuse(function, why))
    }

    /// fmi2GetFMUstate into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, FmiError> {
        const F: &str = "fmi2GetFMUstate";
        self.require_state_support(F, false)?;
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mark = self.log().mark();
        // SAFETY: `state` holds NULL: it asks the FMU for a new state.
        let raw = unsafe { self.raw.get_fmu_state(&mut state) };
        self.check(F, mark, raw, || CallArgs::FmuState { state: state as usize })?;
        self.new_state(state, F)
    }

    /// fmi2GetFMUstate into an existing state of this Slave (no allocation by the importer; the
    /// FMU may reuse its memory): for the save-every-step pattern of a rollback master.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<(), FmiError> {
        const F: &str = "fmi2GetFMUstate";
        self.require_owner(F, state)?;
        let mut ptr = state.ptr();
        let mark = self.log().mark();
        // SAFETY: `ptr` is a live state of this instance (require_owner).
        let raw = unsafe { self.raw.get_fmu_state(&mut ptr) };
        self.check(F, mark, raw, || CallArgs::FmuState { state: ptr as usize })?;
        self.states.moved(state, ptr);
        Ok(())
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<(), FmiError> {
        const F: &str = "fmi2SetFMUstate";
        self.require_owner(F, state)?;
        let args = || CallArgs::FmuState { state: state.ptr() as usize };
        // SAFETY: `state.ptr` is a live state of this instance (require_owner).
        self.call(F, |r| unsafe { r.set_fmu_state(state.ptr()) }, args)
    }

    /// fmi2FreeFMUstate. A state of another Slave is left alone; a failure (or that) is
    /// recorded in this Slave's log rather than returned.
    pub fn free_fmu_state(&mut self, state: FmuState) {
        const F: &str = "fmi2FreeFMUstate";
        if let Err(e) = self.require_owner(F, &state) {
            e.messages.into_iter().for_each(|m| self.log().push(m));
            return;
        }
        self.states.remove(&state);
        let mut ptr = state.ptr();
        let args = || CallArgs::FmuState { state: state.ptr() as usize };
        // SAFETY: `ptr` is a live state of this instance (require_owner); it is forgotten by
        // the Slave before the call and never used again.
        if let Err(e) = self.call(F, |r| unsafe { r.free_fmu_state(&mut ptr) }, args) {
            // Put the messages back, with a note of which call failed.
            let note = importer_record(&self.name, e.to_string(), self.log().time());
            e.messages.into_iter().for_each(|m| self.log().push(m));
            self.log().push(note);
        }
    }

    /// fmi2SerializedFMUstateSize and fmi2SerializeFMUstate. A size above
    /// [`MAX_SERIALIZED_STATE`] is refused before anything is allocated.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, FmiError> {
        const SIZE: &str = "fmi2SerializedFMUstateSize";
        self.require_state_support("fmi2SerializeFMUstate", true)?;
        self.require_owner("fmi2SerializeFMUstate", state)?;
        let mark = self.log().mark();
        // SAFETY: `state.ptr` is a live state of this instance (require_owner).
        let (raw, size) = unsafe { self.raw.serialized_fmu_state_size(state.ptr()) };
        let args = || CallArgs::Serialize { state: state.ptr() as usize, size };
        self.check(SIZE, mark, raw, args)?;
        if size > MAX_SERIALIZED_STATE {
            return Err(self.refuse(
                SIZE,
                format!("{SIZE} returned {size} bytes, more than the {MAX_SERIALIZED_STATE} this importer allows"),
            ));
        }
        let mut bytes = vec![0u8; size];
        let args = || CallArgs::Serialize { state: state.ptr() as usize, size };
        let serialize = |r: &RawComponent<Arc<Binary>>| {
            // SAFETY: as above; `bytes` has the size the FMU asked for.
            unsafe { r.serialize_fmu_state_into(state.ptr(), &mut bytes) }
        };
        self.call("fmi2SerializeFMUstate", serialize, args)?;
        Ok(bytes)
    }

    /// fmi2DeSerializeFMUstate into a new state of this Slave.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, FmiError> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.require_state_support(F, true)?;
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mark = self.log().mark();
        // SAFETY: `state` holds NULL: the FMU makes a new state.
        let raw = unsafe { self.raw.deserialize_fmu_state(bytes, &mut state) };
        let args = || CallArgs::Deserialize { size: bytes.len(), state: state as usize };
        self.check(F, mark, raw, args)?;
        self.new_state(state, F)
    }

    /// The messages the FMU logged since the last take (less those returned in an FmiError).
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        self.log().take_all()
    }
}

/// The arguments of a call that takes only the instance.
fn instance<'a>() -> CallArgs<'a> {
    CallArgs::Instance
}

impl Drop for Slave {
    fn drop(&mut self) {
        for mut state in self.states.drain() {
            // SAFETY: a live state of this live instance, freed once and not used again.
            unsafe { self.raw.free_fmu_state(&mut state) };
        }
        // Then the fields: `raw` frees the instance, `_live` gives the count back.
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn safe_relative_paths() {
        assert_eq!(
            safe_relative_path("binaries/linux64/X.so"),
            Some(PathBuf::from("binaries/linux64/X.so"))
        );
        assert_eq!(safe_relative_path("./resources/"), Some(PathBuf::from("resources")));
        assert_eq!(safe_relative_path("a\\b"), Some(PathBuf::from("a/b")));
        for bad in [
            "../evil",
            "a/../../evil",
            "a/..",
            "/etc/passwd",
            "\\evil",
            "C:/x",
            "c:evil",
            "a\0b",
            "..\\evil",
        ] {
            assert_eq!(safe_relative_path(bad), None, "{bad}");
        }
    }

    #[test]
    fn the_unpacked_size_is_capped() {
        use std::io::Write;
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("big.zip");
        let mut zip = zip::ZipWriter::new(fs::File::create(&path).unwrap());
        zip.start_file("a", zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(&[0u8; 600]).unwrap();
        zip.start_file("b", zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(&[0u8; 600]).unwrap();
        zip.finish().unwrap();
        let dest = tmp.path().join("out");
        fs::create_dir(&dest).unwrap();
        let err = unzip(fs::File::open(&path).unwrap(), &path, &dest, 1000).unwrap_err();
        assert!(
            matches!(&err, ImportError::Zip { message, .. } if message.contains("more than 1000 bytes (at b)")),
            "{err}"
        );
        assert_eq!(fs::read_dir(&dest).unwrap().count(), 0, "refused before writing");
        assert!(unzip(fs::File::open(&path).unwrap(), &path, &dest, 1200).is_ok());
    }

    fn zip_of(path: &Path, names: &[String]) {
        let mut zip = zip::ZipWriter::new(fs::File::create(path).unwrap());
        for n in names {
            zip.start_file(n.as_str(), zip::write::SimpleFileOptions::default()).unwrap();
        }
        zip.finish().unwrap();
    }

    #[test]
    fn too_many_entries_and_duplicate_entries_are_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let dest = tmp.path().join("out");
        fs::create_dir(&dest).unwrap();
        let many = tmp.path().join("many.zip");
        zip_of(&many, &(0..=MAX_ENTRIES).map(|i| format!("e{i}")).collect::<Vec<_>>());
        let err = unzip(fs::File::open(&many).unwrap(), &many, &dest, 1 << 20).unwrap_err();
        assert!(err.to_string().contains("10001 entries, more than 10000"), "{err}");
        assert_eq!(fs::read_dir(&dest).unwrap().count(), 0);
        // Two entries "aa" and "ab", then the second renamed "aa" in place (local header and
        // central directory): the writer would not make a duplicate itself.
        let dup = tmp.path().join("dup.zip");
        zip_of(&dup, &["aa".to_string(), "ab".to_string()]);
        let bytes = fs::read(&dup).unwrap();
        let mut patched = bytes.clone();
        for i in 0..bytes.len() - 1 {
            if &bytes[i..i + 2] == b"ab" {
                patched[i + 1] = b'a';
            }
        }
        fs::write(&dup, &patched).unwrap();
        let err = unzip(fs::File::open(&dup).unwrap(), &dup, &dest, 1 << 20).unwrap_err();
        assert!(err.to_string().contains("2 entries but 1 distinct names"), "{err}");
        assert_eq!(fs::read_dir(&dest).unwrap().count(), 0);
        // The untouched archive passes.
        let ok = tmp.path().join("ok.zip");
        zip_of(&ok, &["aa".to_string(), "ab".to_string()]);
        assert!(unzip(fs::File::open(&ok).unwrap(), &ok, &dest, 1 << 20).is_ok());
    }

    #[test]
    fn entries_that_are_one_path_once_normalized_are_refused() {
        for (a, b) in [
            ("modelDescription.xml", "./modelDescription.xml"),
            ("binaries/x.so", "binaries/../binaries/x.so"),
            ("a/x", "a\\x"),
            ("a/x", "a//x"),
            ("Model.xml", "model.XML"),
        ] {
            let alias = first_alias([a, "other", b]);
            assert_eq!(alias, Some((a.to_string(), b.to_string())), "{a} / {b}");
        }
        assert_eq!(first_alias(["a/x", "a/y", "b/x", "binaries/", "binaries/linux64/"]), None);
        // An archive with both is refused before anything is written.
        let tmp = tempfile::tempdir().unwrap();
        let dest = tmp.path().join("out");
        fs::create_dir(&dest).unwrap();
        let zip = tmp.path().join("alias.zip");
        zip_of(&zip, &["modelDescription.xml".to_string(), "./modelDescription.xml".to_string()]);
        let err = unzip(fs::File::open(&zip).unwrap(), &zip, &dest, 1 << 20).unwrap_err();
        assert!(err.to_string().contains("same path once normalized"), "{err}");
        assert_eq!(fs::read_dir(&dest).unwrap().count(), 0);
    }

    #[test]
    fn file_uris_are_percent_encoded() {
        assert_eq!(file_uri(Path::new("/tmp/a b/ré%s")), "file:///tmp/a%20b/r%C3%A9%25s");
        assert_eq!(file_uri(Path::new("/x/y-z_1.~")), "file:///x/y-z_1.~");
    }
}
