//! The bodies of dynctl's fuzz targets (`fuzz_targets/`), run by `scripts/fuzz.sh`.
//!
//! - [`urdf`], [`mjcf`], [`yaml`]: any text either parses into a model that validates or gives
//!   an error with a message; never a panic.
//! - [`xacro`]: the same through the xacro expansion (includes resolve against the working
//!   directory; each file read is bounded by the byte limit).
//! - [`pipeline`]: the first byte picks the format (`U`: URDF, anything else: YAML); every
//!   accepted description with 1 to [`MAX_DOF`] joints traces, and every traced function's
//!   interpreted graph equals the generic algorithm on `f64` at random states to [`TOL`]
//!   (relative to max(1, max |value|)), and M is symmetric: the differential oracle of the
//!   generated code; one input in [`EMIT_EVERY`] is also emitted (the emitter panics if it would
//!   print invalid Rust).

use dynctl_codegen::emit::{emit, EmitOptions};
use dynctl_codegen::sym::InputValues;
use dynctl_codegen::{
    parse_mjcf, parse_urdf, parse_with, parse_yaml, trace, Format, Model, ParseOptions,
};
use dynctl_runtime::registry::{Context, Dims, Function, InputKind, Inputs, Method};
use dynctl_runtime::Dynamic;
use dynctl_test_rng::Rng;

/// Agreement required between the interpreted graph and the generic algorithm.
pub const TOL: f64 = 1e-9;
/// The largest model the pipeline target traces (tracing cost grows as N³).
pub const MAX_DOF: usize = 6;
/// One input in this many (by length) is also emitted: printing and re-parsing the Rust costs
/// about ten times the rest of the pipeline in the fuzzing build.
const EMIT_EVERY: usize = 8;
/// Random states per accepted description.
const STATES: usize = 3;

/// Parses `data` as URDF; an error must carry a message.
pub fn urdf(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        check_parse(parse_urdf(text, "fuzz.urdf"));
    }
}

/// Parses `data` as MJCF; an error must carry a message. (`<include file>` names resolve
/// against the working directory: a name the mutations make is almost never a file, and one
/// that is one is read within the parse's limits like any other.)
pub fn mjcf(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        check_parse(parse_mjcf(text, "fuzz.xml"));
    }
}

/// Parses `data` as dynctl YAML; an error must carry a message.
pub fn yaml(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        check_parse(parse_yaml(text, "fuzz.yaml"));
    }
}

/// Expands `data` as xacro and parses the result as URDF; an error must carry a message.
pub fn xacro(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let parsed = parse_with(
            text,
            "fuzz.urdf.xacro",
            Format::Xacro,
            ParseOptions::default(),
        );
        check_parse(parsed.map(|p| p.model));
    }
}

fn check_parse(result: Result<Model, dynctl_codegen::Error>) {
    match result {
        Ok(model) => assert!(
            model.validate().is_ok(),
            "an accepted model does not validate"
        ),
        Err(e) => assert!(!e.detail().is_empty(), "an error without a message: {e:?}"),
    }
}

/// Description → model → trace → interpret, against the generic algorithms.
pub fn pipeline(data: &[u8]) {
    let Some((&format, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let parsed = match format {
        b'U' => parse_urdf(text, "fuzz.urdf"),
        _ => parse_yaml(text, "fuzz.yaml"),
    };
    let Ok(model) = parsed else { return };
    if model.dof() == 0 || model.dof() > MAX_DOF {
        return;
    }
    let tip = model.default_tip();
    let set = trace::trace(&model, tip)
        .unwrap_or_else(|e| panic!("an accepted model fails to trace: {e}"));
    if data.len().is_multiple_of(EMIT_EVERY) {
        emit_code(&model, &set);
    }
    let n = model.dof();
    let mut rng = Rng::new(data.len() as u64);
    for _ in 0..STATES {
        let pi = std::f64::consts::PI;
        let x = InputValues::new()
            .with(InputKind::Q, rng.vec(n, -pi, pi))
            .with(InputKind::Qd, rng.vec(n, -2.0, 2.0))
            .with(InputKind::Qdd, rng.vec(n, -2.0, 2.0))
            .with(InputKind::Tau, rng.vec(n, -5.0, 5.0));
        for f in &set.functions {
            let got = set.eval(f, &x);
            let want = generic(
                &model,
                tip,
                f.function,
                f.method.unwrap_or(Method::Direct),
                &x,
            );
            if want.iter().any(|v| !v.is_finite()) {
                continue; // extreme parameters overflow: nothing to compare
            }
            let scale = want.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            let err = got
                .iter()
                .zip(&want)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                err <= TOL * scale,
                "{}: interpreted {got:?} vs generic {want:?}",
                f.name
            );
            if f.function == Function::MassMatrix {
                for i in 0..n {
                    for j in 0..i {
                        let (a, b) = (got[i + n * j], got[j + n * i]);
                        assert!((a - b).abs() <= TOL * scale, "M not symmetric: {a} vs {b}");
                    }
                }
            }
        }
    }
}

/// Prints the traced set as Rust (the emitter panics if it would print invalid Rust).
fn emit_code(model: &Model, set: &trace::FunctionSet) {
    let _code = emit(
        set,
        &EmitOptions {
            type_name: "Fuzzed".into(),
            source: "fuzz".into(),
            joint_names: model.joints.iter().map(|j| j.name.clone()).collect(),
            gravity: model.gravity,
            runtime: dynctl_codegen::emit::RUNTIME.into(),
        },
    );
}

/// Function `f` by `method` on `f64`: the registry's composition on the model as parsed.
fn generic(model: &Model, tip: usize, f: Function, method: Method, x: &InputValues) -> Vec<f64> {
    let dims = Dims::of(model);
    let args: Vec<&[f64]> = f.spec().inputs.iter().map(|&k| x.vector(k)).collect();
    let mut blocks: Vec<Vec<f64>> = f.blocks(&dims).iter().map(|b| vec![0.0; b.len()]).collect();
    let mut out: Vec<&mut [f64]> = blocks.iter_mut().map(|b| b.as_mut_slice()).collect();
    f.evaluate::<f64, Dynamic>(method, &Context::new(model, tip), &Inputs::new(f.spec().inputs, &args), &mut out);
    blocks.concat()
}
