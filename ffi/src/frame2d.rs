//! Two-node 2-D geometry of the C ABI: the C struct `lrb_geometry2d` and its validation
//! into the core's stateless `Kinematics2d` (`docs/theory.md` §8), which both the C
//! kernel (`lrb_integrate_2d`) and the 2-D handle run.

use lead_rubber::{BearingParams, Element2dConfig, Kinematics2d};

use crate::status::{Error, element_error};

/// Nodal DOFs of the two-node 2-D element: `(ux_I, uy_I, rz_I, ux_J, uy_J, rz_J)`
/// (mm, rad), global coordinates.
pub const LRB_FRAME2D_DOF: usize = 6;
/// Length of the 2-D stiffness: 6x6 column-major, `k[i + 6*j] = d force_i / d u_j`.
pub const LRB_FRAME2D_TANGENT_LEN: usize = 36;
/// Geometry of a two-node element (global coordinates, mm).
///
/// Local x (axial) runs from node I (bottom plate) to node J (top plate), or along
/// `orientation`; local y is x turned +90 degrees. Basic deformations: axial
/// `u_xJ - u_xI` (so `w = -axial`), shear `u = u_yJ - u_yI - sD L rz_I - (1 - sD) L rz_J`,
/// rotation `rz_J - rz_I`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct lrb_geometry2d {
    /// Coordinates `(x, y)` of node I, the bottom plate (mm).
    pub node_i: [f64; 2],
    /// Coordinates `(x, y)` of node J, the top plate (mm).
    pub node_j: [f64; 2],
    /// Local x axis in global coordinates; `{0, 0}` = from node I to node J (required,
    /// i.e. non-zero, when the nodes coincide: zero-length element).
    pub orientation: [f64; 2],
    /// Shear distance ratio `sD` from node I, in [0, 1] (OpenSees `-shearDist`; 0.5).
    pub shear_distance: f64,
    /// Stiffness of the elastic rotational spring (kN mm/rad); any negative value selects
    /// the default `k_theta = pi^2 Eb I / Tr` of the parameters.
    pub rotational_stiffness: f64,
}

/// Validates a geometry into the core's kinematics (the limits of `Element2d`); errors
/// name the argument's field.
pub(crate) fn kinematics(
    p: &BearingParams,
    g: &lrb_geometry2d,
    arg: &str,
) -> Result<Kinematics2d, Error> {
    let cfg = Element2dConfig {
        shear_distance: g.shear_distance,
        rotational_stiffness: (!g.rotational_stiffness.is_finite()
            || g.rotational_stiffness >= 0.0)
            .then_some(g.rotational_stiffness),
        orientation: (g.orientation != [0.0, 0.0]).then_some(g.orientation),
    };
    Kinematics2d::new(p, g.node_i, g.node_j, &cfg).map_err(|e| element_error(arg, &e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_geometry_naming_the_field() {
        let params = BearingParams::preset("thesis-lrb").unwrap();
        let ok = lrb_geometry2d {
            node_i: [0.0, 0.0],
            node_j: [0.0, 117.0],
            orientation: [0.0, 0.0],
            shear_distance: 0.5,
            rotational_stiffness: -1.0,
        };
        assert!(kinematics(&params, &ok, "g").is_ok());
        let coincident = lrb_geometry2d {
            node_j: [0.0, 0.0],
            ..ok
        };
        let e = kinematics(&params, &coincident, "g").unwrap_err();
        assert!(e.msg.contains("g.orientation"), "{}", e.msg);
        let sd = lrb_geometry2d {
            shear_distance: 1.5,
            ..ok
        };
        let e = kinematics(&params, &sd, "g").unwrap_err();
        assert!(e.msg.contains("g.shear_distance"), "{}", e.msg);
    }
}
