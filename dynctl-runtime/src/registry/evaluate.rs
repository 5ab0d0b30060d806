//! [`Function::evaluate`]: each function's one composition of the runtime's algorithms,
//! generic over the scalar and the storage; its arguments read by kind ([`Inputs`]).

use super::InputKind::{Params, Qd, QdR, Qdd, QddR, Tau, Q};
use super::{Context, Function, Inputs, Method};
use crate::algorithms::{self, Parameters};
use crate::spatial::Pose;
use crate::{Real, Storage};

impl Function {
    /// Evaluates the function by `method` (one of its [`Spec::methods`](super::Spec::methods)):
    /// `x` holds its argument vectors (those of its [`Spec::inputs`](super::Spec::inputs),
    /// each of its [`InputKind::len`](super::InputKind::len)), `out` its
    /// [`blocks`](Self::blocks), each slice of the block's length.
    ///
    /// This is the one composition of the runtime's algorithms behind the function:
    /// [`GenericModel`](crate::GenericModel) runs it on numbers and `dynctl-codegen` traces it.
    #[inline]
    pub fn evaluate<T: Real, S: Storage>(
        self,
        method: Method,
        cx: &Context<'_>,
        x: &Inputs<'_, T>,
        out: &mut [&mut [T]],
    ) {
        let (model, tip) = (cx.model, cx.tip);
        let n = model.nv();
        let g = model.gravity.map(T::from_f64);
        let zero = S::filled(n, T::zero());
        let zero = zero.as_ref();
        let rnea = |qd: &[T], qdd: &[T], g: [T; 3], tau: &mut [T]| {
            algorithms::rnea::<T, S>(model, &x[Q], qd, qdd, g, tau)
        };
        match self {
            Function::ForwardKinematics | Function::FramePose => {
                pose_out(&algorithms::frame_placement(model, tip, &x[Q]), out)
            }
            Function::Jacobian | Function::FrameJacobian => {
                algorithms::frame_jacobian::<T, S>(model, tip, &x[Q], out[0])
            }
            Function::JacobianDotQdot | Function::FrameJacobianDotQdot => out[0].copy_from_slice(
                &algorithms::frame_jacobian_dot_qdot::<T, S>(model, tip, &x[Q], &x[Qd]),
            ),
            Function::MassMatrix => algorithms::crba::<T, S>(model, &x[Q], out[0]),
            Function::MassMatrixInverse => match method {
                Method::Aba => algorithms::mass_matrix_inverse_aba::<T, S>(model, &x[Q], out[0]),
                _ => algorithms::mass_matrix_inverse::<T, S>(model, &x[Q], out[0]),
            },
            Function::CoriolisMatrix => {
                algorithms::coriolis_matrix::<T, S>(model, &x[Q], &x[Qd], out[0])
            }
            Function::Coriolis => rnea(&x[Qd], zero, [T::zero(); 3], out[0]),
            Function::Gravity => rnea(zero, zero, g, out[0]),
            Function::NonlinearEffects => rnea(&x[Qd], zero, g, out[0]),
            Function::InverseDynamics => rnea(&x[Qd], &x[Qdd], g, out[0]),
            Function::ForwardDynamics => match method {
                Method::CrbaLtdl => algorithms::forward_dynamics_ltdl::<T, S>(
                    model, &x[Q], &x[Qd], &x[Tau], g, out[0],
                ),
                _ => algorithms::aba::<T, S>(model, &x[Q], &x[Qd], &x[Tau], g, out[0]),
            },
            Function::FramesDynamicsTerms => frames_dynamics_terms::<T, S>(cx, x, out),
            Function::DynamicsTerms => {
                let (pose, rest) = out.split_at_mut(2);
                Function::ForwardKinematics.evaluate::<T, S>(Method::Direct, cx, x, pose);
                Function::Jacobian.evaluate::<T, S>(Method::Direct, cx, x, &mut rest[..1]);
                Function::JacobianDotQdot.evaluate::<T, S>(Method::Direct, cx, x, &mut rest[1..2]);
                Function::MassMatrix.evaluate::<T, S>(Method::Direct, cx, x, &mut rest[2..3]);
                Function::NonlinearEffects.evaluate::<T, S>(Method::Direct, cx, x, &mut rest[3..]);
            }
            Function::Regressor
            | Function::BaseRegressor
            | Function::RegressorReference
            | Function::BaseRegressorReference
            | Function::MassMatrixWith
            | Function::NonlinearEffectsWith
            | Function::InverseDynamicsWith => self.evaluate_parameters::<T, S>(cx, x, out),
            Function::InverseDynamicsDerivatives
            | Function::ForwardDynamicsDerivatives
            | Function::MassMatrixDot
            | Function::GravityDerivative => self.evaluate_derivatives::<T, S>(method, cx, x, out),
            Function::CentreOfMass => {
                out[0].copy_from_slice(&algorithms::centre_of_mass::<T, S>(model, &x[Q]))
            }
            Function::CentreOfMassJacobian => {
                algorithms::centre_of_mass_jacobian::<T, S>(model, &x[Q], out[0])
            }
            Function::CentroidalMomentumMatrix => {
                algorithms::centroidal_momentum_matrix::<T, S>(model, &x[Q], out[0])
            }
            Function::CentroidalMomentumBias => out[0].copy_from_slice(
                &algorithms::centroidal_momentum_bias::<T, S>(model, &x[Q], &x[Qd]),
            ),
        }
    }

    /// [`evaluate`](Self::evaluate)'s arms of the regressor and run-time-parameter groups
    /// (other functions write nothing: `evaluate` sends only these here).
    #[inline]
    fn evaluate_parameters<T: Real, S: Storage>(
        self,
        cx: &Context<'_>,
        x: &Inputs<'_, T>,
        out: &mut [&mut [T]],
    ) {
        let model = cx.model;
        let g = model.gravity.map(T::from_f64);
        let zero = S::filled(model.nv(), T::zero());
        let zero = zero.as_ref();
        match self {
            Function::Regressor | Function::BaseRegressor => {
                let columns = self.columns(cx);
                algorithms::joint_torque_regressor::<T, S>(
                    model, &x[Q], &x[Qd], &x[Qdd], g, columns, out[0],
                )
            }
            Function::MassMatrixWith => {
                algorithms::crba_with::<T, S>(model, &Parameters(&x[Params]), &x[Q], out[0])
            }
            Function::NonlinearEffectsWith => {
                let pi = Parameters(&x[Params]);
                algorithms::rnea_with::<T, S>(model, &pi, &x[Q], &x[Qd], zero, g, out[0])
            }
            Function::InverseDynamicsWith => {
                let pi = Parameters(&x[Params]);
                algorithms::rnea_with::<T, S>(model, &pi, &x[Q], &x[Qd], &x[Qdd], g, out[0])
            }
            Function::RegressorReference | Function::BaseRegressorReference => {
                let columns = self.columns(cx);
                let x = [&x[Q], &x[Qd], &x[QdR], &x[QddR]];
                algorithms::reference_regressor::<T, S>(model, x, g, columns, out[0])
            }
            _ => {}
        }
    }

    /// [`evaluate`](Self::evaluate)'s arms of the derivative group, by `method` (other
    /// functions write nothing: `evaluate` sends only these here).
    #[inline]
    fn evaluate_derivatives<T: Real, S: Storage>(
        self,
        method: Method,
        cx: &Context<'_>,
        x: &Inputs<'_, T>,
        out: &mut [&mut [T]],
    ) {
        let (model, n) = (cx.model, cx.model.nv());
        let g = model.gravity.map(T::from_f64);
        match self {
            Function::InverseDynamicsDerivatives => {
                let [dq, dqd] = out else { return };
                let dtau = inverse_dynamics_derivatives::<T, S>(method);
                dtau(model, [&x[Q], &x[Qd], &x[Qdd]], g, dq, dqd)
            }
            Function::ForwardDynamicsDerivatives => {
                let [dq, dqd, minv] = out else { return };
                let (x, out) = (
                    [&x[Q], &x[Qd], &x[Tau]],
                    [&mut **dq, &mut **dqd, &mut **minv],
                );
                match method {
                    Method::Aba => {
                        algorithms::forward_dynamics_derivatives_aba::<T, S>(model, x, g, out)
                    }
                    _ => {
                        let how = forward_dynamics_route::<T, S>(method);
                        algorithms::forward_dynamics_derivatives::<T, S>(model, x, g, out, how)
                    }
                }
            }
            Function::MassMatrixDot => match method {
                Method::Dual => algorithms::mass_matrix_dot::<T, S>(model, &x[Q], &x[Qd], out[0]),
                // Ṁ = C + Cᵀ
                _ => {
                    algorithms::coriolis_matrix::<T, S>(model, &x[Q], &x[Qd], out[0]);
                    add_transpose(n, out[0]);
                }
            },
            Function::GravityDerivative => match method {
                Method::Analytical => {
                    algorithms::gravity_derivative_analytical::<T, S>(model, &x[Q], g, out[0])
                }
                _ => algorithms::gravity_derivative::<T, S>(model, &x[Q], g, out[0]),
            },
            _ => {}
        }
    }

    /// The regressor columns a function writes: all, or the base ones.
    fn columns<'a>(self, cx: &Context<'a>) -> algorithms::Columns<'a> {
        match self {
            Function::BaseRegressor | Function::BaseRegressorReference => {
                algorithms::Columns::Only(cx.base)
            }
            _ => algorithms::Columns::All,
        }
    }
}

/// The `(∂τ/∂q, ∂τ/∂q̇)` algorithm of `method`: the analytical recursion for
/// [`Method::Analytical`], dual numbers through RNEA otherwise.
fn inverse_dynamics_derivatives<T: Real, S: Storage>(
    method: Method,
) -> algorithms::InverseDynamicsDerivatives<T> {
    match method {
        Method::Analytical | Method::AnalyticalProduct => {
            algorithms::rnea_derivatives_analytical::<T, S>
        }
        _ => algorithms::rnea_derivatives::<T, S>,
    }
}

/// [`Function::FramesDynamicsTerms`]: for the k-th frame of `cx.frames`, its pose, Jacobian and
/// `J̇ q̇` (the frame functions' compositions, with the frame as the tip) into the k-th value
/// of the per-frame blocks `[translations, rotations, jacobians, jacobian_dot_qdots]`; then `M`
/// and `n` into the last two blocks.
fn frames_dynamics_terms<T: Real, S: Storage>(
    cx: &Context<'_>,
    x: &Inputs<'_, T>,
    out: &mut [&mut [T]],
) {
    let [t, r, j, jdq, shared @ ..] = out else {
        return;
    };
    // Each block holds one value per frame, of the block's length over the frame count.
    let f = cx.frames.len().max(1);
    let (lt, lr, lj, ljdq) = (t.len() / f, r.len() / f, j.len() / f, jdq.len() / f);
    let at = |k: usize, len: usize| k * len..(k + 1) * len;
    let direct = Method::Direct;
    for (k, &frame) in cx.frames.iter().enumerate() {
        let cx = Context { tip: frame, ..*cx };
        let pose: &mut [&mut [T]] = &mut [&mut t[at(k, lt)], &mut r[at(k, lr)]];
        Function::FramePose.evaluate::<T, S>(direct, &cx, x, pose);
        let jacobian: &mut [&mut [T]] = &mut [&mut j[at(k, lj)]];
        Function::FrameJacobian.evaluate::<T, S>(direct, &cx, x, jacobian);
        let acceleration: &mut [&mut [T]] = &mut [&mut jdq[at(k, ljdq)]];
        Function::FrameJacobianDotQdot.evaluate::<T, S>(direct, &cx, x, acceleration);
    }
    Function::MassMatrix.evaluate::<T, S>(direct, cx, x, &mut shared[..1]);
    Function::NonlinearEffects.evaluate::<T, S>(direct, cx, x, &mut shared[1..]);
}

/// The `∂τ` algorithm and the elimination of `−M⁻¹ ∂τ` of a `∂q̈` `method` (other than
/// [`Method::Aba`]).
fn forward_dynamics_route<T: Real, S: Storage>(
    method: Method,
) -> (
    algorithms::InverseDynamicsDerivatives<T>,
    algorithms::Elimination,
) {
    let elimination = match method {
        Method::AnalyticalProduct | Method::CrbaLtdlProduct => algorithms::Elimination::Product,
        _ => algorithms::Elimination::Solves,
    };
    (inverse_dynamics_derivatives::<T, S>(method), elimination)
}

/// `m ← m + mᵀ` for the column-major n×n `m`.
fn add_transpose<T: Real>(n: usize, m: &mut [T]) {
    for j in 0..n {
        for i in 0..=j {
            let s = m[algorithms::at(n, i, j)] + m[algorithms::at(n, j, i)];
            m[algorithms::at(n, i, j)] = s;
            m[algorithms::at(n, j, i)] = s;
        }
    }
}

/// Writes a pose as the two blocks of [`Value::Pose`]: translation, rotation row-major.
fn pose_out<T: Real>(p: &Pose<T>, out: &mut [&mut [T]]) {
    out[0].copy_from_slice(&p.trans.0);
    out[1].copy_from_slice(p.rot.0.as_flattened());
}
