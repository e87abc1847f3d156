//! Files a packing is written to: a LAMMPS data file (atom_style sphere; LIGGGHTS reads the
//! same columns as atom_style granular), a LAMMPS `dump custom` text frame for OVITO, and the
//! CSV tables of the measurements.
//!
//! Numbers are written in Rust's shortest round-trip form, so reading the data file back gives
//! the generated positions bit for bit.

use super::measure::Coordination;
use super::Packing;
use crate::error::Result;
use std::fmt::Write as _;

fn save(path: &str, text: &str) -> Result<()> {
    crate::output::atomic::write_file_or(std::path::Path::new(path), text.as_bytes(), "pack")
}

/// `id type diameter density x y z`, one atom type, ids from 1 in packing order.
pub fn data_text(p: &Packing, title: &str, density: f64) -> String {
    let mut s = String::with_capacity(64 * p.x.len() + 512);
    let _ = writeln!(s, "{title}\n");
    let _ = writeln!(s, "{} atoms\n1 atom types\n", p.x.len());
    for (k, ax) in ["x", "y", "z"].iter().enumerate() {
        let _ = writeln!(s, "{} {} {ax}lo {ax}hi", p.lo[k], p.hi[k]);
    }
    let _ = writeln!(s, "\nAtoms # sphere\n");
    for (i, (x, d)) in p.x.iter().zip(&p.d).enumerate() {
        let _ = writeln!(s, "{} 1 {} {} {} {} {}", i + 1, d, density, x.x, x.y, x.z);
    }
    s
}

pub fn data(path: &str, p: &Packing, title: &str, density: f64) -> Result<()> {
    save(path, &data_text(p, title, density))
}

/// One `dump custom` frame: `id type x y z radius diameter`.
pub fn dump(path: &str, p: &Packing) -> Result<()> {
    let mut s = String::with_capacity(64 * p.x.len() + 512);
    let b: Vec<&str> = p
        .periodic
        .iter()
        .map(|&q| if q { "pp" } else { "ff" })
        .collect();
    let _ = writeln!(
        s,
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {} {} {}",
        p.x.len(),
        b[0],
        b[1],
        b[2]
    );
    for k in 0..3 {
        let _ = writeln!(s, "{} {}", p.lo[k], p.hi[k]);
    }
    let _ = writeln!(s, "ITEM: ATOMS id type x y z radius diameter");
    for (i, (x, d)) in p.x.iter().zip(&p.d).enumerate() {
        let _ = writeln!(s, "{} 1 {} {} {} {} {}", i + 1, x.x, x.y, x.z, 0.5 * d, d);
    }
    save(path, &s)
}

/// `contacts,spheres,fraction` rows, with the tolerance in a comment line.
pub fn coordination_csv(path: &str, c: &Coordination) -> Result<()> {
    let mut s = format!(
        "# contact when centre distance < (d_i+d_j)/2 * (1 + {}); interior spheres: {}; mean {:.4}; mean without rattlers (<4) {:.4}\ncontacts,spheres,fraction\n",
        c.tol, c.spheres, c.mean, c.mean_no_rattlers
    );
    for (z, &n) in c.histogram.iter().enumerate() {
        let _ = writeln!(s, "{z},{n},{:.6}", n as f64 / c.spheres.max(1) as f64);
    }
    save(path, &s)
}

/// `r,r_over_d,g` rows.
pub fn rdf_csv(path: &str, g: &[(f64, f64)], d: f64) -> Result<()> {
    let mut s = String::from("r,r_over_d,g\n");
    for &(r, v) in g {
        let _ = writeln!(s, "{r:.6},{:.6},{v:.6}", r / d);
    }
    save(path, &s)
}
