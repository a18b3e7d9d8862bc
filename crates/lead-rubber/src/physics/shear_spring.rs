//! Nonlinear shear spring of the rubber (`docs/theory.md` §3): `Fs = k_s(u)·s` with
//! `k_s(u) = G(u)·Ab/Tr` and `G(u) = G0·[1 − c·tanh(|u|/Tr)]` (thesis Eq. 5.1, `c = 0.25`;
//! Nagarajaiah & Ferrell's original 0.325 is Eq. 3.17; `c = 0` is the linear spring of
//! Fig. 5-2). `G` depends on the *total* lateral displacement `u`, so `∂Fs/∂u = s·dk_s/du`
//! is part of the consistent tangent.

/// Shear spring constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShearSpring {
    /// `G0·Ab/Tr`, the stiffness at `u = 0`.
    pub k0: f64,
    /// Softening coefficient `c` (0 ≤ c < 1).
    pub softening: f64,
    /// Total rubber thickness `Tr`, the displacement scale of the softening.
    pub rubber_thickness: f64,
}

impl ShearSpring {
    /// `(k_s(u), dk_s/du)`. At `u = 0` the derivative of `|u|` is taken as 0 (it only
    /// multiplies `s`, which vanishes with `u`).
    #[inline]
    pub fn stiffness(&self, u: f64) -> (f64, f64) {
        let x = u.abs() / self.rubber_thickness;
        let th = x.tanh();
        let ks = self.k0 * (1.0 - self.softening * th);
        let dks =
            -self.k0 * self.softening * (1.0 - th * th) * super::sgn(u) / self.rubber_thickness;
        (ks, dks)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_matches_finite_difference_and_is_even() {
        let s = ShearSpring {
            k0: 0.31,
            softening: 0.25,
            rubber_thickness: 60.0,
        };
        for &u in &[-140.0, -20.0, -0.5, 0.5, 3.0, 60.0, 150.0] {
            let (k, dk) = s.stiffness(u);
            let h = 1e-4;
            let fd = (s.stiffness(u + h).0 - s.stiffness(u - h).0) / (2.0 * h);
            assert!((fd - dk).abs() < 1e-9, "u={u}: {fd} vs {dk}");
            assert_eq!(k, s.stiffness(-u).0);
        }
        assert_eq!(s.stiffness(0.0), (0.31, 0.0));
    }
}
