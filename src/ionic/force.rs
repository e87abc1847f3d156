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
//! To add an estimator, give it a column in [`Sample`] and it gets block errors for free.

/// One sample of the three fluctuating parts [kT/nm].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    pub electrostatic: f64,
    pub contact: f64,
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
