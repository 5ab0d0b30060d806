//! # dynctl-macros
//!
//! `robot_model!("robots/arm.urdf")` in item position expands to a unit struct implementing
//! `dynctl_runtime::RobotModel<N>` with closed-form, straight-line dynamics of that robot: the
//! code `dynctl-codegen generate` prints. The path is relative to the calling crate's
//! `CARGO_MANIFEST_DIR`; the expansion includes the file with `include_bytes!`, so cargo
//! rebuilds when it changes. The calling crate must depend on `dynctl-runtime`.
//!
//! Options, after the path, comma-separated:
//! - `name = Arm`: the type's name (default: the robot name in CamelCase);
//! - `tip = "tool0"`: the tip frame (default: the model's default tip);
//! - `gravity = [0.0, 0.0, -9.81]`: gravity in the base frame, m/s² (default: the
//!   description's);
//! - `armature = [I_a1, …]`: each joint's armature, in joint order;
//! - `allow_nonphysical_inertia = true`: accept an inertia that is not positive semi-definite
//!   or breaks the triangle inequality, as written; each such link is reported as a compiler
//!   warning (a `deprecated` note) at the path literal, and M may be indefinite;
//! - `allow_massless = true`: accept a model in which some joint's motion moves no mass or
//!   inertia (links without `<inertial>`, so M is singular), for kinematics only; each such
//!   joint is reported as a compiler warning at the path literal;
//! - `floating_base = true`: the description's root link is a free-flying base (Pinocchio's
//!   free-flyer; a URDF `floating` joint from a massless root means the same without it);
//! - `joint_order = "pinocchio"`: sibling joints by name, as Pinocchio's URDF parser orders
//!   them (default `"file"`: the description's order);
//! - `frames = ["left_gripper", "right_gripper"]`: also implement `FramesModel<N, F>` (pose,
//!   Jacobian and `J̇q̇` of each frame, addressed by `FrameId` or the generated `{Name}Frame`
//!   enum, and the fused `frames_dynamics_terms` over all of them with `M` and `n`);
//! - `NAME = true` for an opt-in group: `regressor`, `parameters`, `derivatives`, `centroidal`;
//! - `xacro_args = { ur_type = "ur5e", prefix = "left_" }`: the arguments of a xacro file
//!   (`.xacro`, or XML declaring the xacro namespace, is expanded first);
//! - `packages = { ur_description = "vendor/ur_description" }`: the directories (relative to
//!   `CARGO_MANIFEST_DIR`) of the packages a xacro file names by `$(find …)` or
//!   `package://…` (default: searched on `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`).
//!
//! Every file a xacro expansion reads (includes, YAML) is included with `include_bytes!` too,
//! so cargo rebuilds when any of them changes.
//!
//! A missing file, a bad description, an unknown tip or option is a compile error at the
//! offending literal, carrying the parser's message.
//!
//! ```ignore
//! dynctl_macros::robot_model!("robots/ur5.urdf", name = Ur5, tip = "tool0");
//! ```

use proc_macro::TokenStream;
use proc_macro2::Span;
use quote::quote;
use std::path::{Path, PathBuf};
use syn::parse::{Parse, ParseStream};
use syn::{Expr, ExprLit, ExprUnary, Ident, Lit, LitStr, Token, UnOp};

#[cfg(test)]
mod compile_errors;

/// Expands to the generated dynamics type of a robot description (see the crate docs).
#[proc_macro]
pub fn robot_model(input: TokenStream) -> TokenStream {
    // Paths are relative to the calling crate.
    let dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_default();
    match expand(syn::parse_macro_input!(input as Args), &dir) {
        Ok(ts) => ts.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

struct Args {
    /// The path of the runtime crate when the facade passes its own `$crate` through the hidden
    /// `@runtime PATH,` prefix; `None`: generated code names `::dynctl_runtime`.
    runtime: Option<proc_macro2::TokenStream>,
    path: LitStr,
    name: Option<Ident>,
    tip: Option<LitStr>,
    gravity: Option<([f64; 3], Span)>,
    /// `armature = [I_a1, …]`, one per joint.
    armature: Option<(Vec<f64>, Span)>,
    /// `frames = ["left_gripper", …]`: the frames of the `FramesModel`.
    frames: Option<(Vec<String>, Span)>,
    /// Opt-in function groups (`NAME = true`).
    groups: Vec<dynctl_codegen::Group>,
    /// `allow_nonphysical_inertia = true`, `allow_massless = true`, `floating_base = true`,
    /// `joint_order = "pinocchio"`.
    parse: dynctl_codegen::ParseOptions,
    /// `xacro_args = { NAME = "VALUE", … }`.
    xacro_args: Vec<(String, String)>,
    /// `packages = { NAME = "DIR", … }` (DIR relative to the manifest directory).
    packages: Vec<(String, String)>,
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut runtime = None;
        if input.peek(Token![@]) {
            input.parse::<Token![@]>()?;
            let kw: Ident = input.parse()?;
            if kw != "runtime" {
                return Err(syn::Error::new(kw.span(), "expected `@runtime PATH,`"));
            }
            let mut path = proc_macro2::TokenStream::new();
            while !input.peek(Token![,]) {
                path.extend([input.parse::<proc_macro2::TokenTree>()?]);
            }
            input.parse::<Token![,]>()?;
            runtime = Some(path);
        }
        let path: LitStr = input.parse()?;
        let mut args = Args {
            runtime,
            path,
            name: None,
            tip: None,
            gravity: None,
            armature: None,
            frames: None,
            groups: Vec::new(),
            parse: dynctl_codegen::ParseOptions::default(),
            xacro_args: Vec::new(),
            packages: Vec::new(),
        };
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            match key.to_string().as_str() {
                "name" => args.name = Some(input.parse()?),
                "tip" => args.tip = Some(input.parse()?),
                "gravity" => {
                    let e: syn::ExprArray = input.parse()?;
                    let span = syn::spanned::Spanned::span(&e);
                    let vals: Vec<f64> = e.elems.iter().map(number).collect::<syn::Result<_>>()?;
                    let [x, y, z] = vals[..] else {
                        return Err(syn::Error::new(
                            span,
                            "gravity takes three numbers [x, y, z]",
                        ));
                    };
                    args.gravity = Some(([x, y, z], span));
                }
                "allow_nonphysical_inertia" => {
                    let on: syn::LitBool = input.parse()?;
                    args.parse.allow_nonphysical_inertia = on.value;
                }
                "allow_massless" => {
                    let on: syn::LitBool = input.parse()?;
                    args.parse.allow_massless = on.value;
                }
                "joint_order" => {
                    let order: LitStr = input.parse()?;
                    args.parse.joint_order = dynctl_codegen::JointOrder::from_name(&order.value())
                        .ok_or_else(|| {
                            syn::Error::new(
                                order.span(),
                                format!(
                                    "unknown joint order `{}`; expected {}",
                                    order.value(),
                                    dynctl_codegen::JointOrder::NAMES.join(" or ")
                                ),
                            )
                        })?;
                }
                "floating_base" => {
                    let on: syn::LitBool = input.parse()?;
                    args.parse.floating_base = on.value;
                }
                "armature" => {
                    let e: syn::ExprArray = input.parse()?;
                    let span = syn::spanned::Spanned::span(&e);
                    let vals: Vec<f64> = e.elems.iter().map(number).collect::<syn::Result<_>>()?;
                    args.armature = Some((vals, span));
                }
                "xacro_args" => args.xacro_args.extend(pairs(input)?),
                "packages" => args.packages.extend(pairs(input)?),
                "frames" => {
                    let e: syn::ExprArray = input.parse()?;
                    let span = syn::spanned::Spanned::span(&e);
                    let names = e.elems.iter().map(string).collect::<syn::Result<_>>()?;
                    args.frames = Some((names, span));
                }
                other => match dynctl_codegen::Group::from_option(other) {
                    Some(group) => {
                        let on: syn::LitBool = input.parse()?;
                        args.groups.retain(|&g| g != group);
                        if on.value {
                            args.groups.push(group);
                        }
                    }
                    None => return Err(unknown_option(&key)),
                },
            }
        }
        Ok(args)
    }
}

/// The error for an option key the macro does not know, listing those it does.
fn unknown_option(key: &Ident) -> syn::Error {
    let mut known = vec![
        "name",
        "tip",
        "gravity",
        "armature",
        "frames",
        "allow_nonphysical_inertia",
        "allow_massless",
        "floating_base",
        "joint_order",
        "xacro_args",
        "packages",
    ];
    known.extend(dynctl_codegen::Group::ALL.iter().filter_map(|g| g.option()));
    syn::Error::new(
        key.span(),
        format!(
            "unknown option `{key}`; expected one of: {}",
            known.join(", ")
        ),
    )
}

/// `{ NAME = "VALUE", … }`: a value is a string, number or boolean literal.
fn pairs(input: ParseStream) -> syn::Result<Vec<(String, String)>> {
    let content;
    syn::braced!(content in input);
    let mut out = Vec::new();
    while !content.is_empty() {
        let name: Ident = content.parse()?;
        content.parse::<Token![=]>()?;
        let value = match content.parse::<Lit>()? {
            Lit::Str(s) => s.value(),
            Lit::Int(i) => i.base10_digits().to_string(),
            Lit::Float(f) => f.base10_digits().to_string(),
            Lit::Bool(b) => b.value.to_string(),
            other => {
                return Err(syn::Error::new_spanned(
                    other,
                    "expected a string, number or boolean",
                ))
            }
        };
        out.push((name.to_string(), value));
        if !content.is_empty() {
            content.parse::<Token![,]>()?;
        }
    }
    Ok(out)
}

/// A string literal.
fn string(e: &Expr) -> syn::Result<String> {
    match e {
        Expr::Lit(ExprLit {
            lit: Lit::Str(s), ..
        }) => Ok(s.value()),
        other => Err(syn::Error::new_spanned(
            other,
            "expected a frame name (a string)",
        )),
    }
}

/// A numeric literal, possibly negated.
fn number(e: &Expr) -> syn::Result<f64> {
    match e {
        Expr::Lit(ExprLit {
            lit: Lit::Float(f), ..
        }) => f.base10_parse(),
        Expr::Lit(ExprLit {
            lit: Lit::Int(i), ..
        }) => i.base10_parse::<i64>().map(|v| v as f64),
        Expr::Unary(ExprUnary {
            op: UnOp::Neg(_),
            expr,
            ..
        }) => number(expr).map(|v| -v),
        other => Err(syn::Error::new_spanned(other, "expected a number")),
    }
}

/// The expansion of one invocation whose paths are relative to `dir` (the calling crate's
/// manifest directory), or the compile error at the token it is about.
fn expand(args: Args, dir: &Path) -> syn::Result<proc_macro2::TokenStream> {
    let rel = args.path.value();
    let path: PathBuf = dir.join(Path::new(&rel));
    if let Err(e) = std::fs::metadata(&path) {
        let detail = format!("{rel}: cannot read: {e}");
        return Err(syn::Error::new(args.path.span(), detail));
    }
    let xacro = dynctl_codegen::XacroOptions {
        args: args.xacro_args.clone(),
        packages: args
            .packages
            .iter()
            .map(|(name, d)| (name.clone(), dir.join(d)))
            .collect(),
    };
    let loaded = dynctl_codegen::load_description(&path, &rel, args.parse, &xacro)
        .map_err(|e| syn::Error::new(args.path.span(), e.to_string()))?;
    let parsed = loaded.parsed;
    let warnings = warnings_at(args.path.span(), &parsed.warnings);
    let model = parsed.model;
    let name = args.name.as_ref().map(Ident::to_string);
    // A `$crate` has no text to print: the code names the runtime by an alias of the path, one
    // per type (two models in one module do not collide), bound by a `use` next to it.
    let alias = args.runtime.as_ref().map(|_| {
        let type_name = name
            .clone()
            .unwrap_or_else(|| dynctl_codegen::naming::type_name_for(&model.name));
        format!("__dynctl_runtime_{type_name}")
    });
    let opts = dynctl_codegen::Options {
        tip: args.tip.as_ref().map(LitStr::value),
        name,
        gravity: args.gravity.map(|(g, _)| g),
        groups: args.groups.clone(),
        armature: args.armature.as_ref().map(|(a, _)| a.clone()),
        frames: args
            .frames
            .as_ref()
            .map_or_else(Vec::new, |(f, _)| f.clone()),
        runtime: alias.clone(),
    };
    let generated = dynctl_codegen::generate(&model, &rel, &opts).map_err(|e| {
        // Point at the option the error is about (by its kind) when there is one.
        use dynctl_codegen::ErrorKind;
        let option = match e.kind() {
            ErrorKind::UnknownTip => args.tip.as_ref().map(LitStr::span),
            ErrorKind::UnknownFrame => args.frames.as_ref().map(|(_, s)| *s),
            ErrorKind::InvalidName => args.name.as_ref().map(Ident::span),
            ErrorKind::InvalidGravity => args.gravity.as_ref().map(|(_, s)| *s),
            ErrorKind::InvalidArmature => args.armature.as_ref().map(|(_, s)| *s),
            _ => None,
        };
        syn::Error::new(option.unwrap_or(args.path.span()), e.to_string())
    })?;
    let code: proc_macro2::TokenStream = generated.code.parse().map_err(|e| {
        syn::Error::new(args.path.span(), format!("generated code did not lex: {e}"))
    })?;
    // The alias is a valid identifier: generation accepted the type name it ends with.
    let runtime_alias = match (&args.runtime, &alias) {
        (Some(path), Some(alias)) => {
            let alias = Ident::new(alias, Span::call_site());
            quote! { use #path as #alias; }
        }
        _ => proc_macro2::TokenStream::new(),
    };
    // Every file read: cargo rebuilds when one changes.
    let files = loaded.files.iter().map(|f| {
        let abs = f.to_string_lossy().into_owned();
        quote! { const _: &[u8] = include_bytes!(#abs); }
    });
    Ok(quote! {
        #runtime_alias
        #code
        #(#files)*
        #warnings
    })
}

/// Surfaces each description warning as a compiler warning at `span` (the path literal): stable
/// proc macros cannot emit warnings, but the use of a `#[deprecated]` item is one, with its note.
fn warnings_at(span: Span, warnings: &[dynctl_codegen::Warning]) -> proc_macro2::TokenStream {
    warnings
        .iter()
        .map(|w| {
            let note = w.to_string();
            quote::quote_spanned! {span=>
                const _: () = {
                    #[deprecated(note = #note)]
                    struct RobotDescriptionWarning;
                    let _ = RobotDescriptionWarning;
                };
            }
        })
        .collect()
}
