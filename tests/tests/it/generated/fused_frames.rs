//! The fused `frames_dynamics_terms` of the generated code (one straight-line function over
//! every frame, `M` and `n`) against the trait's default, which calls the separate functions,
//! and against the generic model's (the registry's composition): Scara (2 frames), Panda (5)
//! and Solo12 on its free-flying base (its four feet and the base) at seeded random states.

use super::TOL;
use crate::robots::{Panda, Scara, Solo12};
use dynctl_codegen::load_model;
use dynctl_runtime::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use dynctl_runtime::{
    FloatingFramesModel, FloatingModel, FrameId, FramesModel, GenericModel, Real, RobotModel,
};
use dynctl_test_dispatch::FramesOutput;
use dynctl_tests::{floating_model, rel_err, workspace_path, Rng};

/// A model forwarding every method but `frames_dynamics_terms`, whose
/// `frames_dynamics_terms` is therefore the trait's default (the separate functions).
struct Defaults<'a, R>(&'a R);

/// Forwards the listed methods to the wrapped model.
macro_rules! forward {
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(fn $name<T: Real>(&self, $($arg: $ty),*) -> $ret {
            self.0.$name($($arg),*)
        })*
    };
}

impl<const N: usize, R: RobotModel<N>> RobotModel<N> for Defaults<'_, R> {
    fn joint_names(&self) -> [&str; N] {
        self.0.joint_names()
    }
    forward! {
        forward_kinematics(q: &SVector<T, N>) -> IsometryMatrix3<T>;
        jacobian(q: &SVector<T, N>) -> SMatrix<T, 6, N>;
        jacobian_dot_qdot(q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, 6>;
        mass_matrix(q: &SVector<T, N>) -> SMatrix<T, N, N>;
        mass_matrix_inverse(q: &SVector<T, N>) -> SMatrix<T, N, N>;
        coriolis_matrix(q: &SVector<T, N>, qd: &SVector<T, N>) -> SMatrix<T, N, N>;
        coriolis(q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N>;
        gravity(q: &SVector<T, N>) -> SVector<T, N>;
        nonlinear_effects(q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N>;
        inverse_dynamics(q: &SVector<T, N>, qd: &SVector<T, N>, qdd: &SVector<T, N>)
            -> SVector<T, N>;
        forward_dynamics(q: &SVector<T, N>, qd: &SVector<T, N>, tau: &SVector<T, N>)
            -> SVector<T, N>;
    }
}

impl<const N: usize, const F: usize, R: FramesModel<N, F>> FramesModel<N, F> for Defaults<'_, R> {
    fn frame_names(&self) -> [&str; F] {
        self.0.frame_names()
    }
    forward! {
        frame_pose(frame: FrameId<F>, q: &SVector<T, N>) -> IsometryMatrix3<T>;
        frame_jacobian(frame: FrameId<F>, q: &SVector<T, N>) -> SMatrix<T, 6, N>;
        frame_jacobian_dot_qdot(frame: FrameId<F>, q: &SVector<T, N>, qd: &SVector<T, N>)
            -> SVector<T, 6>;
    }
}

impl<const NQ: usize, const NV: usize, R: FloatingModel<NQ, NV>> FloatingModel<NQ, NV>
    for Defaults<'_, R>
{
    fn joint_names(&self) -> impl ExactSizeIterator<Item = &str> {
        self.0.joint_names()
    }
    forward! {
        mass_matrix(q: &SVector<T, NQ>) -> SMatrix<T, NV, NV>;
        mass_matrix_inverse(q: &SVector<T, NQ>) -> SMatrix<T, NV, NV>;
        coriolis_matrix(q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SMatrix<T, NV, NV>;
        coriolis(q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NV>;
        gravity(q: &SVector<T, NQ>) -> SVector<T, NV>;
        nonlinear_effects(q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NV>;
        inverse_dynamics(q: &SVector<T, NQ>, v: &SVector<T, NV>, a: &SVector<T, NV>)
            -> SVector<T, NV>;
        forward_dynamics(q: &SVector<T, NQ>, v: &SVector<T, NV>, tau: &SVector<T, NV>)
            -> SVector<T, NV>;
    }
}

impl<const NQ: usize, const NV: usize, const F: usize, R> FloatingFramesModel<NQ, NV, F>
    for Defaults<'_, R>
where
    R: FloatingFramesModel<NQ, NV, F>,
{
    fn frame_names(&self) -> [&str; F] {
        self.0.frame_names()
    }
    forward! {
        frame_pose(frame: FrameId<F>, q: &SVector<T, NQ>) -> IsometryMatrix3<T>;
        frame_jacobian(frame: FrameId<F>, q: &SVector<T, NQ>) -> SMatrix<T, 6, NV>;
        frame_jacobian_dot_qdot(frame: FrameId<F>, q: &SVector<T, NQ>, v: &SVector<T, NV>)
            -> SVector<T, 6>;
    }
}

/// `[fused, default]` agree to [`TOL`], and neither is all zeros (a moving robot's `n` and
/// its frames' poses are not).
fn assert_close<const N: usize, const F: usize>(
    what: &str,
    [fused, default]: [FramesOutput<f64, N, F>; 2],
) {
    let (a, b) = (fused.to_vec(), default.to_vec());
    assert!(a.iter().any(|x| *x != 0.0), "{what}: all zeros");
    let e = rel_err(&a, &b, 1.0);
    assert!(e < TOL, "{what}: fused vs separate: relative error {e:e}");
}

/// On a fixed base: the generated override and the generic model's equal the separate
/// functions at seeded random states.
fn fixed_base<const N: usize, const F: usize, R: FramesModel<N, F>>(
    generated: &R,
    file: &str,
    seed: u64,
) {
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<N>::new(model.clone(), None)
        .and_then(|g| g.with_frames(generated.frame_names()))
        .unwrap();
    let mut rng = Rng::new(seed);
    for _ in 0..10 {
        let x = rng.arguments::<N>(&model);
        let pair = |fused, default| [FramesOutput::Terms(fused), FramesOutput::Terms(default)];
        let (q, qd) = (&x.q, &x.qd);
        let fused = FramesModel::frames_dynamics_terms(generated, q, qd);
        let default = FramesModel::frames_dynamics_terms(&Defaults(generated), q, qd);
        assert_close(&format!("{file}: generated"), pair(fused, default));
        let fused = FramesModel::frames_dynamics_terms(&generic, q, qd);
        let default = FramesModel::frames_dynamics_terms(&Defaults(&generic), q, qd);
        assert_close(&format!("{file}: generic"), pair(fused, default));
    }
}

#[test]
fn fused_frames_terms_equal_the_separate_functions_scara_panda() {
    fixed_base::<4, 2, _>(&Scara, "robots/scara.urdf", 21);
    fixed_base::<9, 5, _>(&Panda, "robots/panda.urdf", 22);
}

#[test]
fn fused_frames_terms_equal_the_separate_functions_solo12() {
    let file = "robots/solo12.urdf";
    let generic = floating_model::<19, 18>(file)
        .with_frames(Solo12::FRAME_NAMES)
        .unwrap();
    let mut rng = Rng::new(23);
    for _ in 0..10 {
        let u = SVector::<f64, 18>::from_fn(|_, _| rng.uniform(0.0, 1.0));
        let q = generic.random_configuration(&u, [-1.0; 3], [1.0; 3]);
        let v = SVector::<f64, 18>::from_column_slice(&rng.normal_vec(18));
        let pair = |fused, default| [FramesOutput::Terms(fused), FramesOutput::Terms(default)];
        let fused = FloatingFramesModel::frames_dynamics_terms(&Solo12, &q, &v);
        let default = FloatingFramesModel::frames_dynamics_terms(&Defaults(&Solo12), &q, &v);
        assert_close("solo12: generated", pair(fused, default));
        let fused = FloatingFramesModel::frames_dynamics_terms(&generic, &q, &v);
        let default = FloatingFramesModel::frames_dynamics_terms(&Defaults(&generic), &q, &v);
        assert_close("solo12: generic", pair(fused, default));
    }
}

/// `constraint_dynamics_derivatives` (its frames terms on dual numbers) on the generated
/// Solo12 equals the generic model's: four 3D feet, both reference frames.
#[test]
fn constraint_dynamics_derivatives_generated_equal_generic_solo12() {
    use dynctl_runtime::constraints::{constraint_dynamics_derivatives, ConstraintSet};
    use dynctl_runtime::constraints::{ContactType, FloatingBase, ProximalSettings};
    use dynctl_runtime::constraints::{ReferenceFrame, RigidConstraintModel};
    let generic = floating_model::<19, 18>("robots/solo12.urdf")
        .with_frames(Solo12::FRAME_NAMES)
        .unwrap();
    let exact = ProximalSettings::default();
    let mut rng = Rng::new(24);
    for reference in [ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned] {
        let frames = FrameId::<5>::all();
        let feet = frames[..4]
            .iter()
            .map(|&f| RigidConstraintModel::to_world(ContactType::Contact3D, f, reference));
        let set = ConstraintSet::<5, 12>::new(feet).unwrap();
        for _ in 0..3 {
            let u = SVector::<f64, 18>::from_fn(|_, _| rng.uniform(0.0, 1.0));
            let q = generic.random_configuration(&u, [-1.0; 3], [1.0; 3]);
            let [v, tau] =
                [(); 2].map(|_| SVector::<f64, 18>::from_column_slice(&rng.normal_vec(18)));
            let ours =
                constraint_dynamics_derivatives(&FloatingBase(&Solo12), &q, &v, &tau, &set, &exact);
            let theirs = constraint_dynamics_derivatives(
                &FloatingBase(&generic),
                &q,
                &v,
                &tau,
                &set,
                &exact,
            );
            let (ours, theirs) = (ours.unwrap(), theirs.unwrap());
            let pairs = [
                (ours.ddq_dq.as_slice(), theirs.ddq_dq.as_slice()),
                (ours.ddq_dv.as_slice(), theirs.ddq_dv.as_slice()),
                (ours.ddq_dtau.as_slice(), theirs.ddq_dtau.as_slice()),
                (ours.dlambda_dq.as_slice(), theirs.dlambda_dq.as_slice()),
                (ours.dlambda_dv.as_slice(), theirs.dlambda_dv.as_slice()),
                (ours.dlambda_dtau.as_slice(), theirs.dlambda_dtau.as_slice()),
            ];
            for (k, (a, b)) in pairs.into_iter().enumerate() {
                let e = rel_err(a, b, 1.0);
                assert!(e < 1e-10, "{reference:?}: derivative {k} differs by {e:e}");
            }
        }
    }
}
