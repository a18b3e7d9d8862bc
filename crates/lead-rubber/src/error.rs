//! Typed errors: invalid parameters, invalid inputs and failed local solves.
//!
//! Nothing in this crate panics on bad input or hands back a NaN; every failure is one of
//! these values, and a failed trial never touches the committed state.

use std::fmt;

/// One violated constraint of a parameter set: the field (dotted path as in the TOML
/// file) and the limit it broke.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamViolation {
    /// Field path, e.g. `geometry.inner_diameter`.
    pub field: String,
    /// The limit, e.g. `must be < geometry.outer_diameter = 152`.
    pub limit: String,
    /// The offending value as written (or `NaN`, `inf`).
    pub value: String,
}

impl fmt::Display for ParamViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.limit)
    }
}

/// Why a parameter set was refused. Validation reports every violated constraint, not
/// only the first.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The text did not parse (syntax, unknown field, wrong type).
    #[error("cannot parse {format} parameters: {message}")]
    Parse {
        /// `TOML` or `JSON`.
        format: &'static str,
        /// The parser's message (names the line/field).
        message: String,
    },
    /// The text parsed but values break the model's limits.
    #[error("invalid parameters: {}", join(.0))]
    Invalid(Vec<ParamViolation>),
    /// No built-in preset of that name.
    #[error("unknown preset `{name}` (known: {})", .known.join(", "))]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The presets there are.
        known: &'static [&'static str],
    },
}

fn join(v: &[ParamViolation]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Why a trial (state determination) failed. All variants leave the committed state
/// untouched; [`StepError::is_recoverable`] says whether cutting the step may help.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum StepError {
    /// An input deformation (or a state value read back) is NaN or infinite.
    #[error("non-finite {field} = {value}")]
    NonFinite {
        /// Which input, e.g. `u`, `w`, `state.z`.
        field: &'static str,
        /// The value received.
        value: f64,
    },
    /// A value of a state record read from outside (checkpoint, host buffer) is NaN or
    /// infinite.
    #[error("non-finite state value {field} = {value}")]
    NonFiniteState {
        /// Name of the entry in the flat record (`State::NAMES`).
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// The local Newton iteration did not converge, even with line search and sub-stepping.
    #[error(
        "local Newton did not converge after {iterations} iterations and {substeps} sub-steps \
         (scaled residual {residual:.3e}) at u = {u} mm, w = {w} mm"
    )]
    NoConvergence {
        /// Newton iterations spent in total.
        iterations: u32,
        /// Number of sub-steps of the increment in the last attempt.
        substeps: u32,
        /// Best scaled residual reached (dimensionless).
        residual: f64,
        /// Trial lateral deformation (its magnitude for the spatial bearing).
        u: f64,
        /// Trial vertical shortening.
        w: f64,
    },
    /// The biaxial Bouc–Wen step of the lead core (3-D bearing) did not converge.
    #[error(
        "the biaxial lead-core step did not converge after {iterations} iterations \
         (residual {residual:.3e} mm)"
    )]
    LeadCoreNoConvergence {
        /// Newton iterations of the lead-core step.
        iterations: u32,
        /// Norm of the lead-core residual reached (length units).
        residual: f64,
    },
    /// A state record (host buffer, checkpoint) does not have the length of the
    /// parameter set's records ([`crate::Geometry::state_len`]).
    #[error("a {geometry} state record of this parameter set has {expected} values, not {len}")]
    RecordLength {
        /// `2-D` or `3-D`.
        geometry: &'static str,
        /// The length given.
        len: usize,
        /// The length needed.
        expected: usize,
    },
    /// A state record read from outside (checkpoint, host buffer) is inconsistent.
    #[error("invalid state record: {0}")]
    InvalidState(&'static str),
}

impl StepError {
    /// True when a smaller load or time step may succeed (the host should cut the step);
    /// false for errors that no step size can cure (NaN input, corrupt state).
    pub fn is_recoverable(&self) -> bool {
        matches!(
            self,
            StepError::NoConvergence { .. } | StepError::LeadCoreNoConvergence { .. }
        )
    }
}

/// `Err(ElementError::Config)` naming the field, the value and the limit.
pub(crate) fn config_error<T>(
    field: &'static str,
    value: String,
    limit: &'static str,
) -> Result<T, ElementError> {
    Err(ElementError::Config {
        field,
        value,
        limit,
    })
}

/// The index and value of the first NaN or infinite entry of `values`, if any: every
/// finiteness check of inputs, records and outputs goes through it.
pub fn first_non_finite(values: &[f64]) -> Option<(usize, f64)> {
    values
        .iter()
        .position(|v| !v.is_finite())
        .map(|i| (i, values[i]))
}

/// `Err(ElementError::NonFinite)` for the first NaN or infinite entry of `values`.
pub(crate) fn check_finite(field: &'static str, values: &[f64]) -> Result<(), ElementError> {
    match first_non_finite(values) {
        Some((_, value)) => Err(ElementError::NonFinite { field, value }),
        None => Ok(()),
    }
}

/// The shear distance (in `[0, 1]`) and an elastic spring stiffness (≥ 0, `default` when
/// absent) shared by the two-node elements' configurations.
pub(crate) fn check_shear_distance_and_spring(
    shear_distance: f64,
    spring: Option<f64>,
    spring_field: &'static str,
    default: f64,
) -> Result<f64, ElementError> {
    check_finite("shear_distance", &[shear_distance])?;
    if !(0.0..=1.0).contains(&shear_distance) {
        return config_error(
            "shear_distance",
            shear_distance.to_string(),
            "must be in [0, 1]",
        );
    }
    let k = spring.unwrap_or(default);
    check_finite(spring_field, &[k])?;
    if k < 0.0 {
        return config_error(spring_field, k.to_string(), "must be >= 0");
    }
    Ok(k)
}

impl ElementError {
    /// True when a smaller load or time step may succeed: a recoverable failure of the
    /// state determination ([`StepError::is_recoverable`]).
    pub fn is_recoverable(&self) -> bool {
        matches!(self, ElementError::Step(e) if e.is_recoverable())
    }
}

/// Errors of the element layer (geometry, configuration, lengths, state machine).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ElementError {
    /// The element configuration is invalid (names the field and the limit).
    #[error("invalid element configuration: {field} = {value}: {limit}")]
    Config {
        /// Field, e.g. `shear_distance`.
        field: &'static str,
        /// Value given.
        value: String,
        /// Limit violated.
        limit: &'static str,
    },
    /// A configuration value is NaN or infinite.
    #[error("non-finite element configuration {field} = {value}")]
    NonFinite {
        /// Field, e.g. `node_i`.
        field: &'static str,
        /// Value given.
        value: f64,
    },
    /// A flat input (nodal displacements, a state record) has the wrong length.
    #[error("{field} has length {len}, a {kind} element needs {expected}")]
    Length {
        /// What was passed, e.g. `input`, `record`.
        field: &'static str,
        /// Its length.
        len: usize,
        /// The length the element needs.
        expected: usize,
        /// The element kind, e.g. `2-D`.
        kind: &'static str,
    },
    /// `commit` after a failed trial: the host must revert or set a successful trial
    /// first (the error of that trial is kept).
    #[error("the last set_trial failed ({0}); revert or set a successful trial before committing")]
    TrialFailed(Box<ElementError>),
    /// A response that this element kind does not have.
    #[error("response `{response}` is not available for a {kind} element")]
    ResponseUnavailable {
        /// The response asked for.
        response: &'static str,
        /// The element kind.
        kind: &'static str,
    },
    /// A committed record read back for a restart does not belong to this element (its
    /// deformation is not that of its nodal displacements).
    #[error("invalid committed record: {0}")]
    Record(String),
    /// A state determination failed.
    #[error(transparent)]
    Step(#[from] StepError),
}
