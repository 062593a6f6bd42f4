//! The Pantograph FMU (docs/model.md §4): a solo boom with a sprung head, its static uplift
//! (E3.2.18), end stop, actuator input and static initialization under the wire.

use actccs_fmi2::{
    declare_variables, Context, MeInfo, Model, ModelError, ModelInfo, StepError, Variable,
};
use actccs_fmu_glue::{lookup, parameters};
use actccs_model::integrator::{substeps, SolverParams};
use actccs_model::pantograph::{
    check_range, outputs, rests_on_end_stop, step, stop_indicators, Derived, PantographInputs,
    PantographOutputs, PantographParams, PantographStart, PantographState,
};
use serde::{Deserialize, Serialize};

const WIRE: &[&str] = &["h_wire", "Z_wire", "K_wire"];

/// The inputs' start values describe the wire at a support (what the Catenary outputs at
/// x = 0 with a point support: h_wire = H_cw, Z_wire = 0, the default k_max; the support fillet
/// of E13 puts the wire there 1.7 mm lower) carrying the static uplift there, so
/// that the FMU simulates standalone at rest with its DefaultExperiment.
const SUPPORT_STIFFNESS: f64 = 3000.0;
/// F_uplift/(1 + k_head/k_max) with the defaults: 89/(1 + 6.6603/3000) N (docs/model.md §4.2).
const STATIC_WIRE_FORCE: f64 = 88.802_848_101_265_82;

declare_variables! {
    pub enum Var in VARIABLES {
        ..(parameters!(PantographParams, .."k_stop")),
        ..(parameters!(PantographStart)),
        ..(parameters!(PantographParams, "k_stop"..)),
        ..(parameters!(SolverParams)),
        @SolverStep = "solver_step",
        ThetaI = Variable::calculated_parameter("theta_i").unit("rad").display_unit("deg").describe("Initial lift angle (E3.2.7)"),
        ThetaMax = Variable::calculated_parameter("theta_max").unit("rad").display_unit("deg").describe("Highest lift angle (E3.2.3)"),
        HOd = Variable::calculated_parameter("H_od").unit("m").describe("Free head height H_pt + L_pb sin(min(theta_i, theta_max))"),
        ZBase = Variable::input("z_base", 0.0).unit("m").describe("Roof displacement at the base"),
        VBase = Variable::input("v_base", 0.0).unit("m/s").describe("Roof velocity at the base"),
        ABase = Variable::input("a_base", 0.0).unit("m/s2").describe("Roof acceleration at the base (base_model = 1)"),
        BetaBase = Variable::input("beta_base", 0.0).unit("rad").describe("Body pitch, front up (base_model = 1)"),
        WBase = Variable::input("w_base", 0.0).unit("rad/s").describe("Body pitch rate (base_model = 1)"),
        FApplied = Variable::input("F_applied", STATIC_WIRE_FORCE).unit("N").describe("Force of the wire on the head (catenary.F_applied); start: the static uplift on the wire of the start values"),
        HWire = Variable::input("h_wire", 5.5).unit("m").describe("Free wire height at the head"),
        ZWire = Variable::input("Z_wire", 0.0).unit("m").describe("Wire sag at the head"),
        KWire = Variable::input("K_wire", SUPPORT_STIFFNESS).unit("N/m").describe("Wire stiffness at the head (0: no wire); start: the supports' k_max"),
        VWire = Variable::input("v_wire", 0.0).unit("m/s").describe("Vertical speed of the wire point under the head"),
        FAct = Variable::input("F_act", 0.0).unit("N").describe("Actuator force (controller.F_act)"),
        ZHead = Variable::output("z_head").unit("m").describe("Head displacement z4"),
        VHead = Variable::output("v_head").unit("m/s").describe("Head velocity"),
        AHead = Variable::output("a_head").unit("m/s2").depends_on(&["z_base", "v_base", "F_applied", "h_wire", "Z_wire", "K_wire", "F_act"]).describe("Head acceleration"),
        ZBoom = Variable::output("z_boom").unit("m").describe("Boom tip displacement z3"),
        VBoom = Variable::output("v_boom").unit("m/s").describe("Boom tip velocity"),
        HHead = Variable::output("h_head").unit("m").depends_on(WIRE).describe("Absolute head height"),
        Theta = Variable::output("theta").unit("rad").display_unit("deg").depends_on(WIRE).describe("Lift angle"),
        FStatic = Variable::output("F_static").unit("N").depends_on(&["h_wire", "K_wire"]).describe("Static uplift at the current wire point (E3.2.18 with E3)"),
        FBase = Variable::output("F_base").unit("N").depends_on(&["z_base", "v_base", "beta_base", "w_base", "h_wire", "Z_wire", "K_wire"]).describe("Force of the pantograph on the roof"),
        VAct = Variable::output("v_act").unit("m/s").depends_on(&["v_base", "w_base", "h_wire", "Z_wire", "K_wire"]).describe("Actuator stroke speed"),
        ABoom = Variable::local("a_boom").unit("m/s2").describe("Boom tip acceleration (the derivative of v_boom for Model Exchange)"),
    }
}

/// The part of a Pantograph instance that is not FMI bookkeeping.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct PantographFmu {
    params: PantographParams,
    derived: Option<Derived>,
    state: PantographState,
    solver_step: f64,
    /// The head is below H_lst: warn once per excursion.
    below_lowest: bool,
}

fn inputs(ctx: &Context<'_>) -> PantographInputs {
    let v = &ctx.values;
    PantographInputs {
        z_base: v.real(Var::ZBase),
        v_base: v.real(Var::VBase),
        a_base: v.real(Var::ABase),
        beta_base: v.real(Var::BetaBase),
        w_base: v.real(Var::WBase),
        f_applied: v.real(Var::FApplied),
        h_wire: v.real(Var::HWire),
        z_wire: v.real(Var::ZWire),
        k_wire: v.real(Var::KWire),
        v_wire: v.real(Var::VWire),
        f_act: v.real(Var::FAct),
    }
}

actccs_fmu_glue::output_copy! {
    /// The physics' outputs into the output variables.
    fn write_outputs(
        out: PantographOutputs {
            Var::ZHead => z_head,
            Var::VHead => v_head,
            Var::AHead => a_head,
            Var::ZBoom => z_boom,
            Var::VBoom => v_boom,
            Var::ABoom => a_boom,
            Var::HHead => h_head,
            Var::Theta => theta,
            Var::FStatic => f_static,
            Var::FBase => f_base,
            Var::VAct => v_act,
        }
    )
}

impl PantographFmu {
    fn publish(&mut self, ctx: &mut Context<'_>, u: &PantographInputs, derived: &Derived) {
        let out = outputs(&self.params, derived, u, &self.state);
        if out.below_lowest && !self.below_lowest {
            ctx.warning(&format!(
                "the head is at h_head = {:.3} m, below H_lst = {} m (theta below theta_min = {:.1} deg)",
                out.h_head,
                self.params.h_lst,
                derived.theta_min.to_degrees()
            ));
        }
        self.below_lowest = out.below_lowest;
        write_outputs(ctx, &out);
    }
}

impl Model for PantographFmu {
    const INFO: ModelInfo = actccs_fmu_glue::model_info!(
        "Pantograph",
        "ACTCCS trolleybus pantograph: solo boom with sprung head, static uplift, end stop and actuator input"
    );
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(&mut self, ctx: &mut Context<'_>, last: bool) -> Result<(), ModelError> {
        let (params, start) = {
            let mut get = lookup::<PantographFmu>(ctx.values);
            let params = PantographParams::from_lookup(&mut get)?;
            (params, PantographStart::from_lookup(&mut get)?)
        };
        params.validate()?;
        let derived = params.derived();
        let u = inputs(ctx);
        self.params = params;
        self.solver_step = ctx.values.real(Var::SolverStep);
        self.state = start.state(&params, &derived, &u)?;
        if last && start.init_static && rests_on_end_stop(&u) {
            ctx.warning(&format!(
                "init_static with no wire (K_wire = {}): the head starts at rest on its end stop at H_od = {:.3} m",
                u.k_wire, derived.h_od
            ));
        }
        ctx.values.set_real(Var::ThetaI, derived.theta_i);
        ctx.values.set_real(Var::ThetaMax, derived.theta_max);
        ctx.values.set_real(Var::HOd, derived.h_od);
        self.below_lowest = false;
        self.publish(ctx, &u, &derived);
        if last {
            ctx.event(&format!(
                "initialized: z3 = {:.6} m, z4 = {:.6} m, F_static = {:.3} N, theta = {:.2} deg",
                self.state.z3,
                self.state.z4,
                ctx.values.real(Var::FStatic),
                ctx.values.real(Var::Theta).to_degrees()
            ));
        }
        self.derived = Some(derived);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        self.params.validate()?;
        if self.derived.is_some_and(|d| d != self.params.derived()) {
            return Err(ModelError::new(
                "its derived geometry does not follow from its parameters",
            ));
        }
        Ok(())
    }

    /// The four states of §4.3 and the end stop and roof rest of head and tip as indicators
    /// (docs/model.md §4.5).
    const MODEL_EXCHANGE: Option<MeInfo> = Some(MeInfo {
        // In the order of their derivatives in the table (a_boom is its last row), as the
        // ModelStructure lists them.
        states: &[
            ("z_head", "v_head"),
            ("v_head", "a_head"),
            ("z_boom", "v_boom"),
            ("v_boom", "a_boom"),
        ],
        event_indicators: 4,
        // Displacements of a few decimetres, speeds of about 1 m/s (docs/model.md §4.5).
        nominals: &[1.0, 1.0, 1.0, 1.0],
    });

    fn me_evaluate(
        &mut self,
        ctx: &mut Context<'_>,
        _time: f64,
        indicators: &mut [f64],
    ) -> Result<(), ModelError> {
        let derived =
            self.derived.ok_or_else(|| ModelError::new("evaluating before initialization"))?;
        let u = inputs(ctx);
        let v = &ctx.values;
        self.state = PantographState {
            z3: v.real(Var::ZBoom),
            v3: v.real(Var::VBoom),
            z4: v.real(Var::ZHead),
            v4: v.real(Var::VHead),
        };
        // The boom's range as in do_step (docs/model.md §4.2): the importer's solver tried a
        // state the model does not cover, and a smaller step may not.
        check_range(&self.params, &derived, &u, &self.state)?;
        self.publish(ctx, &u, &derived);
        indicators.copy_from_slice(&stop_indicators(&self.params, &derived, &u, &self.state));
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context<'_>, time: f64, h: f64) -> Result<(), StepError> {
        let derived =
            self.derived.ok_or_else(|| ModelError::new("stepping before initialization"))?;
        let u = inputs(ctx);
        // A step beyond the work bound changes nothing and may be retried shorter
        // (fmi2Discard); a step that would leave the boom's range (docs/model.md §4.2) is an
        // error (fmi2Error), the state left as it was.
        if h > 0.0 && h.is_finite() && self.solver_step > 0.0 && self.solver_step.is_finite() {
            substeps(h, self.solver_step).map_err(StepError::refused)?;
        }
        step(&self.params, &derived, &u, &mut self.state, h, self.solver_step).map_err(|e| {
            StepError::Failed(ModelError::new(format!("{e} after the step from t = {time} by {h}")))
        })?;
        self.publish(ctx, &u, &derived);
        Ok(())
    }
}

actccs_fmi2::export_fmu!(PantographFmu);

// The tables' rows.
actccs_fmu_glue::contract_tests!(PantographFmu, parameters: PantographParams::PARAMETERS.len() + PantographStart::PARAMETERS.len() + SolverParams::PARAMETERS.len(), |get| {
    // The table's start values are the physics crate's defaults.
    assert_eq!(PantographParams::from_lookup(get).unwrap(), PantographParams::default());
    assert_eq!(PantographStart::from_lookup(get).unwrap(), PantographStart::default());
    assert_eq!(SolverParams::from_lookup(get).unwrap(), SolverParams::default());
});

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_input_start_values_are_a_static_wire_at_a_support() {
        use actccs_model::catenary::{free_wire, ContactParams, Line, SpanParams};
        use actccs_model::pantograph::{f_static, static_equilibrium};
        let p = PantographParams::default();
        let d = p.derived();
        let line = Line::uniform(SpanParams { support_width: 0.0, ..SpanParams::default() });
        let wire = free_wire(&line.unwrap().wire_at(0.0), &ContactParams::default(), 0.0);
        assert_eq!((wire.h_wire, wire.z_wire, wire.k_wire), (5.5, 0.0, SUPPORT_STIFFNESS));
        let start = |name: &str| VARIABLES.iter().find(|v| v.name == name).unwrap().start;
        assert_eq!(start("h_wire"), actccs_fmi2::Start::Real(Some(wire.h_wire)));
        assert_eq!(start("Z_wire"), actccs_fmi2::Start::Real(Some(wire.z_wire)));
        assert_eq!(start("K_wire"), actccs_fmi2::Start::Real(Some(wire.k_wire)));
        let fs = f_static(&d, SUPPORT_STIFFNESS);
        assert!((STATIC_WIRE_FORCE - fs).abs() < 1e-12, "{fs}");
        // With these inputs held the static equilibrium is at rest: F_applied there is the
        // spring law's value at the equilibrium (F_static, Z_wire = 0 and z4 = 0 at a support).
        let u = PantographInputs {
            f_applied: STATIC_WIRE_FORCE,
            h_wire: 5.5,
            k_wire: SUPPORT_STIFFNESS,
            ..PantographInputs::default()
        };
        let s = static_equilibrium(&p, &d, &u).unwrap();
        let rates = actccs_model::pantograph::derivatives(&p, &d, &u, &s);
        assert!(rates.iter().all(|r| r.abs() < 1e-5), "{rates:?}");
    }
}
