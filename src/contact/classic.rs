//! The pre-`granular` styles `gran/hooke`, `gran/hooke/history`, `gran/hertz/history`
//! (pair_gran_hooke.cpp, pair_gran_hooke_history.cpp, pair_gran_hertz_history.cpp, 2021).
//! Differences from `granular` that we keep: the shear displacement is updated *before* it is
//! projected onto the tangent plane, and the projection does not restore its length; the
//! tangential damping is meff*gammat (not a fraction of the normal damping).

use super::{ClassicLaw, ClassicStyle, Contact, ContactForce};
use crate::math::Vec3;

impl ClassicLaw {
    pub(super) fn compute(&self, c: &Contact, h: &mut [f64]) -> ContactForce {
        let r2 = c.dx.norm2();
        let radsum = c.ri + c.rj;
        if r2 >= radsum * radsum {
            h.iter_mut().for_each(|x| *x = 0.0);
            return ContactForce::APART;
        }
        let r = r2.sqrt();
        let rinv = 1.0 / r;
        let rsqinv = 1.0 / r2;
        let dx = c.dx;

        let vr = c.vi - c.vj;
        let vnnr = vr.dot(dx);
        let vt = vr - dx * (vnnr * rsqinv);
        let wr = (c.omegai * c.ri + c.omegaj * c.rj) * rinv;
        let vtr = vt - wr.cross(dx);

        let damp = c.meff * self.gamman * vnnr * rsqinv;
        let mut ccel = self.kn * (radsum - r) * rinv - damp;
        // Hertz: every stiffness and damping scales with sqrt(overlap * R*)
        let poly = match self.style {
            ClassicStyle::HertzHistory => {
                let p = ((radsum - r) * super::granular::reff(c.ri, c.rj)).sqrt();
                ccel *= p;
                p
            }
            _ => 1.0,
        };
        if self.limit_damping && ccel < 0.0 {
            ccel = 0.0;
        }
        let fn_cap = self.xmu * (ccel * r).abs();

        let fs = match self.style {
            ClassicStyle::Hooke => {
                let vrel = vtr.norm();
                let fsv = c.meff * self.gammat * vrel;
                let ft = if vrel != 0.0 {
                    fn_cap.min(fsv) / vrel
                } else {
                    0.0
                };
                vtr * (-ft)
            }
            ClassicStyle::HookeHistory | ClassicStyle::HertzHistory => {
                let mut s = Vec3::new(h[0], h[1], h[2]);
                if c.history_update {
                    s += vtr * c.dt;
                }
                let shrmag = s.norm();
                if c.history_update {
                    let rsht = s.dot(dx) * rsqinv;
                    s -= dx * rsht;
                }
                let mut fs = (s * self.kt + vtr * (c.meff * self.gammat)) * (-poly);
                let fsmag = fs.norm();
                if fsmag > fn_cap {
                    if shrmag != 0.0 {
                        let dv = vtr * (c.meff * self.gammat / self.kt);
                        s = (s + dv) * (fn_cap / fsmag) - dv;
                        fs *= fn_cap / fsmag;
                    } else {
                        fs = Vec3::ZERO;
                    }
                }
                h[0] = s.x;
                h[1] = s.y;
                h[2] = s.z;
                fs
            }
        };

        let f = dx * ccel + fs;
        let tor = dx.cross(fs) * rinv;
        ContactForce {
            f,
            torque_i: tor * (-c.ri),
            torque_j: tor * (-c.rj),
            touching: true,
            fn_: ccel * r,
            ft: fs.norm(),
            overlap: radsum - r,
        }
    }
}
