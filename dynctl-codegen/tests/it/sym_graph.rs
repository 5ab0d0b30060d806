//! Unit tests of the expression graph: folding rules, canonical ordering, sin² + cos²,
//! sessions, dead-node removal, critical paths, evaluation and differentiation.

use dynctl_codegen::sym::{
    Graph, InputKind, InputValues, Node, Recorder, Sym, CRITICAL_PATH_WEIGHT, DIV_COST,
};
use dynctl_runtime::Real;

fn with_q<R>(n: usize, f: impl FnOnce(&Recorder, &[Sym]) -> R) -> (R, Graph) {
    let rec = Recorder::start();
    let q = rec.inputs(InputKind::Q, n);
    let r = f(&rec, &q);
    (r, rec.finish())
}

#[test]
fn constants_fold() {
    let ((a, b, c, d), g) = with_q(0, |rec, _| {
        let two = Sym::from_f64(2.0);
        let three = Sym::from_f64(3.0);
        (
            rec.node(two * three + two),
            rec.node(three / two - two),
            rec.node(Sym::from_f64(0.0).sin_cos().1),
            rec.node(-(-three)),
        )
    });
    assert_eq!(g.const_value(a), Some(8.0));
    assert_eq!(g.const_value(b), Some(-0.5));
    assert_eq!(g.const_value(c), Some(1.0));
    assert_eq!(g.const_value(d), Some(3.0));
    // Only 0, 1 and the constants used: no operation nodes.
    assert_eq!(g.op_counts(&[a, b, c, d]).total(), 0);
}

#[test]
fn identities_vanish() {
    let (ids, g) = with_q(2, |rec, q| {
        let (x, y) = (q[0], q[1]);
        let (z, o) = (Sym::zero(), Sym::one());
        let m1 = Sym::from_f64(-1.0);
        vec![
            (rec.node(x * z), Graph::ZERO),
            (rec.node(z * x), Graph::ZERO),
            (rec.node(x * o), rec.node(x)),
            (rec.node(o * x), rec.node(x)),
            (rec.node(x + z), rec.node(x)),
            (rec.node(z + x), rec.node(x)),
            (rec.node(x - z), rec.node(x)),
            (rec.node(x / o), rec.node(x)),
            (rec.node(-(-x)), rec.node(x)),
            (rec.node(x - x), Graph::ZERO),
            (rec.node(z / y), Graph::ZERO),
            (rec.node(y / y), Graph::ONE),
            (rec.node(m1 * x), rec.node(-x)),
            (rec.node(z - x), rec.node(-x)),
            (rec.node(x + (-y)), rec.node(x - y)),
            (rec.node(x - (-y)), rec.node(x + y)),
            (rec.node(-(x - y)), rec.node(y - x)),
            (rec.node((-x) * (-y)), rec.node(x * y)),
            (rec.node((-x) * y), rec.node(-(x * y))),
        ]
    });
    for (k, (got, want)) in ids.iter().enumerate() {
        assert_eq!(
            got,
            want,
            "rule {k}: {:?} vs {:?}",
            g.node(*got),
            g.node(*want)
        );
    }
}

#[test]
fn negation_is_pushed_into_constants() {
    let ((a, b, c), g) = with_q(1, |rec, q| {
        let x = q[0];
        let three = Sym::from_f64(3.0);
        (
            rec.node(-(three * x)),
            rec.node(three * (-x)),
            rec.node(Sym::from_f64(2.0) * (three * x)),
        )
    });
    assert_eq!(a, b);
    match g.node(a) {
        Node::Mul(p, r) => {
            let (c, other) = if g.const_value(p).is_some() {
                (p, r)
            } else {
                (r, p)
            };
            assert_eq!(g.const_value(c), Some(-3.0));
            assert_eq!(g.node(other), Node::Input(InputKind::Q, 0));
        }
        other => panic!("expected (−3)·q0, got {other:?}"),
    }
    // c₁(c₂x) folds to one multiplication.
    assert_eq!(g.op_counts(&[c]).mul, 1);
}

#[test]
fn division_by_constant_is_multiplication() {
    let (a, g) = with_q(1, |rec, q| rec.node(q[0] / Sym::from_f64(4.0)));
    let c = g.op_counts(&[a]);
    assert_eq!((c.div, c.mul), (0, 1));
}

#[test]
fn commutative_operands_are_canonical() {
    let ((ab, ba, s1, s2), g) = with_q(3, |rec, q| {
        let (a, b, c) = (q[0], q[1], q[2]);
        (
            rec.node(a * b),
            rec.node(b * a),
            rec.node((a + b) * c),
            rec.node(c * (b + a)),
        )
    });
    assert_eq!(ab, ba);
    assert_eq!(s1, s2);
    // a·b, a+b, (a+b)·c: three operation nodes.
    assert_eq!(g.op_counts(&[ab, s1]).total(), 3);
}

#[test]
fn sin_cos_are_shared_leaves_and_pythagoras_folds() {
    let ((s, c, one, one_rev, not_one), g) = with_q(2, |rec, q| {
        let (s0, c0) = q[0].sin_cos();
        assert_eq!((s0, c0), q[0].sin_cos());
        let (s1, c1) = q[1].sin_cos();
        (
            rec.node(s0),
            rec.node(c0),
            rec.node(s0 * s0 + c0 * c0),
            rec.node(c1 * c1 + s1 * s1),
            rec.node(s0 * s0 + c1 * c1),
        )
    });
    assert_eq!(g.node(s), Node::Sin(0));
    assert_eq!(g.node(c), Node::Cos(0));
    assert_eq!(one, Graph::ONE);
    assert_eq!(one_rev, Graph::ONE);
    let counts = g.op_counts(&[not_one]);
    assert_eq!((counts.add, counts.mul, counts.sin_cos), (1, 2, 2));
}

#[test]
fn dead_nodes_are_removed() {
    let ((keep, _drop), g) = with_q(2, |rec, q| {
        let (a, b) = (q[0], q[1]);
        let shared = a * b;
        let keep = shared + a;
        let drop = (shared - b) * (a.sin_cos().0 + b);
        (rec.node(keep), rec.node(drop))
    });
    let before = g.len();
    let (h, out) = g.compact(&[keep]);
    // 0, 1, q0, q1, q0·q1, q0·q1 + q0.
    assert_eq!(h.len(), 6, "{:?}", h.nodes());
    assert!(h.len() < before);
    let x = InputValues::new().with(InputKind::Q, vec![0.7, -1.3]);
    assert_eq!(h.eval(&out, &x), g.eval(&[keep], &x));
    assert_eq!(h.eval(&out, &x)[0], 0.7 * -1.3 + 0.7);
    // Topological order: every operand comes before its user.
    let order = h.topo_order(&out);
    for (k, id) in order.iter().enumerate() {
        for op in h.node(*id).operands() {
            assert!(order[..k].contains(&op));
        }
    }
    let uses = h.use_counts(&out);
    assert_eq!(uses[out[0].index()], 1);
    assert_eq!(uses[h.input_id(InputKind::Q, 0).index()], 2);
}

/// The same sum of four products as a chain and as a balanced tree: equal operation counts,
/// critical paths 4 and 3 (one division more adds `DIV_COST`), and the choice cost tells them
/// apart by the weight per step.
#[test]
fn critical_path_is_the_longest_dependent_chain() {
    let ((chain, tree, divided), g) = with_q(8, |rec, q| {
        let p: Vec<Sym> = (0..4).map(|k| q[2 * k] * q[2 * k + 1]).collect();
        let chain = ((p[0] + p[1]) + p[2]) + p[3];
        let tree = (p[0] + p[1]) + (p[2] + p[3]);
        (rec.node(chain), rec.node(tree), rec.node(chain / q[0]))
    });
    assert_eq!(g.op_counts(&[chain]), g.op_counts(&[tree]));
    assert_eq!(g.critical_path(&[chain]), 4);
    assert_eq!(g.critical_path(&[tree]), 3);
    assert_eq!(g.critical_path(&[divided]), 4 + DIV_COST);
    assert_eq!(g.critical_path(&[chain, tree]), 4);
    let extra = g.choice_cost(&[chain]) - g.choice_cost(&[tree]);
    assert_eq!(extra, CRITICAL_PATH_WEIGHT);
}

trait InputId {
    fn input_id(&self, k: InputKind, i: u32) -> dynctl_codegen::sym::NodeId;
}
impl InputId for Graph {
    fn input_id(&self, k: InputKind, i: u32) -> dynctl_codegen::sym::NodeId {
        let pos = self
            .nodes()
            .iter()
            .position(|n| *n == Node::Input(k, i))
            .expect("input present");
        dynctl_codegen::sym::NodeId(pos as u32)
    }
}

#[test]
fn derivatives_match_finite_differences() {
    // f = sin(q0)·q1² / (2 + cos q0) − q0 / (1 + q1²) + qd0·q1
    let (f, mut g) = with_q(2, |rec, q| {
        let (s, c) = q[0].sin_cos();
        let two = Sym::from_f64(2.0);
        let qd0 = rec.input(InputKind::Qd, 0);
        let v = s * q[1] * q[1] / (two + c) - q[0] / (Sym::one() + q[1] * q[1]) + qd0 * q[1];
        rec.node(v)
    });
    let x = InputValues::new()
        .with(InputKind::Q, vec![0.4, -0.9])
        .with(InputKind::Qd, vec![1.7]);
    for (kind, i) in [
        (InputKind::Q, 0),
        (InputKind::Q, 1),
        (InputKind::Qd, 0),
        (InputKind::Tau, 0),
    ] {
        let d = g.derivative(&[f], kind, i);
        let exact = g.eval(&d, &x)[0];
        let h = 1e-6;
        let mut xp = x.clone();
        let mut xm = x.clone();
        let fd = if matches!(kind, InputKind::Tau) {
            0.0
        } else {
            xp.vector_mut(kind)[i] += h;
            xm.vector_mut(kind)[i] -= h;
            (g.eval(&[f], &xp)[0] - g.eval(&[f], &xm)[0]) / (2.0 * h)
        };
        assert!(
            (exact - fd).abs() < 1e-7 * (1.0 + fd.abs()),
            "{kind:?}[{i}]: {exact} vs {fd}"
        );
    }
    assert!(g.derivative(&[f], InputKind::Tau, 0)[0] == Graph::ZERO);
}

#[test]
fn derivative_memoises_shared_nodes() {
    // A chain x_{k+1} = x_k · x_k: the derivative must stay linear in the chain length.
    let (top, mut g) = with_q(1, |rec, q| {
        let mut x = q[0].sin_cos().0;
        for _ in 0..200 {
            x = x * x + q[0];
        }
        rec.node(x)
    });
    let before = g.len();
    let d = g.derivative(&[top], InputKind::Q, 0);
    assert!(g.len() - before < 200 * 5, "{} new nodes", g.len() - before);
    assert!(g.op_counts(&d).total() < 200 * 6);
}

#[test]
#[should_panic(expected = "two sessions mixed")]
fn mixing_sessions_panics() {
    let outer = Recorder::start();
    let a = outer.input(InputKind::Q, 0);
    let inner = Recorder::start();
    let b = inner.input(InputKind::Q, 0);
    let _ = a + b;
}

#[test]
#[should_panic(expected = "outside a recording session")]
fn handles_outlive_their_session_loudly() {
    let rec = Recorder::start();
    let a = rec.input(InputKind::Q, 0);
    drop(rec.finish());
    let _ = a * a;
}

#[test]
fn sessions_nest_and_resume() {
    let outer = Recorder::start();
    let a = outer.input(InputKind::Q, 0);
    let sq = a * a;
    {
        let inner = Recorder::start();
        let b = inner.input(InputKind::Q, 0);
        assert_ne!(b.session(), a.session());
        let g = inner.finish();
        assert_eq!(g.len(), 3);
    }
    let id = outer.node(sq + a);
    let g = outer.finish();
    let rec = Recorder::resume(g);
    let s = rec.sym(id).expect("node exists");
    let id2 = rec.node(s * Sym::from_f64(2.0));
    let g = rec.finish();
    let x = InputValues::new().with(InputKind::Q, vec![3.0]);
    assert_eq!(g.eval(&[id, id2], &x), vec![12.0, 24.0]);
}
