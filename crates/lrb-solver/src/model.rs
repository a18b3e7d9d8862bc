//! Building models read from TOML: a rigid base slab on N bearings carrying a shear
//! building (lumped storey masses and storey stiffnesses) or a rigid superstructure,
//! in 2-D (plane X–Y, Y up) or 3-D (Z up). Units kN, mm, s; weights in kN (mass =
//! weight/g).
//!
//! Kinematics (small rotations). The slab is rigid: its DOFs are the translations of
//! the plan origin and the slab rotations (rocking optional, torsion always in 3-D), and
//! every bearing's top node follows it, so each bearing's top-plate rotation is tied to
//! the slab (zero without rocking, as in the thesis). Floor DOFs are the horizontal
//! displacements (and in 3-D the twist) of each floor relative to the ground; the
//! superstructure is axially rigid and rocks with the slab, so a storey deforms by
//! `δx = u_k − u_{k−1} − Θy·Δh`, `δy = u_k − u_{k−1} + Θx·Δh` (2-D: `δ = u_k − u_{k−1} + Θ·Δh`).
//! Masses are rigid bodies (mass, rotary inertia from the plan dimensions) attached to
//! the DOFs by linear maps, so overturning from floor inertia reaches the bearings as
//! axial forces (uplift shows as negative `P`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use lead_rubber::{BearingParams, Element2dConfig};
use serde::Deserialize;

use crate::bearing::{self, Bearing, BearingExt, LinearBearing, LinearStiffness};
use crate::error::SolverError;
use crate::ground_motion::G_MM_S2;
use crate::limits::CollapseSpec;

/// A number or a list of numbers (`stiffness = 2000.0` or `stiffness = [2000.0, 1800.0]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Numbers {
    /// One value.
    One(f64),
    /// Several values.
    Many(Vec<f64>),
}

impl Numbers {
    fn to_vec(&self) -> Vec<f64> {
        match self {
            Numbers::One(v) => vec![*v],
            Numbers::Many(v) => v.clone(),
        }
    }
}

/// The model file as written (see `docs/solver.md` for the schema).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Free-form name.
    #[serde(default)]
    pub name: Option<String>,
    /// 2 or 3.
    pub dimension: u32,
    /// Plan dimensions (mm): `Lx` in 2-D, `[Lx, Ly]` in 3-D (rotary inertia of floors).
    pub plan: Numbers,
    /// The rigid base slab.
    pub base: BaseSpec,
    /// Shear-building storeys, bottom up (omit for a rigid superstructure).
    #[serde(default)]
    pub storeys: Vec<StoreySpec>,
    /// A rigid superstructure instead of storeys.
    #[serde(default)]
    pub rigid_superstructure: Option<RigidSpec>,
    /// Bearing groups.
    pub bearings: Vec<BearingGroupSpec>,
    /// Superstructure damping.
    #[serde(default)]
    pub damping: DampingSpec,
    /// Analysis options.
    #[serde(default)]
    pub analysis: AnalysisSpec,
    /// Collapse criteria (used by campaigns, `lrb ida`; a single run ignores them).
    #[serde(default)]
    pub collapse: Option<CollapseSpec>,
}

/// The base slab.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// Slab weight (kN), > 0.
    pub weight: f64,
    /// Whether the slab may rock (rotate about the horizontal axes); default true.
    #[serde(default = "yes")]
    pub rocking: bool,
    /// Mass-centre offset from the plan origin (mm): `ex` (2-D) or `[ex, ey]`.
    #[serde(default)]
    pub eccentricity: Option<Numbers>,
}

fn yes() -> bool {
    true
}

/// One storey of a shear building: the storey below floor `k` and the floor's mass.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoreySpec {
    /// Weight of the floor above the storey (kN).
    pub weight: f64,
    /// Storey height (mm).
    pub height: f64,
    /// Storey shear stiffness (kN/mm): `k` (2-D) or `[kx, ky]` (3-D).
    pub stiffness: Numbers,
    /// Storey torsional stiffness (kN·mm/rad, 3-D); default `(kx·Ly² + ky·Lx²)/12`.
    #[serde(default)]
    pub torsional_stiffness: Option<f64>,
    /// Mass-centre offset of the floor from the plan origin (mm): `ex` or `[ex, ey]`.
    #[serde(default)]
    pub eccentricity: Option<Numbers>,
}

/// A rigid superstructure on the slab.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidSpec {
    /// Weight (kN).
    pub weight: f64,
    /// Height (mm); the mass centre is at half of it above the slab.
    pub height: f64,
    /// Mass-centre offset in plan (mm).
    #[serde(default)]
    pub eccentricity: Option<Numbers>,
}

/// A linear elastic stand-in bearing (verification).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSpec {
    /// Shear stiffness (kN/mm).
    pub horizontal_stiffness: f64,
    /// Axial stiffness (kN/mm).
    pub vertical_stiffness: f64,
    /// Bending stiffness (kN·mm/rad); default 1e9.
    #[serde(default)]
    pub rotational_stiffness: Option<f64>,
    /// Torsional stiffness (kN·mm/rad); default 1e9.
    #[serde(default)]
    pub torsional_stiffness: Option<f64>,
    /// Node distance (mm); default 300.
    #[serde(default)]
    pub height: Option<f64>,
}

/// A group of identical bearings.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingGroupSpec {
    /// Group name (outputs); default `group<i>`.
    #[serde(default)]
    pub name: Option<String>,
    /// A built-in parameter preset.
    #[serde(default)]
    pub preset: Option<String>,
    /// A parameter file (`.toml` or `.json`), relative to the model file.
    #[serde(default)]
    pub params: Option<String>,
    /// A linear elastic stand-in instead of the mechanistic element.
    #[serde(default)]
    pub linear: Option<LinearSpec>,
    /// Plan x coordinates (mm). In 3-D with `y`: a grid, every x with every y.
    #[serde(default)]
    pub x: Option<Vec<f64>>,
    /// Plan y coordinates (3-D grid).
    #[serde(default)]
    pub y: Option<Vec<f64>>,
    /// Explicit plan positions `[x, y]` (3-D).
    #[serde(default)]
    pub positions: Option<Vec<[f64; 2]>>,
    /// Identical bearings each 2-D element stands for (out-of-plane line), default 1.
    #[serde(default)]
    pub multiplicity: Option<f64>,
    /// Shear distance ratio from the bottom node (default 0.5).
    #[serde(default)]
    pub shear_distance: Option<f64>,
    /// Bending spring of the element (kN·mm/rad); default `kθ` of the bearing.
    #[serde(default)]
    pub rotational_stiffness: Option<f64>,
    /// Torsional spring (3-D, kN·mm/rad); default the element's.
    #[serde(default)]
    pub torsional_stiffness: Option<f64>,
}

/// Damping kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum DampingKind {
    /// No damping matrix.
    None,
    /// `C = a1·K_s`, matched at one period (default: fixed-base first mode).
    #[default]
    Stiffness,
    /// `C = a0·M_s + a1·K_s`, matched at two periods (default: fixed-base modes 1 and 3).
    Rayleigh,
}

/// Superstructure damping: mass and stiffness of the superstructure only (storey
/// springs and floor masses), never the bearings (the lead core dissipates).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// Kind (default `stiffness`).
    #[serde(default)]
    pub kind: DampingKind,
    /// Damping ratio (default 0.05).
    #[serde(default = "five_percent")]
    pub ratio: f64,
    /// Matching periods (s); default from the fixed-base modes.
    #[serde(default)]
    pub periods: Option<Vec<f64>>,
}

fn five_percent() -> f64 {
    0.05
}

impl Default for DampingSpec {
    fn default() -> Self {
        DampingSpec {
            kind: DampingKind::Stiffness,
            ratio: 0.05,
            periods: None,
        }
    }
}

/// Global linear solver choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SolverChoice {
    /// Dense for up to [`crate::linalg::DENSE_LIMIT`] DOFs, sparse above.
    #[default]
    Auto,
    /// Dense `Mat` and partial-pivot LU.
    Dense,
    /// `SparseColMat` and sparse LU, the symbolic factorisation reused.
    Sparse,
}

/// Analysis options (all optional).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSpec {
    /// Time step (s); default the record's.
    #[serde(default)]
    pub dt: Option<f64>,
    /// Analyse only the first `duration` seconds of the record.
    #[serde(default)]
    pub duration: Option<f64>,
    /// Load steps of the gravity analysis (default 4).
    #[serde(default = "gravity_steps")]
    pub gravity_steps: u32,
    /// Converged when `‖R‖/W` is below this (default 1e-10).
    #[serde(default = "tolerance")]
    pub tolerance: f64,
    /// Newton iterations (linear solves) per step (default 20).
    #[serde(default = "max_iterations")]
    pub max_iterations: u32,
    /// Step halvings allowed on a recoverable failure (default 6).
    #[serde(default = "max_step_cuts")]
    pub max_step_cuts: u32,
    /// Global linear solver.
    #[serde(default)]
    pub solver: SolverChoice,
}

fn gravity_steps() -> u32 {
    4
}
fn tolerance() -> f64 {
    1e-10
}
fn max_iterations() -> u32 {
    20
}
fn max_step_cuts() -> u32 {
    6
}

impl Default for AnalysisSpec {
    fn default() -> Self {
        AnalysisSpec {
            dt: None,
            duration: None,
            gravity_steps: gravity_steps(),
            tolerance: tolerance(),
            max_iterations: max_iterations(),
            max_step_cuts: max_step_cuts(),
            solver: SolverChoice::Auto,
        }
    }
}

/// A sparse linear combination of global DOFs: `Σ c·q[i]`.
pub type Combo = Vec<(usize, f64)>;

/// Symmetric-or-not matrix entries `(row, col, value)`; duplicates add.
pub type Triplets = Vec<(usize, usize, f64)>;

/// One bearing placed in the model.
#[derive(Debug)]
pub struct BearingSlot {
    /// Label `B1`, `B2`, … (model order).
    pub label: String,
    /// Group name.
    pub group: String,
    /// Plan position (mm); `y = 0` in 2-D.
    pub position: [f64; 2],
    /// Identical bearings this element stands for.
    pub multiplicity: f64,
    /// The element.
    pub element: Box<dyn Bearing>,
    /// Global DOFs the element's nodal displacements depend on.
    pub dofs: Vec<usize>,
    /// `u_e = map · q[dofs]`: `ndof × dofs.len()`, column-major (ground node rows zero).
    pub map: Vec<f64>,
    /// Element DOF indices of the top node's horizontal translations (X, and Y in 3-D).
    pub top_horizontal: Vec<usize>,
    /// Element DOF index of the top node's vertical translation.
    pub top_vertical: usize,
    /// Characteristic strength `Qd` and post-yield stiffness `Kd` of one bearing (kN,
    /// kN/mm), for the summary.
    pub qd_kd: (f64, f64),
}

impl BearingSlot {
    /// `Group at x = …, y = … mm`.
    pub fn location(&self, dimension: usize) -> String {
        if dimension == 2 {
            format!("{} at x = {} mm", self.group, self.position[0])
        } else {
            format!(
                "{} at x = {}, y = {} mm",
                self.group, self.position[0], self.position[1]
            )
        }
    }
}

/// DOF indices of the base slab.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseDofs {
    /// Horizontal translations (X; and Y in 3-D).
    pub horizontal: Vec<usize>,
    /// Vertical translation.
    pub vertical: usize,
    /// Rocking rotations (2-D: about Z; 3-D: about X, Y), if free.
    pub rocking: Vec<usize>,
    /// Torsion (3-D).
    pub torsion: Option<usize>,
}

/// One storey of the built model.
#[derive(Debug, Clone, PartialEq)]
pub struct Storey {
    /// Floor DOFs (horizontal X[, Y], and twist in 3-D).
    pub floor: Vec<usize>,
    /// Storey drift combinations per horizontal direction.
    pub drift: Vec<Combo>,
    /// Storey height (mm).
    pub height: f64,
    /// Floor elevation above the slab (mm).
    pub elevation: f64,
}

/// Superstructure damping coefficients `C = a0·M_s + a1·K_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// Mass-proportional coefficient (1/s).
    pub a0: f64,
    /// Stiffness-proportional coefficient (s).
    pub a1: f64,
}

/// A built model, ready for analysis.
#[derive(Debug)]
pub struct Model {
    /// Name.
    pub name: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Number of global DOFs.
    pub ndof: usize,
    /// DOF names (`base.ux`, `floor3.uy`, …).
    pub dof_names: Vec<String>,
    /// Length scale per DOF for norms: 1 for translations, `L_ref` for rotations (so
    /// moments/`L_ref` and rotations·`L_ref` are in kN and mm).
    pub dof_scale: Vec<f64>,
    /// Mass matrix.
    pub mass: Triplets,
    /// Linear superstructure stiffness (storey springs).
    pub stiffness: Triplets,
    /// Damping matrix (superstructure only).
    pub damping_matrix: Triplets,
    /// Damping coefficients used.
    pub damping: Damping,
    /// Gravity load vector.
    pub gravity: Vec<f64>,
    /// Influence vectors of a unit ground displacement along X (and Y).
    pub influence: Vec<Vec<f64>>,
    /// Bearings.
    pub bearings: Vec<BearingSlot>,
    /// Base slab DOFs.
    pub base: BaseDofs,
    /// Storeys bottom up (empty for a rigid superstructure).
    pub storeys: Vec<Storey>,
    /// Total weight (kN).
    pub weight: f64,
    /// Fixed-base periods of the superstructure (s), longest first.
    pub fixed_base_periods: Vec<f64>,
    /// Analysis options of the file.
    pub analysis: AnalysisSpec,
    /// Rotation length scale `L_ref` (mm): half the larger plan dimension.
    pub length_ref: f64,
    /// Collapse criteria of the file's `[collapse]` table (empty if absent).
    pub collapse: CollapseSpec,
}

/// Collects every violated constraint with its field path.
struct Check(Vec<String>);

impl Check {
    fn pos(&mut self, field: &str, v: f64) {
        if !(v.is_finite() && v > 0.0) {
            self.0
                .push(format!("{field} = {v}: must be a finite number > 0"));
        }
    }
    fn nonneg(&mut self, field: &str, v: f64) {
        if !(v.is_finite() && v >= 0.0) {
            self.0
                .push(format!("{field} = {v}: must be a finite number >= 0"));
        }
    }
    fn finite(&mut self, field: &str, v: f64) {
        if !v.is_finite() {
            self.0.push(format!("{field} = {v}: must be finite"));
        }
    }
    fn fail(&mut self, msg: String) {
        self.0.push(msg);
    }
}

fn read_params(path: &Path) -> Result<BearingParams, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read parameter file `{}`: {e}", path.display()))?;
    let json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let p = if json {
        BearingParams::from_json_str(&text)
    } else {
        BearingParams::from_toml_str(&text)
    };
    p.map_err(|e| format!("parameter file `{}`: {e}", path.display()))
}

/// `Σ c·q[d]` over the terms whose DOF exists and whose coefficient is non-zero.
fn combo(terms: &[(Option<usize>, f64)]) -> Combo {
    terms
        .iter()
        .filter_map(|&(d, v)| d.map(|d| (d, v)))
        .filter(|&(_, v)| v != 0.0)
        .collect()
}

/// Builder of DOFs and linear parts.
struct Builder {
    names: Vec<String>,
    scale: Vec<f64>,
    mass: Triplets,
    damping_mass: Triplets,
    stiffness: Triplets,
    gravity: Vec<(usize, f64)>,
}

impl Builder {
    fn dof(&mut self, name: String, rotation: bool, lref: f64) -> usize {
        self.names.push(name);
        self.scale.push(if rotation { lref } else { 1.0 });
        self.names.len() - 1
    }

    /// Adds `k · a aᵀ` for a combination `a`.
    fn outer(out: &mut Triplets, k: f64, a: &Combo) {
        for &(i, ci) in a {
            for &(j, cj) in a {
                out.push((i, j, k * ci * cj));
            }
        }
    }

    /// A rigid body that is not superstructure (slab, rigid superstructure): its body
    /// DOF motions as combinations (translations then rotations), inertias per body
    /// DOF, the vertical translation at index `vertical`.
    fn body(&mut self, motion: &[Combo], inertia: &[f64], vertical: usize, weight: f64) {
        for (a, &m) in motion.iter().zip(inertia) {
            Self::outer(&mut self.mass, m, a);
        }
        for &(i, c) in &motion[vertical] {
            self.gravity.push((i, -weight * c));
        }
    }

    /// A floor of the shear building: like [`Self::body`], but its own horizontal and
    /// twist inertia also count as superstructure mass for damping.
    fn floor(&mut self, dim: usize, motion: &[Combo], inertia: &[f64], weight: f64) {
        // Only the floor's own horizontal/twist inertia counts as superstructure
        // mass for damping; its vertical and rocking inertia ride on the bearings.
        let own: Vec<usize> = if dim == 2 { vec![0] } else { vec![0, 1, 5] };
        for (i, (a, &mi)) in motion.iter().zip(inertia).enumerate() {
            Self::outer(&mut self.mass, mi, a);
            if own.contains(&i) {
                Self::outer(&mut self.damping_mass, mi, a);
            }
        }
        for &(i, cc) in &motion[dim - 1] {
            self.gravity.push((i, -weight * cc));
        }
    }
}

impl ModelSpec {
    /// Parses TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, SolverError> {
        toml::from_str(text).map_err(|e| {
            SolverError::Model(format!(
                "cannot parse the model: {}",
                e.to_string().trim().replace('\n', " ")
            ))
        })
    }
}

impl Model {
    /// Reads, validates and builds a model file; parameter files are relative to it.
    pub fn from_file(path: &Path) -> Result<Self, SolverError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            SolverError::Model(format!("cannot read model file `{}`: {e}", path.display()))
        })?;
        let spec = ModelSpec::from_toml_str(&text)
            .map_err(|e| SolverError::Model(format!("model file `{}`: {e}", path.display())))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::build(&spec, dir)
            .map_err(|e| SolverError::Model(format!("model file `{}`: {e}", path.display())))
    }

    /// Builds a model from a parsed spec; `dir` resolves parameter file paths.
    ///
    /// The spec is validated first (every violated constraint reported at once), then
    /// assembled: slab DOFs, the bodies and storeys above them, the bearings, and the
    /// load, influence and damping terms.
    pub fn build(spec: &ModelSpec, dir: &Path) -> Result<Self, SolverError> {
        let v = validate(spec, dir)?;
        let dim = v.dim;
        let lref = 0.5 * v.lx.max(v.ly);
        let mut b = Builder {
            names: Vec::new(),
            scale: Vec::new(),
            mass: Vec::new(),
            damping_mass: Vec::new(),
            stiffness: Vec::new(),
            gravity: Vec::new(),
        };
        let f = Frame::new(&mut b, dim, spec.base.rocking, (v.lx, v.ly), lref);
        let (motion, inertia) = f.base_slab(spec.base.weight, v.base_ecc);
        b.body(&motion, &inertia, dim - 1, spec.base.weight);
        // Total weight: slab, then rigid superstructure or floors bottom up.
        let mut weight = spec.base.weight;
        if let (Some(r), Some(e)) = (&spec.rigid_superstructure, v.rigid_ecc) {
            let (motion, inertia) = f.rigid_superstructure(r, e);
            b.body(&motion, &inertia, dim - 1, r.weight);
            weight += r.weight;
        }
        let storeys = add_storeys(&mut b, &f, &spec.storeys, &v.storey_data, lref);
        for s in &spec.storeys {
            weight += s.weight;
        }
        let ndof = b.names.len();
        let bearings = place_bearings(&f, &v.groups, &spec.bearings)?;
        let influence = f.influence_vectors(&storeys, ndof);
        let mut gravity = vec![0.0; ndof];
        for (i, v) in &b.gravity {
            gravity[*i] += v;
        }
        // Fixed-base modes and damping.
        let floor_dofs: Vec<usize> = storeys.iter().flat_map(|s| s.floor.clone()).collect();
        let fixed_base_periods =
            fixed_base_periods(&b.mass, &b.stiffness, &floor_dofs).map_err(SolverError::Model)?;
        let damping =
            damping_coefficients(&spec.damping, &fixed_base_periods).map_err(SolverError::Model)?;
        let damping_matrix = damping_matrix(damping, &b.damping_mass, &b.stiffness);
        Ok(Model {
            name: spec.name.clone().unwrap_or_else(|| "building".into()),
            dimension: dim,
            ndof,
            dof_names: b.names,
            dof_scale: b.scale,
            mass: b.mass,
            stiffness: b.stiffness,
            damping_matrix,
            damping,
            gravity,
            influence,
            bearings,
            base: f.base_dofs(),
            storeys,
            weight,
            fixed_base_periods,
            analysis: spec.analysis.clone(),
            length_ref: lref,
            collapse: spec.collapse.clone().unwrap_or_default(),
        })
    }

    /// Total mass (kN·s²/mm).
    pub fn total_mass(&self) -> f64 {
        self.weight / G_MM_S2
    }

    /// Estimated isolated period `2π·√(M/ΣKd)` from the bearings' post-yield stiffness
    /// (rubber `G0·Ab/Tr` plus lead `α·k`), and `ΣQd/W`.
    pub fn isolation_estimate(&self) -> (f64, f64) {
        let (qd, kd) = self.bearings.iter().fold((0.0, 0.0), |(q, k), b| {
            (
                q + b.multiplicity * b.qd_kd.0,
                k + b.multiplicity * b.qd_kd.1,
            )
        });
        (
            2.0 * std::f64::consts::PI * (self.total_mass() / kd).sqrt(),
            qd / self.weight,
        )
    }
}

/// Where a bearing group's elements come from: mechanistic parameters or a linear
/// stand-in (validation leaves exactly one).
type Source = (Option<Arc<BearingParams>>, Option<LinearStiffness>);

/// A validated bearing group.
struct Group {
    /// Group name.
    name: String,
    /// Element source.
    source: Source,
    /// Plan positions (mm), one per bearing.
    positions: Vec<[f64; 2]>,
}

/// The spec after validation, in the form the assembly uses.
struct Validated {
    /// 2 or 3.
    dim: usize,
    /// Plan dimensions (mm); `ly = 0` in 2-D.
    lx: f64,
    ly: f64,
    /// Base slab mass-centre offset.
    base_ecc: [f64; 2],
    /// Per storey: shear stiffnesses and floor mass-centre offset.
    storey_data: Vec<(Vec<f64>, [f64; 2])>,
    /// Mass-centre offset of the rigid superstructure, if there is one.
    rigid_ecc: Option<[f64; 2]>,
    /// Bearing groups in file order.
    groups: Vec<Group>,
}

/// Checks the whole spec and reports every violated constraint in one error.
fn validate(spec: &ModelSpec, dir: &Path) -> Result<Validated, SolverError> {
    let mut c = Check(Vec::new());
    let dim = spec.dimension as usize;
    if dim != 2 && dim != 3 {
        return Err(SolverError::Model(format!(
            "dimension = {}: must be 2 or 3",
            spec.dimension
        )));
    }
    let (lx, ly) = check_plan(&mut c, dim, &spec.plan);
    c.pos("base.weight", spec.base.weight);
    let base_ecc = eccentricity(&mut c, dim, "base.eccentricity", &spec.base.eccentricity);
    match (&spec.rigid_superstructure, spec.storeys.is_empty()) {
        (Some(_), false) => {
            c.fail("storeys and rigid_superstructure: give one or the other, not both".into())
        }
        (None, true) => {
            c.fail("storeys: at least one storey is required (or a rigid_superstructure)".into())
        }
        _ => {}
    }
    let storey_data = spec
        .storeys
        .iter()
        .enumerate()
        .map(|(k, s)| check_storey(&mut c, dim, k, s))
        .collect();
    let rigid_ecc = spec.rigid_superstructure.as_ref().map(|r| {
        c.pos("rigid_superstructure.weight", r.weight);
        c.pos("rigid_superstructure.height", r.height);
        eccentricity(
            &mut c,
            dim,
            "rigid_superstructure.eccentricity",
            &r.eccentricity,
        )
    });
    check_damping(&mut c, &spec.damping);
    check_analysis(&mut c, &spec.analysis);
    if let Some(cs) = &spec.collapse {
        c.0.extend(cs.violations());
    }
    let groups = check_bearing_groups(&mut c, dim, &spec.bearings, dir);
    if !c.0.is_empty() {
        return Err(SolverError::Model(c.0.join("; ")));
    }
    Ok(Validated {
        dim,
        lx,
        ly,
        base_ecc,
        storey_data,
        rigid_ecc,
        groups,
    })
}

/// Checks `plan` and returns `(Lx, Ly)` (`Ly = 0` in 2-D; placeholders if invalid).
fn check_plan(c: &mut Check, dim: usize, plan: &Numbers) -> (f64, f64) {
    let nh = dim - 1; // horizontal directions
    let plan = plan.to_vec();
    if plan.len() != nh {
        c.fail(format!(
            "plan: must have {nh} value(s) ({}) in a {dim}-D model, found {}",
            if dim == 2 { "Lx" } else { "[Lx, Ly]" },
            plan.len()
        ));
    }
    for (i, v) in plan.iter().enumerate() {
        c.pos(&format!("plan[{i}]"), *v);
    }
    (
        plan.first().copied().unwrap_or(1.0),
        plan.get(1).copied().unwrap_or(0.0),
    )
}

/// Checks a mass-centre offset (`ex`, or `[ex, ey]` in 3-D; default zero) and returns
/// it as `[ex, ey]`.
fn eccentricity(c: &mut Check, dim: usize, field: &str, e: &Option<Numbers>) -> [f64; 2] {
    let nh = dim - 1;
    let v = e.as_ref().map_or_else(|| vec![0.0; nh], Numbers::to_vec);
    if v.len() != nh {
        c.fail(format!(
            "{field}: must have {nh} value(s) in a {dim}-D model, found {}",
            v.len()
        ));
        return [0.0; 2];
    }
    for (i, x) in v.iter().enumerate() {
        c.finite(&format!("{field}[{i}]"), *x);
    }
    [v[0], v.get(1).copied().unwrap_or(0.0)]
}

/// Checks storey `k`; returns its shear stiffnesses and floor eccentricity.
fn check_storey(c: &mut Check, dim: usize, k: usize, s: &StoreySpec) -> (Vec<f64>, [f64; 2]) {
    let nh = dim - 1;
    let f = |n: &str| format!("storeys[{k}].{n}");
    c.pos(&f("weight"), s.weight);
    c.pos(&f("height"), s.height);
    let kk = s.stiffness.to_vec();
    if kk.len() != nh {
        c.fail(format!(
            "{}: must have {nh} value(s) ({}) in a {dim}-D model, found {}",
            f("stiffness"),
            if dim == 2 { "k" } else { "[kx, ky]" },
            kk.len()
        ));
    }
    for (i, v) in kk.iter().enumerate() {
        c.pos(&format!("{}[{i}]", f("stiffness")), *v);
    }
    if let Some(t) = s.torsional_stiffness {
        if dim == 2 {
            c.fail(format!("{}: only in a 3-D model", f("torsional_stiffness")));
        }
        c.pos(&f("torsional_stiffness"), t);
    }
    let e = eccentricity(c, dim, &f("eccentricity"), &s.eccentricity);
    (kk, e)
}

/// Checks the damping options (the matching periods, if given, fit the kind).
fn check_damping(c: &mut Check, d: &DampingSpec) {
    c.nonneg("damping.ratio", d.ratio);
    if let Some(p) = &d.periods {
        let need = match d.kind {
            DampingKind::Rayleigh => 2,
            DampingKind::Stiffness => 1,
            DampingKind::None => p.len(),
        };
        if p.len() != need {
            c.fail(format!(
                "damping.periods: must have {need} value(s) for kind {:?}, found {}",
                d.kind,
                p.len()
            ));
        }
        for (i, v) in p.iter().enumerate() {
            c.pos(&format!("damping.periods[{i}]"), *v);
        }
    }
}

/// Checks the analysis options.
fn check_analysis(c: &mut Check, a: &AnalysisSpec) {
    if let Some(dt) = a.dt {
        c.pos("analysis.dt", dt);
    }
    if let Some(t) = a.duration {
        c.pos("analysis.duration", t);
    }
    if a.gravity_steps == 0 {
        c.fail("analysis.gravity_steps = 0: must be >= 1".into());
    }
    if !(a.tolerance.is_finite() && a.tolerance > 0.0 && a.tolerance < 1e-2) {
        c.fail(format!(
            "analysis.tolerance = {}: must be in (0, 1e-2)",
            a.tolerance
        ));
    }
    if a.max_iterations == 0 {
        c.fail("analysis.max_iterations = 0: must be >= 1".into());
    }
    if a.max_step_cuts > 20 {
        c.fail(format!(
            "analysis.max_step_cuts = {}: must be <= 20",
            a.max_step_cuts
        ));
    }
}

/// Checks the bearing groups; a parameter file named by several groups is read once.
fn check_bearing_groups(
    c: &mut Check,
    dim: usize,
    specs: &[BearingGroupSpec],
    dir: &Path,
) -> Vec<Group> {
    if specs.is_empty() {
        c.fail("bearings: at least one bearing group is required".into());
    }
    let mut params_cache: HashMap<PathBuf, Arc<BearingParams>> = HashMap::new();
    let mut groups = Vec::new();
    for (g, b) in specs.iter().enumerate() {
        let name = b.name.clone().unwrap_or_else(|| format!("group{}", g + 1));
        let source = bearing_source(c, g, b, dir, &mut params_cache);
        let positions = bearing_positions(c, dim, g, b);
        check_bearing_options(c, dim, g, b);
        groups.push(Group {
            name,
            source,
            positions,
        });
    }
    groups
}

/// Checks and resolves the element source of group `g`: a preset, a parameter file
/// (through `cache`) or a linear stand-in, exactly one of them.
fn bearing_source(
    c: &mut Check,
    g: usize,
    b: &BearingGroupSpec,
    dir: &Path,
    params_cache: &mut HashMap<PathBuf, Arc<BearingParams>>,
) -> Source {
    let f = |n: &str| format!("bearings[{g}].{n}");
    let sources = [b.preset.is_some(), b.params.is_some(), b.linear.is_some()];
    let mut source: Source = (None, None);
    if sources.iter().filter(|x| **x).count() != 1 {
        c.fail(format!(
            "bearings[{g}]: give exactly one of preset, params or linear"
        ));
    } else if let Some(p) = &b.preset {
        match BearingParams::preset(p) {
            Ok(p) => source.0 = Some(Arc::new(p)),
            Err(e) => c.fail(format!("{}: {e}", f("preset"))),
        }
    } else if let Some(p) = &b.params {
        let path = dir.join(p);
        if let Some(hit) = params_cache.get(&path) {
            source.0 = Some(hit.clone());
        } else {
            match read_params(&path) {
                Ok(pp) => {
                    let pp = Arc::new(pp);
                    params_cache.insert(path, pp.clone());
                    source.0 = Some(pp);
                }
                Err(e) => c.fail(format!("{}: {e}", f("params"))),
            }
        }
    } else if let Some(l) = &b.linear {
        c.pos(&f("linear.horizontal_stiffness"), l.horizontal_stiffness);
        c.pos(&f("linear.vertical_stiffness"), l.vertical_stiffness);
        let rot = l.rotational_stiffness.unwrap_or(1e9);
        let tor = l.torsional_stiffness.unwrap_or(1e9);
        let h = l.height.unwrap_or(300.0);
        c.pos(&f("linear.rotational_stiffness"), rot);
        c.pos(&f("linear.torsional_stiffness"), tor);
        c.pos(&f("linear.height"), h);
        source.1 = Some(LinearStiffness {
            horizontal: l.horizontal_stiffness,
            vertical: l.vertical_stiffness,
            rotational: rot,
            torsional: tor,
            height: h,
        });
    }
    source
}

/// Checks and expands the plan positions of group `g` (2-D: `x`; 3-D: an `x`–`y` grid
/// or explicit `positions`).
fn bearing_positions(c: &mut Check, dim: usize, g: usize, b: &BearingGroupSpec) -> Vec<[f64; 2]> {
    let f = |n: &str| format!("bearings[{g}].{n}");
    let mut pos = Vec::new();
    match (dim, &b.x, &b.y, &b.positions) {
        (2, Some(xs), None, None) => pos.extend(xs.iter().map(|&x| [x, 0.0])),
        (2, _, _, _) => c.fail(format!(
            "bearings[{g}]: a 2-D group gives its plan positions as x = [...] (no y, no positions)"
        )),
        (3, Some(xs), Some(ys), None) => {
            for &y in ys {
                pos.extend(xs.iter().map(|&x| [x, y]));
            }
        }
        (3, None, None, Some(p)) => pos.extend(p.iter().copied()),
        _ => c.fail(format!(
            "bearings[{g}]: a 3-D group gives either x = [...] and y = [...] (a grid) or positions = [[x, y], ...]"
        )),
    }
    if pos.is_empty() && !c.0.iter().any(|m| m.starts_with(&format!("bearings[{g}]"))) {
        c.fail(format!("bearings[{g}]: no bearing positions"));
    }
    for (i, p) in pos.iter().enumerate() {
        c.finite(&format!("{}[{i}]", f("positions")), p[0]);
        c.finite(&format!("{}[{i}]", f("positions")), p[1]);
    }
    pos
}

/// Checks the element options of group `g` (multiplicity, shear distance, springs).
fn check_bearing_options(c: &mut Check, dim: usize, g: usize, b: &BearingGroupSpec) {
    let f = |n: &str| format!("bearings[{g}].{n}");
    if let Some(m) = b.multiplicity {
        if dim == 3 {
            c.fail(format!("{}: only in a 2-D model", f("multiplicity")));
        }
        c.pos(&f("multiplicity"), m);
    }
    if let Some(sd) = b.shear_distance
        && !(sd.is_finite() && (0.0..=1.0).contains(&sd))
    {
        c.fail(format!("{} = {sd}: must be in [0, 1]", f("shear_distance")));
    }
    if let Some(k) = b.rotational_stiffness {
        c.nonneg(&f("rotational_stiffness"), k);
    }
    if let Some(k) = b.torsional_stiffness {
        if dim == 2 {
            c.fail(format!("{}: only in a 3-D model", f("torsional_stiffness")));
        }
        c.nonneg(&f("torsional_stiffness"), k);
    }
}

/// The dimension, the plan size and the base slab DOFs: what every body, storey and
/// bearing of the model is attached through.
struct Frame {
    dim: usize,
    lx: f64,
    ly: f64,
    /// Slab translation along X.
    hx: usize,
    /// Slab translation along Y (3-D).
    hy: Option<usize>,
    /// Slab vertical translation.
    vz: usize,
    /// Slab rocking rotations, if free.
    rocking: Vec<usize>,
    /// Slab torsion (3-D).
    torsion: Option<usize>,
}

impl Frame {
    /// Numbers the base slab DOFs: translations, rocking (if free), torsion (3-D).
    fn new(b: &mut Builder, dim: usize, rocking: bool, (lx, ly): (f64, f64), lref: f64) -> Self {
        let hx = b.dof("base.ux".into(), false, lref);
        let hy = (dim == 3).then(|| b.dof("base.uy".into(), false, lref));
        let vz = b.dof(
            if dim == 2 { "base.uy" } else { "base.uz" }.into(),
            false,
            lref,
        );
        let mut rk = Vec::new();
        if rocking {
            if dim == 2 {
                rk.push(b.dof("base.rz".into(), true, lref));
            } else {
                rk.push(b.dof("base.rx".into(), true, lref));
                rk.push(b.dof("base.ry".into(), true, lref));
            }
        }
        let torsion = (dim == 3).then(|| b.dof("base.rz".into(), true, lref));
        Frame {
            dim,
            lx,
            ly,
            hx,
            hy,
            vz,
            rocking: rk,
            torsion,
        }
    }

    /// Rocking DOF `i`, if the slab may rock.
    fn rk(&self, i: usize) -> Option<usize> {
        self.rocking.get(i).copied()
    }

    /// The vertical motion of a plan point `e` of the slab or superstructure.
    fn vertical_at(&self, e: [f64; 2]) -> Combo {
        let rk = |i| self.rk(i);
        if self.dim == 2 {
            combo(&[(Some(self.vz), 1.0), (rk(0), e[0])])
        } else {
            combo(&[(Some(self.vz), 1.0), (rk(0), e[1]), (rk(1), -e[0])])
        }
    }

    /// Body motions and inertias of the base slab (weight `weight`, mass centre `e`).
    fn base_slab(&self, weight: f64, e: [f64; 2]) -> (Vec<Combo>, Vec<f64>) {
        let (hx, hy, torsion, lx, ly) = (self.hx, self.hy, self.torsion, self.lx, self.ly);
        let rk = |i| self.rk(i);
        let mb = weight / G_MM_S2;
        if self.dim == 2 {
            (
                vec![
                    combo(&[(Some(hx), 1.0)]),
                    self.vertical_at(e),
                    combo(&[(rk(0), 1.0)]),
                ],
                vec![mb, mb, mb * lx * lx / 12.0],
            )
        } else {
            (
                vec![
                    combo(&[(Some(hx), 1.0), (torsion, -e[1])]),
                    combo(&[(hy, 1.0), (torsion, e[0])]),
                    self.vertical_at(e),
                    combo(&[(rk(0), 1.0)]),
                    combo(&[(rk(1), 1.0)]),
                    combo(&[(torsion, 1.0)]),
                ],
                vec![
                    mb,
                    mb,
                    mb,
                    mb * ly * ly / 12.0,
                    mb * lx * lx / 12.0,
                    mb * (lx * lx + ly * ly) / 12.0,
                ],
            )
        }
    }

    /// Body motions and inertias of a rigid superstructure (mass centre at half its
    /// height above the slab, offset `e` in plan).
    fn rigid_superstructure(&self, r: &RigidSpec, e: [f64; 2]) -> (Vec<Combo>, Vec<f64>) {
        let (hx, hy, torsion, lx, ly) = (self.hx, self.hy, self.torsion, self.lx, self.ly);
        let rk = |i| self.rk(i);
        let m = r.weight / G_MM_S2;
        let hc = 0.5 * r.height;
        let hh = r.height * r.height;
        if self.dim == 2 {
            (
                vec![
                    combo(&[(Some(hx), 1.0), (rk(0), -hc)]),
                    self.vertical_at(e),
                    combo(&[(rk(0), 1.0)]),
                ],
                vec![m, m, m * (lx * lx + hh) / 12.0],
            )
        } else {
            (
                vec![
                    combo(&[(Some(hx), 1.0), (torsion, -e[1]), (rk(1), hc)]),
                    combo(&[(hy, 1.0), (torsion, e[0]), (rk(0), -hc)]),
                    self.vertical_at(e),
                    combo(&[(rk(0), 1.0)]),
                    combo(&[(rk(1), 1.0)]),
                    combo(&[(torsion, 1.0)]),
                ],
                vec![
                    m,
                    m,
                    m,
                    m * (ly * ly + hh) / 12.0,
                    m * (lx * lx + hh) / 12.0,
                    m * (lx * lx + ly * ly) / 12.0,
                ],
            )
        }
    }

    /// 2-D storey below `floor`: adds its spring to `stiffness`; returns the floor's
    /// body motions, inertias and the storey drift.
    fn storey_2d(
        &self,
        stiffness: &mut Triplets,
        s: &StoreySpec,
        kk: &[f64],
        e: [f64; 2],
        floor: &[usize],
        below: &[usize],
    ) -> (Vec<Combo>, Vec<f64>, Vec<Combo>) {
        let rk = |i| self.rk(i);
        let m = s.weight / G_MM_S2;
        let dh = s.height;
        let lx = self.lx;
        let drift = combo(&[(Some(floor[0]), 1.0), (Some(below[0]), -1.0), (rk(0), dh)]);
        Builder::outer(stiffness, kk[0], &drift);
        (
            vec![
                combo(&[(Some(floor[0]), 1.0)]),
                self.vertical_at(e),
                combo(&[(rk(0), 1.0)]),
            ],
            vec![m, m, m * lx * lx / 12.0],
            vec![drift],
        )
    }

    /// 3-D storey below `floor`: adds its X, Y and torsion springs to `stiffness`;
    /// returns the floor's body motions, inertias and the X and Y storey drifts.
    fn storey_3d(
        &self,
        stiffness: &mut Triplets,
        s: &StoreySpec,
        kk: &[f64],
        e: [f64; 2],
        floor: &[usize],
        below: &[usize],
    ) -> (Vec<Combo>, Vec<f64>, Vec<Combo>) {
        let rk = |i| self.rk(i);
        let m = s.weight / G_MM_S2;
        let dh = s.height;
        let (lx, ly) = (self.lx, self.ly);
        let dx = combo(&[(Some(floor[0]), 1.0), (Some(below[0]), -1.0), (rk(1), -dh)]);
        let dy = combo(&[(Some(floor[1]), 1.0), (Some(below[1]), -1.0), (rk(0), dh)]);
        let dt = combo(&[(Some(floor[2]), 1.0), (Some(below[2]), -1.0)]);
        let kt = s
            .torsional_stiffness
            .unwrap_or((kk[0] * ly * ly + kk[1] * lx * lx) / 12.0);
        Builder::outer(stiffness, kk[0], &dx);
        Builder::outer(stiffness, kk[1], &dy);
        Builder::outer(stiffness, kt, &dt);
        (
            vec![
                combo(&[(Some(floor[0]), 1.0), (Some(floor[2]), -e[1])]),
                combo(&[(Some(floor[1]), 1.0), (Some(floor[2]), e[0])]),
                self.vertical_at(e),
                combo(&[(rk(0), 1.0)]),
                combo(&[(rk(1), 1.0)]),
                combo(&[(Some(floor[2]), 1.0)]),
            ],
            vec![
                m,
                m,
                m,
                m * ly * ly / 12.0,
                m * lx * lx / 12.0,
                m * (lx * lx + ly * ly) / 12.0,
            ],
            vec![dx, dy],
        )
    }

    /// The slab DOFs a bearing's top node follows, in map column order.
    fn slab_dofs(&self) -> Vec<usize> {
        let mut base_dofs: Vec<usize> = vec![self.hx];
        base_dofs.extend(self.hy);
        base_dofs.push(self.vz);
        base_dofs.extend(&self.rocking);
        base_dofs.extend(self.torsion);
        base_dofs
    }

    /// The map `u_e = map · q[base_dofs]` of a bearing at plan point `(r_x, r_y)` with
    /// `nde` element DOFs (its top node follows the slab), and the element DOFs of the
    /// top node's horizontal and vertical translations.
    fn top_node_map(
        &self,
        base_dofs: &[usize],
        nde: usize,
        r_x: f64,
        r_y: f64,
    ) -> (Vec<f64>, Vec<usize>, usize) {
        let (hx, hy, vz, torsion) = (self.hx, self.hy, self.vz, self.torsion);
        let rk = |i| self.rk(i);
        let col = |d: usize| base_dofs.iter().position(|&x| x == d);
        let nb = base_dofs.len();
        let mut map = vec![0.0; nde * nb];
        let mut set = |row: usize, d: Option<usize>, v: f64| {
            if let Some(j) = d.and_then(col) {
                map[row + j * nde] += v;
            }
        };
        let (top_h, top_v) = if self.dim == 2 {
            // J = (ux, uy, rz) at element DOFs 3, 4, 5.
            set(3, Some(hx), 1.0);
            set(4, Some(vz), 1.0);
            set(4, rk(0), r_x);
            set(5, rk(0), 1.0);
            (vec![3], 4)
        } else {
            // J = (ux, uy, uz, rx, ry, rz) at element DOFs 6..12.
            set(6, Some(hx), 1.0);
            set(6, torsion, -r_y);
            set(7, hy, 1.0);
            set(7, torsion, r_x);
            set(8, Some(vz), 1.0);
            set(8, rk(0), r_y);
            set(8, rk(1), -r_x);
            set(9, rk(0), 1.0);
            set(10, rk(1), 1.0);
            set(11, torsion, 1.0);
            (vec![6, 7], 8)
        };
        (map, top_h, top_v)
    }

    /// Influence vectors: a rigid ground translation along X (Y) moves the slab and
    /// every floor along X (Y).
    fn influence_vectors(&self, storeys: &[Storey], ndof: usize) -> Vec<Vec<f64>> {
        let (hx, hy) = (self.hx, self.hy);
        let mut influence = Vec::new();
        for d in 0..self.dim - 1 {
            let mut v = vec![0.0; ndof];
            v[if d == 0 { hx } else { hy.unwrap_or(hx) }] = 1.0;
            for s in storeys {
                v[s.floor[d]] = 1.0;
            }
            influence.push(v);
        }
        influence
    }

    /// The public description of the slab DOFs.
    fn base_dofs(&self) -> BaseDofs {
        BaseDofs {
            horizontal: std::iter::once(self.hx).chain(self.hy).collect(),
            vertical: self.vz,
            rocking: self.rocking.clone(),
            torsion: self.torsion,
        }
    }
}

/// Adds the storeys bottom up (floor DOFs, storey springs, floor masses and weights);
/// floor `k` moves relative to floor `k − 1`, the first one relative to the slab.
fn add_storeys(
    b: &mut Builder,
    f: &Frame,
    specs: &[StoreySpec],
    storey_data: &[(Vec<f64>, [f64; 2])],
    lref: f64,
) -> Vec<Storey> {
    let dim = f.dim;
    let mut storeys = Vec::new();
    let mut below: Vec<usize> = if dim == 2 {
        vec![f.hx]
    } else {
        vec![f.hx, f.hy.unwrap_or(f.hx), f.torsion.unwrap_or(f.hx)]
    };
    let mut elevation = 0.0;
    for (k, (s, (kk, e))) in specs.iter().zip(storey_data).enumerate() {
        let n = k + 1;
        elevation += s.height;
        let floor: Vec<usize> = if dim == 2 {
            vec![b.dof(format!("floor{n}.ux"), false, lref)]
        } else {
            vec![
                b.dof(format!("floor{n}.ux"), false, lref),
                b.dof(format!("floor{n}.uy"), false, lref),
                b.dof(format!("floor{n}.rz"), true, lref),
            ]
        };
        let (motion, inertia, drift) = if dim == 2 {
            f.storey_2d(&mut b.stiffness, s, kk, *e, &floor, &below)
        } else {
            f.storey_3d(&mut b.stiffness, s, kk, *e, &floor, &below)
        };
        b.floor(dim, &motion, &inertia, s.weight);
        storeys.push(Storey {
            floor: floor.clone(),
            drift,
            height: s.height,
            elevation,
        });
        below = floor;
    }
    storeys
}

/// Places every bearing of every group, labelled `B1`, `B2`, … in group order; the
/// top node of each follows the slab.
fn place_bearings(
    f: &Frame,
    groups: &[Group],
    specs: &[BearingGroupSpec],
) -> Result<Vec<BearingSlot>, SolverError> {
    let dim = f.dim;
    let mut bearings = Vec::new();
    let base_dofs = f.slab_dofs();
    let mut label = 0;
    for (group, gspec) in groups.iter().zip(specs) {
        let (gname, source) = (&group.name, &group.source);
        for p in &group.positions {
            label += 1;
            let (r_x, r_y) = (p[0], p[1]);
            let (element, qd_kd) = bearing_element(source, gspec, gname, dim, r_x, r_y)?;
            let nde = element.ndof();
            let (map, top_h, top_v) = f.top_node_map(&base_dofs, nde, r_x, r_y);
            bearings.push(BearingSlot {
                label: format!("B{label}"),
                group: gname.clone(),
                position: *p,
                multiplicity: gspec.multiplicity.unwrap_or(1.0),
                element,
                dofs: base_dofs.clone(),
                map,
                top_horizontal: top_h,
                top_vertical: top_v,
                qd_kd,
            });
        }
    }
    Ok(bearings)
}

/// A bearing element and the characteristic strength and post-yield stiffness
/// `(Qd, Kd)` of one bearing.
type ElementAndStrength = (Box<dyn Bearing>, (f64, f64));

/// The element of one bearing at plan point `(r_x, r_y)`, and its `(Qd, Kd)` for the
/// summary.
fn bearing_element(
    source: &Source,
    gspec: &BearingGroupSpec,
    gname: &str,
    dim: usize,
    r_x: f64,
    r_y: f64,
) -> Result<ElementAndStrength, SolverError> {
    let (element, qd_kd): (Box<dyn Bearing>, (f64, f64)) = match source {
        (Some(params), _) => {
            let el = if dim == 2 {
                bearing::mechanistic_2d(
                    params.clone(),
                    r_x,
                    Element2dConfig {
                        shear_distance: gspec.shear_distance.unwrap_or(0.5),
                        rotational_stiffness: gspec.rotational_stiffness,
                        orientation: None,
                    },
                )
            } else {
                bearing::mechanistic_3d(
                    params.clone(),
                    r_x,
                    r_y,
                    lead_rubber::Element3dConfig {
                        shear_distance: gspec.shear_distance.unwrap_or(0.5),
                        orientation: None,
                        local_y: None,
                        rotational_stiffness: gspec.rotational_stiffness,
                        torsional_stiffness: gspec.torsional_stiffness,
                    },
                )
            }
            .map_err(|e| SolverError::Model(format!("bearing group `{gname}`: {e}")))?;
            let kd = params.derived().shear_stiffness
                + params.lead().map_or(0.0, |l| l.alpha * l.stiffness);
            let qd = params.lead().map_or(0.0, |l| l.characteristic_strength());
            (el, (qd, kd))
        }
        (None, Some(s)) => (
            Box::new(LinearBearing::new(dim, *s)) as Box<dyn Bearing>,
            (0.0, s.horizontal),
        ),
        (None, None) => unreachable!("validated: one source per group"),
    };
    Ok((element, qd_kd))
}

/// Superstructure damping matrix `a0·M_s + a1·K_s` (terms with a zero coefficient
/// left out).
fn damping_matrix(damping: Damping, damping_mass: &Triplets, stiffness: &Triplets) -> Triplets {
    let mut damping_matrix = Vec::new();
    if damping.a0 != 0.0 {
        damping_matrix.extend(damping_mass.iter().map(|&(i, j, v)| (i, j, damping.a0 * v)));
    }
    if damping.a1 != 0.0 {
        damping_matrix.extend(stiffness.iter().map(|&(i, j, v)| (i, j, damping.a1 * v)));
    }
    damping_matrix
}

/// Periods of the superstructure on a fixed base: the floor DOFs' block of `K` and `M`.
fn fixed_base_periods(
    mass: &Triplets,
    stiffness: &Triplets,
    dofs: &[usize],
) -> Result<Vec<f64>, String> {
    let n = dofs.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let pos: HashMap<usize, usize> = dofs.iter().enumerate().map(|(i, &d)| (d, i)).collect();
    let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut k = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (t, out) in [(mass, &mut m), (stiffness, &mut k)] {
        for &(i, j, v) in t {
            if let (Some(&a), Some(&b)) = (pos.get(&i), pos.get(&j)) {
                out[(a, b)] += v;
            }
        }
    }
    let l = nalgebra::Cholesky::new(m.clone())
        .ok_or("the floor mass matrix is not positive definite")?
        .l();
    let li = l
        .clone()
        .try_inverse()
        .ok_or("the floor mass matrix is singular")?;
    let a = &li * k * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = nalgebra::SymmetricEigen::new(a);
    let mut periods: Vec<f64> = eig
        .eigenvalues
        .iter()
        .map(|&w2| {
            if w2 > 0.0 {
                2.0 * std::f64::consts::PI / w2.sqrt()
            } else {
                f64::INFINITY
            }
        })
        .collect();
    periods.sort_by(|a, b| b.total_cmp(a));
    Ok(periods)
}

fn damping_coefficients(d: &DampingSpec, periods: &[f64]) -> Result<Damping, String> {
    let w = |t: f64| 2.0 * std::f64::consts::PI / t;
    let zeta = d.ratio;
    let none = Damping { a0: 0.0, a1: 0.0 };
    if d.kind == DampingKind::None || zeta == 0.0 {
        return Ok(none);
    }
    if periods.is_empty() {
        // A rigid superstructure has no storey stiffness to damp.
        return Ok(none);
    }
    match d.kind {
        DampingKind::None => Ok(none),
        DampingKind::Stiffness => {
            let t = d.periods.as_ref().map_or(periods[0], |p| p[0]);
            Ok(Damping {
                a0: 0.0,
                a1: 2.0 * zeta / w(t),
            })
        }
        DampingKind::Rayleigh => {
            let (ti, tj) = match &d.periods {
                Some(p) => (p[0], p[1]),
                None if periods.len() >= 2 => (periods[0], periods[periods.len().min(3) - 1]),
                None => {
                    return Ok(Damping {
                        a0: 0.0,
                        a1: 2.0 * zeta / w(periods[0]),
                    });
                }
            };
            let (wi, wj) = (w(ti), w(tj));
            if (wi - wj).abs() < 1e-12 * wi {
                return Err(format!(
                    "damping.periods: the two Rayleigh periods must differ (got {ti} and {tj} s)"
                ));
            }
            Ok(Damping {
                a0: 2.0 * zeta * wi * wj / (wi + wj),
                a1: 2.0 * zeta / (wi + wj),
            })
        }
    }
}
