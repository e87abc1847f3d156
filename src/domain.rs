//! The simulation box: bounds, boundary styles per face, periodic wrapping and images.
//!
//! A triclinic box (LAMMPS's restricted parallelepiped) adds the tilt factors xy, xz, yz: its
//! edge vectors are a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz) from `lo`. Its particles
//! wrap in lamda (fractional) coordinates and its periodic images are shifted by a, b and c,
//! as LAMMPS's Domain does.

use crate::math::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Boundary {
    /// `p`: periodic.
    Periodic,
    /// `f`: fixed; a particle beyond it is lost.
    Fixed,
    /// `s`: shrink-wrapped to the particles.
    Shrink,
    /// `m`: shrink-wrapped, but never smaller than the initial bound.
    ShrinkMin,
}

impl Boundary {
    pub fn from_char(c: char) -> Option<Boundary> {
        match c {
            'p' => Some(Boundary::Periodic),
            'f' => Some(Boundary::Fixed),
            's' => Some(Boundary::Shrink),
            'm' => Some(Boundary::ShrinkMin),
            _ => None,
        }
    }
    pub fn letter(self) -> char {
        match self {
            Boundary::Periodic => 'p',
            Boundary::Fixed => 'f',
            Boundary::Shrink => 's',
            Boundary::ShrinkMin => 'm',
        }
    }
}

#[derive(Clone, Debug)]
pub struct Domain {
    pub lo: Vec3,
    pub hi: Vec3,
    /// Boundary style of the lower and upper face in each dimension.
    pub boundary: [[Boundary; 2]; 3],
    pub dimension: usize,
    /// Set once `create_box` or `read_data` has defined the box.
    pub defined: bool,
    /// Lower bounds for `m` boundaries, recorded when the box is made.
    pub min_lo: Vec3,
    pub min_hi: Vec3,
    /// `change_box all triclinic` or a data file's tilt line: the box may tilt.
    pub triclinic: bool,
    /// Tilt factors (zero in an orthogonal box).
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
}

impl Default for Domain {
    fn default() -> Self {
        Domain {
            lo: Vec3::new(-0.5, -0.5, -0.5),
            hi: Vec3::new(0.5, 0.5, 0.5),
            boundary: [[Boundary::Periodic; 2]; 3],
            dimension: 3,
            defined: false,
            min_lo: Vec3::ZERO,
            min_hi: Vec3::ZERO,
            triclinic: false,
            xy: 0.0,
            xz: 0.0,
            yz: 0.0,
        }
    }
}

impl Domain {
    pub fn periodic(&self, d: usize) -> bool {
        self.boundary[d][0] == Boundary::Periodic
    }
    pub fn length(&self) -> Vec3 {
        self.hi - self.lo
    }
    pub fn volume(&self) -> f64 {
        let l = self.length();
        if self.dimension == 2 {
            l.x * l.y
        } else {
            l.x * l.y * l.z
        }
    }
    /// Wrap x back into the box in periodic dimensions, counting the crossings in `image`.
    #[inline]
    pub fn remap(&self, x: &mut Vec3, image: &mut [i32; 3]) {
        if self.triclinic {
            // As LAMMPS: wrap the fractional coordinates in the unit cube, then map back (the
            // round trip happens whether or not the particle crossed).
            if x.is_finite() {
                let mut s = self.x2lamda(*x);
                self.unit().wrap(&mut s, image);
                *x = self.lamda2x(s);
            }
            return;
        }
        self.wrap(x, image);
    }

    /// The same box in lamda coordinates: the unit cube from the origin.
    fn unit(&self) -> Domain {
        Domain {
            lo: Vec3::ZERO,
            hi: Vec3::new(1.0, 1.0, 1.0),
            triclinic: false,
            xy: 0.0,
            xz: 0.0,
            yz: 0.0,
            ..self.clone()
        }
    }

    /// Orthogonal wrap of x into [lo, hi) in the periodic dimensions.
    #[inline]
    fn wrap(&self, x: &mut Vec3, image: &mut [i32; 3]) {
        let l = self.length();
        for d in 0..3 {
            if !self.periodic(d) {
                continue;
            }
            // A particle many periods away (a huge displace_atoms) wraps by division, not in a
            // loop of 1e20 steps; the usual one-period crossing keeps LAMMPS's single
            // add/subtract, bit for bit. Image counts saturate rather than overflow.
            // A non-finite coordinate is left for the caller to report (it would never wrap).
            if !x[d].is_finite() {
                continue;
            }
            let periods = ((x[d] - self.lo[d]) / l[d]).floor();
            if periods.abs() > 2.0 {
                // Keep the fraction of a period only: subtracting periods * L could miss the
                // box for a huge x or a denormal L, and the loops below would never end.
                let frac = (x[d] - self.lo[d]) / l[d] - periods;
                x[d] = self.lo[d] + frac.clamp(0.0, 1.0) * l[d];
                image[d] = image[d].saturating_add(periods as i32);
            }
            while x[d] < self.lo[d] {
                x[d] += l[d];
                image[d] -= 1;
            }
            while x[d] >= self.hi[d] {
                x[d] -= l[d];
                image[d] += 1;
            }
            // As LAMMPS: rounding may leave x a hair below lo after the subtraction.
            x[d] = x[d].max(self.lo[d]);
        }
    }
    /// The shortest periodic image of a separation vector.
    #[inline]
    pub fn minimum_image(&self, mut dx: Vec3) -> Vec3 {
        let l = self.length();
        if self.triclinic {
            // LAMMPS's order: z (shifts y and x by the tilts), then y (shifts x), then x.
            if self.periodic(2) && dx.z.abs() > 0.5 * l.z {
                let s = if dx.z < 0.0 { 1.0 } else { -1.0 };
                dx.z += s * l.z;
                dx.y += s * self.yz;
                dx.x += s * self.xz;
            }
            if self.periodic(1) && dx.y.abs() > 0.5 * l.y {
                let s = if dx.y < 0.0 { 1.0 } else { -1.0 };
                dx.y += s * l.y;
                dx.x += s * self.xy;
            }
            if self.periodic(0) && dx.x.abs() > 0.5 * l.x {
                dx.x += if dx.x < 0.0 { l.x } else { -l.x };
            }
            return dx;
        }
        for d in 0..3 {
            if self.periodic(d) {
                let half = 0.5 * l[d];
                if dx[d] > half {
                    dx[d] -= l[d];
                } else if dx[d] < -half {
                    dx[d] += l[d];
                }
            }
        }
        dx
    }
    /// Unwrapped coordinates (`xu yu zu`).
    #[inline]
    pub fn unwrap(&self, x: Vec3, image: [i32; 3]) -> Vec3 {
        let [a, b, c] = image.map(|i| i as f64);
        if self.triclinic {
            return x + self.image_shift(a, b, c);
        }
        let l = self.length();
        Vec3::new(x.x + a * l.x, x.y + b * l.y, x.z + c * l.z)
    }
    /// The displacement of the periodic image (a, b, c) periods away: a a + b b + c c with the
    /// box's edge vectors (LAMMPS's ghost shift, summed in its order).
    #[inline]
    pub fn image_shift(&self, a: f64, b: f64, c: f64) -> Vec3 {
        let l = self.length();
        if self.triclinic {
            Vec3::new(
                a * l.x + b * self.xy + c * self.xz,
                b * l.y + c * self.yz,
                c * l.z,
            )
        } else {
            Vec3::new(a * l.x, b * l.y, c * l.z)
        }
    }
    /// True if x is inside the box (half-open in periodic dimensions).
    pub fn inside(&self, x: Vec3) -> bool {
        if self.triclinic {
            let s = self.x2lamda(x);
            return (0..self.dimension).all(|d| s[d] >= 0.0 && s[d] < 1.0);
        }
        (0..self.dimension).all(|d| x[d] >= self.lo[d] && x[d] < self.hi[d])
    }
    /// True if x has left the box through a fixed (`f`) face.
    pub fn beyond_fixed(&self, x: Vec3) -> bool {
        let (s, lo, hi) = if self.triclinic {
            (self.x2lamda(x), Vec3::ZERO, Vec3::new(1.0, 1.0, 1.0))
        } else {
            (x, self.lo, self.hi)
        };
        (0..3).any(|k| {
            (self.boundary[k][0] == Boundary::Fixed && s[k] < lo[k])
                || (self.boundary[k][1] == Boundary::Fixed && s[k] > hi[k])
        })
    }
    /// LAMMPS's h: (lx, ly, lz, yz, xz, xy).
    pub fn h(&self) -> [f64; 6] {
        let l = self.length();
        [l.x, l.y, l.z, self.yz, self.xz, self.xy]
    }
    /// LAMMPS's h_inv, the inverse of the upper-triangular h in the same order.
    pub fn h_inv(&self) -> [f64; 6] {
        let h = self.h();
        [
            1.0 / h[0],
            1.0 / h[1],
            1.0 / h[2],
            -h[3] / (h[1] * h[2]),
            (h[3] * h[5] - h[1] * h[4]) / (h[0] * h[1] * h[2]),
            -h[5] / (h[0] * h[1]),
        ]
    }
    /// Box to lamda (fractional) coordinates, as LAMMPS's x2lamda.
    #[inline]
    pub fn x2lamda(&self, x: Vec3) -> Vec3 {
        let hi = self.h_inv();
        let d = x - self.lo;
        Vec3::new(
            hi[0] * d.x + hi[5] * d.y + hi[4] * d.z,
            hi[1] * d.y + hi[3] * d.z,
            hi[2] * d.z,
        )
    }
    /// Lamda to box coordinates, as LAMMPS's lamda2x.
    #[inline]
    pub fn lamda2x(&self, s: Vec3) -> Vec3 {
        let h = self.h();
        Vec3::new(
            h[0] * s.x + h[5] * s.y + h[4] * s.z + self.lo.x,
            h[1] * s.y + h[3] * s.z + self.lo.y,
            h[2] * s.z + self.lo.z,
        )
    }
    /// The box's eight corners, in LAMMPS's box_corners order (lamda 000, 100, 010, 110, ...).
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|k| {
            let s = Vec3::new((k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64);
            if self.triclinic {
                self.lamda2x(s)
            } else {
                let l = self.length();
                Vec3::new(
                    self.lo.x + s.x * l.x,
                    self.lo.y + s.y * l.y,
                    self.lo.z + s.z * l.z,
                )
            }
        })
    }
    /// The orthogonal box around the tilted one (LAMMPS's boxlo_bound, boxhi_bound).
    pub fn bounding_box(&self) -> (Vec3, Vec3) {
        let (mut lo, mut hi) = (self.lo, self.hi);
        lo.x = lo.x.min(lo.x + self.xy);
        lo.x = lo.x.min(lo.x + self.xz);
        lo.y = lo.y.min(lo.y + self.yz);
        hi.x = hi.x.max(hi.x + self.xy);
        hi.x = hi.x.max(hi.x + self.xz);
        hi.y = hi.y.max(hi.y + self.yz);
        (lo, hi)
    }
    /// The distance between the box's opposite faces in each lamda direction (the box lengths
    /// when orthogonal): a sphere of radius r fits when r is below half of each.
    pub fn face_distances(&self) -> Vec3 {
        let hi = self.h_inv();
        Vec3::new(
            1.0 / (hi[0] * hi[0] + hi[5] * hi[5] + hi[4] * hi[4]).sqrt(),
            1.0 / (hi[1] * hi[1] + hi[3] * hi[3]).sqrt(),
            1.0 / hi[2].abs(),
        )
    }
    /// The LAMMPS boundary string for a data file or dump header, e.g. `pp pp ff`.
    pub fn boundary_string(&self) -> [String; 3] {
        let mut out: [String; 3] = Default::default();
        for (d, s) in out.iter_mut().enumerate() {
            *s = format!(
                "{}{}",
                self.boundary[d][0].letter(),
                self.boundary[d][1].letter()
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remap_wraps_one_period_exactly_and_huge_displacements_without_looping() {
        let d = Domain {
            lo: Vec3::new(-20.0, -20.0, -20.0),
            hi: Vec3::new(20.0, 20.0, 20.0),
            ..Domain::default()
        };
        // One crossing: LAMMPS's single subtraction, bit for bit.
        let (mut x, mut img) = (Vec3::new(20.3, -20.1, 0.0), [0; 3]);
        d.remap(&mut x, &mut img);
        assert_eq!((x.x, x.y, img), (20.3 - 40.0, -20.1 + 40.0, [1, -1, 0]));
        // 1e23 is 2.5e21 periods away: wrapped into the box at once, image saturated.
        let (mut x, mut img) = (Vec3::new(1e23, -1e23, 3.0), [0; 3]);
        d.remap(&mut x, &mut img);
        assert!(
            (-20.0..20.0).contains(&x.x) && (-20.0..20.0).contains(&x.y),
            "{x:?}"
        );
        assert_eq!((img[0], img[1], x.z), (i32::MAX, i32::MIN, 3.0));
        // Non-finite coordinates are left for the caller's blow-up message.
        let (mut x, mut img) = (Vec3::new(f64::INFINITY, f64::NAN, 0.0), [0; 3]);
        d.remap(&mut x, &mut img);
        assert!(x.x.is_infinite() && x.y.is_nan() && img == [0; 3]);
    }

    /// A 10 x 8 x 6 box tilted by xy 3, xz -2, yz 1.5.
    fn tilted() -> Domain {
        Domain {
            lo: Vec3::new(-1.0, 2.0, 0.5),
            hi: Vec3::new(9.0, 10.0, 6.5),
            triclinic: true,
            xy: 3.0,
            xz: -2.0,
            yz: 1.5,
            ..Domain::default()
        }
    }

    #[test]
    fn lamda_coordinates_invert_and_map_the_corners_to_the_edge_vectors() {
        let d = tilted();
        let c = d.corners();
        // corner 100 is lo + a, 010 lo + b, 001 lo + c, 111 lo + a + b + c.
        assert_eq!(c[1] - d.lo, Vec3::new(10.0, 0.0, 0.0));
        assert_eq!(c[2] - d.lo, Vec3::new(3.0, 8.0, 0.0));
        assert_eq!(c[4] - d.lo, Vec3::new(-2.0, 1.5, 6.0));
        assert_eq!(c[7] - d.lo, Vec3::new(11.0, 9.5, 6.0));
        let x = Vec3::new(4.2, 7.7, 3.1);
        let back = d.lamda2x(d.x2lamda(x));
        assert!((back - x).norm() < 1e-14, "{back:?}");
        // the bounding box LAMMPS writes in a dump header
        let (lo, hi) = d.bounding_box();
        assert_eq!((lo.x, hi.x, lo.y, hi.y), (-3.0, 12.0, 2.0, 11.5));
        // face distances: |a . (b x c)| / |b x c| and so on
        let w = d.face_distances();
        let bc = Vec3::new(8.0 * 6.0, -(3.0 * 6.0), 3.0 * 1.5 - 8.0 * -2.0);
        assert!((w.x - 480.0 / bc.norm()).abs() < 1e-12, "{w:?}");
        assert!((w.z - 6.0).abs() < 1e-15);
    }

    #[test]
    fn triclinic_wrap_moves_by_lattice_vectors_and_counts_images() {
        let d = tilted();
        // just above the top face (lamda z = 1.05) and left of the tilted x face
        let s = Vec3::new(-0.1, 0.4, 1.05);
        let mut x = d.lamda2x(s);
        let x0 = x;
        let mut img = [0; 3];
        d.remap(&mut x, &mut img);
        assert_eq!(img, [-1, 0, 1]);
        // the wrapped point is the original shifted by +a - c
        let want = x0 + d.image_shift(1.0, 0.0, -1.0);
        assert!((x - want).norm() < 1e-12, "{x:?} vs {want:?}");
        assert!(d.inside(x));
        let u = d.unwrap(x, img);
        assert!((u - x0).norm() < 1e-12);
    }

    #[test]
    fn a_pair_across_the_tilted_boundary_gets_its_nearest_image() {
        use crate::atoms::Atoms;
        use crate::neighbor::{NeighList, PairRange};
        struct Reach;
        impl PairRange for Reach {
            fn range(&self, _: usize, _: usize, ri: f64, rj: f64) -> f64 {
                ri + rj
            }
            fn max_range(&self, r: f64) -> f64 {
                2.0 * r
            }
        }
        // 2d: a 20 x 20 box sheared by xy 7. Particle 2 sits just below the top face, 1.2
        // right of and 0.6 below the top image of particle 1 (shifted by b = (7, 20)): their
        // distance through the tilted boundary is sqrt(1.8); in an orthogonal box they would
        // be 8.2 apart in x.
        let d = Domain {
            lo: Vec3::new(0.0, 0.0, -0.5),
            hi: Vec3::new(20.0, 20.0, 0.5),
            dimension: 2,
            triclinic: true,
            xy: 7.0,
            ..Domain::default()
        };
        let mut a = Atoms::default();
        let p1 = Vec3::new(5.0, 0.3, 0.0);
        let p2 = Vec3::new(13.2, 19.7, 0.0);
        a.push(1, 1, p1, 1.0, 1.0);
        a.push(2, 1, p2, 1.0, 1.0);
        let mut list = NeighList::default();
        list.build(&a, &d, &Reach, 0.1, 0).unwrap();
        assert_eq!(list.partner.len(), 1, "one pair, once");
        let xj = a.x[1] + list.shifts[list.image[0] as usize];
        let r = (a.x[0] - xj).norm();
        assert!((r - 1.8f64.sqrt()).abs() < 1e-12, "distance {r}");
        assert!((d.minimum_image(a.x[0] - a.x[1]).norm() - 1.8f64.sqrt()).abs() < 1e-12);
        // the same pair in the orthogonal box is out of range
        let flat = Domain {
            triclinic: false,
            xy: 0.0,
            ..d.clone()
        };
        list.build(&a, &flat, &Reach, 0.1, 0).unwrap();
        assert!(list.partner.is_empty());
    }
}
