//! A triangle mesh wall as LIGGGHTS 3.8.0 `TriMesh` sees it: per-triangle edge vectors,
//! normals and bounds, the mesh topology (which edges and corners are "active"), and the
//! sphere-triangle distance that classifies a contact as face, edge or corner.
//!
//! Why the topology: a sphere touching the seam between two triangles must feel one contact,
//! not two. LIGGGHTS deactivates (1) an edge shared by two coplanar triangles on both of them,
//! (2) an edge shared by two non-coplanar triangles on the one with the lower id, (3) a corner
//! on every triangle but the highest-id one that holds it, and on all of them when two of its
//! edges are colinear or none of its edges is active. A contact whose closest point lies on an
//! inactive edge or corner of a triangle is no contact with that triangle (the neighbour owns
//! it). Face contacts on coplanar neighbours are deduplicated by the contact history
//! (`crate::fix::wall_mesh`). "Coplanar" is |n_a . n_b| >= curvature (default 1 - 1e-5, or
//! cos of `curvature DEG`); nodes are equal when every coordinate differs by < precision
//! (default 1e-8, absolute, as LIGGGHTS).
//!
//! To extend (other element shapes): keep `resolve` returning the distance minus the radius,
//! the vector from the sphere centre to the closest point, and barycentric weights.

use crate::math::Vec3;

/// LIGGGHTS `SMALL_TRIMESH`: the absolute slack of the edge-end tests.
const SMALL: f64 = 1e-10;
/// LIGGGHTS `LARGE_TRIMESH`: the distance reported for a contact owned by a neighbour.
pub const LARGE: f64 = 1e6;

/// Where on a triangle the closest point lies (LIGGGHTS's barySign: 7 is the face).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feature {
    Face,
    Edge,
    Corner,
}

/// Result of a sphere-triangle query.
#[derive(Clone, Copy, Debug)]
pub struct TriContact {
    /// Distance from the centre to the closest point, minus the sphere radius (< 0: overlap).
    pub deltan: f64,
    /// Closest point minus sphere centre.
    pub delta: Vec3,
    /// Barycentric weights of the closest point (velocity interpolation).
    pub bary: [f64; 3],
    /// The barySign class was the face (LIGGGHTS passes this to the history dedupe).
    pub face: bool,
    pub feature: Feature,
}

#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    pub nodes: Vec<[Vec3; 3]>,
    /// Node velocities (set by fix move/mesh each step).
    pub vel: Vec<[Vec3; 3]>,
    edge_vec: Vec<[Vec3; 3]>,
    edge_len: Vec<[f64; 3]>,
    edge_norm: Vec<[Vec3; 3]>,
    pub normal: Vec<Vec3>,
    center: Vec<Vec3>,
    rbound: Vec<f64>,
    /// LIGGGHTS's obtuseAngleIndex (only node 2 can end up flagged: its loop overwrites).
    obtuse: Vec<Option<usize>>,
    edge_active: Vec<[bool; 3]>,
    corner_active: Vec<[bool; 3]>,
    neighs: Vec<Vec<usize>>,
    pub curvature: f64,
    pub precision: f64,
}

#[inline]
fn dot(a: Vec3, b: Vec3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

impl TriMesh {
    pub fn new(triangles: Vec<[Vec3; 3]>) -> TriMesh {
        let n = triangles.len();
        let mut m = TriMesh {
            nodes: triangles,
            vel: vec![[Vec3::ZERO; 3]; n],
            curvature: 1.0 - 1e-5,
            precision: 1e-8,
            ..Default::default()
        };
        m.recompute();
        m
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Edge vectors, lengths, normals, centres, bounds from the nodes.
    pub fn recompute(&mut self) {
        let n = self.nodes.len();
        self.edge_vec.resize(n, [Vec3::ZERO; 3]);
        self.edge_len.resize(n, [0.0; 3]);
        self.edge_norm.resize(n, [Vec3::ZERO; 3]);
        self.normal.resize(n, Vec3::ZERO);
        self.center.resize(n, Vec3::ZERO);
        self.rbound.resize(n, 0.0);
        self.obtuse.resize(n, None);
        for t in 0..n {
            let p = self.nodes[t];
            for i in 0..3 {
                let e = p[(i + 1) % 3] - p[i];
                let l = e.norm();
                self.edge_len[t][i] = l;
                // LIGGGHTS divides by multiplying with the reciprocal (vectorScalarDiv3D):
                // the same bits, so that face normals and insertion draws match its own
                self.edge_vec[t][i] = e * (1.0 / l);
            }
            let ev = self.edge_vec[t];
            let mut nrm = ev[0].cross(ev[1]);
            if nrm.norm() < 1e-15 {
                nrm = ev[1].cross(ev[2]);
            }
            let nrm = nrm * (1.0 / nrm.norm());
            self.normal[t] = nrm;
            for i in 0..3 {
                let en = ev[i].cross(nrm);
                let l = en.norm();
                self.edge_norm[t][i] = if l < 1e-15 { ev[(i + 1) % 3] } else { en / l };
            }
            let c = (p[0] + p[1] + p[2]) / 3.0;
            self.center[t] = c;
            self.rbound[t] = p.iter().map(|q| (*q - c).norm()).fold(0.0, f64::max);
            // the loop of calcObtuseAngleIndex keeps only its last verdict (node 2)
            self.obtuse[t] = if dot(ev[2], ev[1]) > 0.0 {
                Some(2)
            } else {
                None
            };
        }
    }

    /// A conveyor's belt velocity (mesh/surface `surface_vel`, LIGGGHTS setVel): every node of
    /// a triangle gets `v` projected onto the triangle's plane and stretched back to |v|, so
    /// the belt runs at the given speed along each face without moving the mesh.
    pub fn set_surface_velocity(&mut self, v: Vec3) {
        let speed = v.norm();
        for (vel, n) in self.vel.iter_mut().zip(&self.normal) {
            let mut t = v - *n * dot(v, *n);
            let m = t.norm();
            if m > 0.0 {
                t = t * (1.0 / m) * speed;
            }
            *vel = [t; 3];
        }
    }

    /// Area of triangle t as LIGGGHTS calcArea computes it (from the unit edge vectors and
    /// the edge lengths), for area-weighted draws that reproduce its random stream.
    pub fn area(&self, t: usize) -> f64 {
        let (e, l) = (self.edge_vec[t], self.edge_len[t]);
        0.5 * e[0].cross(e[1]).norm() * l[0] * l[1]
    }

    /// Translate every node (and the derived centres) by `d`: edge vectors do not change.
    pub fn translate(&mut self, d: Vec3) {
        for (t, c) in self.nodes.iter_mut().zip(self.center.iter_mut()) {
            for p in t.iter_mut() {
                *p += d;
            }
            *c += d;
        }
    }

    /// Rotate every node by `angle` (radians) about `axis` (unit) through `origin`.
    pub fn rotate(&mut self, angle: f64, axis: Vec3, origin: Vec3) {
        for t in self.nodes.iter_mut() {
            for p in t.iter_mut() {
                *p = origin + rotate_vec(*p - origin, axis, angle);
            }
        }
        self.recompute();
    }

    pub fn scale(&mut self, s: f64) {
        for t in self.nodes.iter_mut() {
            for p in t.iter_mut() {
                *p *= s;
            }
        }
        self.recompute();
    }

    /// Axis-aligned bounds of triangle t.
    #[inline]
    pub fn aabb(&self, t: usize) -> (Vec3, Vec3) {
        let p = &self.nodes[t];
        (
            Vec3::new(
                p[0].x.min(p[1].x).min(p[2].x),
                p[0].y.min(p[1].y).min(p[2].y),
                p[0].z.min(p[1].z).min(p[2].z),
            ),
            Vec3::new(
                p[0].x.max(p[1].x).max(p[2].x),
                p[0].y.max(p[1].y).max(p[2].y),
                p[0].z.max(p[1].z).max(p[2].z),
            ),
        )
    }

    fn node_eq(&self, a: Vec3, b: Vec3) -> bool {
        let e = self.precision;
        (a.x - b.x).abs() < e && (a.y - b.y).abs() < e && (a.z - b.z).abs() < e
    }

    fn near(&self, a: usize, b: usize) -> bool {
        let r = self.rbound[a] + self.rbound[b];
        (self.center[a] - self.center[b]).norm2() <= r * r
    }

    /// Shared (i node, j node) pairs of two triangles.
    fn shared(&self, i: usize, j: usize) -> Vec<(usize, usize)> {
        let mut s = Vec::new();
        if !self.near(i, j) {
            return s;
        }
        for a in 0..3 {
            for b in 0..3 {
                if self.node_eq(self.nodes[i][a], self.nodes[j][b]) {
                    s.push((a, b));
                }
            }
        }
        s
    }

    fn contains_node(&self, t: usize, p: Vec3) -> Option<usize> {
        (0..3).find(|&k| self.node_eq(self.nodes[t][k], p))
    }

    /// Pairs of triangles whose bounding spheres overlap (sweep along x), j < i.
    fn candidate_pairs(&self) -> Vec<(usize, usize)> {
        let n = self.len();
        let rmax = self.rbound.iter().cloned().fold(0.0, f64::max);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| self.center[a].x.total_cmp(&self.center[b].x));
        let mut pairs = Vec::new();
        for (k, &a) in order.iter().enumerate() {
            for &b in &order[k + 1..] {
                if self.center[b].x - self.center[a].x > 2.0 * rmax {
                    break;
                }
                if self.near(a, b) {
                    pairs.push((a.max(b), a.min(b)));
                }
            }
        }
        pairs.sort_unstable();
        pairs
    }

    /// Build neighbours and edge/corner activity (LIGGGHTS buildNeighbours). Corners whose
    /// node lies outside the box [lo, hi) keep their default (active), as in LIGGGHTS.
    pub fn build_topology(&mut self, lo: Vec3, hi: Vec3) {
        let n = self.len();
        self.edge_active = vec![[true; 3]; n];
        self.corner_active = vec![[true; 3]; n];
        self.neighs = vec![Vec::new(); n];
        for (i, j) in self.candidate_pairs() {
            let s = self.shared(i, j);
            if s.len() < 2 {
                continue;
            }
            let edge = |a: usize, b: usize| if a + b == 2 { 2 } else { a.min(b) };
            let (ie, je) = (edge(s[0].0, s[1].0), edge(s[0].1, s[1].1));
            self.neighs[i].push(j);
            self.neighs[j].push(i);
            let coplanar = dot(self.normal[i], self.normal[j]).abs() >= self.curvature;
            if !coplanar || self.coplanar_overlap(i, ie, j, je) {
                // the lower id loses the edge
                let (lo_t, lo_e, hi_t, hi_e) = if i < j {
                    (i, ie, j, je)
                } else {
                    (j, je, i, ie)
                };
                self.edge_active[lo_t][lo_e] = false;
                self.edge_active[hi_t][hi_e] = true;
            } else {
                self.edge_active[i][ie] = false;
                self.edge_active[j][je] = false;
            }
        }
        for t in 0..n {
            for k in 0..3 {
                self.handle_corner(t, k, lo, hi);
            }
        }
    }

    fn coplanar_overlap(&self, i: usize, ie: usize, j: usize, je: usize) -> bool {
        let p = self.nodes[i][ie];
        let en = self.edge_norm[i][ie];
        let a = dot(self.nodes[i][(ie + 2) % 3] - p, en);
        let b = dot(self.nodes[j][(je + 2) % 3] - p, en);
        a * b > 0.0
    }

    fn handle_corner(&mut self, t: usize, k: usize, lo: Vec3, hi: Vec3) {
        let p = self.nodes[t][k];
        let mut visited = Vec::new();
        let mut holders = Vec::new();
        let mut edges: Vec<(Vec3, Vec3)> = Vec::new();
        let mut any_active = false;
        let mut stack = vec![t];
        while let Some(s) = stack.pop() {
            if visited.contains(&s) {
                continue;
            }
            visited.push(s);
            let Some(m) = self.contains_node(s, p) else {
                continue;
            };
            holders.push(s);
            let prev = (m + 2) % 3;
            edges.push((self.edge_vec[s][m], self.nodes[s][(m + 1) % 3]));
            edges.push((self.edge_vec[s][prev], self.nodes[s][prev]));
            any_active |= self.edge_active[s][m] || self.edge_active[s][prev];
            stack.extend(self.neighs[s].iter().copied());
        }
        let inside = (0..3).all(|d| p[d] >= lo[d] && p[d] < hi[d]);
        if !inside {
            return;
        }
        let mut colinear = false;
        for a in 0..edges.len() {
            for b in a + 1..edges.len() {
                if dot(edges[a].0, edges[b].0).abs() > self.curvature
                    && !self.node_eq(edges[a].1, edges[b].1)
                {
                    colinear = true;
                }
            }
        }
        let max_id = holders.iter().copied().max().unwrap_or(t);
        self.corner_active[t][k] = !colinear && any_active && t == max_id;
    }

    /// LIGGGHTS areCoplanarNodeNeighs: edge neighbours or sharing a node, and
    /// |n_a . n_b| > curvature.
    pub fn coplanar_node_neighs(&self, a: usize, b: usize) -> bool {
        let linked = self.neighs[a].contains(&b) || !self.shared(a, b).is_empty();
        linked && dot(self.normal[a], self.normal[b]).abs() > self.curvature
    }

    /// Sphere (centre c, radius r) against triangle t (LIGGGHTS resolveTriSphereContactBary).
    #[inline]
    pub fn resolve(&self, t: usize, r: f64, c: Vec3) -> TriContact {
        let n = &self.nodes[t];
        let ev = &self.edge_vec[t];
        let el = &self.edge_len[t];
        let ap = c - n[0];
        let a = dot(ap, ev[0]);
        let b = dot(ap, ev[2]);
        let cc = dot(ev[0], ev[2]);
        let om = 1.0 - cc * cc;
        let b1 = (a - b * cc) / (el[0] * om);
        let b2 = (a * cc - b) / (el[2] * om);
        let b0 = 1.0 - b1 - b2;
        let tol = -self.precision / (2.0 * self.rbound[t]);
        let sign = (b0 > tol) as u8 + 2 * (b1 > tol) as u8 + 4 * (b2 > tol) as u8;
        let ob = self.obtuse[t];
        let mut out = TriContact {
            deltan: 0.0,
            delta: Vec3::ZERO,
            bary: [0.0; 3],
            face: sign == 7,
            feature: Feature::Face,
        };
        let d = match sign {
            1 => self.corner(t, 0, ob == Some(0), c, &mut out),
            2 => self.corner(t, 1, ob == Some(1), c, &mut out),
            4 => self.corner(t, 2, ob == Some(2), c, &mut out),
            3 => self.edge(t, 0, c, &mut out),
            5 => self.edge(t, 2, c, &mut out),
            6 => self.edge(t, 1, c, &mut out),
            7 => {
                let nrm = self.normal[t];
                let cp = c - nrm * dot(nrm, ap);
                out.bary = [b0, b1, b2];
                Self::dist(c, cp, &mut out)
            }
            // all three negative cannot happen for a real triangle (they sum to 1)
            _ => LARGE,
        };
        out.deltan = d - r;
        out
    }

    #[inline]
    fn dist(c: Vec3, cp: Vec3, out: &mut TriContact) -> f64 {
        out.delta = cp - c;
        out.delta.norm()
    }

    fn at_node(&self, t: usize, k: usize, c: Vec3, out: &mut TriContact) -> f64 {
        if !self.corner_active[t][k] {
            return LARGE;
        }
        out.bary = [0.0; 3];
        out.bary[k] = 1.0;
        out.feature = Feature::Corner;
        Self::dist(c, self.nodes[t][k], out)
    }

    fn edge(&self, t: usize, e: usize, c: Vec3, out: &mut TriContact) -> f64 {
        let (ip, ipp) = ((e + 1) % 3, (e + 2) % 3);
        let n = &self.nodes[t];
        let s = dot(c - n[e], self.edge_vec[t][e]);
        let len = self.edge_len[t][e];
        if s < -SMALL {
            return self.at_node(t, e, c, out);
        }
        if s > len + SMALL {
            return self.at_node(t, ip, c, out);
        }
        if !self.edge_active[t][e] {
            return LARGE;
        }
        let cp = n[e] + self.edge_vec[t][e] * s;
        out.bary[ipp] = 0.0;
        out.bary[e] = 1.0 - s / len;
        out.bary[ip] = 1.0 - out.bary[e];
        out.feature = Feature::Edge;
        Self::dist(c, cp, out)
    }

    fn corner(&self, t: usize, k: usize, obtuse: bool, c: Vec3, out: &mut TriContact) -> f64 {
        let (ip, ipp) = ((k + 1) % 3, (k + 2) % 3);
        if obtuse {
            let n = self.nodes[t][k];
            let ev = &self.edge_vec[t];
            let el = &self.edge_len[t];
            let np = c - n;
            let s = dot(np, ev[ipp]);
            if s < SMALL {
                if s > -el[ipp] {
                    if !self.edge_active[t][ipp] {
                        return LARGE;
                    }
                    out.bary[ip] = 0.0;
                    out.bary[k] = 1.0 + s / el[ipp];
                    out.bary[ipp] = 1.0 - out.bary[k];
                    out.feature = Feature::Edge;
                    return Self::dist(c, n + ev[ipp] * s, out);
                }
                return self.at_node(t, ipp, c, out);
            }
            let s = dot(np, ev[k]);
            if s > -SMALL {
                if s < el[k] {
                    if !self.edge_active[t][k] {
                        return LARGE;
                    }
                    out.bary[ipp] = 0.0;
                    out.bary[k] = 1.0 - s / el[k];
                    out.bary[ip] = 1.0 - out.bary[k];
                    out.feature = Feature::Edge;
                    return Self::dist(c, n + ev[k] * s, out);
                }
                return self.at_node(t, ip, c, out);
            }
        }
        self.at_node(t, k, c, out)
    }
}

/// Rodrigues rotation of v by angle about the unit axis.
pub fn rotate_vec(v: Vec3, axis: Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    v * c + axis.cross(v) * s + axis * (dot(axis, v) * (1.0 - c))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3::new(x, y, z)
    }

    /// A belt velocity with a component along the normal runs along each face at the full
    /// speed: on a roof of two faces tilted +-30 degrees about x, v = (0, 3, 4) becomes the
    /// in-plane direction of (0, 3, 4) scaled to 5, the same at every node.
    #[test]
    fn surface_velocity_runs_along_each_face_at_full_speed() {
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let mut m = TriMesh::new(vec![
            [v(0., 0., 0.), v(1., 0., 0.), v(0., c, s)],
            [v(0., 0., 0.), v(0., -c, s), v(1., 0., 0.)],
        ]);
        m.set_surface_velocity(v(0., 3., 4.));
        for t in 0..2 {
            let n = m.normal[t];
            let tangent = v(0., 3., 4.) - n * v(0., 3., 4.).dot(n);
            let want = tangent / tangent.norm() * 5.0;
            for node in m.vel[t] {
                assert!((node - want).norm() < 1e-14, "{t}: {node:?} vs {want:?}");
                assert!(node.dot(n).abs() < 1e-14, "in the plane");
            }
        }
        // exactly along a face's normal: none (a round-off remainder would be stretched to
        // the full speed, in LIGGGHTS too)
        let mut flat = TriMesh::new(vec![[v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)]]);
        flat.set_surface_velocity(v(0., 0., 2.));
        assert_eq!(flat.vel[0], [Vec3::ZERO; 3]);
    }

    /// A unit square in z = 0 of two triangles sharing the diagonal (0,0)-(1,1).
    fn square() -> TriMesh {
        let mut m = TriMesh::new(vec![
            [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.)],
            [v(0., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)],
        ]);
        m.build_topology(v(-5., -5., -5.), v(5., 5., 5.));
        m
    }

    #[test]
    fn coplanar_diagonal_is_inactive_on_both_and_outer_edges_active() {
        let m = square();
        // diagonal is edge 2 of tri 0 ((1,1)->(0,0)) and edge 0 of tri 1
        assert!(!m.edge_active[0][2] && !m.edge_active[1][0]);
        assert!(m.edge_active[0][0] && m.edge_active[0][1]);
        assert!(m.edge_active[1][1] && m.edge_active[1][2]);
        assert!(m.coplanar_node_neighs(0, 1));
        // shared corners belong to the highest id only
        assert!(!m.corner_active[0][0] && m.corner_active[1][0]);
        assert!(m.corner_active[0][1]);
    }

    #[test]
    fn face_edge_and_corner_distances() {
        let m = square();
        let f = m.resolve(0, 0.5, v(0.8, 0.3, 0.4));
        assert!(f.face && (f.deltan + 0.1).abs() < 1e-15);
        assert!((f.delta - v(0., 0., -0.4)).norm() < 1e-15);
        // beyond the outer edge y = 0 of tri 0
        let e = m.resolve(0, 0.5, v(0.5, -0.3, 0.4));
        assert_eq!(e.feature, Feature::Edge);
        assert!((e.deltan - 0.0).abs() < 1e-15, "{}", e.deltan);
        // beyond corner (1,0,0)
        let c = m.resolve(0, 1.0, v(1.3, -0.4, 0.0));
        assert_eq!(c.feature, Feature::Corner);
        assert!((c.deltan + 0.5).abs() < 1e-15);
        // on the diagonal's side: the coplanar neighbour owns it
        let d = m.resolve(0, 0.5, v(0.2, 0.6, 0.1));
        assert!(d.deltan > 1e5);
        assert!(m.resolve(1, 0.5, v(0.2, 0.6, 0.1)).face);
    }

    #[test]
    fn a_folded_edge_belongs_to_the_higher_id() {
        let mut m = TriMesh::new(vec![
            [v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)],
            [v(1., 0., 0.), v(0., 0., 0.), v(0., 0., 1.)],
        ]);
        m.build_topology(v(-5., -5., -5.), v(5., 5., 5.));
        assert!(!m.edge_active[0][0] && m.edge_active[1][0]);
        // a sphere at the fold's outside touches the edge once, through tri 1
        let c = v(0.5, -0.3, -0.3);
        let a = m.resolve(0, 0.5, c);
        let b = m.resolve(1, 0.5, c);
        assert!(a.deltan > 1e5);
        assert_eq!(b.feature, Feature::Edge);
        assert!((b.deltan - (0.18f64.sqrt() - 0.5)).abs() < 1e-15);
    }

    #[test]
    fn rotation_keeps_lengths() {
        let r = rotate_vec(v(1., 0., 0.), v(0., 0., 1.), std::f64::consts::FRAC_PI_2);
        assert!((r - v(0., 1., 0.)).norm() < 1e-15);
    }
}
