//! [`WholeBodyQp`]: the whole-body law as a second-order cone program over `(q̈, λ, τ)`,
//! solved by Clarabel's interior-point method (the `wbc` feature).

use super::whole_body::{check_floating, com_task, control_error, foot_rows, task_least_squares};
use super::whole_body::{FootTask, TaskWeights, WholeBodyCommand, WholeBodyController};
use super::whole_body::{WholeBodyGains, WholeBodyReference, WholeBodyState, BASE_NV};
use crate::nalgebra::{DMatrix, SVector, Vector3};
use crate::Error;
use alloc::format;
use alloc::vec::Vec;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Rows per point contact: its force `λ_k = [f_x, f_y, f_z]` in world axes (the ground's
/// normal is the world's `z`).
const POINT: usize = 3;
/// Default interior-point iteration limit: a standing quadruped's QP converges in 10–20.
const MAX_ITERATIONS: u32 = 100;
/// Default weight of `‖λ‖²`: spreads the load over the feet where the tasks leave the forces
/// free, 1e-5 (m/s²)² per N², far below a task's resolution at Solo12's forces (≈ 6 N).
const FORCE_REGULARISATION: f64 = 1e-5;
/// Default weight of `‖τ‖²` (per (N m)²), same reasoning.
const TORQUE_REGULARISATION: f64 = 1e-5;

/// The constraints of the whole-body QP and its solver's limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WholeBodyQpSettings<const NV: usize> {
    /// Coulomb friction coefficient `μ` of the ground (finite, > 0): each stance force lies in
    /// the second-order cone `‖(f_x, f_y)‖ ≤ μ f_z`.
    pub friction: f64,
    /// The least normal force of a stance foot (N, finite, ≥ 0): `f_z ≥ f_min`.
    pub min_normal_force: f64,
    /// Symmetric joint effort limits `|τᵢ| ≤ τ_maxᵢ` (entries `6..`, finite, > 0; the base's
    /// six entries are not read).
    pub torque_limit: SVector<f64, NV>,
    /// Weight of `‖λ‖²` in the cost (finite, ≥ 0).
    pub force_regularisation: f64,
    /// Weight of `‖τ‖²` in the cost (finite, ≥ 0).
    pub torque_regularisation: f64,
    /// The centre-of-mass task as a constraint, `J_c q̈ + J̇_c v = c̈_d + PD` exactly, instead of
    /// a weighted task (its weight is then not used): the QP becomes infeasible when the
    /// cones cannot carry the requested acceleration, rather than tracking it less well.
    pub hard_com: bool,
    /// Interior-point iteration limit (> 0).
    pub max_iterations: u32,
}

impl<const NV: usize> WholeBodyQpSettings<NV> {
    /// Friction `μ`, joint limits `torque_limit` (the same on every joint), the rest at the
    /// defaults: `f_min = 0`, regularisations 1e-5, the centre of mass a weighted task, 100
    /// iterations.
    pub fn new(friction: f64, torque_limit: f64) -> Self {
        WholeBodyQpSettings {
            friction,
            min_normal_force: 0.0,
            torque_limit: SVector::repeat(torque_limit),
            force_regularisation: FORCE_REGULARISATION,
            torque_regularisation: TORQUE_REGULARISATION,
            hard_com: false,
            max_iterations: MAX_ITERATIONS,
        }
    }

    /// Fails on a value outside the ranges the fields document, naming it.
    pub fn validated(self) -> Result<Self, Error> {
        let bad = |what: &str, value: f64, range: &str| {
            Err(control_error(format!(
                "whole-body QP settings: {what} must be {range}, got {value}"
            )))
        };
        if !(self.friction.is_finite() && self.friction > 0.0) {
            return bad(
                "the friction coefficient μ",
                self.friction,
                "finite and > 0",
            );
        }
        for (what, value) in [
            ("the minimum normal force", self.min_normal_force),
            ("the force regularisation", self.force_regularisation),
            ("the torque regularisation", self.torque_regularisation),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return bad(what, value, "finite and ≥ 0");
            }
        }
        for i in BASE_NV..NV {
            let t = self.torque_limit[i];
            if !(t.is_finite() && t > 0.0) {
                return bad(
                    &format!("the torque limit of v[{i}]"),
                    t,
                    "finite and > 0 N m",
                );
            }
        }
        if self.max_iterations == 0 {
            return bad("the iteration limit", 0.0, "> 0");
        }
        Ok(self)
    }
}

/// How the last solve went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpReport {
    /// Interior-point iterations.
    pub iterations: u32,
    /// The wall-clock time of Clarabel's solve (s; excludes building and loading the data).
    pub solve_time: f64,
    /// Clarabel's status (`Solved` or `AlmostSolved` for a command).
    pub status: SolverStatus,
}

/// The whole-body QP: over `x = (q̈, λ, τ_a)` (`NV`, `3F`, `NV − 6` entries; `λ_k` each
/// frame's force in world axes, `τ_a` the joints' efforts)
///
/// ```text
/// min  Σ wᵢ ‖Aᵢ q̈ − bᵢ‖² + ε ‖q̈‖² + w_λ ‖λ‖² + w_τ ‖τ_a‖²   (the tasks, see WholeBodyReference)
/// s.t. M q̈ + n = Sᵀ τ_a + Σ_k J_kᵀ λ_k                       (floating-base dynamics)
///      J_k q̈ = −J̇_k v,  f_z,k ≥ f_min,  ‖(f_x, f_y)_k‖ ≤ μ f_z,k   (stance frames k)
///      λ_k = 0                                                (swing and free frames)
///      |τ_a| ≤ τ_max
/// ```
///
/// (`J_k` the linear rows of frame `k`'s Jacobian), a second-order cone program solved by
/// Clarabel (cones natively, no linearisation). Every frame of the model is a possible point
/// foot on flat ground (normal `z`); which ones stand is the reference's [`FootTask`]s,
/// switched per step. The problem's sparsity is fixed at construction and each step
/// overwrites its values (Clarabel's data update, presolve off): building and loading a
/// step's data allocates nothing, and the only allocation per step is inside Clarabel 0.10's
/// interior-point solve (measured: one per call once warm; the
/// `allocation_free_wbc` test).
///
/// An infeasible problem (torque limits below what the stance needs, or with
/// [`hard_com`](WholeBodyQpSettings::hard_com) a cone too narrow for the requested
/// centre-of-mass acceleration) is an error naming the status, never a NaN: the caller
/// chooses the fallback (e.g. [`ContactInverseDynamicsControl`](super::ContactInverseDynamicsControl),
/// or the previous command). With the default weighted centre-of-mass task the cones cannot
/// make the problem infeasible: the law then tracks what the cones allow.
pub struct WholeBodyQp<const NQ: usize, const NV: usize, const F: usize> {
    law: Law<NV>,
    layout: Layout,
    solver: DefaultSolver<f64>,
    data: Data,
    report: QpReport,
}

/// A sparse matrix as the dense values it is filled from and its fixed pattern.
struct Sparse {
    dense: DMatrix<f64>,
    /// The pattern's (row, column) in Clarabel's column-major order.
    entries: Vec<(usize, usize)>,
    values: Vec<f64>,
}

impl Sparse {
    /// The pattern of the `mask`'s true entries, zero.
    fn new(mask: &DMatrix<bool>) -> Self {
        let (m, n) = mask.shape();
        let mut entries = Vec::new();
        for c in 0..n {
            entries.extend((0..m).filter(|&r| mask[(r, c)]).map(|r| (r, c)));
        }
        Sparse {
            dense: DMatrix::zeros(m, n),
            values: alloc::vec![0.0; entries.len()],
            entries,
        }
    }

    /// The matrix in Clarabel's compressed-column form, with the current values.
    fn csc(&self) -> CscMatrix<f64> {
        let (m, n) = self.dense.shape();
        let mut colptr = alloc::vec![0; n + 1];
        for &(_, c) in &self.entries {
            colptr[c + 1] += 1;
        }
        for c in 0..n {
            colptr[c + 1] += colptr[c];
        }
        let rowval = self.entries.iter().map(|&(r, _)| r).collect();
        CscMatrix::new(m, n, colptr, rowval, self.values.clone())
    }

    /// Copies the dense values into the pattern's order.
    fn gather(&mut self) {
        for (v, &(r, c)) in self.values.iter_mut().zip(&self.entries) {
            *v = self.dense[(r, c)];
        }
    }
}

/// Offsets of the variables and rows.
#[derive(Clone, Copy)]
struct Layout {
    nv: usize,
    f: usize,
    /// First column of `λ`, of `τ_a`; the number of columns.
    lambda: usize,
    tau: usize,
    n: usize,
    /// First row of the feet's rows, of the centre of mass's (if hard), of the normal forces,
    /// of the torque limits, of the cones; the number of rows.
    feet: usize,
    com: usize,
    normal: usize,
    torque: usize,
    cones: usize,
    m: usize,
}

impl Layout {
    fn new(nv: usize, f: usize, hard_com: bool) -> Self {
        let na = nv - BASE_NV;
        let (lambda, tau) = (nv, nv + POINT * f);
        let feet = nv;
        let com = feet + POINT * f;
        let normal = com + if hard_com { POINT } else { 0 };
        let torque = normal + f;
        let cones = torque + 2 * na;
        Layout {
            nv,
            f,
            lambda,
            tau,
            n: tau + na,
            feet,
            com,
            normal,
            torque,
            cones,
            m: cones + POINT * f,
        }
    }

    /// Clarabel's cones, in row order.
    fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = alloc::vec![
            SupportedConeT::ZeroConeT(self.normal),
            SupportedConeT::NonnegativeConeT(self.cones - self.normal),
        ];
        cones.extend((0..self.f).map(|_| SupportedConeT::SecondOrderConeT(POINT)));
        cones
    }
}

/// Where the constraint matrix's values are written: a dense matrix, or the pattern mask.
trait Sink {
    fn set(&mut self, r: usize, c: usize, v: f64);
}

impl Sink for DMatrix<f64> {
    fn set(&mut self, r: usize, c: usize, v: f64) {
        self[(r, c)] = v;
    }
}

impl Sink for DMatrix<bool> {
    fn set(&mut self, r: usize, c: usize, _: f64) {
        self[(r, c)] = true;
    }
}

/// Which frames stand in `reference`.
fn stance_of<const F: usize>(feet: &[FootTask; F]) -> [bool; F] {
    feet.map(|t| t == FootTask::Stance)
}

/// The data of one step: the state's terms, the reference's stance and (for a hard centre of
/// mass) its rows.
struct Step<'a, const NQ: usize, const NV: usize, const F: usize> {
    state: &'a WholeBodyState<NQ, NV, F>,
    stance: [bool; F],
    com: Option<(crate::nalgebra::SMatrix<f64, 3, NV>, Vector3<f64>)>,
}

/// The equality rows `A x + s = b`, `s = 0`: the dynamics, each frame's contact or zero force,
/// and the hard centre of mass.
fn equalities<const NQ: usize, const NV: usize, const F: usize>(
    l: &Layout,
    step: &Step<NQ, NV, F>,
    a: &mut impl Sink,
    b: &mut [f64],
) {
    let terms = &step.state.terms;
    // M q̈ − Σ J_kᵀ λ_k − Sᵀ τ_a = −n.
    for (r, b_r) in b.iter_mut().enumerate().take(l.nv) {
        for c in 0..l.nv {
            a.set(r, c, terms.mass_matrix[(r, c)]);
        }
        *b_r = -terms.nonlinear_effects[r];
    }
    for k in 0..l.f {
        let (j, drift) = foot_rows(terms, k);
        for i in 0..POINT {
            for r in 0..l.nv {
                a.set(r, l.lambda + POINT * k + i, -j[(i, r)]);
            }
            // A stance foot: J_k q̈ = −J̇_k v; any other frame: λ_k = 0.
            let row = l.feet + POINT * k + i;
            if step.stance[k] {
                for c in 0..l.nv {
                    a.set(row, c, j[(i, c)]);
                }
                b[row] = -drift[i];
            } else {
                a.set(row, l.lambda + POINT * k + i, 1.0);
                b[row] = 0.0;
            }
        }
    }
    for j in 0..l.nv - BASE_NV {
        a.set(BASE_NV + j, l.tau + j, -1.0);
    }
    if let Some((jc, bc)) = &step.com {
        for i in 0..POINT {
            for c in 0..l.nv {
                a.set(l.com + i, c, jc[(i, c)]);
            }
            b[l.com + i] = bc[i];
        }
    }
}

/// The cone rows: normal forces `f_z − f_min ≥ 0`, torque limits `τ_max ∓ τ ≥ 0` and the
/// friction cones `(μ f_z, f_x, f_y) ∈ SOC(3)`; a frame not in stance gets the constant,
/// strictly feasible slack `s = b` (1, or `(1, 0, 0)`).
fn inequalities<const NV: usize, const F: usize>(
    l: &Layout,
    settings: &WholeBodyQpSettings<NV>,
    stance: &[bool; F],
    a: &mut impl Sink,
    b: &mut [f64],
) {
    let (x, y, z) = (0, 1, 2);
    for (k, &standing) in stance.iter().enumerate() {
        let lam = l.lambda + POINT * k;
        let cone = l.cones + POINT * k;
        if standing {
            a.set(l.normal + k, lam + z, -1.0);
            b[l.normal + k] = -settings.min_normal_force;
            a.set(cone, lam + z, -settings.friction);
            a.set(cone + 1, lam + x, -1.0);
            a.set(cone + 2, lam + y, -1.0);
            b[cone..cone + POINT].fill(0.0);
        } else {
            b[l.normal + k] = 1.0;
            b[cone..cone + POINT].copy_from_slice(&[1.0, 0.0, 0.0]);
        }
    }
    let na = l.nv - BASE_NV;
    for j in 0..na {
        let limit = settings.torque_limit[BASE_NV + j];
        a.set(l.torque + j, l.tau + j, 1.0);
        a.set(l.torque + na + j, l.tau + j, -1.0);
        b[l.torque + j] = limit;
        b[l.torque + na + j] = limit;
    }
}

/// The cost `½ xᵀ P x + qᵀ x` (P's upper triangle): the tasks' `H` and `−g` on `q̈`, the
/// regularisations on `λ` and `τ_a`.
fn cost<const NV: usize>(
    l: &Layout,
    ls: &super::whole_body::TaskLeastSquares<NV>,
    settings: &WholeBodyQpSettings<NV>,
    p: &mut impl Sink,
    q: &mut [f64],
) {
    for (c, q_c) in q.iter_mut().enumerate().take(l.nv) {
        for r in 0..=c {
            p.set(r, c, ls.hessian[(r, c)]);
        }
        *q_c = -ls.gradient[c];
    }
    q[l.lambda..l.n].fill(0.0);
    for c in l.lambda..l.n {
        let w = if c < l.tau {
            settings.force_regularisation
        } else {
            settings.torque_regularisation
        };
        p.set(c, c, w);
    }
}

/// The problem's data, preallocated: `A`, `P` (dense values and pattern), `b`, `q`.
struct Data {
    a: Sparse,
    p: Sparse,
    b: Vec<f64>,
    q: Vec<f64>,
}

impl Data {
    /// The data of `l` with the patterns `a_mask` and `p_mask`, zero.
    fn new(l: &Layout, a_mask: &DMatrix<bool>, p_mask: &DMatrix<bool>) -> Self {
        Data {
            a: Sparse::new(a_mask),
            p: Sparse::new(p_mask),
            b: alloc::vec![0.0; l.m],
            q: alloc::vec![0.0; l.n],
        }
    }
}

/// The gains, weights and settings of a [`WholeBodyQp`].
#[derive(Clone, Copy)]
struct Law<const NV: usize> {
    gains: WholeBodyGains,
    weights: TaskWeights,
    settings: WholeBodyQpSettings<NV>,
}

impl<const NV: usize> Law<NV> {
    /// Writes the values of the step at `state` for `reference` into `data`.
    fn fill<const NQ: usize, const F: usize>(
        &self,
        l: &Layout,
        state: &WholeBodyState<NQ, NV, F>,
        reference: &WholeBodyReference<NQ, F>,
        data: &mut Data,
    ) {
        let hard = self.settings.hard_com;
        let ls = task_least_squares(state, reference, &self.gains, &self.weights, hard);
        let com = hard.then(|| com_task(state, &reference.com, &self.gains.com));
        let step = Step {
            state,
            stance: stance_of(&reference.feet),
            com,
        };
        data.a.dense.fill(0.0);
        equalities(l, &step, &mut data.a.dense, &mut data.b);
        inequalities(
            l,
            &self.settings,
            &step.stance,
            &mut data.a.dense,
            &mut data.b,
        );
        data.p.dense.fill(0.0);
        cost(l, &ls, &self.settings, &mut data.p.dense, &mut data.q);
        data.a.gather();
        data.p.gather();
    }

    /// The pattern of every entry a step can write: the union of the all-stance and
    /// no-stance patterns.
    fn patterns<const NQ: usize, const F: usize>(
        &self,
        l: &Layout,
        state: &WholeBodyState<NQ, NV, F>,
        reference: &WholeBodyReference<NQ, F>,
    ) -> (DMatrix<bool>, DMatrix<bool>) {
        let mut a_mask = DMatrix::from_element(l.m, l.n, false);
        let mut p_mask = DMatrix::from_element(l.n, l.n, false);
        let mut scratch = alloc::vec![0.0; l.m.max(l.n)];
        let hard = self.settings.hard_com;
        let ls = task_least_squares(state, reference, &self.gains, &self.weights, hard);
        cost(l, &ls, &self.settings, &mut p_mask, &mut scratch);
        for stance in [[true; F], [false; F]] {
            let com = hard.then(|| com_task(state, &reference.com, &self.gains.com));
            let step = Step { state, stance, com };
            equalities(l, &step, &mut a_mask, &mut scratch);
            inequalities(l, &self.settings, &stance, &mut a_mask, &mut scratch);
        }
        (a_mask, p_mask)
    }
}

/// Clarabel's settings: quiet, the iteration limit, and no presolve (it would forbid the
/// per-step data update).
fn solver_settings<const NV: usize>(settings: &WholeBodyQpSettings<NV>) -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        max_iter: settings.max_iterations,
        ..DefaultSettings::default()
    }
}

impl<const NQ: usize, const NV: usize, const F: usize> WholeBodyQp<NQ, NV, F> {
    /// The QP with `gains`, `weights` and `settings`, set up (its sparsity fixed, its data
    /// scaled by Clarabel's equilibration) at a typical `state` and `reference` (e.g. the
    /// nominal stance). Fails, naming the value, on a gain, weight or setting their
    /// `validated` refuses, or on a model that is not a floating base. (The problem's
    /// dimensions, which Clarabel asserts, follow from `NV` and `F` alone.)
    pub fn new(
        state: &WholeBodyState<NQ, NV, F>,
        reference: &WholeBodyReference<NQ, F>,
        gains: WholeBodyGains,
        weights: TaskWeights,
        settings: WholeBodyQpSettings<NV>,
    ) -> Result<Self, Error> {
        check_floating::<NQ, NV>("whole-body QP")?;
        let law = Law {
            gains: gains.validated()?,
            weights: weights.validated()?,
            settings: settings.validated()?,
        };
        let layout = Layout::new(NV, F, settings.hard_com);
        let (a_mask, p_mask) = law.patterns(&layout, state, reference);
        let mut data = Data::new(&layout, &a_mask, &p_mask);
        law.fill(&layout, state, reference, &mut data);
        let solver = DefaultSolver::new(
            &data.p.csc(),
            &data.q,
            &data.a.csc(),
            &data.b,
            &layout.cones(),
            solver_settings(&law.settings),
        );
        Ok(WholeBodyQp {
            law,
            layout,
            solver,
            data,
            report: QpReport {
                iterations: 0,
                solve_time: 0.0,
                status: SolverStatus::Unsolved,
            },
        })
    }

    /// How the last [`control`](WholeBodyController::control) call's solve went.
    pub fn report(&self) -> QpReport {
        self.report
    }

    /// The settings.
    pub fn settings(&self) -> &WholeBodyQpSettings<NV> {
        &self.law.settings
    }

    /// Writes this step's values into the preallocated data and hands them to the solver.
    fn load(
        &mut self,
        state: &WholeBodyState<NQ, NV, F>,
        reference: &WholeBodyReference<NQ, F>,
    ) -> Result<(), Error> {
        self.law
            .fill(&self.layout, state, reference, &mut self.data);
        let refused = |e: clarabel::solver::DataUpdateError| {
            control_error(format!(
                "whole-body QP: Clarabel refused the data update: {e}"
            ))
        };
        let d = &self.data;
        self.solver.update_P(&d.p.values).map_err(refused)?;
        self.solver.update_A(&d.a.values).map_err(refused)?;
        self.solver.update_q(&d.q).map_err(refused)?;
        self.solver.update_b(&d.b).map_err(refused)
    }
}

impl<const NQ: usize, const NV: usize, const F: usize> WholeBodyController<NQ, NV, F>
    for WholeBodyQp<NQ, NV, F>
{
    /// Fails (never a NaN) if the QP is infeasible (the status names which), if Clarabel
    /// stops without a solution (iteration limit, numerical trouble), or on a non-finite
    /// state or solution.
    fn control(
        &mut self,
        state: &WholeBodyState<NQ, NV, F>,
        reference: &WholeBodyReference<NQ, F>,
    ) -> Result<WholeBodyCommand<NV, F>, Error> {
        self.load(state, reference)?;
        let clock = std::time::Instant::now();
        self.solver.solve();
        let solve_time = clock.elapsed().as_secs_f64();
        let solution = &self.solver.solution;
        self.report = QpReport {
            iterations: solution.iterations,
            solve_time,
            status: solution.status,
        };
        let l = &self.layout;
        let x = &solution.x;
        match solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved
                if x.iter().all(|v| v.is_finite()) => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(control_error(format!(
                    "whole-body QP infeasible ({:?}): no stance forces inside the friction \
                     cones (μ = {}, f_z ≥ {} N) with efforts within their limits satisfy the \
                     dynamics{}",
                    solution.status,
                    self.law.settings.friction,
                    self.law.settings.min_normal_force,
                    if self.law.settings.hard_com {
                        " and the requested centre-of-mass acceleration"
                    } else {
                        ""
                    }
                )))
            }
            status => {
                return Err(control_error(format!(
                    "whole-body QP: no solution ({status:?} after {} iterations)",
                    solution.iterations
                )))
            }
        }
        let mut tau = SVector::<f64, NV>::zeros();
        for j in 0..NV - BASE_NV {
            tau[BASE_NV + j] = x[l.tau + j];
        }
        let stance = stance_of(&reference.feet);
        let forces = core::array::from_fn(|k| {
            let f = Vector3::from_fn(|i, _| x[l.lambda + POINT * k + i]);
            if stance[k] {
                f
            } else {
                Vector3::zeros()
            }
        });
        Ok(WholeBodyCommand {
            tau,
            qdd: SVector::from_fn(|i, _| x[i]),
            forces,
        })
    }
}
