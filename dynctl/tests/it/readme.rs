//! The README's programs are the facade's examples, which `cargo test` compiles: the "Use it in
//! your own crate" `main.rs` is `examples/own_crate.rs` verbatim, and the floating-base snippet
//! is `examples/floating_base.rs` without its output lines (each of its lines, in order, is a
//! line of the example).

const README: &str = include_str!("../../../README.md");
const OWN_CRATE: &str = include_str!("../../examples/own_crate.rs");
const FLOATING_BASE: &str = include_str!("../../examples/floating_base.rs");

/// The README's ```` ```rust ```` blocks, each with its trailing newline.
fn rust_blocks(text: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match (&mut current, line.trim_end()) {
            (None, "```rust") => current = Some(String::new()),
            (Some(_), "```") => blocks.extend(current.take()),
            (Some(block), _) => {
                block.push_str(line);
                block.push('\n');
            }
            (None, _) => {}
        }
    }
    assert!(current.is_none(), "README.md: an unclosed ```rust block");
    blocks
}

#[test]
fn own_crate_section_is_the_example_verbatim() {
    let blocks = rust_blocks(README);
    assert!(
        blocks.iter().any(|b| b == OWN_CRATE),
        "README.md has no ```rust block equal to dynctl/examples/own_crate.rs; copy the file \
         into the \"Use it in your own crate\" section"
    );
}

#[test]
fn floating_base_snippet_is_the_example_without_its_output() {
    let blocks = rust_blocks(README);
    let snippet = blocks
        .iter()
        .find(|b| b.contains("floating_base = true"))
        .expect("README.md: the floating-base snippet");
    let mut example = FLOATING_BASE.lines();
    for line in snippet.lines() {
        assert!(
            example.any(|l| l == line),
            "README.md's floating-base snippet: `{line}` is not (in this order) a line of \
             dynctl/examples/floating_base.rs"
        );
    }
    for needed in ["dynctl::robot_model!(", "Solo::NQ", "Solo.integrate("] {
        assert!(snippet.contains(needed), "the snippet lost `{needed}`");
    }
}
