//! Line plots written as SVG (hand-written, no dependencies). Placeholder implementation of the
//! shared plotting API: series of (x, y) points, dashed or with markers, vertical and
//! horizontal reference lines, axes with ticks and labels.

use crate::error::{Error, Result};
use std::fmt::Write;

pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
    pub markers: bool,
}

pub struct Figure {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub series: Vec<Series>,
    pub vlines: Vec<(f64, String)>,
    pub hlines: Vec<(f64, String)>,
}

const W: f64 = 800.0;
const H: f64 = 560.0;
const L: f64 = 80.0;
const R: f64 = 190.0;
const T: f64 = 50.0;
const B: f64 = 60.0;
const COLORS: &[&str] = &[
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
];

/// About 6 "nice" tick values covering lo..hi.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-300);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let mut v = Vec::new();
    let mut t = (lo / step).ceil() * step;
    while t <= hi + 1e-9 * span {
        v.push(if t.abs() < 1e-12 * span { 0.0 } else { t });
        t += step;
    }
    v
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Write `fig` as an SVG file.
pub fn write_svg(fig: &Figure, path: &std::path::Path) -> Result<()> {
    let pts = fig.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    for (v, _) in &fig.hlines {
        y0 = y0.min(*v);
        y1 = y1.max(*v);
    }
    if x0 > x1 {
        return Err(Error::new("plot: no finite points to draw"));
    }
    if x1 == x0 {
        x1 = x0 + 1.0;
    }
    if y1 == y0 {
        y1 = y0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    let (y0, y1) = (y0 - pad, y1 + pad);
    let sx = |x: f64| L + (x - x0) / (x1 - x0) * (W - L - R);
    let sy = |y: f64| H - B - (y - y0) / (y1 - y0) * (H - T - B);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="28" text-anchor="middle" font-size="16">{}</text>"#,
        (L + W - R) / 2.0,
        esc(&fig.title)
    );
    // Axes box, ticks, grid.
    let _ = writeln!(
        s,
        r#"<rect x="{L}" y="{T}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        W - L - R,
        H - T - B
    );
    for t in ticks(x0, x1) {
        let x = sx(t);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.2}" y1="{T}" x2="{x:.2}" y2="{}" stroke="#ddd"/><text x="{x:.2}" y="{}" text-anchor="middle">{}</text>"##,
            H - B,
            H - B + 18.0,
            fmt_tick(t)
        );
    }
    for t in ticks(y0, y1) {
        let y = sy(t);
        let _ = writeln!(
            s,
            r##"<line x1="{L}" y1="{y:.2}" x2="{}" y2="{y:.2}" stroke="#ddd"/><text x="{}" y="{:.2}" text-anchor="end">{}</text>"##,
            W - R,
            L - 6.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        (L + W - R) / 2.0,
        H - 15.0,
        esc(&fig.xlabel)
    );
    let _ = writeln!(
        s,
        r#"<text x="20" y="{}" text-anchor="middle" transform="rotate(-90 20 {})">{}</text>"#,
        (T + H - B) / 2.0,
        (T + H - B) / 2.0,
        esc(&fig.ylabel)
    );
    for (k, (v, label)) in fig.vlines.iter().enumerate() {
        if *v >= x0 && *v <= x1 {
            let x = sx(*v);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{T}" x2="{x:.2}" y2="{}" stroke="#555" stroke-dasharray="2,3"/><text x="{:.2}" y="{}" font-size="11">{}</text>"##,
                H - B,
                x + 3.0,
                T + 14.0 + 14.0 * k as f64,
                esc(label)
            );
        }
    }
    for (v, label) in &fig.hlines {
        let y = sy(*v);
        let _ = writeln!(
            s,
            r##"<line x1="{L}" y1="{y:.2}" x2="{}" y2="{y:.2}" stroke="#555" stroke-dasharray="2,3"/><text x="{}" y="{:.2}" font-size="11" text-anchor="end">{}</text>"##,
            W - R,
            W - R - 4.0,
            y - 4.0,
            esc(label)
        );
    }
    let _ = writeln!(
        s,
        r#"<clipPath id="plot"><rect x="{L}" y="{T}" width="{}" height="{}"/></clipPath>"#,
        W - L - R,
        H - T - B
    );
    for (k, ser) in fig.series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let d: Vec<String> = ser
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .map(|&(x, y)| format!("{:.2},{:.2}", sx(x), sy(y)))
            .collect();
        let dash = if ser.dashed {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<polyline clip-path="url(#plot)" fill="none" stroke="{c}" stroke-width="2"{dash} points="{}"/>"#,
            d.join(" ")
        );
        if ser.markers {
            for p in &d {
                let (x, y) = p.split_once(',').unwrap_or(("0", "0"));
                let _ = writeln!(s, r#"<circle cx="{x}" cy="{y}" r="3" fill="{c}"/>"#);
            }
        }
        let ly = T + 20.0 + 22.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{}" y1="{ly}" x2="{}" y2="{ly}" stroke="{c}" stroke-width="2"{dash}/><text x="{}" y="{}">{}</text>"#,
            W - R + 12.0,
            W - R + 42.0,
            W - R + 48.0,
            ly + 4.0,
            esc(&ser.label)
        );
    }
    s.push_str("</svg>\n");
    std::fs::write(path, s).map_err(|e| Error::new(format!("cannot write {}: {e}", path.display())))
}

fn fmt_tick(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_an_svg_with_every_series() {
        let fig = Figure {
            title: "t".into(),
            xlabel: "x".into(),
            ylabel: "y".into(),
            series: vec![
                Series {
                    label: "a<b".into(),
                    points: vec![(0.0, 0.0), (1.0, 1.0)],
                    dashed: false,
                    markers: true,
                },
                Series {
                    label: "b".into(),
                    points: vec![(0.0, 1.0), (1.0, -1.0)],
                    dashed: true,
                    markers: false,
                },
            ],
            vlines: vec![(0.5, "v".into())],
            hlines: vec![(0.0, "h".into())],
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.svg");
        write_svg(&fig, &p).unwrap();
        let s = std::fs::read_to_string(&p).unwrap();
        assert_eq!(s.matches("<polyline").count(), 2);
        assert!(s.contains("a&lt;b"));
        let t = ticks(0.0, 1.0);
        assert_eq!(t.len(), 6);
        assert_eq!((t[0], t[5]), (0.0, 1.0));
    }
}
