//! FMU states: copies of an instance (fmi2GetFMUstate) and their byte form
//! (fmi2SerializeFMUstate). A restored state continues bit-for-bit like the original because it
//! holds every value and the whole model, and f64 round-trips exactly through postcard.
//!
//! Byte layout: `ACTCCSS1` | u32 identifier length | identifier | u32 GUID length | GUID |
//! u64 payload length | payload (postcard) | u64 FNV-1a checksum of everything before it.
//! Blobs of another FMU, of another version of this one, truncated or corrupted ones are refused.

use serde::{Deserialize, Serialize};

use crate::guid::fnv1a;
use crate::instance::{guid_of, Instance, Interface};
use crate::lifecycle::LifeState;
use crate::model::Model;
use crate::values::Values;

const MAGIC: &[u8; 8] = b"ACTCCSS1";

/// A copy of everything that determines an instance's future.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Snapshot<M: Model> {
    model: M,
    values: Values,
    time: f64,
    stop_time: Option<f64>,
    state: u8,
    init_dirty: bool,
}

fn state_code(s: LifeState) -> u8 {
    LifeState::ALL.iter().position(|x| *x == s).unwrap_or(0) as u8
}

impl<M: Model> Snapshot<M> {
    pub(crate) fn of(instance: &Instance<M>) -> Snapshot<M> {
        Snapshot {
            model: instance.model.clone(),
            values: instance.values.clone(),
            time: instance.time,
            stop_time: instance.stop_time,
            state: state_code(instance.state),
            init_dirty: instance.init_dirty,
        }
    }

    pub(crate) fn restore(&self, instance: &mut Instance<M>) {
        instance.model = self.model.clone();
        instance.values = self.values.clone();
        instance.time = self.time;
        instance.stop_time = self.stop_time;
        instance.state = LifeState::ALL[usize::from(self.state)];
        instance.init_dirty = self.init_dirty;
        instance.me_dirty = true;
    }

    /// Why this state cannot be set into an instance of `interface`, if it cannot: a
    /// deserialized state may come from an instance of the other interface, whose modes this
    /// one does not have (the modes both have fit either).
    pub(crate) fn misfit(&self, interface: Interface) -> Option<String> {
        let state = LifeState::ALL[usize::from(self.state)];
        let fits = match interface {
            Interface::CoSimulation => state.spec().is_some(),
            Interface::ModelExchange => state.me_spec().is_some(),
        };
        (!fits).then(|| {
            format!(
                "the FMU state is in {}, a state of the other interface than this instance's ({:?})",
                state.name(),
                interface
            )
        })
    }

    pub(crate) fn to_bytes(&self) -> Result<Vec<u8>, String> {
        let payload = postcard::to_stdvec(self)
            .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
        let guid = guid_of::<M>();
        let id = M::INFO.identifier.as_bytes();
        let mut out = Vec::with_capacity(payload.len() + 64);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&(id.len() as u32).to_le_bytes());
        out.extend_from_slice(id);
        out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        out.extend_from_slice(guid.as_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        let checksum = fnv1a(&out, 0);
        out.extend_from_slice(&checksum.to_le_bytes());
        Ok(out)
    }

    pub(crate) fn from_bytes(bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let mut reader = Reader { bytes, at: 0 };
        if reader.take(MAGIC.len())? != MAGIC {
            return Err("not an ACTCCS FMU state (bad magic)".into());
        }
        let id_len = reader.u32()? as usize;
        let id = reader.take(id_len)?;
        if id != M::INFO.identifier.as_bytes() {
            return Err(format!(
                "the state belongs to FMU \"{}\", not \"{}\"",
                String::from_utf8_lossy(id),
                M::INFO.identifier
            ));
        }
        let guid_len = reader.u32()? as usize;
        let guid = reader.take(guid_len)?;
        if guid != guid_of::<M>().as_bytes() {
            return Err(format!(
                "the state was made by another version of {} (GUID {})",
                M::INFO.identifier,
                String::from_utf8_lossy(guid)
            ));
        }
        let payload_len =
            usize::try_from(reader.u64()?).map_err(|_| "payload length out of range")?;
        let payload = reader.take(payload_len)?;
        let body_len = reader.at;
        let checksum = reader.u64()?;
        if reader.at != bytes.len() {
            return Err(format!("{} trailing bytes after the state", bytes.len() - reader.at));
        }
        if fnv1a(&bytes[..body_len], 0) != checksum {
            return Err("checksum mismatch: the state is corrupted".into());
        }
        let snapshot: Snapshot<M> = postcard::from_bytes(payload)
            .map_err(|e| format!("cannot decode the FMU state: {e}"))?;
        if !snapshot.values.matches_table(M::VARIABLES)
            || usize::from(snapshot.state) >= LifeState::ALL.len()
        {
            return Err("the state does not fit this FMU's variables".into());
        }
        snapshot
            .model
            .check_restored()
            .map_err(|e| format!("the state is not one this FMU can be in: {e}"))?;
        Ok(snapshot)
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|end| *end <= self.bytes.len());
        let end = end.ok_or_else(|| {
            format!(
                "truncated: {} bytes, needed {} more at offset {}",
                self.bytes.len(),
                n,
                self.at
            )
        })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn u64(&mut self) -> Result<u64, String> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
}
