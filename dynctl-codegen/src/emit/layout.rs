//! rustfmt's layout where prettyplease's differs, so that the generated text is rustfmt-clean.
//!
//! prettyplease breaks a line only at the maximum width; rustfmt's default heuristics also
//! break a call whose arguments are wider than `fn_call_width`, and pack an array of short
//! elements several to a line ("mixed" layout). The printer meets both: long `fma(..)` calls
//! (wide float constants) and the joint-name array of a robot with many short joint names.
//! prettyplease also breaks a line beyond its own margin (89) where rustfmt keeps an array that
//! fits `array_width` on one line (the frame enum's `ALL` of two long variant paths).
//! It moves a trailing method call of a statement beyond its margin to a line of its own (the
//! zero matrices' `[[z; R]; C].into()`), where rustfmt keeps a statement within `max_width`
//! on one line.
//! This pass rewrites exactly those line shapes; everything else is left as printed.

/// rustfmt's `max_width`.
const MAX_WIDTH: usize = 100;
/// rustfmt's `fn_call_width`: wider argument lists go one per line.
const FN_CALL_WIDTH: usize = 60;
/// rustfmt's `array_width`: an array literal at most this wide stays on one line.
const ARRAY_WIDTH: usize = 60;
/// rustfmt's `short_array_element_width_threshold`: arrays whose elements are all at most this
/// wide are packed several to a line.
const SHORT_ELEMENT_WIDTH: usize = 10;
/// One indentation step.
const INDENT: &str = "    ";

/// The text with rustfmt's layout for long calls and arrays of short elements.
pub(super) fn rustfmt_compatible(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = String::with_capacity(text.len() + text.len() / 16);
    let mut i = 0;
    while i < lines.len() {
        let array = one_line_array(&lines[i..])
            .or_else(|| packed_array(&lines[i..]))
            .or_else(|| one_line_call(&lines[i..]))
            .or_else(|| one_line_method(&lines[i..]));
        if let Some((packed, used)) = array {
            out.push_str(&packed);
            i += used;
            continue;
        }
        match vertical_call(lines[i]) {
            Some(call) => out.push_str(&call),
            None => {
                out.push_str(lines[i]);
                out.push('\n');
            }
        }
        i += 1;
    }
    out
}

/// A one-line statement `… name(args);` whose arguments are wider than [`FN_CALL_WIDTH`],
/// with one argument per line (the last with a trailing comma), as rustfmt writes it.
fn vertical_call(line: &str) -> Option<String> {
    let body = line.strip_suffix(");")?;
    let indent = &line[..line.len() - line.trim_start().len()];
    let open = matching_open(body)?;
    let (head, args) = (&body[..open], &body[open + 1..]);
    let callee_ends_head = head.ends_with(|c: char| c.is_alphanumeric() || c == '_');
    if args.len() <= FN_CALL_WIDTH || !callee_ends_head || head.contains('(') {
        return None;
    }
    let mut out = format!("{head}(\n");
    for arg in top_level_split(args) {
        out.push_str(&format!("{indent}{INDENT}{},\n", arg.trim()));
    }
    out.push_str(&format!("{indent});\n"));
    Some(out)
}

/// A call statement printed over several lines (`… name(`, `arg,` lines, `);`) of simple
/// arguments that rustfmt lays out otherwise: on one line when they are at most
/// [`FN_CALL_WIDTH`] wide together and the line fits [`MAX_WIDTH`] (prettyplease breaks at its
/// own, narrower margin); when every argument is short ([`SHORT_ELEMENT_WIDTH`]), packed as
/// many to a line as fit after the parenthesis. Returns the text and the number of lines it
/// replaces.
fn one_line_call(lines: &[&str]) -> Option<(String, usize)> {
    let first = *lines.first()?;
    let head = first.strip_suffix('(')?;
    let indent = &first[..first.len() - first.trim_start().len()];
    // a call statement of a path (`Type::function(`), not an expression or a `let`
    let path = head.trim_start();
    if !path.ends_with(|c: char| c.is_alphanumeric() || c == '_') || path.contains(' ') {
        return None;
    }
    let (inner, close) = (format!("{indent}{INDENT}"), format!("{indent});"));
    let end = lines.iter().position(|l| *l == close)?;
    let args: Vec<&str> = lines[1..end]
        .iter()
        .map(|l| l.strip_prefix(inner.as_str())?.strip_suffix(','))
        .collect::<Option<_>>()?;
    let simple = |a: &&str| !a.contains(['(', '[', '{', ',']) && !a.is_empty();
    if args.is_empty() || !args.iter().all(simple) {
        return None;
    }
    let joined = args.join(", ");
    let short = args.iter().all(|a| a.len() <= SHORT_ELEMENT_WIDTH);
    if joined.len() > FN_CALL_WIDTH && !short {
        return None;
    }
    let line = format!("{head}({joined});\n");
    let fits = |text: &str| text.lines().all(|l| l.len() <= MAX_WIDTH);
    if joined.len() <= FN_CALL_WIDTH && fits(&line) {
        return Some((line, end + 1));
    }
    // otherwise the arguments after the parenthesis, as many to a line as fit (short ones)
    let text = format!("{first}\n{}{close}\n", pack(&args, &inner));
    fits(&text).then_some((text, end + 1))
}

/// A statement whose last method call prettyplease moved to the next line (`… [[z; 6]; 18]`,
/// `    .into();`) that fits [`MAX_WIDTH`] on one line, as rustfmt writes it. Returns the line and
/// the number of lines it replaces (2).
fn one_line_method(lines: &[&str]) -> Option<(String, usize)> {
    let (first, second) = (*lines.first()?, *lines.get(1)?);
    let indent = &first[..first.len() - first.trim_start().len()];
    let call = second.strip_prefix(format!("{indent}{INDENT}.").as_str())?;
    let name_ends = call.strip_suffix("();")?;
    let is_name =
        !name_ends.is_empty() && name_ends.chars().all(|c| c.is_alphanumeric() || c == '_');
    let open = first.ends_with(['{', '(', '[', ',', ';']);
    let line = format!("{first}.{call}\n");
    (is_name && !open && line.len() <= MAX_WIDTH + 1).then_some((line, 2))
}

/// `elements` as lines of `inner` indentation, each `elem, ` as many as fit in [`MAX_WIDTH`]
/// (with the trailing comma), every line ending in a newline: rustfmt's mixed layout.
fn pack(elements: &[&str], inner: &str) -> String {
    let mut out = String::new();
    let mut row = inner.to_string();
    for e in elements {
        if row.len() > inner.len() && row.len() + 1 + e.len() + 1 > MAX_WIDTH {
            out.push_str(row.trim_end());
            out.push('\n');
            row = inner.to_string();
        }
        row.push_str(e);
        row.push_str(", ");
    }
    out.push_str(row.trim_end());
    out.push('\n');
    out
}

/// Index of the `(` matching the last character's implied `)` of `body` (`body` lacks it).
fn matching_open(body: &str) -> Option<usize> {
    let mut depth = 0usize;
    for (k, c) in body.char_indices().rev() {
        match c {
            ')' => depth += 1,
            '(' if depth == 0 => return Some(k),
            '(' => depth -= 1,
            _ => {}
        }
    }
    None
}

/// `args` split at its top-level commas.
fn top_level_split(args: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut start) = (Vec::new(), 0i32, 0);
    for (k, c) in args.char_indices() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&args[start..k]);
                start = k + 1;
            }
            _ => {}
        }
    }
    parts.push(&args[start..]);
    parts
}

/// An array printed over several lines (`… [`, `elem, elem,` lines, `];`) whose elements are all
/// short and simple: rustfmt's mixed layout, as many elements per line as fit in
/// [`MAX_WIDTH`]. Returns the text and the number of lines it replaces.
fn packed_array(lines: &[&str]) -> Option<(String, usize)> {
    let (first, rows, used) = vertical_array(lines)?;
    let indent = &first[..first.len() - first.trim_start().len()];
    let (inner, close) = (format!("{indent}{INDENT}"), format!("{indent}];"));
    // prettyplease prints one element per line, or packs numbers to its own width.
    let elements: Vec<&str> = rows.iter().flat_map(|r| r.split(", ")).collect();
    let short = |e: &&str| e.len() <= SHORT_ELEMENT_WIDTH && !e.contains([' ', '(', ',']);
    if elements.len() < 2 || !elements.iter().all(short) {
        return None;
    }
    Some((
        format!("{first}\n{}{close}\n", pack(&elements, &inner)),
        used,
    ))
}

/// The rows of an array printed over several lines (`… = [`, `elem,` lines, `];`) at the start
/// of `lines`, with the first line and the number of lines; `None` for any other shape.
fn vertical_array<'a>(lines: &[&'a str]) -> Option<(&'a str, Vec<&'a str>, usize)> {
    let first = *lines.first()?;
    if !first.ends_with("= [") {
        return None;
    }
    let indent = &first[..first.len() - first.trim_start().len()];
    let inner = format!("{indent}{INDENT}");
    let close = format!("{indent}];");
    let end = lines.iter().position(|l| *l == close)?;
    let rows: Vec<&str> = lines[1..end]
        .iter()
        .map(|l| l.strip_prefix(inner.as_str())?.strip_suffix(','))
        .collect::<Option<_>>()?;
    Some((first, rows, end + 1))
}

/// An array over several lines of simple elements (paths, literals: no spaces, calls or nested
/// arrays) that rustfmt writes on one line: at most [`ARRAY_WIDTH`] wide, the line within
/// [`MAX_WIDTH`]. Returns the line and the number of lines it replaces.
fn one_line_array(lines: &[&str]) -> Option<(String, usize)> {
    let (first, rows, used) = vertical_array(lines)?;
    let elements: Vec<&str> = rows.iter().flat_map(|r| r.split(", ")).collect();
    let simple = |e: &&str| !e.contains([' ', '(', ',', '[']);
    if elements.len() < 2 || !elements.iter().all(simple) {
        return None;
    }
    let array = format!("[{}]", elements.join(", "));
    let line = format!("{}{array};", first.strip_suffix('[')?);
    (array.len() <= ARRAY_WIDTH && line.len() <= MAX_WIDTH).then(|| (line + "\n", used))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_calls_go_vertical_and_short_ones_stay() {
        // 61 characters of arguments: rustfmt breaks them (a line the printer produced).
        let long = "        let x1 = fma(x6229, k(-0.048842498150000004), -(x6232 * k(-0.00015148415)));\n";
        assert_eq!(
            rustfmt_compatible(long),
            "        let x1 = fma(\n            x6229,\n            k(-0.048842498150000004),\n            \
             -(x6232 * k(-0.00015148415)),\n        );\n"
        );
        let short = "        let x1 = fma(x2, k(0.5), x3);\n";
        assert_eq!(rustfmt_compatible(short), short);
    }

    #[test]
    fn calls_prettyplease_broke_are_joined_as_rustfmt_does() {
        // 62 columns of call: one line for rustfmt, three for prettyplease's margin.
        let head = format!("        {}::piece0(", "T".repeat(60));
        let short = format!("{head}\n            q,\n            &mut w,\n        );\n");
        assert_eq!(rustfmt_compatible(&short), format!("{head}q, &mut w);\n"));
        // Beyond 100 columns: the arguments together on a line of their own.
        let head = format!("        {}::piece0(", "T".repeat(80));
        let long =
            format!("{head}\n            q,\n            qd,\n            &mut w,\n        );\n");
        assert_eq!(
            rustfmt_compatible(&long),
            format!("{head}\n            q, qd, &mut w,\n        );\n")
        );
        // Arguments that are themselves calls, or a `let`, are left alone.
        let nested = "        f(\n            g(x),\n        );\n";
        assert_eq!(rustfmt_compatible(nested), nested);
    }

    #[test]
    fn a_method_call_prettyplease_moved_is_joined() {
        let zero =
            "        let mut v1_3: ::dynctl_runtime::nalgebra::SMatrix<T, 6, 18> = [[z; 6]; 18]";
        let broken = format!("{zero}\n            .into();\n");
        assert_eq!(rustfmt_compatible(&broken), format!("{zero}.into();\n"));
        // Beyond 100 columns, or not a plain method call, it stays.
        let long = format!(
            "{INDENT}{INDENT}{INDENT}{zero}\n{INDENT}{INDENT}{INDENT}            .into();\n"
        );
        assert_eq!(rustfmt_compatible(&long), long);
        let args = format!("{zero}\n            .map(f);\n");
        assert_eq!(rustfmt_compatible(&args), args);
    }

    #[test]
    fn short_element_arrays_are_packed() {
        let names: Vec<String> = (0..12).map(|i| format!("    \"J_{i:04}\",")).collect();
        let text = format!("= [\n{}\n];\n", names.join("\n"));
        let packed = rustfmt_compatible(&text);
        let rows: Vec<&str> = packed.lines().collect();
        assert_eq!(rows.len(), 4, "{packed}");
        assert!(
            rows[1].len() <= MAX_WIDTH && rows[1].ends_with(','),
            "{packed}"
        );
        assert!(
            rows[1].starts_with("    \"J_0000\", \"J_0001\""),
            "{packed}"
        );
        // Long elements keep the vertical layout unless the whole array is narrow.
        let long = "= [\n    \"a_very_long_joint_name\",\n    \"b\",\n];\n";
        assert_eq!(
            rustfmt_compatible(long),
            "= [\"a_very_long_joint_name\", \"b\"];\n"
        );
        // Short elements that fit `array_width` stay on one line.
        let feet =
            "    pub const F: [&'static str; 2] = [\n        \"FL_FOOT\", \"FR_FOOT\",\n    ];\n";
        assert_eq!(
            rustfmt_compatible(feet),
            "    pub const F: [&'static str; 2] = [\"FL_FOOT\", \"FR_FOOT\"];\n"
        );
        let wide: Vec<String> = (0..3)
            .map(|i| format!("    Frame::VeryLongName{i},"))
            .collect();
        let text = format!("= [\n{}\n];\n", wide.join("\n"));
        assert_eq!(rustfmt_compatible(&text), text);
    }
}
