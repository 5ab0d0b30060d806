//! Robot descriptions: URDF (and xacro, expanded to URDF first), MJCF (MuJoCo's XML) and
//! dynctl's YAML format, parsed and validated into a [`Model`].
//!
//! Every format goes through the same checks: names unique, one tree with a single root, unit
//! axes, physical masses and inertias, and no motion that moves no mass. Moving joints are
//! numbered depth-first over the tree (children in document order, or by joint name as
//! Pinocchio orders them: [`JointOrder`]); fixed joints are merged into their parent body with
//! their inertias lumped exactly, and every link stays addressable as a [`Frame`](dynctl_runtime::Frame).
//! Mimic relations are read into [`Joint::mimic`](dynctl_runtime::Joint::mimic) but not
//! enforced: mimic joints remain independent coordinates.

mod error;
mod limits;
mod lines;
mod mjcf;
mod options;
mod singular;
mod suggest;
mod tree;
mod urdf;
mod xacro;
mod yaml;

pub use error::{Error, ErrorKind};
pub use limits::{Limits, MAX_BYTES, MAX_DEPTH, MAX_NODES};
pub use mjcf::{Constraint, ConstraintKind};
pub use options::{JointOrder, ParseOptions, Parsed, Warning};
pub use xacro::{is_macro_library as is_xacro_macro_library, XacroOptions};

use options::Policy;

use dynctl_runtime::Model;
use std::path::{Path, PathBuf};

/// The format of a description file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// URDF (XML).
    Urdf,
    /// xacro: XML macros expanded to URDF, then read as URDF.
    Xacro,
    /// MJCF, MuJoCo's XML (root element `<mujoco>`).
    Mjcf,
    /// dynctl's YAML format (`docs/yaml-format.md`).
    Yaml,
}

impl Format {
    /// The format of `path` with contents `text`. XML (a `.urdf`, `.xml` or `.mjcf` file, or
    /// any text whose first non-blank character is `<`) is MJCF when its root element is
    /// `<mujoco>`, xacro when it declares the xacro namespace, and URDF otherwise, whatever the
    /// extension says (so an MJCF file is never read as URDF, nor a URDF file as MJCF); a
    /// `.xacro` file is xacro; `.yaml`/`.yml` and other text are YAML.
    ///
    /// ```
    /// use dynctl_codegen::Format;
    /// use std::path::Path;
    /// let mjcf = "<?xml version=\"1.0\"?>\n<!-- a model -->\n<mujoco model=\"m\"/>";
    /// assert_eq!(Format::detect(Path::new("robot.urdf"), mjcf), Format::Mjcf);
    /// assert_eq!(Format::detect(Path::new("robot.xml"), "<robot name=\"r\"/>"), Format::Urdf);
    /// ```
    pub fn detect(path: &Path, text: &str) -> Format {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let xml = match ext.as_deref() {
            Some("xacro") => return Format::Xacro,
            Some("urdf" | "xml" | "mjcf") => true,
            Some("yaml" | "yml") => false,
            _ => text.trim_start().starts_with('<'),
        };
        match (xml, root_tag(text)) {
            (true, Some("mujoco")) => Format::Mjcf,
            (true, _) if xacro::declares_namespace(text) => Format::Xacro,
            (true, _) => Format::Urdf,
            (false, _) => Format::Yaml,
        }
    }
}

/// The name of the root element of an XML text: the first tag after the declaration,
/// processing instructions, comments and a doctype (after a byte-order mark); `None` when
/// there is none.
fn root_tag(text: &str) -> Option<&str> {
    let mut rest = text.trim_start_matches('\u{feff}').trim_start();
    loop {
        let (open, close) = if rest.starts_with("<?") {
            ("<?", "?>")
        } else if rest.starts_with("<!--") {
            ("<!--", "-->")
        } else if rest.starts_with("<!") {
            ("<!", ">")
        } else {
            break;
        };
        let end = rest[open.len()..].find(close)? + open.len() + close.len();
        rest = rest[end..].trim_start();
    }
    let name = rest.strip_prefix('<')?;
    let len = name
        .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
        .unwrap_or(name.len());
    Some(&name[..len])
}

/// Parses a URDF document with the default (strict) [`ParseOptions`]. `file` is the name used
/// in error messages.
pub fn parse_urdf(text: &str, file: &str) -> Result<Model, Error> {
    urdf::parse(text, file, &Policy::default())
}

/// Parses an MJCF (MuJoCo XML) document with the default (strict) [`ParseOptions`]. `file`
/// is the name used in error messages, and its directory is where `<include file>` names are
/// resolved. The equality constraints are left out: [`parse_with`] returns them.
pub fn parse_mjcf(text: &str, file: &str) -> Result<Model, Error> {
    mjcf::parse(text, file, &Policy::default()).map(|(model, _)| model)
}

/// Parses a dynctl YAML description with the default (strict) [`ParseOptions`]. `file` is the
/// name used in error messages.
pub fn parse_yaml(text: &str, file: &str) -> Result<Model, Error> {
    yaml::parse(text, file, &Policy::default())
}

/// Parses `text` in the given format with the default (strict) [`ParseOptions`].
pub fn parse(text: &str, file: &str, format: Format) -> Result<Model, Error> {
    parse_with(text, file, format, ParseOptions::default()).map(|p| p.model)
}

/// Parses `text` in the given format with `options`; the result carries a [`Warning`] for each
/// check the options relaxed and the description failed.
///
/// ```
/// use dynctl_codegen::{parse_with, Format, ParseOptions};
/// // izz > ixx + iyy: no rigid body has these moments.
/// let urdf = r#"<robot name="bad">
///   <link name="base"/>
///   <link name="arm"><inertial><mass value="1"/>
///     <inertia ixx="0.01" iyy="0.01" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
///   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/></joint>
/// </robot>"#;
/// let strict = parse_with(urdf, "bad.urdf", Format::Urdf, ParseOptions::default());
/// assert!(strict.unwrap_err().to_string().contains("allow_nonphysical_inertia"));
/// let relaxed = ParseOptions { allow_nonphysical_inertia: true, ..ParseOptions::default() };
/// let parsed = parse_with(urdf, "bad.urdf", Format::Urdf, relaxed).unwrap();
/// assert_eq!(parsed.model.dof(), 1);
/// assert!(parsed.warnings[0].to_string().contains("link `arm`"));
/// ```
pub fn parse_with(
    text: &str,
    file: &str,
    format: Format,
    options: ParseOptions,
) -> Result<Parsed, Error> {
    if format == Format::Xacro {
        let xacro = XacroOptions::default();
        return parse_xacro(text, file, Path::new(file), options, &xacro).map(|l| l.parsed);
    }
    let policy = Policy::new(options);
    let (model, constraints) = match format {
        Format::Urdf | Format::Xacro => (urdf::parse(text, file, &policy)?, Vec::new()),
        Format::Mjcf => mjcf::parse(text, file, &policy)?,
        Format::Yaml => (yaml::parse(text, file, &policy)?, Vec::new()),
    };
    Ok(Parsed {
        model,
        warnings: policy.into_warnings(),
        constraints,
    })
}

/// A description loaded from a file, and every file that went into it.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The model and the warnings.
    pub parsed: Parsed,
    /// The files read: the description, and for xacro each included and `load_yaml` file (a
    /// build reruns when any of them changes).
    pub files: Vec<PathBuf>,
}

/// Expands the xacro `text` (read from `path`, named `file`) and parses the result as URDF;
/// errors and warnings are located in the xacro source.
fn parse_xacro(
    text: &str,
    file: &str,
    path: &Path,
    options: ParseOptions,
    xacro: &XacroOptions,
) -> Result<Loaded, Error> {
    let policy = Policy::new(options);
    let expansion = xacro::expand(text, file, path, xacro, &policy)?;
    let model = urdf::parse(&expansion.text, file, &policy).map_err(|e| expansion.relocate(e))?;
    let warnings = policy
        .into_warnings()
        .into_iter()
        .map(|w| expansion.relocate_warning(w))
        .collect();
    Ok(Loaded {
        parsed: Parsed {
            model,
            warnings,
            constraints: Vec::new(),
        },
        files: expansion.files,
    })
}

/// Loads the description at `path` (URDF, xacro, MJCF or YAML, chosen by [`Format::detect`]),
/// naming it `name` in errors and warnings (and the files a xacro file includes by their path
/// relative to `name`), with `options`; a xacro file is expanded with `xacro`'s arguments and
/// packages.
///
/// ```
/// use dynctl_codegen::{load_description, ParseOptions, XacroOptions};
/// let dir = std::env::temp_dir().join(format!("dynctl-doc-xacro-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let file = dir.join("arm.urdf.xacro");
/// std::fs::write(&file, r#"<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
///   <xacro:arg name="mass" default="1"/>
///   <xacro:property name="m" value="$(arg mass)"/>
///   <xacro:macro name="body" params="name mass:=${m}">
///     <link name="${name}"><inertial><mass value="${mass}"/>
///       <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
///   </xacro:macro>
///   <link name="base"/>
///   <xacro:body name="arm"/>
///   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 1 0"/></joint>
/// </robot>"#)?;
/// let xacro = XacroOptions::default().arg("mass", "2.5");
/// let loaded = load_description(&file, "arm.urdf.xacro", ParseOptions::default(), &xacro)?;
/// assert_eq!(loaded.parsed.model.dof(), 1);
/// assert_eq!(loaded.files, [file.clone()]);
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn load_description(
    path: impl AsRef<Path>,
    name: &str,
    options: ParseOptions,
    xacro: &XacroOptions,
) -> Result<Loaded, Error> {
    let path = path.as_ref();
    // Refuse an oversized file before reading it (`parse_with` checks the text again).
    if let Ok(meta) = std::fs::metadata(path) {
        let policy = Policy::new(options);
        let ctx = error::Ctx {
            file: name,
            policy: &policy,
        };
        limits::check_bytes(ctx, usize::try_from(meta.len()).unwrap_or(usize::MAX))?;
    }
    let text = std::fs::read_to_string(path).map_err(|e| {
        Error::new(
            ErrorKind::Io,
            name,
            None,
            format!("cannot read the file: {e}"),
        )
    })?;
    match Format::detect(path, &text) {
        Format::Xacro => parse_xacro(&text, name, path, options, xacro),
        Format::Mjcf => {
            // Includes are read next to the file, whatever name errors give it.
            let policy = Policy::new(options);
            let dir = path.parent().unwrap_or(Path::new(""));
            let (model, constraints, included) = mjcf::parse_from(&text, name, dir, &policy)?;
            let parsed = Parsed {
                model,
                warnings: policy.into_warnings(),
                constraints,
            };
            let files = std::iter::once(path.to_path_buf())
                .chain(included)
                .collect();
            Ok(Loaded { parsed, files })
        }
        format => Ok(Loaded {
            parsed: parse_with(&text, name, format, options)?,
            files: vec![path.to_path_buf()],
        }),
    }
}

/// Loads a robot description (URDF, xacro, MJCF or YAML, chosen by [`Format::detect`]) with
/// the default (strict) [`ParseOptions`]. Errors name the path as given.
pub fn load_model(path: impl AsRef<Path>) -> Result<Model, Error> {
    load_model_with(path, ParseOptions::default()).map(|p| p.model)
}

/// Loads a robot description with `options` (see [`parse_with`]; a xacro file is expanded
/// with its argument defaults, see [`load_description`]). Errors and warnings name the path as
/// given.
pub fn load_model_with(path: impl AsRef<Path>, options: ParseOptions) -> Result<Parsed, Error> {
    let path = path.as_ref();
    let name = path.display().to_string();
    load_description(path, &name, options, &XacroOptions::default()).map(|l| l.parsed)
}
