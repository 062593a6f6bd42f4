//! The version-neutral interface the master uses: [`AnyFmu`] and [`AnySlave`], an FMI 2.0 or
//! FMI 3.0 FMU and instance (Co-Simulation, or Model Exchange integrated by the importer)
//! behind one set of methods, so that the system, the algorithms and `simulate` do not fork
//! per version. Both read the same [`ModelDescription`]
//! (for FMI 3.0, its version-neutral view: [`crate::import::fmi3::neutral`]).

use std::path::Path;

use super::error::{FmiError, ImportError};
use super::fmi3::{Fmi3ModelDescription, Fmi3Type, Fmu3, Slave3};
use super::fmu::{CallLogger, Fmu, FmuState, Slave};
use super::logger::LogRecord;
use super::model_description::{FmiType, ModelDescription, ScalarVariable};
use crate::model_exchange::unit::ModelExchangeHost;

/// An opened FMU of either version.
#[derive(Debug)]
pub enum AnyFmu {
    /// Both boxed: the descriptions they keep differ much in size.
    Fmi2(Box<Fmu>),
    Fmi3(Box<Fmu3>),
}

impl AnyFmu {
    /// Opens `path` as the FMI version its modelDescription.xml declares (FMI 2.0 when it
    /// cannot be told: the FMI 2.0 reader then says what is wrong).
    pub fn open(path: &Path) -> Result<AnyFmu, ImportError> {
        AnyFmu::open_as(path, None)
    }

    /// [`AnyFmu::open`] for the interface `wanted` (None: Co-Simulation where declared, else
    /// Model Exchange, as FMPy chooses; [`Fmu::open_as`], [`Fmu3::open_as`]).
    pub fn open_as(path: &Path, wanted: Option<FmiType>) -> Result<AnyFmu, ImportError> {
        let version = crate::fmi_version::declared(path);
        if version.as_deref().is_some_and(|v| v.starts_with("3.")) {
            Fmu3::open_as(path, wanted).map(|f| AnyFmu::Fmi3(Box::new(f)))
        } else {
            Fmu::open_as(path, wanted).map(|f| AnyFmu::Fmi2(Box::new(f)))
        }
    }

    /// The interface the FMU was opened as.
    pub fn interface(&self) -> FmiType {
        match self {
            AnyFmu::Fmi2(f) => f.interface(),
            AnyFmu::Fmi3(f) => f.interface(),
        }
    }

    pub fn description(&self) -> &ModelDescription {
        match self {
            AnyFmu::Fmi2(f) => f.description(),
            AnyFmu::Fmi3(f) => f.description(),
        }
    }

    /// The FMI 3.0 description as written (None for FMI 2.0).
    pub fn fmi3_description(&self) -> Option<&Fmi3ModelDescription> {
        match self {
            AnyFmu::Fmi2(_) => None,
            AnyFmu::Fmi3(f) => Some(f.fmi3_description()),
        }
    }

    pub fn archive_path(&self) -> &Path {
        match self {
            AnyFmu::Fmi2(f) => f.archive_path(),
            AnyFmu::Fmi3(f) => f.archive_path(),
        }
    }

    /// The folder the FMU was unzipped into.
    pub fn path(&self) -> &Path {
        match self {
            AnyFmu::Fmi2(f) => f.path(),
            AnyFmu::Fmi3(f) => f.path(),
        }
    }

    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<AnySlave, FmiError> {
        match self {
            AnyFmu::Fmi2(f) => f.instantiate(name, logging_on).map(AnySlave::Fmi2),
            AnyFmu::Fmi3(f) => f.instantiate(name, logging_on).map(AnySlave::Fmi3),
        }
    }
}

/// An instance of either version.
#[derive(Debug)]
pub enum AnySlave {
    Fmi2(Slave),
    Fmi3(Slave3),
}

macro_rules! both {
    ($( $(#[$doc:meta])* fn $name:ident(&mut self $(, $arg:ident: $ty:ty)*) -> $ret:ty; )*) => {
        impl AnySlave {
            $(
                $(#[$doc])*
                #[inline]
                pub fn $name(&mut self $(, $arg: $ty)*) -> $ret {
                    match self {
                        AnySlave::Fmi2(s) => s.$name($($arg),*),
                        AnySlave::Fmi3(s) => s.$name($($arg),*),
                    }
                }
            )*
        }
    };
}

both! {
    /// fmi2SetupExperiment; FMI 3.0 keeps the times for fmi3EnterInitializationMode.
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmiError>;
    fn enter_initialization_mode(&mut self) -> Result<(), FmiError>;
    fn exit_initialization_mode(&mut self) -> Result<(), FmiError>;
    fn terminate(&mut self) -> Result<(), FmiError>;
    fn reset(&mut self) -> Result<(), FmiError>;
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), FmiError>;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), FmiError>;
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError>;
    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, FmiError>;
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), FmiError>;
    /// One communication step; the FMU asking to end is an error of status Discard, after
    /// which [`AnySlave::terminated`] and [`AnySlave::last_successful_time`] say when.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError>;
    fn terminated(&mut self) -> Result<bool, FmiError>;
    fn last_successful_time(&mut self) -> Result<f64, FmiError>;
    fn take_log(&mut self) -> Vec<LogRecord>;
    fn set_call_logger(&mut self, logger: Option<CallLogger>) -> ();
    /// fmi2GetFMUstate / fmi3GetFMUState into a new state of this instance.
    fn get_fmu_state(&mut self) -> Result<FmuState, FmiError>;
    /// fmi2GetFMUstate / fmi3GetFMUState into an existing state of this instance.
    fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<(), FmiError>;
    /// fmi2SetFMUstate / fmi3SetFMUState.
    fn set_fmu_state(&mut self, state: &FmuState) -> Result<(), FmiError>;
    /// fmi2FreeFMUstate / fmi3FreeFMUState (a failure goes to the instance's log).
    fn free_fmu_state(&mut self, state: FmuState) -> ();
    /// fmi2/fmi3 SerializedFMUStateSize and SerializeFMUState.
    fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, FmiError>;
    /// fmi2DeSerializeFMUstate / fmi3DeserializeFMUState into a new state of this instance.
    fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, FmiError>;
}

impl AnySlave {
    pub fn name(&self) -> &str {
        match self {
            AnySlave::Fmi2(s) => s.name(),
            AnySlave::Fmi3(s) => s.name(),
        }
    }

    /// How the last step ended the simulation, in the instance's standard's words: "fmi2Discard
    /// with fmi2Terminated", or "fmi3DoStep returned fmi3OK with terminateSimulation = true"
    /// (or fmi3Discard, the status it returned).
    pub fn termination_cause(&self) -> String {
        match self {
            AnySlave::Fmi2(_) => "fmi2Discard with fmi2Terminated".into(),
            AnySlave::Fmi3(s) => s.termination_cause(),
        }
    }

    /// Whether this is a Model Exchange instance (integrated by the importer).
    pub fn is_model_exchange(&self) -> bool {
        match self {
            AnySlave::Fmi2(s) => s.is_model_exchange(),
            AnySlave::Fmi3(s) => s.is_model_exchange(),
        }
    }

    /// The Model Exchange integrator's state, for a Model Exchange instance.
    pub fn integrator(&self) -> Option<&crate::model_exchange::Integrator> {
        match self {
            AnySlave::Fmi2(s) => s.integrator(),
            AnySlave::Fmi3(s) => s.integrator(),
        }
    }

    /// [`ModelExchangeHost::set_solver_options`] (a Co-Simulation instance refuses).
    pub fn set_solver_options(
        &mut self,
        options: crate::model_exchange::SolverOptions,
        step: Option<f64>,
    ) -> Result<(), FmiError> {
        match self {
            AnySlave::Fmi2(s) => s.set_solver_options(options, step),
            AnySlave::Fmi3(s) => s.set_solver_options(options, step),
        }
    }
}

/// The type a connection carries, named as FMI 3.0 names it: FMI 2.0's Real is Float64, its
/// Integer Int32, its Enumeration Enumeration, Boolean and String as they are. Two ends connect
/// only when they carry the same type (README, "FMI 2.0 and FMI 3.0 in one system").
pub fn connection_type(var: &ScalarVariable) -> Fmi3Type {
    use actccs_fmi2_spec::VarType;
    if let Some(t) = var.fmi3_type {
        return t;
    }
    match var.var_type {
        VarType::Real => Fmi3Type::Float64,
        VarType::Integer if var.enumeration.is_some() => Fmi3Type::Enumeration,
        VarType::Integer => Fmi3Type::Int32,
        VarType::Boolean => Fmi3Type::Boolean,
        VarType::String => Fmi3Type::String,
    }
}

/// The version-neutral description of the FMU archive at `fmu`, read without unpacking the
/// rest or loading its binary (enough for its DefaultExperiment and variables): FMI 2.0's
/// [`ModelDescription::read`], or the view of an FMI 3.0 one.
pub fn read_description(fmu: &Path) -> Result<ModelDescription, ImportError> {
    use std::io::Read as _;
    if !crate::fmi_version::declared(fmu).is_some_and(|v| v.starts_with("3.")) {
        return ModelDescription::read(fmu);
    }
    let shown = fmu.join("modelDescription.xml");
    let invalid = |message: String| ImportError::Invalid { path: shown.clone(), message };
    let mut text = String::new();
    std::fs::File::open(fmu)
        .map_err(|source| ImportError::Io { path: fmu.to_path_buf(), source })
        .and_then(|f| {
            zip::ZipArchive::new(f).map_err(|e| invalid(format!("not a zip archive: {e}")))
        })?
        .by_name("modelDescription.xml")
        .map_err(|e| invalid(format!("no modelDescription.xml: {e}")))?
        .read_to_string(&mut text)
        .map_err(|e| invalid(format!("cannot be read as UTF-8 text: {e}")))?;
    let md = Fmi3ModelDescription::parse(&text, &shown)?;
    let (_, view) = super::fmi3::fmu::view_as(&md, None).map_err(invalid)?;
    Ok(view.description)
}
