//! How every conformance test compares and reports: a [`Recorder`] puts each quantity's
//! relative error (against Pinocchio's value, [`rel_err`] with [`FLOOR`]) in the row of its
//! robot ([`Recorder::record`]), the comparison blocks the fixed- and floating-base tests share
//! ([`Recorder::frame`], [`Recorder::centroidal`], [`Recorder::derivatives`]) record through
//! it, and a [`Conformance`] run collects the robots that failed and ends the test with one
//! report and one verdict.

use std::collections::BTreeMap;

use dynctl_runtime::nalgebra::{IsometryMatrix3, SMatrix};
use dynctl_runtime::registry::Group;
use dynctl_runtime::Function;
use dynctl_test_dispatch::{group, Output};
use dynctl_tests::{rel_err, WorstTable};
use serde::Deserialize;

use super::{mat_ours, RefFrame, FLOOR, TOL};

/// The centroidal values of one state, as `reference.py` prints them for both bases.
#[derive(Deserialize)]
pub(super) struct RefCentroidal {
    com: [f64; 3],
    com_jacobian: Vec<Vec<f64>>,
    centroidal_matrix: Vec<Vec<f64>>,
    centroidal_bias: [f64; 6],
}

/// The derivatives of one state (row-major, in Pinocchio's order), as `reference.py` prints
/// them for both bases (the velocity is `qd` on a fixed base, `v` on a free flyer):
/// `computeRNEADerivatives`, `computeABADerivatives` (where M is regular),
/// `computeGeneralizedGravityDerivatives`.
#[derive(Deserialize)]
pub(super) struct RefDerivatives {
    dtau_dq: Vec<Vec<f64>>,
    #[serde(alias = "dtau_dqd")]
    dtau_dv: Vec<Vec<f64>>,
    dqdd_dq: Option<Vec<Vec<f64>>>,
    #[serde(alias = "dqdd_dqd")]
    dqdd_dv: Option<Vec<Vec<f64>>>,
    dqdd_dtau: Option<Vec<Vec<f64>>>,
    dg_dq: Vec<Vec<f64>>,
}

/// Ours of [`RefFrame`] for one frame: its pose, Jacobian (column-major) and `J̇v`.
pub(super) struct FrameValues<'a> {
    pub pose: IsometryMatrix3<f64>,
    pub jacobian: &'a [f64],
    pub jdot: &'a [f64],
}

/// Ours of [`RefCentroidal`], in dynctl's order: `c`, `J_c`, `A_G` (column-major) and `Ȧ_G v`.
pub(super) struct Centroidal<'a> {
    pub com: &'a [f64],
    pub com_jacobian: &'a [f64],
    pub matrix: &'a [f64],
    pub bias: &'a [f64],
}

/// Records the worst relative error of each quantity of one robot (a row of the table).
pub(super) struct Recorder<'t> {
    table: &'t mut WorstTable,
    row: String,
}

impl<'t> Recorder<'t> {
    /// Records into `table`, in the row `row` (a robot, or a robot and a frame).
    pub fn new(table: &'t mut WorstTable, row: impl Into<String>) -> Self {
        Recorder {
            table,
            row: row.into(),
        }
    }

    /// Records the error of `ours` against `theirs` (the same entries in the same order) as
    /// `quantity`.
    pub fn record(&mut self, quantity: &str, ours: &[f64], theirs: &[f64]) {
        let error = rel_err(ours, theirs, FLOOR);
        self.table.record(&self.row, quantity, error);
    }

    /// A frame's pose (`R`, `p`), Jacobian (`J`) and `J̇v` (recorded as `jdot_name`) against
    /// Pinocchio's `theirs`, whose Jacobian columns `perm` puts in dynctl's order.
    pub fn frame(
        &mut self,
        ours: FrameValues<'_>,
        jdot_name: &str,
        theirs: &RefFrame,
        perm: &[usize],
    ) {
        let rot: Vec<f64> = theirs.rotation.iter().flatten().copied().collect();
        let pose = ours.pose;
        self.record("R", pose.rotation.matrix().transpose().as_slice(), &rot);
        self.record("p", pose.translation.vector.as_slice(), &theirs.translation);
        let j_ref = mat_ours(&theirs.jacobian, perm, false);
        self.record("J", ours.jacobian, j_ref.as_slice());
        self.record(jdot_name, ours.jdot, &theirs.jdot_qdot);
    }

    /// The centre of mass (`com`), its Jacobian (`Jcom`), `A_G` (`Ag`) and `Ȧ_G v` (`dAg_v`)
    /// against Pinocchio's, whose columns `perm` puts in dynctl's order.
    pub fn centroidal(&mut self, ours: Centroidal<'_>, theirs: &RefCentroidal, perm: &[usize]) {
        self.record("com", ours.com, &theirs.com);
        let j_ref = mat_ours(&theirs.com_jacobian, perm, false);
        self.record("Jcom", ours.com_jacobian, j_ref.as_slice());
        let a_ref = mat_ours(&theirs.centroidal_matrix, perm, false);
        self.record("Ag", ours.matrix, a_ref.as_slice());
        self.record("dAg_v", ours.bias, &theirs.centroidal_bias);
    }
}

impl Recorder<'_> {
    /// Every function of [`Group::Derivatives`] at one state (`ours(f)`: the model's method
    /// `f`, through its base's dispatcher) against Pinocchio's `theirs`, and `Ṁ` against
    /// `C + Cᵀ` with Pinocchio's `coriolis`; `perm` puts Pinocchio's rows and columns in
    /// dynctl's order, `velocity` names the velocity in the quantities (`dtau_d{velocity}`).
    /// A function without a reference here fails.
    pub fn derivatives<const NV: usize>(
        &mut self,
        ours: impl Fn(Function) -> Output<f64, NV>,
        (theirs, coriolis): (&RefDerivatives, &[Vec<f64>]),
        perm: &[usize],
        velocity: &str,
    ) {
        let mut rec = |quantity: &str, ours: &SMatrix<f64, NV, NV>, theirs: &[Vec<f64>]| {
            let theirs = mat_ours(theirs, perm, true);
            self.record(quantity, ours.as_slice(), theirs.as_slice());
        };
        let (dtau_dv, dqdd_dv) = (format!("dtau_d{velocity}"), format!("dqdd_d{velocity}"));
        let s = theirs;
        for f in group(Group::Derivatives) {
            let forward = (&s.dqdd_dq, &s.dqdd_dv, &s.dqdd_dtau);
            if f == Function::ForwardDynamicsDerivatives && forward.0.is_none() {
                continue;
            }
            match (f, ours(f)) {
                (Function::InverseDynamicsDerivatives, Output::Pair(dq, dv)) => {
                    rec("dtau_dq", &dq, &s.dtau_dq);
                    rec(&dtau_dv, &dv, &s.dtau_dv);
                }
                (Function::GravityDerivative, Output::Square(dg)) => rec("dg_dq", &dg, &s.dg_dq),
                (Function::MassMatrixDot, Output::Square(m_dot)) => {
                    // C + Cᵀ with Pinocchio's C, in Pinocchio's order.
                    let c = coriolis;
                    let c_ct: Vec<Vec<f64>> = (0..NV)
                        .map(|i| (0..NV).map(|j| c[i][j] + c[j][i]).collect())
                        .collect();
                    rec("Mdot", &m_dot, &c_ct);
                }
                (Function::ForwardDynamicsDerivatives, Output::Triple(dq, dv, minv)) => {
                    if let (Some(x), Some(y), Some(z)) = forward {
                        rec("dqdd_dq", &dq, x);
                        rec(&dqdd_dv, &dv, y);
                        rec("dqdd_dtau", &minv, z);
                    }
                }
                (f, out) => panic!("{}: no Pinocchio reference for {out:?}", f.name()),
            }
        }
    }
}

/// One conformance test's run over its robots: the table of worst errors and the robots that
/// failed (with why), reported and judged the same way by every test.
pub(super) struct Conformance {
    title: String,
    table: WorstTable,
    failed: BTreeMap<String, String>,
}

impl Conformance {
    /// A run whose report is headed `title` (what is compared with Pinocchio).
    pub fn new(title: impl Into<String>) -> Self {
        Conformance {
            title: title.into(),
            table: WorstTable::new(),
            failed: BTreeMap::new(),
        }
    }

    /// The table the comparisons record into.
    pub fn table(&mut self) -> &mut WorstTable {
        &mut self.table
    }

    /// Notes the outcome of robot `label`: an error marks its row and is reported below the
    /// table.
    pub fn outcome(&mut self, label: &str, result: Result<(), String>) {
        if let Err(e) = result {
            self.table.note(label, "FAILED (below)");
            self.failed.insert(label.to_owned(), e);
        }
    }

    /// Prints the table and the failures, then asserts that no robot failed, that every worst
    /// error is below [`TOL`], and `ran` (the table holds what proves the comparisons ran,
    /// e.g. a given robot's quantity).
    pub fn verdict(self, ran: impl FnOnce(&WorstTable) -> bool) {
        let mut report = format!(
            "{} vs Pinocchio, worst relative error (tolerance {TOL:.0e}):\n{}",
            self.title, self.table
        );
        for (label, e) in &self.failed {
            report += &format!("{label}: {e}\n");
        }
        println!("{report}");
        let above = self.table.above(TOL);
        let ran = ran(&self.table);
        assert!(
            self.failed.is_empty() && above.is_empty() && ran,
            "{} vs Pinocchio, disagreement (see the table above): {} robot(s) failed {:?}, \
             quantities above {TOL:.0e}: {above:?}, expected rows present: {ran}",
            self.title,
            self.failed.len(),
            self.failed.keys().collect::<Vec<_>>()
        );
    }
}
