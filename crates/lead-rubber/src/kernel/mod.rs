//! The stateless kernel, one design for both geometries (MGIS style,
//! `docs/theory.md` §7): `integrate(params, state0, input, kind) -> Step`. The host owns
//! the flat committed record ([`State`]); the kernel reads it, solves the trial and
//! returns the trial record with the forces, the tangent and a report. Committing is
//! copying `state1` over `state0`; reverting is dropping `state1`.
//!
//! The result depends only on `(params, state0, input)`: the Newton iteration always
//! starts from the committed unknowns stored in `state0`, never from an earlier trial, so
//! a repeated trial is bit-identical whatever the host did in between.
//!
//! The geometries are the 2-D bearing ([`Bearing2d`]: inputs `(u, w)`) and the 3-D
//! bearing ([`Bearing3d`]: inputs `(u_y, u_z, w)`); each implements [`Geometry`], which
//! fixes its record layout, input, force and tangent types. What every state
//! determination does — history, predictor, local solve, thermal state, tangent,
//! finiteness checks, regime, limit measures, record, the virgin state — is written once
//! here ([`solve_geometry`], [`record_trial`], [`initial_step_of`]); each geometry gives
//! only what differs (its equations, forces, tangent and lateral measures: the private
//! `Trial` trait).

mod bearing2d;
mod bearing3d;
mod limits;
mod state;

use std::fmt::Debug;

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::equations::lead::{LeadSpace, heated_step};
use crate::equations::{Extra, History, ThermalHistory, axial_regime};
use crate::error::{StepError, first_non_finite};
use crate::params::BearingParams;
use crate::physics::section::{Cavitated, SectionResponse, SpringHistory};
use crate::physics::tension::UnloadingLine;
use crate::solve::{Linearization, LocalSolution, LocalSystem, NewtonOptions};

pub use bearing2d::{Bearing2d, Forces2d, Input2d, Tangent2d};
pub use bearing3d::{Bearing3d, Forces3d, Input3d, Tangent3d};
pub use limits::{LimitState, Limits};
pub use state::{HISTORY_NAME, State};

/// State record of the 2-D bearing ([`Bearing2d`]).
pub type State2d = State<Bearing2d>;
/// State record of the 3-D bearing ([`Bearing3d`]).
pub type State3d = State<Bearing3d>;
/// One state determination of the 2-D bearing.
pub type Step2d = Step<Bearing2d>;
/// One state determination of the 3-D bearing.
pub type Step3d = Step<Bearing3d>;

/// A bearing geometry: its record layout and the types of its input, forces and
/// tangent, and its state determination built on [`solve_trial`].
pub trait Geometry: Copy + Debug + PartialEq + Send + Sync + 'static {
    /// `"2-D"` or `"3-D"` (messages).
    const NAME: &'static str;
    /// Number of deformations (`2` or `3`).
    const ND: usize;
    /// Number of local unknowns.
    const NX: usize;
    /// Length of the fixed part of the record, `ND + NX·(1 + ND) + 3`; the history block
    /// follows ([`Geometry::history_len`]).
    const FIXED_LEN: usize;
    /// Whether the springs' memory is kept on the 3-D fibres (grid cells) rather than the
    /// 2-D ones (the springs).
    const THREE_D: bool;
    /// Names of the fixed part's entries, in order.
    const STATE_NAMES: &'static [&'static str];
    /// Names of the deformations (`u, w` or `u_y, u_z, w`).
    const INPUT_NAMES: &'static [&'static str];
    /// Trial deformations and the step's time increment.
    type Input: Copy + Debug + PartialEq + Send + Sync;
    /// The deformations of an input as values (`[f64; ND]`).
    type Deformation: Copy + Debug + AsRef<[f64]>;
    /// Forces of the basic system.
    type Forces: Copy + Debug + PartialEq + Send + Sync;
    /// Tangent of the basic forces with respect to the deformations.
    type Tangent: Copy + Debug + PartialEq + Send + Sync;
    /// Values of [`Geometry::lateral_stiffness`] (`[f64; 1]` or `[f64; 4]`).
    type Lateral: Copy + Debug + AsRef<[f64]>;
    /// A converged trial before it is written into a record.
    type Solution: Copy + Debug;

    /// Length of the history block for parameter set `p`: one entry per material fibre.
    fn history_len(p: &BearingParams) -> usize {
        p.section().fibres(Self::THREE_D).len()
    }
    /// Length of the whole record for parameter set `p`.
    fn state_len(p: &BearingParams) -> usize {
        Self::FIXED_LEN + Self::history_len(p)
    }
    /// `(offset, length)` of a named quantity among the unknowns.
    fn quantity(q: Quantity) -> (usize, usize);
    /// Range checks of the finite unknowns of a record: the tilt below [`TILT_LIMIT`]
    /// (`Err(InvalidState)` beyond, a record no success can have left).
    fn admissible(unknowns: &[f64]) -> Result<(), StepError>;
    /// The deformations of an input, `(u, w)` or `(u_y, u_z, w)`.
    fn deformation_of(input: &Self::Input) -> Self::Deformation;
    /// The input of deformation values (`ND` of them) and a time increment.
    fn input_from(d: &[f64], dt: f64) -> Self::Input;
    /// The step's time increment of an input (s).
    fn time_increment(input: &Self::Input) -> f64;
    /// Solves the trial `input` (finite) from the committed `state0` (checked).
    fn solve(
        p: &BearingParams,
        state0: &State<Self, &[f64]>,
        input: &Self::Input,
        kind: TangentKind,
        opts: &NewtonOptions,
        scratch: &mut Scratch,
    ) -> Result<(Outcome<Self>, Self::Solution), StepError>;
    /// Writes a solved trial into `state1`, whose history block holds `state0`'s.
    fn record(p: &BearingParams, sol: &Self::Solution, state1: &mut [f64]);
    /// The virgin state solved exactly (every unknown zero) with the initial tangent.
    fn initial_step(p: &BearingParams) -> Result<Step<Self>, StepError>;
    /// Lateral stiffness at constant axial load, `dF/du|_P` (2-D: one value, negative
    /// past the critical point; 3-D: the 2×2 matrix `dF_i/du_j|_P`, column-major).
    fn lateral_stiffness(t: &Self::Tangent) -> Self::Lateral;
    /// The axial force `P` of basic forces (compression positive).
    fn axial_force(f: &Self::Forces) -> f64;
    /// The axial row of the tangent, `dP/dd` for each deformation (the slope an
    /// axial-load-controlled trial iterates with).
    fn axial_row(t: &Self::Tangent) -> Self::Deformation;
    /// The section response at a record's `(ε0, tilt)` with its history block (a record
    /// of `p`'s length: [`Geometry::state_len`]).
    fn section_of(p: &BearingParams, record: &[f64]) -> SectionResponse;
}

/// Named quantities among the local unknowns (scalars in 2-D; `(y, z)` pairs in 3-D for
/// the vector ones).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Shear force `F` (force).
    ShearForce,
    /// Shear-spring deformation `s` (length).
    ShearDeformation,
    /// Column tilt `θ` (2-D) or tilt vector `φ` (3-D) (rad).
    Tilt,
    /// Geometric shortening `v` (length).
    GeometricShortening,
    /// Centroidal strain `ε0` of the vertical springs (tension positive).
    CentroidalStrain,
    /// Lead-core force `F_L` (force).
    LeadForce,
    /// Bouc–Wen variable `z` (length).
    Z,
}

/// Which tangent to return (MGIS numbering where it overlaps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(i32)]
pub enum TangentKind {
    /// No tangent.
    None = 0,
    /// The initial elastic tangent (virgin state).
    Elastic = 1,
    /// The consistent tangent of the converged trial (static condensation).
    Consistent = 4,
}

/// Smoothness regime of a converged state: which piece of the piecewise-smooth model is
/// active. Equal regimes at `d ± h` mean a finite-difference stencil crosses no kink.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Regime {
    /// Cavitated springs per set (signed by side; see
    /// [`crate::physics::section::SectionResponse`]).
    pub yielded_springs: i32,
    /// Material fibres on a damaged (unloading/reloading) branch.
    pub damaged_fibres: i32,
    /// Which fibres are on which branch (a hash; see
    /// [`crate::physics::section::SectionResponse::pattern`]).
    pub fibre_pattern: u64,
    /// Axial regime: the pieces of `P⁺` and of the axial shortening (`docs/theory.md`
    /// §4; see `axial_regime`): 0 `c_p·P` alone (compression), 1 tension, 2 tension
    /// beyond the springs' cavitation capacity (memoryless springs), 3 compression below
    /// the capacity (springs with memory).
    pub tension: i8,
    /// Bouc–Wen branch `sgn(z·Δu)`.
    pub lead_branch: i8,
    /// The pieces of the lead's strength law (temperature, axial load; 0 for a core of
    /// constant strength).
    pub lead_strength: i8,
    /// `sgn(u)` (2-D) or `sgn(|u|)` (3-D): the shear spring uses `|u|`.
    pub u_sign: i8,
    /// `sgn(Δu)` (2-D) or `sgn(Δu·u)` (3-D).
    pub increment_sign: i8,
}

/// Diagnostics of one state determination.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// Local Newton iterations (all attempts).
    pub iterations: u32,
    /// Sub-steps used (1 = none).
    pub substeps: u32,
    /// Final scaled residual: at most the tolerance (1e-10) when Newton converged, the
    /// residual before the final correction; above it when the state was accepted at the
    /// residual's round-off floor, then the residual of the returned state itself
    /// (`docs/theory.md` §5).
    pub residual: f64,
    /// Active regime (for kink detection).
    pub regime: Regime,
    /// The lateral stiffness at constant axial load (along the displacement, in 3-D) is
    /// negative: past the critical point.
    pub past_critical: bool,
    /// The limit states this trial is past (`docs/theory.md` §12).
    pub limits: Limits,
    /// The largest tensile strain of the springs, over the committed history and this
    /// trial (0 while none is in tension; judged against the tensile rupture strain).
    pub peak_tensile_strain: f64,
}

/// What one state determination returns besides the trial record: forces, tangent and
/// report. [`integrate_into`] writes the record into a caller's buffer and returns this.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<G: Geometry> {
    /// Basic forces.
    pub forces: G::Forces,
    /// Tangent, if requested.
    pub tangent: Option<G::Tangent>,
    /// Diagnostics.
    pub report: StepReport,
}

/// Everything one state determination returns.
#[derive(Debug, PartialEq)]
pub struct Step<G: Geometry> {
    /// The trial state (becomes the committed state on commit).
    pub state: State<G>,
    /// Basic forces.
    pub forces: G::Forces,
    /// Tangent, if requested.
    pub tangent: Option<G::Tangent>,
    /// Diagnostics.
    pub report: StepReport,
}

impl<G: Geometry> Clone for Step<G> {
    fn clone(&self) -> Self {
        Step::new(self.state.clone(), self.outcome())
    }

    /// Reuses the record's allocation.
    fn clone_from(&mut self, source: &Self) {
        self.state.clone_from(&source.state);
        self.forces = source.forces;
        self.tangent = source.tangent;
        self.report = source.report;
    }
}

impl<G: Geometry> Step<G> {
    /// The step of a trial record and its outcome.
    pub fn new(state: State<G>, out: Outcome<G>) -> Self {
        Step {
            state,
            forces: out.forces,
            tangent: out.tangent,
            report: out.report,
        }
    }

    /// Forces, tangent and report.
    pub fn outcome(&self) -> Outcome<G> {
        Outcome {
            forces: self.forces,
            tangent: self.tangent,
            report: self.report,
        }
    }
}

/// The stateless kernel with default solver options: solves the trial `input` from the
/// committed `state0`. Never modifies anything; on error nothing is produced.
pub fn integrate<G: Geometry, S: AsRef<[f64]>>(
    p: &BearingParams,
    state0: &State<G, S>,
    input: &G::Input,
    kind: TangentKind,
) -> Result<Step<G>, StepError> {
    integrate_with(p, state0, input, kind, &NewtonOptions::default())
}

/// [`integrate`] with explicit solver options.
pub fn integrate_with<G: Geometry, S: AsRef<[f64]>>(
    p: &BearingParams,
    state0: &State<G, S>,
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<Step<G>, StepError> {
    // Not zeroed: `integrate_reusing` writes the whole record.
    let mut state1 = State::buffer(state0.as_flat().len());
    let mut scratch = Scratch::default();
    let out = integrate_reusing(p, state0, input, kind, opts, &mut state1, &mut scratch)?;
    Ok(Step::new(state1, out))
}

/// [`integrate_with`] writing the trial record into `state1` (reusing its allocation;
/// resized to `state0`'s length), with caller-owned [`Scratch`] (keep one per bearing).
/// On error `state1` is untouched.
pub fn integrate_reusing<G: Geometry, S: AsRef<[f64]>>(
    p: &BearingParams,
    state0: &State<G, S>,
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
    state1: &mut State<G>,
    scratch: &mut Scratch,
) -> Result<Outcome<G>, StepError> {
    // A `State` is a checked record; only its fit to `p` is left to check.
    expect_len::<G>(p, state0.as_flat().len())?;
    let state0 = State::<G, &[f64]>::view(state0.as_flat());
    let (out, sol) = solve_checked(p, &state0, input, kind, opts, scratch)?;
    state1.copy_from(state0.as_flat());
    G::record(p, &sol, state1.as_vec_mut());
    Ok(out)
}

/// The kernel on host buffers: reads the committed record `state0` (checked), solves the
/// trial and, on success only, writes the trial record into `state1` (the same length,
/// [`Geometry::state_len`]). Pure and allocation-free: nothing survives the call (no
/// cache of the springs' unloading lines; a host that wants it keeps one [`Scratch`] per
/// bearing with [`integrate_reusing`], which gives the same bits).
pub fn integrate_into<G: Geometry>(
    p: &BearingParams,
    state0: &[f64],
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
    state1: &mut [f64],
) -> Result<Outcome<G>, StepError> {
    expect_len::<G>(p, state1.len())?;
    let state0 = checked_view::<G>(p, state0)?;
    let (out, sol) = solve_checked(p, &state0, input, kind, opts, &mut Scratch::uncached())?;
    state1[G::FIXED_LEN..].copy_from_slice(state0.history());
    G::record(p, &sol, state1);
    Ok(out)
}

/// [`integrate_into`] with the trial written over the committed record (on success
/// only; on error `state` is untouched).
pub fn integrate_in_place<G: Geometry>(
    p: &BearingParams,
    state: &mut [f64],
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<Outcome<G>, StepError> {
    integrate_in_place_then(p, state, input, kind, opts, |_| Ok(())).map(|(out, ())| out)
}

/// [`integrate_in_place`] with `accept` run on the outcome before the record is written
/// (the element's host response): if it fails, `state` is untouched too.
pub(crate) fn integrate_in_place_then<G: Geometry, T>(
    p: &BearingParams,
    state: &mut [f64],
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
    accept: impl FnOnce(&Outcome<G>) -> Result<T, StepError>,
) -> Result<(Outcome<G>, T), StepError> {
    let (out, sol) = {
        let state0 = checked_view::<G>(p, state)?;
        solve_checked(p, &state0, input, kind, opts, &mut Scratch::uncached())?
    };
    let accepted = accept(&out)?;
    G::record(p, &sol, state);
    Ok((out, accepted))
}

/// Tolerance of the fixed-point property (`docs/reliability.md` §3): a record returned
/// with success, re-solved at its own input, gives a record whose state is within this
/// [`state_deviation`] of it. Measured with the stagnation rule of `docs/theory.md` §5:
/// at most 4.94e-4 over 507 958 re-solves of a 300 s fuzz (seed 11), in tension past
/// cavitation where the local Jacobian is ill-conditioned, below 1e-10 elsewhere; the
/// tolerance is four times that (the earlier rule reached 1.42e-3 in 20-minute runs).
pub const FIXED_POINT_TOLERANCE: f64 = 2e-3;

/// The fixed-point check of a successful state determination (`docs/reliability.md`
/// §3): solves `input` again from the record `state1` that solving it returned, and gives
/// the [`state_deviation`] between `state1` and the record of the re-solve. Not run by
/// the kernel on every call (it costs a second state determination, see
/// `docs/reliability.md` §3); the property tests and the fuzzer run it after every
/// success.
pub fn resolve_deviation<G: Geometry, S: AsRef<[f64]>>(
    p: &BearingParams,
    state1: &State<G, S>,
    input: &G::Input,
) -> Result<f64, StepError> {
    let again = integrate(p, state1, input, TangentKind::None)?;
    Ok(state_deviation::<G>(
        p,
        state1.as_flat(),
        again.state.as_flat(),
    ))
}

/// The [`record_deviation`] of two records of geometry `G` of parameter set `p` over
/// their state: the deformation, the unknowns, `eps_max_peak` and the memory, not the
/// sensitivities (the step's algorithmic tangent, which depends on the increment the
/// step was solved over, e.g. through the backward-Euler step of the lead core). Entries
/// near zero are compared in absolute terms, to the larger of 1e-6 of the records'
/// largest entry and 1e-12 of the bearing's scale (its height `H`, its shear force
/// `G0 Ab/Tr·H` at `u = H`, the shear force `m/H` of the terms `m` of the section's
/// moment, and 1 for strains and angles). The `m/H`: the moment equilibrium determines
/// the shear force only to the rounding of the section's moment, `ε·m/h'` — in a
/// bearing pulled far into tension, whose springs' forces are `10⁶` force scales, that
/// is far above `1e-12·G0 Ab/Tr·H`, and two converged solves differ by it
/// (`docs/reliability.md` §5).
#[inline(never)]
pub fn state_deviation<G: Geometry>(p: &BearingParams, a: &[f64], b: &[f64]) -> f64 {
    let sens = G::ND + G::NX..G::ND + G::NX + G::NX * G::ND;
    if a.len() != b.len() || a.len() < sens.end {
        return f64::INFINITY;
    }
    let state = |r: &[f64]| -> Vec<f64> {
        r[..sens.start]
            .iter()
            .chain(&r[sens.end..])
            .copied()
            .collect()
    };
    let d = p.derived();
    let e0 = G::ND + G::quantity(Quantity::CentroidalStrain).0;
    let moment = |r: &[f64]| {
        if r.len() != G::state_len(p) {
            return 0.0;
        }
        crate::equations::moment_terms(p, &G::section_of(p, r), r[e0]) / d.height
    };
    let scale = d
        .height
        .max(d.shear_stiffness * d.height)
        .max(moment(a))
        .max(moment(b))
        .max(1.0);
    record_deviation(&state(a), &state(b), 1e-12 * scale)
}

/// The largest entrywise difference of two records, each relative to the larger of the
/// two entries, floored at `floor` and at 1e-6 of the records' largest entry (entries of
/// different units share the record, and some are zero: an entry near zero is compared
/// in absolute terms).
pub fn record_deviation(a: &[f64], b: &[f64], floor: f64) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let big = a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    let floor = (1e-6 * big).max(floor).max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(floor))
        .fold(
            0.0f64,
            |m, v| if v.is_nan() { f64::INFINITY } else { m.max(v) },
        )
}

/// `state0` as a checked record of parameter set `p`.
fn checked_view<'a, G: Geometry>(
    p: &BearingParams,
    state0: &'a [f64],
) -> Result<State<G, &'a [f64]>, StepError> {
    expect_len::<G>(p, state0.len())?;
    let view = State::view(state0);
    view.check()?;
    Ok(view)
}

/// `Err(RecordLength)` unless `len` is the record length of `p`.
pub(crate) fn expect_len<G: Geometry>(p: &BearingParams, len: usize) -> Result<(), StepError> {
    let expected = G::state_len(p);
    if len == expected {
        Ok(())
    } else {
        Err(StepError::RecordLength {
            geometry: G::NAME,
            len,
            expected,
        })
    }
}

fn solve_checked<G: Geometry>(
    p: &BearingParams,
    state0: &State<G, &[f64]>,
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
    scratch: &mut Scratch,
) -> Result<(Outcome<G>, G::Solution), StepError> {
    let d = G::deformation_of(input);
    if let Some((i, value)) = first_non_finite(d.as_ref()) {
        return Err(StepError::NonFinite {
            field: G::INPUT_NAMES.get(i).copied().unwrap_or("deformation"),
            value,
        });
    }
    DeformationRange::of(p).check(G::INPUT_NAMES, d.as_ref())?;
    check_time_increment(G::time_increment(input))?;
    G::solve(p, state0, input, kind, opts, scratch)
}

/// A step's time increment is finite and `>= 0` (`0`: a step without time, adiabatic
/// for a heated core, `docs/theory.md` §13).
fn check_time_increment(dt: f64) -> Result<(), StepError> {
    if !dt.is_finite() {
        return Err(StepError::NonFinite {
            field: "dt",
            value: dt,
        });
    }
    within(
        "dt",
        dt,
        0.0,
        f64::INFINITY,
        "a step's time increment is >= 0",
    )
}

/// The range of the input deformations the model is defined on
/// (`docs/reliability.md` §2): the magnitude of the lateral deformation
/// `|u| <= 2 (Do + H)` (a circle for the spatial bearing, the same along every azimuth),
/// the shortening `-2 H <= w <= Tr + |u|`: pulled apart by twice the bearing's height;
/// shortened by the rubber's whole thickness plus what the column's tilt can shorten it,
/// bounded by how far it moves sideways. Outside it a state determination fails with the
/// non-recoverable [`StepError::OutOfRange`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeformationRange {
    /// Largest magnitude `|u|` of the lateral deformation.
    pub lateral: f64,
    /// Smallest `w` (tension).
    pub w_min: f64,
    /// Rubber thickness `Tr`: the largest `w` at `u = 0`.
    pub rubber_thickness: f64,
}

impl DeformationRange {
    /// The range of parameter set `p`.
    pub fn of(p: &BearingParams) -> Self {
        let d = p.derived();
        DeformationRange {
            lateral: 2.0 * (d.geometry.outer_diameter + d.height),
            w_min: -2.0 * d.height,
            rubber_thickness: d.rubber_thickness,
        }
    }

    /// The largest `w` at lateral deformation magnitude `u`, `Tr + |u|`.
    pub fn w_max(&self, u: f64) -> f64 {
        self.rubber_thickness + u.abs()
    }

    /// `Err(OutOfRange)` for the first deformation outside the range; the last of
    /// `names`/`values` is the shortening `w`, the others lateral components. One lateral
    /// component is reported by its name and signed value, two by `|u|` and the
    /// magnitude.
    pub fn check(&self, names: &[&'static str], values: &[f64]) -> Result<(), StepError> {
        let (w, lateral) = values.split_last().unwrap_or((&0.0, &[]));
        let u = lateral.iter().fold(0.0f64, |m, v| m.hypot(*v));
        let basis = "|u| <= 2 (Do + H)";
        match lateral {
            [one] => within(
                names.first().copied().unwrap_or("u"),
                *one,
                -self.lateral,
                self.lateral,
                basis,
            )?,
            _ => within("|u|", u, 0.0, self.lateral, basis)?,
        }
        let field = names.get(lateral.len()).copied().unwrap_or("w");
        let basis = "-2 H <= w <= Tr + |u|";
        within(field, *w, self.w_min, self.w_max(u), basis)
    }
}

/// `Err(OutOfRange)` unless `min <= value <= max` (NaN is outside).
fn within(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
    basis: &'static str,
) -> Result<(), StepError> {
    if (min..=max).contains(&value) {
        return Ok(());
    }
    Err(StepError::OutOfRange {
        field,
        value,
        min,
        max,
        basis,
    })
}

/// Scratch of a state determination, owned by the caller: the springs' unloading lines,
/// with the memory they were computed from. They depend on the committed memory only, so
/// a host that keeps one `Scratch` per bearing recomputes a fibre's line (two
/// exponentials) only when its memory changed, not at every trial. Any `Scratch` works
/// with any record (the lines are checked against the memory entry by entry).
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    eps_max: Vec<f64>,
    lines: Vec<UnloadingLine>,
    cavitated: Vec<u32>,
    /// No cache at all: the section computes each cavitated fibre's line where it needs
    /// it (the same operations, so the same bits). The raw-buffer kernel's, which keeps
    /// nothing between calls and allocates nothing.
    uncached: bool,
}

impl Scratch {
    /// A scratch that caches nothing and never allocates (the raw-buffer kernel's).
    const fn uncached() -> Self {
        Scratch {
            eps_max: Vec::new(),
            lines: Vec::new(),
            cavitated: Vec::new(),
            uncached: true,
        }
    }

    /// The springs' memory of `state0` with its cavitated fibres and their unloading
    /// lines, brought up to date.
    fn springs<'a, G: Geometry>(
        &'a mut self,
        p: &BearingParams,
        state0: &State<G, &'a [f64]>,
    ) -> SpringHistory<'a> {
        let law = p.section().law();
        let (eps_max, peak) = (state0.history_slice(), state0.peak());
        if self.uncached || peak <= law.eps_c || !law.has_memory() {
            return SpringHistory::new(eps_max, peak);
        }
        if !same_bits(&self.eps_max, eps_max) {
            self.refresh(law, eps_max);
        }
        SpringHistory {
            eps_max,
            peak,
            cavitated: Some(Cavitated {
                fibres: &self.cavitated,
                lines: &self.lines,
            }),
        }
    }

    /// Brings the cavitated fibres and their lines up to date with `eps_max`, recomputing
    /// only the lines whose memory changed. Afterwards the cache mirrors `eps_max` bit
    /// for bit (every entry, cavitated or not), so the fast path of
    /// [`Scratch::springs`] is taken only for exactly this memory: the result never
    /// depends on which records the scratch saw before.
    fn refresh(&mut self, law: &crate::physics::tension::TensionLaw, eps_max: &[f64]) {
        if self.eps_max.len() != eps_max.len() {
            self.eps_max.clear();
            self.eps_max.resize(eps_max.len(), f64::NAN);
            self.lines.clear();
            self.lines.resize(eps_max.len(), UnloadingLine::UNUSED);
        }
        self.cavitated.clear();
        for (k, ((cached, line), &em)) in self
            .eps_max
            .iter_mut()
            .zip(&mut self.lines)
            .zip(eps_max)
            .enumerate()
        {
            let cavitated = em > law.eps_c;
            if cached.to_bits() != em.to_bits() {
                *cached = em;
                *line = if cavitated {
                    law.unloading_line(em)
                } else {
                    UnloadingLine::UNUSED
                };
            }
            if cavitated {
                // Fibre counts are far below u32::MAX (the section is validated).
                self.cavitated.push(k as u32);
            }
        }
    }
}

/// Whether two slices hold the same values bit for bit (`-0.0` and `0.0` differ, a NaN
/// equals itself): the cache key of [`Scratch`].
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The virgin state of a bearing, solved exactly (undeformed, unloaded, every unknown
/// zero), with the initial (elastic) tangent, whose sensitivities are the record's
/// predictor for the first trial. Fails only for a parameter set whose virgin Jacobian
/// is singular.
pub fn initial_step<G: Geometry>(p: &BearingParams) -> Result<Step<G>, StepError> {
    G::initial_step(p)
}

/// The lead core's committed thermal state of `state0` and the step's time increment.
pub(crate) fn thermal_history<G: Geometry>(
    state0: &State<G, &[f64]>,
    input: &G::Input,
) -> ThermalHistory {
    ThermalHistory {
        rise0: state0.lead_temperature_rise(),
        t0: state0.heating_time(),
        dt: G::time_increment(input),
    }
}

/// The springs' committed memory of `state0`, with its unloading lines from `scratch`.
pub(crate) fn spring_history<'a, G: Geometry>(
    p: &BearingParams,
    state0: &State<G, &'a [f64]>,
    scratch: &'a mut Scratch,
) -> SpringHistory<'a> {
    scratch.springs(p, state0)
}

/// The part of a state determination that is the same for every geometry: the
/// predictor from `state0`'s own sensitivities, the local solve (from the committed
/// unknowns when sub-stepping), and the checks of the result (finite, admissible).
pub(crate) fn solve_trial<
    G,
    S,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    state0: &State<G, &[f64]>,
    d: &SVector<f64, ND>,
    hist: &S::History,
    opts: &NewtonOptions,
) -> Result<LocalSolution<NX, ND, S::Extra>, StepError>
where
    G: Geometry,
    S: LocalSystem<NX, NM, NL, ND>,
{
    let start = state0.predict::<NX, ND>(d);
    let sol = crate::solve::solve(
        sys,
        &start,
        &state0.x::<NX>(),
        &state0.drive::<ND>(),
        d,
        hist,
        opts,
    )?;
    if let Some((i, value)) = first_non_finite(sol.x.as_slice())
        .or_else(|| first_non_finite(sol.sensitivities.as_slice()).map(|(i, v)| (NX + i, v)))
    {
        return Err(StepError::NonFiniteState {
            field: G::STATE_NAMES[ND + i],
            value,
        });
    }
    let (t, nt) = G::quantity(Quantity::Tilt);
    check_tilt(G::STATE_NAMES[ND + t], sol.x.as_slice()[t..t + nt].iter())?;
    let e0 = G::quantity(Quantity::CentroidalStrain).0;
    check_compression(G::STATE_NAMES[ND + e0], sol.x[e0])?;
    Ok(sol)
}

pub use crate::equations::TILT_LIMIT;

/// A solution whose tilt magnitude (of the components `tilt`) reaches [`TILT_LIMIT`]
/// lies outside the model's range, whatever the step: `Err(OutOfRange)` on `field`.
fn check_tilt<'a>(
    field: &'static str,
    tilt: impl Iterator<Item = &'a f64>,
) -> Result<(), StepError> {
    let value = tilt.map(|t| t * t).sum::<f64>().sqrt();
    if value < TILT_LIMIT {
        return Ok(());
    }
    Err(StepError::OutOfRange {
        field,
        value,
        min: -TILT_LIMIT,
        max: TILT_LIMIT,
        basis: "|tilt| < 0.49 pi: the shear spring is not lying flat",
    })
}

/// The parts of a state determination that differ between the geometries (forces,
/// tangent, lateral measures); the sequence itself is written once, [`solve_geometry`].
pub(crate) trait Trial<const NX: usize, const ND: usize>:
    Geometry<Solution = Solution<NX, ND>, Forces: Default>
{
    /// The lateral space (`u`, `z`, the tilt): `f64` in 2-D, `Vector2<f64>` in 3-D.
    type Plane: LeadSpace;
    /// The local solve of the geometry's equations ([`solve_trial`]).
    fn solve_local(
        p: &BearingParams,
        state0: &State<Self, &[f64]>,
        d: &SVector<f64, ND>,
        hist: &History<'_, Self::Plane>,
        opts: &NewtonOptions,
    ) -> Result<LocalSolution<NX, ND, Extra>, StepError>;
    /// The geometry's equations at the virgin point ([`virgin_linearization`]).
    fn virgin(
        p: &BearingParams,
        hist: &History<'_, Self::Plane>,
    ) -> Result<(Linearization<NX, ND, Extra>, SMatrix<f64, NX, ND>), StepError>;
    /// The tangent of the basic forces from the sensitivities `dX/dd`.
    fn tangent(dx: &SMatrix<f64, NX, ND>, e: &Extra) -> Self::Tangent;
    /// The entries of a tangent, for the finiteness check.
    fn tangent_entries(t: &Self::Tangent) -> [&[f64]; 2];
    /// Whether the lateral stiffness at constant axial load is negative (along `u` in
    /// 3-D): past the critical point (`docs/theory.md` §6).
    fn past_critical(t: &Self::Tangent, u: Self::Plane) -> bool;
    /// `(u_sign, increment_sign)` of [`Regime`] at `u` from `u0`.
    fn signs(u: Self::Plane, u0: Self::Plane) -> (i8, i8);
    /// The basic forces of the unknowns `x` with the section response at them.
    fn forces(x: &SVector<f64, NX>, sec: &SectionResponse) -> Self::Forces;
}

/// A converged trial before it is written into a record.
#[derive(Debug, Clone, Copy)]
pub struct Solution<const NX: usize, const ND: usize> {
    d: SVector<f64, ND>,
    local: LocalSolution<NX, ND, Extra>,
    thermal: (f64, f64),
    peak0: f64,
}

/// A geometry's state determination (`Geometry::solve`, `docs/theory.md` §7): the
/// committed history, the local solve, the lead core's thermal state, the tangent by
/// kind (checked finite), the regime, the trial's limit measures and the outcome.
pub(crate) fn solve_geometry<G: Trial<NX, ND>, const NX: usize, const ND: usize>(
    p: &BearingParams,
    state0: &State<G, &[f64]>,
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
    scratch: &mut Scratch,
) -> Result<(Outcome<G>, Solution<NX, ND>), StepError> {
    let d = SVector::<f64, ND>::from_column_slice(G::deformation_of(input).as_ref());
    let u = G::Plane::read(d.as_slice());
    let hist = History {
        u0: G::Plane::read(state0.deformation()),
        z0: G::Plane::read(unknown::<G>(state0.unknowns(), Quantity::Z)),
        springs: spring_history(p, state0, scratch),
        thermal: thermal_history(state0, input),
    };
    let sol = G::solve_local(p, state0, &d, &hist, opts)?;
    let z = G::Plane::read(unknown::<G>(sol.x.as_slice(), Quantity::Z));
    let thermal = thermal_end(p, z, u, &hist);
    let full = G::tangent(&sol.sensitivities, &sol.extra);
    let tangent = match kind {
        TangentKind::None => None,
        TangentKind::Elastic => G::initial_step(p)?.tangent,
        TangentKind::Consistent => Some(full),
    };
    if let Some(t) = &tangent {
        G::tangent_entries(t)
            .into_iter()
            .try_for_each(check_finite_tangent)?;
    }
    let past_critical = matches!(kind, TangentKind::Consistent) && G::past_critical(&full, u);
    let peak0 = state0.peak();
    let trial = trial_measures::<G, NX, ND>(p, peak0, &sol, u, past_critical);
    let regime = regime_of::<G, NX, ND>(p, &sol.extra, u, hist.u0);
    let out = Outcome {
        forces: G::forces(&sol.x, &sol.extra.section),
        tangent,
        report: report_of(p, &sol, regime, &trial),
    };
    Ok((
        out,
        Solution {
            d,
            local: sol,
            thermal,
            peak0,
        },
    ))
}

/// The entries of quantity `q` among the unknowns `x` (from its offset on).
fn unknown<G: Geometry>(x: &[f64], q: Quantity) -> &[f64] {
    &x[G::quantity(q).0..]
}

/// The lead core's thermal state `(rise, heating time)` at the end of the step to
/// `(u, z)` (`docs/theory.md` §13.2); zero for a core without heating.
fn thermal_end<L: LeadSpace>(p: &BearingParams, z: L, u: L, hist: &History<'_, L>) -> (f64, f64) {
    match (p.lead(), p.heating()) {
        (Some(lead), Some(h)) => {
            let step = heated_step(lead, h, z, u, hist).0;
            (step.rise, step.time)
        }
        _ => (0.0, 0.0),
    }
}

/// The smooth piece a converged trial at `u` from `u0` is on.
fn regime_of<G: Trial<NX, ND>, const NX: usize, const ND: usize>(
    p: &BearingParams,
    e: &Extra,
    u: G::Plane,
    u0: G::Plane,
) -> Regime {
    let (u_sign, increment_sign) = G::signs(u, u0);
    Regime {
        yielded_springs: e.section.regime.0,
        damaged_fibres: e.section.regime.1,
        fibre_pattern: e.section.pattern,
        tension: axial_regime(p, e.axial_force()),
        lead_branch: e.lead_branch,
        lead_strength: e.lead_strength,
        u_sign,
        increment_sign,
    }
}

/// What the limit states of a converged trial at `u` are judged on (`docs/theory.md`
/// §12): `|u|`, `P`, cavitation, the critical point and the largest tensile strain of the
/// springs over the committed `peak0` and the outermost spring now (floored at 0).
fn trial_measures<G: Trial<NX, ND>, const NX: usize, const ND: usize>(
    p: &BearingParams,
    peak0: f64,
    sol: &LocalSolution<NX, ND, Extra>,
    u: G::Plane,
    past_critical: bool,
) -> limits::TrialMeasures {
    let x = sol.x.as_slice();
    let e0 = x[G::quantity(Quantity::CentroidalStrain).0];
    let tilt = G::Plane::read(unknown::<G>(x, Quantity::Tilt)).magnitude();
    limits::TrialMeasures {
        lateral: u.magnitude(),
        axial: sol.extra.axial_force(),
        cavitated: sol.extra.section.regime.0 != 0,
        past_critical,
        peak_strain: peak0.max(p.section().outer_strain(e0, tilt).max(0.0)),
    }
}

/// The rubber cannot shorten by more than its own thickness: a solution with a centroidal
/// strain `ε0 < −1` (`v = −Tr·ε0`, `docs/theory.md` §4) lies outside the model's range
/// (`docs/reliability.md` §2), whatever the step.
fn check_compression(field: &'static str, eps0: f64) -> Result<(), StepError> {
    within(
        field,
        eps0,
        -1.0,
        f64::INFINITY,
        "eps0 >= -1: the rubber shortened by at most its thickness",
    )
}

/// Writes a solved trial into a record whose history block holds the committed one
/// ([`Geometry::record`]): the fibres' memory first (`ε_max ← max(ε_max, ε)` for fibres
/// past cavitation; skipped when no fibre can be), then the fixed part with the thermal
/// state `(rise, time)`.
pub(crate) fn record_trial<G: Trial<NX, ND>, const NX: usize, const ND: usize>(
    p: &BearingParams,
    sol: &Solution<NX, ND>,
    state1: &mut [f64],
) {
    let x = &sol.local.x;
    let eps0 = x[G::quantity(Quantity::CentroidalStrain).0];
    let phi = G::Plane::read(unknown::<G>(x.as_slice(), Quantity::Tilt)).planar();
    let section = p.section();
    let peak = if section.peak_strain_bound(eps0, phi.norm()) > section.law().eps_c {
        section.update_history(G::THREE_D, eps0, &phi, &mut state1[G::FIXED_LEN..])
    } else {
        sol.peak0
    };
    let sens = &sol.local.sensitivities;
    State::<G, &mut [f64]>::view_mut(state1).set_fixed(&sol.d, x, sens, sol.thermal, peak);
}

/// The virgin point `X = 0, d = 0` (an exact solution of the bearing equations), its
/// linearization and its condensed sensitivities `dX/dd` (the initial tangent).
pub(crate) fn virgin_linearization<
    S,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    hist: &S::History,
) -> Result<(Linearization<NX, ND, S::Extra>, SMatrix<f64, NX, ND>), StepError>
where
    S: LocalSystem<NX, NM, NL, ND>,
{
    let mut lin = Linearization::default();
    sys.linearize_into(&SVector::zeros(), &SVector::zeros(), hist, &mut lin)?;
    let dx = crate::solve::condense(sys, &lin).ok_or(StepError::InvalidState(
        "the virgin Jacobian of this parameter set is singular",
    ))?;
    Ok((lin, dx))
}

/// The virgin state of a geometry (`Geometry::initial_step`): the record of zero
/// deformation and unknowns with the sensitivities `dX/dd` of the virgin point, an empty
/// memory, zero forces and the initial tangent.
pub(crate) fn initial_step_of<G: Trial<NX, ND>, const NX: usize, const ND: usize>(
    p: &BearingParams,
) -> Result<Step<G>, StepError> {
    let zero = G::Plane::read(&[0.0; 2]);
    let hist = History {
        u0: zero,
        z0: zero,
        springs: SpringHistory::VIRGIN,
        thermal: ThermalHistory::default(),
    };
    let (lin, dx) = G::virgin(p, &hist)?;
    let mut state = State::zeroed(p);
    State::<G, &mut [f64]>::view_mut(state.as_flat_mut()).set_fixed(
        &SVector::zeros(),
        &SVector::zeros(),
        &dx,
        (0.0, 0.0),
        0.0,
    );
    Ok(Step {
        state,
        forces: G::Forces::default(),
        tangent: Some(G::tangent(&dx, &lin.extra)),
        report: StepReport {
            substeps: 1,
            ..StepReport::default()
        },
    })
}

/// A report from a converged local solve.
pub(crate) fn report_of<const NX: usize, const ND: usize, E>(
    p: &BearingParams,
    sol: &LocalSolution<NX, ND, E>,
    regime: Regime,
    trial: &limits::TrialMeasures,
) -> StepReport {
    StepReport {
        iterations: sol.iterations,
        substeps: sol.substeps,
        residual: sol.residual,
        regime,
        past_critical: trial.past_critical,
        limits: Limits::of_trial(p, trial),
        peak_tensile_strain: trial.peak_strain,
    }
}

/// `sgn` as the regime's `i8`.
#[inline]
pub(crate) fn sign(x: f64) -> i8 {
    crate::physics::sgn(x) as i8
}

/// `Err(NonFinite)` if any entry of a tangent is not finite.
pub(crate) fn check_finite_tangent(values: &[f64]) -> Result<(), StepError> {
    match first_non_finite(values) {
        Some((_, value)) => Err(StepError::NonFinite {
            field: "tangent",
            value,
        }),
        None => Ok(()),
    }
}
