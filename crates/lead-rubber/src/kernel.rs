//! The stateless kernel `integrate(params, state0, input) -> (state1, forces, tangent)`,
//! MFront/MGIS style: the host owns a flat committed-state record, the kernel reads it,
//! solves the trial and returns the trial record. Committing is copying `state1` over
//! `state0`; reverting is dropping `state1`.
//!
//! The result depends only on `(params, state0, input)`: the Newton iteration always
//! starts from the committed unknowns stored in `state0`, never from an earlier trial, so
//! a repeated trial is bit-identical whatever the host did in between.

use nalgebra::{Matrix2, RowVector2};
use serde::{Deserialize, Serialize};

use crate::bearing_equations::{self, Drive, DriveJacobian, LeadHistory, Unknowns, idx};
use crate::error::StepError;
use crate::local_newton::NewtonOptions;
use crate::params::BearingParams;

/// Names of the flat state record, in order: the deformation, the converged local
/// unknowns, then the sensitivities `dX/dd` row by row (`d(X_i)/du`, `d(X_i)/dw`).
const STATE_NAMES: [&str; 23] = [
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

/// Committed (or trial) state of one bearing: the deformation it was solved for, the
/// converged local unknowns, and their sensitivities to the deformation. Flat layout in
/// the order of [`State::NAMES`]; units kN, mm, rad. No hidden fields: it *is* the
/// checkpoint.
///
/// The history that matters physically is `(u, z)` (the lead core). The other unknowns
/// make the next Newton start exact to repeat, and the sensitivities `dX/dd` (the
/// consistent tangent at this state) give the first-order predictor
/// `X0 + (dX/dd)·Δd` of the next trial and the exact committed tangent after a restart.
/// All-zero sensitivities are valid (no predictor).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// Lateral deformation `u` (mm).
    pub u: f64,
    /// Vertical shortening `w` (mm, compression positive).
    pub w: f64,
    /// Shear force `F` (kN).
    pub shear_force: f64,
    /// Shear-spring deformation `s` (mm).
    pub shear_deformation: f64,
    /// Column tilt `θ` (rad).
    pub rotation: f64,
    /// Geometric shortening `v` (mm).
    pub geometric_shortening: f64,
    /// Axial force `P` (kN, compression positive).
    pub axial_force: f64,
    /// Lead force `F_L` (kN).
    pub lead_force: f64,
    /// Bouc–Wen variable `z` (mm).
    pub z: f64,
    /// `dX/dd` at this state: row `i` is `[dX_i/du, dX_i/dw]`, rows in [`idx`] order.
    pub sensitivities: [[f64; 2]; 7],
}

impl State {
    /// Number of `f64` in the flat record.
    pub const LEN: usize = 23;
    /// Names of the flat record's entries, in order.
    pub const NAMES: [&'static str; 23] = STATE_NAMES;

    /// The undeformed, unloaded state, `z = 0`, without sensitivities.
    pub const fn initial() -> State {
        State {
            u: 0.0,
            w: 0.0,
            shear_force: 0.0,
            shear_deformation: 0.0,
            rotation: 0.0,
            geometric_shortening: 0.0,
            axial_force: 0.0,
            lead_force: 0.0,
            z: 0.0,
            sensitivities: [[0.0; 2]; 7],
        }
    }

    /// The virgin state of a bearing: [`State::initial`] with the initial tangent's
    /// sensitivities (the best predictor for the first trial).
    pub fn virgin(p: &BearingParams) -> State {
        State {
            sensitivities: rows_of(&p.initial_tangent().sensitivities),
            ..State::initial()
        }
    }

    /// The sensitivities as a matrix.
    pub fn sensitivity_matrix(&self) -> DriveJacobian {
        DriveJacobian::from_fn(|i, j| self.sensitivities[i][j])
    }

    /// The flat record.
    #[inline]
    pub fn to_flat(&self) -> [f64; 23] {
        let mut out = [0.0; 23];
        out[..9].copy_from_slice(&[
            self.u,
            self.w,
            self.shear_force,
            self.shear_deformation,
            self.rotation,
            self.geometric_shortening,
            self.axial_force,
            self.lead_force,
            self.z,
        ]);
        for (i, row) in self.sensitivities.iter().enumerate() {
            out[9 + 2 * i] = row[0];
            out[10 + 2 * i] = row[1];
        }
        out
    }

    /// Reads a flat record written by [`State::to_flat`] in one pass over the slice,
    /// checking length, finiteness (naming the first bad entry) and the tilt range.
    #[inline]
    pub fn from_flat(v: &[f64]) -> Result<State, StepError> {
        let v: &[f64; 23] = v
            .try_into()
            .map_err(|_| StepError::InvalidState("flat state must have 23 values"))?;
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(StepError::NonFiniteState {
                field: Self::NAMES[i],
                value: v[i],
            });
        }
        if v[4].abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(StepError::InvalidState("state.theta outside (-pi/2, pi/2)"));
        }
        let mut sensitivities = [[0.0; 2]; 7];
        for (i, row) in sensitivities.iter_mut().enumerate() {
            *row = [v[9 + 2 * i], v[10 + 2 * i]];
        }
        Ok(State {
            u: v[0],
            w: v[1],
            shear_force: v[2],
            shear_deformation: v[3],
            rotation: v[4],
            geometric_shortening: v[5],
            axial_force: v[6],
            lead_force: v[7],
            z: v[8],
            sensitivities,
        })
    }

    /// Checks that every entry is finite and the tilt is in `(−π/2, π/2)`.
    pub fn check(&self) -> Result<(), StepError> {
        for (name, value) in Self::NAMES.iter().zip(self.to_flat()) {
            if !value.is_finite() {
                return Err(StepError::NonFiniteState { field: name, value });
            }
        }
        if self.rotation.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(StepError::InvalidState("state.theta outside (-pi/2, pi/2)"));
        }
        Ok(())
    }

    /// Local unknowns `X` stored in the record.
    pub fn unknowns(&self) -> Unknowns {
        Unknowns::from([
            self.shear_force,
            self.shear_deformation,
            self.rotation,
            self.geometric_shortening,
            self.axial_force,
            self.lead_force,
            self.z,
        ])
    }

    /// First-order predictor of the unknowns at deformation `(u, w)`:
    /// `X0 + (dX/dd)·(d − d0)`.
    pub fn predict(&self, u: f64, w: f64) -> Unknowns {
        let (du, dw) = (u - self.u, w - self.w);
        let mut x = self.unknowns();
        for (i, row) in self.sensitivities.iter().enumerate() {
            x[i] += row[0] * du + row[1] * dw;
        }
        x
    }

    fn from_solution(d: Drive, x: &Unknowns, sensitivities: [[f64; 2]; 7]) -> State {
        State {
            u: d.u,
            w: d.w,
            shear_force: x[idx::F],
            shear_deformation: x[idx::S],
            rotation: x[idx::THETA],
            geometric_shortening: x[idx::V],
            axial_force: x[idx::P],
            lead_force: x[idx::FL],
            z: x[idx::Z],
            sensitivities,
        }
    }
}

/// Rows of a 7×2 sensitivity matrix as the state's nested array.
fn rows_of(m: &DriveJacobian) -> [[f64; 2]; 7] {
    let mut out = [[0.0; 2]; 7];
    for (i, row) in out.iter_mut().enumerate() {
        *row = [m[(i, 0)], m[(i, 1)]];
    }
    out
}

/// Trial deformations of the basic system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Input {
    /// Lateral deformation `u` (mm).
    pub u: f64,
    /// Vertical shortening `w` (mm, compression positive).
    pub w: f64,
}

/// Which tangent to return (MGIS numbering where it overlaps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(i32)]
pub enum TangentKind {
    /// No tangent (saves one factorisation).
    None = 0,
    /// The initial elastic tangent (virgin state).
    Elastic = 1,
    /// The consistent tangent of the converged trial (static condensation).
    Consistent = 4,
}

/// Forces of the basic system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Forces {
    /// Shear force `F` (kN).
    pub shear: f64,
    /// Axial force `P` (kN, compression positive).
    pub axial: f64,
    /// End moment `M2/2` at each plate (kN·mm), `M2 = F(h'−v) + P·u`.
    pub moment: f64,
}

/// Tangent of the basic forces with respect to `d = (u, w)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent {
    /// `[[∂F/∂u, ∂F/∂w], [∂P/∂u, ∂P/∂w]]` (kN/mm).
    pub k: Matrix2<f64>,
    /// `[∂M/∂u, ∂M/∂w]` of the end moment `M2/2` (kN).
    pub moment: RowVector2<f64>,
    /// All sensitivities `dX/dd` (7×2), rows in [`idx`] order.
    pub sensitivities: DriveJacobian,
}

impl Tangent {
    /// Lateral stiffness at constant axial force, `dF/du|_P = K_uu − K_uw·K_wu/K_ww`; it
    /// changes sign at the critical point (MODEL.md §3).
    pub fn lateral_stiffness_at_constant_axial_load(&self) -> f64 {
        self.k[(0, 0)] - self.k[(0, 1)] * self.k[(1, 0)] / self.k[(1, 1)]
    }
}

/// Smoothness regime of a converged state: which piece of the piecewise-smooth model is
/// active. Equal regimes at `d ± h` mean a finite-difference stencil crosses no kink.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Regime {
    /// Cavitated springs per set (signed by side; see [`crate::section::SectionResponse`]).
    pub yielded_springs: i32,
    /// Bouc–Wen branch `sgn(z·Δu)`.
    pub lead_branch: i8,
    /// `sgn(u)` (the shear spring uses `|u|`).
    pub u_sign: i8,
    /// `sgn(Δu)`.
    pub increment_sign: i8,
}

/// Diagnostics of one state determination.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Local Newton iterations (all attempts).
    pub iterations: u32,
    /// Sub-steps used (1 = none).
    pub substeps: u32,
    /// Final scaled residual.
    pub residual: f64,
    /// Active regime (for kink detection).
    pub regime: Regime,
    /// `dF/du|_P < 0` (past the critical point); only set when a consistent tangent was
    /// computed.
    pub past_critical: bool,
}

/// Everything one state determination returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The trial state (becomes the committed state on commit).
    pub state: State,
    /// Basic forces.
    pub forces: Forces,
    /// Tangent, if requested.
    pub tangent: Option<Tangent>,
    /// Diagnostics.
    pub report: StepReport,
}

fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

fn check_input(input: &Input) -> Result<(), StepError> {
    if !input.u.is_finite() {
        return Err(StepError::NonFinite {
            field: "u",
            value: input.u,
        });
    }
    if !input.w.is_finite() {
        return Err(StepError::NonFinite {
            field: "w",
            value: input.w,
        });
    }
    Ok(())
}

/// The stateless kernel with default solver options: solves the trial `input` from the
/// committed `state0`. Never modifies anything; on error nothing is produced.
pub fn integrate(
    p: &BearingParams,
    state0: &State,
    input: &Input,
    kind: TangentKind,
) -> Result<Step, StepError> {
    integrate_with(p, state0, input, kind, &NewtonOptions::default())
}

/// [`integrate`] with explicit solver options.
pub fn integrate_with(
    p: &BearingParams,
    state0: &State,
    input: &Input,
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<Step, StepError> {
    check_input(input)?;
    let d0 = Drive {
        u: state0.u,
        w: state0.w,
    };
    let d = Drive {
        u: input.u,
        w: input.w,
    };
    let hist = LeadHistory {
        u0: state0.u,
        z0: state0.z,
    };
    let start = state0.predict(d.u, d.w);
    let sol = bearing_equations::solve(p, &start, &state0.unknowns(), d0, d, hist, opts)?;
    let x = sol.x;
    let m2 = sol.extra.section.m2;
    let forces = Forces {
        shear: x[idx::F],
        axial: x[idx::P],
        moment: 0.5 * m2,
    };
    let tangent = match kind {
        TangentKind::None => None,
        TangentKind::Elastic => Some(*p.initial_tangent()),
        TangentKind::Consistent => Some(tangent_of(&sol.sensitivities, &sol.extra.section)),
    };
    // The finish of the local solve always yields the sensitivities (one factorisation
    // serves the tangent and the final correction), so every state carries them.
    let state = State::from_solution(d, &x, rows_of(&sol.sensitivities));
    let past_critical = matches!(kind, TangentKind::Consistent)
        && tangent.is_some_and(|t| t.lateral_stiffness_at_constant_axial_load() < 0.0);
    let step = Step {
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
                u_sign: sign(d.u),
                increment_sign: sign(d.u - d0.u),
            },
            past_critical,
        },
    };
    state.check()?;
    if let Some(t) = &step.tangent
        && !(t.k.iter().all(|v| v.is_finite()) && t.moment.iter().all(|v| v.is_finite()))
    {
        return Err(StepError::NonFinite {
            field: "tangent",
            value: f64::NAN,
        });
    }
    Ok(step)
}

/// The condensed tangent of a converged linearization (MODEL.md §3).
pub(crate) fn tangent_from(
    p: &BearingParams,
    lin: &crate::bearing_equations::Linearization,
) -> Option<Tangent> {
    let dx = bearing_equations::condense(p, lin)?;
    Some(tangent_of(&dx, &lin.extra.section))
}

/// The element tangent from the sensitivities `dX/dd`: rows `F` and `P`, and the end
/// moment's row by the chain rule through `M2(θ, P)`.
fn tangent_of(dx: &DriveJacobian, s: &crate::section::SectionResponse) -> Tangent {
    let k = Matrix2::new(
        dx[(idx::F, 0)],
        dx[(idx::F, 1)],
        dx[(idx::P, 0)],
        dx[(idx::P, 1)],
    );
    let moment = RowVector2::new(
        0.5 * (s.dm2_dtheta * dx[(idx::THETA, 0)] + s.dm2_dp * dx[(idx::P, 0)]),
        0.5 * (s.dm2_dtheta * dx[(idx::THETA, 1)] + s.dm2_dp * dx[(idx::P, 1)]),
    );
    Tangent {
        k,
        moment,
        sensitivities: *dx,
    }
}
