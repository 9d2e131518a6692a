//! Routing the FMU's log messages into the master's log (the `log` facade) and keeping the last
//! few per instance for error reports.
//!
//! The FMU calls the variadic C logger of `csrc/logger.c` with the `componentEnvironment` it was
//! given at instantiation: a pointer to this module's [`InstanceEnv`], whose first field is the
//! Rust sink the C shim calls with the formatted text.

use std::collections::VecDeque;
use std::ffi::{c_char, c_int, c_void};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::{LoggedMessages, Status};
use super::library::c_text;

/// How many recent messages an instance keeps for error reports.
const RECENT_CAPACITY: usize = 16;

/// The `log` target of every FMU message (filter with e.g. `RUST_LOG=srths::fmu=debug`).
pub const LOG_TARGET: &str = "srths::fmu";

/// The Rust function the C logger shim [`srths_fmi2_logger`] calls, as the first field of the
/// `#[repr(C)]` struct its componentEnvironment points at: the environment, the instanceName,
/// the status and the category as the FMU passed them, the message as received (a printf format;
/// NULL if the FMU passed NULL), and the formatted text (NULL if the message was NULL or not a
/// valid format).
pub type LogSink = extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    formatted: *const c_char,
);

pub use crate::ffi::srths_fmi2_logger;

/// Per-instance data the FMU's callbacks receive as `componentEnvironment`. Boxed by the
/// instance so its address is fixed from fmi2Instantiate to fmi2FreeInstance.
#[repr(C)]
pub struct InstanceEnv {
    /// Must stay the first field: `csrc/logger.c` reads it as `struct srths_log_env`.
    sink: LogSink,
    instance_name: String,
    /// Count of messages received so far; a message's sequence number is the count before it.
    logged: AtomicU64,
    recent: Mutex<VecDeque<(u64, String)>>,
}

impl InstanceEnv {
    pub fn new(instance_name: &str) -> Box<InstanceEnv> {
        Box::new(InstanceEnv {
            sink: log_sink,
            instance_name: instance_name.to_owned(),
            logged: AtomicU64::new(0),
            recent: Mutex::new(VecDeque::with_capacity(RECENT_CAPACITY)),
        })
    }

    /// A mark to pass to [`InstanceEnv::messages_since`]; one atomic load, no allocation.
    #[inline]
    pub fn mark(&self) -> u64 {
        self.logged.load(Ordering::Acquire)
    }

    /// The kept messages logged after `mark` (oldest first). If there are none, the last message
    /// logged before it, marked as earlier, so that an error report is never needlessly empty.
    pub fn messages_since(&self, mark: u64) -> LoggedMessages {
        let recent = self.recent.lock().unwrap_or_else(|p| p.into_inner());
        let mut messages: Vec<String> = recent
            .iter()
            .filter(|(sequence, _)| *sequence >= mark)
            .map(|(_, text)| text.clone())
            .collect();
        if let (true, Some((_, text))) = (messages.is_empty(), recent.back()) {
            messages.push(format!("(earlier) {text}"));
        }
        LoggedMessages(messages)
    }

    fn record(&self, text: String) {
        let mut recent = self.recent.lock().unwrap_or_else(|p| p.into_inner());
        let sequence = self.logged.load(Ordering::Relaxed);
        if recent.len() == RECENT_CAPACITY {
            recent.pop_front();
        }
        recent.push_back((sequence, text));
        self.logged.store(sequence + 1, Ordering::Release);
    }
}

/// The `log` level of an FMU message of the given status.
fn level(status: Status) -> log::Level {
    match status {
        Status::Ok | Status::Pending => log::Level::Info,
        Status::Warning | Status::Discard => log::Level::Warn,
        Status::Error | Status::Fatal => log::Level::Error,
    }
}

/// Called by `srths_fmi2_logger` (C) with the message as received and as formatted; logs the
/// formatted text, or the raw format if it could not be formatted.
extern "C" fn log_sink(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    formatted: *const c_char,
) {
    // A panic must not unwind into the FMU's C frames.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: env is the InstanceEnv this importer passed as componentEnvironment (the C shim
        // only calls us with a non-null env), alive until fmi2FreeInstance returns; the strings
        // come from the FMU and the shim as NUL-terminated strings or null.
        let (env, reported_name, category, message) = unsafe {
            (
                &*(env as *const InstanceEnv),
                c_text(instance_name),
                c_text(category),
                c_text(if formatted.is_null() {
                    format
                } else {
                    formatted
                }),
            )
        };
        let status = Status::from_raw(status);
        let name = if reported_name.is_empty() {
            env.instance_name.as_str()
        } else {
            reported_name.as_str()
        };
        log::log!(target: LOG_TARGET, level(status), "[{name}] {status} {category}: {message}");
        env.record(format!("{status} {category}: {message}"));
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi;
    use std::ffi::CString;

    #[test]
    fn c_shim_formats_printf_arguments_and_keeps_messages_in_order() {
        let env = InstanceEnv::new("unit");
        let raw_env = &*env as *const InstanceEnv as *mut c_void;
        let format = CString::new("x = %d, y = %.3f, %s").unwrap();
        let word = CString::new("done").unwrap();
        let category = CString::new("logAll").unwrap();
        let mark = env.mark();
        // SAFETY: the shim receives a valid env and a format matching its arguments.
        unsafe {
            ffi::srths_fmi2_logger(
                raw_env,
                std::ptr::null(),
                1,
                category.as_ptr(),
                format.as_ptr(),
                42 as c_int,
                0.5f64,
                word.as_ptr(),
            );
        }
        let messages = env.messages_since(mark);
        assert_eq!(
            messages.0,
            vec!["fmi2Warning logAll: x = 42, y = 0.500, done".to_owned()]
        );
    }

    #[test]
    fn c_shim_passes_messages_longer_than_its_stack_buffer_whole() {
        let env = InstanceEnv::new("unit");
        let raw_env = &*env as *const InstanceEnv as *mut c_void;
        let long = "m".repeat(5000);
        let argument = CString::new(long.clone()).unwrap();
        let format = CString::new("<%s>").unwrap();
        // SAFETY: as above.
        unsafe {
            ffi::srths_fmi2_logger(
                raw_env,
                std::ptr::null(),
                3,
                std::ptr::null(),
                format.as_ptr(),
                argument.as_ptr(),
            );
        }
        assert_eq!(
            env.messages_since(0).0,
            vec![format!("fmi2Error : <{long}>")]
        );
    }

    #[test]
    fn only_the_last_messages_are_kept_and_marks_select_new_ones() {
        let env = InstanceEnv::new("unit");
        for i in 0..(RECENT_CAPACITY + 4) {
            env.record(format!("message {i}"));
        }
        let all = env.messages_since(0).0;
        assert_eq!(all.len(), RECENT_CAPACITY);
        assert_eq!(all[0], "message 4");
        let mark = env.mark();
        assert_eq!(
            env.messages_since(mark).0,
            vec![format!("(earlier) message {}", RECENT_CAPACITY + 3)]
        );
        env.record("fresh".to_owned());
        assert_eq!(env.messages_since(mark).0, vec!["fresh".to_owned()]);
    }
}
