//! Charts as SVG with plotters: scatter and line series on linear or
//! logarithmic axes, axes labelled with units, a legend; and the extent of
//! a chart's data ([`max_y`], [`min_y`]) the sections set their ranges by.
//!
//! The SVG backend writes text as `<text>` elements, so no font files are
//! read (plotters is built without font-kit); the viewer's sans-serif font
//! draws them.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Colour-blind-safe colours (Okabe and Ito).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Grey for reference lines.
pub const GREY: RGBColor = RGBColor(120, 120, 120);

/// Lighter grey for the low-rail nominal points.
pub const LIGHT_GREY: RGBColor = RGBColor(170, 170, 170);

/// A chart that could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("plotting `{title}`: {message}")]
pub struct PlotError {
    /// The chart's title.
    pub title: String,
    /// plotters' message.
    pub message: String,
}

/// The colour of series `i`.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// A point marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// No marker.
    None,
    /// A circle.
    Circle,
    /// A triangle (the seed's wheel-rail force).
    Triangle,
    /// A square (the seed's ballast force).
    Square,
    /// A diamond (the seed's pad force).
    Diamond,
    /// A cross.
    Cross,
}

impl Marker {
    /// Marker `i` of a sequence.
    pub fn nth(i: usize) -> Marker {
        [
            Marker::Circle,
            Marker::Triangle,
            Marker::Square,
            Marker::Diamond,
            Marker::Cross,
        ][i % 5]
    }
}

/// How the points of a series are joined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    /// Not joined.
    None,
    /// A solid line.
    Solid,
    /// A dashed line.
    Dashed,
}

/// One series.
#[derive(Clone, Debug)]
pub struct Series {
    /// The legend label (`None`: not in the legend).
    pub label: Option<String>,
    /// The points (x, y), in data units.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub colour: RGBColor,
    /// Marker.
    pub marker: Marker,
    /// Filled or hollow marker.
    pub filled: bool,
    /// Line.
    pub line: Line,
}

impl Series {
    /// Points with a marker, no line.
    pub fn points(
        label: Option<String>,
        points: Vec<(f64, f64)>,
        colour: RGBColor,
        marker: Marker,
        filled: bool,
    ) -> Self {
        Series {
            label,
            points,
            colour,
            marker,
            filled,
            line: Line::None,
        }
    }
    /// A line without markers.
    pub fn line(
        label: Option<String>,
        points: Vec<(f64, f64)>,
        colour: RGBColor,
        line: Line,
    ) -> Self {
        Series {
            label,
            points,
            colour,
            marker: Marker::None,
            filled: false,
            line,
        }
    }
}

/// A chart.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// X axis label with unit.
    pub x_label: String,
    /// Y axis label with unit.
    pub y_label: String,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// X range (default: the data with a margin).
    pub x_range: Option<(f64, f64)>,
    /// Y range (default: the data with a margin).
    pub y_range: Option<(f64, f64)>,
    /// Size in pixels.
    pub size: (u32, u32),
    /// X tick labels (default: [`tick`]).
    pub x_format: fn(f64) -> String,
}

/// A tick label: the number with at most three significant decimals and
/// no trailing zeros (`-3`, `0.25`, `160`).
pub fn tick(v: f64) -> String {
    let a = v.abs();
    let s = if a >= 100.0 || a == 0.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    };
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

impl Chart {
    /// A linear chart of the default size.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_x: false,
            log_y: false,
            x_range: None,
            y_range: None,
            size: (760, 480),
            x_format: tick,
        }
    }
}

fn data_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let v: Vec<f64> = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .collect();
    if v.is_empty() {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if log {
        (lo / 1.25, hi * 1.25)
    } else if hi > lo {
        let m = 0.06 * (hi - lo);
        (lo - m, hi + m)
    } else {
        let m = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - m, hi + m)
    }
}

/// Calls `$draw` with the marker element at `$at` (pixel offsets around
/// the point), one concrete element type per marker.
macro_rules! with_marker {
    ($at:expr, $marker:expr, $style:expr, $draw:expr) => {{
        let e = EmptyElement::at($at);
        let st: ShapeStyle = $style;
        let tri = vec![(0, -5), (5, 4), (-5, 4), (0, -5)];
        let dia = vec![(0, -5), (5, 0), (0, 5), (-5, 0), (0, -5)];
        match ($marker, st.filled) {
            (Marker::None | Marker::Circle, _) => $draw(e + Circle::new((0, 0), 4, st)),
            (Marker::Triangle, true) => $draw(e + Polygon::new(tri, st)),
            (Marker::Triangle, false) => $draw(e + PathElement::new(tri, st)),
            (Marker::Square, _) => $draw(e + Rectangle::new([(-4, -4), (4, 4)], st)),
            (Marker::Diamond, true) => $draw(e + Polygon::new(dia, st)),
            (Marker::Diamond, false) => $draw(e + PathElement::new(dia, st)),
            (Marker::Cross, _) => $draw(
                e + PathElement::new(vec![(-4, -4), (4, 4)], st)
                    + PathElement::new(vec![(-4, 4), (4, -4)], st),
            ),
        }
    }};
}

fn marker_style(s: &Series) -> ShapeStyle {
    if s.filled || s.marker == Marker::Cross {
        ShapeStyle::from(&s.colour).filled().stroke_width(1)
    } else {
        ShapeStyle::from(&s.colour).stroke_width(1)
    }
}

fn draw<'a, X, Y>(
    root: &DrawingArea<SVGBackend<'a>, Shift>,
    c: &Chart,
    xr: X,
    yr: Y,
) -> Result<(), String>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(root)
        .caption(&c.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(xr, yr)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .x_label_formatter(&|v| (c.x_format)(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()
        .map_err(|e| e.to_string())?;
    for s in &c.series {
        let line_style = ShapeStyle::from(&s.colour).stroke_width(2);
        let mstyle = marker_style(s);
        let marker = s.marker;
        match s.line {
            Line::Solid => {
                chart
                    .draw_series(LineSeries::new(s.points.clone(), line_style))
                    .map_err(|e| e.to_string())?;
            }
            Line::Dashed => {
                chart
                    .draw_series(DashedLineSeries::new(s.points.clone(), 8, 5, line_style))
                    .map_err(|e| e.to_string())?;
            }
            Line::None => {}
        }
        if s.marker != Marker::None {
            for &p in &s.points {
                with_marker!(p, marker, mstyle, |el| chart
                    .draw_series(std::iter::once(el))
                    .map(|_| ())
                    .map_err(|e| e.to_string()))?;
            }
        }
    }
    // The legend, drawn in pixels in the upper left of the plotting area.
    let labelled: Vec<&Series> = c.series.iter().filter(|s| s.label.is_some()).collect();
    if !labelled.is_empty() {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let longest = labelled
            .iter()
            .map(|s| s.label.as_deref().unwrap_or("").chars().count())
            .max()
            .unwrap_or(0) as i32;
        let row = 17;
        let w = 36 + longest * 7;
        let h = 8 + row * labelled.len() as i32;
        // The corner whose box covers the fewest data points.
        let pixels: Vec<(i32, i32)> = c
            .series
            .iter()
            .flat_map(|s| densify(&s.points))
            .filter(|p| {
                p.0.is_finite()
                    && p.1.is_finite()
                    && (!c.log_x || p.0 > 0.0)
                    && (!c.log_y || p.1 > 0.0)
            })
            .map(|p| chart.backend_coord(&p))
            .collect();
        let corners = [
            (xr.start + 8, yr.start + 8),
            (xr.end - 8 - w, yr.start + 8),
            (xr.start + 8, yr.end - 8 - h),
            (xr.end - 8 - w, yr.end - 8 - h),
        ];
        let (x0, y0) = corners
            .iter()
            .copied()
            .min_by_key(|(x, y)| {
                pixels
                    .iter()
                    .filter(|p| {
                        p.0 >= x - 6 && p.0 <= x + w + 6 && p.1 >= y - 6 && p.1 <= y + h + 6
                    })
                    .count()
            })
            .expect("four corners");
        root.draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            ShapeStyle::from(&WHITE.mix(0.88)).filled(),
        ))
        .map_err(|e| e.to_string())?;
        root.draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            ShapeStyle::from(&RGBColor(160, 160, 160)).stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
        for (k, s) in labelled.iter().enumerate() {
            let y = y0 + 4 + row * k as i32 + row / 2;
            let x = x0 + 16;
            let line_style = ShapeStyle::from(&s.colour).stroke_width(2);
            match s.line {
                Line::Solid => root
                    .draw(&PathElement::new(
                        vec![(x - 10, y), (x + 10, y)],
                        line_style,
                    ))
                    .map_err(|e| e.to_string())?,
                Line::Dashed => {
                    for (a, b) in [(-11, -5), (-2, 2), (5, 11)] {
                        root.draw(&PathElement::new(vec![(x + a, y), (x + b, y)], line_style))
                            .map_err(|e| e.to_string())?;
                    }
                }
                Line::None => {}
            }
            if s.marker != Marker::None {
                with_marker!((x, y), s.marker, marker_style(s), |el| root
                    .draw(&el)
                    .map_err(|e| e.to_string()))?;
            }
            root.draw(&Text::new(
                s.label.clone().unwrap_or_default(),
                (x + 16, y - 7),
                ("sans-serif", 12).into_font().color(&BLACK),
            ))
            .map_err(|e| e.to_string())?;
        }
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// The points of a series with 8 more along each segment, so that a legend
/// box is kept off the lines too.
fn densify(p: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = p.to_vec();
    for w in p.windows(2) {
        for k in 1..9 {
            let t = k as f64 / 9.0;
            out.push((
                w[0].0 + t * (w[1].0 - w[0].0),
                w[0].1 + t * (w[1].1 - w[0].1),
            ));
        }
    }
    out
}

/// The largest finite y of the chart's points, at least `floor`.
pub fn max_y(c: &Chart, floor: f64) -> f64 {
    c.series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(floor, f64::max)
}

/// The smallest finite y of the chart's points, at most 0.
pub fn min_y(c: &Chart) -> f64 {
    c.series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::min)
}

/// The chart as an SVG document.
pub fn svg(c: &Chart) -> Result<String, PlotError> {
    let xs = c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = c.series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let (x0, x1) = c.x_range.unwrap_or_else(|| data_range(xs, c.log_x));
    let (y0, mut y1) = c.y_range.unwrap_or_else(|| data_range(ys, c.log_y));
    // Room above the data for the legend on a linear y axis: the data keep
    // the lower part of the plot, the legend box the upper part.
    let entries = c.series.iter().filter(|s| s.label.is_some()).count();
    if entries > 0 && !c.log_y {
        let plot_h = (c.size.1 as f64 - 110.0).max(100.0);
        let legend_h = 24.0 + 17.0 * entries as f64;
        let f = (legend_h / plot_h).min(0.6);
        y1 = y0 + (y1 - y0) / (1.0 - f);
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, c.size).into_drawing_area();
        let r = match (c.log_x, c.log_y) {
            (false, false) => draw(&root, c, x0..x1, y0..y1),
            (true, false) => draw(&root, c, (x0..x1).log_scale(), y0..y1),
            (false, true) => draw(&root, c, x0..x1, (y0..y1).log_scale()),
            (true, true) => draw(&root, c, (x0..x1).log_scale(), (y0..y1).log_scale()),
        };
        r.map_err(|message| PlotError {
            title: c.title.clone(),
            message,
        })?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(-3.0), "-3");
        assert_eq!(tick(160.0), "160");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(2.5e-3), "0.003");
        assert_eq!(tick(-0.0), "0");
    }

    #[test]
    fn writes_svg_with_text_labels_and_legend() {
        let mut c = Chart::new("Increase against speed", "speed (km/h)", "increase (%)");
        c.series.push(Series::points(
            Some("pad force".into()),
            vec![(105.0, 30.0), (137.0, 40.0)],
            colour(0),
            Marker::Diamond,
            true,
        ));
        c.series.push(Series::line(
            Some("trend".into()),
            vec![(100.0, 28.0), (140.0, 41.0)],
            colour(1),
            Line::Dashed,
        ));
        let s = svg(&c).unwrap();
        assert!(
            s.starts_with("<svg") || s.starts_with("<?xml"),
            "{}",
            &s[..40]
        );
        assert!(s.contains("speed (km/h)") && s.contains("increase (%)"));
        assert!(s.contains("pad force") && s.contains("trend"));
        assert!(s.trim_end().ends_with("</svg>"));
        c.log_x = true;
        c.log_y = true;
        assert!(svg(&c).unwrap().contains("</svg>"));
    }
}
