//! The dynamic checks, in groups that each run in one child process: the binary, the
//! lifecycle, the illegal calls of one state, the FMU states.

use super::drive::{Driver, FmuState};
use super::driver::{enable_trace, succeeded, trace, unchoose, Target};
use super::table::TESTED;
use super::Finding;
use crate::import::raw::{RawLoadError, RawStatus};

/// Every group of an FMI 2.0 FMU, in report order.
pub fn all() -> Vec<String> {
    all_of(false)
}

/// Every group of an FMI 2.0 or (`fmi3`) FMI 3.0 FMU, in report order: one illegal-call group
/// per state the checker drives an FMU into, named after the standard's state.
pub fn all_of(fmi3: bool) -> Vec<String> {
    let states: Vec<&str> = if fmi3 {
        super::fmi3::driver::TESTED.iter().map(|s| s.name()).collect()
    } else {
        TESTED.iter().map(|s| s.name()).collect()
    };
    let mut g = vec!["binary".to_string(), "lifecycle".to_string()];
    g.extend(states.iter().map(|s| format!("illegal:{s}")));
    g.push("fmustate".into());
    g
}

/// The check ids a group reports, in order.
pub fn planned(group: &str) -> Vec<String> {
    if let Some(me) = group.strip_prefix(super::me::GROUP_PREFIX) {
        return super::me::planned(me);
    }
    let ids: &[&str] = match group {
        "binary" => &["binary.symbols", "binary.version"],
        "lifecycle" => &[
            "lifecycle.instantiate",
            "lifecycle.run",
            "lifecycle.reset-repeat",
            "lifecycle.two-instances",
            "lifecycle.free",
        ],
        "fmustate" => &[
            "fmustate.get-set",
            "fmustate.serialize",
            "fmustate.other-instance",
            "fmustate.truncated",
            "fmustate.corrupted",
        ],
        g => {
            if let Some(state) = g.strip_prefix("illegal:") {
                return vec![format!("illegal.{state}")];
            }
            &[]
        }
    };
    ids.iter().map(|s| s.to_string()).collect()
}

/// Emits a finding, and in a child prints it for the parent.
pub struct Sink<'e> {
    pub emit: &'e mut dyn FnMut(Finding),
    /// The ids emitted so far (without the prefix).
    pub emitted: Vec<String>,
    /// Put before every id emitted and announced: "me." for the Model Exchange checks of an
    /// FMU that may also be checked as Co-Simulation with the same groups.
    pub prefix: &'static str,
}

impl<'e> Sink<'e> {
    pub fn new(emit: &'e mut dyn FnMut(Finding)) -> Sink<'e> {
        Sink { emit, emitted: Vec::new(), prefix: "" }
    }

    pub(crate) fn put(&mut self, mut f: Finding) {
        self.emitted.push(f.id.clone());
        f.id = format!("{}{}", self.prefix, f.id);
        (self.emit)(f)
    }

    /// Announces the check about to run (the parent attributes a crash to it).
    pub(crate) fn begin(&self, id: &str) {
        trace(&format!("BEGIN {}{id}", self.prefix));
    }

    /// After an unexpected error: fail the first of `ids` not reported yet, skip the others.
    pub(crate) fn fail_rest(&mut self, ids: &[&str], error: &str) {
        let mut first = true;
        for id in ids {
            if self.emitted.iter().any(|e| e == id) {
                continue;
            }
            if first {
                self.put(Finding::fail(id, error));
                first = false;
            } else {
                self.put(Finding::skip(id, format!("not run after an earlier failure: {error}")));
            }
        }
    }

    pub(crate) fn skip_rest(&mut self, ids: &[&str], reason: &str) {
        for id in ids {
            self.put(Finding::skip(id, reason));
        }
    }
}

/// Why a check is skipped: the FMU cannot be brought into `state` (e.g. its initialization
/// fails with the start values given).
fn unreachable(state: &str, error: &str) -> String {
    format!("cannot bring the FMU into {state} (see lifecycle.run): {error}")
}

/// Runs one group against an unpacked FMU of either standard.
pub fn run(group: &str, unpacked: &super::Unpacked, start_values: &[String], sink: &mut Sink<'_>) {
    if let Some(me) = group.strip_prefix(super::me::GROUP_PREFIX) {
        super::me::run(me, unpacked, start_values, sink);
        return;
    }
    let md = &unpacked.md;
    if md.is_fmi3() {
        let library = unpacked.load3();
        let target = library.as_ref().map(|l| {
            let mut t = super::fmi3::driver::Target3::new(l, md, unpacked.resource_path());
            t.start_values = start_values.to_vec();
            t
        });
        let version = library.as_ref().map(|l| (l.version(), String::new()));
        run_with(group, target, version, super::fmi3::instance::REQUIRED_COUNT, sink);
        torn_down(library);
        return;
    }
    let library = unpacked.load();
    let target = library.as_ref().map(|raw| {
        let mut t = Target::new(raw, md, unpacked.resource_uri());
        t.start_values = start_values.to_vec();
        t
    });
    let version = library.as_ref().map(|raw| raw.version_and_platform());
    run_with(group, target, version, 34, sink);
    torn_down(library);
}

/// Every instance is freed and every finding printed: what follows is the library's own
/// teardown (its destructors run on unloading or, for a library that cannot be unloaded, at the
/// process's exit), which the parent tells apart from an FMI call.
pub(crate) fn torn_down<L>(library: L) {
    trace(TEARDOWN);
    drop(library);
}

/// Runs one group with a driver, or the reason there is none. `version` is what the library
/// says of its version (FMI 2.0: and types platform); `functions` how many it exports.
pub(crate) fn run_with<D: Driver>(
    group: &str,
    target: Result<D, &RawLoadError>,
    version: Result<(String, String), &RawLoadError>,
    functions: usize,
    sink: &mut Sink<'_>,
) {
    let target = match (group, target) {
        ("binary", Err(e)) => {
            sink.put(Finding::fail("binary.symbols", format!("the library {e}")));
            sink.put(Finding::skip("binary.version", "the library is not usable"));
            return;
        }
        (_, Err(e)) => {
            for id in planned(group) {
                sink.put(Finding::skip(&id, format!("the library {e}")));
            }
            return;
        }
        (_, Ok(t)) => t,
    };
    if group == "binary" {
        binary::<D>(version.unwrap_or_default(), functions, sink);
        return;
    }
    // Only the lifecycle group reports a failing instantiation; the others skip.
    if group != "lifecycle" {
        match target.instantiate() {
            Ok(instance) => {
                trace("fmi2FreeInstance");
                drop(instance);
            }
            Err(e) => {
                for id in planned(group) {
                    sink.put(Finding::skip(
                        &id,
                        format!("cannot instantiate (see lifecycle.instantiate): {e}"),
                    ));
                }
                return;
            }
        }
    }
    match group {
        "lifecycle" => lifecycle(&target, sink),
        "fmustate" => fmu_state(&target, sink),
        g => match g
            .strip_prefix("illegal:")
            .and_then(|name| D::TESTED.iter().copied().find(|s| D::state_name(*s) == name))
        {
            Some(state) => illegal(&target, state, sink),
            None => sink.put(Finding::fail(&format!("group.{g}"), "unknown check group")),
        },
    }
}

/// binary.symbols and binary.version.
fn binary<D: Driver>(version: (String, String), functions: usize, sink: &mut Sink<'_>) {
    let prefix = D::PREFIX;
    let fmi3 = prefix == "fmi3";
    sink.put(Finding::pass(
        "binary.symbols",
        format!(
            "loads and exports all {functions} FMI {} {} functions",
            if fmi3 { "3.0" } else { "2.0" },
            D::INTERFACE
        ),
    ));
    sink.begin("binary.version");
    trace(&format!("{prefix}GetVersion"));
    let (version, platform) = version;
    let ok =
        if fmi3 { version.starts_with("3.") } else { version == "2.0" && platform == "default" };
    let said = if fmi3 {
        format!("fmi3GetVersion \"{version}\"")
    } else {
        format!("fmi2GetVersion \"{version}\", fmi2GetTypesPlatform \"{platform}\"")
    };
    if ok {
        sink.put(Finding::pass("binary.version", said));
    } else {
        let expected = if fmi3 { "\"3.0\"" } else { "\"2.0\", \"default\"" };
        sink.put(Finding::fail("binary.version", format!("{said} (expected {expected})")));
    }
}

/// The first difference between two traces of outputs, or None.
fn first_difference<D: Driver>(
    t: &D,
    a: &[Vec<String>],
    b: &[Vec<String>],
    what: &str,
) -> Option<String> {
    let names = t.output_names();
    if a.len() != b.len() {
        return Some(format!("{what}: {} steps vs {}", a.len(), b.len()));
    }
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        if let Some(i) = (0..x.len().min(y.len())).find(|&i| x[i] != y[i]) {
            return Some(format!(
                "{what}: output {} differs after step {}: {} vs {}",
                names.get(i).map_or("?", |s| s.as_str()),
                k + 1,
                x[i],
                y[i]
            ));
        }
    }
    None
}

fn lifecycle<D: Driver>(t: &D, sink: &mut Sink<'_>) {
    let rest =
        ["lifecycle.run", "lifecycle.reset-repeat", "lifecycle.two-instances", "lifecycle.free"];
    sink.begin("lifecycle.instantiate");
    let mut inst = match t.instantiate() {
        Ok(i) => {
            sink.put(Finding::pass(
                "lifecycle.instantiate",
                format!(
                    "{}Instantiate accepts the modelDescription's {}",
                    D::PREFIX,
                    token_name::<D>()
                ),
            ));
            i
        }
        Err(e) => {
            sink.put(Finding::fail(
                "lifecycle.instantiate",
                format!("with {} {}: {e}", token_name::<D>(), t.guid()),
            ));
            sink.skip_rest(&rest, "cannot instantiate (see lifecycle.instantiate)");
            return;
        }
    };
    let n = t.run_length(50);
    sink.begin("lifecycle.run");
    let first = match t.full_run(&mut inst, n) {
        Ok(r) => {
            let ended = if r.steps.len() < n {
                format!(
                    " (the FMU ended the simulation after {} steps, a legal end)",
                    r.steps.len()
                )
            } else {
                String::new()
            };
            sink.put(Finding::pass(
                "lifecycle.run",
                format!(
                    "setup, initialization, {n} steps of {} s reading {} outputs, terminate{ended}",
                    t.step_size(),
                    t.output_names().len()
                ),
            ));
            r
        }
        Err(e) => {
            sink.put(Finding::fail("lifecycle.run", e));
            sink.skip_rest(&rest[1..], "the normal run failed (see lifecycle.run)");
            return;
        }
    };
    sink.begin("lifecycle.reset-repeat");
    let s = t.reset(&inst);
    // A reset restores the modelDescription's start values: set ours again.
    let again = if succeeded(s) {
        t.apply_start_values(&inst).and_then(|()| t.full_run(&mut inst, n))
    } else {
        Err(format!("{}Reset returned {}", D::PREFIX, D::status_name(s)))
    };
    match again {
        Err(e) => sink.put(Finding::fail("lifecycle.reset-repeat", e)),
        Ok(r) => {
            let diff = if r.init != first.init {
                Some("the initial outputs differ".to_string())
            } else {
                first_difference(t, &first.steps, &r.steps, "after reset")
            };
            match diff {
                Some(d) => sink.put(Finding::fail("lifecycle.reset-repeat", d)),
                None => sink.put(Finding::pass(
                    "lifecycle.reset-repeat",
                    format!("after {}Reset the same run gives bit-identical outputs", D::PREFIX),
                )),
            }
        }
    }
    drop(inst);
    sink.begin("lifecycle.two-instances");
    if t.only_once() {
        sink.put(Finding::skip("lifecycle.two-instances", "canBeInstantiatedOnlyOncePerProcess"));
    } else {
        let two = (|| -> Result<Option<String>, String> {
            let (mut a, mut b) = (t.instance_in(D::STEPPING)?, t.instance_in(D::STEPPING)?);
            let (mut ta, mut tb) = (a.time, b.time);
            let (mut ra, mut rb) = (Vec::new(), Vec::new());
            // As many steps as the first run made (fewer than n when the FMU ended it).
            for _ in 0..first.steps.len() {
                ra.extend(t.steps(&mut a.instance, &mut ta, 1)?);
                rb.extend(t.steps(&mut b.instance, &mut tb, 1)?);
            }
            Ok(first_difference(t, &first.steps, &ra, "instance 1 of 2")
                .or_else(|| first_difference(t, &first.steps, &rb, "instance 2 of 2")))
        })();
        match two {
            Ok(None) => sink.put(Finding::pass(
                "lifecycle.two-instances",
                "two instances stepped alternately give the single-instance outputs",
            )),
            Ok(Some(d)) => sink.put(Finding::fail("lifecycle.two-instances", d)),
            Err(e) => sink.put(Finding::fail("lifecycle.two-instances", e)),
        }
    }
    sink.begin("lifecycle.free");
    let mut freed = Vec::new();
    let mut not_reached = Vec::new();
    for &state in D::FREED_IN {
        match t.instance_in(state) {
            Ok(d) => {
                trace(&format!("{}FreeInstance", D::PREFIX));
                drop(d);
                freed.push(D::state_name(state));
            }
            // Freed where it can be; a state it cannot be brought into is named, not failed.
            Err(e) => not_reached.push(unreachable(D::state_name(state), &e)),
        }
    }
    let detail = format!("{}FreeInstance in {}", D::PREFIX, freed.join(", "));
    match (freed.is_empty(), not_reached.is_empty()) {
        (_, true) => sink.put(Finding::pass("lifecycle.free", detail)),
        (true, false) => sink.put(Finding::skip("lifecycle.free", not_reached.join("; "))),
        (false, false) => sink
            .put(Finding::pass("lifecycle.free", format!("{detail}; {}", not_reached.join("; ")))),
    }
}

fn illegal<D: Driver>(t: &D, state: D::State, sink: &mut Sink<'_>) {
    let id = format!("illegal.{}", D::state_name(state));
    sink.begin(&id);
    let mut refused = 0;
    let mut with_error = 0;
    let mut logged = 0;
    let mut bad = Vec::new();
    let mut how = String::new();
    let (functions, not_called): (Vec<D::Function>, Vec<D::Function>) =
        t.illegal_in(state).into_iter().partition(|f| t.has_arguments(*f, state));
    let error = D::ERROR;
    for f in &functions {
        let driven = match t.instance_in(state) {
            Ok(d) => d,
            // A state the FMU cannot be brought into (with its start values or the --set ones)
            // leaves nothing to check there: a skip with the reason. What failed on the way is
            // lifecycle.run's finding.
            Err(e) if state == error => {
                sink.put(Finding::skip(&id, e));
                return;
            }
            Err(e) => {
                sink.put(Finding::skip(&id, unreachable(D::state_name(state), &e)));
                return;
            }
        };
        how = driven.how.clone();
        let time = driven.time;
        let mut slot = Some(driven.instance);
        let mark = slot.as_ref().map_or(0, D::log_mark);
        let s: RawStatus = t.invoke(&mut slot, *f, state, time);
        if slot.as_ref().is_some_and(|i| D::logged_since(i, mark)) {
            logged += 1;
        }
        if succeeded(s) {
            let name = D::function_name(*f);
            bad.push(format!("{name} returned {}", D::status_name(s)));
            // Kept by the parent if a later call crashes the child.
            trace(&format!("NOTE {name} returned {}", D::status_name(s)));
        } else {
            refused += 1;
            if s == 3 {
                with_error += 1;
            }
        }
        trace(&format!("{}FreeInstance", D::PREFIX));
        drop(slot);
        if state == error {
            unchoose();
        }
    }
    let reached = if how.is_empty() { String::new() } else { format!(" (reached by {how})") };
    let skipped = if not_called.is_empty() {
        String::new()
    } else {
        let names: Vec<&str> = not_called.iter().map(|f| D::function_name(*f)).collect();
        format!("; not called, {}: {}", D::NOT_CALLED, names.join(", "))
    };
    if bad.is_empty() {
        sink.put(Finding::pass(
            &id,
            format!(
                "{refused} illegal calls refused{reached}: {with_error} with {}Error, {logged} \
                 with a log message{skipped}",
                D::PREFIX
            ),
        ));
    } else {
        // The §4.2.4 table says which calls a master may make; it does not oblige the FMU
        // to refuse the others, and FMPy never makes them: a strictness point.
        sink.put(Finding::warn(
            &id,
            format!(
                "{} of {} illegal calls succeeded{reached}: {}{skipped}",
                bad.len(),
                functions.len(),
                bad.join(", ")
            ),
        ));
    }
}

fn fmu_state<D: Driver>(t: &D, sink: &mut Sink<'_>) {
    let ids = [
        "fmustate.get-set",
        "fmustate.serialize",
        "fmustate.other-instance",
        "fmustate.truncated",
        "fmustate.corrupted",
    ];
    if !t.can_get_set() {
        sink.skip_rest(&ids, &format!("{} is false", flag::<D>("canGetAndSetFMU")));
        return;
    }
    sink.begin(ids[0]);
    let mut d = match t.instance_in(D::STEPPING) {
        Ok(d) => d,
        Err(e) => {
            sink.skip_rest(&ids, &unreachable(D::state_name(D::STEPPING), &e));
            return;
        }
    };
    let n = 5;
    let mut states: Vec<FmuState> = Vec::new();
    // SAFETY (every FMU-state call below): only NULL or states this instance returned are passed.
    let result = (|| -> Result<(), String> {
        let inst = &mut d.instance;
        let mut time = d.time;
        t.steps(inst, &mut time, 3)?;
        let tk = time;
        let mut s: FmuState = std::ptr::null_mut();
        trace(&format!("{}GetFMUstate", D::PREFIX));
        // SAFETY: only NULL or FMU states this instance returned and has not freed are passed; the
        // byte slices are live.
        let st = unsafe { D::get_state(inst, &mut s) };
        if !succeeded(st) || s.is_null() {
            return Err(format!(
                "{}GetFMUstate returned {} (state {:?})",
                D::PREFIX,
                D::status_name(st),
                s
            ));
        }
        states.push(s);
        let a = t.steps(inst, &mut time, n)?;
        trace(&format!("{}SetFMUstate", D::PREFIX));
        // SAFETY: only NULL or FMU states this instance returned and has not freed are passed; the
        // byte slices are live.
        let st = unsafe { D::set_state(inst, s) };
        if !succeeded(st) {
            return Err(format!("fmi2SetFMUstate returned {}", D::status_name(st)));
        }
        time = tk;
        let b = t.steps(inst, &mut time, n)?;
        match first_difference(t, &a, &b, "after fmi2SetFMUstate") {
            Some(diff) => sink.put(Finding::fail(ids[0], diff)),
            None => sink.put(Finding::pass(
                ids[0],
                format!("get, {n} steps, set, the same {n} steps: bit-identical"),
            )),
        }
        if !t.can_serialize() {
            sink.skip_rest(&ids[1..], &format!("{} is false", flag::<D>("canSerializeFMU")));
            return Ok(());
        }
        sink.begin(ids[1]);
        trace(&format!("{}SerializeFMUstate", D::PREFIX));
        // SAFETY: only NULL or FMU states this instance returned and has not freed are passed; the
        // byte slices are live.
        let (st, bytes) = unsafe { D::serialize(inst, s) };
        if !succeeded(st) {
            sink.put(Finding::fail(ids[1], format!("serializing returned {}", D::status_name(st))));
            sink.skip_rest(&ids[2..], "serialization failed");
            return Ok(());
        }
        let mut s2: FmuState = std::ptr::null_mut();
        trace(&format!("{}DeSerializeFMUstate", D::PREFIX));
        // SAFETY: only NULL or FMU states this instance returned and has not freed are passed; the
        // byte slices are live.
        let st = unsafe { D::deserialize(inst, &bytes, &mut s2) };
        if !s2.is_null() && s2 != s {
            states.push(s2);
        }
        let c = if succeeded(st) && !s2.is_null() {
            trace(&format!("{}SetFMUstate", D::PREFIX));
            // SAFETY: only NULL or FMU states this instance returned and has not freed are passed;
            // the byte slices are live.
            let st = unsafe { D::set_state(inst, s2) };
            if !succeeded(st) {
                return Err(format!(
                    "fmi2SetFMUstate of the deserialized state returned {}",
                    D::status_name(st)
                ));
            }
            time = tk;
            Some(t.steps(inst, &mut time, n)?)
        } else {
            sink.put(Finding::fail(
                ids[1],
                format!(
                    "fmi2DeSerializeFMUstate of its own {} bytes returned {}",
                    bytes.len(),
                    D::status_name(st)
                ),
            ));
            None
        };
        if let Some(c) = c {
            match first_difference(t, &a, &c, "after serialize/deserialize") {
                Some(diff) => sink.put(Finding::fail(ids[1], diff)),
                None => sink.put(Finding::pass(
                    ids[1],
                    format!("{} bytes; deserialized, set, {n} steps: bit-identical", bytes.len()),
                )),
            }
        }
        sink.begin(ids[2]);
        let other = (|| -> Result<Option<String>, String> {
            let mut e = t.instance_in(D::STEPPING)?;
            let mut s3: FmuState = std::ptr::null_mut();
            trace(&format!("{}DeSerializeFMUstate", D::PREFIX));
            // SAFETY: only NULL or FMU states this instance returned and has not freed are passed;
            // the byte slices are live.
            let st = unsafe { D::deserialize(&e.instance, &bytes, &mut s3) };
            if !succeeded(st) || s3.is_null() {
                return Err(format!(
                    "fmi2DeSerializeFMUstate into another instance returned {}",
                    D::status_name(st)
                ));
            }
            trace(&format!("{}SetFMUstate", D::PREFIX));
            // SAFETY: only NULL or FMU states this instance returned and has not freed are passed;
            // the byte slices are live.
            let st = unsafe { D::set_state(&e.instance, s3) };
            let result = if succeeded(st) {
                let mut time = tk;
                let dtrace = t.steps(&mut e.instance, &mut time, n)?;
                Ok(first_difference(t, &a, &dtrace, "in another instance"))
            } else {
                Err(format!("fmi2SetFMUstate in another instance returned {}", D::status_name(st)))
            };
            trace(&format!("{}FreeFMUstate", D::PREFIX));
            // SAFETY: only NULL or FMU states this instance returned and has not freed are passed;
            // the byte slices are live.
            unsafe { D::free_state(&e.instance, &mut s3) };
            result
        })();
        match other {
            Ok(None) => sink.put(Finding::pass(
                ids[2],
                "deserialized into a second instance: continues bit-identically",
            )),
            Ok(Some(diff)) => sink.put(Finding::fail(ids[2], diff)),
            Err(e) => sink.put(Finding::fail(ids[2], e)),
        }
        sink.begin(ids[3]);
        let len = bytes.len();
        let mut accepted = Vec::new();
        let cuts: Vec<usize> =
            [0, 1, len / 2, len.saturating_sub(1)].into_iter().filter(|c| *c < len).collect();
        for &cut in &cuts {
            let mut s4: FmuState = std::ptr::null_mut();
            trace(&format!("{}DeSerializeFMUstate", D::PREFIX));
            // SAFETY: only NULL or FMU states this instance returned and has not freed are passed;
            // the byte slices are live.
            let st = unsafe { D::deserialize(inst, &bytes[..cut], &mut s4) };
            if succeeded(st) {
                accepted.push(cut.to_string());
            }
            if !s4.is_null() && !states.contains(&s4) {
                states.push(s4);
            }
        }
        if accepted.is_empty() {
            sink.put(Finding::pass(
                ids[3],
                format!("{} truncated blobs (of {len} bytes) refused", cuts.len()),
            ));
        } else {
            sink.put(Finding::fail(
                ids[3],
                format!("accepted blobs truncated to {} of {len} bytes", accepted.join(", ")),
            ));
        }
        sink.begin(ids[4]);
        let mut accepted = 0;
        let positions: Vec<usize> = [0, len / 4, len / 2, 3 * len / 4, len.saturating_sub(1)]
            .into_iter()
            .filter(|p| *p < len)
            .collect();
        for &p in &positions {
            let mut blob = bytes.clone();
            blob[p] ^= 0x5a;
            let mut s5: FmuState = std::ptr::null_mut();
            trace(&format!("{}DeSerializeFMUstate", D::PREFIX));
            // SAFETY: only NULL or FMU states this instance returned and has not freed are passed;
            // the byte slices are live.
            let st = unsafe { D::deserialize(inst, &blob, &mut s5) };
            if succeeded(st) && !s5.is_null() {
                accepted += 1;
                trace(&format!("{}SetFMUstate", D::PREFIX));
                // SAFETY: only NULL or FMU states this instance returned and has not freed are
                // passed; the byte slices are live.
                unsafe { D::set_state(inst, s5) };
            }
            if !s5.is_null() && !states.contains(&s5) {
                states.push(s5);
            }
        }
        let refused = positions.len() - accepted;
        sink.put(Finding::pass(
            ids[4],
            if accepted == 0 {
                format!("{refused} of {} corrupted blobs refused", positions.len())
            } else {
                format!("{refused} of {} corrupted blobs refused; {accepted} accepted and set without a crash (the standard requires no integrity check)", positions.len())
            },
        ));
        Ok(())
    })();
    for mut s in states {
        trace(&format!("{}FreeFMUstate", D::PREFIX));
        // SAFETY: only NULL or FMU states this instance returned and has not freed are passed; the
        // byte slices are live.
        unsafe { D::free_state(&d.instance, &mut s) };
    }
    if let Err(e) = result {
        sink.fail_rest(&ids, &e);
    }
}

/// The child process's work: one group, findings printed as `FINDING <json>` lines.
pub fn child_main(fmu: &std::path::Path, group: &str, start_values: &[String]) -> i32 {
    enable_trace();
    let mut print =
        |f: Finding| println!("FINDING {}", serde_json::to_string(&f).unwrap_or_default());
    let mut sink = Sink::new(&mut print);
    match super::Unpacked::open(fmu) {
        Err(e) => {
            for id in planned(group) {
                sink.put(Finding::skip(&id, format!("cannot open the FMU: {e}")));
            }
        }
        Ok(u) => run(group, &u, start_values, &mut sink),
    }
    0
}

/// The trace line after which only the FMU library's teardown and the process's exit run.
pub const TEARDOWN: &str = "TEARDOWN";

/// What the instantiation is checked with: FMI 2.0's guid, FMI 3.0's instantiationToken.
fn token_name<D: Driver>() -> &'static str {
    if D::PREFIX == "fmi3" {
        "instantiationToken"
    } else {
        "GUID"
    }
}

/// A capability flag's name in the standard's spelling (FMI 2.0 "…FMUstate", FMI 3.0
/// "…FMUState").
fn flag<D: Driver>(stem: &str) -> String {
    format!("{stem}{}", if D::PREFIX == "fmi3" { "State" } else { "state" })
}
