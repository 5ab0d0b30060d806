//! Random kinematic trees (up to 12 joints, random axes, placements, joint kinds and valid
//! inertias): every traced function equals the numeric algorithm.

use crate::sym_support;

use dynctl_codegen::trace::{trace, trace_with, TraceOptions};
use dynctl_runtime::model::rpy_matrix;
use dynctl_runtime::spatial::{Pose, Vec3};
use dynctl_runtime::JointKind;
use proptest::prelude::*;
use sym_support::*;

/// One random joint: parent choice, kind, axis, placement, inertia.
#[derive(Clone, Debug)]
struct JointSpec {
    parent: f64,
    prismatic: bool,
    axis: usize,
    dir: [f64; 3],
    rpy: [f64; 3],
    trans: [f64; 3],
    inertia_seed: u64,
}

fn joint_spec() -> impl Strategy<Value = JointSpec> {
    (
        0.0..1.0f64,
        prop::bool::weighted(0.25),
        0usize..4,
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-3.2..3.2f64),
        prop::array::uniform3(-0.5..0.5f64),
        any::<u64>(),
    )
        .prop_map(
            |(parent, prismatic, axis, dir, rpy, trans, inertia_seed)| JointSpec {
                parent,
                prismatic,
                axis,
                dir,
                rpy,
                trans,
                inertia_seed,
            },
        )
}

fn build(specs: &[JointSpec], tip_choice: f64) -> (dynctl_runtime::Model, usize) {
    let mut m = empty_model("random_tree");
    for (i, s) in specs.iter().enumerate() {
        // Parent: the base (a quarter of the time for later joints) or a random earlier body.
        let parent = if i == 0 || s.parent < 0.2 {
            None
        } else {
            Some(((s.parent - 0.2) / 0.8 * i as f64) as usize % i)
        };
        let axis = match s.axis {
            a @ 0..=2 => {
                let mut v = [0.0; 3];
                v[a] = if s.dir[a] < 0.0 { -1.0 } else { 1.0 };
                v
            }
            _ => {
                let d = Vec3(s.dir);
                let n = d.dot(d).sqrt();
                if n < 1e-3 {
                    [0.0, 0.0, 1.0]
                } else {
                    d.scale(1.0 / n).0
                }
            }
        };
        let kind = if s.prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        let placement = Pose {
            rot: rpy_matrix(s.rpy),
            trans: Vec3(s.trans),
        };
        let inertia = random_inertia(&mut sym_support::Rng::new(s.inertia_seed));
        add_joint(&mut m, parent, kind, axis, placement, inertia);
    }
    let last = specs.len() - 1;
    add_frame(
        &mut m,
        "tool",
        last,
        Pose {
            rot: rpy_matrix([0.3, 0.2, 0.1]),
            trans: Vec3([0.1, 0.0, 0.05]),
        },
    );
    let tip = ((tip_choice * m.frames.len() as f64) as usize).min(m.frames.len() - 1);
    (m, tip)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn traced_functions_equal_the_numeric_algorithms(
        specs in prop::collection::vec(joint_spec(), 1..=12),
        tip_choice in 0.0..1.0f64,
        seed in any::<u64>(),
    ) {
        let (model, tip) = build(&specs, tip_choice);
        prop_assert!(model.validate().is_ok());
        let set = trace(&model, tip).expect("valid model traces");
        // Relative to the largest entry of each function's output.
        check_against_numeric(&model, &set, seed, 3, 1e-12);
        // Regrouping never changes the values.
        let plain = trace_with(&model, tip, TraceOptions {
                regroup: false,
                ..TraceOptions::default()
            }).expect("traces");
        check_against_numeric(&model, &plain, seed ^ 1, 1, 1e-12);
    }
}
