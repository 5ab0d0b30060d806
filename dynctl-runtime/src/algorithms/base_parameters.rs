//! Base (identifiable) inertial parameters, found numerically.
//!
//! Some of the `P = 10 N` standard parameters have no effect on the joint efforts (the mass of
//! a body on a vertical first axis, say), and others act only in fixed combinations (a distal
//! mass and the proximal inertia it loads). The regressor `Y` stacked over generic states has
//! rank `B < P`: [`BaseParameters::of`] finds, in parameter order, the columns of `Y` that are
//! independent of the columns before them (Gram–Schmidt with reorthogonalisation; a column is
//! dependent when what is left of it after projection is below [`DEPENDENT_TOL`] of its norm,
//! zero when its norm is below [`ZERO_TOL`] of the largest column's)
//! and expresses every dependent column in the independent ones, `Y_d = Y_I β`. Then
//! `Y π = Y_I (π_I + β π_d)`: the base regressor is `Y_b = Y_I` and the base parameters are
//! `π_b = π_I + β π_d = K π`. The order (body by body from the base, `m` first) makes each
//! base parameter a standard parameter of the more proximal body plus the distal ones it
//! absorbs, as in the classical regrouping (Gautier & Khalil).

use crate::algorithms::{joint_torque_regressor, parameter_count, Columns, BODY_PARAMETERS};
use crate::model::{free_flyer, JointKind, Model};
use crate::seeded::SplitMix;
use crate::Dynamic;
use alloc::format;

/// A map coefficient this close to ±1 prints as the bare parameter name (`+ m3`, not
/// `+ 1.000·m3`): the map's entries come from an SVD and carry rounding of this order.
const UNIT_COEFFICIENT: f64 = 1e-9;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

/// A column is dependent when the norm of what remains of it after projection on the
/// independent columns before it is below this fraction of its own norm. Rounding leaves
/// about 1e-15 of a dependent column; an independent one of a regressor over random states
/// keeps far more than 1e-8 unless the robot's geometry nearly hides it (then identification
/// could not see it either).
pub const DEPENDENT_TOL: f64 = 1e-8;

/// A column whose norm is below this fraction of the largest column's norm is zero: what is
/// left of an identically zero column is rounding of the terms that cancel in it (about 1e-15
/// of the others), and no parameter of a real robot acts eleven orders of magnitude below the
/// strongest.
pub const ZERO_TOL: f64 = 1e-11;

/// Coefficients of the combinations smaller than this are rounding and are dropped: a true
/// coefficient is 1 or a product of the model's lengths, far larger.
const COEFFICIENT_ZERO: f64 = 1e-11;

/// Random states stacked per parameter: `STATES_PER_PARAMETER · 10` states of NV rows each,
/// i.e. three rows per parameter.
const STATES_PER_PARAMETER: usize = 3;

/// The seed of the sample states (fixed, so that the base parameters of a model are
/// reproducible).
const SEED: u64 = 0x0B45_E9A8_A3E7_E125;

/// The base parameters of a model: which standard parameters they start from, the map
/// `π_b = K π` and readable names.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// P, the standard parameters (π's length).
    params: usize,
    independent: Vec<usize>,
    /// K, B × P, row-major.
    map: Vec<f64>,
    names: Vec<String>,
    /// The smallest relative residual of an independent column and the largest of a dependent
    /// one: how clear the rank decision was.
    gap: (f64, f64),
}

impl BaseParameters {
    /// Computes the base parameters of `model` from its regressor stacked over
    /// `3 · 10` seeded random states (see the module docs). On a free-flying base π starts
    /// with the base body's ten parameters and the states move the base too (a random pose,
    /// twist and acceleration).
    pub fn of(model: &Model) -> Self {
        let p = parameter_count(model);
        let w = stacked_regressor(model);
        let rows = w.len() / p.max(1);
        let split = split_columns(&w, rows, p);
        let b = split.independent.len();
        let mut map = vec![0.0; b * p];
        for (row, &k) in split.independent.iter().enumerate() {
            map[row * p + k] = 1.0;
        }
        for (d, beta) in &split.dependent {
            for (row, &x) in beta.iter().enumerate() {
                if x.abs() >= COEFFICIENT_ZERO {
                    map[row * p + d] = x;
                }
            }
        }
        let names = combination_names(model, &split.independent, &map);
        BaseParameters {
            params: p,
            independent: split.independent,
            map,
            names,
            gap: split.gap,
        }
    }

    /// The number of base parameters B.
    pub fn count(&self) -> usize {
        self.independent.len()
    }

    /// The standard parameter (index into π) of each base parameter, ascending: the
    /// regressor's independent columns.
    pub fn independent(&self) -> &[usize] {
        &self.independent
    }

    /// `K[b, k]`: how much standard parameter `k` enters base parameter `b`.
    pub fn coefficient(&self, b: usize, k: usize) -> f64 {
        self.map[b * self.params + k]
    }

    /// `K`, B × P, row-major.
    pub fn map(&self) -> &[f64] {
        &self.map
    }

    /// `π_b = K π` (`pi` has P entries: [`parameter_count`]).
    pub fn apply(&self, pi: &[f64]) -> Vec<f64> {
        let p = self.params;
        (0..self.count())
            .map(|b| (0..p).map(|k| self.map[b * p + k] * pi[k]).sum())
            .collect()
    }

    /// Each base parameter as its combination of standard parameters, e.g.
    /// `ZZ2 + 0.180625·m3` ([`standard_names`]).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The smallest relative residual of an independent column and the largest of a
    /// dependent one (see [`DEPENDENT_TOL`]): a wide gap means a clear rank.
    pub fn rank_gap(&self) -> (f64, f64) {
        self.gap
    }
}

/// The standard names of the parameters of `model`: per body `j` (1-based joint order)
/// `m{j} MX{j} MY{j} MZ{j} XX{j} XY{j} YY{j} XZ{j} YZ{j} ZZ{j}` (mass, first moments `m c`,
/// inertia about the body frame origin), in π's order; a free-flying base is body 0, first.
pub fn standard_names(model: &Model) -> Vec<String> {
    const STEMS: [&str; BODY_PARAMETERS] =
        ["m", "MX", "MY", "MZ", "XX", "XY", "YY", "XZ", "YZ", "ZZ"];
    let first = usize::from(!model.is_floating());
    (first..=model.dof())
        .flat_map(|j| STEMS.iter().map(move |s| format!("{s}{j}")))
        .collect()
}

/// The box the base position of the sample states is drawn in (m): the base parameters do
/// not depend on where the base is, any box will do.
const BASE_BOX: ([f64; 3], [f64; 3]) = ([-1.0; 3], [1.0; 3]);

/// The regressor at the seeded random states, one column-major `(states · nv) × P` block per
/// column: `w[k * rows + r]`.
fn stacked_regressor(model: &Model) -> Vec<f64> {
    let (n, p) = (model.nv(), parameter_count(model));
    let states = STATES_PER_PARAMETER * BODY_PARAMETERS;
    let rows = states * n;
    let mut w = vec![0.0; rows * p];
    let mut rng = SplitMix(SEED);
    let mut y = vec![0.0; n * p];
    for s in 0..states {
        let base = model.is_floating().then(|| {
            let u = core::array::from_fn(|_| rng.uniform(0.0, 1.0));
            free_flyer::random_configuration(u, BASE_BOX.0, BASE_BOX.1)
        });
        let base = base.iter().flat_map(|b| b.iter().copied());
        let joints = model.joints.iter().map(|j| match (j.kind, j.limits) {
            (JointKind::Prismatic, Some(l)) if l.lower.is_finite() && l.upper > l.lower => {
                rng.uniform(l.lower, l.upper.min(l.lower + 2.0))
            }
            (JointKind::Prismatic, _) => rng.uniform(-1.0, 1.0),
            (JointKind::Revolute, _) => rng.uniform(-core::f64::consts::PI, core::f64::consts::PI),
        });
        let q: Vec<f64> = base.chain(joints).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let g = model.gravity;
        joint_torque_regressor::<f64, Dynamic>(model, &q, &qd, &qdd, g, Columns::All, &mut y);
        for k in 0..p {
            w[k * rows + s * n..k * rows + (s + 1) * n].copy_from_slice(&y[k * n..(k + 1) * n]);
        }
    }
    w
}

/// The outcome of [`split_columns`].
struct Split {
    independent: Vec<usize>,
    /// Each dependent column and its coefficients on the independent columns found before it
    /// (`β`, as many as there were then).
    dependent: Vec<(usize, Vec<f64>)>,
    gap: (f64, f64),
}

/// Gram–Schmidt over the columns in order (two projection passes each): independent columns
/// extend the orthonormal basis `Q` and the triangular `R`; a dependent column's projection
/// coefficients `c` give `β = R⁻¹ c`.
fn split_columns(w: &[f64], rows: usize, p: usize) -> Split {
    let mut basis: Vec<Vec<f64>> = Vec::new();
    // r[j] = column j of R (its first j + 1 entries).
    let mut r: Vec<Vec<f64>> = Vec::new();
    let scale = (0..p)
        .map(|k| norm(&w[k * rows..(k + 1) * rows]))
        .fold(0.0, f64::max);
    let mut out = Split {
        independent: Vec::new(),
        dependent: Vec::new(),
        gap: (f64::INFINITY, 0.0),
    };
    for k in 0..p {
        let mut v = w[k * rows..(k + 1) * rows].to_vec();
        let norm0 = norm(&v);
        let mut c = vec![0.0; basis.len()];
        for _pass in 0..2 {
            for (j, b) in basis.iter().enumerate() {
                let d = dot(b, &v);
                c[j] += d;
                v.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
        }
        let res = norm(&v);
        let rel = if norm0 > 0.0 { res / norm0 } else { 0.0 };
        if norm0 > ZERO_TOL * scale && rel > DEPENDENT_TOL {
            out.gap.0 = out.gap.0.min(rel);
            v.iter_mut().for_each(|x| *x /= res);
            basis.push(v);
            c.push(res);
            r.push(c);
            out.independent.push(k);
        } else {
            if norm0 > ZERO_TOL * scale {
                out.gap.1 = out.gap.1.max(rel);
            }
            out.dependent.push((k, back_substitute(&r, &c)));
        }
    }
    out
}

/// Solves `R β = c` for the upper-triangular `R` given by columns (`r[j][i]`, `i ≤ j`).
fn back_substitute(r: &[Vec<f64>], c: &[f64]) -> Vec<f64> {
    let m = c.len();
    let mut beta = c.to_vec();
    for j in (0..m).rev() {
        beta[j] /= r[j][j];
        for i in 0..j {
            beta[i] -= r[j][i] * beta[j];
        }
    }
    beta
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    libm::sqrt(dot(a, a))
}

/// `ZZ2 + 0.180625·m3 − XX3` style names from the rows of `K`.
fn combination_names(model: &Model, independent: &[usize], map: &[f64]) -> Vec<String> {
    let std = standard_names(model);
    let p = std.len();
    independent
        .iter()
        .enumerate()
        .map(|(b, &k)| {
            let mut s = std[k].clone();
            for (d, name) in std.iter().enumerate() {
                let x = map[b * p + d];
                if d == k || x == 0.0 {
                    continue;
                }
                let sign = if x < 0.0 { " − " } else { " + " };
                s.push_str(sign);
                if libm::fabs(libm::fabs(x) - 1.0) > UNIT_COEFFICIENT {
                    s.push_str(&coefficient_text(libm::fabs(x)));
                    s.push('·');
                }
                s.push_str(name);
            }
            s
        })
        .collect()
}

/// A positive coefficient with six significant digits, trailing zeros trimmed.
fn coefficient_text(x: f64) -> String {
    let digits = (5.0 - libm::floor(libm::log10(x))).clamp(0.0, 15.0) as usize;
    let t = format!("{x:.digits$}");
    match t.contains('.') {
        true => String::from(t.trim_end_matches('0').trim_end_matches('.')),
        false => t,
    }
}
