//! The raw-pointer edge of the ABI: every read from and write to host memory goes through
//! these few helpers.
//!
//! Design: inputs are *copied* out of host memory as soon as they are validated (a few
//! doubles), and outputs are *written* through [`Out`] only after the whole computation
//! succeeded. The one exception is the kernel's state records, which are read and
//! written in place (they are long, and the kernel must not allocate): they are borrowed
//! as slices for the duration of one closure ([`with_slice`], [`with_slice_mut`],
//! [`with_pair`]), after every other input was copied and before any output is written,
//! and the one aliasing the API forbids (`state0`/`state1`) is checked explicitly. No
//! other Rust reference to host memory outlives a helper call (except the handles and
//! the parameter text, which the caller owns for the duration of the call), so host
//! buffers that alias each other cannot cause undefined behaviour in Rust.

use std::borrow::Cow;
use std::ffi::{CStr, c_char};

use crate::status::{Error, LRB_ERR_PARSE};

/// A validated output pointer (non-NULL, aligned). Consumed by [`Out::write`], so every
/// output is written at most once, at the end of a successful call.
pub(crate) struct Out<T> {
    ptr: *mut T,
}

impl<T> Out<T> {
    /// Validates an output pointer.
    ///
    /// # Safety
    /// If `p` is not NULL it must be valid for writing one `T` until this `Out` is
    /// dropped or written (the C caller's contract for the argument).
    #[inline(always)]
    pub unsafe fn new(p: *mut T, arg: &str) -> Result<Self, Error> {
        check_pointer(p.cast_const(), arg)?;
        Ok(Out { ptr: p })
    }

    /// Writes the output.
    #[inline(always)]
    pub fn write(self, v: T) {
        // SAFETY: non-NULL and aligned (checked in `new`), valid for writes (the
        // constructor's contract). A raw write: no reference to host memory is made.
        unsafe { self.ptr.write(v) }
    }
}

impl<const N: usize> Out<[f64; N]> {
    /// An output array of exactly `N` doubles given as pointer and length.
    ///
    /// # Safety
    /// If `p` is not NULL it must be valid for writing `len` doubles.
    #[inline(always)]
    pub unsafe fn array(p: *mut f64, len: usize, arg: &str) -> Result<Self, Error> {
        if p.is_null() {
            return Err(Error::null(arg));
        }
        if len != N {
            return Err(Error::length(arg, len, N));
        }
        // SAFETY: `len == N`, so `p` is valid for one `[f64; N]` (caller contract).
        unsafe { Out::new(p.cast::<[f64; N]>(), arg) }
    }
}

/// A validated output buffer of a length fixed at run time (non-NULL, aligned), written
/// once at the end of a successful call.
pub(crate) struct OutSlice {
    ptr: *mut f64,
    len: usize,
}

impl OutSlice {
    /// Validates an output buffer of `len` doubles.
    ///
    /// # Safety
    /// If `p` is not NULL it must be valid for writing `len` doubles until this value is
    /// dropped or written.
    #[inline(always)]
    pub unsafe fn new(p: *mut f64, len: usize, arg: &str) -> Result<Self, Error> {
        check_pointer(p.cast_const(), arg)?;
        Ok(OutSlice { ptr: p, len })
    }

    /// Writes `values`, which must have the length given at construction.
    #[inline(always)]
    pub fn write(self, values: &[f64]) {
        let n = values.len().min(self.len);
        // SAFETY: non-NULL and aligned (checked in `new`), valid for `len >= n` writes
        // (the constructor's contract); `values` is Rust memory, so no overlap.
        unsafe { std::ptr::copy_nonoverlapping(values.as_ptr(), self.ptr, n) }
    }
}

/// Copies `n` doubles out of host memory into `out`.
///
/// # Safety
/// If `p` is not NULL it must be valid for reading `out.len()` doubles.
#[inline(always)]
pub(crate) unsafe fn read_into(p: *const f64, out: &mut [f64], arg: &str) -> Result<(), Error> {
    check_pointer(p, arg)?;
    // SAFETY: non-NULL, aligned, valid for `out.len()` reads (caller contract); `out` is
    // Rust memory, so the ranges do not overlap.
    unsafe { std::ptr::copy_nonoverlapping(p, out.as_mut_ptr(), out.len()) };
    Ok(())
}

/// Runs `f` on the `len` doubles at `p`, borrowed for the duration of `f` only.
///
/// # Safety
/// If `p` is not NULL it must be valid for reading `len` doubles, not written during the
/// call.
pub(crate) unsafe fn with_slice<R>(
    p: *const f64,
    len: usize,
    arg: &str,
    f: impl FnOnce(&[f64]) -> R,
) -> Result<R, Error> {
    check_buffer(p, len, arg)?;
    // SAFETY: non-NULL, aligned, `len` readable doubles (caller contract) within
    // `isize::MAX` bytes; the borrow ends with `f`, and nothing writes the buffer meanwhile.
    let v = unsafe { std::slice::from_raw_parts(p, len) };
    Ok(f(v))
}

/// The largest number of doubles a slice may have (`isize::MAX` bytes).
const MAX_DOUBLES: usize = isize::MAX as usize / 8;

/// What a pointer from the host must be before it is read or written: not NULL,
/// aligned for its type.
#[inline(always)]
fn check_pointer<T>(p: *const T, arg: &str) -> Result<(), Error> {
    if p.is_null() {
        return Err(Error::null(arg));
    }
    if !p.is_aligned() {
        return Err(Error::invalid(arg, "is not suitably aligned"));
    }
    Ok(())
}

/// What a buffer of `len` doubles at `p` must be before a slice is made of it: a
/// valid pointer ([`check_pointer`]) at most [`MAX_DOUBLES`] long.
#[inline(always)]
fn check_buffer(p: *const f64, len: usize, arg: &str) -> Result<(), Error> {
    check_pointer(p, arg)?;
    if len > MAX_DOUBLES {
        return Err(Error::length(arg, len, MAX_DOUBLES));
    }
    Ok(())
}

/// Runs `f` on the `len` doubles at `p`, borrowed mutably for the duration of `f` only.
///
/// # Safety
/// If `p` is not NULL it must be valid for reading and writing `len` doubles, accessed
/// by nothing else during the call.
#[inline(always)]
pub(crate) unsafe fn with_slice_mut<R>(
    p: *mut f64,
    len: usize,
    arg: &str,
    f: impl FnOnce(&mut [f64]) -> R,
) -> Result<R, Error> {
    check_buffer(p.cast_const(), len, arg)?;
    // SAFETY: non-NULL, aligned, `len` readable and writable doubles (caller contract)
    // within `isize::MAX` bytes; the borrow ends with `f`, and nothing else accesses the
    // buffer meanwhile (caller contract).
    let v = unsafe { std::slice::from_raw_parts_mut(p, len) };
    Ok(f(v))
}

/// Runs `f` on `state0` (`len` doubles, read) and `state1` (`len` doubles, written),
/// borrowed for the duration of `f` only. Refuses overlapping buffers
/// (`LRB_ERR_OVERLAP`).
///
/// # Safety
/// If `state0` is not NULL it must be valid for reading `len` doubles and not written
/// during the call; if `state1` is not NULL it must be valid for writing `len` doubles
/// and accessed by nothing else during the call.
#[inline(always)]
pub(crate) unsafe fn with_pair<R>(
    state0: *const f64,
    state1: *mut f64,
    len: usize,
    f: impl FnOnce(&[f64], &mut [f64]) -> R,
) -> Result<R, Error> {
    for (p, arg) in [(state0, "state0"), (state1.cast_const(), "state1")] {
        check_pointer(p, arg)?;
    }
    if len > MAX_DOUBLES {
        return Err(Error::length("state_len", len, MAX_DOUBLES));
    }
    if ranges_overlap(f64_range(state0, len), f64_range(state1, len)) {
        return Err(Error::new(
            crate::status::LRB_ERR_OVERLAP,
            "arguments `state0` and `state1` overlap",
        ));
    }
    // SAFETY: non-NULL, aligned, `len` readable doubles within `isize::MAX` bytes, not
    // written during the borrow (caller contract), and disjoint from `state1` (checked),
    // so the shared and the mutable borrow do not alias.
    let s0 = unsafe { std::slice::from_raw_parts(state0, len) };
    // SAFETY: non-NULL, aligned, `len` writable doubles within `isize::MAX` bytes, used by
    // nothing else during the borrow (caller contract), disjoint from `state0` (checked).
    let s1 = unsafe { std::slice::from_raw_parts_mut(state1, len) };
    Ok(f(s0, s1))
}

/// Writes the first `n` of `values` to a host buffer of `len >= n` doubles.
///
/// # Safety
/// If `p` is not NULL it must be valid for writing `len` doubles.
pub(crate) unsafe fn write_prefix(
    p: *mut f64,
    len: usize,
    values: &[f64],
    arg: &str,
) -> Result<(), Error> {
    if p.is_null() {
        return Err(Error::null(arg));
    }
    if len < values.len() {
        return Err(Error::new(
            crate::status::LRB_ERR_BAD_LENGTH,
            format!(
                "argument `{arg}` has length {len}, this response needs {}",
                values.len()
            ),
        ));
    }
    if !p.is_aligned() {
        return Err(Error::invalid(arg, "is not suitably aligned"));
    }
    // SAFETY: `p` is non-NULL, aligned and valid for `len >= values.len()` writes
    // (caller contract); `values` is Rust memory, so the ranges do not overlap.
    unsafe { std::ptr::copy_nonoverlapping(values.as_ptr(), p, values.len()) };
    Ok(())
}

/// Copies one `T` out of host memory.
///
/// # Safety
/// If `p` is not NULL it must be valid for reading one `T`.
#[inline(always)]
pub(crate) unsafe fn read<T: Copy>(p: *const T, arg: &str) -> Result<T, Error> {
    check_pointer(p, arg)?;
    // SAFETY: non-NULL, aligned, valid for reads (caller contract); `T: Copy`.
    Ok(unsafe { p.read() })
}

/// Copies exactly `N` doubles given as pointer and length out of host memory.
///
/// # Safety
/// If `p` is not NULL it must be valid for reading `len` doubles.
#[inline(always)]
pub(crate) unsafe fn read_array<const N: usize>(
    p: *const f64,
    len: usize,
    arg: &str,
) -> Result<[f64; N], Error> {
    if p.is_null() {
        return Err(Error::null(arg));
    }
    if len != N {
        return Err(Error::length(arg, len, N));
    }
    // SAFETY: `len == N`, so `p` is valid for one `[f64; N]` (caller contract).
    unsafe { read(p.cast::<[f64; N]>(), arg) }
}

/// Borrows a handle.
///
/// # Safety
/// If `p` is not NULL it must point to a live object made by this library, not mutated
/// by another thread during the call.
#[inline(always)]
pub(crate) unsafe fn handle<'a, T>(p: *const T, arg: &str) -> Result<&'a T, Error> {
    // SAFETY: forwarded contract; `as_ref` checks NULL.
    unsafe { p.as_ref() }.ok_or_else(|| Error::null(arg))
}

/// Borrows a handle mutably.
///
/// # Safety
/// If `p` is not NULL it must point to a live object made by this library, used by no
/// other thread during the call.
#[inline(always)]
pub(crate) unsafe fn handle_mut<'a, T>(p: *mut T, arg: &str) -> Result<&'a mut T, Error> {
    // SAFETY: forwarded contract; `as_mut` checks NULL.
    unsafe { p.as_mut() }.ok_or_else(|| Error::null(arg))
}

/// Borrows `len` bytes of UTF-8 text (no NUL needed).
///
/// # Safety
/// If `p` is not NULL it must be valid for reading `len` bytes, unchanged during the call.
pub(crate) unsafe fn text<'a>(p: *const c_char, len: usize, arg: &str) -> Result<&'a str, Error> {
    if p.is_null() {
        return Err(Error::null(arg));
    }
    if len > isize::MAX as usize {
        return Err(Error::length(arg, len, isize::MAX as usize));
    }
    // SAFETY: non-NULL, `len` readable bytes (caller contract), `len <= isize::MAX`;
    // `u8` has alignment 1.
    let bytes = unsafe { std::slice::from_raw_parts(p.cast::<u8>(), len) };
    std::str::from_utf8(bytes).map_err(|e| {
        Error::new(
            LRB_ERR_PARSE,
            format!("argument `{arg}` is not valid UTF-8: {e}"),
        )
    })
}

/// Borrows a NUL-terminated name to look up (preset, unit system, response, record
/// entry). Bytes that are not UTF-8 become U+FFFD: no name has them, so such a name is an
/// unknown one and gets the lookup's own documented status, not a parse error.
///
/// # Safety
/// If `p` is not NULL it must point to a NUL-terminated string, unchanged during the call.
pub(crate) unsafe fn name<'a>(p: *const c_char, arg: &str) -> Result<Cow<'a, str>, Error> {
    if p.is_null() {
        return Err(Error::null(arg));
    }
    // SAFETY: non-NULL and NUL-terminated (caller contract).
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy())
}

/// Whether `[a, a + na)` and `[b, b + nb)` (byte addresses) intersect.
#[inline(always)]
pub(crate) fn ranges_overlap(a: (usize, usize), b: (usize, usize)) -> bool {
    a.0 < b.1 && b.0 < a.1
}

/// Address range of `n` doubles at `p`.
#[inline(always)]
pub(crate) fn f64_range(p: *const f64, n: usize) -> (usize, usize) {
    let start = p as usize;
    (start, start.saturating_add(n.saturating_mul(8)))
}
