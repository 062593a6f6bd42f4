//! The integration of one Model Exchange instance, as FMPy's `simulateME` does it:
//!
//! - the event iteration to a fixed point (fmi2NewDiscreteStates until no
//!   newDiscreteStatesNeeded) after initialization and at every event, then
//!   fmi2EnterContinuousTimeMode and a fresh start of the solver from the states it left;
//! - state events: after every solver step the event indicators are evaluated at the step's
//!   end, and one that changed sign (from < 0 to >= 0 or from > 0 to <= 0, FMPy's test) makes
//!   the importer bisect the step on the solver's dense output to the first time the sign has
//!   changed ([`ROOT_TOLERANCE`]), where the FMU is left for the event;
//! - time events: no step passes nextEventTime; reaching it is an event;
//! - step events: fmi2CompletedIntegratorStep's enterEventMode after a step;
//! - terminateSimulation from either ends the run at that time.
//!
//! It asks the FMU only through [`ModelExchangeInstance`]: the FMI 2.0 [`Slave`] implements
//! it (`crate::model_exchange::functions`), the FMI 3.0 [`crate::import::fmi3::Slave3`] too
//! (`crate::import::fmi3::slave::model_exchange`): their calls differ in name and in how the
//! event iteration's flags come back, not in what the integrator needs of them.

use std::cell::RefCell;

use crate::import::{FmiError, ModelDescription, Slave, Status};

use super::functions::{EventInfo, StepCompletion};

use super::solver::{with_stepper, SolverKind, SolverOptions, Stepper};

/// A state event is placed within this relative time (of max(1, |t|)) of the indicator's
/// zero crossing, at the end after the crossing (as CVode's root finding does).
pub const ROOT_TOLERANCE: f64 = 1e-13;

/// Two times closer than this relative distance are the same point (FMPy's `isclose`, the
/// default of Python's math.isclose).
pub fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// Whether an event indicator changed sign between `before` and `after`.
pub fn crossed(before: &[f64], after: &[f64]) -> bool {
    before.iter().zip(after).any(|(&b, &a)| (b < 0.0 && a >= 0.0) || (b > 0.0 && a <= 0.0))
}

/// Where [`Integrator::integrate`] stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reached {
    /// The end time asked for.
    End,
    /// An event at the integrator's time (state, time or step event): the FMU is there, in
    /// continuous-time mode, with its values before the event; call
    /// [`Integrator::handle_event`].
    Event,
    /// The FMU asked to end the simulation (fmi2CompletedIntegratorStep's terminateSimulation)
    /// at the integrator's time.
    Terminated,
}

/// What the integrator asks of a Model Exchange instance, one FMI call each.
pub trait ModelExchangeInstance {
    fn enter_event_mode(&mut self) -> Result<(), FmiError>;
    fn new_discrete_states(&mut self) -> Result<EventInfo, FmiError>;
    fn enter_continuous_time_mode(&mut self) -> Result<(), FmiError>;
    fn completed_integrator_step(&mut self) -> Result<StepCompletion, FmiError>;
    fn set_time(&mut self, t: f64) -> Result<(), FmiError>;
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), FmiError>;
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), FmiError>;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), FmiError>;
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), FmiError>;
    fn get_nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> Result<(), FmiError>;
    /// The time the instance is at as far as its log knows (the start time after setup).
    fn log_time(&self) -> Option<f64>;
    /// The importer's refusal of `function` on this instance, with `message` (status Error).
    fn refusal(&self, function: &'static str, message: String) -> FmiError;
    /// The name of this edition's fmiXDoStep (what a co-simulation step of the unit stands for).
    fn do_step_name(&self) -> &'static str;
    /// An error of the integrator's own (not of an FMI call) on this instance.
    fn integrator_error(&self, message: String) -> FmiError {
        let mut e = self.refusal("the Model Exchange integrator", message);
        e.status = Status::Error;
        e
    }
}

/// Output times inside an integration, which the simulation records at.
pub trait Outputs<F: ?Sized = Slave> {
    /// The first output time after `t` (not [`is_close`] to it), if any.
    fn next_after(&self, t: f64) -> Option<f64>;
    /// Records the FMU's values at `t` (the FMU is set to that time and state).
    fn record(&mut self, fmu: &mut F, t: f64) -> Result<(), FmiError>;
}

/// The integrator's state between calls: the FMU's continuous states as the solver last left
/// them, the event indicators there, the next time event.
#[derive(Debug, Clone)]
pub struct Integrator {
    pub options: SolverOptions,
    rtol: f64,
    /// The fixed solvers' step (also the co-simulation step when none is given).
    step: f64,
    completed_integrator_step_needed: bool,
    /// The time the FMU is at.
    pub t: f64,
    x: Vec<f64>,
    nominals: Vec<f64>,
    /// The event indicators at `t`.
    z: Vec<f64>,
    next_time_event: Option<f64>,
    /// The FMU asked to end the simulation.
    pub terminated: bool,
    /// Steps the solver took, and state events located (for reports and tests).
    pub steps: u64,
    pub events: u64,
}

type Fmu<'s, F> = RefCell<&'s mut F>;

impl Integrator {
    /// For an FMU of `md`: its number of states (ModelStructure/Derivatives) and event
    /// indicators, the solver options with their defaults resolved (rtol: the
    /// DefaultExperiment's tolerance, else 1e-5; the fixed step: `default_step`).
    pub fn new(md: &ModelDescription, options: SolverOptions, default_step: f64) -> Integrator {
        let nx = md.derivatives.len();
        let nz = md.number_of_event_indicators;
        let rtol = options
            .rtol
            .or(md.default_experiment.as_ref().and_then(|d| d.tolerance))
            .unwrap_or(1e-5);
        let step = options.step.unwrap_or(default_step);
        let needed =
            md.model_exchange.as_ref().is_none_or(|me| !me.completed_integrator_step_not_needed);
        Integrator {
            options,
            rtol,
            step,
            completed_integrator_step_needed: needed,
            t: 0.0,
            x: vec![0.0; nx],
            nominals: vec![1.0; nx],
            z: vec![0.0; nz],
            next_time_event: None,
            terminated: false,
            steps: 0,
            events: 0,
        }
    }

    /// Sets the solver options (defaults as in [`Integrator::new`]); the state is kept, and
    /// the next integration starts with them.
    pub fn set_options(&mut self, md: &ModelDescription, options: SolverOptions, step: f64) {
        let fresh = Integrator::new(md, options, step);
        (self.options, self.rtol, self.step) = (fresh.options, fresh.rtol, fresh.step);
    }

    /// The event iteration at the FMU's time, from Event Mode (`enter`: call
    /// fmi2EnterEventMode first), then continuous-time mode with the states, nominals and
    /// event indicators read back. Sets [`Integrator::terminated`] if the FMU asks to end (it
    /// then stays in Event Mode).
    pub fn handle_event<F: ModelExchangeInstance + ?Sized>(
        &mut self,
        slave: &mut F,
        enter: bool,
    ) -> Result<(), FmiError> {
        if enter {
            slave.enter_event_mode()?;
        }
        let mut nominals_changed = false;
        loop {
            let info = slave.new_discrete_states()?;
            nominals_changed |= info.nominals_of_continuous_states_changed;
            self.next_time_event = info.next_event_time;
            if info.terminate_simulation {
                self.terminated = true;
                return Ok(());
            }
            if !info.new_discrete_states_needed {
                break;
            }
        }
        slave.enter_continuous_time_mode()?;
        self.refresh(slave, nominals_changed)
    }

    /// After fmi2ExitInitializationMode at `t0` (the FMU is in Event Mode): the initial event
    /// iteration, as [`Integrator::handle_event`].
    pub fn start<F: ModelExchangeInstance + ?Sized>(
        &mut self,
        slave: &mut F,
        t0: f64,
    ) -> Result<(), FmiError> {
        self.t = t0;
        self.handle_event(slave, false)?;
        if !self.x.is_empty() {
            slave.get_nominals_of_continuous_states(&mut self.nominals)?;
            // A nominal of 0 (or not finite) would make the absolute tolerance 0.
            for n in &mut self.nominals {
                if !(n.is_finite() && *n > 0.0) {
                    *n = 1.0;
                }
            }
        }
        Ok(())
    }

    fn refresh<F: ModelExchangeInstance + ?Sized>(
        &mut self,
        slave: &mut F,
        nominals_changed: bool,
    ) -> Result<(), FmiError> {
        if !self.x.is_empty() {
            slave.get_continuous_states(&mut self.x)?;
            if nominals_changed {
                slave.get_nominals_of_continuous_states(&mut self.nominals)?;
            }
        }
        if !self.z.is_empty() {
            slave.get_event_indicators(&mut self.z)?;
        }
        Ok(())
    }

    /// Integrates from [`Integrator::t`] to `t_end` (in continuous-time mode), recording
    /// `outputs` at their times on the way, and stops at the end or at the first event.
    pub fn integrate<F: ModelExchangeInstance + ?Sized>(
        &mut self,
        slave: &mut F,
        t_end: f64,
        outputs: &mut dyn Outputs<F>,
    ) -> Result<Reached, FmiError> {
        if self.terminated {
            return Ok(Reached::Terminated);
        }
        if self.t >= t_end || is_close(self.t, t_end) {
            return Ok(Reached::End);
        }
        // The next time event bounds this integration; one at or before the start (an FMU
        // repeating the current time) is not waited for.
        let time_event = self.next_time_event.filter(|&te| te > self.t && !is_close(te, self.t));
        let stop = match time_event {
            Some(te) if te < t_end || is_close(te, t_end) => te,
            _ => t_end,
        };
        let atol: Vec<f64> = match self.options.atol {
            Some(a) => vec![a; self.x.len()],
            None => self.nominals.iter().map(|n| n * self.rtol).collect(),
        };
        // Without states there is nothing to integrate: one "step" to the stop time, whose
        // indicators are then checked like any step's.
        let (kind, h) = if self.x.is_empty() {
            (SolverKind::Euler, f64::MAX)
        } else {
            (self.options.kind, self.step)
        };
        let failure: RefCell<Option<FmiError>> = RefCell::new(None);
        let fmu: Fmu<'_, F> = RefCell::new(slave);
        let (t0, x0, rtol) = (self.t, self.x.clone(), self.rtol);
        let lands_on_outputs = kind.is_fixed_step();
        let reached = {
            let rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
                let mut s = fmu.borrow_mut();
                let mut evaluate = || -> Result<(), FmiError> {
                    s.set_time(t)?;
                    if !x.is_empty() {
                        s.set_continuous_states(x)?;
                        s.get_derivatives(dx)?;
                    }
                    Ok(())
                };
                if let Err(e) = evaluate() {
                    dx.fill(f64::NAN);
                    failure.borrow_mut().get_or_insert(e);
                }
            };
            let run = |stepper: &mut dyn Stepper| {
                let mut segment = Segment { integrator: self, fmu: &fmu, failure: &failure };
                segment.run(stepper, stop, time_event, lands_on_outputs, outputs)
            };
            with_stepper(kind, &rhs, t0, &x0, h, rtol, &atol, run)
        };
        let slave = fmu.into_inner();
        if let Some(e) = failure.into_inner() {
            return Err(e);
        }
        match reached {
            Ok(result) => result,
            Err(message) => Err(slave.integrator_error(message)),
        }
    }
}

/// One run of the solver between events, with the FMU shared with its right-hand side.
struct Segment<'i, 'f, 's, F: ?Sized> {
    integrator: &'i mut Integrator,
    fmu: &'f Fmu<'s, F>,
    failure: &'f RefCell<Option<FmiError>>,
}

impl<F: ModelExchangeInstance + ?Sized> Segment<'_, '_, '_, F> {
    /// Sets the FMU to `(t, x)` and reads its event indicators into `z`.
    fn indicators_at(&self, t: f64, x: &[f64], z: &mut [f64]) -> Result<(), FmiError> {
        let mut s = self.fmu.borrow_mut();
        s.set_time(t)?;
        if !x.is_empty() {
            s.set_continuous_states(x)?;
        }
        if !z.is_empty() {
            s.get_event_indicators(z)?;
        }
        Ok(())
    }

    fn error(&self, message: String) -> FmiError {
        self.fmu.borrow().integrator_error(message)
    }

    /// The solver's result or, if a right-hand side evaluation failed during it, that failure.
    fn checked<T>(&self, result: Result<T, String>) -> Result<T, FmiError> {
        if let Some(e) = self.failure.borrow_mut().take() {
            return Err(e);
        }
        result.map_err(|m| self.error(m))
    }

    /// Records the outputs in (`from`, `to`] (before `to` only when `to` is an event:
    /// `include_to` false), from the dense output.
    fn record_outputs(
        &self,
        stepper: &dyn Stepper,
        outputs: &mut dyn Outputs<F>,
        from: f64,
        to: f64,
        include_to: bool,
    ) -> Result<bool, FmiError> {
        let mut t = from;
        let mut x = vec![0.0; stepper.x().len()];
        let mut recorded = false;
        while let Some(next) = outputs.next_after(t) {
            let at_end = is_close(next, to);
            if next > to && !at_end || (at_end && !include_to) {
                break;
            }
            let at = if at_end { to } else { next };
            self.checked(stepper.interpolate(at, &mut x))?;
            let mut s = self.fmu.borrow_mut();
            s.set_time(at)?;
            if !x.is_empty() {
                s.set_continuous_states(&x)?;
            }
            outputs.record(&mut **s, at)?;
            recorded = true;
            t = at;
        }
        Ok(recorded)
    }

    /// Bisects (`lo`, `hi`] on the dense output for the first time at which an indicator has
    /// changed sign from `z_lo`; leaves the FMU there and returns that time, state, indicators.
    fn locate(
        &self,
        stepper: &dyn Stepper,
        mut lo: f64,
        mut hi: f64,
        z_lo: &[f64],
    ) -> Result<(f64, Vec<f64>, Vec<f64>), FmiError> {
        let mut x = vec![0.0; stepper.x().len()];
        let mut z = vec![0.0; z_lo.len()];
        for _ in 0..200 {
            if hi - lo <= ROOT_TOLERANCE * hi.abs().max(1.0) {
                break;
            }
            let mid = lo + (hi - lo) / 2.0;
            self.checked(stepper.interpolate(mid, &mut x))?;
            self.indicators_at(mid, &x, &mut z)?;
            if crossed(z_lo, &z) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.checked(stepper.interpolate(hi, &mut x))?;
        self.indicators_at(hi, &x, &mut z)?;
        Ok((hi, x, z))
    }

    fn run(
        &mut self,
        stepper: &mut dyn Stepper,
        stop: f64,
        time_event: Option<f64>,
        lands_on_outputs: bool,
        outputs: &mut dyn Outputs<F>,
    ) -> Result<Reached, FmiError> {
        let mut z_new = vec![0.0; self.integrator.z.len()];
        let mut t = self.integrator.t;
        loop {
            // A fixed-step solver steps onto each output time; the adaptive one steps freely
            // and the outputs come from its dense output.
            let target = match outputs.next_after(t) {
                Some(o) if lands_on_outputs && o < stop && !is_close(o, stop) => o,
                _ => stop,
            };
            let t_prev = t;
            t = self.checked(stepper.step(target))?;
            if is_close(t, stop) {
                t = stop;
            }
            self.integrator.steps += 1;
            let x_new = stepper.x().to_vec();
            self.indicators_at(t, &x_new, &mut z_new)?;
            if crossed(&self.integrator.z, &z_new) {
                let z_lo = self.integrator.z.clone();
                let (te, xe, ze) = self.locate(stepper, t_prev, t, &z_lo)?;
                // Outputs before the event, then the FMU back at the event.
                if self.record_outputs(stepper, outputs, t_prev, te, false)? {
                    self.indicators_at(te, &xe, &mut z_new)?;
                }
                let i = &mut *self.integrator;
                (i.t, i.x, i.z) = (te, xe, ze);
                i.events += 1;
                return Ok(Reached::Event);
            }
            let completion = if self.integrator.completed_integrator_step_needed {
                Some(self.fmu.borrow_mut().completed_integrator_step()?)
            } else {
                None
            };
            let at_stop = t >= stop;
            let step_event = completion.is_some_and(|c| c.enter_event_mode);
            let terminate = completion.is_some_and(|c| c.terminate_simulation);
            let is_event = step_event || terminate || (at_stop && time_event == Some(stop));
            if self.record_outputs(stepper, outputs, t_prev, t, !is_event)? {
                self.indicators_at(t, &x_new, &mut z_new)?;
            }
            let i = &mut *self.integrator;
            i.t = t;
            i.x.copy_from_slice(&x_new);
            i.z.copy_from_slice(&z_new);
            if terminate {
                i.terminated = true;
                return Ok(Reached::Terminated);
            }
            if is_event {
                return Ok(Reached::Event);
            }
            if at_stop {
                return Ok(Reached::End);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_changes_are_fmpys() {
        assert!(crossed(&[-1.0], &[0.0]));
        assert!(crossed(&[1.0], &[0.0]));
        assert!(crossed(&[1.0, 2.0], &[1.0, -2.0]));
        // Leaving zero is no crossing (the indicator sat on it after the last event).
        assert!(!crossed(&[0.0], &[1.0]));
        assert!(!crossed(&[0.0], &[-1.0]));
        assert!(!crossed(&[1.0], &[2.0]));
        assert!(is_close(1.0, 1.0 + 1e-10) && !is_close(1.0, 1.0 + 1e-8));
    }
}
