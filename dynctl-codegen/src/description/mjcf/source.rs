//! The documents of one MJCF model: the main file and the files its `<include file>` elements
//! name (relative to the main file's directory, as MuJoCo resolves them), each parsed within
//! the parse's limits, with the line index that locates its elements. An element is an [`El`]:
//! a node and the document it is in, so an error names the file it was written in.

use crate::description::error::{Ctx, Error, ErrorKind};
use crate::description::limits::Limit;
use crate::description::lines::LineIndex;
use crate::description::options::Policy;
use crate::description::urdf::read_document;
use roxmltree::{Document, Node};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// An element of one of the model's documents.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) struct El<'a> {
    /// The element.
    pub(super) node: Node<'a, 'a>,
    /// Which document ([`Sources::docs`]) it is in.
    pub(super) src: usize,
}

impl<'a> El<'a> {
    /// The element's tag.
    pub(super) fn tag(&self) -> &'a str {
        self.node.tag_name().name()
    }

    /// The attribute `name`, when written on the element itself.
    pub(super) fn attribute(&self, name: &str) -> Option<&'a str> {
        self.node.attribute(name)
    }
}

/// One parsed document: its name in messages, its tree and its line index.
pub(super) struct Doc<'a> {
    pub(super) file: String,
    pub(super) doc: &'a Document<'a>,
    pub(super) lines: LineIndex,
}

/// The included texts of a model, read before any is parsed for good (a `Document` borrows
/// its text, so the texts are collected first and parsed again into [`Sources`]).
pub(super) struct Included {
    /// (file name in messages, text), in the order they were found.
    pub(super) files: Vec<(String, String)>,
    /// The paths they were read from, in the same order (a build reruns when one changes).
    pub(super) paths: Vec<PathBuf>,
    /// (including document, the include element's node index) → the included document's
    /// index in [`Sources::docs`] (the main document is 0, `files[k]` is `k + 1`).
    targets: HashMap<(usize, usize), usize>,
}

/// The documents of a model and how its includes connect them.
pub(super) struct Sources<'a> {
    pub(super) docs: Vec<Doc<'a>>,
    targets: &'a HashMap<(usize, usize), usize>,
    pub(super) policy: &'a Policy,
}

/// Reads every file the main document includes, transitively; each may be included once
/// (MuJoCo refuses a repeated include, and a cycle is one). `main` has been parsed already.
/// Includes are read from `dir` (the main file's directory) and named in messages relative to
/// `file`'s, as `file` is given.
pub(super) fn collect_includes(
    main: &Document<'_>,
    file: &str,
    dir: &Path,
    policy: &Policy,
) -> Result<Included, Error> {
    let shown_dir = Path::new(file)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let mut included = Included {
        paths: Vec::new(),
        files: Vec::new(),
        targets: HashMap::new(),
    };
    let mut seen: HashMap<PathBuf, (String, usize)> = HashMap::new();
    let mut total = main.input_text().len();
    // Depth-first over the documents: (document index, the include elements still to read).
    let mut pending: Vec<(usize, Includes)> = vec![(0, include_elements(main, file, policy)?)];
    while let Some((src, mut list)) = pending.pop() {
        let Some((node, name, line)) = list.pop() else {
            continue;
        };
        let including = match src {
            0 => file.to_string(),
            k => included.files[k - 1].0.clone(),
        };
        pending.push((src, list));
        let path = dir.join(&name);
        let shown = shown_dir.join(&name).display().to_string();
        let at =
            |detail: String| Error::new(ErrorKind::Schema, including.clone(), Some(line), detail);
        if let Some((first, first_line)) = seen.get(&path) {
            return Err(at(format!(
                "<include file=\"{name}\">: `{shown}` is already included ({first}:{first_line}); \
                 MuJoCo includes a file once"
            )));
        }
        seen.insert(path.clone(), (including.clone(), line));
        let text = std::fs::read_to_string(&path).map_err(|e| {
            Error::new(
                ErrorKind::Io,
                including.clone(),
                Some(line),
                format!("<include file=\"{name}\">: cannot read `{shown}`: {e}"),
            )
        })?;
        total += text.len();
        let ctx = Ctx {
            file: &shown,
            policy,
        };
        if total > policy.options.limits.max_bytes {
            return Err(Limit::Bytes.exceeded(ctx, None, Some(total)));
        }
        let doc = read_document(ctx, &text)?;
        let nested = include_elements(&doc, &shown, policy)?;
        drop(doc);
        included.files.push((shown, text));
        included.paths.push(path);
        let index = included.files.len();
        included.targets.insert((src, node), index);
        pending.push((index, nested));
    }
    Ok(included)
}

/// A document's `<include>` elements still to read: (node index, file, line).
type Includes = Vec<(usize, String, usize)>;

/// The `<include>` elements of a document (node index, file, line), last first (they are
/// popped), each with its `file` attribute; the root must be `<mujoco>`.
fn include_elements(doc: &Document<'_>, file: &str, policy: &Policy) -> Result<Includes, Error> {
    let lines = LineIndex::new(doc.input_text());
    let ctx = Ctx { file, policy };
    let root = doc.root_element();
    if root.tag_name().name() != "mujoco" {
        return Err(ctx.err(
            ErrorKind::Schema,
            Some(lines.line(root.range().start)),
            format!(
                "root element is <{}>, expected <mujoco> (an MJCF file)",
                root.tag_name().name()
            ),
        ));
    }
    let mut found = Vec::new();
    for n in doc.descendants().filter(|n| n.has_tag_name("include")) {
        let line = lines.line(n.range().start);
        let Some(name) = n.attribute("file") else {
            return Err(ctx.err(
                ErrorKind::Schema,
                Some(line),
                "<include> without a `file` attribute",
            ));
        };
        found.push((n.id().get_usize(), name.to_string(), line));
    }
    found.reverse();
    Ok(found)
}

impl<'a> Sources<'a> {
    /// The model's documents: `main` (document 0) and the parsed `included` ones.
    pub(super) fn new(
        main: (&'a Document<'a>, &str),
        included: &'a Included,
        parsed: &'a [Document<'a>],
        policy: &'a Policy,
    ) -> Self {
        let mut docs = vec![Doc {
            file: main.1.to_string(),
            doc: main.0,
            lines: LineIndex::new(main.0.input_text()),
        }];
        for ((file, text), doc) in included.files.iter().zip(parsed) {
            docs.push(Doc {
                file: file.clone(),
                doc,
                lines: LineIndex::new(text),
            });
        }
        Sources {
            docs,
            targets: &included.targets,
            policy,
        }
    }

    /// The root `<mujoco>` element of the main document.
    pub(super) fn root(&self) -> El<'a> {
        El {
            node: self.docs[0].doc.root_element(),
            src: 0,
        }
    }

    /// The child elements of `el`, each `<include>` replaced by the children of the included
    /// file's `<mujoco>` (recursively).
    pub(super) fn children(&self, el: El<'a>) -> Vec<El<'a>> {
        let mut out = Vec::new();
        let mut stack = vec![(el.node.children(), el.src)];
        while let Some((mut iter, src)) = stack.pop() {
            let Some(n) = iter.find(Node::is_element) else {
                continue;
            };
            stack.push((iter, src));
            if n.has_tag_name("include") {
                if let Some(&target) = self.targets.get(&(src, n.id().get_usize())) {
                    let root = self.docs[target].doc.root_element();
                    stack.push((root.children(), target));
                }
            } else {
                out.push(El { node: n, src });
            }
        }
        out
    }

    /// The 1-based line where `el` starts.
    pub(super) fn line(&self, el: El<'_>) -> usize {
        self.docs[el.src].lines.line(el.node.range().start)
    }

    /// The file `el` is in, as named in messages.
    pub(super) fn file(&self, el: El<'_>) -> &str {
        &self.docs[el.src].file
    }

    /// The parse's context for `el`'s file (to record a warning or check an inertia there).
    pub(super) fn ctx(&self, el: El<'_>) -> Ctx<'_> {
        Ctx {
            file: self.file(el),
            policy: self.policy,
        }
    }

    /// An error at `el`.
    pub(super) fn err(&self, kind: ErrorKind, el: El<'_>, detail: impl Into<String>) -> Error {
        Error::new(kind, self.file(el), Some(self.line(el)), detail)
    }
}
