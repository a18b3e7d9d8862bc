//! Solver errors: every failure is one value with a one-line, self-contained message
//! (which field, which bearing, when, where), never a NaN or a panic.

/// Where a bearing stood when its state determination failed.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingFailure {
    /// Bearing label, e.g. `B7`.
    pub bearing: String,
    /// Its group and plan position, e.g. `LRB900 at x = 15000, y = -15000 mm`.
    pub location: String,
    /// Analysis phase: `gravity` or `earthquake`.
    pub phase: &'static str,
    /// Time (s) at the end of the step that failed (load factor for gravity).
    pub time: f64,
    /// Step size after the cuts (s).
    pub dt: f64,
    /// Shear displacement of the top relative to the bottom plate (mm): X and, in 3-D, Y.
    pub shear_displacement: Vec<f64>,
    /// Vertical shortening (mm, compression positive).
    pub shortening: f64,
    /// Axial force at the last converged trial (kN, compression positive).
    pub axial_force: f64,
    /// Whether the last converged trial was past the critical point.
    pub past_critical: bool,
    /// Whether the bearing left the model's range (`OutOfRange` at the smallest step):
    /// no analysis can go on, and a collapse study reads it as the bearing's collapse.
    pub out_of_range: bool,
    /// What went wrong: the element's error or the global iteration's.
    pub cause: String,
    /// Reproducer (not part of the message): JSON with the element's committed state,
    /// the nodal trial displacements that failed and the parameters.
    pub reproducer: Option<String>,
}

impl std::fmt::Display for BearingFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let d = &self.shear_displacement;
        let resultant = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let comps = match d.as_slice() {
            [x] => format!("ux = {x:.2} mm"),
            [x, y] => format!("ux = {x:.2} mm, uy = {y:.2} mm (resultant {resultant:.2} mm)"),
            _ => format!("{d:?} mm"),
        };
        let when = if self.phase == "gravity" {
            format!("during gravity loading at load factor {:.3}", self.time)
        } else {
            format!("at t = {:.4} s (dt = {:.3e} s)", self.time, self.dt)
        };
        write!(
            f,
            "bearing {} ({}) failed {when}: shear displacement {comps}, shortening {:.3} mm, \
             P = {:.1} kN{}: {}",
            self.bearing,
            self.location,
            self.shortening,
            self.axial_force,
            if self.past_critical {
                ", past its critical point"
            } else {
                ""
            },
            self.cause
        )
    }
}

/// Why a model could not be built or an analysis could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// The model file is unreadable, does not parse, or breaks a limit (names the field).
    #[error("{0}")]
    Model(String),
    /// A ground-motion record cannot be found or read.
    #[error("{0}")]
    Record(String),
    /// Analysis options are invalid.
    #[error("invalid analysis option: {0}")]
    Options(String),
    /// A bearing (or the global iteration next to it) failed even after cutting the step.
    #[error("{0}")]
    Bearing(Box<BearingFailure>),
    /// The global system could not be solved (singular or non-finite).
    #[error("{0}")]
    Linear(String),
    /// Writing outputs failed.
    #[error("{0}")]
    Io(String),
}

impl SolverError {
    /// The bearing failure, if that is what this is.
    pub fn bearing_failure(&self) -> Option<&BearingFailure> {
        match self {
            SolverError::Bearing(b) => Some(b),
            _ => None,
        }
    }
}
