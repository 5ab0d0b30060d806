//! The generic algorithms traced on a free-flying-base model (`Root::FreeFlyer`): every
//! function of the `RobotModel` and `FramesModel` groups — and both methods of `q̈` and `M⁻¹` —
//! evaluated as a graph equals the numeric algorithm, so the tracer records the floating-base
//! root (the quaternion's polynomial rotation, the joints' `Sin(7 + i)` / `Cos(7 + i)` leaves
//! of the full `q`) as the runtime computes it. Operation counts are printed with
//! `--nocapture`. (Traced without regrouping: `regroup_inertias` knows only fixed bases.)

use crate::sym_support;

use dynctl_codegen::trace::{trace_with, TraceOptions};
use dynctl_runtime::registry::{Function, Group, InputKind::*, Method};
use dynctl_runtime::Root;
use sym_support::*;

/// Agreement of a graph with the numeric algorithm (rounding differs by the folded constants).
const TOL: f64 = 1e-10;

#[test]
fn traced_floating_functions_equal_the_algorithms() {
    for seed in [3, 8] {
        let (mut model, tip) = small_tree(seed);
        let mut rng = Rng::new(seed);
        model.root = Root::FreeFlyer {
            inertia: random_inertia(&mut rng),
        };
        let frames: Vec<usize> = (0..model.frames.len()).collect();
        let options = TraceOptions {
            regroup: false,
            groups: vec![Group::Robot, Group::Frames],
            frames: frames.clone(),
        };
        let set = trace_with(&model, tip, options).expect("a traceable model");
        let (nq, nv) = (model.nq(), model.nv());
        for _ in 0..3 {
            let mut x = random_inputs(&mut rng, nv);
            // q: a base position, a unit quaternion, then the joints.
            let mut q: Vec<f64> = rng.vec(nq, -3.0, 3.0);
            let norm = q[3..7].iter().map(|c| c * c).sum::<f64>().sqrt();
            q[3..7].iter_mut().for_each(|c| *c /= norm);
            x.set(Q, q);
            for f in &set.functions {
                let tip = match f.frame {
                    Some(k) => frames[k],
                    None => set.tip,
                };
                let got = set.eval(f, &x);
                let methods: &[Method] = match f.function {
                    Function::ForwardDynamics | Function::MassMatrixInverse => {
                        f.function.spec().methods
                    }
                    _ => &[f.method.unwrap_or(Method::Direct)],
                };
                for &method in methods {
                    let want = reference_over(&model, (tip, &frames), f.function, method, &x);
                    let e = rel_err(&got, &want);
                    assert!(e <= TOL, "{} ({method:?}, frame {tip}): {e:e}", f.name);
                }
            }
        }
        for f in set.functions.iter().filter(|f| f.frame.is_none()) {
            println!(
                "{} ({} joints): {} {:?}",
                model.name,
                model.dof(),
                f.name,
                set.op_counts(f)
            );
        }
    }
}
