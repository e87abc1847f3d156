//! `fix ID group adapt N atom diameter v_name [scale yes|no] [reset yes|no] [mass yes|no]`:
//! sets the diameters of the group's spheres from a variable at every run's setup and then
//! every N steps (N = 0: at setup only), before the forces of that step (pre_force), as
//! LAMMPS 29Sep2021 and LIGGGHTS 3.8.0 do. Each sphere keeps its density.
//!
//! The two codes differ, and the deck's dialect (`atom_style granular`: LIGGGHTS) decides:
//! - LIGGGHTS: the variable is equal- or atom-style (one diameter per sphere); the mass
//!   follows from the density m / (4/3 pi r^3) before the change. `scale` and `reset` change
//!   nothing for atom diameters in LIGGGHTS, so `yes` is refused; `mass` is no LIGGGHTS keyword.
//! - LAMMPS: equal-style only. `scale yes`: the radius is multiplied by value/previous value
//!   (the previous value restarts at 1 with each run); `mass no`: masses stay; otherwise the
//!   mass is multiplied by the cube of the radius ratio. `reset yes`: after each run the radii
//!   the spheres had when the fix was defined (or when first adapted, for spheres inserted
//!   later) come back, and the masses with them at constant density.
//!
//! Growing spheres use up the neighbor skin: the list's check counts the growth
//! (`NeighList::needs_rebuild`), and when a change made here leaves a possible contact out of
//! the list the step rebuilds it before the forces (`NeighList::covers_contacts`).
//!
//! Not supported (an error naming the word): `pair`, `kspace`, `bond`, `angle`, `atom charge`
//! (spheres carry no charge), `atom diameter/disc`.

use super::value::{Evaluated, ValueArg};
use super::Fix;
use crate::context::{Step, View};
use crate::error::Result;
use crate::input::words::{parse_i64, unknown, Args, Word};
use crate::sim::Simulation;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// What a change does beyond setting the diameter (LAMMPS keywords; LIGGGHTS has none).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Dialect {
    Liggghts,
    Lammps {
        scale: bool,
        reset: bool,
        mass: bool,
    },
}

pub struct Adapt {
    id: String,
    group: u32,
    every: i64,
    /// The `v_name` word (errors point at it).
    var: Word,
    dialect: Dialect,
    /// `scale yes`: the value of the last change this run (LAMMPS previous_diam_scale).
    previous: f64,
    /// `reset yes`: each sphere's radius before the fix first changed it, by ID.
    original: BTreeMap<i64, f64>,
}

const ADAPTATIONS: &[&str] = &["atom", "pair", "kspace", "bond", "angle"];

impl Adapt {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let n = args.word("N")?;
        let every = parse_i64(&n.text)
            .filter(|&k| k >= 0)
            .ok_or_else(|| n.err(format!("expected N >= 0 for 'N', found '{}'", n.text)))?;
        let what = args.word("adaptation")?;
        match what.as_str() {
            "atom" => {}
            "pair" | "kspace" | "bond" | "angle" => {
                return Err(what.err(format!(
                    "fix adapt {}: not supported (csh-dem adapts only atom diameter)",
                    what.text
                )))
            }
            _ => return Err(unknown(what, "fix adapt adaptation", ADAPTATIONS)),
        }
        let attr = args.word("atom attribute")?;
        match attr.as_str() {
            "diameter" => {}
            "charge" => {
                return Err(attr.err(
                    "fix adapt atom charge: not supported (csh-dem's spheres carry no charge)",
                ))
            }
            "diameter/disc" => {
                return Err(attr.err("fix adapt atom diameter/disc: not supported (2d discs)"))
            }
            _ => return Err(unknown(attr, "fix adapt atom attribute", &["diameter"])),
        }
        let var = args.word("v_name")?;
        if !var.text.starts_with("v_") || var.text.len() < 3 {
            return Err(var.err(format!(
                "fix adapt atom diameter takes a variable v_name, found '{}'",
                var.text
            )));
        }
        let liggghts = sim.state.atom_style.as_deref() == Some("granular");
        let (mut scale, mut reset, mut mass) = (false, false, true);
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "scale" => scale = args.yes_no("scale")?,
                "reset" => reset = args.yes_no("reset")?,
                "mass" if !liggghts => mass = args.yes_no("mass")?,
                "atom" | "pair" | "kspace" | "bond" | "angle" => {
                    return Err(kw.err("fix adapt: one adaptation per fix in csh-dem"))
                }
                _ if liggghts => {
                    return Err(unknown(
                        kw,
                        "fix adapt keyword (LIGGGHTS)",
                        &["scale", "reset"],
                    ))
                }
                _ => {
                    return Err(unknown(
                        kw,
                        "fix adapt keyword",
                        &["scale", "reset", "mass"],
                    ))
                }
            }
            if liggghts && (scale || reset) {
                return Err(kw.err(format!(
                    "fix adapt {} yes: LIGGGHTS 3.8.0 does nothing with it for atom diameter \
                     (it scales and resets only pair parameters); leave it out",
                    kw.text
                )));
            }
        }
        let dialect = if liggghts {
            Dialect::Liggghts
        } else {
            Dialect::Lammps { scale, reset, mass }
        };
        let mut fix = Adapt {
            id,
            group,
            every,
            var: var.clone(),
            dialect,
            previous: 1.0,
            original: BTreeMap::new(),
        };
        if reset {
            fix.remember_radii(&sim.state.atoms);
        }
        Ok(fix)
    }

    /// `reset yes`: the radius of each group sphere not yet remembered.
    fn remember_radii(&mut self, a: &crate::atoms::Atoms) {
        for i in 0..a.len() {
            if a.mask[i] & self.group != 0 {
                self.original.entry(a.tag[i]).or_insert(a.radius[i]);
            }
        }
    }

    /// The variable's diameters for this step: one for all, or one per sphere.
    fn diameters(&self, sim: &View) -> Result<Evaluated> {
        let d = ValueArg::Var(self.var.clone()).eval(sim)?;
        if matches!(d, Evaluated::Each(_)) && self.dialect != Dialect::Liggghts {
            return Err(self.var.err(
                "fix adapt: LAMMPS takes an equal-style variable only (an atom-style one is \
                 LIGGGHTS's, with atom_style granular)",
            ));
        }
        Ok(d)
    }

    /// LAMMPS/LIGGGHTS change_settings: new radii (and masses) for the group.
    fn change(&mut self, sim: &mut Step) -> Result<()> {
        let d = self.diameters(&sim.view())?;
        if let Dialect::Lammps { reset: true, .. } = self.dialect {
            self.remember_radii(&sim.state.atoms);
        }
        let a = &mut sim.state.atoms;
        match (self.dialect, d) {
            (Dialect::Liggghts, d) => {
                for i in 0..a.len() {
                    if a.mask[i] & self.group == 0 {
                        continue;
                    }
                    let value = d.get(i).expect("a variable gives a value");
                    let r = a.radius[i];
                    let density = a.rmass[i] / (4.0 * PI / 3.0 * r * r * r);
                    let r = 0.5 * value;
                    a.radius[i] = r;
                    a.rmass[i] = 4.0 * PI / 3.0 * r * r * r * density;
                }
            }
            (Dialect::Lammps { scale, mass, .. }, Evaluated::All(value)) => {
                let factor = value / self.previous;
                for i in 0..a.len() {
                    if a.mask[i] & self.group == 0 {
                        continue;
                    }
                    let s = if scale {
                        factor
                    } else {
                        0.5 * value / a.radius[i]
                    };
                    if mass {
                        a.rmass[i] *= s * s * s;
                    }
                    a.radius[i] = if scale { a.radius[i] * s } else { 0.5 * value };
                }
                if scale {
                    self.previous = value;
                }
            }
            (Dialect::Lammps { .. }, _) => {
                unreachable!("diameters() refused an atom-style variable")
            }
        }
        if !sim
            .list
            .covers_contacts(&sim.state.atoms, sim.neighbor.skin)
        {
            sim.list.valid = false;
        }
        Ok(())
    }
}

impl Fix for Adapt {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "adapt"
    }
    fn init(&mut self, sim: &mut Step) -> Result<()> {
        let name = &self.var.text[2..];
        if !sim.vars.is_defined(name) {
            return Err(self
                .var
                .err(format!("fix adapt: variable '{name}' does not exist")));
        }
        Ok(())
    }
    fn setup_pre_force(&mut self, sim: &mut Step) -> Result<()> {
        // LAMMPS init: a scale starts over with each run
        self.previous = 1.0;
        self.change(sim)
    }
    fn pre_force(&mut self, sim: &mut Step) -> Result<()> {
        if self.every > 0 && sim.state.step % self.every == 0 {
            self.change(sim)?;
        }
        Ok(())
    }
    /// `reset yes`: the remembered radii back, at constant density unless `mass no`.
    fn post_run(&mut self, sim: &mut Step) -> Result<()> {
        let Dialect::Lammps {
            reset: true, mass, ..
        } = self.dialect
        else {
            return Ok(());
        };
        let a = &mut sim.state.atoms;
        for i in 0..a.len() {
            if a.mask[i] & self.group == 0 {
                continue;
            }
            if let Some(&r0) = self.original.get(&a.tag[i]) {
                if mass {
                    let s = r0 / a.radius[i];
                    a.rmass[i] *= s * s * s;
                }
                a.radius[i] = r0;
            }
        }
        sim.list.valid = false;
        Ok(())
    }
    fn write_restart(&self, _sim: &View, out: &mut crate::restart::Encoder) -> Result<bool> {
        if self.dialect == Dialect::Liggghts {
            return Ok(false);
        }
        out.f64(self.previous);
        out.usize(self.original.len());
        for (&tag, &r) in &self.original {
            out.i64(tag);
            out.f64(r);
        }
        Ok(true)
    }
    fn read_restart(&mut self, _sim: &View, inp: &mut crate::restart::Decoder) -> Result<()> {
        self.previous = inp.f64()?;
        let n = inp.count(16)?;
        self.original.clear();
        for _ in 0..n {
            let tag = inp.i64()?;
            self.original.insert(tag, inp.f64()?);
        }
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
