//! Two-node 2-D kinematics (6 global DOF), the same conventions and floating-point
//! operations as `lead_rubber::Element2d` (MODEL.md §5), but stateless: the C kernel
//! (`lrb_integrate_2d`) needs it over a host-owned state record, and the 2-D handle needs
//! committed-state import, neither of which the core's `Element2d` exposes. The tests
//! check bit-for-bit agreement with `Element2d`.

use lead_rubber::BearingParams;
use nalgebra::{Matrix2, SMatrix, SVector};

use crate::status::Error;

/// 6-vector of nodal quantities `(ux_I, uy_I, rz_I, ux_J, uy_J, rz_J)`.
pub(crate) type Vector6 = SVector<f64, 6>;
/// 6x6 nodal matrix.
pub(crate) type Matrix6 = SMatrix<f64, 6, 6>;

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

/// Validated kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame2d {
    pub shear_distance: f64,
    pub rotational_stiffness: f64,
    pub length: f64,
    cos: f64,
    sin: f64,
}

impl Frame2d {
    /// Validates a geometry (the limits of `Element2d::new`).
    pub fn new(p: &BearingParams, g: &lrb_geometry2d, arg: &str) -> Result<Self, Error> {
        let field = |f: &str| format!("{arg}.{f}");
        let sd = g.shear_distance;
        if !sd.is_finite() {
            return Err(Error::non_finite(&field("shear_distance"), sd));
        }
        if !(0.0..=1.0).contains(&sd) {
            return Err(Error::invalid(
                &field("shear_distance"),
                format!("= {sd} must be in [0, 1]"),
            ));
        }
        let kr = g.rotational_stiffness;
        if !kr.is_finite() {
            return Err(Error::non_finite(&field("rotational_stiffness"), kr));
        }
        let k_rot = if kr < 0.0 {
            p.derived().rotational_stiffness
        } else {
            kr
        };
        for (name, v) in [
            ("node_i", g.node_i),
            ("node_j", g.node_j),
            ("orientation", g.orientation),
        ] {
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(Error::non_finite(&field(name), *x));
            }
        }
        let (xi, xj) = (g.node_i, g.node_j);
        let dx = [xj[0] - xi[0], xj[1] - xi[1]];
        let dist = dx[0].hypot(dx[1]);
        let o = g.orientation;
        let (cos, sin, length) = if o != [0.0, 0.0] {
            let n = o[0].hypot(o[1]);
            if !(n.is_finite() && n > 0.0) {
                return Err(Error::invalid(
                    &field("orientation"),
                    format!("= {o:?} must be a finite non-zero vector"),
                ));
            }
            let (c, s) = (o[0] / n, o[1] / n);
            let along = dx[0] * c + dx[1] * s;
            let across = -dx[0] * s + dx[1] * c;
            if across.abs() > 1e-9 * dist.max(1.0) || along < 0.0 {
                return Err(Error::invalid(
                    &field("orientation"),
                    format!("= {o:?} must point from node I to node J when the nodes are apart"),
                ));
            }
            (c, s, along)
        } else {
            if dist <= 1e-12 * (1.0 + xi[0].abs().max(xi[1].abs())) {
                return Err(Error::invalid(
                    &field("orientation"),
                    "is required (non-zero) when the nodes coincide (zero-length element)",
                ));
            }
            (dx[0] / dist, dx[1] / dist, dist)
        };
        Ok(Frame2d {
            shear_distance: sd,
            rotational_stiffness: k_rot,
            length,
            cos,
            sin,
        })
    }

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

    pub fn transformation(&self) -> Matrix6 {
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
    /// their 2x2 tangent `k` with respect to `(u, w)`.
    pub fn local_response(
        &self,
        ul: &Vector6,
        f: f64,
        p: f64,
        k: &Matrix2<f64>,
    ) -> (Vector6, Matrix6) {
        let (l, sd, kr) = (self.length, self.shear_distance, self.rotational_stiffness);
        let force = self.local_force(ul, f, p);
        let b = self.basic_of(ul);
        let w = -b[0];
        let duy = ul[4] - ul[1];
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

    /// Global force of a local force vector.
    pub fn global_force(&self, fl: &Vector6) -> Vector6 {
        self.transformation().transpose() * fl
    }

    /// Global stiffness of a local stiffness.
    pub fn global_stiffness(&self, kl: &Matrix6) -> Matrix6 {
        let t = self.transformation();
        t.transpose() * kl * t
    }

    /// The initial (elastic) global stiffness: the virgin state, zero displacements.
    pub fn initial_stiffness(&self, p: &BearingParams) -> Matrix6 {
        let (_, k) = self.local_response(&Vector6::zeros(), 0.0, 0.0, &p.initial_tangent().k);
        self.global_stiffness(&k)
    }

    /// Basic trial input `(u, w)` of global displacements, with the local ones.
    pub fn trial_input(&self, ug: &[f64; 6]) -> (Vector6, f64, f64) {
        let ul = self.local_of(&Vector6::from(*ug));
        let b = self.basic_of(&ul);
        (ul, b[1], -b[0])
    }

    /// Local displacements that represent a bearing state `(u, w)` after a restart:
    /// node I fixed, node J moved by `(-w, u)` in local axes, no rotations.
    pub fn representative_local(&self, u: f64, w: f64) -> Vector6 {
        Vector6::from([0.0, 0.0, 0.0, -w, u, 0.0])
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
            let (c, s) = (fr.cos, fr.sin);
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
