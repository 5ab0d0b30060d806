//! "Did you mean …?": the valid word nearest a misspelt one, for messages about unknown
//! keywords (joint types).

/// Largest edit distance at which a valid word is offered for a word of `len` characters: two
/// edits (a dropped and a doubled letter, `revolut`, `prismattic`), or a third of a long word;
/// beyond that the words are unrelated (`hinge` is nearer no URDF type than 4 edits).
fn max_distance(len: usize) -> usize {
    2.max(len / 3)
}

/// Levenshtein distance (insertions, deletions, substitutions) between `a` and `b`, by
/// characters, ignoring ASCII case (so `Revolute` is `revolute`).
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().map(|c| c.to_ascii_lowercase()).collect();
    let b: Vec<char> = b.chars().map(|c| c.to_ascii_lowercase()).collect();
    // One row of the dynamic-programming table at a time: d[j] = distance(a[..i], b[..j]).
    let mut d: Vec<usize> = (0..=b.len()).collect();
    for (i, &ca) in a.iter().enumerate() {
        let mut diagonal = d[0];
        d[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitute = diagonal + usize::from(ca != cb);
            diagonal = d[j + 1];
            d[j + 1] = substitute.min(d[j] + 1).min(diagonal + 1);
        }
    }
    d[b.len()]
}

/// The word of `valid` nearest `word`, when one is near enough to be the one meant (the first
/// of equally near ones).
pub(crate) fn nearest<'a>(word: &str, valid: &[&'a str]) -> Option<&'a str> {
    let limit = max_distance(word.chars().count());
    valid
        .iter()
        .map(|&v| (distance(word, v), v))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, v)| v)
}

/// `unknown joint type `X``, with the nearest of `valid` when one is near, then `valid` in
/// order: ``unknown joint type `revolut` (did you mean `revolute`?); expected revolute, …``.
pub(crate) fn unknown_joint_type(word: &str, valid: &[&str]) -> String {
    let hint = nearest(word, valid)
        .map(|v| format!(" (did you mean `{v}`?)"))
        .unwrap_or_default();
    format!(
        "unknown joint type `{word}`{hint}; expected one of {}",
        valid.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_counts_edits() {
        assert_eq!(distance("revolut", "revolute"), 1);
        assert_eq!(distance("prismatc", "prismatic"), 1);
        assert_eq!(distance("Revolute", "revolute"), 0);
        assert_eq!(distance("fixed", "fxied"), 2);
        assert_eq!(distance("", "abc"), 3);
        assert_eq!(distance("kitten", "sitting"), 3);
    }

    #[test]
    fn nearest_offers_only_near_words() {
        let types = ["revolute", "continuous", "prismatic", "fixed", "floating"];
        assert_eq!(nearest("revolut", &types), Some("revolute"));
        assert_eq!(nearest("contineous", &types), Some("continuous"));
        assert_eq!(nearest("FIXED", &types), Some("fixed"));
        assert_eq!(nearest("fix", &types), Some("fixed"));
        assert_eq!(nearest("hinge", &types), None);
        assert_eq!(nearest("ball", &types), None);
    }
}
