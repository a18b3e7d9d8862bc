//! Small figure description rendered with plotters' SVG backend: panels of labelled line
//! series and marker sets, each with a legend. Kept generic so each thesis figure is a
//! few lines of data, not of drawing code.
//!
//! Sub-pixel output: plotters rounds every coordinate to a whole backend pixel, which
//! draws a near-flat curve as a staircase. The figure is therefore drawn on a backend
//! [`SCALE`] times larger (every size below is multiplied by it) and shown at its nominal
//! size through the SVG `viewBox`, so coordinates resolve 1/[`SCALE`] of a pixel — two
//! decimals — at about the file size of whole pixels.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::CliResult;

/// Backend pixels per displayed pixel (see the module docs).
pub const SCALE: u32 = 100;

/// `n` displayed pixels in backend pixels.
const fn px(n: u32) -> u32 {
    n * SCALE
}

/// `n` displayed pixels as a signed backend offset.
const fn off(n: i32) -> i32 {
    n * SCALE as i32
}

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

/// A labelled set of markers; each point has its own colour (e.g. that of its curve).
/// The legend entry takes the points' colour when they all share one, else black.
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
    /// Axis ranges and how series are labelled.
    pub options: PanelOptions,
}

/// Optional settings of a [`Panel`] (the default: ranges from the data, a legend).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PanelOptions {
    /// Fixed x range instead of the padded data bounds.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range instead of the padded data bounds.
    pub y_range: Option<(f64, f64)>,
    /// Label each series with its name at its last point instead of in the legend (many
    /// series, e.g. one per record).
    pub end_labels: bool,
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
        let (x0, x1) = self.options.x_range.unwrap_or_else(|| pad(x0, x1));
        let (y0, y1) = self.options.y_range.unwrap_or_else(|| pad(y0, y1));
        (x0, x1, y0, y1)
    }
}

fn perr(e: impl std::fmt::Display) -> String {
    format!("cannot draw the figure: {e}")
}

/// Renders panels laid out in `(rows, cols)` to an SVG document of `size` (displayed)
/// pixels, under an optional overall caption.
pub fn render_svg(
    caption: Option<&str>,
    panels: &[Panel],
    layout: (usize, usize),
    size: (u32, u32),
) -> CliResult<String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (px(size.0), px(size.1))).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let body = match caption {
            Some(c) => titled(&root, c, 22)?,
            None => root.clone(),
        };
        for (panel, area) in panels.iter().zip(body.split_evenly(layout).iter()) {
            draw_panel(panel, area)?;
        }
        root.present().map_err(perr)?;
    }
    // Displayed size: the nominal pixels (the viewBox keeps the backend's).
    let backend = format!("width=\"{}\" height=\"{}\"", px(size.0), px(size.1));
    let shown = format!("width=\"{}\" height=\"{}\"", size.0, size.1);
    Ok(outline_rects(&buf.replacen(&backend, &shown, 1)))
}

/// plotters writes a rectangle's outline (the legend's frame) without a stroke width,
/// i.e. one backend pixel: give it one displayed pixel.
fn outline_rects(svg: &str) -> String {
    let width = format!(" stroke-width=\"{SCALE}\"/>");
    let mut out = String::with_capacity(svg.len() + 64);
    for line in svg.split_inclusive('\n') {
        let outlined = line.starts_with("<rect")
            && !line.contains("stroke=\"none\"")
            && !line.contains("stroke-width");
        match line.trim_end().strip_suffix("/>") {
            Some(head) if outlined => {
                out.push_str(head);
                out.push_str(&width);
                out.push_str(&line[line.trim_end().len()..]);
            }
            _ => out.push_str(line),
        }
    }
    out
}

/// `area` below a caption of `size` (displayed pixels) centred at its top, with 5 pixels
/// above and below it (plotters' own `titled` pads by 5 backend pixels, which the scaled
/// backend would shrink to nothing).
fn titled<'a>(
    area: &DrawingArea<SVGBackend<'a>, plotters::coord::Shift>,
    text: &str,
    size: u32,
) -> CliResult<DrawingArea<SVGBackend<'a>, plotters::coord::Shift>> {
    let style = ("sans-serif", px(size))
        .into_text_style(area)
        .pos(Pos::new(HPos::Center, VPos::Top));
    let (_, h) = area.estimate_text_size(text, &style).map_err(perr)?;
    let (w, _) = area.dim_in_pixel();
    area.draw_text(text, &style, ((w / 2) as i32, off(5)))
        .map_err(perr)?;
    Ok(area.split_vertically(h + px(10)).1)
}

/// The one colour every point has, if they share one.
fn common_color(points: &[(f64, f64, RGBColor)]) -> Option<RGBColor> {
    let first = points.first()?.2;
    points.iter().all(|p| p.2 == first).then_some(first)
}

fn draw_panel(
    panel: &Panel,
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
) -> CliResult<()> {
    let (x0, x1, y0, y1) = panel.bounds();
    let font = |n: u32| ("sans-serif", px(n));
    let area = titled(area, &panel.title, 18)?;
    let mut chart = ChartBuilder::on(&area)
        .margin(px(12))
        .x_label_area_size(px(45))
        .y_label_area_size(px(60))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(perr)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(font(14))
        .axis_desc_style(font(14))
        .set_all_tick_mark_size(px(5))
        .axis_style(BLACK.stroke_width(px(1)))
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(px(1)))
        .light_line_style(RGBColor(235, 235, 235).stroke_width(px(1)))
        .draw()
        .map_err(perr)?;
    let mut legend = false;
    for s in &panel.series {
        let c = s.color;
        let drawn = chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                c.stroke_width(px(2)),
            ))
            .map_err(perr)?;
        // An unlabelled series (one of many) has no legend entry; with end labels the
        // name goes at the curve's last point.
        if s.label.is_empty() {
            continue;
        }
        if panel.options.end_labels {
            if let Some(&end) = s
                .points
                .iter()
                .rev()
                .find(|(x, y)| x.is_finite() && y.is_finite())
            {
                // Right of the end point, or left of it in the right fifth of the
                // panel (where the name would run off the chart).
                let left = end.0 > x0 + 0.8 * (x1 - x0);
                let (h, dx) = if left {
                    (HPos::Right, off(-4))
                } else {
                    (HPos::Left, off(4))
                };
                let style = font(11)
                    .into_text_style(&area)
                    .color(&c)
                    .pos(Pos::new(h, VPos::Bottom));
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(end) + Text::new(s.label.clone(), (dx, off(-2)), style),
                    ))
                    .map_err(perr)?;
            }
        } else {
            legend = true;
            drawn.label(s.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + off(20), y)], c.stroke_width(px(2)))
            });
        }
    }
    for m in panel.markers.iter().filter(|m| !m.points.is_empty()) {
        legend = true;
        let label = m.label.as_str();
        let pts = m.points.iter();
        let k = common_color(&m.points).unwrap_or(BLACK);
        match m.marker {
            Marker::Circle => {
                chart
                    .draw_series(pts.map(|&(x, y, c)| Circle::new((x, y), px(5), c.filled())))
                    .map_err(perr)?
                    .label(label)
                    .legend(move |(x, y)| Circle::new((x + off(10), y), px(5), k.filled()));
            }
            Marker::Cross => {
                chart
                    .draw_series(
                        pts.map(|&(x, y, c)| Cross::new((x, y), px(6), c.stroke_width(px(2)))),
                    )
                    .map_err(perr)?
                    .label(label)
                    .legend(move |(x, y)| {
                        Cross::new((x + off(10), y), px(6), k.stroke_width(px(2)))
                    });
            }
            Marker::Triangle => {
                chart
                    .draw_series(
                        pts.map(|&(x, y, c)| TriangleMarker::new((x, y), px(6), c.filled())),
                    )
                    .map_err(perr)?
                    .label(label)
                    .legend(move |(x, y)| TriangleMarker::new((x + off(10), y), px(6), k.filled()));
            }
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(panel.legend.clone())
            .margin(px(10))
            .legend_area_size(px(30))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.stroke_width(px(1)))
            .label_font(font(14))
            .draw()
            .map_err(perr)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(series: Vec<Series>, markers: Vec<Markers>) -> Panel {
        Panel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series,
            markers,
            legend: SeriesLabelPosition::UpperLeft,
            options: PanelOptions::default(),
        }
    }

    /// The `points` of every polyline drawn in `color`.
    fn polylines(svg: &str, color: RGBColor) -> Vec<Vec<(i64, i64)>> {
        let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", color.0, color.1, color.2);
        svg.lines()
            .filter(|l| l.starts_with("<polyline") && l.contains(&stroke))
            .map(|l| {
                let pts = l
                    .split("points=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap();
                pts.split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect()
            })
            .collect()
    }

    /// A line rising by a tenth of a displayed pixel per point is drawn with distinct
    /// sub-pixel coordinates, not as a staircase of whole pixels; the document shows at
    /// its nominal size.
    #[test]
    fn near_flat_curves_keep_sub_pixel_coordinates() {
        let points: Vec<(f64, f64)> = (0..=20).map(|i| (f64::from(i), f64::from(i))).collect();
        let series = Series {
            label: String::new(),
            color: COLORS[1],
            points,
        };
        let mut p = panel(vec![series], Vec::new());
        // y spans 0..20 on an axis to 4000: about 0.1 displayed pixel per step.
        p.options.y_range = Some((0.0, 4000.0));
        let svg = render_svg(None, &[p], (1, 1), (400, 900)).unwrap();
        assert!(
            svg.starts_with("<svg width=\"400\" height=\"900\" viewBox=\"0 0 40000 90000\""),
            "{}",
            &svg[..120]
        );
        let lines = polylines(&svg, COLORS[1]);
        assert_eq!(lines.len(), 1);
        let ys: Vec<i64> = lines[0].iter().map(|p| p.1).collect();
        assert!(
            ys.windows(2).all(|w| w[1] < w[0]),
            "every step moves: {ys:?}"
        );
        let whole = ys.iter().filter(|y| *y % i64::from(SCALE) == 0).count();
        assert!(whole < ys.len() / 2, "snapped to whole pixels: {ys:?}");
    }

    /// A marker set whose points share a colour has its legend entry in that colour; a
    /// mixed set's entry is black.
    #[test]
    fn legend_markers_take_the_points_colour() {
        let red = COLORS[3];
        let markers = |colors: [RGBColor; 2]| Markers {
            label: "m".into(),
            marker: Marker::Circle,
            points: vec![(0.0, 0.0, colors[0]), (1.0, 1.0, colors[1])],
        };
        let fill = |c: RGBColor| format!("fill=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
        let circles = |svg: &str, c: RGBColor| {
            svg.lines()
                .filter(|l| l.starts_with("<circle") && l.contains(&fill(c)))
                .count()
        };
        let one = render_svg(
            None,
            &[panel(vec![], vec![markers([red, red])])],
            (1, 1),
            (300, 300),
        );
        let one = one.unwrap();
        assert_eq!((circles(&one, red), circles(&one, BLACK)), (3, 0));
        let mixed = panel(vec![], vec![markers([red, COLORS[1]])]);
        let mixed = render_svg(None, &[mixed], (1, 1), (300, 300)).unwrap();
        assert_eq!((circles(&mixed, red), circles(&mixed, BLACK)), (1, 1));
        // The legend's frame is one displayed pixel wide.
        let frame = mixed
            .lines()
            .find(|l| l.starts_with("<rect") && l.contains("fill=\"none\""))
            .expect("a legend frame");
        assert!(
            frame.ends_with(&format!(" stroke-width=\"{SCALE}\"/>")),
            "{frame}"
        );
    }
}
