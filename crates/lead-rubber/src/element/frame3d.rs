//! Two-node 3-D bearing element: 12 nodal DOFs `(ux, uy, uz, rx, ry, rz)` per node in
//! global coordinates, OpenSees bearing conventions, with the 3-D mechanistic bearing
//! of [`crate::equations::bearing3d`] in both shear directions (`docs/theory.md` §9).
//!
//! * Local x (axial) from node I (bottom plate) to node J (top plate), or `orientation`
//!   (required for coincident nodes); local y from `local_y` projected normal to x
//!   (default: global Y, or global X when x is along Y); z = x × y. Axes fixed in the
//!   undeformed configuration.
//! * Basic deformations: axial `u_xJ − u_xI` (`w = −axial`), shear
//!   `u_y = Δu_y − sD·L·θ_zI − (1−sD)·L·θ_zJ`, `u_z = Δu_z + sD·L·θ_yI + (1−sD)·L·θ_yJ`,
//!   torsion `θ_xJ − θ_xI`, rotations `θ_yJ − θ_yI`, `θ_zJ − θ_zI`.
//! * Nodal moments from equilibrium in the deformed configuration: the moment of the top
//!   forces `(−P, F_y, F_z)` about node I with the chord `(L − w, Δu_y, Δu_z)`, split
//!   `sD : (1−sD)` between I and J (its torsion part included), plus elastic torsion and
//!   bending springs on the relative rotations. The nodal force vector is exactly
//!   self-equilibrated; for motion in a vertical plane it is the 2-D element's.
//! * Stiffness: the exact derivative of that force vector from the condensed 3×3 tangent.

use std::sync::Arc;

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::{Element, Kinematics};
use crate::error::{
    ElementError, check_finite, check_nodes, check_shear_distance_and_spring, check_spring,
    config_error,
};

/// `v` divided by its largest absolute component (unchanged if zero), so that its norm
/// cannot overflow or underflow (a direction given as `[1e200, 0, 0]` or `[1e-310, 0, 0]`).
fn rescaled(v: Vector3<f64>) -> Vector3<f64> {
    let m = v.amax();
    if m > 0.0 { v / m } else { v }
}
use crate::kernel::{Bearing3d, Forces3d, Input3d, State, Tangent3d};
use crate::params::BearingParams;

/// 12-vector of nodal quantities.
pub type Vector12 = SVector<f64, 12>;
/// 12×12 nodal matrix.
pub type Matrix12 = SMatrix<f64, 12, 12>;

/// Configuration of a 3-D two-node element.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Element3dConfig {
    /// Shear distance ratio `sD` from node I, in `[0, 1]`.
    #[serde(default = "half")]
    pub shear_distance: f64,
    /// Local x axis in global coordinates; `None` = from node I to node J.
    #[serde(default)]
    pub orientation: Option<[f64; 3]>,
    /// Vector in the local x–y plane; `None` = global Y (global X if x is along Y).
    #[serde(default)]
    pub local_y: Option<[f64; 3]>,
    /// Bending springs on the relative end rotations (kN·mm/rad); `None` = `kθ`.
    #[serde(default)]
    pub rotational_stiffness: Option<f64>,
    /// Torsion spring (kN·mm/rad); `None` = `G0·J/Tr` of the annulus.
    #[serde(default)]
    pub torsional_stiffness: Option<f64>,
}

/// Default shear distance ratio `sD` (OpenSees `-shearDist`).
pub(super) fn half() -> f64 {
    0.5
}

impl Default for Element3dConfig {
    fn default() -> Self {
        Element3dConfig {
            shear_distance: 0.5,
            orientation: None,
            local_y: None,
            rotational_stiffness: None,
            torsional_stiffness: None,
        }
    }
}

/// The stateless kinematics of the 3-D two-node element (module docs): validated local
/// axes, the map to the basic deformations, and the nodal force vector with its exact
/// derivative for a solved basic step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics3d {
    shear_distance: f64,
    k_rot: f64,
    k_tor: f64,
    length: f64,
    /// Rows: local x, y, z in global coordinates.
    axes: Matrix3<f64>,
}

impl Kinematics3d {
    /// Validates the geometry of an element between nodes at `xi` and `xj` (global
    /// coordinates, mm).
    pub fn new(
        params: &BearingParams,
        xi: [f64; 3],
        xj: [f64; 3],
        cfg: &Element3dConfig,
    ) -> Result<Self, ElementError> {
        let sd = cfg.shear_distance;
        let der = params.derived();
        let k_rot = check_shear_distance_and_spring(
            sd,
            cfg.rotational_stiffness,
            "rotational_stiffness",
            der.rotational_stiffness,
        )?;
        let g = der.geometry;
        let polar =
            std::f64::consts::PI * (g.outer_diameter.powi(4) - g.inner_diameter.powi(4)) / 32.0;
        let k_tor_default = params.spec().rubber.shear_modulus * polar / der.rubber_thickness;
        let k_tor = check_spring(
            "torsional_stiffness",
            cfg.torsional_stiffness.unwrap_or(k_tor_default),
            k_tor_default,
        )?;
        check_nodes(g.outer_diameter.max(der.height), &xi, &xj)?;
        let d = Vector3::from(xj) - Vector3::from(xi);
        let dist = d.norm();
        let ex = match cfg.orientation {
            Some(o) => {
                check_finite("orientation", &o)?;
                let o = rescaled(Vector3::from(o));
                let n = o.norm();
                if n <= 0.0 {
                    return config_error(
                        "orientation",
                        format!("{o:?}"),
                        "must be a non-zero vector",
                    );
                }
                let ex = o / n;
                if (d - ex * d.dot(&ex)).norm() > 1e-9 * dist.max(1.0) || d.dot(&ex) < 0.0 {
                    return config_error(
                        "orientation",
                        format!("{:?}", cfg.orientation.unwrap_or_default()),
                        "must point from node I to node J when the nodes are apart",
                    );
                }
                ex
            }
            None => {
                let scale = 1.0 + xi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if dist <= 1e-12 * scale {
                    return config_error(
                        "orientation",
                        "none".into(),
                        "is required when the nodes coincide (zero-length element)",
                    );
                }
                d / dist
            }
        };
        let yv = match cfg.local_y {
            Some(y) => {
                check_finite("local_y", &y)?;
                rescaled(Vector3::from(y))
            }
            None if ex.y.abs() > 0.99 => Vector3::x(),
            None => Vector3::y(),
        };
        let ey = yv - ex * yv.dot(&ex);
        if ey.norm() <= 1e-9 * yv.norm() || ey.norm() == 0.0 {
            return config_error(
                "local_y",
                format!("{:?}", cfg.local_y.unwrap_or_default()),
                "must not be parallel to local x",
            );
        }
        let ey = ey.normalize();
        let ez = ex.cross(&ey);
        Ok(Kinematics3d {
            shear_distance: sd,
            k_rot,
            k_tor,
            length: d.dot(&ex),
            axes: Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()]),
        })
    }

    /// Element length along local x (0 for a zero-length element).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Local axes (rows x, y, z in global coordinates).
    pub fn axes(&self) -> &Matrix3<f64> {
        &self.axes
    }

    /// Stiffnesses of the elastic `(torsion, bending)` springs.
    pub fn spring_stiffnesses(&self) -> (f64, f64) {
        (self.k_tor, self.k_rot)
    }

    /// Local displacements of global ones (`R·u` per node and rotation triple).
    pub fn local_of(&self, g: &Vector12) -> Vector12 {
        let mut l = Vector12::zeros();
        for b in 0..4 {
            let v = self.axes * g.fixed_rows::<3>(3 * b);
            l.fixed_rows_mut::<3>(3 * b).copy_from(&v);
        }
        l
    }

    /// Global vector of a local one (`Rᵀ` per triple).
    pub fn global_force(&self, fl: &Vector12) -> Vector12 {
        let rt = self.axes.transpose();
        let mut g = Vector12::zeros();
        for b in 0..4 {
            let v = rt * fl.fixed_rows::<3>(3 * b);
            g.fixed_rows_mut::<3>(3 * b).copy_from(&v);
        }
        g
    }

    /// Global stiffness `Tᵀ·K_l·T`, block by block (`T` is block diagonal with `R`).
    pub fn global_stiffness(&self, kl: &Matrix12) -> Matrix12 {
        let (r, rt) = (self.axes, self.axes.transpose());
        let mut kg = Matrix12::zeros();
        for a in 0..4 {
            for b in 0..4 {
                let blk = rt * kl.fixed_view::<3, 3>(3 * a, 3 * b) * r;
                kg.fixed_view_mut::<3, 3>(3 * a, 3 * b).copy_from(&blk);
            }
        }
        kg
    }

    /// Basic deformations `(axial, u_y, u_z, torsion, rot_y, rot_z)`.
    pub fn basic_of(&self, ul: &Vector12) -> [f64; 6] {
        let (l, sd) = (self.length, self.shear_distance);
        [
            ul[6] - ul[0],
            ul[7] - ul[1] - sd * l * ul[5] - (1.0 - sd) * l * ul[11],
            ul[8] - ul[2] + sd * l * ul[4] + (1.0 - sd) * l * ul[10],
            ul[9] - ul[3],
            ul[10] - ul[4],
            ul[11] - ul[5],
        ]
    }

    /// Local force vector (module docs) for local displacements `ul` and the basic
    /// forces of a solved step.
    pub fn local_force(&self, ul: &Vector12, forces: &Forces3d) -> Vector12 {
        let (l, sd) = (self.length, self.shear_distance);
        let [fy, fz] = forces.shear;
        let p = forces.axial;
        let b = self.basic_of(ul);
        let w = -b[0];
        let (dy, dz) = (ul[7] - ul[1], ul[8] - ul[2]);
        let m = Vector3::new(
            dy * fz - dz * fy,
            -p * dz - (l - w) * fz,
            (l - w) * fy + p * dy,
        );
        let q = Vector3::new(self.k_tor * b[3], self.k_rot * b[4], self.k_rot * b[5]);
        let mut f = Vector12::zeros();
        f[0] = p;
        f[1] = -fy;
        f[2] = -fz;
        f[6] = -p;
        f[7] = fy;
        f[8] = fz;
        for a in 0..3 {
            f[3 + a] = -sd * m[a] - q[a];
            f[9 + a] = -(1.0 - sd) * m[a] + q[a];
        }
        f
    }

    /// Local force vector and its exact derivative (module docs) for local displacements
    /// `ul`, the basic forces of a solved step and its tangent.
    pub fn local_response(
        &self,
        ul: &Vector12,
        forces: &Forces3d,
        t: &Tangent3d,
    ) -> (Vector12, Matrix12) {
        let (l, sd) = (self.length, self.shear_distance);
        let k = &t.k;
        let [fy, fz] = forces.shear;
        let p = forces.axial;
        let w = -self.basic_of(ul)[0];
        let (dy, dz) = (ul[7] - ul[1], ul[8] - ul[2]);
        let f = self.local_force(ul, forces);
        // Gradients with respect to the 12 local displacements.
        let e = |i: usize| {
            let mut v = Vector12::zeros();
            v[i] = 1.0;
            v
        };
        let db1 = e(7) - e(1) - e(5) * (sd * l) - e(11) * ((1.0 - sd) * l);
        let db2 = e(8) - e(2) + e(4) * (sd * l) + e(10) * ((1.0 - sd) * l);
        let dw = e(0) - e(6);
        let ddy = e(7) - e(1);
        let ddz = e(8) - e(2);
        let drot = [e(9) - e(3), e(10) - e(4), e(11) - e(5)];
        let kq = [self.k_tor, self.k_rot, self.k_rot];
        let dfy = db1 * k[(0, 0)] + db2 * k[(0, 1)] + dw * k[(0, 2)];
        let dfz = db1 * k[(1, 0)] + db2 * k[(1, 1)] + dw * k[(1, 2)];
        let dp = db1 * k[(2, 0)] + db2 * k[(2, 1)] + dw * k[(2, 2)];
        let dm = [
            ddy * fz + dfz * dy - ddz * fy - dfy * dz,
            -dp * dz - ddz * p - dfz * (l - w) + dw * fz,
            dfy * (l - w) - dw * fy + dp * dy + ddy * p,
        ];
        let mut km = Matrix12::zeros();
        km.set_row(0, &dp.transpose());
        km.set_row(1, &(-dfy).transpose());
        km.set_row(2, &(-dfz).transpose());
        km.set_row(6, &(-dp).transpose());
        km.set_row(7, &dfy.transpose());
        km.set_row(8, &dfz.transpose());
        for a in 0..3 {
            km.set_row(3 + a, &(-dm[a] * sd - drot[a] * kq[a]).transpose());
            km.set_row(9 + a, &(-dm[a] * (1.0 - sd) + drot[a] * kq[a]).transpose());
        }
        (f, km)
    }
}

/// Names of the nodal displacements, node I then node J (mm, rad).
const NODAL_NAMES: [&str; 12] = [
    "ux_I", "uy_I", "uz_I", "rx_I", "ry_I", "rz_I", "ux_J", "uy_J", "uz_J", "rx_J", "ry_J", "rz_J",
];

impl Kinematics for Kinematics3d {
    type Geometry = Bearing3d;
    type Input = Vector12;
    type Local = Vector12;
    type Force = Vector12;
    type Stiffness = Matrix12;
    const KIND: &'static str = "3-D";
    const INPUT_NAMES: &'static [&'static str] = &NODAL_NAMES;
    const STORED_INPUT_NAMES: &'static [&'static str] = &NODAL_NAMES;

    fn basic_input(&self, ug: &Vector12, dt: f64) -> (Vector12, Input3d) {
        let ul = self.local_of(ug);
        let b = self.basic_of(&ul);
        (ul, Input3d::new([b[1], b[2]], -b[0]).with_dt(dt))
    }
    fn input_of_state<S: AsRef<[f64]>>(_: &State<Bearing3d, S>) -> Option<Vector12> {
        None
    }
    fn force(&self, ul: &Vector12, forces: &Forces3d) -> Vector12 {
        self.global_force(&self.local_force(ul, forces))
    }
    fn force_and_stiffness(
        &self,
        ul: &Vector12,
        forces: &Forces3d,
        t: &Tangent3d,
    ) -> (Vector12, Matrix12) {
        let (fl, kl) = self.local_response(ul, forces, t);
        (self.global_force(&fl), self.global_stiffness(&kl))
    }
    fn write_basic_forces(&self, ul: &Vector12, f: &Forces3d, out: &mut Vec<f64>) {
        let b = self.basic_of(ul);
        out.extend([
            -f.axial,
            f.shear[0],
            f.shear[1],
            self.k_tor * b[3],
            self.k_rot * b[4],
            self.k_rot * b[5],
        ]);
    }
    fn write_basic_deformations(&self, _: &Vector12, ul: &Vector12, out: &mut Vec<f64>) {
        out.extend(self.basic_of(ul));
    }
    fn write_local_force(&self, ul: &Vector12, forces: &Forces3d, out: &mut Vec<f64>) -> bool {
        out.extend_from_slice(self.local_force(ul, forces).as_slice());
        true
    }
}

/// The two-node 3-D element: [`Kinematics3d`] over the 3-D bearing.
pub type Element3d = Element<Kinematics3d>;

impl Element<Kinematics3d> {
    /// An element between nodes at `xi` and `xj` (global coordinates, mm).
    pub fn new(
        params: Arc<BearingParams>,
        xi: [f64; 3],
        xj: [f64; 3],
        cfg: Element3dConfig,
    ) -> Result<Self, ElementError> {
        let kin = Kinematics3d::new(&params, xi, xj, &cfg)?;
        Self::with_kinematics(params, kin)
    }

    /// Restarts from a committed bearing record and the committed global nodal
    /// displacements `ug` it was solved for (see [`Element::restarted`]).
    pub fn from_committed(
        params: Arc<BearingParams>,
        xi: [f64; 3],
        xj: [f64; 3],
        cfg: Element3dConfig,
        state: State<Bearing3d>,
        ug: &Vector12,
    ) -> Result<Self, ElementError> {
        let kin = Kinematics3d::new(&params, xi, xj, &cfg)?;
        Self::restarted(params, kin, state, ug)
    }
}
