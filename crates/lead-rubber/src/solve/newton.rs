//! Local Newton solve of the bearing equations and the consistent tangent by static
//! condensation (`docs/theory.md` §5–6), written once for the planar (7 unknowns) and the spatial
//! (12 unknowns) bearing through the [`LocalSystem`] trait.
//!
//! * The Bouc–Wen step depends only on the lateral deformation and `z`, so the lead block
//!   (`F_L`, `z`) is first solved exactly by the lead core's own solver; its rows then hold
//!   to round-off and Newton works on the mechanical unknowns (the Jacobian is block upper
//!   triangular, so the full step leaves the lead unknowns where they are).
//! * Newton on the row-equilibrated system, convergence on the scaled residual
//!   `‖D·R‖₂` with `D = 1/row_scales` (bearing force and length scales), backtracking line
//!   search on the same merit.
//! * Finish: once the scaled residual is below `tolerance` (1e-10) at an iterate `X1`,
//!   the Jacobian there is factorised once for two jobs: the tangent `dX/dd = −J⁻¹·∂R/∂d`
//!   (static condensation) and a last Newton correction `X2 = X1 − J⁻¹·R`, which takes the
//!   solution to round-off (the residual is squared). The tangent is thus the condensed
//!   Jacobian at `X1`, within `|X2 − X1| ≲ 1e-10` (scaled) of the returned solution:
//!   consistent to ~1e-10 relative, for one factorisation and one evaluation less per
//!   state determination. (At 1e-8 the offset became visible, ~2e-6, in the
//!   finite-difference check of the smallest coupling entries; 1e-10 keeps it ~1e-8.)
//!   If both attempts below stagnate within [`ROUND_OFF_SLACK`] times the residual's
//!   estimated round-off ([`at_round_off_floor`]), the final correction of their best
//!   iterate is evaluated and the better of the two points is returned with its own
//!   tangent and residual ([`finish_stagnated`]).
//! * If the damped Newton fails, an undamped one (full steps, shortened only to stay
//!   admissible) is tried from the same start: the section's many kinks can make the
//!   residual along a Newton direction a valley that the line search crawls through,
//!   which full steps jump (any root found is checked like every other).
//! * If both fail from the start guess, the increment from the committed deformation is
//!   cut into 2, 4, … `max_substeps` sub-steps, each solved from the previous one (damped,
//!   then undamped). Every history (lead, springs' memory) is taken from the committed
//!   record, so sub-stepping changes only the start guess, never the answer.

use nalgebra::{SMatrix, SVector};

use super::dense::Lu;
use crate::error::StepError;

/// Controls of the local solve. The defaults suit every bearing size because the
/// residual is scaled by the bearing's own force and length scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Converged when the scaled residual norm is below this; the final Newton correction
    /// (module docs) then squares it.
    pub tolerance: f64,
    /// Newton iterations per attempt (per sub-step).
    pub max_iterations: u32,
    /// Halvings of the step in the line search.
    pub max_backtracks: u32,
    /// Largest number of sub-steps tried (powers of two up to this).
    pub max_substeps: u32,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tolerance: 1e-10,
            max_iterations: 30,
            max_backtracks: 30,
            max_substeps: 64,
        }
    }
}

/// Residual `R(X; d)`, `∂R/∂X` and `∂R/∂d` at one point, plus model data `E` (section
/// response, branch flags) used by the outputs and to recognise kinks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearization<const NX: usize, const ND: usize, E> {
    /// `R(X; d)`.
    pub residual: SVector<f64, NX>,
    /// `∂R/∂X`.
    pub jacobian: SMatrix<f64, NX, NX>,
    /// `∂R/∂d`.
    pub drive_jacobian: SMatrix<f64, NX, ND>,
    /// Model data at this point.
    pub extra: E,
}

impl<const NX: usize, const ND: usize, E: Default> Default for Linearization<NX, ND, E> {
    fn default() -> Self {
        Linearization {
            residual: SVector::zeros(),
            jacobian: SMatrix::zeros(),
            drive_jacobian: SMatrix::zeros(),
            extra: E::default(),
        }
    }
}

/// A bearing's local equations: `NX = NM + NL` unknowns, the first `NM` mechanical, the
/// last `NL` the lead core's, driven by `ND` deformations. Unless the system is
/// [`LocalSystem::coupled`], the Jacobian must be block upper triangular: the lead rows
/// do not depend on the mechanical unknowns.
pub trait LocalSystem<const NX: usize, const NM: usize, const NL: usize, const ND: usize> {
    /// Model data carried with a linearization.
    type Extra: Copy + Default;
    /// Committed history the residual depends on (the lead core's).
    type History: Copy;
    /// Nominal magnitudes of the residual rows.
    fn row_scales(&self) -> SVector<f64, NX>;
    /// Evaluates `R`, `∂R/∂X`, `∂R/∂d` at `x` into `out` (fully overwritten).
    fn linearize_into(
        &self,
        x: &SVector<f64, NX>,
        d: &SVector<f64, ND>,
        hist: &Self::History,
        out: &mut Linearization<NX, ND, Self::Extra>,
    ) -> Result<(), StepError>;
    /// Solves the lead block exactly for deformation `d`, writing its unknowns into `x`.
    fn solve_lead(
        &self,
        x: &mut SVector<f64, NX>,
        d: &SVector<f64, ND>,
        hist: &Self::History,
    ) -> Result<(), StepError>;
    /// Whether an iterate is admissible (finite, tilt below `kernel::TILT_LIMIT`,
    /// …).
    fn admissible(&self, x: &SVector<f64, NX>) -> bool;
    /// `Some(OutOfRange)` if `x` lies at the edge of the model's range (the tilt within
    /// a small margin of its limit): the best iterate of a solve that failed there says
    /// the equilibrium lies past the range, which no cut of the step brings back.
    fn at_range_edge(&self, _x: &SVector<f64, NX>) -> Option<StepError> {
        None
    }
    /// `Some(OutOfRange)` if a root `x` lies outside the model's range (the rubber
    /// shortened past its thickness): the attempt that found it failed, and the solve
    /// goes on from other starts (a smaller sub-step may reach the physical root); only
    /// if none converges is this the solve's error.
    fn outside_range(&self, _x: &SVector<f64, NX>) -> Option<StepError> {
        None
    }
    /// Whether the deformation `d` itself asks for what a root outside the range gives
    /// (the shortening past the rubber's thickness): then such a root is the step's
    /// answer (not recoverable); otherwise it is an artefact of the step's size, and the
    /// failure is the recoverable `NoConvergence` (a host cuts the step).
    fn demands_outside_range(&self, _d: &SVector<f64, ND>) -> bool {
        true
    }
    /// Whether the lead rows depend on the mechanical unknowns (an axial-load-dependent
    /// core, `docs/theory.md` §14): then the Jacobian is factorised by the Schur
    /// complement of the mechanical block ([`SchurLu`]), and
    /// [`LocalSystem::solve_lead`] only starts the lead block.
    fn coupled(&self) -> bool {
        false
    }
    /// Carries the model data to first order through the final correction `dx`.
    fn correct_extra(&self, extra: &mut Self::Extra, dx: &SVector<f64, NX>);
    /// Per row, the magnitude of the terms the residual sums inside the model data that
    /// `|J|·|X|` does not show, for the round-off estimate ([`round_off_floor`],
    /// `docs/theory.md` §5): a sum whose terms cancel (the section's moment of springs
    /// symmetric about the axis) has a small partial but the rounding of its large terms.
    /// Zero by default.
    fn hidden_terms(&self, _x: &SVector<f64, NX>, _extra: &Self::Extra) -> SVector<f64, NX> {
        SVector::zeros()
    }
}

/// A converged local state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSolution<const NX: usize, const ND: usize, E> {
    /// Converged unknowns (after the final correction).
    pub x: SVector<f64, NX>,
    /// Sensitivities `dX/dd` (the condensed tangent).
    pub sensitivities: SMatrix<f64, NX, ND>,
    /// Model data, corrected to first order to the returned `x`.
    pub extra: E,
    /// Newton iterations spent, over all attempts.
    pub iterations: u32,
    /// Scaled residual `‖D·R‖₂`. Converged below the tolerance (`residual ≤
    /// tolerance`): the residual at `X1`, *before* the final correction, which is not
    /// evaluated (that would cost a linearization per state determination); the correction
    /// squares it up to round-off. Accepted at the round-off floor (`residual >
    /// tolerance`, a free flag for the fuzzer): the residual of the returned `x` itself,
    /// evaluated (`docs/theory.md` §5).
    pub residual: f64,
    /// Sub-steps used by the successful attempt (1 = none).
    pub substeps: u32,
}

#[derive(Debug, Clone, Copy)]
struct Failure<const NX: usize> {
    iterations: u32,
    residual: f64,
    error: Option<StepError>,
    /// The iterate of the smallest residual (`residual`).
    best: SVector<f64, NX>,
}

#[inline]
fn scaled_norm<const NX: usize>(r: &SVector<f64, NX>, inv: &SVector<f64, NX>) -> f64 {
    r.component_mul(inv).norm()
}

/// Factorisation of a block upper-triangular `J = [[A, B], [0, C]]` (`A` mechanical
/// `NM×NM`, `C` lead `NL×NL`), each diagonal block by LU with partial pivoting of its
/// row-equilibrated form `diag(inv)·block`. Solving with it is exactly solving with `J`,
/// at a fraction of the cost of a dense LU of `J`.
pub(crate) struct BlockLu<'a, const NX: usize, const NM: usize, const NL: usize> {
    j: &'a SMatrix<f64, NX, NX>,
    inv: &'a SVector<f64, NX>,
    lead: Lu<NL>,
    mech: Lu<NM>,
}

impl<'a, const NX: usize, const NM: usize, const NL: usize> BlockLu<'a, NX, NM, NL> {
    /// Factorises `j`; `None` if it is singular.
    #[inline(always)]
    pub(crate) fn new(j: &'a SMatrix<f64, NX, NX>, inv: &'a SVector<f64, NX>) -> Option<Self> {
        const { assert!(NM + NL == NX) };
        debug_assert!(
            (NM..NX).all(|r| (0..NM).all(|c| j[(r, c)] == 0.0)),
            "bearing Jacobian lost its block-triangular structure"
        );
        Some(BlockLu {
            j,
            inv,
            lead: Lu::from_rows(scaled_block(j, inv, NM, NM))?,
            mech: Lu::from_rows(scaled_block(j, inv, 0, 0))?,
        })
    }

    /// Solves `J·X = B` (lead block first, then the mechanical block); `None` if the
    /// result is not finite.
    #[inline(always)]
    pub(crate) fn solve<const M: usize>(
        &self,
        b: &SMatrix<f64, NX, M>,
    ) -> Option<SMatrix<f64, NX, M>> {
        let (j, inv) = (self.j, self.inv);
        let mut x = SMatrix::<f64, NX, M>::zeros();
        for c in 0..M {
            let mut xl = scaled_segment::<NX, M, NL>(b, inv, NM, c);
            self.lead.solve_in_place(&mut xl);
            let mut rhs = [0.0; NM];
            for (r, v) in rhs.iter_mut().enumerate() {
                let mut s = b[(r, c)];
                for (k, xk) in xl.iter().enumerate() {
                    s -= j[(r, NM + k)] * xk;
                }
                *v = s * inv[r];
            }
            self.mech.solve_in_place(&mut rhs);
            put_column(&mut x, c, &rhs, &xl);
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

/// The `R×C` block of `diag(inv)·j` at row `r0`, column `c0`, row by row.
#[inline(always)]
fn scaled_block<const NX: usize, const R: usize, const C: usize>(
    j: &SMatrix<f64, NX, NX>,
    inv: &SVector<f64, NX>,
    r0: usize,
    c0: usize,
) -> [[f64; C]; R] {
    let mut out = [[0.0; C]; R];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = j[(r0 + r, c0 + c)] * inv[r0 + r];
        }
    }
    out
}

/// Rows `r0..r0 + N` of column `c` of `diag(inv)·b`.
#[inline(always)]
fn scaled_segment<const NX: usize, const M: usize, const N: usize>(
    b: &SMatrix<f64, NX, M>,
    inv: &SVector<f64, NX>,
    r0: usize,
    c: usize,
) -> [f64; N] {
    let mut out = [0.0; N];
    for (r, v) in out.iter_mut().enumerate() {
        *v = b[(r0 + r, c)] * inv[r0 + r];
    }
    out
}

/// Writes column `c` of `x`: the mechanical unknowns `xm`, then the lead's `xl`.
#[inline(always)]
fn put_column<const NX: usize, const M: usize, const NM: usize, const NL: usize>(
    x: &mut SMatrix<f64, NX, M>,
    c: usize,
    xm: &[f64; NM],
    xl: &[f64; NL],
) {
    for (r, v) in xm.iter().chain(xl).enumerate() {
        x[(r, c)] = *v;
    }
}

/// Factorisation of a coupled `J = [[A, B], [C, D]]` (the lead rows depend on the
/// mechanical unknowns, `docs/theory.md` §14) by the Schur complement of the mechanical
/// block: `A` by LU, then `S = D − C·A⁻¹·B` (`NL×NL`) by LU, both of the
/// row-equilibrated `diag(inv)·J`, on the stack. `A` is the block [`BlockLu`] also
/// needs regular; pivoting stays within the blocks.
pub(crate) struct SchurLu<'a, const NX: usize, const NM: usize, const NL: usize> {
    j: &'a SMatrix<f64, NX, NX>,
    inv: &'a SVector<f64, NX>,
    mech: Lu<NM>,
    /// `A⁻¹·B`, column by column (the row scaling cancels in it).
    a_inv_b: [[f64; NM]; NL],
    schur: Lu<NL>,
}

impl<'a, const NX: usize, const NM: usize, const NL: usize> SchurLu<'a, NX, NM, NL> {
    /// Factorises `j`; `None` if `A` or `S` is singular.
    #[inline(always)]
    pub(crate) fn new(j: &'a SMatrix<f64, NX, NX>, inv: &'a SVector<f64, NX>) -> Option<Self> {
        const { assert!(NM + NL == NX) };
        let mech = Lu::from_rows(scaled_block(j, inv, 0, 0))?;
        let mut a_inv_b = [[0.0; NM]; NL];
        for (k, col) in a_inv_b.iter_mut().enumerate() {
            for (r, v) in col.iter_mut().enumerate() {
                *v = j[(r, NM + k)] * inv[r];
            }
            mech.solve_in_place(col);
        }
        let mut schur = [[0.0; NL]; NL];
        for (r, row) in schur.iter_mut().enumerate() {
            let i = NM + r;
            for (c, v) in row.iter_mut().enumerate() {
                let ca: f64 = (0..NM).map(|k| j[(i, k)] * a_inv_b[c][k]).sum();
                *v = (j[(i, NM + c)] - ca) * inv[i];
            }
        }
        Some(SchurLu {
            j,
            inv,
            mech,
            a_inv_b,
            schur: Lu::from_rows(schur)?,
        })
    }

    /// Solves `J·X = B`: `y = A⁻¹·b₁`, `S·x₂ = b₂ − C·y`, `x₁ = y − A⁻¹B·x₂`; `None`
    /// if the result is not finite.
    #[inline(always)]
    pub(crate) fn solve<const M: usize>(
        &self,
        b: &SMatrix<f64, NX, M>,
    ) -> Option<SMatrix<f64, NX, M>> {
        let (j, inv) = (self.j, self.inv);
        let mut x = SMatrix::<f64, NX, M>::zeros();
        for c in 0..M {
            let mut y = scaled_segment::<NX, M, NM>(b, inv, 0, c);
            self.mech.solve_in_place(&mut y);
            let mut xl = [0.0; NL];
            for (r, v) in xl.iter_mut().enumerate() {
                let i = NM + r;
                let cy: f64 = (0..NM).map(|k| j[(i, k)] * y[k]).sum();
                *v = (b[(i, c)] - cy) * inv[i];
            }
            self.schur.solve_in_place(&mut xl);
            for (r, yr) in y.iter_mut().enumerate() {
                *yr -= (0..NL).map(|k| self.a_inv_b[k][r] * xl[k]).sum::<f64>();
            }
            put_column(&mut x, c, &y, &xl);
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

/// The factorisation of a bearing Jacobian: by blocks ([`BlockLu`]) when it is block
/// upper triangular, by the Schur complement ([`SchurLu`]) when the system is coupled.
enum Factor<'a, const NX: usize, const NM: usize, const NL: usize> {
    Blocks(BlockLu<'a, NX, NM, NL>),
    Coupled(SchurLu<'a, NX, NM, NL>),
}

impl<'a, const NX: usize, const NM: usize, const NL: usize> Factor<'a, NX, NM, NL> {
    /// Factorises `j`; `None` if it is singular.
    #[inline(always)]
    fn new(coupled: bool, j: &'a SMatrix<f64, NX, NX>, inv: &'a SVector<f64, NX>) -> Option<Self> {
        if coupled {
            SchurLu::new(j, inv).map(Factor::Coupled)
        } else {
            BlockLu::new(j, inv).map(Factor::Blocks)
        }
    }

    /// Solves `J·X = B`; `None` if the result is not finite.
    #[inline(always)]
    fn solve<const M: usize>(&self, b: &SMatrix<f64, NX, M>) -> Option<SMatrix<f64, NX, M>> {
        match self {
            Factor::Blocks(lu) => lu.solve(b),
            Factor::Coupled(lu) => lu.solve(b),
        }
    }
}

/// How far above the estimate of its own round-off ([`round_off_floor`]) the residual of
/// a stagnated attempt may be for its best point to count as converged
/// ([`at_round_off_floor`], `docs/theory.md` §5). Measured over 988 stagnated
/// acceptances of a 120 s fuzz (seed 11): the returned residual is at most 12.9 times the
/// estimate (median 0.08, 99th percentile 0.81); 32 is that worst case with a margin of
/// 2.5, where the previous rule allowed 1e3 times the larger of the tolerance and the
/// estimate.
const ROUND_OFF_SLACK: f64 = 32.0;

/// How a Newton attempt globalises its steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// Backtracking line search on the scaled residual (Armijo).
    Damped,
    /// Full steps (shortened only to stay admissible): for the section's many kinks,
    /// where the residual along a Newton direction is a valley of kinks that the line
    /// search crawls through, while the undamped iteration jumps them.
    Undamped,
}

/// Newton with line search from `start`. Works in two caller-owned linearization
/// buffers that swap roles (no copies of the Jacobian per iteration); returns the
/// converged unknowns, the index of the buffer holding their linearization, the
/// iterations and the scaled residual.
#[allow(clippy::type_complexity)]
fn newton<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
    const COUPLED: bool,
>(
    sys: &S,
    start: &SVector<f64, NX>,
    d: &SVector<f64, ND>,
    hist: &S::History,
    inv: &SVector<f64, NX>,
    (opts, mode): (&NewtonOptions, Mode),
    bufs: &mut [Linearization<NX, ND, S::Extra>; 2],
) -> Result<(SVector<f64, NX>, usize, u32, f64), Failure<NX>> {
    let mut x = *start;
    let mut best = (x, f64::INFINITY);
    let fail = |iterations, best: (SVector<f64, NX>, f64), error| Failure {
        iterations,
        residual: best.1,
        error,
        best: best.0,
    };
    sys.solve_lead(&mut x, d, hist)
        .map_err(|e| fail(0, best, Some(e)))?;
    let mut cur = 0usize;
    sys.linearize_into(&x, d, hist, &mut bufs[0])
        .map_err(|e| fail(0, best, Some(e)))?;
    let mut r = scaled_norm(&bufs[0].residual, inv);
    let mut last_error = None;
    for it in 0..=opts.max_iterations {
        if r < best.1 {
            best = (x, r);
        }
        if r <= opts.tolerance {
            return match sys.outside_range(&x) {
                None => Ok((x, cur, it, r)),
                Some(e) => Err(fail(it, best, Some(e))),
            };
        }
        if it == opts.max_iterations || !r.is_finite() {
            break;
        }
        // Row-equilibrated Newton step: (D J) Δx = −D R.
        let lin = &bufs[cur];
        let step = Factor::<NX, NM, NL>::new(COUPLED, &lin.jacobian, inv)
            .and_then(|lu| lu.solve(&(-lin.residual)));
        let Some(dx) = step else {
            return Err(fail(it, best, None));
        };
        // Backtracking line search on the scaled residual (damped), or the full step
        // shortened only to stay admissible (undamped, see `solve`).
        let next = 1 - cur;
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_backtracks {
            let xt = x + dx * lambda;
            if sys.admissible(&xt) {
                match sys.linearize_into(&xt, d, hist, &mut bufs[next]) {
                    Ok(()) => {
                        let rt = scaled_norm(&bufs[next].residual, inv);
                        let descent = rt <= (1.0 - 1e-4 * lambda) * r || rt <= opts.tolerance;
                        if rt.is_finite() && (descent || mode == Mode::Undamped) {
                            accepted = Some((xt, rt));
                            break;
                        }
                    }
                    Err(e) => last_error = Some(e),
                }
            }
            lambda *= 0.5;
        }
        let Some((xt, rt)) = accepted else {
            return Err(fail(it + 1, best, last_error));
        };
        x = xt;
        cur = next;
        r = rt;
    }
    Err(fail(opts.max_iterations, best, last_error))
}

/// The finish of the module docs: one factorisation of `J(X1)` gives the tangent and the
/// final correction.
fn finish<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
    const COUPLED: bool,
>(
    sys: &S,
    x1: &SVector<f64, NX>,
    lin: &Linearization<NX, ND, S::Extra>,
    inv: &SVector<f64, NX>,
    counts: (u32, f64, u32),
) -> Option<LocalSolution<NX, ND, S::Extra>> {
    let lu = Factor::<NX, NM, NL>::new(COUPLED, &lin.jacobian, inv)?;
    let dx = lu.solve(&(-lin.residual))?;
    let sensitivities = lu.solve(&(-lin.drive_jacobian))?;
    let mut extra = lin.extra;
    sys.correct_extra(&mut extra, &dx);
    Some(LocalSolution {
        x: x1 + dx,
        sensitivities,
        extra,
        iterations: counts.0,
        residual: counts.1,
        substeps: counts.2,
    })
}

/// Whether the best iterate `stuck = (X, ‖D·R‖)` of the failed attempts at `d` lies at
/// the residual's round-off floor: `‖D·R‖ ≤ max(tolerance, ROUND_OFF_SLACK·floor)`
/// ([`round_off_floor`], `docs/theory.md` §5), and inside the range
/// ([`LocalSystem::outside_range`]). Its linearization is left in `bufs[0]`.
/// Both attempts stagnating there means no iterate of this evaluation can do better
/// (the floor lies above the tolerance where the residual's terms are far larger than
/// the row scales: a shear force of 1e5 force scales at a deformation past the
/// bearing's diameter; unknowns that vanish while terms do not, in a bearing pulled
/// straight apart). Without this, an iterate that met the tolerance once by chance would
/// leave a record from which no step converges, not even the re-solve of its own input
/// (`docs/reliability.md` §3).
fn at_round_off_floor<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    stuck: &(SVector<f64, NX>, f64),
    d: &SVector<f64, ND>,
    hist: &S::History,
    opts: &NewtonOptions,
    bufs: &mut [Linearization<NX, ND, S::Extra>; 2],
) -> bool {
    let (x, r) = *stuck;
    r.is_finite()
        && sys.outside_range(&x).is_none()
        && sys.linearize_into(&x, d, hist, &mut bufs[0]).is_ok()
        && r <= floor_limit(sys, &bufs[0], &x, d, opts)
}

/// The acceptance limit of a stagnated iterate at `x`: the tolerance or
/// [`ROUND_OFF_SLACK`] times the round-off estimate there, whichever is larger.
#[inline(never)]
fn floor_limit<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    lin: &Linearization<NX, ND, S::Extra>,
    x: &SVector<f64, NX>,
    d: &SVector<f64, ND>,
    opts: &NewtonOptions,
) -> f64 {
    let hidden = sys.hidden_terms(x, &lin.extra);
    let e = round_off_floor(lin, x, d, &hidden, &sys.row_scales());
    opts.tolerance.max(ROUND_OFF_SLACK * e)
}

/// An intermediate sub-step's stagnated iterate as the start of the next sub-step (only a
/// start: every history is the committed one, so it never enters the answer).
fn stagnated_start<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    stuck: &(SVector<f64, NX>, f64),
    d: &SVector<f64, ND>,
    hist: &S::History,
    opts: &NewtonOptions,
    bufs: &mut [Linearization<NX, ND, S::Extra>; 2],
) -> Option<(SVector<f64, NX>, usize, u32, f64)> {
    at_round_off_floor(sys, stuck, d, hist, opts, bufs).then_some((stuck.0, 0, 0, stuck.1))
}

/// The finish of a stagnated attempt (`docs/theory.md` §5): if its best iterate `X1` is
/// at the round-off floor ([`at_round_off_floor`]), the final correction `X2 = X1 −
/// J⁻¹·R` is evaluated (one linearization, on this rare path only) and the better of `X1`
/// and `X2` is returned, with the condensation *at that point* as its tangent, its own
/// model data and its own scaled residual, provided that residual is still within
/// [`floor_limit`] there. The linearization at `X1` is in `bufs[0]`.
#[allow(clippy::too_many_arguments)]
fn finish_stagnated<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
    const COUPLED: bool,
>(
    sys: &S,
    stuck: &(SVector<f64, NX>, f64),
    d: &SVector<f64, ND>,
    hist: &S::History,
    inv: &SVector<f64, NX>,
    opts: &NewtonOptions,
    bufs: &mut [Linearization<NX, ND, S::Extra>; 2],
    counts: (u32, u32),
) -> Option<LocalSolution<NX, ND, S::Extra>> {
    if !at_round_off_floor(sys, stuck, d, hist, opts, bufs) {
        return None;
    }
    let (x1, r1) = *stuck;
    let [lin1, lin2] = bufs;
    let lu1 = Factor::<NX, NM, NL>::new(COUPLED, &lin1.jacobian, inv)?;
    let x2 = x1 + lu1.solve(&(-lin1.residual))?;
    let r2 = if sys.admissible(&x2) && sys.linearize_into(&x2, d, hist, lin2).is_ok() {
        scaled_norm(&lin2.residual, inv)
    } else {
        f64::INFINITY
    };
    let (x, lin, r, sensitivities) = if r2 < r1 {
        let lu2 = Factor::<NX, NM, NL>::new(COUPLED, &lin2.jacobian, inv)?;
        (x2, &*lin2, r2, lu2.solve(&(-lin2.drive_jacobian))?)
    } else {
        (x1, &*lin1, r1, lu1.solve(&(-lin1.drive_jacobian))?)
    };
    (r <= floor_limit(sys, lin, &x, d, opts)).then_some(LocalSolution {
        x,
        sensitivities,
        extra: lin.extra,
        iterations: counts.0,
        residual: r,
        substeps: counts.1,
    })
}

/// An estimate of the scaled residual's round-off at `x`: machine epsilon times the
/// scaled magnitude of the residual's terms, `‖D·(|J|·|X| + |∂R/∂d|·|d| + h)‖₂`, with
/// `h` the terms summed inside the model data ([`LocalSystem::hidden_terms`]).
fn round_off_floor<const NX: usize, const ND: usize, E>(
    lin: &Linearization<NX, ND, E>,
    x: &SVector<f64, NX>,
    d: &SVector<f64, ND>,
    hidden: &SVector<f64, NX>,
    scales: &SVector<f64, NX>,
) -> f64 {
    let terms = lin.jacobian.abs() * x.abs() + lin.drive_jacobian.abs() * d.abs() + hidden;
    f64::EPSILON * terms.component_div(scales).norm()
}

/// Solves `R(X; d) = 0` for the trial deformation `d`, first by Newton from `start`
/// (normally the predictor from the committed state), then, if that fails, by
/// sub-stepping from the committed unknowns `x0` at the committed deformation `d0`, with
/// line search throughout (module docs).
#[allow(clippy::too_many_arguments)]
pub fn solve<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    start: &SVector<f64, NX>,
    x0: &SVector<f64, NX>,
    d0: &SVector<f64, ND>,
    d: &SVector<f64, ND>,
    hist: &S::History,
    opts: &NewtonOptions,
) -> Result<LocalSolution<NX, ND, S::Extra>, StepError> {
    // Two monomorphisations: the block-triangular one (the hot path) carries no code of
    // the coupled factorisation.
    if sys.coupled() {
        solve_with::<S, NX, NM, NL, ND, true>(sys, start, x0, d0, d, hist, opts)
    } else {
        solve_with::<S, NX, NM, NL, ND, false>(sys, start, x0, d0, d, hist, opts)
    }
}

/// [`solve`] with the factorisation fixed at compile time (`COUPLED`: the Schur complement).
#[allow(clippy::too_many_arguments)]
fn solve_with<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
    const COUPLED: bool,
>(
    sys: &S,
    start: &SVector<f64, NX>,
    x0: &SVector<f64, NX>,
    d0: &SVector<f64, ND>,
    d: &SVector<f64, ND>,
    hist: &S::History,
    opts: &NewtonOptions,
) -> Result<LocalSolution<NX, ND, S::Extra>, StepError> {
    let inv = sys.row_scales().map(|s| 1.0 / s);
    let mut total = 0u32;
    let mut best = f64::INFINITY;
    let mut error = None;
    let mut bufs = [Linearization::default(), Linearization::default()];
    // Counts a failed attempt; keeps the best iterate of the attempts at one target.
    let mut closest = (SVector::zeros(), f64::INFINITY);
    let mut outside = None;
    let mut note = |f: Failure<NX>, total: &mut u32, stuck: &mut (SVector<f64, NX>, f64)| {
        *total += f.iterations;
        best = best.min(f.residual);
        if f.residual < closest.1 {
            closest = (f.best, f.residual);
        }
        if let Some(e @ StepError::OutOfRange { .. }) = f.error {
            outside = outside.or(Some(e));
        }
        error = error.or(f.error);
        if f.residual < stuck.1 {
            *stuck = (f.best, f.residual);
        }
    };
    let mut stuck = (SVector::zeros(), f64::INFINITY);
    for mode in [Mode::Damped, Mode::Undamped] {
        match newton::<S, NX, NM, NL, ND, COUPLED>(
            sys,
            start,
            d,
            hist,
            &inv,
            (opts, mode),
            &mut bufs,
        ) {
            Ok((x, cur, it, r)) => {
                if let Some(sol) = finish::<S, NX, NM, NL, ND, COUPLED>(
                    sys,
                    &x,
                    &bufs[cur],
                    &inv,
                    (total + it, r, 1),
                ) {
                    return Ok(sol);
                }
            }
            Err(f) => note(f, &mut total, &mut stuck),
        }
    }
    if let Some(sol) = finish_stagnated::<S, NX, NM, NL, ND, COUPLED>(
        sys,
        &stuck,
        d,
        hist,
        &inv,
        opts,
        &mut bufs,
        (total, 1),
    ) {
        return Ok(sol);
    }
    let mut m = 2u32;
    let mut last_m = 1;
    while m <= opts.max_substeps {
        last_m = m;
        let mut x = *x0;
        let mut done = None;
        for i in 1..=m {
            let t = f64::from(i) / f64::from(m);
            let di = d0 + (d - d0) * t;
            let mut solved = None;
            let mut stuck = (SVector::zeros(), f64::INFINITY);
            for mode in [Mode::Damped, Mode::Undamped] {
                match newton::<S, NX, NM, NL, ND, COUPLED>(
                    sys,
                    &x,
                    &di,
                    hist,
                    &inv,
                    (opts, mode),
                    &mut bufs,
                ) {
                    Ok(ok) => {
                        solved = Some(ok);
                        break;
                    }
                    Err(f) => note(f, &mut total, &mut stuck),
                }
            }
            if solved.is_none() && i == m {
                if let Some(sol) = finish_stagnated::<S, NX, NM, NL, ND, COUPLED>(
                    sys,
                    &stuck,
                    &di,
                    hist,
                    &inv,
                    opts,
                    &mut bufs,
                    (total, m),
                ) {
                    return Ok(sol);
                }
                break;
            }
            let solved =
                solved.or_else(|| stagnated_start(sys, &stuck, &di, hist, opts, &mut bufs));
            let Some((xi, cur, it, r)) = solved else {
                break;
            };
            total += it;
            x = xi;
            if i == m {
                done = Some((cur, r));
            }
        }
        if let Some(sol) = done.and_then(|(cur, r)| {
            finish::<S, NX, NM, NL, ND, COUPLED>(sys, &x, &bufs[cur], &inv, (total, r, m))
        }) {
            return Ok(sol);
        }
        m *= 2;
    }
    // Every attempt failed, one at a root outside the range, or with its best iterate
    // at the range's edge: the equilibrium lies past it (the rubber shortened past its
    // thickness, the column rolling over), which is not recoverable.
    let outside = outside.filter(|_| sys.demands_outside_range(d));
    if let Some(e) = outside.or_else(|| sys.at_range_edge(&closest.0)) {
        return Err(e);
    }
    // A section without axial equilibrium (or a lead step without solution) anywhere
    // near the target is the real cause.
    if let Some(e) = error
        && !best.is_finite()
    {
        return Err(e);
    }
    // Lateral deformation: signed for the planar bearing, the magnitude of (u_y, u_z) for
    // the spatial one.
    let u = if ND == 2 {
        d[0]
    } else {
        d.rows(0, ND - 1).norm()
    };
    Err(StepError::NoConvergence {
        iterations: total,
        substeps: last_m,
        residual: best,
        u,
        w: d[ND - 1],
    })
}

/// Static condensation (`docs/theory.md` §5–6): `dX/dd = −J⁻¹·∂R/∂d` at a converged point. `None`
/// if `J` is singular.
pub fn condense<
    S: LocalSystem<NX, NM, NL, ND>,
    const NX: usize,
    const NM: usize,
    const NL: usize,
    const ND: usize,
>(
    sys: &S,
    lin: &Linearization<NX, ND, S::Extra>,
) -> Option<SMatrix<f64, NX, ND>> {
    let inv = sys.row_scales().map(|s| 1.0 / s);
    let rhs = -lin.drive_jacobian;
    if sys.coupled() {
        Factor::<NX, NM, NL>::new(true, &lin.jacobian, &inv)?.solve(&rhs)
    } else {
        Factor::<NX, NM, NL>::new(false, &lin.jacobian, &inv)?.solve(&rhs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One mechanical unknown `m` with `R = big·(m − 1) + noise·h(m)`, `h ∈ [0.5, 1]` a
    /// hash of `m`'s bits (an evaluation error that no iterate escapes), or, `rootless`,
    /// `R = (m − 1)² + noise` (no root: a residual stagnating far above its round-off),
    /// and a lead row `R = l` that the lead solve meets exactly. Row scales 1, so the
    /// round-off estimate at `m ≈ 1` is `ε·big`, or `ε·2|m − 1|` without a root.
    struct Noisy {
        big: f64,
        noise: f64,
        rootless: bool,
    }

    impl LocalSystem<2, 1, 1, 1> for Noisy {
        type Extra = ();
        type History = ();
        fn row_scales(&self) -> SVector<f64, 2> {
            SVector::from([1.0, 1.0])
        }
        fn linearize_into(
            &self,
            x: &SVector<f64, 2>,
            _d: &SVector<f64, 1>,
            _hist: &(),
            out: &mut Linearization<2, 1, ()>,
        ) -> Result<(), StepError> {
            let hash = x[0].to_bits().wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11;
            let h = 0.5 + 0.5 * (hash as f64) / ((1u64 << 53) as f64);
            let (r, j) = if self.rootless {
                ((x[0] - 1.0).powi(2) + self.noise, 2.0 * (x[0] - 1.0))
            } else {
                (self.big * (x[0] - 1.0) + self.noise * h, self.big)
            };
            out.residual = SVector::from([r, x[1]]);
            out.jacobian = SMatrix::from([[j, 0.0], [0.0, 1.0]]);
            out.drive_jacobian = SMatrix::zeros();
            Ok(())
        }
        fn solve_lead(
            &self,
            x: &mut SVector<f64, 2>,
            _d: &SVector<f64, 1>,
            _hist: &(),
        ) -> Result<(), StepError> {
            x[1] = 0.0;
            Ok(())
        }
        fn admissible(&self, x: &SVector<f64, 2>) -> bool {
            x.iter().all(|v| v.is_finite())
        }
        fn correct_extra(&self, _extra: &mut (), _dx: &SVector<f64, 2>) {}
    }

    fn solve_noisy(sys: &Noisy) -> Result<LocalSolution<2, 1, ()>, StepError> {
        let (x0, d) = (SVector::from([0.5, 0.0]), SVector::from([0.0]));
        solve(sys, &x0, &x0, &d, &d, &(), &NewtonOptions::default())
    }

    #[test]
    fn a_stagnated_residual_far_above_its_round_off_estimate_is_not_accepted() {
        // r ≥ 1e-9: above the tolerance and far above the estimate (the former rule
        // accepted anything up to 1e3 times the tolerance).
        let sys = Noisy {
            big: 1.0,
            noise: 1e-9,
            rootless: true,
        };
        let e = solve_noisy(&sys).unwrap_err();
        assert!(matches!(e, StepError::NoConvergence { .. }), "{e:?}");
    }

    #[test]
    fn a_state_accepted_at_the_round_off_floor_reports_its_own_residual() {
        // The estimate is ε·1e8 ≈ 2.2e-8; the residual 5e-9..1e-8 is within 32 of it.
        let sys = Noisy {
            big: 1e8,
            noise: 1e-8,
            rootless: false,
        };
        let sol = solve_noisy(&sys).unwrap();
        let mut lin = Linearization::default();
        sys.linearize_into(&sol.x, &SVector::from([0.0]), &(), &mut lin)
            .unwrap();
        let r = lin.residual.norm();
        assert!(r > NewtonOptions::default().tolerance, "{r:e}");
        assert_eq!(sol.residual, r);
    }
}
