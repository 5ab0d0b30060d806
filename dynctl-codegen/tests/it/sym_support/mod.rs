//! Shared helpers of the `sym_*` tests: hand-built models (grown with the runtime tests' tree
//! builder, `tree_support`), a seeded generator, and the numeric reference of every traced
//! function (the generic algorithms on `f64`).
#![allow(dead_code)]

use dynctl_codegen::sym::InputValues;
use dynctl_codegen::trace::FunctionSet;
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::registry::{Context, Dims, Function, InputKind::*, Inputs, Method};
use dynctl_runtime::spatial::{Mat3, Pose, Vec3};
use dynctl_runtime::{Dynamic, Joint, JointKind, Model};
use std::f64::consts::FRAC_PI_2;

pub use dynctl_test_rng::Rng;

// The tree builder the runtime's tests use, shared rather than copied.
#[path = "../../../../dynctl-runtime/tests/it/tree_support/mod.rs"]
mod tree_support;
pub use tree_support::{add_frame, empty_model, push_joint};

/// A random state: q in [−π, π], q̇, q̈ in [−2, 2], τ in [−5, 5].
pub fn random_inputs(rng: &mut Rng, n: usize) -> InputValues {
    InputValues::new()
        .with(Q, rng.vec(n, -std::f64::consts::PI, std::f64::consts::PI))
        .with(Qd, rng.vec(n, -2.0, 2.0))
        .with(Qdd, rng.vec(n, -2.0, 2.0))
        .with(Tau, rng.vec(n, -5.0, 5.0))
        .with(QdR, rng.vec(n, -2.0, 2.0))
        .with(QddR, rng.vec(n, -2.0, 2.0))
}

/// A random state of `model`: [`random_inputs`] for a fixed base; on a free-flying base, `q`
/// starts with a position in [−1, 1]³ and a random unit quaternion (x, y, z, w), and the
/// velocity-like vectors have NV entries.
pub fn random_inputs_for(rng: &mut Rng, model: &Model) -> InputValues {
    if !model.is_floating() {
        return random_inputs(rng, model.dof());
    }
    let mut q = rng.vec(3, -1.0, 1.0);
    let quat = rng.normal_vec(4);
    let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
    q.extend(quat.iter().map(|x| x / norm));
    q.extend(rng.vec(model.dof(), -std::f64::consts::PI, std::f64::consts::PI));
    let nv = model.nv();
    InputValues::new()
        .with(Q, q)
        .with(Qd, rng.vec(nv, -2.0, 2.0))
        .with(Qdd, rng.vec(nv, -2.0, 2.0))
        .with(Tau, rng.vec(nv, -5.0, 5.0))
        .with(QdR, rng.vec(nv, -2.0, 2.0))
        .with(QddR, rng.vec(nv, -2.0, 2.0))
}

/// The inertia of a solid box of mass `m` and sides `dims` centred at `com`, its axes rotated
/// by `rpy`.
pub fn box_inertia(
    m: f64,
    com: [f64; 3],
    dims: [f64; 3],
    rpy: [f64; 3],
) -> dynctl_runtime::spatial::Inertia<f64> {
    let [x, y, z] = dims.map(|d| d * d);
    let i = [
        m * (y + z) / 12.0,
        m * (x + z) / 12.0,
        m * (x + y) / 12.0,
        0.0,
        0.0,
        0.0,
    ];
    body_inertia(m, com, rpy_matrix(rpy), i)
}

/// A random valid rigid-body inertia.
pub fn random_inertia(rng: &mut Rng) -> dynctl_runtime::spatial::Inertia<f64> {
    let m = rng.uniform(0.3, 5.0);
    let com = [
        rng.uniform(-0.2, 0.2),
        rng.uniform(-0.2, 0.2),
        rng.uniform(-0.2, 0.2),
    ];
    let dims = [
        rng.uniform(0.05, 0.5),
        rng.uniform(0.05, 0.5),
        rng.uniform(0.05, 0.5),
    ];
    let rpy = [
        rng.uniform(-3.0, 3.0),
        rng.uniform(-3.0, 3.0),
        rng.uniform(-3.0, 3.0),
    ];
    box_inertia(m, com, dims, rpy)
}

fn pose(rot: Mat3<f64>, trans: [f64; 3]) -> Pose<f64> {
    Pose {
        rot,
        trans: Vec3(trans),
    }
}

/// Appends a joint `joint{i}` moving the body `link{i}` (and a frame at its body's origin) and
/// returns its index `i`.
pub fn add_joint(
    m: &mut Model,
    parent: Option<usize>,
    kind: JointKind,
    axis: [f64; 3],
    placement: Pose<f64>,
    inertia: dynctl_runtime::spatial::Inertia<f64>,
) -> usize {
    let i = m.joints.len();
    let joint = Joint {
        body: format!("link{i}"),
        ..tree_support::joint(&format!("joint{i}"), parent, kind, axis, placement, inertia)
    };
    push_joint(m, joint)
}

/// A planar 2R arm in the x–z plane (axes along y), unit links with point-like masses.
pub fn planar_2r() -> (Model, usize) {
    let mut m = empty_model("planar_2r");
    let i1 = box_inertia(1.0, [0.5, 0.0, 0.0], [1.0, 0.05, 0.05], [0.0; 3]);
    let j0 = add_joint(
        &mut m,
        None,
        JointKind::Revolute,
        [0.0, 1.0, 0.0],
        Pose::identity(),
        i1,
    );
    let i2 = box_inertia(0.7, [0.4, 0.0, 0.0], [0.8, 0.05, 0.05], [0.0; 3]);
    let j1 = add_joint(
        &mut m,
        Some(j0),
        JointKind::Revolute,
        [0.0, 1.0, 0.0],
        pose(Mat3::identity(), [1.0, 0.0, 0.0]),
        i2,
    );
    let tip = add_frame(&mut m, "tool", j1, pose(Mat3::identity(), [0.8, 0.0, 0.0]));
    (m, tip)
}

/// A serial arm from standard DH rows `(d, a, α)` (joint i turns about z of frame i−1), with
/// per-link mass, centre of mass and principal inertias about it given in the DH frame i.
/// Returns the model and the tool frame (DH frame n).
pub fn dh_arm(
    name: &str,
    dh: &[(f64, f64, f64)],
    masses: &[f64],
    coms: &[[f64; 3]],
    inertias: &[[f64; 3]],
) -> (Model, usize) {
    let mut m = empty_model(name);
    let mut parent = None;
    let mut placement = Pose::identity();
    for (k, &(d, a, alpha)) in dh.iter().enumerate() {
        // Body k is frame k−1 rotated by θ_k; DH frame k = body k · Tz(d) Tx(a) Rx(α).
        let to_dh = pose(rpy_matrix([alpha, 0.0, 0.0]), [a, 0.0, d]);
        let com = to_dh.act_point(Vec3(coms[k])).0;
        let [ixx, iyy, izz] = inertias[k];
        let inertia = body_inertia(masses[k], com, to_dh.rot, [ixx, iyy, izz, 0.0, 0.0, 0.0]);
        let j = add_joint(
            &mut m,
            parent,
            JointKind::Revolute,
            [0.0, 0.0, 1.0],
            placement,
            inertia,
        );
        parent = Some(j);
        placement = to_dh;
    }
    let tip = add_frame(&mut m, "tool", dh.len() - 1, placement);
    (m, tip)
}

/// The UR5 (standard DH of Universal Robots; masses and centres of mass of ur_description).
pub fn ur5() -> (Model, usize) {
    let dh = [
        (0.089159, 0.0, FRAC_PI_2),
        (0.0, -0.425, 0.0),
        (0.0, -0.39225, 0.0),
        (0.10915, 0.0, FRAC_PI_2),
        (0.09465, 0.0, -FRAC_PI_2),
        (0.0823, 0.0, 0.0),
    ];
    let masses = [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879];
    let coms = [
        [0.0, -0.02561, 0.00193],
        [0.2125, 0.0, 0.11336],
        [0.15, 0.0, 0.0265],
        [0.0, -0.0018, 0.01634],
        [0.0, 0.0018, 0.01634],
        [0.0, 0.0, -0.001159],
    ];
    let inertias = [
        [0.0103, 0.0103, 0.00666],
        [0.2269, 0.2269, 0.0151],
        [0.0312, 0.0312, 0.004095],
        [0.0026, 0.0026, 0.0022],
        [0.0026, 0.0026, 0.0022],
        [0.000084, 0.000084, 0.000132],
    ];
    dh_arm("ur5", &dh, &masses, &coms, &inertias)
}

/// The PUMA 560 (Corke's standard DH and Armstrong's dynamics).
pub fn puma560() -> (Model, usize) {
    let dh = [
        (0.0, 0.0, FRAC_PI_2),
        (0.0, 0.4318, 0.0),
        (0.15005, 0.0203, -FRAC_PI_2),
        (0.4318, 0.0, FRAC_PI_2),
        (0.0, 0.0, -FRAC_PI_2),
        (0.0, 0.0, 0.0),
    ];
    let masses = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09];
    let coms = [
        [0.0, 0.0, 0.0],
        [-0.3638, 0.006, 0.2275],
        [-0.0203, -0.0141, 0.070],
        [0.0, 0.019, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.032],
    ];
    let inertias = [
        [0.0, 0.35, 0.0],
        [0.13, 0.524, 0.539],
        [0.066, 0.086, 0.0125],
        [1.8e-3, 1.3e-3, 1.8e-3],
        [0.3e-3, 0.4e-3, 0.3e-3],
        [0.15e-3, 0.15e-3, 0.04e-3],
    ];
    dh_arm("puma560", &dh, &masses, &coms, &inertias)
}

/// A 7-DoF arm with the Franka Panda's modified-DH kinematics and random full inertias.
pub fn panda_like(seed: u64) -> (Model, usize) {
    let mut rng = Rng::new(seed);
    // (a, d, α) of Craig's convention: placement_i = Rx(α) Tx(a) Tz(d), then Rz(q_i).
    let mdh = [
        (0.0, 0.333, 0.0),
        (0.0, 0.0, -FRAC_PI_2),
        (0.0, 0.316, FRAC_PI_2),
        (0.0825, 0.0, FRAC_PI_2),
        (-0.0825, 0.384, -FRAC_PI_2),
        (0.0, 0.0, FRAC_PI_2),
        (0.088, 0.0, FRAC_PI_2),
    ];
    let mut m = empty_model("panda_like");
    let mut parent = None;
    for &(a, d, alpha) in &mdh {
        let rot = rpy_matrix([alpha, 0.0, 0.0]);
        let trans = [a, -alpha.sin() * d, alpha.cos() * d].map(dynctl_runtime::model::snap);
        let inertia = random_inertia(&mut rng);
        parent = Some(add_joint(
            &mut m,
            parent,
            JointKind::Revolute,
            [0.0, 0.0, 1.0],
            pose(rot, trans),
            inertia,
        ));
    }
    let tip = add_frame(
        &mut m,
        "flange",
        6,
        pose(Mat3::identity(), [0.0, 0.0, 0.107]),
    );
    (m, tip)
}

/// A small tree: a revolute root, two branches (one with a prismatic joint), off-axis joints.
pub fn small_tree(seed: u64) -> (Model, usize) {
    let mut rng = Rng::new(seed);
    let mut m = empty_model("small_tree");
    let r = |rng: &mut Rng| {
        pose(
            rpy_matrix([rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.3]),
            [0.1, 0.2, 0.3],
        )
    };
    let j0 = add_joint(
        &mut m,
        None,
        JointKind::Revolute,
        [0.0, 0.0, 1.0],
        Pose::identity(),
        random_inertia(&mut rng),
    );
    let p = r(&mut rng);
    let j1 = add_joint(
        &mut m,
        Some(j0),
        JointKind::Revolute,
        [1.0, 0.0, 0.0],
        p,
        random_inertia(&mut rng),
    );
    let p = r(&mut rng);
    let s = 1.0 / 3f64.sqrt();
    let j2 = add_joint(
        &mut m,
        Some(j1),
        JointKind::Prismatic,
        [s, s, s],
        p,
        random_inertia(&mut rng),
    );
    let p = r(&mut rng);
    let j3 = add_joint(
        &mut m,
        Some(j0),
        JointKind::Revolute,
        [0.0, 1.0, 0.0],
        p,
        random_inertia(&mut rng),
    );
    let p = r(&mut rng);
    let j4 = add_joint(
        &mut m,
        Some(j3),
        JointKind::Revolute,
        [0.6, 0.0, 0.8],
        p,
        random_inertia(&mut rng),
    );
    let _ = j2;
    let tip = add_frame(&mut m, "hand", j4, pose(Mat3::identity(), [0.0, 0.0, 0.2]));
    (m, tip)
}

/// A humanoid-like tree: a 3-DoF torso carrying four 7-DoF Panda-like arms (31 DoF).
pub fn big_tree(seed: u64) -> (Model, usize) {
    let mut rng = Rng::new(seed);
    let mut m = empty_model("big_tree");
    let mut parent = None;
    for axis in [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]] {
        let p = pose(Mat3::identity(), [0.0, 0.0, 0.2]);
        parent = Some(add_joint(
            &mut m,
            parent,
            JointKind::Revolute,
            axis,
            p,
            random_inertia(&mut rng),
        ));
    }
    let torso = parent;
    let (arm, _) = panda_like(seed ^ 0x55);
    let mut tip = 0;
    for k in 0..4 {
        let yaw = k as f64 * FRAC_PI_2;
        let mount = pose(
            rpy_matrix([FRAC_PI_2, 0.0, yaw]),
            [0.2 * yaw.cos(), 0.2 * yaw.sin(), 0.1].map(dynctl_runtime::model::snap),
        );
        let mut parent = torso;
        for (i, j) in arm.joints.iter().enumerate() {
            let placement = if i == 0 {
                mount.compose(&j.placement)
            } else {
                j.placement
            };
            parent = Some(add_joint(
                &mut m,
                parent,
                j.kind,
                j.axis,
                placement,
                random_inertia(&mut rng),
            ));
        }
        tip = add_frame(
            &mut m,
            &format!("hand{k}"),
            parent.unwrap_or(0),
            pose(Mat3::identity(), [0.0, 0.0, 0.1]),
        );
    }
    (m, tip)
}

/// The numeric value of function `f` by `method`: the registry's composition on f64, on the
/// model as given (the tracer traces it on the regrouped model).
pub fn reference(
    model: &Model,
    tip: usize,
    f: Function,
    method: Method,
    x: &InputValues,
) -> Vec<f64> {
    reference_over(model, (tip, &[]), f, method, x)
}

/// [`reference`] with `frames` (indices into `model.frames`) for the functions over every
/// frame (`frames_dynamics_terms`).
pub fn reference_over(
    model: &Model,
    (tip, frames): (usize, &[usize]),
    f: Function,
    method: Method,
    x: &InputValues,
) -> Vec<f64> {
    // The base columns only for the base functions (finding them stacks many regressors).
    let base = (f.spec().group == dynctl_runtime::registry::Group::BaseRegressor)
        .then(|| dynctl_runtime::BaseParameters::of(model));
    let columns = base.as_ref().map_or(&[][..], |b| b.independent());
    let dims = Dims::of(model)
        .with_base(columns.len())
        .with_frames(frames.len());
    let args: Vec<&[f64]> = f.spec().inputs.iter().map(|&k| x.vector(k)).collect();
    let mut blocks: Vec<Vec<f64>> = f.blocks(&dims).iter().map(|b| vec![0.0; b.len()]).collect();
    let mut out: Vec<&mut [f64]> = blocks.iter_mut().map(|b| b.as_mut_slice()).collect();
    let cx = Context {
        base: columns,
        frames,
        ..Context::new(model, tip)
    };
    f.evaluate::<f64, Dynamic>(method, &cx, &Inputs::new(f.spec().inputs, &args), &mut out);
    blocks.concat()
}

/// The largest error of `got` against `want`, relative to max(1, max |want|).
pub fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

/// Checks every function of `set` against the numeric algorithms at `states` random states;
/// returns the worst relative error seen.
pub fn check_against_numeric(
    model: &Model,
    set: &FunctionSet,
    seed: u64,
    states: usize,
    tol: f64,
) -> f64 {
    let mut rng = Rng::new(seed);
    let mut worst = 0.0f64;
    for _ in 0..states {
        let x = random_inputs_for(&mut rng, model);
        for f in &set.functions {
            let got = set.eval(f, &x);
            let method = f.method.unwrap_or(Method::Direct);
            // A per-frame function is traced for its frame.
            let tip = f.frame.map_or(set.tip, |k| set.frames[k].0);
            let frames: Vec<usize> = set.frames.iter().map(|f| f.0).collect();
            let want = reference_over(model, (tip, &frames), f.function, method, &x);
            let e = rel_err(&got, &want);
            assert!(
                e <= tol,
                "{}: {} differs from the numeric algorithm by {e:e} (relative) at {x:?}",
                model.name,
                f.name
            );
            worst = worst.max(e);
        }
    }
    worst
}
