//! The one loop of every wall: surface contacts to forces, torques and contact records.
//!
//! Particles are taken in fixed chunks in parallel; each particle's contacts are evaluated and
//! added to its force and torque in the order its geometry gives them, and the records come
//! back in particle order, so the wall's load and rows are summed in one fixed order: the
//! results do not depend on the thread count (and are those of the serial loop, bit for bit).

use super::history::WallHistory;
use super::law::wall_force;
use super::output::WallOutput;
use crate::atoms::Atoms;
use crate::contact::{Contact, ContactModel};
use crate::context::Step;
use crate::math::Vec3;
use rayon::prelude::*;

/// Particles per parallel task (fixed: the tasks' split does not depend on the threads).
const CHUNK: usize = 256;

/// One surface contact of a sphere, as its geometry finds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch {
    /// Particle centre minus the nearest surface point.
    pub delta: Vec3,
    /// Velocity of the surface at that point.
    pub vwall: Vec3,
    /// Equivalent partner radius of the surface there (0 flat, > 0 convex, < 0 concave).
    pub rwall: f64,
    /// The surface part touched (face, triangle), whose history the contact continues.
    pub key: usize,
    /// A mesh triangle touched on its face (not an edge or corner): seams dedupe it.
    pub face: bool,
    /// History slot, set by the matching.
    pub slot: usize,
}

impl Touch {
    /// A contact on surface part `key`.
    pub fn new(delta: Vec3, vwall: Vec3, rwall: f64, key: usize) -> Touch {
        Touch {
            delta,
            vwall,
            rwall,
            key,
            face: false,
            slot: 0,
        }
    }
}

/// A wall's surface: where a sphere touches it.
pub trait Geometry: Sync {
    /// Per-task scratch space of `touches` (reused from particle to particle).
    type Scratch: Default;
    /// Contacts are matched across mesh seams ([`super::history::Slots::match_seams`], with
    /// [`Geometry::coplanar`]) instead of by key; a particle outside the group forgets them.
    const MESH_SEAMS: bool = false;

    /// Push the contacts of a sphere (centre `x`, radius `r`, the law reaching `reach` from
    /// the centre) in a fixed order. `false`: the particle is outside the wall's space and
    /// keeps its remembered contacts untouched.
    fn touches(
        &self,
        x: Vec3,
        r: f64,
        reach: f64,
        scratch: &mut Self::Scratch,
        out: &mut Vec<Touch>,
    ) -> bool;

    /// Meshes: triangles `a` and `b` are coplanar neighbours.
    fn coplanar(&self, _a: usize, _b: usize) -> bool {
        false
    }
}

/// The law between the particles and the wall: one, or one per particle type.
#[derive(Clone, Copy)]
pub enum Laws<'a> {
    One(&'a ContactModel),
    PerType(&'a [ContactModel]),
}

impl<'a> Laws<'a> {
    #[inline]
    fn of_type(self, t: usize) -> &'a ContactModel {
        match self {
            Laws::One(m) => m,
            Laws::PerType(m) => &m[t - 1],
        }
    }
}

/// One evaluated contact: particle `i` at `x` (radius `radius`) got `f` and `torque` from the
/// wall at `point` (surface part `key`, moving at `vwall` there).
#[derive(Clone, Copy, Debug)]
pub struct Record {
    pub i: usize,
    pub x: Vec3,
    pub radius: f64,
    pub point: Vec3,
    pub key: usize,
    pub vwall: Vec3,
    pub f: Vec3,
    pub torque: Vec3,
    pub touching: bool,
}

/// Contacts of the particles in `group` with the wall: forces and torques added to `atoms`,
/// histories advanced in `history` (not during a run's setup), the contacts returned in
/// particle order.
pub fn apply<G: Geometry>(
    geometry: &G,
    laws: Laws,
    atoms: &mut Atoms,
    group: u32,
    dt: f64,
    setup: bool,
    history: &mut WallHistory,
) -> Vec<Record> {
    history.resize(atoms.len());
    let nhist = history.nhist;
    let Atoms {
        x,
        v,
        f,
        omega,
        torque,
        radius,
        rmass,
        type_,
        mask,
        ..
    } = atoms;
    let per_chunk: Vec<Vec<Record>> = f
        .par_chunks_mut(CHUNK)
        .zip(torque.par_chunks_mut(CHUNK))
        .zip(history.atoms.par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(c, ((f, torque), slots))| {
            let mut scratch = G::Scratch::default();
            let (mut touches, mut keep, mut buf) = (Vec::new(), Vec::new(), Vec::new());
            let mut records = Vec::new();
            for (k, s) in slots.iter_mut().enumerate() {
                let i = c * CHUNK + k;
                if mask[i] & group == 0 {
                    if G::MESH_SEAMS {
                        s.clear();
                    }
                    continue;
                }
                let law = laws.of_type(type_[i]);
                let ri = radius[i];
                touches.clear();
                let reach = law.interaction_distance(ri, 0.0);
                if !geometry.touches(x[i], ri, reach, &mut scratch, &mut touches) {
                    continue;
                }
                if G::MESH_SEAMS {
                    s.match_seams(
                        &mut touches,
                        nhist,
                        |p, q| geometry.coplanar(p, q),
                        &mut keep,
                    );
                } else {
                    s.match_keys(&mut touches, nhist, &mut buf);
                }
                for t in &touches {
                    let contact = Contact {
                        dx: t.delta,
                        ri,
                        rj: 0.0,
                        meff: rmass[i],
                        vi: v[i],
                        vj: t.vwall,
                        omegai: omega[i],
                        omegaj: Vec3::ZERO,
                        dt,
                        history_update: !setup,
                    };
                    let cf = wall_force(law, &contact, t.rwall, s.hist_mut(t.slot, nhist));
                    if cf.touching {
                        f[k] += cf.f;
                        torque[k] += cf.torque_i;
                    }
                    records.push(Record {
                        i,
                        x: x[i],
                        radius: ri,
                        point: x[i] - t.delta,
                        key: t.key,
                        vwall: t.vwall,
                        f: cf.f,
                        torque: cf.torque_i,
                        touching: cf.touching,
                    });
                }
            }
            records
        })
        .collect();
    per_chunk.concat()
}

/// What a wall fix keeps about its particles: its group, their contact histories and the
/// outputs.
pub struct WallState {
    pub group: u32,
    pub history: WallHistory,
    pub output: WallOutput,
}

impl WallState {
    /// `nhist` history values per contact; `contacts`: keep the per-atom rows.
    pub fn new(group: u32, nhist: usize, contacts: bool) -> WallState {
        WallState {
            group,
            history: WallHistory::new(nhist),
            output: WallOutput::new(contacts),
        }
    }

    /// One force computation against `geometry`: [`apply`], then the load (torque about
    /// `reference`) and the rows.
    pub fn compute<G: Geometry>(
        &mut self,
        geometry: &G,
        laws: Laws,
        sim: &mut Step,
        setup: bool,
        reference: Vec3,
    ) {
        self.output.begin(sim.state.atoms.len());
        let records = apply(
            geometry,
            laws,
            &mut sim.state.atoms,
            self.group,
            sim.state.dt,
            setup,
            &mut self.history,
        );
        self.output.add(&records, reference);
    }

    /// Particles were reordered: new index k holds old index order[k].
    pub fn permute(&mut self, order: &[usize]) {
        self.history.permute(order);
        self.output.permute(order);
    }
}
