//! The LAMMPS `region` command: geometric shapes, the side they select, their motion, and
//! the surface queries granular walls need.
//!
//! A [`Region`] is a [`Shape`] in its own (unmoved) frame plus options: `side in|out`,
//! `units lattice|box` (LAMMPS's default is `lattice`: every length given to the shape is
//! multiplied by the lattice spacing of its dimension; `INF`/`EDGE` and the `move`
//! displacements are never scaled), `move v_x v_y v_z`, `rotate v_theta Px Py Pz Rx Ry Rz`
//! (radians; rotate about P first, then displace), and `open N` faces.
//!
//! Membership ([`Region::contains`]) follows LAMMPS 29 Sep 2021 exactly: the point is taken
//! back to the region frame (minus displacement, then rotated by -theta about P), the shape's
//! closed `inside` test (points on the surface are inside) is compared with the side, and a
//! region with any open face matches every point (as LAMMPS's `Region::match` does).
//!
//! Surface queries ([`Region::surface`]) follow LAMMPS's `surface_interior` /
//! `surface_exterior` split, but report the geometrically correct principal radii of
//! curvature rather than LAMMPS's (see [`SurfaceContact`]).
//!
//! To add a shape: a `Shape` variant, its parser arm in `Region::parse`, `inside`, `extent`,
//! and (if walls may use it) its arms in `surface_interior` / `surface_exterior`.

use crate::berkovich::{Berkovich, Feature};
use crate::domain::Domain;
use crate::error::{Error, Result};
use crate::input::words::{parse_f64, unknown, Args, Word};
use crate::lattice::Lattice;
use crate::math::Vec3;

/// LAMMPS replaces `INF` by this magnitude (region_block.cpp, region_cylinder.cpp, ...).
pub const BIG: f64 = 1.0e20;

pub const STYLES: [&str; 9] = [
    "block",
    "sphere",
    "cylinder",
    "cone",
    "plane",
    "prism",
    "union",
    "intersect",
    "berkovich",
];

#[derive(Clone, Debug)]
pub enum Shape {
    /// Closed box [lo, hi].
    Block {
        lo: Vec3,
        hi: Vec3,
    },
    Sphere {
        center: Vec3,
        radius: f64,
    },
    /// Axis `axis` (0, 1, 2); (c1, c2) the centre in the other two dimensions, in order.
    Cylinder {
        axis: usize,
        c1: f64,
        c2: f64,
        radius: f64,
        lo: f64,
        hi: f64,
    },
    /// Radius varies linearly from `radlo` at `lo` to `radhi` at `hi`.
    Cone {
        axis: usize,
        c1: f64,
        c2: f64,
        radlo: f64,
        radhi: f64,
        lo: f64,
        hi: f64,
    },
    /// Half-space on the side the (unit) normal points to, boundary included.
    Plane {
        point: Vec3,
        normal: Vec3,
    },
    /// Parallelepiped with edge vectors (xhi-xlo,0,0), (xy,yhi-ylo,0), (xz,yz,zhi-zlo).
    Prism {
        lo: Vec3,
        hi: Vec3,
        tilt: [f64; 3],
        h_inv: [f64; 6],
    },
    Union(Vec<Region>),
    Intersect(Vec<Region>),
    /// Extension: the blunted Berkovich pyramid (`crate::berkovich`), lowest point at `tip`,
    /// pointing down -z.
    Berkovich {
        tip: Vec3,
        geom: Berkovich,
    },
}

/// `rotate v_theta Px Py Pz Rx Ry Rz`.
#[derive(Clone, Debug)]
pub struct Rotation {
    pub variable: String,
    /// Rotation point P, in box units (scaled by the lattice for `units lattice`).
    pub point: Vec3,
    /// The axis as given (LAMMPS multiplies the angular rate by this, not the unit vector,
    /// when it computes a rotating wall's velocity).
    pub axis: Vec3,
    pub unit_axis: Vec3,
}

/// Names of the equal-style variables driving a dynamic region, to be evaluated by the
/// caller each step and passed to [`Region::set_motion`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionVariables<'a> {
    pub displacement: [Option<&'a str>; 3],
    pub angle: Option<&'a str>,
}

/// One contact of a particle with a region surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceContact {
    /// Distance from the particle centre to the nearest surface point.
    pub r: f64,
    /// Particle centre minus surface point (LAMMPS delx, dely, delz).
    pub delta: Vec3,
    /// Signed principal radii of curvature of the surface at the contact point, as seen
    /// from the particle: > 0 convex (surface bulges toward the particle, e.g. outside a
    /// sphere), < 0 concave (inside a sphere), 0 for a flat direction. A sphere gives
    /// [R, R] or [-R, -R], a cylinder mantle [±R, 0], a cone mantle [±rho/cos(beta), 0] with
    /// rho the local radius and beta the half-angle. LAMMPS 2021 reports one number, and
    /// reports -2R inside spheres, cylinders and cones and -2 rho even outside cones (its
    /// cone defect); this is the geometric value.
    pub radii: [f64; 2],
    /// The nearest point is on an edge, corner, rim or cone apex, where the surface has no
    /// curvature (radii are reported 0, as LAMMPS treats edges as flat).
    pub on_edge: bool,
    /// Face index as LAMMPS numbers them (block: xlo xhi ylo yhi zlo zhi = 0..5; cylinder
    /// and cone: lo cap 0, hi cap 1, mantle 2; union/intersect: 16 (k + 1) + the iwall of
    /// sub-region k).
    pub iwall: usize,
    /// Velocity of the (moving) surface at the contact point, LAMMPS `velocity_contact`:
    /// the finite-difference region velocity plus omega x (xs - rotation point).
    pub vwall: Vec3,
}

impl SurfaceContact {
    /// Radius of the sphere with the same mean curvature as the surface at the contact
    /// (0 flat, > 0 convex, < 0 concave): 2 / (1/R1 + 1/R2). Sphere R, cylinder 2R (LAMMPS's
    /// convention for cylinders), cone mantle 2 rho/cos(beta). This is what the contact law
    /// receives as the partner radius.
    pub fn equivalent_radius(&self) -> f64 {
        let k: f64 = self
            .radii
            .iter()
            .map(|&r| if r == 0.0 { 0.0 } else { 1.0 / r })
            .sum();
        if k == 0.0 {
            0.0
        } else {
            2.0 / k
        }
    }
}

/// Region velocity state (LAMMPS `set_velocity`): backward differences of the displacement
/// and angle between consecutive steps, zero on step 0.
#[derive(Clone, Debug, Default)]
struct Velocity {
    step: Option<i64>,
    prev: [f64; 4],
    v: Vec3,
    omega: Vec3,
    rpoint: Vec3,
}

#[derive(Clone, Debug)]
pub struct Region {
    pub name: String,
    pub shape: Shape,
    /// `side in` (true, default) or `side out`.
    pub interior: bool,
    pub open_faces: [bool; 6],
    /// `move` variable names per dimension (`NULL` = none).
    pub move_vars: [Option<String>; 3],
    pub rotation: Option<Rotation>,
    /// Which `region` command made it (a deleted and re-defined ID gets a new one), so that
    /// fixes holding a copy pick up the new definition at the next run, as LAMMPS's do.
    pub definition: u64,
    /// Current displacement and angle (set by `set_motion`).
    displacement: Vec3,
    theta: f64,
    sin_theta: f64,
    cos_theta: f64,
    velocity: Velocity,
}

/// A length argument: number (scaled), or `INF` / `EDGE` (unscaled).
fn length(w: &Word, scale: f64, lower: bool, d: usize, domain: Option<&Domain>) -> Result<f64> {
    match w.as_str() {
        "INF" | "EDGE" => {
            let dom = domain.filter(|d| d.defined).ok_or_else(|| {
                w.err("cannot use region INF or EDGE when the box does not exist")
            })?;
            Ok(match (w.as_str(), lower) {
                ("INF", true) => -BIG,
                ("INF", false) => BIG,
                (_, true) => dom.lo[d],
                (_, false) => dom.hi[d],
            })
        }
        t => match parse_f64(t) {
            Some(v) => Ok(v * scale),
            None => Err(w.err(format!(
                "expected a number, INF or EDGE, found '{}'",
                w.text
            ))),
        },
    }
}

fn number(w: &Word, scale: f64) -> Result<f64> {
    parse_f64(&w.text)
        .map(|v| v * scale)
        .ok_or_else(|| w.err(format!("expected a number, found '{}'", w.text)))
}

fn axis_index(w: &Word) -> Result<usize> {
    match w.as_str() {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(unknown(w, "axis", &["x", "y", "z"])),
    }
}

/// The two dimensions perpendicular to `axis`, in LAMMPS's order (c1, c2).
#[inline]
pub(crate) fn perp(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

fn variable_name(w: &Word) -> Result<&str> {
    w.text
        .strip_prefix("v_")
        .filter(|s| !s.is_empty())
        .ok_or_else(|| w.err(format!("expected a variable v_name, found '{}'", w.text)))
}

impl Region {
    /// Parse `region ID style args keyword value ...`. `lattice` supplies the spacings for
    /// `units lattice` (None = LAMMPS's initial `lattice none 1.0`); `domain` is needed for
    /// INF/EDGE; `regions` looks up earlier regions for union/intersect.
    pub fn parse(
        args: &mut Args,
        lattice: Option<&Lattice>,
        domain: Option<&Domain>,
        regions: &dyn Fn(&str) -> Option<Region>,
    ) -> Result<Region> {
        let name = args.word("region ID")?.text.clone();
        let sw = args.word("region style")?;
        // Shape arguments come first but their scaling depends on the options after them.
        let nshape = match sw.as_str() {
            "block" => 6,
            "sphere" => 4,
            "cylinder" => 6,
            "cone" => 7,
            "plane" => 6,
            "prism" => 9,
            "berkovich" => 4,
            "union" | "intersect" => {
                let nw = args.peek().cloned();
                let n = args.usize("number of sub-regions")?;
                if n < 1 {
                    return Err(nw.unwrap().err("union/intersect needs at least one region"));
                }
                n
            }
            _ => return Err(unknown(sw, "region style", &STYLES)),
        };
        let mut shape_words: Vec<&Word> = Vec::with_capacity(nshape.min(64));
        for i in 0..nshape {
            shape_words.push(args.word(&format!("{} argument {}", sw.text, i + 1))?);
        }

        let mut region = Region {
            name,
            shape: Shape::Block {
                lo: Vec3::ZERO,
                hi: Vec3::ZERO,
            },
            interior: true,
            open_faces: [false; 6],
            move_vars: [None, None, None],
            rotation: None,
            definition: 0,
            displacement: Vec3::ZERO,
            theta: 0.0,
            sin_theta: 0.0,
            cos_theta: 1.0,
            velocity: Velocity::default(),
        };
        let mut lattice_units = true;
        let mut rotate_words: Option<(&Word, [f64; 3], Vec3)> = None;
        let mut dynamic_word: Option<&Word> = None;
        let mut open_words: Vec<(&Word, usize)> = Vec::new();
        const KEYWORDS: [&str; 7] = [
            "side", "units", "move", "rotate", "open", "angle", "azimuth",
        ];
        let mut face_angle = crate::berkovich::FACE_ANGLE_DEG;
        let mut azimuth = 0.0;
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "angle" | "azimuth" if sw.as_str() == "berkovich" => {
                    let w = args.peek().cloned();
                    let v = args.f64(if kw.as_str() == "angle" {
                        "berkovich face angle [degrees]"
                    } else {
                        "berkovich azimuth [degrees]"
                    })?;
                    if kw.as_str() == "angle" {
                        if !(v > 0.0 && v < 90.0) {
                            return Err(w
                                .unwrap()
                                .err("berkovich face angle must lie between 0 and 90 degrees"));
                        }
                        face_angle = v;
                    } else {
                        azimuth = v;
                    }
                }
                "side" => region.interior = args.choice("side", &["in", "out"])?.as_str() == "in",
                "units" => {
                    lattice_units = args.choice("units", &["lattice", "box"])?.as_str() == "lattice"
                }
                "move" => {
                    for d in 0..3 {
                        let w = args.word(["move x", "move y", "move z"][d])?;
                        region.move_vars[d] = match w.as_str() {
                            "NULL" => None,
                            _ => Some(variable_name(w)?.to_string()),
                        };
                    }
                    dynamic_word = Some(kw);
                }
                "rotate" => {
                    let tw = args.word("rotate theta")?;
                    let var = variable_name(tw)?;
                    let mut p = [0.0; 3];
                    for (d, v) in p.iter_mut().enumerate() {
                        *v = args.f64(["Px", "Py", "Pz"][d])?;
                    }
                    let mut a = Vec3::ZERO;
                    for d in 0..3 {
                        a[d] = args.f64(["Rx", "Ry", "Rz"][d])?;
                    }
                    if a.norm() == 0.0 {
                        return Err(kw.err("region cannot have a 0 length rotation vector"));
                    }
                    region.rotation = Some(Rotation {
                        variable: var.to_string(),
                        point: Vec3::ZERO,
                        axis: a,
                        unit_axis: a / a.norm(),
                    });
                    rotate_words = Some((kw, p, a));
                    dynamic_word = Some(kw);
                }
                "open" => {
                    let w = args.peek().cloned();
                    let f = args.usize("open face")?;
                    if !(1..=6).contains(&f) {
                        return Err(w.unwrap().err("region open face must be 1 to 6"));
                    }
                    region.open_faces[f - 1] = true;
                    open_words.push((kw, f));
                }
                _ => return Err(unknown(kw, "region keyword", &KEYWORDS)),
            }
        }
        let is_boolean = matches!(sw.as_str(), "union" | "intersect");
        if let (true, Some(w)) = (is_boolean, dynamic_word) {
            return Err(w.err("region union or intersect cannot be dynamic"));
        }
        let s = match (lattice_units, lattice) {
            (true, Some(l)) => l.spacings(),
            _ => Vec3::new(1.0, 1.0, 1.0),
        };
        if let Some((_, p, _)) = rotate_words {
            if let Some(r) = region.rotation.as_mut() {
                r.point = Vec3::new(p[0] * s.x, p[1] * s.y, p[2] * s.z);
            }
        }
        let w = &shape_words;
        region.shape = match sw.as_str() {
            "block" => {
                let mut lo = Vec3::ZERO;
                let mut hi = Vec3::ZERO;
                for d in 0..3 {
                    lo[d] = length(w[2 * d], s[d], true, d, domain)?;
                    hi[d] = length(w[2 * d + 1], s[d], false, d, domain)?;
                    if lo[d] > hi[d] {
                        return Err(w[2 * d].err("region block lower bound above upper bound"));
                    }
                }
                Shape::Block { lo, hi }
            }
            "sphere" => {
                let c = Vec3::new(number(w[0], s.x)?, number(w[1], s.y)?, number(w[2], s.z)?);
                let r = number(w[3], s.x)?;
                if r < 0.0 {
                    return Err(w[3].err("region sphere radius must not be negative"));
                }
                Shape::Sphere {
                    center: c,
                    radius: r,
                }
            }
            "cylinder" | "cone" => {
                let axis = axis_index(w[0])?;
                let (p1, p2) = perp(axis);
                let c1 = number(w[1], s[p1])?;
                let c2 = number(w[2], s[p2])?;
                // LAMMPS scales radii by the spacing of the first perpendicular dimension.
                let rs = s[p1];
                let cone = sw.as_str() == "cone";
                let nr = if cone { 2 } else { 1 };
                let radlo = number(w[3], rs)?;
                let radhi = if cone { number(w[4], rs)? } else { radlo };
                let lo = length(w[3 + nr], s[axis], true, axis, domain)?;
                let hi = length(w[4 + nr], s[axis], false, axis, domain)?;
                if cone {
                    if radlo < 0.0 || radhi < 0.0 || (radlo == 0.0 && radhi == 0.0) {
                        return Err(w[3].err("illegal radius in region cone"));
                    }
                    if hi == lo {
                        return Err(w[6].err("illegal cone length in region cone"));
                    }
                    Shape::Cone {
                        axis,
                        c1,
                        c2,
                        radlo,
                        radhi,
                        lo,
                        hi,
                    }
                } else {
                    if radlo <= 0.0 {
                        return Err(w[3].err("region cylinder radius must be positive"));
                    }
                    Shape::Cylinder {
                        axis,
                        c1,
                        c2,
                        radius: radlo,
                        lo,
                        hi,
                    }
                }
            }
            "plane" => {
                let p = Vec3::new(number(w[0], s.x)?, number(w[1], s.y)?, number(w[2], s.z)?);
                let n = Vec3::new(number(w[3], 1.0)?, number(w[4], 1.0)?, number(w[5], 1.0)?);
                let len = n.norm();
                if len == 0.0 {
                    return Err(w[3].err("region plane normal vector is invalid"));
                }
                Shape::Plane {
                    point: p,
                    normal: n / len,
                }
            }
            "berkovich" => {
                let tip = Vec3::new(number(w[0], s.x)?, number(w[1], s.y)?, number(w[2], s.z)?);
                let r = number(w[3], s.x)?;
                if r.is_nan() || r <= 0.0 {
                    return Err(w[3].err("region berkovich tip radius must be positive"));
                }
                Shape::Berkovich {
                    tip,
                    geom: Berkovich::new(r, face_angle.to_radians(), azimuth.to_radians()),
                }
            }
            "prism" => {
                let mut lo = Vec3::ZERO;
                let mut hi = Vec3::ZERO;
                for d in 0..3 {
                    lo[d] = length(w[2 * d], s[d], true, d, domain)?;
                    hi[d] = length(w[2 * d + 1], s[d], false, d, domain)?;
                    if lo[d] >= hi[d] {
                        return Err(w[2 * d].err("illegal region prism bounds"));
                    }
                }
                let tilt = [number(w[6], s.x)?, number(w[7], s.x)?, number(w[8], s.y)?];
                let (h0, h1, h2) = (hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
                let (xy, xz, yz) = (tilt[0], tilt[1], tilt[2]);
                let h_inv = [
                    1.0 / h0,
                    1.0 / h1,
                    1.0 / h2,
                    -yz / (h1 * h2),
                    (yz * xy - h1 * xz) / (h0 * h1 * h2),
                    -xy / (h0 * h1),
                ];
                Shape::Prism {
                    lo,
                    hi,
                    tilt,
                    h_inv,
                }
            }
            _ => {
                let mut subs = Vec::with_capacity(w.len());
                for sub in w.iter() {
                    let r = regions(&sub.text)
                        .ok_or_else(|| sub.err(format!("region {} does not exist", sub.text)))?;
                    subs.push(r);
                }
                if sw.as_str() == "union" {
                    Shape::Union(subs)
                } else {
                    Shape::Intersect(subs)
                }
            }
        };
        // Which faces a style has (LAMMPS rejects the others).
        let nfaces = match &region.shape {
            Shape::Block { .. } => 6,
            Shape::Cylinder { .. } | Shape::Cone { .. } => 3,
            _ => 0,
        };
        for (kw, f) in open_words {
            if f > nfaces {
                return Err(kw.err(format!("region style {} has no open face {f}", sw.text)));
            }
        }
        Ok(region)
    }

    /// True if the region moves or rotates (LAMMPS `dynamic`).
    pub fn is_dynamic(&self) -> bool {
        self.rotation.is_some() || self.move_vars.iter().any(|v| v.is_some())
    }

    /// True if any face is open.
    pub fn is_open(&self) -> bool {
        self.open_faces.iter().any(|&f| f)
    }

    /// The variables to evaluate before `set_motion` (empty for a static region). For
    /// union/intersect, whose sub-regions may move, use `sub_regions_mut`.
    pub fn motion_variables(&self) -> MotionVariables<'_> {
        MotionVariables {
            displacement: [
                self.move_vars[0].as_deref(),
                self.move_vars[1].as_deref(),
                self.move_vars[2].as_deref(),
            ],
            angle: self.rotation.as_ref().map(|r| r.variable.as_str()),
        }
    }

    /// Set the current displacement and rotation angle (radians), i.e. LAMMPS's
    /// `prematch()` with the variables already evaluated. Components whose `move` variable
    /// is NULL must be passed as 0.
    pub fn set_motion(&mut self, displacement: Vec3, angle: f64) {
        self.displacement = displacement;
        self.theta = angle;
        self.sin_theta = angle.sin();
        self.cos_theta = angle.cos();
    }

    pub fn displacement(&self) -> Vec3 {
        self.displacement
    }

    pub fn angle(&self) -> f64 {
        self.theta
    }

    /// Direct sub-regions of a union/intersect (which LAMMPS lets move on their own).
    /// Restart: the velocity state (step of the last update, previous displacement and
    /// angle, velocities), this region's then its members', as numbers.
    pub fn motion_state(&self) -> Vec<f64> {
        let v = &self.velocity;
        let mut out = vec![v.step.is_some() as u8 as f64, v.step.unwrap_or(0) as f64];
        out.extend_from_slice(&v.prev);
        for w in [v.v, v.omega, v.rpoint] {
            out.extend_from_slice(&[w.x, w.y, w.z]);
        }
        if let Shape::Union(subs) | Shape::Intersect(subs) = &self.shape {
            for r in subs {
                out.extend(r.motion_state());
            }
        }
        out
    }

    /// Restore `motion_state` (the error says why it does not fit this region).
    pub fn set_motion_state(&mut self, state: &[f64]) -> std::result::Result<(), String> {
        fn take(r: &mut Region, s: &mut &[f64]) -> std::result::Result<(), String> {
            if s.len() < 15 {
                return Err(format!("motion state of region {} is too short", r.name));
            }
            let v = &mut r.velocity;
            v.step = (s[0] != 0.0).then_some(s[1] as i64);
            v.prev.copy_from_slice(&s[2..6]);
            v.v = Vec3::new(s[6], s[7], s[8]);
            v.omega = Vec3::new(s[9], s[10], s[11]);
            v.rpoint = Vec3::new(s[12], s[13], s[14]);
            *s = &s[15..];
            for sub in r.sub_regions_mut() {
                take(sub, s)?;
            }
            Ok(())
        }
        let mut s = state;
        take(self, &mut s)?;
        if !s.is_empty() {
            return Err(format!(
                "motion state of region {} is longer than the region (a different region?)",
                self.name
            ));
        }
        Ok(())
    }

    pub fn sub_regions_mut(&mut self) -> &mut [Region] {
        match &mut self.shape {
            Shape::Union(v) | Shape::Intersect(v) => v,
            _ => &mut [],
        }
    }

    /// Rotation about the rotation axis through P by `angle` (right-hand rule), in
    /// LAMMPS's operation order: P + C + A cos + (u x A) sin, with C the axial part of X-P.
    #[inline]
    fn rotate(&self, x: Vec3, sin: f64, cos: f64) -> Vec3 {
        let r = match &self.rotation {
            Some(r) => r,
            None => return x,
        };
        let u = r.unit_axis;
        let d = x - r.point;
        let dotr = d.x * u.x + d.y * u.y + d.z * u.z;
        let c = u * dotr;
        let a = d - c;
        let b = Vec3::new(
            u.y * a.z - u.z * a.y,
            u.z * a.x - u.x * a.z,
            u.x * a.y - u.y * a.x,
        );
        let disp = Vec3::new(
            a.x * cos + b.x * sin,
            a.y * cos + b.y * sin,
            a.z * cos + b.z * sin,
        );
        Vec3::new(
            r.point.x + c.x + disp.x,
            r.point.y + c.y + disp.y,
            r.point.z + c.z + disp.z,
        )
    }

    /// Box point to region frame: undisplace, then unrotate.
    #[inline]
    pub fn inverse_transform(&self, x: Vec3) -> Vec3 {
        let y = x - self.displacement;
        if self.rotation.is_some() {
            self.rotate(y, -self.sin_theta, self.cos_theta)
        } else {
            y
        }
    }

    /// Region frame to box: rotate, then displace.
    #[inline]
    pub fn forward_transform(&self, x: Vec3) -> Vec3 {
        let y = if self.rotation.is_some() {
            self.rotate(x, self.sin_theta, self.cos_theta)
        } else {
            x
        };
        y + self.displacement
    }

    /// LAMMPS `match`: is x in the region, honouring side, motion and open faces.
    #[inline]
    pub fn contains(&self, x: Vec3) -> bool {
        let x = if self.is_dynamic() {
            self.inverse_transform(x)
        } else {
            x
        };
        if self.is_open() {
            return true;
        }
        self.shape.inside(x) == self.interior
    }

    /// LAMMPS's region extent, if it has one (bboxflag): interior primitives except plane;
    /// a union if all its members have one; an intersect if any member has one. The extent
    /// is that of the unmoved region, as in LAMMPS (which does not move it with the region).
    pub fn bounding_box(&self) -> Option<(Vec3, Vec3)> {
        if !self.interior {
            return None;
        }
        match &self.shape {
            Shape::Block { lo, hi } => Some((*lo, *hi)),
            Shape::Sphere { center, radius } => {
                let r = Vec3::new(*radius, *radius, *radius);
                Some((*center - r, *center + r))
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => Some(axial_box(*axis, *c1, *c2, *radius, *lo, *hi)),
            Shape::Cone {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            } => Some(axial_box(*axis, *c1, *c2, radlo.max(*radhi), *lo, *hi)),
            Shape::Plane { .. } | Shape::Berkovich { .. } => None,
            Shape::Prism { lo, hi, tilt, .. } => {
                let (xy, xz, yz) = (tilt[0], tilt[1], tilt[2]);
                Some((
                    Vec3::new(lo.x + xy.min(0.0) + xz.min(0.0), lo.y + yz.min(0.0), lo.z),
                    Vec3::new(hi.x + xy.max(0.0) + xz.max(0.0), hi.y + yz.max(0.0), hi.z),
                ))
            }
            Shape::Union(subs) => {
                let mut acc: Option<(Vec3, Vec3)> = None;
                for s in subs {
                    let (l, h) = s.bounding_box()?;
                    acc = Some(match acc {
                        None => (l, h),
                        Some((al, ah)) => (min3(al, l), max3(ah, h)),
                    });
                }
                acc
            }
            Shape::Intersect(subs) => {
                let mut acc: Option<(Vec3, Vec3)> = None;
                for (l, h) in subs.iter().filter_map(|s| s.bounding_box()) {
                    acc = Some(match acc {
                        None => (l, h),
                        Some((al, ah)) => (max3(al, l), min3(ah, h)),
                    });
                }
                acc
            }
        }
    }

    /// True if `surface` is implemented for this region's shape (all but prism; a union or
    /// intersect if all its members have it).
    pub fn has_surface(&self) -> bool {
        match &self.shape {
            Shape::Prism { .. } => false,
            Shape::Union(v) | Shape::Intersect(v) => v.iter().all(|r| r.has_surface()),
            _ => true,
        }
    }

    /// Most contacts one particle can have at once (LAMMPS `tmax`).
    pub fn max_contacts(&self) -> usize {
        match &self.shape {
            Shape::Block { .. } => 6,
            Shape::Cylinder { .. } | Shape::Cone { .. } => 3,
            Shape::Union(v) | Shape::Intersect(v) => v.iter().map(|r| r.max_contacts()).sum(),
            _ => 1,
        }
    }

    /// Contacts of a particle at x with the region's surface closer than `cutoff` (LAMMPS
    /// `Region::surface`): `side in` regions give the inner faces of the shape within cutoff
    /// of a point inside it (several at once near edges); `side out` regions give the one
    /// nearest point of the shape's outer surface for a point outside it. For an open
    /// region both kinds are tried, skipping open faces. Motion is honoured: the contact's
    /// delta is recomputed from the moved surface point, and `vwall` is the surface velocity
    /// there (see [`Region::update_motion`]). Union/intersect (as LAMMPS): the members'
    /// contacts whose surface point lies outside every other closed member (union) or inside
    /// every other member (intersect; see [`hides_contact`] for open members). `out` is
    /// cleared first; nothing is allocated once it has capacity. Prism yields no contacts
    /// (`has_surface` is false).
    pub fn surface(&self, x: Vec3, cutoff: f64, out: &mut Vec<SurfaceContact>) {
        out.clear();
        self.append_surface(x, cutoff, self.interior, out);
    }

    fn append_surface(&self, x: Vec3, cutoff: f64, interior: bool, out: &mut Vec<SurfaceContact>) {
        if let Shape::Union(subs) | Shape::Intersect(subs) = &self.shape {
            let union = matches!(self.shape, Shape::Union(_));
            for (k, sub) in subs.iter().enumerate() {
                let start = out.len();
                // the exterior of the combination uses the members' other side (LAMMPS flips
                // each member's interior flag)
                let side = if interior {
                    sub.interior
                } else {
                    !sub.interior
                };
                sub.append_surface(x, cutoff, side, out);
                let mut j = start;
                while j < out.len() {
                    let xs = x - out[j].delta;
                    let keep = subs
                        .iter()
                        .enumerate()
                        .filter(|&(m, _)| m != k)
                        .all(|(_, o)| !hides_contact(o, xs, union, interior));
                    if keep {
                        out[j].iwall += 16 * (k + 1);
                        j += 1;
                    } else {
                        out.swap_remove(j);
                    }
                }
            }
            return;
        }
        let start = out.len();
        let dynamic = self.is_dynamic();
        let xl = if dynamic {
            self.inverse_transform(x)
        } else {
            x
        };
        if !self.is_open() {
            if interior {
                self.surface_interior(xl, cutoff, out);
            } else {
                self.surface_exterior(xl, cutoff, out);
            }
        } else {
            self.surface_exterior(xl, cutoff, out);
            self.surface_interior(xl, cutoff, out);
        }
        if self.rotation.is_some() {
            for c in out[start..].iter_mut() {
                let xs = self.forward_transform(xl - c.delta);
                c.delta = x - xs;
            }
        }
        if dynamic {
            for c in out[start..].iter_mut() {
                c.vwall = self.surface_velocity(x - c.delta);
            }
        }
    }

    /// Velocity of the region's surface at point xs (box frame), LAMMPS `velocity_contact`.
    pub fn surface_velocity(&self, xs: Vec3) -> Vec3 {
        let v = &self.velocity;
        let mut vw = if self.move_vars.iter().any(|m| m.is_some()) {
            v.v
        } else {
            Vec3::ZERO
        };
        if self.rotation.is_some() {
            vw += v.omega.cross(xs - v.rpoint);
        }
        vw
    }

    /// LAMMPS `prematch` + `set_velocity` for step `step`: evaluate the motion variables
    /// with `eval` (NULL components are 0), move the region, and update its velocity as the
    /// backward difference to the previous call (zero on step 0; the first call differences
    /// against zero displacement, as LAMMPS's reset `prev`). Repeated calls within one step
    /// only re-evaluate the motion. Members of a union/intersect are updated too.
    pub fn update_motion(
        &mut self,
        eval: &dyn Fn(&str) -> Result<f64>,
        step: i64,
        dt: f64,
    ) -> Result<()> {
        for sub in self.sub_regions_mut() {
            sub.update_motion(eval, step, dt)?;
        }
        if !self.is_dynamic() {
            return Ok(());
        }
        let mut d = Vec3::ZERO;
        for k in 0..3 {
            if let Some(name) = &self.move_vars[k] {
                d[k] = eval(name)?;
            }
        }
        let angle = match &self.rotation {
            Some(r) => eval(&r.variable)?,
            None => 0.0,
        };
        self.set_motion(d, angle);
        if self.velocity.step == Some(step) {
            return Ok(());
        }
        let vel = &mut self.velocity;
        vel.step = Some(step);
        let first = step > 0;
        vel.v = if first {
            Vec3::new(d.x - vel.prev[0], d.y - vel.prev[1], d.z - vel.prev[2]) / dt
        } else {
            Vec3::ZERO
        };
        vel.prev[0] = d.x;
        vel.prev[1] = d.y;
        vel.prev[2] = d.z;
        if let Some(r) = &self.rotation {
            vel.rpoint = r.point + d;
            vel.omega = if first {
                r.axis * ((angle - vel.prev[3]) / dt)
            } else {
                Vec3::ZERO
            };
            vel.prev[3] = angle;
        }
        Ok(())
    }

    /// The point the torque on a wall made of this region is taken about: the shape's anchor
    /// (block centre, sphere centre, cylinder/cone axis point at `lo`, plane point, Berkovich
    /// lowest tip point; the origin for union/intersect/prism), carried by the region's
    /// current motion.
    pub fn reference_point(&self) -> Vec3 {
        let anchor = match &self.shape {
            Shape::Block { lo, hi } => (*lo + *hi) * 0.5,
            Shape::Sphere { center, .. } => *center,
            Shape::Cylinder {
                axis, c1, c2, lo, ..
            }
            | Shape::Cone {
                axis, c1, c2, lo, ..
            } => {
                let (p1, p2) = perp(*axis);
                let mut p = Vec3::ZERO;
                p[p1] = *c1;
                p[p2] = *c2;
                p[*axis] = *lo;
                p
            }
            Shape::Plane { point, .. } => *point,
            Shape::Berkovich { tip, .. } => *tip,
            _ => Vec3::ZERO,
        };
        if self.is_dynamic() {
            self.forward_transform(anchor)
        } else {
            anchor
        }
    }

    fn surface_interior(&self, x: Vec3, cutoff: f64, out: &mut Vec<SurfaceContact>) {
        let open = self.open_faces;
        let flat = |r: f64, delta: Vec3, iwall: usize| SurfaceContact {
            r,
            delta,
            radii: [0.0, 0.0],
            on_edge: false,
            iwall,
            vwall: Vec3::ZERO,
        };
        match &self.shape {
            Shape::Block { lo, hi } => {
                if !self.shape.inside(x) {
                    return;
                }
                for d in 0..3 {
                    let dl = x[d] - lo[d];
                    if dl < cutoff && !open[2 * d] {
                        out.push(flat(dl, unit(d) * dl, 2 * d));
                    }
                    let dh = hi[d] - x[d];
                    if dh < cutoff && !open[2 * d + 1] {
                        out.push(flat(dh, unit(d) * -dh, 2 * d + 1));
                    }
                }
            }
            Shape::Sphere { center, radius } => {
                let del = x - *center;
                let r = del.norm();
                if r > *radius || r == 0.0 {
                    return;
                }
                let gap = radius - r;
                if gap < cutoff {
                    out.push(SurfaceContact {
                        r: gap,
                        delta: del * (1.0 - radius / r),
                        radii: [-radius, -radius],
                        on_edge: false,
                        iwall: 0,
                        vwall: Vec3::ZERO,
                    });
                }
            }
            Shape::Cylinder { .. } | Shape::Cone { .. } => {
                let a = Axial::of(&self.shape);
                let (rho, z, er) = a.meridian(x);
                if rho > a.radius_at(z) || z < a.lo || z > a.hi {
                    return;
                }
                // Mantle: nearest point on the generator segment in x's meridian half-plane.
                if rho > 0.0 && !open[2] {
                    let (sr, sz, t) =
                        nearest_on_segment((a.radlo, a.lo), (a.radhi, a.hi), (rho, z));
                    let xs = a.point(sr, sz, er);
                    let delta = x - xs;
                    let r = delta.norm();
                    if r < cutoff {
                        let rim = t <= 0.0 || t >= 1.0 || sr == 0.0;
                        let rc = if rim { 0.0 } else { -sr * a.secant() };
                        out.push(SurfaceContact {
                            r,
                            delta,
                            radii: [rc, 0.0],
                            on_edge: rim,
                            iwall: 2,
                            vwall: Vec3::ZERO,
                        });
                    }
                }
                let dl = z - a.lo;
                if dl < cutoff && !open[0] {
                    out.push(flat(dl, unit(a.axis) * dl, 0));
                }
                let dh = a.hi - z;
                if dh < cutoff && !open[1] {
                    out.push(flat(dh, unit(a.axis) * -dh, 1));
                }
            }
            Shape::Plane { point, normal } => {
                let dot = (x - *point).dot(*normal);
                if dot < cutoff && dot >= 0.0 {
                    out.push(flat(dot, *normal * dot, 0));
                }
            }
            Shape::Berkovich { tip, geom } => {
                if let Some(c) = berkovich_contact(geom, x - *tip, cutoff, true) {
                    out.push(c);
                }
            }
            Shape::Prism { .. } | Shape::Union(_) | Shape::Intersect(_) => {}
        }
    }

    fn surface_exterior(&self, x: Vec3, cutoff: f64, out: &mut Vec<SurfaceContact>) {
        let open = self.open_faces;
        match &self.shape {
            Shape::Block { lo, hi } => {
                if (0..3).all(|d| x[d] > lo[d] && x[d] < hi[d]) {
                    return;
                }
                // far from the box: nothing within cutoff (the clamped point is the nearest)
                let far2: f64 = (0..3)
                    .map(|d| {
                        let e = x[d] - x[d].clamp(lo[d], hi[d]);
                        e * e
                    })
                    .sum();
                if far2 >= cutoff * cutoff {
                    return;
                }
                // Nearest point over the closed faces, each a rectangle.
                let mut best: Option<(f64, Vec3, bool, usize)> = None;
                for (face, &is_open) in open.iter().enumerate() {
                    if is_open {
                        continue;
                    }
                    let d = face / 2;
                    let mut p = x;
                    p[d] = if face % 2 == 0 { lo[d] } else { hi[d] };
                    let mut edge = false;
                    for e in (0..3).filter(|&e| e != d) {
                        let c = x[e].clamp(lo[e], hi[e]);
                        edge |= c != x[e];
                        p[e] = c;
                    }
                    let r2 = (x - p).norm2();
                    if best.is_none_or(|b| r2 < b.0) {
                        best = Some((r2, p, edge, face));
                    }
                }
                if let Some((r2, p, edge, face)) = best {
                    let r = r2.sqrt();
                    if r < cutoff {
                        out.push(SurfaceContact {
                            r,
                            delta: x - p,
                            radii: [0.0, 0.0],
                            on_edge: edge,
                            iwall: face,
                            vwall: Vec3::ZERO,
                        });
                    }
                }
            }
            Shape::Sphere { center, radius } => {
                let del = x - *center;
                let r = del.norm();
                if r < *radius {
                    return;
                }
                let gap = r - radius;
                if gap < cutoff {
                    out.push(SurfaceContact {
                        r: gap,
                        delta: del * (1.0 - radius / r),
                        radii: [*radius, *radius],
                        on_edge: false,
                        iwall: 0,
                        vwall: Vec3::ZERO,
                    });
                }
            }
            Shape::Cylinder { .. } | Shape::Cone { .. } => {
                let a = Axial::of(&self.shape);
                let (rho, z, mut er) = a.meridian(x);
                if rho < a.radius_at(z) && z > a.lo && z < a.hi {
                    return;
                }
                // beyond cutoff of the shape's bounding cylinder: no surface point is nearer
                if rho >= a.radlo.max(a.radhi) + cutoff || z <= a.lo - cutoff || z >= a.hi + cutoff
                {
                    return;
                }
                if rho == 0.0 {
                    // On the axis every meridian is equally near: take any one.
                    er = unit(perp(a.axis).0);
                }
                // The cross-section in the meridian half-plane is the trapezoid
                // (0,lo) (radlo,lo) (radhi,hi) (0,hi); the nearest point of the surface of
                // revolution lies in x's own half-plane, so a 2d search is exact.
                let mut best: Option<(f64, f64, f64, bool, usize, f64)> = None;
                let mut consider = |p: (f64, f64), q: (f64, f64), iwall: usize| {
                    let (sr, sz, t) = nearest_on_segment(p, q, (rho, z));
                    let d2 = (sr - rho) * (sr - rho) + (sz - z) * (sz - z);
                    let ends = t <= 0.0 || t >= 1.0;
                    if best.is_none_or(|b| d2 < b.0) {
                        best = Some((d2, sr, sz, ends, iwall, t));
                    }
                };
                if !open[2] {
                    consider((a.radlo, a.lo), (a.radhi, a.hi), 2);
                }
                if !open[0] {
                    consider((0.0, a.lo), (a.radlo, a.lo), 0);
                }
                if !open[1] {
                    consider((0.0, a.hi), (a.radhi, a.hi), 1);
                }
                if let Some((_, sr, sz, ends, iwall, t)) = best {
                    let xs = a.point(sr, sz, er);
                    let delta = x - xs;
                    let r = delta.norm();
                    if r < cutoff {
                        // A cap's centre (t = 0) is an ordinary flat point; its rim is an edge.
                        let edge = match iwall {
                            2 => ends || sr == 0.0,
                            0 => t >= 1.0 || a.radlo == 0.0,
                            _ => t >= 1.0 || a.radhi == 0.0,
                        };
                        let rc = if iwall == 2 && !edge {
                            sr * a.secant()
                        } else {
                            0.0
                        };
                        out.push(SurfaceContact {
                            r,
                            delta,
                            radii: [rc, 0.0],
                            on_edge: edge,
                            iwall,
                            vwall: Vec3::ZERO,
                        });
                    }
                }
            }
            Shape::Plane { point, normal } => {
                let dot = (x - *point).dot(*normal);
                if dot <= 0.0 && -dot < cutoff {
                    out.push(SurfaceContact {
                        r: -dot,
                        delta: *normal * dot,
                        radii: [0.0, 0.0],
                        on_edge: false,
                        iwall: 0,
                        vwall: Vec3::ZERO,
                    });
                }
            }
            Shape::Berkovich { tip, geom } => {
                if let Some(c) = berkovich_contact(geom, x - *tip, cutoff, false) {
                    out.push(c);
                }
            }
            Shape::Prism { .. } | Shape::Union(_) | Shape::Intersect(_) => {}
        }
    }
}

/// Does member `other` of a union (`union`) or intersect hide a contact whose surface point
/// is xs, on the combination's `interior` side? A union keeps the points outside its other
/// members, an intersect those inside them. An open member matches every point (LAMMPS
/// `match`), so LAMMPS's union never lets one hide a contact (it tests `openflag`, and its
/// exterior side flips the member's side, which an open member ignores), while its
/// intersect's exterior side hides every contact at an open member.
fn hides_contact(other: &Region, xs: Vec3, union: bool, interior: bool) -> bool {
    match (union, interior) {
        (true, _) => !other.is_open() && other.contains(xs),
        (false, true) => !other.contains(xs),
        (false, false) => other.is_open() || !other.contains(xs),
    }
}

/// Contact of a particle centred at x (indenter frame) with the blunted Berkovich surface,
/// from outside (`interior` false) or inside. The curvature is the blend of
/// [`Berkovich::curvature`] over the patch half-width a = sqrt(cutoff * overlap), reported as
/// an equivalent sphere (both radii 1/kappa; negative from inside).
fn berkovich_contact(
    g: &Berkovich,
    x: Vec3,
    cutoff: f64,
    interior: bool,
) -> Option<SurfaceContact> {
    if !interior && g.distance_bound(x) >= g.radius + cutoff {
        return None;
    }
    let c = g.closest(x);
    if c.feature == Feature::Inside || c.dist == 0.0 {
        return None;
    }
    let gap = if interior {
        g.radius - c.dist
    } else {
        c.dist - g.radius
    };
    if gap < 0.0 || gap >= cutoff {
        return None;
    }
    let n = (x - c.point) / c.dist;
    let s = c.point + n * g.radius;
    let a = (cutoff * (cutoff - gap)).sqrt().max(1e-9 * cutoff);
    let kappa = g.curvature(s, a);
    let rc = if kappa > 0.0 {
        if interior {
            -1.0 / kappa
        } else {
            1.0 / kappa
        }
    } else {
        0.0
    };
    let iwall = match c.feature {
        Feature::Face(k) => k,
        Feature::Edge(k) => 3 + k,
        _ => 6,
    };
    Some(SurfaceContact {
        r: gap,
        delta: x - s,
        radii: [rc, rc],
        on_edge: false,
        iwall,
        vwall: Vec3::ZERO,
    })
}

impl Shape {
    /// LAMMPS `inside`: 1 inside or on the surface, in the region frame, side ignored.
    /// The comparisons are those of the 2021 sources (distances via sqrt, closed bounds).
    #[inline]
    pub fn inside(&self, x: Vec3) -> bool {
        match self {
            Shape::Block { lo, hi } => {
                x.x >= lo.x
                    && x.x <= hi.x
                    && x.y >= lo.y
                    && x.y <= hi.y
                    && x.z >= lo.z
                    && x.z <= hi.z
            }
            Shape::Sphere { center, radius } => {
                let d = x - *center;
                (d.x * d.x + d.y * d.y + d.z * d.z).sqrt() <= *radius
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                let (p1, p2) = perp(*axis);
                let (d1, d2) = (x[p1] - c1, x[p2] - c2);
                let dist = (d1 * d1 + d2 * d2).sqrt();
                dist <= *radius && x[*axis] >= *lo && x[*axis] <= *hi
            }
            Shape::Cone {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            } => {
                let (p1, p2) = perp(*axis);
                let (d1, d2) = (x[p1] - c1, x[p2] - c2);
                let dist = (d1 * d1 + d2 * d2).sqrt();
                let z = x[*axis];
                let current = radlo + (z - lo) * (radhi - radlo) / (hi - lo);
                dist <= current && z >= *lo && z <= *hi
            }
            Shape::Plane { point, normal } => {
                (x.x - point.x) * normal.x + (x.y - point.y) * normal.y + (x.z - point.z) * normal.z
                    >= 0.0
            }
            Shape::Prism { lo, h_inv, .. } => {
                let h = h_inv;
                let a = h[0] * (x.x - lo.x) + h[5] * (x.y - lo.y) + h[4] * (x.z - lo.z);
                let b = h[1] * (x.y - lo.y) + h[3] * (x.z - lo.z);
                let c = h[2] * (x.z - lo.z);
                (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&c)
            }
            Shape::Union(subs) => subs.iter().any(|s| s.contains(x)),
            Shape::Intersect(subs) => subs.iter().all(|s| s.contains(x)),
            Shape::Berkovich { tip, geom } => geom.contains(x - *tip),
        }
    }
}

/// Cylinder or cone in axial coordinates (a cylinder is a cone with equal radii).
struct Axial {
    axis: usize,
    c1: f64,
    c2: f64,
    radlo: f64,
    radhi: f64,
    lo: f64,
    hi: f64,
}

impl Axial {
    fn of(s: &Shape) -> Axial {
        match *s {
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => Axial {
                axis,
                c1,
                c2,
                radlo: radius,
                radhi: radius,
                lo,
                hi,
            },
            Shape::Cone {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            } => Axial {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            },
            _ => unreachable!("Axial::of is only called on cylinders and cones"),
        }
    }
    fn radius_at(&self, z: f64) -> f64 {
        if self.radlo == self.radhi {
            self.radlo
        } else {
            self.radlo + (z - self.lo) * (self.radhi - self.radlo) / (self.hi - self.lo)
        }
    }
    /// 1/cos(beta) for the half-angle beta: the circumferential radius of curvature of the
    /// mantle is rho/cos(beta).
    fn secant(&self) -> f64 {
        let t = (self.radhi - self.radlo) / (self.hi - self.lo);
        (1.0 + t * t).sqrt()
    }
    /// (radial distance, axial coordinate, radial unit vector) of x.
    fn meridian(&self, x: Vec3) -> (f64, f64, Vec3) {
        let (p1, p2) = perp(self.axis);
        let mut e = Vec3::ZERO;
        e[p1] = x[p1] - self.c1;
        e[p2] = x[p2] - self.c2;
        let rho = e.norm();
        let er = if rho > 0.0 { e / rho } else { e };
        (rho, x[self.axis], er)
    }
    fn point(&self, rho: f64, z: f64, er: Vec3) -> Vec3 {
        let (p1, p2) = perp(self.axis);
        let mut p = er * rho;
        p[p1] += self.c1;
        p[p2] += self.c2;
        p[self.axis] = z;
        p
    }
}

/// Nearest point to c on segment a-b in 2d, with its parameter t (clamped to [0, 1]).
fn nearest_on_segment(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> (f64, f64, f64) {
    let (bx, by) = (b.0 - a.0, b.1 - a.1);
    let len2 = bx * bx + by * by;
    let t = if len2 > 0.0 {
        (((c.0 - a.0) * bx + (c.1 - a.1) * by) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a.0 + t * bx, a.1 + t * by, t)
}

fn unit(d: usize) -> Vec3 {
    let mut v = Vec3::ZERO;
    v[d] = 1.0;
    v
}

fn axial_box(axis: usize, c1: f64, c2: f64, r: f64, lo: f64, hi: f64) -> (Vec3, Vec3) {
    let (p1, p2) = perp(axis);
    let mut l = Vec3::ZERO;
    let mut h = Vec3::ZERO;
    l[axis] = lo;
    h[axis] = hi;
    l[p1] = c1 - r;
    h[p1] = c1 + r;
    l[p2] = c2 - r;
    h[p2] = c2 + r;
    (l, h)
}

fn min3(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::new(a.x.min(b.x), a.y.min(b.y), a.z.min(b.z))
}

fn max3(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::new(a.x.max(b.x), a.y.max(b.y), a.z.max(b.z))
}

/// An error for a region used where a surface is needed but not implemented.
pub fn no_surface_error(w: &Word) -> Error {
    w.err(
        "surface contacts are implemented for block, sphere, cylinder, cone, plane, berkovich, union and intersect regions (not prism)",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Boundary;
    use crate::lattice::tests::{cmd, lattice, lmp_dump};
    use std::collections::HashMap;

    fn box_domain(lo: f64, hi: f64) -> Domain {
        Domain {
            lo: Vec3::new(lo, lo, lo),
            hi: Vec3::new(hi, hi, hi),
            boundary: [[Boundary::Periodic; 2]; 3],
            dimension: 3,
            defined: true,
            ..Domain::default()
        }
    }

    /// Parse `region ...` lines in order, each able to refer to the earlier ones; motion
    /// variables are looked up in `vars` and applied.
    fn regions(
        lines: &[&str],
        lat: Option<&Lattice>,
        dom: &Domain,
        vars: &HashMap<&str, f64>,
    ) -> Result<HashMap<String, Region>> {
        let mut map: HashMap<String, Region> = HashMap::new();
        for line in lines {
            let c = cmd(&format!("region {line}"));
            let mut a = c.args();
            let lookup = |n: &str| map.get(n).cloned();
            let mut r = Region::parse(&mut a, lat, Some(dom), &lookup)?;
            let mv = r.motion_variables();
            let val = |n: Option<&str>| n.and_then(|n| vars.get(n).copied()).unwrap_or(0.0);
            let disp = Vec3::new(
                val(mv.displacement[0]),
                val(mv.displacement[1]),
                val(mv.displacement[2]),
            );
            let th = val(mv.angle);
            r.set_motion(disp, th);
            map.insert(r.name.clone(), r);
        }
        Ok(map)
    }

    /// create_atoms region `target` in lmp and here; compare IDs and positions.
    fn check(lat: &str, lines: &[&str], target: &str, vars: &[(&str, f64)]) -> usize {
        let (lo, hi) = (0.0, 20.0);
        let mut deck = format!(
            "units si\nboundary p p p\nlattice {lat}\n\
             region box block {lo} {hi} {lo} {hi} {lo} {hi} units box\ncreate_box 1 box\n"
        );
        for (n, v) in vars {
            deck += &format!("variable {n} equal {v:.17e}\n");
        }
        for l in lines {
            deck += &format!("region {l}\n");
        }
        deck += &format!(
            "create_atoms 1 region {target}\nmass 1 1.0\n\
             write_dump all custom f id x y z modify format float %.17g\n"
        );
        let lmp = lmp_dump(&deck);
        let l = lattice(lat, "si", 3).unwrap();
        let dom = box_domain(lo, hi);
        let vars: HashMap<&str, f64> = vars.iter().cloned().collect();
        let map = regions(lines, Some(&l), &dom, &vars).unwrap();
        let r = &map[target];
        let ours = l.create_atoms_region(&dom, r.bounding_box(), |x| r.contains(x));
        assert_eq!(ours.len(), lmp.len(), "count differs for {lines:?}");
        for (k, ((x, _), (id, p))) in ours.iter().zip(&lmp).enumerate() {
            assert_eq!(*id, k as u64 + 1);
            for d in 0..3 {
                assert!((x[d] - p[d]).abs() <= 1e-12, "{lines:?}: atom {id} differs");
            }
        }
        lmp.len()
    }

    #[test]
    fn block_sphere_plane_match_lmp_in_lattice_and_box_units() {
        // fcc 2.0: spacing 2, so lattice units double every length; points lie on the faces.
        assert!(check("fcc 2.0", &["r block 1 5 2 6 0 4"], "r", &[]) > 0);
        check("fcc 2.0", &["r block 1 5 2 6 0 4 side out"], "r", &[]);
        check("fcc 2.0", &["r block 2 10 4 12 0 8 units box"], "r", &[]);
        check("fcc 2.0", &["r block INF 4 EDGE 3 2 INF"], "r", &[]);
        check("fcc 2.0", &["r sphere 5 5 5 2.5"], "r", &[]);
        check(
            "fcc 2.0",
            &["r sphere 10 10 10 5 units box side out"],
            "r",
            &[],
        );
        check("fcc 2.0", &["r plane 10 10 10 1 1 0 units box"], "r", &[]);
        check("fcc 2.0", &["r plane 3 4 5 -1 0.5 2 side out"], "r", &[]);
    }

    #[test]
    fn cylinder_cone_prism_match_lmp() {
        check("fcc 2.0", &["r cylinder z 5 5 2 INF EDGE"], "r", &[]);
        check("fcc 2.0", &["r cylinder x 8 12 5 1 17 units box"], "r", &[]);
        check("fcc 2.0", &["r cylinder y 4 6 3 1 8 side out"], "r", &[]);
        check("fcc 2.0", &["r cone z 5 5 0 3 1 8"], "r", &[]);
        check(
            "fcc 2.0",
            &["r cone x 10 10 6 1 2 18 units box side out"],
            "r",
            &[],
        );
        check("fcc 2.0", &["r cone y 4 5 3.5 0.5 0.5 9"], "r", &[]);
        check("bcc 2.0", &["r prism 1 8 1 8 1 8 2 1 0.5"], "r", &[]);
    }

    #[test]
    fn union_intersect_match_lmp() {
        let lines = [
            "a sphere 4 4 4 3",
            "b block 3 9 3 9 3 9",
            "c cylinder z 6 6 2 INF INF side out",
            "u union 2 a b",
            "i intersect 2 b c",
            "j intersect 3 a b c",
        ];
        check("fcc 2.0", &lines, "u", &[]);
        check("fcc 2.0", &lines, "i", &[]);
        check("fcc 2.0", &lines, "j", &[]);
        let lines2 = [
            "a sphere 4 4 4 3",
            "b block 3 9 3 9 3 9",
            "u union 2 a b side out",
        ];
        check("fcc 2.0", &lines2, "u", &[]);
    }

    #[test]
    fn moving_and_rotating_regions_match_lmp() {
        let vars = [("dx", 1.3), ("dy", -0.7), ("th", 0.4)];
        check(
            "fcc 2.0",
            &["r block 1 5 2 6 0 4 move v_dx v_dy NULL"],
            "r",
            &vars,
        );
        check(
            "fcc 2.0",
            &["r block 1 6 2 6 1 4 rotate v_th 5 5 5 1 1 1"],
            "r",
            &vars,
        );
        check(
            "fcc 2.0",
            &["r cylinder z 10 10 4 2 18 units box move NULL v_dy v_dx rotate v_th 8 9 10 0 1 0.5"],
            "r",
            &vars,
        );
        // A moving sub-region inside a union.
        let lines = [
            "a sphere 4 4 4 2.5 move v_dx NULL NULL",
            "b block 6 9 6 9 6 9",
            "u union 2 a b",
        ];
        check("fcc 2.0", &lines, "u", &vars);
    }

    #[test]
    fn open_region_matches_everything_like_lammps_2021() {
        // LAMMPS 2021 Region::match returns 1 for open regions: create_atoms fills the whole
        // cell range its region-extent loop visits (the extent plus one cell each way).
        let n = check("sc 1.0", &["r block 2 4 2 4 2 4 open 1"], "r", &[]);
        assert_eq!(n, 125);
    }

    fn one(line: &str, lat: Option<&Lattice>) -> Result<Region> {
        let dom = box_domain(0.0, 20.0);
        let m = regions(&[line], lat, &dom, &HashMap::new())?;
        Ok(m.into_values().next().unwrap())
    }

    #[test]
    fn units_lattice_versus_box() {
        let l = lattice("sc 1.0 spacing 2 3 4", "si", 3).unwrap();
        assert_eq!(l.spacings(), Vec3::new(2.0, 3.0, 4.0));
        let r = one("r block 1 2 1 2 1 2", Some(&l)).unwrap();
        match r.shape {
            Shape::Block { lo, hi } => {
                assert_eq!(lo, Vec3::new(2.0, 3.0, 4.0));
                assert_eq!(hi, Vec3::new(4.0, 6.0, 8.0));
            }
            _ => panic!(),
        }
        let r = one("r block 1 2 1 2 1 2 units box", Some(&l)).unwrap();
        assert_eq!(r.bounding_box().unwrap().0, Vec3::new(1.0, 1.0, 1.0));
        // INF and EDGE are not scaled.
        let r = one("r block INF EDGE 1 2 1 2", Some(&l)).unwrap();
        let (lo, hi) = r.bounding_box().unwrap();
        assert_eq!((lo.x, hi.x), (-BIG, 20.0));
        // Cylinder along y: centre scaled by x and z spacings, radius by x.
        let r = one("r cylinder y 1 1 1 0 1", Some(&l)).unwrap();
        let (lo, hi) = r.bounding_box().unwrap();
        assert_eq!(lo, Vec3::new(0.0, 0.0, 2.0));
        assert_eq!(hi, Vec3::new(4.0, 3.0, 6.0));
        // Rotation point is scaled; no lattice means LAMMPS's `lattice none 1.0`.
        let r = one("r sphere 1 1 1 1 rotate v_t 1 1 1 0 0 1", Some(&l)).unwrap();
        assert_eq!(r.rotation.unwrap().point, Vec3::new(2.0, 3.0, 4.0));
        let r = one("r sphere 1 2 3 1", None).unwrap();
        assert_eq!(r.bounding_box().unwrap().1, Vec3::new(2.0, 3.0, 4.0));
    }

    #[test]
    fn parse_errors_are_reported() {
        let e = |l: &str| one(l, None).unwrap_err().msg;
        assert!(e("r blob 1 2").contains("known:"));
        assert!(e("r block 0 1 0 1 0").contains("missing"));
        assert!(e("r block 2 1 0 1 0 1").contains("lower bound"));
        assert!(e("r block -INF 1 0 1 0 1").contains("INF"));
        assert!(e("r sphere 0 0 0 1 side sideways").contains("known:"));
        assert!(e("r sphere 0 0 0 1 move dx NULL NULL").contains("v_name"));
        assert!(e("r sphere 0 0 0 1 open 1").contains("no open face"));
        assert!(e("r cone z 0 0 0 0 0 1").contains("radius"));
        assert!(e("r union 1 nothere").contains("does not exist"));
        assert!(e("r sphere 0 0 0 1 bogus").contains("known:"));
        let dom_none = |l: &str| {
            let c = cmd(&format!("region {l}"));
            let mut a = c.args();
            Region::parse(&mut a, None, None, &|_| None)
                .unwrap_err()
                .msg
        };
        assert!(dom_none("r block INF 1 0 1 0 1").contains("box does not exist"));
    }

    fn contacts(r: &Region, x: Vec3, cut: f64) -> Vec<SurfaceContact> {
        let mut v = Vec::new();
        r.surface(x, cut, &mut v);
        v
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + b.abs())
    }

    #[test]
    fn sphere_and_block_surfaces() {
        let s = one("r sphere 0 0 0 5 units box", None).unwrap();
        let c = contacts(&s, Vec3::new(3.0, 0.0, 4.0 * 0.9), 2.0);
        assert_eq!(c.len(), 1);
        let r = (9.0f64 + 3.24 * 4.0).sqrt();
        assert!(close(c[0].r, 5.0 - r) && c[0].radii == [-5.0, -5.0]);
        assert!(close(c[0].delta.norm(), 5.0 - r));
        let so = one("r sphere 0 0 0 5 units box side out", None).unwrap();
        let c = contacts(&so, Vec3::new(0.0, 6.0, 0.0), 2.0);
        assert!(close(c[0].r, 1.0) && close(c[0].delta.y, 1.0) && c[0].delta.x == 0.0);
        assert_eq!(c[0].radii, [5.0, 5.0]);
        assert!(contacts(&so, Vec3::new(0.0, 8.0, 0.0), 2.0).is_empty());

        // Block interior near a corner: three faces at once.
        let b = one("r block 0 10 0 10 0 10 units box", None).unwrap();
        let c = contacts(&b, Vec3::new(0.5, 9.7, 0.9), 1.0);
        assert_eq!(c.len(), 3);
        // Block exterior beyond an edge: nearest point is on the edge.
        let bo = one("r block 0 10 0 10 0 10 units box side out", None).unwrap();
        let c = contacts(&bo, Vec3::new(11.0, 5.0, -1.0), 2.0);
        assert_eq!(c.len(), 1);
        assert!(close(c[0].r, 2f64.sqrt()) && c[0].on_edge);
        let c = contacts(&bo, Vec3::new(5.0, 5.0, 11.5), 2.0);
        assert!(close(c[0].r, 1.5) && !c[0].on_edge && c[0].iwall == 5);
        // Open top face: the nearest closed surface is then a side face's top edge.
        let bopen = one("r block 0 10 0 10 0 10 units box side out open 6", None).unwrap();
        let c = contacts(&bopen, Vec3::new(5.0, 9.0, 11.0), 3.0);
        assert!(c
            .iter()
            .any(|c| close(c.r, 1.0f64.hypot(1.0)) && c.iwall == 3));
    }

    #[test]
    fn cylinder_and_cone_surfaces() {
        let cy = one("r cylinder z 0 0 2 0 10 units box side out", None).unwrap();
        let c = contacts(&cy, Vec3::new(3.0, 0.0, 5.0), 2.0);
        assert!(close(c[0].r, 1.0) && c[0].radii == [2.0, 0.0] && c[0].iwall == 2);
        let c = contacts(&cy, Vec3::new(0.5, 0.0, 11.0), 2.0);
        assert!(close(c[0].r, 1.0) && c[0].radii == [0.0, 0.0] && !c[0].on_edge);
        let ci = one("r cylinder z 0 0 2 0 10 units box", None).unwrap();
        let c = contacts(&ci, Vec3::new(1.5, 0.0, 0.2), 1.0);
        assert_eq!(c.len(), 2);
        assert!(c.iter().any(|c| c.radii == [-2.0, 0.0] && close(c.r, 0.5)));

        // Sharp cone, apex down at z = 0, radius 3 at z = 4: half-angle beta with
        // tan(beta) = 3/4, so cos(beta) = 0.8. Outside point at radius 3 and height 1.
        let cone = one("r cone z 0 0 0 3 0 4 units box side out", None).unwrap();
        let x = Vec3::new(3.0, 0.0, 1.0);
        let c = contacts(&cone, x, 5.0);
        assert_eq!(c.len(), 1);
        // Distance from (rho, z) = (3, 1) to the line rho = 0.75 z: |3 - 0.75| * 0.8.
        assert!(close(c[0].r, 2.25 * 0.8), "{}", c[0].r);
        let xs = x - c[0].delta;
        let rho_s = xs.x.hypot(xs.y);
        assert!(close(rho_s, 0.75 * xs.z));
        // Circumferential radius of curvature rho/cos(beta), convex; LAMMPS would say -2 rho.
        assert!(close(c[0].radii[0], rho_s / 0.8) && c[0].radii[1] == 0.0);
        // Right below the apex: nearest point is the apex itself, an edge.
        let c = contacts(&cone, Vec3::new(0.0, 0.0, -1.0), 2.0);
        assert!(close(c[0].r, 1.0) && c[0].on_edge);
        // Inside the cone near the mantle: concave radius.
        let ci = one("r cone z 0 0 0 3 0 4 units box", None).unwrap();
        let c = contacts(&ci, Vec3::new(2.0, 0.0, 3.0), 1.0);
        let m = c.iter().find(|c| c.iwall == 2).unwrap();
        assert!(close(m.r, (2.25 - 2.0) * 0.8) && m.radii[0] < 0.0);
    }

    #[test]
    fn union_of_open_members_keeps_their_walls() {
        // granregion.funnel's hopper: a cone open at both ends over a cylinder plug open at
        // the top. Every point matches an open member, so the union must not let the other
        // member hide a contact: the cone's mantle, the plug's mantle and its bottom are
        // walls; re-made with `open 1`, the plug has no bottom.
        let dom = box_domain(0.0, 60.0);
        let hopper = |plug: &str| {
            let m = regions(
                &[
                    &format!("cyl cylinder z 25 25 2 0 10 side in units box {plug}"),
                    "cone cone z 25 25 2 20 10 50 side in units box open 1 open 2",
                    "hop union 2 cone cyl",
                ],
                None,
                &dom,
                &HashMap::new(),
            )
            .unwrap();
            m["hop"].clone()
        };
        let closed = hopper("open 2");
        // In the cone, 0.2 inside its mantle at z = 30 (radius 11 there).
        let slope = 18.0f64.atan2(40.0);
        let x = Vec3::new(25.0 + 11.0 - 0.2 / slope.cos(), 25.0, 30.0);
        let c = contacts(&closed, x, 0.5);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!(close(c[0].r, 0.2) && c[0].iwall == 2 + 16);
        // In the plug near its mantle and its bottom: two contacts of the cylinder.
        let c = contacts(&closed, Vec3::new(26.7, 25.0, 0.4), 0.5);
        assert_eq!(c.len(), 2, "{c:?}");
        assert!(c.iter().any(|c| close(c.r, 0.3) && c.iwall == 2 + 32));
        assert!(c.iter().any(|c| close(c.r, 0.4) && c.iwall == 32));
        let opened = hopper("open 1 open 2");
        let c = contacts(&opened, Vec3::new(26.7, 25.0, 0.4), 0.5);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!(close(c[0].r, 0.3) && c[0].iwall == 2 + 32);
    }

    #[test]
    fn plane_and_moving_surfaces() {
        let p = one("r plane 0 0 1 0 0 1 units box", None).unwrap();
        let c = contacts(&p, Vec3::new(4.0, 5.0, 1.5), 1.0);
        assert!(close(c[0].r, 0.5) && c[0].delta == Vec3::new(0.0, 0.0, 0.5));
        let po = one("r plane 0 0 1 0 0 1 units box side out", None).unwrap();
        let c = contacts(&po, Vec3::new(4.0, 5.0, 0.25), 1.0);
        assert!(close(c[0].r, 0.75) && close(c[0].delta.z, -0.75));

        // A flat punch moved down by 2 and a block rotated 90 degrees about z.
        let mut vars = HashMap::new();
        vars.insert("dz", -2.0);
        vars.insert("t", std::f64::consts::FRAC_PI_2);
        let dom = box_domain(0.0, 20.0);
        let m = regions(
            &[
                "m block 0 4 0 4 5 6 units box side out move NULL NULL v_dz",
                "q block 0 4 0 1 0 1 units box side out rotate v_t 0 0 0 0 0 1",
            ],
            None,
            &dom,
            &vars,
        )
        .unwrap();
        let c = contacts(&m["m"], Vec3::new(2.0, 2.0, 2.5), 1.0);
        assert!(close(c[0].r, 0.5) && close(c[0].delta.z, -0.5));
        assert!(m["m"].contains(Vec3::new(2.0, 2.0, 5.5)));
        assert!(!m["m"].contains(Vec3::new(2.0, 2.0, 3.5)));
        // Rotated by +90 degrees the block occupies x in [-1, 0], y in [0, 4].
        let q = &m["q"];
        assert!(!q.contains(Vec3::new(-0.5, 2.0, 0.5)));
        let c = contacts(q, Vec3::new(-1.5, 2.0, 0.5), 1.0);
        assert!(close(c[0].r, 0.5) && close(c[0].delta.x, -0.5) && c[0].delta.y.abs() < 1e-12);
    }
}

#[cfg(test)]
mod random_tests {
    use super::*;
    use crate::domain::Boundary;
    use crate::lattice::tests::{cmd, lattice, lmp_dump};
    use crate::random::{create_random_points, RandomInsertion};

    /// create_atoms random inside a region: the region's extent narrows the sampling box.
    #[test]
    fn create_atoms_random_in_region_matches_lmp() {
        for (line, n) in [
            ("s sphere 6 5 4 2.5", 40),
            ("s cylinder z 5 5 2 INF INF side out", 25),
            ("s cone y 4 5 3.5 0.5 0.5 9", 30),
        ] {
            let deck = format!(
                "units si\nlattice sc 1.5\nregion box block 0 20 0 15 0 12 units box\n\
                 create_box 1 box\nregion {line}\ncreate_atoms 1 random {n} 9137 s\nmass 1 1.0\n\
                 write_dump all custom f id x y z modify format float %.17g\n"
            );
            let lmp = lmp_dump(&deck);
            let l = lattice("sc 1.5", "si", 3).unwrap();
            let c = cmd(&format!("region {line}"));
            let mut a = c.args();
            let dom = Domain {
                lo: Vec3::ZERO,
                hi: Vec3::new(20.0, 15.0, 12.0),
                boundary: [[Boundary::Periodic; 2]; 3],
                dimension: 3,
                defined: true,
                ..Domain::default()
            };
            let r = Region::parse(&mut a, Some(&l), Some(&dom), &|_| None).unwrap();
            let inside = |x: Vec3| r.contains(x);
            let ins = RandomInsertion {
                box_lo: dom.lo,
                box_hi: dom.hi,
                dimension: 3,
                region_extent: r.bounding_box(),
                region: Some(&inside),
                overlap: None,
                maxtry: None,
                minimum_image: &|d| d,
            };
            let (ours, failed) = create_random_points(&ins, 9137, n, &[]).unwrap();
            assert_eq!((ours.len(), failed), (lmp.len(), 0));
            for (x, (_, p)) in ours.iter().zip(&lmp) {
                for d in 0..3 {
                    assert!((x[d] - p[d]).abs() <= 1e-12, "{line}: {x:?} vs {p:?}");
                }
            }
        }
    }
}
