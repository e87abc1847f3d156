//! Triangle meshes for walls (LIGGGHTS `fix mesh/surface`). `stl`: reading and writing STL;
//! `trimesh`: the LIGGGHTS mesh geometry, topology and sphere-triangle distance; `surface`: the
//! meshes of the state (by mesh fix ID), with their motion and load; `stress`: the load and
//! wear per triangle of mesh/surface/stress.
//! To add a format: a sibling module that produces or consumes [`stl::Mesh`].

pub mod stl;
pub mod stress;
pub mod surface;
pub mod trimesh;
