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

pub mod basic;
pub mod frame2d;
pub mod frame3d;
mod response;

use std::fmt::Debug;
use std::sync::Arc;

use nalgebra::SMatrix;

use crate::error::{ElementError, StepError, first_non_finite};
use crate::kernel::{self, Geometry, State, Step, StepReport, TangentKind};
use crate::params::BearingParams;
use crate::solve::NewtonOptions;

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
    /// Whether the element's committed record carries the input after the bearing
    /// record (two-node elements: the nodal displacements are not bearing history but
    /// fix the end rotations and the chord of the force vector).
    const RECORD_HAS_INPUT: bool;
    /// Names of the element's record (the bearing record, then the input if stored).
    const RECORD_NAMES: &'static [&'static str];

    /// The basic input of a host input, with what the force needs of it.
    fn basic_input(
        &self,
        input: &Self::Input,
    ) -> (Self::Local, <Self::Geometry as Geometry>::Input);
    /// The host input that reproduces a bearing record, where the record determines it
    /// (basic elements); `None` for two-node elements, whose records store it.
    fn input_of_state(state: &State<Self::Geometry>) -> Option<Self::Input>;
    /// The force vector of a solved step.
    fn force(&self, local: &Self::Local, step: &Step<Self::Geometry>) -> Self::Force;
    /// The force vector and its exact derivative, given the basic tangent.
    fn force_and_stiffness(
        &self,
        local: &Self::Local,
        step: &Step<Self::Geometry>,
        tangent: &<Self::Geometry as Geometry>::Tangent,
    ) -> (Self::Force, Self::Stiffness);
    /// Basic forces of the element (OpenSees `basicForce`).
    fn write_basic_forces(
        &self,
        local: &Self::Local,
        step: &Step<Self::Geometry>,
        out: &mut Vec<f64>,
    );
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
        step: &Step<Self::Geometry>,
        out: &mut Vec<f64>,
    ) -> bool;
}

/// One state determination at element level: the basic step, the host input it was
/// solved for, and the host force vector with (if requested) its derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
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

/// The stateless element pipeline: host input → basic input → kernel from `state0` →
/// host force and tangent. `TangentKind::Elastic` gives the initial stiffness (virgin
/// bearing, zero input). Used by [`Element`] and by the C kernel.
pub fn integrate_element<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
    state0: &State<K::Geometry>,
    input: &K::Input,
    kind: TangentKind,
    opts: &NewtonOptions,
) -> Result<ElementStep<K>, StepError> {
    if kind == TangentKind::Consistent {
        let s = solve_consistent(kin, p, state0, input, opts)?;
        return Ok(ElementStep {
            step: s.step,
            input: s.input,
            local: s.local,
            force: s.force,
            stiffness: Some(s.stiffness),
        });
    }
    let (local, basic) = kin.basic_input(input);
    let step = kernel::integrate_with(p, state0, &basic, TangentKind::None, opts)?;
    let stiffness = match kind {
        TangentKind::Elastic => Some(initial_stiffness(kin, p)?),
        _ => None,
    };
    Ok(ElementStep {
        force: kin.force(&local, &step),
        step,
        input: *input,
        local,
        stiffness,
    })
}

/// The state determination of every element trial: host input, kernel with the
/// consistent tangent, host force and stiffness.
fn solve_consistent<K: Kinematics>(
    kin: &K,
    p: &BearingParams,
    state0: &State<K::Geometry>,
    input: &K::Input,
    opts: &NewtonOptions,
) -> Result<Snapshot<K>, StepError> {
    let (local, basic) = kin.basic_input(input);
    let step = kernel::integrate_with(p, state0, &basic, TangentKind::Consistent, opts)?;
    Snapshot::of(kin, step, *input, local)
}

/// The virgin element: the kernel's virgin step at zero input.
fn virgin<K: Kinematics>(kin: &K, p: &BearingParams) -> Result<Snapshot<K>, StepError> {
    let step = kernel::initial_step::<K::Geometry>(p)?;
    let input = K::Input::zeros();
    let (local, _) = kin.basic_input(&input);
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
#[derive(Debug, Clone, Copy, PartialEq)]
struct Snapshot<K: Kinematics> {
    step: Step<K::Geometry>,
    tangent: <K::Geometry as Geometry>::Tangent,
    input: K::Input,
    local: K::Local,
    force: K::Force,
    stiffness: K::Stiffness,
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
        let (force, stiffness) = kin.force_and_stiffness(&local, &step, &tangent);
        Ok(Snapshot {
            step,
            tangent,
            input,
            local,
            force,
            stiffness,
        })
    }
}

const NO_INPUT: StepError = StepError::InvalidState("internal: a record without its input");

/// `a` then `b` as one array of names (for the element records' name tables).
pub(crate) const fn concat<const N: usize>(
    a: &[&'static str],
    b: &[&'static str],
) -> [&'static str; N] {
    assert!(a.len() + b.len() == N, "concat: wrong length");
    let mut out = [""; N];
    let mut i = 0;
    while i < a.len() {
        out[i] = a[i];
        i += 1;
    }
    let mut j = 0;
    while j < b.len() {
        out[i + j] = b[j];
        j += 1;
    }
    out
}

const NO_TANGENT: StepError = StepError::InvalidState("internal: an element step without tangent");

/// The stateful element over kinematics `K`: the committed and the trial snapshot, the
/// virgin one for `revert_to_start`, and the sticky status of the last trial.
#[derive(Debug, Clone)]
pub struct Element<K: Kinematics> {
    params: Arc<BearingParams>,
    options: NewtonOptions,
    kin: K,
    start: Snapshot<K>,
    committed: Snapshot<K>,
    trial: Snapshot<K>,
    status: Option<ElementError>,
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
            start,
            committed: start,
            trial: start,
            status: None,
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
        let (local, basic) = self.kin.basic_input(input);
        if !same_deformation::<K::Geometry>(&basic, &state) {
            return Err(ElementError::Record(format!(
                "its deformation {:?} is not that of its input {:?}",
                state.deformation(),
                input.values()
            )));
        }
        let basic = <K::Geometry as Geometry>::input_of(&state);
        let step = kernel::integrate_with(
            &self.params,
            &state,
            &basic,
            TangentKind::Consistent,
            &self.options,
        )?;
        // Keep the record exactly as given (the zero-increment re-solve may polish it).
        let step = Step { state, ..step };
        self.committed = Snapshot::of(&self.kin, step, *input, local)?;
        self.trial = self.committed;
        self.status = None;
        Ok(())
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
        let solved = solve_consistent(
            &self.kin,
            &self.params,
            &self.committed.step.state,
            input,
            &self.options,
        );
        match solved {
            Ok(s) => {
                self.trial = s;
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
        self.committed = self.trial;
        Ok(())
    }

    /// Discards the trial: forces, tangent and state are again exactly those of the last
    /// commit.
    pub fn revert_to_last_commit(&mut self) {
        self.trial = self.committed;
        self.status = None;
    }

    /// Back to the virgin state.
    pub fn revert_to_start(&mut self) {
        self.committed = self.start;
        self.trial = self.start;
        self.status = None;
    }

    /// The element record of a snapshot: the bearing record, then the input if the
    /// kinematics stores it.
    fn record_of(s: &Snapshot<K>) -> Vec<f64> {
        let mut v = s.step.state.as_flat().to_vec();
        if K::RECORD_HAS_INPUT {
            v.extend_from_slice(s.input.values());
        }
        v
    }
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
    /// Names of the element's record (checkpoint).
    fn record_names(&self) -> &'static [&'static str];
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
        self.trial.step.state.axial_force()
    }
    fn record_names(&self) -> &'static [&'static str] {
        K::RECORD_NAMES
    }
    fn committed_record(&self) -> Vec<f64> {
        Self::record_of(&self.committed)
    }
    fn trial_record(&self) -> Vec<f64> {
        Self::record_of(&self.trial)
    }
    fn restart(&mut self, record: &[f64]) -> Result<(), ElementError> {
        let n = <K::Geometry as Geometry>::STATE_LEN;
        check_len("record", record.len(), K::RECORD_NAMES.len(), K::KIND)?;
        let state = State::from_flat(&record[..n])?;
        let input = if K::RECORD_HAS_INPUT {
            if let Some((i, value)) = first_non_finite(&record[n..]) {
                return Err(StepError::NonFiniteState {
                    field: K::RECORD_NAMES[n + i],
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
    fn params(&self) -> Option<&Arc<BearingParams>> {
        Some(&self.params)
    }
}
