//! `csh-dem pack`: generate a sphere specimen (see docs/pack.md), measure it, and write the
//! LAMMPS data file plus, beside it, the coordination and g(r) tables and optionally a dump.
//!
//! The options map one to one onto [`crate::pack::Spec`]; every check happens in
//! `Spec::validate` before any work.

use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::pack::{self, measure, sizes::Sizes, write, Method, Spec};
use std::time::Instant;

#[derive(clap::Parser, Debug)]
#[command(
    about = "Generate a sphere packing (fcc, hcp, random at a chosen ratio, sequential growth) as a LAMMPS data file",
    after_help = "Example: csh-dem pack --method random --ratio 0.64 --box 60 60 30 --boundary p p f --seed 1 --out specimen.data"
)]
pub struct Args {
    /// fcc, hcp (0.7405), random (--ratio up to ~0.64), growth (the report's 3-contact growth)
    #[arg(long, default_value = "random")]
    method: String,
    /// Box edge lengths x y z [nm]; the box is [0, x] x [0, y] x [0, z]
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true)]
    r#box: Vec<f64>,
    /// Target solid fraction in the interior (random only)
    #[arg(long, allow_negative_numbers = true)]
    ratio: Option<f64>,
    /// Diameter [nm]: the size, or the mean (uniform) / median (lognormal)
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    diameter: f64,
    /// Size distribution: mono, uniform:HALFWIDTH (relative), lognormal:SIGMA (of ln d)
    #[arg(long, default_value = "mono")]
    dist: String,
    /// Sphere density written to the data file [ag/nm^3]
    #[arg(long, default_value_t = 2.604e-3)]
    density: f64,
    /// Random seed (any 64-bit integer)
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Sides per dimension x y z: p (periodic) or f (walled; spheres wholly inside)
    #[arg(long, num_args = 3, value_names = ["BX", "BY", "BZ"], default_values = ["p", "p", "f"])]
    boundary: Vec<String>,
    /// Largest overlap the random method may leave at rest [mean diameters]
    #[arg(long, default_value_t = 1e-2)]
    overlap_tol: f64,
    /// Random only: build the box from NX x NY x NZ copies of one periodic random tile (the
    /// structure then repeats every box/N; docs/pack.md)
    #[arg(long, num_args = 3, value_names = ["NX", "NY", "NZ"], default_values_t = [1usize, 1, 1])]
    tile: Vec<usize>,
    /// Contact tolerance for the coordination number (relative to (d_i+d_j)/2)
    #[arg(long, default_value_t = 1e-2)]
    contact_tol: f64,
    /// Output data file; STEM.coord.csv and STEM.gr.csv are written beside it
    #[arg(long, default_value = "specimen.data")]
    out: String,
    /// Also write a LAMMPS dump (for OVITO) to this file
    #[arg(long)]
    dump: Option<String>,
    /// Skip the coordination and g(r) tables (the ratio is always measured)
    #[arg(long)]
    no_tables: bool,
    /// Measure an existing data file (ratio, contacts, g(r)) instead of generating; --boundary
    /// says which sides are periodic, tables go beside the file
    #[arg(long, value_name = "DATA")]
    measure: Option<String>,
    /// Progress on stderr
    #[arg(long, short)]
    verbose: bool,
}

/// Files written beside the data file: `STEM.coord.csv`, `STEM.gr.csv`.
pub fn sidecar(out: &str, what: &str) -> String {
    let stem = out.strip_suffix(".data").unwrap_or(out);
    format!("{stem}.{what}.csv")
}

fn spec_periodic(a: &Args) -> Result<[bool; 3]> {
    let mut periodic = [false; 3];
    for (k, b) in a.boundary.iter().enumerate() {
        periodic[k] = match b.as_str() {
            "p" => true,
            "f" | "w" => false,
            _ => {
                return Err(Error::new(format!(
                    "pack: --boundary '{b}': known sides are p (periodic), f (walled)"
                )))
            }
        };
    }
    Ok(periodic)
}

pub fn spec_from(a: &Args) -> Result<Spec> {
    if a.r#box.len() != 3 {
        return Err(Error::new("pack: --box needs three lengths: X Y Z"));
    }
    let periodic = spec_periodic(a)?;
    if !(a.density.is_finite() && a.density > 0.0) {
        return Err(Error::new(format!(
            "pack: --density must be positive, got {}",
            a.density
        )));
    }
    if !(a.contact_tol.is_finite() && (0.0..0.5).contains(&a.contact_tol)) {
        return Err(Error::new(format!(
            "pack: --contact-tol must be in [0, 0.5), got {}",
            a.contact_tol
        )));
    }
    if a.tile.len() != 3 {
        return Err(Error::new("pack: --tile needs three counts: NX NY NZ"));
    }
    let spec = Spec {
        method: Method::parse(&a.method)?,
        len: Vec3::new(a.r#box[0], a.r#box[1], a.r#box[2]),
        periodic,
        sizes: Sizes::parse(a.diameter, &a.dist)?,
        seed: a.seed,
        ratio: a.ratio,
        overlap_tol: a.overlap_tol,
        tile: [a.tile[0], a.tile[1], a.tile[2]],
        verbose: a.verbose,
    };
    spec.validate()?;
    Ok(spec)
}

pub fn main(argv: &[String]) -> Result<()> {
    let Some(a) = crate::tools::parse_args::<Args>("pack", argv)? else {
        return Ok(());
    };
    if let Some(file) = &a.measure {
        let periodic = spec_periodic(&a)?;
        let d = crate::output::data::read(file)?;
        let p = pack::Packing {
            lo: d.lo,
            hi: d.hi,
            periodic,
            x: d.atoms.iter().map(|r| r.x).collect(),
            d: d.atoms.iter().map(|r| r.diameter).collect(),
        };
        println!("pack: measuring {file}: {} spheres", p.x.len());
        let dm = p.d.iter().sum::<f64>() / p.d.len().max(1) as f64;
        return report(&a, &p, file, dm);
    }
    let spec = spec_from(&a)?;
    let t0 = Instant::now();
    let (p, stats) = pack::generate(&spec)?;
    let t_gen = t0.elapsed().as_secs_f64();
    let title = format!(
        "csh-dem pack --method {} --box {} {} {} --boundary {} --diameter {} --dist {} --seed {}{}",
        a.method,
        a.r#box[0],
        a.r#box[1],
        a.r#box[2],
        a.boundary.join(" "),
        a.diameter,
        a.dist,
        a.seed,
        a.ratio.map(|r| format!(" --ratio {r}")).unwrap_or_default()
    ) + &if a.tile != [1, 1, 1] {
        format!(" --tile {} {} {}", a.tile[0], a.tile[1], a.tile[2])
    } else {
        String::new()
    };
    write::data(&a.out, &p, &title, a.density)?;
    if let Some(dump) = &a.dump {
        write::dump(dump, &p)?;
    }
    println!(
        "pack: {} spheres, method {}, seed {}",
        p.x.len(),
        a.method,
        a.seed
    );
    if let Some(st) = &stats {
        println!(
            "pack: {} FIRE steps in {} compression stages, {} neighbour-list builds, largest overlap {:.2e} mean diameters",
            st.steps, st.stages, st.neighbour_builds, st.max_overlap
        );
    }
    report(&a, &p, &a.out, spec.sizes.mean())?;
    println!(
        "pack: wrote {} in {:.2} s (generation {:.2} s)",
        a.out,
        t0.elapsed().as_secs_f64(),
        t_gen
    );
    Ok(())
}

/// Print the ratios and contact numbers of `p`, and write the tables beside `file`.
fn report(a: &Args, p: &pack::Packing, file: &str, dm: f64) -> Result<()> {
    let len = p.hi - p.lo;
    let solid: f64 =
        p.d.iter()
            .map(|d| std::f64::consts::PI / 6.0 * d * d * d)
            .sum();
    println!(
        "pack: ratio over the whole box {:.4}",
        solid / (len.x * len.y * len.z)
    );
    match measure::ratio(p) {
        Some((phi, lo, hi)) => println!(
            "pack: ratio in the interior [{:.3} {:.3}] x [{:.3} {:.3}] x [{:.3} {:.3}] (walled sides shrunk by one diameter, exact sphere-box volumes): {:.4}{}",
            lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, phi,
            a.ratio.map(|r| format!(" (target {r}, off by {:+.4})", phi - r)).unwrap_or_default()
        ),
        None => println!("pack: the box is too thin for an interior ratio"),
    }
    if !a.no_tables {
        let c = measure::coordination(p, a.contact_tol);
        write::coordination_csv(&sidecar(file, "coord"), &c)?;
        println!(
            "pack: contacts (gap < {} of the contact distance) of {} interior spheres: mean {:.3}, {:.3} without the {} rattlers (< 4 contacts)",
            a.contact_tol, c.spheres, c.mean, c.mean_no_rattlers, c.rattlers
        );
        let g = measure::rdf(p, 3.0 * dm, 0.02 * dm);
        write::rdf_csv(&sidecar(file, "gr"), &g, dm)?;
    }
    Ok(())
}
