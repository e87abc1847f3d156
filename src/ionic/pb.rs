//! The spherical Poisson-Boltzmann cell model: one charged hard sphere at the centre of a
//! spherical cell, point ions of valences z_i with fixed numbers N_i (canonical, like the MC
//! box), mean-field densities n_i(r) = n_i(R) exp(-z_i psi(r)), psi in kT/e with psi(R) = 0.
//!
//!   psi'' + (2/r) psi' = -4 pi lb sum_i z_i n_i(r),   Rc <= r <= R,
//!   psi'(R) = 0 (neutral cell),   psi'(Rc) = -Z lb / Rc^2 (Gauss, Z = sphere charge),
//!   4 pi int_Rc^R n_i(r) r^2 dr = N_i.
//!
//! Solved by shooting inwards from the cell wall, where psi = psi' = 0 and the unknowns are the
//! wall densities n_i(R): for neutral ion numbers Gauss's law at Rc follows from the counts, so
//! the conditions are the N_i. Two species (a cation and an anion): the cation wall density is
//! bisected so that its count is right, and inside that the anion wall density so that the
//! cell is neutral. Good at low coupling, where PB is the exact mean-field limit the MC must
//! approach; inward shooting grows like exp(kappa R), so keep kappa (R - Rc) below ~30.
//!
//! To add species, replace the nested bisection by a Newton solve on the log wall densities.

use crate::error::{Error, Result};
use std::f64::consts::PI;

/// The cell-model problem. Lengths in nm.
#[derive(Clone, Debug, PartialEq)]
pub struct PbCell {
    /// Closest approach of an ion centre to the sphere centre [nm].
    pub rc: f64,
    /// Cell radius [nm].
    pub r_cell: f64,
    /// Charge number of the sphere (negative for C-S-H).
    pub z_macro: f64,
    /// (valence, number) of the cation and of the anion.
    pub cation: (f64, f64),
    pub anion: (f64, f64),
    /// Bjerrum length [nm].
    pub lb: f64,
}

/// The solution on a uniform radial grid.
#[derive(Clone, Debug)]
pub struct PbProfile {
    pub r: Vec<f64>,
    pub psi: Vec<f64>,
    /// Densities [1/nm^3] of the cation and of the anion.
    pub n_cation: Vec<f64>,
    pub n_anion: Vec<f64>,
}

impl PbProfile {
    /// Linear interpolation of the cation and anion densities at radius r.
    pub fn density_at(&self, r: f64) -> (f64, f64) {
        let h = self.r[1] - self.r[0];
        let x = ((r - self.r[0]) / h).clamp(0.0, (self.r.len() - 1) as f64 - 1e-9);
        let i = x as usize;
        let t = x - i as f64;
        (
            self.n_cation[i] * (1.0 - t) + self.n_cation[i + 1] * t,
            self.n_anion[i] * (1.0 - t) + self.n_anion[i + 1] * t,
        )
    }
}

/// Integrate inwards from R with wall densities (nc, na); returns the profile and the counts.
fn shoot(cell: &PbCell, nc: f64, na: f64, steps: usize) -> (PbProfile, f64, f64) {
    let (zc, za) = (cell.cation.0, cell.anion.0);
    let h = (cell.r_cell - cell.rc) / steps as f64;
    // y = (psi, psi'); dy/dr = (psi', -2 psi'/r - 4 pi lb rho(psi))
    let rhs = |r: f64, y: [f64; 2]| -> [f64; 2] {
        let rho = zc * nc * (-zc * y[0]).exp() + za * na * (-za * y[0]).exp();
        [y[1], -2.0 * y[1] / r - 4.0 * PI * cell.lb * rho]
    };
    let mut r = vec![0.0; steps + 1];
    let mut psi = vec![0.0; steps + 1];
    let mut y = [0.0, 0.0];
    r[steps] = cell.r_cell;
    for k in (0..steps).rev() {
        let x = r[k + 1];
        let hh = -h;
        let k1 = rhs(x, y);
        let k2 = rhs(
            x + hh / 2.0,
            [y[0] + hh / 2.0 * k1[0], y[1] + hh / 2.0 * k1[1]],
        );
        let k3 = rhs(
            x + hh / 2.0,
            [y[0] + hh / 2.0 * k2[0], y[1] + hh / 2.0 * k2[1]],
        );
        let k4 = rhs(x + hh, [y[0] + hh * k3[0], y[1] + hh * k3[1]]);
        for a in 0..2 {
            y[a] += hh / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]);
        }
        r[k] = cell.rc + k as f64 * h;
        psi[k] = y[0];
    }
    let n_cation: Vec<f64> = psi.iter().map(|p| nc * (-zc * p).exp()).collect();
    let n_anion: Vec<f64> = psi.iter().map(|p| na * (-za * p).exp()).collect();
    // Simpson's rule (steps is even)
    let count = |n: &[f64]| -> f64 {
        let mut s = 0.0;
        for k in 0..=steps {
            let w = if k == 0 || k == steps {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += w * n[k] * r[k] * r[k];
        }
        4.0 * PI * s * h / 3.0
    };
    let (cc, ca) = (count(&n_cation), count(&n_anion));
    (
        PbProfile {
            r,
            psi,
            n_cation,
            n_anion,
        },
        cc,
        ca,
    )
}

/// Bisection of an increasing function of ln x for f(x) = 0, x in (lo, hi).
fn bisect_log(mut lo: f64, mut hi: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi / lo - 1.0 < 1e-14 {
            break;
        }
    }
    (lo * hi).sqrt()
}

impl PbCell {
    /// Solve on `steps` (rounded up to even) radial intervals.
    pub fn solve(&self, steps: usize) -> Result<PbProfile> {
        let steps = steps.max(2).div_ceil(2) * 2;
        let (zc, nc_target) = self.cation;
        let (za, na_target) = self.anion;
        if !(zc > 0.0 && za < 0.0 && nc_target > 0.0 && na_target > 0.0) {
            return Err(Error::new("pb: need a cation and an anion, both present"));
        }
        if !(self.rc > 0.0 && self.r_cell > self.rc && self.lb >= 0.0) {
            return Err(Error::new("pb: need 0 < rc < cell radius and lb >= 0"));
        }
        let net = self.z_macro + zc * nc_target + za * na_target;
        if net.abs() > 1e-9 {
            return Err(Error::new(format!("pb: the cell is not neutral ({net} e)")));
        }
        let v = 4.0 / 3.0 * PI * (self.r_cell.powi(3) - self.rc.powi(3));
        let (cmin, cmax) = (nc_target / v * 1e-12, nc_target / v * 1e3);
        let (amin, amax) = (na_target / v * 1e-12, na_target / v * 1e3);
        // for a given cation wall density, the anion wall density that makes the cell neutral
        // (net ion charge increases with na... decreases: anions are negative)
        let anion_for = |nc: f64| {
            bisect_log(amin, amax, |na| {
                let (_, cc, ca) = shoot(self, nc, na, steps);
                -(self.z_macro + zc * cc + za * ca)
            })
        };
        let nc = bisect_log(cmin, cmax, |nc| {
            let na = anion_for(nc);
            let (_, cc, _) = shoot(self, nc, na, steps);
            cc - nc_target
        });
        let na = anion_for(nc);
        let (p, cc, ca) = shoot(self, nc, na, steps);
        if !p.psi.iter().all(|x| x.is_finite())
            || (cc - nc_target).abs() > 1e-6 * nc_target
            || (ca - na_target).abs() > 1e-6 * na_target
        {
            return Err(Error::new(format!(
                "pb: shooting did not converge (counts {cc}, {ca} for {nc_target}, {na_target}); \
                 the coupling or kappa R is too large for this solver"
            )));
        }
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A weakly charged sphere in a large cell of 1:1 salt: the linearised (Debye-Hueckel)
    /// potential psi(r) = Z lb exp(-kappa (r - a)) / (r (1 + kappa a)) (ψ in kT/e, a = rc).
    #[test]
    fn weak_charge_gives_the_debye_hueckel_potential() {
        let lb = 0.7137;
        let r_cell: f64 = 12.0;
        let rc: f64 = 1.0;
        let z = -0.5;
        let v = 4.0 / 3.0 * PI * (r_cell.powi(3) - rc.powi(3));
        let n_salt = 0.05 * v; // 0.05 /nm^3 = 83 mM
        let cell = PbCell {
            rc,
            r_cell,
            z_macro: z,
            cation: (1.0, n_salt - z),
            anion: (-1.0, n_salt),
            lb,
        };
        let p = cell.solve(4000).unwrap();
        // bulk density = wall density (psi(R) = 0), kappa from it
        let (nb_c, nb_a) = p.density_at(r_cell);
        let kappa = (4.0 * PI * lb * (nb_c + nb_a)).sqrt();
        for r in [1.0, 1.3, 2.0] {
            let i = ((r - rc) / (p.r[1] - p.r[0])).round() as usize;
            let want = z * lb * (-kappa * (r - rc)).exp() / (r * (1.0 + kappa * rc));
            assert!(
                (p.psi[i] - want).abs() < 0.02 * want.abs(),
                "psi({r}) = {} vs DH {want}",
                p.psi[i]
            );
        }
        // Gauss's law at contact holds
        let dpsi = (p.psi[1] - p.psi[0]) / (p.r[1] - p.r[0]);
        let want = -z * lb / (rc * rc);
        assert!((dpsi - want).abs() < 0.01 * want.abs(), "{dpsi} vs {want}");
    }

    #[test]
    fn counts_are_conserved_and_bad_cells_rejected() {
        let cell = PbCell {
            rc: 1.7,
            r_cell: 5.0,
            z_macro: -9.0,
            cation: (1.0, 39.0),
            anion: (-1.0, 30.0),
            lb: 0.7137,
        };
        let p = cell.solve(2000).unwrap();
        // counter-ions accumulate, co-ions are repelled
        assert!(p.n_cation[0] > 2.0 * p.n_cation[2000]);
        assert!(p.n_anion[0] < 0.7 * p.n_anion[2000]);
        let bad = PbCell {
            z_macro: -8.0,
            ..cell.clone()
        };
        assert!(bad.solve(100).is_err());
        let bad = PbCell {
            r_cell: 1.0,
            ..cell
        };
        assert!(bad.solve(100).is_err());
    }
}
