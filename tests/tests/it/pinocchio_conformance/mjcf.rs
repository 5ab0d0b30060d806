//! Conformance of dynctl's MJCF reader with Pinocchio's `buildModelFromMJCF` on the MJCF models
//! PyPI's gymnasium wheel ships: `mjcf_reference.py` loads each with Pinocchio and evaluates, at
//! seeded random states, `M` (crba), `τ = rnea(q, v, a)`, `q̈ = aba(q, v, τ)` and every body's
//! and site's placement in the world; this side loads the same file with
//! `dynctl_codegen::load_model` and evaluates the generic algorithms (`crba`, `rnea`, `aba`,
//! `frame_placement`, on `Dynamic` storage, fixed or free-flying base alike) at the same
//! states, joints mapped by name, to [`TOL`](super::TOL).
//!
//! Like for like, where Pinocchio 4.1 reads a file otherwise than MuJoCo (whom dynctl follows):
//! - A body's several joints are one `Composite_{first}` joint in Pinocchio, a chain of
//!   one-DoF joints through massless bodies in dynctl: its coordinates map to the chain's.
//! - Both read `q` as MuJoCo's `qpos` (a joint with `ref` puts its body as written at
//!   `q = ref`), the free joint's as the body's pose in the world; the script gives Pinocchio's
//!   `oMi[1]` as the free flyer's coordinates, which holds whatever placement Pinocchio gives
//!   the joint.
//! - Pinocchio 4.1 does not read `<option gravity>` (pusher's is zero, the double pendulum's
//!   slightly tilted): the script sets the file's on Pinocchio's model.
//! - Pinocchio reads only the first body of `<worldbody>` (pusher's object and goal, reacher's
//!   target are left out): the joints and frames both have are compared (the rest is a
//!   separate subtree, whose state does not enter the compared quantities).
//! - Pinocchio gives mass only to geoms that collide (not `contype = conaffinity = 0`), MuJoCo
//!   to all: pusher and swimmer are compared on a copy where every geom collides (the
//!   `collide` variant; dynctl's reading of the original is the same model).
//! - Pinocchio ignores `<compiler settotalmass>`: half_cheetah is compared without it (the
//!   `unscaled` variant), and dynctl's reading of the original must be that model with every
//!   body's inertia scaled so that the masses sum to the value.

use super::record::{Conformance, Recorder};
use dynctl_codegen::{load_model, parse_with, Format, ParseOptions};
use dynctl_runtime::algorithms::{aba, crba, frame_placement, rnea};
use dynctl_runtime::model::{FREE_FLYER_NQ, FREE_FLYER_NV};
use dynctl_runtime::{Dynamic, Model};
use dynctl_tests::{python, workspace_path};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

/// Seed and number of the random states.
const SEED: u64 = 20261225;
const COUNT: usize = 10;

/// A gymnasium model and the variant Pinocchio reads it in (see the module's doc).
struct MjcfCase {
    file: &'static str,
    variant: Option<&'static str>,
}

const fn case(file: &'static str, variant: Option<&'static str>) -> MjcfCase {
    MjcfCase { file, variant }
}

/// Every MJCF file of gymnasium 1.4's `envs/mujoco/assets`.
const MJCF_CASES: &[MjcfCase] = &[
    case("ant.xml", None),
    case("half_cheetah.xml", Some("unscaled")),
    case("hopper.xml", None),
    case("humanoid.xml", None),
    case("humanoidstandup.xml", None),
    case("inverted_double_pendulum.xml", None),
    case("inverted_pendulum.xml", None),
    case("point.xml", None),
    case("pusher.xml", Some("collide")),
    case("pusher_v5.xml", Some("collide")),
    case("reacher.xml", None),
    case("swimmer.xml", Some("collide")),
    case("walker2d.xml", None),
    case("walker2d_v5.xml", None),
];

/// The JSON `mjcf_reference.py` prints (see its docstring).
#[derive(Deserialize)]
struct MjcfReference {
    file: String,
    xml: String,
    joints: Vec<RefJoint>,
    gravity: [f64; 3],
    states: Vec<MjcfState>,
}

#[derive(Deserialize)]
struct RefJoint {
    name: String,
    kind: String,
    nq: usize,
    nv: usize,
}

#[derive(Deserialize)]
struct MjcfState {
    q: Vec<f64>,
    base: Option<[f64; 7]>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    mass_matrix: Vec<Vec<f64>>,
    rnea: Vec<f64>,
    aba: Vec<f64>,
    frames: HashMap<String, RefPlacement>,
}

#[derive(Deserialize)]
struct RefPlacement {
    translation: [f64; 3],
    rotation: [[f64; 3]; 3],
}

/// Where Pinocchio's coordinates are in dynctl's vectors.
struct Coordinates {
    /// Pinocchio's `q` entry k → ours (`None`: a free flyer's, which `base` gives).
    q: Vec<Option<usize>>,
    /// Pinocchio's `v` entry k → ours.
    v: Vec<usize>,
}

/// Maps Pinocchio's joints to dynctl's by name: a free flyer to the base's entries, a
/// `Composite_{first}` of k coordinates to the chain of k joints from `first`.
fn coordinates(model: &Model, reference: &MjcfReference) -> Result<Coordinates, String> {
    let (oq, ov) = match model.is_floating() {
        true => (FREE_FLYER_NQ, FREE_FLYER_NV),
        false => (0, 0),
    };
    let index = |name: &str| {
        model
            .joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| format!("Pinocchio's joint `{name}` is not among dynctl's"))
    };
    let mut map = Coordinates {
        q: Vec::new(),
        v: Vec::new(),
    };
    for j in &reference.joints {
        if j.kind == "JointModelFreeFlyer" {
            if !model.is_floating() {
                return Err("Pinocchio has a free flyer, dynctl a fixed base".into());
            }
            map.q.extend([None; FREE_FLYER_NQ]);
            map.v.extend(0..FREE_FLYER_NV);
            continue;
        }
        let first = index(j.name.strip_prefix("Composite_").unwrap_or(&j.name))?;
        if j.nq != j.nv {
            return Err(format!("joint `{}`: nq {} ≠ nv {}", j.name, j.nq, j.nv));
        }
        for k in 0..j.nv {
            let ours = model
                .joints
                .get(first + k)
                .ok_or("a composite past the last joint")?;
            if k > 0 && ours.parent != Some(first + k - 1) {
                return Err(format!(
                    "joint `{}`: dynctl's chain breaks at `{}`",
                    j.name, ours.name
                ));
            }
            map.q.push(Some(oq + first + k));
            map.v.push(ov + first + k);
        }
    }
    Ok(map)
}

/// Runs `mjcf_reference.py` on a case.
fn reference(python: &Path, case: &MjcfCase) -> Result<MjcfReference, String> {
    let script = workspace_path("tests/pinocchio/mjcf_reference.py");
    let file = format!("gym:{}", case.file);
    let mut cmd = Command::new(python);
    cmd.arg(&script)
        .args([&file, &SEED.to_string(), &COUNT.to_string()]);
    cmd.args(case.variant);
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {}: {e}", script.display()))?;
    if !out.status.success() {
        return Err(format!(
            "mjcf_reference.py {file} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| format!("mjcf_reference.py's JSON: {e}"))
}

/// dynctl's reading of the case: the file itself, or the variant Pinocchio read (whose
/// relation to the file is checked by [`check_variant`]).
fn ours(case: &MjcfCase, reference: &MjcfReference) -> Result<Model, String> {
    let original = load_model(&reference.file).map_err(|e| format!("load_model: {e}"))?;
    let Some(variant) = case.variant else {
        return Ok(original);
    };
    let parsed = parse_with(
        &reference.xml,
        &reference.file,
        Format::Mjcf,
        ParseOptions::default(),
    )
    .map_err(|e| format!("the {variant} variant: {e}"))?;
    check_variant(variant, &original, &parsed.model)?;
    Ok(parsed.model)
}

/// `collide`: dynctl ignores `contype`, so the variant is the original model. `unscaled`: the
/// original is the variant with every inertia scaled by the same factor, to the total mass.
fn check_variant(variant: &str, original: &Model, unscaled: &Model) -> Result<(), String> {
    if variant == "collide" {
        return match original == unscaled {
            true => Ok(()),
            false => Err("contype changed dynctl's model".into()),
        };
    }
    let total = |m: &Model| m.joints.iter().map(|j| j.inertia.mass).sum::<f64>();
    let s = total(original) / total(unscaled);
    if (total(original) - 14.0).abs() > 1e-12 {
        return Err(format!(
            "settotalmass=\"14\" gave a total mass of {}",
            total(original)
        ));
    }
    for (a, b) in original.joints.iter().zip(&unscaled.joints) {
        let (pa, pb) = (a.inertia.to_parameters(), b.inertia.to_parameters());
        if pa
            .iter()
            .zip(pb)
            .any(|(x, y)| (x - s * y).abs() > 1e-12 * (1.0 + x.abs()))
        {
            return Err(format!("body `{}`: not the unscaled inertia × {s}", a.body));
        }
    }
    Ok(())
}

/// Every quantity of every state of `reference` against dynctl's `model`.
fn compare(
    label: &str,
    model: &Model,
    reference: &MjcfReference,
    rec: &mut Recorder<'_>,
) -> Result<(), String> {
    if model.gravity != reference.gravity {
        return Err(format!(
            "gravity {:?} ≠ Pinocchio's {:?}",
            model.gravity, reference.gravity
        ));
    }
    let map = coordinates(model, reference)?;
    let (nq, nv) = (model.nq(), model.nv());
    for s in &reference.states {
        let mut q = vec![0.0; nq];
        if let Some(base) = s.base {
            q[..FREE_FLYER_NQ].copy_from_slice(&base);
        }
        for (k, slot) in map.q.iter().enumerate() {
            if let Some(i) = slot {
                q[*i] = s.q[k];
            }
        }
        let spread = |x: &[f64]| {
            let mut out = vec![0.0; nv];
            map.v.iter().zip(x).for_each(|(&i, &x)| out[i] = x);
            out
        };
        let (v, a, tau_in) = (spread(&s.v), spread(&s.a), spread(&s.tau));
        let pick = |x: &[f64]| -> Vec<f64> { map.v.iter().map(|&i| x[i]).collect() };
        let mut m = vec![0.0; nv * nv];
        crba::<f64, Dynamic>(model, &q, &mut m);
        let ours_m: Vec<f64> = map
            .v
            .iter()
            .flat_map(|&r| map.v.iter().map(move |&c| (r, c)))
            .map(|(r, c)| m[r + nv * c])
            .collect();
        let theirs_m: Vec<f64> = s.mass_matrix.iter().flatten().copied().collect();
        rec.record("M", &ours_m, &theirs_m);
        let mut tau = vec![0.0; nv];
        rnea::<f64, Dynamic>(model, &q, &v, &a, model.gravity, &mut tau);
        rec.record("tau", &pick(&tau), &s.rnea);
        let mut qdd = vec![0.0; nv];
        aba::<f64, Dynamic>(model, &q, &v, &tau_in, model.gravity, &mut qdd);
        rec.record("qdd", &pick(&qdd), &s.aba);
        for (name, theirs) in &s.frames {
            let k = model
                .frame_index(name)
                .ok_or_else(|| format!("{label}: Pinocchio's frame `{name}` is not dynctl's"))?;
            let pose = frame_placement::<f64>(model, k, &q);
            let rot: Vec<f64> = theirs.rotation.iter().flatten().copied().collect();
            rec.record("R", &pose.rot.0.concat(), &rot);
            rec.record("p", &pose.trans.0, &theirs.translation);
        }
    }
    Ok(())
}

#[test]
fn mjcf_models_agree_with_pinocchio() {
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut run = Conformance::new(format!(
        "gymnasium's MJCF models over {COUNT} random states (seed {SEED})"
    ));
    for case in MJCF_CASES {
        let label = format!("gym/{}", case.file.trim_end_matches(".xml"));
        let result = reference(&python, case).and_then(|reference| {
            let model = ours(case, &reference)?;
            compare(
                &label,
                &model,
                &reference,
                &mut Recorder::new(run.table(), &label),
            )
        });
        run.outcome(&label, result);
    }
    run.verdict(|table| {
        ["gym/humanoid", "gym/ant", "gym/hopper"]
            .iter()
            .all(|l| table.worst(l, "qdd").is_some())
            && table.worst("gym/humanoid", "p").is_some()
    });
}
