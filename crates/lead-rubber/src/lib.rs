//! # lead-rubber
//!
//! A mechanistic lead-rubber seismic isolation bearing element for finite-element
//! programs: the model of Lalwani (2017), building on Han & Warn (2014), as written in
//! `docs/theory.md`. A rigid column on a nonlinear shear spring, two sets of parallel
//! vertical springs for the moment–rotation (so the interaction of axial load and
//! bending, the critical point and the negative stiffness come out of the mechanics),
//! geometric nonlinearity, and a Bouc–Wen lead core in parallel.
//!
//! The element is driven by deformations (lateral `u`, vertical shortening `w`); the
//! axial force is an output. Each trial is solved by a local Newton iteration and the
//! tangent is the consistent one, obtained from the local Jacobian by static
//! condensation.
//!
//! Layers, bottom up (`docs/architecture.md`):
//! * [`params`]: the validated parameter set and its derived quantities (data only);
//! * [`physics`]: geometry, vertical-spring section, shear spring, lead core;
//! * [`equations`]: the 2-D and 3-D bearing equations with their Jacobians;
//! * [`solve`]: local Newton and static condensation, written once for both;
//! * [`kernel`]: the stateless `integrate(params, state0, input, kind) -> Step` over a
//!   flat, named, serde-able record, one design for both geometries;
//! * [`element`]: the stateful elements (basic and two-node, 2-D and 3-D) as one state
//!   machine over a kinematics, and the object-safe [`BearingElement`];
//! * [`tools`]: tangent check and thesis drivers.
//!
//! Units: any consistent set; everything shipped uses kN, mm, s.
//!
//! ```
//! use std::sync::Arc;
//! use lead_rubber::{BasicElement2d, BearingParams, Input2d};
//!
//! let params = Arc::new(BearingParams::preset("thesis-lrb")?);
//! let mut bearing = BasicElement2d::new(params)?;
//! let step = bearing.set_trial_basic(&Input2d::new(25.0, 1.0))?; // mm
//! let (f, p) = (step.forces.shear, step.forces.axial); // kN
//! let k = bearing.basic_tangent().k; // [[dF/du, dF/dw], [dP/du, dP/dw]], kN/mm
//! assert!(f > 0.0 && p > 0.0 && k[(1, 1)] > 0.0);
//! bearing.commit()?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod element;
pub mod equations;
pub mod error;
pub mod kernel;
pub mod params;
pub mod physics;
pub mod solve;
pub mod tools;

pub use element::{
    AxialTrial, BasicElement2d, BasicElement3d, BearingElement, Element, Element2d,
    Element2dConfig, Element3d, Element3dConfig, ElementOutcome, ElementStep, Kinematics,
    Kinematics2d, Kinematics3d, Response, integrate_element, integrate_element_in_place,
    integrate_element_into,
};
pub use error::{ElementError, ParamError, StepError};
pub use kernel::{
    Bearing2d, Bearing3d, DeformationRange, Forces2d, Forces3d, Geometry, Input2d, Input3d,
    LimitState, Limits, Outcome, Quantity, Regime, Scratch, State, State2d, State3d, Step, Step2d,
    Step3d, StepReport, Tangent2d, Tangent3d, TangentKind, initial_step, integrate,
    integrate_in_place, integrate_into, integrate_reusing, integrate_with, record_deviation,
    resolve_deviation, state_deviation,
};
pub use params::BearingParams;
pub use solve::NewtonOptions;
pub use tools::{drivers, tangent_check};
