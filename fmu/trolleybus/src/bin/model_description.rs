//! Writes the HalfTrolleybus FMU's modelDescription.xml, documentation and icon (build.rs runs
//! it).

use actccs_model_description::{main_for, About};

const ABOUT: About = About {
    summary: &[
        "Half of a trolleybus in the vertical plane: front and rear axles on their tyres and a \
         pitching body on the suspension, driven over a road profile (smooth, a step, bumps or a \
         seeded ISO 8608 random road) at the travel speed given as input. It provides the roof \
         motion at the pantograph base and the head's position along the line.",
        "With suspension = false it only travels (the catenary-pantograph study of thesis 3.2): \
         the displacements stay at 0.",
    ],
    sources: &[
        "Thesis 3.3.1 (E3.3.1-E3.3.4, with the typo fixed per docs/model.md E6) and Table 3.3.1: \
         the half passive trolleybus.",
        "Thesis 3.3.2: road disturbances; ISO 8608 for the random road classes.",
        "Thesis 3.4.1 and Table 3.4.1: the half trolleybus with the pantograph on its roof.",
        "docs/model.md section 5 (the project's model specification) and docs/model-notes.md.",
    ],
    assumptions: &[
        "Displacements are measured from static equilibrium (gravity is balanced).",
        "The rear axle sees the front's road delayed by the wheelbase; a step has no rate, so \
         the tyre spring alone takes the jump.",
        "The same seed gives the same random road on every platform.",
    ],
    // The bump road, so the body has something to ride over.
    example: &[("road", "2")],
};

fn main() -> std::process::ExitCode {
    main_for::<trolleybus::TrolleybusFmu>(&ABOUT)
}
