//! Drivers that reproduce the thesis's experiments the way an FE code would run them:
//! the element is displacement-driven, and a prescribed axial load is held by an outer
//! Newton iteration on the vertical shortening `w` using the element's own `K_ww`
//! ("thesis mode", `docs/theory.md` §6). Monotonic sweeps locate the critical point from the
//! sign change of `dF/du|_P`; cyclic protocols give the hysteresis loops.

use std::sync::Arc;

use crate::element::BasicElement2d;
use crate::error::{ElementError, StepError};
use crate::kernel::{Input2d, Step2d};
use crate::params::BearingParams;

/// Axial load levels of the thesis's monotonic tests (kN).
pub const THESIS_AXIAL_LOADS: [f64; 5] = [0.0, 89.0, 178.0, 268.0, 356.0];

/// Cyclic runs of the thesis §5.3.3: `(P kN, amplitude mm)`.
pub const THESIS_CYCLIC_RUNS: [(f64, f64); 3] = [(178.0, 150.0), (268.0, 125.0), (356.0, 100.0)];

/// One committed point of a driven history, with everything a CSV row needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The committed step (state, forces, tangent, report).
    pub step: Step2d,
    /// Outer (axial-load) iterations for this point; 0 when `w` was prescribed.
    pub axial_iterations: u32,
    /// Local Newton iterations spent on this point, over all outer iterations.
    pub local_iterations: u32,
}

impl Record {
    /// `dF/du|_P` of this point.
    pub fn lateral_stiffness(&self) -> f64 {
        self.step
            .tangent
            .map_or(f64::NAN, |t| t.lateral_stiffness_at_constant_axial_load())
    }
}

/// Options of the outer Newton iteration on `w` that holds `P`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialControl {
    /// Converged when `|P − P_target| ≤ tolerance · (|P_target| + force scale)`.
    pub tolerance: f64,
    /// Outer iterations allowed.
    pub max_iterations: u32,
}

impl Default for AxialControl {
    fn default() -> Self {
        AxialControl {
            tolerance: 1e-12,
            max_iterations: 50,
        }
    }
}

/// Solves the trial at lateral deformation `u` with the axial force held at `p_target`
/// (Newton on `w` with the element's `K_ww`); leaves the converged trial in `el`
/// (uncommitted). Returns the outer and total local iteration counts; where the load
/// cannot be held, an error [`load_not_held`] recognises.
pub fn trial_at_axial_load(
    el: &mut BasicElement2d,
    u: f64,
    p_target: f64,
    ctl: &AxialControl,
) -> Result<(u32, u32), StepError> {
    let scale = p_target.abs() + el.params().force_scale();
    // Predictor from the current trial's tangent.
    let t0 = el.trial();
    let k = el.basic_tangent().k;
    let mut w =
        t0.state.w() + (p_target - t0.forces.axial - k[(1, 0)] * (u - t0.state.u())) / k[(1, 1)];
    let mut local = 0;
    let mut best = f64::INFINITY;
    for it in 1..=ctl.max_iterations {
        let step = el.set_trial_basic(&Input2d::new(u, w).with_dt(el.time_increment()))?;
        local += step.report.iterations;
        let r = step.forces.axial - p_target;
        best = best.min(r.abs() / scale);
        if r.abs() <= ctl.tolerance * scale {
            return Ok((it, local));
        }
        let kww = el.basic_tangent().k[(1, 1)];
        w -= r / kww;
        if !(kww > 0.0 && w.is_finite()) {
            break;
        }
    }
    Err(StepError::NoConvergence {
        iterations: local,
        substeps: 0,
        residual: best,
        u,
        w,
    })
}

/// Whether `e`, an error of [`trial_at_axial_load`], says that the load could not be
/// held at that `u`: the outer iteration on `w` found no equilibrium (no iterate with
/// `K_ww > 0`, or none within its iterations; reported as `NoConvergence` with 0
/// sub-steps, which the local solve never reports) — where a bearing under that load
/// would collapse — rather than a failed local solve.
pub fn load_not_held(e: &StepError) -> bool {
    matches!(e, StepError::NoConvergence { substeps: 0, .. })
}

/// Drives a fresh element at constant axial load `p` along the lateral path `us`
/// (applying `p` at `u = 0` first), committing after every point.
pub fn run_at_axial_load(
    params: &Arc<BearingParams>,
    p: f64,
    us: &[f64],
    ctl: &AxialControl,
) -> Result<Vec<Record>, ElementError> {
    let mut el = BasicElement2d::new(params.clone())?;
    trial_at_axial_load(&mut el, 0.0, p, ctl)?;
    el.commit()?;
    let mut out = Vec::with_capacity(us.len());
    for &u in us {
        let (outer, local) = trial_at_axial_load(&mut el, u, p, ctl)?;
        el.commit()?;
        out.push(Record {
            step: el.trial().clone(),
            axial_iterations: outer,
            local_iterations: local,
        });
    }
    Ok(out)
}

/// Drives a fresh element through prescribed `(u, w)` pairs, committing after each.
pub fn run_displacements(
    params: &Arc<BearingParams>,
    path: &[(f64, f64)],
) -> Result<Vec<Record>, ElementError> {
    let mut el = BasicElement2d::new(params.clone())?;
    let mut out = Vec::with_capacity(path.len());
    for &(u, w) in path {
        let step = el
            .set_trial_basic(&Input2d::new(u, w).with_dt(el.time_increment()))?
            .clone();
        el.commit()?;
        out.push(Record {
            local_iterations: step.report.iterations,
            step,
            axial_iterations: 0,
        });
    }
    Ok(out)
}

/// `0, du, 2du, …, u_max` (the last point exactly `u_max`).
pub fn monotonic_path(u_max: f64, du: f64) -> Vec<f64> {
    let n = (u_max / du).round() as usize;
    (0..=n).map(|i| u_max * i as f64 / n as f64).collect()
}

/// Cycles `0 → +A → −A → 0` at steps of `du` for each amplitude, `cycles` times each.
pub fn cyclic_path(amplitudes: &[f64], cycles: u32, du: f64) -> Vec<f64> {
    let mut out = vec![0.0];
    let leg = |from: f64, to: f64, out: &mut Vec<f64>| {
        let n = ((to - from).abs() / du).round().max(1.0) as usize;
        for i in 1..=n {
            out.push(from + (to - from) * i as f64 / n as f64);
        }
    };
    for &a in amplitudes {
        for _ in 0..cycles {
            leg(0.0, a, &mut out);
            leg(a, -a, &mut out);
            leg(-a, 0.0, &mut out);
        }
    }
    out
}

/// A critical point: where `dF/du|_P` first changes sign from positive to negative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint {
    /// Critical displacement `u_cr` (mm).
    pub u: f64,
    /// Critical shear force `F_cr` (kN).
    pub force: f64,
}

/// Locates the first critical point of a monotonic record (`u` increasing): between the
/// two points where `k = dF/du|_P` changes sign, `k` is interpolated linearly, so
/// `u_cr = u_i + Δ·k_i/(k_i − k_{i+1})` and `F_cr = F_i + k_i·(u_cr − u_i)/2` (the
/// integral of the interpolated tangent): not snapped to the grid.
pub fn critical_point(records: &[Record]) -> Option<CriticalPoint> {
    critical_point_of(
        records
            .iter()
            .map(|r| (r.step.state.u(), r.step.forces.shear, r.lateral_stiffness())),
    )
}

/// [`critical_point`] of a curve given as `(u, F, dF/du|_P)` points, `u` increasing (e.g.
/// read back from the `u`, `F`, `dF_du_P` columns of `lrb run`).
pub fn critical_point_of(
    points: impl IntoIterator<Item = (f64, f64, f64)>,
) -> Option<CriticalPoint> {
    let mut prev: Option<(f64, f64, f64)> = None;
    points.into_iter().find_map(|b| {
        let a = prev.replace(b)?;
        let ((ua, fa, ka), (ub, _, kb)) = (a, b);
        (ka > 0.0 && kb <= 0.0).then(|| {
            let xi = (ub - ua) * ka / (ka - kb);
            CriticalPoint {
                u: ua + xi,
                force: fa + 0.5 * ka * xi,
            }
        })
    })
}

/// Monotonic push at constant `p` from 0 to `u_max` at steps `du`, and its critical point.
pub fn monotonic_sweep(
    params: &Arc<BearingParams>,
    p: f64,
    u_max: f64,
    du: f64,
) -> Result<(Vec<Record>, Option<CriticalPoint>), ElementError> {
    let recs = run_at_axial_load(
        params,
        p,
        &monotonic_path(u_max, du),
        &AxialControl::default(),
    )?;
    let cp = critical_point(&recs);
    Ok((recs, cp))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths() {
        assert_eq!(monotonic_path(3.0, 1.0), vec![0.0, 1.0, 2.0, 3.0]);
        let c = cyclic_path(&[2.0], 1, 1.0);
        assert_eq!(c, vec![0.0, 1.0, 2.0, 1.0, 0.0, -1.0, -2.0, -1.0, 0.0]);
    }
}
