//! Triangle meshes for walls (LIGGGHTS `fix mesh/surface`). `stl`: reading and writing STL.
//! To add a format: a sibling module that produces or consumes [`stl::Mesh`].

pub mod stl;
