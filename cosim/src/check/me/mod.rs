//! The Model Exchange checks of `actccs check` (FMI 2.0): the ModelExchange rules of the
//! description ([`rules`]), and the dynamic groups of Co-Simulation ([`crate::check::groups`]:
//! binary, lifecycle, illegal calls in every state of the §3.2.3 state machine, FMU states)
//! run through the Model Exchange driver ([`driver`]), plus the event iteration and a short
//! integration ([`events`]). Their ids start with "me." so that an FMU declaring both
//! interfaces gets both checked in one report.

pub mod driver;
pub mod error_state;
pub mod events;
pub mod rules;
pub mod sections;

use crate::check::groups::{self, Sink};
use crate::check::{Finding, Unpacked};
use crate::import::raw::{RawFmu, RawLoadError};
use crate::import::FmiType;

/// The prefix of the groups ("me:lifecycle") and of the findings ("me.lifecycle.run").
pub const GROUP_PREFIX: &str = "me:";
pub const ID_PREFIX: &str = "me.";

/// Every Model Exchange group, in report order.
pub fn groups() -> Vec<String> {
    let mut g = vec!["binary".to_string(), "lifecycle".into(), "events".into()];
    g.extend(driver::TESTED.iter().map(|s| format!("illegal:{}", s.name())));
    g.push("fmustate".into());
    g.into_iter().map(|g| format!("{GROUP_PREFIX}{g}")).collect()
}

/// The ids a Model Exchange group (`group` without its "me:") reports.
pub fn planned(group: &str) -> Vec<String> {
    let ids = if group == "events" {
        events::IDS.iter().map(|s| s.to_string()).collect()
    } else {
        groups::planned(group)
    };
    ids.into_iter().map(|id| format!("{ID_PREFIX}{id}")).collect()
}

/// The description rules, with their "me." ids.
pub fn description_findings(md: &crate::check::xml::Md) -> Vec<Finding> {
    rules::check(md)
        .into_iter()
        .map(|mut f| {
            f.id = format!("{ID_PREFIX}{}", f.id);
            f
        })
        .collect()
}

/// The library of the ModelExchange modelIdentifier, relative to the FMU's root.
pub fn library_relative(md: &crate::check::xml::Md) -> Option<String> {
    let id = md.model_exchange.as_ref()?.get("modelIdentifier")?;
    let (platform, suffix) = crate::import::fmu::platform();
    Some(format!("binaries/{platform}/{id}{suffix}"))
}

fn load(unpacked: &Unpacked) -> Result<RawFmu, RawLoadError> {
    let relative = library_relative(&unpacked.md)
        .ok_or_else(|| RawLoadError::Load("no ModelExchange modelIdentifier".into()))?;
    RawFmu::load_as(&unpacked.path().join(relative), FmiType::ModelExchange)
}

/// Runs one Model Exchange group (`group` without its "me:").
pub fn run(group: &str, unpacked: &Unpacked, start_values: &[String], sink: &mut Sink<'_>) {
    sink.prefix = ID_PREFIX;
    let library = load(unpacked);
    let target = library.as_ref().map(|raw| {
        let mut t = driver::MeTarget::new(raw, &unpacked.md, unpacked.resource_uri());
        t.base.start_values = start_values.to_vec();
        t
    });
    match (group, target) {
        ("events", Ok(t)) => events::run(&t, sink),
        ("events", Err(e)) => sink.skip_rest(&events::IDS, &format!("the library {e}")),
        (_, target) => {
            let version = library.as_ref().map(|raw| raw.version_and_platform());
            groups::run_with(group, target, version, 35, sink);
        }
    }
    groups::torn_down(library);
}

#[cfg(test)]
mod tests {
    use crate::check::xml::parse;
    use crate::check::Interfaces;
    use crate::import::FmiType;

    fn md(elements: &str) -> crate::check::xml::Md {
        parse(&format!(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{{1}}">{elements}
  <ModelVariables/><ModelStructure/></fmiModelDescription>"#
        ))
        .unwrap()
    }

    #[test]
    fn an_fmu_with_both_interfaces_gets_both_checked_unless_one_is_chosen() {
        let both = md(r#"<CoSimulation modelIdentifier="m"/><ModelExchange modelIdentifier="m"/>"#);
        let groups = Interfaces::of(&both, None).groups(false);
        assert!(groups.contains(&"lifecycle".to_string()), "{groups:?}");
        assert!(groups.contains(&"me:lifecycle".to_string()), "{groups:?}");
        assert!(groups.contains(&"me:illegal:ContinuousTimeMode".to_string()), "{groups:?}");
        assert!(groups.contains(&"illegal:StepComplete".to_string()), "{groups:?}");
        let me = Interfaces::of(&both, Some(FmiType::ModelExchange)).groups(false);
        assert!(me.iter().all(|g| g.starts_with("me:")), "{me:?}");
        let cs = Interfaces::of(&both, Some(FmiType::CoSimulation)).groups(false);
        assert!(cs.iter().all(|g| !g.starts_with("me:")) && !cs.is_empty(), "{cs:?}");
        // A Model-Exchange-only FMU: only the Model Exchange groups.
        let only = md(r#"<ModelExchange modelIdentifier="m"/>"#);
        assert!(Interfaces::of(&only, None).groups(false).iter().all(|g| g.starts_with("me:")));
        // An FMU with neither is checked (and fails) as Co-Simulation.
        let neither = Interfaces::of(&md(""), None);
        assert!(neither.co_simulation && !neither.model_exchange);
        // The planned ids carry the prefix.
        assert_eq!(
            crate::check::groups::planned("me:events"),
            ["me.events.initial", "me.events.integration"]
        );
        assert_eq!(crate::check::groups::planned("me:illegal:EventMode"), ["me.illegal.EventMode"]);
    }
}
