//! Every shipped robot description traces, and every traced function equals the numeric
//! algorithm at random states.

use crate::sym_support;

use dynctl_codegen::load_model;
use dynctl_codegen::stats::table_of;
use dynctl_codegen::trace::trace;
use std::path::Path;
use sym_support::check_against_numeric;

#[test]
fn shipped_robots_trace_and_match_the_numeric_algorithms() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("robots/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("urdf" | "yaml" | "yml")
            )
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no descriptions in {}", dir.display());
    for path in files {
        let model = load_model(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let tip = model.default_tip();
        let set = trace(&model, tip).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        eprint!("{}", table_of(&set).render_text());
        let worst = check_against_numeric(&model, &set, 2024, 10, 1e-12);
        eprintln!("{}: worst relative error {worst:e}", path.display());
    }
}
