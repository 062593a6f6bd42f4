//! Compiles the importer's printf-style FMI logger callback (src/import/logger.c): stable Rust
//! cannot define a variadic function.
fn main() {
    println!("cargo:rerun-if-changed=src/import/logger.c");
    cc::Build::new().file("src/import/logger.c").compile("actccs_fmi2_logger");
}
