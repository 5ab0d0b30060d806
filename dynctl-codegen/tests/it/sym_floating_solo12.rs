//! Tracing a model on a free-flying base: the traced graph of every generated function (the
//! floating model's dynamics and frames, traced on the regrouped model, and the centroidal
//! functions, on the model as described) equals the generic
//! algorithms on the model as described, at seeded random states with unit quaternions; the
//! sines and cosines are of the joint entries `q[7..]` only; the regressor and derivative groups
//! trace their floating forms.

use crate::sym_support;

use dynctl_codegen::sym::{InputKind, Node};
use dynctl_codegen::trace::{trace_with, TraceOptions};
use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_runtime::registry::Group;
use std::path::PathBuf;
use sym_support::check_against_numeric;

const TOL: f64 = 1e-12;

fn solo12() -> dynctl_runtime::Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../robots/solo12.urdf");
    let options = ParseOptions {
        floating_base: true,
        ..ParseOptions::default()
    };
    load_model_with(path, options).unwrap().model
}

#[test]
fn solo12_traced_equals_generic() {
    let model = solo12();
    let feet: Vec<usize> = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]
        .iter()
        .map(|f| model.frame_index(f).unwrap())
        .collect();
    let options = TraceOptions {
        groups: vec![Group::Robot, Group::Frames, Group::Centroidal],
        frames: feet,
        ..TraceOptions::default()
    };
    let set = trace_with(&model, model.default_tip(), options).unwrap();
    assert_eq!((set.dims.nq, set.dims.nv), (19, 18));
    let worst = check_against_numeric(&model, &set, 15, 10, TOL);
    eprintln!("solo12 (floating): worst relative error {worst:e}");
    // Only joint entries are angles; the quaternion and position are plain inputs.
    let angles: Vec<u32> = set
        .graph
        .nodes()
        .iter()
        .filter_map(|n| match n {
            Node::Sin(i) | Node::Cos(i) => Some(*i),
            _ => None,
        })
        .collect();
    assert!(!angles.is_empty());
    assert!(angles.iter().all(|i| (7..19).contains(i)), "{angles:?}");
    // The base pose enters the frames (in the world) as plain inputs q[0..7].
    let quaternion = Node::Input(InputKind::Q, 6);
    assert!(set.graph.nodes().contains(&quaternion));
}

#[test]
fn opt_in_groups_trace_their_floating_forms() {
    // The regressors and the derivatives (∂/∂q in the free flyer's tangent space) of Solo12,
    // traced (regrouped, every method, the cheapest kept) = the generic algorithms.
    let model = solo12();
    let options = TraceOptions {
        groups: vec![
            Group::Robot,
            Group::Regressor,
            Group::BaseRegressor,
            Group::Derivatives,
        ],
        ..TraceOptions::default()
    };
    let set = trace_with(&model, 0, options).unwrap();
    assert_eq!(
        (set.dims.params, set.dims.base),
        (130, 94),
        "P = 10 (12 + 1), B"
    );
    let worst = check_against_numeric(&model, &set, 16, 2, DERIVATIVES_TOL);
    eprintln!("solo12 (floating, regressors and derivatives): worst relative error {worst:e}");
}

/// The derivatives' traced and numeric evaluations round differently (long sums).
const DERIVATIVES_TOL: f64 = 1e-10;
