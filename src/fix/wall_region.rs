//! `fix ID group wall/gran/region <law> region REGION-ID [contacts]`: a region's surface as a
//! frictional granular wall, as LAMMPS 29 Sep 2021 fix wall/gran/region, with the contact
//! curvature done right and the wall load as an output.
//!
//! `<law>` as fix wall/gran (`wall_gran::parse_law`). Each step (LAMMPS order): the region's
//! `move`/`rotate` variables are evaluated and its velocity updated (backward difference,
//! [`Region::update_motion`]); every group particle the region contains (`side out` for an
//! indenter: the particles live outside the solid) gets the region's surface contacts within
//! its radius ([`Region::surface`]), each evaluated with the moving surface's velocity at the
//! contact point and the surface's equivalent radius (`wall_contact`). A particle may touch
//! several faces at once (inside a block corner); each face keeps its own contact history,
//! matched by face id between steps as LAMMPS does.
//!
//! Curvature (differences from lmp 2021, which passes `contact.radius`): spheres R from
//! outside and -R from inside (lmp: R and -2R), cylinders +-2R (same as lmp), cone mantles
//! +-2 rho/cos(beta) (lmp: -2 rho even from outside, REFERENCE-NOTES defect 2), edges and rims
//! flat (as lmp), Berkovich blended (see `crate::berkovich`).
//!
//! Outputs: `contacts` gives the per-atom array f_ID[1..8] = touching, fx fy fz of the
//! contact (the last one when several), contact point x y z, particle radius (lmp's layout).
//! Extension: the global vector f_ID[1..6] = force and torque the particles exert on the wall,
//! the torque about [`Region::reference_point`] (e.g. the Berkovich tip, the block centre).
//!
//! To extend: new region shapes only need their surface queries in `region.rs`.

use super::wall_contact::{wall_force, WallLoad};
use super::wall_gran::parse_law;
use super::Fix;
use crate::contact::{Contact, ContactModel};
use crate::error::Result;
use crate::input::words::{unknown, Args};
use crate::region::{no_surface_error, Region, SurfaceContact};
use crate::sim::Simulation;

pub struct WallGranRegion {
    id: String,
    group: u32,
    model: ContactModel,
    region: Region,
    nhist: usize,
    tmax: usize,
    /// Per atom: number of remembered contacts, their face ids and histories.
    ncontact: Vec<usize>,
    walls: Vec<usize>,
    history: Vec<f64>,
    contacts: Option<Vec<super::wall_contact::ContactRow>>,
    setup: bool,
    /// The start-inside check ran (first run only).
    checked: bool,
    load: WallLoad,
    /// Scratch buffers (reused: no allocation per step).
    found: Vec<SurfaceContact>,
    scratch: Vec<f64>,
}

impl WallGranRegion {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        let model = parse_law(args)?;
        let kw = args.word("'region' keyword")?;
        if kw.as_str() != "region" {
            return Err(unknown(kw, "fix wall/gran/region wall style", &["region"]));
        }
        let rw = args.word("region ID")?;
        let k = sim.region_index(rw)?;
        let region = sim.regions[k].clone();
        if !region.has_surface() {
            return Err(no_surface_error(rw));
        }
        let mut contacts = false;
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "contacts" => contacts = true,
                _ => return Err(unknown(kw, "fix wall/gran/region keyword", &["contacts"])),
            }
        }
        let nhist = model.history_size();
        let tmax = region.max_contacts();
        Ok(WallGranRegion {
            id,
            group,
            model,
            region,
            nhist,
            tmax,
            ncontact: Vec::new(),
            walls: Vec::new(),
            history: Vec::new(),
            contacts: contacts.then(Vec::new),
            setup: false,
            checked: false,
            load: WallLoad::default(),
            found: Vec::new(),
            scratch: Vec::new(),
        })
    }

    /// The region as this fix last moved it.
    pub fn region(&self) -> &Region {
        &self.region
    }

    /// Force and torque the particles exerted on the wall at the last force computation.
    pub fn load(&self) -> WallLoad {
        self.load
    }

    fn resize(&mut self, n: usize) {
        self.ncontact.resize(n, 0);
        self.walls.resize(n * self.tmax, 0);
        self.history.resize(n * self.tmax * self.nhist, 0.0);
    }

    /// Keep the history of faces still touched, zero it for new ones, and lay the slots out in
    /// the order of `found` (slot c belongs to found[c]).
    fn match_history(&mut self, i: usize) {
        let (tm, nh) = (self.tmax, self.nhist);
        let old_n = self.ncontact[i];
        let walls = &mut self.walls[i * tm..(i + 1) * tm];
        let hist = &mut self.history[i * tm * nh..(i + 1) * tm * nh];
        if old_n == 1 && self.found.len() == 1 && walls[0] == self.found[0].iwall {
            return;
        }
        self.scratch.clear();
        self.scratch.resize(self.found.len() * nh, 0.0);
        for (c, sc) in self.found.iter().enumerate() {
            if let Some(m) = (0..old_n).find(|&m| walls[m] == sc.iwall) {
                self.scratch[c * nh..(c + 1) * nh].copy_from_slice(&hist[m * nh..(m + 1) * nh]);
            }
        }
        hist[..self.scratch.len()].copy_from_slice(&self.scratch);
        for (c, sc) in self.found.iter().enumerate() {
            walls[c] = sc.iwall;
        }
        self.ncontact[i] = self.found.len();
    }
}

impl WallGranRegion {
    /// A `side out` region is an indenter: a group particle whose centre starts inside its
    /// solid (at the first run after the fix is defined) would be ignored by the wall (LAMMPS
    /// ignores it silently), so it is an error.
    fn check_start(&mut self, sim: &Simulation) -> Result<()> {
        self.region
            .update_motion(&|name| sim.eval_equal_variable(name), sim.step, sim.dt)?;
        let a = &sim.atoms;
        let inside: Vec<usize> = (0..a.len())
            .filter(|&i| a.mask[i] & self.group != 0 && !self.region.contains(a.x[i]))
            .collect();
        if let Some(&i) = inside.first() {
            let x = a.x[i];
            return Err(crate::error::Error::new(format!(
                "fix {} wall/gran/region: {} particle(s) start with their centre inside the \
                 indenter (region {}, side out), e.g. atom {} at ({}, {}, {}); the wall would \
                 ignore them. Start the indenter clear of the specimen",
                self.id,
                inside.len(),
                self.region.name,
                a.tag[i],
                x.x,
                x.y,
                x.z
            )));
        }
        Ok(())
    }
}

impl Fix for WallGranRegion {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "wall/gran/region"
    }
    fn init(&mut self, sim: &mut Simulation) -> Result<()> {
        // As LAMMPS's init: the region is looked up again by ID, so a region deleted and
        // re-defined between runs (e.g. given a rotation) is the one the wall follows.
        let Some(r) = sim.regions.iter().find(|r| r.name == self.region.name) else {
            return Err(crate::error::Error::new(format!(
                "fix {} wall/gran/region: region '{}' no longer exists",
                self.id, self.region.name
            )));
        };
        if r.definition != self.region.definition {
            if !r.has_surface() {
                return Err(crate::error::Error::new(format!(
                    "fix {} wall/gran/region: the re-defined region '{}' has no surface",
                    self.id, r.name
                )));
            }
            self.region = r.clone();
            if self.region.max_contacts() != self.tmax {
                // other faces: the remembered contacts no longer apply
                self.tmax = self.region.max_contacts();
                self.ncontact.clear();
                self.walls.clear();
                self.history.clear();
            }
        }
        Ok(())
    }
    fn setup(&mut self, sim: &mut Simulation) -> Result<()> {
        // only the first run after the fix is defined: later runs of a chunked deck continue
        // an indentation in which a particle may legitimately be overrun
        if !self.region.interior && !self.checked {
            self.check_start(sim)?;
            self.checked = true;
        }
        self.setup = true;
        let r = self.post_force(sim);
        self.setup = false;
        r
    }
    fn post_force(&mut self, sim: &mut Simulation) -> Result<()> {
        self.region
            .update_motion(&|name| sim.eval_equal_variable(name), sim.step, sim.dt)?;
        let n = sim.atoms.len();
        self.resize(n);
        if let Some(c) = &mut self.contacts {
            c.clear();
            c.resize(n, [0.0; 8]);
        }
        let reference = self.region.reference_point();
        let mut load = WallLoad::default();
        let (tm, nh) = (self.tmax, self.nhist);
        for i in 0..n {
            let a = &sim.atoms;
            if a.mask[i] & self.group == 0 {
                continue;
            }
            let x = a.x[i];
            if !self.region.contains(x) {
                continue;
            }
            let ri = a.radius[i];
            let cutoff = self.model.interaction_distance(ri, 0.0);
            let mut found = std::mem::take(&mut self.found);
            self.region.surface(x, cutoff, &mut found);
            found.truncate(tm);
            self.found = found;
            self.match_history(i);
            let a = &mut sim.atoms;
            for (c, sc) in self.found.iter().enumerate() {
                let contact = Contact {
                    dx: sc.delta,
                    ri,
                    rj: 0.0,
                    meff: a.rmass[i],
                    vi: a.v[i],
                    vj: sc.vwall,
                    omegai: a.omega[i],
                    omegaj: crate::math::Vec3::ZERO,
                    dt: sim.dt,
                    history_update: !self.setup,
                };
                let base = (i * tm + c) * nh;
                let h = &mut self.history[base..base + nh];
                let cf = wall_force(&self.model, &contact, sc.equivalent_radius(), h);
                if !cf.touching {
                    continue;
                }
                a.f[i] += cf.f;
                a.torque[i] += cf.torque_i;
                load.add(x, reference, cf.f, cf.torque_i);
                if let Some(store) = &mut self.contacts {
                    store[i] = super::wall_contact::contact_row(cf.f, x - sc.delta, ri);
                }
            }
        }
        self.load = load;
        Ok(())
    }
    fn value(&self, index: &[usize]) -> Option<f64> {
        match index {
            [i] => self.load.component(*i),
            _ => None,
        }
    }
    fn per_atom(&self, sim: &Simulation, col: Option<usize>) -> Option<Vec<f64>> {
        super::wall_contact::contacts_column(self.contacts.as_ref()?, sim.atoms.len(), col)
    }
    fn permute(&mut self, order: &[usize]) {
        let (tm, nh) = (self.tmax, self.nhist);
        let mut nc = Vec::with_capacity(order.len());
        let mut walls = Vec::with_capacity(order.len() * tm);
        let mut hist = Vec::with_capacity(order.len() * tm * nh);
        for &o in order {
            if o < self.ncontact.len() {
                nc.push(self.ncontact[o]);
                walls.extend_from_slice(&self.walls[o * tm..(o + 1) * tm]);
                hist.extend_from_slice(&self.history[o * tm * nh..(o + 1) * tm * nh]);
            } else {
                nc.push(0);
                walls.extend(std::iter::repeat_n(0, tm));
                hist.extend(std::iter::repeat_n(0.0, tm * nh));
            }
        }
        self.ncontact = nc;
        self.walls = walls;
        self.history = hist;
        if let Some(c) = &mut self.contacts {
            let old = std::mem::take(c);
            *c = order
                .iter()
                .map(|&o| old.get(o).copied().unwrap_or([0.0; 8]))
                .collect();
        }
    }
    fn write_restart(&self, sim: &Simulation, out: &mut crate::restart::Encoder) -> Result<bool> {
        out.bool(self.checked);
        out.f64s(&self.region.motion_state());
        let n = sim.atoms.len();
        let (tm, w) = (self.tmax, &self.walls);
        let ids: Vec<f64> = (0..n)
            .flat_map(|i| {
                let k = self.ncontact.get(i).copied().unwrap_or(0);
                std::iter::once(k as f64)
                    .chain((0..tm).map(move |m| w.get(i * tm + m).map_or(0.0, |&x| x as f64)))
            })
            .collect();
        crate::restart::write_per_atom(out, sim, 1 + self.tmax, &ids);
        crate::restart::write_per_atom(out, sim, self.tmax * self.nhist, &self.history);
        Ok(true)
    }
    fn read_restart(&mut self, sim: &Simulation, inp: &mut crate::restart::Decoder) -> Result<()> {
        self.checked = inp.bool()?;
        let m = inp.f64s()?;
        self.region.set_motion_state(&m).map_err(|e| inp.error(e))?;
        let ids = &crate::restart::read_per_atom(inp, sim, 1 + self.tmax)?;
        let (n, tm) = (sim.atoms.len(), self.tmax);
        self.ncontact = (0..n).map(|i| ids[i * (1 + tm)] as usize).collect();
        self.walls = (0..n)
            .flat_map(|i| (0..tm).map(move |k| ids[i * (1 + tm) + 1 + k] as usize))
            .collect();
        self.history = crate::restart::read_per_atom(inp, sim, self.tmax * self.nhist)?;
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
