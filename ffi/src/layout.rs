//! State layout introspection: a host sizes and labels its state arrays from these
//! (MGIS-style), and initialises them with `lrb_state_init` / `lrb_state3d_init`. The
//! same design for the 2-D record (`LRB_STATE_LEN`), the 3-D record
//! (`LRB_STATE3D_LEN`) and a handle's own record (`lrb_element_state_variable`).

use std::ffi::{CString, c_char};
use std::sync::OnceLock;

use lead_rubber::{
    Bearing2d, Bearing3d, Geometry, Kinematics, Kinematics2d, Kinematics3d, State, initial_step,
};

use crate::params::lrb_params;
use crate::ptr::{self, Out};
use crate::status::{Error, LRB_ERR_UNKNOWN_NAME, guard, guard_value, lrb_status};

/// Number of doubles in one 2-D state record (the kernels `lrb_integrate`,
/// `lrb_integrate_2d` and the basic and 2-D handles' bearing part; fixed for this ABI
/// version). Entries, in order (see `lrb_state_variable` for names and units): the
/// deformation `u`, `w` (mm) the record was solved for; the converged local unknowns
/// `F` (kN), `s` (mm), `theta` (rad), `v` (mm), `P` (kN), `F_L` (kN), `z` (mm); then
/// their sensitivities to the deformation, row by row (`dF/du`, `dF/dw`, `ds/du`, ...,
/// `dz/dw`), i.e. the consistent tangent at this state, used as the predictor of the
/// next trial.
pub const LRB_STATE_LEN: usize = 23;
/// Number of doubles in one 3-D state record (`lrb_integrate_3d`; the 3-D handle's
/// bearing part): the deformation `(u_y, u_z, w)`, the 12 converged unknowns
/// `(F_y, F_z, s_y, s_z, phi_y, phi_z, v, P, F_L_y, F_L_z, z_y, z_z)` and their
/// sensitivities to the deformation (12x3, row by row). Names and units:
/// `lrb_state3d_variable`.
pub const LRB_STATE3D_LEN: usize = 51;

// The header's macros must follow the core layout; the crate does not compile otherwise.
const _: () = assert!(LRB_STATE_LEN == Bearing2d::STATE_LEN);
const _: () = assert!(LRB_STATE3D_LEN == Bearing3d::STATE_LEN);

/// One record entry: name, unit, description (NUL-terminated, built once).
pub(crate) struct Variable {
    pub name: CString,
    pub unit: CString,
    pub description: CString,
}

/// Unit and description of a base quantity (a 3-D component `_y`/`_z` or a node `_I`/`_J`
/// is stripped first).
fn base(name: &str) -> Option<(&'static str, &'static str)> {
    Some(match name {
        "u" => (
            "mm",
            "lateral deformation the record was solved for (trial input)",
        ),
        "w" => (
            "mm",
            "vertical shortening, compression positive (trial input)",
        ),
        "F" => ("kN", "shear force"),
        "s" => ("mm", "shear-spring deformation"),
        "theta" => ("rad", "column tilt theta, in (-pi/2, pi/2)"),
        "phi" => ("rad", "column tilt vector phi, |phi| < pi/2"),
        "v" => ("mm", "geometric shortening"),
        "P" => ("kN", "axial force, compression positive"),
        "F_L" => ("kN", "lead-core force"),
        "z" => ("mm", "Bouc-Wen hysteretic variable"),
        "ux" | "uy" | "uz" => ("mm", "committed nodal displacement"),
        "rx" | "ry" | "rz" => ("rad", "committed nodal rotation"),
        _ => return None,
    })
}

/// `(base, component)` of a name: `F_L_y` is `F_L` along `y`, `ux_J` is `ux` of node J.
fn split(name: &str) -> (&str, &str) {
    for suffix in ["_y", "_z", "_I", "_J"] {
        if let Some(b) = name.strip_suffix(suffix)
            && base(b).is_some()
        {
            return (b, &suffix[1..]);
        }
    }
    (name, "")
}

fn describe(name: &str) -> (String, String) {
    let (b, component) = split(name);
    if let Some((u, d)) = base(b) {
        let d = match component {
            "" => d.to_string(),
            "I" | "J" => format!("{d} of node {component}"),
            c => format!("{d}, local {c} component"),
        };
        return (u.to_string(), d);
    }
    // Sensitivities "dX/dY".
    if let Some((x, y)) = name.strip_prefix('d').and_then(|r| r.split_once("/d"))
        && let (Some((ux, _)), Some((uy, _))) = (base(split(x).0), base(split(y).0))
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

/// The entries of a name table, built once per table (the 2-D and 3-D bearing records
/// and the two-node elements' records, which append the nodal displacements).
pub(crate) fn variables(names: &'static [&'static str]) -> &'static [Variable] {
    static TABLES: [OnceLock<Vec<Variable>>; 4] = [const { OnceLock::new() }; 4];
    let known = [
        Bearing2d::STATE_NAMES,
        Bearing3d::STATE_NAMES,
        Kinematics2d::RECORD_NAMES,
        Kinematics3d::RECORD_NAMES,
    ];
    let Some(i) = known.iter().position(|t| *t == names) else {
        return &[];
    };
    TABLES[i].get_or_init(|| {
        names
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

/// Writes entry `index` of a name table through the four out-pointers.
///
/// # Safety
/// `name`, `unit`, `description` and `offset` must each be valid for one write.
pub(crate) unsafe fn describe_entry(
    names: &'static [&'static str],
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> Result<(), Error> {
    // SAFETY: caller contract (all four out-pointers).
    let name = unsafe { Out::new(name, "name") }?;
    // SAFETY: as above.
    let unit = unsafe { Out::new(unit, "unit") }?;
    // SAFETY: as above.
    let description = unsafe { Out::new(description, "description") }?;
    // SAFETY: as above.
    let offset = unsafe { Out::new(offset, "offset") }?;
    let table = variables(names);
    let v = table.get(index).ok_or_else(|| {
        Error::invalid(
            "index",
            format!(
                "= {index} is out of range (the record has {} entries)",
                table.len()
            ),
        )
    })?;
    name.write(v.name.as_ptr());
    unit.write(v.unit.as_ptr());
    description.write(v.description.as_ptr());
    offset.write(index);
    Ok(())
}

/// The offset of the entry called `name` in a name table.
///
/// # Safety
/// `name` must be a NUL-terminated string; `offset` valid for one write.
unsafe fn find_entry(
    names: &'static [&'static str],
    name: *const c_char,
    offset: *mut usize,
) -> Result<(), Error> {
    // SAFETY: caller contract of this function.
    let out = unsafe { Out::new(offset, "offset") }?;
    // SAFETY: caller contract of this function.
    let name = unsafe { ptr::c_str(name, "name") }?;
    let i = names.iter().position(|n| *n == name).ok_or_else(|| {
        Error::new(
            LRB_ERR_UNKNOWN_NAME,
            format!("argument `name`: no state variable called {name:?}"),
        )
    })?;
    out.write(i);
    Ok(())
}

/// Writes the virgin record of geometry `G` for parameters `p`.
///
/// # Safety
/// `p` a live handle or NULL; `state` NULL or valid for writing `len` doubles.
unsafe fn init<G: Geometry>(
    p: *const lrb_params,
    state: *mut f64,
    len: usize,
) -> Result<(), Error> {
    // SAFETY: caller contract of this function.
    let p = unsafe { ptr::handle(p, "p") }?;
    if state.is_null() {
        return Err(Error::null("state"));
    }
    if len != G::STATE_LEN {
        return Err(Error::length("state", len, G::STATE_LEN));
    }
    // SAFETY: caller contract; `len` checked.
    let out = unsafe { ptr::OutSlice::new(state, len, "state") }?;
    let virgin = initial_step::<G>(&p.params).map_err(|e| Error::step(&e))?;
    out.write(virgin.state.as_flat());
    Ok(())
}

/// Number of doubles in one 2-D state record, `LRB_STATE_LEN`. The layout does not
/// depend on the parameters.
#[unsafe(no_mangle)]
pub extern "C" fn lrb_state_len() -> usize {
    guard_value("lrb_state_len", LRB_STATE_LEN, || LRB_STATE_LEN)
}

/// Describes 2-D state entry `index` (0 to `LRB_STATE_LEN - 1`): its name (as used by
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
        // SAFETY: caller contract of this function.
        unsafe {
            describe_entry(
                Bearing2d::STATE_NAMES,
                index,
                name,
                unit,
                description,
                offset,
            )
        }
    })
}

/// Offset of the 2-D state entry called `name` (NUL-terminated, e.g. `"z"`, `"theta"`,
/// `"P"`). Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_UNKNOWN_NAME`.
///
/// # Safety
/// `name` must be a NUL-terminated string; `offset` must be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state_offset(name: *const c_char, offset: *mut usize) -> lrb_status {
    guard("lrb_state_offset", || {
        // SAFETY: caller contract of this function.
        unsafe { find_entry(Bearing2d::STATE_NAMES, name, offset) }
    })
}

/// Writes the virgin 2-D state of a bearing with parameters `p` into `state`, which must
/// have exactly `LRB_STATE_LEN` entries: undeformed and unloaded (deformation and
/// unknowns 0), with the sensitivities of the initial tangent. This is the
/// `revert_to_start` state and the `state0` of a host's first step.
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
        unsafe { init::<Bearing2d>(p, state, len) }
    })
}

/// Number of doubles in one 3-D state record, `LRB_STATE3D_LEN`.
#[unsafe(no_mangle)]
pub extern "C" fn lrb_state3d_len() -> usize {
    guard_value("lrb_state3d_len", LRB_STATE3D_LEN, || LRB_STATE3D_LEN)
}

/// Describes 3-D state entry `index` (0 to `LRB_STATE3D_LEN - 1`), as
/// `lrb_state_variable` does for the 2-D record (names such as `"u_y"`, `"phi_z"`,
/// `"dP/du_y"`).
///
/// # Safety
/// `name`, `unit`, `description` and `offset` must each be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state3d_variable(
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_state3d_variable", || {
        // SAFETY: caller contract of this function.
        unsafe {
            describe_entry(
                Bearing3d::STATE_NAMES,
                index,
                name,
                unit,
                description,
                offset,
            )
        }
    })
}

/// Offset of the 3-D state entry called `name` (e.g. `"z_y"`, `"P"`).
///
/// # Safety
/// `name` must be a NUL-terminated string; `offset` must be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state3d_offset(name: *const c_char, offset: *mut usize) -> lrb_status {
    guard("lrb_state3d_offset", || {
        // SAFETY: caller contract of this function.
        unsafe { find_entry(Bearing3d::STATE_NAMES, name, offset) }
    })
}

/// Writes the virgin 3-D state of a bearing with parameters `p` into `state`
/// (`LRB_STATE3D_LEN` entries), as `lrb_state_init` does for the 2-D record.
///
/// # Safety
/// `p` must be a live parameter handle; `state` valid for writing `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state3d_init(
    p: *const lrb_params,
    state: *mut f64,
    len: usize,
) -> lrb_status {
    guard("lrb_state3d_init", || {
        // SAFETY: caller contract of this function.
        unsafe { init::<Bearing3d>(p, state, len) }
    })
}

/// The name of a geometry's record-length macro, for messages.
pub(crate) fn len_macro<G: Geometry>() -> &'static str {
    if G::ND == 3 {
        "LRB_STATE3D_LEN"
    } else {
        "LRB_STATE_LEN"
    }
}

/// Reads and validates a host state record of `len` doubles at `p` (finite entries,
/// tilt in range), naming the offending entry by index and name.
///
/// # Safety
/// If `p` is not NULL it must be valid for reading `len` doubles, not written during the
/// call.
#[inline(always)]
pub(crate) unsafe fn read_state<G: Geometry>(
    p: *const f64,
    len: usize,
    arg: &str,
) -> Result<State<G>, Error> {
    if p.is_null() {
        return Err(Error::null(arg));
    }
    if len != G::STATE_LEN {
        return Err(Error::length(arg, len, G::STATE_LEN));
    }
    let mut s = State::<G>::zeroed().to_flat();
    // SAFETY: caller contract; `len` equals the record length.
    unsafe { ptr::read_into(p, s.as_mut(), arg) }?;
    State::from_flat(s.as_ref()).map_err(|e| state_error::<G>(s.as_ref(), arg, &e))
}

#[cold]
#[inline(never)]
fn state_error<G: Geometry>(v: &[f64], arg: &str, e: &lead_rubber::StepError) -> Error {
    if let Some((i, value)) = lead_rubber::error::first_non_finite(v) {
        return Error::non_finite(&format!("{arg}[{i}] ({})", G::STATE_NAMES[i]), value);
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
        let s = State::<Bearing2d>::from_flat(&v).unwrap();
        assert_eq!(s.to_flat(), v);
        const THETA: usize = 4;
        assert_eq!(Bearing2d::STATE_NAMES[THETA], "theta");
        // SAFETY: `v` is a live array of LRB_STATE_LEN doubles.
        let read = unsafe { read_state::<Bearing2d>(v.as_ptr(), v.len(), "s") };
        assert_eq!(read.unwrap(), s);
        v[THETA] = 2.0;
        // SAFETY: as above.
        let e = unsafe { read_state::<Bearing2d>(v.as_ptr(), v.len(), "s") }.unwrap_err();
        assert_eq!(e.code, crate::status::LRB_ERR_INVALID_STATE);
        v[THETA] = 0.0;
        v[20] = f64::NAN;
        // SAFETY: as above.
        let e = unsafe { read_state::<Bearing2d>(v.as_ptr(), v.len(), "s") }.unwrap_err();
        assert_eq!(e.code, crate::status::LRB_ERR_NON_FINITE);
        assert!(e.msg.contains("s[20] (dF_L/dw)"), "{}", e.msg);
    }

    #[test]
    fn every_variable_of_every_record_has_a_unit_and_a_description() {
        for names in [
            Bearing2d::STATE_NAMES,
            Bearing3d::STATE_NAMES,
            Kinematics2d::RECORD_NAMES,
            Kinematics3d::RECORD_NAMES,
        ] {
            assert_eq!(variables(names).len(), names.len());
            for (v, n) in variables(names).iter().zip(names) {
                assert_eq!(v.name.to_str().unwrap(), *n);
                assert!(!v.unit.as_bytes().is_empty(), "{n}");
                assert!(!v.description.as_bytes().is_empty(), "{n}");
            }
        }
        let unit = |n: &str| describe(n).0;
        assert_eq!(unit("dP/dw"), "kN/mm");
        assert_eq!(unit("dz/du"), "1");
        assert_eq!(unit("dtheta/dw"), "rad/mm");
        assert_eq!(unit("dphi_z/du_y"), "rad/mm");
        assert_eq!(unit("dF_L_y/dw"), "kN/mm");
        assert_eq!(unit("rz_J"), "rad");
        assert_eq!(unit("uy_I"), "mm");
    }
}
