//! A body's mass data: its `<inertial>`, or the sum of its geoms' as the compiler's
//! `inertiafromgeom` says.

use super::super::source::El;
use super::super::{geom, FromGeom};
use super::Walk;
use crate::description::error::{Error, ErrorKind};
use crate::description::tree::RawInertial;
use dynctl_runtime::spatial::{Inertia, Mat3, Sym3, Vec3};

impl<'a> Walk<'_, 'a> {
    /// A body's mass data: its `<inertial>`, or the sum of its geoms' as the compiler's
    /// `inertiafromgeom` says; `None` for a massless body.
    pub(super) fn inertial(
        &self,
        children: &[El<'a>],
        class: &'a str,
        owner: &str,
    ) -> Result<Option<RawInertial>, Error> {
        let mj = self.mj;
        let mut given = children.iter().filter(|c| c.tag() == "inertial");
        let inertial = given.next().copied();
        if let Some(&second) = given.next() {
            return Err(mj.src.err(
                ErrorKind::Schema,
                second,
                format!("{owner}: a second <inertial>"),
            ));
        }
        let from_geom = match mj.compiler.from_geom {
            FromGeom::Always => true,
            FromGeom::Auto => inertial.is_none(),
            FromGeom::Never => false,
        };
        if !from_geom {
            return inertial.map(|i| self.read_inertial(i, owner)).transpose();
        }
        let mut sum = Inertia::zero();
        let mut any = false;
        for &g in children.iter().filter(|c| c.tag() == "geom") {
            if let Some(i) = geom::inertia(mj, mj.classes.item(&mj.src, g, class)?, owner)? {
                sum += i;
                any = true;
            }
        }
        Ok(any.then(|| about_com(&sum)))
    }

    /// An `<inertial>`: `pos`, `mass`, `diaginertia` or `fullinertia`, an orientation.
    fn read_inertial(&self, el: El<'a>, owner: &str) -> Result<RawInertial, Error> {
        let mj = self.mj;
        let get = |a: &'a str| mj.own(el, a);
        let required = |a: &str| {
            mj.src.err(
                ErrorKind::Schema,
                el,
                format!("{owner}: <inertial> lacks `{a}`"),
            )
        };
        let pos = mj.numbers::<3>(get("pos").ok_or_else(|| required("pos"))?, owner)?;
        let mass = mj.number(get("mass").ok_or_else(|| required("mass"))?, owner)?;
        let i = match (get("diaginertia"), get("fullinertia")) {
            (Some(v), None) => {
                let [a, b, c] = mj.numbers::<3>(v, owner)?;
                [a, b, c, 0.0, 0.0, 0.0]
            }
            (None, Some(v)) => mj.numbers::<6>(v, owner)?,
            (Some(_), Some(_)) => {
                return Err(mj.src.err(
                    ErrorKind::Schema,
                    el,
                    format!(
                        "{owner}: <inertial> has both `diaginertia` and `fullinertia`; give one"
                    ),
                ))
            }
            (None, None) => return Err(required("diaginertia` or `fullinertia")),
        };
        Ok(RawInertial {
            mass,
            com: pos,
            rot: mj.orientation(el, &get, owner)?,
            i,
        })
    }
}

/// Mass data about the centre of mass from an inertia about the body origin.
fn about_com(i: &Inertia<f64>) -> RawInertial {
    let m = i.mass;
    let com = match m > 0.0 {
        true => i.h.scale(1.0 / m),
        false => Vec3::zero(),
    };
    // Ī = I_c + (the shift `from_com` adds for a point mass at c).
    let shift = Inertia::from_com(m, com, Sym3::zero()).ibar.0;
    RawInertial {
        mass: m,
        com: com.0,
        rot: Mat3::identity(),
        i: [0, 1, 2, 3, 4, 5].map(|k| i.ibar.0[k] - shift[k]),
    }
}
