//! The importer's logger callback, with the categories fmi2SetDebugLogging (or
//! fmi3SetDebugLogging) switched on.

use std::ffi::CString;
use std::os::raw::c_char;

use actccs_fmi_sys::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};

use crate::ffi::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Discard, fmi2Error, fmi2Fatal, fmi2OK,
    fmi2Status, fmi2Warning,
};
use crate::variables::LogCategory;

/// The importer's callback and the environment to pass it, of whichever standard the instance
/// was made by: FMI 2.0's is printf-style and takes the instance name, FMI 3.0's takes the
/// finished message and no name.
#[derive(Clone, Copy)]
pub enum Callback {
    Fmi2(fmi2CallbackLogger, fmi2ComponentEnvironment),
    Fmi3(fmi3LogMessageCallback, fmi3InstanceEnvironment),
}

/// Errors, fatal errors and warnings are always reported (an importer that switched logging off
/// still needs to know why a call failed); events and calls only when switched on.
const ALWAYS_ON: u8 = (1 << LogCategory::Warning as u8)
    | (1 << LogCategory::Error as u8)
    | (1 << LogCategory::Fatal as u8);

pub struct Logger {
    callback: Callback,
    instance_name: CString,
    enabled: u8,
}

impl Logger {
    pub fn new(callback: Callback, instance_name: CString, logging_on: bool) -> Logger {
        let mut logger = Logger { callback, instance_name, enabled: ALWAYS_ON };
        logger.set_all(logging_on);
        logger
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// fmi2SetDebugLogging with no categories: all on, or only the always-on ones.
    pub fn set_all(&mut self, on: bool) {
        self.enabled =
            if on { LogCategory::ALL.iter().fold(0, |bits, c| bits | c.bit()) } else { ALWAYS_ON };
    }

    /// fmi2SetDebugLogging with categories: switches just those.
    pub fn set(&mut self, category: LogCategory, on: bool) {
        if on {
            self.enabled |= category.bit();
        } else {
            self.enabled &= !category.bit();
        }
    }

    #[inline]
    pub fn is_enabled(&self, category: LogCategory) -> bool {
        self.enabled & category.bit() != 0
    }

    pub fn event(&self, message: &str) {
        self.log(fmi2OK, LogCategory::Events, message);
    }

    pub fn call(&self, message: &str) {
        self.log(fmi2OK, LogCategory::Calls, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(fmi2Warning, LogCategory::Warning, message);
    }

    /// An fmi2Discard (category logStatusError, which FMI 2.0 names for Error and Discard).
    pub fn discard(&self, message: &str) {
        self.log(fmi2Discard, LogCategory::Error, message);
    }

    pub fn error(&self, message: &str) {
        self.log(fmi2Error, LogCategory::Error, message);
    }

    pub fn fatal(&self, message: &str) {
        self.log(fmi2Fatal, LogCategory::Fatal, message);
    }

    pub fn log(&self, status: fmi2Status, category: LogCategory, message: &str) {
        if self.is_enabled(category) {
            log_to(self.callback, &self.instance_name, status, category, message);
        }
    }
}

/// The longest message passed to the importer's logger, in bytes. A message quoting a value
/// (a malformed String parameter of 24 MB, say) keeps its start and its end, where the reason
/// is, and says how long it was.
pub const MAX_MESSAGE: usize = 2048;

/// `message` if it is at most [`MAX_MESSAGE`] bytes; otherwise its first and last part around a
/// note of the length, within the bound.
pub fn abbreviate(message: &str) -> std::borrow::Cow<'_, str> {
    if message.len() <= MAX_MESSAGE {
        return message.into();
    }
    const HEAD: usize = 1536;
    const TAIL: usize = 384;
    let mut head = HEAD;
    while !message.is_char_boundary(head) {
        head -= 1;
    }
    let mut tail = message.len() - TAIL;
    while !message.is_char_boundary(tail) {
        tail += 1;
    }
    format!(
        "{} [... {} of {} bytes left out ...] {}",
        &message[..head],
        tail - head,
        message.len(),
        &message[tail..]
    )
    .into()
}

/// Calls the callback (if any) with the message, abbreviated to at most about [`MAX_MESSAGE`]
/// bytes: FMI 2.0's through "%s", FMI 3.0's as it is. The status is FMI 2.0's, whose values
/// fmi3Status shares (OK 0 to Fatal 4; fmi2Pending is never logged).
///
/// Crate-private: it calls an arbitrary C function pointer with an arbitrary environment, which
/// is only sound for the pair the importer handed to fmi2Instantiate or
/// fmi3InstantiateCoSimulation (a public safe fn would let any caller pass garbage;
/// clippy::not_unsafe_ptr_arg_deref).
pub(crate) fn log_to(
    callback: Callback,
    instance_name: &CString,
    status: fmi2Status,
    category: LogCategory,
    message: &str,
) {
    // Interior NULs would cut the message short in C; show them instead.
    let text = || CString::new(abbreviate(message).replace('\0', "\\0")).unwrap_or_default();
    let category = CString::new(category.name()).unwrap_or_default();
    match callback {
        Callback::Fmi2(Some(callback), environment) => {
            let text = text();
            // SAFETY: the importer gave us this callback for this purpose; every pointer passed
            // is a valid NUL-terminated string that outlives the call, and "%s" consumes
            // exactly one.
            unsafe {
                callback(
                    environment,
                    instance_name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr() as *const c_char,
                    text.as_ptr(),
                );
            }
        }
        Callback::Fmi3(Some(callback), environment) => {
            let text = text();
            // SAFETY: as above; FMI 3.0's callback takes the message itself.
            unsafe { callback(environment, fmi3Status(status.0), category.as_ptr(), text.as_ptr()) }
        }
        Callback::Fmi2(None, _) | Callback::Fmi3(None, _) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_messages_keep_both_ends_and_say_how_long_they_were() {
        let short = "k = -1: must be > 0";
        assert_eq!(abbreviate(short), short);
        let value = "é".repeat(12 << 20); // 24 MiB of two-byte characters
        let message = format!("line = \"{value}\": not a JSON list");
        let cut = abbreviate(&message);
        assert!(cut.len() <= MAX_MESSAGE + 64, "{} bytes", cut.len());
        assert!(cut.starts_with("line = \"éé"));
        assert!(cut.ends_with("éé\": not a JSON list"));
        assert!(cut.contains(&format!("of {} bytes left out", message.len())), "{cut:.80}");
    }
}
