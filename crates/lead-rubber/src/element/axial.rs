//! The axial-load-controlled trial (`docs/ffi.md`, "Axial-load-controlled trial"): the
//! host gives every input but one, which the element finds so that the bearing carries a
//! target axial force `P` — the vertical shortening `w` of a basic element, or the
//! vertical nodal displacement of a two-node one. A safeguarded Newton iteration on that
//! entry with the element's own consistent tangent `dP/dx` (quadratic convergence), which
//! bisects inside a bracket once one is known, halves a step whose trial fails, and steps
//! with the virgin slope where `P` does not depend on the entry (the cavitation plateau
//! in tension, `docs/theory.md` §6).

use super::{Element, Kinematics, Values};
use crate::error::{ElementError, StepError, num};
use crate::kernel::Geometry;

/// Most Newton iterations of an axial-load-controlled trial (each one a trial).
pub const AXIAL_LOAD_MAX_ITERATIONS: u32 = 50;

/// Relative tolerance on `P`: converged when `|P - target| <= AXIAL_LOAD_TOLERANCE *
/// (|target| + force scale)`, the force scale of the local residual
/// ([`BearingParams::force_scale`](crate::BearingParams::force_scale)), as the thesis
/// drivers hold `P` (`crate::drivers::AxialControl`).
pub const AXIAL_LOAD_TOLERANCE: f64 = 1e-12;

/// Most halvings of a step whose trial failed.
const MAX_HALVINGS: u32 = 30;

/// A converged axial-load-controlled trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialTrial {
    /// The solved input entry (`w` of a basic element, mm).
    pub value: f64,
    /// Newton iterations (trials) spent, the converged one included.
    pub iterations: u32,
    /// `P - target` at the solution (force).
    pub residual: f64,
}

impl<K: Kinematics> Element<K> {
    /// Solves the trial whose input is `input` except for entry `dof`, which is found so
    /// that the axial force is `target` (compression positive); `input[dof]` is not read.
    /// The first guess is the linear predictor from the current trial (its tangent), so
    /// a host that holds `P` step after step needs few trials (3 per 2.5 mm step of the
    /// thesis bearing at 178 kN). On success the element is in that trial
    /// (forces, tangent, record) exactly as [`Element::set_trial_input`] of the returned
    /// input would leave it. On error the previous trial and the committed state are kept
    /// and the error is the sticky [`Element::status`], as for a failed `set_trial_input`:
    /// a trial's own [`StepError`] (its recoverability unchanged), or
    /// [`ElementError::AxialLoad`] naming the reason: `dof` does not move the bearing's
    /// deformation, `target` is more tension than the cavitation plateau carries (no entry
    /// gives it), or the iteration ran out of iterations (recoverable).
    pub fn set_trial_axial_load(
        &mut self,
        input: &K::Input,
        dof: usize,
        target: f64,
    ) -> Result<AxialTrial, ElementError> {
        let saved = (self.trial.clone(), self.status.clone());
        match self.solve_axial_load(input, dof, target) {
            Ok(t) => {
                self.status = None;
                Ok(t)
            }
            Err(e) => {
                (self.trial, _) = saved;
                self.status = Some(e.clone());
                Err(e)
            }
        }
    }

    /// `dd/dx`: the change of the basic deformations per unit of input entry `dof`
    /// (the kinematics are linear).
    fn deformation_direction(&self, dof: usize) -> Vec<f64> {
        let mut e = K::Input::zeros();
        e.values_mut()[dof] = 1.0;
        let (_, b1) = self.kin.basic_input(&e, 0.0);
        let (_, b0) = self.kin.basic_input(&K::Input::zeros(), 0.0);
        let (d1, d0) = (
            K::Geometry::deformation_of(&b1),
            K::Geometry::deformation_of(&b0),
        );
        d1.as_ref()
            .iter()
            .zip(d0.as_ref())
            .map(|(a, b)| a - b)
            .collect()
    }

    /// The first guess of entry `dof`: `P` linearised about the current trial in every
    /// input entry, solved for entry `dof` (the current trial's value where the slope is
    /// zero).
    fn predictor(&self, input: &K::Input, dof: usize, target: f64) -> f64 {
        let now = self.trial.input.values();
        let slope =
            |j: usize| Self::axial_slope(&self.trial.tangent, &self.deformation_direction(j));
        let mut rhs = target - K::Geometry::axial_force(&self.trial.step.forces);
        for (j, (x, x0)) in input.values().iter().zip(now).enumerate() {
            if j != dof {
                rhs -= slope(j) * (x - x0);
            }
        }
        let k = slope(dof);
        let guess = now[dof] + rhs / k;
        if k != 0.0 && guess.is_finite() {
            guess
        } else {
            now[dof]
        }
    }

    /// `dP/dx` of a tangent along direction `g`.
    fn axial_slope(t: &<K::Geometry as Geometry>::Tangent, g: &[f64]) -> f64 {
        let row = K::Geometry::axial_row(t);
        row.as_ref().iter().zip(g).map(|(a, b)| a * b).sum()
    }

    fn solve_axial_load(
        &mut self,
        input: &K::Input,
        dof: usize,
        target: f64,
    ) -> Result<AxialTrial, ElementError> {
        let names = K::INPUT_NAMES;
        let Some(&name) = names.get(dof) else {
            return Err(ElementError::Config {
                field: "dof",
                value: dof.to_string(),
                limit: "must be the index of an input entry",
            });
        };
        if !target.is_finite() {
            return Err(StepError::NonFinite {
                field: "axial_force",
                value: target,
            }
            .into());
        }
        if let Some((i, value)) = crate::error::first_non_finite(input.values()) {
            return Err(StepError::NonFinite {
                field: names[i],
                value,
            }
            .into());
        }
        let fail = |reason: String, recoverable: bool| ElementError::AxialLoad {
            target,
            reason,
            recoverable,
        };
        let g = &self.deformation_direction(dof)[..];
        let virgin_slope = Self::axial_slope(&self.start.tangent, g);
        if virgin_slope == 0.0 {
            return Err(fail(
                format!("input `{name}` (entry {dof}) does not change the axial force"),
                false,
            ));
        }
        let tol = AXIAL_LOAD_TOLERANCE * (target.abs() + self.params.force_scale());
        let mut x = self.predictor(input, dof, target);
        let mut trial = *input;
        // The last accepted point, and the bracket: entries where `P` is below and above
        // the target.
        let mut last: Option<(f64, f64)> = None;
        let (mut below, mut above): (Option<f64>, Option<f64>) = (None, None);
        let mut halvings = 0;
        for it in 1..=AXIAL_LOAD_MAX_ITERATIONS {
            trial.values_mut()[dof] = x;
            if let Err(e) = self.set_trial_input(&trial) {
                // A failed trial: halve the step from the last accepted point, or give
                // the trial's own error when there is none (or no more halvings).
                match last {
                    Some((x0, _)) if halvings < MAX_HALVINGS => {
                        halvings += 1;
                        x = 0.5 * (x0 + x);
                        continue;
                    }
                    _ => return Err(e.into()),
                }
            }
            let p = K::Geometry::axial_force(&self.trial.step.forces);
            let r = p - target;
            if r.abs() <= tol {
                return Ok(AxialTrial {
                    value: x,
                    iterations: it,
                    residual: r,
                });
            }
            if r < 0.0 {
                below = Some(x);
            } else {
                above = Some(x);
            }
            let slope = Self::axial_slope(&self.trial.tangent, g);
            let bracket = below.zip(above);
            if slope == 0.0 && bracket.is_none() && r > 0.0 {
                // Flat P(x) and the target needs less compression: on the cavitation
                // plateau in tension the bearing carries no more tension than `p`.
                return Err(fail(
                    format!(
                        "at {name} = {} the axial force P = {} does not depend on {name} \
                         (the cavitation plateau in tension, docs/theory.md section 6): no \
                         more tension is carried",
                        num(x),
                        num(p)
                    ),
                    false,
                ));
            }
            let newton = if slope != 0.0 && slope.is_finite() {
                x - r / slope
            } else {
                x - r / virgin_slope
            };
            x = match bracket {
                Some((a, b)) if !(newton > a.min(b) && newton < a.max(b)) => 0.5 * (a + b),
                _ => newton,
            };
            last = Some((trial.values()[dof], p));
        }
        let (x, p) = last.unwrap_or((x, f64::NAN));
        Err(fail(
            format!(
                "the Newton iteration on {name} did not converge in {AXIAL_LOAD_MAX_ITERATIONS} \
                 iterations (last {name} = {}, P = {})",
                num(x),
                num(p)
            ),
            true,
        ))
    }
}
