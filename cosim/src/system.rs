//! The system: FMU instances, their parameters, and the connections between them as a "signal
//! bus" — one flat array per FMI type that every output writes to and every input reads from,
//! so one exchange is a few indexed copies and batched fmi2Get/fmi2Set calls, with no lookups
//! or allocation per step.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use actccs_fmi2_spec::VarType;

use crate::import::{Causality, FmiType};

use crate::error::RunError;
use crate::fmu_cache::FmuCache;
use crate::import::{
    connection_type, AnyFmu, AnySlave, CallLogger, ModelDescription, ScalarVariable, Slave,
};
use crate::spec::{InstanceSpec, StartValue, SystemSpec};

/// Where a value lives on the bus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Signal {
    pub var_type: VarType,
    pub index: usize,
}

/// The current value of every signal.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bus {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    /// String signals: recorded, never connected.
    pub strings: Vec<String>,
}

impl Bus {
    /// A signal's value as f64 (Booleans as 0/1), for observers.
    pub fn value(&self, s: Signal) -> f64 {
        match s.var_type {
            VarType::Real => self.reals[s.index],
            VarType::Integer => f64::from(self.integers[s.index]),
            VarType::Boolean => f64::from(u8::from(self.booleans[s.index])),
            VarType::String => f64::NAN,
        }
    }

    /// A signal's value as a CSV field: numbers as [`Bus::value`] prints them (Booleans 0/1,
    /// the form FMPy and the cross-check CSV use), Strings as their text (the CSV writer quotes).
    pub fn write_field(&self, s: Signal, out: &mut String) {
        use std::fmt::Write as _;
        out.clear();
        match s.var_type {
            VarType::String => out.push_str(&self.strings[s.index]),
            _ => {
                let _ = write!(out, "{}", self.value(s));
            }
        }
    }
}

/// The value references an instance reads or writes in one batched call per type, and the bus
/// slots they map to.
#[derive(Debug, Default)]
struct Transfers {
    real_vrs: Vec<u32>,
    real_slots: Vec<usize>,
    real_buffer: Vec<f64>,
    integer_vrs: Vec<u32>,
    integer_slots: Vec<usize>,
    integer_buffer: Vec<i32>,
    boolean_vrs: Vec<u32>,
    boolean_slots: Vec<usize>,
    boolean_buffer: Vec<bool>,
    string_vrs: Vec<u32>,
    string_slots: Vec<usize>,
}

impl Transfers {
    fn add(&mut self, vr: u32, signal: Signal) {
        match signal.var_type {
            VarType::Real => {
                self.real_vrs.push(vr);
                self.real_slots.push(signal.index);
                self.real_buffer.push(0.0);
            }
            VarType::Integer => {
                self.integer_vrs.push(vr);
                self.integer_slots.push(signal.index);
                self.integer_buffer.push(0);
            }
            VarType::Boolean => {
                self.boolean_vrs.push(vr);
                self.boolean_slots.push(signal.index);
                self.boolean_buffer.push(false);
            }
            VarType::String => {
                self.string_vrs.push(vr);
                self.string_slots.push(signal.index);
            }
        }
    }
}

/// Copies an instance's outputs (and observed variables) to the bus
/// ([`Instance::slave_and_outputs`]).
pub struct OutputReader<'a>(&'a mut Transfers);

/// What [`OutputReader::read`] reads from: an instance of either FMI version ([`AnySlave`]),
/// or the FMI 2.0 [`Slave`] or FMI 3.0 Slave3 a Model Exchange integration holds while it
/// records.
pub trait OutputSource {
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), crate::import::FmiError>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), crate::import::FmiError>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool])
        -> Result<(), crate::import::FmiError>;
    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, crate::import::FmiError>;
}

macro_rules! output_source {
    ($($t:ty),*) => {$(
        impl OutputSource for $t {
            fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), crate::import::FmiError> {
                <$t>::get_real(self, vrs, out)
            }
            fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), crate::import::FmiError> {
                <$t>::get_integer(self, vrs, out)
            }
            fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), crate::import::FmiError> {
                <$t>::get_boolean(self, vrs, out)
            }
            fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, crate::import::FmiError> {
                <$t>::get_string(self, vrs)
            }
        }
    )*};
}
output_source!(Slave, AnySlave, crate::import::fmi3::Slave3);

impl OutputReader<'_> {
    pub fn read(
        &mut self,
        slave: &mut impl OutputSource,
        bus: &mut Bus,
    ) -> Result<(), crate::import::FmiError> {
        let r = &mut *self.0;
        if !r.real_vrs.is_empty() {
            slave.get_real(&r.real_vrs, &mut r.real_buffer)?;
            for (slot, v) in r.real_slots.iter().zip(&r.real_buffer) {
                bus.reals[*slot] = *v;
            }
        }
        if !r.integer_vrs.is_empty() {
            slave.get_integer(&r.integer_vrs, &mut r.integer_buffer)?;
            for (slot, v) in r.integer_slots.iter().zip(&r.integer_buffer) {
                bus.integers[*slot] = *v;
            }
        }
        if !r.boolean_vrs.is_empty() {
            slave.get_boolean(&r.boolean_vrs, &mut r.boolean_buffer)?;
            for (slot, v) in r.boolean_slots.iter().zip(&r.boolean_buffer) {
                bus.booleans[*slot] = *v;
            }
        }
        if !r.string_vrs.is_empty() {
            let values = slave.get_string(&r.string_vrs)?;
            for (slot, v) in r.string_slots.iter().zip(values) {
                bus.strings[*slot] = v;
            }
        }
        Ok(())
    }
}

/// One FMU instance of the system.
pub struct Instance {
    pub name: String,
    pub fmu: Arc<AnyFmu>,
    pub slave: AnySlave,
    /// Outputs (and observed variables) copied to the bus after each step.
    reads: Transfers,
    /// Inputs copied from the bus before each step.
    writes: Transfers,
}

impl Instance {
    pub fn description(&self) -> &ModelDescription {
        self.fmu.description()
    }

    /// Copies this instance's outputs to the bus.
    pub fn read_outputs(&mut self, bus: &mut Bus) -> Result<(), crate::import::FmiError> {
        let (slave, mut outputs) = self.slave_and_outputs();
        outputs.read(slave, bus)
    }

    /// The Slave and the reader of this instance's outputs, apart: a Model Exchange
    /// integration records the outputs from inside the Slave's call.
    pub fn slave_and_outputs(&mut self) -> (&mut AnySlave, OutputReader<'_>) {
        (&mut self.slave, OutputReader(&mut self.reads))
    }

    /// Copies this instance's connected inputs from the bus.
    pub fn write_inputs(&mut self, bus: &Bus) -> Result<(), crate::import::FmiError> {
        let w = &mut self.writes;
        if !w.real_vrs.is_empty() {
            for (v, slot) in w.real_buffer.iter_mut().zip(&w.real_slots) {
                *v = bus.reals[*slot];
            }
            self.slave.set_real(&w.real_vrs, &w.real_buffer)?;
        }
        if !w.integer_vrs.is_empty() {
            for (v, slot) in w.integer_buffer.iter_mut().zip(&w.integer_slots) {
                *v = bus.integers[*slot];
            }
            self.slave.set_integer(&w.integer_vrs, &w.integer_buffer)?;
        }
        if !w.boolean_vrs.is_empty() {
            for (v, slot) in w.boolean_buffer.iter_mut().zip(&w.boolean_slots) {
                *v = bus.booleans[*slot];
            }
            self.slave.set_boolean(&w.boolean_vrs, &w.boolean_buffer)?;
        }
        Ok(())
    }
}

/// A resolved connection, for reports and for the order of Gauss–Seidel.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub from: (usize, String),
    pub to: (usize, String),
    pub signal: Signal,
    /// The source output depends directly on one of its instance's connected inputs.
    pub feedthrough: bool,
}

/// The system ready to initialize.
pub struct System {
    pub instances: Vec<Instance>,
    pub connections: Vec<Connection>,
    /// Every signal by `instance.variable`.
    pub signals: HashMap<String, Signal>,
    pub bus: Bus,
}

fn find_variable<'a>(
    desc: &'a ModelDescription,
    instance: &str,
    name: &str,
    file: &str,
) -> Result<&'a ScalarVariable, RunError> {
    desc.variable(name).ok_or_else(|| RunError::Scenario {
        file: file.to_string(),
        message: format!(
            "instance '{instance}' ({}) has no variable '{name}'",
            desc.co_simulation.model_identifier
        ),
    })
}

/// Converts a start value to the type of `var` and sets it: an Integer is accepted for a Real,
/// an item name or value for an Enumeration, 0/1 for a Boolean.
fn set_start(
    slave: &mut AnySlave,
    instance: &str,
    desc: &ModelDescription,
    var: &ScalarVariable,
    value: &StartValue,
    file: &str,
) -> Result<(), RunError> {
    let mismatch = || RunError::Scenario {
        file: file.to_string(),
        message: format!(
            "{instance}.{} is {}; {value} does not fit",
            var.name,
            var.var_type.name()
        ),
    };
    let vr = [var.value_reference];
    if let (Some(e), StartValue::String(item)) = (desc.enumeration_of(var), value) {
        let names: Vec<&str> = e.items.iter().map(|i| i.name.as_str()).collect();
        let v = e.value_of(item).ok_or_else(|| RunError::Scenario {
            file: file.to_string(),
            message: format!(
                "{instance}.{}: {value} is not an item of Enumeration '{}' ({})",
                var.name,
                e.name,
                names.join(", ")
            ),
        })?;
        return slave.set_integer(&vr, &[v]).map_err(|e| RunError::Fmi { time: None, error: e });
    }
    let result = match (var.var_type, value) {
        (VarType::Real, StartValue::Real(x)) => slave.set_real(&vr, &[*x]),
        (VarType::Real, StartValue::Integer(i)) => slave.set_real(&vr, &[*i as f64]),
        (VarType::Integer, StartValue::Integer(i)) => {
            slave.set_integer(&vr, &[i32::try_from(*i).map_err(|_| mismatch())?])
        }
        (VarType::Boolean, StartValue::Boolean(b)) => slave.set_boolean(&vr, &[*b]),
        (VarType::Boolean, StartValue::Integer(i @ (0 | 1))) => slave.set_boolean(&vr, &[*i == 1]),
        (VarType::String, StartValue::String(text)) => slave.set_string(&vr, &[text.as_str()]),
        _ => return Err(mismatch()),
    };
    result.map_err(|e| RunError::Fmi { time: None, error: e })
}

/// How [`System::build_logging`] makes its instances log.
#[derive(Debug, Clone, Default)]
pub struct Logging {
    /// fmi2Instantiate's loggingOn.
    pub logging_on: bool,
    /// Told of every FMI call after fmi2Instantiate.
    pub calls: Option<CallLogger>,
}

impl System {
    /// Opens the FMUs, instantiates, sets the start values (FMI state Instantiated), and
    /// resolves the connections and observed variables onto the bus.
    pub fn build(spec: &SystemSpec, observed: &[String]) -> Result<System, RunError> {
        System::build_with(spec, observed, None)
    }

    /// [`System::build`], taking the unpacked FMUs from `cache` when given (a sweep's).
    pub fn build_with(
        spec: &SystemSpec,
        observed: &[String],
        cache: Option<&FmuCache>,
    ) -> Result<System, RunError> {
        System::build_logging(spec, observed, cache, &Logging::default())
    }

    /// [`System::build_with`], every instance made with fmi2Instantiate's loggingOn =
    /// `logging.logging_on` (`simulate --debug-logging`, and the retry that shows why an FMU
    /// refused to instantiate) and telling `logging.calls` of each FMI call from the first after
    /// fmi2Instantiate on (`simulate --fmi-logging`).
    pub fn build_logging(
        spec: &SystemSpec,
        observed: &[String],
        cache: Option<&FmuCache>,
        logging: &Logging,
    ) -> Result<System, RunError> {
        let file = spec.file.as_str();
        let mut opened: HashMap<(PathBuf, Option<FmiType>), Arc<AnyFmu>> = HashMap::new();
        let mut instances = Vec::new();
        for InstanceSpec { name, fmu: path, not_found_hint, start_values, import } in
            &spec.instances
        {
            let key = (path.clone(), import.fmi_type);
            let fmu = match opened.get(&key) {
                Some(f) => f.clone(),
                None => {
                    if !path.is_file() {
                        return Err(RunError::Scenario {
                            file: file.to_string(),
                            message: format!(
                                "instance '{name}': FMU {} not found{not_found_hint}",
                                path.display(),
                            ),
                        });
                    }
                    let f = match (import.fmi_type, cache) {
                        // A chosen interface the FMU does not declare names the instance.
                        (Some(t), _) => {
                            AnyFmu::open_as(path, Some(t)).map(Arc::new).map_err(|e| {
                                RunError::Scenario {
                                    file: file.to_string(),
                                    message: format!(
                                        "instance '{name}': fmi_type = \"{}\": {e}",
                                        t.name()
                                    ),
                                }
                            })?
                        }
                        (None, Some(cache)) => cache.open(path).map_err(RunError::Import)?,
                        (None, None) => {
                            AnyFmu::open(path).map(Arc::new).map_err(RunError::Import)?
                        }
                    };
                    opened.insert(key, f.clone());
                    f
                }
            };
            let mut slave = fmu
                .instantiate(name, logging.logging_on)
                .map_err(|e| RunError::Fmi { time: None, error: e })?;
            slave.set_call_logger(logging.calls.clone());
            slave
                .setup_experiment(spec.start_time, Some(spec.stop_time))
                .map_err(|e| RunError::Fmi { time: None, error: e })?;
            if let Some(options) = &import.solver {
                if !slave.is_model_exchange() {
                    return Err(RunError::Scenario {
                        file: file.to_string(),
                        message: format!(
                            "instance '{name}': solver options (solver, rtol, atol, step) are for \
                             a Model Exchange instance, and {} is imported as Co-Simulation (set \
                             fmi_type = \"model-exchange\")",
                            path.display()
                        ),
                    });
                }
                slave
                    .set_solver_options(options.clone(), options.step)
                    .map_err(|e| RunError::Fmi { time: None, error: e })?;
            }
            for (param, value) in start_values {
                let var = find_variable(fmu.description(), name, param, file)?;
                if !matches!(var.causality, Causality::Parameter | Causality::Input) {
                    let why = if var.causality == Causality::Independent {
                        "the independent variable (time comes from the master)".to_string()
                    } else {
                        format!("causality=\"{}\", not a parameter or input", var.causality.name())
                    };
                    return Err(RunError::Scenario {
                        file: file.to_string(),
                        message: format!("{name}.{param} is {why}: it cannot be set"),
                    });
                }
                set_start(&mut slave, name, fmu.description(), var, value, file)?;
            }
            instances.push(Instance {
                name: name.clone(),
                fmu,
                slave,
                reads: Transfers::default(),
                writes: Transfers::default(),
            });
        }

        let index_of = |instances: &[Instance], end: &str| -> Result<(usize, String), RunError> {
            let (inst, var) = end.split_once('.').ok_or_else(|| RunError::Scenario {
                file: file.to_string(),
                message: format!("'{end}' is not instance.variable"),
            })?;
            let i = instances.iter().position(|x| x.name == inst).ok_or_else(|| {
                RunError::Scenario {
                    file: file.to_string(),
                    message: format!("unknown instance '{inst}' in '{end}'"),
                }
            })?;
            Ok((i, var.to_string()))
        };

        let mut bus = Bus::default();
        let mut signals: HashMap<String, Signal> = HashMap::new();
        let new_signal = |bus: &mut Bus, t: VarType| -> Signal {
            let index = match t {
                VarType::Real => {
                    bus.reals.push(0.0);
                    bus.reals.len() - 1
                }
                VarType::Integer => {
                    bus.integers.push(0);
                    bus.integers.len() - 1
                }
                VarType::Boolean => {
                    bus.booleans.push(false);
                    bus.booleans.len() - 1
                }
                VarType::String => {
                    bus.strings.push(String::new());
                    bus.strings.len() - 1
                }
            };
            Signal { var_type: t, index }
        };

        let mut connections = Vec::new();
        let mut connected_inputs: Vec<(usize, String)> = Vec::new();
        for (from, to) in &spec.connections {
            let (fi, fv) = index_of(&instances, from)?;
            let (ti, tv) = index_of(&instances, to)?;
            let fvar =
                find_variable(instances[fi].description(), &instances[fi].name, &fv, file)?.clone();
            let tvar =
                find_variable(instances[ti].description(), &instances[ti].name, &tv, file)?.clone();
            let refuse = |why: String| RunError::Scenario {
                file: file.to_string(),
                message: format!("connection {from} -> {to}: {why}"),
            };
            if fvar.causality != Causality::Output {
                return Err(refuse(format!(
                    "{from} is not an output (causality=\"{}\")",
                    fvar.causality.name()
                )));
            }
            if tvar.causality != Causality::Input {
                return Err(refuse(format!(
                    "{to} is not an input (causality=\"{}\")",
                    tvar.causality.name()
                )));
            }
            // FMI 2.0 and FMI 3.0 ends meet on the FMI 3.0 type names (Real is Float64).
            let (ft, tt) = (connection_type(&fvar), connection_type(&tvar));
            if ft != tt || fvar.var_type != tvar.var_type {
                return Err(refuse(format!(
                    "{from} is {} but {to} is {}: the types do not map onto each other",
                    ft.name(),
                    tt.name()
                )));
            }
            if fvar.var_type == VarType::String {
                return Err(refuse("String signals cannot be connected".into()));
            }
            if connected_inputs.contains(&(ti, tv.clone())) {
                return Err(refuse(format!("{to} is already connected")));
            }
            connected_inputs.push((ti, tv.clone()));
            let signal = match signals.get(from) {
                Some(s) => *s,
                None => {
                    let s = new_signal(&mut bus, fvar.var_type);
                    signals.insert(from.clone(), s);
                    instances[fi].reads.add(fvar.value_reference, s);
                    s
                }
            };
            instances[ti].writes.add(tvar.value_reference, signal);
            connections.push(Connection {
                from: (fi, fv),
                to: (ti, tv),
                signal,
                feedthrough: false,
            });
        }
        // Feedthrough: the source output depends on an input of its instance that is connected.
        for c in &mut connections {
            let desc = instances[c.from.0].description();
            c.feedthrough = match desc.output_dependencies(&c.from.1) {
                None => true,
                Some(deps) => {
                    deps.iter().any(|d| connected_inputs.contains(&(c.from.0, d.name.clone())))
                }
            };
        }
        for name in observed {
            if signals.contains_key(name) {
                continue;
            }
            let (i, v) = index_of(&instances, name)?;
            let var =
                find_variable(instances[i].description(), &instances[i].name, &v, file)?.clone();
            let s = new_signal(&mut bus, var.var_type);
            signals.insert(name.clone(), s);
            instances[i].reads.add(var.value_reference, s);
        }
        Ok(System { instances, connections, signals, bus })
    }

    /// The Gauss–Seidel order: Kahn's topological sort of the connection graph; where a cycle
    /// blocks it, the instance whose outgoing connections carry the least direct feedthrough
    /// goes first (its outputs are states, valid before its inputs are updated). For the actccs
    /// app's trolleybus system (docs/model.md §2) this gives trolleybus → pantograph → catenary
    /// → controller.
    pub fn gauss_seidel_order(&self) -> Vec<usize> {
        let n = self.instances.len();
        let mut done = vec![false; n];
        let mut order = Vec::with_capacity(n);
        let score = |i: usize| -> f64 {
            let out: Vec<_> =
                self.connections.iter().filter(|c| c.from.0 == i && c.to.0 != i).collect();
            if out.is_empty() {
                1.0
            } else {
                out.iter().filter(|c| c.feedthrough).count() as f64 / out.len() as f64
            }
        };
        while order.len() < n {
            let blocked = |i: usize| {
                self.connections.iter().any(|c| c.to.0 == i && c.from.0 != i && !done[c.from.0])
            };
            let ready: Vec<usize> = (0..n).filter(|&i| !done[i] && !blocked(i)).collect();
            let next = if let Some(&i) = ready.first() {
                i
            } else {
                (0..n)
                    .filter(|&i| !done[i])
                    .min_by(|&a, &b| score(a).total_cmp(&score(b)).then(a.cmp(&b)))
                    .expect("an instance is left")
            };
            done[next] = true;
            order.push(next);
        }
        order
    }

    pub fn instance_index(&self, name: &str) -> Option<usize> {
        self.instances.iter().position(|i| i.name == name)
    }
}
