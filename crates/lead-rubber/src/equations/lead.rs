//! The lead core's step whose strength is scaled by its temperature and its axial load
//! (`docs/theory.md` §13.2, §14), written once for both geometries: generic over the
//! core's deformation space ([`LeadSpace`]: one component in 2-D, two in 3-D).

use std::ops::{Mul, Sub};

use nalgebra::Vector2;

use super::{HeatedStep, History};
use crate::error::StepError;
use crate::physics::heating::{self, Heating};
use crate::physics::lead_core::{BiaxialResidual, LeadCore, LeadResidual};

/// The lateral deformation space of a geometry (`u`, `z`, the tilt): `f64` in 2-D,
/// `Vector2<f64>` in 3-D, with the lead core's backward-Euler step in it.
pub(crate) trait LeadSpace: Copy + Sub<Output = Self> + Mul<f64, Output = Self> {
    /// The residual of the backward-Euler step and its partials.
    type Residual: Copy;
    /// The value from the first one (2-D) or two (3-D) entries of `values`.
    fn read(values: &[f64]) -> Self;
    /// As a vector of the plane (`(x, 0)` in 2-D).
    fn planar(self) -> Vector2<f64>;
    /// `|x|`: the magnitude (absolute value in 2-D, Euclidean norm in 3-D).
    fn magnitude(self) -> f64;
    /// Whether a lateral increment moves the core (a component is non-zero).
    fn moved(self) -> bool;
    /// The step's heat summed over the components (`heating::step_heat` each, with the
    /// coefficient `c`) and its gradients in `z1` and `du`.
    fn step_heat(c: f64, z0: Self, z1: Self, du: Self) -> (f64, Self, Self);
    /// The plain backward-Euler step of `core` from `z0` over `du`.
    fn plain_step(core: &LeadCore, z0: Self, du: Self) -> Result<Self, StepError>;
    /// The residual of the step from `z0` over `du` at `z`.
    fn residual(core: &LeadCore, z: Self, z0: Self, du: Self) -> Self::Residual;
    /// `∂R/∂uy` of a residual.
    fn dr_duy(g: &Self::Residual) -> Self;
    /// Adds `a·bᵀ` to `∂R/∂z` and `a·cᵀ` to `∂R/∂u` (the partials through the heat).
    fn add_partials(g: &mut Self::Residual, a: Self, dz: Self, du: Self);
    /// `|R|`.
    fn residual_norm(g: &Self::Residual) -> f64;
    /// The Newton correction `(∂R/∂z)⁻¹·R`, `None` where `∂R/∂z` is singular.
    fn newton_step(g: &Self::Residual) -> Option<Self>;
    /// The residual's value as a scalar, where the space has one component (2-D);
    /// `None` in 3-D (no bracketing of a vector equation).
    fn scalar(g: &Self::Residual) -> Option<f64>;
    /// `z + t·e` along the space's first axis (2-D only).
    fn shifted(self, t: f64) -> Self;
}

impl LeadSpace for f64 {
    type Residual = LeadResidual;

    fn read(values: &[f64]) -> f64 {
        values[0]
    }

    fn planar(self) -> Vector2<f64> {
        Vector2::new(self, 0.0)
    }

    fn magnitude(self) -> f64 {
        self.abs()
    }

    fn moved(self) -> bool {
        self != 0.0
    }

    fn step_heat(c: f64, z0: f64, z1: f64, du: f64) -> (f64, f64, f64) {
        heating::step_heat(c, z0, z1, du)
    }

    fn plain_step(core: &LeadCore, z0: f64, du: f64) -> Result<f64, StepError> {
        Ok(core.solve(z0, du))
    }

    fn residual(core: &LeadCore, z: f64, z0: f64, du: f64) -> LeadResidual {
        core.residual(z, z0, du)
    }

    fn dr_duy(g: &LeadResidual) -> f64 {
        g.dr_duy
    }

    fn add_partials(g: &mut LeadResidual, a: f64, dz: f64, du: f64) {
        g.dr_dz += a * dz;
        g.dr_du += a * du;
    }

    fn residual_norm(g: &LeadResidual) -> f64 {
        g.r.abs()
    }

    fn newton_step(g: &LeadResidual) -> Option<f64> {
        (g.dr_dz != 0.0).then(|| g.r / g.dr_dz)
    }

    fn scalar(g: &LeadResidual) -> Option<f64> {
        Some(g.r)
    }

    fn shifted(self, t: f64) -> f64 {
        self + t
    }
}

impl LeadSpace for Vector2<f64> {
    type Residual = BiaxialResidual;

    fn read(values: &[f64]) -> Vector2<f64> {
        Vector2::new(values[0], values[1])
    }

    fn planar(self) -> Vector2<f64> {
        self
    }

    fn magnitude(self) -> f64 {
        Vector2::norm(&self)
    }

    fn moved(self) -> bool {
        self[0] != 0.0 || self[1] != 0.0
    }

    fn step_heat(
        c: f64,
        z0: Vector2<f64>,
        z1: Vector2<f64>,
        du: Vector2<f64>,
    ) -> (f64, Vector2<f64>, Vector2<f64>) {
        let (mut q, mut dq_dz, mut dq_du) = (0.0, Vector2::zeros(), Vector2::zeros());
        for a in 0..2 {
            let (qa, dz, du_) = heating::step_heat(c, z0[a], z1[a], du[a]);
            q += qa;
            dq_dz[a] = dz;
            dq_du[a] = du_;
        }
        (q, dq_dz, dq_du)
    }

    fn plain_step(
        core: &LeadCore,
        z0: Vector2<f64>,
        du: Vector2<f64>,
    ) -> Result<Vector2<f64>, StepError> {
        core.solve_biaxial(&z0, &du)
            .map_err(|f| StepError::LeadCoreNoConvergence {
                iterations: f.iterations,
                residual: f.residual,
            })
    }

    fn residual(
        core: &LeadCore,
        z: Vector2<f64>,
        z0: Vector2<f64>,
        du: Vector2<f64>,
    ) -> BiaxialResidual {
        core.residual_biaxial(&z, &z0, &du)
    }

    fn dr_duy(g: &BiaxialResidual) -> Vector2<f64> {
        g.dr_duy
    }

    fn add_partials(g: &mut BiaxialResidual, a: Vector2<f64>, dz: Vector2<f64>, du: Vector2<f64>) {
        g.dr_dz += a * dz.transpose();
        g.dr_du += a * du.transpose();
    }

    fn residual_norm(g: &BiaxialResidual) -> f64 {
        g.r.norm()
    }

    fn newton_step(g: &BiaxialResidual) -> Option<Vector2<f64>> {
        g.dr_dz.try_inverse().map(|inv| inv * g.r)
    }

    fn scalar(_: &BiaxialResidual) -> Option<f64> {
        None
    }

    fn shifted(self, t: f64) -> Vector2<f64> {
        self + Vector2::new(t, 0.0)
    }
}

/// The heat the core dissipates over the step to `(u, z)` (summed over the components)
/// and the end of the heated step (`docs/theory.md` §13.2), with `∂q/∂z`, `∂q/∂u`.
pub(crate) fn heated_step<L: LeadSpace>(
    lead: &LeadCore,
    h: &Heating,
    z: L,
    u: L,
    hist: &History<'_, L>,
) -> (HeatedStep, L, L) {
    let du = u - hist.u0;
    let c = (1.0 - lead.alpha) * lead.stiffness;
    let (q, dq_dz, dq_du) = L::step_heat(c, hist.z0, z, du);
    (
        HeatedStep::of(h, &hist.thermal, q, du.moved()),
        dq_dz,
        dq_du,
    )
}

/// R7 of a core whose strength is scaled by its temperature and its axial load
/// (`docs/theory.md` §13.2, §14): the backward-Euler step with `uy = uy0·φ(rise1(z,
/// u))·π`, with its total partials in `z` and `u` (through the temperature), `∂R7/∂π`
/// and the heating law's piece.
pub(crate) fn scaled_residual<L: LeadSpace>(
    lead: &LeadCore,
    heating: Option<&Heating>,
    pi: f64,
    z: L,
    u: L,
    hist: &History<'_, L>,
) -> (L::Residual, L, i8) {
    let uy0 = lead.yield_displacement;
    let heat = heating.map(|h| heated_step(lead, h, z, u, hist));
    let factor = heat.map_or(1.0, |(step, _, _)| step.factor);
    let core = LeadCore {
        yield_displacement: uy0 * factor * pi,
        ..*lead
    };
    let mut g = L::residual(&core, z, hist.z0, u - hist.u0);
    if let Some((step, dq_dz, dq_du)) = heat {
        let through_q = L::dr_duy(&g) * (uy0 * pi * step.dfactor_dq);
        L::add_partials(&mut g, through_q, dq_dz, dq_du);
    }
    let dr_dpi = L::dr_duy(&g) * (uy0 * factor);
    (g, dr_dpi, heat.map_or(0, |(step, _, _)| step.piece))
}

/// Newton iterations of the heated step beyond the plain one.
const HEATED_ITERATIONS: usize = 20;

/// The core's step to `u` at a fixed axial factor `π`: the plain backward-Euler step at
/// the committed strength, then, heated, Newton on the scaled R7 to `8ε·max(uy, |z0|)`
/// (the temperature changes little over a step). What it reached is left to the
/// bearing's Newton if it does not converge or `∂R7/∂z` is singular.
pub(crate) fn solve_step<L: LeadSpace>(
    lead: &LeadCore,
    heating: Option<&Heating>,
    pi: f64,
    u: L,
    hist: &History<'_, L>,
) -> Result<L, StepError> {
    let committed = heating.map_or(1.0, |h| h.strength_factor(hist.thermal.rise0).0);
    let start = LeadCore {
        yield_displacement: lead.yield_displacement * committed * pi,
        ..*lead
    };
    let mut z = L::plain_step(&start, hist.z0, u - hist.u0)?;
    if heating.is_none() {
        return Ok(z);
    }
    let tol = 8.0 * f64::EPSILON * lead.yield_displacement.max(hist.z0.magnitude());
    for _ in 0..HEATED_ITERATIONS {
        let g = scaled_residual(lead, heating, pi, z, u, hist).0;
        if L::residual_norm(&g) <= tol {
            return Ok(z);
        }
        match L::newton_step(&g) {
            Some(dz) if (z - dz).magnitude().is_finite() => z = z - dz,
            _ => break,
        }
    }
    // `z` is finite: the plain step's, or a finite Newton iterate.
    Ok(bracketed(lead, heating, pi, u, hist, z, tol).unwrap_or(z))
}

/// Steps of [`bracketed`] in its bracket (bisection alone halves a bracket of `1e16·uy`
/// to round-off in about 110).
const BRACKET_ITERATIONS: usize = 200;

/// The heated step of a uniaxial core (2-D) where Newton from the plain step did not
/// converge: `R7(z)` with the heat of the step in the strength can have a local extremum
/// of the same sign as the residual between the plain step and the root (a strength
/// that falls steeply with the step's heat, in a core small for its stiffness), a trap
/// for Newton and for the bearing's own Newton on its merit (the step then converged or
/// not by the rounding of its unit system). `R7` is continuous in `z`: a sign change is
/// searched outward from `start` on both sides (the nearest root first), then
/// safeguarded Newton (bisection when a step leaves the bracket) to `tol` or to the
/// bracket's round-off. `None` in 3-D or if no sign change is found (the bearing's
/// Newton then has the last iterate and reports the failure).
#[cold]
#[inline(never)]
fn bracketed<L: LeadSpace>(
    lead: &LeadCore,
    heating: Option<&Heating>,
    pi: f64,
    u: L,
    hist: &History<'_, L>,
    start: L,
    tol: f64,
) -> Option<L> {
    let eval = |z: L| scaled_residual(lead, heating, pi, z, u, hist).0;
    let r0 = L::scalar(&eval(start))?;
    if !r0.is_finite() {
        return None;
    }
    // Outward in steps growing by 1.5 from uy/64 (to 1e16·uy): the first point of the
    // other sign and the one before it on that side bracket the nearest root.
    let mut bracket = None;
    let mut step = lead.yield_displacement / 64.0;
    let mut before = [0.0; 2];
    'search: for _ in 0..100 {
        for (side, dir) in [-1.0, 1.0].into_iter().enumerate() {
            let t = dir * step;
            let rt = L::scalar(&eval(start.shifted(t)))?;
            if rt.is_finite() && (rt > 0.0) != (r0 > 0.0) {
                bracket = Some((before[side], t));
                break 'search;
            }
            before[side] = t;
        }
        step *= 1.5;
    }
    // Safeguarded Newton in the bracket `(a, b)`, `a` on the side of `r0`'s sign.
    let (mut a, mut b) = bracket?;
    let mut t = 0.5 * (a + b);
    let mut best = (f64::INFINITY, t);
    for _ in 0..BRACKET_ITERATIONS {
        let g = eval(start.shifted(t));
        let r = L::scalar(&g)?;
        if r.abs() < best.0 {
            best = (r.abs(), t);
        }
        if r.abs() <= tol {
            break;
        }
        if (r > 0.0) == (r0 > 0.0) {
            a = t;
        } else {
            b = t;
        }
        let mid = 0.5 * (a + b);
        if mid == a || mid == b {
            break;
        }
        t = match L::newton_step(&g).map(|dz| t - dz.planar().x) {
            Some(n) if (n - a) * (n - b) < 0.0 => n,
            _ => mid,
        };
    }
    Some(start.shifted(best.1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::{SpringHistory, ThermalHistory};
    use crate::params::BearingParams;

    fn heated() -> BearingParams {
        let mut spec = BearingParams::preset("thesis-lrb").unwrap().spec().clone();
        spec.lead.as_mut().unwrap().heating = Some(Default::default());
        BearingParams::new(spec).unwrap()
    }

    fn history<L>(u0: L, z0: L) -> History<'static, L> {
        History {
            u0,
            z0,
            springs: SpringHistory::VIRGIN,
            thermal: ThermalHistory {
                rise0: 40.0,
                t0: 3.0,
                dt: 0.02,
            },
        }
    }

    /// The heated step meets its tolerance `8ε·max(uy, |z0|)` in both spaces, and the
    /// biaxial step along an axis is the uniaxial one (to 1e-12 of `uy`; the two residuals
    /// are different formulas of the same law).
    #[test]
    fn heated_step_converges_and_along_an_axis_is_the_uniaxial_one() {
        let p = heated();
        let (lead, h) = (p.lead().unwrap(), p.heating());
        let uy = lead.yield_displacement;
        for (u0, z0, u) in [
            (0.0, 0.0, 3.0),
            (40.0, 8.0, 45.0),
            (40.0, 8.0, 30.0),
            (-85.0, -10.0, -90.0),
        ] {
            let z1 = solve_step(lead, h, 0.8, u, &history(u0, z0)).unwrap();
            let hist2 = history(Vector2::new(u0, 0.0), Vector2::new(z0, 0.0));
            let z2 = solve_step(lead, h, 0.8, Vector2::new(u, 0.0), &hist2).unwrap();
            let tol = 8.0 * f64::EPSILON * uy.max(z0.abs());
            let g1 = scaled_residual(lead, h, 0.8, z1, u, &history(u0, z0)).0;
            let g2 = scaled_residual(lead, h, 0.8, z2, Vector2::new(u, 0.0), &hist2).0;
            assert!(f64::residual_norm(&g1) <= tol, "2-D residual {}", g1.r);
            assert!(Vector2::residual_norm(&g2) <= tol, "3-D residual {}", g2.r);
            assert!((z2.x - z1).abs() <= 1e-12 * uy, "{} vs {z1}", z2.x);
            assert_eq!(z2.y, 0.0);
        }
    }
}
