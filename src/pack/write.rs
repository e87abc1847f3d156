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

/// Write `body` to `path` through a buffer, whole or not at all: a specimen of a million
/// spheres is ~70 MB of text, which is not held in memory.
fn stream(
    path: &str,
    body: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<()> {
    crate::output::atomic::write_stream(std::path::Path::new(path), false, body)
        .map_err(|e| crate::error::Error::new(format!("pack: cannot write '{path}': {e}")))
}

/// `id type diameter density x y z`, one atom type, ids from 1 in packing order.
fn data_to(
    w: &mut dyn std::io::Write,
    p: &Packing,
    title: &str,
    density: f64,
) -> std::io::Result<()> {
    writeln!(w, "{title}\n")?;
    writeln!(w, "{} atoms\n1 atom types\n", p.x.len())?;
    for (k, ax) in ["x", "y", "z"].iter().enumerate() {
        writeln!(w, "{} {} {ax}lo {ax}hi", p.lo[k], p.hi[k])?;
    }
    writeln!(w, "\nAtoms # sphere\n")?;
    for (i, (x, d)) in p.x.iter().zip(&p.d).enumerate() {
        writeln!(w, "{} 1 {} {} {} {} {}", i + 1, d, density, x.x, x.y, x.z)?;
    }
    Ok(())
}

/// The data file as text (for tests and small specimens).
pub fn data_text(p: &Packing, title: &str, density: f64) -> String {
    let mut v = Vec::with_capacity(64 * p.x.len() + 512);
    data_to(&mut v, p, title, density).expect("writing to memory");
    String::from_utf8(v).expect("ASCII")
}

pub fn data(path: &str, p: &Packing, title: &str, density: f64) -> Result<()> {
    stream(path, |w| data_to(w, p, title, density))
}

/// One `dump custom` frame: `id type x y z radius diameter`.
pub fn dump(path: &str, p: &Packing) -> Result<()> {
    let b: Vec<&str> = p
        .periodic
        .iter()
        .map(|&q| if q { "pp" } else { "ff" })
        .collect();
    stream(path, |w| {
        writeln!(
            w,
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {} {} {}",
            p.x.len(),
            b[0],
            b[1],
            b[2]
        )?;
        for k in 0..3 {
            writeln!(w, "{} {}", p.lo[k], p.hi[k])?;
        }
        writeln!(w, "ITEM: ATOMS id type x y z radius diameter")?;
        for (i, (x, d)) in p.x.iter().zip(&p.d).enumerate() {
            writeln!(w, "{} 1 {} {} {} {} {}", i + 1, x.x, x.y, x.z, 0.5 * d, d)?;
        }
        Ok(())
    })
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
