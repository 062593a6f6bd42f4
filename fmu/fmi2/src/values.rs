//! The current value of every variable of one instance, indexed by value reference.

use serde::{Deserialize, Serialize};

use crate::variables::{
    BooleanVar, IntegerVar, RealVar, Start, StringVar, VarId, VarType, Variable,
};

/// One variable's value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    fn var_type(&self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
            Value::String(_) => VarType::String,
        }
    }
}

/// All values of an instance. Outputs start at 0 / false / "" until the model computes them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Values {
    values: Vec<Value>,
}

impl Values {
    /// The start values of the table.
    pub fn from_table(table: &[Variable]) -> Values {
        let values = table
            .iter()
            .map(|v| match v.start {
                Start::Real(s) => Value::Real(s.unwrap_or(0.0)),
                Start::Integer(s) => Value::Integer(s.unwrap_or(0)),
                Start::Boolean(s) => Value::Boolean(s.unwrap_or(false)),
                Start::String(s) => Value::String(s.unwrap_or("").to_string()),
            })
            .collect();
        Values { values }
    }

    /// Whether these values fit the table (same length and types): guards deserialized states.
    pub fn matches_table(&self, table: &[Variable]) -> bool {
        self.values.len() == table.len()
            && self.values.iter().zip(table).all(|(value, var)| value.var_type() == var.var_type())
    }

    pub fn get(&self, index: usize) -> Option<&Value> {
        self.values.get(index)
    }

    pub fn get_mut(&mut self, index: usize) -> Option<&mut Value> {
        self.values.get_mut(index)
    }

    /// The value of the variable called `name` in `table` (the table these values were made
    /// from); `None` if the table has no such variable. A linear search: for initialization,
    /// not for the stepping path.
    pub fn by_name(&self, table: &[Variable], name: &str) -> Option<&Value> {
        table.iter().position(|v| v.name == name).and_then(|i| self.values.get(i))
    }

    /// The value of a Real variable. The handle's type says it is one, and the values always
    /// have the table's types (built from it; a decoded state is checked with
    /// [`Values::matches_table`]), so the other arm cannot happen: it would be a bug in this
    /// crate, which the export layer reports as fmi2Fatal.
    #[inline]
    pub fn real(&self, var: RealVar) -> f64 {
        match self.values[var.index()] {
            Value::Real(v) => v,
            ref other => unreachable!("Real variable {} holds {other:?}", var.index()),
        }
    }

    #[inline]
    pub fn integer(&self, var: IntegerVar) -> i32 {
        match self.values[var.index()] {
            Value::Integer(v) => v,
            ref other => unreachable!("Integer variable {} holds {other:?}", var.index()),
        }
    }

    #[inline]
    pub fn boolean(&self, var: BooleanVar) -> bool {
        match self.values[var.index()] {
            Value::Boolean(v) => v,
            ref other => unreachable!("Boolean variable {} holds {other:?}", var.index()),
        }
    }

    pub fn string(&self, var: StringVar) -> &str {
        match &self.values[var.index()] {
            Value::String(v) => v,
            other => unreachable!("String variable {} holds {other:?}", var.index()),
        }
    }

    #[inline]
    pub fn set_real(&mut self, var: RealVar, value: f64) {
        self.values[var.index()] = Value::Real(value);
    }

    #[inline]
    pub fn set_integer(&mut self, var: IntegerVar, value: i32) {
        self.values[var.index()] = Value::Integer(value);
    }

    #[inline]
    pub fn set_boolean(&mut self, var: BooleanVar, value: bool) {
        self.values[var.index()] = Value::Boolean(value);
    }

    pub fn set_string(&mut self, var: StringVar, value: &str) {
        match &mut self.values[var.index()] {
            Value::String(s) => {
                s.clear();
                s.push_str(value);
            }
            other => unreachable!("String variable {} holds {other:?}", var.index()),
        }
    }

    /// The first Real output (by table order) that is not finite, with its value.
    pub fn first_non_finite_output<'t>(
        &self,
        table: &'t [Variable],
    ) -> Option<(&'t Variable, f64)> {
        table.iter().zip(&self.values).find_map(|(var, value)| match value {
            Value::Real(v)
                if !v.is_finite()
                    && var.causality != crate::Causality::Input
                    && var.causality != crate::Causality::Parameter =>
            {
                Some((var, *v))
            }
            _ => None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn by_name_finds_declared_variables_only() {
        let table = [Variable::parameter("m3", 120.0), Variable::integer_parameter("seed", 1)];
        let values = Values::from_table(&table);
        assert_eq!(values.by_name(&table, "m3"), Some(&Value::Real(120.0)));
        assert_eq!(values.by_name(&table, "seed"), Some(&Value::Integer(1)));
        assert_eq!(values.by_name(&table, "m4"), None);
    }
}
