//! State layout introspection: a host sizes and labels its state arrays from these
//! (MGIS-style), and initialises them with `lrb_state_init` & co. One design for the four
//! record layouts ([`Record`]): the 2-D and 3-D bearing records (`lrb_state_*`,
//! `lrb_state3d_*`), and the two-node element records (`lrb_element2d_state_*`,
//! `lrb_element3d_state_*`: the bearing record, then the nodal displacements), which are
//! also the records of the 2-D and 3-D handles (`lrb_element_state_variable`).
//!
//! A record's length depends on the parameters: the fixed part (`LRB_STATE_FIXED_LEN`,
//! `LRB_STATE3D_FIXED_LEN`) is followed by the springs' memory, one `eps_max[k]` per
//! material fibre of the section. So every query takes the parameter handle, and the
//! name tables are built per parameter set, on first use, and owned by its handle.

use std::ffi::{CString, c_char};

use lead_rubber::element::{record_index, record_len, record_name};
use lead_rubber::kernel::HISTORY_NAME;
use lead_rubber::{
    Bearing2d, Bearing3d, BearingParams, Geometry, Kinematics2d, Kinematics3d, State, initial_step,
};

use crate::params::lrb_params;
use crate::ptr::{self, Out};
use crate::status::{Error, LRB_ERR_UNKNOWN_NAME, guard, lrb_status};

/// Number of doubles in the fixed part of a 2-D bearing record, the same for every
/// parameter set. Entries, in order (see `lrb_state_variable` for names and units): the
/// deformation `u`, `w` (mm) the record was solved for; the converged local unknowns
/// `F` (kN), `s` (mm), `theta` (rad), `v` (mm), `eps0` (1), `F_L` (kN), `z` (mm); their
/// sensitivities to the deformation, row by row (`dF/du`, `dF/dw`, `ds/du`, ...,
/// `dz/dw`), i.e. the consistent tangent at this state, the predictor of the next trial;
/// the lead core's temperature rise `T_rise` (degrees C above its initial temperature)
/// and heating time `t_heat` (s), both 0 without heating; and `eps_max_peak`, the
/// largest entry of the history block that follows. The whole record is longer:
/// `lrb_state_len` gives its length for a parameter set.
pub const LRB_STATE_FIXED_LEN: usize = 26;
/// Number of doubles in the fixed part of a 3-D bearing record: the deformation
/// `(u_y, u_z, w)`, the 12 converged unknowns
/// `(F_y, F_z, s_y, s_z, phi_y, phi_z, v, eps0, F_L_y, F_L_z, z_y, z_z)`, their
/// sensitivities to the deformation (12x3, row by row), `T_rise`, `t_heat` and
/// `eps_max_peak`. The history block follows; `lrb_state3d_len` gives the whole length.
/// Names and units: `lrb_state3d_variable`.
pub const LRB_STATE3D_FIXED_LEN: usize = 54;

// The header's macros must follow the core layout; the crate does not compile otherwise.
const _: () = assert!(LRB_STATE_FIXED_LEN == Bearing2d::FIXED_LEN);
const _: () = assert!(LRB_STATE3D_FIXED_LEN == Bearing3d::FIXED_LEN);
const _: () = assert!(Bearing2d::STATE_NAMES.len() == LRB_STATE_FIXED_LEN);
const _: () = assert!(Bearing3d::STATE_NAMES.len() == LRB_STATE3D_FIXED_LEN);

/// The record layouts of the ABI.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Record {
    /// The 2-D bearing record (`lrb_integrate`; the basic handle).
    Bearing2d,
    /// The 3-D bearing record.
    Bearing3d,
    /// The two-node 2-D record: the 2-D bearing record, then the 6 nodal displacements
    /// (`lrb_integrate_2d`; the 2-D handle).
    Element2d,
    /// The two-node 3-D record: the 3-D bearing record, then the 12 nodal displacements
    /// (`lrb_integrate_3d`; the 3-D handle).
    Element3d,
}

/// Number of record layouts (the tables an `lrb_params` owns).
pub(crate) const RECORDS: usize = 4;

impl Record {
    /// Index of its table in `lrb_params::tables`.
    fn slot(self) -> usize {
        self as usize
    }

    /// Whether its springs' memory is kept on the 3-D fibres (grid cells).
    pub(crate) fn three_d(self) -> bool {
        matches!(self, Record::Bearing3d | Record::Element3d)
    }

    /// Length of the record for parameter set `p`.
    pub(crate) fn len(self, p: &BearingParams) -> usize {
        match self {
            Record::Bearing2d => Bearing2d::state_len(p),
            Record::Bearing3d => Bearing3d::state_len(p),
            Record::Element2d => record_len::<Kinematics2d>(p),
            Record::Element3d => record_len::<Kinematics3d>(p),
        }
    }

    /// Name of entry `i` (`None` past the end).
    fn name(self, p: &BearingParams, i: usize) -> Option<String> {
        if i >= self.len(p) {
            return None;
        }
        match self {
            Record::Bearing2d => Some(State::<Bearing2d>::name(i)),
            Record::Bearing3d => Some(State::<Bearing3d>::name(i)),
            Record::Element2d => record_name::<Kinematics2d>(Bearing2d::state_len(p), i),
            Record::Element3d => record_name::<Kinematics3d>(Bearing3d::state_len(p), i),
        }
    }

    /// Index of the entry called `name`, if the record has one (only the canonical
    /// spelling `eps_max[k]`, `k` in decimal without sign or leading zeros, is accepted).
    fn index(self, p: &BearingParams, name: &str) -> Option<usize> {
        // A history entry past the block is refused here, before the core adds its index
        // to the fixed length (which would overflow for a huge `k`).
        if let Some(k) = history_fibre(name) {
            let fixed = if self.three_d() {
                Bearing3d::FIXED_LEN
            } else {
                Bearing2d::FIXED_LEN
            };
            let bearing = match self {
                Record::Bearing2d | Record::Element2d => Bearing2d::state_len(p),
                Record::Bearing3d | Record::Element3d => Bearing3d::state_len(p),
            };
            if k.parse::<usize>().ok()? >= bearing - fixed {
                return None;
            }
        }
        let i = match self {
            Record::Bearing2d => State::<Bearing2d>::index(name),
            Record::Bearing3d => State::<Bearing3d>::index(name),
            Record::Element2d => record_index::<Kinematics2d>(Bearing2d::state_len(p), name),
            Record::Element3d => record_index::<Kinematics3d>(Bearing3d::state_len(p), name),
        }?;
        (self.name(p, i).as_deref() == Some(name)).then_some(i)
    }

    /// The function that gives its length (for messages).
    pub(crate) fn len_function(self) -> &'static str {
        match self {
            Record::Bearing2d => "lrb_state_len",
            Record::Bearing3d => "lrb_state3d_len",
            Record::Element2d => "lrb_element2d_state_len",
            Record::Element3d => "lrb_element3d_state_len",
        }
    }

    /// The virgin record: the virgin bearing record (undeformed, unloaded, the initial
    /// tangent's sensitivities, no memory), then zero nodal displacements.
    fn virgin(self, p: &BearingParams) -> Result<Vec<f64>, Error> {
        let mut v = match self {
            Record::Bearing2d | Record::Element2d => initial_step::<Bearing2d>(p)
                .map_err(|e| Error::step(&e))?
                .state
                .as_flat()
                .to_vec(),
            Record::Bearing3d | Record::Element3d => initial_step::<Bearing3d>(p)
                .map_err(|e| Error::step(&e))?
                .state
                .as_flat()
                .to_vec(),
        };
        v.resize(self.len(p), 0.0);
        Ok(v)
    }
}

/// One record entry: name, unit, description (NUL-terminated).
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
        "theta" => ("rad", "column tilt theta, |theta| < 0.49 pi"),
        "phi" => ("rad", "column tilt vector phi, |phi| < 0.49 pi"),
        "v" => ("mm", "geometric shortening"),
        "eps0" => (
            "1",
            "centroidal strain of the vertical springs, tension positive",
        ),
        "F_L" => ("kN", "lead-core force"),
        "z" => ("mm", "Bouc-Wen hysteretic variable"),
        "T_rise" => (
            "C",
            "lead-core temperature rise above its initial temperature (0 without heating)",
        ),
        "t_heat" => (
            "s",
            "lead-core heating time: time since its first lateral motion (0 without heating)",
        ),
        "eps_max_peak" => (
            "1",
            "largest entry of the eps_max block: the largest tensile strain any fibre has \
             reached past cavitation, 0 until one cavitates",
        ),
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

/// `k` of a history entry `eps_max[k]`.
fn history_fibre(name: &str) -> Option<&str> {
    name.strip_prefix(HISTORY_NAME)?
        .strip_prefix('[')?
        .strip_suffix(']')
}

/// Unit and description of an entry (`three_d`: the springs' memory is on grid cells).
fn describe(name: &str, three_d: bool) -> (String, String) {
    if let Some(k) = history_fibre(name) {
        let fibre = if three_d {
            format!("fibre {k} (grid cell {k} of the section)")
        } else {
            format!("fibre {k} (vertical spring {k})")
        };
        return (
            "1".to_string(),
            format!("largest tensile strain of {fibre} past cavitation, 0 until it cavitates"),
        );
    }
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
        let unit = match (ux, uy) {
            (a, b) if a == b => "1".to_string(),
            ("1", b) => format!("1/{b}"),
            (a, b) => format!("{a}/{b}"),
        };
        return (
            unit,
            format!("sensitivity d{x}/d{y} of the converged state (consistent tangent)"),
        );
    }
    (String::new(), String::new())
}

/// The name table of a record of `len` entries named by `name` (`three_d`: 3-D
/// descriptions of the history block).
pub(crate) fn build_table(
    len: usize,
    three_d: bool,
    name: impl Fn(usize) -> Option<String>,
) -> Box<[Variable]> {
    let c = |s: &str| CString::new(s).unwrap_or_default();
    (0..len)
        .map(|i| {
            let n = name(i).unwrap_or_default();
            let (unit, description) = describe(&n, three_d);
            Variable {
                name: c(&n),
                unit: c(&unit),
                description: c(&description),
            }
        })
        .collect()
}

/// The name table of record `rec` for the parameters of `p`, built on first use and
/// owned by the handle.
fn table(p: &lrb_params, rec: Record) -> &[Variable] {
    p.tables[rec.slot()].get_or_init(|| {
        let params = &p.params;
        build_table(rec.len(params), rec.three_d(), |i| rec.name(params, i))
    })
}

/// Writes entry `index` of a name table through the four out-pointers.
///
/// # Safety
/// `name`, `unit`, `description` and `offset` must each be valid for one write.
pub(crate) unsafe fn describe_entry(
    table: &[Variable],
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

/// The error for a name that is not an entry of a record.
pub(crate) fn unknown_name(name: &str, len: usize) -> Error {
    Error::new(
        LRB_ERR_UNKNOWN_NAME,
        format!(
            "argument `name`: no state variable called {name:?} in this record of {len} \
             entries"
        ),
    )
}

/// `*len` = the length of record `rec` for parameters `p`.
///
/// # Safety
/// `p` NULL or a live handle; `len` NULL or valid for one write.
unsafe fn len_of(rec: Record, p: *const lrb_params, len: *mut usize) -> Result<(), Error> {
    // SAFETY: caller contract of this function.
    let p = unsafe { ptr::handle(p, "p") }?;
    // SAFETY: caller contract of this function.
    let out = unsafe { Out::new(len, "len") }?;
    out.write(rec.len(&p.params));
    Ok(())
}

/// Describes entry `index` of record `rec` for parameters `p`.
///
/// # Safety
/// `p` NULL or a live handle; the out-pointers NULL or valid for one write.
unsafe fn variable_of(
    rec: Record,
    p: *const lrb_params,
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> Result<(), Error> {
    // SAFETY: caller contract of this function.
    let p = unsafe { ptr::handle(p, "p") }?;
    // SAFETY: caller contract of this function.
    unsafe { describe_entry(table(p, rec), index, name, unit, description, offset) }
}

/// The offset of the entry called `name` in record `rec` for parameters `p`.
///
/// # Safety
/// `p` NULL or a live handle; `name` NULL or NUL-terminated; `offset` NULL or valid for
/// one write.
unsafe fn offset_of(
    rec: Record,
    p: *const lrb_params,
    name: *const c_char,
    offset: *mut usize,
) -> Result<(), Error> {
    // SAFETY: caller contract of this function.
    let p = unsafe { ptr::handle(p, "p") }?;
    // SAFETY: caller contract of this function.
    let out = unsafe { Out::new(offset, "offset") }?;
    // SAFETY: caller contract of this function.
    let name = unsafe { ptr::name(name, "name") }?;
    let i = rec
        .index(&p.params, &name)
        .ok_or_else(|| unknown_name(&name, rec.len(&p.params)))?;
    out.write(i);
    Ok(())
}

/// Writes the virgin record `rec` for parameters `p`.
///
/// # Safety
/// `p` NULL or a live handle; `state` NULL or valid for writing `len` doubles.
unsafe fn init_of(
    rec: Record,
    p: *const lrb_params,
    state: *mut f64,
    len: usize,
) -> Result<(), Error> {
    // SAFETY: caller contract of this function.
    let p = unsafe { ptr::handle(p, "p") }?;
    if state.is_null() {
        return Err(Error::null("state"));
    }
    let want = rec.len(&p.params);
    if len != want {
        return Err(length_error(rec, "len", len, want));
    }
    // SAFETY: caller contract; `len` checked.
    let out = unsafe { ptr::OutSlice::new(state, len, "state") }?;
    out.write(&rec.virgin(&p.params)?);
    Ok(())
}

/// A record length that is not the parameters' (`arg` the length argument).
#[cold]
#[inline(never)]
pub(crate) fn length_error(rec: Record, arg: &str, len: usize, want: usize) -> Error {
    Error::new(
        crate::status::LRB_ERR_BAD_LENGTH,
        format!(
            "argument `{arg}` = {len}, expected {want} (the record length of these parameters, \
             as given by {})",
            rec.len_function()
        ),
    )
}

/// Number of doubles of one 2-D bearing record for parameters `p` into `*len`:
/// `LRB_STATE_FIXED_LEN` plus one `eps_max[k]` per vertical spring of a set
/// (`section.springs`; 46 for the thesis presets). This is the `state_len` of `lrb_integrate` and the length of a
/// basic handle's record (`lrb_element_state_len`). Errors: `LRB_ERR_NULL_ARGUMENT`.
///
/// # Safety
/// `p` must be a live parameter handle; `len` valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state_len(p: *const lrb_params, len: *mut usize) -> lrb_status {
    guard("lrb_state_len", || {
        // SAFETY: caller contract of this function.
        unsafe { len_of(Record::Bearing2d, p, len) }
    })
}

/// Describes entry `index` (0 to `lrb_state_len - 1`) of the 2-D bearing record of
/// parameters `p`: its name (as used by `lrb_state_offset`, e.g. `"z"`, `"deps0/dw"`,
/// `"eps_max[3]"`), unit (`"mm"`, `"kN/mm"`, `"1"` for dimensionless) and a one-line
/// description, NUL-terminated strings owned by `p` (valid until `lrb_params_free(p)`;
/// never free them), and its offset in the record (= `index`; every entry is one
/// double). The table is built on the first call for `p`. Errors:
/// `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_INVALID_ARGUMENT` (index out of range).
///
/// # Safety
/// `p` must be a live parameter handle; `name`, `unit`, `description` and `offset` must
/// each be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state_variable(
    p: *const lrb_params,
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_state_variable", || {
        // SAFETY: caller contract of this function.
        unsafe { variable_of(Record::Bearing2d, p, index, name, unit, description, offset) }
    })
}

/// Offset of the 2-D bearing record entry called `name` (NUL-terminated, e.g. `"z"`,
/// `"theta"`, `"eps0"`, `"eps_max[0]"`) for parameters `p`. Errors:
/// `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_UNKNOWN_NAME` (also for `eps_max[k]` past the
/// record's end).
///
/// # Safety
/// `p` must be a live parameter handle; `name` a NUL-terminated string; `offset` valid
/// for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state_offset(
    p: *const lrb_params,
    name: *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_state_offset", || {
        // SAFETY: caller contract of this function.
        unsafe { offset_of(Record::Bearing2d, p, name, offset) }
    })
}

/// Writes the virgin 2-D bearing record of parameters `p` into `state`, which must have
/// exactly `len` = `lrb_state_len` entries: undeformed and unloaded (deformation,
/// unknowns and memory 0), with the sensitivities of the initial tangent. This is the
/// `revert_to_start` state and the `state0` of a host's first step. Errors:
/// `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_BAD_LENGTH`.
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
        unsafe { init_of(Record::Bearing2d, p, state, len) }
    })
}

/// Number of doubles of one 3-D bearing record for parameters `p` into `*len`:
/// `LRB_STATE3D_FIXED_LEN` plus one `eps_max[k]` per cell of the section's grid
/// inside the annulus (394 for the thesis presets).
///
/// # Safety
/// `p` must be a live parameter handle; `len` valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state3d_len(p: *const lrb_params, len: *mut usize) -> lrb_status {
    guard("lrb_state3d_len", || {
        // SAFETY: caller contract of this function.
        unsafe { len_of(Record::Bearing3d, p, len) }
    })
}

/// Describes entry `index` (0 to `lrb_state3d_len - 1`) of the 3-D bearing record of
/// parameters `p`, as `lrb_state_variable` does for the 2-D record (names such as
/// `"u_y"`, `"phi_z"`, `"deps0/du_y"`, `"eps_max[12]"`; strings owned by `p`).
///
/// # Safety
/// `p` must be a live parameter handle; `name`, `unit`, `description` and `offset` must
/// each be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state3d_variable(
    p: *const lrb_params,
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_state3d_variable", || {
        // SAFETY: caller contract of this function.
        unsafe { variable_of(Record::Bearing3d, p, index, name, unit, description, offset) }
    })
}

/// Offset of the 3-D bearing record entry called `name` (e.g. `"z_y"`, `"eps0"`) for
/// parameters `p`.
///
/// # Safety
/// `p` must be a live parameter handle; `name` a NUL-terminated string; `offset` valid
/// for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_state3d_offset(
    p: *const lrb_params,
    name: *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_state3d_offset", || {
        // SAFETY: caller contract of this function.
        unsafe { offset_of(Record::Bearing3d, p, name, offset) }
    })
}

/// Writes the virgin 3-D bearing record of parameters `p` into `state` (`len` =
/// `lrb_state3d_len` entries), as `lrb_state_init` does for the 2-D record.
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
        unsafe { init_of(Record::Bearing3d, p, state, len) }
    })
}

/// Number of doubles of one two-node 2-D record for parameters `p` into `*len`: the 2-D
/// bearing record (`lrb_state_len`), then the 6 global nodal displacements
/// `ux_I, uy_I, rz_I, ux_J, uy_J, rz_J` the record was solved for. This is the
/// `state_len` of `lrb_integrate_2d` and the length of a 2-D handle's record
/// (`lrb_element_state_len`).
///
/// # Safety
/// `p` must be a live parameter handle; `len` valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element2d_state_len(
    p: *const lrb_params,
    len: *mut usize,
) -> lrb_status {
    guard("lrb_element2d_state_len", || {
        // SAFETY: caller contract of this function.
        unsafe { len_of(Record::Element2d, p, len) }
    })
}

/// Describes entry `index` (0 to `lrb_element2d_state_len - 1`) of the two-node 2-D
/// record of parameters `p`, as `lrb_state_variable` does (the last 6 are `"ux_I"`, ...,
/// `"rz_J"`; strings owned by `p`).
///
/// # Safety
/// `p` must be a live parameter handle; `name`, `unit`, `description` and `offset` must
/// each be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element2d_state_variable(
    p: *const lrb_params,
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_element2d_state_variable", || {
        // SAFETY: caller contract of this function.
        unsafe { variable_of(Record::Element2d, p, index, name, unit, description, offset) }
    })
}

/// Offset of the two-node 2-D record entry called `name` (e.g. `"z"`, `"uy_J"`) for
/// parameters `p`.
///
/// # Safety
/// `p` must be a live parameter handle; `name` a NUL-terminated string; `offset` valid
/// for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element2d_state_offset(
    p: *const lrb_params,
    name: *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_element2d_state_offset", || {
        // SAFETY: caller contract of this function.
        unsafe { offset_of(Record::Element2d, p, name, offset) }
    })
}

/// Writes the virgin two-node 2-D record of parameters `p` into `state` (`len` =
/// `lrb_element2d_state_len`): the virgin bearing record of `lrb_state_init`, then zero
/// nodal displacements.
///
/// # Safety
/// `p` must be a live parameter handle; `state` valid for writing `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element2d_state_init(
    p: *const lrb_params,
    state: *mut f64,
    len: usize,
) -> lrb_status {
    guard("lrb_element2d_state_init", || {
        // SAFETY: caller contract of this function.
        unsafe { init_of(Record::Element2d, p, state, len) }
    })
}

/// Number of doubles of one two-node 3-D record for parameters `p` into `*len`: the 3-D
/// bearing record (`lrb_state3d_len`), then the 12 global nodal displacements
/// `ux_I, ..., rz_I, ux_J, ..., rz_J`. This is the `state_len` of `lrb_integrate_3d` and
/// the length of a 3-D handle's record (`lrb_element_state_len`).
///
/// # Safety
/// `p` must be a live parameter handle; `len` valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element3d_state_len(
    p: *const lrb_params,
    len: *mut usize,
) -> lrb_status {
    guard("lrb_element3d_state_len", || {
        // SAFETY: caller contract of this function.
        unsafe { len_of(Record::Element3d, p, len) }
    })
}

/// Describes entry `index` (0 to `lrb_element3d_state_len - 1`) of the two-node 3-D
/// record of parameters `p`, as `lrb_state_variable` does (strings owned by `p`).
///
/// # Safety
/// `p` must be a live parameter handle; `name`, `unit`, `description` and `offset` must
/// each be valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element3d_state_variable(
    p: *const lrb_params,
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_element3d_state_variable", || {
        // SAFETY: caller contract of this function.
        unsafe { variable_of(Record::Element3d, p, index, name, unit, description, offset) }
    })
}

/// Offset of the two-node 3-D record entry called `name` (e.g. `"z_y"`, `"rx_J"`) for
/// parameters `p`.
///
/// # Safety
/// `p` must be a live parameter handle; `name` a NUL-terminated string; `offset` valid
/// for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element3d_state_offset(
    p: *const lrb_params,
    name: *const c_char,
    offset: *mut usize,
) -> lrb_status {
    guard("lrb_element3d_state_offset", || {
        // SAFETY: caller contract of this function.
        unsafe { offset_of(Record::Element3d, p, name, offset) }
    })
}

/// Writes the virgin two-node 3-D record of parameters `p` into `state` (`len` =
/// `lrb_element3d_state_len`): the virgin bearing record of `lrb_state3d_init`, then
/// zero nodal displacements.
///
/// # Safety
/// `p` must be a live parameter handle; `state` valid for writing `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element3d_state_init(
    p: *const lrb_params,
    state: *mut f64,
    len: usize,
) -> lrb_status {
    guard("lrb_element3d_state_init", || {
        // SAFETY: caller contract of this function.
        unsafe { init_of(Record::Element3d, p, state, len) }
    })
}

/// Why a committed record that the core refused was refused, if the record itself is at
/// fault (non-finite entry, tilt out of range, inconsistent memory): the error names the
/// argument `arg` and the entry. `None` if the record is valid (the failure is the
/// step's). `names` gives an entry's name by index.
#[cold]
#[inline(never)]
pub(crate) fn record_fault<G: Geometry>(
    bearing: &[f64],
    arg: &str,
    name: impl Fn(usize) -> String,
) -> Option<Error> {
    if let Some((i, value)) = lead_rubber::error::first_non_finite(bearing) {
        return Some(Error::non_finite(
            &format!("{arg}[{i}] ({})", name(i)),
            value,
        ));
    }
    let e = State::<G, &[f64]>::view(bearing).check().err()?;
    let mut err = Error::step(&e);
    err.msg = format!("argument `{arg}`: {e}");
    Some(err)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> lrb_params {
        lrb_params::new(BearingParams::preset("thesis-lrb").unwrap())
    }

    #[test]
    fn record_lengths_are_the_fixed_part_plus_one_entry_per_fibre() {
        let p = params();
        let springs = p.params.spec().section.springs as usize;
        assert_eq!(
            Record::Bearing2d.len(&p.params),
            LRB_STATE_FIXED_LEN + springs
        );
        let cells = p.params.section().fibres(true).len();
        assert!(cells > springs, "{cells}");
        assert_eq!(
            Record::Bearing3d.len(&p.params),
            LRB_STATE3D_FIXED_LEN + cells
        );
        assert_eq!(
            Record::Element2d.len(&p.params),
            Record::Bearing2d.len(&p.params) + 6
        );
        assert_eq!(
            Record::Element3d.len(&p.params),
            Record::Bearing3d.len(&p.params) + 12
        );
    }

    #[test]
    fn every_variable_of_every_record_has_a_unit_and_a_description() {
        let p = params();
        for rec in [
            Record::Bearing2d,
            Record::Bearing3d,
            Record::Element2d,
            Record::Element3d,
        ] {
            let t = table(&p, rec);
            assert_eq!(t.len(), rec.len(&p.params));
            for (i, v) in t.iter().enumerate() {
                let n = v.name.to_str().unwrap();
                assert_eq!(Some(n.to_string()), rec.name(&p.params, i));
                assert_eq!(rec.index(&p.params, n), Some(i), "{rec:?} {n}");
                assert!(!v.unit.as_bytes().is_empty(), "{rec:?} {n}");
                assert!(!v.description.as_bytes().is_empty(), "{rec:?} {n}");
            }
            // The table is built once and kept: the strings stay where they are.
            assert!(std::ptr::eq(t, table(&p, rec)));
        }
        let unit = |n: &str| describe(n, false).0;
        assert_eq!(unit("deps0/dw"), "1/mm");
        assert_eq!(unit("eps0"), "1");
        assert_eq!(unit("eps_max_peak"), "1");
        assert_eq!(unit("eps_max[7]"), "1");
        assert_eq!(unit("dz/du"), "1");
        assert_eq!(unit("dtheta/dw"), "rad/mm");
        assert_eq!(unit("dphi_z/du_y"), "rad/mm");
        assert_eq!(unit("dF_L_y/dw"), "kN/mm");
        assert_eq!(unit("rz_J"), "rad");
        assert_eq!(unit("uy_I"), "mm");
        assert!(describe("eps_max[7]", true).1.contains("grid cell 7"));
        assert!(
            describe("eps_max[7]", false)
                .1
                .contains("vertical spring 7")
        );
    }

    #[test]
    fn offsets_accept_only_entries_of_the_record_in_their_canonical_spelling() {
        let p = params();
        let n = Record::Bearing2d.len(&p.params);
        let last = format!("eps_max[{}]", n - LRB_STATE_FIXED_LEN - 1);
        assert_eq!(Record::Bearing2d.index(&p.params, &last), Some(n - 1));
        let past = format!("eps_max[{}]", n - LRB_STATE_FIXED_LEN);
        assert_eq!(Record::Bearing2d.index(&p.params, &past), None);
        assert_eq!(Record::Bearing2d.index(&p.params, "eps_max[01]"), None);
        assert_eq!(Record::Bearing2d.index(&p.params, "eps_max[+1]"), None);
        assert_eq!(Record::Bearing2d.index(&p.params, "eps_max[-1]"), None);
        let huge = format!("eps_max[{}]", usize::MAX);
        assert_eq!(Record::Bearing2d.index(&p.params, &huge), None);
        assert_eq!(Record::Element3d.index(&p.params, &huge), None);
        assert_eq!(
            Record::Bearing2d.index(&p.params, "eps_max[99999999999999999999]"),
            None
        );
        assert_eq!(Record::Bearing2d.index(&p.params, "P"), None);
        assert_eq!(Record::Bearing2d.index(&p.params, "uy_J"), None);
        assert_eq!(Record::Element2d.index(&p.params, "uy_J"), Some(n + 4));
        assert_eq!(Record::Bearing3d.index(&p.params, "theta"), None);
    }

    #[test]
    fn a_refused_record_is_named_by_entry() {
        let p = params();
        let mut v = Record::Bearing2d.virgin(&p.params).unwrap();
        let name = State::<Bearing2d>::name;
        assert!(record_fault::<Bearing2d>(&v, "s", name).is_none());
        const THETA: usize = 4;
        assert_eq!(Bearing2d::STATE_NAMES[THETA], "theta");
        v[THETA] = 2.0;
        let e = record_fault::<Bearing2d>(&v, "s", name).unwrap();
        assert_eq!(e.code, crate::status::LRB_ERR_INVALID_STATE);
        v[THETA] = 0.0;
        v[20] = f64::NAN;
        let e = record_fault::<Bearing2d>(&v, "s", name).unwrap();
        assert_eq!(e.code, crate::status::LRB_ERR_NON_FINITE);
        assert!(e.msg.contains("s[20] (dF_L/dw)"), "{}", e.msg);
        v[20] = 0.0;
        let k = LRB_STATE_FIXED_LEN + 3;
        v[k] = f64::INFINITY;
        let e = record_fault::<Bearing2d>(&v, "s", name).unwrap();
        assert!(e.msg.contains(&format!("s[{k}] (eps_max[3])")), "{}", e.msg);
        // A memory without its peak is refused.
        v[k] = 0.2;
        let e = record_fault::<Bearing2d>(&v, "s", name).unwrap();
        assert_eq!(e.code, crate::status::LRB_ERR_INVALID_STATE);
        assert!(e.msg.contains("eps_max_peak"), "{}", e.msg);
    }
}
