//! MJCF (MuJoCo's XML): the `<worldbody>` body tree read into the format-independent raw
//! tree, as MuJoCo's compiler reads it: `<compiler>` angle units, Euler sequence,
//! `inertiafromgeom` and `settotalmass`; `<default>` classes; `<include>`; bodies' inertia
//! from `<inertial>` or from their geoms; hinge and slide joints (several in one body are a
//! chain through massless bodies), a free joint at the root as the free-flying base; sites
//! as frames; `<option gravity>`; `<equality>` constraints read and returned beside the model
//! (the model has no place for them). Contacts, actuators, tendons, sensors, passive forces
//! (springs: `stiffness`, `springref`; gravity compensation: `gravcomp`), `mocap` and visuals
//! play no part in the rigid-body dynamics and are not read (a mocap body is fixed where it is
//! written). Not supported, and refused where they appear: ball joints, `<frame>`,
//! `<composite>`, `<flexcomp>`, `<attach>`, `<replicate>`, mesh, plane, height-field and shell
//! inertias when a body's inertia would come from them, global coordinates,
//! `balanceinertia`, `alignfree`, `boundmass` and `boundinertia`.
//!
//! The coordinates are MuJoCo's `qpos`: a joint with `ref` is at its written pose when
//! `q = ref`, and the free joint's `q` is the body's pose in the world (so the body's own `pos`
//! and `quat` are only its initial configuration, MuJoCo's `qpos0`), its quaternion ordered
//! `x y z w` as everywhere in dynctl (MuJoCo writes `w x y z`). Unnamed bodies, joints and
//! sites are named as Pinocchio names them: `{parent}Bis`, `{body}Joint_{k}`, `{body}Site_{k}`.

mod body;
mod defaults;
mod equality;
mod geom;
mod source;
mod values;

pub use equality::{Constraint, ConstraintKind};

use super::error::{Error, ErrorKind};
use super::options::Policy;
use super::tree::{self, RawRobot};
use super::urdf::read_document;
use defaults::{Classes, Val};
use dynctl_runtime::spatial::Mat3;
use dynctl_runtime::{Model, DEFAULT_GRAVITY};
use source::{El, Sources};
use std::path::{Path, PathBuf};

/// The children of `<mujoco>` dynctl reads or knows to play no part in the dynamics; any other
/// is refused (MuJoCo refuses unknown elements too).
const TOP_LEVEL: &[&str] = &[
    "compiler",
    "option",
    "size",
    "visual",
    "statistic",
    "default",
    "extension",
    "custom",
    "asset",
    "worldbody",
    "contact",
    "deformable",
    "equality",
    "tendon",
    "actuator",
    "sensor",
    "keyframe",
];

/// Whether body inertias come from geoms (`<compiler inertiafromgeom>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FromGeom {
    /// `auto` (MuJoCo's default): for bodies without `<inertial>`.
    Auto,
    /// `true`: for every body, over its `<inertial>`.
    Always,
    /// `false`: never (a body without `<inertial>` is massless).
    Never,
}

/// The `<compiler>` settings that change what the description means.
#[derive(Clone, Copy, Debug)]
struct Compiler {
    /// Angles in degrees (MuJoCo's default) rather than radians.
    degrees: bool,
    /// The axes of `euler`, lower case rotating with the frame, upper case fixed.
    eulerseq: [u8; 3],
    from_geom: FromGeom,
    /// `settotalmass`: every body's mass and inertia scaled so that they sum to it.
    total_mass: Option<f64>,
    /// `inertiagrouprange`: the geom groups whose geoms give a body its inertia.
    groups: [i64; 2],
}

impl Compiler {
    /// MuJoCo's defaults.
    const DEFAULT: Compiler = Compiler {
        degrees: true,
        eulerseq: *b"xyz",
        from_geom: FromGeom::Auto,
        total_mass: None,
        groups: [0, 5],
    };

    /// An angle of the description in radians.
    fn angle(&self, x: f64) -> f64 {
        match self.degrees {
            true => x.to_radians(),
            false => x,
        }
    }

    /// The rotation of Euler angles (radians) about the sequence's axes: a lower-case axis
    /// rotates with the frame (post-multiplied), an upper-case one is fixed (pre-multiplied).
    fn euler(&self, angles: [f64; 3]) -> Mat3<f64> {
        let mut r = Mat3::identity();
        for (axis, a) in self.eulerseq.iter().zip(angles) {
            let unit = match axis.to_ascii_lowercase() {
                b'x' => [1.0, 0.0, 0.0],
                b'y' => [0.0, 1.0, 0.0],
                _ => [0.0, 0.0, 1.0],
            };
            let (s, c) = a.sin_cos();
            let step = dynctl_runtime::model::axis_rotation::<f64>(unit, s, c);
            r = match axis.is_ascii_lowercase() {
                true => r * step,
                false => step * r,
            };
        }
        r
    }
}

/// The reading of one model: its documents, default classes and compiler settings.
pub(super) struct Mj<'a> {
    src: Sources<'a>,
    classes: Classes<'a>,
    compiler: Compiler,
}

/// Parses MJCF text; `file` names it in errors and warnings (collected in `policy`), and its
/// directory is where `<include file>` names are resolved. The equality constraints come
/// with the model.
pub(crate) fn parse(
    text: &str,
    file: &str,
    policy: &Policy,
) -> Result<(Model, Vec<Constraint>), Error> {
    let dir = Path::new(file).parent().unwrap_or(Path::new(""));
    parse_from(text, file, dir, policy).map(|(model, constraints, _)| (model, constraints))
}

/// [`parse`] with the includes read from `dir` (the main file's directory, where `file` is the
/// name errors give it), and the paths of the included files read.
pub(crate) fn parse_from(
    text: &str,
    file: &str,
    dir: &Path,
    policy: &Policy,
) -> Result<(Model, Vec<Constraint>, Vec<PathBuf>), Error> {
    let ctx = super::error::Ctx { file, policy };
    let main = read_document(ctx, text)?;
    if main.root_element().tag_name().name() == "robot" {
        return Err(ctx.err(
            ErrorKind::Schema,
            Some(main.text_pos_at(main.root_element().range().start).row as usize),
            "root element is <robot>: this is a URDF file, not MJCF (load it as URDF: a `.urdf` \
             file, or `Format::Urdf`)",
        ));
    }
    let included = source::collect_includes(&main, file, dir, policy)?;
    let parsed: Vec<roxmltree::Document<'_>> = included
        .files
        .iter()
        .map(|(name, text)| read_document(super::error::Ctx { file: name, policy }, text))
        .collect::<Result<_, _>>()?;
    let src = Sources::new((&main, file), &included, &parsed, policy);
    let top = src.children(src.root());
    let mut mj = Mj {
        classes: Classes::read(&src, &top)?,
        src,
        compiler: Compiler::DEFAULT,
    };
    for &el in &top {
        if !TOP_LEVEL.contains(&el.tag()) {
            return Err(mj.src.err(
                ErrorKind::Schema,
                el,
                format!("<{}>: not an element of <mujoco>", el.tag()),
            ));
        }
    }
    for &el in top.iter().filter(|e| e.tag() == "compiler") {
        mj.compiler = mj.read_compiler(el, mj.compiler)?;
    }
    let gravity = mj.gravity(&top)?;
    let name = mj
        .src
        .root()
        .attribute("model")
        .unwrap_or("MuJoCo Model")
        .to_string();
    let (links, joints, scratch) = body::read(&mj, &top)?;
    let free = joints
        .iter()
        .any(|j| j.kind == super::tree::RawKind::Floating);
    if policy.options.floating_base && !free {
        return Err(mj.src.err(
            ErrorKind::Schema,
            mj.src.root(),
            "the `floating_base` option: an MJCF model's base is the world, which does not fly; \
             a free-flying base is a <freejoint/> in the robot's top-level body",
        ));
    }
    let constraints = equality::read(&mj, &top, &links)?;
    let model = tree::build(
        scratch.ctx(file),
        RawRobot {
            name,
            links,
            joints,
            gravity,
        },
    )?;
    Ok((scratch.finish(model), constraints, included.paths))
}

impl<'a> Mj<'a> {
    /// The attribute `name` written on `el` itself (elements without defaults).
    fn own(&self, el: El<'a>, name: &'a str) -> Option<Val<'a>> {
        el.attribute(name).map(|text| Val { el, name, text })
    }

    /// An error for a keyword attribute that is none of `valid`.
    fn keyword_error(&self, v: Val<'_>, owner: &str, valid: &[&str]) -> Error {
        self.src.err(
            ErrorKind::Schema,
            v.el,
            format!(
                "{owner}: <{} {}=\"{}\">: expected one of {}",
                v.el.tag(),
                v.name,
                v.text,
                valid
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    }

    /// `settings` updated by one `<compiler>` element.
    fn read_compiler(&self, el: El<'a>, mut settings: Compiler) -> Result<Compiler, Error> {
        let owner = "<compiler>";
        if let Some(v) = self.own(el, "angle") {
            settings.degrees = match v.text {
                "degree" => true,
                "radian" => false,
                _ => return Err(self.keyword_error(v, owner, &["degree", "radian"])),
            };
        }
        if let Some(v) = self.own(el, "eulerseq") {
            let seq = v.text.as_bytes();
            if seq.len() != 3 || !seq.iter().all(|c| b"xyzXYZ".contains(c)) {
                return Err(self.src.err(
                    ErrorKind::Schema,
                    el,
                    format!(
                        "{owner}: eulerseq=\"{}\": expected three of x, y, z, X, Y, Z",
                        v.text
                    ),
                ));
            }
            settings.eulerseq = [seq[0], seq[1], seq[2]];
        }
        if let Some(v) = self.own(el, "inertiafromgeom") {
            settings.from_geom = match v.text {
                "auto" => FromGeom::Auto,
                "true" => FromGeom::Always,
                "false" => FromGeom::Never,
                _ => return Err(self.keyword_error(v, owner, &["true", "false", "auto"])),
            };
        }
        if let Some(v) = self.own(el, "settotalmass") {
            let m = self.number(v, owner)?;
            // MuJoCo: a non-positive value leaves the masses as they are.
            settings.total_mass = (m > 0.0).then_some(m);
        }
        if let Some(v) = self.own(el, "inertiagrouprange") {
            let [lo, hi] = self.numbers::<2>(v, owner)?;
            settings.groups = [lo as i64, hi as i64];
        }
        self.refuse_compiler(el)?;
        Ok(settings)
    }

    /// The `<compiler>` settings dynctl does not apply, refused when they would change the
    /// model: global coordinates, balanced or bounded inertias, realigned free bodies.
    fn refuse_compiler(&self, el: El<'a>) -> Result<(), Error> {
        let refused = [
            (
                "coordinate",
                "local",
                "only local coordinates are read (MuJoCo 2.3.3 removed `global`)",
            ),
            ("balanceinertia", "false", "inertias are used as written"),
            (
                "alignfree",
                "false",
                "the free body's frame is kept as written",
            ),
            ("boundmass", "0", "masses are used as written"),
            ("boundinertia", "0", "inertias are used as written"),
        ];
        for (attr, accepted, why) in refused {
            let Some(v) = self.own(el, attr) else {
                continue;
            };
            let text = v.text.trim();
            let same = text == accepted
                || matches!((text.parse::<f64>(), accepted.parse::<f64>()), (Ok(a), Ok(b)) if a == b);
            if !same {
                return Err(self.src.err(
                    ErrorKind::Schema,
                    el,
                    format!("<compiler {attr}=\"{}\"> is not supported ({why})", v.text),
                ));
            }
        }
        Ok(())
    }

    /// `<option gravity>` (the last given), zero under `<flag gravity="disable"/>`.
    fn gravity(&self, top: &[El<'a>]) -> Result<[f64; 3], Error> {
        let mut g = DEFAULT_GRAVITY;
        for &opt in top.iter().filter(|e| e.tag() == "option") {
            if let Some(v) = self.own(opt, "gravity") {
                g = self.numbers::<3>(v, "<option>")?;
            }
            for flag in self
                .src
                .children(opt)
                .into_iter()
                .filter(|e| e.tag() == "flag")
            {
                if flag.attribute("gravity") == Some("disable") {
                    g = [0.0; 3];
                }
            }
        }
        Ok(g)
    }
}
