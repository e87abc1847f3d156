//! `fix ID group insert/pack seed S distributiontemplate D ... region R (volumefraction_region
//! F | particles_in_region N | mass_in_region M) insert_every (K | once) ...`: LIGGGHTS 3.8.0's
//! insertion that tops a region up to a target. On its steps (the step after its definition,
//! then every K) it counts what is already in the region, inserts the missing spheres at
//! random points that overlap nothing (`overlapcheck yes`), inside the region by their radius
//! (`all_in yes`), with the velocity `vel`, and adds them to its group.
//!
//! The draws are LIGGGHTS's, in its order, so the same seeds insert the same spheres:
//! the fix's own stream (seed S) rounds the target count (volume and mass targets) and draws
//! random velocities; the region's stream (seed S + 12) first estimates the region volume by
//! Monte Carlo (`ntry_mc` points, again before each insertion when a boundary is
//! shrink-wrapped, as LIGGGHTS's box_change does), then draws the positions; the
//! distribution's stream picks the templates ([`super::templates`]).
//!
//! `fix ID group insert/rate/region seed S distributiontemplate D (nparticles N|INF | mass
//! M|INF) (particlerate R | massrate R) insert_every K region R ...` (LIGGGHTS's subclass of
//! insert/pack) samples and checks overlaps the same way, but inserts int(R K dt + u) spheres
//! each time (u from the fix's stream), capped at what is left of N (or of M over the expected
//! mass), until the total is in.

use super::templates::{self, Batch, ParticleDistribution};
use crate::context::{Step, View};
use crate::domain::Domain;
use crate::error::{Error, Result};
use crate::fix::Fix;
use crate::input::words::{unknown, Args, Word};
use crate::math::Vec3;
use crate::random::RanPark;
use crate::region::{Region, Shape};
use crate::sim::Simulation;
use std::f64::consts::PI;

/// LIGGGHTS's SEED_OFFSET: the region's stream is seeded with the fix's seed plus this.
const REGION_SEED_OFFSET: i32 = 12;

/// The target the region is topped up to.
#[derive(Clone, Copy, Debug)]
enum Target {
    VolumeFraction(f64),
    Particles(usize),
    Mass(f64),
}

/// How many to insert each time: insert/pack's fill target, or insert/rate/region's rate.
#[derive(Clone, Copy, Debug)]
enum Count {
    Fill(Target),
    Rate(Rate),
}

/// A number of spheres or a mass of them (`nparticles`/`mass`, `particlerate`/`massrate`).
#[derive(Clone, Copy, Debug)]
enum Amount {
    Particles(f64),
    Mass(f64),
}

/// insert/rate/region's schedule. The totals become counts in the first run's setup (as
/// LIGGGHTS's calc_insertion_properties), from the distribution's expected mass and dt.
#[derive(Clone, Copy, Debug)]
struct Rate {
    /// None: `INF`, insert for ever.
    total: Option<Amount>,
    rate: Amount,
    /// Spheres to insert in all (None: INF) and per insertion, once set up.
    ninsert: Option<usize>,
    per_insertion: f64,
}

/// Velocities of inserted spheres: mean and (uniform half-width or gaussian sigma).
#[derive(Clone, Copy, Debug)]
pub(super) enum Velocity {
    Constant(Vec3),
    Uniform(Vec3, Vec3),
    Gaussian(Vec3, Vec3),
}

pub struct InsertPack {
    id: String,
    /// `insert/pack` or `insert/rate/region`.
    style: &'static str,
    group: u32,
    distribution: String,
    region: String,
    count: Count,
    /// Steps between insertions; 0 for `once`.
    every: i64,
    next: Option<i64>,
    max_attempt: usize,
    overlap_check: bool,
    all_in: bool,
    /// `random_distribute exact` (default): a batch has exactly the requested count.
    exact: bool,
    vel: Velocity,
    omega: Vec3,
    ntry_mc: usize,
    check_border: bool,
    warn_region: bool,
    verbose: bool,
    random: RanPark,
    region_random: RanPark,
    /// Monte Carlo volume of the region, None before the first run's setup.
    region_volume: Option<f64>,
    ninserted: usize,
    mass_inserted: f64,
}

impl InsertPack {
    pub fn parse(id: String, group: u32, sim: &Simulation, args: &mut Args) -> Result<Self> {
        Self::parse_style("insert/pack", id, group, sim, args)
    }

    pub fn parse_rate_region(
        id: String,
        group: u32,
        sim: &Simulation,
        args: &mut Args,
    ) -> Result<Self> {
        Self::parse_style("insert/rate/region", id, group, sim, args)
    }

    fn parse_style(
        style: &'static str,
        id: String,
        group: u32,
        sim: &Simulation,
        args: &mut Args,
    ) -> Result<Self> {
        sim.state.require_box(&args.command().name)?;
        let rate_style = style == "insert/rate/region";
        args.choice("keyword", &["seed"])?;
        let seed_word = args.peek().cloned();
        let seed = templates::seed(args, "seed")?;
        let mut f = InsertPack {
            id,
            style,
            group,
            distribution: String::new(),
            region: String::new(),
            count: Count::Fill(Target::Particles(0)),
            every: -1,
            next: Some(sim.state.step + 1),
            max_attempt: 50,
            overlap_check: true,
            all_in: false,
            exact: true,
            vel: Velocity::Constant(Vec3::ZERO),
            omega: Vec3::ZERO,
            ntry_mc: 100_000,
            check_border: true,
            warn_region: true,
            verbose: true,
            random: RanPark::new(seed),
            region_random: RanPark::new(seed + REGION_SEED_OFFSET),
            region_volume: None,
            ninserted: 0,
            mass_inserted: 0.0,
        };
        let mut targets = Vec::new();
        let mut region_word = None;
        let mut dist_word = None;
        let (mut totals, mut rates) = (Vec::new(), Vec::new());
        const RATE_KEYWORDS: &[&str] = &["nparticles", "mass", "particlerate", "massrate"];
        const TARGET_KEYWORDS: &[&str] = &[
            "volumefraction_region",
            "particles_in_region",
            "mass_in_region",
        ];
        const KEYWORDS: &[&str] = &[
            "distributiontemplate",
            "maxattempt",
            "insert_every",
            "every",
            "start",
            "overlapcheck",
            "all_in",
            "random_distribute",
            "verbose",
            "vel",
            "omega",
            "region",
            "ntry_mc",
            "warn_region",
            "check_dist_from_subdomain_border",
        ];
        while let Some(kw) = args.next_keyword() {
            let rate_kw = RATE_KEYWORDS.contains(&kw.as_str());
            let target_kw = TARGET_KEYWORDS.contains(&kw.as_str());
            if rate_kw && !rate_style {
                return Err(kw.err(
                    "insert/pack fills a region to a target; nparticles, mass, particlerate and massrate belong to insert/rate/region",
                ));
            }
            if target_kw && rate_style {
                return Err(kw.err(
                    "insert/rate/region inserts at a rate: a fill target has no effect (LIGGGHTS ignores it; remove it or use insert/pack)",
                ));
            }
            match kw.as_str() {
                "distributiontemplate" => dist_word = Some(args.word("distribution ID")?),
                "nparticles" | "mass" => {
                    let inf = args.peek().is_some_and(|w| w.as_str() == "INF");
                    let total = if inf {
                        args.next_word();
                        None
                    } else if kw.as_str() == "nparticles" {
                        let w = args.peek().cloned();
                        let n = args.usize("nparticles")?;
                        if n == 0 {
                            return Err(w.unwrap().err("nparticles must be > 0 (or INF)"));
                        }
                        Some(Amount::Particles(n as f64))
                    } else {
                        Some(Amount::Mass(args.positive("mass")?))
                    };
                    totals.push((kw, total));
                }
                "particlerate" => {
                    rates.push((kw, Amount::Particles(args.positive("particlerate")?)))
                }
                "massrate" => rates.push((kw, Amount::Mass(args.positive("massrate")?))),
                "maxattempt" => f.max_attempt = args.usize("maxattempt")?,
                "insert_every" | "every" => {
                    if args.peek().is_some_and(|w| w.as_str() == "once") {
                        let w = args.next_word().unwrap();
                        if rate_style {
                            return Err(w.err("'once' is not allowed with a rate (as LIGGGHTS)"));
                        }
                        f.every = 0;
                    } else {
                        f.every = args.usize("insert_every")? as i64;
                    }
                }
                "start" => {
                    let w = args.peek().cloned();
                    let s = args.i64("start step")?;
                    if s < sim.state.step + 1 {
                        return Err(w
                            .unwrap()
                            .err("'start' step can not be before the next step"));
                    }
                    f.next = Some(s);
                }
                "overlapcheck" => f.overlap_check = args.yes_no("overlapcheck")?,
                "all_in" => f.all_in = args.yes_no("all_in")?,
                "random_distribute" => {
                    f.exact = args
                        .choice("random_distribute", &["exact", "uncorrelated"])?
                        .as_str()
                        == "exact"
                }
                "verbose" => f.verbose = args.yes_no("verbose")?,
                "vel" => f.vel = parse_vel(args)?,
                "omega" => {
                    args.choice("omega style", &["constant"])?;
                    f.omega = Vec3::new(args.f64("wx")?, args.f64("wy")?, args.f64("wz")?);
                }
                "region" => region_word = Some(args.word("region ID")?),
                "volumefraction_region" => {
                    let v = args.f64("volumefraction_region")?;
                    if !(0.0..=1.0).contains(&v) {
                        return Err(kw.err("volumefraction_region must be within 0..1"));
                    }
                    targets.push((kw, Target::VolumeFraction(v)));
                }
                "particles_in_region" => {
                    let n = args.usize("particles_in_region")?;
                    targets.push((kw, Target::Particles(n)));
                }
                "mass_in_region" => {
                    targets.push((kw, Target::Mass(args.positive("mass_in_region")?)))
                }
                "ntry_mc" => {
                    let w = args.peek().cloned();
                    f.ntry_mc = args.usize("ntry_mc")?;
                    if f.ntry_mc < 1000 {
                        return Err(w.unwrap().err("ntry_mc must be at least 1000"));
                    }
                }
                "warn_region" => f.warn_region = args.yes_no("warn_region")?,
                "check_dist_from_subdomain_border" => {
                    f.check_border = args.yes_no("check_dist_from_subdomain_border")?
                }
                _ => {
                    let own = if rate_style {
                        RATE_KEYWORDS
                    } else {
                        TARGET_KEYWORDS
                    };
                    let list: Vec<&str> = KEYWORDS.iter().chain(own).copied().collect();
                    return Err(unknown(kw, &format!("fix {style} keyword"), &list));
                }
            }
        }
        let dw = dist_word.ok_or_else(|| args.missing("distributiontemplate ID"))?;
        let view = sim.view();
        let dist = templates::distribution(&view, &dw.text).map_err(|e| dw.err(e.msg))?;
        f.distribution = dw.text.clone();
        let mut seeds = vec![seed, dist.seed];
        seeds.extend(dist.templates.iter().map(|t| t.seed));
        seeds.sort_unstable();
        if seeds.windows(2).any(|p| p[0] == p[1]) {
            return Err(seed_word.unwrap().err(
                "the seeds of this fix, of its distribution and of the distribution's templates must all differ (as LIGGGHTS requires)",
            ));
        }
        let rw = region_word.ok_or_else(|| args.missing("region ID"))?;
        let reg = &sim.state.regions[sim.state.region_index(rw)?];
        check_region(reg, rw)?;
        f.region = rw.text.clone();
        if f.every < 0 {
            return Err(args.missing("insert_every"));
        }
        f.count = if rate_style {
            Count::Rate(rate(&totals, &rates, args)?)
        } else {
            Count::Fill(fill_target(&targets, args)?)
        };
        if f.all_in {
            let (lo, hi) = reg.bounding_box().unwrap();
            if (0..3).any(|d| hi[d] - lo[d] < 2.0 * dist.max_radius()) {
                return Err(
                    rw.err("the region is smaller than twice the sphere radius (all_in yes)")
                );
            }
        }
        Ok(f)
    }
}

/// insert/pack's target: exactly one, and a particle count above 0.
fn fill_target(targets: &[(&Word, Target)], args: &Args) -> Result<Target> {
    let target = match targets {
        [(_, t)] => *t,
        [] => {
            return Err(args.missing("volumefraction_region, particles_in_region or mass_in_region"))
        }
        [_, (w, _), ..] => return Err(w.err(
            "define exactly one of volumefraction_region, particles_in_region and mass_in_region",
        )),
    };
    if let Target::Particles(0) = target {
        return Err(args.missing("particles_in_region > 0"));
    }
    Ok(target)
}

/// insert/rate/region's schedule: exactly one total and one rate.
fn rate(
    totals: &[(&Word, Option<Amount>)],
    rates: &[(&Word, Amount)],
    args: &Args,
) -> Result<Rate> {
    let total = match totals {
        [(_, t)] => *t,
        [] => return Err(args.missing("nparticles or mass")),
        [_, (w, _), ..] => return Err(w.err("define only one of nparticles and mass")),
    };
    let rate = match rates {
        [(_, r)] => *r,
        [] => return Err(args.missing("particlerate or massrate")),
        [_, (w, _), ..] => return Err(w.err("define only one of particlerate and massrate")),
    };
    Ok(Rate {
        total,
        rate,
        ninsert: None,
        per_insertion: 0.0,
    })
}

pub(super) fn parse_vel(args: &mut Args) -> Result<Velocity> {
    let style = args.choice("vel style", &["constant", "uniform", "gaussian"])?;
    let mut v3 = |what: &str| -> Result<Vec3> {
        Ok(Vec3::new(
            args.f64(&format!("v{what}x"))?,
            args.f64(&format!("v{what}y"))?,
            args.f64(&format!("v{what}z"))?,
        ))
    };
    let mean = v3("")?;
    Ok(match style.as_str() {
        "constant" => Velocity::Constant(mean),
        "uniform" => Velocity::Uniform(mean, v3("d")?),
        _ => Velocity::Gaussian(mean, v3("d")?),
    })
}

/// After an insertion of `n` spheres of `mass` (`total`, `total_mass` so far) out of
/// `requested`: LIGGGHTS's report (`verbose`) and warning, and the neighbor list rebuilt.
pub(super) fn report_insertion(
    sim: &mut Step,
    id: &str,
    verbose: bool,
    (n, mass, total, total_mass): (usize, f64, usize, f64),
    requested: usize,
) {
    if n > 0 {
        sim.list.valid = false;
        if verbose {
            let e = |m: f64| crate::printf::format_number("%e", m).unwrap_or_default();
            sim.screen.line(&format!(
                "INFO: Particle insertion {id}: inserted {n} particle templates (mass {}) at step {}\n - a total of {total} particle templates (mass {}) inserted so far.",
                e(mass), sim.state.step, e(total_mass)
            ));
        }
    }
    if n < requested {
        sim.screen
            .line("WARNING: Particle insertion: Less insertions than requested");
    }
}

/// Distance from x to the nearest box face (LIGGGHTS `dist_subbox_borders`).
pub(super) fn border_distance(domain: &Domain, x: Vec3) -> f64 {
    (0..3)
        .flat_map(|d| [(domain.lo[d] - x[d]).abs(), (domain.hi[d] - x[d]).abs()])
        .fold(f64::INFINITY, f64::min)
}

/// LIGGGHTS's box_change: a shrink-wrapped boundary.
pub(super) fn shrink_wrapped(domain: &Domain) -> bool {
    use crate::domain::Boundary::{Shrink, ShrinkMin};
    domain
        .boundary
        .iter()
        .flatten()
        .any(|&b| b == Shrink || b == ShrinkMin)
}

/// LIGGGHTS generate_random_velocity: the mean, plus a draw per component unless constant.
pub(super) fn draw_velocity(vel: &Velocity, random: &mut RanPark) -> Vec3 {
    match *vel {
        Velocity::Constant(v) => v,
        Velocity::Uniform(v, dv) => {
            let mut out = v;
            for d in 0..3 {
                out[d] += dv[d] * 2.0 * (random.uniform() - 0.5);
            }
            out
        }
        Velocity::Gaussian(v, dv) => {
            let mut out = v;
            for d in 0..3 {
                out[d] += dv[d] * random.gaussian();
            }
            out
        }
    }
}

/// csh-dem inserts into static block and cylinder regions (those LIGGGHTS's tutorials use),
/// where it has LIGGGHTS's inner-surface distance exactly.
fn check_region(reg: &Region, w: &Word) -> Result<()> {
    let ok = matches!(reg.shape, Shape::Block { .. } | Shape::Cylinder { .. })
        && !reg.is_dynamic()
        && !reg.is_open()
        && reg.bounding_box().is_some();
    if ok {
        Ok(())
    } else {
        Err(w.err("the insertion region must be a static closed block or cylinder with side in"))
    }
}

/// LIGGGHTS `match_cut` for a point inside: is x closer than `cut` to the inner surface?
fn near_surface(shape: &Shape, x: Vec3, cut: f64) -> bool {
    match *shape {
        Shape::Block { lo, hi } => (0..3).any(|d| x[d] - lo[d] < cut || hi[d] - x[d] < cut),
        Shape::Cylinder {
            axis,
            c1,
            c2,
            radius,
            lo,
            hi,
        } => {
            let (p1, p2) = crate::region::perp(axis);
            let (d1, d2) = (x[p1] - c1, x[p2] - c2);
            let r = (d1 * d1 + d2 * d2).sqrt();
            (radius - r < cut && r > 0.0) || x[axis] - lo < cut || hi - x[axis] < cut
        }
        _ => unreachable!("check_region admits blocks and cylinders"),
    }
}

/// Closed-box membership (LIGGGHTS `is_in_domain`).
fn in_box(sim: &View, x: Vec3) -> bool {
    (0..3).all(|d| x[d] >= sim.state.domain.lo[d] && x[d] <= sim.state.domain.hi[d])
}

impl InsertPack {
    fn region<'a>(&self, sim: &'a View<'a>) -> Result<&'a Region> {
        sim.state
            .regions
            .iter()
            .find(|r| r.name == self.region)
            .ok_or_else(|| {
                Error::new(format!(
                    "fix {} {}: region '{}' was deleted",
                    self.id, self.style, self.region
                ))
            })
    }

    /// LIGGGHTS `volume_mc`: the fraction of `ntry_mc` random points of the region's extent
    /// that fall in the box and the region, times the extent's volume.
    fn volume_mc(&mut self, sim: &View, reg: &Region) -> Result<f64> {
        let (lo, hi) = reg.bounding_box().unwrap();
        let mut hits = 0usize;
        for _ in 0..self.ntry_mc {
            let mut x = Vec3::ZERO;
            for d in 0..3 {
                x[d] = lo[d] + self.region_random.uniform() * (hi[d] - lo[d]);
            }
            if in_box(sim, x) && reg.contains(x) {
                hits += 1;
            }
        }
        if hits == 0 {
            return Err(Error::new(format!(
                "fix {} {}: the region volume is 0 inside the box (Monte Carlo)",
                self.id, self.style
            )));
        }
        let extent = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
        Ok(hits as f64 / self.ntry_mc as f64 * extent)
    }

    /// The number to insert now, and the fraction of the target already met.
    fn missing(&mut self, sim: &View, reg: &Region, dist: &ParticleDistribution) -> (usize, f64) {
        let (mut n, mut volume, mut mass) = (0usize, 0.0, 0.0);
        let four_pi_3 = 4.0 * PI / 3.0;
        let a = &sim.state.atoms;
        for i in 0..a.len() {
            if reg.contains(a.x[i]) {
                n += 1;
                volume += four_pi_3 * a.radius[i] * a.radius[i] * a.radius[i];
                mass += a.rmass[i];
            }
        }
        let region_volume = self.region_volume.unwrap();
        let Count::Fill(target) = self.count else {
            unreachable!("insert/rate/region counts by its rate")
        };
        let (count, ratio) = match target {
            Target::VolumeFraction(f) => (
                ((f * region_volume - volume) / dist.volume_expect() + self.random.uniform())
                    as i64,
                volume / (f * region_volume),
            ),
            Target::Particles(t) => (t as i64 - n as i64, n as f64 / t as f64),
            Target::Mass(m) => (
                ((m - mass) / dist.mass_expect() + self.random.uniform()) as i64,
                mass / m,
            ),
        };
        (count.max(0) as usize, ratio.clamp(0.0, 1.0))
    }

    fn velocity(&mut self) -> Vec3 {
        draw_velocity(&self.vel, &mut self.random)
    }

    /// A random point of the region (LIGGGHTS `generate_random[_shrinkby_cut]`), drawn in
    /// the region's extent clipped to the box.
    fn random_point(&mut self, sim: &View, reg: &Region, cut: Option<f64>) -> Vec3 {
        let (elo, ehi) = reg.bounding_box().unwrap();
        let mut lo = Vec3::ZERO;
        let mut span = Vec3::ZERO;
        for d in 0..3 {
            lo[d] = elo[d].max(sim.state.domain.lo[d]);
            span[d] = ehi[d].min(sim.state.domain.hi[d]) - lo[d];
        }
        loop {
            let mut x = Vec3::ZERO;
            for d in 0..3 {
                x[d] = lo[d] + self.region_random.uniform() * span[d];
            }
            if reg.contains(x) && cut.is_none_or(|c| !near_surface(&reg.shape, x, c)) {
                return x;
            }
        }
    }

    /// Places the batch: each sphere at the first drawn point that overlaps nothing, while
    /// the attempts last. Returns (position, velocity) of the placed ones, in batch order.
    fn place(&mut self, sim: &View, reg: &Region, batch: &Batch, ratio: f64) -> Vec<(Vec3, Vec3)> {
        let n = batch.len();
        let mut placed: Vec<(Vec3, Vec3)> = Vec::with_capacity(n);
        if !self.overlap_check {
            for t in batch {
                let x = self.random_point(sim, reg, self.all_in.then_some(t.radius));
                let v = self.velocity();
                placed.push((x, v));
            }
            return placed;
        }
        let mut near: Vec<(Vec3, f64)> = (0..sim.state.atoms.len())
            .map(|i| (sim.state.atoms.x[i], sim.state.atoms.radius[i]))
            .collect();
        let max_try = if ratio >= 1.0 {
            n * self.max_attempt
        } else {
            ((n * self.max_attempt) as f64 / (1.0 - ratio)) as usize
        };
        let mut ntry = 0;
        while ntry < max_try && placed.len() < n {
            let r = batch[placed.len()].radius;
            let mut done = false;
            while !done && ntry < max_try {
                let mut x;
                loop {
                    x = self.random_point(sim, reg, self.all_in.then_some(r));
                    ntry += 1;
                    if !(self.check_border
                        && ntry < max_try
                        && border_distance(&sim.state.domain, x) < r)
                    {
                        break;
                    }
                }
                if ntry == max_try {
                    break;
                }
                let v = self.velocity();
                let clear = near.iter().all(|&(xn, rn)| {
                    let s = r + rn;
                    (x - xn).norm2() > s * s
                });
                if clear {
                    near.push((x, r));
                    placed.push((x, v));
                    done = true;
                }
            }
        }
        placed
    }

    fn insert(&mut self, sim: &mut Step) -> Result<()> {
        let reg = self.region(&sim.view())?.clone();
        if self.warn_region && Self::outside_fixed_box(&sim.view(), &reg) {
            return Err(Error::new(format!(
                "fix {} {}: the insertion region extends outside the box and a boundary is fixed (as LIGGGHTS, use non-fixed boundaries or warn_region no)",
                self.id, self.style
            )));
        }
        let (count, ratio) = match self.count {
            Count::Fill(_) => {
                let view = sim.view();
                let dist = templates::distribution(&view, &self.distribution)?;
                self.missing(&view, &reg, dist)
            }
            // LIGGGHTS's calc_maxtry for a rate: n maxattempt, as for an empty region
            Count::Rate(rate) => (self.rate_count(&rate), 0.0),
        };
        // LIGGGHTS distribute_ninsert_this: an uncorrelated batch takes this domain's share,
        // int(fraction n + u), with one domain holding the whole region (fraction 1)
        let count = if self.exact {
            count
        } else {
            (count as f64 + self.random.uniform()) as usize
        };
        if shrink_wrapped(&sim.state.domain) {
            // LIGGGHTS re-estimates the volume of a region in a changing box before each insertion
            self.region_volume = Some(self.volume_mc(&sim.view(), &reg)?);
        }
        let batch =
            templates::distribution(&sim.view(), &self.distribution)?.batch(count, self.exact);
        let placed = if batch.is_empty() {
            Vec::new()
        } else {
            self.place(&sim.view(), &reg, &batch, ratio)
        };
        let mut tag = sim.state.atoms.max_tag();
        let mut mass = 0.0;
        for (t, &(x, v)) in batch.iter().zip(&placed) {
            tag += 1;
            let i = sim.state.atoms.push(tag, t.itype, x, t.radius, t.mass());
            sim.state.atoms.mask[i] = 1 | t.group | self.group;
            sim.state.atoms.v[i] = v;
            sim.state.atoms.omega[i] = self.omega;
            mass += t.mass();
        }
        self.ninserted += placed.len();
        self.mass_inserted += mass;
        let done = (placed.len(), mass, self.ninserted, self.mass_inserted);
        report_insertion(sim, &self.id, self.verbose, done, batch.len());
        let more = match self.count {
            Count::Rate(Rate {
                ninsert: Some(n), ..
            }) => self.ninserted < n,
            _ => true,
        };
        self.next = (self.every > 0 && more).then(|| sim.state.step + self.every);
        Ok(())
    }

    /// LIGGGHTS FixInsert::calc_ninsert_this: int(R K dt + u), capped at what is left of the
    /// total; the batch that reaches the total is drawn exact from then on.
    fn rate_count(&mut self, rate: &Rate) -> usize {
        let mut count = (rate.per_insertion + self.random.uniform()) as usize;
        if let Some(n) = rate.ninsert {
            if self.ninserted + count >= n {
                count = n.saturating_sub(self.ninserted);
                self.exact = true;
            }
        }
        count
    }

    /// The rate's counts from the distribution's expected mass and the first run's dt
    /// (LIGGGHTS FixInsertRateRegion::calc_insertion_properties).
    fn set_up_rate(&mut self, sim: &View) -> Result<()> {
        let Count::Rate(rate) = &mut self.count else {
            return Ok(());
        };
        let mass_expect = templates::distribution(sim, &self.distribution)?.mass_expect();
        rate.ninsert = match rate.total {
            None => None,
            Some(Amount::Particles(n)) => Some(n as usize),
            Some(Amount::Mass(m)) => Some((m / mass_expect) as usize),
        };
        if rate.ninsert == Some(0) {
            return Err(Error::new(format!(
                "fix {} insert/rate/region: the mass to insert is less than one sphere's expected mass (as LIGGGHTS, nothing to insert)",
                self.id
            )));
        }
        let per_second = match rate.rate {
            Amount::Particles(r) => r,
            Amount::Mass(r) => r / mass_expect,
        };
        rate.per_insertion = per_second * (self.every as f64 * sim.state.dt);
        Ok(())
    }

    /// LIGGGHTS `bbox_extends_outside_box` (extent shrunk by 1e-8) with a fixed boundary.
    fn outside_fixed_box(sim: &View, reg: &Region) -> bool {
        use crate::domain::Boundary::Fixed;
        let (lo, hi) = reg.bounding_box().unwrap();
        let small = Vec3::new(1e-8, 1e-8, 1e-8);
        let outside = !in_box(sim, lo + small) || !in_box(sim, hi - small);
        outside
            && sim
                .state
                .domain
                .boundary
                .iter()
                .flatten()
                .any(|&b| b == Fixed)
    }
}

impl Fix for InsertPack {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        self.style
    }
    /// The first run's setup estimates the region volume (LIGGGHTS FixInsert::setup, once).
    fn setup(&mut self, sim: &mut Step) -> Result<()> {
        if self.region_volume.is_none() {
            let reg = self.region(&sim.view())?.clone();
            self.region_volume = Some(self.volume_mc(&sim.view(), &reg)?);
            self.set_up_rate(&sim.view())?;
        }
        Ok(())
    }
    fn next_reneighbor(&self) -> Option<i64> {
        self.next
    }
    /// The next insertion moves with the step number (LIGGGHTS FixInsert::reset_timestep).
    fn reset_timestep(&mut self, new: i64, old: i64) {
        self.next = self.next.map(|s| s + new - old);
    }
    fn pre_exchange(&mut self, sim: &mut Step) -> Result<()> {
        if self.next == Some(sim.state.step) {
            self.insert(sim)?;
        }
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
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
