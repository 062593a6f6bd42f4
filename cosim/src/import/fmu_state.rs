//! [`FmuState`], the importer's handle of a saved FMU state, and `StateBook`, the list of the
//! states one instance made: shared by the FMI 2.0 [`crate::import::Slave`] and the FMI 3.0
//! [`crate::import::fmi3::Slave3`], so that a state is only ever given back to the instance
//! that made it, whichever standard (fmi2FMUstate and fmi3FMUState are both `void*`).

use std::ffi::c_void;
use std::sync::atomic::{AtomicU64, Ordering};

/// One counter for the instances of both standards: a state of an FMI 2.0 instance is never
/// taken for one of an FMI 3.0 instance of the same number.
static NEXT_OWNER: AtomicU64 = AtomicU64::new(1);

/// An FMU state saved with `get_fmu_state` or `deserialize_fmu_state` of a Slave (FMI 2.0) or
/// Slave3 (FMI 3.0). It belongs to the instance that made it and can only be used with that
/// instance: free it with its `free_fmu_state`; states still alive when the instance drops are
/// freed then.
#[derive(Debug)]
pub struct FmuState {
    ptr: *mut c_void,
    owner: u64,
}

// SAFETY: the pointer is an opaque handle, only ever passed back to its owning instance
// (checked by `owner`), which is itself Send; FmuState never dereferences it.
unsafe impl Send for FmuState {}

impl FmuState {
    /// The FMU's handle, to pass back to the FMU that made it.
    pub(crate) fn ptr(&self) -> *mut c_void {
        self.ptr
    }
}

/// The live states of one instance.
#[derive(Debug)]
pub(crate) struct StateBook {
    owner: u64,
    live: Vec<*mut c_void>,
}

impl Default for StateBook {
    fn default() -> StateBook {
        StateBook { owner: NEXT_OWNER.fetch_add(1, Ordering::Relaxed), live: Vec::new() }
    }
}

impl StateBook {
    /// Ok when `state` is a live state of this instance, else the reason it cannot be used.
    pub fn check(&self, state: &FmuState) -> Result<(), String> {
        if state.owner == self.owner && self.live.contains(&state.ptr) {
            Ok(())
        } else {
            Err("the FMU state belongs to another instance (or was freed)".into())
        }
    }

    /// The state `function` returned, now live; a NULL one is refused (the FMU said OK but
    /// gave nothing).
    pub fn add(&mut self, ptr: *mut c_void, function: &str) -> Result<FmuState, String> {
        if ptr.is_null() {
            return Err(format!("{function} succeeded but returned no state"));
        }
        self.live.push(ptr);
        Ok(FmuState { ptr, owner: self.owner })
    }

    /// The FMU moved `state` to `ptr` when asked to update it (FMI lets it reallocate).
    pub fn moved(&mut self, state: &mut FmuState, ptr: *mut c_void) {
        if ptr != state.ptr {
            if let Some(slot) = self.live.iter_mut().find(|p| **p == state.ptr) {
                *slot = ptr;
            }
            state.ptr = ptr;
        }
    }

    /// `state` is being freed: forgotten before the FMU frees it.
    pub fn remove(&mut self, state: &FmuState) {
        self.live.retain(|p| *p != state.ptr);
    }

    /// Every live state, forgotten (the instance is dropping: it frees them).
    pub fn drain(&mut self) -> Vec<*mut c_void> {
        std::mem::take(&mut self.live)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_is_only_good_for_the_book_that_made_it_until_removed() {
        let (mut a, mut b) = (StateBook::default(), StateBook::default());
        let mut x = 1u8;
        let mut y = 2u8;
        let px = &mut x as *mut u8 as *mut c_void;
        let py = &mut y as *mut u8 as *mut c_void;
        let mut s = a.add(px, "fmi3GetFMUState").unwrap();
        assert_eq!(a.check(&s), Ok(()));
        assert!(b.check(&s).unwrap_err().contains("another instance"));
        // The same pointer in another book is still not the other book's state.
        let t = b.add(px, "fmi3GetFMUState").unwrap();
        assert!(a.check(&t).is_err());
        a.moved(&mut s, py);
        assert_eq!(s.ptr(), py);
        assert_eq!(a.check(&s), Ok(()));
        a.remove(&s);
        assert!(a.check(&s).is_err());
        assert_eq!(
            a.add(std::ptr::null_mut(), "fmi3GetFMUState").unwrap_err(),
            "fmi3GetFMUState succeeded but returned no state"
        );
        assert_eq!(b.drain(), vec![px]);
        assert!(b.check(&t).is_err());
    }
}
