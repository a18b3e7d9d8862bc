//! Local Newton solve of the bearing equations and the consistent tangent by static
//! condensation (MODEL.md §3).
//!
//! * The Bouc–Wen step depends only on `u` and `z`, so `z` is first solved exactly by the
//!   lead core's own safeguarded scalar solve and `F_L` set from it; rows R6–R7 then hold
//!   to round-off and Newton works on the mechanical unknowns (the Jacobian is
//!   block-triangular, so the full 7×7 step leaves `z`, `F_L` where they are).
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
//! * If Newton fails from the start guess, the increment from the committed deformation is
//!   cut into 2, 4, … `max_substeps` sub-steps, each solved from the previous one. The
//!   mechanical part has no memory and the lead step is always taken from the committed
//!   `(u0, z0)`, so sub-stepping changes only the start guess, never the answer.

use nalgebra::SMatrix;

use crate::bearing_equations::{
    Drive, DriveJacobian, LeadHistory, Linearization, NX, Unknowns, idx, linearize_into, row_scales,
};
use crate::dense::Lu;
use crate::error::StepError;
use crate::params::BearingParams;
use crate::section::SectionResponse;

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

/// A converged local state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSolution {
    /// Converged unknowns (after the final correction).
    pub x: Unknowns,
    /// Sensitivities `dX/dd` (the condensed tangent).
    pub sensitivities: DriveJacobian,
    /// Section response, `M2` corrected to first order to the returned `x`.
    pub section: SectionResponse,
    /// Bouc–Wen branch at the solution.
    pub lead_branch: i8,
    /// Newton iterations spent, over all attempts.
    pub iterations: u32,
    /// Scaled residual at the last checked iterate (before the final correction, which
    /// squares it): an upper bound of the returned solution's residual.
    pub residual: f64,
    /// Sub-steps used by the successful attempt (1 = none).
    pub substeps: u32,
}

#[derive(Debug, Clone, Copy)]
struct Failure {
    iterations: u32,
    residual: f64,
    capacity: Option<StepError>,
}

#[inline]
fn scaled_norm(r: &Unknowns, inv: &Unknowns) -> f64 {
    r.component_mul(inv).norm()
}

/// Number of mechanical unknowns `(F, s, θ, v, P)`; the lead unknowns `(F_L, z)` follow.
const NM: usize = 5;

/// Solves `J·X = B` for the bearing Jacobian, which is block upper-triangular: the lead
/// rows R6–R7 do not depend on the mechanical unknowns, and R7 not on `F_L`
/// (`J = [[A, B], [0, C]]`, `C` upper triangular). Back-substitutes the lead block, then
/// one 5×5 LU with partial pivoting of the row-equilibrated `diag(inv)·A`. Exactly the
/// solution of the full system, at a third of the cost of a dense 7×7 LU. `None` if `J`
/// is singular.
#[inline]
fn solve_block<const M: usize>(
    j: &SMatrix<f64, NX, NX>,
    b: &SMatrix<f64, NX, M>,
    inv: &Unknowns,
) -> Option<SMatrix<f64, NX, M>> {
    debug_assert!(
        (NM..NX).all(|r| (0..NM).all(|c| j[(r, c)] == 0.0)) && j[(6, 5)] == 0.0,
        "bearing Jacobian lost its block-triangular structure"
    );
    let (c55, c56, c66) = (j[(5, 5)], j[(5, 6)], j[(6, 6)]);
    if c55 == 0.0 || c66 == 0.0 {
        return None;
    }
    let mut rows = [[0.0; NM]; NM];
    for (r, row) in rows.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = j[(r, c)] * inv[r];
        }
    }
    let lu = Lu::from_rows(rows)?;
    let mut x = SMatrix::<f64, NX, M>::zeros();
    for c in 0..M {
        let z = b[(6, c)] / c66;
        let fl = (b[(5, c)] - c56 * z) / c55;
        let mut rhs = [0.0; NM];
        for (r, v) in rhs.iter_mut().enumerate() {
            *v = (b[(r, c)] - j[(r, 5)] * fl - j[(r, 6)] * z) * inv[r];
        }
        lu.solve_in_place(&mut rhs);
        for (r, v) in rhs.iter().enumerate() {
            x[(r, c)] = *v;
        }
        x[(5, c)] = fl;
        x[(6, c)] = z;
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Sets `z` and `F_L` of `x` to the exact backward-Euler lead step for `u`.
#[inline]
fn predict_lead(p: &BearingParams, x: &mut Unknowns, u: f64, hist: LeadHistory) {
    if let Some(lead) = p.lead() {
        let z = lead.solve(hist.z0, u - hist.u0);
        x[idx::Z] = z;
        x[idx::FL] = lead.force(u, z);
    } else {
        x[idx::Z] = 0.0;
        x[idx::FL] = 0.0;
    }
}

/// Newton with line search from `start`. Works in two caller-owned linearization
/// buffers that swap roles (no copies of the 7×7 Jacobian per iteration); returns the
/// converged unknowns, the index of the buffer holding their linearization, the
/// iterations and the scaled residual.
fn newton(
    p: &BearingParams,
    start: &Unknowns,
    d: Drive,
    hist: LeadHistory,
    inv: &Unknowns,
    opts: &NewtonOptions,
    bufs: &mut [Linearization; 2],
) -> Result<(Unknowns, usize, u32, f64), Failure> {
    let mut x = *start;
    predict_lead(p, &mut x, d.u, hist);
    let mut cur = 0usize;
    linearize_into(p, &x, d, hist, &mut bufs[0]).map_err(|e| Failure {
        iterations: 0,
        residual: f64::INFINITY,
        capacity: Some(e),
    })?;
    let mut r = scaled_norm(&bufs[0].residual, inv);
    let mut last_capacity = None;
    for it in 0..=opts.max_iterations {
        if r <= opts.tolerance {
            return Ok((x, cur, it, r));
        }
        if it == opts.max_iterations || !r.is_finite() {
            break;
        }
        // Row-equilibrated Newton step: (D J) Δx = −D R.
        let lin = &bufs[cur];
        let Some(dx) = solve_block(&lin.jacobian, &(-lin.residual), inv) else {
            return Err(Failure {
                iterations: it,
                residual: r,
                capacity: None,
            });
        };
        // Backtracking line search on the scaled residual.
        let next = 1 - cur;
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_backtracks {
            let xt = x + dx * lambda;
            let th = xt[idx::THETA];
            if th.abs() < 0.49 * std::f64::consts::PI && xt.iter().all(|v| v.is_finite()) {
                match linearize_into(p, &xt, d, hist, &mut bufs[next]) {
                    Ok(()) => {
                        let rt = scaled_norm(&bufs[next].residual, inv);
                        if rt <= (1.0 - 1e-4 * lambda) * r || rt <= opts.tolerance {
                            accepted = Some((xt, rt));
                            break;
                        }
                    }
                    Err(e) => last_capacity = Some(e),
                }
            }
            lambda *= 0.5;
        }
        let Some((xt, rt)) = accepted else {
            return Err(Failure {
                iterations: it + 1,
                residual: r,
                capacity: last_capacity,
            });
        };
        x = xt;
        cur = next;
        r = rt;
    }
    Err(Failure {
        iterations: opts.max_iterations,
        residual: r,
        capacity: last_capacity,
    })
}

/// The finish of the module docs: one factorisation of `J(X1)` gives the tangent and the
/// final correction.
fn finish(
    x1: &Unknowns,
    lin: &Linearization,
    inv: &Unknowns,
    iterations: u32,
    residual: f64,
    substeps: u32,
) -> Option<LocalSolution> {
    let mut rhs = SMatrix::<f64, NX, 3>::zeros();
    for r in 0..NX {
        rhs[(r, 0)] = -lin.residual[r];
        rhs[(r, 1)] = -lin.drive_jacobian[(r, 0)];
        rhs[(r, 2)] = -lin.drive_jacobian[(r, 1)];
    }
    let sol = solve_block(&lin.jacobian, &rhs, inv)?;
    let dx = sol.column(0).into_owned();
    let sens = sol.fixed_columns::<2>(1).into_owned();
    let mut section = lin.section;
    section.m2 += section.dm2_dtheta * dx[idx::THETA] + section.dm2_dp * dx[idx::P];
    Some(LocalSolution {
        x: x1 + dx,
        sensitivities: sens,
        section,
        lead_branch: lin.lead_branch,
        iterations,
        residual,
        substeps,
    })
}

/// Solves `R(X; d) = 0` for the trial deformation `d`, first by Newton from `start`
/// (normally the predictor from the committed state), then, if that fails, by
/// sub-stepping from the committed unknowns `x0` at the committed deformation `d0`, with
/// line search throughout (module docs).
pub fn solve(
    p: &BearingParams,
    start: &Unknowns,
    x0: &Unknowns,
    d0: Drive,
    d: Drive,
    hist: LeadHistory,
    opts: &NewtonOptions,
) -> Result<LocalSolution, StepError> {
    let inv = row_scales(p).map(|s| 1.0 / s);
    let mut total = 0u32;
    let mut best = f64::INFINITY;
    let mut capacity = None;
    let mut bufs = [Linearization::default(), Linearization::default()];
    match newton(p, start, d, hist, &inv, opts, &mut bufs) {
        Ok((x, cur, it, r)) => {
            if let Some(sol) = finish(&x, &bufs[cur], &inv, it, r, 1) {
                return Ok(sol);
            }
        }
        Err(f) => {
            total += f.iterations;
            best = best.min(f.residual);
            capacity = capacity.or(f.capacity);
        }
    }
    let mut m = 2u32;
    let mut last_m = 1;
    while m <= opts.max_substeps {
        last_m = m;
        let mut x = *x0;
        let mut done = None;
        for i in 1..=m {
            let t = f64::from(i) / f64::from(m);
            let di = Drive {
                u: d0.u + t * (d.u - d0.u),
                w: d0.w + t * (d.w - d0.w),
            };
            match newton(p, &x, di, hist, &inv, opts, &mut bufs) {
                Ok((xi, cur, it, r)) => {
                    total += it;
                    x = xi;
                    if i == m {
                        done = Some((cur, r));
                    }
                }
                Err(f) => {
                    total += f.iterations;
                    best = best.min(f.residual);
                    capacity = capacity.or(f.capacity);
                    break;
                }
            }
        }
        if let Some(sol) = done.and_then(|(cur, r)| finish(&x, &bufs[cur], &inv, total, r, m)) {
            return Ok(sol);
        }
        m *= 2;
    }
    // A section without axial equilibrium anywhere near the target is the real cause.
    if let Some(e @ StepError::TensionCapacity { .. }) = capacity
        && !best.is_finite()
    {
        return Err(e);
    }
    Err(StepError::NoConvergence {
        iterations: total,
        substeps: last_m,
        residual: best,
        u: d.u,
        w: d.w,
    })
}

/// Static condensation (MODEL.md §3): `dX/dd = −J⁻¹·∂R/∂d` at a converged point. Rows
/// `F` and `P` of the result are the element tangent `K`. `None` if `J` is singular.
pub fn condense(p: &BearingParams, lin: &Linearization) -> Option<DriveJacobian> {
    let inv = row_scales(p).map(|s| 1.0 / s);
    solve_block(&lin.jacobian, &(-lin.drive_jacobian), &inv)
}
