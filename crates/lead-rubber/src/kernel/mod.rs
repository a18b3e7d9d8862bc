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
//! determination does — predictor, local solve, record, finiteness checks — is written
//! once here ([`solve_trial`], [`virgin_linearization`]).

mod bearing2d;
mod bearing3d;
mod state;

use std::fmt::Debug;

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::error::{StepError, first_non_finite};
use crate::params::BearingParams;
use crate::solve::{Linearization, LocalSolution, LocalSystem, NewtonOptions};

pub use bearing2d::{Bearing2d, Forces2d, Input2d, Tangent2d};
pub use bearing3d::{Bearing3d, Forces3d, Input3d, Tangent3d};
pub use state::State;

/// State record of the 2-D bearing (23 values, [`Bearing2d`]).
pub type State2d = State<Bearing2d>;
/// State record of the 3-D bearing (51 values, [`Bearing3d`]).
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
    /// Length of the flat state record, `ND + NX·(1 + ND)`.
    const STATE_LEN: usize;
    /// Names of the record's entries, in order.
    const STATE_NAMES: &'static [&'static str];
    /// Message of a record of the wrong length.
    const STATE_LENGTH_MESSAGE: &'static str;
    /// Names of the deformations (`u, w` or `u_y, u_z, w`).
    const INPUT_NAMES: &'static [&'static str];
    /// Storage of the flat record (`[f64; STATE_LEN]`).
    type Flat: Copy + Debug + PartialEq + Send + Sync + AsRef<[f64]> + AsMut<[f64]>;
    /// Trial deformations.
    type Input: Copy + Debug + PartialEq + Send + Sync;
    /// The deformations of an input as values (`[f64; ND]`).
    type Deformation: Copy + Debug + AsRef<[f64]>;
    /// Forces of the basic system.
    type Forces: Copy + Debug + PartialEq + Send + Sync;
    /// Tangent of the basic forces with respect to the deformations.
    type Tangent: Copy + Debug + PartialEq + Send + Sync;

    /// An all-zero record.
    fn zero_flat() -> Self::Flat;
    /// `(offset, length)` of a named quantity among the unknowns.
    fn quantity(q: Quantity) -> (usize, usize);
    /// Range checks of a finite record (tilt below π/2).
    fn admissible(state: &State<Self>) -> Result<(), StepError>;
    /// The input a record was solved for.
    fn input_of(state: &State<Self>) -> Self::Input;
    /// The deformations of an input, `(u, w)` or `(u_y, u_z, w)`.
    fn deformation_of(input: &Self::Input) -> Self::Deformation;
    /// The input of deformation values (`ND` of them).
    fn input_from(d: &[f64]) -> Self::Input;
    /// Solves the trial `input` (finite) from the committed `state0` (see [`integrate`]).
    fn integrate_with(
        p: &BearingParams,
        state0: &State<Self>,
        input: &Self::Input,
        kind: TangentKind,
        opts: &NewtonOptions,
    ) -> Result<Step<Self>, StepError>;
    /// The virgin state solved exactly (every unknown zero) with the initial tangent.
    fn initial_step(p: &BearingParams) -> Result<Step<Self>, StepError>;
    /// Values of [`Geometry::lateral_stiffness`] (`[f64; 1]` or `[f64; 4]`).
    type Lateral: Copy + Debug + AsRef<[f64]>;
    /// Lateral stiffness at constant axial load, `dF/du|_P` (2-D: one value, negative
    /// past the critical point; 3-D: the 2×2 matrix `dF_i/du_j|_P`, column-major).
    fn lateral_stiffness(t: &Self::Tangent) -> Self::Lateral;
}

/// Named quantities among the local unknowns (scalars in 2-D; `(y, z)` pairs in 3-D for
/// the vector ones).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Shear force `F` (kN).
    ShearForce,
    /// Shear-spring deformation `s` (mm).
    ShearDeformation,
    /// Column tilt `θ` (2-D) or tilt vector `φ` (3-D) (rad).
    Tilt,
    /// Geometric shortening `v` (mm).
    GeometricShortening,
    /// Axial force `P` (kN, compression positive).
    AxialForce,
    /// Lead-core force `F_L` (kN).
    LeadForce,
    /// Bouc–Wen variable `z` (mm).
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
    /// Bouc–Wen branch `sgn(z·Δu)`.
    pub lead_branch: i8,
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
    /// Final scaled residual.
    pub residual: f64,
    /// Active regime (for kink detection).
    pub regime: Regime,
    /// The lateral stiffness at constant axial load (along the displacement, in 3-D) is
    /// negative: past the critical point.
    pub past_critical: bool,
}

/// Everything one state determination returns.
#[derive(Debug, Clone, Copy, PartialEq)]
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

/// The stateless kernel with default solver options: solves the trial `input` from the
/// committed `state0`. Never modifies anything; on error nothing is produced.
pub fn integrate<G: Geometry>(
    p: &BearingParams,
    state0: &State<G>,
    input: &G::Input,
    kind: TangentKind,
) -> Result<Step<G>, StepError> {
    integrate_with(p, state0, input, kind, &NewtonOptions::default())
}

/// [`integrate`] with explicit solver options.
pub fn integrate_with<G: Geometry>(
    p: &BearingParams,
    state0: &State<G>,
    input: &G::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<Step<G>, StepError> {
    if let Some((i, value)) = first_non_finite(G::deformation_of(input).as_ref()) {
        return Err(StepError::NonFinite {
            field: G::INPUT_NAMES[i],
            value,
        });
    }
    G::integrate_with(p, state0, input, kind, opts)
}

/// The virgin state of a bearing, solved exactly (undeformed, unloaded, every unknown
/// zero), with the initial (elastic) tangent, whose sensitivities are the record's
/// predictor for the first trial. Fails only for a parameter set whose virgin Jacobian
/// is singular.
pub fn initial_step<G: Geometry>(p: &BearingParams) -> Result<Step<G>, StepError> {
    G::initial_step(p)
}

/// The part of a state determination that is the same for every geometry: the
/// predictor from `state0`'s own sensitivities, the local solve (from the committed
/// unknowns when sub-stepping), and the trial record, checked.
pub(crate) fn solve_trial<
    G,
    S,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    state0: &State<G>,
    d: &SVector<f64, ND>,
    hist: &S::History,
    opts: &NewtonOptions,
) -> Result<(State<G>, LocalSolution<NX, ND, S::Extra>), StepError>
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
    let state = State::from_parts(d, &sol.x, &sol.sensitivities);
    state.check()?;
    Ok((state, sol))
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

/// A report from a converged local solve.
pub(crate) fn report_of<const NX: usize, const ND: usize, E>(
    sol: &LocalSolution<NX, ND, E>,
    regime: Regime,
    past_critical: bool,
) -> StepReport {
    StepReport {
        iterations: sol.iterations,
        substeps: sol.substeps,
        residual: sol.residual,
        regime,
        past_critical,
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
