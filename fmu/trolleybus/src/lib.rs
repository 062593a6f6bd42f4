//! The HalfTrolleybus FMU (docs/model.md §5): the half vehicle on its suspension over a road profile,
//! travelling at the input speed and carrying the pantograph's force on its roof.

use actccs_fmi2::{
    declare_variables, Context, EventUpdate, MeInfo, Model, ModelError, ModelInfo, StepError,
    Variable,
};
use actccs_fmu_glue::{lookup, parameters};
use actccs_model::integrator::SolverParams;
use actccs_model::road::{Road, RoadParams, ShiftCache};
use actccs_model::trolleybus::{
    outputs, road_indicators, road_stretches, step, TrolleybusOutputs, TrolleybusParams,
    TrolleybusState, DEFAULT_SPEED,
};
use serde::{Deserialize, Serialize};

declare_variables! {
    pub enum Var in VARIABLES {
        ..(parameters!(TrolleybusParams)),
        ..(parameters!(RoadParams)),
        ..(parameters!(SolverParams)),
        @SolverStep = "solver_step",
        V = Variable::input("v", DEFAULT_SPEED).unit("m/s").describe("Travel speed"),
        FPantograph = Variable::input("F_pantograph", 0.0).unit("N").describe("Force of the pantograph on the roof (pantograph.F_base)"),
        X = Variable::output("x").unit("m").describe("Position of the pantograph head along the line"),
        VTravel = Variable::output("v_travel").unit("m/s").depends_on(&["v"]).describe("Travel speed (= v)"),
        ZBase = Variable::output("z_base").unit("m").describe("Roof displacement at the pantograph base"),
        VBase = Variable::output("v_base").unit("m/s").describe("Roof velocity at the pantograph base"),
        ABase = Variable::output("a_base").unit("m/s2").depends_on(&["v", "F_pantograph"]).describe("Roof acceleration at the pantograph base"),
        Z2 = Variable::output("z2").unit("m").describe("Body displacement at the centre of gravity"),
        A2 = Variable::output("a2").unit("m/s2").depends_on(&["v", "F_pantograph"]).describe("Body vertical acceleration"),
        Beta2 = Variable::output("beta2").unit("rad").display_unit("deg").describe("Body pitch angle"),
        W2 = Variable::output("w2").unit("rad/s").describe("Body pitch rate (the pantograph's moving pivot, docs/model.md 4.3)"),
        Z1f = Variable::output("z1f").unit("m").describe("Front axle displacement"),
        Z1r = Variable::output("z1r").unit("m").describe("Rear axle displacement"),
        Z0f = Variable::output("z0f").unit("m").describe("Road height under the front tyre"),
        Z0r = Variable::output("z0r").unit("m").describe("Road height under the rear tyre"),
        // The remaining states and derivatives of Model Exchange (docs/model.md §5.4), after
        // the Co-Simulation variables so that their value references stay as they were; in
        // the order of the state vector's derivatives.
        V1f = Variable::local("v1f").unit("m/s").describe("Front axle velocity"),
        A1f = Variable::local("a1f").unit("m/s2").describe("Front axle acceleration"),
        V1r = Variable::local("v1r").unit("m/s").describe("Rear axle velocity"),
        A1r = Variable::local("a1r").unit("m/s2").describe("Rear axle acceleration"),
        V2 = Variable::local("v2").unit("m/s").describe("Body velocity at the centre of gravity"),
        Alpha2 = Variable::local("alpha2").unit("rad/s2").describe("Body pitch acceleration"),
    }
}

/// The part of a HalfTrolleybus instance that is not FMI bookkeeping.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct TrolleybusFmu {
    setup: Option<Setup>,
    state: TrolleybusState,
    /// Derived from the road, the speed and the step: not part of an FMU state.
    #[serde(skip)]
    shifts: ShiftCache,
    /// Model Exchange's discrete state: the smooth stretch of road under each tyre (front,
    /// rear), updated at events only ([`road_stretches`]).
    stretches: [(f64, f64); 2],
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Setup {
    params: TrolleybusParams,
    road: Road,
    solver_step: f64,
}

impl Setup {
    fn from_parameters(ctx: &Context<'_>) -> Result<Setup, ModelError> {
        let mut get = lookup::<TrolleybusFmu>(ctx.values);
        let params = TrolleybusParams::from_lookup(&mut get)?;
        params.validate()?;
        let road = RoadParams::from_lookup(&mut get)?;
        let road = Road::new(&road)?;
        Ok(Setup { params, road, solver_step: ctx.values.real(Var::SolverStep) })
    }

    /// What `from_parameters` validated (the road rebuilds, and so validates, itself when it
    /// is decoded from an FMU state).
    fn validate(&self) -> Result<(), ModelError> {
        Ok(self.params.validate()?)
    }

    /// The road's stretches under the tyres for `state` at the input speed.
    fn stretches(&self, ctx: &Context<'_>, state: &TrolleybusState) -> [(f64, f64); 2] {
        road_stretches(&self.params, &self.road, state.x, ctx.values.real(Var::V))
    }

    fn publish(&self, ctx: &mut Context<'_>, state: &TrolleybusState) {
        let speed = ctx.values.real(Var::V);
        let force = ctx.values.real(Var::FPantograph);
        write_outputs(ctx, &outputs(&self.params, &self.road, state, speed, force));
    }
}

actccs_fmu_glue::output_copy! {
    /// The physics' outputs into the output variables.
    fn write_outputs(
        out: TrolleybusOutputs {
            Var::X => x,
            Var::VTravel => v_travel,
            Var::ZBase => z_base,
            Var::VBase => v_base,
            Var::ABase => a_base,
            Var::Z2 => z2,
            Var::A2 => a2,
            Var::Beta2 => beta2,
            Var::W2 => w2,
            Var::Z1f => z1f,
            Var::Z1r => z1r,
            Var::Z0f => z0f,
            Var::Z0r => z0r,
            Var::V1f => v1f,
            Var::A1f => a1f,
            Var::V1r => v1r,
            Var::A1r => a1r,
            Var::V2 => v2,
            Var::Alpha2 => alpha2,
        }
    )
}

impl Model for TrolleybusFmu {
    const INFO: ModelInfo = actccs_fmu_glue::model_info!(
        "HalfTrolleybus",
        "ACTCCS half trolleybus: front and rear axles, pitching body on its suspension, road profiles, travel along the line"
    );
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(&mut self, ctx: &mut Context<'_>, _last: bool) -> Result<(), ModelError> {
        let setup = Setup::from_parameters(ctx)?;
        // Displacements are measured from static equilibrium (docs/model.md 5.2): all start at zero.
        self.state = TrolleybusState::initial(&setup.params);
        setup.publish(ctx, &self.state);
        self.stretches = setup.stretches(ctx, &self.state);
        self.setup = Some(setup);
        Ok(())
    }

    /// The nine states of §5.2 and the road's corners under both tyres as four indicators
    /// (docs/model.md §5.4).
    const MODEL_EXCHANGE: Option<MeInfo> = Some(MeInfo {
        // In the order of their derivatives in the table (ModelStructure lists them so).
        states: &[
            ("x", "v_travel"),
            ("v2", "a2"),
            ("beta2", "w2"),
            ("z1f", "v1f"),
            ("v1f", "a1f"),
            ("z1r", "v1r"),
            ("v1r", "a1r"),
            ("z2", "v2"),
            ("w2", "alpha2"),
        ],
        event_indicators: 4,
        // x runs over tens of metres, the suspension moves by centimetres at 0.1 m/s and
        // 0.01 rad/s (docs/model.md §5.4).
        nominals: &[10.0, 0.1, 0.01, 0.01, 0.1, 0.01, 0.1, 0.01, 0.01],
    });

    fn me_evaluate(
        &mut self,
        ctx: &mut Context<'_>,
        _time: f64,
        indicators: &mut [f64],
    ) -> Result<(), ModelError> {
        let setup = self
            .setup
            .as_ref()
            .ok_or_else(|| ModelError::new("evaluating before initialization"))?;
        let v = &ctx.values;
        self.state = TrolleybusState {
            x: v.real(Var::X),
            z1f: v.real(Var::Z1f),
            v1f: v.real(Var::V1f),
            z1r: v.real(Var::Z1r),
            v1r: v.real(Var::V1r),
            z2: v.real(Var::Z2),
            v2: v.real(Var::V2),
            beta2: v.real(Var::Beta2),
            w2: v.real(Var::W2),
            x_carry: 0.0,
        };
        setup.publish(ctx, &self.state);
        indicators.copy_from_slice(&road_indicators(&setup.params, &self.stretches, self.state.x));
        Ok(())
    }

    /// A tyre crossed a corner (or the importer starts): the stretches under the tyres now.
    fn me_event_update(
        &mut self,
        ctx: &mut Context<'_>,
        _time: f64,
    ) -> Result<EventUpdate, ModelError> {
        let setup =
            self.setup.as_ref().ok_or_else(|| ModelError::new("event before initialization"))?;
        self.stretches = setup.stretches(ctx, &self.state);
        Ok(EventUpdate::default())
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        self.setup.as_ref().map_or(Ok(()), Setup::validate)
    }

    fn do_step(&mut self, ctx: &mut Context<'_>, _time: f64, h: f64) -> Result<(), StepError> {
        let setup =
            self.setup.as_ref().ok_or_else(|| ModelError::new("stepping before initialization"))?;
        let speed = ctx.values.real(Var::V);
        let force = ctx.values.real(Var::FPantograph);
        step(
            &setup.params,
            &setup.road,
            &mut self.shifts,
            &mut self.state,
            speed,
            force,
            h,
            setup.solver_step,
        )
        .map_err(StepError::refused)?;
        setup.publish(ctx, &self.state);
        Ok(())
    }
}

actccs_fmi2::export_fmu!(TrolleybusFmu);

actccs_fmu_glue::contract_tests!(TrolleybusFmu, parameters: TrolleybusParams::PARAMETERS.len() + RoadParams::PARAMETERS.len() + SolverParams::PARAMETERS.len(), |get| {
    // The table's start values are the physics crate's defaults.
    assert_eq!(TrolleybusParams::from_lookup(get).unwrap(), TrolleybusParams::default());
    assert_eq!(RoadParams::from_lookup(get).unwrap(), RoadParams::default());
    assert_eq!(SolverParams::from_lookup(get).unwrap(), SolverParams::default());
});
