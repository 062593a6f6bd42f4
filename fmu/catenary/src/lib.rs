//! The Catenary FMU (docs/model.md §3): the overhead wire under the pantograph head — sag, stiffness,
//! line layout with wire-free gaps and rigid hardware — the contact law, and the gap, arcing and
//! de-wirement monitors.
//!
//! The wire is massless, so there is no state to integrate: each fmi2DoStep evaluates the
//! contact law with the inputs held over the step (docs/model.md §2: outputs that depend on inputs
//! are computed inside fmi2DoStep) and samples the monitors at the step's end.

use actccs_fmi2::{
    declare_variables, Array, Context, EventUpdate, MeInfo, Model, ModelError, ModelInfo,
    StepError, Variable,
};
use actccs_fmu_glue::{lookup, parameters};
use actccs_model::bounce::{BounceParams, BounceState};
use actccs_model::catenary::{
    contact_from, contact_step, ContactInputs, ContactModel, ContactOutputs, ContactParams,
    ContactState, Line, LineParams, MonitorParams, Monitors, SpanParams,
};
use actccs_model::error::require_finite;
use actccs_model::wire::setup::{WireModel, WireSetup};
use actccs_model::wire::window::WireParams;
use serde::{Deserialize, Serialize};

mod dynamic;
mod me;

const ALL_INPUTS: &[&str] = &["x", "v", "z_head", "v_head", "F_static"];
const POSITION: &[&str] = &["x"];

declare_variables! {
    pub enum Var in VARIABLES {
        ..(parameters!(SpanParams)),
        // ContactParams row by row: the struct's order is the FMU state's, this is the XML's.
        ..(parameters!(ContactParams, "H_cw")),
        ..(parameters!(ContactParams, "c_w")),
        ..(parameters!(ContactParams, "contact_model")),
        ..(parameters!(LineParams)),
        ..(parameters!(ContactParams, "capture_height")),
        ..(parameters!(MonitorParams)),
        X = Variable::input("x", 0.0).unit("m").describe("Position of the pantograph head along the line"),
        V = Variable::input("v", 0.0).unit("m/s").describe("Travel speed"),
        ZHead = Variable::input("z_head", 0.0).unit("m").describe("Head displacement (pantograph.z_head)"),
        VHead = Variable::input("v_head", 0.0).unit("m/s").describe("Head velocity"),
        FStatic = Variable::input("F_static", 0.0).unit("N").describe("Static uplift at the current wire point (E3.2.18)"),
        FApplied = Variable::output("F_applied").unit("N").depends_on(ALL_INPUTS).describe("Force of the wire on the head"),
        FContact = Variable::output("F_contact").unit("N").depends_on(ALL_INPUTS).describe("Physical contact force, >= 0"),
        FRaw = Variable::output("F_raw").unit("N").depends_on(ALL_INPUTS).describe("Kelvin-Voigt force before the unilateral limit"),
        FS = Variable::output("F_s").unit("N").depends_on(&["x", "z_head", "F_static"]).describe("Spring part of the contact force (sign of the penetration)"),
        ZWire = Variable::output("Z_wire").unit("m").depends_on(POSITION).describe("Free wire sag Zc at x (E3.2.1)"),
        DZWire = Variable::output("dZ_wire").unit("1").depends_on(POSITION).describe("Wire slope Zc' at x"),
        VWire = Variable::output("v_wire").unit("m/s").depends_on(&["x", "v"]).describe("Vertical speed of the wire point under the head, v*Zc'"),
        KWire = Variable::output("K_wire").unit("N/m").depends_on(POSITION).describe("Wire stiffness Kc at x (E3.2.2 with E1)"),
        HWire = Variable::output("h_wire").unit("m").depends_on(POSITION).describe("Free wire height above the road"),
        ZTouch = Variable::output("z_touch").unit("m").depends_on(&["x", "F_static"]).describe("Head position at which contact begins"),
        WirePresent = Variable::boolean_output("wire_present").depends_on(POSITION).describe("Whether there is wire at x"),
        ContactOut = Variable::boolean_output("contact").depends_on(ALL_INPUTS).describe("F_contact > 0"),
        Gap = Variable::output("gap").unit("m").display_unit("mm").depends_on(&["x", "z_head", "F_static"]).describe("Distance from the head to the free wire"),
        Risk = Variable::integer_output("risk").depends_on(ALL_INPUTS).describe("Risk rank (Table 4.4.1): 0 contact, 1 arcing, 2, 3 de-wirement possible, 4 critical, 5 extreme or de-wired"),
        Dewired = Variable::boolean_output("dewired").depends_on(ALL_INPUTS).describe("The head is above the wire where there is wire (no force; risk 5)"),
        NSeparations = Variable::integer_output("n_separations").depends_on(ALL_INPUTS).describe("Separations counted since monitor_from"),
        NArcs = Variable::integer_output("n_arcs").depends_on(ALL_INPUTS).describe("Arcs (separations and re-contacts) since monitor_from"),
        TLoss = Variable::output("t_loss").unit("s").depends_on(ALL_INPUTS).describe("Time without contact since monitor_from"),
        TArcing = Variable::output("t_arcing").unit("s").depends_on(ALL_INPUTS).describe("Time without contact within the arcing gap since monitor_from"),
        GapMax = Variable::output("gap_max").unit("m").display_unit("mm").depends_on(ALL_INPUTS).describe("Largest gap since monitor_from"),
        // The wire's rows one by one: WireParams' order is the FMU state's, this is the XML's.
        ..(parameters!(WireSetup, "wire_model")),
        ..(parameters!(WireParams, "k_contact")),
        ..(parameters!(WireSetup, "c_contact")),
        ..(parameters!(WireParams, "wire_damping")),
        ..(parameters!(WireParams, "wire_element")),
        ..(parameters!(WireParams, "wire_spans_behind"..)),
        ..(parameters!(WireSetup, "monitor_x1")),
        ..(parameters!(WireSetup, "monitor_x2")),
        ..(parameters!(WireSetup, "monitor_x3")),
        WHead = Variable::output("w_head").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: displacement of the wire under the head from its static sag"),
        SupportX = Variable::output("support_x").unit("m").depends_on(POSITION).describe("wire_model 1: the support nearest the head"),
        SupportUplift = Variable::output("support_uplift").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: uplift of the support nearest the head"),
        WMonitor1 = Variable::output("w_monitor1").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at monitor_x1"),
        WMonitor2 = Variable::output("w_monitor2").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at monitor_x2"),
        WMonitor3 = Variable::output("w_monitor3").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at monitor_x3"),
        ..(parameters!(WireSetup, "shape_spacing")),
        WShape01 = Variable::output("w_shape01").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 15*shape_spacing"),
        WShape02 = Variable::output("w_shape02").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 14*shape_spacing"),
        WShape03 = Variable::output("w_shape03").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 13*shape_spacing"),
        WShape04 = Variable::output("w_shape04").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 12*shape_spacing"),
        WShape05 = Variable::output("w_shape05").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 11*shape_spacing"),
        WShape06 = Variable::output("w_shape06").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 10*shape_spacing"),
        WShape07 = Variable::output("w_shape07").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 9*shape_spacing"),
        WShape08 = Variable::output("w_shape08").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 8*shape_spacing"),
        WShape09 = Variable::output("w_shape09").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 7*shape_spacing"),
        WShape10 = Variable::output("w_shape10").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 6*shape_spacing"),
        WShape11 = Variable::output("w_shape11").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 5*shape_spacing"),
        WShape12 = Variable::output("w_shape12").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 4*shape_spacing"),
        WShape13 = Variable::output("w_shape13").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 3*shape_spacing"),
        WShape14 = Variable::output("w_shape14").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 2*shape_spacing"),
        WShape15 = Variable::output("w_shape15").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x - 1*shape_spacing"),
        WShape16 = Variable::output("w_shape16").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 0*shape_spacing"),
        WShape17 = Variable::output("w_shape17").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 1*shape_spacing"),
        WShape18 = Variable::output("w_shape18").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 2*shape_spacing"),
        WShape19 = Variable::output("w_shape19").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 3*shape_spacing"),
        WShape20 = Variable::output("w_shape20").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 4*shape_spacing"),
        WShape21 = Variable::output("w_shape21").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 5*shape_spacing"),
        WShape22 = Variable::output("w_shape22").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 6*shape_spacing"),
        WShape23 = Variable::output("w_shape23").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 7*shape_spacing"),
        WShape24 = Variable::output("w_shape24").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 8*shape_spacing"),
        WShape25 = Variable::output("w_shape25").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 9*shape_spacing"),
        WShape26 = Variable::output("w_shape26").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 10*shape_spacing"),
        WShape27 = Variable::output("w_shape27").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 11*shape_spacing"),
        WShape28 = Variable::output("w_shape28").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 12*shape_spacing"),
        WShape29 = Variable::output("w_shape29").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 13*shape_spacing"),
        WShape30 = Variable::output("w_shape30").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 14*shape_spacing"),
        WShape31 = Variable::output("w_shape31").unit("m").depends_on(ALL_INPUTS).describe("wire_model 1: wire displacement at x + 15*shape_spacing"),
        ..(parameters!(BounceParams)),
        BouncePhase = Variable::integer_output("bounce_phase").depends_on(ALL_INPUTS).describe("contact_model 2: 0 sliding, 1 flight, 2 contact (the restitution model's phase; 0 otherwise)"),
        DC = Variable::output("D_c").unit("m").display_unit("mm").discrete().depends_on(ALL_INPUTS).describe("contact_model 2: bounce deflection D_c = u+ * dT of the last bouncing impact (E4.2.11)"),
        BounceDuration = Variable::output("bounce_duration").unit("s").discrete().depends_on(ALL_INPUTS).describe("contact_model 2: contact duration dT = pi/omega_d of the last bouncing impact (E4.2.4-E4.2.5)"),
        UImpact = Variable::output("u_impact").unit("m/s").discrete().depends_on(ALL_INPUTS).describe("contact_model 2: approach velocity (dz4/dt + V_nv)+ of the last bouncing impact (E4.2.9)"),
        NImpacts = Variable::integer_output("n_impacts").depends_on(ALL_INPUTS).describe("contact_model 2: impacts so far (the gap closing in flight, bouncing or sticking)"),
        // Model Exchange's derivatives of t_loss and t_arcing (docs/model.md §3.8), after the
        // Co-Simulation variables so that their value references stay as they were.
        LossRate = Variable::local("loss_rate").unit("1").describe("Model Exchange: d t_loss/dt, 1 while the monitors count and the head is off the wire, else 0"),
        ArcingRate = Variable::local("arcing_rate").unit("1").describe("Model Exchange: d t_arcing/dt, 1 while off the wire within the arcing gap and counting, else 0"),
    }
}

/// The part of a Catenary instance that is not FMI bookkeeping.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct CatenaryFmu {
    /// Built at initialization from the parameters; `None` before.
    setup: Option<Setup>,
    monitors: Monitors,
    /// Wire seen at the last evaluation and de-wired (docs/model.md §3.4).
    state: Option<ContactState>,
    /// The dynamic wire (`wire_model` = 1); `None` with the quasi-static wire.
    dynamic: Option<dynamic::Dynamic>,
    /// The restitution model's phase, clock and last impact (`contact_model` = 2; stays at its
    /// default otherwise).
    bounce: BounceState,
    /// Model Exchange's frozen modes (docs/model.md §3.8); unused by Co-Simulation.
    modes: me::Modes,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Setup {
    line: Line,
    contact: ContactParams,
    bounce: BounceParams,
    monitor_from: f64,
}

impl Setup {
    fn from_parameters(ctx: &Context<'_>) -> Result<Setup, ModelError> {
        let mut get = lookup::<CatenaryFmu>(ctx.values);
        let line = Line::from_lookup(&mut get)?;
        let contact = ContactParams::from_lookup(&mut get)?;
        let bounce = BounceParams::from_lookup(&mut get)?;
        let monitor_from = MonitorParams::from_lookup(&mut get)?.monitor_from;
        let setup = Setup { line, contact, bounce, monitor_from };
        setup.validate()?;
        Ok(setup)
    }

    /// The line validates itself when it is built (also from an FMU state); the rest here.
    fn validate(&self) -> Result<(), ModelError> {
        self.contact.validate()?;
        self.bounce.validate()?;
        Ok(require_finite("monitor_from", self.monitor_from)?)
    }

    fn evaluate(&self, ctx: &Context<'_>, state: &ContactState) -> ContactOutputs {
        let inputs = inputs(ctx);
        contact_from(&self.line.wire_at(inputs.x), &self.contact, &inputs, state)
    }

    /// One step of the quasi-static wire (the law, and the restitution automaton with
    /// `contact_model` = 2).
    fn step(
        &self,
        ctx: &Context<'_>,
        state: &ContactState,
        bounce: &mut BounceState,
        h: f64,
    ) -> ContactOutputs {
        contact_step(&self.line, &self.contact, &self.bounce, &inputs(ctx), state, bounce, h)
    }
}

fn inputs(ctx: &Context<'_>) -> ContactInputs {
    let v = &ctx.values;
    ContactInputs {
        x: v.real(Var::X),
        v: v.real(Var::V),
        z_head: v.real(Var::ZHead),
        v_head: v.real(Var::VHead),
        f_static: v.real(Var::FStatic),
    }
}

actccs_fmu_glue::output_copy! {
    /// The physics' outputs into the output variables.
    fn copy_outputs(
        out: ContactOutputs {
            Var::FApplied => f_applied,
            Var::FContact => f_contact,
            Var::FRaw => f_raw,
            Var::FS => f_s,
            Var::ZWire => z_wire,
            Var::DZWire => dz_wire,
            Var::VWire => v_wire,
            Var::KWire => k_wire,
            Var::HWire => h_wire,
            Var::ZTouch => z_touch,
            Var::WirePresent => wire_present,
            Var::ContactOut => contact,
            Var::Gap => gap,
            Var::Risk => risk,
            Var::Dewired => dewired,
        },
        monitors: Monitors {
            Var::NSeparations => n_separations,
            Var::NArcs => n_arcs,
            Var::TLoss => t_loss,
            Var::TArcing => t_arcing,
            Var::GapMax => gap_max,
        }
    )
}

/// The physics' outputs and the restitution automaton's (derived values, not field copies).
fn write_outputs(
    ctx: &mut Context<'_>,
    out: &ContactOutputs,
    monitors: &Monitors,
    bounce: &BounceState,
) {
    copy_outputs(ctx, out, monitors);
    let v = &mut ctx.values;
    let last = bounce.last_impact;
    v.set_integer(Var::BouncePhase, bounce.phase.code());
    v.set_real(Var::DC, last.map_or(0.0, |i| i.d_c));
    v.set_real(Var::BounceDuration, last.map_or(0.0, |i| i.duration));
    v.set_real(Var::UImpact, last.map_or(0.0, |i| i.u_plus));
    v.set_integer(Var::NImpacts, bounce.impacts as i32);
}

impl Model for CatenaryFmu {
    const INFO: ModelInfo = actccs_fmu_glue::model_info!(
        "Catenary",
        "ACTCCS trolleybus overhead wire: sag, varying stiffness, line layout, unilateral/bilateral contact law, gap and de-wirement monitors"
    );
    const VARIABLES: &'static [Variable] = VARIABLES;
    /// FMI 3.0 shows the wire-shape outputs as the one array they are.
    const ARRAYS: &'static [Array] = &[Array {
        name: "w_shape",
        first: "w_shape01",
        len: actccs_model::wire::setup::SHAPE_POINTS,
        description: "wire_model 1: wire displacement at x + (k - 16)*shape_spacing for element \
                      k = 1..31 (FMI 2.0: w_shape01..w_shape31)",
    }];

    fn initialize(&mut self, ctx: &mut Context<'_>, last: bool) -> Result<(), ModelError> {
        let setup = Setup::from_parameters(ctx)?;
        self.dynamic = None;
        self.bounce = BounceState::default();
        let wire_setup = dynamic::wire_setup(ctx)?;
        let dynamic_wire = wire_setup.wire_model == WireModel::Dynamic;
        if dynamic_wire && setup.contact.model == ContactModel::Restitution {
            return Err(ModelError::new(
                "contact_model = 2 (restitution) needs wire_model = 0: the thesis's bounce model is \
                 written for its massless wire (E4.2.12)",
            ));
        }
        let out = if dynamic_wire {
            let now = inputs(ctx);
            let wire = dynamic::Dynamic::from_parameters(
                ctx,
                &wire_setup,
                &setup.line,
                setup.contact,
                &now,
            )?;
            let out = wire.outputs(&setup.line, &now);
            wire.write(ctx, &out, now.x);
            self.dynamic = Some(wire);
            out.contact
        } else {
            dynamic::write_wire_outputs(ctx, &Default::default(), [0.0; dynamic::MONITORS]);
            // A run starts wired: a pantograph initialized under the wire rests on it, and the
            // values the importer is still propagating are no arrival at the wire.
            setup.evaluate(ctx, &ContactState::WIRED)
        };
        self.state = Some(ContactState::start(&out));
        self.monitors = Monitors::default();
        write_outputs(ctx, &out, &self.monitors, &self.bounce);
        if last {
            ctx.event(&format!(
                "initialized at x = {}: wire present = {}, Z_wire = {:.6} m, K_wire = {:.1} N/m",
                ctx.values.real(Var::X),
                out.wire_present,
                out.z_wire,
                out.k_wire
            ));
        }
        self.setup = Some(setup);
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context<'_>, time: f64, h: f64) -> Result<(), StepError> {
        let setup =
            self.setup.as_ref().ok_or_else(|| ModelError::new("stepping before initialization"))?;
        let state = self.state.unwrap_or(ContactState::WIRED);
        let out = match self.dynamic.as_mut() {
            Some(wire) => {
                let now = inputs(ctx);
                let out = wire.step(&setup.line, &now, h)?;
                // The outputs are at the step's end, the head extrapolated there.
                wire.write(ctx, &out, now.x + now.v * h);
                out.contact
            }
            None => setup.step(ctx, &state, &mut self.bounce, h),
        };
        if out.dewired && !state.dewired {
            ctx.warning(&format!(
                "de-wired at t = {time} s, x = {} m: the head arrived {:.3} m above the wire",
                ctx.values.real(Var::X),
                out.gap
            ));
        }
        self.state = Some(ContactState::after(&out));
        self.monitors.sample(time + h, h, setup.monitor_from, &out);
        write_outputs(ctx, &out, &self.monitors, &self.bounce);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), ModelError> {
        self.setup.as_ref().map_or(Ok(()), Setup::validate)
    }

    /// The quasi-static wire's monitors' times as the two states, and everything that switches
    /// as indicators (docs/model.md §3.8).
    const MODEL_EXCHANGE: Option<MeInfo> = Some(MeInfo {
        states: &[("t_loss", "loss_rate"), ("t_arcing", "arcing_rate")],
        event_indicators: actccs_model::catenary::ME_INDICATORS,
        // Seconds of a run.
        nominals: &[1.0, 1.0],
    });

    fn me_evaluate(
        &mut self,
        ctx: &mut Context<'_>,
        time: f64,
        indicators: &mut [f64],
    ) -> Result<(), ModelError> {
        let setup = me_setup(&self.setup, &self.dynamic, "evaluating")?;
        let out = me_outputs(setup, self, ctx, time);
        let monitors = me::monitors_now(ctx, &self.monitors, &self.modes, out.gap);
        write_outputs(ctx, &out, &monitors, &self.bounce);
        let [loss, arcing] = self.modes.rates();
        ctx.values.set_real(Var::LossRate, loss);
        ctx.values.set_real(Var::ArcingRate, arcing);
        me::indicators(ctx, &setup.line, &self.modes, &out, indicators);
        Ok(())
    }

    fn me_event_update(
        &mut self,
        ctx: &mut Context<'_>,
        time: f64,
    ) -> Result<EventUpdate, ModelError> {
        let setup = me_setup(&self.setup, &self.dynamic, "an event")?;
        let mut state = self.state.unwrap_or(ContactState::WIRED);
        let contact_end = (setup.contact.model == ContactModel::Restitution)
            .then(|| {
                let law = setup.evaluate(ctx, &state);
                let (modes, bounce) = (&mut self.modes, &mut self.bounce);
                me::bounce_event(
                    &law,
                    bounce,
                    modes,
                    &setup.bounce,
                    &setup.line,
                    &inputs(ctx),
                    time,
                )
            })
            .flatten();
        let out = me_outputs(setup, self, ctx, time);
        let mut update =
            me::update(ctx, time, setup, &out, &mut state, &mut self.monitors, &mut self.modes);
        self.state = Some(state);
        // The earlier of monitor_from and the bounce contact's end.
        update.next_time = match (update.next_time, contact_end) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        Ok(update)
    }
}

/// Model Exchange's outputs at `time`: the law at the inputs with the contact's memory, in the
/// restitution automaton's phase with `contact_model` = 2.
fn me_outputs(setup: &Setup, fmu: &CatenaryFmu, ctx: &Context<'_>, time: f64) -> ContactOutputs {
    let law = setup.evaluate(ctx, &fmu.state.unwrap_or(ContactState::WIRED));
    if setup.contact.model != ContactModel::Restitution {
        return law;
    }
    let now = inputs(ctx);
    me::bounce_outputs(law, &fmu.bounce, &fmu.modes, &setup.line, &setup.contact, &now, time)
}

/// The setup, for a Model Exchange call (`what` for the error before initialization), if the
/// Model Exchange side has this model ([`me::check_supported`]).
fn me_setup<'a>(
    setup: &'a Option<Setup>,
    dynamic: &Option<dynamic::Dynamic>,
    what: &str,
) -> Result<&'a Setup, ModelError> {
    let setup =
        setup.as_ref().ok_or_else(|| ModelError::new(format!("{what} before initialization")))?;
    let wire = if dynamic.is_some() { WireModel::Dynamic } else { WireModel::QuasiStatic };
    me::check_supported(wire)?;
    Ok(setup)
}

actccs_fmi2::export_fmu!(CatenaryFmu);

// The tables' rows.
actccs_fmu_glue::contract_tests!(CatenaryFmu, parameters: SpanParams::PARAMETERS.len() + LineParams::PARAMETERS.len() + ContactParams::PARAMETERS.len() + BounceParams::PARAMETERS.len() + MonitorParams::PARAMETERS.len() + WireSetup::PARAMETERS.len() + WireParams::PARAMETERS.len(), |get| {
    // The table's start values are the physics crate's defaults.
    let line = Line::from_lookup(get).unwrap();
    assert_eq!(line, Line::uniform(actccs_model::catenary::SpanParams::default()).unwrap());
    assert_eq!(ContactParams::from_lookup(get).unwrap(), ContactParams::default());
    assert_eq!(BounceParams::from_lookup(get).unwrap(), BounceParams::default());
    assert_eq!(MonitorParams::from_lookup(get).unwrap(), MonitorParams::default());
    assert_eq!(WireSetup::from_lookup(get).unwrap(), WireSetup::default());
    assert_eq!(WireParams::from_lookup(get).unwrap(), WireParams::default());
});
