//! The subcommands of the `dynctl-codegen` binary, one module each.

use clap::{Parser, Subcommand};

pub mod check;
pub mod functions;
pub mod generate;
pub mod stats;
pub mod triage;

/// Robot descriptions in, closed-form dynamics code out.
#[derive(Debug, Parser)]
#[command(name = "dynctl-codegen", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and validate a robot description (URDF, xacro or YAML) and print its joints, links and
    /// tip frames; with `--all DIR`, one line for each description under DIR.
    Check(check::Args),
    /// Trace the dynamics functions of a robot and print their operation counts.
    Stats(stats::Args),
    /// Generate the closed-form Rust code of a description (stdout, or `-o FILE`).
    Generate(generate::Args),
    /// List the trait methods `generate` writes with the same group flags, one a line:
    /// `TRAIT GENERICS NAME INPUTS` (for scripts that call every generated function).
    Functions(functions::Args),
}

/// The opt-in group flags of `generate` (and of `functions`, which lists what they generate).
#[derive(Debug, Clone, clap::Args)]
pub struct GroupArgs {
    /// Also generate the regressor traits: `RegressorModel` (Y, Slotine–Li Y_r, friction) and
    /// `BaseRegressorModel` (base parameters).
    #[arg(long)]
    pub regressor: bool,
    /// Also generate `ParameterModel` (M, n and τ with the inertial parameters π as an input).
    #[arg(long)]
    pub parameters: bool,
    /// Also generate `DerivativeModel` (∂τ/∂q, ∂τ/∂q̇, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ, Ṁ and ∂g/∂q).
    #[arg(long)]
    pub derivatives: bool,
    /// Also generate `CentroidalModel` (centre of mass, its Jacobian, the centroidal momentum
    /// matrix A_G and its bias Ȧ_G q̇).
    #[arg(long)]
    pub centroidal: bool,
}

impl GroupArgs {
    /// The opt-in groups the flags ask for.
    pub fn groups(&self) -> Vec<dynctl_codegen::Group> {
        use dynctl_codegen::Group;
        let flags = [
            (self.regressor, Group::Regressor),
            (self.parameters, Group::Parameters),
            (self.derivatives, Group::Derivatives),
            (self.centroidal, Group::Centroidal),
        ];
        flags.into_iter().filter(|f| f.0).map(|f| f.1).collect()
    }
}

/// The description-parsing flags every subcommand takes ([`ParseOptions`](dynctl_codegen::ParseOptions),
/// and [`XacroOptions`](dynctl_codegen::XacroOptions) for a xacro file).
#[derive(Debug, Clone, clap::Args)]
pub struct ParseArgs {
    /// Accept inertias that are not positive semi-definite or break the triangle inequality,
    /// as written, with a warning (M may then be indefinite).
    #[arg(long)]
    pub allow_nonphysical_inertia: bool,
    /// Accept a model in which some joint's motion moves no mass or inertia (links without
    /// `<inertial>`: M singular), with a warning, for kinematics only (q̈ and M⁻¹ are then
    /// not finite).
    #[arg(long)]
    pub allow_massless: bool,
    /// Make the root link a free-flying base (Pinocchio's free-flyer: q = base position,
    /// quaternion x y z w, joints; v = base linear and angular velocity in the base frame,
    /// joints). A URDF `floating` joint at the root means the same without this flag.
    #[arg(long)]
    pub floating_base: bool,
    /// The order of sibling joints: `file` (the description's, the default) or `pinocchio`
    /// (by joint name, as Pinocchio's URDF parser orders them).
    #[arg(long, value_name = "ORDER", value_parser = parse_joint_order)]
    pub joint_order: Option<dynctl_codegen::JointOrder>,
    /// Raise (or lower) the ceilings on the description: `bytes=N,nodes=N,depth=N`, any of
    /// them (default: bytes=67108864, nodes=1000000, depth=64).
    #[arg(long, value_name = "LIMITS", value_parser = parse_limits)]
    pub limits: Option<dynctl_codegen::Limits>,
    /// A xacro argument, `NAME=VALUE` (repeat for several): `$(arg NAME)` in a xacro file,
    /// overriding its `<xacro:arg name="NAME" default="…"/>`.
    #[arg(long = "xacro-arg", value_name = "NAME=VALUE", value_parser = parse_pair)]
    pub xacro_args: Vec<(String, String)>,
    /// A package's directory, `NAME=DIR` (repeat for several): `$(find NAME)` and
    /// `package://NAME/…` in a xacro file (default: searched on ROS_PACKAGE_PATH and
    /// AMENT_PREFIX_PATH).
    #[arg(long = "package", value_name = "NAME=DIR", value_parser = parse_pair)]
    pub packages: Vec<(String, String)>,
}

/// Parses `NAME=VALUE` (`--xacro-arg`, `--package`).
fn parse_pair(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((name, value)) if !name.trim().is_empty() => {
            Ok((name.trim().to_string(), value.to_string()))
        }
        _ => Err(format!("`{text}`: expected NAME=VALUE")),
    }
}

/// Parses `--joint-order`: `file` or `pinocchio`.
fn parse_joint_order(text: &str) -> Result<dynctl_codegen::JointOrder, String> {
    dynctl_codegen::JointOrder::from_name(text).ok_or_else(|| {
        format!(
            "unknown joint order `{text}` (expected {})",
            dynctl_codegen::JointOrder::NAMES.join(" or ")
        )
    })
}

/// Parses `--limits`: comma-separated `bytes=N`, `nodes=N`, `depth=N`, the rest the defaults.
fn parse_limits(text: &str) -> Result<dynctl_codegen::Limits, String> {
    let mut limits = dynctl_codegen::Limits::DEFAULT;
    for part in text.split(',') {
        let (key, value) = part
            .split_once('=')
            .ok_or_else(|| format!("`{part}`: expected NAME=N (bytes, nodes or depth)"))?;
        let n: usize = value.trim().parse().map_err(|e| format!("`{part}`: {e}"))?;
        match key.trim() {
            "bytes" => limits.max_bytes = n,
            "nodes" => limits.max_nodes = n,
            "depth" => limits.max_depth = n,
            other => return Err(format!("unknown limit `{other}` (bytes, nodes or depth)")),
        }
    }
    Ok(limits)
}

impl ParseArgs {
    /// The parse options these flags ask for.
    pub fn options(&self) -> dynctl_codegen::ParseOptions {
        dynctl_codegen::ParseOptions {
            allow_nonphysical_inertia: self.allow_nonphysical_inertia,
            allow_massless: self.allow_massless,
            floating_base: self.floating_base,
            joint_order: self.joint_order.unwrap_or_default(),
            limits: self.limits.unwrap_or_default(),
        }
    }

    /// The xacro arguments and packages these flags give.
    pub fn xacro(&self) -> dynctl_codegen::XacroOptions {
        dynctl_codegen::XacroOptions {
            args: self.xacro_args.clone(),
            packages: self
                .packages
                .iter()
                .map(|(name, dir)| (name.clone(), dir.into()))
                .collect(),
        }
    }

    /// Loads the description at `path` with these flags (a xacro file expanded with the
    /// `--xacro-arg` and `--package` values).
    pub fn load(
        &self,
        path: &std::path::Path,
    ) -> Result<dynctl_codegen::Parsed, dynctl_codegen::Error> {
        let name = path.display().to_string();
        dynctl_codegen::load_description(path, &name, self.options(), &self.xacro())
            .map(|l| l.parsed)
    }
}

/// Prints each warning on stderr as `warning: FILE:LINE: …`.
pub fn print_warnings(warnings: &[dynctl_codegen::Warning]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Writes `text` on stdout. A reader that stops early (`| head`) closes the pipe: that ends the
/// output quietly instead of panicking as `print!` does; other write errors are returned.
pub fn print_out(text: &str) -> Result<(), Box<dyn std::error::Error>> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("cannot write to stdout: {e}").into())
        }
        _ => Ok(()),
    }
}

/// Runs a parsed command line; an `Err` is printed on stderr and exits with status 1.
pub fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Check(args) => check::run(&args),
        Command::Stats(args) => stats::run(&args),
        Command::Generate(args) => generate::run(&args),
        Command::Functions(args) => functions::run(&args),
    }
}
