//! Triangle meshes for walls (LIGGGHTS `fix mesh/surface`). `stl`: reading and writing STL;
//! `trimesh`: the LIGGGHTS mesh geometry, topology and sphere-triangle distance.
//! To add a format: a sibling module that produces or consumes [`stl::Mesh`].

pub mod stl;
pub mod trimesh;
