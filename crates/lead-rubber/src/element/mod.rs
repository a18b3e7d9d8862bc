//! The stateful elements, one design for every kind (`docs/architecture.md`): a
//! [`Kinematics`] (what the host drives and how it maps to the bearing's basic
//! deformations and back to nodal forces) over the stateless kernel, with the trial /
//! commit / revert state machine, the sticky status and the restart written once in
//! [`Element`]. Hosts that hold many kinds behind one pointer (the C handle, the solver
//! crate) use the object-safe [`BearingElement`].
//!
//! Kinds:
//! * [`BasicElement2d`], [`BasicElement3d`]: the bearing itself, driven by `(u, w)` or
//!   `(u_y, u_z, w)`;
//! * [`Element2d`] (6 DOF) and [`Element3d`] (12 DOF): two-node elements in global
//!   coordinates with OpenSees bearing conventions ([`frame2d`], [`frame3d`]).
//!
//! The pipeline from nodal displacements to forces and tangent — kinematics, kernel,
//! kinematics — is [`integrate_element`], used by [`Element`] and by the C kernel alike.

mod axial;
pub mod basic;
pub mod frame2d;
pub mod frame3d;
mod response;

use std::fmt::Debug;
use std::sync::Arc;

use nalgebra::SMatrix;

use crate::error::{ElementError, StepError, first_non_finite};
use crate::kernel::{self, Geometry, Outcome, Scratch, State, Step, StepReport, TangentKind};
use crate::params::BearingParams;
use crate::solve::NewtonOptions;

pub use axial::{AXIAL_LOAD_MAX_ITERATIONS, AXIAL_LOAD_TOLERANCE, AxialTrial};
pub use basic::{Basic, BasicElement2d, BasicElement3d};
pub use frame2d::{Element2d, Element2dConfig, Kinematics2d, Matrix6, Vector6};
pub use frame3d::{Element3d, Element3dConfig, Kinematics3d, Matrix12, Vector12};
pub use response::Response;

/// A fixed-size vector or matrix of `f64` seen as its column-major values.
pub trait Values: Copy + Debug + PartialEq + Send + Sync + 'static {
    /// Number of values.
    const LEN: usize;
    /// All zeros.
    fn zeros() -> Self;
    /// The values, column-major.
    fn values(&self) -> &[f64];
    /// The values, mutable.
    fn values_mut(&mut self) -> &mut [f64];
    /// From `LEN` column-major values.
    fn from_values(v: &[f64]) -> Self;
}

impl<const R: usize, const C: usize> Values for SMatrix<f64, R, C> {
    const LEN: usize = R * C;
    fn zeros() -> Self {
        SMatrix::zeros()
    }
    fn values(&self) -> &[f64] {
        self.as_slice()
    }
    fn values_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
    fn from_values(v: &[f64]) -> Self {
        SMatrix::from_column_slice(v)
    }
}

/// What a host drives and gets back: the map from its input (nodal displacements, or the
/// basic deformations themselves) to the bearing's basic input, and from a solved basic
/// step to the host's force vector and its exact derivative.
pub trait Kinematics: Copy + Debug + PartialEq + Send + Sync + 'static {
    /// The bearing geometry underneath.
    type Geometry: Geometry;
    /// What the host drives (`Values::LEN` entries).
    type Input: Values;
    /// What the map keeps from the input for the force (local displacements).
    type Local: Copy + Debug + PartialEq + Send + Sync;
    /// The host's force vector.
    type Force: Values;
    /// Its derivative with respect to the input, column-major.
    type Stiffness: Values;
    /// Kind name for messages (`"basic 2-D"`, `"2-D"`, …).
    const KIND: &'static str;
    /// Names of the input entries.
    const INPUT_NAMES: &'static [&'static str];
    /// Names of the input entries the element's record stores after the bearing record
    /// (two-node elements: the nodal displacements are not bearing history but fix the
    /// end rotations and the chord of the force vector; none for basic elements).
    const STORED_INPUT_NAMES: &'static [&'static str];

    /// The basic input of a host input over a step of time increment `dt`, with what the
    /// force needs of it.
    fn basic_input(
        &self,
        input: &Self::Input,
        dt: f64,
    ) -> (Self::Local, <Self::Geometry as Geometry>::Input);
    /// The host input that reproduces a bearing record, where the record determines it
    /// (basic elements); `None` for two-node elements, whose records store it.
    fn input_of_state<S: AsRef<[f64]>>(state: &State<Self::Geometry, S>) -> Option<Self::Input>;
    /// The force vector of a solved step's basic forces.
    fn force(&self, local: &Self::Local, forces: &Forces<Self>) -> Self::Force;
    /// The force vector and its exact derivative, given the basic tangent.
    fn force_and_stiffness(
        &self,
        local: &Self::Local,
        forces: &Forces<Self>,
        tangent: &<Self::Geometry as Geometry>::Tangent,
    ) -> (Self::Force, Self::Stiffness);
    /// Basic forces of the element (OpenSees `basicForce`).
    fn write_basic_forces(&self, local: &Self::Local, forces: &Forces<Self>, out: &mut Vec<f64>);
    /// Basic deformations of the element (OpenSees `basicDeformation`).
    fn write_basic_deformations(
        &self,
        input: &Self::Input,
        local: &Self::Local,
        out: &mut Vec<f64>,
    );
    /// The force vector in local axes, for two-node elements.
    fn write_local_force(
        &self,
        local: &Self::Local,
        forces: &Forces<Self>,
        out: &mut Vec<f64>,
    ) -> bool;
}

/// The basic forces of a kinematics' bearing.
pub type Forces<K> = <<K as Kinematics>::Geometry as Geometry>::Forces;

/// Length of the element record of kinematics `K` for parameter set `p`: the bearing
/// record, then the stored input.
pub fn record_len<K: Kinematics>(p: &BearingParams) -> usize {
    K::Geometry::state_len(p) + K::STORED_INPUT_NAMES.len()
}

/// Name of entry `i` of the element record of `K` whose bearing record has
/// `state_len` values (`None` past the end).
pub fn record_name<K: Kinematics>(state_len: usize, i: usize) -> Option<String> {
    if i < state_len {
        Some(State::<K::Geometry>::name(i))
    } else {
        K::STORED_INPUT_NAMES
            .get(i - state_len)
            .map(|n| n.to_string())
    }
}

/// Index of the entry called `name` in the element record of `K` (see
/// [`record_name`]).
pub fn record_index<K: Kinematics>(state_len: usize, name: &str) -> Option<usize> {
    if let Some(i) = State::<K::Geometry>::index(name).filter(|&i| i < state_len) {
        return Some(i);
    }
    K::STORED_INPUT_NAMES
        .iter()
        .position(|n| *n == name)
        .map(|k| state_len + k)
}

/// One state determination at element level: the basic step, the host input it was
/// solved for, and the host force vector with (if requested) its derivative.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementStep<K: Kinematics> {
    /// The basic step (bearing record, basic forces, basic tangent, report).
    pub step: Step<K::Geometry>,
    /// The host input.
    pub input: K::Input,
    /// What the kinematics kept of it.
    pub local: K::Local,
    /// The host force vector.
    pub force: K::Force,
    /// Its derivative, unless `TangentKind::None` was asked for.
    pub stiffness: Option<K::Stiffness>,
}

/// An element-level state determination without its record: the basic outcome and the
/// host force vector with (if requested) its derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementOutcome<K: Kinematics> {
    /// Basic forces, tangent and report.
    pub basic: Outcome<K::Geometry>,
    /// The host force vector.
    pub force: K::Force,
    /// Its derivative, unless `TangentKind::None` was asked for.
    pub stiffness: Option<K::Stiffness>,
}

/// The host force and stiffness of a solved basic outcome (`Elastic`: the initial
/// stiffness of the virgin bearing).
fn host_response<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
    local: &K::Local,
    out: &Outcome<K::Geometry>,
    kind: TangentKind,
) -> Result<(K::Force, Option<K::Stiffness>), StepError> {
    let (force, stiffness) = match (kind, &out.tangent) {
        (TangentKind::Consistent, Some(t)) => {
            let (f, k) = kin.force_and_stiffness(local, &out.forces, t);
            (f, Some(k))
        }
        (TangentKind::Consistent, None) => return Err(NO_TANGENT),
        (TangentKind::Elastic, _) => (
            kin.force(local, &out.forces),
            Some(initial_stiffness(kin, p)?),
        ),
        (TangentKind::None, _) => (kin.force(local, &out.forces), None),
    };
    check_host_finite::<K>(&force, stiffness.as_ref())?;
    Ok((force, stiffness))
}

/// The host force and stiffness are finite: a success never hands out a NaN or an
/// infinity. The nodal range ([`check_nodal_range`]) keeps the kinematics' products
/// inside `f64`; this is the net under it.
fn check_host_finite<K: Kinematics>(
    force: &K::Force,
    stiffness: Option<&K::Stiffness>,
) -> Result<(), StepError> {
    let stiffness = stiffness.map_or(&[][..], |k| k.values());
    for (field, values) in [("force", force.values()), ("stiffness", stiffness)] {
        if let Some((_, value)) = first_non_finite(values) {
            return Err(StepError::NonFinite { field, value });
        }
    }
    Ok(())
}

/// The stateless element pipeline: host input → basic input → kernel from `state0` →
/// host force and tangent. `TangentKind::Elastic` gives the initial stiffness (virgin
/// bearing, zero input).
pub fn integrate_element<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
    state0: &State<K::Geometry>,
    (input, dt): (&K::Input, f64),
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<ElementStep<K>, StepError> {
    check_nodal_range::<K>(p, input)?;
    let (local, basic) = kin.basic_input(input, dt);
    let step = kernel::integrate_with(p, state0, &basic, basic_kind(kind), opts)?;
    let (force, stiffness) = host_response(kin, p, &local, &step.outcome(), kind)?;
    Ok(ElementStep {
        step,
        input: *input,
        local,
        force,
        stiffness,
    })
}

/// The range of a two-node element's nodal displacements (`docs/reliability.md` §2):
/// translations within [`crate::error::MAX_COORDINATE`] bearing sizes `max(Do, H)`,
/// rotations within ±π/2; outside it [`StepError::OutOfRange`] naming the DOF (NaN and
/// infinities are left to the kernel's finiteness check). The bearing's own deformations
/// are then checked by the kernel ([`kernel::DeformationRange`]); this bound keeps the
/// elastic springs and the transformation to global forces finite.
pub fn check_nodal_range<K: Kinematics>(
    p: &BearingParams,
    input: &K::Input,
) -> Result<(), StepError> {
    if K::STORED_INPUT_NAMES.is_empty() {
        return Ok(());
    }
    let d = p.derived();
    let reach = crate::error::MAX_COORDINATE * d.geometry.outer_diameter.max(d.height);
    let half_pi = std::f64::consts::FRAC_PI_2;
    for (&field, &value) in K::INPUT_NAMES.iter().zip(input.values()) {
        let (max, basis) = if field.starts_with('r') {
            (half_pi, "nodal rotations within +-pi/2")
        } else {
            (reach, "nodal displacements within 1e9 max(Do, H)")
        };
        if value.is_finite() && value.abs() > max {
            return Err(StepError::OutOfRange {
                field,
                value,
                min: -max,
                max,
                basis,
            });
        }
    }
    Ok(())
}

/// The kernel's tangent kind for an element-level kind (the element's elastic
/// stiffness is its own initial one, so the kernel need not compute it).
fn basic_kind(kind: TangentKind) -> TangentKind {
    match kind {
        TangentKind::Consistent => TangentKind::Consistent,
        _ => TangentKind::None,
    }
}

/// The element pipeline on host buffers of element records ([`record_len`]), without
/// allocating: reads `state0` (checked), and on success only writes the trial record
/// into `state1` (the bearing record, then the input if the kinematics stores it).
pub fn integrate_element_into<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
    state0: &[f64],
    (input, dt): (&K::Input, f64),
    kind: TangentKind,
    opts: &NewtonOptions,
    state1: &mut [f64],
) -> Result<ElementOutcome<K>, StepError> {
    let n = element_record_split::<K>(p, state0.len())?;
    element_record_split::<K>(p, state1.len())?;
    check_nodal_range::<K>(p, input)?;
    let (local, basic) = kin.basic_input(input, dt);
    let out = kernel::integrate_into(
        p,
        &state0[..n],
        &basic,
        basic_kind(kind),
        opts,
        &mut state1[..n],
    )?;
    finish_element(kin, p, &local, out, input, kind, &mut state1[n..])
}

/// [`integrate_element_into`] on one buffer: committed on entry, the trial on success,
/// untouched on failure.
pub fn integrate_element_in_place<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
    state: &mut [f64],
    (input, dt): (&K::Input, f64),
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<ElementOutcome<K>, StepError> {
    let n = element_record_split::<K>(p, state.len())?;
    check_nodal_range::<K>(p, input)?;
    let (local, basic) = kin.basic_input(input, dt);
    // The host response is computed before the record is written, so a failure leaves
    // the buffer as it was.
    let (head, stored) = state.split_at_mut(n);
    let (out, (force, stiffness)) =
        kernel::integrate_in_place_then(p, head, &basic, basic_kind(kind), opts, |out| {
            host_response(kin, p, &local, out, kind)
        })?;
    Ok(store_input(out, force, stiffness, input, stored))
}

/// The host response of a solved trial, and the stored input written after the bearing
/// record.
fn finish_element<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
    local: &K::Local,
    out: Outcome<K::Geometry>,
    input: &K::Input,
    kind: TangentKind,
    stored: &mut [f64],
) -> Result<ElementOutcome<K>, StepError> {
    let (force, stiffness) = host_response(kin, p, local, &out, kind)?;
    Ok(store_input(out, force, stiffness, input, stored))
}

/// The element outcome, with the stored input written after the bearing record.
fn store_input<K: Kinematics>(
    out: Outcome<K::Geometry>,
    force: K::Force,
    stiffness: Option<K::Stiffness>,
    input: &K::Input,
    stored: &mut [f64],
) -> ElementOutcome<K> {
    if !stored.is_empty() {
        stored.copy_from_slice(input.values());
    }
    ElementOutcome {
        basic: out,
        force,
        stiffness,
    }
}

/// The length of the bearing record inside an element record of length `len`, or the
/// error naming the length needed.
fn element_record_split<K: Kinematics>(p: &BearingParams, len: usize) -> Result<usize, StepError> {
    let n = K::Geometry::state_len(p);
    if len == n + K::STORED_INPUT_NAMES.len() {
        Ok(n)
    } else {
        Err(StepError::RecordLength {
            geometry: K::KIND,
            len,
            expected: n + K::STORED_INPUT_NAMES.len(),
        })
    }
}

/// The virgin element: the kernel's virgin step at zero input.
fn virgin<K: Kinematics>(kin: &K, p: &BearingParams) -> Result<Snapshot<K>, StepError> {
    let step = kernel::initial_step::<K::Geometry>(p)?;
    let input = K::Input::zeros();
    let (local, _) = kin.basic_input(&input, 0.0);
    Snapshot::of(kin, step, input, local)
}

/// The initial (elastic) stiffness: virgin bearing, zero input.
pub fn initial_stiffness<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
) -> Result<K::Stiffness, StepError> {
    Ok(virgin(kin, p)?.stiffness)
}

/// A solved trial as an element keeps it: always with its consistent stiffness.
#[derive(Debug, PartialEq)]
struct Snapshot<K: Kinematics> {
    step: Step<K::Geometry>,
    tangent: <K::Geometry as Geometry>::Tangent,
    input: K::Input,
    local: K::Local,
    force: K::Force,
    stiffness: K::Stiffness,
}

impl<K: Kinematics> Clone for Snapshot<K> {
    fn clone(&self) -> Self {
        Snapshot {
            step: self.step.clone(),
            ..*self
        }
    }

    /// Reuses the record's allocation (commit and revert copy snapshots).
    fn clone_from(&mut self, source: &Self) {
        self.step.clone_from(&source.step);
        self.tangent = source.tangent;
        self.input = source.input;
        self.local = source.local;
        self.force = source.force;
        self.stiffness = source.stiffness;
    }
}

impl<K: Kinematics> Snapshot<K> {
    /// The snapshot of a step that carries its tangent (element steps are solved with
    /// the consistent one; the kernel returns it whenever it is asked to).
    fn of(
        kin: &K,
        step: Step<K::Geometry>,
        input: K::Input,
        local: K::Local,
    ) -> Result<Self, StepError> {
        let tangent = step.tangent.ok_or(NO_TANGENT)?;
        let (force, stiffness) = kin.force_and_stiffness(&local, &step.forces, &tangent);
        check_host_finite::<K>(&force, Some(&stiffness))?;
        Ok(Snapshot {
            step,
            tangent,
            input,
            local,
            force,
            stiffness,
        })
    }

    /// Solves the trial `input` from `state0` into this snapshot, reusing its record's
    /// allocation. On error the snapshot's record may hold anything: it is the spare.
    fn solve(
        &mut self,
        kin: &K,
        p: &BearingParams,
        state0: &State<K::Geometry>,
        (input, dt): (&K::Input, f64),
        opts: &NewtonOptions,
        work: &mut Scratch,
    ) -> Result<(), StepError> {
        check_nodal_range::<K>(p, input)?;
        let (local, basic) = kin.basic_input(input, dt);
        let out = kernel::integrate_reusing(
            p,
            state0,
            &basic,
            TangentKind::Consistent,
            opts,
            &mut self.step.state,
            work,
        )?;
        let tangent = out.tangent.ok_or(NO_TANGENT)?;
        let (force, stiffness) = kin.force_and_stiffness(&local, &out.forces, &tangent);
        check_host_finite::<K>(&force, Some(&stiffness))?;
        self.step.forces = out.forces;
        self.step.tangent = out.tangent;
        self.step.report = out.report;
        self.tangent = tangent;
        self.input = *input;
        self.local = local;
        self.force = force;
        self.stiffness = stiffness;
        Ok(())
    }
}

const NO_INPUT: StepError = StepError::InvalidState("internal: a record without its input");

const NO_TANGENT: StepError = StepError::InvalidState("internal: an element step without tangent");

/// The stateful element over kinematics `K`: the committed and the trial snapshot, the
/// virgin one for `revert_to_start`, a spare snapshot that a trial is solved into
/// (swapped with the trial on success, so a failed trial leaves the last one intact and
/// nothing is allocated per trial), the kernel's [`Scratch`], and the sticky status of
/// the last trial.
#[derive(Debug, Clone)]
pub struct Element<K: Kinematics> {
    params: Arc<BearingParams>,
    options: NewtonOptions,
    kin: K,
    start: Snapshot<K>,
    committed: Snapshot<K>,
    trial: Snapshot<K>,
    spare: Snapshot<K>,
    work: Scratch,
    status: Option<ElementError>,
    dt: f64,
}

impl<K: Kinematics> Element<K> {
    /// A virgin element. Fails only for a parameter set whose virgin Jacobian is
    /// singular.
    pub fn with_kinematics(params: Arc<BearingParams>, kin: K) -> Result<Self, ElementError> {
        let start = virgin(&kin, &params)?;
        Ok(Element {
            params,
            options: NewtonOptions::default(),
            kin,
            committed: start.clone(),
            trial: start.clone(),
            spare: start.clone(),
            work: Scratch::default(),
            start,
            status: None,
            dt: 0.0,
        })
    }

    /// An element restarted from a committed bearing record and the host input it was
    /// solved for (checked: the input's basic deformation must be the record's). Forces
    /// and tangent are re-solved at the committed deformation (zero increment, so the
    /// Bouc–Wen branch is neutral); every later trial is bit-identical to that of an
    /// uninterrupted run, because trials depend only on the committed record.
    pub fn restarted(
        params: Arc<BearingParams>,
        kin: K,
        state: State<K::Geometry>,
        input: &K::Input,
    ) -> Result<Self, ElementError> {
        let mut el = Self::with_kinematics(params, kin)?;
        el.restart_from(state, input)?;
        Ok(el)
    }

    fn restart_from(
        &mut self,
        state: State<K::Geometry>,
        input: &K::Input,
    ) -> Result<(), ElementError> {
        state.check()?;
        // Only what a committed state can hold: stored nodal displacements inside the
        // range every trial is held to (an entry beyond it, e.g. a rotation of −1e308,
        // gave non-finite nodal forces), named.
        check_nodal_range::<K>(&self.params, input).map_err(invalid_record)?;
        let (local, basic) = self.kin.basic_input(input, 0.0);
        if !same_deformation::<K::Geometry>(&basic, &state) {
            return Err(ElementError::Record(format!(
                "its deformation {:?} is not that of its input {:?}",
                state.deformation(),
                input.values()
            )));
        }
        let basic = <K::Geometry as Geometry>::input_from(state.deformation(), 0.0);
        let step = kernel::integrate_with(
            &self.params,
            &state,
            &basic,
            TangentKind::Consistent,
            &self.options,
        )
        .map_err(|e| match e {
            StepError::OutOfRange { .. } => invalid_record(e),
            e => ElementError::Step(e),
        })?;
        // Keep the record exactly as given (the zero-increment re-solve may polish it).
        let step = Step { state, ..step };
        self.committed = Snapshot::of(&self.kin, step, *input, local)?;
        self.trial.clone_from(&self.committed);
        self.status = None;
        Ok(())
    }

    /// Sets the time increment (s, `>= 0`) of the trials from the committed state, kept
    /// until it is set again: the physical time a step takes, which a heated lead core
    /// conducts heat over (`docs/theory.md` §13). 0 (the default): steps without time.
    pub fn set_time_increment(&mut self, dt: f64) {
        self.dt = dt;
    }

    /// The time increment of the trials ([`Element::set_time_increment`]).
    pub fn time_increment(&self) -> f64 {
        self.dt
    }

    /// Replaces the local solver options (tolerances, sub-steps).
    pub fn set_options(&mut self, options: NewtonOptions) {
        self.options = options;
    }

    /// The parameters.
    pub fn params(&self) -> &Arc<BearingParams> {
        &self.params
    }

    /// The kinematics.
    pub fn kinematics(&self) -> &K {
        &self.kin
    }

    /// Solves the trial for host input `input` from the committed state. On error the
    /// previous trial and the committed state are kept, and the error becomes the sticky
    /// [`Element::status`].
    pub fn set_trial_input(&mut self, input: &K::Input) -> Result<&Step<K::Geometry>, StepError> {
        let solved = self.spare.solve(
            &self.kin,
            &self.params,
            &self.committed.step.state,
            (input, self.dt),
            &self.options,
            &mut self.work,
        );
        match solved {
            Ok(()) => {
                std::mem::swap(&mut self.trial, &mut self.spare);
                self.status = None;
                Ok(&self.trial.step)
            }
            Err(e) => {
                self.status = Some(ElementError::Step(e));
                Err(e)
            }
        }
    }

    /// The current trial's basic step (state, forces, tangent, report).
    pub fn trial(&self) -> &Step<K::Geometry> {
        &self.trial.step
    }

    /// The consistent basic tangent of the current trial.
    pub fn basic_tangent(&self) -> &<K::Geometry as Geometry>::Tangent {
        &self.trial.tangent
    }

    /// The initial (elastic) basic tangent.
    pub fn initial_basic_tangent(&self) -> &<K::Geometry as Geometry>::Tangent {
        &self.start.tangent
    }

    /// The virgin step (initial tangent).
    pub fn initial(&self) -> &Step<K::Geometry> {
        &self.start.step
    }

    /// The committed bearing record.
    pub fn committed(&self) -> &State<K::Geometry> {
        &self.committed.step.state
    }

    /// The committed host input.
    pub fn committed_input(&self) -> &K::Input {
        &self.committed.input
    }

    /// The host force vector of the trial.
    pub fn force(&self) -> &K::Force {
        &self.trial.force
    }

    /// The consistent stiffness of the trial.
    pub fn stiffness(&self) -> &K::Stiffness {
        &self.trial.stiffness
    }

    /// The initial (elastic) stiffness.
    pub fn initial_stiffness(&self) -> &K::Stiffness {
        &self.start.stiffness
    }

    /// Error of the last trial, if it failed (cleared by a successful trial or a
    /// revert).
    pub fn status(&self) -> Option<&ElementError> {
        self.status.as_ref()
    }

    /// Accepts the current trial as the committed state. Refused after a failed trial
    /// (revert, or set a successful trial, first).
    pub fn commit(&mut self) -> Result<(), ElementError> {
        if let Some(e) = &self.status {
            return Err(ElementError::TrialFailed(Box::new(e.clone())));
        }
        self.committed.clone_from(&self.trial);
        Ok(())
    }

    /// Discards the trial: forces, tangent and state are again exactly those of the last
    /// commit.
    pub fn revert_to_last_commit(&mut self) {
        self.trial.clone_from(&self.committed);
        self.status = None;
    }

    /// Back to the virgin state.
    pub fn revert_to_start(&mut self) {
        self.committed.clone_from(&self.start);
        self.trial.clone_from(&self.start);
        self.status = None;
    }

    /// The element record of a snapshot: the bearing record, then the input if the
    /// kinematics stores it.
    fn record_of(s: &Snapshot<K>) -> Vec<f64> {
        let mut v = s.step.state.as_flat().to_vec();
        if !K::STORED_INPUT_NAMES.is_empty() {
            v.extend_from_slice(s.input.values());
        }
        v
    }

    /// Length of the bearing record (parameter-dependent: the springs' memory).
    fn state_len(&self) -> usize {
        K::Geometry::state_len(&self.params)
    }
}

/// A record refused because no committed state holds it (an entry outside the model's
/// range), naming the entry.
fn invalid_record(e: StepError) -> ElementError {
    ElementError::Record(e.to_string())
}

/// The basic deformation computed from a host input equals the record's, to round-off
/// of the kinematics (the record was solved for it).
fn same_deformation<G: Geometry>(basic: &G::Input, state: &State<G>) -> bool {
    let d = G::deformation_of(basic);
    let d = d.as_ref();
    let scale = 1.0
        + d.iter()
            .chain(state.deformation())
            .fold(0.0f64, |m, v| m.max(v.abs()));
    d.iter()
        .zip(state.deformation())
        .all(|(a, b)| (a - b).abs() <= 1e-12 * scale)
}

/// The object-safe face of every element kind, for hosts that hold several kinds behind
/// one pointer (the C handle, the solver crate). Slices are column-major; lengths are
/// those of [`BearingElement::input_len`] and [`BearingElement::force_len`].
pub trait BearingElement: Debug + Send {
    /// Kind name (`"basic 2-D"`, `"2-D"`, `"3-D"`, …).
    fn kind(&self) -> &'static str;
    /// Number of inputs (2 or 3 at basic level; 6 or 12 nodal DOFs).
    fn input_len(&self) -> usize;
    /// Number of force entries (the tangent is `force_len × input_len`).
    fn force_len(&self) -> usize;
    /// Names of the inputs.
    fn input_names(&self) -> &'static [&'static str];
    /// Solves a trial from the committed state. On error the committed state and the
    /// previous trial are kept and the error is sticky until a successful trial or a
    /// revert.
    fn set_trial(&mut self, input: &[f64]) -> Result<&StepReport, ElementError>;
    /// Sets the time increment (s) of the trials from the committed state
    /// ([`Element::set_time_increment`]); a negative or non-finite one fails the trials.
    fn set_time_increment(&mut self, dt: f64);
    /// Resisting force of the current trial.
    fn resisting_force(&self) -> &[f64];
    /// Consistent tangent of the current trial.
    fn tangent(&self) -> &[f64];
    /// Initial (elastic) tangent.
    fn initial_tangent(&self) -> &[f64];
    /// Accepts the current trial; refused after a failed trial.
    fn commit(&mut self) -> Result<(), ElementError>;
    /// Back to the last commit.
    fn revert_to_last_commit(&mut self);
    /// Back to the virgin state.
    fn revert_to_start(&mut self);
    /// The sticky status: the error of the last trial, if it failed.
    fn status(&self) -> Option<&ElementError>;
    /// Report of the current trial's local solve.
    fn report(&self) -> &StepReport;
    /// Axial force `P` of the current trial (compression positive).
    fn axial_force(&self) -> f64;
    /// The lead core's temperature rise at the current trial (°C above its initial
    /// temperature, the record's `T_rise`; 0 without heating, `docs/theory.md` §13).
    fn lead_temperature_rise(&self) -> f64 {
        0.0
    }
    /// The lead's strength factor from heating at the current trial, `φ(T)` (1 without
    /// heating).
    fn lead_heating_factor(&self) -> f64 {
        1.0
    }
    /// Length of the element's record (checkpoint): the bearing record, whose length
    /// depends on the parameters (the springs' memory), then the stored input.
    fn record_len(&self) -> usize;
    /// Name of entry `i` of the element's record (`None` past its end).
    fn record_name(&self, i: usize) -> Option<String>;
    /// Index of the record entry called `name`.
    fn record_index(&self, name: &str) -> Option<usize>;
    /// The committed record (checkpoint, parallel transfer).
    fn committed_record(&self) -> Vec<f64>;
    /// The trial record.
    fn trial_record(&self) -> Vec<f64>;
    /// Restarts from a committed record (this element's kind, as
    /// [`BearingElement::committed_record`] wrote it), re-solving forces and tangent at
    /// the committed deformation with the element's own kinematics. On error the element
    /// is unchanged.
    fn restart(&mut self, record: &[f64]) -> Result<(), ElementError>;
    /// A named response of the current trial into `out` (cleared first).
    fn response(&self, r: Response, out: &mut Vec<f64>) -> Result<(), ElementError>;
    /// The axial-load-controlled trial ([`Element::set_trial_axial_load`]): entry `dof`
    /// of `input` is found so that the axial force is `axial_force`. Stand-ins without
    /// an axial force refuse it.
    fn set_trial_axial_load(
        &mut self,
        input: &[f64],
        dof: usize,
        axial_force: f64,
    ) -> Result<AxialTrial, ElementError> {
        let _ = (input, dof);
        Err(ElementError::AxialLoad {
            target: axial_force,
            reason: format!(
                "a {} element has no axial-load-controlled trial",
                self.kind()
            ),
            recoverable: false,
        })
    }
    /// The bearing parameters (`None` for stand-ins without them).
    fn params(&self) -> Option<&Arc<BearingParams>>;
}

fn check_len(
    field: &'static str,
    len: usize,
    expected: usize,
    kind: &'static str,
) -> Result<(), ElementError> {
    if len == expected {
        Ok(())
    } else {
        Err(ElementError::Length {
            field,
            len,
            expected,
            kind,
        })
    }
}

impl<K: Kinematics> BearingElement for Element<K> {
    fn kind(&self) -> &'static str {
        K::KIND
    }
    fn input_len(&self) -> usize {
        K::Input::LEN
    }
    fn force_len(&self) -> usize {
        K::Force::LEN
    }
    fn input_names(&self) -> &'static [&'static str] {
        K::INPUT_NAMES
    }
    fn set_time_increment(&mut self, dt: f64) {
        Element::set_time_increment(self, dt);
    }
    fn set_trial(&mut self, input: &[f64]) -> Result<&StepReport, ElementError> {
        if let Err(e) = check_len("input", input.len(), K::Input::LEN, K::KIND) {
            self.status = Some(e.clone());
            return Err(e);
        }
        if let Some((i, value)) = first_non_finite(input) {
            let e = ElementError::Step(StepError::NonFinite {
                field: K::INPUT_NAMES[i],
                value,
            });
            self.status = Some(e.clone());
            return Err(e);
        }
        match self.set_trial_input(&K::Input::from_values(input)) {
            Ok(step) => Ok(&step.report),
            Err(e) => Err(e.into()),
        }
    }
    fn resisting_force(&self) -> &[f64] {
        self.trial.force.values()
    }
    fn tangent(&self) -> &[f64] {
        self.trial.stiffness.values()
    }
    fn initial_tangent(&self) -> &[f64] {
        self.start.stiffness.values()
    }
    fn commit(&mut self) -> Result<(), ElementError> {
        Element::commit(self)
    }
    fn revert_to_last_commit(&mut self) {
        Element::revert_to_last_commit(self);
    }
    fn revert_to_start(&mut self) {
        Element::revert_to_start(self);
    }
    fn status(&self) -> Option<&ElementError> {
        Element::status(self)
    }
    fn report(&self) -> &StepReport {
        &self.trial.step.report
    }
    fn axial_force(&self) -> f64 {
        K::Geometry::axial_force(&self.trial.step.forces)
    }
    fn lead_temperature_rise(&self) -> f64 {
        self.trial.step.state.lead_temperature_rise()
    }
    fn lead_heating_factor(&self) -> f64 {
        let rise = self.lead_temperature_rise();
        self.params
            .heating()
            .map_or(1.0, |h| h.strength_factor(rise).0)
    }
    fn record_len(&self) -> usize {
        self.state_len() + K::STORED_INPUT_NAMES.len()
    }
    fn record_name(&self, i: usize) -> Option<String> {
        record_name::<K>(self.state_len(), i)
    }
    fn record_index(&self, name: &str) -> Option<usize> {
        record_index::<K>(self.state_len(), name)
    }
    fn committed_record(&self) -> Vec<f64> {
        Self::record_of(&self.committed)
    }
    fn trial_record(&self) -> Vec<f64> {
        Self::record_of(&self.trial)
    }
    fn restart(&mut self, record: &[f64]) -> Result<(), ElementError> {
        let n = self.state_len();
        check_len("record", record.len(), self.record_len(), K::KIND)?;
        let state = State::from_flat(&record[..n])?;
        let input = if !K::STORED_INPUT_NAMES.is_empty() {
            if let Some((i, value)) = first_non_finite(&record[n..]) {
                return Err(StepError::NonFiniteState {
                    field: K::STORED_INPUT_NAMES[i],
                    value,
                }
                .into());
            }
            K::Input::from_values(&record[n..])
        } else {
            K::input_of_state(&state).ok_or(NO_INPUT)?
        };
        let mut next = self.clone();
        next.restart_from(state, &input)?;
        *self = next;
        Ok(())
    }
    fn response(&self, r: Response, out: &mut Vec<f64>) -> Result<(), ElementError> {
        response::write(self, r, out)
    }
    fn set_trial_axial_load(
        &mut self,
        input: &[f64],
        dof: usize,
        axial_force: f64,
    ) -> Result<AxialTrial, ElementError> {
        if let Err(e) = check_len("input", input.len(), K::Input::LEN, K::KIND) {
            self.status = Some(e.clone());
            return Err(e);
        }
        Element::set_trial_axial_load(self, &K::Input::from_values(input), dof, axial_force)
    }
    fn params(&self) -> Option<&Arc<BearingParams>> {
        Some(&self.params)
    }
}
