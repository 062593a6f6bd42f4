//! FMU states of an FMI 3.0 instance: fmi3GetFMUState, fmi3SetFMUState, fmi3FreeFMUState,
//! fmi3SerializedFMUStateSize, fmi3SerializeFMUState and fmi3DeserializeFMUState, behind the
//! methods the FMI 2.0 [`crate::import::Slave`] has, with the same rules: a state is only given
//! back to the instance that made it ([`StateBook`]), a serialized size above
//! [`MAX_SERIALIZED_STATE`] is refused before anything is allocated, and nothing is called
//! unless the description declares canGetAndSetFMUState (and canSerializeFMUState to
//! serialize).

use std::ptr;

use actccs_fmi_sys::fmi3::fmi3FMUState;

use super::Slave3;
use crate::import::error::FmiError;
use crate::import::fmu::importer_record;
use crate::import::fmu_state::FmuState;
use crate::import::raw::MAX_SERIALIZED_STATE;

impl Slave3 {
    fn require_state_support(
        &self,
        function: &'static str,
        serialize: bool,
    ) -> Result<(), FmiError> {
        let binary = &self.binary;
        if !binary.can_get_and_set_fmu_state {
            return Err(self.refuse(
                function,
                format!("{} does not declare canGetAndSetFMUState", binary.model_name),
            ));
        }
        if serialize && !binary.can_serialize_fmu_state {
            return Err(self.refuse(
                function,
                format!("{} does not declare canSerializeFMUState", binary.model_name),
            ));
        }
        Ok(())
    }

    /// The library's `function`, which FMI 3.0 requires of every FMU (§2.3.1) but is resolved
    /// only when present, or the refusal naming it.
    fn state_function<T: Copy>(&self, function: &'static str, f: Option<T>) -> Result<T, FmiError> {
        f.ok_or_else(|| {
            self.refuse(function, format!("{} does not export {function}", self.binary.model_name))
        })
    }

    fn require_owner(&self, function: &'static str, state: &FmuState) -> Result<(), FmiError> {
        self.states.check(state).map_err(|why| self.refuse(function, why))
    }

    fn new_state(
        &mut self,
        ptr: fmi3FMUState,
        function: &'static str,
    ) -> Result<FmuState, FmiError> {
        self.states.add(ptr, function).map_err(|why| self.refuse(function, why))
    }

    /// fmi3GetFMUState into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, FmiError> {
        const F: &str = "fmi3GetFMUState";
        self.require_state_support(F, false)?;
        let f = self.state_function(F, self.binary.loaded.functions.get_fmu_state)?;
        let mut state: fmi3FMUState = ptr::null_mut();
        // SAFETY: a live instance; `state` holds NULL: it asks the FMU for a new state.
        self.call(F, |i| unsafe { f(i, &mut state) })?;
        self.new_state(state, F)
    }

    /// fmi3GetFMUState into an existing state of this instance (the FMU may reuse its memory):
    /// for the save-every-step pattern of a rollback master.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<(), FmiError> {
        const F: &str = "fmi3GetFMUState";
        self.require_owner(F, state)?;
        let f = self.state_function(F, self.binary.loaded.functions.get_fmu_state)?;
        let mut ptr = state.ptr();
        // SAFETY: a live instance; `ptr` is a live state of it (require_owner).
        self.call(F, |i| unsafe { f(i, &mut ptr) })?;
        self.states.moved(state, ptr);
        Ok(())
    }

    /// fmi3SetFMUState. The terminateSimulation of the last fmi3DoStep no longer holds: the
    /// instance is back at the state's time.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<(), FmiError> {
        const F: &str = "fmi3SetFMUState";
        self.require_owner(F, state)?;
        let f = self.state_function(F, self.binary.loaded.functions.set_fmu_state)?;
        let ptr = state.ptr();
        // SAFETY: a live instance; `ptr` is a live state of it (require_owner).
        self.call(F, |i| unsafe { f(i, ptr) })?;
        self.terminate_requested = false;
        self.last_successful_time = f64::NAN;
        Ok(())
    }

    /// fmi3FreeFMUState. A state of another instance is left alone; a failure (or that) is
    /// recorded in this instance's log rather than returned.
    pub fn free_fmu_state(&mut self, state: FmuState) {
        const F: &str = "fmi3FreeFMUState";
        let refused = self
            .require_owner(F, &state)
            .and_then(|()| self.state_function(F, self.binary.loaded.functions.free_fmu_state));
        let f = match refused {
            Ok(f) => f,
            Err(e) => return e.messages.into_iter().for_each(|m| self.log().push(m)),
        };
        self.states.remove(&state);
        let mut ptr = state.ptr();
        // SAFETY: a live instance; `ptr` was a live state of it (require_owner), forgotten by
        // the book before the call and never used again.
        if let Err(e) = self.call(F, |i| unsafe { f(i, &mut ptr) }) {
            // Put the messages back, with a note of which call failed.
            let note = importer_record(self.name(), e.to_string(), self.log().time());
            e.messages.into_iter().for_each(|m| self.log().push(m));
            self.log().push(note);
        }
    }

    /// fmi3SerializedFMUStateSize and fmi3SerializeFMUState.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, FmiError> {
        const SIZE: &str = "fmi3SerializedFMUStateSize";
        const F: &str = "fmi3SerializeFMUState";
        self.require_state_support(F, true)?;
        self.require_owner(F, state)?;
        let fns = &self.binary.loaded.functions;
        let size_of = self.state_function(SIZE, fns.serialized_fmu_state_size)?;
        let serialize = self.state_function(F, fns.serialize_fmu_state)?;
        let ptr = state.ptr();
        let mut size = 0usize;
        // SAFETY: a live instance; `ptr` is a live state of it (require_owner); `size` is
        // writable.
        self.call(SIZE, |i| unsafe { size_of(i, ptr, &mut size) })?;
        if size > MAX_SERIALIZED_STATE {
            return Err(self.refuse(
                SIZE,
                format!(
                    "{SIZE} returned {size} bytes, more than the {MAX_SERIALIZED_STATE} this \
                     importer allows"
                ),
            ));
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: as above; `bytes` holds the `size` writable bytes the FMU asked for.
        self.call(F, |i| unsafe { serialize(i, ptr, bytes.as_mut_ptr(), bytes.len()) })?;
        Ok(bytes)
    }

    /// fmi3DeserializeFMUState into a new state of this instance.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, FmiError> {
        const F: &str = "fmi3DeserializeFMUState";
        self.require_state_support(F, true)?;
        let f = self.state_function(F, self.binary.loaded.functions.deserialize_fmu_state)?;
        let mut state: fmi3FMUState = ptr::null_mut();
        // SAFETY: a live instance; `bytes` is readable for its length; `state` holds NULL: the
        // FMU makes a new state.
        self.call(F, |i| unsafe { f(i, bytes.as_ptr(), bytes.len(), &mut state) })?;
        self.new_state(state, F)
    }

    /// Frees the states still alive, before the instance is freed (drop).
    pub(super) fn free_live_states(&mut self) {
        let Some(f) = self.binary.loaded.functions.free_fmu_state else {
            return;
        };
        for mut state in self.states.drain() {
            // SAFETY: a live state of this live instance, freed once and not used again.
            unsafe { f(self.instance, &mut state) };
        }
    }
}
