//! The bearing equations `R(X; d) = 0` with their analytic Jacobians, written once per
//! geometry and used by both the local Newton solve and the static condensation:
//! the 2-D bearing ([`bearing2d`], 7 unknowns, `docs/theory.md` §4) and the 3-D bearing
//! ([`bearing3d`], 12 unknowns, §9). Each is a [`crate::solve::LocalSystem`].

pub mod bearing2d;
pub mod bearing3d;

/// Test support: scales of [`assert_jacobians_match_fd`]. Every entry of `∂R/∂X` and `∂R/∂d` against central differences of `R`
/// at a point that need not be a solution (the Jacobians must be right everywhere, not
/// only at `R = 0`). Columns whose stencil changes the cavitated-spring count (a kink)
/// are skipped. Tolerance: relative 1e-6 with a floor at 1e-3 of the entry's natural
/// size `row_scale/column_scale`.
#[cfg(test)]
pub(crate) struct FdScales<'a, const NX: usize> {
    /// Nominal magnitudes of the residual rows.
    pub rows: &'a nalgebra::SVector<f64, NX>,
    /// Nominal magnitudes of the unknowns.
    pub cols: &'a [f64; NX],
    /// Length scale of the deformations.
    pub length: f64,
}

/// See [`FdScales`]; `lin` evaluates the linearization, `yielded` the kink marker.
#[cfg(test)]
pub(crate) fn assert_jacobians_match_fd<const NX: usize, const ND: usize, E>(
    label: &str,
    x: &nalgebra::SVector<f64, NX>,
    d: &nalgebra::SVector<f64, ND>,
    scales: &FdScales<'_, NX>,
    lin: impl Fn(
        &nalgebra::SVector<f64, NX>,
        &nalgebra::SVector<f64, ND>,
    ) -> crate::solve::Linearization<NX, ND, E>,
    yielded: impl Fn(&E) -> i32,
) {
    let (row_scales, col_scales, length_scale) = (scales.rows, scales.cols, scales.length);
    let centre = lin(x, d);
    for c in 0..NX {
        let step = 1e-6 * x[c].abs().max(col_scales[c]);
        let (mut xp, mut xm) = (*x, *x);
        xp[c] += step;
        xm[c] -= step;
        let (rp, rm) = (lin(&xp, d), lin(&xm, d));
        if yielded(&rp.extra) != yielded(&centre.extra)
            || yielded(&rm.extra) != yielded(&centre.extra)
        {
            continue;
        }
        for row in 0..NX {
            let fd = (rp.residual[row] - rm.residual[row]) / (2.0 * step);
            let an = centre.jacobian[(row, c)];
            let tol = 1e-6 * an.abs().max(1e-3 * row_scales[row] / col_scales[c]);
            assert!(
                (fd - an).abs() < tol,
                "{label}: dR[{row}]/dX[{c}]: fd {fd} vs {an}"
            );
        }
    }
    for c in 0..ND {
        let step = 1e-6 * length_scale;
        let (mut dp, mut dm) = (*d, *d);
        dp[c] += step;
        dm[c] -= step;
        let (rp, rm) = (lin(x, &dp), lin(x, &dm));
        for row in 0..NX {
            let fd = (rp.residual[row] - rm.residual[row]) / (2.0 * step);
            let an = centre.drive_jacobian[(row, c)];
            let tol = 1e-6 * an.abs().max(1e-3 * row_scales[row] / length_scale);
            assert!(
                (fd - an).abs() < tol,
                "{label}: dR[{row}]/dd[{c}]: fd {fd} vs {an}"
            );
        }
    }
}
