//! Periodic tiling: a packing generated in a fully periodic tile is copied by whole tile
//! periods to fill a box `counts` tiles wide. Every sphere of a copy sees exactly the
//! neighbours it had in the periodic tile (the tile's periodic images are its copies), so the
//! ratio, the contact numbers and g(r) up to half a period are those of the tile, and the box
//! is valid (no overlap larger than the tile's) across every seam. What tiling adds is a
//! period: the structure repeats every tile length, so the tile must be wider than the zone
//! a simulation probes (docs/pack.md states the choice for the indentation specimens).
//!
//! Copies are translations only: a rotated or reflected periodic tile does not match its
//! neighbours at the seams, so it would leave gaps and overlaps there.

use crate::math::Vec3;

/// Copies of the tile `[lo, lo + tile)` (centres `x` wrapped into it, diameters `d`) at
/// `lo + (i, j, k) * tile` for `i < counts[0]`, `j < counts[1]`, `k < counts[2]`, in that order
/// (x fastest), tile by tile.
pub fn replicate(x: &[Vec3], d: &[f64], tile: Vec3, counts: [usize; 3]) -> (Vec<Vec3>, Vec<f64>) {
    let copies = counts[0] * counts[1] * counts[2];
    let mut xs = Vec::with_capacity(x.len() * copies);
    let mut ds = Vec::with_capacity(d.len() * copies);
    for k in 0..counts[2] {
        for j in 0..counts[1] {
            for i in 0..counts[0] {
                let shift = Vec3::new(i as f64 * tile.x, j as f64 * tile.y, k as f64 * tile.z);
                xs.extend(x.iter().map(|&p| p + shift));
                ds.extend_from_slice(d);
            }
        }
    }
    (xs, ds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn copies_are_whole_period_translations_in_order() {
        let x = vec![Vec3::new(0.5, 1.0, 2.0), Vec3::new(3.5, 0.25, 0.0)];
        let d = vec![1.0, 2.0];
        let tile = Vec3::new(4.0, 2.0, 3.0);
        let (xs, ds) = replicate(&x, &d, tile, [2, 3, 1]);
        assert_eq!(xs.len(), 12);
        assert_eq!(ds, [1.0, 2.0].repeat(6));
        // copy (i=1, j=2): index (2*2 + 1) * 2
        assert_eq!(xs[10], Vec3::new(4.5, 5.0, 2.0));
        assert_eq!(xs[11], Vec3::new(7.5, 4.25, 0.0));
        for p in &xs {
            assert!(p.x < 8.0 && p.y < 6.0 && p.z < 3.0);
        }
    }
}
