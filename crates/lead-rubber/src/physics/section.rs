//! The vertical-spring section (`docs/theory.md` §2): the axial force `N` of one set and
//! the moment `M` of both sets as functions of the centroidal strain `ε0` and the tilt
//! `φ` (a scalar `θ` in 2-D, a vector in 3-D), with their consistent partials.
//!
//! Strain at a point `r` of the section (tension positive): `ε(r) = ε0 − φ·r/l_s`. The law
//! of every point is [`TensionLaw`] (linear in compression, cavitation and the
//! post-cavitation envelope in tension, damage memory).
//!
//! Two layers, so that a virgin bearing is exactly rotation invariant and the 3-D bearing
//! reduces to the 2-D one along any azimuth:
//! * the **strips**: the `n` springs of one set, strips of the annulus across the tilt
//!   direction, with the *virgin* law. Their sums are `O(k)` in the number `k` of springs
//!   past cavitation (the elastic rest by prefix sums), exact and `M ∥ φ`;
//! * the **damage correction** over the **material fibres** that carry the memory (the
//!   strips themselves in 2-D; in 3-D the cells of an `n × n` grid over the annulus, whose
//!   rows and columns sum exactly to the strips): `Σ_k A_k·[σ(ε_k; ε_max,k) − σ_virgin(ε_k)]`,
//!   non-zero only for fibres that have cavitated and are below their largest strain.

use nalgebra::{Matrix2, Vector2};

use super::geometry::Geometry;
use super::tension::{Branch, TensionLaw, UnloadingLine};

/// The committed memory of the vertical springs (`docs/theory.md` §2): the largest
/// tensile strain of every material fibre past cavitation (0 until it cavitates), its
/// largest value, and optionally what a state determination precomputes from it once
/// instead of at every Newton iteration: the indices of the fibres that have cavitated
/// and their unloading lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringHistory<'h> {
    /// `ε_max` per material fibre (the section's order).
    pub eps_max: &'h [f64],
    /// Largest entry of `eps_max` (0 if none).
    pub peak: f64,
    /// Precomputed from `eps_max`, if present.
    pub cavitated: Option<Cavitated<'h>>,
}

/// The fibres of a memory that have cavitated (`ε_max > εc`), with their unloading lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cavitated<'h> {
    /// Their indices, increasing.
    pub fibres: &'h [u32],
    /// The unloading line of every fibre (by fibre index; unused for the others).
    pub lines: &'h [UnloadingLine],
}

impl SpringHistory<'static> {
    /// A bearing whose springs have never cavitated.
    pub const VIRGIN: SpringHistory<'static> = SpringHistory {
        eps_max: &[],
        peak: 0.0,
        cavitated: None,
    };
}

impl<'h> SpringHistory<'h> {
    /// The memory `eps_max` with its largest entry `peak`, without precomputed lines.
    pub fn new(eps_max: &'h [f64], peak: f64) -> Self {
        SpringHistory {
            eps_max,
            peak,
            cavitated: None,
        }
    }
}

/// One material fibre of the section: position `(y, z)` and area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fibre {
    /// Position `r = (y, z)`.
    pub r: Vector2<f64>,
    /// Area.
    pub area: f64,
}

/// The spring sets: strips, the material fibres of both geometries, and the law.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    law: TensionLaw,
    spring_length: f64,
    /// Strip positions `y_j` (one set), increasing.
    y: Vec<f64>,
    /// Prefix sums over strips: `p0[k] = Σ_{j<k} A_j`, `p1`: `A_j y_j`, `p2`: `A_j y_j²`.
    p0: Vec<f64>,
    p1: Vec<f64>,
    p2: Vec<f64>,
    /// The 2-D material fibres (the strips, `z = 0`).
    fibres_2d: Vec<Fibre>,
    /// The 3-D material fibres (grid cells over the annulus).
    fibres_3d: Vec<Fibre>,
    /// Largest `|r|` of the 3-D fibres (and of the strips).
    r_max: f64,
}

/// `N`, `M` of the section at `(ε0, φ)` and their partials. In 2-D only the `y`
/// components are used (`M2 = m.x`, `∂M2/∂θ = dm_dphi[(0, 0)]`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectionResponse {
    /// Axial force of one set `N = Σ A σ` (tension positive; the bearing's `P = −N`).
    pub n: f64,
    /// `∂N/∂ε0`.
    pub dn_de: f64,
    /// `∂N/∂φ`.
    pub dn_dphi: Vector2<f64>,
    /// Moment of both sets `M = −2 Σ A σ r`.
    pub m: Vector2<f64>,
    /// `∂M/∂ε0`.
    pub dm_de: Vector2<f64>,
    /// `∂M/∂φ`.
    pub dm_dphi: Matrix2<f64>,
    /// The regime, for kink detection: strips past the cavitation strain, signed by side
    /// (positive on the `y < 0` side), and fibres on a damaged branch; for the 3-D
    /// fibres of a law with memory, fibres on the envelope and on a damaged branch.
    pub regime: (i32, i32),
    /// Which fibres are on which branch, as a hash (equal patterns at two points: the
    /// same fibres on the same branches, unless two sets collide; counts alone miss one
    /// fibre entering a branch while another leaves it).
    pub pattern: u64,
}

/// Scalar sums of the virgin strips at `(ε0, ρ)` (`ρ` the signed tilt along `y`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Strips {
    n: f64,
    n_e: f64,
    n_r: f64,
    m: f64,
    m_e: f64,
    m_r: f64,
    cavitated: i32,
}

/// Sums of the damage correction over the fibres on a damaged branch, in scalars (the
/// hot loop of a damaged bearing): `Σ A·Δσ`, `Σ A·ΔE`, `Σ A·Δσ·r`, `Σ A·ΔE·r`,
/// `Σ A·ΔE·r rᵀ`, and their count.
#[derive(Debug, Clone, Copy, Default)]
struct CorrectionSums {
    s: f64,
    e: f64,
    sr: [f64; 2],
    er: [f64; 2],
    err: [f64; 3],
    count: i32,
    pattern: u64,
}

impl CorrectionSums {
    /// Adds fibre `k` on branch `code` (1 damaged, 2 envelope) with `A·Δσ`, `A·ΔE`.
    #[inline]
    fn add(&mut self, k: usize, code: u64, f: &Fibre, ads: f64, ade: f64) {
        self.pattern = self.pattern.wrapping_add(
            (k as u64 + 1)
                .wrapping_mul(code)
                .wrapping_mul(0x9E37_79B9_7F4A_7C15),
        );
        let (y, z) = (f.r.x, f.r.y);
        self.s += ads;
        self.e += ade;
        self.sr[0] += ads * y;
        self.sr[1] += ads * z;
        self.er[0] += ade * y;
        self.er[1] += ade * z;
        self.err[0] += ade * y * y;
        self.err[1] += ade * y * z;
        self.err[2] += ade * z * z;
        self.count += 1;
    }

    /// Adds the sums to the section response (strain `ε = ε0 − φ·r/l_s`).
    #[inline]
    fn apply(&self, inv_ls: f64, out: &mut SectionResponse) {
        let er = Vector2::from(self.er);
        out.n += self.s;
        out.dn_de += self.e;
        out.dn_dphi -= er * inv_ls;
        out.m -= Vector2::from(self.sr) * 2.0;
        out.dm_de -= er * 2.0;
        let [yy, yz, zz] = self.err;
        out.dm_dphi += Matrix2::new(yy, yz, yz, zz) * (2.0 * inv_ls);
        out.regime.1 += self.count;
        out.pattern = out.pattern.wrapping_add(self.pattern);
    }
}

/// Below this tilt (rad) the 3-D moment `M2(ρ)·φ/ρ` is taken as `∂M2/∂ρ·φ` (its limit;
/// the difference is `O(ρ²)`, far below the solver's tolerance), because `M2/ρ` loses
/// accuracy as `ρ → 0` once springs have cavitated.
const RHO_SMALL: f64 = 1e-7;

impl Section {
    /// The section of `geometry` with `n` springs per set (strips of exact area), spring
    /// length `l_s` and `law`.
    pub fn new(geometry: &Geometry, n: usize, spring_length: f64, law: TensionLaw) -> Self {
        let (areas, y) = geometry.spring_strips(n);
        let m = areas.len();
        let (mut p0, mut p1, mut p2) = (vec![0.0; m + 1], vec![0.0; m + 1], vec![0.0; m + 1]);
        for j in 0..m {
            p0[j + 1] = p0[j] + areas[j];
            p1[j + 1] = p1[j] + areas[j] * y[j];
            p2[j + 1] = p2[j] + areas[j] * y[j] * y[j];
        }
        // The strips are exactly symmetric; summed in mirror pairs the first moment is
        // exactly zero, so the uncavitated section has M(0) = 0 and an exactly linear
        // M(φ) (the 3-D bearing divides M2 by |φ|).
        p1[m] = (0..m / 2)
            .map(|j| areas[j] * y[j] + areas[m - 1 - j] * y[m - 1 - j])
            .sum();
        let fibres_2d: Vec<Fibre> = areas
            .iter()
            .zip(&y)
            .map(|(&area, &yj)| Fibre {
                r: Vector2::new(yj, 0.0),
                area,
            })
            .collect();
        let fibres_3d = geometry.grid_cells(n);
        let r_max = fibres_3d
            .iter()
            .chain(&fibres_2d)
            .fold(0.0f64, |a, f| a.max(f.r.norm()));
        Section {
            law,
            spring_length,
            y,
            p0,
            p1,
            p2,
            fibres_2d,
            fibres_3d,
            r_max,
        }
    }

    /// The springs' law.
    pub fn law(&self) -> &TensionLaw {
        &self.law
    }

    /// Number of springs per set.
    pub fn springs(&self) -> usize {
        self.y.len()
    }

    /// `Σ A_j y_j²` of one set.
    pub fn second_moment(&self) -> f64 {
        self.p2[self.springs()]
    }

    /// Bonded area of one set `Σ A_j`.
    pub fn area(&self) -> f64 {
        self.p0[self.springs()]
    }

    /// Axial force of the section at cavitation, `Ab·σc`.
    pub fn cavitation_capacity(&self) -> f64 {
        self.law.sigma_c * self.area()
    }

    /// The material fibres of the 2-D (`three_d = false`) or 3-D bearing.
    pub fn fibres(&self, three_d: bool) -> &[Fibre] {
        if three_d {
            &self.fibres_3d
        } else {
            &self.fibres_2d
        }
    }

    /// Spring length `l_s`.
    pub fn spring_length(&self) -> f64 {
        self.spring_length
    }

    /// The largest strain any fibre can have at `(ε0, |φ|)`: `ε0 + |φ|·r_max/l_s`.
    pub fn peak_strain_bound(&self, eps0: f64, rho: f64) -> f64 {
        eps0 + rho.abs() * self.r_max / self.spring_length
    }

    /// Sums `(Σ A, Σ A y, Σ A y²)` over the `k` springs cavitated first: the lowest `y`
    /// for `ρ ≥ 0`, the highest for `ρ < 0`.
    #[inline]
    fn yielded_sums(&self, k: usize, positive: bool) -> (f64, f64, f64) {
        let n = self.springs();
        if positive {
            (self.p0[k], self.p1[k], self.p2[k])
        } else {
            let m = n - k;
            (
                self.p0[n] - self.p0[m],
                self.p1[n] - self.p1[m],
                self.p2[n] - self.p2[m],
            )
        }
    }

    /// The virgin strips at `(ε0, ρ)`: the springs past the cavitation strain are a
    /// contiguous run at one end (their strains are monotone in `y`), each summed with the
    /// envelope; the elastic rest by prefix sums.
    #[inline]
    fn strips(&self, eps0: f64, rho: f64) -> Strips {
        let n = self.springs();
        let law = &self.law;
        let ls = self.spring_length;
        let t = rho / ls;
        let positive = t >= 0.0;
        let spring = |k: usize| if positive { k } else { n - 1 - k };
        let mut k = 0usize;
        while k < n && eps0 - t * self.y[spring(k)] > law.eps_c {
            k += 1;
        }
        let (y0, y1, y2) = self.yielded_sums(k, positive);
        let (s0, s1, s2) = (self.p0[n] - y0, self.p1[n] - y1, self.p2[n] - y2);
        let ec = law.ec;
        let mut out = Strips {
            n: ec * (eps0 * s0 - t * s1),
            n_e: ec * s0,
            n_r: -ec * s1 / ls,
            m: -2.0 * ec * (eps0 * s1 - t * s2),
            m_e: -2.0 * ec * s1,
            m_r: 2.0 * ec * s2 / ls,
            cavitated: if positive { k as i32 } else { -(k as i32) },
        };
        for i in 0..k {
            let j = spring(i);
            let (yj, aj) = (self.y[j], self.p0[j + 1] - self.p0[j]);
            let (s, e) = law.envelope(eps0 - t * yj);
            out.n += aj * s;
            out.n_e += aj * e;
            out.n_r -= aj * e * yj / ls;
            out.m -= 2.0 * aj * s * yj;
            out.m_e -= 2.0 * aj * e * yj;
            out.m_r += 2.0 * aj * e * yj * yj / ls;
        }
        out
    }

    /// The 2-D section at `(ε0, θ)` with the strips' memory `hist` (one value per strip).
    #[inline]
    pub fn respond_2d(&self, eps0: f64, theta: f64, hist: &SpringHistory<'_>) -> SectionResponse {
        let s = self.strips(eps0, theta);
        let mut out = SectionResponse {
            n: s.n,
            dn_de: s.n_e,
            dn_dphi: Vector2::new(s.n_r, 0.0),
            m: Vector2::new(s.m, 0.0),
            dm_de: Vector2::new(s.m_e, 0.0),
            dm_dphi: Matrix2::new(s.m_r, 0.0, 0.0, 0.0),
            regime: (s.cavitated, 0),
            pattern: 0,
        };
        if self.remembers(hist) {
            self.correct(
                &self.fibres_2d,
                hist,
                eps0,
                &Vector2::new(theta, 0.0),
                &mut out,
            );
        }
        out
    }

    /// The 3-D section at `(ε0, φ)` with the 3-D fibres' memory `hist`. A law without
    /// memory is integrated on the strips across the tilt direction: `M = M2(ρ)·φ/ρ`,
    /// `ρ = |φ|`, exact in direction and smooth through `φ = 0`. A law with memory is
    /// integrated on the material fibres that carry it ([`Section::fibres_3d_response`]):
    /// strips across a changing direction and fibres fixed in the section would integrate
    /// the virgin law differently, and their mismatch, whose kinks do not line up, would
    /// dominate the small slopes of damaged springs.
    #[inline]
    pub fn respond_3d(
        &self,
        eps0: f64,
        phi: &Vector2<f64>,
        hist: &SpringHistory<'_>,
    ) -> SectionResponse {
        if self.law.has_memory() {
            return self.fibres_3d_response(eps0, phi, hist);
        }
        let rho = phi.norm();
        let s = self.strips(eps0, rho);
        let (mq, mq_r) = if rho > RHO_SMALL {
            let mq = s.m / rho;
            (mq, (s.m_r - mq) / (rho * rho))
        } else {
            (s.m_r, 0.0)
        };
        // ∂(Mq·φ)/∂φ = Mq·I + (dMq/dρ)/ρ·φφᵀ; ∂N/∂φ = N_ρ·φ/ρ (N is even in ρ).
        let unit = if rho > 0.0 {
            phi / rho
        } else {
            Vector2::zeros()
        };
        SectionResponse {
            n: s.n,
            dn_de: s.n_e,
            dn_dphi: unit * s.n_r,
            m: phi * mq,
            dm_de: if rho > RHO_SMALL {
                phi * (s.m_e / rho)
            } else {
                Vector2::zeros()
            },
            dm_dphi: Matrix2::identity() * mq + phi * phi.transpose() * mq_r,
            regime: (s.cavitated, 0),
            pattern: 0,
        }
    }

    /// The 3-D section on its material fibres, `N = Σ A·σ`, `M = −2·Σ A·σ·r`: the elastic
    /// fibres by their area moments, the others by their stress. When no fibre can be past
    /// its linear limit, in closed form (`N = Ec·Ab·ε0`, `M = 2·Ec·I_s·φ/l_s` with
    /// `I_s = Σ A_j y_j²`: the grid's rows sum to the strips, so it is exactly isotropic and
    /// equal to the strips'). Regime: fibres on the envelope, fibres on a damaged branch.
    fn fibres_3d_response(
        &self,
        eps0: f64,
        phi: &Vector2<f64>,
        hist: &SpringHistory<'_>,
    ) -> SectionResponse {
        let law = &self.law;
        let (ec, inv_ls) = (law.ec, 1.0 / self.spring_length);
        let floor = law.elastic_floor();
        if self.peak_strain_bound(eps0, phi.norm()) <= floor {
            let k = 2.0 * ec * self.second_moment() * inv_ls;
            return SectionResponse {
                n: ec * self.area() * eps0,
                dn_de: ec * self.area(),
                m: phi * k,
                dm_dphi: Matrix2::identity() * k,
                ..SectionResponse::default()
            };
        }
        let lines = hist.cavitated.map(|c| c.lines);
        let (px, py) = (phi.x * inv_ls, phi.y * inv_ls);
        let mut elastic = CorrectionSums::default();
        let mut other = CorrectionSums::default();
        let mut envelope = 0;
        for (j, f) in self.fibres_3d.iter().enumerate() {
            let eps = eps0 - (px * f.r.x + py * f.r.y);
            let em = hist.eps_max.get(j).copied().unwrap_or(0.0);
            let (s, e, branch) = if eps <= floor {
                (ec * eps, ec, Branch::Elastic)
            } else {
                match lines {
                    Some(l) if em > law.eps_c && eps <= em && eps > l[j].eps_cn => {
                        let (s, e) = l[j].at(eps);
                        (s, e, Branch::Damaged)
                    }
                    Some(_) if em > law.eps_c && eps <= em => (ec * eps, ec, Branch::Elastic),
                    _ => law.stress(eps, em),
                }
            };
            let code = match branch {
                Branch::Elastic => {
                    elastic.add(j, 0, f, f.area * s, f.area * e);
                    continue;
                }
                Branch::Envelope => {
                    envelope += 1;
                    2
                }
                Branch::Damaged => 1,
            };
            other.add(j, code, f, f.area * s, f.area * e);
        }
        let damaged = other.count - envelope;
        let mut out = SectionResponse::default();
        for sums in [&elastic, &other] {
            sums.apply(inv_ls, &mut out);
        }
        out.regime = (envelope, damaged);
        out
    }

    /// Whether the memory changes the response: some fibre has cavitated and the law has
    /// memory ([`TensionLaw::has_memory`]).
    #[inline]
    fn remembers(&self, hist: &SpringHistory<'_>) -> bool {
        hist.peak > self.law.eps_c && self.law.has_memory()
    }

    /// Adds the damage correction of the fibres that have cavitated (module docs).
    fn correct(
        &self,
        fibres: &[Fibre],
        hist: &SpringHistory<'_>,
        eps0: f64,
        phi: &Vector2<f64>,
        out: &mut SectionResponse,
    ) {
        let law = &self.law;
        let inv_ls = 1.0 / self.spring_length;
        let floor = law.elastic_floor();
        let (px, py) = (phi.x * inv_ls, phi.y * inv_ls);
        let mut sums = CorrectionSums::default();
        // One fibre k with memory ε_max: its correction if it is on a damaged branch.
        let mut fibre = |k: usize, em: f64, line: Option<&UnloadingLine>| {
            let f = &fibres[k];
            let eps = eps0 - (px * f.r.x + py * f.r.y);
            // A fibre exactly at its memory (the committed point of a step that loaded
            // it) takes the unloading line's slope: one side of the kink for every unit
            // system, not the side the rounding of its strain happens to fall on.
            if eps > em || eps <= floor {
                return; // on the envelope, or elastic: the virgin law again
            }
            let line = line.copied().unwrap_or_else(|| law.unloading_line(em));
            if eps <= line.eps_cn {
                return; // elastic below the damaged cavitation strain
            }
            let (s, e) = line.at(eps);
            let (sv, ev) = law.virgin(eps);
            sums.add(k, 1, f, f.area * (s - sv), f.area * (e - ev));
        };
        match &hist.cavitated {
            Some(c) => {
                for &k in c.fibres {
                    let k = k as usize;
                    fibre(k, hist.eps_max[k], Some(&c.lines[k]));
                }
            }
            None => {
                for (k, &em) in hist.eps_max.iter().enumerate().take(fibres.len()) {
                    if em > law.eps_c {
                        fibre(k, em, None);
                    }
                }
            }
        }
        sums.apply(inv_ls, out);
    }

    /// The fibres' memory after a step to `(ε0, φ)`, in place: `ε_max ← max(ε_max, ε)`
    /// for every fibre past the cavitation strain (a value at or below `εc` would change
    /// nothing, so the memory stays 0 until a fibre cavitates). Returns the largest entry
    /// (0 if none).
    pub fn update_history(
        &self,
        three_d: bool,
        eps0: f64,
        phi: &Vector2<f64>,
        eps_max: &mut [f64],
    ) -> f64 {
        // The strain as the responses compute it, so that a fibre that set its memory
        // is exactly at it at the committed point.
        let inv_ls = 1.0 / self.spring_length;
        let (px, py) = (phi.x * inv_ls, phi.y * inv_ls);
        let eps_c = self.law.eps_c;
        let mut peak = 0.0f64;
        for (f, em) in self.fibres(three_d).iter().zip(eps_max.iter_mut()) {
            let eps = eps0 - (px * f.r.x + py * f.r.y);
            if eps > eps_c && eps > *em {
                *em = eps;
            }
            peak = peak.max(*em);
        }
        peak
    }

    /// The tensile strain of the outermost spring at `(ε0, |φ|)`, `ε0 + |φ|·y_max/l_s`
    /// (the same in 2-D and 3-D: the strips across the tilt).
    pub fn outer_strain(&self, eps0: f64, rho: f64) -> f64 {
        let y_max = self.y.last().copied().unwrap_or(0.0);
        eps0 + rho.abs() * y_max / self.spring_length
    }

    /// Axial force `N` of one set by direct summation over the 2-D fibres (reference
    /// for tests).
    pub fn direct_2d(&self, eps0: f64, theta: f64, eps_max: &[f64]) -> (f64, f64) {
        let (mut n, mut m) = (0.0, 0.0);
        for (f, &em) in self.fibres_2d.iter().zip(eps_max) {
            let (s, _, _) = self
                .law
                .stress(eps0 - theta * f.r.x / self.spring_length, em);
            n += f.area * s;
            m -= 2.0 * f.area * s * f.r.x;
        }
        (n, m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn specimen() -> Geometry {
        Geometry {
            outer_diameter: 152.0,
            inner_diameter: 30.0,
            layer_thickness: 3.0,
            layers: 20,
            shim_thickness: 3.0,
        }
    }

    fn section(kappa: f64, tail: f64, damage: f64) -> Section {
        let ec = 0.4644;
        let sigma_c = 3.24e-3;
        let law = TensionLaw {
            ec,
            sigma_c,
            eps_c: sigma_c / ec,
            kappa,
            tail,
            damage_max: damage,
            damage_rate: 1.0,
        };
        Section::new(&specimen(), 20, 150.0, law)
    }

    #[test]
    fn the_2d_section_matches_direct_sums_with_and_without_damage() {
        for (kappa, tail, damage) in [(f64::INFINITY, 0.0, 0.0), (2.0, 0.01, 0.5)] {
            let s = section(kappa, tail, damage);
            let n = s.springs();
            let ec = s.law().eps_c;
            // A history: the springs on the y < 0 side were pulled to 3..12 εc.
            let hist: Vec<f64> = (0..n)
                .map(|j| if j < 8 { (12 - j) as f64 * ec } else { 0.0 })
                .collect();
            let peak = hist.iter().cloned().fold(0.0, f64::max);
            for &theta in &[-0.2, -0.03, 0.0, 1e-5, 0.02, 0.1, 0.3] {
                for &eps0 in &[-0.05, -1e-3, 0.0, 0.5 * ec, 2.0 * ec, 20.0 * ec] {
                    let r = s.respond_2d(eps0, theta, &SpringHistory::new(&hist, peak));
                    let (nd, md) = s.direct_2d(eps0, theta, &hist);
                    assert!(
                        (r.n - nd).abs() < 1e-9 * (1.0 + nd.abs()),
                        "N {} vs {nd}",
                        r.n
                    );
                    assert!(
                        (r.m.x - md).abs() < 1e-9 * (1.0 + md.abs()),
                        "M {} vs {md}",
                        r.m.x
                    );
                }
            }
        }
    }

    #[test]
    fn the_2d_partials_match_central_differences_away_from_kinks() {
        let s = section(2.0, 0.01, 0.5);
        let n = s.springs();
        let ec = s.law().eps_c;
        let hist: Vec<f64> = (0..n)
            .map(|j| if j < 6 { 15.0 * ec } else { 0.0 })
            .collect();
        for &theta in &[-0.12, -0.031, 0.0137, 0.07, 0.21] {
            for &eps0 in &[-2e-3, 0.3 * ec, 3.0 * ec, 25.0 * ec] {
                let r = s.respond_2d(eps0, theta, &SpringHistory::new(&hist, 15.0 * ec));
                let h = 1e-7;
                let (rp, rm) = (
                    s.respond_2d(eps0, theta + h, &SpringHistory::new(&hist, 15.0 * ec)),
                    s.respond_2d(eps0, theta - h, &SpringHistory::new(&hist, 15.0 * ec)),
                );
                if rp.regime == r.regime && rm.regime == r.regime {
                    let fd = (rp.m.x - rm.m.x) / (2.0 * h);
                    assert!(
                        (fd - r.dm_dphi[(0, 0)]).abs() < 1e-6 * r.dm_dphi[(0, 0)].abs().max(1.0)
                    );
                    let fd = (rp.n - rm.n) / (2.0 * h);
                    assert!(
                        (fd - r.dn_dphi.x).abs()
                            < 1e-6 * r.dn_de.abs() * 1e-2 + 1e-6 * fd.abs().max(1e-6)
                    );
                }
                let he = 1e-9;
                let (rp, rm) = (
                    s.respond_2d(eps0 + he, theta, &SpringHistory::new(&hist, 15.0 * ec)),
                    s.respond_2d(eps0 - he, theta, &SpringHistory::new(&hist, 15.0 * ec)),
                );
                if rp.regime == r.regime && rm.regime == r.regime {
                    let fd = (rp.n - rm.n) / (2.0 * he);
                    assert!((fd - r.dn_de).abs() < 1e-6 * r.dn_de.abs().max(1.0));
                    let fd = (rp.m.x - rm.m.x) / (2.0 * he);
                    assert!((fd - r.dm_de.x).abs() < 1e-6 * r.dn_de.abs() * 100.0 + 1e-6);
                }
            }
        }
    }

    #[test]
    fn the_elastic_section_is_linear_and_symmetric() {
        let s = section(2.0, 0.0, 0.5);
        let ec = s.law().ec;
        let r = s.respond_2d(-1e-3, 1e-6, &SpringHistory::new(&[0.0; 20], 0.0));
        assert_eq!(r.regime, (0, 0));
        let k = 2.0 * ec * s.second_moment() / 150.0;
        assert!((r.dm_dphi[(0, 0)] - k).abs() < 1e-12 * k);
        assert_eq!(r.dm_de.x, 0.0);
        assert_eq!(
            s.respond_2d(-1e-3, 0.0, &SpringHistory::new(&[0.0; 20], 0.0))
                .m
                .x,
            0.0
        );
        assert!((r.n - ec * (-1e-3) * s.area()).abs() < 1e-12 * (ec * 1e-3 * s.area()));
        for &theta in &[0.01, 0.1, 0.4] {
            let a = s.respond_2d(2e-3, theta, &SpringHistory::new(&[0.0; 20], 0.0));
            let b = s.respond_2d(2e-3, -theta, &SpringHistory::new(&[0.0; 20], 0.0));
            assert!((a.m.x + b.m.x).abs() < 1e-9 * a.m.x.abs());
            assert!((a.n - b.n).abs() < 1e-12 * a.n.abs().max(1.0));
            assert_eq!(a.regime.0, -b.regime.0);
        }
    }

    #[test]
    fn the_3d_section_along_y_is_the_2d_one_and_rotates_with_the_tilt() {
        // A law without memory: the strips across the tilt.
        let s = section(f64::INFINITY, 0.01, 0.0);
        let n3 = s.fibres(true).len();
        for &(eps0, rho) in &[(-1e-3, 0.05), (1e-2, 0.02), (1e-2, 2e-6), (0.03, 0.3)] {
            let r2 = s.respond_2d(eps0, rho, &SpringHistory::new(&[0.0; 20], 0.0));
            let r3 = s.respond_3d(
                eps0,
                &Vector2::new(rho, 0.0),
                &SpringHistory::new(&vec![0.0; n3], 0.0),
            );
            assert!((r3.m.x - r2.m.x).abs() <= 1e-12 * r2.m.x.abs());
            assert!((r3.n - r2.n).abs() <= 1e-12 * r2.n.abs());
            assert!(
                (r3.dm_dphi[(0, 0)] - r2.dm_dphi[(0, 0)]).abs() <= 1e-9 * r2.dm_dphi[(0, 0)].abs()
            );
            let a = 0.7f64;
            let e = Vector2::new(a.cos(), a.sin());
            let rr = s.respond_3d(eps0, &(e * rho), &SpringHistory::new(&vec![0.0; n3], 0.0));
            assert!((rr.m - e * r2.m.x).norm() <= 1e-12 * r2.m.x.abs());
        }
        // Below RHO_SMALL the 3-D moment is ∂M2/∂ρ·φ, its limit: the 2-D sum M2 itself
        // cancels there (all springs cavitated, Σ A y σ of nearly equal σ).
        let (eps0, rho) = (1e-2, 1e-9);
        let r2 = s.respond_2d(eps0, rho, &SpringHistory::new(&[0.0; 20], 0.0));
        let r3 = s.respond_3d(
            eps0,
            &Vector2::new(rho, 0.0),
            &SpringHistory::new(&vec![0.0; n3], 0.0),
        );
        let linear = r2.dm_dphi[(0, 0)] * rho;
        assert!(
            (r3.m.x - linear).abs() <= 1e-12 * linear.abs(),
            "{} vs {linear}",
            r3.m.x
        );
        assert!(
            (r2.m.x - linear).abs() <= 1e-4 * linear.abs(),
            "{} vs {linear}",
            r2.m.x
        );
    }

    #[test]
    fn the_3d_fibres_of_a_law_with_memory_reduce_to_the_2d_strips_along_y() {
        let s = section(2.0, 0.01, 0.5);
        let ec = s.law().eps_c;
        let cells = s.fibres(true).to_vec();
        // The same memory on both: a function of y only (the grid's rows are the strips).
        let memory = |y: f64| if y < 0.0 { 12.0 * ec } else { 0.0 };
        let h2: Vec<f64> = s.fibres(false).iter().map(|f| memory(f.r.x)).collect();
        let h3: Vec<f64> = cells.iter().map(|f| memory(f.r.x)).collect();
        let peak = 12.0 * ec;
        for &(eps0, rho) in &[(-1e-3, 0.05), (3.0 * ec, 0.02), (1e-2, 1e-6), (0.03, 0.3)] {
            let r2 = s.respond_2d(eps0, rho, &SpringHistory::new(&h2, peak));
            let r3 = s.respond_3d(
                eps0,
                &Vector2::new(rho, 0.0),
                &SpringHistory::new(&h3, peak),
            );
            let tol = 1e-11 * (s.area() * s.law().sigma_c);
            assert!((r3.n - r2.n).abs() <= tol, "N {} vs {}", r3.n, r2.n);
            assert!(
                (r3.m.x - r2.m.x).abs() <= tol * 100.0,
                "M {} vs {}",
                r3.m.x,
                r2.m.x
            );
            assert!(r3.m.y.abs() <= tol * 100.0, "M_z {}", r3.m.y);
            let k = r2.dm_dphi[(0, 0)];
            assert!((r3.dm_dphi[(0, 0)] - k).abs() <= 1e-9 * k.abs());
        }
        // In the elastic range the fibres are exactly isotropic.
        let a = s.respond_3d(
            -1e-3,
            &Vector2::new(1e-4, 2e-4),
            &SpringHistory::new(&h3, 0.0),
        );
        assert!((a.dm_dphi[(0, 1)]).abs() == 0.0 && a.dm_dphi[(0, 0)] == a.dm_dphi[(1, 1)]);
    }
}
