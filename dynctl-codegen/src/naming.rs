//! The names generated code gives things: the type's (from the robot's), the frame enum's
//! variants (from the frames'), and a per-frame function's.

/// The type name derived from a robot name: `CamelCase` of its alphanumeric words, prefixed
/// with `Robot` when it would start with a digit.
pub fn type_name_for(robot: &str) -> String {
    let mut out = String::new();
    for word in robot
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
    {
        let mut cs = word.chars();
        if let Some(c) = cs.next() {
            out.push(c.to_ascii_uppercase());
            out.extend(cs);
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert_str(0, "Robot");
    }
    out
}

/// Whether `s` can name the generated type: an ASCII identifier Rust accepts (no keyword).
pub(crate) fn valid_ident(s: &str) -> bool {
    let mut cs = s.chars();
    matches!(cs.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && syn::parse_str::<syn::Ident>(s).is_ok()
}

/// The name of a generated function: the trait method's `name`, with `_{k}` for the function
/// of frame `k` of a per-frame group (`frame_jacobian_1`).
pub fn code_name(name: &str, frame: Option<usize>) -> String {
    match frame {
        Some(k) => format!("{name}_{k}"),
        None => name.to_string(),
    }
}
