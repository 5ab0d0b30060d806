//! Shared helpers of the cross-crate tests: a seeded random-number generator for reproducible
//! random states, relative-error measures, a table of worst errors, and the locations of the
//! workspace's files and Python interpreter.
//!
//! ```
//! use dynctl_tests::{rel_err, Rng};
//! let mut rng = Rng::new(7);
//! let x: Vec<f64> = (0..4).map(|_| rng.normal()).collect();
//! let y: Vec<f64> = x.iter().map(|v| v * (1.0 + 1e-12)).collect();
//! assert!(rel_err(&y, &x, 1e-12) < 1e-11);
//! assert_eq!(Rng::new(7).normal(), x[0]);
//! ```
#![warn(missing_docs)]

use std::collections::BTreeMap;
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::path::{Path, PathBuf};

use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{FloatingModel, GenericFloatingModel, Model};
use dynctl_test_dispatch::{Arguments, FloatingArguments};

/// The tests' seeded generator ([`dynctl_test_rng::Rng`], whose methods it has through
/// `Deref`) with one more draw that needs dynctl's types: [`configuration`](Self::configuration).
#[derive(Clone, Debug)]
pub struct Rng(dynctl_test_rng::Rng);

impl Rng {
    /// A generator seeded with `seed` (the same sequence as `dynctl_test_rng::Rng::new(seed)`).
    pub fn new(seed: u64) -> Self {
        Rng(dynctl_test_rng::Rng::new(seed))
    }

    /// A random configuration of `model`: each joint uniform within its position limits when
    /// the model gives finite ones, otherwise uniform in `[−π, π]` (rad or m).
    pub fn configuration(&mut self, model: &Model) -> Vec<f64> {
        configuration(&mut self.0, model)
    }

    /// Random arguments of a fixed-base `model` for the registry's dispatchers: the
    /// configuration of [`configuration`](Self::configuration), then standard-normal `q̇`, `q̈`
    /// and `τ`, drawn in that order.
    pub fn arguments<const N: usize>(&mut self, model: &Model) -> Arguments<f64, N> {
        Arguments {
            q: SVector::from_column_slice(&self.configuration(model)),
            qd: SVector::from_column_slice(&self.normal_vec(N)),
            qdd: SVector::from_column_slice(&self.normal_vec(N)),
            tau: SVector::from_column_slice(&self.normal_vec(N)),
        }
    }

    /// A random state of a floating-base `model`: the configuration of
    /// [`FloatingModel::random_configuration`] with the base in the box `[−1, 1]³` (from `NV`
    /// uniform numbers), then standard-normal `v`, `a` and `τ`, drawn in that order.
    pub fn floating_arguments<const NQ: usize, const NV: usize>(
        &mut self,
        model: &impl FloatingModel<NQ, NV>,
    ) -> FloatingArguments<f64, NQ, NV> {
        let u = SVector::<f64, NV>::from_fn(|_, _| self.uniform(0.0, 1.0));
        let mut v = || SVector::<f64, NV>::from_column_slice(&self.normal_vec(NV));
        let q = model.random_configuration(&u, [-1.0; 3], [1.0; 3]);
        FloatingArguments {
            q,
            v: v(),
            a: v(),
            tau: v(),
        }
    }
}

impl Deref for Rng {
    type Target = dynctl_test_rng::Rng;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl DerefMut for Rng {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.0
    }
}

/// The run-time model of the description `file` (relative to the workspace root) on a
/// free-flying base (`ParseOptions::floating_base`), as `GenericFloatingModel<NQ, NV>`.
///
/// # Panics
/// When the file does not load or its sizes are not `NQ`, `NV`, naming the file.
pub fn floating_model<const NQ: usize, const NV: usize>(
    file: &str,
) -> GenericFloatingModel<NQ, NV> {
    let options = ParseOptions {
        floating_base: true,
        ..ParseOptions::DEFAULT
    };
    let model = load_model_with(workspace_path(file), options)
        .unwrap_or_else(|e| panic!("{file}: {e}"))
        .model;
    GenericFloatingModel::new(model).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// A random configuration of `model` drawn from `rng` (see [`Rng::configuration`]).
pub fn configuration(rng: &mut dynctl_test_rng::Rng, model: &Model) -> Vec<f64> {
    model
        .joints
        .iter()
        .map(|j| match j.limits {
            Some(l) if l.lower.is_finite() && l.upper.is_finite() && l.upper > l.lower => {
                rng.uniform(l.lower, l.upper)
            }
            _ => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
        })
        .collect()
}

/// Frobenius (Euclidean) norm of a slice of matrix or vector entries.
pub fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Relative error of `actual` against `expected`: `‖actual − expected‖ / max(‖expected‖, floor)`
/// with the Frobenius norm over all entries (the error relative to the matrix norm, not
/// entrywise). `floor` keeps a quantity that is zero (say the gravity torque of a vertical
/// axis) from dividing by zero; below it the measure is an absolute error. `NaN` entries give
/// `NaN`, and slices of different lengths give `+∞`, so a comparison `err < tol` fails.
pub fn rel_err(actual: &[f64], expected: &[f64], floor: f64) -> f64 {
    if actual.len() != expected.len() {
        return f64::INFINITY;
    }
    let diff: f64 = actual
        .iter()
        .zip(expected)
        .map(|(a, e)| (a - e) * (a - e))
        .sum::<f64>()
        .sqrt();
    diff / norm(expected).max(floor)
}

/// The worst value recorded per (row, column) pair, printed as a table: e.g. the worst relative
/// error per robot (rows) and quantity (columns). Rows and columns keep their first-recorded
/// order. A `NaN` recorded is kept (it is worse than any number).
#[derive(Clone, Debug, Default)]
pub struct WorstTable {
    rows: Vec<String>,
    cols: Vec<String>,
    cells: BTreeMap<(usize, usize), f64>,
    notes: BTreeMap<usize, String>,
}

impl WorstTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    fn index(list: &mut Vec<String>, name: &str) -> usize {
        match list.iter().position(|n| n == name) {
            Some(i) => i,
            None => {
                list.push(name.to_owned());
                list.len() - 1
            }
        }
    }

    /// Records `value` in cell (`row`, `col`), keeping the worst (largest, or `NaN`).
    pub fn record(&mut self, row: &str, col: &str, value: f64) {
        let key = (
            Self::index(&mut self.rows, row),
            Self::index(&mut self.cols, col),
        );
        let cell = self.cells.entry(key).or_insert(value);
        if value.is_nan() || *cell < value {
            *cell = value;
        }
    }

    /// Adds a row with a note instead of values (e.g. why a robot was not compared); the note
    /// is printed after the row's values.
    pub fn note(&mut self, row: &str, note: impl Into<String>) {
        let r = Self::index(&mut self.rows, row);
        self.notes.insert(r, note.into());
    }

    /// The worst value in a cell, if any was recorded.
    pub fn worst(&self, row: &str, col: &str) -> Option<f64> {
        let r = self.rows.iter().position(|n| n == row)?;
        let c = self.cols.iter().position(|n| n == col)?;
        self.cells.get(&(r, c)).copied()
    }

    /// Every cell whose worst value is not below `tol` (or is `NaN`), as (row, column, value).
    pub fn above(&self, tol: f64) -> Vec<(String, String, f64)> {
        self.cells
            .iter()
            .filter(|(_, v)| v.is_nan() || **v >= tol)
            .map(|(&(r, c), &v)| (self.rows[r].clone(), self.cols[c].clone(), v))
            .collect()
    }
}

impl fmt::Display for WorstTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w0 = self.rows.iter().map(String::len).max().unwrap_or(0).max(5);
        write!(f, "{:w0$}", "")?;
        let widths: Vec<usize> = self.cols.iter().map(|c| c.len().max(8)).collect();
        for (c, w) in self.cols.iter().zip(&widths) {
            write!(f, "  {c:>w$}")?;
        }
        writeln!(f)?;
        for (r, row) in self.rows.iter().enumerate() {
            write!(f, "{row:w0$}")?;
            for (c, w) in widths.iter().enumerate() {
                match self.cells.get(&(r, c)) {
                    Some(v) => write!(f, "  {v:>w$.1e}")?,
                    None => write!(f, "  {:>w$}", "-")?,
                }
            }
            if let Some(n) = self.notes.get(&r) {
                write!(f, "  {n}")?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

/// The workspace root (the parent of this crate's directory), from `CARGO_MANIFEST_DIR` at
/// compile time.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests crate lives inside the workspace")
        .to_path_buf()
}

/// A path relative to the workspace root, e.g. `workspace_path("robots/ur5.urdf")`.
pub fn workspace_path(rel: impl AsRef<Path>) -> PathBuf {
    workspace_root().join(rel)
}

/// The Python interpreter of the tests that compare with Pinocchio: `$DYNCTL_PYTHON` if set,
/// else `<workspace>/.venv/bin/python` (made by `scripts/setup-python.sh`). An error message
/// saying what to run when neither exists.
pub fn python() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os("DYNCTL_PYTHON") {
        let p = PathBuf::from(p);
        return if p.exists() {
            Ok(p)
        } else {
            Err(format!(
                "DYNCTL_PYTHON is set to {}, which does not exist; unset it or run \
                 scripts/setup-python.sh to create .venv",
                p.display()
            ))
        };
    }
    let venv = workspace_path(".venv/bin/python");
    if venv.exists() {
        Ok(venv)
    } else {
        Err(format!(
            "no Python for the Pinocchio reference: {} does not exist and DYNCTL_PYTHON is not \
             set; run `bash scripts/setup-python.sh` from the workspace root",
            venv.display()
        ))
    }
}

/// Whether two base parameters' names (`ZZ2 + 0.180625·m3 − MX4`) are the same combination:
/// the same terms, each coefficient equal to the six significant digits it is printed with up to
/// one unit of the last (the printed rounding of two values an ulp apart can differ there).
pub fn same_combination(a: &str, b: &str) -> bool {
    let (ta, tb): (Vec<&str>, Vec<&str>) = (a.split(' ').collect(), b.split(' ').collect());
    ta.len() == tb.len()
        && ta.iter().zip(&tb).all(|(x, y)| {
            x == y
                || match (x.split_once('·'), y.split_once('·')) {
                    (Some((cx, nx)), Some((cy, ny))) => {
                        let (cx, cy): (f64, f64) = (
                            cx.parse().unwrap_or(f64::NAN),
                            cy.parse().unwrap_or(f64::NAN),
                        );
                        nx == ny && (cx - cy).abs() <= PRINTED_DIGIT * cx.abs().max(cy.abs())
                    }
                    _ => false,
                }
        })
}

/// One unit of the sixth significant digit of a printed coefficient, relative (at most 1e-5,
/// for a leading 1).
const PRINTED_DIGIT: f64 = 1e-5;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configuration_respects_the_limits() {
        use dynctl_runtime::JointLimits;
        let mut model = dynctl_runtime::model::examples::planar_2r();
        model.joints[0].limits = Some(JointLimits {
            lower: 0.5,
            upper: 0.6,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        });
        model.joints[1].limits = None;
        let mut rng = Rng::new(9);
        let draws: Vec<Vec<f64>> = (0..1000).map(|_| rng.configuration(&model)).collect();
        assert!(draws
            .iter()
            .all(|q| q.len() == 2 && (0.5..0.6).contains(&q[0])));
        let pi = std::f64::consts::PI;
        assert!(draws.iter().all(|q| (-pi..pi).contains(&q[1])));
        assert!(draws.iter().any(|q| q[1] < -3.0) && draws.iter().any(|q| q[1] > 3.0));
        assert_eq!(Rng::new(9).configuration(&model), draws[0]);
    }

    #[test]
    fn rel_err_is_relative_to_the_norm() {
        assert_eq!(rel_err(&[3.0, 4.0], &[3.0, 4.0], 1e-12), 0.0);
        assert!((rel_err(&[3.0, 4.5], &[3.0, 4.0], 1e-12) - 0.1).abs() < 1e-15);
        // Below the floor it is an absolute error.
        assert!((rel_err(&[1e-3], &[0.0], 1.0) - 1e-3).abs() < 1e-18);
        assert!(rel_err(&[f64::NAN], &[1.0], 1.0).is_nan());
        assert_eq!(rel_err(&[1.0], &[1.0, 2.0], 1.0), f64::INFINITY);
    }

    #[test]
    fn table_keeps_the_worst() {
        let mut t = WorstTable::new();
        t.record("ur5", "M", 1e-15);
        t.record("ur5", "M", 1e-13);
        t.record("ur5", "M", 1e-14);
        t.record("panda", "J", f64::NAN);
        t.record("panda", "J", 1.0);
        assert_eq!(t.worst("ur5", "M"), Some(1e-13));
        assert!(t.worst("panda", "J").unwrap().is_nan());
        assert_eq!(t.above(1e-9).len(), 1);
        let s = t.to_string();
        assert!(s.contains("ur5") && s.contains("1.0e-13"), "{s}");
    }
}
