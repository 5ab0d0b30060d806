//! How strictly a description is checked ([`ParseOptions`]) and what was accepted anyway
//! ([`Warning`], returned with the model in [`Parsed`]).

use super::limits::Limits;
use dynctl_runtime::Model;
use std::cell::RefCell;
use std::fmt;

/// Checks a caller may relax when parsing a description. The default refuses everything
/// non-physical.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ParseOptions {
    /// Accept a rotational inertia that is not positive semi-definite or breaks the triangle
    /// inequality, as written, with a [`Warning`] naming the link and the violated condition
    /// (default: refuse it). Such a body can make the mass matrix M(q) indefinite or singular
    /// at some configurations, so forward dynamics (q̈, M⁻¹) may be meaningless or non-finite
    /// there; τ, n, g, J and the pose are unaffected in meaning. Pinocchio loads such files
    /// unchanged, so results still agree with Pinocchio's.
    pub allow_nonphysical_inertia: bool,
    /// Make the description's root link a free-flying base (Pinocchio's
    /// `JointModelFreeFlyer`: [`Root::FreeFlyer`](dynctl_runtime::Root::FreeFlyer)), its
    /// inertia the root link's with the links fixed to it (default: the root is fixed in the
    /// world). A URDF `floating` joint from a massless root link to the base makes the base
    /// free-flying whatever this says.
    pub floating_base: bool,
    /// The ceilings on the description's size, document nodes and nesting depth (default:
    /// [`Limits::DEFAULT`]); a description over one is refused with
    /// [`ErrorKind::LimitExceeded`](super::ErrorKind::LimitExceeded).
    pub limits: Limits,
}

/// A description problem accepted because a [`ParseOptions`] relaxed the check.
///
/// Displays as `FILE:LINE: ELEMENT: PROBLEM`, like [`Error`](super::Error).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    file: String,
    line: Option<usize>,
    detail: String,
}

impl Warning {
    /// The file the description came from, as given by the caller.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The 1-based line of the element, when known.
    pub fn line(&self) -> Option<usize> {
        self.line
    }

    /// The element and the problem, without the file and line.
    pub fn detail(&self) -> &str {
        &self.detail
    }

    /// The same warning at `file`, `line` (a xacro source's, for a warning about its
    /// expansion).
    pub(crate) fn relocated(self, file: &str, line: usize) -> Warning {
        Warning {
            file: file.to_string(),
            line: Some(line),
            detail: self.detail,
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.file, line, self.detail),
            None => write!(f, "{}: {}", self.file, self.detail),
        }
    }
}

/// A parsed model and the warnings about what it accepted.
#[derive(Clone, Debug)]
pub struct Parsed {
    /// The validated model.
    pub model: Model,
    /// What [`ParseOptions`] let through, in document order (empty with the defaults).
    pub warnings: Vec<Warning>,
}

/// The options of one parse and the warnings it collects (shared by the format parsers
/// through [`Ctx`](super::error::Ctx)).
#[derive(Debug, Default)]
pub(crate) struct Policy {
    pub(crate) options: ParseOptions,
    warnings: RefCell<Vec<Warning>>,
}

impl Policy {
    /// A policy applying `options`, no warnings yet.
    pub(crate) fn new(options: ParseOptions) -> Self {
        Policy {
            options,
            warnings: RefCell::new(Vec::new()),
        }
    }

    /// Records a warning about `file` at `line`.
    pub(crate) fn warn(&self, file: &str, line: Option<usize>, detail: String) {
        self.warnings.borrow_mut().push(Warning {
            file: file.to_string(),
            line,
            detail,
        });
    }

    /// The warnings recorded so far.
    pub(crate) fn into_warnings(self) -> Vec<Warning> {
        self.warnings.into_inner()
    }
}
