//! The time series of a simulation run.

use super::{ContactReport, TrackingReference};
use crate::nalgebra::{IsometryMatrix3, SVector, Vector3};
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;
use core::ops::Range;

/// The samples of a run: one row per controller evaluation plus the final state.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Record<const N: usize> {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Plant joint positions.
    pub q: Vec<SVector<f64, N>>,
    /// Plant joint velocities.
    pub qd: Vec<SVector<f64, N>>,
    /// Desired joint positions, for joint-space references.
    pub q_desired: Vec<Option<SVector<f64, N>>>,
    /// Desired tip positions (m, base frame), for task-space references.
    pub tip_desired: Vec<Option<Vector3<f64>>>,
    /// The controller's efforts (without disturbances).
    pub tau: Vec<SVector<f64, N>>,
    /// Tracking errors, [`error_len`](Self::error_len) per sample, row after row (see
    /// [`error`](Self::error)).
    pub errors: Vec<f64>,
    /// Entries of the tracking error per sample: `N` for joint references (`q_d − q`), 6 for
    /// task references (`[p_d − p; log(R_d Rᵀ)]`).
    pub error_len: usize,
    /// The plant's joint names, in the order of `q` (for legends and headers; empty when
    /// unknown).
    pub joint_names: Vec<String>,
    /// The external wrench `[f; n]` on the plant's tip at each sample (N, N·m, base frame),
    /// for runs with an environment
    /// ([`Simulator::run_with_environment`](super::Simulator::run_with_environment)); else
    /// empty.
    pub wrench: Vec<SVector<f64, 6>>,
    /// The contact reports at each sample, for runs with contacts
    /// ([`Simulator::run_with_contacts`](super::Simulator::run_with_contacts)); else empty.
    pub contacts: ContactRecord,
}

impl<const N: usize> Record<N> {
    /// An empty record whose errors have `error_len` entries.
    pub fn new(error_len: usize) -> Self {
        Record {
            error_len,
            ..Default::default()
        }
    }

    /// Appends a sample.
    pub(crate) fn push<R: TrackingReference<N>>(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        reference: &R,
        tip: impl FnOnce() -> IsometryMatrix3<f64>,
    ) {
        self.t.push(t);
        self.q.push(*q);
        self.qd.push(*qd);
        self.q_desired.push(reference.desired_positions());
        self.tip_desired.push(reference.desired_tip_position());
        self.tau.push(*tau);
        let start = self.errors.len();
        self.errors.resize(start + self.error_len, 0.0);
        reference.tracking_error(q, tip, &mut self.errors[start..]);
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The tracking error of sample `k`.
    pub fn error(&self, k: usize) -> &[f64] {
        &self.errors[k * self.error_len..(k + 1) * self.error_len]
    }

    /// The Euclidean norm of error components `cols` of sample `k` (e.g. `0..3` for the
    /// position part of a task error, `3..6` for the orientation part).
    pub fn error_norm(&self, k: usize, cols: Range<usize>) -> f64 {
        libm::sqrt(self.error(k)[cols].iter().map(|e| e * e).sum::<f64>())
    }

    /// The root mean square over samples of [`error_norm`](Self::error_norm).
    pub fn rms_error(&self, cols: Range<usize>) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        let s: f64 = (0..self.len())
            .map(|k| {
                let e = self.error_norm(k, cols.clone());
                e * e
            })
            .sum();
        libm::sqrt(s / self.len() as f64)
    }

    /// The largest [`error_norm`](Self::error_norm) over samples.
    pub fn max_error(&self, cols: Range<usize>) -> f64 {
        (0..self.len())
            .map(|k| self.error_norm(k, cols.clone()))
            .fold(0.0, f64::max)
    }

    /// The largest [`error_norm`](Self::error_norm) over samples at times `t ≥ t0`.
    pub fn max_error_after(&self, t0: f64, cols: Range<usize>) -> f64 {
        (0..self.len())
            .filter(|&k| self.t[k] >= t0)
            .map(|k| self.error_norm(k, cols.clone()))
            .fold(0.0, f64::max)
    }

    /// The [`error_norm`](Self::error_norm) of the last sample (0 when empty).
    pub fn final_error(&self, cols: Range<usize>) -> f64 {
        match self.len() {
            0 => 0.0,
            n => self.error_norm(n - 1, cols),
        }
    }

    /// The name of joint `i`: the plant's, else `q{i}`.
    pub fn joint_name(&self, i: usize) -> String {
        self.joint_names
            .get(i)
            .cloned()
            .unwrap_or_else(|| alloc::format!("q{i}"))
    }

    /// The plant's tip position of sample `k` for task references (`p = p_d − e`), else
    /// `None`.
    pub fn tip_position(&self, k: usize) -> Option<Vector3<f64>> {
        let e = self.error(k);
        self.tip_desired[k].map(|pd| pd - Vector3::new(e[0], e[1], e[2]))
    }

    /// The largest `|τᵢ|` over samples, joint by joint.
    pub fn max_torque(&self) -> SVector<f64, N> {
        self.tau
            .iter()
            .fold(SVector::zeros(), |m, tau| m.sup(&tau.abs()))
    }

    /// Chattering: the total variation of the efforts per second over samples at `t ≥ t0`,
    /// `Σₖ Σᵢ |τᵢ(tₖ₊₁) − τᵢ(tₖ)| / (t_last − t_first)` (N·m/s; 0 for fewer than two samples).
    /// A smooth effort of amplitude A and frequency f contributes about 4 A f per joint; a
    /// law switching between ±K every sample contributes 2K per sample period.
    pub fn torque_variation(&self, t0: f64) -> f64 {
        let ks: Vec<usize> = (0..self.len()).filter(|&k| self.t[k] >= t0).collect();
        match (ks.first(), ks.last()) {
            (Some(&a), Some(&b)) if self.t[b] > self.t[a] => {
                let total: f64 = ks
                    .windows(2)
                    .map(|w| (self.tau[w[1]] - self.tau[w[0]]).abs().sum())
                    .sum();
                total / (self.t[b] - self.t[a])
            }
            _ => 0.0,
        }
    }

    /// The record as CSV: a header `t,q0…,qd0…,q_des0…,tau0…,e0…` and one line per sample
    /// (`q_des` empty for task references).
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        s.push('t');
        for name in ["q", "qd", "q_des", "tau"] {
            for i in 0..N {
                let _ = write!(s, ",{name}{i}");
            }
        }
        for i in 0..self.error_len {
            let _ = write!(s, ",e{i}");
        }
        s.push('\n');
        for k in 0..self.len() {
            let _ = write!(s, "{}", self.t[k]);
            for v in [&self.q[k], &self.qd[k]] {
                for x in v.iter() {
                    let _ = write!(s, ",{x}");
                }
            }
            for i in 0..N {
                match &self.q_desired[k] {
                    Some(v) => {
                        let _ = write!(s, ",{}", v[i]);
                    }
                    None => s.push(','),
                }
            }
            for x in self.tau[k].iter().chain(self.error(k)) {
                let _ = write!(s, ",{x}");
            }
            s.push('\n');
        }
        s
    }

    /// Writes [`to_csv`](Self::to_csv) to `path`, creating parent directories.
    #[cfg(feature = "std")]
    pub fn write_csv(&self, path: impl AsRef<std::path::Path>) -> std::io::Result<()> {
        let path = path.as_ref();
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(path, self.to_csv())
    }
}

/// The contact reports of a run with [`Contacts`](super::Contacts): one row of
/// [`contacts`](Self::contacts) reports per sample, in the contacts' order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ContactRecord {
    /// The contact frames' names.
    pub names: Vec<String>,
    /// The reports, sample after sample ([`at`](Self::at)).
    pub reports: Vec<ContactReport>,
}

impl ContactRecord {
    /// An empty record of the contacts called `names`.
    pub fn new(names: &[String]) -> Self {
        ContactRecord {
            names: names.to_vec(),
            reports: Vec::new(),
        }
    }

    /// The number of contacts.
    pub fn contacts(&self) -> usize {
        self.names.len()
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.reports.len().checked_div(self.contacts()).unwrap_or(0)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.reports.is_empty()
    }

    /// The reports of sample `k`, one per contact.
    pub fn at(&self, k: usize) -> &[ContactReport] {
        let c = self.contacts();
        &self.reports[k * c..(k + 1) * c]
    }

    /// The largest penetration over samples and contacts (m).
    pub fn max_penetration(&self) -> f64 {
        self.reports
            .iter()
            .map(|r| r.penetration)
            .fold(0.0, f64::max)
    }

    /// The smallest normal force over samples and contacts (N; ≥ 0 for a plane that never
    /// pulls).
    pub fn min_normal_force(&self) -> f64 {
        self.reports
            .iter()
            .map(|r| r.normal_force)
            .fold(f64::INFINITY, f64::min)
    }
}
