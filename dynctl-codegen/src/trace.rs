//! Tracing the registry's compositions on the symbolic scalar.
//!
//! [`trace`] runs [`Function::evaluate`] of `dynctl-runtime` unchanged (`T = `[`Sym`],
//! `S = `[`Dynamic`]) on symbolic inputs, for every function of the selected
//! [`Group`]s, all in one shared [`Graph`] (so the functions share `sin`/`cos` leaves and
//! subexpressions: hash-consing makes a composition traced twice the same nodes). The shared
//! graph is pruned to what some function needs.
//!
//! Output layouts are the registry's [`Function::blocks`] (each function's
//! [`parts`](TracedFunction::parts) give them with their offsets): matrices column-major, the
//! rotation of a pose row-major. Symmetric results (`M`, `M⁻¹`) have entry (i, j) and (j, i)
//! the same node. Structural zeros are the node [`Graph::ZERO`] and carry no code.
//!
//! By default every function is traced on the dynamically equivalent model of
//! [`regroup_inertias`] (same kinematics and dynamics, fewer nonzero inertial parameters),
//! while `GenericModel` evaluates the same compositions on the original model. Functions with
//! several [`Spec::methods`](dynctl_runtime::registry::Spec::methods) (`mass_matrix_inverse`,
//! `forward_dynamics`, the derivatives) are traced by each, and the cheapest is kept
//! ([`TracedFunction::method`]): least [`Graph::choice_cost`], the operations plus a weight
//! per step of the critical path.

use crate::sym::{Graph, InputKind, InputValues, NodeId, OpCounts, Recorder, Sym};
use crate::{Error, ErrorKind};
use dynctl_runtime::algorithms::{model_parameters, parameter_count};
use dynctl_runtime::model::transform::regroup_inertias;
use dynctl_runtime::registry::{Block, Context, Dims, Function, Group, Inputs, Method};
use dynctl_runtime::{Actuator, BaseParameters, Dynamic, Model, Real};
use std::collections::BTreeMap;

/// A block of consecutive outputs of a [`TracedFunction`]: the registry's [`Block`] (its name,
/// shape, element order and count) at an offset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    /// What the block is and its shape: a function's or a field's, or `translation` /
    /// `rotation` for the halves of a pose.
    pub block: Block,
    /// Index of its first output.
    pub offset: usize,
}

impl Part {
    /// Number of outputs in the block.
    pub fn len(&self) -> usize {
        self.block.len()
    }

    /// The indices of its outputs (into [`TracedFunction::outputs`]).
    pub fn range(&self) -> std::ops::Range<usize> {
        self.offset..self.offset + self.len()
    }

    /// Index of the first output of the block's value `k` (below [`Block::count`]).
    pub fn value_offset(&self, k: usize) -> usize {
        self.offset + k * self.block.rows * self.block.cols
    }

    /// Whether the block is empty (a 0-DoF model's matrices).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One traced function: its inputs, its ordered outputs in the shared graph and how they are
/// laid out.
#[derive(Clone, Debug, PartialEq)]
pub struct TracedFunction {
    /// The registry entry.
    pub function: Function,
    /// Its trait method's name.
    pub name: &'static str,
    /// Its argument vectors, in signature order (e.g. `[Q, Qd]`).
    pub inputs: &'static [InputKind],
    /// Output node ids in the [`FunctionSet::graph`], in the order described by `parts`.
    pub outputs: Vec<NodeId>,
    /// The blocks of `outputs`.
    pub parts: Vec<Part>,
    /// For functions with several candidate algorithms, the one chosen.
    pub method: Option<Method>,
    /// Every candidate algorithm that was traced and its operation counts (chosen: least
    /// [`Graph::choice_cost`], operations and critical path, the first listed on a tie); empty
    /// for functions with one algorithm.
    pub candidates: Vec<(Method, OpCounts)>,
    /// For a per-frame function ([`Function::per_frame`]), the frame it was traced for (an
    /// index into [`FunctionSet::frames`]).
    pub frame: Option<usize>,
}

impl TracedFunction {
    /// The name of its generated code: the trait method's, with `_{frame}` for a per-frame
    /// function (`frame_jacobian_1`).
    pub fn code_name(&self) -> String {
        crate::naming::code_name(self.name, self.frame)
    }
}

/// All traced functions of one model and tip, sharing one graph.
#[derive(Clone, Debug)]
pub struct FunctionSet {
    /// The model's name.
    pub robot: String,
    /// The model's sizes.
    pub dims: Dims,
    /// Degrees of freedom N.
    pub dof: usize,
    /// Index of the tip frame in `model.frames`.
    pub tip: usize,
    /// Name of the tip frame.
    pub tip_name: String,
    /// The frames of the per-frame functions: `(index in model.frames, name)`.
    pub frames: Vec<(usize, String)>,
    /// The total mass of the model's bodies (kg).
    pub total_mass: f64,
    /// The shared graph, holding only nodes some function needs.
    pub graph: Graph,
    /// The functions, in [`Function::ALL`] order.
    pub functions: Vec<TracedFunction>,
    /// Whether the functions were traced on the [`regroup_inertias`] model.
    pub regrouped: bool,
    /// The inertial parameters, base parameters and actuators of the model as described, when
    /// a regressor group was traced.
    pub parameters: Option<ParameterData>,
}

/// What the regressor groups' generated code needs besides the traced functions.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterData {
    /// The nominal π (Pinocchio's layout per body, a free-flying base's body first; the
    /// physical parameters).
    pub pi: Vec<f64>,
    /// The base parameters.
    pub base: BaseParameters,
    /// Each joint's armature and friction.
    pub actuators: Vec<Actuator>,
}

impl ParameterData {
    /// The data of `model`.
    pub fn of(model: &Model) -> Self {
        let mut pi = vec![0.0; parameter_count(model)];
        model_parameters(model, &mut pi);
        ParameterData {
            pi,
            base: BaseParameters::of(model),
            actuators: model.joints.iter().map(|j| j.actuator).collect(),
        }
    }
}

impl FunctionSet {
    /// The traced `function`, when it was traced.
    pub fn get(&self, function: Function) -> Option<&TracedFunction> {
        self.functions.iter().find(|f| f.function == function)
    }

    /// Operation counts of the live nodes of function `f`.
    pub fn op_counts(&self, f: &TracedFunction) -> OpCounts {
        self.graph.op_counts(&f.outputs)
    }

    /// Evaluates function `f` at numeric inputs (see [`Graph::eval`]).
    pub fn eval(&self, f: &TracedFunction, inputs: &InputValues) -> Vec<f64> {
        self.graph.eval(&f.outputs, inputs)
    }

    /// Function `f` alone: a graph with only its live nodes, and its outputs there.
    pub fn extract(&self, f: &TracedFunction) -> (Graph, Vec<NodeId>) {
        self.graph.compact(&f.outputs)
    }
}

/// Options of [`trace_with`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TraceOptions {
    /// Trace on the dynamically equivalent model of [`regroup_inertias`] (fewer nonzero
    /// inertial parameters, identical kinematics, `M`, `C`, `g`, `τ`, `q̈`). Default: on.
    pub regroup: bool,
    /// The groups of functions to trace. Default: [`Group::Robot`].
    pub groups: Vec<Group>,
    /// The frames (indices into `model.frames`) the per-frame functions of
    /// [`Group::Frames`] are traced for, one function each. Default: none.
    pub frames: Vec<usize>,
}

impl TraceOptions {
    /// The options that trace [`Group::Robot`], each of the opt-in `groups` with its
    /// [`companions`](Group::companions), and [`Group::Frames`] for `frames` (indices into
    /// `model.frames`) when any are listed; each group once (`generate`, `stats`).
    pub fn with_groups(groups: &[Group], frames: Vec<usize>) -> Self {
        let listed = (!frames.is_empty()).then_some(&Group::Frames);
        let mut all = vec![Group::Robot];
        for &g in groups
            .iter()
            .chain(listed)
            .flat_map(|g| std::iter::once(g).chain(g.companions()))
        {
            if !all.contains(&g) {
                all.push(g);
            }
        }
        TraceOptions {
            groups: all,
            frames,
            ..TraceOptions::default()
        }
    }

    /// The functions these options trace, in [`Function::ALL`] order: those of
    /// [`groups`](Self::groups), on a free-flying base (`floating`) only their floating forms
    /// ([`Function::on_floating_base`]). A per-frame function is one entry here, traced once
    /// per frame.
    pub fn functions(&self, floating: bool) -> Vec<Function> {
        Function::ALL
            .into_iter()
            .filter(|f| self.groups.contains(&f.spec().group))
            .filter(|f| !floating || f.on_floating_base())
            .collect()
    }
}

impl Default for TraceOptions {
    fn default() -> Self {
        TraceOptions {
            regroup: true,
            groups: vec![Group::Robot],
            frames: Vec::new(),
        }
    }
}

/// Traces every function of `model` for the tip frame `tip` (an index into `model.frames`),
/// with the default [`TraceOptions`].
///
/// Fails when the model does not validate ([`ErrorKind::InvalidModel`]), has more than
/// [`MAX_DOF`] joints ([`ErrorKind::TooLarge`]) or `tip` is not a frame of it
/// ([`ErrorKind::UnknownTip`]); the error names no file.
pub fn trace(model: &Model, tip: usize) -> Result<FunctionSet, Error> {
    trace_with(model, tip, TraceOptions::default())
}

/// Traces the functions of `options.groups` of `model` for the tip frame `tip` (on a
/// free-flying base their floating forms, [`Function::on_floating_base`]); fails as [`trace`]
/// does.
pub fn trace_with(model: &Model, tip: usize, options: TraceOptions) -> Result<FunctionSet, Error> {
    check(model, tip)?;
    for &frame in &options.frames {
        check(model, frame)?;
    }
    let traced_model = match options.regroup {
        true => regroup_inertias(model),
        false => model.clone(),
    };
    let regressor = [Group::Regressor, Group::BaseRegressor];
    let parameters = regressor
        .iter()
        .any(|g| options.groups.contains(g))
        .then(|| ParameterData::of(model));
    let columns = parameters
        .as_ref()
        .map_or(&[][..], |p| p.base.independent());
    let cx = Context {
        base: columns,
        frames: &options.frames,
        ..Context::new(&traced_model, tip)
    };
    // The centre of mass and the momentum see every body's mass: never regrouped.
    let cx_original = Context { model, ..cx };
    let dims = Dims::of(model)
        .with_base(columns.len())
        .with_frames(options.frames.len());
    let functions = options.functions(model.is_floating());
    let rec = Recorder::start();
    let inputs: BTreeMap<InputKind, Vec<Sym>> = InputKind::ALL
        .into_iter()
        .map(|k| (k, rec.inputs(k, k.len(&dims))))
        .collect();
    // Candidates-free functions first, so their nodes keep the ids they always had.
    let mut traced: BTreeMap<Instance, Vec<(Method, Vec<NodeId>)>> = BTreeMap::new();
    let single = |f: &Function| f.spec().methods.len() == 1;
    let order = functions.iter().filter(|f| single(f));
    for &f in order.chain(functions.iter().filter(|f| !single(f))) {
        for (frame, tip) in instances(f, &options.frames) {
            let base = match f.spec().group.joint_space_dynamics_only() {
                true => cx,
                false => cx_original,
            };
            let cx = Context {
                tip: tip.unwrap_or(base.tip),
                ..base
            };
            for &method in f.spec().methods {
                let out = trace_function(f, method, &cx, &inputs);
                let entry = traced.entry((f, frame)).or_default();
                entry.push((method, rec.nodes(&out)));
            }
        }
    }
    let graph = rec.finish();
    let fns: Vec<TracedFunction> = traced
        .into_iter()
        .map(|((f, frame), candidates)| TracedFunction {
            frame,
            ..choose(&graph, f, &dims, candidates)
        })
        .collect();
    let (graph, fns) = prune(graph, fns);
    Ok(FunctionSet {
        robot: model.name.clone(),
        dims,
        dof: dims.dof,
        tip,
        tip_name: model.frames[tip].name.clone(),
        frames: options
            .frames
            .iter()
            .map(|&k| (k, model.frames[k].name.clone()))
            .collect(),
        total_mass: dynctl_runtime::algorithms::total_mass(model),
        graph,
        functions: fns,
        regrouped: options.regroup,
        parameters,
    })
}

/// A function traced for one frame of a per-frame group (its index in the frames list), or
/// once (`None`).
type Instance = (Function, Option<usize>);

/// The instances of `f`: `(index into frames, model frame)` per frame for a per-frame
/// function, one `(None, None)` (the context's tip) otherwise.
fn instances(f: Function, frames: &[usize]) -> Vec<(Option<usize>, Option<usize>)> {
    match f.per_frame() {
        true => frames
            .iter()
            .enumerate()
            .map(|(k, &m)| (Some(k), Some(m)))
            .collect(),
        false => vec![(None, None)],
    }
}

/// The most joints dynctl generates code for. The generated functions grow as N² (M, C) to N³
/// (M⁻¹, forward dynamics by CRBA + LᵀDL) statements: a 100-joint chain traces, but a 200-joint
/// tree printed 14 MB of Rust that rustc did not finish compiling in 30 minutes, and a 500-joint
/// chain took 88 s and 1.5 GB of memory to trace. Beyond this, use the run-time
/// `GenericModel`, whose cost is linear (RNEA, ABA) to quadratic (CRBA) in N.
pub const MAX_DOF: usize = 100;

/// The model validates, is small enough (the one check of [`MAX_DOF`], before any tracing)
/// and `tip` is one of its frames.
fn check(model: &Model, tip: usize) -> Result<(), Error> {
    model.validate().map_err(|e| {
        Error::in_memory(
            ErrorKind::InvalidModel,
            format!("model `{}`: {e}", model.name),
        )
    })?;
    if model.dof() > MAX_DOF {
        let why = format!(
            "model `{}` has {} joints; dynctl generates code for at most {MAX_DOF} \
             (dynctl_codegen::trace::MAX_DOF: the code grows as N² to N³ and rustc cannot compile \
             it in reasonable time beyond); use dynctl_runtime::GenericModel for it",
            model.name,
            model.dof()
        );
        return Err(Error::in_memory(ErrorKind::TooLarge, why));
    }
    if tip >= model.frames.len() {
        return Err(Error::in_memory(
            ErrorKind::UnknownTip,
            format!(
                "model `{}` has {} frames; tip index {tip} does not exist",
                model.name,
                model.frames.len()
            ),
        ));
    }
    Ok(())
}

/// The outputs of `f` by `method`, traced on the symbolic `inputs`, blocks concatenated.
fn trace_function(
    f: Function,
    method: Method,
    cx: &Context<'_>,
    inputs: &BTreeMap<InputKind, Vec<Sym>>,
) -> Vec<Sym> {
    let dims = Dims::of(cx.model)
        .with_base(cx.base.len())
        .with_frames(cx.frames.len());
    let args: Vec<&[Sym]> = f.spec().inputs.iter().map(|k| &inputs[k][..]).collect();
    let mut blocks: Vec<Vec<Sym>> = f
        .blocks(&dims)
        .iter()
        .map(|b| vec![Sym::zero(); b.len()])
        .collect();
    let mut out: Vec<&mut [Sym]> = blocks.iter_mut().map(Vec::as_mut_slice).collect();
    f.evaluate::<Sym, Dynamic>(method, cx, &Inputs::new(f.spec().inputs, &args), &mut out);
    blocks.concat()
}

/// The traced function of `f` from its candidates (one per method): the least costly
/// ([`Graph::choice_cost`]).
fn choose(
    graph: &Graph,
    f: Function,
    dims: &Dims,
    candidates: Vec<(Method, Vec<NodeId>)>,
) -> TracedFunction {
    let counted: Vec<(Method, OpCounts)> = candidates
        .iter()
        .map(|(m, o)| (*m, graph.op_counts(o)))
        .collect();
    // The first of the least cost (min_by_key keeps the first minimum).
    let best = (0..candidates.len())
        .min_by_key(|&k| graph.choice_cost(&candidates[k].1))
        .unwrap_or(0);
    let several = candidates.len() > 1;
    let (method, outputs) = candidates
        .into_iter()
        .nth(best)
        .unwrap_or((Method::Direct, Vec::new()));
    let mut offset = 0;
    let parts = f
        .blocks(dims)
        .into_iter()
        .map(|block| {
            let part = Part { block, offset };
            offset += block.len();
            part
        })
        .collect();
    TracedFunction {
        function: f,
        name: f.name(),
        inputs: f.spec().inputs,
        outputs,
        parts,
        method: several.then_some(method),
        candidates: if several { counted } else { Vec::new() },
        frame: None,
    }
}

/// Dead-node removal over the union of all outputs.
fn prune(graph: Graph, mut fns: Vec<TracedFunction>) -> (Graph, Vec<TracedFunction>) {
    let all: Vec<NodeId> = fns.iter().flat_map(|f| f.outputs.iter().copied()).collect();
    let (graph, remapped) = graph.compact(&all);
    let mut it = remapped.into_iter();
    for f in &mut fns {
        for o in &mut f.outputs {
            *o = it.next().unwrap_or(Graph::ZERO);
        }
    }
    (graph, fns)
}
