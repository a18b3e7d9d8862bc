//! State layout introspection: a host sizes and labels its state arrays from these
//! (MGIS-style), and initialises them with `lrb_state_init`.

use std::ffi::{CString, c_char};
use std::sync::OnceLock;

use lead_rubber::State;

use crate::params::lrb_params;
use crate::ptr::{self, Out};
use crate::status::{Error, LRB_ERR_UNKNOWN_NAME, guard, guard_value, lrb_status};

/// Number of doubles in one state record (fixed for this ABI version). Entries, in order
/// (see `lrb_state_variable` for names and units): the deformation `u`, `w` (mm) the
/// record was solved for; the converged local unknowns `F` (kN), `s` (mm), `theta`
/// (rad), `v` (mm), `P` (kN), `F_L` (kN), `z` (mm); then their sensitivities to the
/// deformation, row by row (`dF/du`, `dF/dw`, `ds/du`, ..., `dz/dw`), i.e. the consistent
/// tangent at this state, used as the predictor of the next trial.
pub const LRB_STATE_LEN: usize = 23;

// The header's macro must follow the core layout; the crate does not compile otherwise.
const _: () = assert!(LRB_STATE_LEN == State::LEN);

/// One state variable: name, unit, description (NUL-terminated, built once).
pub(crate) struct Variable {
    pub name: CString,
    pub unit: CString,
    pub description: CString,
}

fn base_unit(name: &str) -> Option<(&'static str, &'static str)> {
    Some(match name {
        "u" => (
            "mm",
            "lateral deformation u the record was solved for (trial input)",
        ),
        "w" => (
            "mm",
            "vertical shortening w, compression positive (trial input)",
        ),
        "F" => ("kN", "shear force F"),
        "s" => ("mm", "shear-spring deformation s"),
        "theta" => ("rad", "column tilt theta, in (-pi/2, pi/2)"),
        "v" => ("mm", "geometric shortening v"),
        "P" => ("kN", "axial force P, compression positive"),
        "F_L" => ("kN", "lead-core force F_L"),
        "z" => ("mm", "Bouc-Wen hysteretic variable z"),
        _ => return None,
    })
}

fn describe(name: &str) -> (String, String) {
    if let Some((u, d)) = base_unit(name) {
        return (u.to_string(), d.to_string());
    }
    // Sensitivities "dX/dY".
    if let Some((x, y)) = name.strip_prefix('d').and_then(|r| r.split_once("/d"))
        && let (Some((ux, _)), Some((uy, _))) = (base_unit(x), base_unit(y))
    {
        let unit = if ux == uy {
            "1".to_string()
        } else {
            format!("{ux}/{uy}")
        };
        return (
            unit,
            format!("sensitivity d{x}/d{y} of the converged state (consistent tangent)"),
        );
    }
    (String::new(), String::new())
}

/// The record, in flat order, from the core's `State::NAMES`.
pub(crate) fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(|| {
        State::NAMES
            .iter()
            .map(|n| {
                let (unit, description) = describe(n);
                let c = |s: &str| CString::new(s).unwrap_or_default();
                Variable {
                    name: c(n),
                    unit: c(&unit),
                    description: c(&description),
                }
            })
            .collect()
    })
}

/// Number of doubles in one state record, `LRB_STATE_LEN`. The layout does not depend on
/// the parameters.
#[unsafe(no_mangle)]
pub extern "C" fn lrb_state_len() -> usize {
    guard_value("lrb_state_len", LRB_STATE_LEN, || LRB_STATE_LEN)
}

/// Describes state entry `index` (0 to `LRB_STATE_LEN - 1`): its name (as used by
/// `lrb_state_offset`, e.g. `"z"`, `"dP/dw"`), unit (`"mm"`, `"kN/mm"`, `"1"` for
/// dimensionless) and a one-line description, all static NUL-terminated strings (never
/// free them), and its offset in the record (= `index`; every entry is one double).
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_INVALID_ARGUMENT` (index out of range).
///
/// # Safety
/// `name`, `unit`, `description` and `offset` must each be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state_variable(
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_state_variable", || {
        // SAFETY: caller contract of this function (all four out-pointers).
        let name = unsafe { Out::new(name, "name") }?;
        // SAFETY: as above.
        let unit = unsafe { Out::new(unit, "unit") }?;
        // SAFETY: as above.
        let description = unsafe { Out::new(description, "description") }?;
        // SAFETY: as above.
        let offset = unsafe { Out::new(offset, "offset") }?;
        let v = variables().get(index).ok_or_else(|| {
            Error::invalid(
                "index",
                format!("= {index} is out of range (state has {LRB_STATE_LEN} entries)"),
            )
        })?;
        name.write(v.name.as_ptr());
        unit.write(v.unit.as_ptr());
        description.write(v.description.as_ptr());
        offset.write(index);
        Ok(())
    })
}

/// Offset of the state entry called `name` (NUL-terminated, e.g. `"z"`, `"theta"`, `"P"`).
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_UNKNOWN_NAME`.
///
/// # Safety
/// `name` must be a NUL-terminated string; `offset` must be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state_offset(name: *const c_char, offset: *mut usize) -> lrb_status {
    guard("lrb_state_offset", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(offset, "offset") }?;
        // SAFETY: caller contract of this function.
        let name = unsafe { ptr::c_str(name, "name") }?;
        let i = variables()
            .iter()
            .position(|v| v.name.to_bytes() == name.as_bytes())
            .ok_or_else(|| {
                Error::new(
                    LRB_ERR_UNKNOWN_NAME,
                    format!("argument `name`: no state variable called {name:?}"),
                )
            })?;
        out.write(i);
        Ok(())
    })
}

/// Writes the virgin state of a bearing with parameters `p` into `state`, which must have
/// exactly `LRB_STATE_LEN` entries: undeformed and unloaded (deformation and unknowns 0),
/// with the sensitivities of the initial tangent. This is the `revert_to_start` state
/// and the `state0` of a host's first step.
///
/// # Safety
/// `p` must be a live parameter handle; `state` valid for writing `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state_init(
    p: *const lrb_params,
    state: *mut f64,
    len: usize,
) -> lrb_status {
    guard("lrb_state_init", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(p, "p") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::<[f64; LRB_STATE_LEN]>::array(state, len, "state") }?;
        out.write(State::virgin(&p.params).to_flat());
        Ok(())
    })
}

/// Reads and validates a host state record of `len` doubles at `p` (finite entries,
/// tilt in range).
///
/// # Safety
/// If `p` is not NULL it must be valid for reading `len` doubles, not written during the
/// call.
#[inline(always)]
pub(crate) unsafe fn read_state(p: *const f64, len: usize, arg: &str) -> Result<State, Error> {
    if p.is_null() {
        return Err(Error::null(arg));
    }
    if len != LRB_STATE_LEN {
        return Err(Error::length(arg, len, LRB_STATE_LEN));
    }
    if !p.is_aligned() {
        return Err(Error::invalid(arg, "is not suitably aligned"));
    }
    // SAFETY: non-NULL, aligned, `len` readable doubles (caller contract); the borrow
    // ends with this function and nothing writes the buffer meanwhile.
    let v: &[f64; LRB_STATE_LEN] = unsafe { &*p.cast::<[f64; LRB_STATE_LEN]>() };
    // One pass over the contiguous record (the core's `from_flat`); the error path names
    // the offending entry by index and name.
    State::from_flat(v).map_err(|e| state_error(v, arg, &e))
}

/// Reads and validates a 3-D state record of `len` (= `LRB_STATE3D_LEN`) doubles at `p`
/// (finite entries, tilt in range).
///
/// # Safety
/// If `p` is not NULL it must be valid for reading `len` doubles, not written during the
/// call.
pub(crate) unsafe fn read_state3d(
    p: *const f64,
    len: usize,
    arg: &str,
) -> Result<lead_rubber::State3d, Error> {
    use crate::frame3d::LRB_STATE3D_LEN;
    use lead_rubber::State3d;
    if p.is_null() {
        return Err(Error::null(arg));
    }
    if len != LRB_STATE3D_LEN {
        return Err(Error::new(
            crate::status::LRB_ERR_BAD_LENGTH,
            format!("argument `{arg}` has length {len}, a 3-D element needs {LRB_STATE3D_LEN}"),
        ));
    }
    if !p.is_aligned() {
        return Err(Error::invalid(arg, "is not suitably aligned"));
    }
    // SAFETY: non-NULL, aligned, `len` readable doubles (caller contract); the borrow
    // ends with this function and nothing writes the buffer meanwhile.
    let v: &[f64; LRB_STATE3D_LEN] = unsafe { &*p.cast::<[f64; LRB_STATE3D_LEN]>() };
    State3d::from_flat(v).map_err(|e| {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Error::non_finite(&format!("{arg}[{i}] ({})", State3d::NAMES[i]), v[i]);
        }
        let mut err = Error::step(&e);
        err.msg = format!("argument `{arg}`: {e}");
        err
    })
}

#[cold]
#[inline(never)]
fn state_error(v: &[f64], arg: &str, e: &lead_rubber::StepError) -> Error {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Error::non_finite(&format!("{arg}[{i}] ({})", State::NAMES[i]), v[i]);
    }
    let mut err = Error::step(e);
    err.msg = format!("argument `{arg}`: {e}");
    err
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_reader_is_the_inverse_of_to_flat() {
        let mut v = [0.0; LRB_STATE_LEN];
        for (i, x) in v.iter_mut().enumerate() {
            *x = 0.01 * (i as f64 + 1.0);
        }
        let s = State::from_flat(&v).unwrap();
        assert_eq!(s.to_flat(), v);
        const THETA: usize = 4;
        assert_eq!(State::NAMES[THETA], "theta");
        // SAFETY: `v` is a live array of LRB_STATE_LEN doubles.
        assert_eq!(unsafe { read_state(v.as_ptr(), v.len(), "s") }.unwrap(), s);
        v[THETA] = 2.0;
        // SAFETY: as above.
        let e = unsafe { read_state(v.as_ptr(), v.len(), "s") }.unwrap_err();
        assert_eq!(e.code, crate::status::LRB_ERR_INVALID_STATE);
        v[THETA] = 0.0;
        v[20] = f64::NAN;
        // SAFETY: as above.
        let e = unsafe { read_state(v.as_ptr(), v.len(), "s") }.unwrap_err();
        assert_eq!(e.code, crate::status::LRB_ERR_NON_FINITE);
        assert!(e.msg.contains("s[20] (dF_L/dw)"), "{}", e.msg);
    }

    #[test]
    fn every_variable_has_a_unit_and_a_description() {
        assert_eq!(variables().len(), LRB_STATE_LEN);
        for (v, n) in variables().iter().zip(State::NAMES) {
            assert_eq!(v.name.to_str().unwrap(), n);
            assert!(!v.unit.as_bytes().is_empty(), "{n}");
            assert!(!v.description.as_bytes().is_empty(), "{n}");
        }
        let unit = |n: &str| describe(n).0;
        assert_eq!(unit("dP/dw"), "kN/mm");
        assert_eq!(unit("dz/du"), "1");
        assert_eq!(unit("dtheta/dw"), "rad/mm");
    }
}
