//! Two-node 2-D geometry of the C ABI: the C struct `lrb_geometry2d` and its validation
//! into the core's stateless `Kinematics2d` (MODEL.md §5), which the C kernel
//! (`lrb_integrate_2d`) runs over a host-owned state record. The tests check bit-for-bit
//! agreement with `Element2d`.

use std::sync::Arc;

use lead_rubber::element2d::Kinematics2d;
use lead_rubber::{BearingParams, Element2d, Element2dConfig, State};

use crate::status::{Error, element_error};

pub(crate) use lead_rubber::element2d::{Matrix6, Vector6};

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

/// Validated geometry: the core's [`Kinematics2d`] (the same code `Element2d` runs), and
/// what it was made from, to build and restart `Element2d` handles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame2d {
    kin: Kinematics2d,
    xi: [f64; 2],
    xj: [f64; 2],
    cfg: Element2dConfig,
}

impl std::ops::Deref for Frame2d {
    type Target = Kinematics2d;
    fn deref(&self) -> &Kinematics2d {
        &self.kin
    }
}

impl Frame2d {
    /// Validates a geometry (through `Kinematics2d::new`, the limits of `Element2d`);
    /// errors name the argument's field.
    pub fn new(p: &BearingParams, g: &lrb_geometry2d, arg: &str) -> Result<Self, Error> {
        let cfg = Element2dConfig {
            shear_distance: g.shear_distance,
            rotational_stiffness: (!g.rotational_stiffness.is_finite()
                || g.rotational_stiffness >= 0.0)
                .then_some(g.rotational_stiffness),
            orientation: (g.orientation != [0.0, 0.0]).then_some(g.orientation),
        };
        let kin =
            Kinematics2d::new(p, g.node_i, g.node_j, &cfg).map_err(|e| element_error(arg, e))?;
        Ok(Frame2d {
            kin,
            xi: g.node_i,
            xj: g.node_j,
            cfg,
        })
    }

    /// A virgin `Element2d` of this geometry.
    pub fn element(&self, params: Arc<BearingParams>) -> Result<Element2d, Error> {
        Element2d::new(params, self.xi, self.xj, self.cfg).map_err(|e| element_error("geometry", e))
    }

    /// An element restarted from a committed bearing record. The nodal displacements are
    /// not history: node I is taken fixed and node J displaced by `(-w, u)` in local axes,
    /// without rotations.
    pub fn restart(&self, params: Arc<BearingParams>, s: State) -> Result<Element2d, Error> {
        let local = Vector6::from([0.0, 0.0, 0.0, -s.w, s.u, 0.0]);
        let g = self.kin.global_force(&local);
        let mut ug = [0.0; 6];
        ug.copy_from_slice(g.as_slice());
        Element2d::from_committed(params, self.xi, self.xj, self.cfg, s, &ug)
            .map_err(|e| element_error("state", e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lead_rubber::{Element2d, Element2dConfig, LeadRubberElement};
    use std::sync::Arc;

    /// The stateless kinematics over the core's basic element reproduce `Element2d` bit
    /// for bit, for a vertical and an inclined bearing, over a cyclic history.
    #[test]
    fn matches_core_element2d_bit_for_bit() {
        let params = Arc::new(BearingParams::preset("thesis-lrb").unwrap());
        let h = params.derived().height;
        for (xi, xj, sd, kr) in [
            ([0.0, 0.0], [0.0, h], 0.5, None),
            (
                [10.0, 5.0],
                [10.0 + 0.6 * h, 5.0 + 0.8 * h],
                0.3,
                Some(1.0e5),
            ),
        ] {
            let cfg = Element2dConfig {
                shear_distance: sd,
                rotational_stiffness: kr,
                orientation: None,
            };
            let mut core = Element2d::new(params.clone(), xi, xj, cfg).unwrap();
            let geo = lrb_geometry2d {
                node_i: xi,
                node_j: xj,
                orientation: [0.0, 0.0],
                shear_distance: sd,
                rotational_stiffness: kr.unwrap_or(-1.0),
            };
            let fr = Frame2d::new(&params, &geo, "geometry").unwrap();
            assert_eq!(fr.initial_stiffness(&params), core.initial_tangent());
            let mut basic = LeadRubberElement::new(params.clone());
            let (c, s) = fr.direction();
            for i in 0..60 {
                let t = i as f64 / 10.0;
                let (u, w) = (40.0 * t.sin(), 1.2 + 0.1 * t.cos());
                let rz = 1e-3 * (0.7 * t).sin();
                // Shear u along local y, shortening w along local -x, at node J.
                let ug = [0.0, 0.0, 0.3 * rz, -w * c - u * s, -w * s + u * c, rz];
                core.set_trial_displacements(&ug).unwrap();
                let (ul, bu, bw) = fr.trial_input(&ug);
                let step = *basic.set_trial(bu, bw).unwrap();
                let k = step.tangent.unwrap().k;
                let (fl, kl) = fr.local_response(&ul, step.forces.shear, step.forces.axial, &k);
                assert_eq!(fr.global_force(&fl), core.resisting_force());
                assert_eq!(fr.global_stiffness(&kl), core.tangent());
                assert_eq!(fl, core.local_force());
                assert_eq!(
                    fr.local_force(&ul, step.forces.shear, step.forces.axial),
                    fl
                );
                core.commit();
                basic.commit();
            }
        }
    }

    #[test]
    fn rejects_bad_geometry() {
        let params = BearingParams::preset("thesis-lrb").unwrap();
        let ok = lrb_geometry2d {
            node_i: [0.0, 0.0],
            node_j: [0.0, 117.0],
            orientation: [0.0, 0.0],
            shear_distance: 0.5,
            rotational_stiffness: -1.0,
        };
        assert!(Frame2d::new(&params, &ok, "g").is_ok());
        let coincident = lrb_geometry2d {
            node_j: [0.0, 0.0],
            ..ok
        };
        let e = Frame2d::new(&params, &coincident, "g").unwrap_err();
        assert!(e.msg.contains("g.orientation"), "{}", e.msg);
        let sd = lrb_geometry2d {
            shear_distance: 1.5,
            ..ok
        };
        assert!(
            Frame2d::new(&params, &sd, "g")
                .unwrap_err()
                .msg
                .contains("shear_distance")
        );
    }
}
