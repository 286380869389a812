//! Line plots as SVG, written by hand (no plotting dependency): axes with units, ticks at round
//! numbers, a legend, and as many series as a figure needs.

use std::fmt::Write as _;

/// Width and height of a figure, pixels.
const SIZE: (f64, f64) = (860.0, 480.0);

/// Margins: left, right, top, bottom.
const MARGIN: (f64, f64, f64, f64) = (80.0, 190.0, 46.0, 58.0);

/// Colours of the series, in order.
const PALETTE: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    "#bcbd22", "#7f7f7f",
];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Line,
    /// A dashed line (limits, bounds).
    Dashed,
    /// Dots only.
    Dots,
    /// A solid line with a dot at every point (few points, as in sweeps).
    LineDots,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<[f64; 2]>,
    /// How to draw it.
    pub style: Style,
    /// Colour: the one of the series at this index of the figure (`None`: its own).
    pub same_colour_as: Option<usize>,
}

impl Series {
    /// A series drawn as `style`.
    pub fn new(name: impl Into<String>, points: Vec<[f64; 2]>, style: Style) -> Self {
        Self {
            name: name.into(),
            points,
            style,
            same_colour_as: None,
        }
    }

    /// An unnamed series (no legend entry) in the colour of the figure's series `index`: the
    /// dots of a line drawn as a line, say.
    pub fn companion(index: usize, points: Vec<[f64; 2]>, style: Style) -> Self {
        Self {
            same_colour_as: Some(index),
            ..Self::new("", points, style)
        }
    }
}

/// A figure: title, axis labels with units, series.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// x-axis label, with its unit.
    pub x_label: String,
    /// y-axis label, with its unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Whether x and y share one scale (paths in the plane).
    pub equal_axes: bool,
}

impl Figure {
    /// An empty figure.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            equal_axes: false,
        }
    }

    /// Adds a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The SVG document. A non-finite point breaks a line (and is not drawn).
    pub fn to_svg(&self) -> String {
        let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
        let all: Vec<[f64; 2]> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(finite).copied())
            .collect();
        let (mut x0, mut x1) = range(all.iter().map(|p| p[0]));
        let (mut y0, mut y1) = range(all.iter().map(|p| p[1]));
        let (w, h) = (SIZE.0 - MARGIN.0 - MARGIN.1, SIZE.1 - MARGIN.2 - MARGIN.3);
        if self.equal_axes {
            // One metre is as long on both axes: widen the narrower range.
            let scale = ((x1 - x0) / w).max((y1 - y0) / h);
            let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            (x0, x1) = (cx - 0.5 * scale * w, cx + 0.5 * scale * w);
            (y0, y1) = (cy - 0.5 * scale * h, cy + 0.5 * scale * h);
        }
        let px = |x: f64| MARGIN.0 + (x - x0) / (x1 - x0) * w;
        let py = |y: f64| MARGIN.2 + (y1 - y) / (y1 - y0) * h;
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="sans-serif" font-size="13">"#,
            SIZE.0, SIZE.1, SIZE.0, SIZE.1
        );
        let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="26" font-size="16" text-anchor="middle">{}</text>"#,
            MARGIN.0 + 0.5 * w,
            escape(&self.title)
        );
        // Grid, ticks and labels.
        for t in ticks(x0, x1) {
            let x = px(t);
            let _ = writeln!(
                svg,
                r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#e4e4e4"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
                MARGIN.2,
                MARGIN.2 + h,
                MARGIN.2 + h + 18.0,
                label(t)
            );
        }
        for t in ticks(y0, y1) {
            let y = py(t);
            let _ = writeln!(
                svg,
                r##"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
                MARGIN.0,
                MARGIN.0 + w,
                MARGIN.0 - 6.0,
                y + 4.0,
                label(t)
            );
        }
        let _ = writeln!(
            svg,
            r#"<rect x="{}" y="{}" width="{w}" height="{h}" fill="none" stroke="black"/>"#,
            MARGIN.0, MARGIN.2
        );
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            MARGIN.0 + 0.5 * w,
            SIZE.1 - 14.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            svg,
            r#"<text transform="translate(22 {}) rotate(-90)" text-anchor="middle">{}</text>"#,
            MARGIN.2 + 0.5 * h,
            escape(&self.y_label)
        );
        // Series, clipped to the plot area, and the legend.
        let _ = writeln!(
            svg,
            r#"<clipPath id="plot"><rect x="{}" y="{}" width="{w}" height="{h}"/></clipPath>"#,
            MARGIN.0, MARGIN.2
        );
        let mut legend_row = 0;
        for (i, s) in self.series.iter().enumerate() {
            let colour = PALETTE[s.same_colour_as.unwrap_or(i) % PALETTE.len()];
            if matches!(s.style, Style::Dots | Style::LineDots) {
                let _ = write!(svg, r#"<g clip-path="url(#plot)" fill="{colour}">"#);
                for p in s.points.iter().filter(finite) {
                    let _ = write!(
                        svg,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="2.5"/>"#,
                        px(p[0]),
                        py(p[1])
                    );
                }
                let _ = writeln!(svg, "</g>");
            }
            if s.style != Style::Dots {
                let dash = if s.style == Style::Dashed {
                    r#" stroke-dasharray="6 4""#
                } else {
                    ""
                };
                // A non-finite point breaks the line.
                for run in s.points.split(|p| !finite(&p)) {
                    if run.is_empty() {
                        continue;
                    }
                    let pts: Vec<String> = run
                        .iter()
                        .map(|p| format!("{:.2},{:.2}", px(p[0]), py(p[1])))
                        .collect();
                    let _ = writeln!(
                        svg,
                        r#"<polyline clip-path="url(#plot)" fill="none" stroke="{colour}" stroke-width="1.6"{dash} points="{}"/>"#,
                        pts.join(" ")
                    );
                }
            }
            if s.name.is_empty() {
                continue;
            }
            let ly = MARGIN.2 + 14.0 + 20.0 * legend_row as f64;
            legend_row += 1;
            let lx = MARGIN.0 + w + 14.0;
            let _ = writeln!(
                svg,
                r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{colour}" stroke-width="2.5"{}/><text x="{}" y="{}">{}</text>"#,
                lx + 24.0,
                if s.style == Style::Dashed {
                    r#" stroke-dasharray="6 4""#
                } else {
                    ""
                },
                lx + 30.0,
                ly + 4.0,
                escape(&s.name)
            );
        }
        svg.push_str("</svg>\n");
        svg
    }
}

/// The range of the values, widened a little (and made non-empty).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.04 * (hi - lo).max(1e-9 * (1.0 + lo.abs()));
    (lo - pad, hi + pad)
}

/// Ticks at round numbers (1, 2 or 5 × 10^k apart), about six of them.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 6.0;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * power);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick label without trailing noise.
fn label(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Escapes text for SVG.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(ticks(0.0, 6.0), vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let t = ticks(-0.13, 0.91);
        assert!(t.iter().all(|v| (-0.13..=0.91).contains(v)));
        assert_eq!(label(0.2 + 0.1), "0.3");
    }

    #[test]
    fn a_figure_has_its_series_labels_and_legend() {
        let svg = Figure::new("T & t", "λ [m]", "λ̇ [m/s]")
            .with(Series::new(
                "bound",
                vec![[0.0, 1.0], [1.0, 2.0]],
                Style::Dashed,
            ))
            .with(Series::new(
                "profile",
                vec![[0.0, 0.5], [1.0, f64::NAN]],
                Style::Line,
            ))
            .to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for text in [
            "T &amp; t",
            "λ [m]",
            "λ̇ [m/s]",
            "bound",
            "profile",
            "polyline",
        ] {
            assert!(svg.contains(text), "{text}");
        }
        assert!(!svg.contains("NaN"));
    }
}
