//! `fix ID group insert/stream seed S distributiontemplate D (nparticles N | mass M)
//! (particlerate R | massrate R) insertion_face MESH (extrude_length L | insert_every K)
//! vel constant vx vy vz ...`: LIGGGHTS 3.8.0's stream insertion through a planar mesh face.
//! Every K steps (K = L / (dt |v_n|), v_n the velocity's part along the face normal) it
//! inserts R K dt spheres (rounded by a draw) at random points of the face pushed back by a
//! random depth within the extruded volume behind it, overlapping nothing (`overlapcheck
//! yes`). Until a sphere reaches the face it is carried along the normal at v_n, forces and
//! torques zeroed (LIGGGHTS's release); on the step it crosses it gets `vel` and `omega`.
//!
//! The draws are LIGGGHTS's, in its order, so the same seeds insert the same spheres: the
//! fix's stream (seed S) rounds the count, draws each depth and, before each insertion when a
//! boundary is shrink-wrapped, the depths of the `ntry_mc` Monte Carlo points that measure how
//! much of the extruded volume lies in the box; the face's own stream (LIGGGHTS seeds every
//! mesh with 179424799) picks the triangle by area and the point in it; the distribution's
//! stream picks the templates ([`super::templates`]).

use super::insert_pack::{
    border_distance, draw_velocity, parse_vel, report_insertion, shrink_wrapped, Velocity,
};
use super::templates::{self, Batch};
use crate::context::{Step, View};
use crate::domain::Domain;
use crate::error::{Error, Result};
use crate::fix::mesh_surface::find_mesh;
use crate::fix::Fix;
use crate::input::words::{unknown, Args};
use crate::math::Vec3;
use crate::mesh::surface::MeshState;
use crate::random::RanPark;
use crate::restart::{Decoder, Encoder};
use crate::sim::Simulation;
use crate::state::State;
use std::collections::HashMap;

/// LIGGGHTS's seed of every mesh's random stream (a big prime).
const MESH_SEED: i32 = 179_424_799;
/// LIGGGHTS's FIX_INSERT_STREAM_TINY, against round-off in step counts.
const TINY: f64 = 1e-14;
/// LIGGGHTS's SMALL_TRIMESH: the tolerance of the point-in-triangle test.
const SMALL_TRIMESH: f64 = 1e-10;

/// An inserted sphere on its way to the face: where it was put, when, when it is released.
#[derive(Clone, Copy, Debug)]
struct Release {
    x0: Vec3,
    step: i64,
    release: i64,
    /// The velocity it gets when released, and the one it is carried at until then (v_n).
    vel: Vec3,
    carry: Vec3,
}

/// The insertion face: its triangles, their accumulated areas, its normal (along the
/// insertion velocity) and reference point (node 0 of triangle 0).
struct Face {
    triangles: Vec<[Vec3; 3]>,
    area_acc: Vec<f64>,
    normal: Vec3,
    p_ref: Vec3,
}

impl Face {
    fn new(st: &MeshState, v: Vec3, word: &crate::input::words::Word) -> Result<Face> {
        let m = &st.mesh;
        if m.is_empty() {
            return Err(word.err("the insertion face mesh has no triangles"));
        }
        let n0 = m.normal[0];
        if m.normal.iter().any(|n| n.dot(n0).abs() < 1.0 - 1e-10) {
            return Err(word.err("fix insert/stream requires a planar face for insertion"));
        }
        let mut area_acc = Vec::with_capacity(m.len());
        let mut sum = 0.0;
        for t in 0..m.len() {
            sum += m.area(t);
            area_acc.push(sum);
        }
        Ok(Face {
            triangles: m.nodes.clone(),
            area_acc,
            normal: if v.dot(n0) < 0.0 { n0 * -1.0 } else { n0 },
            p_ref: m.nodes[0][0],
        })
    }

    fn area(&self) -> f64 {
        *self.area_acc.last().unwrap()
    }

    /// LIGGGHTS searchElementByAreaAcc: the triangle whose accumulated area first reaches a.
    fn by_area(&self, a: f64, lo: usize, hi: usize) -> usize {
        let acc = &self.area_acc;
        if (lo < 1 || a > acc[lo - 1]) && a <= acc[lo] {
            return lo;
        }
        if (hi < 1 || a > acc[hi - 1]) && a <= acc[hi] {
            return hi;
        }
        let mid = (lo + hi) / 2;
        if a > acc[mid] {
            self.by_area(a, mid, hi)
        } else {
            self.by_area(a, lo, mid)
        }
    }

    /// LIGGGHTS generateRandomOwnedGhost: a triangle by area, then a uniform point in it.
    fn random_point(&self, random: &mut RanPark) -> Vec3 {
        let r = random.uniform() * self.area();
        let t = self.by_area(r, 0, self.triangles.len() - 1);
        let (mut u, mut v);
        loop {
            u = random.uniform();
            v = random.uniform();
            if u + v <= 1.0 {
                break;
            }
        }
        let p = self.triangles[t];
        p[0] * (1.0 - u - v) + p[1] * v + p[2] * u
    }

    /// LIGGGHTS isInElement over all triangles (barycentric test within SMALL_TRIMESH).
    fn contains(&self, x: Vec3) -> bool {
        self.triangles.iter().any(|p| {
            let (v0, v1, v2) = (p[2] - p[0], p[1] - p[0], x - p[0]);
            let (d00, d01, d02) = (v0.dot(v0), v0.dot(v1), v0.dot(v2));
            let (d11, d12) = (v1.dot(v1), v1.dot(v2));
            let inv = 1.0 / (d00 * d11 - d01 * d01);
            let u = (d11 * d02 - d01 * d12) * inv;
            let v = (d00 * d12 - d01 * d02) * inv;
            u > -SMALL_TRIMESH && v > -SMALL_TRIMESH && u + v < 1.0 + SMALL_TRIMESH
        })
    }
}

pub struct InsertStream {
    id: String,
    group: u32,
    distribution: String,
    face: Face,
    /// Total to insert (`nparticles`, or `mass` over the expected mass).
    ninsert: usize,
    /// Spheres per insertion (fractional; rounded by a draw).
    per_insertion: f64,
    every: i64,
    next: Option<i64>,
    extrude: f64,
    max_attempt: usize,
    overlap_check: bool,
    exact: bool,
    vel: Velocity,
    /// The velocity's part along the face normal, at which inserted spheres are carried.
    v_normal: Vec3,
    omega: Vec3,
    ntry_mc: usize,
    /// The Monte Carlo fraction of the extruded volume inside the box (None: to measure).
    fraction: Option<f64>,
    verbose: bool,
    /// The largest template radius (LIGGGHTS maxrad).
    max_radius: f64,
    random: RanPark,
    face_random: RanPark,
    /// Spheres not yet released, by atom ID.
    releases: HashMap<i64, Release>,
    ninserted: usize,
    mass_inserted: f64,
}

const KEYWORDS: &[&str] = &[
    "distributiontemplate",
    "maxattempt",
    "nparticles",
    "mass",
    "particlerate",
    "massrate",
    "insert_every",
    "start",
    "overlapcheck",
    "all_in",
    "random_distribute",
    "verbose",
    "vel",
    "omega",
    "insertion_face",
    "extrude_length",
    "duration",
    "parallel",
    "ntry_mc",
];

impl InsertStream {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        sim.state.require_box(&args.command().name)?;
        args.choice("keyword", &["seed"])?;
        let seed = templates::seed(args, "seed")?;
        let (mut dist_word, mut face_word) = (None, None);
        let (mut nparticles, mut mass, mut nrate, mut mrate) = (None, None, None, None);
        let (mut every, mut extrude, mut duration) = (None, None, None);
        let mut next = sim.state.step + 1;
        let (mut max_attempt, mut overlap_check, mut exact) = (50, true, true);
        let (mut vel, mut omega) = (Velocity::Constant(Vec3::ZERO), Vec3::ZERO);
        let (mut ntry_mc, mut verbose) = (100_000, true);
        while let Some(kw) = args.next_keyword() {
            match kw.as_str() {
                "distributiontemplate" => dist_word = Some(args.word("distribution ID")?),
                "maxattempt" => max_attempt = args.usize("maxattempt")?,
                "nparticles" => nparticles = Some(args.usize("nparticles")?),
                "mass" => mass = Some(args.positive("mass")?),
                "particlerate" => nrate = Some(args.positive("particlerate")?),
                "massrate" => mrate = Some(args.positive("massrate")?),
                "insert_every" => every = Some(args.usize("insert_every")? as i64),
                "start" => {
                    let w = args.peek().cloned();
                    next = args.i64("start step")?;
                    if next < sim.state.step + 1 {
                        return Err(w
                            .unwrap()
                            .err("'start' step can not be before the next step"));
                    }
                }
                "overlapcheck" => overlap_check = args.yes_no("overlapcheck")?,
                "all_in" => {
                    let w = args.peek().cloned();
                    if args.yes_no("all_in")? {
                        return Err(w.unwrap().err(
                            "all_in yes needs a fix mesh/surface/planar face, which csh-dem does not have",
                        ));
                    }
                }
                "random_distribute" => {
                    exact = args
                        .choice("random_distribute", &["exact", "uncorrelated"])?
                        .as_str()
                        == "exact"
                }
                "verbose" => verbose = args.yes_no("verbose")?,
                "vel" => vel = parse_vel(args)?,
                "omega" => {
                    args.choice("omega style", &["constant"])?;
                    omega = Vec3::new(args.f64("wx")?, args.f64("wy")?, args.f64("wz")?);
                }
                "insertion_face" => face_word = Some(args.word("insertion face mesh ID")?),
                "extrude_length" => extrude = Some(args.positive("extrude_length")?),
                "duration" => duration = Some(args.usize("duration")? as i64),
                // one shared-memory domain: nothing to distribute
                "parallel" => {
                    args.yes_no("parallel")?;
                }
                "ntry_mc" => {
                    let w = args.peek().cloned();
                    ntry_mc = args.usize("ntry_mc")?;
                    if ntry_mc < 1000 {
                        return Err(w.unwrap().err("ntry_mc must be at least 1000"));
                    }
                }
                _ => return Err(unknown(kw, "fix insert/stream keyword", KEYWORDS)),
            }
        }
        let dw = dist_word.ok_or_else(|| args.missing("distributiontemplate ID"))?;
        let view = sim.view();
        let dist = templates::distribution(&view, &dw.text).map_err(|e| dw.err(e.msg))?;
        let fw = face_word.ok_or_else(|| args.missing("insertion_face MESH-ID"))?;
        let v_insert = match vel {
            Velocity::Constant(v) | Velocity::Uniform(v, _) | Velocity::Gaussian(v, _) => v,
        };
        let face = Face::new(find_mesh(&sim.state.meshes, fw)?, v_insert, fw)?;
        let v_normal = face.normal * v_insert.dot(face.normal);
        if v_normal.norm() < 1e-3 {
            return Err(fw.err("the insertion velocity projected on the face normal is < 1e-3"));
        }
        let missing = |what| Error::new(format!("fix {id} insert/stream: {what}"));
        let dt = sim.state.dt;
        let vn = v_normal.norm();
        let max_radius = dist.max_radius();
        let (every, extrude) = match (every, extrude) {
            (None, Some(l)) => {
                if duration.is_some() {
                    return Err(missing("give either 'extrude_length' or 'duration'"));
                }
                if l < 3.0 * max_radius && overlap_check {
                    return Err(missing("'extrude_length' is too small"));
                }
                let k = ((l + TINY) / (dt * vn)) as i64;
                if k == 0 {
                    return Err(missing(
                        "insertion velocity too high or extrude_length too low",
                    ));
                }
                (k, l)
            }
            (Some(k), None) => {
                if k < 1 {
                    return Err(missing("'insert_every' must be > 0"));
                }
                let d = duration.unwrap_or(k);
                if d > k {
                    return Err(missing("'duration' > 'insert_every' is not allowed"));
                }
                let l = d as f64 * dt * vn;
                if l < 2.0 * max_radius {
                    return Err(missing("'insert_every' or 'vel' is too small"));
                }
                (k, l)
            }
            _ => {
                return Err(missing(
                    "give exactly one of 'insert_every' and 'extrude_length'",
                ))
            }
        };
        let ninsert = match (nparticles, mass) {
            (Some(n), None) => n,
            (None, Some(m)) => ((m + TINY) / dist.mass_expect()) as usize,
            _ => return Err(missing("give exactly one of 'nparticles' and 'mass'")),
        };
        let rate = match (nrate, mrate) {
            (Some(r), None) => r,
            (None, Some(m)) => m / dist.mass_expect(),
            _ => return Err(missing("give exactly one of 'particlerate' and 'massrate'")),
        };
        Ok(InsertStream {
            id,
            group,
            distribution: dw.text.clone(),
            face,
            ninsert,
            per_insertion: rate * every as f64 * dt,
            every,
            next: (ninsert > 0).then_some(next),
            extrude,
            max_attempt,
            overlap_check,
            exact,
            vel,
            v_normal,
            omega,
            ntry_mc,
            fraction: None,
            verbose,
            max_radius,
            random: RanPark::new(seed),
            face_random: RanPark::new(MESH_SEED),
            releases: HashMap::new(),
            ninserted: 0,
            mass_inserted: 0.0,
        })
    }

    /// LIGGGHTS is_in_subdomain (one domain: the box, half open).
    fn in_box(domain: &Domain, x: Vec3) -> bool {
        (0..3).all(|d| x[d] >= domain.lo[d] && x[d] < domain.hi[d])
    }

    /// LIGGGHTS calc_ins_fraction: the share of `ntry_mc` random points of the extruded
    /// volume that lie in the box.
    fn measure_fraction(&mut self, domain: &Domain) -> Result<f64> {
        let mut hits = 0usize;
        for _ in 0..self.ntry_mc {
            let p = self.face.random_point(&mut self.face_random);
            let x = p - self.face.normal * (self.random.uniform() * self.extrude);
            if Self::in_box(domain, x) {
                hits += 1;
            }
        }
        let f = hits as f64 / self.ntry_mc as f64;
        if !(0.9..=1.1).contains(&f) {
            return Err(Error::new(format!(
                "fix {} insert/stream: the extruded insertion face lies outside the box ({:.1} % inside)",
                self.id,
                100.0 * f
            )));
        }
        Ok(f)
    }

    /// LIGGGHTS generate_random: a point of the face pushed back by a random depth.
    fn random_position(&mut self, r: f64) -> Vec3 {
        let p = self.face.random_point(&mut self.face_random);
        let depth = if self.overlap_check {
            self.random.uniform() * self.extrude + r
        } else {
            self.random.uniform() * (self.extrude - 2.0 * r) + r
        };
        p - self.face.normal * depth
    }

    /// LIGGGHTS is_nearby: the spheres an inserted one may overlap, those just in front of
    /// the face or behind it within the extrusion, whose projection falls on the face.
    fn nearby(&self, x: Vec3) -> bool {
        let n = self.face.normal;
        let dist = (x - self.face.p_ref).dot(n);
        if dist > self.max_radius || dist < -(self.extrude + 3.0 * self.max_radius) {
            return false;
        }
        self.face.contains(x - n * dist)
    }

    /// Places the batch (LIGGGHTS x_v_omega): each sphere at the first drawn position in the
    /// box, far enough from its faces, that overlaps nothing, while the attempts last.
    fn place(&mut self, sim: &State, batch: &Batch) -> Vec<Vec3> {
        let n = batch.len();
        let max_try = n * self.max_attempt;
        let mut placed = Vec::with_capacity(n);
        let mut ntry = 0;
        if !self.overlap_check {
            for t in batch {
                let mut x;
                loop {
                    x = self.random_position(t.radius);
                    ntry += 1;
                    if ntry >= max_try || Self::in_box(&sim.domain, x) {
                        break;
                    }
                }
                if ntry < max_try {
                    placed.push(x);
                }
            }
            return placed;
        }
        let mut near: Vec<(Vec3, f64)> = (0..sim.atoms.len())
            .filter(|&i| self.nearby(sim.atoms.x[i]))
            .map(|i| (sim.atoms.x[i], sim.atoms.radius[i]))
            .collect();
        while ntry < max_try && placed.len() < n {
            let r = batch[placed.len()].radius;
            let mut done = false;
            while !done && ntry < max_try {
                let mut x;
                loop {
                    x = self.random_position(r);
                    ntry += 1;
                    let fits = Self::in_box(&sim.domain, x) && border_distance(&sim.domain, x) >= r;
                    if ntry >= max_try || fits {
                        break;
                    }
                }
                if ntry >= max_try {
                    break;
                }
                let clear = near.iter().all(|&(xn, rn)| {
                    let s = r + rn;
                    (x - xn).norm2() > s * s
                });
                if clear {
                    near.push((x, r));
                    placed.push(x);
                    done = true;
                }
            }
        }
        placed
    }

    fn insert(&mut self, sim: &mut Step) -> Result<()> {
        self.next = None;
        let mut count = (self.per_insertion + self.random.uniform()) as usize;
        count = count.min(self.ninsert - self.ninserted);
        let exact = self.exact || self.ninserted + count >= self.ninsert;
        if self.fraction.is_none() || shrink_wrapped(&sim.state.domain) {
            self.fraction = Some(self.measure_fraction(&sim.state.domain)?);
        }
        // LIGGGHTS distribute_ninsert_this: an uncorrelated batch takes the box's share of
        // the extruded volume, int(fraction n + u)
        if !exact {
            count = (self.fraction.unwrap() * count as f64 + self.random.uniform()) as usize;
        }
        let batch = templates::distribution(&sim.view(), &self.distribution)?.batch(count, exact);
        let placed = self.place(sim.state, &batch);
        let mut tag = sim.state.atoms.max_tag();
        let mut mass = 0.0;
        let n = self.face.normal;
        let vn = self.v_normal.norm();
        for (t, &x) in batch.iter().zip(&placed) {
            tag += 1;
            let i = sim.state.atoms.push(tag, t.itype, x, t.radius, t.mass());
            sim.state.atoms.mask[i] = 1 | t.group | self.group;
            sim.state.atoms.v[i] = self.v_normal;
            mass += t.mass();
            let dist = (self.face.p_ref - x).dot(n);
            let steps = ((dist + TINY) / (vn * sim.state.dt)) as i64;
            let vel = draw_velocity(&self.vel, &mut self.random);
            self.releases.insert(
                tag,
                Release {
                    x0: x,
                    step: sim.state.step,
                    release: sim.state.step + steps,
                    vel,
                    carry: self.v_normal,
                },
            );
        }
        self.ninserted += placed.len();
        self.mass_inserted += mass;
        let done = (placed.len(), mass, self.ninserted, self.mass_inserted);
        report_insertion(sim, &self.id, self.verbose, done, batch.len());
        if self.ninserted < self.ninsert {
            self.next = Some(sim.state.step + self.every);
        }
        Ok(())
    }
}

impl Fix for InsertStream {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "insert/stream"
    }
    fn next_reneighbor(&self) -> Option<i64> {
        self.next
    }
    /// The next insertion, and each carried sphere's insertion and release steps, move with
    /// the step number, so the carriage goes on along its line. (LIGGGHTS 3.8.0 also restarts
    /// each carried sphere's line at its current position while keeping the steps elapsed:
    /// the spheres jump ahead by v_n times the time they were carried, docs/liggghts.md.)
    fn reset_timestep(&mut self, new: i64, old: i64) {
        let shift = new - old;
        self.next = self.next.map(|s| s + shift);
        for r in self.releases.values_mut() {
            r.step += shift;
            r.release += shift;
        }
    }
    fn pre_exchange(&mut self, sim: &mut Step) -> Result<()> {
        if self.next == Some(sim.state.step) {
            self.insert(sim)?;
        }
        Ok(())
    }
    /// LIGGGHTS's release: spheres behind the face move at v_n on a straight line, forces
    /// and torques zeroed; on their release step they get `vel` and `omega`.
    fn end_of_step(&mut self, sim: &mut Step) -> Result<()> {
        if self.releases.is_empty() {
            return Ok(());
        }
        let step = sim.state.step;
        let dt = sim.state.dt;
        let a = &mut sim.state.atoms;
        let (omega, group) = (self.omega, self.group);
        self.releases.retain(|&tag, r| {
            let Some(i) = a.index_of(tag) else {
                return false;
            };
            if a.mask[i] & group == 0 {
                return true;
            }
            if step > r.release {
                return false;
            }
            a.x[i] = r.x0 + r.carry * ((step - r.step) as f64 * dt);
            a.f[i] = Vec3::ZERO;
            a.torque[i] = Vec3::ZERO;
            if step == r.release {
                a.v[i] = r.vel;
                a.omega[i] = omega;
                false
            } else {
                a.v[i] = r.carry;
                a.omega[i] = Vec3::ZERO;
                true
            }
        });
        Ok(())
    }
    /// `f_ID[1]`, `f_ID[2]`: spheres and mass inserted so far.
    fn value(&self, _sim: &View, index: &[usize]) -> Option<f64> {
        match index {
            [1] => Some(self.ninserted as f64),
            [2] => Some(self.mass_inserted),
            _ => None,
        }
    }
    /// The insertion state (as LIGGGHTS's restart: streams, schedule, counts, and the spheres
    /// not yet released). The distribution's stream is the distribution fix's.
    fn write_restart(&self, _sim: &View, out: &mut Encoder) -> Result<bool> {
        out.i64(self.random.state() as i64);
        out.i64(self.face_random.state() as i64);
        out.i64(self.next.unwrap_or(-1));
        out.usize(self.ninserted);
        out.f64(self.mass_inserted);
        out.f64(self.fraction.unwrap_or(-1.0));
        let mut tags: Vec<&i64> = self.releases.keys().collect();
        tags.sort_unstable();
        out.usize(tags.len());
        for tag in tags {
            let r = &self.releases[tag];
            out.i64(*tag);
            out.vec3(r.x0);
            out.i64(r.step);
            out.i64(r.release);
            out.vec3(r.vel);
            out.vec3(r.carry);
        }
        Ok(true)
    }
    fn read_restart(&mut self, _sim: &View, inp: &mut Decoder) -> Result<()> {
        let seed = |v: i64, inp: &Decoder| {
            i32::try_from(v)
                .ok()
                .filter(|&s| s > 0)
                .ok_or_else(|| inp.error(format!("bad random state {v}")))
        };
        let (a, b) = (inp.i64()?, inp.i64()?);
        self.random.reset(seed(a, inp)?);
        self.face_random.reset(seed(b, inp)?);
        let next = inp.i64()?;
        self.next = (next >= 0).then_some(next);
        self.ninserted = inp.usize()?;
        self.mass_inserted = inp.f64()?;
        let f = inp.f64()?;
        self.fraction = (f >= 0.0).then_some(f);
        self.releases.clear();
        for _ in 0..inp.usize()? {
            let tag = inp.i64()?;
            let r = Release {
                x0: inp.vec3()?,
                step: inp.i64()?,
                release: inp.i64()?,
                vel: inp.vec3()?,
                carry: inp.vec3()?,
            };
            self.releases.insert(tag, r);
        }
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
