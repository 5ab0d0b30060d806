//! A body's inertia from its geoms, as MuJoCo's compiler computes it: each primitive solid
//! (sphere, capsule, cylinder, box, ellipsoid) of uniform `density` (default 1000 kg/m³) or of
//! the given `mass`, placed by `pos` and orientation or by `fromto`, the body's inertia the sum.
//! Meshes, planes, height fields and shells are refused when their inertia would be needed.

use super::defaults::Item;
use super::values::z_to;
use super::Mj;
use crate::description::error::{Error, ErrorKind};
use dynctl_runtime::spatial::{Inertia, Pose, Sym3, Vec3};
use std::f64::consts::PI;

/// MuJoCo's default geom density (water), kg/m³.
const DEFAULT_DENSITY: f64 = 1000.0;

/// A primitive solid about its centre, in the geom frame (z the axis of revolution).
#[derive(Clone, Copy, Debug)]
enum Solid {
    Sphere {
        r: f64,
    },
    /// Radius and half-length of the cylindrical part.
    Capsule {
        r: f64,
        half: f64,
    },
    Cylinder {
        r: f64,
        half: f64,
    },
    /// Half-sizes.
    Box {
        half: [f64; 3],
    },
    /// Radii.
    Ellipsoid {
        radii: [f64; 3],
    },
}

impl Solid {
    /// The volume (m³).
    fn volume(self) -> f64 {
        match self {
            Solid::Sphere { r } => 4.0 / 3.0 * PI * r.powi(3),
            Solid::Capsule { r, half } => 4.0 / 3.0 * PI * r.powi(3) + PI * r * r * 2.0 * half,
            Solid::Cylinder { r, half } => PI * r * r * 2.0 * half,
            Solid::Box { half } => 8.0 * half[0] * half[1] * half[2],
            Solid::Ellipsoid { radii } => 4.0 / 3.0 * PI * radii[0] * radii[1] * radii[2],
        }
    }

    /// The principal moments about the centre for mass `m`, along the geom axes.
    fn moments(self, m: f64) -> [f64; 3] {
        match self {
            Solid::Sphere { r } => [0.4 * m * r * r; 3],
            Solid::Capsule { r, half } => {
                // The cylinder, and the two hemispheres (a sphere's mass, by volume) moved out.
                let h = 2.0 * half;
                let m_sphere = m * (4.0 / 3.0 * r) / (4.0 / 3.0 * r + h);
                let m_cyl = m - m_sphere;
                // Each hemisphere about the capsule's centre: ⅖ m r² + m (h²/4 + 3 h r / 8).
                let across = m_cyl * (3.0 * r * r + h * h) / 12.0
                    + m_sphere * (0.4 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0);
                let along = m_cyl * r * r / 2.0 + 0.4 * m_sphere * r * r;
                [across, across, along]
            }
            Solid::Cylinder { r, half } => {
                let across = m * (3.0 * r * r + 4.0 * half * half) / 12.0;
                [across, across, m * r * r / 2.0]
            }
            Solid::Box { half: [a, b, c] } => {
                [b * b + c * c, a * a + c * c, a * a + b * b].map(|s| m * s / 3.0)
            }
            Solid::Ellipsoid { radii: [a, b, c] } => {
                [b * b + c * c, a * a + c * c, a * a + b * b].map(|s| m * s / 5.0)
            }
        }
    }
}

/// The inertia of geom `g` about the body frame; `None` when it gives none (outside the
/// compiler's `inertiagrouprange`, or of zero mass or density).
pub(super) fn inertia<'a>(
    mj: &Mj<'a>,
    g: Item<'a>,
    owner: &str,
) -> Result<Option<Inertia<f64>>, Error> {
    let attr = |name: &'a str| mj.classes.attr(g, name);
    let owner = match g.el.attribute("name") {
        Some(n) => format!("{owner}: geom `{n}`"),
        None => format!("{owner}: a geom"),
    };
    let group = match attr("group") {
        Some(v) => mj.number(v, &owner)?,
        None => 0.0,
    };
    let [lo, hi] = mj.compiler.groups;
    if group < lo as f64 || group > hi as f64 {
        return Ok(None);
    }
    let mass = attr("mass")
        .map(|v| mj.non_negative(v, &owner))
        .transpose()?;
    let density = match attr("density") {
        Some(v) => mj.non_negative(v, &owner)?,
        None => DEFAULT_DENSITY,
    };
    if mass == Some(0.0) || (mass.is_none() && density == 0.0) {
        return Ok(None);
    }
    let ty = attr("type").map_or("sphere", |v| v.text);
    let refuse = |why: &str| {
        mj.src.err(
            ErrorKind::Schema,
            g.el,
            format!(
                "{owner}: {why}, and the body's inertia would come from its geoms \
                 (`inertiafromgeom`); give the body an <inertial>"
            ),
        )
    };
    if attr("shellinertia").is_some_and(|v| v.text == "true") {
        return Err(refuse(
            "dynctl does not compute a shell's inertia (`shellinertia`)",
        ));
    }
    let fromto = attr("fromto")
        .map(|v| mj.numbers::<6>(v, &owner))
        .transpose()?;
    let length = fromto.map(|f| {
        let d = Vec3([f[3] - f[0], f[4] - f[1], f[5] - f[2]]);
        d.dot(d).sqrt()
    });
    let solid = solid(mj, g, ty, length, &owner).map_err(|why| match why {
        Refusal::Unsupported(why) => refuse(&why),
        Refusal::Error(e) => e,
    })?;
    let pose = match fromto {
        Some(f) if length.is_some_and(|l| l > 0.0) => {
            let l = length.unwrap_or(1.0);
            Pose {
                rot: z_to([(f[3] - f[0]) / l, (f[4] - f[1]) / l, (f[5] - f[2]) / l]),
                trans: Vec3([0, 1, 2].map(|i| (f[i] + f[i + 3]) / 2.0)),
            }
        }
        _ => mj.placement(g.el, &attr, &owner)?,
    };
    let m = mass.unwrap_or_else(|| density * solid.volume());
    let [ix, iy, iz] = solid.moments(m);
    let own = Inertia::from_com(m, Vec3::zero(), Sym3([ix, iy, iz, 0.0, 0.0, 0.0]));
    Ok(Some(pose.act_inertia(&own)))
}

/// Why a geom gives no solid: it is not a primitive (the message says why), or an error.
enum Refusal {
    Unsupported(String),
    Error(Error),
}

impl From<Error> for Refusal {
    fn from(e: Error) -> Self {
        Refusal::Error(e)
    }
}

/// The solid of geom `g` of type `ty` from its `size` (the half-length from `fromto` when it
/// has a non-zero `length`).
fn solid<'a>(
    mj: &Mj<'a>,
    g: Item<'a>,
    ty: &str,
    length: Option<f64>,
    owner: &str,
) -> Result<Solid, Refusal> {
    let size = match mj.classes.attr(g, "size") {
        Some(v) => mj.list(v, owner, 1, 3)?,
        None => Vec::new(),
    };
    let dim = |k: usize| -> Result<f64, Error> {
        match size.get(k).copied() {
            Some(x) if x > 0.0 => Ok(x),
            _ => Err(mj.src.err(
                ErrorKind::InvalidNumber,
                g.el,
                format!(
                    "{owner}: a `{ty}` geom needs a positive size[{k}] (`size` gives {size:?})"
                ),
            )),
        }
    };
    let half_length = |k: usize| match length {
        Some(l) if l > 0.0 => Ok(l / 2.0),
        _ => dim(k),
    };
    Ok(match ty {
        "sphere" => Solid::Sphere { r: dim(0)? },
        "capsule" => Solid::Capsule {
            r: dim(0)?,
            half: half_length(1)?,
        },
        "cylinder" => Solid::Cylinder {
            r: dim(0)?,
            half: half_length(1)?,
        },
        "box" => Solid::Box {
            half: [dim(0)?, dim(1)?, half_length(2)?],
        },
        "ellipsoid" => Solid::Ellipsoid {
            radii: [dim(0)?, dim(1)?, half_length(2)?],
        },
        "mesh" | "sdf" => {
            return Err(Refusal::Unsupported(format!(
                "dynctl does not compute a `{ty}` geom's inertia"
            )))
        }
        "plane" | "hfield" => {
            return Err(Refusal::Unsupported(format!("a `{ty}` geom has no volume")))
        }
        other => {
            return Err(Refusal::Error(mj.src.err(
                ErrorKind::Schema,
                g.el,
                format!(
                    "{owner}: unknown geom type `{other}` (MJCF's are plane, hfield, sphere, \
                     capsule, ellipsoid, cylinder, box, mesh, sdf)"
                ),
            )))
        }
    })
}
