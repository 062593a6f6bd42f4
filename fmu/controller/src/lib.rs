//! The PAIController FMU (docs/model.md §6): phase-advance + integrator control of the contact force
//! at F_ref, and position control for planned lowering and raising at crossroads.

use actccs_fmi2::{
    declare_variables, Context, EventUpdate, MeInfo, Model, ModelError, ModelInfo, RealVar,
    StepError, Variable,
};
use actccs_fmu_glue::{lookup, parameters};
use actccs_model::controller::Mode;
use actccs_model::controller::{
    Controller, ControllerInputs, ControllerOutputs, ControllerParams, ME_INDICATORS, ME_STATES,
};
use actccs_model::integrator::SolverParams;
use serde::{Deserialize, Serialize};

const SENSED: &[&str] =
    &["F_contact", "z_head", "z_touch", "wire_present", "x", "dewire_request", "v_act"];

declare_variables! {
    pub enum Var in VARIABLES {
        ..(parameters!(ControllerParams)),
        // F_ref is tunable: do_step reads it through this handle.
        @FRef = "F_ref",
        ..(parameters!(SolverParams)),
        @SolverStep = "solver_step",
        FContact = Variable::input("F_contact", 0.0).unit("N").describe("Measured contact force (catenary.F_contact)"),
        ZHead = Variable::input("z_head", 0.0).unit("m").describe("Head displacement (position feedback)"),
        ZTouch = Variable::input("z_touch", 0.0).unit("m").describe("Head position at which contact begins (catenary.z_touch)"),
        WirePresent = Variable::boolean_input("wire_present", true).describe("Whether there is wire at the head"),
        X = Variable::input("x", 0.0).unit("m").describe("Head position along the line"),
        DewireRequest = Variable::boolean_input("dewire_request", false).describe("Driver's manual trigger: rising lowers, falling raises"),
        VAct = Variable::input("v_act", 0.0).unit("m/s").describe("Actuator stroke speed (pantograph.v_act)"),
        FAct = Variable::output("F_act").unit("N").depends_on(SENSED).describe("Actuator force on the boom (lagged drive force and stroke-end reaction)"),
        FDemand = Variable::output("F_demand").unit("N").depends_on(SENSED).describe("Force demand of the control law, before the actuator"),
        SAct = Variable::output("s_act").unit("m").describe("Actuator stroke from its start position"),
        ModeOut = Variable::integer_output("mode").depends_on(SENSED).describe("0 off, 1 force control, 2 lowering/lowered, 3 raising"),
        ZDemand = Variable::output("z_demand").unit("m").depends_on(SENSED).describe("Position demand (modes 2, 3; z_head otherwise)"),
        Error = Variable::output("error").unit_varies().depends_on(SENSED).describe("Control error: N in mode 1, m in modes 2 and 3"),
        Saturated = Variable::boolean_output("saturated").depends_on(SENSED).describe("The demand is beyond what the actuator can give (force or speed limit)"),
        // The remaining continuous states of Model Exchange and their derivatives (docs/model.md
        // §6.5), after the Co-Simulation variables so that their value references stay as they
        // were; in the order of the state vector.
        Lead = Variable::local("lead").unit_varies().describe("Lead state of the measurement (N in mode 1, m in modes 2 and 3)"),
        LeadRate = Variable::local("lead_rate").unit_varies().describe("d(lead)/dt (Model Exchange)"),
        Integral = Variable::local("integral").unit("N").describe("Integrator state"),
        IntegralRate = Variable::local("integral_rate").unit("N/s").describe("d(integral)/dt (Model Exchange)"),
        FMeas = Variable::local("F_meas").unit("N").describe("Filtered contact force (tau_meas)"),
        FMeasRate = Variable::local("F_meas_rate").unit("N/s").describe("d(F_meas)/dt (Model Exchange)"),
        FDrive = Variable::local("F_drive").unit("N").describe("The actuator's lagged drive force (tau_act; without lag unused)"),
        FDriveRate = Variable::local("F_drive_rate").unit("N/s").describe("d(F_drive)/dt (Model Exchange)"),
        VStroke = Variable::local("v_stroke").unit("m/s").describe("d(s_act)/dt = v_act (Model Exchange)"),
        VFf = Variable::local("v_ff").unit("m/s").describe("The ramp's velocity smoothed over T_ff"),
        AFf = Variable::local("a_ff").unit("m/s2").describe("d(v_ff)/dt (Model Exchange)"),
        ZD = Variable::local("z_d").unit("m").describe("The ramp's position demand (the state behind z_demand)"),
        VD = Variable::local("v_d").unit("m/s").describe("d(z_d)/dt: the ramp's slope (Model Exchange)"),
    }
}

/// The part of a PAIController instance that is not FMI bookkeeping.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ControllerFmu {
    controller: Option<Controller>,
    solver_step: f64,
}

fn inputs(ctx: &Context<'_>) -> ControllerInputs {
    let v = &ctx.values;
    ControllerInputs {
        f_contact: v.real(Var::FContact),
        z_head: v.real(Var::ZHead),
        z_touch: v.real(Var::ZTouch),
        wire_present: v.boolean(Var::WirePresent),
        x: v.real(Var::X),
        dewire_request: v.boolean(Var::DewireRequest),
        v_act: v.real(Var::VAct),
    }
}

actccs_fmu_glue::output_copy! {
    /// The physics' outputs into the output variables.
    fn write_outputs(
        out: ControllerOutputs {
            Var::FAct => f_act,
            Var::FDemand => f_demand,
            Var::SAct => s_act,
            Var::ModeOut => mode,
            Var::ZDemand => z_demand,
            Var::Error => error,
            Var::Saturated => saturated,
        }
    )
}

/// The state variables and their derivatives, in the order of
/// `Controller::me_states`.
const STATES: [RealVar; ME_STATES] =
    [Var::Lead, Var::Integral, Var::FMeas, Var::FDrive, Var::SAct, Var::VFf, Var::ZD];
const RATES: [RealVar; ME_STATES] = [
    Var::LeadRate,
    Var::IntegralRate,
    Var::FMeasRate,
    Var::FDriveRate,
    Var::VStroke,
    Var::AFf,
    Var::VD,
];

fn write_states(ctx: &mut Context<'_>, controller: &Controller) {
    for (var, x) in STATES.iter().zip(controller.me_states()) {
        ctx.values.set_real(*var, x);
    }
}

fn read_states(ctx: &Context<'_>) -> [f64; ME_STATES] {
    STATES.map(|var| ctx.values.real(var))
}

impl ControllerFmu {
    fn controller(&mut self, doing: &str) -> Result<&mut Controller, ModelError> {
        self.controller
            .as_mut()
            .ok_or_else(|| ModelError::new(format!("{doing} before initialization")))
    }
}

/// F_ref is tunable: the importer may change it between steps (Co-Simulation) or at events
/// (Model Exchange).
fn follow_f_ref(ctx: &Context<'_>, controller: &mut Controller) -> Result<(), ModelError> {
    let f_ref = ctx.values.real(Var::FRef);
    if f_ref != controller.params().f_ref {
        controller.set_f_ref(f_ref)?;
    }
    Ok(())
}

fn log_switch(ctx: &Context<'_>, time: f64, x: f64, before: Mode, after: Mode) {
    if after != before {
        ctx.event(&format!("t = {time:.4} s, x = {x:.3} m: mode {before:?} -> {after:?}"));
    }
}

impl Model for ControllerFmu {
    const INFO: ModelInfo = actccs_fmu_glue::model_info!(
        "PAIController",
        "ACTCCS active pantograph controller: PA-I contact force control at F_ref, position control for planned de-/re-wiring"
    );
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(&mut self, ctx: &mut Context<'_>, last: bool) -> Result<(), ModelError> {
        let params = ControllerParams::from_lookup(&mut lookup::<ControllerFmu>(ctx.values))?;
        let mut controller = Controller::new(params)?;
        let u = inputs(ctx);
        controller.start(&u);
        controller.settle_pieces(&u);
        write_outputs(ctx, &controller.outputs(&u));
        write_states(ctx, &controller);
        if last {
            ctx.event(&format!(
                "initialized in mode {:?} with {} de-wirement window(s)",
                controller.mode(),
                controller.windows().len()
            ));
        }
        self.solver_step = ctx.values.real(Var::SolverStep);
        self.controller = Some(controller);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        Ok(self.controller.as_ref().map_or(Ok(()), |c| c.check_restored())?)
    }

    fn do_step(&mut self, ctx: &mut Context<'_>, time: f64, h: f64) -> Result<(), StepError> {
        let solver_step = self.solver_step;
        let controller = self.controller("stepping")?;
        follow_f_ref(ctx, controller)?;
        let u = inputs(ctx);
        let before = controller.mode();
        controller.step(&u, h, solver_step).map_err(StepError::refused)?;
        log_switch(ctx, time + h, u.x, before, controller.mode());
        let out = controller.outputs(&u);
        write_outputs(ctx, &out);
        write_states(ctx, controller);
        Ok(())
    }

    /// The seven continuous states of §6.1 and thirteen indicators for the mode switches, the
    /// ramp's end and the actuator's corners (docs/model.md §6.5).
    const MODEL_EXCHANGE: Option<MeInfo> = Some(MeInfo {
        states: &[
            ("lead", "lead_rate"),
            ("integral", "integral_rate"),
            ("F_meas", "F_meas_rate"),
            ("F_drive", "F_drive_rate"),
            ("s_act", "v_stroke"),
            ("v_ff", "a_ff"),
            ("z_d", "v_d"),
        ],
        event_indicators: ME_INDICATORS,
        // Forces of about 100 N (lead, integral, filter, drive), the stroke and the ramp of
        // decimetres, the ramp's speed of 0.5 m/s (docs/model.md §6.5).
        nominals: &[100.0, 100.0, 100.0, 100.0, 0.1, 0.1, 0.1],
    });

    fn me_evaluate(
        &mut self,
        ctx: &mut Context<'_>,
        _time: f64,
        indicators: &mut [f64],
    ) -> Result<(), ModelError> {
        let controller = self.controller("evaluating")?;
        follow_f_ref(ctx, controller)?;
        let u = inputs(ctx);
        controller.set_me_states(read_states(ctx));
        for (var, rate) in RATES.iter().zip(controller.me_rates(&u)) {
            ctx.values.set_real(*var, rate);
        }
        write_outputs(ctx, &controller.me_outputs(&u));
        indicators.copy_from_slice(&controller.me_indicators(&u));
        Ok(())
    }

    /// A switch of §6.2 (with its resets), the ramp's end, or a corner of the actuator.
    fn me_event_update(
        &mut self,
        ctx: &mut Context<'_>,
        time: f64,
    ) -> Result<EventUpdate, ModelError> {
        let controller = self.controller("event")?;
        let u = inputs(ctx);
        let before = controller.mode();
        let event = controller.me_event(&u);
        log_switch(ctx, time, u.x, before, controller.mode());
        if event.states_changed {
            write_states(ctx, controller);
        }
        Ok(EventUpdate {
            states_changed: event.states_changed,
            again: event.mode_changed,
            next_time: None,
        })
    }
}

actccs_fmi2::export_fmu!(ControllerFmu);

actccs_fmu_glue::contract_tests!(ControllerFmu, parameters: ControllerParams::PARAMETERS.len() + SolverParams::PARAMETERS.len(), |get| {
    // The table's start values are the physics crate's defaults.
    assert_eq!(ControllerParams::from_lookup(get).unwrap(), ControllerParams::default());
    assert_eq!(SolverParams::from_lookup(get).unwrap(), SolverParams::default());
});
