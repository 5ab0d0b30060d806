//! The compile errors of `robot_model!`, case by case. Each `tests/ui/NAME.rs` holds one
//! invocation as a user writes it, and `NAME.stderr` the error rustc prints for it (its
//! rendering: `error: MESSAGE`, ` --> FILE:LINE:COLUMN`, the source line, the carets under
//! the span). A test expands the invocation with [`expand`], in proc-macro2's fallback (whose
//! `span-locations` give each span its line and columns), and compares the message, the file,
//! the line, the columns and the source text under the carets with the `.stderr` file.
//!
//! This replaces building each case with rustc (trybuild's scratch project, which built the
//! facade's dependencies a second time: three minutes of a cold CI run). What rustc adds on
//! top, the `compile_error!` at the span, is checked end to end by the facade's `compile_fail`
//! doctest of a missing file; the stale-contract const check by `compile_fail,E0080` doctests
//! of `dynctl_runtime::check_generated_code_contract`.

use super::{expand, Args};
use proc_macro2::Span;
use std::path::PathBuf;
use syn::{ExprLit, Lit};

/// Where the cases are, relative to this crate; their paths are relative to this crate too,
/// as a user's are to theirs.
const UI_DIR: &str = "tests/ui";

/// How rustc words the use of a `#[deprecated]` unit struct, which is how a description
/// warning (`allow_nonphysical_inertia`) surfaces; the case denies the lint, so it is an error.
const DEPRECATED_USE: &str = "use of deprecated unit struct `_::RobotDescriptionWarning`: ";

/// One diagnostic: what a `.stderr` file expects, or what the expansion reports.
#[derive(Debug, PartialEq)]
struct Diagnostic {
    message: String,
    /// The file, relative to this crate.
    file: String,
    /// 1-based, as rustc prints it.
    line: usize,
    /// 1-based, the end exclusive: rustc's column and its column plus the carets.
    columns: (usize, usize),
    /// The source text under the carets.
    text: String,
}

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The diagnostics a `.stderr` file expects: one per `error` block (rustc's notes are not
/// part of what the macro controls).
fn expected(stderr: &str) -> Vec<Diagnostic> {
    let lines: Vec<&str> = stderr.lines().collect();
    let starts = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.starts_with("error"))
        .map(|(i, _)| i);
    starts.map(|i| expected_at(&lines[i..])).collect()
}

/// The diagnostic whose `error: MESSAGE` line is `lines[0]`.
fn expected_at(lines: &[&str]) -> Diagnostic {
    let message = lines[0]
        .strip_prefix("error: ")
        .unwrap_or_else(|| panic!("`error: MESSAGE` expected, not {:?}", lines[0]));
    let location = lines
        .get(1)
        .and_then(|l| l.strip_prefix(" --> "))
        .unwrap_or_else(|| panic!("` --> FILE:LINE:COLUMN` expected after {:?}", lines[0]));
    let mut parts = location.rsplitn(3, ':');
    let column: usize = parts.next().and_then(|c| c.parse().ok()).expect("a column");
    let line: usize = parts.next().and_then(|l| l.parse().ok()).expect("a line");
    let file = parts.next().expect("a file").to_string();
    // `LINE | SOURCE`, then the carets under it at the same offset (`   | ^^^`).
    let gutter = format!("{line} | ");
    let source_at = lines
        .iter()
        .position(|l| l.starts_with(&gutter))
        .unwrap_or_else(|| panic!("the source line `{gutter}…` of {location}"));
    let source: Vec<char> = lines[source_at][gutter.len()..].chars().collect();
    let carets: Vec<char> = lines[source_at + 1].chars().skip(gutter.len()).collect();
    let start = carets.iter().position(|&c| c == '^').expect("carets");
    let end = start + carets[start..].iter().take_while(|&&c| c == '^').count();
    assert_eq!(
        start + 1,
        column,
        "{location}: the carets start at another column"
    );
    Diagnostic {
        message: message.to_string(),
        file,
        line,
        columns: (start + 1, end + 1),
        text: source[start..end].iter().collect(),
    }
}

/// The diagnostic at `span` of the case `file`; a span without a place (the call site, which
/// rustc would show as the whole invocation) fails the test.
fn at(span: Span, message: String, file: &str) -> Diagnostic {
    let text = span
        .source_text()
        .unwrap_or_else(|| panic!("{file}: `{message}` points at no token of the case"));
    let (start, end) = (span.start(), span.end());
    assert_eq!(start.line, end.line, "{file}: a span over several lines");
    Diagnostic {
        message,
        file: file.to_string(),
        line: start.line,
        columns: (start.column + 1, end.column + 1),
        text,
    }
}

/// What expanding the case's `robot_model!` reports: its error, or each description warning
/// (`#[deprecated(note = …)]` on a unit struct, used at the path literal).
fn actual(file: &str) -> Vec<Diagnostic> {
    let source = std::fs::read_to_string(crate_dir().join(file)).expect("the case");
    let parsed = syn::parse_file(&source).expect("the case parses");
    let mac = parsed
        .items
        .iter()
        .find_map(|item| match item {
            syn::Item::Macro(m) if m.mac.path.segments.last()?.ident == "robot_model" => {
                Some(&m.mac)
            }
            _ => None,
        })
        .unwrap_or_else(|| panic!("{file}: no robot_model! invocation"));
    let expanded =
        syn::parse2::<Args>(mac.tokens.clone()).and_then(|args| expand(args, &crate_dir()));
    match expanded {
        Err(e) => vec![at(e.span(), e.to_string(), file)],
        Ok(tokens) => {
            let items = syn::parse2::<syn::File>(tokens).expect("the expansion parses");
            let warnings = items.items.iter().filter_map(warning);
            warnings
                .map(|(note, span)| at(span, format!("{DEPRECATED_USE}{note}"), file))
                .collect()
        }
    }
}

/// A description warning of the expansion: its note and the span of the deprecated struct's
/// use, from `const _: () = { #[deprecated(note = N)] struct RobotDescriptionWarning; let _ =
/// RobotDescriptionWarning; };`.
fn warning(item: &syn::Item) -> Option<(String, Span)> {
    let syn::Item::Const(c) = item else {
        return None;
    };
    let syn::Expr::Block(block) = &*c.expr else {
        return None;
    };
    let mut note = None;
    let mut used = None;
    for stmt in &block.block.stmts {
        match stmt {
            syn::Stmt::Item(syn::Item::Struct(s)) if s.ident == "RobotDescriptionWarning" => {
                let attr = s.attrs.iter().find(|a| a.path().is_ident("deprecated"))?;
                let meta: syn::MetaNameValue = attr.parse_args().ok()?;
                if let syn::Expr::Lit(ExprLit {
                    lit: Lit::Str(s), ..
                }) = meta.value
                {
                    note = Some(s.value());
                }
            }
            syn::Stmt::Local(local) => {
                if let syn::Expr::Path(p) = &*local.init.as_ref()?.expr {
                    used = p
                        .path
                        .get_ident()
                        .filter(|i| *i == "RobotDescriptionWarning");
                }
            }
            _ => {}
        }
    }
    Some((note?, used?.span()))
}

/// The case `name`: what it expects, and that this is what the expansion reports.
fn check(name: &str) {
    let file = format!("{UI_DIR}/{name}.rs");
    let stderr = std::fs::read_to_string(crate_dir().join(UI_DIR).join(format!("{name}.stderr")))
        .expect("the case's .stderr");
    let expected = expected(&stderr);
    assert!(!expected.is_empty(), "{name}.stderr expects no error");
    assert!(
        expected.iter().all(|d| d.file == file),
        "{name}.stderr is about another file"
    );
    assert_eq!(actual(&file), expected, "{file}");
}

/// One test per case, and a check that the list is the directory's.
macro_rules! cases {
    ($($name:ident),* $(,)?) => {
        $(#[test]
        fn $name() {
            check(stringify!($name));
        })*

        #[test]
        fn every_case_is_tested() {
            let mut listed = vec![$(stringify!($name)),*];
            listed.sort_unstable();
            let mut found: Vec<String> = std::fs::read_dir(crate_dir().join(UI_DIR))
                .expect("the cases' directory")
                .filter_map(|e| {
                    let path = e.expect("an entry").path();
                    let stem = path.file_stem()?.to_str()?.to_string();
                    (path.extension()? == "rs").then_some(stem)
                })
                .collect();
            found.sort_unstable();
            assert_eq!(found, listed, "the cases of {UI_DIR} and of this test differ");
        }
    };
}

cases!(
    bad_armature,
    invalid_name,
    malformed,
    missing_file,
    non_finite_gravity,
    nonphysical_refused,
    nonphysical_warning,
    unknown_frame,
    unknown_tip,
);
