fn main() -> std::process::ExitCode {
    actccs_model_description::main_for::<catenary::CatenaryFmu>()
}
