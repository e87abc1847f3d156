//! Specimen generation: sphere packings at a chosen solid fraction ("packing ratio", report
//! section 2.6), with their measurements and files.
//!
//! * [`lattice`]: fcc and hcp (0.7405, dense close packing, high-density C-S-H).
//! * [`random`]: random packing at a requested ratio up to random close packing (~0.64,
//!   low-density C-S-H), by growth with overlap removal.
//! * [`growth`]: the report's sequential growth from a 4-sphere nucleus, each new sphere
//!   touching three placed ones (its ratio is what the construction gives).
//! * [`tile`]: a big random box as copies of one periodic random tile (`Spec::tile`).
//! * [`measure`]: interior ratio, contact numbers, g(r). [`write`]: data file, dump, CSV.
//!
//! [`Spec`] is everything a user chooses; [`Spec::validate`] rejects impossible requests before
//! any work; [`generate`] dispatches on [`Method`]. To add a method: a module with a function
//! returning positions and diameters, a [`Method`] variant with its name in [`METHODS`], its
//! checks in `validate` and its arm in `generate`.

pub mod grid;
pub mod growth;
pub mod lattice;
pub mod measure;
pub mod random;
pub mod sizes;
pub mod tile;
pub mod write;

use crate::error::{Error, Result};
use crate::math::Vec3;
use sizes::Sizes;

/// Solid fraction of fcc and hcp: pi / sqrt(18).
pub const CLOSE_PACKED: f64 = 0.740_480_489_693_061;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Fcc,
    Hcp,
    Random,
    Growth,
}

pub const METHODS: &[&str] = &["fcc", "hcp", "random", "growth"];

impl Method {
    pub fn parse(s: &str) -> Result<Method> {
        Ok(match s {
            "fcc" => Method::Fcc,
            "hcp" => Method::Hcp,
            "random" => Method::Random,
            "growth" => Method::Growth,
            _ => {
                return Err(Error::new(format!(
                    "pack: unknown --method '{s}' (known: {})",
                    METHODS.join(", ")
                )))
            }
        })
    }
}

/// A packing: box [lo, hi], which sides are periodic, centres and diameters.
#[derive(Clone, Debug)]
pub struct Packing {
    pub lo: Vec3,
    pub hi: Vec3,
    pub periodic: [bool; 3],
    pub x: Vec<Vec3>,
    pub d: Vec<f64>,
}

/// What to generate.
#[derive(Clone, Debug)]
pub struct Spec {
    pub method: Method,
    /// box edge lengths; the box is [0, len]
    pub len: Vec3,
    pub periodic: [bool; 3],
    pub sizes: Sizes,
    pub seed: u64,
    /// target interior ratio (random only)
    pub ratio: Option<f64>,
    /// largest overlap left by the random method, in mean diameters
    pub overlap_tol: f64,
    /// random only: the box is `tile[k]` copies along k of one periodic tile (1 1 1: no tiling)
    pub tile: [usize; 3],
    pub verbose: bool,
}

impl Spec {
    /// Reject what cannot be built, with a message naming the option.
    pub fn validate(&self) -> Result<()> {
        let dmax = self.sizes.max();
        for (k, ax) in ["x", "y", "z"].iter().enumerate() {
            let l = self.len[k];
            if !(l.is_finite() && l > 0.0) {
                return Err(Error::new(format!(
                    "pack: --box {ax} length must be a positive number, got {l}"
                )));
            }
            if l < 2.0 * dmax {
                return Err(Error::new(format!(
                    "pack: --box {ax} length {l} is smaller than two particle diameters \
                     ({dmax} is the largest); make the box bigger or the particles smaller"
                )));
            }
        }
        if !(self.overlap_tol.is_finite() && self.overlap_tol > 0.0 && self.overlap_tol < 0.1) {
            return Err(Error::new(format!(
                "pack: --overlap-tol must be in (0, 0.1) diameters, got {}",
                self.overlap_tol
            )));
        }
        if self.tile != [1, 1, 1] {
            if self.method != Method::Random {
                return Err(Error::new(
                    "pack: --tile applies to --method random only (fcc and hcp are periodic \
                     already; growth is not periodic)",
                ));
            }
            for (k, ax) in ["x", "y", "z"].iter().enumerate() {
                let t = self.tile[k];
                if t == 0 || self.len[k] / (t as f64) < 4.0 * dmax {
                    return Err(Error::new(format!(
                        "pack: --tile {t} along {ax}: a tile must be at least four largest \
                         diameters wide ({} here), got {:.3}",
                        4.0 * dmax,
                        self.len[k] / t.max(1) as f64
                    )));
                }
            }
        }
        let lattice = matches!(self.method, Method::Fcc | Method::Hcp);
        if lattice && !self.sizes.is_mono() {
            return Err(Error::new(
                "pack: fcc and hcp need one diameter (--dist mono)",
            ));
        }
        match (self.method, self.ratio) {
            (Method::Random, None) => {
                return Err(Error::new("pack: --method random needs --ratio"))
            }
            (Method::Random, Some(r)) => {
                let cap = if self.sizes.is_mono() {
                    random::MAX_RATIO_MONO
                } else {
                    random::MAX_RATIO_POLY
                };
                if !(r.is_finite() && r > 0.0) {
                    return Err(Error::new(format!(
                        "pack: --ratio must be a positive solid fraction, got {r}"
                    )));
                }
                if r > cap {
                    return Err(Error::new(format!(
                        "pack: --ratio {r} is above what the random method reaches \
                         ({cap} for {} sizes; random close packing is ~0.64); \
                         use --method fcc or hcp for {CLOSE_PACKED:.4}",
                        if self.sizes.is_mono() {
                            "one"
                        } else {
                            "spread"
                        }
                    )));
                }
            }
            (Method::Fcc | Method::Hcp, Some(r)) if (r - CLOSE_PACKED).abs() > 5e-4 => {
                return Err(Error::new(format!(
                    "pack: --ratio {r}: fcc and hcp are always {CLOSE_PACKED:.4}; \
                     drop --ratio or use --method random"
                )))
            }
            (Method::Growth, Some(_)) => {
                return Err(Error::new(
                    "pack: --method growth reaches the ratio its construction gives (~0.6); \
                     it takes no --ratio (use --method random for a chosen ratio)",
                ))
            }
            _ => {}
        }
        // refuse absurd sizes before allocating: 16 bytes per sphere of output alone
        let est = self.len.x * self.len.y * self.len.z
            / (std::f64::consts::PI / 6.0 * dmax.powi(3))
            * CLOSE_PACKED
            * (self.sizes.max() / self.sizes.mean()).powi(3);
        if est > 2.0e8 {
            return Err(Error::new(format!(
                "pack: the box holds ~{est:.2e} spheres; the limit is 2e8"
            )));
        }
        Ok(())
    }
}

/// Build the packing `spec` asks for (validated first).
pub fn generate(spec: &Spec) -> Result<(Packing, Option<random::Stats>)> {
    spec.validate()?;
    let lo = Vec3::ZERO;
    let mut hi = spec.len;
    let mut rng = crate::xoshiro::Rng::new(spec.seed);
    let mut stats = None;
    let (x, d) = match spec.method {
        Method::Fcc | Method::Hcp => {
            let d = spec.sizes.mean();
            // periodic sides shrink to whole lattice periods, so there is no seam gap
            hi = lattice::seamless_len(spec.method == Method::Hcp, spec.len, spec.periodic, d);
            if hi != spec.len {
                eprintln!(
                    "pack: periodic sides cut to whole lattice periods: box {} {} {}",
                    hi.x, hi.y, hi.z
                );
            }
            let x = if spec.method == Method::Fcc {
                lattice::fcc(lo, hi, spec.periodic, d)
            } else {
                lattice::hcp(lo, hi, spec.periodic, d)
            };
            let n = x.len();
            (x, vec![d; n])
        }
        Method::Random => {
            let ratio = spec.ratio.unwrap_or(0.0);
            // the periodic tile (the whole box without tiling)
            let t = spec.tile;
            let tlen = Vec3::new(
                spec.len.x / t[0] as f64,
                spec.len.y / t[1] as f64,
                spec.len.z / t[2] as f64,
            );
            let (mut x, d) = random::initial(&mut rng, &spec.sizes, lo, tlen, ratio);
            let st = random::relax_growing(
                &mut x,
                &d,
                lo,
                tlen,
                spec.overlap_tol,
                random::start_scale(ratio),
                spec.verbose,
            )?;
            stats = Some(st);
            let (x, d) = if t == [1, 1, 1] {
                (x, d)
            } else {
                tile::replicate(&x, &d, tlen, t)
            };
            cut_walls(x, d, lo, hi, spec.periodic)
        }
        Method::Growth => growth::grow(&mut rng, &spec.sizes, lo, spec.len, spec.periodic)?,
    };
    Ok((
        Packing {
            lo,
            hi,
            periodic: spec.periodic,
            x,
            d,
        },
        stats,
    ))
}

/// Keep the spheres that lie wholly inside the box on walled sides.
fn cut_walls(
    x: Vec<Vec3>,
    d: Vec<f64>,
    lo: Vec3,
    hi: Vec3,
    periodic: [bool; 3],
) -> (Vec<Vec3>, Vec<f64>) {
    x.into_iter()
        .zip(d)
        .filter(|(p, di)| {
            (0..3).all(|k| periodic[k] || (p[k] - 0.5 * di >= lo[k] && p[k] + 0.5 * di <= hi[k]))
        })
        .unzip()
}
