//! Evaluation of one `pair_style granular` contact, in the fixed LAMMPS 2021 order:
//! normal, damping, limit_damping, friction limit (Fncrit), tangential, rolling, twisting.
//! Formulas follow pair_granular.cpp of the 29 Sep 2021 release (verified against `lmp`, see
//! `lmp_tests.rs`); comments name the quirks we keep on purpose.
//!
//! Extensions for the report's C-S-H law (docs/contact-law.md), each reducing to LAMMPS in a
//! tested limit: `contact_gap` shifts where contact starts (overlap ri + rj + g0 - r, contact
//! point half the gap beyond each surface), the `*/static` tangential models add the
//! static/dynamic sliding state machine on top of LAMMPS's history spring (cap mu_d Fn while
//! sliding), and `rolling csh` is a capped torsion spring on the rolling angle (cap f_R d Fn).

use super::models::*;
use super::{Contact, ContactForce, GranularLaw};
use crate::math::Vec3;

/// LAMMPS' threshold for re-projecting a history vector onto the tangent plane.
const EPSILON: f64 = 1e-10;
// LAMMPS' literals, kept digit for digit so the JKR root is bit-compatible
#[allow(clippy::excessive_precision)]
const PI27SQ: f64 = 266.479_318_829_412_648_028_66; // 27 pi^2
const THREEROOT3: f64 = 5.196_152_422_706_632; // 3 sqrt(3)
const SIXROOT6: f64 = 14.696_938_456_699_067; // 6 sqrt(6)
#[allow(clippy::excessive_precision)]
const INVROOT6: f64 = 0.408_248_290_463_863_07; // 1/sqrt(6)

impl Normal {
    /// Elastic normal force, its stiffness factor and the contact radius a for overlap
    /// `delta` (dr = delta reff), as pair_granular.cpp 2021; shared with compute pair/local.
    #[inline(always)]
    pub(crate) fn force(&self, delta: f64, dr: f64, reff: f64) -> (f64, f64, f64) {
        use std::f64::consts::PI;
        match self.kind {
            NormalKind::Jkr => {
                let e = self.k * 0.75;
                let coh = self.coh;
                let r_2 = reff * reff;
                let dr2 = dr * dr;
                let t0 = coh * coh * r_2 * r_2 * e;
                let t1 = PI27SQ * t0;
                let t2 = 8.0 * dr * dr2 * e * e * e;
                let t3 = 4.0 * dr2 * e;
                let sqrt1 = (t0 * (t1 + 2.0 * t2)).max(0.0);
                let t4 = (t1 + t2 + THREEROOT3 * PI * sqrt1.sqrt()).cbrt();
                let t5 = t3 / t4 + t4 / e;
                let t6 = (2.0 * dr + t5).max(0.0).sqrt();
                let sqrt3 = (4.0 * dr - t5 + SIXROOT6 * coh * PI * r_2 / (e * t6)).max(0.0);
                let a = INVROOT6 * (t6 + sqrt3.sqrt());
                let a2 = a * a;
                let knfac = self.k * a;
                let fne = knfac * a2 / reff - 2.0 * PI * a2 * (4.0 * coh * e / (PI * a)).sqrt();
                (fne, knfac, a)
            }
            kind => {
                let a = dr.sqrt();
                let (mut fne, knfac) = match kind {
                    NormalKind::Hooke => (self.k * delta, self.k),
                    _ => (self.k * delta * a, self.k * a),
                };
                if kind == NormalKind::Dmt {
                    fne -= 4.0 * PI * self.coh * reff;
                }
                (fne, knfac, a)
            }
        }
    }
}

impl Damping {
    /// The normal damping prefactor (coefficient times the model's factor).
    #[inline(always)]
    pub(crate) fn prefactor(&self, meff: f64, knfac: f64, a: f64) -> f64 {
        self.coeff
            * match self.kind {
                DampingKind::Velocity => 1.0,
                DampingKind::MassVelocity => meff,
                DampingKind::Viscoelastic => a * meff,
                DampingKind::Tsuji => (meff * knfac).sqrt(),
            }
    }
}

/// Effective radius; rj = 0 is a flat wall (infinite radius), as fix wall/gran does it.
#[inline(always)]
pub fn reff(ri: f64, rj: f64) -> f64 {
    if rj == 0.0 {
        ri
    } else {
        ri * rj / (ri + rj)
    }
}

/// JKR pull-off overlap (negative: the contact survives until the centres are this much
/// beyond touching), LAMMPS `pulloff_distance`.
#[inline]
pub fn jkr_pulloff_overlap(normal: &Normal, reff: f64) -> f64 {
    if reff <= 0.0 {
        return 0.0;
    }
    let e = normal.k * 0.75;
    let a = (9.0 * std::f64::consts::PI * normal.coh * reff * reff / (4.0 * e)).cbrt();
    a * a / reff - 2.0 * (std::f64::consts::PI * normal.coh * a / e).sqrt()
}

/// Project a history vector onto the plane normal to n and restore its length, when its
/// normal part matters (`|h.n| * k > EPSILON * cap`). Returns nothing; edits in place.
#[inline(always)]
fn reproject(h: &mut [f64], n: Vec3, stiffness: f64, cap: f64) {
    let hv = Vec3::new(h[0], h[1], h[2]);
    let dotn = hv.dot(n);
    if dotn.abs() * stiffness > EPSILON * cap {
        let mag = hv.norm();
        let p = hv - n * dotn;
        let pm = p.norm();
        let s = if pm > 0.0 { mag / pm } else { 0.0 };
        h[0] = p.x * s;
        h[1] = p.y * s;
        h[2] = p.z * s;
    }
}

impl GranularLaw {
    /// Centre distance below which the pair interacts: ri + rj + g0 (`contact_gap`), plus the
    /// JKR pull-off range.
    #[inline]
    pub fn interaction_distance(&self, ri: f64, rj: f64) -> f64 {
        let touch = ri + rj + self.normal.gap;
        if self.normal.kind == NormalKind::Jkr {
            touch - jkr_pulloff_overlap(&self.normal, reff(ri, rj))
        } else {
            touch
        }
    }

    /// Whether the pair is in contact at squared distance r2 (JKR: hysteresis on `touched`).
    #[inline(always)]
    pub(super) fn touching(&self, r2: f64, radsum: f64, reff: f64, touched: bool) -> bool {
        if self.normal.kind == NormalKind::Jkr && touched {
            let d = radsum - jkr_pulloff_overlap(&self.normal, reff);
            r2 < d * d
        } else {
            r2 < radsum * radsum
        }
    }

    /// `wall`: fix wall/gran applies the tangential torque with lever ri, pairs with ri - delta/2.
    ///
    /// `contact_gap` g0: every surface carries half the gap, so the contact behaves as between
    /// spheres of radii ri + g0/2 and rj + g0/2 (wall: ri + g0/2 against a plane moved by g0/2)
    /// for the contact point (levers, contact-point velocity), while R* stays r_i r_j/(r_i + r_j)
    /// of the true radii (report eq 15). g0 = 0 is LAMMPS bit for bit.
    // always inlined: the pair loop then drops the pair/local-only outputs (ft's sqrt)
    #[inline(always)]
    pub(crate) fn compute(&self, c: &Contact, h: &mut [f64], wall: bool) -> ContactForce {
        let lay = &self.layout;
        let r2 = c.dx.norm2();
        let gap = self.normal.gap;
        let radsum = c.ri + c.rj + gap;
        let (ri_c, rj_c) = (c.ri + 0.5 * gap, c.rj + 0.5 * gap);
        let reff = reff(c.ri, c.rj);
        let touched = lay.jkr_touch.is_some_and(|k| h[k] != 0.0);
        if !self.touching(r2, radsum, reff, touched) {
            h.iter_mut().for_each(|x| *x = 0.0);
            return ContactForce::APART;
        }
        let r = r2.sqrt();
        let n = c.dx * (1.0 / r);
        let vr = c.vi - c.vj;
        let vnnr = vr.dot(n);
        let delta = radsum - r;
        let dr = delta * reff;

        // ---- normal
        let nm = &self.normal;
        let (fne, knfac, a) = nm.force(delta, dr, reff);
        if nm.kind == NormalKind::Jkr {
            if let Some(k) = lay.jkr_touch {
                h[k] = 1.0;
            }
        }

        // ---- damping
        let damp_prefactor = self.damping.prefactor(c.meff, knfac, a);
        let mut fntot = fne - damp_prefactor * vnnr;
        if self.limit_damping && fntot < 0.0 {
            fntot = 0.0;
        }

        // ---- friction limit: cohesive laws measure it from the pull-off force
        let fncrit = match nm.kind {
            NormalKind::Jkr => (fne + 2.0 * 3.0 * std::f64::consts::PI * nm.coh * reff).abs(),
            NormalKind::Dmt => (fne + 2.0 * 4.0 * std::f64::consts::PI * nm.coh * reff).abs(),
            _ => fntot.abs(),
        };

        // ---- tangential
        let vt = vr - n * vnnr;
        let wr = c.omegai * ri_c + c.omegaj * rj_c;
        let vtr = vt - wr.cross(n);
        let tg = &self.tangential;
        let fscrit = tg.mu * fncrit;
        let mut k_t = tg.kt;
        let damp_t = tg.xgammat * damp_prefactor;
        let fs = if tg.kind.has_history() {
            let ht = &mut h[0..lay.tangential_len];
            if tg.kind.is_mindlin() {
                k_t *= a;
                // on unloading (smaller contact radius) shrink the stored displacement/force
                if tg.kind.rescales() && a < ht[3] {
                    let factor = a / ht[3];
                    ht[0] *= factor;
                    ht[1] *= factor;
                    ht[2] *= factor;
                }
            }
            let force_hist = tg.kind.stores_force();
            if c.history_update {
                reproject(ht, n, if force_hist { 1.0 } else { k_t }, fscrit);
                if force_hist {
                    ht[0] -= k_t * vtr.x * c.dt;
                    ht[1] -= k_t * vtr.y * c.dt;
                    ht[2] -= k_t * vtr.z * c.dt;
                } else {
                    ht[0] += vtr.x * c.dt;
                    ht[1] += vtr.y * c.dt;
                    ht[2] += vtr.z * c.dt;
                }
                if tg.kind.rescales() {
                    ht[3] = a;
                }
            }
            let hv = Vec3::new(ht[0], ht[1], ht[2]);
            let mut fs = if force_hist {
                hv - vtr * damp_t
            } else {
                hv * (-k_t) - vtr * damp_t
            };
            let fsmag = fs.norm();
            // the force cap if the contact slides this step
            let cap = if tg.kind.static_dynamic() {
                // report 2.5.4: start sliding above mu_s Fn, keep sliding while the trial
                // force stays above mu_d Fn, and slide at mu_d Fn
                let fdcrit = tg.mu_d * fncrit;
                let slide = if ht[3] != 0.0 {
                    fsmag > fdcrit
                } else {
                    fsmag > fscrit
                };
                ht[3] = f64::from(u8::from(slide));
                slide.then_some(fdcrit)
            } else {
                (fsmag > fscrit).then_some(fscrit)
            };
            if let Some(cap) = cap {
                if hv.norm() != 0.0 {
                    // slip: set the spring so that spring + damping sits on the Coulomb cone
                    let target = fs * (cap / fsmag) + vtr * damp_t;
                    let newh = if force_hist {
                        target
                    } else {
                        target * (-1.0 / k_t)
                    };
                    ht[0] = newh.x;
                    ht[1] = newh.y;
                    ht[2] = newh.z;
                    fs *= cap / fsmag;
                } else {
                    fs = Vec3::ZERO;
                }
            }
            fs
        } else {
            // linear_nohistory: viscous friction capped by Coulomb
            let vrel = vtr.norm();
            let fsv = damp_t * vrel;
            let ft = if vrel != 0.0 {
                fscrit.min(fsv) / vrel
            } else {
                0.0
            };
            vtr * (-ft)
        };

        // ---- rolling and twisting
        let relrot = c.omegai - c.omegaj;
        let torroll = match self.rolling {
            Rolling::None => Vec3::ZERO,
            Rolling::Sds { k, gamma, mu } => {
                let o = lay.rolling;
                let hr = &mut h[o..o + 3];
                let vrl = relrot.cross(n) * reff;
                let frcrit = mu * fncrit;
                if c.history_update {
                    reproject(hr, n, k, frcrit);
                    hr[0] += vrl.x * c.dt;
                    hr[1] += vrl.y * c.dt;
                    hr[2] += vrl.z * c.dt;
                }
                let hv = Vec3::new(hr[0], hr[1], hr[2]);
                let mut fr = hv * (-k) - vrl * gamma;
                let frmag = fr.norm();
                if frmag > frcrit {
                    if hv.norm() != 0.0 {
                        let newh = (fr * (frcrit / frmag) + vrl * gamma) * (-1.0 / k);
                        hr[0] = newh.x;
                        hr[1] = newh.y;
                        hr[2] = newh.z;
                        fr *= frcrit / frmag;
                    } else {
                        fr = Vec3::ZERO;
                    }
                }
                n.cross(fr) * reff
            }
            Rolling::Csh { k_m, gamma, f_r } => {
                // report eq 19-20: the history is the rolling angle theta_r (in the contact
                // plane, turned with it like the sds displacement), M = -K_M theta - gamma w_r
                let o = lay.rolling;
                let hr = &mut h[o..o + 3];
                let wrl = relrot - n * relrot.dot(n);
                // centre distance; a wall counts as the particle's mirror image
                let d = if wall { 2.0 * r } else { r };
                let mcrit = f_r * d * fncrit;
                if c.history_update {
                    reproject(hr, n, k_m, mcrit);
                    hr[0] += wrl.x * c.dt;
                    hr[1] += wrl.y * c.dt;
                    hr[2] += wrl.z * c.dt;
                }
                let theta = Vec3::new(hr[0], hr[1], hr[2]);
                let mut m = theta * (-k_m) - wrl * gamma;
                let mmag = m.norm();
                if mmag > mcrit {
                    if theta.norm() != 0.0 {
                        let newh = (m * (mcrit / mmag) + wrl * gamma) * (-1.0 / k_m);
                        hr[0] = newh.x;
                        hr[1] = newh.y;
                        hr[2] = newh.z;
                        m *= mcrit / mmag;
                    } else {
                        m = Vec3::ZERO;
                    }
                }
                m
            }
        };
        let magtortwist = match self.twisting {
            Twisting::None => 0.0,
            tw => {
                let (k_tw, damp_tw, mu_tw) = match tw {
                    // Marshall: from the (already a-scaled) tangential stiffness, eq. 32
                    Twisting::Marshall => (
                        0.5 * k_t * a * a,
                        0.5 * damp_t * a * a,
                        2.0 / 3.0 * a * tg.mu,
                    ),
                    Twisting::Sds { k, gamma, mu } => (k, gamma, mu),
                    Twisting::None => unreachable!(),
                };
                let o = lay.twisting;
                let magtwist = relrot.dot(n);
                if c.history_update {
                    h[o] += magtwist * c.dt;
                }
                let mut m = -k_tw * h[o] - damp_tw * magtwist;
                // LAMMPS takes the sign from the twist rate, not from the torque
                let sign = (magtwist > 0.0) as i32 as f64 - (magtwist < 0.0) as i32 as f64;
                let mtcrit = mu_tw * fncrit;
                if m.abs() > mtcrit {
                    h[o] = (mtcrit * sign - damp_tw * magtwist) / k_tw;
                    m = -mtcrit * sign;
                }
                m
            }
        };

        let f = n * fntot + fs;
        let tor = n.cross(fs);
        let tortwist = n * magtortwist;
        let extra = tortwist + torroll;
        ContactForce {
            f,
            torque_i: tor * (-(if wall { ri_c } else { ri_c - 0.5 * delta })) + extra,
            torque_j: tor * (-(rj_c - 0.5 * delta)) - extra,
            touching: true,
            fn_: fntot,
            ft: fs.norm(),
            overlap: delta,
        }
    }
}
