//! The version-neutral view of an FMI 3.0 description: the [`ModelDescription`] the master,
//! `simulate` and the system read for FMI 2.0 too, with every array element a scalar variable
//! of its own.
//!
//! - An array `x` of shape (2, 3) becomes `x[0,0]` … `x[1,2]`, row-major, named as FMPy names
//!   the elements of an array (fmpy.util's plot_result: 0-based indices joined by ',').
//! - Each element gets a value reference of the view: its index in [`NeutralView::elements`],
//!   which says which FMI 3.0 variable (value reference, offset) it is. The FMI 3.0 Slave
//!   translates (see `slave.rs`).
//! - The types map onto the four of the bus: Float64, Float32 → Real; Int8..Int32, UInt8,
//!   UInt16 → Integer; Enumeration → Integer with its items; UInt32, Int64, UInt64 → Real
//!   (exact up to 2^53, refused beyond); Boolean → Boolean; String → String; Binary → String
//!   (hexadecimal). `fmi3_type` keeps the FMI 3.0 type (connections map on it:
//!   [`crate::import::connection_type`]).
//! - structuralParameter becomes calculatedParameter: the importer never enters
//!   Configuration Mode, so it cannot set one.

use actccs_fmi2_spec::{Causality, VarType};

use super::model_description::{
    Causality3, Fmi3ModelDescription, Fmi3Type, UnknownKind, Variable3,
};
use crate::import::model_description::{
    CoSimulation, EnumerationItem, EnumerationType, ModelDescription, ModelExchange,
    ScalarVariable, Unknown,
};

/// Where one variable of the view lives in the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    pub fmi3_type: Fmi3Type,
    /// The FMI 3.0 value reference of the (array) variable.
    pub value_reference: u32,
    /// The element's position in the variable's values (0 for a scalar).
    pub offset: usize,
    /// How many values the variable has (1 for a scalar).
    pub len: usize,
}

/// The view and its elements: `elements[vr]` for the view's value reference `vr`.
#[derive(Debug, Clone, PartialEq)]
pub struct NeutralView {
    pub description: ModelDescription,
    pub elements: Vec<Element>,
}

/// The bus type an FMI 3.0 type is carried as (None: Clock, which is refused).
pub fn bus_type(t: Fmi3Type) -> Option<VarType> {
    Some(match t {
        Fmi3Type::Float32
        | Fmi3Type::Float64
        | Fmi3Type::UInt32
        | Fmi3Type::Int64
        | Fmi3Type::UInt64 => VarType::Real,
        Fmi3Type::Int8
        | Fmi3Type::UInt8
        | Fmi3Type::Int16
        | Fmi3Type::UInt16
        | Fmi3Type::Int32
        | Fmi3Type::Enumeration => VarType::Integer,
        Fmi3Type::Boolean => VarType::Boolean,
        Fmi3Type::String | Fmi3Type::Binary => VarType::String,
        Fmi3Type::Clock => return None,
    })
}

fn causality(c: Causality3) -> Causality {
    match c {
        Causality3::Parameter => Causality::Parameter,
        Causality3::CalculatedParameter | Causality3::StructuralParameter => {
            Causality::CalculatedParameter
        }
        Causality3::Input => Causality::Input,
        Causality3::Output => Causality::Output,
        Causality3::Local => Causality::Local,
        Causality3::Independent => Causality::Independent,
    }
}

/// The names of the elements of a variable of `shape`, as FMPy names them.
pub fn element_names(name: &str, shape: &[u64]) -> Vec<String> {
    if shape.is_empty() {
        return vec![name.to_string()];
    }
    let total: u64 = shape.iter().product();
    (0..total)
        .map(|mut flat| {
            let mut index = vec![0u64; shape.len()];
            for (i, &n) in shape.iter().enumerate().rev() {
                index[i] = flat % n;
                flat /= n;
            }
            let index: Vec<String> = index.iter().map(u64::to_string).collect();
            format!("{name}[{}]", index.join(","))
        })
        .collect()
}

/// The largest element count of one array variable the importer accepts.
pub const MAX_ARRAY_ELEMENTS: u64 = 1 << 20;

impl NeutralView {
    /// The view of `md` (a Clock variable, or an array too large, is an error naming it).
    pub fn of(md: &Fmi3ModelDescription, model_identifier: &str) -> Result<NeutralView, String> {
        let mut variables = Vec::new();
        let mut elements = Vec::new();
        // The view's indices (1-based) of each FMI 3.0 variable's elements.
        let mut indices_of: std::collections::HashMap<u32, Vec<usize>> = Default::default();
        for v in &md.variables {
            let bus = bus_type(v.var_type).ok_or_else(|| {
                format!("variable '{}' is a Clock: clocks are not supported", v.name)
            })?;
            let shape = md.shape(v)?;
            let len: u64 = shape.iter().product();
            if len > MAX_ARRAY_ELEMENTS {
                return Err(format!(
                    "variable '{}' has {len} elements, more than the {MAX_ARRAY_ELEMENTS} this importer accepts",
                    v.name
                ));
            }
            let names = element_names(&v.name, &shape);
            let mine = indices_of.entry(v.value_reference).or_default();
            for (offset, name) in names.into_iter().enumerate() {
                let vr =
                    u32::try_from(elements.len()).map_err(|_| "too many variables".to_string())?;
                elements.push(Element {
                    fmi3_type: v.var_type,
                    value_reference: v.value_reference,
                    offset,
                    len: len as usize,
                });
                variables.push(scalar(md, v, name, vr, bus, offset));
                mine.push(variables.len());
            }
        }
        let unknowns = |kind: UnknownKind| -> Vec<Unknown> {
            md.model_structure
                .iter()
                .filter(|u| u.kind == kind)
                .flat_map(|u| {
                    let dependencies = u.dependencies.as_ref().map(|d| {
                        d.iter().flat_map(|vr| indices_of[vr].iter().copied()).collect::<Vec<_>>()
                    });
                    indices_of[&u.value_reference]
                        .iter()
                        .map(move |&index| Unknown { index, dependencies: dependencies.clone() })
                })
                .collect()
        };
        let enumerations = md
            .type_definitions
            .iter()
            .filter(|t| t.var_type == Fmi3Type::Enumeration)
            .map(|t| {
                let items = t
                    .items
                    .iter()
                    .map(|i| {
                        let value = i32::try_from(i.value).map_err(|_| {
                            format!(
                                "EnumerationType {}: item {} = {} is outside the 32-bit range the master carries",
                                t.name, i.name, i.value
                            )
                        })?;
                        Ok(EnumerationItem { name: i.name.clone(), value })
                    })
                    .collect::<Result<Vec<_>, String>>()?;
                Ok(EnumerationType { name: t.name.clone(), items })
            })
            .collect::<Result<Vec<_>, String>>()?;
        let cs = md.co_simulation.as_ref();
        let description = ModelDescription {
            fmi_version: md.fmi_version.clone(),
            model_name: md.model_name.clone(),
            guid: md.instantiation_token.clone(),
            description: md.description.clone(),
            co_simulation: CoSimulation {
                model_identifier: model_identifier.to_string(),
                can_handle_variable_communication_step_size: cs
                    .is_some_and(|c| c.can_handle_variable_communication_step_size),
                can_get_and_set_fmu_state: cs.is_some_and(|c| c.can_get_and_set_fmu_state),
                can_serialize_fmu_state: cs.is_some_and(|c| c.can_serialize_fmu_state),
                can_be_instantiated_only_once_per_process: cs
                    .is_some_and(|c| c.can_be_instantiated_only_once_per_process),
            },
            // The states are the ContinuousStateDerivative elements' (in their order, each
            // array element one), the event indicators the EventIndicator elements'.
            has_co_simulation: cs.is_some(),
            model_exchange: md.model_exchange.as_ref().map(|me| ModelExchange {
                model_identifier: me.model_identifier.clone(),
                completed_integrator_step_not_needed: !me.needs_completed_integrator_step,
                can_get_and_set_fmu_state: me.can_get_and_set_fmu_state,
                can_serialize_fmu_state: me.can_serialize_fmu_state,
                can_be_instantiated_only_once_per_process: me
                    .can_be_instantiated_only_once_per_process,
            }),
            number_of_event_indicators: unknowns(UnknownKind::EventIndicator).len(),
            derivatives: unknowns(UnknownKind::ContinuousStateDerivative),
            default_experiment: md.default_experiment.clone(),
            enumerations,
            log_categories: md.log_categories.iter().map(|(n, _)| n.clone()).collect(),
            outputs: unknowns(UnknownKind::Output),
            initial_unknowns: unknowns(UnknownKind::InitialUnknown),
            variables,
        };
        Ok(NeutralView { description, elements })
    }
}

/// The view's variable for element `offset` of `v`.
fn scalar(
    md: &Fmi3ModelDescription,
    v: &Variable3,
    name: String,
    vr: u32,
    var_type: VarType,
    offset: usize,
) -> ScalarVariable {
    let declared = v.declared_type.as_deref().and_then(|t| md.type_definition(t));
    let bound = |own: &Option<String>, inherited: Option<&Option<String>>| {
        own.as_ref()
            .or(inherited.and_then(Option::as_ref))
            .and_then(|s| s.trim().parse::<f64>().ok())
    };
    let start = match v.start.len() {
        0 => None,
        1 => Some(v.start[0].clone()),
        _ => v.start.get(offset).cloned(),
    };
    ScalarVariable {
        name,
        value_reference: vr,
        description: v.description.clone(),
        causality: causality(v.causality),
        variability: v.variability,
        initial: v.initial,
        var_type,
        enumeration: (v.var_type == Fmi3Type::Enumeration)
            .then(|| v.declared_type.clone())
            .flatten(),
        start,
        derivative: None,
        unit: v.unit.clone().or_else(|| declared.and_then(|d| d.unit.clone())),
        min: bound(&v.min, declared.map(|d| &d.min)),
        max: bound(&v.max, declared.map(|d| &d.max)),
        fmi3_type: Some(v.var_type),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_are_named_as_fmpy_names_them() {
        assert_eq!(element_names("x", &[]), ["x"]);
        assert_eq!(element_names("x", &[3]), ["x[0]", "x[1]", "x[2]"]);
        assert_eq!(element_names("m", &[2, 2]), ["m[0,0]", "m[0,1]", "m[1,0]", "m[1,1]"]);
        assert!(element_names("e", &[0]).is_empty());
    }

    #[test]
    fn every_type_but_clock_has_a_bus_type() {
        for t in Fmi3Type::ALL {
            assert_eq!(bus_type(t).is_none(), t == Fmi3Type::Clock, "{t:?}");
        }
        assert_eq!(bus_type(Fmi3Type::Float32), Some(VarType::Real));
        assert_eq!(bus_type(Fmi3Type::Int64), Some(VarType::Real));
        assert_eq!(bus_type(Fmi3Type::UInt16), Some(VarType::Integer));
        assert_eq!(bus_type(Fmi3Type::Binary), Some(VarType::String));
    }
}
