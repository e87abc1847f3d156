//! What a restart file holds, section by section: `capture` encodes a Simulation, `restore`
//! rebuilds one (before any box exists) and leaves the fix states and contact histories
//! pending until the deck has re-created the fixes and the pair style (`super::Pending`).
//!
//! Sections, in file order: `sim` (step, time origin, dt, atom style), `domain`, `neighbor`,
//! `groups`, `atoms`, `pair_history`, `step` (version 2: what an exact continuation needs,
//! `super::exact::StepState`, or nothing), `pair_style` (version 3: `super::pair_settings`),
//! then one `fix` section per fix with state.
//! To store something new: encode it in `capture`, decode it in `restore` in the same order,
//! and bump `format::FORMAT_VERSION`.

use super::format::{Decoder, Encoder};
use super::pair_settings::PairSettings;
use super::{PairHistory, Pending};
use crate::atoms::Atoms;
use crate::domain::{Boundary, Domain};
use crate::error::{Error, Result};
use crate::group::Groups;
use crate::sim::Simulation;

/// The payload of a restart file for the current state of `sim`.
/// `within_run`: written at the end of a step of a run (see `exact::step_state`).
pub fn capture(sim: &Simulation, within_run: bool) -> Result<Vec<u8>> {
    if sim.state.domain.triclinic {
        return Err(Error::new(
            "restart files of a triclinic box are not supported yet (its tilt would be lost)",
        ));
    }
    let mut e = Encoder::default();
    e.section("sim", |e| {
        e.i64(sim.state.step);
        e.f64(sim.state.time_at);
        e.i64(sim.state.time_step);
        e.f64(sim.state.dt);
        e.bool(sim.state.dt_set);
        e.bool(sim.control.lost_ok);
        e.str(sim.state.atom_style.as_deref().unwrap_or(""));
    });
    e.section("domain", |e| encode_domain(e, &sim.state.domain));
    e.section("neighbor", |e| encode_neighbor(e, sim, true));
    e.section("groups", |e| {
        for k in 0..32u32 {
            let name = sim
                .state
                .groups
                .names()
                .find(|n| sim.state.groups.bit(n) == Some(1 << k));
            e.str(name.unwrap_or(""));
        }
    });
    e.section("atoms", |e| encode_atoms(e, &sim.state.atoms));
    let pairs = match &sim.restart.pending.pairs {
        // read_restart, then write_restart before any run: pass the histories on
        Some(p) => p.clone(),
        None => PairHistory::export(sim),
    };
    e.section("pair_history", |e| pairs.encode(e));
    let step = super::exact::step_state(sim, within_run);
    e.section("step", |e| {
        e.bool(step.is_some());
        if let Some(s) = &step {
            s.encode(e);
        }
    });
    let pair = PairSettings::of(sim.pair.as_ref(), &sim.restart.pair_commands);
    e.section("pair_style", |e| pair.encode(e));
    let pending = &sim.restart.pending.fixes;
    let saved = |id: &str, style: &str| {
        pending
            .iter()
            .find(|(i, s, _)| i == id && s == style)
            .map(|p| &p.2)
    };
    for fix in sim.fixes.iter() {
        // read_restart, fix re-created, write_restart before a run: the saved state still holds
        if let Some(body) = saved(fix.id(), fix.style()) {
            e.section("fix", |e| {
                e.str(fix.id());
                e.str(fix.style());
                e.usize(body.len());
                e.buf.extend_from_slice(body);
            });
            continue;
        }
        let mut body = Encoder::default();
        let has = fix.write_restart(&sim.view(), &mut body).map_err(|err| {
            Error::new(format!(
                "fix {} ({}): {}; cannot write a restart file that would continue it exactly",
                fix.id(),
                fix.style(),
                err
            ))
        })?;
        if has {
            e.section("fix", |e| {
                e.str(fix.id());
                e.str(fix.style());
                e.usize(body.buf.len());
                e.buf.extend_from_slice(&body.buf);
            });
        }
    }
    for (id, style, body) in pending {
        if sim.fixes.iter().any(|f| f.id() == id && f.style() == style) {
            continue;
        }
        e.section("fix", |e| {
            e.str(id);
            e.str(style);
            e.usize(body.len());
            e.buf.extend_from_slice(body);
        });
    }
    Ok(e.buf)
}

/// The neighbor settings; without `skin_set` (whether the deck gave `neighbor`) they are what a
/// continued run must share (`exact::state_parts` hashes them).
pub(super) fn encode_neighbor(e: &mut Encoder, sim: &Simulation, skin_set: bool) {
    let n = &sim.neighbor;
    e.f64(n.skin);
    e.i64(n.every);
    e.i64(n.delay);
    e.bool(n.check);
    if skin_set {
        e.bool(n.skin_set);
    }
    e.i64(n.sort_every);
    e.f64(n.sort_binsize);
    // when the next spatial sort is due: a sort the uninterrupted run would not do reorders
    // the pair sums
    e.i64(sim.list.next_sort);
}

pub(super) fn encode_domain(e: &mut Encoder, d: &Domain) {
    e.vec3(d.lo);
    e.vec3(d.hi);
    for b in d.boundary.iter().flatten() {
        e.u8(b.letter() as u8);
    }
    e.usize(d.dimension);
    e.bool(d.defined);
    e.vec3(d.min_lo);
    e.vec3(d.min_hi);
}

fn decode_domain(d: &mut Decoder) -> Result<Domain> {
    let mut dom = Domain {
        lo: d.vec3()?,
        hi: d.vec3()?,
        ..Domain::default()
    };
    for dim in 0..3 {
        for side in 0..2 {
            let c = d.u8()? as char;
            dom.boundary[dim][side] = Boundary::from_char(c)
                .ok_or_else(|| d.error(format!("'{c}' is not a boundary style")))?;
        }
    }
    dom.dimension = d.usize()?;
    if dom.dimension != 2 && dom.dimension != 3 {
        return Err(d.error(format!("dimension {}", dom.dimension)));
    }
    dom.defined = d.bool()?;
    dom.min_lo = d.vec3()?;
    dom.min_hi = d.vec3()?;
    Ok(dom)
}

fn encode_atoms(e: &mut Encoder, a: &Atoms) {
    e.usize(a.ntypes);
    e.usize(a.type_mass.len());
    for m in &a.type_mass {
        e.bool(m.is_some());
        e.f64(m.unwrap_or(0.0));
    }
    e.usize(a.len());
    for i in 0..a.len() {
        e.i64(a.tag[i]);
        e.usize(a.type_[i]);
        e.u32(a.mask[i]);
        e.vec3(a.x[i]);
        e.vec3(a.v[i]);
        e.vec3(a.f[i]);
        e.vec3(a.omega[i]);
        e.vec3(a.torque[i]);
        e.f64(a.radius[i]);
        e.f64(a.rmass[i]);
        for k in 0..3 {
            e.u32(a.image[i][k] as u32);
        }
    }
}

/// Bytes per atom in `encode_atoms`.
const ATOM_BYTES: usize = 8 + 8 + 4 + 5 * 24 + 16 + 12;

fn decode_atoms(d: &mut Decoder) -> Result<Atoms> {
    let mut a = Atoms::default();
    a.ntypes = d.usize()?;
    let nm = d.count(9)?;
    for _ in 0..nm {
        let some = d.bool()?;
        let m = d.f64()?;
        a.type_mass.push(some.then_some(m));
    }
    let n = d.count(ATOM_BYTES)?;
    for _ in 0..n {
        let tag = d.i64()?;
        let type_ = d.usize()?;
        if type_ == 0 || type_ > a.ntypes {
            return Err(d.error(format!("atom {tag} has type {type_} of {} types", a.ntypes)));
        }
        if a.index_of(tag).is_some() {
            return Err(d.error(format!("atom ID {tag} appears twice")));
        }
        let mask = d.u32()?;
        let x = d.vec3()?;
        let i = a.push(tag, type_, x, 0.0, 0.0);
        a.mask[i] = mask;
        a.v[i] = d.vec3()?;
        a.f[i] = d.vec3()?;
        a.omega[i] = d.vec3()?;
        a.torque[i] = d.vec3()?;
        a.radius[i] = d.f64()?;
        a.rmass[i] = d.f64()?;
        for k in 0..3 {
            a.image[i][k] = d.u32()? as i32;
        }
    }
    Ok(a)
}

fn decode_groups(d: &mut Decoder) -> Result<Groups> {
    let mut names = Vec::with_capacity(32);
    for _ in 0..32 {
        names.push(d.str()?);
    }
    if names[0] != "all" {
        return Err(d.error("group bit 0 is not 'all'"));
    }
    // Re-create the groups at their own bits: free slots are held by placeholders meanwhile.
    let mut g = Groups::default();
    let hole = |k: usize| format!("\u{0}restart-hole-{k}");
    for (k, name) in names.iter().enumerate().skip(1) {
        let n = if name.is_empty() {
            hole(k)
        } else {
            name.clone()
        };
        let bit = g.find_or_create(&n)?;
        if bit != 1 << k {
            return Err(d.error(format!("group '{name}' appears twice")));
        }
    }
    for (k, name) in names.iter().enumerate().skip(1) {
        if name.is_empty() {
            g.delete(&hole(k));
        }
    }
    Ok(g)
}

/// Rebuild `sim` from a payload of format `version` (the box must not exist yet).
pub fn restore(
    sim: &mut Simulation,
    payload: &[u8],
    units: crate::units::Units,
    version: u32,
) -> Result<()> {
    let mut d = Decoder::new(payload, "payload");
    let mut next = |want: &str| -> Result<Decoder> {
        let (name, body) = d.section()?;
        if name != want {
            return Err(Error::new(format!(
                "restart file is corrupt: section '{name}' where '{want}' was expected"
            )));
        }
        Ok(body)
    };
    let mut s = next("sim")?;
    let step = s.i64()?;
    let time_at = s.f64()?;
    let time_step = s.i64()?;
    let dt = s.f64()?;
    let dt_set = s.bool()?;
    let lost_ok = s.bool()?;
    let atom_style = s.str()?;
    s.finish()?;
    let mut s = next("domain")?;
    let domain = decode_domain(&mut s)?;
    s.finish()?;
    let mut s = next("neighbor")?;
    let neighbor = crate::neighbor::NeighborSettings {
        skin: s.f64()?,
        every: s.i64()?,
        delay: s.i64()?,
        check: s.bool()?,
        skin_set: s.bool()?,
        sort_every: s.i64()?,
        sort_binsize: s.f64()?,
    };
    let next_sort = s.i64()?;
    s.finish()?;
    let mut s = next("groups")?;
    let groups = decode_groups(&mut s)?;
    s.finish()?;
    let mut s = next("atoms")?;
    let atoms = decode_atoms(&mut s)?;
    s.finish()?;
    let mut s = next("pair_history")?;
    let pairs = PairHistory::decode(&mut s)?;
    s.finish()?;
    let step_state = if version >= 2 {
        let mut s = next("step")?;
        let st = if s.bool()? {
            Some(super::exact::StepState::decode(&mut s)?)
        } else {
            None
        };
        s.finish()?;
        st
    } else {
        None
    };
    let pair = if version >= 3 {
        let mut s = next("pair_style")?;
        let p = PairSettings::decode(&mut s)?;
        s.finish()?;
        p
    } else {
        PairSettings::default()
    };
    let restored_pair = if pair.stored() {
        Some(pair.build(atoms.ntypes)?)
    } else {
        None
    };
    let mut fixes = Vec::new();
    while !d.is_empty() {
        let (name, mut s) = d.section()?;
        if name != "fix" {
            return Err(s.error(format!("unknown section '{name}'")));
        }
        let id = s.str()?;
        let style = s.str()?;
        let n = s.count(1)?;
        let mut body = Vec::with_capacity(n);
        for _ in 0..n {
            body.push(s.u8()?);
        }
        s.finish()?;
        fixes.push((id, style, body));
    }
    // Everything decoded: only now change the simulation.
    sim.state.units = units;
    sim.state.units_set = true;
    sim.state.step = step;
    sim.state.time_at = time_at;
    sim.state.time_step = time_step;
    sim.state.dt = dt;
    sim.state.dt_set = dt_set;
    sim.control.lost_ok = lost_ok;
    sim.state.atom_style = (!atom_style.is_empty()).then_some(atom_style);
    sim.state.domain = domain;
    sim.neighbor = neighbor;
    sim.state.groups = groups;
    sim.state.atoms = atoms;
    sim.list = Default::default();
    sim.list.next_sort = next_sort;
    sim.restart.pending = Pending {
        active: true,
        pairs: Some(pairs),
        fixes,
        unstored_pair: (!pair.stored() && !pair.style.is_empty()).then(|| pair.style.clone()),
    };
    sim.pair = restored_pair;
    sim.restart.pair_commands = pair.commands;
    super::exact::after_read(sim, step_state);
    Ok(())
}
