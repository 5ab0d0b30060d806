//! Constraint models, named after Pinocchio's `RigidConstraintModel`: a point (3D) or surface
//! (6D) contact of a frame with the world, or the same between two frames of one robot (a loop
//! closure), each in its reference frame, with optional Baumgarte gains; and the
//! [`ConstraintSet`] of `K` rows the constrained-dynamics functions take.

use crate::nalgebra::IsometryMatrix3;
use crate::{Error, ErrorKind, FrameId};
use alloc::format;
use alloc::vec::Vec;

/// What a constraint holds: Pinocchio's `ContactType`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactType {
    /// `CONTACT_3D`: a point contact, 3 rows. The constraint is the velocity of the contact
    /// point (the frame origin, or the relative velocity of the two points of a loop closure);
    /// its acceleration is the point's classical acceleration.
    Contact3D,
    /// `CONTACT_6D`: a surface contact (a weld), 6 rows `[v; ω]`: the frame's twist (or the
    /// twist of frame 1 relative to frame 2, both taken at frame 1's origin); its acceleration
    /// is the spatial one.
    Contact6D,
}

impl ContactType {
    /// The number of rows: 3 or 6.
    pub const fn dimension(self) -> usize {
        match self {
            ContactType::Contact3D => 3,
            ContactType::Contact6D => 6,
        }
    }
}

/// The axes a constraint's rows (its velocity, acceleration and force λ) are expressed in:
/// Pinocchio's `ReferenceFrame` (its `WORLD` is not a constraint frame there either).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReferenceFrame {
    /// `LOCAL`: the axes of (the contact frame of) frame 1, at its origin.
    Local,
    /// `LOCAL_WORLD_ALIGNED`: world axes, at the origin of frame 1 (the axes of a fixed
    /// base's base frame).
    LocalWorldAligned,
}

/// Baumgarte stabilisation gains (Pinocchio's `BaumgarteCorrectorParameters`, one gain for
/// every axis): the constraint acceleration is asked to be `−Kp e − Kd ė` instead of zero,
/// `e` the position error of the constraint in frame 1's axes (the offset of point 2 from
/// point 1 for 3D, `−log₆(¹M₂)` for 6D) and `ė` its velocity error, so a drifting constraint
/// returns like a critically damped spring for `Kd = 2 √Kp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Baumgarte {
    kp: f64,
    kd: f64,
}

impl Baumgarte {
    /// The gains `kp` (1/s²) and `kd` (1/s); fails unless both are finite and non-negative.
    ///
    /// ```
    /// use dynctl_runtime::constraints::Baumgarte;
    /// assert!(Baumgarte::new(100.0, 20.0).is_ok());
    /// assert!(Baumgarte::new(-1.0, 20.0).is_err());
    /// assert!(Baumgarte::new(100.0, f64::NAN).is_err());
    /// ```
    pub fn new(kp: f64, kd: f64) -> Result<Self, Error> {
        for (name, gain) in [("Kp", kp), ("Kd", kd)] {
            if !(gain.is_finite() && gain >= 0.0) {
                return Err(Error::new(
                    ErrorKind::Constraint,
                    format!("Baumgarte gain {name} must be finite and non-negative, got {gain}"),
                ));
            }
        }
        Ok(Baumgarte { kp, kd })
    }

    /// The position gain `Kp` (1/s²).
    pub fn kp(&self) -> f64 {
        self.kp
    }

    /// The velocity gain `Kd` (1/s).
    pub fn kd(&self) -> f64 {
        self.kd
    }
}

/// The second side of a constraint: the world, or another frame of the robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Anchor<const F: usize> {
    /// The world, at a placement (Pinocchio's `joint2_placement` with `joint2_id = 0`): where
    /// the contact is held, used only by the Baumgarte position term.
    World(Option<IsometryMatrix3<f64>>),
    /// A frame of the robot, with the contact frame's placement in it (a loop closure).
    Frame(FrameId<F>, IsometryMatrix3<f64>),
}

/// One constraint, Pinocchio's `RigidConstraintModel`: `frame` (with the contact frame's
/// `placement` in it, the identity by default) held to the world or to a second frame of the
/// robot, as a [`ContactType`] in a [`ReferenceFrame`], with optional [`Baumgarte`] gains.
/// Frames are the [`FrameId`]s of a [`FramesModel`](crate::FramesModel) or
/// [`FloatingFramesModel`](crate::FloatingFramesModel) (see [`constraint_frame`]).
///
/// ```
/// use dynctl_runtime::constraints::{ContactType, ReferenceFrame, RigidConstraintModel};
/// use dynctl_runtime::FrameId;
/// let foot = FrameId::<4>::new(0).expect("a frame");
/// let c = RigidConstraintModel::to_world(ContactType::Contact3D, foot, ReferenceFrame::Local);
/// assert_eq!(c.dimension(), 3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidConstraintModel<const F: usize> {
    kind: ContactType,
    reference: ReferenceFrame,
    frame: FrameId<F>,
    placement: IsometryMatrix3<f64>,
    anchor: Anchor<F>,
    baumgarte: Option<Baumgarte>,
}

impl<const F: usize> RigidConstraintModel<F> {
    /// `frame` held to the world (Pinocchio's constraint with `joint2_id = 0`), with no
    /// Baumgarte term.
    pub fn to_world(kind: ContactType, frame: FrameId<F>, reference: ReferenceFrame) -> Self {
        RigidConstraintModel {
            kind,
            reference,
            frame,
            placement: IsometryMatrix3::identity(),
            anchor: Anchor::World(None),
            baumgarte: None,
        }
    }

    /// `frame1` held to `frame2` (a loop closure: Pinocchio's constraint between `joint1` and
    /// `joint2`), the rows in `reference` of frame 1.
    pub fn between(
        kind: ContactType,
        frame1: FrameId<F>,
        frame2: FrameId<F>,
        reference: ReferenceFrame,
    ) -> Self {
        RigidConstraintModel {
            anchor: Anchor::Frame(frame2, IsometryMatrix3::identity()),
            ..Self::to_world(kind, frame1, reference)
        }
    }

    /// With the contact frames at `placement1` in frame 1 and (for a loop closure) at
    /// `placement2` in frame 2; `placement2` is ignored for a contact with the world (see
    /// [`anchored_at`](Self::anchored_at)).
    pub fn with_placements(
        mut self,
        placement1: IsometryMatrix3<f64>,
        placement2: IsometryMatrix3<f64>,
    ) -> Self {
        self.placement = placement1;
        if let Anchor::Frame(frame2, _) = self.anchor {
            self.anchor = Anchor::Frame(frame2, placement2);
        }
        self
    }

    /// A contact with the world held at `pose` (in the world): the reference of the Baumgarte
    /// position term. Ignored for a loop closure.
    pub fn anchored_at(mut self, pose: IsometryMatrix3<f64>) -> Self {
        if let Anchor::World(_) = self.anchor {
            self.anchor = Anchor::World(Some(pose));
        }
        self
    }

    /// With Baumgarte stabilisation `gains`.
    pub fn with_baumgarte(mut self, gains: Baumgarte) -> Self {
        self.baumgarte = Some(gains);
        self
    }

    /// The number of rows, 3 or 6.
    pub fn dimension(&self) -> usize {
        self.kind.dimension()
    }

    /// The contact type.
    pub fn kind(&self) -> ContactType {
        self.kind
    }

    /// The reference frame of the rows.
    pub fn reference(&self) -> ReferenceFrame {
        self.reference
    }

    /// Frame 1 and the contact frame's placement in it.
    pub fn frame(&self) -> (FrameId<F>, IsometryMatrix3<f64>) {
        (self.frame, self.placement)
    }

    /// The second side.
    pub fn anchor(&self) -> Anchor<F> {
        self.anchor
    }

    /// The Baumgarte gains, if any.
    pub fn baumgarte(&self) -> Option<Baumgarte> {
        self.baumgarte
    }
}

/// The frame called `name` among a model's frames `names` (its `frame_names()`), or an error
/// naming it and the frames there are.
///
/// ```
/// use dynctl_runtime::constraints::constraint_frame;
/// let names = ["FL_FOOT", "FR_FOOT"];
/// assert_eq!(constraint_frame(names, "FR_FOOT").map(|f| f.index()), Ok(1));
/// let e = constraint_frame(names, "HL_FOOT").unwrap_err();
/// assert!(e.to_string().contains("`HL_FOOT`"));
/// ```
pub fn constraint_frame<const F: usize>(names: [&str; F], name: &str) -> Result<FrameId<F>, Error> {
    names
        .iter()
        .position(|n| *n == name)
        .and_then(FrameId::new)
        .ok_or_else(|| {
            Error::new(
                ErrorKind::Constraint,
                format!("no constraint frame `{name}`: the model's frames are {names:?}"),
            )
        })
}

/// `K` constraint rows: the constraints in order, their rows stacked (λ is laid out the same
/// way), checked when made.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintSet<const F: usize, const K: usize> {
    constraints: Vec<RigidConstraintModel<F>>,
}

impl<const F: usize, const K: usize> ConstraintSet<F, K> {
    /// The set of `constraints`; fails unless their rows add up to `K`, or if a contact with
    /// the world has a Baumgarte position gain but no anchor (it would pull the frame to the
    /// world origin).
    ///
    /// ```
    /// use dynctl_runtime::constraints::{ConstraintSet, ContactType, ReferenceFrame};
    /// use dynctl_runtime::constraints::RigidConstraintModel;
    /// use dynctl_runtime::FrameId;
    /// let point = |k| {
    ///     let frame = FrameId::<2>::new(k).expect("a frame");
    ///     RigidConstraintModel::to_world(ContactType::Contact3D, frame, ReferenceFrame::Local)
    /// };
    /// assert!(ConstraintSet::<2, 6>::new([point(0), point(1)]).is_ok());
    /// assert!(ConstraintSet::<2, 12>::new([point(0), point(1)]).is_err());
    /// ```
    pub fn new(
        constraints: impl IntoIterator<Item = RigidConstraintModel<F>>,
    ) -> Result<Self, Error> {
        let constraints: Vec<_> = constraints.into_iter().collect();
        let rows: usize = constraints.iter().map(|c| c.dimension()).sum();
        if rows != K {
            return Err(Error::new(
                ErrorKind::Constraint,
                format!(
                    "the {} constraints have {rows} rows, the set was instantiated with K = {K}",
                    constraints.len()
                ),
            ));
        }
        for (k, c) in constraints.iter().enumerate() {
            let pulls = c.baumgarte.is_some_and(|b| b.kp > 0.0);
            if pulls && c.anchor == Anchor::World(None) {
                return Err(Error::new(
                    ErrorKind::Constraint,
                    format!(
                        "constraint {k} (frame {}) has a Baumgarte position gain Kp > 0 but no \
                         anchor: give the world pose it is held at with `anchored_at`",
                        c.frame.index()
                    ),
                ));
            }
        }
        Ok(ConstraintSet { constraints })
    }

    /// The constraints, in row order.
    pub fn constraints(&self) -> &[RigidConstraintModel<F>] {
        &self.constraints
    }

    /// Each constraint with its first row.
    pub(crate) fn with_rows(&self) -> impl Iterator<Item = (usize, &RigidConstraintModel<F>)> {
        self.constraints.iter().scan(0, |row, c| {
            let first = *row;
            *row += c.dimension();
            Some((first, c))
        })
    }
}
