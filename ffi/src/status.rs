//! Status codes, the thread-local last-error message and the panic boundary.
//!
//! Every fallible entry point returns an [`lrb_status`]; its body runs inside [`guard`]
//! (or [`guard_value`] for the few infallible getters), which catches panics so that no
//! unwind ever crosses the C boundary (that would abort the host process).

use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

use lead_rubber::{ParamError, StepError};

/// Status code returned by every fallible function. `LRB_OK` (0) is success; every
/// other value is a distinct error (see the `LRB_ERR_*` constants). Codes 20 to 39 are
/// recoverable: cutting the step and retrying from the same committed state may succeed
/// (`lrb_status_is_recoverable`). On any error, output arguments are left untouched
/// (the step report excepted, see `lrb_step_report`) and a message naming the function
/// and the argument is stored for the calling thread (`lrb_last_error_message`).
pub type lrb_status = i32;

/// Success.
pub const LRB_OK: lrb_status = 0;
/// A required pointer argument is NULL.
pub const LRB_ERR_NULL_ARGUMENT: lrb_status = 1;
/// A buffer length is wrong (or a buffer is too small for the requested output).
pub const LRB_ERR_BAD_LENGTH: lrb_status = 2;
/// `state0` and `state1` overlap (use the `_in_place` variant for a single buffer).
pub const LRB_ERR_OVERLAP: lrb_status = 3;
/// An input value (deformation, displacement, `dt`, `dt_scale`, state entry, parameter
/// value) is NaN or infinite, or the computation produced one.
pub const LRB_ERR_NON_FINITE: lrb_status = 4;
/// An enum-like integer (tangent kind, response id) has no meaning.
pub const LRB_ERR_UNKNOWN_ENUM: lrb_status = 5;
/// Another argument is out of range (negative `dt`, `dt_scale <= 0`, element geometry,
/// misaligned pointer, response not available for this element kind).
pub const LRB_ERR_INVALID_ARGUMENT: lrb_status = 6;
/// Parameter text does not parse (syntax, unknown field, wrong type, not UTF-8).
pub const LRB_ERR_PARSE: lrb_status = 7;
/// Parameter values break the model's limits (the message lists every violation).
pub const LRB_ERR_INVALID_PARAMS: lrb_status = 8;
/// Unknown name (preset, state variable).
pub const LRB_ERR_UNKNOWN_NAME: lrb_status = 9;
/// A state record is inconsistent (e.g. tilt of 0.49 pi or more, or `eps_max_peak`
/// not the largest entry of the `eps_max` block).
pub const LRB_ERR_INVALID_STATE: lrb_status = 10;
/// `lrb_element_commit` refused: the last `lrb_element_set_trial` failed. Revert or set
/// a successful trial first.
pub const LRB_ERR_TRIAL_FAILED: lrb_status = 11;
/// A finite input deformation is outside the model's documented range (lateral
/// `|u| <= 2 (Do + H)` per component, shortening `-2 H <= w <= Tr + |u|`; the message names
/// the input and the range). Not recoverable: no step size cures it.
pub const LRB_ERR_OUT_OF_RANGE: lrb_status = 12;
/// Recoverable: the local Newton iteration did not converge (even with line search and
/// sub-stepping). Cut the step.
pub const LRB_ERR_NO_CONVERGENCE: lrb_status = 20;
// 21 is retired: it was `LRB_ERR_TENSION_CAPACITY` in ABI 0.1, when the bearing could not
// follow a tension beyond the cavitation capacity of its springs. Since 0.2 tension is
// always solved (cavitation with damage memory, reported by `LRB_LIMIT_*`), and 21 is
// never returned; it stays reserved so that it cannot come back with another meaning.
/// The element handle is poisoned by an earlier panic; revert it
/// (`lrb_element_revert_to_last_commit`, `_revert_to_start`) or import a committed state.
pub const LRB_ERR_POISONED: lrb_status = 98;
/// A Rust panic was caught at the boundary (a bug: please report the message).
pub const LRB_ERR_PANIC: lrb_status = 99;

/// All codes with their names (for `lrb_status_name` and the tests).
pub(crate) const STATUS_NAMES: &[(lrb_status, &std::ffi::CStr)] = &[
    (LRB_OK, c"LRB_OK"),
    (LRB_ERR_NULL_ARGUMENT, c"LRB_ERR_NULL_ARGUMENT"),
    (LRB_ERR_BAD_LENGTH, c"LRB_ERR_BAD_LENGTH"),
    (LRB_ERR_OVERLAP, c"LRB_ERR_OVERLAP"),
    (LRB_ERR_NON_FINITE, c"LRB_ERR_NON_FINITE"),
    (LRB_ERR_UNKNOWN_ENUM, c"LRB_ERR_UNKNOWN_ENUM"),
    (LRB_ERR_INVALID_ARGUMENT, c"LRB_ERR_INVALID_ARGUMENT"),
    (LRB_ERR_PARSE, c"LRB_ERR_PARSE"),
    (LRB_ERR_INVALID_PARAMS, c"LRB_ERR_INVALID_PARAMS"),
    (LRB_ERR_UNKNOWN_NAME, c"LRB_ERR_UNKNOWN_NAME"),
    (LRB_ERR_INVALID_STATE, c"LRB_ERR_INVALID_STATE"),
    (LRB_ERR_TRIAL_FAILED, c"LRB_ERR_TRIAL_FAILED"),
    (LRB_ERR_OUT_OF_RANGE, c"LRB_ERR_OUT_OF_RANGE"),
    (LRB_ERR_NO_CONVERGENCE, c"LRB_ERR_NO_CONVERGENCE"),
    (LRB_ERR_POISONED, c"LRB_ERR_POISONED"),
    (LRB_ERR_PANIC, c"LRB_ERR_PANIC"),
];

/// True for the codes where cutting the step (time or load increment) and retrying from
/// the same committed state may succeed: `LRB_ERR_NO_CONVERGENCE` (the range 20 to 39 is
/// reserved for such codes; 21, `LRB_ERR_TENSION_CAPACITY` of ABI 0.1, is retired and
/// never returned). False for `LRB_OK` and for every fatal error (bad arguments,
/// panics).
#[unsafe(no_mangle)]
pub extern "C" fn lrb_status_is_recoverable(status: lrb_status) -> bool {
    guard_value("lrb_status_is_recoverable", false, || {
        (20..40).contains(&status)
    })
}

/// The name of a status code as a static NUL-terminated string (e.g.
/// `"LRB_ERR_NO_CONVERGENCE"`), or `"LRB_UNKNOWN_STATUS"`. Never free it.
#[unsafe(no_mangle)]
pub extern "C" fn lrb_status_name(status: lrb_status) -> *const c_char {
    guard_value("lrb_status_name", c"LRB_UNKNOWN_STATUS".as_ptr(), || {
        STATUS_NAMES
            .iter()
            .find(|(c, _)| *c == status)
            .map_or(c"LRB_UNKNOWN_STATUS".as_ptr(), |(_, n)| n.as_ptr())
    })
}

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Longest message kept (bytes); longer ones are cut at a character boundary.
pub(crate) const MAX_MESSAGE: usize = 1024;

/// Stores `msg` for this thread as a clean C string: control characters (an embedded
/// NUL would cut the host's string short) become spaces, and it is at most
/// [`MAX_MESSAGE`] bytes.
pub(crate) fn set_last_error(msg: String) {
    let mut clean: String = msg
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if clean.len() > MAX_MESSAGE {
        let mut n = MAX_MESSAGE - 3;
        while !clean.is_char_boundary(n) {
            n -= 1;
        }
        clean.truncate(n);
        clean.push_str("...");
    }
    // `try_with`: during thread teardown the slot may be gone; never panic here.
    let _ = LAST_ERROR.try_with(|m| *m.borrow_mut() = clean);
}

/// Copies the calling thread's last error message into `buf` (at most `len - 1` bytes,
/// cut at a UTF-8 character boundary, always NUL-terminated when `len > 0`) and returns
/// the full length of the message in bytes, without the NUL. With `buf == NULL` or
/// `len == 0` nothing is written, so `lrb_last_error_message(NULL, 0) + 1` is the buffer
/// size needed. Returns 0 if no call on this thread has failed yet.
///
/// The message is kept per OS thread (safe with OpenMP or std::thread workers) and is
/// overwritten by the next failing call on the same thread; successful calls do not
/// clear it. Read it right after the failing call.
///
/// # Safety
/// `buf`, if not NULL, must point to `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_last_error_message(buf: *mut c_char, len: usize) -> usize {
    guard_value("lrb_last_error_message", 0, || {
        LAST_ERROR
            .try_with(|m| {
                let m = m.borrow();
                if !buf.is_null() && len > 0 {
                    let mut n = m.len().min(len - 1);
                    while !m.is_char_boundary(n) {
                        n -= 1;
                    }
                    // SAFETY: `buf` points to `len` writable bytes (caller contract),
                    // `n + 1 <= len`, and the source is a live `String` that cannot
                    // overlap a host buffer.
                    unsafe {
                        std::ptr::copy_nonoverlapping(m.as_ptr(), buf.cast::<u8>(), n);
                        *buf.add(n) = 0;
                    }
                }
                m.len()
            })
            .unwrap_or(0)
    })
}

/// An error on its way to the C caller: a status code and a message naming the argument.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Error {
    pub code: lrb_status,
    pub msg: String,
}

impl Error {
    #[cold]
    #[inline(never)]
    pub fn new(code: lrb_status, msg: impl Into<String>) -> Self {
        Error {
            code,
            msg: msg.into(),
        }
    }

    #[cold]
    #[inline(never)]
    pub fn null(arg: &str) -> Self {
        Error::new(LRB_ERR_NULL_ARGUMENT, format!("argument `{arg}` is NULL"))
    }

    #[cold]
    #[inline(never)]
    pub fn length(arg: &str, got: usize, want: usize) -> Self {
        Error::new(
            LRB_ERR_BAD_LENGTH,
            format!("argument `{arg}` has length {got}, expected {want}"),
        )
    }

    #[cold]
    #[inline(never)]
    pub fn non_finite(arg: &str, value: f64) -> Self {
        Error::new(
            LRB_ERR_NON_FINITE,
            format!(
                "argument `{arg}` is not finite ({})",
                lead_rubber::error::num(value)
            ),
        )
    }

    #[cold]
    #[inline(never)]
    pub fn invalid(arg: &str, why: impl std::fmt::Display) -> Self {
        Error::new(LRB_ERR_INVALID_ARGUMENT, format!("argument `{arg}` {why}"))
    }

    /// A failed state determination (the message of the core error, prefixed).
    #[cold]
    #[inline(never)]
    pub fn step(e: &StepError) -> Self {
        match e {
            StepError::RecordLength { .. } => Error::new(
                step_code(e),
                format!("state record of the wrong length: {e}"),
            ),
            _ => Error::new(step_code(e), format!("state determination failed: {e}")),
        }
    }

    #[cold]
    #[inline(never)]
    pub fn params(e: &ParamError) -> Self {
        let code = match e {
            ParamError::Parse { .. } => LRB_ERR_PARSE,
            ParamError::Invalid(_) => LRB_ERR_INVALID_PARAMS,
            ParamError::UnknownPreset { .. } => LRB_ERR_UNKNOWN_NAME,
        };
        Error::new(code, e.to_string())
    }
}

/// The status code of a core step error.
pub(crate) fn step_code(e: &StepError) -> lrb_status {
    match e {
        StepError::NonFinite { .. } | StepError::NonFiniteState { .. } => LRB_ERR_NON_FINITE,
        StepError::NoConvergence { .. } | StepError::LeadCoreNoConvergence { .. } => {
            LRB_ERR_NO_CONVERGENCE
        }
        StepError::RecordLength { .. } => LRB_ERR_BAD_LENGTH,
        StepError::InvalidState(_) => LRB_ERR_INVALID_STATE,
        StepError::OutOfRange { .. } => LRB_ERR_OUT_OF_RANGE,
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".to_string()
    }
}

/// Runs the body of a fallible entry point: `Ok` → `LRB_OK`; `Err` → its code, with the
/// message (prefixed by the function name) stored for this thread; a panic →
/// `LRB_ERR_PANIC` (and `on_panic` runs, e.g. to poison a handle).
#[inline]
pub(crate) fn guard_with(
    func: &'static str,
    on_panic: impl FnOnce(),
    body: impl FnOnce() -> Result<(), Error>,
) -> lrb_status {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => LRB_OK,
        Ok(Err(e)) => {
            set_last_error(format!("{func}: {}", e.msg));
            e.code
        }
        Err(p) => {
            // Nothing below may panic again: a second unwind here would abort.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                set_last_error(format!(
                    "{func}: panic caught at the C boundary: {}",
                    panic_message(p.as_ref())
                ));
                on_panic();
            }));
            LRB_ERR_PANIC
        }
    }
}

/// [`guard_with`] without a panic action.
#[inline]
pub(crate) fn guard(func: &'static str, body: impl FnOnce() -> Result<(), Error>) -> lrb_status {
    guard_with(func, || {}, body)
}

/// Panic boundary for the infallible getters: a panic yields `default` (and the message
/// is stored as for [`guard`]).
#[inline]
pub(crate) fn guard_value<T>(func: &'static str, default: T, body: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(v) => v,
        Err(p) => {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                set_last_error(format!(
                    "{func}: panic caught at the C boundary: {}",
                    panic_message(p.as_ref())
                ))
            }));
            default
        }
    }
}

/// An element error of the core as a status; configuration fields are prefixed by the C
/// argument's name (e.g. `geometry.shear_distance`).
pub(crate) fn element_error(arg: &str, e: &lead_rubber::ElementError) -> Error {
    use lead_rubber::ElementError;
    match e {
        ElementError::NonFinite { field, value } => {
            Error::non_finite(&format!("{arg}.{field}"), *value)
        }
        ElementError::Config {
            field,
            value,
            limit,
        } => Error::invalid(&format!("{arg}.{field}"), format!("= {value} {limit}")),
        ElementError::Step(s) => Error::step(s),
        ElementError::Length {
            field,
            len,
            expected,
            kind,
        } => Error::new(
            LRB_ERR_BAD_LENGTH,
            format!("argument `{field}` has length {len}, a {kind} element needs {expected}"),
        ),
        ElementError::TrialFailed(_) => Error::new(LRB_ERR_TRIAL_FAILED, e.to_string()),
        ElementError::Record(_) => {
            Error::new(LRB_ERR_INVALID_STATE, format!("argument `{arg}`: {e}"))
        }
        ElementError::ResponseUnavailable { .. } => {
            Error::new(LRB_ERR_INVALID_ARGUMENT, format!("argument `id`: {e}"))
        }
        ElementError::AxialLoad { recoverable, .. } => {
            let code = if *recoverable {
                LRB_ERR_NO_CONVERGENCE
            } else {
                LRB_ERR_INVALID_ARGUMENT
            };
            Error::new(code, format!("argument `axial_force`: {e}"))
        }
    }
}

/// The status code of an element error (the sticky status of a handle).
pub(crate) fn element_code(e: &lead_rubber::ElementError) -> lrb_status {
    element_error("", e).code
}
