//! modelDescription.xml of an FMI 2.0 FMU (Co-Simulation, Model Exchange or both): the
//! attributes the master needs.
//!
//! Parsing is two passes: a quick-xml reader checks well-formedness (so a syntax error gets a
//! line and column) and the root element and fmiVersion (so an FMI 1.0 or 3.0 file gets a clear
//! message), then serde maps the elements onto raw structs whose attributes are all strings,
//! converted here with messages that name the variable and attribute.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use actccs_fmi2_spec::{FmiName, Initial, VarType, Variability};
use quick_xml::events::Event;
use quick_xml::Reader;
use serde::Deserialize;

use super::error::ImportError;

/// FMI 2.0 causality, with `independent` (the variable time; never settable, its value comes
/// from the master): the one table of `actccs-fmi2-spec`.
pub use actccs_fmi2_spec::Causality;

/// A TypeDefinitions/SimpleType with an Enumeration: its items in document order.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationType {
    pub name: String,
    pub items: Vec<EnumerationItem>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationItem {
    pub name: String,
    pub value: i32,
}

impl EnumerationType {
    /// The value of the item `name`.
    pub fn value_of(&self, name: &str) -> Option<i32> {
        self.items.iter().find(|i| i.name == name).map(|i| i.value)
    }

    /// The name of the item with `value`.
    pub fn name_of(&self, value: i32) -> Option<&str> {
        self.items.iter().find(|i| i.value == value).map(|i| i.name.as_str())
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: Option<String>,
    /// The `<CoSimulation>` element. An FMU that declares only `<ModelExchange>` has
    /// [`ModelDescription::has_co_simulation`] false, and this holds its ModelExchange
    /// modelIdentifier with every capability false (so the names derived from it, such as the
    /// default output CSV, are the same for both kinds).
    pub co_simulation: CoSimulation,
    /// Whether the file declares `<CoSimulation>`.
    pub has_co_simulation: bool,
    /// The `<ModelExchange>` element, if declared.
    pub model_exchange: Option<ModelExchange>,
    /// `numberOfEventIndicators` (0 when absent).
    pub number_of_event_indicators: usize,
    pub default_experiment: Option<DefaultExperiment>,
    /// TypeDefinitions that are Enumerations (the only ones the master needs: item names).
    pub enumerations: Vec<EnumerationType>,
    /// The names of LogCategories/Category, in document order.
    pub log_categories: Vec<String>,
    /// ModelVariables/ScalarVariable in document order: `variables[i]` has index i + 1.
    pub variables: Vec<ScalarVariable>,
    pub outputs: Vec<Unknown>,
    /// ModelStructure/Derivatives: the state derivatives, in the order of the continuous state
    /// vector.
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

/// The two interfaces of FMI 2.0 an FMU can declare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiType {
    CoSimulation,
    ModelExchange,
}

impl FmiType {
    /// As the command line names it (`--fmi-type`).
    pub fn name(self) -> &'static str {
        match self {
            FmiType::CoSimulation => "co-simulation",
            FmiType::ModelExchange => "model-exchange",
        }
    }

    /// From the command line's or a scenario's name (also the standard's element names).
    pub fn from_name(name: &str) -> Option<FmiType> {
        match name {
            "co-simulation" | "CoSimulation" => Some(FmiType::CoSimulation),
            "model-exchange" | "ModelExchange" => Some(FmiType::ModelExchange),
            _ => None,
        }
    }

    /// `--fmi-type NAME`: the interface, or the command line's error message.
    pub fn from_arg(name: Option<&str>) -> Result<Option<FmiType>, String> {
        name.map(|n| {
            FmiType::from_name(n)
                .ok_or_else(|| format!("--fmi-type {n}: expected co-simulation or model-exchange"))
        })
        .transpose()
    }
}

impl ModelDescription {
    /// The interface to import by: `wanted` when declared; by default Co-Simulation if
    /// declared, else Model Exchange (as FMPy chooses). An undeclared one is an error message.
    pub fn interface(&self, wanted: Option<FmiType>) -> Result<FmiType, String> {
        match wanted {
            Some(FmiType::CoSimulation) if !self.has_co_simulation => Err(format!(
                "{} declares no <CoSimulation>: it is a Model Exchange FMU (use --fmi-type model-exchange)",
                self.model_name
            )),
            Some(FmiType::ModelExchange) if self.model_exchange.is_none() => Err(format!(
                "{} declares no <ModelExchange>: it is a Co-Simulation FMU only",
                self.model_name
            )),
            Some(t) => Ok(t),
            None if self.has_co_simulation => Ok(FmiType::CoSimulation),
            None => Ok(FmiType::ModelExchange),
        }
    }
}

/// The `<ModelExchange>` element's attributes an importer acts on.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelExchange {
    pub model_identifier: String,
    /// `completedIntegratorStepNotNeeded`: fmi2CompletedIntegratorStep may be skipped.
    pub completed_integrator_step_not_needed: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub can_be_instantiated_only_once_per_process: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub can_handle_variable_communication_step_size: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub can_be_instantiated_only_once_per_process: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
    pub tolerance: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    /// Default `local` (FMI 2.0).
    pub causality: Causality,
    /// Default `continuous` (FMI 2.0).
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// `Enumeration` variables are [`VarType::Integer`] (they are accessed with fmi2Get/SetInteger).
    pub var_type: VarType,
    /// For an `<Enumeration>` variable, its declaredType (a name in
    /// [`ModelDescription::enumerations`]).
    pub enumeration: Option<String>,
    /// The `start` attribute as written in the XML.
    pub start: Option<String>,
    /// A Real's `derivative` attribute: the 1-based index of the state this is the derivative of.
    pub derivative: Option<usize>,
    pub unit: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For an element of an FMI 3.0 variable (the FMI 3.0 import's version-neutral view,
    /// [`crate::import::fmi3::neutral`]): the FMI 3.0 type behind `var_type`. None in FMI 2.0.
    pub fmi3_type: Option<crate::import::fmi3::Fmi3Type>,
}

/// A ModelStructure/Outputs or InitialUnknowns entry.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown {
    /// 1-based index into ModelVariables, as in the XML.
    pub index: usize,
    /// 1-based indices; `None` when the attribute is missing (depends on all knowns),
    /// `Some(vec![])` for `dependencies=""` (depends on none).
    pub dependencies: Option<Vec<usize>>,
}

impl ModelDescription {
    /// The modelDescription.xml of the FMU archive at `fmu`, read without unpacking the rest
    /// (enough for its DefaultExperiment and variables).
    pub fn read(fmu: &Path) -> Result<ModelDescription, ImportError> {
        use std::io::Read as _;
        let shown = fmu.join("modelDescription.xml");
        let file = std::fs::File::open(fmu)
            .map_err(|source| ImportError::Io { path: fmu.to_path_buf(), source })?;
        let mut text = String::new();
        zip::ZipArchive::new(file)
            .map_err(|e| invalid(fmu, format!("not a zip archive: {e}")))?
            .by_name("modelDescription.xml")
            .map_err(|e| invalid(fmu, format!("no modelDescription.xml: {e}")))?
            .read_to_string(&mut text)
            .map_err(|e| invalid(&shown, format!("cannot be read as UTF-8 text: {e}")))?;
        ModelDescription::parse(&text, &shown)
    }

    /// Parses modelDescription.xml; `path` is only used in error messages.
    pub fn parse(xml: &str, path: &Path) -> Result<ModelDescription, ImportError> {
        let xml = xml.strip_prefix('\u{feff}').unwrap_or(xml);
        check_well_formed(xml, path)?;
        let raw: RawModelDescription = quick_xml::de::from_str(xml).map_err(|e| {
            invalid(
                path,
                format!(
                    "does not match the FMI 2.0 schema: {}",
                    e.to_string().replace("`@", "attribute `")
                ),
            )
        })?;
        convert(raw, path)
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The items of an Enumeration variable's type; None for other variables.
    pub fn enumeration_of(&self, var: &ScalarVariable) -> Option<&EnumerationType> {
        let name = var.enumeration.as_deref()?;
        // The declaredType was checked against TypeDefinitions in parse.
        self.enumerations.iter().find(|e| e.name == name)
    }

    /// The variables the output `var_name` depends on directly (ModelStructure/Outputs).
    /// `None` means "depends on all inputs" (no `dependencies` attribute), and is also the
    /// conservative answer for a name that is not a listed output.
    pub fn output_dependencies(&self, var_name: &str) -> Option<Vec<&ScalarVariable>> {
        let index = self.variables.iter().position(|v| v.name == var_name)? + 1;
        let unknown = self.outputs.iter().find(|u| u.index == index)?;
        let dependencies = unknown.dependencies.as_ref()?;
        // Indices were range-checked in parse.
        Some(dependencies.iter().map(|&i| &self.variables[i - 1]).collect())
    }
}

fn invalid(path: &Path, message: impl Into<String>) -> ImportError {
    ImportError::Invalid { path: path.to_path_buf(), message: message.into() }
}

/// 1-based line and column (in characters) of byte offset `pos` (also the FMI 3.0 reader's).
pub(crate) fn line_column(xml: &str, pos: usize) -> (usize, usize) {
    let bytes = &xml.as_bytes()[..pos.min(xml.len())];
    let line_start = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let line = 1 + bytes.iter().filter(|&&b| b == b'\n').count();
    // Count characters, not bytes: skip UTF-8 continuation bytes.
    let column = 1 + bytes[line_start..].iter().filter(|&&b| b & 0xC0 != 0x80).count();
    (line, column)
}

/// Pass 1: well-formedness with positions, the root element and fmiVersion.
fn check_well_formed(xml: &str, path: &Path) -> Result<(), ImportError> {
    let syntax = |pos: u64, message: String| {
        let (line, column) = line_column(xml, usize::try_from(pos).unwrap_or(usize::MAX));
        ImportError::Xml { path: path.to_path_buf(), line, column, message }
    };
    let mut reader = Reader::from_str(xml);
    // Open elements: (name, offset of '<').
    let mut open: Vec<(String, u64)> = Vec::new();
    let mut root_seen = false;
    loop {
        let tag_start = reader.buffer_position();
        let event =
            reader.read_event().map_err(|e| syntax(reader.error_position(), e.to_string()))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if open.is_empty() {
                    if root_seen {
                        return Err(syntax(
                            tag_start,
                            format!("element <{name}> after the end of the root element"),
                        ));
                    }
                    root_seen = true;
                    check_root(e, &name, path, &reader)?;
                }
                for attribute in e.attributes() {
                    let attribute = attribute
                        .map_err(|err| syntax(tag_start, format!("in <{name}>: {err}")))?;
                    attribute
                        .decode_and_unescape_value(reader.decoder())
                        .map_err(|err| syntax(tag_start, format!("in <{name}>: {err}")))?;
                }
                if matches!(event, Event::Start(_)) {
                    open.push((name, tag_start));
                }
            }
            Event::End(_) => {
                // quick-xml checks that the name matches.
                open.pop();
            }
            Event::Text(ref t) if open.is_empty() && !t.iter().all(u8::is_ascii_whitespace) => {
                return Err(syntax(tag_start, "text outside the root element".to_string()));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some((name, pos)) = open.last() {
        return Err(syntax(
            *pos,
            format!("element <{name}> is not closed before the end of the document"),
        ));
    }
    if !root_seen {
        return Err(syntax(0, "no root element (empty document?)".to_string()));
    }
    Ok(())
}

fn check_root(
    e: &quick_xml::events::BytesStart<'_>,
    name: &str,
    path: &Path,
    reader: &Reader<&[u8]>,
) -> Result<(), ImportError> {
    if name != "fmiModelDescription" {
        return Err(invalid(path, format!("the root element is <{name}>, not <fmiModelDescription>: not an FMI model description")));
    }
    let version =
        e.try_get_attribute("fmiVersion").ok().flatten().and_then(|a| {
            a.decode_and_unescape_value(reader.decoder()).ok().map(|v| v.into_owned())
        });
    match version.as_deref() {
        Some("2.0") => Ok(()),
        Some(other) => {
            Err(invalid(path, format!("fmiVersion=\"{other}\": only FMI 2.0 is supported")))
        }
        None => Err(invalid(
            path,
            "<fmiModelDescription> has no fmiVersion attribute; only FMI 2.0 is supported",
        )),
    }
}

// ---------------------------------------------------------------------------------------------
// Pass 2: serde onto raw structs (attributes as strings), then conversion with checks.

#[derive(Deserialize)]
struct RawModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@modelName", default)]
    model_name: Option<String>,
    #[serde(rename = "@guid", default)]
    guid: Option<String>,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@numberOfEventIndicators", default)]
    number_of_event_indicators: Option<String>,
    #[serde(rename = "CoSimulation", default)]
    co_simulation: Option<RawInterface>,
    #[serde(rename = "ModelExchange", default)]
    model_exchange: Option<RawInterface>,
    #[serde(rename = "DefaultExperiment", default)]
    default_experiment: Option<RawDefaultExperiment>,
    #[serde(rename = "TypeDefinitions", default)]
    type_definitions: Option<RawTypeDefinitions>,
    #[serde(rename = "LogCategories", default)]
    log_categories: Option<RawLogCategories>,
    #[serde(rename = "ModelVariables", default)]
    model_variables: Option<RawModelVariables>,
    #[serde(rename = "ModelStructure", default)]
    model_structure: Option<RawModelStructure>,
}

/// `<CoSimulation>` or `<ModelExchange>`: the attributes of both (each element leaves the
/// other's absent).
#[derive(Deserialize)]
struct RawInterface {
    #[serde(rename = "@modelIdentifier", default)]
    model_identifier: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@completedIntegratorStepNotNeeded", default)]
    completed_integrator_step_not_needed: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@canSerializeFMUstate", default)]
    can_serialize_fmu_state: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    can_be_instantiated_only_once_per_process: Option<String>,
}

#[derive(Deserialize)]
struct RawDefaultExperiment {
    #[serde(rename = "@startTime", default)]
    start_time: Option<String>,
    #[serde(rename = "@stopTime", default)]
    stop_time: Option<String>,
    #[serde(rename = "@stepSize", default)]
    step_size: Option<String>,
    #[serde(rename = "@tolerance", default)]
    tolerance: Option<String>,
}

#[derive(Deserialize)]
struct RawTypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    types: Vec<RawSimpleType>,
}

#[derive(Deserialize)]
struct RawSimpleType {
    #[serde(rename = "@name", default)]
    name: Option<String>,
    #[serde(rename = "Enumeration", default)]
    enumeration: Option<RawEnumeration>,
}

#[derive(Deserialize)]
struct RawEnumeration {
    #[serde(rename = "Item", default)]
    items: Vec<RawItem>,
}

#[derive(Deserialize)]
struct RawItem {
    #[serde(rename = "@name", default)]
    name: Option<String>,
    #[serde(rename = "@value", default)]
    value: Option<String>,
}

#[derive(Deserialize)]
struct RawLogCategories {
    #[serde(rename = "Category", default)]
    categories: Vec<RawCategory>,
}

#[derive(Deserialize)]
struct RawCategory {
    #[serde(rename = "@name", default)]
    name: Option<String>,
}

#[derive(Deserialize)]
struct RawModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<RawScalarVariable>,
}

#[derive(Deserialize)]
struct RawScalarVariable {
    #[serde(rename = "@name", default)]
    name: Option<String>,
    #[serde(rename = "@valueReference", default)]
    value_reference: Option<String>,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@causality", default)]
    causality: Option<String>,
    #[serde(rename = "@variability", default)]
    variability: Option<String>,
    #[serde(rename = "@initial", default)]
    initial: Option<String>,
    #[serde(rename = "Real", default)]
    real: Option<RawType>,
    #[serde(rename = "Integer", default)]
    integer: Option<RawType>,
    #[serde(rename = "Boolean", default)]
    boolean: Option<RawType>,
    #[serde(rename = "String", default)]
    string: Option<RawType>,
    #[serde(rename = "Enumeration", default)]
    enumeration: Option<RawType>,
}

#[derive(Deserialize)]
struct RawType {
    #[serde(rename = "@start", default)]
    start: Option<String>,
    #[serde(rename = "@unit", default)]
    unit: Option<String>,
    #[serde(rename = "@min", default)]
    min: Option<String>,
    #[serde(rename = "@max", default)]
    max: Option<String>,
    #[serde(rename = "@declaredType", default)]
    declared_type: Option<String>,
    #[serde(rename = "@derivative", default)]
    derivative: Option<String>,
}

#[derive(Deserialize)]
struct RawModelStructure {
    #[serde(rename = "Outputs", default)]
    outputs: Option<RawUnknowns>,
    #[serde(rename = "Derivatives", default)]
    derivatives: Option<RawUnknowns>,
    #[serde(rename = "InitialUnknowns", default)]
    initial_unknowns: Option<RawUnknowns>,
}

#[derive(Deserialize)]
struct RawUnknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<RawUnknown>,
}

#[derive(Deserialize)]
struct RawUnknown {
    #[serde(rename = "@index", default)]
    index: Option<String>,
    #[serde(rename = "@dependencies", default)]
    dependencies: Option<String>,
}

fn convert(raw: RawModelDescription, path: &Path) -> Result<ModelDescription, ImportError> {
    let c = Converter { path: path.to_path_buf() };
    if raw.fmi_version != "2.0" {
        return Err(
            c.error(format!("fmiVersion=\"{}\": only FMI 2.0 is supported", raw.fmi_version))
        );
    }
    let model_name = raw
        .model_name
        .ok_or_else(|| c.error("<fmiModelDescription> has no modelName attribute"))?;
    let guid = raw.guid.ok_or_else(|| c.error("<fmiModelDescription> has no guid attribute"))?;
    let model_exchange = raw
        .model_exchange
        .map(|me| -> Result<ModelExchange, ImportError> {
            Ok(ModelExchange {
                model_identifier: c.model_identifier("ModelExchange", me.model_identifier)?,
                completed_integrator_step_not_needed: c.boolean(
                    "ModelExchange",
                    "completedIntegratorStepNotNeeded",
                    me.completed_integrator_step_not_needed,
                )?,
                can_get_and_set_fmu_state: c.boolean(
                    "ModelExchange",
                    "canGetAndSetFMUstate",
                    me.can_get_and_set_fmu_state,
                )?,
                can_serialize_fmu_state: c.boolean(
                    "ModelExchange",
                    "canSerializeFMUstate",
                    me.can_serialize_fmu_state,
                )?,
                can_be_instantiated_only_once_per_process: c.boolean(
                    "ModelExchange",
                    "canBeInstantiatedOnlyOncePerProcess",
                    me.can_be_instantiated_only_once_per_process,
                )?,
            })
        })
        .transpose()?;
    let has_co_simulation = raw.co_simulation.is_some();
    let co_simulation = match (raw.co_simulation, &model_exchange) {
        (Some(cs), _) => CoSimulation {
            can_handle_variable_communication_step_size: c.boolean(
                "CoSimulation",
                "canHandleVariableCommunicationStepSize",
                cs.can_handle_variable_communication_step_size,
            )?,
            can_get_and_set_fmu_state: c.boolean(
                "CoSimulation",
                "canGetAndSetFMUstate",
                cs.can_get_and_set_fmu_state,
            )?,
            can_serialize_fmu_state: c.boolean(
                "CoSimulation",
                "canSerializeFMUstate",
                cs.can_serialize_fmu_state,
            )?,
            can_be_instantiated_only_once_per_process: c.boolean(
                "CoSimulation",
                "canBeInstantiatedOnlyOncePerProcess",
                cs.can_be_instantiated_only_once_per_process,
            )?,
            model_identifier: c.model_identifier("CoSimulation", cs.model_identifier)?,
        },
        (None, Some(me)) => CoSimulation {
            model_identifier: me.model_identifier.clone(),
            can_handle_variable_communication_step_size: false,
            can_get_and_set_fmu_state: false,
            can_serialize_fmu_state: false,
            can_be_instantiated_only_once_per_process: false,
        },
        (None, None) => {
            return Err(c.error(
                "neither <CoSimulation> nor <ModelExchange>: the FMU declares no interface",
            ))
        }
    };
    let number_of_event_indicators = match raw.number_of_event_indicators {
        None => 0,
        Some(n) => n.trim().parse::<usize>().map_err(|_| {
            c.error(format!(
                "<fmiModelDescription>: numberOfEventIndicators=\"{n}\" is not an unsigned integer"
            ))
        })?,
    };
    let default_experiment = match raw.default_experiment {
        None => None,
        Some(d) => Some(DefaultExperiment {
            start_time: c.real("DefaultExperiment", "startTime", d.start_time)?,
            stop_time: c.real("DefaultExperiment", "stopTime", d.stop_time)?,
            step_size: c.real("DefaultExperiment", "stepSize", d.step_size)?,
            tolerance: c.real("DefaultExperiment", "tolerance", d.tolerance)?,
        }),
    };
    let enumerations = c.enumerations(raw.type_definitions)?;
    let log_categories = raw
        .log_categories
        .map(|l| l.categories)
        .unwrap_or_default()
        .into_iter()
        .enumerate()
        .map(|(i, cat)| {
            cat.name
                .ok_or_else(|| c.error(format!("LogCategories: Category {} has no name", i + 1)))
        })
        .collect::<Result<Vec<_>, _>>()?;

    let raw_variables = raw.model_variables.map(|m| m.variables).unwrap_or_default();
    let mut variables = Vec::with_capacity(raw_variables.len());
    let mut names = HashSet::with_capacity(raw_variables.len());
    for (i, v) in raw_variables.into_iter().enumerate() {
        let variable = c.variable(i + 1, v)?;
        if !names.insert(variable.name.clone()) {
            return Err(c.error(format!(
                "two variables are named '{}' (FMI 2.0 requires unique names)",
                variable.name
            )));
        }
        if let Some(t) = &variable.enumeration {
            if !enumerations.iter().any(|e| &e.name == t) {
                return Err(c.error(format!(
                    "variable '{}': declaredType=\"{t}\" is not an Enumeration of TypeDefinitions",
                    variable.name
                )));
            }
        }
        variables.push(variable);
    }

    let (outputs, derivatives, initial_unknowns) = match raw.model_structure {
        None => (Vec::new(), Vec::new(), Vec::new()),
        Some(s) => (
            c.unknowns("Outputs", s.outputs, variables.len())?,
            c.unknowns("Derivatives", s.derivatives, variables.len())?,
            c.unknowns("InitialUnknowns", s.initial_unknowns, variables.len())?,
        ),
    };
    for u in &derivatives {
        let v = &variables[u.index - 1];
        let state = v.derivative.filter(|&i| (1..=variables.len()).contains(&i));
        if v.var_type != VarType::Real || state.is_none() {
            return Err(c.error(format!(
                "ModelStructure/Derivatives lists index {} ('{}'), which is not a Real with a \
                 derivative attribute naming a variable",
                u.index, v.name
            )));
        }
    }
    for u in &outputs {
        let v = &variables[u.index - 1];
        if v.causality != Causality::Output {
            return Err(c.error(format!(
                "ModelStructure/Outputs lists index {} ('{}'), which is not an output",
                u.index, v.name
            )));
        }
    }

    Ok(ModelDescription {
        fmi_version: raw.fmi_version,
        model_name,
        guid,
        description: raw.description,
        co_simulation,
        has_co_simulation,
        model_exchange,
        number_of_event_indicators,
        default_experiment,
        enumerations,
        log_categories,
        variables,
        outputs,
        derivatives,
        initial_unknowns,
    })
}

struct Converter {
    path: PathBuf,
}

impl Converter {
    fn error(&self, message: impl Into<String>) -> ImportError {
        invalid(&self.path, message)
    }

    /// A modelIdentifier: present, and a file name that cannot point elsewhere (it names the
    /// shared library).
    fn model_identifier(
        &self,
        element: &str,
        value: Option<String>,
    ) -> Result<String, ImportError> {
        let id = value
            .filter(|s| !s.is_empty())
            .ok_or_else(|| self.error(format!("<{element}> has no modelIdentifier")))?;
        if id.contains(['/', '\\', '\0']) || id.starts_with('.') {
            return Err(self.error(format!("modelIdentifier=\"{id}\" is not a valid file name (FMI 2.0 requires a C identifier)")));
        }
        Ok(id)
    }

    /// xs:boolean; a missing attribute is false (the FMI 2.0 default of every flag read here).
    fn boolean(
        &self,
        element: &str,
        attribute: &str,
        value: Option<String>,
    ) -> Result<bool, ImportError> {
        match value.as_deref().map(str::trim) {
            None => Ok(false),
            Some("true" | "1") => Ok(true),
            Some("false" | "0") => Ok(false),
            Some(other) => Err(self.error(format!(
                "{element}: {attribute}=\"{other}\" is not a boolean (true/false)"
            ))),
        }
    }

    fn real(
        &self,
        element: &str,
        attribute: &str,
        value: Option<String>,
    ) -> Result<Option<f64>, ImportError> {
        value
            .map(|s| {
                s.trim().parse::<f64>().map_err(|_| {
                    self.error(format!("{element}: {attribute}=\"{s}\" is not a number"))
                })
            })
            .transpose()
    }

    fn variable(&self, index: usize, v: RawScalarVariable) -> Result<ScalarVariable, ImportError> {
        let name = v
            .name
            .filter(|n| !n.is_empty())
            .ok_or_else(|| self.error(format!("ScalarVariable {index} has no name")))?;
        let context = format!("variable '{name}' (index {index})");
        let vr = v
            .value_reference
            .ok_or_else(|| self.error(format!("{context} has no valueReference")))?;
        let value_reference = vr.trim().parse::<u32>().map_err(|_| {
            self.error(format!(
                "{context}: valueReference=\"{vr}\" is not an unsigned 32-bit integer"
            ))
        })?;
        // Each attribute through the one table of FMI names (actccs-fmi2-spec); absent: the
        // standard's default (local, continuous, none).
        let causality = match v.causality.as_deref() {
            None => Causality::Local,
            Some(name) => Causality::from_name(name)
                .ok_or_else(|| self.error(format!("{context}: unknown causality=\"{name}\"")))?,
        };
        let variability = match v.variability.as_deref() {
            None => Variability::Continuous,
            Some(name) => Variability::from_name(name)
                .ok_or_else(|| self.error(format!("{context}: unknown variability=\"{name}\"")))?,
        };
        let initial = match v.initial.as_deref() {
            None => None,
            Some(name) => Some(
                Initial::from_name(name)
                    .ok_or_else(|| self.error(format!("{context}: unknown initial=\"{name}\"")))?,
            ),
        };
        let is_enumeration = v.enumeration.is_some();
        let mut types = [
            (VarType::Real, v.real),
            (VarType::Integer, v.integer),
            (VarType::Boolean, v.boolean),
            (VarType::String, v.string),
            (VarType::Integer, v.enumeration),
        ]
        .into_iter()
        .filter_map(|(t, raw)| raw.map(|raw| (t, raw)));
        let (var_type, ty) = types.next().ok_or_else(|| {
            self.error(format!(
                "{context} has no type element (Real, Integer, Boolean, String or Enumeration)"
            ))
        })?;
        if types.next().is_some() {
            return Err(self.error(format!("{context} has more than one type element")));
        }
        let enumeration = if is_enumeration {
            Some(ty.declared_type.clone().ok_or_else(|| {
                self.error(format!("{context}: <Enumeration> has no declaredType"))
            })?)
        } else {
            None
        };
        let derivative = ty
            .derivative
            .map(|d| {
                d.trim().parse::<usize>().map_err(|_| {
                    self.error(format!("{context}: derivative=\"{d}\" is not a variable index"))
                })
            })
            .transpose()?;
        Ok(ScalarVariable {
            derivative,
            enumeration,
            min: self.real(&context, "min", ty.min)?,
            max: self.real(&context, "max", ty.max)?,
            name,
            value_reference,
            description: v.description,
            causality,
            variability,
            initial,
            var_type,
            start: ty.start,
            unit: ty.unit,
            fmi3_type: None,
        })
    }

    fn enumerations(
        &self,
        raw: Option<RawTypeDefinitions>,
    ) -> Result<Vec<EnumerationType>, ImportError> {
        let mut out = Vec::new();
        for t in raw.map(|t| t.types).unwrap_or_default() {
            let Some(e) = t.enumeration else { continue };
            let name =
                t.name.ok_or_else(|| self.error("TypeDefinitions: a SimpleType has no name"))?;
            let items = e
                .items
                .into_iter()
                .map(|item| {
                    let item_name = item.name.ok_or_else(|| {
                        self.error(format!("TypeDefinitions '{name}': an Item has no name"))
                    })?;
                    let raw_value = item.value.unwrap_or_default();
                    let value = raw_value.trim().parse::<i32>().map_err(|_| {
                        self.error(format!(
                            "TypeDefinitions '{name}': Item '{item_name}' value=\"{raw_value}\" is not an integer"
                        ))
                    })?;
                    Ok(EnumerationItem { name: item_name, value })
                })
                .collect::<Result<Vec<_>, ImportError>>()?;
            out.push(EnumerationType { name, items });
        }
        Ok(out)
    }

    fn unknowns(
        &self,
        list: &str,
        raw: Option<RawUnknowns>,
        n_variables: usize,
    ) -> Result<Vec<Unknown>, ImportError> {
        let index = |context: &str, s: &str| -> Result<usize, ImportError> {
            match s.parse::<usize>() {
                Ok(i) if (1..=n_variables).contains(&i) => Ok(i),
                _ => Err(self.error(format!("ModelStructure/{list}: {context} \"{s}\" is not a variable index (1..={n_variables})"))),
            }
        };
        raw.map(|r| r.unknowns)
            .unwrap_or_default()
            .into_iter()
            .map(|u| {
                let i = u.index.ok_or_else(|| {
                    self.error(format!("ModelStructure/{list}: an Unknown has no index"))
                })?;
                let i = index("index", i.trim())?;
                let dependencies = u
                    .dependencies
                    .map(|d| {
                        d.split_whitespace()
                            .map(|s| index("dependency", s))
                            .collect::<Result<Vec<_>, _>>()
                    })
                    .transpose()?;
                Ok(Unknown { index: i, dependencies })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PATH: &str = "test/modelDescription.xml";

    fn parse(xml: &str) -> Result<ModelDescription, ImportError> {
        ModelDescription::parse(xml, Path::new(PATH))
    }

    fn wrap(inner: &str) -> String {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{{1}}">
  <CoSimulation modelIdentifier="M"/>
{inner}
</fmiModelDescription>"#
        )
    }

    #[test]
    fn defaults_when_attributes_are_missing() {
        let md = parse(&wrap(
            r#"<TypeDefinitions><SimpleType name="T"><Enumeration><Item name="One" value="1"/><Item name="Two" value="2"/></Enumeration></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="a" valueReference="7"><Real/></ScalarVariable>
    <ScalarVariable name="b" valueReference="8" causality="output" variability="discrete" initial="exact"><Integer start="3" min="0" max="9"/></ScalarVariable>
    <ScalarVariable name="c" valueReference="9" causality="parameter" variability="fixed"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="d" valueReference="10" causality="input"><String start="x &amp; y"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="11" causality="parameter" variability="tunable"><Enumeration declaredType="T" start="2"/></ScalarVariable>
  </ModelVariables>"#,
        ))
        .unwrap();
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.model_name, "M");
        assert_eq!(md.guid, "{1}");
        assert_eq!(md.description, None);
        assert_eq!(
            md.co_simulation,
            CoSimulation {
                model_identifier: "M".into(),
                can_handle_variable_communication_step_size: false,
                can_get_and_set_fmu_state: false,
                can_serialize_fmu_state: false,
                can_be_instantiated_only_once_per_process: false,
            }
        );
        assert_eq!(md.default_experiment, None);
        assert!(
            md.log_categories.is_empty() && md.outputs.is_empty() && md.initial_unknowns.is_empty()
        );
        let a = md.variable("a").unwrap();
        assert_eq!(
            (a.value_reference, a.causality, a.variability, a.initial, a.var_type),
            (7, Causality::Local, Variability::Continuous, None, VarType::Real)
        );
        assert_eq!((a.start.as_deref(), a.unit.as_deref(), a.min, a.max), (None, None, None, None));
        let b = md.variable("b").unwrap();
        assert_eq!(
            (b.causality, b.variability, b.initial, b.var_type),
            (Causality::Output, Variability::Discrete, Some(Initial::Exact), VarType::Integer)
        );
        assert_eq!((b.start.as_deref(), b.min, b.max), (Some("3"), Some(0.0), Some(9.0)));
        assert_eq!(md.variable("c").unwrap().var_type, VarType::Boolean);
        assert_eq!(md.variable("d").unwrap().start.as_deref(), Some("x & y"));
        let e = md.variable("e").unwrap();
        assert_eq!(e.var_type, VarType::Integer);
        let t = md.enumeration_of(e).unwrap();
        assert_eq!(
            (t.value_of("Two"), t.name_of(1), t.value_of("Three")),
            (Some(2), Some("One"), None)
        );
        // An Enumeration whose declaredType is not defined is refused.
        assert!(parse(&wrap(r#"<ModelVariables><ScalarVariable name="e" valueReference="1"><Enumeration declaredType="U"/></ScalarVariable></ModelVariables>"#)).is_err());
        // The independent variable is accepted.
        let md = parse(&wrap(r#"<ModelVariables><ScalarVariable name="time" valueReference="0" causality="independent"><Real/></ScalarVariable></ModelVariables>"#)).unwrap();
        assert_eq!(md.variables[0].causality, Causality::Independent);
        assert!(md.variable("zz").is_none());
    }

    #[test]
    fn attributes_experiment_categories_and_model_structure() {
        let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}" description="d" generationTool="x">
  <CoSimulation modelIdentifier="Mid" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" canBeInstantiatedOnlyOncePerProcess="1"/>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit></UnitDefinitions>
  <LogCategories><Category name="logEvents" description="e"/><Category name="logCalls"/></LogCategories>
  <DefaultExperiment startTime="0.5" stopTime="3" stepSize="1e-3"/>
  <ModelVariables>
    <ScalarVariable name="u1" valueReference="0" causality="input"><Real unit="m" start="1.5"/></ScalarVariable>
    <ScalarVariable name="u2" valueReference="1" causality="input"><Real/></ScalarVariable>
    <ScalarVariable name="y_all" valueReference="2" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="y_none" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="y_some" valueReference="4" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="2  1" dependenciesKind="dependent dependent"/>
    </Outputs>
    <InitialUnknowns><Unknown index="3" dependencies="1"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;
        let md = parse(xml).unwrap();
        assert_eq!(md.description.as_deref(), Some("d"));
        assert_eq!(md.co_simulation.model_identifier, "Mid");
        assert!(md.co_simulation.can_handle_variable_communication_step_size);
        assert!(md.co_simulation.can_get_and_set_fmu_state);
        assert!(!md.co_simulation.can_serialize_fmu_state);
        assert!(md.co_simulation.can_be_instantiated_only_once_per_process);
        assert_eq!(
            md.default_experiment,
            Some(DefaultExperiment {
                start_time: Some(0.5),
                stop_time: Some(3.0),
                step_size: Some(1e-3),
                tolerance: None
            })
        );
        assert_eq!(md.log_categories, ["logEvents", "logCalls"]);
        assert_eq!(md.variable("u1").unwrap().unit.as_deref(), Some("m"));
        assert_eq!(
            md.outputs,
            [
                Unknown { index: 3, dependencies: None },
                Unknown { index: 4, dependencies: Some(vec![]) },
                Unknown { index: 5, dependencies: Some(vec![2, 1]) },
            ]
        );
        assert_eq!(md.initial_unknowns, [Unknown { index: 3, dependencies: Some(vec![1]) }]);
        assert!(md.output_dependencies("y_all").is_none());
        assert!(md.output_dependencies("y_none").unwrap().is_empty());
        let names: Vec<_> =
            md.output_dependencies("y_some").unwrap().iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["u2", "u1"]);
        assert!(md.output_dependencies("u1").is_none());
        assert!(md.output_dependencies("nope").is_none());
    }

    fn invalid_message(xml: &str) -> String {
        match parse(xml) {
            Err(ImportError::Invalid { path, message }) => {
                assert_eq!(path, Path::new(PATH));
                message
            }
            other => panic!("expected Invalid, got {other:?}"),
        }
    }

    #[test]
    fn rejects_other_versions_and_no_interface() {
        let m = invalid_message(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="x"><CoSimulation modelIdentifier="M"/></fmiModelDescription>"#,
        );
        assert!(m.contains("fmiVersion=\"3.0\"") && m.contains("only FMI 2.0"), "{m}");
        let m = invalid_message(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="g"></fmiModelDescription>"#,
        );
        assert!(m.contains("neither <CoSimulation> nor <ModelExchange>"), "{m}");
        let m = invalid_message(r#"<fmiModelDescription modelName="M"/>"#);
        assert!(m.contains("no fmiVersion"), "{m}");
        let m = invalid_message(r#"<html/>"#);
        assert!(m.contains("root element is <html>"), "{m}");
    }

    #[test]
    fn rejects_bad_attributes_with_context() {
        let m = invalid_message(&wrap(
            r#"<ModelVariables><ScalarVariable name="a" valueReference="-1"><Real/></ScalarVariable></ModelVariables>"#,
        ));
        assert!(m.contains("variable 'a'") && m.contains("valueReference=\"-1\""), "{m}");
        let m = invalid_message(&wrap(
            r#"<ModelVariables><ScalarVariable name="a" valueReference="1" causality="sideways"><Real/></ScalarVariable></ModelVariables>"#,
        ));
        assert!(m.contains("causality=\"sideways\""), "{m}");
        let m = invalid_message(&wrap(
            r#"<ModelVariables><ScalarVariable name="a" valueReference="1"/></ModelVariables>"#,
        ));
        assert!(m.contains("no type element"), "{m}");
        let m = invalid_message(&wrap(
            r#"<ModelVariables><ScalarVariable name="a" valueReference="1"><Real min="x"/></ScalarVariable></ModelVariables>"#,
        ));
        assert!(m.contains("min=\"x\""), "{m}");
        let m = invalid_message(&wrap(
            r#"<ModelVariables><ScalarVariable name="a" valueReference="1" causality="output"><Real/></ScalarVariable></ModelVariables>
<ModelStructure><Outputs><Unknown index="1" dependencies="2"/></Outputs></ModelStructure>"#,
        ));
        assert!(m.contains("dependency \"2\""), "{m}");
        let m = invalid_message(&wrap(
            r#"<ModelVariables><ScalarVariable name="a" valueReference="1"><Real/></ScalarVariable><ScalarVariable name="a" valueReference="2"><Real/></ScalarVariable></ModelVariables>"#,
        ));
        assert!(m.contains("two variables are named 'a'"), "{m}");
        let m = invalid_message(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="g"><CoSimulation modelIdentifier="../x"/></fmiModelDescription>"#,
        );
        assert!(m.contains("modelIdentifier=\"../x\""), "{m}");
    }

    fn xml_error(xml: &str) -> (usize, usize, String) {
        match parse(xml) {
            Err(ImportError::Xml { line, column, message, .. }) => (line, column, message),
            other => panic!("expected Xml, got {other:?}"),
        }
    }

    #[test]
    fn syntax_errors_have_line_and_column() {
        // A mismatched end tag (the element opened on line 3 is never closed).
        let (line, _, message) = xml_error("<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" guid=\"g\">\n  <CoSimulation modelIdentifier=\"M\">\n</fmiModelDescription>\n");
        assert_eq!(line, 4, "{message}");
        // Unclosed at the end of the document: the innermost, reported where it was opened.
        let (line, column, message) = xml_error("<fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" guid=\"g\">\n  <ModelVariables>");
        assert_eq!((line, column), (2, 3), "{message}");
        assert!(message.contains("<ModelVariables> is not closed"), "{message}");
        // An unterminated tag.
        let (line, column, _) = xml_error("<fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" guid=\"g\">\n  <CoSimulation modelIdentifier=\"M\"");
        assert_eq!((line, column), (2, 3));
        // A bad attribute (no quotes) and an unknown entity.
        let (line, _, _) = xml_error("<fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" guid=\"g\">\n\n<CoSimulation modelIdentifier=M/></fmiModelDescription>");
        assert_eq!(line, 3);
        let (line, _, message) = xml_error("<fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" guid=\"g\">\n<CoSimulation modelIdentifier=\"&bogus;\"/></fmiModelDescription>");
        assert_eq!(line, 2, "{message}");
        // Columns count characters, not bytes.
        assert_eq!(line_column("a\nçé<", 5), (2, 3));
    }

    /// A Model Exchange only description: the interface, the event indicators and the states
    /// with their derivatives (ModelStructure/Derivatives and each derivative's `derivative`).
    #[test]
    fn model_exchange_states_and_event_indicators() {
        let md = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="B" guid="g" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="Ball" completedIntegratorStepNotNeeded="true"/>
  <ModelVariables>
    <ScalarVariable name="h" valueReference="1" causality="output" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="der(h)" valueReference="2"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="3" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="4"><Real derivative="3"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1"/></Outputs>
    <Derivatives><Unknown index="2"/><Unknown index="4"/></Derivatives>
  </ModelStructure>
</fmiModelDescription>"#,
        )
        .unwrap();
        assert!(!md.has_co_simulation);
        assert_eq!(md.co_simulation.model_identifier, "Ball");
        let me = md.model_exchange.as_ref().unwrap();
        assert_eq!(me.model_identifier, "Ball");
        assert!(me.completed_integrator_step_not_needed);
        assert_eq!(md.number_of_event_indicators, 2);
        let states: Vec<_> =
            md.derivatives.iter().map(|d| md.variables[d.index - 1].derivative).collect();
        assert_eq!(states, vec![Some(1), Some(3)]);
        let m = invalid_message(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="B" guid="g"><ModelExchange modelIdentifier="B"/>
  <ModelVariables><ScalarVariable name="x" valueReference="1"><Real/></ScalarVariable></ModelVariables>
  <ModelStructure><Derivatives><Unknown index="1"/></Derivatives></ModelStructure></fmiModelDescription>"#,
        );
        assert!(m.contains("Derivatives lists index 1 ('x')"), "{m}");
        let m = invalid_message(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="B" guid="g" numberOfEventIndicators="-1"><ModelExchange modelIdentifier="B"/></fmiModelDescription>"#,
        );
        assert!(m.contains("numberOfEventIndicators=\"-1\""), "{m}");
    }
}
