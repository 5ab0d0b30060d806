//! Ceilings on what a description may hold ([`Limits`]): its size in bytes, its count of
//! document nodes and its nesting depth. Loading is linear in the text, so these bound the time
//! and memory any input can take; a description over one is refused with
//! [`ErrorKind::LimitExceeded`] naming the limit, the file and the way to raise it.

use super::error::{Ctx, Error, ErrorKind};

/// The default ceiling on a description's size: 64 MiB. A 16,000-joint chain written one
/// element per line is about 7 MiB and real descriptions (visuals and collisions included) a
/// few MiB at most; a document of this size loads in a few seconds.
pub const MAX_BYTES: usize = 64 << 20;

/// The default ceiling on a description's document nodes (XML elements, text and comments;
/// YAML scalars, sequences and mappings): 1,000,000. A 16,000-joint chain written one element
/// per line has about 350,000 XML nodes; a URDF body with visuals and collisions about 30, so
/// this admits some 30,000 bodies, beyond anything the algorithms are used on.
pub const MAX_NODES: usize = 1_000_000;

/// The default ceiling on a description's nesting depth (elements in elements, collections in
/// collections): 64. URDF nests six deep (`robot/link/visual/geometry/mesh` and its text), the
/// YAML format five (`joints`, a row, `link`, `inertia`, a list); 64 is the YAML parser's own
/// default, which keeps its recursive reading well inside a thread's stack.
pub const MAX_DEPTH: usize = 64;

/// The ceilings a description must stay under ([`ParseOptions::limits`](super::ParseOptions)).
/// The default ([`Limits::DEFAULT`]) is [`MAX_BYTES`], [`MAX_NODES`] and [`MAX_DEPTH`]; raise a
/// field for a larger description (the time to load grows linearly with the bytes and nodes).
///
/// ```
/// use dynctl_codegen::{parse_with, ErrorKind, Format, Limits, ParseOptions};
/// let urdf = "<robot name=\"r\"><link name=\"base\"/></robot>";
/// let limits = Limits { max_nodes: 2, ..Limits::DEFAULT };
/// let tight = ParseOptions { limits, ..ParseOptions::default() };
/// let e = parse_with(urdf, "r.urdf", Format::Urdf, tight).unwrap_err();
/// assert_eq!(e.kind(), ErrorKind::LimitExceeded);
/// assert!(e.to_string().contains("max_nodes"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The largest description, in bytes of text.
    pub max_bytes: usize,
    /// The most document nodes (XML elements, text and comments; YAML scalars and collections).
    pub max_nodes: usize,
    /// The deepest nesting of elements (XML) or collections (YAML).
    pub max_depth: usize,
}

impl Limits {
    /// [`MAX_BYTES`], [`MAX_NODES`] and [`MAX_DEPTH`].
    pub const DEFAULT: Limits = Limits {
        max_bytes: MAX_BYTES,
        max_nodes: MAX_NODES,
        max_depth: MAX_DEPTH,
    };
}

impl Default for Limits {
    fn default() -> Self {
        Limits::DEFAULT
    }
}

/// The three limits, to name one in a message.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Limit {
    Bytes,
    Nodes,
    Depth,
}

impl Limit {
    /// The field of [`Limits`] and what it counts.
    fn describe(self) -> (&'static str, &'static str) {
        match self {
            Limit::Bytes => ("max_bytes", "bytes"),
            Limit::Nodes => ("max_nodes", "document nodes"),
            Limit::Depth => ("max_depth", "levels of nesting"),
        }
    }

    /// The error for a description over this limit: `found` is what it has (`None`: more than
    /// the limit, the parser stopped there), at `line` when known.
    pub(crate) fn exceeded(self, ctx: Ctx<'_>, line: Option<usize>, found: Option<usize>) -> Error {
        let limits = ctx.policy.options.limits;
        let (field, what) = self.describe();
        let max = match self {
            Limit::Bytes => limits.max_bytes,
            Limit::Nodes => limits.max_nodes,
            Limit::Depth => limits.max_depth,
        };
        let has = found.map_or(format!("more than {max}"), |n| n.to_string());
        ctx.err(
            ErrorKind::LimitExceeded,
            line,
            format!(
                "the description has {has} {what}, over the limit of {max} (`{field}`); raise \
                 `ParseOptions::limits.{field}` (CLI: `--limits {}=N`) to load it",
                field.trim_start_matches("max_")
            ),
        )
    }
}

/// Refuses a text longer than the limit, before any parsing.
pub(crate) fn check_bytes(ctx: Ctx<'_>, len: usize) -> Result<(), Error> {
    if len > ctx.policy.options.limits.max_bytes {
        return Err(Limit::Bytes.exceeded(ctx, None, Some(len)));
    }
    Ok(())
}
