//! A Model Exchange instance in the Error state, provoked by legal means only, as the
//! Co-Simulation driver provokes one (`crate::check::driver::Target::instance_in`): a
//! malformed String parameter refused at fmi2ExitInitializationMode, the Real inputs at their
//! declared bounds refused during a step of the integration, or the Real parameters at their
//! declared bounds refused at fmi2ExitInitializationMode.

use actccs_fmi2_spec::MeState;

use super::driver::{MeInstance, MeTarget};
use crate::check::drive::Driven;
use crate::check::driver::{
    bound_name, choose, chosen_values, declared_bound, succeeded, trace, unchoose, Var,
};

/// The ways tried, in order; `Err` names each (a skip with the reason).
pub fn provoke<'a>(t: &MeTarget<'a>) -> Result<Driven<MeInstance<'a>>, String> {
    let b = &t.base;
    let mut tried = Vec::new();
    let error =
        |inst: MeInstance<'a>, time: f64, how: String| Ok(Driven { instance: inst, time, how });
    // 1. A malformed String parameter.
    for v in b.of_kind("String").filter(|v| v.causality == "parameter") {
        let mut inst = t.instantiate()?;
        choose(&format!("{} = a malformed string", v.name));
        trace("fmi2SetString");
        if succeeded(inst.raw.set_string(&[v.vr], &[b"\x01{[ malformed: ;;"])) {
            t.advance(&mut inst, MeState::InitializationMode)?;
            trace("fmi2ExitInitializationMode");
            if inst.raw.exit_initialization_mode() == 3 {
                let how = format!("malformed {} at fmi2ExitInitializationMode", v.name);
                return error(inst, b.start, how);
            }
        }
        trace("fmi2FreeInstance");
        drop(inst);
        unchoose();
        tried.push(format!("malformed {}", v.name));
    }
    // 2. The Real inputs at a declared bound, then a step of the integration.
    for sign in [1.0, -1.0] {
        let inputs = bounded(b.of_kind("Real").filter(|v| v.causality == "input"), sign);
        if inputs.is_empty() {
            tried.push(format!("no Real input declares a {}", bound_name(sign)));
            continue;
        }
        let mut inst = t.instantiate()?;
        let time = t.advance(&mut inst, MeState::ContinuousTimeMode)?;
        let chosen = chosen_values(&inputs);
        choose(&chosen);
        let vrs: Vec<u32> = inputs.iter().map(|(v, _)| v.vr).collect();
        let values: Vec<f64> = inputs.iter().map(|(_, x)| *x).collect();
        trace("fmi2SetReal");
        if succeeded(inst.raw.set_real(&vrs, &values)) {
            let mut at = time;
            if let Err(e) = t.steps(&mut inst, &mut at, 1) {
                if e.contains("returned fmi2Error") {
                    let how = format!(
                        "the Real inputs at their declared {}: {chosen}, then a step ({e})",
                        bound_name(sign)
                    );
                    return error(inst, time, how);
                }
            }
        }
        trace("fmi2FreeInstance");
        drop(inst);
        unchoose();
        tried.push(format!("inputs at their {} ({chosen})", bound_name(sign)));
    }
    // 3. The Real parameters at a declared bound, then initialization.
    for sign in [1.0, -1.0] {
        let params = bounded(
            b.of_kind("Real").filter(|v| v.causality == "parameter" && v.start.is_some()),
            sign,
        );
        if params.is_empty() {
            tried.push(format!("no Real parameter declares a {}", bound_name(sign)));
            continue;
        }
        let mut inst = t.instantiate()?;
        let chosen = chosen_values(&params);
        choose(&chosen);
        for (v, x) in &params {
            trace("fmi2SetReal");
            inst.raw.set_real(&[v.vr], &[*x]);
        }
        if t.advance(&mut inst, MeState::InitializationMode).is_ok() {
            trace("fmi2ExitInitializationMode");
            if inst.raw.exit_initialization_mode() == 3 {
                let how = format!(
                    "the Real parameters at their declared {}: {chosen}, then \
                     fmi2ExitInitializationMode",
                    bound_name(sign)
                );
                return error(inst, b.start, how);
            }
        }
        trace("fmi2FreeInstance");
        drop(inst);
        unchoose();
        tried.push(format!("parameters at their {} ({chosen})", bound_name(sign)));
    }
    Err(format!(
        "no legal way to provoke fmi2Error found (values inside the declared ranges only; \
         tried: {})",
        if tried.is_empty() { "nothing applicable".into() } else { tried.join(", ") }
    ))
}

/// The variables with a finite declared max (`sign` > 0) or min, at it.
fn bounded<'v>(vars: impl Iterator<Item = &'v Var>, sign: f64) -> Vec<(&'v Var, f64)> {
    vars.filter_map(|v| declared_bound(v, sign).map(|x| (v, x))).collect()
}
