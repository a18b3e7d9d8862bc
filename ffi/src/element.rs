//! The handle API (OpenSees style): the element keeps its committed and trial state.
//! One opaque `lrb_element` holds one core element behind the core's object-safe
//! `BearingElement` (basic level with inputs `(u, w)`, two-node 2-D with 6 global DOF,
//! two-node 3-D with 12), so every call is the same code for every kind: the state
//! machine, the sticky status, the restart and the responses are the core's. Array
//! lengths are passed explicitly and checked against the element.

use std::ffi::c_char;
use std::sync::Arc;

use lead_rubber::{
    BasicElement2d, BearingElement, BearingParams, Element, ElementError, Kinematics, Response,
};

use crate::frame2d::{self, lrb_geometry2d};
use crate::frame3d::{self, lrb_geometry3d};
use crate::kernel::{check_dt, lrb_step_report, report_arg, report_err, report_ok};
use crate::layout::{Record, Variable, build_table, describe_entry};
use crate::params::lrb_params;
use crate::ptr::{self, Out};
use crate::status::{
    Error, LRB_ERR_BAD_LENGTH, LRB_ERR_POISONED, LRB_ERR_TRIAL_FAILED, LRB_ERR_UNKNOWN_ENUM,
    LRB_OK, element_code, element_error, guard, guard_value, guard_with, lrb_status,
};

/// The name of a status code (for messages).
fn status_name(code: lrb_status) -> String {
    crate::status::STATUS_NAMES
        .iter()
        .find(|(c, _)| *c == code)
        .map_or_else(
            || code.to_string(),
            |(_, n)| n.to_string_lossy().into_owned(),
        )
}

/// A bearing element with its own committed and trial state (opaque). Made by
/// `lrb_element_new` (basic level), `lrb_element_new_2d` (two-node 2-D) or
/// `lrb_element_new_3d` (two-node 3-D), freed by `lrb_element_free`. Not thread-safe:
/// one thread at a time per element (different elements may be used from different
/// threads).
pub struct lrb_element {
    inner: Box<dyn BearingElement>,
    /// The layout of its record.
    record: Record,
    /// The name table of its record, built on the first `lrb_element_state_variable`
    /// and owned here (the strings live as long as the element).
    names: Option<Box<[Variable]>>,
    /// Set when a panic was caught inside a call on this element.
    poisoned: bool,
    /// The code of the last `lrb_element_set_trial` if it failed (also when its
    /// arguments were refused before the state determination: `dt`, `report`, NULL
    /// input), `LRB_OK` otherwise; cleared by a successful trial, a revert or an import.
    rejected: lrb_status,
    /// Scratch for responses (reused: no allocation after the first call).
    scratch: Vec<f64>,
}

impl lrb_element {
    fn usable(&self) -> Result<(), Error> {
        if self.poisoned {
            Err(Error::new(
                LRB_ERR_POISONED,
                "the element is poisoned by an earlier panic; revert it or import a committed \
                 state",
            ))
        } else {
            Ok(())
        }
    }

    fn check_len(&self, arg: &str, len: usize, want: usize) -> Result<(), Error> {
        if len != want {
            return Err(Error::new(
                LRB_ERR_BAD_LENGTH,
                format!(
                    "argument `{arg}` has length {len}, a {} element needs {want}",
                    self.inner.kind()
                ),
            ));
        }
        Ok(())
    }

    fn record_len(&self) -> usize {
        self.inner.record_len()
    }

    /// Its record's name table, built on first use.
    fn names(&mut self) -> &[Variable] {
        let (inner, three_d) = (&self.inner, self.record.three_d());
        self.names.get_or_insert_with(|| {
            build_table(inner.record_len(), three_d, |i| inner.record_name(i))
        })
    }
}

/// Body of a call on an element: borrows the handle, checks poisoning (unless
/// `allow_poisoned`), and poisons the element if the body panics.
fn with_element(
    func: &'static str,
    e: *mut lrb_element,
    allow_poisoned: bool,
    body: impl FnOnce(&mut lrb_element) -> Result<(), Error>,
) -> lrb_status {
    guard_with(
        func,
        || {
            // SAFETY: `e` is a live element (caller contract); the `&mut` borrow of the
            // body ended when it unwound, so this is the only access.
            if let Some(el) = unsafe { e.as_mut() } {
                el.poisoned = true;
            }
        },
        || {
            // SAFETY: `e` is NULL or a live element used by this thread only (caller
            // contract of every `lrb_element_*` function).
            let el = unsafe { ptr::handle_mut(e, "e") }?;
            if !allow_poisoned {
                el.usable()?;
            }
            body(el)
        },
    )
}

/// Hands a new element to the caller.
fn hand_out(out: Out<*mut lrb_element>, inner: Box<dyn BearingElement>, record: Record) {
    out.write(Box::into_raw(Box::new(lrb_element {
        inner,
        record,
        names: None,
        poisoned: false,
        rejected: LRB_OK,
        scratch: Vec::new(),
    })));
}

/// A virgin element over kinematics `kin`.
fn element<K: Kinematics>(
    params: &Arc<BearingParams>,
    kin: K,
) -> Result<Box<dyn BearingElement>, Error>
where
    Element<K>: BearingElement,
{
    let el =
        Element::with_kinematics(params.clone(), kin).map_err(|e| element_error("params", &e))?;
    Ok(Box::new(el))
}

/// A new basic-level element (inputs `(u, w)`, forces `(F, P, M)`) in the virgin state.
/// It keeps its own reference to `params`. Free it with `lrb_element_free`.
///
/// # Safety
/// `params` must be a live parameter handle; `out` writable for one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_new(
    params: *const lrb_params,
    out: *mut *mut lrb_element,
) -> lrb_status {
    guard("lrb_element_new", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        let el = BasicElement2d::new(p.params.clone()).map_err(|e| element_error("params", &e))?;
        hand_out(out, Box::new(el), Record::Bearing2d);
        Ok(())
    })
}

/// A new two-node 2-D element (6 global DOF, see `lrb_geometry2d`) in the virgin state.
/// Errors: as `lrb_element_new`, plus `LRB_ERR_INVALID_ARGUMENT`/`LRB_ERR_NON_FINITE`
/// for a bad geometry (the message names the field).
///
/// # Safety
/// `params` a live handle; `geometry` readable; `out` writable for one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_new_2d(
    params: *const lrb_params,
    geometry: *const lrb_geometry2d,
    out: *mut *mut lrb_element,
) -> lrb_status {
    guard("lrb_element_new_2d", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function.
        let geo = unsafe { ptr::read(geometry, "geometry") }?;
        let kin = frame2d::kinematics(&p.params, &geo, "geometry")?;
        hand_out(out, element(&p.params, kin)?, Record::Element2d);
        Ok(())
    })
}

/// A new two-node 3-D element (12 global DOF, see `lrb_geometry3d`) in the virgin state:
/// the spatial bearing (both shear directions coupled, biaxial lead core) with elastic
/// torsion and bending springs. Errors: as `lrb_element_new`, plus
/// `LRB_ERR_INVALID_ARGUMENT`/`LRB_ERR_NON_FINITE` for a bad geometry (the message names
/// the field).
///
/// # Safety
/// `params` a live handle; `geometry` readable; `out` writable for one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_new_3d(
    params: *const lrb_params,
    geometry: *const lrb_geometry3d,
    out: *mut *mut lrb_element,
) -> lrb_status {
    guard("lrb_element_new_3d", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function.
        let geo = unsafe { ptr::read(geometry, "geometry") }?;
        let kin = frame3d::kinematics(&p.params, &geo, "geometry")?;
        hand_out(out, element(&p.params, kin)?, Record::Element3d);
        Ok(())
    })
}

/// Frees an element. NULL is a no-op. Free each element exactly once.
///
/// # Safety
/// `e` must be NULL or an element from `lrb_element_new*` that was not freed yet.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_free(e: *mut lrb_element) {
    guard_value("lrb_element_free", (), || {
        if !e.is_null() {
            // SAFETY: `e` came from `Box::into_raw` in `hand_out` and is freed once
            // (caller contract).
            drop(unsafe { Box::from_raw(e) });
        }
    })
}

/// A length of a live element, 0 for NULL.
///
/// # Safety
/// `e` must be NULL or a live element.
unsafe fn len_of(
    func: &'static str,
    e: *const lrb_element,
    f: impl FnOnce(&lrb_element) -> usize,
) -> usize {
    guard_value(func, 0, || {
        // SAFETY: caller contract.
        unsafe { e.as_ref() }.map_or(0, f)
    })
}

/// Number of trial inputs of the element: 2 (basic: `u`, `w`), 6 (2-D) or 12 (3-D:
/// nodal displacements); 0 if `e` is NULL. The force has `lrb_element_force_len` entries
/// and the tangent `input_len * force_len`.
///
/// # Safety
/// `e` must be NULL or a live element.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_input_len(e: *const lrb_element) -> usize {
    // SAFETY: caller contract of this function.
    unsafe { len_of("lrb_element_input_len", e, |el| el.inner.input_len()) }
}

/// Number of force entries of the element: 3 (basic: `F`, `P`, `M`), 6 (2-D) or 12
/// (3-D: global nodal forces); 0 if `e` is NULL.
///
/// # Safety
/// `e` must be NULL or a live element.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_force_len(e: *const lrb_element) -> usize {
    // SAFETY: caller contract of this function.
    unsafe { len_of("lrb_element_force_len", e, |el| el.inner.force_len()) }
}

/// Number of doubles in the element's own record (`lrb_element_committed_state`,
/// `lrb_element_set_committed_state`, responses `state` and `committedState`): the
/// bearing record of its parameters (2-D for the basic and 2-D elements,
/// `lrb_state_len`; 3-D for the 3-D element, `lrb_state3d_len`), followed for the
/// two-node elements by the committed global nodal displacements (6 or 12), which fix
/// the end rotations and the chord of the force vector after a restart; so it is
/// `lrb_state_len`, `lrb_element2d_state_len` or `lrb_element3d_state_len` of the
/// element's parameters (46, 52 or 406 for the thesis presets). Entries are named by
/// `lrb_element_state_variable`. 0 if `e` is NULL.
///
/// # Safety
/// `e` must be NULL or a live element.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_state_len(e: *const lrb_element) -> usize {
    // SAFETY: caller contract of this function.
    unsafe { len_of("lrb_element_state_len", e, |el| el.record_len()) }
}

/// Describes entry `index` (0 to `lrb_element_state_len - 1`) of the element's record,
/// as `lrb_state_variable` does for the bearing records: name (e.g. `"z"`,
/// `"eps_max[3]"`, `"uy_J"`), unit, description and offset (= `index`). The strings are
/// owned by the element (valid until `lrb_element_free(e)`; never free them); its table
/// is built on the first call.
///
/// # Safety
/// `e` a live element; `name`, `unit`, `description` and `offset` valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_state_variable(
    e: *mut lrb_element,
    index: usize,
    name: *mut *const c_char,
    unit: *mut *const c_char,
    description: *mut *const c_char,
    offset: *mut usize,
) -> lrb_status {
    with_element("lrb_element_state_variable", e, true, |el| {
        // SAFETY: caller contract of this function.
        unsafe { describe_entry(el.names(), index, name, unit, description, offset) }
    })
}

/// Solves a trial from the committed state: `input` has `len` = `lrb_element_input_len`
/// entries (basic: `(u, w)` in mm; 2-D and 3-D: global nodal displacements in mm and
/// rad). The consistent tangent is always formed. `dt` (s) is the step's time increment
/// from the committed state, finite and >= 0: a heated lead core conducts heat over it,
/// 0 is a step without time (adiabatic). `report` may be NULL; if given it is in/out as for `lrb_integrate`.
/// On failure (of the state determination, or an argument refused: a wrong `len`, `dt`,
/// `report`, a NULL `input`) the previous trial and the
/// committed state are kept, the code is stored as the sticky status
/// (`lrb_element_status`) and `lrb_element_commit` is refused until the next successful
/// trial or a revert.
///
/// # Safety
/// `e` a live element used by this thread only; `input` readable for `len` doubles;
/// `report` NULL or readable and writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_set_trial(
    e: *mut lrb_element,
    input: *const f64,
    len: usize,
    dt: f64,
    report: *mut lrb_step_report,
) -> lrb_status {
    with_element("lrb_element_set_trial", e, false, |el| {
        // SAFETY: caller contract of this function, forwarded.
        let result = unsafe { set_trial(el, input, len, dt, report) };
        el.rejected = result.as_ref().map_or_else(|e| e.code, |_| LRB_OK);
        result
    })
}

/// The body of [`lrb_element_set_trial`].
///
/// # Safety
/// As [`lrb_element_set_trial`].
unsafe fn set_trial(
    el: &mut lrb_element,
    input: *const f64,
    len: usize,
    dt: f64,
    report: *mut lrb_step_report,
) -> Result<(), Error> {
    {
        let report = if report.is_null() {
            None
        } else {
            // SAFETY: caller contract of this function.
            Some(unsafe { report_arg(report, "report") }?)
        };
        check_dt(dt)?;
        el.inner.set_time_increment(dt);
        // SAFETY: caller contract of this function (`input` readable for `len` doubles).
        let outcome =
            unsafe { ptr::with_slice(input, len, "input", |v| el.inner.set_trial(v).copied()) }?;
        match outcome {
            Ok(r) => {
                if let Some((out, dt_in)) = report {
                    out.write(report_ok(&r, dt_in));
                }
                Ok(())
            }
            Err(err) => {
                if let (Some((out, dt_in)), ElementError::Step(s)) = (report, &err) {
                    out.write(report_err(s, dt_in));
                }
                Err(trial_error(&err, el.inner.input_names()))
            }
        }
    }
}

/// The axial-load-controlled trial (`docs/ffi.md`, "Axial-load-controlled trial"): solves
/// the trial whose input is `input` (`len` = `lrb_element_input_len` entries, as for
/// `lrb_element_set_trial`) except for entry `dof`, which the element finds so that the
/// bearing's axial force is `axial_force` (kN, compression positive); `input[dof]` is
/// not read. For a basic element `dof` is the shortening `w` (1 in 2-D); for a two-node
/// element the vertical displacement of node J (e.g. 4 = `uy_J` of a 2-D element along
/// global y, 8 = `uz_J` of a 3-D element along global z). A Newton iteration on that
/// entry inside the library, with the element's own consistent tangent `dP/d input[dof]`
/// and a first guess linearised from the current trial (so a host holding `P` step
/// after step needs few trials, typically 3), converged when `|P - axial_force| <= 1e-12
/// (|axial_force| + G0 Ab)`. On success the element is in that trial exactly as
/// `lrb_element_set_trial` of the solved input would leave it (forces, tangent, record;
/// commit it as usual); `*solved`, if `solved` is not NULL, receives the solved entry and
/// `report` (NULL or in/out as for `lrb_element_set_trial`) the last trial's report.
/// On failure the previous trial and the committed state are kept, the code is the sticky
/// status and `lrb_element_commit` is refused, as for a failed `lrb_element_set_trial`:
/// a trial's own code (`LRB_ERR_NO_CONVERGENCE` recoverable, `LRB_ERR_OUT_OF_RANGE`, ...),
/// `LRB_ERR_NO_CONVERGENCE` (recoverable) when the iteration on `w` runs out of its 50
/// trials, or `LRB_ERR_INVALID_ARGUMENT` naming the reason when no entry gives the force:
/// `dof` is not an input index or does not change `P`, or `axial_force` is more tension
/// than the cavitation plateau carries (there `P` does not depend on `w`,
/// `docs/theory.md` section 6). `report.dt_scale` comes back below 1 on every failure of
/// the iteration, as for a failed state determination. Nothing written is ever NaN.
///
/// # Safety
/// `e` a live element used by this thread only; `input` readable for `len` doubles;
/// `report` NULL or readable and writable; `solved` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_set_trial_axial_load(
    e: *mut lrb_element,
    input: *const f64,
    len: usize,
    dof: usize,
    axial_force: f64,
    dt: f64,
    report: *mut lrb_step_report,
    solved: *mut f64,
) -> lrb_status {
    with_element("lrb_element_set_trial_axial_load", e, false, |el| {
        // SAFETY: caller contract of this function, forwarded.
        let result =
            unsafe { set_trial_axial_load(el, (input, len), dof, axial_force, dt, report, solved) };
        el.rejected = result.as_ref().map_or_else(|e| e.code, |_| LRB_OK);
        result
    })
}

/// The body of [`lrb_element_set_trial_axial_load`].
///
/// # Safety
/// As [`lrb_element_set_trial_axial_load`].
unsafe fn set_trial_axial_load(
    el: &mut lrb_element,
    (input, len): (*const f64, usize),
    dof: usize,
    axial_force: f64,
    dt: f64,
    report: *mut lrb_step_report,
    solved: *mut f64,
) -> Result<(), Error> {
    let report = if report.is_null() {
        None
    } else {
        // SAFETY: caller contract of this function.
        Some(unsafe { report_arg(report, "report") }?)
    };
    let solved = if solved.is_null() {
        None
    } else {
        // SAFETY: caller contract of this function.
        Some(unsafe { Out::new(solved, "solved") }?)
    };
    check_dt(dt)?;
    el.check_len("input", len, el.inner.input_len())?;
    if dof >= len {
        return Err(Error::invalid(
            "dof",
            format!("= {dof} is not an index of the {len} input entries"),
        ));
    }
    el.inner.set_time_increment(dt);
    // SAFETY: caller contract of this function (`input` readable for `len` doubles).
    let outcome = unsafe {
        ptr::with_slice(input, len, "input", |v| {
            el.inner.set_trial_axial_load(v, dof, axial_force)
        })
    }?;
    match outcome {
        Ok(t) => {
            if let Some((out, dt_in)) = report {
                out.write(report_ok(el.inner.report(), dt_in));
            }
            if let Some(out) = solved {
                out.write(t.value);
            }
            Ok(())
        }
        Err(err) => {
            if let Some((out, dt_in)) = report {
                match &err {
                    ElementError::Step(s) => out.write(report_err(s, dt_in)),
                    ElementError::AxialLoad { recoverable, .. } => {
                        let cut = if *recoverable { 0.25 } else { 0.5 };
                        out.write(lrb_step_report {
                            dt_scale: dt_in.min(cut),
                            residual: 0.0,
                            local_iterations: 0,
                            substeps: 0,
                            flags: 0,
                            limits: 0,
                        });
                    }
                    _ => {}
                }
            }
            if let ElementError::Step(lead_rubber::StepError::NonFinite {
                field: "axial_force",
                value,
            }) = err
            {
                return Err(Error::non_finite("axial_force", value));
            }
            Err(trial_error(&err, el.inner.input_names()))
        }
    }
}

/// A failed trial; a non-finite input is named by index and name.
#[cold]
fn trial_error(e: &ElementError, names: &[&str]) -> Error {
    if let ElementError::Step(lead_rubber::StepError::NonFinite { field, value }) = e
        && let Some(i) = names.iter().position(|n| n == field)
    {
        return Error::non_finite(&format!("input[{i}] ({field})"), *value);
    }
    element_error("input", e)
}

/// Writes one of the element's slices to a host buffer of exactly its length.
///
/// # Safety
/// `out` NULL or writable for `len` doubles.
unsafe fn write_exact(
    el: &lrb_element,
    values: &[f64],
    out: *mut f64,
    len: usize,
    arg: &str,
) -> Result<(), Error> {
    if out.is_null() {
        return Err(Error::null(arg));
    }
    el.check_len(arg, len, values.len())?;
    // SAFETY: caller contract; `len` equals the length written (checked above).
    unsafe { ptr::write_prefix(out, len, values, arg) }
}

/// The resisting force of the current trial (after the last successful `set_trial`, or
/// the committed one after a commit or revert): basic `(F, P, M)` (kN, kN, kN mm), `len`
/// 3; 2-D and 3-D global nodal forces, `len` 6 or 12.
///
/// # Safety
/// `e` a live element; `force` writable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_resisting_force(
    e: *mut lrb_element,
    force: *mut f64,
    len: usize,
) -> lrb_status {
    with_element("lrb_element_resisting_force", e, false, |el| {
        // SAFETY: caller contract of this function.
        unsafe { write_exact(el, el.inner.resisting_force(), force, len, "force") }
    })
}

/// The consistent tangent of the current trial, column-major: basic 3x2 (`len` 6,
/// layout of `lrb_integrate`), 2-D 6x6 global (`len` 36), 3-D 12x12 global (`len` 144).
///
/// # Safety
/// `e` a live element; `tangent` writable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_tangent(
    e: *mut lrb_element,
    tangent: *mut f64,
    len: usize,
) -> lrb_status {
    with_element("lrb_element_tangent", e, false, |el| {
        // SAFETY: caller contract of this function.
        unsafe { write_exact(el, el.inner.tangent(), tangent, len, "tangent") }
    })
}

/// The initial (elastic) tangent of the virgin element, same layout and lengths as
/// `lrb_element_tangent`.
///
/// # Safety
/// `e` a live element; `tangent` writable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_initial_tangent(
    e: *mut lrb_element,
    tangent: *mut f64,
    len: usize,
) -> lrb_status {
    with_element("lrb_element_initial_tangent", e, true, |el| {
        // SAFETY: caller contract of this function.
        unsafe { write_exact(el, el.inner.initial_tangent(), tangent, len, "tangent") }
    })
}

/// Accepts the current trial as the committed state. Refused with
/// `LRB_ERR_TRIAL_FAILED` while the last `set_trial` failed (revert, or set a successful
/// trial, first), and with `LRB_ERR_POISONED` after a panic.
///
/// # Safety
/// `e` a live element used by this thread only.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_commit(e: *mut lrb_element) -> lrb_status {
    with_element("lrb_element_commit", e, false, |el| {
        if el.rejected != LRB_OK && el.inner.status().is_none() {
            return Err(Error::new(
                LRB_ERR_TRIAL_FAILED,
                format!(
                    "the last set_trial failed ({}); revert or set a successful trial before \
                     committing",
                    status_name(el.rejected)
                ),
            ));
        }
        el.inner.commit().map_err(|e| element_error("e", &e))
    })
}

/// Discards the trial: forces, tangent and state are again exactly those of the last
/// commit. Clears the sticky status and the poisoning.
///
/// # Safety
/// `e` a live element used by this thread only.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_revert_to_last_commit(e: *mut lrb_element) -> lrb_status {
    with_element("lrb_element_revert_to_last_commit", e, true, |el| {
        el.inner.revert_to_last_commit();
        el.poisoned = false;
        el.rejected = LRB_OK;
        Ok(())
    })
}

/// Back to the virgin state. Clears the sticky status and the poisoning.
///
/// # Safety
/// `e` a live element used by this thread only.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_revert_to_start(e: *mut lrb_element) -> lrb_status {
    with_element("lrb_element_revert_to_start", e, true, |el| {
        el.inner.revert_to_start();
        el.poisoned = false;
        el.rejected = LRB_OK;
        Ok(())
    })
}

/// The sticky status: `LRB_OK`, the code of the last failed `set_trial` (kept until a
/// successful trial, a commit, a revert or an import), or `LRB_ERR_POISONED`. Lets a
/// host that drops return codes (OpenSees `Domain::update`) poll for failures.
/// Returns `LRB_ERR_NULL_ARGUMENT` if `e` is NULL.
///
/// # Safety
/// `e` must be NULL or a live element.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_status(e: *const lrb_element) -> lrb_status {
    guard_value("lrb_element_status", crate::status::LRB_ERR_PANIC, || {
        // SAFETY: caller contract of this function.
        match unsafe { e.as_ref() } {
            None => {
                crate::status::set_last_error("lrb_element_status: argument `e` is NULL".into());
                crate::status::LRB_ERR_NULL_ARGUMENT
            }
            Some(el) if el.poisoned => LRB_ERR_POISONED,
            Some(el) => el.inner.status().map_or(el.rejected, element_code),
        }
    })
}

/// Exports the committed record (`len` = `lrb_element_state_len`) for a checkpoint,
/// parallel transfer or inspection. Allowed on a poisoned element (the committed state is
/// only changed by commit, revert and import, which cannot be interrupted half way).
///
/// # Safety
/// `e` a live element; `state` writable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_committed_state(
    e: *mut lrb_element,
    state: *mut f64,
    len: usize,
) -> lrb_status {
    with_element("lrb_element_committed_state", e, true, |el| {
        let record = el.inner.committed_record();
        // SAFETY: caller contract of this function.
        unsafe { write_exact(el, &record, state, len, "state") }
    })
}

/// Imports a committed record (restart) as `lrb_element_committed_state` wrote it
/// (`len` = `lrb_element_state_len`): validates it (every entry finite,
/// `LRB_ERR_NON_FINITE` otherwise; the tilt in range, `eps_max_peak` the largest
/// `eps_max[k]`, the deformation inside the model's range and, for a two-node element,
/// the stored nodal displacements inside the range every trial is held to (translations
/// within 1e9 max(Do, H), rotations within +-pi/2) and the bearing record's deformation
/// that of them; `LRB_ERR_INVALID_STATE` otherwise; the message names the entry),
/// re-solves forces and tangent at
/// the committed deformation with the element's own kinematics, and makes it both the
/// committed state and the current trial. Later trials are bit-identical to those of an
/// uninterrupted run. Clears the sticky status and the poisoning. On error the element is
/// unchanged.
///
/// # Safety
/// `e` a live element used by this thread only; `state` readable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_set_committed_state(
    e: *mut lrb_element,
    state: *const f64,
    len: usize,
) -> lrb_status {
    with_element("lrb_element_set_committed_state", e, true, |el| {
        el.check_len("state", len, el.record_len())?;
        // SAFETY: caller contract of this function (`state` readable for `len` doubles).
        unsafe {
            ptr::with_slice(state, len, "state", |v| {
                let inner = &mut el.inner;
                let result = inner.restart(v);
                result.map_err(|e| restart_error(&e, v, |i| inner.record_name(i)))
            })
        }??;
        el.poisoned = false;
        el.rejected = LRB_OK;
        Ok(())
    })
}

/// A refused restart record, the offending entry named by index and name where there is
/// one.
#[cold]
fn restart_error(
    e: &ElementError,
    record: &[f64],
    name: impl Fn(usize) -> Option<String>,
) -> Error {
    if let Some((i, value)) = lead_rubber::error::first_non_finite(record) {
        let n = name(i).unwrap_or_default();
        return Error::non_finite(&format!("state[{i}] ({n})"), value);
    }
    match e {
        ElementError::Step(s) => {
            let mut err = Error::step(s);
            err.msg = format!("argument `state`: {s}");
            err
        }
        other => element_error("state", other),
    }
}

/// Response ids (`lrb_response_id`); lengths depend on the element kind.
/// Resisting force: basic `(F, P, M)` (3), 2-D global (6), 3-D global (12).
pub const LRB_RESPONSE_FORCE: i32 = 0;
/// Basic forces: basic `(F, P, M)` (3); 2-D `(N, F, M_rot)`, `N = -P` tension positive (3);
/// 3-D `(N, F_y, F_z, T, M_y, M_z)` (6).
pub const LRB_RESPONSE_BASIC_FORCE: i32 = 1;
/// Basic deformations: basic `(u, w)` (2); 2-D `(axial, shear, rotation)` (3); 3-D
/// `(axial, shear_y, shear_z, torsion, rot_y, rot_z)` (6).
pub const LRB_RESPONSE_BASIC_DEFORMATION: i32 = 2;
/// Local nodal force vector, 2-D (6) and 3-D (12) only.
pub const LRB_RESPONSE_LOCAL_FORCE: i32 = 3;
/// Consistent tangent, column-major: basic 3x2 (6), 2-D 6x6 global (36), 3-D 12x12 global
/// (144).
pub const LRB_RESPONSE_TANGENT: i32 = 4;
/// Trial state record (`lrb_element_state_len`).
pub const LRB_RESPONSE_STATE: i32 = 5;
/// Committed state record (`lrb_element_state_len`).
pub const LRB_RESPONSE_COMMITTED_STATE: i32 = 6;
/// Bouc-Wen variable `z` (mm): 1 value, `(z_y, z_z)` for a 3-D element.
pub const LRB_RESPONSE_Z: i32 = 7;
/// Column tilt `theta` (rad): 1 value, `(phi_y, phi_z)` for a 3-D element.
pub const LRB_RESPONSE_THETA: i32 = 8;
/// Axial force `P`, compression positive (kN) (1).
pub const LRB_RESPONSE_P: i32 = 9;
/// Shear force `F` (kN): 1 value, `(F_y, F_z)` for a 3-D element.
pub const LRB_RESPONSE_F: i32 = 10;
/// Lead-core force `F_L` (kN): 1 value, `(F_L_y, F_L_z)` for a 3-D element.
pub const LRB_RESPONSE_LEAD_FORCE: i32 = 11;
/// Shear-spring deformation `s` (mm): 1 value, `(s_y, s_z)` for a 3-D element.
pub const LRB_RESPONSE_SHEAR_DEFORMATION: i32 = 12;
/// Geometric shortening `v` (mm) (1).
pub const LRB_RESPONSE_GEOMETRIC_SHORTENING: i32 = 13;
/// Lateral stiffness at constant axial load `dF/du|_P` (kN/mm): 1 value, negative past
/// the critical point; for a 3-D element the 2x2 matrix `dF_i/du_j|_P`, column-major (4).
pub const LRB_RESPONSE_LATERAL_STIFFNESS: i32 = 14;
/// `(local iterations, sub-steps, scaled residual)` of the last trial (3).
pub const LRB_RESPONSE_LOCAL_SOLVE: i32 = 15;
/// Centroidal strain `eps0` of the vertical springs, tension positive (1) (1 value).
pub const LRB_RESPONSE_EPS0: i32 = 16;
/// Largest tensile strain any vertical spring has reached past cavitation,
/// `eps_max_peak` (1) (1 value; 0 until one cavitates).
pub const LRB_RESPONSE_EPS_MAX_PEAK: i32 = 17;
/// The springs' memory, `eps_max[k]` for every fibre of the section (1): the history
/// block of the record (the springs of a set in 2-D, the grid cells in 3-D).
pub const LRB_RESPONSE_EPS_MAX: i32 = 18;
/// The limit states of the trial as one value, the sum of its `LRB_LIMIT_*` bits (the
/// `limits` of `lrb_step_report`) (1 value).
pub const LRB_RESPONSE_LIMIT_STATES: i32 = 19;

/// The C response ids and the core responses they stand for.
const RESPONSE_IDS: [(i32, Response); 20] = [
    (LRB_RESPONSE_FORCE, Response::Force),
    (LRB_RESPONSE_BASIC_FORCE, Response::BasicForce),
    (LRB_RESPONSE_BASIC_DEFORMATION, Response::BasicDeformation),
    (LRB_RESPONSE_LOCAL_FORCE, Response::LocalForce),
    (LRB_RESPONSE_TANGENT, Response::Tangent),
    (LRB_RESPONSE_STATE, Response::State),
    (LRB_RESPONSE_COMMITTED_STATE, Response::CommittedState),
    (LRB_RESPONSE_Z, Response::Z),
    (LRB_RESPONSE_THETA, Response::Theta),
    (LRB_RESPONSE_P, Response::AxialForce),
    (LRB_RESPONSE_F, Response::ShearForce),
    (LRB_RESPONSE_LEAD_FORCE, Response::LeadForce),
    (LRB_RESPONSE_SHEAR_DEFORMATION, Response::ShearDeformation),
    (
        LRB_RESPONSE_GEOMETRIC_SHORTENING,
        Response::GeometricShortening,
    ),
    (LRB_RESPONSE_LATERAL_STIFFNESS, Response::LateralStiffness),
    (LRB_RESPONSE_LOCAL_SOLVE, Response::LocalSolve),
    (LRB_RESPONSE_EPS0, Response::CentroidalStrain),
    (LRB_RESPONSE_EPS_MAX_PEAK, Response::PeakTensileStrain),
    (LRB_RESPONSE_EPS_MAX, Response::SpringMemory),
    (LRB_RESPONSE_LIMIT_STATES, Response::LimitStates),
];

fn response_of(id: i32) -> Result<Response, Error> {
    RESPONSE_IDS
        .iter()
        .find(|(i, _)| *i == id)
        .map(|(_, r)| *r)
        .ok_or_else(|| {
            Error::new(
                LRB_ERR_UNKNOWN_ENUM,
                format!("argument `id` = {id} is not a response id (see lrb_response_id)"),
            )
        })
}

/// The id of a named response (NUL-terminated, case-sensitive; OpenSees names where they
/// exist), with its aliases: `"force"` (`"forces"`, `"globalForce"`, `"globalForces"`),
/// `"basicForce"` (`"basicForces"`), `"basicDeformation"` (`"basicDeformations"`,
/// `"deformation"`), `"localForce"` (`"localForces"`), `"tangent"` (`"stiffness"`),
/// `"state"`, `"committedState"`, `"z"`, `"theta"`, `"P"` (`"axialForce"`), `"F"`
/// (`"shearForce"`), `"leadForce"` (`"F_L"`), `"shearDeformation"` (`"s"`),
/// `"geometricShortening"` (`"v"`), `"lateralStiffness"`, `"localSolve"`, `"eps0"`
/// (`"centroidalStrain"`), `"eps_max_peak"` (`"peakTensileStrain"`), `"eps_max"`
/// (`"springMemory"`), `"limitStates"` (`"limits"`); see the `LRB_RESPONSE_*` constants
/// and the table of `docs/ffi.md`, which a test checks against the library. Returns -1
/// for an unknown name or NULL (and sets the last error message). Look it up once, then
/// use the id.
///
/// # Safety
/// `name` must be NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_response_id(name: *const c_char) -> i32 {
    guard_value("lrb_response_id", -1, || {
        // SAFETY: caller contract of this function.
        let name = match unsafe { ptr::name(name, "name") } {
            Ok(n) => n,
            Err(e) => {
                crate::status::set_last_error(format!("lrb_response_id: {}", e.msg));
                return -1;
            }
        };
        let id = Response::from_name(&name)
            .and_then(|r| RESPONSE_IDS.iter().find(|(_, x)| *x == r).map(|(i, _)| *i));
        id.unwrap_or_else(|| {
            crate::status::set_last_error(format!(
                "lrb_response_id: argument `name`: no response called {name:?}"
            ));
            -1
        })
    })
}

/// Computes response `id` into the element's scratch buffer.
fn compute(el: &mut lrb_element, id: i32) -> Result<(), Error> {
    let r = response_of(id)?;
    el.inner
        .response(r, &mut el.scratch)
        .map_err(|e| element_error("id", &e))
}

/// The number of doubles response `id` has for this element.
///
/// # Safety
/// `e` a live element; `len` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_response_len(
    e: *mut lrb_element,
    id: i32,
    len: *mut usize,
) -> lrb_status {
    with_element("lrb_element_response_len", e, false, |el| {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(len, "len") }?;
        compute(el, id)?;
        out.write(el.scratch.len());
        Ok(())
    })
}

/// Writes response `id` of the current trial into `buf` (`len` doubles, at least
/// `lrb_element_response_len`) and its length to `*written`. Errors:
/// `LRB_ERR_UNKNOWN_ENUM` (id), `LRB_ERR_INVALID_ARGUMENT` (not available for this kind),
/// `LRB_ERR_BAD_LENGTH` (buffer too small; the message gives the size needed),
/// `LRB_ERR_NON_FINITE` (no finite value: `lateralStiffness` where `P` is held by no
/// lateral motion, `dP/dw = 0` with `dP/du != 0`). Every value written is finite. On the
/// cavitation plateau, where `P` depends on neither deformation, `lateralStiffness` is
/// `dF/du` at fixed `w` (`docs/theory.md` section 6).
///
/// # Safety
/// `e` a live element; `buf` writable for `len` doubles; `written` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_response(
    e: *mut lrb_element,
    id: i32,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> lrb_status {
    with_element("lrb_element_response", e, false, |el| {
        // SAFETY: caller contract of this function.
        let written = unsafe { Out::new(written, "written") }?;
        if buf.is_null() {
            return Err(Error::null("buf"));
        }
        compute(el, id)?;
        // SAFETY: caller contract of this function; the length is checked inside.
        unsafe { ptr::write_prefix(buf, len, &el.scratch, "buf") }?;
        written.write(el.scratch.len());
        Ok(())
    })
}

/// TEST ONLY: panics inside a call on `e` (which must not be NULL), to show that the
/// panic is caught: returns `LRB_ERR_PANIC` with the message, and leaves the element
/// poisoned (`LRB_ERR_POISONED` from `lrb_element_status` and later calls) until a revert
/// or an import. Never call it in production.
///
/// # Safety
/// `e` a live element used by this thread only.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_debug_panic(e: *mut lrb_element) -> lrb_status {
    with_element("lrb_element_debug_panic", e, true, |_| {
        panic!("deliberate panic (lrb_element_debug_panic, test only)")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_core_response_has_a_c_id_and_every_name_finds_it() {
        for (name, r) in Response::NAMES {
            let c = std::ffi::CString::new(*name).unwrap();
            // SAFETY: NUL-terminated name.
            let id = unsafe { lrb_response_id(c.as_ptr()) };
            assert!(id >= 0, "{name}");
            assert_eq!(response_of(id).unwrap(), *r, "{name}");
        }
        let mut ids: Vec<i32> = RESPONSE_IDS.iter().map(|(i, _)| *i).collect();
        ids.sort();
        assert_eq!(ids, (0..RESPONSE_IDS.len() as i32).collect::<Vec<_>>());
    }
}
