//! Mean-force estimators on a macro-ion along the line of centres (report eq 10-11) and their
//! statistics.
//!
//! Sign: positive = repulsion (the force on each macro-ion points away from the other); the
//! two macro-ions' projections are averaged, which halves the variance for free.
//!
//! * direct term: the Ewald force of one macro-ion's charge on the other (with images);
//! * electrostatic term: the Ewald force of all small ions on the macro-ion, averaged;
//! * contact term (eq 11): F_hs = kT (<N_in> - <N_out>) / dr, where N_in (N_out) counts the ions
//!   a virtual displacement dr of the macro-ion towards (away from) the other would overlap:
//!   collisions in front push the spheres apart, those behind pull them together. As dr -> 0
//!   this is kT times the contact density integrated over the projected area (the contact
//!   theorem); the bias is O(dr).
//!
//! * second route, virtual displacements (free-energy perturbation): displace a macro-ion by
//!   +-dr along the line of centres, all ions frozen; with w = exp(-dU/kT), zero on overlap,
//!   A(r +- dr) - A(r) = -kT ln <w_+->, so F = -dA/dr = kT (ln<w_out> - ln<w_in>) / (2 dr)
//!   (error O(dr^2)). It prices the electrostatics and the collisions together, through the
//!   energy rather than the forces, so agreement with the force route checks both
//!   ([`virtual_force`], jackknife errors over blocks).
//!
//! To add an estimator, give it a column in [`Sample`] and it gets block errors for free.

/// One sample of the three fluctuating parts [kT/nm].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    pub electrostatic: f64,
    pub contact: f64,
    /// ln of the Boltzmann factors of the outward and inward virtual displacements of each
    /// macro-ion (-inf on overlap).
    pub ln_w_out: [f64; 2],
    pub ln_w_in: [f64; 2],
}

/// Mean and standard error from block averaging.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    pub mean: f64,
    pub err: f64,
}

impl Estimate {
    pub fn scaled(self, s: f64) -> Estimate {
        Estimate {
            mean: self.mean * s,
            err: self.err * s.abs(),
        }
    }
}

/// Block average of a time series: split into `blocks` equal blocks (the remainder at the start
/// is dropped), error = standard deviation of the block means / sqrt(blocks).
pub fn block_average(x: &[f64], blocks: usize) -> Estimate {
    let n = x.len();
    if n == 0 {
        return Estimate {
            mean: f64::NAN,
            err: f64::NAN,
        };
    }
    let b = blocks.clamp(1, n);
    let len = n / b;
    let start = n - b * len;
    let means: Vec<f64> = (0..b)
        .map(|k| {
            x[start + k * len..start + (k + 1) * len]
                .iter()
                .sum::<f64>()
                / len as f64
        })
        .collect();
    let mean = means.iter().sum::<f64>() / b as f64;
    let err = if b > 1 {
        let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (b - 1) as f64;
        (var / b as f64).sqrt()
    } else {
        f64::NAN
    };
    Estimate { mean, err }
}

/// ln of the mean of exp(x) over the values, without overflow.
fn ln_mean_exp<'a>(x: impl Iterator<Item = &'a f64> + Clone) -> f64 {
    let max = x.clone().cloned().fold(f64::NEG_INFINITY, f64::max);
    if max == f64::NEG_INFINITY {
        return f64::NEG_INFINITY;
    }
    let (mut sum, mut n) = (0.0, 0usize);
    for &v in x {
        sum += (v - max).exp();
        n += 1;
    }
    max + (sum / n as f64).ln()
}

/// The virtual-displacement (free-energy) route to the mean force [kT/nm] from the samples'
/// Boltzmann factors, both macro-ions pooled, with a jackknife error over `blocks` blocks.
pub fn virtual_force(samples: &[Sample], dr: f64, blocks: usize) -> Estimate {
    let f = |s: &[Sample], skip: std::ops::Range<usize>| -> f64 {
        let keep = |k: &usize| !skip.contains(k);
        let outs: Vec<f64> = (0..s.len())
            .filter(keep)
            .flat_map(|k| s[k].ln_w_out)
            .collect();
        let ins: Vec<f64> = (0..s.len())
            .filter(keep)
            .flat_map(|k| s[k].ln_w_in)
            .collect();
        (ln_mean_exp(outs.iter()) - ln_mean_exp(ins.iter())) / (2.0 * dr)
    };
    let n = samples.len();
    let b = blocks.clamp(1, n.max(1));
    let mean = f(samples, 0..0);
    if b < 2 || n == 0 {
        return Estimate {
            mean,
            err: f64::NAN,
        };
    }
    let len = n / b;
    let jack: Vec<f64> = (0..b).map(|k| f(samples, k * len..(k + 1) * len)).collect();
    let jm = jack.iter().sum::<f64>() / b as f64;
    let var = jack.iter().map(|x| (x - jm).powi(2)).sum::<f64>() * (b - 1) as f64 / b as f64;
    Estimate {
        mean,
        err: var.sqrt(),
    }
}

/// The contact-term sample from the two virtual-displacement counts [kT/nm].
#[inline]
pub fn contact_force(n_in: usize, n_out: usize, dr: f64) -> f64 {
    (n_in as f64 - n_out as f64) / dr
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_average_of_independent_samples_has_the_standard_error() {
        let mut r = crate::xoshiro::Rng::new(3);
        let x: Vec<f64> = (0..40_000).map(|_| r.uniform()).collect();
        let e = block_average(&x, 20);
        let want = (1.0f64 / 12.0 / 40_000.0).sqrt();
        assert!((e.mean - 0.5).abs() < 4.0 * want);
        assert!((e.err / want - 1.0).abs() < 0.5, "{} vs {want}", e.err);
    }

    /// Synthetic weights: ln w_out ~ N(-a, s^2), ln w_in ~ N(+a, s^2) give
    /// <w_out> = exp(-a + s^2/2), <w_in> = exp(a + s^2/2), so F = -a/dr exactly.
    #[test]
    fn virtual_route_of_gaussian_energies() {
        let mut r = crate::xoshiro::Rng::new(5);
        let (a, sd, dr) = (0.3, 0.5, 0.02);
        let samples: Vec<Sample> = (0..20_000)
            .map(|_| Sample {
                ln_w_out: [-a + sd * r.gaussian(), -a + sd * r.gaussian()],
                ln_w_in: [a + sd * r.gaussian(), a + sd * r.gaussian()],
                ..Default::default()
            })
            .collect();
        let e = virtual_force(&samples, dr, 20);
        let want = -a / dr;
        assert!(e.err > 0.0 && e.err < 0.05 * want.abs(), "{e:?}");
        assert!((e.mean - want).abs() < 4.0 * e.err, "{e:?} vs {want}");
        // an overlap in every inward displacement: infinitely repulsive... outward-only weights
        let blocked: Vec<Sample> = samples
            .iter()
            .map(|s| Sample {
                ln_w_in: [f64::NEG_INFINITY; 2],
                ..*s
            })
            .collect();
        assert_eq!(virtual_force(&blocked, dr, 20).mean, f64::INFINITY);
    }

    #[test]
    fn block_average_sees_correlation() {
        // a series that is constant over runs of 100: naive error would be 10x too small
        let mut r = crate::xoshiro::Rng::new(4);
        let mut x = Vec::new();
        for _ in 0..400 {
            let v = r.uniform();
            x.extend(std::iter::repeat_n(v, 100));
        }
        let e = block_average(&x, 20);
        let want = (1.0f64 / 12.0 / 400.0).sqrt();
        assert!(e.err > 0.5 * want, "{} vs {want}", e.err);
    }
}
