//! dynctl's YAML format (see `docs/yaml-format.md`): Denavit–Hartenberg tables (standard or
//! modified) or explicit joint placements. serde-saphyr parses the text into a tree of spanned
//! nodes; the schema is checked here so that every message names the line, joint and field.

use super::error::{Ctx, Error, ErrorKind};
use super::limits::{self, Limit};
use super::options::Policy;
use super::suggest;
use super::tree::{self, pose, RawInertial, RawJoint, RawKind, RawLink, RawRobot};
use dynctl_runtime::spatial::{Mat3, Pose, Vec3};
use dynctl_runtime::{Actuator, JointKind, JointLimits, Model, DEFAULT_GRAVITY};
use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::collections::HashMap;
use std::fmt;

/// A YAML value with the line it starts on.
#[derive(Debug)]
struct Node {
    value: Value,
    line: usize,
}

#[derive(Debug)]
enum Value {
    Null,
    Bool,
    Num(f64),
    Str(String),
    Seq(Vec<Node>),
    Map(Vec<(Node, Node)>),
}

impl Value {
    fn type_name(&self) -> &'static str {
        match self {
            Value::Null => "null",
            Value::Bool => "a boolean",
            Value::Num(_) => "a number",
            Value::Str(_) => "a string",
            Value::Seq(_) => "a list",
            Value::Map(_) => "a mapping",
        }
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = serde_saphyr::Spanned::<Value>::deserialize(d)?;
        let line = usize::try_from(s.referenced.line()).unwrap_or(0);
        Ok(Node {
            value: s.value,
            line,
        })
    }
}

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ValueVisitor)
    }
}

struct ValueVisitor;

impl<'de> Visitor<'de> for ValueVisitor {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any YAML value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Value, E> {
        let _ = v;
        Ok(Value::Bool)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Num(v as f64))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Num(v as f64))
    }
    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Value, E> {
        Ok(Value::Num(v as f64))
    }
    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Value, E> {
        Ok(Value::Num(v as f64))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Ok(Value::Num(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Value, E> {
        Ok(Value::Str(v.to_owned()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Value, E> {
        Ok(Value::Str(v))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        Value::deserialize(d)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(n) = seq.next_element::<Node>()? {
            out.push(n);
        }
        Ok(Value::Seq(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some((k, v)) = map.next_entry::<Node, Node>()? {
            out.push((k, v));
        }
        Ok(Value::Map(out))
    }
}

/// A mapping being read: the element it describes (for messages), the path of its fields.
struct Map<'a> {
    ctx: Ctx<'a>,
    /// ``joint `j1`: `` or empty.
    owner: String,
    /// `link.` for nested mappings, or empty.
    prefix: String,
    line: usize,
    entries: Vec<(&'a str, &'a Node)>,
}

impl<'a> Map<'a> {
    fn new(
        ctx: Ctx<'a>,
        node: &'a Node,
        owner: &str,
        prefix: &str,
        allowed: &[&str],
    ) -> Result<Self, Error> {
        let Value::Map(pairs) = &node.value else {
            let what = if prefix.is_empty() {
                "the document".to_string()
            } else {
                format!("field `{}`", prefix.trim_end_matches('.'))
            };
            return Err(ctx.err(
                ErrorKind::Schema,
                Some(node.line),
                format!(
                    "{owner}{what}: expected a mapping, found {}",
                    node.value.type_name()
                ),
            ));
        };
        let mut entries: Vec<(&str, &Node)> = Vec::with_capacity(pairs.len());
        for (k, v) in pairs {
            let Value::Str(key) = &k.value else {
                return Err(ctx.err(
                    ErrorKind::Schema,
                    Some(k.line),
                    format!(
                        "{owner}expected field names, found {} key",
                        k.value.type_name()
                    ),
                ));
            };
            if !allowed.contains(&key.as_str()) {
                return Err(ctx.err(
                    ErrorKind::Schema,
                    Some(k.line),
                    format!(
                        "{owner}unknown field `{prefix}{key}` (expected one of: {})",
                        allowed.join(", ")
                    ),
                ));
            }
            if entries.iter().any(|(e, _)| e == key) {
                return Err(ctx.err(
                    ErrorKind::Schema,
                    Some(k.line),
                    format!("{owner}field `{prefix}{key}` given twice"),
                ));
            }
            entries.push((key, v));
        }
        Ok(Map {
            ctx,
            owner: owner.to_owned(),
            prefix: prefix.to_owned(),
            line: node.line,
            entries,
        })
    }

    fn get(&self, key: &str) -> Option<&'a Node> {
        self.entries
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
            .filter(|v| !matches!(v.value, Value::Null))
    }

    fn nested(&self, key: &str, allowed: &[&str]) -> Result<Option<Map<'a>>, Error> {
        self.get(key)
            .map(|n| {
                Map::new(
                    self.ctx,
                    n,
                    &self.owner,
                    &format!("{}{key}.", self.prefix),
                    allowed,
                )
            })
            .transpose()
    }

    fn wrong(&self, key: &str, node: &Node, expected: &str) -> Error {
        self.ctx.err(
            ErrorKind::Schema,
            Some(node.line),
            format!(
                "{}field `{}{key}`: expected {expected}, found {}",
                self.owner,
                self.prefix,
                node.value.type_name()
            ),
        )
    }

    fn missing(&self, key: &str) -> Error {
        self.ctx.err(
            ErrorKind::Schema,
            Some(self.line),
            format!("{}missing field `{}{key}`", self.owner, self.prefix),
        )
    }

    fn str(&self, key: &str) -> Result<Option<&'a str>, Error> {
        match self.get(key) {
            None => Ok(None),
            Some(Node {
                value: Value::Str(s),
                ..
            }) => Ok(Some(s)),
            Some(n) => Err(self.wrong(key, n, "a string")),
        }
    }

    fn req_str(&self, key: &str) -> Result<&'a str, Error> {
        self.str(key)?.ok_or_else(|| self.missing(key))
    }

    fn num_of(&self, key: &str, n: &Node) -> Result<f64, Error> {
        match n.value {
            Value::Num(x) if x.is_finite() => Ok(x),
            Value::Num(x) => Err(self.ctx.err(
                ErrorKind::InvalidNumber,
                Some(n.line),
                format!(
                    "{}field `{}{key}`: {x} is not a finite number",
                    self.owner, self.prefix
                ),
            )),
            _ => Err(self.wrong(key, n, "a number")),
        }
    }

    fn num(&self, key: &str) -> Result<Option<f64>, Error> {
        self.get(key).map(|n| self.num_of(key, n)).transpose()
    }

    fn req_num(&self, key: &str) -> Result<f64, Error> {
        self.num(key)?.ok_or_else(|| self.missing(key))
    }

    fn vec3(&self, key: &str) -> Result<Option<[f64; 3]>, Error> {
        let Some(n) = self.get(key) else {
            return Ok(None);
        };
        match &n.value {
            Value::Seq(items) if items.len() == 3 => {
                let mut v = [0.0; 3];
                for (x, item) in v.iter_mut().zip(items) {
                    *x = self.num_of(key, item)?;
                }
                Ok(Some(v))
            }
            Value::Seq(items) => Err(self.ctx.err(
                ErrorKind::InvalidNumber,
                Some(n.line),
                format!(
                    "{}field `{}{key}`: expected 3 numbers, found {}",
                    self.owner,
                    self.prefix,
                    items.len()
                ),
            )),
            _ => Err(self.wrong(key, n, "a list of 3 numbers")),
        }
    }
}

/// Which table the joints rows are.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Convention {
    Dh,
    ModifiedDh,
    Joints,
}

/// One joint row, read, and the link it moves, as the links and joints of [`tree::build`].
struct Row<'a> {
    name: String,
    line: usize,
    kind: JointKind,
    /// The `parent` field of a joint list (the joint named, and the field's line).
    parent: Option<(&'a str, usize)>,
    /// The joint frame in the parent link's frame.
    origin: Pose<f64>,
    axis: [f64; 3],
    limits: Option<JointLimits>,
    actuator: Actuator,
    link_name: String,
    link_line: usize,
    inertial: RawInertial,
    /// The link's frame in the joint frame ([`RawLink::offset`]).
    offset: Option<Pose<f64>>,
}

/// The tip frame of the `tip` field (or its default): fixed to the last row's link.
struct Tip {
    name: String,
    pose: Pose<f64>,
    line: Option<usize>,
}

/// Parses YAML text; `file` names it in errors and warnings (collected in `policy`).
pub(crate) fn parse(text: &str, file: &str, policy: &Policy) -> Result<Model, Error> {
    let ctx = Ctx { file, policy };
    let doc = read_document(ctx, text)?;
    let top = Map::new(
        ctx,
        &doc,
        "",
        "",
        &["name", "convention", "base", "gravity", "tip", "joints"],
    )?;
    let name = top.req_str("name")?.to_owned();
    let conv_node = top
        .get("convention")
        .ok_or_else(|| top.missing("convention"))?;
    let convention = match top.req_str("convention")? {
        "dh" => Convention::Dh,
        "modified_dh" => Convention::ModifiedDh,
        "joints" => Convention::Joints,
        other => {
            return Err(ctx.err(
                ErrorKind::Schema,
                Some(conv_node.line),
                format!("field `convention`: unknown convention `{other}` (expected dh, modified_dh or joints)"),
            ))
        }
    };
    let base = top.str("base")?.unwrap_or("base").to_owned();
    let gravity = top.vec3("gravity")?.unwrap_or(DEFAULT_GRAVITY);
    let tip = match top.nested("tip", &["name", "xyz", "rpy"])? {
        Some(t) => Tip {
            name: t.str("name")?.unwrap_or("tool").to_owned(),
            pose: pose(
                t.vec3("xyz")?.unwrap_or([0.0; 3]),
                t.vec3("rpy")?.unwrap_or([0.0; 3]),
            ),
            line: Some(t.line),
        },
        None => Tip {
            name: "tool".to_owned(),
            pose: Pose::identity(),
            line: None,
        },
    };
    let joints_node = top.get("joints").ok_or_else(|| top.missing("joints"))?;
    let Value::Seq(items) = &joints_node.value else {
        return Err(top.wrong("joints", joints_node, "a list of joints"));
    };
    if items.is_empty() {
        return Err(ctx.err(
            ErrorKind::Empty,
            Some(joints_node.line),
            "field `joints`: the list is empty",
        ));
    }
    let mut rows = Vec::with_capacity(items.len());
    for (k, item) in items.iter().enumerate() {
        rows.push(read_row(ctx, convention, k, item)?);
    }
    let base_link = RawLink {
        name: base,
        line: Some(top.line),
        inertial: None,
        offset: None,
    };
    let (links, joints) = raw_tree(ctx, base_link, &rows, tip)?;
    tree::build(
        ctx,
        RawRobot {
            name,
            links,
            joints,
            gravity,
        },
    )
}

/// Parses the text into spanned nodes, within the size, node and depth limits of the parse's
/// options (the parser's own budget counts the nodes and the depth as it reads).
fn read_document(ctx: Ctx<'_>, text: &str) -> Result<Node, Error> {
    let limits = ctx.policy.options.limits;
    limits::check_bytes(ctx, text.len())?;
    let mut budget = serde_saphyr::Budget::default();
    budget.max_nodes = limits.max_nodes;
    budget.max_depth = limits.max_depth;
    // An event opens or closes a collection or is a scalar: at most two per node (its
    // default, a million, would refuse a document within the node limit).
    budget.max_events = limits.max_nodes.saturating_mul(2).max(budget.max_events);
    budget.max_total_scalar_bytes = limits.max_bytes;
    budget.max_reader_input_bytes = Some(limits.max_bytes);
    let mut options = serde_saphyr::Options::default();
    options.budget = Some(budget);
    serde_saphyr::from_str_with_options(text, options).map_err(|e| {
        use serde_saphyr::budget::BudgetBreach;
        use serde_saphyr::MessageFormatter;
        let e = e.without_snippet();
        let line = e
            .location()
            .map(|l| l.line())
            .filter(|&l| l > 0)
            .and_then(|l| usize::try_from(l).ok());
        if let serde_saphyr::Error::Budget { breach, .. } = e {
            match breach {
                BudgetBreach::Nodes { .. } => return Limit::Nodes.exceeded(ctx, line, None),
                BudgetBreach::Depth { .. } => return Limit::Depth.exceeded(ctx, line, None),
                _ => {}
            }
        }
        let mut msg = serde_saphyr::DefaultMessageFormatter
            .format_message(e)
            .into_owned();
        // Drop advice meant for programmers using serde-saphyr.
        if let Some(cut) = msg.find(", set DuplicateKeyPolicy") {
            msg.truncate(cut);
        }
        ctx.err(ErrorKind::Syntax, line, format!("malformed YAML: {msg}"))
    })
}

/// The links and joints of the rows: the base, one link per row moved by the row's joint (its
/// parent is the `parent` joint's link, else the previous row's, else the base), and the tip
/// fixed to the last row's link.
fn raw_tree(
    ctx: Ctx<'_>,
    base: RawLink,
    rows: &[Row<'_>],
    tip: Tip,
) -> Result<(Vec<RawLink>, Vec<RawJoint>), Error> {
    let clash = |line| {
        ctx.err(
            ErrorKind::Duplicate,
            line,
            format!("link `{}`: the name clashes with the tip frame (rename one; the tip is set by `tip: {{name: ...}}`)", tip.name),
        )
    };
    if let Some(r) = rows.iter().find(|r| r.link_name == tip.name) {
        return Err(clash(Some(r.link_line)));
    }
    if base.name == tip.name {
        return Err(clash(tip.line.or(base.line)));
    }
    let mut links = Vec::with_capacity(rows.len() + 2);
    let mut joints = Vec::with_capacity(rows.len() + 1);
    let last = rows
        .last()
        .map_or(base.name.clone(), |r| r.link_name.clone());
    links.push(base);
    // Each row's index by joint name (the first row of a name: `tree::build` refuses a second),
    // so that resolving the `parent` fields is linear in the rows.
    let mut by_name: HashMap<&str, usize> = HashMap::with_capacity(rows.len());
    for (k, r) in rows.iter().enumerate() {
        by_name.entry(r.name.as_str()).or_insert(k);
    }
    for (k, r) in rows.iter().enumerate() {
        links.push(RawLink {
            name: r.link_name.clone(),
            line: Some(r.link_line),
            inertial: Some(r.inertial.clone()),
            offset: r.offset,
        });
        joints.push(RawJoint {
            name: r.name.clone(),
            line: Some(r.line),
            kind: RawKind::Moving(r.kind),
            parent: parent_link(ctx, rows, &by_name, k, &links[0].name)?,
            child: r.link_name.clone(),
            origin: r.origin,
            axis: r.axis,
            limits: r.limits,
            mimic: None,
            actuator: r.actuator,
        });
    }
    // Fixed joints leave no trace in the model: any name no row has will do.
    let mut fixed = format!("{}_fixed", tip.name);
    while by_name.contains_key(fixed.as_str()) {
        fixed.push('_');
    }
    links.push(RawLink {
        name: tip.name.clone(),
        line: tip.line,
        inertial: None,
        offset: None,
    });
    joints.push(RawJoint {
        name: fixed,
        line: tip.line,
        kind: RawKind::Fixed,
        parent: last,
        child: tip.name,
        origin: tip.pose,
        axis: [1.0, 0.0, 0.0],
        limits: None,
        mimic: None,
        actuator: Actuator::default(),
    });
    Ok((links, joints))
}

/// The parent link of row `k`'s joint: the link of the joint its `parent` field names, else
/// the previous row's link, else the base.
fn parent_link(
    ctx: Ctx<'_>,
    rows: &[Row<'_>],
    by_name: &HashMap<&str, usize>,
    k: usize,
    base: &str,
) -> Result<String, Error> {
    let r = &rows[k];
    let Some((p, line)) = r.parent else {
        return Ok(match k {
            0 => base.to_owned(),
            _ => rows[k - 1].link_name.clone(),
        });
    };
    match by_name.get(p).copied() {
        Some(pi) if pi == k => Err(ctx.err(
            ErrorKind::Cycle,
            Some(line),
            format!(
                "joint `{}`: field `parent`: a joint cannot be its own parent",
                r.name
            ),
        )),
        Some(pi) => Ok(rows[pi].link_name.clone()),
        None => Err(ctx.err(
            ErrorKind::UnknownJoint,
            Some(line),
            format!(
                "joint `{}`: field `parent`: no joint is named `{p}`",
                r.name
            ),
        )),
    }
}

/// Reads one entry of `joints`.
fn read_row<'a>(
    ctx: Ctx<'a>,
    convention: Convention,
    k: usize,
    item: &'a Node,
) -> Result<Row<'a>, Error> {
    let dh_fields = [
        "name", "type", "a", "alpha", "d", "theta", "limits", "dynamics", "link",
    ];
    let joint_fields = [
        "name", "type", "parent", "origin", "axis", "limits", "dynamics", "link",
    ];
    let allowed: &[&str] = if convention == Convention::Joints {
        &joint_fields
    } else {
        &dh_fields
    };
    // Read the name first, so that later messages can name the joint.
    let provisional = format!("joint #{}: ", k + 1);
    let name = match &item.value {
        Value::Map(pairs) => pairs
            .iter()
            .find_map(|(key, v)| match (&key.value, &v.value) {
                (Value::Str(s), Value::Str(n)) if s == "name" => Some(n.clone()),
                _ => None,
            }),
        _ => None,
    };
    let owner = name
        .as_ref()
        .map(|n| format!("joint `{n}`: "))
        .unwrap_or(provisional);
    let m = Map::new(ctx, item, &owner, "", allowed)?;
    let name = m.req_str("name")?.to_owned();
    let type_node = m.get("type").ok_or_else(|| m.missing("type"))?;
    let kind = match m.req_str("type")? {
        "revolute" => JointKind::Revolute,
        "prismatic" => JointKind::Prismatic,
        other => {
            return Err(ctx.err(
                ErrorKind::UnsupportedJoint,
                Some(type_node.line),
                format!(
                    "{owner}field `type`: {}",
                    suggest::unknown_joint_type(other, &["revolute", "prismatic"])
                ),
            ))
        }
    };
    let placement = read_placement(ctx, convention, &m, &name)?;
    let limits = match m.nested("limits", &["lower", "upper", "velocity", "effort"])? {
        Some(l) => Some(JointLimits {
            lower: l.num("lower")?.unwrap_or(f64::NEG_INFINITY),
            upper: l.num("upper")?.unwrap_or(f64::INFINITY),
            velocity: l.num("velocity")?.unwrap_or(f64::INFINITY),
            effort: l.num("effort")?.unwrap_or(f64::INFINITY),
        }),
        None => None,
    };
    let (link_name, link_line, inertial) = read_link(&m, k)?;
    let actuator = read_dynamics(&m)?;
    Ok(Row {
        name,
        line: m.line,
        kind,
        parent: placement.parent,
        origin: placement.origin,
        axis: placement.axis,
        limits,
        actuator,
        link_name,
        link_line,
        inertial,
        offset: placement.offset,
    })
}

/// The optional `dynamics: {armature, damping, friction, offset}` of a joint row (URDF's
/// `<dynamics damping friction>` names, plus the armature and a constant offset).
fn read_dynamics(m: &Map<'_>) -> Result<Actuator, Error> {
    let keys = ["armature", "damping", "friction", "offset"];
    let Some(d) = m.nested("dynamics", &keys)? else {
        return Ok(Actuator::default());
    };
    let mut v = [0.0; 4];
    for (x, key) in v.iter_mut().zip(keys) {
        *x = d.num(key)?.unwrap_or(0.0);
        if key != "offset" && *x < 0.0 {
            return Err(d.ctx.err(
                ErrorKind::InvalidNumber,
                Some(d.line),
                format!("{}field `dynamics.{key}`: {x} is negative", d.owner),
            ));
        }
    }
    Ok(Actuator {
        armature: v[0],
        viscous: v[1],
        coulomb: v[2],
        offset: v[3],
    })
}

/// Where a row puts its joint and link (see [`Row`]).
struct Placement<'a> {
    parent: Option<(&'a str, usize)>,
    origin: Pose<f64>,
    axis: [f64; 3],
    offset: Option<Pose<f64>>,
}

/// Reads a row's `parent`, `origin` and `axis` (joint list) or its DH parameters. Standard DH:
/// joint `i` moves about `z` of DH frame `i−1` (its joint frame, which is link `i−1`'s frame),
/// and link `i`'s frame, DH frame `i`, is `Rz(θ) Tz(d) Tx(a) Rx(α)` in it. Modified DH: the
/// joint frame is `Rx(α) Tx(a) Rz(θ) Tz(d)` in DH frame `i−1`, and DH frame `i` is link `i`'s
/// frame.
fn read_placement<'a>(
    ctx: Ctx<'a>,
    convention: Convention,
    m: &Map<'a>,
    name: &str,
) -> Result<Placement<'a>, Error> {
    const Z: [f64; 3] = [0.0, 0.0, 1.0];
    if convention != Convention::Joints {
        let mut dh = [0.0; 4];
        for (x, key) in dh.iter_mut().zip(["a", "alpha", "d", "theta"]) {
            *x = m.req_num(key)?;
        }
        let [a, alpha, d, theta] = dh;
        let (origin, offset) = match convention {
            Convention::ModifiedDh => (
                rx(alpha)
                    .compose(&trans([a, 0.0, 0.0]))
                    .compose(&rz(theta))
                    .compose(&trans([0.0, 0.0, d])),
                None,
            ),
            _ => (Pose::identity(), Some(dh_full(a, alpha, d, theta))),
        };
        return Ok(Placement {
            parent: None,
            origin,
            axis: Z,
            offset,
        });
    }
    let mut origin = Pose::identity();
    if let Some(o) = m.nested("origin", &["xyz", "rpy"])? {
        origin = pose(
            o.vec3("xyz")?.unwrap_or([0.0; 3]),
            o.vec3("rpy")?.unwrap_or([0.0; 3]),
        );
    }
    let axis_node = m.get("axis").ok_or_else(|| m.missing("axis"))?;
    let axis = m.vec3("axis")?.unwrap_or(Z);
    let axis = tree::unit_axis(ctx, Some(axis_node.line), name, axis)?;
    let mut parent = None;
    if let (Some(p), Some(n)) = (m.str("parent")?, m.get("parent")) {
        parent = Some((p, n.line));
    }
    Ok(Placement {
        parent,
        origin,
        axis,
        offset: None,
    })
}

/// Reads a row's `link` (name, line, mass data); row `k`'s default name is `link{k+1}`.
fn read_link(m: &Map<'_>, k: usize) -> Result<(String, usize, RawInertial), Error> {
    let default_link = format!("link{}", k + 1);
    let Some(l) = m.nested("link", &["name", "mass", "com", "inertia"])? else {
        return Ok((default_link, m.line, zero_inertial()));
    };
    let i = match l.nested("inertia", &["ixx", "iyy", "izz", "ixy", "ixz", "iyz"])? {
        Some(i) => [
            i.num("ixx")?.unwrap_or(0.0),
            i.num("iyy")?.unwrap_or(0.0),
            i.num("izz")?.unwrap_or(0.0),
            i.num("ixy")?.unwrap_or(0.0),
            i.num("ixz")?.unwrap_or(0.0),
            i.num("iyz")?.unwrap_or(0.0),
        ],
        None => [0.0; 6],
    };
    let inertial = RawInertial {
        mass: l.num("mass")?.unwrap_or(0.0),
        com: l.vec3("com")?.unwrap_or([0.0; 3]),
        rot: Mat3::identity(),
        i,
    };
    Ok((
        l.str("name")?.map_or(default_link, str::to_owned),
        l.line,
        inertial,
    ))
}

fn zero_inertial() -> RawInertial {
    RawInertial {
        mass: 0.0,
        com: [0.0; 3],
        rot: Mat3::identity(),
        i: [0.0; 6],
    }
}

/// `Rz(θ) Tz(d) Tx(a) Rx(α)`: the standard DH transform of a row at `q = 0`.
fn dh_full(a: f64, alpha: f64, d: f64, theta: f64) -> Pose<f64> {
    // Tz(d) Tx(a) is the translation (a, 0, d).
    rz(theta).compose(&trans([a, 0.0, d])).compose(&rx(alpha))
}

fn trans(v: [f64; 3]) -> Pose<f64> {
    Pose {
        rot: Mat3::identity(),
        trans: Vec3(v),
    }
}

fn rz(t: f64) -> Pose<f64> {
    pose([0.0; 3], [0.0, 0.0, t])
}

fn rx(t: f64) -> Pose<f64> {
    pose([0.0; 3], [t, 0.0, 0.0])
}
