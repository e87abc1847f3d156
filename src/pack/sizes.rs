//! Particle diameters: one size, or a distribution drawn from the seeded stream.
//!
//! * `Mono(d)`: every sphere d.
//! * `Uniform { mean, spread }`: uniform in [mean (1 - spread), mean (1 + spread)].
//! * `Lognormal { median, sigma }`: ln d normal with mean ln(median) and deviation sigma,
//!   truncated to [median e^-3sigma, median e^3sigma] (redrawn outside) so the cell size stays bounded.
//!
//! To add a distribution: a variant, its arm in [`Sizes::sample`] and [`Sizes::max`], and its
//! spelling in [`Sizes::parse`].

use crate::error::{Error, Result};
use crate::xoshiro::Rng;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sizes {
    Mono(f64),
    Uniform { mean: f64, spread: f64 },
    Lognormal { median: f64, sigma: f64 },
}

pub const DISTRIBUTIONS: &[&str] = &["mono", "uniform", "lognormal"];

impl Sizes {
    /// From the `--diameter` value and `--dist NAME[:SPREAD]`.
    pub fn parse(diameter: f64, dist: &str) -> Result<Sizes> {
        if !(diameter.is_finite() && diameter > 0.0) {
            return Err(Error::new(format!(
                "pack: --diameter must be a positive length, got {diameter}"
            )));
        }
        let (name, spread) = match dist.split_once(':') {
            Some((n, s)) => {
                let v: f64 = s.parse().map_err(|_| {
                    Error::new(format!("pack: --dist {dist}: '{s}' is not a number"))
                })?;
                (n, Some(v))
            }
            None => (dist, None),
        };
        let need = |what: &str, lim: f64| -> Result<f64> {
            match spread {
                Some(v) if v.is_finite() && v >= 0.0 && v < lim => Ok(v),
                Some(v) => Err(Error::new(format!(
                    "pack: --dist {name}: {what} must be in [0, {lim}), got {v}"
                ))),
                None => Err(Error::new(format!(
                    "pack: --dist {name} needs a {what}: {name}:VALUE"
                ))),
            }
        };
        Ok(match name {
            "mono" => Sizes::Mono(diameter),
            "uniform" => Sizes::Uniform {
                mean: diameter,
                spread: need("relative half-width", 1.0)?,
            },
            "lognormal" => Sizes::Lognormal {
                median: diameter,
                sigma: need("log standard deviation", 0.5)?,
            },
            _ => {
                return Err(Error::new(format!(
                    "pack: unknown --dist '{name}' (known: {})",
                    DISTRIBUTIONS.join(", ")
                )))
            }
        })
    }

    /// One diameter.
    pub fn sample(&self, rng: &mut Rng) -> f64 {
        match *self {
            Sizes::Mono(d) => d,
            Sizes::Uniform { mean, spread } => mean * (1.0 + spread * (2.0 * rng.uniform() - 1.0)),
            Sizes::Lognormal { median, sigma } => loop {
                let g = rng.gaussian();
                if g.abs() <= 3.0 {
                    return median * (sigma * g).exp();
                }
            },
        }
    }

    /// The largest diameter the distribution can produce.
    pub fn max(&self) -> f64 {
        match *self {
            Sizes::Mono(d) => d,
            Sizes::Uniform { mean, spread } => mean * (1.0 + spread),
            Sizes::Lognormal { median, sigma } => median * (3.0 * sigma).exp(),
        }
    }

    /// Mean diameter (for normalising distances).
    pub fn mean(&self) -> f64 {
        match *self {
            Sizes::Mono(d) => d,
            Sizes::Uniform { mean, .. } => mean,
            // untruncated mean; the 3-sigma truncation changes it by < 1e-3 relative
            Sizes::Lognormal { median, sigma } => median * (0.5 * sigma * sigma).exp(),
        }
    }

    pub fn is_mono(&self) -> bool {
        matches!(self, Sizes::Mono(_))
            || matches!(self, Sizes::Uniform { spread, .. } if *spread == 0.0)
            || matches!(self, Sizes::Lognormal { sigma, .. } if *sigma == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_and_lognormal_moments() {
        let mut r = Rng::new(3);
        let u = Sizes::parse(5.0, "uniform:0.2").unwrap();
        let l = Sizes::parse(5.0, "lognormal:0.1").unwrap();
        let n = 100_000;
        let (mut su, mut sl, mut sl2) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let d = u.sample(&mut r);
            assert!((4.0..=6.0).contains(&d));
            su += d;
            let e = l.sample(&mut r).ln() - 5f64.ln();
            sl += e;
            sl2 += e * e;
        }
        assert!((su / n as f64 - 5.0).abs() < 0.01);
        assert!((sl / n as f64).abs() < 2e-3);
        // truncation at 3 sigma lowers the variance by ~2.7 %
        let sd = (sl2 / n as f64).sqrt();
        assert!((sd - 0.1 * 0.986).abs() < 2e-3, "{sd}");
    }

    #[test]
    fn bad_distributions_are_rejected() {
        assert!(Sizes::parse(-1.0, "mono").is_err());
        assert!(Sizes::parse(5.0, "uniform").is_err());
        assert!(Sizes::parse(5.0, "uniform:1.5").is_err());
        let e = Sizes::parse(5.0, "gamma:0.1").unwrap_err();
        assert!(e.msg.contains("lognormal"), "{}", e.msg);
    }
}
