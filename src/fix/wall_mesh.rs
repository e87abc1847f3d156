//! Sphere-mesh contacts of LIGGGHTS `fix wall/gran ... mesh n_meshes N meshes ID...`: one
//! [`MeshWall`] per mesh, with the contact history of every particle-triangle pair.
//!
//! Each step, for each particle of the group: the triangles whose bounds (grown by the radius)
//! hold its centre are taken in ascending id order (LIGGGHTS's order), and each is resolved by
//! `TriMesh::resolve`. An overlap (distance <= radius) is a contact unless (LIGGGHTS
//! FixContactHistoryMesh::handleContact) it is a new face contact while a coplanar neighbour
//! of that triangle is already in contact this step; a new face contact inherits the history
//! of a coplanar neighbour it was touching before (a sphere sliding across a seam keeps its
//! spring). Pairs not in contact this step lose their history. The wall is flat for the law
//! (R* = R_i, m* = m_i), its velocity the barycentric mix of the node velocities.
//!
//! Spatial filter: the triangles are binned by their bounds (grown by the largest radius) on a
//! grid rebuilt each step (the mesh may move), so a particle looks at a few triangles only.
//! To extend (cohesion at a gap, multicontact): the test `deltan <= 0` is where to widen.

use super::mesh_surface::SharedMesh;
use crate::contact::{Contact, ContactModel};
use crate::math::Vec3;
use crate::mesh::trimesh::TriMesh;
use crate::sim::Simulation;

/// Uniform grid of triangle ids over the mesh bounds.
#[derive(Default)]
struct Bins {
    lo: Vec3,
    inv: f64,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
}

impl Bins {
    fn build(&mut self, m: &TriMesh, grow: f64) {
        let n = m.len();
        let (mut lo, mut hi) = (
            Vec3::new(f64::MAX, f64::MAX, f64::MAX),
            -Vec3::new(f64::MAX, f64::MAX, f64::MAX),
        );
        let mut size = 0.0f64;
        for t in 0..n {
            let (a, b) = m.aabb(t);
            for d in 0..3 {
                lo[d] = lo[d].min(a[d]);
                hi[d] = hi[d].max(b[d]);
            }
            size += (b - a).norm();
        }
        for d in 0..3 {
            lo[d] -= grow;
            hi[d] += grow;
        }
        // cells about the mean triangle size, at least 2 radii, at most 64 per side
        let ext = hi - lo;
        let mut cell = (size / n.max(1) as f64).max(2.0 * grow);
        let emax = ext.x.max(ext.y).max(ext.z);
        cell = cell.max(emax / 64.0).max(1e-300);
        self.lo = lo;
        self.inv = 1.0 / cell;
        for d in 0..3 {
            self.dims[d] = ((ext[d] * self.inv).floor() as usize + 1).max(1);
        }
        let total = self.dims[0] * self.dims[1] * self.dims[2];
        self.cells.resize_with(total, Vec::new);
        self.cells.iter_mut().for_each(|c| c.clear());
        for t in 0..n {
            let (a, b) = m.aabb(t);
            let (i0, i1) = (
                self.cell_of(a - Vec3::new(grow, grow, grow)),
                self.cell_of(b + Vec3::new(grow, grow, grow)),
            );
            for z in i0[2]..=i1[2] {
                for y in i0[1]..=i1[1] {
                    for x in i0[0]..=i1[0] {
                        let k = (z * self.dims[1] + y) * self.dims[0] + x;
                        self.cells[k].push(t as u32);
                    }
                }
            }
        }
    }

    #[inline]
    fn cell_of(&self, p: Vec3) -> [usize; 3] {
        let mut c = [0; 3];
        for d in 0..3 {
            let f = ((p[d] - self.lo[d]) * self.inv).floor();
            c[d] = if f <= 0.0 {
                0
            } else {
                (f as usize).min(self.dims[d] - 1)
            };
        }
        c
    }

    /// Triangles that may touch a sphere at p (None outside the grid).
    #[inline]
    fn at(&self, p: Vec3) -> &[u32] {
        for d in 0..3 {
            let f = (p[d] - self.lo[d]) * self.inv;
            if !(0.0..self.dims[d] as f64).contains(&f) {
                return &[];
            }
        }
        let c = self.cell_of(p);
        &self.cells[(c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]]
    }
}

/// The contacts of one particle with one mesh: (triangle, in contact this step) + histories.
#[derive(Clone, Default)]
struct Partners {
    tri: Vec<u32>,
    keep: Vec<bool>,
    hist: Vec<f64>,
}

pub struct MeshWall {
    pub mesh_id: String,
    pub state: SharedMesh,
    nhist: usize,
    partners: Vec<Partners>,
    bins: Bins,
}

impl MeshWall {
    pub fn new(mesh_id: String, state: SharedMesh, nhist: usize) -> MeshWall {
        MeshWall {
            mesh_id,
            state,
            nhist,
            partners: Vec::new(),
            bins: Bins::default(),
        }
    }

    /// Material type of the mesh.
    pub fn atom_type(&self) -> usize {
        self.state.lock().expect("mesh lock").atom_type
    }

    /// Contacts of the group with this mesh; `laws[type-1]` is the law against the mesh.
    pub fn apply(&mut self, sim: &mut Simulation, group: u32, laws: &[ContactModel], setup: bool) {
        let n = sim.atoms.len();
        self.partners.resize_with(n, Partners::default);
        let mut guard = self.state.lock().expect("mesh lock");
        let st = &mut *guard;
        let a = &mut sim.atoms;
        let rmax = (0..n)
            .filter(|&i| a.mask[i] & group != 0)
            .map(|i| a.radius[i])
            .fold(0.0, f64::max);
        self.bins.build(&st.mesh, rmax);
        let nh = self.nhist;
        let mut h_new = vec![0.0; nh];
        for i in 0..n {
            let p = &mut self.partners[i];
            if a.mask[i] & group == 0 {
                p.tri.clear();
                p.keep.clear();
                p.hist.clear();
                continue;
            }
            p.keep.iter_mut().for_each(|k| *k = false);
            let (xi, ri) = (a.x[i], a.radius[i]);
            for &t in self.bins.at(xi) {
                let t = t as usize;
                let (lo, hi) = st.mesh.aabb(t);
                if (0..3).any(|d| xi[d] < lo[d] - ri || xi[d] > hi[d] + ri) {
                    continue;
                }
                let c = st.mesh.resolve(t, ri, xi);
                if c.deltan > 0.0 {
                    continue;
                }
                // handleContact: an old pair, a new pair, or a duplicate of a coplanar face
                let slot = match p.tri.iter().position(|&q| q as usize == t) {
                    Some(k) => {
                        p.keep[k] = true;
                        k
                    }
                    None => {
                        let dup = c.face
                            && p.tri.iter().zip(&p.keep).any(|(&q, &kept)| {
                                kept && st.mesh.coplanar_node_neighs(q as usize, t)
                            });
                        if dup {
                            continue;
                        }
                        h_new.iter_mut().for_each(|x| *x = 0.0);
                        if c.face {
                            for (k, &q) in p.tri.iter().enumerate() {
                                if st.mesh.coplanar_node_neighs(q as usize, t) {
                                    h_new.copy_from_slice(&p.hist[k * nh..(k + 1) * nh]);
                                }
                            }
                        }
                        p.tri.push(t as u32);
                        p.keep.push(true);
                        p.hist.extend_from_slice(&h_new);
                        p.tri.len() - 1
                    }
                };
                let vn = &st.mesh.vel[t];
                let vj = vn[0] * c.bary[0] + vn[1] * c.bary[1] + vn[2] * c.bary[2];
                let con = Contact {
                    dx: -c.delta,
                    ri,
                    rj: 0.0,
                    meff: a.rmass[i],
                    vi: a.v[i],
                    vj,
                    omegai: a.omega[i],
                    omegaj: Vec3::ZERO,
                    dt: sim.dt,
                    history_update: !setup,
                };
                let h = &mut p.hist[slot * nh..(slot + 1) * nh];
                let cf = laws[a.type_[i] - 1].compute_wall(&con, h);
                a.f[i] += cf.f;
                a.torque[i] += cf.torque_i;
                st.add_particle_force(a.mask[i], cf.f, xi + c.delta);
            }
            // cleanUpContacts: forget the pairs not in contact this step
            let mut k = 0;
            while k < p.tri.len() {
                if p.keep[k] {
                    k += 1;
                } else {
                    let last = p.tri.len() - 1;
                    p.tri.swap(k, last);
                    p.keep.swap(k, last);
                    for j in 0..nh {
                        p.hist.swap(k * nh + j, last * nh + j);
                    }
                    p.tri.pop();
                    p.keep.pop();
                    p.hist.truncate(last * nh);
                }
            }
        }
    }

    /// Particles were reordered: new index k holds old index order[k].
    pub fn permute(&mut self, order: &[usize]) {
        let mut old = std::mem::take(&mut self.partners);
        self.partners = order
            .iter()
            .map(|&o| old.get_mut(o).map(std::mem::take).unwrap_or_default())
            .collect();
    }
}
