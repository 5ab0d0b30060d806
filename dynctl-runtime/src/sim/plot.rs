//! SVG plots of simulation [`Record`]s (feature `plot`): report figures of one run
//! ([`Figure`], [`write_svg`]), several laws side by side ([`Comparison`]) and arbitrary
//! signals ([`Signals`]), all drawn by one layout: a title, an optional caption (what the run
//! idealises, what the gains mean), then panels in one column (legend on the right) or in a
//! grid of small multiples (legend inside each panel).
//!
//! A run's figure is small multiples, one row per joint: its position with the desired one
//! (black, dashed, drawn on top), its tracking error on a logarithmic axis (exponential
//! convergence is a straight line), its effort with its own limit `±τ_max` (grey, dashed).
//! Each axis carries one unit (rad or m, N·m or N: [`Figure::with_joint_kinds`]). Task-space
//! runs show the tip position, the position and orientation errors, then each joint's effort.
//!
//! Drawn with plotters' SVG backend, which writes text as SVG `<text>` elements: no system
//! fonts are needed, the viewer renders the labels.

use super::Record;
use crate::model::{JointKind, Model};
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;
use core::ops::Range;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor;
use std::path::Path;

/// Figure width (px).
const WIDTH: u32 = 1200;
/// Height of one panel (px): full width, and in a grid of small multiples.
const PANEL_HEIGHT: u32 = 340;
const GRID_PANEL_HEIGHT: u32 = 240;
/// Height of the figure title (px) and of each caption line under it.
const TITLE_HEIGHT: u32 = 40;
const CAPTION_ROW: u32 = 20;
/// Width of the legend column right of each full-width panel (px).
const LEGEND_WIDTH: u32 = 230;
/// Legend layout: first row's baseline and row pitch (px).
const LEGEND_TOP: i32 = 50;
const LEGEND_ROW: i32 = 20;
/// Panels per row of a run's figure: position, error, effort.
const FIGURE_COLUMNS: usize = 3;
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
/// Grey of the grid's major lines, and of limits.
const GRID: RGBColor = RGBColor(220, 220, 220);
const LIMIT_GREY: RGBColor = RGBColor(120, 120, 120);

/// The colour of a curve: a palette entry (cycling), black (references, truths) or grey
/// (limits, bounds).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ink {
    /// The palette's entry `i` (modulo its ten colours).
    Palette(usize),
    /// Black: a desired trajectory or a true value, drawn on top of the coloured curves.
    Black,
    /// Grey: a limit or a bound.
    Grey,
}

impl Ink {
    fn rgb(self) -> RGBColor {
        match self {
            Ink::Palette(i) => PALETTE[i % PALETTE.len()],
            Ink::Black => BLACK,
            Ink::Grey => LIMIT_GREY,
        }
    }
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
    fn new(name: Option<String>, ink: Ink, dashed: bool, points: Vec<(f64, f64)>) -> Self {
        Series {
            name,
            color: ink.rgb(),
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

/// The line sample of `s` in a legend starting at `(x, y)`: solid, or three dashes.
fn legend_sample(s: &Series, x: i32, y: i32) -> Vec<PathElement<(i32, i32)>> {
    let style = s.color.stroke_width(2);
    let dashes: &[(i32, i32)] = if s.dashed {
        &[(0, 6), (9, 15), (18, 24)]
    } else {
        &[(0, 24)]
    };
    dashes
        .iter()
        .map(|&(a, b)| PathElement::new([(x + a, y), (x + b, y)], style))
        .collect()
}

/// The legend's corner inside a chart: the upper right where the curves' last third is low
/// (in the axis' scale, logarithmic or not), else the lower right.
fn legend_corner(series: &[Series], y_min: f64, log: bool) -> SeriesLabelPosition {
    let scale = |v: f64| match log {
        true => libm::log10(v.max(y_min)),
        false => v,
    };
    let values = || series.iter().flat_map(|s| s.points.iter());
    let (t0, t1) = values().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p.0), b.max(p.0))
    });
    let (lo, hi) = values()
        .map(|p| scale(p.1))
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let late = t0 + (t1 - t0) * 2.0 / 3.0;
    let (sum, count) = values()
        .filter(|p| p.0 >= late)
        .map(|p| scale(p.1))
        .filter(|v| v.is_finite())
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    let high = count > 0 && hi > lo && (sum / count as f64 - lo) / (hi - lo) > 0.5;
    if high {
        SeriesLabelPosition::LowerRight
    } else {
        SeriesLabelPosition::UpperRight
    }
}

/// Draws `series` into `chart` (clipping a logarithmic panel's values to its range), with
/// their legend inside the chart if `legend_inside`.
fn draw_series<'a, DB: DrawingBackend + 'a, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
    y_min: f64,
    legend_inside: bool,
    log: bool,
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
        if let (true, Some(name)) = (legend_inside, &s.name) {
            // Three segments, touching for a solid line, apart for a dashed one.
            let gap = if s.dashed { 3 } else { 0 };
            anno.label(name.as_str()).legend(move |(x, y)| {
                let seg = |k: i32| PathElement::new([(7 * k, 0), (7 * k + 7 - gap, 0)], style);
                EmptyElement::at((x - 4, y)) + seg(0) + seg(1) + seg(2)
            });
        }
    }
    if legend_inside && series.iter().any(|s| s.name.is_some()) {
        chart
            .configure_series_labels()
            .position(legend_corner(series, y_min, log))
            .background_style(WHITE.mix(0.85))
            .border_style(GRID)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(|e| plot_error(&e))?;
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
        for dash in legend_sample(s, 0, y) {
            area.draw(&dash).map_err(|e| plot_error(&e))?;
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

/// Draws one panel into `area`, its legend inside the chart if `legend_inside`.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: Range<f64>,
    panel: &Panel,
    legend_inside: bool,
) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    let y = value_range(panel);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(
            &panel.caption,
            ("sans-serif", if legend_inside { 16 } else { 20 }),
        )
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(if legend_inside { 70 } else { 80 });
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
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 15))
                .draw()
                .map_err(|e| plot_error(&e))?;
            draw_series(&mut chart, &panel.series, y.start, legend_inside, panel.log)?;
        }};
    }
    if panel.log {
        let chart = builder.build_cartesian_2d(t, y.clone().log_scale());
        finish!(chart, &|v: &f64| alloc::format!("{v:.0e}"));
    } else {
        let decimals = label_decimals(&y);
        let chart = builder.build_cartesian_2d(t, y.clone());
        // Below half the last digit a label is zero, not "-0.0".
        let half = 0.5 * libm::pow(10.0, -(decimals as f64));
        let label = |v: &f64| if v.abs() < half { 0.0 } else { *v };
        finish!(chart, &|v: &f64| alloc::format!("{:.decimals$}", label(v)));
    }
    Ok(())
}

/// What frames the panels: the title, the caption's lines under it, the panels per row.
struct Layout<'a> {
    title: &'a str,
    caption: &'a str,
    columns: usize,
}

/// Writes `panels` under the title and caption into the SVG file `path` (parent directories
/// created): one full-width column with legends on the right, or a grid of `columns`.
fn write_panels(path: &Path, layout: &Layout<'_>, panels: &[Panel]) -> Result<(), Error> {
    let at_path = |e: &dyn fmt::Display| {
        Error::new(ErrorKind::Plot, alloc::format!("{}: {e}", path.display()))
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| at_path(&e))?;
    }
    let columns = layout.columns.max(1);
    let grid = columns > 1;
    let rows = panels.len().div_ceil(columns).max(1);
    let lines: Vec<&str> = layout.caption.lines().collect();
    let head = TITLE_HEIGHT + CAPTION_ROW * lines.len() as u32;
    let panel_height = if grid {
        GRID_PANEL_HEIGHT
    } else {
        PANEL_HEIGHT
    };
    let height = head + panel_height * rows as u32;
    let root = SVGBackend::new(path, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| at_path(&e))?;
    let (top, body) = root.split_vertically(head);
    let centre = (WIDTH / 2) as i32;
    let title_font = ("sans-serif", 24).into_font().color(&BLACK);
    let title_style = title_font.pos(text_anchor::Pos::new(
        text_anchor::HPos::Center,
        text_anchor::VPos::Top,
    ));
    top.draw(&Text::new(layout.title, (centre, 8), title_style))
        .map_err(|e| at_path(&e))?;
    let caption_style = ("sans-serif", 15)
        .into_font()
        .color(&RGBColor(60, 60, 60))
        .pos(text_anchor::Pos::new(
            text_anchor::HPos::Center,
            text_anchor::VPos::Top,
        ));
    for (k, line) in lines.iter().enumerate() {
        let y = (TITLE_HEIGHT + CAPTION_ROW * k as u32) as i32;
        top.draw(&Text::new(*line, (centre, y), caption_style.clone()))
            .map_err(|e| at_path(&e))?;
    }
    for (area, panel) in body.split_evenly((rows, columns)).iter().zip(panels) {
        if grid {
            draw_panel(area, time_range(panel), panel, true)?;
        } else {
            let (chart, legend) = area.split_horizontally(WIDTH - LEGEND_WIDTH);
            draw_panel(&chart, time_range(panel), panel, false)?;
            draw_legend(&legend, &panel.series)?;
        }
    }
    root.present().map_err(|e| at_path(&e))?;
    Ok(())
}

/// The points `(t_k, f(k))` of `record`.
fn points<const N: usize>(record: &Record<N>, f: impl Fn(usize) -> Option<f64>) -> Vec<(f64, f64)> {
    (0..record.len())
        .filter_map(|k| f(k).map(|v| (record.t[k], v)))
        .collect()
}

/// A joint's units: position, effort.
fn joint_units(prismatic: Option<bool>) -> (&'static str, &'static str) {
    match prismatic {
        Some(true) => ("m", "N"),
        Some(false) => ("rad", "N·m"),
        None => ("rad or m", "N·m or N"),
    }
}

/// Joint `i`'s row: position with the desired one on top, |error| (log), effort with its
/// limit.
fn joint_row<const N: usize>(
    record: &Record<N>,
    i: usize,
    prismatic: Option<bool>,
    limit: Option<f64>,
) -> [Panel; 3] {
    let name = record.joint_name(i);
    let (unit, effort_unit) = joint_units(prismatic);
    let actual = points(record, |k| Some(record.q[k][i]));
    let desired = points(record, |k| record.q_desired[k].map(|q| q[i]));
    let position = Panel {
        caption: alloc::format!("{name}: position"),
        y_label: alloc::format!("q [{unit}]"),
        log: false,
        series: alloc::vec![
            Series::new(Some("actual".into()), Ink::Palette(i), false, actual),
            Series::new(Some("desired".into()), Ink::Black, true, desired),
        ],
    };
    let error = Panel {
        caption: alloc::format!("{name}: tracking error (log)"),
        y_label: alloc::format!("|q_d - q| [{unit}]"),
        log: true,
        series: alloc::vec![Series::new(
            None,
            Ink::Palette(i),
            false,
            points(record, |k| record.error(k).get(i).map(|e| e.abs())),
        )],
    };
    let mut series = alloc::vec![Series::new(
        None,
        Ink::Palette(i),
        false,
        points(record, |k| Some(record.tau[k][i]))
    )];
    if let Some(l) = limit.filter(|l| l.is_finite()) {
        let peak = (0..record.len())
            .map(|k| record.tau[k][i].abs())
            .fold(0.0, f64::max);
        let used = if l > 0.0 { 100.0 * peak / l } else { 0.0 };
        let label = alloc::format!("limit ±{l} {effort_unit} (peak {used:.0} %)");
        series.push(Series::new(
            Some(label),
            Ink::Grey,
            true,
            points(record, |_| Some(l)),
        ));
        series.push(Series::new(
            None,
            Ink::Grey,
            true,
            points(record, |_| Some(-l)),
        ));
    }
    let effort = Panel {
        caption: alloc::format!("{name}: effort"),
        y_label: alloc::format!("τ [{effort_unit}]"),
        log: false,
        series,
    };
    [position, error, effort]
}

/// A task-space run's first row: the tip position (desired black, dashed, on top) and the
/// position and orientation error norms (log).
fn task_row<const N: usize>(record: &Record<N>) -> [Panel; 3] {
    let mut series = Vec::new();
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        let actual = points(record, |k| record.tip_position(k).map(|p| p[i]));
        series.push(Series::new(
            Some(alloc::format!("tip {axis}")),
            Ink::Palette(i),
            false,
            actual,
        ));
    }
    for i in 0..3 {
        let desired = points(record, |k| record.tip_desired[k].map(|p| p[i]));
        let name = (i == 0).then(|| "desired".into());
        series.push(Series::new(name, Ink::Black, true, desired));
    }
    let norm = |cols: Range<usize>, name: &str, unit: &str| Panel {
        caption: alloc::format!("{name} error (log)"),
        y_label: alloc::format!("|error| [{unit}]"),
        log: true,
        series: alloc::vec![Series::new(
            None,
            Ink::Palette(if unit == "m" { 0 } else { 3 }),
            false,
            points(record, |k| (record.error_len >= cols.end)
                .then(|| record.error_norm(k, cols.clone()))),
        )],
    };
    [
        Panel {
            caption: "tip position".into(),
            y_label: "p [m]".into(),
            log: false,
            series,
        },
        norm(0..3, "position |p_d - p|", "m"),
        norm(3..6, "orientation |log(R_d Rᵀ)|", "rad"),
    ]
}

/// The figure of one run, as small multiples: per joint its position with the desired one,
/// its tracking error (log scale) and its effort with its limit; titled, with an optional
/// caption, optionally only the joints of largest error.
///
/// ```
/// # use dynctl_runtime::{model::examples, sim::{plot, Simulator}, GenericModel, JointReference};
/// # use dynctl_runtime::control::{PdGains, PdGravity};
/// # use dynctl_runtime::nalgebra::Vector1;
/// let model = examples::pendulum();
/// let robot = GenericModel::<1>::new(model.clone(), None).unwrap();
/// let mut pd = PdGravity::new(robot.clone(), PdGains::critically_damped(5.0).unwrap());
/// let rec = Simulator::new(robot, 1e-3)
///     .run(&mut pd, |_| JointReference::hold(Vector1::new(0.5)), &Vector1::zeros(), &Vector1::zeros(), 1.0)
///     .unwrap();
/// let path = std::env::temp_dir().join("dynctl_plot_doc.svg");
/// plot::Figure::new("pendulum")
///     .with_caption("plant = model")
///     .with_joint_kinds(&model)
///     .with_effort_limits(&Vector1::new(12.0))
///     .write(&rec, &path)
///     .unwrap();
/// let svg = std::fs::read_to_string(&path).unwrap();
/// assert!(svg.contains("j1: effort") && svg.contains("limit ±12 N·m")); // one limit, its unit
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Figure<const N: usize> {
    title: String,
    caption: String,
    effort_limits: Option<SVector<f64, N>>,
    /// Joint name and whether it is prismatic.
    kinds: Vec<(String, bool)>,
    worst: Option<usize>,
}

impl<const N: usize> Figure<N> {
    /// A figure titled `title`, without caption, effort limits or joint kinds, every joint.
    pub fn new(title: &str) -> Self {
        Figure {
            title: title.into(),
            caption: String::new(),
            effort_limits: None,
            kinds: Vec::new(),
            worst: None,
        }
    }

    /// The same figure with the effort limits `±limits` drawn (infinite entries are not).
    pub fn with_effort_limits(mut self, limits: &SVector<f64, N>) -> Self {
        self.effort_limits = Some(*limits);
        self
    }

    /// The same figure with `caption` under the title (one line per `\n`): what the run
    /// idealises, what the gains mean.
    pub fn with_caption(mut self, caption: &str) -> Self {
        self.caption = caption.into();
        self
    }

    /// The same figure with each joint's units (rad and N·m, or m and N) from the kind of the
    /// joint of `model` that has its name (without: "rad or m").
    pub fn with_joint_kinds(mut self, model: &Model) -> Self {
        self.kinds = model
            .joints
            .iter()
            .map(|j| (j.name.clone(), j.kind == JointKind::Prismatic))
            .collect();
        self
    }

    /// The same figure showing only the `count` joints of largest maximum tracking error (in
    /// joint order; every joint of a task-space run keeps its effort panel regardless).
    pub fn with_worst_joints(mut self, count: usize) -> Self {
        self.worst = Some(count);
        self
    }

    /// The joints drawn: every one, or the worst ones in joint order.
    fn joints(&self, record: &Record<N>) -> Vec<usize> {
        let mut all: Vec<usize> = (0..N).collect();
        if let Some(count) = self.worst.filter(|&c| c < N) {
            let peak = |i: usize| {
                (0..record.len())
                    .filter_map(|k| record.error(k).get(i).map(|e| e.abs()))
                    .fold(0.0, f64::max)
            };
            all.sort_by(|&a, &b| peak(b).total_cmp(&peak(a)));
            all.truncate(count);
            all.sort_unstable();
        }
        all
    }

    /// Draws `record` into an SVG file at `path` (parent directories are created).
    pub fn write(&self, record: &Record<N>, path: impl AsRef<Path>) -> Result<(), Error> {
        let prismatic = |i: usize| {
            let name = record.joint_name(i);
            self.kinds.iter().find(|(n, _)| *n == name).map(|k| k.1)
        };
        let limit = |i: usize| self.effort_limits.map(|l| l[i]);
        let task = record.tip_desired.iter().any(Option::is_some);
        let mut panels = Vec::new();
        if task {
            panels.extend(task_row(record));
            for i in 0..N {
                let [_, _, effort] = joint_row(record, i, prismatic(i), limit(i));
                panels.push(effort);
            }
        } else {
            for i in self.joints(record) {
                panels.extend(joint_row(record, i, prismatic(i), limit(i)));
            }
        }
        let layout = Layout {
            title: &self.title,
            caption: &self.caption,
            columns: FIGURE_COLUMNS,
        };
        write_panels(path.as_ref(), &layout, &panels)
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
                        Series::new(Some(name.clone()), Ink::Palette(i), false, norm)
                    })
                    .collect(),
            })
            .collect();
        let layout = Layout {
            title: &self.title,
            caption: "",
            columns: 1,
        };
        write_panels(path.as_ref(), &layout, &panels)
    }
}

/// One curve of a [`Signals`] panel: its legend name, colour, dashed or solid, and its points
/// `(t, y)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curve<'a> {
    /// The legend entry (empty: none).
    pub name: &'a str,
    /// Its colour: curves that belong together share one; references black, bounds grey.
    pub color: Ink,
    /// Dashed (e.g. a prediction, a reference or a bound) or solid.
    pub dashed: bool,
    /// The points, time (s) then value.
    pub points: &'a [(f64, f64)],
}

/// Arbitrary time series in panels, on linear or logarithmic axes, in one column or a grid of
/// small multiples, e.g. the residual of an identified model.
///
/// ```
/// use dynctl_runtime::sim::plot::{Curve, Ink, Signals};
/// let r: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 * 0.1, 0.01 * (k as f64).sin())).collect();
/// let bound: Vec<(f64, f64)> = r.iter().map(|&(t, _)| (t, 0.01)).collect();
/// let path = std::env::temp_dir().join("dynctl_signals_doc.svg");
/// Signals::new("residual")
///     .with_caption("measured − predicted")
///     .with_columns(2)
///     .panel("joint 1", "τ [N·m]", &[
///         Curve { name: "residual", color: Ink::Palette(0), dashed: false, points: &r },
///         Curve { name: "noise σ", color: Ink::Grey, dashed: true, points: &bound },
///     ])
///     .log_panel("joint 1, |residual|", "|τ| [N·m]", &[
///         Curve { name: "", color: Ink::Palette(0), dashed: false, points: &r },
///     ])
///     .write(&path)
///     .unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains("noise σ"));
/// ```
pub struct Signals {
    title: String,
    caption: String,
    columns: usize,
    panels: Vec<Panel>,
}

impl Signals {
    /// An empty figure titled `title`, one panel per row.
    pub fn new(title: &str) -> Self {
        Signals {
            title: title.into(),
            caption: String::new(),
            columns: 1,
            panels: Vec::new(),
        }
    }

    /// The same figure with `caption` under the title (one line per `\n`).
    pub fn with_caption(mut self, caption: &str) -> Self {
        self.caption = caption.into();
        self
    }

    /// The same figure laid out as a grid of `columns` panels per row (small multiples,
    /// legends inside the panels); 1 (the default): full-width panels, legends beside.
    pub fn with_columns(mut self, columns: usize) -> Self {
        self.columns = columns.max(1);
        self
    }

    fn push(mut self, caption: &str, y_label: &str, log: bool, curves: &[Curve<'_>]) -> Self {
        let series = curves
            .iter()
            .map(|c| {
                let name = (!c.name.is_empty()).then(|| c.name.into());
                Series::new(name, c.color, c.dashed, c.points.to_vec())
            })
            .collect();
        self.panels.push(Panel {
            caption: caption.into(),
            y_label: y_label.into(),
            log,
            series,
        });
        self
    }

    /// Adds a panel captioned `caption` with a linear axis labelled `y_label`.
    pub fn panel(self, caption: &str, y_label: &str, curves: &[Curve<'_>]) -> Self {
        self.push(caption, y_label, false, curves)
    }

    /// Adds a panel with a logarithmic axis (values ≤ 0 are clipped to its bottom).
    pub fn log_panel(self, caption: &str, y_label: &str, curves: &[Curve<'_>]) -> Self {
        self.push(caption, y_label, true, curves)
    }

    /// Writes the panels into an SVG file at `path` (parent directories are created).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let layout = Layout {
            title: &self.title,
            caption: &self.caption,
            columns: self.columns,
        };
        write_panels(path.as_ref(), &layout, &self.panels)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nalgebra::Vector3;

    /// A joint-space record of three joints `a, b, c` whose peak errors are 0.2, 0.5 and 0.01.
    fn record() -> Record<3> {
        let peaks = [0.2, 0.5, 0.01];
        let mut rec = Record::new(3);
        rec.joint_names = ["a", "b", "c"].map(String::from).to_vec();
        for k in 0..50 {
            let t = k as f64 * 0.02;
            let e = Vector3::from_fn(|i, _| peaks[i] * libm::exp(-3.0 * t));
            let q_d = Vector3::new(t, -t, 0.5 * t);
            rec.t.push(t);
            rec.q.push(q_d - e);
            rec.qd.push(Vector3::zeros());
            rec.q_desired.push(Some(q_d));
            rec.tip_desired.push(None);
            rec.tau.push(Vector3::new(3.0, -2.0, 1.0) * t);
            rec.errors.extend(e.iter());
        }
        rec
    }

    #[test]
    fn a_figure_shows_the_worst_joints_each_in_its_units_with_one_limit() {
        let mut model = crate::model::examples::planar_2r();
        let mut slider = model.joints[1].clone();
        slider.kind = JointKind::Prismatic;
        model.joints[0].name = "a".into();
        model.joints[1].name = "b".into();
        slider.name = "c".into();
        model.joints.push(slider);
        let path = std::env::temp_dir().join("dynctl_plot_worst_joints.svg");
        let limits = Vector3::new(10.0, 20.0, 30.0);
        Figure::new("worst")
            .with_caption("first line\nsecond line")
            .with_joint_kinds(&model)
            .with_effort_limits(&limits)
            .with_worst_joints(2)
            .write(&record(), &path)
            .unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        // a and b (the largest errors) in joint order, not c.
        let (a, b) = (
            svg.find("a: position").unwrap(),
            svg.find("b: position").unwrap(),
        );
        assert!(a < b && !svg.contains("c: position"), "joints drawn");
        assert!(svg.contains("first line") && svg.contains("second line"));
        // One limit per panel, its own, in the joint's unit (b peaks at 2 N·m of 20: 10 %).
        assert_eq!(svg.matches("limit ±").count(), 2);
        assert!(svg.contains("limit ±20 N·m (peak 10 %)"), "b's limit");
        assert!(!svg.contains("rad or m") && !svg.contains("τ [N]"));
        // With every joint, c is prismatic: metres and newtons on its own axes.
        Figure::new("all")
            .with_joint_kinds(&model)
            .write(&record(), &path)
            .unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("c: position") && svg.contains("q [m]") && svg.contains("τ [N]"));
        assert_eq!(svg.matches("q [rad]").count(), 2);
    }

    #[test]
    fn without_joint_kinds_the_unit_says_it_is_unknown() {
        let path = std::env::temp_dir().join("dynctl_plot_unknown_units.svg");
        Figure::new("units").write(&record(), &path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert_eq!(svg.matches("q [rad or m]").count(), 3);
    }

    #[test]
    fn the_legend_avoids_the_late_curves() {
        let rising = Series::new(
            None,
            Ink::Black,
            false,
            (0..10).map(|k| (k as f64, k as f64)).collect(),
        );
        let falling = Series::new(
            None,
            Ink::Black,
            false,
            (0..10).map(|k| (k as f64, -(k as f64))).collect(),
        );
        assert_eq!(
            legend_corner(&[rising], 0.0, false),
            SeriesLabelPosition::LowerRight
        );
        assert_eq!(
            legend_corner(&[falling], 0.0, false),
            SeriesLabelPosition::UpperRight
        );
        let decaying = Series::new(
            None,
            Ink::Black,
            false,
            (0..10)
                .map(|k| (k as f64, libm::exp(-(k as f64))))
                .collect(),
        );
        assert_eq!(
            legend_corner(&[decaying], 1e-12, true),
            SeriesLabelPosition::UpperRight
        );
    }
}
