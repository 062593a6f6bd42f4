//! modelDescription.xml of an FMI 3.0 FMU, read in full: every variable type (Float32/64,
//! Int8..UInt64, Boolean, String, Binary, Enumeration, Clock), arrays (`<Dimension>`), the
//! ModelStructure, TypeDefinitions, UnitDefinitions, LogCategories, DefaultExperiment and the
//! CoSimulation attributes (FMI 3.0 §2.4). What the importer cannot run (clocks, Model Exchange,
//! scheduled execution) is read here and refused by [`super::support::refusal`], so that
//! `actccs info` can still show such an FMU.
//!
//! Every conversion error names the variable (or element) and the attribute.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use actccs_fmi2_spec::{FmiName, Initial, Variability};

use super::xml_tree::{self, Node};
use crate::import::error::ImportError;
use crate::import::model_description::DefaultExperiment;

/// The variable types of FMI 3.0, one element name each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Fmi3Type {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
    Clock,
}

impl Fmi3Type {
    pub const ALL: [Fmi3Type; 15] = [
        Fmi3Type::Float32,
        Fmi3Type::Float64,
        Fmi3Type::Int8,
        Fmi3Type::UInt8,
        Fmi3Type::Int16,
        Fmi3Type::UInt16,
        Fmi3Type::Int32,
        Fmi3Type::UInt32,
        Fmi3Type::Int64,
        Fmi3Type::UInt64,
        Fmi3Type::Boolean,
        Fmi3Type::String,
        Fmi3Type::Binary,
        Fmi3Type::Enumeration,
        Fmi3Type::Clock,
    ];

    /// The element name in ModelVariables (`Float64`, …).
    pub fn name(self) -> &'static str {
        match self {
            Fmi3Type::Float32 => "Float32",
            Fmi3Type::Float64 => "Float64",
            Fmi3Type::Int8 => "Int8",
            Fmi3Type::UInt8 => "UInt8",
            Fmi3Type::Int16 => "Int16",
            Fmi3Type::UInt16 => "UInt16",
            Fmi3Type::Int32 => "Int32",
            Fmi3Type::UInt32 => "UInt32",
            Fmi3Type::Int64 => "Int64",
            Fmi3Type::UInt64 => "UInt64",
            Fmi3Type::Boolean => "Boolean",
            Fmi3Type::String => "String",
            Fmi3Type::Binary => "Binary",
            Fmi3Type::Enumeration => "Enumeration",
            Fmi3Type::Clock => "Clock",
        }
    }

    /// The type of a ModelVariables element name.
    pub fn of_element(name: &str) -> Option<Fmi3Type> {
        Fmi3Type::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The type of a TypeDefinitions element name (`Float64Type`, …).
    pub fn of_type_definition(name: &str) -> Option<Fmi3Type> {
        name.strip_suffix("Type").and_then(Fmi3Type::of_element)
    }

    pub fn is_float(self) -> bool {
        matches!(self, Fmi3Type::Float32 | Fmi3Type::Float64)
    }

    /// Int8..UInt64 and Enumeration (whose values are Int64).
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            Fmi3Type::Int8
                | Fmi3Type::UInt8
                | Fmi3Type::Int16
                | Fmi3Type::UInt16
                | Fmi3Type::Int32
                | Fmi3Type::UInt32
                | Fmi3Type::Int64
                | Fmi3Type::UInt64
                | Fmi3Type::Enumeration
        )
    }

    /// The inclusive range of an integer type (Enumeration: Int64's).
    pub fn integer_range(self) -> Option<(i128, i128)> {
        Some(match self {
            Fmi3Type::Int8 => (i8::MIN.into(), i8::MAX.into()),
            Fmi3Type::UInt8 => (0, u8::MAX.into()),
            Fmi3Type::Int16 => (i16::MIN.into(), i16::MAX.into()),
            Fmi3Type::UInt16 => (0, u16::MAX.into()),
            Fmi3Type::Int32 => (i32::MIN.into(), i32::MAX.into()),
            Fmi3Type::UInt32 => (0, u32::MAX.into()),
            Fmi3Type::Int64 | Fmi3Type::Enumeration => (i64::MIN.into(), i64::MAX.into()),
            Fmi3Type::UInt64 => (0, u64::MAX.into()),
            _ => return None,
        })
    }
}

/// FMI 3.0 causality (default `local`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality3 {
    Parameter,
    CalculatedParameter,
    StructuralParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality3 {
    pub fn parse(s: &str) -> Option<Causality3> {
        Some(match s {
            "parameter" => Causality3::Parameter,
            "calculatedParameter" => Causality3::CalculatedParameter,
            "structuralParameter" => Causality3::StructuralParameter,
            "input" => Causality3::Input,
            "output" => Causality3::Output,
            "local" => Causality3::Local,
            "independent" => Causality3::Independent,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Causality3::Parameter => "parameter",
            Causality3::CalculatedParameter => "calculatedParameter",
            Causality3::StructuralParameter => "structuralParameter",
            Causality3::Input => "input",
            Causality3::Output => "output",
            Causality3::Local => "local",
            Causality3::Independent => "independent",
        }
    }
}

/// One `<Dimension>` of an array variable: a fixed size, or the value reference of the
/// structural parameter that holds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Fixed(u64),
    Structural(u32),
}

/// One element of ModelVariables.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub var_type: Fmi3Type,
    pub causality: Causality3,
    /// Default `continuous` for Float32/Float64, `discrete` for the others (FMI 3.0 §2.4.7.4).
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub declared_type: Option<String>,
    /// The start values as written: the `start` attribute split at whitespace, or the `value`
    /// of each `<Start>` child (String, Binary). Empty: no start value.
    pub start: Vec<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    /// As written (an Int64/UInt64 bound may not fit an f64 exactly).
    pub min: Option<String>,
    pub max: Option<String>,
    pub nominal: Option<String>,
    /// The value reference of the variable this one is the derivative of.
    pub derivative: Option<u32>,
    /// The value references of the clocks this variable belongs to (a clocked variable).
    pub clocks: Vec<u32>,
    pub intermediate_update: bool,
    pub mime_type: Option<String>,
    pub dimensions: Vec<Dimension>,
    /// `<Alias>` names.
    pub aliases: Vec<String>,
}

/// A TypeDefinitions element.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeDefinition3 {
    pub name: String,
    pub var_type: Fmi3Type,
    pub description: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    pub nominal: Option<String>,
    pub mime_type: Option<String>,
    /// The items of an EnumerationType, in document order.
    pub items: Vec<EnumerationItem3>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationItem3 {
    pub name: String,
    pub value: i64,
    pub description: Option<String>,
}

/// A UnitDefinitions/Unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit3 {
    pub name: String,
    /// The BaseUnit's attributes as written (kg, m, s, A, K, mol, cd, rad, factor, offset).
    pub base_unit: Vec<(String, String)>,
    pub display_units: Vec<DisplayUnit3>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit3 {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
    pub inverse: bool,
}

/// The kinds of ModelStructure elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnknownKind {
    Output,
    ContinuousStateDerivative,
    ClockedState,
    InitialUnknown,
    EventIndicator,
}

impl UnknownKind {
    pub fn parse(s: &str) -> Option<UnknownKind> {
        Some(match s {
            "Output" => UnknownKind::Output,
            "ContinuousStateDerivative" => UnknownKind::ContinuousStateDerivative,
            "ClockedState" => UnknownKind::ClockedState,
            "InitialUnknown" => UnknownKind::InitialUnknown,
            "EventIndicator" => UnknownKind::EventIndicator,
            _ => return None,
        })
    }
}

/// One ModelStructure element: its variable and what it depends on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown3 {
    pub kind: UnknownKind,
    pub value_reference: u32,
    /// Value references; `None` when the attribute is missing (depends on all knowns).
    pub dependencies: Option<Vec<u32>>,
    pub dependencies_kind: Option<Vec<String>>,
}

/// The CoSimulation element's attributes (FMI 3.0 §4.3.1), defaults filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct CoSimulation3 {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivatives: bool,
    pub provides_adjoint_derivatives: bool,
    pub provides_per_element_dependencies: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub fixed_internal_step_size: Option<f64>,
    pub max_output_derivative_order: u32,
    pub recommended_intermediate_input_smoothness: i32,
    pub provides_intermediate_update: bool,
    pub might_return_early_from_do_step: bool,
    pub can_return_early_after_intermediate_update: bool,
    pub has_event_mode: bool,
    pub provides_evaluate_discrete_states: bool,
}

/// The ModelExchange element's attributes the importer uses (FMI 3.0 §3.3.1), defaults
/// filled in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelExchange3 {
    pub model_identifier: String,
    /// needsCompletedIntegratorStep: fmi3CompletedIntegratorStep must be called after every
    /// integrator step (default false, where FMI 2.0's default is the opposite).
    pub needs_completed_integrator_step: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Fmi3ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub instantiation_token: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub copyright: Option<String>,
    pub license: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    pub variable_naming_convention: Option<String>,
    pub co_simulation: Option<CoSimulation3>,
    pub model_exchange: Option<ModelExchange3>,
    /// The modelIdentifier of a ScheduledExecution element, if there is one.
    pub scheduled_execution: Option<String>,
    pub units: Vec<Unit3>,
    pub type_definitions: Vec<TypeDefinition3>,
    /// LogCategories/Category: name and description.
    pub log_categories: Vec<(String, Option<String>)>,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<Variable3>,
    pub model_structure: Vec<Unknown3>,
}

fn invalid(path: &Path, message: impl Into<String>) -> ImportError {
    ImportError::Invalid { path: path.to_path_buf(), message: message.into() }
}

/// Reads the attributes of one element with messages naming it (`what`).
struct Attrs<'a> {
    node: &'a Node,
    what: String,
    path: &'a Path,
}

impl<'a> Attrs<'a> {
    fn error(&self, message: String) -> ImportError {
        invalid(self.path, format!("{} (line {}): {message}", self.what, self.node.line))
    }

    fn text(&self, name: &str) -> Option<String> {
        self.node.attr(name).map(str::to_string)
    }

    fn required(&self, name: &str) -> Result<String, ImportError> {
        self.text(name).ok_or_else(|| self.error(format!("the attribute {name} is missing")))
    }

    fn bool_or(&self, name: &str, default: bool) -> Result<bool, ImportError> {
        match self.node.attr(name).map(str::trim) {
            None => Ok(default),
            Some("true" | "1") => Ok(true),
            Some("false" | "0") => Ok(false),
            Some(other) => Err(self.error(format!("{name}=\"{other}\" is not a boolean"))),
        }
    }

    fn parsed<T: std::str::FromStr>(
        &self,
        name: &str,
        kind: &str,
    ) -> Result<Option<T>, ImportError> {
        self.node
            .attr(name)
            .map(|v| {
                v.trim()
                    .parse::<T>()
                    .map_err(|_| self.error(format!("{name}=\"{v}\" is not {kind}")))
            })
            .transpose()
    }

    fn real(&self, name: &str) -> Result<Option<f64>, ImportError> {
        self.parsed(name, "a number")
    }
}

impl Fmi3ModelDescription {
    /// Parses an FMI 3.0 modelDescription.xml; `path` is only used in messages.
    pub fn parse(xml: &str, path: &Path) -> Result<Fmi3ModelDescription, ImportError> {
        let root = xml_tree::parse(xml).map_err(|e| ImportError::Xml {
            path: path.to_path_buf(),
            line: e.line,
            column: e.column,
            message: e.message,
        })?;
        if root.name != "fmiModelDescription" {
            return Err(invalid(
                path,
                format!("the root element is <{}>, not <fmiModelDescription>", root.name),
            ));
        }
        let a = Attrs { node: &root, what: "<fmiModelDescription>".into(), path };
        let fmi_version = a.required("fmiVersion")?;
        if !fmi_version.starts_with("3.") {
            return Err(a.error(format!("fmiVersion=\"{fmi_version}\" is not FMI 3.0")));
        }
        let type_definitions = read_type_definitions(&root, path)?;
        let variables = read_variables(&root, path, &type_definitions)?;
        let model_structure = read_model_structure(&root, path, &variables)?;
        let md = Fmi3ModelDescription {
            fmi_version,
            model_name: a.required("modelName")?,
            instantiation_token: a.required("instantiationToken")?,
            description: a.text("description"),
            author: a.text("author"),
            version: a.text("version"),
            copyright: a.text("copyright"),
            license: a.text("license"),
            generation_tool: a.text("generationTool"),
            generation_date_and_time: a.text("generationDateAndTime"),
            variable_naming_convention: a.text("variableNamingConvention"),
            co_simulation: root
                .child("CoSimulation")
                .map(|n| read_co_simulation(n, path))
                .transpose()?,
            model_exchange: root
                .child("ModelExchange")
                .map(|n| read_model_exchange(n, path))
                .transpose()?,
            scheduled_execution: interface_identifier(&root, "ScheduledExecution", path)?,
            units: read_units(&root, path)?,
            type_definitions,
            log_categories: root
                .child("LogCategories")
                .map(|c| {
                    c.children_named("Category")
                        .map(|n| {
                            let a = Attrs { node: n, what: "<Category>".into(), path };
                            Ok((a.required("name")?, a.text("description")))
                        })
                        .collect::<Result<Vec<_>, ImportError>>()
                })
                .transpose()?
                .unwrap_or_default(),
            default_experiment: root
                .child("DefaultExperiment")
                .map(|n| {
                    let a = Attrs { node: n, what: "<DefaultExperiment>".into(), path };
                    Ok::<_, ImportError>(DefaultExperiment {
                        start_time: a.real("startTime")?,
                        stop_time: a.real("stopTime")?,
                        step_size: a.real("stepSize")?,
                        tolerance: a.real("tolerance")?,
                    })
                })
                .transpose()?,
            variables,
            model_structure,
        };
        Ok(md)
    }

    pub fn variable(&self, name: &str) -> Option<&Variable3> {
        self.variables.iter().find(|v| v.name == name)
    }

    pub fn variable_by_vr(&self, vr: u32) -> Option<&Variable3> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    pub fn type_definition(&self, name: &str) -> Option<&TypeDefinition3> {
        self.type_definitions.iter().find(|t| t.name == name)
    }

    /// The extent of each dimension of `var` (empty: a scalar): a structural parameter's
    /// start value where the size is one (the importer never enters Configuration Mode, so
    /// the sizes stay those of the start values).
    pub fn shape(&self, var: &Variable3) -> Result<Vec<u64>, String> {
        var.dimensions
            .iter()
            .map(|d| match *d {
                Dimension::Fixed(n) => Ok(n),
                Dimension::Structural(vr) => {
                    let p = self.variable_by_vr(vr).ok_or_else(|| {
                        format!(
                            "{}: <Dimension valueReference=\"{vr}\"> names no variable",
                            var.name
                        )
                    })?;
                    let start = p.start.first().ok_or_else(|| {
                        format!("{}: the size {} has no start value", var.name, p.name)
                    })?;
                    start.trim().parse::<u64>().map_err(|_| {
                        format!(
                            "{}: the size {} = \"{start}\" is not a non-negative integer",
                            var.name, p.name
                        )
                    })
                }
            })
            .collect()
    }
}

fn interface_identifier(
    root: &Node,
    element: &str,
    path: &Path,
) -> Result<Option<String>, ImportError> {
    root.child(element)
        .map(|n| Attrs { node: n, what: format!("<{element}>"), path }.required("modelIdentifier"))
        .transpose()
}

fn read_model_exchange(n: &Node, path: &Path) -> Result<ModelExchange3, ImportError> {
    let a = Attrs { node: n, what: "<ModelExchange>".into(), path };
    Ok(ModelExchange3 {
        model_identifier: a.required("modelIdentifier")?,
        needs_completed_integrator_step: a.bool_or("needsCompletedIntegratorStep", false)?,
        can_be_instantiated_only_once_per_process: a
            .bool_or("canBeInstantiatedOnlyOncePerProcess", false)?,
        can_get_and_set_fmu_state: a.bool_or("canGetAndSetFMUState", false)?,
        can_serialize_fmu_state: a.bool_or("canSerializeFMUState", false)?,
    })
}

fn read_co_simulation(n: &Node, path: &Path) -> Result<CoSimulation3, ImportError> {
    let a = Attrs { node: n, what: "<CoSimulation>".into(), path };
    Ok(CoSimulation3 {
        model_identifier: a.required("modelIdentifier")?,
        needs_execution_tool: a.bool_or("needsExecutionTool", false)?,
        can_be_instantiated_only_once_per_process: a
            .bool_or("canBeInstantiatedOnlyOncePerProcess", false)?,
        can_get_and_set_fmu_state: a.bool_or("canGetAndSetFMUState", false)?,
        can_serialize_fmu_state: a.bool_or("canSerializeFMUState", false)?,
        provides_directional_derivatives: a.bool_or("providesDirectionalDerivatives", false)?,
        provides_adjoint_derivatives: a.bool_or("providesAdjointDerivatives", false)?,
        provides_per_element_dependencies: a.bool_or("providesPerElementDependencies", false)?,
        can_handle_variable_communication_step_size: a
            .bool_or("canHandleVariableCommunicationStepSize", false)?,
        fixed_internal_step_size: a.real("fixedInternalStepSize")?,
        max_output_derivative_order: a
            .parsed("maxOutputDerivativeOrder", "an unsigned integer")?
            .unwrap_or(0),
        recommended_intermediate_input_smoothness: a
            .parsed("recommendedIntermediateInputSmoothness", "an integer")?
            .unwrap_or(0),
        provides_intermediate_update: a.bool_or("providesIntermediateUpdate", false)?,
        might_return_early_from_do_step: a.bool_or("mightReturnEarlyFromDoStep", false)?,
        can_return_early_after_intermediate_update: a
            .bool_or("canReturnEarlyAfterIntermediateUpdate", false)?,
        has_event_mode: a.bool_or("hasEventMode", false)?,
        provides_evaluate_discrete_states: a.bool_or("providesEvaluateDiscreteStates", false)?,
    })
}

fn read_units(root: &Node, path: &Path) -> Result<Vec<Unit3>, ImportError> {
    let Some(defs) = root.child("UnitDefinitions") else { return Ok(Vec::new()) };
    defs.children_named("Unit")
        .map(|u| {
            let a = Attrs { node: u, what: "<Unit>".into(), path };
            let name = a.required("name")?;
            let display_units = u
                .children_named("DisplayUnit")
                .map(|d| {
                    let a = Attrs { node: d, what: format!("unit {name}: <DisplayUnit>"), path };
                    Ok(DisplayUnit3 {
                        name: a.required("name")?,
                        factor: a.real("factor")?.unwrap_or(1.0),
                        offset: a.real("offset")?.unwrap_or(0.0),
                        inverse: a.bool_or("inverse", false)?,
                    })
                })
                .collect::<Result<Vec<_>, ImportError>>()?;
            Ok(Unit3 {
                base_unit: u.child("BaseUnit").map(|b| b.attrs.clone()).unwrap_or_default(),
                name,
                display_units,
            })
        })
        .collect()
}

fn read_type_definitions(root: &Node, path: &Path) -> Result<Vec<TypeDefinition3>, ImportError> {
    let Some(defs) = root.child("TypeDefinitions") else { return Ok(Vec::new()) };
    let mut out: Vec<TypeDefinition3> = Vec::new();
    for n in &defs.children {
        let a = Attrs { node: n, what: format!("TypeDefinitions/<{}>", n.name), path };
        let var_type = Fmi3Type::of_type_definition(&n.name)
            .ok_or_else(|| a.error("not an FMI 3.0 type definition".into()))?;
        let name = a.required("name")?;
        if out.iter().any(|t| t.name == name) {
            return Err(a.error(format!("the type name {name} is defined twice")));
        }
        let items = n
            .children_named("Item")
            .map(|i| {
                let a = Attrs { node: i, what: format!("EnumerationType {name}: <Item>"), path };
                Ok(EnumerationItem3 {
                    name: a.required("name")?,
                    value: a
                        .parsed("value", "an Int64")?
                        .ok_or_else(|| a.error("the attribute value is missing".into()))?,
                    description: a.text("description"),
                })
            })
            .collect::<Result<Vec<_>, ImportError>>()?;
        if var_type == Fmi3Type::Enumeration && items.is_empty() {
            return Err(a.error(format!("EnumerationType {name} has no <Item>")));
        }
        out.push(TypeDefinition3 {
            description: a.text("description"),
            quantity: a.text("quantity"),
            unit: a.text("unit"),
            display_unit: a.text("displayUnit"),
            min: a.text("min"),
            max: a.text("max"),
            nominal: a.text("nominal"),
            mime_type: a.text("mimeType"),
            name,
            var_type,
            items,
        });
    }
    Ok(out)
}

fn vr_list(a: &Attrs<'_>, name: &str) -> Result<Option<Vec<u32>>, ImportError> {
    a.node
        .attr(name)
        .map(|v| {
            v.split_whitespace()
                .map(|t| {
                    t.parse::<u32>().map_err(|_| {
                        a.error(format!("{name}=\"{v}\": \"{t}\" is not a value reference"))
                    })
                })
                .collect()
        })
        .transpose()
}

fn read_variables(
    root: &Node,
    path: &Path,
    types: &[TypeDefinition3],
) -> Result<Vec<Variable3>, ImportError> {
    let Some(list) = root.child("ModelVariables") else {
        return Err(invalid(path, "<fmiModelDescription> has no <ModelVariables>"));
    };
    let mut out: Vec<Variable3> = Vec::new();
    let mut names = HashSet::new();
    let mut vrs = HashMap::new();
    for n in &list.children {
        let var_type = Fmi3Type::of_element(&n.name).ok_or_else(|| {
            invalid(
                path,
                format!(
                    "ModelVariables (line {}): <{}> is not an FMI 3.0 variable type",
                    n.line, n.name
                ),
            )
        })?;
        let name = n.attr("name").unwrap_or("").to_string();
        let a = Attrs { node: n, what: format!("variable '{name}' ({})", n.name), path };
        if name.is_empty() {
            return Err(a.error("the attribute name is missing or empty".into()));
        }
        if !names.insert(name.clone()) {
            return Err(a.error("the name is used by another variable".into()));
        }
        let value_reference: u32 = a
            .parsed("valueReference", "a value reference (UInt32)")?
            .ok_or_else(|| a.error("the attribute valueReference is missing".into()))?;
        if let Some(other) = vrs.insert(value_reference, name.clone()) {
            return Err(a.error(format!("valueReference {value_reference} is also {other}'s")));
        }
        let causality = match n.attr("causality") {
            None => Causality3::Local,
            Some(c) => Causality3::parse(c)
                .ok_or_else(|| a.error(format!("causality=\"{c}\" is not an FMI 3.0 causality")))?,
        };
        let variability = match n.attr("variability") {
            None if var_type.is_float() => Variability::Continuous,
            None => Variability::Discrete,
            Some(v) => Variability::from_name(v).ok_or_else(|| {
                a.error(format!("variability=\"{v}\" is not an FMI 3.0 variability"))
            })?,
        };
        let initial = n
            .attr("initial")
            .map(|i| {
                Initial::from_name(i).ok_or_else(|| {
                    a.error(format!("initial=\"{i}\" is not exact, approx or calculated"))
                })
            })
            .transpose()?;
        let declared_type = a.text("declaredType");
        if let Some(t) = &declared_type {
            let def = types.iter().find(|d| &d.name == t).ok_or_else(|| {
                a.error(format!("declaredType=\"{t}\" is not in TypeDefinitions"))
            })?;
            if def.var_type != var_type {
                return Err(
                    a.error(format!("declaredType=\"{t}\" is a {}Type", def.var_type.name()))
                );
            }
        } else if var_type == Fmi3Type::Enumeration {
            return Err(a.error("an Enumeration needs a declaredType".into()));
        }
        let start = match var_type {
            Fmi3Type::String | Fmi3Type::Binary => n
                .children_named("Start")
                .map(|s| {
                    Attrs { node: s, what: format!("variable '{name}': <Start>"), path }
                        .required("value")
                })
                .collect::<Result<Vec<_>, _>>()?,
            _ => n
                .attr("start")
                .map(|s| s.split_whitespace().map(str::to_string).collect())
                .unwrap_or_default(),
        };
        let dimensions = n
            .children_named("Dimension")
            .map(|d| {
                let a = Attrs { node: d, what: format!("variable '{name}': <Dimension>"), path };
                match (
                    a.parsed::<u64>("start", "an unsigned integer")?,
                    a.parsed::<u32>("valueReference", "a value reference")?,
                ) {
                    (Some(n), None) => Ok(Dimension::Fixed(n)),
                    (None, Some(vr)) => Ok(Dimension::Structural(vr)),
                    _ => Err(a.error("needs exactly one of start and valueReference".into())),
                }
            })
            .collect::<Result<Vec<_>, ImportError>>()?;
        out.push(Variable3 {
            value_reference,
            description: a.text("description"),
            var_type,
            causality,
            variability,
            initial,
            declared_type,
            start,
            quantity: a.text("quantity"),
            unit: a.text("unit"),
            display_unit: a.text("displayUnit"),
            min: a.text("min"),
            max: a.text("max"),
            nominal: a.text("nominal"),
            derivative: a.parsed("derivative", "a value reference")?,
            clocks: vr_list(&a, "clocks")?.unwrap_or_default(),
            intermediate_update: a.bool_or("intermediateUpdate", false)?,
            mime_type: a.text("mimeType"),
            dimensions,
            aliases: n
                .children_named("Alias")
                .filter_map(|x| x.attr("name").map(str::to_string))
                .collect(),
            name,
        });
    }
    // References between variables.
    for v in &out {
        let refers = |vr: u32, what: &str| {
            if vrs.contains_key(&vr) {
                Ok(())
            } else {
                Err(invalid(path, format!("variable '{}': {what} {vr} names no variable", v.name)))
            }
        };
        for d in &v.dimensions {
            if let Dimension::Structural(vr) = d {
                refers(*vr, "<Dimension valueReference>")?;
            }
        }
        if let Some(vr) = v.derivative {
            refers(vr, "derivative")?;
        }
        for &vr in &v.clocks {
            refers(vr, "clocks")?;
        }
    }
    Ok(out)
}

fn read_model_structure(
    root: &Node,
    path: &Path,
    variables: &[Variable3],
) -> Result<Vec<Unknown3>, ImportError> {
    let Some(ms) = root.child("ModelStructure") else { return Ok(Vec::new()) };
    let known: HashSet<u32> = variables.iter().map(|v| v.value_reference).collect();
    ms.children
        .iter()
        .map(|n| {
            let a = Attrs { node: n, what: format!("ModelStructure/<{}>", n.name), path };
            let kind = UnknownKind::parse(&n.name)
                .ok_or_else(|| a.error("not an FMI 3.0 ModelStructure element".into()))?;
            let value_reference: u32 = a
                .parsed("valueReference", "a value reference")?
                .ok_or_else(|| a.error("the attribute valueReference is missing".into()))?;
            let dependencies = vr_list(&a, "dependencies")?;
            for vr in std::iter::once(value_reference).chain(dependencies.iter().flatten().copied())
            {
                if !known.contains(&vr) {
                    return Err(a.error(format!("value reference {vr} names no variable")));
                }
            }
            let dependencies_kind = a
                .text("dependenciesKind")
                .map(|k| k.split_whitespace().map(str::to_string).collect::<Vec<_>>());
            if let (Some(d), Some(k)) = (&dependencies, &dependencies_kind) {
                if d.len() != k.len() {
                    return Err(a.error(format!(
                        "{} dependencies but {} dependenciesKind",
                        d.len(),
                        k.len()
                    )));
                }
            }
            Ok(Unknown3 { kind, value_reference, dependencies, dependencies_kind })
        })
        .collect()
}
