//! The CSV format of identification samples, so a robot's own logs can be identified.
//!
//! One header line, then one line per sample, comma-separated; blank lines and lines
//! starting with `#` are skipped anywhere. The header names the columns, in any order:
//! - `t`: the time (s), increasing;
//! - `q_<joint>`, `qd_<joint>`, `tau_<joint>` for every joint (its name in the model): the
//!   position (rad or m), velocity and effort (N·m or N);
//! - optionally `qdd_<joint>` for every joint (all or none): measured accelerations;
//!   without them [`identify`](super::identify) differentiates the velocities.
//!
//! Every value is a finite decimal number (Rust's `f64` syntax, e.g. `-1.5e-3`). Any other
//! column, a missing or duplicate one, a line with another number of fields than the
//! header, or a value that is not a finite number is an error naming the line (1-based) and,
//! for a value, the column (1-based) and its header name.
//!
//! ```
//! use dynctl_runtime::identification::{parse_samples, samples_to_csv};
//! let text = "t,q_a,qd_a,tau_a\n0,0.1,0,1.5\n0.01,0.1,0.2,1.6\n";
//! let s = parse_samples::<1>(text, &["a"]).unwrap();
//! assert_eq!((s.len(), s.tau[1][0]), (2, 1.6));
//! assert_eq!(parse_samples::<1>(&samples_to_csv(&s, &["a"]), &["a"]).unwrap(), s);
//! let bad = parse_samples::<1>("t,q_a,qd_a,tau_a\n0,0.1,x,1\n", &["a"]).unwrap_err();
//! assert_eq!(bad.to_string(), "line 2, column 3 (`qd_a`): `x` is not a number");
//! ```

use super::Samples;
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

const QUANTITIES: [&str; 4] = ["q", "qd", "qdd", "tau"];
const QDD: usize = 2;

fn fail(message: String) -> Error {
    Error::new(ErrorKind::Identification, message)
}

/// Where each quantity of each joint is: `columns[quantity][joint]`, and the time's column.
struct Layout<const N: usize> {
    time: usize,
    columns: [[Option<usize>; N]; 4],
    fields: usize,
}

fn layout<const N: usize>(
    line: usize,
    header: &str,
    joints: &[&str; N],
) -> Result<Layout<N>, Error> {
    let mut out = Layout {
        time: usize::MAX,
        columns: [[None; N]; 4],
        fields: 0,
    };
    for (c, name) in header.split(',').map(str::trim).enumerate() {
        out.fields += 1;
        let at = || alloc::format!("line {line}, column {}", c + 1);
        let slot = if name == "t" {
            if out.time != usize::MAX {
                return Err(fail(alloc::format!("{}: duplicate column `t`", at())));
            }
            out.time = c;
            continue;
        } else {
            QUANTITIES.iter().enumerate().find_map(|(qi, q)| {
                let joint = name.strip_prefix(q)?.strip_prefix('_')?;
                let j = joints.iter().position(|n| *n == joint)?;
                Some((qi, j))
            })
        };
        let Some((qi, j)) = slot else {
            return Err(fail(alloc::format!(
                "{}: unknown column `{name}` (expected t and q_, qd_, tau_ and optionally qdd_ \
                 followed by a joint name: {})",
                at(),
                joints.join(", ")
            )));
        };
        if out.columns[qi][j].replace(c).is_some() {
            return Err(fail(alloc::format!("{}: duplicate column `{name}`", at())));
        }
    }
    if out.time == usize::MAX {
        return Err(fail(alloc::format!("line {line}: no column `t`")));
    }
    let any_qdd = out.columns[QDD].iter().any(Option::is_some);
    for (qi, q) in QUANTITIES.iter().enumerate() {
        if qi == QDD && !any_qdd {
            continue;
        }
        if let Some(j) = (0..N).find(|&j| out.columns[qi][j].is_none()) {
            return Err(fail(alloc::format!(
                "line {line}: no column `{q}_{}`{}",
                joints[j],
                if qi == QDD {
                    " (qdd_ columns are all or none)"
                } else {
                    ""
                }
            )));
        }
    }
    Ok(out)
}

/// Parses samples in the CSV format of this module; `joints` are the model's joint names in
/// its order (e.g. `RobotModel::joint_names`).
pub fn parse_samples<const N: usize>(text: &str, joints: &[&str; N]) -> Result<Samples<N>, Error> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hl, header) = lines
        .next()
        .ok_or_else(|| fail("the CSV has no header line".into()))?;
    let lay = layout(hl, header, joints)?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut s = Samples {
        qdd: lay.columns[QDD][0].map(|_| Vec::new()),
        ..Samples::default()
    };
    let mut values = alloc::vec![0.0; lay.fields];
    for (line, text) in lines {
        let mut count = 0;
        for (c, field) in text.split(',').enumerate() {
            count += 1;
            if c >= lay.fields {
                continue;
            }
            let field = field.trim();
            values[c] = match field.parse::<f64>() {
                Ok(x) if x.is_finite() => x,
                _ => {
                    return Err(fail(alloc::format!(
                        "line {line}, column {} (`{}`): `{field}` is not a {}",
                        c + 1,
                        names[c],
                        if field.parse::<f64>().is_ok() {
                            "finite number"
                        } else {
                            "number"
                        }
                    )))
                }
            };
        }
        if count != lay.fields {
            return Err(fail(alloc::format!(
                "line {line}: {count} fields, the header has {}",
                lay.fields
            )));
        }
        let t = values[lay.time];
        if let Some(&prev) = s.t.last() {
            if t <= prev {
                return Err(fail(alloc::format!(
                    "line {line}, column {} (`t`): time {t} does not follow {prev}",
                    lay.time + 1
                )));
            }
        }
        s.t.push(t);
        let get = |qi: usize| -> SVector<f64, N> {
            SVector::from_fn(|j, _| lay.columns[qi][j].map_or(0.0, |c| values[c]))
        };
        s.q.push(get(0));
        s.qd.push(get(1));
        if let Some(a) = s.qdd.as_mut() {
            a.push(get(QDD));
        }
        s.tau.push(get(3));
    }
    Ok(s)
}

/// Reads samples from a CSV file ([`parse_samples`]); errors name the file.
pub fn read_samples<const N: usize>(
    path: impl AsRef<std::path::Path>,
    joints: &[&str; N],
) -> Result<Samples<N>, Error> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| fail(alloc::format!("{}: {e}", path.display())))?;
    parse_samples(&text, joints).map_err(|e| fail(alloc::format!("{}: {e}", path.display())))
}

/// The samples as CSV in this module's format (values printed so that they parse back to the
/// same `f64`; `qdd_` columns when the samples have accelerations; lines up to the
/// shortest of the sample vectors).
pub fn samples_to_csv<const N: usize>(s: &Samples<N>, joints: &[&str; N]) -> String {
    let mut out = String::from("t");
    let quantities: Vec<usize> = (0..4).filter(|&q| q != QDD || s.qdd.is_some()).collect();
    for &q in &quantities {
        for j in joints {
            let _ = write!(out, ",{}_{j}", QUANTITIES[q]);
        }
    }
    out.push('\n');
    let acc = s.qdd.as_deref().unwrap_or_default();
    let n = [s.q.len(), s.qd.len(), s.tau.len()]
        .into_iter()
        .fold(s.t.len(), usize::min)
        .min(if s.qdd.is_some() {
            acc.len()
        } else {
            usize::MAX
        });
    for (k, t) in s.t.iter().enumerate().take(n) {
        let _ = write!(out, "{t}");
        for &q in &quantities {
            let v = match q {
                0 => &s.q[k],
                1 => &s.qd[k],
                3 => &s.tau[k],
                _ => &acc[k],
            };
            for x in v.iter() {
                let _ = write!(out, ",{x}");
            }
        }
        out.push('\n');
    }
    out
}
