//! The meshes of `fix mesh/surface` as the state holds them: the triangles where they are now,
//! their node velocities, and the load the walls put on them. The mesh fix registers its mesh
//! under its fix ID; fix move/mesh moves it and the mesh walls read it by that ID.

use crate::math::Vec3;
use crate::mesh::stress::TriangleLoads;
use crate::mesh::trimesh::{rotate_vec, TriMesh};

/// One mesh, shared by the mesh fix, its movers and the walls that use it.
#[derive(Debug)]
pub struct MeshState {
    pub mesh: TriMesh,
    /// Material (atom) type of the mesh.
    pub atom_type: usize,
    /// Group bit of the mesh fix (only these particles count in the totals).
    pub group: u32,
    pub p_ref: Vec3,
    pub force: Vec3,
    pub torque: Vec3,
    /// The previous step's totals, what f_ID shows while this step's are being summed (from
    /// the mesh fix's post_force to its final_integrate; LIGGGHTS f_total_old).
    pub old: [Vec3; 2],
    /// `force` and `torque` are complete (LIGGGHTS updatedStresses_). Run setup does not clear
    /// them: its row shows the last step's totals plus the setup's contacts, as liggghts does.
    pub summed: bool,
    /// Number of move/mesh fixes on this mesh (LIGGGHTS registerMove); the first one defined
    /// clears the node velocities each step, the others add theirs.
    pub movers: usize,
    /// The node velocities are a conveyor's (`surface_vel`), fixed at creation.
    pub surface_vel: bool,
    /// mesh/surface/stress: the load (and wear) of each triangle.
    pub loads: Option<TriangleLoads>,
}

impl MeshState {
    /// Add the force `f` that a contact at `cp` exerts on particle i (group `mask`).
    #[inline]
    pub fn add_particle_force(&mut self, mask: u32, f: Vec3, cp: Vec3) {
        if mask & self.group == 0 {
            return;
        }
        self.force -= f;
        self.torque += (cp - self.p_ref).cross(-f);
    }

    pub fn translate(&mut self, d: Vec3) {
        self.mesh.translate(d);
        self.p_ref += d;
    }

    pub fn rotate(&mut self, angle: f64, axis: Vec3, origin: Vec3) {
        self.mesh.rotate(angle, axis, origin);
        self.p_ref = origin + rotate_vec(self.p_ref - origin, axis, angle);
    }
}

/// The meshes by fix ID, in definition order.
#[derive(Debug, Default)]
pub struct Meshes {
    meshes: Vec<(String, MeshState)>,
}

impl Meshes {
    pub fn get(&self, id: &str) -> Option<&MeshState> {
        self.meshes.iter().find(|m| m.0 == id).map(|m| &m.1)
    }
    pub fn get_mut(&mut self, id: &str) -> Option<&mut MeshState> {
        self.meshes.iter_mut().find(|m| m.0 == id).map(|m| &mut m.1)
    }
    /// Register (or, for a fix redefined under its ID, replace) the mesh of fix `id`.
    pub fn insert(&mut self, id: &str, mesh: MeshState) {
        self.remove(id);
        self.meshes.push((id.to_string(), mesh));
    }
    pub fn remove(&mut self, id: &str) {
        self.meshes.retain(|m| m.0 != id);
    }
    /// The bounds of every node of every mesh (None without meshes): LIGGGHTS shrink-wraps
    /// the box around the meshes as around the particles (FixMesh::box_extent).
    pub fn extent(&self) -> Option<(Vec3, Vec3)> {
        let mut nodes = self
            .meshes
            .iter()
            .flat_map(|m| m.1.mesh.nodes.iter().flatten());
        let first = *nodes.next()?;
        Some(nodes.fold((first, first), |(lo, hi), p| {
            (
                Vec3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z)),
                Vec3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z)),
            )
        }))
    }

    /// The IDs of the mesh fixes, in definition order.
    pub fn ids(&self) -> impl Iterator<Item = &str> {
        self.meshes.iter().map(|m| m.0.as_str())
    }
}
