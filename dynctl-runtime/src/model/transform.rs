//! Model transforms: models with the same dynamics as another, for tracing.

use super::{JointKind, Model, Root};
use crate::spatial::{Inertia, Sym3, Vec3};

/// Relative size below which a parameter left on a body after regrouping is an exact zero
/// (what remains of a parameter that moved entirely is rounding of the order of ε).
const REGROUP_ZERO: f64 = 1e-15;

/// A dynamically equivalent model with fewer nonzero inertial parameters (the regrouping
/// step of base-parameter identification, Khalil & Kleinfinger).
///
/// The algorithms are linear in the inertial parameters, and some parameters of body `j` move
/// exactly like parameters of its parent:
/// - revolute joint, axis `k` through the body origin: anything on the axis line, i.e. any
///   `(m, μ k, σ (1 − k kᵀ))` (mass, first moment along `k`, and an axial second moment). All
///   the mass, the first moment along `k` and, for an axis-aligned `k`, one transverse
///   diagonal entry of `Ī` move to the parent;
/// - prismatic joint: the body turns with its parent, so all of `Ī` moves.
///
/// Moved parameters are added to the parent (through the joint placement), at a root joint to
/// a free-flying base's inertia (the base moves, so nothing is lost there), or dropped at a
/// fixed base. Processing from the leaves to the root moves them as far as they go. `M`, `C`,
/// `g`, inverse and forward dynamics of the result equal the original's (up to rounding);
/// kinematics do not depend on inertias. Body inertias of the result need not be physical
/// (zero mass with nonzero moments), so it is meant for tracing only: `dynctl-codegen` traces
/// the dynamics on it, `GenericModel` evaluates the same algorithms on the original.
pub fn regroup_inertias(model: &Model) -> Model {
    let mut out = model.clone();
    for j in (0..out.joints.len()).rev() {
        let joint = &out.joints[j];
        let i = joint.inertia;
        let moved = movable_part(joint.kind, joint.axis, &i);
        let left = Inertia {
            mass: i.mass - moved.mass,
            h: i.h - moved.h,
            ibar: Sym3(core::array::from_fn(|e| i.ibar.0[e] - moved.ibar.0[e])),
        };
        // Exact zeros where a parameter moved entirely.
        let scale = i.mass.abs() + i.ibar.0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let clean = |x: f64| {
            if x.abs() <= REGROUP_ZERO * scale {
                0.0
            } else {
                x
            }
        };
        let left = Inertia {
            mass: clean(left.mass),
            h: Vec3(left.h.0.map(clean)),
            ibar: Sym3(left.ibar.0.map(clean)),
        };
        let (parent, placement) = (joint.parent, joint.placement);
        out.joints[j].inertia = left;
        let add = placement.act_inertia(&moved);
        match (parent, &mut out.root) {
            (Some(p), _) => out.joints[p].inertia += add,
            (None, Root::FreeFlyer { inertia }) => *inertia += add,
            (None, Root::Fixed) => {}
        }
    }
    out
}

/// The part of body inertia `i` that moves with the parent of a joint of `kind` about or
/// along the unit `axis` (see [`regroup_inertias`]).
fn movable_part(kind: JointKind, axis: [f64; 3], i: &Inertia<f64>) -> Inertia<f64> {
    let k = Vec3(axis);
    match kind {
        JointKind::Revolute => {
            let mu = i.h.dot(k);
            // σ: a transverse diagonal entry, when k is a coordinate axis.
            let aligned = axis.iter().position(|&a| a.abs() == 1.0);
            let sigma = match aligned {
                Some(a) => i.ibar.0[(a + 1) % 3],
                None => 0.0,
            };
            let kk = [k.0[0] * k.0[0], k.0[1] * k.0[1], k.0[2] * k.0[2]];
            let off = [k.0[0] * k.0[1], k.0[0] * k.0[2], k.0[1] * k.0[2]];
            let ax = Sym3([
                sigma * (1.0 - kk[0]),
                sigma * (1.0 - kk[1]),
                sigma * (1.0 - kk[2]),
                -sigma * off[0],
                -sigma * off[1],
                -sigma * off[2],
            ]);
            Inertia {
                mass: i.mass,
                h: k.scale(mu),
                ibar: ax,
            }
        }
        JointKind::Prismatic => Inertia {
            mass: 0.0,
            h: Vec3::zero(),
            ibar: i.ibar,
        },
    }
}
