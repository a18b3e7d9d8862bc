//! Gravity, then the ground-motion time history.
//!
//! * Gravity: static, load-controlled in `analysis.gravity_steps` equal increments, full
//!   Newton on `R = K_s·q + Σ f_b(q) − λ·F_g`, each increment committed.
//! * Earthquake: Newmark average acceleration (γ = ½, β = ¼), starting from the gravity
//!   state at rest; per step full Newton on the global residual
//!   `R = M·a + C·v + K_s·q + Σ f_b(q) − F_g + Σ_d M·ι_d·a_g,d(t)`, every iteration
//!   with the bearings' consistent tangents (never modified Newton). `q` are
//!   displacements relative to the ground.
//! * Convergence: `r = ‖R/s‖₂ / W ≤ tolerance`, with `s` the DOF length scale (moments
//!   divided by `L_ref`) and `W` the total weight. Each step records its residual
//!   sequence, so the quadratic rate `r_{k+1}/r_k²` can be checked.
//! * A recoverable element error, a singular system or a step that does not converge
//!   is retried with half the step, down to `analysis.max_step_cuts` halvings; then the
//!   run stops with a [`BearingFailure`] naming the bearing, the time and its
//!   displacement.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use lead_rubber::{ElementError, StepError};

use crate::bearing::BearingExt;
use crate::error::{BearingFailure, SolverError};
use crate::ground_motion::GroundMotion;
use crate::linalg::GlobalMatrix;
use crate::model::{Model, SolverChoice};

/// Newmark parameters (average acceleration).
pub const GAMMA: f64 = 0.5;
/// Newmark β.
pub const BETA: f64 = 0.25;

/// Residual ratios `r_{k+1}/r_k²` are only formed while `r_{k+1}` is above this floor
/// (and above the step's round-off floor): below it the residual is round-off, not a
/// convergence rate.
pub const RATIO_FLOOR: f64 = 1e-12;

/// The round-off floor of a residual norm is `FLOOR_FACTOR·ε·‖Σ|terms|‖/W`: the scaled
/// magnitude of everything summed into the residual (the inertia terms grow as 1/dt²,
/// so after step cuts the floor can exceed the tolerance). A step is converged when
/// `r ≤ max(tolerance, floor)`.
pub const FLOOR_FACTOR: f64 = 32.0;

/// Options of one run (the model file's `[analysis]` gives the defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Factor on the record's accelerations.
    pub scale: f64,
    /// Analyse only the first seconds (overrides the model file).
    pub duration: Option<f64>,
    /// Time step (overrides the model file; default the record's).
    pub dt: Option<f64>,
    /// Linear solver (overrides the model file).
    pub solver: Option<SolverChoice>,
    /// Skip the ground motion (gravity only).
    pub gravity_only: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            scale: 1.0,
            duration: None,
            dt: None,
            solver: None,
            gravity_only: false,
        }
    }
}

/// Newton record of one accepted step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepStats {
    /// Time at the end of the step (s), or load factor for gravity.
    pub time: f64,
    /// Step size.
    pub dt: f64,
    /// Linear solves (Newton iterations).
    pub iterations: u32,
    /// Scaled residuals `r_0 … r_k` (`r_0` at the predictor).
    pub residuals: Vec<f64>,
    /// Halvings of the nominal step.
    pub cuts: u32,
    /// Round-off floor of the residual norm (largest over the iterations).
    pub floor: f64,
}

impl StepStats {
    /// `r_{k+1}/r_k²` for the pairs with `r_{k+1}` above [`RATIO_FLOOR`] and the
    /// step's round-off floor.
    pub fn ratios(&self) -> Vec<f64> {
        let floor = RATIO_FLOOR.max(self.floor);
        self.residuals
            .windows(2)
            .filter(|w| w[1] > floor && w[0] > 0.0)
            .map(|w| w[1] / (w[0] * w[0]))
            .collect()
    }
}

/// Per-bearing histories (one value per recorded step).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BearingHistory {
    /// Label.
    pub label: String,
    /// Group and plan position.
    pub location: String,
    /// Bearings this element stands for.
    pub multiplicity: f64,
    /// Total rubber thickness `Tr` (mm; 0 for a stand-in without parameters).
    pub rubber_thickness: f64,
    /// Shear displacement top − bottom (mm): X and, in 3-D, Y.
    pub shear: Vec<[f64; 2]>,
    /// Horizontal force on the top plate, i.e. the bearing's shear force (kN).
    pub force: Vec<[f64; 2]>,
    /// Vertical shortening (mm).
    pub shortening: Vec<f64>,
    /// Axial force `P` (kN, compression positive; uplift negative).
    pub axial: Vec<f64>,
    /// Past the critical point.
    pub past_critical: Vec<bool>,
    /// The bearing's limit states at each step (`lead_rubber::Limits` bits,
    /// `docs/theory.md` §12).
    pub limits: Vec<u32>,
    /// The largest tensile strain its springs have reached (0 while none is in tension).
    pub peak_tensile_strain: Vec<f64>,
    /// The lead core's temperature rise (°C above its initial temperature; 0 without
    /// heating).
    pub lead_temperature_rise: Vec<f64>,
    /// The lead's strength factor from heating, `φ(T)` (1 without heating).
    pub lead_heating_factor: Vec<f64>,
}

/// The state after gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct GravityResult {
    /// Axial force of each bearing element (kN).
    pub axial: Vec<f64>,
    /// Vertical shortening of each bearing (mm).
    pub shortening: Vec<f64>,
    /// `Σ multiplicity·P` (kN).
    pub sum_axial: f64,
    /// Total weight (kN).
    pub weight: f64,
    /// Newton records of the load steps.
    pub steps: Vec<StepStats>,
}

/// Wall times and state-determination counts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timing {
    /// Whole run (s).
    pub wall: f64,
    /// Gravity phase (s).
    pub gravity: f64,
    /// Time history (s).
    pub earthquake: f64,
    /// Bearing state determinations (`set_trial` calls).
    pub state_determinations: u64,
    /// Time spent in them (s).
    pub state_determination_time: f64,
    /// Time in the global factorisations and solves (s).
    pub linear_solve_time: f64,
}

/// Convergence statistics over the time-history steps.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceSummary {
    /// Accepted steps.
    pub steps: usize,
    /// Steps per iteration count.
    pub histogram: BTreeMap<u32, usize>,
    /// Mean iterations per step.
    pub mean_iterations: f64,
    /// Largest iteration count.
    pub max_iterations: u32,
    /// Largest `r_{k+1}/r_k²` over all steps with ≥ 2 iterations, and its time.
    pub max_ratio: Option<(f64, f64)>,
    /// Steps accepted after halving.
    pub cut_steps: usize,
}

/// Everything a run produces.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// Model name.
    pub model: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Component names applied along X (and Y).
    pub records: Vec<String>,
    /// Scale factor.
    pub scale: f64,
    /// Nominal time step (s).
    pub dt: f64,
    /// Whether the sparse path was used.
    pub sparse: bool,
    /// DOF names.
    pub dof_names: Vec<String>,
    /// Gravity state.
    pub gravity: GravityResult,
    /// Recorded times (s); index 0 is the gravity state at t = 0.
    pub time: Vec<f64>,
    /// Scaled ground accelerations (mm/s²), X and Y.
    pub ground: Vec<[f64; 2]>,
    /// Displacements relative to the ground, `time.len() × ndof` row-major.
    pub displacement: Vec<f64>,
    /// Relative accelerations, same layout.
    pub acceleration: Vec<f64>,
    /// Base slab horizontal displacement (mm), X and Y.
    pub base: Vec<[f64; 2]>,
    /// Roof horizontal displacement relative to the ground (mm).
    pub roof: Vec<[f64; 2]>,
    /// Roof absolute acceleration (mm/s²).
    pub roof_acceleration: Vec<[f64; 2]>,
    /// Base shear: sum of the bearings' shear forces (kN).
    pub base_shear: Vec<[f64; 2]>,
    /// Largest storey drift ratio at each step (drift / storey height).
    pub max_drift_ratio: Vec<[f64; 2]>,
    /// Bearings.
    pub bearings: Vec<BearingHistory>,
    /// Newton records of the time-history steps.
    pub steps: Vec<StepStats>,
    /// Timings.
    pub timing: Timing,
    /// Total weight (kN).
    pub weight: f64,
    /// Model properties for the summary.
    pub info: ModelInfo,
}

/// Model properties reported with the results.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    /// Number of global DOFs.
    pub ndof: usize,
    /// Bearing elements (and bearings, counting multiplicity).
    pub bearings: (usize, f64),
    /// Storeys.
    pub storeys: usize,
    /// Fixed-base periods of the superstructure (s).
    pub fixed_base_periods: Vec<f64>,
    /// Isolated period estimate from the post-yield stiffness (s) and `ΣQd/W`.
    pub isolation: (f64, f64),
    /// Damping coefficients `(a0, a1)`.
    pub damping: (f64, f64),
}

impl Results {
    /// Convergence statistics of the time history.
    pub fn convergence(&self) -> ConvergenceSummary {
        let mut histogram = BTreeMap::new();
        let mut max_ratio: Option<(f64, f64)> = None;
        let mut total = 0u64;
        let mut max_it = 0;
        for s in &self.steps {
            *histogram.entry(s.iterations).or_insert(0) += 1;
            total += u64::from(s.iterations);
            max_it = max_it.max(s.iterations);
            if s.iterations >= 2 {
                for r in s.ratios() {
                    if max_ratio.is_none_or(|(m, _)| r > m) {
                        max_ratio = Some((r, s.time));
                    }
                }
            }
        }
        ConvergenceSummary {
            steps: self.steps.len(),
            histogram,
            mean_iterations: total as f64 / self.steps.len().max(1) as f64,
            max_iterations: max_it,
            max_ratio,
            cut_steps: self.steps.iter().filter(|s| s.cuts > 0).count(),
        }
    }

    /// Number of DOFs.
    pub fn ndof(&self) -> usize {
        self.dof_names.len()
    }

    /// Whether every recorded number is finite.
    pub fn all_finite(&self) -> bool {
        let pairs = |v: &[[f64; 2]]| v.iter().all(|p| p[0].is_finite() && p[1].is_finite());
        self.displacement.iter().all(|x| x.is_finite())
            && self.acceleration.iter().all(|x| x.is_finite())
            && pairs(&self.base)
            && pairs(&self.roof)
            && pairs(&self.base_shear)
            && pairs(&self.roof_acceleration)
            && self.bearings.iter().all(|b| {
                pairs(&b.shear)
                    && pairs(&b.force)
                    && b.axial.iter().all(|x| x.is_finite())
                    && b.shortening.iter().all(|x| x.is_finite())
            })
    }
}

/// Why one attempt at a step failed.
#[derive(Debug, Clone)]
enum Fail {
    Element {
        bearing: usize,
        error: ElementError,
        ue: Vec<f64>,
    },
    NoConvergence {
        iterations: u32,
        residual: f64,
    },
    Linear(String),
}

impl Fail {
    /// Whether a shorter step may succeed: also for a trial outside a bearing's range,
    /// which a global Newton iterate of a long step can overshoot into although the
    /// solution of a shorter one stays inside.
    fn recoverable(&self) -> bool {
        match self {
            Fail::Element { error, .. } => error.is_recoverable() || out_of_range(error),
            Fail::NoConvergence { .. } | Fail::Linear(_) => true,
        }
    }
}

/// Whether a bearing's error is a deformation outside the model's range.
fn out_of_range(e: &ElementError) -> bool {
    matches!(e, ElementError::Step(StepError::OutOfRange { .. }))
}

/// Matrix–vector product of triplets, accumulated: `out += c·T·x`.
fn spmv(out: &mut [f64], c: f64, t: &[(usize, usize, f64)], x: &[f64]) {
    for &(i, j, v) in t {
        out[i] += c * v * x[j];
    }
}

/// `out += |T|·x` (for round-off estimates; `x` already non-negative).
fn spmv_abs(out: &mut [f64], t: &[(usize, usize, f64)], x: &[f64]) {
    for &(i, j, v) in t {
        out[i] += v.abs() * x[j];
    }
}

/// Sums duplicate triplets (the model's outer products repeat entries).
fn compress(t: &[(usize, usize, f64)]) -> Vec<(usize, usize, f64)> {
    let mut m: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    for &(i, j, v) in t {
        *m.entry((j, i)).or_insert(0.0) += v;
    }
    m.into_iter()
        .filter(|&(_, v)| v != 0.0)
        .map(|((j, i), v)| (i, j, v))
        .collect()
}

/// The phase of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Gravity,
    Earthquake,
}

struct Solver<'m> {
    model: &'m mut Model,
    motions: Vec<GroundMotion>,
    scale: f64,
    mass: Vec<(usize, usize, f64)>,
    damping: Vec<(usize, usize, f64)>,
    stiffness: Vec<(usize, usize, f64)>,
    /// `M·ι_d` per direction.
    m_iota: Vec<Vec<f64>>,
    /// Non-zero entries `(element DOF, column in dofs, coefficient)` of each bearing's map.
    map_nz: Vec<Vec<(usize, usize, f64)>>,
    matrix: GlobalMatrix,
    /// Step size the constant part was formed for (`0` = static).
    matrix_dt: Option<f64>,
    tol: f64,
    max_iter: u32,
    max_cuts: u32,
    // Committed state.
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    // Trial.
    qt: Vec<f64>,
    /// Last trial nodal displacements of each bearing.
    ue: Vec<Vec<f64>>,
    sd_calls: u64,
    sd_time: Duration,
    lin_time: Duration,
}

impl<'m> Solver<'m> {
    fn new(
        model: &'m mut Model,
        motions: Vec<GroundMotion>,
        opts: &RunOptions,
    ) -> Result<Self, SolverError> {
        let n = model.ndof;
        let mass = compress(&model.mass);
        let damping = compress(&model.damping_matrix);
        let stiffness = compress(&model.stiffness);
        let mut pattern: Vec<(usize, usize)> = mass
            .iter()
            .chain(&damping)
            .chain(&stiffness)
            .map(|&(i, j, _)| (i, j))
            .collect();
        for b in &model.bearings {
            for &i in &b.dofs {
                for &j in &b.dofs {
                    pattern.push((i, j));
                }
            }
        }
        let choice = opts.solver.unwrap_or(model.analysis.solver);
        let matrix = GlobalMatrix::new(n, &pattern, choice).map_err(SolverError::Linear)?;
        let m_iota = model
            .influence
            .iter()
            .map(|iota| {
                let mut out = vec![0.0; n];
                spmv(&mut out, 1.0, &mass, iota);
                out
            })
            .collect();
        let ue = model
            .bearings
            .iter()
            .map(|b| vec![0.0; b.element.ndof()])
            .collect();
        let map_nz = model
            .bearings
            .iter()
            .map(|b| {
                let nde = b.element.ndof();
                (0..b.dofs.len())
                    .flat_map(|c| (0..nde).map(move |row| (row, c)))
                    .map(|(row, c)| (row, c, b.map[row + c * nde]))
                    .filter(|&(_, _, m)| m != 0.0)
                    .collect()
            })
            .collect();
        let a = &model.analysis;
        Ok(Solver {
            tol: a.tolerance,
            max_iter: a.max_iterations,
            max_cuts: a.max_step_cuts,
            motions,
            scale: opts.scale,
            mass,
            damping,
            stiffness,
            m_iota,
            map_nz,
            matrix,
            matrix_dt: None,
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            qt: vec![0.0; n],
            ue,
            sd_calls: 0,
            sd_time: Duration::ZERO,
            lin_time: Duration::ZERO,
            model,
        })
    }

    /// Scaled ground acceleration along direction `d` at time `t` (mm/s²).
    fn ground(&self, d: usize, t: f64) -> f64 {
        self.motions.get(d).map_or(0.0, |m| self.scale * m.at(t))
    }

    /// Newmark coefficients `(c_m, c_c)` of `a` and `v` in `q` (zero when static).
    fn coefficients(phase: Phase, dt: f64) -> (f64, f64) {
        match phase {
            Phase::Gravity => (0.0, 0.0),
            Phase::Earthquake => (1.0 / (BETA * dt * dt), GAMMA / (BETA * dt)),
        }
    }

    /// The physical time increment of the bearings' trials: the step's `dt` during the
    /// earthquake, none during gravity (its load factor is not time; a heated lead core,
    /// `docs/theory.md` §13, does not move then anyway).
    fn set_time_increment(&mut self, phase: Phase, dt: f64) {
        let dt = match phase {
            Phase::Gravity => 0.0,
            Phase::Earthquake => dt,
        };
        for b in &mut self.model.bearings {
            b.element.set_time_increment(dt);
        }
    }

    /// Sets every bearing's trial from `qt`.
    fn trial(&mut self) -> Result<(), Fail> {
        let start = Instant::now();
        let q = &self.qt;
        for (bi, b) in self.model.bearings.iter_mut().enumerate() {
            let ue = &mut self.ue[bi];
            ue.fill(0.0);
            for &(row, c, m) in &self.map_nz[bi] {
                ue[row] += m * q[b.dofs[c]];
            }
            self.sd_calls += 1;
            if let Err(error) = b.element.set_trial(ue) {
                self.sd_time += start.elapsed();
                return Err(Fail::Element {
                    bearing: bi,
                    error,
                    ue: ue.clone(),
                });
            }
        }
        self.sd_time += start.elapsed();
        Ok(())
    }

    /// Residual at the current trial (bearings already set) and the round-off floor of
    /// its scaled norm; if `tangent`, the effective stiffness is assembled into
    /// `self.matrix`.
    fn residual(
        &mut self,
        phase: Phase,
        t: f64,
        dt: f64,
        lambda: f64,
        tangent: bool,
    ) -> (Vec<f64>, f64) {
        let n = self.model.ndof;
        let (cm, cc) = Self::coefficients(phase, dt);
        let mut r = vec![0.0; n];
        // Magnitude of the terms summed into each residual entry (round-off estimate).
        let mut mag = vec![0.0; n];
        let abs = |v: &[f64]| v.iter().map(|x| x.abs()).collect::<Vec<f64>>();
        let qa = abs(&self.qt);
        spmv(&mut r, 1.0, &self.stiffness, &self.qt);
        spmv_abs(&mut mag, &self.stiffness, &qa);
        match phase {
            Phase::Gravity => {
                for ((ri, mi), g) in r.iter_mut().zip(&mut mag).zip(&self.model.gravity) {
                    *ri -= lambda * g;
                    *mi += (lambda * g).abs();
                }
            }
            Phase::Earthquake => {
                let (acc, vel) = self.kinematics(dt);
                spmv(&mut r, 1.0, &self.mass, &acc);
                spmv(&mut r, 1.0, &self.damping, &vel);
                let (q0, v0, a0) = (abs(&self.q), abs(&self.v), abs(&self.a));
                let am: Vec<f64> = (0..n)
                    .map(|i| cm * (qa[i] + q0[i]) + v0[i] / (BETA * dt) + a0[i])
                    .collect();
                let vm: Vec<f64> = (0..n)
                    .map(|i| cc * (qa[i] + q0[i]) + v0[i] + dt * a0[i])
                    .collect();
                spmv_abs(&mut mag, &self.mass, &am);
                spmv_abs(&mut mag, &self.damping, &vm);
                for ((ri, mi), g) in r.iter_mut().zip(&mut mag).zip(&self.model.gravity) {
                    *ri -= g;
                    *mi += g.abs();
                }
                for d in 0..self.m_iota.len() {
                    let ag = self.ground(d, t);
                    for ((ri, m), mi) in r.iter_mut().zip(&mut mag).zip(&self.m_iota[d]) {
                        *ri += mi * ag;
                        *m += (mi * ag).abs();
                    }
                }
            }
        }
        if tangent {
            let key = match phase {
                Phase::Gravity => 0.0,
                Phase::Earthquake => dt,
            };
            if self.matrix_dt != Some(key) {
                self.matrix.set_constant(&[
                    (1.0, &self.stiffness),
                    (cc, &self.damping),
                    (cm, &self.mass),
                ]);
                self.matrix_dt = Some(key);
            }
            self.matrix.begin();
        }
        let mut fe = Vec::new();
        let mut ke = Vec::new();
        let mut kb = Vec::new();
        for (b, nz) in self.model.bearings.iter().zip(&self.map_nz) {
            let nde = b.element.ndof();
            let nb = b.dofs.len();
            fe.resize(nde, 0.0);
            b.element.force(&mut fe);
            for &(row, c, m) in nz {
                let f = b.multiplicity * m * fe[row];
                r[b.dofs[c]] += f;
                mag[b.dofs[c]] += f.abs();
            }
            if tangent {
                ke.resize(nde * nde, 0.0);
                b.element.tangent_into(&mut ke);
                // kb = mult · mapᵀ · ke · map over the non-zero entries of the map.
                kb.clear();
                kb.resize(nb * nb, 0.0);
                for &(r1, c1, m1) in nz {
                    for &(r2, c2, m2) in nz {
                        kb[c1 + c2 * nb] += b.multiplicity * m1 * m2 * ke[r1 + r2 * nde];
                    }
                }
                self.matrix.add_block(&b.dofs, &kb);
            }
        }
        let floor = FLOOR_FACTOR * f64::EPSILON * self.norm(&mag);
        (r, floor)
    }

    /// Newmark acceleration and velocity at the trial displacement.
    fn kinematics(&self, dt: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.q.len();
        let mut acc = vec![0.0; n];
        let mut vel = vec![0.0; n];
        for i in 0..n {
            let dq = self.qt[i] - self.q[i];
            acc[i] =
                dq / (BETA * dt * dt) - self.v[i] / (BETA * dt) - (0.5 / BETA - 1.0) * self.a[i];
            vel[i] = GAMMA / (BETA * dt) * dq
                + (1.0 - GAMMA / BETA) * self.v[i]
                + dt * (1.0 - GAMMA / (2.0 * BETA)) * self.a[i];
        }
        (acc, vel)
    }

    fn norm(&self, r: &[f64]) -> f64 {
        let s: f64 = r
            .iter()
            .zip(&self.model.dof_scale)
            .map(|(x, l)| (x / l) * (x / l))
            .sum();
        s.sqrt() / self.model.weight
    }

    /// One attempt at a step ending at `t` (load factor for gravity); leaves the
    /// converged trial in the bearings and `qt` (uncommitted).
    fn attempt(&mut self, phase: Phase, t: f64, dt: f64) -> Result<StepStats, Fail> {
        self.qt.clone_from(&self.q);
        self.set_time_increment(phase, dt);
        let mut residuals = Vec::new();
        let mut iterations = 0;
        let mut max_floor = 0.0f64;
        self.trial()?;
        loop {
            let (mut r, floor) = self.residual(phase, t, dt, t, true);
            let rn = self.norm(&r);
            if !rn.is_finite() {
                return Err(Fail::Linear("non-finite residual".into()));
            }
            residuals.push(rn);
            max_floor = max_floor.max(floor);
            if rn <= self.tol.max(floor) {
                return Ok(StepStats {
                    time: t,
                    dt,
                    iterations,
                    residuals,
                    cuts: 0,
                    floor: max_floor,
                });
            }
            if iterations >= self.max_iter {
                return Err(Fail::NoConvergence {
                    iterations,
                    residual: rn,
                });
            }
            for x in &mut r {
                *x = -*x;
            }
            let start = Instant::now();
            let solved = self.matrix.solve(&mut r);
            self.lin_time += start.elapsed();
            solved.map_err(Fail::Linear)?;
            for (q, d) in self.qt.iter_mut().zip(&r) {
                *q += d;
            }
            iterations += 1;
            self.trial()?;
        }
    }

    /// Accepts the trial: commits the bearings and the kinematics. A bearing refuses the
    /// commit only if its last trial failed, which a converged attempt excludes; the
    /// refusal is reported all the same.
    fn commit(&mut self, phase: Phase, dt: f64) -> Result<(), Fail> {
        for (bi, b) in self.model.bearings.iter_mut().enumerate() {
            if let Err(error) = b.element.commit() {
                return Err(Fail::Element {
                    bearing: bi,
                    error,
                    ue: self.ue[bi].clone(),
                });
            }
        }
        if phase == Phase::Earthquake {
            let (acc, vel) = self.kinematics(dt);
            self.a = acc;
            self.v = vel;
        }
        self.q.clone_from(&self.qt);
        Ok(())
    }

    fn revert(&mut self) {
        self.qt.clone_from(&self.q);
        for b in &mut self.model.bearings {
            b.element.revert_to_last_commit();
        }
    }

    /// Advances from `t0` by `dt`, halving on recoverable failures; every accepted
    /// (sub-)step is passed to `on_step`.
    fn advance(
        &mut self,
        phase: Phase,
        t0: f64,
        dt: f64,
        cuts: u32,
        on_step: &mut dyn FnMut(&mut Self, StepStats),
    ) -> Result<(), SolverError> {
        let attempt = self
            .attempt(phase, t0 + dt, dt)
            .and_then(|stats| self.commit(phase, dt).map(|()| stats));
        match attempt {
            Ok(mut stats) => {
                stats.cuts = cuts;
                on_step(self, stats);
                Ok(())
            }
            Err(f) if f.recoverable() && cuts < self.max_cuts => {
                self.revert();
                let h = 0.5 * dt;
                self.advance(phase, t0, h, cuts + 1, on_step)?;
                self.advance(phase, t0 + h, h, cuts + 1, on_step)
            }
            Err(f) => {
                self.revert();
                Err(self.failure(phase, t0 + dt, dt, f))
            }
        }
    }

    /// Shear displacement (per horizontal direction) and shortening of bearing `bi`
    /// for element displacements `ue`.
    fn deformation(&self, bi: usize, ue: &[f64]) -> (Vec<f64>, f64) {
        let b = &self.model.bearings[bi];
        (
            b.top_horizontal.iter().map(|&i| ue[i]).collect(),
            -ue[b.top_vertical],
        )
    }

    fn failure(&self, phase: Phase, t: f64, dt: f64, f: Fail) -> SolverError {
        let beyond = matches!(&f, Fail::Element { error, .. } if out_of_range(error));
        let (bi, ue, cause) = match f {
            Fail::Element { bearing, error, ue } => (bearing, ue, error.to_string()),
            other => {
                // Name the bearing most likely responsible: past critical first, then
                // the largest shear displacement.
                let key = |i: usize| {
                    let (s, _) = self.deformation(i, &self.ue[i]);
                    let d = s.iter().map(|x| x * x).sum::<f64>().sqrt();
                    (self.model.bearings[i].element.past_critical(), d)
                };
                let bi = (0..self.model.bearings.len())
                    .max_by(|&a, &b| {
                        let (ca, da) = key(a);
                        let (cb, db) = key(b);
                        ca.cmp(&cb).then(da.total_cmp(&db))
                    })
                    .unwrap_or(0);
                let cause = match other {
                    Fail::NoConvergence {
                        iterations,
                        residual,
                    } => format!(
                        "the global Newton iteration did not converge in {iterations} iterations \
                         (residual {residual:.3e} of the weight) even after {} step halvings; \
                         this is the bearing with the largest displacement",
                        self.max_cuts
                    ),
                    Fail::Linear(m) => format!(
                        "{m} even after {} step halvings; this is the bearing with the largest displacement",
                        self.max_cuts
                    ),
                    Fail::Element { .. } => unreachable!(),
                };
                (bi, self.ue[bi].clone(), cause)
            }
        };
        let (shear, shortening) = self.deformation(bi, &ue);
        let b = &self.model.bearings[bi];
        let reproducer = b.element.checkpoint().and_then(|(state, params)| {
            let state: serde_json::Value = serde_json::from_str(&state).ok()?;
            let v = serde_json::json!({
                "bearing": b.label,
                "time": t,
                "dt": dt,
                "cause": cause,
                "nodal_trial": ue,
                "committed_state": state,
                "params_toml": params,
            });
            serde_json::to_string_pretty(&v).ok()
        });
        SolverError::Bearing(Box::new(BearingFailure {
            bearing: b.label.clone(),
            location: b.location(self.model.dimension),
            phase: match phase {
                Phase::Gravity => "gravity",
                Phase::Earthquake => "earthquake",
            },
            time: t,
            dt,
            shear_displacement: shear,
            shortening,
            axial_force: b.element.axial_force(),
            past_critical: b.element.past_critical(),
            out_of_range: beyond,
            cause,
            reproducer,
        }))
    }

    /// The gravity analysis: `analysis.gravity_steps` equal load increments, each
    /// committed; then the bearings' axial forces and shortenings.
    fn gravity(&mut self) -> Result<GravityResult, SolverError> {
        let ng = self.model.analysis.gravity_steps;
        let mut gsteps = Vec::new();
        for i in 0..ng {
            let l0 = f64::from(i) / f64::from(ng);
            self.advance(Phase::Gravity, l0, 1.0 / f64::from(ng), 0, &mut |_, s| {
                gsteps.push(s)
            })?;
        }
        let m = &*self.model;
        let axial: Vec<f64> = m.bearings.iter().map(|b| b.element.axial_force()).collect();
        let shortening = (0..m.bearings.len())
            .map(|i| self.deformation(i, &self.ue[i]).1)
            .collect();
        let sum_axial = m
            .bearings
            .iter()
            .zip(&axial)
            .map(|(b, p)| b.multiplicity * p)
            .sum();
        Ok(GravityResult {
            axial,
            shortening,
            sum_axial,
            weight: m.weight,
            steps: gsteps,
        })
    }

    /// At rest on the gravity state: the relative acceleration balances the ground's.
    fn rest_on_gravity_state(&mut self) {
        for d in 0..self.m_iota.len() {
            let ag = self.ground(d, 0.0);
            for (a, iota) in self.a.iter_mut().zip(&self.model.influence[d]) {
                *a -= iota * ag;
            }
        }
    }
}

/// Recorder of the per-step outputs.
struct Recorder {
    res: Results,
    roof: Vec<usize>,
    nh: usize,
}

impl Recorder {
    /// An empty record of the run: the gravity state, the model's properties and one
    /// empty history per bearing.
    fn new(s: &Solver<'_>, scale: f64, dt: f64, gravity: GravityResult) -> Self {
        let model = &*s.model;
        let roof = model
            .storeys
            .last()
            .map_or(model.base.horizontal.clone(), |s| s.floor.clone());
        let bearings = model
            .bearings
            .iter()
            .map(|b| BearingHistory {
                label: b.label.clone(),
                location: b.location(model.dimension),
                multiplicity: b.multiplicity,
                rubber_thickness: b
                    .element
                    .params()
                    .map_or(0.0, |p| p.derived().rubber_thickness),
                ..Default::default()
            })
            .collect();
        Recorder {
            res: Results {
                model: model.name.clone(),
                dimension: model.dimension,
                records: s.motions.iter().map(|m| m.name.clone()).collect(),
                scale,
                dt,
                sparse: s.matrix.is_sparse(),
                dof_names: model.dof_names.clone(),
                gravity,
                time: Vec::new(),
                ground: Vec::new(),
                displacement: Vec::new(),
                acceleration: Vec::new(),
                base: Vec::new(),
                roof: Vec::new(),
                roof_acceleration: Vec::new(),
                base_shear: Vec::new(),
                max_drift_ratio: Vec::new(),
                bearings,
                steps: Vec::new(),
                timing: Timing::default(),
                weight: model.weight,
                info: ModelInfo::of(model),
            },
            roof,
            nh: model.dimension - 1,
        }
    }

    fn record(&mut self, s: &Solver<'_>, t: f64) {
        let m = &*s.model;
        let nh = self.nh;
        let ag = [s.ground(0, t), if nh > 1 { s.ground(1, t) } else { 0.0 }];
        self.res.time.push(t);
        self.res.ground.push(ag);
        self.res.displacement.extend_from_slice(&s.q);
        self.res.acceleration.extend_from_slice(&s.a);
        let pick = |v: &[f64], dofs: &[usize]| [v[dofs[0]], if nh > 1 { v[dofs[1]] } else { 0.0 }];
        self.res.base.push(pick(&s.q, &m.base.horizontal));
        self.res.roof.push(pick(&s.q, &self.roof));
        let ra = pick(&s.a, &self.roof);
        self.res
            .roof_acceleration
            .push([ra[0] + ag[0], ra[1] + ag[1]]);
        let mut drift = [0.0f64; 2];
        for st in &m.storeys {
            for (d, c) in st.drift.iter().enumerate() {
                let v: f64 = c.iter().map(|&(i, k)| k * s.q[i]).sum();
                drift[d] = if (v / st.height).abs() > drift[d].abs() {
                    v / st.height
                } else {
                    drift[d]
                };
            }
        }
        self.res.max_drift_ratio.push(drift);
        let mut shear = [0.0; 2];
        let mut fe = Vec::new();
        for (bi, b) in m.bearings.iter().enumerate() {
            let ue = &s.ue[bi];
            fe.resize(b.element.ndof(), 0.0);
            b.element.force(&mut fe);
            let h = &mut self.res.bearings[bi];
            let mut u = [0.0; 2];
            let mut f = [0.0; 2];
            for (d, &i) in b.top_horizontal.iter().enumerate() {
                u[d] = ue[i];
                f[d] = fe[i];
                shear[d] += b.multiplicity * fe[i];
            }
            h.shear.push(u);
            h.force.push(f);
            h.shortening.push(-ue[b.top_vertical]);
            h.axial.push(b.element.axial_force());
            h.past_critical.push(b.element.past_critical());
            h.limits.push(b.element.limits().0);
            h.peak_tensile_strain
                .push(b.element.report().peak_tensile_strain);
            h.lead_temperature_rise
                .push(b.element.lead_temperature_rise());
            h.lead_heating_factor.push(b.element.lead_heating_factor());
        }
        self.res.base_shear.push(shear);
    }
}

impl ModelInfo {
    /// The model's properties reported with the results.
    fn of(model: &Model) -> Self {
        ModelInfo {
            ndof: model.ndof,
            bearings: (
                model.bearings.len(),
                model.bearings.iter().map(|b| b.multiplicity).sum(),
            ),
            storeys: model.storeys.len(),
            fixed_base_periods: model.fixed_base_periods.clone(),
            isolation: model.isolation_estimate(),
            damping: (model.damping.a0, model.damping.a1),
        }
    }
}

/// What an observer of [`run_until`] tells the solver after a recorded step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop the time history at the end of the current nominal step.
    Stop,
}

/// How the time history of [`run_until`] ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunEnd {
    /// The whole (requested) duration was analysed.
    Completed,
    /// The observer asked to stop at the recorded time `Results::time.last()`.
    Stopped,
    /// A bearing or the global iteration failed even after cutting the step; the
    /// results hold every step accepted before.
    Failed(SolverError),
}

/// The results of [`run_until`] (up to where it ended) and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Everything recorded.
    pub results: Results,
    /// Why the time history ended.
    pub end: RunEnd,
}

/// Runs gravity and then the ground motion: `motions[0]` along X, `motions[1]` (3-D
/// only, optional) along Y. `progress(t, t_end)` is called about every 10 % of the
/// record. The model's bearings are reset to their virgin state first.
pub fn run(
    model: &mut Model,
    motions: &[GroundMotion],
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<Results, SolverError> {
    let out = run_until(model, motions, opts, progress, &mut |_| Control::Continue)?;
    match out.end {
        RunEnd::Failed(e) => Err(e),
        RunEnd::Completed | RunEnd::Stopped => Ok(out.results),
    }
}

/// [`run`] with an observer called after every recorded (sub-)step with the results so
/// far; [`Control::Stop`] ends the time history after the current nominal step. A
/// failure during the time history is returned with the partial results
/// ([`RunEnd::Failed`]); invalid options and a failed gravity analysis are errors.
pub fn run_until(
    model: &mut Model,
    motions: &[GroundMotion],
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64, f64),
    observer: &mut dyn FnMut(&Results) -> Control,
) -> Result<Outcome, SolverError> {
    let wall = Instant::now();
    let (dt, duration) = step_and_duration(model, motions, opts)?;
    for b in &mut model.bearings {
        b.element.revert_to_start();
    }
    let mut solver = Solver::new(model, motions.to_vec(), opts)?;

    let t_gravity = Instant::now();
    let gravity = solver.gravity()?;
    let gravity_time = t_gravity.elapsed().as_secs_f64();

    let mut rec = Recorder::new(&solver, opts.scale, dt, gravity);
    solver.rest_on_gravity_state();
    rec.record(&solver, 0.0);
    let t_eq = Instant::now();
    let end = if opts.gravity_only {
        RunEnd::Completed
    } else {
        time_history(&mut solver, &mut rec, dt, duration, progress, observer)
    };
    rec.res.timing = Timing {
        wall: wall.elapsed().as_secs_f64(),
        gravity: gravity_time,
        earthquake: t_eq.elapsed().as_secs_f64(),
        state_determinations: solver.sd_calls,
        state_determination_time: solver.sd_time.as_secs_f64(),
        linear_solve_time: solver.lin_time.as_secs_f64(),
    };
    Ok(Outcome {
        results: rec.res,
        end,
    })
}

/// Checks the run options against the model and the motions; returns the nominal time
/// step and the analysed duration (the record's length unless shortened).
fn step_and_duration(
    model: &Model,
    motions: &[GroundMotion],
    opts: &RunOptions,
) -> Result<(f64, f64), SolverError> {
    if !(opts.scale.is_finite()) {
        return Err(SolverError::Options(format!(
            "scale = {}: must be finite",
            opts.scale
        )));
    }
    let nh = model.dimension - 1;
    if !opts.gravity_only && motions.is_empty() {
        return Err(SolverError::Options("no ground motion given".into()));
    }
    if motions.len() > nh {
        return Err(SolverError::Options(format!(
            "{} ground-motion components given, a {}-D model takes at most {nh}",
            motions.len(),
            model.dimension
        )));
    }
    let dt = opts
        .dt
        .or(model.analysis.dt)
        .or(motions.first().map(|m| m.dt))
        .unwrap_or(0.01);
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SolverError::Options(format!("dt = {dt}: must be > 0")));
    }
    let record_length = motions.iter().map(|m| m.duration()).fold(0.0, f64::max);
    let duration = opts
        .duration
        .or(model.analysis.duration)
        .map_or(record_length, |d| d.min(record_length));
    if let Some(d) = opts.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(SolverError::Options(format!("duration = {d}: must be > 0")));
    }
    Ok((dt, duration))
}

/// The ground-motion steps of nominal size `dt` up to `duration` (the last one
/// shorter if needed); every accepted (sub-)step is recorded and shown to `observer`,
/// `progress` is called about every 10 %.
fn time_history(
    solver: &mut Solver<'_>,
    rec: &mut Recorder,
    dt: f64,
    duration: f64,
    progress: &mut dyn FnMut(f64, f64),
    observer: &mut dyn FnMut(&Results) -> Control,
) -> RunEnd {
    let nsteps = (duration / dt - 1e-9).ceil().max(0.0) as usize;
    let mut next_report = 0.1;
    for k in 0..nsteps {
        let t0 = k as f64 * dt;
        let h = (duration - t0).min(dt);
        let mut stop = false;
        let stepped = solver.advance(Phase::Earthquake, t0, h, 0, &mut |s, stats| {
            rec.record(s, stats.time);
            rec.res.steps.push(stats);
            stop |= observer(&rec.res) == Control::Stop;
        });
        if let Err(e) = stepped {
            return RunEnd::Failed(e);
        }
        if stop {
            return RunEnd::Stopped;
        }
        let frac = (k + 1) as f64 / nsteps as f64;
        if frac >= next_report {
            progress(t0 + h, duration);
            next_report += 0.1;
        }
    }
    RunEnd::Completed
}
