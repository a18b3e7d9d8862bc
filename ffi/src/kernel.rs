//! The stateless kernel over host-owned state buffers (MGIS `s0`/`s1`, Abaqus `SVARS`,
//! OpenSees `cState`/`tState`): basic level (`u`, `w`) and two-node 2-D (6 global DOF).
//!
//! Committing is copying `state1` over `state0`; reverting is discarding `state1`. The
//! result depends only on `(params, state0, input)`, so a repeated trial is
//! bit-identical whatever the host did in between, and any number of threads may call the
//! kernel at once on disjoint buffers.

use lead_rubber::{Input, State, Step, StepError, TangentKind, integrate};

use crate::frame2d::{Frame2d, Vector6, lrb_geometry2d};
use crate::layout::{LRB_STATE_LEN, read_state};
use crate::params::lrb_params;
use crate::ptr::{self, Out, f64_range, ranges_overlap};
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
/// Nodal DOFs of the two-node 2-D element: `(ux_I, uy_I, rz_I, ux_J, uy_J, rz_J)`
/// (mm, rad), global coordinates.
pub const LRB_FRAME2D_DOF: usize = 6;
/// Length of the 2-D stiffness: 6x6 column-major, `k[i + 6*j] = d force_i / d u_j`.
pub const LRB_FRAME2D_TANGENT_LEN: usize = 36;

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

#[inline(always)]
fn check_finite<const N: usize>(v: &[f64; N], arg: &str, names: &[&str]) -> Result<(), Error> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(Error::non_finite(
            &format!("{arg}[{i}] ({})", names[i]),
            v[i],
        )),
        None => Ok(()),
    }
}

const BASIC_INPUT_NAMES: [&str; 2] = ["u", "w"];
const NODAL_NAMES: [&str; 6] = ["ux_I", "uy_I", "rz_I", "ux_J", "uy_J", "rz_J"];

/// The basic forces `(F, P, M)`.
#[inline(always)]
pub(crate) fn basic_forces(step: &Step) -> [f64; 3] {
    [step.forces.shear, step.forces.axial, step.forces.moment]
}

/// The basic tangent, 3x2 column-major.
#[inline(always)]
pub(crate) fn basic_tangent(t: &lead_rubber::Tangent) -> [f64; 6] {
    [
        t.k[(0, 0)],
        t.k[(1, 0)],
        t.moment[0],
        t.k[(0, 1)],
        t.k[(1, 1)],
        t.moment[1],
    ]
}

pub(crate) fn vec6(v: &Vector6) -> [f64; 6] {
    let mut a = [0.0; 6];
    a.copy_from_slice(v.as_slice());
    a
}

pub(crate) fn mat6(m: &crate::frame2d::Matrix6) -> [f64; 36] {
    let mut a = [0.0; 36];
    a.copy_from_slice(m.as_slice());
    a
}

#[cold]
#[inline(never)]
fn state_len_error(len: usize) -> Error {
    Error::new(
        crate::status::LRB_ERR_BAD_LENGTH,
        format!(
            "argument `state_len` = {len}, expected LRB_STATE_LEN = {LRB_STATE_LEN} (the \
             length of `state0` and `state1`)"
        ),
    )
}

#[cold]
#[inline(never)]
fn overlap_error() -> Error {
    Error::new(
        LRB_ERR_OVERLAP,
        "arguments `state0` and `state1` overlap (use lrb_integrate_in_place for a single \
         state buffer)",
    )
}

/// Validated host state pointers: `state0` read (copied), `state1` checked for writing.
///
/// # Safety
/// `state0` must be valid for reading, `state1` for writing, `len` doubles each.
#[inline(always)]
unsafe fn state_pair(
    state0: *const f64,
    state1: *mut f64,
    len: usize,
) -> Result<(State, Out<[f64; LRB_STATE_LEN]>), Error> {
    if state0.is_null() {
        return Err(Error::null("state0"));
    }
    if state1.is_null() {
        return Err(Error::null("state1"));
    }
    if len != LRB_STATE_LEN {
        return Err(state_len_error(len));
    }
    // SAFETY: forwarded contract.
    let s1 = unsafe { Out::<[f64; LRB_STATE_LEN]>::array(state1, len, "state1") }?;
    if ranges_overlap(f64_range(state0, len), s1.range()) {
        return Err(overlap_error());
    }
    // SAFETY: forwarded contract; checked not to overlap `state1`, which is only written
    // after this copy.
    let s0 = unsafe { read_state(state0, len, "state0") }?;
    Ok((s0, s1))
}

/// The arguments of a basic state determination after validation.
struct BasicCall {
    input: Input,
    kind: TangentKind,
    force: Out<[f64; 3]>,
    tangent: Option<Out<[f64; 6]>>,
    report: Out<lrb_step_report>,
    dt_scale: f64,
}

/// # Safety
/// The pointer contracts of `lrb_integrate`.
#[inline(always)]
unsafe fn basic_args(
    deformation: *const f64,
    dt: f64,
    kind: lrb_tangent_kind,
    force: *mut f64,
    tangent: *mut f64,
    report: *mut lrb_step_report,
) -> Result<BasicCall, Error> {
    // SAFETY: forwarded contract (2 doubles).
    let d = unsafe { ptr::read_fixed::<LRB_BASIC_INPUT_LEN>(deformation, "deformation") }?;
    let kind = tangent_kind(kind)?;
    // SAFETY: forwarded contract (3 doubles).
    let force = unsafe { Out::<[f64; 3]>::fixed(force, "force") }?;
    let tangent = match kind {
        TangentKind::None => None,
        // SAFETY: forwarded contract (6 doubles unless the kind is NONE).
        _ => Some(unsafe { Out::<[f64; 6]>::fixed(tangent, "tangent") }?),
    };
    // SAFETY: forwarded contract.
    let (report, dt_scale) = unsafe { report_arg(report, "report") }?;
    check_dt(dt)?;
    check_finite(&d, "deformation", &BASIC_INPUT_NAMES)?;
    Ok(BasicCall {
        input: Input { u: d[0], w: d[1] },
        kind,
        force,
        tangent,
        report,
        dt_scale,
    })
}

/// Runs a validated basic call; `write_state` stores the trial state on success.
#[inline(always)]
fn basic_run(
    p: &lrb_params,
    s0: &State,
    call: BasicCall,
    write_state: impl FnOnce([f64; LRB_STATE_LEN]),
) -> Result<(), Error> {
    let result = integrate(&p.params, s0, &call.input, call.kind);
    match &result {
        Ok(step) => {
            write_state(step.state.to_flat());
            call.force.write(basic_forces(step));
            if let (Some(out), Some(t)) = (call.tangent, step.tangent.as_ref()) {
                out.write(basic_tangent(t));
            }
            call.report.write(report_ok(&step.report, call.dt_scale));
            Ok(())
        }
        Err(e) => {
            call.report.write(report_err(e, call.dt_scale));
            Err(Error::step(e))
        }
    }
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
    guard("lrb_integrate", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function.
        let (s0, s1) = unsafe { state_pair(state0, state1, state_len) }?;
        // SAFETY: caller contract of this function.
        let call = unsafe { basic_args(deformation, dt, tangent_kind, force, tangent, report) }?;
        basic_run(p, &s0, call, |s| s1.write(s))
    })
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
    guard("lrb_integrate_in_place", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function (read now, copied).
        let s0 = unsafe { read_state(state, state_len, "state") }?;
        // SAFETY: caller contract of this function (written at the end).
        let out = unsafe { Out::<[f64; LRB_STATE_LEN]>::array(state, state_len, "state") }?;
        // SAFETY: caller contract of this function.
        let call = unsafe { basic_args(deformation, dt, tangent_kind, force, tangent, report) }?;
        basic_run(p, &s0, call, |s| out.write(s))
    })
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
    guard("lrb_initial_tangent", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::<[f64; 6]>::fixed(tangent, "tangent") }?;
        out.write(basic_tangent(p.params.initial_tangent()));
        Ok(())
    })
}

/// The arguments of a 2-D state determination after validation.
struct FrameCall {
    frame: Frame2d,
    ug: [f64; 6],
    kind: TangentKind,
    force: Out<[f64; 6]>,
    stiffness: Option<Out<[f64; 36]>>,
    report: Out<lrb_step_report>,
    dt_scale: f64,
}

/// # Safety
/// The pointer contracts of `lrb_integrate_2d`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn frame_args(
    p: &lrb_params,
    geometry: *const lrb_geometry2d,
    displacement: *const f64,
    dt: f64,
    kind: lrb_tangent_kind,
    force: *mut f64,
    stiffness: *mut f64,
    report: *mut lrb_step_report,
) -> Result<FrameCall, Error> {
    // SAFETY: forwarded contract.
    let geo = unsafe { ptr::read(geometry, "geometry") }?;
    // SAFETY: forwarded contract (6 doubles).
    let ug = unsafe { ptr::read_fixed::<LRB_FRAME2D_DOF>(displacement, "displacement") }?;
    let kind = tangent_kind(kind)?;
    // SAFETY: forwarded contract (6 doubles).
    let force = unsafe { Out::<[f64; 6]>::fixed(force, "force") }?;
    let stiffness = match kind {
        TangentKind::None => None,
        // SAFETY: forwarded contract (36 doubles unless the kind is NONE).
        _ => Some(unsafe { Out::<[f64; 36]>::fixed(stiffness, "stiffness") }?),
    };
    // SAFETY: forwarded contract.
    let (report, dt_scale) = unsafe { report_arg(report, "report") }?;
    check_dt(dt)?;
    check_finite(&ug, "displacement", &NODAL_NAMES)?;
    let frame = Frame2d::new(&p.params, &geo, "geometry")?;
    Ok(FrameCall {
        frame,
        ug,
        kind,
        force,
        stiffness,
        report,
        dt_scale,
    })
}

#[inline(always)]
fn frame_run(
    p: &lrb_params,
    s0: &State,
    call: FrameCall,
    write_state: impl FnOnce([f64; LRB_STATE_LEN]),
) -> Result<(), Error> {
    let fr = &call.frame;
    let (ul, u, w) = fr.trial_input(&call.ug);
    let basic_kind = match call.kind {
        TangentKind::Consistent => TangentKind::Consistent,
        _ => TangentKind::None,
    };
    match integrate(&p.params, s0, &Input { u, w }, basic_kind) {
        Ok(step) => {
            let (f, ax) = (step.forces.shear, step.forces.axial);
            let (fl, k) = match (&call.kind, step.tangent.as_ref()) {
                (TangentKind::Consistent, Some(t)) => {
                    let (fl, kl) = fr.local_response(&ul, f, ax, &t.k);
                    (fl, Some(fr.global_stiffness(&kl)))
                }
                (TangentKind::Elastic, _) => (
                    fr.local_force(&ul, f, ax),
                    Some(fr.initial_stiffness(&p.params)),
                ),
                _ => (fr.local_force(&ul, f, ax), None),
            };
            write_state(step.state.to_flat());
            call.force.write(vec6(&fr.global_force(&fl)));
            if let (Some(out), Some(k)) = (call.stiffness, k) {
                out.write(mat6(&k));
            }
            call.report.write(report_ok(&step.report, call.dt_scale));
            Ok(())
        }
        Err(e) => {
            call.report.write(report_err(&e, call.dt_scale));
            Err(Error::step(&e))
        }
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
    guard("lrb_integrate_2d", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function.
        let (s0, s1) = unsafe { state_pair(state0, state1, state_len) }?;
        // SAFETY: caller contract of this function.
        let call = unsafe {
            frame_args(
                p,
                geometry,
                displacement,
                dt,
                tangent_kind,
                force,
                stiffness,
                report,
            )
        }?;
        frame_run(p, &s0, call, |s| s1.write(s))
    })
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
    guard("lrb_integrate_2d_in_place", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function (read now, copied).
        let s0 = unsafe { read_state(state, state_len, "state") }?;
        // SAFETY: caller contract of this function (written at the end).
        let out = unsafe { Out::<[f64; LRB_STATE_LEN]>::array(state, state_len, "state") }?;
        // SAFETY: caller contract of this function.
        let call = unsafe {
            frame_args(
                p,
                geometry,
                displacement,
                dt,
                tangent_kind,
                force,
                stiffness,
                report,
            )
        }?;
        frame_run(p, &s0, call, |s| out.write(s))
    })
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
    guard("lrb_initial_tangent_2d", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(params, "params") }?;
        // SAFETY: caller contract of this function.
        let geo = unsafe { ptr::read(geometry, "geometry") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::<[f64; 36]>::fixed(stiffness, "stiffness") }?;
        let fr = Frame2d::new(&p.params, &geo, "geometry")?;
        out.write(mat6(&fr.initial_stiffness(&p.params)));
        Ok(())
    })
}
