//! A Model Exchange instance as a co-simulation unit: the [`Unit`] an instance made as Model
//! Exchange carries (the FMI 2.0 [`Slave`] and the FMI 3.0 [`Slave3`] alike, through
//! [`ModelExchangeHost`]), so that the master (`actccs run`, [`crate::algorithm`]) steps it
//! like any Co-Simulation FMU. DoStep(t, h) of it is the importer's integration from t to
//! t + h with the inputs held (zero-order hold): an input set while the FMU is in
//! continuous-time mode puts it in Event Mode first, and the next step starts with the event
//! iteration (an input that jumps is an event) and a fresh solver start.

use crate::import::fmi3::Slave3;
use crate::import::{FmiError, ModelDescription, Slave, Status};

use super::integrator::{Integrator, ModelExchangeInstance, Outputs, Reached};
use super::solver::SolverOptions;

/// Where the FMU is in the Model Exchange state machine, as far as the unit needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// Instantiated or Initialization Mode.
    Setup,
    ContinuousTime,
    /// Event Mode entered because an input was set; the event iteration is pending.
    InputEvent,
    /// The FMU asked to end the simulation.
    Terminated,
}

/// The integrator state of one Model Exchange instance.
pub struct Unit {
    description: ModelDescription,
    pub integrator: Integrator,
    mode: Mode,
}

/// No output times: a co-simulation step records nothing inside.
struct NoOutputs;

impl<F: ?Sized> Outputs<F> for NoOutputs {
    fn next_after(&self, _t: f64) -> Option<f64> {
        None
    }
    fn record(&mut self, _slave: &mut F, _t: f64) -> Result<(), FmiError> {
        Ok(())
    }
}

impl Unit {
    /// For an instance of `md` (checked to have the states ModelStructure/Derivatives lists):
    /// BDF with the default tolerances until [`ModelExchangeHost::set_solver_options`].
    pub fn new(md: &ModelDescription) -> Result<Unit, String> {
        if md.model_exchange.is_none() {
            return Err(format!("{} declares no <ModelExchange>", md.model_name));
        }
        let step = md.default_experiment.as_ref().and_then(|d| d.step_size).unwrap_or(1e-3);
        Ok(Unit {
            integrator: Integrator::new(md, SolverOptions::default(), step),
            description: md.clone(),
            mode: Mode::Setup,
        })
    }

    fn initialized<F: ModelExchangeInstance>(&mut self, slave: &mut F) -> Result<(), FmiError> {
        let t0 = slave.log_time().unwrap_or(0.0);
        self.integrator.start(slave, t0)?;
        self.mode =
            if self.integrator.terminated { Mode::Terminated } else { Mode::ContinuousTime };
        Ok(())
    }

    fn before_set<F: ModelExchangeInstance>(&mut self, slave: &mut F) -> Result<(), FmiError> {
        if self.mode == Mode::ContinuousTime {
            slave.enter_event_mode()?;
            self.mode = Mode::InputEvent;
        }
        Ok(())
    }

    /// The event iteration an input change left pending.
    fn settle<F: ModelExchangeInstance>(&mut self, slave: &mut F) -> Result<(), FmiError> {
        if self.mode == Mode::InputEvent {
            self.integrator.handle_event(slave, false)?;
            self.mode =
                if self.integrator.terminated { Mode::Terminated } else { Mode::ContinuousTime };
        }
        Ok(())
    }

    fn do_step<F: ModelExchangeInstance>(
        &mut self,
        slave: &mut F,
        t: f64,
        h: f64,
    ) -> Result<(), FmiError> {
        self.settle(slave)?;
        let i = &mut self.integrator;
        if !super::integrator::is_close(t, i.t) && (t - i.t).abs() > 1e-12 {
            return Err(slave.integrator_error(format!(
                "{} from t = {t}, but the instance is at t = {}",
                slave.do_step_name(),
                i.t
            )));
        }
        let t_end = t + h;
        loop {
            if self.mode == Mode::Terminated {
                return Err(terminated(slave, i.t));
            }
            match i.integrate(slave, t_end, &mut NoOutputs)? {
                Reached::End => return Ok(()),
                Reached::Event => {
                    i.handle_event(slave, true)?;
                    if i.terminated {
                        self.mode = Mode::Terminated;
                    }
                }
                Reached::Terminated => self.mode = Mode::Terminated,
            }
        }
    }
}

/// The Discard a Co-Simulation FMU answers when it ends the simulation within a step.
fn terminated<F: ModelExchangeInstance>(slave: &F, t: f64) -> FmiError {
    let mut e = slave.refusal(
        slave.do_step_name(),
        format!(
            "the Model Exchange FMU asked to end the simulation (terminateSimulation) at t = {t}"
        ),
    );
    e.status = Status::Discard;
    e
}

/// An instance that may carry a [`Unit`] (made as Model Exchange): the importer's Model
/// Exchange calls on it, the same for both FMI editions (on a Co-Simulation instance they
/// refuse, or do nothing where the instance's own call goes on).
pub trait ModelExchangeHost: ModelExchangeInstance + Sized {
    fn model_exchange_unit(&self) -> Option<&Unit>;
    fn take_model_exchange_unit(&mut self) -> Option<Box<Unit>>;
    fn put_model_exchange_unit(&mut self, unit: Box<Unit>);
    fn instance_name(&self) -> &str;

    /// Runs `f` with this instance's unit taken out (so it may call the instance); None for a
    /// Co-Simulation instance.
    fn with_unit<R>(&mut self, f: impl FnOnce(&mut Unit, &mut Self) -> R) -> Option<R> {
        let mut unit = self.take_model_exchange_unit()?;
        let result = f(&mut unit, self);
        self.put_model_exchange_unit(unit);
        Some(result)
    }

    fn not_model_exchange(&self, what: &'static str) -> FmiError {
        self.refusal(
            what,
            format!("instance '{}' is not a Model Exchange instance", self.instance_name()),
        )
    }

    /// Whether this instance is made as Model Exchange (integrated by the importer).
    fn is_model_exchange(&self) -> bool {
        self.model_exchange_unit().is_some()
    }

    /// The solver, its tolerances and fixed step (None: the DefaultExperiment's stepSize, else
    /// 1 ms) for this Model Exchange instance.
    fn set_solver_options(
        &mut self,
        options: SolverOptions,
        step: Option<f64>,
    ) -> Result<(), FmiError> {
        self.with_unit(|u, _| {
            let step = step
                .or(u.description.default_experiment.as_ref().and_then(|d| d.step_size))
                .unwrap_or(1e-3);
            u.integrator.set_options(&u.description, options, step);
        })
        .ok_or_else(|| self.not_model_exchange("set_solver_options"))
    }

    /// The integrator's state (time, counts) of this Model Exchange instance.
    fn integrator(&self) -> Option<&Integrator> {
        self.model_exchange_unit().map(|u| &u.integrator)
    }

    /// Integrates to `t_end`, recording `outputs` on the way; stops at the first event
    /// ([`Reached::Event`]: then call [`ModelExchangeHost::handle_event`]).
    fn integrate(
        &mut self,
        t_end: f64,
        outputs: &mut dyn Outputs<Self>,
    ) -> Result<Reached, FmiError> {
        self.with_unit(|u, s| {
            u.settle(s)?;
            let reached = u.integrator.integrate(s, t_end, outputs)?;
            if reached == Reached::Terminated {
                u.mode = Mode::Terminated;
            }
            Ok(reached)
        })
        .unwrap_or_else(|| Err(self.not_model_exchange("integrate")))
    }

    /// The event iteration at the integrator's time (EnterEventMode first, unless an input set
    /// since the integration did); whether the simulation goes on (false: the FMU asked to
    /// end it).
    fn handle_event(&mut self) -> Result<bool, FmiError> {
        self.with_unit(|u, s| {
            u.integrator.handle_event(s, u.mode != Mode::InputEvent)?;
            u.mode = Mode::ContinuousTime;
            if u.integrator.terminated {
                u.mode = Mode::Terminated;
            }
            Ok(!u.integrator.terminated)
        })
        .unwrap_or_else(|| Err(self.not_model_exchange("handle_event")))
    }

    /// After ExitInitializationMode: the initial event iteration of a Model Exchange
    /// instance (nothing for a Co-Simulation one).
    fn model_exchange_initialized(&mut self) -> Result<(), FmiError> {
        self.with_unit(|u, s| u.initialized(s)).unwrap_or(Ok(()))
    }

    /// Before an input or parameter is set: Event Mode, if the FMU is in continuous time.
    fn model_exchange_before_set(&mut self) -> Result<(), FmiError> {
        self.with_unit(|u, s| u.before_set(s)).unwrap_or(Ok(()))
    }

    /// DoStep of a Model Exchange instance: the integration over the step; None for a
    /// Co-Simulation instance.
    fn model_exchange_do_step(&mut self, t: f64, h: f64) -> Option<Result<(), FmiError>> {
        self.with_unit(|u, s| u.do_step(s, t, h))
    }

    /// For a Model Exchange instance: (whether the FMU ended the simulation, the time it
    /// was at then).
    fn model_exchange_termination(&self) -> Option<(bool, f64)> {
        self.model_exchange_unit().map(|u| (u.mode == Mode::Terminated, u.integrator.t))
    }
}

macro_rules! model_exchange_host {
    ($($t:ty),*) => {$(
        impl ModelExchangeHost for $t {
            fn model_exchange_unit(&self) -> Option<&Unit> {
                <$t>::model_exchange_unit(self)
            }
            fn take_model_exchange_unit(&mut self) -> Option<Box<Unit>> {
                <$t>::take_model_exchange_unit(self)
            }
            fn put_model_exchange_unit(&mut self, unit: Box<Unit>) {
                <$t>::put_model_exchange_unit(self, unit)
            }
            fn instance_name(&self) -> &str {
                self.name()
            }
        }
    )*};
}
model_exchange_host!(Slave, Slave3);
