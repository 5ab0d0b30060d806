//! The expanded document as URDF text, with a map from each of its lines to the element of the
//! xacro source it came from: every element's start tag begins a line, so an error the URDF
//! parser reports at a line is relocated to that element's file and line.

use super::doc::{Elem, Origin, XNode};
use std::fmt::Write as _;

/// URDF text and the origin of each line (index 0 is line 1).
pub(super) struct Output {
    pub(super) text: String,
    pub(super) lines: Vec<Origin>,
}

/// Writes `root` and its descendants.
pub(super) fn write(root: &Elem) -> Output {
    let mut out = Output {
        text: String::new(),
        lines: vec![root.origin.clone()],
    };
    // Depth-first without recursion: (element, next child to write).
    let mut stack: Vec<(&Elem, usize)> = Vec::new();
    open(&mut out, root, false);
    stack.push((root, 0));
    while let Some((e, k)) = stack.pop() {
        match e.children.get(k) {
            None => {
                if !e.children.is_empty() {
                    let _ = write!(out.text, "</{}>", e.name);
                }
            }
            Some(child) => {
                stack.push((e, k + 1));
                match child {
                    XNode::Text(t) => text(&mut out, t, &e.origin),
                    XNode::Elem(c) => {
                        open(&mut out, c, true);
                        stack.push((c, 0));
                    }
                }
            }
        }
    }
    out
}

/// Starts a line for `origin`.
fn newline(out: &mut Output, origin: &Origin) {
    out.text.push('\n');
    out.lines.push(origin.clone());
}

/// The start tag of `e` on a new line (`<name …/>` when it has no children).
fn open(out: &mut Output, e: &Elem, new_line: bool) {
    if new_line {
        newline(out, &e.origin);
    }
    let _ = write!(out.text, "<{}", e.name);
    for a in &e.attrs {
        let _ = write!(out.text, " {}=\"", a.name);
        escape(&mut out.text, &a.value, true);
        out.text.push('"');
    }
    out.text
        .push_str(if e.children.is_empty() { "/>" } else { ">" });
}

/// Text content, each of its line breaks starting a line of the element holding it.
fn text(out: &mut Output, t: &str, origin: &Origin) {
    let mut parts = t.split('\n');
    if let Some(first) = parts.next() {
        escape(&mut out.text, first, false);
    }
    for part in parts {
        newline(out, origin);
        escape(&mut out.text, part, false);
    }
}

/// `s` escaped for XML text or an attribute value (blanks other than spaces as character
/// references there, so they survive attribute normalisation).
fn escape(out: &mut String, s: &str, attribute: bool) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' if attribute => out.push_str("&quot;"),
            '\n' if attribute => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' if attribute => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
}
