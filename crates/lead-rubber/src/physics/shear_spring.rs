//! Nonlinear shear spring of the rubber (`docs/theory.md` §3): `Fs = k_s(u)·s` with
//! `k_s(u) = G(γ)·Ab/Tr`, `γ = |u|/Tr` the rubber shear strain of the *total* lateral
//! displacement, so `∂Fs/∂u = s·dk_s/du` is part of the consistent tangent. Two laws:
//! - the thesis's softening `G = G0·[1 − c·tanh(γ)]` (Eq. 5.1, `c = 0.25`; `c = 0` is the
//!   linear spring of Fig. 5-2), where `G0` is the modulus at `γ = 0`;
//! - the large-strain law `G = G0·g(γ)` (§3.1), softening to about 200 % and stiffening
//!   past it, where `G0` is the nominal modulus at 100 % (`g(1) = 1`).

/// Shear spring constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShearSpring {
    /// `G0·Ab/Tr`.
    pub k0: f64,
    /// How the modulus depends on the shear strain.
    pub law: ShearLaw,
    /// Total rubber thickness `Tr`, the displacement scale of the strain.
    pub rubber_thickness: f64,
}

/// The strain dependence `G(γ)/G0` of the rubber's secant shear modulus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShearLaw {
    /// `1 − c·tanh(γ)`.
    Thesis {
        /// Softening coefficient `c` (0 ≤ c < 1).
        softening: f64,
    },
    /// `g(γ)` of `docs/theory.md` §3.1.
    LargeStrain(LargeStrain),
}

/// `g(γ) = 1 + a·(e^{−γ/γa} − e^{−1/γa}) + b·(γ^m − 1)` (`docs/theory.md` §3.1): the
/// exponential softens (Payne-type), the power stiffens (finite extensibility), and
/// `g(1) = 1` exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LargeStrain {
    /// Softening amplitude `a ≥ 0`.
    pub softening: f64,
    /// Softening strain `γa > 0`.
    pub softening_strain: f64,
    /// Stiffening coefficient `b ≥ 0`.
    pub stiffening: f64,
    /// Stiffening exponent `m > 1`.
    pub exponent: f64,
}

impl LargeStrain {
    /// Kikuchi et al. (2010)'s strain dependence of the post-yield stiffness of full-scale
    /// LRBs (rubber type 1), 50–410 %, fitted by `g` to 1.5 % (`docs/theory.md` §3.1).
    pub const KIKUCHI_2010: LargeStrain = LargeStrain {
        softening: 0.822,
        softening_strain: 0.472,
        stiffening: 8.36e-4,
        exponent: 4.0,
    };

    /// `(g(γ), dg/dγ)` for `γ ≥ 0`.
    #[inline]
    pub fn factor(&self, gamma: f64) -> (f64, f64) {
        let e = (-gamma / self.softening_strain).exp();
        let e1 = (-1.0 / self.softening_strain).exp();
        let pm1 = gamma.powf(self.exponent - 1.0);
        let g = 1.0 + self.softening * (e - e1) + self.stiffening * (pm1 * gamma - 1.0);
        let dg =
            -self.softening / self.softening_strain * e + self.stiffening * self.exponent * pm1;
        (g, dg)
    }

    /// A lower bound of `g` over `γ ≥ 0` (`g ≥ 1 − a·e^{−1/γa} − b`), what the parameter
    /// check keeps positive.
    pub fn lower_bound(&self) -> f64 {
        1.0 - self.softening * (-1.0 / self.softening_strain).exp() - self.stiffening
    }
}

impl ShearSpring {
    /// `(k_s(u), dk_s/du)`. At `u = 0` the derivative of `|u|` is taken as 0 (it only
    /// multiplies `s`, which vanishes with `u`).
    #[inline]
    pub fn stiffness(&self, u: f64) -> (f64, f64) {
        let x = u.abs() / self.rubber_thickness;
        match self.law {
            ShearLaw::Thesis { softening } => {
                let th = x.tanh();
                let ks = self.k0 * (1.0 - softening * th);
                let dks =
                    -self.k0 * softening * (1.0 - th * th) * super::sgn(u) / self.rubber_thickness;
                (ks, dks)
            }
            ShearLaw::LargeStrain(law) => {
                let (g, dg) = law.factor(x);
                (
                    self.k0 * g,
                    self.k0 * dg * super::sgn(u) / self.rubber_thickness,
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivative_and_evenness(s: &ShearSpring, us: &[f64]) {
        for &u in us {
            let (k, dk) = s.stiffness(u);
            let h = 1e-4;
            let fd = (s.stiffness(u + h).0 - s.stiffness(u - h).0) / (2.0 * h);
            assert!((fd - dk).abs() < 1e-9, "u={u}: {fd} vs {dk}");
            assert_eq!(k, s.stiffness(-u).0);
        }
        assert_eq!(s.stiffness(0.0).1, 0.0);
    }

    #[test]
    fn thesis_law_derivative_matches_finite_difference_and_is_even() {
        let s = ShearSpring {
            k0: 0.31,
            law: ShearLaw::Thesis { softening: 0.25 },
            rubber_thickness: 60.0,
        };
        check_derivative_and_evenness(&s, &[-140.0, -20.0, -0.5, 0.5, 3.0, 60.0, 150.0]);
        assert_eq!(s.stiffness(0.0), (0.31, 0.0));
    }

    #[test]
    fn large_strain_law_derivative_matches_finite_difference_and_is_even() {
        let s = ShearSpring {
            k0: 0.31,
            law: ShearLaw::LargeStrain(LargeStrain::KIKUCHI_2010),
            rubber_thickness: 60.0,
        };
        check_derivative_and_evenness(&s, &[-270.0, -140.0, -20.0, -0.5, 0.5, 3.0, 60.0, 210.0]);
    }

    #[test]
    fn large_strain_law_is_nominal_at_100_percent_softens_then_stiffens() {
        let law = LargeStrain::KIKUCHI_2010;
        assert_eq!(law.factor(1.0).0, 1.0);
        let g = |x: f64| law.factor(x).0;
        assert!(
            g(0.5) > 1.1 && g(2.0) < 0.95,
            "softening: {} {}",
            g(0.5),
            g(2.0)
        );
        assert!(g(4.0) > 1.08, "stiffening at 400 %: {}", g(4.0));
        // The secant modulus is softest near 200 %; the tangent modulus d(γ·g)/dγ at
        // 350 % is well above the nominal one (finite extensibility).
        let softest = (0..=400)
            .map(|i| i as f64 / 100.0)
            .min_by(|a, b| g(*a).total_cmp(&g(*b)))
            .unwrap();
        assert!((1.5..=2.5).contains(&softest), "softest at {softest}");
        let (g35, dg35) = law.factor(3.5);
        assert!(
            g35 + 3.5 * dg35 > 1.3,
            "tangent at 350 %: {}",
            g35 + 3.5 * dg35
        );
        assert!(law.lower_bound() > 0.0);
    }
}
