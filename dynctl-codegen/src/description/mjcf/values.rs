//! Attribute values: strict numbers (finite, with the exact count of components) and the
//! orientations MJCF accepts (`quat`, `axisangle`, `euler`, `xyaxes`, `zaxis`), read with the
//! compiler's angle unit and Euler sequence.

use super::defaults::Val;
use super::source::El;
use super::Mj;
use crate::description::error::{Error, ErrorKind};
use crate::description::urdf::{components, quaternion_matrix};
use dynctl_runtime::model::{axis_rotation, snap};
use dynctl_runtime::spatial::{Mat3, Pose, Vec3};

/// Below this norm a direction (an axis, a quaternion, `zaxis`, `xyaxes`' rows) is noise.
const MIN_NORM: f64 = 1e-12;

/// The orientation attributes, of which an element gives at most one.
pub(super) const ORIENTATIONS: [&str; 5] = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];

impl<'a> Mj<'a> {
    /// The error for a value that does not parse as `what`.
    pub(super) fn bad(&self, v: Val<'_>, owner: &str, what: &str) -> Error {
        self.src.err(
            ErrorKind::InvalidNumber,
            v.el,
            format!(
                "{owner}: <{} {}=\"{}\">: expected {what}",
                v.el.tag(),
                v.name,
                v.text
            ),
        )
    }

    /// `K` finite numbers.
    pub(super) fn numbers<const K: usize>(
        &self,
        v: Val<'_>,
        owner: &str,
    ) -> Result<[f64; K], Error> {
        let what = match K {
            1 => "a finite number".to_string(),
            k => format!("{k} finite numbers"),
        };
        components(v.text, K)
            .and_then(|c| c.try_into().ok())
            .ok_or_else(|| self.bad(v, owner, &what))
    }

    /// One finite number.
    pub(super) fn number(&self, v: Val<'_>, owner: &str) -> Result<f64, Error> {
        self.numbers::<1>(v, owner).map(|[x]| x)
    }

    /// One finite number, not negative.
    pub(super) fn non_negative(&self, v: Val<'_>, owner: &str) -> Result<f64, Error> {
        let x = self.number(v, owner)?;
        if x < 0.0 {
            return Err(self.bad(v, owner, "a non-negative number"));
        }
        Ok(x)
    }

    /// Between `min` and `max` finite numbers.
    pub(super) fn list(
        &self,
        v: Val<'_>,
        owner: &str,
        min: usize,
        max: usize,
    ) -> Result<Vec<f64>, Error> {
        let parts: Option<Vec<f64>> = v
            .text
            .split_whitespace()
            .map(|s| s.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect();
        match parts {
            Some(p) if (min..=max).contains(&p.len()) => Ok(p),
            _ => Err(self.bad(v, owner, &format!("{min} to {max} finite numbers"))),
        }
    }

    /// A direction of non-zero length, normalised.
    pub(super) fn direction(
        &self,
        v: Val<'_>,
        owner: &str,
        d: [f64; 3],
    ) -> Result<[f64; 3], Error> {
        let n = Vec3(d).dot(Vec3(d)).sqrt();
        if n <= MIN_NORM {
            return Err(self.src.err(
                ErrorKind::ZeroAxis,
                v.el,
                format!(
                    "{owner}: <{} {}=\"{}\">: the direction is zero",
                    v.el.tag(),
                    v.name,
                    v.text
                ),
            ));
        }
        Ok(d.map(|x| x / n))
    }

    /// The placement `pos` and orientation (at most one of [`ORIENTATIONS`]) of `el` give,
    /// each from `get` (the element's own attribute, or its defaults').
    pub(super) fn placement(
        &self,
        el: El<'a>,
        get: &dyn Fn(&'a str) -> Option<Val<'a>>,
        owner: &str,
    ) -> Result<Pose<f64>, Error> {
        let trans = match get("pos") {
            Some(v) => self.numbers::<3>(v, owner)?,
            None => [0.0; 3],
        };
        Ok(Pose {
            rot: self.orientation(el, get, owner)?,
            trans: Vec3(trans),
        })
    }

    /// The rotation the orientation attribute of `el` gives (its own, else its defaults'; the
    /// identity without one); two on the element itself are an error.
    pub(super) fn orientation(
        &self,
        el: El<'a>,
        get: &dyn Fn(&'a str) -> Option<Val<'a>>,
        owner: &str,
    ) -> Result<Mat3<f64>, Error> {
        let given: Vec<Val<'a>> = ORIENTATIONS.iter().filter_map(|a| get(a)).collect();
        let own: Vec<Val<'a>> = given
            .iter()
            .copied()
            .filter(|v| v.el.node == el.node)
            .collect();
        if let [a, b, ..] = own.as_slice() {
            return Err(self.src.err(
                ErrorKind::Schema,
                a.el,
                format!(
                    "{owner}: <{}> has both `{}` and `{}`; give one orientation",
                    a.el.tag(),
                    a.name,
                    b.name
                ),
            ));
        }
        let Some(&v) = own.first().or(given.first()) else {
            return Ok(Mat3::identity());
        };
        let angle = |x: f64| self.compiler.angle(x);
        let rot = match v.name {
            "quat" => {
                let [w, x, y, z] = self.numbers::<4>(v, owner)?;
                if (w * w + x * x + y * y + z * z).sqrt() <= MIN_NORM {
                    return Err(self.bad(v, owner, "a quaternion `w x y z`, not all zero"));
                }
                quaternion_matrix([x, y, z, w])
            }
            "axisangle" => {
                let [x, y, z, a] = self.numbers::<4>(v, owner)?;
                let axis = self.direction(v, owner, [x, y, z])?;
                let (s, c) = angle(a).sin_cos();
                axis_rotation::<f64>(axis, s, c)
            }
            "euler" => {
                let e = self.numbers::<3>(v, owner)?;
                self.compiler.euler(e.map(angle))
            }
            "xyaxes" => xy_axes(self, v, owner)?,
            _ => {
                let z = self.numbers::<3>(v, owner)?;
                z_to(self.direction(v, owner, z)?)
            }
        };
        Ok(Mat3(rot.0.map(|r| r.map(snap))))
    }
}

/// The rotation whose x axis is the first row of `xyaxes` and y the second, made orthogonal to
/// x (as MuJoCo does), z their cross product.
fn xy_axes(mj: &Mj<'_>, v: Val<'_>, owner: &str) -> Result<Mat3<f64>, Error> {
    let a = mj.numbers::<6>(v, owner)?;
    let x = Vec3(mj.direction(v, owner, [a[0], a[1], a[2]])?);
    let y = Vec3([a[3], a[4], a[5]]);
    let y = Vec3(mj.direction(v, owner, (y - x.scale(x.dot(y))).0)?);
    let z = x.cross(y);
    Ok(Mat3([0, 1, 2].map(|i| [x.0[i], y.0[i], z.0[i]])))
}

/// The smallest rotation taking the z axis to the unit vector `d` (MuJoCo's `zaxis` and
/// `fromto`): about `z × d` by the angle between them; the half-turn about x for `d = −z`.
pub(super) fn z_to(d: [f64; 3]) -> Mat3<f64> {
    let axis = Vec3([0.0, 0.0, 1.0]).cross(Vec3(d));
    let s = axis.dot(axis).sqrt();
    let c = d[2];
    if s < MIN_NORM {
        return match c > 0.0 {
            true => Mat3::identity(),
            false => axis_rotation::<f64>([1.0, 0.0, 0.0], 0.0, -1.0),
        };
    }
    axis_rotation::<f64>(axis.scale(1.0 / s).0, s, c)
}
