//! Dense close packings: fcc and hcp with nearest-neighbour distance d (solid fraction
//! pi/sqrt(18) = 0.7405). Only one size: a distribution is rejected before this is called.
//!
//! On a periodic side only whole periods fit (fcc: the cubic cell a = sqrt(2) d; hcp: d along x,
//! two rows sqrt(3) d along y, two layers 2 sqrt(2/3) d along z), starting at lo; the rest of the
//! box is a gap at the seam. On a walled side every site whose sphere lies inside the box is
//! kept, the first layer touching the low face.

use crate::math::Vec3;

/// The box a lattice fills without a seam: on periodic sides the length is cut down to whole
/// lattice periods (fcc sqrt(2) d per axis; hcp d, sqrt(3) d, 2 sqrt(2/3) d), on walled sides kept.
pub fn seamless_len(hcp: bool, len: Vec3, periodic: [bool; 3], d: f64) -> Vec3 {
    let period = if hcp {
        [d, d * 3f64.sqrt(), 2.0 * d * (2.0f64 / 3.0).sqrt()]
    } else {
        [std::f64::consts::SQRT_2 * d; 3]
    };
    let mut out = len;
    for k in 0..3 {
        if periodic[k] {
            out[k] = (len[k] / period[k] + 1e-9).floor().max(1.0) * period[k];
        }
    }
    out
}

/// fcc sites: cubic cells of side sqrt(2) d with the 4-site basis.
pub fn fcc(lo: Vec3, len: Vec3, periodic: [bool; 3], d: f64) -> Vec<Vec3> {
    let a = std::f64::consts::SQRT_2 * d;
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let cells = |k: usize| count(len[k], a, 1, periodic[k]);
    let mut out = Vec::new();
    for k in 0..cells(2) {
        for j in 0..cells(1) {
            for i in 0..cells(0) {
                for b in &basis {
                    let f = [i as f64 + b[0], j as f64 + b[1], k as f64 + b[2]];
                    push_site(&mut out, lo, len, periodic, d, a, f, [a, a, a]);
                }
            }
        }
    }
    out
}

/// hcp sites: triangular layers (ABAB) stacked along z.
pub fn hcp(lo: Vec3, len: Vec3, periodic: [bool; 3], d: f64) -> Vec<Vec3> {
    let row = d * 3f64.sqrt() / 2.0;
    let layer = d * (2.0f64 / 3.0).sqrt();
    // periods: x d, y 2 rows, z 2 layers
    let period = [d, 2.0 * row, 2.0 * layer];
    let nx = count(len.x, d, 1, periodic[0]);
    let ny = count(len.y, row, 2, periodic[1]);
    let nz = count(len.z, layer, 2, periodic[2]);
    let mut out = Vec::new();
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let mut x = i as f64 + 0.5 * (j % 2) as f64;
                let mut y = j as f64 * row;
                if k % 2 == 1 {
                    x += 0.5;
                    y += row / 3.0;
                }
                let f = [
                    x * d / period[0],
                    y / period[1],
                    k as f64 * layer / period[2],
                ];
                push_site(&mut out, lo, len, periodic, d, 0.0, f, period);
            }
        }
    }
    out
}

/// Sites (steps of `step`) along one axis: whole periods of `per` steps when periodic,
/// everything that may fit otherwise.
fn count(len: f64, step: f64, per: usize, periodic: bool) -> usize {
    if periodic {
        let whole = (len / (step * per as f64) + 1e-9).floor() as usize;
        whole * per
    } else {
        (len / step).floor() as usize + 1
    }
}

/// Keep a site given in units of the lattice period per axis if it fits the box.
#[allow(clippy::too_many_arguments)]
fn push_site(
    out: &mut Vec<Vec3>,
    lo: Vec3,
    len: Vec3,
    periodic: [bool; 3],
    d: f64,
    _a: f64,
    f: [f64; 3],
    period: [f64; 3],
) {
    let r = 0.5 * d;
    let mut p = Vec3::ZERO;
    for k in 0..3 {
        if periodic[k] {
            let whole = (len[k] / period[k] + 1e-9).floor();
            // sites of whole periods only, so the seam is no closer than d
            if whole < 1.0 {
                return;
            }
            // the loops cover exactly the whole periods; offsets may spill one period over
            let f = if f[k] >= whole - 1e-9 {
                f[k] - whole
            } else {
                f[k]
            };
            p[k] = lo[k] + f * period[k];
        } else {
            p[k] = lo[k] + r + f[k] * period[k];
            if p[k] > lo[k] + len[k] - r + 1e-9 * d {
                return;
            }
        }
    }
    out.push(p);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn min_dist(x: &[Vec3], len: Vec3, per: [bool; 3]) -> f64 {
        let mut m = f64::INFINITY;
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let mut s = x[j] - x[i];
                for k in 0..3 {
                    if per[k] {
                        s[k] -= len[k] * (s[k] / len[k]).round();
                    }
                }
                m = m.min(s.norm());
            }
        }
        m
    }

    #[test]
    fn fcc_and_hcp_fill_whole_periods_at_0_7405_touching() {
        let d = 5.0;
        let a = 2f64.sqrt() * d;
        let len = Vec3::new(4.0 * a, 4.0 * a, 4.0 * a);
        let x = fcc(Vec3::ZERO, len, [true; 3], d);
        assert_eq!(x.len(), 4 * 64);
        assert!((min_dist(&x, len, [true; 3]) - d).abs() < 1e-9);
        let phi = x.len() as f64 * std::f64::consts::PI / 6.0 * d.powi(3) / (len.x * len.y * len.z);
        assert!((phi - std::f64::consts::PI / 18f64.sqrt()).abs() < 1e-12);

        let row = d * 3f64.sqrt() / 2.0;
        let layer = d * (2.0f64 / 3.0).sqrt();
        let len = Vec3::new(6.0 * d, 6.0 * row, 6.0 * layer);
        let x = hcp(Vec3::ZERO, len, [true; 3], d);
        assert_eq!(x.len(), 6 * 6 * 6);
        assert!((min_dist(&x, len, [true; 3]) - d).abs() < 1e-9);
        let phi = x.len() as f64 * std::f64::consts::PI / 6.0 * d.powi(3) / (len.x * len.y * len.z);
        assert!((phi - std::f64::consts::PI / 18f64.sqrt()).abs() < 1e-12);
        // every hcp site has 12 neighbours at d
        let per = [true; 3];
        for i in 0..x.len() {
            let c = (0..x.len())
                .filter(|&j| {
                    let mut s = x[j] - x[i];
                    for k in 0..3 {
                        if per[k] {
                            s[k] -= len[k] * (s[k] / len[k]).round();
                        }
                    }
                    j != i && s.norm() < d * 1.001
                })
                .count();
            assert_eq!(c, 12);
        }
    }

    #[test]
    fn walled_sides_keep_spheres_inside() {
        let d = 5.0;
        let len = Vec3::new(31.0, 29.0, 23.0);
        for x in [
            fcc(Vec3::ZERO, len, [false; 3], d),
            hcp(Vec3::ZERO, len, [false; 3], d),
        ] {
            assert!(!x.is_empty());
            for p in &x {
                for k in 0..3 {
                    assert!(p[k] >= 2.5 - 1e-9 && p[k] <= len[k] - 2.5 + 1e-9);
                }
            }
            assert!((min_dist(&x, len, [false; 3]) - d).abs() < 1e-9);
        }
    }
}
