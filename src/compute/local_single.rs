//! What LAMMPS 29Sep2021 `PairGranular::single()` reports for one pair, for `compute pair/local`:
//! the pair force re-evaluated from the *current* positions, velocities and spins and the
//! *stored* contact history, without advancing or capping the history. At output time the
//! velocities have been through `final_integrate`, so these numbers differ slightly from the
//! force that moved the particles; this is what lmp writes, so it is what we write.
//!
//! Quirks of the 2021 single() kept on purpose (they change the numbers):
//! - contact test `rsq <= radsum^2` (the force loop uses `<`); for JKR the test uses
//!   `radsum + pulloff` where the force loop uses `radsum - pulloff`;
//! - the twisting torque p9 is reported only when it exceeds the Coulomb-like cap, as
//!   `-Mtcrit sign(twist rate)`; below the cap single() reports 0;
//! - without rolling but with twisting, the rolling outputs are reported as 0.
//!
//! To extend: the normal force and damping are `contact/granular.rs`'s own (`Normal::force`,
//! `Damping::prefactor`); a new tangential, rolling or twisting sub-model needs its branch here
//! as well as there.

use crate::contact::{jkr_pulloff_overlap, reff, GranularLaw, NormalKind};
use crate::contact::{Rolling, TangentialKind, Twisting};
use crate::math::Vec3;

/// LAMMPS single(): `fforce` (normal force / r) and the 12 `svector` extras.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Single {
    pub fforce: f64,
    /// fs1 fs2 fs3 fs fr1 fr2 fr3 fr magtortwist delx dely delz.
    pub extra: [f64; 12],
}

/// Number of `pN` extras pair granular provides.
pub const SINGLE_EXTRA: usize = 12;

/// Kinematics of one pair: `dx` = x_i - x_j (nearest image).
pub struct PairState {
    pub dx: Vec3,
    pub ri: f64,
    pub rj: f64,
    pub meff: f64,
    pub vi: Vec3,
    pub vj: Vec3,
    pub omegai: Vec3,
    pub omegaj: Vec3,
}

const PI: f64 = std::f64::consts::PI;

/// LAMMPS `single()` for a `pair_style granular` pair with history slice `h`.
pub fn granular_single(g: &GranularLaw, s: &PairState, h: &[f64]) -> Single {
    let radsum = s.ri + s.rj;
    let reff = reff(s.ri, s.rj);
    let rsq = s.dx.x * s.dx.x + s.dx.y * s.dx.y + s.dx.z * s.dx.z;
    let nm = &g.normal;
    let touch = if nm.kind == NormalKind::Jkr {
        let d = radsum + jkr_pulloff_overlap(nm, reff);
        rsq <= d * d
    } else {
        rsq <= radsum * radsum
    };
    if !touch {
        return Single::default();
    }
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let n = Vec3::new(s.dx.x * rinv, s.dx.y * rinv, s.dx.z * rinv);
    let vr = s.vi - s.vj;
    let vnnr = vr.x * n.x + vr.y * n.y + vr.z * n.z;
    let vt = Vec3::new(vr.x - n.x * vnnr, vr.y - n.y * vnnr, vr.z - n.z * vnnr);
    let wr = Vec3::new(
        s.ri * s.omegai.x + s.rj * s.omegaj.x,
        s.ri * s.omegai.y + s.rj * s.omegaj.y,
        s.ri * s.omegai.z + s.rj * s.omegaj.z,
    );
    let delta = radsum - r;
    let dr = delta * reff;

    // ---- normal
    let (fne, knfac, a) = nm.force(delta, dr, reff);
    let damp_prefactor = g.damping.prefactor(s.meff, knfac, a);
    let fdamp = -damp_prefactor * vnnr;
    let mut fntot = fne + fdamp;
    if g.limit_damping && fntot < 0.0 {
        fntot = 0.0;
    }

    // ---- tangential, from the stored history
    let vtr = Vec3::new(
        vt.x - (n.z * wr.y - n.y * wr.z),
        vt.y - (n.x * wr.z - n.z * wr.x),
        vt.z - (n.y * wr.x - n.x * wr.y),
    );
    let vrel = (vtr.x * vtr.x + vtr.y * vtr.y + vtr.z * vtr.z).sqrt();
    let fncrit = match nm.kind {
        NormalKind::Jkr => (fne + 2.0 * (3.0 * PI * nm.coh * reff)).abs(),
        NormalKind::Dmt => (fne + 2.0 * (4.0 * PI * nm.coh * reff)).abs(),
        _ => fntot.abs(),
    };
    let tg = &g.tangential;
    let fscrit = tg.mu * fncrit;
    let mut k_t = tg.kt;
    let damp_t = tg.xgammat * damp_prefactor;
    let (mut fs1, mut fs2, mut fs3, mut fs);
    if tg.kind.has_history() {
        if tg.kind != TangentialKind::LinearHistory {
            k_t *= a;
        }
        let shrmag = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        if tg.kind.stores_force() {
            fs1 = h[0] - damp_t * vtr.x;
            fs2 = h[1] - damp_t * vtr.y;
            fs3 = h[2] - damp_t * vtr.z;
        } else {
            fs1 = -k_t * h[0] - damp_t * vtr.x;
            fs2 = -k_t * h[1] - damp_t * vtr.y;
            fs3 = -k_t * h[2] - damp_t * vtr.z;
        }
        fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
        if fs > fscrit {
            if shrmag != 0.0 {
                fs1 *= fscrit / fs;
                fs2 *= fscrit / fs;
                fs3 *= fscrit / fs;
                fs *= fscrit / fs;
            } else {
                (fs1, fs2, fs3, fs) = (0.0, 0.0, 0.0, 0.0);
            }
        }
    } else {
        let fsv = damp_t * vrel;
        let ft = if vrel != 0.0 {
            fscrit.min(fsv) / vrel
        } else {
            0.0
        };
        fs1 = -ft * vtr.x;
        fs2 = -ft * vtr.y;
        fs3 = -ft * vtr.z;
        fs = ft * vrel;
    }

    // ---- rolling and twisting
    let relrot = s.omegai - s.omegaj;
    let (mut fr1, mut fr2, mut fr3, mut fr) = (0.0, 0.0, 0.0, 0.0);
    if let Rolling::Sds { k, gamma, mu } = g.rolling {
        let o = g.layout.rolling;
        let vrl1 = reff * (relrot.y * n.z - relrot.z * n.y);
        let vrl2 = reff * (relrot.z * n.x - relrot.x * n.z);
        let vrl3 = reff * (relrot.x * n.y - relrot.y * n.x);
        let rollmag = (h[o] * h[o] + h[o + 1] * h[o + 1] + h[o + 2] * h[o + 2]).sqrt();
        fr1 = -k * h[o] - gamma * vrl1;
        fr2 = -k * h[o + 1] - gamma * vrl2;
        fr3 = -k * h[o + 2] - gamma * vrl3;
        let frcrit = mu * fncrit;
        fr = (fr1 * fr1 + fr2 * fr2 + fr3 * fr3).sqrt();
        if fr > frcrit {
            if rollmag != 0.0 {
                fr1 *= frcrit / fr;
                fr2 *= frcrit / fr;
                fr3 *= frcrit / fr;
                fr *= frcrit / fr;
            } else {
                (fr1, fr2, fr3, fr) = (0.0, 0.0, 0.0, 0.0);
            }
        }
    }
    let magtortwist = match g.twisting {
        Twisting::None => 0.0,
        tw => {
            let magtwist = relrot.x * n.x + relrot.y * n.y + relrot.z * n.z;
            let (k_tw, damp_tw, mu_tw) = match tw {
                Twisting::Marshall => (
                    0.5 * k_t * a * a,
                    0.5 * damp_t * a * a,
                    2.0 / 3.0 * a * tg.mu,
                ),
                Twisting::Sds { k, gamma, mu } => (k, gamma, mu),
                Twisting::None => unreachable!("matched above"),
            };
            let m = -k_tw * h[g.layout.twisting] - damp_tw * magtwist;
            let sign = (magtwist > 0.0) as i32 as f64 - (magtwist < 0.0) as i32 as f64;
            let mtcrit = mu_tw * fncrit;
            if m.abs() > mtcrit {
                -mtcrit * sign
            } else {
                0.0 // sic: LAMMPS 2021 single()
            }
        }
    };
    Single {
        fforce: fntot * rinv,
        extra: [
            fs1,
            fs2,
            fs3,
            fs,
            fr1,
            fr2,
            fr3,
            fr,
            magtortwist,
            s.dx.x,
            s.dx.y,
            s.dx.z,
        ],
    }
}
