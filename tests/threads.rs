//! 8 threads, each stepping its own instances of our four real FMUs (one shared library per
//! FMU, as a master loads it), give exactly the serial results, bit for bit. Needs
//! target/fmu/*.fmu (`cargo build --release`).

use actccs::import::{Causality, Fmu, VarType};

mod common;
use common::fmu_path;

const STEPS: usize = 400;
const THREADS: usize = 8;
const FMUS: [&str; 4] = ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"];

/// The inputs at step k: start values with a small wiggle, the catenary's head travelling.
fn inputs(fmu: &Fmu, k: usize) -> (Vec<u32>, Vec<f64>) {
    let t = k as f64 * 1e-3;
    fmu.description()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.var_type == VarType::Real)
        .enumerate()
        .map(|(i, v)| {
            let start: f64 = v.start.as_deref().and_then(|s| s.parse().ok()).unwrap_or(0.0);
            let value = match v.name.as_str() {
                "x" => 20.0 * t,
                "K_wire" => 2000.0,
                _ => start + 1e-3 * (7.0 * t + i as f64).sin(),
            };
            (v.value_reference, value)
        })
        .unzip()
}

/// Every Real, Integer and Boolean output after each step, as bits.
fn run(fmus: &[Fmu], tag: &str) -> Vec<Vec<u64>> {
    let mut slaves: Vec<_> = fmus
        .iter()
        .map(|f| f.instantiate(&format!("{tag}-{}", f.description().model_name), false).unwrap())
        .collect();
    let outputs: Vec<(Vec<u32>, Vec<u32>, Vec<u32>)> = fmus
        .iter()
        .map(|f| {
            let of = |t: VarType| {
                f.description()
                    .variables
                    .iter()
                    .filter(|v| v.causality == Causality::Output && v.var_type == t)
                    .map(|v| v.value_reference)
                    .collect()
            };
            (of(VarType::Real), of(VarType::Integer), of(VarType::Boolean))
        })
        .collect();
    for (f, s) in fmus.iter().zip(&mut slaves) {
        let (vrs, values) = inputs(f, 0);
        s.set_real(&vrs, &values).unwrap();
        s.setup_experiment(0.0, None).unwrap();
        s.enter_initialization_mode().unwrap();
        s.exit_initialization_mode().unwrap();
    }
    let mut traces = vec![Vec::new(); fmus.len()];
    for k in 0..STEPS {
        // The FMUs interleaved, so that the threads' calls into each library overlap.
        for (j, (f, s)) in fmus.iter().zip(&mut slaves).enumerate() {
            let (vrs, values) = inputs(f, k);
            s.set_real(&vrs, &values).unwrap();
            s.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            let (r, i, b) = &outputs[j];
            let (mut rv, mut iv, mut bv) =
                (vec![0.0; r.len()], vec![0; i.len()], vec![false; b.len()]);
            s.get_real(r, &mut rv).unwrap();
            s.get_integer(i, &mut iv).unwrap();
            s.get_boolean(b, &mut bv).unwrap();
            traces[j].extend(
                rv.iter()
                    .map(|x| x.to_bits())
                    .chain(iv.iter().map(|x| *x as u64))
                    .chain(bv.iter().map(|x| u64::from(*x))),
            );
        }
    }
    traces
}

#[test]
fn eight_threads_give_the_serial_results_bit_for_bit() {
    let fmus: Vec<Fmu> = FMUS.iter().map(|id| Fmu::open(&fmu_path(id)).unwrap()).collect();
    let serial = run(&fmus, "serial");
    // The runs are not trivial: the outputs move.
    for (id, trace) in FMUS.iter().zip(&serial) {
        let n = trace.len() / STEPS;
        assert!(trace[..n] != trace[trace.len() - n..], "{id}: the outputs never changed");
    }
    let parallel: Vec<Vec<Vec<u64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|i| {
                let fmus = &fmus;
                scope.spawn(move || run(fmus, &format!("thread{i}")))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, traces) in parallel.iter().enumerate() {
        for (id, (got, want)) in FMUS.iter().zip(traces.iter().zip(&serial)) {
            assert!(
                got == want,
                "thread {i}, {id}: differs from the serial run at value {:?}",
                got.iter().zip(want).position(|(a, b)| a != b)
            );
        }
    }
}
