//! # lead-rubber-ffi (`liblrb`)
//!
//! The C ABI of the lead-rubber bearing element: the only crate of the workspace with
//! `unsafe` code. The header `include/lrb.h` is generated from this crate by cbindgen
//! (pinned, `ffi/cbindgen.toml`) and committed; `tests/header.rs` fails when it drifts.
//!
//! Two layers, as MGIS does it:
//! * a **stateless kernel** ([`lrb_integrate`], [`lrb_integrate_2d`],
//!   [`lrb_integrate_3d`] and their `_in_place` variants) over host-owned flat state
//!   records, with state layout introspection for every record ([`lrb_state_len`],
//!   [`lrb_state_variable`], [`lrb_state_offset`], [`lrb_state_init`] and their
//!   `lrb_state3d_*`, `lrb_element2d_state_*`, `lrb_element3d_state_*` twins; a record's
//!   length depends on the parameters);
//! * a **handle API** (`lrb_element_*`), OpenSees style, for hosts that let the element
//!   keep its state: set-trial / commit / revert, sticky status, restart, responses;
//!   basic level, two-node 2-D (6 DOF) and two-node 3-D (12 DOF).
//!
//! Conventions (rustls-ffi style; `docs/ffi.md` has the full rules): every fallible
//! function returns an `int32_t` [`lrb_status`], outputs are written only on success,
//! the error message is kept per thread ([`lrb_last_error_message`]), and every entry
//! point catches panics (a panic unwinding into C would abort the host).
//!
//! Units: kN, mm, s (rad for rotations). Matrices are column-major.
#![allow(non_camel_case_types)]
#![warn(missing_docs, clippy::undocumented_unsafe_blocks)]

// The declaration order is the order of the header's sections (cbindgen follows it);
// the comments keep rustfmt from sorting the declarations.
// 1. status codes, last error, panic boundary
mod status;
// 2. parameter handles
mod params;
// 3. state layout
mod layout;
// 4. stateless kernel
mod kernel;
// 5. 2-D kinematics (the geometry struct)
mod frame2d;
// 5b. 3-D geometry (the geometry struct and DOF)
mod frame3d;
// 6. handle API
mod element;
// raw-pointer helpers (nothing exported)
mod ptr;

use std::ffi::{CStr, c_char};

pub use element::*;
pub use frame2d::{LRB_FRAME2D_DOF, LRB_FRAME2D_TANGENT_LEN, lrb_geometry2d};
pub use frame3d::{LRB_FRAME3D_DOF, LRB_FRAME3D_TANGENT_LEN, lrb_geometry3d};
pub use kernel::*;
pub use layout::*;
pub use params::*;
pub use status::{
    LRB_ERR_BAD_LENGTH, LRB_ERR_INVALID_ARGUMENT, LRB_ERR_INVALID_PARAMS, LRB_ERR_INVALID_STATE,
    LRB_ERR_NO_CONVERGENCE, LRB_ERR_NON_FINITE, LRB_ERR_NULL_ARGUMENT, LRB_ERR_OUT_OF_RANGE,
    LRB_ERR_OVERLAP, LRB_ERR_PANIC, LRB_ERR_PARSE, LRB_ERR_POISONED, LRB_ERR_TRIAL_FAILED,
    LRB_ERR_UNKNOWN_ENUM, LRB_ERR_UNKNOWN_NAME, LRB_OK, lrb_last_error_message, lrb_status,
    lrb_status_is_recoverable, lrb_status_name,
};

/// Major version of the library (the `version` of the workspace `Cargo.toml`).
pub const LRB_VERSION_MAJOR: u32 = 0;
/// Minor version of the library.
pub const LRB_VERSION_MINOR: u32 = 3;
/// Patch version of the library.
pub const LRB_VERSION_PATCH: u32 = 0;
/// ABI version `(MAJOR << 16) | MINOR`, as returned by `lrb_abi_version()`. Before 1.0,
/// every minor release may change the ABI (the shared library's SONAME is
/// `liblrb.so.MAJOR.MINOR`); a host should refuse a library whose `lrb_abi_version()`
/// differs from the `LRB_ABI_VERSION` it was compiled with.
pub const LRB_ABI_VERSION: u32 = (LRB_VERSION_MAJOR << 16) | LRB_VERSION_MINOR;

const fn parse_u32(s: &str) -> u32 {
    let b = s.as_bytes();
    let mut i = 0;
    let mut v = 0;
    while i < b.len() {
        assert!(b[i].is_ascii_digit(), "version component is not a number");
        v = v * 10 + (b[i] - b'0') as u32;
        i += 1;
    }
    v
}

// The version constants (and so the header's macros) cannot drift from Cargo.toml: the
// crate does not compile if they differ.
const _: () = assert!(LRB_VERSION_MAJOR == parse_u32(env!("CARGO_PKG_VERSION_MAJOR")));
const _: () = assert!(LRB_VERSION_MINOR == parse_u32(env!("CARGO_PKG_VERSION_MINOR")));
const _: () = assert!(LRB_VERSION_PATCH == parse_u32(env!("CARGO_PKG_VERSION_PATCH")));

const VERSION: &CStr =
    match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(v) => v,
        Err(_) => panic!("the package version contains a NUL byte"),
    };

/// The ABI version of the loaded library, `(MAJOR << 16) | MINOR`. Compare it with the
/// `LRB_ABI_VERSION` macro at start-up (a host that loads the library with `dlopen`
/// should do so before calling anything else).
#[unsafe(no_mangle)]
pub extern "C" fn lrb_abi_version() -> u32 {
    status::guard_value("lrb_abi_version", LRB_ABI_VERSION, || LRB_ABI_VERSION)
}

/// The library version as a static NUL-terminated string, e.g. `"0.3.0"`. Never free it.
#[unsafe(no_mangle)]
pub extern "C" fn lrb_version() -> *const c_char {
    status::guard_value("lrb_version", VERSION.as_ptr(), || VERSION.as_ptr())
}

/// TEST ONLY: panics inside the panic boundary, to show that a panic is caught rather
/// than aborting the host: returns `LRB_ERR_PANIC` and stores a message containing
/// "deliberate panic" for this thread. Never call it in production.
#[unsafe(no_mangle)]
pub extern "C" fn lrb_debug_panic() -> lrb_status {
    status::guard("lrb_debug_panic", || {
        panic!("deliberate panic (lrb_debug_panic, test only)")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_constants_match_the_package() {
        assert_eq!(
            format!("{LRB_VERSION_MAJOR}.{LRB_VERSION_MINOR}.{LRB_VERSION_PATCH}"),
            env!("CARGO_PKG_VERSION")
        );
        assert_eq!(lrb_abi_version(), LRB_ABI_VERSION);
        // SAFETY: `lrb_version` returns a static NUL-terminated string.
        let v = unsafe { CStr::from_ptr(lrb_version()) };
        assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    }

    #[test]
    fn status_codes_are_distinct_and_classified() {
        let codes: Vec<_> = status::STATUS_NAMES.iter().map(|(c, _)| *c).collect();
        let mut sorted = codes.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), codes.len());
        for &c in &codes {
            assert_eq!(
                lrb_status_is_recoverable(c),
                c == LRB_ERR_NO_CONVERGENCE,
                "{c}"
            );
        }
    }

    #[test]
    fn the_retired_tension_capacity_code_is_unknown_but_stays_in_the_recoverable_range() {
        // 21 was LRB_ERR_TENSION_CAPACITY in ABI 0.1; no code may take its place.
        assert!(status::STATUS_NAMES.iter().all(|(c, _)| *c != 21));
        // SAFETY: `lrb_status_name` returns a static NUL-terminated string.
        let name = unsafe { CStr::from_ptr(lrb_status_name(21)) };
        assert_eq!(name.to_str().unwrap(), "LRB_UNKNOWN_STATUS");
        assert!(lrb_status_is_recoverable(21));
    }

    /// One step error of every kind.
    fn every_step_error() -> [lead_rubber::StepError; 7] {
        use lead_rubber::StepError;
        [
            StepError::LeadCoreNoConvergence {
                iterations: 3,
                residual: 1.0,
            },
            StepError::NonFinite {
                field: "u",
                value: f64::NAN,
            },
            StepError::NonFiniteState {
                field: "z",
                value: f64::INFINITY,
            },
            StepError::NoConvergence {
                iterations: 1,
                substeps: 1,
                residual: 1.0,
                u: 0.0,
                w: 0.0,
            },
            StepError::RecordLength {
                geometry: "2-D",
                len: 3,
                expected: 46,
            },
            StepError::InvalidState("x"),
            StepError::OutOfRange {
                field: "w",
                value: 1e154,
                min: -1170.0,
                max: 60.0,
                basis: "-2 H <= w <= Tr + |u|",
            },
        ]
    }

    #[test]
    fn step_error_codes_agree_with_the_core_classification() {
        for e in every_step_error() {
            assert_eq!(
                lrb_status_is_recoverable(status::step_code(&e)),
                e.is_recoverable(),
                "{e:?}"
            );
        }
    }

    /// `dt_scale` after a failure is the documented one of its status: `min(in, 0.25)`
    /// for every `LRB_ERR_NO_CONVERGENCE` (the biaxial lead-core step's too, which gave
    /// 0.5), `min(in, 0.5)` for every other code.
    #[test]
    fn failure_dt_scale_is_the_documented_one_of_its_status() {
        for e in every_step_error() {
            let code = status::step_code(&e);
            let cut = if code == LRB_ERR_NO_CONVERGENCE {
                0.25
            } else {
                0.5
            };
            assert_eq!(kernel::report_err(&e, 1.0).dt_scale, cut, "{e:?}");
            assert_eq!(kernel::report_err(&e, 0.1).dt_scale, 0.1, "{e:?}");
            assert_eq!(kernel::report_err(&e, 8.0).dt_scale, cut, "{e:?}");
        }
    }
}
