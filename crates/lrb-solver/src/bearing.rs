//! The bearings as the solver sees them: a two-node element in global coordinates
//! (6 DOFs in 2-D, 12 in 3-D) with trial / commit / revert, a resisting force and a
//! consistent tangent. Implemented for the core's [`Element2d`] and [`Element3d`]
//! (through their Rust API, as a host FE code would use them) and for a linear elastic
//! stand-in used to verify the time integration against closed-form results.

use std::sync::Arc;

use lead_rubber::{
    BearingParams, Element2d, Element2dConfig, Element3d, Element3dConfig, StepError,
};

/// A two-node bearing element in global coordinates. Node I is the bottom plate
/// (ground), node J the top plate (base slab); forces and tangents are column-major.
pub trait Bearing: std::fmt::Debug + Send {
    /// Nodal DOFs of the element: 6 (2-D: ux, uy, rz per node) or 12 (3-D).
    fn ndof(&self) -> usize;
    /// Solves the trial for global nodal displacements (`ndof` values, I then J). On
    /// error the committed state and the previous trial are kept.
    fn set_trial(&mut self, ug: &[f64]) -> Result<(), StepError>;
    /// Resisting force of the trial (`ndof` values).
    fn force(&self, out: &mut [f64]);
    /// Consistent tangent of the trial (`ndof²` values, column-major).
    fn tangent(&self, out: &mut [f64]);
    /// Accepts the trial.
    fn commit(&mut self);
    /// Back to the last commit.
    fn revert_to_last_commit(&mut self);
    /// Back to the virgin state.
    fn revert_to_start(&mut self);
    /// Axial force `P` of the trial (kN, compression positive; uplift is negative).
    fn axial_force(&self) -> f64;
    /// Whether the trial is past the critical point (negative lateral stiffness at
    /// constant axial load).
    fn past_critical(&self) -> bool;
    /// The committed state record as JSON and the parameters as TOML, for reproducing
    /// a failed state determination outside the solver (`None` for the stand-in).
    fn checkpoint(&self) -> Option<(String, String)>;
}

/// Height of the element between its nodes: the bearing's column height `H`, so that
/// the model's own end moments equilibrate the element (MODEL.md §5).
pub fn bearing_height(params: &BearingParams) -> f64 {
    params.derived().height
}

/// The 2-D mechanistic element between `(x, 0)` and `(x, H)`, vertical axis global Y.
pub fn mechanistic_2d(
    params: Arc<BearingParams>,
    x: f64,
    cfg: Element2dConfig,
) -> Result<Box<dyn Bearing>, lead_rubber::ElementError> {
    let h = bearing_height(&params);
    Ok(Box::new(Element2d::new(params, [x, 0.0], [x, h], cfg)?))
}

/// The 3-D mechanistic element between `(x, y, 0)` and `(x, y, H)`, vertical axis
/// global Z (local x = Z, local y = global Y, local z = −X).
pub fn mechanistic_3d(
    params: Arc<BearingParams>,
    x: f64,
    y: f64,
    cfg: Element3dConfig,
) -> Result<Box<dyn Bearing>, lead_rubber::ElementError> {
    let h = bearing_height(&params);
    Ok(Box::new(Element3d::new(
        params,
        [x, y, 0.0],
        [x, y, h],
        cfg,
    )?))
}

impl Bearing for Element2d {
    fn ndof(&self) -> usize {
        6
    }
    fn set_trial(&mut self, ug: &[f64]) -> Result<(), StepError> {
        let u: [f64; 6] = ug.try_into().expect("a 2-D bearing has 6 nodal DOFs");
        self.set_trial_displacements(&u)
    }
    fn force(&self, out: &mut [f64]) {
        out.copy_from_slice(self.resisting_force().as_slice());
    }
    fn tangent(&self, out: &mut [f64]) {
        out.copy_from_slice(Element2d::tangent(self).as_slice());
    }
    fn commit(&mut self) {
        Element2d::commit(self);
    }
    fn revert_to_last_commit(&mut self) {
        Element2d::revert_to_last_commit(self);
    }
    fn revert_to_start(&mut self) {
        Element2d::revert_to_start(self);
    }
    fn axial_force(&self) -> f64 {
        self.basic().forces().axial
    }
    fn past_critical(&self) -> bool {
        self.basic().trial().report.past_critical
    }
    fn checkpoint(&self) -> Option<(String, String)> {
        Some((
            serde_json::to_string(self.committed_state()).ok()?,
            self.basic().params().to_toml_string(),
        ))
    }
}

impl Bearing for Element3d {
    fn ndof(&self) -> usize {
        12
    }
    fn set_trial(&mut self, ug: &[f64]) -> Result<(), StepError> {
        let u: [f64; 12] = ug.try_into().expect("a 3-D bearing has 12 nodal DOFs");
        self.set_trial_displacements(&u)
    }
    fn force(&self, out: &mut [f64]) {
        out.copy_from_slice(self.resisting_force().as_slice());
    }
    fn tangent(&self, out: &mut [f64]) {
        out.copy_from_slice(Element3d::tangent(self).as_slice());
    }
    fn commit(&mut self) {
        Element3d::commit(self);
    }
    fn revert_to_last_commit(&mut self) {
        Element3d::revert_to_last_commit(self);
    }
    fn revert_to_start(&mut self) {
        Element3d::revert_to_start(self);
    }
    fn axial_force(&self) -> f64 {
        Element3d::axial_force(self)
    }
    fn past_critical(&self) -> bool {
        Element3d::past_critical(self)
    }
    fn checkpoint(&self) -> Option<(String, String)> {
        Some((
            serde_json::to_string(self.committed_state()).ok()?,
            self.params().to_toml_string(),
        ))
    }
}

/// Linear elastic stand-in for a bearing (verification only): shear springs `kh` in both
/// horizontal directions, axial `kv`, bending `kr` and torsion `kt`, in the same basic
/// system as the mechanistic elements (shear distance ½, small displacements, no P-Δ).
#[derive(Debug, Clone)]
pub struct LinearBearing {
    ndof: usize,
    /// Basic deformations = `b · u` (rows: axial, shear(s), rotations), column-major.
    b: Vec<f64>,
    nb: usize,
    kb: Vec<f64>,
    /// `bᵀ kb b`, column-major.
    k: Vec<f64>,
    trial: Vec<f64>,
    committed: Vec<f64>,
}

/// Stiffnesses of a [`LinearBearing`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearStiffness {
    /// Shear stiffness (kN/mm).
    pub horizontal: f64,
    /// Axial stiffness (kN/mm).
    pub vertical: f64,
    /// Bending stiffness (kN·mm/rad).
    pub rotational: f64,
    /// Torsional stiffness (kN·mm/rad), 3-D only.
    pub torsional: f64,
    /// Distance between the nodes (mm).
    pub height: f64,
}

impl LinearBearing {
    /// A vertical stand-in: `dimension` 2 (DOFs ux, uy, rz; vertical Y) or 3 (vertical Z).
    pub fn new(dimension: usize, s: LinearStiffness) -> Self {
        let l = s.height;
        let sd = 0.5;
        // (row, column, coefficient) of the basic deformation matrix.
        let (ndof, kb, entries): (usize, Vec<f64>, Vec<(usize, usize, f64)>) = if dimension == 2 {
            (
                6,
                vec![s.vertical, s.horizontal, s.rotational],
                vec![
                    (0, 4, 1.0),
                    (0, 1, -1.0),
                    (1, 3, 1.0),
                    (1, 0, -1.0),
                    (1, 2, sd * l),
                    (1, 5, (1.0 - sd) * l),
                    (2, 5, 1.0),
                    (2, 2, -1.0),
                ],
            )
        } else {
            (
                12,
                vec![
                    s.vertical,
                    s.horizontal,
                    s.horizontal,
                    s.torsional,
                    s.rotational,
                    s.rotational,
                ],
                vec![
                    (0, 8, 1.0),
                    (0, 2, -1.0),
                    (1, 6, 1.0),
                    (1, 0, -1.0),
                    (1, 4, -sd * l),
                    (1, 10, -(1.0 - sd) * l),
                    (2, 7, 1.0),
                    (2, 1, -1.0),
                    (2, 3, sd * l),
                    (2, 9, (1.0 - sd) * l),
                    (3, 11, 1.0),
                    (3, 5, -1.0),
                    (4, 9, 1.0),
                    (4, 3, -1.0),
                    (5, 10, 1.0),
                    (5, 4, -1.0),
                ],
            )
        };
        let nb = kb.len();
        let mut b = vec![0.0; nb * ndof];
        for (r, c, v) in entries {
            b[r + c * nb] += v;
        }
        let mut k = vec![0.0; ndof * ndof];
        for i in 0..ndof {
            for j in 0..ndof {
                k[i + j * ndof] = (0..nb).map(|r| b[r + i * nb] * kb[r] * b[r + j * nb]).sum();
            }
        }
        LinearBearing {
            ndof,
            b,
            nb,
            kb,
            k,
            trial: vec![0.0; ndof],
            committed: vec![0.0; ndof],
        }
    }
}

impl Bearing for LinearBearing {
    fn ndof(&self) -> usize {
        self.ndof
    }
    fn set_trial(&mut self, ug: &[f64]) -> Result<(), StepError> {
        if let Some(v) = ug.iter().find(|v| !v.is_finite()) {
            return Err(StepError::NonFinite {
                field: "nodal displacement",
                value: *v,
            });
        }
        self.trial.copy_from_slice(ug);
        Ok(())
    }
    fn force(&self, out: &mut [f64]) {
        let n = self.ndof;
        for (i, o) in out.iter_mut().enumerate() {
            *o = (0..n).map(|j| self.k[i + j * n] * self.trial[j]).sum();
        }
    }
    fn tangent(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.k);
    }
    fn commit(&mut self) {
        self.committed.clone_from(&self.trial);
    }
    fn revert_to_last_commit(&mut self) {
        self.trial.clone_from(&self.committed);
    }
    fn revert_to_start(&mut self) {
        self.trial.fill(0.0);
        self.committed.fill(0.0);
    }
    fn axial_force(&self) -> f64 {
        let axial: f64 = (0..self.ndof)
            .map(|j| self.b[j * self.nb] * self.trial[j])
            .sum();
        -self.kb[0] * axial
    }
    fn past_critical(&self) -> bool {
        false
    }
    fn checkpoint(&self) -> Option<(String, String)> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stand-in's force vector is self-equilibrated and rigid-body free.
    #[test]
    fn linear_stand_in_has_no_rigid_body_forces() {
        let s = LinearStiffness {
            horizontal: 2.0,
            vertical: 900.0,
            rotational: 1e6,
            torsional: 5e5,
            height: 300.0,
        };
        for dim in [2, 3] {
            let mut b = LinearBearing::new(dim, s);
            let n = b.ndof();
            // Rigid rotation about the horizontal axis through node I.
            let th = 1e-3;
            let mut u = vec![0.0; n];
            if dim == 2 {
                u[2] = th;
                u[5] = th;
                u[3] = -th * s.height;
            } else {
                u[4] = th;
                u[10] = th;
                u[6] = th * s.height;
            }
            b.set_trial(&u).unwrap();
            let mut f = vec![0.0; n];
            b.force(&mut f);
            assert!(f.iter().all(|v| v.abs() < 1e-9), "{f:?}");
        }
    }
}
