//! Shared helpers of the dynctl examples: loading the shipped robots, choosing their tip,
//! output paths and tables.
#![warn(missing_docs)]

pub mod adaptive;
pub mod identification;
pub mod lecture;
pub mod lqr;

use dynctl::nalgebra::SVector;
use dynctl::{GenericModel, Model, Record, RobotModel};
use std::path::{Path, PathBuf};

/// The workspace root (where `robots/` lives), independent of the current directory.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// Loads `robots/<file>` from the workspace, exiting with the loader's message on failure.
pub fn load_robot(file: &str) -> Model {
    let path = workspace_root().join("robots").join(file);
    match dynctl_codegen::load_model(&path) {
        Ok(model) => model,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

/// The Panda's tool frame: the hand's TCP when the description has it, else the flange.
pub fn panda_tip(model: &Model) -> Option<&'static str> {
    ["panda_hand_tcp", "panda_hand", "panda_link8"]
        .into_iter()
        .find(|n| model.frame_index(n).is_some())
}

/// Wraps `model` with `N` joints and tip `tip`, exiting with the message on failure.
pub fn generic<const N: usize>(model: Model, tip: Option<&str>) -> GenericModel<N> {
    GenericModel::new(model, tip).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1);
    })
}

/// The Panda's "ready" configuration (arm joints), fingers (if any) half open.
pub fn panda_ready<const N: usize>() -> SVector<f64, N> {
    let arm = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    SVector::from_fn(|i, _| if i < 7 { arm[i] } else { 0.02 })
}

/// A joint-space offset for the arm joints (the fingers held: zero).
pub fn arm_offset<const N: usize>(arm: [f64; 7]) -> SVector<f64, N> {
    SVector::from_fn(|i, _| if i < 7 { arm[i] } else { 0.0 })
}

/// The diagonal of `M(q)`: the effective inertia used to scale PD/PID gains.
pub fn mass_diagonal<const N: usize, R: RobotModel<N>>(
    robot: &R,
    q: &SVector<f64, N>,
) -> SVector<f64, N> {
    robot.mass_matrix(q).diagonal()
}

/// The output path: the first command-line argument, else `target/<default>` under the
/// current directory.
pub fn output_path(default: &str) -> PathBuf {
    std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new("target").join(default))
}

/// Named runs as [`Comparison::panel`](dynctl::sim::plot::Comparison::panel) takes
/// them.
pub fn named<'a, const N: usize>(
    runs: &'a [(&'static str, Record<N>)],
) -> Vec<(&'a str, &'a Record<N>)> {
    runs.iter().map(|(n, r)| (*n, r)).collect()
}
