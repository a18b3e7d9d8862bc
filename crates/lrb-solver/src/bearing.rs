//! The bearings as the solver sees them: the core's object-safe [`BearingElement`] (a
//! two-node element in global coordinates, 6 DOFs in 2-D, 12 in 3-D, with trial /
//! commit / revert, a resisting force and a consistent tangent), as a host FE code would
//! use it: the core's [`Element2d`] and [`Element3d`], and a linear elastic stand-in used
//! to verify the time integration against closed-form results.

use std::sync::Arc;

use lead_rubber::{
    BearingElement, BearingParams, Element2d, Element2dConfig, Element3d, Element3dConfig,
    ElementError, Limits, Response, StepError, StepReport,
};

/// The solver's view of a bearing is the core's object-safe element (a two-node bearing
/// in global coordinates: 6 DOFs in 2-D, 12 in 3-D; node I the bottom plate, node J the
/// top plate; forces and tangents column-major), with the conveniences of [`BearingExt`].
pub use lead_rubber::BearingElement as Bearing;

/// What the solver reads of a bearing beyond the core trait.
pub trait BearingExt {
    /// Nodal DOFs of the element (6 or 12).
    fn ndof(&self) -> usize;
    /// Resisting force of the trial into `out` (`ndof` values).
    fn force(&self, out: &mut [f64]);
    /// Consistent tangent of the trial into `out` (`ndof²` values, column-major).
    fn tangent_into(&self, out: &mut [f64]);
    /// Whether the trial is past the critical point (negative lateral stiffness at
    /// constant axial load).
    fn past_critical(&self) -> bool;
    /// The limit states of the trial (`docs/theory.md` §12).
    fn limits(&self) -> Limits;
    /// The committed record as JSON (entry names to values) and the parameters as TOML,
    /// for reproducing a failed state determination outside the solver (`None` for a
    /// stand-in without parameters).
    fn checkpoint(&self) -> Option<(String, String)>;
}

impl<T: BearingElement + ?Sized> BearingExt for T {
    fn ndof(&self) -> usize {
        self.input_len()
    }
    fn force(&self, out: &mut [f64]) {
        out.copy_from_slice(self.resisting_force());
    }
    fn tangent_into(&self, out: &mut [f64]) {
        out.copy_from_slice(self.tangent());
    }
    fn past_critical(&self) -> bool {
        self.report().past_critical
    }
    fn limits(&self) -> Limits {
        self.report().limits
    }
    fn checkpoint(&self) -> Option<(String, String)> {
        let record: serde_json::Map<String, serde_json::Value> = self
            .committed_record()
            .into_iter()
            .enumerate()
            .map(|(i, v)| {
                let name = self.record_name(i).unwrap_or_else(|| format!("#{i}"));
                (name, serde_json::Value::from(v))
            })
            .collect();
        let params = self.params()?.to_toml_string();
        Some((serde_json::to_string(&record).ok()?, params))
    }
}

/// Height of the element between its nodes: the bearing's column height `H`, so that
/// the model's own end moments equilibrate the element (`docs/theory.md` §8).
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
    force: Vec<f64>,
    report: StepReport,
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
            force: vec![0.0; ndof],
            report: StepReport::default(),
        }
    }

    /// Axial force `P` (compression positive) at displacements `u`.
    fn axial(&self, u: &[f64]) -> f64 {
        let axial: f64 = (0..self.ndof).map(|j| self.b[j * self.nb] * u[j]).sum();
        -self.kb[0] * axial
    }

    /// `K·u`.
    fn update_force(&mut self) {
        let n = self.ndof;
        for i in 0..n {
            self.force[i] = (0..n).map(|j| self.k[i + j * n] * self.trial[j]).sum();
        }
    }
}

const LINEAR_NAMES_2D: [&str; 6] = ["ux_I", "uy_I", "rz_I", "ux_J", "uy_J", "rz_J"];
const LINEAR_NAMES_3D: [&str; 12] = [
    "ux_I", "uy_I", "uz_I", "rx_I", "ry_I", "rz_I", "ux_J", "uy_J", "uz_J", "rx_J", "ry_J", "rz_J",
];

impl BearingElement for LinearBearing {
    fn kind(&self) -> &'static str {
        "linear stand-in"
    }
    fn input_len(&self) -> usize {
        self.ndof
    }
    fn force_len(&self) -> usize {
        self.ndof
    }
    fn input_names(&self) -> &'static [&'static str] {
        if self.ndof == 6 {
            &LINEAR_NAMES_2D
        } else {
            &LINEAR_NAMES_3D
        }
    }
    /// A linear spring has no rate or heating: time does not enter it.
    fn set_time_increment(&mut self, _dt: f64) {}
    fn set_trial(&mut self, ug: &[f64]) -> Result<&StepReport, ElementError> {
        if ug.len() != self.ndof {
            return Err(ElementError::Length {
                field: "input",
                len: ug.len(),
                expected: self.ndof,
                kind: "linear stand-in",
            });
        }
        if let Some(v) = ug.iter().find(|v| !v.is_finite()) {
            return Err(StepError::NonFinite {
                field: "nodal displacement",
                value: *v,
            }
            .into());
        }
        self.trial.copy_from_slice(ug);
        self.update_force();
        Ok(&self.report)
    }
    fn resisting_force(&self) -> &[f64] {
        &self.force
    }
    fn tangent(&self) -> &[f64] {
        &self.k
    }
    fn initial_tangent(&self) -> &[f64] {
        &self.k
    }
    fn commit(&mut self) -> Result<(), ElementError> {
        self.committed.clone_from(&self.trial);
        Ok(())
    }
    fn revert_to_last_commit(&mut self) {
        self.trial.clone_from(&self.committed);
        self.update_force();
    }
    fn revert_to_start(&mut self) {
        self.trial.fill(0.0);
        self.committed.fill(0.0);
        self.update_force();
    }
    fn status(&self) -> Option<&ElementError> {
        None
    }
    fn report(&self) -> &StepReport {
        &self.report
    }
    fn axial_force(&self) -> f64 {
        self.axial(&self.trial)
    }
    fn record_len(&self) -> usize {
        self.ndof
    }
    fn record_name(&self, i: usize) -> Option<String> {
        self.input_names().get(i).map(|n| n.to_string())
    }
    fn record_index(&self, name: &str) -> Option<usize> {
        self.input_names().iter().position(|n| *n == name)
    }
    fn committed_record(&self) -> Vec<f64> {
        self.committed.clone()
    }
    fn trial_record(&self) -> Vec<f64> {
        self.trial.clone()
    }
    fn restart(&mut self, record: &[f64]) -> Result<(), ElementError> {
        self.set_trial(record)?;
        self.commit()
    }
    fn response(&self, r: Response, out: &mut Vec<f64>) -> Result<(), ElementError> {
        out.clear();
        match r {
            Response::Force => out.extend_from_slice(&self.force),
            Response::Tangent => out.extend_from_slice(&self.k),
            Response::AxialForce => out.push(self.axial_force()),
            _ => {
                return Err(ElementError::ResponseUnavailable {
                    response: r.name(),
                    kind: "linear stand-in",
                });
            }
        }
        Ok(())
    }
    fn params(&self) -> Option<&Arc<BearingParams>> {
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
