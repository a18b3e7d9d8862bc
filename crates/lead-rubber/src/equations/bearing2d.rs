//! The 2-D bearing equations `R(X; u, w) = 0` (`docs/theory.md` §4) and their analytic
//! Jacobians `∂R/∂X` (7×7) and `∂R/∂d` (7×2, `d = (u, w)`), written once and used by both
//! the local Newton solve and the static condensation of the tangent.
//!
//! Unknowns `X = (F, s, θ, v, ε0, F_L, z)`: shear force, shear-spring deformation, column
//! tilt, geometric shortening, centroidal strain of the vertical springs (tension
//! positive), lead force, Bouc–Wen variable. The axial force is explicit,
//! `P = −N(ε0, θ)` (compression positive), and the rubber's axial shortening `v_p(ε0, P)`
//! is the thesis's `c_p·P` in compression and the springs' extension `−Tr·ε0` in tension
//! ([`AxialShortening`], `docs/theory.md` §4), with `h' = H − v_p`. Rows:
//! ```text
//! R1 = F cosθ + P⁺ sinθ − k_s(u)·s − F_L cosθ         (4.3) shear equilibrium along the column
//! R2 = F (h' − v) + P u − M2(ε0, θ)                   (4.4) moment equilibrium
//! R3 = s cosθ + h' sinθ − u                           (4.5) horizontal compatibility
//! R4 = h' (cosθ − 1) − s sinθ + v                     (4.6) vertical compatibility (tilt)
//! R5 = v_p + v − w                                    axial compatibility
//! R6 = F_L − α k u − (1−α) k z                        (4.6b) lead force
//! R7 = z − z0 − Δu·[1 − |z/uy|^n (β + γ sgn(zΔu))]    (4.7) backward Euler
//! ```
//! with `P⁺ = max(P, 0)` (§4: tension does not load the shear spring through the tilt).
//! Without a lead core R6 = F_L and R7 = z. The section `N`, `M2` carries the springs'
//! committed memory ([`SpringHistory`](super::SpringHistory)).

use std::cell::Cell;

use nalgebra::{SMatrix, SVector, Vector2};

use super::lead::{scaled_residual, solve_step};
use super::{AxialShortening, axial_factor, compressive_part};
use crate::error::StepError;
use crate::params::BearingParams;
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
    /// Centroidal strain `ε0` of the vertical springs (tension positive).
    pub const E0: usize = 4;
    /// Lead force `F_L`.
    pub const FL: usize = 5;
    /// Bouc–Wen variable `z`.
    pub const Z: usize = 6;
}

/// Committed history of the 2-D bearing: the lead core's `u0`, `z0` and the springs'
/// memory.
pub type History<'h> = super::History<'h, f64>;

/// Model data of a 2-D linearization (the section response, the Bouc–Wen branch).
pub type Extra2d = super::Extra;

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

impl<'h> LocalSystem<NX, 5, 2, 2> for Equations2d<'h> {
    type Extra = Extra2d;
    type History = History<'h>;

    fn row_scales(&self) -> Unknowns {
        row_scales(self.params)
    }

    fn linearize_into(
        &self,
        x: &Unknowns,
        d: &Drive,
        hist: &History<'_>,
        out: &mut Linearization,
    ) -> Result<(), StepError> {
        linearize_with(self.params, x, d, hist, out, &self.cache)
    }

    /// Sets `z` and `F_L` to the exact backward-Euler lead step for `u`.
    fn solve_lead(&self, x: &mut Unknowns, d: &Drive, hist: &History<'_>) -> Result<(), StepError> {
        let u = d[0];
        let p = self.params;
        if let Some(lead) = p.lead() {
            // The axial factor at the start's own `(ε0, θ)`.
            let pi = p.lead_axial().map_or(1.0, |a| {
                let sec = p
                    .section()
                    .respond_2d(x[idx::E0], x[idx::THETA], &hist.springs);
                a.factor(-sec.n).0
            });
            let z = solve_step(lead, p.heating(), pi, u, hist)?;
            x[idx::Z] = z;
            x[idx::FL] = lead.force(u, z);
        } else {
            x[idx::Z] = 0.0;
            x[idx::FL] = 0.0;
        }
        Ok(())
    }

    fn coupled(&self) -> bool {
        self.params.lead_axial().is_some()
    }

    fn admissible(&self, x: &Unknowns) -> bool {
        x[idx::THETA].abs() < super::TILT_LIMIT && x.iter().all(|v| v.is_finite())
    }

    fn outside_range(&self, x: &Unknowns) -> Option<StepError> {
        super::shortened_past_thickness("eps0", x[idx::E0])
    }

    fn demands_outside_range(&self, d: &Drive) -> bool {
        super::shortening_past_thickness(self.params, d[1])
    }

    fn at_range_edge(&self, x: &Unknowns) -> Option<StepError> {
        super::tilt_at_edge("theta", x[idx::THETA].abs())
    }

    /// The section's moment terms in R2 (`super::moment_terms`).
    fn hidden_terms(&self, x: &Unknowns, extra: &Extra2d) -> Unknowns {
        let mut h = Unknowns::zeros();
        h[1] = super::moment_terms(self.params, &extra.section, x[idx::E0]);
        h
    }

    fn correct_extra(&self, extra: &mut Extra2d, dx: &Unknowns) {
        let s = &mut extra.section;
        let (de, dth) = (dx[idx::E0], dx[idx::THETA]);
        s.n += s.dn_de * de + s.dn_dphi.x * dth;
        s.m.x += s.dm_de.x * de + s.dm_dphi[(0, 0)] * dth;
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
pub fn linearize_into(
    p: &BearingParams,
    x: &Unknowns,
    d: &Drive,
    hist: &History<'_>,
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
    hist: &History<'_>,
    out: &mut Linearization,
    cache: &SolveCache,
) -> Result<(), StepError> {
    let (u, w) = (d[0], d[1]);
    let (f, s, th, v, e0) = (x[idx::F], x[idx::S], x[idx::THETA], x[idx::V], x[idx::E0]);
    let der = p.derived();
    let (sn, cs) = th.sin_cos();
    let (ks, dks) = match cache.shear.get() {
        Some((uc, ks, dks)) if uc == u => (ks, dks),
        _ => {
            let (ks, dks) = p.shear_spring().stiffness(u);
            cache.shear.set(Some((u, ks, dks)));
            (ks, dks)
        }
    };
    let sec = p.section().respond_2d(e0, th, &hist.springs);
    // P = −N and its partials; P⁺ for R1; v_p and h' = H − v_p with their partials.
    let (pp, pp_e, pp_th) = (-sec.n, -sec.dn_de, -sec.dn_dphi.x);
    let (pc, dpc) = compressive_part(pp);
    let vp = AxialShortening::of(p, e0, pp, pp_e);
    let (vp_e, vp_th) = (vp.d_e, vp.d_p * pp_th);
    let hp = der.height - vp.v;

    // Every structurally non-zero entry is written below (the same set with and without a
    // lead core); the structural zeros are never touched, so `out` must come from
    // `Linearization::default()` or an earlier call (saves zeroing 63 entries per call).
    let r = &mut out.residual;
    let j = &mut out.jacobian;
    let rd = &mut out.drive_jacobian;

    // R1 (4.3)
    let fl = x[idx::FL];
    r[0] = f * cs + pc * sn - ks * s - fl * cs;
    j[(0, idx::F)] = cs;
    j[(0, idx::S)] = -ks;
    j[(0, idx::THETA)] = -f * sn + pc * cs + dpc * pp_th * sn + fl * sn;
    j[(0, idx::E0)] = dpc * pp_e * sn;
    j[(0, idx::FL)] = -cs;
    rd[(0, 0)] = -s * dks;

    // R2 (4.4)
    r[1] = f * (hp - v) + pp * u - sec.m.x;
    j[(1, idx::F)] = hp - v;
    j[(1, idx::THETA)] = -f * vp_th + pp_th * u - sec.dm_dphi[(0, 0)];
    j[(1, idx::V)] = -f;
    j[(1, idx::E0)] = -f * vp_e + pp_e * u - sec.dm_de.x;
    rd[(1, 0)] = pp;

    // R3 (4.5)
    r[2] = s * cs + hp * sn - u;
    j[(2, idx::S)] = cs;
    j[(2, idx::THETA)] = -s * sn + hp * cs - vp_th * sn;
    j[(2, idx::E0)] = -vp_e * sn;
    rd[(2, 0)] = -1.0;

    // R4 (4.6)
    r[3] = hp * (cs - 1.0) - s * sn + v;
    j[(3, idx::S)] = -sn;
    j[(3, idx::THETA)] = -hp * sn - s * cs - vp_th * (cs - 1.0);
    j[(3, idx::V)] = 1.0;
    j[(3, idx::E0)] = -vp_e * (cs - 1.0);

    // R5: v_p + v − w.
    r[4] = vp.v + v - w;
    j[(4, idx::THETA)] = vp_th;
    j[(4, idx::V)] = 1.0;
    j[(4, idx::E0)] = vp_e;
    rd[(4, 1)] = -1.0;

    let (lead_branch, lead_strength) = lead_rows(p, x, u, hist, (pp, pp_e, pp_th), out);
    out.extra = Extra2d {
        section: sec,
        lead_branch,
        lead_strength,
    };
    Ok(())
}

/// R6–R7 (4.6b, 4.7), or the identity rows `F_L = 0`, `z = 0` without a lead core;
/// `axial = (P, ∂P/∂ε0, ∂P/∂θ)` for an axial-load-dependent core (§14), whose R7 then
/// depends on `ε0` and `θ`. Returns the Bouc–Wen branch and the strength law's pieces
/// ([`Extra2d::lead_strength`]).
#[inline]
fn lead_rows(
    p: &BearingParams,
    x: &Unknowns,
    u: f64,
    hist: &History<'_>,
    axial: (f64, f64, f64),
    out: &mut Linearization,
) -> (i8, i8) {
    let (fl, z) = (x[idx::FL], x[idx::Z]);
    let r = &mut out.residual;
    let j = &mut out.jacobian;
    let rd = &mut out.drive_jacobian;
    match p.lead() {
        Some(lead) => {
            r[5] = fl - lead.force(u, z);
            j[(5, idx::FL)] = 1.0;
            j[(5, idx::Z)] = -(1.0 - lead.alpha) * lead.stiffness;
            rd[(5, 0)] = -lead.alpha * lead.stiffness;
            let (g, piece) = if p.heating().is_none() && p.lead_axial().is_none() {
                (lead.residual(z, hist.z0, u - hist.u0), 0)
            } else {
                let (pi, dpi, floored) = axial_factor(p, axial.0);
                let (g, dr_dpi, heat_piece) = scaled_residual(lead, p.heating(), pi, z, u, hist);
                j[(6, idx::E0)] = dr_dpi * dpi * axial.1;
                j[(6, idx::THETA)] = dr_dpi * dpi * axial.2;
                (g, 4 * heat_piece + floored)
            };
            r[6] = g.r;
            j[(6, idx::Z)] = g.dr_dz;
            rd[(6, 0)] = g.dr_du;
            (g.branch, piece)
        }
        None => {
            r[5] = fl;
            j[(5, idx::FL)] = 1.0;
            j[(5, idx::Z)] = 0.0;
            rd[(5, 0)] = 0.0;
            r[6] = z;
            j[(6, idx::Z)] = 1.0;
            rd[(6, 0)] = 0.0;
            (0, 0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::test_support::{parameter_sets, spring_histories};
    use crate::equations::{SpringHistory, ThermalHistory};

    /// Every entry of `∂R/∂X` and `∂R/∂d` against central differences of `R`, at points
    /// that are not solutions (the Jacobian must be right everywhere, not only at R = 0):
    /// compression, partial cavitation, full tension, with virgin and damaged springs.
    #[test]
    fn jacobians_match_central_differences() {
        let mut checked = 0;
        for (label, p) in parameter_sets() {
            let n = p.section().fibres(false).len();
            let points = [
                (
                    [3.0, 40.0, 0.2, 2.5, -0.02, 4.0, 9.0],
                    (45.0, 5.0),
                    (40.0, 8.0),
                ),
                (
                    [-5.0, -70.0, -0.35, 6.0, -0.04, -4.5, -11.0],
                    (-90.0, 9.0),
                    (-85.0, -10.0),
                ),
                (
                    [1.0, 10.0, 0.05, 0.1, 0.003, 1.0, 2.0],
                    (12.0, -0.2),
                    (20.0, 6.0),
                ),
                (
                    [8.0, 100.0, 0.6, 15.0, -0.001, 5.0, 12.4],
                    (140.0, 20.0),
                    (141.0, 12.3),
                ),
                (
                    [0.5, 5.0, 0.02, 0.3, 0.08, 0.2, 1.0],
                    (6.0, -5.0),
                    (5.0, 0.5),
                ),
            ];
            let (fs, ls) = (p.force_scale(), p.length_scale());
            let lz = p.lead().map_or(ls, |c| c.yield_displacement);
            for (eps_max, peak) in spring_histories(&p, n) {
                for (xv, (u, w), (u0, z0)) in points {
                    let hist = History {
                        u0,
                        z0,
                        springs: SpringHistory::new(&eps_max, peak),
                        thermal: ThermalHistory {
                            rise0: 40.0,
                            t0: 3.0,
                            dt: 0.02,
                        },
                    };
                    let skipped = crate::equations::test_support::assert_jacobians_match_fd(
                        &label,
                        &Unknowns::from(xv),
                        &Drive::new(u, w),
                        &crate::equations::test_support::FdScales {
                            rows: &row_scales(&p),
                            cols: &[fs, ls, 1.0, ls, 0.01, fs, lz],
                            length: ls,
                        },
                        |x, d| {
                            let mut out = Linearization::default();
                            linearize_into(&p, x, d, &hist, &mut out).unwrap();
                            out
                        },
                        |e| e.kink(&p),
                    );
                    checked += NX + 2 - skipped;
                }
            }
        }
        // 4 parameter sets × 3 histories × 5 points × 9 columns; kinks skip a few.
        assert!(checked > 480, "only {checked} columns checked");
    }
}
