//! The vertical springs' stress–strain law, with memory in tension (`docs/theory.md` §2):
//! linear `σ = Ec·ε` in compression and in tension up to the cavitation strain
//! `εc = σc/Ec`; beyond, the post-cavitation envelope of Constantinou et al. (2007) and
//! Kumar, Whittaker & Constantinou (2015), written in strain,
//!
//! ```text
//! σ_env(ε) = σc·[1 + (1 − e^{−κ(ε−εc)})/κ] + a_t·Ec·(ε − εc),     ε ≥ εc
//! ```
//!
//! (`κ = kc·Tr`; `κ = ∞` is the flat plateau of the thesis, `a_t` a linear tail), and
//! damage: once a spring has reached its largest tensile strain `ε_max > εc`, its
//! cavitation strength drops to `σcn = σc·(1 − φ)`, `φ = φ_max·[1 − e^{−a(ε_max−εc)/εc}]`,
//! and it unloads and reloads along the straight line from `(εcn, σcn)`, `εcn = σcn/Ec`,
//! to `(ε_max, σ_env(ε_max))`; below `εcn` it is elastic again, beyond `ε_max` back on the
//! envelope. Compression is unaffected. The law is a continuous, non-decreasing function
//! of `ε` for a given history `ε_max`, with kinks at `εcn`, `εc` and `ε_max`.

/// Which piece of the law a strain is on (for kink detection and coverage).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// Linear `σ = Ec·ε` (compression, or tension below the cavitation strain).
    Elastic,
    /// Unloading or reloading inside the envelope along the damaged line.
    Damaged,
    /// On the post-cavitation envelope (virgin loading).
    Envelope,
}

/// The straight line a damaged spring unloads and reloads on, from `(εcn, σcn)` to
/// `(ε_max, σ_env(ε_max))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnloadingLine {
    /// Damaged cavitation strain `εcn` (the line's start).
    pub eps_cn: f64,
    /// Damaged cavitation stress `σcn = Ec·εcn`.
    pub s_cn: f64,
    /// Slope of the line.
    pub slope: f64,
}

impl UnloadingLine {
    /// A placeholder for fibres that have not cavitated (never read).
    pub const UNUSED: UnloadingLine = UnloadingLine {
        eps_cn: 0.0,
        s_cn: 0.0,
        slope: 0.0,
    };

    /// `(σ, dσ/dε)` on the line.
    #[inline]
    pub fn at(&self, eps: f64) -> (f64, f64) {
        (self.s_cn + self.slope * (eps - self.eps_cn), self.slope)
    }
}

/// The law's constants (one per bearing: every spring has the same law, its own
/// history).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionLaw {
    /// Compression modulus `Ec`.
    pub ec: f64,
    /// Cavitation stress `σc`.
    pub sigma_c: f64,
    /// Cavitation strain `εc = σc/Ec`.
    pub eps_c: f64,
    /// Envelope curvature `κ = kc·Tr` (`f64::INFINITY`: flat plateau).
    pub kappa: f64,
    /// Linear post-cavitation tail `a_t` (ratio to `Ec`).
    pub tail: f64,
    /// Largest damage `φ_max` (0: no memory, the thesis's nonlinear-elastic springs).
    pub damage_max: f64,
    /// Damage rate `a`.
    pub damage_rate: f64,
}

impl TensionLaw {
    /// The envelope `(σ_env, dσ_env/dε)` at `ε ≥ εc`.
    #[inline]
    pub fn envelope(&self, eps: f64) -> (f64, f64) {
        let x = eps - self.eps_c;
        let tail = self.tail * self.ec;
        if self.kappa.is_infinite() {
            return (self.sigma_c + tail * x, tail);
        }
        // (1 − e^{−κx})/κ: from one exp where κx is not small, through expm1 where it is
        // (both to round-off).
        let kx = self.kappa * x;
        let (e, hardening) = if kx > 0.5 {
            let e = (-kx).exp();
            (e, (1.0 - e) / self.kappa)
        } else {
            let m = (-kx).exp_m1();
            (1.0 + m, -m / self.kappa)
        };
        (
            self.sigma_c * (1.0 + hardening) + tail * x,
            self.sigma_c * e + tail,
        )
    }

    /// Damage `φ` after reaching `ε_max` (0 until the spring has cavitated).
    #[inline]
    pub fn damage(&self, eps_max: f64) -> f64 {
        if eps_max <= self.eps_c || self.damage_max == 0.0 {
            return 0.0;
        }
        let x = self.damage_rate * (eps_max - self.eps_c) / self.eps_c;
        // e^{−x} is below half an ulp of 1 beyond x = 37.5: φ is φ_max to round-off.
        if x > 37.5 {
            return self.damage_max;
        }
        -self.damage_max * (-x).exp_m1()
    }

    /// The strain up to which the law is linear for history `ε_max`: `εc` for a spring
    /// that has not cavitated, the damaged `εcn` otherwise.
    #[inline]
    pub fn linear_limit(&self, eps_max: f64) -> f64 {
        self.eps_c * (1.0 - self.damage(eps_max))
    }

    /// `(σ, dσ/dε, branch)` at strain `ε` for history `ε_max` (the largest tensile strain
    /// reached in committed steps).
    #[inline]
    pub fn stress(&self, eps: f64, eps_max: f64) -> (f64, f64, Branch) {
        if eps >= eps_max.max(self.eps_c) {
            let (s, e) = self.envelope(eps);
            return (s, e, Branch::Envelope);
        }
        if eps <= self.eps_c && eps_max <= self.eps_c {
            return (self.ec * eps, self.ec, Branch::Elastic);
        }
        // A cavitated spring below its largest strain: elastic to εcn, then the line to
        // (ε_max, σ_env(ε_max)).
        let line = self.unloading_line(eps_max);
        if eps <= line.eps_cn {
            return (self.ec * eps, self.ec, Branch::Elastic);
        }
        let (s, e) = line.at(eps);
        (s, e, Branch::Damaged)
    }

    /// The damaged unloading/reloading line of a spring that has reached `ε_max > εc`.
    #[inline]
    pub fn unloading_line(&self, eps_max: f64) -> UnloadingLine {
        let eps_cn = self.linear_limit(eps_max);
        let (s_max, _) = self.envelope(eps_max);
        let s_cn = self.ec * eps_cn;
        UnloadingLine {
            eps_cn,
            s_cn,
            slope: (s_max - s_cn) / (eps_max - eps_cn),
        }
    }

    /// The strain below which the law is elastic whatever the history,
    /// `εc·(1 − φ_max)` (every damaged `εcn` lies above it).
    #[inline]
    pub fn elastic_floor(&self) -> f64 {
        self.eps_c * (1.0 - self.damage_max)
    }

    /// Whether the history changes the law: with no damage and a straight envelope (the
    /// plateau, with or without a tail) the unloading line is the envelope itself.
    #[inline]
    pub fn has_memory(&self) -> bool {
        self.damage_max > 0.0 || self.kappa.is_finite()
    }

    /// The virgin law (no history): elastic to `εc`, the envelope beyond.
    #[inline]
    pub fn virgin(&self, eps: f64) -> (f64, f64) {
        if eps > self.eps_c {
            self.envelope(eps)
        } else {
            (self.ec * eps, self.ec)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(kappa: f64, damage_max: f64) -> TensionLaw {
        let (ec, sigma_c) = (0.7, 1.2e-3);
        TensionLaw {
            ec,
            sigma_c,
            eps_c: sigma_c / ec,
            kappa,
            tail: 0.001,
            damage_max,
            damage_rate: 1.0,
        }
    }

    #[test]
    fn the_law_is_continuous_and_its_slope_matches_finite_differences_on_every_branch() {
        for kappa in [2.0, 40.0, f64::INFINITY] {
            let l = law(kappa, 0.5);
            for eps_max in [0.0, 1.5 * l.eps_c, 30.0 * l.eps_c] {
                let mut eps = -5.0 * l.eps_c;
                while eps < 50.0 * l.eps_c {
                    let (_, e, b) = l.stress(eps, eps_max);
                    // Continuity across a tiny stencil, then the slope over a wider one
                    // (round-off of σ/h stays far below the tolerance).
                    let tiny = 1e-12 * l.eps_c;
                    let jump = l.stress(eps + tiny, eps_max).0 - l.stress(eps - tiny, eps_max).0;
                    assert!(jump.abs() < 1e-9 * l.sigma_c, "jump at {eps}");
                    let h = 1e-5 * l.eps_c;
                    let (sp, _, bp) = l.stress(eps + h, eps_max);
                    let (sm, _, bm) = l.stress(eps - h, eps_max);
                    if bp == b && bm == b {
                        let fd = (sp - sm) / (2.0 * h);
                        assert!(
                            (fd - e).abs() < 1e-6 * e.abs().max(1e-3 * l.ec),
                            "{fd} vs {e}"
                        );
                    }
                    assert!(e >= 0.0, "the law is non-decreasing");
                    eps += 0.173 * l.eps_c;
                }
            }
        }
    }

    #[test]
    fn damage_lowers_the_cavitation_strength_and_unloading_meets_the_envelope_at_eps_max() {
        let l = law(2.0, 0.5);
        let eps_max = 20.0 * l.eps_c;
        let phi = l.damage(eps_max);
        // φ = φ_max (1 − e^{−a·19}) ≈ φ_max.
        assert!((phi - 0.5 * (1.0 - (-19.0f64).exp())).abs() < 1e-15);
        let eps_cn = l.linear_limit(eps_max);
        assert!((eps_cn - l.eps_c * (1.0 - phi)).abs() < 1e-18);
        let (s_at_max, _, _) = l.stress(eps_max, eps_max);
        assert_eq!(s_at_max, l.envelope(eps_max).0);
        let (s, _, b) = l.stress(0.5 * (eps_cn + eps_max), eps_max);
        assert_eq!(b, Branch::Damaged);
        assert!(s < l.envelope(0.5 * (eps_cn + eps_max)).0);
        // Compression is unaffected by the history.
        assert_eq!(l.stress(-l.eps_c, eps_max).0, l.stress(-l.eps_c, 0.0).0);
        // Without memory the law is the virgin one whatever the history.
        let l0 = law(2.0, 0.0);
        assert_eq!(l0.stress(0.9 * l.eps_c, eps_max).2, Branch::Elastic);
    }

    #[test]
    fn the_flat_plateau_is_the_limit_of_a_large_curvature() {
        let flat = law(f64::INFINITY, 0.0);
        let steep = law(1e9, 0.0);
        for k in [1.0, 3.0, 10.0] {
            let eps = k * flat.eps_c;
            assert!((flat.envelope(eps).0 - steep.envelope(eps).0).abs() < 1e-8 * flat.sigma_c);
        }
        // The initial post-cavitation slope is σc + a_t·Ec, the asymptote σc(1 + 1/κ).
        let l = law(2.0, 0.0);
        let (_, e0) = l.envelope(l.eps_c);
        assert!((e0 - (l.sigma_c + l.tail * l.ec)).abs() < 1e-18);
    }
}
