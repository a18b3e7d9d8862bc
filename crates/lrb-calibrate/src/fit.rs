//! The search: the least-squares problem in the map's `θ` ([`crate::Bounds`]) handed to
//! `levenberg-marquardt`, the finite-difference Jacobian in parallel, and the fit's
//! summary at the optimum.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;

use lead_rubber::params::BearingSpec;

use crate::{CalibrateError, Problem, Simulate, stats};

/// The residual of every sample of an infeasible point (one the element rejects), in
/// units of the test's peak force: ten peak forces off, far worse than any fit, so the
/// search steps back from it.
const INFEASIBLE_RESIDUAL: f64 = 10.0;

/// Settings of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// At most `patience·(n + 1)` objective evaluations (`n` free parameters), not
    /// counting the Jacobian's.
    pub patience: usize,
    /// Relative tolerance on the objective's and the parameters' change (MINPACK's
    /// `ftol`, `xtol`).
    pub tolerance: f64,
    /// Finite-difference step, relative (in `θ`, and in `x` for the statistics).
    pub fd_step: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            patience: 30,
            tolerance: 1e-8,
            fd_step: 1e-6,
        }
    }
}

/// One iteration of the search (reported when its Jacobian is taken).
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    /// 1-based iteration number.
    pub number: usize,
    /// `Σ r²` at the iterate.
    pub cost: f64,
    /// The free parameters at the iterate.
    pub values: Vec<f64>,
    /// Element runs so far (one per test per point).
    pub runs: usize,
}

/// One free parameter at the optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct FitParam {
    /// Its dotted path.
    pub path: String,
    /// Its starting value.
    pub start: f64,
    /// Its fitted value.
    pub value: f64,
    /// Its standard error from the Jacobian at the optimum (`None`: undetermined).
    pub std_error: Option<f64>,
    /// Whether it ended within 0.1 % of the bound range from a bound.
    pub at_bound: bool,
}

/// One test at the optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct TestFit {
    /// The test's name.
    pub name: String,
    /// Held out of the fit.
    pub holdout: bool,
    /// Its peak measured `|F|`.
    pub peak: f64,
    /// RMS force error `sqrt(mean((F_model − F_measured)²))` (`None` when the element
    /// failed on it, see `failure`).
    pub rms: Option<f64>,
    /// The element's force history at the optimum (empty on failure).
    pub model: Vec<f64>,
    /// Why the element failed on this test at the optimum.
    pub failure: Option<String>,
}

/// The result of [`fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The free parameters.
    pub params: Vec<FitParam>,
    /// Their correlation matrix (row-major, `n×n`; undetermined ones have zero rows).
    pub correlation: Vec<Vec<f64>>,
    /// Every test, fitted and held out.
    pub tests: Vec<TestFit>,
    /// Free parameters the fitted tests cannot determine (a near-singular `JᵀJ`).
    pub undetermined: Vec<String>,
    /// `Σ r²` at the start and at the optimum.
    pub start_cost: f64,
    /// `Σ r²` at the optimum.
    pub cost: f64,
    /// Iterations (Jacobians taken).
    pub iterations: usize,
    /// Element runs in all.
    pub runs: usize,
    /// Infeasible points met during the search (the element rejected the set or a step).
    pub infeasible: usize,
    /// The element's message at the last infeasible point.
    pub last_infeasible: Option<String>,
    /// Why the search stopped (the solver's termination reason).
    pub termination: String,
    /// Whether that is convergence.
    pub converged: bool,
    /// The fitted parameter set (the starting one with the fitted values).
    pub spec: BearingSpec,
}

/// Runs the element on the fitted tests, counting runs and infeasible points.
struct Evaluator<'a, S: Simulate> {
    problem: &'a Problem,
    sim: &'a S,
    /// Indices of the fitted (not held-out) tests.
    fitted: Vec<usize>,
    /// Residuals per fitted test (the objective's rows).
    rows: usize,
    runs: AtomicUsize,
    infeasible: AtomicUsize,
    last_infeasible: Mutex<Option<String>>,
}

impl<'a, S: Simulate> Evaluator<'a, S> {
    fn new(problem: &'a Problem, sim: &'a S) -> Self {
        let fitted: Vec<usize> = (0..problem.tests.len())
            .filter(|&j| !problem.tests[j].holdout)
            .collect();
        let rows = fitted
            .iter()
            .map(|&j| problem.tests[j].measured.len())
            .sum();
        Evaluator {
            problem,
            sim,
            fitted,
            rows,
            runs: AtomicUsize::new(0),
            infeasible: AtomicUsize::new(0),
            last_infeasible: Mutex::new(None),
        }
    }

    /// The element's force history of test `j` with `params`, checked (one value per
    /// sample, all finite).
    fn model_with(
        &self,
        params: &lead_rubber::BearingParams,
        j: usize,
    ) -> Result<Vec<f64>, String> {
        self.runs.fetch_add(1, Ordering::Relaxed);
        let t = &self.problem.tests[j];
        let f = self.sim.simulate(params, j)?;
        if f.len() != t.measured.len() {
            return Err(format!(
                "test `{}`: the element gave {} samples for {} measured",
                t.name,
                f.len(),
                t.measured.len()
            ));
        }
        if let Some(i) = f.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "test `{}`: non-finite force at sample {}",
                t.name,
                i + 1
            ));
        }
        Ok(f)
    }

    /// The objective's residuals at `x` (crate docs), tests in parallel.
    fn residuals(&self, x: &[f64]) -> Result<Vec<f64>, String> {
        let params = self.problem.params_at(x)?;
        let per_test: Vec<Result<Vec<f64>, String>> = self
            .fitted
            .par_iter()
            .map(|&j| {
                let t = &self.problem.tests[j];
                let f = self.model_with(&params, j)?;
                let scale = (t.weight / t.measured.len() as f64).sqrt() / t.peak();
                Ok(f.iter()
                    .zip(&t.measured)
                    .map(|(m, d)| scale * (m - d))
                    .collect())
            })
            .collect();
        let mut out = Vec::with_capacity(self.rows);
        for r in per_test {
            out.extend(r?);
        }
        Ok(out)
    }

    /// [`Self::residuals`], an infeasible point replaced by [`INFEASIBLE_RESIDUAL`] on every
    /// row (counted, its message kept).
    fn residuals_or_penalty(&self, x: &[f64]) -> Vec<f64> {
        self.residuals(x).unwrap_or_else(|msg| {
            self.infeasible.fetch_add(1, Ordering::Relaxed);
            if let Ok(mut last) = self.last_infeasible.lock() {
                *last = Some(msg);
            }
            let mut out = Vec::with_capacity(self.rows);
            for &j in &self.fitted {
                let t = &self.problem.tests[j];
                let scale = (t.weight / t.measured.len() as f64).sqrt();
                out.extend(std::iter::repeat_n(
                    INFEASIBLE_RESIDUAL * scale,
                    t.measured.len(),
                ));
            }
            out
        })
    }

    /// Forward-difference Jacobian of the residuals at `point` (variables `v`, mapped to
    /// the parameters by `to_x`), one column per variable, columns in parallel. A step
    /// onto an infeasible point is taken backwards instead; a column with no feasible
    /// step is zero (an undetermined parameter).
    fn jacobian(
        &self,
        v: &[f64],
        base: &[f64],
        step: impl Fn(usize, f64) -> f64 + Sync,
        to_x: impl Fn(&[f64]) -> Vec<f64> + Sync,
    ) -> DMatrix<f64> {
        let n = v.len();
        let columns: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|k| {
                let h = step(k, v[k]);
                for h in [h, -h] {
                    let mut w = v.to_vec();
                    w[k] += h;
                    if let Ok(r) = self.residuals(&to_x(&w)) {
                        return r.iter().zip(base).map(|(a, b)| (a - b) / h).collect();
                    }
                }
                vec![0.0; base.len()]
            })
            .collect();
        DMatrix::from_fn(base.len(), n, |i, k| columns[k][i])
    }
}

/// The problem in `θ` as `levenberg-marquardt` sees it: residuals computed on
/// `set_params` (the solver asks for them right after), the Jacobian on request.
struct Lsq<'a, 'b, S: Simulate> {
    eval: &'b Evaluator<'a, S>,
    options: FitOptions,
    theta: DVector<f64>,
    residuals: Vec<f64>,
    iterations: &'b AtomicUsize,
    on_iteration: &'b (dyn Fn(&Iteration) + Sync),
}

impl<S: Simulate> Lsq<'_, '_, S> {
    fn x_of(&self, theta: &[f64]) -> Vec<f64> {
        x_of(self.eval.problem, theta)
    }
}

/// The free parameters at `θ`.
fn x_of(problem: &Problem, theta: &[f64]) -> Vec<f64> {
    problem
        .free
        .iter()
        .zip(theta)
        .map(|(p, &t)| p.bounds.to_param(t))
        .collect()
}

impl<S: Simulate> LeastSquaresProblem<f64, Dyn, Dyn> for Lsq<'_, '_, S> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, theta: &DVector<f64>) {
        self.theta.copy_from(theta);
        let x = self.x_of(theta.as_slice());
        self.residuals = self.eval.residuals_or_penalty(&x);
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(DVector::from_column_slice(&self.residuals))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let number = self.iterations.fetch_add(1, Ordering::Relaxed) + 1;
        (self.on_iteration)(&Iteration {
            number,
            cost: sum_sq(&self.residuals),
            values: self.x_of(self.theta.as_slice()),
            runs: self.eval.runs.load(Ordering::Relaxed),
        });
        let h = self.options.fd_step;
        Some(self.eval.jacobian(
            self.theta.as_slice(),
            &self.residuals,
            |_, t| h * (1.0 + t.abs()),
            |w| self.x_of(w),
        ))
    }
}

fn sum_sq(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Fits `problem`'s free parameters to its (not held-out) tests, the element's force
/// histories from `sim`; `on_iteration` is called once per iteration (progress). The
/// statistics at the optimum ([`Fit`]) come from a forward-difference Jacobian in the
/// parameters themselves: covariance `s²·(JᵀJ)⁻¹` with `s² = Σr²/(m − n)` (independent
/// errors assumed, so with the correlated samples of a force history a lower bound),
/// parameters in the near-null space of the scaled `JᵀJ` named undetermined.
pub fn fit<S: Simulate>(
    problem: &Problem,
    sim: &S,
    options: FitOptions,
    on_iteration: &(dyn Fn(&Iteration) + Sync),
) -> Result<Fit, CalibrateError> {
    let eval = Evaluator::new(problem, sim);
    let x0 = problem.start_values();
    let start = eval.residuals(&x0).map_err(CalibrateError::Start)?;
    let theta0: Vec<f64> = problem
        .free
        .iter()
        .zip(&x0)
        .map(|(p, &x)| p.bounds.to_theta(x))
        .collect();
    let iterations = AtomicUsize::new(0);
    let lsq = Lsq {
        eval: &eval,
        options,
        theta: DVector::from_vec(theta0),
        residuals: start.clone(),
        iterations: &iterations,
        on_iteration,
    };
    let tol = if options.tolerance.is_finite() && options.tolerance >= 0.0 {
        options.tolerance
    } else {
        FitOptions::default().tolerance
    };
    let (lsq, report) = LevenbergMarquardt::new()
        .with_ftol(tol)
        .with_xtol(tol)
        .with_patience(options.patience.max(1))
        .minimize(lsq);
    let x = lsq.x_of(lsq.theta.as_slice());
    let end = eval.residuals(&x).map_err(CalibrateError::Infeasible)?;
    let fitted_params = problem.params_at(&x).map_err(CalibrateError::Infeasible)?;

    // Statistics in the parameters themselves (not θ: the map's slope would scale them).
    let h = options.fd_step;
    let j = eval.jacobian(
        &x,
        &end,
        |k, v| {
            let b = problem.free[k].bounds;
            let step = h * v.abs().max(1e-3 * (b.upper - b.lower));
            if v + step > b.upper { -step } else { step }
        },
        |w| w.to_vec(),
    );
    let names: Vec<String> = problem.free.iter().map(|p| p.path.clone()).collect();
    let st = stats::at_optimum(&j, sum_sq(&end), &names);

    let params = problem
        .free
        .iter()
        .enumerate()
        .map(|(k, p)| FitParam {
            path: p.path.clone(),
            start: x0[k],
            value: x[k],
            std_error: st.std_errors[k],
            at_bound: p.bounds.at_bound(x[k], 1e-3),
        })
        .collect();
    let tests = problem
        .tests
        .par_iter()
        .enumerate()
        .map(|(jt, t)| {
            let result = eval.model_with(&fitted_params, jt);
            let (rms, model, failure) = match result {
                Ok(f) => {
                    let ss: f64 = f
                        .iter()
                        .zip(&t.measured)
                        .map(|(m, d)| (m - d).powi(2))
                        .sum();
                    (Some((ss / f.len() as f64).sqrt()), f, None)
                }
                Err(e) => (None, Vec::new(), Some(e)),
            };
            TestFit {
                name: t.name.clone(),
                holdout: t.holdout,
                peak: t.peak(),
                rms,
                model,
                failure,
            }
        })
        .collect();
    Ok(Fit {
        params,
        correlation: st.correlation,
        tests,
        undetermined: st.undetermined,
        start_cost: sum_sq(&start),
        cost: sum_sq(&end),
        iterations: iterations.load(Ordering::Relaxed),
        runs: eval.runs.load(Ordering::Relaxed),
        infeasible: eval.infeasible.load(Ordering::Relaxed),
        last_infeasible: eval.last_infeasible.lock().ok().and_then(|l| l.clone()),
        converged: report.termination.was_successful(),
        termination: format!("{:?}", report.termination),
        spec: fitted_params.spec().clone(),
    })
}
