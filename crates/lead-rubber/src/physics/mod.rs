//! The physical pieces of a bearing, each as a bearing engineer names it: the laminated
//! [`geometry`], the vertical-spring [`section`] (moment–rotation and cavitation) with the
//! springs' [`tension`] law, the nonlinear [`shear_spring`] of the rubber, the Bouc–Wen [`lead_core`]
//! and its [`heating`] (`docs/theory.md` §1–3, §13). Nothing here knows about unknowns, solvers or elements.

pub mod geometry;
pub mod heating;
pub mod lead_core;
pub mod section;
pub mod shear_spring;
pub mod tension;

/// `sgn(x)` with `sgn(0) = 0` (unlike `f64::signum`): the Bouc–Wen branch and the
/// `|u|` of the shear spring are defined with it.
#[inline]
pub(crate) fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
