//! The constant robot model: a fixed-base kinematic tree of one-degree-of-freedom joints.
//!
//! Joints are numbered so that every parent comes before its children (`parent[i] < i`); joint
//! `i` moves body `i`, and `q[i]` is its coordinate. Fixed joints of a description have been
//! merged into their parent body by the time a [`Model`] exists; the frames they carried stay
//! addressable as [`Frame`]s.

use crate::spatial::{Inertia, Mat3, Pose, Sym3, Vec3};
use crate::{Error, ErrorKind, Real};
use alloc::string::String;
use alloc::vec::Vec;

pub mod examples;
pub mod free_flyer;
pub mod friction;
pub mod transform;

/// How a joint moves its body relative to the joint frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation by `q` radians about the unit axis (revolute and continuous URDF joints).
    Revolute,
    /// Translation by `q` metres along the unit axis.
    Prismatic,
}

/// Position, velocity and effort limits of a joint (informational: the algorithms ignore them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Velocity limit (rad/s or m/s); `f64::INFINITY` when not given.
    pub velocity: f64,
    /// Effort limit (N·m or N); `f64::INFINITY` when not given.
    pub effort: f64,
}

/// A mimic relation read from a description: `q = multiplier · q[joint] + offset`.
/// dynctl treats mimic joints as independent joints; the relation is kept for the user.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// Name of the joint mimicked.
    pub joint: String,
    /// Multiplier.
    pub multiplier: f64,
    /// Offset.
    pub offset: f64,
}

/// The drive of a joint: rotor inertia and friction, parameters of the actuator rather than of
/// the rigid body. The rigid-body functions (`M`, `C`, `g`, `τ`, `q̈`) include the armature only,
/// as Pinocchio does with `model.armature` (0 by default, so they are Pinocchio's rigid-body
/// dynamics); the friction effort is its own function ([`crate::model::friction`]).
///
/// Sign convention: the friction effort `τ_f = F_v q̇ + F_c sign(q̇) + τ_o` is what the
/// actuator must supply on top of the rigid-body effort, `τ = M q̈ + C q̇ + g + τ_f`, so `F_v`
/// and `F_c` are non-negative for a dissipative joint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Actuator {
    /// Armature `I_a`: rotor inertia reflected through the transmission (kg·m² or kg), added
    /// to `M`'s diagonal.
    pub armature: f64,
    /// Viscous friction coefficient `F_v` (N·m·s/rad or N·s/m): URDF `<dynamics damping>`.
    pub viscous: f64,
    /// Coulomb friction `F_c` (N·m or N): URDF `<dynamics friction>`.
    pub coulomb: f64,
    /// Constant offset `τ_o` (N·m or N), e.g. an unmodelled spring preload or sensor bias.
    pub offset: f64,
}

impl Actuator {
    /// Whether every coefficient is 0.
    pub fn is_zero(&self) -> bool {
        *self == Actuator::default()
    }
}

/// One joint and the body it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name (unique in the model).
    pub name: String,
    /// The name of the body (link) it moves.
    pub body: String,
    /// Index of the parent joint, `None` when the parent is the fixed base.
    pub parent: Option<usize>,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Placement of the joint frame in the parent body frame (at `q = 0` the body frame
    /// coincides with the joint frame).
    pub placement: Pose<f64>,
    /// Inertia of the body about its own frame origin, fixed children lumped in.
    pub inertia: Inertia<f64>,
    /// Limits, when the description gives them.
    pub limits: Option<JointLimits>,
    /// Mimic relation, when the description gives one (not enforced).
    pub mimic: Option<Mimic>,
    /// Armature and friction of the joint's drive (all 0 unless the description gives them).
    pub actuator: Actuator,
}

/// A named frame rigidly attached to a body or to the base: a candidate tip.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The frame's name (a link name of the description).
    pub name: String,
    /// The joint whose body carries it; `None` for the base.
    pub body: Option<usize>,
    /// Placement of the frame in that body's frame.
    pub placement: Pose<f64>,
}

/// How the base (root link) of a [`Model`] moves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Root {
    /// Fixed in the world: the base frame is the world frame, `q` and `q̇` hold the joints only.
    #[default]
    Fixed,
    /// Free-flying, with Pinocchio's `JointModelFreeFlyer` conventions: `q` starts with the base
    /// position in the world and its orientation quaternion `(x, y, z, w)` (7 entries), `v`
    /// with the base's linear and angular velocity in the base frame (6 entries), and both go
    /// on with the joints. The base body's inertia (the root link with its fixed children) is
    /// `inertia`.
    FreeFlyer {
        /// Inertia of the base body about the base frame origin.
        inertia: Inertia<f64>,
    },
}

/// Configuration entries of a free-flying base ahead of the joints: position and quaternion.
pub const FREE_FLYER_NQ: usize = 7;
/// Velocity entries of a free-flying base ahead of the joints: linear and angular velocity.
pub const FREE_FLYER_NV: usize = 6;

/// A validated robot model: a kinematic tree of one-DoF joints on a fixed or free-flying base.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The robot's name.
    pub name: String,
    /// The name of the base (root) link.
    pub base: String,
    /// The joints, parents before children.
    pub joints: Vec<Joint>,
    /// Every named frame: one per body (at its origin), the base, and those of merged fixed
    /// joints.
    pub frames: Vec<Frame>,
    /// Gravity acceleration in the base frame (m/s²); in the world frame for a free-flying
    /// base.
    pub gravity: [f64; 3],
    /// Whether the base is fixed or free-flying.
    pub root: Root,
}

/// How far from 1 the squared norm of a joint axis may be: parsers normalise axes, so only
/// a hand-built model that forgot to is off by more than rounding.
const UNIT_AXIS_TOLERANCE: f64 = 1e-9;

/// Distance from 0 or ±1 within which [`snap`] rounds a rotation entry: a few thousand ulps
/// of 1, far below any rotation a description means, far above the rounding of
/// `sin(π/2)`-style evaluations.
const SNAP_TOLERANCE: f64 = 1e-12;

/// The default gravity, `(0, 0, −9.81)` m/s² in the base frame.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

impl Model {
    /// Number of (one-DoF) joints n, not counting a free-flying base.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Length of the configuration `q`: n, or n + 7 with a free-flying base.
    pub fn nq(&self) -> usize {
        match self.root {
            Root::Fixed => self.dof(),
            Root::FreeFlyer { .. } => self.dof() + FREE_FLYER_NQ,
        }
    }

    /// Length of the velocity `v` (and of `q̈`, `τ`): n, or n + 6 with a free-flying base.
    pub fn nv(&self) -> usize {
        match self.root {
            Root::Fixed => self.dof(),
            Root::FreeFlyer { .. } => self.dof() + FREE_FLYER_NV,
        }
    }

    /// Whether the base is free-flying.
    pub fn is_floating(&self) -> bool {
        matches!(self.root, Root::FreeFlyer { .. })
    }

    /// The parent array `λ(i)`.
    pub fn parents(&self) -> impl Iterator<Item = Option<usize>> + '_ {
        self.joints.iter().map(|j| j.parent)
    }

    /// Index of the frame with this name.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// The indices of the frames `names`; fails naming the first that is not a frame of the
    /// model.
    pub fn frame_indices<const F: usize>(&self, names: [&str; F]) -> Result<[usize; F], Error> {
        let mut frames = [0; F];
        for (k, name) in names.iter().enumerate() {
            frames[k] = self.frame_index(name).ok_or_else(|| {
                Error::new(
                    ErrorKind::Model,
                    alloc::format!("model `{}` has no frame `{name}`", self.name),
                )
            })?;
        }
        Ok(frames)
    }

    /// The default tip: follow the kinematic chain from the base while each body has exactly
    /// one moving child; of the frames fixed to the body where it ends (a leaf, or where the
    /// tree branches, as at a gripper's fingers), take the one farthest from the body origin
    /// (a flange or tool frame), else the body's own frame. The base frame for a model without
    /// joints.
    pub fn default_tip(&self) -> usize {
        // Each body's count of moving children and its first (slot 0: the base, i + 1: body
        // i), counted once: linear in the joints, where a search per body is quadratic.
        let mut children = alloc::vec![(0_usize, 0_usize); self.joints.len() + 1];
        for (i, j) in self.joints.iter().enumerate() {
            let slot = &mut children[j.parent.map_or(0, |p| p + 1)];
            if slot.0 == 0 {
                slot.1 = i;
            }
            slot.0 += 1;
        }
        let mut body = None;
        while let (1, i) = children[body.map_or(0, |b| b + 1)] {
            body = Some(i);
        }
        let own = match body {
            Some(b) => self.joints[b].body.as_str(),
            None => self.base.as_str(),
        };
        let mut best = self
            .frames
            .iter()
            .position(|f| f.body == body && f.name == own)
            .unwrap_or(0);
        let mut best_d = 0.0;
        for (k, f) in self.frames.iter().enumerate() {
            let d = f.placement.trans.dot(f.placement.trans);
            if f.body == body && d > best_d {
                best_d = d;
                best = k;
            }
        }
        best
    }

    /// Checks the invariants the algorithms rely on: parents numbered before children, unit
    /// axes, finite non-negative masses, physically valid inertias and frames on existing
    /// bodies.
    pub fn validate(&self) -> Result<(), Error> {
        for (i, j) in self.joints.iter().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return Err(Error::new(
                        ErrorKind::Model,
                        alloc::format!(
                            "joint `{}`: parent index {p} is not before its own index {i}",
                            j.name
                        ),
                    ));
                }
            }
            let n = j.axis[0] * j.axis[0] + j.axis[1] * j.axis[1] + j.axis[2] * j.axis[2];
            if n.is_nan() || (n - 1.0).abs() >= UNIT_AXIS_TOLERANCE {
                return Err(Error::new(
                    ErrorKind::Model,
                    alloc::format!("joint `{}`: axis {:?} is not a unit vector", j.name, j.axis),
                ));
            }
            let a = j.actuator;
            let nonneg = [a.armature, a.viscous, a.coulomb];
            if nonneg.iter().any(|x| !(x.is_finite() && *x >= 0.0)) || !a.offset.is_finite() {
                return Err(Error::new(
                    ErrorKind::Model,
                    alloc::format!(
                        "joint `{}`: actuator {a:?} must have finite, non-negative armature, \
                         viscous and Coulomb coefficients and a finite offset",
                        j.name
                    ),
                ));
            }
            let m = j.inertia.mass;
            if !(m.is_finite() && m >= 0.0) {
                return Err(Error::new(
                    ErrorKind::Model,
                    alloc::format!("joint `{}`: body `{}` has invalid mass {m}", j.name, j.body),
                ));
            }
        }
        if let Root::FreeFlyer { inertia } = &self.root {
            let m = inertia.mass;
            if !(m.is_finite() && m >= 0.0) {
                return Err(Error::new(
                    ErrorKind::Model,
                    alloc::format!("free-flying base `{}` has invalid mass {m}", self.base),
                ));
            }
        }
        for f in &self.frames {
            if let Some(b) = f.body {
                if b >= self.joints.len() {
                    return Err(Error::new(
                        ErrorKind::Model,
                        alloc::format!(
                            "frame `{}` is attached to body index {b}, which does not exist",
                            f.name
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The rotation matrix of a rotation by `angle` about the unit `axis`, as the linear
/// combination `R = (a aᵀ) + cos θ (I − a aᵀ) + sin θ [a]×` whose constant coefficients fold
/// away for axis-aligned joints (an axis along z gives the familiar four-entry rotation).
#[inline(always)]
pub fn axis_rotation<T: Real>(axis: [f64; 3], s: T, c: T) -> Mat3<T> {
    let mut m = [[T::zero(); 3]; 3];
    // [a]× in row-major order.
    let skew = [
        [0.0, -axis[2], axis[1]],
        [axis[2], 0.0, -axis[0]],
        [-axis[1], axis[0], 0.0],
    ];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            let aa = axis[i] * axis[j];
            let id = if i == j { 1.0 } else { 0.0 };
            *e = T::from_f64(aa) + c * T::from_f64(id - aa) + s * T::from_f64(skew[i][j]);
        }
    }
    Mat3(m)
}

impl Joint {
    /// The joint transform `X_J(q)`: the body frame's placement in the joint frame.
    #[inline(always)]
    pub fn joint_pose<T: Real>(&self, q: T) -> Pose<T> {
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = q.sin_cos();
                Pose {
                    rot: axis_rotation(self.axis, s, c),
                    trans: Vec3::zero(),
                }
            }
            JointKind::Prismatic => Pose {
                rot: Mat3::identity(),
                trans: Vec3::from_f64(self.axis).scale(q),
            },
        }
    }

    /// The body's placement in its parent body frame, `placement ∘ X_J(q)`.
    #[inline(always)]
    pub fn body_pose<T: Real>(&self, q: T) -> Pose<T> {
        Pose::from_f64(&self.placement).compose(&self.joint_pose(q))
    }

    /// The motion subspace `S` in body coordinates: `(axis, 0)` for a revolute joint and
    /// `(0, axis)` for a prismatic one.
    #[inline(always)]
    pub fn motion_subspace<T: Real>(&self) -> crate::spatial::Motion<T> {
        let a = Vec3::from_f64(self.axis);
        match self.kind {
            JointKind::Revolute => crate::spatial::Motion {
                ang: a,
                lin: Vec3::zero(),
            },
            JointKind::Prismatic => crate::spatial::Motion {
                ang: Vec3::zero(),
                lin: a,
            },
        }
    }
}

/// Builds the rotation matrix of URDF roll-pitch-yaw angles, `R = Rz(yaw) Ry(pitch) Rx(roll)`,
/// snapping entries within 1e-12 of 0 or ±1 to the exact value so that quarter-turn rotations
/// carry no rounding noise into the model.
pub fn rpy_matrix(rpy: [f64; 3]) -> Mat3<f64> {
    let (sr, cr) = libm::sincos(rpy[0]);
    let (sp, cp) = libm::sincos(rpy[1]);
    let (sy, cy) = libm::sincos(rpy[2]);
    let m = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ];
    Mat3(m.map(|r| r.map(snap)))
}

/// Rounds a rotation entry within 1e-12 of 0, 1 or −1 to that exact value.
pub fn snap(x: f64) -> f64 {
    for t in [0.0, 1.0, -1.0] {
        if (x - t).abs() < SNAP_TOLERANCE {
            return t;
        }
    }
    x
}

/// The inertia of a body from URDF-style data: mass, centre of mass and the rotational inertia
/// about the centre of mass given in a frame rotated by `com_rot` relative to the body frame
/// (`I_body = R I Rᵀ`).
pub fn body_inertia(mass: f64, com: [f64; 3], com_rot: Mat3<f64>, i_com: [f64; 6]) -> Inertia<f64> {
    let i = Sym3(i_com).rotate(com_rot);
    Inertia::from_com(mass, Vec3(com), i)
}
