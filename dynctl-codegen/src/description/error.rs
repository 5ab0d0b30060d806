//! The error type of description parsing and code generation: a located, human-readable
//! message and its class.

use super::options::Policy;
use std::fmt;

/// What went wrong reading a robot description or generating code from it (for tests and
/// tools that branch on it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file could not be read.
    Io,
    /// Malformed XML or YAML.
    Syntax,
    /// A missing, unknown, repeated or wrongly typed element, attribute or field.
    Schema,
    /// A number that does not parse, is not finite, or has the wrong count of components.
    InvalidNumber,
    /// Two links, joints or frames with the same name.
    Duplicate,
    /// A joint names a parent or child link that does not exist.
    UnknownLink,
    /// A reference to a joint that does not exist (YAML `parent`, URDF `mimic`).
    UnknownJoint,
    /// The description has no links or no joints rows.
    Empty,
    /// More than one link has no parent joint.
    MultipleRoots,
    /// The joints form a cycle.
    Cycle,
    /// A link is the child of two joints.
    MultipleParents,
    /// A joint axis of zero length.
    ZeroAxis,
    /// A negative or non-finite mass.
    InvalidMass,
    /// A rotational inertia that is not positive semi-definite or breaks the triangle
    /// inequality.
    InvalidInertia,
    /// A motion that moves no mass or inertia (a joint whose links are massless): M(q) is
    /// singular ([`ParseOptions::allow_massless`](crate::ParseOptions::allow_massless)).
    Massless,
    /// A joint type dynctl does not model (floating, planar, spherical, unknown).
    UnsupportedJoint,
    /// The assembled model failed [`Model::validate`](dynctl_runtime::Model::validate).
    InvalidModel,
    /// The requested tip is not a frame of the model ([`Options::tip`](crate::Options::tip)).
    UnknownTip,
    /// A requested frame ([`Options::frames`](crate::Options::frames)) is not a frame of the
    /// model, or is listed twice.
    UnknownFrame,
    /// The requested type name is not a Rust identifier ([`Options::name`](crate::Options::name)).
    InvalidName,
    /// A non-finite [`Options::gravity`](crate::Options::gravity).
    InvalidGravity,
    /// An [`Options::armature`](crate::Options::armature) with the wrong count of values, or a
    /// negative or non-finite one.
    InvalidArmature,
    /// [`Builder::generate`](crate::Builder::generate) has no output directory: `OUT_DIR` is
    /// not set (outside a build script) and none was given.
    OutDirNotSet,
    /// The generated file could not be written.
    Write,
    /// The model has more joints than code is generated for
    /// ([`trace::MAX_DOF`](crate::trace::MAX_DOF)).
    TooLarge,
    /// The description is larger, has more document nodes or nests deeper than
    /// [`ParseOptions::limits`](crate::ParseOptions::limits) allows.
    LimitExceeded,
    /// xacro: an undefined property, macro, argument or block, a bad expression, an unknown or
    /// unsupported xacro element, or xacro content read as plain URDF (without expansion).
    Xacro,
}

/// An error reading or validating a robot description, or generating code from it.
///
/// Displays as `FILE:LINE: ELEMENT: PROBLEM` (or `FILE: ...` when no line is known), e.g.
/// ``robots/arm.urdf:42: joint `elbow`: axis is zero``; an error about a model in memory
/// (from the tracer, which knows no file) displays as the problem alone.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    kind: ErrorKind,
    file: String,
    line: Option<usize>,
    detail: String,
}

impl Error {
    /// A new error in `file` (as the user named it), at 1-based `line` when known.
    pub fn new(
        kind: ErrorKind,
        file: impl Into<String>,
        line: Option<usize>,
        detail: impl Into<String>,
    ) -> Self {
        Error {
            kind,
            file: file.into(),
            line,
            detail: detail.into(),
        }
    }

    /// An error about a model in memory, not about a file (the tracer's): no file, no line.
    #[cfg(feature = "generate")]
    pub(crate) fn in_memory(kind: ErrorKind, detail: impl Into<String>) -> Self {
        Error::new(kind, "", None, detail)
    }

    /// The error naming `file` when it names none yet (the description an in-memory model
    /// came from).
    #[cfg(feature = "generate")]
    pub(crate) fn in_file(mut self, file: &str) -> Self {
        if self.file.is_empty() {
            self.file = file.to_string();
        }
        self
    }

    /// The class of the problem.
    pub fn kind(&self) -> ErrorKind {
        self.kind
    }

    /// The file the description came from, as given by the caller (empty for an error about
    /// a model in memory).
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The 1-based line of the offending element, when known.
    pub fn line(&self) -> Option<usize> {
        self.line
    }

    /// The element and the problem, without the file and line.
    pub fn detail(&self) -> &str {
        &self.detail
    }

    /// The full message, `FILE:LINE: DETAIL` (the same text as `Display`).
    pub fn message(&self) -> String {
        self.to_string()
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            _ if self.file.is_empty() => f.write_str(&self.detail),
            Some(line) => write!(f, "{}:{}: {}", self.file, line, self.detail),
            None => write!(f, "{}: {}", self.file, self.detail),
        }
    }
}

impl std::error::Error for Error {}

/// The file being parsed and the parse's policy, to build errors and warnings tersely.
#[derive(Clone, Copy)]
pub(crate) struct Ctx<'a> {
    pub(crate) file: &'a str,
    pub(crate) policy: &'a Policy,
}

impl Ctx<'_> {
    /// Records a warning at `line` (an accepted, relaxed check).
    pub(crate) fn warn(&self, line: Option<usize>, detail: String) {
        self.policy.warn(self.file, line, detail);
    }

    /// An error at `line`.
    pub(crate) fn err(
        &self,
        kind: ErrorKind,
        line: Option<usize>,
        detail: impl Into<String>,
    ) -> Error {
        Error::new(kind, self.file, line, detail)
    }
}
