//! SVG plots of a [`Record`]: tracking error and efforts against time (feature `plot`).
//!
//! Drawn with plotters' SVG backend, which writes text as SVG `<text>` elements: no system
//! fonts are needed, the viewer renders the labels.

use super::Record;
use crate::{Error, ErrorKind};
use alloc::string::{String, ToString};
use core::fmt;
use plotters::prelude::*;
use std::path::Path;

/// A `[lo, hi]` range covering `values`, padded by 5 % (and never empty).
fn value_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * (1.0 + hi.abs().max(lo.abs())));
    (lo - pad, hi + pad)
}

/// One panel: a line per series `series(k, i)` for `i < count`, against `record.t`.
fn panel<const N: usize, DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    record: &Record<N>,
    caption: &str,
    y_label: &str,
    names: &[String],
    series: impl Fn(usize, usize) -> f64,
) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    let err = |e: &dyn fmt::Display| Error::new(ErrorKind::Plot, e.to_string());
    let count = names.len();
    let (t0, t1) = match (record.t.first(), record.t.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), _) => (a, a + 1.0),
        _ => (0.0, 1.0),
    };
    let (lo, hi) = value_range(
        (0..record.len())
            .flat_map(|k| (0..count).map(move |i| (k, i)))
            .map(|(k, i)| series(k, i)),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, lo..hi)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_label)
        .draw()
        .map_err(|e| err(&e))?;
    for (i, name) in names.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(
                (0..record.len()).map(|k| (record.t[k], series(k, i))),
                color.stroke_width(2),
            ))
            .map_err(|e| err(&e))?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    Ok(())
}

/// Draws `record` into an SVG file at `path` (parent directories are created): the tracking
/// error components on top, the controller's efforts below, both against time.
///
/// ```
/// # use dynctl_runtime::{sim::{models, plot, Simulator}, GenericModel, JointReference};
/// # use dynctl_runtime::control::{PdGains, PdGravity};
/// # use dynctl_runtime::nalgebra::Vector1;
/// let robot = GenericModel::<1>::new(models::pendulum(), None).unwrap();
/// let mut pd = PdGravity::new(robot.clone(), PdGains::critically_damped(5.0));
/// let rec = Simulator::new(robot, 1e-3)
///     .run(&mut pd, |_| JointReference::hold(Vector1::new(0.5)), &Vector1::zeros(), &Vector1::zeros(), 1.0)
///     .unwrap();
/// let path = std::env::temp_dir().join("dynctl_plot_doc.svg");
/// plot::write_svg(&rec, &path, "pendulum").unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains("<text"));
/// ```
pub fn write_svg<const N: usize>(
    record: &Record<N>,
    path: impl AsRef<Path>,
    title: &str,
) -> Result<(), Error> {
    let path = path.as_ref();
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| Error::new(ErrorKind::Plot, alloc::format!("{}: {e}", dir.display())))?;
    }
    let root = SVGBackend::new(path, (1000, 800)).into_drawing_area();
    let err = |e: &dyn fmt::Display| {
        Error::new(ErrorKind::Plot, alloc::format!("{}: {e}", path.display()))
    };
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 26))
        .map_err(|e| err(&e))?;
    let (top, bottom) = root.split_vertically(400);
    let error_names: alloc::vec::Vec<String> = (0..record.error_len)
        .map(|i| alloc::format!("e{i}"))
        .collect();
    panel(
        &top,
        record,
        "tracking error",
        "error [rad, m]",
        &error_names,
        |k, i| record.error(k)[i],
    )?;
    let tau_names: alloc::vec::Vec<String> = (0..N).map(|i| alloc::format!("tau{i}")).collect();
    panel(
        &bottom,
        record,
        "joint efforts",
        "effort [N m, N]",
        &tau_names,
        |k, i| record.tau[k][i],
    )?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
