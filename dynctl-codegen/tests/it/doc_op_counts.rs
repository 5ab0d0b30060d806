//! The operation-count tables of the README and the guide (`docs/guide/*.md`) are what
//! `dynctl_codegen::stats` computes. Every table whose header has `add` and `mul` columns must
//! follow a marker line
//!
//! `<!-- op-counts robots/FILE [tip=LINK] [groups=regressor,derivatives,…] [frames=A,B] [floating] -->`
//!
//! and each of its rows names a function (its generated name, `frame_jacobian_0` for a frame's)
//! and gives counts equal to the traced ones (`add` includes negations, as the `@generated`
//! stamp and `stats` do). Columns: `function`, `add`, `mul`, `div`, `sin_cos`, `kept` (the
//! algorithm chosen); any other column is an error, so nothing in such a table goes unchecked.

use dynctl_codegen::stats::{op_table_with, OpTable};
use dynctl_codegen::{load_model_with, Group, ParseOptions};
use std::path::{Path, PathBuf};

/// The workspace root (README.md, docs/, robots/).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the crate lives in the workspace")
        .to_path_buf()
}

/// The documents whose tables are checked.
fn documents() -> Vec<PathBuf> {
    let mut docs = vec![root().join("README.md")];
    let guide = root().join("docs/guide");
    let mut pages: Vec<PathBuf> = std::fs::read_dir(&guide)
        .unwrap_or_else(|e| panic!("{}: {e}", guide.display()))
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    docs.extend(pages);
    docs
}

/// The cells of a Markdown table row, trimmed, backquotes removed.
fn cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    inner
        .split('|')
        .map(|c| c.trim().trim_matches('`').to_string())
        .collect()
}

/// The traced table a marker asks for.
fn traced(marker: &str, at: &str) -> OpTable {
    let mut words = marker.split_whitespace();
    let file = words
        .next()
        .unwrap_or_else(|| panic!("{at}: marker without a file"));
    let (mut tip, mut groups, mut frames, mut floating) = (None, vec![], vec![], false);
    for w in words {
        match w.split_once('=') {
            Some(("tip", t)) => tip = Some(t.to_string()),
            Some(("groups", g)) => {
                groups = g
                    .split(',')
                    .map(|n| {
                        Group::from_option(n).unwrap_or_else(|| panic!("{at}: no group `{n}`"))
                    })
                    .collect()
            }
            Some(("frames", f)) => frames = f.split(',').map(str::to_string).collect(),
            None if w == "floating" => floating = true,
            _ => panic!("{at}: unknown marker word `{w}`"),
        }
    }
    let options = ParseOptions {
        floating_base: floating,
        ..ParseOptions::default()
    };
    let model = load_model_with(root().join(file), options)
        .unwrap_or_else(|e| panic!("{at}: {e}"))
        .model;
    let index = |name: &str| {
        model
            .frame_index(name)
            .unwrap_or_else(|| panic!("{at}: {file} has no frame `{name}`"))
    };
    let tip = tip.as_deref().map(index);
    let frames: Vec<usize> = frames.iter().map(|f| index(f)).collect();
    op_table_with(&model, tip, &groups, &frames)
        .unwrap_or_else(|e| panic!("{at}: {e}"))
        .0
}

/// Checks one table (its header at `lines[0]`) against `table`, adding a line to `wrong` for
/// each cell that differs; returns the rows checked.
fn check_table(lines: &[&str], table: &OpTable, at: &str, wrong: &mut Vec<String>) -> usize {
    let header = cells(lines[0]);
    assert_eq!(
        header[0], "function",
        "{at}: the first column must be `function`"
    );
    let mut rows = 0;
    for line in lines
        .iter()
        .skip(2)
        .take_while(|l| l.trim_start().starts_with('|'))
    {
        let row = cells(line);
        let name = &row[0];
        let Some(traced) = table.rows.iter().find(|r| r.code_name() == *name) else {
            wrong.push(format!("{at}: `{name}` is not a traced function"));
            continue;
        };
        let c = &traced.counts;
        for (column, cell) in header.iter().zip(&row).skip(1) {
            let want = match column.as_str() {
                "add" => (c.add + c.neg).to_string(),
                "mul" => c.mul.to_string(),
                "div" => c.div.to_string(),
                "sin_cos" => c.sin_cos.to_string(),
                "kept" => traced.method.unwrap_or("–").to_string(),
                other => panic!("{at}: column `{other}` is not checked; remove it"),
            };
            if *cell != want {
                wrong.push(format!(
                    "{at}: `{name}` {column}: the document says {cell}, stats gives {want}"
                ));
            }
        }
        rows += 1;
    }
    assert!(rows > 0, "{at}: an op-count table without rows");
    rows
}

#[test]
fn documented_op_counts_are_the_traced_ones() {
    const MARKER: &str = "<!-- op-counts ";
    let (mut tables, mut wrong) = (0, Vec::new());
    for doc in documents() {
        let text =
            std::fs::read_to_string(&doc).unwrap_or_else(|e| panic!("{}: {e}", doc.display()));
        let lines: Vec<&str> = text.lines().collect();
        let mut marker: Option<(String, usize)> = None;
        for (i, line) in lines.iter().enumerate() {
            let at = format!("{}:{}", doc.display(), i + 1);
            if let Some(rest) = line.trim().strip_prefix(MARKER) {
                marker = Some((rest.trim_end_matches("-->").trim().to_string(), i));
                continue;
            }
            let is_header = line.trim_start().starts_with('|')
                && !lines
                    .get(i.wrapping_sub(1))
                    .is_some_and(|p| p.trim_start().starts_with('|'));
            if !is_header {
                continue;
            }
            let header = cells(line);
            let counts = header.iter().any(|c| c == "add") && header.iter().any(|c| c == "mul");
            match marker.take() {
                Some((m, _)) if counts => {
                    let table = traced(&m, &at);
                    check_table(&lines[i..], &table, &at, &mut wrong);
                    tables += 1;
                }
                Some((_, k)) => panic!(
                    "{}:{}: marker not followed by an op-count table",
                    doc.display(),
                    k + 1
                ),
                None if counts => {
                    panic!("{at}: an op-count table without an `{MARKER}…-->` marker")
                }
                None => {}
            }
        }
        if let Some((_, k)) = marker {
            panic!("{}:{}: marker without a table", doc.display(), k + 1);
        }
    }
    assert!(
        tables > 0,
        "no op-count table found in the README or docs/guide"
    );
    assert!(
        wrong.is_empty(),
        "op counts that differ:\n{}",
        wrong.join("\n")
    );
}
