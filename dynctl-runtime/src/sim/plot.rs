//! SVG plots of simulation [`Record`]s (feature `plot`): report figures of one run
//! ([`Figure`], [`write_svg`]) and of several laws side by side ([`Comparison`]).
//!
//! A run's figure has three panels against time: desired (dashed) and actual (solid) motion —
//! joint positions for joint-space references, the tip position for task-space ones — the
//! tracking error on a logarithmic axis (exponential convergence is a straight line), and the
//! efforts with the actuator limits (dashed) when given. Legends use the plant's joint names.
//!
//! Drawn with plotters' SVG backend, which writes text as SVG `<text>` elements: no system
//! fonts are needed, the viewer renders the labels.

use super::Record;
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;
use core::ops::Range;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Figure width (px).
const WIDTH: u32 = 1200;
/// Height of one panel (px).
const PANEL_HEIGHT: u32 = 340;
/// Height of the figure title (px).
const TITLE_HEIGHT: u32 = 40;
/// Width of the legend column right of each panel (px).
const LEGEND_WIDTH: u32 = 230;
/// Legend layout: first row's baseline and row pitch (px).
const LEGEND_TOP: i32 = 50;
const LEGEND_ROW: i32 = 20;
/// Errors are drawn down to this fraction of the largest one (below: clipped), so that
/// round-off zeros do not stretch the logarithmic axis over hundreds of decades.
const LOG_FLOOR: f64 = 1e-12;
/// Smallest relative padding of a linear axis, so a constant series still spans a range.
const MIN_PAD: f64 = 1e-9;
/// Tableau's ten colours: distinguishable, and readable in print.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
/// Grey of the grid's major lines.
const GRID: RGBColor = RGBColor(220, 220, 220);

fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

fn plot_error(e: &dyn fmt::Display) -> Error {
    Error::new(ErrorKind::Plot, e.to_string())
}

/// One curve of a panel.
struct Series {
    /// Legend entry (`None`: not in the legend).
    name: Option<String>,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

impl Series {
    fn new(name: Option<String>, i: usize, dashed: bool, points: Vec<(f64, f64)>) -> Self {
        Series {
            name,
            color: color(i),
            dashed,
            points,
        }
    }
}

/// A panel: its caption, y-axis label, whether the axis is logarithmic, and its curves.
struct Panel {
    caption: String,
    y_label: String,
    log: bool,
    series: Vec<Series>,
}

/// The time span of a panel's data (never empty).
fn time_range(panel: &Panel) -> Range<f64> {
    let (lo, hi) = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|pt| pt.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
            (lo.min(t), hi.max(t))
        });
    if hi > lo {
        lo..hi
    } else if lo.is_finite() {
        lo..lo + 1.0
    } else {
        0.0..1.0
    }
}

/// The y range of a linear panel, padded by 5 %, or of a logarithmic one, from the largest
/// value down to the smallest positive one (at most [`LOG_FLOOR`] below the largest).
fn value_range(panel: &Panel) -> Range<f64> {
    let values = || {
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|v| v.is_finite())
    };
    let hi = values().fold(f64::NEG_INFINITY, f64::max);
    if panel.log {
        let hi = if hi > 0.0 { hi } else { 1.0 };
        let lo = values().filter(|v| *v > 0.0).fold(hi, f64::min);
        return lo.max(hi * LOG_FLOOR) * 0.8..hi * 1.25;
    }
    let lo = values().fold(f64::INFINITY, f64::min);
    if lo > hi {
        return -1.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(MIN_PAD * (1.0 + hi.abs().max(lo.abs())));
    lo - pad..hi + pad
}

/// Draws `series` into `chart` (clipping a logarithmic panel's values to its range).
fn draw_series<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    series: &[Series],
    y_min: f64,
) -> Result<(), Error>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
    DB::ErrorType: 'static,
{
    for s in series {
        let style = s.color.stroke_width(2);
        let points = s.points.iter().map(move |&(t, v)| (t, v.max(y_min)));
        let anno = if s.dashed {
            chart.draw_series(DashedLineSeries::new(points, 6, 4, style))
        } else {
            chart.draw_series(LineSeries::new(points, style))
        }
        .map_err(|e| plot_error(&e))?;
        let _ = anno;
    }
    Ok(())
}

/// Draws the legend of `series` (the named ones) into `area`, beside the chart: a line
/// sample in each series' style and its name.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    let font = ("sans-serif", 14).into_font().color(&BLACK);
    let named = series
        .iter()
        .filter_map(|s| s.name.as_ref().map(|n| (n, s)));
    for (row, (name, s)) in named.enumerate() {
        let y = LEGEND_TOP + LEGEND_ROW * row as i32;
        let style = s.color.stroke_width(2);
        let dashes: &[(i32, i32)] = if s.dashed {
            &[(0, 6), (9, 15), (18, 24)]
        } else {
            &[(0, 24)]
        };
        for &(a, b) in dashes {
            area.draw(&PathElement::new([(a, y), (b, y)], style))
                .map_err(|e| plot_error(&e))?;
        }
        area.draw(&Text::new(name.as_str(), (32, y - 7), font.clone()))
            .map_err(|e| plot_error(&e))?;
    }
    Ok(())
}

/// Decimals enough to tell apart the labels of an axis spanning `range` (about ten labels).
fn label_decimals(range: &Range<f64>) -> usize {
    let step = (range.end - range.start).abs() / 10.0;
    if step > 0.0 && step.is_finite() {
        (-libm::floor(libm::log10(step))).clamp(0.0, 6.0) as usize
    } else {
        2
    }
}

/// Draws one panel into `area`.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: Range<f64>,
    panel: &Panel,
) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    let y = value_range(panel);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.caption, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80);
    macro_rules! finish {
        ($chart:expr, $fmt:expr) => {{
            let mut chart = $chart.map_err(|e| plot_error(&e))?;
            chart
                .configure_mesh()
                .light_line_style(WHITE)
                .bold_line_style(GRID)
                .x_desc("t [s]")
                .y_desc(panel.y_label.as_str())
                .y_label_formatter($fmt)
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 16))
                .draw()
                .map_err(|e| plot_error(&e))?;
            draw_series(&mut chart, &panel.series, y.start)?;
        }};
    }
    if panel.log {
        let chart = builder.build_cartesian_2d(t, y.clone().log_scale());
        finish!(chart, &|v: &f64| alloc::format!("{v:.0e}"));
    } else {
        let decimals = label_decimals(&y);
        let chart = builder.build_cartesian_2d(t, y.clone());
        finish!(chart, &|v: &f64| alloc::format!("{v:.decimals$}"));
    }
    Ok(())
}

/// Writes `panels` stacked under `title` into the SVG file `path` (parent directories
/// created).
fn write_panels(path: &Path, title: &str, panels: &[Panel]) -> Result<(), Error> {
    let at_path = |e: &dyn fmt::Display| {
        Error::new(ErrorKind::Plot, alloc::format!("{}: {e}", path.display()))
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| at_path(&e))?;
    }
    let height = TITLE_HEIGHT + PANEL_HEIGHT * panels.len().max(1) as u32;
    let root = SVGBackend::new(path, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| at_path(&e))?;
    let root = root
        .titled(title, ("sans-serif", 26))
        .map_err(|e| at_path(&e))?;
    for (area, panel) in root
        .split_evenly((panels.len().max(1), 1))
        .iter()
        .zip(panels)
    {
        let (chart, legend) = area.split_horizontally(WIDTH - LEGEND_WIDTH);
        draw_panel(&chart, time_range(panel), panel)?;
        draw_legend(&legend, &panel.series)?;
    }
    root.present().map_err(|e| at_path(&e))?;
    Ok(())
}

/// A legend-only entry: a black line, dashed or solid, naming what a line style means.
fn style_key(name: &str, dashed: bool) -> Series {
    Series {
        name: Some(name.into()),
        color: BLACK,
        dashed,
        points: Vec::new(),
    }
}

/// The points `(t_k, f(k))` of `record`.
fn points<const N: usize>(record: &Record<N>, f: impl Fn(usize) -> Option<f64>) -> Vec<(f64, f64)> {
    (0..record.len())
        .filter_map(|k| f(k).map(|v| (record.t[k], v)))
        .collect()
}

/// The motion panel: joint positions (joint references) or the tip position (task ones),
/// actual solid, desired dashed.
fn motion_panel<const N: usize>(record: &Record<N>) -> Panel {
    let mut series = Vec::new();
    let task = record.tip_desired.iter().any(Option::is_some);
    let (caption, y_label) = if task {
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let actual = points(record, |k| record.tip_position(k).map(|p| p[i]));
            let desired = points(record, |k| record.tip_desired[k].map(|p| p[i]));
            series.push(Series::new(
                Some(alloc::format!("tip {axis}")),
                i,
                false,
                actual,
            ));
            series.push(Series::new(None, i, true, desired));
        }
        (
            "tip position: actual (solid), desired (dashed)",
            "position [m]",
        )
    } else {
        for i in 0..N {
            let actual = points(record, |k| Some(record.q[k][i]));
            let desired = points(record, |k| record.q_desired[k].map(|q| q[i]));
            series.push(Series::new(Some(record.joint_name(i)), i, false, actual));
            series.push(Series::new(None, i, true, desired));
        }
        (
            "joint positions: actual (solid), desired (dashed)",
            "q [rad, m]",
        )
    };
    series.push(style_key("desired", true));
    Panel {
        caption: caption.into(),
        y_label: y_label.into(),
        log: false,
        series,
    }
}

/// The error panel, logarithmic: `|eᵢ|` per joint, or the position and orientation error
/// norms of a task.
fn error_panel<const N: usize>(record: &Record<N>) -> Panel {
    let task = record.error_len == 6 && record.tip_desired.iter().any(Option::is_some);
    let series = if task {
        let part =
            |cols: Range<usize>| points(record, |k| Some(record.error_norm(k, cols.clone())));
        alloc::vec![
            Series::new(Some("position |p_d - p| [m]".into()), 0, false, part(0..3)),
            Series::new(
                Some("orientation |log(R_d R^T)| [rad]".into()),
                3,
                false,
                part(3..6)
            ),
        ]
    } else {
        (0..record.error_len.min(N))
            .map(|i| {
                let abs = points(record, |k| Some(record.error(k)[i].abs()));
                Series::new(Some(record.joint_name(i)), i, false, abs)
            })
            .collect()
    };
    Panel {
        caption: "tracking error (log scale)".into(),
        y_label: if task {
            "|error| [m, rad]"
        } else {
            "|q_d - q| [rad, m]"
        }
        .into(),
        log: true,
        series,
    }
}

/// The effort panel, with `±limit` dashed where finite.
fn effort_panel<const N: usize>(record: &Record<N>, limits: Option<&SVector<f64, N>>) -> Panel {
    let mut series = Vec::new();
    for i in 0..N {
        let tau = points(record, |k| Some(record.tau[k][i]));
        series.push(Series::new(Some(record.joint_name(i)), i, false, tau));
        if let Some(l) = limits.map(|l| l[i]).filter(|l| l.is_finite()) {
            for sign in [1.0, -1.0] {
                let line = points(record, |_| Some(sign * l));
                series.push(Series::new(None, i, true, line));
            }
        }
    }
    if limits.is_some_and(|l| l.iter().any(|x| x.is_finite())) {
        series.push(style_key("effort limit", true));
    }
    Panel {
        caption: "joint efforts".into(),
        y_label: "effort [N m, N]".into(),
        log: false,
        series,
    }
}

/// The figure of one run: motion, tracking error (log scale) and efforts, titled, optionally
/// with the effort limits drawn.
///
/// ```
/// # use dynctl_runtime::{model::examples, sim::{plot, Simulator}, GenericModel, JointReference};
/// # use dynctl_runtime::control::{PdGains, PdGravity};
/// # use dynctl_runtime::nalgebra::Vector1;
/// let robot = GenericModel::<1>::new(examples::pendulum(), None).unwrap();
/// let mut pd = PdGravity::new(robot.clone(), PdGains::critically_damped(5.0).unwrap());
/// let rec = Simulator::new(robot, 1e-3)
///     .run(&mut pd, |_| JointReference::hold(Vector1::new(0.5)), &Vector1::zeros(), &Vector1::zeros(), 1.0)
///     .unwrap();
/// let path = std::env::temp_dir().join("dynctl_plot_doc.svg");
/// plot::Figure::new("pendulum").with_effort_limits(&Vector1::new(12.0)).write(&rec, &path).unwrap();
/// let svg = std::fs::read_to_string(&path).unwrap();
/// assert!(svg.contains("\nj1\n") && svg.contains("effort limit")); // the legend
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Figure<const N: usize> {
    title: String,
    effort_limits: Option<SVector<f64, N>>,
}

impl<const N: usize> Figure<N> {
    /// A figure titled `title`, without effort limits.
    pub fn new(title: &str) -> Self {
        Figure {
            title: title.into(),
            effort_limits: None,
        }
    }

    /// The same figure with the effort limits `±limits` drawn (infinite entries are not).
    pub fn with_effort_limits(mut self, limits: &SVector<f64, N>) -> Self {
        self.effort_limits = Some(*limits);
        self
    }

    /// Draws `record` into an SVG file at `path` (parent directories are created).
    pub fn write(&self, record: &Record<N>, path: impl AsRef<Path>) -> Result<(), Error> {
        let panels = [
            motion_panel(record),
            error_panel(record),
            effort_panel(record, self.effort_limits.as_ref()),
        ];
        write_panels(path.as_ref(), &self.title, &panels)
    }
}

/// Draws `record` into an SVG file at `path`: [`Figure`] without effort limits.
pub fn write_svg<const N: usize>(
    record: &Record<N>,
    path: impl AsRef<Path>,
    title: &str,
) -> Result<(), Error> {
    Figure::new(title).write(record, path)
}

/// Several runs side by side: panels of the error norm (log scale) of each run against time.
///
/// ```
/// # use dynctl_runtime::{model::examples, sim::{plot, Simulator}, GenericModel, JointReference};
/// # use dynctl_runtime::control::{ComputedTorque, PdGains, PdGravity};
/// # use dynctl_runtime::nalgebra::Vector1;
/// let robot = GenericModel::<1>::new(examples::pendulum(), None).unwrap();
/// let sim = Simulator::new(robot.clone(), 1e-3);
/// let hold = |_| JointReference::hold(Vector1::new(0.5));
/// let z = Vector1::zeros();
/// let gains = PdGains::critically_damped(5.0).unwrap();
/// let a = sim.run(&mut PdGravity::new(robot.clone(), gains), hold, &z, &z, 1.0).unwrap();
/// let b = sim.run(&mut ComputedTorque::new(robot, gains), hold, &z, &z, 1.0).unwrap();
/// let path = std::env::temp_dir().join("dynctl_comparison_doc.svg");
/// plot::Comparison::new("pendulum")
///     .panel("set point", "|e| [rad]", 0..1, &[("PD + g", &a), ("computed torque", &b)])
///     .write(&path)
///     .unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains("computed torque"));
/// ```
pub struct Comparison<'a, const N: usize> {
    title: String,
    panels: Vec<ComparisonPanel<'a, N>>,
}

/// One panel of a [`Comparison`]: caption, y-axis label, error components, named runs.
type ComparisonPanel<'a, const N: usize> =
    (String, String, Range<usize>, Vec<(String, &'a Record<N>)>);

impl<'a, const N: usize> Comparison<'a, N> {
    /// An empty comparison titled `title`.
    pub fn new(title: &str) -> Self {
        Comparison {
            title: title.into(),
            panels: Vec::new(),
        }
    }

    /// Adds a panel captioned `caption`: for each named run, the norm of its error components
    /// `cols` (e.g. `0..3` for a task's position) against time, on a logarithmic axis
    /// labelled `y_label`.
    pub fn panel(
        mut self,
        caption: &str,
        y_label: &str,
        cols: Range<usize>,
        runs: &[(&str, &'a Record<N>)],
    ) -> Self {
        let runs = runs.iter().map(|(n, r)| ((*n).into(), *r)).collect();
        self.panels
            .push((caption.into(), y_label.into(), cols, runs));
        self
    }

    /// Writes the panels into an SVG file at `path` (parent directories are created). A
    /// panel asking for error components a run does not have is an error naming both.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        for (caption, _, cols, runs) in &self.panels {
            if let Some((name, rec)) = runs.iter().find(|(_, r)| cols.end > r.error_len) {
                return Err(Error::new(
                    ErrorKind::Plot,
                    alloc::format!(
                        "panel `{caption}`: run `{name}` has {} error components, not {cols:?}",
                        rec.error_len
                    ),
                ));
            }
        }
        let panels: Vec<Panel> = self
            .panels
            .iter()
            .map(|(caption, y_label, cols, runs)| Panel {
                caption: caption.clone(),
                y_label: y_label.clone(),
                log: true,
                series: runs
                    .iter()
                    .enumerate()
                    .map(|(i, (name, rec))| {
                        let norm = points(rec, |k| Some(rec.error_norm(k, cols.clone())));
                        Series::new(Some(name.clone()), i, false, norm)
                    })
                    .collect(),
            })
            .collect();
        write_panels(path.as_ref(), &self.title, &panels)
    }
}

/// One curve of a [`Signals`] panel: its legend name, colour index (curves that belong
/// together share one), dashed or solid, and its points `(t, y)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curve<'a> {
    /// The legend entry.
    pub name: &'a str,
    /// The colour's index in the palette (cycling).
    pub color: usize,
    /// Dashed (e.g. a prediction or a reference) or solid.
    pub dashed: bool,
    /// The points, time (s) then value.
    pub points: &'a [(f64, f64)],
}

/// Arbitrary time series in panels on linear axes, e.g. measured against predicted efforts.
///
/// ```
/// use dynctl_runtime::sim::plot::{Curve, Signals};
/// let m: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 * 0.1, (k as f64 * 0.1).sin())).collect();
/// let p: Vec<(f64, f64)> = m.iter().map(|&(t, y)| (t, 0.98 * y)).collect();
/// let path = std::env::temp_dir().join("dynctl_signals_doc.svg");
/// Signals::new("torque")
///     .panel("joint 1", "τ [N·m]", &[
///         Curve { name: "measured", color: 0, dashed: false, points: &m },
///         Curve { name: "predicted", color: 0, dashed: true, points: &p },
///     ])
///     .write(&path)
///     .unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains("predicted"));
/// ```
pub struct Signals {
    title: String,
    panels: Vec<Panel>,
}

impl Signals {
    /// An empty figure titled `title`.
    pub fn new(title: &str) -> Self {
        Signals {
            title: title.into(),
            panels: Vec::new(),
        }
    }

    /// Adds a panel captioned `caption` with a linear axis labelled `y_label`.
    pub fn panel(mut self, caption: &str, y_label: &str, curves: &[Curve<'_>]) -> Self {
        let series = curves
            .iter()
            .map(|c| Series::new(Some(c.name.into()), c.color, c.dashed, c.points.to_vec()))
            .collect();
        self.panels.push(Panel {
            caption: caption.into(),
            y_label: y_label.into(),
            log: false,
            series,
        });
        self
    }

    /// Writes the panels into an SVG file at `path` (parent directories are created).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        write_panels(path.as_ref(), &self.title, &self.panels)
    }
}
