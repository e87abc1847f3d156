//! The simulation box: bounds, boundary styles per face, periodic wrapping and images.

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
        let l = self.length();
        Vec3::new(
            x.x + image[0] as f64 * l.x,
            x.y + image[1] as f64 * l.y,
            x.z + image[2] as f64 * l.z,
        )
    }
    /// True if x is inside the box (half-open in periodic dimensions).
    pub fn inside(&self, x: Vec3) -> bool {
        (0..self.dimension).all(|d| x[d] >= self.lo[d] && x[d] < self.hi[d])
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
}
