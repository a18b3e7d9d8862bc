//! Two-node 2-D bearing element (`docs/theory.md` §8): 6 nodal DOFs `(ux, uy, rz)` per node in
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

use super::{Element, Kinematics};
use crate::error::{
    ElementError, check_finite, check_nodes, check_shear_distance_and_spring, config_error,
};
use crate::kernel::{Bearing2d, Forces2d, Input2d, State, Tangent2d};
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
    #[serde(default = "super::frame3d::half")]
    pub shear_distance: f64,
    /// Stiffness of the elastic rotational spring (kN·mm/rad); `None` = `kθ`.
    #[serde(default)]
    pub rotational_stiffness: Option<f64>,
    /// Local x axis in global coordinates; `None` = from node I to node J.
    #[serde(default)]
    pub orientation: Option<[f64; 2]>,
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
/// vector with its exact derivative given a solved basic step. [`Element2d`] is this over
/// the kernel; hosts that keep the bearing state themselves (the C kernel) run it with
/// [`super::integrate_element`].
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
        let der = params.derived();
        check_nodes(der.geometry.outer_diameter.max(der.height), &xi, &xj)?;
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
}

/// Names of the nodal displacements, node I then node J (mm, rad).
const NODAL_NAMES: [&str; 6] = ["ux_I", "uy_I", "rz_I", "ux_J", "uy_J", "rz_J"];

impl Kinematics for Kinematics2d {
    type Geometry = Bearing2d;
    type Input = Vector6;
    type Local = Vector6;
    type Force = Vector6;
    type Stiffness = Matrix6;
    const KIND: &'static str = "2-D";
    const INPUT_NAMES: &'static [&'static str] = &NODAL_NAMES;
    const STORED_INPUT_NAMES: &'static [&'static str] = &NODAL_NAMES;

    fn basic_input(&self, ug: &Vector6, dt: f64) -> (Vector6, Input2d) {
        let ul = self.local_of(ug);
        let b = self.basic_of(&ul);
        (ul, Input2d::new(b[1], -b[0]).with_dt(dt))
    }
    fn input_of_state<S: AsRef<[f64]>>(_: &State<Bearing2d, S>) -> Option<Vector6> {
        None
    }
    fn force(&self, ul: &Vector6, f: &Forces2d) -> Vector6 {
        self.global_force(&self.local_force(ul, f.shear, f.axial))
    }
    fn force_and_stiffness(&self, ul: &Vector6, f: &Forces2d, t: &Tangent2d) -> (Vector6, Matrix6) {
        let (fl, kl) = self.local_response(ul, f.shear, f.axial, &t.k);
        (self.global_force(&fl), self.global_stiffness(&kl))
    }
    fn write_basic_forces(&self, ul: &Vector6, f: &Forces2d, out: &mut Vec<f64>) {
        out.extend([
            -f.axial,
            f.shear,
            self.rotational_stiffness * self.basic_of(ul)[2],
        ]);
    }
    fn write_basic_deformations(&self, _: &Vector6, ul: &Vector6, out: &mut Vec<f64>) {
        out.extend(self.basic_of(ul));
    }
    fn write_local_force(&self, ul: &Vector6, f: &Forces2d, out: &mut Vec<f64>) -> bool {
        out.extend_from_slice(self.local_force(ul, f.shear, f.axial).as_slice());
        true
    }
}

/// The two-node 2-D element: [`Kinematics2d`] over the 2-D bearing.
pub type Element2d = Element<Kinematics2d>;

impl Element<Kinematics2d> {
    /// An element between nodes at `xi` and `xj` (global coordinates, mm).
    pub fn new(
        params: Arc<BearingParams>,
        xi: [f64; 2],
        xj: [f64; 2],
        cfg: Element2dConfig,
    ) -> Result<Self, ElementError> {
        let kin = Kinematics2d::new(&params, xi, xj, &cfg)?;
        Self::with_kinematics(params, kin)
    }

    /// Restarts from a committed bearing record and the committed global nodal
    /// displacements `ug` it was solved for (see [`Element::restarted`]).
    pub fn from_committed(
        params: Arc<BearingParams>,
        xi: [f64; 2],
        xj: [f64; 2],
        cfg: Element2dConfig,
        state: State<Bearing2d>,
        ug: &Vector6,
    ) -> Result<Self, ElementError> {
        let kin = Kinematics2d::new(&params, xi, xj, &cfg)?;
        Self::restarted(params, kin, state, ug)
    }
}
