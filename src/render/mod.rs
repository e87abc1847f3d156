//! Snapshots of a particle assembly: a cut through one `dump custom` frame, particles in a slab
//! around a plane drawn as circles of their radius, coloured by a dump column (e.g. `c_s[3]`
//! for sigma_zz*V), with a colour bar, a scale bar and an optional Berkovich indenter outline
//! (the exact section of the blunted pyramid of `crate::berkovich` by the cut plane).
//! Built as SVG and rasterised by resvg (tiny-skia) with DejaVu Sans compiled in: headless.
//!
//! Geometry: the plane `xz` is seen from -y (x to the right, z up), `yz` from +x (y right,
//! z up), `xy` from +z (x right, y up). Particles whose centre lies within thickness/2 of the
//! plane are drawn, farthest first. To extend: a new colour map is a row in [`Colormap`], a
//! new overlay is an SVG group appended in [`render_svg`].

pub mod dump;

use crate::berkovich::Berkovich;
use crate::error::{Error, Result};
use crate::math::Vec3;
use dump::Frame;
use std::fmt::Write as _;

/// Which plane the cut lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Plane {
    Xz,
    Yz,
    Xy,
}

impl Plane {
    /// (horizontal axis, vertical axis, normal axis) as coordinate indices.
    pub fn axes(self) -> (usize, usize, usize) {
        match self {
            Plane::Xz => (0, 2, 1),
            Plane::Yz => (1, 2, 0),
            Plane::Xy => (0, 1, 2),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Colormap {
    /// Perceptually uniform, dark blue to yellow.
    Viridis,
    /// Diverging blue - grey - red (Moreland), for signed quantities such as stress.
    Coolwarm,
}

const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 82, 139],
    [44, 114, 142],
    [33, 145, 140],
    [40, 174, 128],
    [94, 201, 98],
    [173, 220, 48],
    [253, 231, 37],
];
const COOLWARM: [[u8; 3]; 5] = [
    [59, 76, 192],
    [141, 176, 254],
    [221, 221, 221],
    [244, 154, 123],
    [180, 4, 38],
];

impl Colormap {
    /// Colour at t in [0, 1] (clamped), linear between the control points.
    pub fn rgb(self, t: f64) -> [u8; 3] {
        let table: &[[u8; 3]] = match self {
            Colormap::Viridis => &VIRIDIS,
            Colormap::Coolwarm => &COOLWARM,
        };
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let x = t * (table.len() - 1) as f64;
        let k = (x.floor() as usize).min(table.len() - 2);
        let f = x - k as f64;
        let mut c = [0u8; 3];
        for (ch, out) in c.iter_mut().enumerate() {
            let a = table[k][ch] as f64;
            let b = table[k + 1][ch] as f64;
            *out = (a + f * (b - a)).round() as u8;
        }
        c
    }
}

/// The blunted Berkovich indenter to outline: lowest tip point and shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Indenter {
    pub tip: [f64; 3],
    pub radius: f64,
    pub angle_deg: f64,
    pub azimuth_deg: f64,
}

/// What to draw and how.
#[derive(Clone, Debug)]
pub struct View {
    pub plane: Plane,
    /// Coordinate of the plane along its normal; `None`: the box centre.
    pub position: Option<f64>,
    /// Slab thickness; `None`: the mean particle diameter.
    pub thickness: Option<f64>,
    /// Visible window (umin, umax, vmin, vmax) in the plane; `None`: the box.
    pub window: Option<[f64; 4]>,
    pub column: String,
    /// Colour range; `None`: min and max over the drawn particles.
    pub range: Option<(f64, f64)>,
    pub colormap: Colormap,
    /// Image width in pixels.
    pub width: u32,
    /// Radius for dumps without a radius/diameter column.
    pub radius: Option<f64>,
    pub indenter: Option<Indenter>,
    /// Length unit printed on the scale bar.
    pub unit: String,
}

impl Default for View {
    fn default() -> Self {
        View {
            plane: Plane::Xz,
            position: None,
            thickness: None,
            window: None,
            column: "z".into(),
            range: None,
            colormap: Colormap::Viridis,
            width: 1000,
            radius: None,
            indenter: None,
            unit: "nm".into(),
        }
    }
}

const LEFT: f64 = 70.0;
const RIGHT: f64 = 150.0;
const TOP: f64 = 50.0;
const BOTTOM: f64 = 70.0;

/// The pixel layout of one image: window to pixel mapping.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    pub window: [f64; 4],
    pub scale: f64,
    pub width: f64,
    pub height: f64,
    pub plot_h: f64,
}

impl Layout {
    /// Pixel (x, y) of in-plane coordinates (u, v); y grows downward.
    pub fn pixel(&self, u: f64, v: f64) -> (f64, f64) {
        (
            LEFT + (u - self.window[0]) * self.scale,
            TOP + (self.window[3] - v) * self.scale,
        )
    }
}

/// The layout `view` gives `frame`.
pub fn layout(frame: &Frame, view: &View) -> Result<Layout> {
    let (iu, iv, _) = view.plane.axes();
    let w = view.window.unwrap_or([
        frame.bounds[iu][0],
        frame.bounds[iu][1],
        frame.bounds[iv][0],
        frame.bounds[iv][1],
    ]);
    if !(w[1] > w[0] && w[3] > w[2]) || w.iter().any(|x| !x.is_finite()) {
        return Err(Error::new(format!(
            "render: empty or invalid window {} {} {} {}",
            w[0], w[1], w[2], w[3]
        )));
    }
    if view.width < 300 {
        return Err(Error::new("render: --width must be at least 300 pixels"));
    }
    let plot_w = view.width as f64 - LEFT - RIGHT;
    let scale = plot_w / (w[1] - w[0]);
    let plot_h = (w[3] - w[2]) * scale;
    if plot_h > 20000.0 {
        return Err(Error::new(
            "render: the window is too tall for the image width",
        ));
    }
    Ok(Layout {
        window: w,
        scale,
        width: view.width as f64,
        height: TOP + plot_h.max(160.0) + BOTTOM,
        plot_h,
    })
}

/// A drawn particle: in-plane centre, radius, value, distance behind the plane.
struct Disk {
    u: f64,
    v: f64,
    r: f64,
    value: f64,
    depth: f64,
}

fn radii(frame: &Frame, view: &View) -> Result<Vec<f64>> {
    if let Some(r) = frame.column("radius") {
        return Ok(r);
    }
    if let Some(d) = frame.column("diameter") {
        return Ok(d.into_iter().map(|d| 0.5 * d).collect());
    }
    view.radius.map(|r| vec![r; frame.natoms()]).ok_or_else(|| {
        Error::new("render: the dump has no radius or diameter column: give --radius")
    })
}

fn disks(frame: &Frame, view: &View) -> Result<(Vec<Disk>, f64)> {
    let (iu, iv, inn) = view.plane.axes();
    let values = frame.column(&view.column).ok_or_else(|| {
        Error::new(format!(
            "render: the dump has no column '{}' (columns: {})",
            view.column,
            frame.columns.join(" ")
        ))
    })?;
    let x = frame.positions()?;
    let r = radii(frame, view)?;
    let n = x.len();
    let thickness = view.thickness.unwrap_or_else(|| {
        if n == 0 {
            1.0
        } else {
            2.0 * r.iter().sum::<f64>() / n as f64
        }
    });
    let plane = view
        .position
        .unwrap_or(0.5 * (frame.bounds[inn][0] + frame.bounds[inn][1]));
    let mut out: Vec<Disk> = (0..n)
        .filter(|&i| (x[i][inn] - plane).abs() <= 0.5 * thickness)
        .map(|i| Disk {
            u: x[i][iu],
            v: x[i][iv],
            r: r[i],
            value: values[i],
            // xz is seen from -y and xy from +z: "behind" is +y, -z; yz from +x: behind is -x.
            depth: match view.plane {
                Plane::Xz => x[i][inn] - plane,
                Plane::Yz | Plane::Xy => plane - x[i][inn],
            },
        })
        .collect();
    out.sort_by(|a, b| b.depth.total_cmp(&a.depth));
    Ok((out, plane))
}

fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A short number for labels.
fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{:.4}", v);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{:.3e}", v)
    }
}

/// 1, 2 or 5 times a power of ten, about a fifth of `span`.
fn nice_length(span: f64) -> f64 {
    let raw = span / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// The lower outline of the indenter section by the cut plane: in-plane points (u, v) where
/// the blunted surface crosses the plane, left to right (the solid lies above them).
pub fn indenter_outline(
    ind: &Indenter,
    view: &View,
    plane: f64,
    window: [f64; 4],
) -> Vec<(f64, f64)> {
    let (iu, iv, inn) = view.plane.axes();
    if iv != 2 {
        return Vec::new();
    }
    let g = Berkovich::new(
        ind.radius,
        ind.angle_deg.to_radians(),
        ind.azimuth_deg.to_radians(),
    );
    let tip = Vec3::new(ind.tip[0], ind.tip[1], ind.tip[2]);
    let local = |u: f64, v: f64| {
        let mut p = [0.0; 3];
        p[iu] = u;
        p[iv] = v;
        p[inn] = plane;
        Vec3::new(p[0], p[1], p[2]) - tip
    };
    let top = window[3].max(ind.tip[2]) + (window[3] - window[2]);
    let samples = 600;
    let mut out = Vec::new();
    for s in 0..=samples {
        let u = window[0] + (window[1] - window[0]) * s as f64 / samples as f64;
        if !g.contains(local(u, top)) {
            continue;
        }
        // The section is convex and open upward: bisect for its lower boundary.
        let (mut lo, mut hi) = (ind.tip[2] - 1e-9, top);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if g.contains(local(u, mid)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        out.push((u, hi));
    }
    out
}

/// The image as SVG text.
pub fn render_svg(frame: &Frame, view: &View) -> Result<String> {
    let lay = layout(frame, view)?;
    let (disks, plane) = disks(frame, view)?;
    let (lo, hi) = match view.range {
        Some(r) => r,
        None => {
            let lo = disks.iter().map(|d| d.value).fold(f64::INFINITY, f64::min);
            let hi = disks
                .iter()
                .map(|d| d.value)
                .fold(f64::NEG_INFINITY, f64::max);
            if lo.is_finite() {
                (lo, hi)
            } else {
                (0.0, 1.0)
            }
        }
    };
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let pad = 0.5 * lo.abs().max(1e-12);
        (lo - pad, hi + pad)
    };
    let t_of = |v: f64| (v - lo) / (hi - lo);
    let (w, h) = (lay.width, lay.height);
    let (x0, y0) = lay.pixel(lay.window[0], lay.window[3]);
    let pw = w - LEFT - RIGHT;
    let ph = lay.plot_h;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans">"#
    );
    let _ = write!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = write!(
        s,
        r#"<clipPath id="plot"><rect x="{x0}" y="{y0}" width="{pw}" height="{ph}"/></clipPath>"#
    );
    let _ = write!(s, "<g clip-path=\"url(#plot)\">");
    for d in &disks {
        let (cx, cy) = lay.pixel(d.u, d.v);
        let r = d.r * lay.scale;
        let sw = (0.08 * r).min(0.8);
        let _ = write!(
            s,
            r##"<circle cx="{cx:.3}" cy="{cy:.3}" r="{r:.3}" fill="{}" stroke="#303030" stroke-width="{sw:.3}"/>"##,
            hex(view.colormap.rgb(t_of(d.value)))
        );
    }
    if let Some(ind) = &view.indenter {
        let pts = indenter_outline(ind, view, plane, lay.window);
        if pts.len() >= 2 {
            let mut path = String::new();
            let top_y = y0 - 10.0;
            let (fx, _) = lay.pixel(pts[0].0, pts[0].1);
            let _ = write!(path, "M{fx:.2},{top_y:.2}");
            for &(u, v) in &pts {
                let (px, py) = lay.pixel(u, v);
                let _ = write!(path, " L{px:.2},{py:.2}");
            }
            let (lx, _) = lay.pixel(pts[pts.len() - 1].0, 0.0);
            let _ = write!(path, " L{lx:.2},{top_y:.2} Z");
            let _ = write!(
                s,
                r##"<path d="{path}" fill="#9a9a9a" fill-opacity="0.45" stroke="black" stroke-width="1.6"/>"##
            );
        }
    }
    s.push_str("</g>");
    let _ = write!(
        s,
        r##"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="black" stroke-width="1"/>"##
    );
    // Title.
    let names = ["x", "y", "z"];
    let (_, _, inn) = view.plane.axes();
    let thickness = view.thickness.map(fmt_num).unwrap_or_else(|| "d".into());
    let _ = write!(
        s,
        r#"<text x="{LEFT}" y="30" font-size="17">{} at step {}: slab {} = {} ± {}/2 ({} particles)</text>"#,
        esc(&view.column),
        frame.step,
        names[inn],
        fmt_num(plane),
        esc(&thickness),
        disks.len()
    );
    // Scale bar.
    let len = nice_length(lay.window[1] - lay.window[0]);
    let by = y0 + ph + 35.0;
    let bx1 = LEFT + len * lay.scale;
    let _ = write!(
        s,
        r#"<line x1="{LEFT}" y1="{by}" x2="{bx1}" y2="{by}" stroke="black" stroke-width="4"/><text x="{}" y="{}" font-size="14">{} {}</text>"#,
        bx1 + 10.0,
        by + 5.0,
        fmt_num(len),
        esc(&view.unit)
    );
    // Colour bar.
    let cbx = w - RIGHT + 25.0;
    let cbw = 22.0;
    let cbh = ph.max(160.0).min(h - TOP - BOTTOM);
    let steps = 128;
    for k in 0..steps {
        let t = (k as f64 + 0.5) / steps as f64;
        let y = y0 + cbh * (1.0 - (k + 1) as f64 / steps as f64);
        let _ = write!(
            s,
            r#"<rect x="{cbx}" y="{y:.3}" width="{cbw}" height="{:.3}" fill="{}"/>"#,
            cbh / steps as f64 + 0.5,
            hex(view.colormap.rgb(t))
        );
    }
    let _ = write!(
        s,
        r#"<rect x="{cbx}" y="{y0}" width="{cbw}" height="{cbh}" fill="none" stroke="black"/>"#
    );
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let y = y0 + cbh * (1.0 - f);
        let _ = write!(
            s,
            r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="black"/><text x="{}" y="{}" font-size="12">{}</text>"#,
            cbx + cbw,
            cbx + cbw + 5.0,
            cbx + cbw + 8.0,
            y + 4.0,
            fmt_num(lo + f * (hi - lo))
        );
    }
    let _ = write!(
        s,
        r#"<text x="{cbx}" y="{}" font-size="13">{}</text>"#,
        y0 - 8.0,
        esc(&view.column)
    );
    s.push_str("</svg>");
    Ok(s)
}

/// The image as an RGBA pixmap.
pub fn render_pixmap(frame: &Frame, view: &View) -> Result<resvg::tiny_skia::Pixmap> {
    use resvg::{tiny_skia, usvg};
    let svg = render_svg(frame, view)?;
    let mut opt = usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    };
    opt.fontdb_mut()
        .load_font_data(dejavu::sans::regular().to_vec());
    let tree = usvg::Tree::from_str(&svg, &opt).map_err(|e| Error::new(format!("render: {e}")))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| Error::new("render: cannot allocate the image"))?;
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

/// The image as PNG bytes.
pub fn render_png(frame: &Frame, view: &View) -> Result<Vec<u8>> {
    render_pixmap(frame, view)?
        .encode_png()
        .map_err(|e| Error::new(format!("PNG encoding: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colormap_ends_and_middle() {
        assert_eq!(Colormap::Viridis.rgb(0.0), [68, 1, 84]);
        assert_eq!(Colormap::Viridis.rgb(1.0), [253, 231, 37]);
        assert_eq!(Colormap::Viridis.rgb(2.0), [253, 231, 37]);
        assert_eq!(Colormap::Coolwarm.rgb(0.5), [221, 221, 221]);
        assert_eq!(Colormap::Coolwarm.rgb(0.125), [100, 126, 223]);
    }

    #[test]
    fn nice_lengths() {
        assert_eq!(nice_length(100.0), 20.0);
        assert_eq!(nice_length(700.0), 100.0);
        assert_eq!(nice_length(30.0), 5.0);
    }

    #[test]
    fn indenter_outline_is_the_tip_sphere_near_the_axis() {
        // Tip at (0, 0, 10), R 5: in the plane through the axis, near u = 0 the outline is the
        // tip sphere z = 10 + R - sqrt(R^2 - u^2).
        let ind = Indenter {
            tip: [0.0, 0.0, 10.0],
            radius: 5.0,
            angle_deg: 65.27,
            azimuth_deg: 0.0,
        };
        let view = View::default();
        let pts = indenter_outline(&ind, &view, 0.0, [-1.0, 1.0, 0.0, 30.0]);
        assert_eq!(pts.len(), 601);
        for (u, v) in pts {
            let want = 10.0 + 5.0 - (25.0 - u * u).sqrt();
            assert!((v - want).abs() < 1e-6, "u {u}: {v} vs {want}");
        }
        // Far out, the faces: the outline rises with the face slope, above the sphere.
        let far = indenter_outline(&ind, &view, 0.0, [20.0, 21.0, 0.0, 60.0]);
        assert!(far.iter().all(|&(_, v)| v > 15.0));
    }
}
