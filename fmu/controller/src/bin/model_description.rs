//! Writes the PAIController FMU's modelDescription.xml, documentation and icon (build.rs runs
//! it).

use actccs_model_description::{main_for, About};

const ABOUT: About = About {
    summary: &[
        "The controller of the active pantograph: phase-advance-integrator (PA-I) control of the \
         contact force at its reference F_ref, and position control for planned lowering from \
         the wire and raising back to it (de-wirement and re-wirement) at given positions along \
         the line or on the driver's request. Its output is the actuator force on the \
         pantograph.",
        "The actuator force saturates at F_act_max with anti-windup, and switching between modes \
         is bumpless (the force is continuous).",
    ],
    sources: &[
        "Thesis 5.3 (E5.3.1-E5.3.3): P, PA and PA-I control design; 5.3.5 for the selected PA-I \
         controller.",
        "Thesis 6.2-6.3: planned de-wirement and re-wirement, the driver's trigger.",
        "docs/model.md section 6 (the project's model specification; gains re-derived per E8, \
         E9) and docs/model-notes.md.",
    ],
    assumptions: &[
        "The measured contact force passes a first-order filter of time constant tau_meas.",
        "The error's unit depends on the mode (N in force control, m in position control), so it \
         declares none.",
        "Ti <= 0 drops the integrator (PA control); Kr = 1 with Ti <= 0 gives P control.",
    ],
    // The force reference, at its default, to show how.
    example: &[("F_ref", "110.0")],
};

fn main() -> std::process::ExitCode {
    main_for::<controller::ControllerFmu>(&ABOUT)
}
