//! `dynctl-codegen functions [--floating-base] [--regressor] [--parameters] [--derivatives]
//! [--centroidal]`: the trait methods `generate` writes with the same flags, from the registry,
//! so that a script calling every generated function (`scripts/compile-cost.sh`) keeps no list
//! of its own.

use dynctl_codegen::trace::TraceOptions;
use dynctl_codegen::Function;
use dynctl_runtime::registry::{Dim, Dims};

/// Arguments of `functions`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// List the floating-base forms (`FloatingModel<NQ, NV>`, …): what `generate
    /// --floating-base` writes, every function but the single-tip kinematics.
    #[arg(long)]
    pub floating_base: bool,
    /// The opt-in groups, as `generate` takes them (a group's companions come with it).
    #[command(flatten)]
    pub groups: super::GroupArgs,
}

/// Prints the listing on stdout.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    super::print_out(&listing(&args.groups.groups(), args.floating_base))
}

/// One line per function `generate` writes for the opt-in `groups` (on a free-flying base when
/// `floating`), in the generated code's order: `TRAIT GENERICS NAME INPUTS`, the trait
/// ([`Group::trait_id`](dynctl_codegen::Group::trait_id)), its const generic arguments by the
/// names its docs give them, comma-separated (`N`; `NQ,NV,P`), the method, and its argument
/// vectors in signature order, comma-separated (`q,qd,qdd`: [`InputKind::name`]). The
/// [`Group::Frames`](dynctl_codegen::Group::Frames) functions, which a description's list of
/// frames turns on, are not listed.
///
/// [`InputKind::name`]: dynctl_runtime::registry::InputKind::name
pub fn listing(groups: &[dynctl_codegen::Group], floating: bool) -> String {
    let options = TraceOptions::with_groups(groups, Vec::new());
    options
        .functions(floating)
        .into_iter()
        .map(|f| line(f, floating))
        .collect()
}

/// The listing's line of `f`.
fn line(f: Function, floating: bool) -> String {
    let spec = f.spec();
    let id = spec.group.trait_id(&sizes(floating));
    let generics: Vec<String> = id.generics.iter().map(|&d| generic_name(d)).collect();
    let inputs: Vec<&str> = spec.inputs.iter().map(|k| k.name()).collect();
    format!(
        "{} {} {} {}\n",
        id.name,
        generics.join(","),
        spec.name,
        inputs.join(",")
    )
}

/// Sizes that choose the fixed- or floating-base traits ([`Dims::is_floating`]: `q` one entry
/// longer than `v` on a free-flying base); the traits' names and generics depend on nothing
/// else.
fn sizes(floating: bool) -> Dims {
    let nv = usize::from(floating) * 6;
    Dims {
        dof: 0,
        nq: nv + usize::from(floating),
        nv,
        params: 0,
        base: 0,
        frames: 0,
    }
}

/// The name of a trait's const generic argument, as the traits' docs write it.
fn generic_name(d: Dim) -> String {
    let name = match d {
        Dim::Dof => "N",
        Dim::Nq => "NQ",
        Dim::Nv => "NV",
        Dim::Params => "P",
        Dim::Base => "B",
        Dim::Frames => "F",
        Dim::Fixed(k) => return k.to_string(),
    };
    name.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynctl_codegen::Group;

    #[test]
    fn fixed_base_lists_the_robot_model_methods_then_the_groups_asked_for() {
        let robot = listing(&[], false);
        let names: Vec<&str> = robot
            .lines()
            .map(|l| l.split(' ').nth(2).unwrap())
            .collect();
        let want: Vec<&str> = Function::ALL
            .iter()
            .filter(|f| f.spec().group == Group::Robot)
            .map(|f| f.name())
            .collect();
        assert_eq!(names, want);
        assert_eq!(
            robot.lines().next(),
            Some("RobotModel N forward_kinematics q")
        );
        assert!(robot.contains("\nRobotModel N forward_dynamics q,qd,tau\n"));
        // The regressor brings its companion, the base regressor; Robot's lines come first.
        let regressor = listing(&[Group::Regressor], false);
        assert!(regressor.starts_with(&robot), "{regressor}");
        let added: Vec<&str> = regressor[robot.len()..].lines().collect();
        assert_eq!(
            added,
            [
                "RegressorModel N,P regressor q,qd,qdd",
                "RegressorModel N,P regressor_reference q,qd,qd_r,qdd_r",
                "BaseRegressorModel N,B base_regressor q,qd,qdd",
                "BaseRegressorModel N,B base_regressor_reference q,qd,qd_r,qdd_r",
            ]
        );
    }

    #[test]
    fn floating_base_lists_the_floating_traits_without_the_tip_kinematics() {
        let all = [
            Group::Regressor,
            Group::Parameters,
            Group::Derivatives,
            Group::Centroidal,
        ];
        let text = listing(&all, true);
        let lines: Vec<&str> = text.lines().collect();
        let want = Function::ALL
            .iter()
            .filter(|f| f.on_floating_base() && f.spec().group != Group::Frames);
        assert_eq!(lines.len(), want.count(), "{text}");
        for l in &lines {
            let fields: Vec<&str> = l.split(' ').collect();
            assert_eq!(fields.len(), 4, "{l}");
            assert!(fields[0].starts_with("Floating"), "{l}");
            assert!(fields[1].starts_with("NQ,NV"), "{l}");
            let f = Function::from_name(fields[2]).expect("a registry function");
            assert!(f.on_floating_base(), "{l}");
        }
        assert!(lines.contains(&"FloatingModel NQ,NV mass_matrix q"));
        assert!(lines.contains(&"FloatingRegressorModel NQ,NV,P regressor q,qd,qdd"));
        assert!(lines.contains(&"FloatingDerivativeModel NQ,NV gravity_derivative q"));
        assert!(!text.contains("forward_kinematics"), "{text}");
    }
}
