//! The 2-D bearing equations `R(X; u, w) = 0` (`docs/theory.md` §4) and their analytic Jacobians
//! `∂R/∂X` (7×7) and `∂R/∂d` (7×2, `d = (u, w)`), written once and used by both the local
//! Newton solve and the static condensation of the tangent.
//!
//! Unknowns `X = (F, s, θ, v, P, F_L, z)`: shear force, shear-spring deformation, column
//! tilt, geometric shortening, axial force (compression positive), lead force, Bouc–Wen
//! variable. Rows:
//! ```text
//! R1 = F cosθ + P sinθ − k_s(u)·s − F_L cosθ          (4.3) shear equilibrium along the column
//! R2 = F (h' − v) + P u − M2(θ, P)                    (4.4) moment equilibrium
//! R3 = s cosθ + h' sinθ − u                           (4.5) horizontal compatibility
//! R4 = h' (cosθ − 1) − s sinθ + v                     (4.6) vertical compatibility (tilt)
//! R5 = v_p(P) + v − w                                 axial compatibility (P is an unknown)
//! R6 = F_L − α k u − (1−α) k z                        (4.6b) lead force
//! R7 = z − z0 − Δu·[1 − |z/uy|^n (β + γ sgn(zΔu))]    (4.7) backward Euler
//! ```
//! with `v_p = P·Tr/(Ab·Ec)` and `h' = H − v_p`. Without a lead core R6 = F_L and R7 = z.

use std::cell::Cell;

use nalgebra::{SMatrix, SVector, Vector2};

use crate::error::StepError;
use crate::params::BearingParams;
use crate::physics::section::SectionResponse;
use crate::solve::{Linearization as GenericLinearization, LocalSystem};

/// Number of local unknowns.
pub const NX: usize = 7;
/// Local unknown vector `X`.
pub type Unknowns = SVector<f64, NX>;
/// `∂R/∂X`.
pub type Jacobian = SMatrix<f64, NX, NX>;
/// `∂R/∂d` with `d = (u, w)`.
pub type DriveJacobian = SMatrix<f64, NX, 2>;
/// Deformations `d = (u, w)`: lateral, and vertical shortening (compression positive).
pub type Drive = Vector2<f64>;
/// Residual and Jacobians of the 2-D bearing at one point.
pub type Linearization = GenericLinearization<NX, 2, Extra2d>;

/// Positions of the unknowns in [`Unknowns`].
pub mod idx {
    /// Shear force `F`.
    pub const F: usize = 0;
    /// Shear-spring deformation `s`.
    pub const S: usize = 1;
    /// Column tilt `θ`.
    pub const THETA: usize = 2;
    /// Geometric shortening `v`.
    pub const V: usize = 3;
    /// Axial force `P` (compression positive).
    pub const P: usize = 4;
    /// Lead force `F_L`.
    pub const FL: usize = 5;
    /// Bouc–Wen variable `z`.
    pub const Z: usize = 6;
}

/// Committed history of the lead core: `u0`, `z0` at the last commit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeadHistory {
    /// Committed lateral deformation.
    pub u0: f64,
    /// Committed Bouc–Wen variable.
    pub z0: f64,
}

/// Model data of a 2-D linearization: the section response and the Bouc–Wen branch
/// (used by the outputs and to recognise kinks).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Extra2d {
    /// `M2` and its partials at `(θ, P)`.
    pub section: SectionResponse,
    /// Bouc–Wen branch `sgn(z·Δu)` (0 without lead).
    pub lead_branch: i8,
}

/// The 2-D bearing of `docs/theory.md` §4 as a [`LocalSystem`], with the cache of one
/// solve.
#[derive(Debug)]
pub struct Equations2d<'a> {
    params: &'a BearingParams,
    cache: SolveCache,
}

impl<'a> Equations2d<'a> {
    /// The system of `params`, with an empty cache.
    pub fn new(params: &'a BearingParams) -> Self {
        Equations2d {
            params,
            cache: SolveCache::default(),
        }
    }
}

impl LocalSystem<NX, 5, 2, 2> for Equations2d<'_> {
    type Extra = Extra2d;
    type History = LeadHistory;

    fn row_scales(&self) -> Unknowns {
        row_scales(self.params)
    }

    fn linearize_into(
        &self,
        x: &Unknowns,
        d: &Drive,
        hist: &LeadHistory,
        out: &mut Linearization,
    ) -> Result<(), StepError> {
        linearize_with(self.params, x, d, hist, out, &self.cache)
    }

    /// Sets `z` and `F_L` to the exact backward-Euler lead step for `u`.
    fn solve_lead(&self, x: &mut Unknowns, d: &Drive, hist: &LeadHistory) -> Result<(), StepError> {
        let u = d[0];
        if let Some(lead) = self.params.lead() {
            let z = lead.solve(hist.z0, u - hist.u0);
            x[idx::Z] = z;
            x[idx::FL] = lead.force(u, z);
        } else {
            x[idx::Z] = 0.0;
            x[idx::FL] = 0.0;
        }
        Ok(())
    }

    fn admissible(&self, x: &Unknowns) -> bool {
        x[idx::THETA].abs() < 0.49 * std::f64::consts::PI && x.iter().all(|v| v.is_finite())
    }

    fn correct_extra(&self, extra: &mut Extra2d, dx: &Unknowns) {
        let s = &mut extra.section;
        s.m2 += s.dm2_dtheta * dx[idx::THETA] + s.dm2_dp * dx[idx::P];
    }
}

/// Nominal magnitudes of the residual rows (force, moment, lengths), used to scale the
/// convergence test and to equilibrate the rows before factorisation.
pub fn row_scales(p: &BearingParams) -> Unknowns {
    let f = p.force_scale();
    let l = p.length_scale();
    let h = p.derived().height;
    let lz = p.lead().map_or(l, |c| c.yield_displacement);
    Unknowns::from([f, f * h, l, l, l, f, lz])
}

/// Evaluates `R`, `∂R/∂X` and `∂R/∂d` at `x` (`docs/theory.md` §4) into a caller-owned
/// buffer (the hot path: no copies). `out` must be a buffer from
/// `Linearization::default()` or an earlier call (structural zeros are not rewritten).
/// Fails only when the section has no axial equilibrium at this `(θ, P)`
/// ([`StepError::TensionCapacity`]); on error `out` is left unspecified.
pub fn linearize_into(
    p: &BearingParams,
    x: &Unknowns,
    d: &Drive,
    hist: &LeadHistory,
    out: &mut Linearization,
) -> Result<(), StepError> {
    linearize_with(p, x, d, hist, out, &SolveCache::default())
}

/// What stays valid between the evaluations of one local solve: the shear spring at the
/// last `u` (it depends on `u` only, which is fixed during a solve). Saves two `tanh`
/// per state determination.
#[derive(Debug, Default)]
pub struct SolveCache {
    shear: Cell<Option<(f64, f64, f64)>>,
}

fn linearize_with(
    p: &BearingParams,
    x: &Unknowns,
    d: &Drive,
    hist: &LeadHistory,
    out: &mut Linearization,
    cache: &SolveCache,
) -> Result<(), StepError> {
    let (u, w) = (d[0], d[1]);
    let (f, s, th, v, pp, fl, z) = (
        x[idx::F],
        x[idx::S],
        x[idx::THETA],
        x[idx::V],
        x[idx::P],
        x[idx::FL],
        x[idx::Z],
    );
    let der = p.derived();
    let cp = der.axial_flexibility;
    let (sn, cs) = th.sin_cos();
    let hp = der.height - cp * pp; // h' = H − v_p(P)
    let (ks, dks) = match cache.shear.get() {
        Some((uc, ks, dks)) if uc == u => (ks, dks),
        _ => {
            let (ks, dks) = p.shear_spring().stiffness(u);
            cache.shear.set(Some((u, ks, dks)));
            (ks, dks)
        }
    };
    let sec = p.section().respond(th, pp)?;

    // Every structurally non-zero entry is written below (the same set with and without a
    // lead core); the structural zeros are never touched, so `out` must come from
    // `Linearization::default()` or an earlier call (saves zeroing 63 entries per call).
    let r = &mut out.residual;
    let j = &mut out.jacobian;
    let rd = &mut out.drive_jacobian;

    // R1 (4.3)
    r[0] = f * cs + pp * sn - ks * s - fl * cs;
    j[(0, idx::F)] = cs;
    j[(0, idx::S)] = -ks;
    j[(0, idx::THETA)] = -f * sn + pp * cs + fl * sn;
    j[(0, idx::P)] = sn;
    j[(0, idx::FL)] = -cs;
    rd[(0, 0)] = -s * dks;

    // R2 (4.4); ∂h'/∂P = −c_p.
    r[1] = f * (hp - v) + pp * u - sec.m2;
    j[(1, idx::F)] = hp - v;
    j[(1, idx::THETA)] = -sec.dm2_dtheta;
    j[(1, idx::V)] = -f;
    j[(1, idx::P)] = -f * cp + u - sec.dm2_dp;
    rd[(1, 0)] = pp;

    // R3 (4.5)
    r[2] = s * cs + hp * sn - u;
    j[(2, idx::S)] = cs;
    j[(2, idx::THETA)] = -s * sn + hp * cs;
    j[(2, idx::P)] = -cp * sn;
    rd[(2, 0)] = -1.0;

    // R4 (4.6)
    r[3] = hp * (cs - 1.0) - s * sn + v;
    j[(3, idx::S)] = -sn;
    j[(3, idx::THETA)] = -hp * sn - s * cs;
    j[(3, idx::V)] = 1.0;
    j[(3, idx::P)] = -cp * (cs - 1.0);

    // R5: v_p(P) + v − w
    r[4] = cp * pp + v - w;
    j[(4, idx::V)] = 1.0;
    j[(4, idx::P)] = cp;
    rd[(4, 1)] = -1.0;

    let lead_branch = match p.lead() {
        Some(lead) => {
            // R6 (4.6b)
            r[5] = fl - lead.force(u, z);
            j[(5, idx::FL)] = 1.0;
            j[(5, idx::Z)] = -(1.0 - lead.alpha) * lead.stiffness;
            rd[(5, 0)] = -lead.alpha * lead.stiffness;
            // R7 (4.7)
            let g = lead.residual(z, hist.z0, u - hist.u0);
            r[6] = g.r;
            j[(6, idx::Z)] = g.dr_dz;
            rd[(6, 0)] = g.dr_du;
            g.branch
        }
        None => {
            r[5] = fl;
            j[(5, idx::FL)] = 1.0;
            j[(5, idx::Z)] = 0.0;
            rd[(5, 0)] = 0.0;
            r[6] = z;
            j[(6, idx::Z)] = 1.0;
            rd[(6, 0)] = 0.0;
            0
        }
    };

    out.extra = Extra2d {
        section: sec,
        lead_branch,
    };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every entry of `∂R/∂X` and `∂R/∂d` against central differences of `R`, at points
    /// that are not solutions (the Jacobian must be right everywhere, not only at R = 0).
    #[test]
    fn jacobians_match_central_differences() {
        for preset in crate::params::PRESETS {
            let p = BearingParams::preset(preset).unwrap();
            let points = [
                (
                    [3.0, 40.0, 0.2, 2.5, 150.0, 4.0, 9.0],
                    (45.0, 5.0),
                    (40.0, 8.0),
                ),
                (
                    [-5.0, -70.0, -0.35, 6.0, 300.0, -4.5, -11.0],
                    (-90.0, 9.0),
                    (-85.0, -10.0),
                ),
                (
                    [1.0, 10.0, 0.05, 0.1, -20.0, 1.0, 2.0],
                    (12.0, -0.2),
                    (20.0, 6.0),
                ),
                (
                    [8.0, 100.0, 0.6, 15.0, 356.0, 5.0, 12.4],
                    (140.0, 20.0),
                    (141.0, 12.3),
                ),
            ];
            let (fs, ls) = (p.force_scale(), p.length_scale());
            let lz = p.lead().map_or(ls, |c| c.yield_displacement);
            for (xv, (u, w), (u0, z0)) in points {
                let hist = LeadHistory { u0, z0 };
                super::super::assert_jacobians_match_fd(
                    preset,
                    &Unknowns::from(xv),
                    &Drive::new(u, w),
                    &super::super::FdScales {
                        rows: &row_scales(&p),
                        cols: &[fs, ls, 1.0, ls, fs, fs, lz],
                        length: ls,
                    },
                    |x, d| {
                        let mut out = Linearization::default();
                        linearize_into(&p, x, d, &hist, &mut out).unwrap();
                        out
                    },
                    |e| e.section.yielded,
                );
            }
        }
    }
}
