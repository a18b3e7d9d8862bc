//! Small figure description rendered with plotters' SVG backend: panels of labelled line
//! series and marker sets, each with a legend. Kept generic so each thesis figure is a
//! few lines of data, not of drawing code.

use plotters::prelude::*;

use crate::CliResult;

/// Line colours, one per series in order (distinct on white, colour-blind tolerable).
pub const COLORS: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(0, 90, 200),
    RGBColor(0, 150, 70),
    RGBColor(220, 40, 30),
    RGBColor(160, 60, 180),
    RGBColor(230, 140, 0),
];

/// A labelled polyline.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Colour of line and legend.
    pub color: RGBColor,
    /// Points `(x, y)` in order.
    pub points: Vec<(f64, f64)>,
}

/// Marker shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Diagonal cross.
    Cross,
    /// Filled triangle.
    Triangle,
}

/// A labelled set of markers; each point has its own colour (e.g. that of its curve),
/// the legend entry is drawn in black.
#[derive(Debug, Clone)]
pub struct Markers {
    /// Legend label.
    pub label: String,
    /// Shape.
    pub marker: Marker,
    /// Points `(x, y, colour)`.
    pub points: Vec<(f64, f64, RGBColor)>,
}

/// One chart.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel caption.
    pub title: String,
    /// X axis label with unit, e.g. `u [mm]`.
    pub x_label: String,
    /// Y axis label with unit, e.g. `F [kN]`.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Marker sets (drawn on top).
    pub markers: Vec<Markers>,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
}

impl Panel {
    /// Data bounds padded by 5 % (never empty).
    fn bounds(&self) -> (f64, f64, f64, f64) {
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .chain(
                self.markers
                    .iter()
                    .flat_map(|m| m.points.iter().map(|&(x, y, _)| (x, y))),
            )
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        let pad = |a: f64, b: f64| {
            if a > b {
                (-1.0, 1.0)
            } else if b - a < 1e-12 * (1.0 + a.abs()) {
                (a - 1.0, b + 1.0)
            } else {
                let d = 0.05 * (b - a);
                (a - d, b + d)
            }
        };
        let (x0, x1) = pad(x0, x1);
        let (y0, y1) = pad(y0, y1);
        (x0, x1, y0, y1)
    }
}

fn perr(e: impl std::fmt::Display) -> String {
    format!("cannot draw the figure: {e}")
}

/// Renders panels laid out in `(rows, cols)` to an SVG document of `size` pixels, under
/// an optional overall caption.
pub fn render_svg(
    caption: Option<&str>,
    panels: &[Panel],
    layout: (usize, usize),
    size: (u32, u32),
) -> CliResult<String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let body = match caption {
            Some(c) => root.titled(c, ("sans-serif", 22)).map_err(perr)?,
            None => root.clone(),
        };
        for (panel, area) in panels.iter().zip(body.split_evenly(layout).iter()) {
            draw_panel(panel, area)?;
        }
        root.present().map_err(perr)?;
    }
    Ok(buf)
}

fn draw_panel(
    panel: &Panel,
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
) -> CliResult<()> {
    let (x0, x1, y0, y1) = panel.bounds();
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(perr)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(perr)?;
    for s in &panel.series {
        let c = s.color;
        let drawn = chart
            .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(2)))
            .map_err(perr)?;
        // An unlabelled series (one of many, e.g. a curve per record) has no legend entry.
        if !s.label.is_empty() {
            drawn.label(s.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
            });
        }
    }
    for m in panel.markers.iter().filter(|m| !m.points.is_empty()) {
        let label = m.label.as_str();
        let pts = m.points.iter();
        match m.marker {
            Marker::Circle => {
                chart
                    .draw_series(pts.map(|&(x, y, c)| Circle::new((x, y), 5, c.filled())))
                    .map_err(perr)?
                    .label(label)
                    .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
            }
            Marker::Cross => {
                chart
                    .draw_series(pts.map(|&(x, y, c)| Cross::new((x, y), 6, c.stroke_width(2))))
                    .map_err(perr)?
                    .label(label)
                    .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
            }
            Marker::Triangle => {
                chart
                    .draw_series(pts.map(|&(x, y, c)| TriangleMarker::new((x, y), 6, c.filled())))
                    .map_err(perr)?
                    .label(label)
                    .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, BLACK.filled()));
            }
        }
    }
    chart
        .configure_series_labels()
        .position(panel.legend.clone())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(perr)?;
    Ok(())
}
