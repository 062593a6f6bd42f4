//! The import layer (cosim/src/import) against our four packaged FMUs and hand-made broken
//! archives. Needs target/fmu/*.fmu: `cargo build --release` first.

use std::io::Write;
use std::path::{Path, PathBuf};

use actccs::import::{Causality, Fmu, ImportError, Status, VarType, Variability};
use zip::write::SimpleFileOptions;

mod common;
use common::fmu_path;

fn open(id: &str) -> Fmu {
    let path = fmu_path(id);
    Fmu::open(&path).unwrap_or_else(|e| panic!("opening {}: {e}", path.display()))
}

fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.description().variable(name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

/// Writes a zip with the given (name, content) entries into `dir`.
fn write_zip(dir: &Path, file: &str, entries: &[(&str, &[u8])]) -> PathBuf {
    let path = dir.join(file);
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    for (name, data) in entries {
        zip.start_file(*name, SimpleFileOptions::default()).unwrap();
        zip.write_all(data).unwrap();
    }
    zip.finish().unwrap();
    path
}

/// The modelDescription.xml of one of our FMUs, read from its archive.
fn description_xml(id: &str) -> Vec<u8> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu_path(id)).unwrap()).unwrap();
    let mut entry = zip.by_name("modelDescription.xml").unwrap();
    let mut xml = Vec::new();
    std::io::copy(&mut entry, &mut xml).unwrap();
    xml
}

#[test]
fn opens_our_four_fmus_and_parses_their_descriptions() {
    // (identifier, variables, known variable, its vr, causality, unit)
    let cases = [
        ("Catenary", 102, "Z_wire", 23, Causality::Output, Some("m")),
        ("Pantograph", 50, "m3", 0, Causality::Parameter, Some("kg")),
        ("HalfTrolleybus", 48, "x", 29, Causality::Output, Some("m")),
        ("PAIController", 52, "F_act", 32, Causality::Output, Some("N")),
    ];
    for (id, count, name, value_reference, causality, unit) in cases {
        let fmu = open(id);
        let md = fmu.description();
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.model_name, id);
        assert_eq!(md.co_simulation.model_identifier, id);
        assert!(md.guid.starts_with('{'), "{id}: guid {}", md.guid);
        assert!(
            md.co_simulation.can_get_and_set_fmu_state && md.co_simulation.can_serialize_fmu_state,
            "{id}"
        );
        assert!(md.co_simulation.can_handle_variable_communication_step_size, "{id}");
        assert!(!md.co_simulation.can_be_instantiated_only_once_per_process, "{id}");
        assert_eq!(md.default_experiment.as_ref().and_then(|d| d.step_size), Some(0.001), "{id}");
        assert_eq!(
            md.log_categories,
            ["logEvents", "logStatusWarning", "logStatusError", "logStatusFatal", "logCalls"],
            "{id}"
        );
        assert_eq!(md.variables.len(), count, "{id}");
        let v = md.variable(name).unwrap();
        assert_eq!(
            (v.value_reference, v.causality, v.var_type, v.unit.as_deref()),
            (value_reference, causality, VarType::Real, unit),
            "{id}.{name}"
        );
        let n_outputs = md.variables.iter().filter(|v| v.causality == Causality::Output).count();
        assert_eq!(md.outputs.len(), n_outputs, "{id}");
        assert!(fmu.path().join("binaries/linux64").join(format!("{id}.so")).is_file());
        assert_eq!(fmu.archive_path(), fmu_path(id));
    }
    let catenary = open("Catenary");
    let md = catenary.description();
    let names = |v: Vec<&actccs::import::ScalarVariable>| {
        v.iter().map(|v| v.name.clone()).collect::<Vec<_>>()
    };
    // With Model Exchange an output's knowns are the inputs and the continuous states (FMI 2.0
    // §2.2.8): every output lists the Catenary's two states (docs/model.md 3.8).
    assert_eq!(names(md.output_dependencies("Z_wire").unwrap()), ["x", "t_loss", "t_arcing"]);
    assert_eq!(
        names(md.output_dependencies("F_contact").unwrap()),
        ["x", "v", "z_head", "v_head", "F_static", "t_loss", "t_arcing"]
    );
    let wire_present = md.variable("wire_present").unwrap();
    assert_eq!(
        (wire_present.var_type, wire_present.variability),
        (VarType::Boolean, Variability::Discrete)
    );
    assert_eq!(md.variable("tension").unwrap().start.as_deref(), Some("10000.0"));
    // "> 0" declared as an inclusive minimum (docs/fmi.md: actccs_fmi2::POSITIVE_MIN).
    assert_eq!(md.variable("span_length").unwrap().min, Some(1e-300));
}

#[test]
fn resource_uri_points_into_the_unzipped_folder() {
    let fmu = open("Catenary");
    let uri = fmu.resource_uri();
    assert!(uri.starts_with("file:///") && uri.ends_with("/resources"), "{uri}");
    assert_eq!(
        uri,
        format!("file://{}", fmu.path().join("resources").display()),
        "no characters to escape in a temp path"
    );
}

/// Z_wire of the default line: the parabolic sag (g·ρ/(2·Tc))·(s² − s·L) at s = x mod L.
fn sag(x: f64) -> f64 {
    let (g, rho, tc, l) = (9.8, 0.95, 1e4, 30.0);
    let s = x.rem_euclid(l);
    g * rho / (2.0 * tc) * (s * s - s * l)
}

#[test]
fn two_catenary_instances_run_a_lifecycle_independently() {
    let fmu = open("Catenary");
    let (x, z_wire, wire_present, risk, line) = (
        vr(&fmu, "x"),
        vr(&fmu, "Z_wire"),
        vr(&fmu, "wire_present"),
        vr(&fmu, "risk"),
        vr(&fmu, "line"),
    );
    let mut a = fmu.instantiate("catenary_a", false).unwrap();
    let mut b = fmu.instantiate("catenary_b", true).unwrap();
    assert_eq!((a.name(), b.name()), ("catenary_a", "catenary_b"));
    b.set_string(&[line], &[r#"[{"spans": 100}]"#]).unwrap();

    let positions = [(7.5, 0.1), (22.0, 0.2)];
    for (slave, (x0, dx)) in [&mut a, &mut b].into_iter().zip(positions) {
        slave.setup_experiment(0.0, Some(1.0)).unwrap();
        slave.enter_initialization_mode().unwrap();
        slave.set_real(&[x], &[x0]).unwrap();
        slave.exit_initialization_mode().unwrap();
        let expected_line = if slave.name() == "catenary_b" { r#"[{"spans": 100}]"# } else { "" };
        assert_eq!(slave.get_string(&[line]).unwrap(), [expected_line]);
        let h = 0.01;
        for i in 0..10 {
            let t = i as f64 * h;
            slave.set_real(&[x], &[x0 + dx * (i + 1) as f64]).unwrap();
            slave.do_step(t, h).unwrap();
        }
        let mut out = [0.0];
        slave.get_real(&[z_wire], &mut out).unwrap();
        let x_end = x0 + dx * 10.0;
        assert!(
            (out[0] - sag(x_end)).abs() < 1e-12,
            "{}: Z_wire = {} at x = {x_end}, sag formula {}",
            slave.name(),
            out[0],
            sag(x_end)
        );
        let mut present = [false];
        slave.get_boolean(&[wire_present], &mut present).unwrap();
        assert!(present[0], "{}", slave.name());
        let mut rank = [-1];
        slave.get_integer(&[risk], &mut rank).unwrap();
        assert!((0..=5).contains(&rank[0]), "{}: risk {}", slave.name(), rank[0]);
        slave.terminate().unwrap();
    }
    // Logging off: nothing but warnings and errors would be logged; on: events.
    assert!(a.take_log().is_empty());
    let log = b.take_log();
    assert!(
        log.iter().any(|r| r.category == "logEvents" && r.message.contains("initialized")),
        "{log:?}"
    );
    assert!(log.iter().all(|r| r.instance == "catenary_b"));
    assert!(b.take_log().is_empty(), "a take empties the log");

    // Reset back to instantiated, and go again.
    a.reset().unwrap();
    a.setup_experiment(0.0, None).unwrap();
    a.enter_initialization_mode().unwrap();
    a.exit_initialization_mode().unwrap();
    a.do_step(0.0, 0.5).unwrap();
}

#[test]
fn pantograph_error_path_reports_the_fmu_messages() {
    let fmu = open("Pantograph");
    let m3 = vr(&fmu, "m3");
    let mut slave = fmu.instantiate("pantograph", true).unwrap();
    slave.set_debug_logging(true, &["logEvents", "logStatusError"]).unwrap();
    slave.setup_experiment(0.0, Some(1.0)).unwrap();
    let err = slave
        .set_real(&[m3], &[-1.0])
        .and_then(|_| slave.enter_initialization_mode())
        .and_then(|_| slave.exit_initialization_mode())
        .unwrap_err();
    assert_eq!(err.instance, "pantograph");
    assert!(matches!(err.status, Status::Error | Status::Discard), "{err}");
    assert!(
        !err.messages.is_empty() && err.messages.iter().any(|m| m.message.contains("m3")),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.starts_with(&format!(
            "instance 'pantograph': {} returned {}: ",
            err.function, err.status
        )),
        "{text}"
    );
    assert!(text.contains("m3"), "{text}");
    // Only the messages of the failing call are in the error; earlier ones stay in the log.
    assert!(err.messages.iter().all(|m| !m.message.contains("instance created")), "{err:?}");
    let log = slave.take_log();
    assert!(log.iter().any(|m| m.message.contains("instance created")), "{log:?}");
    assert!(
        log.iter().all(|m| !m.message.contains("m3 = -1")),
        "the error's messages were taken out of the log: {log:?}"
    );
}

#[test]
fn instantiate_errors_carry_the_reason() {
    let fmu = open("Catenary");
    let err = fmu.instantiate("", false).unwrap_err();
    assert_eq!((err.function, err.status), ("fmi2Instantiate", Status::Error));
    assert!(err.to_string().contains("instanceName"), "{err}");
    let err = fmu.instantiate("a\0b", false).unwrap_err();
    assert!(err.to_string().contains("NUL"), "{err}");
}

#[test]
fn fmu_state_round_trip() {
    let fmu = open("Pantograph");
    let (f_act, z_head, v_head, init_static) =
        (vr(&fmu, "F_act"), vr(&fmu, "z_head"), vr(&fmu, "v_head"), vr(&fmu, "init_static"));
    let start = |name: &str| {
        let mut s = fmu.instantiate(name, false).unwrap();
        s.setup_experiment(0.0, None).unwrap();
        // No wire in this test: start from the given (zero) displacements.
        s.set_boolean(&[init_static], &[false]).unwrap();
        s.enter_initialization_mode().unwrap();
        s.exit_initialization_mode().unwrap();
        let mut flag = [true];
        s.get_boolean(&[init_static], &mut flag).unwrap();
        assert!(!flag[0]);
        s
    };
    let h = 0.001;
    let run = |s: &mut actccs::import::Slave, from: usize, steps: usize| {
        for i in from..from + steps {
            s.set_real(&[f_act], &[200.0 * (i as f64 * 0.01).sin()]).unwrap();
            s.do_step(i as f64 * h, h).unwrap();
        }
        let mut out = [0.0; 2];
        s.get_real(&[z_head, v_head], &mut out).unwrap();
        out
    };
    let mut a = start("pantograph_a");
    let before = run(&mut a, 0, 20);
    let mut saved = a.get_fmu_state().unwrap();
    let after = run(&mut a, 20, 50);
    assert_ne!(before, after, "the head must move for the round trip to mean something");
    // Roll back and replay: the same result, bit for bit.
    a.set_fmu_state(&saved).unwrap();
    assert_eq!(run(&mut a, 20, 50), after);
    // Overwrite the saved state in place and roll back to the later point.
    a.update_fmu_state(&mut saved).unwrap();
    let later = run(&mut a, 70, 10);
    a.set_fmu_state(&saved).unwrap();
    assert_eq!(run(&mut a, 70, 10), later);

    // Serialize, deserialize into another instance, continue there.
    a.set_fmu_state(&saved).unwrap();
    let bytes = a.serialize_fmu_state(&saved).unwrap();
    assert!(!bytes.is_empty());
    let mut b = start("pantograph_b");
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).unwrap();
    assert_eq!(run(&mut b, 70, 10), later);

    // A state is only usable with the Slave that made it.
    let err = b.set_fmu_state(&saved).unwrap_err();
    assert!(err.to_string().contains("belongs to another instance"), "{err}");
    b.free_fmu_state(saved); // refused (not b's), noted in b's log
    assert!(b.take_log().iter().any(|r| r.message.contains("belongs to another instance")));
    b.free_fmu_state(restored);
    // A state never freed explicitly is freed when its Slave drops (the handle is inert).
    let _never_freed = a.get_fmu_state().unwrap();
    drop(a);
    drop(b);
}

#[test]
fn a_slave_can_move_to_another_thread_and_outlive_its_fmu() {
    fn assert_send<T: Send>(_: &T) {}
    let fmu = open("Catenary");
    let z_wire = vr(&fmu, "Z_wire");
    let mut slave = fmu.instantiate("mover", false).unwrap();
    // A point support (no fillet, docs/model.md E13), where the sag's closed form holds.
    slave.set_real(&[vr(&fmu, "support_width")], &[0.0]).unwrap();
    assert_send(&slave);
    let dir = fmu.path().to_path_buf();
    drop(fmu);
    assert!(dir.exists(), "the Slave keeps the unzipped FMU alive");
    let z = std::thread::spawn(move || {
        slave.setup_experiment(0.0, None).unwrap();
        slave.enter_initialization_mode().unwrap();
        slave.exit_initialization_mode().unwrap();
        slave.do_step(0.0, 0.1).unwrap();
        let mut out = [1.0];
        slave.get_real(&[z_wire], &mut out).unwrap();
        out[0]
    })
    .join()
    .unwrap();
    assert_eq!(z, sag(0.0));
    assert!(
        !dir.exists(),
        "{} must be removed once the Fmu and its Slaves are gone",
        dir.display()
    );
}

#[test]
fn the_temporary_folder_is_removed_on_drop() {
    let fmu = open("HalfTrolleybus");
    let dir = fmu.path().to_path_buf();
    assert!(dir.join("modelDescription.xml").is_file());
    drop(fmu);
    assert!(!dir.exists(), "{} still exists", dir.display());
}

#[test]
fn zip_entries_escaping_the_folder_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let pid = std::process::id();
    let escape = format!("../actccs-import-test-evil-{pid}");
    let absolute = format!("/tmp/actccs-import-test-abs-{pid}");
    for (file, entry) in [("dotdot.fmu", escape.as_str()), ("absolute.fmu", absolute.as_str())] {
        let path =
            write_zip(tmp.path(), file, &[("modelDescription.xml", b"<x/>"), (entry, b"evil")]);
        match Fmu::open(&path) {
            Err(ImportError::UnsafePath { path: p, entry: e }) => {
                assert_eq!((p.as_path(), e.as_str()), (path.as_path(), entry));
            }
            other => panic!("{file}: expected UnsafePath, got {other:?}"),
        }
    }
    assert!(!std::env::temp_dir().join(format!("actccs-import-test-evil-{pid}")).exists());
    assert!(!Path::new(&absolute).exists());

    // A symbolic link, even one pointing inside.
    let path = tmp.path().join("symlink.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    zip.add_symlink("binaries", "/etc", SimpleFileOptions::default()).unwrap();
    zip.finish().unwrap();
    let err = Fmu::open(&path).unwrap_err();
    assert!(
        matches!(&err, ImportError::UnsafePath { entry, .. } if entry == "binaries"),
        "{err:?}"
    );
    assert!(err.to_string().contains("symbolic link"), "{err}");
}

#[test]
fn not_a_zip_and_no_description() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("garbage.fmu");
    std::fs::write(&path, b"this is not a zip").unwrap();
    assert!(matches!(Fmu::open(&path), Err(ImportError::Zip { .. })));
    let err = Fmu::open(&tmp.path().join("missing.fmu")).unwrap_err();
    assert!(
        matches!(err, ImportError::Io { .. }) && err.to_string().contains("missing.fmu"),
        "{err}"
    );
    let path = write_zip(tmp.path(), "empty.fmu", &[("readme.txt", b"hi")]);
    let err = Fmu::open(&path).unwrap_err();
    assert!(
        matches!(err, ImportError::Invalid { .. })
            && err.to_string().contains("no modelDescription.xml"),
        "{err}"
    );
}

#[test]
fn malformed_model_description_gives_line_and_column() {
    let tmp = tempfile::tempdir().unwrap();
    let xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" guid=\"{g}\">\n  <CoSimulation modelIdentifier=\"M\">\n</fmiModelDescription>\n";
    let path = write_zip(tmp.path(), "malformed.fmu", &[("modelDescription.xml", xml.as_bytes())]);
    let err = Fmu::open(&path).unwrap_err();
    match &err {
        ImportError::Xml { path: p, line, column, message } => {
            assert_eq!(p, &path.join("modelDescription.xml"));
            assert_eq!(*line, 4, "{message}");
            assert!(*column >= 1);
        }
        other => panic!("expected Xml, got {other:?}"),
    }
    assert!(err.to_string().contains("malformed.fmu/modelDescription.xml:4:"), "{err}");

    // A Model-Exchange-only description is opened as Model Exchange (here its binary is
    // missing), and refused as Co-Simulation with a clear message.
    let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="g"><ModelExchange modelIdentifier="M"/></fmiModelDescription>"#;
    let path = write_zip(tmp.path(), "me.fmu", &[("modelDescription.xml", xml.as_bytes())]);
    let err = Fmu::open(&path).unwrap_err();
    assert!(matches!(err, ImportError::Library { .. }), "{err}");
    let err = Fmu::open_as(&path, Some(actccs::import::FmiType::CoSimulation)).unwrap_err();
    assert!(
        matches!(err, ImportError::Invalid { .. })
            && err.to_string().contains("declares no <CoSimulation>"),
        "{err}"
    );
}

#[test]
fn missing_binary_or_function_is_a_library_error() {
    let tmp = tempfile::tempdir().unwrap();
    let xml = description_xml("Catenary");
    let path = write_zip(
        tmp.path(),
        "windows_only.fmu",
        &[("modelDescription.xml", &xml), ("binaries/win64/Catenary.dll", b"MZ")],
    );
    let err = Fmu::open(&path).unwrap_err();
    match &err {
        ImportError::Library { path: p, message } => {
            assert_eq!(p, &path.join("binaries/linux64/Catenary.so"));
            assert!(message.contains("win64") && message.contains("linux64"), "{message}");
        }
        other => panic!("expected Library, got {other:?}"),
    }
    let path = write_zip(tmp.path(), "source_only.fmu", &[("modelDescription.xml", &xml)]);
    let err = Fmu::open(&path).unwrap_err();
    assert!(
        matches!(err, ImportError::Library { .. })
            && err.to_string().contains("no binaries/ folder"),
        "{err}"
    );

    // A real shared library without the FMI functions: the first missing one is named.
    let libm = [
        "/lib/x86_64-linux-gnu/libm.so.6",
        "/usr/lib/x86_64-linux-gnu/libm.so.6",
        "/lib64/libm.so.6",
    ]
    .into_iter()
    .find(|p| Path::new(p).is_file());
    if let Some(libm) = libm {
        let so = std::fs::read(libm).unwrap();
        let path = write_zip(
            tmp.path(),
            "no_symbols.fmu",
            &[("modelDescription.xml", &xml), ("binaries/linux64/Catenary.so", &so)],
        );
        let err = Fmu::open(&path).unwrap_err();
        assert!(
            matches!(err, ImportError::Library { .. })
                && err.to_string().contains("fmi2GetTypesPlatform is missing"),
            "{err}"
        );
    }
}

/// Counts the allocations the importer makes on this thread while `COUNTING` is set. (The FMU
/// binaries have their own allocator instance and are not counted.)
mod counting {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    thread_local! {
        pub static COUNTING: Cell<bool> = const { Cell::new(false) };
        pub static COUNT: Cell<usize> = const { Cell::new(0) };
    }

    pub struct Counter;

    // SAFETY: forwards to the system allocator; only bumps a thread-local counter besides.
    unsafe impl GlobalAlloc for Counter {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            if COUNTING.with(Cell::get) {
                COUNT.with(|c| c.set(c.get() + 1));
            }
            // SAFETY: same contract as ours.
            unsafe { System.alloc(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            // SAFETY: same contract as ours.
            unsafe { System.dealloc(ptr, layout) }
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            if COUNTING.with(Cell::get) {
                COUNT.with(|c| c.set(c.get() + 1));
            }
            // SAFETY: same contract as ours.
            unsafe { System.realloc(ptr, layout, new_size) }
        }
    }

    /// The number of allocations `f` makes on this thread.
    pub fn allocations(f: impl FnOnce()) -> usize {
        COUNT.with(|c| c.set(0));
        COUNTING.with(|c| c.set(true));
        f();
        COUNTING.with(|c| c.set(false));
        COUNT.with(Cell::get)
    }
}

#[global_allocator]
static ALLOCATOR: counting::Counter = counting::Counter;

#[test]
fn steady_state_calls_do_not_allocate() {
    let fmu = open("Catenary");
    let inputs = ["x", "v", "z_head", "v_head", "F_static"].map(|n| vr(&fmu, n));
    let outputs = ["F_applied", "F_contact", "Z_wire", "K_wire", "gap"].map(|n| vr(&fmu, n));
    let (flags, counts) =
        (["wire_present", "contact"].map(|n| vr(&fmu, n)), ["risk", "n_arcs"].map(|n| vr(&fmu, n)));
    let mut slave = fmu.instantiate("hot", false).unwrap();
    slave.setup_experiment(0.0, None).unwrap();
    slave.enter_initialization_mode().unwrap();
    slave.exit_initialization_mode().unwrap();
    let (mut reals, mut bools, mut ints) = ([0.0; 5], [false; 2], [0; 2]);
    let mut step = |slave: &mut actccs::import::Slave, i: usize| {
        let h = 1e-3;
        let x = 10.0 * i as f64 * h;
        slave.set_real(&inputs, &[x, 10.0, -0.01, 0.0, 80.0]).unwrap();
        slave.set_boolean(&[], &[]).unwrap();
        slave.do_step(i as f64 * h, h).unwrap();
        slave.get_real(&outputs, &mut reals).unwrap();
        slave.get_boolean(&flags, &mut bools).unwrap();
        slave.get_integer(&counts, &mut ints).unwrap();
    };
    step(&mut slave, 0); // warms the reusable buffers
    let n = counting::allocations(|| (1..1000).for_each(|i| step(&mut slave, i)));
    assert_eq!(n, 0, "allocations in 999 steady-state steps");
    // The counter does count: get_string returns owned strings.
    let line = vr(&fmu, "line");
    assert!(counting::allocations(|| drop(slave.get_string(&[line]).unwrap())) > 0);
    assert!(reals.iter().all(|v| v.is_finite()));
}
