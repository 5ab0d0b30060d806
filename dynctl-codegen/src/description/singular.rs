//! Motions that move no mass: a model whose mass matrix M(q) is singular at every
//! configuration, refused unless [`ParseOptions::allow_massless`](super::ParseOptions::allow_massless).
//!
//! M(q) = Σ_b J_bᵀ I_b J_b is singular exactly when some joint velocity q̇ ≠ 0 gives every body
//! zero kinetic energy. The commonest case is a joint whose whole subtree has zero mass and
//! zero inertia (a link without `<inertial>`, or the inertial macro of a xacro file read
//! without expansion): its column of M is zero. It is not the only one: a massless link between
//! two coaxial joints lets the two turn in opposite senses while nothing moves, though each
//! joint alone moves the body beyond. A massless intermediate link followed by a massive child
//! on another axis is fine.
//!
//! The test is therefore the pivots of M's tree-structured `LᵀDL` factorisation, which the
//! articulated-body recursion computes in one backward pass (`Dᵢ = Sᵢᵀ I^A_i Sᵢ + armature`,
//! Featherstone, RBDA §7.3; ABA's `d`): Dᵢ is what joint i's motion moves when the joints below
//! it are free, and M is singular iff some Dᵢ (or the free-flying base's 6×6 articulated
//! inertia) is singular. A pivot that vanishes is set aside (the joint locked, its subtree
//! passed on rigidly), so the pass goes on and finds every such joint. The pass runs at one
//! fixed generic configuration: the pivots depend on q, and a description's zero configuration
//! is often special (axes aligned, links straight), where a model that is fine elsewhere can be
//! singular (a wrist in gimbal lock); at a generic q a pivot vanishes only if it vanishes for
//! every q. Linear in the joints.

use super::error::{Ctx, Error, ErrorKind};
use dynctl_runtime::spatial::{Inertia, Mat6};
use dynctl_runtime::{Joint, JointKind, Model, Root};

/// A pivot at or below this fraction of its joint's [`scale`] is zero: the elimination of a
/// truly singular M leaves round-off of about 1e-16 of it, while a physical design's pivot is
/// a sizeable fraction of it: at least 4e-3 over example-robot-data's URDFs and the shipped
/// robots (TIAGo's `arm_7_joint`), 0.41 along a 16,000-joint chain.
const PIVOT_RTOL: f64 = 1e-10;

/// Golden-ratio increment of the generic configuration: `frac(k φ)` is equidistributed and
/// never repeats, so no two joints get related angles (no alignment a chosen value could make).
const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// Most joint names listed in a message (the rest counted).
const LISTED: usize = 4;

/// The generic configuration the pivots are computed at: joint k at `2π frac(0.5 + kφ) − π`
/// rad (revolute) or `frac(0.5 + kφ) − 0.5` m (prismatic).
fn generic_q(model: &Model) -> Vec<f64> {
    model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let u = (0.5 + k as f64 * GOLDEN).fract();
            match j.kind {
                JointKind::Revolute => std::f64::consts::TAU * u - std::f64::consts::PI,
                JointKind::Prismatic => u - 0.5,
            }
        })
        .collect()
}

/// A joint whose pivot vanishes.
struct Singular {
    /// The joint.
    joint: usize,
    /// Whether its motion alone (the joints below it locked) moves mass: the pivot vanishes
    /// only because the joints below can move against it.
    moves_alone: bool,
}

/// What the backward pass found.
struct Pivots {
    /// Joints whose pivot vanishes, in joint order.
    singular: Vec<Singular>,
    /// The free-flying base's degenerate directions of motion (`(angular, linear)` indices).
    base: Vec<usize>,
}

/// The largest entry of the angular (rows and columns 0..3) or linear (3..6) block of `a`.
fn block_max(a: &Mat6<f64>, linear: bool) -> f64 {
    let range = if linear { 3..6 } else { 0..3 };
    let mut max = 0.0_f64;
    for r in range.clone() {
        for c in range.clone() {
            max = max.max(a.0[r][c].abs());
        }
    }
    max
}

/// The size against which joint `j`'s pivot is judged, in its units: the largest entry of the
/// block of its articulated inertia `a` its motion acts through (rotational for a revolute
/// joint, kg·m²; the mass block for a prismatic one, kg), plus its armature. A singular pivot
/// is what remains of that block's entries after the elimination, round-off of them; a
/// regular one is comparable to them. (Not the composite inertia: a long free chain's pivot is
/// rightly far smaller than the whole chain's inertia about its first joint.)
fn scale(j: &Joint, a: &Mat6<f64>) -> f64 {
    block_max(a, j.kind == JointKind::Prismatic) + j.actuator.armature
}

/// Each joint's pivot at the generic configuration, compared with its [`scale`]; then the
/// free-flying base's articulated inertia.
fn pivots(model: &Model) -> Pivots {
    let q = generic_q(model);
    let mut articulated: Vec<Mat6<f64>> = model
        .joints
        .iter()
        .map(|j| Mat6::from_inertia(&j.inertia))
        .collect();
    let mut composite: Vec<Inertia<f64>> = model.joints.iter().map(|j| j.inertia).collect();
    let mut base = match &model.root {
        Root::FreeFlyer { inertia } => Some(Mat6::from_inertia(inertia)),
        Root::Fixed => None,
    };
    let mut singular = Vec::new();
    for (i, joint) in model.joints.iter().enumerate().rev() {
        let s = joint.motion_subspace::<f64>();
        // U = I^A S ;  D = Sᵀ U + armature ;  C = Sᵀ I^c S + armature (D ≤ C)
        let u = articulated[i].mul_motion(s);
        let d = s.dot(u) + joint.actuator.armature;
        let c = s.dot(composite[i].mul_motion(s)) + joint.actuator.armature;
        let tol = PIVOT_RTOL * scale(joint, &articulated[i]);
        let mut i_art = articulated[i];
        if d <= tol {
            singular.push(Singular {
                joint: i,
                moves_alone: c > tol,
            });
        } else {
            // I^a = I^A − U Uᵀ / D
            let uu = u.to_array();
            for (r, row) in i_art.0.iter_mut().enumerate() {
                for (k, e) in row.iter_mut().enumerate() {
                    *e -= uu[r] * uu[k] / d;
                }
            }
        }
        // I^A_λ += λXᵢ* I^a ᵢX_λ ;  I^c_λ += λXᵢ I^c_i (the composite, for the message)
        let x = joint.body_pose(q[i]);
        let i_p = Mat6::from_columns(|m| x.act_force(i_art.mul_motion(x.inv_act_motion(m))));
        match (joint.parent, &mut base) {
            (Some(p), _) => {
                articulated[p] += i_p;
                let c_i = x.act_inertia(&composite[i]);
                composite[p] += c_i;
            }
            (None, Some(a)) => *a += i_p,
            (None, None) => {}
        }
    }
    singular.reverse();
    let base = base.map_or_else(Vec::new, degenerate_directions);
    Pivots { singular, base }
}

/// The directions (indices of `(angular, linear)`) in which the free-flying base's symmetric
/// positive semi-definite articulated inertia `a` is singular, by `LDLᵀ` with each vanishing
/// pivot (relative to the largest entry of its block of `a`) set aside. The linear directions
/// go first: a robot with mass resists every translation, and what is left singular is then a
/// rotation (about an axis through any point).
fn degenerate_directions(mut a: Mat6<f64>) -> Vec<usize> {
    const ORDER: [usize; 6] = [3, 4, 5, 0, 1, 2];
    let scale = [block_max(&a, false), block_max(&a, true)];
    let mut out = Vec::new();
    for (step, &k) in ORDER.iter().enumerate() {
        let d = a.0[k][k];
        if d <= PIVOT_RTOL * scale[usize::from(k >= 3)] {
            out.push(k);
            continue;
        }
        // Schur complement: a_rc −= a_rk a_kc / d over the directions after k.
        for &r in &ORDER[step + 1..] {
            let f = a.0[r][k] / d;
            for &c in &ORDER[step + 1..] {
                a.0[r][c] -= f * a.0[k][c];
            }
        }
    }
    out
}

/// `names` in backquotes, at most [`LISTED`] of them, the rest counted.
fn listed<'a>(names: impl ExactSizeIterator<Item = &'a str>) -> String {
    let total = names.len();
    let mut shown: Vec<String> = names.take(LISTED).map(|n| format!("`{n}`")).collect();
    if total > LISTED {
        shown.push(format!("{} more", total - LISTED));
    }
    shown.join(", ")
}

/// Why joint `k`'s motion moves nothing, for the message: its subtree has no mass and no
/// inertia at all, moves none about this joint's axis, or only with the joints below it
/// moving against it (`moves_alone`).
fn reason(model: &Model, k: usize, moves_alone: bool) -> String {
    let n = model.dof();
    // Parents are numbered before children: one forward pass marks the subtree.
    let mut inside = vec![false; n];
    inside[k] = true;
    for i in k + 1..n {
        inside[i] = model.joints[i].parent.is_some_and(|p| inside[p]);
    }
    let subtree: Vec<usize> = (k..n).filter(|&i| inside[i]).collect();
    let bodies = listed(subtree.iter().map(|&i| model.joints[i].body.as_str()));
    let empty = subtree
        .iter()
        .all(|&i| model.joints[i].inertia == Inertia::zero());
    if empty {
        format!("the links it moves ({bodies}) have zero mass and zero inertia")
    } else if moves_alone {
        let below = listed(subtree[1..].iter().map(|&i| model.joints[i].name.as_str()));
        format!(
            "with the joints below it ({below}) free, its motion moves nothing: they can turn \
             the links it moves ({bodies}) back (as a massless link between coaxial joints does)"
        )
    } else if model.joints[k].kind == JointKind::Prismatic {
        format!("the links it moves ({bodies}) have zero mass")
    } else {
        format!(
            "the links it moves ({bodies}) have their mass on its axis and no rotational inertia \
             about it"
        )
    }
}

/// Refuses a model with a motion that moves no mass (M(q) singular everywhere), naming the
/// first such joint (`line_of` gives a joint's line in the description) or the free-flying
/// base (`base_line`, the base link's line); under `allow_massless` accepts it with a warning.
pub(crate) fn check(
    ctx: Ctx<'_>,
    model: &Model,
    line_of: impl Fn(&str) -> Option<usize>,
    base_line: Option<usize>,
) -> Result<(), Error> {
    let found = pivots(model);
    let (line, what) = if let Some(first) = found.singular.first() {
        let joint = &model.joints[first.joint];
        let why = reason(model, first.joint, first.moves_alone);
        let mut what = format!("joint `{}`: {why}", joint.name);
        if found.singular.len() > 1 {
            let others = found.singular[1..].iter();
            let names = listed(others.map(|s| model.joints[s.joint].name.as_str()));
            what.push_str(&format!(" (so do the motions of {names})"));
        }
        (line_of(&joint.name), what)
    } else if !found.base.is_empty() {
        let motion = match (
            found.base.iter().any(|&d| d < 3),
            found.base.iter().any(|&d| d >= 3),
        ) {
            (true, true) => "rotation and translation move",
            (true, false) => "rotation moves",
            _ => "translation moves",
        };
        let what = format!(
            "free-flying base `{}`: with the joints free, its {motion} no mass or inertia in \
             some direction (a massless base link whose joint can turn the robot back, or a \
             robot without mass or rotational inertia)",
            model.base
        );
        (base_line, what)
    } else {
        return Ok(());
    };
    if ctx.policy.options.allow_massless {
        ctx.warn(
            line,
            format!(
                "{what}: accepted (allow_massless) for kinematics only; M(q) is singular, q̈ \
                 and M⁻¹ are not finite"
            ),
        );
        return Ok(());
    }
    Err(ctx.err(
        ErrorKind::Massless,
        line,
        format!(
            "{what}, so M(q) is singular and forward dynamics (q̈, M⁻¹) undefined; give the \
             links mass and inertia (a URDF `<inertial>`; a xacro inertial macro needs \
             expanding first), or set the `allow_massless` option to use the model for \
             kinematics only"
        ),
    ))
}
