//! The Model Exchange test model of the export layer, shared by the FMI 2.0 and FMI 3.0 Model
//! Exchange tests (me_state_machine.rs, me3_state_machine.rs): an oscillator y'' = u - k·y whose
//! position is an event indicator, with periodic time events, a tunable stiffness (which may
//! change only at events), and switches that make its event update fail or panic.

use actccs_fmi2::{
    declare_variables, Context, EventUpdate, MeInfo, Model, ModelError, ModelInfo, StepError,
    Variable,
};
use serde::{Deserialize, Serialize};

declare_variables! {
    pub enum Var in VARIABLES {
        K = Variable::parameter("k", 4.0).positive().tunable().unit("N/m").describe("stiffness"),
        Period = Variable::parameter("period", 0.5).positive().unit("s").describe("time between time events"),
        FailEvent = Variable::boolean_parameter("fail_event", false).describe("the event update fails"),
        PanicEvent = Variable::boolean_parameter("panic_event", false).describe("the event update panics"),
        U = Variable::input("u", 0.0).unit("N").describe("force"),
        Y = Variable::output("y").unit("m"),
        Dy = Variable::output("dy").unit("m/s"),
        Ddy = Variable::local("ddy").unit("m/s2"),
        Ticks = Variable::integer_output("ticks").describe("time events so far"),
        Crossings = Variable::integer_output("crossings").describe("sign changes of y at events"),
    }
}

#[derive(Debug, Default, Clone, Serialize, Deserialize)]
pub struct MeOscillator {
    positive: bool,
    ticks: i32,
    crossings: i32,
    next_tick: f64,
}

impl Model for MeOscillator {
    const INFO: ModelInfo = ModelInfo {
        identifier: "MeOscillator",
        description: "Model Exchange test model of the export layer",
        version: "0.0.1",
        start_time: 0.0,
        stop_time: 2.0,
        step_size: 0.01,
    };
    const VARIABLES: &'static [Variable] = VARIABLES;
    const MODEL_EXCHANGE: Option<MeInfo> = Some(MeInfo {
        states: &[("y", "dy"), ("dy", "ddy")],
        event_indicators: 1,
        nominals: &[1.0, 2.0],
    });

    fn initialize(&mut self, ctx: &mut Context<'_>, _last: bool) -> Result<(), ModelError> {
        ctx.values.set_real(Var::Y, 1.0);
        ctx.values.set_real(Var::Dy, 0.0);
        ctx.values.set_integer(Var::Ticks, 0);
        ctx.values.set_integer(Var::Crossings, 0);
        *self = MeOscillator {
            positive: true,
            ticks: 0,
            crossings: 0,
            next_tick: ctx.values.real(Var::Period),
        };
        Ok(())
    }

    fn do_step(&mut self, _ctx: &mut Context<'_>, _t: f64, _h: f64) -> Result<(), StepError> {
        Err(StepError::Failed(ModelError::new("the test model is stepped as Model Exchange only")))
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        Ok(())
    }

    fn me_evaluate(
        &mut self,
        ctx: &mut Context<'_>,
        _time: f64,
        indicators: &mut [f64],
    ) -> Result<(), ModelError> {
        let v = &mut *ctx.values;
        let y = v.real(Var::Y);
        v.set_real(Var::Ddy, v.real(Var::U) - v.real(Var::K) * y);
        indicators[0] = y;
        Ok(())
    }

    fn me_event_update(
        &mut self,
        ctx: &mut Context<'_>,
        time: f64,
    ) -> Result<EventUpdate, ModelError> {
        let v = &mut *ctx.values;
        if v.boolean(Var::PanicEvent) {
            panic!("panic_event: deliberate panic in the event update at t = {time}");
        }
        if v.boolean(Var::FailEvent) {
            return Err(ModelError::new(format!("fail_event: the event update at t = {time}")));
        }
        let positive = v.real(Var::Y) > 0.0;
        if positive != self.positive {
            self.positive = positive;
            self.crossings += 1;
        }
        if time >= self.next_tick - 1e-12 {
            self.ticks += 1;
            self.next_tick += v.real(Var::Period);
        }
        v.set_integer(Var::Ticks, self.ticks);
        v.set_integer(Var::Crossings, self.crossings);
        Ok(EventUpdate { next_time: Some(self.next_tick), ..EventUpdate::default() })
    }
}

actccs_fmi2::export_fmu!(MeOscillator);

/// The FMI 2.0 entry points (Co-Simulation and Model Exchange) `export_fmu!` exported.
pub mod fmi2 {
    #[allow(unused_imports)]
    pub use super::fmi2_exports::*;
    #[allow(unused_imports)]
    pub use super::fmi2_me_exports::*;
}

/// The FMI 3.0 entry points `export_fmu!` exported.
pub mod fmi3 {
    #[allow(unused_imports)]
    pub use super::fmi3_exports::*;
}
