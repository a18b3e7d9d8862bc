//! # lead-rubber
//!
//! A mechanistic lead-rubber seismic isolation bearing element for finite-element
//! programs: the model of Lalwani (2017), building on Han & Warn (2014), as restated and
//! corrected in `MODEL.md` and `docs/theory.md`. A rigid column on a nonlinear shear
//! spring, two sets of parallel vertical springs for the moment–rotation (so the
//! interaction of axial load and bending, the critical point and the negative stiffness
//! come out of the mechanics), geometric nonlinearity, and a Bouc–Wen lead core in
//! parallel.
//!
//! The element is driven by deformations (lateral `u`, vertical shortening `w`); the
//! axial force is an output. Each trial is solved by a local Newton iteration and the
//! tangent is the consistent one, obtained from the local Jacobian by static
//! condensation.
//!
//! Layers, bottom up:
//! * physics: [`geometry`], [`section`] (vertical springs), [`shear_spring`],
//!   [`lead_core`], [`bearing_equations`] (residual and Jacobians);
//! * numerics: [`local_newton`] (solve and condensation);
//! * the stateless [`kernel::integrate`] over a flat [`State`] record;
//! * the stateful [`LeadRubberElement`] (trial / commit / revert) and the two-node
//!   [`Element2d`];
//! * tools: [`tangent_check`] and the thesis [`drivers`].
//!
//! Units: any consistent set; everything shipped uses kN, mm, s.
//!
//! ```
//! use std::sync::Arc;
//! use lead_rubber::{BearingParams, LeadRubberElement};
//!
//! let params = Arc::new(BearingParams::preset("thesis-lrb")?);
//! let mut bearing = LeadRubberElement::new(params);
//! let step = bearing.set_trial(25.0, 1.0)?; // u = 25 mm lateral, w = 1 mm shortening
//! let (f, p) = (step.forces.shear, step.forces.axial); // kN
//! let k = step.tangent.unwrap().k; // [[dF/du, dF/dw], [dP/du, dP/dw]], kN/mm
//! assert!(f > 0.0 && p > 0.0 && k[(1, 1)] > 0.0);
//! bearing.commit();
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bearing_equations;
pub mod bearing_equations_3d;
pub mod dense;
pub mod drivers;
pub mod element;
pub mod element2d;
pub mod element3d;
pub mod error;
pub mod geometry;
pub mod kernel;
pub mod kernel3d;
pub mod lead_core;
pub mod local_newton;
pub mod params;
pub mod rng;
pub mod section;
pub mod shear_spring;
pub mod tangent_check;

pub use element::LeadRubberElement;
pub use element2d::{Element2d, Element2dConfig};
pub use element3d::{Element3d, Element3dConfig};
pub use error::{ElementError, ParamError, StepError};
pub use kernel::{Forces, Input, State, Step, StepReport, Tangent, TangentKind, integrate};
pub use kernel3d::{Forces3d, Input3d, State3d, Step3d, Tangent3d, integrate3d};
pub use params::BearingParams;
