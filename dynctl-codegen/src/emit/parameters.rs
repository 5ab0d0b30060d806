//! The non-traced items of the regressor groups: the nominal parameters, the base parameters
//! (values, names, the map `K`) and the actuators, as constants of the generated type, and the
//! trait members that return them.

use crate::trace::FunctionSet;
use dynctl_runtime::algorithms::BODY_PARAMETERS;
use dynctl_runtime::registry::{Dims, Group};
use std::fmt::Write;

/// `impl Type { const … }` with the parameter constants, or nothing when no regressor group
/// was traced.
pub(super) fn constants(set: &FunctionSet, name: &str, rt: &str) -> String {
    let Some(data) = &set.parameters else {
        return String::new();
    };
    let (n, p, base) = (set.dof, data.pi.len(), &data.base);
    let base_body = match set.dims.is_floating() {
        true => " (the free-flying base's body first)",
        false => "",
    };
    let b = base.count();
    let list = |v: &mut dyn Iterator<Item = String>| v.collect::<Vec<_>>().join(", ");
    let pi = list(&mut data.pi.iter().map(|x| format!("{x:?}")));
    let nominal = base.apply(&data.pi);
    let pi_b = list(&mut nominal.iter().map(|x| format!("{x:?}")));
    let names = list(&mut base.names().iter().map(|s| format!("{s:?}")));
    let indices = list(&mut base.independent().iter().map(|k| k.to_string()));
    let mut map = Vec::new();
    for row in 0..b {
        for k in 0..p {
            let x = base.coefficient(row, k);
            if x != 0.0 {
                map.push(format!("({row}, {k}, {x:?})"));
            }
        }
    }
    let actuators = list(&mut data.actuators.iter().map(|a| {
        format!(
            "{rt}::Actuator {{ armature: {:?}, viscous: {:?}, coulomb: {:?}, offset: {:?} }}",
            a.armature, a.viscous, a.coulomb, a.offset
        )
    }));
    let mut doc = String::new();
    let std_names = standard_names_doc(set);
    for (k, s) in base.names().iter().enumerate() {
        let _ = writeln!(doc, "/// - `π_b[{k}]` = `{s}` = {:?}", nominal[k]);
    }
    format!(
        r#"
#[allow(clippy::all, clippy::pedantic, clippy::nursery)]
impl {name} {{
    /// The nominal inertial parameters π ({p}): per body{base_body}, Pinocchio's
    /// `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]` about the body frame
    /// origin; standard names {std_names}.
    pub const PARAMETERS: [f64; {p}] = [{pi}];
    /// The nominal base parameters π_b = K π ({b}):
    ///
{doc}    pub const BASE_PARAMETERS: [f64; {b}] = [{pi_b}];
    /// Each base parameter as its combination of standard ones.
    pub const BASE_PARAMETER_NAMES: [&'static str; {b}] = [{names}];
    /// The standard parameter (index into π) each base parameter starts from.
    pub const BASE_PARAMETER_INDICES: [usize; {b}] = [{indices}];
    /// The nonzero entries `(row, column, value)` of the map K ({b} × {p}), π_b = K π.
    pub const BASE_PARAMETER_MAP: [(usize, usize, f64); {m}] = [{map}];
    /// Each joint's armature and friction ({n}).
    pub const ACTUATORS: [{rt}::Actuator; {n}] = [{actuators}];
}}
"#,
        m = map.len(),
        map = map.join(", "),
    )
}

/// The standard parameter names for the docs (the bodies from 0, the free-flying base, or 1).
fn standard_names_doc(set: &FunctionSet) -> String {
    format!(
        "`m{{j}} MX{{j}} MY{{j}} MZ{{j}} XX{{j}} XY{{j}} YY{{j}} XZ{{j}} YZ{{j}} ZZ{{j}}` for body \
         j = {} … {}",
        usize::from(!set.dims.is_floating()),
        set.dof
    )
}

/// The trait members of `group` that return the constants.
pub(super) fn trait_items(group: Group, dims: &Dims, rt: &str) -> String {
    let (n, p, b) = (dims.dof, dims.params, dims.base);
    let na = format!("{rt}::nalgebra");
    // P = 10 N, or 10 (N + 1) with the free-flying base's body.
    let (bodies, p_is) = match dims.is_floating() {
        true => (n + 1, "10 (N + 1)"),
        false => (n, "10 N"),
    };
    let actuators = match dims.is_floating() {
        true => format!(
            "fn actuators(&self) -> impl ExactSizeIterator<Item = {rt}::Actuator> {{\n    \
             Self::ACTUATORS.into_iter()\n}}\n"
        ),
        false => {
            format!("fn actuators(&self) -> [{rt}::Actuator; {n}] {{\n    Self::ACTUATORS\n}}\n")
        }
    };
    match group {
        Group::Regressor => format!(
            "fn parameters(&self) -> {na}::SVector<f64, {p}> {{\n\
             {na}::SVector::from_column_slice(&Self::PARAMETERS)\n}}\n{actuators}"
        ),
        Group::BaseRegressor => format!(
            "fn base_parameters(&self) -> {na}::SVector<f64, {b}> {{\n\
             {na}::SVector::from_column_slice(&Self::BASE_PARAMETERS)\n}}\n\
             fn base_parameter_names(&self) -> [&str; {b}] {{\n    Self::BASE_PARAMETER_NAMES\n}}\n\
             fn base_parameter_indices(&self) -> [usize; {b}] {{\n    Self::BASE_PARAMETER_INDICES\n}}\n\
             fn base_parameter_map<const P: usize>(&self) -> {na}::SMatrix<f64, {b}, P> {{\n\
             const {{ assert!(P == {bp} * {bodies}, \"P must be {p_is}\") }};\n\
             let mut k = {na}::SMatrix::<f64, {b}, P>::zeros();\n\
             for &(row, col, x) in Self::BASE_PARAMETER_MAP.iter() {{\n    k[(row, col)] = x;\n}}\n\
             k\n}}\n",
            bp = BODY_PARAMETERS
        ),
        Group::Robot | Group::Parameters | Group::Derivatives | Group::Frames | Group::Centroidal => {
            String::new()
        }
    }
}
