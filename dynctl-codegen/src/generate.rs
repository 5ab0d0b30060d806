//! From a description file to generated Rust: [`generate`] (a model in memory) and the
//! build-script [`Builder`].

use crate::emit::{emit, EmitOptions, RUNTIME};
use crate::naming::{type_name_for, valid_ident};
use crate::trace::{self, TraceOptions};
use crate::{
    load_description, Error, ErrorKind, JointOrder, Limits, Model, ParseOptions, XacroOptions,
};
use dynctl_runtime::registry::Group;
use std::path::{Path, PathBuf};

/// What to generate: the tip frame, the type name and gravity.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// The tip frame (a link name); the model's default tip when `None`.
    pub tip: Option<String>,
    /// The generated type's name; derived from the robot name when `None` (`ur5` → `Ur5`).
    pub name: Option<String>,
    /// Gravity in the base frame (m/s²); the description's (default `(0, 0, −9.81)`) when
    /// `None`.
    pub gravity: Option<[f64; 3]>,
    /// Opt-in function groups generated in addition to the always-generated
    /// [`Group::Robot`] (each with its own trait impl); empty by default, so the default
    /// compile cost does not grow.
    pub groups: Vec<Group>,
    /// Each joint's armature `I_a` (kg·m² or kg), in joint order, replacing the description's
    /// (URDF has no tag for it); `None` keeps the description's.
    pub armature: Option<Vec<f64>>,
    /// Frames (link or frame names) of the generated `FramesModel<N, F>`: each frame's pose,
    /// Jacobian and `J̇q̇`, in this order; empty (the default) generates no `FramesModel`.
    pub frames: Vec<String>,
    /// The path the generated code names the runtime by; `None`: `::dynctl_runtime`
    /// ([`emit::RUNTIME`](crate::emit::RUNTIME)). `::dynctl` for a crate that depends on the
    /// facade only.
    pub runtime: Option<String>,
}

/// Generated code and what went into it.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The Rust source.
    pub code: String,
    /// The type's name.
    pub type_name: String,
    /// The tip frame used.
    pub tip: String,
    /// Degrees of freedom.
    pub dof: usize,
}

/// An error about generation (not about the description's content) in `file`.
fn err(kind: ErrorKind, file: &str, detail: impl Into<String>) -> Error {
    Error::new(kind, file, None, detail)
}

/// Generates the Rust source for `model`; `source` names the description in the stamp and in
/// errors.
pub fn generate(model: &Model, source: &str, opts: &Options) -> Result<Generated, Error> {
    let mut model = model.clone();
    if let Some(g) = opts.gravity {
        if g.iter().any(|x| !x.is_finite()) {
            let detail = format!("gravity {g:?} is not finite");
            return Err(err(ErrorKind::InvalidGravity, source, detail));
        }
        model.gravity = g;
    }
    if let Some(a) = &opts.armature {
        set_armature(&mut model, a, source)?;
    }
    let tip = match &opts.tip {
        Some(t) => frame_index(&model, t, ErrorKind::UnknownTip, "tip", source)?,
        None => model.default_tip(),
    };
    let frames = frame_indices(&model, &opts.frames, source)?;
    let type_name = match &opts.name {
        Some(n) if valid_ident(n) => n.clone(),
        Some(n) => {
            let detail = format!("`{n}` is not a valid Rust type name");
            return Err(err(ErrorKind::InvalidName, source, detail));
        }
        None => type_name_for(&model.name),
    };
    let trace_opts = TraceOptions::with_groups(&opts.groups, frames);
    // The tip is a frame of the model: tracing fails only when the model does not validate.
    let set = trace::trace_with(&model, tip, trace_opts).map_err(|e| e.in_file(source))?;
    let code = emit(
        &set,
        &EmitOptions {
            type_name: type_name.clone(),
            source: source.to_string(),
            joint_names: model.joints.iter().map(|j| j.name.clone()).collect(),
            gravity: model.gravity,
            runtime: opts.runtime.clone().unwrap_or_else(|| RUNTIME.to_string()),
        },
    );
    Ok(Generated {
        code,
        type_name,
        tip: set.tip_name,
        dof: model.dof(),
    })
}

/// The index of frame `name` of `model`; an error of `kind` listing the frames when there is
/// none (`what`: `tip` or `frame`).
fn frame_index(
    model: &Model,
    name: &str,
    kind: ErrorKind,
    what: &str,
    source: &str,
) -> Result<usize, Error> {
    model.frame_index(name).ok_or_else(|| {
        let names: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
        let detail = format!(
            "unknown {what} `{name}`; the frames of `{}` are: {}",
            model.name,
            names.join(", ")
        );
        err(kind, source, detail)
    })
}

/// The indices (into `model.frames`) of the frames named `frames` (the `frames` option,
/// `generate --frame`, `stats --frame`): an error naming the description `source`, the
/// unknown frame and the model's frames, or the frame listed twice.
pub fn frame_indices(model: &Model, frames: &[String], source: &str) -> Result<Vec<usize>, Error> {
    let mut out = Vec::new();
    for name in frames {
        let k = frame_index(model, name, ErrorKind::UnknownFrame, "frame", source)?;
        if out.contains(&k) {
            let detail = format!("frame `{name}` is listed twice");
            return Err(err(ErrorKind::UnknownFrame, source, detail));
        }
        out.push(k);
    }
    Ok(out)
}

/// Sets every joint's armature from the `armature` option: one finite, non-negative value per
/// joint.
fn set_armature(model: &mut Model, armature: &[f64], source: &str) -> Result<(), Error> {
    if armature.len() != model.dof() {
        let detail = format!(
            "armature has {} values; `{}` has {} joints ({})",
            armature.len(),
            model.name,
            model.dof(),
            model
                .joints
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
        return Err(err(ErrorKind::InvalidArmature, source, detail));
    }
    for (j, &a) in model.joints.iter_mut().zip(armature) {
        if !(a.is_finite() && a >= 0.0) {
            let detail = format!(
                "armature of joint `{}`: {a} is not finite and non-negative",
                j.name
            );
            return Err(err(ErrorKind::InvalidArmature, source, detail));
        }
        j.actuator.armature = a;
    }
    Ok(())
}

/// Generates code from a description file in a build script, like `prost-build`:
///
/// ```no_run
/// // build.rs
/// fn main() -> Result<(), Box<dyn std::error::Error>> {
///     dynctl_codegen::Builder::new("robots/ur5.urdf").tip("tool0").name("Ur5").generate()?;
///     Ok(())
/// }
/// // src/lib.rs: include!(concat!(env!("OUT_DIR"), "/ur5.rs"));
/// ```
///
/// The file is written to `OUT_DIR` (or [`out_dir`](Self::out_dir)) as `<file stem>.rs`
/// (or [`file_name`](Self::file_name)), and `cargo::rerun-if-changed` is printed for the
/// description (and for a xacro file, each file its expansion read: includes, YAML). A xacro
/// file is expanded with the [`xacro_arg`](Self::xacro_arg)s and [`package`](Self::package)s
/// given. Each warning about the description (see
/// [`allow_nonphysical_inertia`](Self::allow_nonphysical_inertia)) is printed as a
/// `cargo::warning=` line, which cargo shows when it builds the crate.
#[derive(Clone, Debug)]
pub struct Builder {
    path: PathBuf,
    opts: Options,
    parse: ParseOptions,
    xacro: XacroOptions,
    out_dir: Option<PathBuf>,
    file_name: Option<String>,
    emit_rerun: bool,
}

impl Builder {
    /// A builder for the description at `path` (relative to the build script's working
    /// directory, the package root).
    pub fn new(path: impl AsRef<Path>) -> Self {
        Builder {
            path: path.as_ref().to_path_buf(),
            opts: Options::default(),
            parse: ParseOptions::default(),
            xacro: XacroOptions::default(),
            out_dir: None,
            file_name: None,
            emit_rerun: true,
        }
    }
    /// The tip frame.
    pub fn tip(&mut self, tip: impl Into<String>) -> &mut Self {
        self.opts.tip = Some(tip.into());
        self
    }
    /// The generated type's name.
    pub fn name(&mut self, name: impl Into<String>) -> &mut Self {
        self.opts.name = Some(name.into());
        self
    }
    /// Gravity in the base frame (m/s²).
    pub fn gravity(&mut self, gravity: [f64; 3]) -> &mut Self {
        self.opts.gravity = Some(gravity);
        self
    }
    /// Whether to generate the opt-in function group `group` (default: no; see
    /// [`Options::groups`]).
    pub fn group(&mut self, group: Group, on: bool) -> &mut Self {
        self.opts.groups.retain(|&g| g != group);
        if on {
            self.opts.groups.push(group);
        }
        self
    }
    /// Whether to generate the regressor groups ([`Group::Regressor`]: `RegressorModel`, and
    /// `BaseRegressorModel` with it; default: no).
    pub fn regressor(&mut self, on: bool) -> &mut Self {
        self.group(Group::Regressor, on)
    }
    /// Whether to generate [`Group::Parameters`] (`ParameterModel`: the dynamics with π as an
    /// input; default: no).
    pub fn parameters(&mut self, on: bool) -> &mut Self {
        self.group(Group::Parameters, on)
    }
    /// Whether to generate [`Group::Derivatives`] (`DerivativeModel`: ∂τ, ∂q̈, Ṁ and ∂g/∂q;
    /// default: no).
    pub fn derivatives(&mut self, on: bool) -> &mut Self {
        self.group(Group::Derivatives, on)
    }
    /// Whether to generate [`Group::Centroidal`] (`CentroidalModel`: the centre of mass, its
    /// Jacobian and the centroidal momentum; default: no).
    pub fn centroidal(&mut self, on: bool) -> &mut Self {
        self.group(Group::Centroidal, on)
    }
    /// The frames of the generated `FramesModel<N, F>` (link or frame names; default: none,
    /// and no `FramesModel`): each frame's pose, Jacobian and `J̇q̇`, and the fused
    /// `frames_dynamics_terms` over all of them.
    pub fn frames<S: Into<String>>(&mut self, frames: impl IntoIterator<Item = S>) -> &mut Self {
        self.opts.frames = frames.into_iter().map(Into::into).collect();
        self
    }
    /// The path the generated code names the runtime by (default `::dynctl_runtime`; `::dynctl`
    /// when the crate depends on the `dynctl` facade only).
    pub fn runtime(&mut self, path: impl Into<String>) -> &mut Self {
        self.opts.runtime = Some(path.into());
        self
    }
    /// Each joint's armature (rotor inertia, kg·m² or kg), in joint order (default: the
    /// description's; URDF has no tag for it).
    pub fn armature(&mut self, armature: impl Into<Vec<f64>>) -> &mut Self {
        self.opts.armature = Some(armature.into());
        self
    }
    /// Whether to accept a rotational inertia that is not positive semi-definite or breaks the
    /// triangle inequality, as written (default: no, the description is refused); see
    /// [`ParseOptions::allow_nonphysical_inertia`] for what it means for M.
    pub fn allow_nonphysical_inertia(&mut self, on: bool) -> &mut Self {
        self.parse.allow_nonphysical_inertia = on;
        self
    }
    /// Whether to accept a model in which some joint's motion moves no mass or inertia, so M is
    /// singular (default: no, the description is refused), for kinematics only; see
    /// [`ParseOptions::allow_massless`].
    pub fn allow_massless(&mut self, on: bool) -> &mut Self {
        self.parse.allow_massless = on;
        self
    }
    /// Whether the description's root link is a free-flying base (default: no, unless a URDF
    /// `floating` joint makes it one); see [`ParseOptions::floating_base`].
    pub fn floating_base(&mut self, on: bool) -> &mut Self {
        self.parse.floating_base = on;
        self
    }
    /// The order of sibling joints (default: [`JointOrder::File`], the description's;
    /// [`JointOrder::Pinocchio`] orders them by name, as Pinocchio does).
    pub fn joint_order(&mut self, order: JointOrder) -> &mut Self {
        self.parse.joint_order = order;
        self
    }
    /// The ceilings on the description's size, document nodes and nesting depth (default:
    /// [`Limits::DEFAULT`]); see [`ParseOptions::limits`].
    pub fn limits(&mut self, limits: Limits) -> &mut Self {
        self.parse.limits = limits;
        self
    }
    /// The xacro argument `name` (`$(arg name)`), overriding the file's
    /// `<xacro:arg name="…" default="…"/>`; see [`XacroOptions::args`].
    pub fn xacro_arg(&mut self, name: impl Into<String>, value: impl Into<String>) -> &mut Self {
        self.xacro.args.push((name.into(), value.into()));
        self
    }
    /// The directory of package `name`, for `$(find name)` and `package://name/…` in a xacro
    /// file (relative to the build script's working directory, the package root); see
    /// [`XacroOptions::packages`].
    pub fn package(&mut self, name: impl Into<String>, dir: impl AsRef<Path>) -> &mut Self {
        self.xacro
            .packages
            .push((name.into(), dir.as_ref().to_path_buf()));
        self
    }
    /// Where to write (default: the `OUT_DIR` environment variable).
    pub fn out_dir(&mut self, dir: impl AsRef<Path>) -> &mut Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }
    /// The output file's name (default: the description's file stem + `.rs`).
    pub fn file_name(&mut self, name: impl Into<String>) -> &mut Self {
        self.file_name = Some(name.into());
        self
    }
    /// Whether to print `cargo::rerun-if-changed` lines (default: yes).
    pub fn emit_rerun_if_changed(&mut self, yes: bool) -> &mut Self {
        self.emit_rerun = yes;
        self
    }

    /// Generates, writes the file and returns its path.
    pub fn generate(&self) -> Result<PathBuf, Error> {
        if self.emit_rerun {
            println!("cargo::rerun-if-changed={}", self.path.display());
        }
        let source = self.path.display().to_string();
        let loaded = load_description(&self.path, &source, self.parse, &self.xacro)?;
        if self.emit_rerun {
            for f in loaded.files.iter().filter(|f| **f != self.path) {
                println!("cargo::rerun-if-changed={}", f.display());
            }
        }
        let parsed = loaded.parsed;
        for w in &parsed.warnings {
            println!("cargo::warning={w}");
        }
        let model = parsed.model;
        let generated = generate(&model, &source, &self.opts)?;
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or_else(|| {
                    err(
                        ErrorKind::OutDirNotSet,
                        &source,
                        "OUT_DIR is not set: call Builder::out_dir outside build scripts",
                    )
                })?,
        };
        let file = match &self.file_name {
            Some(f) => f.clone(),
            None => {
                let stem = self
                    .path
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or("robot");
                format!("{stem}.rs")
            }
        };
        let out = dir.join(file);
        std::fs::write(&out, generated.code).map_err(|e| {
            err(
                ErrorKind::Write,
                &out.display().to_string(),
                format!("cannot write: {e}"),
            )
        })?;
        Ok(out)
    }
}
