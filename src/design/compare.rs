//! `actccs design --compare`: the force loop's two designs side by side (docs/model.md E23) —
//! today's gains and the gains sized to Table 6.4.2's 575 N actuator, with the design on the
//! dynamic wire's measured loop if the search finds one — computed by the same
//! [`designs::compare`] as validate's table "E23", on the same S6 runs (20 m/s, PA-I; the
//! quasi-static wire and its dynamic-wire mirror).

use std::path::Path;

use crate::error::RunError;
use crate::studies::embedded;
use crate::validate::designs::{self, Comparison};
use crate::validate::loop_gain::Excitation;
use crate::validate::{dynamic_wire, runs};

/// The S6 run `key` of validate (`quick`: its 10 s runs) with the user's overrides that apply.
fn s6_spec(key: &str, quick: bool, user: &[String]) -> Result<runs::Spec, RunError> {
    let all = runs::specs(quick);
    let mirrors = dynamic_wire::specs(&all);
    let mut spec = all.into_iter().chain(mirrors).find(|s| s.key == key).ok_or_else(|| {
        RunError::Scenario {
            file: "actccs design --compare".into(),
            message: format!("validate has no run {key}"),
        }
    })?;
    spec.sets.extend(runs::applicable(spec.text, spec.file, user)?);
    Ok(spec)
}

/// The comparison at the test frequencies `ex`, runs under `out/runs/`; the printed table.
pub fn run_with(
    user: &[String],
    quick: bool,
    ex: &Excitation,
    out: &Path,
) -> Result<(Comparison, String), RunError> {
    let qs = s6_spec(runs::S6_ACTIVE_V20, quick, user)?;
    let dy = s6_spec("dw_s6_active_v20", quick, user)?;
    let load = |s: &runs::Spec| embedded(s.text, s.file, &s.sets);
    let fail =
        |message: String| RunError::Scenario { file: "actccs design --compare".into(), message };
    let cmp = designs::compare(&load(&qs)?, &load(&dy)?, &designs::sizing_loader(&qs), ex, out)
        .map_err(fail)?;
    let text = designs::side_by_side(&cmp);
    Ok((cmp, text))
}

/// `actccs design --compare`: validate's test frequencies ([`designs::excitation`]); writes
/// `designs.md` (the printed table) into `out`.
pub fn run(user: &[String], quick: bool, out: &Path) -> Result<String, RunError> {
    let (_, text) = run_with(user, quick, &designs::excitation(), out)?;
    std::fs::create_dir_all(out).map_err(|e| RunError::io(out, e))?;
    let md = out.join("designs.md");
    std::fs::write(&md, &text).map_err(|e| RunError::io(&md, e))?;
    Ok(text)
}
