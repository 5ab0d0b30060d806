//! [`FloatingSimulator`]: the fixed-step simulation of a robot on a free-flying base, its
//! configuration moved on the free flyer's manifold, free or in contact with a plane
//! ([`Contacts`]).

use super::{integration_step, Chart, Integrator, STEP_ROUNDING};
use super::{ContactRecord, ContactReport, Contacts};
use crate::nalgebra::{SVector, Vector3};
use crate::{Error, ErrorKind, FloatingFramesModel, FloatingModel};
use alloc::vec::Vec;

/// The result of [`FloatingSimulator::run_with_contacts`]: the states and, for each, what the
/// contacts did over the step from it.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRun<const NQ: usize, const NV: usize> {
    /// One sample per step, the initial and the final state included.
    pub samples: Vec<FloatingSample<NQ, NV>>,
    /// The contact reports of each sample (the final one's as if a step followed).
    pub contacts: ContactRecord,
}

/// One sample of a [`FloatingSimulator::run`]: the time and the state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatingSample<const NQ: usize, const NV: usize> {
    /// Time (s).
    pub t: f64,
    /// Configuration: base position, unit quaternion `(x, y, z, w)`, joints.
    pub q: SVector<f64, NQ>,
    /// Velocity: base twist in the base frame, joints.
    pub v: SVector<f64, NV>,
}

/// A fixed-step simulation of the free-flying plant `P` ([`FloatingModel`]): `v̇ = FD(q, v, τ)`
/// integrated by [`Integrator`], the configuration advanced by
/// [`integrate`](FloatingModel::integrate) (`q ⊕ v dt`: the SE(3) exponential for the base, so
/// the quaternion stays unit), the RK4 stages combined in the tangent space. The effort
/// `τ[0..6]` is a wrench on the base (zero for a robot floating freely; gravity, as the plant's
/// model sets it, still acts).
///
/// ```
/// use dynctl_runtime::model::{body_inertia, rpy_matrix, Root};
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::sim::FloatingSimulator;
/// use dynctl_runtime::{FloatingModel, GenericFloatingModel};
///
/// // The planar arm on a free-flying base, in free fall.
/// let mut model = dynctl_runtime::model::examples::planar_2r();
/// let inertia = body_inertia(2.0, [0.0; 3], rpy_matrix([0.0; 3]), [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]);
/// model.root = Root::FreeFlyer { inertia };
/// let robot = GenericFloatingModel::<9, 8>::new(model)?;
/// let mut q0 = SVector::<f64, 9>::zeros();
/// q0[6] = 1.0;
/// let sim = FloatingSimulator::new(robot, 1e-3);
/// let run = sim.run(&q0, &SVector::zeros(), 1.0, |_, _, _| SVector::zeros())?;
/// // Everything falls together: the base drops g t² / 2 and nothing turns.
/// let end = run.last().expect("samples");
/// assert!((end.q[2] + 0.5 * 9.81).abs() < 1e-9 && (end.q[6] - 1.0).abs() < 1e-12);
/// # Ok::<(), dynctl_runtime::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct FloatingSimulator<P, const NQ: usize, const NV: usize> {
    /// The simulated robot.
    pub plant: P,
    /// Integration step `h` (s).
    pub dt: f64,
    /// The integration scheme.
    pub integrator: Integrator,
}

impl<P: FloatingModel<NQ, NV>, const NQ: usize, const NV: usize> FloatingSimulator<P, NQ, NV> {
    /// RK4 with step `dt`.
    pub fn new(plant: P, dt: f64) -> Self {
        FloatingSimulator {
            plant,
            dt,
            integrator: Integrator::Rk4,
        }
    }

    /// The same simulator with another integrator.
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// One step of length [`dt`](Self::dt) from `(q, v)` at time `t` under the effort
    /// `effort(t, q, v)`, evaluated at each stage of the integrator.
    pub fn step(
        &self,
        t: f64,
        q: &SVector<f64, NQ>,
        v: &SVector<f64, NV>,
        mut effort: impl FnMut(f64, &SVector<f64, NQ>, &SVector<f64, NV>) -> SVector<f64, NV>,
    ) -> (SVector<f64, NQ>, SVector<f64, NV>) {
        let plant = &self.plant;
        let a1 = plant.forward_dynamics(q, v, &effort(t, q, v));
        let stage = |t, q: &SVector<f64, NQ>, v: &SVector<f64, NV>| {
            plant.forward_dynamics(q, v, &effort(t, q, v))
        };
        let chart = Chart {
            plus: |q: &SVector<f64, NQ>, d: &SVector<f64, NV>| plant.integrate(q, d, 1.0),
            rate: dexp_inv::<NV>,
        };
        integration_step(self.integrator, (t, self.dt), (q, v), a1, stage, chart)
    }

    /// One step of length [`dt`](Self::dt) from `(q, v)` at time `t` in contact:
    /// `v⁺` by [`Contacts::velocity_step`] under `effort(t, q, v)` (evaluated once, at the
    /// step's start; the [`Integrator`] is not used: both contact models have their own
    /// scheme), then `q⁺ = q ⊕ h v⁺`. Each contact's [`ContactReport`] is written to
    /// `reports`, one per contact. Allocation-free. Fails for a step `dt ≤ 0`, a `reports` of the wrong length or
    /// a state that is not finite after the step.
    pub fn step_with_contacts<const F: usize, const K: usize>(
        &self,
        contacts: &Contacts<F, K>,
        t: f64,
        (q, v): (&SVector<f64, NQ>, &SVector<f64, NV>),
        effort: impl FnOnce(f64, &SVector<f64, NQ>, &SVector<f64, NV>) -> SVector<f64, NV>,
        reports: &mut [ContactReport],
    ) -> Result<(SVector<f64, NQ>, SVector<f64, NV>), Error>
    where
        P: FloatingFramesModel<NQ, NV, F>,
    {
        let (plant, h) = (&self.plant, self.dt);
        check_step(h)?;
        if reports.len() != contacts.len() {
            let msg = alloc::format!(
                "step_with_contacts: {} reports for {} contacts",
                reports.len(),
                contacts.len()
            );
            return Err(Error::new(ErrorKind::Sim, msg));
        }
        let terms = plant.frames_dynamics_terms(q, v);
        let v1 = contacts.velocity_step(&terms, v, &effort(t, q, v), h, reports)?;
        let next = (plant.integrate(q, &v1, h), v1);
        if next.0.iter().chain(next.1.iter()).all(|x| x.is_finite()) {
            Ok(next)
        } else {
            let msg = alloc::format!(
                "contact simulation: the state is not finite after the step at t = {t} s (a \
                 non-finite effort or initial state)"
            );
            Err(Error::new(ErrorKind::Sim, msg))
        }
    }

    /// Simulates `duration` seconds from `(q0, v0)` at `t = 0` in contact under
    /// `effort(t, q, v)` ([`step_with_contacts`](Self::step_with_contacts) step after step):
    /// one sample per step, the initial and the final state included, each with its contact
    /// reports. Fails as [`run`](Self::run) and `step_with_contacts` do.
    pub fn run_with_contacts<const F: usize, const K: usize>(
        &self,
        contacts: &Contacts<F, K>,
        (q0, v0): (&SVector<f64, NQ>, &SVector<f64, NV>),
        duration: f64,
        mut effort: impl FnMut(f64, &SVector<f64, NQ>, &SVector<f64, NV>) -> SVector<f64, NV>,
    ) -> Result<ContactRun<NQ, NV>, Error>
    where
        P: FloatingFramesModel<NQ, NV, F>,
    {
        let steps = self.check_run(q0, duration)?;
        let mut samples = Vec::with_capacity(steps + 1);
        let mut record = ContactRecord::new(contacts.names());
        record.reports = alloc::vec![ContactReport::default(); (steps + 1) * contacts.len()];
        let (mut q, mut v) = (*q0, *v0);
        for (k, reports) in record.reports.chunks_mut(contacts.len()).enumerate() {
            let t = k as f64 * self.dt;
            samples.push(FloatingSample { t, q, v });
            let next = self.step_with_contacts(contacts, t, (&q, &v), &mut effort, reports)?;
            if k < steps {
                (q, v) = next;
            }
        }
        Ok(ContactRun {
            samples,
            contacts: record,
        })
    }

    /// Checks the step, the duration and the initial quaternion; the number of steps.
    fn check_run(&self, q0: &SVector<f64, NQ>, duration: f64) -> Result<usize, Error> {
        let h = self.dt;
        check_step(h)?;
        if !(duration.is_finite() && duration >= 0.0) {
            let msg = alloc::format!(
                "simulation duration must be finite and non-negative, got {duration}"
            );
            return Err(Error::new(ErrorKind::Sim, msg));
        }
        if NQ >= crate::free_flyer::NQ {
            let base = q0.fixed_rows::<{ crate::free_flyer::NQ }>(0).into_owned();
            crate::free_flyer::check_quaternion(&base)?;
        }
        Ok(libm::ceil(duration / h - STEP_ROUNDING).max(0.0) as usize)
    }

    /// Simulates `duration` seconds from `(q0, v0)` at `t = 0` under `effort(t, q, v)`: one
    /// sample per step, the initial and the final state included. Fails for a non-positive
    /// step, a negative or non-finite duration, or an initial base quaternion that is zero or
    /// not finite ([`free_flyer::check_quaternion`](crate::free_flyer::check_quaternion)).
    pub fn run(
        &self,
        q0: &SVector<f64, NQ>,
        v0: &SVector<f64, NV>,
        duration: f64,
        mut effort: impl FnMut(f64, &SVector<f64, NQ>, &SVector<f64, NV>) -> SVector<f64, NV>,
    ) -> Result<Vec<FloatingSample<NQ, NV>>, Error> {
        let (h, steps) = (self.dt, self.check_run(q0, duration)?);
        let mut out = Vec::with_capacity(steps + 1);
        let (mut q, mut v) = (*q0, *v0);
        for k in 0..=steps {
            let t = k as f64 * h;
            out.push(FloatingSample { t, q, v });
            if k < steps {
                (q, v) = self.step(t, &q, &v, &mut effort);
            }
        }
        Ok(out)
    }
}

/// Fails unless the step `h` is finite and positive.
fn check_step(h: f64) -> Result<(), Error> {
    if h.is_finite() && h > 0.0 {
        Ok(())
    } else {
        let msg = alloc::format!("simulation step must be positive, got {h}");
        Err(Error::new(ErrorKind::Sim, msg))
    }
}

/// The rate `δ̇` of the chart coordinates δ (`q(δ) = q₀ ⊕ δ`) at the velocity `v`: the base
/// part by the inverse differential of SE(3)'s exponential to second order,
/// `δ̇ = v + ½ [δ, v] + ¹⁄₁₂ [δ, [δ, v]]` with the twist bracket
/// `[(u, ω), (u', ω')] = (ω × u' − ω' × u, ω × ω')` (what RK4 needs for its order, RKMK), the
/// joints unchanged.
fn dexp_inv<const NV: usize>(d: &SVector<f64, NV>, v: &SVector<f64, NV>) -> SVector<f64, NV> {
    let twist = |x: &SVector<f64, NV>| {
        let (u, w) = (
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        );
        (u, w)
    };
    let bracket = |(u, w): (Vector3<f64>, Vector3<f64>), (u2, w2): (Vector3<f64>, Vector3<f64>)| {
        (w.cross(&u2) - w2.cross(&u), w.cross(&w2))
    };
    let (xd, xv) = (twist(d), twist(v));
    let b1 = bracket(xd, xv);
    let b2 = bracket(xd, b1);
    let base_u = xv.0 + b1.0 * 0.5 + b2.0 / 12.0;
    let base_w = xv.1 + b1.1 * 0.5 + b2.1 / 12.0;
    SVector::from_fn(|k, _| match k {
        0..3 => base_u[k],
        3..6 => base_w[k - 3],
        _ => v[k],
    })
}
