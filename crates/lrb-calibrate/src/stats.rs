//! Statistics of a least-squares optimum from its Jacobian: standard errors, the
//! correlation matrix and the parameters the data cannot determine.

use nalgebra::{DMatrix, SymmetricEigen};

/// An eigenvalue of the scaled `JᵀJ` (unit diagonal) below this, relative to the largest,
/// marks a direction the tests do not determine (a relative precision of about 1e-4 on
/// the parameters along it at best).
const SINGULAR_RATIO: f64 = 1e-8;

/// A parameter is named undetermined when its share of such a direction is at least this.
const NULL_SHARE: f64 = 0.3;

/// The statistics of [`at_optimum`].
pub(crate) struct Stats {
    /// Standard error per parameter (`None`: undetermined).
    pub std_errors: Vec<Option<f64>>,
    /// Correlation matrix.
    pub correlation: Vec<Vec<f64>>,
    /// The undetermined parameters' names.
    pub undetermined: Vec<String>,
}

/// From the Jacobian `j` (`m×n`) and the residual sum of squares `ssr`: the covariance
/// `s²·(JᵀJ)⁻¹`, `s² = ssr/(m − n)`, computed on the scaled `C = D·JᵀJ·D`
/// (`D = diag(JᵀJ)^(−1/2)`) by its eigen-decomposition with the near-null directions
/// (eigenvalue below [`SINGULAR_RATIO`] of the largest) left out, and the parameters
/// with a large share of those directions (or a zero column) named.
pub(crate) fn at_optimum(j: &DMatrix<f64>, ssr: f64, names: &[String]) -> Stats {
    let (m, n) = j.shape();
    let jtj = j.transpose() * j;
    let d: Vec<f64> = (0..n)
        .map(|k| {
            let a = jtj[(k, k)];
            if a > 0.0 && a.is_finite() {
                1.0 / a.sqrt()
            } else {
                0.0
            }
        })
        .collect();
    let c = DMatrix::from_fn(n, n, |a, b| jtj[(a, b)] * d[a] * d[b]);
    let eig = SymmetricEigen::new(c);
    let lmax = eig.eigenvalues.iter().fold(0.0_f64, |a, &l| a.max(l));
    let mut null = vec![false; n];
    for k in 0..n {
        if d[k] == 0.0 {
            null[k] = true;
        }
    }
    // Pseudo-inverse of C over the determined directions.
    let mut cinv = DMatrix::<f64>::zeros(n, n);
    for (e, &l) in eig.eigenvalues.iter().enumerate() {
        let v = eig.eigenvectors.column(e);
        if l > SINGULAR_RATIO * lmax && lmax > 0.0 {
            cinv += v * v.transpose() / l;
        } else {
            for k in 0..n {
                if v[k] * v[k] >= NULL_SHARE {
                    null[k] = true;
                }
            }
        }
    }
    let s2 = if m > n {
        ssr / (m - n) as f64
    } else {
        f64::NAN
    };
    let cov = DMatrix::from_fn(n, n, |a, b| s2 * cinv[(a, b)] * d[a] * d[b]);
    let std_errors: Vec<Option<f64>> = (0..n)
        .map(|k| {
            let v = cov[(k, k)];
            (!null[k] && v.is_finite() && v >= 0.0).then(|| v.sqrt())
        })
        .collect();
    let correlation = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| match (std_errors[a], std_errors[b]) {
                    (Some(sa), Some(sb)) if sa > 0.0 && sb > 0.0 => cov[(a, b)] / (sa * sb),
                    _ => 0.0,
                })
                .collect()
        })
        .collect();
    let undetermined = (0..n)
        .filter(|&k| null[k])
        .map(|k| names[k].clone())
        .collect();
    Stats {
        std_errors,
        correlation,
        undetermined,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|k| format!("p{k}")).collect()
    }

    /// A straight line `y = a + b·t` with known residuals: the textbook standard errors.
    #[test]
    fn standard_errors_of_a_straight_line_fit() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let j = DMatrix::from_fn(4, 2, |i, k| if k == 0 { 1.0 } else { t[i] });
        let ssr = 0.5;
        let s = at_optimum(&j, ssr, &names(2));
        // (JᵀJ)⁻¹ = [[7, -3], [-3, 2]] / 10; s² = 0.5 / 2.
        let s2 = 0.25;
        assert!((s.std_errors[0].unwrap() - (s2 * 0.7_f64).sqrt()).abs() < 1e-12);
        assert!((s.std_errors[1].unwrap() - (s2 * 0.2_f64).sqrt()).abs() < 1e-12);
        let r = -0.3 / (0.7_f64 * 0.2).sqrt();
        assert!((s.correlation[0][1] - r).abs() < 1e-12);
        assert!(s.undetermined.is_empty());
    }

    /// Two parameters that only act through their sum, and one that does nothing, are
    /// named; the determined one keeps its error.
    #[test]
    fn parameters_the_data_cannot_separate_are_named() {
        let j = DMatrix::from_fn(5, 4, |i, k| match k {
            0 | 1 => 1.0 + i as f64,
            2 => 0.0,
            _ => (i as f64).powi(2),
        });
        let s = at_optimum(&j, 1.0, &names(4));
        assert_eq!(s.undetermined, ["p0", "p1", "p2"]);
        assert!(s.std_errors[3].is_some());
        assert!(s.std_errors[0].is_none() && s.std_errors[2].is_none());
    }
}
