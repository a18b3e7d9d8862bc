//! The stateless kernel over host-owned state buffers (MGIS `s0`/`s1`, Abaqus `SVARS`,
//! OpenSees `cState`/`tState`): basic level (`u`, `w`), two-node 2-D (6 global DOF) and
//! two-node 3-D (12 global DOF). All three are the core's one element pipeline
//! (`integrate_element`) over a kinematics; the arguments are validated once, here.
//!
//! Committing is copying `state1` over `state0`; reverting is discarding `state1`. The
//! result depends only on `(params, state0, input)`, so a repeated trial is
//! bit-identical whatever the host did in between, and any number of threads may call the
//! kernel at once on disjoint buffers.

use lead_rubber::element::{Basic, Values};
use lead_rubber::{
    Bearing2d, Geometry, Kinematics, NewtonOptions, State, StepError, TangentKind,
    integrate_element,
};

use crate::frame2d::{self, lrb_geometry2d};
use crate::frame3d::{self, lrb_geometry3d};
use crate::layout::{len_macro, read_state};
use crate::params::lrb_params;
use crate::ptr::{self, Out, OutSlice, f64_range, ranges_overlap};
use crate::status::{Error, LRB_ERR_OVERLAP, LRB_ERR_UNKNOWN_ENUM, guard, lrb_status};

/// Which tangent a state determination returns (`int32_t`; MGIS numbering, so 2 and 3
/// are unused). Any other value is rejected with `LRB_ERR_UNKNOWN_ENUM`.
pub type lrb_tangent_kind = i32;
/// No tangent (saves the condensation); the tangent pointer may be NULL and is not written.
pub const LRB_TANGENT_NONE: lrb_tangent_kind = 0;
/// The initial elastic tangent of the virgin, undeformed bearing.
pub const LRB_TANGENT_ELASTIC: lrb_tangent_kind = 1;
/// The consistent tangent of the converged trial (static condensation of the local
/// Newton Jacobian): gives quadratic convergence of the host's Newton iteration.
pub const LRB_TANGENT_CONSISTENT: lrb_tangent_kind = 4;

/// Number of basic trial inputs: `(u, w)` = lateral deformation and vertical
/// shortening, compression positive (mm).
pub const LRB_BASIC_INPUT_LEN: usize = 2;
/// Number of basic forces: `(F, P, M)` = shear force (kN), axial force, compression
/// positive (kN), and the end moment `M2/2` at each plate (kN mm).
pub const LRB_BASIC_FORCE_LEN: usize = 3;
/// Length of the basic tangent: 3x2 column-major, `t[i + 3*j] = d force_i / d input_j`.
pub const LRB_BASIC_TANGENT_LEN: usize = 6;

/// Step report flag: `dF/du` at constant axial load is negative (past the critical
/// point). Only evaluated when the consistent tangent was requested.
pub const LRB_FLAG_PAST_CRITICAL: u32 = 1;
/// Step report flag: the local solve had to sub-step the increment.
pub const LRB_FLAG_SUBSTEPPED: u32 = 2;
/// Step report flag: some vertical springs are cavitated (past the tensile yield).
pub const LRB_FLAG_CAVITATED: u32 = 4;

/// Diagnostics of one state determination; an in/out argument.
///
/// Before the call the host sets `dt_scale` (the first field) to the largest step growth
/// it will accept, e.g. 1.0 ("do not grow") or a large value (Abaqus sets `PNEWDT`
/// large). It must be finite and > 0; the other fields are not read. The element only
/// ever lowers it: on success it comes back as `min(in, 1)` when the local solve had to
/// sub-step, otherwise unchanged; on every failed state determination it comes back
/// below 1 (`min(in, 0.25)` for `LRB_ERR_NO_CONVERGENCE`, `min(in, 0.5)` for
/// `LRB_ERR_TENSION_CAPACITY` and the fatal step errors): cut the step by it when
/// `lrb_status_is_recoverable` says so. Take the minimum over all elements, as Abaqus
/// and MGIS do. The report is written on success and on every failure of the state
/// determination itself, but not when an argument is rejected.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct lrb_step_report {
    /// In: largest step growth the host accepts (> 0). Out: `min(in, suggestion)`.
    pub dt_scale: f64,
    /// Final scaled residual of the local Newton iteration (dimensionless).
    pub residual: f64,
    /// Local Newton iterations spent (all sub-steps and attempts).
    pub local_iterations: u32,
    /// Sub-steps of the increment used by the local solve (1 = none; 0 after a failure
    /// that reports none).
    pub substeps: u32,
    /// `LRB_FLAG_*` bits.
    pub flags: u32,
    /// Reserved, written as 0.
    pub reserved: u32,
}

#[inline(always)]
pub(crate) fn tangent_kind(kind: lrb_tangent_kind) -> Result<TangentKind, Error> {
    match kind {
        LRB_TANGENT_NONE => Ok(TangentKind::None),
        LRB_TANGENT_ELASTIC => Ok(TangentKind::Elastic),
        LRB_TANGENT_CONSISTENT => Ok(TangentKind::Consistent),
        other => Err(Error::new(
            LRB_ERR_UNKNOWN_ENUM,
            format!(
                "argument `tangent_kind` = {other} is not a tangent kind (LRB_TANGENT_NONE = 0, \
                 LRB_TANGENT_ELASTIC = 1, LRB_TANGENT_CONSISTENT = 4; the secant kind 2 is not \
                 provided)"
            ),
        )),
    }
}

/// `dt` is not used by this rate-independent model but is part of the ABI: it must be
/// finite and >= 0.
#[inline(always)]
pub(crate) fn check_dt(dt: f64) -> Result<(), Error> {
    if !dt.is_finite() {
        return Err(Error::non_finite("dt", dt));
    }
    if dt < 0.0 {
        return Err(Error::invalid("dt", format!("= {dt} must be >= 0")));
    }
    Ok(())
}

/// Reads the host's `dt_scale` bound from a report (first field).
///
/// # Safety
/// `report`, if not NULL, must be valid for reading and writing one `lrb_step_report`.
#[inline(always)]
pub(crate) unsafe fn report_arg(
    report: *mut lrb_step_report,
    arg: &str,
) -> Result<(Out<lrb_step_report>, f64), Error> {
    // SAFETY: forwarded contract.
    let out = unsafe { Out::new(report, arg) }?;
    // SAFETY: forwarded contract; `dt_scale` is the first field of the `repr(C)` struct,
    // so it is at offset 0, and it is the only field the host must have set.
    let dt_in = unsafe { ptr::read(report.cast::<f64>(), arg) }?;
    if !dt_in.is_finite() {
        return Err(Error::non_finite(&format!("{arg}->dt_scale"), dt_in));
    }
    if dt_in <= 0.0 {
        return Err(Error::invalid(
            &format!("{arg}->dt_scale"),
            format!("= {dt_in} must be > 0 (the largest step growth accepted)"),
        ));
    }
    Ok((out, dt_in))
}

#[inline(always)]
pub(crate) fn report_ok(r: &lead_rubber::StepReport, dt_in: f64) -> lrb_step_report {
    let mut flags = 0;
    if r.past_critical {
        flags |= LRB_FLAG_PAST_CRITICAL;
    }
    if r.substeps > 1 {
        flags |= LRB_FLAG_SUBSTEPPED;
    }
    if r.regime.yielded_springs != 0 {
        flags |= LRB_FLAG_CAVITATED;
    }
    lrb_step_report {
        dt_scale: if r.substeps > 1 {
            dt_in.min(1.0)
        } else {
            dt_in
        },
        residual: r.residual,
        local_iterations: r.iterations,
        substeps: r.substeps,
        flags,
        reserved: 0,
    }
}

pub(crate) fn report_err(e: &StepError, dt_in: f64) -> lrb_step_report {
    let (iterations, substeps, residual, cut) = match *e {
        StepError::NoConvergence {
            iterations,
            substeps,
            residual,
            ..
        } => (iterations, substeps, residual, 0.25),
        _ => (0, 0, 0.0, 0.5),
    };
    lrb_step_report {
        dt_scale: dt_in.min(cut),
        residual: if residual.is_finite() { residual } else { 0.0 },
        local_iterations: iterations,
        substeps,
        flags: 0,
        reserved: 0,
    }
}

/// The input entries, checked finite (naming the first that is not by index and name).
fn check_finite(v: &[f64], arg: &str, names: &[&str]) -> Result<(), Error> {
    match lead_rubber::error::first_non_finite(v) {
        Some((i, value)) => Err(Error::non_finite(
            &format!("{arg}[{i}] ({})", names[i]),
            value,
        )),
        None => Ok(()),
    }
}

#[cold]
#[inline(never)]
fn state_len_error<G: Geometry>(len: usize) -> Error {
    Error::new(
        crate::status::LRB_ERR_BAD_LENGTH,
        format!(
            "argument `state_len` = {len}, expected {} = {} (the length of `state0` and \
             `state1`)",
            len_macro::<G>(),
            G::STATE_LEN
        ),
    )
}

#[cold]
#[inline(never)]
fn overlap_error() -> Error {
    Error::new(
        LRB_ERR_OVERLAP,
        "arguments `state0` and `state1` overlap (use the `_in_place` variant for a single \
         state buffer)",
    )
}

/// Validated host state pointers: `state0` read (copied), `state1` checked for writing.
///
/// # Safety
/// `state0` must be valid for reading, `state1` for writing, `len` doubles each.
#[inline(always)]
unsafe fn state_pair<G: Geometry>(
    state0: *const f64,
    state1: *mut f64,
    len: usize,
) -> Result<(State<G>, OutSlice), Error> {
    if state0.is_null() {
        return Err(Error::null("state0"));
    }
    if state1.is_null() {
        return Err(Error::null("state1"));
    }
    if len != G::STATE_LEN {
        return Err(state_len_error::<G>(len));
    }
    // SAFETY: forwarded contract.
    let s1 = unsafe { OutSlice::new(state1, len, "state1") }?;
    if ranges_overlap(f64_range(state0, len), s1.range()) {
        return Err(overlap_error());
    }
    // SAFETY: forwarded contract; checked not to overlap `state1`, which is only written
    // after this copy.
    let s0 = unsafe { read_state::<G>(state0, len, "state0") }?;
    Ok((s0, s1))
}

/// A single state buffer: read now (copied), written at the end on success.
///
/// # Safety
/// `state` must be valid for reading and writing `len` doubles.
#[inline(always)]
unsafe fn state_in_place<G: Geometry>(
    state: *mut f64,
    len: usize,
) -> Result<(State<G>, OutSlice), Error> {
    // SAFETY: forwarded contract (read now, copied).
    let s0 = unsafe { read_state::<G>(state, len, "state") }?;
    // SAFETY: forwarded contract (written at the end).
    let out = unsafe { OutSlice::new(state, len, "state") }?;
    Ok((s0, out))
}

/// Argument names of a kernel flavour (for messages): the input, the force and the
/// tangent.
struct Names {
    input: &'static str,
    force: &'static str,
    tangent: &'static str,
}

const BASIC: Names = Names {
    input: "deformation",
    force: "force",
    tangent: "tangent",
};
const NODAL: Names = Names {
    input: "displacement",
    force: "force",
    tangent: "stiffness",
};

/// Where a kernel call reads its committed record and writes its trial record.
#[derive(Clone, Copy)]
enum Records {
    /// `state0` read, `state1` written (they must not overlap).
    Pair(*const f64, *mut f64),
    /// One buffer: committed on entry, trial on success, unchanged on failure.
    InPlace(*mut f64),
}

impl Records {
    /// The committed record, read and checked, and the output for the trial record.
    ///
    /// # Safety
    /// The buffers must be valid for `len` doubles (reading `state0`/`state`, writing
    /// `state1`/`state`).
    #[inline(always)]
    unsafe fn open<G: Geometry>(self, len: usize) -> Result<(State<G>, OutSlice), Error> {
        match self {
            // SAFETY: forwarded contract.
            Records::Pair(s0, s1) => unsafe { state_pair(s0, s1, len) },
            // SAFETY: forwarded contract.
            Records::InPlace(s) => unsafe { state_in_place(s, len) },
        }
    }
}

/// The raw arguments of a kernel call after the parameters, geometry and records.
#[derive(Clone, Copy)]
struct Raw {
    input: *const f64,
    dt: f64,
    kind: lrb_tangent_kind,
    force: *mut f64,
    tangent: *mut f64,
    report: *mut lrb_step_report,
}

/// The validated arguments of one kernel call.
struct Call<K: Kinematics> {
    input: K::Input,
    kind: TangentKind,
    force: OutSlice,
    tangent: Option<OutSlice>,
    report: Out<lrb_step_report>,
    dt_scale: f64,
}

/// Validates the input, tangent kind, outputs, report and `dt` of a kernel call (in
/// this order, so the first bad argument is the one reported).
///
/// # Safety
/// The pointer contracts of the `lrb_integrate*` functions: `input` readable for the
/// kinematics' input length, `force` and (unless the kind is NONE) `tangent` writable
/// for the force and tangent lengths, `report` readable and writable.
#[inline(always)]
unsafe fn call_args<K: Kinematics>(names: &Names, raw: Raw) -> Result<Call<K>, Error> {
    let mut d = K::Input::zeros();
    // SAFETY: forwarded contract.
    unsafe { ptr::read_into(raw.input, d.values_mut(), names.input) }?;
    let kind = tangent_kind(raw.kind)?;
    // SAFETY: forwarded contract.
    let force = unsafe { OutSlice::new(raw.force, K::Force::LEN, names.force) }?;
    let tangent = match kind {
        TangentKind::None => None,
        // SAFETY: forwarded contract (the tangent length unless the kind is NONE).
        _ => Some(unsafe { OutSlice::new(raw.tangent, K::Stiffness::LEN, names.tangent) }?),
    };
    // SAFETY: forwarded contract.
    let (report, dt_scale) = unsafe { report_arg(raw.report, "report") }?;
    check_dt(raw.dt)?;
    check_finite(d.values(), names.input, K::INPUT_NAMES)?;
    Ok(Call {
        input: d,
        kind,
        force,
        tangent,
        report,
        dt_scale,
    })
}

/// Runs a validated call through the core's element pipeline; `state1` receives the
/// trial record on success.
#[inline(always)]
fn run<K: Kinematics>(
    p: &lrb_params,
    kin: &K,
    s0: &State<K::Geometry>,
    call: Call<K>,
    state1: OutSlice,
) -> Result<(), Error> {
    let opts = NewtonOptions::default();
    match integrate_element(kin, &p.params, s0, &call.input, call.kind, &opts) {
        Ok(s) => {
            state1.write(s.step.state.as_flat());
            call.force.write(s.force.values());
            if let (Some(out), Some(k)) = (call.tangent, s.stiffness) {
                out.write(k.values());
            }
            call.report.write(report_ok(&s.step.report, call.dt_scale));
            Ok(())
        }
        Err(e) => {
            call.report.write(report_err(&e, call.dt_scale));
            Err(Error::step(&e))
        }
    }
}

/// The basic 2-D kinematics (the bearing's own deformations and forces).
const BASIC_2D: Basic<Bearing2d> = Basic::new();

/// The body of a basic kernel call.
///
/// # Safety
/// The pointer contracts of `lrb_integrate` (`records` for `state_len` doubles).
#[inline(always)]
unsafe fn basic_call(
    func: &'static str,
    params: *const lrb_params,
    records: Records,
    state_len: usize,
    raw: Raw,
) -> lrb_status {
    guard(func, || {
        // SAFETY: forwarded contract.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: forwarded contract.
        let (s0, s1) = unsafe { records.open::<Bearing2d>(state_len) }?;
        // SAFETY: forwarded contract.
        let call = unsafe { call_args(&BASIC, raw) }?;
        run(p, &BASIC_2D, &s0, call, s1)
    })
}

/// The body of a two-node kernel call: the geometry is read with the other pointers and
/// validated last (after every other argument), into the kinematics `kinematics` makes.
///
/// # Safety
/// The pointer contracts of `lrb_integrate_2d` / `_3d`.
#[inline(always)]
unsafe fn nodal_call<K: Kinematics, G: Copy>(
    func: &'static str,
    params: *const lrb_params,
    geometry: *const G,
    records: Records,
    state_len: usize,
    raw: Raw,
    kinematics: fn(&lead_rubber::BearingParams, &G, &str) -> Result<K, Error>,
) -> lrb_status {
    guard(func, || {
        // SAFETY: forwarded contract.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: forwarded contract.
        let (s0, s1) = unsafe { records.open::<K::Geometry>(state_len) }?;
        // SAFETY: forwarded contract.
        let geo = unsafe { ptr::read(geometry, "geometry") }?;
        // SAFETY: forwarded contract.
        let call = unsafe { call_args(&NODAL, raw) }?;
        let kin = kinematics(&p.params, &geo, "geometry")?;
        run(p, &kin, &s0, call, s1)
    })
}

/// The body of an initial-tangent call: `tangent` receives `len` doubles.
///
/// # Safety
/// `params` a live handle; `tangent` writable for `len` doubles.
unsafe fn initial_call<K: Kinematics>(
    func: &'static str,
    params: *const lrb_params,
    tangent: *mut f64,
    arg: &str,
    kinematics: impl FnOnce(&lead_rubber::BearingParams) -> Result<K, Error>,
) -> lrb_status {
    guard(func, || {
        // SAFETY: forwarded contract.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: forwarded contract.
        let out = unsafe { OutSlice::new(tangent, K::Stiffness::LEN, arg) }?;
        let kin = kinematics(&p.params)?;
        let k = lead_rubber::element::initial_stiffness(&kin, &p.params)
            .map_err(|e| Error::step(&e))?;
        out.write(k.values());
        Ok(())
    })
}

/// Basic-level state determination: solves the trial deformation `deformation[2]` =
/// `(u, w)` (mm) from the committed record `state0` and writes the trial record to
/// `state1`, the forces `force[3]` = `(F, P, M)` (kN, kN, kN mm) and, unless
/// `tangent_kind` is `LRB_TANGENT_NONE`, the tangent `tangent[6]`, 3x2 column-major:
/// `tangent[i + 3*j] = d force_i / d deformation_j`, i.e.
/// `{dF/du, dP/du, dM/du, dF/dw, dP/dw, dM/dw}` (kN/mm, kN). `dt` (s) is not used by this
/// rate-independent model but must be finite and >= 0. `report` is in/out (see
/// `lrb_step_report`).
///
/// `state0` and `state1` hold `state_len` = `LRB_STATE_LEN` doubles each and must not
/// overlap (`LRB_ERR_OVERLAP`; use `lrb_integrate_in_place` for one buffer). Nothing
/// is written unless the call succeeds (the report excepted): `state0` is never
/// modified, so after a failure the host simply retries from it with a smaller step.
/// Never allocates on success, never prints, reads no global state; thread-safe on
/// disjoint buffers.
///
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_BAD_LENGTH` (`state_len`), `LRB_ERR_OVERLAP`,
/// `LRB_ERR_NON_FINITE` (deformation, `dt`, `dt_scale` or `state0` entry),
/// `LRB_ERR_UNKNOWN_ENUM` (`tangent_kind`), `LRB_ERR_INVALID_ARGUMENT` (`dt < 0`,
/// `dt_scale <= 0`, misaligned pointer), `LRB_ERR_INVALID_STATE` (`state0`), and the
/// step failures `LRB_ERR_NO_CONVERGENCE`, `LRB_ERR_TENSION_CAPACITY` (recoverable).
///
/// # Safety
/// `params` must be a live parameter handle; `state0` readable and `state1` writable for
/// `state_len` doubles; `deformation` readable for 2 doubles; `force` writable for 3;
/// `tangent` writable for 6 (may be NULL when the kind is NONE); `report` readable and
/// writable for one `lrb_step_report`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_integrate(
    params: *const lrb_params,
    state0: *const f64,
    state1: *mut f64,
    state_len: usize,
    deformation: *const f64,
    dt: f64,
    tangent_kind: lrb_tangent_kind,
    force: *mut f64,
    tangent: *mut f64,
    report: *mut lrb_step_report,
) -> lrb_status {
    let raw = Raw {
        input: deformation,
        dt,
        kind: tangent_kind,
        force,
        tangent,
        report,
    };
    // SAFETY: caller contract of this function.
    unsafe {
        basic_call(
            "lrb_integrate",
            params,
            Records::Pair(state0, state1),
            state_len,
            raw,
        )
    }
}

/// `lrb_integrate` for hosts that keep one state array (Abaqus `SVARS`): `state` holds
/// the committed record on entry and the trial record on successful return; on failure
/// it is unchanged.
///
/// # Safety
/// As `lrb_integrate`, with `state` readable and writable for `state_len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_integrate_in_place(
    params: *const lrb_params,
    state: *mut f64,
    state_len: usize,
    deformation: *const f64,
    dt: f64,
    tangent_kind: lrb_tangent_kind,
    force: *mut f64,
    tangent: *mut f64,
    report: *mut lrb_step_report,
) -> lrb_status {
    let raw = Raw {
        input: deformation,
        dt,
        kind: tangent_kind,
        force,
        tangent,
        report,
    };
    // SAFETY: caller contract of this function.
    unsafe {
        basic_call(
            "lrb_integrate_in_place",
            params,
            Records::InPlace(state),
            state_len,
            raw,
        )
    }
}

/// The initial (elastic) basic tangent of the virgin bearing, `tangent[6]`, same layout
/// as `lrb_integrate`.
///
/// # Safety
/// `params` must be a live parameter handle; `tangent` writable for 6 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_initial_tangent(
    params: *const lrb_params,
    tangent: *mut f64,
) -> lrb_status {
    // SAFETY: caller contract of this function.
    unsafe {
        initial_call("lrb_initial_tangent", params, tangent, "tangent", |_| {
            Ok(BASIC_2D)
        })
    }
}

/// Two-node 2-D state determination (6 DOF, global coordinates): solves the trial
/// nodal displacements `displacement[6]` = `(ux_I, uy_I, rz_I, ux_J, uy_J, rz_J)` (mm,
/// rad) of the element described by `geometry` from the committed bearing record
/// `state0`, and writes the trial record to `state1`, the global resisting force
/// `force[6]` (kN, kN mm) and, unless the kind is NONE, the global stiffness
/// `stiffness[36]`, 6x6 column-major: `stiffness[i + 6*j] = d force_i / d displacement_j`.
/// `LRB_TANGENT_ELASTIC` gives the initial stiffness (virgin bearing, zero displacement).
/// The state record, `dt`, the report and the errors are those of `lrb_integrate`; a
/// bad geometry gives `LRB_ERR_INVALID_ARGUMENT` or `LRB_ERR_NON_FINITE` naming the field.
///
/// # Safety
/// `params` a live handle; `geometry` readable; `state0` readable and `state1` writable
/// for `state_len` doubles; `displacement` readable for 6 doubles; `force` writable for 6;
/// `stiffness` writable for 36 (may be NULL when the kind is NONE); `report` readable and
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_integrate_2d(
    params: *const lrb_params,
    geometry: *const lrb_geometry2d,
    state0: *const f64,
    state1: *mut f64,
    state_len: usize,
    displacement: *const f64,
    dt: f64,
    tangent_kind: lrb_tangent_kind,
    force: *mut f64,
    stiffness: *mut f64,
    report: *mut lrb_step_report,
) -> lrb_status {
    let raw = Raw {
        input: displacement,
        dt,
        kind: tangent_kind,
        force,
        tangent: stiffness,
        report,
    };
    let records = Records::Pair(state0, state1);
    // SAFETY: caller contract of this function.
    unsafe {
        nodal_call(
            "lrb_integrate_2d",
            params,
            geometry,
            records,
            state_len,
            raw,
            frame2d::kinematics,
        )
    }
}

/// `lrb_integrate_2d` with a single state array (committed on entry, trial on success,
/// unchanged on failure).
///
/// # Safety
/// As `lrb_integrate_2d`, with `state` readable and writable for `state_len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_integrate_2d_in_place(
    params: *const lrb_params,
    geometry: *const lrb_geometry2d,
    state: *mut f64,
    state_len: usize,
    displacement: *const f64,
    dt: f64,
    tangent_kind: lrb_tangent_kind,
    force: *mut f64,
    stiffness: *mut f64,
    report: *mut lrb_step_report,
) -> lrb_status {
    let raw = Raw {
        input: displacement,
        dt,
        kind: tangent_kind,
        force,
        tangent: stiffness,
        report,
    };
    let records = Records::InPlace(state);
    // SAFETY: caller contract of this function.
    unsafe {
        nodal_call(
            "lrb_integrate_2d_in_place",
            params,
            geometry,
            records,
            state_len,
            raw,
            frame2d::kinematics,
        )
    }
}

/// The initial (elastic) global stiffness `stiffness[36]` of a two-node 2-D element
/// (virgin bearing, zero displacements), column-major.
///
/// # Safety
/// `params` a live handle; `geometry` readable; `stiffness` writable for 36 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_initial_tangent_2d(
    params: *const lrb_params,
    geometry: *const lrb_geometry2d,
    stiffness: *mut f64,
) -> lrb_status {
    let kinematics = |p: &lead_rubber::BearingParams| {
        // SAFETY: caller contract of this function.
        let geo = unsafe { ptr::read(geometry, "geometry") }?;
        frame2d::kinematics(p, &geo, "geometry")
    };
    let func = "lrb_initial_tangent_2d";
    // SAFETY: caller contract of this function.
    unsafe { initial_call(func, params, stiffness, "stiffness", kinematics) }
}

/// Two-node 3-D state determination (12 DOF, global coordinates): solves the trial nodal
/// displacements `displacement[12]` = `(ux, uy, uz, rx, ry, rz)` of node I then node J
/// (mm, rad) of the element described by `geometry` from the committed 3-D bearing
/// record `state0` (`state_len` = `LRB_STATE3D_LEN`), and writes the trial record to
/// `state1`, the global resisting force `force[12]` (kN, kN mm) and, unless the kind is
/// NONE, the global stiffness `stiffness[144]`, 12x12 column-major:
/// `stiffness[i + 12*j] = d force_i / d displacement_j`. `LRB_TANGENT_ELASTIC` gives the
/// initial stiffness (virgin bearing, zero displacement). `dt`, the report, the
/// overlap rule, the thread safety and the errors are those of `lrb_integrate_2d`.
///
/// # Safety
/// `params` a live handle; `geometry` readable; `state0` readable and `state1` writable
/// for `state_len` doubles; `displacement` readable for 12 doubles; `force` writable for
/// 12; `stiffness` writable for 144 (may be NULL when the kind is NONE); `report`
/// readable and writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_integrate_3d(
    params: *const lrb_params,
    geometry: *const lrb_geometry3d,
    state0: *const f64,
    state1: *mut f64,
    state_len: usize,
    displacement: *const f64,
    dt: f64,
    tangent_kind: lrb_tangent_kind,
    force: *mut f64,
    stiffness: *mut f64,
    report: *mut lrb_step_report,
) -> lrb_status {
    let raw = Raw {
        input: displacement,
        dt,
        kind: tangent_kind,
        force,
        tangent: stiffness,
        report,
    };
    let records = Records::Pair(state0, state1);
    // SAFETY: caller contract of this function.
    unsafe {
        nodal_call(
            "lrb_integrate_3d",
            params,
            geometry,
            records,
            state_len,
            raw,
            frame3d::kinematics,
        )
    }
}

/// `lrb_integrate_3d` with a single state array (committed on entry, trial on success,
/// unchanged on failure).
///
/// # Safety
/// As `lrb_integrate_3d`, with `state` readable and writable for `state_len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_integrate_3d_in_place(
    params: *const lrb_params,
    geometry: *const lrb_geometry3d,
    state: *mut f64,
    state_len: usize,
    displacement: *const f64,
    dt: f64,
    tangent_kind: lrb_tangent_kind,
    force: *mut f64,
    stiffness: *mut f64,
    report: *mut lrb_step_report,
) -> lrb_status {
    let raw = Raw {
        input: displacement,
        dt,
        kind: tangent_kind,
        force,
        tangent: stiffness,
        report,
    };
    let records = Records::InPlace(state);
    // SAFETY: caller contract of this function.
    unsafe {
        nodal_call(
            "lrb_integrate_3d_in_place",
            params,
            geometry,
            records,
            state_len,
            raw,
            frame3d::kinematics,
        )
    }
}

/// The initial (elastic) global stiffness `stiffness[144]` of a two-node 3-D element
/// (virgin bearing, zero displacements), column-major.
///
/// # Safety
/// `params` a live handle; `geometry` readable; `stiffness` writable for 144 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_initial_tangent_3d(
    params: *const lrb_params,
    geometry: *const lrb_geometry3d,
    stiffness: *mut f64,
) -> lrb_status {
    let kinematics = |p: &lead_rubber::BearingParams| {
        // SAFETY: caller contract of this function.
        let geo = unsafe { ptr::read(geometry, "geometry") }?;
        frame3d::kinematics(p, &geo, "geometry")
    };
    let func = "lrb_initial_tangent_3d";
    // SAFETY: caller contract of this function.
    unsafe { initial_call(func, params, stiffness, "stiffness", kinematics) }
}
