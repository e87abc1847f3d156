//! One sphere-wall contact with the wall's curvature, shared by fix wall/gran and
//! fix wall/gran/region, and the force/torque the particles exert on the wall.
//!
//! The wall enters the contact law through an equivalent partner radius `rwall` (the sphere
//! with the wall's mean curvature at the contact, [`crate::region::SurfaceContact::
//! equivalent_radius`]): 0 flat, > 0 convex (outside a sphere: R; a cylinder: 2R), < 0
//! concave (inside a cylinder: -2R, LAMMPS's convention). The law then sees
//! Reff = r rwall / (r + rwall), as LAMMPS fix wall/gran does.
//! - flat: [`ContactModel::compute_wall`];
//! - convex: the pair law against a virtual sphere of radius rwall behind the surface (same
//!   overlap and normal), with the granular tangential torque lever put back to r (the wall
//!   lever of lmp's fix wall/gran);
//! - concave: no virtual sphere can have Reff > r, so the law's coefficients are scaled by
//!   s = sqrt(Reff/r) (every Hertz stiffness and damping that grows with the contact radius
//!   a = sqrt(Reff delta)). Exact for the classic laws and for granular hertz, hertz/material
//!   with any damping and linear or mindlin tangential models; approximate (flat-wall values
//!   for the Reff-proportional parts) for dmt/jkr cohesion, rolling and marshall twisting.
//!
//! To add a wall kind: compute its `rwall` and call [`wall_force`].

use crate::contact::{
    ClassicStyle, Contact, ContactForce, ContactModel, DampingKind, Law, NormalKind,
};
use crate::math::Vec3;

/// The model with every a-proportional coefficient scaled by s (concave walls).
fn scaled(model: &ContactModel, s: f64) -> ContactModel {
    let mut m = model.clone();
    match &mut m.law {
        Law::Classic(k) => {
            if k.style == ClassicStyle::HertzHistory {
                k.kn *= s;
                k.kt *= s;
                k.gamman *= s;
                k.gammat *= s;
            }
        }
        Law::Granular(g) => {
            if g.normal.kind != NormalKind::Hooke {
                g.normal.k *= s;
                match g.damping.kind {
                    // tsuji: sqrt(m k a) follows the scaled k; viscoelastic: a m
                    DampingKind::Viscoelastic => g.damping.coeff *= s,
                    DampingKind::Tsuji => g.damping.coeff *= s.sqrt(),
                    DampingKind::Velocity | DampingKind::MassVelocity => {}
                }
                if g.tangential.kind.is_mindlin() {
                    g.tangential.kt *= s;
                }
            }
        }
    }
    m
}

/// Force and torque on a sphere from a wall with equivalent radius `rwall`. `c.dx` is the
/// sphere centre minus the nearest wall point, `c.vj` the wall's velocity there; `c.rj` and
/// `c.omegaj` are ignored. `history` as for [`ContactModel::compute`].
#[inline]
pub fn wall_force(
    model: &ContactModel,
    c: &Contact,
    rwall: f64,
    history: &mut [f64],
) -> ContactForce {
    if rwall == 0.0 || !rwall.is_finite() {
        return model.compute_wall(c, history);
    }
    let d = c.dx.norm();
    if rwall > 0.0 {
        let mut v = *c;
        v.rj = rwall;
        v.omegaj = Vec3::ZERO;
        v.dx = c.dx * ((d + rwall) / d);
        let mut f = model.compute(&v, history);
        if f.touching {
            if let Law::Granular(_) = model.law {
                // torque_i + torque_j = -tor (r + rwall - delta); the wall lever is r, the
                // pair lever r - delta/2
                let r = d + rwall;
                let tor = (f.torque_i + f.torque_j) * (-1.0 / r);
                f.torque_i -= tor * (0.5 * f.overlap);
            }
        }
        return f;
    }
    // concave: Reff = r |rw| / (|rw| - r) > r
    let ri = c.ri;
    let reff = ri * rwall / (ri + rwall);
    if reff <= 0.0 {
        // the sphere is larger than the hollow: LAMMPS produces NaN here; treat as flat
        return model.compute_wall(c, history);
    }
    let s = (reff / ri).sqrt();
    scaled(model, s).compute_wall(c, history)
}

/// Running totals of the force and torque the particles exert on a wall.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallLoad {
    pub force: Vec3,
    pub torque: Vec3,
}

impl WallLoad {
    /// Add the reaction of one contact: the particle at `x` got force `f` and torque `t`
    /// (about its centre), so the wall gets -f and the torque that balances the particle's
    /// angular momentum about `reference`: -(t + (x - reference) x f).
    #[inline]
    pub fn add(&mut self, x: Vec3, reference: Vec3, f: Vec3, t: Vec3) {
        self.force -= f;
        self.torque -= t + (x - reference).cross(f);
    }

    /// f_ID[1..6]: fx fy fz tx ty tz.
    pub fn component(&self, i: usize) -> Option<f64> {
        match i {
            1..=3 => Some(self.force[i - 1]),
            4..=6 => Some(self.torque[i - 4]),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Span;
    use crate::input::words::{Command, Word};

    fn model(text: &str) -> ContactModel {
        let mut it = text
            .split_whitespace()
            .map(|t| Word::new(t, Span::synthetic("test")));
        let cmd = Command {
            name: Word::new("fix", Span::synthetic("test")),
            args: it.by_ref().collect(),
        };
        let mut args = cmd.args();
        let law = args.word("law").unwrap();
        if law.as_str() == "granular" {
            ContactModel::parse_granular(&mut args).unwrap()
        } else {
            ContactModel::parse_gran(law.as_str(), &mut args).unwrap()
        }
    }

    fn contact(d: f64) -> Contact {
        Contact {
            dx: Vec3::new(0.0, 0.0, d),
            ri: 2.5,
            rj: 0.0,
            meff: 0.17,
            vi: Vec3::new(0.3, 0.0, -0.2),
            vj: Vec3::ZERO,
            omegai: Vec3::new(0.0, 0.4, 0.1),
            omegaj: Vec3::ZERO,
            dt: 1e-3,
            history_update: true,
        }
    }

    /// Hertz against a convex wall of radius Rw is the two-sphere law with R* = r Rw/(r+Rw):
    /// F = 4/3 E* sqrt(R*) delta^1.5 (closed form, E* from hertz/material of a wall of the
    /// same material).
    #[test]
    fn convex_wall_is_hertz_with_reduced_radius() {
        let (e, nu) = (57000.0, 0.25);
        let m = model(&format!(
            "granular hertz/material {e} 0 {nu} tangential linear_history 1000 0 0.5"
        ));
        let estar = e / (2.0 * (1.0 - nu * nu));
        for rw in [5.0, 2.0] {
            let delta = 0.1;
            let c = contact(2.5 - delta);
            let mut h = vec![0.0; m.history_size()];
            let f = wall_force(&m, &c, rw, &mut h);
            let rs = 2.5 * rw / (2.5 + rw);
            let want = 4.0 / 3.0 * estar * rs.sqrt() * delta.powf(1.5);
            assert!((f.f.z - want).abs() < 1e-12 * want, "{} vs {want}", f.f.z);
        }
    }

    /// Concave: the same closed form with R* = r |Rw| / (|Rw| - r), classic and granular.
    #[test]
    fn concave_wall_is_hertz_with_enlarged_radius() {
        let (e, nu) = (57000.0, 0.25);
        let estar = e / (2.0 * (1.0 - nu * nu));
        let delta = 0.08;
        let rw = -12.0;
        let rs: f64 = 2.5 * 12.0 / (12.0 - 2.5);
        let g = model(&format!(
            "granular hertz/material {e} 0 {nu} tangential mindlin NULL 0 0.5"
        ));
        let mut h = vec![0.0; g.history_size()];
        let f = wall_force(&g, &contact(2.5 - delta), rw, &mut h);
        let want = 4.0 / 3.0 * estar * rs.sqrt() * delta.powf(1.5);
        assert!((f.f.z - want).abs() < 1e-12 * want, "{} vs {want}", f.f.z);
        let k = model("hertz/history 4000 NULL 0 NULL 0.5 0");
        let mut h = vec![0.0; 3];
        let f = wall_force(&k, &contact(2.5 - delta), rw, &mut h);
        let want = 4000.0 * delta * (delta * rs).sqrt();
        assert!((f.f.z - want).abs() < 1e-12 * want, "{} vs {want}", f.f.z);
    }

    /// The convex-wall torque uses the wall lever r, like the flat wall: with a huge radius
    /// the curved result tends to the flat one.
    #[test]
    fn convex_torque_lever_matches_flat_wall_in_the_limit() {
        let m = model(
            "granular hertz/material 57000 0.3 0.25 damping tsuji tangential mindlin NULL 0.5 0.5 \
rolling sds 600 10 0.1",
        );
        let c = contact(2.4);
        let mut h1 = vec![0.0; m.history_size()];
        let mut h2 = h1.clone();
        let flat = wall_force(&m, &c, 0.0, &mut h1);
        let curved = wall_force(&m, &c, 1e9, &mut h2);
        let rel = (flat.torque_i - curved.torque_i).norm() / flat.torque_i.norm();
        assert!(rel < 1e-6, "{rel}");
        assert!(flat.torque_i.norm() > 0.0);
    }

    #[test]
    fn wall_load_balances_angular_momentum() {
        let mut w = WallLoad::default();
        let f = Vec3::new(1.0, 2.0, 3.0);
        w.add(Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO, f, Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(w.force, -f);
        assert_eq!(w.torque, -(Vec3::new(0.0, 0.0, 1.0) + Vec3::new(0.0, -3.0, 2.0)));
        assert_eq!(w.component(3), Some(-3.0));
        assert_eq!(w.component(7), None);
    }
}
