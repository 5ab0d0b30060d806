//! The items of the per-frame functions (`Group::Frames`): each frame's functions as
//! associated functions of the type, the trait methods that select one by its
//! [`FrameId`](dynctl_runtime::FrameId), the `FRAME_NAMES` constant and the enum of the
//! frames.

use super::{return_type, trait_of};
use crate::naming::{code_name, type_name_for};
use crate::trace::FunctionSet;
use dynctl_runtime::registry::Group;
use std::collections::BTreeSet;
use std::fmt::Write;

/// The trait methods of the per-frame functions: `match frame.index()` over the frames'
/// functions (the last frame's as the catch-all arm, a `FrameId<F>` being below F).
pub(super) fn dispatch(set: &FunctionSet, rt: &str) -> String {
    let per_frame: BTreeSet<_> = set
        .functions
        .iter()
        .filter(|f| f.frame.is_some())
        .map(|f| f.function)
        .collect();
    let mut out = String::new();
    for function in per_frame {
        let spec = function.spec();
        let params: Vec<String> = spec
            .inputs
            .iter()
            .map(|k| {
                let len = k.len(&set.dims);
                format!("{}: &{rt}::nalgebra::SVector<T, {len}>", k.name())
            })
            .collect();
        let call: Vec<&str> = spec.inputs.iter().map(|k| k.name()).collect();
        let mut arms = String::new();
        let last = set.frames.len().saturating_sub(1);
        for k in 0..set.frames.len() {
            let pattern = if k == last {
                "_".to_string()
            } else {
                k.to_string()
            };
            let _ = writeln!(
                arms,
                "{pattern} => Self::{}({}),",
                code_name(spec.name, Some(k)),
                call.join(", ")
            );
        }
        let _ = write!(
            out,
            "/// {doc}\n#[inline]\nfn {name}<T: {rt}::Real>(&self, frame: {rt}::FrameId<{f}>, {params}) -> {ret} {{\n\
             match frame.index() {{\n{arms}}}\n}}\n",
            doc = spec.doc,
            name = spec.name,
            f = set.frames.len(),
            params = params.join(", "),
            ret = return_type(set, function, rt),
        );
    }
    out
}

/// The inherent items of the frames (`FRAME_NAMES`, the per-frame functions) and the frame
/// enum `{Type}Frame`; nothing when no frame was traced.
pub(super) fn items(set: &FunctionSet, (type_name, rt): (&str, &str), per_frame: &str) -> String {
    if set.frames.is_empty() || !set.functions.iter().any(|f| f.frame.is_some()) {
        return String::new();
    }
    let f = set.frames.len();
    let names: Vec<String> = set.frames.iter().map(|(_, n)| format!("{n:?}")).collect();
    let enum_name = format!("{type_name}Frame");
    let variants = variant_names(set);
    let (_, frames_trait) = trait_of(Group::Frames, &set.dims);
    let mut decl = String::new();
    let mut all = Vec::new();
    for (k, ((_, frame), v)) in set.frames.iter().zip(&variants).enumerate() {
        let _ = writeln!(decl, "/// Frame `{frame}`.\n{v} = {k},");
        all.push(format!("{enum_name}::{v}"));
    }
    format!(
        r#"
#[allow(clippy::all, clippy::pedantic, clippy::nursery, unused_variables, unused_mut, unused_parens)]
impl {type_name} {{
    /// The frames of [`{frames_trait}`]({rt}::{frames_trait}), in [`FrameId`]({rt}::FrameId) order.
    pub const FRAME_NAMES: [&'static str; {f}] = [{names}];
    {per_frame}
}}

/// The frames of [`{type_name}`]'s [`{frames_trait}`]({rt}::{frames_trait}):
/// `model.frame_jacobian({enum_name}::{first}.into(), &q)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum {enum_name} {{
{decl}}}

impl {enum_name} {{
    /// Every frame, in order.
    pub const ALL: [{enum_name}; {f}] = [{all}];
}}

impl From<{enum_name}> for {rt}::FrameId<{f}> {{
    fn from(frame: {enum_name}) -> Self {{
        {rt}::FrameId::all()[frame as usize]
    }}
}}
"#,
        names = names.join(", "),
        first = variants[0],
        all = all.join(", "),
    )
}

/// The enum variants: each frame name in CamelCase, or `Frame{k}` where that is not unique.
fn variant_names(set: &FunctionSet) -> Vec<String> {
    let camel: Vec<String> = set.frames.iter().map(|(_, n)| type_name_for(n)).collect();
    camel
        .iter()
        .enumerate()
        .map(|(k, c)| match camel.iter().filter(|d| *d == c).count() {
            1 => c.clone(),
            _ => format!("Frame{k}"),
        })
        .collect()
}
