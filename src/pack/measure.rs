//! What a packing is: its solid fraction away from the walls, its contact numbers and its
//! radial distribution function.
//!
//! * Ratio: the box shrunk by one largest diameter on every walled face (periodic sides keep
//!   their full length), and the volume of every sphere's intersection with it, divided by its
//!   volume. Spheres inside or outside count whole or not at all, spheres cut by one face count
//!   their spherical cap (closed form); spheres at an edge or corner of the interior box are
//!   integrated along x of the closed-form disk-rectangle area (Gauss-Legendre, split at the
//!   kinks), exact to ~1e-9 relative.
//! * Contacts: pairs closer than (d_i + d_j)/2 (1 + tol), counted for spheres whose centre lies
//!   in the interior box (their neighbours may lie anywhere).
//! * g(r): centres at least r_max from every walled face; neighbours anywhere; normalised by
//!   the number density of centres in that region and the shell volume.

use super::grid::Grid;
use super::Packing;
use crate::math::Vec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// The interior region [lo, hi]: shrunk by `margin` on walled sides.
pub fn interior(p: &Packing, margin: f64) -> (Vec3, Vec3) {
    let (mut lo, mut hi) = (p.lo, p.hi);
    for k in 0..3 {
        if !p.periodic[k] {
            lo[k] += margin;
            hi[k] -= margin;
        }
    }
    (lo, hi)
}

/// Solid fraction of the interior box (shrunk by the largest diameter on walled sides), and
/// that box. `None` when the box is too thin to have an interior.
pub fn ratio(p: &Packing) -> Option<(f64, Vec3, Vec3)> {
    let dmax = p.d.iter().cloned().fold(0.0, f64::max);
    let (lo, hi) = interior(p, dmax);
    let ext = hi - lo;
    if ext.x <= 0.0 || ext.y <= 0.0 || ext.z <= 0.0 {
        return None;
    }
    let solid: f64 =
        p.x.par_iter()
            .zip(p.d.par_iter())
            .map(|(&c, &d)| {
                let r = 0.5 * d;
                let mut a = [f64::NEG_INFINITY; 3];
                let mut b = [f64::INFINITY; 3];
                for k in 0..3 {
                    if !p.periodic[k] {
                        a[k] = lo[k] - c[k];
                        b[k] = hi[k] - c[k];
                    }
                }
                sphere_box_volume(r, a, b)
            })
            .sum();
    Some((solid / (ext.x * ext.y * ext.z), lo, hi))
}

/// Volume of the ball of radius r at the origin inside the box [a0,b0] x [a1,b1] x [a2,b2].
pub fn sphere_box_volume(r: f64, a: [f64; 3], b: [f64; 3]) -> f64 {
    let full = 4.0 / 3.0 * PI * r * r * r;
    let mut cuts = 0;
    for k in 0..3 {
        if a[k] >= r || b[k] <= -r || a[k] >= b[k] {
            return 0.0;
        }
        cuts += (a[k] > -r) as usize + (b[k] < r) as usize;
    }
    if cuts == 0 {
        return full;
    }
    if cuts == 1 {
        // one plane at distance t from the centre: the ball minus (or only) a cap
        let t = (0..3)
            .map(|k| {
                if a[k] > -r {
                    -a[k]
                } else if b[k] < r {
                    b[k]
                } else {
                    r
                }
            })
            .fold(r, f64::min);
        let h = r - t; // height of the cut-off cap
        return full - PI * h * h * (3.0 * r - h) / 3.0;
    }
    // integrate along axis 0 the area of the disk of radius sqrt(r^2-x^2) in the rectangle
    let (x0, x1) = (a[0].max(-r), b[0].min(r));
    let mut knots = vec![x0, x1];
    for &c1 in &[a[1], b[1]] {
        for &c2 in &[a[2], b[2], 0.0] {
            // x where the disk radius reaches a face (c2 = 0) or a corner of the rectangle
            let q = r * r - c1 * c1 - c2 * c2;
            if c1.is_finite() && c2.is_finite() && q > 0.0 {
                knots.push(q.sqrt());
                knots.push(-q.sqrt());
            }
        }
    }
    for &c2 in &[a[2], b[2]] {
        let q = r * r - c2 * c2;
        if c2.is_finite() && q > 0.0 {
            knots.push(q.sqrt());
            knots.push(-q.sqrt());
        }
    }
    knots.retain(|&k| k >= x0 && k <= x1);
    knots.sort_by(|p, q| p.total_cmp(q));
    let mut v = 0.0;
    for w in knots.windows(2) {
        let (s, e) = (w[0], w[1]);
        if e <= s {
            continue;
        }
        // x = s + (e - s)(3u^2 - 2u^3): dx/du vanishes at both ends, which smooths the
        // (x - knot)^(3/2) behaviour of the area at the kinks so Gauss-Legendre converges fast
        const SUB: usize = 8;
        let h = 1.0 / SUB as f64;
        for m in 0..SUB {
            let c = (m as f64 + 0.5) * h;
            for (&t, &wt) in GL_X.iter().zip(GL_W.iter()) {
                let u = c + 0.5 * h * t;
                let x = s + (e - s) * u * u * (3.0 - 2.0 * u);
                let jac = (e - s) * 6.0 * u * (1.0 - u);
                let rho = (r * r - x * x).max(0.0).sqrt();
                v += 0.5 * h * wt * jac * disk_rect_area(rho, a[1], b[1], a[2], b[2]);
            }
        }
    }
    v
}

// 8-point Gauss-Legendre on [-1, 1]
const GL_X: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 8] = [
    0.101_228_536_290_376_26,
    0.222_381_034_453_374_47,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_47,
    0.101_228_536_290_376_26,
];

/// Area of the disk of radius rho at the origin inside [a1,b1] x [a2,b2] (inclusion-exclusion
/// of quadrant areas).
fn disk_rect_area(rho: f64, a1: f64, b1: f64, a2: f64, b2: f64) -> f64 {
    if rho <= 0.0 {
        return 0.0;
    }
    let c = |v: f64| v.clamp(-rho, rho);
    let (a1, b1, a2, b2) = (c(a1), c(b1), c(a2), c(b2));
    quadrant(rho, a1, a2) - quadrant(rho, b1, a2) - quadrant(rho, a1, b2) + quadrant(rho, b1, b2)
}

/// Area of the disk of radius rho inside {y > b, z > c}, b and c in [-rho, rho].
fn quadrant(rho: f64, b: f64, c: f64) -> f64 {
    let s = |y: f64| (rho * rho - y * y).max(0.0).sqrt();
    // G(y) = integral_0^y sqrt(rho^2 - t^2) dt
    let g = |y: f64| 0.5 * (y * s(y) + rho * rho * (y / rho).clamp(-1.0, 1.0).asin());
    let y1 = s(c);
    let l = b.max(-y1);
    let inner = if l < y1 { g(y1) - g(l) } else { 0.0 };
    if c >= 0.0 {
        if l < y1 {
            inner - c * (y1 - l)
        } else {
            0.0
        }
    } else {
        let whole = 2.0 * (g(rho) - g(b));
        if l < y1 {
            whole - (inner + c * (y1 - l))
        } else {
            whole
        }
    }
}

/// Contact numbers of the interior spheres: histogram (index = contacts) and mean.
pub struct Coordination {
    pub tol: f64,
    pub histogram: Vec<usize>,
    pub mean: f64,
    /// mean over spheres with at least 4 contacts (rattlers excluded, as in jamming studies)
    pub mean_no_rattlers: f64,
    pub rattlers: usize,
    pub spheres: usize,
}

pub fn coordination(p: &Packing, tol: f64) -> Coordination {
    let dmax = p.d.iter().cloned().fold(0.0, f64::max);
    let (lo, hi) = interior(p, dmax);
    let len = p.hi - p.lo;
    let grid = Grid::build(&p.x, p.lo, len, p.periodic, dmax * (1.0 + tol));
    let counts: Vec<Option<usize>> = (0..p.x.len())
        .into_par_iter()
        .map_init(Vec::new, |nb, i| {
            let xi = p.x[i];
            if (0..3).any(|k| xi[k] < lo[k] || xi[k] > hi[k]) {
                return None;
            }
            grid.neighbours(grid.cell_of(xi), nb);
            let mut z = 0;
            for &c in nb.iter() {
                for &j in grid.cell(c) {
                    let j = j as usize;
                    let reach = 0.5 * (p.d[i] + p.d[j]) * (1.0 + tol);
                    if j != i && grid.delta(xi, p.x[j]).norm2() < reach * reach {
                        z += 1;
                    }
                }
            }
            Some(z)
        })
        .collect();
    let mut histogram = vec![0usize; 1];
    let (mut sum, mut n, mut sum4, mut n4) = (0usize, 0usize, 0usize, 0usize);
    for z in counts.into_iter().flatten() {
        if histogram.len() <= z {
            histogram.resize(z + 1, 0);
        }
        histogram[z] += 1;
        sum += z;
        n += 1;
        if z >= 4 {
            sum4 += z;
            n4 += 1;
        }
    }
    Coordination {
        tol,
        histogram,
        mean: sum as f64 / n.max(1) as f64,
        mean_no_rattlers: sum4 as f64 / n4.max(1) as f64,
        rattlers: n - n4,
        spheres: n,
    }
}

/// g(r) on bins of width `dr` up to `rmax`: (bin centre, g).
pub fn rdf(p: &Packing, rmax: f64, dr: f64) -> Vec<(f64, f64)> {
    let len = p.hi - p.lo;
    let mut rmax = rmax;
    for k in 0..3 {
        // minimum image on periodic sides; some centres left on walled ones
        rmax = rmax.min(if p.periodic[k] { 0.5 } else { 0.4 } * len[k]);
    }
    let (lo, hi) = interior(p, rmax);
    let ext = hi - lo;
    let nbins = (rmax / dr).floor() as usize;
    if nbins == 0 || ext.x <= 0.0 || ext.y <= 0.0 || ext.z <= 0.0 {
        return Vec::new();
    }
    let grid = Grid::build(&p.x, p.lo, len, p.periodic, rmax);
    let centres: Vec<usize> = (0..p.x.len())
        .filter(|&i| (0..3).all(|k| p.x[i][k] >= lo[k] && p.x[i][k] <= hi[k]))
        .collect();
    let hist = centres
        .par_chunks(1024)
        .map(|chunk| {
            let mut h = vec![0u64; nbins];
            let mut nb = Vec::new();
            for &i in chunk {
                let xi = p.x[i];
                grid.neighbours(grid.cell_of(xi), &mut nb);
                for &c in &nb {
                    for &j in grid.cell(c) {
                        if j as usize == i {
                            continue;
                        }
                        let r = grid.delta(xi, p.x[j as usize]).norm();
                        let b = (r / dr) as usize;
                        if b < nbins {
                            h[b] += 1;
                        }
                    }
                }
            }
            h
        })
        .reduce(
            || vec![0u64; nbins],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(b) {
                    *x += y;
                }
                a
            },
        );
    let density = centres.len() as f64 / (ext.x * ext.y * ext.z);
    (0..nbins)
        .map(|b| {
            let (r0, r1) = (b as f64 * dr, (b + 1) as f64 * dr);
            let shell = 4.0 / 3.0 * PI * (r1.powi(3) - r0.powi(3));
            let g = hist[b] as f64 / (centres.len().max(1) as f64 * density * shell);
            (0.5 * (r0 + r1), g)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    const INF: f64 = f64::INFINITY;

    #[test]
    fn sphere_box_volume_matches_caps_halves_quarters_and_octants() {
        let r = 2.5;
        let v = 4.0 / 3.0 * PI * r * r * r;
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * v;
        assert!(close(sphere_box_volume(r, [-INF; 3], [INF; 3]), v));
        // cap of height h = r - t beyond a plane at t = 1
        let h = r - 1.0;
        let cap = PI * h * h * (3.0 * r - h) / 3.0;
        assert!(close(
            sphere_box_volume(r, [1.0, -INF, -INF], [INF; 3]),
            cap
        ));
        assert!(close(
            sphere_box_volume(r, [-INF; 3], [INF, INF, 1.0]),
            v - cap
        ));
        // a plane through the centre in the numeric branch (two cuts, one of them through 0)
        assert!(close(
            sphere_box_volume(r, [0.0, 0.0, -INF], [INF; 3]),
            v / 4.0
        ));
        assert!(close(
            sphere_box_volume(r, [0.0, 0.0, 0.0], [INF; 3]),
            v / 8.0
        ));
        assert!(close(
            sphere_box_volume(r, [-INF, -INF, 0.0], [0.0, INF, INF]),
            v / 4.0
        ));
        // a thin slab through the centre: pi (r^2 w - w^3/12) for |z| < w/2, checked in 2 cuts
        let w = 0.8;
        let slab = PI * (r * r * w - w * w * w / 12.0);
        assert!(close(
            sphere_box_volume(r, [-INF, -INF, -0.4], [INF, INF, 0.4]),
            slab
        ));
        // additivity: an off-centre corner split into 2 boxes sums to the whole
        let part1 = sphere_box_volume(r, [0.7, -0.3, -INF], [INF, 1.1, INF]);
        let part2 = sphere_box_volume(r, [0.7, 1.1, -INF], [INF, INF, INF]);
        let whole = sphere_box_volume(r, [0.7, -0.3, -INF], [INF; 3]);
        assert!(close(part1 + part2, whole), "{} {}", part1 + part2, whole);
        // and the complement: 8 octants at an off-centre point sum to the ball
        let (p, q, s) = (0.3, -1.2, 0.9);
        let mut sum = 0.0;
        for m in 0..8 {
            let lo = [
                if m & 1 == 0 { -INF } else { p },
                if m & 2 == 0 { -INF } else { q },
                if m & 4 == 0 { -INF } else { s },
            ];
            let hi = [
                if m & 1 == 0 { p } else { INF },
                if m & 2 == 0 { q } else { INF },
                if m & 4 == 0 { s } else { INF },
            ];
            sum += sphere_box_volume(r, lo, hi);
        }
        assert!(close(sum, v), "{sum} {v}");
    }
}
