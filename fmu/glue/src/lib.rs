//! What the four FMU crates share between the export layer (actccs-fmi2, which knows no physics)
//! and the physics (actccs-model, which knows no FMI): reading the physics' parameters from an
//! instance's values by their variable names, and the test that the names agree.

#![forbid(unsafe_code)]

use actccs_fmi2::{Causality, Model, Value, Values};
use actccs_model::{Lookup, ModelError, ParamValue};

/// The instance's values by variable name, for the physics crate's `from_lookup` constructors
/// (which hold the one mapping from these names to their fields). A name `M` does not declare
/// is an error naming the FMU.
pub fn lookup<M: Model>(
    values: &Values,
) -> impl FnMut(&str) -> Result<ParamValue, ModelError> + '_ {
    move |name| match values.by_name(M::VARIABLES, name) {
        Some(Value::Real(v)) => Ok(ParamValue::Real(*v)),
        Some(Value::Integer(v)) => Ok(ParamValue::Integer(*v)),
        Some(Value::Boolean(v)) => Ok(ParamValue::Boolean(*v)),
        Some(Value::String(v)) => Ok(ParamValue::String(v.clone())),
        None => {
            Err(ModelError::new(format!("the {} FMU has no variable {name}", M::INFO.identifier)))
        }
    }
}

/// Runs `read` (the FMU's `from_lookup` constructors) on the start values of `M`'s variable
/// table and returns the names it asked for, after checking that each is declared as a
/// parameter. The typed accessors of [`Lookup`] already fail on a missing name or a wrong type;
/// `read` compares what it builds with the physics crate's defaults. For the FMU crates' tests.
pub fn parameters_asked<M: Model>(read: impl FnOnce(&mut dyn Lookup)) -> Vec<String> {
    let values = Values::from_table(M::VARIABLES);
    let mut asked = Vec::new();
    let mut table = lookup::<M>(&values);
    let mut get = |name: &str| {
        asked.push(name.to_string());
        table(name)
    };
    read(&mut get);
    for name in &asked {
        let var = M::VARIABLES.iter().find(|v| v.name == name).expect("lookup found it");
        assert_eq!(
            var.causality,
            Causality::Parameter,
            "{}: {name} is read as a parameter",
            M::INFO.identifier
        );
    }
    asked
}
