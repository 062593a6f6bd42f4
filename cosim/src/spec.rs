//! What a [`crate::system::System`] is built from: the FMU files, their instances' start
//! values, the connections and the experiment's times. Any front end (a scenario file, an SSP
//! package, a program) produces one; nothing here knows which FMUs they are.

use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

/// A start value of a parameter or input, as written by the user; [`crate::system::System`]
/// converts it to the variable's declared type (an Integer is accepted for a Real) or refuses it.
#[derive(Debug, Clone, PartialEq)]
pub enum StartValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

impl StartValue {
    /// A value typed on a command line (`--set NAME=VALUE`): `true`/`false`, an integer, a
    /// number, else text (surrounding double quotes removed), e.g. an Enumeration item's name.
    pub fn parse(text: &str) -> StartValue {
        let t = text.trim();
        match t {
            "true" => StartValue::Boolean(true),
            "false" => StartValue::Boolean(false),
            _ => t.parse::<i64>().map(StartValue::Integer).unwrap_or_else(|_| {
                t.parse::<f64>().map(StartValue::Real).unwrap_or_else(|_| {
                    let unquoted = t.strip_prefix('"').and_then(|u| u.strip_suffix('"'));
                    StartValue::String(unquoted.unwrap_or(t).to_string())
                })
            }),
        }
    }
}

impl fmt::Display for StartValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StartValue::Real(x) => write!(f, "{x:?}"),
            StartValue::Integer(i) => write!(f, "{i}"),
            StartValue::Boolean(b) => write!(f, "{b}"),
            StartValue::String(s) => write!(f, "{s:?}"),
        }
    }
}

/// One FMU instance of a system.
#[derive(Debug, Clone, PartialEq)]
pub struct InstanceSpec {
    /// The instance name (fmi2Instantiate's instanceName, the prefix of its signals).
    pub name: String,
    /// The .fmu file.
    pub fmu: PathBuf,
    /// Appended to the "FMU not found" message (e.g. how to build it).
    pub not_found_hint: String,
    /// Start values set right after fmi2Instantiate, by variable name.
    pub start_values: BTreeMap<String, StartValue>,
    /// The interface to import the FMU by, and the integrator of a Model Exchange instance.
    pub import: ImportAs,
}

/// How an instance's FMU is imported (a scenario's `fmi_type`, `solver`, `rtol`, `atol`,
/// `step` of the instance).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImportAs {
    /// None: Co-Simulation where the FMU declares it, else Model Exchange (as FMPy chooses).
    pub fmi_type: Option<crate::import::FmiType>,
    /// The integrator of a Model Exchange instance (None: BDF with the default tolerances, the
    /// fixed solvers at the DefaultExperiment's stepSize); refused for a Co-Simulation one.
    pub solver: Option<crate::model_exchange::SolverOptions>,
}

/// A co-simulation system: instances, connections, times.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemSpec {
    /// Names the source in error messages (a scenario file, an SSP package).
    pub file: String,
    pub start_time: f64,
    pub stop_time: f64,
    /// In build order (their instance indices).
    pub instances: Vec<InstanceSpec>,
    /// `("from_instance.output", "to_instance.input")`, each made once in this order.
    pub connections: Vec<(String, String)>,
}
