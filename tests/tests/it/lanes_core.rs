//! Lanes equal the scalar call: every registry function of every group, generated and generic,
//! fixed and floating base, evaluated on `F64x4` and `F64x8` lanes (one state per lane) equals
//! the `f64` call on each state bit for bit, and on `F32x8` lanes agrees with `f64` to `f32`
//! precision; the `_batch` API gives the scalar calls' results for every length (tails and
//! empty batches included) and refuses slices of different lengths. On the core robots
//! (`robots_core`): a module of both test binaries, `it` and the x86-64-v3 step's `v3` (the
//! larger robots' lanes are `lanes.rs`, in `it` only).

use crate::robots_core::{Scara, Solo12};
use dynctl_codegen::load_model;
use dynctl_runtime::nalgebra::{SMatrix, SVector};
use dynctl_runtime::registry::Group;
use dynctl_runtime::{
    BaseRegressorModel, CentroidalModel, DerivativeModel, ErrorKind, F32x8, F64x4, F64x8,
    FloatingCentroidalModel, FloatingFramesModel, FloatingModel, FrameId, FramesModel,
    GenericBaseModel, GenericFloatingModel, GenericModel, Lanes, ParameterModel, Real,
    RegressorModel, RobotModel,
};
use dynctl_test_dispatch::{expect_arm, floating_model_functions, group};
use dynctl_test_dispatch::{Arguments, FloatingArguments};
use dynctl_test_dispatch::{Dispatch, FramesOutput};
use dynctl_tests::{floating_model, rel_err, workspace_path, Rng};

// Lane instantiations of generated code are costly to compile (every function once more per
// lane type): the 4-joint SCARA carries every fixed-base group on every lane type, Solo12 the
// floating base (in `lanes.rs`: the 32-joint QuadPanda the split pieces; the 9-joint Panda and
// the UR5 run as generic models).

/// `f32` lanes against `f64`: a few `f32` ulps of each result's norm, amplified by the
/// conditioning of `M⁻¹` and the derivatives (the robots' `M` have condition numbers of
/// some 10³).
const F32_TOL: f64 = 2e-3;

/// One lane-scalar vector from the per-state vectors: lane `k` is `states[k]`.
fn pack<L: Lanes<f64>, const R: usize>(states: &[SVector<f64, R>]) -> SVector<L, R> {
    SVector::from_fn(|i, _| L::from_fn(|k| states[k][i]))
}

fn pack_f32<const R: usize>(states: &[SVector<f64, R>]) -> SVector<F32x8, R> {
    SVector::from_fn(|i, _| F32x8::from_fn(|k| states[k][i] as f32))
}

/// Lane `k` of each value, as `f64`.
pub(crate) fn lane<L: Lanes<S>, S: Real + Into<f64>>(values: &[L], k: usize) -> Vec<f64> {
    values.iter().map(|v| v.lane(k).into()).collect()
}

/// The fixed-base dispatcher arguments of `L::LANES` states, packed.
fn pack_arguments<L: Lanes<f64>, const N: usize>(xs: &[Arguments<f64, N>]) -> Arguments<L, N> {
    let field = |f: fn(&Arguments<f64, N>) -> SVector<f64, N>| {
        pack::<L, N>(&xs.iter().map(f).collect::<Vec<_>>())
    };
    Arguments {
        q: field(|x| x.q),
        qd: field(|x| x.qd),
        qdd: field(|x| x.qdd),
        tau: field(|x| x.tau),
    }
}

/// Asserts that lane `k` of `lanes` is bit for bit `scalars[k]`, for every lane.
fn assert_lanes_equal<L: Lanes<f64>>(what: &str, lanes: &[L], scalars: &[Vec<f64>]) {
    for (k, scalar) in scalars.iter().enumerate() {
        assert_eq!(&lane(lanes, k), scalar, "{what}: lane {k}");
    }
}

/// `L::LANES` seeded random states of `file`'s model, and the same packed.
pub(crate) fn states<L: Lanes<f64>, const N: usize>(
    file: &str,
    seed: u64,
) -> (Vec<Arguments<f64, N>>, Arguments<L, N>) {
    let model = load_model(workspace_path(file)).unwrap();
    let mut rng = Rng::new(seed);
    let xs: Vec<_> = (0..L::LANES).map(|_| rng.arguments(&model)).collect();
    let packed = pack_arguments::<L, N>(&xs);
    (xs, packed)
}

/// Every function of the robot, frames and centroidal groups on `L` lanes against `f64`.
pub(crate) fn fixed_lanes_equal_scalar<L, const N: usize, const F: usize, R>(
    robot: &R,
    file: &str,
    seed: u64,
) where
    L: Lanes<f64>,
    R: FramesModel<N, F> + CentroidalModel<N>,
{
    let (xs, packed) = states::<L, N>(file, seed);
    for f in group(Group::Robot).chain(group(Group::Centroidal)) {
        let what = format!("{file}: {}", f.name());
        let (lanes, scalars): (Vec<L>, Vec<Vec<f64>>) = if f.spec().group == Group::Robot {
            let one = |x| expect_arm(f, f.invoke(robot, x)).to_vec();
            (
                expect_arm(f, f.invoke(robot, &packed)).to_vec(),
                xs.iter().map(one).collect(),
            )
        } else {
            let one = |x| expect_arm(f, f.invoke_centroidal(robot, x)).to_vec();
            let lanes = expect_arm(f, f.invoke_centroidal(robot, &packed)).to_vec();
            (lanes, xs.iter().map(one).collect())
        };
        assert_lanes_equal(&what, &lanes, &scalars);
    }
    for f in group(Group::Frames) {
        for frame in FrameId::<F>::all() {
            let lanes = expect_arm(f, f.invoke_frames(robot, frame, &packed)).to_vec();
            let one = |x| expect_arm(f, f.invoke_frames(robot, frame, x)).to_vec();
            let scalars: Vec<_> = xs.iter().map(one).collect();
            assert_lanes_equal(&format!("{file}: {}", f.name()), &lanes, &scalars);
        }
    }
}

/// Every derivative function on `L` lanes against `f64`.
pub(crate) fn derivative_lanes_equal_scalar<L, const N: usize, R>(robot: &R, file: &str, seed: u64)
where
    L: Lanes<f64>,
    R: DerivativeModel<N>,
{
    let (xs, packed) = states::<L, N>(file, seed);
    for f in group(Group::Derivatives) {
        let lanes = expect_arm(f, f.invoke_derivatives(robot, &packed)).to_vec();
        let one = |x| expect_arm(f, f.invoke_derivatives(robot, x)).to_vec();
        let scalars: Vec<_> = xs.iter().map(one).collect();
        assert_lanes_equal(&format!("{file}: {}", f.name()), &lanes, &scalars);
    }
}

/// The regressor groups of `robot` on `L` lanes against `f64`.
pub(crate) fn regressor_lanes_equal_scalar<L, const N: usize, const P: usize, const B: usize, R>(
    robot: &R,
    file: &str,
    seed: u64,
) where
    L: Lanes<f64>,
    R: RegressorModel<N, P> + BaseRegressorModel<N, B>,
{
    let model = load_model(workspace_path(file)).unwrap();
    let mut rng = Rng::new(seed);
    let xs: Vec<[SVector<f64, N>; 5]> = (0..L::LANES)
        .map(|_| {
            let q = SVector::from_column_slice(&rng.configuration(&model));
            let mut v = || SVector::from_column_slice(&rng.normal_vec(N));
            [q, v(), v(), v(), v()]
        })
        .collect();
    let packed: [SVector<L, N>; 5] =
        core::array::from_fn(|i| pack::<L, N>(&xs.iter().map(|x| x[i]).collect::<Vec<_>>()));
    for f in group(Group::Regressor).chain(group(Group::BaseRegressor)) {
        let lanes = expect_arm(f, f.invoke_regressor::<L, R, N, P, B>(robot, &packed)).to_vec();
        let scalars: Vec<_> = xs
            .iter()
            .map(|x| expect_arm(f, f.invoke_regressor::<f64, R, N, P, B>(robot, x)).to_vec())
            .collect();
        assert_lanes_equal(&format!("{file}: {}", f.name()), &lanes, &scalars);
    }
}

/// The floating-base functions of `robot` (every frame) on `L` lanes against `f64`.
fn floating_lanes_equal_scalar<L, const NQ: usize, const NV: usize, const F: usize, R>(
    robot: &R,
    generic: &GenericFloatingModel<NQ, NV>,
    seed: u64,
) where
    L: Lanes<f64>,
    R: FloatingFramesModel<NQ, NV, F> + FloatingCentroidalModel<NQ, NV>,
{
    let mut rng = Rng::new(seed);
    let xs: Vec<FloatingArguments<f64, NQ, NV>> = (0..L::LANES)
        .map(|_| rng.floating_arguments(generic))
        .collect();
    let field = |f: &dyn Fn(&FloatingArguments<f64, NQ, NV>) -> Vec<f64>| -> Vec<Vec<f64>> {
        xs.iter().map(f).collect()
    };
    let pq = |v: Vec<Vec<f64>>| {
        pack::<L, NQ>(
            &v.iter()
                .map(|x| SVector::from_column_slice(x))
                .collect::<Vec<_>>(),
        )
    };
    let pv = |v: Vec<Vec<f64>>| {
        pack::<L, NV>(
            &v.iter()
                .map(|x| SVector::from_column_slice(x))
                .collect::<Vec<_>>(),
        )
    };
    let packed = FloatingArguments {
        q: pq(field(&|x| x.q.as_slice().to_vec())),
        v: pv(field(&|x| x.v.as_slice().to_vec())),
        a: pv(field(&|x| x.a.as_slice().to_vec())),
        tau: pv(field(&|x| x.tau.as_slice().to_vec())),
    };
    for f in floating_model_functions() {
        for frame in FrameId::<F>::all() {
            let out: FramesOutput<L, NV, F> =
                expect_arm(f, f.invoke_floating(robot, frame, &packed));
            let scalars: Vec<_> = xs
                .iter()
                .map(|x| expect_arm(f, f.invoke_floating(robot, frame, x)).to_vec())
                .collect();
            assert_lanes_equal(&format!("floating: {}", f.name()), &out.to_vec(), &scalars);
        }
    }
}

#[test]
fn generated_lanes_equal_scalar_bit_for_bit() {
    fixed_lanes_equal_scalar::<F64x4, 4, 2, _>(&Scara, "robots/scara.urdf", 2);
    fixed_lanes_equal_scalar::<F64x8, 4, 2, _>(&Scara, "robots/scara.urdf", 3);
    derivative_lanes_equal_scalar::<F64x4, 4, _>(&Scara, "robots/scara.urdf", 4);
    derivative_lanes_equal_scalar::<F64x8, 4, _>(&Scara, "robots/scara.urdf", 5);
    const SCARA_B: usize = Scara::BASE_PARAMETERS.len();
    regressor_lanes_equal_scalar::<F64x4, 4, 40, SCARA_B, _>(&Scara, "robots/scara.urdf", 7);
    regressor_lanes_equal_scalar::<F64x8, 4, 40, SCARA_B, _>(&Scara, "robots/scara.urdf", 8);
}

/// The parameter functions (called by name: they have no dispatcher) on lanes.
#[test]
fn parameter_functions_on_lanes() {
    let model = load_model(workspace_path("robots/scara.urdf")).unwrap();
    let mut rng = Rng::new(7);
    let pi = RegressorModel::<4, 40>::parameters(&Scara);
    let xs: Vec<Arguments<f64, 4>> = (0..4).map(|_| rng.arguments(&model)).collect();
    let x = pack_arguments::<F64x4, 4>(&xs);
    let p = pack::<F64x4, 40>(&[pi; 4]);
    let m = ParameterModel::<4, 40>::mass_matrix_with(&Scara, &x.q, &p);
    let n = ParameterModel::<4, 40>::nonlinear_effects_with(&Scara, &x.q, &x.qd, &p);
    let t = ParameterModel::<4, 40>::inverse_dynamics_with(&Scara, &x.q, &x.qd, &x.qdd, &p);
    for (k, s) in xs.iter().enumerate() {
        let lane_of = |v: &[F64x4]| lane(v, k);
        assert_eq!(
            lane_of(m.as_slice()),
            ParameterModel::<4, 40>::mass_matrix_with(&Scara, &s.q, &pi).as_slice()
        );
        assert_eq!(
            lane_of(n.as_slice()),
            ParameterModel::<4, 40>::nonlinear_effects_with(&Scara, &s.q, &s.qd, &pi).as_slice()
        );
        assert_eq!(
            lane_of(t.as_slice()),
            ParameterModel::<4, 40>::inverse_dynamics_with(&Scara, &s.q, &s.qd, &s.qdd, &pi)
                .as_slice()
        );
    }
}

#[test]
fn generic_lanes_equal_scalar_bit_for_bit_scara() {
    let file = "robots/scara.urdf";
    let generic = GenericModel::<4>::new(load_model(workspace_path(file)).unwrap(), None).unwrap();
    derivative_lanes_equal_scalar::<F64x4, 4, _>(&generic, file, 17);
    const B: usize = Scara::BASE_PARAMETERS.len();
    let base: GenericBaseModel<4, B> = generic.clone().with_base_parameters().unwrap();
    regressor_lanes_equal_scalar::<F64x4, 4, 40, B, _>(&base, file, 18);
    let generic = generic.with_frames(Scara::FRAME_NAMES).unwrap();
    fixed_lanes_equal_scalar::<F64x4, 4, { Scara::FRAME_NAMES.len() }, _>(&generic, file, 19);
}

#[test]
fn floating_base_lanes_equal_scalar_bit_for_bit() {
    let generic = floating_model::<19, 18>("robots/solo12.urdf")
        .with_frames(Solo12::FRAME_NAMES)
        .unwrap();
    floating_lanes_equal_scalar::<F64x4, 19, 18, { Solo12::FRAME_NAMES.len() }, _>(
        &Solo12, &generic, 14,
    );
    floating_lanes_equal_scalar::<F64x4, 19, 18, { Solo12::FRAME_NAMES.len() }, _>(
        &generic, &generic, 15,
    );
}

#[test]
fn f32_lanes_agree_with_f64() {
    let model = load_model(workspace_path("robots/scara.urdf")).unwrap();
    let mut rng = Rng::new(13);
    let xs: Vec<Arguments<f64, 4>> = (0..8).map(|_| rng.arguments(&model)).collect();
    let field = |f: fn(&Arguments<f64, 4>) -> SVector<f64, 4>| {
        pack_f32(&xs.iter().map(f).collect::<Vec<_>>())
    };
    let x = Arguments {
        q: field(|x| x.q),
        qd: field(|x| x.qd),
        qdd: field(|x| x.qdd),
        tau: field(|x| x.tau),
    };
    for f in group(Group::Robot).chain(group(Group::Derivatives)) {
        let lanes = match f.spec().group {
            Group::Robot => expect_arm(f, f.invoke(&Scara, &x)).to_vec(),
            _ => expect_arm(f, f.invoke_derivatives(&Scara, &x)).to_vec(),
        };
        for (k, s) in xs.iter().enumerate() {
            let want = match f.spec().group {
                Group::Robot => expect_arm(f, f.invoke(&Scara, s)).to_vec(),
                _ => expect_arm(f, f.invoke_derivatives(&Scara, s)).to_vec(),
            };
            let e = rel_err(&lane(&lanes, k), &want, 1.0);
            assert!(
                e < F32_TOL,
                "scara: {} lane {k}: relative error {e:e}",
                f.name()
            );
        }
    }
}

/// `_batch` equals the one-state calls for lengths around the lane count (empty, tails, whole
/// packs), for a vector, a matrix pair, a pose and a frame function.
#[test]
fn batch_equals_one_state_calls() {
    let model = load_model(workspace_path("robots/scara.urdf")).unwrap();
    let mut rng = Rng::new(14);
    for len in [0, 1, 3, 4, 5, 8, 9, 17] {
        let xs: Vec<Arguments<f64, 4>> = (0..len).map(|_| rng.arguments(&model)).collect();
        let q: Vec<_> = xs.iter().map(|x| x.q).collect();
        let qd: Vec<_> = xs.iter().map(|x| x.qd).collect();
        let qdd: Vec<_> = xs.iter().map(|x| x.qdd).collect();
        let mut tau = vec![SVector::zeros(); len];
        Scara
            .inverse_dynamics_batch(&q, &qd, &qdd, &mut tau)
            .unwrap();
        let mut d = vec![(SMatrix::zeros(), SMatrix::zeros()); len];
        Scara
            .inverse_dynamics_derivatives_batch(&q, &qd, &qdd, &mut d)
            .unwrap();
        let mut poses = vec![Default::default(); len];
        Scara.forward_kinematics_batch(&q, &mut poses).unwrap();
        let frame = FrameId::new(1).unwrap();
        let mut jac = vec![SMatrix::zeros(); len];
        Scara.frame_jacobian_batch(frame, &q, &mut jac).unwrap();
        for (i, x) in xs.iter().enumerate() {
            assert_eq!(
                tau[i],
                Scara.inverse_dynamics(&x.q, &x.qd, &x.qdd),
                "len {len}, state {i}"
            );
            assert_eq!(
                d[i],
                Scara.inverse_dynamics_derivatives(&x.q, &x.qd, &x.qdd)
            );
            assert_eq!(poses[i], Scara.forward_kinematics(&x.q));
            assert_eq!(jac[i], Scara.frame_jacobian(frame, &x.q));
        }
        // f32 states pack into `F32x8`.
        let q32: Vec<SVector<f32, 4>> = q.iter().map(|q| q.cast()).collect();
        let mut g32 = vec![SVector::zeros(); len];
        Scara.gravity_batch(&q32, &mut g32).unwrap();
        for (i, q) in q32.iter().enumerate() {
            let e = (g32[i] - Scara.gravity(q)).norm() / Scara.gravity(q).norm().max(1.0);
            assert!(e < 1e-5, "f32 gravity, len {len}, state {i}: {e:e}");
        }
    }
}

#[test]
fn batch_refuses_slices_of_different_lengths() {
    let q = vec![SVector::<f64, 4>::zeros(); 5];
    let qd = vec![SVector::<f64, 4>::zeros(); 4];
    let mut out = vec![SVector::<f64, 4>::from_element(7.0); 5];
    let e = Scara
        .nonlinear_effects_batch(&q, &qd, &mut out)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Batch);
    assert_eq!(
        e.to_string(),
        "batch slices of different lengths: out has 5 states, qd has 4"
    );
    assert!(out.iter().all(|o| o[0] == 7.0), "nothing is written");
    let mut short = vec![SVector::<f64, 4>::zeros(); 3];
    let e = Scara.gravity_batch(&q, &mut short).unwrap_err();
    assert_eq!(
        e.to_string(),
        "batch slices of different lengths: out has 3 states, q has 5"
    );
}

/// The floating base's batch: `integrate`-free functions of many configurations.
#[test]
fn floating_batch_equals_one_state_calls() {
    let generic = floating_model::<19, 18>("robots/solo12.urdf");
    let mut rng = Rng::new(15);
    let xs: Vec<FloatingArguments<f64, 19, 18>> =
        (0..11).map(|_| rng.floating_arguments(&generic)).collect();
    let q: Vec<_> = xs.iter().map(|x| x.q).collect();
    let v: Vec<_> = xs.iter().map(|x| x.v).collect();
    let tau: Vec<_> = xs.iter().map(|x| x.tau).collect();
    let mut a = vec![SVector::zeros(); 11];
    FloatingModel::forward_dynamics_batch(&Solo12, &q, &v, &tau, &mut a).unwrap();
    for (i, x) in xs.iter().enumerate() {
        assert_eq!(
            a[i],
            FloatingModel::forward_dynamics(&Solo12, &x.q, &x.v, &x.tau)
        );
    }
}

#[cfg(feature = "parallel")]
#[test]
fn parallel_batch_equals_one_state_calls() {
    let model = load_model(workspace_path("robots/scara.urdf")).unwrap();
    let mut rng = Rng::new(16);
    let len = 1003;
    let xs: Vec<Arguments<f64, 4>> = (0..len).map(|_| rng.arguments(&model)).collect();
    let q: Vec<_> = xs.iter().map(|x| x.q).collect();
    let qd: Vec<_> = xs.iter().map(|x| x.qd).collect();
    let tau: Vec<_> = xs.iter().map(|x| x.tau).collect();
    let mut qdd = vec![SVector::zeros(); len];
    Scara
        .forward_dynamics_batch_par(&q, &qd, &tau, &mut qdd)
        .unwrap();
    for (i, x) in xs.iter().enumerate() {
        assert_eq!(
            qdd[i],
            Scara.forward_dynamics(&x.q, &x.qd, &x.tau),
            "state {i}"
        );
    }
    let e = Scara
        .forward_dynamics_batch_par(&q[1..], &qd, &tau, &mut qdd)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Batch);
}
