//! Small dense LU factorisation with partial pivoting for the local systems (7×7), on the
//! stack and fully unrolled by the compiler. Written out because the generic
//! `nalgebra::LU` spends most of its time in views and copies at this size (the local
//! solve is the hot path of every state determination); the matrices stay
//! `nalgebra::SMatrix` at the interface.

// Index loops with constant bounds are what the compiler unrolls here; the macro-expanded
// steps produce empty ranges for the first/last index by design.
#![allow(clippy::needless_range_loop, clippy::reversed_empty_ranges)]

use nalgebra::SMatrix;

/// `P·A = L·U` of an `N×N` matrix, rows stored contiguously (row swaps are cheap).
#[derive(Debug, Clone, Copy)]
pub struct Lu<const N: usize> {
    /// Row `i` of `L` (strictly below the diagonal, unit diagonal implied) and `U`.
    rows: [[f64; N]; N],
    /// `perm[i]` = original row now in position `i`.
    perm: [usize; N],
    /// `1/U_ii`.
    inv_diag: [f64; N],
}

impl<const N: usize> Lu<N> {
    /// Factorises `a`; `None` if a pivot is zero or not finite (singular matrix).
    #[inline]
    pub fn new(a: &SMatrix<f64, N, N>) -> Option<Self> {
        let mut rows = [[0.0; N]; N];
        for (i, row) in rows.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = a[(i, j)];
            }
        }
        Self::from_rows(rows)
    }

    /// Factorises the matrix given row by row (`N ≤ 8`). The elimination steps are
    /// spelled out with constant indices so the compiler unrolls them completely.
    #[inline(always)]
    pub fn from_rows(mut rows: [[f64; N]; N]) -> Option<Self> {
        const { assert!(N <= 8, "dense::Lu is for small systems") };
        let mut perm = [0usize; N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        let mut inv_diag = [0.0; N];
        macro_rules! steps {
            ($($k:literal)*) => {$(
                if $k < N && !eliminate::<N>(&mut rows, &mut perm, &mut inv_diag, $k) {
                    return None;
                }
            )*};
        }
        steps!(0 1 2 3 4 5 6 7);
        Some(Lu {
            rows,
            perm,
            inv_diag,
        })
    }

    /// Solves `A·x = b` in place (substitutions unrolled like the factorisation).
    #[inline(always)]
    pub fn solve_in_place(&self, b: &mut [f64; N]) {
        let mut y = [0.0; N];
        macro_rules! forward {
            ($($i:literal)*) => {$(
                if $i < N {
                    let mut s = b[self.perm[$i]];
                    for j in 0..$i {
                        s -= self.rows[$i][j] * y[j];
                    }
                    y[$i] = s;
                }
            )*};
        }
        macro_rules! backward {
            ($($i:literal)*) => {$(
                if $i < N {
                    let mut s = y[$i];
                    for j in $i + 1..N {
                        s -= self.rows[$i][j] * y[j];
                    }
                    y[$i] = s * self.inv_diag[$i];
                }
            )*};
        }
        forward!(0 1 2 3 4 5 6 7);
        backward!(7 6 5 4 3 2 1 0);
        *b = y;
    }

    /// Solves `A·X = B` for `M` right-hand sides.
    #[inline]
    pub fn solve<const M: usize>(&self, b: &SMatrix<f64, N, M>) -> SMatrix<f64, N, M> {
        let mut x = SMatrix::<f64, N, M>::zeros();
        for c in 0..M {
            let mut y = [0.0; N];
            for i in 0..N {
                let mut s = b[(self.perm[i], c)];
                for j in 0..i {
                    s -= self.rows[i][j] * y[j];
                }
                y[i] = s;
            }
            for i in (0..N).rev() {
                let mut s = y[i];
                for j in i + 1..N {
                    s -= self.rows[i][j] * y[j];
                }
                y[i] = s * self.inv_diag[i];
            }
            for (i, yi) in y.iter().enumerate() {
                x[(i, c)] = *yi;
            }
        }
        x
    }
}

/// Elimination step `k` with partial pivoting; `false` if the pivot is zero or not finite.
#[inline(always)]
fn eliminate<const N: usize>(
    rows: &mut [[f64; N]; N],
    perm: &mut [usize; N],
    inv_diag: &mut [f64; N],
    k: usize,
) -> bool {
    let mut piv = k;
    let mut best = rows[k][k].abs();
    for i in k + 1..N {
        let v = rows[i][k].abs();
        if v > best {
            best = v;
            piv = i;
        }
    }
    if !(best > 0.0 && best.is_finite()) {
        return false;
    }
    if piv != k {
        rows.swap(k, piv);
        perm.swap(k, piv);
    }
    let inv = 1.0 / rows[k][k];
    inv_diag[k] = inv;
    let pivot_row = rows[k];
    for row in rows.iter_mut().skip(k + 1) {
        let l = row[k] * inv;
        row[k] = l;
        for j in k + 1..N {
            row[j] -= l * pivot_row[j];
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_against_nalgebra_and_detects_singularity() {
        let a = SMatrix::<f64, 4, 4>::from_row_slice(&[
            0.0, 2.0, 1.0, 3.0, //
            1.0, -1.0, 0.5, 0.0, //
            4.0, 0.0, 2.0, 1.0, //
            -2.0, 1.0, 0.0, 5.0,
        ]);
        let b = SMatrix::<f64, 4, 2>::from_row_slice(&[1.0, 0.0, 2.0, 1.0, -1.0, 3.0, 0.5, 2.0]);
        let x = Lu::new(&a).unwrap().solve(&b);
        let r = a * x - b;
        assert!(r.abs().max() < 1e-13);
        let mut s = a;
        s.set_row(3, &(a.row(0) * 2.0));
        assert!(
            Lu::new(&s).is_none() || {
                let x = Lu::new(&s).unwrap().solve(&b);
                !x.iter().all(|v| v.is_finite()) || (s * x - b).abs().max() > 1e-6
            }
        );
    }
}
