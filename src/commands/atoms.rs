//! Commands that make and modify the box and the particles: region, lattice, create_box,
//! create_atoms, mass, set, group, velocity, displace_atoms, delete_atoms.

use crate::atoms::MAX_TYPES;
use crate::error::{Error, Result};
use crate::fix::value::ValueArg;
use crate::input::words::{unknown, Args, Command, Word};
use crate::lattice::Lattice;
use crate::math::Vec3;
use crate::pair::type_bounds;
use crate::region::Region;
use crate::sim::Simulation;
use std::f64::consts::PI;

/// The lattice in force (LAMMPS starts with `lattice none 1.0`).
fn current_lattice(sim: &Simulation) -> Lattice {
    sim.state
        .lattice
        .clone()
        .unwrap_or_else(|| Lattice::none(1.0))
}

/// Scale factors for `units lattice` (the default) or `units box`.
fn unit_scale(sim: &Simulation, box_units: bool) -> Vec3 {
    if box_units {
        Vec3::new(1.0, 1.0, 1.0)
    } else {
        current_lattice(sim).spacings()
    }
}

/// Read `units box|lattice` where a command allows it.
fn units_keyword(a: &mut Args) -> Result<bool> {
    Ok(a.choice("units", &["box", "lattice"])?.text == "box")
}

pub fn region(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    // `region ID delete`
    if cmd.args.get(1).is_some_and(|w| w.as_str() == "delete") {
        let idw = a.word("region ID")?;
        a.next_word();
        a.done()?;
        let k = sim.state.region_index(idw)?;
        sim.state.regions.remove(k);
        return Ok(());
    }
    let lat = current_lattice(sim);
    let mut region = {
        let lookup = |n: &str| sim.state.regions.iter().find(|r| r.name == n).cloned();
        Region::parse(&mut a, Some(&lat), Some(&sim.state.domain), &lookup)?
    };
    if sim.state.regions.iter().any(|r| r.name == region.name) {
        return Err(cmd.args[0].err(format!("region '{}' already exists", region.name)));
    }
    sim.state.region_definitions += 1;
    region.definition = sim.state.region_definitions;
    sim.state.regions.push(region);
    Ok(())
}

pub fn lattice(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    let l = Lattice::parse(&mut a, &sim.state.units, sim.state.domain.dimension)?;
    sim.state.lattice = Some(l);
    Ok(())
}

pub fn create_box(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    if sim.state.domain.defined {
        return Err(cmd.name.err("the simulation box is already defined"));
    }
    let mut a = cmd.args();
    let nw = a.peek().cloned();
    let ntypes = a.usize("N")?;
    if ntypes == 0 {
        return Err(nw.unwrap().err("create_box needs at least one atom type"));
    }
    if ntypes > MAX_TYPES {
        return Err(nw.unwrap().err(format!(
            "create_box: {ntypes} atom types, more than the {MAX_TYPES} allowed (per type pair tables grow as N^2)"
        )));
    }
    let rw = a.word("region ID")?;
    let k = sim.state.region_index(rw)?;
    // Keywords for bonds/angles/extra per-atom data have no meaning for spheres.
    if let Some(kw) = a.next_keyword() {
        return Err(unknown(
            kw,
            "create_box keyword (csh-dem has no bonds)",
            &[],
        ));
    }
    let (lo, hi) = sim.state.regions[k].bounding_box().ok_or_else(|| {
        rw.err(format!(
            "region '{}' has no finite extent and cannot define a box",
            rw.text
        ))
    })?;
    set_box(sim, lo, hi, ntypes);
    Ok(())
}

pub fn set_box(sim: &mut Simulation, lo: Vec3, hi: Vec3, ntypes: usize) {
    sim.state.domain.lo = lo;
    sim.state.domain.hi = hi;
    sim.state.domain.min_lo = lo;
    sim.state.domain.min_hi = hi;
    sim.state.domain.defined = true;
    sim.state.atoms.ntypes = ntypes;
    sim.state.atoms.type_mass = vec![None; ntypes + 1];
    sim.screen.line(&format!(
        "Created orthogonal box = ({} {} {}) to ({} {} {})",
        lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
    ));
}

fn atom_type(sim: &Simulation, w: &Word) -> Result<usize> {
    let t: usize = w
        .text
        .parse()
        .map_err(|_| w.err(format!("expected an atom type, found '{}'", w.text)))?;
    if t < 1 || t > sim.state.atoms.ntypes {
        return Err(w.err(format!(
            "atom type {t} is outside 1..{}",
            sim.state.atoms.ntypes
        )));
    }
    Ok(t)
}

/// A new particle as LAMMPS atom_style sphere makes it: diameter 1, density 1.
fn add_particle(sim: &mut Simulation, tag: i64, t: usize, x: Vec3) {
    let r = 0.5;
    let m = if sim.state.domain.dimension == 3 {
        4.0 * PI / 3.0 * r * r * r
    } else {
        PI * r * r
    };
    sim.state.atoms.push(tag, t, x, r, m);
}

/// The most lattice sites (or random particles) one create_atoms may visit: far above any
/// specimen (the report's full one has 0.7 million), far below what exhausts memory or time.
pub const MAX_CREATE: usize = 100_000_000;

/// Refuse a lattice loop over more than [`MAX_CREATE`] sites (a lattice spacing far too small
/// for the box, or an infinite box) before it runs out of memory or time.
fn check_lattice_size(
    lat: &crate::lattice::Lattice,
    lo: Vec3,
    hi: Vec3,
    at: &crate::input::words::Word,
) -> Result<()> {
    let mut lmin = Vec3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut lmax = -lmin;
    // An infinite bound would turn into NaN in the lattice transform and slip past the count.
    let finite = lo.is_finite() && hi.is_finite();
    for corner in 0..8 {
        let c = Vec3::new(
            if corner & 1 == 0 { lo.x } else { hi.x },
            if corner & 2 == 0 { lo.y } else { hi.y },
            if corner & 4 == 0 { lo.z } else { hi.z },
        );
        let l = lat.box2lattice(c);
        for d in 0..3 {
            lmin[d] = lmin[d].min(l[d]);
            lmax[d] = lmax[d].max(l[d]);
        }
    }
    let cells: f64 = (0..3).map(|d| lmax[d] - lmin[d] + 3.0).product();
    let sites = cells * lat.basis.len() as f64;
    if !finite || sites.is_nan() || sites > MAX_CREATE as f64 {
        return Err(at.err(format!(
            "create_atoms would visit {sites:.3e} lattice sites, more than {MAX_CREATE}: \
             the lattice spacing is too small for the box (or the box is not finite)"
        )));
    }
    Ok(())
}

pub fn create_atoms(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    sim.state.require_box(&cmd.name)?;
    let mut a = cmd.args();
    let t = atom_type(sim, a.word("type")?)?;
    let style = a.choice("style", &["single", "box", "region", "random"])?;
    enum What {
        Single(Vec3),
        Box,
        Region(usize),
        Random(usize, i32, Option<usize>),
    }
    let what = match style.text.as_str() {
        "single" => What::Single(Vec3::new(a.f64("x")?, a.f64("y")?, a.f64("z")?)),
        "box" => What::Box,
        "region" => What::Region(sim.state.region_index(a.word("region ID")?)?),
        "random" => {
            let n = a.usize("N")?;
            let sw = a.word("seed")?;
            let seed: i32 = sw
                .text
                .parse()
                .ok()
                .filter(|&s: &i32| s > 0)
                .ok_or_else(|| sw.err("seed must be a positive integer"))?;
            let rw = a.word("region ID")?;
            let r = if rw.text == "NULL" {
                None
            } else {
                Some(sim.state.region_index(rw)?)
            };
            What::Random(n, seed, r)
        }
        _ => unreachable!(),
    };
    let mut box_units = false;
    let mut remap = false;
    let mut overlap = None;
    let mut maxtry = None;
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "units" => box_units = units_keyword(&mut a)?,
            "remap" => remap = a.yes_no("remap")?,
            "overlap" => overlap = Some(a.positive("overlap")?),
            "maxtry" => maxtry = Some(a.usize("maxtry")?),
            "basis" => {
                return Err(
                    kw.err("create_atoms basis is not supported yet (one atom type per command)")
                )
            }
            _ => {
                return Err(unknown(
                    kw,
                    "create_atoms keyword",
                    &["units", "remap", "overlap", "maxtry"],
                ))
            }
        }
    }
    let mut tag = sim.state.atoms.max_tag();
    let before = sim.state.atoms.len();
    let lat = current_lattice(sim);
    match what {
        What::Single(x) => {
            let s = unit_scale(sim, box_units);
            let mut x = Vec3::new(x.x * s.x, x.y * s.y, x.z * s.z);
            if remap {
                let mut img = [0; 3];
                sim.state.domain.remap(&mut x, &mut img);
            }
            if inside_for_create(sim, x) {
                tag += 1;
                add_particle(sim, tag, t, x);
            }
        }
        What::Box => {
            check_lattice_size(&lat, sim.state.domain.lo, sim.state.domain.hi, style)?;
            for (x, _) in lat.create_atoms_box(&sim.state.domain) {
                tag += 1;
                add_particle(sim, tag, t, x);
            }
        }
        What::Region(k) => {
            let region = sim.state.regions[k].clone();
            let (mut lo, mut hi) = (sim.state.domain.lo, sim.state.domain.hi);
            if let Some((rlo, rhi)) = region.bounding_box() {
                for d in 0..3 {
                    lo[d] = lo[d].max(rlo[d]);
                    hi[d] = hi[d].min(rhi[d]).max(lo[d]);
                }
            }
            check_lattice_size(&lat, lo, hi, style)?;
            let pts = lat.create_atoms_region(&sim.state.domain, region.bounding_box(), |x| {
                region.contains(x)
            });
            for (x, _) in pts {
                tag += 1;
                add_particle(sim, tag, t, x);
            }
        }
        What::Random(n, seed, r) => {
            if n > MAX_CREATE {
                return Err(style.err(format!(
                    "create_atoms random {n}: more than {MAX_CREATE} particles in one command"
                )));
            }
            let region = r.map(|k| sim.state.regions[k].clone());
            let inside = |x: Vec3| region.as_ref().is_none_or(|r| r.contains(x));
            let domain = sim.state.domain.clone();
            let min_image = move |d: Vec3| domain.minimum_image(d);
            let ins = crate::random::RandomInsertion {
                box_lo: sim.state.domain.lo,
                box_hi: sim.state.domain.hi,
                dimension: sim.state.domain.dimension,
                region_extent: region.as_ref().and_then(|r| r.bounding_box()),
                region: if region.is_some() {
                    Some(&inside)
                } else {
                    None
                },
                overlap,
                maxtry,
                minimum_image: &min_image,
            };
            let (pts, _) =
                crate::random::create_random_points(&ins, seed, n, &sim.state.atoms.x)
                    .map_err(|_| style.err("create_atoms random could not place all particles"))?;
            for x in pts {
                tag += 1;
                add_particle(sim, tag, t, x);
            }
        }
    }
    sim.list.valid = false;
    sim.screen
        .line(&format!("Created {} atoms", sim.state.atoms.len() - before));
    Ok(())
}

/// LAMMPS creates a single atom only inside the box (periodic upper faces excluded).
fn inside_for_create(sim: &Simulation, x: Vec3) -> bool {
    let d = &sim.state.domain;
    (0..3).all(|k| {
        if d.periodic(k) {
            x[k] >= d.lo[k] && x[k] < d.hi[k]
        } else {
            x[k] >= d.lo[k] && x[k] <= d.hi[k]
        }
    })
}

pub fn mass(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    sim.state.require_box(&cmd.name)?;
    let mut a = cmd.args();
    let (lo, hi) = type_bounds(a.word("I")?, sim.state.atoms.ntypes)?;
    let m = a.positive("mass")?;
    a.done()?;
    // atom_style sphere keeps a mass per particle; the per-type mass is kept for reference.
    for t in lo..=hi {
        sim.state.atoms.type_mass[t] = Some(m);
    }
    Ok(())
}

/// Which particles a `set`, `velocity`-like selector picks.
fn select(sim: &Simulation, style: &Word, a: &mut Args) -> Result<Vec<usize>> {
    let n = sim.state.atoms.len();
    Ok(match style.text.as_str() {
        "atom" => {
            let w = a.word("atom ID range")?;
            let (lo, hi) = id_bounds(w, sim.state.atoms.max_tag())?;
            (0..n)
                .filter(|&i| sim.state.atoms.tag[i] >= lo && sim.state.atoms.tag[i] <= hi)
                .collect()
        }
        "type" => {
            let (lo, hi) = type_bounds(a.word("type range")?, sim.state.atoms.ntypes)?;
            (0..n)
                .filter(|&i| sim.state.atoms.type_[i] >= lo && sim.state.atoms.type_[i] <= hi)
                .collect()
        }
        "group" => {
            let b = sim.state.group_bit(a.word("group ID")?)?;
            (0..n)
                .filter(|&i| sim.state.atoms.mask[i] & b != 0)
                .collect()
        }
        "region" => {
            let k = sim.state.region_index(a.word("region ID")?)?;
            (0..n)
                .filter(|&i| sim.state.regions[k].contains(sim.state.atoms.x[i]))
                .collect()
        }
        _ => {
            return Err(unknown(
                style,
                "set style",
                &["atom", "type", "group", "region"],
            ))
        }
    })
}

/// Atom ID ranges as LAMMPS bounds: `*`, `n`, `n*`, `*n`, `m*n`.
fn id_bounds(w: &Word, max: i64) -> Result<(i64, i64)> {
    let t = w.text.as_str();
    let p = |s: &str| {
        s.parse::<i64>()
            .map_err(|_| w.err(format!("expected an atom ID or range, found '{t}'")))
    };
    Ok(if t == "*" {
        (1, max)
    } else if let Some(r) = t.strip_prefix('*') {
        (1, p(r)?)
    } else if let Some(r) = t.strip_suffix('*') {
        (p(r)?, max)
    } else if let Some((x, y)) = t.split_once('*') {
        (p(x)?, p(y)?)
    } else {
        let v = p(t)?;
        (v, v)
    })
}

pub fn set(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    sim.state.require_box(&cmd.name)?;
    let mut a = cmd.args();
    let style = a.word("style")?;
    let sel = select(sim, style, &mut a)?;
    if a.is_empty() {
        return Err(a.missing("keyword"));
    }
    const KEYS: &[&str] = &[
        "type", "x", "y", "z", "vx", "vy", "vz", "mass", "diameter", "density", "omega", "image",
    ];
    while let Some(kw) = a.next_keyword() {
        let count;
        match kw.text.as_str() {
            "type" => {
                let t = atom_type(sim, a.word("type")?)?;
                for &i in &sel {
                    sim.state.atoms.type_[i] = t;
                }
                count = sel.len();
            }
            "x" | "y" | "z" | "vx" | "vy" | "vz" | "mass" | "diameter" | "density" => {
                let v = ValueArg::parse(a.word("value")?, &kw.text, false)?.eval(&sim.view())?;
                for &i in &sel {
                    let val = v.get(i).unwrap();
                    let at = &mut sim.state.atoms;
                    match kw.text.as_str() {
                        "x" => at.x[i].x = val,
                        "y" => at.x[i].y = val,
                        "z" => at.x[i].z = val,
                        "vx" => at.v[i].x = val,
                        "vy" => at.v[i].y = val,
                        "vz" => at.v[i].z = val,
                        "mass" => {
                            if val <= 0.0 {
                                return Err(kw.err(format!("mass must be positive, got {val}")));
                            }
                            at.rmass[i] = val
                        }
                        "diameter" => {
                            if val < 0.0 {
                                return Err(
                                    kw.err(format!("diameter must not be negative, got {val}"))
                                );
                            }
                            at.radius[i] = 0.5 * val
                        }
                        "density" => {
                            if val <= 0.0 {
                                return Err(kw.err(format!("density must be positive, got {val}")));
                            }
                            // As LAMMPS: the mass follows the current radius.
                            let r = at.radius[i];
                            if r > 0.0 {
                                at.rmass[i] = if sim.state.domain.dimension == 3 {
                                    4.0 * PI / 3.0 * r * r * r * val
                                } else {
                                    PI * r * r * val
                                };
                            } else {
                                at.rmass[i] = val;
                            }
                        }
                        _ => unreachable!(),
                    }
                }
                count = sel.len();
            }
            "omega" => {
                let vals = [
                    ValueArg::parse(a.word("wx")?, "wx", false)?.eval(&sim.view())?,
                    ValueArg::parse(a.word("wy")?, "wy", false)?.eval(&sim.view())?,
                    ValueArg::parse(a.word("wz")?, "wz", false)?.eval(&sim.view())?,
                ];
                for &i in &sel {
                    sim.state.atoms.omega[i] = Vec3::new(
                        vals[0].get(i).unwrap(),
                        vals[1].get(i).unwrap(),
                        vals[2].get(i).unwrap(),
                    );
                }
                count = sel.len();
            }
            "image" => {
                let mut img = [None; 3];
                for (d, slot) in img.iter_mut().enumerate() {
                    let w = a.word(["nx", "ny", "nz"][d])?;
                    if w.text != "NULL" {
                        *slot = Some(
                            w.text
                                .parse::<i32>()
                                .map_err(|_| w.err("expected an integer or NULL"))?,
                        );
                    }
                }
                for &i in &sel {
                    for d in 0..3 {
                        if let Some(v) = img[d] {
                            sim.state.atoms.image[i][d] = v;
                        }
                    }
                }
                count = sel.len();
            }
            _ => return Err(unknown(kw, "set keyword", KEYS)),
        }
        sim.screen
            .line(&format!("  {count} settings made for {}", kw.text));
    }
    // The next run's setup rebuilds the list; indices are unchanged, so contact histories
    // are kept by particle IDs (lmp keeps them across `set`).
    Ok(())
}

pub fn group(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    let mut a = cmd.args();
    let idw = a.word("group ID")?;
    let style = a.word("style")?;
    let n = sim.state.atoms.len();
    if style.text == "delete" {
        if idw.text == "all" {
            return Err(idw.err("group 'all' cannot be deleted"));
        }
        let bit = sim
            .state
            .groups
            .delete(&idw.text)
            .ok_or_else(|| idw.err(format!("unknown group '{}'", idw.text)))?;
        for m in sim.state.atoms.mask.iter_mut() {
            *m &= !bit;
        }
        return a.done();
    }
    if idw.text == "all" {
        return Err(idw.err("group 'all' cannot be changed"));
    }
    if style.text == "dynamic" || style.text == "static" {
        return group_dynamic(sim, idw, style, &mut a);
    }
    let mut members = vec![false; n];
    match style.text.as_str() {
        "clear" | "empty" => {}
        "region" => {
            let k = sim.state.region_index(a.word("region ID")?)?;
            for i in 0..n {
                members[i] = sim.state.regions[k].contains(sim.state.atoms.x[i]);
            }
        }
        "type" | "id" => {
            let is_type = style.text == "type";
            let value = |i: usize| {
                if is_type {
                    sim.state.atoms.type_[i] as i64
                } else {
                    sim.state.atoms.tag[i]
                }
            };
            let first = a.word("values")?;
            let ops = ["<", "<=", ">", ">=", "==", "!=", "<>"];
            if ops.contains(&first.text.as_str()) {
                let v1 = a.i64("value")?;
                let v2 = if first.text == "<>" {
                    a.i64("value 2")?
                } else {
                    0
                };
                for i in 0..n {
                    let x = value(i);
                    members[i] = match first.text.as_str() {
                        "<" => x < v1,
                        "<=" => x <= v1,
                        ">" => x > v1,
                        ">=" => x >= v1,
                        "==" => x == v1,
                        "!=" => x != v1,
                        _ => x >= v1 && x <= v2,
                    };
                }
            } else {
                let mut words = vec![first];
                words.extend(a.rest());
                for w in words {
                    // `a:b` or `a:b:stride`
                    let parts: Vec<&str> = w.text.split(':').collect();
                    let p = |s: &str| {
                        s.parse::<i64>().map_err(|_| {
                            w.err(format!(
                                "expected an integer or a:b[:c] range, found '{}'",
                                w.text
                            ))
                        })
                    };
                    let (lo, hi, stride) = match parts.as_slice() {
                        [x] => (p(x)?, p(x)?, 1),
                        [x, y] => (p(x)?, p(y)?, 1),
                        [x, y, z] => (p(x)?, p(y)?, p(z)?.max(1)),
                        _ => return Err(w.err("bad range")),
                    };
                    for i in 0..n {
                        let x = value(i);
                        if x >= lo && x <= hi && (x - lo) % stride == 0 {
                            members[i] = true;
                        }
                    }
                }
            }
        }
        "subtract" | "union" | "intersect" => {
            let names = a.rest();
            if names.is_empty() {
                return Err(a.missing("group ID"));
            }
            let bits: Vec<u32> = names
                .iter()
                .map(|w| sim.state.group_bit(w))
                .collect::<Result<_>>()?;
            for i in 0..n {
                let m = sim.state.atoms.mask[i];
                members[i] = match style.text.as_str() {
                    "union" => bits.iter().any(|b| m & b != 0),
                    "intersect" => bits.iter().all(|b| m & b != 0),
                    _ => m & bits[0] != 0 && bits[1..].iter().all(|b| m & b == 0),
                };
            }
        }
        "variable" => {
            let w = a.word("variable name")?;
            let v = sim
                .view()
                .per_atom_reference(&Word::new(format!("v_{}", w.text), w.span.clone()))?;
            for i in 0..n {
                members[i] = v[i] != 0.0;
            }
        }
        _ => {
            return Err(unknown(
                style,
                "group style",
                &[
                    "region",
                    "type",
                    "id",
                    "subtract",
                    "union",
                    "intersect",
                    "variable",
                    "delete",
                    "clear",
                    "dynamic",
                    "static",
                    "empty",
                ],
            ))
        }
    }
    a.done()?;
    let bit = sim
        .state
        .groups
        .find_or_create(&idw.text)
        .map_err(|e| e.or_at(&idw.span))?;
    let mut count = 0;
    for i in 0..n {
        if style.text == "clear" {
            sim.state.atoms.mask[i] &= !bit;
        } else if members[i] {
            sim.state.atoms.mask[i] |= bit;
        }
        if sim.state.atoms.mask[i] & bit != 0 {
            count += 1;
        }
    }
    sim.screen
        .line(&format!("{count} atoms in group {}", idw.text));
    Ok(())
}

/// `group ID dynamic parent [region R] [var V] [every N]` and `group ID static`.
fn group_dynamic(sim: &mut Simulation, idw: &Word, style: &Word, a: &mut Args) -> Result<()> {
    use crate::fix::group_dynamic::{fix_id, DynamicGroup};
    let fid = fix_id(&idw.text);
    if style.text == "static" {
        a.done()?;
        let k = sim
            .fix_index(&fid)
            .ok_or_else(|| idw.err(format!("group '{}' is not dynamic", idw.text)))?;
        sim.fixes.remove(k);
        return Ok(());
    }
    let parent = sim.state.group_bit(a.word("parent group ID")?)?;
    let (mut region, mut variable, mut every) = (None, None, 1);
    while let Some(kw) = a.next_keyword() {
        match kw.as_str() {
            "region" => {
                let rw = a.word("region ID")?;
                sim.state.region_index(rw)?;
                region = Some(rw.text.clone());
            }
            "var" => {
                let vw = a.word("variable name")?;
                if !sim.view().is_atom_variable(&vw.text) {
                    return Err(vw.err(format!("'{}' is not an atom-style variable", vw.text)));
                }
                variable = Some(vw.text.clone());
            }
            "every" => {
                let ew = a.peek().cloned();
                every = a.i64("N")?;
                if every <= 0 {
                    return Err(ew.unwrap().err("group dynamic every N must be > 0"));
                }
            }
            "property" => {
                return Err(
                    kw.err("group dynamic property: csh-dem has no custom per-atom properties")
                )
            }
            _ => {
                return Err(unknown(
                    kw,
                    "group dynamic keyword",
                    &["region", "var", "every"],
                ))
            }
        }
    }
    let bit = sim
        .state
        .groups
        .find_or_create(&idw.text)
        .map_err(|e| e.or_at(&idw.span))?;
    if bit == parent {
        return Err(idw.err("a dynamic group cannot be its own parent"));
    }
    let f = Box::new(DynamicGroup::new(
        &idw.text, bit, parent, region, variable, every,
    ));
    match sim.fix_index(&fid) {
        Some(k) => sim.fixes[k] = f,
        None => sim.fixes.push(f),
    }
    Ok(())
}

pub fn velocity(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    sim.state.require_box(&cmd.name)?;
    let mut a = cmd.args();
    let bit = sim.state.group_bit(a.word("group ID")?)?;
    let style = a.choice("style", &["create", "set", "scale", "ramp", "zero"])?;
    #[allow(clippy::large_enum_variant)]
    enum Op {
        Create(f64, i32),
        Set([ValueArg; 3]),
        Scale(f64),
        Zero(bool),
        Ramp(usize, f64, f64, usize, f64, f64),
    }
    let op = match style.text.as_str() {
        "create" => {
            let t = a.non_negative("temp")?;
            let sw = a.word("seed")?;
            let seed = sw
                .text
                .parse::<i32>()
                .ok()
                .filter(|&s| s > 0)
                .ok_or_else(|| sw.err("seed must be a positive integer"))?;
            Op::Create(t, seed)
        }
        "set" => Op::Set(crate::fix::value::parse_xyz(&mut a, true)?),
        "scale" => Op::Scale(a.non_negative("temp")?),
        "zero" => Op::Zero(a.choice("linear or angular", &["linear", "angular"])?.text == "linear"),
        _ => {
            let vw = a.peek().cloned();
            let vdim = match a.choice("vdim", &["vx", "vy", "vz"])?.text.as_str() {
                "vx" => 0,
                "vy" => 1,
                _ => 2,
            };
            if vdim == 2 && sim.state.domain.dimension == 2 {
                return Err(vw.unwrap().err("velocity ramp in z for a 2d simulation"));
            }
            let (vlo, vhi) = (a.f64("vlo")?, a.f64("vhi")?);
            let cdim = dim_word(&mut a, "dim")?;
            let (clo, chi) = (a.f64("clo")?, a.f64("chi")?);
            Op::Ramp(vdim, vlo, vhi, cdim, clo, chi)
        }
    };
    let mut box_units = false;
    let mut sum = false;
    let mut mom = true;
    let mut dist_gauss = false;
    let mut loop_mode = "all".to_string();
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "units" => box_units = units_keyword(&mut a)?,
            "sum" => sum = a.yes_no("sum")?,
            "mom" => mom = a.yes_no("mom")?,
            "rot" => {
                if a.yes_no("rot")? {
                    return Err(kw.err("velocity rot yes is not supported yet"));
                }
            }
            "dist" => dist_gauss = a.choice("dist", &["uniform", "gaussian"])?.text == "gaussian",
            "loop" => loop_mode = a.choice("loop", &["all", "local", "geom"])?.text.clone(),
            "temp" | "bias" => {
                return Err(kw.err(format!("velocity {} is not supported yet", kw.text)))
            }
            _ => {
                return Err(unknown(
                    kw,
                    "velocity keyword",
                    &["units", "sum", "mom", "rot", "dist", "loop"],
                ))
            }
        }
    }
    let sel: Vec<usize> = (0..sim.state.atoms.len())
        .filter(|&i| sim.state.atoms.mask[i] & bit != 0)
        .collect();
    match op {
        Op::Set(vals) => {
            // LAMMPS scales constants by the lattice, never variable values.
            let mut s = unit_scale(sim, box_units);
            for d in 0..3 {
                if vals[d].is_variable() {
                    s[d] = 1.0;
                }
            }
            let ev = crate::fix::value::eval_xyz(&vals, &sim.view())?;
            for &i in &sel {
                for d in 0..3 {
                    if let Some(v) = ev[d].get(i) {
                        let v = v * s[d];
                        if sum {
                            sim.state.atoms.v[i][d] += v;
                        } else {
                            sim.state.atoms.v[i][d] = v;
                        }
                    }
                }
            }
        }
        Op::Zero(linear) => {
            if sel.is_empty() {
                return Err(style.err("cannot zero the momentum of an empty group"));
            }
            if linear {
                zero_momentum(sim, &sel);
            } else {
                zero_rotation(sim, &sel);
            }
        }
        Op::Scale(t) => scale_to(sim, &sel, t)?,
        Op::Ramp(vdim, vlo, vhi, cdim, clo, chi) => {
            // LAMMPS scales both velocities and coordinates by the lattice (units lattice).
            let s = unit_scale(sim, box_units);
            let (vlo, vhi) = (s[vdim] * vlo, s[vdim] * vhi);
            let (clo, chi) = (s[cdim] * clo, s[cdim] * chi);
            for &i in &sel {
                let f = ramp_fraction(sim.state.atoms.x[i][cdim], clo, chi);
                let v = vlo + f * (vhi - vlo);
                if sum {
                    sim.state.atoms.v[i][vdim] += v;
                } else {
                    sim.state.atoms.v[i][vdim] = v;
                }
            }
        }
        Op::Create(t, seed) => {
            let mut rng = crate::random::RanPark::new(seed);
            let mut vnew = vec![None; sim.state.atoms.len()];
            match loop_mode.as_str() {
                // LAMMPS loop all: one generator, a triple per atom ID 1..max, kept for group
                // members.
                "all" => {
                    for tag in 1..=sim.state.atoms.max_tag() {
                        let triple = crate::random::velocity_triple(&mut rng, dist_gauss);
                        if let Some(i) = sim.state.atoms.index_of(tag) {
                            if sim.state.atoms.mask[i] & bit != 0 {
                                vnew[i] = Some(triple);
                            }
                        }
                    }
                }
                // loop geom: the generator reseeded from each particle's position.
                "geom" => {
                    for &i in &sel {
                        rng.reset_coord(seed, sim.state.atoms.x[i]);
                        vnew[i] = Some(crate::random::velocity_triple(&mut rng, dist_gauss));
                    }
                }
                _ => {
                    return Err(style.err(
                        "velocity create supports loop all and geom (loop local depends on the processor count)",
                    ))
                }
            }
            let flat = sim.state.domain.dimension == 2;
            for (i, v) in vnew.into_iter().enumerate() {
                if let Some(mut v) = v {
                    // LAMMPS divides by sqrt(mass) so every particle gets the same
                    // temperature, and draws no z velocity in 2d.
                    v *= 1.0 / sim.state.atoms.rmass[i].sqrt();
                    if flat {
                        v.z = 0.0;
                    }
                    sim.state.atoms.v[i] = v;
                }
            }
            if mom {
                zero_momentum(sim, &sel);
            }
            scale_to(sim, &sel, t)?;
        }
    }
    Ok(())
}

/// Subtract the centre-of-mass velocity of `sel` from each of its particles.
fn zero_momentum(sim: &mut Simulation, sel: &[usize]) {
    let mut p = Vec3::ZERO;
    let mut m = 0.0;
    for &i in sel {
        p += sim.state.atoms.v[i] * sim.state.atoms.rmass[i];
        m += sim.state.atoms.rmass[i];
    }
    if m > 0.0 {
        let vcm = p / m;
        for &i in sel {
            sim.state.atoms.v[i] -= vcm;
        }
    }
}

/// LAMMPS zero_rotation(): subtract omega x r, omega = I^-1 L of the group's point masses about
/// its centre of mass (unwrapped positions).
fn zero_rotation(sim: &mut Simulation, sel: &[usize]) {
    let a = &sim.state.atoms;
    let d = &sim.state.domain;
    let mut m = 0.0;
    let mut cm = [0.0; 3];
    for &i in sel {
        let u = d.unwrap(a.x[i], a.image[i]);
        let mi = a.rmass[i];
        cm[0] += u.x * mi;
        cm[1] += u.y * mi;
        cm[2] += u.z * mi;
        m += mi;
    }
    if m > 0.0 {
        cm.iter_mut().for_each(|c| *c /= m);
    }
    let mut l = [0.0; 3];
    let mut inertia = [[0.0; 3]; 3];
    for &i in sel {
        let u = d.unwrap(a.x[i], a.image[i]);
        let (dx, dy, dz) = (u.x - cm[0], u.y - cm[1], u.z - cm[2]);
        let (mi, v) = (a.rmass[i], a.v[i]);
        l[0] += mi * (dy * v.z - dz * v.y);
        l[1] += mi * (dz * v.x - dx * v.z);
        l[2] += mi * (dx * v.y - dy * v.x);
        inertia[0][0] += mi * (dy * dy + dz * dz);
        inertia[1][1] += mi * (dx * dx + dz * dz);
        inertia[2][2] += mi * (dx * dx + dy * dy);
        inertia[0][1] -= mi * dx * dy;
        inertia[1][2] -= mi * dy * dz;
        inertia[0][2] -= mi * dx * dz;
    }
    inertia[1][0] = inertia[0][1];
    inertia[2][1] = inertia[1][2];
    inertia[2][0] = inertia[0][2];
    let w = group_omega(&l, &inertia);
    for &i in sel {
        let u = d.unwrap(sim.state.atoms.x[i], sim.state.atoms.image[i]);
        let (dx, dy, dz) = (u.x - cm[0], u.y - cm[1], u.z - cm[2]);
        let v = &mut sim.state.atoms.v[i];
        v.x -= w[1] * dz - w[2] * dy;
        v.y -= w[2] * dx - w[0] * dz;
        v.z -= w[0] * dy - w[1] * dx;
    }
}

/// LAMMPS Group::omega: omega = I^-1 L. A regular inertia tensor (determinant > 1e-6) is
/// inverted by cofactors, in lmp's operation order; a (nearly) singular one, as of a collinear
/// group or a single atom, is diagonalised, and only its principal moments above 1e-6 of the
/// largest are inverted ([`principal_omega`]).
fn group_omega(l: &[f64; 3], i: &[[f64; 3]; 3]) -> [f64; 3] {
    let det =
        i[0][0] * i[1][1] * i[2][2] + i[0][1] * i[1][2] * i[2][0] + i[0][2] * i[1][0] * i[2][1]
            - i[0][0] * i[1][2] * i[2][1]
            - i[0][1] * i[1][0] * i[2][2]
            - i[2][0] * i[1][1] * i[0][2];
    if det <= 1.0e-6 {
        return principal_omega(l, i);
    }
    let mut inv = [
        [
            i[1][1] * i[2][2] - i[1][2] * i[2][1],
            -(i[0][1] * i[2][2] - i[0][2] * i[2][1]),
            i[0][1] * i[1][2] - i[0][2] * i[1][1],
        ],
        [
            -(i[1][0] * i[2][2] - i[1][2] * i[2][0]),
            i[0][0] * i[2][2] - i[0][2] * i[2][0],
            -(i[0][0] * i[1][2] - i[0][2] * i[1][0]),
        ],
        [
            i[1][0] * i[2][1] - i[1][1] * i[2][0],
            -(i[0][0] * i[2][1] - i[0][1] * i[2][0]),
            i[0][0] * i[1][1] - i[0][1] * i[1][0],
        ],
    ];
    for row in inv.iter_mut() {
        for x in row.iter_mut() {
            *x /= det;
        }
    }
    [0, 1, 2].map(|k| inv[k][0] * l[0] + inv[k][1] * l[1] + inv[k][2] * l[2])
}

/// omega from the principal axes e_k and moments I_k of a symmetric inertia tensor:
/// sum_k (L . e_k / I_k) e_k over the moments I_k >= 1e-6 max(I) (lmp's angmom_to_omega after
/// its Jacobi solve). The rotation about a vanishing moment (the axis of a collinear group) is
/// undefined and left alone. lmp's Jacobi and nalgebra's QR iteration differ in round-off only.
fn principal_omega(l: &[f64; 3], i: &[[f64; 3]; 3]) -> [f64; 3] {
    let eig = nalgebra::SymmetricEigen::new(nalgebra::Matrix3::from_fn(|r, c| i[r][c]));
    let moments = eig.eigenvalues;
    let largest = moments.max();
    let l = nalgebra::Vector3::from(*l);
    let mut w = nalgebra::Vector3::zeros();
    for (k, axis) in eig.eigenvectors.column_iter().enumerate() {
        if moments[k] >= 1.0e-6 * largest && moments[k] != 0.0 {
            w += axis * (l.dot(&axis) / moments[k]);
        }
    }
    w.into()
}

/// Rescale velocities of `sel` to temperature t (compute temp on the group).
fn scale_to(sim: &mut Simulation, sel: &[usize], t: f64) -> Result<()> {
    let dim = sim.state.domain.dimension as f64;
    let dof = dim * sel.len() as f64 - dim;
    let ke2: f64 = sel
        .iter()
        .map(|&i| sim.state.atoms.rmass[i] * sim.state.atoms.v[i].norm2())
        .sum();
    if dof <= 0.0 || ke2 <= 0.0 {
        return Err(Error::new(
            "cannot scale velocities of a group with no temperature",
        ));
    }
    // compute temp's order: the sum times mvv2e / (dof boltz).
    let t_now = ke2 * (sim.state.units.mvv2e / (dof * sim.state.units.boltz));
    let f = (t / t_now).sqrt();
    for &i in sel {
        sim.state.atoms.v[i] *= f;
    }
    Ok(())
}

/// Read `x`, `y` or `z` as a dimension index.
fn dim_word(a: &mut Args, what: &str) -> Result<usize> {
    Ok(match a.choice(what, &["x", "y", "z"])?.text.as_str() {
        "x" => 0,
        "y" => 1,
        _ => 2,
    })
}

/// LAMMPS ramp fraction of coordinate c between lo and hi, clamped to [0, 1].
/// max/min rather than clamp: like lmp's MAX/MIN a NaN (hi == lo) becomes 0, not NaN.
#[inline]
#[allow(clippy::manual_clamp)]
fn ramp_fraction(c: f64, lo: f64, hi: f64) -> f64 {
    ((c - lo) / (hi - lo)).max(0.0).min(1.0)
}

/// `displace_atoms group move|ramp|random|rotate args [units box|lattice]`, as LAMMPS:
/// move dx dy dz; ramp ddim dlo dhi dim clo chi; random dx dy dz seed (RanPark reset on each
/// particle's position, so the result does not depend on the order); rotate Px Py Pz Rx Ry Rz
/// theta (degrees, right hand, about the axis through P; positions unwrapped first). Lengths
/// are scaled by the lattice spacings unless `units box`; the rotation axis never is.
pub fn displace_atoms(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    sim.state.require_box(&cmd.name)?;
    let mut a = cmd.args();
    let bit = sim.state.group_bit(a.word("group ID")?)?;
    let style = a.choice("style", &["move", "ramp", "random", "rotate"])?;
    enum Op {
        Move([ValueArg; 3]),
        Ramp(usize, f64, f64, usize, f64, f64),
        Random(Vec3, i32),
        Rotate(Vec3, Vec3, f64),
    }
    let op = match style.text.as_str() {
        "move" => Op::Move(crate::fix::value::parse_xyz(&mut a, false)?),
        "ramp" => {
            let ddim = dim_word(&mut a, "ddim")?;
            let (dlo, dhi) = (a.f64("dlo")?, a.f64("dhi")?);
            let cdim = dim_word(&mut a, "dim")?;
            let (clo, chi) = (a.f64("clo")?, a.f64("chi")?);
            Op::Ramp(ddim, dlo, dhi, cdim, clo, chi)
        }
        "random" => {
            let d = Vec3::new(a.f64("dx")?, a.f64("dy")?, a.f64("dz")?);
            let sw = a.word("seed")?;
            let seed = sw
                .text
                .parse::<i32>()
                .ok()
                .filter(|&s| s > 0)
                .ok_or_else(|| sw.err("seed must be a positive integer"))?;
            Op::Random(d, seed)
        }
        _ => {
            let p = Vec3::new(a.f64("Px")?, a.f64("Py")?, a.f64("Pz")?);
            let rw = a.peek().cloned();
            let r = Vec3::new(a.f64("Rx")?, a.f64("Ry")?, a.f64("Rz")?);
            let theta = a.f64("theta")?;
            if r.x * r.x + r.y * r.y + r.z * r.z == 0.0 {
                return Err(rw.unwrap().err("zero-length rotation axis"));
            }
            if sim.state.domain.dimension == 2 && (r.x != 0.0 || r.y != 0.0) {
                return Err(rw.unwrap().err("a 2d rotation axis must be along z"));
            }
            Op::Rotate(p, r, theta)
        }
    };
    let mut box_units = false;
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "units" => box_units = units_keyword(&mut a)?,
            _ => return Err(unknown(kw, "displace_atoms keyword", &["units"])),
        }
    }
    let s = unit_scale(sim, box_units);
    let n = sim.state.atoms.len();
    let members: Vec<usize> = (0..n)
        .filter(|&i| sim.state.atoms.mask[i] & bit != 0)
        .collect();
    match op {
        Op::Move(d) => {
            let ev = crate::fix::value::eval_xyz(&d, &sim.view())?;
            for &i in &members {
                for k in 0..3 {
                    sim.state.atoms.x[i][k] += ev[k].get(i).unwrap() * s[k];
                }
            }
        }
        Op::Ramp(ddim, dlo, dhi, cdim, clo, chi) => {
            let (dlo, dhi) = (s[ddim] * dlo, s[ddim] * dhi);
            let (clo, chi) = (s[cdim] * clo, s[cdim] * chi);
            for &i in &members {
                let f = ramp_fraction(sim.state.atoms.x[i][cdim], clo, chi);
                sim.state.atoms.x[i][ddim] += dlo + f * (dhi - dlo);
            }
        }
        Op::Random(d, seed) => {
            let d = Vec3::new(s[0] * d.x, s[1] * d.y, s[2] * d.z);
            let mut rng = crate::random::RanPark::new(1);
            for &i in &members {
                rng.reset_coord(seed, sim.state.atoms.x[i]);
                let x = &mut sim.state.atoms.x[i];
                x.x += d.x * 2.0 * (rng.uniform() - 0.5);
                x.y += d.y * 2.0 * (rng.uniform() - 0.5);
                x.z += d.z * 2.0 * (rng.uniform() - 0.5);
            }
        }
        Op::Rotate(p, r, theta) => {
            let p = Vec3::new(s[0] * p.x, s[1] * p.y, s[2] * p.z);
            let len = (r.x * r.x + r.y * r.y + r.z * r.z).sqrt();
            let u = Vec3::new(r.x / len, r.y / len, r.z / len);
            let angle = std::f64::consts::PI / 180.0 * theta;
            let (cosine, sine) = (angle.cos(), angle.sin());
            let dim3 = sim.state.domain.dimension == 3;
            for &i in &members {
                let x = sim
                    .state
                    .domain
                    .unwrap(sim.state.atoms.x[i], sim.state.atoms.image[i]);
                sim.state.atoms.image[i] = [0; 3];
                let d = x - p;
                let ddotr = d.x * u.x + d.y * u.y + d.z * u.z;
                let c = Vec3::new(ddotr * u.x, ddotr * u.y, ddotr * u.z);
                let av = Vec3::new(d.x - c.x, d.y - c.y, d.z - c.z);
                let b = Vec3::new(
                    u.y * av.z - u.z * av.y,
                    u.z * av.x - u.x * av.z,
                    u.x * av.y - u.y * av.x,
                );
                let disp = Vec3::new(
                    av.x * cosine + b.x * sine,
                    av.y * cosine + b.y * sine,
                    av.z * cosine + b.z * sine,
                );
                let mut nx = Vec3::new(p.x + c.x + disp.x, p.y + c.y + disp.y, x.z);
                if dim3 {
                    nx.z = p.z + c.z + disp.z;
                }
                sim.state.atoms.x[i] = nx;
            }
        }
    }
    for i in 0..n {
        let mut x = sim.state.atoms.x[i];
        let mut img = sim.state.atoms.image[i];
        sim.state.domain.remap(&mut x, &mut img);
        sim.state.atoms.x[i] = x;
        sim.state.atoms.image[i] = img;
    }
    // No invalidation: particle indices are unchanged and every run's setup rebuilds the
    // list, carrying contact histories over by IDs as lmp does.
    Ok(())
}

pub fn delete_atoms(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    sim.state.require_box(&cmd.name)?;
    let mut a = cmd.args();
    let style = a.choice("style", &["group", "region", "overlap"])?;
    let n = sim.state.atoms.len();
    let mut kill = vec![false; n];
    match style.text.as_str() {
        "group" => {
            let b = sim.state.group_bit(a.word("group ID")?)?;
            for i in 0..n {
                kill[i] = sim.state.atoms.mask[i] & b != 0;
            }
        }
        "region" => {
            let k = sim.state.region_index(a.word("region ID")?)?;
            for i in 0..n {
                kill[i] = sim.state.regions[k].contains(sim.state.atoms.x[i]);
            }
        }
        _ => {
            let cut = a.positive("cutoff")?;
            let b1 = sim.state.group_bit(a.word("group1")?)?;
            let b2 = sim.state.group_bit(a.word("group2")?)?;
            // Of each overlapping pair, delete the one with the higher ID (as LAMMPS does).
            for i in 0..n {
                if sim.state.atoms.mask[i] & b1 == 0 {
                    continue;
                }
                for j in 0..n {
                    if i == j || kill[j] || sim.state.atoms.mask[j] & b2 == 0 {
                        continue;
                    }
                    let d = sim
                        .state
                        .domain
                        .minimum_image(sim.state.atoms.x[i] - sim.state.atoms.x[j]);
                    if d.norm() < cut && sim.state.atoms.tag[i] > sim.state.atoms.tag[j] {
                        kill[i] = true;
                        break;
                    }
                }
            }
        }
    }
    let mut compress = true;
    while let Some(kw) = a.next_keyword() {
        match kw.text.as_str() {
            "compress" => compress = a.yes_no("compress")?,
            _ => return Err(unknown(kw, "delete_atoms keyword", &["compress"])),
        }
    }
    let keep: Vec<usize> = (0..n).filter(|&i| !kill[i]).collect();
    let deleted = n - keep.len();
    sim.permute_atoms(&keep);
    if compress {
        // Renumber IDs 1..N in the order of the old IDs.
        let mut order: Vec<usize> = (0..sim.state.atoms.len()).collect();
        order.sort_by_key(|&i| sim.state.atoms.tag[i]);
        for (k, &i) in order.iter().enumerate() {
            sim.state.atoms.tag[i] = k as i64 + 1;
        }
        sim.state.atoms.rebuild_map();
    }
    sim.screen.line(&format!(
        "Deleted {deleted} atoms, new total = {}",
        sim.state.atoms.len()
    ));
    Ok(())
}
