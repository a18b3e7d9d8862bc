//! The stateless kernel of the spatial (bidirectional) bearing,
//! `integrate3d(params, state0, input) -> (state1, forces, tangent)`, with the same
//! semantics as the planar [`crate::kernel`]: the result depends only on the committed
//! record and the trial deformation.

use nalgebra::{Matrix3, SMatrix, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::bearing_equations_3d::{
    self, DriveJacobian, LeadHistory3, NX, SpatialExtra, Unknowns, idx,
};
use crate::error::StepError;
use crate::kernel::{Regime, StepReport, TangentKind};
use crate::local_newton::NewtonOptions;
use crate::params::BearingParams;

const STATE3_NAMES: [&str; 51] = [
    "u_y",
    "u_z",
    "w",
    "F_y",
    "F_z",
    "s_y",
    "s_z",
    "phi_y",
    "phi_z",
    "v",
    "P",
    "F_L_y",
    "F_L_z",
    "z_y",
    "z_z",
    "dF_y/du_y",
    "dF_y/du_z",
    "dF_y/dw",
    "dF_z/du_y",
    "dF_z/du_z",
    "dF_z/dw",
    "ds_y/du_y",
    "ds_y/du_z",
    "ds_y/dw",
    "ds_z/du_y",
    "ds_z/du_z",
    "ds_z/dw",
    "dphi_y/du_y",
    "dphi_y/du_z",
    "dphi_y/dw",
    "dphi_z/du_y",
    "dphi_z/du_z",
    "dphi_z/dw",
    "dv/du_y",
    "dv/du_z",
    "dv/dw",
    "dP/du_y",
    "dP/du_z",
    "dP/dw",
    "dF_L_y/du_y",
    "dF_L_y/du_z",
    "dF_L_y/dw",
    "dF_L_z/du_y",
    "dF_L_z/du_z",
    "dF_L_z/dw",
    "dz_y/du_y",
    "dz_y/du_z",
    "dz_y/dw",
    "dz_z/du_y",
    "dz_z/du_z",
    "dz_z/dw",
];

/// Committed (or trial) state of a spatial bearing: deformation `(u_y, u_z, w)`, the 12
/// converged unknowns in [`idx`] order and their sensitivities `dX/dd` (12×3, row by
/// row). Flat layout in the order of [`State3d::NAMES`] (51 `f64`); units kN, mm, rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State3d {
    /// Lateral deformation `(u_y, u_z)` (mm).
    pub u: [f64; 2],
    /// Vertical shortening `w` (mm, compression positive).
    pub w: f64,
    /// Converged unknowns `(F, s, φ, v, P, F_L, z)`.
    pub unknowns: [f64; 12],
    /// `dX/dd`: row `i` is `[dX_i/du_y, dX_i/du_z, dX_i/dw]`.
    pub sensitivities: [[f64; 3]; 12],
}

impl State3d {
    /// Number of `f64` in the flat record.
    pub const LEN: usize = 51;
    /// Names of the flat record's entries, in order.
    pub const NAMES: [&'static str; 51] = STATE3_NAMES;

    /// Undeformed, unloaded, without sensitivities.
    pub const fn initial() -> State3d {
        State3d {
            u: [0.0; 2],
            w: 0.0,
            unknowns: [0.0; 12],
            sensitivities: [[0.0; 3]; 12],
        }
    }

    /// The virgin state with the initial tangent's sensitivities.
    pub fn virgin(p: &BearingParams) -> State3d {
        State3d {
            sensitivities: rows_of(p.initial_tangent_3d()),
            ..State3d::initial()
        }
    }

    /// The flat record.
    pub fn to_flat(&self) -> [f64; 51] {
        let mut out = [0.0; 51];
        out[0] = self.u[0];
        out[1] = self.u[1];
        out[2] = self.w;
        out[3..15].copy_from_slice(&self.unknowns);
        for (i, row) in self.sensitivities.iter().enumerate() {
            out[15 + 3 * i..18 + 3 * i].copy_from_slice(row);
        }
        out
    }

    /// Reads a flat record, checking length, finiteness and the tilt range.
    pub fn from_flat(v: &[f64]) -> Result<State3d, StepError> {
        if v.len() != Self::LEN {
            return Err(StepError::InvalidState(
                "flat 3-D state must have 51 values",
            ));
        }
        let mut s = State3d::initial();
        s.u = [v[0], v[1]];
        s.w = v[2];
        s.unknowns.copy_from_slice(&v[3..15]);
        for (i, row) in s.sensitivities.iter_mut().enumerate() {
            row.copy_from_slice(&v[15 + 3 * i..18 + 3 * i]);
        }
        s.check()?;
        Ok(s)
    }

    /// Every entry finite, tilt `|φ| < π/2`.
    pub fn check(&self) -> Result<(), StepError> {
        for (name, value) in Self::NAMES.iter().zip(self.to_flat()) {
            if !value.is_finite() {
                return Err(StepError::NonFiniteState { field: name, value });
            }
        }
        let phi = Vector2::new(self.unknowns[idx::PHI], self.unknowns[idx::PHI + 1]);
        if phi.norm() >= std::f64::consts::FRAC_PI_2 {
            return Err(StepError::InvalidState("state |phi| outside [0, pi/2)"));
        }
        Ok(())
    }

    fn x(&self) -> Unknowns {
        Unknowns::from(self.unknowns)
    }

    fn drive(&self) -> Vector3<f64> {
        Vector3::new(self.u[0], self.u[1], self.w)
    }

    /// First-order predictor `X0 + (dX/dd)·(d − d0)`.
    pub fn predict(&self, d: &Vector3<f64>) -> Unknowns {
        let dd = d - self.drive();
        let mut x = self.x();
        for (i, row) in self.sensitivities.iter().enumerate() {
            x[i] += row[0] * dd[0] + row[1] * dd[1] + row[2] * dd[2];
        }
        x
    }

    /// Shear force `(F_y, F_z)`.
    pub fn shear_force(&self) -> [f64; 2] {
        [self.unknowns[idx::F], self.unknowns[idx::F + 1]]
    }

    /// Axial force `P` (compression positive).
    pub fn axial_force(&self) -> f64 {
        self.unknowns[idx::P]
    }

    /// Bouc–Wen vector `z`.
    pub fn z(&self) -> [f64; 2] {
        [self.unknowns[idx::Z], self.unknowns[idx::Z + 1]]
    }
}

fn rows_of(m: &DriveJacobian) -> [[f64; 3]; 12] {
    let mut out = [[0.0; 3]; 12];
    for (i, row) in out.iter_mut().enumerate() {
        *row = [m[(i, 0)], m[(i, 1)], m[(i, 2)]];
    }
    out
}

/// Trial deformations of the spatial basic system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Input3d {
    /// Lateral deformation `(u_y, u_z)` (mm).
    pub u: [f64; 2],
    /// Vertical shortening `w` (mm, compression positive).
    pub w: f64,
}

/// Forces of the spatial basic system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Forces3d {
    /// Shear force `(F_y, F_z)` (kN).
    pub shear: [f64; 2],
    /// Axial force `P` (kN, compression positive).
    pub axial: f64,
    /// End moment vector of the spring sets at each plate, `M2(|φ|,P)·φ̂/2` (kN·mm), in
    /// the lean convention (parallel to the tilt).
    pub moment: [f64; 2],
}

/// Tangent of the spatial basic forces with respect to `d = (u_y, u_z, w)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent3d {
    /// Rows `(F_y, F_z, P)`, columns `(u_y, u_z, w)` (kN/mm).
    pub k: Matrix3<f64>,
    /// Rows of the end moment vector (kN).
    pub moment: SMatrix<f64, 2, 3>,
    /// All sensitivities `dX/dd` (12×3).
    pub sensitivities: DriveJacobian,
}

impl Tangent3d {
    /// Lateral stiffness at constant axial force, `K_ss − K_sw·K_ws/K_ww` (2×2).
    pub fn lateral_stiffness_at_constant_axial_load(&self) -> nalgebra::Matrix2<f64> {
        let k = &self.k;
        nalgebra::Matrix2::from_fn(|i, j| k[(i, j)] - k[(i, 2)] * k[(2, j)] / k[(2, 2)])
    }
}

/// Everything one spatial state determination returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step3d {
    /// The trial state.
    pub state: State3d,
    /// Basic forces.
    pub forces: Forces3d,
    /// Tangent, if requested.
    pub tangent: Option<Tangent3d>,
    /// Diagnostics (`past_critical`: the lateral stiffness at constant `P` along the
    /// current displacement is negative).
    pub report: StepReport,
}

pub(crate) fn tangent_of(dx: &DriveJacobian, e: &SpatialExtra) -> Tangent3d {
    let k = Matrix3::from_fn(|i, j| {
        let row = if i < 2 { idx::F + i } else { idx::P };
        dx[(row, j)]
    });
    let moment = SMatrix::<f64, 2, 3>::from_fn(|i, j| {
        0.5 * ((0..2)
            .map(|c| e.dmoment_dphi[(i, c)] * dx[(idx::PHI + c, j)])
            .sum::<f64>()
            + e.dmoment_dp[i] * dx[(idx::P, j)])
    });
    Tangent3d {
        k,
        moment,
        sensitivities: *dx,
    }
}

/// The stateless spatial kernel with default solver options.
pub fn integrate3d(
    p: &BearingParams,
    state0: &State3d,
    input: &Input3d,
    kind: TangentKind,
) -> Result<Step3d, StepError> {
    integrate3d_with(p, state0, input, kind, &NewtonOptions::default())
}

/// [`integrate3d`] with explicit solver options.
pub fn integrate3d_with(
    p: &BearingParams,
    state0: &State3d,
    input: &Input3d,
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<Step3d, StepError> {
    for (field, value) in [("u_y", input.u[0]), ("u_z", input.u[1]), ("w", input.w)] {
        if !value.is_finite() {
            return Err(StepError::NonFinite { field, value });
        }
    }
    let d0 = state0.drive();
    let d = Vector3::new(input.u[0], input.u[1], input.w);
    let hist = LeadHistory3 {
        u0: Vector2::new(state0.u[0], state0.u[1]),
        z0: Vector2::new(state0.unknowns[idx::Z], state0.unknowns[idx::Z + 1]),
    };
    let start = state0.predict(&d);
    let sol = bearing_equations_3d::solve(p, &start, &state0.x(), &d0, &d, &hist, opts)?;
    let x = sol.x;
    let mut unknowns = [0.0; NX];
    unknowns.copy_from_slice(x.as_slice());
    let state = State3d {
        u: input.u,
        w: input.w,
        unknowns,
        sensitivities: rows_of(&sol.sensitivities),
    };
    let m = sol.extra.moment;
    let forces = Forces3d {
        shear: [x[idx::F], x[idx::F + 1]],
        axial: x[idx::P],
        moment: [0.5 * m[0], 0.5 * m[1]],
    };
    let full = tangent_of(&sol.sensitivities, &sol.extra);
    let tangent = match kind {
        TangentKind::None => None,
        TangentKind::Elastic => Some(tangent_of(p.initial_tangent_3d(), &SpatialExtra::default())),
        TangentKind::Consistent => Some(full),
    };
    let u = Vector2::new(input.u[0], input.u[1]);
    let du = u - hist.u0;
    let past_critical = u.norm() > 0.0 && {
        let e = u / u.norm();
        e.dot(&(full.lateral_stiffness_at_constant_axial_load() * e)) < 0.0
    };
    let sign = |v: f64| {
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let step = Step3d {
        state,
        forces,
        tangent,
        report: StepReport {
            iterations: sol.iterations,
            substeps: sol.substeps,
            residual: sol.residual,
            regime: Regime {
                yielded_springs: sol.extra.section.yielded,
                lead_branch: sol.extra.lead_branch,
                u_sign: sign(u.norm()),
                increment_sign: sign(du.dot(&u)),
            },
            past_critical: matches!(kind, TangentKind::Consistent) && past_critical,
        },
    };
    state.check()?;
    if !full.k.iter().all(|v| v.is_finite()) {
        return Err(StepError::NonFinite {
            field: "tangent",
            value: f64::NAN,
        });
    }
    Ok(step)
}
