//! Calls the trait method of a registry [`Function`] by variant, for the tests and benchmarks
//! that iterate [`Function::ALL`] (a caller that knows the function calls the method). Dev-only:
//! it is not part of dynctl's API.
//!
//! Each dispatcher of [`Dispatch`] serves one trait (or the floating-base traits) and returns
//! `None` for the functions of other groups; a caller iterating a group's functions treats
//! `None` as a missing arm ([`group`], [`expect_arm`]).
#![warn(missing_docs)]

use dynctl_runtime::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use dynctl_runtime::registry::Group;
use dynctl_runtime::{BaseRegressorModel, CentroidalModel, DerivativeModel, DynamicsTerms};
use dynctl_runtime::{FloatingBaseRegressorModel, FloatingDerivativeModel, FloatingRegressorModel};
use dynctl_runtime::{FloatingCentroidalModel, FloatingFramesModel, FrameId, Real};
use dynctl_runtime::{FloatingParameterModel, ParameterModel};
use dynctl_runtime::{FramesDynamicsTerms, FramesModel, Function, RegressorModel, RobotModel};

/// The functions of `group`, in [`Function::ALL`] order.
pub fn group(group: Group) -> impl Iterator<Item = Function> {
    Function::ALL
        .into_iter()
        .filter(move |f| f.spec().group == group)
}

/// The functions [`Dispatch::invoke_floating`] serves, in [`Function::ALL`] order: those on a
/// floating base ([`Function::on_floating_base`]) of the floating model's own traits
/// (`FloatingModel`, `FloatingFramesModel`, `FloatingCentroidalModel`; the opt-in groups have
/// their own dispatchers).
pub fn floating_model_functions() -> impl Iterator<Item = Function> {
    let own = [Group::Robot, Group::Frames, Group::Centroidal];
    Function::ALL
        .into_iter()
        .filter(move |f| f.on_floating_base() && own.contains(&f.spec().group))
}

/// The numeric arguments of [`Dispatch::invoke`]: the joint-space vectors of a fixed-base model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arguments<T: Real, const N: usize> {
    /// Joint positions.
    pub q: SVector<T, N>,
    /// Joint velocities.
    pub qd: SVector<T, N>,
    /// Joint accelerations.
    pub qdd: SVector<T, N>,
    /// Joint efforts.
    pub tau: SVector<T, N>,
}

/// What [`Dispatch::invoke`] returns: the trait method's result.
#[derive(Clone, Copy, Debug)]
pub enum Output<T: Real, const N: usize> {
    /// A pose.
    Pose(IsometryMatrix3<T>),
    /// A 6-vector.
    Six(SVector<T, 6>),
    /// An N-vector.
    Vector(SVector<T, N>),
    /// A 6×N matrix.
    Jacobian(SMatrix<T, 6, N>),
    /// A 3-vector (a point).
    Three(SVector<T, 3>),
    /// A 3×N matrix (a point's Jacobian).
    ThreeByN(SMatrix<T, 3, N>),
    /// An N×N matrix.
    Square(SMatrix<T, N, N>),
    /// The fused terms.
    Terms(DynamicsTerms<T, N>),
    /// Two N×N matrices (inverse dynamics derivatives).
    Pair(SMatrix<T, N, N>, SMatrix<T, N, N>),
    /// Three N×N matrices (forward dynamics derivatives).
    Triple(SMatrix<T, N, N>, SMatrix<T, N, N>, SMatrix<T, N, N>),
}

/// A pose in the layout of `Value::Pose`: translation, rotation row-major.
fn pose_vec<T: Real>(p: &IsometryMatrix3<T>) -> Vec<T> {
    let mut v = p.translation.vector.as_slice().to_vec();
    v.extend(p.rotation.matrix().transpose().as_slice());
    v
}

impl<T: Real, const N: usize> Output<T, N> {
    /// The values in the layout of [`Function::blocks`], concatenated.
    pub fn to_vec(&self) -> Vec<T> {
        let pose = pose_vec;
        match self {
            Output::Pose(p) => pose(p),
            Output::Six(v) => v.as_slice().to_vec(),
            Output::Vector(v) => v.as_slice().to_vec(),
            Output::Jacobian(j) => j.as_slice().to_vec(),
            Output::Three(v) => v.as_slice().to_vec(),
            Output::ThreeByN(j) => j.as_slice().to_vec(),
            Output::Square(m) => m.as_slice().to_vec(),
            Output::Terms(t) => {
                let mut v = pose(&t.tip_pose);
                v.extend(t.jacobian.as_slice());
                v.extend(t.jacobian_dot_qdot.as_slice());
                v.extend(t.mass_matrix.as_slice());
                v.extend(t.nonlinear_effects.as_slice());
                v
            }
            Output::Pair(a, b) => [a, b].iter().flat_map(|m| m.iter().copied()).collect(),
            Output::Triple(a, b, c) => [a, b, c].iter().flat_map(|m| m.iter().copied()).collect(),
        }
    }
}

/// What [`Dispatch::invoke_frames`] and [`Dispatch::invoke_floating`] return: one value of
/// size N (one frame's, or the model's), or the terms over all F frames.
#[derive(Clone, Copy, Debug)]
pub enum FramesOutput<T: Real, const N: usize, const F: usize> {
    /// A frame's (or a joint-space function's) result.
    One(Output<T, N>),
    /// [`Function::FramesDynamicsTerms`]'s result (the `frame` argument is not used).
    Terms(FramesDynamicsTerms<T, N, F>),
}

impl<T: Real, const N: usize, const F: usize> FramesOutput<T, N, F> {
    /// The values in the layout of [`Function::blocks`], concatenated (the per-frame fields
    /// frame by frame).
    pub fn to_vec(&self) -> Vec<T> {
        let t = match self {
            FramesOutput::One(one) => return one.to_vec(),
            FramesOutput::Terms(t) => t,
        };
        let poses: Vec<_> = t.poses.iter().map(pose_vec).collect();
        let mut v: Vec<T> = poses.iter().flat_map(|p| p[..3].to_vec()).collect();
        v.extend(poses.iter().flat_map(|p| p[3..].to_vec()));
        v.extend(t.jacobians.iter().flat_map(|j| j.iter().copied()));
        v.extend(t.jacobian_dot_qdots.iter().flat_map(|a| a.iter().copied()));
        v.extend(t.mass_matrix.as_slice());
        v.extend(t.nonlinear_effects.as_slice());
        v
    }
}

/// What [`Dispatch::invoke_regressor`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RegressorOutput<T: Real, const N: usize, const P: usize, const B: usize> {
    /// An N × P regressor.
    Full(SMatrix<T, N, P>),
    /// An N × B base regressor.
    Base(SMatrix<T, N, B>),
}

impl<T: Real, const N: usize, const P: usize, const B: usize> RegressorOutput<T, N, P, B> {
    /// The entries, column-major.
    pub fn to_vec(&self) -> Vec<T> {
        match self {
            RegressorOutput::Full(m) => m.as_slice().to_vec(),
            RegressorOutput::Base(m) => m.as_slice().to_vec(),
        }
    }
}

/// The numeric arguments of [`Dispatch::invoke_floating`]: the configuration (NQ) and the
/// velocity-like vectors (NV) of a free-flying-base model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatingArguments<T: Real, const NQ: usize, const NV: usize> {
    /// Configuration: base position, quaternion `(x, y, z, w)`, joints.
    pub q: SVector<T, NQ>,
    /// Velocity: base twist in the base frame, joints.
    pub v: SVector<T, NV>,
    /// Acceleration.
    pub a: SVector<T, NV>,
    /// Effort (base wrench, joint efforts).
    pub tau: SVector<T, NV>,
}

/// The dispatchers: each calls, on `model`, the method of one trait that the function is, and
/// gives `None` for the functions of other traits.
pub trait Dispatch: Copy {
    /// The [`RobotModel`] method ([`Group::Robot`]).
    fn invoke<T: Real, const N: usize, R: RobotModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>>;

    /// The [`DerivativeModel`] method ([`Group::Derivatives`]).
    fn invoke_derivatives<T: Real, const N: usize, R: DerivativeModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>>;

    /// The [`RegressorModel`] or [`BaseRegressorModel`] method ([`Group::Regressor`],
    /// [`Group::BaseRegressor`]); `x` holds `[q, q̇, q̈, q̇_r, q̈_r]`.
    fn invoke_regressor<T, R, const N: usize, const P: usize, const B: usize>(
        self,
        model: &R,
        x: &[SVector<T, N>; 5],
    ) -> Option<RegressorOutput<T, N, P, B>>
    where
        T: Real,
        R: RegressorModel<N, P> + BaseRegressorModel<N, B>;

    /// The [`ParameterModel`] method ([`Group::Parameters`]) with the inertial parameters
    /// `pi`.
    fn invoke_parameters<T, R, const N: usize, const P: usize>(
        self,
        model: &R,
        x: &Arguments<T, N>,
        pi: &SVector<T, P>,
    ) -> Option<Output<T, N>>
    where
        T: Real,
        R: ParameterModel<N, P>;

    /// The [`FramesModel`] method ([`Group::Frames`]) for `frame`.
    fn invoke_frames<T: Real, const N: usize, const F: usize, R: FramesModel<N, F>>(
        self,
        model: &R,
        frame: FrameId<F>,
        x: &Arguments<T, N>,
    ) -> Option<FramesOutput<T, N, F>>;

    /// The [`CentroidalModel`] method ([`Group::Centroidal`]).
    fn invoke_centroidal<T: Real, const N: usize, R: CentroidalModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>>;

    /// The [`FloatingModel`](dynctl_runtime::FloatingModel), [`FloatingCentroidalModel`] or
    /// (for `frame`) [`FloatingFramesModel`] method (the functions with
    /// [`Function::on_floating_base`]); results of size NV, or the terms over all frames.
    fn invoke_floating<T, R, const NQ: usize, const NV: usize, const F: usize>(
        self,
        model: &R,
        frame: FrameId<F>,
        x: &FloatingArguments<T, NQ, NV>,
    ) -> Option<FramesOutput<T, NV, F>>
    where
        T: Real,
        R: FloatingFramesModel<NQ, NV, F> + FloatingCentroidalModel<NQ, NV>;

    /// The [`FloatingDerivativeModel`] method ([`Group::Derivatives`] on a free-flying base).
    fn invoke_floating_derivatives<T, R, const NQ: usize, const NV: usize>(
        self,
        model: &R,
        x: &FloatingArguments<T, NQ, NV>,
    ) -> Option<Output<T, NV>>
    where
        T: Real,
        R: FloatingDerivativeModel<NQ, NV>;

    /// The [`FloatingRegressorModel`] or [`FloatingBaseRegressorModel`] method
    /// ([`Group::Regressor`], [`Group::BaseRegressor`] on a free-flying base); `x` holds
    /// `[q]` and `[v, a, v_r, a_r]`.
    fn invoke_floating_regressor<
        T,
        R,
        const NQ: usize,
        const NV: usize,
        const P: usize,
        const B: usize,
    >(
        self,
        model: &R,
        x: &(SVector<T, NQ>, [SVector<T, NV>; 4]),
    ) -> Option<RegressorOutput<T, NV, P, B>>
    where
        T: Real,
        R: FloatingRegressorModel<NQ, NV, P> + FloatingBaseRegressorModel<NQ, NV, B>;

    /// The [`FloatingParameterModel`] method ([`Group::Parameters`] on a free-flying base)
    /// with the inertial parameters `pi`.
    fn invoke_floating_parameters<T, R, const NQ: usize, const NV: usize, const P: usize>(
        self,
        model: &R,
        x: &FloatingArguments<T, NQ, NV>,
        pi: &SVector<T, P>,
    ) -> Option<Output<T, NV>>
    where
        T: Real,
        R: FloatingParameterModel<NQ, NV, P>;
}

/// A dispatcher's result for a function the caller expects it to serve: its value, or a
/// panic naming the function (a missing arm of the dispatcher fails the test).
pub fn expect_arm<O>(f: Function, out: Option<O>) -> O {
    out.unwrap_or_else(|| {
        panic!(
            "{}: the dispatcher of its group has no arm for it",
            f.name()
        )
    })
}

/// The arms of each group's dispatcher, written once for both bases (the fixed-base and the
/// floating-base dispatchers expand the same macro, so they stay in step): the result of
/// function `$f` on `$m` at the state `($q, $v, $a, $tau)` (`q̇`, `q̈` on a fixed base), or
/// `None` for a function outside the group. `joint_space!` is the part of [`Group::Robot`]
/// on both bases (a floating model has frames instead of the tip's kinematics, `tip!`).
macro_rules! joint_space {
    ($f:expr, $m:expr, ($q:expr, $v:expr, $a:expr, $tau:expr)) => {
        match $f {
            Function::MassMatrix => Some(Output::Square($m.mass_matrix($q))),
            Function::MassMatrixInverse => Some(Output::Square($m.mass_matrix_inverse($q))),
            Function::CoriolisMatrix => Some(Output::Square($m.coriolis_matrix($q, $v))),
            Function::Coriolis => Some(Output::Vector($m.coriolis($q, $v))),
            Function::Gravity => Some(Output::Vector($m.gravity($q))),
            Function::NonlinearEffects => Some(Output::Vector($m.nonlinear_effects($q, $v))),
            Function::InverseDynamics => Some(Output::Vector($m.inverse_dynamics($q, $v, $a))),
            Function::ForwardDynamics => Some(Output::Vector($m.forward_dynamics($q, $v, $tau))),
            _ => None,
        }
    };
}

/// The single-tip kinematics of [`Group::Robot`] (a fixed base only; see [`joint_space!`]).
macro_rules! tip {
    ($f:expr, $m:expr, ($q:expr, $v:expr)) => {
        match $f {
            Function::ForwardKinematics => Some(Output::Pose($m.forward_kinematics($q))),
            Function::Jacobian => Some(Output::Jacobian($m.jacobian($q))),
            Function::JacobianDotQdot => Some(Output::Six($m.jacobian_dot_qdot($q, $v))),
            Function::DynamicsTerms => Some(Output::Terms($m.dynamics_terms($q, $v))),
            _ => None,
        }
    };
}

/// The arms of [`Group::Frames`] for `$frame` (see [`joint_space!`]).
macro_rules! frames {
    ($f:expr, $m:expr, $frame:expr, ($q:expr, $v:expr)) => {
        match $f {
            Function::FramePose => Some(FramesOutput::One(Output::Pose($m.frame_pose($frame, $q)))),
            Function::FrameJacobian => Some(FramesOutput::One(Output::Jacobian(
                $m.frame_jacobian($frame, $q),
            ))),
            Function::FrameJacobianDotQdot => Some(FramesOutput::One(Output::Six(
                $m.frame_jacobian_dot_qdot($frame, $q, $v),
            ))),
            Function::FramesDynamicsTerms => {
                Some(FramesOutput::Terms($m.frames_dynamics_terms($q, $v)))
            }
            _ => None,
        }
    };
}

/// The arms of [`Group::Centroidal`] (see [`joint_space!`]).
macro_rules! centroidal {
    ($f:expr, $m:expr, ($q:expr, $v:expr)) => {
        match $f {
            Function::CentreOfMass => Some(Output::Three($m.centre_of_mass($q))),
            Function::CentreOfMassJacobian => {
                Some(Output::ThreeByN($m.centre_of_mass_jacobian($q)))
            }
            Function::CentroidalMomentumMatrix => {
                Some(Output::Jacobian($m.centroidal_momentum_matrix($q)))
            }
            Function::CentroidalMomentumBias => {
                Some(Output::Six($m.centroidal_momentum_bias($q, $v)))
            }
            _ => None,
        }
    };
}

/// The arms of [`Group::Derivatives`] (see [`joint_space!`]).
macro_rules! derivatives {
    ($f:expr, $m:expr, ($q:expr, $v:expr, $a:expr, $tau:expr)) => {
        match $f {
            Function::InverseDynamicsDerivatives => {
                let (a, b) = $m.inverse_dynamics_derivatives($q, $v, $a);
                Some(Output::Pair(a, b))
            }
            Function::ForwardDynamicsDerivatives => {
                let (a, b, c) = $m.forward_dynamics_derivatives($q, $v, $tau);
                Some(Output::Triple(a, b, c))
            }
            Function::MassMatrixDot => Some(Output::Square($m.mass_matrix_dot($q, $v))),
            Function::GravityDerivative => Some(Output::Square($m.gravity_derivative($q))),
            _ => None,
        }
    };
}

/// The arms of [`Group::Regressor`] and [`Group::BaseRegressor`], at `q`, `v`, `a` and the
/// reference `v_r`, `a_r` (see [`joint_space!`]).
macro_rules! regressors {
    ($f:expr, $m:expr, ($q:expr, $v:expr, $a:expr, $v_r:expr, $a_r:expr)) => {
        match $f {
            Function::Regressor => Some(RegressorOutput::Full($m.regressor($q, $v, $a))),
            Function::RegressorReference => Some(RegressorOutput::Full(
                $m.regressor_reference($q, $v, $v_r, $a_r),
            )),
            Function::BaseRegressor => Some(RegressorOutput::Base($m.base_regressor($q, $v, $a))),
            Function::BaseRegressorReference => Some(RegressorOutput::Base(
                $m.base_regressor_reference($q, $v, $v_r, $a_r),
            )),
            _ => None,
        }
    };
}

/// The arms of [`Group::Parameters`] with the inertial parameters `$pi` (see
/// [`joint_space!`]).
macro_rules! parameters {
    ($f:expr, $m:expr, ($q:expr, $v:expr, $a:expr), $pi:expr) => {
        match $f {
            Function::MassMatrixWith => Some(Output::Square($m.mass_matrix_with($q, $pi))),
            Function::NonlinearEffectsWith => {
                Some(Output::Vector($m.nonlinear_effects_with($q, $v, $pi)))
            }
            Function::InverseDynamicsWith => {
                Some(Output::Vector($m.inverse_dynamics_with($q, $v, $a, $pi)))
            }
            _ => None,
        }
    };
}

impl Dispatch for Function {
    #[inline(always)]
    fn invoke<T: Real, const N: usize, R: RobotModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>> {
        let (q, v, a, tau) = (&x.q, &x.qd, &x.qdd, &x.tau);
        tip!(self, model, (q, v)).or_else(|| joint_space!(self, model, (q, v, a, tau)))
    }

    #[inline(always)]
    fn invoke_derivatives<T: Real, const N: usize, R: DerivativeModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>> {
        derivatives!(self, model, (&x.q, &x.qd, &x.qdd, &x.tau))
    }

    #[inline(always)]
    fn invoke_regressor<T, R, const N: usize, const P: usize, const B: usize>(
        self,
        model: &R,
        x: &[SVector<T, N>; 5],
    ) -> Option<RegressorOutput<T, N, P, B>>
    where
        T: Real,
        R: RegressorModel<N, P> + BaseRegressorModel<N, B>,
    {
        let [q, qd, qdd, qd_r, qdd_r] = x;
        regressors!(self, model, (q, qd, qdd, qd_r, qdd_r))
    }

    #[inline(always)]
    fn invoke_parameters<T, R, const N: usize, const P: usize>(
        self,
        model: &R,
        x: &Arguments<T, N>,
        pi: &SVector<T, P>,
    ) -> Option<Output<T, N>>
    where
        T: Real,
        R: ParameterModel<N, P>,
    {
        parameters!(self, model, (&x.q, &x.qd, &x.qdd), pi)
    }

    #[inline(always)]
    fn invoke_frames<T: Real, const N: usize, const F: usize, R: FramesModel<N, F>>(
        self,
        model: &R,
        frame: FrameId<F>,
        x: &Arguments<T, N>,
    ) -> Option<FramesOutput<T, N, F>> {
        frames!(self, model, frame, (&x.q, &x.qd))
    }

    #[inline(always)]
    fn invoke_centroidal<T: Real, const N: usize, R: CentroidalModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>> {
        centroidal!(self, model, (&x.q, &x.qd))
    }

    #[inline(always)]
    fn invoke_floating<T, R, const NQ: usize, const NV: usize, const F: usize>(
        self,
        model: &R,
        frame: FrameId<F>,
        x: &FloatingArguments<T, NQ, NV>,
    ) -> Option<FramesOutput<T, NV, F>>
    where
        T: Real,
        R: FloatingFramesModel<NQ, NV, F> + FloatingCentroidalModel<NQ, NV>,
    {
        let (q, v, a, tau) = (&x.q, &x.v, &x.a, &x.tau);
        let one = || {
            joint_space!(self, model, (q, v, a, tau)).or_else(|| centroidal!(self, model, (q, v)))
        };
        frames!(self, model, frame, (q, v)).or_else(|| one().map(FramesOutput::One))
    }

    #[inline(always)]
    fn invoke_floating_derivatives<T, R, const NQ: usize, const NV: usize>(
        self,
        model: &R,
        x: &FloatingArguments<T, NQ, NV>,
    ) -> Option<Output<T, NV>>
    where
        T: Real,
        R: FloatingDerivativeModel<NQ, NV>,
    {
        derivatives!(self, model, (&x.q, &x.v, &x.a, &x.tau))
    }

    #[inline(always)]
    fn invoke_floating_regressor<
        T,
        R,
        const NQ: usize,
        const NV: usize,
        const P: usize,
        const B: usize,
    >(
        self,
        model: &R,
        x: &(SVector<T, NQ>, [SVector<T, NV>; 4]),
    ) -> Option<RegressorOutput<T, NV, P, B>>
    where
        T: Real,
        R: FloatingRegressorModel<NQ, NV, P> + FloatingBaseRegressorModel<NQ, NV, B>,
    {
        let (q, [v, a, v_r, a_r]) = x;
        regressors!(self, model, (q, v, a, v_r, a_r))
    }

    #[inline(always)]
    fn invoke_floating_parameters<T, R, const NQ: usize, const NV: usize, const P: usize>(
        self,
        model: &R,
        x: &FloatingArguments<T, NQ, NV>,
        pi: &SVector<T, P>,
    ) -> Option<Output<T, NV>>
    where
        T: Real,
        R: FloatingParameterModel<NQ, NV, P>,
    {
        parameters!(self, model, (&x.q, &x.v, &x.a), pi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynctl_runtime::model::{body_inertia, rpy_matrix};
    use dynctl_runtime::registry::{Context, Dims, InputKind, Inputs};
    use dynctl_runtime::{Dynamic, GenericFloatingModel, GenericModel, Model, Root};
    use dynctl_test_rng::Rng;

    /// The planar 2R arm with its tip as a frame, and the tip's index.
    fn arm() -> (Model, usize) {
        let model = dynctl_runtime::model::examples::planar_2r();
        let tip = model.default_tip();
        (model, tip)
    }

    fn vector<const N: usize>(rng: &mut Rng) -> SVector<f64, N> {
        SVector::from_fn(|_, _| rng.normal())
    }

    /// The registry's composition of `f` at `x` by its first method, blocks concatenated.
    fn evaluated(f: Function, cx: &Context<'_>, dims: &Dims, x: &Inputs<'_, f64>) -> Vec<f64> {
        let mut blocks: Vec<Vec<f64>> = f.blocks(dims).iter().map(|b| vec![0.0; b.len()]).collect();
        let mut slices: Vec<&mut [f64]> = blocks.iter_mut().map(|b| b.as_mut_slice()).collect();
        f.evaluate::<f64, Dynamic>(f.spec().methods[0], cx, x, &mut slices);
        blocks.concat()
    }

    fn assert_close(f: Function, got: &[f64], want: &[f64]) {
        assert_eq!(got.len(), want.len(), "{}", f.name());
        let err = got
            .iter()
            .zip(want)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
        assert!(err < 1e-12, "{}: {err:e}", f.name());
    }

    /// Each dispatcher serves exactly its group and calls the method the registry's
    /// composition is.
    #[test]
    fn each_group_is_dispatched_to_its_method() {
        let (model, tip) = arm();
        let name = model.frames[tip].name.clone();
        let generic = GenericModel::<2>::new(model.clone(), None).unwrap();
        let base = generic.clone().with_base_parameters::<6>();
        let base = base.expect("the planar 2R arm has 6 base parameters");
        let frames = generic.clone().with_frames([name.as_str()]).unwrap();
        let mut rng = Rng::new(1);
        let x: Arguments<f64, 2> = Arguments {
            q: vector(&mut rng),
            qd: vector(&mut rng),
            qdd: vector(&mut rng),
            tau: vector(&mut rng),
        };
        let r = [x.q, x.qd, x.qdd, vector(&mut rng), vector(&mut rng)];
        let pi = vector::<20>(&mut rng);
        let kinds = [InputKind::Q, InputKind::Qd, InputKind::Qdd, InputKind::Tau];
        let vectors = [
            x.q.as_slice(),
            x.qd.as_slice(),
            x.qdd.as_slice(),
            x.tau.as_slice(),
        ];
        let with_pi = [kinds.as_slice(), &[InputKind::Params]].concat();
        let vectors_with_pi = [vectors.as_slice(), &[pi.as_slice()]].concat();
        let reference = [
            InputKind::Q,
            InputKind::Qd,
            InputKind::Qdd,
            InputKind::QdR,
            InputKind::QddR,
        ];
        let frame = FrameId::<1>::new(0).unwrap();
        for f in Function::ALL {
            let group = f.spec().group;
            let outs = [
                f.invoke(&generic, &x).map(|o| o.to_vec()),
                f.invoke_derivatives(&generic, &x).map(|o| o.to_vec()),
                f.invoke_regressor::<f64, _, 2, 20, 6>(&base, &r)
                    .map(|o| o.to_vec()),
                f.invoke_frames(&frames, frame, &x).map(|o| o.to_vec()),
                f.invoke_centroidal(&generic, &x).map(|o| o.to_vec()),
                f.invoke_parameters(&generic, &x, &pi).map(|o| o.to_vec()),
            ];
            let served: Vec<usize> = (0..outs.len()).filter(|&k| outs[k].is_some()).collect();
            let expected: &[usize] = match group {
                Group::Robot => &[0],
                Group::Derivatives => &[1],
                Group::Regressor | Group::BaseRegressor => &[2],
                Group::Frames => &[3],
                Group::Centroidal => &[4],
                Group::Parameters => &[5],
            };
            assert_eq!(served, expected, "{}", f.name());
            let Some(got) = outs.into_iter().flatten().next() else {
                continue;
            };
            let tips = [tip];
            let cx = Context {
                base: base.base().independent(),
                frames: &tips,
                ..Context::new(&model, tip)
            };
            let dims = Dims::of(&model).with_base(6).with_frames(1);
            let x = match group {
                Group::Regressor | Group::BaseRegressor => {
                    let v: Vec<&[f64]> = r.iter().map(|v| v.as_slice()).collect();
                    Inputs::new(&reference, &v)
                }
                Group::Parameters => Inputs::new(&with_pi, &vectors_with_pi),
                _ => Inputs::new(&kinds, &vectors),
            };
            assert_close(f, &got, &evaluated(f, &cx, &dims, &x));
        }
    }

    /// [`Dispatch::invoke_floating`] serves exactly the functions on a floating base, each as
    /// the registry evaluates it.
    #[test]
    fn invoke_floating_dispatches_every_floating_method_as_the_registry_evaluates_it() {
        let (mut model, tip) = arm();
        model.root = Root::FreeFlyer {
            inertia: body_inertia(
                2.0,
                [0.1, 0.0, 0.2],
                rpy_matrix([0.0; 3]),
                [0.3, 0.2, 0.1, 0.0, 0.0, 0.0],
            ),
        };
        let name = model.frames[tip].name.clone();
        let generic = GenericFloatingModel::<9, 8>::new(model.clone()).unwrap();
        let robot = generic.clone().with_frames([name.as_str()]).unwrap();
        let base = generic.with_base_parameters::<FLOATING_ARM_BASE>().unwrap();
        let mut rng = Rng::new(1509);
        let mut q = vector::<9>(&mut rng);
        let quaternion = q.fixed_rows::<4>(3).normalize();
        q.fixed_rows_mut::<4>(3).copy_from(&quaternion);
        let x: FloatingArguments<f64, 9, 8> = FloatingArguments {
            q,
            v: vector(&mut rng),
            a: vector(&mut rng),
            tau: vector(&mut rng),
        };
        let frame = FrameId::<1>::new(0).unwrap();
        let tips = [tip];
        let cx = Context {
            frames: &tips,
            ..Context::new(&model, tip)
        };
        let dims = Dims::of(&model).with_frames(1);
        let kinds = [InputKind::Q, InputKind::Qd, InputKind::Qdd, InputKind::Tau];
        let vectors = [
            x.q.as_slice(),
            x.v.as_slice(),
            x.a.as_slice(),
            x.tau.as_slice(),
        ];
        let pi = vector::<30>(&mut rng);
        let with_pi = [kinds.as_slice(), &[InputKind::Params]].concat();
        let vectors_with_pi = [vectors.as_slice(), &[pi.as_slice()]].concat();
        let r = (x.q, [x.v, x.a, vector(&mut rng), vector(&mut rng)]);
        let reference = [
            InputKind::Q,
            InputKind::Qd,
            InputKind::Qdd,
            InputKind::QdR,
            InputKind::QddR,
        ];
        let r_vectors = [
            r.0.as_slice(),
            r.1[0].as_slice(),
            r.1[1].as_slice(),
            r.1[2].as_slice(),
            r.1[3].as_slice(),
        ];
        let cx_base = Context {
            base: base.base().independent(),
            ..cx
        };
        let dims_base = dims.with_base(FLOATING_ARM_BASE);
        for f in Function::ALL {
            let outs = [
                f.invoke_floating(&robot, frame, &x).map(|o| o.to_vec()),
                f.invoke_floating_regressor::<f64, _, 9, 8, 30, FLOATING_ARM_BASE>(&base, &r)
                    .map(|o| o.to_vec()),
                f.invoke_floating_derivatives(robot.generic(), &x)
                    .map(|o| o.to_vec()),
                f.invoke_floating_parameters(robot.generic(), &x, &pi)
                    .map(|o| o.to_vec()),
            ];
            let served: Vec<usize> = (0..outs.len()).filter(|&k| outs[k].is_some()).collect();
            let expected: &[usize] = match f.spec().group {
                _ if !f.on_floating_base() => &[],
                Group::Robot | Group::Frames | Group::Centroidal => &[0],
                Group::Regressor | Group::BaseRegressor => &[1],
                Group::Derivatives => &[2],
                Group::Parameters => &[3],
            };
            assert_eq!(served, expected, "{}", f.name());
            let Some(got) = outs.into_iter().flatten().next() else {
                continue;
            };
            let want = match served[0] {
                1 => evaluated(
                    f,
                    &cx_base,
                    &dims_base,
                    &Inputs::new(&reference, &r_vectors),
                ),
                3 => evaluated(f, &cx, &dims, &Inputs::new(&with_pi, &vectors_with_pi)),
                _ => evaluated(f, &cx, &dims, &Inputs::new(&kinds, &vectors)),
            };
            assert_close(f, &got, &want);
        }
    }

    /// The base parameters of the planar arm on a free flyer (the base body's 10, 7 per joint).
    const FLOATING_ARM_BASE: usize = 24;
}
