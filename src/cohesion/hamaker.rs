//! Hamaker's van der Waals interaction of two spheres of radii R1, R2 at surface gap h
//! (DESIGN.md section 2, report eq 12-13 corrected), exact for unequal radii:
//!
//! E(h) = -(A/6) [ 2R1R2/(r^2-(R1+R2)^2) + 2R1R2/(r^2-(R1-R2)^2)
//!                 + ln((r^2-(R1+R2)^2)/(r^2-(R1-R2)^2)) ],   r = R1 + R2 + h,
//!
//! written in h so that nothing cancels at small gaps: r^2-(R1+R2)^2 = h (h + 2R1 + 2R2) and
//! r^2-(R1-R2)^2 = (h + 2R1)(h + 2R2). Its force along the centre line (positive = repulsive) is
//!
//! F(h) = -dE/dh = -(A/6) 64 R1^3 R2^3 r / ( h^2 (h+2R1+2R2)^2 (h+2R1)^2 (h+2R2)^2 ),
//!
//! which tends to the Derjaguin limit -A R*/(6 h^2) (R* = R1R2/(R1+R2)) as h -> 0 and to the
//! point-particle force -(32/3) A R1^3 R2^3 / r^7 as r -> infinity.
//!
//! [`HeldHamaker`] is the report's cohesion law: the force held at its value at `h_hold`
//! (0.45 nm) for smaller gaps and overlaps, and zero beyond a gap cutoff. Units are whatever the
//! caller uses consistently (A is an energy, lengths share one unit).

/// Hamaker interaction energy at gap `h > 0`.
#[inline]
pub fn energy(a: f64, r1: f64, r2: f64, h: f64) -> f64 {
    let s = h * (h + 2.0 * (r1 + r2));
    let d = (h + 2.0 * r1) * (h + 2.0 * r2);
    let p = 2.0 * r1 * r2;
    // d - s = 4 R1 R2 exactly, so ln(s/d) = ln(1 - 4R1R2/d): ln_1p keeps large gaps accurate.
    -(a / 6.0) * (p / s + p / d + (-2.0 * p / d).ln_1p())
}

/// Hamaker force -dE/dh at gap `h > 0` (negative: attraction).
#[inline]
pub fn force(a: f64, r1: f64, r2: f64, h: f64) -> f64 {
    let r = h + r1 + r2;
    let q = h * (h + 2.0 * (r1 + r2)) * (h + 2.0 * r1) * (h + 2.0 * r2);
    let c = r1 * r2;
    -(a / 6.0) * 64.0 * c * c * c * r / (q * q)
}

/// The report's van der Waals law: Hamaker's force for gaps between `h_hold` and `cutoff`,
/// held at its `h_hold` value below (overlaps included), zero beyond `cutoff`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldHamaker {
    /// Hamaker constant (energy).
    pub a: f64,
    /// Gap below which the force is held constant (Table 1: 0.45 nm).
    pub h_hold: f64,
    /// Gap beyond which the force is zero.
    pub cutoff: f64,
}

impl HeldHamaker {
    /// Force (positive = repulsive) at surface gap `gap` between spheres of radii `r1`, `r2`.
    #[inline]
    pub fn force(&self, r1: f64, r2: f64, gap: f64) -> f64 {
        if gap > self.cutoff {
            0.0
        } else {
            force(self.a, r1, r2, gap.max(self.h_hold))
        }
    }
    /// The potential of [`Self::force`]: Hamaker's energy (not shifted at the cutoff), continued
    /// linearly below `h_hold` so that -dE/dh equals the held force; zero beyond `cutoff`.
    pub fn energy(&self, r1: f64, r2: f64, gap: f64) -> f64 {
        if gap > self.cutoff {
            0.0
        } else if gap >= self.h_hold {
            energy(self.a, r1, r2, gap)
        } else {
            let f = force(self.a, r1, r2, self.h_hold);
            energy(self.a, r1, r2, self.h_hold) - f * (gap - self.h_hold)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 16.0; // 1.6e-20 J in zJ

    /// DESIGN.md's dimensionless form: x = h/d1, y = d2/d1.
    fn energy_xy(a: f64, d1: f64, d2: f64, h: f64) -> f64 {
        let (x, y) = (h / d1, d2 / d1);
        let p = x * x + x * y + x;
        -(a / 12.0) * (y / p + y / (p + y) + 2.0 * (p / (p + y)).ln())
    }

    /// Hamaker's form in the centre distance r.
    fn energy_r(a: f64, r1: f64, r2: f64, h: f64) -> f64 {
        let r = r1 + r2 + h;
        let s = r * r - (r1 + r2).powi(2);
        let d = r * r - (r1 - r2).powi(2);
        -(a / 6.0) * (2.0 * r1 * r2 / s + 2.0 * r1 * r2 / d + (s / d).ln())
    }

    #[test]
    fn energy_equals_design_md_and_hamaker_forms_for_unequal_radii() {
        for &(r1, r2) in &[(2.5, 2.5), (2.5, 1.0), (1.0, 4.0), (3.0, 0.2)] {
            for &h in &[0.05, 0.45, 1.0, 3.0] {
                let e = energy(A, r1, r2, h);
                let xy = energy_xy(A, 2.0 * r1, 2.0 * r2, h);
                let r = energy_r(A, r1, r2, h);
                assert!(
                    (e - xy).abs() <= 1e-12 * e.abs(),
                    "{r1} {r2} {h}: {e} vs {xy}"
                );
                assert!(
                    (e - r).abs() <= 1e-12 * e.abs(),
                    "{r1} {r2} {h}: {e} vs {r}"
                );
            }
        }
    }

    #[test]
    fn force_is_minus_the_derivative_of_the_energy() {
        for &(r1, r2) in &[(2.5, 2.5), (2.5, 1.0), (0.7, 3.1)] {
            for &h in &[0.1, 0.45, 1.0, 2.5, 6.0] {
                let dh = 1e-4 * h;
                // Fourth-order central difference.
                let fd = -(-energy(A, r1, r2, h + 2.0 * dh) + 8.0 * energy(A, r1, r2, h + dh)
                    - 8.0 * energy(A, r1, r2, h - dh)
                    + energy(A, r1, r2, h - 2.0 * dh))
                    / (12.0 * dh);
                let f = force(A, r1, r2, h);
                assert!(f < 0.0);
                assert!(
                    (f - fd).abs() <= 1e-7 * f.abs(),
                    "{r1} {r2} {h}: {f} vs {fd}"
                );
            }
        }
    }

    #[test]
    fn force_tends_to_the_derjaguin_limit_at_small_gaps() {
        for &(r1, r2) in &[(2.5, 2.5), (2.5, 1.0)] {
            let rstar = r1 * r2 / (r1 + r2);
            for &h in &[1e-3, 1e-4, 1e-5] {
                let derj = -A * rstar / (6.0 * h * h);
                let rel = (force(A, r1, r2, h) / derj - 1.0).abs();
                // The leading correction is O(h / R).
                assert!(rel < 2.0 * h / rstar, "h {h}: rel {rel}");
                assert!(
                    rel > 0.01 * h / rstar,
                    "h {h}: rel {rel} suspiciously small"
                );
            }
        }
    }

    #[test]
    fn force_tends_to_the_point_particle_limit_at_large_separation() {
        for &(r1, r2) in &[(2.5f64, 2.5f64), (2.5, 1.0)] {
            for &r in &[1e2f64, 1e3, 1e4] {
                let h = r - r1 - r2;
                let point = -(32.0 / 3.0) * A * (r1 * r2).powi(3) / r.powi(7);
                let rel = (force(A, r1, r2, h) / point - 1.0).abs();
                // The leading correction is O((R/r)^2).
                let bound = 10.0 * ((r1 + r2) / r).powi(2);
                assert!(rel < bound, "r {r}: rel {rel}");
            }
            // The energy tends to -(16/9) A R1^3 R2^3 / r^6.
            let r: f64 = 200.0;
            let point = -(16.0 / 9.0) * A * (r1 * r2).powi(3) / r.powi(6);
            let e = energy(A, r1, r2, r - r1 - r2);
            assert!((e / point - 1.0).abs() < 1e-3, "{e} vs {point}");
        }
    }

    #[test]
    fn held_law_is_constant_below_the_threshold_and_zero_beyond_the_cutoff() {
        let law = HeldHamaker {
            a: A,
            h_hold: 0.45,
            cutoff: 3.0,
        };
        let at = force(A, 2.5, 2.5, 0.45);
        assert_eq!(law.force(2.5, 2.5, 0.2), at);
        assert_eq!(law.force(2.5, 2.5, -0.1), at);
        assert_eq!(law.force(2.5, 2.5, 0.45), at);
        assert_eq!(law.force(2.5, 2.5, 1.0), force(A, 2.5, 2.5, 1.0));
        assert_eq!(law.force(2.5, 2.5, 3.01), 0.0);
        // Table 1: two 5 nm spheres at 0.45 nm pull with 11.64 pN, well below Derjaguin's
        // A R*/(6 h^2) = 16.5 pN since h/R* = 0.36 is not small.
        assert!((at + 11.64).abs() < 0.01, "{at}");
        // The continued energy has the held force as its slope.
        let dh = 1e-6;
        let fd = -(law.energy(2.5, 2.5, 0.3 + dh) - law.energy(2.5, 2.5, 0.3 - dh)) / (2.0 * dh);
        assert!((fd - at).abs() < 1e-6 * at.abs());
    }
}
