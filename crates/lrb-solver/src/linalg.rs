//! The global linear system `K_eff·Δq = −R` with faer: a dense `Mat` with partial-pivot
//! LU for small models, or a `SparseColMat` whose pattern is fixed when the model is
//! built, with the symbolic LU computed once and only the numeric factorisation
//! repeated every Newton iteration. Both sit behind [`GlobalMatrix`]; faer stays inside
//! this module.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Mat, MatMut};

use crate::model::{SolverChoice, Triplets};

/// Above this many DOFs `auto` picks the sparse path.
pub const DENSE_LIMIT: usize = 40;

/// The assembled effective stiffness: a constant part (linear stiffness, damping and
/// mass terms for the current step size) plus the bearings' tangents.
#[derive(Debug)]
pub enum GlobalMatrix {
    /// Dense storage and LU.
    Dense(Dense),
    /// Sparse storage and LU.
    Sparse(Box<Sparse>),
}

/// Dense path.
#[derive(Debug)]
pub struct Dense {
    n: usize,
    constant: Mat<f64>,
    k: Mat<f64>,
}

/// Sparse path.
#[derive(Debug)]
pub struct Sparse {
    n: usize,
    pattern: SymbolicSparseColMat<usize>,
    symbolic: SymbolicLu<usize>,
    constant: Vec<f64>,
    values: Vec<f64>,
}

impl Sparse {
    /// Index of entry `(i, j)` in the value array (the pattern holds it by construction).
    fn index(&self, i: usize, j: usize) -> usize {
        let cp = self.pattern.col_ptr();
        let rows = &self.pattern.row_idx()[cp[j]..cp[j + 1]];
        cp[j]
            + rows
                .binary_search(&i)
                .expect("entry outside the fixed sparsity pattern")
    }
}

impl GlobalMatrix {
    /// A matrix of order `n` whose entries can only be at `pattern` (pairs, duplicates
    /// allowed; the diagonal is always included).
    pub fn new(n: usize, pattern: &[(usize, usize)], choice: SolverChoice) -> Result<Self, String> {
        let sparse = match choice {
            SolverChoice::Dense => false,
            SolverChoice::Sparse => true,
            SolverChoice::Auto => n > DENSE_LIMIT,
        };
        if !sparse {
            return Ok(GlobalMatrix::Dense(Dense {
                n,
                constant: Mat::zeros(n, n),
                k: Mat::zeros(n, n),
            }));
        }
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(i, j) in pattern {
            cols[j].push(i);
        }
        for (j, c) in cols.iter_mut().enumerate() {
            c.push(j);
            c.sort_unstable();
            c.dedup();
        }
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::new();
        for (j, c) in cols.iter().enumerate() {
            row_idx.extend_from_slice(c);
            col_ptr[j + 1] = row_idx.len();
        }
        let nnz = row_idx.len();
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let symbolic = SymbolicLu::try_new(pattern.as_ref())
            .map_err(|e| format!("symbolic sparse LU failed: {e:?}"))?;
        Ok(GlobalMatrix::Sparse(Box::new(Sparse {
            n,
            pattern,
            symbolic,
            constant: vec![0.0; nnz],
            values: vec![0.0; nnz],
        })))
    }

    /// Whether this is the sparse path.
    pub fn is_sparse(&self) -> bool {
        matches!(self, GlobalMatrix::Sparse(_))
    }

    /// Order of the system.
    pub fn order(&self) -> usize {
        match self {
            GlobalMatrix::Dense(d) => d.n,
            GlobalMatrix::Sparse(s) => s.n,
        }
    }

    /// Sets the constant part to `Σ c·T` over the given weighted triplet lists.
    pub fn set_constant(&mut self, parts: &[(f64, &Triplets)]) {
        match self {
            GlobalMatrix::Dense(d) => {
                d.constant.fill(0.0);
                for &(c, t) in parts {
                    for &(i, j, v) in t {
                        d.constant[(i, j)] += c * v;
                    }
                }
            }
            GlobalMatrix::Sparse(s) => {
                let mut constant = vec![0.0; s.constant.len()];
                for &(c, t) in parts {
                    for &(i, j, v) in t {
                        constant[s.index(i, j)] += c * v;
                    }
                }
                s.constant = constant;
            }
        }
    }

    /// Starts a new assembly from the constant part.
    pub fn begin(&mut self) {
        match self {
            GlobalMatrix::Dense(d) => d.k.copy_from(&d.constant),
            GlobalMatrix::Sparse(s) => s.values.copy_from_slice(&s.constant),
        }
    }

    /// Adds a dense block `blk` (column-major, `dofs.len()²`) at rows and columns `dofs`.
    pub fn add_block(&mut self, dofs: &[usize], blk: &[f64]) {
        let m = dofs.len();
        match self {
            GlobalMatrix::Dense(d) => {
                for (b, &j) in dofs.iter().enumerate() {
                    for (a, &i) in dofs.iter().enumerate() {
                        d.k[(i, j)] += blk[a + b * m];
                    }
                }
            }
            GlobalMatrix::Sparse(s) => {
                for (b, &j) in dofs.iter().enumerate() {
                    for (a, &i) in dofs.iter().enumerate() {
                        let k = s.index(i, j);
                        s.values[k] += blk[a + b * m];
                    }
                }
            }
        }
    }

    /// Factorises the assembled matrix and solves in place (`rhs` becomes the
    /// solution). Fails on a non-finite solution (singular matrix).
    pub fn solve(&mut self, rhs: &mut [f64]) -> Result<(), String> {
        let n = rhs.len();
        match self {
            GlobalMatrix::Dense(d) => {
                let lu = d.k.partial_piv_lu();
                lu.solve_in_place(MatMut::from_column_major_slice_mut(rhs, n, 1));
            }
            GlobalMatrix::Sparse(s) => {
                let mat = SparseColMatRef::new(s.pattern.as_ref(), &s.values);
                let lu = Lu::try_new_with_symbolic(s.symbolic.clone(), mat)
                    .map_err(|e| format!("sparse LU failed: {e:?}"))?;
                lu.solve_in_place(MatMut::from_column_major_slice_mut(rhs, n, 1));
            }
        }
        if rhs.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err("the effective stiffness matrix is singular (non-finite solution)".into())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_and_sparse_solve_the_same_system() {
        let n = 5;
        let t: Vec<(usize, usize, f64)> = (0..n)
            .flat_map(|i| {
                let mut v = vec![(i, i, 4.0 + i as f64)];
                if i + 1 < n {
                    v.push((i, i + 1, -1.0));
                    v.push((i + 1, i, -2.0));
                }
                v
            })
            .collect();
        let mut pattern: Vec<(usize, usize)> = t.iter().map(|&(i, j, _)| (i, j)).collect();
        pattern.extend([(0, 4), (4, 0)]);
        let mut out = Vec::new();
        for choice in [SolverChoice::Dense, SolverChoice::Sparse] {
            let mut m = GlobalMatrix::new(n, &pattern, choice).unwrap();
            m.set_constant(&[(1.0, &t)]);
            m.begin();
            m.add_block(&[0, 4], &[1.0, 0.0, 0.0, 1.0]);
            let mut b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
            m.solve(&mut b).unwrap();
            out.push(b);
        }
        assert!(matches!(
            GlobalMatrix::new(n, &pattern, SolverChoice::Auto).unwrap(),
            GlobalMatrix::Dense(_)
        ));
        for (a, b) in out[0].iter().zip(&out[1]) {
            assert!((a - b).abs() < 1e-14 * a.abs().max(1.0), "{a} {b}");
        }
    }
}
