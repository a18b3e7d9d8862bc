//! The numerics of one bearing, independent of the physics: the local Newton solve with
//! line search and sub-stepping, and the consistent tangent by static condensation
//! ([`newton`], `docs/theory.md` §5–6), over the small unrolled dense LU of [`dense`].
//! A bearing enters through the [`LocalSystem`] trait.

pub mod dense;
pub mod newton;

pub use newton::{Linearization, LocalSolution, LocalSystem, NewtonOptions, condense, solve};
