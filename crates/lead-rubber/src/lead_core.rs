//! Bouc–Wen lead core (thesis §4.2, MODEL.md §1–2), integrated by backward Euler.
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
    /// `sgn(z·Δu)`: +1 loading, −1 unloading, 0 at `z = 0` or `Δu = 0`.
    pub branch: i8,
}

#[inline]
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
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
            }
        }
    }

    #[test]
    fn characteristic_strength_of_the_thesis_core() {
        assert!((thesis().characteristic_strength() - 4.95).abs() < 1e-12);
    }
}
