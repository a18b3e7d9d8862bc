//! Bouc–Wen lead core (thesis §4.2, `docs/theory.md` §3), integrated by backward Euler.
//!
//! Convention (Nagarajaiah / 3D-BASIS, as in the thesis):
//! `ż = u̇·[1 − |z/uy|^n·(β + γ·sgn(u̇·z))]`, i.e.
//! `ż = u̇ − γ·|u̇|·z·|z|^(n−1)/uy^n − β·u̇·|z/uy|^n`. Park–Wen and OpenSees swap the names:
//! their `β` is our `γ` and their `γ` is our `β`. `z` has length units and saturates at
//! `z_max = uy·(β+γ)^(−1/n)` (= `uy` for the thesis's β + γ = 1). Lead force
//! `F_L = α·k·u + (1−α)·k·z` (Eq. 4.1); the lead shears with `u` and does not rotate.
//!
//! Backward Euler over the increment `Δu = u − u0` (Eq. 4.7, branch taken at the new `z`):
//! `g(z) = z − z0 − Δu·[1 − |z/uy|^n·(β + γ·sgn(z·Δu))] = 0`.
//! With `β + γ > 0` and `γ ≥ β` (enforced by parameter validation) `Δu·f(z)` is
//! non-increasing in `z`, so `g' ≥ 1`: the step has exactly one solution for any `Δu`,
//! bracketed by `z0` and the explicit Euler predictor. [`LeadCore::solve`] finds it by
//! safeguarded Newton.

use nalgebra::{Matrix2, Vector2};

use super::sgn;

/// Bouc–Wen lead core constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeadCore {
    /// Elastic stiffness `k` of the lead.
    pub stiffness: f64,
    /// Post- to pre-yield stiffness ratio `α`.
    pub alpha: f64,
    /// Yield displacement `uy`.
    pub yield_displacement: f64,
    /// Exponent `n` (> 0).
    pub exponent: f64,
    /// Shape parameter `β` (multiplies `u̇·|z|^n`).
    pub beta: f64,
    /// Shape parameter `γ` (multiplies `|u̇|·z·|z|^(n−1)`).
    pub gamma: f64,
}

/// Axial-load-dependent strength of a lead core (Ryan, Kelly & Chopra 2005,
/// `docs/theory.md` §14): the characteristic strength scales with
/// `π(P) = max(1 − exp(−P/P0), floor)`, `P` the bearing's axial compression (tension:
/// the floor, which keeps the Bouc–Wen law defined).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialStrength {
    /// `P0`: the compression at which `1 − 1/e` of the nominal strength is reached.
    pub reference_load: f64,
    /// The factor's floor (tension and small compression).
    pub floor: f64,
}

impl AxialStrength {
    /// `π(P)` and `dπ/dP`.
    #[inline]
    pub fn factor(&self, p: f64) -> (f64, f64) {
        let e = (-p / self.reference_load).exp();
        let f = 1.0 - e;
        if f > self.floor {
            (f, e / self.reference_load)
        } else {
            (self.floor, 0.0)
        }
    }
}

/// Residual `g` of the backward-Euler step (row R7 of the bearing system) and its partials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeadResidual {
    /// `g(z; u)`.
    pub r: f64,
    /// `∂g/∂z = 1 + Δu·ψ·n·|z|^(n−1)·sgn(z)/uy^n` (the thesis's Eq. 4.15 misses `1/uy^n`
    /// and `sgn(z)`).
    pub dr_dz: f64,
    /// `∂g/∂u = −[1 − |z/uy|^n·ψ]` on the current branch.
    pub dr_du: f64,
    /// `∂g/∂uy = −Δu·ψ·n·|z/uy|^n/uy` (the heated core's strength enters through `uy`).
    pub dr_duy: f64,
    /// `sgn(z·Δu)`: +1 loading, −1 unloading, 0 at `z = 0` or `Δu = 0`.
    pub branch: i8,
}

impl LeadCore {
    /// Characteristic strength `Qd = (1−α)·k·uy`.
    pub fn characteristic_strength(&self) -> f64 {
        (1.0 - self.alpha) * self.stiffness * self.yield_displacement
    }

    /// Saturation value `z_max = uy·(β+γ)^(−1/n)`.
    pub fn z_max(&self) -> f64 {
        self.yield_displacement * (self.beta + self.gamma).powf(-1.0 / self.exponent)
    }

    /// Lead force `F_L = α·k·u + (1−α)·k·z` (Eq. 4.1).
    #[inline]
    pub fn force(&self, u: f64, z: f64) -> f64 {
        self.alpha * self.stiffness * u + (1.0 - self.alpha) * self.stiffness * z
    }

    /// `x^n` for `x ≥ 0`, by multiplication for the usual integer exponents.
    #[inline]
    fn pow_n(&self, x: f64) -> f64 {
        let n = self.exponent;
        if n == 2.0 {
            x * x
        } else if n == 1.0 {
            x
        } else if n.fract() == 0.0 && n <= 16.0 {
            x.powi(n as i32)
        } else {
            x.powf(n)
        }
    }

    /// `f(z) = 1 − |z/uy|^n·(β + γ·sgn(z·Δu))` and `|z/uy|^n`, branch sign.
    #[inline]
    fn shape(&self, z: f64, du: f64) -> (f64, f64, f64) {
        let a = self.pow_n((z / self.yield_displacement).abs());
        let branch = sgn(z * du);
        let psi = self.beta + self.gamma * branch;
        (1.0 - a * psi, a, branch)
    }

    /// Residual of the backward-Euler step from `z0` over `du` at trial `z` (Eq. 4.7).
    #[inline]
    pub fn residual(&self, z: f64, z0: f64, du: f64) -> LeadResidual {
        let (f, a, branch) = self.shape(z, du);
        let psi = self.beta + self.gamma * branch;
        // d|z/uy|^n/dz = n·|z/uy|^n/z = n·|z|^(n−1)·sgn(z)/uy^n (0 at z = 0 for n ≥ 1).
        let da_dz = if z == 0.0 { 0.0 } else { self.exponent * a / z };
        LeadResidual {
            r: z - z0 - du * f,
            dr_dz: 1.0 + du * psi * da_dz,
            dr_du: -f,
            dr_duy: -du * psi * self.exponent * a / self.yield_displacement,
            branch: branch as i8,
        }
    }

    /// Solves the backward-Euler step for the new `z` (unique; see the module docs).
    pub fn solve(&self, z0: f64, du: f64) -> f64 {
        if du == 0.0 {
            return z0;
        }
        let scale = self.yield_displacement.max(z0.abs());
        let tol = 4.0 * f64::EPSILON * scale;
        // Bracket [lo, hi] between z0 and the explicit Euler predictor (g' ≥ 1).
        let z_fe = z0 + du * self.shape(z0, du).0;
        let (mut lo, mut hi) = if z_fe < z0 { (z_fe, z0) } else { (z0, z_fe) };
        let mut z = z_fe;
        for _ in 0..200 {
            let g = self.residual(z, z0, du);
            // g' ≥ 1, so |g| bounds the distance to the root.
            if g.r.abs() <= tol {
                return z;
            }
            if g.r > 0.0 {
                hi = z;
            } else {
                lo = z;
            }
            let mut next = z - g.r / g.dr_dz;
            if !(next >= lo && next <= hi && next.is_finite()) {
                next = 0.5 * (lo + hi);
            }
            if hi - lo <= tol {
                return next;
            }
            z = next;
        }
        z
    }
}

/// Residual of the biaxial backward-Euler step and its 2×2 partials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiaxialResidual {
    /// `G(z; Δu)`.
    pub r: Vector2<f64>,
    /// `∂G/∂z`.
    pub dr_dz: Matrix2<f64>,
    /// `∂G/∂u` (= `∂G/∂Δu`).
    pub dr_du: Matrix2<f64>,
    /// `∂G/∂uy = −z·n·a·q·ψ/uy`.
    pub dr_duy: Vector2<f64>,
    /// `sgn(z·Δu)`.
    pub branch: i8,
}

/// Newton iterations allowed for the biaxial lead-core step.
const BIAXIAL_ITERATIONS: u32 = 100;

/// A biaxial lead-core step that did not converge: iterations spent and the residual
/// norm reached (length units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiaxialFailure {
    /// Newton iterations spent.
    pub iterations: u32,
    /// `|G|` at the last iterate.
    pub residual: f64,
}

/// Biaxial lead core: the Park, Wen & Ang (1986) coupling written invariantly,
/// `ż = u̇ − |z|^(n−2)·z·[β·(z·u̇) + γ·|z·u̇|]/uy^n`, which is the uniaxial law of the
/// module docs along any fixed direction, depends on the motion only through `z·u̇` and
/// `|z|` (so a rotated orbit gives the rotated response, as a circular bearing must), and
/// for `n = 2` coincides with the 3D-BASIS/Park–Wen form whenever the components' signs
/// `sgn(u̇_i z_i)` agree (radial and circular orbits). Saturation `|z| = z_max` is a circle.
impl LeadCore {
    /// Backward-Euler residual `G = z − z0 − Δu + |z|^(n−2)·z·q·ψ/uy^n`, `q = z·Δu`,
    /// `ψ = β + γ·sgn(q)` (branch at the new `z`), and its partials
    /// `∂G/∂z = I + ψ·a·[q·I + z·Δuᵀ + (n−2)·q·z·zᵀ/|z|²]`, `∂G/∂Δu = −I + ψ·a·z·zᵀ`,
    /// `a = |z|^(n−2)/uy^n`.
    pub fn residual_biaxial(
        &self,
        z: &Vector2<f64>,
        z0: &Vector2<f64>,
        du: &Vector2<f64>,
    ) -> BiaxialResidual {
        let eye = Matrix2::identity();
        let m = z.norm();
        if m == 0.0 {
            return BiaxialResidual {
                r: z - z0 - du,
                dr_dz: eye,
                dr_du: -eye,
                dr_duy: Vector2::zeros(),
                branch: 0,
            };
        }
        let n = self.exponent;
        let uy = self.yield_displacement;
        // a = |z|^(n−2)/uy^n = (|z|/uy)^n/|z|².
        let a = self.pow_n(m / uy) / (m * m);
        let q = z.dot(du);
        let branch = sgn(q);
        let psi = self.beta + self.gamma * branch;
        let zzt = z * z.transpose();
        let r = z - z0 - du + z * (a * q * psi);
        let dr_dz =
            eye + (eye * q + z * du.transpose() + zzt * ((n - 2.0) * q / (m * m))) * (psi * a);
        let dr_du = -eye + zzt * (psi * a);
        BiaxialResidual {
            r,
            dr_dz,
            dr_du,
            dr_duy: z * (-n * a * q * psi / uy),
            branch: branch as i8,
        }
    }

    /// Solves the biaxial backward-Euler step: Newton with backtracking on `|G|` from the
    /// explicit Euler predictor, and, if that fails, from the elastic trial `z0 + Δu`
    /// returned radially to the saturation circle `|z| = uy·(β + γ)^(−1/n)` (a stiff step,
    /// `|Δu| ≫ uy`, where the explicit predictor overshoots the circle by far: a weak
    /// core whose strength an axial load or heating has lowered). The same equation from
    /// another start: any root is the step's. Fails with what happened on the first
    /// start: the iterations spent and the residual norm reached.
    pub fn solve_biaxial(
        &self,
        z0: &Vector2<f64>,
        du: &Vector2<f64>,
    ) -> Result<Vector2<f64>, BiaxialFailure> {
        if du[0] == 0.0 && du[1] == 0.0 {
            return Ok(*z0);
        }
        // Explicit Euler predictor: z0 − G(z0) evaluated with the step from z0.
        let predictor = z0 - self.residual_biaxial(z0, z0, du).r;
        self.newton_biaxial(predictor, z0, du).or_else(|first| {
            let trial = z0 + du;
            let psi = self.beta + self.gamma;
            let cap = if psi > 0.0 {
                self.yield_displacement * psi.powf(-1.0 / self.exponent)
            } else {
                f64::INFINITY
            };
            let m = trial.norm();
            let start = if m > cap { trial * (cap / m) } else { trial };
            self.newton_biaxial(start, z0, du).map_err(|_| first)
        })
    }

    /// Newton with backtracking on `|G|` for the biaxial step from `start`.
    fn newton_biaxial(
        &self,
        start: Vector2<f64>,
        z0: &Vector2<f64>,
        du: &Vector2<f64>,
    ) -> Result<Vector2<f64>, BiaxialFailure> {
        let scale = self.yield_displacement.max(z0.norm());
        let tol = 8.0 * f64::EPSILON * scale;
        let mut z = start;
        let mut g = self.residual_biaxial(&z, z0, du);
        let fail = |iterations, residual: f64| BiaxialFailure {
            iterations,
            residual,
        };
        for it in 0..BIAXIAL_ITERATIONS {
            let norm = g.r.norm();
            if norm <= tol {
                return Ok(z);
            }
            let Some(inv) = g.dr_dz.try_inverse() else {
                return Err(fail(it, norm));
            };
            let step = inv * g.r;
            let mut accepted = false;
            let mut lambda = 1.0;
            for _ in 0..40 {
                let zt = z - step * lambda;
                let gt = self.residual_biaxial(&zt, z0, du);
                if gt.r.norm() < (1.0 - 1e-4 * lambda) * norm || gt.r.norm() <= tol {
                    z = zt;
                    g = gt;
                    accepted = true;
                    break;
                }
                lambda *= 0.5;
            }
            if !accepted {
                return if norm <= 1e3 * tol {
                    Ok(z)
                } else {
                    Err(fail(it + 1, norm))
                };
            }
        }
        Err(fail(BIAXIAL_ITERATIONS, g.r.norm()))
    }

    /// Lead force vector `F_L = α·k·u + (1−α)·k·z`.
    #[inline]
    pub fn force_biaxial(&self, u: &Vector2<f64>, z: &Vector2<f64>) -> Vector2<f64> {
        u * (self.alpha * self.stiffness) + z * ((1.0 - self.alpha) * self.stiffness)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis() -> LeadCore {
        LeadCore {
            stiffness: 0.4,
            alpha: 0.01,
            yield_displacement: 12.5,
            exponent: 2.0,
            beta: 0.1,
            gamma: 0.9,
        }
    }

    /// Thesis cores weakened to between 100 % and 0.3 % of their strength (an
    /// axial-load-dependent core of a bearing pulled apart, a hot core), random
    /// committed `z` and steps of up to 10 mm in any direction: every step converges to
    /// its root, and some of them (stiff ones, where the explicit predictor overshoots the
    /// saturation circle) only from the radial-return start.
    #[test]
    fn a_stiff_biaxial_step_of_a_weakened_core_converges_from_the_radial_return_start() {
        let mut failed_from_predictor = 0;
        let mut r = crate::tools::rng::SplitMix64::new(5);
        for _ in 0..2000 {
            let uy = 12.5 * 10f64.powf(r.uniform(-2.5, 0.0));
            let core = LeadCore {
                yield_displacement: uy,
                ..thesis()
            };
            let a = r.uniform(0.0, 6.3);
            let z0 = Vector2::new(a.cos(), a.sin()) * (r.uniform(0.0, 1.2) * 12.5);
            let du = Vector2::new(r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0)) * 10.0;
            let predictor = z0 - core.residual_biaxial(&z0, &z0, &du).r;
            failed_from_predictor += usize::from(core.newton_biaxial(predictor, &z0, &du).is_err());
            let z = core.solve_biaxial(&z0, &du).expect("the step converges");
            let res = core.residual_biaxial(&z, &z0, &du).r.norm();
            let scale = uy.max(z0.norm());
            assert!(res <= 1e3 * 8.0 * f64::EPSILON * scale, "residual {res:e}");
        }
        println!("{failed_from_predictor} of 2000 steps failed from the explicit predictor");
        assert!(
            failed_from_predictor > 0,
            "the case does not need the fallback"
        );
    }

    #[test]
    fn solve_satisfies_residual_and_saturates() {
        let l = thesis();
        let mut z = 0.0;
        for _ in 0..200 {
            z = l.solve(z, 1.0);
            assert!(z <= l.z_max() + 1e-12);
        }
        assert!((z - l.z_max()).abs() < 1e-6);
        for &(z0, du) in &[
            (0.0, 5.0),
            (12.0, -3.0),
            (-12.4, 40.0),
            (3.0, -100.0),
            (-5.0, -0.1),
        ] {
            let z1 = l.solve(z0, du);
            assert!(l.residual(z1, z0, du).r.abs() < 1e-12, "z0={z0} du={du}");
        }
        assert_eq!(l.solve(7.0, 0.0), 7.0);
    }

    #[test]
    fn partials_match_finite_differences() {
        for n in [0.7, 1.0, 2.0, 3.5] {
            let l = LeadCore {
                exponent: n,
                ..thesis()
            };
            for &(z, z0, du) in &[
                (3.0, 1.0, 2.0),
                (-8.0, -2.0, -4.0),
                (6.0, 9.0, -3.0),
                (-4.0, -7.0, 2.0),
            ] {
                let g = l.residual(z, z0, du);
                let h = 1e-6;
                let fz = (l.residual(z + h, z0, du).r - l.residual(z - h, z0, du).r) / (2.0 * h);
                let fu = (l.residual(z, z0, du + h).r - l.residual(z, z0, du - h).r) / (2.0 * h);
                assert!((fz - g.dr_dz).abs() < 1e-7, "n={n} dz {fz} vs {}", g.dr_dz);
                assert!((fu - g.dr_du).abs() < 1e-7, "n={n} du {fu} vs {}", g.dr_du);
                let at = |uy: f64| {
                    LeadCore {
                        yield_displacement: uy,
                        ..l
                    }
                    .residual(z, z0, du)
                    .r
                };
                let uy = l.yield_displacement;
                let fy = (at(uy + h) - at(uy - h)) / (2.0 * h);
                assert!(
                    (fy - g.dr_duy).abs() < 1e-7,
                    "n={n} duy {fy} vs {}",
                    g.dr_duy
                );
            }
        }
    }

    #[test]
    fn biaxial_reduces_to_uniaxial_and_partials_match_fd() {
        for n in [1.0, 2.0, 3.0] {
            let l = LeadCore {
                exponent: n,
                ..thesis()
            };
            // Along any direction: the uniaxial residual.
            for &ang in &[0.0, 0.7, 2.5, -1.9] {
                let e = Vector2::new(f64::cos(ang), f64::sin(ang));
                for &(z, z0, du) in &[(3.0, 1.0, 2.0), (-8.0, -2.0, -4.0), (6.0, 9.0, -3.0)] {
                    let b = l.residual_biaxial(&(e * z), &(e * z0), &(e * du));
                    let u = l.residual(z, z0, du);
                    assert!((b.r - e * u.r).norm() < 1e-12);
                    assert!((e.dot(&(b.dr_dz * e)) - u.dr_dz).abs() < 1e-12);
                    assert!((e.dot(&(b.dr_du * e)) - u.dr_du).abs() < 1e-12);
                    let zs = l.solve_biaxial(&(e * z0), &(e * du)).unwrap();
                    assert!((zs - e * l.solve(z0, du)).norm() < 1e-10);
                }
            }
            // Off-axis: partials against central differences.
            let (z, z0, du) = (
                Vector2::new(4.0, -7.0),
                Vector2::new(1.0, -9.0),
                Vector2::new(2.5, 1.5),
            );
            let g = l.residual_biaxial(&z, &z0, &du);
            let h = 1e-6;
            for c in 0..2 {
                let mut e = Vector2::zeros();
                e[c] = h;
                let fz = (l.residual_biaxial(&(z + e), &z0, &du).r
                    - l.residual_biaxial(&(z - e), &z0, &du).r)
                    / (2.0 * h);
                let fu = (l.residual_biaxial(&z, &z0, &(du + e)).r
                    - l.residual_biaxial(&z, &z0, &(du - e)).r)
                    / (2.0 * h);
                assert!((fz - g.dr_dz.column(c)).norm() < 1e-7, "n={n}");
                assert!((fu - g.dr_du.column(c)).norm() < 1e-7, "n={n}");
            }
            let at = |uy: f64| {
                LeadCore {
                    yield_displacement: uy,
                    ..l
                }
                .residual_biaxial(&z, &z0, &du)
                .r
            };
            let uy = l.yield_displacement;
            let fy = (at(uy + h) - at(uy - h)) / (2.0 * h);
            assert!((fy - g.dr_duy).norm() < 1e-7, "n={n} duy");
        }
    }

    #[test]
    fn circular_orbit_saturates_on_a_circle() {
        let l = thesis();
        let radius = 150.0;
        let mut z = Vector2::zeros();
        let mut u0 = Vector2::zeros();
        let steps = 720;
        let mut last = Vec::new();
        for i in 1..=3 * steps {
            // Ramp out along x, then circle.
            let u = if i <= steps / 4 {
                Vector2::new(radius * i as f64 / (steps / 4) as f64, 0.0)
            } else {
                let t = std::f64::consts::TAU * (i - steps / 4) as f64 / steps as f64;
                Vector2::new(radius * t.cos(), radius * t.sin())
            };
            z = l.solve_biaxial(&z, &(u - u0)).unwrap();
            u0 = u;
            if i > 2 * steps {
                last.push(z.norm());
            }
        }
        let (lo, hi) = last
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        assert!(
            hi <= l.z_max() * (1.0 + 1e-9) && lo > 0.99 * l.z_max(),
            "{lo} {hi}"
        );
    }

    /// A failed biaxial step reports what happened (iterations actually spent, the
    /// residual reached), not a made-up count: an increment of 1e200 mm overflows the
    /// residual at once.
    #[test]
    fn a_failed_biaxial_step_reports_its_own_iterations_and_residual() {
        let l = thesis();
        let f = l
            .solve_biaxial(&Vector2::zeros(), &Vector2::new(1e200, 0.0))
            .unwrap_err();
        assert!(f.iterations < BIAXIAL_ITERATIONS, "{f:?}");
        assert!(!f.residual.is_finite() || f.residual > 1e100, "{f:?}");
    }

    #[test]
    fn characteristic_strength_of_the_thesis_core() {
        assert!((thesis().characteristic_strength() - 4.95).abs() < 1e-12);
    }
}

#[cfg(test)]
mod axial_tests {
    use super::AxialStrength;

    #[test]
    fn the_axial_factor_saturates_its_slope_matches_differences_and_tension_is_floored() {
        let a = AxialStrength {
            reference_load: 100.0,
            floor: 0.01,
        };
        assert!((a.factor(1e4).0 - 1.0).abs() < 1e-15);
        assert_eq!(a.factor(-50.0), (0.01, 0.0));
        for p in [5.0, 60.0, 250.0] {
            let (_, d) = a.factor(p);
            let fd = (a.factor(p + 1e-5).0 - a.factor(p - 1e-5).0) / 2e-5;
            assert!((fd - d).abs() < 1e-9, "{p}: {fd} vs {d}");
        }
    }
}
