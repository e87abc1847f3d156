//! The exact blunted Berkovich indenter: a sharp three-sided pyramid (faces at `theta` = 65.27
//! degrees from its axis, pointing down -z) dilated by a ball of radius R (its Minkowski sum
//! with the ball). Faces are the pyramid's faces offset by R, edges are cylinders of radius R,
//! the apex is a sphere of radius R, and the surface is smooth (C1) where they meet.
//!
//! Geometry in the indenter's own frame: the lowest point of the blunted tip is the origin, the
//! sharp apex A sits at (0, 0, R), face k has the outward normal
//! n_k = (cos(theta) cos(phi_k), cos(theta) sin(phi_k), -sin(theta)), phi_k = phi0 + 120 k deg.
//! The pyramid extends upward without end. Its cross-section at height h above A is an
//! equilateral triangle of area 3 sqrt(3) tan^2(theta) h^2 = 24.50 h^2 (ideal Berkovich).
//!
//! [`Berkovich::closest`] gives the single nearest feature of the sharp pyramid (face, edge or
//! apex; the nearest point of a convex set is unique, so there is no double counting) and the
//! distance to the blunted surface is that distance minus R.
//!
//! Contact curvature ([`Berkovich::curvature`]): the mean curvature of the blunted surface is 0
//! on faces, 1/(2R) on edge cylinders and 1/R on the apex sphere. It jumps where the zones
//! meet, which would make a Hertz force jump; we blend it linearly across each zone boundary
//! over the contact-patch width 2a (a = sqrt(r delta)), with the boundaries taken as the
//! planes that bound the Voronoi zones of the pyramid. The blend is continuous in the particle
//! position and exact (0, 1/(2R), 1/R) once the patch lies inside one zone.
//!
//! To extend (another pyramid, e.g. Vickers): change the face count and normals in `new`; the
//! closest-point search and the zone planes work for any convex pyramid.

use crate::math::Vec3;

/// The ideal Berkovich face angle from the axis [degrees].
pub const FACE_ANGLE_DEG: f64 = 65.27;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feature {
    /// Inside the sharp pyramid.
    Inside,
    Face(usize),
    /// Edge k lies between faces k and (k+1) % 3.
    Edge(usize),
    Apex,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Berkovich {
    pub radius: f64,
    /// Face angle from the axis [radians].
    pub theta: f64,
    /// Sharp apex (0, 0, R).
    pub apex: Vec3,
    pub normals: [Vec3; 3],
    /// Unit edge directions, pointing up from the apex.
    pub edges: [Vec3; 3],
}

/// Nearest point of the sharp pyramid and what it lies on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    pub point: Vec3,
    pub feature: Feature,
    /// |x - point| (0 inside).
    pub dist: f64,
}

#[inline]
fn ramp(sigma: f64, a: f64) -> f64 {
    (0.5 + sigma / (2.0 * a)).clamp(0.0, 1.0)
}

impl Berkovich {
    /// `theta` face angle from the axis and `phi0` azimuth of the first face normal, radians.
    pub fn new(radius: f64, theta: f64, phi0: f64) -> Berkovich {
        let mut normals = [Vec3::ZERO; 3];
        for (k, n) in normals.iter_mut().enumerate() {
            let phi = phi0 + 2.0 * std::f64::consts::PI * k as f64 / 3.0;
            *n = Vec3::new(
                theta.cos() * phi.cos(),
                theta.cos() * phi.sin(),
                -theta.sin(),
            );
        }
        let mut edges = [Vec3::ZERO; 3];
        for k in 0..3 {
            let e = normals[k].cross(normals[(k + 1) % 3]);
            let e = e / e.norm();
            edges[k] = if e.z < 0.0 { -e } else { e };
        }
        Berkovich {
            radius,
            theta,
            apex: Vec3::new(0.0, 0.0, radius),
            normals,
            edges,
        }
    }

    /// Area of the sharp pyramid's cross-section at height h above its apex: 3 sqrt(3) tan^2 h^2.
    pub fn projected_area(&self, h: f64) -> f64 {
        let t = self.theta.tan();
        3.0 * 3f64.sqrt() * t * t * h * h
    }

    /// Area of the blunted indenter's horizontal section at height `h` above its lowest point:
    /// the exact projected contact area at contact depth h (the area function of the region
    /// and of the STL). The section is convex; by the three-fold symmetry its support function
    /// in direction beta from a corner of the sharp section is
    /// s(beta) = max_t [t a(beta) + sqrt(R^2 - (t - u)^2)], t >= 0, u = h - R, with
    /// a = 2 tan(theta) cos(beta) the unit triangle's support (|beta| <= 60 deg), and the area is
    /// 3/2 times the integral of s^2 - s'^2 over the sector (s' = t* a').
    pub fn blunted_area(&self, h: f64) -> f64 {
        if h <= 0.0 {
            return 0.0;
        }
        let (r, u, tt) = (self.radius, h - self.radius, self.theta.tan());
        if r == 0.0 {
            return self.projected_area(h);
        }
        let integrand = |beta: f64| {
            let (a, da) = (2.0 * tt * beta.cos(), -2.0 * tt * beta.sin());
            let t = (u + r * a / (1.0 + a * a).sqrt()).max(0.0);
            let s = t * a + (r * r - (t - u) * (t - u)).max(0.0).sqrt();
            let ds = t * da;
            s * s - ds * ds
        };
        // Composite Simpson over beta in [-60, 60] deg.
        let n = 4096;
        let (lo, step) = (
            -std::f64::consts::FRAC_PI_3,
            2.0 * std::f64::consts::FRAC_PI_3 / n as f64,
        );
        let sum: f64 = (0..=n)
            .map(|k| {
                let w = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * integrand(lo + step * k as f64)
            })
            .sum();
        1.5 * sum * step / 3.0
    }

    /// Nearest point of the sharp pyramid to x (indenter frame).
    pub fn closest(&self, x: Vec3) -> Closest {
        let d = x - self.apex;
        let s = [
            d.dot(self.normals[0]),
            d.dot(self.normals[1]),
            d.dot(self.normals[2]),
        ];
        if s.iter().all(|&v| v <= 0.0) {
            return Closest {
                point: x,
                feature: Feature::Inside,
                dist: 0.0,
            };
        }
        let mut best = Closest {
            point: self.apex,
            feature: Feature::Apex,
            dist: d.norm(),
        };
        for k in 0..3 {
            let t = d.dot(self.edges[k]);
            if t > 0.0 {
                let p = self.apex + self.edges[k] * t;
                let r = (x - p).norm();
                if r < best.dist {
                    best = Closest {
                        point: p,
                        feature: Feature::Edge(k),
                        dist: r,
                    };
                }
            }
        }
        let tol = 1e-12 * (d.norm() + self.radius);
        for k in 0..3 {
            if s[k] > 0.0 && s[k] < best.dist {
                let p = x - self.normals[k] * s[k];
                let q = p - self.apex;
                let valid = (0..3)
                    .filter(|&j| j != k)
                    .all(|j| q.dot(self.normals[j]) <= tol);
                if valid {
                    best = Closest {
                        point: p,
                        feature: Feature::Face(k),
                        dist: s[k],
                    };
                }
            }
        }
        best
    }

    /// Lower bound of the distance from x to the sharp pyramid: the distance to the farthest
    /// of its three face half-spaces (cheap early rejection).
    #[inline]
    pub fn distance_bound(&self, x: Vec3) -> f64 {
        let d = x - self.apex;
        d.dot(self.normals[0])
            .max(d.dot(self.normals[1]))
            .max(d.dot(self.normals[2]))
    }

    /// Is x inside the blunted solid (surface included)?
    #[inline]
    pub fn contains(&self, x: Vec3) -> bool {
        self.distance_bound(x) <= self.radius && self.distance(x) <= 0.0
    }

    /// Signed distance from x to the blunted surface (negative inside it).
    pub fn distance(&self, x: Vec3) -> f64 {
        let c = self.closest(x);
        if c.feature == Feature::Inside {
            // depth inside the sharp pyramid
            let d = x - self.apex;
            let s = (0..3)
                .map(|k| d.dot(self.normals[k]))
                .fold(f64::NEG_INFINITY, f64::max);
            return s - self.radius;
        }
        c.dist - self.radius
    }

    /// Blended mean curvature of the blunted surface at surface point `s` for a contact patch
    /// of half-width `a` (> 0): 0 on faces, 1/(2R) on edges, 1/R at the apex (see module doc).
    pub fn curvature(&self, s: Vec3, a: f64) -> f64 {
        let q = s - self.apex;
        let mut w_apex = 1.0;
        let mut w_edges = 0.0;
        for k in 0..3 {
            let e = self.edges[k];
            let along = q.dot(e);
            w_apex *= ramp(-along, a);
            // the two face/edge boundary planes of edge k: contain e and the face normal
            let mut w = 1.0 - ramp(-along, a);
            for f in [k, (k + 1) % 3] {
                let other = if f == k { (k + 1) % 3 } else { k };
                // in-face direction away from the edge, into face f
                let mut into = self.normals[f].cross(e);
                if into.dot(self.normals[other]) > 0.0 {
                    into = -into;
                }
                w *= ramp(-q.dot(into), a);
            }
            w_edges += w;
        }
        let r = self.radius;
        w_apex / r + (1.0 - w_apex) * w_edges.min(1.0) / (2.0 * r)
    }

    /// Outward unit normal of the blunted surface for a point outside it (from the nearest
    /// sharp point), or None inside the sharp pyramid.
    pub fn normal(&self, x: Vec3) -> Option<Vec3> {
        let c = self.closest(x);
        (c.feature != Feature::Inside && c.dist > 0.0).then(|| (x - c.point) / c.dist)
    }
}

impl Berkovich {
    /// Triangulated blunted surface from the tip (origin) up to height `height` above it
    /// (open at the top), outward-facing: the apex sphere patch split into `segments`^2
    /// triangles, each edge cylinder into `segments` x `rows` quads and each face into `rows`
    /// strips, with shared vertices along every seam (no cracks). R = 0 gives the sharp
    /// pyramid (degenerate triangles are dropped).
    pub fn mesh(&self, height: f64, segments: usize, rows: usize) -> Vec<[Vec3; 3]> {
        let (ns, nr) = (segments.max(1), rows.max(1));
        let r = self.radius;
        let a = self.apex;
        let arc = |n1: Vec3, n2: Vec3, j: usize| {
            let v = n1 * ((ns - j) as f64) + n2 * (j as f64);
            v / v.norm()
        };
        // parameter along an edge where the surface point A + t e + R n reaches the top
        let tmax = |e: Vec3, n: Vec3| ((height - a.z - r * n.z) / e.z).max(0.0);
        let mut tris: Vec<[Vec3; 3]> = Vec::new();
        let mut push = |t: [Vec3; 3], out: Vec3| {
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            if n.norm() <= 1e-14 * (1.0 + height * height) {
                return;
            }
            tris.push(if n.dot(out) < 0.0 {
                [t[0], t[2], t[1]]
            } else {
                t
            });
        };
        let nm = self.normals;
        // apex: spherical triangle n0 n1 n2, barycentric grid
        let bary = |i: usize, j: usize| {
            let k = ns - i - j;
            let v = nm[0] * (i as f64) + nm[1] * (j as f64) + nm[2] * (k as f64);
            v / v.norm()
        };
        for i in 0..ns {
            for j in 0..(ns - i) {
                let (p, q, s) = (bary(i, j), bary(i + 1, j), bary(i, j + 1));
                push([a + p * r, a + q * r, a + s * r], p + q + s);
                if i + j + 1 < ns {
                    let t = bary(i + 1, j + 1);
                    push([a + q * r, a + t * r, a + s * r], q + t + s);
                }
            }
        }
        for k in 0..3 {
            let e = self.edges[k];
            let (n1, n2) = (nm[k], nm[(k + 1) % 3]);
            // edge k cylinder: rows along e, segments around
            let pt = |i: usize, j: usize| {
                let n = arc(n1, n2, j);
                a + e * (tmax(e, n) * i as f64 / nr as f64) + n * r
            };
            for i in 0..nr {
                for j in 0..ns {
                    let out = arc(n1, n2, j) + arc(n1, n2, j + 1);
                    push([pt(i, j), pt(i + 1, j), pt(i + 1, j + 1)], out);
                    push([pt(i, j), pt(i + 1, j + 1), pt(i, j + 1)], out);
                }
            }
        }
        for f in 0..3 {
            // face f lies between edge f-1 (shared with face f-1) and edge f
            let n = nm[f];
            let (e1, e2) = (self.edges[(f + 2) % 3], self.edges[f]);
            let side = |e: Vec3, i: usize| a + e * (tmax(e, n) * i as f64 / nr as f64) + n * r;
            for i in 0..nr {
                push([side(e1, i), side(e1, i + 1), side(e2, i + 1)], n);
                push([side(e1, i), side(e2, i + 1), side(e2, i)], n);
            }
        }
        tris
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tip() -> Berkovich {
        Berkovich::new(5.0, FACE_ANGLE_DEG.to_radians(), 0.0)
    }

    /// Deterministic points around the tip.
    fn points(n: usize) -> Vec<Vec3> {
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| Vec3::new(16.0 * rnd() - 8.0, 16.0 * rnd() - 8.0, 14.0 * rnd() - 4.0))
            .collect()
    }

    #[test]
    fn ideal_projected_area_is_24_5_h2() {
        let b = tip();
        assert!((b.projected_area(1.0) - 24.50).abs() < 0.01);
        // faces: the normal makes theta with the horizontal plane's complement
        for n in b.normals {
            assert!((n.z.abs().acos().to_degrees() - (90.0 - FACE_ANGLE_DEG)).abs() < 1e-9);
        }
    }

    #[test]
    fn lowest_point_is_the_origin() {
        let b = tip();
        assert!(b.distance(Vec3::ZERO).abs() < 1e-12);
        assert!((b.distance(Vec3::new(0.0, 0.0, -1.5)) - 1.5).abs() < 1e-12);
    }

    /// The distance to the blunted surface equals the minimum over a dense sampling of the
    /// sharp pyramid's surface minus R.
    #[test]
    fn distance_matches_brute_force_sampling() {
        let b = tip();
        // sample the three faces: points apex + u e_k + v e_{k+1}... faces are spanned by
        // adjacent edges (face k+1 lies between edges k and k+1)
        let mut samples = Vec::new();
        let n = 300;
        let len = 30.0;
        for k in 0..3 {
            let (e1, e2) = (b.edges[k], b.edges[(k + 1) % 3]);
            for i in 0..=n {
                for j in 0..=(n - i) {
                    let u = len * i as f64 / n as f64;
                    let v = len * j as f64 / n as f64;
                    samples.push(b.apex + e1 * u + e2 * v);
                }
            }
        }
        let mut worst = 0.0f64;
        for x in points(200) {
            let exact = b.distance(x);
            if exact < 0.0 {
                continue;
            }
            let brute = samples
                .iter()
                .map(|p| (x - *p).norm())
                .fold(f64::INFINITY, f64::min)
                - b.radius;
            assert!(
                brute >= exact - 1e-9,
                "sampled point nearer than exact at {x:?}"
            );
            worst = worst.max(brute - exact);
        }
        // grid spacing 0.1 along edges: the sampled minimum overshoots by < spacing^2/... small
        assert!(worst < 0.01, "brute-force excess {worst}");
    }

    /// Nearest point and curvature vary continuously along a path that crosses every zone.
    #[test]
    fn closest_point_and_curvature_are_continuous_across_zones() {
        let b = tip();
        let a = 0.5;
        let steps = 20000;
        let mut prev: Option<(Vec3, f64, Feature)> = None;
        let mut seen = std::collections::BTreeSet::new();
        for i in 0..=steps {
            // circle around the axis at height 1 nm above the tip: crosses faces and edges,
            // then a vertical pass through the apex zone
            let phi = 2.0 * std::f64::consts::PI * i as f64 / steps as f64;
            let x = Vec3::new(4.0 * phi.cos(), 4.0 * phi.sin(), 1.5);
            let c = b.closest(x);
            let nrm = (x - c.point) / c.dist;
            let s = c.point + nrm * b.radius;
            let k = b.curvature(s, a);
            seen.insert(format!("{:?}", c.feature).chars().next().unwrap());
            if let Some((ps, pk, _)) = prev {
                assert!((s - ps).norm() < 1e-2, "surface point jumps at {x:?}");
                assert!(
                    (k - pk).abs() < 1e-3,
                    "curvature jumps {pk} -> {k} at {x:?}"
                );
            }
            prev = Some((s, k, c.feature));
        }
        assert!(seen.contains(&'F') && seen.contains(&'E'), "{seen:?}");
        // apex zone reached straight below the tip
        let c = b.closest(Vec3::new(0.3, -0.2, -2.0));
        assert_eq!(c.feature, Feature::Apex);
        let s = b.apex + (Vec3::new(0.3, -0.2, -2.0) - b.apex) / c.dist * b.radius;
        assert!((b.curvature(s, 0.1) - 1.0 / b.radius).abs() < 1e-12);
    }

    #[test]
    fn pure_zone_curvatures() {
        let b = tip();
        // far out on face 0, well away from the edges
        let x = b.apex + Vec3::new(b.theta.sin(), 0.0, b.theta.cos()) * 20.0 + b.normals[0] * 7.0;
        let c = b.closest(x);
        assert_eq!(c.feature, Feature::Face(0));
        let s = c.point + b.normals[0] * b.radius;
        assert_eq!(b.curvature(s, 0.3), 0.0);
        // outside edge 0, along the bisector of its face normals
        let bis = b.normals[0] + b.normals[1];
        let x = b.apex + b.edges[0] * 20.0 + bis / bis.norm() * 7.0;
        let c = b.closest(x);
        assert_eq!(c.feature, Feature::Edge(0));
        let s = c.point + (x - c.point) / c.dist * b.radius;
        assert!((b.curvature(s, 0.3) - 0.5 / b.radius).abs() < 1e-12);
    }

    #[test]
    fn mesh_vertices_lie_on_the_surface_and_face_outward() {
        let b = tip();
        let tris = b.mesh(30.0, 8, 12);
        assert_eq!(tris.len(), 64 + 3 * 2 * 8 * 12 + 3 * (2 * 12 - 1));
        for t in &tris {
            for v in t {
                assert!(b.distance(*v).abs() < 1e-9, "{v:?} off the surface");
                assert!(v.z <= 30.0 + 1e-9);
            }
            let c = (t[0] + t[1] + t[2]) / 3.0;
            let n = crate::mesh::stl::normal(t);
            assert!(
                n.dot(b.normal(c).unwrap()) > 0.5,
                "inward triangle at {c:?}"
            );
        }
    }

    /// The exact area function against the sections of the STL mesh `csh-dem berkovich`
    /// writes: a fine mesh to 1e-3 (its chords cut the rounded corners), the default STL
    /// (8 segments) to 1 %; below the apex sphere's end the section is a disk.
    #[test]
    fn blunted_area_matches_the_mesh_sections() {
        let b = tip();
        let fine = crate::mesh::stl::Mesh {
            name: "fine".into(),
            triangles: b.mesh(30.0, 64, 240),
        };
        let coarse = crate::mesh::stl::Mesh {
            name: "default".into(),
            triangles: b.mesh(30.0, 8, 24),
        };
        for h in [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0] {
            let a = b.blunted_area(h);
            let (f, c) = (fine.section_area(h), coarse.section_area(h));
            assert!(
                (f / a - 1.0).abs() < 1e-3,
                "h {h}: exact {a}, fine mesh {f}"
            );
            assert!(
                (c / a - 1.0).abs() < 1e-2,
                "h {h}: exact {a}, default mesh {c}"
            );
        }
        // The edge cylinders reach down to R (1 - cos 13 deg) = 0.128 nm (edges 77 deg from the axis).
        let h: f64 = 0.1;
        let disk = std::f64::consts::PI * (2.0 * 5.0 * h - h * h);
        assert!((b.blunted_area(h) / disk - 1.0).abs() < 1e-9);
        // Far above the tip the faces dominate: 24.5 (h + 0.505)^2 less the rounded corners.
        let far = b.blunted_area(200.0);
        assert!(
            (far / (24.5 * 200.5f64.powi(2)) - 1.0).abs() < 1e-3,
            "{far}"
        );
    }

    /// Sharp pyramid (R = 0): the section at height h is exactly 24.50 h^2.
    #[test]
    fn sharp_mesh_section_is_24_5_h2() {
        let b = Berkovich::new(0.0, FACE_ANGLE_DEG.to_radians(), 0.0);
        let m = crate::mesh::stl::Mesh {
            name: "sharp".into(),
            triangles: b.mesh(30.0, 4, 10),
        };
        for h in [3.3, 10.0, 25.0] {
            let area = m.section_area(h);
            assert!(
                (area / (b.projected_area(h)) - 1.0).abs() < 1e-9,
                "h {h}: {area}"
            );
            assert!((area / (24.5 * h * h) - 1.0).abs() < 3e-4);
        }
    }
}
