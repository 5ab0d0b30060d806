//! The constrained-dynamics composition on seeded branched trees, fixed and floating base:
//! the constraint Jacobian `Jc` that the kinematics build column by column from the frames'
//! Jacobians (zero columns skipped) equals the one assembled densely from them by 6×6 shifts
//! and rotations, for point (3D) and surface (6D) contacts with the world and loop closures
//! between two frames, in both reference frames; and `constraint_dynamics` and
//! `impulse_dynamics` (the tree-sparse factor, `Y = Jc L⁻¹`, `D = Y D_M⁻¹ Yᵀ`) equal the
//! dense solves of their KKT systems.

use dynctl_runtime::constraints::{constraint_dynamics, impulse_dynamics, Baumgarte};
use dynctl_runtime::constraints::{ConstraintKinematics, ConstraintSet, ContactType};
use dynctl_runtime::constraints::{ProximalSettings, ReferenceFrame, RigidConstraintModel};
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::nalgebra::{
    DMatrix, DVector, IsometryMatrix3, Matrix3, Matrix6, Rotation3, SMatrix, SVector, Translation3,
    Vector3,
};
use dynctl_runtime::spatial::{Pose, Vec3};
use dynctl_runtime::{free_flyer, FrameId, FramesDynamicsTerms, JointKind, Model, Root};
use dynctl_runtime::{FloatingFramesModel, FramesModel, GenericFloatingModel, GenericModel};
use dynctl_test_rng::Rng;

use crate::tree_support::{add_frame, empty_model, joint, push_joint};

/// Legs of the trees, and joints per leg on a fixed and on a floating base.
const LEGS: usize = 4;
const FIXED_DEPTH: usize = 6;
const FLOATING_DEPTH: usize = 4;
const FIXED_NV: usize = LEGS * FIXED_DEPTH;
const FLOATING_NV: usize = 6 + LEGS * FLOATING_DEPTH;
/// Rows of every constraint set below.
const K: usize = 12;
/// Agreement of two exact compositions (rounding only), relative to the largest entry.
const TOL: f64 = 1e-9;
/// Seeded trees per base.
const TREES: usize = 3;

/// A random unit axis, placement and inertia for a joint.
fn random_joint(rng: &mut Rng, name: &str, parent: Option<usize>) -> dynctl_runtime::Joint {
    let a = Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)).normalize();
    let placement = random_pose(rng, 0.3);
    let (p1, p2) = (rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2));
    let p3 = rng.uniform((p1 - p2).abs() + 0.001, p1 + p2);
    let r = rpy_matrix([0; 3].map(|_| rng.uniform(-3.0, 3.0)));
    let c = [0; 3].map(|_| rng.uniform(-0.2, 0.2));
    let inertia = body_inertia(rng.uniform(0.2, 3.0), c, r, [p1, p2, p3, 0.0, 0.0, 0.0]);
    let kind = if rng.uniform(0.0, 1.0) < 0.2 {
        JointKind::Prismatic
    } else {
        JointKind::Revolute
    };
    joint(name, parent, kind, [a.x, a.y, a.z], placement, inertia)
}

fn random_pose(rng: &mut Rng, reach: f64) -> Pose<f64> {
    Pose {
        rot: rpy_matrix([0; 3].map(|_| rng.uniform(-3.0, 3.0))),
        trans: Vec3([0; 3].map(|_| rng.uniform(-reach, reach))),
    }
}

/// `LEGS` chains of `depth` joints; legs 0 and 1 hang from the root, each other from the root or
/// from a joint of an earlier leg (so legs share ancestors and the tree branches inside), with
/// a frame `tip{l}` at a random placement on each leg's last body.
fn branched(rng: &mut Rng, depth: usize, floating: bool) -> Model {
    let mut m = empty_model("branched");
    m.gravity = [0.3, -0.2, -9.81];
    for leg in 0..LEGS {
        // Legs 0 and 1 from the root: the 6D loop between their tips has all their joints
        // for its relative motion.
        let mut parent = match leg {
            0 | 1 => None,
            _ => {
                let k = rng.below(m.joints.len() + 1);
                (k < m.joints.len()).then_some(k)
            }
        };
        for j in 0..depth {
            let joint = random_joint(rng, &format!("l{leg}j{j}"), parent);
            parent = Some(push_joint(&mut m, joint));
        }
        let body = parent.expect("a joint");
        add_frame(&mut m, &format!("tip{leg}"), body, random_pose(rng, 0.2));
    }
    if floating {
        let r = rpy_matrix([0.2, -0.4, 1.1]);
        let inertia = body_inertia(5.0, [0.05, -0.02, 0.01], r, [0.3, 0.4, 0.5, 0.0, 0.0, 0.0]);
        m.root = Root::FreeFlyer { inertia };
    }
    m.validate().expect("a valid branched tree");
    m
}

const TIPS: [&str; LEGS] = ["tip0", "tip1", "tip2", "tip3"];

fn iso(rng: &mut Rng) -> IsometryMatrix3<f64> {
    let r = Rotation3::from_euler_angles(
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0),
    );
    let t = Translation3::new(
        rng.uniform(-0.1, 0.1),
        rng.uniform(-0.1, 0.1),
        rng.uniform(-0.1, 0.1),
    );
    IsometryMatrix3::from_parts(t, r)
}

/// The two constraint sets of 12 rows in `reference`, with random contact placements: contacts
/// with the world (3D, 3D, 6D), and loop closures with a contact (6D loop, 3D world, 3D loop
/// with Baumgarte gains).
fn sets(rng: &mut Rng, reference: ReferenceFrame) -> [ConstraintSet<LEGS, K>; 2] {
    let tip = |k| FrameId::<LEGS>::new(k).expect("a tip");
    let (c3, c6) = (ContactType::Contact3D, ContactType::Contact6D);
    let world = |rng: &mut Rng, kind, k| {
        RigidConstraintModel::to_world(kind, tip(k), reference).with_placements(iso(rng), iso(rng))
    };
    let between = |rng: &mut Rng, kind, a, b| {
        RigidConstraintModel::between(kind, tip(a), tip(b), reference)
            .with_placements(iso(rng), iso(rng))
    };
    let gains = Baumgarte::new(25.0, 10.0).expect("valid gains");
    let contacts = [world(rng, c3, 0), world(rng, c3, 1), world(rng, c6, 2)];
    let loops = [
        between(rng, c6, 0, 1),
        world(rng, c3, 2),
        between(rng, c3, 3, 1).with_baumgarte(gains),
    ];
    [
        ConstraintSet::new(contacts).expect("12 rows"),
        ConstraintSet::new(loops).expect("12 rows"),
    ]
}

/// `[I, −[s]×; 0, I]`: a body's twist at a frame origin carried to the point offset by `s`.
fn shift(s: &Vector3<f64>) -> Matrix6<f64> {
    let mut p = Matrix6::identity();
    p.fixed_view_mut::<3, 3>(0, 3).copy_from(&-s.cross_matrix());
    p
}

/// `Jc` assembled densely: each side's 6×NV frame Jacobian shifted to its point (frame 1's
/// contact point for both sides of a 6D constraint, each side's own contact point for 3D),
/// frame 1's minus frame 2's, the first rows, rotated into frame 1's contact axes for `Local`.
fn dense_jacobian<const NV: usize>(
    terms: &FramesDynamicsTerms<f64, NV, LEGS>,
    set: &ConstraintSet<LEGS, K>,
) -> SMatrix<f64, K, NV> {
    let mut jc = SMatrix::<f64, K, NV>::zeros();
    let mut row = 0;
    for c in set.constraints() {
        let point = |f: usize, placement: &IsometryMatrix3<f64>| {
            let pose = &terms.poses[f];
            pose.translation.vector + pose.rotation * placement.translation.vector
        };
        let (f1, placement1) = c.frame();
        let p1 = point(f1.index(), &placement1);
        let origin1 = terms.poses[f1.index()].translation.vector;
        let mut j = shift(&(p1 - origin1)) * terms.jacobians[f1.index()];
        if let dynctl_runtime::constraints::Anchor::Frame(f2, placement2) = c.anchor() {
            let at = match c.kind() {
                ContactType::Contact3D => point(f2.index(), &placement2),
                ContactType::Contact6D => p1,
            };
            let origin2 = terms.poses[f2.index()].translation.vector;
            j -= shift(&(at - origin2)) * terms.jacobians[f2.index()];
        }
        if c.reference() == ReferenceFrame::Local {
            let r1: Matrix3<f64> =
                *terms.poses[f1.index()].rotation.matrix() * placement1.rotation.matrix();
            let mut axes = Matrix6::zeros();
            axes.fixed_view_mut::<3, 3>(0, 0).copy_from(&r1.transpose());
            axes.fixed_view_mut::<3, 3>(3, 3).copy_from(&r1.transpose());
            j = axes * j;
        }
        let d = c.dimension();
        jc.view_mut((row, 0), (d, NV)).copy_from(&j.rows(0, d));
        row += d;
    }
    jc
}

/// The largest entry of `a − b`, relative to `max(1, ‖b‖∞)`.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// `[A Bᵀ; B 0] [x; y] = [f; g]` solved densely by LU.
fn kkt<const NV: usize>(
    a: &SMatrix<f64, NV, NV>,
    b: &SMatrix<f64, K, NV>,
    f: &SVector<f64, NV>,
    g: &SVector<f64, K>,
) -> (DVector<f64>, DVector<f64>) {
    let n = NV + K;
    let mut h = DMatrix::<f64>::zeros(n, n);
    h.view_mut((0, 0), (NV, NV)).copy_from(a);
    h.view_mut((0, NV), (NV, K)).copy_from(&b.transpose());
    h.view_mut((NV, 0), (K, NV)).copy_from(b);
    let rhs = DVector::from_iterator(n, f.iter().chain(g.iter()).copied());
    let x = h.lu().solve(&rhs).expect("a regular KKT matrix");
    (x.rows(0, NV).into_owned(), x.rows(NV, K).into_owned())
}

/// Every check at one state: `Jc` against the dense assembly (and `Jc v`), `q̈, λ` and the
/// impulse against the dense KKT solves.
fn check<const NV: usize>(
    terms: &FramesDynamicsTerms<f64, NV, LEGS>,
    (v, tau): (&SVector<f64, NV>, &SVector<f64, NV>),
    set: &ConstraintSet<LEGS, K>,
    what: &str,
) {
    let kin: ConstraintKinematics<f64, K, NV> = set.kinematics(terms, v);
    let dense = dense_jacobian(terms, set);
    let e = rel(kin.jacobian.as_slice(), dense.as_slice());
    assert!(
        e < TOL,
        "{what}: Jc differs from the dense assembly by {e:e}"
    );
    let e = rel(kin.velocity.as_slice(), (dense * v).as_slice());
    assert!(e < TOL, "{what}: Jc v differs by {e:e}");
    let exact = ProximalSettings::default();
    let out = constraint_dynamics(terms, v, tau, set, &exact).unwrap_or_else(|e| {
        let sv = DMatrix::from_column_slice(K, NV, dense.as_slice()).singular_values();
        panic!("{what}: {e}; singular values of Jc {sv:?}")
    });
    let m = &terms.mass_matrix;
    let (qdd, minus_lambda) = kkt(
        m,
        &dense,
        &(tau - terms.nonlinear_effects),
        &(kin.correction - kin.drift),
    );
    let e = rel(out.qdd.as_slice(), qdd.as_slice());
    assert!(
        e < TOL,
        "{what}: q̈ differs from the dense KKT solve by {e:e}"
    );
    let e = rel((-out.lambda).as_slice(), minus_lambda.as_slice());
    assert!(
        e < TOL,
        "{what}: λ differs from the dense KKT solve by {e:e}"
    );
    // M (v⁺ − v) = Jcᵀ Λ, Jc v⁺ = −e Jc v: with w = v⁺ − v, [M Jcᵀ; Jc 0] [w; −Λ] =
    // [0; −(1 + e) Jc v].
    let restitution = 0.4;
    let jump = impulse_dynamics(terms, v, set, restitution, &exact).expect("solvable");
    let (w, minus_impulse) = kkt(m, &dense, &SVector::zeros(), &(kin.velocity * -1.4));
    let e = rel((jump.v_after - v).as_slice(), w.as_slice());
    assert!(
        e < TOL,
        "{what}: v⁺ differs from the dense KKT solve by {e:e}"
    );
    let e = rel((-jump.impulse).as_slice(), minus_impulse.as_slice());
    assert!(
        e < TOL,
        "{what}: the impulse differs from the dense KKT solve by {e:e}"
    );
}

fn state<const NV: usize>(rng: &mut Rng) -> (SVector<f64, NV>, SVector<f64, NV>) {
    (
        SVector::from_fn(|_, _| rng.normal()),
        SVector::from_fn(|_, _| 3.0 * rng.normal()),
    )
}

#[test]
fn the_columnwise_jacobian_and_the_sparse_solve_equal_the_dense_ones_on_branched_trees() {
    let mut rng = Rng::new(2727);
    let references = [ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned];
    for tree in 0..TREES {
        let model = branched(&mut rng, FIXED_DEPTH, false);
        let robot = GenericModel::<FIXED_NV>::new(model, None)
            .and_then(|g| g.with_frames(TIPS))
            .expect("the fixed tree");
        let q = SVector::<f64, FIXED_NV>::from_fn(|_, _| rng.uniform(-3.0, 3.0));
        let (v, tau) = state::<FIXED_NV>(&mut rng);
        let terms = robot.frames_dynamics_terms(&q, &v);
        for reference in references {
            for (s, set) in sets(&mut rng, reference).iter().enumerate() {
                let what = format!("fixed tree {tree}, set {s}, {reference:?}");
                check(&terms, (&v, &tau), set, &what);
            }
        }
        let model = branched(&mut rng, FLOATING_DEPTH, true);
        let robot = GenericFloatingModel::<{ FLOATING_NV + 1 }, FLOATING_NV>::new(model)
            .and_then(|g| g.with_frames(TIPS))
            .expect("the floating tree");
        let base =
            free_flyer::random_configuration([0; 6].map(|_| rng.unit()), [-1.0; 3], [1.0; 3]);
        let q = SVector::<f64, { FLOATING_NV + 1 }>::from_fn(|k, _| match k {
            0..=6 => base[k],
            _ => rng.uniform(-3.0, 3.0),
        });
        let (v, tau) = state::<FLOATING_NV>(&mut rng);
        let terms = robot.frames_dynamics_terms(&q, &v);
        for reference in references {
            for (s, set) in sets(&mut rng, reference).iter().enumerate() {
                let what = format!("floating tree {tree}, set {s}, {reference:?}");
                check(&terms, (&v, &tau), set, &what);
            }
        }
    }
}
