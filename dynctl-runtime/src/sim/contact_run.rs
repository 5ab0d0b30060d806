//! The fixed-base [`Simulator`] in contact with a plane ([`Contacts`]): a gripper pressing on
//! a table, an arm leaning on a wall.

use super::{ContactRecord, ContactReport, Contacts, Simulator, TrackingReference};
use crate::control::Controller;
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind, FramesModel, Record, RobotModel};

impl<P: RobotModel<N>, const N: usize> Simulator<P, N> {
    /// One step of length [`dt`](Self::dt) from `(q, q̇)` in contact under the effort `tau`:
    /// `q̇⁺` by [`Contacts::velocity_step`] (the plant's joint friction, if any, subtracted
    /// from `tau` at the step's start; the [`Integrator`](super::Integrator) is not used),
    /// then `q⁺ = q + h q̇⁺`. Each contact's [`ContactReport`] is written to `reports`, one per
    /// contact. Allocation-free. Fails for a step `dt ≤ 0`, a `reports` of the wrong length or
    /// a state that is not finite after the step.
    pub fn step_with_contacts<const F: usize, const K: usize>(
        &self,
        contacts: &Contacts<F, K>,
        (q, qd): (&SVector<f64, N>, &SVector<f64, N>),
        tau: &SVector<f64, N>,
        reports: &mut [ContactReport],
    ) -> Result<(SVector<f64, N>, SVector<f64, N>), Error>
    where
        P: FramesModel<N, F>,
    {
        let h = self.dt;
        if !(h.is_finite() && h > 0.0) {
            let msg = alloc::format!("simulation step must be positive, got {h}");
            return Err(Error::new(ErrorKind::Sim, msg));
        }
        if reports.len() != contacts.len() {
            let msg = alloc::format!(
                "step_with_contacts: {} reports for {} contacts",
                reports.len(),
                contacts.len()
            );
            return Err(Error::new(ErrorKind::Sim, msg));
        }
        let tau = match &self.friction {
            Some(f) => tau - f.effort(qd),
            None => *tau,
        };
        let terms = self.plant.frames_dynamics_terms(q, qd);
        let qd1 = contacts.velocity_step(&terms, qd, &tau, h, reports)?;
        let q1 = q + qd1 * h;
        if q1.iter().all(|x| x.is_finite()) {
            Ok((q1, qd1))
        } else {
            let msg = "contact simulation: the configuration is not finite";
            Err(Error::new(ErrorKind::Sim, msg))
        }
    }

    /// Simulates `duration` seconds from `(q0, qd0)` with the plant's `contacts` against their
    /// plane, the controller tracking `reference(t)` at its [`ControlMode`](super::ControlMode)'s
    /// period (every step when continuous), its effort held in between;
    /// [`step_with_contacts`](Self::step_with_contacts) step after step. The record is that of
    /// [`run`](Self::run) with [`Record::contacts`]: each sample's contact reports (those of
    /// the step from it; the final sample's as if a step followed). Fails as `run` and
    /// `step_with_contacts` do.
    #[allow(clippy::too_many_arguments)]
    pub fn run_with_contacts<C, R, const F: usize, const K: usize>(
        &self,
        controller: &mut C,
        mut reference: R,
        contacts: &Contacts<F, K>,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        duration: f64,
    ) -> Result<Record<N>, Error>
    where
        P: FramesModel<N, F>,
        C: Controller<N>,
        C::Reference: TrackingReference<N>,
        R: FnMut(f64) -> C::Reference,
    {
        let h = self.dt;
        let (steps, every) = self.schedule(duration)?;
        let every = every.unwrap_or(1);
        let mut rec = Record::new(<C::Reference as TrackingReference<N>>::ERROR_LEN);
        rec.joint_names = self
            .plant
            .joint_names()
            .iter()
            .map(|n| (*n).into())
            .collect();
        let mut record = ContactRecord::new(contacts.names());
        record.reports = alloc::vec![ContactReport::default(); (steps + 1) * contacts.len()];
        let (mut q, mut qd) = (*q0, *qd0);
        let mut tau = SVector::<f64, N>::zeros();
        for (k, reports) in record.reports.chunks_mut(contacts.len()).enumerate() {
            let t = k as f64 * h;
            let r = reference(t);
            if k % every == 0 {
                tau = controller.torque(t, &q, &qd, &r);
            }
            if k % every == 0 || k == steps {
                rec.push(t, &q, &qd, &tau, &r, || self.plant.forward_kinematics(&q));
            }
            let next = self.step_with_contacts(contacts, (&q, &qd), &tau, reports)?;
            if k < steps {
                (q, qd) = next;
            }
        }
        record.reports = (0..=steps)
            .filter(|k| k % every == 0 || *k == steps)
            .flat_map(|k| record.at(k).to_vec())
            .collect();
        rec.contacts = record;
        Ok(rec)
    }
}
