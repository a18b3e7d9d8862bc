//! The basic-level elements: the bearing itself, driven by its deformations
//! (`(u, w)` in 2-D, `(u_y, u_z, w)` in 3-D), with the basic forces and their tangent.
//! The identity [`Kinematics`] [`Basic`] over the kernel.

use std::marker::PhantomData;
use std::sync::Arc;

use nalgebra::{SMatrix, SVector};

use super::{Element, Kinematics, Values};
use crate::error::{ElementError, StepError};
use crate::kernel::{
    Bearing2d, Bearing3d, Forces2d, Forces3d, Geometry, State, Step, Tangent2d, Tangent3d,
};
use crate::params::BearingParams;

/// The identity kinematics of a bearing of geometry `G`: the host drives the basic
/// deformations and gets the basic forces (2-D `(F, P, M)`; 3-D
/// `(F_y, F_z, P, M_y, M_z)`, `M` the end moment of the spring sets at each plate).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Basic<G>(PhantomData<G>);

impl<G> Basic<G> {
    /// The identity kinematics.
    pub const fn new() -> Self {
        Basic(PhantomData)
    }
}

/// The basic-level 2-D element: inputs `(u, w)`, forces `(F, P, M)`, tangent 3×2.
pub type BasicElement2d = Element<Basic<Bearing2d>>;
/// The basic-level 3-D element: inputs `(u_y, u_z, w)`, forces
/// `(F_y, F_z, P, M_y, M_z)`, tangent 5×3.
pub type BasicElement3d = Element<Basic<Bearing3d>>;

impl Kinematics for Basic<Bearing2d> {
    type Geometry = Bearing2d;
    type Input = SVector<f64, 2>;
    type Local = ();
    type Force = SVector<f64, 3>;
    type Stiffness = SMatrix<f64, 3, 2>;
    const KIND: &'static str = "basic 2-D";
    const INPUT_NAMES: &'static [&'static str] = Bearing2d::INPUT_NAMES;
    const STORED_INPUT_NAMES: &'static [&'static str] = &[];

    fn basic_input(&self, d: &Self::Input, dt: f64) -> ((), <Bearing2d as Geometry>::Input) {
        ((), Bearing2d::input_from(d.as_slice(), dt))
    }
    fn input_of_state<S: AsRef<[f64]>>(state: &State<Bearing2d, S>) -> Option<Self::Input> {
        Some(SVector::from_column_slice(state.deformation()))
    }
    fn force(&self, _: &(), f: &Forces2d) -> Self::Force {
        SVector::from([f.shear, f.axial, f.moment])
    }
    fn force_and_stiffness(
        &self,
        local: &(),
        forces: &Forces2d,
        t: &Tangent2d,
    ) -> (Self::Force, Self::Stiffness) {
        let (k, m) = (&t.k, &t.moment);
        #[rustfmt::skip]
        let k = SMatrix::<f64, 3, 2>::new(
            k[(0, 0)], k[(0, 1)],
            k[(1, 0)], k[(1, 1)],
            m[0], m[1],
        );
        (self.force(local, forces), k)
    }
    fn write_basic_forces(&self, local: &(), forces: &Forces2d, out: &mut Vec<f64>) {
        out.extend_from_slice(self.force(local, forces).values());
    }
    fn write_basic_deformations(&self, input: &Self::Input, _: &(), out: &mut Vec<f64>) {
        out.extend_from_slice(input.values());
    }
    fn write_local_force(&self, _: &(), _: &Forces2d, _: &mut Vec<f64>) -> bool {
        false
    }
}

impl Kinematics for Basic<Bearing3d> {
    type Geometry = Bearing3d;
    type Input = SVector<f64, 3>;
    type Local = ();
    type Force = SVector<f64, 5>;
    type Stiffness = SMatrix<f64, 5, 3>;
    const KIND: &'static str = "basic 3-D";
    const INPUT_NAMES: &'static [&'static str] = Bearing3d::INPUT_NAMES;
    const STORED_INPUT_NAMES: &'static [&'static str] = &[];

    fn basic_input(&self, d: &Self::Input, dt: f64) -> ((), <Bearing3d as Geometry>::Input) {
        ((), Bearing3d::input_from(d.as_slice(), dt))
    }
    fn input_of_state<S: AsRef<[f64]>>(state: &State<Bearing3d, S>) -> Option<Self::Input> {
        Some(SVector::from_column_slice(state.deformation()))
    }
    fn force(&self, _: &(), f: &Forces3d) -> Self::Force {
        SVector::from([f.shear[0], f.shear[1], f.axial, f.moment[0], f.moment[1]])
    }
    fn force_and_stiffness(
        &self,
        local: &(),
        forces: &Forces3d,
        t: &Tangent3d,
    ) -> (Self::Force, Self::Stiffness) {
        let k = SMatrix::<f64, 5, 3>::from_fn(|i, j| {
            if i < 3 {
                t.k[(i, j)]
            } else {
                t.moment[(i - 3, j)]
            }
        });
        (self.force(local, forces), k)
    }
    fn write_basic_forces(&self, local: &(), forces: &Forces3d, out: &mut Vec<f64>) {
        out.extend_from_slice(self.force(local, forces).values());
    }
    fn write_basic_deformations(&self, input: &Self::Input, _: &(), out: &mut Vec<f64>) {
        out.extend_from_slice(input.values());
    }
    fn write_local_force(&self, _: &(), _: &Forces3d, _: &mut Vec<f64>) -> bool {
        false
    }
}

impl<G: Geometry> Element<Basic<G>>
where
    Basic<G>: Kinematics<Geometry = G>,
{
    /// A virgin basic element.
    pub fn new(params: Arc<BearingParams>) -> Result<Self, ElementError> {
        Self::with_kinematics(params, Basic(PhantomData))
    }

    /// An element restarted from a committed record (see [`Element::restarted`]).
    pub fn from_committed(
        params: Arc<BearingParams>,
        state: State<G>,
    ) -> Result<Self, ElementError> {
        let input = <Basic<G> as Kinematics>::Input::from_values(state.deformation());
        Self::restarted(params, Basic(PhantomData), state, &input)
    }

    /// Solves the trial deformation `input` from the committed state over the input's
    /// time increment, which becomes the element's ([`Element::set_time_increment`]; see
    /// [`Element::set_trial_input`]).
    pub fn set_trial_basic(&mut self, input: &G::Input) -> Result<&Step<G>, StepError> {
        self.set_time_increment(G::time_increment(input));
        let d = G::deformation_of(input);
        self.set_trial_input(&<Basic<G> as Kinematics>::Input::from_values(d.as_ref()))
    }

    /// Basic forces of the current trial.
    pub fn forces(&self) -> &G::Forces {
        &self.trial().forces
    }
}
