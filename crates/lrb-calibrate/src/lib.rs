//! Fitting a bearing's parameters to its tests (`lrb calibrate`, `docs/calibration.md`).
//!
//! A [`Problem`] is a starting parameter set, the free parameters by their dotted schema
//! paths ([`lead_rubber::params::numeric_fields_mut`], the one walk of the schema) with
//! bounds, and the measured force histories of one or more tests, each with a weight. The
//! element's force histories come from a caller's [`Simulate`] (the CLI replays each
//! test's deformation history through the real element with `lrb run`'s driver), so this
//! crate holds only the fit: the objective, the bounded Levenberg–Marquardt search
//! (crate `levenberg-marquardt`, a MINPACK port) with the bounds by the sine map of
//! [`Bounds`], the finite-difference Jacobian evaluated in parallel (rayon; deterministic:
//! every evaluation is independent and collected in order) and the statistics at the
//! optimum ([`Fit`]).
//!
//! The objective: the force residual of test `j`, sample `i`, is
//! `r = sqrt(w_j / n_j) · (F_model − F_measured) / F_peak,j` (`F_peak,j` the test's largest
//! `|F_measured|`, `n_j` its samples), so every test counts by its weight whatever its
//! length and force level, and `Σ r²` is the weighted mean squared relative error.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod bounds;
mod fit;
mod modification;
mod stats;

pub use bounds::Bounds;
pub use fit::{Fit, FitOptions, FitParam, Iteration, TestFit, fit};
pub use modification::{Lambda, bound_sets};

use lead_rubber::BearingParams;
use lead_rubber::params::{BearingSpec, numeric_fields_mut};

/// What went wrong setting up or running a fit; every message names the field, test or
/// limit concerned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrateError {
    /// A free parameter's path is not a numeric field present in the starting set.
    #[error(
        "unknown free parameter `{name}`: not a numeric field of the starting parameter set \
         (fields present: {known})"
    )]
    UnknownField {
        /// The path given.
        name: String,
        /// The numeric fields the starting set has, comma-separated.
        known: String,
    },
    /// A parameter named twice.
    #[error("free parameter `{0}` is given twice")]
    Duplicate(String),
    /// Bounds that are not finite or not increasing.
    #[error("free parameter `{name}`: bounds [{lower}, {upper}] must be finite with lower < upper")]
    BadBounds {
        /// The parameter.
        name: String,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// Bounds that exclude (or only touch) the starting value: the search cannot start.
    #[error(
        "free parameter `{name}`: the starting value {start} is not strictly inside its bounds \
         [{lower}, {upper}]"
    )]
    StartOutsideBounds {
        /// The parameter.
        name: String,
        /// Its starting value.
        start: f64,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// Nothing to fit.
    #[error("no free parameters: give at least one")]
    NoFreeParameters,
    /// No test to fit to (all held out, or none given).
    #[error("no test to fit to (every test is held out, or none was given)")]
    NoTests,
    /// A test's data are unusable.
    #[error("test `{test}`: {message}")]
    BadTest {
        /// The test's name.
        test: String,
        /// What is wrong.
        message: String,
    },
    /// The starting parameter set is rejected by the element, or a test fails at it.
    #[error("at the starting parameters: {0}")]
    Start(String),
    /// A property-modification factor for a path that is not a numeric field of the set.
    #[error(
        "property-modification factor for unknown field `{name}`: not a numeric field of the \
         parameter set (fields present: {known})"
    )]
    UnknownBoundField {
        /// The path given.
        name: String,
        /// The numeric fields the set has, comma-separated.
        known: String,
    },
    /// Property-modification factors that are not `0 < λ_min ≤ 1 ≤ λ_max`.
    #[error(
        "property-modification factors of `{name}`: lambda_min = {lower}, lambda_max = {upper} \
         must be finite with 0 < lambda_min <= 1 <= lambda_max"
    )]
    BadLambda {
        /// The field.
        name: String,
        /// `λ_min`.
        lower: f64,
        /// `λ_max`.
        upper: f64,
    },
    /// A bound set the element rejects (a factor took a field past its limit).
    #[error("the {which}-bound parameter set: {message}")]
    BoundSet {
        /// `"lower"` or `"upper"`.
        which: &'static str,
        /// The element's message (names the field and its limit).
        message: String,
    },
    /// The search ended on a point the element rejects (only when every step from the
    /// start was infeasible and the solver still moved).
    #[error("the search ended on an infeasible point: {0}")]
    Infeasible(String),
}

/// One free parameter: its dotted schema path and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParam {
    /// Dotted schema path, e.g. `lead.yield_displacement`.
    pub path: String,
    /// Lower and upper bound (the file's units).
    pub bounds: Bounds,
}

/// One test: its measured force history and its weight.
#[derive(Debug, Clone, PartialEq)]
pub struct TestData {
    /// A name for reports (e.g. the file name).
    pub name: String,
    /// Measured lateral force per sample (the parameter file's units).
    pub measured: Vec<f64>,
    /// Its weight in the objective (positive).
    pub weight: f64,
    /// Held out: not fitted to, only evaluated at the optimum.
    pub holdout: bool,
}

impl TestData {
    /// The largest `|F|` of the measured history (the test's force scale).
    pub fn peak(&self) -> f64 {
        self.measured.iter().fold(0.0_f64, |m, f| m.max(f.abs()))
    }
}

/// The element's force history of test `test` (an index into [`Problem::tests`]) with the
/// parameters `params`, one value per measured sample; an `Err` (the element rejected a
/// step) makes the point infeasible. Called from several threads at once.
pub trait Simulate: Sync {
    /// Runs test `test` with `params`.
    fn simulate(&self, params: &BearingParams, test: usize) -> Result<Vec<f64>, String>;
}

impl<F> Simulate for F
where
    F: Fn(&BearingParams, usize) -> Result<Vec<f64>, String> + Sync,
{
    fn simulate(&self, params: &BearingParams, test: usize) -> Result<Vec<f64>, String> {
        self(params, test)
    }
}

/// A calibration problem (checked by [`Problem::new`]).
#[derive(Debug, Clone)]
pub struct Problem {
    start: BearingSpec,
    free: Vec<FreeParam>,
    tests: Vec<TestData>,
}

impl Problem {
    /// Checks the free parameters against the starting set (each a numeric field present
    /// in it, named once, its bounds strictly around its starting value) and the tests
    /// (a finite positive weight, a non-empty history with a non-zero peak force).
    pub fn new(
        start: BearingSpec,
        free: Vec<FreeParam>,
        tests: Vec<TestData>,
    ) -> Result<Problem, CalibrateError> {
        if free.is_empty() {
            return Err(CalibrateError::NoFreeParameters);
        }
        let mut walk = start.clone();
        let fields = numeric_fields_mut(&mut walk);
        for (k, p) in free.iter().enumerate() {
            if free[..k].iter().any(|q| q.path == p.path) {
                return Err(CalibrateError::Duplicate(p.path.clone()));
            }
            let Some((_, value)) = fields.iter().find(|(name, _)| *name == p.path) else {
                let known: Vec<&str> = fields.iter().map(|f| f.0).collect();
                return Err(CalibrateError::UnknownField {
                    name: p.path.clone(),
                    known: known.join(", "),
                });
            };
            p.bounds.check(&p.path, **value)?;
        }
        for t in &tests {
            let bad = |message: String| CalibrateError::BadTest {
                test: t.name.clone(),
                message,
            };
            if !(t.weight.is_finite() && t.weight > 0.0) {
                return Err(bad(format!("weight {} must be finite and > 0", t.weight)));
            }
            if t.measured.is_empty() {
                return Err(bad("no samples".into()));
            }
            if let Some(i) = t.measured.iter().position(|f| !f.is_finite()) {
                return Err(bad(format!(
                    "measured force of sample {} is not finite",
                    i + 1
                )));
            }
            if t.peak() == 0.0 {
                return Err(bad("the measured force is zero throughout".into()));
            }
        }
        if tests.iter().all(|t| t.holdout) {
            return Err(CalibrateError::NoTests);
        }
        Ok(Problem { start, free, tests })
    }

    /// The starting parameter set.
    pub fn start(&self) -> &BearingSpec {
        &self.start
    }

    /// The free parameters.
    pub fn free(&self) -> &[FreeParam] {
        &self.free
    }

    /// The tests, fitted and held out.
    pub fn tests(&self) -> &[TestData] {
        &self.tests
    }

    /// The starting values of the free parameters.
    pub fn start_values(&self) -> Vec<f64> {
        let mut walk = self.start.clone();
        let fields = numeric_fields_mut(&mut walk);
        self.free
            .iter()
            .map(|p| {
                fields
                    .iter()
                    .find(|f| f.0 == p.path)
                    .map_or(f64::NAN, |f| *f.1)
            })
            .collect()
    }

    /// The starting set with the free parameters at `x`, validated by the element's
    /// parameter checks (an `Err`: the element rejects the set, e.g. a field past its
    /// limit).
    pub fn params_at(&self, x: &[f64]) -> Result<BearingParams, String> {
        let mut spec = self.start.clone();
        for (path, value) in numeric_fields_mut(&mut spec) {
            if let Some(k) = self.free.iter().position(|p| p.path == path) {
                *value = x[k];
            }
        }
        BearingParams::new(spec).map_err(|e| e.to_string())
    }
}
