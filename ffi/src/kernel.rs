//! The stateless kernel over host-owned state buffers (MGIS `s0`/`s1`, Abaqus `SVARS`,
//! OpenSees `cState`/`tState`): basic level (`u`, `w`), two-node 2-D (6 global DOF) and
//! two-node 3-D (12 global DOF). All three are the core's one element pipeline on raw
//! records (`integrate_element_into` / `integrate_element_in_place`) over a kinematics;
//! the arguments are validated once, here, and the records are read and written in
//! place in host memory, so a successful call allocates nothing.
//!
//! Committing is copying `state1` over `state0`; reverting is discarding `state1`. The
//! result depends only on `(params, state0, input)`, so a repeated trial is
//! bit-identical whatever the host did in between, and any number of threads may call the
//! kernel at once on disjoint buffers.

use lead_rubber::element::{Basic, Values};
use lead_rubber::{
    Bearing2d, Geometry, Kinematics, NewtonOptions, State, StepError, TangentKind,
    integrate_element_in_place, integrate_element_into,
};

use crate::frame2d::{self, lrb_geometry2d};
use crate::frame3d::{self, lrb_geometry3d};
use crate::layout::{Record, length_error, record_fault};
use crate::params::lrb_params;
use crate::ptr::{self, Out, OutSlice, f64_range, ranges_overlap};
use crate::status::{
    Error, LRB_ERR_NO_CONVERGENCE, LRB_ERR_OVERLAP, LRB_ERR_UNKNOWN_ENUM, guard, lrb_status,
    step_code,
};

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

/// Limit state bit of `lrb_step_report.limits`: the bearing carries tension (`P < 0`),
/// e.g. uplift of the superstructure.
pub const LRB_LIMIT_TENSION: u32 = 1;
/// Limit state bit: some vertical spring is past its cavitation strain.
pub const LRB_LIMIT_CAVITATION: u32 = 2;
/// Limit state bit: past the critical point (the lateral stiffness at constant axial
/// load is negative; along the displacement in 3-D).
pub const LRB_LIMIT_PAST_CRITICAL: u32 = 4;
/// Limit state bit: the rubber shear strain `|u|/Tr` is at or beyond the parameters'
/// `limits.rupture_shear_strain`.
pub const LRB_LIMIT_SHEAR_RUPTURE: u32 = 8;
/// Limit state bit: the lateral displacement `|u|` is at or beyond the parameters'
/// `limits.displacement_capacity` (never set without one).
pub const LRB_LIMIT_DISPLACEMENT_CAPACITY: u32 = 16;
/// Limit state bit: the largest tensile strain any spring has reached is at or beyond
/// the parameters' `limits.tensile_rupture_strain`.
pub const LRB_LIMIT_TENSILE_RUPTURE: u32 = 32;

/// The `LRB_LIMIT_*` bits and the core's limit states they stand for.
const LIMIT_BITS: [(u32, lead_rubber::LimitState); 6] = {
    use lead_rubber::LimitState as L;
    [
        (LRB_LIMIT_TENSION, L::Tension),
        (LRB_LIMIT_CAVITATION, L::Cavitation),
        (LRB_LIMIT_PAST_CRITICAL, L::PastCritical),
        (LRB_LIMIT_SHEAR_RUPTURE, L::ShearRupture),
        (LRB_LIMIT_DISPLACEMENT_CAPACITY, L::DisplacementCapacity),
        (LRB_LIMIT_TENSILE_RUPTURE, L::TensileRupture),
    ]
};

// The header's bits are the core's, and they cover every limit state of the core: the
// crate does not compile otherwise.
const _: () = {
    let all = lead_rubber::LimitState::ALL;
    assert!(all.len() == LIMIT_BITS.len());
    let mut i = 0;
    while i < all.len() {
        assert!(LIMIT_BITS[i].0 == LIMIT_BITS[i].1 as u32);
        assert!(LIMIT_BITS[i].1 as u32 == all[i] as u32);
        i += 1;
    }
};

/// Diagnostics of one state determination; an in/out argument.
///
/// Before the call the host sets `dt_scale` (the first field) to the largest step growth
/// it will accept, e.g. 1.0 ("do not grow") or a large value (Abaqus sets `PNEWDT`
/// large). It must be finite and > 0; the other fields are not read. The element only
/// ever lowers it: on success it comes back as `min(in, 1)` when the local solve had to
/// sub-step, otherwise unchanged; on every failed state determination it comes back
/// below 1 (`min(in, 0.25)` for `LRB_ERR_NO_CONVERGENCE`, `min(in, 0.5)` for the fatal
/// step errors): cut the step by it when `lrb_status_is_recoverable` says so. Take the
/// minimum over all elements, as Abaqus and MGIS do. The report is written on success
/// and on every failure of the state determination itself, but not when an argument
/// (including the committed record) is rejected.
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
    /// `LRB_LIMIT_*` bits: the limit states the trial is past (0 after a failure). The
    /// model keeps running past every one of them; the host decides what to do.
    pub limits: u32,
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

/// `dt`, the step's time increment from the committed state (s), must be finite and at
/// least 0: a heated lead core conducts heat over it (`docs/theory.md` §13); 0 is a step
/// without time (adiabatic).
#[inline(always)]
pub(crate) fn check_dt(dt: f64) -> Result<(), Error> {
    if !dt.is_finite() {
        return Err(Error::non_finite("dt", dt));
    }
    if dt < 0.0 {
        return Err(Error::invalid(
            "dt",
            format!("= {} must be >= 0", lead_rubber::error::num(dt)),
        ));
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
            format!(
                "= {} must be > 0 (the largest step growth accepted)",
                lead_rubber::error::num(dt_in)
            ),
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
        limits: r.limits.0,
    }
}

/// The report of a failed state determination: `dt_scale` is keyed on the status code,
/// as documented (`min(in, 0.25)` for every `LRB_ERR_NO_CONVERGENCE`, the local Newton's
/// and the 3-D biaxial lead-core step's alike; `min(in, 0.5)` for the fatal errors).
pub(crate) fn report_err(e: &StepError, dt_in: f64) -> lrb_step_report {
    let cut = if step_code(e) == LRB_ERR_NO_CONVERGENCE {
        0.25
    } else {
        0.5
    };
    let (iterations, substeps, residual) = match *e {
        StepError::NoConvergence {
            iterations,
            substeps,
            residual,
            ..
        } => (iterations, substeps, residual),
        _ => (0, 0, 0.0),
    };
    lrb_step_report {
        dt_scale: dt_in.min(cut),
        residual: if residual.is_finite() { residual } else { 0.0 },
        local_iterations: iterations,
        substeps,
        flags: 0,
        limits: 0,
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
fn overlap_error() -> Error {
    Error::new(
        LRB_ERR_OVERLAP,
        "arguments `state0` and `state1` overlap (use the `_in_place` variant for a single \
         state buffer)",
    )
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
    /// Checks the record pointers (non-NULL, aligned, `state0` and `state1` disjoint) and
    /// `len` against `want`, the record length of the parameters.
    fn check(self, rec: Record, len: usize, want: usize) -> Result<(), Error> {
        let aligned = |p: *const f64, arg: &str| {
            if p.is_aligned() {
                Ok(())
            } else {
                Err(Error::invalid(arg, "is not suitably aligned"))
            }
        };
        match self {
            Records::Pair(s0, s1) => {
                if s0.is_null() {
                    return Err(Error::null("state0"));
                }
                if s1.is_null() {
                    return Err(Error::null("state1"));
                }
                if len != want {
                    return Err(length_error(rec, "state_len", len, want));
                }
                aligned(s0, "state0")?;
                aligned(s1, "state1")?;
                if ranges_overlap(f64_range(s0, len), f64_range(s1, len)) {
                    return Err(overlap_error());
                }
            }
            Records::InPlace(s) => {
                if s.is_null() {
                    return Err(Error::null("state"));
                }
                if len != want {
                    return Err(length_error(rec, "state_len", len, want));
                }
                aligned(s, "state")?;
            }
        }
        Ok(())
    }

    /// Runs the element pipeline on the records: the committed one read and the trial
    /// one written in place in host memory (the trial only on success).
    ///
    /// # Safety
    /// The records passed [`Records::check`] for `len`, and are valid for `len` doubles
    /// (reading `state0`/`state`, writing `state1`/`state`), used by nothing else during
    /// the call.
    #[inline(always)]
    unsafe fn integrate<K: Kinematics>(
        self,
        kin: &K,
        p: &lead_rubber::BearingParams,
        len: usize,
        input: (&K::Input, f64),
        kind: TangentKind,
    ) -> Result<Result<lead_rubber::ElementOutcome<K>, StepError>, Error> {
        let opts = NewtonOptions::default();
        match self {
            Records::Pair(s0, s1) => {
                // SAFETY: forwarded contract: non-NULL, aligned, disjoint (checked),
                // valid for `len` doubles, not touched by anyone else during the call.
                unsafe {
                    ptr::with_pair(s0, s1, len, |a, b| {
                        integrate_element_into(kin, p, a, input, kind, &opts, b)
                    })
                }
            }
            Records::InPlace(s) => {
                // SAFETY: forwarded contract: non-NULL, aligned (checked), valid for
                // `len` doubles, not touched by anyone else during the call.
                unsafe {
                    ptr::with_slice_mut(s, len, "state", |a| {
                        integrate_element_in_place(kin, p, a, input, kind, &opts)
                    })
                }
            }
        }
    }

    /// After a failed call: the argument error if the committed record itself is at
    /// fault (which the core found while checking it), naming the entry.
    ///
    /// # Safety
    /// As for [`Records::integrate`] (the committed record is read again; after a
    /// failure it is unchanged).
    #[cold]
    unsafe fn fault<G: Geometry>(
        self,
        p: &lead_rubber::BearingParams,
        len: usize,
    ) -> Result<Option<Error>, Error> {
        let (committed, arg) = match self {
            Records::Pair(s0, _) => (s0, "state0"),
            Records::InPlace(s) => (s.cast_const(), "state"),
        };
        let n = G::state_len(p).min(len);
        // SAFETY: forwarded contract (readable for `len >= n` doubles, unchanged).
        unsafe {
            ptr::with_slice(committed, n, arg, |v| {
                record_fault::<G>(v, arg, State::<G>::name)
            })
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
    dt: f64,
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
        dt: raw.dt,
        kind,
        force,
        tangent,
        report,
        dt_scale,
    })
}

/// Runs a validated call through the core's element pipeline on the host's records;
/// the outputs are written on success only (the report also after a failed state
/// determination, not after a refused committed record).
///
/// # Safety
/// As for [`Records::integrate`].
#[inline(always)]
unsafe fn run<K: Kinematics>(
    p: &lrb_params,
    kin: &K,
    records: Records,
    len: usize,
    call: Call<K>,
) -> Result<(), Error> {
    // SAFETY: forwarded contract.
    let result =
        unsafe { records.integrate(kin, &p.params, len, (&call.input, call.dt), call.kind) }?;
    match result {
        Ok(out) => {
            call.force.write(out.force.values());
            if let (Some(buf), Some(k)) = (call.tangent, out.stiffness) {
                buf.write(k.values());
            }
            call.report
                .write(report_ok(&out.basic.report, call.dt_scale));
            Ok(())
        }
        Err(e) => {
            // SAFETY: forwarded contract.
            if let Some(fault) = unsafe { records.fault::<K::Geometry>(&p.params, len) }? {
                return Err(fault);
            }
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
        let rec = Record::Bearing2d;
        records.check(rec, state_len, rec.len(&p.params))?;
        // SAFETY: forwarded contract.
        let call = unsafe { call_args(&BASIC, raw) }?;
        // SAFETY: forwarded contract; the records are checked.
        unsafe { run(p, &BASIC_2D, records, state_len, call) }
    })
}

/// The body of a two-node kernel call (record layout `rec`): the geometry is read with
/// the other pointers and validated last (after every other argument), into the
/// kinematics `kinematics` makes.
///
/// # Safety
/// The pointer contracts of `lrb_integrate_2d` / `_3d`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn nodal_call<K: Kinematics, G: Copy>(
    func: &'static str,
    rec: Record,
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
        records.check(rec, state_len, rec.len(&p.params))?;
        // SAFETY: forwarded contract.
        let geo = unsafe { ptr::read(geometry, "geometry") }?;
        // SAFETY: forwarded contract.
        let call = unsafe { call_args(&NODAL, raw) }?;
        let kin = kinematics(&p.params, &geo, "geometry")?;
        // SAFETY: forwarded contract; the records are checked.
        unsafe { run(p, &kin, records, state_len, call) }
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
/// `{dF/du, dP/du, dM/du, dF/dw, dP/dw, dM/dw}` (kN/mm, kN). `dt` (s) is the step's time
/// increment from `state0`, finite and >= 0: a heated lead core conducts heat over it,
/// 0 is a step without time (adiabatic). `report` is in/out (see `lrb_step_report`).
///
/// `state0` and `state1` hold `state_len` doubles each, the 2-D bearing record of these
/// parameters (`lrb_state_len`; its length depends on the parameters), and must not
/// overlap (`LRB_ERR_OVERLAP`; use `lrb_integrate_in_place` for one buffer). `state0`
/// is read in place and checked (finite, tilt in range, `eps_max_peak` the largest
/// `eps_max`); `state1` is written in place. Nothing is written unless the call
/// succeeds (the report excepted): `state0` is never modified, so after a failure the
/// host simply retries from it with a smaller step. Tension is always solved: a bearing
/// pulled apart cavitates (`LRB_LIMIT_TENSION`, `LRB_LIMIT_CAVITATION` in the report),
/// and the springs' memory `eps_max[k]` of the trial record carries the damage on.
/// Never allocates on success, never prints, reads no global state; thread-safe on
/// disjoint buffers.
///
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_BAD_LENGTH` (`state_len`; the message
/// gives the length expected), `LRB_ERR_OVERLAP`, `LRB_ERR_NON_FINITE` (deformation,
/// `dt`, `dt_scale` or `state0` entry), `LRB_ERR_UNKNOWN_ENUM` (`tangent_kind`),
/// `LRB_ERR_INVALID_ARGUMENT` (`dt < 0`, `dt_scale <= 0`, misaligned pointer),
/// `LRB_ERR_INVALID_STATE` (`state0`), `LRB_ERR_OUT_OF_RANGE` (a deformation outside the
/// model's range, `|u| <= 2 (Do + H)`, `-2 H <= w <= Tr + |u|`; not recoverable), and the step
/// failure `LRB_ERR_NO_CONVERGENCE` (recoverable).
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
/// rad) of the element described by `geometry` from the committed two-node record
/// `state0`, and writes the trial record to `state1`, the global resisting force
/// `force[6]` (kN, kN mm) and, unless the kind is NONE, the global stiffness
/// `stiffness[36]`, 6x6 column-major: `stiffness[i + 6*j] = d force_i / d displacement_j`.
/// `LRB_TANGENT_ELASTIC` gives the initial stiffness (virgin bearing, zero displacement).
/// The records hold `state_len` = `lrb_element2d_state_len` doubles: the 2-D bearing
/// record, then the displacements it was solved for (written into `state1`; those of
/// `state0` are not read, the input gives them), the same record as a 2-D handle's.
/// `dt`, the report and the errors are those of `lrb_integrate`; a bad geometry gives
/// `LRB_ERR_INVALID_ARGUMENT` or `LRB_ERR_NON_FINITE` naming the field.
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
            Record::Element2d,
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
            Record::Element2d,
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
/// (mm, rad) of the element described by `geometry` from the committed two-node 3-D
/// record `state0` (`state_len` = `lrb_element3d_state_len`: the 3-D bearing record,
/// then the 12 displacements it was solved for), and writes the trial record to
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
            Record::Element3d,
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
            Record::Element3d,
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
