//! Named responses of an element (OpenSees `setResponse`/`getResponse` style), the same
//! for every kind; vector quantities have two values (`y`, `z`) in 3-D.

use super::{Element, Kinematics, Values};
use crate::error::{ElementError, StepError, first_non_finite};
use crate::kernel::{Geometry, Quantity};

/// A response of an element's current trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Response {
    /// The resisting force (basic `(F, P, M)`; two-node: global nodal forces).
    Force,
    /// Basic forces (two-node 2-D: `(N, F, M_rot)`, `N = −P`; 3-D:
    /// `(N, F_y, F_z, T, M_y, M_z)`).
    BasicForce,
    /// Basic deformations.
    BasicDeformation,
    /// The nodal force vector in local axes (two-node elements only).
    LocalForce,
    /// The consistent tangent, column-major.
    Tangent,
    /// The trial record.
    State,
    /// The committed record.
    CommittedState,
    /// Bouc–Wen variable `z` (mm).
    Z,
    /// Column tilt `θ`, or the tilt vector `φ` in 3-D (rad).
    Theta,
    /// Axial force `P`, compression positive (kN).
    AxialForce,
    /// Centroidal strain `ε0` of the vertical springs, tension positive.
    CentroidalStrain,
    /// The largest tensile strain any spring has reached (0 until one cavitates).
    PeakTensileStrain,
    /// The springs' memory: the largest tensile strain of every material fibre.
    SpringMemory,
    /// The limit states of the trial as one value, the sum of their bits
    /// ([`crate::kernel::LimitState`]).
    LimitStates,
    /// Shear force `F` (kN).
    ShearForce,
    /// Lead-core force `F_L` (kN).
    LeadForce,
    /// Shear-spring deformation `s` (mm).
    ShearDeformation,
    /// Geometric shortening `v` (mm).
    GeometricShortening,
    /// Lateral stiffness at constant axial load `dF/du|_P` (kN/mm): one value in 2-D
    /// (negative past the critical point), the 2×2 matrix column-major in 3-D.
    LateralStiffness,
    /// `(local iterations, sub-steps, scaled residual)` of the last trial.
    LocalSolve,
}

impl Response {
    /// Every response name, with the OpenSees-style aliases, in lookup order.
    pub const NAMES: &'static [(&'static str, Response)] = &[
        ("force", Response::Force),
        ("forces", Response::Force),
        ("globalForce", Response::Force),
        ("globalForces", Response::Force),
        ("basicForce", Response::BasicForce),
        ("basicForces", Response::BasicForce),
        ("basicDeformation", Response::BasicDeformation),
        ("basicDeformations", Response::BasicDeformation),
        ("deformation", Response::BasicDeformation),
        ("localForce", Response::LocalForce),
        ("localForces", Response::LocalForce),
        ("tangent", Response::Tangent),
        ("stiffness", Response::Tangent),
        ("state", Response::State),
        ("committedState", Response::CommittedState),
        ("z", Response::Z),
        ("theta", Response::Theta),
        ("P", Response::AxialForce),
        ("axialForce", Response::AxialForce),
        ("eps0", Response::CentroidalStrain),
        ("centroidalStrain", Response::CentroidalStrain),
        ("eps_max_peak", Response::PeakTensileStrain),
        ("peakTensileStrain", Response::PeakTensileStrain),
        ("eps_max", Response::SpringMemory),
        ("springMemory", Response::SpringMemory),
        ("limitStates", Response::LimitStates),
        ("limits", Response::LimitStates),
        ("F", Response::ShearForce),
        ("shearForce", Response::ShearForce),
        ("F_L", Response::LeadForce),
        ("leadForce", Response::LeadForce),
        ("s", Response::ShearDeformation),
        ("shearDeformation", Response::ShearDeformation),
        ("v", Response::GeometricShortening),
        ("geometricShortening", Response::GeometricShortening),
        ("lateralStiffness", Response::LateralStiffness),
        ("localSolve", Response::LocalSolve),
    ];

    /// The response called `name` (case-sensitive, aliases included).
    pub fn from_name(name: &str) -> Option<Response> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, r)| *r)
    }

    /// Its primary name.
    pub fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, r)| *r == self)
            .map_or("?", |(n, _)| n)
    }
}

/// Writes response `r` of `el`'s current trial into `out`.
pub(super) fn write<K: Kinematics>(
    el: &Element<K>,
    r: Response,
    out: &mut Vec<f64>,
) -> Result<(), ElementError> {
    out.clear();
    let t = &el.trial;
    let mut quantity = |q: Quantity| out.extend_from_slice(t.step.state.quantity(q));
    match r {
        Response::Z => quantity(Quantity::Z),
        Response::Theta => quantity(Quantity::Tilt),
        Response::CentroidalStrain => quantity(Quantity::CentroidalStrain),
        Response::AxialForce => out.push(K::Geometry::axial_force(&t.step.forces)),
        Response::PeakTensileStrain => out.push(t.step.state.peak()),
        Response::SpringMemory => out.extend_from_slice(t.step.state.history()),
        Response::LimitStates => out.push(f64::from(t.step.report.limits.0)),
        Response::ShearForce => quantity(Quantity::ShearForce),
        Response::LeadForce => quantity(Quantity::LeadForce),
        Response::ShearDeformation => quantity(Quantity::ShearDeformation),
        Response::GeometricShortening => quantity(Quantity::GeometricShortening),
        Response::Force => out.extend_from_slice(t.force.values()),
        Response::Tangent => out.extend_from_slice(t.stiffness.values()),
        Response::BasicForce => el.kin.write_basic_forces(&t.local, &t.step.forces, out),
        Response::BasicDeformation => el.kin.write_basic_deformations(&t.input, &t.local, out),
        Response::LocalForce => {
            if !el.kin.write_local_force(&t.local, &t.step.forces, out) {
                return Err(unavailable::<K>(r));
            }
        }
        Response::State => out.extend(Element::<K>::record_of(t)),
        Response::CommittedState => out.extend(Element::<K>::record_of(&el.committed)),
        Response::LateralStiffness => {
            out.extend_from_slice(K::Geometry::lateral_stiffness(&t.tangent).as_ref());
        }
        Response::LocalSolve => {
            let rep = &t.step.report;
            out.extend([
                f64::from(rep.iterations),
                f64::from(rep.substeps),
                rep.residual,
            ]);
        }
    }
    // Never a NaN or an infinity with success: a value without a finite definition (the
    // lateral stiffness where `P` is held by no lateral motion) is a typed error.
    if let Some((_, value)) = first_non_finite(out) {
        out.clear();
        return Err(ElementError::Step(StepError::NonFinite {
            field: r.name(),
            value,
        }));
    }
    Ok(())
}

fn unavailable<K: Kinematics>(r: Response) -> ElementError {
    ElementError::ResponseUnavailable {
        response: r.name(),
        kind: K::KIND,
    }
}
