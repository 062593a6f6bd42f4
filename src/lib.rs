//! The ACTCCS co-simulation master: imports FMI 2.0 Co-Simulation FMUs, connects them as a
//! scenario says, steps them (Gauss–Seidel or Jacobi), and writes results, statistics and plots.

pub mod algorithm;
pub mod bench;
pub mod check;
pub mod design;
pub mod error;
pub mod fmu_cache;
pub mod import;
pub mod monolithic;
pub mod observer;
pub mod report;
pub mod run;
pub mod scenario;
pub mod ssp;
pub mod studies;
pub mod sweep;
pub mod system;
pub mod validate;
