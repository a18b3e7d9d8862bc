//! # lrb-solver
//!
//! A structural time-history solver for base-isolated buildings on mechanistic
//! lead-rubber bearings, using the `lead-rubber` elements exactly as a host FE program
//! would (trial / commit / revert, consistent tangents, typed errors).
//!
//! * [`model`]: the TOML model file (2-D or 3-D rigid base slab on N bearings, shear
//!   building or rigid superstructure), validated with errors naming the field;
//! * [`ground_motion`]: the recorded accelerations (CSV in g, both components);
//! * [`analysis`]: gravity, then Newmark average acceleration with full Newton on the
//!   global residual, step cutting, convergence records;
//! * [`limits`]: the optional `[collapse]` criteria, checked on the recorded steps;
//! * [`linalg`]: faer dense or sparse LU (symbolic factorisation reused);
//! * [`output`]: CSV histories, peaks, convergence statistics and a text summary.
//!
//! Units: kN, mm, s.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
pub mod bearing;
pub mod error;
pub mod ground_motion;
pub mod limits;
pub mod linalg;
pub mod model;
pub mod output;

pub use analysis::{Control, Outcome, Results, RunEnd, RunOptions, run, run_until};
pub use error::{BearingFailure, SolverError};
pub use ground_motion::GroundMotion;
pub use limits::{CollapseSpec, Criterion, Exceedance, LimitMonitor};
pub use model::{Model, ModelSpec, SolverChoice};
