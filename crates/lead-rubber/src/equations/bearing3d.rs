//! The 3-D (bidirectional) bearing: the 2-D equations of `docs/theory.md` §4 written for a
//! rigid column that leans along a **tilt vector** `φ = (φ_y, φ_z)` on an isotropic
//! vertical-spring section, with a biaxial lead core (`docs/theory.md` §9).
//!
//! The column axis is `a = (cos|φ|, sin|φ|·φ̂)` (x vertical); the shear spring deforms
//! perpendicular to it, `R(φ)·(0, s)`, with `R(φ)` the rotation by `|φ|` about `e_x × φ̂`.
//! The section gives `N(ε0, φ)` and the moment vector `M(ε0, φ)` of both sets; while no
//! spring carries damage memory `M = M2(ε0, |φ|)·φ̂`, exactly rotation-invariant
//! ([`crate::physics::section`]). Written with the smooth functions `S1 = sin ρ/ρ`,
//! `C2 = (1−cos ρ)/ρ²` (`ρ = |φ|`), the equations have no singularity at `φ = 0`:
//! ```text
//! R1 = P⁺·S1·φ + G − C2·(φ·G)·φ − k_s(|u|)·s,   G = F − F_L      shear equilibrium ⟂ column
//! R2 = (h' − v)·F + P·u − M(ε0, φ)                              moment equilibrium
//! R3 = s − C2·(φ·s)·φ + h'·S1·φ − u                             horizontal compatibility
//! R4 = −h'·C2·ρ² − S1·(φ·s) + v                                 vertical compatibility
//! R5 = v_p + v − w                                              axial compatibility
//! R6 = F_L − α·k·u − (1−α)·k·z                                  lead force
//! R7 = z − z0 − Δu + |z|^(n−2)·z·(z·Δu)·ψ/uy^n                  biaxial Bouc–Wen (BE)
//! ```
//! with `P = −N`, `P⁺ = max(P, 0)`, `v_p(ε0, P)` as in 2-D and `h' = H − v_p`
//! (`docs/theory.md` §4). Along a fixed azimuth (`φ`, `s`,
//! `F`, `z` all parallel to `u`) these are the planar rows rotated, so the spatial bearing
//! reduces to the planar one.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2, Vector3};

use super::lead::{scaled_residual, solve_step};
use super::{AxialShortening, axial_factor, compressive_part};
use crate::error::StepError;
use crate::params::BearingParams;
use crate::physics::section::SectionResponse;
use crate::solve::{Linearization as GenericLinearization, LocalSystem};

/// Number of local unknowns.
pub const NX: usize = 12;
/// Local unknown vector.
pub type Unknowns = SVector<f64, NX>;
/// Deformations `d = (u_y, u_z, w)`.
pub type Drive = Vector3<f64>;
/// `∂R/∂d`.
pub type DriveJacobian = SMatrix<f64, NX, 3>;
/// Residual and Jacobians of the 3-D bearing at one point.
pub type Linearization = GenericLinearization<NX, 3, Extra3d>;

/// Positions of the unknowns (vectors take two consecutive slots, `y` then `z`).
pub mod idx {
    /// Shear force `F`.
    pub const F: usize = 0;
    /// Shear-spring deformation `s`.
    pub const S: usize = 2;
    /// Tilt vector `φ`.
    pub const PHI: usize = 4;
    /// Geometric shortening `v`.
    pub const V: usize = 6;
    /// Centroidal strain `ε0` of the vertical springs (tension positive).
    pub const E0: usize = 7;
    /// Lead force `F_L`.
    pub const FL: usize = 8;
    /// Bouc–Wen vector `z`.
    pub const Z: usize = 10;
}

/// Committed history of the 3-D bearing: the biaxial lead core's `u0`, `z0` and the
/// springs' memory (one entry per grid fibre).
pub type History<'h> = super::History<'h, Vector2<f64>>;

/// Model data of a 3-D linearization (the section response with the moment vector, the
/// Bouc–Wen branch).
pub type Extra3d = super::Extra;

/// `(S1, S3, C2, C4)`: `sin ρ/ρ`, `S1'/ρ`, `(1−cos ρ)/ρ²`, `C2'/ρ`. Below `ρ = 0.2` by
/// their Taylor series (terms to ρ¹⁴, truncation < 1e-17; the closed forms of `S3` and
/// `C4` cancel catastrophically there), above by the closed forms with
/// `1 − cos ρ = 2 sin²(ρ/2)`.
fn tilt_functions(rho: f64) -> (f64, f64, f64, f64) {
    let r2 = rho * rho;
    if rho < 0.2 {
        // sin ρ/ρ = Σ (−1)^k ρ^2k/(2k+1)!,  (1−cos ρ)/ρ² = Σ (−1)^k ρ^2k/(2k+2)!,
        // and their derivatives divided by ρ, term by term.
        let (mut s1, mut s3, mut c2, mut c4) = (0.0, 0.0, 0.0, 0.0);
        let mut pow = 1.0; // ρ^2k
        let mut fs = 1.0; // (2k+1)!
        let mut fc = 2.0; // (2k+2)!
        for k in 0..8 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            s1 += sign * pow / fs;
            c2 += sign * pow / fc;
            if k >= 1 {
                let dk = 2.0 * k as f64;
                // d/dρ ρ^2k / ρ = 2k·ρ^(2k−2)
                s3 += sign * dk * pow / r2 / fs;
                c4 += sign * dk * pow / r2 / fc;
            }
            let m = 2.0 * k as f64;
            fs *= (m + 2.0) * (m + 3.0);
            fc *= (m + 3.0) * (m + 4.0);
            pow *= r2;
        }
        if rho == 0.0 {
            return (1.0, -1.0 / 3.0, 0.5, -1.0 / 12.0);
        }
        (s1, s3, c2, c4)
    } else {
        let (s, c) = rho.sin_cos();
        let h = (0.5 * rho).sin();
        let one_minus_cos = 2.0 * h * h;
        (
            s / rho,
            (rho * c - s) / (r2 * rho),
            one_minus_cos / r2,
            (rho * s - 2.0 * one_minus_cos) / (r2 * r2),
        )
    }
}

/// Nominal magnitudes of the residual rows.
pub fn row_scales(p: &BearingParams) -> Unknowns {
    let f = p.force_scale();
    let l = p.length_scale();
    let h = p.derived().height;
    let lz = p.lead().map_or(l, |c| c.yield_displacement);
    Unknowns::from([f, f, f * h, f * h, l, l, l, l, f, f, lz, lz])
}

#[inline]
fn v2(x: &Unknowns, i: usize) -> Vector2<f64> {
    Vector2::new(x[i], x[i + 1])
}

#[inline]
fn put(j: &mut SMatrix<f64, NX, NX>, r: usize, c: usize, m: &Matrix2<f64>) {
    for a in 0..2 {
        for b in 0..2 {
            j[(r + a, c + b)] = m[(a, b)];
        }
    }
}

/// What the rows share at one point: the tilt functions, the shear spring, the section
/// and the axial force.
struct Point {
    phi: Vector2<f64>,
    rho2: f64,
    ppt: Matrix2<f64>,
    tilt: (f64, f64, f64, f64),
    /// `h' = H − v_p`.
    hp: f64,
    /// `v_p` and its total partials `dv_p/dε0`, `dv_p/dφ`.
    vp: (f64, f64, Vector2<f64>),
    sec: SectionResponse,
    /// `P`, `∂P/∂ε0`, `∂P/∂φ`.
    axial: (f64, f64, Vector2<f64>),
    /// `P⁺` and `dP⁺/dP`.
    compressive: (f64, f64),
}

impl Point {
    fn new(p: &BearingParams, x: &Unknowns, hist: &History<'_>) -> Point {
        let der = p.derived();
        let phi = v2(x, idx::PHI);
        let e0 = x[idx::E0];
        let rho = phi.norm();
        let sec = p.section().respond_3d(e0, &phi, &hist.springs);
        let pp = -sec.n;
        let vp = AxialShortening::of(p, e0, pp, -sec.dn_de);
        Point {
            phi,
            rho2: rho * rho,
            ppt: phi * phi.transpose(),
            tilt: tilt_functions(rho),
            hp: der.height - vp.v,
            vp: (vp.v, vp.d_e, -sec.dn_dphi * vp.d_p),
            axial: (pp, -sec.dn_de, -sec.dn_dphi),
            compressive: compressive_part(pp),
            sec,
        }
    }
}

/// Evaluates `R`, `∂R/∂X` and `∂R/∂d` (module docs) at `x` into `out`, a buffer from
/// `Linearization::default()` or an earlier call (structural zeros are not rewritten:
/// every structurally non-zero entry is written, the same set with and without a lead
/// core).
pub fn linearize_into(
    p: &BearingParams,
    x: &Unknowns,
    d: &Drive,
    hist: &History<'_>,
    out: &mut Linearization,
) -> Result<(), StepError> {
    let at = Point::new(p, x, hist);
    let u = Vector2::new(d[0], d[1]);
    shear_rows(p, x, &u, &at, out);
    moment_rows(x, &u, &at, out);
    compatibility_rows(x, d, &u, &at, out);
    let (lead_branch, lead_strength) = lead_rows(p, x, &u, hist, &at.axial, out);
    out.extra = Extra3d {
        section: at.sec,
        lead_branch,
        lead_strength,
    };
    Ok(())
}

/// R1: shear equilibrium perpendicular to the column.
fn shear_rows(
    p: &BearingParams,
    x: &Unknowns,
    u: &Vector2<f64>,
    at: &Point,
    out: &mut Linearization,
) {
    let eye = Matrix2::identity();
    let (f, s, fl) = (v2(x, idx::F), v2(x, idx::S), v2(x, idx::FL));
    let (phi, ppt) = (&at.phi, &at.ppt);
    let (s1, s3, c2, c4) = at.tilt;
    let (_, pp_e, pp_phi) = at.axial;
    let (pc, dpc) = at.compressive;
    let ur = u.norm();
    let (ks, dks) = p.shear_spring().stiffness(ur);
    let uhat = if ur > 0.0 { u / ur } else { Vector2::zeros() };
    let g = f - fl;
    let pg = phi.dot(&g);
    let r1 = phi * (pc * s1) + g - phi * (c2 * pg) - s * ks;
    let proj = eye - ppt * c2;
    let j = &mut out.jacobian;
    put(j, 0, idx::F, &proj);
    put(j, 0, idx::FL, &(-proj));
    put(j, 0, idx::S, &(-eye * ks));
    let d1 = (eye * s1 + ppt * s3) * pc + phi * pp_phi.transpose() * (dpc * s1)
        - ((eye * pg + phi * g.transpose()) * c2 + ppt * (c4 * pg));
    put(j, 0, idx::PHI, &d1);
    let r1e = phi * (dpc * pp_e * s1);
    let r1u = -(s * uhat.transpose()) * dks;
    for a in 0..2 {
        out.residual[a] = r1[a];
        j[(a, idx::E0)] = r1e[a];
        for b in 0..2 {
            out.drive_jacobian[(a, b)] = r1u[(a, b)];
        }
    }
}

/// R2: moment equilibrium.
fn moment_rows(x: &Unknowns, u: &Vector2<f64>, at: &Point, out: &mut Linearization) {
    let eye = Matrix2::identity();
    let f = v2(x, idx::F);
    let v = x[idx::V];
    let (pp, pp_e, pp_phi) = at.axial;
    let sec = &at.sec;
    let (_, vp_e, vp_phi) = at.vp;
    let r2 = f * (at.hp - v) + u * pp - sec.m;
    let j = &mut out.jacobian;
    put(j, 2, idx::F, &(eye * (at.hp - v)));
    put(
        j,
        2,
        idx::PHI,
        &(u * pp_phi.transpose() - f * vp_phi.transpose() - sec.dm_dphi),
    );
    let r2e = -f * vp_e + u * pp_e - sec.dm_de;
    for a in 0..2 {
        out.residual[2 + a] = r2[a];
        j[(2 + a, idx::V)] = -f[a];
        j[(2 + a, idx::E0)] = r2e[a];
        out.drive_jacobian[(2 + a, a)] = pp;
    }
}

/// R3–R5: horizontal, vertical and axial compatibility.
fn compatibility_rows(
    x: &Unknowns,
    d: &Drive,
    u: &Vector2<f64>,
    at: &Point,
    out: &mut Linearization,
) {
    let eye = Matrix2::identity();
    let s = v2(x, idx::S);
    let v = x[idx::V];
    let (phi, ppt, hp) = (&at.phi, &at.ppt, at.hp);
    let (vp, vp_e, vp_phi) = at.vp;
    let (s1, s3, c2, c4) = at.tilt;
    let ps = phi.dot(&s);
    let r = &mut out.residual;
    let j = &mut out.jacobian;
    // R3
    let r3 = s - phi * (c2 * ps) + phi * (hp * s1) - u;
    put(j, 4, idx::S, &(eye - ppt * c2));
    let d3 = -((eye * ps + phi * s.transpose()) * c2 + ppt * (c4 * ps))
        + (eye * s1 + ppt * s3) * hp
        - phi * vp_phi.transpose() * s1;
    put(j, 4, idx::PHI, &d3);
    for a in 0..2 {
        r[4 + a] = r3[a];
        j[(4 + a, idx::E0)] = -vp_e * s1 * phi[a];
        out.drive_jacobian[(4 + a, a)] = -1.0;
    }
    // R4
    r[6] = -hp * c2 * at.rho2 - s1 * ps + v;
    let d4 = -phi * (hp * (2.0 * c2 + at.rho2 * c4)) - s * s1 - phi * (ps * s3)
        + vp_phi * (c2 * at.rho2);
    for a in 0..2 {
        j[(6, idx::S + a)] = -s1 * phi[a];
        j[(6, idx::PHI + a)] = d4[a];
    }
    j[(6, idx::V)] = 1.0;
    j[(6, idx::E0)] = vp_e * c2 * at.rho2;
    // R5: v_p + v − w.
    r[7] = vp + v - d[2];
    for a in 0..2 {
        j[(7, idx::PHI + a)] = vp_phi[a];
    }
    j[(7, idx::V)] = 1.0;
    j[(7, idx::E0)] = vp_e;
    out.drive_jacobian[(7, 2)] = -1.0;
}

/// R6–R7: the biaxial lead core, or the identity rows without one; `axial = (P, ∂P/∂ε0,
/// ∂P/∂φ)` for an axial-load-dependent core (§14), whose R7 then depends on `ε0`, `φ`.
/// Returns the Bouc–Wen branch and the strength law's pieces
/// ([`Extra3d::lead_strength`]).
fn lead_rows(
    p: &BearingParams,
    x: &Unknowns,
    u: &Vector2<f64>,
    hist: &History<'_>,
    axial: &(f64, f64, Vector2<f64>),
    out: &mut Linearization,
) -> (i8, i8) {
    let eye = Matrix2::identity();
    let (fl, z) = (v2(x, idx::FL), v2(x, idx::Z));
    let r = &mut out.residual;
    let j = &mut out.jacobian;
    let rd = &mut out.drive_jacobian;
    match p.lead() {
        Some(lead) => {
            let r6 = fl - lead.force_biaxial(u, &z);
            let (g7, piece) = if p.heating().is_none() && p.lead_axial().is_none() {
                (lead.residual_biaxial(&z, &hist.z0, &(u - hist.u0)), 0)
            } else {
                let (pi, dpi, floored) = axial_factor(p, axial.0);
                let (g, dr_dpi, heat_piece) = scaled_residual(lead, p.heating(), pi, z, *u, hist);
                let through_p = dr_dpi * dpi;
                for a in 0..2 {
                    j[(10 + a, idx::E0)] = through_p[a] * axial.1;
                    for b in 0..2 {
                        j[(10 + a, idx::PHI + b)] = through_p[a] * axial.2[b];
                    }
                }
                (g, 4 * heat_piece + floored)
            };
            put(j, 8, idx::FL, &eye);
            put(
                j,
                8,
                idx::Z,
                &(-eye * ((1.0 - lead.alpha) * lead.stiffness)),
            );
            put(j, 10, idx::Z, &g7.dr_dz);
            for a in 0..2 {
                r[8 + a] = r6[a];
                r[10 + a] = g7.r[a];
                rd[(8 + a, a)] = -lead.alpha * lead.stiffness;
                for b in 0..2 {
                    rd[(10 + a, b)] = g7.dr_du[(a, b)];
                }
            }
            (g7.branch, piece)
        }
        None => {
            for a in 0..2 {
                r[8 + a] = fl[a];
                r[10 + a] = z[a];
                for b in 0..2 {
                    rd[(8 + a, b)] = 0.0;
                    rd[(10 + a, b)] = 0.0;
                }
            }
            put(j, 8, idx::FL, &eye);
            put(j, 8, idx::Z, &Matrix2::zeros());
            put(j, 10, idx::Z, &eye);
            (0, 0)
        }
    }
}

/// The 3-D bearing as a [`LocalSystem`].
#[derive(Debug, Clone, Copy)]
pub struct Equations3d<'a>(pub &'a BearingParams);

impl<'h> LocalSystem<NX, 8, 4, 3> for Equations3d<'h> {
    type Extra = Extra3d;
    type History = History<'h>;

    fn row_scales(&self) -> Unknowns {
        row_scales(self.0)
    }

    fn linearize_into(
        &self,
        x: &Unknowns,
        d: &Drive,
        hist: &History<'_>,
        out: &mut Linearization,
    ) -> Result<(), StepError> {
        linearize_into(self.0, x, d, hist, out)
    }

    fn solve_lead(&self, x: &mut Unknowns, d: &Drive, hist: &History<'_>) -> Result<(), StepError> {
        let u = Vector2::new(d[0], d[1]);
        let (z, fl) = match self.0.lead() {
            Some(lead) => {
                let p = self.0;
                // The axial factor at the start's own `(ε0, φ)`.
                let pi = p.lead_axial().map_or(1.0, |a| {
                    let sec = p
                        .section()
                        .respond_3d(x[idx::E0], &v2(x, idx::PHI), &hist.springs);
                    a.factor(-sec.n).0
                });
                let z = solve_step(lead, p.heating(), pi, u, hist)?;
                (z, lead.force_biaxial(&u, &z))
            }
            None => (Vector2::zeros(), Vector2::zeros()),
        };
        for a in 0..2 {
            x[idx::Z + a] = z[a];
            x[idx::FL + a] = fl[a];
        }
        Ok(())
    }

    fn coupled(&self) -> bool {
        self.0.lead_axial().is_some()
    }

    fn admissible(&self, x: &Unknowns) -> bool {
        v2(x, idx::PHI).norm() < super::TILT_LIMIT && x.iter().all(|v| v.is_finite())
    }

    fn outside_range(&self, x: &Unknowns) -> Option<StepError> {
        super::shortened_past_thickness("eps0", x[idx::E0])
    }

    fn demands_outside_range(&self, d: &Drive) -> bool {
        super::shortening_past_thickness(self.0, d[2])
    }

    fn at_range_edge(&self, x: &Unknowns) -> Option<StepError> {
        super::tilt_at_edge("|phi|", v2(x, idx::PHI).norm())
    }

    /// The section's moment terms in both components of R2 (`super::moment_terms`).
    fn hidden_terms(&self, x: &Unknowns, extra: &Extra3d) -> Unknowns {
        let mut h = Unknowns::zeros();
        let m = super::moment_terms(self.0, &extra.section, x[idx::E0]);
        (h[2], h[3]) = (m, m);
        h
    }

    fn correct_extra(&self, extra: &mut Extra3d, dx: &Unknowns) {
        let (dphi, de) = (v2(dx, idx::PHI), dx[idx::E0]);
        let s = &mut extra.section;
        s.n += s.dn_de * de + s.dn_dphi.dot(&dphi);
        s.m += s.dm_de * de + s.dm_dphi * dphi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::test_support::{parameter_sets, spring_histories};
    use crate::equations::{SpringHistory, ThermalHistory};

    #[test]
    fn tilt_functions_are_continuous_at_the_series_switch() {
        let a = tilt_functions(0.2 - 1e-13);
        let b = tilt_functions(0.2 + 1e-13);
        for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2), (a.3, b.3)] {
            assert!((x - y).abs() < 1e-13, "{x} {y}");
        }
        // Against the closed forms where those are accurate.
        let r = 0.15;
        let (s1, _, c2, _) = tilt_functions(r);
        assert!((s1 - f64::sin(r) / r).abs() < 1e-16);
        assert!((c2 - (1.0 - f64::cos(r)) / (r * r)).abs() < 1e-14);
        let z = tilt_functions(0.0);
        assert_eq!(z, (1.0, -1.0 / 3.0, 0.5, -1.0 / 12.0));
    }

    /// Every entry of `∂R/∂X` and `∂R/∂d` against central differences, at generic
    /// bidirectional points (not solutions), including a tiny tilt, in compression,
    /// partial cavitation and tension, with virgin and damaged fibres.
    #[test]
    fn jacobians_match_central_differences() {
        let mut checked = 0;
        for (label, p) in parameter_sets() {
            let scales = row_scales(&p);
            let (fs, ls) = (p.force_scale(), p.length_scale());
            let lz = p.lead().map_or(ls, |c| c.yield_displacement);
            let col = [fs, fs, ls, ls, 1.0, 1.0, ls, 0.01, fs, fs, lz, lz];
            let points: [([f64; 12], [f64; 3], [f64; 4]); 5] = [
                (
                    [
                        3.0, -1.0, 40.0, 10.0, 0.2, -0.05, 2.5, -0.02, 4.0, -1.0, 9.0, -3.0,
                    ],
                    [45.0, -12.0, 5.0],
                    [40.0, -10.0, 8.0, -2.0],
                ),
                (
                    [
                        -5.0, 2.0, -70.0, 30.0, -0.3, 0.15, 6.0, -0.04, -4.5, 2.0, -11.0, 4.0,
                    ],
                    [-90.0, 40.0, 9.0],
                    [-85.0, 35.0, -10.0, 5.0],
                ),
                (
                    [
                        1.0, 0.5, 10.0, 2.0, 1e-4, 3e-5, 0.1, 0.003, 1.0, 0.5, 2.0, 1.0,
                    ],
                    [12.0, 3.0, -0.2],
                    [20.0, 5.0, 6.0, 2.0],
                ),
                (
                    [
                        8.0, 3.0, 100.0, -20.0, 0.5, 0.25, 15.0, -0.001, 5.0, 1.0, 11.0, 4.0,
                    ],
                    [140.0, 60.0, 20.0],
                    [141.0, 59.0, 11.5, 4.0],
                ),
                (
                    [
                        0.5, -0.2, 5.0, -2.0, 0.02, -0.01, 0.3, 0.08, 0.2, 0.1, 1.0, -0.5,
                    ],
                    [6.0, -2.0, -5.0],
                    [5.0, -1.5, 0.5, -0.2],
                ),
            ];
            let n = p.section().fibres(true).len();
            for (hi, (eps_max, peak)) in spring_histories(&p, n).into_iter().enumerate() {
                for (pi, (xv, dv, hv)) in points.into_iter().enumerate() {
                    let label = format!("{label} history {hi} point {pi}");
                    let hist = History {
                        u0: Vector2::new(hv[0], hv[1]),
                        z0: Vector2::new(hv[2], hv[3]),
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
                        &Drive::from(dv),
                        &crate::equations::test_support::FdScales {
                            rows: &scales,
                            cols: &col,
                            length: ls,
                        },
                        |x, d| {
                            let mut out = Linearization::default();
                            linearize_into(&p, x, d, &hist, &mut out).unwrap();
                            out
                        },
                        |e| e.kink(&p),
                    );
                    checked += NX + 3 - skipped;
                }
            }
        }
        // 4 parameter sets × 3 histories × 5 points × 15 columns; kinks skip a few.
        assert!(checked > 800, "only {checked} columns checked");
    }
}
