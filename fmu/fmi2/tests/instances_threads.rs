//! Instances are independent: side by side in one thread, and one per thread concurrently.

mod common;

use std::sync::{Arc, Barrier};
use std::thread;

use common::*;

const H: f64 = 0.005;
const N: usize = 400;

fn params(i: usize) -> (f64, f64, f64) {
    (1.0 + i as f64 * 1.7, 0.05 * i as f64, 0.1 * i as f64 - 0.3)
}

#[test]
fn two_instances_side_by_side_are_independent() {
    let alone_a = solo_run("a", 3.0, 0.1, 0.0, N, H);
    let alone_b = solo_run("b", 11.0, 0.7, 2.0, N, H);
    assert_ne!(alone_a, alone_b);

    let a = Fmu::new("a");
    let b = Fmu::new("b");
    // Interleave everything: parameters, initialization, steps, logs.
    a.expect_ok(a.set_real(&[Var::K, Var::D], &[3.0, 0.1]));
    b.expect_ok(b.set_real(&[Var::K, Var::D, Var::U], &[11.0, 0.7, 2.0]));
    a.expect_ok(a.setup(0.0, None));
    b.expect_ok(b.setup(0.0, None));
    b.expect_ok(b.enter_init());
    a.expect_ok(a.enter_init());
    a.expect_ok(a.exit_init());
    b.expect_ok(b.exit_init());
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for i in 0..N {
        let t = i as f64 * H;
        if i % 3 == 0 {
            rb.extend(b.run(t, H, 1));
            ra.extend(a.run(t, H, 1));
        } else {
            ra.extend(a.run(t, H, 1));
            rb.extend(b.run(t, H, 1));
        }
        if i == N / 2 {
            // An error in one instance is reported to its own logger only.
            b.expect_error(b.do_step(0.0, H), &["currentCommunicationPoint"]);
            assert!(a.logs().is_empty());
        }
    }
    assert_eq!(ra, alone_a);
    assert_eq!(rb, alone_b);
    assert_eq!(a.integer(Var::Steps), N as i32);
    assert_eq!(b.integer(Var::Steps), N as i32);

    // A state of one is not a state of the other, and freeing one leaves the other alone.
    let s = a.get_state();
    b.expect_error(b.set_state(s), &["not a live state"]);
    drop(a);
    b.run(N as f64 * H, H, 1);
}

#[test]
fn eight_threads_give_exactly_the_serial_results() {
    const THREADS: usize = 8;
    let serial: Vec<_> = (0..THREADS)
        .map(|i| {
            let (k, d, u) = params(i);
            solo_run(&format!("t{i}"), k, d, u, N, H)
        })
        .collect();
    for i in 1..THREADS {
        assert_ne!(serial[i], serial[0]);
    }

    let barrier = Arc::new(Barrier::new(THREADS));
    let handles: Vec<_> = (0..THREADS)
        .map(|i| {
            let barrier = Arc::clone(&barrier);
            thread::spawn(move || {
                let (k, d, u) = params(i);
                let fmu = Fmu::new(&format!("t{i}"));
                fmu.expect_ok(fmu.set_real(&[Var::K, Var::D, Var::U], &[k, d, u]));
                fmu.init();
                barrier.wait();
                let mut out = Vec::with_capacity(N);
                for j in 0..N {
                    out.extend(fmu.run(j as f64 * H, H, 1));
                    if j % 50 == 0 {
                        // FMU states and logging under concurrency too.
                        let mut s = fmu.get_state();
                        let _ = fmu.serialize(s);
                        fmu.expect_ok(fmu.set_state(s));
                        fmu.expect_ok(fmu.free_state(&mut s));
                        fmu.expect_error(fmu.do_step(-1.0, H), &["currentCommunicationPoint = -1"]);
                    }
                    thread::yield_now();
                }
                assert!(fmu.logs().iter().all(|r| r.instance == format!("t{i}")));
                out
            })
        })
        .collect();
    let parallel: Vec<_> =
        handles.into_iter().map(|h| h.join().expect("thread panicked")).collect();
    for i in 0..THREADS {
        assert_eq!(parallel[i], serial[i], "thread {i}");
    }
}

#[test]
fn an_instance_can_move_between_threads() {
    let expected = solo_run("mover", 5.0, 0.2, 1.0, 60, H);
    let fmu = Fmu::new("mover");
    fmu.expect_ok(fmu.set_real(&[Var::K, Var::D, Var::U], &[5.0, 0.2, 1.0]));
    fmu.init();
    let mut fmu = fmu;
    let mut got = Vec::new();
    for part in 0..3 {
        let (f, out) = thread::spawn(move || {
            let out = fmu.run(part as f64 * 20.0 * H, H, 20);
            (fmu, out)
        })
        .join()
        .unwrap();
        fmu = f;
        got.extend(out);
    }
    // Communication points from `part * 20 * H` differ from the accumulated time only by
    // rounding, which the layer accepts.
    assert_eq!(got, expected);
}
