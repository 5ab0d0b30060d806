//! How strictly a description is checked ([`ParseOptions`]) and what was accepted anyway
//! ([`Warning`], returned with the model in [`Parsed`]).

use super::limits::Limits;
use dynctl_runtime::Model;
use std::cell::RefCell;
use std::fmt;

/// Checks a caller may relax when parsing a description. The default
/// ([`ParseOptions::DEFAULT`]) refuses everything non-physical.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParseOptions {
    /// Accept a rotational inertia that is not positive semi-definite or breaks the triangle
    /// inequality, as written, with a [`Warning`] naming the link and the violated condition
    /// (default: refuse it). Such a body can make the mass matrix M(q) indefinite or singular
    /// at some configurations, so forward dynamics (q̈, M⁻¹) may be meaningless or non-finite
    /// there; τ, n, g, J and the pose are unaffected in meaning. Pinocchio loads such files
    /// unchanged, so results still agree with Pinocchio's.
    pub allow_nonphysical_inertia: bool,
    /// Accept a model in which some motion moves no mass or inertia, so that the mass matrix
    /// M(q) is singular at every configuration (default: refuse it,
    /// [`ErrorKind::Massless`](super::ErrorKind::Massless), naming the joint): a joint whose
    /// links carry no mass and no inertia (URDF links without `<inertial>`, as a xacro
    /// file's inertial macros read unexpanded leave them), or whose links' mass is all on its
    /// axis, or a massless link between coaxial joints. With it the model loads, with a
    /// [`Warning`] naming the joint, for kinematics only: poses, J, J̇q̇ are right, g and τ
    /// are those of the masses given, but q̈ and M⁻¹ are not finite.
    pub allow_massless: bool,
    /// Make the description's root link a free-flying base (Pinocchio's
    /// `JointModelFreeFlyer`: [`Root::FreeFlyer`](dynctl_runtime::Root::FreeFlyer)), its
    /// inertia the root link's with the links fixed to it (default: the root is fixed in the
    /// world). A URDF `floating` joint from a massless root link to the base makes the base
    /// free-flying whatever this says. In MJCF the root is the world, which cannot fly: a
    /// `<freejoint/>` in the top-level body makes the base free-flying, and this option,
    /// set, requires one.
    pub floating_base: bool,
    /// How sibling joints (joints with the same parent link) are ordered in the model
    /// (default: [`JointOrder::File`], the order of the description).
    pub joint_order: JointOrder,
    /// The ceilings on the description's size, document nodes and nesting depth (default:
    /// [`Limits::DEFAULT`]); a description over one is refused with
    /// [`ErrorKind::LimitExceeded`](super::ErrorKind::LimitExceeded).
    pub limits: Limits,
}

impl ParseOptions {
    /// The defaults, usable in a `const` (`..ParseOptions::DEFAULT`): every check on, a fixed
    /// base, [`Limits::DEFAULT`].
    pub const DEFAULT: ParseOptions = ParseOptions {
        allow_nonphysical_inertia: false,
        allow_massless: false,
        floating_base: false,
        joint_order: JointOrder::File,
        limits: Limits::DEFAULT,
    };
}

/// The order of sibling joints. Joints are numbered depth-first over the tree, so a parent
/// comes before its children either way; this chooses which child subtree comes first where a
/// link has several (a quadruped's legs, a humanoid's arms and legs).
///
/// ```
/// use dynctl_codegen::{parse_with, Format, JointOrder, ParseOptions};
/// let leg = |name: &str| format!(
///     r#"<link name="{name}"><inertial><mass value="1"/>
///        <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
///        <joint name="{name}_hip" type="continuous"><parent link="trunk"/><child link="{name}"/>
///        <axis xyz="0 1 0"/></joint>"#
/// );
/// let urdf = format!(r#"<robot name="q"><link name="trunk"/>{}{}</robot>"#, leg("FR"), leg("FL"));
/// let names = |order| {
///     let options = ParseOptions { joint_order: order, ..ParseOptions::DEFAULT };
///     let model = parse_with(&urdf, "q.urdf", Format::Urdf, options).unwrap().model;
///     model.joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>()
/// };
/// assert_eq!(names(JointOrder::File), ["FR_hip", "FL_hip"]);
/// assert_eq!(names(JointOrder::Pinocchio), ["FL_hip", "FR_hip"]);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum JointOrder {
    /// Siblings in the order the description lists their joints (dynctl's convention).
    #[default]
    File,
    /// Siblings by the name of their joint, in byte order: the order Pinocchio's URDF parser
    /// gives, so `q`, `v` and every joint-space quantity line up with a Pinocchio model of the
    /// same file (`model.names[1:]`). Pinocchio walks urdfdom's tree, whose links list their
    /// children in the order `ModelInterface::initTree` meets them: it iterates the joints
    /// from a `std::map` keyed by joint name.
    Pinocchio,
}

impl JointOrder {
    /// The names the CLI and the macro take: `file`, `pinocchio`.
    pub const NAMES: [&'static str; 2] = ["file", "pinocchio"];

    /// The order named `name` (`file` or `pinocchio`); `None` for another name.
    pub fn from_name(name: &str) -> Option<JointOrder> {
        match name {
            "file" => Some(JointOrder::File),
            "pinocchio" => Some(JointOrder::Pinocchio),
            _ => None,
        }
    }
}

impl Default for ParseOptions {
    fn default() -> Self {
        ParseOptions::DEFAULT
    }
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
    /// The description's equality constraints (MJCF `<equality>`), which the model, a tree,
    /// has no place for: read and checked, for the constrained dynamics to come (empty for
    /// URDF and YAML).
    pub constraints: Vec<super::Constraint>,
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
