//! Tangent verification as a feature: compare the consistent tangent with central finite
//! differences of the converged forces **from the same committed state** (never from a
//! trial state, the classic bug), entry by entry. FE developers can call this in their
//! own tests; `lrb check-tangent` exposes it.
//!
//! The model is piecewise smooth: cavitated-spring sets, the Bouc–Wen branch
//! `sgn(z·Δu)`, `sgn(u)` of `G(|u|)` and `sgn(Δu)` switch at kinks. A stencil whose four
//! perturbed solutions are not all in the same [`Regime`] as the centre straddles a kink,
//! where no derivative exists; such states are reported as not smooth (and skipped by
//! the random check, which counts them).

use std::sync::Arc;

use nalgebra::Matrix2;

use crate::drivers::{AxialControl, trial_at_axial_load};
use crate::element::LeadRubberElement;
use crate::error::StepError;
use crate::kernel::{Input, Regime, State, TangentKind, integrate};
use crate::params::BearingParams;
use crate::rng::SplitMix64;

/// Result of one tangent check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentCheck {
    /// The consistent tangent `[[∂F/∂u, ∂F/∂w], [∂P/∂u, ∂P/∂w]]`.
    pub analytic: Matrix2<f64>,
    /// Finite differences of the converged `(F, P)`: central differences at `h` and `h/2`
    /// combined by Richardson extrapolation (truncation error O(h⁴)).
    pub finite_difference: Matrix2<f64>,
    /// Relative error per entry, `|K − K_fd| / max(|K|, |K_fd|, floor)` with
    /// `floor = 1e-3·G0·Ab/Tr` (entries below 0.1 % of the bearing's own shear stiffness
    /// are compared at that level).
    pub relative_error: Matrix2<f64>,
    /// Largest entry of `relative_error`.
    pub worst: f64,
    /// The stencil stays inside one smooth regime (no kink crossed).
    pub smooth: bool,
    /// Regime at the centre.
    pub regime: Regime,
}

/// Default relative finite-difference step: `h = 1e-4·Tr` for both `u` and `w` (with
/// Richardson extrapolation the truncation error is ~(h/L)⁴, so a larger step that keeps
/// round-off small is the better choice).
pub const DEFAULT_RELATIVE_STEP: f64 = 1e-4;

/// Checks the tangent at trial `input` from committed `state0`, with step
/// `h = rel_step·Tr`.
pub fn check_tangent(
    p: &BearingParams,
    state0: &State,
    input: &Input,
    rel_step: f64,
) -> Result<TangentCheck, StepError> {
    let centre = integrate(p, state0, input, TangentKind::Consistent)?;
    let k = centre.tangent.expect("consistent tangent requested").k;
    let h = rel_step * p.length_scale();
    let mut smooth = true;
    // Central differences at h and h/2, combined by Richardson extrapolation
    // (4·D(h/2) − D(h))/3, whose truncation error is O(h⁴): the comparison then measures
    // the tangent, not the difference formula.
    let mut central = |step: f64| -> Result<Matrix2<f64>, StepError> {
        let mut fd = Matrix2::zeros();
        for c in 0..2 {
            let mut plus = *input;
            let mut minus = *input;
            if c == 0 {
                plus.u += step;
                minus.u -= step;
            } else {
                plus.w += step;
                minus.w -= step;
            }
            let a = integrate(p, state0, &plus, TangentKind::None)?;
            let b = integrate(p, state0, &minus, TangentKind::None)?;
            smooth &=
                a.report.regime == centre.report.regime && b.report.regime == centre.report.regime;
            fd[(0, c)] = (a.forces.shear - b.forces.shear) / (2.0 * step);
            fd[(1, c)] = (a.forces.axial - b.forces.axial) / (2.0 * step);
        }
        Ok(fd)
    };
    let coarse = central(h)?;
    let fine = central(0.5 * h)?;
    let fd = (fine * 4.0 - coarse) / 3.0;
    let floor = 1e-3 * p.derived().shear_stiffness;
    let rel = k.zip_map(&fd, |a, b| (a - b).abs() / a.abs().max(b.abs()).max(floor));
    Ok(TangentCheck {
        analytic: k,
        finite_difference: fd,
        relative_error: rel,
        worst: rel.max(),
        smooth,
        regime: centre.report.regime,
    })
}

/// What the random states covered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Coverage {
    /// Lead loading (`z·Δu > 0`) on a virgin or monotonic branch.
    pub loading: usize,
    /// Lead unloading (`z·Δu < 0`).
    pub unloading: usize,
    /// Lead loading again after a reversal in the committed history.
    pub reloading: usize,
    /// `u > 0`.
    pub positive_u: usize,
    /// `u < 0`.
    pub negative_u: usize,
    /// Axial tension (`P < 0`).
    pub tension: usize,
    /// Axial compression (`P > 0`).
    pub compression: usize,
    /// Past the critical point (`dF/du|_P < 0`).
    pub past_critical: usize,
}

/// Summary of [`check_random_states`].
#[derive(Debug, Clone, PartialEq)]
pub struct RandomCheck {
    /// States whose stencil was smooth and that were compared.
    pub checked: usize,
    /// States skipped because the stencil crossed a kink.
    pub skipped_near_kink: usize,
    /// Worst relative error over the checked states.
    pub worst: f64,
    /// The state, trial and check of the worst case.
    pub worst_case: Option<(State, Input, TangentCheck)>,
    /// What the checked states covered.
    pub coverage: Coverage,
}

/// Random committed states and trials (seeded, reproducible): each sample drives a fresh
/// element at a random axial load (tension to 80 % of the two-spring critical load)
/// through one or two random lateral excursions (so the lead has a loading history, often
/// with a reversal), commits, then checks a random trial increment `(Δu, Δw)` from there.
pub fn check_random_states(
    params: &Arc<BearingParams>,
    samples: usize,
    seed: u64,
) -> Result<RandomCheck, StepError> {
    let p = params.as_ref();
    let mut rng = SplitMix64::new(seed);
    let d = p.derived();
    let u_range = 1.2 * d.geometry.outer_diameter;
    let p_min = -0.5 * p.section().cavitation_capacity();
    let p_max = 0.8 * d.critical_load;
    let mut out = RandomCheck {
        checked: 0,
        skipped_near_kink: 0,
        worst: 0.0,
        worst_case: None,
        coverage: Coverage::default(),
    };
    let ctl = AxialControl::default();
    let mut attempts = 0usize;
    while out.checked + out.skipped_near_kink < samples {
        attempts += 1;
        if attempts > 20 * samples.max(1) {
            break;
        }
        let load = if rng.unit() < 0.2 {
            rng.uniform(p_min, 0.0)
        } else {
            rng.uniform(0.0, p_max)
        };
        let mut el = LeadRubberElement::new(params.clone());
        if trial_at_axial_load(&mut el, 0.0, load, &ctl).is_err() {
            continue;
        }
        el.commit();
        let legs = 1 + rng.below(2) as usize;
        let mut reversed = false;
        let mut last_dir = 0.0f64;
        let mut ok = true;
        for _ in 0..legs {
            let target = rng.uniform(-u_range, u_range) * rng.unit().sqrt();
            let from = el.committed().u;
            let n = ((target - from).abs() / 2.0).ceil().max(1.0) as usize;
            for i in 1..=n {
                let u = from + (target - from) * i as f64 / n as f64;
                if trial_at_axial_load(&mut el, u, load, &ctl).is_err() {
                    ok = false;
                    break;
                }
                el.commit();
            }
            let dir = (target - from).signum();
            if last_dir != 0.0 && dir != last_dir {
                reversed = true;
            }
            last_dir = dir;
            if !ok {
                break;
            }
        }
        if !ok {
            continue;
        }
        let s0 = *el.committed();
        let du = rng.uniform(-1.0, 1.0) * 0.1 * d.rubber_thickness;
        let dw = rng.uniform(-1.0, 1.0) * 1e-3 * d.rubber_thickness;
        let input = Input {
            u: s0.u + du,
            w: s0.w + dw,
        };
        let Ok(check) = check_tangent(p, &s0, &input, DEFAULT_RELATIVE_STEP) else {
            continue;
        };
        if !check.smooth {
            out.skipped_near_kink += 1;
            continue;
        }
        out.checked += 1;
        let step = integrate(p, &s0, &input, TangentKind::Consistent)?;
        let c = &mut out.coverage;
        match check.regime.lead_branch {
            1 if reversed || s0.z * du < 0.0 => c.reloading += 1,
            1 => c.loading += 1,
            -1 => c.unloading += 1,
            _ => {}
        }
        if input.u > 0.0 {
            c.positive_u += 1;
        } else if input.u < 0.0 {
            c.negative_u += 1;
        }
        if step.forces.axial < 0.0 {
            c.tension += 1;
        } else {
            c.compression += 1;
        }
        if step.report.past_critical {
            c.past_critical += 1;
        }
        if check.worst > out.worst || out.worst_case.is_none() {
            out.worst = check.worst.max(out.worst);
            out.worst_case = Some((s0, input, check));
        }
    }
    Ok(out)
}
