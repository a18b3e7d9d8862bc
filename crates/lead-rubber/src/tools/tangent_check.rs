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

use nalgebra::{SMatrix, SVector, Vector2, Vector3};

use super::drivers::{AxialControl, load_not_held, trial_at_axial_load};
use super::rng::SplitMix64;
use crate::element::BasicElement2d;
use crate::error::{ElementError, StepError};
use crate::kernel::{
    Bearing3d, Input2d, Input3d, Regime, State2d, State3d, TangentKind, initial_step, integrate,
};
use crate::params::BearingParams;

/// Result of one tangent check: `NF` forces against `ND` deformations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check<const NF: usize, const ND: usize> {
    /// The consistent tangent.
    pub analytic: SMatrix<f64, NF, ND>,
    /// Finite differences of the converged forces: central differences at `h` and `h/2`
    /// combined by Richardson extrapolation (truncation error O(h⁴)).
    pub finite_difference: SMatrix<f64, NF, ND>,
    /// Relative error per entry, `|K − K_fd| / max(|K|, |K_fd|, floor)`; the floor of row
    /// `i` is 0.1 % of the larger of the bearing's shear stiffness `G0·Ab/Tr` and the row's
    /// largest entry (entries far below their row's scale are compared at that level).
    pub relative_error: SMatrix<f64, NF, ND>,
    /// Largest entry of `relative_error`.
    pub worst: f64,
    /// The stencil stays inside one smooth regime (no kink crossed).
    pub smooth: bool,
    /// Regime at the centre.
    pub regime: Regime,
}

/// Check of the 2-D tangent `[[∂F/∂u, ∂F/∂w], [∂P/∂u, ∂P/∂w]]`.
pub type TangentCheck2d = Check<2, 2>;
/// Check of the 3-D tangent, rows `(F_y, F_z, P)`, columns `(u_y, u_z, w)`.
pub type TangentCheck3d = Check<3, 3>;

/// Default relative finite-difference step: `h = 1e-4·Tr` for every deformation (with
/// Richardson extrapolation the truncation error is ~(h/L)⁴, so a larger step that keeps
/// round-off small is the better choice).
pub const DEFAULT_RELATIVE_STEP: f64 = 1e-4;

/// Floor of the comparison per row: 0.1 % of the bearing's shear stiffness, or of the
/// row's largest entry if that is larger (a force's finite differences carry round-off
/// of order ε·|force|/h, so entries far below the row's own scale cannot be resolved).
fn row_floors<const NF: usize, const ND: usize>(
    p: &BearingParams,
    analytic: &SMatrix<f64, NF, ND>,
) -> SVector<f64, NF> {
    let base = 1e-3 * p.derived().shear_stiffness;
    SVector::from_fn(|i, _| {
        let row_max = (0..ND).fold(0.0f64, |m, j| m.max(analytic[(i, j)].abs()));
        base.max(1e-3 * row_max)
    })
}

/// `|a − b| / max(|a|, |b|, floor of the row)` entry by entry.
fn relative_difference<const NF: usize, const ND: usize>(
    a: &SMatrix<f64, NF, ND>,
    b: &SMatrix<f64, NF, ND>,
    floors: &SVector<f64, NF>,
) -> SMatrix<f64, NF, ND> {
    SMatrix::from_fn(|i, j| {
        let (x, y) = (a[(i, j)], b[(i, j)]);
        (x - y).abs() / x.abs().max(y.abs()).max(floors[i])
    })
}

/// The finite-difference core shared by the 2-D and 3-D checks: `eval` solves the
/// trial at a deformation (always from the same committed state) and returns the forces
/// and the regime.
fn compare<const NF: usize, const ND: usize>(
    p: &BearingParams,
    analytic: SMatrix<f64, NF, ND>,
    centre: Regime,
    d: SVector<f64, ND>,
    rel_step: f64,
    mut eval: impl FnMut(&SVector<f64, ND>) -> Result<(SVector<f64, NF>, Regime), StepError>,
) -> Result<Check<NF, ND>, StepError> {
    let h = rel_step * p.length_scale();
    let mut smooth = true;
    // Central differences at h and h/2, combined by Richardson extrapolation
    // (4·D(h/2) − D(h))/3: the comparison then measures the tangent, not the formula.
    let mut central = |step: f64| -> Result<SMatrix<f64, NF, ND>, StepError> {
        let mut fd = SMatrix::<f64, NF, ND>::zeros();
        for c in 0..ND {
            let (mut plus, mut minus) = (d, d);
            plus[c] += step;
            minus[c] -= step;
            let (fp, rp) = eval(&plus)?;
            let (fm, rm) = eval(&minus)?;
            smooth &= rp == centre && rm == centre;
            fd.set_column(c, &((fp - fm) / (2.0 * step)));
        }
        Ok(fd)
    };
    // Where the response curves on a scale near `h` (a lead core whose strength changes
    // by tens of percent per kN of axial load near `P = 0`, `docs/theory.md` §14), the
    // two stencils disagree: the step is halved (up to 6 times) until they agree to 1e-4
    // of each entry (floored as in the comparison below), and the last pair is
    // extrapolated. Elsewhere they agree at once and nothing changes.
    let floors = row_floors(p, &analytic);
    let (mut step, mut coarse) = (h, central(h)?);
    let mut fine = central(0.5 * step)?;
    for _ in 0..6 {
        if relative_difference(&fine, &coarse, &floors).max() <= 1e-4 {
            break;
        }
        step *= 0.5;
        coarse = fine;
        fine = central(0.5 * step)?;
    }
    let fd = (fine * 4.0 - coarse) / 3.0;
    let rel = relative_difference(&analytic, &fd, &floors);
    Ok(Check {
        analytic,
        finite_difference: fd,
        relative_error: rel,
        worst: rel.max(),
        smooth,
        regime: centre,
    })
}

/// The consistent tangent was asked for; a step without one is an internal error.
const NO_TANGENT: StepError = StepError::InvalidState("internal: no consistent tangent");

/// Checks the 2-D tangent at trial `input` from committed `state0`, with step
/// `h = rel_step·Tr`.
pub fn check_tangent_2d(
    p: &BearingParams,
    state0: &State2d,
    input: &Input2d,
    rel_step: f64,
) -> Result<TangentCheck2d, StepError> {
    let centre = integrate(p, state0, input, TangentKind::Consistent)?;
    let k = centre.tangent.ok_or(NO_TANGENT)?.k;
    compare(
        p,
        k,
        centre.report.regime,
        Vector2::new(input.u, input.w),
        rel_step,
        |d| {
            let trial = Input2d::new(d[0], d[1]).with_dt(input.dt);
            let s = integrate(p, state0, &trial, TangentKind::None)?;
            Ok((
                Vector2::new(s.forces.shear, s.forces.axial),
                s.report.regime,
            ))
        },
    )
}

/// Checks the 3-D tangent at trial `input` from committed `state0`.
pub fn check_tangent_3d(
    p: &BearingParams,
    state0: &State3d,
    input: &Input3d,
    rel_step: f64,
) -> Result<TangentCheck3d, StepError> {
    let centre = integrate(p, state0, input, TangentKind::Consistent)?;
    let k = centre.tangent.ok_or(NO_TANGENT)?.k;
    compare(
        p,
        k,
        centre.report.regime,
        Vector3::new(input.u[0], input.u[1], input.w),
        rel_step,
        |d| {
            let trial = Input3d::new([d[0], d[1]], d[2]).with_dt(input.dt);
            let s = integrate(p, state0, &trial, TangentKind::None)?;
            let f = s.forces;
            Ok((
                Vector3::new(f.shear[0], f.shear[1], f.axial),
                s.report.regime,
            ))
        },
    )
}

/// The time increment of the random states' steps: 0.02 s for a heated lead core (so
/// its conduction is in the checked tangent), 0 otherwise (the states as before).
fn step_time(p: &BearingParams) -> f64 {
    if p.heating().is_some() { 0.02 } else { 0.0 }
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
    /// Some vertical springs past cavitation at the trial.
    pub cavitated: usize,
    /// Some material fibres on a damaged (unloading/reloading) branch at the trial.
    pub damaged: usize,
    /// Tension beyond the springs' cavitation capacity `Ab·σc`.
    pub deep_tension: usize,
    /// Rubber shear strain `|u|/Tr` of the trial at 300 % or more (the large-strain
    /// range of `docs/theory.md` §3.1).
    pub large_strain: usize,
}

/// Samples drawn but not compared, by reason. A sample whose driven path or check fails
/// is a failure of the model unless a deformation left its range.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dropped {
    /// A deformation of the path or of the stencil is outside the model's range
    /// ([`StepError::OutOfRange`], `docs/reliability.md` §2): not a failure.
    pub out_of_range: usize,
    /// The committed state is tilted more than [`MAX_TILT`]: not compared, not a failure.
    pub tilted: usize,
    /// A local solve did not converge ([`StepError::NoConvergence`]): a failure.
    pub no_convergence: usize,
    /// The biaxial lead-core step did not converge: a failure.
    pub lead_core: usize,
    /// Any other error: a failure.
    pub other: usize,
    /// The first failure: where (`path` or `check`) and the error.
    pub first_failure: Option<(&'static str, StepError)>,
}

impl Dropped {
    /// Dropped samples that are failures (all but out of range and tilted).
    pub fn failures(&self) -> usize {
        self.no_convergence + self.lead_core + self.other
    }

    /// All dropped samples.
    pub fn total(&self) -> usize {
        self.out_of_range + self.tilted + self.failures()
    }

    /// Books one sample dropped at `stage` because of `e`.
    fn book(&mut self, stage: &'static str, e: StepError) {
        match e {
            StepError::OutOfRange { .. } => self.out_of_range += 1,
            StepError::NoConvergence { .. } => self.no_convergence += 1,
            StepError::LeadCoreNoConvergence { .. } => self.lead_core += 1,
            _ => self.other += 1,
        }
        if !matches!(e, StepError::OutOfRange { .. }) && self.first_failure.is_none() {
            self.first_failure = Some((stage, e));
        }
    }
}

/// Summary of [`check_random_states_2d`] and [`check_random_states_3d`]: every drawn
/// sample is checked, skipped near a kink or dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomCheck<S, I, C> {
    /// States whose stencil was smooth and that were compared.
    pub checked: usize,
    /// States skipped because the stencil crossed a kink.
    pub skipped_near_kink: usize,
    /// Samples whose path or check did not give a comparison, by reason.
    pub dropped: Dropped,
    /// Worst relative error over the checked states.
    pub worst: f64,
    /// The state, trial and check of the worst case.
    pub worst_case: Option<(S, I, C)>,
    /// What the checked states covered.
    pub coverage: Coverage,
    /// The springs' cavitation capacity `Ab·σc` (for the coverage of deep tension).
    capacity: f64,
}

/// Summary of [`check_random_states_2d`].
pub type RandomCheck2d = RandomCheck<State2d, Input2d, TangentCheck2d>;
/// Summary of [`check_random_states_3d`].
pub type RandomCheck3d = RandomCheck<State3d, Input3d, TangentCheck3d>;

impl<S, I, C> RandomCheck<S, I, C> {
    fn new(p: &BearingParams) -> Self {
        RandomCheck {
            checked: 0,
            skipped_near_kink: 0,
            dropped: Dropped::default(),
            worst: 0.0,
            worst_case: None,
            coverage: Coverage::default(),
            capacity: p.section().cavitation_capacity(),
        }
    }

    /// Samples drawn so far.
    pub fn drawn(&self) -> usize {
        self.checked + self.skipped_near_kink + self.dropped.total()
    }

    /// Books one checked state: coverage (lead branch, side, axial sign, past critical)
    /// and the worst case.
    #[allow(clippy::too_many_arguments)]
    fn record(
        &mut self,
        worst: f64,
        regime: Regime,
        reloading: bool,
        side: f64,
        strain: f64,
        axial: f64,
        past_critical: bool,
        case: (S, I, C),
    ) {
        self.checked += 1;
        let c = &mut self.coverage;
        match regime.lead_branch {
            1 if reloading => c.reloading += 1,
            1 => c.loading += 1,
            -1 => c.unloading += 1,
            _ => {}
        }
        if side > 0.0 {
            c.positive_u += 1;
        } else if side < 0.0 {
            c.negative_u += 1;
        }
        if axial < 0.0 {
            c.tension += 1;
        } else {
            c.compression += 1;
        }
        if past_critical {
            c.past_critical += 1;
        }
        if regime.yielded_springs != 0 {
            c.cavitated += 1;
        }
        if regime.damaged_fibres > 0 {
            c.damaged += 1;
        }
        if axial < -self.capacity {
            c.deep_tension += 1;
        }
        if strain >= 3.0 {
            c.large_strain += 1;
        }
        if worst > self.worst || self.worst_case.is_none() {
            self.worst = worst.max(self.worst);
            self.worst_case = Some(case);
        }
    }
}

/// Committed states tilted more than this (rad) are not used: the column would have
/// rolled over long before (the thesis's curves stay below 0.3 rad).
pub const MAX_TILT: f64 = 0.6;

/// A random pull by displacement after the lateral legs, one sample in three: the plates
/// are pulled apart by 1 to 30 times the cavitation strain over `Tr` and let back part
/// of the way or not at all (so springs cavitate, are damaged and unload or reload, or
/// stay in deep tension). `None`: no pull this sample.
fn random_pull(p: &BearingParams, rng: &mut SplitMix64) -> Option<(f64, f64)> {
    if rng.unit() >= 1.0 / 3.0 {
        return None;
    }
    let tr = p.derived().rubber_thickness;
    let pull = rng.uniform(1.0, 30.0) * p.section().law().eps_c * tr;
    // Two in five stay pulled (deep tension), the others come back part of the way.
    let back = if rng.unit() < 0.4 { 0.0 } else { rng.unit() };
    Some((pull, back))
}

/// The `w` path of a pull from `w0` (module docs of [`random_pull`]): out by `pull`,
/// back by `back·pull`, in steps of at most 0.2 % of `Tr`.
fn pull_path(p: &BearingParams, w0: f64, (pull, back): (f64, f64)) -> Vec<f64> {
    let step = 2e-3 * p.derived().rubber_thickness;
    let mut path = Vec::new();
    let mut go = |from: f64, to: f64| {
        let n = ((to - from).abs() / step).ceil().max(1.0) as usize;
        path.extend((1..=n).map(|i| from + (to - from) * i as f64 / n as f64));
    };
    go(w0, w0 - pull);
    go(w0 - pull, w0 - pull + back * pull);
    path
}

/// A random axial load: tension (to half the cavitation capacity) one time in five,
/// otherwise compression up to 80 % of the two-spring critical load.
fn random_load(p: &BearingParams, rng: &mut SplitMix64) -> f64 {
    if rng.unit() < 0.2 {
        rng.uniform(-0.5 * p.section().cavitation_capacity(), 0.0)
    } else {
        rng.uniform(0.0, 0.8 * p.derived().critical_load)
    }
}

/// The commit of a converged trial failed: an internal error.
const NO_COMMIT: StepError = StepError::InvalidState("internal: a converged trial did not commit");

/// `el.commit()` after a successful trial, its error as the trial's [`StepError`].
fn commit(el: &mut BasicElement2d) -> Result<(), StepError> {
    el.commit().map_err(|e| match e {
        ElementError::TrialFailed(e) => match *e {
            ElementError::Step(e) => e,
            _ => NO_COMMIT,
        },
        ElementError::Step(e) => e,
        _ => NO_COMMIT,
    })
}

/// Drives `el` (fresh) at a random axial load through one or two random lateral
/// excursions, then one sample in three pulls the plates apart ([`random_pull`]), and
/// commits. A leg ends early where the load cannot be held (the bearing would collapse
/// under it there). Returns the committed state and whether the path reversed; the first failed
/// step's error otherwise.
fn drive_2d(el: &mut BasicElement2d, rng: &mut SplitMix64) -> Result<(State2d, bool), StepError> {
    let p = el.params().clone();
    let p = p.as_ref();
    let u_range = 1.2 * p.derived().geometry.outer_diameter;
    let ctl = AxialControl::default();
    let load = random_load(p, rng);
    trial_at_axial_load(el, 0.0, load, &ctl)?;
    commit(el)?;
    let legs = 1 + rng.below(2) as usize;
    let mut reversed = false;
    let mut last_dir = 0.0f64;
    for _ in 0..legs {
        let target = rng.uniform(-u_range, u_range) * rng.unit().sqrt();
        let from = el.committed().u();
        let n = ((target - from).abs() / 2.0).ceil().max(1.0) as usize;
        for i in 1..=n {
            let u = from + (target - from) * i as f64 / n as f64;
            match trial_at_axial_load(el, u, load, &ctl) {
                Ok(_) => commit(el)?,
                // The load cannot be held here: the leg ends at the last state.
                Err(e) if load_not_held(&e) || matches!(e, StepError::OutOfRange { .. }) => {
                    el.revert_to_last_commit();
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        let dir = (target - from).signum();
        if last_dir != 0.0 && dir != last_dir {
            reversed = true;
        }
        last_dir = dir;
    }
    if let Some(pull) = random_pull(p, rng) {
        let u = el.committed().u();
        for w in pull_path(p, el.committed().w(), pull) {
            el.set_trial_basic(&Input2d::new(u, w).with_dt(step_time(p)))?;
            commit(el)?;
        }
    }
    Ok((el.committed().clone(), reversed))
}

/// Random committed states and trials (seeded, reproducible): each sample drives a fresh
/// element at a random axial load (tension to 80 % of the two-spring critical load)
/// through one or two random lateral excursions (so the lead has a loading history, often
/// with a reversal), one sample in three then pulls the plates apart by displacement
/// ([`random_pull`]: cavitation, damage, unloading, deep tension), commits, then checks a
/// random trial increment `(Δu, Δw)` from there. Every one of the `samples` is checked,
/// skipped near a kink or dropped with its reason ([`Dropped`]).
pub fn check_random_states_2d(
    params: &Arc<BearingParams>,
    samples: usize,
    seed: u64,
) -> Result<RandomCheck2d, ElementError> {
    let p = params.as_ref();
    let mut rng = SplitMix64::new(seed);
    let d = p.derived();
    let mut out = RandomCheck::new(p);
    while out.drawn() < samples {
        let mut el = BasicElement2d::new(params.clone())?;
        let (s0, reversed) = match drive_2d(&mut el, &mut rng) {
            Ok(v) => v,
            Err(e) => {
                out.dropped.book("path", e);
                continue;
            }
        };
        if s0.rotation().abs() > MAX_TILT {
            out.dropped.tilted += 1;
            continue;
        }
        let du = rng.uniform(-1.0, 1.0) * 0.1 * d.rubber_thickness;
        let dw = rng.uniform(-1.0, 1.0) * 1e-3 * d.rubber_thickness;
        let input = Input2d::new(s0.u() + du, s0.w() + dw).with_dt(step_time(p));
        let check = match check_tangent_2d(p, &s0, &input, DEFAULT_RELATIVE_STEP) {
            Ok(c) => c,
            Err(e) => {
                out.dropped.book("check", e);
                continue;
            }
        };
        if !check.smooth {
            out.skipped_near_kink += 1;
            continue;
        }
        let step = integrate(p, &s0, &input, TangentKind::Consistent)?;
        out.record(
            check.worst,
            check.regime,
            reversed || s0.z() * du < 0.0,
            input.u,
            input.u.abs() / d.rubber_thickness,
            step.forces.axial,
            step.report.past_critical,
            (s0, input, check),
        );
    }
    Ok(out)
}

/// Drives a fresh spatial bearing at a random axial load, held by an outer Newton
/// iteration on `w` with the bearing's own `K_ww` at every step (as the planar driver
/// [`trial_at_axial_load`] does), through one to three legs — straight to a random point
/// of the plane or along an arc about the origin — then one sample in three pulls the
/// plates apart ([`random_pull`]). A leg ends early where the load cannot be held (the
/// bearing would collapse under it there). Returns the committed state and whether the
/// path reversed; the first failed step's error otherwise.
///
/// An approximate hold (`w = c_p·P + v` from the last step, not iterated) let the column
/// roll over past the critical point: on thesis-lrb a third of the samples walked to
/// tilts of 1.05–1.54 rad and shortenings of 1.4–1.9 `Tr` at 130–180 mm of shear, states
/// no bearing under that load reaches (the planar driver, which holds the load, never
/// passes 0.6 rad there), where the local solve then failed.
fn drive_3d(p: &BearingParams, rng: &mut SplitMix64) -> Result<(State3d, bool), StepError> {
    let d = p.derived();
    let u_range = 1.2 * d.geometry.outer_diameter;
    let cp = d.axial_flexibility;
    let load = random_load(p, rng);
    let mut s = initial_step::<Bearing3d>(p)?.state;
    let mut reversed = false;
    let ctl = AxialControl::default();
    let scale = load.abs() + p.force_scale();
    // `w`: prescribed, or `None` to hold the load (predictor `c_p·P + v`). `Ok(false)`:
    // the load cannot be held at `u` (no `w` found with `K_ww > 0` inside the model's
    // range): the bearing would collapse there, the leg ends at the last state.
    let step_to = |s: &mut State3d, u: [f64; 2], w: Option<f64>| -> Result<bool, StepError> {
        let held = w.is_none();
        let mut w = w.unwrap_or_else(|| cp * load + s.geometric_shortening());
        for _ in 0..ctl.max_iterations {
            let input = Input3d::new(u, w).with_dt(step_time(p));
            let step = match integrate(p, s, &input, TangentKind::Consistent) {
                Err(StepError::OutOfRange { .. }) if held => return Ok(false),
                r => r?,
            };
            let r = step.forces.axial - load;
            if !held || r.abs() <= ctl.tolerance * scale {
                *s = step.state;
                return Ok(true);
            }
            let kww = step.tangent.ok_or(NO_TANGENT)?.k[(2, 2)];
            if kww <= 0.0 {
                return Ok(false);
            }
            w -= r / kww;
        }
        Ok(false)
    };
    if !step_to(&mut s, [0.0, 0.0], None)? {
        return Err(StepError::InvalidState(
            "the axial load cannot be held at u = 0",
        ));
    }
    let legs = 1 + rng.below(3) as usize;
    for _ in 0..legs {
        let from = s.u();
        if rng.unit() < 0.5 {
            let r = u_range * rng.unit().sqrt();
            let a = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
            let to = [r * a.cos(), r * a.sin()];
            let len = ((to[0] - from[0]).powi(2) + (to[1] - from[1]).powi(2)).sqrt();
            reversed |= to[0] * from[0] + to[1] * from[1] < 0.0;
            let n = (len / 2.0).ceil().max(1.0) as usize;
            for i in 1..=n {
                let t = i as f64 / n as f64;
                let u = [
                    from[0] + t * (to[0] - from[0]),
                    from[1] + t * (to[1] - from[1]),
                ];
                if !step_to(&mut s, u, None)? {
                    break;
                }
            }
        } else {
            let r = (from[0] * from[0] + from[1] * from[1]).sqrt();
            let a0 = from[1].atan2(from[0]);
            let sweep = rng.uniform(-3.0, 3.0);
            let n = ((r * sweep.abs()) / 2.0).ceil().max(1.0) as usize;
            reversed = true;
            for i in 1..=n {
                let a = a0 + sweep * i as f64 / n as f64;
                if !step_to(&mut s, [r * a.cos(), r * a.sin()], None)? {
                    break;
                }
            }
        }
    }
    if let Some(pull) = random_pull(p, rng) {
        let u = s.u();
        for w in pull_path(p, s.w(), pull) {
            step_to(&mut s, u, Some(w))?;
        }
    }
    Ok((s, reversed))
}

/// Random bidirectional states for the 3-D tangent (seeded): a bearing driven by
/// [`drive_3d`] (so the lead's `z` is not parallel to the motion), committed, then a
/// random trial increment `(Δu_y, Δu_z, Δw)` is checked. Every one of the `samples` is
/// checked, skipped near a kink or dropped with its reason ([`Dropped`]).
pub fn check_random_states_3d(
    params: &Arc<BearingParams>,
    samples: usize,
    seed: u64,
) -> Result<RandomCheck3d, ElementError> {
    let p = params.as_ref();
    let mut rng = SplitMix64::new(seed);
    let d = p.derived();
    let mut out = RandomCheck::new(p);
    while out.drawn() < samples {
        let (s, reversed) = match drive_3d(p, &mut rng) {
            Ok(v) => v,
            Err(e) => {
                out.dropped.book("path", e);
                continue;
            }
        };
        let [py, pz] = s.rotation();
        if py.hypot(pz) > MAX_TILT {
            out.dropped.tilted += 1;
            continue;
        }
        let scale = 0.1 * d.rubber_thickness;
        let du = [
            rng.uniform(-1.0, 1.0) * scale,
            rng.uniform(-1.0, 1.0) * scale,
        ];
        let dw = rng.uniform(-1.0, 1.0) * 1e-3 * d.rubber_thickness;
        let input =
            Input3d::new([s.u()[0] + du[0], s.u()[1] + du[1]], s.w() + dw).with_dt(step_time(p));
        let check = match check_tangent_3d(p, &s, &input, DEFAULT_RELATIVE_STEP) {
            Ok(c) => c,
            Err(e) => {
                out.dropped.book("check", e);
                continue;
            }
        };
        if !check.smooth {
            out.skipped_near_kink += 1;
            continue;
        }
        let step = integrate(p, &s, &input, TangentKind::Consistent)?;
        let z = s.z();
        out.record(
            check.worst,
            check.regime,
            reversed || z[0] * du[0] + z[1] * du[1] < 0.0,
            input.u[0],
            input.u[0].hypot(input.u[1]) / d.rubber_thickness,
            step.forces.axial,
            step.report.past_critical,
            (s, input, check),
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample out of the model's range is dropped without failing; a failed local solve
    /// is a failure, and the first one is kept.
    #[test]
    fn dropped_samples_count_failures_but_not_out_of_range() {
        let mut d = Dropped::default();
        let range = StepError::OutOfRange {
            field: "w",
            value: 1.0,
            min: 0.0,
            max: 0.5,
            basis: "",
        };
        let failed = StepError::NoConvergence {
            iterations: 9,
            substeps: 64,
            residual: 1.0,
            u: 1.0,
            w: 1.0,
        };
        d.book("path", range);
        assert_eq!((d.total(), d.failures(), d.first_failure), (1, 0, None));
        d.book("check", failed);
        d.book("path", NO_TANGENT);
        assert_eq!((d.total(), d.failures()), (3, 2));
        assert_eq!((d.no_convergence, d.other), (1, 1));
        assert_eq!(d.first_failure, Some(("check", failed)));
    }
}
