//! `fix ID group deform N parameter args ... [remap x|none] [flip yes|no] [units lattice|box]`:
//! LAMMPS's prescribed box deformation, applied every N steps at the end of the step.
//!
//! Each parameter sets its target from the box at the start of the run and the fraction of
//! the run elapsed, as fix_deform.cpp: `x|y|z final lo hi`, `delta dlo dhi`, `scale f`,
//! `vel v`, `erate r` (length grows by r L0 per unit time), `trate r` (by exp(r t));
//! `xy|xz|yz final t`, `delta dt`, `vel v`, `erate r` (tilt grows by r times the box height
//! at the start: ly for xy, lz for xz and yz), `trate r`. With `remap x` (the default) the
//! group's particles follow the box in lamda coordinates. A tilt beyond half the box length
//! would flip the box (LAMMPS `flip yes`): csh-dem stops there with the reason.

use super::Fix;
use crate::context::Step;
use crate::error::{Error, Result};
use crate::input::words::{unknown, Args, Word};
use crate::math::Vec3;
use crate::sim::Simulation;

const KEYWORDS: &[&str] = &["x", "y", "z", "xy", "xz", "yz", "remap", "flip", "units"];

#[derive(Clone, Copy, PartialEq)]
enum Style {
    None,
    /// lo hi of a length, the value of a tilt.
    Final(f64, f64),
    Delta(f64, f64),
    Scale(f64),
    Vel(f64),
    Erate(f64),
    Trate(f64),
}

/// One of LAMMPS's six deformed quantities (x y z lengths, then yz xz xy tilts).
#[derive(Clone, Copy)]
struct Set {
    style: Style,
    lo_start: f64,
    hi_start: f64,
    lo_stop: f64,
    hi_stop: f64,
    tilt_start: f64,
    tilt_stop: f64,
}

pub struct Deform {
    id: String,
    group: u32,
    nevery: i64,
    sets: [Set; 6],
    remap_x: bool,
    flip: bool,
    /// The deck's values in lattice units (the LAMMPS default), scaled at `init`.
    lattice_units: bool,
}

/// Index of a tilt in LAMMPS's set order: yz 3, xz 4, xy 5.
fn tilt_index(name: &str) -> usize {
    match name {
        "yz" => 3,
        "xz" => 4,
        _ => 5,
    }
}

impl Deform {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let nw = args.peek().cloned();
        let nevery = args.i64("N")?;
        if nevery <= 0 {
            return Err(nw.unwrap().err("fix deform N must be positive"));
        }
        let none = Set {
            style: Style::None,
            lo_start: 0.0,
            hi_start: 0.0,
            lo_stop: 0.0,
            hi_stop: 0.0,
            tilt_start: 0.0,
            tilt_stop: 0.0,
        };
        let mut sets = [none; 6];
        let (mut remap_x, mut flip, mut lattice_units) = (true, true, true);
        let mut tilt_word: Option<Word> = None;
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "x" | "y" | "z" => {
                    let d = ["x", "y", "z"]
                        .iter()
                        .position(|&n| n == kw.as_str())
                        .unwrap();
                    let style = args.choice(
                        "fix deform style",
                        &["final", "delta", "scale", "vel", "erate", "trate"],
                    )?;
                    sets[d].style = match style.as_str() {
                        "final" => Style::Final(args.f64("lo")?, args.f64("hi")?),
                        "delta" => Style::Delta(args.f64("dlo")?, args.f64("dhi")?),
                        "scale" => Style::Scale(args.positive("factor")?),
                        "vel" => Style::Vel(args.f64("velocity")?),
                        "erate" => Style::Erate(args.f64("rate")?),
                        _ => Style::Trate(args.f64("rate")?),
                    };
                    if d == 2 && sim.state.domain.dimension == 2 {
                        return Err(kw.err("fix deform z: a 2d box cannot change in z"));
                    }
                }
                "xy" | "xz" | "yz" => {
                    let style = args.choice(
                        "fix deform tilt style",
                        &["final", "delta", "vel", "erate", "trate"],
                    )?;
                    let t = tilt_index(kw.as_str());
                    sets[t].style = match style.as_str() {
                        "final" => Style::Final(args.f64("tilt")?, 0.0),
                        "delta" => Style::Delta(args.f64("dtilt")?, 0.0),
                        "vel" => Style::Vel(args.f64("velocity")?),
                        "erate" => Style::Erate(args.f64("rate")?),
                        _ => Style::Trate(args.f64("rate")?),
                    };
                    if t != 5 && sim.state.domain.dimension == 2 {
                        return Err(kw.err(format!(
                            "fix deform {}: a 2d box has no {} tilt",
                            kw.text, kw.text
                        )));
                    }
                    tilt_word = Some(kw.clone());
                }
                "remap" => {
                    let w = args.choice("remap", &["x", "v", "none"])?;
                    if w.as_str() == "v" {
                        return Err(
                            w.err("fix deform remap v is not supported (use remap x or none)")
                        );
                    }
                    remap_x = w.as_str() == "x";
                }
                "flip" => flip = args.yes_no("flip")?,
                "units" => {
                    lattice_units = args.choice("units", &["box", "lattice"])?.as_str() == "lattice"
                }
                _ => return Err(unknown(kw, "fix deform parameter", KEYWORDS)),
            }
        }
        if sets.iter().all(|s| s.style == Style::None) {
            return Err(args.missing("fix deform parameter"));
        }
        if let Some(w) = tilt_word {
            if !sim.state.domain.triclinic {
                return Err(
                    w.err("fix deform tilt needs a triclinic box (change_box all triclinic)")
                );
            }
        }
        Ok(Deform {
            id,
            group,
            nevery,
            sets,
            remap_x,
            flip,
            lattice_units,
        })
    }

    /// Whether this fix sets the length of dimension d (a barostat may not also).
    pub fn controls(&self, d: usize) -> bool {
        self.sets[d].style != Style::None
    }

    /// The run's fraction elapsed and its length in time (LAMMPS delta and delt).
    fn run_span(sim: &Step) -> (f64, f64, f64) {
        let begin = sim.thermo.begin.unwrap_or(sim.control.run_first);
        let end = sim.thermo.end.unwrap_or(sim.control.run_last);
        let mut delta = (sim.state.step - begin) as f64;
        if delta != 0.0 {
            delta /= (end - begin) as f64;
        }
        let delt = (end - begin) as f64 * sim.state.dt;
        let elapsed = (sim.state.step - begin) as f64 * sim.state.dt;
        (delta, delt, elapsed)
    }
}

impl Fix for Deform {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "deform"
    }
    /// The stop values from the box at the start of the run (LAMMPS init).
    fn init(&mut self, sim: &mut Step) -> Result<()> {
        let (_, delt, _) = Deform::run_span(sim);
        let dom = &sim.state.domain;
        let scale = match (&sim.state.lattice, self.lattice_units) {
            (Some(l), true) => l.spacings(),
            _ => Vec3::new(1.0, 1.0, 1.0),
        };
        for d in 0..3 {
            let s = &mut self.sets[d];
            (s.lo_start, s.hi_start) = (dom.lo[d], dom.hi[d]);
            let (lo, hi) = (s.lo_start, s.hi_start);
            let mid = 0.5 * (lo + hi);
            (s.lo_stop, s.hi_stop) = match s.style {
                Style::None => (lo, hi),
                Style::Final(a, b) => (a * scale[d], b * scale[d]),
                Style::Delta(a, b) => (lo + a * scale[d], hi + b * scale[d]),
                Style::Scale(f) => {
                    let shift = 0.5 * f * (hi - lo);
                    (mid - shift, mid + shift)
                }
                Style::Vel(v) => (
                    lo - 0.5 * delt * v * scale[d],
                    hi + 0.5 * delt * v * scale[d],
                ),
                Style::Erate(r) => {
                    let shift = 0.5 * delt * r * (hi - lo);
                    (lo - shift, hi + shift)
                }
                Style::Trate(r) => {
                    let shift = 0.5 * ((hi - lo) * (r * delt).exp());
                    (mid - shift, mid + shift)
                }
            };
            if s.hi_stop <= s.lo_stop {
                return Err(Error::new(format!(
                    "fix {} deform: the final box length in {} would not be positive",
                    self.id,
                    ["x", "y", "z"][d]
                )));
            }
        }
        let tilts = [dom.yz, dom.xz, dom.xy];
        // The height an erate tilt is a strain of: lz for yz and xz, ly for xy; its lattice
        // scale: y for yz, x for xz and xy.
        let height = [
            self.sets[2].hi_start - self.sets[2].lo_start,
            self.sets[2].hi_start - self.sets[2].lo_start,
            self.sets[1].hi_start - self.sets[1].lo_start,
        ];
        let lat = [scale.y, scale.x, scale.x];
        for k in 0..3 {
            let s = &mut self.sets[3 + k];
            s.tilt_start = tilts[k];
            s.tilt_stop = match s.style {
                Style::None => tilts[k],
                Style::Final(t, _) => t * lat[k],
                Style::Delta(t, _) => tilts[k] + t * lat[k],
                Style::Vel(v) => tilts[k] + delt * v * lat[k],
                Style::Erate(r) => tilts[k] + delt * r * height[k],
                Style::Trate(r) => tilts[k] * (r * delt).exp(),
                Style::Scale(_) => unreachable!("tilts take no scale style"),
            };
        }
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut Step) -> Result<()> {
        if sim.state.step % self.nevery != 0 {
            return Ok(());
        }
        let (delta, _, elapsed) = Deform::run_span(sim);
        let old = sim.state.domain.clone();
        let mut new = old.clone();
        for d in 0..3 {
            let s = &self.sets[d];
            match s.style {
                Style::None => {}
                Style::Trate(r) => {
                    let mid = 0.5 * (s.lo_start + s.hi_start);
                    let half = 0.5 * ((s.hi_start - s.lo_start) * (r * elapsed).exp());
                    (new.lo[d], new.hi[d]) = (mid - half, mid + half);
                }
                _ => {
                    new.lo[d] = s.lo_start + delta * (s.lo_stop - s.lo_start);
                    new.hi[d] = s.hi_start + delta * (s.hi_stop - s.hi_start);
                }
            }
        }
        for k in 0..3 {
            let s = &self.sets[3 + k];
            let t = match s.style {
                Style::None => continue,
                Style::Trate(r) => s.tilt_start * (r * elapsed).exp(),
                _ => s.tilt_start + delta * (s.tilt_stop - s.tilt_start),
            };
            match k {
                0 => new.yz = t,
                1 => new.xz = t,
                _ => new.xy = t,
            }
        }
        if self.flip && new.triclinic {
            let l = new.length();
            let beyond = |t: f64, len: f64| t < -0.5 * len || t > 0.5 * len;
            if beyond(new.yz, l.y) || beyond(new.xz, l.x) || beyond(new.xy, l.x) {
                return Err(Error::new(format!(
                    "step {}: fix {} deform tilts the box beyond half its length (xy {} xz {} yz {}): flipping the box is not supported (flip no keeps the tilt)",
                    sim.state.step, self.id, new.xy, new.xz, new.yz
                )));
            }
        }
        if self.remap_x {
            let a = &mut sim.state.atoms;
            for i in 0..a.len() {
                if a.mask[i] & self.group != 0 {
                    a.x[i] = new.lamda2x(old.x2lamda(a.x[i]));
                }
            }
        }
        sim.state.domain = new;
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
