//! `change_box group parameter args ... [units lattice|box]`: LAMMPS's operations on the box,
//! applied in the order given: bounds, tilt factors (`xy xz yz final|delta` of a box made
//! `triclinic`), `ortho`, boundaries, `set` and `remap` (in lamda coordinates when tilted).
//! `volume` is refused with a reason.

use crate::domain::{Boundary, Domain};
use crate::error::Result;
use crate::input::words::{unknown, Args, Command, Word};
use crate::math::Vec3;
use crate::sim::Simulation;

const PARAMETERS: &[&str] = &[
    "x",
    "y",
    "z",
    "xy",
    "xz",
    "yz",
    "boundary",
    "ortho",
    "triclinic",
    "remap",
    "set",
    "units",
];

/// One operation, in deck order.
enum Op<'a> {
    /// New lower and upper bound of a dimension, in deck units (scaled at apply time).
    Final(usize, f64, f64),
    Delta(usize, f64, f64),
    Scale(usize, f64),
    /// New tilt factor (0 xy, 1 xz, 2 yz), final or added, in deck units.
    Tilt(usize, bool, f64, &'a Word),
    Triclinic,
    Ortho(&'a Word),
    Boundary([[Boundary; 2]; 3], &'a Word),
    /// Map the group's particles from the saved box onto the current one.
    Remap,
    /// Save the current box as the one `remap` maps from.
    Set,
}

pub fn change_box(sim: &mut Simulation, cmd: &Command) -> Result<()> {
    sim.state.require_box(&cmd.name)?;
    let mut a = cmd.args();
    let gw = a.word("group ID")?;
    let group = sim.state.group_bit(gw)?;
    let mut ops = Vec::new();
    let mut box_units = false;
    while let Some(kw) = a.next_keyword() {
        let dim = || ["x", "y", "z"].iter().position(|&d| d == kw.as_str());
        match kw.as_str() {
            "x" | "y" | "z" => {
                let d = dim().unwrap();
                ops.push(dimension_op(&mut a, d)?);
            }
            "boundary" => ops.push(Op::Boundary(super::setup::boundary_words(&mut a)?, kw)),
            "xy" | "xz" | "yz" => {
                let t = ["xy", "xz", "yz"].iter().position(|&d| d == kw.as_str());
                let style = a.choice("tilt style", &["final", "delta"])?;
                let v = a.f64("tilt")?;
                ops.push(Op::Tilt(t.unwrap(), style.as_str() == "final", v, kw));
            }
            "triclinic" => ops.push(Op::Triclinic),
            "ortho" => ops.push(Op::Ortho(kw)),
            "remap" => ops.push(Op::Remap),
            "set" => ops.push(Op::Set),
            "units" => {
                box_units = a.choice("units", &["box", "lattice"])?.text == "box";
            }
            "volume" => {
                return Err(kw.err(
                    "change_box x|y|z volume is not supported: give the new bounds with final, delta or scale",
                ))
            }
            _ => return Err(unknown(kw, "change_box parameter", PARAMETERS)),
        }
    }
    if ops.is_empty() {
        return Err(a.missing("change_box parameter"));
    }
    let scale = if box_units {
        Vec3::new(1.0, 1.0, 1.0)
    } else {
        sim.state
            .lattice
            .as_ref()
            .map_or(Vec3::new(1.0, 1.0, 1.0), |l| l.spacings())
    };
    let mut saved = sim.state.domain.clone();
    for op in &ops {
        apply(sim, op, scale, group, &mut saved)?;
    }
    // LAMMPS re-wraps the particles into the new box at the end, unless the box only
    // switched between orthogonal and triclinic.
    if ops
        .iter()
        .all(|op| matches!(op, Op::Triclinic | Op::Ortho(_)))
    {
        return Ok(());
    }
    let d = sim.state.domain.clone();
    for (x, img) in sim
        .state
        .atoms
        .x
        .iter_mut()
        .zip(sim.state.atoms.image.iter_mut())
    {
        d.remap(x, img);
    }
    sim.state.shrink_wrap();
    sim.list.valid = false;
    Ok(())
}

fn dimension_op<'a>(a: &mut Args<'a>, d: usize) -> Result<Op<'a>> {
    let style = a.choice("x|y|z style", &["final", "delta", "scale", "volume"])?;
    Ok(match style.as_str() {
        "final" => Op::Final(d, a.f64("lo")?, a.f64("hi")?),
        "delta" => Op::Delta(d, a.f64("dlo")?, a.f64("dhi")?),
        "scale" => Op::Scale(d, a.positive("factor")?),
        _ => {
            return Err(style.err(
                "change_box x|y|z volume is not supported: give the new bounds with final, delta or scale",
            ))
        }
    })
}

fn apply(sim: &mut Simulation, op: &Op, scale: Vec3, group: u32, saved: &mut Domain) -> Result<()> {
    let dom = &mut sim.state.domain;
    match *op {
        Op::Final(d, lo, hi) => {
            dom.lo[d] = lo * scale[d];
            dom.hi[d] = hi * scale[d];
        }
        Op::Delta(d, dlo, dhi) => {
            dom.lo[d] += dlo * scale[d];
            dom.hi[d] += dhi * scale[d];
        }
        Op::Scale(d, f) => {
            let mid = 0.5 * (dom.lo[d] + dom.hi[d]);
            let half = 0.5 * f * (dom.hi[d] - dom.lo[d]);
            dom.lo[d] = mid - half;
            dom.hi[d] = mid + half;
        }
        Op::Boundary(b, w) => {
            if dom.dimension == 2 && b[2][0] != Boundary::Periodic {
                return Err(w.err("change_box boundary: a 2d simulation must stay periodic in z"));
            }
            // As LAMMPS: a dimension that stops being periodic forgets its image counts.
            for d in 0..3 {
                if b[d][0] != Boundary::Periodic {
                    for img in sim.state.atoms.image.iter_mut() {
                        img[d] = 0;
                    }
                }
            }
            dom.boundary = b;
            dom.min_lo = dom.lo;
            dom.min_hi = dom.hi;
        }
        Op::Tilt(t, fin, v, w) => {
            if !dom.triclinic {
                return Err(w.err(format!(
                    "change_box {}: the box is orthogonal (make it triclinic first)",
                    w.text
                )));
            }
            // xy and xz are x lengths, yz a y length (LAMMPS's lattice scaling).
            let v = v * scale[if t == 2 { 1 } else { 0 }];
            let tilt = match t {
                0 => &mut dom.xy,
                1 => &mut dom.xz,
                _ => &mut dom.yz,
            };
            *tilt = if fin { v } else { *tilt + v };
        }
        Op::Triclinic | Op::Ortho(_) if !sim.dumps.is_empty() => {
            return Err(crate::error::Error::new(
                "change_box ortho|triclinic: not with dumps defined (as LAMMPS: their box header would change)",
            ))
        }
        Op::Triclinic => dom.triclinic = true,
        Op::Ortho(w) => {
            if dom.xy != 0.0 || dom.xz != 0.0 || dom.yz != 0.0 {
                return Err(w.err(
                    "change_box ortho: the tilt factors are not zero (set them to 0.0 first)",
                ));
            }
            dom.triclinic = false;
        }
        Op::Set => *saved = dom.clone(),
        Op::Remap => {
            let new = dom.clone();
            let tilted = saved.triclinic || new.triclinic;
            let (olo, ohi) = (saved.lo, saved.hi);
            let (lo, hi) = (new.lo, new.hi);
            for i in 0..sim.state.atoms.len() {
                if sim.state.atoms.mask[i] & group == 0 {
                    continue;
                }
                let x = &mut sim.state.atoms.x[i];
                if tilted {
                    *x = new.lamda2x(saved.x2lamda(*x));
                    continue;
                }
                for d in 0..3 {
                    let f = (x[d] - olo[d]) / (ohi[d] - olo[d]);
                    x[d] = lo[d] + f * (hi[d] - lo[d]);
                }
            }
            *saved = new;
        }
    }
    let dom = &sim.state.domain;
    if dom.dimension == 2 && (dom.xz != 0.0 || dom.yz != 0.0) {
        return Err(crate::error::Error::new(
            "change_box: a 2d box cannot have a non-zero xz or yz tilt",
        ));
    }
    if (0..3).any(|d| dom.hi[d] <= dom.lo[d]) {
        return Err(crate::error::Error::new(format!(
            "change_box: the box would have a non-positive length ({} {} {}) to ({} {} {})",
            dom.lo.x, dom.lo.y, dom.lo.z, dom.hi.x, dom.hi.y, dom.hi.z
        )));
    }
    Ok(())
}
