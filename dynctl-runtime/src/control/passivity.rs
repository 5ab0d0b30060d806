//! Passivity-based joint laws: Paden–Panja and Slotine–Li without adaptation, each with its
//! storage function.

use super::{Controller, JointReference};
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind, RobotModel};

/// Checks that every entry of `v` is finite and > 0, naming the law's gain `what` otherwise.
pub(crate) fn check_positive<const D: usize>(v: &SVector<f64, D>, what: &str) -> Result<(), Error> {
    match v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
        None => Ok(()),
        Some(i) => Err(Error::new(
            ErrorKind::Control,
            alloc::format!("{what} of axis {i} must be finite and > 0, got {}", v[i]),
        )),
    }
}

/// The stiffness `K` and damping `D` of an impedance, per axis (joint or task direction);
/// both finite and positive (the storage functions need `K > 0`, the decay `D > 0`).
///
/// ```
/// use dynctl_runtime::control::ImpedanceGains;
/// use dynctl_runtime::nalgebra::Vector2;
/// let g = ImpedanceGains::new(Vector2::new(400.0, 100.0), Vector2::new(40.0, 20.0)).unwrap();
/// assert_eq!(g.stiffness[1], 100.0);
/// assert!(ImpedanceGains::new(Vector2::new(400.0, 0.0), Vector2::new(40.0, 20.0)).is_err());
/// assert!(ImpedanceGains::new(Vector2::new(400.0, 1.0), Vector2::new(f64::NAN, 20.0)).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpedanceGains<const D: usize> {
    /// Stiffness `K` (N/m, N·m/rad).
    pub stiffness: SVector<f64, D>,
    /// Damping `D` (N·s/m, N·m·s/rad).
    pub damping: SVector<f64, D>,
}

impl<const D: usize> ImpedanceGains<D> {
    /// The gains, each finite and > 0 (else an error naming the axis).
    pub fn new(stiffness: SVector<f64, D>, damping: SVector<f64, D>) -> Result<Self, Error> {
        check_positive(&stiffness, "impedance stiffness")?;
        check_positive(&damping, "impedance damping")?;
        Ok(ImpedanceGains { stiffness, damping })
    }

    /// The damping `D = 2ζ√(K m)` that gives a mass `m` (per axis, kg or kg·m²) on the
    /// stiffness `stiffness` the damping ratio `zeta` (all finite and > 0, else an error).
    pub fn damping_ratio(
        stiffness: SVector<f64, D>,
        mass: &SVector<f64, D>,
        zeta: f64,
    ) -> Result<Self, Error> {
        check_positive(mass, "impedance mass")?;
        check_positive(&SVector::<f64, 1>::new(zeta), "damping ratio")?;
        let damping =
            SVector::from_fn(|i, _| 2.0 * zeta * libm::sqrt((stiffness[i] * mass[i]).abs()));
        Self::new(stiffness, damping)
    }
}

/// Paden and Panja's passivity-based tracking law:
///
/// `τ = M(q) q̈_d + C(q, q̇) q̇_d + g(q) + K e + D ė`, `e = q_d − q`,
///
/// with the Christoffel `C` (`Ṁ − 2C` skew). The closed loop is
/// `M ë + (C + D) ė + K e = 0` (with an external torque `τ_ext` on the right: `−τ_ext`), so
/// the joints behave like a spring–damper `K`, `D` around the desired motion with the robot's
/// own inertia, and [`storage`](Self::storage) `V = ½ ėᵀ M ė + ½ eᵀ K e` has
/// `V̇ = ėᵀ(M ë + ½ Ṁ ė) + eᵀ K ė = −ėᵀ D ė ≤ 0` (the skew term drops out); by LaSalle (or
/// Matrosov for a moving `q_d`) `e, ė → 0`. At rest under a constant `τ_ext` the
/// displacement is `q − q_d = K⁻¹ τ_ext`: this is also [`JointImpedance`](super::JointImpedance)
/// without a force sensor.
///
/// ```
/// use dynctl_runtime::control::{ImpedanceGains, PadenPanja};
/// use dynctl_runtime::nalgebra::Vector2;
/// use dynctl_runtime::{model::examples, sim::Simulator, GenericModel, JointReference};
/// let robot = GenericModel::<2>::new(examples::planar_2r(), None).unwrap();
/// let gains = ImpedanceGains::new(Vector2::repeat(100.0), Vector2::repeat(20.0)).unwrap();
/// let mut law = PadenPanja::new(robot.clone(), gains);
/// let goal = JointReference::hold(Vector2::new(0.5, -0.3));
/// let rec = Simulator::new(robot, 1e-3).run(&mut law, |_| goal, &Vector2::zeros(), &Vector2::zeros(), 3.0).unwrap();
/// assert!(rec.final_error(0..2) < 1e-3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PadenPanja<R, const N: usize> {
    /// The controller's model (`M`, `C`, `g`).
    pub model: R,
    /// `K`, `D` per joint.
    pub gains: ImpedanceGains<N>,
}

impl<R, const N: usize> PadenPanja<R, N> {
    /// The law on `model` with `gains`.
    pub fn new(model: R, gains: ImpedanceGains<N>) -> Self {
        PadenPanja { model, gains }
    }
}

impl<R: RobotModel<N>, const N: usize> PadenPanja<R, N> {
    /// The storage function `V = ½ ėᵀ M(q) ė + ½ eᵀ K e` (J) at the state `(q, q̇)`.
    pub fn storage(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, r: &JointReference<N>) -> f64 {
        let (e, ed) = (r.pos - q, r.vel - qd);
        0.5 * (ed.dot(&(self.model.mass_matrix(q) * ed))
            + e.dot(&self.gains.stiffness.component_mul(&e)))
    }
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for PadenPanja<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let g = &self.gains;
        self.model.mass_matrix(q) * r.acc
            + self.model.coriolis_matrix(q, qd) * r.vel
            + self.model.gravity(q)
            + g.stiffness.component_mul(&(r.pos - q))
            + g.damping.component_mul(&(r.vel - qd))
    }
}

/// The gains of [`PassivityBased`]: `Λ` (1/s) and `K_D` (N·m·s/rad) per joint, each finite
/// and > 0 (`Λ > 0` makes `s → 0` imply `e → 0`; `K_D > 0` makes `V̇` negative).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassivityGains<const N: usize> {
    /// `Λ` (1/s): `s = ė + Λe`.
    pub lambda: SVector<f64, N>,
    /// `K_D` (N·m·s/rad): the damping on `s`.
    pub kd: SVector<f64, N>,
}

impl<const N: usize> PassivityGains<N> {
    /// The gains, each finite and > 0 (else an error naming the joint).
    ///
    /// ```
    /// use dynctl_runtime::control::PassivityGains;
    /// use dynctl_runtime::nalgebra::Vector2;
    /// assert!(PassivityGains::new(Vector2::repeat(5.0), Vector2::repeat(10.0)).is_ok());
    /// assert!(PassivityGains::new(Vector2::new(5.0, 0.0), Vector2::repeat(10.0)).is_err());
    /// assert!(PassivityGains::new(Vector2::repeat(5.0), Vector2::new(-1.0, 1.0)).is_err());
    /// ```
    pub fn new(lambda: SVector<f64, N>, kd: SVector<f64, N>) -> Result<Self, Error> {
        check_positive(&lambda, "passivity-based Λ")?;
        check_positive(&kd, "passivity-based K_D")?;
        Ok(PassivityGains { lambda, kd })
    }
}

/// Slotine and Li's passivity-based law with a known model (no adaptation):
///
/// `q̇_r = q̇_d + Λe`, `q̈_r = q̈_d + Λė`, `s = q̇_r − q̇ = ė + Λe`,
/// `τ = M(q) q̈_r + C(q, q̇) q̇_r + g(q) + K_D s`.
///
/// The closed loop is `M ṡ + (C + K_D) s = 0`; [`storage`](Self::storage)
/// `V = ½ sᵀ M s + eᵀ Λ K_D e` has `V̇ = −sᵀ K_D s + 2 eᵀ Λ K_D ė = −ėᵀ K_D ė − eᵀ Λ K_D Λ e ≤ 0`
/// (`Ṁ − 2C` skew; diagonal `Λ`, `K_D`), negative definite in `(e, ė)`: exponential tracking.
/// The adaptive version is [`SlotineLi`](super::SlotineLi).
#[derive(Clone, Debug, PartialEq)]
pub struct PassivityBased<R, const N: usize> {
    /// The controller's model (`M`, `C`, `g`).
    pub model: R,
    /// `Λ`, `K_D`.
    pub gains: PassivityGains<N>,
}

impl<R, const N: usize> PassivityBased<R, N> {
    /// The law on `model` with `gains`.
    pub fn new(model: R, gains: PassivityGains<N>) -> Self {
        PassivityBased { model, gains }
    }

    /// `(q̇_r, q̈_r, s)` for the state `(q, q̇)` and the reference `r`.
    fn sliding(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        let l = &self.gains.lambda;
        let qd_r = r.vel + l.component_mul(&(r.pos - q));
        (qd_r, r.acc + l.component_mul(&(r.vel - qd)), qd_r - qd)
    }
}

impl<R: RobotModel<N>, const N: usize> PassivityBased<R, N> {
    /// The storage function `V = ½ sᵀ M(q) s + eᵀ Λ K_D e` at the state `(q, q̇)`.
    pub fn storage(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, r: &JointReference<N>) -> f64 {
        let (_, _, s) = self.sliding(q, qd, r);
        let e = r.pos - q;
        let lk = self.gains.lambda.component_mul(&self.gains.kd);
        0.5 * s.dot(&(self.model.mass_matrix(q) * s)) + e.dot(&lk.component_mul(&e))
    }
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for PassivityBased<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let (qd_r, qdd_r, s) = self.sliding(q, qd, r);
        self.model.mass_matrix(q) * qdd_r
            + self.model.coriolis_matrix(q, qd) * qd_r
            + self.model.gravity(q)
            + self.gains.kd.component_mul(&s)
    }
}
