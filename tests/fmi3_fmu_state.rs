//! FMU states of FMI 3.0 instances through the importer (`AnySlave`, as the master and the
//! tests of the FMI 2.0 FMUs use them): fmi3GetFMUState/SetFMUState/FreeFMUState and
//! fmi3SerializedFMUStateSize/SerializeFMUState/DeserializeFMUState on our four FMI 3.0 FMUs
//! (target/fmu3) and on a C FMU of another exporter (tests/fixtures/check3_fmu.c, built here),
//! and the refusals: a state of another instance (of either standard), an FMU that does not
//! declare canGetAndSetFMUState (tests/fixtures/arrays3_fmu.c).

mod common;

use std::path::Path;

use actccs::import::{AnyFmu, AnySlave, Causality, VarType};

const H: f64 = 1e-3;

fn start(fmu: &AnyFmu, name: &str) -> AnySlave {
    let mut s = fmu.instantiate(name, false).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

/// (inputs with their start values, outputs) among the scalar Float64 variables.
fn reals(fmu: &AnyFmu) -> (Vec<(u32, f64)>, Vec<u32>) {
    let md = fmu.description();
    let real = |c: Causality| {
        md.variables.iter().filter(move |v| v.var_type == VarType::Real && v.causality == c)
    };
    let inputs = real(Causality::Input)
        .map(|v| (v.value_reference, v.start.as_deref().map_or(0.0, |s| s.parse().unwrap())))
        .collect();
    (inputs, real(Causality::Output).map(|v| v.value_reference).collect())
}

/// Steps `from..from + n`, the inputs moving about their start values (the same at the same
/// step, whichever run), and the outputs' bits after each step.
fn run(s: &mut AnySlave, fmu: &AnyFmu, from: usize, n: usize) -> Vec<Vec<u64>> {
    let (inputs, outputs) = reals(fmu);
    let (vrs, starts): (Vec<u32>, Vec<f64>) = inputs.into_iter().unzip();
    let mut trace = Vec::new();
    for i in from..from + n {
        let t = i as f64 * H;
        let u: Vec<f64> = starts
            .iter()
            .enumerate()
            .map(|(k, &x)| x * (1.0 + 1e-3 * (40.0 * t + k as f64).sin()) + 1e-4 * (25.0 * t).sin())
            .collect();
        s.set_real(&vrs, &u).unwrap();
        s.do_step(t, H).unwrap();
        let mut y = vec![0.0; outputs.len()];
        s.get_real(&outputs, &mut y).unwrap();
        trace.push(y.iter().map(|v| v.to_bits()).collect());
    }
    trace
}

/// Save at step 100, step on, restore and replay; carry the serialized state into a second
/// instance and continue there: both bit for bit. The trace after the state differs from the
/// one before it, so a restore that did nothing would fail.
fn round_trip(fmu: &AnyFmu) {
    let mut a = start(fmu, "a");
    let before = run(&mut a, fmu, 0, 100);
    let mut saved = a.get_fmu_state().unwrap();
    let after = run(&mut a, fmu, 100, 100);
    assert_ne!(before.last(), after.last(), "{}: the outputs move", fmu.description().model_name);
    a.set_fmu_state(&saved).unwrap();
    assert_eq!(run(&mut a, fmu, 100, 100), after, "replayed bit for bit");

    let bytes = a.serialize_fmu_state(&saved).unwrap();
    assert!(!bytes.is_empty());
    let mut b = start(fmu, "b");
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).unwrap();
    assert_eq!(run(&mut b, fmu, 100, 100), after, "continued in another instance bit for bit");

    // A state of another instance is refused by name, and nothing is called.
    let err = a.set_fmu_state(&restored).unwrap_err().to_string();
    assert!(err.contains("fmi3SetFMUState") && err.contains("another instance"), "{err}");
    b.free_fmu_state(restored);

    // Saving into the existing state (the rollback pattern) and freeing it.
    a.update_fmu_state(&mut saved).unwrap();
    let now = run(&mut a, fmu, 200, 20);
    a.set_fmu_state(&saved).unwrap();
    assert_eq!(run(&mut a, fmu, 200, 20), now, "updated state replayed");
    a.free_fmu_state(saved);
    assert!(a.take_log().iter().all(|r| !r.message.contains("another instance")));
}

#[test]
fn our_fmi3_fmus_restore_and_carry_their_fmu_state() {
    for id in ["Pantograph", "Catenary", "HalfTrolleybus", "PAIController"] {
        let fmu = AnyFmu::open(&common::fmu3_path(id)).unwrap();
        assert!(fmu.fmi3_description().is_some(), "{id} opened as FMI 3.0");
        round_trip(&fmu);
    }
}

fn fixture(dir: &Path, source: &str, xml: &str, identifier: &str) -> AnyFmu {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let xml = std::fs::read_to_string(root.join(xml)).unwrap();
    AnyFmu::open(&common::c_fmu3(dir, source, identifier, &xml)).unwrap()
}

#[test]
fn a_c_fmu3_of_another_exporter_restores_and_carries_its_fmu_state() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fixture(tmp.path(), "check3_fmu.c", "check3_fmu.xml", "Check3");
    round_trip(&fmu);

    // Its serialized state is its magic number and values: a forged one is its error, named.
    let mut s = start(&fmu, "forged");
    let err = s.deserialize_fmu_state(&[0u8; 8]).unwrap_err().to_string();
    assert!(err.contains("fmi3DeserializeFMUState"), "{err}");
}

#[test]
fn states_do_not_cross_instances_of_the_two_standards() {
    let two = AnyFmu::open(&common::fmu_path("PAIController")).unwrap();
    let three = AnyFmu::open(&common::fmu3_path("PAIController")).unwrap();
    let (mut s2, mut s3) = (start(&two, "fmi2"), start(&three, "fmi3"));
    let (x2, x3) = (s2.get_fmu_state().unwrap(), s3.get_fmu_state().unwrap());
    let err = s3.set_fmu_state(&x2).unwrap_err().to_string();
    assert!(err.contains("fmi3SetFMUState") && err.contains("another instance"), "{err}");
    let err = s2.set_fmu_state(&x3).unwrap_err().to_string();
    assert!(err.contains("fmi2SetFMUstate") && err.contains("another instance"), "{err}");
    s2.free_fmu_state(x2);
    s3.free_fmu_state(x3);
}

#[test]
fn an_fmu3_without_can_get_and_set_fmu_state_is_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fixture(tmp.path(), "arrays3_fmu.c", "arrays3_fmu.xml", "Arrays3");
    let mut s = start(&fmu, "arrays");
    let err = s.get_fmu_state().unwrap_err().to_string();
    assert!(
        err.contains("fmi3GetFMUState")
            && err.contains("Arrays3 does not declare canGetAndSetFMUState"),
        "{err}"
    );
    let err = s.deserialize_fmu_state(&[1, 2, 3]).unwrap_err().to_string();
    assert!(err.contains("does not declare canGetAndSetFMUState"), "{err}");
}
