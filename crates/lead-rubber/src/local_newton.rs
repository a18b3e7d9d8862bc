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
//! * If Newton fails from the start guess, the increment from the committed deformation is
//!   cut into 2, 4, … `max_substeps` sub-steps, each solved from the previous one. The
//!   mechanical part has no memory and the lead step is always taken from the committed
//!   `(u0, z0)`, so sub-stepping changes only the start guess, never the answer.
//! * Tangent: `dX/dd = −J⁻¹·∂R/∂d` from the Jacobian at the converged point.

use nalgebra::SMatrix;

use crate::bearing_equations::{
    Drive, DriveJacobian, LeadHistory, Linearization, NX, Unknowns, idx, linearize, row_scales,
};
use crate::error::StepError;
use crate::params::BearingParams;

/// Controls of the local solve. The defaults suit every bearing size because the
/// residual is scaled by the bearing's own force and length scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Converged when the scaled residual norm is below this.
    pub tolerance: f64,
    /// Also accepted when the scaled residual is below this and has stopped decreasing
    /// (round-off floor).
    pub stagnation_tolerance: f64,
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
            tolerance: 1e-12,
            stagnation_tolerance: 1e-8,
            max_iterations: 30,
            max_backtracks: 30,
            max_substeps: 64,
        }
    }
}

/// A converged local state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSolution {
    /// Converged unknowns.
    pub x: Unknowns,
    /// Residual and Jacobians at `x` (for the condensation).
    pub lin: Linearization,
    /// Newton iterations spent, over all attempts.
    pub iterations: u32,
    /// Final scaled residual.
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

fn newton(
    p: &BearingParams,
    start: &Unknowns,
    d: Drive,
    hist: LeadHistory,
    inv: &Unknowns,
    opts: &NewtonOptions,
) -> Result<(Unknowns, Linearization, u32, f64), Failure> {
    let mut x = *start;
    predict_lead(p, &mut x, d.u, hist);
    let mut lin = linearize(p, &x, d, hist).map_err(|e| Failure {
        iterations: 0,
        residual: f64::INFINITY,
        capacity: Some(e),
    })?;
    let mut r = scaled_norm(&lin.residual, inv);
    let mut previous = f64::INFINITY;
    let mut last_capacity = None;
    for it in 0..=opts.max_iterations {
        if r <= opts.tolerance || (r <= opts.stagnation_tolerance && r > 0.25 * previous) {
            return Ok((x, lin, it, r));
        }
        if it == opts.max_iterations || !r.is_finite() {
            break;
        }
        // Row-equilibrated Newton step: (D J) Δx = −D R.
        let js = SMatrix::<f64, NX, NX>::from_diagonal(inv) * lin.jacobian;
        let rhs = -lin.residual.component_mul(inv);
        let Some(dx) = js.lu().solve(&rhs) else {
            return Err(Failure {
                iterations: it,
                residual: r,
                capacity: None,
            });
        };
        // Backtracking line search on the scaled residual.
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_backtracks {
            let xt = x + dx * lambda;
            let th = xt[idx::THETA];
            if th.abs() < 0.49 * std::f64::consts::PI && xt.iter().all(|v| v.is_finite()) {
                match linearize(p, &xt, d, hist) {
                    Ok(lt) => {
                        let rt = scaled_norm(&lt.residual, inv);
                        if rt <= (1.0 - 1e-4 * lambda) * r || rt <= opts.tolerance {
                            accepted = Some((xt, lt, rt));
                            break;
                        }
                    }
                    Err(e) => last_capacity = Some(e),
                }
            }
            lambda *= 0.5;
        }
        let Some((xt, lt, rt)) = accepted else {
            return Err(Failure {
                iterations: it + 1,
                residual: r,
                capacity: last_capacity,
            });
        };
        previous = r;
        x = xt;
        lin = lt;
        r = rt;
    }
    Err(Failure {
        iterations: opts.max_iterations,
        residual: r,
        capacity: last_capacity,
    })
}

/// Solves `R(X; d) = 0` from the committed unknowns `x0` (at committed deformation `d0`)
/// for the trial deformation `d`, with line search and sub-stepping (module docs).
pub fn solve(
    p: &BearingParams,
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
    match newton(p, x0, d, hist, &inv, opts) {
        Ok((x, lin, it, r)) => {
            return Ok(LocalSolution {
                x,
                lin,
                iterations: it,
                residual: r,
                substeps: 1,
            });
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
            match newton(p, &x, di, hist, &inv, opts) {
                Ok((xi, lin, it, r)) => {
                    total += it;
                    x = xi;
                    if i == m {
                        done = Some((lin, r));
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
        if let Some((lin, r)) = done {
            return Ok(LocalSolution {
                x,
                lin,
                iterations: total,
                residual: r,
                substeps: m,
            });
        }
        m *= 2;
    }
    // A section without axial equilibrium anywhere near the target is the real cause.
    if let Some(e @ StepError::TensionCapacity { .. }) = capacity {
        if !best.is_finite() {
            return Err(e);
        }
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
    let d = SMatrix::<f64, NX, NX>::from_diagonal(&inv);
    let js = d * lin.jacobian;
    let rhs = -(d * lin.drive_jacobian);
    js.lu().solve(&rhs)
}
