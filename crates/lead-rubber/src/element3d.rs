//! Two-node 3-D bearing element: 12 nodal DOFs `(ux, uy, uz, rx, ry, rz)` per node in
//! global coordinates, OpenSees bearing conventions, with the spatial mechanistic bearing
//! of [`crate::bearing_equations_3d`] in both shear directions.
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

use crate::error::{
    ElementError, StepError, check_finite, check_shear_distance_and_spring, config_error,
};
use crate::kernel::TangentKind;
use crate::kernel3d::{Input3d, State3d, Step3d, Tangent3d, integrate3d_with, tangent_of};
use crate::local_newton::NewtonOptions;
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

fn half() -> f64 {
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
        let k_tor = cfg
            .torsional_stiffness
            .unwrap_or(params.spec().rubber.shear_modulus * polar / der.rubber_thickness);
        check_finite("torsional_stiffness", &[k_tor])?;
        if k_tor < 0.0 {
            return config_error("torsional_stiffness", k_tor.to_string(), "must be >= 0");
        }
        check_finite("node_i", &xi)?;
        check_finite("node_j", &xj)?;
        let d = Vector3::from(xj) - Vector3::from(xi);
        let dist = d.norm();
        let ex = match cfg.orientation {
            Some(o) => {
                check_finite("orientation", &o)?;
                let o = Vector3::from(o);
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
                Vector3::from(y)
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

    /// The basic trial input of global displacements, with the local ones.
    pub fn trial_input(&self, ug: &[f64; 12]) -> (Vector12, Input3d) {
        let ul = self.local_of(&Vector12::from(*ug));
        let b = self.basic_of(&ul);
        (
            ul,
            Input3d {
                u: [b[1], b[2]],
                w: -b[0],
            },
        )
    }

    /// Basic forces `(N = −P, F_y, F_z, T, M_y, M_z)` for local displacements `ul`.
    pub fn basic_forces(&self, ul: &Vector12, step: &Step3d) -> [f64; 6] {
        let b = self.basic_of(ul);
        let f = &step.forces;
        [
            -f.axial,
            f.shear[0],
            f.shear[1],
            self.k_tor * b[3],
            self.k_rot * b[4],
            self.k_rot * b[5],
        ]
    }

    /// Local force vector and its exact derivative (module docs) for local displacements
    /// `ul` and the solved basic step (which must carry a tangent).
    pub fn local_response(&self, ul: &Vector12, step: &Step3d) -> (Vector12, Matrix12) {
        let (l, sd) = (self.length, self.shear_distance);
        let t: &Tangent3d = step.tangent.as_ref().expect("trials carry a tangent");
        let k = &t.k;
        let [fy, fz] = step.forces.shear;
        let p = step.forces.axial;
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

#[derive(Debug, Clone, Copy)]
struct Snapshot {
    step: Step3d,
    local: Vector12,
    force: Vector12,
    stiffness: Matrix12,
}

/// The 3-D two-node bearing element: [`Kinematics3d`] over the spatial kernel, with a
/// committed and a trial snapshot.
#[derive(Debug, Clone)]
pub struct Element3d {
    params: Arc<BearingParams>,
    options: NewtonOptions,
    kin: Kinematics3d,
    trial: Snapshot,
    committed: Snapshot,
    start: Snapshot,
}

impl Element3d {
    /// An element between nodes at `xi` and `xj` (global coordinates, mm).
    pub fn new(
        params: Arc<BearingParams>,
        xi: [f64; 3],
        xj: [f64; 3],
        cfg: Element3dConfig,
    ) -> Result<Self, ElementError> {
        let kin = Kinematics3d::new(&params, xi, xj, &cfg)?;
        let step = Step3d {
            state: State3d::virgin(&params),
            forces: crate::kernel3d::Forces3d {
                shear: [0.0; 2],
                axial: 0.0,
                moment: [0.0; 2],
            },
            tangent: Some(tangent_of(
                params.initial_tangent_3d(),
                &crate::bearing_equations_3d::SpatialExtra::default(),
            )),
            report: crate::kernel::StepReport {
                iterations: 0,
                substeps: 1,
                residual: 0.0,
                regime: crate::kernel::Regime {
                    yielded_springs: 0,
                    lead_branch: 0,
                    u_sign: 0,
                    increment_sign: 0,
                },
                past_critical: false,
            },
        };
        let (force, stiffness) = kin.local_response(&Vector12::zeros(), &step);
        let start = Snapshot {
            step,
            local: Vector12::zeros(),
            force,
            stiffness,
        };
        Ok(Element3d {
            params,
            options: NewtonOptions::default(),
            kin,
            trial: start,
            committed: start,
            start,
        })
    }

    /// Restarts from a committed bearing record (checkpoint) and the committed global
    /// nodal displacements `ug`, whose basic deformation must be the record's.
    pub fn from_committed(
        params: Arc<BearingParams>,
        xi: [f64; 3],
        xj: [f64; 3],
        cfg: Element3dConfig,
        state: State3d,
        ug: &[f64; 12],
    ) -> Result<Self, ElementError> {
        state.check()?;
        let mut el = Self::new(params, xi, xj, cfg)?;
        let (ul, input) = el.kin.trial_input(ug);
        let scale = 1e-9 * (1.0 + input.u[0].abs() + input.u[1].abs() + input.w.abs());
        if (input.u[0] - state.u[0]).abs() > scale
            || (input.u[1] - state.u[1]).abs() > scale
            || (input.w - state.w).abs() > scale
        {
            return config_error(
                "ug",
                format!("{ug:?}"),
                "must have the basic deformation of the committed bearing state",
            );
        }
        let input = Input3d {
            u: state.u,
            w: state.w,
        };
        let step = integrate3d_with(
            &el.params,
            &state,
            &input,
            TangentKind::Consistent,
            &el.options,
        )?;
        // Keep the record exactly as given (the zero-increment re-solve may polish it).
        let step = Step3d { state, ..step };
        let (force, stiffness) = el.kin.local_response(&ul, &step);
        el.committed = Snapshot {
            step,
            local: ul,
            force,
            stiffness,
        };
        el.trial = el.committed;
        Ok(el)
    }

    /// The kinematics.
    pub fn kinematics(&self) -> &Kinematics3d {
        &self.kin
    }

    /// Element length along local x (0 for a zero-length element).
    pub fn length(&self) -> f64 {
        self.kin.length
    }

    /// Local axes (rows x, y, z in global coordinates).
    pub fn axes(&self) -> &Matrix3<f64> {
        &self.kin.axes
    }

    /// The parameters.
    pub fn params(&self) -> &Arc<BearingParams> {
        &self.params
    }

    /// Solves the trial for global nodal displacements `ug`; on error the committed state
    /// and the previous trial are kept.
    pub fn set_trial_displacements(&mut self, ug: &[f64; 12]) -> Result<(), StepError> {
        if let Some(v) = ug.iter().find(|v| !v.is_finite()) {
            return Err(StepError::NonFinite {
                field: "nodal displacement",
                value: *v,
            });
        }
        let (ul, input) = self.kin.trial_input(ug);
        let step = integrate3d_with(
            &self.params,
            &self.committed.step.state,
            &input,
            TangentKind::Consistent,
            &self.options,
        )?;
        let (force, stiffness) = self.kin.local_response(&ul, &step);
        self.trial = Snapshot {
            step,
            local: ul,
            force,
            stiffness,
        };
        Ok(())
    }

    /// Resisting force in global coordinates.
    pub fn resisting_force(&self) -> Vector12 {
        self.kin.global_force(&self.trial.force)
    }

    /// Consistent tangent stiffness in global coordinates.
    pub fn tangent(&self) -> Matrix12 {
        self.kin.global_stiffness(&self.trial.stiffness)
    }

    /// Initial (elastic) stiffness in global coordinates.
    pub fn initial_tangent(&self) -> Matrix12 {
        self.kin.global_stiffness(&self.start.stiffness)
    }

    /// Local force vector of the trial.
    pub fn local_force(&self) -> Vector12 {
        self.trial.force
    }

    /// Basic deformations `(axial, u_y, u_z, torsion, rot_y, rot_z)` of the trial.
    pub fn basic_deformations(&self) -> [f64; 6] {
        self.kin.basic_of(&self.trial.local)
    }

    /// Basic forces `(N = −P, F_y, F_z, T, M_y, M_z)` of the trial (the last three are the
    /// elastic springs' moments).
    pub fn basic_forces(&self) -> [f64; 6] {
        self.kin.basic_forces(&self.trial.local, &self.trial.step)
    }

    /// Axial force `P` (compression positive).
    pub fn axial_force(&self) -> f64 {
        self.trial.step.forces.axial
    }

    /// The lateral stiffness at constant axial load along the current displacement is
    /// negative.
    pub fn past_critical(&self) -> bool {
        self.trial.step.report.past_critical
    }

    /// The basic-level trial step (state, forces, tangent, report).
    pub fn trial(&self) -> &Step3d {
        &self.trial.step
    }

    /// Committed state record of the bearing (checkpoint).
    pub fn committed_state(&self) -> &State3d {
        &self.committed.step.state
    }

    /// Commits the trial.
    pub fn commit(&mut self) {
        self.committed = self.trial;
    }

    /// Back to the last commit.
    pub fn revert_to_last_commit(&mut self) {
        self.trial = self.committed;
    }

    /// Back to the virgin state.
    pub fn revert_to_start(&mut self) {
        self.trial = self.start;
        self.committed = self.start;
    }
}
