//! Initialization and stepping of a [`System`]: the [`Algorithm`] trait (libcosim's seam,
//! `cosim::algorithm`: setup, initialize, do_step) and its two implementations,
//! [`GaussSeidel`] and [`Jacobi`], at a fixed communication step, time kept as integer
//! nanoseconds so communication points never drift. A program's own algorithm implements the
//! trait and is handed to [`crate::run_loop::run`] the same way.

use crate::error::RunError;
use crate::import::{FmiError, Status};
use crate::system::{Instance, System};

/// A co-simulation algorithm: how the instances of a [`System`] are initialized and stepped,
/// and how values move on the bus between them.
pub trait Algorithm {
    /// Once, with the built system, before initialization: what the algorithm needs to know of
    /// it (an order of the instances, buffers).
    fn setup(&mut self, system: &System) -> Result<(), RunError>;

    /// Initialization mode through fmi2ExitInitializationMode for every instance; returns how
    /// many passes the initial values took. By default the fixed point of [`initialize`] in
    /// the system's Gauss–Seidel order.
    fn initialize(&mut self, system: &mut System, max_passes: u32) -> Result<u32, RunError> {
        let order = system.gauss_seidel_order();
        initialize(system, &order, max_passes)
    }

    /// One communication step from `t_ns` by `h_ns` (nanoseconds; [`seconds`] converts).
    fn do_step(
        &mut self,
        system: &mut System,
        t_ns: i64,
        h_ns: i64,
    ) -> Result<StepOutcome, RunError>;
}

/// What a step of the instances in order gives.
type Stepped = Result<StepOutcome, RunError>;

/// Sequential: each FMU steps with the outputs its predecessors produced this step, in the
/// system's Gauss–Seidel order.
#[derive(Debug, Clone, Default)]
pub struct GaussSeidel {
    order: Order,
}

/// One Gauss–Seidel step at `t` by `h` (seconds) through the instances in `order`.
fn gauss_seidel_step(order: &[usize], system: &mut System, t: f64, h: f64) -> Stepped {
    let fail = |e| RunError::Fmi { time: Some(t), error: e };
    for &i in order {
        let inst = &mut system.instances[i];
        inst.write_inputs(&system.bus).map_err(fail)?;
        if let Err(e) = inst.slave.do_step(t, h) {
            return termination(inst, t, e).map(StepOutcome::Terminated);
        }
        inst.read_outputs(&mut system.bus).map_err(fail)?;
    }
    Ok(StepOutcome::Continue)
}

/// Parallel: every FMU steps with the outputs of the previous communication point (called in
/// the Gauss–Seidel order, which does not change the result).
#[derive(Debug, Clone, Default)]
pub struct Jacobi {
    order: Order,
}

/// One Jacobi step at `t` by `h` (seconds): every input written, then every instance stepped,
/// then every output read, each in `order`.
fn jacobi_step(order: &[usize], system: &mut System, t: f64, h: f64) -> Stepped {
    let fail = |e| RunError::Fmi { time: Some(t), error: e };
    for &i in order {
        system.instances[i].write_inputs(&system.bus).map_err(fail)?;
    }
    for &i in order {
        let inst = &mut system.instances[i];
        if let Err(e) = inst.slave.do_step(t, h) {
            return termination(inst, t, e).map(StepOutcome::Terminated);
        }
    }
    for &i in order {
        system.instances[i].read_outputs(&mut system.bus).map_err(fail)?;
    }
    Ok(StepOutcome::Continue)
}

/// The part the library algorithms share: `setup` finds the [`Order`], and `do_step` checks
/// it against the system and hands the step's times in seconds to `$step`, the one thing in
/// which they differ.
macro_rules! ordered_algorithm {
    ($algorithm:ty, $step:path) => {
        impl Algorithm for $algorithm {
            fn setup(&mut self, system: &System) -> Result<(), RunError> {
                self.order = Order::of(system);
                Ok(())
            }

            fn do_step(
                &mut self,
                system: &mut System,
                t_ns: i64,
                h_ns: i64,
            ) -> Result<StepOutcome, RunError> {
                let (order, t, h) = self.order.step(system, t_ns, h_ns)?;
                $step(order, system, t, h)
            }
        }
    };
}

ordered_algorithm!(GaussSeidel, gauss_seidel_step);
ordered_algorithm!(Jacobi, jacobi_step);

/// The order both library algorithms call the instances in: the system's Gauss–Seidel order,
/// found by [`Algorithm::setup`].
#[derive(Debug, Clone, Default)]
struct Order(Vec<usize>);

impl Order {
    fn of(system: &System) -> Order {
        Order(system.gauss_seidel_order())
    }

    /// The order and the step's times in seconds, if the order covers every instance of
    /// `system` (else stepping would silently skip some: an algorithm not set up for it).
    fn step(
        &self,
        system: &System,
        t_ns: i64,
        h_ns: i64,
    ) -> Result<(&[usize], f64, f64), RunError> {
        if self.0.len() != system.instances.len() {
            return Err(RunError::Scenario {
                file: "the co-simulation algorithm".into(),
                message: format!(
                    "set up for {} instances, the system has {}: call Algorithm::setup with \
                     this system first",
                    self.0.len(),
                    system.instances.len()
                ),
            });
        }
        Ok((&self.0, seconds(t_ns), seconds(h_ns)))
    }
}

/// Initialization mode for every instance, then pass outputs to inputs until nothing changes
/// (at most `max_passes`), so that, e.g., the pantograph's static initialization sees the wire
/// at its start position, then fmi2ExitInitializationMode in Gauss–Seidel order.
pub fn initialize(system: &mut System, order: &[usize], max_passes: u32) -> Result<u32, RunError> {
    let fmi = |e| RunError::Fmi { time: None, error: e };
    for inst in &mut system.instances {
        inst.slave.enter_initialization_mode().map_err(fmi)?;
    }
    let mut passes = 0;
    loop {
        let before = system.bus.clone();
        for &i in order {
            let inst = &mut system.instances[i];
            inst.write_inputs(&system.bus).map_err(fmi)?;
            inst.read_outputs(&mut system.bus).map_err(fmi)?;
        }
        passes += 1;
        if system.bus == before || passes >= max_passes.max(1) {
            break;
        }
    }
    for &i in order {
        let inst = &mut system.instances[i];
        inst.write_inputs(&system.bus).map_err(fmi)?;
        inst.slave.exit_initialization_mode().map_err(fmi)?;
        inst.read_outputs(&mut system.bus).map_err(fmi)?;
    }
    Ok(passes)
}

/// Seconds of an integer nanosecond time: the double nearest `ns` × 1 ns (a division, so that
/// e.g. 999_000_000 ns is 0.999, not 0.9990000000000001 as `ns * 1e-9` would give; the CSV's
/// times then print as the communication points they are).
pub fn seconds(ns: i64) -> f64 {
    ns as f64 / 1e9
}

/// What a completed communication step means for the run.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    /// Go on to the next step.
    Continue,
    /// An FMU asks to end the simulation after this step (its reason).
    Terminate { reason: String },
    /// An FMU ended the simulation within this step (fmi2Discard with fmi2Terminated): the
    /// step is not complete; the run ends at its start.
    Terminated(Termination),
}

/// An FMU that ended the simulation: fmi2Discard with fmi2Terminated = true (FMI 2.0 §4.2.3),
/// fmi3DoStep's terminateSimulation (FMI 3.0 §4.2.1), or a Model Exchange FMU's
/// terminateSimulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Termination {
    pub instance: String,
    /// How it ended, in its standard's words ([`AnySlave::termination_cause`]).
    ///
    /// [`AnySlave::termination_cause`]: crate::import::AnySlave::termination_cause
    pub cause: String,
    /// fmi2LastSuccessfulTime: the FMU's outputs are valid at this time.
    pub time: f64,
    /// What the FMU logged during the step.
    pub message: String,
}

impl Termination {
    /// A sentence for summaries and the terminal.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "instance '{}' ended the simulation ({}) at t = {} s",
            self.instance, self.cause, self.time
        );
        if !self.message.is_empty() {
            s.push_str(": ");
            s.push_str(&self.message);
        }
        s
    }
}

/// What an fmi2Discard from `inst`'s fmi2DoStep at `t` means: `Ok` when the FMU asks to end
/// the simulation (fmi2GetBooleanStatus(fmi2Terminated)); then its last successful time
/// (fmi2GetRealStatus(fmi2LastSuccessfulTime), the step's start `t` when the FMU cannot say).
/// A discard without termination (or any other failure) is the error to report: this master
/// does not retry a step with a smaller one.
pub fn termination(inst: &mut Instance, t: f64, error: FmiError) -> Result<Termination, RunError> {
    if error.status != Status::Discard {
        return Err(RunError::Fmi { time: Some(t), error });
    }
    match inst.slave.terminated() {
        Ok(true) => {
            let time =
                inst.slave.last_successful_time().ok().filter(|x| x.is_finite()).unwrap_or(t);
            let message =
                error.messages.iter().map(|m| m.message.as_str()).collect::<Vec<_>>().join("; ");
            let cause = inst.slave.termination_cause();
            Ok(Termination { instance: inst.name.clone(), cause, time, message })
        }
        _ => Err(RunError::Fmi { time: Some(t), error }),
    }
}

/// fmi2Terminate for every instance (errors are reported, the others still terminate).
pub fn terminate(system: &mut System) -> Result<(), RunError> {
    let mut first = None;
    for inst in &mut system.instances {
        if let Err(e) = inst.slave.terminate() {
            first.get_or_insert(RunError::Fmi { time: None, error: e });
        }
    }
    first.map_or(Ok(()), Err)
}
