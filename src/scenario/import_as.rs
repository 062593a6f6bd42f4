//! An instance's `fmi_type` and solver keys: which interface its FMU is imported by, and the
//! integrator of a Model Exchange instance (as `actccs simulate --fmi-type --solver --rtol
//! --atol --step` choose them for one FMU):
//!
//! ```toml
//! [instances.pantograph]
//! fmu = "Pantograph.fmu"
//! fmi_type = "model-exchange"   # or "co-simulation"; default: Co-Simulation where declared
//! solver = "bdf"                # bdf, rk4 or euler
//! rtol = 1e-8
//! step = 1e-4                   # the fixed solvers' step
//! ```

use actccs_cosim::import::FmiType;
use actccs_cosim::model_exchange::{SolverKind, SolverOptions};
use actccs_cosim::spec::ImportAs;

use super::InstanceSpec;

/// The instance's import, or what is wrong with its keys (naming the instance).
pub fn import_as(name: &str, i: &InstanceSpec) -> Result<ImportAs, String> {
    let fmi_type = match i.fmi_type.as_deref() {
        None => None,
        Some(t) => Some(FmiType::from_name(t).ok_or_else(|| {
            format!(
                "instances.{name}.fmi_type = \"{t}\": expected \"co-simulation\" or \
                 \"model-exchange\""
            )
        })?),
    };
    let positive = |key: &str, v: Option<f64>| match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            Err(format!("instances.{name}.{key} = {x}: must be positive"))
        }
        _ => Ok(v),
    };
    let (rtol, atol, step) =
        (positive("rtol", i.rtol)?, positive("atol", i.atol)?, positive("step", i.step)?);
    let any_solver_key = i.solver.is_some() || rtol.is_some() || atol.is_some() || step.is_some();
    if any_solver_key && fmi_type == Some(FmiType::CoSimulation) {
        return Err(format!(
            "instances.{name}: solver, rtol, atol and step are for a Model Exchange instance, \
             and fmi_type = \"co-simulation\""
        ));
    }
    let kind = match i.solver.as_deref() {
        None => SolverKind::Bdf,
        Some(s) => SolverKind::from_name(s).ok_or_else(|| {
            format!(
                "instances.{name}.solver = \"{s}\": expected one of {}",
                SolverKind::NAMES.join(", ")
            )
        })?,
    };
    let solver = any_solver_key.then_some(SolverOptions { kind, rtol, atol, step });
    Ok(ImportAs { fmi_type, solver })
}
