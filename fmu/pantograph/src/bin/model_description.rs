//! Writes the Pantograph FMU's modelDescription.xml, documentation and icon (build.rs runs it).

use actccs_model_description::{main_for, About};

const ABOUT: About = About {
    summary: &[
        "The solo pantograph of the ACTCCS trolleybus: a boom pivoted on the roof, modelled as \
         an equivalent mass on a spring and damper, and a sprung head that touches the wire. It \
         computes the static uplift of the head under the wire, the boom and head motion with an \
         end stop at the highest boom angle, and the force on the roof; an actuator force input \
         makes it the active pantograph of thesis chapter 5.",
        "At the end of initialization it can put itself in static equilibrium under the wire \
         for the inputs it has then (parameter init_static).",
    ],
    sources: &[
        "Thesis 3.2.2-3.2.3: initial position under the preload, the catenary-pantograph model, \
         E3.2.3-E3.2.21; Table 3.2.2 for the defaults.",
        "Thesis 3.4.1 (E3.4.1): the pantograph on the half trolleybus; 5.2.1 (E5.2.1) and Table \
         5.2.1: the actuator term.",
        "docs/model.md section 4 (the project's model specification) and docs/model-notes.md.",
    ],
    assumptions: &[
        "Vertical perturbation about the static position; the boom angle is recomputed at every \
         internal step from the absolute head height.",
        "The actuator's reaction and the pivot's own inertia are neglected in the base force, as \
         the thesis does.",
        "Fixed-step RK4 at solver_step inside fmi2DoStep; a communication step must be a multiple \
         of it for results independent of the master's step.",
    ],
    // On its own no wire is above it (K_wire = 0), so there is no static equilibrium to start in.
    example: &[("init_static", "False")],
};

fn main() -> std::process::ExitCode {
    main_for::<pantograph::PantographFmu>(&ABOUT)
}
