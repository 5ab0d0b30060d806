//! Model mismatch: a payload lumped into a body.

use crate::model::Model;
use crate::spatial::{Inertia, Pose, Sym3, Vec3};
use crate::{Error, ErrorKind};

/// Adds payloads to a [`Model`] (an extension of the shared model type).
///
/// ```
/// use dynctl_runtime::{model::examples, sim::PayloadExt};
/// let model = examples::planar_2r();
/// let heavy = model.with_tip_payload(0.5).unwrap();
/// let last = model.dof() - 1;
/// assert_eq!(heavy.joints[last].inertia.mass, model.joints[last].inertia.mass + 0.5);
/// ```
pub trait PayloadExt: Sized {
    /// A copy with a point mass `mass` (kg) at `com` (m, in frame `frame`'s coordinates)
    /// lumped into the inertia of the body carrying `frame`.
    fn with_payload(&self, frame: &str, mass: f64, com: [f64; 3]) -> Result<Self, Error>;

    /// A copy with a point mass `mass` (kg) at the origin of the default tip frame
    /// ([`Model::default_tip`]).
    fn with_tip_payload(&self, mass: f64) -> Result<Self, Error>;
}

impl PayloadExt for Model {
    fn with_payload(&self, frame: &str, mass: f64, com: [f64; 3]) -> Result<Self, Error> {
        let f = self.frame_index(frame).ok_or_else(|| {
            Error::new(
                ErrorKind::Model,
                alloc::format!("model `{}` has no frame `{frame}`", self.name),
            )
        })?;
        add_point_mass(self, f, mass, com)
    }

    fn with_tip_payload(&self, mass: f64) -> Result<Self, Error> {
        add_point_mass(self, self.default_tip(), mass, [0.0; 3])
    }
}

fn add_point_mass(model: &Model, frame: usize, mass: f64, com: [f64; 3]) -> Result<Model, Error> {
    let f = model.frames.get(frame).ok_or_else(|| {
        Error::new(
            ErrorKind::Model,
            alloc::format!("model `{}` has no frame number {frame}", model.name),
        )
    })?;
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(Error::new(
            ErrorKind::Model,
            alloc::format!("payload on frame `{}`: invalid mass {mass}", f.name),
        ));
    }
    let Some(body) = f.body else {
        return Err(Error::new(
            ErrorKind::Model,
            alloc::format!(
                "payload on frame `{}`: the frame is fixed to the base, which does not move",
                f.name
            ),
        ));
    };
    let placement: Pose<f64> = f.placement;
    let c = placement.act_point(Vec3(com));
    let mut out = model.clone();
    out.joints[body].inertia += Inertia::from_com(mass, c, Sym3::zero());
    Ok(out)
}
