//! Line numbers of byte offsets: the line starts are found once per document and each lookup
//! is a binary search, so locating every element costs O(n log n) rather than a rescan of the
//! text from its start per element (O(n²)).

/// The byte offset at which each line of a text starts.
pub(crate) struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The line starts of `text` (lines end at `\n`, as roxmltree and the YAML parser count).
    pub(crate) fn new(text: &str) -> Self {
        let ends = text
            .bytes()
            .enumerate()
            .filter(|&(_, b)| b == b'\n')
            .map(|(k, _)| k + 1);
        LineIndex {
            starts: std::iter::once(0).chain(ends).collect(),
        }
    }

    /// The 1-based line holding byte `offset`.
    pub(crate) fn line(&self, offset: usize) -> usize {
        // The lines starting at or before `offset`; line 1 starts at 0, so at least one.
        self.starts.partition_point(|&s| s <= offset)
    }
}

#[cfg(test)]
mod tests {
    use super::LineIndex;

    #[test]
    fn lines_are_counted_as_roxmltree_counts_them() {
        let text = "<a>\n<b/>\r\n\n<c/><d/>\n</a>\n";
        let doc = roxmltree::Document::parse(text).unwrap();
        let index = LineIndex::new(text);
        for n in doc.descendants() {
            let start = n.range().start;
            assert_eq!(
                index.line(start),
                doc.text_pos_at(start).row as usize,
                "{n:?}"
            );
        }
        assert_eq!(index.line(text.len()), 6);
    }
}
