//! `LeadRubberElement`: the stateful basic-level element (trial / commit / revert), a thin
//! layer over [`crate::kernel::integrate`]. It owns two state records, as an FE host
//! would: the committed one and the current trial.

use std::sync::Arc;

use crate::error::StepError;
use crate::kernel::{self, Forces, Input, State, Step, Tangent, TangentKind};
use crate::local_newton::NewtonOptions;
use crate::params::BearingParams;

/// One bearing at the basic level: inputs `(u, w)`, outputs `(F, P, M)` and the
/// consistent 2×2 tangent.
#[derive(Debug, Clone)]
pub struct LeadRubberElement {
    params: Arc<BearingParams>,
    options: NewtonOptions,
    /// The committed step: its state is the committed record, its forces and tangent are
    /// what the trial had when it was committed (restored as they were by a revert).
    committed: Step,
    /// The virgin step (for `revert_to_start`).
    start: Step,
    /// The last successful trial.
    trial: Step,
    /// Error of the last `set_trial`, cleared by a successful trial or a revert.
    status: Option<StepError>,
}

impl LeadRubberElement {
    /// A virgin element.
    pub fn new(params: Arc<BearingParams>) -> Self {
        let start = Self::virgin_step(&params);
        LeadRubberElement {
            params,
            options: NewtonOptions::default(),
            committed: start,
            start,
            trial: start,
            status: None,
        }
    }

    /// The virgin state solved exactly: every unknown zero, the initial tangent.
    fn virgin_step(params: &BearingParams) -> Step {
        Step {
            state: State::virgin(params),
            forces: Forces {
                shear: 0.0,
                axial: 0.0,
                moment: 0.0,
            },
            tangent: Some(*params.initial_tangent()),
            report: kernel::StepReport {
                iterations: 0,
                substeps: 1,
                residual: 0.0,
                regime: kernel::Regime {
                    yielded_springs: 0,
                    lead_branch: 0,
                    u_sign: 0,
                    increment_sign: 0,
                },
                past_critical: false,
            },
        }
    }

    /// Restarts from a committed state record (checkpoint). Forces and tangent are
    /// re-solved at the committed deformation (zero increment, so the Bouc–Wen branch is
    /// neutral, `sgn(z·0) = 0`); every later trial is bit-identical to an uninterrupted
    /// run because trials depend only on the committed record.
    pub fn from_committed(params: Arc<BearingParams>, committed: State) -> Result<Self, StepError> {
        committed.check()?;
        let options = NewtonOptions::default();
        let step = Self::solve(&params, &options, &committed, committed.u, committed.w)?;
        // Keep the record exactly as given (the zero-increment re-solve may polish it).
        let step = Step {
            state: committed,
            ..step
        };
        Ok(LeadRubberElement {
            start: Self::virgin_step(&params),
            params,
            options,
            committed: step,
            trial: step,
            status: None,
        })
    }

    fn solve(
        params: &BearingParams,
        options: &NewtonOptions,
        committed: &State,
        u: f64,
        w: f64,
    ) -> Result<Step, StepError> {
        kernel::integrate_with(
            params,
            committed,
            &Input { u, w },
            TangentKind::Consistent,
            options,
        )
    }

    /// Replaces the local solver options (tolerances, sub-steps).
    pub fn set_options(&mut self, options: NewtonOptions) {
        self.options = options;
    }

    /// The parameters.
    pub fn params(&self) -> &Arc<BearingParams> {
        &self.params
    }

    /// Solves the trial deformation `(u, w)` from the committed state. On error the
    /// previous trial and the committed state are kept and the error is also stored as
    /// the sticky [`LeadRubberElement::status`].
    pub fn set_trial(&mut self, u: f64, w: f64) -> Result<&Step, StepError> {
        match Self::solve(&self.params, &self.options, &self.committed.state, u, w) {
            Ok(step) => {
                self.trial = step;
                self.status = None;
                Ok(&self.trial)
            }
            Err(e) => {
                self.status = Some(e);
                Err(e)
            }
        }
    }

    /// The current trial (forces, tangent, state, report).
    pub fn trial(&self) -> &Step {
        &self.trial
    }

    /// Basic forces of the current trial.
    pub fn forces(&self) -> &Forces {
        &self.trial.forces
    }

    /// Consistent tangent of the current trial.
    pub fn tangent(&self) -> &Tangent {
        self.trial
            .tangent
            .as_ref()
            .expect("trials are always solved with a consistent tangent")
    }

    /// The initial (elastic) tangent.
    pub fn initial_tangent(&self) -> &Tangent {
        self.params.initial_tangent()
    }

    /// Error of the last trial, if it failed (cleared by success or revert).
    pub fn status(&self) -> Option<StepError> {
        self.status
    }

    /// Accepts the current trial as the new committed state.
    pub fn commit(&mut self) {
        self.committed = self.trial;
        self.status = None;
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

    /// The committed state (the checkpoint record).
    pub fn committed(&self) -> &State {
        &self.committed.state
    }
}
