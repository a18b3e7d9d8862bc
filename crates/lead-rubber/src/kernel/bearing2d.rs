//! The 2-D bearing in the kernel (`docs/theory.md` §4, §7): inputs `(u, w)`, forces
//! `(F, P, M)`, the 2×2 tangent, and the record: the fixed part `u, w, F, s, θ, v, ε0,
//! F_L, z`, the sensitivities `dX/dd` row by row and `eps_max_peak` (24 values), then the
//! springs' memory `eps_max[k]` (one per spring).

use nalgebra::{Matrix2, RowVector2};
use serde::{Deserialize, Serialize};

use super::{
    Geometry, Outcome, Quantity, Scratch, Solution, State, Step, TangentKind, Trial,
    initial_step_of, record_trial, sign, solve_geometry, solve_trial, virgin_linearization,
};
use crate::equations::bearing2d::{
    Drive, DriveJacobian, Equations2d, Extra2d, History, Linearization, NX, idx,
};
use crate::error::StepError;
use crate::params::BearingParams;
use crate::physics::section::SectionResponse;
use crate::solve::{LocalSolution, NewtonOptions};

/// The 2-D bearing (marker type of [`Geometry`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Bearing2d;

/// Names of the fixed part of the record, in order: the deformation, the converged local
/// unknowns, the sensitivities `dX/dd` row by row (`d(X_i)/du`, `d(X_i)/dw`), and the
/// largest entry of the springs' memory.
const NAMES: [&str; 26] = [
    "u",
    "w",
    "F",
    "s",
    "theta",
    "v",
    "eps0",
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
    "deps0/du",
    "deps0/dw",
    "dF_L/du",
    "dF_L/dw",
    "dz/du",
    "dz/dw",
    "T_rise",
    "t_heat",
    "eps_max_peak",
];

/// Trial deformations of the 2-D bearing and the step's time increment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Input2d {
    /// Lateral deformation `u` (mm).
    pub u: f64,
    /// Vertical shortening `w` (mm, compression positive).
    pub w: f64,
    /// Time increment of the step from the committed state (s, `>= 0`; 0: a step
    /// without time, adiabatic for a heated lead core, `docs/theory.md` §13).
    #[serde(default)]
    pub dt: f64,
}

impl Input2d {
    /// The deformations `(u, w)` of a step without time (`dt = 0`).
    pub const fn new(u: f64, w: f64) -> Self {
        Input2d { u, w, dt: 0.0 }
    }

    /// The same deformations over the time increment `dt` (s).
    pub const fn with_dt(self, dt: f64) -> Self {
        Input2d { dt, ..self }
    }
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
    /// Lateral stiffness at constant axial force, `dF/du|_P = K_uu − K_uw·K_wu/K_ww`: the
    /// slope of `F` along the path `dw/du = −K_wu/K_ww` that holds `P`; it changes sign at
    /// the critical point (`docs/theory.md` §6). Where `P` does not depend on `u`
    /// (`K_wu = 0`, e.g. the cavitation plateau, where the whole `P` row is zero) holding
    /// `P` needs no vertical motion, so the path is `dw = 0` and the value `K_uu`, not
    /// `0/0`. Non-finite only where `P` is held by no lateral motion (`K_ww = 0`,
    /// `K_wu ≠ 0`): no such slope exists, and the response refuses it.
    pub fn lateral_stiffness_at_constant_axial_load(&self) -> f64 {
        let k = &self.k;
        if k[(1, 0)] == 0.0 {
            return k[(0, 0)];
        }
        k[(0, 0)] - k[(0, 1)] * k[(1, 0)] / k[(1, 1)]
    }

    /// The element tangent from the sensitivities `dX/dd`: the shear row, the axial row
    /// `dP/dd = −(N_ε·dε0/dd + N_θ·dθ/dd)` and the end moment's row by the chain rule
    /// through `M2(ε0, θ)`.
    fn of(dx: &DriveJacobian, e: &Extra2d) -> Tangent2d {
        let s = &e.section;
        let through = |a: f64, b: f64, j: usize| a * dx[(idx::E0, j)] + b * dx[(idx::THETA, j)];
        let k = Matrix2::new(
            dx[(idx::F, 0)],
            dx[(idx::F, 1)],
            -through(s.dn_de, s.dn_dphi.x, 0),
            -through(s.dn_de, s.dn_dphi.x, 1),
        );
        let moment = RowVector2::from_fn(|_, j| 0.5 * through(s.dm_de.x, s.dm_dphi[(0, 0)], j));
        Tangent2d { k, moment }
    }
}

impl<S: AsRef<[f64]>> State<Bearing2d, S> {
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
    const FIXED_LEN: usize = NAMES.len();
    const THREE_D: bool = false;
    const STATE_NAMES: &'static [&'static str] = &NAMES;
    const INPUT_NAMES: &'static [&'static str] = &["u", "w"];
    type Input = Input2d;
    type Deformation = [f64; 2];
    type Forces = Forces2d;
    type Tangent = Tangent2d;
    type Lateral = [f64; 1];
    type Solution = Solution<NX, 2>;

    fn quantity(q: Quantity) -> (usize, usize) {
        let i = match q {
            Quantity::ShearForce => idx::F,
            Quantity::ShearDeformation => idx::S,
            Quantity::Tilt => idx::THETA,
            Quantity::GeometricShortening => idx::V,
            Quantity::CentroidalStrain => idx::E0,
            Quantity::LeadForce => idx::FL,
            Quantity::Z => idx::Z,
        };
        (i, 1)
    }

    fn admissible(x: &[f64]) -> Result<(), StepError> {
        if x[idx::THETA].abs() >= super::TILT_LIMIT {
            return Err(StepError::InvalidState(
                "state.theta outside the model's range (-0.49 pi, 0.49 pi)",
            ));
        }
        Ok(())
    }

    fn deformation_of(input: &Input2d) -> [f64; 2] {
        [input.u, input.w]
    }

    fn input_from(d: &[f64], dt: f64) -> Input2d {
        Input2d::new(d[0], d[1]).with_dt(dt)
    }

    fn time_increment(input: &Input2d) -> f64 {
        input.dt
    }

    fn solve(
        p: &BearingParams,
        state0: &State<Self, &[f64]>,
        input: &Input2d,
        kind: TangentKind,
        opts: &NewtonOptions,
        scratch: &mut Scratch,
    ) -> Result<(Outcome<Self>, Solution<NX, 2>), StepError> {
        solve_geometry(p, state0, input, kind, opts, scratch)
    }

    fn record(p: &BearingParams, sol: &Solution<NX, 2>, state1: &mut [f64]) {
        record_trial::<Self, NX, 2>(p, sol, state1);
    }

    fn initial_step(p: &BearingParams) -> Result<Step<Self>, StepError> {
        initial_step_of::<Self, NX, 2>(p)
    }

    fn lateral_stiffness(t: &Tangent2d) -> [f64; 1] {
        [t.lateral_stiffness_at_constant_axial_load()]
    }

    fn axial_force(f: &Forces2d) -> f64 {
        f.axial
    }

    fn axial_row(t: &Tangent2d) -> [f64; 2] {
        [t.k[(1, 0)], t.k[(1, 1)]]
    }

    #[inline(never)]
    fn section_of(p: &BearingParams, r: &[f64]) -> SectionResponse {
        let k = Self::FIXED_LEN;
        let hist = crate::physics::section::SpringHistory::new(&r[k..], r[k - 1]);
        p.section()
            .respond_2d(r[2 + idx::E0], r[2 + idx::THETA], &hist)
    }
}

/// The 2-D parts of a state determination ([`solve_geometry`]).
impl Trial<NX, 2> for Bearing2d {
    type Plane = f64;

    fn solve_local(
        p: &BearingParams,
        state0: &State<Self, &[f64]>,
        d: &Drive,
        hist: &History<'_>,
        opts: &NewtonOptions,
    ) -> Result<LocalSolution<NX, 2, Extra2d>, StepError> {
        solve_trial(&Equations2d::new(p), state0, d, hist, opts)
    }

    fn virgin(
        p: &BearingParams,
        hist: &History<'_>,
    ) -> Result<(Linearization, DriveJacobian), StepError> {
        virgin_linearization(&Equations2d::new(p), hist)
    }

    fn tangent(dx: &DriveJacobian, e: &Extra2d) -> Tangent2d {
        Tangent2d::of(dx, e)
    }

    fn tangent_entries(t: &Tangent2d) -> [&[f64]; 2] {
        [t.k.as_slice(), t.moment.as_slice()]
    }

    fn past_critical(t: &Tangent2d, _u: f64) -> bool {
        t.lateral_stiffness_at_constant_axial_load() < 0.0
    }

    /// `sgn(u)`, `sgn(Δu)`.
    fn signs(u: f64, u0: f64) -> (i8, i8) {
        (sign(u), sign(u - u0))
    }

    /// `F`, `P = −N` and the end moment `M2/2`.
    fn forces(x: &nalgebra::SVector<f64, NX>, sec: &SectionResponse) -> Forces2d {
        Forces2d {
            shear: x[idx::F],
            axial: -sec.n,
            moment: 0.5 * sec.m.x,
        }
    }
}
