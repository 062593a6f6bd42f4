//! Property-based fuzzing of the C ABI of our four FMUs (through cosim/src/import/raw.rs): random
//! sequences of every FMI 2.0 call with random values (NaN, ±inf, subnormals, huge, negative),
//! random and out-of-range value references, random nvr with valid buffers, random and
//! malformed strings for `line`/`schedule`, NULL and foreign component pointers, stale and
//! foreign FMU-state handles, and random serialized-state blobs and mutations of real ones
//! (truncated, extended, flipped, re-checksummed, of another FMU).
//!
//! Properties: no crash, no abort, no fmi2Fatal (a caught panic), every status an fmi2Status
//! below fmi2Pending, every fmi2Error logged, every call the state machine forbids (FMI 2.0
//! §4.2.4, tracked by the test) refused with fmi2Error, bad fmi2Instantiate arguments give NULL.
//!
//! First the seed corpus (tests/fuzz_corpus/*.txt), then ACTCCS_FUZZ_CALLS random calls per
//! FMU (default 20 000) from ACTCCS_FUZZ_SEED (default fixed; printed). ACTCCS_FUZZ_TRACE=1
//! prints every operation. See docs/conformance.md.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use actccs::check::driver::{Target, Var};
use actccs::check::table::{Function, State};
use actccs::check::Unpacked;
use actccs::import::raw::{RawFmu, RawInstance, RawStatus};
use actccs_fmi2::ffi::{
    fmi2DoStepStatus, fmi2Error, fmi2FMUstate, fmi2LastSuccessfulTime, fmi2OK, fmi2StatusKind,
    fmi2Terminated, fmi2Type,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;
use common::fmu_path;

const FMUS: [&str; 4] = ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"];
const MAX_INSTANCES: usize = 3;
/// A single call longer than this is a hang: the watchdog aborts with the seed.
const HANG: Duration = Duration::from_secs(30);

/// How a blob for fmi2DeSerializeFMUstate is made from the pool of real serialized states.
#[derive(Debug, Clone)]
enum Blob {
    Pool(usize),
    Flip(usize, usize, u8),
    Truncate(usize, usize),
    Extend(usize, Vec<u8>),
    /// A payload byte changed and the checksum recomputed: reaches the decoder.
    Rechecksum(usize, usize, u8),
    Random(Vec<u8>),
}

/// An FMU-state handle to pass.
#[derive(Debug, Clone, Copy)]
enum Handle {
    Own(usize),
    Null,
    /// A state this instance already freed (compared, never dereferenced, by a correct FMU).
    Stale(usize),
    /// A live state of another instance.
    Other(usize),
    Garbage(u64),
}

#[derive(Debug, Clone)]
enum Op {
    Instantiate {
        name: String,
        fmu_type: i32,
        guid_ok: bool,
    },
    Free(usize),
    Setup(usize, Option<f64>, f64, Option<f64>),
    Call(usize, Function),
    DebugLogging(usize, bool, Vec<String>),
    GetReal(usize, Vec<u32>),
    GetInteger(usize, Vec<u32>),
    GetBoolean(usize, Vec<u32>),
    GetString(usize, Vec<u32>),
    SetReal(usize, Vec<u32>, Vec<f64>),
    SetInteger(usize, Vec<u32>, Vec<i32>),
    SetBoolean(usize, Vec<u32>, Vec<i32>),
    SetString(usize, Vec<u32>, Vec<Vec<u8>>),
    /// `set NAME VALUE` (corpus): by name, typed from the description.
    SetNamed(usize, String, String),
    /// None: the tracked communication point.
    DoStep(usize, Option<f64>, f64),
    GetState(usize, Handle),
    SetState(usize, Handle),
    FreeState(usize, Handle),
    Serialize(usize, Handle),
    Deserialize(usize, Blob),
    Status(usize, u8, i32),
    /// An instance function with a NULL (fill None) or foreign, readable component.
    BadComponent(Option<u8>, Function),
}

impl Op {
    fn slot(&self) -> Option<usize> {
        use Op::*;
        match self {
            Free(s)
            | Setup(s, ..)
            | Call(s, _)
            | DebugLogging(s, ..)
            | GetReal(s, _)
            | GetInteger(s, _)
            | GetBoolean(s, _)
            | GetString(s, _) => Some(*s),
            SetReal(s, ..)
            | SetInteger(s, ..)
            | SetBoolean(s, ..)
            | SetString(s, ..)
            | SetNamed(s, ..)
            | DoStep(s, ..) => Some(*s),
            GetState(s, _)
            | SetState(s, _)
            | FreeState(s, _)
            | Serialize(s, _)
            | Deserialize(s, _)
            | Status(s, ..) => Some(*s),
            Instantiate { .. } | BadComponent(..) => None,
        }
    }

    /// The state-machine function this op calls, if it calls exactly one on a live instance.
    fn function(&self) -> Option<Function> {
        use Op::*;
        Some(match self {
            Setup(..) => Function::SetupExperiment,
            Call(_, f) => *f,
            DebugLogging(..) => Function::SetDebugLogging,
            GetReal(..) => Function::GetReal,
            GetInteger(..) => Function::GetInteger,
            GetBoolean(..) => Function::GetBoolean,
            GetString(..) => Function::GetString,
            SetReal(..) | SetNamed(..) => Function::SetReal,
            SetInteger(..) => Function::SetInteger,
            SetBoolean(..) => Function::SetBoolean,
            SetString(..) => Function::SetString,
            DoStep(..) => Function::DoStep,
            GetState(..) => Function::GetFMUstate,
            SetState(..) => Function::SetFMUstate,
            FreeState(..) => Function::FreeFMUstate,
            Serialize(..) => Function::SerializedFMUstateSize,
            Deserialize(..) => Function::DeSerializeFMUstate,
            Status(_, w, _) => [
                Function::GetStatus,
                Function::GetRealStatus,
                Function::GetIntegerStatus,
                Function::GetBooleanStatus,
                Function::GetStringStatus,
            ][usize::from(*w % 5)],
            Free(_) | Instantiate { .. } | BadComponent(..) => return None,
        })
    }
}

/// A live FMU state: its handle, and the state, time and stop time it was taken with.
type Snapshot = (fmi2FMUstate, Option<State>, Option<f64>, Option<Option<f64>>);

/// One live instance and what the test knows of it.
struct Slot<'a> {
    inst: RawInstance<'a>,
    /// The predicted state (None: unknown, e.g. after a refused step, until a reset).
    state: Option<State>,
    /// The predicted communication point.
    time: Option<f64>,
    /// The stop time accepted by fmi2SetupExperiment (outer None: unknown, after restoring a
    /// deserialized state).
    stop: Option<Option<f64>>,
    /// Live FMU states, with the state, time and stop time they were taken with.
    fmu_states: Vec<Snapshot>,
    freed_states: Vec<fmi2FMUstate>,
    /// Whether logStatusError is on (fmi2SetDebugLogging can switch it off).
    errors_logged: bool,
    /// FMU states deserialized from forged blobs (a payload byte changed and the checksum
    /// recomputed: bytes the FMU never wrote), and whether the instance runs on one.
    forged_states: Vec<fmi2FMUstate>,
    forged: bool,
}

/// Serialized states of every FMU seen so far (blobs of another FMU must be refused too).
#[derive(Default)]
struct Pool {
    /// (FMU, blob, forged: made from a re-checksummed blob, so its model may be inconsistent)
    blobs: Vec<(&'static str, Vec<u8>, bool)>,
}

impl Pool {
    fn add(&mut self, id: &'static str, b: Vec<u8>, forged: bool) {
        if self.blobs.len() < 64 {
            self.blobs.push((id, b, forged));
        } else {
            let i = b.len() % 64;
            self.blobs[i] = (id, b, forged);
        }
    }

    /// The FMU whose unmodified serialized state `b` is, and whether it is forged.
    fn owner(&self, b: &[u8]) -> Option<(&'static str, bool)> {
        self.blobs.iter().find(|(_, x, _)| x == b).map(|(id, _, f)| (*id, *f))
    }
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for b in bytes {
        hash ^= u64::from(*b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

fn make_blob(pool: &Pool, spec: &Blob) -> Vec<u8> {
    let get = |i: usize| {
        pool.blobs.get(i % pool.blobs.len().max(1)).map(|(_, b, _)| b.clone()).unwrap_or_default()
    };
    match spec {
        Blob::Pool(i) => get(*i),
        Blob::Flip(i, pos, mask) => {
            let mut b = get(*i);
            if !b.is_empty() {
                let p = pos % b.len();
                b[p] ^= mask.max(&1);
            }
            b
        }
        Blob::Truncate(i, len) => {
            let mut b = get(*i);
            b.truncate(len % (b.len() + 1));
            b
        }
        Blob::Extend(i, extra) => {
            let mut b = get(*i);
            b.extend_from_slice(extra);
            b
        }
        Blob::Rechecksum(i, pos, mask) => {
            let mut b = get(*i);
            if b.len() > 8 {
                let body = b.len() - 8;
                let p = pos % body;
                b[p] ^= mask.max(&1);
                let sum = fnv1a(&b[..body]).to_le_bytes();
                b[body..].copy_from_slice(&sum);
            }
            b
        }
        Blob::Random(bytes) => bytes.clone(),
    }
}

struct Fuzzer<'a> {
    id: &'static str,
    target: Target<'a>,
    raw: &'a RawFmu,
    slots: Vec<Slot<'a>>,
    pool: &'a mut Pool,
    rng: ChaCha8Rng,
    calls: u64,
    progress: Arc<AtomicU64>,
    trace: bool,
    /// The last operations (shared with the watchdog, which prints them on a hang).
    recent: Arc<std::sync::Mutex<VecDeque<String>>>,
    /// Readable memory that is not an instance.
    foreign: [u64; 16],
    /// Counters for the report.
    statuses: [u64; 5],
    /// Calls on instances running on a forged state (the decoder and check_restored let it in).
    forged_calls: u64,
    /// Running the seed corpus (its values are used as written).
    in_corpus: bool,
    /// The FMU declares <ModelExchange>: fmi2Instantiate accepts fmuType 0 too. This fuzzer
    /// drives the Co-Simulation state machine, so such an instance is freed at once (the
    /// Model Exchange one is fmu/fmi2/tests/me_state_machine.rs's).
    model_exchange: bool,
}

const SPECIAL_REALS: [f64; 18] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
    1e-300,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN,
    -1.0,
    1.0,
    1e6,
    -1e6,
    0.5,
];

const STRINGS: [&str; 24] = [
    "",
    "[]",
    "[{\"spans\": 2}]",
    "[{\"spans\": 2, \"span_length\": 25}, {\"gap\": 7.3}, {\"spans\": 1, \"tension\": 2e4}]",
    "[{\"spans\": 1e15}]",
    "[{\"spans\": 4294967297}]",
    "[{\"spans\": -1}]",
    "[{\"gap\": 1e308}, {\"spans\": 1}]",
    "[{\"gap\": -5}]",
    "[{\"spans\": 1, \"span_length\": 1e-300}]",
    "[{\"spans\": 1, \"unknown\": 3}]",
    "[",
    "{",
    "[{\"spans\": 1}",
    "null",
    "\"text\"",
    "10:30",
    "10:30;40:50;60:70",
    "30:10",
    ":;:",
    "1e308:inf",
    "-5:-1",
    "nan:nan",
    "a:b;c",
];

impl<'a> Fuzzer<'a> {
    fn vars(&self) -> &[Var] {
        &self.target.vars
    }

    fn random_vr(&mut self, kind: &str) -> u32 {
        let n = self.vars().len() as u32;
        match self.rng.random_range(0..10) {
            0 => n + self.rng.random_range(0..5),
            1 => *[u32::MAX, u32::MAX - 1, 1 << 31].get(self.rng.random_range(0..3)).unwrap(),
            2 | 3 => self.rng.random_range(0..n.max(1)),
            _ => {
                let of_kind: Vec<u32> = self.target.of_kind(kind).map(|v| v.vr).collect();
                if of_kind.is_empty() {
                    self.rng.random_range(0..n.max(1))
                } else {
                    of_kind[self.rng.random_range(0..of_kind.len())]
                }
            }
        }
    }

    fn random_vrs(&mut self, kind: &str) -> Vec<u32> {
        let n = match self.rng.random_range(0..10) {
            0 => 0,
            1 => self.rng.random_range(8..40),
            _ => self.rng.random_range(1..4),
        };
        (0..n).map(|_| self.random_vr(kind)).collect()
    }

    /// `h`, unless the FMU would accept it and spend long on it: a step costs h / solver_step
    /// solver steps, up to the 1 000 000 one fmi2DoStep may take (docs/fmi.md). Steps beyond
    /// that bound are passed as they are (they must be refused at once, with fmi2Discard); those
    /// between 10 000 solver steps and the bound are shortened to 10 000, so that a run stays
    /// fast. The solver_step is read outside the count: any value (5e-324 too) may be tried.
    fn affordable_step(&mut self, s: usize, h: f64) -> f64 {
        const AFFORDABLE: f64 = 10_000.0;
        const BOUND: f64 = 1_000_000.0;
        let Some(vr) = self.vars().iter().find(|v| v.name == "solver_step").map(|v| v.vr) else {
            return h; // the Catenary: no integration, any step is cheap
        };
        let mut solver_step = [0.0];
        let read = self.slots[s].inst.get_real(&[vr], &mut solver_step);
        self.slots[s].inst.log().take_all();
        if read != 0 {
            return h.min(1.0);
        }
        // What the FMUs do with a solver_step that is not finite and > 0: one step of h.
        let solver_step =
            if solver_step[0].is_finite() && solver_step[0] > 0.0 { solver_step[0] } else { h };
        let work = (h / solver_step).ceil();
        if work > AFFORDABLE && work <= BOUND {
            AFFORDABLE * solver_step
        } else {
            h
        }
    }

    fn random_real(&mut self, vr: u32) -> f64 {
        let var = self.vars().iter().find(|v| v.vr == vr).cloned();
        let x = match self.rng.random_range(0..10) {
            0..=2 => SPECIAL_REALS[self.rng.random_range(0..SPECIAL_REALS.len())],
            3 => f64::from_bits(self.rng.random()),
            4..=6 => {
                let start = var
                    .as_ref()
                    .and_then(|v| v.start.as_deref())
                    .and_then(|s| s.parse::<f64>().ok())
                    .unwrap_or(0.0);
                start * self.rng.random_range(0.5..2.0) + self.rng.random_range(-1.0..1.0)
            }
            _ => self.rng.random_range(-1e4..1e4),
        };
        x
    }

    fn random_string(&mut self) -> Vec<u8> {
        match self.rng.random_range(0..10) {
            0 => (0..self.rng.random_range(0..64)).map(|_| self.rng.random::<u8>()).collect(),
            1 => {
                let depth = self.rng.random_range(1..5000);
                let mut s = "[".repeat(depth);
                s.push_str(&"]".repeat(self.rng.random_range(0..depth + 1)));
                s.into_bytes()
            }
            2 => "x".repeat(self.rng.random_range(1000..100_000)).into_bytes(),
            3 => format!(
                "[{{\"spans\": {}, \"span_length\": {}, \"k_min\": {}}}]",
                self.rng.random_range(1..5),
                self.random_real(0),
                self.random_real(0)
            )
            .into_bytes(),
            4 => format!("{}:{}", self.random_real(0), self.random_real(0)).into_bytes(),
            _ => STRINGS[self.rng.random_range(0..STRINGS.len())].as_bytes().to_vec(),
        }
    }

    fn random_handle(&mut self) -> Handle {
        match self.rng.random_range(0..12) {
            0 => Handle::Null,
            1 => Handle::Stale(self.rng.random::<u32>() as usize),
            2 => Handle::Other(self.rng.random::<u32>() as usize),
            3 => Handle::Garbage(self.rng.random::<u64>() | 1),
            _ => Handle::Own(self.rng.random::<u32>() as usize),
        }
    }

    fn random_function(&mut self) -> Function {
        Function::ALL[self.rng.random_range(0..Function::ALL.len())]
    }

    fn random_op(&mut self) -> Op {
        let live = self.slots.len();
        if live == 0 || (live < MAX_INSTANCES && self.rng.random_range(0..40) == 0) {
            let name = match self.rng.random_range(0..20) {
                0 => String::new(),
                1 => "x".repeat(5000),
                _ => format!("fuzz{}", self.rng.random_range(0..1000)),
            };
            let fmu_type = match self.rng.random_range(0..20) {
                0 => 0,
                1 => self.rng.random(),
                _ => 1,
            };
            return Op::Instantiate { name, fmu_type, guid_ok: self.rng.random_range(0..20) != 0 };
        }
        let s = self.rng.random_range(0..live);
        let slot = &self.slots[s];
        let state = slot.state;
        let time = slot.time;
        let r = self.rng.random_range(0..100);
        // Mostly follow the normal path, so that every state is visited often.
        match r {
            0 => Op::Free(s),
            1..=4 => {
                let start = if self.rng.random_range(0..5) == 0 {
                    SPECIAL_REALS[self.rng.random_range(0..SPECIAL_REALS.len())]
                } else {
                    0.0
                };
                let stop = match self.rng.random_range(0..4) {
                    0 => None,
                    1 => Some(SPECIAL_REALS[self.rng.random_range(0..SPECIAL_REALS.len())]),
                    _ => Some(start + self.rng.random_range(0.01..10.0)),
                };
                let tol = if self.rng.random() { Some(self.random_real(0)) } else { None };
                Op::Setup(s, tol, start, stop)
            }
            5..=8 => Op::Call(
                s,
                if state == Some(State::Instantiated) {
                    Function::EnterInitializationMode
                } else {
                    self.random_function()
                },
            ),
            9..=12 => Op::Call(
                s,
                if state == Some(State::InitializationMode) {
                    Function::ExitInitializationMode
                } else {
                    self.random_function()
                },
            ),
            13..=14 => Op::Call(s, Function::Terminate),
            15..=16 => Op::Call(s, Function::Reset),
            17..=19 => Op::Call(s, self.random_function()),
            20..=21 => {
                let cats = (0..self.rng.random_range(0..4))
                    .map(|_| {
                        [
                            "logEvents",
                            "logStatusWarning",
                            "logStatusError",
                            "logStatusFatal",
                            "logCalls",
                            "bogus",
                            "",
                        ][self.rng.random_range(0..7)]
                        .to_string()
                    })
                    .collect();
                Op::DebugLogging(s, self.rng.random(), cats)
            }
            22..=26 => Op::GetReal(s, self.random_vrs("Real")),
            27..=28 => Op::GetInteger(s, self.random_vrs("Integer")),
            29..=30 => Op::GetBoolean(s, self.random_vrs("Boolean")),
            31..=32 => Op::GetString(s, self.random_vrs("String")),
            33..=40 => {
                let vrs = self.random_vrs("Real");
                let values = vrs.clone().into_iter().map(|vr| self.random_real(vr)).collect();
                Op::SetReal(s, vrs, values)
            }
            41..=42 => {
                let vrs = self.random_vrs("Integer");
                let values = vrs
                    .iter()
                    .map(|_| {
                        [0, 1, -1, 2, 3, 8, 9, i32::MAX, i32::MIN, self.rng.random()]
                            [self.rng.random_range(0..10)]
                    })
                    .collect();
                Op::SetInteger(s, vrs, values)
            }
            43..=44 => {
                let vrs = self.random_vrs("Boolean");
                let values = vrs
                    .iter()
                    .map(|_| [0, 1, 2, -1, self.rng.random()][self.rng.random_range(0..5)])
                    .collect();
                Op::SetBoolean(s, vrs, values)
            }
            45..=48 => {
                let vrs = self.random_vrs("String");
                let values = vrs.iter().map(|_| self.random_string()).collect();
                Op::SetString(s, vrs, values)
            }
            49..=70 => {
                let h = match self.rng.random_range(0..12) {
                    0 => SPECIAL_REALS[self.rng.random_range(0..SPECIAL_REALS.len())],
                    1 => self.rng.random_range(0.0..0.05),
                    _ => self.target.step,
                };
                let t = match self.rng.random_range(0..15) {
                    0 => Some(SPECIAL_REALS[self.rng.random_range(0..SPECIAL_REALS.len())]),
                    1 => time.map(|t| t + 1e-6),
                    _ => None,
                };
                Op::DoStep(s, t, h)
            }
            71..=75 => Op::GetState(
                s,
                if self.rng.random_range(0..3) == 0 { self.random_handle() } else { Handle::Null },
            ),
            76..=79 => Op::SetState(s, self.random_handle()),
            80..=82 => Op::FreeState(s, self.random_handle()),
            83..=86 => Op::Serialize(s, self.random_handle()),
            87..=92 => {
                let i = self.rng.random::<u32>() as usize;
                let blob = match self.rng.random_range(0..7) {
                    0 => Blob::Pool(i),
                    1 => Blob::Flip(i, self.rng.random::<u32>() as usize, self.rng.random()),
                    2 => Blob::Truncate(i, self.rng.random::<u32>() as usize),
                    3 => Blob::Extend(
                        i,
                        (0..self.rng.random_range(1..16)).map(|_| self.rng.random()).collect(),
                    ),
                    4 | 5 => {
                        Blob::Rechecksum(i, self.rng.random::<u32>() as usize, self.rng.random())
                    }
                    _ => Blob::Random(
                        (0..self.rng.random_range(0..600)).map(|_| self.rng.random()).collect(),
                    ),
                };
                Op::Deserialize(s, blob)
            }
            93..=96 => Op::Status(
                s,
                self.rng.random(),
                [-1, 0, 1, 2, 3, 4, 1000][self.rng.random_range(0..7)],
            ),
            _ => Op::BadComponent(
                if self.rng.random() { None } else { Some(self.rng.random()) },
                self.random_function(),
            ),
        }
    }

    fn fail(&self, message: String) -> ! {
        let recent: Vec<String> = self.recent.lock().unwrap().iter().cloned().collect();
        panic!(
            "{}: {message}\nafter {} calls; the last operations:\n  {}\nreproduce: ACTCCS_FUZZ_SEED={} (see the test's output)",
            self.id,
            self.calls,
            recent.join("\n  "),
            std::env::var("ACTCCS_FUZZ_SEED").unwrap_or_else(|_| "(default)".into())
        )
    }

    fn handle(&mut self, s: usize, h: Handle) -> fmi2FMUstate {
        match h {
            Handle::Null => std::ptr::null_mut(),
            Handle::Own(i) => {
                let own = &self.slots[s].fmu_states;
                if own.is_empty() {
                    std::ptr::null_mut()
                } else {
                    own[i % own.len()].0
                }
            }
            Handle::Stale(i) => {
                let freed = &self.slots[s].freed_states;
                if freed.is_empty() {
                    std::ptr::null_mut()
                } else {
                    freed[i % freed.len()]
                }
            }
            Handle::Other(i) => {
                let others: Vec<fmi2FMUstate> = self
                    .slots
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != s)
                    .flat_map(|(_, o)| o.fmu_states.iter().map(|x| x.0))
                    .collect();
                if others.is_empty() {
                    std::ptr::null_mut()
                } else {
                    others[i % others.len()]
                }
            }
            Handle::Garbage(g) => g as usize as fmi2FMUstate,
        }
    }

    /// Runs one op and checks the properties.
    fn run(&mut self, op: Op) {
        if self.trace {
            println!("{}: {op:?}", self.id);
        }
        {
            let mut shown = format!("{op:?}");
            shown.truncate(300);
            let mut recent = self.recent.lock().unwrap();
            if recent.len() == 20 {
                recent.pop_front();
            }
            recent.push_back(shown);
        }
        if let Some(s) = op.slot() {
            if s >= self.slots.len() {
                return;
            }
        }
        self.calls += 1;
        self.progress.store(self.calls, Ordering::Relaxed);
        let predicted = op.slot().and_then(|s| self.slots[s].state);
        let function = op.function();
        let mark = op.slot().map(|s| self.slots[s].inst.log().mark());
        let status: RawStatus = match op.clone() {
            Op::Instantiate { name, fmu_type, guid_ok } => {
                let guid = if guid_ok {
                    self.target.guid.clone()
                } else {
                    "{00000000-0000-0000-0000-000000000000}".into()
                };
                match self.raw.instantiate_as(
                    &name,
                    fmi2Type(fmu_type),
                    &guid,
                    &self.target.resource_uri,
                    self.rng.random(),
                ) {
                    Ok(inst) if fmu_type == 0 && self.model_exchange => {
                        if name.is_empty() || !guid_ok {
                            self.fail(format!(
                                "fmi2Instantiate accepted name {:?}, fmuType 0, guid ok {guid_ok}",
                                &name[..name.len().min(10)]
                            ));
                        }
                        drop(inst);
                    }
                    Ok(inst) => {
                        if name.is_empty() || fmu_type != 1 || !guid_ok {
                            self.fail(format!("fmi2Instantiate accepted name {:?}, fmuType {fmu_type}, guid ok {guid_ok}", &name[..name.len().min(10)]));
                        }
                        self.slots.push(Slot {
                            inst,
                            state: Some(State::Instantiated),
                            time: Some(0.0),
                            stop: Some(None),
                            fmu_states: Vec::new(),
                            freed_states: Vec::new(),
                            errors_logged: true,
                            forged_states: Vec::new(),
                            forged: false,
                        });
                    }
                    Err(log) => {
                        let valid = fmu_type == 1 || (fmu_type == 0 && self.model_exchange);
                        if !name.is_empty() && valid && guid_ok {
                            self.fail(format!(
                                "fmi2Instantiate refused valid arguments: {:?}",
                                log.take_all()
                            ));
                        }
                    }
                }
                return;
            }
            // fmi2FreeInstance, also in Fatal (our layer's deliberate deviation: the memory is
            // given back): nothing to check afterwards.
            Op::Free(s) | Op::Call(s, Function::FreeInstance) => {
                let slot = self.slots.swap_remove(s);
                drop(slot.inst);
                return;
            }
            Op::BadComponent(fill, f) => {
                self.bad_component(fill, f);
                return;
            }
            Op::Setup(s, tol, start, stop) => {
                let st = self.slots[s].inst.setup_experiment(tol, start, stop);
                if st == 0 {
                    let slot = &mut self.slots[s];
                    slot.time = Some(start);
                    slot.stop = Some(stop);
                }
                st
            }
            Op::Call(s, f) => self.call(s, f),
            Op::DebugLogging(s, on, cats) => {
                let names: Vec<&str> = cats.iter().map(String::as_str).collect();
                let st = self.slots[s].inst.set_debug_logging(on, &names);
                if st == 0 {
                    if names.is_empty() {
                        // All off leaves errors, warnings and fatal messages on.
                        self.slots[s].errors_logged = true;
                    } else if names.contains(&"logStatusError") {
                        self.slots[s].errors_logged = on;
                    }
                }
                st
            }
            Op::GetReal(s, vrs) => {
                let mut out = vec![0.0; vrs.len()];
                self.slots[s].inst.get_real(&vrs, &mut out)
            }
            Op::GetInteger(s, vrs) => {
                let mut out = vec![0; vrs.len()];
                self.slots[s].inst.get_integer(&vrs, &mut out)
            }
            Op::GetBoolean(s, vrs) => {
                let mut out = vec![0; vrs.len()];
                self.slots[s].inst.get_boolean(&vrs, &mut out)
            }
            Op::GetString(s, vrs) => {
                let (st, strings) = self.slots[s].inst.get_string(&vrs);
                if st == 0 && strings.iter().any(Option::is_none) {
                    self.fail("fmi2GetString succeeded with a NULL string".into());
                }
                st
            }
            Op::SetReal(s, vrs, values) => self.slots[s].inst.set_real(&vrs, &values),
            Op::SetInteger(s, vrs, values) => self.slots[s].inst.set_integer(&vrs, &values),
            Op::SetBoolean(s, vrs, values) => self.slots[s].inst.set_boolean(&vrs, &values),
            Op::SetString(s, vrs, values) => {
                let values: Vec<&[u8]> = values.iter().map(Vec::as_slice).collect();
                self.slots[s].inst.set_string(&vrs, &values)
            }
            Op::SetNamed(s, name, value) => {
                let Some(v) = self.vars().iter().find(|v| v.name == name).cloned() else { return };
                let inst = &self.slots[s].inst;
                match v.kind {
                    "Real" => inst.set_real(&[v.vr], &[value.parse().unwrap_or(f64::NAN)]),
                    "Integer" => inst.set_integer(&[v.vr], &[value.parse().unwrap_or(i32::MIN)]),
                    "Boolean" => {
                        inst.set_boolean(&[v.vr], &[i32::from(value == "true" || value == "1")])
                    }
                    _ => inst.set_string(&[v.vr], &[value.as_bytes()]),
                }
            }
            Op::DoStep(s, t, h) => {
                let h = if self.in_corpus { h } else { self.affordable_step(s, h) };
                let slot = &self.slots[s];
                let t = t.or(slot.time).unwrap_or(0.0);
                let st = slot.inst.do_step(t, h, self.rng.random());
                if st == 0 {
                    self.slots[s].time = Some(t + h);
                }
                st
            }
            Op::GetState(s, h) => {
                let mut p = self.handle(s, h);
                let before = p;
                // SAFETY: own, stale, foreign or garbage handles: our FMUs only compare them.
                let st = unsafe { self.slots[s].inst.get_fmu_state(&mut p) };
                let slot = &mut self.slots[s];
                if st == 0 {
                    let (state, time, stop) = (slot.state, slot.time, slot.stop);
                    if let Some(e) = slot.fmu_states.iter_mut().find(|e| e.0 == p) {
                        e.1 = state;
                        e.2 = time;
                        e.3 = stop;
                    } else if before.is_null() {
                        slot.fmu_states.push((p, state, time, stop));
                        slot.freed_states.retain(|f| *f != p);
                    } else {
                        self.fail(format!(
                            "fmi2GetFMUstate into a handle not of this instance ({h:?}) succeeded"
                        ));
                    }
                    let slot = &mut self.slots[s];
                    slot.forged_states.retain(|f| *f != p);
                    if slot.forged {
                        slot.forged_states.push(p);
                    }
                }
                st
            }
            Op::SetState(s, h) => {
                let p = self.handle(s, h);
                // SAFETY: as above.
                let st = unsafe { self.slots[s].inst.set_fmu_state(p) };
                let slot = &mut self.slots[s];
                match slot.fmu_states.iter().find(|e| e.0 == p) {
                    Some(e) if st == 0 => {
                        slot.state = e.1;
                        slot.time = e.2;
                        slot.stop = e.3;
                        slot.forged = slot.forged_states.contains(&p);
                    }
                    None if st == 0 => self.fail(format!(
                        "fmi2SetFMUstate of a handle not of this instance ({h:?}) succeeded"
                    )),
                    _ => {}
                }
                st
            }
            Op::FreeState(s, h) => {
                let mut p = self.handle(s, h);
                let before = p;
                // SAFETY: as above.
                let st = unsafe { self.slots[s].inst.free_fmu_state(&mut p) };
                let slot = &mut self.slots[s];
                if st == 0 && !before.is_null() {
                    if !slot.fmu_states.iter().any(|e| e.0 == before) {
                        self.fail(format!(
                            "fmi2FreeFMUstate of a handle not of this instance ({h:?}) succeeded"
                        ));
                    }
                    slot.fmu_states.retain(|e| e.0 != before);
                    slot.freed_states.push(before);
                    if slot.freed_states.len() > 16 {
                        slot.freed_states.remove(0);
                    }
                    if !p.is_null() {
                        self.fail("fmi2FreeFMUstate left the handle non-NULL".into());
                    }
                }
                st
            }
            Op::Serialize(s, h) => {
                let p = self.handle(s, h);
                // SAFETY: as above.
                let (st, bytes) = unsafe { self.slots[s].inst.serialize_fmu_state(p) };
                if st == 0 {
                    if !self.slots[s].fmu_states.iter().any(|e| e.0 == p) {
                        self.fail(format!(
                            "serializing a handle not of this instance ({h:?}) succeeded"
                        ));
                    }
                    let forged = self.slots[s].forged_states.contains(&p);
                    self.pool.add(self.id, bytes, forged);
                }
                st
            }
            Op::Deserialize(s, blob) => {
                let bytes = make_blob(self.pool, &blob);
                let mut p: fmi2FMUstate = std::ptr::null_mut();
                // SAFETY: a NULL slot asks for a new state.
                let st = unsafe { self.slots[s].inst.deserialize_fmu_state(&bytes, &mut p) };
                if st == 0 {
                    let owner = self.pool.owner(&bytes);
                    if matches!(
                        blob,
                        Blob::Truncate(..) | Blob::Random(_) | Blob::Flip(..) | Blob::Extend(..)
                    ) && owner.is_none()
                    {
                        self.fail(format!(
                            "a corrupted blob of {} bytes was accepted ({blob:?})",
                            bytes.len()
                        ));
                    }
                    if let Some((o, _)) = owner.filter(|(o, _)| *o != self.id) {
                        self.fail(format!("a state of {o} was accepted"));
                    }
                    let forged = matches!(blob, Blob::Rechecksum(..)) && owner.is_none()
                        || owner.is_some_and(|(_, f)| f);
                    if forged {
                        self.slots[s].forged_states.push(p);
                    }
                    self.slots[s].fmu_states.push((p, None, None, None));
                }
                st
            }
            Op::Status(s, which, kind) => {
                self.slots[s].inst.get_any_status(which, fmi2StatusKind(kind))
            }
        };
        self.check(op, predicted, function, mark, status);
    }

    fn call(&mut self, s: usize, f: Function) -> RawStatus {
        if f == Function::FreeInstance {
            let slot = self.slots.swap_remove(s);
            drop(slot.inst);
            return 0;
        }
        let state = self.slots[s].state.unwrap_or(State::StepComplete);
        let time = self.slots[s].time.unwrap_or(0.0);
        let mut slot = self.slots.remove(s);
        let mut tmp = Some(slot.inst);
        let st = self.target.invoke(&mut tmp, f, state, time);
        slot.inst = tmp.expect("not freed");
        self.slots.insert(s, slot);
        st
    }

    /// Updates the predicted state, and checks the properties of the call.
    fn check(
        &mut self,
        op: Op,
        predicted: Option<State>,
        function: Option<Function>,
        mark: Option<u64>,
        status: RawStatus,
    ) {
        let on_forged = op.slot().is_some_and(|s| s < self.slots.len() && self.slots[s].forged);
        if on_forged {
            self.forged_calls += 1;
        }
        if status == 4 {
            // Also on an instance running on a forged state: what a decoded state holds is
            // validated (Model::check_restored), so a panic there is a defect too.
            self.fail(format!(
                "fmi2Fatal (a caught panic) from {op:?}{}",
                if on_forged { " on a forged state" } else { "" }
            ));
        }
        if !(0..=3).contains(&status) {
            self.fail(format!("status {status} (not an fmi2Status below fmi2Pending)"));
        }
        self.statuses[status as usize] += 1;
        let Some(s) = op.slot() else { return };
        if s >= self.slots.len() {
            return;
        }
        let log = mark.map(|m| self.slots[s].inst.log().take_since(m)).unwrap_or_default();
        if self.trace {
            println!(
                "    -> {status} {:?} {:?}",
                self.slots[s].state,
                log.iter().map(|r| r.message.as_str()).collect::<Vec<_>>()
            );
        }
        let logged = self.slots[s].errors_logged;
        if status == 3 && log.is_empty() && logged {
            self.fail(format!("fmi2Error without a log message from {op:?}"));
        }
        if let (Some(state), Some(f)) = (predicted, function) {
            if !f.allowed_in(state) {
                if status != 3 {
                    self.fail(format!(
                        "{} in state {} returned {status}, not fmi2Error",
                        f.name(),
                        state.name()
                    ));
                }
                if logged && !log.iter().any(|r| r.message.contains("illegal call in state")) {
                    self.fail(format!(
                        "{} in state {}: refused without saying why: {log:?}",
                        f.name(),
                        state.name()
                    ));
                }
                return;
            }
        }
        // The state machine's transitions (FMI 2.0 §4.2.4).
        let slot = &mut self.slots[s];
        let next = match (function, status) {
            (Some(Function::EnterInitializationMode), 0) => Some(State::InitializationMode),
            (Some(Function::ExitInitializationMode), 0) => Some(State::StepComplete),
            // A failure of the model moves our FMUs to Error; refused arguments change nothing.
            (Some(Function::ExitInitializationMode), _) => predicted.map(|_| State::Error),
            (Some(Function::DoStep), 0) => Some(State::StepComplete),
            (Some(Function::DoStep), _) => {
                // Refused arguments leave StepComplete, a failing model moves to Error: ask
                // fmi2GetStatus (allowed in StepComplete, not in Error), outside the count.
                let probe = slot.inst.get_any_status(0, fmi2DoStepStatus);
                slot.inst.log().take_all();
                predicted.map(|_| if probe == 0 { State::StepComplete } else { State::Error })
            }
            (Some(Function::Terminate), 0) => Some(State::Terminated),
            (Some(Function::Reset), 0) => {
                slot.forged = false;
                slot.time = Some(0.0);
                slot.stop = Some(None);
                Some(State::Instantiated)
            }
            (Some(Function::SetFMUstate), 0) => slot.state,
            (Some(Function::DeSerializeFMUstate), _) => slot.state,
            _ => slot.state,
        };
        slot.state = next;
        if slot.time.is_none() || slot.state.is_none() {
            // Learn the time back (fmi2LastSuccessfulTime), outside the counted calls.
            let (st, t) = slot.inst.real_status(fmi2LastSuccessfulTime);
            if st == 0 {
                slot.time = Some(t);
            }
            slot.inst.log().take_all();
        }
    }

    /// An instance function with a NULL or foreign component: refused, no crash.
    fn bad_component(&mut self, fill: Option<u8>, f: Function) {
        let c: *mut std::ffi::c_void = match fill {
            None => std::ptr::null_mut(),
            Some(b) => {
                self.foreign = [u64::from(b) * 0x0101_0101_0101_0101; 16];
                self.foreign.as_mut_ptr() as *mut std::ffi::c_void
            }
        };
        let fns = self.raw.functions();
        let mut buf = [0.0f64; 4];
        let mut ibuf = [0i32; 4];
        let mut sbuf = [fmi2OK; 4];
        let vrs = [0u32, 1];
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let mut size = 0usize;
        // SAFETY: the component is NULL or readable memory of 128 bytes (our FMUs read only its
        // first word to tell it is not theirs); every other pointer is valid.
        let status = unsafe {
            match f {
                Function::FreeInstance => {
                    (fns.free_instance)(c);
                    fmi2Error
                }
                Function::SetDebugLogging => (fns.set_debug_logging)(c, 1, 0, std::ptr::null()),
                Function::SetupExperiment => (fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                Function::EnterInitializationMode => (fns.enter_initialization_mode)(c),
                Function::ExitInitializationMode => (fns.exit_initialization_mode)(c),
                Function::Terminate => (fns.terminate)(c),
                Function::Reset => (fns.reset)(c),
                Function::GetReal => (fns.get_real)(c, vrs.as_ptr(), 2, buf.as_mut_ptr()),
                Function::GetInteger | Function::GetBoolean => {
                    (fns.get_integer)(c, vrs.as_ptr(), 2, ibuf.as_mut_ptr())
                }
                Function::SetReal => (fns.set_real)(c, vrs.as_ptr(), 2, buf.as_ptr()),
                Function::SetInteger | Function::SetBoolean => {
                    (fns.set_integer)(c, vrs.as_ptr(), 2, ibuf.as_ptr())
                }
                Function::GetFMUstate => (fns.get_fmu_state)(c, &mut st),
                Function::SetFMUstate => (fns.set_fmu_state)(c, st),
                Function::FreeFMUstate => (fns.free_fmu_state)(c, &mut st),
                Function::SerializedFMUstateSize => {
                    (fns.serialized_fmu_state_size)(c, st, &mut size)
                }
                Function::DoStep => (fns.do_step)(c, 0.0, 0.001, 0),
                Function::CancelStep => (fns.cancel_step)(c),
                Function::GetStatus => (fns.get_status)(c, fmi2DoStepStatus, sbuf.as_mut_ptr()),
                Function::GetRealStatus => {
                    (fns.get_real_status)(c, fmi2LastSuccessfulTime, buf.as_mut_ptr())
                }
                _ => (fns.get_boolean_status)(c, fmi2Terminated, ibuf.as_mut_ptr()),
            }
        }
        .0;
        if status != 3 {
            self.fail(format!(
                "{} with a {} component returned {status}",
                f.name(),
                if fill.is_none() { "NULL" } else { "foreign" }
            ));
        }
    }
}

/// Parses one corpus line into an op on slot 0 (or `@N op`).
fn parse_op(line: &str) -> Result<Option<Op>, String> {
    let line = line.trim();
    if line.is_empty() || line.starts_with('#') {
        return Ok(None);
    }
    let (s, rest) = match line.strip_prefix('@') {
        Some(r) => {
            let (n, rest) = r.split_once(' ').ok_or("@N needs an op")?;
            (n.parse::<usize>().map_err(|e| e.to_string())?, rest.trim())
        }
        None => (0, line),
    };
    let (word, args) = rest.split_once(' ').map_or((rest, ""), |(w, a)| (w, a.trim()));
    let nums = || -> Result<Vec<f64>, String> {
        args.split_whitespace().map(|a| a.parse::<f64>().map_err(|e| format!("{a}: {e}"))).collect()
    };
    let n = |i: usize| -> Result<f64, String> {
        nums()?.get(i).copied().ok_or_else(|| format!("{word}: argument {} missing", i + 1))
    };
    let f = |name: &str| {
        Function::ALL.into_iter().find(|f| f.name() == name || f.name() == format!("fmi2{name}"))
    };
    Ok(Some(match word {
        "instantiate" => Op::Instantiate {
            name: if args.is_empty() { "corpus".into() } else { args.to_string() },
            fmu_type: 1,
            guid_ok: true,
        },
        "instantiate_wrong_guid" => {
            Op::Instantiate { name: "corpus".into(), fmu_type: 1, guid_ok: false }
        }
        "instantiate_model_exchange" => {
            Op::Instantiate { name: "corpus".into(), fmu_type: 0, guid_ok: true }
        }
        "free" => Op::Free(s),
        "setup" => Op::Setup(s, None, n(0)?, nums()?.get(1).copied()),
        "set" => {
            let (name, value) = args.split_once(' ').unwrap_or((args, ""));
            Op::SetNamed(s, name.to_string(), value.to_string())
        }
        "set_real_vr" => Op::SetReal(s, vec![n(0)? as u32], vec![n(1)?]),
        "get_real_vr" => Op::GetReal(s, nums()?.into_iter().map(|x| x as u32).collect()),
        "step" => Op::DoStep(s, None, n(0)?),
        "step_at" => Op::DoStep(s, Some(n(0)?), n(1)?),
        "get_state" => Op::GetState(s, Handle::Null),
        "get_state_into" => Op::GetState(s, Handle::Own(n(0)? as usize)),
        "set_state" => Op::SetState(s, Handle::Own(n(0)? as usize)),
        "set_state_stale" => Op::SetState(s, Handle::Stale(0)),
        "set_state_other" => Op::SetState(s, Handle::Other(0)),
        "set_state_garbage" => Op::SetState(s, Handle::Garbage(n(0)? as u64)),
        "free_state" => Op::FreeState(s, Handle::Own(n(0)? as usize)),
        "free_state_stale" => Op::FreeState(s, Handle::Stale(0)),
        "serialize" => Op::Serialize(s, Handle::Own(n(0)? as usize)),
        "deserialize" => Op::Deserialize(s, Blob::Pool(n(0)? as usize)),
        "deserialize_truncated" => {
            Op::Deserialize(s, Blob::Truncate(n(0)? as usize, n(1)? as usize))
        }
        "deserialize_flipped" => {
            Op::Deserialize(s, Blob::Flip(n(0)? as usize, n(1)? as usize, n(2)? as u8))
        }
        "deserialize_rechecksummed" => {
            Op::Deserialize(s, Blob::Rechecksum(n(0)? as usize, n(1)? as usize, n(2)? as u8))
        }
        "deserialize_extended" => {
            Op::Deserialize(s, Blob::Extend(n(0)? as usize, vec![0; n(1)? as usize]))
        }
        "status" => Op::Status(s, n(0)? as u8, n(1)? as i32),
        "null_component" => {
            Op::BadComponent(None, f(args).ok_or_else(|| format!("no function {args}"))?)
        }
        "foreign_component" => {
            Op::BadComponent(Some(0x5a), f(args).ok_or_else(|| format!("no function {args}"))?)
        }
        other => match f(other) {
            Some(function) => Op::Call(s, function),
            None => return Err(format!("unknown op {other}")),
        },
    }))
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.replace('_', "").parse().ok()).unwrap_or(default)
}

#[test]
fn random_call_sequences_never_crash_and_follow_the_state_machine() {
    let calls_per_fmu = env_u64("ACTCCS_FUZZ_CALLS", 20_000);
    let seed = env_u64("ACTCCS_FUZZ_SEED", 0x0ac7_cc5f_u64);
    let trace = std::env::var_os("ACTCCS_FUZZ_TRACE").is_some();
    println!("fuzz_abi: seed {seed} (ACTCCS_FUZZ_SEED), {calls_per_fmu} calls per FMU (ACTCCS_FUZZ_CALLS)");

    let progress = Arc::new(AtomicU64::new(0));
    let current = Arc::new(std::sync::Mutex::new(String::new()));
    let recent = Arc::new(std::sync::Mutex::new(VecDeque::new()));
    {
        let (progress, current, recent) =
            (Arc::clone(&progress), Arc::clone(&current), Arc::clone(&recent));
        std::thread::spawn(move || {
            let mut last = (u64::MAX, Instant::now());
            loop {
                std::thread::sleep(Duration::from_millis(500));
                let now = progress.load(Ordering::Relaxed);
                if now != last.0 {
                    last = (now, Instant::now());
                } else if last.1.elapsed() > HANG {
                    let ops: Vec<String> =
                        recent.lock().map(|r| r.iter().cloned().collect()).unwrap_or_default();
                    eprintln!(
                        "fuzz_abi: HANG: call {now} of {} has run for {} s (seed {seed}); the last operations (the last one hangs):\n  {}",
                        current.lock().unwrap(),
                        HANG.as_secs(),
                        ops.join("\n  ")
                    );
                    std::process::abort();
                }
            }
        });
    }

    let corpus_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_corpus");
    let mut corpus: Vec<PathBuf> = std::fs::read_dir(&corpus_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    corpus.sort();
    assert!(corpus.len() >= 3, "the seed corpus in {} is missing", corpus_dir.display());

    let mut pool = Pool::default();
    for (k, id) in FMUS.iter().enumerate() {
        *current.lock().unwrap() = id.to_string();
        let unpacked = Unpacked::open(&fmu_path(id)).unwrap();
        let raw = unpacked.load().unwrap();
        let target = Target::new(&raw, &unpacked.md, unpacked.resource_uri());
        let started = Instant::now();
        let mut fuzzer = Fuzzer {
            id,
            target,
            raw: &raw,
            slots: Vec::new(),
            pool: &mut pool,
            rng: ChaCha8Rng::seed_from_u64(seed ^ (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)),
            calls: 0,
            progress: Arc::clone(&progress),
            trace,
            recent: Arc::clone(&recent),
            foreign: [0; 16],
            statuses: [0; 5],
            forged_calls: 0,
            in_corpus: true,
            model_exchange: unpacked.md.model_exchange.is_some(),
        };
        // The seed corpus: each file on fresh instances.
        for file in &corpus {
            let text = std::fs::read_to_string(file).unwrap();
            for (n, line) in text.lines().enumerate() {
                match parse_op(line) {
                    Ok(Some(op)) => fuzzer.run(op),
                    Ok(None) => {}
                    Err(e) => panic!("{}:{}: {e}", file.display(), n + 1),
                }
            }
            while !fuzzer.slots.is_empty() {
                fuzzer.run(Op::Free(0));
            }
        }
        let corpus_calls = fuzzer.calls;
        fuzzer.in_corpus = false;
        // Random sequences.
        while fuzzer.calls < corpus_calls + calls_per_fmu {
            let op = fuzzer.random_op();
            fuzzer.run(op);
        }
        while !fuzzer.slots.is_empty() {
            fuzzer.run(Op::Free(0));
        }
        let elapsed = started.elapsed();
        println!(
            "fuzz_abi: {id}: {} calls ({corpus_calls} from the corpus) in {:.2} s; statuses OK {} Warning {} Discard {} Error {}; {} serialized states pooled; {} calls on forged states",
            fuzzer.calls,
            elapsed.as_secs_f64(),
            fuzzer.statuses[0],
            fuzzer.statuses[1],
            fuzzer.statuses[2],
            fuzzer.statuses[3],
            fuzzer.pool.blobs.len(),
            fuzzer.forged_calls
        );
    }
}
