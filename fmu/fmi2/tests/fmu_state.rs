//! FMU states: get/set/free, serialization and the refusal of every blob or pointer that is not
//! a valid state.

mod common;

use std::ptr::null_mut;

use actccs_fmi2::guid::fnv1a;
use common::*;

const H: f64 = 0.01;

/// The FMU's time, which accumulates the step sizes, equals `t` up to rounding.
#[track_caller]
fn assert_time(fmu: &Fmu, t: f64) {
    assert!((fmu.time() - t).abs() < 1e-12, "time {} != {t}", fmu.time());
}

/// An instance with non-default parameters and an input, initialized and stepped `n` times.
fn stepped(name: &str, n: usize) -> Fmu {
    let fmu = Fmu::new(name);
    fmu.expect_ok(fmu.set_real(&[Var::K, Var::D, Var::U], &[7.0, 0.3, 0.25]));
    fmu.expect_ok(fmu.set_integer(&[Var::Substeps], &[5]));
    fmu.init();
    fmu.run(0.0, H, n);
    fmu
}

#[test]
fn get_set_round_trip_continues_bit_for_bit() {
    let uninterrupted = stepped("a", 150);
    let reference = {
        let f = stepped("a", 50);
        f.run(50.0 * H, H, 100)
    };
    let fmu = stepped("a", 50);
    let state = fmu.get_state();
    let first = fmu.run(50.0 * H, H, 100);
    assert_eq!(first, reference);
    fmu.expect_ok(fmu.set_state(state));
    assert_time(&fmu, 50.0 * H);
    assert_eq!(fmu.integer(Var::Steps), 50);
    let second = fmu.run(50.0 * H, H, 100);
    assert_eq!(second, first);
    // And against the uninterrupted run's last 100 outputs.
    let bits = |f: &Fmu| {
        let [y, dy] = f.reals([Var::Y, Var::Dy]);
        (y.to_bits(), dy.to_bits())
    };
    assert_eq!(bits(&uninterrupted), *second.last().unwrap());
    // A third time, from a state set twice in a row.
    fmu.expect_ok(fmu.set_state(state));
    fmu.expect_ok(fmu.set_state(state));
    assert_eq!(fmu.run(50.0 * H, H, 100), first);
    assert!(fmu.errors().is_empty());
}

#[test]
fn uninterrupted_run_matches_state_restored_run() {
    let whole = {
        let f = Fmu::new("b");
        f.expect_ok(f.set_real(&[Var::K, Var::D, Var::U], &[7.0, 0.3, 0.25]));
        f.expect_ok(f.set_integer(&[Var::Substeps], &[5]));
        f.init();
        f.run(0.0, H, 150)
    };
    let fmu = stepped("b", 50);
    let state = fmu.get_state();
    fmu.run(50.0 * H, H, 30); // wander off
    fmu.expect_ok(fmu.set_real(&[Var::U], &[-3.0]));
    fmu.run(80.0 * H, H, 10);
    fmu.expect_ok(fmu.set_state(state));
    assert_eq!(fmu.real(Var::U), 0.25, "inputs are part of the state");
    assert_eq!(fmu.run(50.0 * H, H, 100), whole[50..]);
}

#[test]
fn get_into_an_existing_state_overwrites_it() {
    let fmu = stepped("over", 10);
    let mut state = fmu.get_state();
    let original = state;
    fmu.run(10.0 * H, H, 20);
    let expected = fmu.run(30.0 * H, H, 5);
    fmu.expect_ok(fmu.set_state(state));
    fmu.run(10.0 * H, H, 20);
    fmu.expect_ok(fmu.get_state_into(&mut state));
    assert_eq!(state, original, "the same state object is reused");
    fmu.run(30.0 * H, H, 7);
    fmu.expect_ok(fmu.set_state(state));
    assert_time(&fmu, 30.0 * H);
    assert_eq!(fmu.run(30.0 * H, H, 5), expected);
    // A pointer that is not ours in *FMUstate is refused, not written through.
    let mut junk = Box::new([7u64; 4]);
    let mut foreign = junk.as_mut_ptr() as fmi2FMUstate;
    fmu.expect_error(
        fmu.get_state_into(&mut foreign),
        &["fmi2GetFMUstate", "neither NULL nor a state of this instance"],
    );
    assert_eq!(*junk, [7; 4]);
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2GetFMUstate(fmu.c, null_mut()) },
        &["fmi2GetFMUstate", "must not be NULL"],
    );
}

#[test]
fn serialize_deserialize_round_trip_also_into_a_second_instance() {
    let fmu = stepped("ser", 40);
    let state = fmu.get_state();
    let blob = fmu.serialize(state);
    assert!(blob.starts_with(b"ACTCCSS1"));
    let reference = fmu.run(40.0 * H, H, 100);
    fmu.run(140.0 * H, H, 3);

    // Into the same instance, as a new state.
    let mut restored = null_mut();
    fmu.expect_ok(fmu.deserialize_into(&blob, &mut restored));
    assert!(!restored.is_null() && restored != state);
    fmu.expect_ok(fmu.set_state(restored));
    assert_eq!(fmu.run(40.0 * H, H, 100), reference);
    // Re-serializing the restored state gives the same bytes.
    assert_eq!(fmu.serialize(restored), blob);
    // Deserialize over an existing state of ours: overwritten in place.
    let mut over = fmu.get_state();
    let before = over;
    fmu.expect_ok(fmu.deserialize_into(&blob, &mut over));
    assert_eq!(over, before);
    fmu.expect_ok(fmu.set_state(over));
    assert_eq!(fmu.run(40.0 * H, H, 100), reference);

    // Into a second, fresh instance of the same model (never initialized, default parameters).
    let other = Fmu::new("second");
    let mut s2 = null_mut();
    other.expect_ok(other.deserialize_into(&blob, &mut s2));
    other.expect_ok(other.set_state(s2));
    assert_time(&other, 40.0 * H);
    assert_eq!(other.reals([Var::K, Var::D, Var::U]), [7.0, 0.3, 0.25]);
    assert_eq!(other.integer(Var::Substeps), 5);
    assert_eq!(other.run(40.0 * H, H, 100), reference);
    // Into a second instance that is in the middle of something else.
    let busy = stepped("busy", 3);
    let mut s3 = null_mut();
    busy.expect_ok(busy.deserialize_into(&blob, &mut s3));
    busy.expect_ok(busy.set_state(s3));
    assert_eq!(busy.run(40.0 * H, H, 100), reference);
    assert!(fmu.errors().is_empty() && other.errors().is_empty() && busy.errors().is_empty());
}

#[track_caller]
fn refused_blob(fmu: &Fmu, blob: &[u8], needles: &[&str]) {
    let mut s = null_mut();
    fmu.expect_error(
        fmu.deserialize_into(blob, &mut s),
        &[&["fmi2DeSerializeFMUstate"], needles].concat(),
    );
    assert!(s.is_null(), "a state was created from a bad blob");
}

/// Rewrites the checksum so that only the content check can catch a change.
fn reseal(blob: &mut [u8]) {
    let n = blob.len() - 8;
    let sum = fnv1a(&blob[..n], 0);
    blob[n..].copy_from_slice(&sum.to_le_bytes());
}

#[test]
fn corrupted_blobs_are_refused() {
    let fmu = stepped("corrupt", 20);
    let state = fmu.get_state();
    let blob = fmu.serialize(state);
    let expected = {
        let f = stepped("corrupt", 20);
        f.run(20.0 * H, H, 10)
    };

    // Every prefix.
    for n in 0..blob.len() {
        refused_blob(&fmu, &blob[..n], &[]);
    }
    // Too long.
    let mut long = blob.clone();
    long.push(0);
    refused_blob(&fmu, &long, &["1 trailing bytes"]);
    // Every single byte flipped (all bits, and the lowest bit).
    for i in 0..blob.len() {
        for mask in [0xff, 0x01] {
            let mut bad = blob.clone();
            bad[i] ^= mask;
            refused_blob(&fmu, &bad, &[]);
        }
    }
    // Empty, also with a NULL pointer.
    refused_blob(&fmu, &[], &["truncated"]);
    let mut s = null_mut();
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2DeSerializeFMUstate(fmu.c, std::ptr::null(), 0, &mut s) },
        &["truncated"],
    );
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2DeSerializeFMUstate(fmu.c, std::ptr::null(), 10, &mut s) },
        &["serializedState must not be NULL"],
    );
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe {
            fmi2DeSerializeFMUstate(fmu.c, blob.as_ptr() as *const fmi2Byte, blob.len(), null_mut())
        },
        &["FMUstate must not be NULL"],
    );
    // Someone else's blob.
    refused_blob(&fmu, b"this is not an FMU state at all, but long enough", &["bad magic"]);

    // A different identifier (same length), checksum recomputed.
    let id_at = 8 + 4;
    assert_eq!(&blob[id_at..id_at + 14], b"TestOscillator");
    let mut other_id = blob.clone();
    other_id[id_at..id_at + 14].copy_from_slice(b"BestOscillator");
    reseal(&mut other_id);
    refused_blob(&fmu, &other_id, &["belongs to FMU \"BestOscillator\", not \"TestOscillator\""]);
    // A different GUID, checksum recomputed.
    let guid_at = id_at + 14 + 4;
    assert_eq!(blob[guid_at], b'{');
    let mut other_guid = blob.clone();
    other_guid[guid_at + 1] ^= 0x01;
    reseal(&mut other_guid);
    refused_blob(&fmu, &other_guid, &["another version of TestOscillator"]);
    // A changed payload with a valid checksum either decodes to something consistent or is
    // refused; the state code byte out of range is refused.
    let mut payload = blob.clone();
    let n = payload.len();
    payload[n - 8 - 1] = 0x7f; // init_dirty: postcard bool must be 0 or 1
    reseal(&mut payload);
    refused_blob(&fmu, &payload, &["cannot decode"]);
    // A payload that decodes but holds a model its FMU could not be in (Model::check_restored):
    // the model's x (the first f64 of the payload with y's bits) made NaN.
    let x = fmu.real(Var::Y).to_le_bytes();
    let at = blob.windows(8).position(|w| w == x).expect("the model's x is in the payload");
    let mut forged = blob.clone();
    forged[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    reseal(&mut forged);
    refused_blob(&fmu, &forged, &["the state is not one this FMU can be in: x = NaN"]);

    // Through all of this the instance kept working, and its state is intact.
    fmu.expect_ok(fmu.set_state(state));
    assert_eq!(fmu.run(20.0 * H, H, 10), expected);
}

#[test]
fn serialize_size_mismatch_and_bad_arguments() {
    let fmu = stepped("size", 5);
    let state = fmu.get_state();
    let mut size = 0usize;
    // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
    // passed, or deliberately not FMU states (the FMU looks those up before using them).
    fmu.expect_ok(unsafe { fmi2SerializedFMUstateSize(fmu.c, state, &mut size) });
    assert!(size > 16);
    for wrong in [0, 1, size - 1, size + 1, 10 * size] {
        let mut buffer = vec![0xaau8; wrong.max(1)];
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        let s = unsafe {
            fmi2SerializeFMUstate(fmu.c, state, buffer.as_mut_ptr() as *mut fmi2Byte, wrong)
        };
        fmu.expect_error(
            s,
            &["fmi2SerializeFMUstate", &format!("size = {wrong}"), &format!("needs {size} bytes")],
        );
        assert!(buffer.iter().all(|b| *b == 0xaa), "written although refused");
    }
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2SerializeFMUstate(fmu.c, state, null_mut(), size) },
        &["serializedState must not be NULL"],
    );
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2SerializedFMUstateSize(fmu.c, state, null_mut()) },
        &["size must not be NULL"],
    );
    let mut buffer = vec![0u8; size];
    let not_a_state = buffer.as_mut_ptr() as fmi2FMUstate;
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2SerializedFMUstateSize(fmu.c, not_a_state, &mut size) },
        &["not a live state of this instance"],
    );
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe {
            fmi2SerializeFMUstate(fmu.c, not_a_state, buffer.as_mut_ptr() as *mut fmi2Byte, size)
        },
        &["not a live state of this instance"],
    );
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2SerializedFMUstateSize(fmu.c, null_mut(), &mut size) },
        &["not a live state"],
    );
}

#[test]
fn set_state_refuses_pointers_that_are_not_live_states_of_this_instance() {
    let a = stepped("a", 5);
    let b = stepped("b", 7);
    let mut freed = a.get_state();
    let freed_value = freed;
    a.expect_ok(a.free_state(&mut freed));
    assert!(freed.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
    a.expect_error(
        a.set_state(freed_value),
        &["fmi2SetFMUstate", "not a live state of this instance"],
    );
    a.expect_error(a.set_state(null_mut()), &["fmi2SetFMUstate", "not a live state"]);
    let mut of_b = b.get_state();
    a.expect_error(a.set_state(of_b), &["fmi2SetFMUstate", "not a live state"]);
    let mut junk = Box::new([0u8; 256]);
    a.expect_error(a.set_state(junk.as_mut_ptr() as fmi2FMUstate), &["not a live state"]);
    a.expect_error(a.set_state(b.c), &["not a live state"]);
    // Freeing another instance's state through this one is refused and leaves it alive.
    let of_b_value = of_b;
    a.expect_error(a.free_state(&mut of_b), &["fmi2FreeFMUstate", "not a live state"]);
    assert_eq!(of_b, of_b_value);
    // Freeing a freed one again (by its old value) is refused.
    let mut again = freed_value;
    a.expect_error(a.free_state(&mut again), &["fmi2FreeFMUstate", "not a live state"]);
    // The refused calls changed nothing.
    assert_eq!(a.integer(Var::Steps), 5);
    b.expect_ok(b.set_state(of_b));
    b.expect_ok(b.free_state(&mut of_b));
    assert!(of_b.is_null());
}

#[test]
fn free_state_of_null_is_ok() {
    let fmu = Fmu::new("free");
    let mut s: fmi2FMUstate = null_mut();
    fmu.expect_ok(fmu.free_state(&mut s));
    assert!(s.is_null());
    let mut real = fmu.get_state();
    fmu.expect_ok(fmu.free_state(&mut real));
    assert!(real.is_null());
    fmu.expect_ok(fmu.free_state(&mut real));
    fmu.expect_error(
        // SAFETY: `fmu.c` is a live instance; the other pointers are NULL, locals holding the size
        // passed, or deliberately not FMU states (the FMU looks those up before using them).
        unsafe { fmi2FreeFMUstate(fmu.c, null_mut()) },
        &["fmi2FreeFMUstate", "must not be NULL"],
    );
}

#[test]
fn states_restore_the_life_state_and_survive_reset() {
    let fmu = Fmu::new("life");
    // A state taken in Instantiated: setting it later makes the instance Instantiated again.
    let early = fmu.get_state();
    fmu.init();
    let stepping = fmu.get_state();
    fmu.run(0.0, H, 10);
    let expected = fmu.run(10.0 * H, H, 10);
    fmu.expect_ok(fmu.set_state(early));
    fmu.expect_error(fmu.do_step(0.0, H), &["illegal call in state Instantiated"]);
    fmu.init();
    fmu.run(0.0, H, 10);
    // Recovery from the Error state with a state taken before (FMI 2.0 §2.1.3).
    let before = fmu.get_state();
    fmu.expect_ok(fmu.reset());
    fmu.expect_ok(fmu.set_real(&[Var::ExplodeAt], &[0.0]));
    fmu.init();
    assert_eq!(fmu.do_step(0.0, H), fmi2Error);
    fmu.clear_logs();
    fmu.expect_ok(fmu.set_state(before));
    assert_eq!(fmu.run(10.0 * H, H, 10), expected);
    // States survived the reset, and one from StepComplete still works.
    fmu.expect_ok(fmu.set_state(stepping));
    fmu.run(0.0, H, 2);
    // Getting and setting in Terminated.
    fmu.expect_ok(fmu.terminate());
    let terminated = fmu.get_state();
    fmu.expect_ok(fmu.set_state(before));
    fmu.run(10.0 * H, H, 1);
    fmu.expect_ok(fmu.set_state(terminated));
    fmu.expect_error(fmu.do_step(2.0 * H, H), &["illegal call in state Terminated"]);
    // Logging settings are not part of a state.
    assert!(fmu.errors().is_empty());
}

#[test]
fn many_states_are_freed_with_the_instance() {
    let fmu = stepped("many", 1);
    let mut states = Vec::new();
    for _ in 0..50 {
        states.push(fmu.get_state());
        fmu.run(fmu.time(), H, 1);
    }
    for (i, s) in states.iter().enumerate().rev().step_by(7) {
        fmu.expect_ok(fmu.set_state(*s));
        assert_eq!(fmu.integer(Var::Steps) as usize, i + 1);
    }
    // The rest are freed by fmi2FreeInstance (Drop); nothing to observe but no crash/leak check.
}
