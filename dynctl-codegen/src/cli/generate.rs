//! `dynctl-codegen generate ROBOT [--tip LINK] [--name TypeName] [--gravity X,Y,Z]
//! [--frame LINK]… [--centroidal] [--xacro-arg NAME=VALUE]… [--package NAME=DIR]… [-o FILE]`:
//! prints (or writes) the generated Rust for a description.

use dynctl_codegen::{generate, Options};
use std::path::PathBuf;

/// Arguments of `generate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The robot description: URDF, xacro or MJCF (`.urdf`, `.xml`, `.mjcf`: MJCF when the
    /// root element is `<mujoco>`, xacro when it declares the xacro namespace; `.xacro`) or
    /// `.yaml`/`.yml` (otherwise by content).
    pub robot: PathBuf,
    /// The tip frame (a link name); default: the model's default tip.
    #[arg(long)]
    pub tip: Option<String>,
    /// The generated type's name; default: the robot name in CamelCase.
    #[arg(long)]
    pub name: Option<String>,
    /// Gravity in the base frame, m/s², as `X,Y,Z`; default: the description's.
    #[arg(long, value_parser = parse_gravity, allow_hyphen_values = true)]
    pub gravity: Option<[f64; 3]>,
    /// The opt-in groups.
    #[command(flatten)]
    pub groups: super::GroupArgs,
    /// A frame (link name) of the generated `FramesModel` (pose, Jacobian and J̇q̇ per frame);
    /// repeat for several, in `FrameId` order.
    #[arg(long = "frame", value_name = "FRAME")]
    pub frames: Vec<String>,
    /// Each joint's armature (rotor inertia), in joint order, as `A1,A2,…` (default: the
    /// description's).
    #[arg(long, value_delimiter = ',')]
    pub armature: Option<Vec<f64>>,
    /// The path the generated code names the runtime by (default `::dynctl_runtime`;
    /// `::dynctl` for a crate that depends on the facade only).
    #[arg(long, value_name = "PATH")]
    pub runtime: Option<String>,
    /// How the description is read.
    #[command(flatten)]
    pub parse: super::ParseArgs,
    /// Output file; stdout when absent.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

fn parse_gravity(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!("expected X,Y,Z (three numbers), got `{s}`"));
    };
    let num = |t: &str| {
        t.parse::<f64>()
            .map_err(|_| format!("`{t}` is not a number"))
    };
    Ok([num(x)?, num(y)?, num(z)?])
}

/// Generates and prints or writes the code.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let parsed = args.parse.load(&args.robot)?;
    super::print_warnings(&parsed.warnings);
    let model = parsed.model;
    let opts = Options {
        tip: args.tip.clone(),
        name: args.name.clone(),
        gravity: args.gravity,
        groups: args.groups.groups(),
        armature: args.armature.clone(),
        frames: args.frames.clone(),
        runtime: args.runtime.clone(),
    };
    let source = args.robot.display().to_string();
    let generated = generate(&model, &source, &opts)?;
    match &args.output {
        Some(path) => std::fs::write(path, generated.code)
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?,
        None => super::print_out(&generated.code)?,
    }
    Ok(())
}
