//! Two-node 3-D geometry of the C ABI: the C struct `lrb_geometry3d` and its validation
//! into the core's stateless `Kinematics3d` (`docs/theory.md` §9), which both the C
//! kernel (`lrb_integrate_3d`) and the 3-D handle run.

use lead_rubber::{BearingParams, Element3dConfig, Kinematics3d};

use crate::status::{Error, element_error};

/// Nodal DOFs of the two-node 3-D element: `(ux, uy, uz, rx, ry, rz)` of node I, then of
/// node J (mm, rad), global coordinates.
pub const LRB_FRAME3D_DOF: usize = 12;
/// Length of the 3-D stiffness: 12x12 column-major, `k[i + 12*j] = d force_i / d u_j`.
pub const LRB_FRAME3D_TANGENT_LEN: usize = 144;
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

fn optional_stiffness(k: f64) -> Option<f64> {
    // NaN and infinities are passed on, so the core names them; negative = default.
    (!k.is_finite() || k >= 0.0).then_some(k)
}

fn optional_vector(v: [f64; 3]) -> Option<[f64; 3]> {
    (v != [0.0; 3]).then_some(v)
}

/// Validates a geometry into the core's kinematics (the limits of `Element3d`); errors
/// name the argument's field.
pub(crate) fn kinematics(
    p: &BearingParams,
    g: &lrb_geometry3d,
    arg: &str,
) -> Result<Kinematics3d, Error> {
    let cfg = Element3dConfig {
        shear_distance: g.shear_distance,
        orientation: optional_vector(g.orientation),
        local_y: optional_vector(g.local_y),
        rotational_stiffness: optional_stiffness(g.rotational_stiffness),
        torsional_stiffness: optional_stiffness(g.torsional_stiffness),
    };
    Kinematics3d::new(p, g.node_i, g.node_j, &cfg).map_err(|e| element_error(arg, &e))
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
        let params = BearingParams::preset("thesis-lrb").unwrap();
        let core = Kinematics3d::new(
            &params,
            [0.0; 3],
            [0.0, 0.0, 117.0],
            &Element3dConfig::default(),
        )
        .unwrap();
        assert_eq!(kinematics(&params, &geometry(), "g").unwrap(), core);
    }

    #[test]
    fn rejects_bad_geometry_naming_the_field() {
        let params = BearingParams::preset("thesis-lrb").unwrap();
        let coincident = lrb_geometry3d {
            node_j: [0.0; 3],
            ..geometry()
        };
        let e = kinematics(&params, &coincident, "g").unwrap_err();
        assert!(e.msg.contains("g.orientation"), "{}", e.msg);
        let parallel = lrb_geometry3d {
            local_y: [0.0, 0.0, 2.0],
            ..geometry()
        };
        let e = kinematics(&params, &parallel, "g").unwrap_err();
        assert!(e.msg.contains("g.local_y"), "{}", e.msg);
        let nan = lrb_geometry3d {
            torsional_stiffness: f64::NAN,
            ..geometry()
        };
        let e = kinematics(&params, &nan, "g").unwrap_err();
        assert_eq!(e.code, crate::status::LRB_ERR_NON_FINITE);
        assert!(e.msg.contains("g.torsional_stiffness"), "{}", e.msg);
    }
}
