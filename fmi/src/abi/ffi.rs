//! Every unsafe operation of the export side, each a small primitive with its contract. The
//! functions of [`crate::abi`] are safe code around these: they turn the host's pointers into
//! references here, once, and check each one before it becomes a reference.
//!
//! - [`Comp::from_raw`] and [`Comp::free_raw`]: an fmi2Component back to the instance. The
//!   component starts with a `#[repr(C)]` [`Header`] (a magic number and a per-model tag); the
//!   header is read by value (`ptr::read`) before any reference is formed, so a component of
//!   another srths FMU in the same process (other tag), or of another FMU altogether (no magic),
//!   is refused rather than reinterpreted.
//! - [`slice`], [`slice_mut`], [`c_str`]: the host's arrays and strings.
//! - [`HostLogger`]: the host's logger, called only through the pair it was given with.
//! - [`state_handle`], [`store_state`], [`free_state`]: fmi2FMUstate handles.

use std::ffi::{CStr, CString, c_char};
use std::mem::{align_of, size_of};
use std::ptr;

use srths_fmi_sys::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2Component, fmi2ComponentEnvironment,
    fmi2FMUstate,
};

use crate::instance::{Category, FmiError, Instance, LogRecord};
use crate::model::Model;

/// "SRTHSFMU": the first word of every srths component.
const COMPONENT_MAGIC: u64 = 0x5352_5448_5346_4d55;
/// "SRTHSSTA": the first word of every srths FMU state handle.
const STATE_HANDLE_MAGIC: u64 = 0x5352_5448_5353_5441;

/// 64-bit FNV-1a of `bytes`, continuing from `hash`.
const fn fnv1a(bytes: &[u8], mut hash: u64) -> u64 {
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

/// The tag of model `M`'s components, computed at compile time: the FNV-1a hash of its
/// modelIdentifier (unique per FMU: it names the binary), its modelName and the layer's version
/// (the layout of [`Comp`] is the layer's), each followed by a NUL.
pub(super) const fn model_tag<M: Model>() -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325;
    let parts = [
        M::INFO.model_identifier.as_bytes(),
        M::INFO.model_name.as_bytes(),
        env!("CARGO_PKG_VERSION").as_bytes(),
    ];
    let mut i = 0;
    while i < parts.len() {
        hash = fnv1a(parts[i], hash);
        hash = fnv1a(&[0], hash);
        i += 1;
    }
    hash
}

/// The first bytes of every srths component.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Header {
    magic: u64,
    tag: u64,
}

/// The host's logger and its componentEnvironment, as given in fmi2CallbackFunctions.
///
/// Invariant (established by [`HostLogger::from_callbacks`]): `logger`, if not NULL, may be
/// called with `env` during any call on the instance, as FMI 2.0 allows.
#[derive(Clone, Copy)]
pub(super) struct HostLogger {
    logger: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
}

impl HostLogger {
    /// Copies the logger out of the host's callbacks; `None` for a NULL or misaligned pointer.
    ///
    /// # Safety
    /// `functions` is NULL or points at an `fmi2CallbackFunctions` valid for reads, whose logger
    /// (if not NULL) is a printf-like function the FMU may call with its componentEnvironment
    /// while the instance lives (the host's promise in FMI 2.0, section 2.1.5).
    pub(super) unsafe fn from_callbacks(functions: *const fmi2CallbackFunctions) -> Option<Self> {
        if functions.is_null() || !functions.is_aligned() {
            return None;
        }
        // SAFETY: non-NULL, aligned, and valid for reads by the caller's contract; the struct
        // is plain data (Copy), read by value.
        let functions = unsafe { ptr::read(functions) };
        Some(HostLogger {
            logger: functions.logger,
            env: functions.component_environment,
        })
    }

    /// Passes one message to the host's logger (nothing if it is NULL). The logger treats the
    /// message as a printf-like format, so `%` is escaped as `%%`; NUL bytes (impossible in a C
    /// string) become spaces.
    pub(super) fn emit(&self, name: &CStr, rec: &LogRecord) {
        let Some(log) = self.logger else { return };
        let text = rec.message.replace('%', "%%").replace('\0', " ");
        let text = CString::new(text).expect("NUL bytes replaced");
        let category = category_name(rec.category);
        // SAFETY: the logger and its environment are the host's pair (the type's invariant);
        // the three strings are NUL-terminated and outlive the call; the message has every `%`
        // escaped, so the format reads no variadic argument.
        unsafe {
            log(
                self.env,
                name.as_ptr(),
                rec.status as srths_fmi_sys::fmi2Status,
                category.as_ptr(),
                text.as_ptr(),
            )
        };
    }
}

fn category_name(c: Category) -> &'static CStr {
    match c {
        Category::Events => c"logEvents",
        Category::Warning => c"logStatusWarning",
        Category::Error => c"logStatusError",
        Category::Fatal => c"logStatusFatal",
    }
}

/// One instance as the host holds it: the fmi2Component points here.
#[repr(C)]
pub(super) struct Comp<M: Model> {
    /// Must stay the first field: [`Comp::from_raw`] reads it before anything else.
    header: Header,
    /// The instance: values, model, state machine, log buffer.
    pub(super) instance: Instance<M>,
    /// The host's logger.
    pub(super) logger: HostLogger,
    /// The instanceName, passed back to the logger.
    pub(super) name: CString,
    /// The strings of the last fmi2GetString, alive until the next one.
    pub(super) strings: Vec<CString>,
}

impl<M: Model> Comp<M> {
    const HEADER: Header = Header {
        magic: COMPONENT_MAGIC,
        tag: model_tag::<M>(),
    };

    /// A new component, boxed (its address is the fmi2Component).
    pub(super) fn new(instance: Instance<M>, logger: HostLogger, name: CString) -> Box<Self> {
        Box::new(Comp {
            header: Self::HEADER,
            instance,
            logger,
            name,
            strings: Vec::new(),
        })
    }

    /// The fmi2Component of a component; [`Comp::free_raw`] takes it back.
    pub(super) fn into_raw(comp: Box<Self>) -> fmi2Component {
        Box::into_raw(comp).cast()
    }

    /// The component behind `c`, if `c` is a live component of model `M`: `None` for NULL, a
    /// misaligned pointer, or a header that is not `M`'s (another srths FMU's component, or
    /// another FMU's).
    ///
    /// # Safety
    /// `c` is NULL, or a component returned by an fmi2Instantiate in this process (of any FMU)
    /// and not yet freed, whose first 16 bytes are readable (true of every srths component,
    /// and of any other FMU's instance that is at least 16 bytes). No other call uses the same
    /// component at the same time (FMI 2.0: one call at a time per instance).
    pub(super) unsafe fn from_raw<'a>(c: fmi2Component) -> Option<&'a mut Self> {
        let p = c.cast::<Self>();
        if p.is_null() || !p.is_aligned() {
            return None;
        }
        // SAFETY: p is non-NULL and aligned for Comp<M>, hence for its first field; its first 16
        // bytes are readable by the caller's contract. The header is two integers read by value:
        // no reference to memory that may not be a Comp<M> is formed.
        let header = unsafe { ptr::read(p.cast::<Header>()) };
        if header != Self::HEADER {
            return None;
        }
        // SAFETY: the header is M's, so p came from `into_raw` of a Box<Comp<M>> (the tag is a
        // 64-bit hash of this model's identity) and was not freed (`free_raw` clears the header
        // first); no other call uses it now (the caller's contract), so the reference is unique.
        Some(unsafe { &mut *p })
    }

    /// Frees the component behind `c` if it is a live component of model `M` (see
    /// [`Comp::from_raw`]); returns whether it was.
    ///
    /// # Safety
    /// As for [`Comp::from_raw`]; the host does not use `c` again (fmi2FreeInstance).
    pub(super) unsafe fn free_raw(c: fmi2Component) -> bool {
        // SAFETY: the caller's contract is from_raw's.
        let Some(comp) = (unsafe { Self::from_raw(c) }) else {
            return false;
        };
        comp.header = Header { magic: 0, tag: 0 };
        let p: *mut Self = comp;
        // SAFETY: p came from Box::into_raw in `into_raw` (the header matched), the reference
        // above is not used again, and the host gives the component up.
        drop(unsafe { Box::from_raw(p) });
        true
    }

    /// Passes the collected messages to the host's logger.
    pub(super) fn flush_log(&mut self) {
        if self.instance.has_log() {
            self.flush_log_cold();
        }
    }

    #[cold]
    fn flush_log_cold(&mut self) {
        for rec in self.instance.take_log() {
            self.logger.emit(&self.name, &rec);
        }
    }
}

#[cold]
fn null_argument(function: &str, what: &str) -> FmiError {
    FmiError::error(format!("{function}: {what} is NULL"))
}

#[cold]
fn misaligned(function: &str, what: &str, align: usize) -> FmiError {
    FmiError::error(format!(
        "{function}: {what} is not aligned to {align} bytes, as its C type requires"
    ))
}

#[cold]
fn too_long(function: &str, what: &str, n: usize, size: usize) -> FmiError {
    FmiError::error(format!(
        "{function}: {what} cannot hold {n} elements of {size} bytes (more than isize::MAX bytes in all)"
    ))
}

/// Checks that a C array of `n` elements of `T` at `p` can be a Rust slice: not NULL, aligned
/// for `T`, and at most `isize::MAX` bytes in all (a longer "array" cannot exist in the host's
/// memory, and forming a slice of it would be undefined behaviour). The error names the argument
/// and the length.
fn check_array<T>(p: *const T, n: usize, what: &str, function: &str) -> Result<(), FmiError> {
    if p.is_null() {
        return Err(null_argument(function, what));
    }
    if !p.is_aligned() {
        return Err(misaligned(function, what, align_of::<T>()));
    }
    if n > isize::MAX as usize / size_of::<T>().max(1) {
        return Err(too_long(function, what, n, size_of::<T>()));
    }
    Ok(())
}

/// The host's array `p` of `n` elements as a slice; `n == 0` gives an empty slice whatever the
/// pointer; NULL, misaligned and impossibly long arrays are refused (the error names `what`).
///
/// # Safety
/// If `p` is non-NULL and aligned, it points at `n` initialised elements that stay valid for
/// reads and unchanged during `'a` (the call: FMI 2.0 section 2.1.7).
pub(super) unsafe fn slice<'a, T>(
    p: *const T,
    n: usize,
    what: &str,
    function: &str,
) -> Result<&'a [T], FmiError> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what, function)?;
    // SAFETY: p is non-NULL and aligned, the n elements are at most isize::MAX bytes, and they
    // are valid for 'a by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// The mutable form of [`slice`], for the host's output arrays.
///
/// # Safety
/// If `p` is non-NULL and aligned, it points at `n` elements valid for reads and writes during
/// `'a`, which nothing else accesses meanwhile.
pub(super) unsafe fn slice_mut<'a, T: Copy>(
    p: *mut T,
    n: usize,
    what: &str,
    function: &str,
) -> Result<&'a mut [T], FmiError> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, what, function)?;
    // SAFETY: as in `slice`, and the host's array is not aliased during 'a (the contract).
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The host's string `p` as UTF-8; NULL and invalid UTF-8 are refused (the error names `what`).
///
/// # Safety
/// `p` is NULL or points at a NUL-terminated string valid for reads and unchanged during `'a`.
pub(super) unsafe fn c_str<'a>(
    p: *const c_char,
    what: &str,
    function: &str,
) -> Result<&'a str, FmiError> {
    if p.is_null() {
        return Err(null_argument(function, what));
    }
    // SAFETY: p is non-NULL and NUL-terminated, valid for 'a (the caller's contract).
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| FmiError::error(format!("{function}: {what} is not valid UTF-8")))
}

/// An FMU state as the host holds it: the fmi2FMUstate points here.
#[repr(C)]
pub(super) struct StateHandle {
    /// Must stay the first field: [`state_handle`] reads it before anything else.
    magic: u64,
    /// The serialised state (crate::instance's format, self-checking).
    pub(super) bytes: Vec<u8>,
}

#[cold]
fn not_a_state(function: &str) -> FmiError {
    FmiError::error(format!(
        "{function}: FMUstate is not a state of this FMU (or was freed)"
    ))
}

/// The handle behind the host's fmi2FMUstate: refused if NULL, misaligned, or without the
/// handle's magic (the states of every srths FMU share the handle's layout; whose state it is,
/// the bytes say, and the instance checks them).
///
/// # Safety
/// `state` is NULL, or a state returned by an fmi2GetFMUstate or fmi2DeSerializeFMUstate in
/// this process (of any FMU) and not yet freed, whose first 8 bytes are readable. No other call
/// uses it at the same time.
pub(super) unsafe fn state_handle<'a>(
    state: fmi2FMUstate,
    function: &str,
) -> Result<&'a mut StateHandle, FmiError> {
    if state.is_null() {
        return Err(FmiError::error(format!("{function}: FMUstate is NULL")));
    }
    let p = state.cast::<StateHandle>();
    if !p.is_aligned() {
        return Err(not_a_state(function));
    }
    // SAFETY: p is non-NULL, aligned, and its first 8 bytes are readable (the contract): the
    // magic is read by value before any reference is formed.
    if unsafe { ptr::read(p.cast::<u64>()) } != STATE_HANDLE_MAGIC {
        return Err(not_a_state(function));
    }
    // SAFETY: the magic says p came from Box::into_raw in `store_state` and was not freed
    // (`free_state` clears it first); no other call uses it now (the contract).
    Ok(unsafe { &mut *p })
}

/// Reads the host's `*state`; refuses a NULL or misaligned `state`.
///
/// # Safety
/// `state` is NULL or valid for reads of one fmi2FMUstate.
unsafe fn read_state_slot(
    state: *mut fmi2FMUstate,
    function: &str,
) -> Result<fmi2FMUstate, FmiError> {
    if state.is_null() {
        return Err(FmiError::error(format!(
            "{function}: the FMUstate argument is NULL"
        )));
    }
    if !state.is_aligned() {
        return Err(misaligned(function, "FMUstate", align_of::<fmi2FMUstate>()));
    }
    // SAFETY: non-NULL, aligned and valid for reads (the contract); a pointer is read by value.
    Ok(unsafe { ptr::read(state) })
}

/// Stores `bytes` in `*state`: a new handle if `*state` is NULL, else in the handle it holds.
///
/// # Safety
/// `state` is NULL or valid for reads and writes of one fmi2FMUstate; a non-NULL `*state` is
/// as [`state_handle`] requires.
pub(super) unsafe fn store_state(
    state: *mut fmi2FMUstate,
    bytes: Vec<u8>,
    function: &str,
) -> Result<(), FmiError> {
    // SAFETY: the caller's contract.
    let held = unsafe { read_state_slot(state, function) }?;
    if held.is_null() {
        let handle = Box::new(StateHandle {
            magic: STATE_HANDLE_MAGIC,
            bytes,
        });
        // SAFETY: state is non-NULL and aligned (checked by read_state_slot) and valid for
        // writes (the contract).
        unsafe { ptr::write(state, Box::into_raw(handle).cast()) };
    } else {
        // SAFETY: a non-NULL *state is as state_handle requires (the contract).
        unsafe { state_handle(held, function) }?.bytes = bytes;
    }
    Ok(())
}

/// Frees the handle in `*state` and sets `*state` to NULL; a NULL `*state` is accepted and does
/// nothing.
///
/// # Safety
/// As for [`store_state`]; the host does not use the freed handle again.
pub(super) unsafe fn free_state(state: *mut fmi2FMUstate, function: &str) -> Result<(), FmiError> {
    // SAFETY: the caller's contract.
    let held = unsafe { read_state_slot(state, function) }?;
    if held.is_null() {
        return Ok(());
    }
    // SAFETY: a non-NULL *state is as state_handle requires (the contract).
    let handle = unsafe { state_handle(held, function) }?;
    handle.magic = 0;
    let p: *mut StateHandle = handle;
    // SAFETY: the magic matched, so p came from Box::into_raw in store_state; the reference
    // above is not used again, and the host gives the handle up.
    drop(unsafe { Box::from_raw(p) });
    // SAFETY: state is non-NULL, aligned and valid for writes (checked, and the contract).
    unsafe { ptr::write(state, ptr::null_mut()) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_reference_values() {
        // The FNV-1a 64 test vectors of the reference implementation (isthe.com/chongo).
        assert_eq!(fnv1a(b"", 0xcbf2_9ce4_8422_2325), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a", 0xcbf2_9ce4_8422_2325), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(
            fnv1a(b"foobar", 0xcbf2_9ce4_8422_2325),
            0x8594_4171_f739_67e8
        );
    }
}
