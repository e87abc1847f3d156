//! The per-triangle load of a `fix mesh/surface/stress` mesh (LIGGGHTS MeshModuleStress): the
//! force the particles put on each triangle this step, its normal and shear stress, and the
//! Finnie wear (`wear finnie`) accumulated over the run.
//!
//! Each step the mesh fix clears the step's forces and wear (its post_force, before the walls;
//! LIGGGHTS clears them in pre_force), the walls add each contact, and the mesh fix closes the
//! step (final_integrate): the wear gained is added to the total, and the stresses are
//! recomputed: sigma_n = |f . n| / A, sigma_t = |f - (f . n) n| / A.
//!
//! Finnie's erosion of a ductile surface by a particle hitting it at speed u (relative to the
//! surface) and angle g to it: the volume removed per step is E dt / A (A the triangle area),
//! with E = 2 k u |F| e(g), e = sin 2g - 3 sin^2 g for tan g <= 1/3, cos^2 g / 3 above, k the
//! `k_finnie` of the mesh's and the particle's types, F the contact force. Contacts that
//! separate (u away from the contact point) wear nothing.

use crate::math::Vec3;
use crate::mesh::trimesh::TriMesh;

/// LIGGGHTS's cut-off below which cos g counts as zero (a normal impact).
const COS_SMALL: f64 = 1e-4;

/// LIGGGHTS keeps the sign of a negative zero in `abs` (`a < 0 ? -a : a`): an untouched
/// triangle whose normal points down prints `-0`, as in its VTK files.
fn abs(a: f64) -> f64 {
    if a < 0.0 {
        -a
    } else {
        a
    }
}

/// Finnie's erosion factor e(g) of an impact at angle g to the surface, from sin g and cos g.
pub fn finnie(sin_g: f64, cos_g: f64) -> f64 {
    if cos_g < COS_SMALL || 3.0 * sin_g > cos_g {
        // LIGGGHTS rounds 1/3 to 0.33333
        0.33333 * cos_g * cos_g
    } else {
        2.0 * sin_g * cos_g - 3.0 * sin_g * sin_g
    }
}

/// One contact of a particle with a triangle, as the wall saw it.
pub struct Impact {
    pub tri: usize,
    /// The force on the particle.
    pub f: Vec3,
    /// The particle's centre and velocity, and the surface velocity, at the contact point.
    pub x: Vec3,
    pub v: Vec3,
    pub point: Vec3,
    pub vwall: Vec3,
    /// The particle's type.
    pub ptype: usize,
}

#[derive(Debug)]
pub struct TriangleLoads {
    /// This step's force of the particles on each triangle.
    pub f: Vec<Vec3>,
    pub sigma_n: Vec<f64>,
    pub sigma_t: Vec<f64>,
    /// `wear finnie`: the wear of each triangle so far, and this step's.
    pub wear: Option<(Vec<f64>, Vec<f64>)>,
    /// `k_finnie` of the mesh's type with each particle type (index type - 1), read at each
    /// run's setup.
    pub k_finnie: Vec<f64>,
}

impl TriangleLoads {
    pub fn new(ntri: usize, wear: bool) -> TriangleLoads {
        TriangleLoads {
            f: vec![Vec3::ZERO; ntri],
            sigma_n: vec![0.0; ntri],
            sigma_t: vec![0.0; ntri],
            wear: wear.then(|| (vec![0.0; ntri], vec![0.0; ntri])),
            k_finnie: Vec::new(),
        }
    }

    /// A new step (or a run's setup): no contacts yet.
    pub fn clear_step(&mut self) {
        self.f.iter_mut().for_each(|f| *f = Vec3::ZERO);
        if let Some((_, step)) = &mut self.wear {
            step.iter_mut().for_each(|w| *w = 0.0);
        }
    }

    /// Add one contact's force and wear (the wear over a step of `dt`).
    pub fn add(&mut self, mesh: &TriMesh, c: &Impact, dt: f64) {
        let t = c.tri;
        self.f[t] -= c.f;
        let Some((_, step)) = &mut self.wear else {
            return;
        };
        let towards = c.point - c.x;
        let u = c.v - c.vwall;
        if towards.dot(u) < 0.0 {
            return;
        }
        let speed = u.norm();
        if speed < 1e-7 {
            return;
        }
        let n = mesh.normal[t];
        let sin_g = (abs(u.dot(n)) / speed).min(1.0);
        let cos_g = (abs(u.cross(n).norm()) / speed).min(1.0);
        let k = self.k_finnie[c.ptype - 1];
        let e = finnie(sin_g, cos_g) * (2.0 * k * speed * c.f.norm());
        step[t] += e * dt / mesh.area(t);
    }

    /// The step is complete: its wear joins the total, the stresses are those of its forces.
    pub fn finish_step(&mut self, mesh: &TriMesh) {
        if let Some((total, step)) = &mut self.wear {
            for (w, s) in total.iter_mut().zip(step.iter_mut()) {
                *w += *s;
                *s = 0.0;
            }
        }
        for t in 0..self.f.len() {
            let n = mesh.normal[t];
            let inv_area = 1.0 / mesh.area(t);
            let fn_ = self.f[t].dot(n);
            let ft = (self.f[t] - n * fn_).norm();
            self.sigma_n[t] = abs(fn_) * inv_area;
            self.sigma_t[t] = abs(ft) * inv_area;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Finnie's curve: zero at grazing and normal incidence, its maximum (sqrt(13) - 3) / 2
    /// at tan 2g = 2/3 (g = 16.8 deg), both branches meeting at tan g = 1/3 (0.3, to
    /// LIGGGHTS's rounding of 1/3), cos^2 g / 3 above.
    #[test]
    fn finnie_curve_has_its_closed_form() {
        let e = |deg: f64| finnie(deg.to_radians().sin(), deg.to_radians().cos());
        assert_eq!(e(0.0), 0.0);
        assert!(e(90.0).abs() < 1e-6, "{}", e(90.0));
        // the maximum of sin 2g - 3 sin^2 g: tan 2g = 2/3, e = (sqrt(13) - 3) / 2
        let g = 0.5 * (2.0f64 / 3.0).atan();
        let peak = (13f64.sqrt() - 3.0) / 2.0;
        assert!(
            (e(g.to_degrees()) - peak).abs() < 1e-15,
            "{}",
            e(g.to_degrees())
        );
        let switch = (1.0f64 / 3.0).atan().to_degrees();
        let (below, above) = (e(switch - 1e-9), e(switch + 1e-9));
        assert!((below - 0.3).abs() < 1e-8 && (above - 0.3).abs() < 1e-5);
        assert!((e(60.0) - 0.33333 * 0.25).abs() < 1e-15);
    }

    fn flat() -> TriMesh {
        let v = Vec3::new;
        TriMesh::new(vec![[v(0., 0., 0.), v(2., 0., 0.), v(0., 1., 0.)]])
    }

    /// A particle hitting the unit-area triangle at 30 degrees with speed 2 under a force of
    /// 3 wears 2 k u |F| cos^2(30)/3 dt; one moving away wears nothing; the stresses are the
    /// normal and tangential parts of the force over the area.
    #[test]
    fn an_impact_wears_and_loads_its_triangle() {
        let mesh = flat();
        let mut l = TriangleLoads::new(1, true);
        l.k_finnie = vec![0.7];
        let (s, c) = (0.5, 3f64.sqrt() / 2.0);
        let u = Vec3::new(2.0 * c, 0.0, -2.0 * s);
        let f = Vec3::new(0.0, 4.0, 3.0);
        let hit = Impact {
            tri: 0,
            f,
            x: Vec3::new(0.5, 0.2, 0.01),
            v: u,
            point: Vec3::new(0.5, 0.2, 0.0),
            vwall: Vec3::ZERO,
            ptype: 1,
        };
        l.add(&mesh, &hit, 1e-3);
        let away = Impact { v: -u, ..hit };
        l.add(&mesh, &away, 1e-3);
        l.finish_step(&mesh);
        let want = 2.0 * 0.7 * 2.0 * 5.0 * 0.33333 * c * c * 1e-3;
        let (total, _) = l.wear.as_ref().unwrap();
        assert!((total[0] - want).abs() < 1e-15, "{} vs {want}", total[0]);
        // both contacts load it: -2 f
        assert!((l.sigma_n[0] - 6.0).abs() < 1e-15 && (l.sigma_t[0] - 8.0).abs() < 1e-15);
        // a step without contacts keeps the wear and has no stress
        let worn = total[0];
        l.clear_step();
        l.finish_step(&mesh);
        assert_eq!(l.wear.as_ref().unwrap().0[0], worn);
        assert_eq!(l.sigma_n[0], 0.0);
    }
}
