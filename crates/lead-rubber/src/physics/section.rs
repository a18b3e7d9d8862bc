//! Vertical-spring section: the moment `M2(θ, P)` of the two spring sets and its
//! consistent partials (`docs/theory.md` §2).
//!
//! Each set has `n` springs of area `A_j` at `y_j`, strain `ε_j = ε0 − θ·y_j/l_s`
//! (tension positive), stress linear `σ = Ec·ε` up to the cavitation stress `σy` in
//! tension and `σ = σy + a_t·Ec·(ε − σy/Ec)` beyond (nonlinear elastic, no memory).
//! Axial equilibrium `N(ε0, θ) = Σ A_j σ(ε_j) = −P` is piecewise linear and
//! non-decreasing in `ε0`; it is solved **exactly** by walking the yield breakpoints with
//! prefix sums (O(1) per piece, no search on `x`), which also removes the `θ = 0`
//! singularity of the thesis's neutral-axis form (Eq. 3.20).

use crate::error::StepError;

/// Precomputed spring set (one of the two identical sets).
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    ec: f64,
    sigma_y: f64,
    eps_y: f64,
    a_t: f64,
    spring_length: f64,
    y: Vec<f64>,
    /// Prefix sums over springs ordered by increasing `y`: `p0[k] = Σ_{j<k} A_j`,
    /// `p1[k] = Σ_{j<k} A_j y_j`, `p2[k] = Σ_{j<k} A_j y_j²`, length `n + 1`.
    p0: Vec<f64>,
    p1: Vec<f64>,
    p2: Vec<f64>,
}

/// Response of the two spring sets at `(θ, P)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectionResponse {
    /// Moment of both sets `M2 = −2·Σ A_j σ_j y_j` (`docs/theory.md` §2).
    pub m2: f64,
    /// `∂M2/∂θ` at constant `P` (the consistent rotational stiffness).
    pub dm2_dtheta: f64,
    /// `∂M2/∂P` at constant `θ` (positive once tension springs yield).
    pub dm2_dp: f64,
    /// Intercept of the current linear piece: `M2 = m0 + (∂M2/∂θ)·θ` exactly within it
    /// (zero while no spring has cavitated), computed directly, without cancellation.
    pub m0: f64,
    /// Centroidal axial strain `ε0` solving `N = −P`.
    pub eps0: f64,
    /// Number of springs past the cavitation stress, signed: positive when they are on the
    /// `y < 0` side (θ > 0), negative on the `y > 0` side. Used to detect kinks.
    pub yielded: i32,
}

impl Section {
    /// Builds the section from spring areas and positions (ordered by increasing `y`),
    /// the compression modulus `Ec`, the cavitation stress `σy`, the post-cavitation
    /// ratio `a_t` and the spring length `l_s`.
    pub fn new(
        areas: &[f64],
        positions: &[f64],
        ec: f64,
        sigma_y: f64,
        a_t: f64,
        spring_length: f64,
    ) -> Self {
        let n = areas.len();
        let mut p0 = vec![0.0; n + 1];
        let mut p1 = vec![0.0; n + 1];
        let mut p2 = vec![0.0; n + 1];
        for j in 0..n {
            let (a, y) = (areas[j], positions[j]);
            p0[j + 1] = p0[j] + a;
            p1[j + 1] = p1[j] + a * y;
            p2[j + 1] = p2[j] + a * y * y;
        }
        // The strips of a circular section are exactly symmetric; summed in mirror pairs
        // the first moment is exactly zero, so the unyielded section has M2(0) = 0 and an
        // exactly linear M2(θ) near θ = 0 (the spatial bearing divides M2 by |θ|).
        let pair_sum: f64 = (0..n / 2)
            .map(|j| areas[j] * positions[j] + areas[n - 1 - j] * positions[n - 1 - j])
            .sum();
        p1[n] = pair_sum;
        Section {
            ec,
            sigma_y,
            eps_y: sigma_y / ec,
            a_t,
            spring_length,
            y: positions.to_vec(),
            p0,
            p1,
            p2,
        }
    }

    /// Number of springs per set.
    pub fn springs(&self) -> usize {
        self.y.len()
    }

    /// `Σ A_j y_j²` of one set.
    pub fn second_moment(&self) -> f64 {
        self.p2[self.springs()]
    }

    /// Tension capacity of the springs at cavitation, `Ab·σy`.
    pub fn cavitation_capacity(&self) -> f64 {
        self.sigma_y * self.p0[self.springs()]
    }

    /// Sums `(Σ A, Σ A y, Σ A y²)` over the `k` springs that yield first: the lowest `y`
    /// for `θ ≥ 0`, the highest for `θ < 0`.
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

    /// Solves axial equilibrium for `ε0` at `(θ, P)` and returns `M2` with its consistent
    /// partials. Fails with [`StepError::TensionCapacity`] when `a_t = 0` and the tension
    /// `−P` exceeds what the springs can carry at this rotation.
    pub fn respond(&self, theta: f64, p: f64) -> Result<SectionResponse, StepError> {
        let n = self.springs();
        let (ec, a, sy) = (self.ec, self.a_t, self.sigma_y);
        let t = theta / self.spring_length;
        let positive = t >= 0.0;
        let (t0, t1, t2) = (self.p0[n], self.p1[n], self.p2[n]);
        // Piece k (k springs yielded): N_k(ε0) = Ec·(ε0·Q0 − t·Q1) + (1−a)·σy·Y0 with
        // Q_i = a·Y_i + (T_i − Y_i). N is continuous and non-decreasing, so walk k up while
        // the root lies beyond the next breakpoint b_{k+1} = εy + t·y_next.
        let target = -p;
        let mut k = 0usize;
        let (mut y0, mut y1, mut y2) = (0.0, 0.0, 0.0);
        while k < n {
            let y_next = if positive {
                self.y[k]
            } else {
                self.y[n - 1 - k]
            };
            let b = self.eps_y + t * y_next;
            let q0 = a * y0 + (t0 - y0);
            let q1 = a * y1 + (t1 - y1);
            let n_at_b = ec * (b * q0 - t * q1) + (1.0 - a) * sy * y0;
            if n_at_b < target {
                k += 1;
                (y0, y1, y2) = self.yielded_sums(k, positive);
            } else {
                break;
            }
        }
        let q0 = a * y0 + (t0 - y0);
        let q1 = a * y1 + (t1 - y1);
        let q2 = a * y2 + (t2 - y2);
        if q0 <= 0.0 {
            // Every spring cavitated and a_t = 0: N is flat at Ab·σy < −P.
            return Err(StepError::TensionCapacity {
                tension: -p,
                capacity: self.cavitation_capacity(),
            });
        }
        let eps0 = (target - (1.0 - a) * sy * y0 + ec * t * q1) / (ec * q0);
        let m2 = -2.0 * (ec * eps0 * q1 - ec * t * q2 + (1.0 - a) * sy * y1);
        let ls = self.spring_length;
        let dm2_dtheta = 2.0 * ec * (q2 - q1 * q1 / q0) / ls;
        let dm2_dp = 2.0 * q1 / q0;
        let m0 = -2.0 * ((1.0 - a) * sy * y1 - q1 * (p + (1.0 - a) * sy * y0) / q0);
        let yielded = if positive { k as i32 } else { -(k as i32) };
        Ok(SectionResponse {
            m2,
            dm2_dtheta,
            dm2_dp,
            m0,
            eps0,
            yielded,
        })
    }

    /// Axial force `N = Σ A_j σ(ε_j)` of one set by direct summation (reference for tests).
    pub fn axial_force_direct(&self, eps0: f64, theta: f64, areas: &[f64]) -> f64 {
        self.direct(eps0, theta, areas).0
    }

    /// Moment of both sets by direct summation (reference for tests).
    pub fn moment_direct(&self, eps0: f64, theta: f64, areas: &[f64]) -> f64 {
        self.direct(eps0, theta, areas).1
    }

    fn direct(&self, eps0: f64, theta: f64, areas: &[f64]) -> (f64, f64) {
        let mut nsum = 0.0;
        let mut msum = 0.0;
        for (aj, &yj) in areas.iter().zip(&self.y) {
            let e = eps0 - theta * yj / self.spring_length;
            let s = if e > self.eps_y {
                self.sigma_y + self.a_t * self.ec * (e - self.eps_y)
            } else {
                self.ec * e
            };
            nsum += aj * s;
            msum += aj * s * yj;
        }
        (nsum, -2.0 * msum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::geometry::Geometry;

    fn section(a_t: f64) -> (Section, Vec<f64>) {
        let g = Geometry {
            outer_diameter: 152.0,
            inner_diameter: 30.0,
            layer_thickness: 3.0,
            layers: 20,
            shim_thickness: 3.0,
        };
        let (areas, ys) = g.spring_strips(20);
        let ec = 0.4644;
        let s = Section::new(&areas, &ys, ec, 3.24e-3, a_t, 150.0);
        (s, areas)
    }

    #[test]
    fn equilibrium_and_moment_match_direct_sums() {
        for a_t in [0.0, 0.05] {
            let (s, areas) = section(a_t);
            for &theta in &[-0.2, -0.05, -1e-4, 0.0, 1e-4, 0.03, 0.1, 0.3] {
                for &p in &[-30.0, 0.0, 89.0, 356.0, 1000.0] {
                    let r = s.respond(theta, p).unwrap();
                    let n = s.axial_force_direct(r.eps0, theta, &areas);
                    assert!((n + p).abs() < 1e-9 * (1.0 + p.abs()), "N {n} vs -P {p}");
                    let m = s.moment_direct(r.eps0, theta, &areas);
                    assert!((m - r.m2).abs() < 1e-9 * (1.0 + m.abs()));
                }
            }
        }
    }

    #[test]
    fn partials_match_central_differences_away_from_breakpoints() {
        let (s, _) = section(0.0);
        for &theta in &[-0.12, -0.031, 0.0137, 0.07, 0.21] {
            for &p in &[-20.0, 10.0, 178.0, 356.0] {
                let r = s.respond(theta, p).unwrap();
                let h = 1e-7;
                let rp = s.respond(theta + h, p).unwrap();
                let rm = s.respond(theta - h, p).unwrap();
                if rp.yielded != r.yielded || rm.yielded != r.yielded {
                    continue;
                }
                let fd = (rp.m2 - rm.m2) / (2.0 * h);
                assert!((fd - r.dm2_dtheta).abs() < 1e-6 * r.dm2_dtheta.abs().max(1.0));
                let hp = 1e-5;
                let rp = s.respond(theta, p + hp).unwrap();
                let rm = s.respond(theta, p - hp).unwrap();
                let fd = (rp.m2 - rm.m2) / (2.0 * hp);
                assert!((fd - r.dm2_dp).abs() < 1e-6 * r.dm2_dp.abs().max(1.0));
            }
        }
    }

    #[test]
    fn elastic_rotational_stiffness_and_capacity_error() {
        let (s, _) = section(0.0);
        let r = s.respond(1e-6, 100.0).unwrap();
        assert_eq!(r.yielded, 0);
        let k = 2.0 * 0.4644 * s.second_moment() / 150.0;
        assert!((r.dm2_dtheta - k).abs() < 1e-12 * k);
        assert!(r.dm2_dp.abs() < 1e-12);
        let cap = s.cavitation_capacity();
        assert!(matches!(
            s.respond(0.0, -1.01 * cap),
            Err(StepError::TensionCapacity { .. })
        ));
        assert!(s.respond(0.0, -0.99 * cap).is_ok());
    }

    #[test]
    fn piece_intercept_is_exact_and_zero_before_cavitation() {
        for a_t in [0.0, 0.05] {
            let (s, _) = section(a_t);
            for &theta in &[1e-9, 1e-4, 0.02, 0.1, 0.3] {
                for &p in &[-30.0, 0.0, 178.0, 356.0] {
                    let r = s.respond(theta, p).unwrap();
                    let lin = r.m0 + r.dm2_dtheta * theta;
                    assert!(
                        (lin - r.m2).abs() <= 1e-10 * r.m2.abs().max(1.0),
                        "{theta} {p}"
                    );
                    if r.yielded == 0 {
                        assert_eq!(r.m0, 0.0);
                        assert_eq!(r.dm2_dp, 0.0);
                    }
                }
            }
            assert_eq!(s.respond(0.0, 100.0).unwrap().m2, 0.0);
        }
    }

    #[test]
    fn odd_in_theta() {
        let (s, _) = section(0.0);
        for &theta in &[0.01, 0.1, 0.4] {
            let a = s.respond(theta, 200.0).unwrap();
            let b = s.respond(-theta, 200.0).unwrap();
            assert!((a.m2 + b.m2).abs() < 1e-9 * a.m2.abs());
            assert!((a.dm2_dtheta - b.dm2_dtheta).abs() < 1e-9 * a.dm2_dtheta);
            assert!((a.dm2_dp + b.dm2_dp).abs() < 1e-9 * (1.0 + a.dm2_dp.abs()));
            assert_eq!(a.yielded, -b.yielded);
        }
    }
}
