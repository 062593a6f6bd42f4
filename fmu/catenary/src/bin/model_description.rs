//! Writes the Catenary FMU's modelDescription.xml, documentation and icon (build.rs runs it).

use actccs_model_description::{main_for, About};

const ABOUT: About = About {
    summary: &[
        "The overhead contact wire of a trolleybus line as the pantograph head meets it: the \
         sag and the stiffness of the wire at the head's position along the line, the contact \
         force between wire and head, and monitors of contact loss, arcing and de-wirement risk. \
         It is one of the four FMUs of the ACTCCS suite (Catenary, Pantograph, HalfTrolleybus, \
         PAIController); its inputs come from the pantograph and the vehicle.",
        "The wire is massless: out of contact it lies on its free profile. A line may be \
         described span by span, with wire-free gaps (crossroads, planned wireless stretches) \
         and rigid hardware, through the string parameter line (JSON).",
    ],
    sources: &[
        "Thesis (ACTCCS, Loughborough), 3.2.1: single catenary wire, sag E3.2.1 and stiffness \
         E3.2.2; Table 3.2.2 for the defaults.",
        "Thesis 4.2-4.3: the bouncing and hybrid non-linear (unilateral) contact models.",
        "Thesis 4.4.2-4.4.3 and Tables 4.4.1, 4.4.3: gap, arcing and de-wirement risk bands; \
         complex catenary with rigid hardware.",
        "docs/model.md section 3 (the project's model specification) and docs/model-notes.md \
         (where the model departs from the thesis, and why).",
    ],
    assumptions: &[
        "Vertical dynamics only; the wire is massless and inextensible along the line.",
        "contact_model 1 (default): unilateral Kelvin-Voigt contact, no force at a distance and \
         no tension; 0: bilateral contact (the head stays on the wire), as in thesis chapter 3.",
        "The outputs are computed inside fmi2DoStep from the inputs held over that step, so they \
         reach the other FMUs at the next communication point (FMI 2.0 co-simulation).",
        "Monitors are sampled at communication points and only where there is wire.",
    ],
    // The default contact law, set explicitly to show how; the inputs keep their start values.
    example: &[("contact_model", "1")],
};

fn main() -> std::process::ExitCode {
    main_for::<catenary::CatenaryFmu>(&ABOUT)
}
