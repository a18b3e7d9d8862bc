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

use crate::bearing_equations::{Drive, DriveJacobian, LeadHistory, Unknowns, idx};
use crate::error::StepError;
use crate::local_newton::{self, NewtonOptions};
use crate::params::BearingParams;

/// Committed (or trial) state of one bearing: the deformation it was solved for and the
/// converged local unknowns. Flat layout, in this order ([`State::NAMES`]); units kN, mm,
/// rad. Nine `f64`, no hidden fields: it *is* the checkpoint.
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
}

impl State {
    /// Number of `f64` in the flat record.
    pub const LEN: usize = 9;
    /// Names of the flat record's entries, in order.
    pub const NAMES: [&'static str; 9] = ["u", "w", "F", "s", "theta", "v", "P", "F_L", "z"];

    /// The virgin state: undeformed, unloaded, `z = 0`.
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
        }
    }

    /// The flat record.
    pub fn to_flat(&self) -> [f64; 9] {
        [
            self.u,
            self.w,
            self.shear_force,
            self.shear_deformation,
            self.rotation,
            self.geometric_shortening,
            self.axial_force,
            self.lead_force,
            self.z,
        ]
    }

    /// Reads a flat record written by [`State::to_flat`], checking length, finiteness and
    /// the tilt range.
    pub fn from_flat(v: &[f64]) -> Result<State, StepError> {
        if v.len() != Self::LEN {
            return Err(StepError::InvalidState("flat state must have 9 values"));
        }
        let s = State {
            u: v[0],
            w: v[1],
            shear_force: v[2],
            shear_deformation: v[3],
            rotation: v[4],
            geometric_shortening: v[5],
            axial_force: v[6],
            lead_force: v[7],
            z: v[8],
        };
        s.check()?;
        Ok(s)
    }

    /// Checks that every entry is finite and the tilt is in `(−π/2, π/2)`.
    pub fn check(&self) -> Result<(), StepError> {
        for (name, value) in Self::NAMES.iter().zip(self.to_flat()) {
            if !value.is_finite() {
                return Err(StepError::NonFinite {
                    field: state_field(name),
                    value,
                });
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

    fn from_solution(d: Drive, x: &Unknowns) -> State {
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
        }
    }
}

fn state_field(name: &str) -> &'static str {
    match name {
        "u" => "state.u",
        "w" => "state.w",
        "F" => "state.F",
        "s" => "state.s",
        "theta" => "state.theta",
        "v" => "state.v",
        "P" => "state.P",
        "F_L" => "state.F_L",
        _ => "state.z",
    }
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
    let sol = local_newton::solve(p, &state0.unknowns(), d0, d, hist, opts)?;
    let x = sol.x;
    let state = State::from_solution(d, &x);
    let m2 = sol.lin.section.m2;
    let forces = Forces {
        shear: x[idx::F],
        axial: x[idx::P],
        moment: 0.5 * m2,
    };
    let tangent = match kind {
        TangentKind::None => None,
        TangentKind::Elastic => Some(*p.initial_tangent()),
        TangentKind::Consistent => {
            Some(tangent_from(p, &sol.lin).ok_or(StepError::NoConvergence {
                iterations: sol.iterations,
                substeps: sol.substeps,
                residual: sol.residual,
                u: d.u,
                w: d.w,
            })?)
        }
    };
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
                yielded_springs: sol.lin.section.yielded,
                lead_branch: sol.lin.lead_branch,
                u_sign: sign(d.u),
                increment_sign: sign(d.u - d0.u),
            },
            past_critical,
        },
    };
    state.check()?;
    if let Some(t) = &step.tangent {
        if !(t.k.iter().all(|v| v.is_finite()) && t.moment.iter().all(|v| v.is_finite())) {
            return Err(StepError::NonFinite {
                field: "tangent",
                value: f64::NAN,
            });
        }
    }
    Ok(step)
}

/// The condensed tangent of a converged linearization (MODEL.md §3).
pub(crate) fn tangent_from(
    p: &BearingParams,
    lin: &crate::bearing_equations::Linearization,
) -> Option<Tangent> {
    let dx = local_newton::condense(p, lin)?;
    let k = Matrix2::new(
        dx[(idx::F, 0)],
        dx[(idx::F, 1)],
        dx[(idx::P, 0)],
        dx[(idx::P, 1)],
    );
    let s = &lin.section;
    let moment = RowVector2::new(
        0.5 * (s.dm2_dtheta * dx[(idx::THETA, 0)] + s.dm2_dp * dx[(idx::P, 0)]),
        0.5 * (s.dm2_dtheta * dx[(idx::THETA, 1)] + s.dm2_dp * dx[(idx::P, 1)]),
    );
    Some(Tangent {
        k,
        moment,
        sensitivities: dx,
    })
}
