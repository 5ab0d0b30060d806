//! Contacts of listed frames of a robot with a plane (the ground, a slope, a table): the
//! [`Contacts`] of a simulator, under one of two [`ContactModel`]s.

use super::{CompliantWall, Environment};
use crate::constraints::RigidConstraintModel;
use crate::constraints::{ConstraintSet, ContactType, Delassus, ReferenceFrame};
use crate::nalgebra::{Matrix3, SMatrix, SVector, Unit, Vector2, Vector3, Vector6};
use crate::{Error, ErrorKind, FramesDynamicsTerms};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// The default contact natural frequency of [`CompliantContact::for_mass`] (Hz): the whole
/// mass on one contact oscillates at 20 Hz, a static penetration of `g / ω²` ≈ 0.6 mm (stiff
/// enough for a robot to stand on its feet, soft enough that a 1 ms step resolves the
/// oscillation, `ω h` ≈ 0.13).
pub const CONTACT_FREQUENCY: f64 = 20.0;
/// The default damping ratio of [`CompliantContact::for_mass`]: critically damped for the
/// whole mass on one contact, so a drop does not bounce.
pub const CONTACT_DAMPING_RATIO: f64 = 1.0;
/// The default friction coefficient of both models (rubber feet on a hard floor).
pub const DEFAULT_FRICTION: f64 = 0.8;
/// The default regularisation velocity `v_s` of the compliant friction (m/s): below it the
/// friction is viscous, `μ f_n / v_s` per m/s, so a contact loaded inside the cone
/// (`‖f_t‖ = r μ f_n`, `r < 1`) creeps at `r v_s`, at most 1 cm/s. Smaller values make the
/// viscous branch stiffer still and a light foot chatter between the viscous and the Coulomb
/// regime (Solo12 at `v_s` = 1–3 mm/s with a 1 ms step); [`RigidContact`] sticks exactly.
pub const SLIP_VELOCITY: f64 = 1e-2;
/// Baumgarte's `β` of the rigid model: the fraction of a penetration removed per step (a
/// fifth: a drift corrected within a few steps without an impulse that throws the body off).
pub const RIGID_STABILISATION: f64 = 0.2;
/// The default iterations of the rigid model's projected Gauss–Seidel.
pub const RIGID_ITERATIONS: usize = 100;
/// The default tolerance of the projected Gauss–Seidel: it stops when no impulse changed by
/// more than this fraction of the largest one (or 1e-12 N·s) in a sweep.
pub const RIGID_TOLERANCE: f64 = 1e-10;
/// The most contact points of one [`Contacts`]: the compliant step keeps the released ones
/// in a 64-bit mask.
pub const MAX_CONTACTS: usize = 64;
/// Impulses below this (N·s) count as zero in the stopping rule.
const IMPULSE_FLOOR: f64 = 1e-12;

fn sim_error(msg: String) -> Error {
    Error::new(ErrorKind::Sim, msg)
}

/// A plane: the points `p` with `(p − point)·n = 0`, the outward normal `n` pointing to free
/// space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point of the plane (m, world).
    pub point: Vector3<f64>,
    /// The outward unit normal.
    pub normal: Unit<Vector3<f64>>,
}

impl Plane {
    /// The plane through `point` with outward `normal` (non-zero, normalised here); fails for
    /// a zero or non-finite value.
    ///
    /// ```
    /// use dynctl_runtime::nalgebra::Vector3;
    /// use dynctl_runtime::sim::Plane;
    /// let ground = Plane::ground();
    /// assert_eq!(ground.gap(&Vector3::new(1.0, 2.0, 0.3)), 0.3);
    /// assert!(Plane::new(Vector3::zeros(), Vector3::zeros()).is_err());
    /// ```
    pub fn new(point: Vector3<f64>, normal: Vector3<f64>) -> Result<Self, Error> {
        let finite = point.iter().chain(normal.iter()).all(|x| x.is_finite());
        match Unit::try_new(normal, f64::MIN_POSITIVE) {
            Some(normal) if finite => Ok(Plane { point, normal }),
            _ => Err(sim_error(format!(
                "plane through {point:?} with normal {normal:?}: needs finite values and a \
                 non-zero normal"
            ))),
        }
    }

    /// The ground: `z = 0`, normal `+z`.
    pub fn ground() -> Self {
        Plane {
            point: Vector3::zeros(),
            normal: Vector3::z_axis(),
        }
    }

    /// The signed distance `φ = (p − point)·n` of `p` from the plane (m; negative inside).
    pub fn gap(&self, p: &Vector3<f64>) -> f64 {
        (p - self.point).dot(&self.normal)
    }

    /// The contact axes `[t₁ t₂ n]` (columns): two tangents and the normal, right-handed
    /// (`t₁ = x`, `t₂ = y` for the ground).
    pub fn axes(&self) -> Matrix3<f64> {
        let n = self.normal.into_inner();
        let helper = if n.y.abs() < 0.9 {
            Vector3::y()
        } else {
            Vector3::x()
        };
        let t1 = helper.cross(&n).normalize();
        Matrix3::from_columns(&[t1, n.cross(&t1), n])
    }
}

/// Fails unless `mu` is a finite friction coefficient ≥ 0.
fn check_friction(mu: f64) -> Result<(), Error> {
    if mu.is_finite() && mu >= 0.0 {
        Ok(())
    } else {
        Err(sim_error(format!(
            "contact friction coefficient μ must be finite and non-negative, got {mu}"
        )))
    }
}

/// The compliant contact model: a [`CompliantWall`] for the normal force (stiffness `k`,
/// damping `c`) and regularised Coulomb friction (coefficient `μ`, regularisation velocity
/// `v_s`); see [`ContactModel`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompliantContact {
    /// The plane and its normal spring–damper.
    pub wall: CompliantWall,
    /// The friction coefficient `μ`.
    pub friction: f64,
    /// The regularisation velocity `v_s` (m/s).
    pub slip_velocity: f64,
}

impl CompliantContact {
    /// The model of `wall` with friction `mu` (≥ 0) regularised at `slip_velocity` (> 0),
    /// both finite; else an error.
    pub fn new(wall: CompliantWall, mu: f64, slip_velocity: f64) -> Result<Self, Error> {
        check_friction(mu)?;
        if !(slip_velocity.is_finite() && slip_velocity > 0.0) {
            return Err(sim_error(format!(
                "compliant contact: the regularisation velocity must be finite and positive, \
                 got {slip_velocity} m/s"
            )));
        }
        Ok(CompliantContact {
            wall,
            friction: mu,
            slip_velocity,
        })
    }

    /// The defaults for a robot of total mass `mass` (kg, > 0) on `plane`: `k = m ω²` with
    /// `ω = 2π` [`CONTACT_FREQUENCY`], `c = 2 ζ m ω` with `ζ` [`CONTACT_DAMPING_RATIO`] (the
    /// whole mass on one contact is a critically damped 20 Hz oscillator; on `n` contacts the
    /// static penetration is `m g / (n k)`), `μ` [`DEFAULT_FRICTION`], `v_s`
    /// [`SLIP_VELOCITY`].
    ///
    /// ```
    /// use dynctl_runtime::sim::{CompliantContact, Plane};
    /// let soft = CompliantContact::for_mass(Plane::ground(), 2.0)?;
    /// let omega = 2.0 * std::f64::consts::PI * 20.0;
    /// assert!((soft.wall.stiffness - 2.0 * omega * omega).abs() < 1e-9);
    /// assert!(CompliantContact::for_mass(Plane::ground(), -1.0).is_err());
    /// # Ok::<(), dynctl_runtime::Error>(())
    /// ```
    pub fn for_mass(plane: Plane, mass: f64) -> Result<Self, Error> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(sim_error(format!(
                "compliant contact: the robot's mass must be finite and positive, got {mass} kg"
            )));
        }
        let omega = 2.0 * core::f64::consts::PI * CONTACT_FREQUENCY;
        let (k, c) = (
            mass * omega * omega,
            2.0 * CONTACT_DAMPING_RATIO * mass * omega,
        );
        let wall = CompliantWall::new(plane.point, plane.normal.into_inner(), k, c)?;
        Self::new(wall, DEFAULT_FRICTION, SLIP_VELOCITY)
    }

    /// The same model with friction `mu` (finite, ≥ 0; else an error).
    pub fn with_friction(mut self, mu: f64) -> Result<Self, Error> {
        check_friction(mu)?;
        self.friction = mu;
        Ok(self)
    }

    /// The static penetration of a weight `m g` (N) shared by `n` contacts: `m g / (n k)`.
    pub fn static_penetration(&self, weight: f64, contacts: usize) -> f64 {
        weight / (contacts as f64 * self.wall.stiffness)
    }

    /// The plane of the wall.
    pub fn plane(&self) -> Plane {
        Plane {
            point: self.wall.point,
            normal: self.wall.normal,
        }
    }
}

/// The rigid contact model: a plane, the friction coefficient `μ` and the projected
/// Gauss–Seidel's iterations and tolerance; see [`ContactModel`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidContact {
    /// The plane.
    pub plane: Plane,
    /// The friction coefficient `μ`.
    pub friction: f64,
    /// The largest number of Gauss–Seidel sweeps per step.
    pub iterations: usize,
    /// The sweeps stop when no impulse changed by more than this fraction of the largest.
    pub tolerance: f64,
}

impl RigidContact {
    /// Rigid contact with `plane`, friction `mu` (finite, ≥ 0), [`RIGID_ITERATIONS`] and
    /// [`RIGID_TOLERANCE`].
    pub fn new(plane: Plane, mu: f64) -> Result<Self, Error> {
        check_friction(mu)?;
        Ok(RigidContact {
            plane,
            friction: mu,
            iterations: RIGID_ITERATIONS,
            tolerance: RIGID_TOLERANCE,
        })
    }

    /// The same model with `iterations` (≥ 1) sweeps at most and the stopping `tolerance`
    /// (finite, > 0).
    pub fn with_solver(mut self, iterations: usize, tolerance: f64) -> Result<Self, Error> {
        if iterations == 0 || !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(sim_error(format!(
                "rigid contact: needs at least one iteration and a finite positive tolerance, \
                 got {iterations} and {tolerance}"
            )));
        }
        (self.iterations, self.tolerance) = (iterations, tolerance);
        Ok(self)
    }
}

/// How the contacts are resolved: one of two models.
///
/// - [`CompliantContact`]: a [`CompliantWall`] on each contact point (the linear
///   spring–damper `f_n = max(0, k δ + c δ̇)`, unilateral) with regularised Coulomb friction
///   `f_t = −μ f_n v_t / max(‖v_t‖, v_s)`: viscous below the regularisation velocity `v_s`,
///   Coulomb above it. The contact force enters the dynamics as `Jcᵀ f`, integrated linearly
///   implicitly in it ([`Contacts::velocity_step`]): an explicit integrator would need a step
///   below `2 m_foot / c`, a fraction of a millisecond for a light foot.
/// - [`RigidContact`]: Moreau–Jean velocity-level time stepping (the scheme of Stewart and
///   Trinkle's and Anitescu's time-stepping methods, with the Coulomb cone itself rather
///   than its polyhedral or convexified form): over one step `h`,
///   `M (v⁺ − v) = h (τ − n) + Jcᵀ Λ`, per contact the normal impulse `Λ_n ≥ 0`
///   complementary to the normal velocity `u_n⁺ ≥ b_n`, the tangential impulse in the disc
///   `‖Λ_t‖ ≤ μ Λ_n` opposing the slip, then `q⁺ = q ⊕ h v⁺`. `b_n = −φ/h` for a gap `φ > 0`
///   (the point may reach the plane within the step, not cross it: a touchdown is a plastic
///   impulse) and `b_n = β |φ|/h` for a penetration (Baumgarte's stabilisation, `β`
///   [`RIGID_STABILISATION`]). The impulses are solved by projected Gauss–Seidel on the
///   Delassus matrix `Jc M⁻¹ Jcᵀ` of [`constraints`](crate::constraints) (contact by contact:
///   the normal impulse projected on `Λ_n ≥ 0`, the tangential one stepped by its 2×2
///   block's largest eigenvalue and projected on the disc, so a sliding contact's impulse
///   opposes its slip), until no impulse changes by more than the tolerance.
///
/// Every contact is a 3D point constraint ([`ContactType::Contact3D`]) of its frame's origin
/// with the world, its kinematics those of [`ConstraintSet::kinematics`]; `K` is three times
/// the number of contacts. Neither model allocates after [`Contacts::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactModel {
    /// Spring–damper normal force and regularised friction.
    Compliant(CompliantContact),
    /// Unilateral impulses in the Coulomb cone, time-stepping.
    Rigid(RigidContact),
}

impl ContactModel {
    /// The plane the contacts meet.
    pub fn plane(&self) -> Plane {
        match self {
            ContactModel::Compliant(c) => c.plane(),
            ContactModel::Rigid(r) => r.plane,
        }
    }
}

/// What one contact does at one instant (a step's start for the compliant model; over the
/// step for the rigid one).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactReport {
    /// The normal force on the robot (N, ≥ 0: the plane pushes, never pulls).
    pub normal_force: f64,
    /// The tangential (friction) force on the robot (N, world axes, in the plane).
    pub tangential_force: Vector3<f64>,
    /// The penetration `max(0, −φ)` of the contact point into the plane (m).
    pub penetration: f64,
    /// The contact point's tangential velocity (m/s, world axes; for the rigid model the
    /// velocity after the step).
    pub slip_velocity: Vector3<f64>,
}

impl ContactReport {
    /// `‖f_t‖ / f_n` (0 without normal force): ≤ μ inside the friction cone.
    pub fn friction_ratio(&self) -> f64 {
        if self.normal_force > 0.0 {
            self.tangential_force.norm() / self.normal_force
        } else {
            0.0
        }
    }
}

/// The contact points of a robot with `F` listed frames: `K / 3` of its frames (by name), each
/// touching the plane of a [`ContactModel`] at its origin.
#[derive(Clone, Debug, PartialEq)]
pub struct Contacts<const F: usize, const K: usize> {
    model: ContactModel,
    frames: Vec<usize>,
    names: Vec<String>,
    set: ConstraintSet<F, K>,
}

impl<const F: usize, const K: usize> Contacts<F, K> {
    /// The frames called `contact_frames` among the robot's `frame_names` (its
    /// `frame_names()`) in contact under `model`; fails for an unknown name (naming it and the
    /// frames there are), a frame listed twice, no frame or more than [`MAX_CONTACTS`], or
    /// `K` not three times the number of frames.
    ///
    /// ```
    /// use dynctl_runtime::sim::{CompliantContact, ContactModel, Contacts, Plane};
    /// let model = ContactModel::Compliant(CompliantContact::for_mass(Plane::ground(), 2.5)?);
    /// let frames = ["FL_FOOT", "FR_FOOT"];
    /// let feet = Contacts::<2, 6>::new(frames, &["FL_FOOT", "FR_FOOT"], model)?;
    /// assert_eq!(feet.len(), 2);
    /// let e = Contacts::<2, 3>::new(frames, &["HL_FOOT"], model).unwrap_err();
    /// assert!(e.to_string().contains("`HL_FOOT`"));
    /// # Ok::<(), dynctl_runtime::Error>(())
    /// ```
    pub fn new(
        frame_names: [&str; F],
        contact_frames: &[&str],
        model: ContactModel,
    ) -> Result<Self, Error> {
        if contact_frames.is_empty() || contact_frames.len() > MAX_CONTACTS {
            return Err(sim_error(format!(
                "contacts: {} contact frames given, between 1 and {MAX_CONTACTS} are supported",
                contact_frames.len()
            )));
        }
        let mut frames = Vec::with_capacity(contact_frames.len());
        for name in contact_frames {
            let found = frame_names.iter().position(|n| n == name).ok_or_else(|| {
                sim_error(format!(
                    "no contact frame `{name}`: the model's frames are {frame_names:?}"
                ))
            })?;
            if frames.contains(&found) {
                return Err(sim_error(format!("contact frame `{name}` is listed twice")));
            }
            frames.push(found);
        }
        let points = frames.iter().map(|&k| {
            let frame = crate::FrameId::new(k).expect("an index of the frames");
            RigidConstraintModel::to_world(
                ContactType::Contact3D,
                frame,
                ReferenceFrame::LocalWorldAligned,
            )
        });
        let set = ConstraintSet::new(points).map_err(|_| {
            sim_error(format!(
                "{} contact frames have {} rows, the contacts were instantiated with K = {K}",
                contact_frames.len(),
                3 * contact_frames.len()
            ))
        })?;
        Ok(Contacts {
            model,
            frames,
            names: contact_frames.iter().map(|n| String::from(*n)).collect(),
            set,
        })
    }

    /// The number of contact points.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// The contact frames' names, in report order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The contact model.
    pub fn model(&self) -> &ContactModel {
        &self.model
    }

    /// The generalised force `Jcᵀ f` of the compliant contacts at the state `(q, v)` of
    /// `terms`; each contact's report written to `reports[i]` when there is one. Zero for the
    /// rigid model (its impulses are not a force of the state).
    pub fn compliant_effort<const NV: usize>(
        &self,
        terms: &FramesDynamicsTerms<f64, NV, F>,
        v: &SVector<f64, NV>,
        reports: &mut [ContactReport],
    ) -> SVector<f64, NV> {
        match &self.model {
            ContactModel::Compliant(c) => self.compliant(c, terms, v, (None, 0), reports).0,
            ContactModel::Rigid(_) => SVector::zeros(),
        }
    }

    /// The compliant forces at the state of `terms`: `Jcᵀ f` and, for a step `h`, the
    /// linearly implicit terms of [`velocity_step`](Self::velocity_step): `Jcᵀ f̃` with the
    /// spring's explicit change `f̃ = f − h k u_n n` and `Jcᵀ G Jc` with the contacts' velocity
    /// gains `G = (c + h k) n nᵀ + ∂f_t/∂u_t` (zero for a contact without normal force).
    /// Contacts in the bit mask `released` (see [`velocity_step`](Self::velocity_step)) exert
    /// nothing.
    fn compliant<const NV: usize>(
        &self,
        c: &CompliantContact,
        terms: &FramesDynamicsTerms<f64, NV, F>,
        v: &SVector<f64, NV>,
        (h, released): (Option<f64>, u64),
        reports: &mut [ContactReport],
    ) -> (SVector<f64, NV>, SMatrix<f64, NV, NV>, SMatrix<f64, K, NV>) {
        let kin = self.set.kinematics(terms, v);
        let n = c.wall.normal.into_inner();
        let mut f = SVector::<f64, K>::zeros();
        let mut gain = SMatrix::<f64, NV, NV>::zeros();
        for (i, &frame) in self.frames.iter().enumerate() {
            let pose = &terms.poses[frame];
            let u = kin.velocity.fixed_rows::<3>(3 * i).into_owned();
            let twist = Vector6::new(u.x, u.y, u.z, 0.0, 0.0, 0.0);
            let normal_force = if released & (1 << i) == 0 {
                c.wall.wrench(0.0, pose, &twist).fixed_rows::<3>(0).dot(&n)
            } else {
                0.0
            };
            let slip = u - n * u.dot(&n);
            let speed = slip.norm();
            let viscous = c.friction * normal_force / speed.max(c.slip_velocity);
            let tangential = -slip * viscous;
            if let Some(r) = reports.get_mut(i) {
                *r = ContactReport {
                    normal_force,
                    tangential_force: tangential,
                    penetration: c.wall.penetration(&pose.translation.vector).max(0.0),
                    slip_velocity: slip,
                };
            }
            let mut force = n * normal_force + tangential;
            if let (Some(h), true) = (h, normal_force > 0.0) {
                let k = c.wall.stiffness;
                force -= n * (h * k * u.dot(&n));
                let plane = Matrix3::identity() - n * n.transpose();
                // ∂f_t/∂u_t: viscous below v_s; above, only across the slip direction.
                let across = if speed > c.slip_velocity {
                    let d = slip / speed;
                    plane - d * d.transpose()
                } else {
                    plane
                };
                let g = n * n.transpose() * (c.wall.damping + h * k) + across * viscous;
                let j = kin.jacobian.fixed_rows::<3>(3 * i);
                gain += j.transpose() * g * j;
            }
            f.fixed_rows_mut::<3>(3 * i).copy_from(&force);
        }
        (kin.jacobian.transpose() * f, gain, kin.jacobian)
    }

    /// The contacts (a bit mask) outside `released` whose linearly implicit normal force over
    /// the step to `v⁺`, the wall's force at the step's end `k (δ − h u_n⁺) − c u_n⁺`, would
    /// pull although they push at its start.
    fn pulling<const NV: usize>(
        &self,
        c: &CompliantContact,
        terms: &FramesDynamicsTerms<f64, NV, F>,
        (jc, v, after): (&SMatrix<f64, K, NV>, &SVector<f64, NV>, &SVector<f64, NV>),
        h: f64,
        released: u64,
    ) -> u64 {
        let n = c.wall.normal.into_inner();
        let (k, damping) = (c.wall.stiffness, c.wall.damping);
        let (u, u1) = (jc * v, jc * after);
        let mut pulling = 0;
        for (i, &frame) in self.frames.iter().enumerate() {
            let delta = c.wall.penetration(&terms.poses[frame].translation.vector);
            let normal = |u: &SVector<f64, K>| u.fixed_rows::<3>(3 * i).dot(&n);
            let pushes = delta > 0.0 && k * delta - damping * normal(&u) > 0.0;
            let end = k * (delta - h * normal(&u1)) - damping * normal(&u1);
            if released & (1 << i) == 0 && pushes && end < 0.0 {
                pulling |= 1 << i;
            }
        }
        pulling
    }

    /// The compliant model's step of [`velocity_step`](Self::velocity_step): the linearly
    /// implicit solve, repeated with the contacts whose force over the step would pull
    /// released (they exert nothing this step) until none pulls: at most one solve more than
    /// there are contacts.
    fn compliant_step<const NV: usize>(
        &self,
        c: &CompliantContact,
        terms: &FramesDynamicsTerms<f64, NV, F>,
        (v, tau): (&SVector<f64, NV>, &SVector<f64, NV>),
        h: f64,
        reports: &mut [ContactReport],
    ) -> Result<SVector<f64, NV>, Error> {
        let mut released = 0;
        loop {
            let (force, gain, jc) = self.compliant(c, terms, v, (Some(h), released), reports);
            let m = terms.mass_matrix + gain * h;
            let dv = m
                .cholesky()
                .map(|chol| chol.solve(&((tau + force - terms.nonlinear_effects) * h)));
            let after = finite_velocity(v + dv.unwrap_or(SVector::repeat(f64::NAN)))?;
            let pulling = self.pulling(c, terms, (&jc, v, &after), h, released);
            if pulling == 0 {
                return Ok(after);
            }
            released |= pulling;
        }
    }

    /// One step's velocity `v⁺` after `h` seconds from the state of `terms` (at velocity `v`)
    /// under the efforts `tau`; each contact's report written to `reports[i]` when there is
    /// one (the compliant model's at the step's start; the rigid model's impulse over `h` as a
    /// mean force, its slip after the step). The rigid model is the time stepping of the
    /// [`ContactModel`]. The compliant model is linearly implicit in the contact forces (its
    /// damping, the spring's change over the step and the viscous friction are stiff for a
    /// light foot): `(M + h Jcᵀ G Jc) (v⁺ − v) = h (τ − n + Jcᵀ f̃)` with the terms of
    /// [`compliant_effort`](Self::compliant_effort)'s force linearised in `v⁺`, stable for any
    /// damping; a contact whose force over the step would pull (separating faster than the
    /// spring extends) is released for the step and the solve repeated, so the plane never
    /// pulls; the caller then moves `q` by `h v⁺` (semi-implicit Euler). Allocation-free.
    /// Fails if `M` is not positive definite or the result is not finite.
    pub fn velocity_step<const NV: usize>(
        &self,
        terms: &FramesDynamicsTerms<f64, NV, F>,
        v: &SVector<f64, NV>,
        tau: &SVector<f64, NV>,
        h: f64,
        reports: &mut [ContactReport],
    ) -> Result<SVector<f64, NV>, Error> {
        let rigid = match &self.model {
            ContactModel::Rigid(r) => *r,
            ContactModel::Compliant(c) => {
                return self.compliant_step(c, terms, (v, tau), h, reports)
            }
        };
        let kin = self.set.kinematics(terms, v);
        let axes = rigid.plane.axes();
        // The rows in each contact's axes (t₁, t₂, n): Jc ← blockdiag(Rᵀ) Jc.
        let mut jc = kin.jacobian;
        for i in 0..self.len() {
            let rows = axes.transpose() * kin.jacobian.fixed_rows::<3>(3 * i);
            jc.fixed_rows_mut::<3>(3 * i).copy_from(&rows);
        }
        let delassus = Delassus::new(&terms.mass_matrix, &jc)?;
        let free = v + delassus.mass.solve(&(tau - terms.nonlinear_effects)) * h;
        let mut target = SVector::<f64, K>::zeros();
        for (i, &frame) in self.frames.iter().enumerate() {
            let gap = rigid.plane.gap(&terms.poses[frame].translation.vector);
            target[3 * i + 2] = if gap >= 0.0 {
                -gap / h
            } else {
                -RIGID_STABILISATION * gap / h
            };
        }
        let impulse = gauss_seidel(&delassus.matrix, &(jc * free), &target, &rigid);
        let after = finite_velocity(free + delassus.minv_jt * impulse)?;
        let u = jc * after;
        for (i, &frame) in self.frames.iter().enumerate() {
            if let Some(r) = reports.get_mut(i) {
                let gap = rigid.plane.gap(&terms.poses[frame].translation.vector);
                let (t1, t2) = (axes.column(0), axes.column(1));
                *r = ContactReport {
                    normal_force: impulse[3 * i + 2] / h,
                    tangential_force: (t1 * impulse[3 * i] + t2 * impulse[3 * i + 1]) / h,
                    penetration: (-gap).max(0.0),
                    slip_velocity: t1 * u[3 * i] + t2 * u[3 * i + 1],
                };
            }
        }
        Ok(after)
    }
}

fn finite_velocity<const NV: usize>(v: SVector<f64, NV>) -> Result<SVector<f64, NV>, Error> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(sim_error(String::from(
            "contact step: the velocity is not finite (a non-finite state or effort, or a mass \
             matrix that is not positive definite)",
        )))
    }
}

/// The impulses `Λ` (per contact `[Λ_t₁, Λ_t₂, Λ_n]`) of the rigid step: projected
/// Gauss–Seidel on `u = u_free + D Λ` with `Λ_n ≥ 0` complementary to `u_n ≥ b_n` and
/// `‖Λ_t‖ ≤ μ Λ_n` opposing `u_t` (see [`ContactModel`]).
fn gauss_seidel<const K: usize>(
    d: &SMatrix<f64, K, K>,
    free: &SVector<f64, K>,
    target: &SVector<f64, K>,
    rigid: &RigidContact,
) -> SVector<f64, K> {
    let mut lambda = SVector::<f64, K>::zeros();
    let mut u = *free;
    for _ in 0..rigid.iterations {
        let mut change: f64 = 0.0;
        for i in (0..K).step_by(3) {
            let old = lambda.fixed_rows::<3>(i).into_owned();
            let (n, t) = (i + 2, i);
            let dnn = d[(n, n)].max(f64::MIN_POSITIVE);
            let ln = (old.z - (u[n] - target[n]) / dnn).max(0.0);
            let mut lt = Vector2::zeros();
            if rigid.friction > 0.0 && ln > 0.0 {
                // The tangential velocity with the new normal impulse, then an isotropic step
                // (the 2×2 block's largest eigenvalue) so that a projected impulse opposes the
                // slip: Coulomb's maximal dissipation.
                let (a, b, c) = (d[(t, t)], d[(t, t + 1)], d[(t + 1, t + 1)]);
                let ut = Vector2::new(
                    u[t] + d[(t, n)] * (ln - old.z),
                    u[t + 1] + d[(t + 1, n)] * (ln - old.z),
                );
                let step = 0.5 * (a + c) + libm::sqrt(0.25 * (a - c) * (a - c) + b * b);
                let guess = Vector2::new(old.x, old.y) - ut / step.max(f64::MIN_POSITIVE);
                let radius = rigid.friction * ln;
                lt = if guess.norm() > radius {
                    guess * (radius / guess.norm())
                } else {
                    guess
                };
            }
            let new = Vector3::new(lt.x, lt.y, ln);
            let delta = new - old;
            if delta.amax() > 0.0 {
                u += d.fixed_columns::<3>(i) * delta;
                lambda.fixed_rows_mut::<3>(i).copy_from(&new);
            }
            change = change.max(delta.amax());
        }
        if change <= rigid.tolerance * lambda.amax() || change <= IMPULSE_FLOOR {
            break;
        }
    }
    lambda
}
