//! The 2-D bearing in the kernel (`docs/theory.md` §4, §7): inputs `(u, w)`, forces
//! `(F, P, M)`, the 2×2 tangent, and the 23-value record `u, w, F, s, θ, v, P, F_L, z`
//! followed by the sensitivities `dX/dd` row by row.

use nalgebra::{Matrix2, RowVector2};
use serde::{Deserialize, Serialize};

use super::{
    Geometry, Quantity, Regime, State, Step, StepReport, TangentKind, check_finite_tangent,
    report_of, sign, solve_trial, virgin_linearization,
};
use crate::equations::bearing2d::{
    Drive, DriveJacobian, Equations2d, Extra2d, LeadHistory, NX, idx,
};
use crate::error::StepError;
use crate::params::BearingParams;
use crate::solve::NewtonOptions;

/// The 2-D bearing (marker type of [`Geometry`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Bearing2d;

/// Names of the flat record, in order: the deformation, the converged local unknowns,
/// then the sensitivities `dX/dd` row by row (`d(X_i)/du`, `d(X_i)/dw`).
const NAMES: [&str; 23] = [
    "u",
    "w",
    "F",
    "s",
    "theta",
    "v",
    "P",
    "F_L",
    "z", //
    "dF/du",
    "dF/dw",
    "ds/du",
    "ds/dw",
    "dtheta/du",
    "dtheta/dw",
    "dv/du",
    "dv/dw", //
    "dP/du",
    "dP/dw",
    "dF_L/du",
    "dF_L/dw",
    "dz/du",
    "dz/dw",
];

/// Trial deformations of the 2-D bearing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Input2d {
    /// Lateral deformation `u` (mm).
    pub u: f64,
    /// Vertical shortening `w` (mm, compression positive).
    pub w: f64,
}

/// Forces of the 2-D basic system.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Forces2d {
    /// Shear force `F` (kN).
    pub shear: f64,
    /// Axial force `P` (kN, compression positive).
    pub axial: f64,
    /// End moment `M2/2` at each plate (kN·mm), `M2 = F(h'−v) + P·u`.
    pub moment: f64,
}

/// Tangent of the 2-D basic forces with respect to `d = (u, w)`. The sensitivities of
/// every unknown are in the trial record ([`State::sensitivities`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent2d {
    /// `[[∂F/∂u, ∂F/∂w], [∂P/∂u, ∂P/∂w]]` (kN/mm).
    pub k: Matrix2<f64>,
    /// `[∂M/∂u, ∂M/∂w]` of the end moment `M2/2` (kN).
    pub moment: RowVector2<f64>,
}

impl Tangent2d {
    /// Lateral stiffness at constant axial force, `dF/du|_P = K_uu − K_uw·K_wu/K_ww`; it
    /// changes sign at the critical point (`docs/theory.md` §6).
    pub fn lateral_stiffness_at_constant_axial_load(&self) -> f64 {
        self.k[(0, 0)] - self.k[(0, 1)] * self.k[(1, 0)] / self.k[(1, 1)]
    }

    /// The element tangent from the sensitivities `dX/dd`: rows `F` and `P`, and the end
    /// moment's row by the chain rule through `M2(θ, P)`.
    fn of(dx: &DriveJacobian, e: &Extra2d) -> Tangent2d {
        let s = &e.section;
        let k = Matrix2::new(
            dx[(idx::F, 0)],
            dx[(idx::F, 1)],
            dx[(idx::P, 0)],
            dx[(idx::P, 1)],
        );
        let moment = RowVector2::from_fn(|_, j| {
            0.5 * (s.dm2_dtheta * dx[(idx::THETA, j)] + s.dm2_dp * dx[(idx::P, j)])
        });
        Tangent2d { k, moment }
    }
}

impl State<Bearing2d> {
    /// Lateral deformation `u` (mm).
    pub fn u(&self) -> f64 {
        self.deformation()[0]
    }

    /// Shear force `F` (kN).
    pub fn shear_force(&self) -> f64 {
        self.unknowns()[idx::F]
    }

    /// Shear-spring deformation `s` (mm).
    pub fn shear_deformation(&self) -> f64 {
        self.unknowns()[idx::S]
    }

    /// Column tilt `θ` (rad).
    pub fn rotation(&self) -> f64 {
        self.unknowns()[idx::THETA]
    }

    /// Lead-core force `F_L` (kN).
    pub fn lead_force(&self) -> f64 {
        self.unknowns()[idx::FL]
    }

    /// Bouc–Wen variable `z` (mm).
    pub fn z(&self) -> f64 {
        self.unknowns()[idx::Z]
    }
}

impl Geometry for Bearing2d {
    const NAME: &'static str = "2-D";
    const ND: usize = 2;
    const NX: usize = NX;
    const STATE_LEN: usize = 23;
    const STATE_NAMES: &'static [&'static str] = &NAMES;
    const INPUT_NAMES: &'static [&'static str] = &["u", "w"];
    const STATE_LENGTH_MESSAGE: &'static str = "a 2-D state record must have 23 values";
    type Flat = [f64; 23];
    type Input = Input2d;
    type Deformation = [f64; 2];
    type Forces = Forces2d;
    type Tangent = Tangent2d;
    type Lateral = [f64; 1];

    fn zero_flat() -> [f64; 23] {
        [0.0; 23]
    }

    fn quantity(q: Quantity) -> (usize, usize) {
        let i = match q {
            Quantity::ShearForce => idx::F,
            Quantity::ShearDeformation => idx::S,
            Quantity::Tilt => idx::THETA,
            Quantity::GeometricShortening => idx::V,
            Quantity::AxialForce => idx::P,
            Quantity::LeadForce => idx::FL,
            Quantity::Z => idx::Z,
        };
        (i, 1)
    }

    fn admissible(state: &State<Self>) -> Result<(), StepError> {
        if state.rotation().abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(StepError::InvalidState("state.theta outside (-pi/2, pi/2)"));
        }
        Ok(())
    }

    fn input_of(state: &State<Self>) -> Input2d {
        Input2d {
            u: state.u(),
            w: state.w(),
        }
    }

    fn deformation_of(input: &Input2d) -> [f64; 2] {
        [input.u, input.w]
    }

    fn input_from(d: &[f64]) -> Input2d {
        Input2d { u: d[0], w: d[1] }
    }

    fn integrate_with(
        p: &BearingParams,
        state0: &State<Self>,
        input: &Input2d,
        kind: TangentKind,
        opts: &NewtonOptions,
    ) -> Result<Step<Self>, StepError> {
        let d = Drive::new(input.u, input.w);
        let hist = LeadHistory {
            u0: state0.u(),
            z0: state0.z(),
        };
        let (state, sol) = solve_trial(&Equations2d::new(p), state0, &d, &hist, opts)?;
        let full = Tangent2d::of(&sol.sensitivities, &sol.extra);
        let tangent = match kind {
            TangentKind::None => None,
            TangentKind::Elastic => Self::initial_step(p)?.tangent,
            TangentKind::Consistent => Some(full),
        };
        if let Some(t) = &tangent {
            check_finite_tangent(t.k.as_slice())?;
            check_finite_tangent(t.moment.as_slice())?;
        }
        let regime = Regime {
            yielded_springs: sol.extra.section.yielded,
            lead_branch: sol.extra.lead_branch,
            u_sign: sign(input.u),
            increment_sign: sign(input.u - state0.u()),
        };
        let past_critical = matches!(kind, TangentKind::Consistent)
            && full.lateral_stiffness_at_constant_axial_load() < 0.0;
        Ok(Step {
            forces: Forces2d {
                shear: state.shear_force(),
                axial: state.axial_force(),
                moment: 0.5 * sol.extra.section.m2,
            },
            state,
            tangent,
            report: report_of(&sol, regime, past_critical),
        })
    }

    fn initial_step(p: &BearingParams) -> Result<Step<Self>, StepError> {
        let hist = LeadHistory { u0: 0.0, z0: 0.0 };
        let (lin, dx) = virgin_linearization(&Equations2d::new(p), &hist)?;
        let zero = nalgebra::SVector::<f64, NX>::zeros();
        Ok(Step {
            state: State::from_parts(&Drive::zeros(), &zero, &dx),
            forces: Forces2d::default(),
            tangent: Some(Tangent2d::of(&dx, &lin.extra)),
            report: StepReport {
                substeps: 1,
                ..StepReport::default()
            },
        })
    }

    fn lateral_stiffness(t: &Tangent2d) -> [f64; 1] {
        [t.lateral_stiffness_at_constant_axial_load()]
    }
}
