//! The 3-D (bidirectional) bearing in the kernel (`docs/theory.md` §9), with the same
//! semantics as the 2-D one: inputs `(u_y, u_z, w)`, forces `(F_y, F_z, P, M_y, M_z)`,
//! the tangent, and the record: the fixed part — the deformation, the 12 unknowns
//! `(F, s, φ, v, ε0, F_L, z)` (vectors as `y, z` pairs), their sensitivities (12×3, row by
//! row), the lead core's thermal state `T_rise, t_heat` and `eps_max_peak` (54 values) —
//! then the fibres' memory `eps_max[k]` (one per grid cell of the section).

use nalgebra::{Matrix2, Matrix3, SMatrix, Vector2};
use serde::{Deserialize, Serialize};

use super::{
    Geometry, Outcome, Quantity, Scratch, Solution, State, Step, TangentKind, Trial,
    initial_step_of, record_trial, sign, solve_geometry, solve_trial, virgin_linearization,
};
use crate::equations::bearing3d::{
    Drive, DriveJacobian, Equations3d, Extra3d, History, Linearization, NX, idx,
};
use crate::error::StepError;
use crate::params::BearingParams;
use crate::physics::section::SectionResponse;
use crate::solve::{LocalSolution, NewtonOptions};

/// The 3-D bearing (marker type of [`Geometry`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Bearing3d;

/// Names of the fixed part of the record (module docs).
const NAMES: [&str; 54] = [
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
    "eps0",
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
    "deps0/du_y",
    "deps0/du_z",
    "deps0/dw",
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
    "T_rise",
    "t_heat",
    "eps_max_peak",
];

/// Trial deformations of the 3-D bearing and the step's time increment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Input3d {
    /// Lateral deformation `(u_y, u_z)` (mm).
    pub u: [f64; 2],
    /// Vertical shortening `w` (mm, compression positive).
    pub w: f64,
    /// Time increment of the step from the committed state (s, `>= 0`; 0: a step
    /// without time, adiabatic for a heated lead core, `docs/theory.md` §13).
    #[serde(default)]
    pub dt: f64,
}

impl Input3d {
    /// The deformations `(u_y, u_z, w)` of a step without time (`dt = 0`).
    pub const fn new(u: [f64; 2], w: f64) -> Self {
        Input3d { u, w, dt: 0.0 }
    }

    /// The same deformations over the time increment `dt` (s).
    pub const fn with_dt(self, dt: f64) -> Self {
        Input3d { dt, ..self }
    }
}

/// Forces of the 3-D basic system.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Forces3d {
    /// Shear force `(F_y, F_z)` (kN).
    pub shear: [f64; 2],
    /// Axial force `P` (kN, compression positive).
    pub axial: f64,
    /// End moment vector of the spring sets at each plate, `M(ε0, φ)/2` (kN·mm), in the
    /// lean convention (parallel to the tilt while no spring carries damage memory).
    pub moment: [f64; 2],
}

/// Tangent of the 3-D basic forces with respect to `d = (u_y, u_z, w)`. The
/// sensitivities of every unknown are in the trial record ([`State::sensitivities`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent3d {
    /// Rows `(F_y, F_z, P)`, columns `(u_y, u_z, w)` (kN/mm).
    pub k: Matrix3<f64>,
    /// Rows of the end moment vector (kN).
    pub moment: SMatrix<f64, 2, 3>,
}

impl Tangent3d {
    /// Lateral stiffness at constant axial force, `K_ss − K_sw·K_ws/K_ww` (2×2), as
    /// [`super::Tangent2d::lateral_stiffness_at_constant_axial_load`]: where `P` does not depend
    /// on the lateral deformation (`K_ws = 0`, e.g. the cavitation plateau) it is `K_ss`,
    /// the path that holds `P` being `dw = 0`.
    pub fn lateral_stiffness_at_constant_axial_load(&self) -> Matrix2<f64> {
        let k = &self.k;
        if k[(2, 0)] == 0.0 && k[(2, 1)] == 0.0 {
            return k.fixed_view::<2, 2>(0, 0).into_owned();
        }
        Matrix2::from_fn(|i, j| k[(i, j)] - k[(i, 2)] * k[(2, j)] / k[(2, 2)])
    }

    /// The element tangent from the sensitivities `dX/dd`: the shear rows, the axial row
    /// `dP/dd = −(N_ε·dε0/dd + N_φ·dφ/dd)` and the end moment's rows by the chain rule
    /// through `M(ε0, φ)`.
    fn of(dx: &DriveJacobian, e: &Extra3d) -> Tangent3d {
        let s = &e.section;
        let dphi = |c: usize, j: usize| dx[(idx::PHI + c, j)];
        let k = Matrix3::from_fn(|i, j| {
            if i < 2 {
                dx[(idx::F + i, j)]
            } else {
                -(s.dn_de * dx[(idx::E0, j)] + s.dn_dphi.x * dphi(0, j) + s.dn_dphi.y * dphi(1, j))
            }
        });
        let moment = SMatrix::<f64, 2, 3>::from_fn(|i, j| {
            0.5 * (s.dm_de[i] * dx[(idx::E0, j)]
                + s.dm_dphi[(i, 0)] * dphi(0, j)
                + s.dm_dphi[(i, 1)] * dphi(1, j))
        });
        Tangent3d { k, moment }
    }
}

impl<S: AsRef<[f64]>> State<Bearing3d, S> {
    fn pair(&self, i: usize) -> [f64; 2] {
        [self.unknowns()[i], self.unknowns()[i + 1]]
    }

    /// Lateral deformation `(u_y, u_z)` (mm).
    pub fn u(&self) -> [f64; 2] {
        [self.deformation()[0], self.deformation()[1]]
    }

    /// Shear force `(F_y, F_z)` (kN).
    pub fn shear_force(&self) -> [f64; 2] {
        self.pair(idx::F)
    }

    /// Shear-spring deformation `(s_y, s_z)` (mm).
    pub fn shear_deformation(&self) -> [f64; 2] {
        self.pair(idx::S)
    }

    /// Tilt vector `(φ_y, φ_z)` (rad).
    pub fn rotation(&self) -> [f64; 2] {
        self.pair(idx::PHI)
    }

    /// Lead-core force `(F_L_y, F_L_z)` (kN).
    pub fn lead_force(&self) -> [f64; 2] {
        self.pair(idx::FL)
    }

    /// Bouc–Wen vector `(z_y, z_z)` (mm).
    pub fn z(&self) -> [f64; 2] {
        self.pair(idx::Z)
    }
}

impl Geometry for Bearing3d {
    const NAME: &'static str = "3-D";
    const ND: usize = 3;
    const NX: usize = NX;
    const FIXED_LEN: usize = NAMES.len();
    const THREE_D: bool = true;
    const STATE_NAMES: &'static [&'static str] = &NAMES;
    const INPUT_NAMES: &'static [&'static str] = &["u_y", "u_z", "w"];
    type Input = Input3d;
    type Deformation = [f64; 3];
    type Forces = Forces3d;
    type Tangent = Tangent3d;
    type Lateral = [f64; 4];
    type Solution = Solution<NX, 3>;

    fn quantity(q: Quantity) -> (usize, usize) {
        match q {
            Quantity::ShearForce => (idx::F, 2),
            Quantity::ShearDeformation => (idx::S, 2),
            Quantity::Tilt => (idx::PHI, 2),
            Quantity::GeometricShortening => (idx::V, 1),
            Quantity::CentroidalStrain => (idx::E0, 1),
            Quantity::LeadForce => (idx::FL, 2),
            Quantity::Z => (idx::Z, 2),
        }
    }

    fn admissible(x: &[f64]) -> Result<(), StepError> {
        // |φ| as the local Newton computes it, so that every solution passes.
        let (py, pz) = (x[idx::PHI], x[idx::PHI + 1]);
        if (py * py + pz * pz).sqrt() >= super::TILT_LIMIT {
            return Err(StepError::InvalidState(
                "state |phi| outside the model's range [0, 0.49 pi)",
            ));
        }
        Ok(())
    }

    fn deformation_of(input: &Input3d) -> [f64; 3] {
        [input.u[0], input.u[1], input.w]
    }

    fn input_from(d: &[f64], dt: f64) -> Input3d {
        Input3d::new([d[0], d[1]], d[2]).with_dt(dt)
    }

    fn time_increment(input: &Input3d) -> f64 {
        input.dt
    }

    fn solve(
        p: &BearingParams,
        state0: &State<Self, &[f64]>,
        input: &Input3d,
        kind: TangentKind,
        opts: &NewtonOptions,
        scratch: &mut Scratch,
    ) -> Result<(Outcome<Self>, Solution<NX, 3>), StepError> {
        solve_geometry(p, state0, input, kind, opts, scratch)
    }

    fn record(p: &BearingParams, sol: &Solution<NX, 3>, state1: &mut [f64]) {
        record_trial::<Self, NX, 3>(p, sol, state1);
    }

    fn initial_step(p: &BearingParams) -> Result<Step<Self>, StepError> {
        initial_step_of::<Self, NX, 3>(p)
    }

    fn lateral_stiffness(t: &Tangent3d) -> [f64; 4] {
        let m = t.lateral_stiffness_at_constant_axial_load();
        [m[(0, 0)], m[(1, 0)], m[(0, 1)], m[(1, 1)]]
    }

    fn axial_force(f: &Forces3d) -> f64 {
        f.axial
    }

    fn axial_row(t: &Tangent3d) -> [f64; 3] {
        [t.k[(2, 0)], t.k[(2, 1)], t.k[(2, 2)]]
    }

    #[inline(never)]
    fn section_of(p: &BearingParams, r: &[f64]) -> SectionResponse {
        let k = Self::FIXED_LEN;
        let hist = crate::physics::section::SpringHistory::new(&r[k..], r[k - 1]);
        p.section().respond_3d(
            r[3 + idx::E0],
            &Vector2::new(r[3 + idx::PHI], r[4 + idx::PHI]),
            &hist,
        )
    }
}

/// The 3-D parts of a state determination ([`solve_geometry`]).
impl Trial<NX, 3> for Bearing3d {
    type Plane = Vector2<f64>;

    fn solve_local(
        p: &BearingParams,
        state0: &State<Self, &[f64]>,
        d: &Drive,
        hist: &History<'_>,
        opts: &NewtonOptions,
    ) -> Result<LocalSolution<NX, 3, Extra3d>, StepError> {
        solve_trial(&Equations3d(p), state0, d, hist, opts)
    }

    fn virgin(
        p: &BearingParams,
        hist: &History<'_>,
    ) -> Result<(Linearization, DriveJacobian), StepError> {
        virgin_linearization(&Equations3d(p), hist)
    }

    fn tangent(dx: &DriveJacobian, e: &Extra3d) -> Tangent3d {
        Tangent3d::of(dx, e)
    }

    fn tangent_entries(t: &Tangent3d) -> [&[f64]; 2] {
        [t.k.as_slice(), t.moment.as_slice()]
    }

    /// Along the displacement: `ê·K·ê < 0`, `ê = u/|u|` (never at `u = 0`).
    fn past_critical(t: &Tangent3d, u: Vector2<f64>) -> bool {
        u.norm() > 0.0 && {
            let e = u / u.norm();
            e.dot(&(t.lateral_stiffness_at_constant_axial_load() * e)) < 0.0
        }
    }

    /// `sgn(|u|)`, `sgn(Δu·u)`.
    fn signs(u: Vector2<f64>, u0: Vector2<f64>) -> (i8, i8) {
        (sign(u.norm()), sign((u - u0).dot(&u)))
    }

    /// `F`, `P = −N` and the end moment vector `M/2`.
    fn forces(x: &nalgebra::SVector<f64, NX>, sec: &SectionResponse) -> Forces3d {
        Forces3d {
            shear: [x[idx::F], x[idx::F + 1]],
            axial: -sec.n,
            moment: [0.5 * sec.m.x, 0.5 * sec.m.y],
        }
    }
}
