//! `dynctl-codegen stats ROBOT [--tip LINK] [--json] [--regressor] [--centroidal]
//! [--frame LINK]…`: operation counts of every traced function.

use dynctl_codegen::{stats, Group};
use std::path::PathBuf;

/// Arguments of `stats`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The robot description: URDF, xacro or MJCF (`.urdf`, `.xml`, `.mjcf`: MJCF when the
    /// root element is `<mujoco>`, xacro when it declares the xacro namespace; `.xacro`) or
    /// `.yaml`/`.yml` (otherwise by content).
    pub robot: PathBuf,
    /// The tip frame (a link name); the model's default tip when omitted.
    #[arg(long)]
    pub tip: Option<String>,
    /// Print a JSON object keyed by function name instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also trace the regressor functions and list the base parameters (B, each as its
    /// combination of standard parameters, and its nominal value).
    #[arg(long)]
    pub regressor: bool,
    /// Also trace the derivative functions (∂τ, ∂q̈, Ṁ, ∂g/∂q).
    #[arg(long)]
    pub derivatives: bool,
    /// Also trace the centroidal functions (centre of mass, its Jacobian, A_G, Ȧ_G q̇).
    #[arg(long)]
    pub centroidal: bool,
    /// A frame (link name) whose pose, Jacobian and J̇q̇ are traced (a row each, the frame
    /// named), with the fused `frames_dynamics_terms` over all listed frames; repeat for
    /// several, in `FrameId` order (as `generate --frame`).
    #[arg(long = "frame", value_name = "FRAME")]
    pub frames: Vec<String>,
    /// How the description is read.
    #[command(flatten)]
    pub parse: super::ParseArgs,
}

/// Traces the model and prints the operation counts on stdout.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let parsed = args.parse.load(&args.robot)?;
    super::print_warnings(&parsed.warnings);
    let model = parsed.model;
    let tip =
        match &args.tip {
            Some(name) => Some(model.frame_index(name).ok_or_else(|| {
                format!("{}: no frame `{name}` to use as tip", args.robot.display())
            })?),
            None => None,
        };
    let flags = [
        (args.regressor, Group::Regressor),
        (args.derivatives, Group::Derivatives),
        (args.centroidal, Group::Centroidal),
    ];
    let groups: Vec<Group> = flags.into_iter().filter(|f| f.0).map(|f| f.1).collect();
    let source = args.robot.display().to_string();
    let frames = dynctl_codegen::generate::frame_indices(&model, &args.frames, &source)?;
    let (table, set) = stats::op_table_with(&model, tip, &groups, &frames)?;
    if args.json {
        super::print_out(&table.render_json())?;
    } else {
        let text = table.render_text()
            + &stats::candidates_text(&set)
            + &stats::base_parameters_text(&set);
        super::print_out(&text)?;
    }
    Ok(())
}
