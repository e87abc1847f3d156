//! The projected contact area measured from the indenter's contacts at P_max: the area of the
//! convex hull of the contact points projected on the xy plane (the indentation runs along z).
//!
//! The contacts come from a LAMMPS `dump custom` frame (the last one of the file) with the
//! columns `f_ID[1] f_ID[6] f_ID[7]` of a `fix wall/gran/region ... contacts` (touching flag,
//! contact point x and y), as `write_dump mobile custom FILE id f_tip[1] f_tip[6] f_tip[7]`
//! writes them at the turn. The contact points are the centres of the contact patches, so the
//! hull lies inside the true contact outline: a lower bound on the area, an upper bound on H.

use crate::error::{Error, Result};
use std::path::Path;

/// Contact points (x, y) of the touching rows of the last frame of a contacts dump.
pub fn read_contacts(path: &Path) -> Result<Vec<(f64, f64)>> {
    let frames = crate::render::dump::read(path)?;
    let f = frames
        .last()
        .expect("dump::read returns at least one frame");
    let name = path.display();
    let wall = f
        .columns
        .iter()
        .find_map(|c| c.strip_prefix("f_")?.strip_suffix("[1]"))
        .ok_or_else(|| {
            Error::new(format!(
                "{name}: no column f_ID[1] (the touching flag of a wall fix with 'contacts'); columns: {}",
                f.columns.join(" ")
            ))
        })?;
    let col = |k: usize| {
        let c = format!("f_{wall}[{k}]");
        f.column(&c).ok_or_else(|| {
            Error::new(format!(
                "{name}: no column {c} (the contact point of fix {wall}); columns: {}",
                f.columns.join(" ")
            ))
        })
    };
    let (touch, x, y) = (col(1)?, col(6)?, col(7)?);
    Ok((0..touch.len())
        .filter(|&i| touch[i] != 0.0)
        .map(|i| (x[i], y[i]))
        .collect())
}

fn cross(o: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

/// Area of the convex hull of the points (Andrew's monotone chain); 0 for fewer than 3.
pub fn hull_area(points: &[(f64, f64)]) -> f64 {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return 0.0;
    }
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    let n = hull.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % n]);
            a.0 * b.1 - a.1 * b.0
        })
        .sum::<f64>()
        .abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_interior_points() {
        let mut p = vec![
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 2.0),
            (0.0, 2.0),
            (1.0, 1.0),
            (0.5, 1.5),
        ];
        p.push((1.0, 0.0)); // collinear on an edge
        assert_eq!(hull_area(&p), 4.0);
        assert_eq!(hull_area(&p[..2]), 0.0);
        // A regular hexagon of circumradius 1: 3 sqrt(3)/2.
        let hex: Vec<(f64, f64)> = (0..6)
            .map(|k| {
                let a = std::f64::consts::PI / 3.0 * k as f64;
                (a.cos(), a.sin())
            })
            .collect();
        assert!((hull_area(&hex) - 1.5 * 3f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn contacts_from_a_dump_frame() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.dump");
        let frame = |step: i64, rows: &str| {
            format!(
                "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n\
                 ITEM: ATOMS id f_tip[1] f_tip[6] f_tip[7]\n{rows}"
            )
        };
        let text = frame(1, "1 1 0 0\n2 1 1 0\n3 1 0 1\n4 0 9 9\n")
            + &frame(2, "1 1 0 0\n2 1 3 0\n3 1 0 3\n4 0 9 9\n");
        std::fs::write(&path, text).unwrap();
        let p = read_contacts(&path).unwrap();
        assert_eq!(p, vec![(0.0, 0.0), (3.0, 0.0), (0.0, 3.0)]);
        assert_eq!(hull_area(&p), 4.5);
        std::fs::write(&path, "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\nITEM: ATOMS id x y\n1 0 0\n").unwrap();
        let e = read_contacts(&path).unwrap_err().to_string();
        assert!(e.contains("no column f_ID[1]"), "{e}");
    }
}
