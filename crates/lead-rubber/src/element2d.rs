//! Two-node 2-D bearing element (MODEL.md §5): 6 nodal DOFs `(ux, uy, rz)` per node in
//! global coordinates, OpenSees bearing conventions.
//!
//! * Local x (axial) from node I (bottom plate) to node J (top plate), or along the
//!   `orientation` vector (required when the nodes coincide); local y is x turned +90°.
//!   The axes are fixed in the undeformed configuration.
//! * Basic deformations: axial `u_xJ − u_xI` (so `w = −axial`), shear
//!   `u = u_yJ − u_yI − sD·L·θ_I − (1−sD)·L·θ_J`, rotation `θ_J − θ_I`.
//! * Basic forces: axial `N = −P` (tension positive), shear `F`, moment `k_rot·(θ_J − θ_I)`
//!   of an elastic rotational spring (default `kθ = π² Eb I/Tr`).
//! * End moments from the model's own equilibrium in the deformed configuration: the
//!   total `M = F·(L − w) + P·Δu_y` (`Δu_y = u_yJ − u_yI`), split `sD : (1−sD)` between I and
//!   J. With the nodes at the plates (`L = H`) and no nodal rotation this is exactly
//!   `M2 = F(h'−v) + P·u`, i.e. `M2/2` at each end for `sD = ½`: the geometric
//!   nonlinearity lives inside the element and no P-Δ term is added on top. The nodal
//!   force vector is self-equilibrated in the deformed configuration for any `L`,
//!   including `L = 0` (zero-length element; the column keeps its height `H` internally).
//! * Stiffness: the exact derivative of that force vector, built from the condensed
//!   2×2 tangent.

use std::sync::Arc;

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::element::LeadRubberElement;
use crate::error::{ElementError, StepError};
use crate::kernel::{State, Tangent};
use crate::params::BearingParams;

/// 6-vector of nodal quantities `(ux_I, uy_I, rz_I, ux_J, uy_J, rz_J)`.
pub type Vector6 = SVector<f64, 6>;
/// 6×6 nodal matrix.
pub type Matrix6 = SMatrix<f64, 6, 6>;

/// Configuration of a two-node element (beyond the bearing parameters).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Element2dConfig {
    /// Shear distance ratio `sD` from node I, in `[0, 1]` (OpenSees `-shearDist`, 0.5).
    #[serde(default = "half")]
    pub shear_distance: f64,
    /// Stiffness of the elastic rotational spring (kN·mm/rad); `None` = `kθ`.
    #[serde(default)]
    pub rotational_stiffness: Option<f64>,
    /// Local x axis in global coordinates; `None` = from node I to node J.
    #[serde(default)]
    pub orientation: Option<[f64; 2]>,
}

fn half() -> f64 {
    0.5
}

impl Default for Element2dConfig {
    fn default() -> Self {
        Element2dConfig {
            shear_distance: 0.5,
            rotational_stiffness: None,
            orientation: None,
        }
    }
}

/// The two-node element: basic-level [`LeadRubberElement`] plus kinematics.
#[derive(Debug, Clone)]
pub struct Element2d {
    basic: LeadRubberElement,
    shear_distance: f64,
    rotational_stiffness: f64,
    length: f64,
    /// Direction cosines of local x.
    cos: f64,
    sin: f64,
    trial_local: Vector6,
    trial_force: Vector6,
    trial_stiffness: Matrix6,
    committed: (Vector6, Vector6, Matrix6),
    start: (Vector6, Vector6, Matrix6),
}

impl Element2d {
    /// An element between nodes at `xi` and `xj` (global coordinates, mm).
    pub fn new(
        params: Arc<BearingParams>,
        xi: [f64; 2],
        xj: [f64; 2],
        cfg: Element2dConfig,
    ) -> Result<Self, ElementError> {
        let bad = |field: &'static str, value: String, limit: &'static str| {
            Err(ElementError::Config {
                field,
                value,
                limit,
            })
        };
        let sd = cfg.shear_distance;
        if !(sd.is_finite() && (0.0..=1.0).contains(&sd)) {
            return bad("shear_distance", sd.to_string(), "must be in [0, 1]");
        }
        let k_rot = cfg
            .rotational_stiffness
            .unwrap_or(params.derived().rotational_stiffness);
        if !(k_rot.is_finite() && k_rot >= 0.0) {
            return bad(
                "rotational_stiffness",
                k_rot.to_string(),
                "must be finite and >= 0",
            );
        }
        if !xi.iter().chain(&xj).all(|v| v.is_finite()) {
            return bad(
                "nodes",
                format!("{xi:?} {xj:?}"),
                "coordinates must be finite",
            );
        }
        let dx = [xj[0] - xi[0], xj[1] - xi[1]];
        let dist = dx[0].hypot(dx[1]);
        let (cos, sin, length) = match cfg.orientation {
            Some(o) => {
                let n = o[0].hypot(o[1]);
                if !(n.is_finite() && n > 0.0) {
                    return bad(
                        "orientation",
                        format!("{o:?}"),
                        "must be a finite non-zero vector",
                    );
                }
                let (c, s) = (o[0] / n, o[1] / n);
                let along = dx[0] * c + dx[1] * s;
                let across = -dx[0] * s + dx[1] * c;
                if across.abs() > 1e-9 * dist.max(1.0) || along < 0.0 {
                    return bad(
                        "orientation",
                        format!("{o:?}"),
                        "must point from node I to node J when the nodes are apart",
                    );
                }
                (c, s, along)
            }
            None => {
                if dist <= 1e-12 * (1.0 + xi[0].abs().max(xi[1].abs())) {
                    return bad(
                        "orientation",
                        "none".into(),
                        "is required when the nodes coincide (zero-length element)",
                    );
                }
                (dx[0] / dist, dx[1] / dist, dist)
            }
        };
        let basic = LeadRubberElement::new(params);
        let mut el = Element2d {
            basic,
            shear_distance: sd,
            rotational_stiffness: k_rot,
            length,
            cos,
            sin,
            trial_local: Vector6::zeros(),
            trial_force: Vector6::zeros(),
            trial_stiffness: Matrix6::zeros(),
            committed: (Vector6::zeros(), Vector6::zeros(), Matrix6::zeros()),
            start: (Vector6::zeros(), Vector6::zeros(), Matrix6::zeros()),
        };
        let t = *el.basic.tangent();
        let (f, k) = el.local_response(&Vector6::zeros(), &t);
        el.trial_force = f;
        el.trial_stiffness = k;
        el.start = (Vector6::zeros(), f, k);
        el.committed = el.start;
        Ok(el)
    }

    /// Element length `L` between the nodes along local x (0 for a zero-length element).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The basic-level element.
    pub fn basic(&self) -> &LeadRubberElement {
        &self.basic
    }

    fn to_local(&self, g: &Vector6) -> Vector6 {
        let (c, s) = (self.cos, self.sin);
        Vector6::from([
            c * g[0] + s * g[1],
            -s * g[0] + c * g[1],
            g[2],
            c * g[3] + s * g[4],
            -s * g[3] + c * g[4],
            g[5],
        ])
    }

    fn transformation(&self) -> Matrix6 {
        let (c, s) = (self.cos, self.sin);
        let mut t = Matrix6::zeros();
        for b in [0, 3] {
            t[(b, b)] = c;
            t[(b, b + 1)] = s;
            t[(b + 1, b)] = -s;
            t[(b + 1, b + 1)] = c;
            t[(b + 2, b + 2)] = 1.0;
        }
        t
    }

    /// Basic deformations `(axial, shear, rotation)` of local displacements.
    fn basic_of(&self, ul: &Vector6) -> [f64; 3] {
        let (l, sd) = (self.length, self.shear_distance);
        [
            ul[3] - ul[0],
            ul[4] - ul[1] - sd * l * ul[2] - (1.0 - sd) * l * ul[5],
            ul[5] - ul[2],
        ]
    }

    /// Local force vector and its exact derivative for local displacements `ul`, given
    /// the basic response already solved at those displacements.
    fn local_response(&self, ul: &Vector6, t: &Tangent) -> (Vector6, Matrix6) {
        let (l, sd, kr) = (self.length, self.shear_distance, self.rotational_stiffness);
        let fr = self.basic.forces();
        let (f, p) = (fr.shear, fr.axial);
        let b = self.basic_of(ul);
        let w = -b[0];
        let duy = ul[4] - ul[1];
        let q2 = kr * b[2];
        let m = f * (l - w) + p * duy;
        let force = Vector6::from([p, -f, -sd * m - q2, -p, f, -(1.0 - sd) * m + q2]);
        // Gradients with respect to the local displacements.
        let du = Vector6::from([0.0, -1.0, -sd * l, 0.0, 1.0, -(1.0 - sd) * l]);
        let dw = Vector6::from([1.0, 0.0, 0.0, -1.0, 0.0, 0.0]);
        let dduy = Vector6::from([0.0, -1.0, 0.0, 0.0, 1.0, 0.0]);
        let drot = Vector6::from([0.0, 0.0, -1.0, 0.0, 0.0, 1.0]);
        let k = &t.k;
        let df = du * k[(0, 0)] + dw * k[(0, 1)];
        let dp = du * k[(1, 0)] + dw * k[(1, 1)];
        let dm = df * (l - w) - dw * f + dp * duy + dduy * p;
        let mut km = Matrix6::zeros();
        km.set_row(0, &dp.transpose());
        km.set_row(1, &(-df).transpose());
        km.set_row(2, &(-dm * sd - drot * kr).transpose());
        km.set_row(3, &(-dp).transpose());
        km.set_row(4, &df.transpose());
        km.set_row(5, &(-dm * (1.0 - sd) + drot * kr).transpose());
        (force, km)
    }

    /// Solves the trial for global nodal displacements `ug`. On error the committed
    /// state and the previous trial are kept.
    pub fn set_trial_displacements(&mut self, ug: &[f64; 6]) -> Result<(), StepError> {
        let g = Vector6::from(*ug);
        if let Some(v) = g.iter().find(|v| !v.is_finite()) {
            return Err(StepError::NonFinite {
                field: "nodal displacement",
                value: *v,
            });
        }
        let ul = self.to_local(&g);
        let b = self.basic_of(&ul);
        let step = *self.basic.set_trial(b[1], -b[0])?;
        let t = step
            .tangent
            .expect("basic trials carry a consistent tangent");
        let (fl, kl) = self.local_response(&ul, &t);
        self.trial_local = ul;
        self.trial_force = fl;
        self.trial_stiffness = kl;
        Ok(())
    }

    /// Resisting force in global coordinates.
    pub fn resisting_force(&self) -> Vector6 {
        self.transformation().transpose() * self.trial_force
    }

    /// Consistent tangent stiffness in global coordinates.
    pub fn tangent(&self) -> Matrix6 {
        let t = self.transformation();
        t.transpose() * self.trial_stiffness * t
    }

    /// Initial (elastic) stiffness in global coordinates.
    pub fn initial_tangent(&self) -> Matrix6 {
        let t = self.transformation();
        t.transpose() * self.start.2 * t
    }

    /// Basic deformations `(axial, shear, rotation)` of the trial.
    pub fn basic_deformations(&self) -> [f64; 3] {
        self.basic_of(&self.trial_local)
    }

    /// Basic forces `(N = −P, F, M_rot)` of the trial.
    pub fn basic_forces(&self) -> [f64; 3] {
        let f = self.basic.forces();
        [
            -f.axial,
            f.shear,
            self.rotational_stiffness * self.basic_deformations()[2],
        ]
    }

    /// Local force vector of the trial.
    pub fn local_force(&self) -> Vector6 {
        self.trial_force
    }

    /// Commits the trial.
    pub fn commit(&mut self) {
        self.basic.commit();
        self.committed = (self.trial_local, self.trial_force, self.trial_stiffness);
    }

    /// Back to the last commit.
    pub fn revert_to_last_commit(&mut self) {
        self.basic.revert_to_last_commit();
        (self.trial_local, self.trial_force, self.trial_stiffness) = self.committed;
    }

    /// Back to the virgin state.
    pub fn revert_to_start(&mut self) {
        self.basic.revert_to_start();
        self.committed = self.start;
        (self.trial_local, self.trial_force, self.trial_stiffness) = self.start;
    }

    /// Committed state of the bearing (checkpoint record).
    pub fn committed_state(&self) -> &State {
        self.basic.committed()
    }
}
