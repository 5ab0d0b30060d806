//! The symbolic scalar [`Sym`] and the recording session [`Recorder`] it writes into.

use super::graph::Graph;
use super::node::{InputKind, NodeId};
use dynctl_runtime::Real;
use std::cell::RefCell;
use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};
use std::sync::atomic::{AtomicU32, Ordering};

/// A symbolic scalar: a handle to a node of the graph of the [`Recorder`] session that made it.
///
/// Arithmetic on `Sym`s records (simplified, hash-consed) nodes into the innermost active
/// session of the current thread. Every handle carries its session's id, and using a handle
/// outside its own session (in another one, or after the session finished) panics with a
/// message instead of silently reading an unrelated node. `==` compares node identity:
/// equal handles are structurally equal expressions.
///
/// A handle is 8 bytes: the node's `u32` id and the `u32` id of its session (the latter is
/// what makes mixing sessions detectable).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sym {
    node: NodeId,
    session: u32,
}

impl Sym {
    /// The node this handle refers to, in its session's graph.
    pub fn node(self) -> NodeId {
        self.node
    }

    /// The id of the session that made this handle.
    pub fn session(self) -> u32 {
        self.session
    }
}

struct Session {
    id: u32,
    graph: Graph,
}

thread_local! {
    static SESSIONS: RefCell<Vec<Session>> = const { RefCell::new(Vec::new()) };
}

static NEXT_SESSION: AtomicU32 = AtomicU32::new(1);

/// Runs `f` on the graph of the innermost session, checking that every operand belongs to it.
#[inline]
fn with_top<R>(operands: &[Sym], f: impl FnOnce(&mut Graph) -> R) -> (u32, R) {
    SESSIONS.with(|s| {
        let mut s = s.borrow_mut();
        let Some(top) = s.last_mut() else {
            panic!("dynctl Sym arithmetic outside a recording session (start a sym::Recorder)");
        };
        for o in operands {
            assert!(
                o.session == top.id,
                "dynctl Sym handles of two sessions mixed: an operand of session {} used in \
                 session {}",
                o.session,
                top.id
            );
        }
        (top.id, f(&mut top.graph))
    })
}

#[inline]
fn record(operands: &[Sym], f: impl FnOnce(&mut Graph) -> NodeId) -> Sym {
    let (session, node) = with_top(operands, f);
    Sym { node, session }
}

/// A recording session: while it lives, [`Sym`] arithmetic on this thread records into its
/// graph. Sessions nest (the innermost one records); [`finish`](Self::finish) hands the
/// graph back.
///
/// ```
/// use dynctl_codegen::sym::{InputKind, Recorder};
/// let rec = Recorder::start();
/// let q = rec.input(InputKind::Q, 0);
/// let (s, c) = dynctl_runtime::Real::sin_cos(q);
/// let one = s * s + c * c;
/// let id = rec.node(one);
/// let graph = rec.finish();
/// assert_eq!(graph.const_value(id), Some(1.0));
/// ```
pub struct Recorder {
    id: u32,
    // Sessions are thread-local: a recorder must stay on its thread.
    _not_send: PhantomData<*const ()>,
}

impl Recorder {
    /// Starts a session on an empty graph.
    pub fn start() -> Self {
        Self::resume(Graph::new())
    }

    /// Starts a session that records into an existing graph (its node ids stay valid).
    pub fn resume(graph: Graph) -> Self {
        let id = NEXT_SESSION.fetch_add(1, Ordering::Relaxed);
        SESSIONS.with(|s| s.borrow_mut().push(Session { id, graph }));
        Recorder {
            id,
            _not_send: PhantomData,
        }
    }

    fn with_graph<R>(&self, f: impl FnOnce(&mut Graph) -> R) -> R {
        SESSIONS.with(|s| {
            let mut s = s.borrow_mut();
            let session = s
                .iter_mut()
                .rev()
                .find(|x| x.id == self.id)
                .expect("a live Recorder always has its session");
            f(&mut session.graph)
        })
    }

    /// This session's id (the one its handles carry).
    pub fn id(&self) -> u32 {
        self.id
    }

    /// The symbolic input `kind[index]`.
    pub fn input(&self, kind: InputKind, index: usize) -> Sym {
        let node = self.with_graph(|g| g.input(kind, index));
        Sym {
            node,
            session: self.id,
        }
    }

    /// The symbolic inputs `kind[0..n]`.
    pub fn inputs(&self, kind: InputKind, n: usize) -> Vec<Sym> {
        (0..n).map(|i| self.input(kind, i)).collect()
    }

    /// The constant `x`.
    pub fn constant(&self, x: f64) -> Sym {
        let node = self.with_graph(|g| g.constant(x));
        Sym {
            node,
            session: self.id,
        }
    }

    /// A handle to an existing node of this session's graph, `None` if there is no such node.
    pub fn sym(&self, node: NodeId) -> Option<Sym> {
        let exists = self.with_graph(|g| g.get(node).is_some());
        exists.then_some(Sym {
            node,
            session: self.id,
        })
    }

    /// The node of a handle of this session.
    ///
    /// # Panics
    /// If `s` belongs to another session.
    pub fn node(&self, s: Sym) -> NodeId {
        assert!(
            s.session == self.id,
            "dynctl Sym handle of session {} read by session {}",
            s.session,
            self.id
        );
        s.node
    }

    /// The nodes of handles of this session (see [`node`](Self::node)).
    pub fn nodes(&self, s: &[Sym]) -> Vec<NodeId> {
        s.iter().map(|&x| self.node(x)).collect()
    }

    /// Read access to the graph recorded so far.
    pub fn inspect<R>(&self, f: impl FnOnce(&Graph) -> R) -> R {
        self.with_graph(|g| f(g))
    }

    /// Ends the session and returns its graph.
    pub fn finish(self) -> Graph {
        let g = SESSIONS.with(|s| {
            let mut s = s.borrow_mut();
            let pos = s.iter().rposition(|x| x.id == self.id);
            pos.map(|p| s.remove(p).graph)
        });
        std::mem::forget(self);
        g.unwrap_or_default()
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        // A session dropped without `finish` (e.g. on unwinding) is discarded. `try_with`:
        // the thread-local may already be gone at thread exit.
        let _ = SESSIONS.try_with(|s| {
            if let Ok(mut s) = s.try_borrow_mut() {
                if let Some(p) = s.iter().rposition(|x| x.id == self.id) {
                    s.remove(p);
                }
            }
        });
    }
}

macro_rules! binop {
    ($tr:ident, $m:ident, $atr:ident, $am:ident, $g:ident) => {
        impl $tr for Sym {
            type Output = Sym;
            #[inline]
            fn $m(self, b: Sym) -> Sym {
                record(&[self, b], |g| g.$g(self.node, b.node))
            }
        }
        impl $atr for Sym {
            #[inline]
            fn $am(&mut self, b: Sym) {
                *self = $tr::$m(*self, b);
            }
        }
    };
}
binop!(Add, add, AddAssign, add_assign, add);
binop!(Sub, sub, SubAssign, sub_assign, sub);
binop!(Mul, mul, MulAssign, mul_assign, mul);

impl Div for Sym {
    type Output = Sym;
    #[inline]
    fn div(self, b: Sym) -> Sym {
        record(&[self, b], |g| g.div(self.node, b.node))
    }
}

impl Neg for Sym {
    type Output = Sym;
    #[inline]
    fn neg(self) -> Sym {
        record(&[self], |g| g.neg(self.node))
    }
}

impl Real for Sym {
    #[inline]
    fn zero() -> Self {
        record(&[], |_| Graph::ZERO)
    }
    #[inline]
    fn one() -> Self {
        record(&[], |_| Graph::ONE)
    }
    #[inline]
    fn from_f64(x: f64) -> Self {
        record(&[], |g| g.constant(x))
    }
    /// The leaves `sin q[i]`, `cos q[i]` of a joint position (or folded constants).
    ///
    /// # Panics
    /// For any other expression: the algorithms take the sine and cosine of joint
    /// coordinates only, so anything else is a bug in an algorithm, not a user error.
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (session, pair) = with_top(&[self], |g| g.sin_cos(self.node));
        let Some((s, c)) = pair else {
            panic!("dynctl Sym: sin_cos of an expression that is not a joint position");
        };
        (Sym { node: s, session }, Sym { node: c, session })
    }
    /// Records `b + self · a` (the operand order of the unfused sum the primitives wrote).
    #[inline]
    fn mul_add(self, a: Self, b: Self) -> Self {
        b + self * a
    }
    /// Records `self · a − b`.
    #[inline]
    fn mul_sub(self, a: Self, b: Self) -> Self {
        self * a - b
    }
}
