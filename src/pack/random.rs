//! Random packing at a requested solid fraction by growth with overlap removal (a
//! force-biased scheme in the spirit of Jodrey and Tory 1985 and Mościński et al. 1989).
//!
//! The number of spheres is fixed by the target: diameters are drawn until their volume
//! reaches `ratio * V` of the (fully periodic) generation box. Centres start uniform at
//! random with every diameter scaled by s < 1 (solid fraction 0.25). Each sweep moves every
//! sphere by the overlap-weighted sum of its pushes from overlapping neighbours (Jacobi: every
//! displacement is computed from the old positions, gathered per sphere, so the result does not
//! depend on the thread count), then, while the largest overlap is small, grows s a little.
//! When s = 1 sweeps go on until the largest overlap is below `tol` diameters. Growing only
//! while overlaps stay small is what lets the packing pass the fast-quench jamming point
//! (~0.64 for one size) instead of getting stuck below it.
//!
//! Walled sides are made by cutting: the packing is generated periodic in every direction
//! and the spheres that cross a walled face are removed, so the interior (one diameter from the
//! faces) has exactly the statistics of the periodic packing. The cut faces are flat to within a
//! diameter, not layered against a wall.
//!
//! Tuning knobs are the constants below; change them only with the tests in tests/pack.rs.

use super::grid::{wrap, Grid};
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::xoshiro::Rng;
use rayon::prelude::*;

/// Highest target accepted for one size (random close packing; above it the minimiser jams).
pub const MAX_RATIO_MONO: f64 = 0.642;
/// With a size spread the limit rises; this is the accepted cap for any distribution.
pub const MAX_RATIO_POLY: f64 = 0.66;
const START_RATIO: f64 = 0.30;
/// Neighbour-list skin, in mean diameters.
const SKIN: f64 = 0.15;
/// Largest move of a sphere per step, in mean diameters (keeps the start from exploding).
const MAX_STEP: f64 = 0.02;
/// FIRE (Bitzek et al., PRL 97, 170201 (2006)) with unit masses and unit contact stiffness.
const DT0: f64 = 0.05;
const DT_MAX: f64 = 0.3;
const N_MIN: usize = 5;
const F_INC: f64 = 1.1;
const F_DEC: f64 = 0.5;
const ALPHA0: f64 = 0.1;
const F_ALPHA: f64 = 0.99;
/// Steps one compression stage may take.
const MAX_STAGE_STEPS: usize = 20_000;
/// Fixed chunk for every reduction, so sums do not depend on the thread count.
const CHUNK: usize = 4096;

/// Progress of a run, for the printed summary and the benchmark.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    pub steps: usize,
    pub stages: usize,
    pub neighbour_builds: usize,
    pub max_overlap: f64,
}

/// Full neighbour list (CSR) of pairs closer than `cut`, over spheres in cell order.
struct Neighbours {
    start: Vec<u32>,
    list: Vec<u32>,
    x0: Vec<Vec3>,
}

/// The working arrays, kept in cell order (rebuilt with the neighbour list) so that the
/// neighbours of a sphere are close to it in memory; `perm[k]` is the caller's index of slot k.
struct Spheres {
    x: Vec<Vec3>,
    v: Vec<Vec3>,
    d: Vec<f64>,
    perm: Vec<u32>,
}

/// Sort the spheres into cell order (a stable counting sort: the order depends on the positions
/// only, never on threads), then list every pair closer than `cut`.
fn rebuild(sp: &mut Spheres, lo: Vec3, len: Vec3, cut: f64) -> Neighbours {
    let grid = Grid::build(&sp.x, lo, len, [true; 3], cut);
    let order = &grid.items;
    sp.x = order.iter().map(|&i| sp.x[i as usize]).collect();
    sp.v = order.iter().map(|&i| sp.v[i as usize]).collect();
    sp.d = order.iter().map(|&i| sp.d[i as usize]).collect();
    sp.perm = order.iter().map(|&i| sp.perm[i as usize]).collect();
    // after the sort, cell c holds the slots start[c]..start[c+1]
    let x = &sp.x;
    let n = x.len();
    let ncell = grid.ncell();
    let cells: Vec<usize> = (0..ncell).collect();
    let cut2 = cut * cut;
    let pieces: Vec<(Vec<u32>, Vec<u32>)> = cells
        .par_chunks(CHUNK.div_ceil(2))
        .map(|cs| {
            let mut nb = Vec::with_capacity(27);
            let mut counts = Vec::new();
            let mut list = Vec::new();
            for &c in cs {
                let (a, b) = (grid.start[c] as usize, grid.start[c + 1] as usize);
                if a == b {
                    continue;
                }
                grid.neighbours(c, &mut nb);
                for i in a..b {
                    let xi = x[i];
                    let before = list.len();
                    for &cc in &nb {
                        for j in grid.start[cc]..grid.start[cc + 1] {
                            if j as usize != i && min_image(x[j as usize] - xi, len).norm2() < cut2
                            {
                                list.push(j);
                            }
                        }
                    }
                    counts.push((list.len() - before) as u32);
                }
            }
            (counts, list)
        })
        .collect();
    let mut start = Vec::with_capacity(n + 1);
    start.push(0u32);
    let mut list = Vec::with_capacity(pieces.iter().map(|p| p.1.len()).sum());
    for (counts, l) in pieces {
        for c in counts {
            let last = *start.last().unwrap();
            start.push(last + c);
        }
        list.extend_from_slice(&l);
    }
    Neighbours {
        start,
        list,
        x0: x.clone(),
    }
}

/// Minimum image of a separation of two wrapped positions (|s| < L on each axis), without a
/// libm `round` call: this is the innermost operation of the packer.
#[inline(always)]
fn min_image(mut s: Vec3, len: Vec3) -> Vec3 {
    for k in 0..3 {
        let h = 0.5 * len[k];
        if s[k] > h {
            s[k] -= len[k];
        } else if s[k] < -h {
            s[k] += len[k];
        }
    }
    s
}

/// What one force pass measures: the largest overlap and FIRE's sums F.v, F.F, v.v.
#[derive(Clone, Copy, Default)]
struct Sums {
    worst: f64,
    p: f64,
    f2: f64,
    v2: f64,
}

/// Forces F_i = sum over overlapping j of (overlap) n_ji, into `f`, with the sums FIRE needs
/// (one pass over memory instead of two; chunk sums added in chunk order).
fn forces(sp: &Spheres, s: f64, len: Vec3, nl: &Neighbours, f: &mut [Vec3]) -> Sums {
    let (x, d, v) = (&sp.x, &sp.d, &sp.v);
    f.par_chunks_mut(CHUNK)
        .enumerate()
        .map(|(c, fs)| {
            let mut acc = Sums::default();
            for (k, fi) in fs.iter_mut().enumerate() {
                let i = c * CHUNK + k;
                let (xi, di) = (x[i], d[i]);
                let mut sum = Vec3::ZERO;
                for &j in &nl.list[nl.start[i] as usize..nl.start[i + 1] as usize] {
                    let j = j as usize;
                    let sep = min_image(xi - x[j], len); // from j to i
                    let contact = 0.5 * s * (di + d[j]);
                    let r2 = sep.norm2();
                    if r2 < contact * contact {
                        let r = r2.sqrt();
                        let ov = contact - r;
                        let dir = if r > 1e-12 * contact {
                            sep / r
                        } else {
                            // coincident centres: a fixed direction from the caller's indices
                            let (pi, pj) = (sp.perm[i] as usize, sp.perm[j] as usize);
                            let a = (pi.min(pj) as f64) * 2.399963 + (pi.max(pj) as f64);
                            let sign = if pi < pj { 1.0 } else { -1.0 };
                            Vec3::new(a.cos(), a.sin(), 0.3) * sign
                        };
                        sum += dir * ov;
                        acc.worst = acc.worst.max(ov);
                    }
                }
                *fi = sum;
                acc.p += sum.dot(v[i]);
                acc.f2 += sum.norm2();
                acc.v2 += v[i].norm2();
            }
            acc
        })
        .collect::<Vec<Sums>>()
        .into_iter()
        .fold(Sums::default(), |a, b| Sums {
            worst: a.worst.max(b.worst),
            p: a.p + b.p,
            f2: a.f2 + b.f2,
            v2: a.v2 + b.v2,
        })
}

/// Move the spheres `x` (diameters `d`) in the periodic box [lo, lo+len) to a minimum of the
/// harmonic overlap energy sum (overlap^2)/2 at full size. Diameters are scaled by s from
/// `start_scale` to 1 in stages, each a FIRE minimisation that ends when no overlap exceeds
/// `tol` mean diameters. Near random close packing the minimum itself has overlaps (the packing
/// is jammed), so `tol` is the residual overlap accepted; relaxing the specimen removes it.
/// `x` keeps its order (sphere k keeps diameter `d[k]`).
pub fn relax_growing(
    x: &mut [Vec3],
    d: &[f64],
    lo: Vec3,
    len: Vec3,
    tol: f64,
    start_scale: f64,
    verbose: bool,
) -> Result<Stats> {
    let n = x.len();
    let dmax = d.iter().cloned().fold(0.0, f64::max);
    let dmean = d.iter().sum::<f64>() / n.max(1) as f64;
    let skin = SKIN * dmean;
    let mut sp = Spheres {
        x: x.to_vec(),
        v: vec![Vec3::ZERO; n],
        d: d.to_vec(),
        perm: (0..n as u32).collect(),
    };
    let mut f = vec![Vec3::ZERO; n];
    let mut stats = Stats::default();
    // the ratio at scale s is target s^3: big steps far from the target, fine ones near it
    let s0 = start_scale.min(1.0);
    let target_at = |s: f64| s * s * s;
    let mut s = s0;
    let mut nl = rebuild(&mut sp, lo, len, s * dmax + skin);
    stats.neighbour_builds += 1;
    loop {
        // one stage: minimise at this s
        let mut dt = DT0;
        let mut alpha = ALPHA0;
        let mut since_neg = 0usize;
        sp.v.iter_mut().for_each(|vi| *vi = Vec3::ZERO);
        let mut stage_steps = 0usize;
        loop {
            let Sums { worst, p, f2, v2 } = forces(&sp, s, len, &nl, &mut f);
            stats.steps += 1;
            stage_steps += 1;
            if worst < tol * dmean {
                stats.max_overlap = worst / dmean;
                break;
            }
            if stage_steps > MAX_STAGE_STEPS {
                return Err(Error::new(format!(
                    "pack: random packing jammed at {:.4} of the target ratio: the largest \
                     overlap is still {:.2e} diameters after {stage_steps} steps (tolerance \
                     --overlap-tol {tol:.1e}); lower --ratio, raise --overlap-tol or add a size \
                     spread (--dist uniform:0.1)",
                    target_at(s),
                    worst / dmean,
                )));
            }
            // FIRE: mix the velocity towards the force while the power is positive
            let (mix, keep) = if p > 0.0 {
                since_neg += 1;
                let m = if f2 > 0.0 {
                    alpha * (v2 / f2).sqrt()
                } else {
                    0.0
                };
                let k = 1.0 - alpha;
                if since_neg > N_MIN {
                    dt = (dt * F_INC).min(DT_MAX);
                    alpha *= F_ALPHA;
                }
                (m, k)
            } else {
                dt *= F_DEC;
                alpha = ALPHA0;
                since_neg = 0;
                (0.0, 0.0)
            };
            let cap = MAX_STEP * dmean;
            let moved =
                sp.x.par_chunks_mut(CHUNK)
                    .zip(sp.v.par_chunks_mut(CHUNK))
                    .zip(f.par_chunks(CHUNK))
                    .zip(nl.x0.par_chunks(CHUNK))
                    .map(|(((xs, vs), fs), x0s)| {
                        let mut worst = 0.0f64;
                        for k in 0..xs.len() {
                            vs[k] = vs[k] * keep + fs[k] * mix;
                            vs[k] += fs[k] * dt;
                            let mut step = vs[k] * dt;
                            let l2 = step.norm2();
                            if l2 > cap * cap {
                                step *= cap / l2.sqrt();
                            }
                            xs[k] += step;
                            wrap(&mut xs[k], lo, len, [true; 3]);
                            worst = worst.max(min_image(xs[k] - x0s[k], len).norm2());
                        }
                        worst
                    })
                    .reduce(|| 0.0, f64::max);
            if moved.sqrt() > 0.5 * skin {
                nl = rebuild(&mut sp, lo, len, s * dmax + skin);
                stats.neighbour_builds += 1;
            }
        }
        stats.stages += 1;
        if verbose {
            eprintln!(
                "pack: stage {} ratio {:.4} of target, {} steps, {} list builds",
                stats.stages,
                target_at(s),
                stats.steps,
                stats.neighbour_builds
            );
        }
        if s >= 1.0 {
            for (k, &i) in sp.perm.iter().enumerate() {
                x[i as usize] = sp.x[k];
            }
            return Ok(stats);
        }
        let phi = target_at(s);
        let dphi = if phi < 0.85 { 0.05 } else { 0.03 };
        s = (phi + dphi).min(1.0).cbrt();
        if s >= 1.0 - 1e-12 {
            s = 1.0;
        }
        nl = rebuild(&mut sp, lo, len, s * dmax + skin);
        stats.neighbour_builds += 1;
    }
}

/// Diameters drawn until their volume first reaches `ratio * volume` (the draw that comes
/// closer to it is kept), then uniform random centres in [lo, lo+len).
pub fn initial(
    rng: &mut Rng,
    sizes: &super::sizes::Sizes,
    lo: Vec3,
    len: Vec3,
    ratio: f64,
) -> (Vec<Vec3>, Vec<f64>) {
    let target = ratio * len.x * len.y * len.z;
    let vol = |d: f64| std::f64::consts::PI / 6.0 * d * d * d;
    let mut d = Vec::new();
    let mut sum = 0.0;
    loop {
        let di = sizes.sample(rng);
        let v = vol(di);
        if sum + v > target {
            if sum + v - target < target - sum {
                d.push(di);
            }
            break;
        }
        d.push(di);
        sum += v;
    }
    let x = d
        .iter()
        .map(|_| {
            let u = Vec3::new(rng.uniform(), rng.uniform(), rng.uniform());
            lo + Vec3::new(u.x * len.x, u.y * len.y, u.z * len.z)
        })
        .collect();
    (x, d)
}

/// Scale that brings `ratio` down to the starting solid fraction.
pub fn start_scale(ratio: f64) -> f64 {
    (START_RATIO / ratio).cbrt()
}
