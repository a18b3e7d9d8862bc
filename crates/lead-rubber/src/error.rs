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
    #[error("non-finite {field} = {}", num(*.value))]
    NonFinite {
        /// Which input, e.g. `u`, `w`, `state.z`.
        field: &'static str,
        /// The value received.
        value: f64,
    },
    /// A value of a state record read from outside (checkpoint, host buffer) is NaN or
    /// infinite.
    #[error("non-finite state value {field} = {}", num(*.value))]
    NonFiniteState {
        /// Name of the entry in the flat record (`State::NAMES`).
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// The local Newton iteration did not converge, even with line search and sub-stepping.
    #[error(
        "local Newton did not converge after {iterations} iterations and {substeps} sub-steps \
         (scaled residual {residual:.3e}) at u = {}, w = {} (the parameter set's length unit)",
        num(*.u),
        num(*.w)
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
         (residual {residual:.3e} in the parameter set's length unit)"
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
    /// A finite input deformation outside the documented range of the model
    /// (`docs/reliability.md` §1): no step size can cure it.
    #[error("{field} = {} is outside the model's range {}..={} ({basis})", num(*.value), num(*.min), num(*.max))]
    OutOfRange {
        /// Which input, e.g. `u`, `u_y`, `w`.
        field: &'static str,
        /// The value received.
        value: f64,
        /// Smallest value accepted.
        min: f64,
        /// Largest value accepted.
        max: f64,
        /// How the range follows from the bearing, e.g. `|u| <= 2 (Do + H)`.
        basis: &'static str,
    },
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

/// A number for a message: shortest round-trip form when it is short, else scientific
/// with at most 7 significant digits (`1e300`, `3.333333e-7`, never 300 digits).
pub fn num(x: f64) -> ShortNum {
    ShortNum(x)
}

/// See [`num`].
#[derive(Debug, Clone, Copy)]
pub struct ShortNum(f64);

impl fmt::Display for ShortNum {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if !x.is_finite() || x == 0.0 || (1e-5..1e9).contains(&a) {
            let s = x.to_string();
            if s.len() <= 20 {
                return f.write_str(&s);
            }
        }
        let s = format!("{x:.6e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                write!(f, "{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => f.write_str(&s),
        }
    }
}

/// Longest text of an outside source (a parser's excerpt) that a message quotes.
pub const MAX_EXCERPT: usize = 400;

/// `text` made fit for a message: control characters (NUL, newlines, ...) replaced by
/// spaces, runs of spaces collapsed, at most [`MAX_EXCERPT`] bytes (cut at a character
/// boundary, `...` appended).
pub fn excerpt(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(MAX_EXCERPT + 3));
    for c in text.chars() {
        let c = if c.is_control() { ' ' } else { c };
        if c == ' ' && out.ends_with(' ') {
            continue;
        }
        if out.len() + c.len_utf8() > MAX_EXCERPT {
            out.push_str("...");
            break;
        }
        out.push(c);
    }
    out.trim().to_string()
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
    if all_finite(values) {
        return None;
    }
    values
        .iter()
        .position(|v| !v.is_finite())
        .map(|i| (i, values[i]))
}

/// Whether every entry is finite, without a branch per entry (the hot path of the
/// element's output checks, 156 entries per 3-D trial): `x·0` is `±0` for a finite `x`
/// and NaN for an infinite or NaN one, and a NaN survives every sum; four lanes so the
/// loop vectorises.
fn all_finite(values: &[f64]) -> bool {
    let chunks = values.chunks_exact(4);
    let rest = chunks.remainder();
    let mut lanes = [0.0f64; 4];
    for c in chunks {
        for (lane, x) in lanes.iter_mut().zip(c) {
            *lane += x * 0.0;
        }
    }
    let sum = rest
        .iter()
        .fold(lanes.iter().sum::<f64>(), |s, x| s + x * 0.0);
    sum == 0.0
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
    check_spring(spring_field, spring.unwrap_or(default), default)
}

/// Largest ratio of an elastic spring's stiffness to its default (a penalty stiffness
/// of 1e15 times the bearing's own stays well inside `f64`; `docs/reliability.md` §1).
pub const MAX_SPRING_RATIO: f64 = 1e15;

/// An elastic spring stiffness: finite, `>= 0` and at most [`MAX_SPRING_RATIO`] times
/// its `default`.
pub(crate) fn check_spring(field: &'static str, k: f64, default: f64) -> Result<f64, ElementError> {
    check_finite(field, &[k])?;
    if k < 0.0 {
        return config_error(field, num(k).to_string(), "must be >= 0");
    }
    if k > MAX_SPRING_RATIO * default {
        return config_error(
            field,
            num(k).to_string(),
            "must be at most 1e15 times the default of the parameters (docs/reliability.md §1)",
        );
    }
    Ok(k)
}

/// Largest node coordinate, in bearing sizes `max(Do, H)` (`docs/reliability.md` §1).
pub const MAX_COORDINATE: f64 = 1e9;
/// Largest element length, in bearing sizes `max(Do, H)` (`docs/reliability.md` §1).
pub const MAX_LENGTH: f64 = 1e4;

/// The nodes of a two-node element: finite, every coordinate within
/// [`MAX_COORDINATE`] bearing sizes of the origin and the element at most
/// [`MAX_LENGTH`] bearing sizes long (`size = max(Do, H)`), so that no product of the
/// kinematics overflows.
pub(crate) fn check_nodes(size: f64, xi: &[f64], xj: &[f64]) -> Result<(), ElementError> {
    check_finite("node_i", xi)?;
    check_finite("node_j", xj)?;
    for (field, x) in [("node_i", xi), ("node_j", xj)] {
        if let Some(v) = x.iter().find(|v| v.abs() > MAX_COORDINATE * size) {
            return config_error(
                field,
                num(*v).to_string(),
                "a coordinate must be within 1e9 bearing sizes max(Do, H) of the origin \
                 (docs/reliability.md §1)",
            );
        }
    }
    let length = xi
        .iter()
        .zip(xj)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt();
    if length > MAX_LENGTH * size {
        return config_error(
            "node_j",
            num(length).to_string(),
            "the element length must be at most 1e4 bearing sizes max(Do, H) \
             (docs/reliability.md §1)",
        );
    }
    Ok(())
}

impl ElementError {
    /// True when a smaller load or time step may succeed: a recoverable failure of the
    /// state determination ([`StepError::is_recoverable`]).
    pub fn is_recoverable(&self) -> bool {
        match self {
            ElementError::Step(e) => e.is_recoverable(),
            ElementError::AxialLoad { recoverable, .. } => *recoverable,
            _ => false,
        }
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
    /// An axial-load-controlled trial found no trial carrying the target axial force
    /// (`Element::set_trial_axial_load`): the reason is named; `recoverable` when its
    /// Newton iteration ran out of iterations (cutting the step may help).
    #[error("no trial carries the axial force P = {}: {reason}", num(*.target))]
    AxialLoad {
        /// The target axial force (compression positive).
        target: f64,
        /// Why not.
        reason: String,
        /// Whether cutting the step may help.
        recoverable: bool,
    },
    /// A state determination failed.
    #[error(transparent)]
    Step(#[from] StepError),
}

#[cfg(test)]
mod tests {
    use super::first_non_finite;

    /// Every position of every length up to 9 (the four lanes and the remainder), every
    /// kind of non-finite value, and finite extremes that must not count (±0, subnormal,
    /// ±MAX, whose products with 0 are ±0).
    #[test]
    fn first_non_finite_finds_the_first_nan_or_infinity_at_any_position() {
        let finite = [0.0, -0.0, 5e-324, f64::MAX, -f64::MAX, 1.5];
        for n in 0..10 {
            let base: Vec<f64> = (0..n).map(|i| finite[i % finite.len()]).collect();
            assert_eq!(first_non_finite(&base), None, "length {n}");
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for i in 0..n {
                    let mut v = base.clone();
                    v[i] = bad;
                    if i + 1 < n {
                        v[n - 1] = f64::NAN;
                    }
                    let (at, value) = first_non_finite(&v).expect("a non-finite entry");
                    assert_eq!(at, i, "length {n}, {bad} at {i}");
                    assert_eq!(value.to_bits(), bad.to_bits());
                }
            }
        }
    }
}
