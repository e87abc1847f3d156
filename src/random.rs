//! LAMMPS's two pseudo-random generators, reproduced bit for bit so that decks using
//! `create_atoms random` and `velocity create` give the same particles as `lmp`.
//!
//! * [`RanPark`]: Park and Miller's "minimal standard" multiplicative congruential generator
//!   (seed' = 16807 seed mod 2^31-1, by Schrage's method so no intermediate overflows), with
//!   the polar Box-Muller Gaussian and the coordinate-hashed reseeding LAMMPS uses for
//!   `velocity ... loop geom`.
//! * [`RanMars`]: Marsaglia's lagged-Fibonacci generator with a Weyl sequence (RANMAR,
//!   F. James, Comp. Phys. Comm. 60, 329 (1990)), used by thermostats and subset selection.
//!
//! The formulas follow the LAMMPS 29 Sep 2021 sources (random_park.cpp, random_mars.cpp);
//! every rounding step is kept in the same order, which is what makes the streams identical.
//! To add a generator, keep it a plain struct with `uniform()` and test it against `lmp`.

use crate::error::{Error, Result};
use crate::math::Vec3;

const PARK_IA: i32 = 16807;
const PARK_IM: i32 = 2147483647;
const PARK_AM: f64 = 1.0 / PARK_IM as f64;
const PARK_IQ: i32 = 127773;
const PARK_IR: i32 = 2836;

/// Park-Miller minimal standard generator (LAMMPS `RanPark`).
#[derive(Clone, Debug)]
pub struct RanPark {
    seed: i32,
    save: bool,
    second: f64,
}

impl RanPark {
    /// A generator started at `seed`; LAMMPS requires seed > 0 (callers check and report).
    pub fn new(seed: i32) -> RanPark {
        debug_assert!(seed > 0);
        RanPark {
            seed,
            save: false,
            second: 0.0,
        }
    }

    /// Uniform deviate in (0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        let k = self.seed / PARK_IQ;
        self.seed = PARK_IA * (self.seed - k * PARK_IQ) - PARK_IR * k;
        if self.seed < 0 {
            self.seed += PARK_IM;
        }
        PARK_AM * self.seed as f64
    }

    /// Standard normal deviate (polar Box-Muller; the pair's second value is cached).
    pub fn gaussian(&mut self) -> f64 {
        if self.save {
            self.save = false;
            return self.second;
        }
        let (v1, v2, rsq) = loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                break (v1, v2, rsq);
            }
        };
        let fac = (-2.0 * rsq.ln() / rsq).sqrt();
        self.second = v1 * fac;
        self.save = true;
        v2 * fac
    }

    /// Restart the stream at `seed` (LAMMPS `reset(int)`).
    pub fn reset(&mut self, seed: i32) {
        self.seed = seed;
        self.save = false;
    }

    /// Reseed from a base seed and a position (LAMMPS `reset(int, double*)`): Jenkins'
    /// one-at-a-time hash over the 4 bytes of the int seed and the 24 bytes of the three
    /// doubles (native little-endian byte order, each byte sign-extended as a C `char`),
    /// masked to 27 bits (LAMMPS's mask is 0x7ffffff although its comment says 31), never 0,
    /// then 5 warm-up draws. Used by `velocity ... loop geom` so a particle's velocity
    /// depends only on its position.
    pub fn reset_coord(&mut self, ibase: i32, coord: Vec3) {
        let mut hash: u32 = 0;
        let mut mix = |b: u8| {
            // C `char` is signed on x86: bytes >= 128 add a negative (wrapping) value.
            hash = hash.wrapping_add(b as i8 as i32 as u32);
            hash = hash.wrapping_add(hash << 10);
            hash ^= hash >> 6;
        };
        for b in ibase.to_le_bytes() {
            mix(b);
        }
        for v in [coord.x, coord.y, coord.z] {
            for b in v.to_le_bytes() {
                mix(b);
            }
        }
        hash = hash.wrapping_add(hash << 3);
        hash ^= hash >> 11;
        hash = hash.wrapping_add(hash << 15);
        self.seed = (hash & 0x7ffffff) as i32;
        if self.seed == 0 {
            self.seed = 1;
        }
        for _ in 0..5 {
            self.uniform();
        }
        self.save = false;
    }

    /// The current internal state (LAMMPS `state()`).
    pub fn state(&self) -> i32 {
        self.seed
    }
}

/// Marsaglia RANMAR generator (LAMMPS `RanMars`). Valid seeds: 1 ..= 900000000.
#[derive(Clone, Debug)]
pub struct RanMars {
    u: [f64; 98],
    i97: usize,
    j97: usize,
    c: f64,
    cd: f64,
    cm: f64,
    save: bool,
    second: f64,
}

impl RanMars {
    /// Largest seed LAMMPS accepts.
    pub const MAX_SEED: i32 = 900_000_000;

    /// Initialise the lagged table from the seed, then draw once (as LAMMPS does).
    pub fn new(seed: i32) -> RanMars {
        debug_assert!(seed > 0 && seed <= Self::MAX_SEED);
        let ij = (seed - 1) / 30082;
        let kl = (seed - 1) - 30082 * ij;
        let mut i = (ij / 177) % 177 + 2;
        let mut j = ij % 177 + 2;
        let mut k = (kl / 169) % 178 + 1;
        let mut l = kl % 169;
        let mut u = [0.0; 98];
        for slot in u.iter_mut().skip(1) {
            let mut s = 0.0;
            let mut t = 0.5;
            for _ in 0..24 {
                let m = ((i * j) % 179) * k % 179;
                i = j;
                j = k;
                k = m;
                l = (53 * l + 1) % 169;
                if (l * m) % 64 >= 32 {
                    s += t;
                }
                t *= 0.5;
            }
            *slot = s;
        }
        let mut r = RanMars {
            u,
            i97: 97,
            j97: 33,
            c: 362436.0 / 16777216.0,
            cd: 7654321.0 / 16777216.0,
            cm: 16777213.0 / 16777216.0,
            save: false,
            second: 0.0,
        };
        r.uniform();
        r
    }

    /// Uniform deviate in [0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        let mut uni = self.u[self.i97] - self.u[self.j97];
        if uni < 0.0 {
            uni += 1.0;
        }
        self.u[self.i97] = uni;
        self.i97 -= 1;
        if self.i97 == 0 {
            self.i97 = 97;
        }
        self.j97 -= 1;
        if self.j97 == 0 {
            self.j97 = 97;
        }
        self.c -= self.cd;
        if self.c < 0.0 {
            self.c += self.cm;
        }
        uni -= self.c;
        if uni < 0.0 {
            uni += 1.0;
        }
        uni
    }

    /// Standard normal deviate (polar Box-Muller, second value cached).
    pub fn gaussian(&mut self) -> f64 {
        if self.save {
            self.save = false;
            return self.second;
        }
        let (v1, v2, rsq) = loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                break (v1, v2, rsq);
            }
        };
        let fac = (-2.0 * rsq.ln() / rsq).sqrt();
        self.second = v1 * fac;
        self.save = true;
        v2 * fac
    }
}

/// Where `create_atoms random` may put particles, and how it decides.
pub struct RandomInsertion<'a> {
    /// Box bounds (orthogonal box).
    pub box_lo: Vec3,
    pub box_hi: Vec3,
    pub dimension: usize,
    /// Region bounding box, if the region has one (only interior regions do): it narrows
    /// the sampling box, which changes the positions, exactly as in LAMMPS.
    pub region_extent: Option<(Vec3, Vec3)>,
    /// Region membership test (`None` for `NULL`).
    pub region: Option<&'a dyn Fn(Vec3) -> bool>,
    /// `overlap` distance in box units. Not in LAMMPS 29 Sep 2021 (lmp rejects the keyword;
    /// later LAMMPS has it, scaled by xlattice with `units lattice`): an extension.
    pub overlap: Option<f64>,
    /// `maxtry` attempts per particle. LAMMPS 2021 has no such keyword and retries forever
    /// (`None`); later LAMMPS defaults to 1000.
    pub maxtry: Option<usize>,
    /// Minimum-image separation, for the overlap test against existing particles.
    pub minimum_image: &'a dyn Fn(Vec3) -> Vec3,
}

/// Generate the positions `create_atoms N random seed region` creates, in creation order
/// (atom IDs follow it). Returns the positions and the number of attempts that failed.
///
/// LAMMPS 2021 procedure (create_atoms.cpp, add_random):
/// 1. `RanPark::new(seed)`, then 30 warm-up `uniform()` draws.
/// 2. Sampling box = simulation box, intersected with the region's extent when the region
///    has a bounding box; an empty intersection is an error (attach the command's span
///    with `Error::or_at`).
/// 3. For each of the N particles, attempts until one succeeds (2021; or up to `maxtry`,
///    an extension from later LAMMPS); each attempt draws three
///    uniforms, x = xlo + u1 (xhi-xlo), y = ylo + u2 (yhi-ylo), z = zlo + u3 (zhi-zlo), all
///    three even in 2d, where z is then replaced by the box mid-plane zlo + (zhi-zlo)/2.
///    The attempt is rejected if the point is outside the region (LAMMPS 2021 tests only
///    this, and `var`), or, with the `overlap` extension, closer than the overlap distance
///    (squared-distance test, minimum image) to any existing particle or any particle
///    accepted so far. A particle whose `maxtry` attempts all fail is skipped (later LAMMPS
///    warns "Only inserted ...").
pub fn create_random_points(
    ins: &RandomInsertion,
    seed: i32,
    n: usize,
    existing: &[Vec3],
) -> Result<(Vec<Vec3>, usize)> {
    let mut rng = RanPark::new(seed);
    for _ in 0..30 {
        rng.uniform();
    }
    let (mut lo, mut hi) = (ins.box_lo, ins.box_hi);
    let zmid = lo.z + 0.5 * (hi.z - lo.z);
    if let Some((rlo, rhi)) = ins.region_extent {
        for d in 0..3 {
            lo[d] = lo[d].max(rlo[d]);
            hi[d] = hi[d].min(rhi[d]);
        }
    }
    if lo.x > hi.x || lo.y > hi.y || lo.z > hi.z {
        return Err(Error::new("no overlap of box and region for create_atoms"));
    }
    let odistsq = ins.overlap.map(|o| o * o);
    let mut out: Vec<Vec3> = Vec::with_capacity(n);
    let mut failed = 0;
    for _ in 0..n {
        let mut placed = None;
        for _ in 0..ins.maxtry.unwrap_or(usize::MAX) {
            let mut x = Vec3::new(
                lo.x + rng.uniform() * (hi.x - lo.x),
                lo.y + rng.uniform() * (hi.y - lo.y),
                lo.z + rng.uniform() * (hi.z - lo.z),
            );
            if ins.dimension == 2 {
                x.z = zmid;
            }
            if let Some(inside) = ins.region {
                if !inside(x) {
                    continue;
                }
            }
            if let Some(d2) = odistsq {
                let close = |p: &Vec3| (ins.minimum_image)(x - *p).norm2() < d2;
                if existing.iter().any(close) || out.iter().any(close) {
                    continue;
                }
            }
            placed = Some(x);
            break;
        }
        match placed {
            Some(x) => out.push(x),
            None => failed += 1,
        }
    }
    Ok((out, failed))
}

/// The three velocity components `velocity create` draws for one particle
/// (before mass scaling and temperature rescaling): uniform in [-0.5, 0.5) or Gaussian.
/// With `loop all` LAMMPS uses one `RanPark::new(seed)` (no warm-up) and draws a triple for
/// every atom ID 1..=natoms in ID order, whether or not the atom is in the group. With
/// `loop geom` it calls `reset_coord(seed, x)` per particle, then draws the triple.
#[inline]
pub fn velocity_triple(rng: &mut RanPark, gaussian: bool) -> Vec3 {
    if gaussian {
        let vx = rng.gaussian();
        let vy = rng.gaussian();
        let vz = rng.gaussian();
        Vec3::new(vx, vy, vz)
    } else {
        let vx = rng.uniform() - 0.5;
        let vy = rng.uniform() - 0.5;
        let vz = rng.uniform() - 0.5;
        Vec3::new(vx, vy, vz)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::tests::{lattice, lmp_dump};

    #[test]
    fn park_miller_minimal_standard_check_value() {
        // Park & Miller (1988): from seed 1, the 10000th state is 1043618065.
        let mut r = RanPark::new(1);
        for _ in 0..10000 {
            r.uniform();
        }
        assert_eq!(r.state(), 1043618065);
    }

    #[test]
    fn ranmar_james_check_values() {
        // James (1990): ij = 1802, kl = 9373; after 20000 draws the next six, times 2^24,
        // are these integers. LAMMPS's seed = 30082 ij + kl + 1, and its constructor has
        // already drawn once.
        let mut r = RanMars::new(30082 * 1802 + 9373 + 1);
        for _ in 0..19999 {
            r.uniform();
        }
        let want = [
            6533892.0, 14220222.0, 7275067.0, 6172232.0, 8354498.0, 10633180.0,
        ];
        for w in want {
            assert_eq!(r.uniform() * 4096.0 * 4096.0, w);
        }
    }

    #[test]
    fn gaussian_moments() {
        let mut r = RanPark::new(4711);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let g = r.gaussian();
            s1 += g;
            s2 += g * g;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.01,
            "{mean} {var}"
        );
    }

    fn no_image(d: Vec3) -> Vec3 {
        d
    }

    fn check_random(deck_extra: &str, dim: usize, lo: Vec3, hi: Vec3, n: usize, seed: i32) {
        let deck = format!(
            "units lj\ndimension {dim}\nregion box block {} {} {} {} {} {} units box\n\
             create_box 1 box\ncreate_atoms 1 random {n} {seed} NULL {deck_extra}\nmass 1 1.0\n\
             write_dump all custom f id x y z modify format float %.17g\n",
            lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
        );
        let lmp = lmp_dump(&deck);
        let ins = RandomInsertion {
            box_lo: lo,
            box_hi: hi,
            dimension: dim,
            region_extent: None,
            region: None,
            overlap: None,
            maxtry: None,
            minimum_image: &no_image,
        };
        let (ours, failed) = create_random_points(&ins, seed, n, &[]).unwrap();
        assert_eq!(failed, 0);
        assert_eq!(ours.len(), lmp.len());
        let mut worst = 0.0f64;
        for (x, (_, l)) in ours.iter().zip(&lmp) {
            for d in 0..3 {
                worst = worst.max((x[d] - l[d]).abs());
            }
        }
        assert!(
            worst <= 1e-12,
            "random positions differ from lmp by {worst}"
        );
    }

    #[test]
    fn create_atoms_random_matches_lmp() {
        let (lo, hi) = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(10.0, 8.0, 6.0));
        check_random("", 3, lo, hi, 20, 12345);
        let (lo, hi) = (Vec3::new(-3.0, 1.0, -0.5), Vec3::new(7.0, 9.5, 0.5));
        check_random("", 2, lo, hi, 50, 987);
    }

    #[test]
    fn overlap_extension_keeps_distance_and_reduces_to_lammps_2021() {
        let (lo, hi) = (Vec3::ZERO, Vec3::new(5.0, 5.0, 5.0));
        let mut ins = RandomInsertion {
            box_lo: lo,
            box_hi: hi,
            dimension: 3,
            region_extent: None,
            region: None,
            overlap: Some(0.9),
            maxtry: Some(50),
            minimum_image: &no_image,
        };
        let (pts, failed) = create_random_points(&ins, 4242, 120, &[]).unwrap();
        assert!(failed > 0 && pts.len() + failed == 120);
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[..i] {
                assert!((*a - *b).norm() >= 0.9);
            }
        }
        // A vanishing overlap distance rejects nothing: same stream as plain 2021 insertion.
        ins.overlap = Some(1e-300);
        let (a, _) = create_random_points(&ins, 4242, 30, &[]).unwrap();
        ins.overlap = None;
        ins.maxtry = None;
        let (b, _) = create_random_points(&ins, 4242, 30, &[]).unwrap();
        assert_eq!(a, b);
    }

    /// Read `id vx vy vz` after positions (columns 5..7 of `id x y z vx vy vz`).
    fn lmp_vel(deck: &str) -> Vec<([f64; 3], [f64; 3])> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.v"), deck).unwrap();
        let out = std::process::Command::new("lmp")
            .args(["-in", "in.v", "-log", "none", "-screen", "none"])
            .current_dir(dir.path())
            .output()
            .expect("lmp must be installed");
        assert!(out.status.success());
        let text = std::fs::read_to_string(dir.path().join("f")).unwrap();
        let mut rows: Vec<(u64, [f64; 3], [f64; 3])> = text
            .lines()
            .skip_while(|l| !l.starts_with("ITEM: ATOMS"))
            .skip(1)
            .map(|l| {
                let t: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
                (t[0] as u64, [t[1], t[2], t[3]], [t[4], t[5], t[6]])
            })
            .collect();
        rows.sort_by_key(|r| r.0);
        rows.into_iter().map(|r| (r.1, r.2)).collect()
    }

    fn velocity_deck(opts: &str) -> String {
        format!(
            "units lj\nlattice fcc 0.8\nregion b block 0 3 0 3 0 3\ncreate_box 1 b\n\
             create_atoms 1 box\nmass 1 2.0\nvelocity all create 1.5 87287 mom no rot no {opts}\n\
             write_dump all custom f id x y z vx vy vz modify format float %.17g\n"
        )
    }

    /// lmp's velocities are our triples times one common factor (temperature scaling and
    /// 1/sqrt(m)); returns the worst relative deviation from a common ratio.
    fn ratio_spread(ours: &[Vec3], lmp: &[([f64; 3], [f64; 3])]) -> f64 {
        assert_eq!(ours.len(), lmp.len());
        let k = lmp[0].1[0] / ours[0].x;
        let mut worst = 0.0f64;
        for (t, (_, v)) in ours.iter().zip(lmp) {
            for d in 0..3 {
                worst =
                    worst.max((v[d] - k * t[d]).abs() / v[d].abs().max(1e-300).max(k.abs() * 0.1));
            }
        }
        worst
    }

    #[test]
    fn velocity_create_loop_all_matches_lmp() {
        for (opts, gauss) in [
            ("dist uniform loop all", false),
            ("dist gaussian loop all", true),
        ] {
            let lmp = lmp_vel(&velocity_deck(opts));
            let mut r = RanPark::new(87287);
            let ours: Vec<Vec3> = (0..lmp.len())
                .map(|_| velocity_triple(&mut r, gauss))
                .collect();
            let w = ratio_spread(&ours, &lmp);
            assert!(w < 1e-12, "{opts}: relative spread {w}");
        }
    }

    #[test]
    fn velocity_create_loop_geom_matches_lmp() {
        let lmp = lmp_vel(&velocity_deck("dist uniform loop geom"));
        let mut r = RanPark::new(87287);
        let ours: Vec<Vec3> = lmp
            .iter()
            .map(|(x, _)| {
                r.reset_coord(87287, Vec3::from_array(*x));
                velocity_triple(&mut r, false)
            })
            .collect();
        let w = ratio_spread(&ours, &lmp);
        assert!(w < 1e-12, "loop geom: relative spread {w}");
        // The lattice helper is used for nothing else here; keep the import honest.
        assert!(lattice("fcc 0.8", "lj", 3).is_ok());
    }
}
