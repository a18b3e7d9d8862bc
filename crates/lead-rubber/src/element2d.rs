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
use crate::error::{
    ElementError, StepError, check_finite, check_shear_distance_and_spring, config_error,
};
use crate::kernel::State;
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

/// The stateless kinematics of the two-node element (module docs): validated geometry,
/// the map from nodal displacements to the basic deformations, and the nodal force
/// vector with its exact derivative given a solved basic step. [`Element2d`] is this plus
/// a [`LeadRubberElement`]; hosts that keep the bearing state themselves (the C kernel)
/// use it directly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics2d {
    shear_distance: f64,
    rotational_stiffness: f64,
    length: f64,
    /// Direction cosines of local x.
    cos: f64,
    sin: f64,
}

impl Kinematics2d {
    /// Validates the geometry of an element between nodes at `xi` and `xj` (global
    /// coordinates, mm).
    pub fn new(
        params: &BearingParams,
        xi: [f64; 2],
        xj: [f64; 2],
        cfg: &Element2dConfig,
    ) -> Result<Self, ElementError> {
        let sd = cfg.shear_distance;
        let k_rot = check_shear_distance_and_spring(
            sd,
            cfg.rotational_stiffness,
            "rotational_stiffness",
            params.derived().rotational_stiffness,
        )?;
        check_finite("node_i", &xi)?;
        check_finite("node_j", &xj)?;
        let dx = [xj[0] - xi[0], xj[1] - xi[1]];
        let dist = dx[0].hypot(dx[1]);
        let (cos, sin, length) = match cfg.orientation {
            Some(o) => {
                check_finite("orientation", &o)?;
                let n = o[0].hypot(o[1]);
                if n <= 0.0 {
                    return config_error(
                        "orientation",
                        format!("{o:?}"),
                        "must be a non-zero vector",
                    );
                }
                let (c, s) = (o[0] / n, o[1] / n);
                let along = dx[0] * c + dx[1] * s;
                let across = -dx[0] * s + dx[1] * c;
                if across.abs() > 1e-9 * dist.max(1.0) || along < 0.0 {
                    return config_error(
                        "orientation",
                        format!("{o:?}"),
                        "must point from node I to node J when the nodes are apart",
                    );
                }
                (c, s, along)
            }
            None => {
                if dist <= 1e-12 * (1.0 + xi[0].abs().max(xi[1].abs())) {
                    return config_error(
                        "orientation",
                        "none".into(),
                        "is required when the nodes coincide (zero-length element)",
                    );
                }
                (dx[0] / dist, dx[1] / dist, dist)
            }
        };
        Ok(Kinematics2d {
            shear_distance: sd,
            rotational_stiffness: k_rot,
            length,
            cos,
            sin,
        })
    }

    /// Element length `L` along local x (0 for a zero-length element).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Shear distance ratio `sD`.
    pub fn shear_distance(&self) -> f64 {
        self.shear_distance
    }

    /// Stiffness of the elastic rotational spring.
    pub fn rotational_stiffness(&self) -> f64 {
        self.rotational_stiffness
    }

    /// Direction cosines `(cos, sin)` of local x.
    pub fn direction(&self) -> (f64, f64) {
        (self.cos, self.sin)
    }

    /// Local displacements of global ones (each node rotated by the local axes).
    pub fn local_of(&self, g: &Vector6) -> Vector6 {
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

    /// Global vector of a local one (the transpose rotation, node by node).
    pub fn global_force(&self, fl: &Vector6) -> Vector6 {
        let (c, s) = (self.cos, self.sin);
        Vector6::from([
            c * fl[0] - s * fl[1],
            s * fl[0] + c * fl[1],
            fl[2],
            c * fl[3] - s * fl[4],
            s * fl[3] + c * fl[4],
            fl[5],
        ])
    }

    /// Global stiffness `Tᵀ·K_l·T`, computed block by block (`T` is block diagonal).
    pub fn global_stiffness(&self, kl: &Matrix6) -> Matrix6 {
        let (c, s) = (self.cos, self.sin);
        let r = nalgebra::Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
        let rt = r.transpose();
        let mut kg = Matrix6::zeros();
        for a in [0, 3] {
            for b in [0, 3] {
                let blk = rt * kl.fixed_view::<3, 3>(a, b) * r;
                kg.fixed_view_mut::<3, 3>(a, b).copy_from(&blk);
            }
        }
        kg
    }

    /// Basic deformations `(axial, shear, rotation)` of local displacements.
    pub fn basic_of(&self, ul: &Vector6) -> [f64; 3] {
        let (l, sd) = (self.length, self.shear_distance);
        [
            ul[3] - ul[0],
            ul[4] - ul[1] - sd * l * ul[2] - (1.0 - sd) * l * ul[5],
            ul[5] - ul[2],
        ]
    }

    /// The basic trial input `(u, w)` of global displacements, with the local ones.
    pub fn trial_input(&self, ug: &[f64; 6]) -> (Vector6, f64, f64) {
        let ul = self.local_of(&Vector6::from(*ug));
        let b = self.basic_of(&ul);
        (ul, b[1], -b[0])
    }

    /// Local force vector for local displacements `ul` and basic forces `(F, P)`.
    pub fn local_force(&self, ul: &Vector6, f: f64, p: f64) -> Vector6 {
        let (l, sd, kr) = (self.length, self.shear_distance, self.rotational_stiffness);
        let b = self.basic_of(ul);
        let w = -b[0];
        let duy = ul[4] - ul[1];
        let q2 = kr * b[2];
        let m = f * (l - w) + p * duy;
        Vector6::from([p, -f, -sd * m - q2, -p, f, -(1.0 - sd) * m + q2])
    }

    /// Local force vector and its exact derivative, given the basic forces `(F, P)` and
    /// their 2×2 tangent `k` with respect to `(u, w)`.
    pub fn local_response(
        &self,
        ul: &Vector6,
        f: f64,
        p: f64,
        k: &nalgebra::Matrix2<f64>,
    ) -> (Vector6, Matrix6) {
        let (l, sd, kr) = (self.length, self.shear_distance, self.rotational_stiffness);
        let force = self.local_force(ul, f, p);
        let b = self.basic_of(ul);
        let w = -b[0];
        let duy = ul[4] - ul[1];
        // Gradients with respect to the local displacements.
        let du = Vector6::from([0.0, -1.0, -sd * l, 0.0, 1.0, -(1.0 - sd) * l]);
        let dw = Vector6::from([1.0, 0.0, 0.0, -1.0, 0.0, 0.0]);
        let dduy = Vector6::from([0.0, -1.0, 0.0, 0.0, 1.0, 0.0]);
        let drot = Vector6::from([0.0, 0.0, -1.0, 0.0, 0.0, 1.0]);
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

    /// The initial (elastic) global stiffness: virgin state, zero displacements.
    pub fn initial_stiffness(&self, p: &BearingParams) -> Matrix6 {
        let (_, k) = self.local_response(&Vector6::zeros(), 0.0, 0.0, &p.initial_tangent().k);
        self.global_stiffness(&k)
    }
}

/// The two-node element: [`Kinematics2d`] over a basic-level [`LeadRubberElement`].
#[derive(Debug, Clone)]
pub struct Element2d {
    basic: LeadRubberElement,
    kin: Kinematics2d,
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
        let kin = Kinematics2d::new(&params, xi, xj, &cfg)?;
        let basic = LeadRubberElement::new(params);
        let t = *basic.tangent();
        let (f, k) = kin.local_response(&Vector6::zeros(), 0.0, 0.0, &t.k);
        let start = (Vector6::zeros(), f, k);
        Ok(Element2d {
            basic,
            kin,
            trial_local: Vector6::zeros(),
            trial_force: f,
            trial_stiffness: k,
            committed: start,
            start,
        })
    }

    /// Restarts from a committed bearing record (checkpoint) and the committed global
    /// nodal displacements `ug` (which fix the end rotations and the chord of the force
    /// vector). The bearing record must be the one solved at the basic deformation of
    /// `ug`.
    pub fn from_committed(
        params: Arc<BearingParams>,
        xi: [f64; 2],
        xj: [f64; 2],
        cfg: Element2dConfig,
        state: State,
        ug: &[f64; 6],
    ) -> Result<Self, ElementError> {
        let mut el = Self::new(params.clone(), xi, xj, cfg)?;
        el.basic = LeadRubberElement::from_committed(params, state)?;
        let (ul, u, w) = el.kin.trial_input(ug);
        let scale = 1e-9 * (1.0 + u.abs() + w.abs());
        if (u - state.u).abs() > scale || (w - state.w).abs() > scale {
            return config_error(
                "ug",
                format!("{ug:?}"),
                "must have the basic deformation of the committed bearing state",
            );
        }
        let step = el.basic.trial();
        let t = step
            .tangent
            .expect("basic steps carry a consistent tangent");
        let (f, k) = el
            .kin
            .local_response(&ul, step.forces.shear, step.forces.axial, &t.k);
        el.committed = (ul, f, k);
        (el.trial_local, el.trial_force, el.trial_stiffness) = el.committed;
        Ok(el)
    }

    /// The kinematics.
    pub fn kinematics(&self) -> &Kinematics2d {
        &self.kin
    }

    /// Element length `L` between the nodes along local x (0 for a zero-length element).
    pub fn length(&self) -> f64 {
        self.kin.length
    }

    /// The basic-level element.
    pub fn basic(&self) -> &LeadRubberElement {
        &self.basic
    }

    /// Solves the trial for global nodal displacements `ug`. On error the committed
    /// state and the previous trial are kept.
    pub fn set_trial_displacements(&mut self, ug: &[f64; 6]) -> Result<(), StepError> {
        if let Some(v) = ug.iter().find(|v| !v.is_finite()) {
            return Err(StepError::NonFinite {
                field: "nodal displacement",
                value: *v,
            });
        }
        let (ul, u, w) = self.kin.trial_input(ug);
        let step = *self.basic.set_trial(u, w)?;
        let t = step
            .tangent
            .expect("basic trials carry a consistent tangent");
        let (fl, kl) = self
            .kin
            .local_response(&ul, step.forces.shear, step.forces.axial, &t.k);
        self.trial_local = ul;
        self.trial_force = fl;
        self.trial_stiffness = kl;
        Ok(())
    }

    /// Resisting force in global coordinates.
    pub fn resisting_force(&self) -> Vector6 {
        self.kin.global_force(&self.trial_force)
    }

    /// Consistent tangent stiffness in global coordinates.
    pub fn tangent(&self) -> Matrix6 {
        self.kin.global_stiffness(&self.trial_stiffness)
    }

    /// Initial (elastic) stiffness in global coordinates.
    pub fn initial_tangent(&self) -> Matrix6 {
        self.kin.global_stiffness(&self.start.2)
    }

    /// Basic deformations `(axial, shear, rotation)` of the trial.
    pub fn basic_deformations(&self) -> [f64; 3] {
        self.kin.basic_of(&self.trial_local)
    }

    /// Basic forces `(N = −P, F, M_rot)` of the trial.
    pub fn basic_forces(&self) -> [f64; 3] {
        let f = self.basic.forces();
        [
            -f.axial,
            f.shear,
            self.kin.rotational_stiffness * self.basic_deformations()[2],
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

    /// Committed local nodal displacements.
    pub fn committed_local_displacements(&self) -> &Vector6 {
        &self.committed.0
    }
}
