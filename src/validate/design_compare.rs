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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance_params;
    use crate::run::{run as run_scenario, RunOptions};
    use crate::validate::designs::rows;
    use crate::validate::tables::fmt_num;

    /// The printed table is the comparison's numbers, and those are the runs' and the sizing's:
    /// validate's quick S6 runs (10 s) through the FMUs in target/fmu, at validate's test
    /// frequencies.
    #[test]
    fn the_printed_designs_are_the_runs_numbers() {
        let dir = tempfile::tempdir().unwrap();
        let (cmp, text) = run_with(&[], true, &designs::excitation(), dir.path()).unwrap();
        // Every printed row, in order, is [`rows`] of the comparison formatted.
        let printed: Vec<Vec<String>> = text
            .lines()
            .skip(2)
            .take_while(|l| l.starts_with('|'))
            .map(|l| l.split('|').map(|c| c.trim().to_string()).filter(|c| !c.is_empty()).collect())
            .collect();
        let expected = rows(&cmp);
        assert_eq!(printed.len(), expected.len(), "{text}");
        for (cells, (label, values)) in printed.iter().zip(&expected) {
            assert_eq!(&cells[0], label);
            let want: Vec<String> =
                values.iter().map(|v| v.map_or_else(|| "–".to_string(), fmt_num)).collect();
            assert_eq!(&cells[1..], &want[..], "{label}");
        }
        // Today's gains are the scenario's (examples/active_v20.toml through the controller
        // FMU's parameters), the sized K_f the bisection's.
        let qs = s6_spec(runs::S6_ACTIVE_V20, true, &[]).unwrap();
        let loaded = embedded(qs.text, qs.file, &qs.sets).unwrap();
        let c = instance_params::controller(&loaded).unwrap();
        let (today, sized) = (&cmp.designs[0], &cmp.designs[1]);
        let g = today.gains;
        assert_eq!((g.k, g.kr, g.tl, g.ti), (c.k_f, c.kr_f, c.tl_f, c.ti_f));
        assert_eq!(sized.gains.k, cmp.sizing.k_f);
        assert!(sized.gains.k < g.k, "today's gains saturate 575 N: {:?}", cmp.sizing);
        assert_eq!((sized.key, sized.actuator), ("sized", 1));
        // The sized design's run on the quasi-static wire is the sizing's own run at that K_f:
        // two code paths, the same saturation share, within the 1 % limit.
        assert_eq!(sized.wires[0].outcome.saturated_pct, cmp.sizing.saturated_pct);
        assert!(cmp.sizing.saturated_pct <= 1.0);
        // Today's quasi-static run is S6's run: its F_act range and σ.
        let options = RunOptions {
            out_dir: dir.path().join("plain"),
            quiet: true,
            plots: false,
            fmus: None,
            record_all: false,
        };
        let plain = run_scenario(&loaded, &options).unwrap().summary;
        let o = &today.wires[0].outcome;
        assert_eq!((o.f_act, o.std), ((plain.F_act_min, plain.F_act_max), plain.F_contact_std));
        // With Table 6.4.2's actuator the sized runs stay within ±575 N.
        for w in &sized.wires {
            let (lo, hi) = (w.outcome.f_act.0.unwrap(), w.outcome.f_act.1.unwrap());
            assert!(lo >= -575.0 - 1e-6 && hi <= 575.0 + 1e-6, "{}: {lo}…{hi}", w.label);
        }
        // The verdicts follow the measured margins: PM < 60° (or none measured) is NOT MET.
        for d in &cmp.designs {
            for w in &d.wires {
                let line = format!("{}, {} wire: ", d.name, w.label);
                let verdict = text.lines().find(|l| l.starts_with(&line)).unwrap();
                let low = w.margins.phase_margin_deg.is_none_or(|pm| pm < 60.0);
                assert_eq!(verdict.contains("NOT MET"), low || !w.meets(), "{verdict}");
            }
        }
    }
}
