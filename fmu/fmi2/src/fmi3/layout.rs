//! FMI 3.0's variables over a table: a row is a scalar variable, and a run of rows declared as
//! an [`Array`] is one array variable whose value reference is its first row's. The other rows
//! of an array have no FMI 3.0 value reference. Its values are passed in row order (FMI 3.0
//! §2.2.6.1: arrays are serialized in row-major order, one dimension here). One variable more
//! than the table has: [`TIME`], the independent variable FMI 3.0 asks for, whose value
//! reference is the table's length. A Model Exchange FMU has its event indicators as variables
//! too (FMI 3.0 declares each `<EventIndicator>` by value reference): Float64 locals after
//! [`TIME`], one per indicator ([`indicator_of`]), which only a Model Exchange instance
//! computes and whose values are [`crate::MeInfo::event_indicators`]'s.

use actccs_fmi_sys::fmi3::fmi3ValueReference;

use crate::api::RowList;
use crate::model::Model;
use crate::variables::{Array, Causality, Start, VarType, Variability, Variable};

/// FMI 3.0's independent variable: the instance's time, read-only (set by
/// fmi3EnterInitializationMode and fmi3DoStep). Not a row of the table, so FMI 2.0 does not
/// have it; its value reference is the table's length.
pub static TIME: Variable = Variable {
    name: "time",
    description: "Simulation time",
    causality: Causality::Independent,
    variability: Variability::Continuous,
    initial: None,
    start: Start::Real(None),
    unit: Some("s"),
    display_unit: None,
    min: None,
    max: None,
    depends_on: &[],
    unit_varies: false,
};

/// The number of event indicators of `M` (0 for a Co-Simulation-only FMU).
pub fn indicator_count<M: Model>() -> usize {
    M::MODEL_EXCHANGE.map_or(0, |me| me.event_indicators)
}

/// Which event indicator (0-based) the FMI 3.0 value reference `vr` of `M` is, if it is one:
/// they follow [`TIME`].
pub fn indicator_of<M: Model>(vr: usize) -> Option<usize> {
    let first = M::VARIABLES.len() + 1;
    (vr >= first && vr < first + indicator_count::<M>()).then(|| vr - first)
}

/// The name of event indicator `k` (0-based): the tables do not name what each detects, so
/// `eventIndicator_<k+1>`, numbered as FMI 2.0 numbers them.
pub fn indicator_name(k: usize) -> String {
    format!("eventIndicator_{}", k + 1)
}

/// The FMI 3.0 extents of an instance of `M` (see [`extents`]): a Model Exchange instance has
/// its event indicators after [`TIME`], 1 each; a Co-Simulation instance does not compute
/// them, so their references do not resolve there.
pub fn instance_extents<M: Model>(model_exchange: bool) -> Vec<u32> {
    let mut e = extents(M::VARIABLES, M::ARRAYS);
    if model_exchange {
        e.resize(e.len() + indicator_count::<M>(), 1);
    }
    e
}

/// By value reference (= row), how many rows the FMI 3.0 variable of that reference spans: 1
/// for a scalar, the length for an array's first row, 0 for the array's other rows; and 1 for
/// [`TIME`] after them.
pub fn extents(table: &[Variable], arrays: &[Array]) -> Vec<u32> {
    let mut extents = vec![1; table.len() + 1];
    for a in arrays {
        if let Some(first) = table.iter().position(|v| v.name == a.first) {
            let end = (first + a.len).min(table.len());
            extents[first] = (end - first) as u32;
            extents[first + 1..end].iter_mut().for_each(|e| *e = 0);
        }
    }
    extents
}

/// The FMI 3.0 name of a table type: Real is Float64, Integer is Int32.
pub fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The array of `M` that `row` lies inside (not as its first row), for messages.
fn array_around<M: Model>(row: usize) -> Option<&'static Array> {
    M::ARRAYS.iter().find(|a| {
        M::VARIABLES
            .iter()
            .position(|v| v.name == a.first)
            .is_some_and(|first| row > first && row < first + a.len)
    })
}

/// Resolves an FMI 3.0 value reference of a call for variables of type `expected` (None: a
/// type no variable of ours has, such as Int8) to its first row and its number of rows.
pub(crate) fn lookup<M: Model>(
    extents: &[u32],
    vr: fmi3ValueReference,
    expected: Option<VarType>,
    expected_name: &str,
) -> Result<(usize, usize), String> {
    let row = vr as usize;
    if let Some(k) = indicator_of::<M>(row) {
        let name = indicator_name(k);
        return if extents.get(row).is_none() {
            Err(format!(
                "value reference {vr} is {name}, an event indicator, which only a Model \
                 Exchange instance computes"
            ))
        } else if expected != Some(VarType::Real) {
            Err(format!("value reference {vr} is {name} (Float64), not {expected_name}"))
        } else {
            Ok((row, 1))
        };
    }
    let var = if row == M::VARIABLES.len() { Some(&TIME) } else { M::VARIABLES.get(row) };
    let (Some(var), Some(&extent)) = (var, extents.get(row)) else {
        return Err(format!("value reference {vr} does not exist in {}", M::INFO.identifier));
    };
    if extent == 0 {
        let array = array_around::<M>(row).map_or("an array", |a| a.name);
        return Err(format!(
            "value reference {vr} does not exist in {} (it lies inside the array {array})",
            M::INFO.identifier
        ));
    }
    let name = if extent > 1 {
        M::ARRAYS.iter().find(|a| a.first == var.name).map_or(var.name, |a| a.name)
    } else {
        var.name
    };
    if expected != Some(var.var_type()) {
        return Err(format!(
            "value reference {vr} is {name} ({}), not {expected_name}",
            type_name(var.var_type())
        ));
    }
    Ok((row, extent as usize))
}

/// The value references of an FMI 3.0 get or set call, read one at a time from the importer's
/// array (as FMI 2.0's: a wrong nValueReferences costs nothing before the first bad one).
pub(crate) struct References3<'a> {
    vr: *const fmi3ValueReference,
    nvr: usize,
    extents: &'a [u32],
    /// For a setter: [`TIME`] is refused.
    setting: bool,
}

impl<'a> References3<'a> {
    /// # Safety
    /// `vr` must be NULL or point to `nvr` readable value references.
    pub(crate) unsafe fn new(
        vr: *const fmi3ValueReference,
        nvr: usize,
        extents: &'a [u32],
        setting: bool,
    ) -> Option<References3<'a>> {
        (nvr == 0 || !vr.is_null()).then_some(References3 { vr, nvr, extents, setting })
    }

    fn get(&self, i: usize) -> fmi3ValueReference {
        debug_assert!(i < self.nvr);
        // SAFETY: `i < nvr` and `new`'s contract: `vr` points to `nvr` elements.
        unsafe { self.vr.add(i).read_unaligned() }
    }

    /// Checks the references for a type no variable has: Ok only when there are none.
    pub(crate) fn check_absent<M: Model>(&self, type_name: &str) -> Result<(), String> {
        (0..self.nvr)
            .try_for_each(|i| lookup::<M>(self.extents, self.get(i), None, type_name).map(|_| ()))
    }
}

impl RowList for References3<'_> {
    fn check<M: Model>(&self, expected: VarType) -> Result<usize, String> {
        let mut n = 0usize;
        for i in 0..self.nvr {
            // The every-step case first, without the wording of the checks below: a scalar of
            // our table (extent 1, so neither time, an array nor a row inside one) of the type.
            let row = self.get(i) as usize;
            if let (Some(var), Some(1)) = (M::VARIABLES.get(row), self.extents.get(row)) {
                if var.var_type() == expected {
                    n += 1;
                    continue;
                }
            }
            if self.setting && self.get(i) as usize == M::VARIABLES.len() {
                return Err(format!(
                    "value reference {} is time, the independent variable: it is set by \
                     fmi3EnterInitializationMode and fmi3DoStep, not by a setter",
                    self.get(i)
                ));
            }
            if let Some(k) = indicator_of::<M>(row).filter(|_| self.setting) {
                return Err(format!(
                    "value reference {row} is {}, an event indicator: computed by the FMU, \
                     not set",
                    indicator_name(k)
                ));
            }
            let (_, extent) =
                lookup::<M>(self.extents, self.get(i), Some(expected), type_name(expected))?;
            n += extent;
        }
        Ok(n)
    }

    fn rows(&self) -> impl Iterator<Item = usize> + '_ {
        Rows3 { refs: self, next: 0, row: 0, end: 0 }
    }
}

/// The rows of [`References3`], each reference's `extent` rows in turn: `flat_map` over ranges,
/// written out, since a batch of scalars (every exchange of a step) then costs one reference
/// read per row and no nested iterator state.
struct Rows3<'r, 'a> {
    refs: &'r References3<'a>,
    /// The next reference to read.
    next: usize,
    /// The rows of the current reference still to hand out.
    row: usize,
    end: usize,
}

impl Iterator for Rows3<'_, '_> {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        if self.row < self.end {
            self.row += 1;
            return Some(self.row - 1);
        }
        if self.next == self.refs.nvr {
            return None;
        }
        let row = self.refs.get(self.next) as usize;
        self.next += 1;
        self.row = row + 1;
        self.end = row + self.refs.extents[row] as usize;
        Some(row)
    }
}

/// One FMI 3.0 variable of a table: a scalar (one row) or an array (its rows).
#[derive(Debug, Clone, Copy)]
pub struct Variable3 {
    /// The value reference: its first row's index.
    pub value_reference: u32,
    pub name: &'static str,
    pub description: &'static str,
    /// Its rows; the first says its causality, variability, type, unit and bounds.
    pub rows: &'static [Variable],
    /// Whether it is an array (with a `<Dimension>`), even of length 1.
    pub is_array: bool,
}

impl Variable3 {
    /// The row that stands for the whole variable.
    pub fn head(&self) -> &'static Variable {
        &self.rows[0]
    }
}

/// The FMI 3.0 variables of a table, in its order, and [`TIME`] last.
pub fn variables3(table: &'static [Variable], arrays: &'static [Array]) -> Vec<Variable3> {
    let extents = extents(table, arrays);
    let mut variables: Vec<Variable3> = table
        .iter()
        .enumerate()
        .filter(|(i, _)| extents[*i] > 0)
        .map(|(i, v)| {
            let array = arrays.iter().find(|a| a.first == v.name);
            Variable3 {
                value_reference: i as u32,
                name: array.map_or(v.name, |a| a.name),
                description: array.map_or(v.description, |a| a.description),
                rows: &table[i..i + extents[i] as usize],
                is_array: array.is_some(),
            }
        })
        .collect();
    variables.push(Variable3 {
        value_reference: table.len() as u32,
        name: TIME.name,
        description: TIME.description,
        rows: std::slice::from_ref(&TIME),
        is_array: false,
    });
    variables
}
