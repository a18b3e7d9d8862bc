//! Two-node 3-D geometry of the C ABI: the C struct `lrb_geometry3d` and its validation
//! into the core's `Element3d` (docs/theory.md §9), which the handle API runs as it is
//! (the tests check bit-for-bit agreement with the Rust API).

use std::sync::Arc;

use lead_rubber::element3d::{Kinematics3d, Matrix12, Vector12};
use lead_rubber::{BearingParams, Element3d, Element3dConfig, State3d};

use crate::status::{Error, element_error};

/// Nodal DOFs of the two-node 3-D element: `(ux, uy, uz, rx, ry, rz)` of node I, then of
/// node J (mm, rad), global coordinates.
pub const LRB_FRAME3D_DOF: usize = 12;
/// Length of the 3-D stiffness: 12x12 column-major, `k[i + 12*j] = d force_i / d u_j`.
pub const LRB_FRAME3D_TANGENT_LEN: usize = 144;
/// Number of doubles in the state record of a 3-D element (`lrb_element_state_len`):
/// the deformation `(u_y, u_z, w)`, the 12 converged unknowns
/// `(F_y, F_z, s_y, s_z, phi_y, phi_z, v, P, F_L_y, F_L_z, z_y, z_z)` and their
/// sensitivities to the deformation (12x3, row by row).
pub const LRB_STATE3D_LEN: usize = 51;

// The header's macro must follow the core layout; the crate does not compile otherwise.
const _: () = assert!(LRB_STATE3D_LEN == State3d::LEN);

/// Geometry of a two-node 3-D element (global coordinates, mm).
///
/// Local x (axial) runs from node I (bottom plate) to node J (top plate), or along
/// `orientation`; local y is `local_y` projected normal to x (default: global Y, or
/// global X when x is along Y); local z = x cross y. Basic deformations: axial
/// `u_xJ - u_xI` (so `w = -axial`), shear y `du_y - sD L rz_I - (1 - sD) L rz_J`, shear z
/// `du_z + sD L ry_I + (1 - sD) L ry_J`, torsion `rx_J - rx_I`, rotations `ry_J - ry_I`,
/// `rz_J - rz_I` (elastic springs).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct lrb_geometry3d {
    /// Coordinates `(x, y, z)` of node I, the bottom plate (mm).
    pub node_i: [f64; 3],
    /// Coordinates `(x, y, z)` of node J, the top plate (mm).
    pub node_j: [f64; 3],
    /// Local x axis in global coordinates; `{0, 0, 0}` = from node I to node J
    /// (required, i.e. non-zero, when the nodes coincide: zero-length element).
    pub orientation: [f64; 3],
    /// A vector in the local x-y plane (OpenSees `-orient` y vector); `{0, 0, 0}` = the
    /// default (global Y, or global X when local x is along global Y).
    pub local_y: [f64; 3],
    /// Shear distance ratio `sD` from node I, in [0, 1] (OpenSees `-shearDist`; 0.5).
    pub shear_distance: f64,
    /// Stiffness of the two elastic bending springs (kN mm/rad); any negative value
    /// selects the default `k_theta = pi^2 Eb I / Tr` of the parameters.
    pub rotational_stiffness: f64,
    /// Stiffness of the elastic torsion spring (kN mm/rad); any negative value selects
    /// the default `G0 J / Tr` of the rubber annulus.
    pub torsional_stiffness: f64,
}

/// A validated 3-D geometry: the node positions and the core configuration (what
/// `Element3d::new` and `Element3d::from_committed` take).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame3d {
    xi: [f64; 3],
    xj: [f64; 3],
    cfg: Element3dConfig,
}

fn optional_stiffness(k: f64) -> Option<f64> {
    // NaN and infinities are passed on, so the core names them; negative = default.
    (!k.is_finite() || k >= 0.0).then_some(k)
}

fn optional_vector(v: [f64; 3]) -> Option<[f64; 3]> {
    (v != [0.0; 3]).then_some(v)
}

impl Frame3d {
    /// Validates a geometry (through `Kinematics3d::new`, the limits of `Element3d`);
    /// errors name the argument's field.
    pub fn new(p: &BearingParams, g: &lrb_geometry3d, arg: &str) -> Result<Self, Error> {
        let cfg = Element3dConfig {
            shear_distance: g.shear_distance,
            orientation: optional_vector(g.orientation),
            local_y: optional_vector(g.local_y),
            rotational_stiffness: optional_stiffness(g.rotational_stiffness),
            torsional_stiffness: optional_stiffness(g.torsional_stiffness),
        };
        Kinematics3d::new(p, g.node_i, g.node_j, &cfg).map_err(|e| element_error(arg, e))?;
        Ok(Frame3d {
            xi: g.node_i,
            xj: g.node_j,
            cfg,
        })
    }

    /// A virgin element of this geometry.
    pub fn element(&self, params: Arc<BearingParams>) -> Result<Element3d, Error> {
        Element3d::new(params, self.xi, self.xj, self.cfg).map_err(|e| element_error("geometry", e))
    }

    /// An element restarted from a committed bearing record. The nodal displacements are
    /// not history: node I is taken fixed and node J displaced by `(-w, u_y, u_z)` in
    /// local axes, without rotations.
    pub fn restart(
        &self,
        params: Arc<BearingParams>,
        kin: &Kinematics3d,
        s: State3d,
    ) -> Result<Element3d, Error> {
        let ug = representative_global(kin, &s);
        Element3d::from_committed(params, self.xi, self.xj, self.cfg, s, &ug)
            .map_err(|e| element_error("state", e))
    }
}

/// Global nodal displacements that represent a bearing state after a restart: node I
/// fixed, node J moved by `(-w, u_y, u_z)` in local axes, no rotations.
fn representative_global(kin: &Kinematics3d, s: &State3d) -> [f64; 12] {
    let local = nalgebra::Vector3::new(-s.w, s.u[0], s.u[1]);
    let g = kin.axes().transpose() * local;
    let mut ug = [0.0; 12];
    ug[6..9].copy_from_slice(g.as_slice());
    ug
}

pub(crate) fn vec12(v: &Vector12) -> [f64; 12] {
    let mut a = [0.0; 12];
    a.copy_from_slice(v.as_slice());
    a
}

pub(crate) fn mat12(m: &Matrix12) -> [f64; 144] {
    let mut a = [0.0; 144];
    a.copy_from_slice(m.as_slice());
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> lrb_geometry3d {
        lrb_geometry3d {
            node_i: [0.0; 3],
            node_j: [0.0, 0.0, 117.0],
            orientation: [0.0; 3],
            local_y: [0.0; 3],
            shear_distance: 0.5,
            rotational_stiffness: -1.0,
            torsional_stiffness: -1.0,
        }
    }

    #[test]
    fn the_default_geometry_is_the_core_default() {
        let params = Arc::new(BearingParams::preset("thesis-lrb").unwrap());
        let f = Frame3d::new(&params, &geometry(), "g").unwrap();
        let core = Element3d::new(
            params.clone(),
            [0.0; 3],
            [0.0, 0.0, 117.0],
            Element3dConfig::default(),
        )
        .unwrap();
        let ours = f.element(params).unwrap();
        assert_eq!(ours.kinematics(), core.kinematics());
        assert_eq!(ours.initial_tangent(), core.initial_tangent());
    }

    #[test]
    fn rejects_bad_geometry_naming_the_field() {
        let params = BearingParams::preset("thesis-lrb").unwrap();
        let coincident = lrb_geometry3d {
            node_j: [0.0; 3],
            ..geometry()
        };
        let e = Frame3d::new(&params, &coincident, "g").unwrap_err();
        assert!(e.msg.contains("g.orientation"), "{}", e.msg);
        let parallel = lrb_geometry3d {
            local_y: [0.0, 0.0, 2.0],
            ..geometry()
        };
        let e = Frame3d::new(&params, &parallel, "g").unwrap_err();
        assert!(e.msg.contains("g.local_y"), "{}", e.msg);
        let nan = lrb_geometry3d {
            torsional_stiffness: f64::NAN,
            ..geometry()
        };
        let e = Frame3d::new(&params, &nan, "g").unwrap_err();
        assert_eq!(e.code, crate::status::LRB_ERR_NON_FINITE);
        assert!(e.msg.contains("g.torsional_stiffness"), "{}", e.msg);
    }

    #[test]
    fn the_representative_displacement_has_the_record_deformation() {
        let params = BearingParams::preset("thesis-lrb").unwrap();
        let g = lrb_geometry3d {
            node_j: [30.0, 40.0, 100.0],
            local_y: [1.0, 1.0, 0.0],
            ..geometry()
        };
        let f = Frame3d::new(&params, &g, "g").unwrap();
        let kin = Kinematics3d::new(&params, f.xi, f.xj, &f.cfg).unwrap();
        let mut s = State3d::initial();
        s.u = [12.5, -7.25];
        s.w = 0.75;
        let (_, input) = kin.trial_input(&representative_global(&kin, &s));
        assert!((input.u[0] - s.u[0]).abs() < 1e-12);
        assert!((input.u[1] - s.u[1]).abs() < 1e-12);
        assert!((input.w - s.w).abs() < 1e-12);
    }
}
