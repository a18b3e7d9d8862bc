//! The handle API (OpenSees style): the element keeps its committed and trial state.
//! One opaque `lrb_element` type covers the basic-level element (inputs `(u, w)`), the
//! two-node 2-D element (6 global DOF) and the two-node 3-D element (12 global DOF);
//! array lengths are passed explicitly and checked against the kind.

use std::ffi::c_char;

use lead_rubber::{Element2d, Element3d, LeadRubberElement, State3d, Step};

use crate::frame2d::{Frame2d, lrb_geometry2d};
use crate::frame3d::{
    Frame3d, LRB_FRAME3D_DOF, LRB_FRAME3D_TANGENT_LEN, LRB_STATE3D_LEN, lrb_geometry3d, mat12,
    vec12,
};
use crate::kernel::{
    LRB_BASIC_FORCE_LEN, LRB_BASIC_INPUT_LEN, LRB_BASIC_TANGENT_LEN, LRB_FRAME2D_DOF,
    LRB_FRAME2D_TANGENT_LEN, basic_forces, basic_tangent, check_dt, lrb_step_report, mat6,
    report_arg, report_err, report_ok, vec6,
};
use crate::layout::{LRB_STATE_LEN, read_state, read_state3d};
use crate::params::lrb_params;
use crate::ptr::{self, Out};
use crate::status::{
    Error, LRB_ERR_BAD_LENGTH, LRB_ERR_INVALID_ARGUMENT, LRB_ERR_INVALID_STATE, LRB_ERR_POISONED,
    LRB_ERR_TRIAL_FAILED, LRB_ERR_UNKNOWN_ENUM, LRB_OK, guard, guard_value, guard_with, lrb_status,
};

/// A bearing element with its own committed and trial state (opaque). Made by
/// `lrb_element_new` (basic level), `lrb_element_new_2d` (two-node 2-D) or
/// `lrb_element_new_3d` (two-node 3-D), freed by `lrb_element_free`. Not thread-safe: one thread at a time per element (different
/// elements may be used from different threads).
pub struct lrb_element {
    kind: Kind,
    /// Sticky status: the outcome of the last `set_trial` (cleared by commit, reverts
    /// and import).
    status: lrb_status,
    /// Set when a panic was caught inside a call on this element.
    poisoned: bool,
}

// The basic element is stored inline (it is the hot path; `lrb_element` itself is
// already on the heap), the larger 2-D and 3-D elements boxed.
#[allow(clippy::large_enum_variant)]
enum Kind {
    Basic(LeadRubberElement),
    Frame(Box<FrameElement>),
    Spatial(Box<SpatialElement>),
}

/// The 3-D element: the core's `Element3d` as it is, with its validated geometry (for
/// restarts).
struct SpatialElement {
    frame: Frame3d,
    el: Element3d,
}

/// The 2-D element: the core's `Element2d` as it is, with its validated geometry (for
/// restarts).
struct FrameElement {
    frame: Frame2d,
    el: Element2d,
}

/// A small output vector (at most a 12x12 matrix) without heap allocation.
struct Values {
    a: [f64; 144],
    n: usize,
}

impl Values {
    fn of(v: &[f64]) -> Values {
        let mut a = [0.0; 144];
        a[..v.len()].copy_from_slice(v);
        Values { a, n: v.len() }
    }

    fn as_slice(&self) -> &[f64] {
        &self.a[..self.n]
    }
}

fn consistent(step: &Step) -> Result<&lead_rubber::Tangent, Error> {
    step.tangent.as_ref().ok_or_else(|| {
        Error::new(
            LRB_ERR_INVALID_STATE,
            "internal: a handle trial has no consistent tangent",
        )
    })
}

impl lrb_element {
    /// The planar bearing of a basic or 2-D element (`None` for a 3-D element).
    fn planar(&self) -> Option<&LeadRubberElement> {
        match &self.kind {
            Kind::Basic(b) => Some(b),
            Kind::Frame(f) => Some(f.el.basic()),
            Kind::Spatial(_) => None,
        }
    }

    fn input_len(&self) -> usize {
        match self.kind {
            Kind::Basic(_) => LRB_BASIC_INPUT_LEN,
            Kind::Frame(_) => LRB_FRAME2D_DOF,
            Kind::Spatial(_) => LRB_FRAME3D_DOF,
        }
    }

    fn force_len(&self) -> usize {
        match self.kind {
            Kind::Basic(_) => LRB_BASIC_FORCE_LEN,
            Kind::Frame(_) => LRB_FRAME2D_DOF,
            Kind::Spatial(_) => LRB_FRAME3D_DOF,
        }
    }

    fn tangent_len(&self) -> usize {
        match self.kind {
            Kind::Basic(_) => LRB_BASIC_TANGENT_LEN,
            Kind::Frame(_) => LRB_FRAME2D_TANGENT_LEN,
            Kind::Spatial(_) => LRB_FRAME3D_TANGENT_LEN,
        }
    }

    fn state_len(&self) -> usize {
        match self.kind {
            Kind::Basic(_) | Kind::Frame(_) => LRB_STATE_LEN,
            Kind::Spatial(_) => LRB_STATE3D_LEN,
        }
    }

    fn kind_name(&self) -> &'static str {
        match self.kind {
            Kind::Basic(_) => "basic",
            Kind::Frame(_) => "2-D",
            Kind::Spatial(_) => "3-D",
        }
    }

    /// The committed state record (23 or 51 doubles).
    fn committed_record(&self) -> Values {
        match &self.kind {
            Kind::Basic(b) => Values::of(&b.committed().to_flat()),
            Kind::Frame(f) => Values::of(&f.el.committed_state().to_flat()),
            Kind::Spatial(s) => Values::of(&s.el.committed_state().to_flat()),
        }
    }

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

    fn force(&self) -> Values {
        match &self.kind {
            Kind::Basic(b) => Values::of(&basic_forces(b.trial())),
            Kind::Frame(f) => Values::of(&vec6(&f.el.resisting_force())),
            Kind::Spatial(s) => Values::of(&vec12(&s.el.resisting_force())),
        }
    }

    fn tangent(&self) -> Result<Values, Error> {
        Ok(match &self.kind {
            Kind::Basic(b) => Values::of(&basic_tangent(consistent(b.trial())?)),
            Kind::Frame(f) => Values::of(&mat6(&f.el.tangent())),
            Kind::Spatial(s) => Values::of(&mat12(&s.el.tangent())),
        })
    }

    fn initial_tangent(&self) -> Values {
        match &self.kind {
            Kind::Basic(b) => Values::of(&basic_tangent(b.initial_tangent())),
            Kind::Frame(f) => Values::of(&mat6(&f.el.initial_tangent())),
            Kind::Spatial(s) => Values::of(&mat12(&s.el.initial_tangent())),
        }
    }

    fn clear(&mut self) {
        self.status = LRB_OK;
        self.poisoned = false;
    }
}

fn out_len(arg: &str, len: usize, want: usize, kind: &str) -> Result<(), Error> {
    if len != want {
        return Err(Error::new(
            LRB_ERR_BAD_LENGTH,
            format!("argument `{arg}` has length {len}, a {kind} element needs {want}"),
        ));
    }
    Ok(())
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
                el.status = LRB_ERR_POISONED;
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

fn hand_out(out: Out<*mut lrb_element>, kind: Kind) {
    out.write(Box::into_raw(Box::new(lrb_element {
        kind,
        status: LRB_OK,
        poisoned: false,
    })));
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
        hand_out(out, Kind::Basic(LeadRubberElement::new(p.params.clone())));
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
        let frame = Frame2d::new(&p.params, &geo, "geometry")?;
        let el = frame.element(p.params.clone())?;
        hand_out(out, Kind::Frame(Box::new(FrameElement { frame, el })));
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
        let frame = Frame3d::new(&p.params, &geo, "geometry")?;
        let el = frame.element(p.params.clone())?;
        hand_out(out, Kind::Spatial(Box::new(SpatialElement { frame, el })));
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

/// Number of trial inputs of the element: 2 (basic: `u`, `w`), 6 (2-D) or 12 (3-D:
/// nodal displacements); 0 if `e` is NULL. The force has `lrb_element_force_len` entries
/// and the tangent `input_len * force_len`.
///
/// # Safety
/// `e` must be NULL or a live element.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_input_len(e: *const lrb_element) -> usize {
    guard_value("lrb_element_input_len", 0, || {
        // SAFETY: caller contract of this function.
        unsafe { e.as_ref() }.map_or(0, |el| el.input_len())
    })
}

/// Number of force entries of the element: 3 (basic: `F`, `P`, `M`), 6 (2-D) or 12
/// (3-D: global nodal forces); 0 if `e` is NULL.
///
/// # Safety
/// `e` must be NULL or a live element.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_force_len(e: *const lrb_element) -> usize {
    guard_value("lrb_element_force_len", 0, || {
        // SAFETY: caller contract of this function.
        unsafe { e.as_ref() }.map_or(0, |el| el.force_len())
    })
}

/// Number of doubles in the element's state record (`lrb_element_committed_state`,
/// `lrb_element_set_committed_state`, responses `state` and `committedState`):
/// `LRB_STATE_LEN` (23) for the basic and 2-D elements, `LRB_STATE3D_LEN` (51) for the
/// 3-D element; 0 if `e` is NULL.
///
/// # Safety
/// `e` must be NULL or a live element.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_element_state_len(e: *const lrb_element) -> usize {
    guard_value("lrb_element_state_len", 0, || {
        // SAFETY: caller contract of this function.
        unsafe { e.as_ref() }.map_or(0, |el| el.state_len())
    })
}

/// Solves a trial from the committed state: `input` has `len` = `lrb_element_input_len`
/// entries (basic: `(u, w)` in mm; 2-D and 3-D: global nodal displacements in mm and
/// rad). The
/// consistent tangent is always formed. `dt` (s) is unused by the model but must be
/// finite and >= 0. `report` may be NULL; if given it is in/out as for `lrb_integrate`.
/// On failure the previous trial and the committed state are kept, the code is stored
/// as the sticky status (`lrb_element_status`) and `lrb_element_commit` is refused
/// until the next successful trial or a revert.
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
        let result = (|| {
            let report = if report.is_null() {
                None
            } else {
                // SAFETY: caller contract of this function.
                Some(unsafe { report_arg(report, "report") }?)
            };
            check_dt(dt)?;
            if input.is_null() {
                return Err(Error::null("input"));
            }
            let outcome = match &mut el.kind {
                Kind::Basic(b) => {
                    // SAFETY: caller contract of this function.
                    let d = unsafe { ptr::read_array::<LRB_BASIC_INPUT_LEN>(input, len, "input") }
                        .map_err(|e| with_kind(e, "basic"))?;
                    finite(&d, &["u", "w"])?;
                    b.set_trial(d[0], d[1]).map(|_| ())
                }
                Kind::Frame(f) => {
                    // SAFETY: caller contract of this function.
                    let d = unsafe { ptr::read_array::<LRB_FRAME2D_DOF>(input, len, "input") }
                        .map_err(|e| with_kind(e, "2-D"))?;
                    finite(&d, &["ux_I", "uy_I", "rz_I", "ux_J", "uy_J", "rz_J"])?;
                    f.el.set_trial_displacements(&d)
                }
                Kind::Spatial(s) => {
                    // SAFETY: caller contract of this function.
                    let d = unsafe { ptr::read_array::<LRB_FRAME3D_DOF>(input, len, "input") }
                        .map_err(|e| with_kind(e, "3-D"))?;
                    finite(&d, &NODAL_NAMES_3D)?;
                    s.el.set_trial_displacements(&d)
                }
            };
            match outcome {
                Ok(()) => {
                    if let Some((out, dt_in)) = report {
                        let r = match &el.kind {
                            Kind::Basic(b) => &b.trial().report,
                            Kind::Frame(f) => &f.el.basic().trial().report,
                            Kind::Spatial(s) => &s.el.trial().report,
                        };
                        out.write(report_ok(r, dt_in));
                    }
                    Ok(())
                }
                Err(err) => {
                    if let Some((out, dt_in)) = report {
                        out.write(report_err(&err, dt_in));
                    }
                    Err(Error::step(&err))
                }
            }
        })();
        el.status = match &result {
            Ok(()) => LRB_OK,
            Err(e) => e.code,
        };
        result
    })
}

const NODAL_NAMES_3D: [&str; 12] = [
    "ux_I", "uy_I", "uz_I", "rx_I", "ry_I", "rz_I", "ux_J", "uy_J", "uz_J", "rx_J", "ry_J", "rz_J",
];

fn with_kind(mut e: Error, kind: &str) -> Error {
    if e.code == LRB_ERR_BAD_LENGTH {
        e.msg = format!("{} (a {kind} element)", e.msg);
    }
    e
}

fn finite(v: &[f64], names: &[&str]) -> Result<(), Error> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(Error::non_finite(
            &format!("input[{i}] ({})", names[i]),
            v[i],
        )),
        None => Ok(()),
    }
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
        if force.is_null() {
            return Err(Error::null("force"));
        }
        out_len("force", len, el.force_len(), el.kind_name())?;
        let write = |v: &[f64]| {
            // SAFETY: caller contract of this function; `len` equals the length written
            // (checked above).
            unsafe { ptr::write_prefix(force, len, v, "force") }
        };
        write(el.force().as_slice())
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
        if tangent.is_null() {
            return Err(Error::null("tangent"));
        }
        out_len("tangent", len, el.tangent_len(), el.kind_name())?;
        let v = el.tangent()?;
        // SAFETY: caller contract of this function; `len` equals the length written
        // (checked above).
        unsafe { ptr::write_prefix(tangent, len, v.as_slice(), "tangent") }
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
        if tangent.is_null() {
            return Err(Error::null("tangent"));
        }
        out_len("tangent", len, el.tangent_len(), el.kind_name())?;
        let v = el.initial_tangent();
        // SAFETY: caller contract; `len == v.len()` checked.
        unsafe { ptr::write_prefix(tangent, len, v.as_slice(), "tangent") }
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
        if el.status != LRB_OK {
            return Err(Error::new(
                LRB_ERR_TRIAL_FAILED,
                format!(
                    "the last set_trial failed ({}); revert or set a successful trial before \
                     committing",
                    crate::status::STATUS_NAMES
                        .iter()
                        .find(|(c, _)| *c == el.status)
                        .map_or("?", |(_, n)| n.to_str().unwrap_or("?"))
                ),
            ));
        }
        match &mut el.kind {
            Kind::Basic(b) => b.commit(),
            Kind::Frame(f) => f.el.commit(),
            Kind::Spatial(s) => s.el.commit(),
        }
        el.clear();
        Ok(())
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
        match &mut el.kind {
            Kind::Basic(b) => b.revert_to_last_commit(),
            Kind::Frame(f) => f.el.revert_to_last_commit(),
            Kind::Spatial(s) => s.el.revert_to_last_commit(),
        }
        el.clear();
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
        match &mut el.kind {
            Kind::Basic(b) => b.revert_to_start(),
            Kind::Frame(f) => f.el.revert_to_start(),
            Kind::Spatial(s) => s.el.revert_to_start(),
        }
        el.clear();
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
            Some(el) => el.status,
        }
    })
}

/// Exports the committed state record (`len` = `lrb_element_state_len`: `LRB_STATE_LEN`,
/// or `LRB_STATE3D_LEN` for a 3-D element) for a checkpoint, parallel transfer or
/// inspection. Allowed on a poisoned element (the committed state is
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
        if state.is_null() {
            return Err(Error::null("state"));
        }
        out_len("state", len, el.state_len(), el.kind_name())?;
        let v = el.committed_record();
        // SAFETY: caller contract of this function; `len` equals the length written.
        unsafe { ptr::write_prefix(state, len, v.as_slice(), "state") }
    })
}

/// Imports a committed state record (restart): validates it (finite, tilt in range),
/// re-solves forces and tangent at the committed deformation and makes it both the
/// committed state and the current trial. Later trials are bit-identical to those of an
/// uninterrupted run. `len` is `lrb_element_state_len` (`LRB_STATE3D_LEN` for a 3-D
/// element). For the 2-D and 3-D elements the nodal displacements are not part of the
/// record: until the next `set_trial` the force and tangent are those of node I fixed
/// and node J displaced by `(-w, u)` (2-D) or `(-w, u_y, u_z)` (3-D) in local axes,
/// without rotations. Clears the sticky status and the poisoning. On error the element
/// is unchanged.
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
        match &mut el.kind {
            Kind::Basic(b) => {
                // SAFETY: caller contract of this function.
                let s = unsafe { read_state(state, len, "state") }?;
                *b = LeadRubberElement::from_committed(b.params().clone(), s)
                    .map_err(|e| Error::step(&e))?;
            }
            Kind::Frame(f) => {
                // SAFETY: caller contract of this function.
                let s = unsafe { read_state(state, len, "state") }?;
                f.el = f.frame.restart(f.el.basic().params().clone(), s)?;
            }
            Kind::Spatial(sp) => {
                // SAFETY: caller contract of this function.
                let s = unsafe { read_state3d(state, len, "state") }?;
                sp.el = sp
                    .frame
                    .restart(sp.el.params().clone(), sp.el.kinematics(), s)?;
            }
        }
        el.clear();
        Ok(())
    })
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

const RESPONSE_NAMES: &[(&str, i32)] = &[
    ("force", LRB_RESPONSE_FORCE),
    ("forces", LRB_RESPONSE_FORCE),
    ("globalForce", LRB_RESPONSE_FORCE),
    ("globalForces", LRB_RESPONSE_FORCE),
    ("basicForce", LRB_RESPONSE_BASIC_FORCE),
    ("basicForces", LRB_RESPONSE_BASIC_FORCE),
    ("basicDeformation", LRB_RESPONSE_BASIC_DEFORMATION),
    ("basicDeformations", LRB_RESPONSE_BASIC_DEFORMATION),
    ("deformation", LRB_RESPONSE_BASIC_DEFORMATION),
    ("localForce", LRB_RESPONSE_LOCAL_FORCE),
    ("localForces", LRB_RESPONSE_LOCAL_FORCE),
    ("tangent", LRB_RESPONSE_TANGENT),
    ("stiffness", LRB_RESPONSE_TANGENT),
    ("state", LRB_RESPONSE_STATE),
    ("committedState", LRB_RESPONSE_COMMITTED_STATE),
    ("z", LRB_RESPONSE_Z),
    ("theta", LRB_RESPONSE_THETA),
    ("P", LRB_RESPONSE_P),
    ("axialForce", LRB_RESPONSE_P),
    ("F", LRB_RESPONSE_F),
    ("shearForce", LRB_RESPONSE_F),
    ("F_L", LRB_RESPONSE_LEAD_FORCE),
    ("leadForce", LRB_RESPONSE_LEAD_FORCE),
    ("s", LRB_RESPONSE_SHEAR_DEFORMATION),
    ("shearDeformation", LRB_RESPONSE_SHEAR_DEFORMATION),
    ("v", LRB_RESPONSE_GEOMETRIC_SHORTENING),
    ("geometricShortening", LRB_RESPONSE_GEOMETRIC_SHORTENING),
    ("lateralStiffness", LRB_RESPONSE_LATERAL_STIFFNESS),
    ("localSolve", LRB_RESPONSE_LOCAL_SOLVE),
];

/// The id of a named response (NUL-terminated, case-sensitive; OpenSees names where they
/// exist): `"force"`/`"globalForce"`, `"basicForce"`, `"basicDeformation"`,
/// `"localForce"`, `"tangent"`, `"state"`, `"committedState"`, `"z"`, `"theta"`, `"P"`,
/// `"F"`, `"leadForce"`, `"shearDeformation"`, `"geometricShortening"`,
/// `"lateralStiffness"`, `"localSolve"` (see the `LRB_RESPONSE_*` constants). Returns -1
/// for an unknown name or NULL (and sets the last error message). Look it up once, then
/// use the id.
///
/// # Safety
/// `name` must be NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_response_id(name: *const c_char) -> i32 {
    guard_value("lrb_response_id", -1, || {
        // SAFETY: caller contract of this function.
        let name = match unsafe { ptr::c_str(name, "name") } {
            Ok(n) => n,
            Err(e) => {
                crate::status::set_last_error(format!("lrb_response_id: {}", e.msg));
                return -1;
            }
        };
        match RESPONSE_NAMES.iter().find(|(n, _)| *n == name) {
            Some((_, id)) => *id,
            None => {
                crate::status::set_last_error(format!(
                    "lrb_response_id: argument `name`: no response called {name:?}"
                ));
                -1
            }
        }
    })
}

fn local_force_unavailable() -> Error {
    Error::new(
        LRB_ERR_INVALID_ARGUMENT,
        "argument `id` = LRB_RESPONSE_LOCAL_FORCE (localForce) is only available for a 2-D \
         or 3-D element",
    )
}

fn response(el: &lrb_element, id: i32) -> Result<Values, Error> {
    let Some(b) = el.planar() else {
        return match &el.kind {
            Kind::Spatial(s) => response_3d(el, &s.el, id),
            _ => unreachable!("planar() is None only for a 3-D element"),
        };
    };
    let trial = b.trial();
    let s = &trial.state;
    let one = |x: f64| Ok(Values::of(&[x]));
    match id {
        LRB_RESPONSE_FORCE => Ok(el.force()),
        LRB_RESPONSE_BASIC_FORCE => Ok(match &el.kind {
            Kind::Basic(_) => Values::of(&basic_forces(trial)),
            Kind::Frame(f) => Values::of(&f.el.basic_forces()),
            Kind::Spatial(_) => unreachable!("a 3-D element is not planar"),
        }),
        LRB_RESPONSE_BASIC_DEFORMATION => Ok(match &el.kind {
            Kind::Basic(_) => Values::of(&[s.u, s.w]),
            Kind::Frame(f) => Values::of(&f.el.basic_deformations()),
            Kind::Spatial(_) => unreachable!("a 3-D element is not planar"),
        }),
        LRB_RESPONSE_LOCAL_FORCE => match &el.kind {
            Kind::Frame(f) => Ok(Values::of(&vec6(&f.el.local_force()))),
            _ => Err(local_force_unavailable()),
        },
        LRB_RESPONSE_TANGENT => el.tangent(),
        LRB_RESPONSE_STATE => Ok(Values::of(&s.to_flat())),
        LRB_RESPONSE_COMMITTED_STATE => Ok(Values::of(&b.committed().to_flat())),
        LRB_RESPONSE_Z => one(s.z),
        LRB_RESPONSE_THETA => one(s.rotation),
        LRB_RESPONSE_P => one(s.axial_force),
        LRB_RESPONSE_F => one(s.shear_force),
        LRB_RESPONSE_LEAD_FORCE => one(s.lead_force),
        LRB_RESPONSE_SHEAR_DEFORMATION => one(s.shear_deformation),
        LRB_RESPONSE_GEOMETRIC_SHORTENING => one(s.geometric_shortening),
        LRB_RESPONSE_LATERAL_STIFFNESS => {
            one(consistent(trial)?.lateral_stiffness_at_constant_axial_load())
        }
        LRB_RESPONSE_LOCAL_SOLVE => Ok(Values::of(&[
            f64::from(trial.report.iterations),
            f64::from(trial.report.substeps),
            trial.report.residual,
        ])),
        other => Err(Error::new(
            LRB_ERR_UNKNOWN_ENUM,
            format!("argument `id` = {other} is not a response id (see lrb_response_id)"),
        )),
    }
}

/// The responses of a 3-D element (the 2-vectors of the planar responses, in local
/// `(y, z)` components).
fn response_3d(el: &lrb_element, e: &Element3d, id: i32) -> Result<Values, Error> {
    use lead_rubber::bearing_equations_3d::idx;
    let trial = e.trial();
    let s: &State3d = &trial.state;
    let pair = |i: usize| Ok(Values::of(&s.unknowns[i..i + 2]));
    match id {
        LRB_RESPONSE_FORCE => Ok(el.force()),
        LRB_RESPONSE_BASIC_FORCE => Ok(Values::of(&e.basic_forces())),
        LRB_RESPONSE_BASIC_DEFORMATION => Ok(Values::of(&e.basic_deformations())),
        LRB_RESPONSE_LOCAL_FORCE => Ok(Values::of(&vec12(&e.local_force()))),
        LRB_RESPONSE_TANGENT => el.tangent(),
        LRB_RESPONSE_STATE => Ok(Values::of(&s.to_flat())),
        LRB_RESPONSE_COMMITTED_STATE => Ok(el.committed_record()),
        LRB_RESPONSE_Z => pair(idx::Z),
        LRB_RESPONSE_THETA => pair(idx::PHI),
        LRB_RESPONSE_P => Ok(Values::of(&[s.axial_force()])),
        LRB_RESPONSE_F => pair(idx::F),
        LRB_RESPONSE_LEAD_FORCE => pair(idx::FL),
        LRB_RESPONSE_SHEAR_DEFORMATION => pair(idx::S),
        LRB_RESPONSE_GEOMETRIC_SHORTENING => Ok(Values::of(&[s.unknowns[idx::V]])),
        LRB_RESPONSE_LATERAL_STIFFNESS => {
            let t = trial.tangent.as_ref().ok_or_else(|| {
                Error::new(
                    LRB_ERR_INVALID_STATE,
                    "internal: a handle trial has no consistent tangent",
                )
            })?;
            Ok(Values::of(
                t.lateral_stiffness_at_constant_axial_load().as_slice(),
            ))
        }
        LRB_RESPONSE_LOCAL_SOLVE => Ok(Values::of(&[
            f64::from(trial.report.iterations),
            f64::from(trial.report.substeps),
            trial.report.residual,
        ])),
        other => Err(Error::new(
            LRB_ERR_UNKNOWN_ENUM,
            format!("argument `id` = {other} is not a response id (see lrb_response_id)"),
        )),
    }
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
        out.write(response(el, id)?.n);
        Ok(())
    })
}

/// Writes response `id` of the current trial into `buf` (`len` doubles, at least
/// `lrb_element_response_len`) and its length to `*written`. Errors:
/// `LRB_ERR_UNKNOWN_ENUM` (id), `LRB_ERR_INVALID_ARGUMENT` (not available for this kind),
/// `LRB_ERR_BAD_LENGTH` (buffer too small; the message gives the size needed).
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
        let v = response(el, id)?;
        // SAFETY: caller contract of this function; the length is checked inside.
        unsafe { ptr::write_prefix(buf, len, v.as_slice(), "buf") }?;
        written.write(v.n);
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
