//! The LAMMPS `lattice` command: unit cell, basis, orientation, spacings, and the lattice
//! points `create_atoms box/region` fills, in LAMMPS's creation order.
//!
//! Transformation (LAMMPS lattice.cpp): box = R · (scale · P · l) + (xlat·ox, ylat·oy, zlat·oz)
//! with P the primitive vectors a1 a2 a3 as columns, R the normalised `orient` vectors as
//! rows, and the origin offset in units of the lattice spacings. `scale` is the lattice
//! constant, except in `units lj` where the argument is the reduced density rho* and
//! scale = (nbasis / (V_cell rho*))^(1/dim). The spacings xlattice.. are the extents of the
//! rotated, scaled unit cell (or `spacing` times scale).
//!
//! To add a style: give its basis and primitive vectors in `Lattice::parse`.

use crate::domain::Domain;
use crate::error::Result;
use crate::input::words::{unknown, Args};
use crate::math::Vec3;
use crate::units::{UnitStyle, Units};

/// Styles LAMMPS 2021 knows.
pub const STYLES: [&str; 10] = [
    "none", "sc", "bcc", "fcc", "hcp", "diamond", "sq", "sq2", "hex", "custom",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticeStyle {
    None,
    Sc,
    Bcc,
    Fcc,
    Hcp,
    Diamond,
    Sq,
    Sq2,
    Hex,
    Custom,
}

#[derive(Clone, Debug)]
pub struct Lattice {
    pub style: LatticeStyle,
    /// Lattice constant in box units (after the lj density conversion).
    pub scale: f64,
    /// Basis atoms in fractional cell coordinates, in definition order (basis index m).
    pub basis: Vec<[f64; 3]>,
    /// Primitive vectors as columns: primitive[row][col].
    primitive: [[f64; 3]; 3],
    priminv: [[f64; 3]; 3],
    /// Normalised orient vectors as rows.
    rotaterow: [[f64; 3]; 3],
    pub origin: [f64; 3],
    pub orient: [[i64; 3]; 3],
    pub xlattice: f64,
    pub ylattice: f64,
    pub zlattice: f64,
}

/// LAMMPS shrinks the insertion box by this fraction of the box length in periodic dims.
const PERIODIC_EPSILON: f64 = 1.0e-6;

impl Default for Lattice {
    /// The lattice LAMMPS starts with: `lattice none 1.0`.
    fn default() -> Self {
        Lattice::none(1.0)
    }
}

impl Lattice {
    /// `lattice none spacing`: no points; spacings only (for `units lattice`).
    pub fn none(spacing: f64) -> Lattice {
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        Lattice {
            style: LatticeStyle::None,
            scale: 1.0,
            basis: Vec::new(),
            primitive: id,
            priminv: id,
            rotaterow: id,
            origin: [0.0; 3],
            orient: [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            xlattice: spacing,
            ylattice: spacing,
            zlattice: spacing,
        }
    }

    /// Parse the arguments of a `lattice` command (style first).
    pub fn parse(args: &mut Args, units: &Units, dimension: usize) -> Result<Lattice> {
        let sw = args.word("style")?;
        let style = match sw.as_str() {
            "none" => LatticeStyle::None,
            "sc" => LatticeStyle::Sc,
            "bcc" => LatticeStyle::Bcc,
            "fcc" => LatticeStyle::Fcc,
            "hcp" => LatticeStyle::Hcp,
            "diamond" => LatticeStyle::Diamond,
            "sq" => LatticeStyle::Sq,
            "sq2" => LatticeStyle::Sq2,
            "hex" => LatticeStyle::Hex,
            "custom" => LatticeStyle::Custom,
            _ => return Err(unknown(sw, "lattice style", &STYLES)),
        };
        if style == LatticeStyle::None {
            let spacing = args.positive("spacing")?;
            args.done()?;
            return Ok(Lattice::none(spacing));
        }
        use LatticeStyle::*;
        let three_d = matches!(style, Sc | Bcc | Fcc | Hcp | Diamond);
        let two_d = matches!(style, Sq | Sq2 | Hex);
        if (dimension == 2 && three_d) || (dimension == 3 && two_d) {
            return Err(sw.err(format!(
                "lattice style '{}' is incompatible with dimension {dimension}",
                sw.text
            )));
        }
        let scale_word = args.peek().cloned();
        let mut scale = args.positive("scale")?;

        let mut basis: Vec<[f64; 3]> = match style {
            Sc | Sq => vec![[0.0, 0.0, 0.0]],
            Bcc => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]],
            Fcc => vec![
                [0.0, 0.0, 0.0],
                [0.5, 0.5, 0.0],
                [0.5, 0.0, 0.5],
                [0.0, 0.5, 0.5],
            ],
            Hcp => vec![
                [0.0, 0.0, 0.0],
                [0.5, 0.5, 0.0],
                [0.5, 5.0 / 6.0, 0.5],
                [0.0, 1.0 / 3.0, 0.5],
            ],
            Sq2 | Hex => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0]],
            Diamond => vec![
                [0.0, 0.0, 0.0],
                [0.0, 0.5, 0.5],
                [0.5, 0.0, 0.5],
                [0.5, 0.5, 0.0],
                [0.25, 0.25, 0.25],
                [0.25, 0.75, 0.75],
                [0.75, 0.25, 0.75],
                [0.75, 0.75, 0.25],
            ],
            Custom | None => Vec::new(),
        };
        let mut a = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        if matches!(style, Hex | Hcp) {
            a[1][1] = 3f64.sqrt();
        }
        if style == Hcp {
            a[2][2] = (8.0f64 / 3.0).sqrt();
        }
        let mut origin = [0.0; 3];
        let mut orient: [[i64; 3]; 3] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
        let mut spacing: Option<[f64; 3]> = Option::None;

        const KEYWORDS: [&str; 7] = ["origin", "orient", "spacing", "a1", "a2", "a3", "basis"];
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "origin" => {
                    for (d, o) in origin.iter_mut().enumerate() {
                        let w = args.peek().cloned();
                        let v = args.f64(["origin x", "origin y", "origin z"][d])?;
                        if !(0.0..1.0).contains(&v) {
                            return Err(w.unwrap().err("lattice origin must be in [0, 1)"));
                        }
                        *o = v;
                    }
                }
                "orient" => {
                    let dw = args.choice("orient dimension", &["x", "y", "z"])?;
                    let d = match dw.as_str() {
                        "x" => 0,
                        "y" => 1,
                        _ => 2,
                    };
                    for slot in orient[d].iter_mut() {
                        *slot = args.i64("orient component")?;
                    }
                }
                "spacing" => {
                    let mut s = [0.0; 3];
                    for (d, v) in s.iter_mut().enumerate() {
                        *v = args.positive(["spacing x", "spacing y", "spacing z"][d])?;
                    }
                    spacing = Some(s);
                }
                "a1" | "a2" | "a3" | "basis" => {
                    if style != Custom {
                        return Err(kw.err(format!(
                            "lattice keyword '{}' is only for style custom",
                            kw.text
                        )));
                    }
                    let mut v = [0.0; 3];
                    for c in v.iter_mut() {
                        *c = args.f64(&kw.text)?;
                    }
                    match kw.as_str() {
                        "a1" => a[0] = v,
                        "a2" => a[1] = v,
                        "a3" => a[2] = v,
                        _ => {
                            if v.iter().any(|c| !(0.0..1.0).contains(c)) {
                                return Err(kw.err("lattice basis coordinates must be in [0, 1)"));
                            }
                            basis.push(v);
                        }
                    }
                }
                _ => return Err(unknown(kw, "lattice keyword", &KEYWORDS)),
            }
        }
        let at_cmd = |msg: &str| crate::Error::at(&args.command().name.span, msg.to_string());
        if basis.is_empty() {
            return Err(at_cmd("no basis atoms in lattice"));
        }
        let dot_i = |p: [i64; 3], q: [i64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
        if dot_i(orient[0], orient[1]) != 0
            || dot_i(orient[1], orient[2]) != 0
            || dot_i(orient[0], orient[2]) != 0
        {
            return Err(at_cmd("lattice orient vectors are not orthogonal"));
        }
        let (ox, oy) = (orient[0], orient[1]);
        let xy = [
            ox[1] * oy[2] - ox[2] * oy[1],
            ox[2] * oy[0] - ox[0] * oy[2],
            ox[0] * oy[1] - ox[1] * oy[0],
        ];
        if dot_i(xy, orient[2]) <= 0 {
            return Err(at_cmd("lattice orient vectors are not right-handed"));
        }
        let cross = |p: [f64; 3], q: [f64; 3]| {
            [
                p[1] * q[2] - p[2] * q[1],
                p[2] * q[0] - p[0] * q[2],
                p[0] * q[1] - p[1] * q[0],
            ]
        };
        let dot = |p: [f64; 3], q: [f64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
        for (p, q) in [(0, 1), (1, 2), (0, 2)] {
            let c = cross(a[p], a[q]);
            if dot(c, c) == 0.0 {
                return Err(at_cmd("lattice primitive vectors are collinear"));
            }
        }
        if dimension == 2
            && (origin[2] != 0.0
                || orient[0][2] != 0
                || orient[1][2] != 0
                || orient[2][0] != 0
                || orient[2][1] != 0
                || a[0][2] != 0.0
                || a[1][2] != 0.0
                || a[2][0] != 0.0
                || a[2][1] != 0.0)
        {
            return Err(at_cmd(
                "lattice settings are not compatible with 2d simulation",
            ));
        }
        if units.style == UnitStyle::Lj {
            // The argument is the reduced density rho*.
            let volume = dot(a[0], cross(a[1], a[2]));
            scale = (basis.len() as f64 / volume / scale).powf(1.0 / dimension as f64);
            if !scale.is_finite() || scale <= 0.0 {
                let w = scale_word.unwrap();
                return Err(w.err("lattice cell volume must be positive in lj units"));
            }
        }
        let mut primitive = [[0.0; 3]; 3];
        for (col, v) in a.iter().enumerate() {
            for row in 0..3 {
                primitive[row][col] = v[row];
            }
        }
        let p = &primitive;
        let det =
            p[0][0] * p[1][1] * p[2][2] + p[0][1] * p[1][2] * p[2][0] + p[0][2] * p[1][0] * p[2][1]
                - p[0][0] * p[1][2] * p[2][1]
                - p[0][1] * p[1][0] * p[2][2]
                - p[0][2] * p[1][1] * p[2][0];
        if det == 0.0 {
            return Err(at_cmd("degenerate lattice primitive vectors"));
        }
        let priminv = [
            [
                (p[1][1] * p[2][2] - p[1][2] * p[2][1]) / det,
                (p[0][2] * p[2][1] - p[0][1] * p[2][2]) / det,
                (p[0][1] * p[1][2] - p[0][2] * p[1][1]) / det,
            ],
            [
                (p[1][2] * p[2][0] - p[1][0] * p[2][2]) / det,
                (p[0][0] * p[2][2] - p[0][2] * p[2][0]) / det,
                (p[0][2] * p[1][0] - p[0][0] * p[1][2]) / det,
            ],
            [
                (p[1][0] * p[2][1] - p[1][1] * p[2][0]) / det,
                (p[0][1] * p[2][0] - p[0][0] * p[2][1]) / det,
                (p[0][0] * p[1][1] - p[0][1] * p[1][0]) / det,
            ],
        ];
        let mut rotaterow = [[0.0; 3]; 3];
        for (r, o) in orient.iter().enumerate() {
            let len = ((o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) as f64).sqrt();
            if len == 0.0 {
                return Err(at_cmd("zero-length lattice orient vector"));
            }
            for c in 0..3 {
                rotaterow[r][c] = o[c] as f64 / len;
            }
        }
        let mut lat = Lattice {
            style,
            scale,
            basis,
            primitive,
            priminv,
            rotaterow,
            origin,
            orient,
            xlattice: 0.0,
            ylattice: 0.0,
            zlattice: 0.0,
        };
        match spacing {
            Some(s) => {
                lat.xlattice = s[0] * scale;
                lat.ylattice = s[1] * scale;
                lat.zlattice = s[2] * scale;
            }
            Option::None => {
                // Extent of the transformed unit cell; the origin shift is zero here because
                // the spacings are still zero, as in LAMMPS.
                let mut lo = Vec3::new(f64::MAX, f64::MAX, f64::MAX);
                let mut hi = -lo;
                for corner in 0..8 {
                    let c = Vec3::new(
                        (corner & 1) as f64,
                        ((corner >> 1) & 1) as f64,
                        ((corner >> 2) & 1) as f64,
                    );
                    let b = lat.lattice2box(c);
                    for d in 0..3 {
                        lo[d] = lo[d].min(b[d]);
                        hi[d] = hi[d].max(b[d]);
                    }
                }
                lat.xlattice = hi.x - lo.x;
                lat.ylattice = hi.y - lo.y;
                lat.zlattice = hi.z - lo.z;
            }
        }
        Ok(lat)
    }

    /// Number of basis atoms per unit cell (0 for style none).
    pub fn nbasis(&self) -> usize {
        self.basis.len()
    }

    /// The three spacings as a vector (what `units lattice` multiplies distances by).
    pub fn spacings(&self) -> Vec3 {
        Vec3::new(self.xlattice, self.ylattice, self.zlattice)
    }

    /// Lattice coordinates (cell units) to box coordinates, with LAMMPS's operation order.
    #[inline]
    pub fn lattice2box(&self, l: Vec3) -> Vec3 {
        let p = &self.primitive;
        let mut x1 = p[0][0] * l.x + p[0][1] * l.y + p[0][2] * l.z;
        let mut y1 = p[1][0] * l.x + p[1][1] * l.y + p[1][2] * l.z;
        let mut z1 = p[2][0] * l.x + p[2][1] * l.y + p[2][2] * l.z;
        x1 *= self.scale;
        y1 *= self.scale;
        z1 *= self.scale;
        let r = &self.rotaterow;
        let xn = r[0][0] * x1 + r[0][1] * y1 + r[0][2] * z1;
        let yn = r[1][0] * x1 + r[1][1] * y1 + r[1][2] * z1;
        let zn = r[2][0] * x1 + r[2][1] * y1 + r[2][2] * z1;
        Vec3::new(
            xn + self.xlattice * self.origin[0],
            yn + self.ylattice * self.origin[1],
            zn + self.zlattice * self.origin[2],
        )
    }

    /// Box coordinates to lattice coordinates (inverse of `lattice2box`).
    pub fn box2lattice(&self, b: Vec3) -> Vec3 {
        let x = b.x - self.xlattice * self.origin[0];
        let y = b.y - self.ylattice * self.origin[1];
        let z = b.z - self.zlattice * self.origin[2];
        // Rotate by the transpose (columns of the orient matrix).
        let r = &self.rotaterow;
        let x1 = (r[0][0] * x + r[1][0] * y + r[2][0] * z) / self.scale;
        let y1 = (r[0][1] * x + r[1][1] * y + r[2][1] * z) / self.scale;
        let z1 = (r[0][2] * x + r[1][2] * y + r[2][2] * z) / self.scale;
        let q = &self.priminv;
        Vec3::new(
            q[0][0] * x1 + q[0][1] * y1 + q[0][2] * z1,
            q[1][0] * x1 + q[1][1] * y1 + q[1][2] * z1,
            q[2][0] * x1 + q[2][1] * y1 + q[2][2] * z1,
        )
    }

    /// Every lattice point x with lo <= x < hi (per dimension), in the order LAMMPS
    /// `create_atoms` creates them: cells by k (z index) outermost, then j, then i, and the
    /// basis index m innermost. Returns (position, basis index).
    pub fn points_in(&self, lo: Vec3, hi: Vec3) -> Vec<(Vec3, usize)> {
        self.points_filtered(lo, hi, lo, hi, |_| true)
    }

    /// The points `create_atoms box` makes in `domain` (single process): the half-open box,
    /// but in periodic dimensions shifted down by LAMMPS's epsilon (lo - 1e-6 L, hi - 2e-6 L)
    /// so a point on the lower face is created once and its image on the upper face is not,
    /// even after round-off.
    pub fn create_atoms_box(&self, domain: &Domain) -> Vec<(Vec3, usize)> {
        self.create_atoms_region(domain, None, |_| true)
    }

    /// The points `create_atoms region` makes: as `create_atoms_box`, keeping those for which
    /// `inside` holds (the region's `contains`). `extent` is the region's bounding box, if
    /// it has one; it only narrows the cell loop (LAMMPS does the same), never the result.
    pub fn create_atoms_region(
        &self,
        domain: &Domain,
        extent: Option<(Vec3, Vec3)>,
        inside: impl FnMut(Vec3) -> bool,
    ) -> Vec<(Vec3, usize)> {
        let (mut sublo, mut subhi) = (domain.lo, domain.hi);
        let prd = domain.length();
        for d in 0..3 {
            if domain.periodic(d) {
                sublo[d] -= prd[d] * PERIODIC_EPSILON;
                subhi[d] -= 2.0 * prd[d] * PERIODIC_EPSILON;
            }
        }
        let (mut blo, mut bhi) = (domain.lo, domain.hi);
        if let Some((rlo, rhi)) = extent {
            for d in 0..3 {
                if rlo[d] > blo[d] {
                    blo[d] = rlo[d].min(bhi[d]);
                }
                if rhi[d] < bhi[d] {
                    bhi[d] = rhi[d].max(blo[d]);
                }
            }
        }
        self.points_filtered(blo, bhi, sublo, subhi, inside)
    }

    /// Loop over the cells covering the box [blo, bhi] (LAMMPS's loop bounds: the lattice
    /// bounding box of its 8 corners, widened by one cell each way, and one more below a
    /// negative minimum because the integer cast truncates toward zero), and keep points
    /// with `inside(x)` and sublo <= x < subhi.
    fn points_filtered(
        &self,
        blo: Vec3,
        bhi: Vec3,
        sublo: Vec3,
        subhi: Vec3,
        mut inside: impl FnMut(Vec3) -> bool,
    ) -> Vec<(Vec3, usize)> {
        let mut out = Vec::new();
        if self.basis.is_empty() {
            return out;
        }
        let mut lmin = Vec3::new(1e30, 1e30, 1e30);
        let mut lmax = -lmin;
        for corner in 0..8 {
            let c = Vec3::new(
                if corner & 1 == 0 { blo.x } else { bhi.x },
                if corner & 2 == 0 { blo.y } else { bhi.y },
                if corner & 4 == 0 { blo.z } else { bhi.z },
            );
            let l = self.box2lattice(c);
            for d in 0..3 {
                lmin[d] = lmin[d].min(l[d]);
                lmax[d] = lmax[d].max(l[d]);
            }
        }
        let bound = |v: f64, lower: bool| -> i64 {
            let t = v as i64;
            if lower {
                t - 1 - (v < 0.0) as i64
            } else {
                t + 1
            }
        };
        let (ilo, ihi) = (bound(lmin.x, true), bound(lmax.x, false));
        let (jlo, jhi) = (bound(lmin.y, true), bound(lmax.y, false));
        let (klo, khi) = (bound(lmin.z, true), bound(lmax.z, false));
        for k in klo..=khi {
            for j in jlo..=jhi {
                for i in ilo..=ihi {
                    for (m, b) in self.basis.iter().enumerate() {
                        let l = Vec3::new(i as f64 + b[0], j as f64 + b[1], k as f64 + b[2]);
                        let x = self.lattice2box(l);
                        if !inside(x) {
                            continue;
                        }
                        if x.x < sublo.x
                            || x.x >= subhi.x
                            || x.y < sublo.y
                            || x.y >= subhi.y
                            || x.z < sublo.z
                            || x.z >= subhi.z
                        {
                            continue;
                        }
                        out.push((x, m));
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::domain::Boundary;
    use crate::error::Span;
    use crate::input::words::{Command, Word};
    use std::path::Path;
    use std::process::Command as Proc;

    /// Build a command from a line of words (no source file).
    pub(crate) fn cmd(line: &str) -> Command {
        let span = Span::synthetic("test");
        let mut w = line.split_whitespace().map(|t| Word::new(t, span.clone()));
        let name = w.next().unwrap();
        Command {
            name,
            args: w.collect(),
        }
    }

    pub(crate) fn lattice(line: &str, units: &str, dim: usize) -> Result<Lattice> {
        let c = cmd(&format!("lattice {line}"));
        let mut a = c.args();
        Lattice::parse(&mut a, &Units::from_name(units).unwrap(), dim)
    }

    /// Run `lmp` on a deck in a temp dir and return the atoms of the dump `f` sorted by id:
    /// (id, [x, y, z]). Panics (fails the test) if lmp is missing or fails.
    pub(crate) fn lmp_dump(deck: &str) -> Vec<(u64, [f64; 3])> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("in.test");
        std::fs::write(&path, deck).unwrap();
        let out = Proc::new("lmp")
            .args(["-in", "in.test", "-log", "none", "-screen", "none"])
            .current_dir(dir.path())
            .output()
            .expect("lmp (LAMMPS 29 Sep 2021) must be installed for this test");
        assert!(out.status.success(), "lmp failed: {:?}", out);
        read_dump(&dir.path().join("f"))
    }

    pub(crate) fn read_dump(p: &Path) -> Vec<(u64, [f64; 3])> {
        let text = std::fs::read_to_string(p).expect("lmp wrote no dump");
        let mut lines = text.lines();
        for l in lines.by_ref() {
            if l.starts_with("ITEM: ATOMS") {
                break;
            }
        }
        let mut v: Vec<(u64, [f64; 3])> = lines
            .map(|l| {
                let t: Vec<&str> = l.split_whitespace().collect();
                (
                    t[0].parse().unwrap(),
                    [
                        t[1].parse().unwrap(),
                        t[2].parse().unwrap(),
                        t[3].parse().unwrap(),
                    ],
                )
            })
            .collect();
        v.sort_by_key(|a| a.0);
        v
    }

    fn domain(lo: Vec3, hi: Vec3, periodic: bool) -> Domain {
        let b = if periodic {
            Boundary::Periodic
        } else {
            Boundary::Fixed
        };
        Domain {
            lo,
            hi,
            boundary: [[b; 2]; 3],
            dimension: 3,
            defined: true,
            ..Domain::default()
        }
    }

    /// Compare our points with lmp's, ID by ID; returns the largest coordinate difference.
    fn compare(ours: &[(Vec3, usize)], lmp: &[(u64, [f64; 3])]) -> f64 {
        assert_eq!(ours.len(), lmp.len(), "point count differs from lmp");
        let mut worst = 0.0f64;
        for (k, ((x, _), (id, l))) in ours.iter().zip(lmp).enumerate() {
            assert_eq!(*id, k as u64 + 1);
            for d in 0..3 {
                worst = worst.max((x[d] - l[d]).abs());
            }
        }
        worst
    }

    const FMT: &str = "modify format float %.17g";

    #[test]
    fn fcc_spacing_and_lj_density() {
        let l = lattice("fcc 0.8442", "lj", 3).unwrap();
        let a = (4.0f64 / 0.8442).powf(1.0 / 3.0);
        assert!((l.xlattice - a).abs() < 1e-14 && (l.zlattice - a).abs() < 1e-14);
        let l = lattice("fcc 5.0", "nano", 3).unwrap();
        assert_eq!(l.spacings(), Vec3::new(5.0, 5.0, 5.0));
        let h = lattice("hcp 2.0", "si", 3).unwrap();
        assert!((h.ylattice - 2.0 * 3f64.sqrt()).abs() < 1e-14);
        assert!((h.zlattice - 2.0 * (8.0f64 / 3.0).sqrt()).abs() < 1e-14);
        // fcc oriented along [110]: x spacing a*sqrt(2)
        let o = lattice(
            "fcc 1.0 orient x 1 1 0 orient y -1 1 0 orient z 0 0 1",
            "si",
            3,
        )
        .unwrap();
        assert!((o.xlattice - 2f64.sqrt()).abs() < 1e-14);
        let s = lattice("sc 2.0 spacing 1 2 3", "si", 3).unwrap();
        assert_eq!(s.spacings(), Vec3::new(2.0, 4.0, 6.0));
        // lj 2d hex: area per cell sqrt(3), 2 atoms
        let x = lattice("hex 0.9", "lj", 2).unwrap();
        assert!((x.scale - (2.0 / 3f64.sqrt() / 0.9).sqrt()).abs() < 1e-14);
    }

    #[test]
    fn lattice_errors() {
        assert!(lattice("fcc 1.0", "si", 2).is_err());
        assert!(lattice("sq 1.0", "si", 3).is_err());
        assert!(lattice("bogus 1.0", "si", 3)
            .unwrap_err()
            .msg
            .contains("known:"));
        assert!(lattice("fcc -1", "si", 3).is_err());
        assert!(lattice("fcc 1 orient x 1 1 0", "si", 3).is_err()); // not orthogonal
        assert!(lattice("fcc 1 orient z 0 0 -1", "si", 3).is_err()); // left-handed
        assert!(lattice("fcc 1 origin 1.0 0 0", "si", 3).is_err());
        assert!(lattice("fcc 1 a1 1 0 0", "si", 3).is_err());
        assert!(lattice("custom 1", "si", 3).is_err()); // no basis
    }

    #[test]
    fn point_counts_closed_form() {
        let l = lattice("fcc 2.0", "si", 3).unwrap();
        // Exact multiple, non-periodic: half-open box keeps 4 per cell.
        let d = domain(Vec3::ZERO, Vec3::new(6.0, 4.0, 8.0), false);
        assert_eq!(l.create_atoms_box(&d).len(), 4 * 3 * 2 * 4);
        let d = domain(Vec3::ZERO, Vec3::new(6.0, 4.0, 8.0), true);
        assert_eq!(l.create_atoms_box(&d).len(), 4 * 3 * 2 * 4);
        // Order: basis innermost, then i, j, k.
        let p = l.points_in(Vec3::ZERO, Vec3::new(4.0, 4.0, 2.0));
        assert_eq!(p[0].0, Vec3::ZERO);
        assert_eq!(p[1].0, Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(p[4].0, Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(p[8].0, Vec3::new(0.0, 2.0, 0.0));
    }

    fn check_box(lat: &str, units: &str, bnd: &str, lo: Vec3, hi: Vec3, periodic: bool) -> f64 {
        let deck = format!(
            "units {units}\nboundary {bnd}\nlattice {lat}\n\
             region b block {} {} {} {} {} {} units box\ncreate_box 1 b\n\
             create_atoms 1 box\nmass 1 1.0\nwrite_dump all custom f id x y z {FMT}\n",
            lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
        );
        let lmp = lmp_dump(&deck);
        let l = lattice(lat, units, 3).unwrap();
        let ours = l.create_atoms_box(&domain(lo, hi, periodic));
        compare(&ours, &lmp)
    }

    #[test]
    fn create_atoms_box_matches_lmp_order_and_boundaries() {
        // fcc box, exact multiple of the lattice constant, periodic and fixed.
        let hi = Vec3::new(15.0, 10.0, 20.0);
        let w = check_box("fcc 5.0", "nano", "p p p", Vec3::ZERO, hi, true);
        assert!(w < 1e-12, "fcc periodic differs by {w}");
        let w = check_box("fcc 5.0", "nano", "f f f", Vec3::ZERO, hi, false);
        assert!(w < 1e-12, "fcc fixed differs by {w}");
    }

    #[test]
    fn create_atoms_mixed_boundaries_orient_hcp_match_lmp() {
        let (lo, hi) = (Vec3::new(-7.3, -5.0, -2.5), Vec3::new(8.1, 6.0, 9.9));
        let lat = "fcc 2.5 origin 0.1 0.2 0.3";
        let deck = format!(
            "units nano\nboundary p f p\nlattice {lat}\n\
             region b block {} {} {} {} {} {} units box\ncreate_box 1 b\n\
             create_atoms 1 box\nmass 1 1.0\nwrite_dump all custom f id x y z {FMT}\n",
            lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
        );
        let lmp = lmp_dump(&deck);
        let l = lattice(lat, "nano", 3).unwrap();
        let mut d = domain(lo, hi, true);
        d.boundary[1] = [Boundary::Fixed; 2];
        let w = compare(&l.create_atoms_box(&d), &lmp);
        assert!(w < 1e-12, "mixed boundaries differ by {w}");

        // rotated fcc and hcp in lj units (density argument)
        let hi = Vec3::new(9.0, 7.0, 8.0);
        let w = check_box(
            "fcc 0.8 orient x 1 1 0 orient y -1 1 1 orient z 1 -1 2",
            "lj",
            "p p p",
            Vec3::ZERO,
            hi,
            true,
        );
        assert!(w < 1e-12, "oriented fcc differs by {w}");
        let w = check_box("hcp 0.9", "lj", "f f f", Vec3::ZERO, hi, false);
        assert!(w < 1e-12, "hcp differs by {w}");
        let w = check_box("bcc 1.1", "lj", "p p p", Vec3::ZERO, hi, true);
        assert!(w < 1e-12, "bcc differs by {w}");
    }

    #[test]
    fn hex_2d_matches_lmp() {
        let lat = "hex 0.7";
        let deck = format!(
            "units lj\ndimension 2\nboundary p p p\nlattice {lat}\n\
             region b block 0 10 0 8 -0.5 0.5 units box\ncreate_box 1 b\n\
             create_atoms 1 box\nmass 1 1.0\nwrite_dump all custom f id x y z {FMT}\n"
        );
        let lmp = lmp_dump(&deck);
        let l = lattice(lat, "lj", 2).unwrap();
        let mut d = domain(Vec3::new(0.0, 0.0, -0.5), Vec3::new(10.0, 8.0, 0.5), true);
        d.dimension = 2;
        let w = compare(&l.create_atoms_box(&d), &lmp);
        assert!(w < 1e-12, "hex 2d differs by {w}");
    }

    #[test]
    fn custom_lattice_matches_lmp() {
        let lat = "custom 1.5 a1 1 0 0 a2 0.5 1 0 a3 0 0 1.2 basis 0 0 0 basis 0.3 0.6 0.5";
        let deck = format!(
            "units metal\nboundary p p p\nlattice {lat}\n\
             region b block 0 6 0 5 0 4 units box\ncreate_box 1 b\n\
             create_atoms 1 box\nmass 1 1.0\nwrite_dump all custom f id x y z {FMT}\n"
        );
        let lmp = lmp_dump(&deck);
        // metal is not in our unit list; any non-lj style scales the same way.
        let l = lattice(lat, "si", 3).unwrap();
        let d = domain(Vec3::ZERO, Vec3::new(6.0, 5.0, 4.0), true);
        let w = compare(&l.create_atoms_box(&d), &lmp);
        assert!(w < 1e-12, "custom differs by {w}");
    }
}
